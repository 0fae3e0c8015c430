/* irid: bench_common.h -- what the `irid-bench` commands share: clocks, the
 * load average, and the point sets of the distance benchmarks (so that the
 * OpenCL kernel, its native peer and bench/opcount query the same points). */
#ifndef IRID_BENCH_COMMON_H
#define IRID_BENCH_COMMON_H

#include <stdio.h>

#include "geom/patches.h"

/* Monotonic wall-clock seconds. */
double irid_bench_wall_s(void);

/* CPU seconds of the whole process, every thread (PoCL's and OpenMP's): with
 * other work on the machine, work per CPU second is the steadier figure. */
double irid_bench_cpu_s(void);

/* The 1-minute load average (-1 when unreadable): other work on the machine
 * skews wall times. */
double irid_bench_load(void);

/* A pixel is an object's when its colour differs from the background's by
 * more than this CIEDE2000 (bench_converge.c's mask, irid-bench compare
 * --scene). */
#define IRID_BENCH_OBJECT_DE 0.5

/* The objects' pixels of n accumulated pixels (4 floats each: the sums of
 * X, Y, Z and the count, render.h) of a frame against the same pixels of its
 * background: mask[i] = 1 where they differ by more than
 * IRID_BENCH_OBJECT_DE.  Returns how many. */
long irid_bench_object_mask(const float *frame, const float *bg, long n, unsigned char *mask);

/* An integer option value in [lo, hi]: 0, or -1 when it is not one. */
int irid_bench_parse_int(const char *s, int lo, int hi, int *out);

/* The run options the distance benchmarks share. */
typedef struct irid_bench_run {
    int npoints; /* --points, default 100000 */
    int check;   /* --check: points compared with the double reference, default 200 */
    int seed;    /* --seed, default 1 */
    double seconds; /* --seconds: minimum timed duration, default 2 */
} irid_bench_run;

irid_bench_run irid_bench_run_default(void);

/* A command's own options for irid_bench_distance_parse: given option a
 * and the next argument v (NULL at the end), returns 1 when a is one of
 * them (its value v is then consumed; *bad set when it is missing or
 * wrong), 0 when it is not, 2 to stop with exit status 2 (it printed why). */
typedef int (*irid_bench_own_option)(const char *a, const char *v, void *own, int *bad);

/* The command line of the distance benchmarks: `PATCHES [--brute]`, the
 * run options above, and the command's own (own_option with own).  Returns
 * -1 when the command should go on, else its exit status 2 (the message
 * "irid-bench CMD: bad option ..." and usage on stderr). */
int irid_bench_distance_parse(const char *cmd, int argc, char **argv, void (*usage)(FILE *),
                              irid_bench_own_option own_option, void *own, const char **path, int *brute,
                              irid_bench_run *run);

/* 1 when option a (with value v, NULL when there is none) is one of the
 * above, with *bad set when its value is missing or out of range; else 0. */
int irid_bench_run_option(const char *a, const char *v, irid_bench_run *r, int *bad);

/* The default point set of `irid-bench distance`: even indices uniform in the
 * model's box inflated by 10% of its diagonal on every side, odd ones within
 * 5% of the diagonal of the surface (a random patch, (u, v) and an offset
 * along the unit normal).  npoints x 3 floats; a fixed stream per seed. */
void irid_bench_distance_points(const irid_patch_model *m, unsigned long long seed, int npoints, float *pts);

/* Sequences of k points along rays, like a ray march (npoints a multiple of
 * k): each starts 1-5% of the diagonal off a random surface point, on a
 * random side, and heads towards the surface at up to about 63 degrees from
 * the normal in steps of 0.4% of the diagonal, so it crosses the surface and
 * leaves it again. */
void irid_bench_ray_points(const irid_patch_model *m, unsigned long long seed, int k, int npoints, float *pts);

#endif
