#!/usr/bin/env bash
# Makes the bundled default model, models/default/model.lcm, and its training report.
#
#   bash tools/make-default-model.sh
#
# The corpus is the synthetic reference speaker (docs/reference-speaker.md) speaking the
# Festival-timed licence sentences committed in models/refspeaker/labels. It is regenerated
# deterministically (--seed 1) into a temporary directory (about 400 MB, removed at the end),
# so only the labels and the model are committed. Training leaves out the test split (ids
# divisible by 5), which the report then scores.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
lipcart="${BUILD_DIR:-build}/tools/lipcart/lipcart"
labels=models/refspeaker/labels
out=models/default

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$lipcart" corpus synth --labels "$labels" --out "$tmp/corpus" --seed 1 | tee "$tmp/corpus.txt"
"$lipcart" train --corpus "$tmp/corpus" --out "$tmp/model.lcm" --name lipcart-default \
  --split train --rigid Forehead,NoseBridge,TempleL,TempleR | tee "$tmp/train.txt"
"$lipcart" eval --model "$tmp/model.lcm" --corpus "$tmp/corpus" --split test | tee "$tmp/eval.txt"

mkdir -p "$out"
{
  echo "# Training report of models/default/model.lcm, made by tools/make-default-model.sh."
  echo "# Corpus: the synthetic reference speaker on $labels (seed 1); times vary by machine."
  echo
  echo "\$ lipcart corpus synth --labels $labels --out CORPUS --seed 1"
  sed "s|$tmp/corpus|CORPUS|" "$tmp/corpus.txt"
  echo
  echo "\$ lipcart train --corpus CORPUS --out $out/model.lcm --name lipcart-default --split train --rigid Forehead,NoseBridge,TempleL,TempleR"
  sed "s|$tmp/model.lcm|$out/model.lcm|" "$tmp/train.txt"
  echo
  echo "\$ lipcart eval --model $out/model.lcm --corpus CORPUS --split test"
  sed "s|$tmp/model.lcm|$out/model.lcm|; s|$tmp/corpus|CORPUS|" "$tmp/eval.txt"
} >"$out/training-report.txt"
mv "$tmp/model.lcm" "$out/model.lcm"
echo "make-default-model: wrote $out/model.lcm ($(stat -c %s "$out/model.lcm") bytes) and" \
  "$out/training-report.txt"
