/* irid: patch_pieces.c -- oriented boxes and edge neighbours of patch
 * pieces (patch_pieces.h). */
#include "geom/patch_pieces.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "kernels/render_layout.h"

static const double *ctrl_pt(const irid_patch_model *m, int p, int i, int j)
{
    int dv = m->deg[2 * p + 1];
    return m->pts + 3 * (m->first[p] + i * (dv + 1) + j);
}

static void sub3(const double *a, const double *b, double *r)
{
    for (int k = 0; k < 3; k++)
        r[k] = a[k] - b[k];
}

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void cross3(const double *a, const double *b, double *r)
{
    r[0] = a[1] * b[2] - a[2] * b[1];
    r[1] = a[2] * b[0] - a[0] * b[2];
    r[2] = a[0] * b[1] - a[1] * b[0];
}

static int unit3(double *a)
{
    double l = sqrt(dot3(a, a));
    if (!(l > 0) || !isfinite(l))
        return -1;
    for (int k = 0; k < 3; k++)
        a[k] /= l;
    return 0;
}

/* any unit vector orthogonal to the unit vector a */
static void ortho3(const double *a, double *r)
{
    double t[3] = {fabs(a[0]) < 0.6 ? 1 : 0, fabs(a[0]) < 0.6 ? 0 : 1, 0};
    cross3(a, t, r);
    unit3(r);
}

void irid_pieces_obb(const irid_patch_model *m, float *obb)
{
    for (int p = 0; p < m->count; p++) {
        int du = m->deg[2 * p], dv = m->deg[2 * p + 1];
        /* the mean u and v directions of the net: across its rows and columns */
        double su[3] = {0, 0, 0}, sv[3] = {0, 0, 0}, d[3];
        for (int j = 0; j <= dv; j++) {
            sub3(ctrl_pt(m, p, du, j), ctrl_pt(m, p, 0, j), d);
            for (int k = 0; k < 3; k++)
                su[k] += d[k];
        }
        for (int i = 0; i <= du; i++) {
            sub3(ctrl_pt(m, p, i, dv), ctrl_pt(m, p, i, 0), d);
            for (int k = 0; k < 3; k++)
                sv[k] += d[k];
        }
        double ax[3][3];
        memcpy(ax[0], su, sizeof su);
        cross3(su, sv, ax[2]);
        if (unit3(ax[0]) != 0) { /* a collapsed u: take v as the first axis */
            memcpy(ax[0], sv, sizeof sv);
            if (unit3(ax[0]) != 0)
                ax[0][0] = 1, ax[0][1] = ax[0][2] = 0;
        }
        if (unit3(ax[2]) != 0)
            ortho3(ax[0], ax[2]);
        cross3(ax[2], ax[0], ax[1]);
        unit3(ax[1]);
        cross3(ax[0], ax[1], ax[2]); /* exactly orthonormal up to rounding */
        unit3(ax[2]);
        double lo[3] = {DBL_MAX, DBL_MAX, DBL_MAX}, hi[3] = {-DBL_MAX, -DBL_MAX, -DBL_MAX}, mag = 0;
        for (int i = 0; i <= du; i++)
            for (int j = 0; j <= dv; j++) {
                const double *c = ctrl_pt(m, p, i, j);
                for (int k = 0; k < 3; k++) {
                    double l = dot3(ax[k], c);
                    lo[k] = fmin(lo[k], l);
                    hi[k] = fmax(hi[k], l);
                    mag = fmax(mag, fabs(c[k]));
                }
            }
        /* widened by the control points' rounding to float and the float
         * evaluation of the bound in the kernel (a few ulps of the
         * coordinates' magnitude) */
        double widen = 8.0 * FLT_EPSILON * mag;
        float *o = obb + IRID_PIECE_OBB_FLOATS * p;
        for (int k = 0; k < 3; k++) {
            double c = 0.5 * (lo[k] + hi[k]);
            o[4 * k + 0] = (float)ax[k][0];
            o[4 * k + 1] = (float)ax[k][1];
            o[4 * k + 2] = (float)ax[k][2];
            o[4 * k + 3] = (float)-c;
            o[12 + k] = (float)(0.5 * (hi[k] - lo[k]) + widen);
        }
        o[15] = 0.0f;
    }
}

