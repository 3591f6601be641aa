#!/usr/bin/env python3
"""An independent C3D reader, written from the C3D User Guide (c3d.org), for lipcart's tests.

It shares no code with lipcart's C++ writer or reader: it parses the 512-byte header block,
walks the parameter section's group and parameter records by their "offset to next" pointers,
and decodes the 3-D data as float (negative POINT:SCALE) or scaled int16 records, with analog
samples skipped. Intel (processor 84) files only, which is what every current tool writes.

As a script: read_c3d.py FILE.c3d [--csv FILE.csv] [--trc FILE.trc] checks that the C3D's
labels, rate, frame count and every coordinate equal the CSV's/TRC's within float precision,
printing a one-line summary, and exits 1 on any mismatch.
"""
import argparse
import struct
import sys

import numpy as np

BLOCK = 512


class C3dError(Exception):
    pass


def _params(data, start):
    """Returns {'GROUP:NAME': (type, dims, raw bytes)} from the parameter section at `start`."""
    if len(data) < start + 4:
        raise C3dError("file ends before the parameter section")
    if data[start + 1] != 0x50:
        raise C3dError("parameter section key byte is %d, not 80" % data[start + 1])
    processor = data[start + 3]
    if processor != 84:
        raise C3dError("processor type %d; this reader reads Intel (84) only" % processor)
    blocks = data[start + 2]
    end = start + BLOCK * blocks
    groups, params = {}, []
    pos = start + 4
    while pos + 2 <= end:
        name_len = abs(struct.unpack_from("<b", data, pos)[0])
        ident = struct.unpack_from("<b", data, pos + 1)[0]
        if name_len == 0 or ident == 0:
            break
        name = data[pos + 2:pos + 2 + name_len].decode("ascii").upper()
        offset_at = pos + 2 + name_len
        (offset,) = struct.unpack_from("<H", data, offset_at)
        if ident < 0:
            groups[-ident] = name
        else:
            p = offset_at + 2
            ptype = struct.unpack_from("<b", data, p)[0]
            ndims = data[p + 1]
            dims = list(data[p + 2:p + 2 + ndims])
            count = int(np.prod(dims)) if dims else 1
            size = count * abs(ptype)
            raw = bytes(data[p + 2 + ndims:p + 2 + ndims + size])
            if len(raw) != size:
                raise C3dError("parameter %s is truncated" % name)
            params.append((ident, name, ptype, dims, raw))
        if offset == 0:
            break
        pos = offset_at + offset
    out = {}
    for ident, name, ptype, dims, raw in params:
        if ident in groups:
            out[groups[ident] + ":" + name] = (ptype, dims, raw)
    return out


def _number(param, index=0):
    ptype, _, raw = param
    fmt = {1: "<B", 2: "<h", 4: "<f"}[ptype]
    return struct.unpack_from(fmt, raw, index * abs(ptype))[0]


def _strings(param):
    ptype, dims, raw = param
    if ptype != -1:
        raise C3dError("expected a character parameter")
    if len(dims) == 1:
        return [raw.decode("ascii").rstrip(" \0")]
    width = dims[0]
    return [raw[i * width:(i + 1) * width].decode("ascii").rstrip(" \0")
            for i in range(int(np.prod(dims[1:])))]


