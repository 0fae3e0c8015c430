/* irid: tests/ref/bezier_models.h -- what the Bezier tests and the
 * stability benchmark's Bezier rows share: loading a model as the kernels
 * see it, and judging a kernel's ray hit against the double reference
 * (geom/bezier_ref.h) where a ray grazes a silhouette or a patch edge. */
#ifndef IRID_TESTREF_BEZIER_MODELS_H
#define IRID_TESTREF_BEZIER_MODELS_H

#include "geom/patches.h"

/* Load spec (a file or synth:NAME) and round it to float, as uploaded;
 * exits with a message when it cannot be loaded. */
void ref_bz_load_model(const char *spec, irid_patch_model *m);

/* One ray's answer: patch -1 on a miss. */
typedef struct ref_bz_hit {
    double t, u, v;
    int patch;
} ref_bz_hit;

/* The double reference for the ray r = (ox, oy, oz, dx, dy, dz), its
 * origin moved by off, with hits t > tmin. */
void ref_bz_ray_hit(const irid_patch_model *m, const float r[6], const double off[3], double tmin, ref_bz_hit *out);

/* Both miss, or both hit within tol in t. */
int ref_bz_same_hit(const ref_bz_hit *a, const ref_bz_hit *b, double tol);

/* Within tol of a silhouette: the reference, for the ray moved by 1.5 tol in
 * eight directions across itself, changes its answer or gives got. */
int ref_bz_near_silhouette(const irid_patch_model *m, const float r[6], double tmin, double tol,
                           const ref_bz_hit *ref, const ref_bz_hit *got);

/* The 3-D distance from S(u, v) of a hit to its patch's boundary, to first
 * order. */
double ref_bz_boundary_distance(const irid_patch_model *m, const ref_bz_hit *h);

#endif /* IRID_TESTREF_BEZIER_MODELS_H */
