/* irid: bench_render.c -- `irid-bench render SCENE.json`: render time
 * against error.  The scene is rendered once at a high sample count as the
 * reference, then at a set of settings; each line reports the time and the
 * mean CIEDE2000 over pixels against the reference:
 *   samples per pixel; wavelengths per sample (4 to 64); march step (fixed
 *   against Lipschitz), normal method (central against one-sided) and the
 *   march's distance queries (clipping from scratch, seeded, seeded and
 *   verified) where the scene marches; exact intersection against marching
 *   on unmodulated objects (each object turned into a hypertexture with
 *   H = D), with seeded and with clipped distances.  The reference's march
 *   distances are clipped from scratch at every step, and its samples are drawn
 *   with another seed, independent of the settings' samples.
 * Each setting is rendered twice and the second run timed, so program builds
 * are not counted.  --quick renders only the settings that need few kernel
 * programs (spp 1 and 4, 64 wavelengths, clipped march distances).  Lines are key=value pairs. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "render/render_scene.h"
#include "colour/spectrum.h"

typedef struct variant {
    char name[64];
    int spp, wavelengths;
    int march_mode; /* -1 scene's, else irid_march_mode */
    int normal;     /* -1 scene's, else irid_normal_mode */
    int force_march;
    int dist; /* -1 scene's, else irid_march_distance */
    int reference;
} variant;

static int run(irid_cl *cl, const char *path, int w, int h, const variant *v, float *xyz,
               double *seconds, irid_err *err)
{
    irid_scene sc;
    if (irid_scene_load(path, &sc, err) != 0)
        return -1;
    sc.camera.width = w;
    sc.camera.height = h;
    sc.render.spp = v->spp;
    if (v->reference) /* independent samples: the settings' first samples are not the reference's */
        sc.render.seed ^= 0x5EED5EEDu;
    sc.render.wavelengths = v->wavelengths;
    if (v->march_mode >= 0)
        sc.render.march_mode = (irid_march_mode)v->march_mode;
    if (v->normal >= 0)
        sc.render.normal = (irid_normal_mode)v->normal;
    if (v->dist >= 0)
        sc.render.march_distance = (irid_march_distance)v->dist;
    if (v->force_march)
        for (int o = 0; o < sc.nobjects; o++)
            if (!sc.objects[o].hypertexture.enabled) {
                /* the same surface as a hypertexture: H = D, surface at a tiny offset */
                sc.objects[o].hypertexture.enabled = 1;
                sc.objects[o].hypertexture.softness = 0.01;
                sc.objects[o].hypertexture.threshold = 0.999;
                sc.objects[o].hypertexture.density = IRID_DENSITY_QUADRATIC;
            }
    irid_render_job job;
    int rc = irid_render_job_from_scene(&sc, &job, err);
    irid_render_stats st;
    if (rc == 0)
        rc = irid_render_run(cl, &job, xyz, &st, err);
    *seconds = st.seconds;
    irid_render_job_free(&job);
    irid_scene_free(&sc);
    return rc;
}

static double mean_de(const float *a, const float *b, int n)
{
    double white[3], s = 0;
    irid_d65_white_xyz(white);
    for (int i = 0; i < n; i++) {
        double x[3] = {a[3 * i], a[3 * i + 1], a[3 * i + 2]};
        double y[3] = {b[3 * i], b[3 * i + 1], b[3 * i + 2]};
        s += irid_ciede2000_xyz(x, y, white);
    }
    return s / n;
}