/* Edge e of piece p as a curve: its control points (at most
 * IRID_PATCH_MAX_DEGREE + 1) into c, returns the degree. */
static int edge_curve(const irid_patch_model *m, int p, int e, double c[][3])
{
    int du = m->deg[2 * p], dv = m->deg[2 * p + 1];
    int n = e < 2 ? dv : du;
    for (int k = 0; k <= n; k++) {
        const double *q = e == 0 ? ctrl_pt(m, p, 0, k)
                          : e == 1 ? ctrl_pt(m, p, du, k)
                          : e == 2 ? ctrl_pt(m, p, k, 0)
                                   : ctrl_pt(m, p, k, dv);
        memcpy(c[k], q, sizeof c[k]);
    }
    return n;
}

static void curve_at(double c[][3], int n, double t, double *r)
{
    double w[IRID_PATCH_MAX_DEGREE + 1][3];
    memcpy(w, c, sizeof(double) * 3 * (size_t)(n + 1));
    for (int l = 1; l <= n; l++)
        for (int k = 0; k <= n - l; k++)
            for (int i = 0; i < 3; i++)
                w[k][i] = (1 - t) * w[k][i] + t * w[k + 1][i];
    memcpy(r, w[0], sizeof(double) * 3);
}

static double dist_at(double c[][3], int n, double t, const double *x)
{
    double s[3], d[3];
    curve_at(c, n, t, s);
    sub3(s, x, d);
    return sqrt(dot3(d, d));
}

/* The distance from x to the curve: sampled, then a golden-section search
 * around the best sample (enough for the tolerance test of nearly straight
 * short edges; a point that is not on the curve stays far). */
static double curve_dist(double c[][3], int n, const double *x)
{
    enum { NS = 32 };
    int best = 0;
    double bd = DBL_MAX;
    for (int s = 0; s <= NS; s++) {
        double dd = dist_at(c, n, (double)s / NS, x);
        if (dd < bd)
            bd = dd, best = s;
    }
    double a = fmax(0.0, (best - 1.0) / NS), b = fmin(1.0, (best + 1.0) / NS);
    const double g = 0.6180339887498949;
    double x1 = b - g * (b - a), x2 = a + g * (b - a);
    double f1 = dist_at(c, n, x1, x), f2 = dist_at(c, n, x2, x);
    for (int it = 0; it < 60; it++) {
        if (f1 < f2) {
            b = x2, x2 = x1, f2 = f1;
            x1 = b - g * (b - a);
            f1 = dist_at(c, n, x1, x);
        } else {
            a = x1, x1 = x2, f1 = f2;
            x2 = a + g * (b - a);
            f2 = dist_at(c, n, x2, x);
        }
    }
    return fmin(bd, fmin(f1, f2));
}

/* A uniform grid over the pieces' boxes (each box listed in every cell it
 * overlaps, compressed rows), about one cell per piece, so that finding
 * the pieces whose box holds a point costs a cell's list. */
typedef struct piece_grid {
    double lo[3], cell[3];
    int dim[3];
    int *start, *items;
} piece_grid;

static void grid_cells(const piece_grid *g, const double *b, int *c0, int *c1)
{
    for (int k = 0; k < 3; k++) {
        double a = floor((b[k] - g->lo[k]) / g->cell[k]), z = floor((b[3 + k] - g->lo[k]) / g->cell[k]);
        c0[k] = a < 0 ? 0 : a >= g->dim[k] ? g->dim[k] - 1 : (int)a;
        c1[k] = z < 0 ? 0 : z >= g->dim[k] ? g->dim[k] - 1 : (int)z;
    }
}

