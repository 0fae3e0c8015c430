/* irid: bezier.h -- Bezier curves and tensor-product patches: Bernstein
 * evaluation with derivatives, derivative (difference) nets, de Casteljau
 * subdivision, and loading a patch from the device buffers.  Shared by the
 * kernels (float) and the host (double).
 *
 * Degree specialization (a -D option chosen by the host from the model):
 *   default             every patch is bicubic: degrees are the constant 3, so
 *                       loops have fixed trip counts and arrays fixed sizes;
 *   IRID_BZ_GENERAL=K   degrees are read from the patch table, each in 1..K
 *                       (K <= IRID_PATCH_MAX_DEGREE); arrays are sized for K.
 *
 * Nets are stored row-major with u along the rows: coefficient (i, j) of a
 * net of degree nu x nv is at [i * (nv + 1) + j].
 */
#ifndef IRID_BEZIER_H
#define IRID_BEZIER_H

#include "compat.h"
#include "patch_layout.h"

#define IRID_R(x) ((real)(x))

#ifdef IRID_BZ_GENERAL
#if IRID_BZ_GENERAL < 1 || IRID_BZ_GENERAL > IRID_PATCH_MAX_DEGREE
#error "IRID_BZ_GENERAL must be a degree in 1..7"
#endif
#define IRID_BZ_MAXDEG IRID_BZ_GENERAL
#define IRID_BZ_DU(s, p) irid_patch_du((s), (p))
#define IRID_BZ_DV(s, p) irid_patch_dv((s), (p))
#else
#define IRID_BZ_MAXDEG 3
#define IRID_BZ_DU(s, p) 3
#define IRID_BZ_DV(s, p) 3
#endif

#define IRID_BZ_NPTS ((IRID_BZ_MAXDEG + 1) * (IRID_BZ_MAXDEG + 1)) /* control points */
#define IRID_BZ_HCOLS (2 * IRID_BZ_MAXDEG + 1) /* coefficients per row of a product net */
#define IRID_BZ_HN (IRID_BZ_HCOLS * IRID_BZ_HCOLS) /* coefficients of a product net */

/* ------------------------------------------------------------ 3-vectors */
typedef struct irid_v3 {
    real x, y, z;
} irid_v3;

