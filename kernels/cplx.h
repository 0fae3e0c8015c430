/* irid: cplx.h -- complex arithmetic on lanes (rvec), shared by kernels and
 * host.  Compiled in float on devices, in double on the host for references.
 *
 * Conventions
 *   - A cplx holds one complex number per lane: re and im are rvec.
 *   - No function here branches on data: lane-wise choices use IRID_SEL, so
 *     the same code runs on float16 lanes and on a host double.
 *   - Inf and NaN inputs are not special-cased; finite inputs whose result is
 *     representable give a finite result.
 */
#ifndef IRID_CPLX_H
#define IRID_CPLX_H

#include "compat.h"

typedef struct {
    rvec re;
    rvec im;
} cplx;

IRID_FN cplx cplx_make(rvec re, rvec im)
{
    cplx z;
    z.re = re;
    z.im = im;
    return z;
}

IRID_FN cplx cplx_real(rvec re) { return cplx_make(re, RV(0)); }
IRID_FN cplx cplx_add(cplx a, cplx b) { return cplx_make(a.re + b.re, a.im + b.im); }
IRID_FN cplx cplx_sub(cplx a, cplx b) { return cplx_make(a.re - b.re, a.im - b.im); }
IRID_FN cplx cplx_neg(cplx a) { return cplx_make(-a.re, -a.im); }
IRID_FN cplx cplx_conj(cplx a) { return cplx_make(a.re, -a.im); }
IRID_FN cplx cplx_scale(cplx a, rvec s) { return cplx_make(a.re * s, a.im * s); }

IRID_FN cplx cplx_mul(cplx a, cplx b)
{
    return cplx_make(a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re);
}

/* |a|^2. Overflows for |a| > sqrt(REAL_MAX); use cplx_abs when that matters. */
IRID_FN rvec cplx_abs2(cplx a) { return a.re * a.re + a.im * a.im; }

/* |a| without intermediate overflow or underflow. */
IRID_FN rvec cplx_abs(cplx a) { return hypot(a.re, a.im); }

/* a / b by Smith's algorithm (Smith 1962, CACM 5:435): divide through by the
 * larger component of b, so that neither |b|^2 nor a*conj(b) is formed.
 * Both of Smith's cases are folded into one expression by swapping operands
 * lane-wise:
 *   case |b.re| >= |b.im|:  p = b.re, q = b.im, x = a.re, y = a.im, sign = +1
 *   otherwise:              p = b.im, q = b.re, x = a.im, y = a.re, sign = -1
 *   r = q/p,  den = p + q r,  re = (x + y r)/den,  im = sign (y - x r)/den.
 * Operands above REAL_MAX/4 are scaled by 1/4 first (the result by the exact
 * ratio of the scales), because x + y r and p + q r can reach twice the
 * largest component.  b = 0 gives Inf/NaN, as in C. */
IRID_FN cplx cplx_div(cplx a, cplx b)
{
    rvec big = RV(IRID_REAL_MAX * 0.25);
    rvec sa = IRID_SEL(fmax(fabs(a.re), fabs(a.im)) > big, RV(0.25), RV(1));
    rvec sb = IRID_SEL(fmax(fabs(b.re), fabs(b.im)) > big, RV(0.25), RV(1));
    a = cplx_scale(a, sa);
    b = cplx_scale(b, sb);
    ivec c1 = fabs(b.re) >= fabs(b.im);
    rvec p = IRID_SEL(c1, b.re, b.im);
    rvec q = IRID_SEL(c1, b.im, b.re);
    rvec x = IRID_SEL(c1, a.re, a.im);
    rvec y = IRID_SEL(c1, a.im, a.re);
    rvec r = q / p;
    rvec den = p + q * r;
    rvec f = sb / sa; /* 1, 4 or 1/4: exact */
    rvec re = (x + y * r) / den * f;
    rvec im = (y - x * r) / den * f;
    return cplx_make(re, IRID_SEL(c1, im, -im));
}

