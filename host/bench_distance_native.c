/* irid: bench_distance_native.c -- `irid bench distance-native PATCHES
 * [--points N] [--seconds S] [--check K] [--seed N] [--brute]`: the shared
 * distance search (kernels/bezier_distance.h) compiled natively in float
 * with OpenMP (host/bezier_native.c), on the point set of `irid bench
 * distance`, so that the two lines give the ratio PoCL / native.  Prints one
 * key=value line in the style of `irid bench distance`:
 *   impl=native-omp threads=T method=clip-bicubic-bvh patches=P queries=N
 *   seconds=S queries_per_s=X max_abs_err=E bytes_per_patch=B diag=D
 *   err_over_diag=E/D wrong=W/K tol_uv newton cpu_s queries_per_cpu_s load
 *
 * The buffers are the device's: irid_patches_to_buffers and irid_bvh_build
 * (as irid_bz_scene_open builds them), with the same float geometry.
 *
 * Points (the description of `irid bench distance`'s default set): half
 * uniform in the model's box inflated by 10% of its diagonal on every side,
 * half within 5% of the diagonal of the surface (a random patch, (u, v) and
 * an offset along the unit normal); even indices are box points, odd ones
 * surface points.  The generator (irid_bench_distance_points, declared in
 * bezier_native.h for bench/opcount too) is this file's own: the xorshift64*
 * stream and the seed mapping are chosen to be the ones of bench_distance.c,
 * drawn in the same order, so with the same --seed the sets are identical
 * (bench_distance.c keeps its generator static, so it is not shared).
 *
 * Timing as there: one warm-up run on the first 1024 points, then whole
 * passes over the set until --seconds have passed; wall time and the CPU
 * time of the process (all OpenMP threads).  max_abs_err is against the
 * host double reference (host/bezier_ref.c) on --check points spread over
 * the set, the distance formed in double from the float closest point;
 * `wrong` counts checked points off by more than 1e-5 of the diagonal. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "bezier_native.h"
#include "bezier_ref.h"
#include "bvh.h"
#include "cli.h"
#include "patch_layout.h"
#include "patches.h"

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CPU time of the whole process, all threads. */
static double process_cpu_s(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
           1e-6 * (double)ru.ru_stime.tv_usec;
}

/* The 1-minute load average: other work on the machine skews wall times. */
static double load_1min(void)
{
    double l = -1;
    FILE *f = fopen("/proc/loadavg", "r");
    if (f) {
        if (fscanf(f, "%lf", &l) != 1)
            l = -1;
        fclose(f);
    }
    return l;
}

/* xorshift64* (Vigna 2016: shifts 12, 25, 27, multiplier 2685821657736338717),
 * the top 53 bits as a double in [0, 1).  The state starts from the seed by
 * one step of a Weyl sequence with the golden-ratio increment. */
typedef struct point_rng {
    uint64_t s;
} point_rng;

static point_rng point_rng_seed(uint64_t seed)
{
    point_rng r;
    r.s = seed * 0x9E3779B97F4A7C15ULL + 0x632BE59BD9B4E019ULL;
    return r;
}

static double point_rng_unit(point_rng *r)
{
    r->s ^= r->s >> 12;
    r->s ^= r->s << 25;
    r->s ^= r->s >> 27;
    return (double)((r->s * 2685821657736338717ULL) >> 11) * 0x1.0p-53;
}

/* The query points (see the top), float x y z each. */
void irid_bench_distance_points(const irid_patch_model *m, unsigned long long seed, int npoints, float *pts)
{
    double lo[3], hi[3];
    irid_patches_bounds(m, lo, hi);
    const double diag = irid_patches_diagonal(m);
    point_rng r = point_rng_seed(seed);
    for (int k = 0; k < npoints; k++) {
        double q[3];
        if (k % 2 == 0) {
            for (int c = 0; c < 3; c++) {
                double width = hi[c] - lo[c] + 0.2 * diag;
                q[c] = lo[c] - 0.1 * diag + width * point_rng_unit(&r);
            }
        } else {
            int p = (int)(point_rng_unit(&r) * m->count);
            if (p >= m->count)
                p = m->count - 1;
            double u = point_rng_unit(&r), v = point_rng_unit(&r);
            double s[3], su[3], sv[3], n[3];
            irid_ref_eval(m, p, u, v, s, su, sv);
            n[0] = su[1] * sv[2] - su[2] * sv[1];
            n[1] = su[2] * sv[0] - su[0] * sv[2];
            n[2] = su[0] * sv[1] - su[1] * sv[0];
            double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            double offset = (point_rng_unit(&r) - 0.5) * 0.1 * diag; /* within +-5% of the diagonal */
            for (int c = 0; c < 3; c++)
                q[c] = s[c] + (len > 0 ? n[c] / len : 0.0) * offset;
        }
        for (int c = 0; c < 3; c++)
            pts[3 * k + c] = (float)q[c];
    }
}

