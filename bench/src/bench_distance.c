/* irid: bench_distance.c -- `irid-bench distance PATCHES [--points N]
 * [--seconds S] [...]`: point-query throughput of the distance kernel and
 * its error against the double reference, as one key=value line:
 *   impl=... patches=P queries=N seconds=T queries_per_s=X max_abs_err=E
 *   bytes_per_patch=B, then diag, err_over_diag, wrong (the fraction of
 *   the checked sample off by more than 1e-5 of the diagonal) and the
 *   method's settings.
 * Points: half uniform in the model's box inflated by 10% of its diagonal
 * on every side, half within 5% of the diagonal of the surface (a random
 * patch, (u, v) and offset along the normal); fixed seed, so runs compare.
 * With --rays K (implied, K = 32, by --method seeded / verified) the points
 * are instead K-step sequences along rays, like a march: each starts 1-5%
 * of the diagonal off the surface on a random side of a random surface
 * point and heads towards the surface at up to about 63 degrees from the
 * normal, in steps of 0.4% of the diagonal, so it crosses the surface and
 * leaves it again.  Methods clip, seeded and verified then answer the same
 * points: from scratch, seeded by the previous answer of the sequence
 * (Newton, clipping when Newton fails), or seeded and verified against the
 * other patches (kernels/bezier_distance.h, "seeded queries").
 * The clock is wall time around the batched kernel runs, after one warm-up
 * run (program build and first launch excluded); it includes the small
 * transfers of points and results. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_common.h"
#include "geom/bezier_device.h"
#include "kernels/bezier_distance.h" /* the kernels' defaults, to print the settings in force */
#include "geom/bezier_ref.h"
#include "bench.h"
#include "kernels/patch_layout.h"
#include "geom/patches.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: irid-bench distance PATCHES [--points N] [--seconds S]\n"
               "         [--method clip|newton|sample|seeded|verified] [--rays K] [--hint-radius F]\n"
               "         [--tol-uv X] [--newton K] [--iters K]\n"
               "         [--samples S] [--brute] [--check K] [--seed N]\n"
               "  PATCHES   a .bpt or .json file, or synth:NAME (e.g. synth:random:1000)\n"
               "  --points  query points (default 100000)\n"
               "  --seconds minimum timed duration (default 2)\n"
               "  --method  clip: Bezier clipping (default); newton: Newton from the nearest\n"
               "            control point of every patch the BVH keeps; sample: dense grid;\n"
               "            seeded: Newton from the previous answer along a ray, clipping as\n"
               "            the fallback; verified: seeded, then the other patches clipped\n"
               "  --rays    points as K-step sequences along rays (32 for seeded/verified)\n"
               "  --hint-radius  seeded answers are trusted closer than this fraction of the\n"
               "            diagonal to the surface (default 0.02)\n"
               "  --tol-uv  clip region size that ends a search; --newton polish steps;\n"
               "  --iters   Newton steps (method newton); --samples grid size (method sample)\n"
               "  --brute   every patch instead of the BVH\n"
               "  --check   points compared with the double reference (default 200)\n");
}

/* The options of `irid-bench distance` beyond the shared ones. */
typedef struct distance_own {
    irid_bz_options *opt;
    double *hint_radius;
} distance_own;

