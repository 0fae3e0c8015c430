/* irid: tests/harness.h -- the kernel-level test harness: device set-up that
 * fails (never skips) without OpenCL, checks that count, and a closing
 * "N passed, N failed" line. */
#ifndef IRID_TEST_HARNESS_H
#define IRID_TEST_HARNESS_H

#include <stdio.h>

#include "cl/cl_launch.h"
#include "cl/cl_runtime.h"

typedef struct th_state {
    int passed;
    int failed;
} th_state;

extern th_state th;

/* POCL_CACHE_DIR below irid's cache (as the CLI does) unless already set,
 * so PoCL reuses the build tree's seeded cache; before any OpenCL call
 * (th_open calls it). */
void th_pocl_cache_env(void);

/* Open the selected device (IRID_DEVICE or 0); exits 1 if there is none. */
void th_open(irid_cl *cl);

/* Build a kernel entry point or exit 1 with the build log. */
void th_build(irid_cl *cl, const char *entry, const char *options, irid_program *prog);

/* Record one check; prints the message on failure.  Returns cond. */
int th_check(int cond, const char *file, int line, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
#define CHECK(cond, ...) th_check(!!(cond), __FILE__, __LINE__, __VA_ARGS__)

/* Print the summary line and return the process exit code. */
int th_finish(const char *name);

#endif
