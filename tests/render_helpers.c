/* irid: tests/render_helpers.c -- see render_helpers.h. */
#include "render_helpers.h"

#include "colour/spectrum.h"
#include "harness.h"

int th_scene_load(const char *path, int w, int h, int spp, unsigned seed_xor, irid_scene *sc)
{
    irid_err err;
    if (!CHECK(irid_scene_load(path, sc, &err) == 0, "%s: %s", path, err.msg))
        return -1;
    sc->camera.width = w;
    sc->camera.height = h;
    sc->render.spp = spp;
    sc->render.seed ^= seed_xor;
    return 0;
}

int th_render_scene(irid_cl *cl, irid_scene *sc, const irid_render_region *r, float *acc, irid_render_stats *st,
                    const char *what)
{
    irid_err err;
    irid_render_job job;
    irid_render_stats own;
    int rc = -1;
    if (CHECK(irid_scene_validate(sc, &err) == 0 && irid_render_job_from_scene(sc, &job, &err) == 0,
              "%s: %s", what, err.msg)) {
        irid_render_region full = irid_render_region_full(&job);
        rc = irid_render_run_region(cl, 1, &job, r ? r : &full, acc, st ? st : &own, NULL, &err);
        CHECK(rc == 0, "render %s: %s", what, rc ? err.msg : "");
        irid_render_job_free(&job);
    }
    irid_scene_free(sc);
    return rc;
}

void th_pixel_xyz(const float *a, double xyz[3])
{
    for (int c = 0; c < 3; c++)
        xyz[c] = a[3] > 0 ? (double)a[c] / a[3] : 0.0;
}

double th_mean_de(const float *a, const float *ref, const unsigned char *mask, int npix, const double white[3])
{
    double sum = 0;
    int n = 0;
    for (int i = 0; i < npix; i++)
        if (!mask || mask[i]) {
            double x[3], y[3];
            th_pixel_xyz(a + 4 * i, x);
            th_pixel_xyz(ref + 4 * i, y);
            sum += irid_ciede2000_xyz(x, y, white);
            n++;
        }
    return n ? sum / n : 0.0;
}

double th_mean_y(const float *a, const unsigned char *mask, int npix)
{
    double sum = 0;
    int n = 0;
    for (int i = 0; i < npix; i++)
        if (!mask || mask[i]) {
            double x[3];
            th_pixel_xyz(a + 4 * i, x);
            sum += x[1];
            n++;
        }
    return n ? sum / n : 0.0;
}
