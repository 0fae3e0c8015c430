/* irid: bench_common.c -- see bench_common.h. */
#define _POSIX_C_SOURCE 200809L
#include "bench_common.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "colour/spectrum.h"
#include "geom/bezier_ref.h"
#include "render/render.h"

double irid_bench_wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double irid_bench_cpu_s(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
           1e-6 * (double)ru.ru_stime.tv_usec;
}

double irid_bench_load(void)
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

int irid_bench_parse_int(const char *s, int lo, int hi, int *out)
{
    char *end;
    long v = strtol(s, &end, 10);
    if (*end || end == s || v < lo || v > hi)
        return -1;
    *out = (int)v;
    return 0;
}

irid_bench_run irid_bench_run_default(void)
{
    irid_bench_run r = {100000, 200, 1, 2.0};
    return r;
}

int irid_bench_run_option(const char *a, const char *v, irid_bench_run *r, int *bad)
{
    if (strcmp(a, "--points") != 0 && strcmp(a, "--check") != 0 && strcmp(a, "--seed") != 0 &&
        strcmp(a, "--seconds") != 0)
        return 0;
    if (!v) {
        *bad = 1;
    } else if (strcmp(a, "--points") == 0) {
        *bad = irid_bench_parse_int(v, 1, 100000000, &r->npoints) != 0;
    } else if (strcmp(a, "--check") == 0) {
        *bad = irid_bench_parse_int(v, 0, 1000000, &r->check) != 0;
    } else if (strcmp(a, "--seed") == 0) {
        *bad = irid_bench_parse_int(v, 0, 1000000000, &r->seed) != 0;
    } else {
        char *end;
        double x = strtod(v, &end);
        *bad = *end || end == v || !(x > 0) || x > 1e6;
        if (!*bad)
            r->seconds = x;
    }
    return 1;
}

int irid_bench_distance_parse(const char *cmd, int argc, char **argv, void (*usage)(FILE *),
                              irid_bench_own_option own_option, void *own, const char **path, int *brute,
                              irid_bench_run *run)
{
    *path = NULL;
    *brute = 0;
    *run = irid_bench_run_default();
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int bad = 0;
        if (strcmp(a, "--brute") == 0) {
            *brute = 1;
            continue;
        }
        if (a[0] != '-') {
            if (*path) {
                usage(stderr);
                return 2;
            }
            *path = a;
            continue;
        }
        if (!irid_bench_run_option(a, v, run, &bad)) {
            int k = own_option(a, v, own, &bad);
            if (k == 2)
                return 2;
            bad |= k == 0;
        }
        if (bad) {
            fprintf(stderr, "irid-bench %s: bad option '%s%s%s'\n", cmd, a, v ? " " : "", v ? v : "");
            usage(stderr);
            return 2;
        }
        i++;
    }
    if (!*path) {
        usage(stderr);
        return 2;
    }
    return -1;
}

/* xorshift64* (Vigna 2016), the top 53 bits as a double in [0, 1); the state
 * starts from the seed by one step of a Weyl sequence. */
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

/* A random surface point S(u, v) of a random patch and its unit normal
 * (zero where it is undefined). */
static void surface_point(const irid_patch_model *m, point_rng *r, double s[3], double n[3])
{
    int p = (int)(point_rng_unit(r) * m->count);
    p = p >= m->count ? m->count - 1 : p;
    double u = point_rng_unit(r), v = point_rng_unit(r), su[3], sv[3];
    irid_ref_eval(m, p, u, v, s, su, sv);
    n[0] = su[1] * sv[2] - su[2] * sv[1];
    n[1] = su[2] * sv[0] - su[0] * sv[2];
    n[2] = su[0] * sv[1] - su[1] * sv[0];
    double ln = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int c = 0; c < 3; c++)
        n[c] = ln > 0 ? n[c] / ln : 0.0;
}

void irid_bench_distance_points(const irid_patch_model *m, unsigned long long seed, int npoints, float *pts)
{
    double lo[3], hi[3];
    irid_patches_bounds(m, lo, hi);
    const double diag = irid_patches_diagonal(m);
    point_rng r = point_rng_seed(seed);
    for (int k = 0; k < npoints; k++) {
        double q[3];
        if (k % 2 == 0) {
            for (int c = 0; c < 3; c++)
                q[c] = lo[c] - 0.1 * diag + (hi[c] - lo[c] + 0.2 * diag) * point_rng_unit(&r);
        } else {
            double s[3], n[3];
            surface_point(m, &r, s, n);
            double off = (point_rng_unit(&r) - 0.5) * 0.1 * diag;
            for (int c = 0; c < 3; c++)
                q[c] = s[c] + n[c] * off;
        }
        for (int c = 0; c < 3; c++)
            pts[3 * k + c] = (float)q[c];
    }
}

void irid_bench_ray_points(const irid_patch_model *m, unsigned long long seed, int k, int npoints, float *pts)
{
    const double diag = irid_patches_diagonal(m), h = 0.004 * diag;
    point_rng r = point_rng_seed(seed);
    for (int start = 0; start + k <= npoints; start += k) {
        double s[3], n[3], t[3], d[3];
        surface_point(m, &r, s, n);
        if (n[0] == 0 && n[1] == 0 && n[2] == 0)
            n[2] = 1;
        double side = point_rng_unit(&r) < 0.5 ? -1.0 : 1.0, off = (0.01 + 0.04 * point_rng_unit(&r)) * diag;
        /* a tangent: n x (a random vector), up to twice the normal's length */
        double a[3] = {point_rng_unit(&r) - 0.5, point_rng_unit(&r) - 0.5, point_rng_unit(&r) - 0.5};
        t[0] = n[1] * a[2] - n[2] * a[1];
        t[1] = n[2] * a[0] - n[0] * a[2];
        t[2] = n[0] * a[1] - n[1] * a[0];
        double lt = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]), w = 2.0 * point_rng_unit(&r);
        for (int c = 0; c < 3; c++)
            d[c] = -side * n[c] + (lt > 0 ? w * t[c] / lt : 0.0);
        double ld = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (int i = 0; i < k; i++)
            for (int c = 0; c < 3; c++)
                pts[3 * (start + i) + c] = (float)(s[c] + side * off * n[c] + (double)i * h * d[c] / ld);
    }
}

long irid_bench_object_mask(const float *frame, const float *bg, long n, unsigned char *mask)
{
    double white[3];
    irid_d65_white_xyz(white);
    long count = 0;
    for (long i = 0; i < n; i++) {
        float fa[3], fb[3];
        irid_render_accum_mean(frame + 4 * i, 1, fa);
        irid_render_accum_mean(bg + 4 * i, 1, fb);
        double a[3] = {fa[0], fa[1], fa[2]}, b[3] = {fb[0], fb[1], fb[2]};
        mask[i] = irid_ciede2000_xyz(a, b, white) > IRID_BENCH_OBJECT_DE;
        count += mask[i];
    }
    return count;
}
