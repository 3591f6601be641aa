#!/usr/bin/env bash
# The test suite under sanitizers (g++, -O1 -DNDEBUG, the usual level for sanitizer runs and
# quicker to compile than Release's -O3; plus -fno-omit-frame-pointer):
#   asan  build-asan: every target with -fsanitize=address,undefined; the whole ctest suite.
#   tsan  build-tsan: -fsanitize=thread; the server and client test binaries (the code with
#         threads), with tests/tsan.supp for Debian's uninstrumented gRPC/absl.
#   suite DIR  the ctest suite of an existing ASan+UBSan build DIR (CI: build-fuzz, which
#         tools/fuzz.sh builds with clang, ASan+UBSan and FUZZ_TESTS=ON), under the same options.
# Any report fails the run (-fno-sanitize-recover=all, halt_on_error). Prints each phase's time.
# Under ASan only the gtest binaries run (the CLI tests in them run the sanitized lipcart
# binaries); the shell-driven ctest entries (soak, overload and fault scripts, which assert
# lateness and RSS that the sanitizer changes, the viewer and export checks) run unsanitized
# in tools/test.sh.
#   tools/test-sanitizers.sh [asan|tsan|all|suite DIR]    (default all)
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-all}
jobs=$(nproc)
phase() { printf 'test-sanitizers: %s took %ds\n' "$1" $(($(date +%s) - $2)); }

configure() {  # DIR SANITIZERS
  cmake -S . -B "$1" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" \
    -DLIPCART_SANITIZE="$2" -DLIPCART_BUILD_BENCHMARKS=OFF >/dev/null
}

suite() {  # DIR: every gtest binary of a sanitized build, each in one process
  local t0 b failed=0
  t0=$(date +%s)
  export ASAN_OPTIONS=abort_on_error=1:detect_leaks=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp:print_suppressions=0"
  # One process per binary, not ctest's one per test: each test process would redo the
  # fixtures (trained test models), which under the sanitizers is most of the time.
  for b in $(find "$1/tests" -maxdepth 2 -type f -executable -name 'lipcart_*_tests' | sort); do
    local t1
    t1=$(date +%s)
    if "$b" >"$b.sanitizer.log" 2>&1; then
      phase "  $(basename "$b") ($(grep -c '^\[       OK' "$b.sanitizer.log" || true) passed)" "$t1"
    else
      tail -n 60 "$b.sanitizer.log" >&2
      echo "test-sanitizers: $(basename "$b") FAILED (log: $b.sanitizer.log)" >&2
      failed=1
    fi
  done
  phase "asan+ubsan tests ($1)" "$t0"
  return $failed
}

if [ "$what" = suite ]; then
  suite "${2:?usage: tools/test-sanitizers.sh suite BUILD_DIR}"
  exit 0
fi

if [ "$what" = asan ] || [ "$what" = all ]; then
  t0=$(date +%s)
  configure build-asan address,undefined
  cmake --build build-asan --parallel "$jobs"
  phase "asan build" "$t0"
  suite build-asan
fi

if [ "$what" = tsan ] || [ "$what" = all ]; then
  t0=$(date +%s)
  configure build-tsan thread
  cmake --build build-tsan --parallel "$jobs" --target lipcart_server_tests lipcart_client_tests
  phase "tsan build" "$t0"
  t0=$(date +%s)
  export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/tests/tsan.supp"
  # Left out under TSan (5-20x slower): tests whose assertions are about time, or that make
  # hundreds of calls: the millisecond-deadline storm, 300 back-to-back calls at a limit of
  # one (190 s under TSan), cancels at every stage (70 s), 272 s of speech streamed within a
  # deadline (65 s under TSan), paced lateness, REALTIME chunk timing and "refused at once"
  # (both failed once under TSan on 16 Dec, passed in the run before), and the two 300 ms
  # deadline-count tests (a first chunk within 300 ms, and a server-side copy of the
  # deadline within 20 ms of the client's). They run in the plain and ASan suites.
  build-tsan/tests/server/lipcart_server_tests --gtest_filter="-$(
    printf '%s:' ServerMetrics.StreamsEndedByTheirDeadlineBeforeAnyMessageAreNotCountedAsInvalid \
      Server.AClientWhosePreviousCallHasEndedIsNeverRefusedAtALimitOfOne \
      Server.ClientCancelsAtAnyPointLeaveNoReactorBehind \
      Limits.AMessageOverMaxMessageBytesIsRefusedBeforeItIsParsed \
      Animate.RealtimePacingSendsEachChunkWhenItsFirstFrameIsDue \
      Server.TheConcurrencyLimitGivesResourceExhaustedAtOnce \
      ServerMetrics.AnAnimateCallEndedByItsDeadlineIsCountedDeadlineExceeded \
      ServerMetrics.AnAnimateStreamCallEndedByItsDeadlineIsCountedDeadlineExceeded)"
  # Client: paced lateness, and the ramp test (a 0.58 s paced call must finish inside a 1 s
  # run; TSan stalls of over a second were seen, which once left a 1 s run with no finished
  # call in CI on 16 Dec).
  build-tsan/tests/client/lipcart_client_tests --gtest_filter="-$(
    printf '%s:' BaselineTest.PacedLoadReportsSmallLateness \
      BaselineTest.ARampStaggersTheFirstCallsSoTheLastCannotFinishInTime)"
  phase "tsan tests" "$t0"
fi
