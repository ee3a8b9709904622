#!/usr/bin/env python3
"""make_seeds.py OUT_DIR — seed inputs for fuzz_glb (tests/fuzz/fuzz_glb.cpp): two layout bytes,
then binary data that the layout splits in quarters (positions, indices, key times, key values).
Each seed is valid for its layout (finite positions, indices in range, increasing times, unit
quaternions), so the fuzzer starts from scenes that load and mutates towards the edges."""
import math
import os
import struct
import sys

INDEX_FORMAT = {0: ("B", 1), 1: ("H", 2), 2: ("I", 4)}


def parts(n, value_bytes):
    """fuzz_glb.cpp's Parts: positions and indices n/4 each, key times n/16, values the rest."""
    p = n // 16 * 4
    t = n // 64 * 4
    keys = min(t // 4, (n - 2 * p - t) // value_bytes)
    return p, t, keys


def payload(a, b, n=512):
    rotation, cubic, normalized = a & 4, a & 8, a & 128
    value_size = (8 if normalized else 16) if rotation else 12
    per_key = 3 if cubic else 1
    p, t, keys = parts(n, value_size * per_key)
    pos = []
    for i in range(p // 12):
        pos += [math.cos(i), math.sin(i), 0.1 * i]
    data = struct.pack("<%df" % len(pos), *pos).ljust(p, b"\0")
    fmt, size = INDEX_FORMAT[(a & 3) % 3]
    data += struct.pack("<%d%s" % (p // size, fmt), *[i % (p // 12) for i in range(p // size)])
    data += struct.pack("<%df" % (t // 4), *[0.1 * k for k in range(t // 4)])
    out = []
    for k in range(keys * per_key):
        if rotation:
            angle = 0.3 * k
            out += [0.0, 0.0, math.sin(angle / 2), math.cos(angle / 2)]
        else:
            out += [0.1 * k, 0.0, 0.0]
    if rotation and normalized:
        values = struct.pack("<%dh" % len(out), *[int(round(v * 32767)) for v in out])
    else:
        values = struct.pack("<%df" % len(out), *out)
    data += values
    return bytes([a, b]) + data.ljust(n, b"\0")


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    layouts = [(0, 0), (1, 0), (2, 0), (4, 0), (12, 0), (20, 0), (36, 3), (68, 16), (132, 32),
               (5, 8), (0, 64), (2, 48)]
    for a, b in layouts:
        with open(os.path.join(out, "seed_%03d_%03d" % (a, b)), "wb") as f:
            f.write(payload(a, b))


if __name__ == "__main__":
    main()
