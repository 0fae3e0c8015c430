#!/usr/bin/env python3
"""Generate tests/data/film_golden.csv: golden Rs, Rp, Ts, Tp of random thin-film
stacks, computed by the independent `tmm` package (S. J. Byrnes, arXiv:1603.02720).

irid's thin-film kernel is tested against this file, so it must not share code or
algorithm choices with the kernel: tmm multiplies 2x2 transfer matrices, irid uses
the bottom-up Airy recurrence of the paper (eqs. 3-4).

Run `python3 tests/oracle/film_golden.py` (needs the pinned versions in
requirements.txt). The output is deterministic: rerunning rewrites the same bytes.
See README.md beside this file for the conventions and what the data covers.
"""

import argparse
import cmath
import importlib.metadata
import math
import os
import sys
import tempfile
from pathlib import Path

import numpy as np
import tmm

SEED = 20001
N_STACKS = 600
ROWS_PER_STACK = 2
# tmm replaces Im(delta) > 35 by 35 in every film ("opaque layer" clamp), which
# changes the answer. Staying 5 below it means the clamp is never reached.
IM_DELTA_MAX = 30.0
LOSSLESS_TOL = 1e-12   # |R + T - 1| for lossless stacks
ABSORB_TOL = 1e-12     # R + T <= 1 + tol for absorbing stacks
RANGE_TOL = 1e-12      # values may exceed [0, 1] by this much of rounding
CROSS_TOL = 1e-10      # tmm against the Airy recurrence below, every row

DEFAULT_OUTPUT = Path(__file__).resolve().parent.parent / "data" / "film_golden.csv"
HEADER = ("stack,angle_deg,wavelength_nm,ambient_n,substrate_n,substrate_k,"
          "layers,Rs,Rp,Ts,Tp")


class GoldenError(Exception):
    """A sanity check failed: the data must not be written."""


def fmt(x):
    """Shortest round-trip decimal form; C reads it back exactly with strtod."""
    return repr(float(x))


# ---------------------------------------------------------------------------
# Drawing the stacks. Every input is rounded to a short decimal before use, so
# the CSV holds the exact values tmm saw and the file stays small.

def draw_layer(rng, above_n, above_k, p_lossless):
    """One film: (n, k, d_nm). `above_*` is the medium just above it."""
    u = rng.random()
    if u < 0.04:
        # Index-matched to the medium above: the interface must vanish.
        n, k = above_n, above_k
    else:
        n = round(float(rng.uniform(1.0, 3.0)), 4)
        if rng.random() < p_lossless:
            k = 0.0
        else:
            k = float(f"{10.0 ** rng.uniform(-4.0, math.log10(3.0)):.3g}")
    if rng.random() < 0.05:
        d = 0.0                                   # must change nothing
    else:
        d = round(float(rng.uniform(0.0, 600.0)), 1)
    return n, k, d


def draw_layer_count(rng):
    u = rng.random()
    if u < 0.08:
        return 0                                  # bare interface
    if u < 0.23:
        return int(rng.integers(35, 41))          # 35..40
    return int(rng.integers(1, 35))               # 1..34


def draw_ambient(rng):
    u = rng.random()
    if u < 0.65:
        return 1.0
    if u < 0.82:
        return 1.33
    return 1.52


def draw_substrate(rng, ambient_n):
    """(n, k, kind) with kind in dielectric / absorbing / metal."""
    u = rng.random()
    if u < 0.45:
        if ambient_n > 1.0 and rng.random() < 0.5:
            # Below the ambient index: total internal reflection at grazing angles.
            return round(float(rng.uniform(1.0, ambient_n)), 4), 0.0, "dielectric"
        return round(float(rng.uniform(1.0, 2.5)), 4), 0.0, "dielectric"
    if u < 0.75:
        n = round(float(rng.uniform(1.0, 2.5)), 4)
        k = float(f"{10.0 ** rng.uniform(-8.0, 0.0):.3g}")   # tiny k included
        return n, k, "absorbing"
    n = round(float(rng.uniform(0.05, 0.6)), 4)
    k = round(float(rng.uniform(2.0, 4.5)), 4)
    return n, k, "metal"


