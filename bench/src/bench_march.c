/* irid: bench_march.c -- `irid-bench march SCENE.json`: the cost of the
 * paper's ray-marched hypertexture against the surface it displaces, lever
 * by lever, with the error each setting leaves.
 *
 * The scene must march at least one object, or --force-march turns every
 * object into a hypertexture with H = D around its patches (softness 0.01,
 * threshold 0.999: the surface at a tiny offset), as `irid-bench render`'s
 * intersect=marched does.  Rows (key=value lines):
 *   variant=exact        the same scene with every hypertexture removed: the
 *                        patches intersected exactly (the cost to beat);
 *   variant=clip         the march as it was before the levers: patches not
 *                        split, Bezier clipping at every distance query,
 *                        normals by central differences (6 queries);
 *   variant=split        + long patches split into pieces with tight boxes;
 *   variant=split+seeded + distance queries seeded by the previous step;
 *   variant=default      + the chain-rule normal (no extra query): the
 *                        scene's own settings, as `irid render` uses them;
 * at the samples per pixel given by --spps (default 4,16,64): every setting at
 * the first, exact and default at the others (the levers' rows are slow), timed on
 * the second of two runs (program builds not counted).  The error is the
 * mean CIEDE2000 against a reference of --ref-spp samples (the default
 * settings, another seed), over the object's own pixels: those where the
 * reference differs from the scene rendered without its objects by more than
 * 0.5 (the background is noise-free and would dilute the mean).  Each row
 * also gives the march's counts per sample (steps, distance queries, share
 * answered by clipping) and the ray segments that ran out of steps.
 * Time scales with pixels at a given spp (the kernel's work is per sample),
 * so a row at W x H predicts a larger image's time: the row prints
 * seconds_per_mpix_spp to make that explicit. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "colour/spectrum.h"
#include "render/render_scene.h"

typedef struct mvariant {
    const char *name;
    int exact, split, dist, normal; /* split: 1 scene's, 0 off; dist/normal: -1 scene's */
} mvariant;

typedef struct mresult {
    double seconds;
    irid_render_stats st;
} mresult;

static int force_march;

static int run(irid_cl *cl, const char *path, int w, int h, int spp, unsigned seed_xor, int no_objects,
               const mvariant *v, float *xyz, mresult *res, irid_err *err)
{
    irid_scene sc;
    if (irid_scene_load(path, &sc, err) != 0)
        return -1;
    if (force_march)
        for (int o = 0; o < sc.nobjects; o++)
            if (!sc.objects[o].hypertexture.enabled) {
                sc.objects[o].hypertexture.enabled = 1;
                sc.objects[o].hypertexture.softness = 0.01;
                sc.objects[o].hypertexture.threshold = 0.999;
                sc.objects[o].hypertexture.density = IRID_DENSITY_QUADRATIC;
            }
    sc.camera.width = w;
    sc.camera.height = h;
    sc.render.spp = spp;
    sc.render.seed ^= seed_xor;
    if (v) {
        if (v->dist >= 0)
            sc.render.march_distance = (irid_march_distance)v->dist;
        if (v->normal >= 0)
            sc.render.normal = (irid_normal_mode)v->normal;
        if (!v->split)
            sc.render.march_split = 0;
        if (v->exact)
            for (int o = 0; o < sc.nobjects; o++)
                sc.objects[o].hypertexture.enabled = 0;
    }
    irid_render_job job;
    int rc = irid_render_job_from_scene(&sc, &job, err);
    if (rc == 0 && no_objects) /* the background alone: every object's patches emptied */
        for (int o = 0; o < job.nobjects; o++)
            job.objects[o].patches.count = 0;
    if (rc == 0)
        rc = irid_render_run(cl, &job, xyz, &res->st, err);
    res->seconds = res->st.seconds;
    irid_render_job_free(&job);
    irid_scene_free(&sc);
    return rc;
}

