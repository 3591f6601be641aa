#!/usr/bin/env bash
# Service benchmarks for docs/benchmarks.md, each against the bare-gRPC baseline in the same run:
#   1. AS_FAST_AS_POSSIBLE throughput (frames/s), rounds alternating service and baseline;
#   2. time to first frame at concurrency 1;
#   3. REALTIME capacity: the most concurrent paced streams whose per-frame lateness p99 stays
#      under 10 ms with no errors, per frames_per_chunk, with the server's peak RSS.
# Server, baseline and load tester share this machine's cores; the load tester's own CPU use
# is part of every number. Usage: tools/bench-service.sh [--quick]; LIPCART_BENCH_LADDER="1000 2000"
# and LIPCART_BENCH_CHUNKS="4 8" override the REALTIME steps.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${LIPCART_BUILD_DIR:-build}
server_bin="$build/server/lipcart-server"
baseline_bin="$build/client/lipcart-baseline-server"
client_bin="$build/client/lipcart-client"
for b in "$server_bin" "$baseline_bin" "$client_bin"; do
  [ -x "$b" ] || { echo "bench-service: $b is missing; run tools/build.sh" >&2; exit 1; }
done

quick=0
[ "${1:-}" = "--quick" ] && quick=1
phones=models/samples/hello_world.lab  # 1.36 s, 82 frames
if [ $quick = 1 ]; then
  rounds=1 fast_s=2 ttff_s=2 paced_s=4 ladder="250 1000" chunks="1 4"
else
  rounds=3 fast_s=8 ttff_s=6 paced_s=12 ladder="250 500 1000 1500 2000 2500 3000 4000" chunks="1 2 4 8"
fi
# The REALTIME ladder (stream counts, ascending; a failed step ends it) and chunk sizes.
ladder=${LIPCART_BENCH_LADDER:-$ladder}
chunks=${LIPCART_BENCH_CHUNKS:-$chunks}
lateness_goal_ms=10

work=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

source tools/lib/server.sh
lipcart_start "$work/service.log" "$server_bin" --log-level info --max-streams 10000 \
  --max-phones 100000 || exit 1
service_port=$LIPCART_PORT service_pid=$LIPCART_PID
pids+=("$service_pid")
lipcart_start "$work/baseline.log" "$baseline_bin" || exit 1
baseline_port=$LIPCART_PORT baseline_pid=$LIPCART_PID
pids+=("$baseline_pid")

field() { sed -n "s/.*\"$1\": \([-0-9.]*\).*/\1/p" <<<"$2"; }
errors() { sed -n 's/.*"errors": {\(.*\)}}/\1/p' <<<"$1"; }
rss_mb() { awk '/VmRSS/ {printf "%.0f", $2 / 1024}' "/proc/$1/status"; }
median() { tr ' ' '\n' | sort -g | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }

load() {  # port, then load flags; prints the JSON report
  # Exit 1 means calls failed (the report counts them); anything else is the tester failing.
  local rc=0
  "$client_bin" load --server "127.0.0.1:$1" --phones "$phones" --json "${@:2}" || rc=$?
  if [ "$rc" -gt 1 ]; then
    echo "bench-service: lipcart-client load ${*:2} exited with status $rc" >&2
    touch "$work/client-failed"
  fi
}

echo "# lipcart service benchmarks ($(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores, $phones)"
echo
echo "## Throughput, AS_FAST_AS_POSSIBLE, concurrency 8, 30 frames/chunk, ${fast_s} s x $rounds rounds"
svc=() base=()
for r in $(seq "$rounds"); do
  j=$(load "$service_port" --concurrency 8 --duration "$fast_s")
  svc+=("$(field frames_per_s "$j")")
  j=$(load "$baseline_port" --concurrency 8 --duration "$fast_s")
  base+=("$(field frames_per_s "$j")")
done
s_med=$(echo "${svc[*]}" | median)
b_med=$(echo "${base[*]}" | median)
echo "| server | frames/s per round | median |"
echo "|---|---|---|"
echo "| lipcart-server | ${svc[*]} | $s_med |"
echo "| baseline | ${base[*]} | $b_med |"
echo
echo "ratio service/baseline (medians): $(awk -v s="$s_med" -v b="$b_med" 'BEGIN {printf "%.3f", s / b}')"
echo

echo "## Time to first frame, concurrency 1, ${ttff_s} s"
echo "| server | calls | p50 ms | p95 ms | p99 ms |"
echo "|---|---|---|---|---|"
for name in service baseline; do
  p=$service_port
  [ $name = baseline ] && p=$baseline_port
  j=$(load "$p" --concurrency 1 --duration "$ttff_s")
  echo "| $name | $(field calls_ok "$j") | $(field ttff_p50_ms "$j") | $(field ttff_p95_ms "$j") | $(field ttff_p99_ms "$j") |"
done
echo

echo "## REALTIME capacity: lateness p99 < ${lateness_goal_ms} ms, ${paced_s} s runs, calls ramped over 1.36 s"
echo "| server | frames/chunk | streams | frames/s | lateness p50 ms | p99 ms | ttff p99 ms | errors | peak RSS MB | ok |"
echo "|---|---|---|---|---|---|---|---|---|---|"
summary=()
for name in service baseline; do
  p=$service_port pid=$service_pid
  [ $name = baseline ] && p=$baseline_port pid=$baseline_pid
  for c in $chunks; do
    best=0 best_rss=-
    for n in $ladder; do
      peak="$work/peak"
      echo 0 >"$peak"
      # Samples the server's RSS every 0.2 s while the load runs.
      (while :; do r=$(rss_mb "$pid"); [ "$r" -gt "$(cat "$peak")" ] && echo "$r" >"$peak"; sleep 0.2; done) &
      sampler=$!
      j=$(load "$p" --paced --concurrency "$n" --duration "$paced_s" --ramp 1.36 --frames-per-chunk "$c")
      kill "$sampler" 2>/dev/null; wait "$sampler" 2>/dev/null || true
      l99=$(field lateness_p99_ms "$j")
      e=$(errors "$j")
      ok=no
      if [ -z "$e" ] && awk -v l="$l99" -v g="$lateness_goal_ms" 'BEGIN {exit !(l < g)}'; then ok=yes; fi
      echo "| $name | $c | $n | $(field frames_per_s "$j") | $(field lateness_p50_ms "$j") | $l99 | $(field ttff_p99_ms "$j") | ${e:-none} | $(cat "$peak") | $ok |"
      if [ $ok = yes ]; then best=$n best_rss=$(cat "$peak"); else break; fi
      sleep 1  # let the previous run's calls drain
    done
    summary+=("| $name | $c | $best | $best_rss |")
  done
done
echo
echo "### Largest stream count meeting the goal"
echo "| server | frames/chunk | streams | peak RSS MB |"
echo "|---|---|---|---|"
printf '%s\n' "${summary[@]}"
echo
echo "idle RSS now: service $(rss_mb "$service_pid") MB, baseline $(rss_mb "$baseline_pid") MB"
if [ -e "$work/client-failed" ]; then
  echo "bench-service: the load tester failed in at least one run (above); figures are suspect" >&2
  exit 1
fi
