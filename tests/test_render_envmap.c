/* irid: test_render_envmap -- lat-long environment maps (host/env_map.c,
 * kernels/env_uplift.h, render.cl's environment_map):
 *  - the uplift, host double: a texel's spectrum has the texel's colour
 *    through the colour pipeline (XYZ sums at 1 nm, then linear sRGB) within
 *    1e-9 for colours inside the bands' gamut; a grey texel is D65 times its
 *    value within 1e-3 (the D65 table's white differs from sRGB's by 3e-4);
 *  - the renderer, through a scene file: a map of 4 x 2 cells of distinct
 *    colours (azimuth quadrants, upper and lower half), seen by a camera
 *    with a 1-degree field of view looking at each cell's centre from the
 *    orientation documented in scenes/README.md (u = 0.5 + atan2(x, -z) /
 *    2 pi, v = acos(y) / pi), renders as map_intensity times the cell's
 *    colour within 1e-3 in linear sRGB (spectral sampling noise at 64 spp x
 *    32 wavelengths);
 *  - with up = +z the map turns by the shortest rotation taking +y to +z
 *    (about x by 90 degrees: map direction (x, y, z) is world (x, -z, y));
 *  - bad maps: a non-finite pixel, or a missing channel, is an error naming
 *    environment.map and the file. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "scene/env_map.h"
#include "harness.h"
#include "io/image_exr.h"
#include "render/render_scene.h"
#include "colour/spectrum.h"

#define MW 64
#define MH 32
#define PI 3.14159265358979323846

static const double cells[2][4][3] = {
    {{0.8, 0.3, 0.2}, {0.2, 0.6, 0.3}, {0.25, 0.3, 0.9}, {0.7, 0.7, 0.2}},
    {{0.1, 0.35, 0.45}, {0.5, 0.2, 0.4}, {0.3, 0.3, 0.3}, {0.05, 0.4, 0.1}},
};

static void write_map(const char *path, int poison, int drop_green)
{
    static float r[MW * MH], g[MW * MH], b[MW * MH];
    for (int y = 0; y < MH; y++)
        for (int x = 0; x < MW; x++) {
            const double *c = cells[y >= MH / 2][x * 4 / MW];
            r[y * MW + x] = (float)c[0];
            g[y * MW + x] = (float)c[1];
            b[y * MW + x] = (float)c[2];
        }
    if (poison)
        g[5 * MW + 7] = NAN;
    irid_exr_header h;
    memset(&h, 0, sizeof h);
    h.display = h.data = irid_exr_box_size(MW, MH);
    irid_exr_channel ch[3] = {{"R", IRID_EXR_FLOAT, r}, {"G", IRID_EXR_FLOAT, g}, {"B", IRID_EXR_FLOAT, b}};
    if (drop_green)
        ch[1] = ch[2];
    irid_err err;
    if (!CHECK(irid_exr_write(path, &h, ch, drop_green ? 2 : 3, &err) == 0, "write %s: %s", path, err.msg))
        exit(1);
}

static void write_scene(const char *path, const char *map, const double at[3], const double up[3])
{
    const char *src = getenv("IRID_SOURCE_DIR");
    FILE *f = fopen(path, "w");
    if (!CHECK(f != NULL, "write %s", path))
        exit(1);
    /* a tiny plate far below, out of every view */
    fprintf(f,
            "{\"camera\": {\"from\": [0, 0, 0], \"at\": [%.9f, %.9f, %.9f], \"up\": [%.9f, %.9f, %.9f], "
            "\"fov_deg\": 1, \"width\": 4, \"height\": 4},\n"
            " \"environment\": {\"map\": \"%s\", \"map_intensity\": 1.5, \"up\": [%g, %g, %g]},\n"
            " \"objects\": [{\"patches\": \"%s/scenes/patches/plate.bpt\",\n"
            "   \"transform\": {\"translate\": [0, -1000, 0], \"scale\": 0.01},\n"
            "   \"material\": {\"stack\": \"preset:nacre\"}}],\n"
            " \"render\": {\"spp\": 64, \"wavelengths\": 32, \"max_depth\": 1, \"tile\": 4}}\n",
            at[0], at[1], at[2], fabs(at[1]) > 0.9 ? 1.0 : 0.0, fabs(at[1]) > 0.9 ? 0.0 : 1.0, 0.0, map, up[0],
            up[1], up[2], src ? src : ".");
    fclose(f);
}

/* Render scene path; the mean linear sRGB, or -1 with err on failure. */
static int render(irid_cl *cl, const char *path, double rgb[3], irid_err *err)
{
    irid_scene sc;
    if (irid_scene_load(path, &sc, err) != 0)
        return -1;
    irid_render_job job;
    int rc = irid_render_job_from_scene(&sc, &job, err);
    float xyz[3 * 16];
    irid_render_stats st;
    if (rc == 0)
        rc = irid_render_run(cl, &job, xyz, &st, err);
    if (rc == 0) {
        double m[3] = {0, 0, 0};
        for (int i = 0; i < 16; i++)
            for (int c = 0; c < 3; c++)
                m[c] += xyz[3 * i + c] / 16.0;
        irid_xyz_to_linear_srgb(m, rgb);
    }
    irid_render_job_free(&job);
    irid_scene_free(&sc);
    return rc;
}

