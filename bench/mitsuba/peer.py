#!/usr/bin/env python3
"""irid against Mitsuba 3 on one scene, interleaved in one run (bench/mitsuba.sh).

    peer.py --scene SCENE.json --irid BUILD/irid --work DIR [--width W --height H]
            [--spps 4,16,64] [--mitsuba-spps 256] [--ref-spp 256] [--agree-spp N]
            [--variant llvm_ad_spectral] [--sampler ldsampler] [--tess 96] [--set KEY=VALUE]...
            [--check-only]

Both renderers render the same scene (camera, lights, environment, objects,
films, bases; size and samples per pixel given here) with irid's model:
Mitsuba through the plugins of mi_irid.py (a Python BSDF of the multilayer
film over irid's bases, irid's environment and sphere light) on the .bpt
patches tessellated into meshes.  In order:

1. checks: CIEDE2000 against Sharma, Wu & Dalal's test pairs; the NumPy Airy
   film against `irid film --reference` (nacre and buprestid, 0/40/75 degrees);
   Mitsuba's BSDF film (float, Dr.Jit) against the NumPy film; Mitsuba's XYZ
   scale from a render of a uniform D65 sky (Y of irid's scale = 1);
2. a warm-up render of irid (its kernel program is built and cached, not
   timed); a Mitsuba render that compiled a kernel (Dr.Jit keys them by size
   and spp and caches them on disk) is rendered again and the second timed;
3. the reference: irid at --ref-spp, as two halves with seeds of their own
   (not the rows'), averaged; their mean CIEDE2000 / 2 estimates its residual;
4. the rows: for each spp irid, then Mitsuba, timed (wall and CPU seconds:
   irid's process, children included; Mitsuba's render call in this process,
   all threads), each one's mean CIEDE2000 over all pixels against the reference;
   further Mitsuba-only spps (--mitsuba-spps) cover irid's error range;
5. the agreement: Mitsuba's highest-spp row (or --agree-spp, rendered for it)
   against the reference, per pixel and over 8x8-pixel block means (noise
   averages out, a bias does not), with the reference's own halves' block
   difference beside it.
Prints key=value lines (bench/mitsuba.sh reads them); exits 0 unless something failed.
"""

import argparse
import math
import os
import resource
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, HERE)
import irid_scene as S  # noqa: E402


def load1():
    with open("/proc/loadavg") as f:
        return f.read().split()[0]


def kv(**k):
    return " ".join(f"{a}={b}" for a, b in k.items())


def read_piece(path):
    """The mean XYZ per pixel of an irid piece EXR (FLOAT sum.X/Y/Z, sum.N)."""
    import mitsuba as mi
    b = mi.Bitmap(path)
    a = np.array(b)
    names = [f.name for f in b.struct_()]
    ch = {n: a[..., i].astype(np.float64) for i, n in enumerate(names)}
    N = ch["sum.N"]
    return np.stack([ch["sum.X"] / N, ch["sum.Y"] / N, ch["sum.Z"] / N], -1)


def apply_set(sc, kv_):
    """`irid render --set KEY=VALUE` on the loaded scene: KEY a dotted path
    (numbers index arrays), VALUE JSON or a bare word (a string)."""
    import json
    key, _, val = kv_.partition("=")
    try:
        v = json.loads(val)
    except ValueError:
        v = val
    parts = key.split(".")
    node = sc
    for k in parts[:-1]:
        node = node[int(k)] if isinstance(node, list) else node.setdefault(k, {})
    last = parts[-1]
    if isinstance(node, list):
        node[int(last)] = v
    else:
        node[last] = v


