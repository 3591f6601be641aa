#!/usr/bin/env bash
# Slow readers: what a client that reads at a tenth of the frame rate, or stops reading, costs
# the server in memory.
#
#   tests/soak/slow-readers.sh [--streams N] [--hold S] [--chunk F] [--build DIR] [--out DIR]
#
# For each case a fresh lipcart-server starts (glibc keeps freed memory, so cases must not
# share a process), serves one warm-up call, and its VmRSS is the baseline. Then N calls of one
# long utterance (120 s, 7,193 frames, 5.0 MB of FLOAT32 values each) run for S seconds while
# the server's RSS is sampled every 0.25 s:
#   normal    REALTIME, read as frames come (the control; also with the 1.36 s sample)
#   slow-rt   REALTIME, read at 1/10 of the frame rate
#   slow-fast AS_FAST_AS_POSSIBLE, read at 1/10 of the frame rate
#   stop-rt   REALTIME, stop reading after the first chunk
#   stop-fast AS_FAST_AS_POSSIBLE, stop reading after the first chunk
#   frozen-fast AS_FAST_AS_POSSIBLE, and the client process is stopped (SIGSTOP) after 1 s, so
#             it does not even drain its sockets (its "frames read" then include what it read
#             after SIGCONT at the end, so "written, not read" is a lower bound there)
# Reported per stream: (peak RSS - baseline) / N, and the frames the server had written that
# the client had not read (lipcart_frames_sent_total minus the tester's frames, x 696 bytes):
# the data parked in flow-control windows and socket buffers. Fails if any case costs more
# than a quarter of the utterance per stream (an unbounded buffer would cost all of it), a
# call fails, or the streams are not all gone (lipcart_streams_active = 0) 10 s after, with no
# finished call still undelivered (lipcart_streams_finishing = 0). The table also gives
# lipcart_streams_finishing just before the hold ends.
set -euo pipefail
cd "$(dirname "$0")/../.."

streams=200 hold=15 chunk=30 out= build=${LIPCART_BUILD_DIR:-build}
while [ $# -gt 0 ]; do
  case $1 in
    --streams) streams=$2; shift 2 ;;
    --hold) hold=$2; shift 2 ;;
    --chunk) chunk=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "slow-readers.sh: unknown argument '$1' (see the header of $0)" >&2; exit 2 ;;
  esac
done

source tools/lib/server.sh
source tests/soak/lib.sh
soak_bins "$build"
if [ -n "$out" ]; then mkdir -p "$out"; work=$out; else work=$(mktemp -d); fi
work=$(cd "$work" && pwd)
server_pid= sampler_pid=
cleanup() {
  [ -n "$sampler_pid" ] && kill "$sampler_pid" 2>/dev/null
  [ -n "$server_pid" ] && lipcart_alive "$server_pid" && kill -KILL "$server_pid" 2>/dev/null
  [ -z "$out" ] && rm -rf "$work"
  return 0
}
trap cleanup EXIT

reps=88  # 88 x 1.36 s = 119.7 s
soak_utterance "$work/utterance.lab" $reps
utt_frames=$(awk -v k=$reps 'BEGIN {printf "%d", k * 1.36 * 60000 / 1001 + 1}')
frame_bytes=696  # 174 float32 values
utt_bytes=$((utt_frames * frame_bytes))
fail=()
rows=()
uptime_start=$(uptime)
echo "slow-readers: $streams streams per case, ${hold} s each, $chunk frames/chunk," \
  "utterance $utt_frames frames ($((utt_bytes / 1000)) kB); $uptime_start"