static void uplift_host(void)
{
    double worst = 0, worst_grey = 0, K[3][3];
    irid_env_uplift_matrix(K);
    for (int t = 0; t < 12; t++) {
        const double *c = cells[t / 4 % 2][t % 4];
        double rgb[3] = {c[0], c[1], c[2]}, xyz[3] = {0, 0, 0}, ysum = 0, out[3];
        for (int i = 0; i <= 400; i++) {
            double l = 380 + i, cmf[3];
            irid_cmf(l, cmf);
            double L = irid_env_uplift_radiance(K, rgb, l);
            for (int k = 0; k < 3; k++)
                xyz[k] += cmf[k] * L;
            ysum += cmf[1] * irid_d65(l) / 100.0;
        }
        for (int k = 0; k < 3; k++)
            xyz[k] /= ysum;
        irid_xyz_to_linear_srgb(xyz, out);
        for (int k = 0; k < 3; k++)
            worst = fmax(worst, fabs(out[k] - rgb[k]));
    }
    for (int i = 0; i <= 40; i++) {
        double l = 380 + 10 * i, g[3] = {0.4, 0.4, 0.4};
        worst_grey = fmax(worst_grey, fabs(irid_env_uplift_radiance(K, g, l) - 0.4 * irid_d65(l) / 100.0) /
                                          (0.4 * irid_d65(l) / 100.0));
    }
    printf("uplift: colour round trip within %.2e, grey = D65 within %.2e (relative)\n", worst, worst_grey);
    CHECK(worst <= 1e-9, "uplift keeps the texel's colour (%.2e)", worst);
    CHECK(worst_grey <= 1e-3, "a grey texel is D65 times its value (%.2e)", worst_grey);
}

int main(void)
{
    irid_cl cl;
    th_open(&cl);
    uplift_host();
    char dir[] = "/tmp/irid-envmap-XXXXXX";
    if (!CHECK(mkdtemp(dir) != NULL, "mkdtemp"))
        return th_finish("test_render_envmap");
    char map[256], scene[256], bad[256];
    snprintf(map, sizeof map, "%s/map.exr", dir);
    snprintf(scene, sizeof scene, "%s/scene.json", dir);
    write_map(map, 0, 0);
    irid_env_map em;
    irid_err err;
    if (CHECK(irid_env_map_load(map, &em, &err) == 0, "load the map: %s", err.msg)) {
        CHECK(em.width == MW && em.height == MH && em.clipped == 0 && em.negative == 0,
              "the map: %d x %d, %d clipped, %d negative", em.width, em.height, em.clipped, em.negative);
        irid_env_map_free(&em);
    }
    double worst = 0;
    for (int pass = 0; pass < 2; pass++) { /* up = +y, then up = +z */
        for (int half = 0; half < 2; half++)
            for (int q = 0; q < 4; q++) {
                /* the centre of cell (q, half): u = (q + 0.5) / 4, 45 degrees above or below the horizon */
                double phi = 2 * PI * ((q + 0.5) / 4.0 - 0.5), el = half ? -PI / 4 : PI / 4;
                double m[3] = {cos(el) * sin(phi), sin(el), -cos(el) * cos(phi)};
                double at[3] = {m[0], m[1], m[2]}, up[3] = {0, 1, 0};
                if (pass == 1) { /* map (x, y, z) -> world (x, -z, y) */
                    at[0] = m[0], at[1] = -m[2], at[2] = m[1];
                    up[1] = 0, up[2] = 1;
                }
                write_scene(scene, map, at, up);
                double rgb[3];
                if (!CHECK(render(&cl, scene, rgb, &err) == 0, "render: %s", err.msg))
                    continue;
                double e = 0;
                for (int c = 0; c < 3; c++)
                    e = fmax(e, fabs(rgb[c] - 1.5 * cells[half][q][c]));
                worst = fmax(worst, e);
                printf("up %s, cell (%d, %s): rendered %.4f %.4f %.4f, map x 1.5 %.4f %.4f %.4f (diff %.2e)\n",
                       pass ? "+z" : "+y", q, half ? "lower" : "upper", rgb[0], rgb[1], rgb[2],
                       1.5 * cells[half][q][0], 1.5 * cells[half][q][1], 1.5 * cells[half][q][2], e);
                CHECK(e <= 1e-3, "map cell (%d, %d), up %s: the rendered colour is the texel's (%.2e)", q, half,
                      pass ? "+z" : "+y", e);
            }
    }
    printf("environment map: worst colour difference %.2e\n", worst);

    /* bad maps */
    for (int k = 0; k < 2; k++) {
        snprintf(bad, sizeof bad, "%s/bad%d.exr", dir, k);
        write_map(bad, k == 0, k == 1);
        double at[3] = {0, 0, -1}, up[3] = {0, 1, 0}, rgb[3];
        write_scene(scene, bad, at, up);
        int rc = render(&cl, scene, rgb, &err);
        printf("bad map %d: %s\n", k, rc ? err.msg : "(accepted)");
        CHECK(rc != 0 && strstr(err.msg, "environment.map") && strstr(err.msg, bad) &&
                  strstr(err.msg, k == 0 ? "non-finite" : "'G'"),
              "a map with %s is refused, naming the key and the file", k == 0 ? "a NaN" : "no G channel");
        unlink(bad);
    }
    unlink(map);
    unlink(scene);
    rmdir(dir);
    irid_cl_close(&cl);
    return th_finish("test_render_envmap");
}
