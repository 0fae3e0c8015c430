"""Mitsuba 3 plugins and scene translation for the irid peer (bench/mitsuba.sh).

Import after mitsuba.set_variant(...) with a spectral variant (llvm_ad_spectral,
or scalar_spectral).  Everything follows irid's model as docs/renderer.md and
docs/physics.md describe it:

- `iridfilm`, a BSDF: a multilayer thin film (complex indices per wavelength,
  the Airy recurrence of docs/physics.md for s and p, unpolarised) over a base:
  black (the film's R, as a mirror or through GGX), diffuse (light the film lets
  in meets a Lambertian base in optical contact; what leaves at theta_o is
  T_in rho T_out / (pi n_s^2 (1 - rho Rbar)), Rbar the film's cosine-weighted
  underside reflectance), or a clear dielectric slab (the slab's
  interreflections summed exactly).  Roughness is irid's: a GGX lobe
  R(theta_d) D G1 G1 / (4 cos cos) on top of the base's term, with R and T of
  the base's term at the macro-surface angles.  Back faces of opaque bases show
  the base alone (black, or the diffuse base's albedo); a clear base shows the
  reversed stack.  Film modulation chains (docs/modulation.md: Perlin's
  improved noise, f0, ridge, band, ...) are evaluated at the hit's position and
  (u, v).
- `iridenv`, irid's uniform / gradient environment (an infinite emitter,
  sampled by a cosine lobe around `up` mixed with the uniform sphere).
- `iridsphere`, irid's sphere light: isotropic emission from a uniformly drawn
  point of the sphere (intensity L pi r^2), seen only by shadow rays, as the
  kernel's light loop does it.
All radiance is on irid's scale (D65 / 100: a white reflector under an
intensity-1 D65 sky has Y = 1) and zero outside 380-780 nm, irid's range.
"""

import math
import os

import drjit as dr
import mitsuba as mi
import numpy as np

import irid_scene as S

LMIN, LMAX = S.LMIN, S.LMAX
# tables for materials are tabulated 1 nm apart over Mitsuba's wavelength range
TMIN, TMAX = 360, 830

# ------------------------------------------------------------------ helpers


def _table(values, first):
    """A per-nm table as (Float, first, count)."""
    return (mi.Float(np.asarray(values, dtype=np.float32)), first, len(values))


def _lookup1(tab, lam):
    data, first, count = tab
    t = dr.clamp(lam - first, 0.0, count - 1.001)
    i = mi.UInt32(dr.floor(t))
    f = t - mi.Float(i)
    a = dr.gather(mi.Float, data, i)
    b = dr.gather(mi.Float, data, i + 1)
    return a + f * (b - a)


def lookup(tab, lam):
    """Linear interpolation of a per-nm table at each wavelength of a Spectrum."""
    return mi.Spectrum([_lookup1(tab, lam[c]) for c in range(4)])


def inside(lam):
    return mi.Spectrum([dr.select((lam[c] >= LMIN) & (lam[c] <= LMAX), 1.0, 0.0) for c in range(4)])


_D65 = None


def d65(lam):
    global _D65
    if _D65 is None:
        l = np.arange(TMIN, TMAX + 1.0)
        _D65 = _table(S.d65_over_100(l), TMIN)
    return lookup(_D65, lam) * inside(lam)


def spectrum_of(spec, lam):
    """irid's spectra (scenes/README.md, "spectra"): "d65", {"constant": c},
    {"blackbody": T} (Planck relative to 560 nm, kernels/spectrum_kinds.h)."""
    if spec == "d65" or spec is None:
        return d65(lam)
    if isinstance(spec, dict) and "constant" in spec:
        return mi.Spectrum(float(spec["constant"])) * inside(lam)
    if isinstance(spec, dict) and "blackbody" in spec:
        c2t = 1.438776877e7 / float(spec["blackbody"])
        r = 560.0 / lam
        return r * r * r * r * r * (math.exp(c2t / 560.0) - 1.0) / (dr.exp(c2t / lam) - 1.0) * inside(lam)
    raise ValueError(f"unsupported spectrum {spec}")


def spectrum_values(spec):
    """The same on the 1 nm grid 380..780 (numpy), for Mitsuba's built-in emitters."""
    l = np.arange(LMIN, LMAX + 1.0)
    if spec == "d65" or spec is None:
        return S.d65_over_100(l)
    if isinstance(spec, dict) and "constant" in spec:
        return np.full_like(l, float(spec["constant"]))
    if isinstance(spec, dict) and "blackbody" in spec:
        c2t = 1.438776877e7 / float(spec["blackbody"])
        return (560.0 / l) ** 5 * (math.exp(c2t / 560.0) - 1.0) / (np.exp(c2t / l) - 1.0)
    raise ValueError(f"unsupported spectrum {spec}")


# complex numbers as (re, im) pairs of Spectrum
def cmul(a, b):
    return (a[0] * b[0] - a[1] * b[1], a[0] * b[1] + a[1] * b[0])


def cdiv(a, b):
    inv = dr.rcp(b[0] * b[0] + b[1] * b[1])
    return ((a[0] * b[0] + a[1] * b[1]) * inv, (a[1] * b[0] - a[0] * b[1]) * inv)


def cadd(a, b):
    return (a[0] + b[0], a[1] + b[1])


def csub(a, b):
    return (a[0] - b[0], a[1] - b[1])


def csqrt_up(z):
    """sqrt(z) on the branch Im >= 0 (Re >= 0 where Im = 0), for Im z >= 0."""
    r = dr.sqrt(z[0] * z[0] + z[1] * z[1])
    re = dr.sqrt(dr.maximum(0.5 * (r + z[0]), 0.0))
    im = dr.sqrt(dr.maximum(0.5 * (r - z[0]), 0.0))
    # accurate small parts: Im = b / (2 Re) where Re dominates, Re = b / (2 Im) where Im does
    im = dr.select(z[0] > 0, z[1] / dr.maximum(2.0 * re, 1e-30), im)
    re = dr.select(z[0] > 0, re, z[1] / dr.maximum(2.0 * im, 1e-30))
    re = dr.select((z[0] <= 0) & (z[1] == 0), 0.0, re)
    return (re, im)


