/* irid: bezier_intersect.h -- the nearest intersection of a ray with a set
 * of Bezier patches by Bezier clipping (Nishita, Sederberg & Kakimoto 1990,
 * "Ray tracing trimmed rational surface patches", SIGGRAPH '90), as plain
 * functions over the global buffers.
 *
 * The ray o + t d is the intersection of two planes through it.  In an
 * orthonormal frame (e1, e2, d/|d|) a control point P has coordinates
 * a = e1.(P - o), b = e2.(P - o), c = (d/|d|).(P - o): the patch meets the
 * ray where a(u, v) = b(u, v) = 0, at t = c / |d|.  A sub-region keeps its
 * (a, b, c) net.  To clip u, the control points are measured from the line
 * through the origin of the (a, b) plane along the net's mean v direction
 * (so that the distance varies mostly with u): that distance is a scalar
 * Bezier function, and the hull of its columns must reach zero; the hull of
 * c must also reach [t_min, t_best] (t_best: the nearest hit so far).  v is
 * clipped the same way with the line along the mean u direction.  A clip
 * that removes less than 20% twice in a row halves the region (the half
 * whose c starts nearer first).  A region smaller than IRID_BZ_RAY_TOL_UV
 * becomes a candidate: Newton on (a, b) = 0 from its centre, accepted when
 * the ray passes within IRID_BZ_RAY_EPS of the patch size (or the rounding
 * of the frame) of S(u, v), with (u, v) in [0, 1]^2.
 * Bounded work: IRID_BZ_RAY_MAX_STEPS clips per patch, IRID_BZ_STACK
 * pending regions.
 *
 * Where the caller knows that the ray's line meets a patch at most once
 * (its chord cone, host/geom/patch_pieces.h irid_pieces_chord_cone: no
 * chord of the patch is parallel to the ray), the first region clipped to
 * IRID_BZ_RAY_EARLY_UV or less in both parameters gets a Newton candidate at
 * once; an accepted one is the patch's only hit, and the search stops there
 * (the clipping down to IRID_BZ_RAY_TOL_UV goes on where it is not).
 */
#ifndef IRID_BEZIER_INTERSECT_H
#define IRID_BEZIER_INTERSECT_H

#include "bezier.h"
#include "bezier_clip.h"
#include "bvh.h"

#ifndef IRID_BZ_RAY_TOL_UV
#define IRID_BZ_RAY_TOL_UV 1e-3
#endif
#ifndef IRID_BZ_RAY_NEWTON
#define IRID_BZ_RAY_NEWTON 5
#endif
#ifndef IRID_BZ_RAY_EPS
#define IRID_BZ_RAY_EPS 1e-6
#endif
#ifndef IRID_BZ_RAY_MAX_STEPS
#define IRID_BZ_RAY_MAX_STEPS 96
#endif
#define IRID_BZ_RAY_SLACK_ULPS 64
#ifndef IRID_BZ_RAY_EARLY_UV
#define IRID_BZ_RAY_EARLY_UV 0.25
#endif

typedef struct irid_bz_hit {
    real t; /* -1 on a miss */
    real u, v;
    irid_v3 normal; /* unit S_u x S_v, as oriented by the patch */
    int patch;      /* -1 on a miss */
    int normal_undefined;
} irid_bz_hit;

/* h as one ray's slots of the output buffers (patch_layout.h:
 * IRID_RAY_OUT_FLOATS at f, IRID_RAY_OUT_INTS at o). */
IRID_FN void irid_bz_hit_store(const irid_bz_hit *h, IRID_GLOBAL float *f, IRID_GLOBAL int *o)
{
    f[0] = (float)h->t;
    f[1] = (float)h->u;
    f[2] = (float)h->v;
    irid_v3_store(f + 3, h->normal);
    o[0] = h->patch;
    o[1] = h->normal_undefined;
}

