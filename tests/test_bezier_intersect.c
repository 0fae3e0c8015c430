/* irid: test_bezier_intersect -- the float ray-patch kernel (Bezier
 * clipping after Nishita, Sederberg & Kakimoto, through the BVH) against
 * the host double reference (host/bezier_ref.c: box subdivision and
 * Newton, an independent method).
 *
 * Rays (unit directions, so t is a distance): aimed at random surface
 * points; random lines; grazing rays 1e-3 of the diagonal off a tangent;
 * exact tangents; rays through patch edges, corners and collapsed apexes;
 * rays that start on the surface (tmin = 1e-4 of the diagonal skips the
 * start point); rays from 1000 diagonals away.
 *
 * tol = 1e-5 of the model's bounding-box diagonal:
 *   - a kernel hit has t > tmin, (u, v) in [0, 1]^2 and a unit normal;
 *     S(u, v) in double lies within tol of the ray, and the kernel's float
 *     t is within tol plus 2 float spacings of the projection of S(u, v)
 *     on the ray, which is the t compared below (a float t 1000 diagonals
 *     away cannot hold 1e-5 of the diagonal; irid intersect prints this
 *     projection too);
 *   - kernel and reference agree: both miss, or both hit with t within
 *     tol.  Where they do not, the ray must be within tol of a silhouette:
 *     either the reference, rerun on rays moved by 1.5 tol in eight
 *     directions across the ray, changes its answer or gives the kernel's,
 *     or the hit that only one of them reports lies within tol of its
 *     patch's boundary (an open patch's edge, a collapsed apex, a ray lying
 *     in a cone's surface).  Such rays are counted; in the sets not built
 *     on silhouettes (aimed, random, grazing, start) at most 5% may need
 *     the allowance;
 *   - the BVH and the brute-force query over all patches agree the same
 *     way. */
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

static uint64_t rng = 0x13198A2E03707344ULL;
static double unit(void) { return ref_xorshift_unit(&rng); }
static double sym(void) { return 2.0 * unit() - 1.0; }

enum { SET_AIMED, SET_RANDOM, SET_GRAZING, SET_TANGENT, SET_EDGES, SET_APEX, SET_START, SET_FAR, NSETS };
static const char *const set_names[NSETS] = {"aimed", "random", "grazing", "tangent", "edges", "apex", "start", "far"};

typedef struct rays {
    float *r; /* 6 per ray, float: both implementations see the same rays */
    int *set;
    int n, cap;
} rays;

static void norm3(double *v)
{
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int k = 0; k < 3; k++)
        v[k] = l > 0 ? v[k] / l : (k == 2);
}

static void add_ray(rays *R, int set, const double o[3], const double d[3])
{
    if (R->n == R->cap) {
        R->cap = R->cap ? 2 * R->cap : 256;
        R->r = realloc(R->r, sizeof(float) * 6 * (size_t)R->cap);
        R->set = realloc(R->set, sizeof(int) * (size_t)R->cap);
        if (!R->r || !R->set)
            exit(1);
    }
    double dd[3] = {d[0], d[1], d[2]};
    norm3(dd);
    for (int k = 0; k < 3; k++) {
        R->r[6 * R->n + k] = (float)o[k];
        R->r[6 * R->n + 3 + k] = (float)dd[k];
    }
    R->set[R->n++] = set;
}

static void frame(const irid_patch_model *m, int p, double u, double v, double s[3], double n[3], double t[3])
{
    double su[3], sv[3];
    irid_ref_eval(m, p, u, v, s, su, sv);
    n[0] = su[1] * sv[2] - su[2] * sv[1];
    n[1] = su[2] * sv[0] - su[0] * sv[2];
    n[2] = su[0] * sv[1] - su[1] * sv[0];
    double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (l < 1e-9) { /* collapsed here: use a nearby normal */
        irid_ref_eval(m, p, u + (u < 0.5 ? 1e-3 : -1e-3), v + (v < 0.5 ? 1e-3 : -1e-3), s, su, sv);
        irid_ref_eval(m, p, u, v, s, NULL, NULL);
        n[0] = su[1] * sv[2] - su[2] * sv[1];
        n[1] = su[2] * sv[0] - su[0] * sv[2];
        n[2] = su[0] * sv[1] - su[1] * sv[0];
    }
    norm3(n);
    /* a tangent: S_u projected off n (or any vector across n) */
    double a = su[0] * n[0] + su[1] * n[1] + su[2] * n[2];
    for (int k = 0; k < 3; k++)
        t[k] = su[k] - a * n[k];
    if (t[0] * t[0] + t[1] * t[1] + t[2] * t[2] < 1e-18) {
        double e[3] = {n[1], -n[0], 0};
        if (fabs(n[2]) > 0.9) {
            e[0] = 1;
            e[1] = 0;
            e[2] = 0;
        }
        a = e[0] * n[0] + e[1] * n[1] + e[2] * n[2];
        for (int k = 0; k < 3; k++)
            t[k] = e[k] - a * n[k];
    }
    norm3(t);
}

