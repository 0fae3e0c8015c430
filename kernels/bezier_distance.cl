/* irid: bezier_distance.cl -- one work item per query point: the distance
 * to the patch set (bezier_distance.h), through the BVH when `nodes` > 0,
 * else over every patch.
 *   points  float[3 n]
 *   outf    float[IRID_DIST_OUT_FLOATS n]: distance, u, v, closest point,
 *           normal (patch_layout.h)
 *   outi    int[IRID_DIST_OUT_INTS n]: patch, normal undefined, side
 * irid_distance_sequences: one work item per sequence of `seqlen`
 * consecutive points (a ray's march samples); with use_hint each query is
 * seeded by the previous one's answer (irid_bz_distance_hinted), else each
 * is answered from scratch, on the same points.
 * Specialization: IRID_BZ_GENERAL=K for models with degrees other than 3x3,
 * and the tolerances and method of bezier_distance.h. */
#include "bezier_distance.h"

static void irid_dist_store(irid_bz_dist r, int g, __global float *outf, __global int *outi)
{
    irid_bz_dist_store(&r, outf + IRID_DIST_OUT_FLOATS * g, outi + IRID_DIST_OUT_INTS * g);
}

__kernel void irid_distance_points(__global const float *ctrl, __global const int *table,
                                   __global const float *pbox, int npatches,
                                   __global const float *bvh_box, __global const int *bvh_link,
                                   __global const int *bvh_prim, int nodes,
                                   __global const float *points, int n, __global float *outf,
                                   __global int *outi)
{
    int g = (int)get_global_id(0);
    if (g >= n)
        return;
    irid_patchset s = irid_patchset_make(ctrl, table, pbox, npatches);
    irid_bvh b = irid_bvh_make(bvh_box, bvh_link, bvh_prim, nodes);
    irid_v3 q = irid_v3_make(points[3 * g], points[3 * g + 1], points[3 * g + 2]);
    irid_dist_store(irid_bz_distance(&s, &b, q), g, outf, outi);
}

__kernel void irid_distance_sequences(__global const float *ctrl, __global const int *table,
                                      __global const float *pbox, int npatches,
                                      __global const float *bvh_box, __global const int *bvh_link,
                                      __global const int *bvh_prim, int nodes,
                                      __global const float *points, int nseq, int seqlen,
                                      int use_hint, float rmax, __global float *outf,
                                      __global int *outi)
{
    int g = (int)get_global_id(0);
    if (g >= nseq)
        return;
    irid_patchset s = irid_patchset_make(ctrl, table, pbox, npatches);
    irid_bvh b = irid_bvh_make(bvh_box, bvh_link, bvh_prim, nodes);
    irid_bz_hint h;
    irid_bz_hint_init(&h);
    for (int k = g * seqlen; k < (g + 1) * seqlen; k++) {
        irid_v3 q = irid_v3_make(points[3 * k], points[3 * k + 1], points[3 * k + 2]);
        irid_dist_store(use_hint ? irid_bz_distance_hinted(&s, &b, q, rmax, &h) : irid_bz_distance(&s, &b, q), k,
                        outf, outi);
    }
}
