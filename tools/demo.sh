#!/usr/bin/env bash
# The main job: offline synthesis of a sample sentence on the bundled default model.
# If models/default/model.lcm is missing (a trimmed checkout), a small model is trained
# first from a freshly generated reference-speaker corpus.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
build_dir=${BUILD_DIR:-build}
lipcart="$build_dir/tools/lipcart/lipcart"
out="$build_dir/demo"
mkdir -p "$out"

model=models/default/model.lcm
if [ ! -f "$model" ]; then
  model="$out/model.lcm"
  if [ ! -f "$model" ]; then
    rm -rf "$out/corpus"
    "$lipcart" corpus synth --out "$out/corpus" --utterances 200 --seed 1
    "$lipcart" train --corpus "$out/corpus" --out "$model" --name demo
  fi
fi

"$lipcart" synth --model "$model" --phones models/samples/hello_world.lab --out "$out/hello_world.trc"
"$lipcart" synth --model "$model" --phones models/samples/hello_world.lab --out "$out/hello_world.csv"
"$lipcart" inspect "$model" --tree ow | head -n 12
echo "demo: frames for 'hello world' are in $out/hello_world.trc and $out/hello_world.csv"
