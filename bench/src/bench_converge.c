/* irid: bench_converge.c -- `irid-bench converge SCENE.json`: the samples per
 * pixel a full frame needs to reach a mean CIEDE2000 over the object's own
 * pixels, its time, and the time of the same frame with the patches
 * intersected exactly: the benchmark of the hypertexture goal (issue 12:
 * the beetle at 640x480, mean CIEDE2000 <= 2 over its pixels in <= 120 s;
 * marching at most 3x, the seashell and the plates 2x, the exact render).
 *
 * A converged reference of a whole frame is too expensive, so the error is
 * measured on --windows K windows of --window N x N pixels:
 *   1. the object mask at full size: the scene at MASK_SPP samples per pixel
 *      against the scene with every object's patches emptied (the
 *      background alone, 1 spp); a pixel is the object's when the two differ
 *      by CIEDE2000 > 0.5 (as bench_march.c does);
 *   2. the windows: corners drawn from a fixed stream (--seed, default 1)
 *      among those whose centre pixel is the object's and whose window holds
 *      at least 75% object pixels (50% when too few do), not overlapping,
 *      inside the image;
 *   3. the reference: each window alone (irid_render_run_region: it costs
 *      only its pixels) as two independent halves of --ref-spp / 2 samples,
 *      each with its own seed (not the frames'), whose sums together are the
 *      reference of --ref-spp samples.  Not the sample ranges 0:R/2 and R/2:R
 *      of one render: the first n x n samples of a pixel are stratified row
 *      by row over it (kernels/render.cl, pixel_sample), so those ranges are
 *      its top and bottom halves and differ wherever the image does within a
 *      pixel (on the beetle at 256 spp they differed 2.5 times more than two
 *      seeds' halves).  The error is counted over the windows' object pixels,
 *      those where the reference differs from the background by more than
 *      0.5.
 * Rows (key=value lines):
 *   variant=window     one per window: its corner, its object pixels (by
 *                      the reference) and the mean CIEDE2000 between its
 *                      two reference halves;
 *   variant=reference  the reference's time and its noise: the mean
 *                      CIEDE2000 between the halves over every window object
 *                      pixel (ref_halves_ciede2000); each half is about that
 *                      / sqrt(2) from converged (ref_half_residual), the
 *                      full reference, of twice the samples, about that / 2
 *                      (ref_residual: the difference of two independent
 *                      halves has twice the standard deviation of their
 *                      mean's error);
 *   variant=marched    the full frame at each --spps value with the scene's
 *                      settings (the march as `irid render` does it, or with
 *                      --force-march every object a hypertexture with H = D
 *                      at a tiny offset, as bench_march.c), timed with the
 *                      program already built (a one-window render of each
 *                      variant warms it up; the cached program's load and the
 *                      scene's upload are counted, as `irid render` pays
 *                      them): seconds, CPU seconds of the process,
 *                      seconds_per_mpix_spp, the mean CIEDE2000 over the
 *                      windows' object pixels, the march's counts per sample
 *                      (steps, distance queries, share answered by clipping)
 *                      and the ray segments that ran out of steps;
 *   variant=exact      the same frame with every hypertexture removed, the
 *                      same patches intersected exactly (the cost to beat):
 *                      its error is against the marched reference, i.e. it
 *                      measures another surface (error_of=another_surface);
 *   summary            per scene: the smallest spp whose marched error is <=
 *                      2 and its full-frame seconds ("none" when none is),
 *                      and the marched / exact seconds at each spp. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "bench_common.h"
#include "colour/spectrum.h"
#include "render/render_scene.h"

#define MASK_SPP 2         /* samples per pixel of the full-size mask */
#define GOAL_DE 2.0        /* the goal's mean CIEDE2000 */
#define REF_SEED 0x5EED5EEDu  /* the reference's halves' seeds: the scene's XOR these */
#define REF_SEED2 0x2EED2EEDu
#define MAX_SPPS 16