IRID_FN irid_v3 irid_v3_make(real x, real y, real z)
{
    irid_v3 r;
    r.x = x;
    r.y = y;
    r.z = z;
    return r;
}
IRID_FN irid_v3 irid_v3_add(irid_v3 a, irid_v3 b) { return irid_v3_make(a.x + b.x, a.y + b.y, a.z + b.z); }
IRID_FN irid_v3 irid_v3_sub(irid_v3 a, irid_v3 b) { return irid_v3_make(a.x - b.x, a.y - b.y, a.z - b.z); }
IRID_FN irid_v3 irid_v3_scale(irid_v3 a, real s) { return irid_v3_make(a.x * s, a.y * s, a.z * s); }
IRID_FN real irid_v3_dot(irid_v3 a, irid_v3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
IRID_FN irid_v3 irid_v3_cross(irid_v3 a, irid_v3 b)
{
    return irid_v3_make(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
IRID_FN real irid_v3_len(irid_v3 a) { return sqrt(irid_v3_dot(a, a)); }
/* a into three consecutive floats of an output buffer. */
IRID_FN void irid_v3_store(IRID_GLOBAL float *f, irid_v3 a)
{
    f[0] = (float)a.x;
    f[1] = (float)a.y;
    f[2] = (float)a.z;
}

IRID_FN int irid_imin(int a, int b) { return a < b ? a : b; }
IRID_FN int irid_imax(int a, int b) { return a > b ? a : b; }
IRID_FN real irid_clamp01(real t) { return fmin(fmax(t, IRID_R(0)), IRID_R(1)); }

/* ------------------------------------------------------------ Bernstein */
/* C(n, k) for the small n used here (at most 2 * IRID_PATCH_MAX_DEGREE),
 * exact in float: every partial product is an integer below 2^24. */
IRID_FN real irid_bz_binom(int n, int k)
{
    real r = IRID_R(1);
    for (int i = 1; i <= k; i++)
        r = r * (real)(n - k + i) / (real)i;
    return r;
}

/* Bernstein basis of degree n >= 1 at t: b[i] = B_i^n(t), db its first and
 * ddb its second derivative (ddb is all zero for n = 1).  Built by the
 * triangle B_i^r = (1-t) B_i^{r-1} + t B_{i-1}^{r-1} up to degree n - 1,
 * keeping the row of degree n - 2, for the derivatives
 *   dB_i^n  = n (B_{i-1}^{n-1} - B_i^{n-1}),
 *   ddB_i^n = n (n-1) (B_{i-2}^{n-2} - 2 B_{i-1}^{n-2} + B_i^{n-2}).
 * The rows are stored from index 2 with zeros below and above them, so the
 * loops read B_{-2} .. B_{n} without a test (in the general-degree kernels
 * the tests of the earlier form cost as much as the jet's sums); f, the row
 * of degree n - 2, is unused when n = 1, its factor n (n - 1) being 0. */
IRID_FN void irid_bz_basis2(int n, real t, real *b, real *db, real *ddb)
{
    real s = IRID_R(1) - t;
    real e[IRID_BZ_MAXDEG + 3], f[IRID_BZ_MAXDEG + 3];
    for (int k = 0; k < IRID_BZ_MAXDEG + 3; k++)
        e[k] = IRID_R(0);
    e[2] = IRID_R(1);
    for (int m = 1; m <= n - 2; m++)
        for (int i = m; i >= 0; i--)
            e[i + 2] = s * e[i + 2] + t * e[i + 1];
    for (int k = 0; k < IRID_BZ_MAXDEG + 3; k++)
        f[k] = e[k];
    if (n >= 2)
        for (int i = n - 1; i >= 0; i--)
            e[i + 2] = s * e[i + 2] + t * e[i + 1];
    real fn = (real)n, fnn = (real)(n * (n - 1));
    for (int i = 0; i <= n; i++) {
        b[i] = s * e[i + 2] + t * e[i + 1];
        db[i] = fn * (e[i + 1] - e[i + 2]);
        ddb[i] = fnn * (f[i] - IRID_R(2) * f[i + 1] + f[i + 2]);
    }
}

/* Value of the degree-n curve with coefficients c[0], c[stride], ... at t,
 * by de Casteljau's algorithm. */
IRID_FN real irid_bz_curve_eval(const real *c, int n, int stride, real t)
{
    real w[IRID_BZ_HCOLS];
    for (int i = 0; i <= n; i++)
        w[i] = c[i * stride];
    for (int r = 1; r <= n; r++)
        for (int i = 0; i <= n - r; i++)
            w[i] = w[i] + t * (w[i + 1] - w[i]);
    return w[0];
}

/* ---------------------------------------------------------- subdivision */
/* In place, replace the degree-n curve c (stride apart) by the control
 * points of its part over [0, t]. */
IRID_FN void irid_bz_keep_left(real *c, int n, int stride, real t)
{
    for (int r = 1; r <= n; r++)
        for (int i = n; i >= r; i--)
            c[i * stride] = c[(i - 1) * stride] + t * (c[i * stride] - c[(i - 1) * stride]);
}

/* In place, the part over [t, 1]. */
IRID_FN void irid_bz_keep_right(real *c, int n, int stride, real t)
{
    for (int r = 1; r <= n; r++)
        for (int i = 0; i <= n - r; i++)
            c[i * stride] = c[i * stride] + t * (c[(i + 1) * stride] - c[i * stride]);
}

/* In place, the part over [a, b] (0 <= a <= b <= 1). */
IRID_FN void irid_bz_segment(real *c, int n, int stride, real a, real b)
{
    if (b < IRID_R(1))
        irid_bz_keep_left(c, n, stride, b);
    if (a > IRID_R(0))
        irid_bz_keep_right(c, n, stride, b > IRID_R(0) ? a / b : IRID_R(0));
}

/* Restrict a degree nu x nv net to [a, b] in u (dir 0) or v (dir 1). */
IRID_FN void irid_bz_net_restrict(real *net, int nu, int nv, int dir, real a, real b)
{
    if (dir == 0) {
        for (int j = 0; j <= nv; j++)
            irid_bz_segment(net + j, nu, nv + 1, a, b);
    } else {
        for (int i = 0; i <= nu; i++)
            irid_bz_segment(net + i * (nv + 1), nv, 1, a, b);
    }
}

/* Split a net at the middle of u (dir 0) or v (dir 1): net keeps the first
 * half, right receives the second. */
IRID_FN void irid_bz_net_halve(real *net, real *right, int nu, int nv, int dir)
{
    int n = (nu + 1) * (nv + 1);
    for (int k = 0; k < n; k++)
        right[k] = net[k];
    irid_bz_net_restrict(net, nu, nv, dir, IRID_R(0), IRID_R(0.5));
    irid_bz_net_restrict(right, nu, nv, dir, IRID_R(0.5), IRID_R(1));
}

/* ---------------------------------------------------- derivative nets */
/* Forward differences of a degree nu x nv net along u (dir 0; the result
 * has degree (nu-1) x nv) or v (dir 1; degree nu x (nv-1)).  The derivative
 * net is this times the degree along dir: d/du sum c_ij B_i^nu B_j^nv =
 * nu sum (c_{i+1,j} - c_ij) B_i^{nu-1} B_j^nv. */
IRID_FN void irid_bz_net_diff(const real *net, int nu, int nv, int dir, real *out)
{
    if (dir == 0) {
        for (int i = 0; i < nu; i++)
            for (int j = 0; j <= nv; j++)
                out[i * (nv + 1) + j] = net[(i + 1) * (nv + 1) + j] - net[i * (nv + 1) + j];
    } else {
        for (int i = 0; i <= nu; i++)
            for (int j = 0; j < nv; j++)
                out[i * nv + j] = net[i * (nv + 1) + j + 1] - net[i * (nv + 1) + j];
    }
}

/* ------------------------------------------------------------- patches */
/* A patch loaded into private arrays, relative to a centre point. */
typedef struct irid_bz_patch {
    int du, dv;
    real x[IRID_BZ_NPTS], y[IRID_BZ_NPTS], z[IRID_BZ_NPTS];
} irid_bz_patch;

/* Load patch p of s, minus the point c (forming P - c once, in the
 * kernel's precision, keeps later sums free of the large common part). */
IRID_FN void irid_bz_load(const irid_patchset *s, int p, irid_v3 c, irid_bz_patch *out)
{
    int first = irid_patch_first(s, p);
    out->du = IRID_BZ_DU(s, p);
    out->dv = IRID_BZ_DV(s, p);
    int n = (out->du + 1) * (out->dv + 1);
    for (int k = 0; k < n; k++) {
        IRID_GLOBAL const float *q = s->ctrl + 3 * (first + k);
        out->x[k] = (real)q[0] - c.x;
        out->y[k] = (real)q[1] - c.y;
        out->z[k] = (real)q[2] - c.z;
    }
}

/* Centre of patch p's box. */
IRID_FN irid_v3 irid_bz_box_centre(const irid_patchset *s, int p)
{
    IRID_GLOBAL const float *b = s->pbox + IRID_BOX_FLOATS * p;
    return irid_v3_make(IRID_R(0.5) * ((real)b[0] + (real)b[3]), IRID_R(0.5) * ((real)b[1] + (real)b[4]),
                        IRID_R(0.5) * ((real)b[2] + (real)b[5]));
}

/* S and its first and second partial derivatives at one (u, v). */
typedef struct irid_bz_jet {
    irid_v3 s, su, sv, suu, suv, svv;
} irid_bz_jet;

/* Evaluate the jet of a patch: the rows are first contracted with the v
 * basis (value, first and second derivative), then with the u basis. */
IRID_FN irid_bz_jet irid_bz_eval(const irid_bz_patch *p, real u, real v)
{
    real bu[IRID_BZ_MAXDEG + 1], dbu[IRID_BZ_MAXDEG + 1], ddbu[IRID_BZ_MAXDEG + 1];
    real bv[IRID_BZ_MAXDEG + 1], dbv[IRID_BZ_MAXDEG + 1], ddbv[IRID_BZ_MAXDEG + 1];
    irid_bz_basis2(p->du, u, bu, dbu, ddbu);
    irid_bz_basis2(p->dv, v, bv, dbv, ddbv);
    irid_bz_jet j;
    irid_v3 zero = irid_v3_make(IRID_R(0), IRID_R(0), IRID_R(0));
    j.s = j.su = j.sv = j.suu = j.suv = j.svv = zero;
    for (int i = 0; i <= p->du; i++) {
        irid_v3 r0 = zero, r1 = zero, r2 = zero;
        for (int k = 0; k <= p->dv; k++) {
            int a = i * (p->dv + 1) + k;
            irid_v3 q = irid_v3_make(p->x[a], p->y[a], p->z[a]);
            r0 = irid_v3_add(r0, irid_v3_scale(q, bv[k]));
            r1 = irid_v3_add(r1, irid_v3_scale(q, dbv[k]));
            r2 = irid_v3_add(r2, irid_v3_scale(q, ddbv[k]));
        }
        j.s = irid_v3_add(j.s, irid_v3_scale(r0, bu[i]));
        j.su = irid_v3_add(j.su, irid_v3_scale(r0, dbu[i]));
        j.suu = irid_v3_add(j.suu, irid_v3_scale(r0, ddbu[i]));
        j.sv = irid_v3_add(j.sv, irid_v3_scale(r1, bu[i]));
        j.suv = irid_v3_add(j.suv, irid_v3_scale(r1, dbu[i]));
        j.svv = irid_v3_add(j.svv, irid_v3_scale(r2, bu[i]));
    }
    return j;
}

/* Unit normal S_u x S_v at (u, v).  Where the cross product vanishes
 * relative to |S_u||S_v| (a collapsed edge, coincident rows) the normal is
 * undefined: *undefined is set and the normal is taken a little way toward
 * the patch centre instead, which is the limit normal for a collapsed edge.
 * If that too is degenerate the result is zero. */
IRID_FN irid_v3 irid_bz_normal(const irid_bz_patch *p, real u, real v, int *undefined)
{
    irid_bz_jet j = irid_bz_eval(p, u, v);
    irid_v3 n = irid_v3_cross(j.su, j.sv);
    real ln = irid_v3_len(n);
    real ref = irid_v3_len(j.su) * irid_v3_len(j.sv);
    *undefined = 0;
    if (!(ln > IRID_R(1e-5) * ref) || !(ln > IRID_R(0))) {
        *undefined = 1;
        real step = IRID_R(1e-3);
        real u2 = u + step * (u < IRID_R(0.5) ? IRID_R(1) : IRID_R(-1));
        real v2 = v + step * (v < IRID_R(0.5) ? IRID_R(1) : IRID_R(-1));
        irid_bz_jet j2 = irid_bz_eval(p, u2, v2);
        n = irid_v3_cross(j2.su, j2.sv);
        ln = irid_v3_len(n);
        if (!(ln > IRID_R(0)))
            return irid_v3_make(IRID_R(0), IRID_R(0), IRID_R(0));
    }
    return irid_v3_scale(n, IRID_R(1) / ln);
}

#endif /* IRID_BEZIER_H */
