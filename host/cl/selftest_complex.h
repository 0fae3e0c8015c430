/* irid: selftest_complex.h -- checks of the shared complex helpers (cplx.h),
 * on the device in float and on the host in double, against glibc's C99
 * complex functions in double on hard inputs. */
#ifndef IRID_SELFTEST_COMPLEX_H
#define IRID_SELFTEST_COMPLEX_H

#include <stdio.h>

#include "cl/cl_runtime.h"

#define IRID_CPLX_OPS 6 /* mul, div, sqrt, sqrt_upper, expi, abs */

typedef struct irid_selftest_result {
    int checked;
    int failed;
    double worst[IRID_CPLX_OPS]; /* worst normwise relative error per op */
} irid_selftest_result;

/* Normwise tolerance of the float kernels: |k - r| <= tol |r| + 1e-37. */
#define IRID_CPLX_TOL_FLOAT 2e-6
/* The same header in host double. */
#define IRID_CPLX_TOL_DOUBLE 4e-15

/* 1 when (kre, kim) is within tol of (rre, rim) in the normwise sense above. */
int irid_cplx_close(double kre, double kim, double rre, double rim, double tol);

/* Run complex_selftest.cl at lane width `width` and compare.  The report is
 * a table, one row per op, written to `report` when non-NULL. */
int irid_selftest_complex_device(irid_cl *cl, int width, FILE *report, irid_selftest_result *res,
                                 irid_err *err);

/* Compare the host double build of cplx.h with glibc. */
void irid_selftest_complex_host(FILE *report, irid_selftest_result *res);

#endif