int irid_bench_render(const irid_bench_opts *cli, int argc, char **argv)
{
    const char *path = NULL;
    int w = 96, h = 54, ref_spp = 64, quick = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--quick") == 0)
            quick = 1;
        else if (strcmp(argv[i], "--width") == 0 && i + 1 < argc)
            w = atoi(argv[++i]);
        else if (strcmp(argv[i], "--height") == 0 && i + 1 < argc)
            h = atoi(argv[++i]);
        else if (strcmp(argv[i], "--ref-spp") == 0 && i + 1 < argc)
            ref_spp = atoi(argv[++i]);
        else if (argv[i][0] != '-' && !path)
            path = argv[i];
        else {
            fprintf(stderr, "usage: irid-bench render SCENE.json [--width W] [--height H] "
                            "[--ref-spp N] [--quick]\n");
            return 2;
        }
    }
    if (!path || w < 1 || h < 1 || ref_spp < 1) {
        fprintf(stderr, "usage: irid-bench render SCENE.json [--width W] [--height H] [--ref-spp N] [--quick]\n");
        return 2;
    }
    irid_err err;
    irid_cl cl;
    if (irid_cl_open(&cl, cli->device, &err) != 0) {
        fprintf(stderr, "irid-bench render: %s\n", err.msg);
        return 1;
    }
    irid_scene probe;
    if (irid_scene_load(path, &probe, &err) != 0) {
        fprintf(stderr, "irid-bench render: %s\n", err.msg);
        irid_cl_close(&cl);
        return 1;
    }
    int marches = 0;
    for (int o = 0; o < probe.nobjects; o++)
        marches |= probe.objects[o].hypertexture.enabled;
    irid_scene_free(&probe);

    variant vs[32];
    int nv = 0;
    static const int spps[] = {1, 4, 16};
    for (int i = 0; i < 3; i++)
        vs[nv++] = (variant){"", spps[i], 32, -1, -1, 0, -1, 0},
        snprintf(vs[nv - 1].name, 64, "spp=%d", spps[i]);
    static const int wls[] = {4, 8, 16, 32, 64};
    for (int i = 0; i < 5; i++)
        vs[nv++] = (variant){"", 4, wls[i], -1, -1, 0, -1, 0},
        snprintf(vs[nv - 1].name, 64, "wavelengths=%d", wls[i]);
    if (quick) {
        /* few programs to compile: the settings that share the reference's or
         * the spp rows' kernel, and one of the march's distance methods */
        nv = 0;
        vs[nv++] = (variant){"spp=1", 1, 32, -1, -1, 0, -1, 0};
        vs[nv++] = (variant){"spp=4", 4, 32, -1, -1, 0, -1, 0};
        vs[nv++] = (variant){"wavelengths=64", 4, 64, -1, -1, 0, IRID_MARCH_DIST_CLIP, 0};
        if (marches)
            vs[nv++] = (variant){"distance=clip", 4, 32, -1, -1, 0, IRID_MARCH_DIST_CLIP, 0};
    } else if (marches) {
        vs[nv++] = (variant){"march=fixed", 4, 32, IRID_MARCH_FIXED, -1, 0, -1, 0};
        vs[nv++] = (variant){"march=lipschitz", 4, 32, IRID_MARCH_LIPSCHITZ, -1, 0, -1, 0};
        vs[nv++] = (variant){"normal=central", 4, 32, -1, IRID_NORMAL_CENTRAL, 0, -1, 0};
        vs[nv++] = (variant){"normal=one_sided", 4, 32, -1, IRID_NORMAL_ONE_SIDED, 0, -1, 0};
        vs[nv++] = (variant){"distance=clip", 4, 32, -1, -1, 0, IRID_MARCH_DIST_CLIP, 0};
        vs[nv++] = (variant){"distance=seeded", 4, 32, -1, -1, 0, IRID_MARCH_DIST_SEEDED, 0};
        vs[nv++] = (variant){"distance=verified", 4, 32, -1, -1, 0, IRID_MARCH_DIST_VERIFIED, 0};
    } else {
        vs[nv++] = (variant){"intersect=exact", 4, 32, -1, -1, 0, -1, 0};
        vs[nv++] = (variant){"intersect=marched", 4, 32, IRID_MARCH_LIPSCHITZ, -1, 1, -1, 0};
        vs[nv++] = (variant){"intersect=marched,distance=clip", 4, 32, IRID_MARCH_LIPSCHITZ, -1, 1,
                             IRID_MARCH_DIST_CLIP, 0};
    }
    size_t n = (size_t)w * h;
    float *ref = malloc(sizeof(float) * 3 * n), *img = malloc(sizeof(float) * 3 * n);
    /* the reference's march distances come from clipping at every step */
    variant rv = {"reference", ref_spp, 64, -1, -1, 0, IRID_MARCH_DIST_CLIP, 1};
    double secs;
    int status = 1;
    if (run(&cl, path, w, h, &rv, ref, &secs, &err) != 0 ||
        run(&cl, path, w, h, &rv, ref, &secs, &err) != 0)
        goto fail;
    printf("scene=%s size=%dx%d variant=reference spp=%d wavelengths=64 seconds=%.3f\n", path, w, h,
           ref_spp, secs);
    fflush(stdout);
    for (int i = 0; i < nv; i++) {
        /* once to compile (or load) this specialisation, once timed */
        if (run(&cl, path, w, h, &vs[i], img, &secs, &err) != 0 ||
            run(&cl, path, w, h, &vs[i], img, &secs, &err) != 0)
            goto fail;
        printf("scene=%s size=%dx%d variant=%s spp=%d wavelengths=%d seconds=%.3f "
               "mean_ciede2000=%.3f\n",
               path, w, h, vs[i].name, vs[i].spp, vs[i].wavelengths, secs, mean_de(img, ref, (int)n));
        fflush(stdout);
    }
    status = 0;
fail:
    if (status)
        fprintf(stderr, "irid-bench render: %s\n", err.msg);
    free(ref);
    free(img);
    irid_cl_close(&cl);
    return status;
}
