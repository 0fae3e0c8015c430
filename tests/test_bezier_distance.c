/* irid: test_bezier_distance -- the float distance kernel (Bezier clipping
 * through the BVH) against the host double reference (host/bezier_ref.c:
 * dense sampling and Newton, an independent method), on models built here:
 * a bicubic sphere octant (one collapsed edge), a closed sphere of eight
 * octants, a saddle, a nearly flat patch, a cone (collapsed edge at a sharp
 * apex), a paraboloid bowl (a surface of revolution), a strongly curved
 * U-shaped patch, a 100-patch random surface, six patches of degrees 1x1 to
 * 7x7 (the general-degree path) and the Utah teapot (degenerate lid and
 * bottom patches).
 *
 * Query points: random near and far, exactly on the surface, on edges and
 * at corners, centres of curvature and points on axes of revolution
 * (infinitely many closest points), points 1000 patch sizes away, points
 * just off collapsed edges.
 *
 * Tolerance tol = 1e-5 of the model's bounding-box diagonal:
 *   - every result is finite, (u, v) in [0, 1]^2, the patch in range;
 *   - |Q - S| from the kernel's float closest point, formed in double, is
 *     within tol of the reference distance (so never more than tol below);
 *   - the kernel's own float distance is within tol plus 2 float spacings
 *     of the distance (1000 patch sizes away a float cannot hold 1e-5);
 *   - the reported (u, v) re-evaluated in double lands within 1e-6 of the
 *     diagonal (plus float rounding of the point) of the reported point;
 *   - the normal is unit length and, for interior closest points away from
 *     the surface, parallel to Q - S;
 *   - the BVH query and the brute-force query over all patches agree to
 *     1e-6 of the diagonal;
 *   - on the closed sphere, the side is -1 inside and +1 outside. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "geom/bezier_device.h"
#include "geom/bezier_ref.h"
#include "harness.h"
#include "kernels/patch_layout.h"
#include "ref/bezier_models.h"
#include "ref/data_dir.h"
#include "ref/rng.h"

static uint64_t rng = 0x243F6A8885A308D3ULL;
static double unit(void) { return ref_xorshift_unit(&rng); }
static double sym(void) { return 2.0 * unit() - 1.0; }

typedef struct queries {
    float *p;
    int n, cap;
} queries;

static void add_q(queries *q, double x, double y, double z)
{
    if (q->n == q->cap) {
        q->cap = q->cap ? 2 * q->cap : 256;
        q->p = realloc(q->p, sizeof(float) * 3 * (size_t)q->cap);
        if (!q->p)
            exit(1);
    }
    q->p[3 * q->n] = (float)x;
    q->p[3 * q->n + 1] = (float)y;
    q->p[3 * q->n + 2] = (float)z;
    q->n++;
}

static void surface(const irid_patch_model *m, int p, double u, double v, double s[3], double n[3])
{
    double su[3], sv[3];
    irid_ref_eval(m, p, u, v, s, su, sv);
    double c[3] = {su[1] * sv[2] - su[2] * sv[1], su[2] * sv[0] - su[0] * sv[2], su[0] * sv[1] - su[1] * sv[0]};
    double l = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    for (int k = 0; k < 3; k++)
        n[k] = l > 1e-12 ? c[k] / l : (k == 2);
}

/* The generic query mix for any model. */
static void generic_queries(const irid_patch_model *m, queries *q, int nnear, int nfar)
{
    double lo[3], hi[3];
    irid_patches_bounds(m, lo, hi);
    double diag = irid_patches_diagonal(m);
    double s[3], n[3];
    for (int k = 0; k < nnear; k++) {
        int p = (int)(unit() * m->count) % m->count;
        surface(m, p, unit(), unit(), s, n);
        double off = sym() * 0.2 * diag * unit() * unit();
        add_q(q, s[0] + off * n[0], s[1] + off * n[1], s[2] + off * n[2]);
    }
    for (int k = 0; k < nfar; k++)
        add_q(q, lo[0] - diag + (hi[0] - lo[0] + 2 * diag) * unit(), lo[1] - diag + (hi[1] - lo[1] + 2 * diag) * unit(),
              lo[2] - diag + (hi[2] - lo[2] + 2 * diag) * unit());
    /* exactly on the surface, on edges, at corners, and just outside edges */
    for (int k = 0; k < 24; k++) {
        int p = (int)(unit() * m->count) % m->count;
        double u = unit(), v = unit();
        if (k % 4 == 1)
            u = (k / 4) % 2;
        if (k % 4 == 2)
            v = (k / 4) % 2;
        if (k % 4 == 3) {
            u = (k / 4) % 2;
            v = (k / 8) % 2;
        }
        surface(m, p, u, v, s, n);
        add_q(q, s[0], s[1], s[2]);
        double e = 0.01 * diag;
        add_q(q, s[0] + e * sym(), s[1] + e * sym(), s[2] + e * sym());
    }
    /* 1000 patch sizes away */
    double cx = 0.5 * (lo[0] + hi[0]), cy = 0.5 * (lo[1] + hi[1]), cz = 0.5 * (lo[2] + hi[2]);
    double psize = diag / sqrt((double)m->count);
    for (int k = 0; k < 12; k++) {
        double d[3] = {sym(), sym(), sym()};
        double l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) + 1e-12;
        add_q(q, cx + 1000 * psize * d[0] / l, cy + 1000 * psize * d[1] / l, cz + 1000 * psize * d[2] / l);
    }
}