def run_irid(args, out, spp, seed, width, height):
    cmd = [args.irid, "render", args.scene, "-o", out, "--piece", "--width", str(width), "--height", str(height),
           "--spp", str(spp), "--seed", str(seed)]
    for s in args.set:
        cmd += ["--set", s]
    ld = load1()
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    p = subprocess.run(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode != 0:
        raise RuntimeError(f"irid render failed (exit {p.returncode}): {p.stderr.strip().splitlines()[-1:]}")
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return read_piece(out), wall, cpu, ld, " ".join(cmd)


def check_film(args, M, mi, dr):
    """The NumPy film against `irid film --reference`, and the Dr.Jit film
    (Mitsuba's BSDF code) against the NumPy film."""
    worst_ref = 0.0
    worst_mi = 0.0
    lam = np.arange(380.0, 781.0, 5.0)
    for preset in ("nacre", "buprestid"):
        st = S.load_stack("preset:" + preset, S.ROOT)
        film = M.Film(st, None)
        for ang in (0, 40, 75):
            p = subprocess.run([args.irid, "film", "--preset", preset, "--angle", str(ang), "--lambda", "380:780:5",
                                "--reference"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               stdin=subprocess.DEVNULL)
            if p.returncode != 0:
                raise RuntimeError(f"irid film failed: {p.stderr.strip()}")
            rows = np.array([[float(x) for x in l.split(",")] for l in p.stdout.strip().splitlines()[1:]])
            R, T = S.airy(st, rows[:, 0], math.radians(ang))
            worst_ref = max(worst_ref, float(np.abs(R - 0.5 * (rows[:, 1] + rows[:, 2])).max()),
                            float(np.abs(T - 0.5 * (rows[:, 3] + rows[:, 4])).max()))
            # Dr.Jit: a fake interaction with 4 wavelengths per lane
            n = len(lam) // 4 * 4
            ls = lam[:n].reshape(-1, 4)
            si = dr.zeros(mi.SurfaceInteraction3f, ls.shape[0])
            si.wavelengths = mi.Spectrum([mi.Float(ls[:, c]) for c in range(4)])
            pre = film.prepare(si)
            Rm, Tm = film.film(pre, mi.Float(np.full(ls.shape[0], math.cos(math.radians(ang)))), False, True)
            Rm = np.stack([np.array(Rm[c]) for c in range(4)], -1).reshape(-1)
            Tm = np.stack([np.array(Tm[c]) for c in range(4)], -1).reshape(-1)
            Rn, Tn = S.airy(st, lam[:n], math.radians(ang))
            worst_mi = max(worst_mi, float(np.abs(Rm - Rn).max()), float(np.abs(Tm - Tn).max()))
    return worst_ref, worst_mi


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", required=True)
    ap.add_argument("--irid", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--width", type=int)
    ap.add_argument("--height", type=int)
    ap.add_argument("--spps", default="4,16,64")
    ap.add_argument("--mitsuba-spps", default="")
    ap.add_argument("--ref-spp", type=int, default=256)
    ap.add_argument("--agree-spp", type=int, default=0)
    ap.add_argument("--variant", default="llvm_ad_spectral")
    ap.add_argument("--sampler", default="ldsampler")
    ap.add_argument("--tess", type=int, default=96)
    ap.add_argument("--check-only", action="store_true")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="override a value of the scene in both renderers (irid render --set)")
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    sc = S.load_scene(args.scene)
    for s in args.set:
        apply_set(sc, s)
    W = args.width or int(sc["camera"].get("width", 640))
    H = args.height or int(sc["camera"].get("height", 360))
    name = os.path.splitext(os.path.basename(args.scene))[0]

    # CIEDE2000 against Sharma, Wu & Dalal (2005), Table 1, pairs 1, 2, 3, 7, 17
    pairs = [((50, 2.6772, -79.7751), (50, 0, -82.7485), 2.0425), ((50, 3.1571, -77.2803), (50, 0, -82.7485), 2.8615),
             ((50, 2.8361, -74.0200), (50, 0, -82.7485), 3.4412), ((50, 0, 0), (50, -1, 2), 2.3669),
             ((50, 2.5, 0), (73, 25, -18), 27.1492)]
    de = S.ciede2000(np.array([a for a, _, _ in pairs], float), np.array([b for _, b, _ in pairs], float))
    de_err = float(np.abs(de - np.array([c for _, _, c in pairs])).max())
    if de_err > 1e-4:
        raise RuntimeError(f"CIEDE2000 off Sharma's test data by {de_err}")

    t_import = time.perf_counter()
    import drjit as dr
    import mitsuba as mi
    mi.set_variant(args.variant)
    import mi_irid as M
    llvm = sorted({l.split()[-1] for l in open("/proc/self/maps") if "LLVM" in l})
    dr.set_flag(dr.JitFlag.KernelHistory, True)

    worst_ref, worst_mi = check_film(args, M, mi, dr)
    # Mitsuba's XYZ on irid's scale: a uniform D65 sky seen directly has Y = 1
    M._REGISTRY["calib"] = {"type": "uniform", "zenith": "d65", "horizon": "d65", "up": [0, 1, 0],
                            "intensity": 1.0, "far": 1e3}
    cal = mi.load_dict({"type": "scene", "integrator": {"type": "path", "max_depth": 1},
                        "sensor": {"type": "perspective", "fov": 30,
                                   "film": {"type": "hdrfilm", "width": 64, "height": 64, "pixel_format": "xyz",
                                            "component_format": "float32", "rfilter": {"type": "box"}},
                                   "sampler": {"type": "independent"}},
                        "env": {"type": "iridenv", "key": "calib"}})
    c = np.array(mi.render(cal, spp=1024, seed=7)).reshape(-1, 3).mean(0)
    scale = 1.0 / c[1]
    white = S.d65_white()
    white_err = float(np.abs(c * scale - white).max())
    print("bench: " + kv(check="colour", ciede2000_vs_sharma=f"{de_err:.1e}", mitsuba_y_scale=f"{scale:.6f}",
                         mitsuba_white_err=f"{white_err:.1e}"), file=sys.stderr)
    print(kv(scene=name, kind="setup", mitsuba=mi.__version__, drjit=dr.__version__, variant=args.variant,
             llvm=os.path.basename(llvm[0]) if llvm else "none", python=sys.version.split()[0],
             ciede2000_vs_sharma=f"{de_err:.1e}", film_numpy_vs_irid_reference=f"{worst_ref:.1e}",
             film_mitsuba_vs_numpy=f"{worst_mi:.1e}", mitsuba_y_scale=f"{scale:.6f}",
             mitsuba_white_err=f"{white_err:.1e}", sampler=args.sampler, tess=args.tess,
             import_seconds=f"{time.perf_counter() - t_import:.2f}"), flush=True)
    if worst_ref > 1e-6 or worst_mi > 2e-4 or white_err > 2e-3:
        raise RuntimeError(f"checks failed: film vs irid {worst_ref}, Mitsuba film vs NumPy {worst_mi}, "
                           f"white {white_err}")
    if args.check_only:
        return 0

    # the scene in Mitsuba
    t0 = time.perf_counter()
    d = M.translate(sc, os.path.join(args.work, "mesh-" + name), W, H, tess=args.tess, sampler=args.sampler)
    scene = mi.load_dict(d)
    ntri = sum(s.face_count() for s in scene.shapes())
    print(kv(scene=name, kind="mitsuba_scene", size=f"{W}x{H}", triangles=ntri,
             seconds=f"{time.perf_counter() - t0:.2f}"), flush=True)

    def render_mi(spp, seed, timed=True):
        """Mitsuba at spp; a render that had to compile a kernel (Dr.Jit
        keys them by size and spp; compiled ones are cached on disk) is
        rendered again and the second one timed, so no compile is counted."""
        for attempt in (0, 1):
            ld = load1()
            dr.kernel_history()  # clears it
            t0, c0 = time.perf_counter(), time.process_time()
            img = np.array(mi.render(scene, spp=spp, seed=seed), dtype=np.float64) * scale
            wall, cpu = time.perf_counter() - t0, time.process_time() - c0
            hist = dr.kernel_history()
            comp = sum((h.get("codegen_time", 0) + h.get("backend_time", 0)) for h in hist
                       if not h.get("cache_hit", True)) / 1000.0
            if comp == 0 or not timed:
                break
        return img, wall, cpu, ld, comp, attempt

    # warm-up: irid's program (cached on disk by PoCL) and Mitsuba's kernels
    t0 = time.perf_counter()
    run_irid(args, os.path.join(args.work, f"{name}-warm.exr"), 1, 1, max(8, W // 8), max(8, H // 8))
    irid_warm = time.perf_counter() - t0
    print(kv(scene=name, kind="warmup", irid_seconds=f"{irid_warm:.2f}"), flush=True)

    # the reference: irid, two halves with their own seeds
    half = max(1, args.ref_spp // 2)
    ra, wa, ca, lda, cmd_a = run_irid(args, os.path.join(args.work, f"{name}-ref-a.exr"), half, 1001, W, H)
    rb, wb, cb, _, _ = run_irid(args, os.path.join(args.work, f"{name}-ref-b.exr"), half, 1002, W, H)
    ref = 0.5 * (ra + rb)
    halves = S.mean_ciede2000(ra, rb)
    print(kv(scene=name, kind="reference", renderer="irid", size=f"{W}x{H}", spp=2 * half, seeds="1001,1002",
             seconds=f"{wa + wb:.2f}", cpu_seconds=f"{ca + cb:.2f}", halves_ciede2000=f"{halves:.4f}",
             residual=f"{halves / 2:.4f}", load=lda), flush=True)

    rows = []
    spps = [int(x) for x in args.spps.split(",") if x]
    extra = [int(x) for x in args.mitsuba_spps.split(",") if x and int(x) not in spps]
    seed = int(sc.get("render", {}).get("seed", 1))
    for spp in spps + extra:
        if spp in spps:
            img, wall, cpu, ld, cmd = run_irid(args, os.path.join(args.work, f"{name}-irid-{spp}.exr"), spp, seed, W, H)
            e = S.mean_ciede2000(img, ref)
            rows.append(("irid", spp, wall, cpu, e))
            print(kv(scene=name, kind="row", renderer="irid", size=f"{W}x{H}", spp=spp, seconds=f"{wall:.3f}",
                     cpu_seconds=f"{cpu:.3f}", mean_ciede2000=f"{e:.4f}", load=ld), flush=True)
        img, wall, cpu, ld, comp, again = render_mi(spp, seed)
        e = S.mean_ciede2000(img, ref)
        rows.append(("mitsuba", spp, wall, cpu, e))
        if spp == max(spps + extra):
            agree_img = img
        print(kv(scene=name, kind="row", renderer="mitsuba", size=f"{W}x{H}", spp=spp, seconds=f"{wall:.3f}",
                 cpu_seconds=f"{cpu:.3f}", mean_ciede2000=f"{e:.4f}", load=ld, compile_seconds=f"{comp:.2f}",
                 rendered_twice=again), flush=True)

    # agreement of the converged images: Mitsuba's highest-spp row, or a render of its own
    if args.agree_spp > max(spps + extra):
        img, wall, cpu, ld, comp, _ = render_mi(args.agree_spp, 12345, timed=False)
        agree_spp = args.agree_spp
    else:
        img, agree_spp = agree_img, max(spps + extra)
    np.save(os.path.join(args.work, f"{name}-mitsuba-agree.npy"), img.astype(np.float32))
    np.save(os.path.join(args.work, f"{name}-irid-ref.npy"), ref.astype(np.float32))
    e = S.mean_ciede2000(img, ref)
    e8 = S.mean_ciede2000(S.block_mean(img, 8), S.block_mean(ref, 8))
    e8h = S.mean_ciede2000(S.block_mean(ra, 8), S.block_mean(rb, 8))
    ymi, yir = float(img[..., 1].mean()), float(ref[..., 1].mean())
    print(kv(scene=name, kind="agreement", mitsuba_spp=agree_spp, irid_spp=2 * half, size=f"{W}x{H}",
             mean_ciede2000=f"{e:.4f}", block8_ciede2000=f"{e8:.4f}", irid_halves_block8_ciede2000=f"{e8h:.4f}",
             mean_Y_mitsuba=f"{ymi:.5f}", mean_Y_irid=f"{yir:.5f}",
             mean_Y_ratio=f"{ymi / yir:.5f}"), flush=True)

    # irid's CPU time over Mitsuba's at equal error: Mitsuba's log(CPU) interpolated in log(error)
    mrows = sorted([r for r in rows if r[0] == "mitsuba"], key=lambda r: r[4])
    for r in [r for r in rows if r[0] == "irid"]:
        e = r[4]
        xs = [math.log(m[4]) for m in mrows]
        ys = [math.log(m[3]) for m in mrows]
        if len(mrows) >= 2 and xs[0] <= math.log(e) <= xs[-1]:
            mc = math.exp(float(np.interp(math.log(e), xs, ys)))
            how = "interpolated"
        elif len(mrows) >= 2:
            # outside Mitsuba's range: the log-log line through the two nearest rows
            i = 0 if math.log(e) < xs[0] else len(xs) - 2
            k = (ys[i + 1] - ys[i]) / (xs[i + 1] - xs[i]) if xs[i + 1] != xs[i] else 0.0
            mc = math.exp(ys[i] + k * (math.log(e) - xs[i]))
            how = "extrapolated"
        else:
            continue
        print(kv(scene=name, kind="equal_error", irid_spp=r[1], mean_ciede2000=f"{e:.4f}",
                 irid_cpu_seconds=f"{r[3]:.3f}", mitsuba_cpu_seconds=f"{mc:.3f}", ratio=f"{r[3] / mc:.3f}",
                 how=how), flush=True)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except Exception as exc:  # the family reports the message (the cause of a chained one first)
        import traceback
        traceback.print_exc(file=sys.stderr)
        cause = exc
        while cause.__cause__ is not None or cause.__context__ is not None:
            cause = cause.__cause__ or cause.__context__
        print(f"peer.py: {type(cause).__name__}: {cause}", file=sys.stderr)
        sys.exit(1)
