#!/usr/bin/env bash
# Overload: calls past the server's concurrency limit are refused at once, and the streams
# already open keep their lateness.
#
#   tests/soak/overload.sh [--limit L] [--phase S] [--chunk F] [--burst-concurrency C]
#                          [--burst-calls N] [--storm] [--storm-nice N] [--margin-ms M]
#                          [--build DIR] [--out DIR]
#
# Starts lipcart-server with --max-streams L and opens L REALTIME streams (`lipcart-client
# load --paced`, one utterance longer than the run, so no call ends and no slot frees up).
# The run has four phases of S seconds, which are also the load tester's lateness windows:
# warm-up, quiet, burst, after. During the burst phase, once a second, a wave of C extra calls
# arrives (C/2 Animate and C/2 AnimateStream, from new tester processes, so on new
# connections): clients retrying each second. With --storm, instead, C calls at a time are
# each restarted as soon as they are refused, until N calls or the phase ends: a tight retry
# loop that keeps both cores busy. --storm-nice N runs the burst testers under `nice -n N`:
# on one machine they compete for the CPU with the server and with the tester that measures
# the open streams, which a storm from other hosts would not. The summary gives the CPU time
# the server, the open-stream tester and the rest of the machine used in the burst. Fails when:
#   - a burst call gets anything but RESOURCE_EXHAUSTED, or the refusals' p99 (call start to
#     status, on the client, channels connected first) is 250 ms or more ("at once": no call
#     waits for a slot, which would take until the end of the run);
#   - an open stream fails, or its lateness p99 in the burst phase is more than M ms (default
#     5) above the worse of the quiet and after phases';
#   - lipcart_streams_active is not 0 within 10 s of the end, or the server is unhealthy.
set -euo pipefail
cd "$(dirname "$0")/../.."

storm=0 storm_nice=0 limit=200 phase=10 chunk=8 burst_c=200 burst_n=20000 margin=5 out= build=${LIPCART_BUILD_DIR:-build}
while [ $# -gt 0 ]; do
  case $1 in
    --limit) limit=$2; shift 2 ;;
    --phase) phase=$2; shift 2 ;;
    --chunk) chunk=$2; shift 2 ;;
    --burst-concurrency) burst_c=$2; shift 2 ;;
    --burst-calls) burst_n=$2; shift 2 ;;
    --margin-ms) margin=$2; shift 2 ;;
    --storm) storm=1; shift ;;
    --storm-nice) storm_nice=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "overload.sh: unknown argument '$1' (see the header of $0)" >&2; exit 2 ;;
  esac
done
# "At once": well under the time any open stream would take to free a slot (they all outlast
# the run), with room for a 2-core machine shared with builds (load average ~10), where a new
# process's first calls wait for CPU. The measured figures are in the summary.
refusal_goal_ms=250

source tools/lib/server.sh
source tests/soak/lib.sh
soak_bins "$build"
if [ -n "$out" ]; then mkdir -p "$out"; work=$out; else work=$(mktemp -d); fi
work=$(cd "$work" && pwd)
server_pid= pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  [ -n "$server_pid" ] && lipcart_alive "$server_pid" && kill -KILL "$server_pid" 2>/dev/null
  [ -z "$out" ] && rm -rf "$work"
  return 0
}
trap cleanup EXIT

run_s=$((4 * phase))
soak_utterance "$work/utterance.lab" $(((run_s + 15) * 100 / 136 + 1))
soak_start_server "$work/server.log" --max-streams "$limit" --shutdown-grace 2
server_pid=$LIPCART_PID
uptime_start=$(uptime)
echo "overload: limit $limit, $limit REALTIME streams ($chunk frames/chunk), phases of $phase s;" \
  "burst: $burst_c at a time, up to $burst_n calls; $uptime_start"

"$CLIENT_BIN" load --server "$ADDR" --paced --frames-per-chunk "$chunk" --concurrency "$limit" \
  --duration "$run_s" --ramp 2 --phones "$work/utterance.lab" --window "$phase" --json \
  >"$work/streams.json" 2>"$work/streams.err" &
