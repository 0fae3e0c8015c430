"""What the Mitsuba 3 peer needs from an irid scene, in NumPy (double): the
scene file's camera, lights, environment and objects; stacks and materials
(the built-in library and presets of host/film/materials.c and stack.c, as
docs/physics.md tabulates them); the Airy recurrence of docs/physics.md for
R and T (checks against `irid film`, and the diffuse base's hemispherical
underside reflectance); the .bpt Bezier patches tessellated into triangle
meshes; CIE 1931 / D65 tables (data/colour/) and CIEDE2000.

Written for bench/mitsuba.sh (bench/README.md, "Mitsuba 3"); nothing here
imports Mitsuba, so the checks run without it.
"""

import json
import math
import os

import numpy as np

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
LMIN, LMAX = 380, 780  # the renderer's wavelength range, nm

# ----------------------------------------------------------------- materials
# (docs/physics.md, "Materials"; host/film/materials.c)
#   kind "const": n, k; "cauchy": A, B, C, k_amp, k_decay (k = k_amp exp(-l/k_decay));
#   "sellmeier": B[], C[] (l in um); "table": rows (nm, n, k)


def _jc(name):
    rows = np.loadtxt(os.path.join(ROOT, "data", "materials", name), delimiter=",", comments="#",
                      skiprows=1)
    return rows


def builtin_material(name):
    if name == "air":
        return {"name": "air", "kind": "const", "n": 1.00028, "k": 0.0}
    if name == "water":
        return {"name": "water", "kind": "cauchy", "A": 1.32712, "B": 1.9006e3, "C": 0.0, "k_amp": 0.0, "k_decay": 0.0}
    if name == "aragonite":
        return {"name": "aragonite", "kind": "const", "n": 1.68, "k": 0.0}
    if name == "conchiolin":
        return {"name": "conchiolin", "kind": "const", "n": 1.43, "k": 0.0}
    if name == "keratin":
        return {"name": "keratin", "kind": "cauchy", "A": 1.532, "B": 5.89e3, "C": 0.0, "k_amp": 0.0, "k_decay": 0.0}
    if name == "melanin":
        return {"name": "melanin", "kind": "cauchy", "A": 1.648, "B": 2.37e4, "C": 0.0, "k_amp": 0.56, "k_decay": 270.0}
    if name == "chitin":
        return {"name": "chitin", "kind": "cauchy", "A": 1.517, "B": 8.80e3, "C": 0.0, "k_amp": 0.0, "k_decay": 0.0}
    if name == "SiO2":  # Malitson 1965
        return {"name": "SiO2", "kind": "sellmeier", "B": [0.6961663, 0.4079426, 0.8974794],
                "C": [0.0684043 ** 2, 0.1162414 ** 2, 9.896161 ** 2]}
    if name in ("silver", "Ag"):
        return {"name": "silver", "kind": "table", "rows": _jc("silver_johnson_christy.csv")}
    if name in ("gold", "Au"):
        return {"name": "gold", "kind": "table", "rows": _jc("gold_johnson_christy.csv")}
    raise ValueError(f"unknown material {name!r}")


def material_nk(m, lam):
    """n, k of material m at wavelengths lam (nm, array)."""
    lam = np.asarray(lam, dtype=float)
    kind = m["kind"]
    if kind == "const":
        return np.full_like(lam, m["n"]), np.full_like(lam, m["k"])
    if kind == "cauchy":
        l2 = lam * lam
        n = m["A"] + m["B"] / l2 + m["C"] / (l2 * l2)
        k = m["k_amp"] * np.exp(-lam / m["k_decay"]) if m["k_decay"] > 0 else np.full_like(lam, m.get("k", 0.0))
        return n, k
    if kind == "sellmeier":
        u2 = (lam * 1e-3) ** 2
        e = 1.0 + sum(b * u2 / (u2 - c) for b, c in zip(m["B"], m["C"]) if b != 0)
        return np.sqrt(e), np.zeros_like(lam)
    if kind == "table":
        r = m["rows"]
        return np.interp(lam, r[:, 0], r[:, 1]), np.interp(lam, r[:, 0], r[:, 2])
    raise ValueError(kind)


