/* irid: selftest_complex.c -- cplx.h against glibc's complex double. */
#include "cl/selftest_complex.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cl/cl_launch.h"
#include "kernels/cplx.h" /* host double build of the shared header */

static const char *const op_names[IRID_CPLX_OPS] = {"mul", "div", "sqrt", "sqrt_upper", "expi",
                                                    "abs"};

/* Hard inputs: huge and tiny magnitudes (where a naive |b|^2 over- or
 * underflows in float), signed zeros, both sides of the negative real axis
 * (the branch cut of sqrt), large phase arguments. */
typedef struct cplx_case {
    float ar, ai, br, bi;
} cplx_case;

static const cplx_case cases[] = {
    {1.0f, 2.0f, 3.0f, -4.0f},
    {-0.75f, 0.125f, 0.5f, 0.25f},
    {1e30f, 1e30f, 1e30f, 1e-30f},    /* Smith: |b|^2 would overflow */
    {1e-30f, 2e-30f, 3e-30f, 1e-30f}, /* Smith: |b|^2 would underflow */
    {1.0f, 0.0f, 1e-20f, 1e-20f},
    {3e38f, 1e38f, 2.0f, 1.0f},
    {-2e38f, 3e38f, 1e38f, -3e38f},
    {3.4e38f, 3.4e38f, 1.0f, 0.0f}, /* sqrt near FLT_MAX */
    {-3e38f, 1e30f, 1.0f, 1.0f},
    {1e-37f, 1e-37f, 1.0f, 1.0f},   /* tiny: sqrt rescales */
    {-1e-36f, 0.0f, 1.0f, 0.0f},
    {2e-30f, -5e-31f, 1e-5f, 1e-5f},
    {0.0f, 0.0f, 1.0f, 0.0f},       /* signed zeros */
    {-0.0f, 0.0f, 1.0f, 0.0f},
    {0.0f, -0.0f, 1.0f, 0.0f},
    {-0.0f, -0.0f, 1.0f, 0.0f},
    {-4.0f, 0.0f, 1.0f, 0.0f},      /* on the branch cut, both sides */
    {-4.0f, -0.0f, 1.0f, 0.0f},
    {-1.0f, 1e-30f, 1.0f, 0.0f},    /* just off the cut */
    {-1.0f, -1e-30f, 1.0f, 0.0f},
    {4.0f, -0.0f, 1.0f, 0.0f},
    {0.0f, 4.0f, 0.0f, 1.0f},
    {0.0f, -4.0f, 0.0f, -1.0f},
    {1.0f, 0.5f, 0.0f, 2.0f},
    {100.0f, -2.0f, -1.0f, 0.0f},
    {1e4f, 0.0f, 1.0f, 1.0f},       /* large phase */
    {-3.0e5f, 1e-3f, 1.0f, 1.0f},   /* large phase, reduced exactly */
    {1e8f, 0.5f, 1e-30f, 0.0f},     /* a lane past the reduction range */
    {3e-30f, 0.0f, 1.0f, 1.0f},     /* ... next to a tiny phase */
    {0.0f, 80.0f, 1.0f, 0.0f},      /* exp(-80) */
    {0.0f, -80.0f, 1.0f, 0.0f},     /* exp(+80) */
    {2e38f, 2e38f, 7.0f, 3.0f},     /* abs without overflow */
    {1e-38f, 1e-38f, 3.0f, 7.0f},
    {5.0f, 12.0f, 1e-3f, 1e3f},
    {-7.25f, -3.5f, -1e3f, 1e-3f},
};
#define NCASES ((int)(sizeof cases / sizeof cases[0]))

int irid_cplx_close(double kre, double kim, double rre, double rim, double tol)
{
    if (!isfinite(kre) || !isfinite(kim))
        return 0;
    double e = hypot(kre - rre, kim - rim);
    return e <= tol * hypot(rre, rim) + 1e-37;
}

/* Reference results in double; returns 0 when the op is not representable
 * in float for this input (the op is then not checked). */
static int reference(int op, const cplx_case *c, double *re, double *im)
{
    double complex a = CMPLX(c->ar, c->ai), b = CMPLX(c->br, c->bi), r;
    switch (op) {
    case 0: {
        double m = fmax(fmax(fabs((double)c->ar * c->br), fabs((double)c->ai * c->bi)),
                        fmax(fabs((double)c->ar * c->bi), fabs((double)c->ai * c->br)));
        if (m > FLT_MAX) /* cplx_mul is the plain product: no overflow guard */
            return 0;
        r = a * b;
        break;
    }
    case 1:
        r = a / b;
        break;
    case 2:
        r = csqrt(a);
        break;
    case 3:
        r = csqrt(a);
        if (cimag(r) < 0)
            r = -r;
        break;
    case 4:
        /* Phases beyond 2^22 have no fractional part in float; cplx_expi
         * documents them as unsupported (see irid_reduce_phase). */
        if (fabs((double)c->ar) >= 4194304.0 && exp(-(double)c->ai) > 1e-37)
            return 0;
        r = cexp(CMPLX(-cimag(a), creal(a)));
        break;
    default:
        r = CMPLX(cabs(a), 0.0);
        break;
    }
    *re = creal(r);
    *im = cimag(r);
    return fabs(*re) < 1e38 && fabs(*im) < 1e38;
}

