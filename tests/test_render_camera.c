/* irid: test_render_camera -- camera ray generation in render.cl
 * (pixel_sample, camera_dir), through the render_camera_rays kernel, on
 * scenes/plates-uniform.json's camera at 40 x 30 (a non-square image):
 *  - every sample lies inside its pixel, with either sampler;
 *  - the Sobol sampler (the default, kernels/rng.h): samples 0..63 and
 *    64..127 of a pixel are each a (0,6,2)-net over it;
 *  - the first n^2 of spp samples are stratified: one in each cell of the
 *    n x n grid over the pixel (spp 16: n = 4; spp 20: n = 4 and 4 more
 *    samples anywhere in the pixel);
 *  - each direction is the host double camera's direction through the
 *    sample's film-plane position (tests/render_predict.c, an independent
 *    camera basis), within 1e-6 rad;
 *  - samples are deterministic per (pixel, sample, seed): the same seed gives
 *    bitwise-identical rays, another seed other positions;
 *  - the reference itself: its rays through the left and right image edges
 *    span the horizontal field of view that the vertical fov and the aspect
 *    ratio give. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "ref/render_predict.h"
#include "render/render_scene.h"

#define W 40
#define H 30
#define NPIX 4

static const int pix[2 * NPIX] = {0, 0, 39, 29, 17, 11, 39, 0};

static int rays(irid_cl *cl, const irid_scene *sc, int spp, unsigned seed, int independent, float *out)
{
    irid_err err;
    irid_render_job job;
    if (!CHECK(irid_render_job_from_scene(sc, &job, &err) == 0, "job: %s", err.msg))
        return -1;
    job.width = W;
    job.height = H;
    job.spp = spp;
    job.seed = seed;
    job.independent_samples = independent;
    int rc = irid_render_camera_rays(cl, &job, pix, NPIX, out, &err);
    CHECK(rc == 0, "camera rays: %s", rc ? err.msg : "");
    irid_render_job_free(&job);
    return rc;
}

int main(void)
{
    irid_cl cl;
    th_open(&cl);
    const char *src = getenv("IRID_SOURCE_DIR");
    char path[1024];
    snprintf(path, sizeof path, "%s/scenes/plates-uniform.json", src ? src : ".");
    irid_err err;
    irid_scene sc;
    if (!CHECK(irid_scene_load(path, &sc, &err) == 0, "%s: %s", path, err.msg))
        return th_finish("test_render_camera");
    static const int spps[2] = {16, 20};
    for (int t = 0; t < 4; t++) {
        int spp = spps[t % 2], n = 4, ind = t / 2;
        float *out = malloc(sizeof(float) * 5 * NPIX * spp), *again = malloc(sizeof(float) * 5 * NPIX * spp);
        printf("%s sampler:\n", ind ? "independent" : "sobol");
        if (rays(&cl, &sc, spp, 3, ind, out) != 0 || rays(&cl, &sc, spp, 3, ind, again) != 0)
            return th_finish("test_render_camera");
        CHECK(memcmp(out, again, sizeof(float) * 5 * NPIX * spp) == 0,
              "spp %d: the same seed gives bitwise-identical rays", spp);
        rays(&cl, &sc, spp, 4, ind, again);
        int differ = 0;
        for (int i = 0; i < NPIX * spp; i++)
            differ += out[5 * i] != again[5 * i];
        CHECK(differ > NPIX * spp / 2, "spp %d: another seed moves the samples (%d of %d)", spp, differ,
              NPIX * spp);
        double worst_dir = 0;
        int outside = 0, strata_bad = 0;
        for (int p = 0; p < NPIX; p++) {
            int cells[16] = {0};
            for (int s = 0; s < spp; s++) {
                const float *o = out + 5 * (p * spp + s);
                double jx = o[0] - pix[2 * p], jy = o[1] - pix[2 * p + 1];
                outside += !(jx >= 0 && jx < 1 && jy >= 0 && jy < 1);
                if (s < n * n && jx >= 0 && jx < 1 && jy >= 0 && jy < 1)
                    cells[(int)(jy * n) * n + (int)(jx * n)]++;
                double d[3];
                rp_camera_dir(&sc, W, H, o[0], o[1], d);
                double dot = d[0] * o[2] + d[1] * o[3] + d[2] * o[4];
                double cx = d[1] * o[4] - d[2] * o[3], cy = d[2] * o[2] - d[0] * o[4], cz = d[0] * o[3] - d[1] * o[2];
                worst_dir = fmax(worst_dir, atan2(sqrt(cx * cx + cy * cy + cz * cz), dot));
            }
            for (int c = 0; c < n * n; c++)
                strata_bad += cells[c] != 1;
        }
        printf("spp %d: %d samples outside their pixel, %d strata without exactly one sample, direction "
               "within %.2e rad of the host camera\n",
               spp, outside, strata_bad, worst_dir);
        CHECK(outside == 0, "spp %d: every sample inside its pixel (%d outside)", spp, outside);
        CHECK(strata_bad == 0, "spp %d: one sample in each of the 4 x 4 cells (%d cells wrong)", spp, strata_bad);
        CHECK(worst_dir <= 1e-6, "spp %d: directions match the host camera (%.2e rad)", spp, worst_dir);
        free(out);
        free(again);
    }
    /* the Sobol sampler on the device: samples 0..63 and 64..127 of a pixel
     * are each a (0,6,2)-net over it (one sample in every elementary
     * interval 2^-a x 2^-(6-a) of the pixel); the independent sampler's are
     * not (its samples past the first 8 x 8 are uniform) */
    for (int ind = 0; ind < 2; ind++) {
        enum { SPP = 128 };
        float *out = malloc(sizeof(float) * 5 * NPIX * SPP);
        if (rays(&cl, &sc, SPP, 5, ind, out) != 0)
            return th_finish("test_render_camera");
        int bad = 0;
        for (int p = 0; p < NPIX; p++)
            for (int blk = 0; blk < 2; blk++)
                for (int a = 0; a <= 6; a++) {
                    int cells[64] = {0};
                    for (int s = 64 * blk; s < 64 * blk + 64; s++) {
                        const float *o = out + 5 * (p * SPP + s);
                        double jx = o[0] - pix[2 * p], jy = o[1] - pix[2 * p + 1];
                        int cx = (int)(jx * (1 << a)), cy = (int)(jy * (1 << (6 - a)));
                        if (cx >= 0 && cx < (1 << a) && cy >= 0 && cy < (1 << (6 - a)))
                            cells[(cy << a) | cx]++;
                    }
                    for (int c = 0; c < 64; c++)
                        bad += cells[c] != 1;
                }
        printf("%s sampler, 128 spp: %d elementary intervals of 64-sample blocks without exactly one sample\n",
               ind ? "independent" : "sobol", bad);
        if (ind)
            CHECK(bad > 0, "the independent sampler's blocks are not nets (the check can fail)");
        else
            CHECK(bad == 0, "the Sobol sampler's 64-sample blocks are (0,6,2)-nets on the device (%d bad)", bad);
        free(out);
    }
    /* the field of view: corner pixel centres against the host camera's corners */
    {
        double d0[3], d1[3];
        rp_camera_dir(&sc, W, H, 0.0, H / 2.0, d0);
        rp_camera_dir(&sc, W, H, W, H / 2.0, d1);
        double ang = acos(d0[0] * d1[0] + d0[1] * d1[1] + d0[2] * d1[2]) * 180.0 / 3.14159265358979323846;
        double want = 2.0 * atan(tan(sc.camera.fov_deg * 3.14159265358979323846 / 360.0) * W / H) * 180.0 /
                      3.14159265358979323846;
        CHECK(fabs(ang - want) < 1e-9, "the host camera spans the horizontal field of view (%.9f, %.9f deg)",
              ang, want);
    }
    irid_scene_free(&sc);
    irid_cl_close(&cl);
    return th_finish("test_render_camera");
}