static int grid_build(piece_grid *g, const double *box, int n)
{
    double lo[3] = {DBL_MAX, DBL_MAX, DBL_MAX}, hi[3] = {-DBL_MAX, -DBL_MAX, -DBL_MAX};
    for (int p = 0; p < n; p++)
        for (int k = 0; k < 3; k++) {
            lo[k] = fmin(lo[k], box[6 * p + k]);
            hi[k] = fmax(hi[k], box[6 * p + 3 + k]);
        }
    /* cells about the mean box size, at most ~4n of them */
    double mean[3] = {0, 0, 0};
    for (int p = 0; p < n; p++)
        for (int k = 0; k < 3; k++)
            mean[k] += (box[6 * p + 3 + k] - box[6 * p + k]) / n;
    double ncell = 1;
    for (int k = 0; k < 3; k++) {
        double ext = fmax(hi[k] - lo[k], 1e-300);
        g->lo[k] = lo[k];
        double d = fmin(fmax(ext / fmax(mean[k], 1e-300), 1.0), 4.0 * n + 1.0);
        g->dim[k] = (int)ceil(d);
        ncell *= g->dim[k];
    }
    while (ncell > 4.0 * n + 8) { /* too many: coarsen the finest axis */
        int k = g->dim[0] >= g->dim[1] && g->dim[0] >= g->dim[2] ? 0 : g->dim[1] >= g->dim[2] ? 1 : 2;
        ncell /= g->dim[k];
        g->dim[k] = (g->dim[k] + 1) / 2;
        ncell *= g->dim[k];
    }
    for (int k = 0; k < 3; k++)
        g->cell[k] = fmax(hi[k] - lo[k], 1e-300) / g->dim[k] * (1 + 1e-12);
    size_t cells = (size_t)g->dim[0] * g->dim[1] * g->dim[2];
    g->start = calloc(cells + 1, sizeof(int));
    if (!g->start)
        return -1;
    size_t total = 0;
    for (int pass = 0; pass < 2; pass++) {
        for (int p = 0; p < n; p++) {
            int c0[3], c1[3];
            grid_cells(g, box + 6 * p, c0, c1);
            for (int x = c0[0]; x <= c1[0]; x++)
                for (int y = c0[1]; y <= c1[1]; y++)
                    for (int z = c0[2]; z <= c1[2]; z++) {
                        size_t c = ((size_t)x * g->dim[1] + y) * g->dim[2] + z;
                        if (pass == 0) {
                            g->start[c + 1]++;
                            total++;
                        } else {
                            g->items[g->start[c]++] = p;
                        }
                    }
        }
        if (pass == 0) {
            if (total > (size_t)0x7fffffff)
                return -1;
            for (size_t c = 0; c < cells; c++)
                g->start[c + 1] += g->start[c];
            g->items = malloc(sizeof(int) * (total > 0 ? total : 1));
            if (!g->items)
                return -1;
        } else { /* start[c] now holds the end of cell c: shift back */
            for (size_t c = cells; c > 0; c--)
                g->start[c] = g->start[c - 1];
            g->start[0] = 0;
        }
    }
    return 0;
}

/* the box of piece p's control net (lower xyz, upper xyz), grown by tol */
static void net_box(const irid_patch_model *m, int p, double tol, double *b)
{
    b[0] = b[1] = b[2] = DBL_MAX;
    b[3] = b[4] = b[5] = -DBL_MAX;
    int cnt = (m->deg[2 * p] + 1) * (m->deg[2 * p + 1] + 1);
    for (int a = 0; a < cnt; a++)
        for (int k = 0; k < 3; k++) {
            double v = m->pts[3 * (m->first[p] + a) + k];
            b[k] = fmin(b[k], v - tol);
            b[3 + k] = fmax(b[3 + k], v + tol);
        }
}

