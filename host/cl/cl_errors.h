/* irid: cl_errors.h -- OpenCL status codes by name. */
#ifndef IRID_CL_ERRORS_H
#define IRID_CL_ERRORS_H

#include "cl/cl_include.h"
#include "base/irid_error.h"

/* "CL_OUT_OF_RESOURCES" and so on; "CL_UNKNOWN_ERROR(-N)" style for others
 * (the returned pointer is to static storage only for known codes). */
const char *irid_cl_error_name(cl_int code);

/* Report "CALL failed: NAME (code)" into err; returns -1. */
int irid_cl_fail(irid_err *err, const char *call, cl_int code);

/* Evaluate an OpenCL call; on error report it by name with the call's text. */
#define IRID_CL_TRY(err, call)                                                                     \
    do {                                                                                           \
        cl_int irid_cl_status_ = (call);                                                           \
        if (irid_cl_status_ != CL_SUCCESS)                                                         \
            return irid_cl_fail((err), #call, irid_cl_status_);                                    \
    } while (0)

#endif
