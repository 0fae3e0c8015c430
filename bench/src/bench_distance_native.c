/* irid: bench_distance_native.c -- `irid-bench distance-native PATCHES
 * [--points N] [--seconds S] [--check K] [--seed N] [--brute]`: the shared
 * distance search (kernels/bezier_distance.h) compiled natively in float
 * with OpenMP (host/bezier_native.c), on the point set of `irid-bench
 * distance`, so that the two lines give the ratio PoCL / native.  Prints one
 * key=value line in the style of `irid-bench distance`:
 *   impl=native-omp threads=T method=clip-bicubic-bvh patches=P queries=N
 *   seconds=S queries_per_s=X max_abs_err=E bytes_per_patch=B diag=D
 *   err_over_diag=E/D wrong=W/K tol_uv newton cpu_s queries_per_cpu_s load
 *
 * The buffers are the device's: irid_patches_to_buffers and irid_bvh_build
 * (as irid_bz_scene_open builds them), with the same float geometry.
 *
 * Points: `irid-bench distance`'s default set, from the same generator
 * (irid_bench_distance_points, bench_common.h), so with the same --seed the
 * sets are identical.
 *
 * Timing as there: one warm-up run on the first 1024 points, then whole
 * passes over the set until --seconds have passed; wall time and the CPU
 * time of the process (all OpenMP threads).  max_abs_err is against the
 * host double reference (host/bezier_ref.c) on --check points spread over
 * the set, the distance formed in double from the float closest point;
 * `wrong` counts checked points off by more than 1e-5 of the diagonal. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_common.h"
#include "bezier_native.h"
#include "geom/bezier_ref.h"
#include "geom/bvh.h"
#include "bench.h"
#include "kernels/patch_layout.h"
#include "geom/patches.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: irid-bench distance-native PATCHES [--points N] [--seconds S] [--check K]\n"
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

/* The settings the OpenCL benchmark takes at run time are compile-time ones
 * here: named, they stop the run with why. */
static int native_option(const char *a, const char *v, void *own, int *bad)
{
    (void)v;
    (void)own;
    (void)bad;
    if (strcmp(a, "--method") == 0 || strcmp(a, "--tol-uv") == 0 || strcmp(a, "--newton") == 0 ||
        strcmp(a, "--iters") == 0 || strcmp(a, "--samples") == 0) {
        fprintf(stderr, "irid-bench distance-native: %s is a compile-time setting of the search; the native "
                        "build has the header's defaults (Bezier clipping, tol_uv %g, newton %d)\n",
                a, irid_bz_native_tol_uv(), irid_bz_native_newton());
        return 2;
    }
    return 0;
}

int irid_bench_distance_native(const irid_bench_opts *cli, int argc, char **argv)
{
    const char *path;
    irid_bench_run run;
    int brute;
    int rc = irid_bench_distance_parse("distance-native", argc, argv, usage, native_option, NULL, &path, &brute, &run);
    if (rc >= 0)
        return rc;
    irid_err err;
    irid_patch_model m;
    if (irid_patches_load(path, &m, &err) != 0) {
        fprintf(stderr, "irid-bench distance-native: %s\n", err.msg);
        return 1;
    }
    /* The reference sees the float geometry of the buffers. */
    irid_patches_round_to_float(&m);
    const double diag = irid_patches_diagonal(&m);
    int status = 1, have_buffers = 0, have_bvh = 0;
    irid_patch_buffers pb;
    irid_bvh_data bvh;
    float *pts = malloc(sizeof(float) * 3 * (size_t)run.npoints);
    float *outf = malloc(sizeof(float) * IRID_DIST_OUT_FLOATS * (size_t)run.npoints);
    int *outi = malloc(sizeof(int) * IRID_DIST_OUT_INTS * (size_t)run.npoints);
    if (!pts || !outf || !outi) {
        fprintf(stderr, "irid-bench distance-native: out of memory for %d points\n", run.npoints);
        goto done;
    }
    if (m.count < 1) {
        fprintf(stderr, "irid-bench distance-native: %s: the model has no patches\n", path);
        goto done;
    }
    if (!irid_patches_all_bicubic(&m)) {
        fprintf(stderr, "irid-bench distance-native: %s: not every patch is bicubic; the native build is the "
                        "bicubic fast path only (use irid-bench distance for the general degree)\n",
                path);
        goto done;
    }
    irid_bench_distance_points(&m, (unsigned long long)run.seed, run.npoints, pts);
    if (irid_patches_to_buffers(&m, &pb, &err) != 0) {
        fprintf(stderr, "irid-bench distance-native: %s: %s\n", path, err.msg);
        goto done;
    }
    have_buffers = 1;
    if (irid_bvh_build(pb.pbox, pb.count, 0.0, &bvh, &err) != 0) {
        fprintf(stderr, "irid-bench distance-native: %s: %s\n", path, err.msg);
        goto done;
    }
    have_bvh = 1;
    const irid_bvh_data *use_bvh = brute ? NULL : &bvh;
    /* Warm-up: starts the thread pool and touches the buffers. */
    int warm = run.npoints < 1024 ? run.npoints : 1024;
    if (irid_bz_native_distance(&pb, use_bvh, pts, warm, outf, outi, &err) != 0) {
        fprintf(stderr, "irid-bench distance-native: %s: %s\n", path, err.msg);
        goto done;
    }
    long long queries = 0;
    const double load = irid_bench_load();
    double t0 = irid_bench_wall_s(), t = 0, c0 = irid_bench_cpu_s();
    do {
        if (irid_bz_native_distance(&pb, use_bvh, pts, run.npoints, outf, outi, &err) != 0) {
            fprintf(stderr, "irid-bench distance-native: %s\n", err.msg);
            goto done;
        }
        queries += run.npoints;
        t = irid_bench_wall_s() - t0;
    } while (t < run.seconds);
    const double cpu = irid_bench_cpu_s() - c0;
    /* Error on a sample, against the double reference. */
    double max_err = 0;
    int wrong = 0, nchk = run.check < run.npoints ? run.check : run.npoints;
    for (int k = 0; k < nchk; k++) {
        int idx = (int)((long long)k * run.npoints / nchk);
        double q[3] = {pts[3 * idx], pts[3 * idx + 1], pts[3 * idx + 2]};
        irid_ref_dist r;
        irid_ref_distance(&m, q, &r);
        const float *f = outf + IRID_DIST_OUT_FLOATS * idx;
        double dx = f[3] - q[0], dy = f[4] - q[1], dz = f[5] - q[2];
        double e = isfinite(f[0]) ? fabs(sqrt(dx * dx + dy * dy + dz * dz) - r.dist) : INFINITY;
        if (e > max_err && cli->verbose)
            fprintf(stderr, "irid-bench distance-native: worse point %.9g %.9g %.9g: native %.9g (patch %d, uv "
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
