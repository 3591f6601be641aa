#!/usr/bin/env bash
# Builds deploy/Dockerfile with podman and checks the image end to end on this machine:
# health through the project's client (from the host and through the image's HEALTHCHECK),
# one sentence animated through the container and compared byte for byte with the offline
# tool, the metrics endpoint, the non-root user, a read-only root filesystem, and a clean
# exit 0 on SIGTERM.
#
# No Docker engine and no Docker Hub: the base image is a debootstrap'ed Debian 12 imported
# into podman (see the Dockerfile's BASE_IMAGE argument); podman runs with runc, vfs storage
# and its configuration in a temporary directory, which is removed afterwards.
#
#   LIPCART_BUILD_DIR=build-b bash deploy/test-image.sh
#
# LIPCART_BUILD_DIR (default build/) must hold a built lipcart-client and lipcart: the host
# side of the checks.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build_dir=${LIPCART_BUILD_DIR:-build}
client="$root/$build_dir/client/lipcart-client"
offline="$root/$build_dir/tools/lipcart/lipcart"
image=localhost/lipcart:test
base=localhost/debian:bookworm
sentence=models/refspeaker/labels/s0001.lab

fail() { echo "test-image: FAIL: $*" >&2; exit 1; }
log() { echo "test-image: $*"; }
checks=0  # checks passed, for the closing line
passed() { checks=$((checks + 1)); log "$*"; }
[ "$(id -u)" -eq 0 ] || fail "needs root (rootful podman with vfs storage)"

t_start=$SECONDS
bash deploy/install-container-deps.sh

