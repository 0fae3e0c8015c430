/* irid: cmd_distance.c -- `irid distance PATCHES POINTS.csv [--reference]`:
 * the unsigned distance from every point to the patch set, as CSV
 * "x,y,z,distance,patch,u,v" (patch 0-based).
 *
 * The default is the OpenCL kernel in float (Bezier clipping through the
 * BVH).  The kernel returns the closest point S(u, v); the printed
 * distance is |Q - S| formed in double from that float point and the query
 * as read, because a float distance far from the model cannot carry the
 * required absolute accuracy (the float spacing at 1000 is 6e-5) while the
 * closest point can.  --reference is the host double implementation
 * (dense sampling and Newton polishing, host/bezier_ref.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "geom/bezier_device.h"
#include "geom/bezier_ref.h"
#include "cli.h"
#include "cli_output.h"
#include "kernels/patch_layout.h"
#include "geom/patches.h"
#include "base/strbuf.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: irid distance PATCHES POINTS.csv [--reference] [--brute] [--output FILE]\n"
               "  PATCHES      a .bpt or .json patch file, or synth:NAME\n"
               "  POINTS.csv   lines x,y,z (a header line is allowed)\n"
               "  --reference  host double reference instead of the float kernel\n"
               "  --brute      test every patch instead of traversing the BVH\n"
               "  --output F   write the CSV to F (atomically) instead of stdout\n");
}

int irid_cmd_distance(const irid_cli *cli, int argc, char **argv)
{
    const char *paths[2] = {NULL, NULL}, *output = NULL;
    int npaths = 0, reference = 0;
    irid_bz_options opt = irid_bz_options_default();
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--reference") == 0) {
            reference = 1;
        } else if (strcmp(argv[i], "--brute") == 0) {
            opt.brute = 1;
        } else if (strcmp(argv[i], "--output") == 0 && i + 1 < argc) {
            output = argv[++i];
        } else if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (argv[i][0] == '-' && argv[i][1] == '-') {
            fprintf(stderr, "irid distance: unknown option '%s'\n", argv[i]);
            usage(stderr);
            return 2;
        } else if (npaths < 2) {
            paths[npaths++] = argv[i];
        } else {
            usage(stderr);
            return 2;
        }
    }
    if (npaths != 2) {
        usage(stderr);
        return 2;
    }
    irid_err err;
    irid_patch_model m;
    if (irid_patches_load(paths[0], &m, &err) != 0) {
        fprintf(stderr, "irid distance: %s\n", err.msg);
        return 1;
    }
    double *q = NULL;
    int n = 0, status = 1;
    float *pts = NULL, *outf = NULL;
    int *outi = NULL;
    irid_bz_scene scene;
    int have_scene = 0;
    irid_cl cl;
    int have_cl = 0;
    irid_strbuf sb;
    irid_sb_init(&sb);
    if (irid_read_csv_rows(paths[1], 3, &q, &n, &err) != 0) {
        fprintf(stderr, "irid distance: %s\n", err.msg);
        goto done;
    }
    irid_sb_puts(&sb, "x,y,z,distance,patch,u,v\n");
    if (reference) {
        for (int k = 0; k < n; k++) {
            irid_ref_dist r;
            irid_ref_distance(&m, q + 3 * k, &r);
            irid_sb_printf(&sb, "%.9g,%.9g,%.9g,%.9g,%d,%.9g,%.9g\n", q[3 * k], q[3 * k + 1], q[3 * k + 2],
                           r.dist, r.patch, r.u, r.v);
        }
    } else {
        if (irid_cl_open(&cl, cli->device, &err) != 0) {
            fprintf(stderr, "irid distance: %s\n", err.msg);
            goto done;
        }
        have_cl = 1;
        cl.verbose = cli->verbose;
        if (irid_bz_scene_open(&cl, &m, &opt, &scene, &err) != 0) {
            fprintf(stderr, "irid distance: %s: %s\n", paths[0], err.msg);
            goto done;
        }
        have_scene = 1;
        pts = malloc(sizeof(float) * 3 * (size_t)(n ? n : 1));
        outf = malloc(sizeof(float) * IRID_DIST_OUT_FLOATS * (size_t)(n ? n : 1));
        outi = malloc(sizeof(int) * IRID_DIST_OUT_INTS * (size_t)(n ? n : 1));
        if (!pts || !outf || !outi) {
            fprintf(stderr, "irid distance: out of memory for %d points\n", n);
            goto done;
        }
        for (int k = 0; k < 3 * n; k++)
            pts[k] = (float)q[k];
        if (irid_bz_device_distance(&scene.dev, pts, n, outf, outi, NULL, &err) != 0) {
            fprintf(stderr, "irid distance: %s\n", err.msg);
            goto done;
        }
        for (int k = 0; k < n; k++) {
            const float *f = outf + IRID_DIST_OUT_FLOATS * k;
            double dx = (double)f[3] - q[3 * k], dy = (double)f[4] - q[3 * k + 1],
                   dz = (double)f[5] - q[3 * k + 2];
            irid_sb_printf(&sb, "%.9g,%.9g,%.9g,%.9g,%d,%.9g,%.9g\n", q[3 * k], q[3 * k + 1], q[3 * k + 2],
                           sqrt(dx * dx + dy * dy + dz * dz), outi[IRID_DIST_OUT_INTS * k], (double)f[1],
                           (double)f[2]);
        }
    }
    if (irid_cli_write_output("distance", &sb, output) != 0)
        goto done;
    status = 0;
done:
    if (have_scene)
        irid_bz_scene_close(&scene);
    if (have_cl)
        irid_cl_close(&cl);
    irid_sb_free(&sb);
    free(pts);
    free(outf);
    free(outi);
    free(q);
    irid_patches_free(&m);
    return status;
}
