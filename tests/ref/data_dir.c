/* irid: tests/ref/data_dir.c -- see data_dir.h. */
#include "ref/data_dir.h"

#include <stdio.h>
#include <stdlib.h>

#ifndef IRID_TESTREF_DATA_DIR
#error "IRID_TESTREF_DATA_DIR (the absolute tests/data path) is set by tests/ref/CMakeLists.txt"
#endif

int ref_data_dir(char *out, size_t cap)
{
    const char *src = getenv("IRID_SOURCE_DIR");
    int n = src && src[0] ? snprintf(out, cap, "%s/tests/data", src) : snprintf(out, cap, "%s", IRID_TESTREF_DATA_DIR);
    return n >= 0 && (size_t)n < cap ? 0 : -1;
}

int ref_data_path(char *out, size_t cap, const char *rel)
{
    char dir[1024];
    if (ref_data_dir(dir, sizeof dir) != 0)
        return -1;
    int n = snprintf(out, cap, "%s/%s", dir, rel);
    return n >= 0 && (size_t)n < cap ? 0 : -1;
}
