/* irid: bench/src/main.c -- `irid-bench FAMILY ...`: the benchmark binary,
 * built apart from the irid CLI (it is the only target compiled with
 * -march=native and OpenMP).  Each family prints one line of key=value
 * pairs (bench/README.md). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/log.h"
#include "bench.h"
#include "cl/cl_runtime.h"

#ifndef IRID_VERSION
#define IRID_VERSION "0.1.0"
#endif

typedef struct family {
    const char *name;
    int (*run)(const irid_bench_opts *, int, char **);
    const char *usage;
} family;

static const family families[] = {
    {"film", irid_bench_film, "film STACK.json|--preset NAME [--impl opencl|native|reference] [--width W] [--seconds S] [--fast-math]"},
    {"distance", irid_bench_distance, "distance PATCHES [--method clip|newton|sample|seeded|verified] [--points N] [--rays K] [--seconds S]"},
    {"distance-native", irid_bench_distance_native, "distance-native PATCHES [--points N] [--seconds S]"},
    {"render", irid_bench_render, "render SCENE.json [--width W] [--height H] [--ref-spp N] [--quick]"},
    {"march", irid_bench_march, "march SCENE.json [--width W] [--height H] [--ref-spp N] [--spps A,B,...] [--force-march]"},
    {"converge", irid_bench_converge, "converge SCENE.json [--width W] [--height H] [--spps A,B,...] [--ref-spp N] [--windows K] [--window N] [--force-march] [--seed S]"},
    {"stability", irid_bench_stability, "stability [--quick]"},
    {"compare", irid_bench_compare, "compare [--scene SCENE.json] REF.exr IMAGE.exr [IMAGE.exr...] (irid render --piece EXRs)"},
};
#define NFAMILIES ((int)(sizeof families / sizeof families[0]))

/* the library's warnings, and its notes with --verbose, as "irid: MESSAGE" */
static void log_to_stderr(void *user, irid_log_level level, const char *msg)
{
    const irid_bench_opts *o = user;
    if (level == IRID_LOG_VERBOSE && !o->verbose)
        return;
    fprintf(stderr, "irid: %s\n", msg);
}

static void usage(FILE *f)
{
    fprintf(f, "irid-bench %s -- benchmarks of irid (bench/README.md)\n\n"
               "usage: irid-bench [--device N] [--verbose] FAMILY [ARGS]\n\n",
            IRID_VERSION);
    for (int i = 0; i < NFAMILIES; i++)
        fprintf(f, "  irid-bench %s\n", families[i].usage);
}

int main(int argc, char **argv)
{
    irid_bench_opts o = {-1, 0};
    int n = 1;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--device") == 0) {
            if (i + 1 >= argc) {
                fprintf(stderr, "irid-bench: --device needs a device number\n");
                return 2;
            }
            char *end;
            long v = strtol(argv[++i], &end, 10);
            if (*end || v < 0 || end == argv[i]) {
                fprintf(stderr, "irid-bench: --device '%s' is not a device number\n", argv[i]);
                return 2;
            }
            o.device = (int)v;
        } else if (strcmp(argv[i], "--verbose") == 0 || strcmp(argv[i], "-v") == 0) {
            o.verbose = 1;
        } else {
            argv[n++] = argv[i];
        }
    }
    argc = n;
    irid_log_set_sink(log_to_stderr, &o);
    { /* PoCL's cache below irid's, before any OpenCL call */
        char dir[1200];
        irid_cl_pocl_cache_dir(dir, sizeof dir);
        if (dir[0] && !getenv("POCL_CACHE_DIR"))
            setenv("POCL_CACHE_DIR", dir, 0);
    }
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    for (int i = 0; i < NFAMILIES; i++)
        if (strcmp(argv[1], families[i].name) == 0)
            return families[i].run(&o, argc - 1, argv + 1);
    fprintf(stderr, "irid-bench: unknown family '%s'\n", argv[1]);
    usage(stderr);
    return 2;
}
