/* irid: clang_compat.h -- forced into every library source of the fuzz
 * build (clang): glibc's <complex.h> defines CMPLX only for GCC >= 4.7,
 * and clang reports GCC 4.2, though it has __builtin_complex. */
#ifndef IRID_FUZZ_CLANG_COMPAT_H
#define IRID_FUZZ_CLANG_COMPAT_H
#ifndef CMPLX
#define CMPLX(x, y) __builtin_complex((double)(x), (double)(y))
#endif
#endif
