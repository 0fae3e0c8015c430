/* irid: log.h -- how the library says things that are not errors (warnings,
 * --verbose notes) without printing: it hands each message to a sink that
 * the application installs.  With no sink installed the library is silent.
 * The CLI installs one that writes "irid: MESSAGE" to stderr.
 *
 * Errors are not logged: they travel in irid_err (base/irid_error.h). */
#ifndef IRID_LOG_H
#define IRID_LOG_H

typedef enum irid_log_level {
    IRID_LOG_WARN = 0,   /* something the user should know about (always shown by the CLI) */
    IRID_LOG_VERBOSE = 1 /* detail for --verbose (program builds, specialisation choices) */
} irid_log_level;

typedef void (*irid_log_fn)(void *user, irid_log_level level, const char *msg);

/* Install the sink (NULL: silent); process-wide, set it before other calls. */
void irid_log_set_sink(irid_log_fn fn, void *user);

/* Format a message and hand it to the sink, if one is installed. */
void irid_logf(irid_log_level level, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

#endif
