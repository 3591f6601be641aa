# Shared helpers of the soak, overload, slow-reader and fault scripts (tests/soak/*.sh). Source
# it after tools/lib/server.sh. Every wait is bounded. It defines functions only, plus:
#   soak_bins BUILD_DIR   sets SERVER_BIN and CLIENT_BIN (LIPCART_SERVER_BIN / _CLIENT_BIN win)
#                         and MODEL (the bundled default model).

soak_bins() {
  SERVER_BIN=${LIPCART_SERVER_BIN:-$1/server/lipcart-server}
  CLIENT_BIN=${LIPCART_CLIENT_BIN:-$1/client/lipcart-client}
  MODEL=${LIPCART_SOAK_MODEL:-models/default/model.lcm}
  local b
  for b in "$SERVER_BIN" "$CLIENT_BIN"; do
    [ -x "$b" ] || { echo "$b is missing; build lipcart-server and lipcart-client" >&2; return 1; }
  done
  [ -r "$MODEL" ] || { echo "$MODEL is missing" >&2; return 1; }
}

# soak_copy_bins DIR: copies both binaries into DIR and points SERVER_BIN/CLIENT_BIN there, so
# that a rebuild during a long run cannot replace them under it.
soak_copy_bins() {
  cp "$SERVER_BIN" "$1/lipcart-server" && cp "$CLIENT_BIN" "$1/lipcart-client"
  SERVER_BIN=$1/lipcart-server CLIENT_BIN=$1/lipcart-client
}

# soak_start_server LOG [ARGS...]: lipcart_start with the metrics endpoint on; sets
# LIPCART_PID, LIPCART_PORT, ADDR and METRICS_PORT (waits up to 5 s for the metrics line).
soak_start_server() {
  local log=$1
  shift
  lipcart_start "$log" "$SERVER_BIN" --model "$MODEL" --metrics 127.0.0.1:0 --log-level info "$@" ||
    return 1
  ADDR=127.0.0.1:$LIPCART_PORT
  METRICS_PORT=
  for _ in $(seq 50); do
    METRICS_PORT=$(sed -n 's/.*metrics on .* (port \([0-9][0-9]*\)).*/\1/p' "$log" | head -n1)
    [ -n "$METRICS_PORT" ] && break
    sleep 0.1
  done
  [ -n "$METRICS_PORT" ] || { echo "no metrics port in $log" >&2; return 1; }
  lipcart_wait_serving "$CLIENT_BIN" "$ADDR" || { echo "server not SERVING" >&2; return 1; }
}

# soak_metrics_text: the /metrics page (HTTP/1.0 over bash's /dev/tcp: no curl needed), or
# nothing when it does not answer within 5 s.
soak_metrics_text() {
  timeout 5 bash -c 'exec 3<>"/dev/tcp/127.0.0.1/$0" &&
    printf "GET /metrics HTTP/1.0\r\nHost: localhost\r\n\r\n" >&3 && cat <&3' \
    "$METRICS_PORT" 2>/dev/null | tr -d '\r'
}

# soak_metric NAME: the value of an unlabelled metric (e.g. lipcart_streams_active), or empty
# when the endpoint does not answer.
# (awk reads the whole page: exiting early would SIGPIPE the reader, and with pipefail the
# caller's `x=$(soak_metric ...)` would then end a `set -e` script.)
# (%.0f, not %d: mawk's %d stops at 2^31 - 1.)
soak_metric() { soak_metrics_text | awk -v n="$1" '$1 == n && !f {printf "%.0f", $2; f = 1}'; }

# soak_code_count CODE: lipcart_calls_finished_total{code="CODE"}.
soak_code_count() {
  soak_metrics_text |
    awk -v c="lipcart_calls_finished_total{code=\"$1\"}" '$1 == c && !f {printf "%d", $2; f = 1}'
}

# soak_wait_active_zero SECONDS: polls lipcart_streams_active every 0.1 s; prints the seconds
# it took (0.0 if already 0) and returns 0, or prints the last value and returns 1.
soak_wait_active_zero() {
  local start now a
  start=$(date +%s.%N)
  for _ in $(seq $(($1 * 10))); do
    a=$(soak_metric lipcart_streams_active)
    if [ "$a" = 0 ]; then
      now=$(date +%s.%N)
      awk -v s="$start" -v n="$now" 'BEGIN {printf "%.1f\n", n - s}'
      return 0
    fi
    sleep 0.1
  done
  echo "${a:-no answer}"
  return 1
}

