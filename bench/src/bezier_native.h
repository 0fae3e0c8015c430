/* irid: bezier_native.h -- the shared point-to-patch distance search
 * (kernels/bezier_distance.h with kernels/bvh.h) compiled natively in float
 * with -O3 -march=native and OpenMP, as a benchmark peer of the OpenCL
 * distance kernel on the same CPU.  It reads the very buffers the device
 * gets (irid_patches_to_buffers, irid_bvh_build) and writes the kernel's
 * output layout (kernels/patch_layout.h).
 *
 * Only what the kernel decides at run time varies here: the BVH or brute
 * force.  The kernel's compile-time choices are fixed at the header's
 * defaults: Bezier clipping (IRID_BZ_METHOD 0), IRID_BZ_TOL_UV,
 * IRID_BZ_NEWTON, and the bicubic fast path (no IRID_BZ_GENERAL), so every
 * patch must be of degree 3 x 3. */
#ifndef IRID_BEZIER_NATIVE_H
#define IRID_BEZIER_NATIVE_H

#include "geom/bvh.h"
#include "base/irid_error.h"
#include "geom/patches.h"

/* Distances for n points (3 floats each): outf gets IRID_DIST_OUT_FLOATS
 * and outi IRID_DIST_OUT_INTS per point, as irid_distance_points writes
 * them.  bvh NULL (or with 0 nodes) tests every patch.  Points are spread
 * over OpenMP threads.  Fails with a message when a patch is not bicubic. */
int irid_bz_native_distance(const irid_patch_buffers *pb, const irid_bvh_data *bvh, const float *points,
                            int n, float *outf, int *outi, irid_err *err);

/* Threads OpenMP will use (1 when built without OpenMP). */
int irid_bz_native_threads(void);

/* The settings compiled in, for printing: clip tolerance and polish steps. */
double irid_bz_native_tol_uv(void);
int irid_bz_native_newton(void);

#endif
