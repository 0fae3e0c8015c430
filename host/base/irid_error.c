/* irid: irid_error.c -- formatting of error messages. */
#include "base/irid_error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static void set_fields(irid_err *err, irid_err_code code, const char *file, int line, int column)
{
    err->code = code;
    snprintf(err->file, sizeof err->file, "%s", file ? file : "");
    err->line = line > 0 ? line : 0;
    err->column = column > 0 ? column : 0;
}

int irid_fail(irid_err *err, const char *fmt, ...)
{
    if (!err)
        return -1;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
    set_fields(err, IRID_E_FAIL, NULL, 0, 0);
    return -1;
}

int irid_fail_context(irid_err *err, const char *fmt, ...)
{
    if (!err)
        return -1;
    char prefix[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(prefix, sizeof prefix, fmt, ap);
    va_end(ap);
    char old[IRID_ERR_CAP];
    memcpy(old, err->msg, sizeof old);
    snprintf(err->msg, sizeof err->msg, "%s: %s", prefix, old);
    return -1;
}

int irid_err_locate(irid_err *err, irid_err_code code, const char *file, int line, int column)
{
    if (!err)
        return -1;
    err->code = code;
    if (file)
        snprintf(err->file, sizeof err->file, "%s", file);
    err->line = line > 0 ? line : 0;
    err->column = column > 0 ? column : 0;
    return -1;
}

const char *irid_err_code_name(irid_err_code code)
{
    switch (code) {
    case IRID_E_FAIL: return "fail";
    case IRID_E_IO: return "io";
    case IRID_E_PARSE: return "parse";
    case IRID_E_RANGE: return "range";
    case IRID_E_PHYSICS: return "physics";
    case IRID_E_OPENCL: return "opencl";
    case IRID_E_NOMEM: return "nomem";
    case IRID_E_INTERNAL: return "internal";
    }
    return "?";
}
