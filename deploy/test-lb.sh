#!/usr/bin/env bash
# Scale-out test without containers: three lipcart-server replicas and nginx (grpc_pass) on
# loopback, driven by the project's load tester and CLI through nginx.
#
#   1. balance: unpaced load through nginx; every replica must serve a fair share of the
#      streams (each replica's lipcart_streams_total).
#   2. kill: paced streams through nginx, then SIGKILL of replica A mid-stream. The failed
#      streams must be exactly the ones A held (its lipcart_streams_active just before the
#      kill); every other stream finishes; new calls (the load tester's restarts and separate
#      `lipcart-client animate` runs) all succeed on the live replicas.
#   3. drain: paced streams, then SIGTERM of replica B. No stream fails, every stream open at
#      the signal finishes, B exits 0 before its grace period ends, and new calls succeed.
#
#   LIPCART_BUILD_DIR=build-b bash deploy/test-lb.sh
#
# LIPCART_BUILD_DIR (default build/) must hold lipcart-server and lipcart-client. Needs nginx
# (deploy/install-deps.sh installs it). About 30 s.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build_dir=${LIPCART_BUILD_DIR:-build}
server_bin="$root/$build_dir/server/lipcart-server"
client="$root/$build_dir/client/lipcart-client"
model="$root/models/default/model.lcm"
short="$root/models/samples/hello_world.lab"   # 1.36 s
sentence="$root/models/refspeaker/labels/s0009.lab"  # 6.04 s, for the paced phases
grace=10  # --shutdown-grace of the replicas, seconds

fail() {
  echo "test-lb: FAIL: $*" >&2
  if [ -n "${tmp:-}" ] && [ -d "$tmp" ]; then
    for f in "$tmp"/replica-*.log "$tmp"/error.log; do
      [ -s "$f" ] && { echo "--- $(basename "$f")" >&2; tail -15 "$f" >&2; }
    done
  fi
  exit 1
}
log() { echo "test-lb: $*"; }

for b in "$server_bin" "$client"; do
  [ -x "$b" ] || fail "$b not built (BUILD_DIR=$build_dir bash tools/build.sh)"
done
nginx_bin=$(command -v nginx || echo /usr/sbin/nginx)
[ -x "$nginx_bin" ] || fail "nginx not installed (bash deploy/install-deps.sh)"

tmp=$(mktemp -d /tmp/lipcart-lb.XXXXXX)
mkdir -p "$tmp/tmp"
pids=()
cleanup() {
  local rc=$? pid deadline
  trap - EXIT
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  deadline=$((SECONDS + 5))
  for pid in "${pids[@]}"; do
    while kill -0 "$pid" 2>/dev/null && [ $SECONDS -lt $deadline ]; do sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
  done
  wait 2>/dev/null || true
  rm -rf "$tmp"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# A loopback port nothing answers on, not yet handed out by this script.
used_ports=" "
free_port() {
  local p
  while :; do
    p=$((20000 + RANDOM % 40000))
    case "$used_ports" in *" $p "*) continue ;; esac
    if ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; then
      used_ports+="$p "
      echo "$p"
      return
    fi
  done
}

# Prometheus text from a replica, over bash's /dev/tcp (no curl needed).
scrape() {
  timeout 5 bash -c 'exec 3<>"/dev/tcp/127.0.0.1/$1" &&
    printf "GET /metrics HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n" >&3 && cat <&3' _ "$1"
}
# metric PORT NAME: the sample's value as an integer.
metric() {
  local v
  v=$(scrape "$1" | awk -v n="$2" '$1 == n { printf "%d\n", $2; exit }') || true
  [ -n "$v" ] || fail "metric $2 missing on 127.0.0.1:$1"
  echo "$v"
}
# json_num FILE KEY, and the sum of the "errors" object of a load report.
json_num() { grep -o "\"$2\": [0-9]*" "$1" | head -1 | awk '{print $2}'; }
json_errors() {
  sed -n 's/.*"errors": {\([^}]*\)}.*/\1/p' "$1" | { grep -o '[0-9][0-9]*' || true; } |
    awk '{ s += $1 } END { print s + 0 }'
}
json_error_codes() { sed -n 's/.*"errors": {\([^}]*\)}.*/\1/p' "$1"; }

wait_healthy() {  # ADDR PID WHAT
  local deadline=$((SECONDS + 30))
  until "$client" health --server "$1" >/dev/null 2>&1; do
    kill -0 "$2" 2>/dev/null || fail "$3 exited during start-up"
    [ $SECONDS -lt $deadline ] || fail "$3 not SERVING on $1 within 30 s"
    sleep 0.2
  done
}

# sum_active IDX...: streams open on the given replicas.
sum_active() {
  local s=0 i
  for i in "$@"; do s=$((s + $(metric "${mport[i]}" lipcart_streams_active))); done
  echo "$s"
}
wait_active() {  # N IDX...: until the replicas hold N streams together
  local want=$1 deadline=$((SECONDS + 10))
  shift
  until [ "$(sum_active "$@")" -eq "$want" ]; do
    [ $SECONDS -lt $deadline ] || fail "replicas $* hold $(sum_active "$@") streams, want $want"
    sleep 0.1
  done
}

