/* irid: bezier_ref.c -- double references for distance and intersection.
 * Deliberately shares no code with kernels/: the basis is the explicit
 * Bernstein polynomial C(n,i) t^i (1-t)^(n-i), subdivision its own small
 * de Casteljau split, and the solvers sampling + Newton. */
#include "geom/bezier_ref.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAXD 7
#define MAXP ((MAXD + 1) * (MAXD + 1))

static double binom(int n, int k)
{
    if (k < 0 || k > n)
        return 0.0;
    double r = 1.0;
    for (int i = 1; i <= k; i++)
        r = r * (n - k + i) / i;
    return r;
}

/* B_i^n(t); 0 outside 0..n. */
static double bern(int n, int i, double t)
{
    if (i < 0 || i > n || n < 0)
        return 0.0;
    double r = binom(n, i);
    for (int k = 0; k < i; k++)
        r *= t;
    for (int k = 0; k < n - i; k++)
        r *= 1.0 - t;
    return r;
}

/* Value, first and second derivative of B_i^n at t. */
static void bern2(int n, int i, double t, double *b, double *db, double *ddb)
{
    *b = bern(n, i, t);
    *db = n * (bern(n - 1, i - 1, t) - bern(n - 1, i, t));
    *ddb = n >= 2 ? n * (n - 1) * (bern(n - 2, i - 2, t) - 2 * bern(n - 2, i - 1, t) + bern(n - 2, i, t))
                  : 0.0;
}

typedef struct jet {
    double s[3], su[3], sv[3], suu[3], suv[3], svv[3];
} jet;

static void eval_jet(const irid_patch_model *m, int p, double u, double v, jet *j)
{
    int du = m->deg[2 * p], dv = m->deg[2 * p + 1];
    const double *P = m->pts + 3 * (size_t)m->first[p];
    double bu[MAXD + 1], dbu[MAXD + 1], ddbu[MAXD + 1], bv[MAXD + 1], dbv[MAXD + 1], ddbv[MAXD + 1];
    for (int i = 0; i <= du; i++)
        bern2(du, i, u, &bu[i], &dbu[i], &ddbu[i]);
    for (int k = 0; k <= dv; k++)
        bern2(dv, k, v, &bv[k], &dbv[k], &ddbv[k]);
    memset(j, 0, sizeof *j);
    for (int i = 0; i <= du; i++)
        for (int k = 0; k <= dv; k++) {
            const double *q = P + 3 * (i * (dv + 1) + k);
            for (int c = 0; c < 3; c++) {
                j->s[c] += q[c] * bu[i] * bv[k];
                j->su[c] += q[c] * dbu[i] * bv[k];
                j->sv[c] += q[c] * bu[i] * dbv[k];
                j->suu[c] += q[c] * ddbu[i] * bv[k];
                j->suv[c] += q[c] * dbu[i] * dbv[k];
                j->svv[c] += q[c] * bu[i] * ddbv[k];
            }
        }
}

void irid_ref_eval(const irid_patch_model *m, int p, double u, double v, double s[3], double su[3],
                   double sv[3])
{
    jet j;
    eval_jet(m, p, u, v, &j);
    memcpy(s, j.s, sizeof j.s);
    if (su)
        memcpy(su, j.su, sizeof j.su);
    if (sv)
        memcpy(sv, j.sv, sizeof j.sv);
}

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* h = |S(u, v) - q|^2, values only. */
static double h_at(const irid_patch_model *m, int p, double u, double v, const double q[3])
{
    int du = m->deg[2 * p], dv = m->deg[2 * p + 1];
    const double *P = m->pts + 3 * (size_t)m->first[p];
    double bu[MAXD + 1], bv[MAXD + 1], s[3] = {0, 0, 0};
    for (int i = 0; i <= du; i++)
        bu[i] = bern(du, i, u);
    for (int k = 0; k <= dv; k++)
        bv[k] = bern(dv, k, v);
    for (int i = 0; i <= du; i++)
        for (int k = 0; k <= dv; k++) {
            const double *x = P + 3 * (i * (dv + 1) + k);
            double w = bu[i] * bv[k];
            s[0] += w * x[0];
            s[1] += w * x[1];
            s[2] += w * x[2];
        }
    double r[3] = {s[0] - q[0], s[1] - q[1], s[2] - q[2]};
    return dot3(r, r);
}

static double clamp01(double x) { return x < 0 ? 0 : x > 1 ? 1 : x; }

