/* irid: bvh.h -- traversal of the flattened BVH (layout in patch_layout.h)
 * with a small fixed stack, as iterators: a query asks for the next patch
 * worth testing, tests it, tightens its bound and asks again.  That keeps
 * the per-patch work (distance, intersection, a renderer's own test) out of
 * the traversal and needs no function pointers.
 *
 *   point queries   nodes come nearest box first; a node whose box is
 *                   farther than the caller's current best distance is
 *                   skipped, when it is reached and again when it is popped;
 *   ray queries     nodes come in order of entry t; a node entered beyond
 *                   the caller's current nearest hit, or left before t_min,
 *                   is skipped.
 * The host never builds a tree deeper than IRID_BVH_MAX_DEPTH, and each
 * level pushes at most one sibling, so IRID_BVH_STACK entries suffice.
 * Node boxes may be inflated by a margin (host/bvh.h); that only weakens
 * the pruning, never the result.
 */
#ifndef IRID_BVH_H
#define IRID_BVH_H

#include "bezier.h"

/* min and max for the box tests below, whose operands are never NaN (boxes
 * are finite, checked where the host builds them, and irid_safe_recip keeps
 * 0 * inf out): a plain comparison, which a CPU does in one instruction,
 * where fmin and fmax must also order NaNs (on PoCL's CPU device two more
 * per call).  The box tests run at every node of every traversal. */
IRID_FN real irid_minr(real a, real b) { return a < b ? a : b; }
IRID_FN real irid_maxr(real a, real b) { return a > b ? a : b; }

/* Squared distance from (x, y, z) to a box (0 inside). */
IRID_FN real irid_box_dist2(IRID_GLOBAL const float *b, irid_v3 q)
{
    real dx = irid_maxr(irid_maxr((real)b[0] - q.x, q.x - (real)b[3]), IRID_R(0));
    real dy = irid_maxr(irid_maxr((real)b[1] - q.y, q.y - (real)b[4]), IRID_R(0));
    real dz = irid_maxr(irid_maxr((real)b[2] - q.z, q.z - (real)b[5]), IRID_R(0));
    return dx * dx + dy * dy + dz * dz;
}

/* A ray prepared for slab tests: origin and reciprocal direction, with
 * zero components replaced by a tiny one of the same sign so that no
 * 0 * inf appears. */
typedef struct irid_ray {
    irid_v3 o, d, inv;
} irid_ray;

IRID_FN real irid_safe_recip(real x)
{
    real tiny = IRID_R(1e-30);
    return IRID_R(1) / (fabs(x) > tiny ? x : (x < IRID_R(0) ? -tiny : tiny));
}

IRID_FN irid_ray irid_ray_make(irid_v3 o, irid_v3 d)
{
    irid_ray r;
    r.o = o;
    r.d = d;
    r.inv = irid_v3_make(irid_safe_recip(d.x), irid_safe_recip(d.y), irid_safe_recip(d.z));
    return r;
}

/* Slab test: the ray's parameter interval inside the box, clipped to
 * [tmin, tmax].  Returns 1 with the entry t in *tenter and the exit in
 * *texit when it is not empty. */
IRID_FN int irid_box_ray_span(IRID_GLOBAL const float *b, const irid_ray *r, real tmin, real tmax,
                              real *tenter, real *texit)
{
    real t0x = ((real)b[0] - r->o.x) * r->inv.x, t1x = ((real)b[3] - r->o.x) * r->inv.x;
    real t0y = ((real)b[1] - r->o.y) * r->inv.y, t1y = ((real)b[4] - r->o.y) * r->inv.y;
    real t0z = ((real)b[2] - r->o.z) * r->inv.z, t1z = ((real)b[5] - r->o.z) * r->inv.z;
    real tn = irid_maxr(irid_maxr(irid_minr(t0x, t1x), irid_minr(t0y, t1y)), irid_maxr(irid_minr(t0z, t1z), tmin));
    real tf = irid_minr(irid_minr(irid_maxr(t0x, t1x), irid_maxr(t0y, t1y)), irid_minr(irid_maxr(t0z, t1z), tmax));
    /* A little slack for rounding in the products: a ray that grazes a face
     * of a flat box (a planar patch has a box of zero thickness) must pass. */
    real slack = IRID_R(1e-6) * fmax(fabs(tn), fabs(tf)) + IRID_R(1e-30);
    *tenter = tn;
    *texit = fmax(tf + slack, tn);
    return tn <= tf + slack;
}

/* The same with the entry t only. */
IRID_FN int irid_box_ray(IRID_GLOBAL const float *b, const irid_ray *r, real tmin, real tmax,
                         real *tenter)
{
    real texit;
    return irid_box_ray_span(b, r, tmin, tmax, tenter, &texit);
}

typedef struct irid_bvh_iter {
    int node[IRID_BVH_STACK];
    real key[IRID_BVH_STACK]; /* squared box distance or entry t when pushed */
    int top;
    int slot, end; /* patches of the current leaf still to hand out */
} irid_bvh_iter;