typedef struct irid_bz_rctx {
    irid_bz_patch p; /* the whole patch in ray coordinates: x = a, y = b, z = c */
    real tlo, thi;   /* the c range a hit must fall in */
    real sigma;      /* rounding of the ray coordinates */
    real eps_hit;    /* residual below which a Newton solution is a hit */
    real bc, bu, bv;
    int found;
    int unique; /* the line meets the patch at most once: try Newton early */
} irid_bz_rctx;

/* Newton on (a, b) = 0 from (u, v); records the hit if it is one. */
IRID_FN void irid_bz_ray_candidate(irid_bz_rctx *c, real u, real v)
{
    irid_bz_jet j = irid_bz_eval(&c->p, u, v);
    for (int it = 0; it < IRID_BZ_RAY_NEWTON; it++) {
        real f0 = j.s.x, f1 = j.s.y;
        real j00 = j.su.x, j01 = j.sv.x, j10 = j.su.y, j11 = j.sv.y;
        real det = j00 * j11 - j01 * j10;
        real nrm = j00 * j00 + j01 * j01 + j10 * j10 + j11 * j11;
        real du, dv;
        if (fabs(det) > IRID_R(1e-6) * nrm) {
            du = -(j11 * f0 - j01 * f1) / det;
            dv = -(j00 * f1 - j10 * f0) / det;
        } else {
            /* Near a silhouette or a collapsed edge: damped least squares. */
            real a00 = j00 * j00 + j10 * j10, a01 = j00 * j01 + j10 * j11, a11 = j01 * j01 + j11 * j11;
            real lam = IRID_R(1e-3) * (a00 + a11) + IRID_R(1e-30);
            a00 += lam;
            a11 += lam;
            real r0 = -(j00 * f0 + j10 * f1), r1 = -(j01 * f0 + j11 * f1);
            real d2 = a00 * a11 - a01 * a01;
            du = (a11 * r0 - a01 * r1) / d2;
            dv = (a00 * r1 - a01 * r0) / d2;
        }
        real un = irid_clamp01(u + du), vn = irid_clamp01(v + dv);
        if (un == u && vn == v)
            break;
        u = un;
        v = vn;
        j = irid_bz_eval(&c->p, u, v);
    }
    real res = sqrt(j.s.x * j.s.x + j.s.y * j.s.y);
    if (res <= c->eps_hit && j.s.z > c->tlo && j.s.z < c->thi) {
        c->thi = j.s.z;
        c->bc = j.s.z;
        c->bu = u;
        c->bv = v;
        c->found = 1;
    }
}

/* The kept interval of a clip along dir of the sub-region whose ray
 * coordinates are the nets x, y, z (of the patch's degrees); 0 when it
 * cannot hold a hit in [tlo, thi]. */
IRID_FN int irid_bz_ray_clip(const irid_bz_rctx *c, const real *x, const real *y, const real *z, int dir,
                             real *a, real *b)
{
    const int du = c->p.du, dv = c->p.dv, np = (du + 1) * (dv + 1);
    const int k00 = 0, k01 = dv, k10 = du * (dv + 1), k11 = du * (dv + 1) + dv;
    real vx = (x[k01] - x[k00]) + (x[k11] - x[k10]);
    real vy = (y[k01] - y[k00]) + (y[k11] - y[k10]);
    real ux = (x[k10] - x[k00]) + (x[k11] - x[k01]);
    real uy = (y[k10] - y[k00]) + (y[k11] - y[k01]);
    /* The line runs along v to clip u, along u to clip v; if that direction
     * has collapsed, perpendicular to the other one. */
    real lx = dir == 0 ? vx : ux, ly = dir == 0 ? vy : uy;
    real ll = sqrt(lx * lx + ly * ly);
    if (!(ll > c->sigma)) {
        lx = dir == 0 ? -uy : -vy;
        ly = dir == 0 ? ux : vx;
        ll = sqrt(lx * lx + ly * ly);
        if (!(ll > c->sigma)) {
            lx = IRID_R(1);
            ly = IRID_R(0);
            ll = IRID_R(1);
        }
    }
    lx /= ll;
    ly /= ll;
    real f[IRID_BZ_NPTS], lo[IRID_BZ_MAXDEG + 1], hi[IRID_BZ_MAXDEG + 1];
    for (int k = 0; k < np; k++)
        f[k] = lx * y[k] - ly * x[k];
    *a = IRID_R(0);
    *b = IRID_R(1);
    const int deg = dir == 0 ? du : dv;
    irid_clip_columns(f, du, dv, dir, lo, hi);
    if (!irid_clip_band(lo, hi, deg, -c->sigma, c->sigma, a, b))
        return 0;
    irid_clip_columns(z, du, dv, dir, lo, hi);
    return irid_clip_band(lo, hi, deg, c->tlo - c->sigma, c->thi + c->sigma, a, b);
}

