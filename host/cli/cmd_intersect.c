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
    irid_cli_csv_usage(f,
                       "usage: irid intersect PATCHES RAYS.csv [--reference] [--brute] [--tmin T] [--output FILE]\n"
                       "  PATCHES      a .bpt or .json patch file, or synth:NAME\n"
                       "  RAYS.csv     lines ox,oy,oz,dx,dy,dz (a header line is allowed)\n",
                       "  --tmin T     report hits with t > T only (default 0; a small T skips a\n"
                       "               hit at the ray's own origin)\n");
}

int irid_cmd_intersect(const irid_cli *cli, int argc, char **argv)
{
    irid_cli_csv_job j;
    int rc = irid_cli_csv_start(&j, "intersect", cli, argc, argv, 1, usage, 6, "t,patch,u,v\n",
                                IRID_RAY_OUT_FLOATS, IRID_RAY_OUT_INTS);
    if (rc >= 0)
        return rc;
    const double *r = j.rows, tmin = j.args.tmin;
    const int n = j.n;
    for (int k = 0; k < n; k++)
        if (r[6 * k + 3] == 0 && r[6 * k + 4] == 0 && r[6 * k + 5] == 0)
            fprintf(stderr, "irid intersect: %s: ray %d has a zero direction (reported as a miss)\n", j.args.paths[1],
                    k + 1);
    if (j.args.reference) {
        for (int k = 0; k < n; k++) {
            irid_ref_hit h;
            irid_ref_intersect(&j.m, r + 6 * k, r + 6 * k + 3, tmin, &h);
            if (h.patch < 0)
                irid_sb_puts(&j.sb, "-1,-1,-1,-1\n");
            else
                irid_sb_printf(&j.sb, "%.9g,%d,%.9g,%.9g\n", h.t, h.patch, h.u, h.v);
        }
        return irid_cli_csv_finish(&j, 1);
    }
    irid_err err;
    if (irid_bz_device_intersect(&j.scene.dev, j.in, n, (float)tmin, j.outf, j.outi, NULL, &err) != 0) {
        fprintf(stderr, "irid intersect: %s\n", err.msg);
        return irid_cli_csv_finish(&j, 0);
    }
    for (int k = 0; k < n; k++) {
        int p = j.outi[IRID_RAY_OUT_INTS * k];
        const float *f = j.outf + IRID_RAY_OUT_FLOATS * k;
        if (p < 0) {
            irid_sb_puts(&j.sb, "-1,-1,-1,-1\n");
            continue;
        }
        const double *o = r + 6 * k, *d = r + 6 * k + 3;
        double s[3];
        irid_ref_eval(&j.m, p, f[1], f[2], s, NULL, NULL);
        double t = ((s[0] - o[0]) * d[0] + (s[1] - o[1]) * d[1] + (s[2] - o[2]) * d[2]) /
                   (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        irid_sb_printf(&j.sb, "%.9g,%d,%.9g,%.9g\n", t, p, (double)f[1], (double)f[2]);
    }
    return irid_cli_csv_finish(&j, 1);
}
