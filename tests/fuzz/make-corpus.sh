#!/usr/bin/env bash
# Remakes the generated seeds: corpus/request/*.bin from seeds/*.txtpb (protoc --encode) and
# corpus/model/tiny.lcm (tests/core's TinyModel). The text seeds are written by hand.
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
