#!/usr/bin/env python3
"""Generate irid's scene patch files (scenes/patches/) reproducibly.

Run from anywhere: `python3 scenes/tools/gen_patches.py` rewrites every file
byte for byte (only the Python standard library is used; numbers are printed
with a fixed format, so the output does not depend on the platform).

  plate.bpt     a flat square plate [-1, 1]^2 in the z = 0 plane, normal +z,
                made of 2 x 2 bicubic patches (Fig. 6 of Hirayama et al. 2000)
  seashell.bpt, seashell_outside.bpt
                one valve of a freshwater pearl mussel (paper 4.3, Fig. 7's
                12 patches), made by seashell_valve.py (its docstring holds
                the design): 3 rings x 4 sectors around the beak, the nacre
                inside (seashell.bpt: 4 patches, degree 3 x 4), the rounded
                lip and the outside (seashell_outside.bpt: 4 of degree 4 x 4,
                4 of degree 3 x 4)
  beetle_elytra.bpt, beetle_body.bpt
                a Chrysochroa fulgidissima-like buprestid (paper 4.4), 176
                patches in all: two elytra of 8 segments each (16, degree 5 x 3:
                each segment spans the elytron's whole width in u, so eq. 23's
                band in u is one lengthwise stripe and eq. 24's u ridges are
                longitudinal striae; the marched, shape-modulated part), and
                bicubic pronotum (64), head (32), eyes (8), six legs of two
                segments (48) and two antennae (8)
  beetle_elytra_long.bpt
                the elytra as they were when issue 12 was written (commit
                9d19fc7): 48 degree 5 x 3 strips, each the whole length of the
                body, 24 across each elytron (scenes/beetle-long.json)
Every other patch interpolates its parametric surface at evenly spaced
points (4 x 4 for bicubic patches), so neighbouring patches share their
edges.
"""
import math
import os
import sys

sys.dont_write_bytecode = True  # leave no __pycache__ in the source tree
import seashell_valve  # noqa: E402  (scenes/tools/seashell_valve.py)

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "patches")
if len(sys.argv) == 3 and sys.argv[1] == "--out":  # for the reproducibility test
    OUT = sys.argv[2]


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


# --- interpolating bicubic patches -------------------------------------------

def _bern(n, t):
    s = 1.0 - t
    return [math.comb(n, k) * t ** k * s ** (n - k) for k in range(n + 1)]


def _inverse(m):
    """Gauss-Jordan inverse of a small square matrix (exact enough in double)."""
    n = len(m)
    a = [row[:] + [1.0 if i == j else 0.0 for j in range(n)] for i, row in enumerate(m)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(a[r][c]))
        a[c], a[p] = a[p], a[c]
        d = a[c][c]
        a[c] = [x / d for x in a[c]]
        for r in range(n):
            if r != c:
                f = a[r][c]
                a[r] = [x - f * y for x, y in zip(a[r], a[c])]
    return [row[n:] for row in a]


def _minv(n):
    return _inverse([_bern(n, i / n) for i in range(n + 1)])


def interp_patch(f, u0, u1, v0, v1, du=3, dv=3):
    """The degree du x dv patch through f at the (du+1) x (dv+1) evenly spaced
    points of [u0,u1] x [v0,v1]."""
    mu, mv = _minv(du), _minv(dv)
    q = [[f(u0 + (u1 - u0) * a / du, v0 + (v1 - v0) * b / dv) for b in range(dv + 1)]
         for a in range(du + 1)]
    # control points P = Mu^-1 Q Mv^-T, per coordinate
    rows = [[None] * (dv + 1) for _ in range(du + 1)]
    for i in range(du + 1):
        for j in range(dv + 1):
            p = [0.0, 0.0, 0.0]
            for k in range(du + 1):
                for l in range(dv + 1):
                    w = mu[i][k] * mv[j][l]
                    for c in range(3):
                        p[c] += w * q[k][l][c]
            rows[i][j] = tuple(p)
    return (du, dv, rows)


def grid(f, nu, nv, du=3, dv=3):
    out = []
    for i in range(nu):
        for j in range(nv):
            out.append(interp_patch(f, i / nu, (i + 1) / nu, j / nv, (j + 1) / nv, du, dv))
    return out


# --- the buprestid beetle (paper 4.4) -----------------------------------------
# Body axis along +y (head forward), back up (+z); length about 3 units.

def elytron_point(side, a, c):
    """The elytron's surface (side = -1 left, +1 right) at a, along it from
    the shoulder (0) to the apex (1), and c, across it from the suture (0)
    to the side edge (1)."""
    y = 0.55 - 2.2 * a                                        # shoulder to tail
    half_w = 0.62 * math.sqrt(max(1e-9, 1 - (a ** 2.2))) * (0.85 + 0.15 * math.cos(2.5 * a))
    ang = 0.5 * math.pi * 1.15 * c                            # from the top to past the side
    x = side * half_w * math.sin(ang)
    z = 0.42 * math.sqrt(max(0.0, 1 - a ** 2.4)) * math.cos(ang) + 0.02
    return (x, y, z)


