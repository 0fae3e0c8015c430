/* irid: cl_launch.c -- run one kernel over host arrays. */
#include "cl/cl_launch.h"

#include <stdio.h>

#include "cl/cl_errors.h"

#define MAX_ARGS 32

int irid_launch(irid_cl *cl, cl_program prog, const char *kernel, size_t global,
                const irid_arg *args, int nargs, double *kernel_ms, irid_err *err)
{
    if (nargs > MAX_ARGS)
        return irid_fail(err, "irid_launch: too many kernel arguments (%d)", nargs);
    cl_mem mem[MAX_ARGS] = {0};
    cl_int rc;
    int status = -1;
    cl_event ev = NULL;
    cl_kernel k = clCreateKernel(prog, kernel, &rc);
    if (rc != CL_SUCCESS) {
        irid_cl_fail(err, "clCreateKernel", rc);
        irid_fail_context(err, "kernel '%s'", kernel);
        return -1;
    }
    for (int i = 0; i < nargs; i++) {
        const irid_arg *a = &args[i];
        if (a->kind == IRID_ARG_VALUE) {
            rc = clSetKernelArg(k, (cl_uint)i, a->bytes, a->host);
        } else {
            cl_mem_flags fl = a->kind == IRID_ARG_IN    ? CL_MEM_READ_ONLY
                              : a->kind == IRID_ARG_OUT ? CL_MEM_WRITE_ONLY
                                                        : CL_MEM_READ_WRITE;
            size_t bytes = a->bytes ? a->bytes : 4;
            if (a->kind != IRID_ARG_OUT && a->bytes)
                fl |= CL_MEM_COPY_HOST_PTR;
            mem[i] = clCreateBuffer(cl->context, fl, bytes,
                                    (fl & CL_MEM_COPY_HOST_PTR) ? a->host : NULL, &rc);
            if (rc != CL_SUCCESS) {
                irid_cl_fail(err, "clCreateBuffer", rc);
                goto done;
            }
            rc = clSetKernelArg(k, (cl_uint)i, sizeof(cl_mem), &mem[i]);
        }
        if (rc != CL_SUCCESS) {
            irid_cl_fail(err, "clSetKernelArg", rc);
            irid_fail_context(err, "kernel '%s' argument %d", kernel, i);
            goto done;
        }
    }
    if (global > 0) {
        rc = clEnqueueNDRangeKernel(cl->queue, k, 1, NULL, &global, NULL, 0, NULL, &ev);
        if (rc != CL_SUCCESS) {
            irid_cl_fail(err, "clEnqueueNDRangeKernel", rc);
            irid_fail_context(err, "kernel '%s'", kernel);
            goto done;
        }
    }
    for (int i = 0; i < nargs; i++) {
        const irid_arg *a = &args[i];
        if ((a->kind == IRID_ARG_OUT || a->kind == IRID_ARG_INOUT) && a->bytes) {
            rc = clEnqueueReadBuffer(cl->queue, mem[i], CL_TRUE, 0, a->bytes, a->host, 0, NULL,
                                     NULL);
            if (rc != CL_SUCCESS) {
                irid_cl_fail(err, "clEnqueueReadBuffer", rc);
                goto done;
            }
        }
    }
    rc = clFinish(cl->queue);
    if (rc != CL_SUCCESS) {
        irid_cl_fail(err, "clFinish", rc);
        goto done;
    }
    if (kernel_ms)
        *kernel_ms = ev ? irid_event_ms(ev) : 0.0;
    status = 0;
done:
    if (ev)
        clReleaseEvent(ev);
    for (int i = 0; i < nargs; i++)
        if (mem[i])
            clReleaseMemObject(mem[i]);
    clReleaseKernel(k);
    return status;
}
