/* irid: bezier_distance.h -- the distance from a point Q to a set of Bezier
 * patches (Hirayama et al. 2000, section 3.2.3, eqs. 10-19, with the
 * corrections of eqs. 13 and 18 read in docs/physics.md, "Point-to-surface
 * distance", and stated below where they are used), per query and per
 * patch, as plain functions over
 * the global buffers so that a renderer can call them.
 *
 * Per patch (method 0, Bezier clipping):
 *   1. the four corners are candidates, and so is a quick Newton descent
 *      from the parameters of the control point nearest Q (it usually
 *      lands in the winning basin, and the bound it sets prunes);
 *   2. the face: g_u = S_u.(S - Q) and g_v = S_v.(S - Q) must vanish
 *      together.  Both are taken from one net: h = |S - Q|^2 is a Bezier
 *      function of degree 2N x 2M, and g_u = (1/2) dh/du, g_v = (1/2) dh/dv,
 *      so the g_u net of the corrected eq. 18 (degree (2N-1) x 2M) is
 *      N (H_{i+1,j} - H_ij), and the g_v net (degree 2N x (2M-1)) is
 *      M (H_{i,j+1} - H_ij).  (tests/test_bezier_nets.c checks this
 *      identity against eq. 18 summed term by term.)  Keeping H rather than
 *      the two g nets costs one net to subdivide instead of two, and H adds
 *      a bound the g nets lack: its smallest coefficient bounds h from
 *      below on the sub-region, so sub-regions (and whole patches) that
 *      cannot beat the best distance so far are dropped.
 *      The search clips u and v alternately: the kept interval is where the
 *      hulls of the g_u and g_v nets both reach zero and the hull of H
 *      reaches below the best h; a clip that removes less than 20% twice
 *      in a row halves the region instead (the half with the lower bound is
 *      searched first, the other goes on an explicit stack).
 *      A region ends as a candidate when it is smaller than IRID_BZ_TOL_UV
 *      in u and v, or when h is flat on it (its distance varies by less
 *      than IRID_BZ_TOL_D of the patch size): every candidate is polished
 *      by a few safeguarded Newton steps on the surface itself, in float,
 *      before it is compared.  A region that is flat only to the rounding
 *      of its net, while that rounding is still coarse in distance (a
 *      valley near a centre of curvature, the neighbourhood of a collapsed
 *      apex), gets its net formed afresh from the patch restricted to the
 *      region and centred on it, whose rounding scales with the region's
 *      own size, and the clipping goes on.
 *   3. the four edges: the boundary rows of H are the nets of |C(t) - Q|^2
 *      for the edge curves, whose differences are the corrected eq. 13; the
 *      same clipping in one variable, then a Newton polish along the edge.
 * The closest candidate wins, and gets IRID_BZ_FINAL_NEWTON more Newton
 * steps once per query.  Any candidate is a real surface point, so
 * the reported distance is never below the true one by more than the
 * rounding of one evaluation.  Where a point has infinitely many closest
 * points (centre of a sphere) H is flat, the first region that is flat
 * ends the search, and the distance is right whatever (u, v) is returned.
 *
 * Float cancellation.  The net is formed relative to the patch's box
 * centre C: it is the net of h^ = |S - C|^2 + 2 (C - Q).(S - C) =
 * h - |C - Q|^2, whose rounding scales with |S - C| (|S - C| + |C - Q|)
 * rather than with |S - Q|^2, so a query 1000 patch sizes away still
 * resolves the shape of the distance function.  The nets only prune and
 * clip (with a rounding allowance); candidates are compared exactly
 * enough by the sign of |r_a|^2 - |r_b|^2 = (S_a - S_b).(r_a + r_b),
 * r = S - Q, where S_a - S_b is a difference of nearby surface points,
 * not of squared distances: near the surface d^2 itself is below the
 * rounding of h^, far from it the common part |Q|^2 never appears.
 *
 * Bounded work: at most IRID_BZ_MAX_STEPS clips on a face and
 * IRID_BZ_MAX_EDGE_STEPS on an edge, IRID_BZ_STACK pending regions; when a
 * bound is reached, the regions still open become candidates as they are.
 *
 * Methods for the benchmark (IRID_BZ_METHOD): 0 Bezier clipping (above);
 * 1 Newton from the patch's nearest control point, for every patch the BVH
 * does not prune (fast, may converge to a local minimum); 2 dense sampling
 * on an IRID_BZ_SAMPLES^2 grid per patch, no polish.
 */
#ifndef IRID_BEZIER_DISTANCE_H
#define IRID_BEZIER_DISTANCE_H

#include "bezier.h"
#include "bezier_clip.h"
#include "bvh.h"

#ifndef IRID_BZ_METHOD
#define IRID_BZ_METHOD 0
#endif
#ifndef IRID_BZ_TOL_UV /* region size (parameter units) that ends a clip search */
#define IRID_BZ_TOL_UV 3e-2
#endif
#ifndef IRID_BZ_NEWTON /* Newton steps that polish each candidate */
#define IRID_BZ_NEWTON 3
#endif
#ifndef IRID_BZ_TOL_D /* flatness tolerance, relative to the patch box diagonal */
#define IRID_BZ_TOL_D 1e-6
#endif
#ifndef IRID_BZ_MAX_STEPS /* clips per face */
#define IRID_BZ_MAX_STEPS 64
#endif
#ifndef IRID_BZ_MAX_EDGE_STEPS /* clips per edge */
#define IRID_BZ_MAX_EDGE_STEPS 24
#endif
#ifndef IRID_BZ_SEED_ITERS /* method 1: Newton steps per patch */
#define IRID_BZ_SEED_ITERS 6
#endif
#ifndef IRID_BZ_SAMPLES /* method 2: samples per direction per patch */
#define IRID_BZ_SAMPLES 16
#endif
/* Newton steps that polish the winner once per query: candidates only need
 * to be good enough to pick the winning patch and basin. */
#ifndef IRID_BZ_FINAL_NEWTON
#if IRID_BZ_METHOD == 2
#define IRID_BZ_FINAL_NEWTON 0
#else
#define IRID_BZ_FINAL_NEWTON 3
#endif
#endif
/* Rounding allowances, in units of IRID_REAL_EPS times the scale
 * |S - C| (|S - C| + 2 |C - Q|) of h^: SLACK bounds the error of a
 * coefficient after subdivision (it widens every prune and clip, so it is
 * generous); NOISE is the typical error (below it h^ is called flat and a
 * Newton step that does not raise h^ by more is accepted). */
#define IRID_BZ_SLACK_ULPS 256
#define IRID_BZ_NOISE_ULPS 16

/* One query's result. */
typedef struct irid_bz_dist {
    real dist;      /* |Q - S(u, v)|, unsigned; IRID_REAL_MAX without patches */
    real u, v;      /* in [0, 1] */
    irid_v3 point;  /* S(u, v) */
    irid_v3 normal; /* unit S_u x S_v (see irid_bz_normal) */
    int patch;      /* -1 without patches */
    int normal_undefined;
    int side; /* sign of (Q - S).n: +1 on the normal's side, -1 behind, 0 on it */
} irid_bz_dist;

/* r as one query's slots of the output buffers (patch_layout.h:
 * IRID_DIST_OUT_FLOATS at f, IRID_DIST_OUT_INTS at o). */
IRID_FN void irid_bz_dist_store(const irid_bz_dist *r, IRID_GLOBAL float *f, IRID_GLOBAL int *o)
{
    f[0] = (float)r->dist;
    f[1] = (float)r->u;
    f[2] = (float)r->v;
    irid_v3_store(f + 3, r->point);
    irid_v3_store(f + 6, r->normal);
    o[0] = r->patch;
    o[1] = r->normal_undefined;
    o[2] = r->side;
}

