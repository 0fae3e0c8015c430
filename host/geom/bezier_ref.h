/* irid: bezier_ref.h -- host double references for point-patch distance and
 * ray-patch intersection, by methods independent of the kernels' Bezier
 * clipping: explicit Bernstein sums, dense sampling and Newton polishing
 * for distances; box subdivision and Newton for rays.  Slow, simple and
 * robust: the tests and `irid distance --reference` use them. */
#ifndef IRID_BEZIER_REF_H
#define IRID_BEZIER_REF_H

#include "geom/patches.h"

/* Samples per direction of the distance reference's grid on every patch
 * that survives the box test, and on every edge (4x as many). */
#define IRID_REF_GRID 24

typedef struct irid_ref_dist {
    double dist;
    double u, v;
    double point[3];
    int patch; /* -1 for an empty model */
} irid_ref_dist;

typedef struct irid_ref_hit {
    double t; /* -1 on a miss */
    double u, v;
    int patch; /* -1 on a miss */
} irid_ref_hit;

/* S(u, v) of patch p and, if the pointers are non-NULL, S_u and S_v. */
void irid_ref_eval(const irid_patch_model *m, int p, double u, double v, double s[3], double su[3],
                   double sv[3]);

/* Distance from q to the model: for every patch whose control-net box is
 * nearer than the best so far, the corners, local minima of a dense grid on
 * the face and on the four edges, each polished by Newton's method
 * (bounded, damped, kept inside [0, 1]^2). */
void irid_ref_distance(const irid_patch_model *m, const double q[3], irid_ref_dist *out);

/* Nearest hit with t > tmin of o + t d: patches are subdivided while their
 * control-net box meets the ray, down to 1/64 of the patch in u and v, and
 * every surviving piece seeds Newton's method on S(u, v) = o + t d. */
void irid_ref_intersect(const irid_patch_model *m, const double o[3], const double d[3], double tmin,
                        irid_ref_hit *out);

#endif
