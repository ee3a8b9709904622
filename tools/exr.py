"""exr.py — a small reader of scanline OpenEXR files, enough for drt's own output (docs/conventions.md,
"Output": scanline, RGBA, 32-bit float, written by OpenEXR with its default ZIP compression).

Handles NO, ZIPS (1 line per block) and ZIP (16 lines per block) compression and HALF, FLOAT
and UINT channels; anything else (tiles, PIZ, multi-part, deep data) is refused with a clear
error. Decoding follows the OpenEXR file layout document ("OpenEXR File Layout", sections
Header, Offset Tables, Scan Line Blocks) and the ZIP codec of OpenEXR's ImfZip.cpp: zlib,
then undo the byte predictor (d[i] = d[i-1] + d[i] - 128), then de-interleave (the first half
of the bytes are the even positions, the second half the odd ones).

    import exr
    rgba = exr.read("image.exr")   # numpy float32 array, shape (height, width, 4), row 0 top

Run as a script (python3 tools/exr.py IMAGE.exr) it prints the size, the channels and the
mean of each.
"""
import struct
import sys
import zlib

import numpy as np

_COMPRESSION_LINES = {0: 1, 2: 1, 3: 16}  # NO, ZIPS, ZIP: scanlines per block
_PIXEL_TYPES = {0: ("<u4", 4), 1: ("<f2", 2), 2: ("<f4", 4)}  # UINT, HALF, FLOAT


class ExrError(Exception):
    pass


def _cstring(data, pos):
    end = data.index(b"\0", pos)
    return data[pos:end].decode("latin-1"), end + 1


def _header(data):
    if data[:4] != b"\x76\x2f\x31\x01":
        raise ExrError("not an OpenEXR file (bad magic number)")
    version = struct.unpack_from("<I", data, 4)[0]
    if version & 0xFF != 2:
        raise ExrError("unsupported OpenEXR version %d" % (version & 0xFF))
    if version & 0x200:
        raise ExrError("tiled OpenEXR files are not supported")
    if version & 0x1800:
        raise ExrError("multi-part or deep OpenEXR files are not supported")
    pos = 8
    attrs = {}
    while data[pos] != 0:
        name, pos = _cstring(data, pos)
        kind, pos = _cstring(data, pos)
        size = struct.unpack_from("<i", data, pos)[0]
        pos += 4
        attrs[name] = (kind, data[pos:pos + size])
        pos += size
    return attrs, pos + 1


def _channels(raw):
    channels = []
    pos = 0
    while raw[pos] != 0:
        name, pos = _cstring(raw, pos)
        ptype, _linear, xs, ys = struct.unpack_from("<iB3xii", raw, pos)
        pos += 16
        if ptype not in _PIXEL_TYPES:
            raise ExrError("channel %s has unknown pixel type %d" % (name, ptype))
        if xs != 1 or ys != 1:
            raise ExrError("sub-sampled channel %s is not supported" % name)
        channels.append((name, ptype))
    return channels  # the file stores them sorted by name, and so does this list


def _unzip(block, expected):
    raw = bytearray(zlib.decompress(block))
    if len(raw) != expected:
        raise ExrError("ZIP block decodes to %d bytes, expected %d" % (len(raw), expected))
    # Undo the predictor: running sum of the deltas (each stored + 128), modulo 256.
    t = np.frombuffer(bytes(raw), dtype=np.uint8).astype(np.int64)
    t[1:] -= 128
    t = (np.cumsum(t) & 0xFF).astype(np.uint8)
    # De-interleave: first half -> even bytes, second half -> odd bytes.
    out = np.empty_like(t)
    half = (len(t) + 1) // 2
    out[0::2] = t[:half]
    out[1::2] = t[half:]
    return out.tobytes()


def read_channels(path):
    """All channels of a scanline EXR: dict name -> float32 array (height, width)."""
    with open(path, "rb") as f:
        data = f.read()
    attrs, pos = _header(data)
    for need in ("channels", "compression", "dataWindow"):
        if need not in attrs:
            raise ExrError("header lacks the required attribute '%s'" % need)
    channels = _channels(attrs["channels"][1])
    compression = attrs["compression"][1][0]
    if compression not in _COMPRESSION_LINES:
        names = {1: "RLE", 4: "PIZ", 5: "PXR24", 6: "B44", 7: "B44A", 8: "DWAA", 9: "DWAB"}
        raise ExrError("compression %s is not supported (NO, ZIPS or ZIP)"
                       % names.get(compression, str(compression)))
    x0, y0, x1, y1 = struct.unpack("<4i", attrs["dataWindow"][1])
    width, height = x1 - x0 + 1, y1 - y0 + 1
    lines = _COMPRESSION_LINES[compression]
    blocks = (height + lines - 1) // lines
    offsets = struct.unpack_from("<%dQ" % blocks, data, pos)
    line_bytes = sum(_PIXEL_TYPES[t][1] for _, t in channels) * width
    planes = {name: np.empty((height, width), np.float32) for name, _ in channels}
    for offset in offsets:
        y, size = struct.unpack_from("<ii", data, offset)
        block = data[offset + 8:offset + 8 + size]
        n = min(lines, y1 - y + 1)
        expected = n * line_bytes
        # A block that would not shrink is stored as it is (ImfOutputFile's rule).
        if compression != 0 and size < expected:
            block = _unzip(block, expected)
        if len(block) != expected:
            raise ExrError("scanline block at y=%d has %d bytes, expected %d"
                           % (y, len(block), expected))
        pos_in = 0
        for row in range(n):
            for name, ptype in channels:
                dtype, nbytes = _PIXEL_TYPES[ptype]
                values = np.frombuffer(block, dtype=dtype, count=width, offset=pos_in)
                planes[name][y - y0 + row] = values.astype(np.float32)
                pos_in += nbytes * width
    return planes


def read(path):
    """RGBA of a scanline EXR as float32 (height, width, 4); a missing A reads as 1."""
    planes = read_channels(path)
    for c in "RGB":
        if c not in planes:
            raise ExrError("%s has no %s channel" % (path, c))
    h, w = planes["R"].shape
    a = planes.get("A", np.ones((h, w), np.float32))
    return np.stack([planes["R"], planes["G"], planes["B"], a], axis=-1)


if __name__ == "__main__":
    for p in sys.argv[1:]:
        planes = read_channels(p)
        h, w = next(iter(planes.values())).shape
        means = ", ".join("%s %.6g" % (k, float(v.mean())) for k, v in sorted(planes.items()))
        print("%s: %d x %d, %s" % (p, w, h, means))