/* The best candidate over the patches tried so far. */
typedef struct irid_bz_best {
    irid_v3 q; /* the query point */
    int patch; /* -1 while none */
    real u, v;
    irid_v3 c; /* box centre of its patch */
    irid_v3 s; /* its point minus c */
    irid_v3 r; /* its point minus q */
    int jet;   /* 1: j is the patch's jet at (u, v) (a seeded answer, already
                  converged: irid_bz_finish takes it as it is) */
    irid_bz_jet j;
} irid_bz_best;

/* Per-patch search state. */
typedef struct irid_bz_dctx {
    irid_bz_patch p; /* control points minus the box centre C */
    irid_v3 w;       /* C - Q */
    int has;         /* a best exists (from this patch or an earlier one) */
    irid_v3 bs, br;  /* the best point minus C, and minus Q */
    real told;       /* flatness tolerance in distance */
    real bu, bv;
    int found; /* this patch improved the best */
} irid_bz_dctx;

/* Sign of |S_a - Q|^2 - |S_b - Q|^2 for points given minus C: negative
 * when a is nearer. */
IRID_FN real irid_bz_compare(const irid_bz_dctx *c, irid_v3 sa, irid_v3 sb)
{
    irid_v3 ra = irid_v3_add(sa, c->w), rb = irid_v3_add(sb, c->w);
    return irid_v3_dot(irid_v3_sub(sa, sb), irid_v3_add(ra, rb));
}

/* Candidate point s = S(u, v) - C. */
IRID_FN void irid_bz_offer(irid_bz_dctx *c, real u, real v, irid_v3 s)
{
    irid_v3 r = irid_v3_add(s, c->w);
    if (!c->has || irid_v3_dot(irid_v3_sub(s, c->bs), irid_v3_add(r, c->br)) < IRID_R(0)) {
        c->has = 1;
        c->bs = s;
        c->br = r;
        c->bu = u;
        c->bv = v;
        c->found = 1;
    }
}

/* A descent step for h = |S - Q|^2 from jet j (r = S - Q), moving only the
 * free coordinates: Newton where the Hessian is positive definite (returns
 * 1), else Gauss-Newton (the foot of Q on the tangent plane), else a step
 * along the one well-defined direction (next to a collapsed edge). */
IRID_FN int irid_bz_descent_step(const irid_bz_jet *j, irid_v3 r, int fu, int fv, real *du, real *dv)
{
    real gu = irid_v3_dot(j->su, r), gv = irid_v3_dot(j->sv, r);
    real auu = irid_v3_dot(j->su, j->su), auv = irid_v3_dot(j->su, j->sv),
         avv = irid_v3_dot(j->sv, j->sv);
    real huu = auu + irid_v3_dot(j->suu, r), huv = auv + irid_v3_dot(j->suv, r),
         hvv = avv + irid_v3_dot(j->svv, r);
    *du = IRID_R(0);
    *dv = IRID_R(0);
    if (fu && fv) {
        real det = huu * hvv - huv * huv;
        if (huu > IRID_R(0) && hvv > IRID_R(0) && det > IRID_R(1e-4) * huu * hvv) {
            *du = -(hvv * gu - huv * gv) / det;
            *dv = -(huu * gv - huv * gu) / det;
            return 1;
        }
        det = auu * avv - auv * auv;
        if (det > IRID_R(1e-6) * auu * avv && det > IRID_R(0)) {
            *du = -(avv * gu - auv * gv) / det;
            *dv = -(auu * gv - auv * gu) / det;
        } else if (auu >= avv && auu > IRID_R(0)) {
            *du = -gu / auu;
        } else if (avv > IRID_R(0)) {
            *dv = -gv / avv;
        }
    } else if (fu) {
        real hh = huu > IRID_R(0) ? huu : auu;
        if (hh > IRID_R(0))
            *du = -gu / hh;
        return huu > IRID_R(0);
    } else if (fv) {
        real hh = hvv > IRID_R(0) ? hvv : avv;
        if (hh > IRID_R(0))
            *dv = -gv / hh;
        return hvv > IRID_R(0);
    }
    return 0;
}

/* |grad h|^2 / 4 over the free coordinates. */
IRID_FN real irid_bz_grad2(const irid_bz_jet *j, irid_v3 r, int fu, int fv)
{
    real gu = fu ? irid_v3_dot(j->su, r) : IRID_R(0), gv = fv ? irid_v3_dot(j->sv, r) : IRID_R(0);
    return gu * gu + gv * gv;
}

/* Polish (u, v) by up to `iters` safeguarded descent steps: a step is kept
 * when it does not move away from Q (compared exactly enough, see the top)
 * or, for a Newton step on a convex h, when it halves the gradient (near
 * the minimum, where the change of distance is below the rounding of a
 * float evaluation but the gradient is still resolved); else the step is
 * shortened fourfold.  Returns S - C at the final point. */
/* (irid_bz_polish_from: the same from jet j0 at (*pu, *pv) when j0 is not
 * 0, instead of evaluating it; jexact, when not 0, gets the last jet the
 * descent kept (evaluated there, not a rejected trial), and eu, ev its
 * (u, v), before the first-order step) */
IRID_FN irid_v3 irid_bz_polish_from(const irid_bz_dctx *c, real *pu, real *pv, int fu, int fv, int iters,
                                    real stop, irid_bz_jet *jout, const irid_bz_jet *j0, irid_bz_jet *jexact,
                                    real *eu, real *ev)
{
    real u = *pu, v = *pv;
    irid_bz_jet j = j0 ? *j0 : irid_bz_eval(&c->p, u, v);
    real du = IRID_R(0), dv = IRID_R(0), scale = IRID_R(1);
    int fresh = 1, newton = 0;
    for (int it = 0; it < iters; it++) {
        if (fresh) {
            newton = irid_bz_descent_step(&j, irid_v3_add(j.s, c->w), fu, fv, &du, &dv);
            scale = IRID_R(1);
            fresh = 0;
            /* a Newton step below `stop` in both parameters: converged; the
             * step is taken to first order without a new jet (its error is
             * of the order of the step squared) */
            if (newton && fabs(du) < stop && fabs(dv) < stop) {
                real un = irid_clamp01(u + du), vn = irid_clamp01(v + dv);
                if (jexact) { /* (j is still the evaluated jet here) */
                    *jexact = j;
                    *eu = u;
                    *ev = v;
                    jexact = 0;
                }
                j.s = irid_v3_add(j.s, irid_v3_add(irid_v3_scale(j.su, un - u), irid_v3_scale(j.sv, vn - v)));
                u = un;
                v = vn;
                break;
            }
        }
        real un = irid_clamp01(u + scale * du), vn = irid_clamp01(v + scale * dv);
        if (un == u && vn == v)
            break;
        irid_bz_jet jn = irid_bz_eval(&c->p, un, vn);
        if (irid_bz_compare(c, jn.s, j.s) <= IRID_R(0) ||
            (newton && irid_bz_grad2(&jn, irid_v3_add(jn.s, c->w), fu, fv) <
                           IRID_R(0.25) * irid_bz_grad2(&j, irid_v3_add(j.s, c->w), fu, fv))) {
            u = un;
            v = vn;
            j = jn;
            fresh = 1;
        } else {
            scale *= IRID_R(0.25);
        }
    }
    *pu = u;
    *pv = v;
    if (jout)
        *jout = j;
    if (jexact) { /* no first-order step taken: j is the evaluated jet */
        *jexact = j;
        *eu = u;
        *ev = v;
    }
    return j.s;
}

IRID_FN irid_v3 irid_bz_polish_j(const irid_bz_dctx *c, real *pu, real *pv, int fu, int fv, int iters,
                                 real stop, irid_bz_jet *jout)
{
    return irid_bz_polish_from(c, pu, pv, fu, fv, iters, stop, jout, 0, 0, 0, 0);
}

