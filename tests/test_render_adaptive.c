/* irid: test_render_adaptive -- adaptive sampling (render.adaptive,
 * host/render/render.c region_tile) and the Sobol sampler's effect on error,
 * at the library level, on scenes/plates-fluctuated.json at 48x27 (plates
 * whose film varies over them, on a flat background):
 *  - counts: every pixel gets min_spp samples, then whole rounds
 *    (min_spp, 1.5x, ... up to spp); the flat background stops at min_spp and
 *    the plates' pixels get more; fewer samples in all than pixels x spp;
 *  - accuracy: against a 1024-spp reference (two other seeds), the adaptive
 *    render's mean CIEDE2000 over the plates' pixels is within 10% (+0.02) of
 *    the uniform render at the same spp: the pixels it stops early were
 *    converged; and the background pixels it stops at min_spp are within
 *    the error bound (CIEDE2000 0.5) of the reference (measured 0.1);
 *  - determinism: a crop of the adaptive render, and the render with another
 *    tile edge, give the full render's pixels bit for bit (a pixel's samples
 *    depend on its own sums only);
 *  - refusals: a sample range (--samples) and a resume are refused, naming
 *    render.adaptive;
 *  - the Sobol sampler against the independent one at 16 spp: lower mean
 *    CIEDE2000 over the plates against the same reference (the error measure
 *    of issue 13: at equal spp the new sampling's error is below the old). */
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
#define H 27
#define NPIX (W * H)

static int render(irid_cl *cl, const char *path, int spp, unsigned seed_xor, double adaptive, int min_spp,
                  int independent, int tile, const irid_render_region *crop, float *acc, long long *samples)
{
    irid_scene sc;
    if (th_scene_load(path, W, H, spp, seed_xor, &sc) != 0)
        return -1;
    sc.render.tile = tile;
    sc.render.adaptive_error = adaptive;
    sc.render.adaptive_min_spp = min_spp;
    sc.render.sampler = independent ? IRID_SAMPLER_INDEPENDENT : IRID_SAMPLER_SOBOL;
    char what[64];
    snprintf(what, sizeof what, "(spp %d, adaptive %g)", spp, adaptive);
    irid_render_stats st;
    int rc = th_render_scene(cl, &sc, crop, acc, &st, what);
    if (rc == 0 && samples)
        *samples = st.samples;
    return rc;
}

