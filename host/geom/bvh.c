/* irid: bvh.c -- binned SAH build over patch boxes, flattened so that the
 * two children of an inner node are adjacent (kernels/patch_layout.h).
 *
 * The split along the axis of largest centroid extent is chosen among
 * IRID_BVH_BINS bins by the surface-area heuristic (MacDonald & Booth
 * 1990; binning after Wald 2007): cost = C_node + sum over children of
 * area(child)/area(node) * patches(child) * C_patch, with C_node = 1 and
 * C_patch = 4 (a patch test costs far more than a box test).  A range
 * becomes a leaf when no split is cheaper and it holds at most 4 patches;
 * when every centroid coincides, the range is split in the middle of its
 * order.  At depth IRID_BVH_MAX_DEPTH the rest becomes one leaf, whatever
 * its size, so that the kernels' fixed stacks never overflow. */
#include "geom/bvh.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "kernels/patch_layout.h"

#define IRID_BVH_BINS 12
#define LEAF_MAX 4
#define COST_NODE 1.0
#define COST_PATCH 4.0

typedef struct build_ctx {
    const float *boxes;
    float *cent; /* 3 per patch */
    int *prim;
    float *box;
    int *link;
    int nodes, cap;
    int depth, leaves;
    float margin;
} build_ctx;

static double area(const float *b)
{
    double dx = (double)b[3] - b[0], dy = (double)b[4] - b[1], dz = (double)b[5] - b[2];
    if (dx < 0 || dy < 0 || dz < 0)
        return 0.0;
    return 2.0 * (dx * dy + dy * dz + dz * dx);
}

static void box_empty(float *b)
{
    b[0] = b[1] = b[2] = FLT_MAX;
    b[3] = b[4] = b[5] = -FLT_MAX;
}

static void box_grow(float *b, const float *o)
{
    for (int c = 0; c < 3; c++) {
        b[c] = o[c] < b[c] ? o[c] : b[c];
        b[3 + c] = o[3 + c] > b[3 + c] ? o[3 + c] : b[3 + c];
    }
}

/* Inflate by the margin, rounding outward so the float box still contains
 * the exact one. */
static void box_inflate(float *b, float margin)
{
    if (margin <= 0)
        return;
    for (int c = 0; c < 3; c++) {
        b[c] = nextafterf(b[c] - margin, -FLT_MAX);
        b[3 + c] = nextafterf(b[3 + c] + margin, FLT_MAX);
    }
}

/* Fill node `n` for prim[start .. end). */
static void build_node(build_ctx *c, int n, int start, int end, int depth)
{
    float *nb = c->box + 6 * n;
    box_empty(nb);
    float cb[6];
    box_empty(cb);
    for (int i = start; i < end; i++) {
        int p = c->prim[i];
        box_grow(nb, c->boxes + 6 * p);
        float ct[6] = {c->cent[3 * p], c->cent[3 * p + 1], c->cent[3 * p + 2],
                       c->cent[3 * p], c->cent[3 * p + 1], c->cent[3 * p + 2]};
        box_grow(cb, ct);
    }
    if (depth > c->depth)
        c->depth = depth;
    int count = end - start;
    int split = -1;
    if (count > 1 && depth < IRID_BVH_MAX_DEPTH) {
        int axis = 0;
        float ext[3] = {cb[3] - cb[0], cb[4] - cb[1], cb[5] - cb[2]};
        if (ext[1] > ext[axis])
            axis = 1;
        if (ext[2] > ext[axis])
            axis = 2;
        if (ext[axis] > 0) {
            int bin_n[IRID_BVH_BINS] = {0};
            float bin_b[IRID_BVH_BINS][6];
            for (int k = 0; k < IRID_BVH_BINS; k++)
                box_empty(bin_b[k]);
            double scale = IRID_BVH_BINS / (double)ext[axis];
            for (int i = start; i < end; i++) {
                int p = c->prim[i];
                int k = (int)((c->cent[3 * p + axis] - cb[axis]) * scale);
                k = k < 0 ? 0 : k >= IRID_BVH_BINS ? IRID_BVH_BINS - 1 : k;
                bin_n[k]++;
                box_grow(bin_b[k], c->boxes + 6 * p);
            }
            /* Sweep: cost of splitting after bin k. */
            double left_a[IRID_BVH_BINS], right_a[IRID_BVH_BINS];
            int left_n[IRID_BVH_BINS], right_n[IRID_BVH_BINS];
            float acc[6];
            box_empty(acc);
            int accn = 0;
            for (int k = 0; k < IRID_BVH_BINS; k++) {
                box_grow(acc, bin_b[k]);
                accn += bin_n[k];
                left_a[k] = area(acc);
                left_n[k] = accn;
            }
            box_empty(acc);
            accn = 0;
            for (int k = IRID_BVH_BINS - 1; k >= 0; k--) {
                box_grow(acc, bin_b[k]);
                accn += bin_n[k];
                right_a[k] = area(acc);
                right_n[k] = accn;
            }
            double pa = area(nb) > 0 ? area(nb) : 1.0;
            double best = INFINITY;
            int best_k = -1;
            for (int k = 0; k + 1 < IRID_BVH_BINS; k++) {
                if (left_n[k] == 0 || right_n[k + 1] == 0)
                    continue;
                double cost = COST_NODE + COST_PATCH * (left_a[k] * left_n[k] + right_a[k + 1] * right_n[k + 1]) / pa;
                if (cost < best) {
                    best = cost;
                    best_k = k;
                }
            }
            double leaf_cost = COST_PATCH * count;
            if (best_k >= 0 && (best < leaf_cost || count > LEAF_MAX)) {
                /* Partition by bin. */
                int i = start, j = end - 1;
                while (i <= j) {
                    int p = c->prim[i];
                    int k = (int)((c->cent[3 * p + axis] - cb[axis]) * scale);
                    k = k < 0 ? 0 : k >= IRID_BVH_BINS ? IRID_BVH_BINS - 1 : k;
                    if (k <= best_k) {
                        i++;
                    } else {
                        c->prim[i] = c->prim[j];
                        c->prim[j] = p;
                        j--;
                    }
                }
                split = i;
            }
        }
        if (split < 0 && count > LEAF_MAX)
            split = start + count / 2; /* coincident centroids: split the order */
    }
    box_inflate(nb, c->margin);
    if (split <= start || split >= end) {
        c->link[2 * n] = start;
        c->link[2 * n + 1] = count;
        c->leaves++;
        return;
    }
    int first = c->nodes;
    c->nodes += 2;
    c->link[2 * n] = first;
    c->link[2 * n + 1] = 0;
    build_node(c, first, start, split, depth + 1);
    build_node(c, first + 1, split, end, depth + 1);
}

