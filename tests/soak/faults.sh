#!/usr/bin/env bash
# Client faults: clients killed mid-stream, half-closed (or never half-closed) AnimateStream
# calls, client cancels, deadline storms. After each case the server must be healthy (SERVING;
# Animate and AnimateStream of the sample give identical frames, and the same as before the
# faults), and lipcart_streams_active must be back to 0 within 10 s. Every case runs in each
# of R rounds (default 2); the highest idle RSS after a case of the last round must be within
# 10% of that of the first (no leak: a leak grows in every round; see the loop below).
#
#   tests/soak/faults.sh [--quick] [--streams N] [--rounds R] [--only TEXT] [--build DIR]
#                        [--out DIR]
#
# --only TEXT runs only the cases whose name contains TEXT (e.g. --only cancels --rounds 8).
# --quick (CI): 100 streams, 1 s per case, one round (no RSS check); default 500 streams, 5 s
# per case.
set -euo pipefail
cd "$(dirname "$0")/../.."

only= streams=500 secs=5 rounds=2 out= build=${LIPCART_BUILD_DIR:-build}
while [ $# -gt 0 ]; do
  case $1 in
    --quick) streams=100 secs=1 rounds=1; shift ;;
    --rounds) rounds=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    --streams) streams=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "faults.sh: unknown argument '$1' (see the header of $0)" >&2; exit 2 ;;
  esac
done
rss_margin_pct=10
declare -a round_max

source tools/lib/server.sh
source tests/soak/lib.sh
soak_bins "$build"
if [ -n "$out" ]; then mkdir -p "$out"; work=$out; else work=$(mktemp -d); fi
work=$(cd "$work" && pwd)
server_pid= bg=()
cleanup() {
  for p in "${bg[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  [ -n "$server_pid" ] && lipcart_alive "$server_pid" && kill -KILL "$server_pid" 2>/dev/null
  [ -z "$out" ] && rm -rf "$work"
  return 0
}
trap cleanup EXIT

soak_utterance "$work/utterance.lab" 44  # 59.8 s: no call ends by itself during a case
soak_start_server "$work/server.log" --shutdown-grace 2
server_pid=$LIPCART_PID
uptime_start=$(uptime)
echo "faults: $streams streams per case, ${secs} s per case; server on $ADDR; $uptime_start"

# Server-side outcomes (lipcart_calls_finished_total by code), as CODE=n for nonzero deltas.
codes() { soak_metrics_text | sed -n 's/^lipcart_calls_finished_total{code="\([A-Z_]*\)"} \([0-9.e+]*\)/\1 \2/p' | sort; }
code_delta() {  # before-file after-file
  join -a 2 -e 0 -o 0,1.2,2.2 "$1" "$2" |
    awk '{d = $3 - $2; if (d > 0) printf "%s%s %d", (n++ ? ", " : ""), $1, d} END {if (!n) printf "none"}'
}
load() {  # output file, load flags...: the tester against the server, paced long utterance
  "$CLIENT_BIN" load --server "$ADDR" --phones "$work/utterance.lab" --concurrency "$streams" \
    --json "${@:2}" >"$1" 2>"$1.err" || true
}

# The frames every check compares against, taken before any fault.
"$CLIENT_BIN" animate --server "$ADDR" --phones models/samples/hello_world.lab \
  --out "$work/reference.csv" >/dev/null
export SOAK_REFERENCE_CSV=$work/reference.csv

# Warm-up: the same number of ordinary paced streams, ended normally by the tester.
load "$work/warmup.json" --paced --frames-per-chunk 8 --duration "$secs" --ramp 1
soak_wait_active_zero 10 >/dev/null || true
sleep 0.5
base_rss=$(soak_rss_kb "$server_pid")

fail=()
rows=()
# check NAME CLIENT-OUTCOME FLAGS-SHOWN: after a case, the common checks and a table row.
check() {
  local name=$1 outcome=$2 shown=$3 drain health=ok
  drain=$(soak_wait_active_zero 10) || fail+=("$name: lipcart_streams_active is $drain after 10 s")
  if ! soak_health_and_match "$work" 2>"$work/check.err"; then
    health="**no**: $(cat "$work/check.err")"
    fail+=("$name: $(cat "$work/check.err")")
  fi
  codes >"$work/codes.after"
  local rss
  rss=$(soak_rss_kb "$server_pid")
  [ "$rss" -gt "${round_max[$round]:-0}" ] && round_max[$round]=$rss
  rows+=("| $name | \`$shown\` | $outcome | $(code_delta "$work/codes.before" "$work/codes.after") | $drain | $health | $(awk -v k="$rss" 'BEGIN {printf "%.1f", k / 1024}') |")
  echo "faults: $name: streams 0 after $drain s, health $health"
}
# outcome JSON: "N calls: ok A, cut off or cancelled C, errors CODE n, ..." from the report.
outcome() {
  local j e nerr started ok
  j=$(cat "$1")
  [ -n "$j" ] || { echo "tester printed nothing: $(cat "$1.err")"; return; }
  e=$(soak_errors "$j" | tr -d '"' | sed 's/: / /g')
  nerr=$(soak_errors "$j" | grep -o '[0-9][0-9]*' | awk '{s += $1} END {print s + 0}')
  started=$(soak_field calls_started "$j") ok=$(soak_field calls_ok "$j")
  echo "$started calls: ok $ok, cut off or cancelled $((started - ok - nerr)), errors ${e:-none}"
}
# expect_only JSON CODE...: every failed call has one of the codes.
expect_only() {
  local j=$1 name=$2
  shift 2
  local e
  e=$(soak_errors "$(cat "$j")" | tr ',' '\n' | sed 's/[" ]//g; s/:.*//' | sed '/^$/d')
  for c in $e; do
    [[ " $* " == *" $c "* ]] || fail+=("$name: unexpected $c from the server")
  done
}

