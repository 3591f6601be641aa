#!/usr/bin/env bash
# `lipcart-client animate` against a real lipcart-server writes byte-for-byte the files that
# `lipcart synth` writes offline, in every track format (.trc .csv .json .c3d .gltf .glb; both
# go through WriteTrackFile), over Animate and AnimateStream; an unknown --out extension is a
# clear error; with --int16 every value is within the documented quantisation bound.
# Usage: cli_matches_synth.sh LIPCART_SERVER LIPCART_CLIENT LIPCART SOURCE_DIR
set -euo pipefail
server_bin=$1 client_bin=$2 lipcart_bin=$3 src=$4
model=$src/models/default/model.lcm
phones=$src/models/samples/hello_world.lab
work=$(mktemp -d /tmp/lipcart-cli-XXXXXX)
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
  echo "--- server log:" >&2
  cat "$work/server.log" >&2 || true
  exit 1
}

lipcart_start "$work/server.log" "$server_bin" --model "$model" --log-level info ||
  fail "lipcart-server did not start"
addr=127.0.0.1:$LIPCART_PORT
timeout 10 "$client_bin" health --server "$addr" >/dev/null || fail "health is not SERVING"

# One file name in three directories: a .trc names its own file in its first line.
mkdir -p "$work/synth" "$work/client" "$work/stream"
for ext in trc csv json c3d gltf glb; do
  f=hello_world.$ext
  "$lipcart_bin" synth --model "$model" --phones "$phones" --out "$work/synth/$f" >/dev/null
  timeout 30 "$client_bin" animate --server "$addr" --phones "$phones" --out "$work/client/$f" \
    >/dev/null || fail "animate .$ext failed"
  timeout 30 "$client_bin" animate --server "$addr" --phones "$phones" --stream \
    --out "$work/stream/$f" >/dev/null || fail "animate --stream .$ext failed"
  cmp "$work/client/$f" "$work/synth/$f" || fail "animate .$ext differs from lipcart synth"
  cmp "$work/stream/$f" "$work/synth/$f" || fail "animate --stream .$ext differs from lipcart synth"
done

if "$client_bin" animate --server "$addr" --phones "$phones" --out "$work/x.xyz" 2>"$work/err"; then
  fail "animate accepted --out x.xyz"
fi
grep -q "unknown extension '.xyz'" "$work/err" || fail "no clear error for .xyz: $(cat "$work/err")"

# INT16: per chunk and column the error is at most (max - min) / 131070 of that chunk, which
# is no more than the whole column's range / 131070; plus 4.8e-7 |v| for the float32 decode
# and 1e-6 for the two 6-decimal CSV roundings.
timeout 30 "$client_bin" animate --server "$addr" --phones "$phones" --int16 \
  --out "$work/int16.csv" >/dev/null || fail "animate --int16 failed"
awk -F, '
  FNR == 1 { next }
  NR == FNR {
    rows = FNR; for (c = 2; c <= NF; ++c) {
      x = $c + 0; v[FNR, c] = x
      if (FNR == 2 || x < lo[c]) lo[c] = x
      if (FNR == 2 || x > hi[c]) hi[c] = x
    }
    cols = NF; next
  }
  {
    seen = FNR
    if (NF != cols) { print "row " FNR ": " NF " columns, want " cols; bad = 1; exit }
    for (c = 2; c <= NF; ++c) {
      d = ($c + 0) - v[FNR, c]; if (d < 0) d = -d
      a = v[FNR, c]; if (a < 0) a = -a
      bound = (hi[c] - lo[c]) / 131070 + 4.8e-7 * a + 1e-6
      if (d > bound) { print "row " FNR " column " c ": error " d " > bound " bound; bad = 1 }
      if (d > worst) worst = d
    }
  }
  END {
    if (seen != rows) { print "int16 has " seen " rows, synth " rows; bad = 1 }
    if (!bad) printf "int16: %d frames, largest error %.2g mm\n", rows - 1, worst
    exit bad
  }' "$work/synth/hello_world.csv" "$work/int16.csv" || fail "int16 values are outside the bound"

# A clean shutdown: SIGTERM, then exit status 0 within 10 s.
status=0
lipcart_stop "$LIPCART_PID" 10 || status=$?
LIPCART_PID=
[ "$status" -eq 0 ] || fail "lipcart-server exited with status $status after SIGTERM (124: still running after 10 s)"
echo "PASS: lipcart-client animate output is byte-identical to lipcart synth"