IRID_FN cplx cplx_recip(cplx b) { return cplx_div(cplx_real(RV(1)), b); }

/* Principal square root, the branch of C99 csqrt: Re(result) >= 0, with the
 * cut along the negative real axis.  On the cut the sign of a signed-zero
 * imaginary part picks the side: sqrt(-4 + 0i) = 2i, sqrt(-4 - 0i) = -2i, and
 * the imaginary part of the result always carries the sign of z.im.
 * Method: w = sqrt((|x| + |z|)/2), t = |y|/(2w); x >= 0 gives (w, +-t), x < 0
 * gives (t, +-w).  Inputs near REAL_MAX are scaled by 1/4 (result x2) and
 * inputs below 2^-64 by 2^64 (result x2^-32) so that neither |x| + |z| nor its
 * half overflows or loses bits to underflow. */
IRID_FN cplx cplx_sqrt(cplx z)
{
    rvec a = fabs(z.re);
    rvec b = fabs(z.im);
    rvec m = fmax(a, b);
    ivec big = m >= RV(IRID_REAL_MAX * 0.25);
    ivec tiny = m < RV(0x1p-64);
    rvec s = IRID_SEL(big, RV(0.25), IRID_SEL(tiny, RV(0x1p64), RV(1)));
    rvec us = IRID_SEL(big, RV(2), IRID_SEL(tiny, RV(0x1p-32), RV(1)));
    a = a * s;
    b = b * s;
    rvec w = sqrt(RV(0.5) * (a + hypot(a, b)));
    rvec t = IRID_SEL(w > RV(0), b / (RV(2) * w), RV(0));
    ivec neg = z.re < RV(0);
    rvec re = IRID_SEL(neg, t, w) * us;
    rvec im = IRID_SEL(neg, w, t) * us;
    return cplx_make(re, copysign(im, z.im));
}

/* The square root on the branch used for n cos(theta) in absorbing and
 * evanescent layers (see docs/physics.md): Im(result) >= 0, and where
 * Im(result) = 0, Re(result) >= 0.  It is the principal root, negated where
 * the principal root has Im < 0.  For z = N^2 - (n0 sin theta0)^2 with
 * N = n + ik, k >= 0, Im z >= 0 and the principal root already qualifies;
 * the negation matters for inputs with Im z < 0 only. */
IRID_FN cplx cplx_sqrt_upper(cplx z)
{
    cplx p = cplx_sqrt(z);
    ivec flip = p.im < RV(0);
    return cplx_make(IRID_SEL(flip, -p.re, p.re), IRID_SEL(flip, -p.im, p.im));
}

/* Reduce a phase to [-pi, pi]: x - 2 pi rint(x / 2 pi), with 2 pi split in
 * two (Cody & Waite 1980) so the product by the first part is exact for
 * |x| < 2^16 * 2 pi.  Beyond |x| = 2^22 a float phase has no meaningful
 * fractional part; such phases are replaced by 0 so that no lane ever
 * reaches the large-argument path of sin/cos.  That matters on PoCL 3.1,
 * whose vector sin/cos give wrong results in every small-argument lane of a
 * vector that also holds an argument above about 1e7 (found by
 * test_complex). */
IRID_FN rvec irid_reduce_phase(rvec x)
{
    rvec k = rint(x * RV(0.15915494309189535));
    rvec r = (x - k * RV(6.28125)) - k * RV(0.0019353071795864769);
    return IRID_SEL(fabs(x) < RV(4194304.0), r, RV(0));
}

/* exp(i z) = exp(-Im z) (cos Re z + i sin Re z).  Bounded by 1 in magnitude
 * whenever Im z >= 0, which is what the film recurrence relies on. */
IRID_FN cplx cplx_expi(cplx z)
{
    rvec m = exp(-z.im);
    rvec x = irid_reduce_phase(z.re);
    return cplx_make(m * cos(x), m * sin(x));
}

#endif /* IRID_CPLX_H */
