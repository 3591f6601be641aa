#!/usr/bin/env bash
# Client faults: clients killed mid-stream, half-closed (or never half-closed) AnimateStream
# calls, client cancels, deadline storms. After each case the server must be healthy (SERVING;
# Animate and AnimateStream of the sample give identical frames, and the same as before the
# faults), and lipcart_streams_active must be back to 0 within 10 s. Every case runs in each
# of R rounds (default 2); the heap in use (lipcart_heap_in_use_bytes) after each case in the
# last round may exceed that after the same case in round 1 by less than 32 bytes per call
# that case finished in between, and the highest of each round likewise over all calls (no
# leak: see the loop below). Idle RSS is reported too, not checked:
# glibc keeps freed memory for reuse, and RSS says nothing about what is still in use.
#
#   tests/soak/faults.sh [--quick] [--streams N] [--rounds R] [--only TEXT] [--build DIR]
#                        [--out DIR]
#
# --only TEXT runs only the cases whose name contains TEXT (e.g. --only cancels --rounds 8).
# --quick (CI): 100 streams, 1 s per case, one round (no leak check); default 500 streams, 5 s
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
# glibc's smallest chunk on 64-bit: losing any allocation on every call's path costs at least this.
leak_bytes_per_call=32
declare -a round_max round_heap
# Per case (its name without the round): heap in use after it in round 1 and in the last
# round, and the calls it finished after round 1, for a per-case bound on a per-call leak.
declare -A case_heap1 case_heap_last case_calls case_order
n_cases=0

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
# Without glibc's per-thread caches (tcache), for this server only: chunks a thread keeps
# for reuse count as in use, and those caches fill slowly over many calls (+120 bytes per
# call at first, still +26 after 900 calls, on a server that loses nothing: flat to within
# 1 byte per call with the cache off), which would read as a leak. LIPCART_FAULTS_TCACHE=1
# keeps it, to show that (docs/reliability.md, client faults).
[ "${LIPCART_FAULTS_TCACHE:-0}" = 1 ] || export GLIBC_TUNABLES=glibc.malloc.tcache_count=0
soak_start_server "$work/server.log" --shutdown-grace 2
unset GLIBC_TUNABLES
server_pid=$LIPCART_PID
uptime_start=$(uptime)
echo "faults: $streams streams per case, ${secs} s per case; server on $ADDR; $uptime_start"

# Server-side outcomes (lipcart_calls_finished_total by code), as CODE=n for nonzero deltas.
codes() { soak_metrics_text | sed -n 's/^lipcart_calls_finished_total{code="\([A-Z_]*\)"} \([0-9.e+]*\)/\1 \2/p' | sort; }
calls_finished() { codes | awk '{s += $2} END {printf "%.0f", s}'; }
sum_codes() { awk '{s += $2} END {printf "%.0f", s}' "$1"; }  # a codes file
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
base_heap=$(soak_metric lipcart_heap_in_use_bytes)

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
  local rss heap
  rss=$(soak_rss_kb "$server_pid")
  heap=$(soak_metric lipcart_heap_in_use_bytes)
  [ "$rss" -gt "${round_max[$round]:-0}" ] && round_max[$round]=$rss
  [ "${heap:-0}" -gt "${round_heap[$round]:-0}" ] && round_heap[$round]=$heap
  local key=${name% (round *)}
  if [ "$round" = 1 ]; then
    case_heap1[$key]=${heap:-0} case_calls[$key]=0 case_order[$key]=$n_cases
    n_cases=$((n_cases + 1))
  else
    case_heap_last[$key]=${heap:-0}
    local prev=${case_calls[$key]:-0}
    case_calls[$key]=$((prev + $(sum_codes "$work/codes.after") - $(sum_codes "$work/codes.before")))
  fi
  rows+=("| $name | \`$shown\` | $outcome | $(code_delta "$work/codes.before" "$work/codes.after") | $drain | $health | $(mb "$((rss * 1024))") | $(((${heap:-0} + 512) / 1024)) |")
  echo "faults: $name: streams 0 after $drain s, health $health"
}
mb() { awk -v b="$1" 'BEGIN {printf "%.1f", b / 1048576}'; }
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
# moves around below it. The heap in use (what malloc has handed out and not had back) does
# not: a leak raises it in every round. So the check compares the highest heap in use after
# any case of the last round with that of the first.
for round in $(seq "$rounds"); do
  round_tag=
  [ "$rounds" -gt 1 ] && round_tag=" (round $round)"
  all_cases
  if [ "$round" = 1 ]; then calls_round1=$(calls_finished); fi
