#!/usr/bin/env bash
# The test suite under sanitizers (g++, -O1 -DNDEBUG, the usual level for sanitizer runs and
# quicker to compile than Release's -O3; plus -fno-omit-frame-pointer):
#   asan  build-asan: every target with -fsanitize=address,undefined; the whole ctest suite.
#   tsan  build-tsan: -fsanitize=thread; the server and client test binaries (the code with
#         threads), with tests/tsan.supp for Debian's uninstrumented gRPC/absl.
# Any report fails the run (-fno-sanitize-recover=all, halt_on_error). Prints each phase's time.
# Not in CI (too slow for its budget; docs/reliability.md, "Sanitizers").
#   tools/test-sanitizers.sh [asan|tsan|all]    (default all)
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-all}
jobs=$(nproc)
phase() { printf 'test-sanitizers: %s took %ds\n' "$1" $(($(date +%s) - $2)); }

configure() {  # DIR SANITIZERS
  cmake -S . -B "$1" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" \
    -DLIPCART_SANITIZE="$2" -DLIPCART_BUILD_BENCHMARKS=OFF >/dev/null
}

if [ "$what" = asan ] || [ "$what" = all ]; then
  t0=$(date +%s)
  configure build-asan address,undefined
  cmake --build build-asan --parallel "$jobs"
  phase "asan build" "$t0"
  t0=$(date +%s)
  ASAN_OPTIONS=abort_on_error=1:detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure --parallel "$jobs" --timeout 900
  phase "asan tests" "$t0"
fi

if [ "$what" = tsan ] || [ "$what" = all ]; then
  t0=$(date +%s)
  configure build-tsan thread
  cmake --build build-tsan --parallel "$jobs" --target lipcart_server_tests lipcart_client_tests
  phase "tsan build" "$t0"
  t0=$(date +%s)
  export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/tests/tsan.supp"
  build-tsan/tests/server/lipcart_server_tests
  build-tsan/tests/client/lipcart_client_tests
  phase "tsan tests" "$t0"
fi
