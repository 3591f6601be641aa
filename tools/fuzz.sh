#!/usr/bin/env bash
# Builds the libFuzzer targets (clang 14, ASan+UBSan; build dir ${FUZZ_BUILD_DIR:-build-fuzz})
# and runs each for SECONDS (default 20) from its checked-in seeds, tests/fuzz/corpus/<target>/.
# New inputs go to <build>/corpus/<target>/ (the checked-in seeds are never modified) and
# crashes to <build>/artifacts/. Prints one line per target: executions, rate, crashes.
# Exits 1 if any target crashed, leaked or timed out.
#   tools/fuzz.sh [SECONDS] [TARGET...]     targets: trc htk_labels textgrid pho phone_json
#                    speech_marks questions expression_spans model track_json c3d request
#                    (default: all)
#   FUZZ_JOBS=2 runs that many targets at once; FUZZ_RUNS=N also stops a target after N
#   executions (the long runs of docs/reliability.md: FUZZ_RUNS=10000000 tools/fuzz.sh 900).
#   FUZZ_TESTS=ON also builds the test suite in the same instrumented build, so that
#   `tools/test-sanitizers.sh suite build-fuzz` can run it under ASan+UBSan (CI does).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-20}
shift || true
targets=("$@")
build=${FUZZ_BUILD_DIR:-build-fuzz}
jobs=${FUZZ_JOBS:-1}

CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DLIPCART_FUZZ=ON -DLIPCART_BUILD_TESTS="${FUZZ_TESTS:-OFF}" -DLIPCART_BUILD_BENCHMARKS=OFF \
  >/dev/null
# Default: every target tests/fuzz/CMakeLists.txt defines.
if [ ${#targets[@]} -eq 0 ]; then
  mapfile -t targets < <(cmake --build "$build" --target help |
    sed -n 's/^fuzz_\([a-z_]*\): .*/\1/p' | grep -vx make_model_seed)
fi
if [ "${FUZZ_TESTS:-OFF}" = ON ]; then
  cmake --build "$build" --parallel "$(nproc)"
else
  cmake --build "$build" --parallel "$(nproc)" --target "${targets[@]/#/fuzz_}"
fi

run_one() {
  local t=$1 log="$build/fuzz-logs/$1.log"
  mkdir -p "$build/corpus/$t" "$build/artifacts" "$build/fuzz-logs"
  # -timeout: one input taking longer than 10 s is a finding too.
  "$build/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -runs="${FUZZ_RUNS:--1}" -timeout=10 \
    -print_final_stats=1 \
    -artifact_prefix="$build/artifacts/$t-" "$build/corpus/$t" "tests/fuzz/corpus/$t" \
    >"$log" 2>&1 || true
  local execs rate crashes
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
  crashes=$(ls "$build/artifacts" | grep -cE "^$t-(crash|timeout|leak|oom)-" || true)
  # A slow unit (over 10 s once) is reported, not failed: a paused or starved process makes
  # them too. Rerun it to tell: `$build/tests/fuzz/fuzz_$t FILE`.
  local slow
  slow=$(ls "$build/artifacts" | grep -c "^$t-slow-unit-" || true)
  local took
  took=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log")
  printf 'fuzz %-17s %10s execs %7s exec/s %5ss  crashes+timeouts+leaks: %s  slow units: %s\n' \
    "$t" "${execs:-?}" "${rate:-?}" "${took:-?}" "$crashes" "$slow"
  # No final stats means the fuzzer died (a crash prints its report instead).
  if [ -z "$execs" ] || [ "$crashes" != 0 ]; then tail -n 40 "$log" >&2; return 1; fi
}

# Only these targets' old findings: another fuzz.sh may be running other targets.
for t in "${targets[@]}"; do rm -f "$build/artifacts/$t-"*; done
failed=0
pids=()
for t in "${targets[@]}"; do
  run_one "$t" &
  pids+=($!)
  if [ ${#pids[@]} -ge "$jobs" ]; then
    wait "${pids[0]}" || failed=1
    pids=("${pids[@]:1}")
  fi
done
for p in "${pids[@]}"; do wait "$p" || failed=1; done
exit $failed
