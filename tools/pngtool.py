#!/usr/bin/env python3
"""Small PNG operations for the gallery (tools/gallery.sh), in the Python
standard library only (zlib, struct): irid writes 8-bit RGB PNGs through
libpng, and these commands read and write that kind.

  pngtool.py shrink IN.png OUT.png FACTOR
      OUT is IN reduced by the integer FACTOR (a box filter over FACTOR x
      FACTOR pixels, averaged in linear light through the sRGB curve)
  pngtool.py montage OUT.png FACTOR A.png B.png [...]
      A, B, ... shrunk by FACTOR and set side by side, left to right, with a
      4-pixel white gap; they must have one height
  pngtool.py apng OUT.png DELAY_MS FRAME.png...
      an animated PNG (APNG, https://wiki.mozilla.org/APNG_Specification)
      that loops forever, DELAY_MS per frame; the frames must share one
      header (size and format).  Their compressed image data are copied as
      they are: the first frame is the default image (IDAT), the others go
      into fdAT chunks.

Outputs are written to OUT.tmp and renamed, so a failed run leaves no half
file.  Errors name the file and exit with status 1.
"""
import os
import struct
import sys
import zlib

SIG = b"\x89PNG\r\n\x1a\n"


class PngError(Exception):
    pass


def chunks(path):
    """The (type, data) chunks of the PNG at path."""
    with open(path, "rb") as f:
        b = f.read()
    if b[:8] != SIG:
        raise PngError("%s: not a PNG file" % path)
    out, i = [], 8
    while i + 8 <= len(b):
        n, t = struct.unpack(">I4s", b[i:i + 8])
        if i + 12 + n > len(b):
            raise PngError("%s: truncated chunk %r" % (path, t))
        out.append((t, b[i + 8:i + 8 + n]))
        i += 12 + n
        if t == b"IEND":
            return out
    raise PngError("%s: no IEND chunk (truncated file)" % path)


def header(path, cs):
    if not cs or cs[0][0] != b"IHDR":
        raise PngError("%s: no IHDR chunk first" % path)
    w, h, depth, ctype, comp, filt, inter = struct.unpack(">IIBBBBB", cs[0][1])
    if depth != 8 or ctype != 2 or inter != 0:
        raise PngError("%s: only 8-bit RGB non-interlaced PNGs are handled (bit depth %d, colour type %d, "
                       "interlace %d)" % (path, depth, ctype, inter))
    return w, h


def read_rgb(path):
    """(width, height, rows): rows a list of bytearrays of 3 * width bytes."""
    cs = chunks(path)
    w, h = header(path, cs)
    raw = zlib.decompress(b"".join(d for t, d in cs if t == b"IDAT"))
    stride = 3 * w
    if len(raw) != h * (stride + 1):
        raise PngError("%s: image data has %d bytes, expected %d" % (path, len(raw), h * (stride + 1)))
    rows, prev = [], bytearray(stride)
    for y in range(h):
        ft = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if ft == 1:
            for i in range(3, stride):
                line[i] = (line[i] + line[i - 3]) & 255
        elif ft == 2:
            for i in range(stride):
                line[i] = (line[i] + prev[i]) & 255
        elif ft == 3:
            for i in range(stride):
                left = line[i - 3] if i >= 3 else 0
                line[i] = (line[i] + ((left + prev[i]) >> 1)) & 255
        elif ft == 4:
            for i in range(stride):
                a = line[i - 3] if i >= 3 else 0
                b = prev[i]
                c = prev[i - 3] if i >= 3 else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pr = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pr) & 255
        elif ft != 0:
            raise PngError("%s: row %d has unknown filter type %d" % (path, y, ft))
        rows.append(line)
        prev = line
    return w, h, rows


def chunk(t, data):
    return struct.pack(">I", len(data)) + t + data + struct.pack(">I", zlib.crc32(t + data) & 0xFFFFFFFF)


def write_atomic(path, data):
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(data)
    os.replace(tmp, path)


def write_rgb(path, w, h, rows):
    """8-bit RGB, every row with the Up filter (rows of renders are alike)."""
    raw = bytearray()
    prev = bytearray(3 * w)
    for line in rows:
        raw.append(2)
        raw += bytes((a - b) & 255 for a, b in zip(line, prev))
        prev = line
    data = SIG + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    data += chunk(b"IDAT", zlib.compress(bytes(raw), 9)) + chunk(b"IEND", b"")
    write_atomic(path, data)