def cabs2(a):
    return a[0] * a[0] + a[1] * a[1]


def mean4(s):
    return 0.25 * (s[0] + s[1] + s[2] + s[3])


# ------------------------------------------------------- Perlin noise, chains
_PERM = None


def _perm():
    global _PERM
    if _PERM is None:
        # Ken Perlin's published permutation of 0..255 ("Improving Noise", 2002)
        p = [151, 160, 137, 91, 90, 15, 131, 13, 201, 95, 96, 53, 194, 233, 7, 225, 140, 36, 103, 30, 69, 142,
             8, 99, 37, 240, 21, 10, 23, 190, 6, 148, 247, 120, 234, 75, 0, 26, 197, 62, 94, 252, 219, 203, 117,
             35, 11, 32, 57, 177, 33, 88, 237, 149, 56, 87, 174, 20, 125, 136, 171, 168, 68, 175, 74, 165, 71,
             134, 139, 48, 27, 166, 77, 146, 158, 231, 83, 111, 229, 122, 60, 211, 133, 230, 220, 105, 92, 41,
             55, 46, 245, 40, 244, 102, 143, 54, 65, 25, 63, 161, 1, 216, 80, 73, 209, 76, 132, 187, 208, 89,
             18, 169, 200, 196, 135, 130, 116, 188, 159, 86, 164, 100, 109, 198, 173, 186, 3, 64, 52, 217, 226,
             250, 124, 123, 5, 202, 38, 147, 118, 126, 255, 82, 85, 212, 207, 206, 59, 227, 47, 16, 58, 17, 182,
             189, 28, 42, 223, 183, 170, 213, 119, 248, 152, 2, 44, 154, 163, 70, 221, 153, 101, 155, 167, 43,
             172, 9, 129, 22, 39, 253, 19, 98, 108, 110, 79, 113, 224, 232, 178, 185, 112, 104, 218, 246, 97,
             228, 251, 34, 242, 193, 238, 210, 144, 12, 191, 179, 162, 241, 81, 51, 145, 235, 249, 14, 239,
             107, 49, 192, 214, 31, 181, 199, 106, 157, 184, 84, 204, 176, 115, 121, 50, 45, 127, 4, 150, 254,
             138, 236, 205, 93, 222, 114, 67, 29, 24, 72, 243, 141, 128, 195, 78, 66, 215, 61, 156, 180]
        assert len(p) == 256
        _PERM = mi.UInt32(p + p)  # doubled, so that P[x + y] needs no wrap for x, y < 256
    return _PERM


NOISE_RAW_MAX = 1.0363538   # docs/modulation.md: the raw noise's largest |value|
NOISE1_RAW_MAX = 0.8924003  # ... along the line (t, 0.5, 0.5)


def _fade(t):
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0)


def _grad(h, x, y, z):
    h = h & 15
    a = dr.select(h < 8, x, y)
    b = dr.select(h < 4, y, dr.select((h == 12) | (h == 14), x, z))
    return dr.select((h & 1) != 0, -a, a) + dr.select((h & 2) != 0, -b, b)


def noise3_raw(x, y, z):
    """Perlin's improved noise (Perlin 2002): gradients hashed through his
    permutation at the cell's corners, quintic fade, trilinear blend."""
    P = _perm()

    def g(i):
        return dr.gather(mi.UInt32, P, i)

    fx, fy, fz = dr.floor(x), dr.floor(y), dr.floor(z)

    def cell(f):
        m = f - 256.0 * dr.floor(f * (1.0 / 256.0))
        return mi.UInt32(dr.clamp(m, 0.0, 255.0))

    X, Y, Z = cell(fx), cell(fy), cell(fz)
    x, y, z = x - fx, y - fy, z - fz
    u, v, w = _fade(x), _fade(y), _fade(z)
    A = g(X) + Y
    B = g(X + 1) + Y
    AA, AB = g(A) + Z, g(A + 1) + Z
    BA, BB = g(B) + Z, g(B + 1) + Z
    x1, y1, z1 = x - 1.0, y - 1.0, z - 1.0
    e00 = dr.lerp(_grad(g(AA), x, y, z), _grad(g(BA), x1, y, z), u)
    e10 = dr.lerp(_grad(g(AB), x, y1, z), _grad(g(BB), x1, y1, z), u)
    e01 = dr.lerp(_grad(g(AA + 1), x, y, z1), _grad(g(BA + 1), x1, y, z1), u)
    e11 = dr.lerp(_grad(g(AB + 1), x, y1, z1), _grad(g(BB + 1), x1, y1, z1), u)
    return dr.lerp(dr.lerp(e00, e10, v), dr.lerp(e01, e11, v), w)


def noise3(x, y, z):
    return dr.clamp(noise3_raw(x, y, z) * (1.0 / NOISE_RAW_MAX), -1.0, 1.0)


def noise1(t):
    return dr.clamp(noise3_raw(t, mi.Float(0.5), mi.Float(0.5)) * (1.0 / NOISE1_RAW_MAX), -1.0, 1.0)


def _vec3(v, default):
    if v is None:
        return [default] * 3
    if isinstance(v, (int, float)):
        return [float(v)] * 3
    return [float(c) for c in v]