int irid_pieces_neighbours(const irid_patch_model *m, double tol, int *nbr, irid_err *err)
{
    int n = m->count;
    for (int i = 0; i < 4 * n; i++)
        nbr[i] = -1;
    if (n == 0)
        return 0;
    double *box = malloc(sizeof(double) * 6 * (size_t)n);
    piece_grid g = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, NULL, NULL};
    if (!box)
        return irid_fail(err, "out of memory for the edge neighbours of %d patch pieces", n);
    for (int p = 0; p < n; p++)
        net_box(m, p, tol, box + 6 * p);
    if (grid_build(&g, box, n) != 0) {
        free(box);
        free(g.start);
        free(g.items);
        return irid_fail(err, "out of memory for the edge neighbours of %d patch pieces", n);
    }
    for (int p = 0; p < n; p++)
        for (int e = 0; e < 4; e++) {
            double ce[IRID_PATCH_MAX_DEGREE + 1][3], mid[3];
            int ne = edge_curve(m, p, e, ce);
            curve_at(ce, ne, 0.5, mid);
            double e0[3], e1[3], len[3];
            curve_at(ce, ne, 0.0, e0);
            curve_at(ce, ne, 1.0, e1);
            sub3(e1, e0, len);
            if (!(sqrt(dot3(len, len)) > 2.0 * tol))
                continue; /* a collapsed edge (a pole): no neighbour across it */
            double mb[6] = {mid[0], mid[1], mid[2], mid[0], mid[1], mid[2]};
            int c0[3], c1[3];
            grid_cells(&g, mb, c0, c1);
            size_t c = ((size_t)c0[0] * g.dim[1] + c0[1]) * g.dim[2] + c0[2];
            double bestd = tol;
            for (int it = g.start[c]; it < g.start[c + 1]; it++) {
                int q = g.items[it];
                if (q == p)
                    continue;
                const double *b = box + 6 * q;
                if (mid[0] < b[0] || mid[0] > b[3] || mid[1] < b[1] || mid[1] > b[4] || mid[2] < b[2] ||
                    mid[2] > b[5])
                    continue;
                for (int f = 0; f < 4; f++) {
                    double cf[IRID_PATCH_MAX_DEGREE + 1][3], fmid[3];
                    int nf = edge_curve(m, q, f, cf);
                    /* the curve lies in its control points' box: a cheap rejection */
                    int outside = 0;
                    for (int k = 0; k < 3 && !outside; k++) {
                        double lo = DBL_MAX, hi = -DBL_MAX;
                        for (int a = 0; a <= nf; a++)
                            lo = fmin(lo, cf[a][k]), hi = fmax(hi, cf[a][k]);
                        outside = mid[k] < lo - tol || mid[k] > hi + tol;
                    }
                    if (outside)
                        continue;
                    double dm = curve_dist(cf, nf, mid);
                    if (!(dm <= bestd))
                        continue;
                    curve_at(cf, nf, 0.5, fmid);
                    if (!(curve_dist(ce, ne, fmid) <= tol))
                        continue;
                    bestd = dm;
                    nbr[4 * p + e] = 4 * q + f;
                }
            }
        }
    free(box);
    free(g.start);
    free(g.items);
    return 0;
}

int irid_piece_x_cmp(const void *a, const void *b)
{
    double x = ((const irid_piece_x *)a)->x, y = ((const irid_piece_x *)b)->x;
    return x < y ? -1 : x > y ? 1 : 0;
}

