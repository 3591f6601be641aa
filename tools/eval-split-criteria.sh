#!/usr/bin/env bash
# Tests the readings of the paper's split condition on held-out reference-speaker
# utterances (ids divisible by 5): the literal sum of the children's mean distances, and the
# size-weighted sum with minimum relative gains of 0 and 1 %. All in one run, same corpus.
# Usage: tools/eval-split-criteria.sh [BUILD_DIR] [UTTERANCES]
set -euo pipefail
build=${1:-build}
n=${2:-300}
lipcart="$build/tools/lipcart/lipcart"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$lipcart" corpus synth --out "$work/corpus" --utterances "$n" --seed 3 >/dev/null
printf "%-30s %7s %10s %10s %10s %10s\n" reading leaves trees_cr trees_lin per_phone mean_pose
run() {
  local name=$1
  shift
  "$lipcart" train --corpus "$work/corpus" --out "$work/m.lcm" --split train "$@" >"$work/report"
  local leaves
  leaves=$(sed -n 's/.*trees .*(\([0-9]*\) nodes, \([0-9]*\) leaves).*/\2/p' "$work/report")
  "$lipcart" eval --model "$work/m.lcm" --corpus "$work/corpus" --json |
    sed 's/[{}":,]/ /g' | awk -v name="$name" -v leaves="$leaves" \
      '{printf "%-30s %7s %10.4f %10.4f %10.4f %10.4f\n", name, leaves, $5, $9, $7, $11}'
}
run "sum-of-means (literal)" --split-criterion sum-of-means --min-gain 0
run "weighted, min gain 0" --split-criterion weighted --min-gain 0
run "weighted, min gain 0.01" --split-criterion weighted --min-gain 0.01
run "weighted, min gain 0.03" --split-criterion weighted --min-gain 0.03
run "weighted, min gain 0.05" --split-criterion weighted --min-gain 0.05
run "weighted, min gain 0.10" --split-criterion weighted --min-gain 0.10
run "weighted 0.01, time scale 1" --min-gain 0.01 --time-scale 1
run "weighted 0.01, time scale 50" --min-gain 0.01 --time-scale 50
run "weighted 0.01, event at centre" --min-gain 0.01 --event-rule centre
