/* irid: cmd_intersect.c -- `irid intersect PATCHES RAYS.csv`: the nearest
 * hit with t > tmin of every ray o + t d, as CSV "t,patch,u,v"; a miss is
 * "-1,-1,-1,-1".
 *
 * The default is the OpenCL kernel in float (Bezier clipping through the
 * BVH).  It returns the patch and (u, v); the printed t is the projection
 * of S(u, v), evaluated in double, on the ray, so that t keeps its
 * absolute accuracy for origins far from the model, where a float t would
 * not.  --reference is the host double implementation (host/bezier_ref.h). */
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
    fprintf(f, "usage: irid intersect PATCHES RAYS.csv [--reference] [--brute] [--tmin T] [--output FILE]\n"
               "  PATCHES      a .bpt or .json patch file, or synth:NAME\n"
               "  RAYS.csv     lines ox,oy,oz,dx,dy,dz (a header line is allowed)\n"
               "  --reference  host double reference instead of the float kernel\n"
               "  --brute      test every patch instead of traversing the BVH\n"
               "  --tmin T     report hits with t > T only (default 0; a small T skips a\n"
               "               hit at the ray's own origin)\n"
               "  --output F   write the CSV to F (atomically) instead of stdout\n");
}

int irid_cmd_intersect(const irid_cli *cli, int argc, char **argv)
{
    const char *paths[2] = {NULL, NULL}, *output = NULL;
    int npaths = 0, reference = 0;
    double tmin = 0.0;
    irid_bz_options opt = irid_bz_options_default();
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--reference") == 0) {
            reference = 1;
        } else if (strcmp(argv[i], "--brute") == 0) {
            opt.brute = 1;
        } else if (strcmp(argv[i], "--tmin") == 0 && i + 1 < argc) {
            char *end;
            tmin = strtod(argv[++i], &end);
            if (*end || !(tmin >= 0) || tmin > 1e30) {
                fprintf(stderr, "irid intersect: --tmin '%s' is not a number >= 0\n", argv[i]);
                return 2;
            }
        } else if (strcmp(argv[i], "--output") == 0 && i + 1 < argc) {
            output = argv[++i];
        } else if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (argv[i][0] == '-' && argv[i][1] == '-') {
            fprintf(stderr, "irid intersect: unknown option '%s'\n", argv[i]);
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
        fprintf(stderr, "irid intersect: %s\n", err.msg);
        return 1;
    }
    double *r = NULL;
    int n = 0, status = 1;
    float *rays = NULL, *outf = NULL;
    int *outi = NULL;
    irid_bz_scene scene;
    int have_scene = 0;
    irid_cl cl;
    int have_cl = 0;
    irid_strbuf sb;
    irid_sb_init(&sb);
    if (irid_read_csv_rows(paths[1], 6, &r, &n, &err) != 0) {
        fprintf(stderr, "irid intersect: %s\n", err.msg);
        goto done;
    }
    for (int k = 0; k < n; k++)
        if (r[6 * k + 3] == 0 && r[6 * k + 4] == 0 && r[6 * k + 5] == 0)
            fprintf(stderr, "irid intersect: %s: ray %d has a zero direction (reported as a miss)\n", paths[1],
                    k + 1);
    irid_sb_puts(&sb, "t,patch,u,v\n");
    if (reference) {
        for (int k = 0; k < n; k++) {
            irid_ref_hit h;
            irid_ref_intersect(&m, r + 6 * k, r + 6 * k + 3, tmin, &h);
            if (h.patch < 0)
                irid_sb_puts(&sb, "-1,-1,-1,-1\n");
            else
                irid_sb_printf(&sb, "%.9g,%d,%.9g,%.9g\n", h.t, h.patch, h.u, h.v);
        }
    } else {
        if (irid_cl_open(&cl, cli->device, &err) != 0) {
            fprintf(stderr, "irid intersect: %s\n", err.msg);
            goto done;
        }
        have_cl = 1;
        cl.verbose = cli->verbose;
        if (irid_bz_scene_open(&cl, &m, &opt, &scene, &err) != 0) {
            fprintf(stderr, "irid intersect: %s: %s\n", paths[0], err.msg);
            goto done;
        }
        have_scene = 1;
        rays = malloc(sizeof(float) * 6 * (size_t)(n ? n : 1));
        outf = malloc(sizeof(float) * IRID_RAY_OUT_FLOATS * (size_t)(n ? n : 1));
        outi = malloc(sizeof(int) * IRID_RAY_OUT_INTS * (size_t)(n ? n : 1));
        if (!rays || !outf || !outi) {
            fprintf(stderr, "irid intersect: out of memory for %d rays\n", n);
            goto done;
        }
        for (int k = 0; k < 6 * n; k++)
            rays[k] = (float)r[k];
        if (irid_bz_device_intersect(&scene.dev, rays, n, (float)tmin, outf, outi, NULL, &err) != 0) {
            fprintf(stderr, "irid intersect: %s\n", err.msg);
            goto done;
        }
        for (int k = 0; k < n; k++) {
            int p = outi[IRID_RAY_OUT_INTS * k];
            const float *f = outf + IRID_RAY_OUT_FLOATS * k;
            if (p < 0) {
                irid_sb_puts(&sb, "-1,-1,-1,-1\n");
                continue;
            }
            const double *o = r + 6 * k, *d = r + 6 * k + 3;
            double s[3];
            irid_ref_eval(&m, p, f[1], f[2], s, NULL, NULL);
            double t = ((s[0] - o[0]) * d[0] + (s[1] - o[1]) * d[1] + (s[2] - o[2]) * d[2]) /
                       (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            irid_sb_printf(&sb, "%.9g,%d,%.9g,%.9g\n", t, p, (double)f[1], (double)f[2]);
        }
    }
    if (irid_cli_write_output("intersect", &sb, output) != 0)
        goto done;
    status = 0;
done:
    if (have_scene)
        irid_bz_scene_close(&scene);
    if (have_cl)
        irid_cl_close(&cl);
    irid_sb_free(&sb);
    free(rays);
    free(outf);
    free(outi);
    free(r);
    irid_patches_free(&m);
    return status;
}
