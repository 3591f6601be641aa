# Shell helpers for scripts that run a lipcart-server (or the baseline) on loopback.
# Source it; it defines functions only. Every wait is bounded.

# Running and not a zombie (kill -0 succeeds on an exited child that is not yet reaped).
lipcart_alive() { [ -e "/proc/$1/status" ] && ! grep -q '^State:[[:space:]]*Z' "/proc/$1/status"; }

# lipcart_start LOG BINARY [ARGS...]: starts BINARY --listen 127.0.0.1:0 ARGS in the background,
# logging to LOG, and waits up to 10 s for its "listening on ... (port N" line. Sets
# LIPCART_PID and LIPCART_PORT; returns 1 (with the log on stderr) if it exits or never listens.
lipcart_start() {
  local log=$1
  shift
  "$@" --listen 127.0.0.1:0 >"$log" 2>&1 &
  LIPCART_PID=$!
  LIPCART_PORT=
  for _ in $(seq 100); do
    LIPCART_PORT=$(sed -n 's/.*listening on .* (port \([0-9][0-9]*\)[,)].*/\1/p' "$log" | head -n1)
    [ -n "$LIPCART_PORT" ] && return 0
    lipcart_alive "$LIPCART_PID" || break
    sleep 0.1
  done
  echo "$1 exited or did not report a port within 10 s; its log:" >&2
  cat "$log" >&2
  return 1
}

# lipcart_wait_serving CLIENT ADDR: polls `CLIENT health` for up to 5 s.
lipcart_wait_serving() {
  for _ in $(seq 50); do
    "$1" health --server "$2" >/dev/null 2>&1 && return 0
    sleep 0.1
  done
  return 1
}

# lipcart_stop PID SECONDS: SIGTERM, then waits up to SECONDS for the exit; prints nothing and
# returns the process's exit status, or 124 if it is still running (it is then killed).
lipcart_stop() {
  kill -TERM "$1" 2>/dev/null || true
  for _ in $(seq $(($2 * 10))); do
    lipcart_alive "$1" || break
    sleep 0.1
  done
  if lipcart_alive "$1"; then
    kill -KILL "$1" 2>/dev/null || true
    wait "$1" 2>/dev/null || true
    return 124
  fi
  local status=0
  wait "$1" || status=$?
  return "$status"
}
