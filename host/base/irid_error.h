/* irid: irid_error.h -- the error record every fallible host call fills in. */
#ifndef IRID_ERROR_H
#define IRID_ERROR_H

#include <stddef.h>

#define IRID_ERR_CAP 16384
#define IRID_ERR_FILE_CAP 4096

/* What kind of failure an irid_err records. */
typedef enum irid_err_code {
    IRID_E_FAIL = 0, /* not classified (plain irid_fail) */
    IRID_E_IO,       /* a file could not be opened, read or written */
    IRID_E_PARSE,    /* a file's syntax or schema: a wrong type, an unknown key */
    IRID_E_RANGE,    /* a value out of its allowed range */
    IRID_E_PHYSICS,  /* a physically invalid medium or stack (gain, no data) */
    IRID_E_OPENCL,   /* the OpenCL runtime or a kernel build */
    IRID_E_NOMEM,    /* out of memory */
    IRID_E_INTERNAL  /* a bug: a state that should not occur */
} irid_err_code;

/* A fallible call returns 0 on success and -1 on failure, after writing a
 * human-readable message into the irid_err it was given.  Besides the
 * message, which names everything the user needs ("scene.json:51:18:
 * objects[0].patches: ..."), the record keeps the parts a program may want:
 * the code, and the file and position of the offending text where the
 * failing layer knew them (file "" and line = column = 0 otherwise).  When a
 * message is given context (irid_fail_context) the fields keep the
 * innermost position, the one of the offending value itself. */
typedef struct irid_err {
    char msg[IRID_ERR_CAP];
    irid_err_code code;
    char file[IRID_ERR_FILE_CAP];
    int line;   /* 1-based; 0: unknown */
    int column; /* 1-based, in Unicode characters; 0: unknown */
} irid_err;

/* Write a formatted message into err (if err is non-NULL); the code is
 * IRID_E_FAIL, no file, no position.  Returns -1. */
int irid_fail(irid_err *err, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* The same with a code, a file and a position (line, column 0: unknown);
 * the message is written exactly as formatted (it should name the file and
 * position itself).  Both evaluate to -1. */
#define irid_fail_at(err, code, file, line, column, ...) \
    (irid_fail(err, __VA_ARGS__), irid_err_locate(err, code, file, line, column))
#define irid_fail_code(err, code, ...) irid_fail_at(err, code, NULL, 0, 0, __VA_ARGS__)

/* Prefix the existing message with a formatted context; the code, file and
 * position are kept.  Returns -1. */
int irid_fail_context(irid_err *err, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* Set the code, file and position of an existing error without touching its
 * message (file NULL: leave it).  Returns -1. */
int irid_err_locate(irid_err *err, irid_err_code code, const char *file, int line, int column);

/* The code's name ("parse", "io", ...). */
const char *irid_err_code_name(irid_err_code code);

#endif
