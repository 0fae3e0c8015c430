/* irid: test_bezier_nets -- the shared Bezier headers compiled on the host
 * in double, against independent formulas written here, and the host BVH:
 *   - Bernstein values and derivatives (kernels/bezier.h) against
 *     C(n,i) t^i (1-t)^(n-i) and its differentiated form, n = 1..7;
 *   - de Casteljau segments and halves against the original curve;
 *   - the squared-distance net (kernels/bezier_distance.h) evaluated as a
 *     degree 2N x 2M Bernstein surface equals |S - C|^2 + 2 (C - Q).(S - C);
 *   - its differences are the corrected eq. 18 of the paper (the
 *     correction is read in docs/physics.md, "Point-to-surface distance"),
 *     summed here term by term:
 *       A_ij = N sum_{k+n=i, l+m=j} (P_{k+1,l} - P_kl).(P_nm - Q)
 *              C(N-1,k) C(N,n) C(M,l) C(M,m) / (C(2N-1,i) C(2M,j)),
 *     and the edge rows are the corrected eq. 13;
 *   - the clip intervals (kernels/bezier_clip.h) against the lower hull
 *     sampled densely;
 *   - the BVH (host/geom/bvh.c) passes its structural check, honours the depth
 *     cap and the margin, and the kernels' traversal (kernels/bvh.h) hands
 *     out every patch whose box is within the bound, once, and finds the
 *     first entry of a ray into a leaf box.
 * Tolerances: 1e-12 relative for algebraic identities in double. */
#define IRID_BZ_GENERAL 7
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "kernels/bezier_distance.h"
#include "kernels/bezier_intersect.h"
#include "geom/bvh.h" /* host/bvh.h: the build */
#include "harness.h"
#include "geom/patches.h"
#include "ref/rng.h"

static uint64_t rng = 0xA4093822299F31D0ULL;
static double unit(void) { return ref_xorshift_unit(&rng); }
static double sym(void) { return 2.0 * unit() - 1.0; }

static double C(int n, int k)
{
    if (k < 0 || k > n)
        return 0;
    double r = 1;
    for (int i = 1; i <= k; i++)
        r = r * (n - k + i) / i;
    return r;
}
static double B(int n, int i, double t)
{
    if (i < 0 || i > n)
        return 0;
    return C(n, i) * pow(t, i) * pow(1 - t, n - i);
}

static void test_basis(void)
{
    double worst = 0;
    for (int n = 1; n <= 7; n++)
        for (int s = 0; s <= 10; s++) {
            double t = s / 10.0, b[16], db[16], ddb[16];
            irid_bz_basis2(n, t, b, db, ddb);
            for (int i = 0; i <= n; i++) {
                double want = B(n, i, t);
                double dwant = n * (B(n - 1, i - 1, t) - B(n - 1, i, t));
                double ddwant = n >= 2 ? n * (n - 1) * (B(n - 2, i - 2, t) - 2 * B(n - 2, i - 1, t) + B(n - 2, i, t)) : 0;
                worst = fmax(worst, fabs(b[i] - want) + fabs(db[i] - dwant) / n + fabs(ddb[i] - ddwant) / (n * n));
            }
        }
    CHECK(worst < 1e-12, "Bernstein basis and derivatives match the explicit formula (worst %.3g)", worst);
    CHECK(irid_bz_binom(14, 7) == 3432.0 && irid_bz_binom(7, 0) == 1.0, "binomials");
}

static double curve_explicit(const double *c, int n, double t)
{
    double s = 0;
    for (int i = 0; i <= n; i++)
        s += c[i] * B(n, i, t);
    return s;
}

