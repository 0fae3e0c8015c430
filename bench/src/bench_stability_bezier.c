/* irid: bench_stability_bezier.c -- the Bezier rows of `irid-bench
 * stability`: the hard queries of tests/test_bezier_distance.c and
 * tests/test_bezier_intersect.c, on the same models (the synth: models of
 * host/patches.c and tests/data/patches/teapot.bpt, control points rounded
 * to float so that the double reference sees the kernels' geometry), run
 * through the float kernels (irid_bz_scene_open, irid_bz_device_distance,
 * irid_bz_device_intersect) and the host double references
 * (irid_ref_distance, irid_ref_intersect).
 *
 * Bounds, as the tests assert them, with tol = 1e-5 of the model's
 * bounding-box diagonal:
 *   distance: the kernel's float distance within tol + 2 float spacings of
 *   the reference; |Q - S| from its closest point, in double, within tol;
 *   (u, v) in [0, 1]^2 and S(u, v) within 1e-6 diag (+ float rounding) of
 *   the reported point; a unit normal (or the flag saying it is undefined);
 *   rays: both miss, or both hit with t (the projection of S(u, v) on the
 *   ray) within tol of the reference; S(u, v) within tol of the ray and the
 *   float t within tol + 2 spacings of that projection.  A ray where kernel
 *   and reference disagree is allowed when it lies within tol of a
 *   silhouette (the reference changes its answer, or gives the kernel's, for
 *   the ray moved by 1.5 tol across itself) or the lone hit is within tol of
 *   its patch's boundary; at most 5% of grazing and far rays may need that,
 *   any number of tangent and apex rays (they are built on silhouettes). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_stability.h"
#include "geom/bezier_device.h"
#include "geom/bezier_ref.h"
#include "kernels/patch_layout.h"
#include "ref/bezier_models.h"
#include "ref/rng.h"

#define DIST "point-patch distance"
#define RAY "ray-patch intersection"

/* ---------------------------------------------------------------- models */

enum { M_OCTANT, M_CONE, M_BOWL, M_SPHERE, M_SADDLE, M_CURVED, M_MIXED, M_TEAPOT, M_COUNT };

typedef struct bz_model {
    const char *label;
    irid_patch_model m;
    const irid_patch_model *pm; /* &m, or the caller's teapot */
    double diag;
    irid_bz_scene scene;
    int open;
    char err[512]; /* why it could not be loaded or opened */
} bz_model;

typedef struct bz_models {
    bz_model mod[M_COUNT];
} bz_models;

static void models_open(const stab_ctx *ctx, bz_models *ms)
{
    static const char *const spec[M_COUNT] = {"synth:octant", "synth:cone",   "synth:bowl",
                                              "synth:sphere", "synth:saddle", "synth:curved",
                                              "synth:mixed",  NULL};
    static const char *const label[M_COUNT] = {"octant", "cone",   "bowl",  "sphere",
                                               "saddle", "curved", "mixed", "teapot"};
    for (int i = 0; i < M_COUNT; i++) {
        bz_model *b = &ms->mod[i];
        memset(b, 0, sizeof *b);
        b->label = label[i];
        irid_err err;
        if (spec[i]) {
            if (irid_patches_load(spec[i], &b->m, &err) != 0) {
                snprintf(b->err, sizeof b->err, "%s: %s", spec[i], err.msg);
                continue;
            }
            irid_patches_round_to_float(&b->m);
            b->pm = &b->m;
        } else {
            b->pm = ctx->teapot;
        }
        b->diag = irid_patches_diagonal(b->pm);
        irid_bz_options opt = irid_bz_options_default();
        if (irid_bz_scene_open(ctx->cl, b->pm, &opt, &b->scene, &err) != 0) {
            snprintf(b->err, sizeof b->err, "%s: %s", label[i], err.msg);
            continue;
        }
        b->open = 1;
    }
}

static void models_close(bz_models *ms)
{
    for (int i = 0; i < M_COUNT; i++) {
        bz_model *b = &ms->mod[i];
        if (b->open)
            irid_bz_scene_close(&b->scene);
        if (b->pm == &b->m)
            irid_patches_free(&b->m);
    }
}