# animate_calls N PREFIX: N separate `lipcart-client animate` runs through nginx; prints how
# many succeeded.
animate_calls() {
  local ok=0 k
  for k in $(seq 1 "$1"); do
    if "$client" animate --server "$lb" --phones "$short" --out "$tmp/$2-$k.csv" \
      >>"$tmp/$2.log" 2>&1; then
      ok=$((ok + 1))
    fi
  done
  echo "$ok"
}

# --- start three replicas and nginx -------------------------------------------------------
names=(A B C)
gport=() mport=() rpid=()
for i in 0 1 2; do
  gport[i]=$(free_port)
  mport[i]=$(free_port)
  "$server_bin" --listen "127.0.0.1:${gport[i]}" --metrics "127.0.0.1:${mport[i]}" \
    --model "$model" --shutdown-grace "$grace" --log-level info \
    >"$tmp/replica-${names[i]}.log" 2>&1 &
  rpid[i]=$!
  pids+=("${rpid[i]}")
done
for i in 0 1 2; do
  wait_healthy "127.0.0.1:${gport[i]}" "${rpid[i]}" "replica ${names[i]}"
done

lb_port=$(free_port)
lb="127.0.0.1:$lb_port"
servers=""
for i in 0 1 2; do
  servers+="    server 127.0.0.1:${gport[i]} max_fails=1 fail_timeout=10s;"$'\n'
done
nginx_user=""
[ "$(id -u)" -eq 0 ] && nginx_user="user root;"
PREFIX="$tmp" LISTEN="$lb" NGINX_USER="$nginx_user" SERVERS="${servers%$'\n'}" awk '
  { gsub(/@PREFIX@/, ENVIRON["PREFIX"]); gsub(/@LISTEN@/, ENVIRON["LISTEN"]);
    gsub(/@USER@/, ENVIRON["NGINX_USER"]);
    if ($0 ~ /^@SERVERS@$/) print ENVIRON["SERVERS"]; else print }' \
  deploy/nginx-test.conf >"$tmp/nginx.conf"
"$nginx_bin" -t -q -p "$tmp/" -e "$tmp/error.log" -c "$tmp/nginx.conf" ||
  fail "nginx rejects its configuration"
"$nginx_bin" -p "$tmp/" -e "$tmp/error.log" -c "$tmp/nginx.conf" -g 'daemon off;' &
nginx_pid=$!
pids+=("$nginx_pid")
wait_healthy "$lb" "$nginx_pid" "nginx"
log "replicas A B C on ports ${gport[*]} (metrics ${mport[*]}), nginx on $lb"

# --- 1. balance ---------------------------------------------------------------------------
declare -a before after
for i in 0 1 2; do before[i]=$(metric "${mport[i]}" lipcart_streams_total); done
"$client" load --server "$lb" --concurrency 24 --duration 3 --json >"$tmp/balance.json" ||
  fail "balance load had errors: $(cat "$tmp/balance.json")"
b_started=$(json_num "$tmp/balance.json" calls_started)
b_ok=$(json_num "$tmp/balance.json" calls_ok)
b_err=$(json_errors "$tmp/balance.json")
served=0
share=""
for i in 0 1 2; do
  after[i]=$(metric "${mport[i]}" lipcart_streams_total)
  served=$((served + after[i] - before[i]))
done
for i in 0 1 2; do
  d=$((after[i] - before[i]))
  share+=" ${names[i]}=$d"
  # Round robin gives a third each; a replica below a sixth is not being balanced to.
  [ $((d * 6)) -ge "$served" ] || fail "replica ${names[i]} served $d of $served streams"
done
[ "$b_err" -eq 0 ] || fail "balance: $b_err errors"
[ "$served" -ge "$b_ok" ] && [ "$served" -le "$b_started" ] ||
  fail "balance: replicas saw $served streams, the load tester $b_ok ok of $b_started"
log "balance: $b_started streams started, $b_ok completed, $b_err failed; per replica:$share"

# --- 2. SIGKILL replica A mid-stream -------------------------------------------------------
k_conc=30
"$client" load --server "$lb" --concurrency "$k_conc" --duration 10 --paced \
  --phones "$sentence" --json >"$tmp/kill.json" 2>"$tmp/kill.err" &
