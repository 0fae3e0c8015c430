/* irid: noise.h -- Ken Perlin's improved gradient noise (K. Perlin, "Improving
 * Noise", SIGGRAPH 2002), the f_noise of Hirayama et al. 2000 (eqs. 20, 21,
 * 25).  Shared by kernels (float) and the host reference (double).
 *
 * The algorithm, as the paper describes it:
 *   - the integer lattice cell (X, Y, Z) of p and the offsets (x, y, z) of p
 *     inside it, each in [0, 1);
 *   - a pseudo-random gradient at every lattice corner, picked by hashing the
 *     corner through Perlin's permutation P of 0..255:
 *     h = P[P[P[X] + Y] + Z] (indices mod 256), one of 12 directions
 *     (+-1,+-1,0), (+-1,0,+-1), (0,+-1,+-1), padded to 16 entries by repeating
 *     (1,1,0), (0,-1,1), (-1,1,0), (0,-1,-1) so that h & 15 selects one;
 *   - at each corner the dot product of its gradient with p - corner;
 *   - the eight values blended by trilinear interpolation with the weights
 *     faded by the quintic 6t^5 - 15t^4 + 10t^3 (zero first and second
 *     derivatives at 0 and 1, which removes the second-order discontinuities
 *     of the 1985 cubic).
 * The result is 0 at every lattice point and periodic with period 256.
 *
 * Scaling to the paper's range [-1, 1] (eq. 20: "the range is [-1, 1]"):
 * screening all 256^3 lattice cells of the period (27 samples each, the
 * best 2048 refined by local ascent) gives max |raw| = 1.0363538, which is
 * also the bound over every possible choice of corner gradients (the noise
 * is a sum of one term per corner, so that bound separates), so this
 * permutation attains it.  irid_noise3 divides by IRID_NOISE_RAW_MAX and
 * clamps to [-1, 1], so the documented range holds exactly and is attained.
 * irid_noise1 is the noise on one line, whose own maximum (0.8924003, the
 * whole 256-period sampled every 1e-5) is smaller; it is scaled by that, so
 * it too spans [-1, 1].
 *
 * Slope (for sphere tracing and the modulation Lipschitz bounds), scaled:
 *   |grad irid_noise3| <= IRID_NOISE3_LIPSCHITZ = 3.8: the largest slope
 *   measured is 3.6375 raw (all cell centres, best 2048 refined), and the
 *   bound over every gradient choice is 3.75 raw (at a cell centre, 0.46875
 *   per corner); 3.8 is 3.75 / 1.0363538 with a 5 % margin;
 *   |d irid_noise1/dt| <= IRID_NOISE1_LIPSCHITZ = 2.8: 2.26747 raw measured
 *   over the whole period every 1e-5, / 0.8924003 = 2.541, times 1.10.
 * Clamping only lowers slopes.  docs/modulation.md has the method.
 *
 * Precision: in float the lattice split p = cell + offset is exact, so a
 * device result differs from the host double one by the rounding of O(1)
 * arithmetic only (at most 9.3e-7 measured up to |p| = 1e4).  A float
 * coordinate of 2^23 or more has no fractional part, so the noise stops
 * varying along that axis.  A NaN coordinate gives NaN.
 *
 * These functions are scalar (one evaluation per ray or sample point), not
 * per wavelength lane, so literals are cast to real rather than wrapped in RV.
 */
#ifndef IRID_NOISE_H
#define IRID_NOISE_H

#include "compat.h"

#ifndef IRID_R
#define IRID_R(x) ((real)(x))
#endif

/* The published table is data shared by every evaluation: a program-scope
 * __constant array on the device, a static const array on the host (static
 * so that each translation unit that includes this header gets its own). */
#ifdef IRID_DEVICE
#define IRID_NOISE_TABLE IRID_CONSTANT
#else
#define IRID_NOISE_TABLE static IRID_CONSTANT
#endif

/* Ken Perlin's permutation of 0..255, as published with "Improving Noise"
 * (SIGGRAPH 2002) and its reference implementation; a fact table. */
