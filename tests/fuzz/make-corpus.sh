#!/usr/bin/env bash
# Remakes the generated seeds: corpus/request/*.bin from seeds/*.txtpb (protoc --encode) and
# corpus/model/tiny.lcm (tests/core's TinyModel), and the track seeds (corpus/track_json,
# corpus/c3d) with lipcart synth (LIPCART=path, default build/). Text seeds are written by hand.
# Usage: tests/fuzz/make-corpus.sh [BUILD_DIR]   (a LIPCART_FUZZ build; default build-fuzz)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build-fuzz}
for t in tests/fuzz/seeds/*.txtpb; do
  protoc --proto_path=proto --encode=lipcart.v1.AnimateRequest proto/lipcart/v1/lipcart.proto \
    <"$t" >"tests/fuzz/corpus/request/$(basename "$t" .txtpb).bin"
done
cmake --build "$build" --target fuzz_make_model_seed >/dev/null
"$build/tests/fuzz/fuzz_make_model_seed" tests/fuzz/corpus/model/tiny.lcm
# The track seeds: two lip markers over "sil m aa" (0.2 s), as lipcart synth writes them.
lipcart=${LIPCART:-build/tools/lipcart/lipcart}
printf '0 500000 sil\n500000 1200000 m\n1200000 2000000 aa\n' >"$build/seed.lab"
for out in tests/fuzz/corpus/track_json/three_phones.json tests/fuzz/corpus/c3d/three_phones.c3d; do
  "$lipcart" synth --phones "$build/seed.lab" --marker UpperLipCenter --marker LowerLipCenter \
    --out "$out" >/dev/null
done