main_pid=$!
pids+=("$main_pid")
sleep "$phase"
cpu_quiet0=$(soak_cpu_ticks "$server_pid")
sleep "$phase"
active_before=$(soak_metric lipcart_streams_active)
half=$((burst_c / 2 > 0 ? burst_c / 2 : 1))
# One burst process per RPC kind and wave: waves of C calls once a second (clients retrying
# each second), or with --storm one process per kind restarting each refused call at once.
burst() {  # kind, output file, load flags
  local extra=()
  [ "$1" = stream ] && extra=(--stream)
  nice -n "$storm_nice" "$CLIENT_BIN" load --server "$ADDR" "${extra[@]}" --phones "$work/utterance.lab" --paced \
    --concurrency "$half" --json "${@:3}" >"$2" 2>"$2.err"
}
cpu_server0=$(soak_cpu_ticks "$server_pid") cpu_main0=$(soak_cpu_ticks "$main_pid")
cpu_all0=$(soak_busy_ticks) burst_t0=$(date +%s.%N)
if [ "$storm" = 1 ]; then
  for kind in animate stream; do
    burst "$kind" "$work/burst-$kind-1.json" --duration "$phase" --max-calls $((burst_n / 2)) &
    pids+=($!)
  done
else
  for w in $(seq "$phase"); do
    for kind in animate stream; do
      burst "$kind" "$work/burst-$kind-$w.json" --duration 5 --max-calls "$half" &
      pids+=($!)
    done
    sleep 1
  done
fi
main_rc=0
for p in "${pids[@]:1}"; do wait "$p" || true; done
# CPU seconds in the burst (until its last tester ended), by who used them.
cpu_server1=$(soak_cpu_ticks "$server_pid") cpu_main1=$(soak_cpu_ticks "$main_pid")
[ -n "$cpu_server1" ] || echo "overload: the server is gone after the burst" >&2
cpu_server=$((${cpu_server1:-0} - ${cpu_server0:-0})) cpu_main=$((${cpu_main1:-0} - ${cpu_main0:-0}))
cpu_rest=$(($(soak_busy_ticks) - cpu_all0 - cpu_server - cpu_main))
burst_s=$(awk -v a="$burst_t0" -v b="$(date +%s.%N)" 'BEGIN {printf "%.1f", b - a}')
wait "$main_pid" || main_rc=$?
pids=()
uptime_end=$(uptime)

fail=()
main=$(cat "$work/streams.json")
[ -n "$main" ] && [ "$main_rc" -le 1 ] || fail+=("the stream tester exited with $main_rc")
[ "$active_before" = "$limit" ] || fail+=("only $active_before of $limit streams were open at the burst")
[ -z "$(soak_errors "$main")" ] || fail+=("open streams failed: $(soak_errors "$main")")
# The per-phase windows of the open streams.
windows=$(sed -n 's/.*"windows": \[\(.*\)\], "errors".*/\1/p' <<<"$main" | sed 's/}, {/}\n{/g')
win() { sed -n "$(($1 + 1))p" <<<"$windows" | sed -n "s/.*\"$2\": \([-0-9.]*\).*/\1/p"; }
quiet_p99=$(win 1 p99_ms) burst_p99=$(win 2 p99_ms) after_p99=$(win 3 p99_ms)
# Without the burst = the worse of the phases before and after it: on a shared machine other
# work comes and goes, and a slow spell outside the burst is not the burst's doing.
ref_p99=$(awk -v a="${quiet_p99:-0}" -v b="${after_p99:-0}" 'BEGIN {print (a > b ? a : b)}')
if [ -z "$quiet_p99" ] || [ -z "$burst_p99" ]; then
  fail+=("the stream tester reported no per-phase lateness")
elif awk -v q="$ref_p99" -v b="$burst_p99" -v m="$margin" 'BEGIN {exit !(b > q + m)}'; then
  fail+=("lateness p99 rose from $ref_p99 ms without the burst to $burst_p99 ms during it (margin $margin ms)")
fi

refused=0 all_started=0
rows=()
for kind in animate stream; do
  n_files=0 started=0 n=0 ok=0 others= all_refusals=
  for f in "$work"/burst-$kind-*.json; do
    j=$(cat "$f")
    [ -n "$j" ] || { fail+=("a $kind burst tester printed nothing: $(cat "$f.err")"); continue; }
    n_files=$((n_files + 1))
    started=$((started + $(soak_field calls_started "$j")))
    n=$((n + $(soak_error_count RESOURCE_EXHAUSTED "$j")))
    ok=$((ok + $(soak_field calls_ok "$j")))
    others+=$(soak_errors "$j" | tr ',' '\n' | grep -v RESOURCE_EXHAUSTED | tr -d ' ' | paste -sd, || true)
    all_refusals+="$(soak_field failed_p50_ms "$j") $(soak_field failed_p99_ms "$j") $(soak_field failed_max_ms "$j")"$'\n'
  done
  [ "$ok" = 0 ] || fail+=("$ok $kind burst calls were accepted")
  [ -z "$others" ] || fail+=("$kind burst calls failed otherwise: $others")
  # Per process p50 / p99 / max; the row shows the median p50 and the worst p99 and max.
  read -r p50 p99 pmax < <(sort -g <<<"$all_refusals" | awk 'NF == 3 {a[++n] = $1;
      if ($2 > p) p = $2; if ($3 > m) m = $3} END {printf "%s %s %s\n", a[int((n + 1) / 2)], p, m}')
  awk -v p="$p99" -v g="$refusal_goal_ms" 'BEGIN {exit !(p >= g)}' &&
    fail+=("$kind refusals took p99 $p99 ms (goal < $refusal_goal_ms ms)")
  refused=$((refused + n)) all_started=$((all_started + started))
  rows+=("| $kind | $n_files | $started | $n | $p50 | $p99 | $pmax |")
