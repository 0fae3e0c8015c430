#!/bin/sh
# The gallery's tools (issue 16), checked against answers worked out here:
#  - tools/pngtool.py reads every PNG row filter (0-4): images encoded here
#    with each filter (an encoder written in this test, sharing no code with
#    pngtool.py; two IDAT chunks) decode to their pixels exactly, and a PNG
#    that irid render wrote through libpng decodes as an image of its size;
#  - shrink averages in linear light: a 2 x 2 block of black and white is
#    sRGB 188 (0.5 linear), not 128; a flat image stays flat;
#  - montage sets images side by side with a 4-pixel white gap and refuses
#    images of different heights;
#  - apng writes a valid animated PNG: acTL's frame count, one fcTL per
#    frame, sequence numbers 0, 1, 2, ... over fcTL and fdAT, the first
#    frame's image data as IDAT, every later one's bytes as fdAT, every CRC
#    right; frames with different headers are refused;
#  - irid-bench compare --scene counts the objects' pixels of a plate scene
#    (some, and fewer than all) and gives 0 for an image against itself.
irid="$1"
src="$2"
bench="$3"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0
ok() { pass=$((pass+1)); }
bad() { echo "FAIL: $*"; fail=$((fail+1)); }

# a tiny render, as PNG and EXR
if IRID_CACHE_DIR="${IRID_CACHE_DIR:-}" "$irid" render "$src/scenes/plates-uniform.json" -o "$tmp/p.exr" --png "$tmp/p.png" \
       --width 24 --height 14 --spp 2 > /dev/null &&
   "$irid" render "$src/scenes/plates-uniform.json" -o "$tmp/piece.exr" --piece --width 24 --height 14 --spp 2 > /dev/null; then
    ok
else
    bad "irid render did not run"
fi

if python3 - "$src/tools" "$tmp" <<'EOF'
import os, struct, sys, zlib
sys.path.insert(0, sys.argv[1])
sys.dont_write_bytecode = True
import pngtool
tmp = sys.argv[2]
fails = []

def check(c, msg):
    if not c:
        fails.append(msg)

# an independent encoder: rows of (r, g, b) tuples, one filter type per row
def paeth(a, b, c):
    p = a + b - c
    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
    return a if pa <= pb and pa <= pc else (b if pb <= pc else c)