static void make_rays(const irid_patch_model *m, rays *R, const double *apex, int napex)
{
    double lo[3], hi[3];
    irid_patches_bounds(m, lo, hi);
    double diag = irid_patches_diagonal(m);
    double c[3] = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
    double s[3], n[3], t[3], o[3], d[3];
    for (int k = 0; k < 120; k++) { /* aimed at a surface point, oblique */
        int p = (int)(unit() * m->count) % m->count;
        frame(m, p, unit(), unit(), s, n, t);
        double dir[3] = {sym(), sym(), sym()};
        norm3(dir);
        for (int i = 0; i < 3; i++) {
            o[i] = s[i] + diag * dir[i];
            d[i] = -dir[i];
        }
        add_ray(R, SET_AIMED, o, d);
    }
    for (int k = 0; k < 60; k++) { /* random lines */
        double dir[3] = {sym(), sym(), sym()};
        for (int i = 0; i < 3; i++)
            o[i] = c[i] + diag * sym();
        add_ray(R, SET_RANDOM, o, dir);
    }
    for (int k = 0; k < 40; k++) { /* grazing: 1e-3 diag off a tangent, both sides */
        int p = (int)(unit() * m->count) % m->count;
        frame(m, p, 0.1 + 0.8 * unit(), 0.1 + 0.8 * unit(), s, n, t);
        double off = (k % 2 ? 1e-3 : -1e-3) * diag;
        for (int i = 0; i < 3; i++) {
            o[i] = s[i] - diag * t[i] + off * n[i];
            d[i] = t[i];
        }
        add_ray(R, SET_GRAZING, o, d);
    }
    for (int k = 0; k < 20; k++) { /* exact tangents */
        int p = (int)(unit() * m->count) % m->count;
        frame(m, p, 0.1 + 0.8 * unit(), 0.1 + 0.8 * unit(), s, n, t);
        for (int i = 0; i < 3; i++) {
            o[i] = s[i] - diag * t[i];
            d[i] = t[i];
        }
        add_ray(R, SET_TANGENT, o, d);
    }
    for (int k = 0; k < 48; k++) { /* through edges and corners */
        int p = (int)(unit() * m->count) % m->count;
        double u = unit(), v = unit();
        if (k % 3 == 0)
            u = k % 2;
        else if (k % 3 == 1)
            v = k % 2;
        else {
            u = k % 2;
            v = (k / 2) % 2;
        }
        frame(m, p, u, v, s, n, t);
        double tilt = (k % 4) * 0.3;
        for (int i = 0; i < 3; i++) {
            d[i] = -n[i] + tilt * t[i];
            o[i] = s[i] - diag * d[i];
        }
        add_ray(R, SET_EDGES, o, d);
    }
    for (int a = 0; a < napex; a++)
        for (int k = 0; k < 12; k++) { /* at a collapsed apex */
            double dir[3] = {sym(), sym(), sym()};
            norm3(dir);
            double e = k < 6 ? 0.0 : 1e-4 * diag;
            for (int i = 0; i < 3; i++) {
                o[i] = apex[3 * a + i] + diag * dir[i] + e * sym();
                d[i] = -dir[i];
            }
            add_ray(R, SET_APEX, o, d);
        }
    for (int k = 0; k < 20; k++) { /* from 1000 diagonals away */
        int p = (int)(unit() * m->count) % m->count;
        frame(m, p, unit(), unit(), s, n, t);
        double dir[3] = {sym(), sym(), sym()};
        norm3(dir);
        for (int i = 0; i < 3; i++) {
            o[i] = s[i] + 1000 * diag * dir[i];
            d[i] = -dir[i];
        }
        add_ray(R, SET_FAR, o, d);
    }
    for (int k = 0; k < 40; k++) { /* starting on the surface */
        int p = (int)(unit() * m->count) % m->count;
        frame(m, p, unit(), unit(), s, n, t);
        double dir[3] = {sym(), sym(), sym()};
        add_ray(R, SET_START, s, dir);
    }
}

typedef ref_bz_hit result;