/* All hits of the prepared patch with c in (tlo, thi); keeps the nearest.
 * The search (bezier_clip.h) carries the three nets a, b, c of each
 * sub-region one after another and halves toward the smaller c first. */
IRID_FN void irid_bz_ray_search(irid_bz_rctx *c)
{
    const int np = (c->p.du + 1) * (c->p.dv + 1);
    const real tol = IRID_R(IRID_BZ_RAY_TOL_UV);
    irid_clip_search s;
    irid_clip_begin(&s, c->p.du, c->p.dv, 3, 2, 2);
    for (int k = 0; k < np; k++) {
        s.cur.net[k] = c->p.x[k];
        s.cur.net[np + k] = c->p.y[k];
        s.cur.net[2 * np + k] = c->p.z[k];
    }
    int steps = 0, early = c->unique;
    for (;;) {
        const irid_clip_region *r = &s.cur;
        const real *x = r->net, *y = r->net + np, *z = r->net + 2 * np;
        int done = 0;
        real amin, amax, bmin, bmax, cmin, cmax;
        irid_clip_minmax(x, np, &amin, &amax);
        irid_clip_minmax(y, np, &bmin, &bmax);
        irid_clip_minmax(z, np, &cmin, &cmax);
        if (amin > c->sigma || amax < -c->sigma || bmin > c->sigma || bmax < -c->sigma ||
            cmax < c->tlo - c->sigma || cmin > c->thi + c->sigma) {
            done = 1;
        } else if (steps >= IRID_BZ_RAY_MAX_STEPS || (r->u1 - r->u0 <= tol && r->v1 - r->v0 <= tol)) {
            irid_bz_ray_candidate(c, IRID_R(0.5) * (r->u0 + r->u1), IRID_R(0.5) * (r->v0 + r->v1));
            done = 1;
        } else if (early && r->u1 - r->u0 <= IRID_R(IRID_BZ_RAY_EARLY_UV) &&
                   r->v1 - r->v0 <= IRID_R(IRID_BZ_RAY_EARLY_UV)) {
            /* at most one hit on the line: a converged Newton from here is it */
            early = 0;
            irid_bz_ray_candidate(c, IRID_R(0.5) * (r->u0 + r->u1), IRID_R(0.5) * (r->v0 + r->v1));
            if (c->found)
                break;
        } else {
            steps++;
            real a, b;
            if (!irid_bz_ray_clip(c, x, y, z, s.dir, &a, &b))
                done = 1;
            else if (irid_clip_keep(&s, a, b))
                irid_bz_ray_candidate(c, s.pu, s.pv);
        }
        if (done && !irid_clip_next(&s))
            break;
    }
}

/* A ray frame: unit direction and two unit vectors across it. */
typedef struct irid_bz_frame {
    irid_v3 e1, e2, dn;
    real len; /* |d| */
} irid_bz_frame;

IRID_FN irid_bz_frame irid_bz_frame_make(irid_v3 d)
{
    irid_bz_frame f;
    f.len = irid_v3_len(d);
    f.dn = irid_v3_scale(d, IRID_R(1) / f.len);
    real ax = fabs(f.dn.x), ay = fabs(f.dn.y), az = fabs(f.dn.z);
    irid_v3 axis = (ax <= ay && ax <= az) ? irid_v3_make(IRID_R(1), IRID_R(0), IRID_R(0))
                   : (ay <= az)           ? irid_v3_make(IRID_R(0), IRID_R(1), IRID_R(0))
                                          : irid_v3_make(IRID_R(0), IRID_R(0), IRID_R(1));
    irid_v3 e1 = irid_v3_cross(f.dn, axis);
    f.e1 = irid_v3_scale(e1, IRID_R(1) / irid_v3_len(e1));
    f.e2 = irid_v3_cross(f.dn, f.e1);
    return f;
}

