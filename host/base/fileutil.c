/* irid: fileutil.c -- whole-file reads, atomic writes, directories. */
#define _POSIX_C_SOURCE 200809L
#include "base/fileutil.h"

#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int irid_read_file(const char *path, char **out, size_t *len, irid_err *err)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return irid_fail_at(err, IRID_E_IO, path, 0, 0, "%s: cannot open: %s", path, strerror(errno));
    size_t cap = 65536, n = 0;
    char *buf = malloc(cap + 1);
    if (!buf) {
        fclose(f);
        return irid_fail_code(err, IRID_E_NOMEM, "%s: out of memory", path);
    }
    for (;;) {
        size_t got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (n < cap)
            break;
        cap *= 2;
        char *nb = realloc(buf, cap + 1);
        if (!nb) {
            free(buf);
            fclose(f);
            return irid_fail_code(err, IRID_E_NOMEM, "%s: out of memory", path);
        }
        buf = nb;
    }
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        free(buf);
        return irid_fail_at(err, IRID_E_IO, path, 0, 0, "%s: read error", path);
    }
    buf[n] = '\0';
    *out = buf;
    if (len)
        *len = n;
    return 0;
}

void irid_temp_path(const char *path, char *out, size_t cap)
{
    static unsigned counter;
    snprintf(out, cap, "%s.tmp.%ld.%u", path, (long)getpid(), counter++);
}

int irid_commit_temp(const char *tmp, const char *path, irid_err *err)
{
    if (rename(tmp, path) != 0) {
        int e = errno;
        remove(tmp);
        return irid_fail(err, "%s: cannot rename temporary file into place: %s", path, strerror(e));
    }
    return 0;
}

int irid_write_file_atomic(const char *path, const void *data, size_t len, irid_err *err)
{
    char tmp[4096];
    irid_temp_path(path, tmp, sizeof tmp);
    FILE *f = fopen(tmp, "wb");
    if (!f)
        return irid_fail(err, "%s: cannot create: %s", tmp, strerror(errno));
    size_t put = len ? fwrite(data, 1, len, f) : 0;
    int bad = (put != len) | (fflush(f) != 0);
    bad |= fsync(fileno(f)) != 0 && errno != EINVAL;
    bad |= fclose(f) != 0;
    if (bad) {
        remove(tmp);
        return irid_fail(err, "%s: write failed: %s", path, strerror(errno));
    }
    return irid_commit_temp(tmp, path, err);
}

int irid_mkdirs(const char *path, irid_err *err)
{
    char buf[4096];
    size_t n = strlen(path);
    if (n == 0 || n >= sizeof buf)
        return irid_fail(err, "bad directory path '%s'", path);
    memcpy(buf, path, n + 1);
    for (size_t i = 1; i <= n; i++) {
        if (buf[i] == '/' || buf[i] == '\0') {
            char c = buf[i];
            buf[i] = '\0';
            if (mkdir(buf, 0755) != 0 && errno != EEXIST)
                return irid_fail(err, "%s: cannot create directory: %s", buf, strerror(errno));
            buf[i] = c;
        }
    }
    return 0;
}

int irid_path_has_suffix(const char *path, const char *suffix)
{
    size_t a = strlen(path), b = strlen(suffix);
    if (a < b)
        return 0;
    for (size_t i = 0; i < b; i++)
        if (tolower((unsigned char)path[a - b + i]) != suffix[i])
            return 0;
    return 1;
}
