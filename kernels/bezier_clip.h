/* irid: bezier_clip.h -- the geometric core of Bezier clipping (Sederberg &
 * Nishita 1990): where can a Bezier function be zero, or below a level?
 *
 * A scalar Bezier function f(x) = sum f_i B_i^n(x) is the graph of a curve
 * with control points (i/n, f_i); by the convex-hull property the graph lies
 * in the hull of those points, so f can only reach a level where the hull
 * does.  For a tensor-product function f(u, v) clipped along one direction,
 * the points of column i (all coefficients with that index) project onto
 * the segment [lo_i, hi_i] at x = i/n, and the hull of those segments
 * bounds f over the whole patch.  Everything here is bounded: O(n^2) work
 * for n + 1 columns, no allocation, no recursion.
 *
 * The first half answers "which part of [0, 1] can survive?"; the second
 * (irid_clip_search) is the one search loop both solvers run: the point-
 * to-surface distance (bezier_distance.h: its face and its edges) and the
 * ray-patch intersection (bezier_intersect.h).
 */
#ifndef IRID_BEZIER_CLIP_H
#define IRID_BEZIER_CLIP_H

#include "bezier.h"

/* Absolute widening of every clip interval (in the unit parameter of the
 * current sub-region), so that rounding in the crossing points can never
 * clip away a root that sits exactly on an interval end. */
#ifndef IRID_CLIP_PAD
#define IRID_CLIP_PAD 1e-6
#endif

/* The part of [0, 1] where the lower convex hull of the points
 * (i/n, sign * y_i + offset), i = 0..n, is <= 0: its ends go to *a <= *b.
 * Returns 0 (and leaves *a, *b alone) when the hull is above 0 everywhere.
 * The set is an interval because the lower hull is convex.  Its left end is
 * the leftmost point at or below zero, or the leftmost crossing of zero by a
 * segment from a point above zero to one at or below it (the hull meets the
 * line y = 0 only on such segments); the right end likewise. */
IRID_FN int irid_clip_hull_below(const real *y, int n, real sign, real offset, real *a, real *b)
{
    int first = -1, last = -1;
    for (int i = 0; i <= n; i++) {
        if (sign * y[i] + offset <= IRID_R(0)) {
            if (first < 0)
                first = i;
            last = i;
        }
    }
    if (first < 0)
        return 0;
    real inv = IRID_R(1) / (real)n;
    real lo = (real)first * inv, hi = (real)last * inv;
    /* Points left of `first` are above zero: crossings toward the right. */
    for (int i = 0; i < first; i++) {
        real fi = sign * y[i] + offset;
        for (int j = first; j <= n; j++) {
            real fj = sign * y[j] + offset;
            if (fj <= IRID_R(0)) {
                real x = ((real)i + (real)(j - i) * (fi / (fi - fj))) * inv;
                lo = fmin(lo, x);
            }
        }
    }
    /* Points right of `last` are above zero: crossings toward the left. */
    for (int i = last + 1; i <= n; i++) {
        real fi = sign * y[i] + offset;
        for (int j = 0; j <= last; j++) {
            real fj = sign * y[j] + offset;
            if (fj <= IRID_R(0)) {
                real x = ((real)i - (real)(i - j) * (fi / (fi - fj))) * inv;
                hi = fmax(hi, x);
            }
        }
    }
    *a = lo;
    *b = hi;
    return 1;
}

/* The part of [0, 1] where the hull of the column segments
 * (i/n, [lo_i, hi_i]) meets the band level_lo <= f <= level_hi: the lower
 * hull must be <= level_hi and the upper hull >= level_lo.  Returns 0 when
 * the band cannot be reached.  *a, *b are intersected with the result
 * (start them at 0 and 1). */
IRID_FN int irid_clip_band(const real *lo, const real *hi, int n, real level_lo, real level_hi,
                           real *a, real *b)
{
    real a1, b1, a2, b2;
    if (!irid_clip_hull_below(lo, n, IRID_R(1), -level_hi, &a1, &b1))
        return 0;
    if (!irid_clip_hull_below(hi, n, IRID_R(-1), level_lo, &a2, &b2))
        return 0;
    real na = fmax(*a, fmax(a1, a2)) - IRID_R(IRID_CLIP_PAD);
    real nb = fmin(*b, fmin(b1, b2)) + IRID_R(IRID_CLIP_PAD);
    if (na > nb)
        return 0;
    *a = fmax(na, IRID_R(0));
    *b = fmin(nb, IRID_R(1));
    return 1;
}

/* As irid_clip_band, for a band open above: the lower hull <= level. */
IRID_FN int irid_clip_below(const real *lo, int n, real level, real *a, real *b)
{
    real a1, b1;
    if (!irid_clip_hull_below(lo, n, IRID_R(1), -level, &a1, &b1))
        return 0;
    real na = fmax(*a, a1) - IRID_R(IRID_CLIP_PAD);
    real nb = fmin(*b, b1) + IRID_R(IRID_CLIP_PAD);
    if (na > nb)
        return 0;
    *a = fmax(na, IRID_R(0));
    *b = fmin(nb, IRID_R(1));
    return 1;
}