/* o + t d, compensated: the rounding error of each product t d_i is
 * recovered exactly by fma and added after the sum, which itself is exact
 * when o_i and t d_i nearly cancel (Sterbenz).  A ray from far away thus
 * keeps its position near the patch to the rounding of the result rather
 * than of |o|. */
IRID_FN irid_v3 irid_bz_ray_at(irid_v3 o, irid_v3 d, real t)
{
    real px = t * d.x, py = t * d.y, pz = t * d.z;
    real ex = fma(t, d.x, -px), ey = fma(t, d.y, -py), ez = fma(t, d.z, -pz);
    return irid_v3_make((o.x + px) + ex, (o.y + py) + ey, (o.z + pz) + ez);
}

/* Intersect patch p; tbest (in t units) shrinks on a nearer hit.  te is
 * where the ray enters the patch's box: the frame's origin is moved there,
 * so that the ray coordinates of the control points are small and their
 * rounding does not grow with the distance of the ray's own origin. */
IRID_FN int irid_bz_ray_patch(const irid_patchset *s, int p, irid_v3 o, irid_v3 d, const irid_bz_frame *f,
                              real tmin, real te, real *tbest, real *pu, real *pv, int unique)
{
    irid_bz_rctx c;
    irid_bz_patch rel;
    te = fmax(te, IRID_R(0));
    irid_v3 o2 = irid_bz_ray_at(o, d, te);
    irid_bz_load(s, p, o2, &rel);
    c.p.du = rel.du;
    c.p.dv = rel.dv;
    const int np = (rel.du + 1) * (rel.dv + 1);
    real r2 = IRID_R(0);
    for (int k = 0; k < np; k++) {
        irid_v3 q = irid_v3_make(rel.x[k], rel.y[k], rel.z[k]);
        c.p.x[k] = irid_v3_dot(f->e1, q);
        c.p.y[k] = irid_v3_dot(f->e2, q);
        c.p.z[k] = irid_v3_dot(f->dn, q);
        r2 = fmax(r2, irid_v3_dot(q, q));
    }
    IRID_GLOBAL const float *box = s->pbox + IRID_BOX_FLOATS * p;
    irid_v3 ext = irid_v3_make((real)box[3] - (real)box[0], (real)box[4] - (real)box[1],
                               (real)box[5] - (real)box[2]);
    c.sigma = IRID_R(IRID_BZ_RAY_SLACK_ULPS) * IRID_REAL_EPS * sqrt(r2) + IRID_R(1e-30);
    c.eps_hit = fmax(IRID_R(IRID_BZ_RAY_EPS) * irid_v3_len(ext), c.sigma);
    c.tlo = (tmin - te) * f->len;
    c.thi = *tbest >= IRID_REAL_MAX ? IRID_REAL_MAX : (*tbest - te) * f->len;
    c.found = 0;
    c.unique = unique;
    c.bc = c.bu = c.bv = IRID_R(0);
    irid_bz_ray_search(&c);
    if (!c.found)
        return 0;
    *tbest = te + c.bc / f->len;
    *pu = c.bu;
    *pv = c.bv;
    return 1;
}

/* Whether the line along the unit dn meets patch p at most once, by its
 * chord cone (4 floats per patch: axis, and the sine of the half-angle with
 * a margin, host/geom/patch_pieces.h irid_pieces_chord_cone; NULL: never). */
IRID_FN int irid_bz_cone_unique(IRID_GLOBAL const float *cone, int p, irid_v3 dn)
{
    if (!cone)
        return 0;
    IRID_GLOBAL const float *k = cone + 4 * p;
    return fabs((real)k[0] * dn.x + (real)k[1] * dn.y + (real)k[2] * dn.z) > (real)k[3];
}

