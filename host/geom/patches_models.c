/* irid: patches_models.c -- the synthetic test models ("synth:NAME",
 * listed in patches.h). */
#include "geom/patches.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>


/* 4/3 tan(pi/8): the cubic Bezier quarter circle with the midpoint on the
 * circle (radial error below 2.8e-4). */
#define QUARTER_K 0.55228474983079340

static const double quarter[4][2] = {{1, 0}, {1, QUARTER_K}, {QUARTER_K, 1}, {0, 1}};

/* Surface of revolution about z of a cubic profile (r_j, z_j), j = 0..3,
 * over the quarter turn from +x to +y: u along the turn, v along the
 * profile. */
static int add_revolution(irid_patch_model *m, const double r[4], const double z[4], double rot,
                          int mirror, irid_err *err)
{
    double pts[48];
    double c = cos(rot), s = sin(rot);
    for (int i = 0; i < 4; i++) {
        int ii = mirror ? 3 - i : i; /* a mirrored copy runs u backwards to stay outward */
        for (int j = 0; j < 4; j++) {
            double x = r[j] * quarter[ii][0], y = r[j] * quarter[ii][1];
            double *p = pts + 3 * (i * 4 + j);
            p[0] = c * x - s * y;
            p[1] = s * x + c * y;
            p[2] = mirror ? -z[j] : z[j];
        }
    }
    return irid_patches_add(m, 3, 3, pts, err);
}

static uint64_t rng_next(uint64_t *s)
{
    /* xorshift64* (Vigna 2016) */
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return *s * 2685821657736338717ULL;
}

static double rng_unit(uint64_t *s) { return (double)(rng_next(s) >> 11) * 0x1.0p-53; }

static int make_random(irid_patch_model *m, long count, unsigned long seed, irid_err *err)
{
    if (count < 1 || count > 1000000)
        return irid_fail(err, "synth:random:P needs P in 1..1000000, not %ld", count);
    int nx = 1;
    for (int d = 1; (long)d * d <= count; d++)
        if (count % d == 0)
            nx = d;
    int ny = (int)(count / nx);
    uint64_t st = 0x9E3779B97F4A7C15ULL ^ (uint64_t)seed * 0xD1B54A32D192ED03ULL;
    if (!st)
        st = 1;
    double fx[6], fy[6], ph[6], amp[6];
    for (int k = 0; k < 6; k++) {
        fx[k] = 3.0 * rng_unit(&st) - 1.5;
        fy[k] = 3.0 * rng_unit(&st) - 1.5;
        ph[k] = 6.283185307179586 * rng_unit(&st);
        amp[k] = 0.35 / (1.0 + 0.3 * k);
    }
    double pts[48];
    for (int a = 0; a < nx; a++)
        for (int b = 0; b < ny; b++) {
            for (int i = 0; i < 4; i++)
                for (int j = 0; j < 4; j++) {
                    double x = a + i / 3.0, y = b + j / 3.0, z = 0.0;
                    for (int k = 0; k < 6; k++)
                        z += amp[k] * sin(fx[k] * x + fy[k] * y + ph[k]);
                    double *p = pts + 3 * (i * 4 + j);
                    p[0] = x;
                    p[1] = y;
                    p[2] = z;
                }
            if (irid_patches_add(m, 3, 3, pts, err) != 0)
                return -1;
        }
    return 0;
}