done
server_refused=$(soak_code_count RESOURCE_EXHAUSTED)
# The server counts a refusal when it makes it; a tester whose duration ends with calls in
# flight cancels them before their status arrives (cut off, not an error). So the server's
# count lies between the testers' refusals and their started calls.
[ "${server_refused:-0}" -ge "$refused" ] && [ "${server_refused:-0}" -le "$all_started" ] ||
  fail+=("the server counted ${server_refused:-none} RESOURCE_EXHAUSTED, the testers $refused of $all_started calls")
drain=$(soak_wait_active_zero 10) || fail+=("lipcart_streams_active is $drain 10 s after the end")
soak_health_and_match "$work" 2>"$work/check.err" || fail+=("after the burst: $(cat "$work/check.err")")
stop_rc=0
lipcart_stop "$server_pid" 10 || stop_rc=$?
server_pid=
[ "$stop_rc" = 0 ] || fail+=("the server exited with status $stop_rc on SIGTERM")

{
  if [ "$storm" = 1 ]; then
    echo "Extra calls past the limit of $limit: a storm, $burst_c at a time restarted at once, up to $burst_n, for $phase s:"
  else
    echo "Extra calls past the limit of $limit: $phase waves of $burst_c calls, one a second:"
  fi
  echo
  echo "| burst RPC | tester processes | calls | RESOURCE_EXHAUSTED | refusal p50 ms (median) | p99 ms (worst) | max ms |"
  echo "|---|---|---|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
  echo
  echo "The $limit open REALTIME streams ($chunk frames/chunk), lateness per phase:"
  echo
  echo "| phase | frames | p50 ms | p99 ms | max ms |"
  echo "|---|---|---|---|---|"
  i=0
  for name in warm-up quiet burst after; do
    echo "| $name | $(win $i frames) | $(win $i p50_ms) | $(win $i p99_ms) | $(win $i max_ms) |"
    i=$((i + 1))
  done
  echo
  echo "open-stream errors: $(soak_errors "$main" | sed 's/^$/none/'); burst p99 - max(quiet, after) p99 =" \
    "$(awk -v q="$ref_p99" -v b="$burst_p99" 'BEGIN {printf "%.2f", b - q}') ms (margin $margin ms);" \
    "server RESOURCE_EXHAUSTED $server_refused; active streams 0 in $drain s"
  # The server's cost of the refusals: its CPU in the burst minus what the open streams
  # alone took at the quiet phase's rate.
  per_refusal_us=$(awk -v b="$cpu_server" -v q0="$cpu_quiet0" -v q1="$cpu_server0" -v p="$phase" \
    -v s="$burst_s" -v n="$refused" -v k="$(getconf CLK_TCK)" \
    'BEGIN {printf "%.0f", (n > 0 ? (b - (q1 - q0) / p * s) / k / n * 1e6 : 0)}')
  secs() { awk -v t="$1" -v k="$(getconf CLK_TCK)" 'BEGIN {printf "%.2f", t / k}'; }
  echo "CPU in the burst ($burst_s s wall on $(nproc) cores; burst testers at nice $storm_nice):" \
    "server $(secs "$cpu_server") s (quiet phase: $(secs $((cpu_server0 - cpu_quiet0))) s in $phase s;" \
    "$per_refusal_us us per refusal above that), open-stream tester $(secs "$cpu_main") s," \
    "everything else (mostly the burst testers) $(secs "$cpu_rest") s"
  echo "start: $uptime_start"
  echo "end:   $uptime_end"
} | tee "$work/summary.md"
if [ ${#fail[@]} -gt 0 ]; then
  printf 'overload: FAIL: %s\n' "${fail[@]}" >&2
  exit 1
fi
echo "overload: PASS"
