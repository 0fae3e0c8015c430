/* irid: test_complex -- the shared complex helpers (kernels/cplx.h) on the
 * device in float at every lane width, and on the host in double, against
 * glibc's C99 complex functions in double.
 * Tolerances (normwise, |got - want| <= tol |want| + 1e-37):
 *   device float: 2e-6 (about 16 float ulps); host double: 4e-15.
 * Signed zeros and the side of sqrt's branch cut must match exactly. */
#include <math.h>

#include "harness.h"
#include "cl/selftest_complex.h"

int main(void)
{
    irid_cl cl;
    th_open(&cl);

    /* The comparator itself must be able to fail. */
    CHECK(irid_cplx_close(1.0, 1.0, 1.0, 1.0, 1e-6), "equal values compare close");
    CHECK(!irid_cplx_close(1.0 + 1e-4, 1.0, 1.0, 1.0, 1e-6), "a 1e-4 error is caught");
    CHECK(!irid_cplx_close(NAN, 0.0, 1.0, 0.0, 1e-6), "NaN is caught");

    irid_selftest_result res;
    irid_selftest_complex_host(stdout, &res);
    CHECK(res.checked > 150, "host checks ran (%d)", res.checked);
    CHECK(res.failed == 0, "host double cplx.h matches glibc (%d failures)", res.failed);

    static const int widths[] = {1, 2, 4, 8, 16};
    for (int i = 0; i < 5; i++) {
        irid_err err;
        int rc = irid_selftest_complex_device(&cl, widths[i], stdout, &res, &err);
        if (!CHECK(rc == 0, "width %d kernel ran: %s", widths[i], rc ? err.msg : ""))
            continue;
        CHECK(res.checked > 150, "width %d checks ran (%d)", widths[i], res.checked);
        CHECK(res.failed == 0, "width %d float kernel within tolerance (%d failures)", widths[i],
              res.failed);
    }
    irid_cl_close(&cl);
    return th_finish("test_complex");
}