load_pid=$!
pids+=("$load_pid")
wait_active "$k_conc" 0 1 2
# Nothing starts or ends until the 6 s utterances finish, so this count is exact.
k_on_a=$(metric "${mport[0]}" lipcart_streams_active)
k_bc_before=$(( $(metric "${mport[1]}" lipcart_streams_total) + $(metric "${mport[2]}" lipcart_streams_total) ))
[ "$k_on_a" -gt 0 ] || fail "replica A held no stream before the kill"
kill -KILL "${rpid[0]}"
wait "${rpid[0]}" 2>/dev/null || true
log "kill: SIGKILL replica A holding $k_on_a of $k_conc open streams"
k_new=12
k_new_ok=$(animate_calls "$k_new" kill-animate)
wait "$load_pid" || true  # exit 1 is expected: the killed streams failed
k_bc_after=$(( $(metric "${mport[1]}" lipcart_streams_total) + $(metric "${mport[2]}" lipcart_streams_total) ))
k_started=$(json_num "$tmp/kill.json" calls_started)
k_ok=$(json_num "$tmp/kill.json" calls_ok)
k_err=$(json_errors "$tmp/kill.json")
[ -n "$k_started" ] || fail "kill: no load report: $(cat "$tmp/kill.err")"
[ "$k_err" -eq "$k_on_a" ] ||
  fail "kill: $k_err streams failed ($(json_error_codes "$tmp/kill.json")), A held $k_on_a"
[ "$k_ok" -ge $((k_conc - k_on_a)) ] ||
  fail "kill: only $k_ok streams completed, $((k_conc - k_on_a)) were on live replicas"
[ "$k_new_ok" -eq "$k_new" ] ||
  fail "kill: $k_new_ok of $k_new new animate calls succeeded: $(tail -3 "$tmp/kill-animate.log")"
# Every call started after the kill (load restarts + animate runs) was served by B or C.
k_after_kill=$((k_started - k_conc + k_new))
[ $((k_bc_after - k_bc_before)) -eq "$k_after_kill" ] ||
  fail "kill: B and C served $((k_bc_after - k_bc_before)) new streams, want $k_after_kill"
log "kill: load $k_started streams started, $k_ok completed, $k_err failed" \
  "($(json_error_codes "$tmp/kill.json")) = the $k_on_a on A; new animate calls $k_new_ok/$k_new ok;" \
  "B+C served all $k_after_kill streams started after the kill"

# --- 3. SIGTERM drain of replica B ----------------------------------------------------------
d_conc=20
"$client" load --server "$lb" --concurrency "$d_conc" --duration 9 --paced \
  --phones "$sentence" --json >"$tmp/drain.json" 2>"$tmp/drain.err" &
load_pid=$!
pids+=("$load_pid")
wait_active "$d_conc" 1 2
d_on_b=$(metric "${mport[1]}" lipcart_streams_active)
[ "$d_on_b" -gt 0 ] || fail "replica B held no stream before the drain"
t_term=$SECONDS
kill -TERM "${rpid[1]}"
d_new=8
d_new_ok=$(animate_calls "$d_new" drain-animate)
deadline=$((SECONDS + grace + 5))
while kill -0 "${rpid[1]}" 2>/dev/null; do
  [ $SECONDS -lt $deadline ] || fail "drain: replica B still running $((grace + 5)) s after SIGTERM"
  sleep 0.1
done
b_rc=0
wait "${rpid[1]}" || b_rc=$?
d_secs=$((SECONDS - t_term))
[ "$b_rc" -eq 0 ] || fail "drain: replica B exited with status $b_rc"
grep -q "shutting down: NOT_SERVING, $d_on_b open streams" "$tmp/replica-B.log" ||
  fail "drain: replica B did not log draining $d_on_b streams"
d_rc=0
wait "$load_pid" || d_rc=$?
d_started=$(json_num "$tmp/drain.json" calls_started)
d_ok=$(json_num "$tmp/drain.json" calls_ok)
d_err=$(json_errors "$tmp/drain.json")
[ -n "$d_started" ] || fail "drain: no load report: $(cat "$tmp/drain.err")"
[ "$d_err" -eq 0 ] && [ "$d_rc" -eq 0 ] ||
  fail "drain: $d_err streams failed ($(json_error_codes "$tmp/drain.json"))"
# Only the streams open at the signal can have completed within the run (the next ones
# start after 6 s and would need 6 s more), so all of them, B's included, completed.
[ "$d_ok" -eq "$d_conc" ] || fail "drain: $d_ok of the $d_conc open streams completed"
[ "$d_new_ok" -eq "$d_new" ] ||
  fail "drain: $d_new_ok of $d_new new animate calls succeeded: $(tail -3 "$tmp/drain-animate.log")"
[ "$d_secs" -lt "$grace" ] || fail "drain: took $d_secs s, the grace period ($grace s) forced it"
log "drain: SIGTERM replica B holding $d_on_b of $d_conc open streams; it exited 0 after" \
  "~$d_secs s; load $d_started streams started, $d_ok completed, $d_err failed;" \
  "new animate calls $d_new_ok/$d_new ok"

kill -0 "${rpid[2]}" 2>/dev/null || fail "replica C died"
echo "test-lb: PASS  balance: $b_started started, $b_ok ok, $b_err failed (${share# }) |" \
  "kill: $k_started started, $k_ok ok, $k_err failed (A held $k_on_a) |" \
  "drain: $d_started started, $d_ok ok, $d_err failed (B held $d_on_b, exit 0 in ~$d_secs s)"
echo "test-lb: 3 passed, 0 failed"