/* Exact sign agreement where a result component is zero (signed zeros and
 * the two sides of the branch cut). */
static int signs_ok(int op, double kre, double kim, double rre, double rim)
{
    if (op != 2 && op != 3)
        return 1;
    if (rre == 0.0 && kre == 0.0 && signbit(rre) != signbit(kre))
        return 0;
    if (rim == 0.0 && kim == 0.0 && signbit(rim) != signbit(kim))
        return 0;
    if (rim != 0.0 && signbit(rim) != signbit(kim))
        return 0;
    return 1;
}

static void record(irid_selftest_result *res, int op, double kre, double kim, const cplx_case *c,
                   double tol, FILE *report)
{
    double rre, rim;
    if (!reference(op, c, &rre, &rim))
        return;
    res->checked++;
    double e = hypot(kre - rre, kim - rim) / fmax(hypot(rre, rim), 1e-300);
    if (!isfinite(kre) || !isfinite(kim))
        e = INFINITY;
    if (e > res->worst[op])
        res->worst[op] = e;
    int ok = irid_cplx_close(kre, kim, rre, rim, tol) && signs_ok(op, kre, kim, rre, rim);
    if (!ok) {
        res->failed++;
        if (report)
            fprintf(report, "  FAIL %s(%.9g%+.9gi, %.9g%+.9gi): got %.9g%+.9gi, want %.9g%+.9gi\n",
                    op_names[op], c->ar, c->ai, c->br, c->bi, kre, kim, rre, rim);
    }
}

static void print_table(FILE *report, const char *title, const irid_selftest_result *res,
                        double tol)
{
    if (!report)
        return;
    fprintf(report, "%s: %d checks, %d failed (normwise tolerance %.0e)\n", title, res->checked,
            res->failed, tol);
    for (int op = 0; op < IRID_CPLX_OPS; op++)
        fprintf(report, "  %-11s worst relative error %.2e\n", op_names[op], res->worst[op]);
}

void irid_selftest_complex_host(FILE *report, irid_selftest_result *res)
{
    memset(res, 0, sizeof *res);
    for (int i = 0; i < NCASES; i++) {
        const cplx_case *c = &cases[i];
        cplx a = cplx_make(c->ar, c->ai), b = cplx_make(c->br, c->bi);
        cplx r[5] = {cplx_mul(a, b), cplx_div(a, b), cplx_sqrt(a), cplx_sqrt_upper(a),
                     cplx_expi(a)};
        for (int op = 0; op < 5; op++)
            record(res, op, r[op].re, r[op].im, c, IRID_CPLX_TOL_DOUBLE, report);
        record(res, 5, cplx_abs(a), 0.0, c, IRID_CPLX_TOL_DOUBLE, report);
    }
    print_table(report, "cplx.h, host double vs glibc", res, IRID_CPLX_TOL_DOUBLE);
}

int irid_selftest_complex_device(irid_cl *cl, int width, FILE *report, irid_selftest_result *res,
                                 irid_err *err)
{
    memset(res, 0, sizeof *res);
    int n = (NCASES + width - 1) / width * width;
    float *buf = calloc((size_t)n * 15, sizeof(float));
    if (!buf)
        return irid_fail(err, "out of memory");
    float *are = buf, *aim = buf + n, *bre = buf + 2 * n, *bim = buf + 3 * n, *out = buf + 4 * n;
    for (int i = 0; i < n; i++) {
        const cplx_case *c = &cases[i % NCASES];
        are[i] = c->ar;
        aim[i] = c->ai;
        bre[i] = c->br;
        bim[i] = c->bi;
    }
    char opts[64];
    snprintf(opts, sizeof opts, "-DIRID_WIDTH=%d", width);
    irid_program prog;
    if (irid_program_build(cl, "complex_selftest.cl", opts, &prog, err) != 0) {
        free(buf);
        return -1;
    }
    size_t fb = (size_t)n * sizeof(float);
    irid_arg args[] = {IRID_IN(are, fb), IRID_IN(aim, fb), IRID_IN(bre, fb), IRID_IN(bim, fb),
                       IRID_OUT(out, fb * 11), IRID_VALUE(&n)};
    int rc = irid_launch(cl, prog.program, "complex_ops", (size_t)(n / width), args, 6, NULL, err);
    irid_program_release(&prog);
    if (rc != 0) {
        free(buf);
        return -1;
    }
    for (int i = 0; i < NCASES; i++) {
        for (int op = 0; op < 5; op++)
            record(res, op, out[(2 * op) * n + i], out[(2 * op + 1) * n + i], &cases[i],
                   IRID_CPLX_TOL_FLOAT, report);
        record(res, 5, out[10 * n + i], 0.0, &cases[i], IRID_CPLX_TOL_FLOAT, report);
    }
    free(buf);
    char title[128];
    snprintf(title, sizeof title, "cplx.h, device float, width %d, vs glibc double", width);
    print_table(report, title, res, IRID_CPLX_TOL_FLOAT);
    return 0;
}