/* xorshift64*: deterministic query points */
typedef struct rng {
    uint64_t s;
} rng;

static double unit(rng *r) { return ref_xorshift_unit(&r->s); }

static double sym(rng *r) { return 2.0 * unit(r) - 1.0; }

static int rand_patch(rng *r, const irid_patch_model *m)
{
    int p = (int)(unit(r) * m->count);
    return p >= m->count ? m->count - 1 : p;
}

static void norm3(double v[3])
{
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int k = 0; k < 3; k++)
        v[k] = l > 0 ? v[k] / l : (k == 2);
}

/* S(u, v), the unit normal (from a nearby point where S_u x S_v vanishes)
 * and a unit tangent. */
static void frame(const irid_patch_model *m, int p, double u, double v, double s[3], double n[3],
                  double t[3])
{
    double su[3], sv[3];
    irid_ref_eval(m, p, u, v, s, su, sv);
    for (int tries = 0; tries < 2; tries++) {
        n[0] = su[1] * sv[2] - su[2] * sv[1];
        n[1] = su[2] * sv[0] - su[0] * sv[2];
        n[2] = su[0] * sv[1] - su[1] * sv[0];
        if (sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) >= 1e-9)
            break;
        double s2[3];
        irid_ref_eval(m, p, u + (u < 0.5 ? 1e-3 : -1e-3), v + (v < 0.5 ? 1e-3 : -1e-3), s2, su, sv);
    }
    norm3(n);
    double a = su[0] * n[0] + su[1] * n[1] + su[2] * n[2];
    for (int k = 0; k < 3; k++)
        t[k] = su[k] - a * n[k];
    if (t[0] * t[0] + t[1] * t[1] + t[2] * t[2] < 1e-18) {
        double e[3] = {fabs(n[2]) > 0.9 ? 1.0 : n[1], fabs(n[2]) > 0.9 ? 0.0 : -n[0], 0.0};
        a = e[0] * n[0] + e[1] * n[1] + e[2] * n[2];
        for (int k = 0; k < 3; k++)
            t[k] = e[k] - a * n[k];
    }
    norm3(t);
}

/* A growable list of float queries (3 floats a point, 6 a ray). */
typedef struct qlist {
    float *f;
    int n, cap, stride;
    int failed;
} qlist;

static void q_add(qlist *q, const double *v)
{
    if (q->failed)
        return;
    if (q->n == q->cap) {
        int cap = q->cap ? 2 * q->cap : 64;
        float *f = realloc(q->f, sizeof(float) * (size_t)q->stride * (size_t)cap);
        if (!f) {
            q->failed = 1;
            return;
        }
        q->f = f;
        q->cap = cap;
    }
    for (int k = 0; k < q->stride; k++)
        q->f[(size_t)q->stride * q->n + k] = (float)v[k];
    q->n++;
}

static void q_point(qlist *q, double x, double y, double z)
{
    double v[3] = {x, y, z};
    q_add(q, v);
}

static void q_ray(qlist *q, const double o[3], const double d[3])
{
    double v[6] = {o[0], o[1], o[2], d[0], d[1], d[2]};
    norm3(v + 3);
    q_add(q, v);
}

/* ------------------------------------------------------------- distance */

/* The worst query of a distance row, over every model it covers. */
typedef struct dacc {
    long count, nonfinite, bad_range, bad_point, bad_uv, bad_normal;
    double ratio, err, tol, ref, val, point_err;
    double q[3];
    const char *model;
    char broken[600];
} dacc;

static double float_spacing(double x)
{
    return (double)nextafterf((float)x, INFINITY) - (double)(float)x;
}