int irid_patches_synthetic(const char *spec, irid_patch_model *m, irid_err *err)
{
    static const double sphere_r[4] = {1, 1, QUARTER_K, 0}, sphere_z[4] = {0, QUARTER_K, 1, 1};
    double pts[3 * 64];
    if (strcmp(spec, "octant") == 0)
        return add_revolution(m, sphere_r, sphere_z, 0.0, 0, err);
    if (strcmp(spec, "sphere") == 0) {
        for (int q = 0; q < 8; q++)
            if (add_revolution(m, sphere_r, sphere_z, 1.5707963267948966 * (q % 4), q >= 4, err) != 0)
                return -1;
        return 0;
    }
    if (strcmp(spec, "bowl") == 0) {
        /* r(v) = 0.2 + v, z = r^2 (quadratic, so exact as a cubic: blossom
         * values a^2, a^2 + 2ab/3, a^2 + 4ab/3 + b^2/3, (a+b)^2) */
        static const double r[4] = {0.2, 0.2 + 1.0 / 3.0, 0.2 + 2.0 / 3.0, 1.2};
        static const double z[4] = {0.04, 0.04 + 0.4 / 3.0, 0.04 + 0.8 / 3.0 + 1.0 / 3.0, 1.44};
        return add_revolution(m, r, z, 0.0, 0, err);
    }
    if (strcmp(spec, "saddle") == 0) {
        static const double sq[4] = {1, -1.0 / 3.0, -1.0 / 3.0, 1}; /* (2t-1)^2 as a cubic */
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) {
                double *p = pts + 3 * (i * 4 + j);
                p[0] = -1.0 + 2.0 * i / 3.0;
                p[1] = -1.0 + 2.0 * j / 3.0;
                p[2] = sq[i] - sq[j];
            }
        return irid_patches_add(m, 3, 3, pts, err);
    }
    if (strcmp(spec, "flat") == 0) {
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) {
                double *p = pts + 3 * (i * 4 + j);
                p[0] = i / 3.0;
                p[1] = j / 3.0;
                p[2] = 1e-4 * sin(3.0 * i + 1.0) * cos(2.0 * j + 0.5);
            }
        return irid_patches_add(m, 3, 3, pts, err);
    }
    if (strcmp(spec, "cone") == 0) {
        /* apex (0, 0, 1) at u = 0; rows on circles of radius i/3 */
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) {
                double *p = pts + 3 * (i * 4 + j);
                p[0] = (i / 3.0) * quarter[j][0];
                p[1] = (i / 3.0) * quarter[j][1];
                p[2] = 1.0 - i / 3.0;
            }
        return irid_patches_add(m, 3, 3, pts, err);
    }
    if (strcmp(spec, "curved") == 0) {
        /* a U turn of width 0.3 along u, swept and flared along v */
        static const double cu[4][2] = {{0, 0}, {1, 0}, {1, 0.3}, {0, 0.3}};
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) {
                double *p = pts + 3 * (i * 4 + j);
                double flare = 1.0 + 0.25 * j / 3.0;
                p[0] = cu[i][0] * flare;
                p[1] = cu[i][1] * flare + 0.1 * (j % 2);
                p[2] = j / 3.0 + 0.15 * ((i == 1 || i == 2) && j == 2);
            }
        return irid_patches_add(m, 3, 3, pts, err);
    }
    if (strcmp(spec, "mixed") == 0) {
        static const int degs[6][2] = {{1, 1}, {2, 5}, {7, 7}, {3, 1}, {1, 4}, {5, 2}};
        for (int q = 0; q < 6; q++) {
            int du = degs[q][0], dv = degs[q][1];
            double x0 = q % 3, y0 = q / 3;
            for (int i = 0; i <= du; i++)
                for (int j = 0; j <= dv; j++) {
                    double *p = pts + 3 * (i * (dv + 1) + j);
                    p[0] = x0 + (double)i / du;
                    p[1] = y0 + (double)j / dv;
                    p[2] = 0.3 * sin(2.1 * p[0] + 0.7) * cos(1.3 * p[1]) + 0.05 * ((i + j) % 2);
                }
            if (irid_patches_add(m, du, dv, pts, err) != 0)
                return -1;
        }
        return 0;
    }
    if (strncmp(spec, "random:", 7) == 0) {
        char *end;
        long count = strtol(spec + 7, &end, 10);
        unsigned long seed = 1;
        if (*end == ':')
            seed = strtoul(end + 1, &end, 10);
        if (*end || end == spec + 7)
            return irid_fail(err, "synth:%s: expected random:P or random:P:SEED", spec);
        return make_random(m, count, seed, err);
    }
    return irid_fail(err,
                     "synth:%s: unknown synthetic model (octant, sphere, bowl, saddle, flat, cone, "
                     "curved, mixed, random:P[:SEED])",
                     spec);
}