typedef struct run_stats {
    double worst;     /* worst |d - ref| / diag */
    double worst_raw; /* same for the kernel's float distance */
} run_stats;

static void run_kernel(irid_cl *cl, const irid_patch_model *m, int brute, const queries *q, float *outf,
                       int *outi)
{
    irid_err err;
    irid_bz_options opt = irid_bz_options_default();
    opt.brute = brute;
    irid_bz_scene sc;
    if (!CHECK(irid_bz_scene_open(cl, m, &opt, &sc, &err) == 0, "scene: %s", err.msg))
        exit(1);
    if (!CHECK(irid_bz_device_distance(&sc.dev, q->p, q->n, outf, outi, NULL, &err) == 0, "kernel: %s", err.msg))
        exit(1);
    irid_bz_scene_close(&sc);
}

/* Check every query of q on model m; `label` names the model. */
static void check_model(irid_cl *cl, const char *label, const irid_patch_model *m, const queries *q)
{
    double diag = irid_patches_diagonal(m), tol = 1e-5 * diag;
    float *f = malloc(sizeof(float) * IRID_DIST_OUT_FLOATS * (size_t)q->n);
    float *fb = malloc(sizeof(float) * IRID_DIST_OUT_FLOATS * (size_t)q->n);
    int *oi = malloc(sizeof(int) * IRID_DIST_OUT_INTS * (size_t)q->n);
    int *ob = malloc(sizeof(int) * IRID_DIST_OUT_INTS * (size_t)q->n);
    if (!f || !fb || !oi || !ob)
        exit(1);
    run_kernel(cl, m, 0, q, f, oi);
    run_kernel(cl, m, 1, q, fb, ob);
    run_stats st = {0, 0};
    int bad = 0, bad_bvh = 0, bad_normal = 0, bad_uv = 0, bad_raw = 0;
    for (int k = 0; k < q->n; k++) {
        const float *r = f + IRID_DIST_OUT_FLOATS * k;
        const int *ri = oi + IRID_DIST_OUT_INTS * k;
        double Q[3] = {q->p[3 * k], q->p[3 * k + 1], q->p[3 * k + 2]};
        int finite = 1;
        for (int c = 0; c < IRID_DIST_OUT_FLOATS; c++)
            finite &= isfinite(r[c]);
        if (!CHECK(finite && ri[0] >= 0 && ri[0] < m->count && r[1] >= 0 && r[1] <= 1 && r[2] >= 0 && r[2] <= 1,
                   "%s q%d (%.9g %.9g %.9g): finite, patch and (u, v) in range: d %g patch %d uv %g %g", label, k,
                   Q[0], Q[1], Q[2], r[0], ri[0], r[1], r[2]))
            continue;
        irid_ref_dist ref;
        irid_ref_distance(m, Q, &ref);
        double dx = r[3] - Q[0], dy = r[4] - Q[1], dz = r[5] - Q[2];
        double d = sqrt(dx * dx + dy * dy + dz * dz);
        double e = fabs(d - ref.dist);
        st.worst = fmax(st.worst, e / diag);
        if (e > tol && bad++ < 8)
            CHECK(0, "%s q%d (%.9g %.9g %.9g): kernel %.9g (patch %d, uv %.6f %.6f) ref %.9g (patch %d, uv %.6f %.6f), err %.3g diag",
                  label, k, Q[0], Q[1], Q[2], d, ri[0], r[1], r[2], ref.dist, ref.patch, ref.u, ref.v, e / diag);
        double eraw = fabs((double)r[0] - ref.dist);
        st.worst_raw = fmax(st.worst_raw, eraw / diag);
        if (eraw > tol + 2.0 * (double)nextafterf((float)ref.dist, INFINITY) - 2.0 * (float)ref.dist + 1e-30 &&
            bad_raw++ < 4)
            CHECK(0, "%s q%d: kernel float distance %.9g, reference %.9g", label, k, r[0], ref.dist);
        /* (u, v) and point agree */
        double s[3];
        irid_ref_eval(m, ri[0], r[1], r[2], s, NULL, NULL);
        double pe = sqrt((s[0] - r[3]) * (s[0] - r[3]) + (s[1] - r[4]) * (s[1] - r[4]) + (s[2] - r[5]) * (s[2] - r[5]));
        double scale = fmax(fmax(fabs(s[0]), fabs(s[1])), fabs(s[2]));
        if (pe > 1e-6 * diag + 4e-7 * scale && bad_uv++ < 4)
            CHECK(0, "%s q%d: S(u, v) in double is %.3g from the reported point", label, k, pe);
        /* normal */
        double nl = sqrt((double)r[6] * r[6] + (double)r[7] * r[7] + (double)r[8] * r[8]);
        int interior = r[1] > 1e-3 && r[1] < 1 - 1e-3 && r[2] > 1e-3 && r[2] < 1 - 1e-3;
        int nok = fabs(nl - 1) < 1e-4 || (ri[1] && nl == 0);
        double sine = 0;
        if (nok && interior && !ri[1] && d > 1e-3 * diag) {
            double cx = r[7] * dz - r[8] * dy, cy = r[8] * dx - r[6] * dz, cz = r[6] * dy - r[7] * dx;
            sine = sqrt(cx * cx + cy * cy + cz * cz) / d;
            nok = sine < 2e-3;
        }
        if (!nok && bad_normal++ < 4)
            CHECK(0, "%s q%d (%.9g %.9g %.9g): normal (%g %g %g) flag %d is not the unit normal along Q - S (sine %.3g, d %.4g, uv %.6f %.6f, ref uv %.6f %.6f)",
                  label, k, Q[0], Q[1], Q[2], r[6], r[7], r[8], ri[1], sine, d, r[1], r[2], ref.u, ref.v);
        /* BVH against brute force */
        const float *rb = fb + IRID_DIST_OUT_FLOATS * k;
        double bx = rb[3] - Q[0], by = rb[4] - Q[1], bz = rb[5] - Q[2];
        double db = sqrt(bx * bx + by * by + bz * bz);
        if (fabs(db - d) > 1e-6 * diag && bad_bvh++ < 4)
            CHECK(0, "%s q%d: BVH %.9g (patch %d) but brute force %.9g (patch %d)", label, k, d, ri[0], db,
                  ob[IRID_DIST_OUT_INTS * k]);
    }
    CHECK(bad == 0, "%s: %d of %d distances off by more than 1e-5 of the diagonal", label, bad, q->n);
    CHECK(bad_raw == 0, "%s: %d float distances off", label, bad_raw);
    CHECK(bad_uv == 0, "%s: %d (u, v) inconsistent with the point", label, bad_uv);
    CHECK(bad_normal == 0, "%s: %d bad normals", label, bad_normal);
    CHECK(bad_bvh == 0, "%s: %d BVH results differ from brute force", label, bad_bvh);
    printf("  %-10s %3d patches %5d queries: worst |d - ref| = %.2e diag (float distance %.2e diag)\n", label,
           m->count, q->n, st.worst, st.worst_raw);
    free(f);
    free(fb);
    free(oi);
    free(ob);
}