def elytron(side):
    """One elytron: a long half-shell from the shoulder to the apex, across
    from the suture over the back to the side edge turning under.  side = -1
    left, +1 right.

    Each patch's u runs ACROSS the elytron, from the side edge (u = 0) to the
    suture (u = 1), over its whole width, so eq. 23's band g(u) (u in
    [0.6, 0.8]) is one stripe along each elytron, on its back between the
    crest and the suture where a view from above sees it, and eq. 24's
    ridges in u are longitudinal striae, as on the real beetle.  Along the body the elytron is
    cut into 8 segments (v runs along each): 8 is few enough that the v
    ridges of eq. 24 (5 and 10 per patch) are a few pixels apart or more at
    1280 pixels, many enough that degree 3 follows the tapering outline.

    The normal S_u x S_v must point out of the body (an opaque base shows no
    film from the back): u runs towards the suture, -x on the right elytron
    and +x on the left, so v runs backwards (-y) on the right and forwards on
    the left."""
    def f(u, v):
        return elytron_point(side, v if side > 0 else 1.0 - v, 1.0 - u)
    # degree 5 across (the cross-section turns through 103 degrees), 3 along
    return grid(f, 1, 8, du=5, dv=3)


def elytron_long(side):
    """One elytron as it was when issue 12 was written (this generator at
    commit 9d19fc7; scenes/beetle-long.json): one degree-5 patch along the
    whole length (u, shoulder to apex, so that a patch's u is the
    elytron's), cut across into 24 narrow strips (v, from the suture over
    the back to the side edge; mirrored on the left elytron so that S_u x S_v
    points out of the body).  Long, curved and narrow: their boxes overlap
    widely, the hard case of the march's distance queries."""
    def f(u, v):
        return elytron_point(side, u, v if side > 0 else 1.0 - v)
    return grid(f, 1, 24, du=5, dv=3)


def eye(side):
    """A compound eye: a small dome on the side of the head, 4 patches."""
    return dome(side * 0.27, 1.42, 0.0, 0.085, 0.09, 0.08, 2, 2, lat_max=0.4)


def dome(cx, cy, cz, ax, ay, az, nu, nv, lat_max=0.5):
    """The upper part of an ellipsoid: u from the front pole (0) to the back
    pole (1) along y, v around the top from the -x side to the +x side."""
    def f(u, v):
        phi = math.pi * (0.02 + 0.96 * u)        # along y, avoiding exact poles
        th = math.pi * (v * (1 + lat_max) - lat_max / 2)
        y = cy + ay * math.cos(phi)
        r = math.sin(phi)
        x = cx - ax * r * math.cos(th)
        z = cz + az * r * math.sin(th)
        return (x, y, z)
    return grid(f, nu, nv)


def tube(p0, p1, p2, radius, n_around=4, n_along=1):
    """A bent tube along the quadratic Bezier p0-p1-p2 (a leg or antenna):
    one ring of patches around it (u along, v around, clockwise seen along
    the tube, so that S_u x S_v points outwards)."""
    def f(u, v):
        s = 1 - u
        c = [s * s * p0[k] + 2 * s * u * p1[k] + u * u * p2[k] for k in range(3)]
        t = [2 * s * (p1[k] - p0[k]) + 2 * u * (p2[k] - p1[k]) for k in range(3)]
        tl = math.sqrt(sum(x * x for x in t))
        t = [x / tl for x in t]
        a = [0.0, 0.0, 1.0] if abs(t[2]) < 0.9 else [1.0, 0.0, 0.0]
        n = [a[1] * t[2] - a[2] * t[1], a[2] * t[0] - a[0] * t[2], a[0] * t[1] - a[1] * t[0]]
        nl = math.sqrt(sum(x * x for x in n))
        n = [x / nl for x in n]
        b = [t[1] * n[2] - t[2] * n[1], t[2] * n[0] - t[0] * n[2], t[0] * n[1] - t[1] * n[0]]
        th = -2 * math.pi * v
        r = radius * (1 - 0.35 * u)
        return tuple(c[k] + r * (math.cos(th) * n[k] + math.sin(th) * b[k]) for k in range(3))
    return grid(f, n_along, n_around)


def beetle():
    elytra = elytron(-1) + elytron(+1)
    body = []
    body += dome(0.0, 0.85, 0.0, 0.58, 0.36, 0.36, 8, 8, lat_max=0.3)     # pronotum, 64
    body += dome(0.0, 1.38, -0.02, 0.33, 0.2, 0.22, 4, 8, lat_max=0.2)    # head, 32
    for side in (-1, 1):                                                   # eyes, 8
        body += eye(side)
    for side in (-1, 1):                                                   # legs, 48
        for k, y in enumerate((0.8, 0.2, -0.5)):
            hip = (side * 0.35, y, -0.12)
            knee = (side * (0.85 + 0.1 * k), y + 0.1 - 0.25 * k, -0.05)
            foot = (side * (1.1 + 0.1 * k), y - 0.2 - 0.2 * k, -0.45)
            body += tube(hip, knee, foot, 0.06, n_along=2)
    for side in (-1, 1):                                                   # antennae, 8
        body += tube((side * 0.12, 1.52, 0.02), (side * 0.45, 1.95, 0.12),
                     (side * 0.7, 2.25, 0.02), 0.025)
    return elytra, body


def main():
    os.makedirs(OUT, exist_ok=True)
    write_bpt("plate.bpt", plate(), "flat plate, 2 x 2 bicubic patches")
    nacre, outside = seashell_valve.patches()
    write_bpt("seashell.bpt", nacre, "the valve's nacre (inside), 4 patches")
    write_bpt("seashell_outside.bpt", outside, "the valve's lip (4) and outside (4)")
    elytra, body = beetle()
    write_bpt("beetle_elytra.bpt", elytra, "the two elytra")
    write_bpt("beetle_body.bpt", body, "pronotum, head, eyes, legs, antennae")
    write_bpt("beetle_elytra_long.bpt", elytron_long(-1) + elytron_long(+1),
              "the elytra issue 12 was written against, 48 long strips (scenes/beetle-long.json)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