def encode(path, w, h, px, filters):
    raw = b""
    prev = [0] * (3 * w)
    for y in range(h):
        cur = [v for x in range(w) for v in px[y][x]]
        f = filters[y % len(filters)]
        out = []
        for i, v in enumerate(cur):
            a = cur[i - 3] if i >= 3 else 0
            b = prev[i]
            c = prev[i - 3] if i >= 3 else 0
            pred = [0, a, b, (a + b) // 2, paeth(a, b, c)][f]
            out.append((v - pred) & 255)
        raw += bytes([f] + out)
        prev = cur
    def ch(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
    # split the data over two IDAT chunks, as encoders may
    z = zlib.compress(raw)
    data = (b"\x89PNG\r\n\x1a\n" + ch(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
            ch(b"IDAT", z[:len(z) // 2]) + ch(b"IDAT", z[len(z) // 2:]) + ch(b"IEND", b""))
    open(path, "wb").write(data)

w, h = 7, 10
px = [[((x * 37 + y * 11) % 256, (x * x * 5 + y * 3) % 256, (255 - 19 * x * y) % 256) for x in range(w)]
      for y in range(h)]
# and pixels from six levels 50 apart (a fixed LCG): Paeth's ties between
# its predictors, where its order (left, up, up-left) decides, occur
seed = [12345]
def lcg():
    seed[0] = (seed[0] * 1103515245 + 12345) % 2 ** 31
    return (seed[0] >> 16) % 6 * 50
ties = [[(lcg(), lcg(), lcg()) for x in range(w)] for y in range(h)]
for name, img in (("ramp", px), ("ties", ties)):
    for f in range(5):
        p = os.path.join(tmp, "f%d.png" % f) if name == "ramp" else os.path.join(tmp, "t%d.png" % f)
        encode(p, w, h, img, [f, (f + 1) % 5, (f + 3) % 5])
        gw, gh, rows = pngtool.read_rgb(p)
        want = [bytes(v for x in range(w) for v in img[y][x]) for y in range(h)]
        check((gw, gh) == (w, h) and [bytes(r) for r in rows] == want,
              "%s, filters %d...: decoded pixels differ" % (name, f))

# shrink: black/white checkerboard -> linear 0.5 -> sRGB 188; flat stays flat
cb = [[(255, 255, 255) if (x + y) % 2 else (0, 0, 0) for x in range(4)] for y in range(4)]
encode(os.path.join(tmp, "cb.png"), 4, 4, cb, [4])
pngtool.main(["pngtool.py", "shrink", os.path.join(tmp, "cb.png"), os.path.join(tmp, "cb2.png"), "2"])
sw, sh, sr = pngtool.read_rgb(os.path.join(tmp, "cb2.png"))
check((sw, sh) == (2, 2) and all(v == 188 for r in sr for v in r),
      "shrink of a checkerboard: %r (want 2x2 of 188)" % [list(r) for r in sr])
flat = [[(90, 140, 200)] * 6 for _ in range(4)]
encode(os.path.join(tmp, "flat.png"), 6, 4, flat, [1])
pngtool.main(["pngtool.py", "shrink", os.path.join(tmp, "flat.png"), os.path.join(tmp, "flat3.png"), "3"])
fw, fh, fr = pngtool.read_rgb(os.path.join(tmp, "flat3.png"))
check((fw, fh) == (2, 1) and bytes(fr[0]) == bytes([90, 140, 200] * 2), "shrink of a flat image changed it")

# montage: widths add up with a 4-pixel white gap; heights must agree
rc = pngtool.main(["pngtool.py", "montage", os.path.join(tmp, "m.png"), "1", os.path.join(tmp, "f0.png"),
                   os.path.join(tmp, "f1.png")])
mw, mh, mr = pngtool.read_rgb(os.path.join(tmp, "m.png"))
check(rc == 0 and (mw, mh) == (2 * w + 4, h), "montage size %dx%d" % (mw, mh))
check(all(bytes(r[3 * w:3 * w + 12]) == b"\xff" * 12 for r in mr), "montage gap is not white")
check(all(bytes(r[3 * w + 12:]) == bytes(v for x in range(w) for v in px[y][x]) for y, r in enumerate(mr)),
      "montage's right image differs")
rc = pngtool.main(["pngtool.py", "montage", os.path.join(tmp, "m2.png"), "1", os.path.join(tmp, "f0.png"),
                   os.path.join(tmp, "cb.png")])
check(rc == 1 and not os.path.exists(os.path.join(tmp, "m2.png")), "montage of unequal heights was not refused")

# apng
frames = [os.path.join(tmp, "f%d.png" % f) for f in range(3)]
rc = pngtool.main(["pngtool.py", "apng", os.path.join(tmp, "a.png"), "100"] + frames)
check(rc == 0, "apng failed")
b = open(os.path.join(tmp, "a.png"), "rb").read()
i, cs = 8, []
while i < len(b):
    n, t = struct.unpack(">I4s", b[i:i + 8])
    d = b[i + 8:i + 8 + n]
    crc = struct.unpack(">I", b[i + 8 + n:i + 12 + n])[0]
    check(crc == zlib.crc32(t + d) & 0xFFFFFFFF, "bad CRC on %r" % t)
    cs.append((t, d))
    i += 12 + n
types = [t for t, _ in cs]
check(types[0] == b"IHDR" and types[1] == b"acTL" and types[-1] == b"IEND", "chunk order %r" % types)
check(struct.unpack(">II", cs[1][1]) == (3, 0), "acTL %r" % (struct.unpack(">II", cs[1][1]),))
check(types.count(b"fcTL") == 3, "%d fcTL chunks" % types.count(b"fcTL"))
seqs = [struct.unpack(">I", d[:4])[0] for t, d in cs if t in (b"fcTL", b"fdAT")]
check(seqs == list(range(len(seqs))), "sequence numbers %r" % seqs)
def idat(p):
    return b"".join(d for t, d in pngtool.chunks(p) if t == b"IDAT")
check(b"".join(d for t, d in cs if t == b"IDAT") == idat(frames[0]), "the first frame's IDAT differs")
fd = [d[4:] for t, d in cs if t == b"fdAT"]
check(b"".join(fd) == idat(frames[1]) + idat(frames[2]), "the later frames' data differ")
rc = pngtool.main(["pngtool.py", "apng", os.path.join(tmp, "a2.png"), "100", frames[0],
                   os.path.join(tmp, "cb.png")])
check(rc == 1 and not os.path.exists(os.path.join(tmp, "a2.png")), "apng of different headers was not refused")

# irid's own PNG (libpng) against its EXR's pixels would need an EXR reader:
# instead, decode it and check it is the render's size and not flat
iw, ih, ir = pngtool.read_rgb(os.path.join(tmp, "p.png"))
check((iw, ih) == (24, 14) and len(set(bytes(r) for r in ir)) > 3, "irid's PNG did not decode as a 24x14 image")
for m in fails:
    print("FAIL: " + m)
print("pngtool checks: %d failed" % len(fails))
sys.exit(1 if fails else 0)
EOF
then ok; else bad "pngtool checks (above)"; fi

out=$("$bench" compare --scene "$src/scenes/plates-uniform.json" "$tmp/piece.exr" "$tmp/piece.exr" 2>&1)
echo "$out"
objs=$(echo "$out" | sed -n 's/.* object_pixels=\([0-9]*\) .*/\1/p')
de=$(echo "$out" | sed -n 's/.*mean_ciede2000_object=\([0-9.]*\).*/\1/p')
if [ -n "$objs" ] && [ "$objs" -gt 20 ] && [ "$objs" -lt 336 ]; then ok; else bad "object pixels '$objs' (want some of 336)"; fi
if [ "$de" = "0.0000" ]; then ok; else bad "an image against itself: '$de' (want 0.0000)"; fi

echo "cli_gallery_tools: $pass passed, $fail failed"
[ "$fail" -eq 0 ] && [ "$pass" -gt 0 ]