IRID_NOISE_TABLE unsigned char irid_perlin_perm[256] = {
    151, 160, 137, 91,  90,  15,  131, 13,  201, 95,  96,  53,  194, 233, 7,   225,
    140, 36,  103, 30,  69,  142, 8,   99,  37,  240, 21,  10,  23,  190, 6,   148,
    247, 120, 234, 75,  0,   26,  197, 62,  94,  252, 219, 203, 117, 35,  11,  32,
    57,  177, 33,  88,  237, 149, 56,  87,  174, 20,  125, 136, 171, 168, 68,  175,
    74,  165, 71,  134, 139, 48,  27,  166, 77,  146, 158, 231, 83,  111, 229, 122,
    60,  211, 133, 230, 220, 105, 92,  41,  55,  46,  245, 40,  244, 102, 143, 54,
    65,  25,  63,  161, 1,   216, 80,  73,  209, 76,  132, 187, 208, 89,  18,  169,
    200, 196, 135, 130, 116, 188, 159, 86,  164, 100, 109, 198, 173, 186, 3,   64,
    52,  217, 226, 250, 124, 123, 5,   202, 38,  147, 118, 126, 255, 82,  85,  212,
    207, 206, 59,  227, 47,  16,  58,  17,  182, 189, 28,  42,  223, 183, 170, 213,
    119, 248, 152, 2,   44,  154, 163, 70,  221, 153, 101, 155, 167, 43,  172, 9,
    129, 22,  39,  253, 19,  98,  108, 110, 79,  113, 224, 232, 178, 185, 112, 104,
    218, 246, 97,  228, 251, 34,  242, 193, 238, 210, 144, 12,  191, 179, 162, 241,
    81,  51,  145, 235, 249, 14,  239, 107, 49,  192, 214, 31,  181, 199, 106, 157,
    184, 84,  204, 176, 115, 121, 50,  45,  127, 4,   150, 254, 138, 236, 205, 93,
    222, 114, 67,  29,  24,  72,  243, 141, 128, 195, 78,  66,  215, 61,  156, 180};

/* The largest |raw noise| (see the header comment): irid_noise3 divides by
 * it, irid_noise1 by the largest on its line. */
#define IRID_NOISE_RAW_MAX 1.0363538
#define IRID_NOISE1_RAW_MAX 0.8924003
/* Slope bounds of the scaled noises (header comment). */
#define IRID_NOISE3_LIPSCHITZ 3.8
#define IRID_NOISE1_LIPSCHITZ 2.8
/* irid_noise1(t) is the raw noise along the line (t, 0.5, 0.5), through the
 * centres of the cells' faces: off the lattice planes, where a third of the
 * gradients would contribute nothing along the line. */
#define IRID_NOISE1_Y 0.5
#define IRID_NOISE1_Z 0.5

/* The quintic fade 6t^5 - 15t^4 + 10t^3, in Horner form. */
IRID_FN real irid_noise_fade(real t)
{
    return t * t * t * (t * (t * IRID_R(6) - IRID_R(15)) + IRID_R(10));
}

/* Dot product of the gradient selected by h & 15 with (x, y, z).  Entries
 * 0-3 are (+-1,+-1,0), 4-7 (+-1,0,+-1), 8-11 (0,+-1,+-1); 12-15 repeat
 * (1,1,0), (0,-1,1), (-1,1,0), (0,-1,-1).  Each gradient has two non-zero
 * components, so the dot product is a signed sum of two offsets: a is the
 * first (x for 0-7, else y), b the second (y for 0-3, x for 12 and 14,
 * else z); bit 0 negates a, bit 1 negates b. */
IRID_FN real irid_noise_grad(int h, real x, real y, real z)
{
    h &= 15;
    real a = h < 8 ? x : y;
    real b = h < 4 ? y : ((h == 12 || h == 14) ? x : z);
    return ((h & 1) ? -a : a) + ((h & 2) ? -b : b);
}

/* Lattice coordinate of a floor()ed value, reduced mod 256 (the noise's
 * period) before the conversion to int, so no input can overflow it.  The
 * reduction is exact: f is an integer and 256 a power of two.  fmax maps a
 * NaN to 0 (a NaN input still gives a NaN result through the offsets). */
IRID_FN int irid_noise_cell(real f)
{
    real m = f - IRID_R(256) * irid_floor(f * IRID_R(0.00390625));
    return (int)fmin(fmax(m, IRID_R(0)), IRID_R(255));
}

IRID_FN real irid_noise_lerp(real t, real a, real b) { return a + t * (b - a); }

/* Perlin's improved noise, unscaled, at (x + sx, y + sy, z + sz) for
 * integer shifts s: the shift moves the lattice exactly instead of being
 * added to a float coordinate (at an offset of 35, float would round the
 * sum to 4e-6, which the noise's slope turns into 1.5e-5). */