kill_case() {  # name, flags shown, load flags...: the tester is SIGKILLed mid-stream
  local name=$1 shown=$2
  shift 2
  [[ "$name" == *"$only"* ]] || return 0
  codes >"$work/codes.before"
  "$CLIENT_BIN" load --server "$ADDR" --phones "$work/utterance.lab" --concurrency "$streams" \
    --duration 60 --json "$@" >/dev/null 2>&1 &
  local pid=$!
  bg+=("$pid")
  # Kill it once every stream is open (or after 10 s).
  for _ in $(seq 100); do
    [ "$(soak_metric lipcart_streams_active)" -ge "$streams" ] 2>/dev/null && break
    sleep 0.1
  done
  sleep "$secs"
  local open
  open=$(soak_metric lipcart_streams_active)
  kill -KILL "$pid"
  wait "$pid" 2>/dev/null || true
  check "$name$round_tag" "$open streams open when the tester got SIGKILL" "$shown"
}

case_run() {  # name, expected codes ("-" = none), load flags...
  local name=$1 expect=$2
  shift 2
  [[ "$name" == *"$only"* ]] || return 0
  codes >"$work/codes.before"
  load "$work/case.json" --duration "$secs" "$@"
  [ "$expect" = - ] && expect=
  # shellcheck disable=SC2086
  expect_only "$work/case.json" "$name" $expect
  check "$name$round_tag" "$(outcome "$work/case.json")" "load $*"
}

all_cases() {
  kill_case "SIGKILL, Animate REALTIME" "load --paced --frames-per-chunk 8; kill -9" \
    --paced --frames-per-chunk 8
  kill_case "SIGKILL, AnimateStream never half-closed" \
    "load --stream --half-close never --paced; kill -9" --stream --half-close never --paced
  kill_case "SIGKILL, readers that stopped" "load --paced --stop-reading-after 1; kill -9" \
    --paced --stop-reading-after 1

  case_run "AnimateStream never half-closed, tester cancels at the end" - \
    --stream --half-close never --paced --frames-per-chunk 8
  case_run "AnimateStream never half-closed, 1 s deadline" DEADLINE_EXCEEDED \
    --stream --half-close never --paced --deadline 1
  case_run "AnimateStream half-closed before any message" INVALID_ARGUMENT \
    --stream --half-close before-any-message
  case_run "client cancels each call after 0.2 s" - --paced --cancel-after 0.2
  case_run "deadline storm, 1 ms" "DEADLINE_EXCEEDED RESOURCE_EXHAUSTED" --paced --deadline 0.001
  case_run "deadline storm, 20 ms, AnimateStream" "DEADLINE_EXCEEDED RESOURCE_EXHAUSTED" \
    --stream --paced --deadline 0.02
}

# The cases run $rounds times. glibc keeps freed memory for reuse (and returns some of it now
# and then), so idle RSS rises to the high-water mark of what the cases allocate at once and
# moves around below it; a leak would raise it again in every later round. So the RSS check
# compares the highest idle RSS after any case of the last round with that of the first.
for round in $(seq "$rounds"); do
  round_tag=
  [ "$rounds" -gt 1 ] && round_tag=" (round $round)"
  all_cases
done

end_rss=$(soak_rss_kb "$server_pid")
first_rss=${round_max[1]} last_rss=${round_max[$rounds]}
if [ "$rounds" -gt 1 ] &&
  awk -v e="$last_rss" -v b="$first_rss" -v m=$rss_margin_pct 'BEGIN {exit !(e > b * (1 + m / 100))}'; then
  fail+=("the highest idle RSS grew from $((first_rss / 1024)) MB in round 1 to $((last_rss / 1024)) MB in round $rounds")
fi
stop_rc=0
lipcart_stop "$server_pid" 10 || stop_rc=$?
server_pid=
[ "$stop_rc" = 0 ] || fail+=("the server exited with status $stop_rc on SIGTERM")
uptime_end=$(uptime)

{
  echo "| case | command | client side | server finished (by code) | streams 0 after (s) | healthy, frames match | idle RSS MB |"
  echo "|---|---|---|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
  echo
  echo "$streams streams per case, ${secs} s each, $rounds round(s); idle RSS after the warm-up load:" \
    "$(awk -v k="$base_rss" 'BEGIN {printf "%.1f", k / 1024}') MB; highest after a case: round 1" \
    "$(awk -v k="$first_rss" 'BEGIN {printf "%.1f", k / 1024}') MB, round $rounds" \
    "$(awk -v k="$last_rss" 'BEGIN {printf "%.1f", k / 1024}') MB; at the end" \
    "$(awk -v k="$end_rss" 'BEGIN {printf "%.1f", k / 1024}') MB; the server stopped with status $stop_rc"
  echo "start: $uptime_start"
  echo "end:   $uptime_end"
} | tee "$work/summary.md"
if [ ${#fail[@]} -gt 0 ]; then
  printf 'faults: FAIL: %s\n' "${fail[@]}" >&2
  exit 1
fi
echo "faults: PASS"