def expr(e, p, u, v):
    """An expression of docs/modulation.md at position p (Point3f), (u, v)."""
    if isinstance(e, (int, float)):
        return mi.Float(float(e))
    if e == "u":
        return u
    if e == "v":
        return v
    (k, a), = e.items()
    if k == "noise":
        amp = float(a.get("amplitude", 1.0))
        if a["of"] == "x":
            f = _vec3(a.get("frequency"), 1.0)
            o = _vec3(a.get("offset"), 0.0)
            return amp * noise3(f[0] * p.x + o[0], f[1] * p.y + o[1], f[2] * p.z + o[2])
        t = expr(a["of"], p, u, v)
        return amp * noise1(float(a.get("frequency", 1.0)) * t + float(a.get("offset", 0.0)))
    if k == "f0":
        t = expr(a, p, u, v)
        return (1.0 + noise1(t)) * t
    if k == "ridge":
        if isinstance(a, dict):
            t, h, wd = (expr(a[n], p, u, v) for n in ("t", "height", "width"))
        else:
            t, h, wd = (expr(x, p, u, v) for x in a)
        s = t - dr.floor(t) - 0.5
        w = dr.minimum(wd, 0.5)
        r = s / dr.maximum(w, 1e-30)
        q = 1.0 - r * r
        return dr.select((wd > 0) & (dr.abs(s) < w), h * q * q, 0.0)
    if k == "band":
        if isinstance(a, dict) and "of" in a:
            t = expr(a["of"], p, u, v)
            lo, hi = float(a.get("from", 0.6)), float(a.get("to", 0.8))
            ramp, height = float(a.get("ramp", 0.05)), float(a.get("height", 10.0))
        else:
            t = expr(a, p, u, v)
            lo, hi, ramp, height = 0.6, 0.8, 0.05, 10.0
        c, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
        return height * dr.clamp((half - dr.abs(c - t)) / ramp, 0.0, 1.0)
    if k == "sum":
        out = expr(a[0], p, u, v)
        for x in a[1:]:
            out = out + expr(x, p, u, v)
        return out
    if k == "product":
        out = expr(a[0], p, u, v)
        for x in a[1:]:
            out = out * expr(x, p, u, v)
        return out
    if k == "neg":
        return -expr(a, p, u, v)
    raise ValueError(f"unsupported modulation expression {e}")


def chain(steps, m, p, u, v):
    for st in steps:
        st = {k: x for k, x in st.items() if k != "comment"}
        (k, a), = st.items()
        if k == "add":
            m = m + expr(a, p, u, v)
        elif k == "sub":
            m = m - expr(a, p, u, v)
        elif k == "scale":
            m = m * expr(a, p, u, v)
        elif k == "set":
            m = expr(a, p, u, v)
        elif k == "add_noise":
            m = m + expr({"noise": a}, p, u, v)
        elif k == "clamp":
            lo, hi = a
            if lo is not None:
                m = dr.select(m < lo, lo, m)
            if hi is not None:
                m = dr.select(m > hi, hi, m)
        else:
            raise ValueError(f"unsupported chain step {k}")
    return m


# ---------------------------------------------------------------- the film
def _select_films(stack, sel):
    """1-based film numbers a layer selector picks (scenes/README.md)."""
    n = stack.nfilms
    if sel in (None, "all"):
        return list(range(1, n + 1))
    if isinstance(sel, str) and sel.startswith("material:"):
        name = sel[len("material:"):]
        return [j for j in range(1, n + 1) if stack.materials[stack.mat[j]]["name"] == name]
    return [int(j) for j in sel]