static void kernel_hits(irid_cl *cl, const irid_patch_model *m, int brute, const rays *R, double tmin_start,
                        result *out)
{
    irid_err err;
    irid_bz_options opt = irid_bz_options_default();
    opt.brute = brute;
    irid_bz_scene sc;
    if (!CHECK(irid_bz_scene_open(cl, m, &opt, &sc, &err) == 0, "scene: %s", err.msg))
        exit(1);
    float *f = malloc(sizeof(float) * IRID_RAY_OUT_FLOATS * (size_t)R->n);
    int *oi = malloc(sizeof(int) * IRID_RAY_OUT_INTS * (size_t)R->n);
    float *r0 = malloc(sizeof(float) * 6 * (size_t)R->n);
    if (!f || !oi || !r0)
        exit(1);
    /* two runs: tmin 0 for the rays from outside, tmin_start for the rest */
    for (int pass = 0; pass < 2; pass++) {
        if (!CHECK(irid_bz_device_intersect(&sc.dev, R->r, R->n, pass ? (float)tmin_start : 0.0f, f, oi, NULL,
                                            &err) == 0,
                   "kernel: %s", err.msg))
            exit(1);
        for (int k = 0; k < R->n; k++) {
            if ((R->set[k] == SET_START) != pass)
                continue;
            out[k].t = f[IRID_RAY_OUT_FLOATS * k];
            out[k].u = f[IRID_RAY_OUT_FLOATS * k + 1];
            out[k].v = f[IRID_RAY_OUT_FLOATS * k + 2];
            out[k].patch = oi[IRID_RAY_OUT_INTS * k];
            const float *nn = f + IRID_RAY_OUT_FLOATS * k + 3;
            double nl = sqrt((double)nn[0] * nn[0] + (double)nn[1] * nn[1] + (double)nn[2] * nn[2]);
            if (out[k].patch >= 0 && !(fabs(nl - 1) < 1e-4 || (oi[IRID_RAY_OUT_INTS * k + 1] && nl == 0)))
                CHECK(0, "ray %d: normal length %g", k, nl);
        }
    }
    free(f);
    free(oi);
    free(r0);
    irid_bz_scene_close(&sc);
}

static const double no_offset[3] = {0, 0, 0};

static void check_model(irid_cl *cl, const char *label, const irid_patch_model *m, const double *apex, int napex)
{
    double diag = irid_patches_diagonal(m), tol = 1e-5 * diag, tstart = 1e-4 * diag;
    rays R = {0};
    make_rays(m, &R, apex, napex);
    result *kb = malloc(sizeof(result) * (size_t)R.n), *kf = malloc(sizeof(result) * (size_t)R.n);
    if (!kb || !kf)
        exit(1);
    kernel_hits(cl, m, 0, &R, tstart, kb);
    kernel_hits(cl, m, 1, &R, tstart, kf);
    int amb[NSETS] = {0}, cnt[NSETS] = {0}, hits[NSETS] = {0}, bad = 0, bad_bvh = 0, bad_pt = 0;
    for (int k = 0; k < R.n; k++) {
        const float *r = R.r + 6 * k;
        int set = R.set[k];
        double tmin = set == SET_START ? tstart : 0.0;
        cnt[set]++;
        result ref;
        ref_bz_ray_hit(m, r, no_offset, tmin, &ref);
        result gg = kb[k];
        const result *g = &gg;
        hits[set] += g->patch >= 0;
        if (g->patch >= 0) {
            int ok = g->patch < m->count && g->t > tmin && g->u >= 0 && g->u <= 1 && g->v >= 0 && g->v <= 1;
            double s[3];
            irid_ref_eval(m, ok ? g->patch : 0, g->u, g->v, s, NULL, NULL);
            double tp = 0, e = 0, dd = 0;
            for (int i = 0; i < 3; i++) {
                tp += (s[i] - (double)r[i]) * (double)r[3 + i];
                dd += (double)r[3 + i] * (double)r[3 + i];
            }
            tp /= dd; /* the float direction is unit only to rounding */
            for (int i = 0; i < 3; i++) {
                double x = s[i] - ((double)r[i] + tp * (double)r[3 + i]);
                e += x * x;
            }
            double ulp = (double)nextafterf((float)tp, INFINITY) - (double)(float)tp;
            if ((!ok || sqrt(e) > tol || fabs(g->t - tp) > tol + 2 * ulp) && bad_pt++ < 4)
                CHECK(0, "%s ray %d (%s): hit t %.9g patch %d uv %g %g: S(u, v) is %.3g from the ray at t %.9g", label,
                      k, set_names[set], g->t, g->patch, g->u, g->v, sqrt(e), tp);
            gg.t = tp;
        }
        if (!ref_bz_same_hit(g, &ref, tol)) {
            /* the nearer of the two answers, if only one hit or they differ */
            const result *lone = g->patch < 0 ? &ref : ref.patch < 0 ? g : (g->t < ref.t ? g : &ref);
            if (ref_bz_boundary_distance(m, lone) <= tol || ref_bz_near_silhouette(m, r, tmin, tol, &ref, g)) {
                amb[set]++;
            } else if (bad++ < 8) {
                CHECK(0, "%s ray %d (%s) o (%.9g %.9g %.9g) d (%.9g %.9g %.9g): kernel t %.9g patch %d uv %.6f %.6f, "
                         "reference t %.9g patch %d uv %.6f %.6f",
                      label, k, set_names[set], r[0], r[1], r[2], r[3], r[4], r[5], g->t, g->patch, g->u, g->v,
                      ref.t, ref.patch, ref.u, ref.v);
            }
        }
        result fb = kf[k];
        if (fb.patch >= 0) { /* the same projection for the brute-force hit */
            double s[3], tp = 0, dd = 0;
            irid_ref_eval(m, fb.patch, fb.u, fb.v, s, NULL, NULL);
            for (int i = 0; i < 3; i++) {
                tp += (s[i] - (double)r[i]) * (double)r[3 + i];
                dd += (double)r[3 + i] * (double)r[3 + i];
            }
            fb.t = tp / dd;
        }
        if (!ref_bz_same_hit(g, &fb, tol) && !ref_bz_near_silhouette(m, r, tmin, tol, g, &fb) && bad_bvh++ < 4)
            CHECK(0, "%s ray %d (%s): BVH t %.9g patch %d, brute force t %.9g patch %d", label, k, set_names[set], g->t,
                  g->patch, fb.t, fb.patch);
    }
    CHECK(bad == 0, "%s: %d of %d rays disagree with the reference away from silhouettes", label, bad, R.n);
    CHECK(bad_pt == 0, "%s: %d hits off the ray", label, bad_pt);
    CHECK(bad_bvh == 0, "%s: %d BVH results differ from brute force", label, bad_bvh);
    int amb_other = 0, n_other = 0;
    for (int s = 0; s < NSETS; s++)
        if (s != SET_TANGENT && s != SET_EDGES && s != SET_APEX) { /* aimed, random, grazing, start, far */
            amb_other += amb[s];
            n_other += cnt[s];
        }
    CHECK(amb_other * 20 <= n_other, "%s: %d of %d aimed, random, grazing and start rays needed the silhouette "
                                     "allowance", label, amb_other, n_other);
    printf("  %-9s %3d patches:", label, m->count);
    for (int s = 0; s < NSETS; s++)
        if (cnt[s])
            printf(" %s %d/%d hit (%d near a silhouette)", set_names[s], hits[s], cnt[s], amb[s]);
    printf("\n");
    free(kb);
    free(kf);
    free(R.r);
    free(R.set);
}


