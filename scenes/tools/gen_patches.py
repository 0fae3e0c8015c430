#!/usr/bin/env python3
"""Generate irid's scene patch files (scenes/patches/) reproducibly.

Run from anywhere: `python3 scenes/tools/gen_patches.py` rewrites every file
byte for byte (only the Python standard library is used; numbers are printed
with a fixed format, so the output does not depend on the platform).

  plate.bpt   a flat square plate [-1, 1]^2 in the z = 0 plane, normal +z,
              made of 2 x 2 bicubic patches (Fig. 6 of Hirayama et al. 2000)
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "patches")


def fmt(v):
    s = "%.9f" % v
    s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def write_bpt(name, patches, comment):
    """patches: list of (du, dv, rows) with rows[i][j] = (x, y, z)."""
    lines = []
    lines.append("%d" % len(patches))
    for du, dv, rows in patches:
        lines.append("%d %d" % (du, dv))
        for i in range(du + 1):
            for j in range(dv + 1):
                x, y, z = rows[i][j]
                lines.append("%s %s %s" % (fmt(x), fmt(y), fmt(z)))
    path = os.path.join(OUT, name)
    tmp = path + ".tmp"
    with open(tmp, "w", newline="\n") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, path)
    print("wrote %s (%d patches): %s" % (os.path.relpath(path), len(patches), comment))


def plate():
    patches = []
    for pi in range(2):
        for pj in range(2):
            x0, y0 = -1.0 + pi, -1.0 + pj
            rows = [[(x0 + i / 3.0, y0 + j / 3.0, 0.0) for j in range(4)] for i in range(4)]
            patches.append((3, 3, rows))
    return patches


def main():
    os.makedirs(OUT, exist_ok=True)
    write_bpt("plate.bpt", plate(), "flat plate, 2 x 2 bicubic patches")
    return 0


if __name__ == "__main__":
    sys.exit(main())