/* Minimise h = |S - q|^2 over [0,1]^2 from (u, v), moving only the free
 * coordinates: projected Newton with Levenberg damping and a backtracking
 * line search (so h never increases). */
static double newton_min(const irid_patch_model *m, int p, const double q[3], double *pu, double *pv,
                         int free_u, int free_v)
{
    double u = *pu, v = *pv;
    double h = h_at(m, p, u, v, q);
    for (int it = 0; it < 60; it++) {
        jet j;
        eval_jet(m, p, u, v, &j);
        double r[3] = {j.s[0] - q[0], j.s[1] - q[1], j.s[2] - q[2]};
        double g[2] = {dot3(j.su, r), dot3(j.sv, r)};
        double H[2][2] = {{dot3(j.su, j.su) + dot3(j.suu, r), dot3(j.su, j.sv) + dot3(j.suv, r)},
                          {0, dot3(j.sv, j.sv) + dot3(j.svv, r)}};
        H[1][0] = H[0][1];
        int fr[2] = {free_u, free_v};
        double x[2] = {u, v};
        for (int k = 0; k < 2; k++)
            if ((x[k] <= 0 && g[k] > 0) || (x[k] >= 1 && g[k] < 0))
                fr[k] = 0;
        double d[2] = {0, 0};
        double scale = fabs(H[0][0]) + fabs(H[1][1]) + 1e-300;
        if (fr[0] && fr[1]) {
            /* damp until positive definite */
            double lam = 0;
            for (int tries = 0; tries < 60; tries++) {
                double a = H[0][0] + lam, b = H[0][1], c = H[1][1] + lam;
                double det = a * c - b * b;
                if (a > 0 && det > 1e-14 * scale * scale) {
                    d[0] = -(c * g[0] - b * g[1]) / det;
                    d[1] = -(a * g[1] - b * g[0]) / det;
                    break;
                }
                lam = lam ? lam * 4 : 1e-8 * scale;
            }
        } else if (fr[0] || fr[1]) {
            int k = fr[0] ? 0 : 1;
            double a = H[k][k];
            if (!(a > 1e-12 * scale))
                a = fabs(a) + 1e-3 * scale;
            d[k] = -g[k] / a;
        } else {
            break;
        }
        double t = 1.0, gd = g[0] * d[0] + g[1] * d[1];
        double un = u, vn = v, hn = h;
        int moved = 0;
        for (int ls = 0; ls < 40; ls++) {
            un = clamp01(u + t * d[0]);
            vn = clamp01(v + t * d[1]);
            hn = h_at(m, p, un, vn, q);
            if (hn <= h + 1e-4 * t * gd || hn < h) {
                moved = 1;
                break;
            }
            t *= 0.5;
        }
        if (!moved)
            break;
        double step = fabs(un - u) + fabs(vn - v);
        u = un;
        v = vn;
        h = hn;
        if (step < 1e-15)
            break;
    }
    *pu = u;
    *pv = v;
    return h;
}

/* Compass search from (u, v) over the free coordinates: try the eight
 * (or two) neighbours at the current step, move to the best, halve the step
 * when none is better.  Derivative-free and slow, but it cannot stall in a
 * flat valley (near a centre of curvature) the way Newton's method does. */
static double pattern_min(const irid_patch_model *m, int p, const double q[3], double *pu, double *pv,
                          int free_u, int free_v, double step)
{
    double u = *pu, v = *pv, h = h_at(m, p, u, v, q);
    for (int it = 0; it < 400 && step > 1e-11; it++) {
        double bu = u, bv = v, bh = h;
        for (int a = -1; a <= 1; a++)
            for (int b = -1; b <= 1; b++) {
                if ((!a && !b) || (a && !free_u) || (b && !free_v))
                    continue;
                double uu = clamp01(u + a * step), vv = clamp01(v + b * step);
                double hh = h_at(m, p, uu, vv, q);
                if (hh < bh) {
                    bh = hh;
                    bu = uu;
                    bv = vv;
                }
            }
        if (bh < h) {
            u = bu;
            v = bv;
            h = bh;
        } else {
            step *= 0.5;
        }
    }
    *pu = u;
    *pv = v;
    return h;
}

/* Newton, then compass search, then Newton again. */
static double polish_min(const irid_patch_model *m, int p, const double q[3], double *pu, double *pv, int free_u,
                         int free_v, double step)
{
    newton_min(m, p, q, pu, pv, free_u, free_v);
    pattern_min(m, p, q, pu, pv, free_u, free_v, step);
    return newton_min(m, p, q, pu, pv, free_u, free_v);
}

