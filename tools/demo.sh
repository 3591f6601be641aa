#!/usr/bin/env bash
# The main job: start lipcart-server on the bundled default model, animate a sample sentence
# with lipcart-client, and check the frames equal the offline `lipcart synth` output.
# If models/default/model.lcm is missing (a trimmed checkout), a small model is trained
# first from a freshly generated reference-speaker corpus.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
build_dir=${BUILD_DIR:-build}
lipcart="$build_dir/tools/lipcart/lipcart"
server="$build_dir/server/lipcart-server"
client="$build_dir/client/lipcart-client"
out="$build_dir/demo"
mkdir -p "$out"

model=models/default/model.lcm
if [ ! -f "$model" ]; then
  model="$out/model.lcm"
  if [ ! -f "$model" ]; then
    rm -rf "$out/corpus"
    "$lipcart" corpus synth --out "$out/corpus" --utterances 200 --seed 1
    "$lipcart" train --corpus "$out/corpus" --out "$model" --name demo
  fi
fi
phones=models/samples/hello_world.lab

# The server, on a free loopback port (port 0); the trap stops it however the script ends.
source tools/lib/server.sh
LIPCART_PID=
stop_server() {
  if [ -n "$LIPCART_PID" ]; then
    kill -KILL "$LIPCART_PID" 2>/dev/null || true
    wait "$LIPCART_PID" 2>/dev/null || true
  fi
}
trap stop_server EXIT
die() {
  echo "demo: $*" >&2
  echo "--- $out/server.log:" >&2
  cat "$out/server.log" >&2 || true
  exit 1
}

lipcart_start "$out/server.log" "$server" --model "$model" || die "lipcart-server did not start"
addr="127.0.0.1:$LIPCART_PORT"
lipcart_wait_serving "$client" "$addr" || die "lipcart-server on $addr is not SERVING after 5 s"
echo "demo: lipcart-server is SERVING on $addr"

"$client" info --server "$addr"
# The offline files go to their own directory under the same name: a .trc names its file.
mkdir -p "$out/offline"
for ext in trc csv; do
  "$client" animate --server "$addr" --phones "$phones" --out "$out/hello_world.$ext"
  "$lipcart" synth --model "$model" --phones "$phones" --out "$out/offline/hello_world.$ext" \
    >/dev/null
  cmp "$out/hello_world.$ext" "$out/offline/hello_world.$ext" ||
    die "the server's .$ext differs from lipcart synth's"
done
echo "demo: the server's frames are byte-identical to offline lipcart synth"

# A graceful stop: SIGTERM, then exit status 0 within 15 s (the drain grace is 10 s).
status=0
lipcart_stop "$LIPCART_PID" 15 || status=$?
LIPCART_PID=
[ "$status" -eq 0 ] || die "lipcart-server exited with status $status after SIGTERM (124: still running after 15 s)"
echo "demo: lipcart-server stopped cleanly (exit 0)"
echo "demo: frames for 'hello world' are in $out/hello_world.trc and $out/hello_world.csv"