static int distance_option(const char *a, const char *v, void *own, int *bad)
{
    irid_bz_options *opt = ((distance_own *)own)->opt;
    if (strcmp(a, "--newton") != 0 && strcmp(a, "--iters") != 0 && strcmp(a, "--rays") != 0 &&
        strcmp(a, "--samples") != 0 && strcmp(a, "--hint-radius") != 0 && strcmp(a, "--tol-uv") != 0 &&
        strcmp(a, "--method") != 0)
        return 0;
    if (!v) {
        *bad = 1;
    } else if (strcmp(a, "--newton") == 0) {
        *bad = irid_bench_parse_int(v, 0, 64, &opt->newton);
    } else if (strcmp(a, "--iters") == 0) {
        *bad = irid_bench_parse_int(v, 1, 256, &opt->seed_iters);
    } else if (strcmp(a, "--rays") == 0) {
        *bad = irid_bench_parse_int(v, 1, 1024, &opt->seqlen);
    } else if (strcmp(a, "--samples") == 0) {
        *bad = irid_bench_parse_int(v, 2, 256, &opt->samples);
    } else if (strcmp(a, "--hint-radius") == 0 || strcmp(a, "--tol-uv") == 0) {
        char *end;
        double x = strtod(v, &end);
        *bad = *end || end == v || !(x > 0) || x > (a[2] == 'h' ? 100 : 1e6);
        if (!*bad && a[2] == 'h')
            *((distance_own *)own)->hint_radius = x;
        else if (!*bad)
            opt->tol_uv = x;
    } else if (strcmp(v, "clip") == 0) {
        opt->method = 0;
    } else if (strcmp(v, "newton") == 0) {
        opt->method = 1;
    } else if (strcmp(v, "sample") == 0) {
        opt->method = 2;
    } else if (strcmp(v, "seeded") == 0) {
        opt->hint = 1;
    } else if (strcmp(v, "verified") == 0) {
        opt->hint = 2;
    } else {
        *bad = 1;
    }
    return 1;
}