int irid_bench_march(const irid_bench_opts *cli, int argc, char **argv)
{
    const char *path = NULL, *spp_list = "4,16,64";
    int w = 80, h = 60, ref_spp = 256;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--width") == 0 && i + 1 < argc)
            w = atoi(argv[++i]);
        else if (strcmp(argv[i], "--height") == 0 && i + 1 < argc)
            h = atoi(argv[++i]);
        else if (strcmp(argv[i], "--ref-spp") == 0 && i + 1 < argc)
            ref_spp = atoi(argv[++i]);
        else if (strcmp(argv[i], "--force-march") == 0)
            force_march = 1;
        else if (strcmp(argv[i], "--spps") == 0 && i + 1 < argc)
            spp_list = argv[++i];
        else if (argv[i][0] != '-' && !path)
            path = argv[i];
        else
            path = NULL, i = argc;
    }
    int spps[16], nspp = 0;
    for (const char *p = spp_list; *p && nspp < 16;) {
        char *end;
        long v = strtol(p, &end, 10);
        if (end == p || v < 1 || v > 1 << 20) {
            nspp = 0;
            break;
        }
        spps[nspp++] = (int)v;
        p = *end == ',' ? end + 1 : end;
        if (*end && *end != ',') {
            nspp = 0;
            break;
        }
    }
    if (!path || w < 1 || h < 1 || ref_spp < 1 || nspp == 0) {
        fprintf(stderr, "usage: irid-bench march SCENE.json [--width W] [--height H] [--ref-spp N] "
                        "[--spps A,B,...] [--force-march]\n");
        return 2;
    }
    irid_err err;
    irid_cl cl;
    if (irid_cl_open(&cl, cli->device, &err) != 0) {
        fprintf(stderr, "irid-bench march: %s\n", err.msg);
        return 1;
    }
    static const mvariant vs[] = {
        {"exact", 1, 1, -1, -1},
        {"clip", 0, 0, IRID_MARCH_DIST_CLIP, IRID_NORMAL_CENTRAL},
        {"split", 0, 1, IRID_MARCH_DIST_CLIP, IRID_NORMAL_CENTRAL},
        {"split+seeded", 0, 1, IRID_MARCH_DIST_SEEDED, IRID_NORMAL_CENTRAL},
        {"default", 0, 1, -1, -1},
    };
    const int nv = (int)(sizeof vs / sizeof vs[0]);
    size_t n = (size_t)w * h;
    float *ref = malloc(sizeof(float) * 3 * n), *bg = malloc(sizeof(float) * 3 * n),
          *img = malloc(sizeof(float) * 3 * n);
    unsigned char *mask = malloc(n);
    int status = 1;
    mresult r;
    double white[3];
    irid_d65_white_xyz(white);
    if (!ref || !bg || !img || !mask) {
        irid_fail(&err, "out of memory");
        goto fail;
    }
    if (run(&cl, path, w, h, ref_spp, 0x5EED5EEDu, 0, &vs[nv - 1], ref, &r, &err) != 0)
        goto fail;
    printf("scene=%s size=%dx%d variant=reference spp=%d seconds=%.3f\n", path, w, h, ref_spp, r.seconds);
    fflush(stdout);
    if (run(&cl, path, w, h, 1, 0, 1, &vs[0], bg, &r, &err) != 0)
        goto fail;
    int nobj = 0;
    for (size_t i = 0; i < n; i++) {
        double a[3] = {ref[3 * i], ref[3 * i + 1], ref[3 * i + 2]}, b[3] = {bg[3 * i], bg[3 * i + 1], bg[3 * i + 2]};
        mask[i] = irid_ciede2000_xyz(a, b, white) > 0.5;
        nobj += mask[i];
    }
    for (int s = 0; s < nspp; s++)
        for (int k = 0; k < nv; k++) {
            if (s > 0 && vs[k].exact == 0 && strcmp(vs[k].name, "default") != 0)
                continue; /* the levers one by one at the first spp only (the slow ones) */
            if (run(&cl, path, w, h, spps[s], 0, 0, &vs[k], img, &r, &err) != 0 ||
                run(&cl, path, w, h, spps[s], 0, 0, &vs[k], img, &r, &err) != 0)
                goto fail;
            double sum = 0;
            for (size_t i = 0; i < n; i++)
                if (mask[i]) {
                    double a[3] = {img[3 * i], img[3 * i + 1], img[3 * i + 2]};
                    double b[3] = {ref[3 * i], ref[3 * i + 1], ref[3 * i + 2]};
                    sum += irid_ciede2000_xyz(a, b, white);
                }
            double ns = (double)n * spps[s];
            printf("scene=%s size=%dx%d variant=%s spp=%d seconds=%.3f seconds_per_mpix_spp=%.4g "
                   "object_pixels=%d mean_ciede2000_object=%.3f steps_per_sample=%.3g "
                   "queries_per_sample=%.3g clipped_share=%.3f exhausted=%lld\n",
                   path, w, h, vs[k].name, spps[s], r.seconds, r.seconds / (ns / 1e6), nobj,
                   nobj ? sum / nobj : 0.0, r.st.march_steps / ns, r.st.march_queries / ns,
                   r.st.march_queries ? (double)r.st.march_clipped / r.st.march_queries : 0.0,
                   r.st.march_exhausted);
            fflush(stdout);
        }
    status = 0;
fail:
    if (status)
        fprintf(stderr, "irid-bench march: %s\n", err.msg);
    free(ref);
    free(bg);
    free(img);
    free(mask);
    irid_cl_close(&cl);
    return status;
}