/* The polish as the clipping search uses it: every iteration spent. */
IRID_FN irid_v3 irid_bz_polish(const irid_bz_dctx *c, real *pu, real *pv, int fu, int fv, int iters)
{
    return irid_bz_polish_j(c, pu, pv, fu, fv, iters, IRID_R(0), 0);
}

IRID_FN void irid_bz_candidate(irid_bz_dctx *c, real u, real v, int fu, int fv)
{
    irid_v3 s = irid_bz_polish(c, &u, &v, fu, fv, IRID_BZ_NEWTON);
    irid_bz_offer(c, u, v, s);
}

/* The h^ net of degree 2N x 2M of a patch p given relative to a centre C,
 * with w = C - Q.  With weighted points T_a = C(N,k) C(M,l) (P_kl - C) and
 * their weights c_a, the product rule
 * B_k^N B_n^N = C(N,k) C(N,n) / C(2N,k+n) B_{k+n}^{2N} gives
 *   H_ij = sum over k+n = i, l+m = j of
 *          [T_a.T_b + (w.T_a) c_b + (w.T_b) c_a] / (C(2N,i) C(2M,j)),
 * a = (k,l), b = (n,m): the first term is |S - C|^2, the others
 * 2 w.(S - C) multiplied by the partition of unity.  The summand is
 * symmetric in a and b, so each unordered pair is formed once.  A curve is
 * the case M = 0 (p->dv = 0). */
IRID_FN void irid_bz_hnet(const irid_bz_patch *p, irid_v3 w, real *H)
{
    const int N = p->du, M = p->dv, nv = 2 * M;
    real tx[IRID_BZ_NPTS], ty[IRID_BZ_NPTS], tz[IRID_BZ_NPTS], ts[IRID_BZ_NPTS], tw[IRID_BZ_NPTS];
    for (int k = 0; k <= N; k++) {
        real bk = irid_bz_binom(N, k);
        for (int l = 0; l <= M; l++) {
            int a = k * (M + 1) + l;
            real wt = bk * irid_bz_binom(M, l);
            tx[a] = wt * p->x[a];
            ty[a] = wt * p->y[a];
            tz[a] = wt * p->z[a];
            tw[a] = wt;
            ts[a] = w.x * tx[a] + w.y * ty[a] + w.z * tz[a];
        }
    }
    const int nh = (2 * N + 1) * (nv + 1);
    for (int k = 0; k < nh; k++)
        H[k] = IRID_R(0);
    for (int ka = 0; ka <= N; ka++) {
        for (int la = 0; la <= M; la++) {
            int a = ka * (M + 1) + la;
            for (int kb = ka; kb <= N; kb++) {
                for (int lb = (kb == ka ? la : 0); lb <= M; lb++) {
                    int b = kb * (M + 1) + lb;
                    real x = tx[a] * tx[b] + ty[a] * ty[b] + tz[a] * tz[b] + ts[a] * tw[b] + ts[b] * tw[a];
                    H[(ka + kb) * (nv + 1) + la + lb] += b == a ? x : IRID_R(2) * x;
                }
            }
        }
    }
    for (int i = 0; i <= 2 * N; i++) {
        real ri = IRID_R(1) / irid_bz_binom(2 * N, i);
        for (int j = 0; j <= nv; j++)
            H[i * (nv + 1) + j] *= ri / irid_bz_binom(nv, j);
    }
}

/* The frame a sub-region's net is formed in: its centre, as an offset from
 * the patch centre C, and the radius of its control net about that centre.
 * The rounding of the net scales with rad (rad + 2 |C + off - Q|). */
typedef struct irid_bz_sub {
    irid_v3 off;
    real rad;
} irid_bz_sub;

/* What a sub-region's net is compared against, in its frame. */
typedef struct irid_bz_level {
    real thr;   /* h^ of the best (IRID_REAL_MAX without one) */
    real slack; /* bound on the rounding of a coefficient */
    real noise; /* typical rounding */
    real w2;    /* |C + off - Q|^2: h = h^ + w2 */
} irid_bz_level;

IRID_FN irid_bz_level irid_bz_level_of(const irid_bz_dctx *c, irid_bz_sub f)
{
    irid_bz_level l;
    irid_v3 w = irid_v3_add(c->w, f.off);
    real scale = f.rad * (f.rad + IRID_R(2) * irid_v3_len(w)) + IRID_R(1e-30);
    l.slack = IRID_R(IRID_BZ_SLACK_ULPS) * IRID_REAL_EPS * scale;
    l.noise = IRID_R(IRID_BZ_NOISE_ULPS) * IRID_REAL_EPS * scale;
    l.w2 = irid_v3_dot(w, w);
    irid_v3 s = irid_v3_sub(c->bs, f.off);
    l.thr = c->has ? irid_v3_dot(s, irid_v3_add(s, irid_v3_scale(w, IRID_R(2)))) : IRID_REAL_MAX;
    return l;
}

/* How a region's net ends: 0 go on clipping; 1 flat, a candidate; 2 flat
 * only at the rounding of this frame while that rounding is still coarse
 * in distance (noise / 2d above told): worth forming the net afresh about
 * the region itself. */
IRID_FN int irid_bz_flatness(const irid_bz_dctx *c, const irid_bz_level *l, real hmin, real hmax)
{
    real spread = hmax - hmin;
    real dsum = sqrt(fmax(hmax + l->w2, IRID_R(0))) + sqrt(fmax(hmin + l->w2, IRID_R(0)));
    if (spread <= c->told * dsum)
        return 1;
    if (spread > l->noise)
        return 0;
    real d = fmax(irid_v3_len(c->br), IRID_R(1e-30));
    return l->noise > IRID_R(2) * c->told * d ? 2 : 1;
}

/* Form a region's net afresh: the patch restricted to [u0,u1] x [v0,v1]
 * (or, for an edge, the edge curve restricted to [u0,u1]), centred on its
 * own box.  Returns 0, leaving net and f alone, unless the new frame is at
 * most half the old one's radius (no progress otherwise). */
IRID_FN int irid_bz_recentre(const irid_bz_dctx *c, int edge, real u0, real u1, real v0, real v1, real *net,
                             irid_bz_sub *f)
{
    irid_bz_patch sp;
    const int du = c->p.du, dv = c->p.dv;
    if (edge < 0) {
        sp = c->p;
        irid_bz_net_restrict(sp.x, du, dv, 0, u0, u1);
        irid_bz_net_restrict(sp.y, du, dv, 0, u0, u1);
        irid_bz_net_restrict(sp.z, du, dv, 0, u0, u1);
        irid_bz_net_restrict(sp.x, du, dv, 1, v0, v1);
        irid_bz_net_restrict(sp.y, du, dv, 1, v0, v1);
        irid_bz_net_restrict(sp.z, du, dv, 1, v0, v1);
    } else {
        /* the edge curve as a patch of degree n x 0 */
        int n = edge < 2 ? du : dv;
        sp.du = n;
        sp.dv = 0;
        for (int i = 0; i <= n; i++) {
            int at = edge == 0 ? i * (dv + 1) : edge == 1 ? i * (dv + 1) + dv : edge == 2 ? i : du * (dv + 1) + i;
            sp.x[i] = c->p.x[at];
            sp.y[i] = c->p.y[at];
            sp.z[i] = c->p.z[at];
        }
        irid_bz_segment(sp.x, n, 1, u0, u1);
        irid_bz_segment(sp.y, n, 1, u0, u1);
        irid_bz_segment(sp.z, n, 1, u0, u1);
    }
    const int np = (sp.du + 1) * (sp.dv + 1);
    real lo[3], hi[3];
    lo[0] = hi[0] = sp.x[0];
    lo[1] = hi[1] = sp.y[0];
    lo[2] = hi[2] = sp.z[0];
    for (int k = 1; k < np; k++) {
        lo[0] = fmin(lo[0], sp.x[k]);
        hi[0] = fmax(hi[0], sp.x[k]);
        lo[1] = fmin(lo[1], sp.y[k]);
        hi[1] = fmax(hi[1], sp.y[k]);
        lo[2] = fmin(lo[2], sp.z[k]);
        hi[2] = fmax(hi[2], sp.z[k]);
    }
    irid_v3 cen = irid_v3_make(IRID_R(0.5) * (lo[0] + hi[0]), IRID_R(0.5) * (lo[1] + hi[1]),
                               IRID_R(0.5) * (lo[2] + hi[2]));
    real r2 = IRID_R(0);
    for (int k = 0; k < np; k++) {
        sp.x[k] -= cen.x;
        sp.y[k] -= cen.y;
        sp.z[k] -= cen.z;
        r2 = fmax(r2, sp.x[k] * sp.x[k] + sp.y[k] * sp.y[k] + sp.z[k] * sp.z[k]);
    }
    real rad = sqrt(r2);
    if (!(rad <= IRID_R(0.5) * f->rad))
        return 0;
    irid_bz_hnet(&sp, irid_v3_add(c->w, cen), net);
    f->off = cen;
    f->rad = rad;
    return 1;
}

