/* irid: test_bezier_seeded -- distance queries seeded by the previous answer
 * along a ray (kernels/bezier_distance.h, "seeded queries"; the march's
 * default), against the host double reference (host/bezier_ref.c).
 *
 * Points: 32-step sequences along rays that start 1-5% of the diagonal off
 * a random surface point and head through the surface at up to about 63
 * degrees from the normal, in steps of 0.4% of the diagonal (the march's
 * situation, built here independently of `irid bench distance --rays`).
 * Models: the closed bicubic sphere (convex, reach 1) and the Utah teapot
 * (concave creases, the handle, the spout: the closest point jumps between
 * basins of one patch and between patches).
 *
 * Checks (tol = 1e-5 of the diagonal):
 *   - clipping from scratch on the same sequences: every distance within tol
 *     of the reference (the baseline the seeded modes are measured against);
 *   - every mode returns a real surface point, so a seeded distance is never
 *     below the reference by more than tol, even where the seed is in the
 *     wrong basin (a wrong answer can only be too far);
 *   - sphere, hint radius 0.5 (inside the reach): seeded and verified equal
 *     the reference within tol at every point;
 *   - teapot, hint radius 0.005 of the diagonal: verified within tol at every
 *     point; seeded wrong at no more than 0.5% of the points (measured: 7 of
 *     8192, next to the creases where patches meet at an angle or intersect:
 *     there the surface's reach is zero, and a thin shell does not make the
 *     closest point unique; on a smooth surface with a reach above the hint
 *     radius, such as the sphere, seeded is exact);
 *   - teapot, hint radius 0.02 of the diagonal: seeded is wrong (> tol) at
 *     some points -- the test can tell a wrong basin from a right one -- and
 *     verified (the other patches clipped against the seeded distance) is
 *     wrong at no more points than seeded. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "geom/bezier_device.h"
#include "geom/bezier_ref.h"
#include "harness.h"
#include "kernels/patch_layout.h"
#include "ref/data_dir.h"

#define STEPS 32
#define RAYS 256
#define NPTS (STEPS * RAYS)

static double unit(uint64_t *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) * 0x1.0p-53;
}

static void cross(const double *a, const double *b, double *o)
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

static double len(const double *a) { return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

static void sequences(const irid_patch_model *m, float *pts)
{
    uint64_t st = 0x9E3779B97F4A7C15ULL;
    double diag = irid_patches_diagonal(m), h = 0.004 * diag;
    for (int r = 0; r < RAYS; r++) {
        int p = (int)(unit(&st) * m->count);
        p = p >= m->count ? m->count - 1 : p;
        double s[3], su[3], sv[3], n[3], a[3], t[3], d[3];
        irid_ref_eval(m, p, 0.05 + 0.9 * unit(&st), 0.05 + 0.9 * unit(&st), s, su, sv);
        cross(su, sv, n);
        double ln = len(n);
        for (int c = 0; c < 3; c++)
            n[c] = ln > 0 ? n[c] / ln : (c == 2);
        double side = unit(&st) < 0.5 ? -1.0 : 1.0, off = (0.01 + 0.04 * unit(&st)) * diag;
        for (int c = 0; c < 3; c++)
            a[c] = unit(&st) - 0.5;
        cross(n, a, t);
        double lt = len(t), w = 2.0 * unit(&st);
        for (int c = 0; c < 3; c++)
            d[c] = -side * n[c] + (lt > 0 ? w * t[c] / lt : 0.0);
        double ld = len(d);
        for (int i = 0; i < STEPS; i++)
            for (int c = 0; c < 3; c++)
                pts[3 * (r * STEPS + i) + c] = (float)(s[c] + side * off * n[c] + i * h * d[c] / ld);
    }
}

/* Worst (d - ref) / diag above and below, and the count off by > tol. */
typedef struct errs {
    double over, under;
    int wrong;
} errs;

