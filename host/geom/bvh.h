/* irid: bvh.h -- the BVH over patch boxes: a binned SAH build on the host,
 * flattened into the buffers of kernels/patch_layout.h (traversed by
 * kernels/bvh.h). */
#ifndef IRID_HOST_BVH_H
#define IRID_HOST_BVH_H

#include <stddef.h>

#include "base/irid_error.h"

typedef struct irid_bvh_data {
    float *box; /* 6 per node */
    int *link;  /* 2 per node */
    int *prim;  /* one per patch, in leaf order */
    int nodes;
    int count; /* patches */
    int depth; /* deepest node (root = 0) */
    int leaves;
} irid_bvh_data;

/* Build over `count` boxes (6 floats each: min xyz, max xyz).  Every node
 * box is inflated by `margin` >= 0 (the hypertexture's soft shell), rounded
 * outward.  Leaves hold at most 4 patches unless the depth cap
 * IRID_BVH_MAX_DEPTH forces a bigger one.  count == 0 gives an empty BVH. */
int irid_bvh_build(const float *boxes, int count, double margin, irid_bvh_data *out, irid_err *err);
void irid_bvh_free(irid_bvh_data *b);
size_t irid_bvh_bytes(const irid_bvh_data *b);

/* Structural check: every patch in exactly one leaf, every box contains its
 * children (or its patches' boxes), children adjacent, depth within the
 * cap.  Returns 0 or -1 with the first problem. */
int irid_bvh_validate(const irid_bvh_data *b, const float *boxes, int count, irid_err *err);

#endif