typedef struct best_t {
    double h, u, v;
    int patch;
} best_t;

static void offer(best_t *b, int p, double u, double v, double h)
{
    if (h < b->h) {
        b->h = h;
        b->u = u;
        b->v = v;
        b->patch = p;
    }
}

static void patch_box(const irid_patch_model *m, int p, double lo[3], double hi[3])
{
    int n = (m->deg[2 * p] + 1) * (m->deg[2 * p + 1] + 1);
    const double *P = m->pts + 3 * (size_t)m->first[p];
    for (int c = 0; c < 3; c++)
        lo[c] = hi[c] = P[c];
    for (int k = 1; k < n; k++)
        for (int c = 0; c < 3; c++) {
            lo[c] = fmin(lo[c], P[3 * k + c]);
            hi[c] = fmax(hi[c], P[3 * k + c]);
        }
}

static double box_d2(const double lo[3], const double hi[3], const double q[3])
{
    double s = 0;
    for (int c = 0; c < 3; c++) {
        double d = fmax(fmax(lo[c] - q[c], q[c] - hi[c]), 0.0);
        s += d * d;
    }
    return s;
}

#define G IRID_REF_GRID
#define GE (4 * IRID_REF_GRID)

static void patch_distance(const irid_patch_model *m, int p, const double q[3], best_t *b)
{
    /* corners */
    for (int k = 0; k < 4; k++) {
        double u = k & 1, v = (k >> 1) & 1;
        offer(b, p, u, v, h_at(m, p, u, v, q));
    }
    /* face: every grid point that is a local minimum along u or along v
     * seeds Newton's method (a narrow valley that runs diagonally between
     * grid lines has no 2-D grid minimum near its floor, but each row
     * across it has one); the 24 lowest seeds are polished, the 4 best
     * results again by compass search. */
    double hg[(G + 1) * (G + 1)];
    for (int i = 0; i <= G; i++)
        for (int k = 0; k <= G; k++)
            hg[i * (G + 1) + k] = h_at(m, p, (double)i / G, (double)k / G, q);
    int cand[(G + 1) * (G + 1)];
    int nc = 0;
    for (int i = 0; i <= G; i++)
        for (int k = 0; k <= G; k++) {
            double x = hg[i * (G + 1) + k];
            int min_u = (i == 0 || hg[(i - 1) * (G + 1) + k] >= x) && (i == G || hg[(i + 1) * (G + 1) + k] >= x);
            int min_v = (k == 0 || hg[i * (G + 1) + k - 1] >= x) && (k == G || hg[i * (G + 1) + k + 1] >= x);
            if (min_u || min_v)
                cand[nc++] = i * (G + 1) + k;
        }
    for (int a = 1; a < nc; a++)
        for (int c = a; c > 0 && hg[cand[c]] < hg[cand[c - 1]]; c--) {
            int t = cand[c];
            cand[c] = cand[c - 1];
            cand[c - 1] = t;
        }
    double ru[24], rv[24], rh[24];
    int nr = 0;
    for (int a = 0; a < nc && a < 24; a++) {
        double u = (double)(cand[a] / (G + 1)) / G, v = (double)(cand[a] % (G + 1)) / G;
        double h = newton_min(m, p, q, &u, &v, 1, 1);
        offer(b, p, u, v, h);
        /* keep the results sorted */
        int at = nr++;
        while (at > 0 && rh[at - 1] > h) {
            ru[at] = ru[at - 1];
            rv[at] = rv[at - 1];
            rh[at] = rh[at - 1];
            at--;
        }
        ru[at] = u;
        rv[at] = v;
        rh[at] = h;
    }
    for (int a = 0; a < nr && a < 4; a++) {
        double u = ru[a], v = rv[a];
        double h = polish_min(m, p, q, &u, &v, 1, 1, 0.5 / G);
        offer(b, p, u, v, h);
    }
    /* edges */
    for (int e = 0; e < 4; e++) {
        double he[GE + 1];
        for (int i = 0; i <= GE; i++) {
            double t = (double)i / GE;
            double u = e < 2 ? t : (e == 2 ? 0 : 1), v = e < 2 ? (e == 0 ? 0 : 1) : t;
            he[i] = h_at(m, p, u, v, q);
        }
        for (int i = 0; i <= GE; i++) {
            if ((i > 0 && he[i - 1] < he[i]) || (i < GE && he[i + 1] < he[i]))
                continue;
            double t = (double)i / GE;
            double u = e < 2 ? t : (e == 2 ? 0 : 1), v = e < 2 ? (e == 0 ? 0 : 1) : t;
            double h = polish_min(m, p, q, &u, &v, e < 2, e >= 2, 1.0 / GE);
            offer(b, p, u, v, h);
        }
    }
}