static void test_subdivision(void)
{
    double worst = 0;
    for (int trial = 0; trial < 200; trial++) {
        int n = 1 + trial % 14;
        double c[16], seg[16], a = unit(), b = unit();
        if (a > b) {
            double x = a;
            a = b;
            b = x;
        }
        for (int i = 0; i <= n; i++)
            seg[i] = c[i] = sym();
        irid_bz_segment(seg, n, 1, a, b);
        for (int s = 0; s <= 8; s++) {
            double x = s / 8.0;
            worst = fmax(worst, fabs(curve_explicit(seg, n, x) - curve_explicit(c, n, a + x * (b - a))));
            worst = fmax(worst, fabs(irid_bz_curve_eval(c, n, 1, x) - curve_explicit(c, n, x)));
        }
    }
    CHECK(worst < 1e-12, "de Casteljau segments reproduce the curve (worst %.3g)", worst);
    /* halves of a net, both directions */
    double net[7 * 5], right[7 * 5];
    for (int k = 0; k < 35; k++)
        net[k] = right[k] = sym();
    double orig[35];
    memcpy(orig, net, sizeof orig);
    irid_bz_net_halve(net, right, 6, 4, 1);
    double e = 0;
    for (int i = 0; i <= 6; i++)
        for (int s = 0; s <= 4; s++) {
            double x = s / 4.0;
            e = fmax(e, fabs(curve_explicit(net + 5 * i, 4, x) - curve_explicit(orig + 5 * i, 4, 0.5 * x)));
            e = fmax(e, fabs(curve_explicit(right + 5 * i, 4, x) - curve_explicit(orig + 5 * i, 4, 0.5 + 0.5 * x)));
        }
    CHECK(e < 1e-12, "net halves along v (worst %.3g)", e);
}

/* Value of a degree nu x nv scalar net at (u, v), explicitly. */
static double net_eval(const double *net, int nu, int nv, double u, double v)
{
    double s = 0;
    for (int i = 0; i <= nu; i++)
        for (int j = 0; j <= nv; j++)
            s += net[i * (nv + 1) + j] * B(nu, i, u) * B(nv, j, v);
    return s;
}