class Film:
    """One stack as a BSDF needs it: per-material index tables, the media in
    front order, the thickness and index modulation, and (for a diffuse base)
    the underside table.  film() evaluates R and T for either side."""

    def __init__(self, stack, film_spec):
        self.stack = stack
        l = np.arange(TMIN, TMAX + 1.0)
        self.nk = []
        self.n550 = []
        for m in stack.materials:
            n, k = S.material_nk(m, l)
            self.nk.append((_table(n, TMIN), _table(k, TMIN)))
            self.n550.append(float(S.material_nk(m, np.array([550.0]))[0][0]))
        self.lossless = stack.lossless()
        M = len(stack.mat)
        # thickness modulation: each modulated film reads one slot, a distinct (chain, d) pair
        self.slot_of = [-1] * M
        self.slots = []  # (chain, d_nm)
        fs = film_spec or {}
        for ent in fs.get("thickness", []):
            ch = ent["chain"]
            for j in _select_films(stack, ent.get("layers", "all")):
                key = (id(ch), stack.d[j])
                for si, (c2, d2) in enumerate(self.slots):
                    if (id(c2), d2) == key:
                        self.slot_of[j] = si
                        break
                else:
                    self.slots.append((ch, stack.d[j]))
                    self.slot_of[j] = len(self.slots) - 1
        # index modulation applies to a material (every film of it, and a
        # half-space of the same material: host/render/specialize.c)
        self.index_chain = [None] * len(stack.materials)
        for ent in fs.get("index", []):
            for j in _select_films(stack, ent.get("layers", "all")):
                self.index_chain[stack.mat[j]] = ent["chain"]
        self.under = None
        self._arrays = {}

    def arrays(self, reverse):
        if reverse not in self._arrays:
            order = list(range(len(self.stack.mat)))
            if reverse:
                order = order[::-1]
            self._arrays[reverse] = (order,
                                     mi.UInt32([self.stack.mat[i] for i in order]),
                                     mi.Float([self.stack.d[i] for i in order]),
                                     mi.Int32([self.slot_of[i] for i in order]))
        return self._arrays[reverse]

    def need_under(self):
        if self.under is None:
            rbar, ns2 = S.underside(self.stack)
            self.under = (_table(rbar, LMIN), _table(ns2, LMIN))

    def prepare(self, si):
        """What does not depend on the angle: N^2 of every material at the
        hit's wavelengths (index-modulated at the hit), the modulated
        thickness slots."""
        lam = si.wavelengths
        p, u, v = si.p, si.uv.x, si.uv.y
        N2 = []
        for m, (tn, tk) in enumerate(self.nk):
            n = lookup(tn, lam)
            if self.index_chain[m] is not None:
                n = n + (chain(self.index_chain[m], mi.Float(self.n550[m]), p, u, v) - self.n550[m])
            k = lookup(tk, lam)
            N2.append((n * n - k * k, 2.0 * n * k))
        slots = [dr.maximum(chain(ch, mi.Float(d), p, u, v), 0.0) for ch, d in self.slots]
        return {"N2": N2, "slots": slots, "lam": lam}

    def film(self, pre, cos_i, reverse=False, need_t=True):
        """Unpolarised R, T (Spectrum) at incidence cos_i (Float, > 0).  Front:
        from the ambient.  Reverse: the reversed stack entered from the
        substrate at the angle Snell's law gives for a ray that arrived at
        cos_i through the ambient (irid's back face); where the light cannot
        propagate in the substrate, R = 1, T = 0."""
        order, mat_arr, d_arr, slot_arr = self.arrays(reverse)
        M = len(order)
        N2 = pre["N2"]
        lam = pre["lam"]
        mats = [self.stack.mat[i] for i in order]
        amb = self.stack.mat[0]
        n_amb = dr.sqrt(N2[amb][0])  # the ambient is lossless
        sin2 = dr.maximum(1.0 - cos_i * cos_i, 0.0)
        s2 = n_amb * n_amb * sin2
        nmat = len(N2)
        q = [csqrt_up((N2[m][0] - s2, N2[m][1])) for m in range(nmat)]
        if not reverse:
            q[amb] = (n_amb * cos_i, mi.Spectrum(0.0))
        evan = (N2[mats[0]][0] - s2 <= 1e-12) if reverse else None
        if reverse:
            q0r = dr.maximum(q[mats[0]][0], 1e-6)
            q[mats[0]] = (q0r, mi.Spectrum(0.0))
        k0 = 2.0 * math.pi / lam

        def iface(qa, Na, qb, Nb):
            dens = cadd(qa, qb)
            rs = cdiv(csub(qa, qb), dens)
            ts = cdiv((2.0 * qa[0], 2.0 * qa[1]), dens)
            A, B = cmul(Nb, qa), cmul(Na, qb)
            denp = cadd(A, B)
            rp = cdiv(csub(A, B), denp)
            tp = cdiv((2.0 * A[0], 2.0 * A[1]), denp)
            return rs, ts, rp, tp

        # the last interface: the last film (or the incident medium) over the exit medium
        ma, mb = mats[M - 2], mats[M - 1]
        rs, ts, rp, tp = iface(q[ma], N2[ma], q[mb], N2[mb])
        one = mi.Spectrum(1.0)
        zero = mi.Spectrum(0.0)
        if M > 2:
            def pick(idx):
                m = dr.gather(mi.UInt32, mat_arr, idx)
                qa0, qa1, Na0, Na1 = q[0][0], q[0][1], N2[0][0], N2[0][1]
                for j in range(1, nmat):
                    c = m == j
                    qa0 = dr.select(c, q[j][0], qa0)
                    qa1 = dr.select(c, q[j][1], qa1)
                    Na0 = dr.select(c, N2[j][0], Na0)
                    Na1 = dr.select(c, N2[j][1], Na1)
                Sp = mi.Spectrum  # one type for the loop state, whatever the selects return
                return (Sp(qa0), Sp(qa1)), (Sp(Na0), Sp(Na1))

            def body(b, gs0, gs1, gp0, gp1, ts0, ts1, tp0, tp1, qb0, qb1, Nb0, Nb1):
                qb, Nb = (qb0, qb1), (Nb0, Nb1)
                qa, Na = pick(b - 1)
                d = dr.gather(mi.Float, d_arr, b)
                sl = dr.gather(mi.Int32, slot_arr, b)
                for k, val in enumerate(pre["slots"]):
                    d = dr.select(sl == k, val, d)
                # e = exp(i k0 d q_b): phase through film b
                ph = k0 * d
                att = dr.exp(-ph * qb[1])
                sn, cs = dr.sincos(ph * qb[0])
                e = (att * cs, att * sn)
                e2 = cmul(e, e)
                r_s, t_s, r_p, t_p = iface(qa, Na, qb, Nb)
                ge = cmul((gs0, gs1), e2)
                den = cadd((one, zero), cmul(r_s, ge))
                ts_n = cdiv(cmul(cmul(t_s, (ts0, ts1)), e), den)
                gs_n = cdiv(cadd(r_s, ge), den)
                ge = cmul((gp0, gp1), e2)
                den = cadd((one, zero), cmul(r_p, ge))
                tp_n = cdiv(cmul(cmul(t_p, (tp0, tp1)), e), den)
                gp_n = cdiv(cadd(r_p, ge), den)
                return (b - 1,) + tuple(mi.Spectrum(x) for x in (
                    gs_n[0], gs_n[1], gp_n[0], gp_n[1], ts_n[0], ts_n[1], tp_n[0], tp_n[1],
                    qa[0], qa[1], Na[0], Na[1]))

            mlast = mats[M - 2]
            state = (mi.UInt32(M - 2),) + tuple(mi.Spectrum(x) for x in (
                rs[0], rs[1], rp[0], rp[1], ts[0], ts[1], tp[0], tp[1],
                q[mlast][0], q[mlast][1], N2[mlast][0], N2[mlast][1]))
            out = dr.while_loop(state, lambda b, *rest: b >= 1, body)
            rs, rp, ts, tp = (out[1], out[2]), (out[3], out[4]), (out[5], out[6]), (out[7], out[8])
        R = 0.5 * (cabs2(rs) + cabs2(rp))
        if self.lossless or not need_t:
            T = 1.0 - R
        else:
            q0 = q[mats[0]]
            qs = q[mats[M - 1]]
            Ns2 = N2[mats[M - 1]]
            n0sq = N2[mats[0]][0]
            Ts = cabs2(ts) * qs[0] / q0[0]
            # T_p = |t'_p|^2 n0^2 Re(conj(q_s) N_s / conj(N_s)) / (|N_s|^2 q0)
            Ns = csqrt_up(Ns2)
            ratio = cdiv(Ns, (Ns[0], -Ns[1]))
            re = qs[0] * ratio[0] + qs[1] * ratio[1]
            Tp = cabs2(tp) * n0sq * re / (cabs2(Ns) * q0[0])
            T = 0.5 * (Ts + Tp)
        if evan is not None:
            R = dr.select(evan, 1.0, R)
            T = dr.select(evan, 0.0, T)
        return R, T

    def gain(self, rho, lam):
        """1 / (n_s^2 (1 - rho Rbar)) of the diffuse base."""
        rbar = lookup(self.under[0], lam)
        ns2 = lookup(self.under[1], lam)
        return dr.rcp(ns2 * dr.maximum(1.0 - rho * rbar, 1e-6))