/* The interval of the current region (unit parameter along dir) that may
 * hold a closest point: the hull of H must reach below thr, and those of
 * g_u and g_v (differences of H) must reach zero.  Returns 0 if none. */
IRID_FN int irid_bz_clip_face(const irid_bz_level *l, const real *net, int nu, int nv, int dir, real *a,
                              real *b)
{
    real lo[IRID_BZ_HCOLS], hi[IRID_BZ_HCOLS], g[IRID_BZ_HN];
    *a = IRID_R(0);
    *b = IRID_R(1);
    irid_clip_columns(net, nu, nv, dir, lo, hi);
    if (!irid_clip_below(lo, dir == 0 ? nu : nv, l->thr + l->slack, a, b))
        return 0;
    /* g_u: degree (nu - 1) x nv */
    irid_bz_net_diff(net, nu, nv, 0, g);
    irid_clip_columns(g, nu - 1, nv, dir, lo, hi);
    if (!irid_clip_band(lo, hi, dir == 0 ? nu - 1 : nv, -l->slack, l->slack, a, b))
        return 0;
    /* g_v: degree nu x (nv - 1) */
    irid_bz_net_diff(net, nu, nv, 1, g);
    irid_clip_columns(g, nu, nv - 1, dir, lo, hi);
    return irid_clip_band(lo, hi, dir == 0 ? nu : nv - 1, -l->slack, l->slack, a, b);
}

/* A region's frame travels with it in the search's aux values. */
IRID_FN void irid_bz_sub_put(real *aux, irid_bz_sub f)
{
    aux[0] = f.off.x;
    aux[1] = f.off.y;
    aux[2] = f.off.z;
    aux[3] = f.rad;
}

IRID_FN irid_bz_sub irid_bz_sub_get(const real *aux)
{
    irid_bz_sub f;
    f.off = irid_v3_make(aux[0], aux[1], aux[2]);
    f.rad = aux[3];
    return f;
}

/* Critical points of h on the face, by alternate clipping (see the top;
 * the loop is bezier_clip.h's, halving toward the lower bound of h first).
 * f0 is the frame of H (the patch's own). */
IRID_FN void irid_bz_face_search(irid_bz_dctx *c, const real *H, irid_bz_sub f0, irid_clip_search *s)
{
    const int nu = 2 * c->p.du, nv = 2 * c->p.dv, nh = (nu + 1) * (nv + 1);
    const real tol = IRID_R(IRID_BZ_TOL_UV);
    irid_clip_begin(s, nu, nv, 1, 0, 2);
    for (int k = 0; k < nh; k++)
        s->cur.net[k] = H[k];
    irid_bz_sub_put(s->cur.aux, f0);
    int steps = 0;
    for (;;) {
        irid_clip_region *r = &s->cur;
        irid_bz_sub f = irid_bz_sub_get(r->aux);
        int done = 0;
        real hmin, hmax;
        irid_clip_minmax(r->net, nh, &hmin, &hmax);
        irid_bz_level l = irid_bz_level_of(c, f);
        int flat = irid_bz_flatness(c, &l, hmin, hmax);
        if (flat == 2 && steps < IRID_BZ_MAX_STEPS &&
            irid_bz_recentre(c, -1, r->u0, r->u1, r->v0, r->v1, r->net, &f)) {
            steps++;
            irid_bz_sub_put(r->aux, f);
            irid_clip_restart(s);
            continue;
        }
        if (hmin >= l.thr + l.slack) {
            done = 1;
        } else if (flat || steps >= IRID_BZ_MAX_STEPS || (r->u1 - r->u0 <= tol && r->v1 - r->v0 <= tol)) {
            irid_bz_candidate(c, IRID_R(0.5) * (r->u0 + r->u1), IRID_R(0.5) * (r->v0 + r->v1), 1, 1);
            done = 1;
        } else {
            steps++;
            real a, b;
            if (!irid_bz_clip_face(&l, r->net, nu, nv, s->dir, &a, &b))
                done = 1;
            else if (irid_clip_keep(s, a, b))
                irid_bz_candidate(c, s->pu, s->pv, 1, 1);
        }
        if (done && !irid_clip_next(s))
            break;
    }
}

typedef struct irid_bz_edge_item {
    real t0, t1;
    irid_bz_sub f;
    real e[IRID_BZ_HCOLS];
} irid_bz_edge_item;

IRID_FN void irid_bz_edge_candidate(irid_bz_dctx *c, int edge, real t)
{
    if (edge < 2)
        irid_bz_candidate(c, t, edge == 0 ? IRID_R(0) : IRID_R(1), 1, 0);
    else
        irid_bz_candidate(c, edge == 2 ? IRID_R(0) : IRID_R(1), t, 0, 1);
}

/* Minima of h along one edge: 0 is v = 0, 1 is v = 1, 2 is u = 0, 3 is
 * u = 1.  The edge's net is the matching boundary row of H; its
 * differences are the corrected eq. 13 for the edge curve.  A search in one
 * variable with a stack of short rows, kept apart from bezier_clip.h's
 * two-dimensional irid_clip_search: run through that one (as a curve of
 * degree n x 0) it took 28% more instructions on the teapot (bench/README.md,
 * "One clipping search"). */
