#!/usr/bin/env python3
"""The thin-film peer of irid: the Python `tmm` package (S. J. Byrnes,
arXiv:1603.02720, tmm.coh_tmm) on the same stack and grid as irid's float
kernel.

    tmm_peer.py --stack STACK.json --irid-csv GRID.csv [--seconds S]

STACK.json is an irid stack file whose media are all given as {"n": N, "k": K}
(repeat groups allowed). GRID.csv holds irid's results,
`angle_deg,wavelength_nm,Rs,Rp,Ts,Tp`, one row per grid point (bench/peers.sh
writes it from `irid film`). tmm is evaluated at exactly those points.

Prints one line of key=value pairs:
  tmm_version, numpy_version, python, points (grid points), angles,
  wavelengths, evaluations, seconds, evals_per_s (an evaluation is one grid
  point, both polarisations, R and T, as in `irid bench film`; one Python
  thread), max_abs_dR (largest |Rs, Rp difference| between tmm and irid),
  max_abs_dT (the same for Ts, Tp), worst_angle_deg, worst_wavelength_nm.
Exits 2 when tmm cannot be imported (and prints why on stderr), 1 on bad input.
"""

import argparse
import csv
import json
import math
import platform
import sys
import time


def media_of(stack):
    """(n_list, d_list) in tmm's form: ambient, films from the top, substrate."""
    def medium(m, where):
        keys = set(m) - {"thickness_nm"}
        if not keys <= {"n", "k"} or "n" not in keys:
            raise ValueError(f"{where}: only {{\"n\", \"k\"}} media are supported here, got {sorted(keys)}")
        return complex(float(m["n"]), float(m.get("k", 0.0)))

    films = []

    def walk(layers, where):
        for i, layer in enumerate(layers):
            if "repeat" in layer:
                for _ in range(int(layer["repeat"])):
                    walk(layer["layers"], f"{where}[{i}].layers")
            else:
                films.append((medium(layer, f"{where}[{i}]"), float(layer["thickness_nm"])))

    walk(stack["layers"], "layers")
    n_list = [medium(stack["ambient"], "ambient")] + [n for n, _ in films] + [medium(stack["substrate"], "substrate")]
    d_list = [math.inf] + [d for _, d in films] + [math.inf]
    return n_list, d_list


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stack", required=True)
    ap.add_argument("--irid-csv", required=True)
    ap.add_argument("--seconds", type=float, default=2.0,
                    help="minimum timed duration (whole passes over the grid)")
    args = ap.parse_args()
    try:
        import numpy
        import tmm
        from importlib.metadata import version
        tmm_version = version("tmm")
    except Exception as e:   # any failure to load the peer is reported, not raised
        print(f"tmm_peer: tmm unavailable: {e}", file=sys.stderr)
        return 2

    with open(args.stack, encoding="utf-8") as f:
        n_list, d_list = media_of(json.load(f))
    grid = []
    with open(args.irid_csv, newline="", encoding="ascii") as f:
        for row in csv.DictReader(f):
            grid.append((float(row["angle_deg"]), float(row["wavelength_nm"]),
                         [float(row[k]) for k in ("Rs", "Rp", "Ts", "Tp")]))
    if not grid:
        print("tmm_peer: empty grid", file=sys.stderr)
        return 1

    # Agreement, on one pass.
    dR = dT = -1.0
    worst = (0.0, 0.0, -1.0)
    for angle, lam, irid in grid:
        th0 = math.radians(angle)
        s = tmm.coh_tmm("s", n_list, d_list, th0, lam)
        p = tmm.coh_tmm("p", n_list, d_list, th0, lam)
        ref = [float(s["R"]), float(p["R"]), float(s["T"]), float(p["T"])]
        diff = [abs(a - b) for a, b in zip(ref, irid)]
        dR = max(dR, diff[0], diff[1])
        dT = max(dT, diff[2], diff[3])
        if max(diff) > worst[2]:
            worst = (angle, lam, max(diff))

    # Speed: whole passes until the minimum time has passed.
    work = [(math.radians(a), lam) for a, lam, _ in grid]
    evals = 0
    t0 = time.perf_counter()
    while True:
        for th0, lam in work:
            tmm.coh_tmm("s", n_list, d_list, th0, lam)
            tmm.coh_tmm("p", n_list, d_list, th0, lam)
        evals += len(work)
        elapsed = time.perf_counter() - t0
        if elapsed >= args.seconds:
            break

    angles = len({a for a, _, _ in grid})
    lams = len({lam for _, lam, _ in grid})
    print(f"tmm_version={tmm_version} numpy_version={numpy.__version__} "
          f"python={platform.python_version()} points={len(grid)} angles={angles} "
          f"wavelengths={lams} films={len(n_list) - 2} evaluations={evals} seconds={elapsed:.3f} "
          f"evals_per_s={evals / elapsed:.4g} max_abs_dR={dR:.3g} max_abs_dT={dT:.3g} "
          f"worst_angle_deg={worst[0]:g} worst_wavelength_nm={worst[1]:g}")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except (OSError, ValueError, KeyError) as e:
        print(f"tmm_peer: {e}", file=sys.stderr)
        sys.exit(1)