done

end_rss=$(soak_rss_kb "$server_pid")
end_heap=$(soak_metric lipcart_heap_in_use_bytes)
first_rss=${round_max[1]:-0} last_rss=${round_max[$rounds]:-0}
first_heap=${round_heap[1]:-0} last_heap=${round_heap[$rounds]:-0}
if [ "$rounds" -gt 1 ]; then
  if [ "$first_heap" = 0 ]; then
    fail+=("the server reports no lipcart_heap_in_use_bytes (a sanitizer build?), so no leak check")
  else
    later_calls=$(($(calls_finished) - calls_round1))
    per_call=$(awk -v e="$last_heap" -v b="$first_heap" -v n="$later_calls" \
      'BEGIN {printf "%.2f", (n > 0 ? (e - b) / n : 0)}')
    awk -v p="$per_call" -v m=$leak_bytes_per_call 'BEGIN {exit !(p >= m)}' &&
      fail+=("the highest heap in use grew from $(mb "$first_heap") MB in round 1 to $(mb "$last_heap") MB in round $rounds: $per_call bytes per call over $later_calls calls")
    for key in "${!case_order[@]}"; do
      n=${case_calls[$key]:-0}
      [ "$n" -gt 0 ] || continue
      awk -v a="${case_heap1[$key]}" -v b="${case_heap_last[$key]:-0}" -v n="$n" \
        -v m=$leak_bytes_per_call 'BEGIN {exit !((b - a) / n >= m)}' &&
        fail+=("$key: heap in use after it grew by $((${case_heap_last[$key]:-0} - ${case_heap1[$key]})) bytes over its $n calls after round 1")
    done
  fi
fi
stop_rc=0
lipcart_stop "$server_pid" 10 || stop_rc=$?
server_pid=
[ "$stop_rc" = 0 ] || fail+=("the server exited with status $stop_rc on SIGTERM")
uptime_end=$(uptime)

{
  echo "| case | command | client side | server finished (by code) | streams 0 after (s) | healthy, frames match | idle RSS MB | heap in use kB |"
  echo "|---|---|---|---|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
  echo
  echo "$streams streams per case, ${secs} s each, $rounds round(s); after the warm-up load:" \
    "idle RSS $(mb $((base_rss * 1024))) MB, heap in use $(mb "${base_heap:-0}") MB; highest after a case:" \
    "round 1 RSS $(mb $((first_rss * 1024))) MB, heap $(mb "$first_heap") MB; round $rounds RSS" \
    "$(mb $((last_rss * 1024))) MB, heap $(mb "$last_heap") MB; at the end RSS" \
    "$(mb $((end_rss * 1024))) MB, heap $(mb "${end_heap:-0}") MB; heap growth after round 1:" \
    "${per_call:-n/a} bytes per call over ${later_calls:-0} calls; the server stopped with status $stop_rc"
  if [ "$rounds" -gt 1 ] && [ "$first_heap" != 0 ]; then
    echo
    echo "Heap in use after each case, round 1 and round $rounds; the growth over the case's own calls after round 1 bounds a leak on its path (all growth charged to it):"
    echo
    echo "| case | heap after it, round 1 (bytes) | round $rounds | its calls after round 1 | bound, bytes per call |"
    echo "|---|---|---|---|---|"
    for key in "${!case_order[@]}"; do echo "${case_order[$key]}	$key"; done | sort -n | cut -f2- |
      while IFS= read -r key; do
        n=${case_calls[$key]:-0}
        echo "| $key | ${case_heap1[$key]} | ${case_heap_last[$key]:-?} | $n |" \
          "$(awk -v a="${case_heap1[$key]}" -v b="${case_heap_last[$key]:-0}" -v n="$n" \
            'BEGIN {printf "%.1f", (n > 0 ? (b - a) / n : 0)}') |"
      done
  fi
  echo "start: $uptime_start"
  echo "end:   $uptime_end"
} | tee "$work/summary.md"
if [ ${#fail[@]} -gt 0 ]; then
  printf 'faults: FAIL: %s\n' "${fail[@]}" >&2
  exit 1
fi
echo "faults: PASS"
