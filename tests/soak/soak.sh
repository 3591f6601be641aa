#!/usr/bin/env bash
# Soak: N REALTIME streams for M minutes against the real lipcart-server on loopback.
#
#   tests/soak/soak.sh --streams N (--minutes M | --seconds S) [--chunk F] [--out DIR]
#                      [--build DIR] [--interval S] [--utterance-reps K]
#
# Starts lipcart-server (bundled default model, metrics on) on a free port, runs
# `lipcart-client load --paced` with N calls open at once, each a long utterance ("hello
# world" K times, about a minute; each call restarts as it ends, so N stay open), and samples
# every --interval seconds the server's VmRSS, lipcart_streams_active and the load average into
# DIR/samples.csv. Then it reports errors, frames, lateness p50/p99/max and the RSS growth after
# warm-up: the mean of the last 10% of samples against the mean of the 10% right after
# warm-up (warm-up = the ramp plus one utterance, by when every call slot has restarted once,
# or the first 10% of the run if longer; at most half the run).
#
# Fails (exit 1) when any call failed, the RSS grew by 5% or more, lipcart_streams_active is
# not back to 0 within 10 s of the load's end, the server is not SERVING and answering
# correctly afterwards, or it does not shut down cleanly. Exit 2: bad usage.
set -euo pipefail
cd "$(dirname "$0")/../.."

streams= run_s= chunk=8 out= build=${LIPCART_BUILD_DIR:-build} interval= reps=
while [ $# -gt 0 ]; do
  case $1 in
    --streams) streams=$2; shift 2 ;;
    --minutes) run_s=$(awk -v m="$2" 'BEGIN {printf "%d", m * 60}'); shift 2 ;;
    --seconds) run_s=$2; shift 2 ;;
    --chunk) chunk=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --interval) interval=$2; shift 2 ;;
    --utterance-reps) reps=$2; shift 2 ;;
    *) echo "soak.sh: unknown argument '$1' (see the header of $0)" >&2; exit 2 ;;
  esac
done
if [ -z "$streams" ] || [ -z "$run_s" ] || [ "$run_s" -lt 10 ]; then
  echo "usage: soak.sh --streams N (--minutes M | --seconds S >= 10) [--chunk F] [--out DIR]" >&2
  exit 2
fi
# Defaults scaled to the run: an interval giving >= 20 samples (at most 5 s), an utterance of
# about a minute but at most a quarter of the run (so calls restart during it).
[ -n "$interval" ] || interval=$(awk -v r="$run_s" 'BEGIN {i = r / 20; if (i > 5) i = 5; if (i < 1) i = 1; print i}')
[ -n "$reps" ] || reps=$(awk -v r="$run_s" 'BEGIN {k = int(r / 4 / 1.36); if (k > 44) k = 44; if (k < 1) k = 1; print k}')
utterance_s=$(awk -v k="$reps" 'BEGIN {print k * 1.36}')
# Calls start evenly over one utterance, so their restarts stay spread out as independent
# clients' would, instead of coming in waves.
ramp_s=$utterance_s

source tools/lib/server.sh
source tests/soak/lib.sh
soak_bins "$build"
if [ -n "$out" ]; then mkdir -p "$out"; work=$out; else work=$(mktemp -d); fi
work=$(cd "$work" && pwd)
soak_copy_bins "$work"
server_pid= load_pid= sampler_pid=
cleanup() {
  for p in $sampler_pid $load_pid; do kill "$p" 2>/dev/null || true; done
  [ -n "$server_pid" ] && lipcart_alive "$server_pid" && kill -KILL "$server_pid" 2>/dev/null
  [ -z "$out" ] && rm -rf "$work"
  return 0
}
trap cleanup EXIT

soak_utterance "$work/utterance.lab" "$reps"
max_streams=$((streams * 2 > 4096 ? streams * 2 : 4096))
soak_start_server "$work/server.log" --max-streams "$max_streams" --shutdown-grace 2
server_pid=$LIPCART_PID
uptime_start=$(uptime)
echo "soak: $streams REALTIME streams, $chunk frames/chunk, ${run_s} s, utterance ${utterance_s} s," \
  "ramp ${ramp_s} s, sampling every ${interval} s; server pid $server_pid on $ADDR"
echo "soak: start: $uptime_start"

"$CLIENT_BIN" load --server "$ADDR" --paced --frames-per-chunk "$chunk" --concurrency "$streams" \
  --duration "$run_s" --ramp "$ramp_s" --phones "$work/utterance.lab" --window 60 --json \
  >"$work/load.json" 2>"$work/load.err" &
