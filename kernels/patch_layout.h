/* irid: patch_layout.h -- the device buffers of a Bezier patch set and of its
 * BVH, shared by the host (which fills them) and the kernels (which read
 * them).  Every buffer is a flat array of 32-bit floats or ints.
 *
 *   ctrl   float[3 * points]   control points x y z, patch after patch; a
 *                              patch of degree du x dv has (du+1)(dv+1)
 *                              points, row by row (for i in 0..du, for j in
 *                              0..dv: point (i, j) at first + i*(dv+1) + j).
 *                              u runs along i, v along j.
 *   table  int[4 * patches]    first control point, du, dv, 0 (reserved).
 *   pbox   float[6 * patches]  the patch's box from its control net:
 *                              min x y z, max x y z (the convex-hull
 *                              property puts the surface inside it).
 *   bvh_box  float[6 * nodes]  node boxes, same order of fields.
 *   bvh_link int[2 * nodes]    an inner node: (first child, 0); its two
 *                              children are nodes first and first + 1.
 *                              A leaf: (first slot, count > 0): its patches
 *                              are bvh_prim[first .. first + count - 1].
 *   bvh_prim int[patches]      patch indices in leaf order.
 * Node 0 is the root.  P patches give at most 2P - 1 nodes of 32 bytes, so
 * with bvh_prim the BVH costs under 68 bytes per patch; a bicubic patch's
 * own buffers cost 192 + 16 + 24 bytes.
 */
#ifndef IRID_PATCH_LAYOUT_H
#define IRID_PATCH_LAYOUT_H

#include "compat.h"

#define IRID_PATCH_MAX_DEGREE 7 /* in u and in v */
#define IRID_PATCH_INTS 4       /* table entries per patch */
#define IRID_BOX_FLOATS 6       /* min xyz, max xyz */
#define IRID_BVH_LINK_INTS 2
/* The host never builds a BVH deeper than this, so a traversal stack of
 * IRID_BVH_STACK entries (one pushed sibling per level) cannot overflow. */
#define IRID_BVH_MAX_DEPTH 30
#define IRID_BVH_STACK 32

/* Per-query outputs of the distance kernel: floats, then ints. */
#define IRID_DIST_OUT_FLOATS 9 /* distance, u, v, closest x y z, normal x y z */
#define IRID_DIST_OUT_INTS 3   /* patch (-1: none), normal undefined (0/1), side (-1, 0, 1) */
/* Per-query outputs of the intersection kernel. */
#define IRID_RAY_OUT_FLOATS 6 /* t (-1 on a miss), u, v, normal x y z */
#define IRID_RAY_OUT_INTS 2   /* patch (-1 on a miss), normal undefined (0/1) */

/* A patch set as the kernels see it.  `count` patches. */
typedef struct irid_patchset {
    IRID_GLOBAL const float *ctrl;
    IRID_GLOBAL const int *table;
    IRID_GLOBAL const float *pbox;
    int count;
} irid_patchset;

/* A flattened BVH; nodes == 0 means "no BVH" (queries then test every
 * patch, the brute-force path). */
typedef struct irid_bvh {
    IRID_GLOBAL const float *box;
    IRID_GLOBAL const int *link;
    IRID_GLOBAL const int *prim;
    int nodes;
} irid_bvh;

IRID_FN irid_patchset irid_patchset_make(IRID_GLOBAL const float *ctrl, IRID_GLOBAL const int *table,
                                         IRID_GLOBAL const float *pbox, int count)
{
    irid_patchset s;
    s.ctrl = ctrl;
    s.table = table;
    s.pbox = pbox;
    s.count = count;
    return s;
}

IRID_FN irid_bvh irid_bvh_make(IRID_GLOBAL const float *box, IRID_GLOBAL const int *link,
                               IRID_GLOBAL const int *prim, int nodes)
{
    irid_bvh b;
    b.box = box;
    b.link = link;
    b.prim = prim;
    b.nodes = nodes;
    return b;
}

IRID_FN int irid_patch_first(const irid_patchset *s, int p) { return s->table[IRID_PATCH_INTS * p]; }
IRID_FN int irid_patch_du(const irid_patchset *s, int p) { return s->table[IRID_PATCH_INTS * p + 1]; }
IRID_FN int irid_patch_dv(const irid_patchset *s, int p) { return s->table[IRID_PATCH_INTS * p + 2]; }

#endif /* IRID_PATCH_LAYOUT_H */