int irid_pieces_crowded(const irid_patch_model *m, const double *soft, const int *nbr, int cap, int *crowd,
                        int **list, int *nlist, irid_err *err)
{
    const int n = m->count;
    *list = NULL;
    *nlist = 0;
    for (int p = 0; p < n; p++)
        crowd[2 * p] = crowd[2 * p + 1] = 0;
    if (n == 0)
        return 0;
    double *box = malloc(sizeof(double) * 6 * (size_t)n);
    int *start = calloc((size_t)n + 1, sizeof(int)), *items = malloc(sizeof(int) * 8 * (size_t)n),
        *fill = calloc((size_t)n, sizeof(int)), *mine = malloc(sizeof(int) * (size_t)(cap + 1)),
        *stamp = malloc(sizeof(int) * (size_t)n), *queue = malloc(sizeof(int) * (size_t)n),
        *near = malloc(sizeof(int) * (size_t)n);
    double *nrm = malloc(sizeof(double) * 3 * (size_t)n);
    size_t lcap = 64, lcount = 0;
    int *out = malloc(sizeof(int) * lcap);
    irid_piece_x *order = malloc(sizeof *order * (size_t)n);
    if (!box || !start || !items || !fill || !order || !mine || !out || !stamp || !queue || !near || !nrm) {
        free(box), free(start), free(items), free(fill), free(order), free(mine), free(out);
        free(stamp), free(queue), free(near), free(nrm);
        return irid_fail(err, "out of memory for the neighbourhoods of %d patch pieces", n);
    }
    /* the adjacency, symmetric: p -> q for each edge link and q -> p back
     * (a T-junction links only one way) */
    for (int p = 0; p < n; p++)
        for (int e = 0; e < 4; e++)
            if (nbr[4 * p + e] >= 0) {
                int q = nbr[4 * p + e] >> 2;
                start[p + 1]++;
                start[q + 1]++;
            }
    for (int p = 0; p < n; p++)
        start[p + 1] += start[p];
    for (int p = 0; p < n; p++)
        for (int e = 0; e < 4; e++)
            if (nbr[4 * p + e] >= 0) {
                int q = nbr[4 * p + e] >> 2;
                items[start[p] + fill[p]++] = q;
                items[start[q] + fill[q]++] = p;
            }
    double wmax = 0, rmax = 0;
    for (int p = 0; p < n; p++) {
        double *b = box + 6 * p;
        net_box(m, p, 0.0, b);
        wmax = fmax(wmax, b[3] - b[0]);
        rmax = fmax(rmax, soft[p]);
        /* the mean normal: the cross product of the net's corner diagonals */
        int du = m->deg[2 * p], dv = m->deg[2 * p + 1];
        const double *P = m->pts + 3 * m->first[p];
        const double *c00 = P, *c01 = P + 3 * dv, *c10 = P + 3 * (du * (dv + 1)), *c11 = P + 3 * (du * (dv + 1) + dv);
        double a[3], c[3];
        sub3(c11, c00, a);
        sub3(c01, c10, c);
        double *q = nrm + 3 * p, l;
        q[0] = a[1] * c[2] - a[2] * c[1];
        q[1] = a[2] * c[0] - a[0] * c[2];
        q[2] = a[0] * c[1] - a[1] * c[0];
        l = sqrt(dot3(q, q));
        for (int k = 0; k < 3; k++)
            q[k] = l > 0 ? q[k] / l : 0.0;
        stamp[p] = -1;
        order[p].x = b[0];
        order[p].piece = p;
    }
    qsort(order, (size_t)n, sizeof *order, irid_piece_x_cmp);
    int rc = 0;
    for (int i = 0; i < n && rc == 0; i++) {
        int p = order[i].piece, k = 0, nn = 0;
        const double *bp = box + 6 * p;
        /* the pieces whose boxes lie within 2 max(s_p, s_q) of p's: a piece
         * that near starts at most the widest piece's width plus 2 rmax
         * before p's box does */
        int j0 = i;
        while (j0 > 0 && order[j0 - 1].x >= bp[0] - 2.0 * rmax - wmax)
            j0--;
        for (int j = j0; j < n && order[j].x <= bp[3] + 2.0 * rmax; j++) {
            int q = order[j].piece;
            double r = 2.0 * fmax(soft[p], soft[q]), g2 = 0;
            const double *bq = box + 6 * q;
            for (int a = 0; a < 3; a++) {
                double g = fmax(0.0, fmax(bq[a] - bp[3 + a], bp[a] - bq[3 + a]));
                g2 += g * g;
            }
            /* the margin covers the kernel's float boxes */
            if (q != p && g2 < r * r * (1.0 + 1e-6)) {
                near[nn++] = q;
                stamp[q] = 2 * p; /* near, not reached */
            }
        }
        /* p's own sheet among them: those reached from p over edge
         * neighbours through near pieces whose normals stay within 60
         * degrees of p's (a fold or a tight bend turns them, a separate
         * sheet is not reached) */
        int head = 0, tail = 0;
        queue[tail++] = p;
        stamp[p] = 2 * p + 1;
        while (head < tail) {
            int a = queue[head++];
            for (int e = start[a]; e < start[a + 1]; e++) {
                int q = items[e];
                if (stamp[q] != 2 * p || !(dot3(nrm + 3 * q, nrm + 3 * p) >= 0.5))
                    continue;
                stamp[q] = 2 * p + 1;
                queue[tail++] = q;
            }
        }
        for (int a = 0; a < nn; a++) {
            if (stamp[near[a]] == 2 * p && k++ < cap)
                mine[k - 1] = near[a];
            stamp[near[a]] = -1;
        }
        stamp[p] = -1;
        if (k > cap) {
            crowd[2 * p] = 0;
            crowd[2 * p + 1] = -1;
            continue;
        }
        if (lcount + (size_t)k > lcap) {
            while (lcount + (size_t)k > lcap)
                lcap *= 2;
            int *nl = realloc(out, sizeof(int) * lcap);
            if (!nl) {
                rc = irid_fail(err, "out of memory for the neighbourhoods of %d patch pieces", n);
                break;
            }
            out = nl;
        }
        if (lcount + (size_t)k > (size_t)0x7fffffff) {
            rc = irid_fail(err, "too many crowded patch pieces (%d)", n);
            break;
        }
        crowd[2 * p] = (int)lcount;
        crowd[2 * p + 1] = k;
        memcpy(out + lcount, mine, sizeof(int) * (size_t)k);
        lcount += (size_t)k;
    }
    free(box), free(start), free(items), free(fill), free(order), free(mine);
    free(stamp), free(queue), free(near), free(nrm);
    if (rc != 0) {
        free(out);
        return rc;
    }
    *list = out;
    *nlist = (int)lcount;
    return 0;
}

