/* irid: tests/harness.c */
#define _POSIX_C_SOURCE 200809L
#include "harness.h"

#include <stdarg.h>
#include <stdlib.h>

th_state th;

void th_pocl_cache_env(void)
{
    char dir[1200];
    irid_cl_pocl_cache_dir(dir, sizeof dir);
    if (dir[0] && !getenv("POCL_CACHE_DIR"))
        setenv("POCL_CACHE_DIR", dir, 0);
}

void th_open(irid_cl *cl)
{
    irid_err err;
    th_pocl_cache_env();
    if (irid_cl_open(cl, -1, &err) != 0) {
        fprintf(stderr, "FAIL: no usable OpenCL device: %s\n", err.msg);
        exit(1);
    }
    printf("device %d: %s (%s)\n", cl->device_index, cl->device_name, cl->driver_version);
}

void th_build(irid_cl *cl, const char *entry, const char *options, irid_program *prog)
{
    irid_err err;
    if (irid_program_build(cl, entry, options, prog, &err) != 0) {
        fprintf(stderr, "FAIL: %s\n", err.msg);
        exit(1);
    }
}

int th_check(int cond, const char *file, int line, const char *fmt, ...)
{
    if (cond) {
        th.passed++;
        return 1;
    }
    th.failed++;
    fprintf(stdout, "FAIL %s:%d: ", file, line);
    va_list ap;
    va_start(ap, fmt);
    vfprintf(stdout, fmt, ap);
    va_end(ap);
    fputc('\n', stdout);
    return 0;
}

int th_finish(const char *name)
{
    printf("%s: %d passed, %d failed\n", name, th.passed, th.failed);
    if (th.passed == 0 && th.failed == 0) {
        printf("%s: no checks ran\n", name);
        return 1;
    }
    return th.failed ? 1 : 0;
}