typedef struct order_t {
    double d2;
    int p;
} order_t;

static int by_d2(const void *a, const void *b)
{
    double x = ((const order_t *)a)->d2, y = ((const order_t *)b)->d2;
    return x < y ? -1 : x > y;
}

void irid_ref_distance(const irid_patch_model *m, const double q[3], irid_ref_dist *out)
{
    memset(out, 0, sizeof *out);
    out->patch = -1;
    out->dist = INFINITY;
    if (m->count == 0)
        return;
    order_t *ord = malloc(sizeof(order_t) * (size_t)m->count);
    if (!ord)
        return;
    for (int p = 0; p < m->count; p++) {
        double lo[3], hi[3];
        patch_box(m, p, lo, hi);
        ord[p].d2 = box_d2(lo, hi, q);
        ord[p].p = p;
    }
    qsort(ord, (size_t)m->count, sizeof *ord, by_d2);
    best_t b = {INFINITY, 0, 0, -1};
    for (int k = 0; k < m->count; k++) {
        if (ord[k].d2 > b.h)
            break; /* the box bounds the patch: nothing farther can win */
        patch_distance(m, ord[k].p, q, &b);
    }
    free(ord);
    double s[3];
    irid_ref_eval(m, b.patch, b.u, b.v, s, NULL, NULL);
    out->patch = b.patch;
    out->u = b.u;
    out->v = b.v;
    memcpy(out->point, s, sizeof s);
    double r[3] = {s[0] - q[0], s[1] - q[1], s[2] - q[2]};
    out->dist = sqrt(dot3(r, r));
}

/* ---------------------------------------------------------------- rays */

#define RAY_LEVELS 6
#define RAY_STACK 64

typedef struct sub_t {
    double u0, u1, v0, v1;
    int level;
    double net[3 * MAXP];
} sub_t;

/* Split a net at the middle along u (dir 0) or v (dir 1). */
static void split_net(const double *net, int du, int dv, int dir, double *a, double *b)
{
    int n = dir == 0 ? du : dv, lines = dir == 0 ? dv + 1 : du + 1;
    for (int l = 0; l < lines; l++)
        for (int c = 0; c < 3; c++) {
            double w[MAXD + 1];
            for (int i = 0; i <= n; i++) {
                int idx = dir == 0 ? i * (dv + 1) + l : l * (dv + 1) + i;
                w[i] = net[3 * idx + c];
            }
            double left[MAXD + 1], right[MAXD + 1];
            for (int r = 0; r <= n; r++) {
                left[r] = w[0];
                right[n - r] = w[n - r];
                for (int i = 0; i < n - r; i++)
                    w[i] = 0.5 * (w[i] + w[i + 1]);
            }
            for (int i = 0; i <= n; i++) {
                int idx = dir == 0 ? i * (dv + 1) + l : l * (dv + 1) + i;
                a[3 * idx + c] = left[i];
                b[3 * idx + c] = right[i];
            }
        }
}

static int ray_box(const double lo[3], const double hi[3], const double o[3], const double d[3], double t0,
                   double t1)
{
    for (int c = 0; c < 3; c++) {
        if (d[c] == 0) {
            if (o[c] < lo[c] || o[c] > hi[c])
                return 0;
            continue;
        }
        double a = (lo[c] - o[c]) / d[c], b = (hi[c] - o[c]) / d[c];
        if (a > b) {
            double t = a;
            a = b;
            b = t;
        }
        t0 = fmax(t0, a);
        t1 = fmin(t1, b);
        if (t0 > t1)
            return 0;
    }
    return 1;
}

