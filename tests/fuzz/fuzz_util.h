/* irid: fuzz_util.h -- helpers shared by the libFuzzer targets: a
 * NUL-terminated copy of the input, and the input written to a private
 * file in /dev/shm for readers that take a path. */
#ifndef IRID_FUZZ_UTIL_H
#define IRID_FUZZ_UTIL_H

#define _POSIX_C_SOURCE 200809L
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The input as a C string (a NUL inside cuts it short, as for a file read
 * as text); free it. */
static inline char *fuzz_cstr(const uint8_t *data, size_t size)
{
    char *s = malloc(size + 1);
    if (!s)
        abort();
    if (size)
        memcpy(s, data, size);
    s[size] = '\0';
    return s;
}

/* Write the input to /dev/shm (or $TMPDIR, or /tmp) under a name private to
 * this process with the given suffix; path gets the name.  Aborts when the
 * file cannot be written: that is the harness failing, not the parser. */
static inline void fuzz_write_file(const uint8_t *data, size_t size, const char *suffix,
                                   char *path, size_t cap)
{
    const char *dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : getenv("TMPDIR");
    if (!dir || !*dir)
        dir = "/tmp";
    snprintf(path, cap, "%s/irid-fuzz-%ld%s", dir, (long)getpid(), suffix);
    FILE *f = fopen(path, "wb");
    if (!f || (size && fwrite(data, 1, size, f) != size) || fclose(f) != 0) {
        fprintf(stderr, "fuzz: cannot write %s\n", path);
        abort();
    }
}

#endif