static void test_distance_nets(void)
{
    double worst_h = 0, worst_gu = 0, worst_gv = 0, worst_edge = 0;
    for (int trial = 0; trial < 40; trial++) {
        int N = 1 + trial % 7, M = 1 + (trial / 7) % 7;
        irid_bz_dctx c;
        memset(&c, 0, sizeof c);
        c.p.du = N;
        c.p.dv = M;
        double P[64][3], Q[3] = {2 * sym(), 2 * sym(), 2 * sym()}, Cc[3] = {0.1, -0.2, 0.3};
        for (int a = 0; a < (N + 1) * (M + 1); a++) {
            for (int k = 0; k < 3; k++)
                P[a][k] = sym();
            c.p.x[a] = P[a][0] - Cc[0];
            c.p.y[a] = P[a][1] - Cc[1];
            c.p.z[a] = P[a][2] - Cc[2];
        }
        c.w = irid_v3_make(Cc[0] - Q[0], Cc[1] - Q[1], Cc[2] - Q[2]);
        double H[IRID_BZ_HN];
        irid_bz_hnet(&c.p, c.w, H);
        double scale = 0;
        for (int k = 0; k < (2 * N + 1) * (2 * M + 1); k++)
            scale = fmax(scale, fabs(H[k]));
        /* (a) the net is h^ */
        for (int s = 0; s < 6; s++) {
            double u = unit(), v = unit(), S[3] = {0, 0, 0};
            for (int i = 0; i <= N; i++)
                for (int j = 0; j <= M; j++)
                    for (int k = 0; k < 3; k++)
                        S[k] += P[i * (M + 1) + j][k] * B(N, i, u) * B(M, j, v);
            double hh = 0;
            for (int k = 0; k < 3; k++)
                hh += (S[k] - Cc[k]) * (S[k] - Cc[k]) + 2 * (Cc[k] - Q[k]) * (S[k] - Cc[k]);
            worst_h = fmax(worst_h, fabs(net_eval(H, 2 * N, 2 * M, u, v) - hh) / (scale + 1));
        }
        /* (b) eq. 18 term by term, for g_u and (by symmetry) g_v */
        for (int i = 0; i <= 2 * N - 1; i++)
            for (int j = 0; j <= 2 * M; j++) {
                double A = 0;
                for (int k = 0; k <= N - 1; k++)
                    for (int l = 0; l <= M; l++)
                        for (int n = 0; n <= N; n++)
                            for (int mm = 0; mm <= M; mm++) {
                                if (k + n != i || l + mm != j)
                                    continue;
                                double dot = 0;
                                for (int q = 0; q < 3; q++)
                                    dot += (P[(k + 1) * (M + 1) + l][q] - P[k * (M + 1) + l][q]) *
                                           (P[n * (M + 1) + mm][q] - Q[q]);
                                A += dot * C(N - 1, k) * C(N, n) * C(M, l) * C(M, mm) / (C(2 * N - 1, i) * C(2 * M, j));
                            }
                A *= N;
                double fromH = N * (H[(i + 1) * (2 * M + 1) + j] - H[i * (2 * M + 1) + j]);
                worst_gu = fmax(worst_gu, fabs(A - fromH) / (scale + 1));
            }
        for (int i = 0; i <= 2 * N; i++)
            for (int j = 0; j <= 2 * M - 1; j++) {
                double A = 0;
                for (int k = 0; k <= N; k++)
                    for (int l = 0; l <= M - 1; l++)
                        for (int n = 0; n <= N; n++)
                            for (int mm = 0; mm <= M; mm++) {
                                if (k + n != i || l + mm != j)
                                    continue;
                                double dot = 0;
                                for (int q = 0; q < 3; q++)
                                    dot += (P[k * (M + 1) + l + 1][q] - P[k * (M + 1) + l][q]) *
                                           (P[n * (M + 1) + mm][q] - Q[q]);
                                A += dot * C(N, k) * C(N, n) * C(M - 1, l) * C(M, mm) / (C(2 * N, i) * C(2 * M - 1, j));
                            }
                A *= M;
                double fromH = M * (H[i * (2 * M + 1) + j + 1] - H[i * (2 * M + 1) + j]);
                worst_gv = fmax(worst_gv, fabs(A - fromH) / (scale + 1));
            }
        /* (c) eq. 13 on the edge curve v = 0 (control points P_{i,0}) */
        for (int i = 0; i <= 2 * N - 1; i++) {
            double A = 0;
            for (int k = 0; k <= N - 1; k++) {
                int l = i - k;
                if (l < 0 || l > N)
                    continue;
                double dot = 0;
                for (int q = 0; q < 3; q++)
                    dot += (P[(k + 1) * (M + 1)][q] - P[k * (M + 1)][q]) * (P[l * (M + 1)][q] - Q[q]);
                A += N * dot * C(N - 1, k) * C(N, l) / C(2 * N - 1, i);
            }
            double fromH = N * (H[(i + 1) * (2 * M + 1)] - H[i * (2 * M + 1)]);
            worst_edge = fmax(worst_edge, fabs(A - fromH) / (scale + 1));
        }
    }
    CHECK(worst_h < 1e-12, "the H net evaluates to h^ (worst %.3g)", worst_h);
    CHECK(worst_gu < 1e-12, "N (H_{i+1,j} - H_ij) is the corrected eq. 18 g_u net (worst %.3g)", worst_gu);
    CHECK(worst_gv < 1e-12, "M (H_{i,j+1} - H_ij) is the g_v net (worst %.3g)", worst_gv);
    CHECK(worst_edge < 1e-12, "the edge row differences are the corrected eq. 13 (worst %.3g)", worst_edge);
}

/* Lower hull of points (i/n, y_i) at x: min over segments spanning x. */
static double lower_hull_at(const double *y, int n, double x)
{
    double best = INFINITY;
    for (int i = 0; i <= n; i++)
        for (int j = i; j <= n; j++) {
            double xi = (double)i / n, xj = (double)j / n;
            if (x < xi - 1e-15 || x > xj + 1e-15)
                continue;
            double val = j == i ? y[i] : y[i] + (y[j] - y[i]) * (x - xi) / (xj - xi);
            best = fmin(best, val);
        }
    return best;
}

