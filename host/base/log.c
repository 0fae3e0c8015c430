/* irid: log.c -- the library's message sink (base/log.h). */
#include "base/log.h"

#include <stdarg.h>
#include <stdio.h>

static irid_log_fn sink_fn;
static void *sink_user;

void irid_log_set_sink(irid_log_fn fn, void *user)
{
    sink_fn = fn;
    sink_user = user;
}

void irid_logf(irid_log_level level, const char *fmt, ...)
{
    if (!sink_fn)
        return;
    char msg[4096];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    sink_fn(sink_user, level, msg);
}
