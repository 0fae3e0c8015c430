/* irid: tests/ref/bezier_models.c -- see bezier_models.h. */
#include "ref/bezier_models.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "base/irid_error.h"
#include "geom/bezier_ref.h"

void ref_bz_load_model(const char *spec, irid_patch_model *m)
{
    irid_err err;
    if (irid_patches_load(spec, m, &err) != 0) {
        fprintf(stderr, "FAIL: load %s: %s\n", spec, err.msg);
        exit(1);
    }
    irid_patches_round_to_float(m);
}

void ref_bz_ray_hit(const irid_patch_model *m, const float r[6], const double off[3], double tmin, ref_bz_hit *out)
{
    double o[3] = {(double)r[0] + off[0], (double)r[1] + off[1], (double)r[2] + off[2]};
    double d[3] = {r[3], r[4], r[5]};
    irid_ref_hit h;
    irid_ref_intersect(m, o, d, tmin, &h);
    out->t = h.t;
    out->u = h.u;
    out->v = h.v;
    out->patch = h.patch;
}

int ref_bz_same_hit(const ref_bz_hit *a, const ref_bz_hit *b, double tol)
{
    if (a->patch < 0 || b->patch < 0)
        return a->patch < 0 && b->patch < 0;
    return fabs(a->t - b->t) <= tol;
}

/* v made unit; a zero v becomes the z axis. */
static void unit3(double *v)
{
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int k = 0; k < 3; k++)
        v[k] = l > 0 ? v[k] / l : (k == 2);
}

int ref_bz_near_silhouette(const irid_patch_model *m, const float r[6], double tmin, double tol,
                           const ref_bz_hit *ref, const ref_bz_hit *got)
{
    double d[3] = {r[3], r[4], r[5]}, a[3] = {0, 0, 0}, e1[3], e2[3];
    a[fabs(d[0]) < 0.6 ? 0 : 1] = 1;
    e1[0] = d[1] * a[2] - d[2] * a[1];
    e1[1] = d[2] * a[0] - d[0] * a[2];
    e1[2] = d[0] * a[1] - d[1] * a[0];
    unit3(e1);
    e2[0] = d[1] * e1[2] - d[2] * e1[1];
    e2[1] = d[2] * e1[0] - d[0] * e1[2];
    e2[2] = d[0] * e1[1] - d[1] * e1[0];
    for (int k = 0; k < 8; k++) {
        double ang = k * (3.14159265358979323846 / 4), c = 1.5 * tol * cos(ang), s = 1.5 * tol * sin(ang);
        double off[3] = {c * e1[0] + s * e2[0], c * e1[1] + s * e2[1], c * e1[2] + s * e2[2]};
        ref_bz_hit h;
        ref_bz_ray_hit(m, r, off, tmin, &h);
        if (!ref_bz_same_hit(&h, ref, tol) || ref_bz_same_hit(&h, got, 2 * tol))
            return 1;
    }
    return 0;
}

double ref_bz_boundary_distance(const irid_patch_model *m, const ref_bz_hit *h)
{
    double s[3], su[3], sv[3];
    irid_ref_eval(m, h->patch, h->u, h->v, s, su, sv);
    double lu = sqrt(su[0] * su[0] + su[1] * su[1] + su[2] * su[2]);
    double lv = sqrt(sv[0] * sv[0] + sv[1] * sv[1] + sv[2] * sv[2]);
    return fmin(fmin(h->u, 1 - h->u) * lu, fmin(h->v, 1 - h->v) * lv);
}