load_pid=$!
t0=$(date +%s.%N)
echo "t_s,rss_kb,streams_active,load1" >"$work/samples.csv"
(
  while :; do
    t=$(awk -v s="$t0" -v n="$(date +%s.%N)" 'BEGIN {printf "%.1f", n - s}')
    echo "$t,$(soak_rss_kb "$server_pid"),$(soak_metric lipcart_streams_active),$(soak_load1)" \
      >>"$work/samples.csv"
    sleep "$interval"
  done
) &
sampler_pid=$!
load_rc=0
wait "$load_pid" || load_rc=$?
load_pid=
kill "$sampler_pid" 2>/dev/null || true
wait "$sampler_pid" 2>/dev/null || true
sampler_pid=
uptime_end=$(uptime)
echo "soak: end: $uptime_end"

fail=()
json=$(cat "$work/load.json")
if [ "$load_rc" -gt 1 ] || [ -z "$json" ]; then
  fail+=("the load tester exited with status $load_rc: $(cat "$work/load.err")")
fi
drain=$(soak_wait_active_zero 10) || fail+=("lipcart_streams_active is $drain 10 s after the load")
if ! soak_health_and_match "$work" 2>"$work/check.err"; then
  fail+=("after the soak: $(cat "$work/check.err")")
fi
idle_rss=$(soak_rss_kb "$server_pid")
stop_rc=0
lipcart_stop "$server_pid" 10 || stop_rc=$?
server_pid=
[ "$stop_rc" = 0 ] || fail+=("the server exited with status $stop_rc on SIGTERM")

# RSS growth after warm-up, from the samples taken while the load ran.
warm_s=$(awk -v r="$ramp_s" -v u="$utterance_s" -v t="$run_s" \
  'BEGIN {w = r + u; if (w < t / 10) w = t / 10; if (w > t / 2) w = t / 2; print w}')
read -r n_samples base_kb final_kb growth_pct peak_kb < <(awk -F, -v w="$warm_s" -v t="$run_s" '
  NR > 1 && $2 != "" && $1 <= t {n++; ts[n] = $1; r[n] = $2; if ($2 > peak) peak = $2}
  END {
    tail = int(n / 10); if (tail < 1) tail = 1
    for (i = 1; i <= n; i++) {
      if (ts[i] >= w && ts[i] < w + t / 10) {bs += r[i]; bn++}
      if (i > n - tail) {fs += r[i]; fn++}
    }
    if (bn == 0 || fn == 0) {print n, 0, 0, "nan", peak; exit}
    b = bs / bn; f = fs / fn
    printf "%d %.0f %.0f %.2f %d\n", n, b, f, (f - b) / b * 100, peak
  }' "$work/samples.csv")
if [ "$growth_pct" = nan ]; then
  fail+=("too few RSS samples ($n_samples) to measure growth")
elif awk -v g="$growth_pct" 'BEGIN {exit !(g >= 5)}'; then
  fail+=("RSS grew ${growth_pct}% after warm-up (${base_kb} -> ${final_kb} kB; limit 5%)")
fi
max_active=$(awk -F, 'NR > 1 && $3 != "" && $3 > m {m = $3} END {print m + 0}' "$work/samples.csv")

errors=$(soak_errors "$json")
[ -z "$errors" ] || fail+=("calls failed: $errors")
{
  echo "| streams | frames/chunk | run s | calls ok | frames | frames/s | lateness p50 / p99 / max ms | errors | max active | RSS after warm-up -> end MB (growth) | peak RSS MB | active after | idle RSS MB |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  printf '| %s | %s | %s | %s | %s | %s | %s / %s / %s | %s | %s | %.1f -> %.1f (%s%%) | %.1f | 0 in %s s | %.1f |\n' \
    "$streams" "$chunk" "$(soak_field elapsed_s "$json")" "$(soak_field calls_ok "$json")" \
    "$(soak_field frames "$json")" "$(soak_field frames_per_s "$json")" \
    "$(soak_field lateness_p50_ms "$json")" "$(soak_field lateness_p99_ms "$json")" \
    "$(soak_field lateness_max_ms "$json")" "${errors:-none}" "$max_active" \
    "$(awk -v k="$base_kb" 'BEGIN {print k / 1024}')" "$(awk -v k="$final_kb" 'BEGIN {print k / 1024}')" \
    "$growth_pct" "$(awk -v k="$peak_kb" 'BEGIN {print k / 1024}')" "$drain" \
    "$(awk -v k="${idle_rss:-0}" 'BEGIN {print k / 1024}')"
  echo
  echo "warm-up ${warm_s} s; $n_samples samples every ${interval} s in $work/samples.csv"
  echo "start: $uptime_start"
  echo "end:   $uptime_end"
} | tee "$work/summary.md"
if [ ${#fail[@]} -gt 0 ]; then
  printf 'soak: FAIL: %s\n' "${fail[@]}" >&2
  exit 1
fi
echo "soak: PASS"
