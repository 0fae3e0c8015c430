/* irid: bezier_intersect.cl -- one work item per ray: the nearest hit with
 * t > tmin on the patch set (bezier_intersect.h), through the BVH when
 * `nodes` > 0, else over every patch.
 *   rays  float[6 n]: origin x y z, direction x y z (hit = o + t d)
 *   outf  float[IRID_RAY_OUT_FLOATS n]: t (-1 on a miss), u, v, normal
 *   outi  int[IRID_RAY_OUT_INTS n]: patch (-1 on a miss), normal undefined
 * Specialization: IRID_BZ_GENERAL=K for models with degrees other than 3x3,
 * and the tolerances of bezier_intersect.h. */
#include "bezier_intersect.h"

__kernel void irid_intersect_rays(__global const float *ctrl, __global const int *table,
                                  __global const float *pbox, int npatches,
                                  __global const float *bvh_box, __global const int *bvh_link,
                                  __global const int *bvh_prim, int nodes, __global const float *rays,
                                  int n, float tmin, __global float *outf, __global int *outi)
{
    int g = (int)get_global_id(0);
    if (g >= n)
        return;
    irid_patchset s = irid_patchset_make(ctrl, table, pbox, npatches);
    irid_bvh b = irid_bvh_make(bvh_box, bvh_link, bvh_prim, nodes);
    __global const float *r = rays + 6 * g;
    irid_v3 o = irid_v3_make(r[0], r[1], r[2]);
    irid_v3 d = irid_v3_make(r[3], r[4], r[5]);
    irid_bz_hit h = irid_bz_intersect(&s, &b, o, d, tmin);
    irid_bz_hit_store(&h, outf + IRID_RAY_OUT_FLOATS * g, outi + IRID_RAY_OUT_INTS * g);
}