IRID_FN void irid_bvh_iter_push(irid_bvh_iter *it, int node, real key)
{
    if (it->top < IRID_BVH_STACK) {
        it->node[it->top] = node;
        it->key[it->top] = key;
        it->top++;
    }
}

/* ------------------------------------------------------- point queries */
IRID_FN void irid_bvh_point_begin(irid_bvh_iter *it, const irid_bvh *b, irid_v3 q)
{
    it->top = 0;
    it->slot = it->end = 0;
    if (b->nodes > 0)
        irid_bvh_iter_push(it, 0, irid_box_dist2(b->box, q));
}

/* The next patch whose leaf box is within sqrt(best2) of q, or -1 when
 * there is none left. */
IRID_FN int irid_bvh_point_next(irid_bvh_iter *it, const irid_bvh *b, irid_v3 q, real best2)
{
    for (;;) {
        if (it->slot < it->end)
            return b->prim[it->slot++];
        int node = -1;
        while (it->top > 0) {
            it->top--;
            if (it->key[it->top] <= best2) {
                node = it->node[it->top];
                break;
            }
        }
        if (node < 0)
            return -1;
        /* Descend toward the nearer child, pushing the farther one. */
        for (;;) {
            int first = b->link[IRID_BVH_LINK_INTS * node];
            int count = b->link[IRID_BVH_LINK_INTS * node + 1];
            if (count > 0) {
                it->slot = first;
                it->end = first + count;
                break;
            }
            real k0 = irid_box_dist2(b->box + IRID_BOX_FLOATS * first, q);
            real k1 = irid_box_dist2(b->box + IRID_BOX_FLOATS * (first + 1), q);
            int nc = k0 <= k1 ? first : first + 1;
            real kn = fmin(k0, k1), kf = fmax(k0, k1);
            if (kf <= best2)
                irid_bvh_iter_push(it, nc == first ? first + 1 : first, kf);
            if (kn > best2)
                break;
            node = nc;
        }
    }
}

/* --------------------------------------------------------- ray queries */
IRID_FN void irid_bvh_ray_begin(irid_bvh_iter *it, const irid_bvh *b, const irid_ray *r, real tmin,
                                real tmax)
{
    it->top = 0;
    it->slot = it->end = 0;
    real te;
    if (b->nodes > 0 && irid_box_ray(b->box, r, tmin, tmax, &te))
        irid_bvh_iter_push(it, 0, te);
}

/* The next patch whose leaf box the ray enters within [tmin, tbest], or -1. */
IRID_FN int irid_bvh_ray_next(irid_bvh_iter *it, const irid_bvh *b, const irid_ray *r, real tmin,
                              real tbest)
{
    for (;;) {
        if (it->slot < it->end)
            return b->prim[it->slot++];
        int node = -1;
        while (it->top > 0) {
            it->top--;
            if (it->key[it->top] <= tbest) {
                node = it->node[it->top];
                break;
            }
        }
        if (node < 0)
            return -1;
        for (;;) {
            int first = b->link[IRID_BVH_LINK_INTS * node];
            int count = b->link[IRID_BVH_LINK_INTS * node + 1];
            if (count > 0) {
                it->slot = first;
                it->end = first + count;
                break;
            }
            real t0, t1;
            int h0 = irid_box_ray(b->box + IRID_BOX_FLOATS * first, r, tmin, tbest, &t0);
            int h1 = irid_box_ray(b->box + IRID_BOX_FLOATS * (first + 1), r, tmin, tbest, &t1);
            if (h0 && h1) {
                int nc = t0 <= t1 ? first : first + 1;
                irid_bvh_iter_push(it, nc == first ? first + 1 : first, fmax(t0, t1));
                node = nc;
            } else if (h0) {
                node = first;
            } else if (h1) {
                node = first + 1;
            } else {
                break;
            }
        }
    }
}

/* ------------------------------------------------ a ray's leaf spans */
/* The union of the leaf boxes' intervals along a ray within [tmin, tmax],
 * as at most IRID_BVH_SPANS disjoint spans in increasing t: one traversal
 * of every node the ray meets, after which "where does the ray next enter
 * a leaf box" is a scan of a few spans (irid_bvh_spans_enter).  A ray marcher
 * asks that at nearly every step it takes outside the shells; from the root
 * each time, that was most of its box tests.  When a further span would not
 * fit, the new interval joins its nearest neighbour over the gap between
 * them: the spans then cover more than the boxes, which costs a marcher
 * steps, never a box. */
#ifndef IRID_BVH_SPANS
#define IRID_BVH_SPANS 8
#endif

typedef struct irid_bvh_spans {
    real t0[IRID_BVH_SPANS], t1[IRID_BVH_SPANS];
    int piece[IRID_BVH_SPANS]; /* the primitive whose interval starts the span (-1: none given) */
    int n;
    int widened; /* 1: a span was widened over a gap (the spans cover more than the boxes) */
} irid_bvh_spans;