def medium_of(spec, where, base_dir):
    """A stack file's medium (docs/stack-format.md) as a material dict."""
    if "material" in spec:
        return builtin_material(spec["material"])
    if "cauchy" in spec:
        a, b, c = (list(spec["cauchy"]) + [0, 0, 0])[:3]
        return {"name": f"cauchy({a},{b},{c},{spec.get('k', 0.0)})", "kind": "cauchy", "A": a, "B": b, "C": c,
                "k_amp": 0.0, "k_decay": 0.0, "k": float(spec.get("k", 0.0))}
    if "n" in spec:
        return {"name": f"n={spec['n']},k={spec.get('k', 0.0)}", "kind": "const", "n": float(spec["n"]),
                "k": float(spec.get("k", 0.0))}
    if "table" in spec:
        rows = np.loadtxt(os.path.join(base_dir, spec["table"]), delimiter=",", comments="#", ndmin=2)
        return {"name": "table:" + os.path.realpath(os.path.join(base_dir, spec["table"])), "kind": "table",
                "rows": rows}
    raise ValueError(f"{where}: unsupported medium {spec}")


# -------------------------------------------------------------------- stacks
# host/film/stack.c's presets (docs/physics.md, "Presets")
PRESETS = {
    "nacre": {"ambient": {"n": 1.0},
              "layers": [{"repeat": 14, "layers": [{"material": "aragonite", "thickness_nm": 350},
                                                   {"material": "conchiolin", "thickness_nm": 25}]}],
              "substrate": {"material": "aragonite"}},
    "buprestid": {"ambient": {"n": 1.0},
                  "layers": [{"repeat": 6, "layers": [{"material": "keratin", "thickness_nm": 31},
                                                      {"material": "melanin", "thickness_nm": 58},
                                                      {"material": "keratin", "thickness_nm": 31},
                                                      {"material": "air", "thickness_nm": 78}]}],
                  "substrate": {"material": "keratin"}},
}


class Stack:
    """media[0] the ambient, media[1..N] the films, media[N+1] the substrate;
    mat[i] indexes materials (deduplicated by name, as stack.c does), d[i] the
    film thicknesses in nm (0 for the half-spaces)."""

    def __init__(self, doc, base_dir=ROOT):
        self.materials = []
        self.mat = []
        self.d = []

        def add(m):
            for i, o in enumerate(self.materials):
                if o["name"] == m["name"]:
                    return i
            self.materials.append(m)
            return len(self.materials) - 1

        self.mat.append(add(medium_of(doc["ambient"], "ambient", base_dir)))
        self.d.append(0.0)

        def walk(layers):
            for layer in layers:
                if "repeat" in layer:
                    for _ in range(int(layer["repeat"])):
                        walk(layer["layers"])
                else:
                    self.mat.append(add(medium_of(layer, "layer", base_dir)))
                    self.d.append(float(layer["thickness_nm"]))

        walk(doc["layers"])
        self.mat.append(add(medium_of(doc["substrate"], "substrate", base_dir)))
        self.d.append(0.0)

    @property
    def nfilms(self):
        return len(self.mat) - 2

    def thicken(self, delta):
        for i in range(1, len(self.d) - 1):
            self.d[i] = max(0.0, self.d[i] + delta)

    def lossless(self):
        lam = np.arange(LMIN, LMAX + 1.0)
        return all(np.all(material_nk(m, lam)[1] == 0) for m in self.materials)

    def nk(self, i, lam):
        return material_nk(self.materials[self.mat[i]], lam)


def load_stack(spec, scene_dir):
    if isinstance(spec, str):
        if spec.startswith("preset:"):
            return Stack(PRESETS[spec[len("preset:"):]])
        path = os.path.join(scene_dir, spec)
        with open(path) as f:
            return Stack(json.load(f), os.path.dirname(path))
    return Stack(spec, scene_dir)