def _decode_table():
    t = []
    for v in range(256):
        c = v / 255.0
        t.append(c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4)
    return t


DEC = _decode_table()


def encode(lin):
    lin = min(1.0, max(0.0, lin))
    c = 12.92 * lin if lin <= 0.0031308 else 1.055 * lin ** (1 / 2.4) - 0.055
    return int(c * 255 + 0.5)


def shrink(w, h, rows, k):
    """Box filter by the integer k, in linear light; the last partial block
    of a size not divisible by k is dropped."""
    if k == 1:
        return w, h, rows
    ow, oh = w // k, h // k
    out, inv = [], 1.0 / (k * k)
    for oy in range(oh):
        src = rows[oy * k:(oy + 1) * k]
        line = bytearray(3 * ow)
        for ox in range(ow):
            for c in range(3):
                s = 0.0
                for r in src:
                    base = 3 * ox * k + c
                    for j in range(k):
                        s += DEC[r[base + 3 * j]]
                line[3 * ox + c] = encode(s * inv)
        out.append(line)
    return ow, oh, out


def factor(arg):
    try:
        k = int(arg)
    except ValueError:
        k = 0
    if k < 1:
        raise PngError("FACTOR must be a whole number >= 1, not %r" % arg)
    return k


def cmd_shrink(args):
    if len(args) != 3:
        raise PngError("usage: pngtool.py shrink IN.png OUT.png FACTOR")
    w, h, rows = read_rgb(args[0])
    write_rgb(args[1], *shrink(w, h, rows, factor(args[2])))


def cmd_montage(args):
    if len(args) < 4:
        raise PngError("usage: pngtool.py montage OUT.png FACTOR A.png B.png [...]")
    k, imgs = factor(args[1]), []
    for p in args[2:]:
        imgs.append((p,) + shrink(*read_rgb(p), k))
    h = imgs[0][2]
    for p, iw, ih, _ in imgs:
        if ih != h:
            raise PngError("%s: %d pixels high (shrunk), %s is %d" % (p, ih, imgs[0][0], h))
    gap = bytearray(b"\xff" * 12)
    rows = []
    for y in range(h):
        line = bytearray()
        for n, (_, _, _, r) in enumerate(imgs):
            if n:
                line += gap
            line += r[y]
        rows.append(line)
    write_rgb(args[0], sum(i[1] for i in imgs) + 4 * (len(imgs) - 1), h, rows)


def cmd_apng(args):
    if len(args) < 3:
        raise PngError("usage: pngtool.py apng OUT.png DELAY_MS FRAME.png...")
    try:
        delay = int(args[1])
    except ValueError:
        delay = -1
    if not 1 <= delay <= 65535:
        raise PngError("DELAY_MS must be a whole number of milliseconds in 1..65535, not %r" % args[1])
    frames = args[2:]
    first = chunks(frames[0])
    w, h = header(frames[0], first)
    out = SIG + chunk(b"IHDR", first[0][1])
    out += chunk(b"acTL", struct.pack(">II", len(frames), 0))
    seq = 0
    for n, p in enumerate(frames):
        cs = first if n == 0 else chunks(p)
        if cs[0][1] != first[0][1]:
            raise PngError("%s: its header differs from %s's (size or format)" % (p, frames[0]))
        out += chunk(b"fcTL", struct.pack(">IIIIIHHBB", seq, w, h, 0, 0, delay, 1000, 0, 0))
        seq += 1
        for t, d in cs:
            if t != b"IDAT":
                continue
            if n == 0:
                out += chunk(b"IDAT", d)
            else:
                out += chunk(b"fdAT", struct.pack(">I", seq) + d)
                seq += 1
    out += chunk(b"IEND", b"")
    write_atomic(args[0], out)


def main(argv):
    cmds = {"shrink": cmd_shrink, "montage": cmd_montage, "apng": cmd_apng}
    if len(argv) < 2 or argv[1] not in cmds:
        sys.stderr.write(__doc__)
        return 2
    try:
        cmds[argv[1]](argv[2:])
    except (PngError, OSError, zlib.error) as e:
        sys.stderr.write("pngtool.py %s: %s\n" % (argv[1], e))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
