#!/usr/bin/env bash
# Measures corpus conditioning on held-out reference-speaker sentences (ids divisible by 5):
# head stabilisation (--rigid) against none, both scored in the stabilised head frame, at the
# generator's default head motion and at four times it; and expression screening (--screen)
# on and off, with the precision and recall of the flagged stretches against the smiles the
# generator wrote to <id>.expr, at its default smile rate (6 % of sentences) and at 30 %.
# Every number in docs/evaluation.md's conditioning sections comes from this script.
# Usage: tools/eval-conditioning.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
lipcart="$build/tools/lipcart/lipcart"
labels=models/refspeaker/labels
rigid=Forehead,NoseBridge,TempleL,TempleR
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Prints "<label>  RMSE-all  RMSE-mouth  aperture-RMSE  r-pooled" of the method (trees + CR).
score() {
  local label=$1
  shift
  "$lipcart" eval "$@" | awk -v l="$label" '/trees \+ Catmull-Rom/ {
    printf "  %-44s %8s %8s %8s %8s\n", l, $(NF-4), $(NF-3), $(NF-2), $(NF-1) }'
}
corpus() {  # corpus NAME [synth flags...]
  local name=$1
  shift
  rm -rf "$work"/corpus_*
  "$lipcart" corpus synth --labels "$labels" --out "$work/corpus_$name" --seed 1 "$@" >/dev/null
  echo "$work/corpus_$name"
}
train() {  # train CORPUS MODEL [train flags...]; keeps the report in MODEL.txt
  local c=$1 m=$2
  shift 2
  "$lipcart" train --corpus "$c" --out "$m" --split train "$@" >"$m.txt" 2>"$m.err"
}

echo "== head stabilisation (scored in the --rigid model's head frame)"
printf "  %-44s %8s %8s %8s %8s\n" model rmse mouth aperture r
for motion in default 4x; do
  flags=()
  [[ $motion == 4x ]] && flags=(--head-rotation 2 --head-translation 2)
  c=$(corpus "head_$motion" "${flags[@]}")
  train "$c" "$work/rigid.lcm" --rigid "$rigid"
  train "$c" "$work/plain.lcm"
  echo "  head motion $motion: $(grep '^head motion removed' "$work/rigid.lcm.txt")"
  score "$motion: --rigid $rigid" --model "$work/rigid.lcm" --corpus "$c"
  score "$motion: no --rigid" --model "$work/plain.lcm" --corpus "$c" --head-frame "$work/rigid.lcm"
  score "$motion: no --rigid, unaligned (world frame)" --model "$work/plain.lcm" --corpus "$c"
done

echo "== a marker that is not rigid among the rigid ones"
c=$(corpus rigid_check)
train "$c" "$work/bad.lcm" --rigid "$rigid,LipCornerL"
grep '^rigid marker spread' "$work/bad.lcm.txt" | sed 's/^/  /'
sed 's/^/  /' "$work/bad.lcm.err"

echo "== expression screening (scored in the head frame; 'speech only' leaves out test"
echo "   sentences whose <id>.expr lists a smile)"
printf "  %-44s %8s %8s %8s %8s\n" model rmse mouth aperture r
for smiles in 0.06 0.3; do
  c=$(corpus "smile_$smiles" --smile-probability "$smiles")
  train "$c" "$work/off.lcm" --rigid "$rigid"
  score "smiles $smiles: screening off" --model "$work/off.lcm" --corpus "$c"
  score "smiles $smiles: screening off, speech only" --model "$work/off.lcm" --corpus "$c" \
    --without-expressions
  for threshold in 0.8 1.0 1.5; do
    train "$c" "$work/on.lcm" --rigid "$rigid" --screen --screen-threshold "$threshold"
    echo "  smiles $smiles, --screen-threshold $threshold:"
    grep -E '^(expression screening|screening against|excluded from)' "$work/on.lcm.txt" |
      sed 's/^/    /'
    score "smiles $smiles: screening on ($threshold mm)" --model "$work/on.lcm" --corpus "$c"
    score "smiles $smiles: screening on ($threshold mm), speech only" --model "$work/on.lcm" \
      --corpus "$c" --without-expressions
  done
done