/* Run the points of q on model b, compare with the reference, accumulate. */
static void dist_run(bz_model *b, const qlist *q, dacc *a)
{
    if (a->broken[0])
        return;
    if (!b->open || q->failed) {
        snprintf(a->broken, sizeof a->broken, "%s", q->failed ? "out of memory" : b->err);
        return;
    }
    float *f = malloc(sizeof(float) * IRID_DIST_OUT_FLOATS * (size_t)q->n);
    int *oi = malloc(sizeof(int) * IRID_DIST_OUT_INTS * (size_t)q->n);
    irid_err err;
    if (!f || !oi) {
        snprintf(a->broken, sizeof a->broken, "out of memory");
    } else if (irid_bz_device_distance(&b->scene.dev, q->f, q->n, f, oi, NULL, &err) != 0) {
        snprintf(a->broken, sizeof a->broken, "%s: %s", b->label, err.msg);
    } else {
        const irid_patch_model *m = b->pm;
        double tol = 1e-5 * b->diag;
        for (int k = 0; k < q->n; k++) {
            const float *r = f + IRID_DIST_OUT_FLOATS * k;
            const int *ri = oi + IRID_DIST_OUT_INTS * k;
            double Q[3] = {q->f[3 * k], q->f[3 * k + 1], q->f[3 * k + 2]};
            a->count++;
            int finite = 1;
            for (int c = 0; c < IRID_DIST_OUT_FLOATS; c++)
                finite &= isfinite(r[c]) != 0;
            irid_ref_dist rd;
            irid_ref_distance(m, Q, &rd);
            double tk = tol + 2 * float_spacing(rd.dist);
            double e = fabs((double)r[0] - rd.dist);
            double ratio = finite && isfinite(e) ? e / tk : INFINITY;
            if (ratio > a->ratio || a->count == 1) {
                a->ratio = ratio;
                a->err = finite ? e : INFINITY;
                a->tol = tk;
                a->ref = rd.dist;
                a->val = r[0];
                memcpy(a->q, Q, sizeof Q);
                a->model = b->label;
            }
            if (!finite) {
                a->nonfinite++;
                continue;
            }
            if (!(ri[0] >= 0 && ri[0] < m->count && r[1] >= 0 && r[1] <= 1 && r[2] >= 0 &&
                  r[2] <= 1)) {
                a->bad_range++;
                continue;
            }
            /* |Q - S| from the float closest point, in double */
            double dx = r[3] - Q[0], dy = r[4] - Q[1], dz = r[5] - Q[2];
            double pe = fabs(sqrt(dx * dx + dy * dy + dz * dz) - rd.dist);
            a->point_err = fmax(a->point_err, pe / b->diag);
            a->bad_point += pe > tol;
            /* S(u, v) against the reported point */
            double s[3];
            irid_ref_eval(m, ri[0], r[1], r[2], s, NULL, NULL);
            double ue = sqrt((s[0] - r[3]) * (s[0] - r[3]) + (s[1] - r[4]) * (s[1] - r[4]) +
                             (s[2] - r[5]) * (s[2] - r[5]));
            double scale = fmax(fmax(fabs(s[0]), fabs(s[1])), fabs(s[2]));
            a->bad_uv += ue > 1e-6 * b->diag + 4e-7 * scale;
            double nl = sqrt((double)r[6] * r[6] + (double)r[7] * r[7] + (double)r[8] * r[8]);
            a->bad_normal += !(fabs(nl - 1) < 1e-4 || (ri[1] && nl == 0));
        }
    }
    free(f);
    free(oi);
}

static void dist_emit(const stab_ctx *ctx, stab_row *r, const dacc *a, const char *ref_what)
{
    if (a->broken[0]) {
        stab_row_broken(r, a->broken);
        stab_emit(ctx->table, r);
        return;
    }
    r->count = a->count;
    r->nonfinite = a->nonfinite;
    r->err = a->err;
    r->tol = a->tol;
    snprintf(r->tol_text, sizeof r->tol_text, "1e-5 diag + 2 float spacings");
    stab_cat(r->input, sizeof r->input, "; worst of %ld: %s, Q = (%.9g, %.9g, %.9g)", a->count,
             a->model, a->q[0], a->q[1], a->q[2]);
    snprintf(r->ref, sizeof r->ref, "%.9g (%s)", a->ref, ref_what);
    snprintf(r->val, sizeof r->val, "%.9g", a->val);
    stab_cat(r->note, sizeof r->note, "abs(Q - S) from the closest point: worst %.2e diag (bound "
             "1e-5)", a->point_err);
    struct {
        long n;
        const char *what;
    } sec[4] = {{a->bad_range, "patch or (u, v) out of range"},
                {a->bad_point, "closest point off by more than 1e-5 diag"},
                {a->bad_uv, "S(u, v) away from the reported point"},
                {a->bad_normal, "normal not unit length"}};
    for (int k = 0; k < 4; k++)
        if (sec[k].n) {
            stab_cat(r->note, sizeof r->note, "; %ld %s FAILS", sec[k].n, sec[k].what);
            r->fail = 1;
        }
    stab_emit(ctx->table, r);
}

