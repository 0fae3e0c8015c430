/* irid: patches.h -- Bezier patch models: the model and its float device
 * buffers (layout in kernels/patch_layout.h; patches.c), the .bpt reader
 * (patches_bpt.c), the JSON reader (patches_json.c) and synthetic test
 * models (patches_models.c).  The CSV query files that `irid distance` and
 * `irid intersect` read are io/csv.h, included here for them. */
#ifndef IRID_PATCHES_H
#define IRID_PATCHES_H

#include <stddef.h>

#include "base/irid_error.h"
#include "base/json.h"
#include "io/csv.h"

#define IRID_PATCH_MAX_DEGREE 7
#define IRID_PATCH_MAX_COUNT 10000000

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

/* dst (initialised here) = a copy of src. */
int irid_patches_copy(const irid_patch_model *src, irid_patch_model *dst, irid_err *err);

/* Load PATH: "*.bpt" (Utah teapot text), "*.json" (schema in patches.c) or
 * "synth:NAME" (irid_patches_synthetic).  Errors name file and line. */
int irid_patches_load(const char *path, irid_patch_model *m, irid_err *err);
int irid_patches_parse_bpt(const char *text, const char *name, irid_patch_model *m, irid_err *err);
int irid_patches_parse_json(const char *text, const char *name, irid_patch_model *m, irid_err *err);

/* Read the patch set v (an object {"patches": [...]}) that lies at `path` in
 * doc (path "" for a patch file; a scene's inline set is read in the scene's
 * document, so that its messages point into the scene file):
 *     scene.json:5:81: objects[0].patches.patches[1].points[3]: expected ...
 * Patches are appended to m. */
int irid_patches_from_json(const struct json_t *v, const irid_json_doc *doc, const char *path,
                           irid_patch_model *m, irid_err *err);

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

#endif
