/* irid: complex_selftest.cl -- evaluates every cplx.h helper on arrays of
 * inputs, so tests can compare the device float results with the host reference.
 * Each work item handles IRID_WIDTH consecutive elements (n is a multiple of
 * IRID_WIDTH).  Output planes, each n floats, in this order:
 *   0,1 mul(a,b)   2,3 div(a,b)   4,5 sqrt(a)   6,7 sqrt_upper(a)
 *   8,9 expi(a)    10 abs(a)                                              */
#include "cplx.h"

#define IRID_SELFTEST_PLANES 11

__kernel void complex_ops(__global const float *are, __global const float *aim,
                          __global const float *bre, __global const float *bim,
                          __global float *out, int n)
{
    int g = (int)get_global_id(0);
    if (g * IRID_WIDTH >= n)
        return;
    cplx a = cplx_make(IRID_VLOAD(g, are), IRID_VLOAD(g, aim));
    cplx b = cplx_make(IRID_VLOAD(g, bre), IRID_VLOAD(g, bim));
    cplx r[5];
    r[0] = cplx_mul(a, b);
    r[1] = cplx_div(a, b);
    r[2] = cplx_sqrt(a);
    r[3] = cplx_sqrt_upper(a);
    r[4] = cplx_expi(a);
    for (int k = 0; k < 5; k++) {
        IRID_VSTORE(r[k].re, g, out + (2 * k) * n);
        IRID_VSTORE(r[k].im, g, out + (2 * k + 1) * n);
    }
    IRID_VSTORE(cplx_abs(a), g, out + 10 * n);
}
