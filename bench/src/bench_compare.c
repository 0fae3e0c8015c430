/* irid: bench_compare.c -- `irid-bench compare REF.exr IMAGE.exr...`: the
 * error of renders against a reference, as the figures of docs/renderer.md
 * are measured.  Every file is an `irid render --piece` EXR (sums of X, Y, Z
 * and the sample count per pixel) of the same crop; each pixel's XYZ is its
 * mean, negatives clamped at 0.  One line per image: the mean CIEDE2000 over
 * all pixels against the reference, and both frames' mean Y. */
#include <stdio.h>
#include <stdlib.h>

#include "bench.h"
#include "colour/spectrum.h"
#include "render/merge.h"

static void pixel_xyz(const float *a, double xyz[3])
{
    for (int c = 0; c < 3; c++)
        xyz[c] = a[3] > 0 && a[c] > 0 ? (double)a[c] / a[3] : 0.0;
}

int irid_bench_compare(const irid_bench_opts *o, int argc, char **argv)
{
    (void)o;
    if (argc < 3) {
        fprintf(stderr, "usage: irid-bench compare REF.exr IMAGE.exr [IMAGE.exr...]\n");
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
        double de = 0, yi = 0, yr = 0;
        for (long i = 0; i < n; i++) {
            double a[3], b[3];
            pixel_xyz(img + 4 * i, a);
            pixel_xyz(ref + 4 * i, b);
            de += irid_ciede2000_xyz(a, b, white);
            yi += a[1];
            yr += b[1];
        }
        printf("compare image=%s ref=%s pixels=%ld mean_ciede2000=%.4f mean_y=%.5f ref_mean_y=%.5f\n", argv[k],
               argv[1], n, de / n, yi / n, yr / n);
        free(img);
    }
    free(ref);
    return status;
}