def airy(stack, lam, theta0, reverse=False, dn=None, d=None):
    """Unpolarised R, T of the stack (docs/physics.md's recurrence, in double):
    lam (nm) an array, theta0 the angle (scalar or per wavelength) in the incident medium (the ambient,
    or the substrate when reverse).  dn: optional per-material index shifts;
    d: optional film thicknesses (nm) replacing the stack's."""
    lam = np.asarray(lam, dtype=float)
    order = list(range(len(stack.mat)))
    if reverse:
        order = order[::-1]
    dd = list(stack.d if d is None else d)
    N2 = []
    for i in order:
        n, k = stack.nk(i, lam)
        if dn is not None:
            n = n + dn[stack.mat[i]]
        N2.append((n + 1j * k) ** 2)
    n0 = np.sqrt(N2[0]).real
    s2 = (n0 * np.sin(theta0)) ** 2
    q = [np.sqrt(x - s2 + 0j) for x in N2]
    q = [np.where(x.imag < 0, -x, x) for x in q]
    ds = [dd[i] for i in order]
    M = len(order)
    res = {}
    for pol in ("s", "p"):
        def rt(a, b):
            if pol == "s":
                den = q[a] + q[b]
                return (q[a] - q[b]) / den, 2 * q[a] / den
            den = N2[b] * q[a] + N2[a] * q[b]
            return (N2[b] * q[a] - N2[a] * q[b]) / den, 2 * N2[b] * q[a] / den
        g, t = rt(M - 2, M - 1)
        for b in range(M - 2, 0, -1):
            e = np.exp(2j * math.pi * ds[b] * q[b] / lam)
            r_b, t_b = rt(b - 1, b)
            den = 1 + r_b * g * e * e
            t = t_b * t * e / den
            g = (r_b + g * e * e) / den
        R = np.abs(g) ** 2
        if pol == "s":
            T = np.abs(t) ** 2 * q[-1].real / q[0].real
        else:
            Ns = np.sqrt(N2[-1])
            T = np.abs(t) ** 2 * (n0 ** 2) * (np.conj(q[-1]) * Ns / np.conj(Ns)).real / (np.abs(Ns) ** 2 * q[0].real)
        res[pol] = (R, T)
    R = 0.5 * (res["s"][0] + res["p"][0])
    T = 0.5 * (res["s"][1] + res["p"][1])
    return R, T


def underside(stack):
    """Per nm (380..780): the film's underside reflectance seen from the
    substrate, averaged over the hemisphere with the cosine weight (the
    totally reflected part exactly, 64 midpoints in mu^2 over the rest), and
    the substrate's n^2 (docs/renderer.md, the diffuse base)."""
    lam = np.arange(LMIN, LMAX + 1.0)
    ns = stack.nk(len(stack.mat) - 1, lam)[0]
    na = stack.nk(0, lam)[0]
    uc = np.where(ns > na, 1.0 - (na / ns) ** 2, 0.0)
    s = np.zeros_like(lam)
    for j in range(64):
        mu = np.sqrt(uc + (1.0 - uc) * (j + 0.5) / 64)
        s += airy(stack, lam, np.arccos(mu), reverse=True)[0]
    rbar = np.clip(uc + (1.0 - uc) * s / 64, 0.0, 1.0)
    return rbar, ns * ns


# -------------------------------------------------------------------- colour
def _csv(name):
    return np.loadtxt(os.path.join(ROOT, "data", "colour", name), delimiter=",", skiprows=1)


CMF = _csv("cie1931_2deg_xyz_1nm.csv")      # nm, x, y, z (380..780)
D65 = _csv("cie_d65_1nm.csv")               # nm, D65 (300..830), 100 at 560 nm


def d65_over_100(lam):
    return np.interp(lam, D65[:, 0], D65[:, 1]) / 100.0


def cmf(lam):
    lam = np.asarray(lam, dtype=float)
    inside = (lam >= LMIN) & (lam <= LMAX)
    return np.stack([np.where(inside, np.interp(lam, CMF[:, 0], CMF[:, c]), 0.0) for c in (1, 2, 3)], -1)


def d65_white():
    """XYZ of the perfect white reflector under D65 on irid's 1 nm sums (Y = 1)."""
    lam = np.arange(LMIN, LMAX + 1.0)
    w = cmf(lam) * d65_over_100(lam)[:, None]
    return w.sum(0) / w[:, 1].sum()


def xyz_to_lab(xyz, white):
    t = xyz / white
    d = 6.0 / 29.0
    f = np.where(t > d ** 3, np.cbrt(t), t / (3 * d * d) + 4.0 / 29.0)
    L = 116 * f[..., 1] - 16
    a = 500 * (f[..., 0] - f[..., 1])
    b = 200 * (f[..., 1] - f[..., 2])
    return np.stack([L, a, b], -1)