tmp=$(mktemp -d /tmp/lipcart-image.XXXXXX)
container=""
cleanup() {
  local rc=$?
  if [ -n "$container" ]; then podman rm -f -t 0 "$container" >/dev/null 2>&1 || true; fi
  # The images live in this run's vfs storage (a few GB): removing it removes them.
  rm -rf "$tmp"
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

cat >"$tmp/containers.conf" <<CONF
[containers]
default_ulimits = ["nofile=20000:20000", "nproc=32768:32768"]
[engine]
runtime = "runc"
cgroup_manager = "cgroupfs"
events_logger = "file"
CONF
cat >"$tmp/storage.conf" <<CONF
[storage]
driver = "vfs"
graphroot = "$tmp/storage"
runroot = "$tmp/run"
CONF
export CONTAINERS_CONF="$tmp/containers.conf" CONTAINERS_STORAGE_CONF="$tmp/storage.conf"

# The Debian mirror this machine's apt uses, read now and never written into a file.
debian_mirror() {
  local f
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -e "$f" ] || continue
    # deb822 stanzas: the first URIs of a stanza whose Suites has plain "bookworm".
    awk 'BEGIN{RS=""} /(^|\n)Suites:[^\n]*[ \t]bookworm([ \t]|\n|$)/ {
           if (match($0, /URIs:[ \t]*[^ \t\n]+/)) { u=substr($0,RSTART,RLENGTH); sub(/URIs:[ \t]*/,"",u); print u; exit } }' "$f"
  done
  cat /etc/apt/sources.list /etc/apt/sources.list.d/*.list 2>/dev/null |
    awk '$1=="deb" && $3=="bookworm" {for (i=2;i<=NF;i++) if ($i ~ /^[a-z]+:\/\//) {print $i; exit}}' || true
}
mirror=$(debian_mirror | head -1) || true
[ -n "$mirror" ] || fail "no bookworm mirror found in /etc/apt/sources.list{,.d}"
log "Debian mirror from apt sources: $mirror"

t0=$SECONDS
debootstrap --variant=minbase bookworm "$tmp/rootfs" "$mirror" >"$tmp/debootstrap.log" 2>&1 ||
  { tail -20 "$tmp/debootstrap.log" >&2; fail "debootstrap"; }
# As Debian's official images: no package cache or lists (the Dockerfile runs apt-get update).
rm -rf "$tmp/rootfs"/var/cache/apt/archives/*.deb "$tmp/rootfs"/var/lib/apt/lists/*
tar -C "$tmp/rootfs" -c . | podman import - "$base" >/dev/null
rm -rf "$tmp/rootfs"
t_base=$((SECONDS - t0))
log "base image $base imported in ${t_base} s"

t0=$SECONDS
podman build --format docker --build-arg BASE_IMAGE="$base" --build-arg BUILD_JOBS=2 \
  -t "$image" -f deploy/Dockerfile . >"$tmp/build.log" 2>&1 ||
  { tail -40 "$tmp/build.log" >&2; fail "podman build"; }
t_build=$((SECONDS - t0))
size_bytes=$(podman image inspect --format '{{.Size}}' "$image")
size_mb=$(awk -v b="$size_bytes" 'BEGIN{printf "%.1f", b/1e6}')
base_mb=$(awk -v b="$(podman image inspect --format '{{.Size}}' "$base")" 'BEGIN{printf "%.1f", b/1e6}')
passed "built $image in ${t_build} s: ${size_mb} MB (base ${base_mb} MB)"

user=$(podman image inspect --format '{{.Config.User}}' "$image")
[ -n "$user" ] && [ "${user%%:*}" != "0" ] && [ "${user%%:*}" != "root" ] || fail "image runs as '$user'"
podman image inspect --format '{{json .Config.Healthcheck}}' "$image" | grep -q lipcart-client ||
  fail "image has no HEALTHCHECK with lipcart-client (built without --format docker?)"
passed "image config: user $user, HEALTHCHECK runs lipcart-client"

# The host side of the checks: the project's client and offline tool.
for b in "$client" "$offline"; do
  [ -x "$b" ] || fail "$b not built (BUILD_DIR=$build_dir bash tools/build.sh)"
done

# Free loopback ports: a port nothing answers on.
free_port() {
  local p
  while :; do
    p=$((20000 + RANDOM % 40000))
    (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null || { echo "$p"; return; }
  done
}
grpc_port=$(free_port)
metrics_port=$(free_port)
[ "$grpc_port" != "$metrics_port" ] || metrics_port=$(free_port)

container=lipcart-test-$$
# --read-only: as under Kubernetes' readOnlyRootFilesystem; configuration only through env.
# Without systemd podman cannot schedule the HEALTHCHECK (it says so on stderr, kept in
# run.err); the check is run once below by hand.
podman run -d --name "$container" --network host --read-only \
  -e LIPCART_LISTEN="127.0.0.1:$grpc_port" -e LIPCART_METRICS="127.0.0.1:$metrics_port" \
  "$image" >/dev/null 2>"$tmp/run.err" || { cat "$tmp/run.err" >&2; fail "podman run"; }
log "container $container on 127.0.0.1:$grpc_port (metrics $metrics_port)"

deadline=$((SECONDS + 60))
until "$client" health --server "127.0.0.1:$grpc_port" >/dev/null 2>&1; do
  if [ "$(podman inspect --format '{{.State.Running}}' "$container")" != "true" ]; then
    podman logs "$container" >&2 || true
    fail "container exited before becoming healthy"
  fi
  [ $SECONDS -lt $deadline ] || { podman logs "$container" >&2; fail "not SERVING within 60 s"; }
  sleep 0.5
done
health=$("$client" health --server "127.0.0.1:$grpc_port")
passed "health from the host: $health"
podman healthcheck run "$container" >/dev/null 2>&1 || fail "the image's HEALTHCHECK failed"
passed "the image's HEALTHCHECK (lipcart-client inside the container): healthy"
uid=$(podman exec "$container" id -u)
[ "$uid" != "0" ] || fail "server runs as root"
passed "the server runs as uid $uid on a read-only root filesystem"

"$client" info --server "127.0.0.1:$grpc_port" >"$tmp/info.txt" || fail "info"
grep -q lipcart-default "$tmp/info.txt" || fail "default model not loaded: $(cat "$tmp/info.txt")"
passed "info: the default model lipcart-default is loaded from /models"
# Same file name in three directories: a TRC header holds the file's name.
name=$(basename "$sentence" .lab)
mkdir -p "$tmp/served" "$tmp/streamed" "$tmp/offline"
server=(--server "127.0.0.1:$grpc_port" --phones "$sentence")
"$client" animate "${server[@]}" --out "$tmp/served/$name.trc" >"$tmp/animate.txt" ||
  fail "animate through the container"
"$client" animate "${server[@]}" --out "$tmp/streamed/$name.trc" --stream >/dev/null ||
  fail "animate --stream through the container"
"$offline" synth --model models/default/model.lcm --phones "$sentence" \
  --out "$tmp/offline/$name.trc" >/dev/null || fail "offline synth"
for how in served streamed; do
  cmp -s "$tmp/$how/$name.trc" "$tmp/offline/$name.trc" ||
    fail "$how frames differ from lipcart synth's"
done
log "animate $sentence: $(cat "$tmp/animate.txt")"
passed "Animate and AnimateStream through the container: byte-identical to lipcart synth"

metrics=$(curl -fsS "http://127.0.0.1:$metrics_port/metrics") || fail "metrics endpoint"
streams=$(awk '$1=="lipcart_streams_total"{print $2}' <<<"$metrics")
[ "${streams%.*}" -ge 2 ] 2>/dev/null || fail "lipcart_streams_total is '$streams', want >= 2"
passed "metrics: lipcart_streams_total $streams"

t0=$SECONDS
podman stop -t 15 "$container" >/dev/null 2>>"$tmp/run.err"
exit_code=$(podman inspect --format '{{.State.ExitCode}}' "$container")
[ "$exit_code" = "0" ] || { podman logs "$container" >&2; fail "exit status $exit_code after SIGTERM"; }
podman logs "$container" 2>&1 | grep -q "shutting down" || fail "no drain logged on SIGTERM"
passed "SIGTERM: drained and exited 0 in $((SECONDS - t0)) s"

echo "test-image: PASS  image ${size_mb} MB (base ${base_mb} MB), base import ${t_base} s," \
  "image build ${t_build} s, whole test $((SECONDS - t_start)) s"
echo "test-image: $checks passed, 0 failed"
