/* irid: test_scene_beetle -- the thickness band of eqs. 22-23 on the
 * beetle's elytra, measured on a render of scenes/beetle.json (128x96, 16
 * samples, the film made mirror-like, the light removed and the shape
 * modulation switched off -- its grooves put many normals into one pixel --
 * so that each pixel shows R(theta) times the sky): the pixels whose closest elytron
 * parameter u lies in [0.65, 0.75] have the colour of the buprestid stack
 * with every layer 10 nm thicker at their own viewing angle (CIEDE2000 < 3 for
 * 80% of them; the rest sit on the grooves' steep flanks, where a pixel
 * averages very different normals), and clearly not that of the unshifted
 * stack. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "ref/render_predict.h"
#include "render/render_scene.h"
#include "colour/spectrum.h"

#define W 128
#define H 96

int main(void)
{
    irid_cl cl;
    th_open(&cl);
    const char *src = getenv("IRID_SOURCE_DIR");
    char path[1024];
    snprintf(path, sizeof path, "%s/scenes/beetle.json", src ? src : ".");
    irid_err err;
    irid_scene sc;
    if (!CHECK(irid_scene_load(path, &sc, &err) == 0, "%s: %s", path, err.msg))
        return th_finish("test_scene_beetle");
    sc.camera.width = W;
    sc.camera.height = H;
    sc.render.spp = 16;
    sc.nlights = 0;
    for (int o = 0; o < sc.nobjects; o++) {
        sc.objects[o].material.roughness = 0;
        sc.objects[o].hypertexture.enabled = 0;
    }
    irid_render_job job;
    float *xyz = malloc(sizeof(float) * 3 * W * H);
    float *rays = malloc(sizeof(float) * 6 * W * H), *out = malloc(sizeof(float) * 8 * W * H);
    irid_render_stats st;
    int rc = irid_render_job_from_scene(&sc, &job, &err);
    if (rc == 0)
        rc = irid_render_run(&cl, &job, xyz, &st, &err);
    rp_camera_rays(&sc, W, H, rays);
    if (rc == 0)
        rc = irid_render_probe(&cl, &job, rays, W * H, out, &err);
    if (CHECK(rc == 0, "beetle renders: %s", rc ? err.msg : "")) {
        irid_stack base, shifted;
        irid_stack_preset("buprestid", &base, &err);
        irid_stack_preset("buprestid", &shifted, &err);
        irid_stack_thicken(&shifted, 10.0);
        double white[3];
        irid_d65_white_xyz(white);
        int n = 0, close_shift = 0, close_base = 0;
        for (int i = 0; i < W * H; i++) {
            const float *o = out + 8 * i, *d = rays + 6 * i + 3;
            if (o[0] < 0 || (int)o[4] != 0 || o[5] < 0.65f || o[5] > 0.75f)
                continue;
            double nn[3] = {o[1], o[2], o[3]}, dn = d[0] * nn[0] + d[1] * nn[1] + d[2] * nn[2];
            if (dn > 0) {
                for (int k = 0; k < 3; k++)
                    nn[k] = -nn[k];
                dn = -dn;
            }
            double refl[3] = {d[0] - 2 * dn * nn[0], d[1] - 2 * dn * nn[1], d[2] - 2 * dn * nn[2]};
            double got[3] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]}, ws[3], wb[3];
            rp_mirror_colour(&shifted, -dn, refl, sc.environment.up, ws);
            rp_mirror_colour(&base, -dn, refl, sc.environment.up, wb);
            double es = irid_ciede2000_xyz(got, ws, white), eb = irid_ciede2000_xyz(got, wb, white);
            close_shift += es < 3;
            close_base += eb < 3 && es >= eb;
            n++;
        }
        printf("band pixels (u in [0.65, 0.75]): %d; within CIEDE2000 3 of the +10 nm stack: %d; "
               "closer to the unshifted stack: %d\n",
               n, close_shift, close_base);
        CHECK(n >= 30, "the band covers pixels (%d)", n);
        CHECK(close_shift >= 0.8 * n, "80%% of band pixels have the +10 nm stack's colour (%d of %d)",
              close_shift, n);
        CHECK(close_base < 0.1 * n, "few band pixels look like the unshifted stack (%d of %d)",
              close_base, n);
        irid_stack_free(&base);
        irid_stack_free(&shifted);
    }
    free(xyz);
    free(rays);
    free(out);
    irid_render_job_free(&job);
    irid_scene_free(&sc);
    irid_cl_close(&cl);
    return th_finish("test_scene_beetle");
}