int main(void)
{
    irid_cl cl;
    th_open(&cl);
    const char *src = getenv("IRID_SOURCE_DIR");
    char path[1024];
    snprintf(path, sizeof path, "%s/scenes/plates-fluctuated.json", src ? src : ".");
    double white[3];
    irid_d65_white_xyz(white);
    enum { SPP = 64, MIN = 8, REF = 1024 };
    const double E = 0.5;
    float *ref = calloc(4 * NPIX, sizeof(float)), *half = calloc(4 * NPIX, sizeof(float));
    float *uni = calloc(4 * NPIX, sizeof(float)), *ada = calloc(4 * NPIX, sizeof(float));
    float *other = calloc(4 * NPIX, sizeof(float)), *bg = calloc(4 * NPIX, sizeof(float));
    unsigned char *obj = calloc(NPIX, 1);
    long long n_ada = 0, n_uni = 0;
    if (render(&cl, path, REF / 2, 0x5eed0001u, 0, MIN, 0, 64, NULL, ref, NULL) != 0 ||
        render(&cl, path, REF / 2, 0x5eed0002u, 0, MIN, 0, 64, NULL, half, NULL) != 0 ||
        render(&cl, path, SPP, 0, 0, MIN, 0, 64, NULL, uni, &n_uni) != 0 ||
        render(&cl, path, SPP, 0, E, MIN, 0, 64, NULL, ada, &n_ada) != 0)
        return th_finish("test_render_adaptive");
    for (int i = 0; i < 4 * NPIX; i++)
        ref[i] += half[i];

    /* the plates' pixels: those whose reference differs from the top-left
     * pixel's (the uniform background there) by CIEDE2000 > 0.5 */
    double corner[3];
    th_pixel_xyz(ref, corner);
    int nobj = 0, nbg = 0;
    for (int i = 0; i < NPIX; i++) {
        double a[3];
        th_pixel_xyz(ref + 4 * i, a);
        obj[i] = irid_ciede2000_xyz(a, corner, white) > 0.5;
        nobj += obj[i];
    }
    nbg = NPIX - nobj;
    CHECK(nobj > NPIX / 10 && nbg > NPIX / 10, "both plates and background in the frame (%d and %d pixels)",
          nobj, nbg);

    /* counts */
    int wrong_count = 0, bg_more = 0, obj_more = 0, bg_far = 0;
    double bg_worst = 0;
    for (int i = 0; i < NPIX; i++) {
        int n = (int)ada[4 * i + 3], ok = 0;
        for (int c = MIN; c <= SPP; c = c + (c / 2 / MIN * MIN > MIN ? c / 2 / MIN * MIN : MIN)) {
            ok |= n == (c < SPP ? c : SPP);
            if (c >= SPP)
                break;
        }
        ok |= n == SPP;
        wrong_count += !ok;
        if (obj[i])
            obj_more += n > MIN;
        else {
            bg_more += n > MIN;
            double a[3], b[3];
            th_pixel_xyz(ada + 4 * i, a);
            th_pixel_xyz(ref + 4 * i, b);
            double de = irid_ciede2000_xyz(a, b, white);
            bg_worst = fmax(bg_worst, de);
            bg_far += de > E;
        }
    }
    printf("adaptive (error %.2f, %d..%d spp): %.2f samples per pixel on average (uniform %d); %d of %d "
           "background pixels and %d of %d plate pixels past %d samples; background within %.4f of the "
           "reference\n",
           E, MIN, SPP, (double)n_ada / NPIX, SPP, bg_more, nbg, obj_more, nobj, MIN, bg_worst);
    CHECK(n_uni == (long long)NPIX * SPP, "the uniform render counts pixels x spp samples (%lld)", n_uni);
    CHECK(wrong_count == 0, "every pixel's count is a round's (%d are not)", wrong_count);
    CHECK(bg_more == 0, "the flat background stops at min_spp (%d pixels went on)", bg_more);
    CHECK(obj_more > nobj / 2, "most plate pixels get more than min_spp (%d of %d)", obj_more, nobj);
    CHECK(n_ada < (long long)NPIX * SPP * 3 / 4, "fewer samples than the uniform render (%lld of %lld)", n_ada,
          (long long)NPIX * SPP);
    CHECK(bg_far == 0, "the background pixels stopped early are within the error bound (CIEDE2000 %.2f) of "
                       "the reference (worst %.4f)", E, bg_worst);

    /* accuracy over the plates */
    double e_uni = th_mean_de(uni, ref, obj, NPIX, white), e_ada = th_mean_de(ada, ref, obj, NPIX, white);
    printf("mean CIEDE2000 over the plates against %d spp: uniform %d spp %.4f, adaptive %.4f\n", REF, SPP,
           e_uni, e_ada);
    CHECK(e_ada <= 1.1 * e_uni + 0.02, "adaptive within 10%% (+0.02) of uniform at the same spp (%.4f, %.4f)",
          e_ada, e_uni);

    /* determinism: a crop, and another tile edge */
    {
        irid_render_region c = {7, 31, 5, 22, 0, SPP};
        int cw = c.x1 - c.x0, diff = 0;
        if (render(&cl, path, SPP, 0, E, MIN, 0, 64, &c, other, NULL) == 0) {
            for (int y = c.y0; y < c.y1; y++)
                diff += memcmp(other + 4 * (size_t)(y - c.y0) * cw, ada + 4 * ((size_t)y * W + c.x0),
                               sizeof(float) * 4 * cw) != 0;
            CHECK(diff == 0, "a crop of the adaptive render is the full render's window bit for bit (%d rows "
                             "differ)", diff);
        }
        if (render(&cl, path, SPP, 0, E, MIN, 0, 8, NULL, other, NULL) == 0)
            CHECK(memcmp(other, ada, sizeof(float) * 4 * NPIX) == 0,
                  "8-pixel tiles give the 64-pixel tiles' adaptive render bit for bit");
    }

    /* refusals */
    {
        irid_err err;
        irid_scene sc;
        irid_render_job job;
        if (CHECK(irid_scene_load(path, &sc, &err) == 0, "%s", err.msg)) {
            sc.camera.width = W;
            sc.camera.height = H;
            sc.render.spp = SPP;
            sc.render.adaptive_error = E;
            if (CHECK(irid_render_job_from_scene(&sc, &job, &err) == 0, "%s", err.msg)) {
                irid_render_region r = irid_render_region_full(&job);
                irid_render_stats st;
                r.sample1 = SPP / 2;
                int rc = irid_render_run_region(&cl, 1, &job, &r, bg, &st, NULL, &err);
                CHECK(rc != 0 && strstr(err.msg, "render.adaptive") && strstr(err.msg, "--samples"),
                      "a sample range is refused with adaptive sampling (%s)", rc ? err.msg : "rendered");
                r.sample1 = SPP;
                memset(bg, 0, sizeof(float) * 4 * NPIX);
                rc = irid_render_run_region_resume(&cl, 1, &job, &r, bg, 1, &st, NULL, &err);
                CHECK(rc != 0 && strstr(err.msg, "render.adaptive") && strstr(err.msg, "resume"),
                      "a resume is refused with adaptive sampling (%s)", rc ? err.msg : "rendered");
                irid_render_job_free(&job);
            }
            irid_scene_free(&sc);
        }
    }

    /* Sobol against independent samples at 16 spp, the same reference */
    {
        if (render(&cl, path, 16, 0, 0, MIN, 0, 64, NULL, uni, NULL) == 0 &&
            render(&cl, path, 16, 0, 0, MIN, 1, 64, NULL, other, NULL) == 0) {
            double e_sob = th_mean_de(uni, ref, obj, NPIX, white), e_ind = th_mean_de(other, ref, obj, NPIX, white);
            printf("16 spp, mean CIEDE2000 over the plates: sobol %.4f, independent %.4f\n", e_sob, e_ind);
            CHECK(e_sob < e_ind, "the Sobol sampler's error is below the independent one's (%.4f, %.4f)", e_sob,
                  e_ind);
        }
    }
    free(ref);
    free(half);
    free(uni);
    free(ada);
    free(other);
    free(bg);
    free(obj);
    irid_cl_close(&cl);
    return th_finish("test_render_adaptive");
}
