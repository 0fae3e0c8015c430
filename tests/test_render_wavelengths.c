/* irid: test_render_wavelengths -- the wavelengths' importance sampling
 * (render.wavelength_sampling "observer"; kernels/render.cl lam_sample,
 * host/render/render.c the density's CDF) against the default, uniform
 * stratified wavelengths:
 *  - unbiased: on scenes/plates-uniform.json at 48x27 (iridescent films under
 *    a sky), at 4 wavelengths and 256 spp, the observer-sampled frame's mean
 *    X, Y and Z are within 0.3% of a 32-wavelength, 256-spp render with
 *    uniform wavelengths, and so are the uniform 4-wavelength frame's;
 *  - where it pays: on scenes/seashell.json at 48x36 (nacre over a white
 *    base, whose light spans the spectrum), at 8 wavelengths and 16 spp, the
 *    observer-sampled frame's mean CIEDE2000 against a 32-wavelength, 256-spp
 *    reference is below 0.95 times the uniform one's (160x120: 1.087 against
 *    1.259).  At the default 32 wavelengths it does not pay, which is why it
 *    is not the default: 0.830 against 0.830 on the seashell, and 0.085
 *    against 0.054 on the plates at 160x90 and 8 spp, whose smooth sky is
 *    integrated almost exactly by evenly spaced wavelengths and gains noise
 *    from unequal weights (docs/renderer.md, "Per sample");
 *  - the features line names the sampling either way. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "colour/spectrum.h"
#include "harness.h"
#include "render_helpers.h"
#include "render/render.h"
#include "render/render_scene.h"
#include "scene/scene.h"

#define W 48
#define H 36
#define NPIX (W * H)

static int render(irid_cl *cl, const char *path, int h, int wavelengths, int spp, unsigned seed_xor, int observer,
                  float *acc, char *features, size_t fcap)
{
    irid_scene sc;
    if (th_scene_load(path, W, h, spp, seed_xor, &sc) != 0)
        return -1;
    sc.render.wavelengths = wavelengths;
    sc.render.lam_observer = observer;
    char what[64];
    snprintf(what, sizeof what, "(%d wavelengths, %s)", wavelengths, observer ? "observer" : "uniform");
    irid_render_stats st;
    int rc = th_render_scene(cl, &sc, NULL, acc, &st, what);
    if (rc == 0 && features)
        snprintf(features, fcap, "%s", st.features);
    return rc;
}

static void frame_mean(const float *a, int npix, double m[3])
{
    m[0] = m[1] = m[2] = 0;
    for (int i = 0; i < npix; i++) {
        double x[3];
        th_pixel_xyz(a + 4 * i, x);
        for (int c = 0; c < 3; c++)
            m[c] += x[c] / npix;
    }
}

int main(void)
{
    irid_cl cl;
    th_open(&cl);
    const char *src = getenv("IRID_SOURCE_DIR");
    char plates[1024], shell[1024], feat_o[4096] = "", feat_u[4096] = "";
    snprintf(plates, sizeof plates, "%s/scenes/plates-uniform.json", src ? src : ".");
    snprintf(shell, sizeof shell, "%s/scenes/seashell.json", src ? src : ".");
    double white[3];
    irid_d65_white_xyz(white);
    float *ref = calloc(4 * NPIX, sizeof(float)), *a = calloc(4 * NPIX, sizeof(float));
    float *b = calloc(4 * NPIX, sizeof(float));
    if (!ref || !a || !b)
        return th_finish("test_render_wavelengths");
    /* unbiased, on the plates (48 x 27) */
    const int hp = 27, np = W * hp;
    if (render(&cl, plates, hp, 32, 256, 0x5eed0001u, 0, ref, NULL, 0) == 0 &&
        render(&cl, plates, hp, 4, 256, 0x5eed0002u, 1, a, feat_o, sizeof feat_o) == 0 &&
        render(&cl, plates, hp, 4, 256, 0x5eed0003u, 0, b, feat_u, sizeof feat_u) == 0) {
        CHECK(strstr(feat_o, "importance-sampled by the CIE observer") != NULL,
              "\"observer\" samples the wavelengths by the observer (features: %s)", feat_o);
        CHECK(strstr(feat_u, "uniform over 380-780 nm") != NULL, "the default is uniform (features: %s)", feat_u);
        double mr[3], mo[3], mu[3];
        frame_mean(ref, np, mr);
        frame_mean(a, np, mo);
        frame_mean(b, np, mu);
        printf("plates-uniform %dx%d: mean XYZ, 32 wavelengths uniform 256 spp: %.5f %.5f %.5f; 4 wavelengths "
               "256 spp observer: %.5f %.5f %.5f, uniform: %.5f %.5f %.5f\n",
               W, hp, mr[0], mr[1], mr[2], mo[0], mo[1], mo[2], mu[0], mu[1], mu[2]);
        for (int c = 0; c < 3; c++) {
            CHECK(fabs(mo[c] / mr[c] - 1) < 0.003, "observer-sampled mean %c within 0.3%% (%.5f against %.5f)",
                  "XYZ"[c], mo[c], mr[c]);
            CHECK(fabs(mu[c] / mr[c] - 1) < 0.003, "uniform mean %c within 0.3%% (%.5f against %.5f)", "XYZ"[c],
                  mu[c], mr[c]);
        }
    }
    /* less noise at 8 wavelengths, on the seashell (48 x 36) */
    if (render(&cl, shell, H, 32, 256, 0x5eed0001u, 0, ref, NULL, 0) == 0 &&
        render(&cl, shell, H, 8, 16, 0, 1, a, NULL, 0) == 0 && render(&cl, shell, H, 8, 16, 0, 0, b, NULL, 0) == 0) {
        double e_o = th_mean_de(a, ref, NULL, NPIX, white), e_u = th_mean_de(b, ref, NULL, NPIX, white);
        printf("seashell %dx%d: mean CIEDE2000 at 8 wavelengths and 16 spp against 32 wavelengths at 256 spp: "
               "observer %.4f, uniform %.4f\n", W, H, e_o, e_u);
        CHECK(e_o < 0.95 * e_u, "observer sampling lowers the seashell's 8-wavelength error below 0.95 times "
                                "uniform's (%.4f against %.4f)", e_o, e_u);
    }
    free(ref);
    free(a);
    free(b);
    return th_finish("test_render_wavelengths");
}