int main(void)
{
    irid_cl cl;
    th_open(&cl);

    /* The comparison can fail: a wrong distance is caught. */
    {
        irid_patch_model m;
        ref_bz_load_model("synth:saddle", &m);
        double Q[3] = {0.1, 0.2, 0.5};
        irid_ref_dist r;
        irid_ref_distance(&m, Q, &r);
        CHECK(r.dist > 0.1 && fabs(r.dist * 1.0001 - r.dist) > 1e-5 * irid_patches_diagonal(&m),
              "a 1e-4 relative error exceeds the tolerance");
        irid_patches_free(&m);
    }

    static const char *const single[] = {"synth:octant", "synth:saddle", "synth:flat", "synth:cone",
                                         "synth:bowl", "synth:curved"};
    for (int i = 0; i < 6; i++) {
        irid_patch_model m;
        ref_bz_load_model(single[i], &m);
        queries q = {0};
        generic_queries(&m, &q, 160, 60);
        if (i == 0) {
            /* centre of curvature; the axis below the equator (the closest
             * points are the whole equator edge); just off the pole */
            add_q(&q, 0, 0, 0);
            add_q(&q, 0, 0, -0.5);
            add_q(&q, 0, 0, -2);
            add_q(&q, 1e-6, 1e-6, 0);
            for (int k = 0; k < 12; k++) {
                double e = k < 6 ? 1e-3 : 1e-5;
                add_q(&q, e * sym(), e * sym(), 1 + e * sym());
            }
            add_q(&q, 0, 0, 1.001);
            add_q(&q, 0, 0, 0.999);
            add_q(&q, 0.3, 0.3, 1.2);
        } else if (i == 3) {
            /* the cone's apex */
            for (int k = 0; k < 12; k++) {
                double e = k < 6 ? 1e-3 : 1e-5;
                add_q(&q, e * sym(), e * sym(), 1 + e * sym());
            }
            add_q(&q, -0.2, -0.2, 1.1);
            add_q(&q, 0, 0, 1.5);
        } else if (i == 4) {
            /* on the bowl's axis: closest points on a circle r^2 = z - 1/2 */
            for (int k = 0; k < 6; k++)
                add_q(&q, 0, 0, 0.8 + 0.15 * k);
            add_q(&q, 0, 0, 0.2);
        } else if (i == 5) {
            /* between the arms of the U */
            for (int k = 0; k < 8; k++)
                add_q(&q, 0.2 + 0.1 * k, 0.15 + 0.1 * (k % 2), 0.3 + 0.05 * k);
        }
        check_model(&cl, single[i] + 6, &m, &q);
        free(q.p);
        irid_patches_free(&m);
    }

    {
        irid_patch_model m;
        ref_bz_load_model("synth:sphere", &m);
        queries q = {0};
        generic_queries(&m, &q, 100, 30);
        add_q(&q, 0, 0, 0); /* centre: every point at distance ~1 */
        int first_side = q.n;
        for (int k = 0; k < 40; k++) {
            double d[3] = {sym(), sym(), sym()};
            double l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) + 1e-9;
            double rad = k % 2 ? 0.6 : 1.4;
            add_q(&q, rad * d[0] / l, rad * d[1] / l, rad * d[2] / l);
        }
        check_model(&cl, "sphere", &m, &q);
        /* signed side on the closed, outward-oriented sphere */
        float *f = malloc(sizeof(float) * IRID_DIST_OUT_FLOATS * (size_t)q.n);
        int *oi = malloc(sizeof(int) * IRID_DIST_OUT_INTS * (size_t)q.n);
        run_kernel(&cl, &m, 0, &q, f, oi);
        int wrong = 0;
        for (int k = first_side; k < q.n; k++) {
            int want = (k - first_side) % 2 ? -1 : 1;
            wrong += oi[IRID_DIST_OUT_INTS * k + 2] != want;
        }
        CHECK(wrong == 0, "sphere: %d of 40 points on the wrong side", wrong);
        free(f);
        free(oi);
        free(q.p);
        irid_patches_free(&m);
    }

    static const char *const multi[] = {"synth:random:100:7", "synth:mixed"};
    for (int i = 0; i < 2; i++) {
        irid_patch_model m;
        ref_bz_load_model(multi[i], &m);
        queries q = {0};
        generic_queries(&m, &q, 300, 100);
        check_model(&cl, i ? "mixed" : "random100", &m, &q);
        free(q.p);
        irid_patches_free(&m);
    }

    {
        irid_patch_model m;
        char path[2048];
        ref_data_path(path, sizeof path, "patches/teapot.bpt");
        ref_bz_load_model(path, &m);
        queries q = {0};
        generic_queries(&m, &q, 200, 60);
        /* the lid's apex and the bottom's centre are collapsed edges */
        for (int k = 0; k < 8; k++) {
            double e = k < 4 ? 1e-3 : 1e-5;
            add_q(&q, e * sym(), e * sym(), 3.15 + e * unit());
            add_q(&q, e * sym(), e * sym(), -e * unit());
        }
        add_q(&q, 0, 0, 1.5); /* inside, on the axis */
        check_model(&cl, "teapot", &m, &q);
        free(q.p);
        irid_patches_free(&m);
    }

    irid_cl_close(&cl);
    return th_finish("test_bezier_distance");
}
