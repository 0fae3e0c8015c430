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
    irid_cli_csv_usage(f,
                       "usage: irid distance PATCHES POINTS.csv [--reference] [--brute] [--output FILE]\n"
                       "  PATCHES      a .bpt or .json patch file, or synth:NAME\n"
                       "  POINTS.csv   lines x,y,z (a header line is allowed)\n",
                       "");
}

int irid_cmd_distance(const irid_cli *cli, int argc, char **argv)
{
    irid_cli_csv_job j;
    int rc = irid_cli_csv_start(&j, "distance", cli, argc, argv, 0, usage, 3, "x,y,z,distance,patch,u,v\n",
                                IRID_DIST_OUT_FLOATS, IRID_DIST_OUT_INTS);
    if (rc >= 0)
        return rc;
    const double *q = j.rows;
    const int n = j.n;
    if (j.args.reference) {
        for (int k = 0; k < n; k++) {
            irid_ref_dist r;
            irid_ref_distance(&j.m, q + 3 * k, &r);
            irid_sb_printf(&j.sb, "%.9g,%.9g,%.9g,%.9g,%d,%.9g,%.9g\n", q[3 * k], q[3 * k + 1], q[3 * k + 2],
                           r.dist, r.patch, r.u, r.v);
        }
        return irid_cli_csv_finish(&j, 1);
    }
    irid_err err;
    if (irid_bz_device_distance(&j.scene.dev, j.in, n, j.outf, j.outi, NULL, &err) != 0) {
        fprintf(stderr, "irid distance: %s\n", err.msg);
        return irid_cli_csv_finish(&j, 0);
    }
    for (int k = 0; k < n; k++) {
        const float *f = j.outf + IRID_DIST_OUT_FLOATS * k;
        double dx = (double)f[3] - q[3 * k], dy = (double)f[4] - q[3 * k + 1], dz = (double)f[5] - q[3 * k + 2];
        irid_sb_printf(&j.sb, "%.9g,%.9g,%.9g,%.9g,%d,%.9g,%.9g\n", q[3 * k], q[3 * k + 1], q[3 * k + 2],
                       sqrt(dx * dx + dy * dy + dz * dz), j.outi[IRID_DIST_OUT_INTS * k], (double)f[1],
                       (double)f[2]);
    }
    return irid_cli_csv_finish(&j, 1);
}