enum { MARCHED, EXACT, BACKGROUND };
static const char *const kind_name[] = {"marched", "exact", "background"};

static int force_march;

/* A sampling configuration of the full frames (--samplers): the sampler and
 * adaptive sampling's error (0 off).  The mask and the reference always use
 * the scene's own settings without adaptive sampling. */
typedef struct sampling {
    char name[32];
    int independent; /* -1: the scene's sampler */
    double adaptive;
} sampling;
#define MAX_SAMPLINGS 8
static const sampling *frame_sampling;

/* Render region r (NULL: the whole frame, every sample) of the scene at w x h
 * and spp samples per pixel, the scene's seed XOR seed_xor, as kind: the
 * scene's settings (MARCHED), every hypertexture removed (EXACT) or every
 * object's patches emptied (BACKGROUND).  accum gets the region's sums, 4
 * floats per pixel (render.h). */
static int render(irid_cl *cl, const char *path, int w, int h, int spp, unsigned seed_xor, int kind,
                  const irid_render_region *r, float *accum, irid_render_stats *st, irid_err *err)
{
    irid_scene sc;
    if (irid_scene_load(path, &sc, err) != 0)
        return -1;
    for (int o = 0; o < sc.nobjects; o++) {
        irid_scene_hypertexture *ht = &sc.objects[o].hypertexture;
        if (force_march && !ht->enabled) {
            ht->enabled = 1;
            ht->softness = 0.01;
            ht->threshold = 0.999;
            ht->density = IRID_DENSITY_QUADRATIC;
        }
        if (kind != MARCHED)
            ht->enabled = 0;
    }
    sc.camera.width = w;
    sc.camera.height = h;
    sc.render.spp = spp;
    sc.render.seed ^= seed_xor;
    sc.render.adaptive_error = 0;
    if (frame_sampling) {
        if (frame_sampling->independent >= 0)
            sc.render.sampler = frame_sampling->independent ? IRID_SAMPLER_INDEPENDENT : IRID_SAMPLER_SOBOL;
        if (!r)
            sc.render.adaptive_error = frame_sampling->adaptive;
    }
    irid_render_job job;
    int rc = irid_render_job_from_scene(&sc, &job, err);
    if (rc == 0 && kind == BACKGROUND)
        for (int o = 0; o < job.nobjects; o++)
            job.objects[o].patches.count = 0;
    if (rc == 0) {
        irid_render_region full = irid_render_region_full(&job);
        rc = irid_render_run_region(cl, 1, &job, r ? r : &full, accum, st, NULL, err);
    }
    irid_render_job_free(&job);
    irid_scene_free(&sc);
    return rc;
}

/* The XYZ of one accumulated pixel (4 floats), in double. */
static void mean_xyz(const float *a, double xyz[3])
{
    float f[3];
    irid_render_accum_mean(a, 1, f);
    for (int c = 0; c < 3; c++)
        xyz[c] = f[c];
}