static void test_clip_intervals(void)
{
    double a = -1, b = -1;
    double y1[2] = {1, -1};
    CHECK(irid_clip_hull_below(y1, 1, 1, 0, &a, &b) && fabs(a - 0.5) < 1e-15 && b == 1, "[1, -1]: [%g, %g]", a, b);
    double y2[3] = {1, 2, 1};
    CHECK(!irid_clip_hull_below(y2, 2, 1, 0, &a, &b), "all above: empty");
    double y3[4] = {1, -1, -1, 1};
    CHECK(irid_clip_hull_below(y3, 3, 1, 0, &a, &b) && fabs(a - 1.0 / 6) < 1e-15 && fabs(b - 5.0 / 6) < 1e-15,
          "[1, -1, -1, 1]: [%g, %g]", a, b);
    int bad = 0;
    for (int trial = 0; trial < 400; trial++) {
        int n = 1 + trial % 14;
        double y[16];
        for (int i = 0; i <= n; i++)
            y[i] = sym() + 0.3;
        int got = irid_clip_hull_below(y, n, 1, 0, &a, &b);
        /* dense sampling of the independent lower hull */
        double lo = 2, hi = -1;
        for (int s = 0; s <= 4000; s++) {
            double x = s / 4000.0;
            if (lower_hull_at(y, n, x) <= 0) {
                lo = fmin(lo, x);
                hi = fmax(hi, x);
            }
        }
        int want = hi >= lo;
        if (got != want || (got && (a > lo + 1e-12 || b < hi - 1e-12 || a < lo - 2.5e-4 || b > hi + 2.5e-4)))
            bad++;
    }
    CHECK(bad == 0, "hull intervals contain and match the sampled lower hull (%d bad of 400)", bad);
    /* the band version keeps a root: f = (x - 0.3)(x - 0.7) as a quadratic */
    double lo3[3] = {0.21, -0.29, 0.21}, hi3[3] = {0.21, -0.29, 0.21};
    a = 0;
    b = 1;
    CHECK(irid_clip_band(lo3, hi3, 2, -1e-12, 1e-12, &a, &b) && a <= 0.3 && b >= 0.7, "band keeps both roots [%g, %g]",
          a, b);
}

