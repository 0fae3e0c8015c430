/* irid: modulate_selftest.cl -- evaluates the noise (noise.h) and the
 * modulation primitives (modulate.h) in float on arrays of inputs, so that
 * tests/test_noise.c and tests/test_modulation.c can compare them with the
 * host reference (fp64).  One work item per input.  Emitted modulation
 * chains are tested by appending their code to this file's source. */
#include "modulate.h"

/* p: n points (x, y, z).  out: three planes of n floats:
 *   0 irid_noise3_raw(p)   1 irid_noise3(p)   2 irid_noise1(p.x) */
__kernel void noise_eval(__global const float *p, __global float *out, int n)
{
    int i = (int)get_global_id(0);
    if (i >= n)
        return;
    float x = p[3 * i], y = p[3 * i + 1], z = p[3 * i + 2];
    out[i] = irid_noise3_raw(x, y, z);
    out[n + i] = irid_noise3(x, y, z);
    out[2 * n + i] = irid_noise1(x);
}

/* a: n records (t, h, w, lo, hi, ramp).  out: five planes of n floats:
 *   0 f0(t)   1 ridge(t, h, w)   2 band(t, lo, hi, ramp, h)   3 g23(t)
 *   4 clamp(t, lo, hi) */
__kernel void prims_eval(__global const float *a, __global float *out, int n)
{
    int i = (int)get_global_id(0);
    if (i >= n)
        return;
    __global const float *r = a + 6 * i;
    out[i] = irid_mod_f0(r[0]);
    out[n + i] = irid_mod_ridge(r[0], r[1], r[2]);
    out[2 * n + i] = irid_mod_band(r[0], r[3], r[4], r[5], r[1]);
    out[3 * n + i] = irid_mod_g23(r[0]);
    out[4 * n + i] = irid_mod_clamp(r[0], r[3], r[4]);
}

/* a: n floats.  out: irid_floor of each (compat.h), for its comparison with
 * the C library's floor */
__kernel void floor_eval(__global const float *a, __global float *out, int n)
{
    int i = (int)get_global_id(0);
    if (i >= n)
        return;
    out[i] = irid_floor(a[i]);
}
