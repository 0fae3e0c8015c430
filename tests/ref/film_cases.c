/* irid: tests/ref/film_cases.c -- see film_cases.h. */
#include "ref/film_cases.h"

#include <math.h>
#include <stdlib.h>

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

double ref_film_exact_angle(double theta) { return acos((double)(float)cos(theta)); }

void ref_film_grid_angles(ref_film_grid *g, int np, const double *deg)
{
    g->np = np;
    for (int p = 0; p < np; p++) {
        g->deg[p] = deg[p];
        g->theta[p] = ref_film_exact_angle(deg[p] * DEG);
    }
}

void ref_film_grid_lambda_step(ref_film_grid *g, double l0, double l1, double step)
{
    g->nl = 0;
    for (double l = l0; l <= l1 + 1e-9 && g->nl < REF_FILM_MAXL; l += step)
        g->lam[g->nl++] = l;
}

int ref_film_eval_device(irid_cl *cl, const irid_stack *s, const irid_film_options *o, const ref_film_grid *g,
                         double *out, irid_err *err)
{
    double lmin = g->lam[0], lmax = g->lam[0];
    for (int i = 1; i < g->nl; i++) {
        lmin = fmin(lmin, g->lam[i]);
        lmax = fmax(lmax, g->lam[i]);
    }
    irid_film_device fd;
    if (irid_film_device_init(&fd, cl, s, lmin, lmax, o, err) != 0)
        return -1;
    size_t n = (size_t)g->np * g->nl;
    float *lf = malloc(sizeof(float) * n), *of = malloc(sizeof(float) * 4 * n);
    float sc[2 * REF_FILM_MAXA];
    int rc = -1;
    if (!lf || !of) {
        irid_fail(err, "out of memory");
        goto done;
    }
    for (int p = 0; p < g->np; p++) {
        sc[2 * p] = (float)sin(g->theta[p]);
        sc[2 * p + 1] = (float)cos(g->theta[p]);
        for (int i = 0; i < g->nl; i++)
            lf[(size_t)p * g->nl + i] = (float)g->lam[i];
    }
    rc = irid_film_device_eval(&fd, g->np, g->nl, lf, sc, of, NULL, err);
    for (int p = 0; rc == 0 && p < g->np; p++)
        for (int c = 0; c < 4; c++)
            for (int i = 0; i < g->nl; i++)
                out[((size_t)p * g->nl + i) * 4 + c] = of[((size_t)p * 4 + c) * g->nl + i];
done:
    irid_film_device_free(&fd);
    free(lf);
    free(of);
    return rc;
}

int ref_film_eval_reference(const irid_stack *s, const ref_film_grid *g, double *out, irid_err *err)
{
    for (int p = 0; p < g->np; p++)
        if (irid_film_reference(s, g->theta[p], g->lam, g->nl, out + (size_t)p * g->nl * 4, err) != 0)
            return -1;
    return 0;
}

double complex ref_film_q(double complex N, double n0, double c0)
{
    double complex q = csqrt(N * N - n0 * n0 + (n0 * c0) * (n0 * c0));
    if (cimag(q) < 0 || (cimag(q) == 0 && creal(q) < 0))
        q = -q;
    return q;
}

ref_film_iface ref_film_fresnel(double complex Na, double complex Nb, double n0, double c0)
{
    double complex ca = ref_film_q(Na, n0, c0) / Na, cb = ref_film_q(Nb, n0, c0) / Nb;
    ref_film_iface f;
    f.rs = (Na * ca - Nb * cb) / (Na * ca + Nb * cb);
    f.ts = 2 * Na * ca / (Na * ca + Nb * cb);
    f.rp = (Nb * ca - Na * cb) / (Nb * ca + Na * cb);
    f.tp = 2 * Na * ca / (Nb * ca + Na * cb);
    return f;
}

void ref_film_airy(double n0, int nfilms, double complex N1, double d, double complex N2, double theta0,
                   double lam, double out[4])
{
    double c0 = cos(theta0);
    double complex c2 = ref_film_q(N2, n0, c0) / N2;
    double complex rs, rp, ts, tp;
    if (nfilms == 0) {
        ref_film_iface f = ref_film_fresnel(n0, N2, n0, c0);
        rs = f.rs, ts = f.ts, rp = f.rp, tp = f.tp;
    } else {
        ref_film_iface a = ref_film_fresnel(n0, N1, n0, c0), b = ref_film_fresnel(N1, N2, n0, c0);
        double complex delta = 2 * PI * ref_film_q(N1, n0, c0) * d / lam;
        double complex e1 = cexp(I * delta), e2 = cexp(2 * I * delta);
        rs = (a.rs + b.rs * e2) / (1 + a.rs * b.rs * e2);
        rp = (a.rp + b.rp * e2) / (1 + a.rp * b.rp * e2);
        ts = a.ts * b.ts * e1 / (1 + a.rs * b.rs * e2);
        tp = a.tp * b.tp * e1 / (1 + a.rp * b.rp * e2);
    }
    double a2s = creal(ts * conj(ts)), a2p = creal(tp * conj(tp));
    out[0] = creal(rs * conj(rs));
    out[1] = creal(rp * conj(rp));
    out[2] = a2s * creal(N2 * c2) / creal(n0 * c0);
    out[3] = a2p * creal(N2 * conj(c2)) / creal(n0 * conj(c0));
}
