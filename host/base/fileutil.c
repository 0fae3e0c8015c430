/* irid: fileutil.c -- whole-file reads, atomic writes, directories. */
#define _POSIX_C_SOURCE 200809L
#include "base/fileutil.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

int irid_read_file(const char *path, char **out, size_t *len, irid_err *err)
{
    /* O_NONBLOCK: opening a FIFO must not wait for a writer; the checks
     * below refuse it before any read. */
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0)
        return irid_fail_at(err, IRID_E_IO, path, 0, 0, "%s: cannot open: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fd, &st) != 0) {
        int e = errno;
        close(fd);
        return irid_fail_at(err, IRID_E_IO, path, 0, 0, "%s: cannot stat: %s", path, strerror(e));
    }
    if (!S_ISREG(st.st_mode)) {
        close(fd);
        return irid_fail_at(err, IRID_E_IO, path, 0, 0, "%s: not a regular file (%s); irid reads only "
                            "regular files", path,
                            S_ISDIR(st.st_mode) ? "a directory" : S_ISFIFO(st.st_mode) ? "a FIFO"
                            : S_ISCHR(st.st_mode) ? "a character device" : S_ISBLK(st.st_mode) ?
                            "a block device" : S_ISSOCK(st.st_mode) ? "a socket" : "not a plain file");
    }
    if ((unsigned long long)st.st_size > IRID_READ_FILE_MAX) {
        close(fd);
        return irid_fail_at(err, IRID_E_IO, path, 0, 0, "%s: %lld bytes is over the limit of %llu bytes "
                            "(%llu MiB) for an input file", path, (long long)st.st_size,
                            (unsigned long long)IRID_READ_FILE_MAX,
                            (unsigned long long)(IRID_READ_FILE_MAX >> 20));
    }
    int fl = fcntl(fd, F_GETFL);
    if (fl >= 0)
        (void)fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
    /* Read at most the cap plus one byte, whatever the size said (a file
     * that grows while read is cut off with an error, never read forever). */
    size_t cap = (size_t)st.st_size + 1, n = 0;
    char *buf = malloc(cap + 1);
    if (!buf) {
        close(fd);
        return irid_fail_code(err, IRID_E_NOMEM, "%s: out of memory", path);
    }
    for (;;) {
        if (n == cap) {
            if (cap > IRID_READ_FILE_MAX) {
                free(buf);
                close(fd);
                return irid_fail_at(err, IRID_E_IO, path, 0, 0, "%s: over the limit of %llu bytes "
                                    "(%llu MiB) for an input file", path,
                                    (unsigned long long)IRID_READ_FILE_MAX,
                                    (unsigned long long)(IRID_READ_FILE_MAX >> 20));
            }
            size_t nc = cap * 2 > IRID_READ_FILE_MAX + 1 ? IRID_READ_FILE_MAX + 1 : cap * 2;
            char *nb = realloc(buf, nc + 1);
            if (!nb) {
                free(buf);
                close(fd);
                return irid_fail_code(err, IRID_E_NOMEM, "%s: out of memory", path);
            }
            buf = nb;
            cap = nc;
        }
        ssize_t got = read(fd, buf + n, cap - n);
        if (got < 0 && errno == EINTR)
            continue;
        if (got < 0) {
            int e = errno;
            free(buf);
            close(fd);
            return irid_fail_at(err, IRID_E_IO, path, 0, 0, "%s: read error: %s", path, strerror(e));
        }
        if (got == 0)
            break;
        n += (size_t)got;
    }
    close(fd);
    buf[n] = '\0';
    *out = buf;
    if (len)
        *len = n;
    return 0;
}

/* 16 hex digits from the kernel's random source, or from the clock, the
 * pid and a counter when it cannot be read. */
static void random_suffix(char out[17])
{
    static unsigned counter;
    unsigned long long r = 0;
    int fd = open("/dev/urandom", O_RDONLY | O_CLOEXEC);
    if (fd >= 0) {
        if (read(fd, &r, sizeof r) != (ssize_t)sizeof r)
            r = 0;
        close(fd);
    }
    if (r == 0) {
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        r = ((unsigned long long)ts.tv_sec * 1000000007ull) ^ (unsigned long long)ts.tv_nsec ^
            ((unsigned long long)getpid() << 32) ^ (unsigned long long)(++counter) * 0x9e3779b97f4a7c15ull;
    }
    snprintf(out, 17, "%016llx", r);
}

int irid_temp_open(const char *path, char *out, size_t cap, irid_err *err)
{
    for (int attempt = 0; attempt < 16; attempt++) {
        char sfx[17];
        random_suffix(sfx);
        int n = snprintf(out, cap, "%s.tmp.%s", path, sfx);
        if (n < 0 || (size_t)n >= cap)
            return irid_fail_at(err, IRID_E_IO, path, 0, 0, "%s: path too long for a temporary file", path);
        int fd = open(out, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
        if (fd >= 0)
            return fd;
        if (errno != EEXIST)
            return irid_fail_at(err, IRID_E_IO, path, 0, 0, "%s: cannot create temporary file %s: %s",
                                path, out, strerror(errno));
    }
    return irid_fail_at(err, IRID_E_IO, path, 0, 0, "%s: cannot create a temporary file: every name "
                        "tried exists", path);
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
    int fd = irid_temp_open(path, tmp, sizeof tmp, err);
    if (fd < 0)
        return -1;
    const char *p = data;
    size_t done = 0;
    int e = 0;
    while (done < len) {
        ssize_t put = write(fd, p + done, len - done);
        if (put < 0 && errno == EINTR)
            continue;
        if (put <= 0) {
            e = put < 0 ? errno : EIO;
            break;
        }
        done += (size_t)put;
    }
    if (!e && fsync(fd) != 0 && errno != EINVAL)
        e = errno;
    if (close(fd) != 0 && !e)
        e = errno;
    if (e) {
        unlink(tmp);
        return irid_fail_at(err, IRID_E_IO, path, 0, 0, "%s: write failed: %s", path, strerror(e));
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
