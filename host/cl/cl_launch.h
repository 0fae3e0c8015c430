/* irid: cl_launch.h -- run one kernel over host arrays: buffers are created,
 * filled, the kernel is enqueued over a 1-D range and outputs read back. */
#ifndef IRID_CL_LAUNCH_H
#define IRID_CL_LAUNCH_H

#include <stddef.h>

#include "cl/cl_runtime.h"

typedef enum irid_arg_kind {
    IRID_ARG_IN,    /* host array copied to a read-only buffer */
    IRID_ARG_OUT,   /* write-only buffer copied back to the host array */
    IRID_ARG_INOUT, /* both */
    IRID_ARG_VALUE  /* a by-value kernel argument (int, float, struct) */
} irid_arg_kind;

typedef struct irid_arg {
    irid_arg_kind kind;
    size_t bytes;
    void *host;
} irid_arg;

#define IRID_IN(p, n) ((irid_arg){IRID_ARG_IN, (n), (void *)(p)})
#define IRID_OUT(p, n) ((irid_arg){IRID_ARG_OUT, (n), (void *)(p)})
#define IRID_INOUT(p, n) ((irid_arg){IRID_ARG_INOUT, (n), (void *)(p)})
#define IRID_VALUE(p) ((irid_arg){IRID_ARG_VALUE, sizeof *(p), (void *)(p)})

/* Run `kernel` of `prog` over `global` work items (local size chosen by the
 * driver).  *kernel_ms, if given, receives the profiled kernel time. */
int irid_launch(irid_cl *cl, cl_program prog, const char *kernel, size_t global,
                const irid_arg *args, int nargs, double *kernel_ms, irid_err *err);

#endif
