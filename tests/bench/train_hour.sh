#!/usr/bin/env bash
# Training time and peak memory for one hour of 58-marker speech (about 216k frames at
# 59.94 Hz, 174 dims), with the time to load the same corpus as the baseline in the run.
# Usage: tests/bench/train_hour.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build}
lipcart="$build/tools/lipcart/lipcart"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$lipcart" corpus synth --out "$work/corpus" --utterances 940 --seed 7
/usr/bin/time -f "wall %e s, peak RSS %M KiB" "$lipcart" train --corpus "$work/corpus" \
  --out "$work/model.lcm" 2>&1 | grep -E "frames  |trees  |time  |wall"
