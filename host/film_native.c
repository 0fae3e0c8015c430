/* irid: film_native.c -- kernels/film.h in native float (see film_native.h).
 * Built with -O3 -march=native -fopenmp (CMakeLists.txt); the wavelength
 * loop is an OpenMP SIMD loop, points are spread over threads. */
#define IRID_HOST_FLOAT 1
#include "film.h" /* kernels/film.h, real = float */
#include "film_native.h"

#ifdef _OPENMP
#include <omp.h>
#endif

int irid_film_native_threads(void)
{
#ifdef _OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
}

void irid_film_native_eval(int nmedia, const float *media, float n0, int lossless, int npoints,
                           int nlambda, const float *lambda, const float *sincos, float *out)
{
    const int sub = nmedia - 1;
#pragma omp parallel for schedule(static)
    for (int p = 0; p < npoints; p++) {
        const float q0 = n0 * sincos[2 * p + 1];
        const float *lam = lambda + (long)p * nlambda;
        float *o = out + (long)p * 4 * nlambda;
#pragma omp simd
        for (int i = 0; i < nlambda; i++) {
            irid_film_state st;
            irid_film_begin(&st, cplx_make(media[3 * sub], media[3 * sub + 1]), n0, q0, lam[i]);
            for (int m = sub - 1; m >= 0; m--)
                irid_film_push(&st, cplx_make(media[3 * m], media[3 * m + 1]), media[3 * m + 2]);
            irid_film_rt rt = irid_film_finish(&st, lossless);
            o[i] = rt.Rs;
            o[nlambda + i] = rt.Rp;
            o[2 * nlambda + i] = rt.Ts;
            o[3 * nlambda + i] = rt.Tp;
        }
    }
}