/* Column extremes of a degree nu x nv net along dir (0: columns are the
 * rows i, reduced over j; 1: columns are j, reduced over i).  Writes the
 * degree along dir + 1 values to lo and hi. */
IRID_FN void irid_clip_columns(const real *net, int nu, int nv, int dir, real *lo, real *hi)
{
    if (dir == 0) {
        for (int i = 0; i <= nu; i++) {
            real mn = net[i * (nv + 1)], mx = mn;
            for (int j = 1; j <= nv; j++) {
                real x = net[i * (nv + 1) + j];
                mn = fmin(mn, x);
                mx = fmax(mx, x);
            }
            lo[i] = mn;
            hi[i] = mx;
        }
    } else {
        for (int j = 0; j <= nv; j++) {
            real mn = net[j], mx = mn;
            for (int i = 1; i <= nu; i++) {
                real x = net[i * (nv + 1) + j];
                mn = fmin(mn, x);
                mx = fmax(mx, x);
            }
            lo[j] = mn;
            hi[j] = mx;
        }
    }
}

/* Minimum and maximum of n coefficients. */
IRID_FN void irid_clip_minmax(const real *c, int n, real *mn, real *mx)
{
    real a = c[0], b = c[0];
    for (int k = 1; k < n; k++) {
        a = fmin(a, c[k]);
        b = fmax(b, c[k]);
    }
    *mn = a;
    *mx = b;
}

/* ------------------------------------------------------------ the search
 * Bezier clipping as an iterator over sub-regions of [0, 1]^2, with an
 * explicit stack and no function pointers (as bvh.h's traversal): the
 * caller holds the per-query test and the iterator the bookkeeping.
 *
 *   irid_clip_begin(&s, ...);  fill s.cur.net (and s.cur.aux);
 *   for (;;) {
 *       test s.cur: pruned, or small enough to be a candidate -> done;
 *       else clip it along s.dir to [a, b] of its unit parameter:
 *            nothing left -> done;
 *            else if (irid_clip_keep(&s, a, b))
 *                the centre (s.pu, s.pv) of a half the stack could not
 *                hold is a candidate;
 *       if (done && !irid_clip_next(&s)) break;
 *   }
 *
 * irid_clip_keep restricts the net and the region to [a, b], and when the
 * clips stall (they removed less than 20% of the region `stall_limit`
 * times in a row) halves the region across its wider side: one half stays
 * current, the other goes on the stack.  With a key component the half
 * whose key net has the smaller minimum (the lower bound of the caller's
 * objective) stays; without one (key < 0) the first half does.  In two
 * dimensions the clip direction alternates u, v, u, ... and starts again
 * at u for every region taken off the stack.
 *
 * The net is ncomp nets of degree nu x nv one after another (a ray's three
 * coordinates, or one squared-distance net); aux carries IRID_CLIP_AUX
 * values of the caller's own with each region (e.g. the frame its net was
 * formed in) and is copied with it when it is halved. */
#ifndef IRID_BZ_STACK /* pending sub-regions of one search */
#define IRID_BZ_STACK 8
#endif
#define IRID_CLIP_NET (IRID_BZ_HN > 3 * IRID_BZ_NPTS ? IRID_BZ_HN : 3 * IRID_BZ_NPTS)
#define IRID_CLIP_AUX 4

typedef struct irid_clip_region {
    real u0, u1, v0, v1;
    real aux[IRID_CLIP_AUX];
    real net[IRID_CLIP_NET];
} irid_clip_region;

typedef struct irid_clip_search {
    irid_clip_region cur;
    /* one slot more than the stack holds: a half that does not fit is
     * formed there and handed back as a candidate */
    irid_clip_region stack[IRID_BZ_STACK + 1];
    int top;
    int nu, nv, ncomp, len; /* len = ncomp (nu + 1) (nv + 1) */
    int key;                /* component that orders the halves, or -1 */
    int dims, stall_limit;
    int dir, stall;
    real pu, pv; /* the centre of a half the stack could not hold */
} irid_clip_search;

/* A search over the whole of [0, 1]^2 (dims 2) or [0, 1] in u (dims 1, a
 * curve: nv = 0, halved on every stalled clip).  The caller fills s->cur.net
 * and s->cur.aux next. */
IRID_FN void irid_clip_begin(irid_clip_search *s, int nu, int nv, int ncomp, int key, int dims)
{
    s->cur.u0 = s->cur.v0 = IRID_R(0);
    s->cur.u1 = s->cur.v1 = IRID_R(1);
    s->top = 0;
    s->nu = nu;
    s->nv = nv;
    s->ncomp = ncomp;
    s->len = ncomp * (nu + 1) * (nv + 1);
    s->key = key;
    s->dims = dims;
    s->stall_limit = dims == 2 ? 2 : 1;
    s->dir = 0;
    s->stall = 0;
    s->pu = s->pv = IRID_R(0);
}