int irid_bench_distance(const irid_bench_opts *cli, int argc, char **argv)
{
    const char *path;
    irid_bench_run run;
    double hint_radius = 0.02;
    irid_bz_options opt = irid_bz_options_default();
    distance_own own = {&opt, &hint_radius};
    int rc = irid_bench_distance_parse("distance", argc, argv, usage, distance_option, &own, &path, &opt.brute, &run);
    if (rc >= 0)
        return rc;
    if (opt.hint && opt.seqlen == 0)
        opt.seqlen = 32;
    if (opt.hint && opt.method != 0) {
        fprintf(stderr, "irid-bench distance: seeded queries fall back on Bezier clipping only\n");
        return 2;
    }
    if (opt.seqlen > 0)
        run.npoints = (run.npoints + opt.seqlen - 1) / opt.seqlen * opt.seqlen;
    irid_err err;
    irid_patch_model m;
    if (irid_patches_load(path, &m, &err) != 0) {
        fprintf(stderr, "irid-bench distance: %s\n", err.msg);
        return 1;
    }
    /* The reference sees the kernels' float geometry. */
    irid_patches_round_to_float(&m);
    double diag = irid_patches_diagonal(&m);
    opt.hint_radius = hint_radius * diag;
    float *pts = malloc(sizeof(float) * 3 * (size_t)run.npoints);
    float *outf = malloc(sizeof(float) * IRID_DIST_OUT_FLOATS * (size_t)run.npoints);
    int *outi = malloc(sizeof(int) * IRID_DIST_OUT_INTS * (size_t)run.npoints);
    int status = 1;
    irid_cl cl;
    int have_cl = 0, have_scene = 0;
    irid_bz_scene scene;
    if (!pts || !outf || !outi) {
        fprintf(stderr, "irid-bench distance: out of memory for %d points\n", run.npoints);
        goto done;
    }
    if (opt.seqlen > 0)
        irid_bench_ray_points(&m, (unsigned long long)run.seed, opt.seqlen, run.npoints, pts);
    else
        irid_bench_distance_points(&m, (unsigned long long)run.seed, run.npoints, pts);
    if (irid_cl_open(&cl, cli->device, &err) != 0) {
        fprintf(stderr, "irid-bench distance: %s\n", err.msg);
        goto done;
    }
    have_cl = 1;
    cl.verbose = cli->verbose;
    if (irid_bz_scene_open(&cl, &m, &opt, &scene, &err) != 0) {
        fprintf(stderr, "irid-bench distance: %s: %s\n", path, err.msg);
        goto done;
    }
    have_scene = 1;
    /* Warm-up: builds the program and runs the kernel once. */
    int warm = run.npoints < 1024 ? run.npoints : 1024;
    if (opt.seqlen > 0)
        warm = warm / opt.seqlen * opt.seqlen;
    if (irid_bz_device_distance(&scene.dev, pts, warm, outf, outi, NULL, &err) != 0) {
        fprintf(stderr, "irid-bench distance: %s\n", err.msg);
        goto done;
    }
    long long queries = 0;
    const double load = irid_bench_load();
    double t0 = irid_bench_wall_s(), t = 0, c0 = irid_bench_cpu_s();
    do {
        if (irid_bz_device_distance(&scene.dev, pts, run.npoints, outf, outi, NULL, &err) != 0) {
            fprintf(stderr, "irid-bench distance: %s\n", err.msg);
            goto done;
        }
        queries += run.npoints;
        t = irid_bench_wall_s() - t0;
    } while (t < run.seconds);
    double cpu = irid_bench_cpu_s() - c0;
    /* Error on a sample, against the double reference. */
    double max_err = 0;
    int wrong = 0, nchk = run.check < run.npoints ? run.check : run.npoints;
    for (int k = 0; k < nchk; k++) {
        int idx = (int)((long long)k * run.npoints / (nchk ? nchk : 1));
        double q[3] = {pts[3 * idx], pts[3 * idx + 1], pts[3 * idx + 2]};
        irid_ref_dist r;
        irid_ref_distance(&m, q, &r);
        const float *f = outf + IRID_DIST_OUT_FLOATS * idx;
        double dx = f[3] - q[0], dy = f[4] - q[1], dz = f[5] - q[2];
        double e = fabs(sqrt(dx * dx + dy * dy + dz * dz) - r.dist);
        if (!isfinite(f[0]))
            e = INFINITY;
        if (e > max_err && cli->verbose)
            fprintf(stderr, "irid-bench distance: worse point %.9g %.9g %.9g: kernel %.9g (patch %d, uv %.7g %.7g), "
                            "reference %.9g (patch %d, uv %.7g %.7g)\n",
                    q[0], q[1], q[2], e + r.dist, outi[IRID_DIST_OUT_INTS * idx], f[1], f[2], r.dist, r.patch, r.u,
                    r.v);
        max_err = e > max_err ? e : max_err;
        wrong += e > 1e-5 * diag;
    }
    static const char *const names[] = {"clip", "newton", "sample"}, *const hints[] = {"", "seeded", "verified"};
    printf("impl=%s-%s-%s patches=%d queries=%lld seconds=%.3f queries_per_s=%.0f max_abs_err=%.3g "
           "bytes_per_patch=%.1f diag=%.4g err_over_diag=%.3g wrong=%d/%d tol_uv=%g newton=%d iters=%d "
           "samples=%d cpu_s=%.3f queries_per_cpu_s=%.0f rays=%d hint_radius=%g load=%.2f\n",
           opt.hint ? hints[opt.hint] : names[opt.method], scene.dev.general ? "general" : "bicubic", opt.brute ? "brute" : "bvh", m.count,
           queries, t, (double)queries / t, max_err, (double)scene.dev.model_bytes / m.count, diag,
           max_err / diag, wrong, nchk, opt.tol_uv > 0 ? opt.tol_uv : IRID_BZ_TOL_UV,
           opt.newton > 0 ? opt.newton : IRID_BZ_NEWTON, opt.seed_iters > 0 ? opt.seed_iters : IRID_BZ_SEED_ITERS,
           opt.samples > 1 ? opt.samples : IRID_BZ_SAMPLES, cpu,
           (double)queries / cpu, opt.seqlen, opt.hint ? hint_radius : 0.0, load);
    status = 0;
done:
    if (have_scene)
        irid_bz_scene_close(&scene);
    if (have_cl)
        irid_cl_close(&cl);
    free(pts);
    free(outf);
    free(outi);
    irid_patches_free(&m);
    return status;
}
