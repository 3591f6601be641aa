#!/usr/bin/env python3
"""Structural checks of lipcart's glTF 2.0 export, parsed independently of the C++ writer.

check_gltf.py FILE.(gltf|glb) --csv FILE.csv
Parses the .gltf (JSON with a base64 data-URI buffer) or .glb (12-byte header, JSON chunk,
BIN chunk) and checks, against the glTF 2.0 specification's rules and the same run's CSV:
  - asset.version "2.0"; the GLB header's magic, version and total length; chunk types,
    4-byte alignment and padding;
  - every bufferView lies inside its buffer and every accessor inside its bufferView, with
    offsets aligned to the component size; the buffer's byteLength equals the data;
  - accessor min/max equal the stored data (required for POSITION and animation inputs);
  - the time accessor is strictly increasing, starts at 0 and steps by 1 / rate;
  - one node per CSV marker with its name, each with a LINEAR translation channel;
  - the icosahedron's triangles face outwards;
  - sampled translations (every 7th frame, every marker) equal the CSV's mm / 1000.
Prints a summary; exits 1 listing every failed check. (No Khronos glTF-Validator is available
offline, so this script is the check.)
"""
import argparse
import base64
import json
import struct
import sys

import numpy as np

COMPONENT = {5120: ("<i1", 1), 5121: ("<u1", 1), 5122: ("<i2", 2), 5123: ("<u2", 2),
             5125: ("<u4", 4), 5126: ("<f4", 4)}
WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}


class Checker:
    def __init__(self):
        self.problems = []

    def check(self, ok, what):
        if not ok:
            self.problems.append(what)
        return ok


def load(path, c):
    data = open(path, "rb").read()
    if path.lower().endswith(".glb"):
        magic, version, length = struct.unpack_from("<III", data, 0)
        c.check(magic == 0x46546C67, "GLB magic is 0x%08x" % magic)
        c.check(version == 2, "GLB version %d" % version)
        c.check(length == len(data), "GLB length field %d, file %d bytes" % (length, len(data)))
        json_len, json_type = struct.unpack_from("<II", data, 12)
        c.check(json_type == 0x4E4F534A, "first chunk is not JSON")
        c.check(json_len % 4 == 0, "JSON chunk length %d is not a multiple of 4" % json_len)
        doc = json.loads(data[20:20 + json_len].decode("utf-8"))
        at = 20 + json_len
        bin_len, bin_type = struct.unpack_from("<II", data, at)
        c.check(bin_type == 0x004E4942, "second chunk is not BIN")
        c.check(bin_len % 4 == 0, "BIN chunk length %d is not a multiple of 4" % bin_len)
        buf = data[at + 8:at + 8 + bin_len]
        c.check("uri" not in doc["buffers"][0], "GLB buffer 0 has a uri")
        c.check(doc["buffers"][0]["byteLength"] <= bin_len <= doc["buffers"][0]["byteLength"] + 3,
                "BIN chunk %d bytes for a buffer of %d" % (bin_len, doc["buffers"][0]["byteLength"]))
    else:
        doc = json.loads(data.decode("utf-8"))
        uri = doc["buffers"][0]["uri"]
        prefix = "data:application/octet-stream;base64,"
        c.check(uri.startswith(prefix), "buffer uri is not a base64 data URI")
        buf = base64.b64decode(uri[len(prefix):], validate=True)
        c.check(len(buf) == doc["buffers"][0]["byteLength"],
                "buffer byteLength %d, data %d bytes" % (doc["buffers"][0]["byteLength"], len(buf)))
    return doc, buf


def accessor_data(doc, buf, index, c):
    a = doc["accessors"][index]
    v = doc["bufferViews"][a["bufferView"]]
    dtype, size = COMPONENT[a["componentType"]]
    width = WIDTH[a["type"]]
    start = v.get("byteOffset", 0) + a.get("byteOffset", 0)
    nbytes = a["count"] * width * size
    c.check(v.get("byteOffset", 0) + v["byteLength"] <= len(buf),
            "bufferView %d runs past the buffer" % a["bufferView"])
    c.check(a.get("byteOffset", 0) + nbytes <= v["byteLength"],
            "accessor %d runs past its bufferView" % index)
    c.check(start % size == 0, "accessor %d is not aligned to %d bytes" % (index, size))
    arr = np.frombuffer(buf, dtype=dtype, count=a["count"] * width, offset=start)
    arr = arr.reshape(a["count"], width)
    if "min" in a or "max" in a:
        c.check(list(np.float32(a["min"])) == list(arr.min(axis=0).astype(np.float32)),
                "accessor %d min %s, data min %s" % (index, a["min"], arr.min(axis=0)))
        c.check(list(np.float32(a["max"])) == list(arr.max(axis=0).astype(np.float32)),
                "accessor %d max %s, data max %s" % (index, a["max"], arr.max(axis=0)))
    return arr