static void dacc_init(dacc *a)
{
    memset(a, 0, sizeof *a);
    a->err = NAN;
}

/* Points on the surface (interior, or on edges and at corners, and 0.01
 * diag off them), per model. */
static void surface_points(const irid_patch_model *m, double diag, rng *g, int n, int edges,
                           qlist *q)
{
    for (int k = 0; k < n; k++) {
        int p = rand_patch(g, m);
        double u = unit(g), v = unit(g), s[3], nn[3], t[3];
        if (edges) {
            int kind = k % 3;
            if (kind == 0)
                u = (k / 3) % 2;
            else if (kind == 1)
                v = (k / 3) % 2;
            else
                u = (k / 3) % 2, v = (k / 6) % 2;
        }
        frame(m, p, u, v, s, nn, t);
        q_point(q, s[0], s[1], s[2]);
        if (edges) {
            double e = 0.01 * diag;
            q_point(q, s[0] + e * sym(g), s[1] + e * sym(g), s[2] + e * sym(g));
        }
    }
}

static void dist_rows(const stab_ctx *ctx, bz_models *ms)
{
    bz_model *mod = ms->mod;
    int quick = ctx->quick;
    rng g = {0x243F6A8885A308D3ULL};
    stab_row r;
    dacc a;

    /* collapsed edges */
    {
        qlist q = {NULL, 0, 0, 3, 0};
        for (int k = 0; k < 12; k++) {
            double e = k < 6 ? 1e-3 : 1e-5;
            q_point(&q, e * sym(&g), e * sym(&g), 1 + e * sym(&g));
        }
        q_point(&q, 0, 0, 1);
        q_point(&q, 0, 0, 1.001);
        q_point(&q, 0, 0, 0.999);
        q_point(&q, 0.3, 0.3, 1.2);
        dacc_init(&a);
        dist_run(&mod[M_OCTANT], &q, &a);
        stab_row_init(&r, DIST, "collapsed edge: sphere-octant pole");
        snprintf(r.input, sizeof r.input,
                 "synth:octant (bicubic; v = 1 collapsed to the pole (0, 0, 1)); the pole, 12 "
                 "points within 1e-3 and 1e-5 of it, (0, 0, 1 +- 0.001), (0.3, 0.3, 1.2)");
        dist_emit(ctx, &r, &a, "double");
        q.n = 0;
        for (int k = 0; k < 12; k++) {
            double e = k < 6 ? 1e-3 : 1e-5;
            q_point(&q, e * sym(&g), e * sym(&g), 1 + e * sym(&g));
        }
        q_point(&q, 0, 0, 1);
        q_point(&q, -0.2, -0.2, 1.1);
        q_point(&q, 0, 0, 1.5);
        dacc_init(&a);
        dist_run(&mod[M_CONE], &q, &a);
        stab_row_init(&r, DIST, "collapsed edge: cone apex");
        snprintf(r.input, sizeof r.input,
                 "synth:cone (u = 0 collapsed to a sharp apex at (0, 0, 1)); the apex, 12 points "
                 "within 1e-3 and 1e-5 of it, (-0.2, -0.2, 1.1), (0, 0, 1.5)");
        dist_emit(ctx, &r, &a, "double");
        q.n = 0;
        for (int k = 0; k < 8; k++) {
            double e = k < 4 ? 1e-3 : 1e-5;
            q_point(&q, e * sym(&g), e * sym(&g), 3.15 + e * unit(&g));
            q_point(&q, e * sym(&g), e * sym(&g), -e * unit(&g));
        }
        dacc_init(&a);
        dist_run(&mod[M_TEAPOT], &q, &a);
        stab_row_init(&r, DIST, "collapsed edges: teapot lid knob and bottom");
        snprintf(r.input, sizeof r.input,
                 "tests/data/patches/teapot.bpt (32 bicubic patches, collapsed first rows); 8 "
                 "points within 1e-3 and 1e-5 above (0, 0, 3.15) and 8 below (0, 0, 0)");
        dist_emit(ctx, &r, &a, "double");
        free(q.f);
    }

    /* centres of curvature and axes of revolution: infinitely many closest points */
    {
        qlist q = {NULL, 0, 0, 3, 0};
        dacc_init(&a);
        q_point(&q, 0, 0, 0);
        dist_run(&mod[M_SPHERE], &q, &a);
        q.n = 0;
        q_point(&q, 0, 0, 0);
        q_point(&q, 1e-6, 1e-6, 0);
        dist_run(&mod[M_OCTANT], &q, &a);
        stab_row_init(&r, DIST, "centre of curvature: sphere centre");
        snprintf(r.input, sizeof r.input,
                 "synth:sphere (8 bicubic octants) at (0, 0, 0); synth:octant at (0, 0, 0) and "
                 "(1e-6, 1e-6, 0): every surface point about equidistant");
        dist_emit(ctx, &r, &a, "double; a unit sphere would give 1, the bicubic octants differ "
                               "from it by their approximation error");
        dacc_init(&a);
        q.n = 0;
        q_point(&q, 0, 0, -0.5);
        q_point(&q, 0, 0, -2);
        dist_run(&mod[M_OCTANT], &q, &a);
        q.n = 0;
        for (int k = 0; k < 6; k++)
            q_point(&q, 0, 0, 0.8 + 0.15 * k);
        q_point(&q, 0, 0, 0.2);
        dist_run(&mod[M_BOWL], &q, &a);
        q.n = 0;
        q_point(&q, 0, 0, 1.5);
        dist_run(&mod[M_TEAPOT], &q, &a);
        stab_row_init(&r, DIST, "points on an axis of revolution");
        snprintf(r.input, sizeof r.input,
                 "synth:octant at (0, 0, -0.5), (0, 0, -2) (closest: the whole equator edge); "
                 "synth:bowl (z = r^2) at z = 0.2, 0.8-1.55 on its axis (closest: a circle); "
                 "teapot inside at (0, 0, 1.5)");
        dist_emit(ctx, &r, &a, "double");
        free(q.f);
    }

    /* on the surface; on edges and at corners; far away */
    static const int on_models[] = {M_SADDLE, M_CURVED, M_SPHERE, M_CONE, M_MIXED, M_TEAPOT};
    const int non = (int)(sizeof on_models / sizeof on_models[0]);
    const char *on_text = "synth:saddle, curved, sphere, cone, mixed (degrees 1x1-7x7), teapot";
    {
        qlist q = {NULL, 0, 0, 3, 0};
        dacc_init(&a);
        for (int i = 0; i < non; i++) {
            bz_model *b = &mod[on_models[i]];
            q.n = 0;
            if (b->pm && b->pm->count > 0)
                surface_points(b->pm, b->diag, &g, quick ? 12 : 24, 0, &q);
            dist_run(b, &q, &a);
        }
        stab_row_init(&r, DIST, "on-surface points");
        snprintf(r.input, sizeof r.input, "S(u, v) at %d random (u, v) per model, rounded to "
                 "float; %s", quick ? 12 : 24, on_text);
        dist_emit(ctx, &r, &a, "double; 0 before the point is rounded to float");

        dacc_init(&a);
        for (int i = 0; i < non; i++) {
            bz_model *b = &mod[on_models[i]];
            q.n = 0;
            if (b->pm && b->pm->count > 0)
                surface_points(b->pm, b->diag, &g, quick ? 12 : 24, 1, &q);
            dist_run(b, &q, &a);
        }
        stab_row_init(&r, DIST, "edge and corner points");
        snprintf(r.input, sizeof r.input, "S on u or v = 0/1 and at corners, %d per model, each "
                 "also moved 0.01 diag at random; %s", quick ? 12 : 24, on_text);
        dist_emit(ctx, &r, &a, "double");

        dacc_init(&a);
        for (int i = 0; i < non; i++) {
            bz_model *b = &mod[on_models[i]];
            q.n = 0;
            if (b->pm && b->pm->count > 0) {
                double lo[3], hi[3];
                irid_patches_bounds(b->pm, lo, hi);
                double psize = b->diag / sqrt((double)b->pm->count);
                for (int k = 0; k < 12; k++) {
                    double d[3] = {sym(&g), sym(&g), sym(&g)};
                    norm3(d);
                    q_point(&q, 0.5 * (lo[0] + hi[0]) + 1000 * psize * d[0],
                            0.5 * (lo[1] + hi[1]) + 1000 * psize * d[1],
                            0.5 * (lo[2] + hi[2]) + 1000 * psize * d[2]);
                }
            }
            dist_run(b, &q, &a);
        }
        stab_row_init(&r, DIST, "far points");
        snprintf(r.input, sizeof r.input, "12 points per model 1000 patch sizes (diag / "
                 "sqrt(patches)) from the box centre; %s", on_text);
        dist_emit(ctx, &r, &a, "double");
        free(q.f);
    }
}

