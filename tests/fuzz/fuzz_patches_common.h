/* irid: fuzz_patches_common.h -- what the patch targets do with a parsed
 * model: the bounds and the float device buffers. */
#ifndef IRID_FUZZ_PATCHES_COMMON_H
#define IRID_FUZZ_PATCHES_COMMON_H

#include "geom/patches.h"

static inline void fuzz_use_patches(irid_patch_model *m)
{
    irid_err err;
    double lo[3], hi[3];
    if (m->count > 0) {
        irid_patches_bounds(m, lo, hi);
        (void)irid_patches_diagonal(m);
    }
    (void)irid_patches_max_degree(m);
    (void)irid_patches_all_bicubic(m);
    irid_patch_buffers b;
    if (irid_patches_to_buffers(m, &b, &err) == 0)
        irid_patch_buffers_free(&b);
}

#endif
