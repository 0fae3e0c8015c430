/* irid: compat.h -- the thin layer that lets one header be compiled both as
 * OpenCL C 1.2 (float, vector lanes) and as host C99/C11 (double by default).
 *
 * Shared headers under kernels/ use only:
 *   real      scalar floating type (float in kernels; double on the host unless
 *             IRID_HOST_FLOAT is defined, for native-float benchmarks; a
 *             counting float class under IRID_HOST_OPCOUNT, C++)
 *   rvec      the lane type: IRID_WIDTH floats in kernels, one real on the host
 *   ivec      the mask type produced by comparing two rvec values
 *   RV(x)     a literal or scalar broadcast to rvec
 *   IRID_SEL(c, a, b)   lane-wise "c ? a : b" (c from an rvec comparison)
 *   IRID_ALL_ZERO(v)    1 when every lane of v is 0 (for branches taken by all lanes)
 *   IRID_FN   storage class for shared functions
 *   IRID_GLOBAL / IRID_CONSTANT   address-space qualifiers
 * and the math functions sqrt, exp, sin, cos, fabs, hypot, copysign, fmax,
 * fmin, floor, which are overloaded in OpenCL C and type-generic on the host
 * through <tgmath.h>.
 */
#ifndef IRID_COMPAT_H
#define IRID_COMPAT_H

#if defined(__OPENCL_C_VERSION__) || defined(__OPENCL_VERSION__)
/* ------------------------------------------------------------ OpenCL C 1.2 */
#define IRID_DEVICE 1
#define IRID_FN static inline
#define IRID_GLOBAL __global
#define IRID_CONSTANT __constant
typedef float real;

#ifndef IRID_WIDTH
#define IRID_WIDTH 1
#endif

#if IRID_WIDTH == 1
typedef float rvec;
typedef int ivec;
#define IRID_ALL_ZERO(v) ((v) == 0.0f)
#define IRID_VLOAD(i, p) ((p)[(i)])
#define IRID_VSTORE(v, i, p) ((p)[(i)] = (v))
#elif IRID_WIDTH == 2
typedef float2 rvec;
typedef int2 ivec;
#define IRID_VLOAD(i, p) vload2((i), (p))
#define IRID_VSTORE(v, i, p) vstore2((v), (i), (p))
#elif IRID_WIDTH == 4
typedef float4 rvec;
typedef int4 ivec;
#define IRID_VLOAD(i, p) vload4((i), (p))
#define IRID_VSTORE(v, i, p) vstore4((v), (i), (p))
#elif IRID_WIDTH == 8
typedef float8 rvec;
typedef int8 ivec;
#define IRID_VLOAD(i, p) vload8((i), (p))
#define IRID_VSTORE(v, i, p) vstore8((v), (i), (p))
#elif IRID_WIDTH == 16
typedef float16 rvec;
typedef int16 ivec;
#define IRID_VLOAD(i, p) vload16((i), (p))
#define IRID_VSTORE(v, i, p) vstore16((v), (i), (p))
#else
#error "IRID_WIDTH must be 1, 2, 4, 8 or 16"
#endif

#define RV(x) ((rvec)(x))
#define IRID_SEL(c, a, b) select((b), (a), (c))
/* every lane of v is 0 (a uniform branch) */
#ifndef IRID_ALL_ZERO
#define IRID_ALL_ZERO(v) all((v) == (rvec)(0.0f))
#endif
/* 1/x where any value near it will do (scale factors that cancel) */
#define IRID_RECIP(x) native_recip(x)
#define IRID_REAL_MAX FLT_MAX
#define IRID_REAL_EPS FLT_EPSILON

#elif defined(IRID_HOST_OPCOUNT)
/* ----------------------------------------------- host C++, counting ops
 * bench/opcount/opcount.cpp: real is its operation-counting float class
 * irid_oc_real, which it declares before including a shared header, with
 * overloads of the math functions listed at the top and irid_oc_select and
 * irid_oc_recip; the shared headers take their float code paths. */
#include <float.h>
#define IRID_HOST 1
#ifndef IRID_HOST_FLOAT
#define IRID_HOST_FLOAT 1
#endif
#define IRID_FN static inline
#define IRID_GLOBAL
#define IRID_CONSTANT const
typedef irid_oc_real real;
#define IRID_REAL_MAX FLT_MAX
#define IRID_REAL_EPS FLT_EPSILON
#define IRID_WIDTH 1
typedef unsigned int uint;
typedef real rvec;
typedef int ivec;
#define RV(x) ((rvec)(x))
#define IRID_SEL(c, a, b) irid_oc_select((c), (a), (b))
#define IRID_ALL_ZERO(v) ((v) == RV(0))
#define IRID_RECIP(x) irid_oc_recip(x)
#define IRID_VLOAD(i, p) ((p)[(i)])
#define IRID_VSTORE(v, i, p) ((p)[(i)] = (v))

#else
/* ------------------------------------------------------------------ host C */
#include <float.h>
#include <tgmath.h>
#define IRID_HOST 1
#define IRID_FN static inline
#define IRID_GLOBAL
#define IRID_CONSTANT const
#ifdef IRID_HOST_FLOAT
typedef float real;
#define IRID_REAL_MAX FLT_MAX
#define IRID_REAL_EPS FLT_EPSILON
#else
typedef double real;
#define IRID_REAL_MAX DBL_MAX
#define IRID_REAL_EPS DBL_EPSILON
#endif
#define IRID_WIDTH 1
typedef unsigned int uint; /* OpenCL's name (C11 allows the same typedef twice) */
typedef real rvec;
typedef int ivec;
#define RV(x) ((rvec)(x))
#define IRID_SEL(c, a, b) ((c) ? (a) : (b))
#define IRID_ALL_ZERO(v) ((v) == RV(0))
#define IRID_RECIP(x) (RV(1) / (x))
#define IRID_VLOAD(i, p) ((p)[(i)])
#define IRID_VSTORE(v, i, p) ((p)[(i)] = (v))
#endif

/* floor of a scalar real.  On the device, by truncation (a round toward zero
 * that is exact below 2^23, where every float with a fraction lies; larger
 * values, infinities and NaN are not converted, and are their own floor) and
 * a step down where that rounded up: the value of floor (though -0 gives
 * +0), at a few instructions, where the device library's floor (PoCL's on
 * the CPU) is a branchy sequence that took half of the marched beetle's
 * shape-chain time (docs/renderer.md).  floor itself on the host. */
#ifdef IRID_DEVICE
IRID_FN float irid_floor(float x)
{
    int small = fabs(x) < 8388608.0f; /* false for NaN */
    float xs = small ? x : 0.0f;      /* (no conversion out of the int range) */
    float t = (float)(int)xs;
    t = t > xs ? t - 1.0f : t;
    return small ? t : x;
}
#else
#define irid_floor(x) floor(x)
#endif

#endif /* IRID_COMPAT_H */