/* ---------------------------------------------------------------- rays */

typedef struct racc {
    long count, nonfinite, hits, excused, bad_hit;
    double ratio, err, tol, ref_t, val_t;
    int ref_patch, val_patch;
    float ray[6];
    const char *model;
    char broken[600];
} racc;

typedef ref_bz_hit hit;

static void ray_run(bz_model *b, const qlist *q, racc *a)
{
    if (a->broken[0])
        return;
    if (!b->open || q->failed) {
        snprintf(a->broken, sizeof a->broken, "%s", q->failed ? "out of memory" : b->err);
        return;
    }
    float *f = malloc(sizeof(float) * IRID_RAY_OUT_FLOATS * (size_t)q->n);
    int *oi = malloc(sizeof(int) * IRID_RAY_OUT_INTS * (size_t)q->n);
    irid_err err;
    if (!f || !oi) {
        snprintf(a->broken, sizeof a->broken, "out of memory");
    } else if (irid_bz_device_intersect(&b->scene.dev, q->f, q->n, 0.0f, f, oi, NULL, &err) != 0) {
        snprintf(a->broken, sizeof a->broken, "%s: %s", b->label, err.msg);
    } else {
        const irid_patch_model *m = b->pm;
        double tol = 1e-5 * b->diag;
        static const double zero[3] = {0, 0, 0};
        for (int k = 0; k < q->n; k++) {
            const float *ray = q->f + 6 * k, *o = f + IRID_RAY_OUT_FLOATS * k;
            const int *oii = oi + IRID_RAY_OUT_INTS * k;
            a->count++;
            hit got = {o[0], o[1], o[2], oii[0]}, ref;
            int finite = isfinite(o[0]) != 0;
            if (got.patch >= 0)
                for (int c = 1; c < IRID_RAY_OUT_FLOATS; c++)
                    finite &= isfinite(o[c]) != 0;
            ref_bz_ray_hit(m, ray, zero, 0.0, &ref);
            double ratio = 0, e = 0;
            int excused = 0;
            if (!finite) {
                a->nonfinite++;
                ratio = e = INFINITY;
            } else {
                if (got.patch >= 0) {
                    a->hits++;
                    int ok = got.patch < m->count && got.t > 0 && got.u >= 0 && got.u <= 1 &&
                             got.v >= 0 && got.v <= 1;
                    double s[3], tp = 0, dd = 0, off = 0;
                    irid_ref_eval(m, ok ? got.patch : 0, got.u, got.v, s, NULL, NULL);
                    for (int i = 0; i < 3; i++) {
                        tp += (s[i] - (double)ray[i]) * (double)ray[3 + i];
                        dd += (double)ray[3 + i] * (double)ray[3 + i];
                    }
                    tp /= dd;
                    for (int i = 0; i < 3; i++) {
                        double x = s[i] - ((double)ray[i] + tp * (double)ray[3 + i]);
                        off += x * x;
                    }
                    double nl = sqrt((double)o[3] * o[3] + (double)o[4] * o[4] + (double)o[5] * o[5]);
                    if (!ok || sqrt(off) > tol || fabs(got.t - tp) > tol + 2 * float_spacing(tp) ||
                        !(fabs(nl - 1) < 1e-4 || (oii[1] && nl == 0)))
                        a->bad_hit++;
                    got.t = tp; /* compared as the projection of S(u, v), as the test does */
                }
                if (ref_bz_same_hit(&got, &ref, tol)) {
                    e = got.patch >= 0 ? fabs(got.t - ref.t) : 0;
                    ratio = e / tol;
                } else {
                    const hit *lone = got.patch < 0   ? &ref
                                      : ref.patch < 0 ? &got
                                      : (got.t < ref.t ? &got : &ref);
                    if (ref_bz_boundary_distance(m, lone) <= tol ||
                        ref_bz_near_silhouette(m, ray, 0.0, tol, &ref, &got)) {
                        excused = 1;
                        a->excused++;
                    } else {
                        e = got.patch >= 0 && ref.patch >= 0 ? fabs(got.t - ref.t) : INFINITY;
                        ratio = e / tol;
                    }
                }
            }
            if (!excused && (ratio > a->ratio || a->count == 1 || isnan(a->err))) {
                a->ratio = ratio;
                a->err = e;
                a->tol = tol;
                a->ref_t = ref.t, a->ref_patch = ref.patch;
                a->val_t = o[0], a->val_patch = oii[0];
                memcpy(a->ray, ray, sizeof a->ray);
                a->model = b->label;
            }
        }
    }
    free(f);
    free(oi);
}