# soak_rss_kb PID: VmRSS in kB (empty if the process is gone).
soak_rss_kb() { awk '/^VmRSS:/ {print $2}' "/proc/$1/status" 2>/dev/null; }

# soak_cpu_ticks PID: user + system CPU time of a process, in clock ticks (getconf CLK_TCK);
# empty (and status 0, so that `set -e -o pipefail` callers go on) if the process is gone.
# (Field 2, the name, may hold blanks: count from its ')'.)
soak_cpu_ticks() {
  local stat
  stat=$(cat "/proc/$1/stat" 2>/dev/null) || return 0
  sed 's/^.*) //' <<<"$stat" | awk '{printf "%.0f\n", $12 + $13}'
}

# soak_busy_ticks: CPU time all cores spent not idle since boot, in clock ticks.
soak_busy_ticks() { awk '$1 == "cpu" {printf "%.0f\n", $2 + $3 + $4 + $7 + $8 + $9}' /proc/stat; }

# soak_load1: the 1-minute load average.
soak_load1() { cut -d' ' -f1 /proc/loadavg; }

# soak_field NAME JSON: a number field of the load tester's JSON report.
# (The per-window objects, which also have a "frames" field, are skipped.)
soak_field() { sed -e 's/"windows": \[[^]]*\], //' -n -e "s/.*\"$1\": \([-0-9.]*\).*/\1/p" <<<"$2"; }

# soak_errors JSON: the report's errors object, without braces ("" when none).
soak_errors() { sed -n 's/.*"errors": {\(.*\)}}/\1/p' <<<"$1"; }

# soak_error_count CODE JSON: calls that failed with CODE (0 if none).
soak_error_count() {
  local n
  n=$(sed -n "s/.*\"errors\": {.*\"$1\": \([0-9]*\).*/\1/p" <<<"$2")
  echo "${n:-0}"
}

# soak_utterance FILE REPEATS: writes an HTK label file of "hello world" (1.36 s) REPEATS
# times over, silences included: a long utterance of real speech for the load tester.
soak_utterance() {
  awk -v reps="$2" 'BEGIN {
      n = split("0 2500000 sil|2500000 3300000 hh|3300000 3900000 ah|3900000 4700000 l|" \
                "4700000 6400000 ow|6400000 7200000 w|7200000 8800000 er|8800000 9600000 l|" \
                "9600000 10600000 d|10600000 13600000 sil", p, "|")
      for (r = 0; r < reps; r++)
        for (i = 1; i <= n; i++) {
          split(p[i], f, " ")
          printf "%d %d %s\n", f[1] + r * 13600000, f[2] + r * 13600000, f[3]
        }
    }' >"$1"
}

# soak_health_and_match: the server is SERVING and a normal Animate of the bundled sample
# returns the same frames as a second identical call (and as `animate` through AnimateStream):
# the server still answers correctly after what was done to it. Returns 1 with a message.
soak_health_and_match() {
  local dir=$1
  "$CLIENT_BIN" health --server "$ADDR" >/dev/null ||
    { echo "health is not SERVING" >&2; return 1; }
  "$CLIENT_BIN" animate --server "$ADDR" --phones models/samples/hello_world.lab \
    --out "$dir/check-unary.csv" >/dev/null || { echo "Animate failed" >&2; return 1; }
  "$CLIENT_BIN" animate --server "$ADDR" --phones models/samples/hello_world.lab --stream \
    --out "$dir/check-stream.csv" >/dev/null || { echo "AnimateStream failed" >&2; return 1; }
  cmp -s "$dir/check-unary.csv" "$dir/check-stream.csv" ||
    { echo "Animate and AnimateStream frames differ" >&2; return 1; }
  if [ -n "${SOAK_REFERENCE_CSV:-}" ]; then
    cmp -s "$dir/check-unary.csv" "$SOAK_REFERENCE_CSV" ||
      { echo "frames differ from those before the test" >&2; return 1; }
  fi
}
