/* irid: kernel_source.h -- kernel sources: #include flattening, embedded
 * sources, and the development override IRID_KERNEL_DIR. */
#ifndef IRID_KERNEL_SOURCE_H
#define IRID_KERNEL_SOURCE_H

#include <stddef.h>

#include "base/irid_error.h"

/* One embedded, already flattened entry point (e.g. "film.cl"). */
typedef struct irid_source_file {
    const char *name;
    const char *text;
} irid_source_file;

/* Loads the raw text of one kernel file by name (malloc'd, NUL-terminated). */
typedef int (*irid_source_loader)(void *ctx, const char *name, char **text, irid_err *err);

/* Loader over a directory: ctx is the directory path (const char *). */
int irid_source_load_dir(void *ctx, const char *name, char **text, irid_err *err);

/* Flatten `entry`: every line `#include "x"` is replaced by x's text,
 * recursively, each file at most once (all kernel headers are guarded), with
 * #line directives so that compiler diagnostics name the original file and
 * line.  Errors name the including file and line. */
int irid_flatten_source(const char *entry, irid_source_loader load, void *ctx, char **out,
                        irid_err *err);

/* The flattened source of entry: from IRID_KERNEL_DIR-style `dir` when dir is
 * non-empty, else from the sources embedded at build time. */
int irid_kernel_source(const char *dir, const char *entry, char **out, irid_err *err);

#endif