IRID_FN real irid_noise3_raw_shifted(real x, real y, real z, int sx, int sy, int sz)
{
    real fx = irid_floor(x), fy = irid_floor(y), fz = irid_floor(z);
    int X = (irid_noise_cell(fx) + (sx & 255)) & 255;
    int Y = (irid_noise_cell(fy) + (sy & 255)) & 255;
    int Z = (irid_noise_cell(fz) + (sz & 255)) & 255;
    /* The offsets: exact for x >= 0 (Sterbenz) and for x <= -1; in (-1, 0)
     * float may round x + 1 up to 1, the continuous limit of the next cell. */
    x -= fx;
    y -= fy;
    z -= fz;
    real u = irid_noise_fade(x), v = irid_noise_fade(y), w = irid_noise_fade(z);

    /* Hashes of the eight corners, (X + i, Y + j, Z + k) -> h_ijk. */
    int a = irid_perlin_perm[X] + Y, b = irid_perlin_perm[(X + 1) & 255] + Y;
    int aa = irid_perlin_perm[a & 255] + Z, ab = irid_perlin_perm[(a + 1) & 255] + Z;
    int ba = irid_perlin_perm[b & 255] + Z, bb = irid_perlin_perm[(b + 1) & 255] + Z;
    int h000 = irid_perlin_perm[aa & 255], h001 = irid_perlin_perm[(aa + 1) & 255];
    int h010 = irid_perlin_perm[ab & 255], h011 = irid_perlin_perm[(ab + 1) & 255];
    int h100 = irid_perlin_perm[ba & 255], h101 = irid_perlin_perm[(ba + 1) & 255];
    int h110 = irid_perlin_perm[bb & 255], h111 = irid_perlin_perm[(bb + 1) & 255];

    real x1 = x - IRID_R(1), y1 = y - IRID_R(1), z1 = z - IRID_R(1);
    /* Along x on the four edges, then along y, then along z. */
    real e00 = irid_noise_lerp(u, irid_noise_grad(h000, x, y, z), irid_noise_grad(h100, x1, y, z));
    real e10 =
        irid_noise_lerp(u, irid_noise_grad(h010, x, y1, z), irid_noise_grad(h110, x1, y1, z));
    real e01 =
        irid_noise_lerp(u, irid_noise_grad(h001, x, y, z1), irid_noise_grad(h101, x1, y, z1));
    real e11 =
        irid_noise_lerp(u, irid_noise_grad(h011, x, y1, z1), irid_noise_grad(h111, x1, y1, z1));
    return irid_noise_lerp(w, irid_noise_lerp(v, e00, e10), irid_noise_lerp(v, e01, e11));
}

/* Perlin's improved noise, unscaled (his reference values: 3.14, 42, 7 gives
 * 0.136919958784). */
IRID_FN real irid_noise3_raw(real x, real y, real z)
{
    return irid_noise3_raw_shifted(x, y, z, 0, 0, 0);
}

/* Clamp to [-1, 1] with comparisons, so that a NaN passes through. */
IRID_FN real irid_noise_clamp1(real n)
{
    return n < IRID_R(-1) ? IRID_R(-1) : (n > IRID_R(1) ? IRID_R(1) : n);
}

/* f_noise of the paper: the improved noise scaled to [-1, 1] and clamped. */
IRID_FN real irid_noise3(real x, real y, real z)
{
    return irid_noise_clamp1(irid_noise3_raw(x, y, z) * IRID_R(1.0 / IRID_NOISE_RAW_MAX));
}

/* irid_noise3(x + sx, y + sy, z + sz) for integer shifts, without rounding
 * the sums (see irid_noise3_raw_shifted). */
IRID_FN real irid_noise3_shifted(real x, real y, real z, int sx, int sy, int sz)
{
    return irid_noise_clamp1(irid_noise3_raw_shifted(x, y, z, sx, sy, sz) *
                             IRID_R(1.0 / IRID_NOISE_RAW_MAX));
}

/* The noise on the line (t, 0.5, 0.5), cell by cell.  There y = z = 0.5 in
 * cell (X, 0, 0), so v = w = fade(0.5) = 1/2 and the lerps in y and z are
 * the mean of the four (y, z) corners; each corner's gradient dot is
 * alpha x + beta (alpha in {0, +-1} the gradient's x, beta its y and z
 * components times the offsets +-1/2), and the lerp in x is linear in its
 * ends, so
 *   raw(t) = lerp(fade(x), A[X] x + B[X], A[X+1] (x - 1) + B[X+1]),
 * x = t - floor(t), with A[X], B[X] the means of alpha and beta over the
 * four corners (X, j, k), j, k in {0, 1}: multiples of 1/8, exact.  The
 * table is derived from irid_perlin_perm by that rule (tests/test_noise.c
 * derives it again and checks irid_noise1 against irid_noise3_raw on the
 * line); two reads per evaluation instead of fourteen. */