/* Newton on S(u, v) - o - t d = 0 from (u, v); returns 1 on convergence. */
static int ray_newton(const irid_patch_model *m, int p, const double o[3], const double d[3], double tol,
                      double *pu, double *pv, double *pt)
{
    double u = *pu, v = *pv, s[3], su[3], sv[3];
    irid_ref_eval(m, p, u, v, s, su, sv);
    double dd = dot3(d, d);
    double t = ((s[0] - o[0]) * d[0] + (s[1] - o[1]) * d[1] + (s[2] - o[2]) * d[2]) / dd;
    for (int it = 0; it < 40; it++) {
        irid_ref_eval(m, p, u, v, s, su, sv);
        double F[3] = {s[0] - o[0] - t * d[0], s[1] - o[1] - t * d[1], s[2] - o[2] - t * d[2]};
        if (sqrt(dot3(F, F)) < tol) {
            if (u < -1e-9 || u > 1 + 1e-9 || v < -1e-9 || v > 1 + 1e-9)
                return 0;
            *pu = clamp01(u);
            *pv = clamp01(v);
            *pt = t;
            return 1;
        }
        /* J = [su sv -d]; solve J x = -F by Cramer's rule */
        double J[3][3] = {{su[0], sv[0], -d[0]}, {su[1], sv[1], -d[1]}, {su[2], sv[2], -d[2]}};
        double det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) -
                     J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
                     J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
        if (fabs(det) < 1e-300)
            return 0;
        double x[3];
        for (int k = 0; k < 3; k++) {
            double A[3][3];
            memcpy(A, J, sizeof A);
            for (int r = 0; r < 3; r++)
                A[r][k] = -F[r];
            x[k] = (A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
                    A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                    A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0])) /
                   det;
        }
        u += x[0];
        v += x[1];
        t += x[2];
        if (u < -0.5 || u > 1.5 || v < -0.5 || v > 1.5 || !isfinite(t))
            return 0;
    }
    return 0;
}

void irid_ref_intersect(const irid_patch_model *m, const double o[3], const double d[3], double tmin,
                        irid_ref_hit *out)
{
    out->t = -1;
    out->u = out->v = 0;
    out->patch = -1;
    if (!(dot3(d, d) > 0))
        return;
    double tbest = INFINITY;
    sub_t *stack = malloc(sizeof(sub_t) * RAY_STACK);
    if (!stack)
        return;
    for (int p = 0; p < m->count; p++) {
        int du = m->deg[2 * p], dv = m->deg[2 * p + 1], np = (du + 1) * (dv + 1);
        double lo[3], hi[3];
        patch_box(m, p, lo, hi);
        double diag = sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                           (hi[2] - lo[2]) * (hi[2] - lo[2]));
        double pad = 1e-9 * diag + 1e-300;
        double tol = 1e-10 * (diag + sqrt(dot3(o, o)) + 1e-300);
        int top = 0;
        stack[top].u0 = 0;
        stack[top].u1 = 1;
        stack[top].v0 = 0;
        stack[top].v1 = 1;
        stack[top].level = 0;
        memcpy(stack[top].net, m->pts + 3 * (size_t)m->first[p], sizeof(double) * 3 * (size_t)np);
        top++;
        while (top > 0) {
            sub_t s = stack[--top];
            double a[3], b[3];
            for (int c = 0; c < 3; c++) {
                a[c] = b[c] = s.net[c];
                for (int k = 1; k < np; k++) {
                    a[c] = fmin(a[c], s.net[3 * k + c]);
                    b[c] = fmax(b[c], s.net[3 * k + c]);
                }
                a[c] -= pad;
                b[c] += pad;
            }
            if (!ray_box(a, b, o, d, tmin, tbest))
                continue;
            if (s.level == RAY_LEVELS || top + 4 > RAY_STACK) {
                double u = 0.5 * (s.u0 + s.u1), v = 0.5 * (s.v0 + s.v1), t;
                if (ray_newton(m, p, o, d, tol, &u, &v, &t) && t > tmin && t < tbest) {
                    tbest = t;
                    out->t = t;
                    out->u = u;
                    out->v = v;
                    out->patch = p;
                }
                continue;
            }
            sub_t h0, h1;
            split_net(s.net, du, dv, 0, h0.net, h1.net);
            double um = 0.5 * (s.u0 + s.u1), vm = 0.5 * (s.v0 + s.v1);
            sub_t q[4];
            split_net(h0.net, du, dv, 1, q[0].net, q[1].net);
            split_net(h1.net, du, dv, 1, q[2].net, q[3].net);
            for (int k = 0; k < 4; k++) {
                q[k].u0 = k < 2 ? s.u0 : um;
                q[k].u1 = k < 2 ? um : s.u1;
                q[k].v0 = (k & 1) ? vm : s.v0;
                q[k].v1 = (k & 1) ? s.v1 : vm;
                q[k].level = s.level + 1;
                stack[top++] = q[k];
            }
        }
    }
    free(stack);
}