static errs run(irid_cl *cl, const irid_patch_model *m, const float *pts, const double *ref, int hint,
                double radius)
{
    errs e = {0, 0, 0};
    irid_err err;
    irid_bz_options opt = irid_bz_options_default();
    opt.seqlen = STEPS;
    opt.hint = hint;
    opt.hint_radius = radius;
    irid_bz_scene sc;
    static float outf[IRID_DIST_OUT_FLOATS * NPTS];
    static int outi[IRID_DIST_OUT_INTS * NPTS];
    if (!CHECK(irid_bz_scene_open(cl, m, &opt, &sc, &err) == 0, "scene: %s", err.msg))
        return e;
    int rc = irid_bz_device_distance(&sc.dev, pts, NPTS, outf, outi, NULL, &err);
    irid_bz_scene_close(&sc);
    if (!CHECK(rc == 0, "kernel: %s", err.msg))
        return e;
    double diag = irid_patches_diagonal(m);
    for (int k = 0; k < NPTS; k++) {
        const float *f = outf + IRID_DIST_OUT_FLOATS * k;
        double dx = f[3] - pts[3 * k], dy = f[4] - pts[3 * k + 1], dz = f[5] - pts[3 * k + 2];
        double dd = isfinite(f[0]) ? (sqrt(dx * dx + dy * dy + dz * dz) - ref[k]) / diag : INFINITY;
        e.over = fmax(e.over, dd);
        e.under = fmax(e.under, -dd);
        e.wrong += fabs(dd) > 1e-5;
    }
    return e;
}

static void model(irid_cl *cl, const char *spec, double r_exact, double seeded_max_frac, double r_loose)
{
    irid_err err;
    irid_patch_model m;
    if (!CHECK(irid_patches_load(spec, &m, &err) == 0, "load %s: %s", spec, err.msg))
        return;
    irid_patches_round_to_float(&m);
    float *pts = malloc(sizeof(float) * 3 * NPTS);
    double *ref = malloc(sizeof(double) * NPTS), diag = irid_patches_diagonal(&m);
    sequences(&m, pts);
    for (int k = 0; k < NPTS; k++) {
        double q[3] = {pts[3 * k], pts[3 * k + 1], pts[3 * k + 2]};
        irid_ref_dist r;
        irid_ref_distance(&m, q, &r);
        ref[k] = r.dist;
    }
    errs clip = run(cl, &m, pts, ref, 0, 0.0);
    errs s1 = run(cl, &m, pts, ref, 1, r_exact * diag), v1 = run(cl, &m, pts, ref, 2, r_exact * diag);
    printf("%s, %d points on %d rays: clipping %d wrong (worst %.2e); hint radius %g diag: seeded %d wrong "
           "(worst %.2e, below %.2e), verified %d wrong\n",
           spec, NPTS, RAYS, clip.wrong, clip.over, r_exact, s1.wrong, s1.over, s1.under, v1.wrong);
    CHECK(clip.wrong == 0, "%s: clipping from scratch within 1e-5 diag everywhere (%d wrong)", spec,
          clip.wrong);
    CHECK(v1.wrong == 0, "%s: verified exact within radius %g diag (%d wrong)", spec, r_exact, v1.wrong);
    CHECK(s1.wrong <= seeded_max_frac * NPTS, "%s: seeded wrong at %d points within radius %g diag (at most %g)",
          spec, s1.wrong, r_exact, seeded_max_frac * NPTS);
    CHECK(s1.under <= 1e-5 && v1.under <= 1e-5, "%s: never below the true distance (%.2e, %.2e)", spec,
          s1.under, v1.under);
    if (r_loose > 0) {
        errs s2 = run(cl, &m, pts, ref, 1, r_loose * diag), v2 = run(cl, &m, pts, ref, 2, r_loose * diag);
        printf("%s: hint radius %g diag: seeded %d wrong (worst %.2e over), verified %d wrong (worst %.2e)\n",
               spec, r_loose, s2.wrong, s2.over, v2.wrong, v2.over);
        CHECK(s2.under <= 1e-5 && v2.under <= 1e-5, "%s: never below the true distance at radius %g (%.2e, %.2e)",
              spec, r_loose, s2.under, v2.under);
        CHECK(s2.wrong > 0, "%s: at radius %g the seeded answers include wrong basins (the test can fail)", spec,
              r_loose);
        CHECK(v2.wrong <= s2.wrong, "%s: verification removes wrong answers (%d <= %d)", spec, v2.wrong,
              s2.wrong);
    }
    free(pts);
    free(ref);
    irid_patches_free(&m);
}

int main(void)
{
    irid_cl cl;
    th_open(&cl);
    char teapot[1024];
    ref_data_path(teapot, sizeof teapot, "patches/teapot.bpt");
    model(&cl, "synth:sphere", 0.5 / 3.4641, 0.0, 0);
    model(&cl, teapot, 0.005, 0.005, 0.02);
    irid_cl_close(&cl);
    return th_finish("test_bezier_seeded");
}