int irid_bvh_build(const float *boxes, int count, double margin, irid_bvh_data *out, irid_err *err)
{
    memset(out, 0, sizeof *out);
    if (count < 0)
        return irid_fail(err, "irid_bvh_build: negative patch count");
    if (!(margin >= 0) || !isfinite(margin))
        return irid_fail(err, "BVH margin must be a finite number >= 0, not %g", margin);
    out->count = count;
    if (count == 0)
        return 0;
    build_ctx c;
    memset(&c, 0, sizeof c);
    c.boxes = boxes;
    c.margin = (float)margin;
    c.cap = 2 * count - 1;
    c.cent = malloc(sizeof(float) * 3 * (size_t)count);
    c.prim = malloc(sizeof(int) * (size_t)count);
    c.box = malloc(sizeof(float) * 6 * (size_t)c.cap);
    c.link = malloc(sizeof(int) * 2 * (size_t)c.cap);
    if (!c.cent || !c.prim || !c.box || !c.link) {
        free(c.cent);
        free(c.prim);
        free(c.box);
        free(c.link);
        return irid_fail(err, "out of memory for the BVH of %d patches", count);
    }
    for (int p = 0; p < count; p++) {
        c.prim[p] = p;
        for (int k = 0; k < 3; k++)
            c.cent[3 * p + k] = 0.5f * (boxes[6 * p + k] + boxes[6 * p + 3 + k]);
    }
    c.nodes = 1;
    build_node(&c, 0, 0, count, 0);
    free(c.cent);
    out->box = c.box;
    out->link = c.link;
    out->prim = c.prim;
    out->nodes = c.nodes;
    out->depth = c.depth;
    out->leaves = c.leaves;
    return 0;
}

void irid_bvh_free(irid_bvh_data *b)
{
    free(b->box);
    free(b->link);
    free(b->prim);
    memset(b, 0, sizeof *b);
}

size_t irid_bvh_bytes(const irid_bvh_data *b)
{
    return (size_t)b->nodes * (sizeof(float) * 6 + sizeof(int) * 2) + sizeof(int) * (size_t)b->count;
}

static int contains(const float *outer, const float *inner)
{
    for (int c = 0; c < 3; c++)
        if (inner[c] < outer[c] || inner[3 + c] > outer[3 + c])
            return 0;
    return 1;
}

int irid_bvh_validate(const irid_bvh_data *b, const float *boxes, int count, irid_err *err)
{
    if (count == 0)
        return b->nodes == 0 ? 0 : irid_fail(err, "empty patch set with %d nodes", b->nodes);
    if (b->nodes < 1 || b->nodes > 2 * count - 1)
        return irid_fail(err, "%d nodes for %d patches", b->nodes, count);
    int *seen = calloc((size_t)count, sizeof(int));
    int *depth = calloc((size_t)b->nodes, sizeof(int));
    if (!seen || !depth) {
        free(seen);
        free(depth);
        return irid_fail(err, "out of memory");
    }
    int rc = 0;
    for (int n = 0; n < b->nodes && rc == 0; n++) {
        int first = b->link[2 * n], cnt = b->link[2 * n + 1];
        if (depth[n] > IRID_BVH_MAX_DEPTH)
            rc = irid_fail(err, "node %d at depth %d beyond the cap %d", n, depth[n], IRID_BVH_MAX_DEPTH);
        else if (cnt > 0) {
            if (first < 0 || first + cnt > count)
                rc = irid_fail(err, "leaf %d: slots %d..%d out of range", n, first, first + cnt - 1);
            for (int i = first; rc == 0 && i < first + cnt; i++) {
                int p = b->prim[i];
                if (p < 0 || p >= count)
                    rc = irid_fail(err, "leaf %d: patch %d out of range", n, p);
                else if (seen[p]++)
                    rc = irid_fail(err, "patch %d is in two leaves", p);
                else if (!contains(b->box + 6 * n, boxes + 6 * p))
                    rc = irid_fail(err, "leaf %d's box does not contain patch %d", n, p);
            }
        } else {
            if (first <= n || first + 1 >= b->nodes)
                rc = irid_fail(err, "node %d: children %d, %d out of order or range", n, first, first + 1);
            for (int k = 0; rc == 0 && k < 2; k++) {
                if (!contains(b->box + 6 * n, b->box + 6 * (first + k)))
                    rc = irid_fail(err, "node %d's box does not contain child %d", n, first + k);
                depth[first + k] = depth[n] + 1;
            }
        }
    }
    for (int p = 0; rc == 0 && p < count; p++)
        if (!seen[p])
            rc = irid_fail(err, "patch %d is in no leaf", p);
    free(seen);
    free(depth);
    return rc;
}
