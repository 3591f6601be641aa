"""A minimal PNG decoder (8-bit RGB/RGBA, non-interlaced: what Chromium's --screenshot writes),
with zlib and numpy only, so the viewer test needs no imaging library."""
import struct
import zlib

import numpy as np


def read_png(path):
    """Returns an (H, W, 3) uint8 array of the image's RGB."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("%s is not a PNG" % path)
    pos, idat, header = 8, [], None
    while pos < len(data):
        (length,) = struct.unpack_from(">I", data, pos)
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
        pos += 12 + length
    width, height, depth, color, _, _, interlace = header
    if depth != 8 or color not in (2, 6) or interlace:
        raise ValueError("%s: unsupported PNG (depth %d, colour type %d, interlace %d)" %
                         (path, depth, color, interlace))
    bpp = 3 if color == 2 else 4
    raw = np.frombuffer(zlib.decompress(b"".join(idat)), dtype=np.uint8)
    stride = width * bpp
    rows = raw.reshape(height, stride + 1)
    out = np.zeros((height, stride), dtype=np.uint8)
    prev = [0] * stride
    for y in range(height):
        kind, line = rows[y, 0], rows[y, 1:]
        if kind == 0:
            cur = line.tolist()
        elif kind == 1:  # Sub: a running sum along the row, per channel
            cur = (np.cumsum(line.reshape(width, bpp).astype(np.int64), axis=0) & 0xFF).ravel().tolist()
        elif kind == 2:
            cur = ((line.astype(np.int32) + np.array(prev, dtype=np.int32)) & 0xFF).tolist()
        elif kind in (3, 4):
            # Average and Paeth depend on the byte to the left: one byte at a time, in plain
            # Python ints (much faster than numpy scalars).
            cur = line.tolist()
            for x in range(stride):
                a = cur[x - bpp] if x >= bpp else 0
                b = prev[x]
                if kind == 3:
                    p = (a + b) >> 1
                else:
                    c = prev[x - bpp] if x >= bpp else 0
                    pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                    p = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                cur[x] = (cur[x] + p) & 0xFF
        else:
            raise ValueError("%s: bad PNG filter %d on row %d" % (path, kind, y))
        out[y] = cur
        prev = cur
    return out.reshape(height, width, bpp)[:, :, :3]
