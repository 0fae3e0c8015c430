/* irid: test_render_scenes -- every scene in scenes/ parses and renders at
 * 64x48 with 1 sample per pixel: no NaN or Inf in any pixel, not all black,
 * and the EXR written reads back (OpenEXRCore) to the same linear sRGB values
 * rounded to half (relative 1e-3), with the right size.  Scenes that ask for
 * a feature the renderer does not have yet must fail with a message that says
 * so (and are listed). */
#define _DEFAULT_SOURCE
#include <dirent.h>
#include <unistd.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "io/image_exr.h"
#include "render/render_scene.h"
#include "colour/spectrum.h"

static int render_one(irid_cl *cl, const char *path)
{
    irid_err err;
    irid_scene sc;
    if (!CHECK(irid_scene_load(path, &sc, &err) == 0, "%s parses: %s", path, err.msg))
        return -1;
    /* the paper's models: the seashell has 12 patches, the beetle 176; the
     * beetle with the elytra issue 12 was written against, 48 + 160 */
    int npatches = 0;
    for (int o = 0; o < sc.nobjects; o++) {
        irid_patch_model m;
        irid_patches_init(&m);
        if (irid_scene_object_patches(&sc, o, &m, &err) == 0)
            npatches += m.count;
        irid_patches_free(&m);
    }
    if (strstr(path, "seashell"))
        CHECK(npatches == 12, "%s: 12 patches (%d)", path, npatches);
    if (strstr(path, "beetle-long"))
        CHECK(npatches == 208, "%s: 208 patches (%d)", path, npatches);
    else if (strstr(path, "beetle"))
        CHECK(npatches == 176, "%s: 176 patches (%d)", path, npatches);
    sc.camera.width = 64;
    sc.camera.height = 48;
    sc.render.spp = 1;
    irid_render_job job;
    int rc = irid_render_job_from_scene(&sc, &job, &err);
    if (rc != 0) {
        CHECK(strstr(err.msg, "not supported by the renderer yet") != NULL,
              "%s: refused only for a missing feature: %s", path, err.msg);
        printf("  %s: not rendered yet: %s\n", path, err.msg);
        irid_render_job_free(&job);
        irid_scene_free(&sc);
        return 0;
    }
    float *xyz = malloc(sizeof(float) * 3 * 64 * 48);
    irid_render_stats st;
    rc = irid_render_run(cl, &job, xyz, &st, &err);
    if (CHECK(rc == 0, "%s renders: %s", path, rc ? err.msg : "")) {
        int finite = 1;
        double ysum = 0;
        for (int i = 0; i < 3 * 64 * 48; i++) {
            finite &= isfinite(xyz[i]);
            if (i % 3 == 1)
                ysum += xyz[i];
        }
        CHECK(finite, "%s: every pixel finite", path);
        CHECK(ysum > 0, "%s: not all black (sum of Y %.3g)", path, ysum);
        char exr[512];
        snprintf(exr, sizeof exr, "/tmp/irid-test-scene-%d.exr", (int)getpid());
        if (CHECK(irid_render_write(xyz, 64, 48, exr, NULL, 0, &err) == 0, "%s: EXR written: %s",
                  path, err.msg)) {
            float *rgba = NULL;
            irid_exr_box disp, data;
            if (CHECK(irid_exr_read_rgba(exr, &rgba, &disp, &data, &err) == 0, "EXR reads back: %s",
                      err.msg)) {
                CHECK(irid_exr_box_width(&data) == 64 && irid_exr_box_height(&data) == 48,
                      "%s: EXR is 64x48", path);
                double worst = 0;
                for (int i = 0; i < 64 * 48; i++) {
                    double x[3] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]}, rgb[3];
                    irid_xyz_to_linear_srgb(x, rgb);
                    for (int c = 0; c < 3; c++) {
                        double e = fabs(rgba[4 * i + c] - rgb[c]) / fmax(fabs(rgb[c]), 1e-3);
                        worst = e > worst ? e : worst;
                    }
                }
                CHECK(worst <= 1e-3, "%s: EXR round trip within half precision (%.2e)", path, worst);
                free(rgba);
            }
            remove(exr);
        }
        printf("  %s: rendered 64x48 in %.2f s\n", path, st.seconds);
    }
    free(xyz);
    irid_render_job_free(&job);
    irid_scene_free(&sc);
    return 0;
}

int main(void)
{
    irid_cl cl;
    th_open(&cl);
    const char *src = getenv("IRID_SOURCE_DIR");
    char dir[1024];
    snprintf(dir, sizeof dir, "%s/scenes", src ? src : ".");
    DIR *d = opendir(dir);
    if (!CHECK(d != NULL, "open %s", dir))
        return th_finish("test_render_scenes");
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        size_t len = strlen(e->d_name);
        if (len < 6 || strcmp(e->d_name + len - 5, ".json") != 0)
            continue;
        char path[2048];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        render_one(&cl, path);
        n++;
    }
    closedir(d);
    CHECK(n >= 1, "scenes found: %d", n);
    irid_cl_close(&cl);
    return th_finish("test_render_scenes");
}