def draw_condition(rng):
    """(angle_deg in the ambient, vacuum wavelength_nm)."""
    u = rng.random()
    if u < 0.05:
        angle = 0.0
    elif u < 0.30:
        angle = round(float(rng.uniform(80.0, 89.9)), 2)     # grazing
    else:
        angle = round(float(rng.uniform(0.0, 80.0)), 2)
    lam = round(float(rng.uniform(380.0, 780.0)), 1)
    return angle, lam


def draw_stack(rng):
    ambient_n = draw_ambient(rng)
    sub_n, sub_k, kind = draw_substrate(rng, ambient_n)
    # A quarter of the stacks have only lossless films, so that R + T = 1 is
    # tested on many layers and T is not always negligible; in the others half
    # the films absorb. About 60% of all films come out lossless.
    p_lossless = 1.0 if rng.random() < 0.25 else 0.5
    layers = []
    above = (ambient_n, 0.0)
    for _ in range(draw_layer_count(rng)):
        layer = draw_layer(rng, *above, p_lossless)
        layers.append(layer)
        above = layer[:2]
    conditions = [draw_condition(rng) for _ in range(ROWS_PER_STACK)]
    return {"ambient_n": ambient_n, "sub_n": sub_n, "sub_k": sub_k,
            "kind": kind, "layers": layers, "conditions": conditions}


# ---------------------------------------------------------------------------
# Physics helpers of our own (not tmm's), for the clamp rule and the cross-check.

def normal_q(N, s):
    """q = N cos(theta) = sqrt(N^2 - s^2) on the branch Im q > 0, or Re q >= 0
    where Im q = 0 (docs/physics.md). s = n0 sin(theta0) is conserved."""
    q = cmath.sqrt(N * N - s * s)
    if q.imag < 0.0 or (q.imag == 0.0 and q.real < 0.0):
        q = -q
    return q


def transverse(ambient_n, angle_deg):
    return ambient_n * math.sin(math.radians(angle_deg))


def max_im_delta(stack, angle_deg, lam):
    s = transverse(stack["ambient_n"], angle_deg)
    worst = 0.0
    for n, k, d in stack["layers"]:
        delta = 2.0 * math.pi * d * normal_q(complex(n, k), s) / lam
        worst = max(worst, delta.imag)
    return worst


def airy_reference(pol, stack, angle_deg, lam):
    """(R, T) by the bottom-up Airy recurrence, in double, written from the
    Fresnel formulas of docs/physics.md and nothing of tmm."""
    n0 = stack["ambient_n"]
    th0 = math.radians(angle_deg)
    s = n0 * math.sin(th0)
    media = ([complex(n0, 0.0)] + [complex(n, k) for n, k, _ in stack["layers"]]
             + [complex(stack["sub_n"], stack["sub_k"])])
    thick = [0.0] + [d for _, _, d in stack["layers"]] + [0.0]
    qs = [complex(n0 * math.cos(th0), 0.0)] + [normal_q(N, s) for N in media[1:]]
    cos = [q / N for q, N in zip(qs, media)]
    cos[0] = complex(math.cos(th0), 0.0)

    def fresnel(a, b):
        if pol == "s":
            den = qs[a] + qs[b]
            return (qs[a] - qs[b]) / den, 2.0 * qs[a] / den
        den = media[b] * cos[a] + media[a] * cos[b]
        return ((media[b] * cos[a] - media[a] * cos[b]) / den,
                2.0 * media[a] * cos[a] / den)

    last = len(media) - 1
    r, t = fresnel(last - 1, last)
    for j in range(last - 1, 0, -1):
        e = cmath.exp(1j * 2.0 * math.pi * thick[j] * qs[j] / lam)   # |e| <= 1
        rj, tj = fresnel(j - 1, j)
        den = 1.0 + rj * r * e * e
        r, t = (rj + r * e * e) / den, tj * t * e / den
    if pol == "s":
        gain = qs[last].real / qs[0].real
    else:
        gain = ((media[last] * cos[last].conjugate()).real
                / (media[0] * cos[0].conjugate()).real)
    return abs(r) ** 2, abs(t) ** 2 * gain


