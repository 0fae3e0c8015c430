/* irid: patch_split.c -- de Casteljau subdivision of patches into pieces
 * with tight boxes (geom/patch_split.h). */
#include "geom/patch_split.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAXN 8 /* control points per row: degree 7 at most (geom/patches.c) */

typedef struct piece {
    int du, dv;
    double p[MAXN * MAXN * 3];
    double u0, u1, v0, v1;
    double extent; /* largest side of the control-net box */
} piece;

static double net_extent(const piece *q)
{
    int n = (q->du + 1) * (q->dv + 1);
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int k = 0; k < n; k++)
        for (int c = 0; c < 3; c++) {
            lo[c] = fmin(lo[c], q->p[3 * k + c]);
            hi[c] = fmax(hi[c], q->p[3 * k + c]);
        }
    return fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2]));
}

static double dist3(const double *a, const double *b)
{
    double x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
    return sqrt(x * x + y * y + z * z);
}

/* Mean control-polygon length along u (dir 0) or v (dir 1). */
static double polygon_length(const piece *q, int dir)
{
    int nu = q->du + 1, nv = q->dv + 1;
    double s = 0;
    if (dir == 0) {
        for (int j = 0; j < nv; j++)
            for (int i = 0; i + 1 < nu; i++)
                s += dist3(q->p + 3 * (i * nv + j), q->p + 3 * ((i + 1) * nv + j));
        return s / nv;
    }
    for (int i = 0; i < nu; i++)
        for (int j = 0; j + 1 < nv; j++)
            s += dist3(q->p + 3 * (i * nv + j), q->p + 3 * (i * nv + j + 1));
    return s / nu;
}

/* Halve q at the parameter midpoint of direction dir into a (first half)
 * and b (second half), exactly (de Casteljau at 1/2 in double). */
static void halve(const piece *q, int dir, piece *a, piece *b)
{
    int nu = q->du + 1, nv = q->dv + 1;
    *a = *q;
    *b = *q;
    int ncurves = dir == 0 ? nv : nu, len = dir == 0 ? nu : nv;
    for (int c = 0; c < ncurves; c++) {
        double w[MAXN][3];
        for (int k = 0; k < len; k++) {
            int idx = dir == 0 ? k * nv + c : c * nv + k;
            memcpy(w[k], q->p + 3 * idx, sizeof w[k]);
        }
        /* after step r, w[0] is the left curve's point r and w[len-1-r] the right's */
        double left[MAXN][3], right[MAXN][3];
        memcpy(left[0], w[0], sizeof left[0]);
        memcpy(right[len - 1], w[len - 1], sizeof right[0]);
        for (int r = 1; r < len; r++) {
            for (int k = 0; k + r < len; k++)
                for (int x = 0; x < 3; x++)
                    w[k][x] = 0.5 * (w[k][x] + w[k + 1][x]);
            memcpy(left[r], w[0], sizeof left[0]);
            memcpy(right[len - 1 - r], w[len - 1 - r], sizeof right[0]);
        }
        for (int k = 0; k < len; k++) {
            int idx = dir == 0 ? k * nv + c : c * nv + k;
            memcpy(a->p + 3 * idx, left[k], sizeof left[k]);
            memcpy(b->p + 3 * idx, right[k], sizeof right[k]);
        }
    }
    if (dir == 0) {
        double m = 0.5 * (q->u0 + q->u1);
        a->u1 = m;
        b->u0 = m;
    } else {
        double m = 0.5 * (q->v0 + q->v1);
        a->v1 = m;
        b->v0 = m;
    }
    a->extent = net_extent(a);
    b->extent = net_extent(b);
}

int irid_patches_split(const irid_patch_model *in, const irid_split_opts *o, irid_patch_model *out,
                       irid_piece_map **map, irid_err *err)
{
    irid_patches_init(out);
    *map = NULL;
    if (!(o->max_extent > 0) || o->max_pieces < 1)
        return irid_fail(err, "patch split: max_extent must be positive and max_pieces at least 1");
    int maxp = o->max_pieces;
    piece *work = malloc(sizeof(piece) * (size_t)maxp);
    size_t mcap = (size_t)in->count * 4 + 16, mcount = 0;
    irid_piece_map *m = malloc(sizeof *m * mcap);
    if (!work || !m) {
        free(work);
        free(m);
        return irid_fail(err, "patch split: out of memory");
    }
    for (int p = 0; p < in->count; p++) {
        piece *q = &work[0];
        q->du = in->deg[2 * p];
        q->dv = in->deg[2 * p + 1];
        int n = (q->du + 1) * (q->dv + 1);
        memcpy(q->p, in->pts + 3 * (size_t)in->first[p], sizeof(double) * 3 * (size_t)n);
        q->u0 = q->v0 = 0;
        q->u1 = q->v1 = 1;
        q->extent = net_extent(q);
        int count = 1;
        while (count < maxp) {
            int worst = 0;
            for (int k = 1; k < count; k++)
                if (work[k].extent > work[worst].extent)
                    worst = k;
            if (!(work[worst].extent > o->max_extent))
                break;
            int dir = polygon_length(&work[worst], 0) >= polygon_length(&work[worst], 1) ? 0 : 1;
            piece src = work[worst];
            halve(&src, dir, &work[worst], &work[count]);
            count++;
        }
        for (int k = 0; k < count; k++) {
            if (irid_patches_add(out, work[k].du, work[k].dv, work[k].p, err) != 0) {
                free(work);
                free(m);
                irid_patches_free(out);
                return irid_fail_context(err, "patch split");
            }
            if (mcount == mcap) {
                mcap *= 2;
                irid_piece_map *nm = realloc(m, sizeof *m * mcap);
                if (!nm) {
                    free(work);
                    free(m);
                    irid_patches_free(out);
                    return irid_fail(err, "patch split: out of memory");
                }
                m = nm;
            }
            m[mcount++] = (irid_piece_map){p, work[k].u0, work[k].u1, work[k].v0, work[k].v1};
        }
    }
    free(work);
    *map = m;
    return 0;
}