static void ray_emit(const stab_ctx *ctx, stab_row *r, const racc *a, int allowance_limited)
{
    if (a->broken[0]) {
        stab_row_broken(r, a->broken);
        stab_emit(ctx->table, r);
        return;
    }
    r->count = a->count;
    r->nonfinite = a->nonfinite;
    r->err = a->err;
    r->tol = a->tol;
    snprintf(r->tol_text, sizeof r->tol_text, "1e-5 diag");
    if (a->model) {
        stab_cat(r->input, sizeof r->input,
                 "; worst of %ld: %s, o = (%.7g, %.7g, %.7g), d = (%.7g, %.7g, %.7g)",
                 a->count - a->excused, a->model, a->ray[0], a->ray[1], a->ray[2], a->ray[3],
                 a->ray[4], a->ray[5]);
        if (a->ref_patch >= 0)
            snprintf(r->ref, sizeof r->ref, "t = %.9g (double, patch %d)", a->ref_t, a->ref_patch);
        else
            snprintf(r->ref, sizeof r->ref, "miss (double)");
        if (a->val_patch >= 0)
            snprintf(r->val, sizeof r->val, "t = %.9g (patch %d)", a->val_t, a->val_patch);
        else
            snprintf(r->val, sizeof r->val, "miss");
    } else { /* every ray needed the silhouette allowance */
        r->err = 0;
        snprintf(r->ref, sizeof r->ref, "-");
        snprintf(r->val, sizeof r->val, "-");
    }
    stab_cat(r->note, sizeof r->note, "%ld of %ld hit; %ld within tol of a silhouette or patch "
             "boundary (allowed%s)", a->hits, a->count, a->excused,
             allowance_limited ? " for at most 5%" : "");
    if (allowance_limited && a->excused * 20 > a->count) {
        stab_cat(r->note, sizeof r->note, " FAILS");
        r->fail = 1;
    }
    if (a->bad_hit) {
        stab_cat(r->note, sizeof r->note, "; %ld hits off the ray, out of range or without a "
                 "unit normal FAILS", a->bad_hit);
        r->fail = 1;
    }
    stab_emit(ctx->table, r);
}