def ciede2000(lab1, lab2):
    """CIEDE2000 (CIE 142-2001, in the form of Sharma, Wu & Dalal 2005), kL = kC = kH = 1."""
    L1, a1, b1 = lab1[..., 0], lab1[..., 1], lab1[..., 2]
    L2, a2, b2 = lab2[..., 0], lab2[..., 1], lab2[..., 2]
    C1, C2 = np.hypot(a1, b1), np.hypot(a2, b2)
    Cm = 0.5 * (C1 + C2)
    G = 0.5 * (1 - np.sqrt(Cm ** 7 / (Cm ** 7 + 25.0 ** 7)))
    a1p, a2p = (1 + G) * a1, (1 + G) * a2
    C1p, C2p = np.hypot(a1p, b1), np.hypot(a2p, b2)
    h1 = np.where((a1p == 0) & (b1 == 0), 0.0, np.degrees(np.arctan2(b1, a1p)) % 360)
    h2 = np.where((a2p == 0) & (b2 == 0), 0.0, np.degrees(np.arctan2(b2, a2p)) % 360)
    dL = L2 - L1
    dC = C2p - C1p
    zero = C1p * C2p == 0
    dh = h2 - h1
    dh = np.where(dh > 180, dh - 360, np.where(dh < -180, dh + 360, dh))
    dh = np.where(zero, 0.0, dh)
    dH = 2 * np.sqrt(C1p * C2p) * np.sin(np.radians(dh / 2))
    Lm = 0.5 * (L1 + L2)
    Cmp = 0.5 * (C1p + C2p)
    hs = h1 + h2
    hm = np.where(zero, hs, np.where(np.abs(h1 - h2) <= 180, hs / 2,
                                     np.where(hs < 360, (hs + 360) / 2, (hs - 360) / 2)))
    T = (1 - 0.17 * np.cos(np.radians(hm - 30)) + 0.24 * np.cos(np.radians(2 * hm))
         + 0.32 * np.cos(np.radians(3 * hm + 6)) - 0.20 * np.cos(np.radians(4 * hm - 63)))
    dtheta = 30 * np.exp(-(((hm - 275) / 25) ** 2))
    RC = 2 * np.sqrt(Cmp ** 7 / (Cmp ** 7 + 25.0 ** 7))
    SL = 1 + 0.015 * (Lm - 50) ** 2 / np.sqrt(20 + (Lm - 50) ** 2)
    SC = 1 + 0.045 * Cmp
    SH = 1 + 0.015 * Cmp * T
    RT = -np.sin(np.radians(2 * dtheta)) * RC
    return np.sqrt((dL / SL) ** 2 + (dC / SC) ** 2 + (dH / SH) ** 2 + RT * (dC / SC) * (dH / SH))


def mean_ciede2000(xyz1, xyz2):
    w = d65_white()
    return float(np.mean(ciede2000(xyz_to_lab(np.maximum(xyz1, 0), w), xyz_to_lab(np.maximum(xyz2, 0), w))))


