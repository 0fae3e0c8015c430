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
 * The solvers (bezier_distance.h, bezier_intersect.h) keep their own
 * explicit stacks of sub-regions; this file only answers "which part of
 * [0, 1] can survive?".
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

#endif /* IRID_BEZIER_CLIP_H */