static void test_bvh(void)
{
    irid_err err;
    irid_patch_model m;
    irid_patches_init(&m);
    CHECK(irid_patches_synthetic("random:1000:5", &m, &err) == 0, "random model: %s", err.msg);
    irid_patch_buffers pb;
    CHECK(irid_patches_to_buffers(&m, &pb, &err) == 0, "buffers");
    irid_bvh_data bv;
    CHECK(irid_bvh_build(pb.pbox, pb.count, 0.0, &bv, &err) == 0, "build: %s", err.msg);
    CHECK(irid_bvh_validate(&bv, pb.pbox, pb.count, &err) == 0, "valid: %s", err.msg);
    CHECK(bv.depth <= IRID_BVH_MAX_DEPTH && bv.depth >= 9, "depth %d of 1000 patches", bv.depth);
    CHECK(irid_bvh_bytes(&bv) <= 68 * (size_t)pb.count, "BVH bytes per patch %.1f", (double)irid_bvh_bytes(&bv) / pb.count);
    /* traversal: with a bound, every patch whose box is within it, once */
    irid_bvh b = irid_bvh_make(bv.box, bv.link, bv.prim, bv.nodes);
    int bad = 0, bad_spans = 0, nspan_q = 0, nwidened = 0, *seen = calloc((size_t)pb.count, sizeof(int));
    for (int trial = 0; trial < 50 && seen; trial++) {
        irid_v3 q = irid_v3_make(40 * unit() - 4, 40 * unit() - 4, 2 * sym());
        double r2 = trial % 5 == 0 ? INFINITY : 4 * unit() * unit();
        memset(seen, 0, sizeof(int) * (size_t)pb.count);
        irid_bvh_iter it;
        irid_bvh_point_begin(&it, &b, q);
        int p;
        while ((p = irid_bvh_point_next(&it, &b, q, r2)) >= 0)
            bad += seen[p]++ != 0;
        for (int k = 0; k < pb.count; k++)
            bad += (irid_box_dist2(pb.pbox + 6 * k, q) <= r2) && !seen[k];
        /* rays */
        irid_v3 o = irid_v3_make(40 * unit() - 4, 40 * unit() - 4, 3), d = irid_v3_make(sym(), sym(), -1);
        irid_ray ray = irid_ray_make(o, d);
        double tb = trial % 3 ? 2 + 3 * unit() : INFINITY;
        memset(seen, 0, sizeof(int) * (size_t)pb.count);
        irid_bvh_ray_begin(&it, &b, &ray, 0, tb);
        while ((p = irid_bvh_ray_next(&it, &b, &ray, 0, tb)) >= 0)
            bad += seen[p]++ != 0;
        for (int k = 0; k < pb.count; k++) {
            double te;
            bad += irid_box_ray(pb.pbox + 6 * k, &ray, 0, tb, &te) && !seen[k];
        }
        /* the ray's leaf spans give the first entry into any leaf box (against
         * every leaf) from any later start; widened spans (more than
         * IRID_BVH_SPANS disjoint ones) may answer earlier, never later */
        irid_bvh_spans sp;
        irid_bvh_spans_make(&sp, &b, &ray, 0, tb);
        nwidened += sp.widened;
        for (int k = 0; k < 20; k++) {
            double t0 = k == 0 ? 0 : 30 * unit() * unit(), gs = INFINITY, gr = INFINITY;
            for (int n = 0; n < bv.nodes; n++) {
                double te;
                if (bv.link[2 * n + 1] > 0 && irid_box_ray(bv.box + 6 * n, &ray, t0, tb, &te))
                    gr = fmin(gr, te);
            }
            int hs = irid_bvh_spans_enter(&sp, t0, tb, &gs), hr = gr < INFINITY;
            if (sp.widened)
                bad_spans += hr && (!hs || gs > gr);
            else
                bad_spans += hs != hr || (hs && gs != gr);
            nspan_q++;
        }
    }
    CHECK(bad == 0, "point and ray traversal hand out every patch within the bound once (%d bad)", bad);
    printf("leaf spans: %d queries, %d rays with widened spans\n", nspan_q, nwidened);
    /* more disjoint intervals than spans, in random order: the spans stay
     * sorted and disjoint, cover every interval, and say they were widened */
    int bad_add = 0, bad_prim = 0, widened_all = 1;
    for (int trial = 0; trial < 200; trial++) {
        irid_bvh_spans sp;
        sp.n = 0;
        sp.widened = 0;
        double iv[2 * 24];
        int m = 1 + trial % 24;
        for (int k = 0; k < m; k++) {
            iv[2 * k] = 100 * unit();
            iv[2 * k + 1] = iv[2 * k] + (trial % 2 ? 0.5 : 10) * unit();
            irid_bvh_spans_add_prim(&sp, iv[2 * k], iv[2 * k + 1], k);
        }
        for (int k = 0; k + 1 < sp.n; k++)
            bad_add += !(sp.t0[k] <= sp.t1[k] && sp.t1[k] < sp.t0[k + 1]);
        /* each span names the interval that begins it (the march's seed
         * there), found by irid_bvh_spans_prim inside it and -1 in the gaps */
        for (int j = 0; j < sp.n; j++) {
            int q = sp.piece[j];
            bad_prim += !(q >= 0 && q < m && iv[2 * q] == sp.t0[j]);
            bad_prim += irid_bvh_spans_prim(&sp, 0.5 * (sp.t0[j] + sp.t1[j])) != q;
            if (j + 1 < sp.n)
                bad_prim += irid_bvh_spans_prim(&sp, 0.5 * (sp.t1[j] + sp.t0[j + 1])) != -1;
        }
        for (int k = 0; k < m; k++) {
            int in = 0;
            for (int j = 0; j < sp.n; j++)
                in |= sp.t0[j] <= iv[2 * k] && iv[2 * k + 1] <= sp.t1[j];
            bad_add += !in;
        }
        /* more than IRID_BVH_SPANS pairwise disjoint intervals cannot fit unwidened */
        int disjoint = 1;
        for (int k = 0; k < m; k++)
            for (int j = k + 1; j < m; j++)
                disjoint &= iv[2 * k + 1] < iv[2 * j] || iv[2 * j + 1] < iv[2 * k];
        if (m > IRID_BVH_SPANS && disjoint)
            widened_all &= sp.widened;
        bad_add += sp.n > IRID_BVH_SPANS;
    }
    CHECK(bad_add == 0 && widened_all, "leaf spans: sorted, disjoint, at most %d, covering every interval added (%d bad)",
          IRID_BVH_SPANS, bad_add);
    CHECK(bad_prim == 0, "leaf spans: each names the interval that begins it (%d bad)", bad_prim);
    CHECK(bad_spans == 0 && nspan_q == 1000, "a ray's leaf spans give the first leaf-box entry from %d starts (%d bad)",
          nspan_q, bad_spans);
    free(seen);
    irid_bvh_free(&bv);
    /* margin: every node box grows by at least the margin */
    irid_bvh_data bm;
    CHECK(irid_bvh_build(pb.pbox, pb.count, 0.25, &bm, &err) == 0 && irid_bvh_validate(&bm, pb.pbox, pb.count, &err) == 0,
          "margin build: %s", err.msg);
    int grown = 1;
    for (int n = 0; n < bm.nodes; n++)
        if (bm.link[2 * n + 1] > 0)
            for (int i = 0; i < bm.link[2 * n + 1]; i++) {
                const float *pbx = pb.pbox + 6 * bm.prim[bm.link[2 * n] + i], *nb = bm.box + 6 * n;
                for (int c = 0; c < 3; c++)
                    grown &= nb[c] <= pbx[c] - 0.25f && nb[3 + c] >= pbx[3 + c] + 0.25f;
            }
    CHECK(grown, "leaf boxes hold their patches' boxes inflated by the margin");
    irid_bvh_free(&bm);
    /* degenerate: every box the same point (coincident centroids) */
    float same[6 * 40];
    for (int k = 0; k < 40; k++)
        for (int c = 0; c < 6; c++)
            same[6 * k + c] = 1.0f;
    CHECK(irid_bvh_build(same, 40, 0.0, &bm, &err) == 0 && irid_bvh_validate(&bm, same, 40, &err) == 0,
          "coincident boxes build a valid tree: %s", err.msg);
    irid_bvh_free(&bm);
    CHECK(irid_bvh_build(same, 0, 0.0, &bm, &err) == 0 && bm.nodes == 0, "an empty set has no nodes");
    CHECK(irid_bvh_build(same, 4, -1.0, &bm, &err) != 0 && strstr(err.msg, "margin"), "a negative margin is refused");
    irid_patch_buffers_free(&pb);
    irid_patches_free(&m);
}

