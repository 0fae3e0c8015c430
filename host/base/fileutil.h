/* irid: fileutil.h -- whole-file reads, atomic writes, directories. */
#ifndef IRID_FILEUTIL_H
#define IRID_FILEUTIL_H

#include <stddef.h>

#include "base/irid_error.h"

/* The largest file irid_read_file reads: 256 MiB. */
#define IRID_READ_FILE_MAX (256ull << 20)

/* Read a whole file into a NUL-terminated malloc'd buffer.  Only regular
 * files are read (a FIFO, a device or a directory is refused without
 * blocking), and none over IRID_READ_FILE_MAX bytes. */
int irid_read_file(const char *path, char **out, size_t *len, irid_err *err);

/* Write bytes to path atomically: a temporary file in the same directory,
 * flushed, then renamed over path.  A failure leaves any old file intact. */
int irid_write_file_atomic(const char *path, const void *data, size_t len, irid_err *err);

/* Create a new temporary file next to `path` (path.tmp.<16 random hex
 * digits>, O_CREAT | O_EXCL, mode 0644 before the umask) for atomic
 * writers; its name goes to out.  Returns the open fd, or -1 with err. */
int irid_temp_open(const char *path, char *out, size_t cap, irid_err *err);

/* Rename tmp over path; on failure remove tmp and report. */
int irid_commit_temp(const char *tmp, const char *path, irid_err *err);

/* 1 when path ends with suffix (a lower-case ".ext"), case ignored. */
int irid_path_has_suffix(const char *path, const char *suffix);

/* mkdir -p. */
int irid_mkdirs(const char *path, irid_err *err);

#endif
