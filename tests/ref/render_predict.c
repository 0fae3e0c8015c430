/* irid: tests/render_predict.c */
#include "ref/render_predict.h"

#include <math.h>

#include "film/film_eval.h"
#include "colour/spectrum.h"

void rp_camera_dir(const irid_scene *sc, int w, int h, double fx, double fy, double d[3])
{
    const irid_scene_camera *c = &sc->camera;
    double f[3], r[3], u[3];
    for (int i = 0; i < 3; i++)
        f[i] = c->at[i] - c->from[i];
    double l = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    for (int i = 0; i < 3; i++)
        f[i] /= l;
    r[0] = f[1] * c->up[2] - f[2] * c->up[1];
    r[1] = f[2] * c->up[0] - f[0] * c->up[2];
    r[2] = f[0] * c->up[1] - f[1] * c->up[0];
    l = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    for (int i = 0; i < 3; i++)
        r[i] /= l;
    u[0] = r[1] * f[2] - r[2] * f[1];
    u[1] = r[2] * f[0] - r[0] * f[2];
    u[2] = r[0] * f[1] - r[1] * f[0];
    double th = tan(c->fov_deg * 3.14159265358979323846 / 360.0), as = (double)w / h;
    double a = (2.0 * fx / w - 1.0) * th * as, b = (1.0 - 2.0 * fy / h) * th;
    for (int i = 0; i < 3; i++)
        d[i] = f[i] + a * r[i] + b * u[i];
    l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int i = 0; i < 3; i++)
        d[i] /= l;
}

void rp_camera_rays(const irid_scene *sc, int w, int h, float *rays)
{
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            float *ry = rays + 6 * (y * w + x);
            double d[3];
            rp_camera_dir(sc, w, h, x + 0.5, y + 0.5, d);
            for (int i = 0; i < 3; i++) {
                ry[i] = (float)sc->camera.from[i];
                ry[3 + i] = (float)d[i];
            }
        }
}

void rp_mirror_colour(const irid_stack *st, double cos_i, const double refl[3], const double up[3],
                      double xyz[3])
{
    double lam[401], out[4 * 401];
    for (int i = 0; i < 401; i++)
        lam[i] = 380 + i;
    irid_err err;
    irid_film_reference(st, acos(fmin(1.0, cos_i)), lam, 401, out, &err);
    double rl = sqrt(refl[0] * refl[0] + refl[1] * refl[1] + refl[2] * refl[2]);
    double t = fmax((refl[0] * up[0] + refl[1] * up[1] + refl[2] * up[2]) / rl, 0.0);
    double ysum = 0;
    xyz[0] = xyz[1] = xyz[2] = 0;
    for (int i = 0; i < 401; i++) {
        double c[3], d65 = irid_d65(lam[i]) / 100.0;
        irid_cmf(lam[i], c);
        double L = 0.5 * (out[4 * i] + out[4 * i + 1]) * (0.15 + t * (d65 - 0.15));
        for (int k = 0; k < 3; k++)
            xyz[k] += L * c[k];
        ysum += d65 * c[1];
    }
    for (int k = 0; k < 3; k++)
        xyz[k] /= ysum;
}