/* Add [a, b], the interval of primitive q (-1: none), to the spans.  Each
 * span keeps the primitive whose interval begins it, a seed for whatever
 * the ray meets first there. */
IRID_FN void irid_bvh_spans_add_prim(irid_bvh_spans *sp, real a, real b, int q)
{
    int i = 0;
    while (i < sp->n && sp->t1[i] < a)
        i++;
    if (i < sp->n && sp->t0[i] <= b) { /* overlaps span i: join it and any it reaches */
        if (a < sp->t0[i]) {
            sp->t0[i] = a;
            sp->piece[i] = q;
        }
        sp->t1[i] = fmax(sp->t1[i], b);
        int j = i + 1;
        while (j < sp->n && sp->t0[j] <= sp->t1[i]) {
            sp->t1[i] = fmax(sp->t1[i], sp->t1[j]);
            j++;
        }
        int k = i + 1;
        for (int m = j; m < sp->n; m++, k++) {
            sp->t0[k] = sp->t0[m];
            sp->t1[k] = sp->t1[m];
            sp->piece[k] = sp->piece[m];
        }
        sp->n = k;
        return;
    }
    if (sp->n == IRID_BVH_SPANS) { /* full: widen the nearer neighbour over the gap */
        real gl = i > 0 ? a - sp->t1[i - 1] : IRID_R(3.0e38);
        real gr = i < sp->n ? sp->t0[i] - b : IRID_R(3.0e38);
        if (gl <= gr) {
            sp->t1[i - 1] = b;
        } else {
            sp->t0[i] = a;
            sp->piece[i] = q;
        }
        sp->widened = 1;
        return;
    }
    for (int m = sp->n; m > i; m--) {
        sp->t0[m] = sp->t0[m - 1];
        sp->t1[m] = sp->t1[m - 1];
        sp->piece[m] = sp->piece[m - 1];
    }
    sp->t0[i] = a;
    sp->t1[i] = b;
    sp->piece[i] = q;
    sp->n++;
}

IRID_FN void irid_bvh_spans_add(irid_bvh_spans *sp, real a, real b) { irid_bvh_spans_add_prim(sp, a, b, -1); }

/* The leaves whose boxes a ray meets within [tmin, tmax], depth first, as
 * an iterator: irid_bvh_leaves_next returns the next such leaf node with
 * the ray's interval in its box, or -1. */
typedef struct irid_bvh_leaf_iter {
    int stack[IRID_BVH_STACK];
    int top, node;
} irid_bvh_leaf_iter;

IRID_FN void irid_bvh_leaves_begin(irid_bvh_leaf_iter *it, const irid_bvh *b)
{
    it->top = 0;
    it->node = b->nodes > 0 ? 0 : -1;
}

IRID_FN int irid_bvh_leaves_next(irid_bvh_leaf_iter *it, const irid_bvh *b, const irid_ray *r, real tmin,
                                 real tmax, real *tenter, real *texit)
{
    while (it->node >= 0) {
        int node = it->node;
        real a, c;
        int hit = irid_box_ray_span(b->box + IRID_BOX_FLOATS * node, r, tmin, tmax, &a, &c);
        int first = b->link[IRID_BVH_LINK_INTS * node];
        int count = b->link[IRID_BVH_LINK_INTS * node + 1];
        if (hit && count == 0 && it->top < IRID_BVH_STACK) { /* one sibling per level: never full */
            it->stack[it->top++] = first + 1;
            it->node = first;
            continue;
        }
        it->node = it->top > 0 ? it->stack[--it->top] : -1;
        if (hit && count > 0) {
            *tenter = a;
            *texit = c;
            return node;
        }
    }
    return -1;
}

IRID_FN void irid_bvh_spans_make(irid_bvh_spans *sp, const irid_bvh *b, const irid_ray *r, real tmin, real tmax)
{
    sp->n = 0;
    sp->widened = 0;
    irid_bvh_leaf_iter it;
    irid_bvh_leaves_begin(&it, b);
    real a, c;
    while (irid_bvh_leaves_next(&it, b, r, tmin, tmax, &a, &c) >= 0)
        irid_bvh_spans_add(sp, a, c);
}

/* The primitive that begins the span holding t (-1: none, or t in no span). */
IRID_FN int irid_bvh_spans_prim(const irid_bvh_spans *sp, real t)
{
    for (int i = 0; i < sp->n; i++)
        if (sp->t1[i] >= t)
            return sp->t0[i] <= t ? sp->piece[i] : -1;
    return -1;
}

/* Where the ray next enters a leaf box, from the spans: the smallest
 * t >= tmin inside one, 0 when none starts before tmax. */
IRID_FN int irid_bvh_spans_enter(const irid_bvh_spans *sp, real tmin, real tmax, real *tenter)
{
    for (int i = 0; i < sp->n; i++)
        if (sp->t1[i] >= tmin) {
            real t = fmax(sp->t0[i], tmin);
            *tenter = t;
            return t <= tmax;
        }
    return 0;
}

#endif /* IRID_BVH_H */
