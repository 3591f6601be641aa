#!/usr/bin/env bash
# A frozen client gives its streams back through keepalive, with no deadline and while it is
# still frozen.
#
#   tests/soak/frozen-client.sh [--streams N] [--build DIR]
#
# N AS_FAST_AS_POSSIBLE calls of a 120 s utterance (5 MB each) with no deadline; 1 s in, the
# client process is stopped (SIGSTOP), so it neither reads its socket nor answers PINGs, and
# the server's writes block: each call holds a --max-streams slot. Two servers:
#   control    --keepalive 60: the streams are still open 5 s after the freeze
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
  [ -n "$load_pid" ] && kill -KILL "$load_pid" 2>/dev/null
  [ -n "$server_pid" ] && lipcart_alive "$server_pid" && kill -KILL "$server_pid" 2>/dev/null
  rm -rf "$work"
  return 0
}
trap cleanup EXIT
soak_utterance "$work/utterance.lab" 88  # 88 x 1.36 s = 119.7 s
fail=()

# run_case NAME SERVER-ARGS...: prints "open-at-freeze seconds-to-zero" (or "... open N").
run_case() {
  local name=$1
  shift
  soak_start_server "$work/server-$name.log" "$@"
  server_pid=$LIPCART_PID
  "$CLIENT_BIN" load --server "$ADDR" --phones "$work/utterance.lab" --concurrency "$streams" \
    --duration 60 --json >"$work/$name.json" 2>"$work/$name.err" &
  load_pid=$!
  sleep 1
  kill -STOP "$load_pid"
  local open t0 a="" waited=""
  open=$(soak_metric lipcart_streams_active || echo "?")
  t0=$(date +%s.%N)
  for _ in $(seq 50); do
    a=$(soak_metric lipcart_streams_active || echo "?")
    if [ "$a" = 0 ]; then
      waited=$(awk -v s="$t0" -v n="$(date +%s.%N)" 'BEGIN {printf "%.1f", n - s}')
      break
    fi
    sleep 0.1
  done
  # Still frozen here: whatever was released, keepalive released it.
  [ -d "/proc/$load_pid" ] && grep -q '^State:.*T' "/proc/$load_pid/status" ||
    fail+=("$name: the client was not stopped throughout")
  if [ "$name" = keepalive ]; then
    [ -n "$waited" ] || fail+=("$name: lipcart_streams_active is $a 5 s after the freeze")
    soak_health_and_match "$work" 2>"$work/check.err" || fail+=("$name: $(cat "$work/check.err")")
  else
    [ -z "$waited" ] || fail+=("$name: streams were released without keepalive; nothing shown")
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