static void test_buffers(void)
{
    irid_err err;
    irid_patch_model m;
    irid_patches_init(&m);
    CHECK(irid_patches_synthetic("mixed", &m, &err) == 0, "mixed");
    irid_patch_buffers pb;
    CHECK(irid_patches_to_buffers(&m, &pb, &err) == 0, "buffers");
    int ok = pb.count == 6 && irid_patches_max_degree(&m) == 7 && !irid_patches_all_bicubic(&m);
    for (int p = 0; p < pb.count && ok; p++) {
        int du = pb.table[4 * p + 1], dv = pb.table[4 * p + 2], first = pb.table[4 * p];
        ok &= du == m.deg[2 * p] && dv == m.deg[2 * p + 1] && first == m.first[p];
        for (int k = 0; k < (du + 1) * (dv + 1); k++)
            for (int c = 0; c < 3; c++) {
                float x = pb.ctrl[3 * (first + k) + c];
                ok &= x == (float)m.pts[3 * (first + k) + c] && x >= pb.pbox[6 * p + c] && x <= pb.pbox[6 * p + 3 + c];
            }
    }
    CHECK(ok, "patch table, control points and boxes match the model");
    irid_patch_buffers_free(&pb);
    irid_patches_free(&m);
}

int main(void)
{
    test_basis();
    test_subdivision();
    test_distance_nets();
    test_clip_intervals();
    test_bvh();
    test_buffers();
    return th_finish("test_bezier_nets");
}
