/* irid: patches.h -- Bezier patch models: the .bpt and JSON loaders, the
 * float device buffers (layout in kernels/patch_layout.h), synthetic test
 * models, and the CSV query files that `irid distance` and `irid intersect`
 * read. */
#ifndef IRID_PATCHES_H
#define IRID_PATCHES_H

#include <stddef.h>

#include "base/irid_error.h"

/* A patch set in double, as parsed.  Patch p has degree du x dv = deg[2p],
 * deg[2p+1] and (du+1)(dv+1) control points from pts + 3 * first[p], row by
 * row (for i in 0..du, for j in 0..dv). */
typedef struct irid_patch_model {
    int count;
    int *deg;
    int *first;
    double *pts;
    int npts;
    int cap_patches, cap_pts;
} irid_patch_model;

void irid_patches_init(irid_patch_model *m);
void irid_patches_free(irid_patch_model *m);

/* Append one patch (degrees 1..7, finite points). */
int irid_patches_add(irid_patch_model *m, int du, int dv, const double *pts, irid_err *err);

/* Load PATH: "*.bpt" (Utah teapot text), "*.json" (schema in patches.c) or
 * "synth:NAME" (irid_patches_synthetic).  Errors name file and line. */
int irid_patches_load(const char *path, irid_patch_model *m, irid_err *err);
int irid_patches_parse_bpt(const char *text, const char *name, irid_patch_model *m, irid_err *err);
int irid_patches_parse_json(const char *text, const char *name, irid_patch_model *m, irid_err *err);

/* Synthetic models, all in units of about one patch size:
 *   octant     bicubic approximation of a unit-sphere octant; the pole is a
 *              collapsed edge (v = 1)
 *   sphere     eight octants: a closed unit sphere, normals outward
 *   saddle     z = x^2 - y^2 on [-1, 1]^2, exact
 *   flat       a nearly flat patch (bumps of 1e-4)
 *   cone       a quarter cone whose apex is a collapsed edge (u = 0)
 *   bowl       a quarter paraboloid of revolution z = r^2, r in [0.2, 1.2]
 *   curved     a strongly curved U-shaped patch
 *   mixed      six patches of degrees 1x1 up to 7x7 (the general path)
 *   random:P[:SEED]  a P-patch smooth random height field, C0 across
 *              patches, on a grid of unit squares
 * Returns -1 with a message for an unknown name. */
int irid_patches_synthetic(const char *spec, irid_patch_model *m, irid_err *err);

/* Round every control point to float, so that a double reference sees
 * exactly the geometry the float kernels see. */
void irid_patches_round_to_float(irid_patch_model *m);

int irid_patches_max_degree(const irid_patch_model *m);
int irid_patches_all_bicubic(const irid_patch_model *m);
void irid_patches_bounds(const irid_patch_model *m, double lo[3], double hi[3]);
double irid_patches_diagonal(const irid_patch_model *m);

/* The device layout of kernels/patch_layout.h. */
typedef struct irid_patch_buffers {
    float *ctrl;  /* 3 * npts */
    int *table;   /* 4 * count */
    float *pbox;  /* 6 * count, from the float control points */
    int count, npts;
} irid_patch_buffers;

int irid_patches_to_buffers(const irid_patch_model *m, irid_patch_buffers *b, irid_err *err);
void irid_patch_buffers_free(irid_patch_buffers *b);
size_t irid_patch_buffers_bytes(const irid_patch_buffers *b);

/* A CSV file of rows of `ncols` numbers separated by commas (spaces around
 * them allowed).  The first line may be a header (it is skipped when its
 * first field is not a number); blank lines are skipped.  *rows receives
 * ncols * *nrows doubles (malloc'd).  A bad line is an error naming
 * path:line:column. */
int irid_read_csv_rows(const char *path, int ncols, double **rows, int *nrows, irid_err *err);

#endif
