/* irid: film_native.c -- kernels/film.h in native float (see film_native.h).
 * Built with -O3 -march=native and OpenMP (CMakeLists.txt).  The structure
 * follows film.cl's non-dispersive path: per shading point, the angle-only
 * Fresnel coefficients and phase parts are computed once (scalar), then the
 * wavelengths run as an OpenMP SIMD loop; points are spread over threads. */
#define IRID_HOST_FLOAT 1
#include "kernels/film.h" /* kernels/film.h, real = float */
#include "film_native.h"

#include <stdlib.h>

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

#define NATIVE_MAX_MEDIA 4098

void irid_film_native_eval(int nmedia, const float *media, float n0, int lossless, int npoints,
                           int nlambda, const float *lambda, const float *sincos, float *out)
{
    const int sub = nmedia - 1;
#pragma omp parallel
    {
        irid_fresnel *f = malloc(sizeof *f * (size_t)nmedia);
        float *ph = malloc(sizeof(float) * 3 * (size_t)nmedia);
#pragma omp for schedule(static)
        for (int p = 0; p < npoints; p++) {
            const float q0 = n0 * sincos[2 * p + 1], q02 = q0 * q0;
            /* boundary b (1..sub) in f[b - 1]; phase parts of medium m in ph[3m..] */
            cplx ab = cplx_make(media[3 * sub], media[3 * sub + 1]);
            cplx qb = irid_film_q(ab, q02);
            for (int b = sub; b >= 1; b--) {
                const float *ma = media + 3 * (b - 1);
                cplx aa = cplx_make(ma[0], ma[1]);
                cplx qa = irid_film_q(aa, q02);
                f[b - 1] = irid_film_fresnel(cplx_make(aa.re + n0 * n0, aa.im), qa,
                                             cplx_make(ab.re + n0 * n0, ab.im), qb);
                float hi = qa.re * ma[2];
                ph[3 * (b - 1)] = hi;
                ph[3 * (b - 1) + 1] = fmaf(qa.re, ma[2], -hi);
                ph[3 * (b - 1) + 2] = qa.im * ma[2];
                ab = aa;
                qb = qa;
            }
            const float *lam = lambda + (long)p * nlambda;
            float *o = out + (long)p * 4 * nlambda;
            irid_film_state st0;
            irid_film_begin(&st0, cplx_make(media[3 * sub], media[3 * sub + 1]), n0, q0, 1.0f);
#pragma omp simd
            for (int i = 0; i < nlambda; i++) {
                irid_film_state st = st0;
                float inv_lam = 1.0f / lam[i];
                /* the seed (eqs. 1-2), then eqs. 3-4 upwards */
                cplx ns = f[sub - 1].rs, np = f[sub - 1].rp, ts = f[sub - 1].ts, tp = f[sub - 1].tp;
                cplx ds = cplx_real(1.0f), dp = ds;
                for (int b = sub - 1; b >= 1; b--) {
                    cplx e = irid_film_phase_parts(ph[3 * b], ph[3 * b + 1], ph[3 * b + 2], lam[i],
                                                   inv_lam, 1);
                    cplx e2 = cplx_mul(e, e);
                    int rn = (b % IRID_FILM_RENORM) == 0;
                    irid_film_step1(f[b - 1].rs, f[b - 1].ts, e, e2, &ns, &ds, &ts, rn);
                    irid_film_step1(f[b - 1].rp, f[b - 1].tp, e, e2, &np, &dp, &tp, rn);
                }
                st.ns = ns;
                st.ds = ds;
                st.np = np;
                st.dp = dp;
                st.ts = ts;
                st.tp = tp;
                irid_film_rt rt = irid_film_finish(&st, lossless);
                o[i] = rt.Rs;
                o[nlambda + i] = rt.Rp;
                o[2 * nlambda + i] = rt.Ts;
                o[3 * nlambda + i] = rt.Tp;
            }
        }
        free(f);
        free(ph);
    }
}
