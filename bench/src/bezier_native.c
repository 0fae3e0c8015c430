/* irid: bezier_native.c -- kernels/bezier_distance.h in native float (see
 * bezier_native.h).  Built with -O3 -march=native and OpenMP
 * (CMakeLists.txt).  The loop body is irid_distance_points
 * (kernels/bezier_distance.cl) with the work item index as the loop
 * variable; points go to threads dynamically in chunks of 64, the work
 * group size PoCL runs (IRID_BZ_LOCAL). */
#define IRID_HOST_FLOAT 1
#include "kernels/compat.h" /* kernels/compat.h: real = float, <tgmath.h> */

/* <tgmath.h> maps fmax and fmin to glibc's fmaxf and fminf, which gcc
 * leaves as out-of-line calls (it expands them only under
 * -ffinite-math-only), while the kernels' fmax and fmin are inline (LLVM's
 * maxnum and minnum): about 4000 calls per query on the teapot.  These
 * inline forms have C's semantics (a NaN operand yields the other one; the
 * sign of an equal pair of zeros is unspecified in both). */
#undef fmax
#undef fmin
static inline float native_fmax(float a, float b)
{
    float m = a > b ? a : b;
    return b != b ? a : m;
}
static inline float native_fmin(float a, float b)
{
    float m = a < b ? a : b;
    return b != b ? a : m;
}
#define fmax(a, b) native_fmax((a), (b))
#define fmin(a, b) native_fmin((a), (b))

#include "kernels/bezier_distance.h" /* kernels/bezier_distance.h */
#include "bezier_native.h"

#ifdef _OPENMP
#include <omp.h>
#endif

int irid_bz_native_threads(void)
{
#ifdef _OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
}

double irid_bz_native_tol_uv(void) { return IRID_BZ_TOL_UV; }
int irid_bz_native_newton(void) { return IRID_BZ_NEWTON; }

int irid_bz_native_distance(const irid_patch_buffers *pb, const irid_bvh_data *bvh, const float *points,
                            int n, float *outf, int *outi, irid_err *err)
{
    for (int p = 0; p < pb->count; p++)
        if (pb->table[IRID_PATCH_INTS * p + 1] != 3 || pb->table[IRID_PATCH_INTS * p + 2] != 3)
            return irid_fail(err, "patch %d has degree %d x %d: the native build is the bicubic fast path only", p,
                             pb->table[IRID_PATCH_INTS * p + 1], pb->table[IRID_PATCH_INTS * p + 2]);
    const int nodes = bvh ? bvh->nodes : 0;
    const irid_patchset s = irid_patchset_make(pb->ctrl, pb->table, pb->pbox, pb->count);
    const irid_bvh b = irid_bvh_make(nodes ? bvh->box : NULL, nodes ? bvh->link : NULL,
                                     nodes ? bvh->prim : NULL, nodes);
#pragma omp parallel for schedule(dynamic, 64)
    for (int g = 0; g < n; g++) {
        irid_v3 q = irid_v3_make(points[3 * g], points[3 * g + 1], points[3 * g + 2]);
        irid_bz_dist r = irid_bz_distance(&s, &b, q);
        irid_bz_dist_store(&r, outf + IRID_DIST_OUT_FLOATS * (long)g, outi + IRID_DIST_OUT_INTS * (long)g);
    }
    return 0;
}
