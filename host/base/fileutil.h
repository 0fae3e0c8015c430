/* irid: fileutil.h -- whole-file reads, atomic writes, directories. */
#ifndef IRID_FILEUTIL_H
#define IRID_FILEUTIL_H

#include <stddef.h>

#include "base/irid_error.h"

/* Read a whole file into a NUL-terminated malloc'd buffer. */
int irid_read_file(const char *path, char **out, size_t *len, irid_err *err);

/* Write bytes to path atomically: a temporary file in the same directory,
 * flushed, then renamed over path.  A failure leaves any old file intact. */
int irid_write_file_atomic(const char *path, const void *data, size_t len, irid_err *err);

/* Make a temporary path next to `path` (path.tmp.PID.N) for atomic writers
 * that produce the file through a library (EXR, PNG). */
void irid_temp_path(const char *path, char *out, size_t cap);

/* Rename tmp over path; on failure remove tmp and report. */
int irid_commit_temp(const char *tmp, const char *path, irid_err *err);

/* 1 when path ends with suffix (a lower-case ".ext"), case ignored. */
int irid_path_has_suffix(const char *path, const char *suffix);

/* mkdir -p. */
int irid_mkdirs(const char *path, irid_err *err);

#endif
