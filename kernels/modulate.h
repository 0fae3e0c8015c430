/* irid: modulate.h -- the primitives of the modulation functions that
 * fluctuate film thickness and index (Hirayama et al. 2000, eqs. 8-9, 20-23)
 * and the hypertexture density (eqs. 6, 24-25).  Shared by kernels (float)
 * and the host reference (double); chains of them are described in JSON and
 * turned into OpenCL C by host/modulation.c (docs/modulation.md).
 *
 * All functions are scalar in real: they run once per ray sample or film
 * evaluation, not per wavelength lane.  Slope bounds, used by
 * irid_mod_lipschitz for sphere tracing, are stated beside each function.
 * Clamps are written with comparisons, not fmin/fmax, so that a NaN passes
 * through instead of being turned into a plausible number.
 */
#ifndef IRID_MODULATE_H
#define IRID_MODULATE_H

#include "noise.h"

/* ---------------------------------------------------------------- basics */

/* constant c, whatever the input. */
IRID_FN real irid_mod_constant(real value, real c)
{
    (void)value;
    return c;
}

IRID_FN real irid_mod_scale(real value, real k) { return value * k; }
IRID_FN real irid_mod_offset(real value, real k) { return value + k; }

/* Clamp to [lo, hi] (lo <= hi), and its one-sided forms. */
IRID_FN real irid_mod_clamp(real value, real lo, real hi)
{
    return value < lo ? lo : (value > hi ? hi : value);
}
IRID_FN real irid_mod_at_least(real value, real lo) { return value < lo ? lo : value; }
IRID_FN real irid_mod_at_most(real value, real hi) { return value > hi ? hi : value; }

/* ------------------------------------------------------------ eq. 25: f0 */

/* f0(t) = (1 + f_noise(t)) t, with f_noise = irid_noise1 in [-1, 1], so
 * f0(t) lies between 0 and 2t.  Slope: |f0'(t)| = |1 + n + t n'| <=
 * 2 + |t| IRID_NOISE1_LIPSCHITZ. */
IRID_FN real irid_mod_f0(real t) { return (IRID_R(1) + irid_noise1(t)) * t; }

/* -------------------------------------------------- f1: a periodic ridge */

/* The paper uses f1 (its Fig. 9, not reproduced) as f1(f0(5u), f0(0.2),
 * f0(0.1)) and f1(f0(10u), f0(0.05), f0(0.01)): a frequency-scaled
 * parameter, a height and a width.  irid's f1 is a smooth ridge of period 1
 * in t, centred on t = k + 1/2:
 *
 *   s = frac(t) - 1/2 in [-1/2, 1/2),  w = min(width, 1/2),
 *   f1(t, h, width) = h (1 - (s/w)^2)^2  for |s| < w,  0 elsewhere,
 *
 * and 0 for width <= 0.  The bump is C1 (value and slope vanish at |s| = w),
 * so with w <= 1/2 the periodic function is C1 everywhere; it is h at the
 * crest and 0 at integer t.  Subtracted from a density (eq. 24) it carves a
 * groove of depth h (in density units) and half-width w (in periods) along
 * every line t = k + 1/2.
 * Slopes: |df1/dt| <= |h| IRID_RIDGE_SLOPE / w, with IRID_RIDGE_SLOPE =
 * max 4 r (1 - r^2) = 8 / (3 sqrt 3) at r = |s|/w = 1/sqrt 3;
 * |df1/dh| <= 1; |df1/dwidth| <= |h| / w (max 4 r^2 (1 - r^2) = 1 at
 * r^2 = 1/2), for width > 0. */
#define IRID_RIDGE_SLOPE 1.5396007178390021
#define IRID_RIDGE_WIDTH_SLOPE 1.0

IRID_FN real irid_mod_ridge(real t, real height, real width)
{
    real w = width < IRID_R(0.5) ? width : IRID_R(0.5);
    real s = t - irid_floor(t) - IRID_R(0.5);
    real r = s / (w > IRID_R(0) ? w : IRID_R(1)); /* no division by <= 0 */
    real b = IRID_R(1) - r * r;
    b = b < IRID_R(0) ? IRID_R(0) : b * b;
    /* width <= 0: no ridge; a NaN width stays NaN. */
    return width > IRID_R(0) ? height * b : (width <= IRID_R(0) ? IRID_R(0) : width);
}

/* ----------------------------------------------- eq. 23: the band g(u) */

/* A trapezoid of the given height: 0 outside [lo, hi], `height` on
 * [lo + ramp, hi - ramp], linear on the two ramps between (0 < ramp <=
 * (hi - lo)/2):
 *   band = height * clamp((halfw - |centre - t|) / ramp, 0, 1),
 *   centre = (lo + hi)/2, halfw = (hi - lo)/2.
 * Continuous; slope |height| / ramp on the ramps, 0 elsewhere. */
IRID_FN real irid_mod_band(real t, real lo, real hi, real ramp, real height)
{
    real centre = IRID_R(0.5) * (lo + hi), halfw = IRID_R(0.5) * (hi - lo);
    return height * irid_mod_clamp((halfw - fabs(centre - t)) / ramp, IRID_R(0), IRID_R(1));
}

/* Eq. 23 in its continuous reading (docs/modulation.md): 0 outside
 * [0.6, 0.8], 10 on [0.65, 0.75], 10 (0.1 - |0.7 - u|) / 0.05 on the ramps.
 * (As printed the ramp reads |0.5 - u|, which does not meet the band.)
 * The same trapezoid as irid_mod_band(u, 0.6, 0.8, 0.05, 10), written as
 * 10 clamp(2 - 20 |0.7 - u|, 0, 1) so that in float only 0.7 is rounded:
 * with slope 200, forming the centre and half-width from 0.6 and 0.8 would
 * add about 1e-5 of error. */
IRID_FN real irid_mod_g23(real u)
{
    return IRID_R(10) *
           irid_mod_clamp(IRID_R(2) - IRID_R(20) * fabs(IRID_R(0.7) - u), IRID_R(0), IRID_R(1));
}

#endif /* IRID_MODULATE_H */