# ---------------------------------------------------------------- the BSDF
_REGISTRY = {}


def _ggx_g1(c, a2):
    return 2.0 * c / (c + dr.sqrt(a2 + (1.0 - a2) * c * c))


def _ggx_d(nh, a2):
    k = nh * nh * (a2 - 1.0) + 1.0
    return a2 / (math.pi * k * k)


class IridFilm(mi.BSDF):
    """irid's film over a base (module docstring).  Property `key`: the
    entry of _REGISTRY with the material (register_material)."""

    def __init__(self, props):
        mi.BSDF.__init__(self, props)
        cfg = _REGISTRY[props["key"]]
        self.film = cfg["film"]
        self.base = cfg["base"]
        self.alpha = float(cfg["roughness"])
        self.one_sided = bool(cfg["one_sided"])
        self.albedo = cfg["albedo"]
        self.base_n = float(cfg.get("base_n", 1.5))
        F = mi.BSDFFlags
        sides = F.FrontSide | F.BackSide
        comps = []
        if self.alpha > 0:
            comps.append(F.GlossyReflection | F.FrontSide)
        elif self.film is not None:
            comps.append(F.DeltaReflection | sides)
        if self.base == "diffuse":
            comps.append(F.DiffuseReflection | sides)
            if self.film is not None:
                self.film.need_under()
        if self.base == "dielectric":
            comps.append(F.DeltaTransmission | sides)
            if self.alpha == 0 and self.film is None:
                comps.append(F.DeltaReflection | sides)
        flags = comps[0]
        for c in comps[1:]:
            flags = flags | c
        self.m_components = comps
        self.m_flags = flags
        # the back shows the reversed film only through a clear base whose substrate is lossless
        self.back_film = (self.film is not None and self.base == "dielectric" and not self.one_sided
                          and self._substrate_clear())

    def _substrate_clear(self):
        st = self.film.stack
        l = np.arange(LMIN, LMAX + 1.0)
        return bool(np.all(S.material_nk(st.materials[st.mat[-1]], l)[1] == 0))

    # -- the parts every method shares
    def _prep(self, si):
        ci = mi.Frame3f.cos_theta(si.wi)
        front = ci > 0
        c = dr.maximum(dr.abs(ci), 1e-6)
        lam = si.wavelengths
        P = {"front": front, "ci": c, "lam": lam}
        rho = spectrum_of(self.albedo, lam) if self.base == "diffuse" else mi.Spectrum(0.0)
        P["rho"] = rho
        if self.film is not None:
            pre = self.film.prepare(si)
            P["pre"] = pre
            # R and T at the incidence angle (front; from behind only through a clear base)
            need_t = self.base != "black"
            if self.base == "black" and self.alpha > 0:
                R, T = mi.Spectrum(1.0), mi.Spectrum(0.0)
            else:
                R, T = self.film.film(pre, c, False, need_t)
                if self.back_film:
                    Rb_, Tb_ = self.film.film(pre, c, True, True)
                    R = dr.select(front, R, Rb_)
                    T = dr.select(front, T, Tb_)
            film_here = front | self.back_film
            R = dr.select(film_here, R, 0.0)
            T = dr.select(film_here, T, 1.0)
        else:
            film_here = mi.Bool(False)
            R, T = mi.Spectrum(0.0), mi.Spectrum(1.0)
        P["film_here"] = film_here
        if self.base == "dielectric" and self.alpha == 0:
            R, T = self._slab(P, R, T, si)
        P["R"], P["T"] = R, T
        rm = mean4(R)
        tm = mean4(T) if self.base != "black" else mi.Float(0.0)
        P["pr"] = dr.select(rm + tm > 1e-12, rm / dr.maximum(rm + tm, 1e-12), 0.0)
        P["alive"] = rm + tm > 1e-12
        return P

    def _slab(self, P, R, T, si):
        """The clear base: a slab of index base_n whose far face meets the
        ambient; its interreflections summed (render.cl, docs/renderer.md)."""
        c = P["ci"]
        nb = self.base_n
        if self.film is not None:
            amb = self.film.stack.mat[0]
            n0 = dr.sqrt(P["pre"]["N2"][amb][0])
        else:
            n0 = mi.Spectrum(1.0)
        s2 = (n0 / nb) * (n0 / nb) * dr.maximum(1.0 - c * c, 0.0)
        cb = dr.sqrt(dr.maximum(1.0 - s2, 0.0))
        rs = (nb * cb - n0 * c) / (nb * cb + n0 * c)
        rp = (n0 * cb - nb * c) / (n0 * cb + nb * c)
        Rb = dr.select(s2 < 1.0, 0.5 * (rs * rs + rp * rp), 1.0)
        front = P["front"]
        if self.film is not None:
            if self.back_film:
                Ro, To = self.film.film(P["pre"], c, True, True)
            else:
                Ro, To = mi.Spectrum(0.0), mi.Spectrum(0.0)
            den = 1.0 - Rb * Ro
            Rf = R + T * Rb * To / den
            Tf = T * (1.0 - Rb) / den
            den2 = 1.0 - Rb * R
            Rk = Rb + (1.0 - Rb) * (1.0 - Rb) * R / den2
            Tk = (1.0 - Rb) * T / den2
            film_front = front
            return dr.select(film_front, Rf, Rk), dr.select(film_front, Tf, Tk)
        den2 = 1.0 - Rb * R
        return Rb + (1.0 - Rb) * (1.0 - Rb) * R / den2, (1.0 - Rb) * T / den2

    def _lobes(self, P, si, wo):
        """BSDF value times |cos theta_o| (non-delta lobes) and their pdf."""
        front = P["front"]
        ci = P["ci"]
        co_s = mi.Frame3f.cos_theta(wo)
        same = dr.select(front, co_s > 0, co_s < 0)
        co = dr.maximum(dr.abs(co_s), 1e-6)
        val = mi.Spectrum(0.0)
        pdf = mi.Float(0.0)
        pr = P["pr"]
        if self.base == "diffuse":
            rho = P["rho"]
            if self.film is not None:
                _, To = self.film.film(P["pre"], co, False, True)
                fd = P["T"] * To * rho * self.film.gain(rho, P["lam"]) * (1.0 / math.pi)
                fd = dr.select(front, fd, rho * (1.0 / math.pi))  # the back: the base alone
                pd = dr.select(front, 1.0 - pr, 1.0)
            else:
                fd = rho * (1.0 / math.pi)
                pd = mi.Float(1.0)
            val += fd * co
            pdf += pd * co * (1.0 / math.pi)
        if self.alpha > 0 and self.film is not None:
            a2 = self.alpha * self.alpha
            wi = si.wi
            h = dr.normalize(wi + wo)
            nh = dr.maximum(mi.Frame3f.cos_theta(h), 0.0)
            cd = dr.maximum(dr.dot(wo, h), 1e-6)
            Rh, _ = self.film.film(P["pre"], cd, False, False)
            fs = Rh * (_ggx_d(nh, a2) * _ggx_g1(ci, a2) * _ggx_g1(co, a2) / (4.0 * ci * co))
            ok = front & (nh > 0)
            val += dr.select(ok, fs * co, 0.0)
            distr = mi.MicrofacetDistribution(mi.MicrofacetType.GGX, self.alpha, True)
            ps = distr.pdf(wi, h) / (4.0 * cd)
            pdf += dr.select(ok, pr * ps, 0.0)
        val = dr.select(same & P["alive"], val, 0.0)
        pdf = dr.select(same & P["alive"], pdf, 0.0)
        return val, pdf

    def _sample(self, P, si, s1, s2):
        bs = dr.zeros(mi.BSDFSample3f)
        bs.eta = 1.0
        F = mi.BSDFFlags
        front = P["front"]
        wi = si.wi
        pr = P["pr"]
        weight = mi.Spectrum(0.0)
        sgn = dr.select(front, 1.0, -1.0)
        reflect_pick = (s1 < pr) & P["alive"]
        if self.alpha == 0:
            # a mirror-like film: reflect with probability pr
            wr = mi.Vector3f(-wi.x, -wi.y, wi.z)
            if self.film is not None or self.base == "dielectric":
                bs.wo = dr.select(reflect_pick, wr, bs.wo)
                bs.pdf = dr.select(reflect_pick, pr, bs.pdf)
                bs.sampled_type = dr.select(reflect_pick, mi.UInt32(+F.DeltaReflection), bs.sampled_type)
                bs.sampled_component = dr.select(reflect_pick, 0, bs.sampled_component)
                weight = dr.select(reflect_pick, P["R"] / dr.maximum(pr, 1e-12), weight)
            if self.base == "diffuse":
                pick = ~reflect_pick & P["alive"]
                w = mi.warp.square_to_cosine_hemisphere(s2)
                w = mi.Vector3f(w.x, w.y, w.z * sgn)
                val, pdf = self._lobes(P, si, w)
                bs.wo = dr.select(pick, w, bs.wo)
                bs.pdf = dr.select(pick, pdf, bs.pdf)
                bs.sampled_type = dr.select(pick, mi.UInt32(+F.DiffuseReflection), bs.sampled_type)
                bs.sampled_component = dr.select(pick, len(self.m_components) - 1, bs.sampled_component)
                weight = dr.select(pick, val / dr.maximum(pdf, 1e-20), weight)
            if self.base == "dielectric":
                pick = ~reflect_pick & P["alive"]
                bs.wo = dr.select(pick, -wi, bs.wo)
                bs.pdf = dr.select(pick, 1.0 - pr, bs.pdf)
                bs.sampled_type = dr.select(pick, mi.UInt32(+F.DeltaTransmission), bs.sampled_type)
                bs.sampled_component = dr.select(pick, len(self.m_components) - 1, bs.sampled_component)
                weight = dr.select(pick, P["T"] / dr.maximum(1.0 - pr, 1e-12), weight)
            return bs, weight
        # a rough film: GGX (visible normals) with probability pr on the front
        distr = mi.MicrofacetDistribution(mi.MicrofacetType.GGX, self.alpha, True)
        m, _ = distr.sample(mi.Vector3f(wi.x, wi.y, dr.abs(wi.z)), s2)
        wg = mi.reflect(mi.Vector3f(wi.x, wi.y, dr.abs(wi.z)), m)
        spec_pick = reflect_pick & front
        if self.base == "diffuse":
            wd = mi.warp.square_to_cosine_hemisphere(mi.Point2f(dr.clamp((s1 - pr) / dr.maximum(1.0 - pr, 1e-12),
                                                                         0.0, 0.99999994), s2.y))
            # reuse s2 for the GGX sample and the rescaled s1 with s2.y for the cosine lobe
            wd = mi.Vector3f(wd.x, wd.y, wd.z * sgn)
            wo = dr.select(spec_pick, wg, wd)
        else:
            wo = wg
        val, pdf = self._lobes(P, si, wo)
        ok = dr.select(spec_pick, True, self.base == "diffuse") & P["alive"] & (pdf > 0)
        if self.base == "dielectric":
            pick_t = ~reflect_pick & P["alive"]
            bs.wo = dr.select(pick_t, -wi, wo)
            bs.pdf = dr.select(pick_t, 1.0 - pr, pdf)
            bs.sampled_type = dr.select(pick_t, mi.UInt32(+F.DeltaTransmission), mi.UInt32(+F.GlossyReflection))
            weight = dr.select(pick_t, P["T"] / dr.maximum(1.0 - pr, 1e-12),
                               dr.select(ok, val / dr.maximum(pdf, 1e-20), 0.0))
            bs.sampled_component = dr.select(pick_t, 1, 0)
            return bs, weight
        bs.wo = wo
        bs.pdf = dr.select(ok, pdf, 0.0)
        bs.sampled_type = dr.select(spec_pick, mi.UInt32(+F.GlossyReflection), mi.UInt32(+F.DiffuseReflection))
        bs.sampled_component = dr.select(spec_pick, 0, 1)
        weight = dr.select(ok, val / dr.maximum(pdf, 1e-20), 0.0)
        return bs, weight

    # -- the Mitsuba interface
    def sample(self, ctx, si, sample1, sample2, active=True):
        P = self._prep(si)
        bs, w = self._sample(P, si, sample1, sample2)
        return bs, dr.select(active, w, 0.0)

    def eval(self, ctx, si, wo, active=True):
        P = self._prep(si)
        val, _ = self._lobes(P, si, wo)
        return dr.select(active, val, 0.0)

    def pdf(self, ctx, si, wo, active=True):
        P = self._prep(si)
        _, pdf = self._lobes(P, si, wo)
        return dr.select(active, pdf, 0.0)

    def eval_pdf(self, ctx, si, wo, active=True):
        P = self._prep(si)
        val, pdf = self._lobes(P, si, wo)
        return dr.select(active, val, 0.0), dr.select(active, pdf, 0.0)

    def eval_pdf_sample(self, ctx, si, wo, sample1, sample2, active=True):
        P = self._prep(si)  # shared by the light's direction and the sampled one
        val, pdf = self._lobes(P, si, wo)
        bs, w = self._sample(P, si, sample1, sample2)
        return dr.select(active, val, 0.0), dr.select(active, pdf, 0.0), bs, dr.select(active, w, 0.0)

    def traverse(self, callback):
        pass

    def parameters_changed(self, keys):
        pass

    def to_string(self):
        return f"IridFilm[base={self.base}, alpha={self.alpha}]"