IRID_NOISE_TABLE float irid_noise1_line[256][2] = {
    {0.0, 0.0}, {0.5, -0.25}, {0.0, 0.0}, {0.0, 0.0},
    {-0.25, -0.125}, {0.75, 0.375}, {0.0, 0.25}, {0.5, 0.5},
    {-0.5, 0.0}, {-0.75, 0.625}, {-0.5, 0.0}, {0.25, 0.125},
    {-0.25, 0.125}, {-0.25, -0.375}, {0.25, 0.125}, {0.0, 0.0},
    {0.0, 0.5}, {-0.25, 0.125}, {-0.5, 0.0}, {0.0, -0.5},
    {-0.5, 0.0}, {0.0, 0.25}, {0.5, -0.25}, {0.25, 0.125},
    {0.25, 0.625}, {0.0, -0.25}, {0.0, 0.5}, {-0.5, -0.25},
    {-0.75, -0.125}, {0.25, -0.125}, {0.0, 0.5}, {0.75, -0.375},
    {0.25, -0.125}, {0.0, 0.0}, {0.25, -0.125}, {0.5, -0.25},
    {-0.25, -0.125}, {-0.25, -0.125}, {-0.25, 0.125}, {0.0, 0.0},
    {0.0, 0.25}, {0.0, -0.25}, {0.5, 0.25}, {0.25, -0.375},
    {-0.25, -0.125}, {-0.5, -0.5}, {-0.25, -0.125}, {0.75, 0.125},
    {-0.75, 0.125}, {-0.75, -0.125}, {0.5, -0.25}, {-0.25, -0.125},
    {0.25, 0.375}, {0.5, 0.0}, {-0.25, -0.125}, {-0.25, -0.125},
    {0.0, -0.25}, {0.25, 0.125}, {0.25, 0.125}, {-0.75, 0.625},
    {0.25, -0.125}, {0.0, 0.25}, {-0.5, 0.25}, {0.5, 0.25},
    {-0.25, 0.375}, {0.75, 0.375}, {-0.25, -0.125}, {0.25, -0.625},
    {0.0, 0.25}, {0.25, -0.125}, {-0.5, 0.0}, {0.75, 0.125},
    {0.25, 0.375}, {0.0, 0.25}, {-0.5, 0.25}, {0.25, -0.375},
    {-0.25, -0.125}, {-0.25, -0.125}, {0.0, -0.5}, {0.25, -0.125},
    {-0.25, 0.125}, {-0.75, 0.375}, {0.0, -0.25}, {-0.5, 0.5},
    {0.0, -0.25}, {0.0, 0.0}, {0.25, 0.125}, {-0.5, -0.5},
    {0.0, 0.0}, {-0.25, -0.375}, {0.25, -0.125}, {0.0, -0.25},
    {0.25, 0.625}, {0.0, 0.0}, {-0.75, -0.125}, {-0.25, 0.375},
    {0.0, -0.25}, {-0.25, -0.375}, {-0.75, 0.125}, {0.25, -0.125},
    {-0.25, 0.125}, {-0.25, 0.125}, {0.0, -0.25}, {-0.5, -0.75},
    {-0.25, 0.125}, {0.5, 0.0}, {0.25, 0.125}, {0.0, -0.5},
    {-0.5, -0.25}, {0.0, 0.0}, {0.25, -0.125}, {0.5, 0.0},
    {-0.25, -0.125}, {0.0, 0.0}, {0.0, 0.25}, {0.5, 0.25},
    {0.75, 0.375}, {-0.25, -0.625}, {0.25, -0.125}, {0.75, 0.375},
    {-0.25, -0.125}, {0.25, -0.375}, {-1.0, -0.25}, {-0.25, -0.625},
    {-0.5, -0.25}, {0.5, 0.0}, {0.0, 0.0}, {-0.75, 0.125},
    {0.5, -0.25}, {0.25, 0.375}, {-0.25, -0.375}, {-0.25, 0.375},
    {0.5, -0.5}, {0.25, -0.125}, {0.25, -0.125}, {0.0, 0.0},
    {0.75, 0.125}, {0.25, -0.125}, {-0.25, 0.125}, {-0.25, -0.375},
    {0.0, -0.25}, {0.0, -0.25}, {1.0, 0.25}, {-1.0, -0.25},
    {-0.5, -0.25}, {0.25, 0.375}, {-0.25, -0.125}, {0.5, 0.25},
    {0.0, 0.0}, {0.5, -0.5}, {-0.25, -0.125}, {0.0, 0.5},
    {0.5, 0.0}, {0.25, 0.125}, {-0.25, -0.625}, {0.0, -0.25},
    {-0.5, 0.0}, {0.5, -0.75}, {0.25, 0.375}, {-0.75, 0.125},
    {0.5, -0.25}, {0.5, 0.25}, {0.25, 0.375}, {0.25, -0.125},
    {0.5, 0.0}, {-0.5, 0.25}, {-0.5, 0.25}, {-0.25, 0.375},
    {-0.25, 0.625}, {-0.25, -0.125}, {0.0, 0.25}, {0.0, -0.25},
    {0.0, -0.25}, {0.5, 0.25}, {0.0, -0.5}, {-0.25, -0.125},
    {1.0, 0.0}, {-0.5, -0.25}, {0.5, 0.25}, {0.0, 0.25},
    {0.75, -0.125}, {0.0, -0.25}, {-1.0, -0.25}, {-0.75, 0.125},
    {0.25, -0.125}, {0.5, -0.5}, {0.0, -0.25}, {0.5, 0.0},
    {-0.25, 0.375}, {0.25, 0.125}, {0.25, 0.125}, {-0.75, 0.375},
    {0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}, {0.75, -0.125},
    {-0.25, -0.125}, {-0.5, 0.0}, {0.25, -0.125}, {-0.25, 0.125},
    {0.25, -0.125}, {-0.5, 0.0}, {-0.5, 0.25}, {0.5, 0.25},
    {0.25, 0.375}, {-0.25, -0.125}, {0.25, 0.125}, {0.25, -0.125},
    {-0.25, -0.625}, {-0.25, -0.125}, {0.0, 0.25}, {0.5, -0.25},
    {0.0, 0.25}, {0.5, -0.25}, {0.25, -0.375}, {-0.25, 0.125},
    {0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}, {0.5, 0.0},
    {0.0, -0.25}, {0.0, 0.25}, {0.5, 0.25}, {-0.5, 0.5},
    {0.25, 0.375}, {0.0, 0.0}, {-0.25, 0.875}, {0.0, 0.0},
    {0.75, 0.125}, {0.0, 0.5}, {-0.5, 0.25}, {0.25, 0.125},
    {-0.5, 0.0}, {-0.25, -0.125}, {0.0, 0.25}, {-0.25, 0.125},
    {0.25, -0.125}, {0.25, -0.375}, {0.0, 0.0}, {0.5, 0.25},
    {0.0, 0.0}, {0.5, 0.25}, {-0.5, 0.5}, {0.0, 0.25},
    {-0.25, -0.125}, {-0.5, -0.25}, {0.0, 0.25}, {0.25, 0.375},
    {0.25, -0.125}, {-0.25, -0.125}, {0.5, 0.25}, {0.0, -0.25},
    {-0.25, -0.375}, {0.25, -0.375}, {-0.25, 0.125}, {-0.75, -0.125},
};