/* Clip [*t0, *t1] of the ray o + t d to the three slabs of an oriented box
 * k (16 floats: three unit planes n.x + w, then the half-widths along
 * them), each half-width grown by `grow` and by `ulps` ulps of the terms of
 * n.o + w (a bound of its rounding).  Returns 0 where a slab the ray runs
 * along (|n.d| < 1e-20) does not hold it; the interval may come out empty
 * (*t0 > *t1).  Shared by the exact pieces' test below and the marched
 * pieces' spans (render.cl piece_ray_span). */
IRID_FN int irid_obb_clip(IRID_GLOBAL const float *k, irid_v3 o, irid_v3 d, real grow, real ulps, real *t0, real *t1)
{
    for (int i = 0; i < 3; i++) {
        real nx = k[4 * i], ny = k[4 * i + 1], nz = k[4 * i + 2], w = k[4 * i + 3];
        real num = nx * o.x + ny * o.y + nz * o.z + w, den = nx * d.x + ny * d.y + nz * d.z;
        real H = (real)k[12 + i] + grow;
        if (ulps > IRID_R(0))
            H += ulps * IRID_REAL_EPS * (fabs(nx * o.x) + fabs(ny * o.y) + fabs(nz * o.z) + fabs(w)) + IRID_R(1e-30);
        if (fabs(den) < IRID_R(1e-20)) {
            if (fabs(num) > H)
                return 0;
            continue;
        }
        real ta = (-H - num) / den, tb = (H - num) / den;
        *t0 = irid_maxr(*t0, irid_minr(ta, tb));
        *t1 = irid_minr(*t1, irid_maxr(ta, tb));
    }
    return 1;
}

/* Whether the ray o + t d, t in [tmin, tmax], may meet patch p's oriented
 * box (16 floats per patch: three unit planes n.x + w, then the half-widths
 * along them; host/geom/patch_pieces.h irid_pieces_obb, which widens them by
 * the rounding of the control points): its three slabs, each widened by a
 * bound of the rounding of n.o + w (32 ulps of its terms), and tmin, tmax
 * widened by 1e-5 of themselves.  NULL: 1.  A thin slab around a small
 * curved piece rejects rays that its axis-aligned box lets through. */
IRID_FN int irid_bz_obb_ray(IRID_GLOBAL const float *obb, int p, irid_v3 o, irid_v3 d, real tmin, real tmax)
{
    if (!obb)
        return 1;
    real t0 = tmin - IRID_R(1e-5) * fabs(tmin), t1 = tmax + IRID_R(1e-5) * fabs(tmax);
    return irid_obb_clip(obb + 16 * p, o, d, IRID_R(0), IRID_R(32), &t0, &t1) && t0 <= t1;
}

/* Patch p for irid_bz_search: its axis-aligned box, its oriented box, then
 * clipping (early Newton where its cone proves one hit); 1 when it holds a
 * hit nearer than *tbest (which shrinks to it). */
IRID_FN int irid_bz_search_try(const irid_patchset *s, int p, irid_v3 o, irid_v3 d, const irid_ray *ray,
                               const irid_bz_frame *f, real tmin, real *tbest, real *pu, real *pv,
                               IRID_GLOBAL const float *cone, IRID_GLOBAL const float *obb)
{
    real te;
    return irid_box_ray(s->pbox + IRID_BOX_FLOATS * p, ray, tmin, *tbest, &te) &&
           irid_bz_obb_ray(obb, p, o, d, tmin, *tbest) &&
           irid_bz_ray_patch(s, p, o, d, f, tmin, te, tbest, pu, pv, irid_bz_cone_unique(cone, p, f->dn));
}

/* The patch hit by the ray o + t d with tmin < t < *tbest, through the BVH
 * when b has nodes, else over every patch, or -1: the nearest one (*tbest,
 * *pu, *pv its hit), or with `any` the first one found; patch `skip` left
 * out; cone: the patches' chord cones (irid_bz_cone_unique), or NULL; obb:
 * their oriented boxes (irid_bz_obb_ray), or NULL. */