# --------------------------------------------------------------- emitters
class IridEnv(mi.Emitter):
    """irid's uniform or gradient environment: radiance intensity (horizon +
    (zenith - horizon) max(0, d . up)); sampled by a cosine lobe about `up`
    (probability 3/4) mixed with the uniform sphere."""

    def __init__(self, props):
        mi.Emitter.__init__(self, props)
        cfg = _REGISTRY[props["key"]]
        self.zenith = cfg["zenith"]
        self.horizon = cfg["horizon"]
        self.up = mi.Vector3f(cfg["up"])
        self.frame = mi.Frame3f(dr.normalize(mi.Vector3f(cfg["up"])))
        self.intensity = float(cfg["intensity"])
        self.gradient = cfg["type"] == "gradient"
        self.far = float(cfg["far"])
        self.m_flags = mi.EmitterFlags.Infinite | mi.EmitterFlags.SpatiallyVarying

    def _radiance(self, d, lam):
        z = spectrum_of(self.zenith, lam)
        if not self.gradient:
            return self.intensity * z
        hz = spectrum_of(self.horizon, lam)
        t = dr.maximum(dr.dot(d, self.frame.n), 0.0)
        return self.intensity * (hz + t * (z - hz))

    def _pdf(self, d):
        c = dr.maximum(dr.dot(d, self.frame.n), 0.0)
        return 0.75 * c / math.pi + 0.25 / (4.0 * math.pi)

    def eval(self, si, active=True):
        d = -si.wi
        return dr.select(active, self._radiance(d, si.wavelengths), 0.0)

    def sample_direction(self, it, sample, active=True):
        pick = sample.x < 0.75
        sx = dr.select(pick, sample.x / 0.75, (sample.x - 0.75) / 0.25)
        s = mi.Point2f(dr.minimum(sx, 0.99999994), sample.y)
        dl = mi.warp.square_to_cosine_hemisphere(s)
        d_cos = self.frame.to_world(dl)
        d_uni = mi.warp.square_to_uniform_sphere(s)
        d = dr.select(pick, d_cos, d_uni)
        ds = dr.zeros(mi.DirectionSample3f)
        ds.p = it.p + d * self.far
        ds.n = -d
        ds.d = d
        ds.dist = mi.Float(self.far)
        ds.time = it.time
        ds.pdf = self._pdf(d)
        ds.delta = mi.Bool(False)
        ds.emitter = mi.EmitterPtr(self)
        w = self._radiance(d, it.wavelengths) / dr.maximum(ds.pdf, 1e-20)
        return ds, dr.select(active & (ds.pdf > 0), w, 0.0)

    def pdf_direction(self, it, ds, active=True):
        return dr.select(active, self._pdf(ds.d), 0.0)

    def eval_direction(self, it, ds, active=True):
        return dr.select(active, self._radiance(ds.d, it.wavelengths), 0.0)

    def sample_ray(self, time, wavelength_sample, sample2, sample3, active=True):
        raise NotImplementedError("IridEnv: sample_ray (not needed by the path tracer)")

    def sample_wavelengths(self, si, sample, active=True):
        raise NotImplementedError("IridEnv: sample_wavelengths")

    def bbox(self):
        return mi.ScalarBoundingBox3f()

    def traverse(self, callback):
        pass

    def parameters_changed(self, keys):
        pass

    def to_string(self):
        return "IridEnv[]"


