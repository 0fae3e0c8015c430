/* irid: bench_compare.c -- `irid-bench compare [--scene SCENE.json] REF.exr
 * IMAGE.exr...`: the error of renders against a reference, as the figures of
 * docs/renderer.md and the gallery's check (tools/gallery.sh) are measured.
 * Every file is an `irid render --piece` EXR (sums of X, Y, Z and the sample
 * count per pixel) of the same crop; each pixel's XYZ is its mean, negatives
 * clamped at 0.  One line per image: the mean CIEDE2000 over all pixels
 * against the reference, and both frames' mean Y.  With --scene, also the
 * mean over the objects' own pixels: those where the reference differs from
 * the scene's background (its objects' patches emptied, 1 sample, the
 * reference's size and crop) by more than CIEDE2000 0.5, as bench_converge.c
 * masks them, so that a flat background does not dilute the mean. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "bench_common.h"
#include "cl/cl_runtime.h"
#include "colour/spectrum.h"
#include "render/merge.h"
#include "render/render.h"
#include "render/render_scene.h"
#include "scene/scene.h"

/* The background of the scene at path (every object's patches emptied, 1
 * sample) over the reference's crop: 4 floats per pixel into accum. */
static int background(const irid_bench_opts *o, const char *path, const irid_piece_info *ri, float *accum,
                      irid_err *err)
{
    irid_scene sc;
    if (irid_scene_load(path, &sc, err) != 0)
        return -1;
    sc.camera.width = ri->width;
    sc.camera.height = ri->height;
    sc.render.spp = 1;
    sc.render.adaptive_error = 0;
    irid_render_job job;
    int rc = irid_render_job_from_scene(&sc, &job, err);
    irid_cl cl;
    int opened = 0;
    if (rc == 0) {
        for (int k = 0; k < job.nobjects; k++)
            job.objects[k].patches.count = 0;
        rc = irid_cl_open(&cl, o->device, err);
        opened = rc == 0;
    }
    if (rc == 0) {
        irid_render_region r = ri->region;
        r.sample0 = 0;
        r.sample1 = 1;
        irid_render_stats st;
        rc = irid_render_run_region(&cl, 1, &job, &r, accum, &st, NULL, err);
    }
    if (opened)
        irid_cl_close(&cl);
    irid_render_job_free(&job);
    irid_scene_free(&sc);
    return rc;
}

static void pixel_xyz(const float *a, double xyz[3])
{
    for (int c = 0; c < 3; c++)
        xyz[c] = a[3] > 0 && a[c] > 0 ? (double)a[c] / a[3] : 0.0;
}

int irid_bench_compare(const irid_bench_opts *o, int argc, char **argv)
{
    const char *scene = NULL;
    if (argc >= 3 && strcmp(argv[1], "--scene") == 0) {
        scene = argv[2];
        argv += 2;
        argc -= 2;
    }
    if (argc < 3) {
        fprintf(stderr, "usage: irid-bench compare [--scene SCENE.json] REF.exr IMAGE.exr [IMAGE.exr...]\n");
        return 2;
    }
    irid_err err;
    irid_piece_info ri;
    float *ref = NULL;
    if (irid_piece_read(argv[1], &ri, &ref, &err) != 0) {
        fprintf(stderr, "irid-bench compare: %s\n", err.msg);
        return 1;
    }
    const long w = ri.region.x1 - ri.region.x0, h = ri.region.y1 - ri.region.y0, n = w * h;
    double white[3];
    irid_d65_white_xyz(white);
    unsigned char *mask = NULL;
    long nmask = 0;
    if (scene) {
        float *bg = malloc(sizeof(float) * 4 * (size_t)n);
        mask = malloc((size_t)n);
        if (!bg || !mask || background(o, scene, &ri, bg, &err) != 0) {
            fprintf(stderr, "irid-bench compare: %s: %s\n", scene, bg && mask ? err.msg : "out of memory");
            free(bg);
            free(mask);
            free(ref);
            return 1;
        }
        nmask = irid_bench_object_mask(ref, bg, n, mask);
        free(bg);
    }
    int status = 0;
    for (int k = 2; k < argc; k++) {
        irid_piece_info ii;
        float *img = NULL;
        if (irid_piece_read(argv[k], &ii, &img, &err) != 0) {
            fprintf(stderr, "irid-bench compare: %s\n", err.msg);
            status = 1;
            continue;
        }
        if (ii.region.x1 - ii.region.x0 != w || ii.region.y1 - ii.region.y0 != h) {
            fprintf(stderr, "irid-bench compare: %s: %ldx%ld pixels, the reference %s has %ldx%ld\n", argv[k],
                    (long)(ii.region.x1 - ii.region.x0), (long)(ii.region.y1 - ii.region.y0), argv[1], w, h);
            free(img);
            status = 1;
            continue;
        }
        double de = 0, de_obj = 0, yi = 0, yr = 0;
        for (long i = 0; i < n; i++) {
            double a[3], b[3];
            pixel_xyz(img + 4 * i, a);
            pixel_xyz(ref + 4 * i, b);
            double e = irid_ciede2000_xyz(a, b, white);
            de += e;
            if (mask && mask[i])
                de_obj += e;
            yi += a[1];
            yr += b[1];
        }
        printf("compare image=%s ref=%s pixels=%ld mean_ciede2000=%.4f mean_y=%.5f ref_mean_y=%.5f", argv[k],
               argv[1], n, de / n, yi / n, yr / n);
        if (mask)
            printf(" object_pixels=%ld mean_ciede2000_object=%.4f", nmask, nmask ? de_obj / nmask : 0.0);
        printf("\n");
        free(img);
    }
    free(mask);
    free(ref);
    return status;
}