def read_c3d(path):
    """Returns dict(labels, rate, units, frames: array (F, M, 3) float64, NaN = invalid)."""
    data = open(path, "rb").read()
    if len(data) < BLOCK:
        raise C3dError("%s: shorter than the 512-byte header" % path)
    param_block, key = data[0], data[1]
    if key != 0x50:
        raise C3dError("%s: header key byte is %d, not 80" % (path, key))
    (points, analog_per_frame, first, last, _gap, scale, data_start, _analog_samples,
     rate) = struct.unpack_from("<HHHHHfHHf", data, 2)
    params = _params(data, (param_block - 1) * BLOCK)
    if "POINT:USED" in params:
        points = _number(params["POINT:USED"]) & 0xFFFF
    if "POINT:SCALE" in params:
        scale = _number(params["POINT:SCALE"])
    if "POINT:RATE" in params:
        rate = _number(params["POINT:RATE"])
    if "POINT:DATA_START" in params:
        data_start = _number(params["POINT:DATA_START"]) & 0xFFFF
    n_frames = last - first + 1
    if last == 0xFFFF and "TRIAL:ACTUAL_END_FIELD" in params:
        # Long trials: 32-bit frame numbers as two 16-bit words, low word first.
        def word32(p):
            return (_number(p, 0) & 0xFFFF) | ((_number(p, 1) & 0xFFFF) << 16)
        n_frames = (word32(params["TRIAL:ACTUAL_END_FIELD"]) -
                    word32(params["TRIAL:ACTUAL_START_FIELD"]) + 1)
    labels = _strings(params["POINT:LABELS"])[:points] if "POINT:LABELS" in params else []
    units = _strings(params["POINT:UNITS"])[0] if "POINT:UNITS" in params else ""
    word = 4 if scale < 0 else 2
    per_frame = 4 * points + analog_per_frame
    start = (data_start - 1) * BLOCK
    need = start + n_frames * per_frame * word
    if len(data) < need:
        raise C3dError("%s: 3-D data truncated (%d bytes, need %d)" % (path, len(data), need))
    raw = np.frombuffer(data, dtype="<f4" if word == 4 else "<i2",
                        count=n_frames * per_frame, offset=start).reshape(n_frames, per_frame)
    pts = raw[:, :4 * points].reshape(n_frames, points, 4).astype(np.float64)
    if word == 2:
        pts[:, :, :3] *= scale
    invalid = pts[:, :, 3] < 0
    xyz = pts[:, :, :3].copy()
    xyz[invalid] = np.nan
    return {"labels": labels, "rate": rate, "units": units, "frames": xyz}


def read_csv(path):
    lines = open(path).read().splitlines()
    header = lines[0].split(",")
    cols = header[1:]
    names = [c[:-2] for c in cols[0::3]]
    rows = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    return names, rows[:, 0], rows[:, 1:].reshape(len(rows), len(names), 3)


def read_trc(path):
    lines = open(path).read().splitlines()
    values = lines[2].split("\t")
    rate, n_frames, n_markers, units = float(values[0]), int(values[2]), int(values[3]), values[4]
    names = [n for n in lines[3].split("\t")[2:] if n]
    rows = np.array([[float(v) for v in line.split("\t")] for line in lines[5:] if line.strip()])
    return {"rate": rate, "frames": n_frames, "markers": n_markers, "units": units,
            "names": names, "xyz": rows[:, 2:].reshape(len(rows), n_markers, 3)}


def _close(a, b):
    """Float precision: the C3D holds float32; TRC/CSV hold 6 decimals."""
    return np.allclose(a, b, rtol=2e-7, atol=1.5e-6, equal_nan=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("c3d")
    ap.add_argument("--csv")
    ap.add_argument("--trc")
    args = ap.parse_args()
    c = read_c3d(args.c3d)
    f, m = c["frames"].shape[:2]
    problems = []
    if c["units"] != "mm":
        problems.append("POINT:UNITS is %r, expected 'mm'" % c["units"])
    if args.csv:
        names, times, xyz = read_csv(args.csv)
        if names != c["labels"]:
            problems.append("labels differ from the CSV's")
        if xyz.shape != c["frames"].shape:
            problems.append("CSV has %s, C3D %s" % (xyz.shape, c["frames"].shape))
        elif not _close(c["frames"], xyz):
            worst = np.nanmax(np.abs(c["frames"] - xyz))
            problems.append("coordinates differ from the CSV's by up to %g mm" % worst)
        if len(times) > 1 and abs((times[1] - times[0]) * c["rate"] - 1) > 1e-5:
            problems.append("C3D rate %g disagrees with the CSV's time step %g" %
                            (c["rate"], times[1] - times[0]))
    if args.trc:
        t = read_trc(args.trc)
        if t["names"] != c["labels"]:
            problems.append("labels differ from the TRC's")
        if t["frames"] != f or t["markers"] != m:
            problems.append("TRC has %d frames x %d markers, C3D %d x %d" %
                            (t["frames"], t["markers"], f, m))
        elif not _close(c["frames"], t["xyz"]):
            problems.append("coordinates differ from the TRC's by up to %g mm" %
                            np.nanmax(np.abs(c["frames"] - t["xyz"])))
        if abs(np.float32(t["rate"]) - c["rate"]) > 0:
            problems.append("C3D rate %r is not the TRC's %r as a float" % (c["rate"], t["rate"]))
    for p in problems:
        print("read_c3d: " + p, file=sys.stderr)
    print("read_c3d: %s: %d frames x %d markers at %.5f Hz, units %s%s" %
          (args.c3d, f, m, c["rate"], c["units"], "" if problems else ", matches"))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