/* The raw noise on the line at t + s for an integer shift s (s = 0: t). */
IRID_FN real irid_noise1_raw_shifted(real t, int s)
{
    real f = irid_floor(t);
    int X = (irid_noise_cell(f) + (s & 255)) & 255, X1 = (X + 1) & 255;
    real x = t - f;
    real e0 = irid_noise1_line[X][0] * x + irid_noise1_line[X][1];
    real e1 = irid_noise1_line[X1][0] * (x - IRID_R(1)) + irid_noise1_line[X1][1];
    return irid_noise_lerp(irid_noise_fade(x), e0, e1);
}

/* 1-D noise (eq. 25's f_noise(t)): the raw noise along the line
 * (t, 0.5, 0.5) (irid_noise1_line), scaled by its own maximum to span
 * [-1, 1] and clamped.  Not 0 at integer t; periodic with period 256. */
IRID_FN real irid_noise1(real t)
{
    return irid_noise_clamp1(irid_noise1_raw_shifted(t, 0) * IRID_R(1.0 / IRID_NOISE1_RAW_MAX));
}

/* irid_noise1(t + s) for an integer shift s, without rounding the sum. */
IRID_FN real irid_noise1_shifted(real t, int s)
{
    return irid_noise_clamp1(irid_noise1_raw_shifted(t, s) * IRID_R(1.0 / IRID_NOISE1_RAW_MAX));
}

#endif /* IRID_NOISE_H */