/* A fixed stream of 64-bit numbers (splitmix64). */
static uint64_t next_u64(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* Up to k non-overlapping n x n windows inside the w x h mask, corners into
 * wx, wy: drawn in a random order (seed) among the corners whose centre
 * pixel is the object's and whose window is at least min_share object
 * pixels.  Returns how many were placed, -1 out of memory. */
static int place_windows(const unsigned char *mask, int w, int h, int n, int k, double min_share,
                         unsigned long long seed, int *wx, int *wy)
{
    /* sat[(y) * (w + 1) + x]: object pixels above and left of (x, y) */
    long *sat = calloc((size_t)(w + 1) * (h + 1), sizeof *sat);
    int nc = (w - n + 1) * (h - n + 1);
    int *cand = malloc(sizeof(int) * (size_t)nc);
    if (!sat || !cand) {
        free(sat);
        free(cand);
        return -1;
    }
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            sat[(size_t)(y + 1) * (w + 1) + x + 1] = mask[(size_t)y * w + x] + sat[(size_t)y * (w + 1) + x + 1] +
                                                   sat[(size_t)(y + 1) * (w + 1) + x] - sat[(size_t)y * (w + 1) + x];
    int m = 0;
    long need = (long)ceil(min_share * n * n);
    for (int y = 0; y + n <= h; y++)
        for (int x = 0; x + n <= w; x++) {
            long in = sat[(size_t)(y + n) * (w + 1) + x + n] - sat[(size_t)y * (w + 1) + x + n] -
                      sat[(size_t)(y + n) * (w + 1) + x] + sat[(size_t)y * (w + 1) + x];
            if (in >= need && mask[(size_t)(y + n / 2) * w + x + n / 2])
                cand[m++] = y * (w - n + 1) + x;
        }
    uint64_t s = seed;
    int placed = 0;
    for (int i = 0; i < m && placed < k; i++) { /* a Fisher-Yates shuffle, drawn as it goes */
        int j = i + (int)(next_u64(&s) % (uint64_t)(m - i));
        int c = cand[j];
        cand[j] = cand[i];
        cand[i] = c;
        int x = c % (w - n + 1), y = c / (w - n + 1), free_spot = 1;
        for (int q = 0; q < placed && free_spot; q++)
            free_spot = abs(x - wx[q]) >= n || abs(y - wy[q]) >= n;
        if (free_spot) {
            wx[placed] = x;
            wy[placed] = y;
            placed++;
        }
    }
    free(sat);
    free(cand);
    return placed;
}

static int parse_spps(const char *list, int *spps)
{
    int n = 0;
    for (const char *p = list; *p;) {
        char *end;
        long v = strtol(p, &end, 10);
        if (end == p || v < 1 || v > 1 << 20 || n == MAX_SPPS || (*end && *end != ','))
            return 0;
        spps[n++] = (int)v;
        p = *end == ',' ? end + 1 : end;
    }
    return n;
}

/* "sobol,independent,adaptive:1.5,adaptive-independent:1.5" into configurations */
static int parse_samplings(const char *list, sampling *out)
{
    int n = 0;
    for (const char *p = list; *p;) {
        size_t len = strcspn(p, ",");
        char item[64];
        if (len == 0 || len >= sizeof item || n == MAX_SAMPLINGS)
            return 0;
        memcpy(item, p, len);
        item[len] = 0;
        sampling *c = &out[n];
        memset(c, 0, sizeof *c);
        snprintf(c->name, sizeof c->name, "%s", item);
        char *colon = strchr(item, ':');
        if (colon) {
            char *end;
            c->adaptive = strtod(colon + 1, &end);
            if (*end || !(c->adaptive > 0))
                return 0;
            *colon = 0;
        }
        if (strcmp(item, "sobol") == 0 || strcmp(item, "adaptive") == 0)
            c->independent = 0;
        else if (strcmp(item, "independent") == 0 || strcmp(item, "adaptive-independent") == 0)
            c->independent = 1;
        else if (strcmp(item, "scene") == 0)
            c->independent = -1;
        else
            return 0;
        if ((strncmp(item, "adaptive", 8) == 0) != (colon != NULL))
            return 0;
        n++;
        p += len;
        if (*p == ',')
            p++;
    }
    return n;
}

static int usage(void)
{
    fprintf(stderr, "usage: irid-bench converge SCENE.json [--width W] [--height H] [--spps A,B,...] "
                    "[--ref-spp N (even)] [--windows K] [--window N] [--force-march] [--seed S] [--reference-only]\n"
                    "       [--samplers scene|sobol|independent|adaptive:E|adaptive-independent:E,...]\n");
    return 2;
}

int irid_bench_converge(const irid_bench_opts *cli, int argc, char **argv)
{
    const char *path = NULL, *spp_list = "8,16,32,64", *sampling_list = "scene";
    int w = 640, h = 480, ref_spp = 1024, nwin = 8, win = 32, seed = 1, ref_only = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int bad = 0;
        if (strcmp(a, "--force-march") == 0) {
            force_march = 1;
            continue;
        }
        if (strcmp(a, "--reference-only") == 0) {
            ref_only = 1;
            continue;
        }
        if (a[0] != '-') {
            if (path) {
                fprintf(stderr, "irid-bench converge: one scene only ('%s', '%s')\n", path, a);
                return usage();
            }
            path = a;
            continue;
        }
        if (!v) {
            fprintf(stderr, "irid-bench converge: %s: no value or not an option\n", a);
            return usage();
        }
        if (strcmp(a, "--width") == 0)
            bad = irid_bench_parse_int(v, 1, 16384, &w);
        else if (strcmp(a, "--height") == 0)
            bad = irid_bench_parse_int(v, 1, 16384, &h);
        else if (strcmp(a, "--ref-spp") == 0)
            bad = irid_bench_parse_int(v, 2, 1 << 20, &ref_spp) || ref_spp % 2;
        else if (strcmp(a, "--windows") == 0)
            bad = irid_bench_parse_int(v, 1, 1024, &nwin);
        else if (strcmp(a, "--window") == 0)
            bad = irid_bench_parse_int(v, 2, 4096, &win);
        else if (strcmp(a, "--seed") == 0)
            bad = irid_bench_parse_int(v, 0, 1000000000, &seed);
        else if (strcmp(a, "--spps") == 0)
            spp_list = v;
        else if (strcmp(a, "--samplers") == 0)
            sampling_list = v;
        else
            bad = 1;
        if (bad) {
            fprintf(stderr, "irid-bench converge: bad option %s %s\n", a, v);
            return usage();
        }
        i++;
    }
    int spps[MAX_SPPS], nspp = parse_spps(spp_list, spps);
    sampling samplings[MAX_SAMPLINGS];
    int nsamp = parse_samplings(sampling_list, samplings);
    if (nsamp == 0) {
        fprintf(stderr, "irid-bench converge: --samplers '%s' is not a list of samplers\n", sampling_list);
        return usage();
    }
    if (!path || nspp == 0 || win > w || win > h) {
        if (path && nspp == 0)
            fprintf(stderr, "irid-bench converge: --spps '%s' is not a list of sample counts\n", spp_list);
        if (path && (win > w || win > h))
            fprintf(stderr, "irid-bench converge: a %dx%d window does not fit in %dx%d\n", win, win, w, h);
        return usage();
    }

    irid_err err;
    irid_cl cl;
    if (irid_cl_open(&cl, cli->device, &err) != 0) {
        fprintf(stderr, "irid-bench converge: %s\n", err.msg);
        return 1;
    }
    size_t n = (size_t)w * h, wpix = (size_t)win * win;
    float *frame = malloc(sizeof(float) * 4 * n), *bg = malloc(sizeof(float) * 4 * n);
    float *ref = malloc(sizeof(float) * 4 * wpix * nwin), *half = malloc(sizeof(float) * 4 * wpix);
    unsigned char *mask = malloc(n), *wobj = malloc(wpix * nwin);
    int *wx = malloc(sizeof(int) * nwin), *wy = malloc(sizeof(int) * nwin);
    double marched_s[MAX_SPPS], exact_s[MAX_SPPS], marched_de[MAX_SPPS];
    int status = 1;
    irid_render_stats st;
    double white[3];
    irid_d65_white_xyz(white);
    if (!frame || !bg || !ref || !half || !mask || !wobj || !wx || !wy) {
        irid_fail(&err, "out of memory");
        goto fail;
    }

    /* 1. the mask: the scene (also the marched program's first build) against the background */
    if (render(&cl, path, w, h, MASK_SPP, 0, MARCHED, NULL, frame, &st, &err) != 0 ||
        render(&cl, path, w, h, 1, 0, BACKGROUND, NULL, bg, &st, &err) != 0)
        goto fail;
    long nmask = irid_bench_object_mask(frame, bg, (long)n, mask);

    /* 2. the windows */
    double share = 0.75;
    int placed = place_windows(mask, w, h, win, nwin, share, (unsigned long long)seed, wx, wy);
    if (placed >= 0 && placed < nwin) {
        share = 0.5;
        placed = place_windows(mask, w, h, win, nwin, share, (unsigned long long)seed, wx, wy);
    }
    if (placed < 0) {
        irid_fail(&err, "out of memory");
        goto fail;
    }
    if (placed == 0) {
        irid_fail(&err, "no %dx%d window of %dx%d is half object pixels (%ld object pixels at %d spp)", win,
                  win, w, h, nmask, MASK_SPP);
        goto fail;
    }
    if (placed < nwin)
        fprintf(stderr, "irid-bench converge: only %d of %d windows fit (%dx%d, at least half object pixels)\n",
                placed, nwin, win, win);
    nwin = placed;
    printf("scene=%s size=%dx%d mask_spp=%d mask_object_pixels=%ld windows=%d window=%d min_object_share=%.2f "
           "seed=%d\n",
           path, w, h, MASK_SPP, nmask, nwin, win, share, seed);
    fflush(stdout);

    /* the exact variant's program, built before anything is timed */
    irid_render_region r0 = {wx[0], wx[0] + win, wy[0], wy[0] + win, 0, 1};
    if (render(&cl, path, w, h, 1, 0, EXACT, &r0, half, &st, &err) != 0)
        goto fail;

    /* 3. the reference, window by window in two halves of its samples */
    double ref_s = 0, halves_sum = 0;
    long nobj = 0;
    for (int k = 0; k < nwin; k++) {
        float *rk = ref + 4 * wpix * k;
        unsigned char *ok = wobj + wpix * k;
        irid_render_region rw = {wx[k], wx[k] + win, wy[k], wy[k] + win, 0, ref_spp / 2};
        if (render(&cl, path, w, h, ref_spp / 2, REF_SEED, MARCHED, &rw, rk, &st, &err) != 0)
            goto fail;
        ref_s += st.seconds;
        if (render(&cl, path, w, h, ref_spp / 2, REF_SEED2, MARCHED, &rw, half, &st, &err) != 0)
            goto fail;
        ref_s += st.seconds;
        double wsum = 0;
        long wn = 0;
        for (size_t p = 0; p < wpix; p++) {
            size_t i = (size_t)(wy[k] + (int)(p / win)) * w + wx[k] + (int)(p % win);
            double a[3], b[3], full[3], back[3];
            mean_xyz(rk + 4 * p, a);
            mean_xyz(half + 4 * p, b);
            for (int c = 0; c < 4; c++) /* the full reference: both halves' sums */
                rk[4 * p + c] += half[4 * p + c];
            mean_xyz(rk + 4 * p, full);
            mean_xyz(bg + 4 * i, back);
            ok[p] = irid_ciede2000_xyz(full, back, white) > IRID_BENCH_OBJECT_DE;
            if (ok[p]) {
                wsum += irid_ciede2000_xyz(a, b, white);
                wn++;
            }
        }
        halves_sum += wsum;
        nobj += wn;
        printf("scene=%s size=%dx%d variant=window index=%d x0=%d y0=%d window=%d object_pixels=%ld "
               "ref_halves_ciede2000=%.3f\n",
               path, w, h, k, wx[k], wy[k], win, wn, wn ? wsum / wn : 0.0);
        fflush(stdout);
    }
    if (nobj == 0) {
        irid_fail(&err, "the windows hold no object pixels by the reference");
        goto fail;
    }
    double halves = halves_sum / nobj;
    printf("scene=%s size=%dx%d variant=reference spp=%d windows=%d window=%d seconds=%.3f "
           "window_object_pixels=%ld ref_halves_ciede2000=%.3f ref_half_residual=%.3f ref_residual=%.3f\n",
           path, w, h, ref_spp, nwin, win, ref_s, nobj, halves, halves / sqrt(2.0), halves / 2);
    fflush(stdout);

    /* 4. the full frames (--reference-only: none; the reference's halves
     * alone then measure the noise of ref_spp / 2 samples, cheaply) */
    if (ref_only)
        nspp = 0;
    for (int cf = 0; cf < (nspp ? nsamp : 0); cf++) {
    frame_sampling = &samplings[cf];
    /* this configuration's programs, built before anything is timed */
    if (render(&cl, path, w, h, 1, 0, MARCHED, &r0, half, &st, &err) != 0 ||
        render(&cl, path, w, h, 1, 0, EXACT, &r0, half, &st, &err) != 0)
        goto fail;
    for (int s = 0; s < nspp; s++)
        for (int kind = MARCHED; kind <= (cf == 0 ? EXACT : MARCHED); kind++) {
            double load = irid_bench_load(), c0 = irid_bench_cpu_s();
            if (render(&cl, path, w, h, spps[s], 0, kind, NULL, frame, &st, &err) != 0)
                goto fail;
            double cpu = irid_bench_cpu_s() - c0, sum = 0;
            for (int k = 0; k < nwin; k++)
                for (size_t p = 0; p < wpix; p++)
                    if (wobj[wpix * k + p]) {
                        size_t i = (size_t)(wy[k] + (int)(p / win)) * w + wx[k] + (int)(p % win);
                        double a[3], b[3];
                        mean_xyz(frame + 4 * i, a);
                        mean_xyz(ref + 4 * wpix * k + 4 * p, b);
                        sum += irid_ciede2000_xyz(a, b, white);
                    }
            double ns = (double)n * spps[s], de = sum / nobj;
            (kind == MARCHED ? marched_s : exact_s)[s] = st.seconds;
            if (kind == MARCHED)
                marched_de[s] = de;
            double taken = st.samples > 0 ? (double)st.samples : ns; /* pixel-samples rendered */
            printf("scene=%s size=%dx%d variant=%s sampler=%s spp=%d mean_spp=%.2f seconds=%.3f "
                   "cpu_seconds=%.3f load=%.2f "
                   "seconds_per_mpix_spp=%.4g mean_ciede2000_windows=%.3f window_object_pixels=%ld "
                   "error_of=%s steps_per_sample=%.3g queries_per_sample=%.3g clipped_share=%.3f "
                   "exhausted=%lld\n",
                   path, w, h, kind_name[kind], samplings[cf].name, spps[s], taken / (double)n, st.seconds,
                   cpu, load, st.seconds / (taken / 1e6), de, nobj,
                   kind == MARCHED ? "this_surface" : "another_surface", st.march_steps / taken,
                   st.march_queries / taken,
                   st.march_queries ? (double)st.march_clipped / st.march_queries : 0.0, st.march_exhausted);
            fflush(stdout);
        }
    /* 5. the summary of this configuration */
    int best = -1;
    for (int s = 0; s < nspp; s++)
        if (marched_de[s] <= GOAL_DE && (best < 0 || spps[s] < spps[best]))
            best = s;
    char goal[64] = "goal_spp=none goal_seconds=none";
    if (best >= 0)
        snprintf(goal, sizeof goal, "goal_spp=%d goal_seconds=%.3f", spps[best], marched_s[best]);
    printf("scene=%s size=%dx%d summary sampler=%s goal_ciede2000=%.1f %s ref_residual=%.3f", path, w, h,
           samplings[cf].name, GOAL_DE, goal, halves / 2);
    for (int s = 0; s < nspp && cf == 0; s++) /* the exact rows are the first configuration's */
        printf(" ratio_spp%d=%.3g", spps[s], exact_s[s] > 0 ? marched_s[s] / exact_s[s] : 0.0);
    printf("\n");
    }
    frame_sampling = NULL;

    status = 0;
fail:
    if (status)
        fprintf(stderr, "irid-bench converge: %s\n", err.msg);
    free(frame);
    free(bg);
    free(ref);
    free(half);
    free(mask);
    free(wobj);
    free(wx);
    free(wy);
    irid_cl_close(&cl);
    return status;
}