class IridSphere(mi.Emitter):
    """irid's sphere light as the kernel samples it: a point drawn uniformly on
    the sphere emits intensity * pi r^2 * spectrum isotropically (1/r^2 fall-off,
    no cosine at the light); it is not geometry (camera and path rays pass
    through it)."""

    def __init__(self, props):
        mi.Emitter.__init__(self, props)
        cfg = _REGISTRY[props["key"]]
        self.c = mi.Point3f(cfg["position"])
        self.r = float(cfg["radius"])
        self.intensity = float(cfg["intensity"]) * math.pi * self.r * self.r
        self.spec = cfg["spectrum"]
        self.m_flags = mi.EmitterFlags.DeltaPosition

    def sample_direction(self, it, sample, active=True):
        z = 1.0 - 2.0 * sample.x
        ph = 2.0 * math.pi * sample.y
        rr = dr.sqrt(dr.maximum(0.0, 1.0 - z * z))
        sn, cs = dr.sincos(ph)
        p = self.c + self.r * mi.Vector3f(rr * cs, rr * sn, z)
        to = p - it.p
        dist = dr.norm(to)
        ds = dr.zeros(mi.DirectionSample3f)
        ds.p = p
        ds.d = to / dist
        ds.n = -ds.d
        ds.dist = dist
        ds.time = it.time
        ds.pdf = mi.Float(1.0)
        ds.delta = mi.Bool(True)
        ds.emitter = mi.EmitterPtr(self)
        w = self.intensity * spectrum_of(self.spec, it.wavelengths) / (dist * dist)
        return ds, dr.select(active, w, 0.0)

    def pdf_direction(self, it, ds, active=True):
        return mi.Float(0.0)

    def eval_direction(self, it, ds, active=True):
        return mi.Spectrum(0.0)

    def eval(self, si, active=True):
        return mi.Spectrum(0.0)

    def sample_ray(self, time, wavelength_sample, sample2, sample3, active=True):
        raise NotImplementedError("IridSphere: sample_ray")

    def bbox(self):
        return mi.ScalarBoundingBox3f(mi.ScalarPoint3f(self.c) - self.r, mi.ScalarPoint3f(self.c) + self.r)

    def traverse(self, callback):
        pass

    def parameters_changed(self, keys):
        pass

    def to_string(self):
        return "IridSphere[]"