int main(void)
{
    irid_cl cl;
    th_open(&cl);

    /* A hand-made case the comparator must reject: a hit against a miss on
     * a plain aimed ray is not excused. */
    {
        irid_patch_model m;
        ref_bz_load_model("synth:saddle", &m);
        float r[6] = {0.1f, 0.2f, 5.0f, 0.0f, 0.0f, -1.0f};
        result ref, miss = {-1, 0, 0, -1};
        ref_bz_ray_hit(&m, r, no_offset, 0.0, &ref);
        CHECK(ref.patch == 0 && fabs(ref.t - (5.0 - (0.01 - 0.04))) < 1e-6, "saddle hit at z = x^2 - y^2 (t %.9g)",
              ref.t);
        CHECK(!ref_bz_near_silhouette(&m, r, 0.0, 1e-5 * irid_patches_diagonal(&m), &ref, &miss),
              "a plain hit is not near a silhouette");
        irid_patches_free(&m);
    }

    static const char *const specs[] = {"synth:octant", "synth:saddle", "synth:cone", "synth:bowl", "synth:curved",
                                        "synth:sphere", "synth:random:100:3", "synth:mixed"};
    static const double octant_apex[3] = {0, 0, 1}, cone_apex[3] = {0, 0, 1}, sphere_apex[6] = {0, 0, 1, 0, 0, -1};
    for (int i = 0; i < 8; i++) {
        irid_patch_model m;
        ref_bz_load_model(specs[i], &m);
        const double *apex = i == 0 ? octant_apex : i == 2 ? cone_apex : i == 5 ? sphere_apex : NULL;
        check_model(&cl, specs[i] + 6, &m, apex, apex ? (i == 5 ? 2 : 1) : 0);
        irid_patches_free(&m);
    }
    {
        irid_patch_model m;
        char path[2048];
        ref_data_path(path, sizeof path, "patches/teapot.bpt");
        ref_bz_load_model(path, &m);
        static const double apex[6] = {0, 0, 3.15, 0, 0, 0};
        check_model(&cl, "teapot", &m, apex, 2);
        irid_patches_free(&m);
    }
    irid_cl_close(&cl);
    return th_finish("test_bezier_intersect");
}
