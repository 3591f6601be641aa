#!/usr/bin/env bash
# A frozen client gives its streams back through keepalive, long before their deadline and
# while it is still frozen.
#
#   tests/soak/frozen-client.sh [--streams N] [--build DIR]
#
# N AS_FAST_AS_POSSIBLE calls of a 120 s utterance (5 MB each) with a deadline of an hour;
# once all N are open, the client process is stopped (SIGSTOP), so it neither reads its socket
# nor answers PINGs, and the server's writes block: each call holds a --max-streams slot. Two
# servers:
#   control    --keepalive 60: the streams open 0.5 s after the freeze (at least N/2; calls
#              whose last frames already fit in the socket buffers finish) are all still
#              open 5 s later
#   keepalive  --keepalive 1 --keepalive-timeout 1: lipcart_streams_active must be 0 within
#              5 s of the freeze, while the client is still stopped; the server then answers
#              health and returns the same frames for Animate and AnimateStream
# Fails otherwise, or if the control released its streams too (then the test shows nothing).
set -euo pipefail
cd "$(dirname "$0")/../.."

streams=20 build=${LIPCART_BUILD_DIR:-build}
while [ $# -gt 0 ]; do
  case $1 in
    --streams) streams=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    *) echo "frozen-client.sh: unknown argument '$1' (see the header of $0)" >&2; exit 2 ;;
  esac
done

source tools/lib/server.sh
source tests/soak/lib.sh
soak_bins "$build"
work=$(mktemp -d)
server_pid= load_pid=
cleanup() {
  [ -n "$load_pid" ] && { kill -KILL "$load_pid" 2>/dev/null || true; }
  # LIPCART_PID: a server whose start-up check failed is not yet in server_pid.
  for pid in "$server_pid" "${LIPCART_PID:-}"; do
    [ -n "$pid" ] && lipcart_alive "$pid" && { kill -KILL "$pid" 2>/dev/null || true; }
  done
  rm -rf "$work"
  return 0
}
trap cleanup EXIT
soak_utterance "$work/utterance.lab" 88  # 88 x 1.36 s = 119.7 s
fail=()

# run_case NAME SERVER-ARGS...: one server and one frozen tester; prints the streams blocked
# at the freeze and how soon they were all gone (or how many were left 5 s later).
run_case() {
  local name=$1
  shift
  soak_start_server "$work/server-$name.log" "$@"
  server_pid=$LIPCART_PID
  "$CLIENT_BIN" load --server "$ADDR" --phones "$work/utterance.lab" --concurrency "$streams" \
    --duration 60 --deadline 3600 --json >"$work/$name.json" 2>"$work/$name.err" &
  load_pid=$!
  local open="" a="" waited="" t0 end
  end=$((SECONDS + 10))
  until [ "$open" = "$streams" ] || [ $SECONDS -ge $end ]; do
    sleep 0.1
    open=$(soak_metric lipcart_streams_active || echo "?")
  done
  if [ "$open" != "$streams" ] || ! kill -STOP "$load_pid" 2>/dev/null; then
    fail+=("$name: $open of $streams streams open 10 s in (client: $(cat "$work/$name.err"))")
    open="?"
  fi
  # Calls whose remaining frames already fit in the socket buffers still finish; the rest
  # are blocked from here on.
  sleep 0.5
  open=$(soak_metric lipcart_streams_active || echo "?")
  t0=$(date +%s.%N)
  end=$((SECONDS + 5))
  while [ $SECONDS -lt $end ]; do
    a=$(soak_metric lipcart_streams_active || echo "?")
    if [ "$a" = 0 ]; then
      waited=$(awk -v s="$t0" -v n="$(date +%s.%N)" 'BEGIN {printf "%.1f", n - s}')
      break
    fi
    sleep 0.1
  done
  # Still frozen here: whatever was released, keepalive released it.
  [ -d "/proc/$load_pid" ] && grep -q '^State:[[:space:]]*T' "/proc/$load_pid/status" ||
    fail+=("$name: the client was not stopped throughout")
  if [ "$name" = keepalive ]; then
    [ "$open" -ge $((streams / 2)) ] 2>/dev/null ||
      fail+=("$name: only $open of $streams streams blocked at the freeze; nothing shown")
    [ -n "$waited" ] || fail+=("$name: lipcart_streams_active is $a 5 s after the freeze")
    soak_health_and_match "$work" 2>"$work/check.err" || fail+=("$name: $(cat "$work/check.err")")
  else
    [ "$a" = "$open" ] && [ "$open" -ge $((streams / 2)) ] 2>/dev/null ||
      fail+=("$name: $a of $open streams open 5 s after the freeze without keepalive; nothing shown")
  fi
  kill -KILL "$load_pid" 2>/dev/null || true
  wait "$load_pid" 2>/dev/null || true
  load_pid=
  lipcart_stop "$server_pid" 10 || fail+=("$name: the server did not stop cleanly")
  server_pid=
  echo "frozen-client: $name: $open streams open at the freeze; $(
    [ -n "$waited" ] && echo "0 open ${waited} s later" || echo "$a still open 5 s later")"
}

run_case control --keepalive 60 --keepalive-timeout 20
run_case keepalive --keepalive 1 --keepalive-timeout 1
if [ ${#fail[@]} -gt 0 ]; then
  printf 'frozen-client: FAIL: %s\n' "${fail[@]}" >&2
  exit 1
fi
echo "frozen-client: PASS"
