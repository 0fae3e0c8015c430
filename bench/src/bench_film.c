/* irid: bench_film.c -- `irid-bench film`: thin-film evaluations per second
 * against accuracy.  Random shading points, each with one angle (0-85
 * degrees) and K stratified wavelengths in 380-780 nm (K = 32 by default, as
 * the renderer evaluates them).  An evaluation is one stack at one angle and
 * one wavelength: both polarisations, R and T.  max_abs_err is the largest
 * |difference| in Rs, Rp, Ts, Tp from the host double reference, over a
 * sample of points.  Prints one line of key=value pairs. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_common.h"
#include "bench.h"
#include "film/film_eval.h"
#include "film_native.h"
#include "film/stack.h"

#define SAMPLE_POINTS 64

/* xorshift64*: deterministic random numbers for the shading points */
static double rnd(unsigned long long *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return (double)((*s * 2685821657736338717ULL) >> 11) * (1.0 / 9007199254740992.0);
}

static int usage(void)
{
    fprintf(stderr, "usage: irid-bench film STACK.json|--preset NAME [--seconds S]\n"
                    "         [--impl opencl|native|reference] [--width W] [--fast-math]\n"
                    "         [--points N] [--wavelengths K] [--seed S]\n");
    return 2;
}

int irid_bench_film(const irid_bench_opts *cli, int argc, char **argv)
{
    const char *file = NULL, *preset = NULL, *impl = "opencl";
    double seconds = 3.0;
    int width = 0, fast = 0, npoints = 16384, K = 32;
    unsigned long long seed = 1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int more = i + 1 < argc;
        if (strcmp(a, "--preset") == 0 && more)
            preset = argv[++i];
        else if (strcmp(a, "--seconds") == 0 && more)
            seconds = atof(argv[++i]);
        else if (strcmp(a, "--impl") == 0 && more)
            impl = argv[++i];
        else if (strcmp(a, "--width") == 0 && more)
            width = atoi(argv[++i]);
        else if (strcmp(a, "--fast-math") == 0)
            fast = 1;
        else if (strcmp(a, "--points") == 0 && more)
            npoints = atoi(argv[++i]);
        else if (strcmp(a, "--wavelengths") == 0 && more)
            K = atoi(argv[++i]);
        else if (strcmp(a, "--seed") == 0 && more)
            seed = strtoull(argv[++i], NULL, 10) | 1;
        else if (a[0] != '-' && !file)
            file = a;
        else
            return usage();
    }
    if (!!file == !!preset || npoints < SAMPLE_POINTS || K < 1 || K > 1024 || !(seconds > 0))
        return usage();
    int is_cl = strcmp(impl, "opencl") == 0, is_native = strcmp(impl, "native") == 0;
    int is_ref = strcmp(impl, "reference") == 0;
    if (!is_cl && !is_native && !is_ref)
        return usage();

    irid_err err;
    irid_stack st;
    if ((file ? irid_stack_load(file, &st, &err) : irid_stack_preset(preset, &st, &err)) != 0 ||
        irid_stack_validate(&st, 380, 780, &err) != 0) {
        fprintf(stderr, "irid-bench film: %s\n", err.msg);
        return 1;
    }
    if (is_ref)
        npoints = SAMPLE_POINTS * 4;
    float *lam = malloc(sizeof(float) * (size_t)npoints * K);
    float *sc = malloc(sizeof(float) * 2 * (size_t)npoints);
    float *out = malloc(sizeof(float) * 4 * (size_t)npoints * K);
    double *dl = malloc(sizeof(double) * K), *ref = malloc(sizeof(double) * 4 * K);
    double *theta = malloc(sizeof(double) * (size_t)npoints);
    for (int p = 0; p < npoints; p++) {
        theta[p] = rnd(&seed) * 85.0 * (3.14159265358979323846 / 180.0);
        sc[2 * p] = (float)sin(theta[p]);
        sc[2 * p + 1] = (float)cos(theta[p]);
        for (int i = 0; i < K; i++)
            lam[(size_t)p * K + i] = (float)(380.0 + (i + rnd(&seed)) * (400.0 / K));
    }

    int status = 1;
    irid_cl cl;
    int have_cl = 0;
    irid_film_device fd;
    int have_fd = 0;
    float *media = NULL;
    double n0 = 1, k0 = 0;
    char name[128];
    if (is_cl) {
        if (irid_cl_open(&cl, cli->device, &err) != 0)
            goto fail;
        have_cl = 1;
        cl.verbose = cli->verbose;
        irid_film_options o;
        irid_film_options_default(&o);
        o.width = width;
        o.fast_math = fast;
        if (irid_film_device_init(&fd, &cl, &st, 380, 780, &o, &err) != 0)
            goto fail;
        have_fd = 1;
        snprintf(name, sizeof name, "opencl-w%d%s", fd.width, fast ? "-fast" : "");
    } else if (is_native) {
        if (irid_stack_disperses(&st)) {
            irid_fail(&err, "the native peer handles non-dispersive stacks only (%s disperses)",
                      st.name);
            goto fail;
        }
        media = malloc(sizeof(float) * 3 * st.nmedia);
        irid_stack_nk(&st, 0, 550, &n0, &k0, &err);
        for (int m = 0; m < st.nmedia; m++) {
            double n, k;
            irid_stack_nk(&st, m, 550, &n, &k, &err);
            media[3 * m] = (float)(n * n - k * k - n0 * n0);
            media[3 * m + 1] = (float)(2 * n * k);
            media[3 * m + 2] = (float)st.media[m].d_nm;
        }
        snprintf(name, sizeof name, "native-omp%d", irid_film_native_threads());
    } else {
        snprintf(name, sizeof name, "reference-double");
    }

    /* One run: every point once. */
    double load = irid_bench_load();
    double kernel_s = 0, t0 = irid_bench_wall_s(), elapsed = 0, c0 = irid_bench_cpu_s();
    long long evals = 0;
    int lossless = !irid_stack_absorbs(&st, 380, 780);
    int first = 1;
    do {
        if (is_cl) {
            double ms = 0;
            if (irid_film_device_eval(&fd, npoints, K, lam, sc, out, &ms, &err) != 0)
                goto fail;
            kernel_s += ms * 1e-3;
        } else if (is_native) {
            irid_film_native_eval(st.nmedia, media, (float)n0, lossless, npoints, K, lam, sc,
                                  out);
        } else {
            for (int p = 0; p < npoints; p++) {
                for (int i = 0; i < K; i++)
                    dl[i] = lam[(size_t)p * K + i];
                if (irid_film_reference(&st, theta[p], dl, K, ref, &err) != 0)
                    goto fail;
                for (int i = 0; i < K; i++)
                    for (int c = 0; c < 4; c++)
                        out[((size_t)p * 4 + c) * K + i] = (float)ref[4 * i + c];
            }
        }
        if (first) { /* the first run includes set-up effects: do not time it */
            first = 0;
            t0 = irid_bench_wall_s();
            c0 = irid_bench_cpu_s();
            kernel_s = 0;
            continue;
        }
        evals += (long long)npoints * K;
        elapsed = irid_bench_wall_s() - t0;
    } while (elapsed < seconds);
    double cpu = irid_bench_cpu_s() - c0;

    /* Accuracy on a sample of points, against the double reference at the
     * same (float) wavelengths and angles. */
    double worst = 0;
    for (int p = 0; p < SAMPLE_POINTS; p++) {
        for (int i = 0; i < K; i++)
            dl[i] = lam[(size_t)p * K + i];
        if (irid_film_reference(&st, acos((double)sc[2 * p + 1]), dl, K, ref, &err) != 0)
            goto fail;
        for (int i = 0; i < K; i++)
            for (int c = 0; c < 4; c++) {
                double e = fabs(out[((size_t)p * 4 + c) * K + i] - ref[4 * i + c]);
                if (!(e <= worst))
                    worst = isnan(e) ? INFINITY : e;
            }
    }
    printf("impl=%s layers=%d evaluations=%lld seconds=%.3f evals_per_s=%.4g max_abs_err=%.2e",
           name, irid_stack_layers(&st), evals, elapsed, evals / elapsed, worst);
    if (is_cl)
        printf(" kernel_s=%.3f kernel_evals_per_s=%.4g", kernel_s, evals / kernel_s);
    printf(" evals_per_cpu_s=%.4g load=%.2f", evals / cpu, load);
    printf(" stack=\"%s\"\n", st.name);
    status = 0;
fail:
    if (status)
        fprintf(stderr, "irid-bench film: %s\n", err.msg);
    if (have_fd)
        irid_film_device_free(&fd);
    if (have_cl)
        irid_cl_close(&cl);
    irid_stack_free(&st);
    free(lam);
    free(sc);
    free(out);
    free(dl);
    free(ref);
    free(theta);
    free(media);
    return status;
}