IRID_FN void irid_bz_edge_search(irid_bz_dctx *c, const real *H, irid_bz_sub f0, int edge)
{
    const int nu = 2 * c->p.du, nv = 2 * c->p.dv;
    const int n = edge < 2 ? nu : nv;
    const real tol = IRID_R(IRID_BZ_TOL_UV);
    real e[IRID_BZ_HCOLS], g[IRID_BZ_HCOLS], other[IRID_BZ_HCOLS];
    for (int i = 0; i <= n; i++) {
        int at = edge == 0 ? i * (nv + 1) : edge == 1 ? i * (nv + 1) + nv : edge == 2 ? i : nu * (nv + 1) + i;
        e[i] = H[at];
    }
    irid_bz_edge_item stack[IRID_BZ_STACK];
    irid_bz_sub f = f0;
    int top = 0, steps = 0;
    real t0 = IRID_R(0), t1 = IRID_R(1);
    for (;;) {
        int done = 0;
        real emin, emax;
        irid_clip_minmax(e, n + 1, &emin, &emax);
        irid_bz_level l = irid_bz_level_of(c, f);
        int flat = irid_bz_flatness(c, &l, emin, emax);
        if (flat == 2 && steps < IRID_BZ_MAX_EDGE_STEPS &&
            irid_bz_recentre(c, edge, t0, t1, IRID_R(0), IRID_R(1), e, &f)) {
            steps++;
            continue;
        }
        if (emin >= l.thr + l.slack) {
            done = 1;
        } else if (flat || steps >= IRID_BZ_MAX_EDGE_STEPS || t1 - t0 <= tol) {
            irid_bz_edge_candidate(c, edge, IRID_R(0.5) * (t0 + t1));
            done = 1;
        } else {
            steps++;
            real a = IRID_R(0), b = IRID_R(1);
            for (int i = 0; i < n; i++)
                g[i] = e[i + 1] - e[i];
            int ok = irid_clip_below(e, n, l.thr + l.slack, &a, &b) &&
                     irid_clip_band(g, g, n - 1, -l.slack, l.slack, &a, &b);
            if (!ok) {
                done = 1;
            } else {
                if (a > IRID_R(0) || b < IRID_R(1)) {
                    irid_bz_segment(e, n, 1, a, b);
                    real w = t1 - t0;
                    t1 = t0 + b * w;
                    t0 = t0 + a * w;
                }
                if (b - a > IRID_R(0.8)) {
                    for (int i = 0; i <= n; i++)
                        other[i] = e[i];
                    irid_bz_keep_left(e, n, 1, IRID_R(0.5));
                    irid_bz_keep_right(other, n, 1, IRID_R(0.5));
                    real tm = IRID_R(0.5) * (t0 + t1);
                    if (top < IRID_BZ_STACK) {
                        irid_bz_edge_item *s = &stack[top++];
                        s->t0 = tm;
                        s->t1 = t1;
                        s->f = f;
                        for (int i = 0; i <= n; i++)
                            s->e[i] = other[i];
                    } else {
                        irid_bz_edge_candidate(c, edge, IRID_R(0.5) * (tm + t1));
                    }
                    t1 = tm;
                }
            }
        }
        if (done) {
            if (top == 0)
                break;
            irid_bz_edge_item *s = &stack[--top];
            t0 = s->t0;
            t1 = s->t1;
            f = s->f;
            for (int i = 0; i <= n; i++)
                e[i] = s->e[i];
        }
    }
}

/* The four corners: exact values of h^ at the control points they
 * interpolate. */
IRID_FN void irid_bz_corners(irid_bz_dctx *c)
{
    const int du = c->p.du, dv = c->p.dv;
    for (int k = 0; k < 4; k++) {
        int i = (k & 1) ? du : 0, j = (k & 2) ? dv : 0;
        int a = i * (dv + 1) + j;
        irid_v3 s = irid_v3_make(c->p.x[a], c->p.y[a], c->p.z[a]);
        irid_bz_offer(c, (k & 1) ? IRID_R(1) : IRID_R(0), (k & 2) ? IRID_R(1) : IRID_R(0), s);
    }
}

/* A quick candidate: Newton from the parameters of the control point
 * nearest to Q.  It usually lands in the winning basin, and the bound it
 * sets lets the clipping drop most other sub-regions (and patches) at
 * once. */
IRID_FN void irid_bz_seed(irid_bz_dctx *c, int iters)
{
    const int du = c->p.du, dv = c->p.dv;
    int best = 0;
    irid_v3 bs = irid_v3_make(c->p.x[0], c->p.y[0], c->p.z[0]);
    for (int a = 1; a < (du + 1) * (dv + 1); a++) {
        irid_v3 s = irid_v3_make(c->p.x[a], c->p.y[a], c->p.z[a]);
        if (irid_bz_compare(c, s, bs) < IRID_R(0)) {
            bs = s;
            best = a;
        }
    }
    real u = (real)(best / (dv + 1)) / (real)du, v = (real)(best % (dv + 1)) / (real)dv;
    irid_v3 s = irid_bz_polish(c, &u, &v, 1, 1, iters);
    irid_bz_offer(c, u, v, s);
}

/* Method 0: corners, face, edges. */
IRID_FN void irid_bz_solve_clip(irid_bz_dctx *c, real rad)
{
    real H[IRID_BZ_HN] = {IRID_R(0)}; /* all written by irid_bz_hnet; set so that GCC sees it */
    irid_bz_sub f0;
    f0.off = irid_v3_make(IRID_R(0), IRID_R(0), IRID_R(0));
    f0.rad = rad;
    irid_bz_corners(c);
    irid_bz_seed(c, IRID_BZ_NEWTON);
    irid_bz_hnet(&c->p, c->w, H);
    real hmin, hmax;
    const int nh = (2 * c->p.du + 1) * (2 * c->p.dv + 1);
    irid_clip_minmax(H, nh, &hmin, &hmax);
    irid_bz_level l = irid_bz_level_of(c, f0);
    if (hmin >= l.thr + l.slack)
        return; /* the whole patch is farther than the best so far */
    irid_clip_search s;
    irid_bz_face_search(c, H, f0, &s);
    for (int e = 0; e < 4; e++)
        irid_bz_edge_search(c, H, f0, e);
}

/* Method 1: Newton from the nearest control point's parameters only. */
IRID_FN void irid_bz_solve_seeded(irid_bz_dctx *c)
{
    irid_bz_corners(c);
    irid_bz_seed(c, IRID_BZ_SEED_ITERS);
}

/* Bernstein values only. */
IRID_FN void irid_bz_basis(int n, real t, real *b)
{
    real s = IRID_R(1) - t;
    b[0] = IRID_R(1);
    for (int r = 1; r <= n; r++) {
        b[r] = t * b[r - 1];
        for (int i = r - 1; i > 0; i--)
            b[i] = s * b[i] + t * b[i - 1];
        b[0] = s * b[0];
    }
}

/* Method 2: the best of an IRID_BZ_SAMPLES^2 grid, no polish. */
IRID_FN void irid_bz_solve_sampled(irid_bz_dctx *c)
{
    const int du = c->p.du, dv = c->p.dv, ns = IRID_BZ_SAMPLES;
    const real step = IRID_R(1) / (real)(ns - 1);
    real bv[IRID_BZ_SAMPLES * (IRID_BZ_MAXDEG + 1)], bu[IRID_BZ_MAXDEG + 1];
    for (int s = 0; s < ns; s++)
        irid_bz_basis(dv, (real)s * step, bv + s * (IRID_BZ_MAXDEG + 1));
    for (int si = 0; si < ns; si++) {
        real u = (real)si * step;
        irid_bz_basis(du, u, bu);
        real rx[IRID_BZ_MAXDEG + 1], ry[IRID_BZ_MAXDEG + 1], rz[IRID_BZ_MAXDEG + 1];
        for (int j = 0; j <= dv; j++) {
            rx[j] = ry[j] = rz[j] = IRID_R(0);
            for (int i = 0; i <= du; i++) {
                int a = i * (dv + 1) + j;
                rx[j] += bu[i] * c->p.x[a];
                ry[j] += bu[i] * c->p.y[a];
                rz[j] += bu[i] * c->p.z[a];
            }
        }
        for (int sj = 0; sj < ns; sj++) {
            const real *b = bv + sj * (IRID_BZ_MAXDEG + 1);
            irid_v3 s = irid_v3_make(IRID_R(0), IRID_R(0), IRID_R(0));
            for (int j = 0; j <= dv; j++)
                s = irid_v3_add(s, irid_v3_make(b[j] * rx[j], b[j] * ry[j], b[j] * rz[j]));
            irid_bz_offer(c, u, (real)sj * step, s);
        }
    }
}

