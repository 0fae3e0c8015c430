/* irid: test_render_spectral -- `--spectral-exr`: the renderer's spectral
 * bins of a tiny render of scenes/plates-uniform.json (48x27, 32 spp),
 * written in the layout of Fichet, Pacanowski & Wilkie 2021 and read back:
 *  - 41 FLOAT channels named S0.380,000000nm ... S0.780,000000nm, and the
 *    values read back exactly;
 *  - integrating each pixel's bins against the CIE 1931 observer (10 nm steps)
 *    gives the pixel's rendered XYZ: relative error of Y below 3% on pixels
 *    brighter than 0.02 (the bins are means of the samples that fell into
 *    each 10 nm bin; the XYZ estimate weights the same samples exactly);
 *  - every value finite and non-negative. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "harness.h"
#include "io/image_exr.h"
#include "render/render_scene.h"
#include "colour/spectrum.h"

#define W 48
#define H 27
#define BINS 41

int main(void)
{
    irid_cl cl;
    th_open(&cl);
    const char *src = getenv("IRID_SOURCE_DIR");
    char path[1024], exr[256];
    snprintf(path, sizeof path, "%s/scenes/plates-uniform.json", src ? src : ".");
    snprintf(exr, sizeof exr, "/tmp/irid-test-spectral-%d.exr", (int)getpid());
    irid_err err;
    irid_scene sc;
    if (!CHECK(irid_scene_load(path, &sc, &err) == 0, "%s: %s", path, err.msg))
        return th_finish("test_render_spectral");
    sc.camera.width = W;
    sc.camera.height = H;
    sc.render.spp = 32;
    irid_render_job job;
    float *xyz = malloc(sizeof(float) * 3 * W * H), *spec = malloc(sizeof(float) * BINS * W * H);
    int rc = irid_render_job_from_scene(&sc, &job, &err);
    job.spectral = spec;
    job.spectral_bins = BINS;
    irid_render_stats st;
    if (rc == 0)
        rc = irid_render_run(&cl, &job, xyz, &st, &err);
    if (rc == 0)
        rc = irid_render_write_spectral(spec, BINS, W, H, exr, &err);
    if (CHECK(rc == 0, "spectral render and write: %s", rc ? err.msg : "")) {
        irid_exr_image img;
        if (CHECK(irid_exr_read(exr, &img, &err) == 0, "read back: %s", err.msg)) {
            CHECK(img.nchannels == BINS && img.width == W && img.height == H,
                  "%d channels of %dx%d", img.nchannels, img.width, img.height);
            int names_ok = 1, exact = 1, finite = 1;
            for (int b = 0; b < BINS && b < img.nchannels; b++) {
                char want[64];
                irid_exr_spectral_channel_name(0, 380.0 + 10.0 * b, want, sizeof want, &err);
                int c = -1;
                for (int k = 0; k < img.nchannels; k++)
                    if (strcmp(img.names[k], want) == 0)
                        c = k;
                if (c < 0) {
                    names_ok = 0;
                    continue;
                }
                for (int i = 0; i < W * H; i++) {
                    exact &= img.planes[c][i] == spec[i * BINS + b];
                    finite &= isfinite(spec[i * BINS + b]) && spec[i * BINS + b] >= 0;
                }
            }
            CHECK(names_ok, "channels named S0.380,000000nm ... S0.780,000000nm");
            CHECK(exact, "spectral values read back exactly");
            CHECK(finite, "every spectral value finite and >= 0");
            irid_exr_image_free(&img);
        }
        double ysum = 0, worst = 0;
        int bright = 0;
        for (int b = 0; b < BINS; b++) {
            double c[3];
            irid_cmf(380.0 + 10.0 * b, c);
            ysum += irid_d65(380.0 + 10.0 * b) / 100.0 * c[1];
        }
        for (int i = 0; i < W * H; i++) {
            double Y = 0;
            for (int b = 0; b < BINS; b++) {
                double c[3];
                irid_cmf(380.0 + 10.0 * b, c);
                Y += spec[i * BINS + b] * c[1];
            }
            Y /= ysum;
            if (xyz[3 * i + 1] > 0.02) {
                bright++;
                worst = fmax(worst, fabs(Y - xyz[3 * i + 1]) / xyz[3 * i + 1]);
            }
        }
        printf("%d bright pixels: bins integrate to the rendered Y within %.2f%%\n", bright,
               100 * worst);
        CHECK(bright > 100, "bright pixels to compare (%d)", bright);
        CHECK(worst < 0.03, "bins integrate to the rendered Y within 3%% (%.2f%%)", 100 * worst);
        remove(exr);
    }
    free(xyz);
    free(spec);
    job.spectral = NULL;
    irid_render_job_free(&job);
    irid_scene_free(&sc);
    irid_cl_close(&cl);
    return th_finish("test_render_spectral");
}