def read_csv(path):
    lines = open(path).read().splitlines()
    names = [h[:-2] for h in lines[0].split(",")[1::3]]
    rows = np.array([[float(x) for x in line.split(",")] for line in lines[1:]])
    return names, rows[:, 0], rows[:, 1:].reshape(len(rows), len(names), 3)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("gltf")
    ap.add_argument("--csv", required=True)
    args = ap.parse_args()
    c = Checker()
    doc, buf = load(args.gltf, c)
    names, times_csv, xyz = read_csv(args.csv)
    c.check(doc["asset"]["version"] == "2.0", "asset.version is not 2.0")
    for i in range(len(doc["accessors"])):
        accessor_data(doc, buf, i, c)

    prim = doc["meshes"][0]["primitives"][0]
    pos_acc = doc["accessors"][prim["attributes"]["POSITION"]]
    c.check("min" in pos_acc and "max" in pos_acc, "POSITION accessor lacks min/max")
    pos = accessor_data(doc, buf, prim["attributes"]["POSITION"], c).astype(np.float64)
    tri = accessor_data(doc, buf, prim["indices"], c).reshape(-1, 3)
    c.check(prim.get("mode", 4) == 4, "marker mesh is not TRIANGLES")
    c.check(int(tri.max()) < len(pos), "an index is past the vertex count")
    normal = np.cross(pos[tri[:, 1]] - pos[tri[:, 0]], pos[tri[:, 2]] - pos[tri[:, 0]])
    c.check(bool(np.all(np.einsum("ij,ij->i", normal, pos[tri].mean(axis=1)) > 0)),
            "a marker-mesh triangle faces inwards")

    nodes = doc["nodes"]
    roots = doc["scenes"][doc.get("scene", 0)]["nodes"]
    children = [i for r in roots for i in nodes[r].get("children", [])]
    node_names = [nodes[i].get("name") for i in children]
    c.check(node_names == names, "marker node names differ from the CSV's markers")
    c.check(all(nodes[i].get("mesh") == 0 for i in children), "a marker node has no mesh")

    anim = doc["animations"][0]
    by_node = {}
    for ch in anim["channels"]:
        c.check(ch["target"]["path"] == "translation", "a channel is not a translation")
        by_node[ch["target"]["node"]] = anim["samplers"][ch["sampler"]]
    c.check(sorted(by_node) == sorted(children), "not every marker node has one channel")
    inputs = {s["input"] for s in anim["samplers"]}
    c.check(len(inputs) == 1, "samplers do not share one time accessor")
    t_index = inputs.pop()
    t_acc = doc["accessors"][t_index]
    c.check("min" in t_acc and "max" in t_acc, "time accessor lacks min/max")
    t = accessor_data(doc, buf, t_index, c)[:, 0].astype(np.float64)
    c.check(bool(np.all(np.diff(t) > 0)), "times are not strictly increasing")
    c.check(len(t) == len(times_csv), "%d key frames, CSV has %d rows" % (len(t), len(times_csv)))
    c.check(np.allclose(t, times_csv, atol=2e-6), "key-frame times differ from the CSV's")
    worst = 0.0
    for node, sampler in by_node.items():
        c.check(sampler.get("interpolation", "LINEAR") == "LINEAR", "a sampler is not LINEAR")
        m = children.index(node)
        tr = accessor_data(doc, buf, sampler["output"], c).astype(np.float64)
        sample = slice(0, None, 7)
        diff = np.abs(tr[sample] * 1000.0 - xyz[sample, m, :])
        worst = max(worst, float(diff.max()))
        # float32 metres: ~6e-8 relative, plus the CSV's 6 decimals in mm
        c.check(bool(np.all(diff <= 1e-4 + 1e-7 * np.abs(xyz[sample, m, :]))),
                "marker %s translation differs from the CSV by %g mm" % (names[m], diff.max()))
    for p in c.problems:
        print("check_gltf: " + p, file=sys.stderr)
    print("check_gltf: %s: %d nodes, %d key frames, %d accessors; worst sampled translation "
          "error %.2g mm%s" % (args.gltf, len(children), len(t), len(doc["accessors"]), worst,
                              "" if c.problems else ", all checks pass"))
    return 1 if c.problems else 0


if __name__ == "__main__":
    sys.exit(main())