/* The caller replaced the current net (formed it afresh): clip from u. */
IRID_FN void irid_clip_restart(irid_clip_search *s)
{
    s->dir = 0;
    s->stall = 0;
}

IRID_FN void irid_clip_copy(irid_clip_region *to, const irid_clip_region *from, int len)
{
    to->u0 = from->u0;
    to->u1 = from->u1;
    to->v0 = from->v0;
    to->v1 = from->v1;
    for (int k = 0; k < IRID_CLIP_AUX; k++)
        to->aux[k] = from->aux[k];
    for (int k = 0; k < len; k++)
        to->net[k] = from->net[k];
}

IRID_FN void irid_clip_restrict(irid_clip_search *s, real *net, int dir, real a, real b)
{
    const int np = (s->nu + 1) * (s->nv + 1);
    for (int k = 0; k < s->ncomp; k++)
        irid_bz_net_restrict(net + k * np, s->nu, s->nv, dir, a, b);
}

/* Halve the current region across sd; returns 1 when the half that leaves
 * it did not fit on the stack (its centre is then in s->pu, s->pv). */
IRID_FN int irid_clip_halve(irid_clip_search *s, int sd)
{
    irid_clip_region *cur = &s->cur, *o = &s->stack[s->top];
    irid_clip_copy(o, cur, s->len);
    irid_clip_restrict(s, cur->net, sd, IRID_R(0), IRID_R(0.5));
    irid_clip_restrict(s, o->net, sd, IRID_R(0.5), IRID_R(1));
    int keep_first = 1;
    if (s->key >= 0) {
        const int np = (s->nu + 1) * (s->nv + 1);
        real m0, m1, x0, x1;
        irid_clip_minmax(cur->net + s->key * np, np, &m0, &x0);
        irid_clip_minmax(o->net + s->key * np, np, &m1, &x1);
        keep_first = m0 <= m1;
    }
    if (sd == 0) {
        real um = IRID_R(0.5) * (cur->u0 + cur->u1);
        cur->u1 = um;
        o->u0 = um;
    } else {
        real vm = IRID_R(0.5) * (cur->v0 + cur->v1);
        cur->v1 = vm;
        o->v0 = vm;
    }
    if (!keep_first) {
        real t;
        t = cur->u0; cur->u0 = o->u0; o->u0 = t;
        t = cur->u1; cur->u1 = o->u1; o->u1 = t;
        t = cur->v0; cur->v0 = o->v0; o->v0 = t;
        t = cur->v1; cur->v1 = o->v1; o->v1 = t;
        for (int k = 0; k < s->len; k++) {
            t = cur->net[k];
            cur->net[k] = o->net[k];
            o->net[k] = t;
        }
    }
    if (s->top < IRID_BZ_STACK) {
        s->top++;
        return 0;
    }
    s->pu = IRID_R(0.5) * (o->u0 + o->u1);
    s->pv = IRID_R(0.5) * (o->v0 + o->v1);
    return 1;
}

/* The caller's clip along s->dir kept [a, b] (0 <= a <= b <= 1) of the
 * current region: restrict it, halve it when the clips stall, and turn to
 * the other direction.  Returns 1 when the centre (s->pu, s->pv) of a half
 * the stack could not hold is to be taken as a candidate. */
IRID_FN int irid_clip_keep(irid_clip_search *s, real a, real b)
{
    irid_clip_region *cur = &s->cur;
    const int dir = s->dir;
    int spill = 0;
    if (a > IRID_R(0) || b < IRID_R(1)) {
        irid_clip_restrict(s, cur->net, dir, a, b);
        if (dir == 0) {
            real w = cur->u1 - cur->u0;
            cur->u1 = cur->u0 + b * w;
            cur->u0 = cur->u0 + a * w;
        } else {
            real w = cur->v1 - cur->v0;
            cur->v1 = cur->v0 + b * w;
            cur->v0 = cur->v0 + a * w;
        }
    }
    s->stall = b - a > IRID_R(0.8) ? s->stall + 1 : 0;
    if (s->stall >= s->stall_limit) {
        int sd = s->dims == 2 && cur->u1 - cur->u0 < cur->v1 - cur->v0 ? 1 : 0;
        spill = irid_clip_halve(s, sd);
        s->stall = 0;
    }
    if (s->dims == 2)
        s->dir ^= 1;
    return spill;
}

/* The current region is done: take the next one off the stack (clipping
 * from u).  Returns 0 when none is left. */
IRID_FN int irid_clip_next(irid_clip_search *s)
{
    if (s->top == 0)
        return 0;
    s->top--;
    irid_clip_copy(&s->cur, &s->stack[s->top], s->len);
    s->dir = 0;
    s->stall = 0;
    return 1;
}

#endif /* IRID_BEZIER_CLIP_H */
