#!/usr/bin/env bash
# `lipcart-client animate --out X.(json|c3d|gltf|glb)` against a real lipcart-server writes
# byte-for-byte the file `lipcart synth` writes offline (both go through WriteTrackFile).
# Usage: client_exports_match_synth.sh LIPCART_SERVER LIPCART_CLIENT LIPCART SOURCE_DIR
set -euo pipefail
server_bin=$1 client_bin=$2 lipcart_bin=$3 src=$4
model=$src/models/default/model.lcm
phones=$src/tests/web/mab.lab
work=$(mktemp -d /tmp/lipcart-client-exports-XXXXXX)
source "$src/tools/lib/server.sh"
LIPCART_PID=
cleanup() {
  if [ -n "$LIPCART_PID" ]; then
    kill -KILL "$LIPCART_PID" 2>/dev/null || true
    wait "$LIPCART_PID" 2>/dev/null || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  cat "$work/server.log" >&2 || true
  exit 1
}
lipcart_start "$work/server.log" "$server_bin" --model "$model" --log-level info ||
  fail "lipcart-server did not start"
addr=127.0.0.1:$LIPCART_PORT
mkdir -p "$work/synth" "$work/client"
for ext in json c3d gltf glb; do
  "$lipcart_bin" synth --model "$model" --phones "$phones" --out "$work/synth/t.$ext" >/dev/null
  timeout 30 "$client_bin" animate --server "$addr" --phones "$phones" --out "$work/client/t.$ext" \
    >/dev/null || fail "animate .$ext failed"
  cmp "$work/client/t.$ext" "$work/synth/t.$ext" || fail "animate .$ext differs from lipcart synth"
done
if "$client_bin" animate --server "$addr" --phones "$phones" --out "$work/t.xyz" 2>"$work/err"; then
  fail "animate accepted --out t.xyz"
fi
grep -q "unknown extension '.xyz'" "$work/err" || fail "no clear error for .xyz: $(cat "$work/err")"
lipcart_stop "$LIPCART_PID" 10 || fail "server did not stop cleanly"
LIPCART_PID=
echo "client_exports_match_synth: .json .c3d .gltf .glb identical to lipcart synth"