/* Try patch p against the best so far. */
IRID_FN void irid_bz_try_patch(const irid_patchset *s, int p, irid_bz_best *best)
{
    IRID_GLOBAL const float *box = s->pbox + IRID_BOX_FLOATS * p;
    irid_v3 cp = irid_bz_box_centre(s, p);
    irid_bz_dctx c;
    c.w = irid_v3_sub(cp, best->q);
    c.has = best->patch >= 0;
    c.bs = irid_v3_add(irid_v3_sub(best->c, cp), best->s);
    c.br = best->r;
    c.found = 0;
    c.bu = c.bv = IRID_R(0);
    irid_bz_load(s, p, cp, &c.p);
    real r2 = IRID_R(0);
    for (int a = 0; a < (c.p.du + 1) * (c.p.dv + 1); a++)
        r2 = fmax(r2, c.p.x[a] * c.p.x[a] + c.p.y[a] * c.p.y[a] + c.p.z[a] * c.p.z[a]);
    irid_v3 ext = irid_v3_make((real)box[3] - (real)box[0], (real)box[4] - (real)box[1],
                               (real)box[5] - (real)box[2]);
    c.told = IRID_R(IRID_BZ_TOL_D) * irid_v3_len(ext);
#if IRID_BZ_METHOD == 1
    irid_bz_solve_seeded(&c);
#elif IRID_BZ_METHOD == 2
    irid_bz_solve_sampled(&c);
#else
    irid_bz_solve_clip(&c, sqrt(r2));
#endif
    if (c.found) {
        best->jet = 0;
        best->patch = p;
        best->u = c.bu;
        best->v = c.bv;
        best->c = cp;
        best->s = c.bs;
        best->r = c.br;
    }
}

/* Squared distance of the best so far (for pruning boxes). */
IRID_FN real irid_bz_best_d2(const irid_bz_best *b)
{
    return b->patch < 0 ? IRID_REAL_MAX : irid_v3_dot(b->r, b->r);
}

IRID_FN void irid_bz_best_init(irid_bz_best *b, irid_v3 q)
{
    irid_v3 zero = irid_v3_make(IRID_R(0), IRID_R(0), IRID_R(0));
    b->q = q;
    b->patch = -1;
    b->u = b->v = IRID_R(0);
    b->c = b->s = b->r = zero;
    b->jet = 0;
}

/* The full result for the winning candidate: point, distance, normal, side. */
IRID_FN irid_bz_dist irid_bz_finish(const irid_patchset *s, const irid_bz_best *b)
{
    irid_bz_dist r;
    r.patch = b->patch;
    r.u = b->u;
    r.v = b->v;
    r.normal_undefined = 1;
    r.side = 0;
    r.point = b->q;
    r.normal = irid_v3_make(IRID_R(0), IRID_R(0), IRID_R(0));
    r.dist = IRID_REAL_MAX;
    if (b->patch < 0)
        return r;
    irid_v3 cp = irid_bz_box_centre(s, b->patch);
    if (b->jet) { /* a converged seeded answer: no polish, no evaluation */
        irid_v3 rel = b->r;
        r.dist = irid_v3_len(rel);
        r.point = irid_v3_add(cp, b->j.s);
        irid_v3 n = irid_v3_cross(b->j.su, b->j.sv);
        real ln = irid_v3_len(n);
        if (ln > IRID_R(1e-5) * irid_v3_len(b->j.su) * irid_v3_len(b->j.sv) && ln > IRID_R(0)) {
            r.normal = irid_v3_scale(n, IRID_R(1) / ln);
            r.normal_undefined = 0;
        } else {
            irid_bz_patch pp;
            irid_bz_load(s, b->patch, cp, &pp);
            r.normal = irid_bz_normal(&pp, r.u, r.v, &r.normal_undefined);
        }
        real side = -irid_v3_dot(rel, r.normal);
        r.side = side > IRID_R(0) ? 1 : side < IRID_R(0) ? -1 : 0;
        return r;
    }
    irid_bz_dctx c;
    irid_bz_load(s, b->patch, cp, &c.p);
    c.w = irid_v3_sub(cp, b->q);
    c.has = 1;
    c.bs = b->s;
    c.br = b->r;
    c.bu = b->u;
    c.bv = b->v;
    c.found = 0;
    c.told = IRID_R(0);
    if (IRID_BZ_FINAL_NEWTON > 0) {
        /* Taken as it comes: the polish only keeps steps that approach Q or
         * (for Newton on a convex h) shrink the gradient, where comparing
         * the two distances would be below their rounding. */
        real u = b->u, v = b->v;
        irid_bz_polish(&c, &u, &v, 1, 1, IRID_BZ_FINAL_NEWTON);
        c.bu = u;
        c.bv = v;
    }
    r.u = c.bu;
    r.v = c.bv;
    irid_bz_jet j = irid_bz_eval(&c.p, r.u, r.v);
    irid_v3 rel = irid_v3_add(j.s, c.w); /* S - Q */
    r.dist = irid_v3_len(rel);
    r.point = irid_v3_add(cp, j.s);
    r.normal = irid_bz_normal(&c.p, r.u, r.v, &r.normal_undefined);
    real side = -irid_v3_dot(rel, r.normal);
    r.side = side > IRID_R(0) ? 1 : side < IRID_R(0) ? -1 : 0;
    return r;
}

/* Distance from q to the patch set, through the BVH when b has nodes, else
 * over every patch (brute force). */
IRID_FN irid_bz_dist irid_bz_distance(const irid_patchset *s, const irid_bvh *b, irid_v3 q)
{
    irid_bz_best best;
    irid_bz_best_init(&best, q);
    if (b->nodes > 0) {
        irid_bvh_iter it;
        irid_bvh_point_begin(&it, b, q);
        int p;
        while ((p = irid_bvh_point_next(&it, b, q, irid_bz_best_d2(&best))) >= 0)
            if (irid_box_dist2(s->pbox + IRID_BOX_FLOATS * p, q) <= irid_bz_best_d2(&best))
                irid_bz_try_patch(s, p, &best);
    } else {
        for (int p = 0; p < s->count; p++)
            if (irid_box_dist2(s->pbox + IRID_BOX_FLOATS * p, q) <= irid_bz_best_d2(&best))
                irid_bz_try_patch(s, p, &best);
    }
    return irid_bz_finish(s, &best);
}

/* ------------------------------------------------- seeded queries (march)
 * Along a marched ray consecutive query points are a step apart, so the
 * previous answer (patch, u, v) is a good start for the next one.  The hint
 * is refined by Newton descent on its patch alone (IRID_BZ_HINT_ITERS
 * safeguarded steps, irid_bz_polish); it is accepted when the descent
 * converged to an interior local minimum closer than the caller's radius
 * rmax (the renderer passes the shell's softness: only there does the
 * density need the distance, and a thin shell is where the closest point
 * moves continuously; farther, where the march skips by the distance, an
 * overestimate from a wrong basin could skip past the surface):
 * |S - Q| < rmax, u and v strictly inside (0, 1),
 * S - Q orthogonal to S_u and S_v to within IRID_BZ_HINT_COS (cosine of the
 * angle), and a positive definite Hessian of |S - Q|^2.  Otherwise, when
 * the descent reached the patch's boundary (the closest point moved to a
 * neighbour, or to an edge) or did not converge, Bezier clipping from
 * scratch (irid_bz_distance) answers instead and its result becomes the next
 * hint.  IRID_BZ_HINT_VERIFY = 1 also runs the BVH over every other patch
 * with the accepted distance as the pruning bound, each by Bezier clipping:
 * the result is then the global minimum again (as from scratch) unless the
 * hint's patch has a second, nearer basin; = 0 trusts the hint (a patch
 * seen from the same side of the surface as the step before rarely changes
 * basin within one step).  bench/ measures both against clipping from
 * scratch, in speed and in error. */
#ifndef IRID_BZ_HINT_ITERS
#define IRID_BZ_HINT_ITERS 4
#endif
#ifndef IRID_BZ_HINT_COS
#define IRID_BZ_HINT_COS 1e-3
#endif
#ifndef IRID_BZ_HINT_VERIFY
#define IRID_BZ_HINT_VERIFY 0
#endif
/* a seeded descent stops once a Newton step moves both parameters by less
 * than this (a few units of the precision: the step is then rounding) */
#ifndef IRID_BZ_HINT_STOP
#define IRID_BZ_HINT_STOP IRID_R(1e-4)
#endif

