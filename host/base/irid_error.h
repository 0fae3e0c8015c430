/* irid: irid_error.h -- the error record every fallible host call fills in. */
#ifndef IRID_ERROR_H
#define IRID_ERROR_H

#include <stddef.h>

#define IRID_ERR_CAP 16384

/* A fallible call returns 0 on success and -1 on failure, after writing a
 * human-readable message into the irid_err it was given. */
typedef struct irid_err {
    char msg[IRID_ERR_CAP];
} irid_err;

/* Write a formatted message into err (if err is non-NULL); returns -1. */
int irid_fail(irid_err *err, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* Prefix the existing message with a formatted context; returns -1. */
int irid_fail_context(irid_err *err, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

#endif