run_case() {  # name, load flags...
  local name=$1
  shift
  soak_start_server "$work/server-$name.log" --shutdown-grace 2
  server_pid=$LIPCART_PID
  "$CLIENT_BIN" animate --server "$ADDR" --phones models/samples/hello_world.lab \
    --out "$work/warm.csv" >/dev/null
  sleep 0.5
  local base sent0
  base=$(soak_rss_kb "$server_pid")
  sent0=$(soak_metric lipcart_frames_sent_total)
  echo "$base" >"$work/peak"
  (
    while :; do
      r=$(soak_rss_kb "$server_pid")
      [ -n "$r" ] && [ "$r" -gt "$(cat "$work/peak")" ] && echo "$r" >"$work/peak"
      sleep 0.25
    done
  ) &
  sampler_pid=$!
  # The tester cancels the calls when the hold ends; read the server's counter just before.
  "$CLIENT_BIN" load --server "$ADDR" --phones "${UTTERANCE:-$work/utterance.lab}" --concurrency "$streams" \
    --duration "$hold" --frames-per-chunk "$chunk" --json "$@" >"$work/$name.json" 2>"$work/$name.err" &
  local load_pid=$!
  if [ "${FREEZE:-0}" = 1 ]; then
    # The whole client process stops (SIGSTOP) 1 s in: it no longer reads its sockets, so
    # TCP and HTTP/2 flow control push back on the server.
    sleep 1
    kill -STOP "$load_pid"
    sleep "$(awk -v h="$hold" 'BEGIN {print h - 1.5}')"
  else
    sleep "$(awk -v h="$hold" 'BEGIN {print h - 0.5}')"
  fi
  local sent1 finishing
  sent1=$(soak_metric lipcart_frames_sent_total)
  finishing=$(soak_metric lipcart_streams_finishing || echo "?")
  [ "${FREEZE:-0}" = 1 ] && kill -CONT "$load_pid"
  local rc=0
  wait "$load_pid" || rc=$?
  kill "$sampler_pid" 2>/dev/null || true
  wait "$sampler_pid" 2>/dev/null || true
  sampler_pid=
  local j peak drain
  j=$(cat "$work/$name.json")
  peak=$(cat "$work/peak")
  [ "$rc" -le 1 ] && [ -n "$j" ] || fail+=("$name: the tester exited with $rc: $(cat "$work/$name.err")")
  [ -z "$(soak_errors "$j")" ] || fail+=("$name: calls failed: $(soak_errors "$j")")
  drain=$(soak_wait_active_zero 10) || fail+=("$name: lipcart_streams_active is $drain 10 s after")
  local left i
  for i in $(seq 20); do  # reactors are deleted just after their streams end: up to 2 s
    left=$(soak_metric lipcart_streams_finishing || echo "?")
    [ "$left" = 0 ] && break
    sleep 0.1
  done
  [ "$left" = 0 ] || fail+=("$name: lipcart_streams_finishing is $left 2 s after the streams ended")
  soak_health_and_match "$work" 2>"$work/check.err" || fail+=("$name: $(cat "$work/check.err")")
  lipcart_stop "$server_pid" 10 || fail+=("$name: the server did not stop cleanly")
  server_pid=
  # Frames read by the clients by then: the tester's total, minus what arrived in the last
  # 0.5 s (at most the read rate), is close enough for a backlog in the hundreds of frames.
  local read_frames per_stream_kb parked_frames parked_kb
  read_frames=$(soak_field frames "$j")
  per_stream_kb=$(awk -v p="$peak" -v b="$base" -v n="$streams" 'BEGIN {printf "%.1f", (p - b) / n}')
  parked_frames=$(awk -v s0="$sent0" -v s1="$sent1" -v r="$read_frames" -v n="$streams" \
    'BEGIN {d = (s1 - s0 - r) / n; if (d < 0) d = 0; printf "%.0f", d}')
  parked_kb=$(awk -v f="$parked_frames" -v b=$frame_bytes 'BEGIN {printf "%.1f", f * b / 1000}')
  awk -v k="$per_stream_kb" -v u="$utt_bytes" 'BEGIN {exit !(k * 1024 > u / 4)}' &&
    fail+=("$name: $per_stream_kb kB per stream is over a quarter of the utterance")
  rows+=("| $name | $* | $streams | $(awk -v b="$base" 'BEGIN {printf "%.1f", b / 1024}') | $(awk -v p="$peak" 'BEGIN {printf "%.1f", p / 1024}') | **$per_stream_kb** | $(awk -v r="$read_frames" -v n="$streams" 'BEGIN {printf "%.0f", r / n}') | $parked_frames ($parked_kb kB) | $finishing | $drain |")
  echo "slow-readers: $name done: $per_stream_kb kB/stream"
}

# The control twice: the 120 s utterance (880 phones) and the 1.36 s sample (10 phones), which
# separates the cost per call from the cost per phone of the synthesis stream.
UTTERANCE=models/samples/hello_world.lab run_case normal-1.36s --paced
run_case normal --paced
run_case slow-rt --paced --read-fraction 0.1
run_case slow-fast --read-fraction 0.1
run_case stop-rt --paced --stop-reading-after 1
run_case stop-fast --stop-reading-after 1
FREEZE=1 run_case frozen-fast
uptime_end=$(uptime)

{
  echo "| case | load flags | streams | baseline RSS MB | peak RSS MB | RSS per stream kB | frames read per stream | written, not read, per stream | finishing at the hold's end | active 0 after (s) |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
  echo
  echo "utterance: $utt_frames frames, $((utt_bytes / 1000)) kB per stream if buffered whole; ${hold} s per case"
  echo "start: $uptime_start"
  echo "end:   $uptime_end"
} | tee "$work/summary.md"
if [ ${#fail[@]} -gt 0 ]; then
  printf 'slow-readers: FAIL: %s\n' "${fail[@]}" >&2
  exit 1
fi
echo "slow-readers: PASS"