IRID_FN int irid_bz_search(const irid_patchset *s, const irid_bvh *b, irid_v3 o, irid_v3 d, real tmin,
                           real *tbest, real *pu, real *pv, int any, int skip, IRID_GLOBAL const float *cone,
                           IRID_GLOBAL const float *obb)
{
    irid_bz_frame f = irid_bz_frame_make(d);
    irid_ray ray = irid_ray_make(o, d);
    int hit = -1;
    if (b->nodes > 0) {
        irid_bvh_iter it;
        irid_bvh_ray_begin(&it, b, &ray, tmin, *tbest);
        int p;
        while ((p = irid_bvh_ray_next(&it, b, &ray, tmin, *tbest)) >= 0)
            if (p != skip && irid_bz_search_try(s, p, o, d, &ray, &f, tmin, tbest, pu, pv, cone, obb)) {
                hit = p;
                if (any)
                    break;
            }
    } else {
        for (int p = 0; p < s->count; p++)
            if (p != skip && irid_bz_search_try(s, p, o, d, &ray, &f, tmin, tbest, pu, pv, cone, obb)) {
                hit = p;
                if (any)
                    break;
            }
    }
    return hit;
}

/* Nearest hit with t > tmin of the ray o + t d, leaving patch `skip` out
 * (-1: none; a ray that leaves that patch and provably cannot meet it
 * again, kernels/render.cl leave_skip). */
IRID_FN irid_bz_hit irid_bz_intersect_cone(const irid_patchset *s, const irid_bvh *b, irid_v3 o, irid_v3 d,
                                           real tmin, int skip, IRID_GLOBAL const float *cone,
                                           IRID_GLOBAL const float *obb)
{
    irid_bz_hit h;
    h.t = IRID_R(-1);
    h.u = h.v = IRID_R(0);
    h.normal = irid_v3_make(IRID_R(0), IRID_R(0), IRID_R(0));
    h.patch = -1;
    h.normal_undefined = 1;
    if (!(irid_v3_dot(d, d) > IRID_R(0)))
        return h;
    real tbest = IRID_REAL_MAX, u = IRID_R(0), v = IRID_R(0);
    h.patch = irid_bz_search(s, b, o, d, tmin, &tbest, &u, &v, 0, skip, cone, obb);
    if (h.patch < 0)
        return h;
    h.t = tbest;
    h.u = u;
    h.v = v;
    irid_bz_patch pp;
    irid_bz_load(s, h.patch, irid_bz_box_centre(s, h.patch), &pp);
    h.normal = irid_bz_normal(&pp, u, v, &h.normal_undefined);
    return h;
}

/* Whether the ray o + t d meets any patch with tmin < t < tmax (a shadow
 * ray): the traversal and each patch's clipping are limited to t < tmax from
 * the start, and the first patch found ends the search, since any hit will
 * do.  The same hits as irid_bz_intersect's nearest with t < tmax. */
IRID_FN int irid_bz_occluded_cone(const irid_patchset *s, const irid_bvh *b, irid_v3 o, irid_v3 d, real tmin,
                                  real tmax, int skip, IRID_GLOBAL const float *cone,
                                  IRID_GLOBAL const float *obb)
{
    if (!(irid_v3_dot(d, d) > IRID_R(0)) || !(tmax > tmin))
        return 0;
    real tbest = tmax, u, v;
    return irid_bz_search(s, b, o, d, tmin, &tbest, &u, &v, 1, skip, cone, obb) >= 0;
}

IRID_FN irid_bz_hit irid_bz_intersect(const irid_patchset *s, const irid_bvh *b, irid_v3 o, irid_v3 d,
                                      real tmin)
{
    return irid_bz_intersect_cone(s, b, o, d, tmin, -1, 0, 0);
}

IRID_FN int irid_bz_occluded(const irid_patchset *s, const irid_bvh *b, irid_v3 o, irid_v3 d, real tmin,
                             real tmax)
{
    return irid_bz_occluded_cone(s, b, o, d, tmin, tmax, -1, 0, 0);
}

#endif /* IRID_BEZIER_INTERSECT_H */