void irid_pieces_chord_cone(const irid_patch_model *m, float *cone)
{
    for (int p = 0; p < m->count; p++) {
        int du = m->deg[2 * p], dv = m->deg[2 * p + 1];
        const double *P = m->pts + 3 * m->first[p];
        double ax[3] = {0, 0, 0}, lo = 2.0;
        int ok = du > 0 && dv > 0;
        /* two passes: the axis (the sum of the unit products), then the
         * least cosine to it */
        for (int pass = 0; pass < 2 && ok; pass++) {
            for (int i = 0; i < du && ok; i++)
                for (int j = 0; j <= dv && ok; j++) {
                    double a[3];
                    sub3(P + 3 * ((i + 1) * (dv + 1) + j), P + 3 * (i * (dv + 1) + j), a);
                    for (int k = 0; k <= du && ok; k++)
                        for (int l = 0; l < dv && ok; l++) {
                            double b[3], c[3];
                            sub3(P + 3 * (k * (dv + 1) + l + 1), P + 3 * (k * (dv + 1) + l), b);
                            c[0] = a[1] * b[2] - a[2] * b[1];
                            c[1] = a[2] * b[0] - a[0] * b[2];
                            c[2] = a[0] * b[1] - a[1] * b[0];
                            double len = sqrt(dot3(c, c));
                            if (!(len > 0)) {
                                ok = 0;
                                break;
                            }
                            if (pass == 0)
                                for (int q = 0; q < 3; q++)
                                    ax[q] += c[q] / len;
                            else
                                lo = fmin(lo, dot3(c, ax) / len);
                        }
                }
            if (pass == 0) {
                double len = sqrt(dot3(ax, ax));
                ok = ok && len > 0;
                for (int q = 0; q < 3 && ok; q++)
                    ax[q] /= len;
            }
        }
        float *o = cone + 4 * p;
        if (ok && lo > 0.0) {
            double sn = sqrt(fmax(0.0, 1.0 - lo * lo)) + 0.05;
            o[0] = (float)ax[0], o[1] = (float)ax[1], o[2] = (float)ax[2];
            o[3] = (float)fmin(sn + 1e-5, 2.0); /* the axis's rounding to float */
        } else {
            o[0] = o[1] = o[2] = 0.0f;
            o[3] = 2.0f;
        }
    }
}