static void usage(FILE *f)
{
    fprintf(f, "usage: irid bench distance-native PATCHES [--points N] [--seconds S] [--check K]\n"
               "         [--seed N] [--brute]\n"
               "  PATCHES   a .bpt or .json file, or synth:NAME, of bicubic patches only\n"
               "  --points  query points (default 100000)\n"
               "  --seconds minimum timed duration (default 2)\n"
               "  --check   points compared with the double reference (default 200)\n"
               "  --brute   every patch instead of the BVH\n"
               "The search is kernels/bezier_distance.h at its compiled-in defaults (Bezier\n"
               "clipping, tol_uv %g, %d polish steps), in float, on OpenMP threads\n"
               "(OMP_NUM_THREADS).\n",
            irid_bz_native_tol_uv(), irid_bz_native_newton());
}

static int parse_int(const char *s, int lo, int hi, int *out)
{
    char *end;
    long v = strtol(s, &end, 10);
    if (*end || end == s || v < lo || v > hi)
        return -1;
    *out = (int)v;
    return 0;
}

int irid_bench_distance_native(const irid_cli *cli, int argc, char **argv)
{
    const char *path = NULL;
    int npoints = 100000, check = 200, seed = 1, brute = 0;
    double seconds = 2.0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int bad = 0;
        if (strcmp(a, "--brute") == 0) {
            brute = 1;
            continue;
        }
        if (a[0] != '-') {
            if (path) {
                usage(stderr);
                return 2;
            }
            path = a;
            continue;
        }
        if (!v) {
            bad = 1;
        } else if (strcmp(a, "--points") == 0) {
            bad = parse_int(v, 1, 100000000, &npoints);
        } else if (strcmp(a, "--check") == 0) {
            bad = parse_int(v, 0, 1000000, &check);
        } else if (strcmp(a, "--seed") == 0) {
            bad = parse_int(v, 0, 1000000000, &seed);
        } else if (strcmp(a, "--seconds") == 0) {
            char *end;
            seconds = strtod(v, &end);
            bad = *end || end == v || !(seconds > 0) || seconds > 1e6;
        } else if (strcmp(a, "--method") == 0 || strcmp(a, "--tol-uv") == 0 || strcmp(a, "--newton") == 0 ||
                   strcmp(a, "--iters") == 0 || strcmp(a, "--samples") == 0) {
            fprintf(stderr, "irid bench distance-native: %s is a compile-time setting of the search; the native "
                            "build has the header's defaults (Bezier clipping, tol_uv %g, newton %d)\n",
                    a, irid_bz_native_tol_uv(), irid_bz_native_newton());
            return 2;
        } else {
            bad = 1;
        }
        if (bad) {
            fprintf(stderr, "irid bench distance-native: bad option '%s%s%s'\n", a, v ? " " : "", v ? v : "");
            usage(stderr);
            return 2;
        }
        i++;
    }
    if (!path) {
        usage(stderr);
        return 2;
    }
    irid_err err;
    irid_patch_model m;
    if (irid_patches_load(path, &m, &err) != 0) {
        fprintf(stderr, "irid bench distance-native: %s\n", err.msg);
        return 1;
    }
    /* The reference sees the float geometry of the buffers. */
    irid_patches_round_to_float(&m);
    const double diag = irid_patches_diagonal(&m);
    int status = 1, have_buffers = 0, have_bvh = 0;
    irid_patch_buffers pb;
    irid_bvh_data bvh;
    float *pts = malloc(sizeof(float) * 3 * (size_t)npoints);
    float *outf = malloc(sizeof(float) * IRID_DIST_OUT_FLOATS * (size_t)npoints);
    int *outi = malloc(sizeof(int) * IRID_DIST_OUT_INTS * (size_t)npoints);
    if (!pts || !outf || !outi) {
        fprintf(stderr, "irid bench distance-native: out of memory for %d points\n", npoints);
        goto done;
    }
    if (m.count < 1) {
        fprintf(stderr, "irid bench distance-native: %s: the model has no patches\n", path);
        goto done;
    }
    if (!irid_patches_all_bicubic(&m)) {
        fprintf(stderr, "irid bench distance-native: %s: not every patch is bicubic; the native build is the "
                        "bicubic fast path only (use irid bench distance for the general degree)\n",
                path);
        goto done;
    }
    irid_bench_distance_points(&m, (unsigned long long)seed, npoints, pts);
    if (irid_patches_to_buffers(&m, &pb, &err) != 0) {
        fprintf(stderr, "irid bench distance-native: %s: %s\n", path, err.msg);
        goto done;
    }
    have_buffers = 1;
    if (irid_bvh_build(pb.pbox, pb.count, 0.0, &bvh, &err) != 0) {
        fprintf(stderr, "irid bench distance-native: %s: %s\n", path, err.msg);
        goto done;
    }
    have_bvh = 1;
    const irid_bvh_data *use_bvh = brute ? NULL : &bvh;
    /* Warm-up: starts the thread pool and touches the buffers. */
    int warm = npoints < 1024 ? npoints : 1024;
    if (irid_bz_native_distance(&pb, use_bvh, pts, warm, outf, outi, &err) != 0) {
        fprintf(stderr, "irid bench distance-native: %s: %s\n", path, err.msg);
        goto done;
    }
    long long queries = 0;
    const double load = load_1min();
    double t0 = wall_s(), t = 0, c0 = process_cpu_s();
    do {
        if (irid_bz_native_distance(&pb, use_bvh, pts, npoints, outf, outi, &err) != 0) {
            fprintf(stderr, "irid bench distance-native: %s\n", err.msg);
            goto done;
        }
        queries += npoints;
        t = wall_s() - t0;
    } while (t < seconds);
    const double cpu = process_cpu_s() - c0;
    /* Error on a sample, against the double reference. */
    double max_err = 0;
    int wrong = 0, nchk = check < npoints ? check : npoints;
    for (int k = 0; k < nchk; k++) {
        int idx = (int)((long long)k * npoints / nchk);
        double q[3] = {pts[3 * idx], pts[3 * idx + 1], pts[3 * idx + 2]};
        irid_ref_dist r;
        irid_ref_distance(&m, q, &r);
        const float *f = outf + IRID_DIST_OUT_FLOATS * idx;
        double dx = f[3] - q[0], dy = f[4] - q[1], dz = f[5] - q[2];
        double e = isfinite(f[0]) ? fabs(sqrt(dx * dx + dy * dy + dz * dz) - r.dist) : INFINITY;
        if (e > max_err && cli->verbose)
            fprintf(stderr, "irid bench distance-native: worse point %.9g %.9g %.9g: native %.9g (patch %d, uv "
                            "%.7g %.7g), reference %.9g (patch %d, uv %.7g %.7g)\n",
                    q[0], q[1], q[2], e + r.dist, outi[IRID_DIST_OUT_INTS * idx], f[1], f[2], r.dist, r.patch, r.u,
                    r.v);
        max_err = e > max_err ? e : max_err;
        wrong += e > 1e-5 * diag;
    }
    /* The buffers the device would hold, counted as irid_bz_device_open does. */
    size_t bytes = irid_patch_buffers_bytes(&pb) + (brute ? 0 : irid_bvh_bytes(&bvh));
    printf("impl=native-omp threads=%d method=clip-bicubic-%s patches=%d queries=%lld seconds=%.3f "
           "queries_per_s=%.0f max_abs_err=%.3g bytes_per_patch=%.1f diag=%.4g err_over_diag=%.3g wrong=%d/%d "
           "tol_uv=%g newton=%d cpu_s=%.3f queries_per_cpu_s=%.0f load=%.2f\n",
           irid_bz_native_threads(), brute ? "brute" : "bvh", m.count, queries, t, (double)queries / t, max_err,
           (double)bytes / m.count, diag, max_err / diag, wrong, nchk, irid_bz_native_tol_uv(),
           irid_bz_native_newton(), cpu, (double)queries / cpu, load);
    status = 0;
done:
    if (have_bvh)
        irid_bvh_free(&bvh);
    if (have_buffers)
        irid_patch_buffers_free(&pb);
    free(pts);
    free(outf);
    free(outi);
    irid_patches_free(&m);
    return status;
}