/* The last jet a seeded answer's descent kept (evaluated, not a trial it
 * rejected), for the next query from that answer: the point moved, the
 * patch did not, so the first Newton step there needs no new evaluation.
 * It belongs to the answer on `patch` at (u, v) (the first-order step past
 * the jet, at most IRID_BZ_HINT_STOP in each parameter, included), and was
 * evaluated at (ju, jv); patch -1: none. */
typedef struct irid_bz_jcache {
    int patch;
    real u, v, ju, jv;
    irid_bz_jet j;
} irid_bz_jcache;

typedef struct irid_bz_hint {
    int patch; /* -1: no hint (the first query of a ray) */
    real u, v;
    int accepted; /* statistics: queries answered from the hint */
    int fallback; /* and by clipping from scratch */
    irid_bz_jcache jc; /* used only while patch, u and v are its own */
} irid_bz_hint;

IRID_FN void irid_bz_hint_init(irid_bz_hint *h)
{
    h->patch = -1;
    h->u = h->v = IRID_R(0.5);
    h->accepted = h->fallback = 0;
    h->jc.patch = -1;
}

/* The best so far: patch p at (u, v), its converged jet j there (point
 * j.s - relative to its box centre cp) and S - Q = r. */
IRID_FN void irid_bz_best_take(irid_bz_best *best, int p, real u, real v, irid_v3 cp, const irid_bz_jet *j,
                               irid_v3 r)
{
    best->patch = p;
    best->u = u;
    best->v = v;
    best->c = cp;
    best->s = j->s;
    best->r = r;
    best->jet = 1;
    best->j = *j;
}

/* Newton on patch p from (u, v), IRID_BZ_HINT_ITERS safeguarded steps
 * (iters more where the start is a hand-over's guess): 1 and the best set
 * when accepted (see above); 2 when the descent ended on the patch's
 * boundary, with that point's (u, v) in *ou, *ov and its S - Q in *orr;
 * 0 otherwise (not converged, beyond rmax, not a minimum). */
/* (jin, when not 0 and its own for (p, u, v), saves the first evaluation:
 * the descent starts where its jet was evaluated; jout, when not 0, gets
 * the accepted answer's cache) */
IRID_FN int irid_bz_newton_on_c(const irid_patchset *s, int p, real u, real v, int iters, real rmax,
                                irid_bz_best *best, real *ou, real *ov, const irid_bz_jcache *jin,
                                irid_bz_jcache *jout)
{
    irid_v3 cp = irid_bz_box_centre(s, p);
    irid_bz_dctx c;
    c.w = irid_v3_sub(cp, best->q);
    c.has = 0;
    c.found = 0;
    c.told = IRID_R(0);
    c.bu = c.bv = IRID_R(0);
    irid_bz_load(s, p, cp, &c.p);
    irid_bz_jet j, je;
    real eu, ev;
    const irid_bz_jet *j0 = 0;
    if (jin && jin->patch == p && jin->u == u && jin->v == v) {
        j0 = &jin->j;
        u = jin->ju;
        v = jin->jv;
    }
    irid_bz_polish_from(&c, &u, &v, 1, 1, iters, IRID_BZ_HINT_STOP, &j, j0, &je, &eu, &ev);
    *ou = u;
    *ov = v;
    if (!(u > IRID_R(0) && u < IRID_R(1) && v > IRID_R(0) && v < IRID_R(1)))
        return 2; /* at the boundary: the closest point may be on a neighbour */
    irid_v3 r = irid_v3_add(j.s, c.w); /* S - Q */
    real rr = irid_v3_dot(r, r);
    if (!(rr < rmax * rmax))
        return 0; /* outside the radius where hints are trusted */
    real gu = irid_v3_dot(j.su, r), gv = irid_v3_dot(j.sv, r);
    real auu = irid_v3_dot(j.su, j.su), avv = irid_v3_dot(j.sv, j.sv);
    const real c2 = IRID_R(IRID_BZ_HINT_COS) * IRID_R(IRID_BZ_HINT_COS);
    if (gu * gu > c2 * auu * rr || gv * gv > c2 * avv * rr)
        return 0; /* not converged */
    real huu = auu + irid_v3_dot(j.suu, r), hvv = avv + irid_v3_dot(j.svv, r),
         huv = irid_v3_dot(j.su, j.sv) + irid_v3_dot(j.suv, r);
    if (!(huu > IRID_R(0) && hvv > IRID_R(0) && huu * hvv - huv * huv > IRID_R(0)))
        return 0; /* a saddle or a maximum, not a minimum */
    irid_bz_best_take(best, p, u, v, cp, &j, r);
    if (jout) {
        jout->patch = p;
        jout->u = u;
        jout->v = v;
        jout->ju = eu;
        jout->jv = ev;
        jout->j = je;
    }
    return 1;
}

IRID_FN int irid_bz_newton_on(const irid_patchset *s, int p, real u, real v, int iters, real rmax,
                              irid_bz_best *best, real *ou, real *ov)
{
    return irid_bz_newton_on_c(s, p, u, v, iters, rmax, best, ou, ov, 0, 0);
}

/* Newton from the hint on its patch; 1 and the best set when accepted. */
IRID_FN int irid_bz_hint_newton(const irid_patchset *s, const irid_bz_hint *h, real rmax,
                                irid_bz_best *best)
{
    real u, v;
    return irid_bz_newton_on(s, h->patch, h->u, h->v, IRID_BZ_HINT_ITERS, rmax, best, &u, &v) == 1;
}

/* ------------------------------------------------------------ hand-over
 * Where a seeded descent ends on an edge of its patch, the closest point has
 * usually moved onto the neighbouring patch (pieces of one split patch, or
 * patches that share an edge).  With a table of edge neighbours
 * (host/geom/patch_pieces.h: per patch and edge e = 0 (u = 0), 1 (u = 1),
 * 2 (v = 0), 3 (v = 1), 4 * neighbour + its edge, or -1), the descent moves
 * over: it restarts on the neighbour at the point of the shared edge nearest
 * (along the edge's chord) to where it stopped, up to IRID_BZ_HANDOVERS
 * times.  A descent that ends on the very edge it came over, or on an edge
 * where the surface ends, has its answer on that edge: it is polished along
 * the edge (the other parameter held) and accepted when that converged (a
 * crease between two patches, or the rim of an open surface); a polish that
 * runs along the edge into a corner moves over to the neighbour across the
 * other edge at that corner, where the rim or crease goes on (a long rim cut
 * into pieces: on the long-strip beetle these were nearly all of the
 * queries that fell back to clipping).  Anything else (a corner of the
 * surface, no convergence, no neighbour table) falls back to clipping from
 * scratch as before. */
#ifndef IRID_BZ_HANDOVERS
#define IRID_BZ_HANDOVERS 3
#endif

/* The edge of (u, v) on the boundary that the descent pushes across: the
 * free descent step from there, weighted by the tangents' lengths, picks
 * between two edges at a corner.  -1 when it is not on the boundary. */
IRID_FN int irid_bz_exit_edge(const irid_bz_dctx *c, real u, real v)
{
    int bu = u <= IRID_R(0) ? 0 : u >= IRID_R(1) ? 1 : -1;
    int bv = v <= IRID_R(0) ? 2 : v >= IRID_R(1) ? 3 : -1;
    if (bu < 0 || bv < 0)
        return bu >= 0 ? bu : bv;
    irid_bz_jet j = irid_bz_eval(&c->p, u, v);
    real du, dv;
    irid_bz_descent_step(&j, irid_v3_add(j.s, c->w), 1, 1, &du, &dv);
    real pu = (bu == 0 ? -du : du) * sqrt(irid_v3_dot(j.su, j.su));
    real pv = (bv == 2 ? -dv : dv) * sqrt(irid_v3_dot(j.sv, j.sv));
    return pu >= pv ? bu : bv;
}