def block_mean(img, b):
    h, w = img.shape[0] // b * b, img.shape[1] // b * b
    return img[:h, :w].reshape(h // b, b, w // b, b, -1).mean(axis=(1, 3))


# ------------------------------------------------------------------- patches
def load_bpt(path):
    """[(du, dv, P)] with P[i, j] the control point (i along u, j along v)."""
    toks = []
    with open(path) as f:
        for line in f:
            if line.strip():
                toks.append(line.split())
    n = int(toks[0][0])
    k = 1
    out = []
    for _ in range(n):
        du, dv = int(toks[k][0]), int(toks[k][1])
        k += 1
        P = np.array([[float(x) for x in toks[k + r]] for r in range((du + 1) * (dv + 1))])
        k += (du + 1) * (dv + 1)
        out.append((du, dv, P.reshape(du + 1, dv + 1, 3)))
    return out


def _bernstein(n, t):
    t = np.asarray(t, dtype=float)
    B = np.stack([math.comb(n, i) * t ** i * (1 - t) ** (n - i) for i in range(n + 1)], -1)
    if n == 0:
        return B, np.zeros_like(B)
    Bm = np.stack([math.comb(n - 1, i) * t ** i * (1 - t) ** (n - 1 - i) for i in range(n)], -1)
    dB = np.zeros_like(B)
    dB[..., 1:] += n * Bm
    dB[..., :-1] -= n * Bm
    return B, dB


def patch_eval(du, dv, P, u, v):
    Bu, dBu = _bernstein(du, u)
    Bv, dBv = _bernstein(dv, v)
    S = np.einsum("ui,vj,ijc->uvc", Bu, Bv, P)
    Su = np.einsum("ui,vj,ijc->uvc", dBu, Bv, P)
    Sv = np.einsum("ui,vj,ijc->uvc", Bu, dBv, P)
    return S, Su, Sv


def transform_matrix(tr):
    """host/scene/scene.c's M = T R_n ... R_1 S."""
    M = np.eye(4)
    if not tr:
        return M
    sc = tr.get("scale", 1.0)
    sc = [sc] * 3 if isinstance(sc, (int, float)) else sc
    M[:3, :3] = np.diag(sc)
    rots = tr.get("rotate_deg")
    if rots:
        if not isinstance(rots[0], list):
            rots = [rots]
        for r in rots:
            a = np.array(r[:3], dtype=float)
            a /= np.linalg.norm(a)
            deg = r[3] % 360.0
            exact = {0.0: (1, 0), 90.0: (0, 1), 180.0: (-1, 0), 270.0: (0, -1)}
            cs, sn = exact.get(deg, (math.cos(math.radians(deg)), math.sin(math.radians(deg))))
            x, y, z = a
            k = 1 - cs
            R = np.eye(4)
            R[:3, :3] = [[cs + x * x * k, x * y * k - z * sn, x * z * k + y * sn],
                         [y * x * k + z * sn, cs + y * y * k, y * z * k - x * sn],
                         [z * x * k - y * sn, z * y * k + x * sn, cs + z * z * k]]
            M = R @ M
    M[:3, 3] = tr.get("translate", [0, 0, 0])
    return M


def tessellate(patches, M, res):
    """One triangle mesh of the patches, transformed by M: per patch a
    (res+1)^2 grid in (u, v); positions, unit normals along S_u x S_v (the
    film's front, as irid orients it; at a collapsed edge taken a little
    inside), the patch's (u, v) as texture coordinates, and triangles wound so
    that their geometric normal points the same way."""
    V, N, UV, F = [], [], [], []
    t = np.linspace(0.0, 1.0, res + 1)
    base = 0
    for du, dv, P in patches:
        Pw = P @ M[:3, :3].T + M[:3, 3]
        S, Su, Sv = patch_eval(du, dv, Pw, t, t)
        n = np.cross(Su, Sv)
        ln = np.linalg.norm(n, axis=-1)
        bad = ln < 1e-9 * max(1.0, float(np.abs(Pw).max())) ** 2
        if bad.any():  # a collapsed edge: the normal just inside the patch
            e = 1e-4
            tu = np.clip(t, e, 1 - e)
            _, Su2, Sv2 = patch_eval(du, dv, Pw, tu, tu)
            n2 = np.cross(Su2, Sv2)
            n = np.where(bad[..., None], n2, n)
            ln = np.linalg.norm(n, axis=-1)
        n = n / ln[..., None]
        uu, vv = np.meshgrid(t, t, indexing="ij")
        V.append(S.reshape(-1, 3))
        N.append(n.reshape(-1, 3))
        UV.append(np.stack([uu, vv], -1).reshape(-1, 2))
        idx = base + np.arange((res + 1) ** 2).reshape(res + 1, res + 1)
        a, b, c, d = idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]
        # (u0,v0) (u1,v0) (u1,v1): edge1 along u, edge2 along u+v -> S_u x S_v
        F.append(np.stack([a, b, c], -1).reshape(-1, 3))
        F.append(np.stack([a, c, d], -1).reshape(-1, 3))
        base += (res + 1) ** 2
    V, N, UV, F = np.concatenate(V), np.concatenate(N), np.concatenate(UV), np.concatenate(F)
    # drop triangles of zero area (collapsed edges)
    e1, e2 = V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]
    area = np.linalg.norm(np.cross(e1, e2), axis=-1)
    F = F[area > 1e-14]
    return V, N, UV, F


def write_ply(path, V, N, UV, F):
    """A binary little-endian PLY (x y z nx ny nz u v; vertex_indices)."""
    vert = np.empty(len(V), dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("nx", "<f4"), ("ny", "<f4"),
                                   ("nz", "<f4"), ("u", "<f4"), ("v", "<f4")])
    vert["x"], vert["y"], vert["z"] = V[:, 0], V[:, 1], V[:, 2]
    vert["nx"], vert["ny"], vert["nz"] = N[:, 0], N[:, 1], N[:, 2]
    vert["u"], vert["v"] = UV[:, 0], UV[:, 1]
    face = np.empty(len(F), dtype=[("n", "u1"), ("i", "<i4", (3,))])
    face["n"] = 3
    face["i"] = F
    with open(path, "wb") as f:
        f.write((f"ply\nformat binary_little_endian 1.0\nelement vertex {len(V)}\n"
                 "property float x\nproperty float y\nproperty float z\n"
                 "property float nx\nproperty float ny\nproperty float nz\n"
                 "property float u\nproperty float v\n"
                 f"element face {len(F)}\nproperty list uchar int vertex_indices\nend_header\n").encode())
        f.write(vert.tobytes())
        f.write(face.tobytes())


# --------------------------------------------------------------------- scene
def load_scene(path):
    with open(path) as f:
        sc = json.load(f)
    sc["_dir"] = os.path.dirname(os.path.abspath(path))
    sc["_file"] = path
    return sc