mi.register_bsdf("iridfilm", lambda props: IridFilm(props))
mi.register_emitter("iridenv", lambda props: IridEnv(props))
mi.register_emitter("iridsphere", lambda props: IridSphere(props))


# ---------------------------------------------------------- scene translation
def translate(sc, workdir, width, height, tess=96, sampler="independent", max_depth=None):
    """A Mitsuba scene dict for the irid scene sc (irid_scene.load_scene):
    the same camera, lights, environment and objects (patches tessellated into
    PLY meshes in workdir, `tess` segments per patch side)."""
    os.makedirs(workdir, exist_ok=True)
    cam = sc["camera"]
    depth = int(sc.get("render", {}).get("max_depth", 4)) if max_depth is None else max_depth
    d = {"type": "scene",
         # irid's max_depth counts surface hits (the environment after at most
         # max_depth - 1 of them, the lights' direct term at each of them);
         # Mitsuba's counts path segments (1: emitters seen directly).  The same
         # number keeps every path of irid's except the lights' direct term at
         # the last hit; one more would add the environment after the last hit,
         # which irid never collects (docs: bench/README.md, "Mitsuba 3")
         "integrator": {"type": "path", "max_depth": depth, "rr_depth": 1000},
         "sensor": {"type": "perspective", "fov_axis": "y", "fov": float(cam.get("fov_deg", 40)),
                    "to_world": mi.ScalarTransform4f().look_at(origin=cam["from"], target=cam["at"],
                                                               up=cam.get("up", [0, 1, 0])),
                    "near_clip": 1e-3, "far_clip": 1e4,
                    "film": {"type": "hdrfilm", "width": width, "height": height, "pixel_format": "xyz",
                             "component_format": "float32", "rfilter": {"type": "box"},
                             "sample_border": False},
                    "sampler": {"type": sampler, "sample_count": 4}}}  # mi.render sets the spp
    # extent of the scene, for the environment's far points
    far = 1e3
    env = sc.get("environment")
    if env:
        key = f"env"
        _REGISTRY[key] = {"type": env.get("type", "uniform"),
                          "zenith": env.get("zenith", env.get("spectrum", "d65")),
                          "horizon": env.get("horizon", "d65"),
                          "up": env.get("up", [0, 1, 0]), "intensity": env.get("intensity", 1.0), "far": far}
        if _REGISTRY[key]["type"] not in ("uniform", "gradient") or "map" in env:
            raise ValueError(f"environment type {env.get('type')}: not supported by the Mitsuba peer")
        d["env"] = {"type": "iridenv", "key": key}
    for i, l in enumerate(sc.get("lights", [])):
        if l["type"] == "directional":
            vals = spectrum_values(l.get("spectrum", "d65")) * float(l.get("intensity", 1.0))
            d[f"light{i}"] = {"type": "directional", "direction": [float(c) for c in l["direction"]],
                              "irradiance": {"type": "regular", "wavelength_min": float(LMIN),
                                             "wavelength_max": float(LMAX),
                                             "values": ", ".join(f"{v:.9g}" for v in vals)}}
        elif l["type"] == "sphere":
            key = f"light{i}"
            _REGISTRY[key] = {"position": l["position"], "radius": l["radius"],
                              "intensity": l.get("intensity", 1.0), "spectrum": l.get("spectrum", "d65")}
            d[key] = {"type": "iridsphere", "key": key}
        else:
            raise ValueError(f"light type {l['type']}: not supported by the Mitsuba peer")
    for i, ob in enumerate(sc["objects"]):
        if "hypertexture" in ob:
            raise ValueError(f"object {ob.get('name', i)}: hypertextures are not supported by the Mitsuba peer")
        patches = S.load_bpt(os.path.join(sc["_dir"], ob["patches"]))
        flat = all(np.allclose(P[..., 2] - P[..., 2].mean(), 0) for _, _, P in patches) and all(
            du <= 3 and dv <= 3 for du, dv, _ in patches)
        M = S.transform_matrix(ob.get("transform"))
        V, N, UV, F = S.tessellate(patches, M, 4 if flat else tess)
        ply = os.path.join(workdir, f"object{i}.ply")
        S.write_ply(ply, V, N, UV, F)
        mat = ob["material"]
        stack = S.load_stack(mat["stack"], sc["_dir"]) if "stack" in mat else None
        if stack is not None and mat.get("thicken_nm"):
            stack.thicken(float(mat["thicken_nm"]))
        base = mat.get("base", {"type": "black"})
        # a clear base's index: given, or the substrate's real index at 560 nm (scenes/README.md)
        base_n = base.get("n", float(stack.nk(len(stack.mat) - 1, np.array([560.0]))[0][0]) if stack else 1.5)
        key = f"object{i}"
        _REGISTRY[key] = {"film": Film(stack, ob.get("film")) if stack is not None else None,
                          "base": base.get("type", "black"), "albedo": base.get("albedo", {"constant": 1.0}),
                          "base_n": base_n, "roughness": mat.get("roughness", 0.0),
                          "one_sided": mat.get("one_sided", False)}
        d[key] = {"type": "ply", "filename": ply, "face_normals": False,
                  "bsdf": {"type": "iridfilm", "key": key}}
    return d