# ---------------------------------------------------------------------------
# tmm

def tmm_lists(stack):
    n_list = ([complex(stack["ambient_n"], 0.0)]
              + [complex(n, k) for n, k, _ in stack["layers"]]
              + [complex(stack["sub_n"], stack["sub_k"])])
    d_list = [np.inf] + [d for _, _, d in stack["layers"]] + [np.inf]
    return n_list, d_list


def tmm_row(stack, angle_deg, lam):
    n_list, d_list = tmm_lists(stack)
    th0 = math.radians(angle_deg)
    out = {}
    for pol in ("s", "p"):
        res = tmm.coh_tmm(pol, n_list, d_list, th0, lam)
        out["R" + pol], out["T" + pol] = float(res["R"]), float(res["T"])
        # tmm's substrate wave must be the one we call forward (Im q >= 0).
        q_tmm = complex(res["kz_list"][-1]) * lam / (2.0 * math.pi)
        q_own = normal_q(n_list[-1], transverse(stack["ambient_n"], angle_deg))
        if abs(q_tmm - q_own) > 1e-9 * max(1.0, abs(q_own)):
            raise GoldenError(f"substrate branch differs: tmm q={q_tmm}, ours {q_own}")
    return out


def check_conventions():
    """tmm takes N = n + i k with k > 0 absorbing (as irid does): a thick
    absorbing film must block the light, the same film without k must not, and
    k < 0 must amplify."""
    lam, d = 500.0, 1500.0          # Im(delta) = 2 pi d k / lam = 9.4 for k = 0.5
    for pol in ("s", "p"):
        lossy = tmm.coh_tmm(pol, [1.0, 1.5 + 0.5j, 1.5], [np.inf, d, np.inf], 0.3, lam)
        clear = tmm.coh_tmm(pol, [1.0, 1.5 + 0.0j, 1.5], [np.inf, d, np.inf], 0.3, lam)
        if not (lossy["T"] < 1e-7 and clear["T"] > 0.9):
            raise GoldenError(f"k sign convention: T(k=0.5)={lossy['T']}, "
                              f"T(k=0)={clear['T']} ({pol})")
        # And k < 0 is gain: a weakly amplifying film transmits more than 1.
        gain = tmm.coh_tmm(pol, [1.0, 1.5 - 0.02j, 1.5], [np.inf, d, np.inf], 0.3, lam)
        if not gain["T"] > 1.0:
            raise GoldenError(f"k sign convention: T(k=-0.02)={gain['T']} ({pol})")


# ---------------------------------------------------------------------------

def is_lossless(stack):
    return stack["sub_k"] == 0.0 and all(k == 0.0 for _, k, _ in stack["layers"])


def is_tir(stack, angle_deg):
    """Total internal reflection at the substrate (lossless substrate only)."""
    return (stack["sub_k"] == 0.0
            and stack["sub_n"] < transverse(stack["ambient_n"], angle_deg))


def check_row(where, stack, angle_deg, lam, vals):
    for name, v in vals.items():
        if not math.isfinite(v) or v < -RANGE_TOL or v > 1.0 + RANGE_TOL:
            raise GoldenError(f"{where}: {name} = {v!r} is not a finite value in [0, 1]")
    for pol in ("s", "p"):
        total = vals["R" + pol] + vals["T" + pol]
        if is_lossless(stack) and not is_tir(stack, angle_deg):
            if abs(total - 1.0) > LOSSLESS_TOL:
                raise GoldenError(f"{where}: lossless stack, R+T-1 = {total - 1.0:.3e} ({pol})")
        elif total > 1.0 + ABSORB_TOL:
            raise GoldenError(f"{where}: R+T-1 = {total - 1.0:.3e} > {ABSORB_TOL} ({pol})")
        if is_tir(stack, angle_deg):
            if vals["T" + pol] > 1e-12:
                raise GoldenError(f"{where}: TIR but T = {vals['T' + pol]!r} ({pol})")
            if is_lossless(stack) and abs(vals["R" + pol] - 1.0) > LOSSLESS_TOL:
                raise GoldenError(f"{where}: lossless TIR but R = {vals['R' + pol]!r} ({pol})")
    worst = 0.0
    for pol in ("s", "p"):
        R, T = airy_reference(pol, stack, angle_deg, lam)
        worst = max(worst, abs(R - vals["R" + pol]), abs(T - vals["T" + pol]))
    if worst > CROSS_TOL:
        raise GoldenError(f"{where}: tmm and the Airy recurrence differ by {worst:.3e}")
    return worst


