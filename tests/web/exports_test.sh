#!/usr/bin/env bash
# The C3D and glTF exports of one `lipcart synth` run, checked by independent Python readers
# (tests/web/read_c3d.py, tests/web/check_gltf.py) and, for glTF, by three.js's GLTFLoader in
# Node (tests/web/gltf_three_check.mjs; needs client/web/node_modules, from install-deps)
# against the .trc/.csv of the same run.
# Also checks that read_c3d.py catches a single changed coordinate, so a pass means something.
# Usage: exports_test.sh LIPCART SOURCE_DIR PYTHON3
set -euo pipefail
lipcart=$1 src=$2 py=$3
work=$(mktemp -d /tmp/lipcart-exports-XXXXXX)
trap 'rm -rf "$work"' EXIT
for lab in "$src/models/samples/hello_world.lab" "$src/tests/web/mab.lab"; do
  stem=$(basename "$lab" .lab)
  for ext in trc csv c3d gltf glb; do
    "$lipcart" synth --phones "$lab" --out "$work/$stem.$ext" >/dev/null
  done
  "$py" "$src/tests/web/read_c3d.py" "$work/$stem.c3d" --csv "$work/$stem.csv" --trc "$work/$stem.trc"
  for ext in gltf glb; do
    "$py" "$src/tests/web/check_gltf.py" "$work/$stem.$ext" --csv "$work/$stem.csv"
    if command -v node >/dev/null && [ -d "$src/client/web/node_modules/three" ]; then
      node "$src/tests/web/gltf_three_check.mjs" "$src/client/web" "$work/$stem.$ext" \
        "$work/$stem.csv"
    elif [ -n "${CI:-}" ]; then
      echo "FAIL: node or client/web/node_modules missing (deploy/install-deps.sh)" >&2
      exit 1
    else
      echo "exports_test: three.js check skipped (no node or client/web/node_modules)"
    fi
  done
done
# More than 65535 frames (70.6 s at 1000 Hz, one marker): the header's 16-bit frame fields
# saturate and the Python reader must take the frame range from TRIAL:ACTUAL_END_FIELD.
"$py" - "$work/long.lab" <<'PY'
import sys
t, lines = 0, []
for p, d in [("sil", 3000000)] + [("m", 800000), ("aa", 2000000), ("b", 800000), ("aa", 2000000)] * 125 + [("sil", 3000000)]:
    lines.append("%d %d %s" % (t, t + d, p))
    t += d
open(sys.argv[1], "w").write("\n".join(lines) + "\n")
PY
for ext in c3d csv; do
  "$lipcart" synth --phones "$work/long.lab" --rate 1000 --marker LowerLipInnerCenter \
    --out "$work/long.$ext" >/dev/null
done
"$py" "$src/tests/web/read_c3d.py" "$work/long.c3d" --csv "$work/long.csv"
# Blender's own glTF importer, when Blender is installed (it is not in install-deps: ~80
# packages; `apt-get install blender` adds it). docs/viewer.md records a run.
if command -v blender >/dev/null; then
  for ext in glb; do  # the .gltf container is covered by the two checks above (Blender: ~3 s a run)
    timeout 120 blender -b --factory-startup --python-exit-code 1 \
      -P "$src/tests/web/blender_import_check.py" -- "$work/mab.$ext" "$work/mab.csv" \
      >"$work/blender.log" 2>&1 || { cat "$work/blender.log" >&2; exit 1; }
    grep "^blender_import_check:" "$work/blender.log"
  done
fi
# A track 1.8 mm away (--gain 1.2) must fail every glTF check against the --gain 1 CSV.
"$lipcart" synth --phones "$src/tests/web/mab.lab" --gain 1.2 --out "$work/gain.glb" >/dev/null
if "$py" "$src/tests/web/check_gltf.py" "$work/gain.glb" --csv "$work/mab.csv" 2>/dev/null >&2; then
  echo "FAIL: check_gltf.py accepted a different track" >&2
  exit 1
fi
if command -v node >/dev/null && [ -d "$src/client/web/node_modules/three" ] &&
  node "$src/tests/web/gltf_three_check.mjs" "$src/client/web" "$work/gain.glb" \
    "$work/mab.csv" >/dev/null 2>&1; then
  echo "FAIL: gltf_three_check.mjs accepted a different track" >&2
  exit 1
fi
if command -v blender >/dev/null &&
  timeout 120 blender -b --factory-startup --python-exit-code 1 \
    -P "$src/tests/web/blender_import_check.py" -- "$work/gain.glb" "$work/mab.csv" \
    >/dev/null 2>&1; then
  echo "FAIL: blender_import_check.py accepted a different track" >&2
  exit 1
fi
# One coordinate of frame 3 moved by 0.01 mm: the reader must report a mismatch.
"$py" - "$work/mab.c3d" "$work/bad.c3d" <<'PY'
import struct, sys
data = bytearray(open(sys.argv[1], "rb").read())
(start,) = struct.unpack_from("<H", data, 16)
at = (start - 1) * 512 + 3 * 58 * 16 + 5 * 16 + 4
struct.pack_into("<f", data, at, struct.unpack_from("<f", data, at)[0] + 0.01)
open(sys.argv[2], "wb").write(data)
PY
if "$py" "$src/tests/web/read_c3d.py" "$work/bad.c3d" --csv "$work/mab.csv" 2>/dev/null; then
  echo "FAIL: read_c3d.py accepted a C3D with a changed coordinate" >&2
  exit 1
fi
echo "exports_test: C3D, glTF and GLB match the TRC/CSV; a changed coordinate and a different track are caught"