/* Polish along edge e of the loaded patch from (u, v) and accept the point
 * when converged along the edge and within rmax (1, best set); 2 when the
 * polish ran into an end of the edge (a corner of the patch), with that
 * corner's (u, v) in *ou, *ov; 0 otherwise. */
IRID_FN int irid_bz_edge_answer(const irid_patchset *s, int p, irid_bz_dctx *c, int e, real u, real v,
                                real rmax, irid_bz_best *best, real *ou, real *ov)
{
    int fu = e >= 2, fv = e < 2;
    if (e == 0)
        u = IRID_R(0);
    else if (e == 1)
        u = IRID_R(1);
    else if (e == 2)
        v = IRID_R(0);
    else
        v = IRID_R(1);
    irid_bz_jet j;
    irid_bz_polish_j(c, &u, &v, fu, fv, IRID_BZ_HINT_ITERS, IRID_BZ_HINT_STOP, &j);
    *ou = u;
    *ov = v;
    real along = fu ? u : v;
    if (!(along > IRID_R(0) && along < IRID_R(1)))
        return 2; /* run into a corner: the edge may go on in a neighbour */
    irid_v3 r = irid_v3_add(j.s, c->w);
    real rr = irid_v3_dot(r, r);
    if (!(rr < rmax * rmax))
        return 0;
    irid_v3 t = fu ? j.su : j.sv;
    real g = irid_v3_dot(t, r), tt = irid_v3_dot(t, t);
    const real c2 = IRID_R(IRID_BZ_HINT_COS) * IRID_R(IRID_BZ_HINT_COS);
    /* converged along the edge */
    if (!(g * g <= c2 * tt * rr))
        return 0;
    irid_bz_best_take(best, p, u, v, irid_bz_box_centre(s, p), &j, r);
    return 1;
}

/* Seeded Newton with hand-over (see above); 1 and the best set when an
 * answer was accepted. */
IRID_FN int irid_bz_hint_handover_c(const irid_patchset *s, const irid_bz_hint *h, real rmax,
                                    IRID_GLOBAL const int *nbr, irid_bz_best *best, irid_bz_jcache *jout)
{
    int p = h->patch, came = -1;
    real u = h->u, v = h->v;
    for (int k = 0; k <= IRID_BZ_HANDOVERS; k++) {
        real bu, bv;
        int r = irid_bz_newton_on_c(s, p, u, v, k == 0 ? IRID_BZ_HINT_ITERS : 2 * IRID_BZ_HINT_ITERS, rmax,
                                    best, &bu, &bv, k == 0 ? &h->jc : 0, jout);
        if (r == 1)
            return 1;
        if (r != 2)
            return 0;
        irid_v3 cp = irid_bz_box_centre(s, p);
        irid_bz_dctx c;
        c.w = irid_v3_sub(cp, best->q);
        c.has = 0;
        c.found = 0;
        c.told = IRID_R(0);
        c.bu = c.bv = IRID_R(0);
        irid_bz_load(s, p, cp, &c.p);
        int e = irid_bz_exit_edge(&c, bu, bv);
        int code = nbr[4 * p + e];
        if (e == came || code < 0) { /* back over the seam it crossed, or the rim */
            real cu, cv;
            int ea = irid_bz_edge_answer(s, p, &c, e, bu, bv, rmax, best, &cu, &cv);
            if (ea != 2)
                return ea;
            /* run along the edge into a corner: where the edge goes on in the
             * neighbour across the other edge there (a rim or a crease cut
             * into pieces), the descent moves over to it from that corner */
            int e2 = e < 2 ? (cv <= IRID_R(0) ? 2 : 3) : (cu <= IRID_R(0) ? 0 : 1);
            e = e2;
            code = nbr[4 * p + e2];
            bu = cu;
            bv = cv;
            if (e2 == came || code < 0)
                return 0; /* a corner of the surface, or back where it came from */
        }
        if (k == IRID_BZ_HANDOVERS)
            return 0;
        /* onto the neighbour: the point of its edge f nearest to where the
         * descent stopped, along the edge's chord */
        irid_v3 sb = irid_v3_add(cp, irid_bz_eval(&c.p, bu, bv).s);
        int q = code >> 2, f = code & 3;
        irid_v3 cq = irid_bz_box_centre(s, q);
        irid_bz_patch pq;
        irid_bz_load(s, q, cq, &pq);
        int a0 = f == 1 ? pq.du * (pq.dv + 1) : f == 3 ? pq.dv : 0;
        int a1 = f == 0 ? pq.dv : f == 2 ? pq.du * (pq.dv + 1) : pq.du * (pq.dv + 1) + pq.dv;
        irid_v3 e0 = irid_v3_make(pq.x[a0], pq.y[a0], pq.z[a0]);
        irid_v3 e1 = irid_v3_make(pq.x[a1], pq.y[a1], pq.z[a1]);
        irid_v3 ch = irid_v3_sub(e1, e0);
        real cc = irid_v3_dot(ch, ch);
        real t = cc > IRID_R(0) ? irid_clamp01(irid_v3_dot(irid_v3_sub(irid_v3_sub(sb, cq), e0), ch) / cc)
                                : IRID_R(0.5);
        u = f == 0 ? IRID_R(0) : f == 1 ? IRID_R(1) : t;
        v = f == 2 ? IRID_R(0) : f == 3 ? IRID_R(1) : t;
        p = q;
        came = f;
    }
    return 0;
}

IRID_FN int irid_bz_hint_handover(const irid_patchset *s, const irid_bz_hint *h, real rmax,
                                  IRID_GLOBAL const int *nbr, irid_bz_best *best)
{
    return irid_bz_hint_handover_c(s, h, rmax, nbr, best, 0);
}

/* The distance from q, seeded by and updating the hint (see above); nbr,
 * when not 0, the patches' edge neighbours for the hand-over. */
IRID_FN irid_bz_dist irid_bz_distance_hinted_nbr(const irid_patchset *s, const irid_bvh *b, irid_v3 q,
                                                 real rmax, irid_bz_hint *h, IRID_GLOBAL const int *nbr)
{
    irid_bz_best best;
    irid_bz_best_init(&best, q);
    irid_bz_dist r;
    int ok = 0;
    irid_bz_jcache jc;
    jc.patch = -1;
    if (h->patch >= 0)
        ok = nbr ? irid_bz_hint_handover_c(s, h, rmax, nbr, &best, &jc) : irid_bz_hint_newton(s, h, rmax, &best);
    if (ok) {
#if IRID_BZ_HINT_VERIFY
        const int hp = best.patch;
        if (b->nodes > 0) {
            irid_bvh_iter it;
            irid_bvh_point_begin(&it, b, q);
            int p;
            while ((p = irid_bvh_point_next(&it, b, q, irid_bz_best_d2(&best))) >= 0)
                if (p != hp && irid_box_dist2(s->pbox + IRID_BOX_FLOATS * p, q) <= irid_bz_best_d2(&best))
                    irid_bz_try_patch(s, p, &best);
        } else {
            for (int p = 0; p < s->count; p++)
                if (p != hp && irid_box_dist2(s->pbox + IRID_BOX_FLOATS * p, q) <= irid_bz_best_d2(&best))
                    irid_bz_try_patch(s, p, &best);
        }
#endif
        r = irid_bz_finish(s, &best);
        h->accepted++;
    } else {
        r = irid_bz_distance(s, b, q);
        h->fallback++;
    }
    h->patch = r.patch;
    h->u = r.u;
    h->v = r.v;
    h->jc = jc; /* its own only if the answer is the one it was kept for */
    return r;
}

/* The distance from q, seeded by and updating the hint (see above). */
IRID_FN irid_bz_dist irid_bz_distance_hinted(const irid_patchset *s, const irid_bvh *b, irid_v3 q,
                                             real rmax, irid_bz_hint *h)
{
    return irid_bz_distance_hinted_nbr(s, b, q, rmax, h, 0);
}

#endif /* IRID_BEZIER_DISTANCE_H */
