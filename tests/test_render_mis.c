/* irid: test_render_mis -- multiple importance sampling of the lights that
 * rays can also meet (render.mis; kernels/render.cl render_tile: rect lights
 * and the sky's sun, their light samples weighted against the rough film's
 * GGX reflection by the power heuristic, with "all" the diffuse base's
 * cosine lobe too), at the library level on scenes/plates-studio.json
 * (three rect soft boxes over the Fig. 6(a) plates), small:
 *  - unbiased: with the plates' films made rough (GGX alpha 0.15), the
 *    "glossy" and "all" renders at 256 spp have a mean Y over the frame
 *    within 0.5% of a 1024-spp render by light samples alone ("off", another
 *    seed), and a mean CIEDE2000 against it at most that of a 256-spp "off"
 *    render with another seed plus 0.02;
 *  - less noise where the lobe is glossy: at 16 spp the "glossy" render's
 *    mean CIEDE2000 against that reference is below 0.95 times the "off"
 *    render's (measured at 160x90 over seeds 1-3: 0.635 against 0.731; "all"
 *    0.660, the diffuse lobe's rays adding noise);
 *  - nothing to weigh where no lobe is glossy: the scene as it is (mirror
 *    films) renders bit for bit the same with "glossy" and "off" (the diffuse
 *    base keeps its light samples alone, docs/renderer.md), and differently
 *    with "all" (the check can fail). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "colour/spectrum.h"
#include "harness.h"
#include "render_helpers.h"
#include "render/render.h"
#include "render/render_scene.h"
#include "scene/scene.h"

enum { W = 64, H = 36, NPIX = W * H };
static const char *const mode_name[] = {"glossy", "all", "off"};

static int render(irid_cl *cl, const char *path, int spp, unsigned seed_xor, int mis, double rough, float *acc)
{
    irid_scene sc;
    if (th_scene_load(path, W, H, spp, seed_xor, &sc) != 0)
        return -1;
    sc.render.mis = mis;
    for (int k = 0; k < sc.nobjects; k++)
        if (rough > 0)
            sc.objects[k].material.roughness = rough;
    char what[128];
    snprintf(what, sizeof what, "%s (spp %d, mis %s)", path, spp, mode_name[mis]);
    return th_render_scene(cl, &sc, NULL, acc, NULL, what);
}

int main(void)
{
    irid_cl cl;
    th_open(&cl);
    double white[3];
    irid_d65_white_xyz(white);
    const char *src = getenv("IRID_SOURCE_DIR");
    char path[1024];
    snprintf(path, sizeof path, "%s/scenes/plates-studio.json", src ? src : ".");
    enum { REF = 1024, MID = 256, LOW = 16, NM = 3, OFF = 2 };
    const double rough = 0.15;
    float *ref = calloc(4 * NPIX, sizeof(float)), *mid[NM], *low[NM];
    int ok = ref != NULL;
    for (int m = 0; m < NM; m++) {
        mid[m] = calloc(4 * NPIX, sizeof(float));
        low[m] = calloc(4 * NPIX, sizeof(float));
        ok = ok && mid[m] && low[m];
    }
    if (!CHECK(ok, "out of memory"))
        goto done;
    if (render(&cl, path, REF, 0x5eed0101u, OFF, rough, ref) != 0)
        goto done;
    for (int m = 0; m < NM; m++)
        if (render(&cl, path, MID, 0x5eed0102u + (unsigned)m, m, rough, mid[m]) != 0 ||
            render(&cl, path, LOW, 0, m, rough, low[m]) != 0)
            goto done;
    double y_ref = th_mean_y(ref, NULL, NPIX), e_mid[NM], e_low[NM];
    for (int m = 0; m < NM; m++) {
        e_mid[m] = th_mean_de(mid[m], ref, NULL, NPIX, white);
        e_low[m] = th_mean_de(low[m], ref, NULL, NPIX, white);
    }
    for (int m = 0; m < NM; m++) {
        double y = th_mean_y(mid[m], NULL, NPIX);
        printf("plates-studio, films at GGX alpha %.2f (%dx%d), mis %s: mean Y %.6f at %d spp against %.6f "
               "(%+.3f%%); mean CIEDE2000 %.4f at %d spp, %.4f at %d spp\n",
               rough, W, H, mode_name[m], y, MID, y_ref, 100 * (y / y_ref - 1), e_mid[m], MID, e_low[m], LOW);
        if (m != OFF) {
            CHECK(fabs(y / y_ref - 1) < 0.005, "mis %s: mean Y within 0.5%% of the light-sample reference (%.6f "
                                               "against %.6f)", mode_name[m], y, y_ref);
            CHECK(e_mid[m] <= e_mid[OFF] + 0.02, "mis %s: at %d spp no farther from the reference than a "
                                                 "light-sample render with another seed, +0.02 (%.4f against %.4f)",
                  mode_name[m], MID, e_mid[m], e_mid[OFF]);
        }
    }
    CHECK(e_low[0] < 0.95 * e_low[OFF], "mis glossy: at %d spp below 0.95 times the light samples' mean CIEDE2000 "
                                        "(%.4f against %.4f)", LOW, e_low[0], e_low[OFF]);

    /* the plates as they are (mirror films): nothing glossy to weigh */
    if (render(&cl, path, LOW, 0, 0, 0, low[0]) == 0 && render(&cl, path, LOW, 0, OFF, 0, low[OFF]) == 0 &&
        render(&cl, path, LOW, 0, 1, 0, low[1]) == 0) {
        CHECK(memcmp(low[0], low[OFF], sizeof(float) * 4 * NPIX) == 0,
              "mirror films: mis glossy and off render bit for bit the same");
        CHECK(memcmp(low[1], low[OFF], sizeof(float) * 4 * NPIX) != 0,
              "mirror films over a diffuse base: mis all differs from off");
    }
done:
    free(ref);
    for (int m = 0; m < NM; m++) {
        free(mid[m]);
        free(low[m]);
    }
    return th_finish("test_render_mis");
}
