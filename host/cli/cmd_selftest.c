/* irid: cmd_selftest.c -- `irid selftest`: the shared complex helpers on the
 * selected device (every lane width) and on the host, against glibc. */
#include <stdio.h>

#include "cl/cl_runtime.h"
#include "cli.h"
#include "cl/selftest_complex.h"

int irid_cmd_selftest(const irid_cli *cli, int argc, char **argv)
{
    (void)argv;
    if (argc > 1) {
        fprintf(stderr, "usage: irid selftest\n");
        return 2;
    }
    irid_err err;
    irid_cl cl;
    if (irid_cl_open(&cl, cli->device, &err) != 0) {
        fprintf(stderr, "irid: %s\n", err.msg);
        return 1;
    }
    cl.verbose = cli->verbose;
    printf("device %d: %s (%s)\n", cl.device_index, cl.device_name, cl.driver_version);
    int failed = 0;
    irid_selftest_result res;
    irid_selftest_complex_host(stdout, &res);
    failed += res.failed;
    static const int widths[] = {1, 4, 16};
    for (int i = 0; i < 3; i++) {
        if (irid_selftest_complex_device(&cl, widths[i], stdout, &res, &err) != 0) {
            fprintf(stderr, "irid: %s\n", err.msg);
            irid_cl_close(&cl);
            return 1;
        }
        failed += res.failed;
    }
    irid_cl_close(&cl);
    printf("selftest: %s\n", failed ? "FAILED" : "all checks passed");
    return failed ? 1 : 0;
}
