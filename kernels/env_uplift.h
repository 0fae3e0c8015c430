/* irid: env_uplift.h -- the RGB-to-spectrum uplift of environment maps,
 * shared by the host (double: the matrix, references, tests) and
 * kernels/render.cl (float lanes).
 *
 * A linear sRGB texel (r, g, b) becomes the radiance spectrum
 *   L(l) = D65(l) * (c_b w_b(l) + c_g w_g(l) + c_r w_r(l)),  c = K (r, g, b),
 * D65 relative (1 at 560 nm, the renderer's "d65" spectrum), w_b, w_g, w_r
 * three smooth bands that sum to 1 at every wavelength (a blue band below
 * 490 nm, a red one above 590 nm, green between, each edge a smoothstep
 * 20 nm wide), and K = P^-1 M: M takes linear sRGB to XYZ (IEC 61966-2-1),
 * P_ic is the XYZ (in the renderer's normalisation, Y = 1 for the D65
 * environment of intensity 1) of D65 w_c.  So a texel's spectrum has exactly
 * the texel's colour through the renderer's own colour pipeline, and since
 * the bands sum to 1 and M maps white to D65, a grey texel (v, v, v) is the
 * D65 spectrum times v (K (1, 1, 1) = (1, 1, 1) up to the rounding of the
 * tables).  Saturated colours can need a negative band coefficient; the
 * radiance is then clipped at 0 per wavelength (the clipped part of the
 * spectrum, and so of the colour, is lost: the host counts such texels).
 */
#ifndef IRID_ENV_UPLIFT_H
#define IRID_ENV_UPLIFT_H

#include "compat.h"

#define IRID_ENV_BLUE_EDGE 490.0
#define IRID_ENV_RED_EDGE 590.0
#define IRID_ENV_EDGE_WIDTH 20.0

/* 0 below edge - width/2, 1 above edge + width/2, a smoothstep between */
IRID_FN rvec irid_env_ramp(rvec lam, real edge)
{
    rvec t = (lam - RV(edge - (real)(0.5 * IRID_ENV_EDGE_WIDTH))) * RV((real)(1.0 / IRID_ENV_EDGE_WIDTH));
    t = fmin(fmax(t, RV(0)), RV(1));
    return t * t * (RV(3) - RV(2) * t);
}

/* The band weights at the lanes' wavelengths (nm). */
IRID_FN void irid_env_bands(rvec lam, rvec *wb, rvec *wg, rvec *wr)
{
    *wb = RV(1) - irid_env_ramp(lam, (real)IRID_ENV_BLUE_EDGE);
    *wr = irid_env_ramp(lam, (real)IRID_ENV_RED_EDGE);
    *wg = RV(1) - *wb - *wr;
}

/* L(l) / D65(l) for band coefficients (cb, cg, cr), not yet clipped. */
IRID_FN rvec irid_env_uplift(rvec lam, real cb, real cg, real cr)
{
    rvec wb, wg, wr;
    irid_env_bands(lam, &wb, &wg, &wr);
    return RV(cb) * wb + RV(cg) * wg + RV(cr) * wr;
}

#endif