static void racc_init(racc *a)
{
    memset(a, 0, sizeof *a);
    a->err = NAN;
}

static void ray_rows(const stab_ctx *ctx, bz_models *ms)
{
    bz_model *mod = ms->mod;
    int quick = ctx->quick;
    rng g = {0x13198A2E03707344ULL};
    static const int models[] = {M_SPHERE, M_SADDLE, M_CURVED, M_CONE, M_MIXED, M_TEAPOT};
    const int nm = (int)(sizeof models / sizeof models[0]);
    const char *mtext = "synth:sphere, saddle, curved, cone, mixed, teapot";
    qlist q = {NULL, 0, 0, 6, 0};
    stab_row r;
    racc a;

    enum { TANGENT, GRAZING, FAR, NKINDS };
    static const char *const names[NKINDS] = {"tangent rays", "grazing rays",
                                              "rays from 1000 diagonals away"};
    for (int kind = 0; kind < NKINDS; kind++) {
        int per = kind == TANGENT ? (quick ? 10 : 20) : kind == GRAZING ? (quick ? 20 : 40)
                                                                        : (quick ? 10 : 20);
        racc_init(&a);
        for (int i = 0; i < nm; i++) {
            bz_model *b = &mod[models[i]];
            q.n = 0;
            for (int k = 0; b->pm && b->pm->count > 0 && k < per; k++) {
                int p = rand_patch(&g, b->pm);
                double s[3], n[3], t[3], o[3], d[3];
                if (kind == FAR) {
                    frame(b->pm, p, unit(&g), unit(&g), s, n, t);
                    double dir[3] = {sym(&g), sym(&g), sym(&g)};
                    norm3(dir);
                    for (int c = 0; c < 3; c++)
                        o[c] = s[c] + 1000 * b->diag * dir[c], d[c] = -dir[c];
                } else {
                    frame(b->pm, p, 0.1 + 0.8 * unit(&g), 0.1 + 0.8 * unit(&g), s, n, t);
                    double off = kind == GRAZING ? (k % 2 ? 1e-3 : -1e-3) * b->diag : 0.0;
                    for (int c = 0; c < 3; c++)
                        o[c] = s[c] - b->diag * t[c] + off * n[c], d[c] = t[c];
                }
                q_ray(&q, o, d);
            }
            ray_run(b, &q, &a);
        }
        stab_row_init(&r, RAY, names[kind]);
        if (kind == TANGENT)
            snprintf(r.input, sizeof r.input, "%d per model along the tangent at a random "
                     "interior S(u, v), starting 1 diag before it; %s", per, mtext);
        else if (kind == GRAZING)
            snprintf(r.input, sizeof r.input, "%d per model parallel to a tangent, 1e-3 diag "
                     "off it on either side; %s", per, mtext);
        else
            snprintf(r.input, sizeof r.input, "%d per model aimed at a random S(u, v) from 1000 "
                     "diagonals away; %s", per, mtext);
        ray_emit(ctx, &r, &a, kind != TANGENT);
    }

    /* rays at collapsed apexes */
    static const struct {
        int model;
        double p[3];
    } apex[] = {{M_OCTANT, {0, 0, 1}}, {M_CONE, {0, 0, 1}}, {M_SPHERE, {0, 0, 1}},
                {M_SPHERE, {0, 0, -1}}, {M_TEAPOT, {0, 0, 3.15}}, {M_TEAPOT, {0, 0, 0}}};
    racc_init(&a);
    for (size_t i = 0; i < sizeof apex / sizeof apex[0]; i++) {
        bz_model *b = &mod[apex[i].model];
        q.n = 0;
        for (int k = 0; k < 12; k++) {
            double dir[3] = {sym(&g), sym(&g), sym(&g)}, o[3], d[3];
            norm3(dir);
            double e = k < 6 ? 0.0 : 1e-4 * b->diag;
            for (int c = 0; c < 3; c++)
                o[c] = apex[i].p[c] + b->diag * dir[c] + e * sym(&g), d[c] = -dir[c];
            q_ray(&q, o, d);
        }
        ray_run(b, &q, &a);
    }
    stab_row_init(&r, RAY, "rays at collapsed apexes");
    snprintf(r.input, sizeof r.input, "12 rays from 1 diag away at each of: octant pole, cone "
             "apex, sphere poles, teapot knob and bottom (half aimed exactly, half 1e-4 diag off)");
    ray_emit(ctx, &r, &a, 0);
    free(q.f);
}

void stab_bezier_rows(const stab_ctx *ctx)
{
    bz_models ms;
    models_open(ctx, &ms);
    dist_rows(ctx, &ms);
    ray_rows(ctx, &ms);
    models_close(&ms);
}
