/* irid: kernel_cache.c -- persistent compiled-program cache. */
#include "cl/kernel_cache.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/fileutil.h"

/* 64-bit FNV-1a. */
uint64_t irid_hash64(uint64_t h, const void *data, size_t n)
{
    const unsigned char *p = data;
    for (size_t i = 0; i < n; i++) {
        h ^= p[i];
        h *= 1099511628211ULL;
    }
    return h;
}

void irid_cache_path(const char *dir, uint64_t key, char *out, size_t cap)
{
    snprintf(out, cap, "%s/%016llx.clbin", dir, (unsigned long long)key);
}

/* File layout: "IRIDBIN1", 8-byte little-endian length, payload, 8-byte hash
 * of the payload (a truncated or corrupt file is a miss, never a crash). */
int irid_cache_load(const char *dir, uint64_t key, unsigned char **bin, size_t *len)
{
    char path[4096];
    irid_cache_path(dir, key, path, sizeof path);
    char *data = NULL;
    size_t n = 0;
    irid_err err;
    if (irid_read_file(path, &data, &n, &err) != 0)
        return 0;
    uint64_t plen = 0, phash = 0;
    if (n < 24 || memcmp(data, "IRIDBIN1", 8) != 0)
        goto miss;
    memcpy(&plen, data + 8, 8);
    if (plen != n - 24)
        goto miss;
    memcpy(&phash, data + 16 + plen, 8);
    if (phash != irid_hash64(IRID_HASH_SEED, data + 16, plen))
        goto miss;
    *bin = malloc(plen ? plen : 1);
    if (!*bin)
        goto miss;
    memcpy(*bin, data + 16, plen);
    *len = plen;
    free(data);
    return 1;
miss:
    free(data);
    return 0;
}

int irid_cache_store(const char *dir, uint64_t key, const unsigned char *bin, size_t len,
                     irid_err *err)
{
    if (irid_mkdirs(dir, err) != 0)
        return -1;
    size_t total = 24 + len;
    unsigned char *buf = malloc(total);
    if (!buf)
        return irid_fail(err, "out of memory");
    uint64_t plen = len, h = irid_hash64(IRID_HASH_SEED, bin, len);
    memcpy(buf, "IRIDBIN1", 8);
    memcpy(buf + 8, &plen, 8);
    memcpy(buf + 16, bin, len);
    memcpy(buf + 16 + len, &h, 8);
    char path[4096];
    irid_cache_path(dir, key, path, sizeof path);
    int rc = irid_write_file_atomic(path, buf, total, err);
    free(buf);
    return rc;
}
