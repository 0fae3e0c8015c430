/* irid: kernel_cache.h -- persistent cache of compiled program binaries,
 * keyed by a hash of device, driver, options and flattened source. */
#ifndef IRID_KERNEL_CACHE_H
#define IRID_KERNEL_CACHE_H

#include <stddef.h>
#include <stdint.h>

#include "base/irid_error.h"

uint64_t irid_hash64(uint64_t h, const void *data, size_t n);
#define IRID_HASH_SEED 1469598103934665603ULL

/* Path of the cache entry for key under dir. */
void irid_cache_path(const char *dir, uint64_t key, char *out, size_t cap);

/* Load a cached binary: returns 1 and a malloc'd buffer on a hit, 0 on a miss. */
int irid_cache_load(const char *dir, uint64_t key, unsigned char **bin, size_t *len);

/* Store a binary atomically (temp file + rename). */
int irid_cache_store(const char *dir, uint64_t key, const unsigned char *bin, size_t len,
                     irid_err *err);

#endif