def layers_field(layers):
    return ";".join(f"{fmt(n)}/{fmt(k)}/{fmt(d)}" for n, k, d in layers)


def generate():
    rng = np.random.default_rng(SEED)
    stacks, redrawn = [], 0
    while len(stacks) < N_STACKS:
        stack = draw_stack(rng)
        if any(max_im_delta(stack, a, lam) > IM_DELTA_MAX for a, lam in stack["conditions"]):
            redrawn += 1
            continue
        stacks.append(stack)
    return stacks, redrawn


def write_atomic(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".tmp.", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="ascii", newline="\n") as f:
            f.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--output", type=Path, default=DEFAULT_OUTPUT,
                    help=f"CSV to write (default {DEFAULT_OUTPUT})")
    args = ap.parse_args()

    check_conventions()
    stacks, redrawn = generate()
    tmm_version = importlib.metadata.version("tmm")
    lines = [
        "# Golden thin-film data for irid, written by tests/oracle/film_golden.py.",
        f"# Computed with tmm {tmm_version} (S. J. Byrnes, arXiv:1603.02720), coh_tmm, "
        f"numpy {np.__version__}; seed numpy default_rng({SEED}); "
        f"{N_STACKS} stacks x {ROWS_PER_STACK} rows.",
        "# Conventions: N = n + i k, k >= 0 absorbing; ambient lossless; angle_deg in the "
        "ambient; wavelength_nm in vacuum; d_nm in nm.",
        "# layers: films from the ambient side down, n/k/d_nm separated by ';' "
        "(empty: bare interface).",
        "# Rs, Rp: reflectance; Ts, Tp: power transmittance into the substrate "
        "(Ts = |t|^2 Re(q_sub)/Re(q_0), Tp with Re(N conj(cos))).",
        f"# Every film has Im(phase) <= {IM_DELTA_MAX} (tmm clamps at 35, never reached); "
        "each row agrees with an own Airy recurrence to "
        f"{CROSS_TOL}.",
        HEADER,
    ]
    rows = tir_rows = 0
    worst = 0.0
    for idx, stack in enumerate(stacks):
        field = layers_field(stack["layers"])
        for angle, lam in stack["conditions"]:
            where = f"stack {idx} angle {angle} lambda {lam}"
            vals = tmm_row(stack, angle, lam)
            worst = max(worst, check_row(where, stack, angle, lam, vals))
            tir_rows += is_tir(stack, angle)
            lines.append(",".join([str(idx), fmt(angle), fmt(lam), fmt(stack["ambient_n"]),
                                   fmt(stack["sub_n"]), fmt(stack["sub_k"]), field,
                                   fmt(vals["Rs"]), fmt(vals["Rp"]),
                                   fmt(vals["Ts"]), fmt(vals["Tp"])]))
            rows += 1
    write_atomic(args.output, "\n".join(lines) + "\n")
    metal = sum(s["kind"] == "metal" for s in stacks)
    print(f"film_golden: {rows} rows, {len(stacks)} stacks ({redrawn} redrawn), "
          f"max layers {max(len(s['layers']) for s in stacks)}, {tir_rows} TIR rows, "
          f"{metal} metal substrates, max |tmm - airy| {worst:.2e} -> {args.output}")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except GoldenError as e:
        print(f"film_golden: FAILED: {e}", file=sys.stderr)
        sys.exit(1)
