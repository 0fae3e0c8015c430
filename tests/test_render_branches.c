/* irid: test_render_branches -- the ways a path goes on from a hit whose
 * film both reflects and transmits into a base (render.branches;
 * kernels/render.cl render_tile): "split" (the default: both branches of the
 * first hit traced, each with its own weight, later hits as "probe"),
 * "probe" (one branch goes on, the other's ray traced as a shadow ray for
 * the light beyond it) and "one" (the path tracer as it was before either),
 * at the library level, on scenes/plates-uniform.json (Fig. 6(a): films over
 * black and diffuse bases and a clear slab, under a gradient sky) and
 * scenes/seashell.json (a nacre film over a white diffuse base inside a
 * concave valve), each small:
 *  - unbiased: at 256 spp the split and the probed renders' mean Y over the
 *    object's pixels are within 0.5% of a 1024-spp render that traces one
 *    branch per hit, and their mean CIEDE2000 against it is at most that of
 *    a 256-spp one-branch render with another seed plus 0.05 (they change
 *    the noise, not the image);
 *  - less noise, the error measure of issue 13: at 16 spp the probed
 *    render's mean CIEDE2000 over the object's pixels against that reference
 *    is below 0.8 times the one-branch render's (measured at 160x90 and
 *    160x120: plates 0.054 against 0.160, seashell 0.83 against 1.20 at
 *    16 spp; at this test's sizes over the object's pixels: plates 0.32
 *    against 0.96, seashell 2.97 against 4.18), and on the seashell, whose
 *    valve sees itself, the split render's is below 0.8 times the probed
 *    one's (320x240, 16 spp, over the frame: 0.52 against 0.83); on the
 *    plates, which see little of each other, it is at most 1.1 times it;
 *  - "one" is the old path tracer: its render and the probed one differ
 *    (the check can fail), and a scene without an environment or rect light
 *    (nothing to probe) renders bit for bit the same either way;
 *  - a rect light seen in a mirror-like film through the probe with a wall
 *    behind it (rect lights are not geometry: the probe's ray escapes to
 *    the light when nothing lies before it): the probed frame's mean Y is
 *    within 1% of the one-branch frame's, and so is the mean over the
 *    pixels that mirror the light (1024 spp each, other seeds; measured
 *    0.998 at 2048 spp; 0.25 there, 0.53 over the frame, when the wall
 *    hid the light from the probe);
 *  - shadow rays (the probe's, the lights'; scene_occluded, the any-hit
 *    search of kernels/bezier_intersect.h irid_bz_occluded): on 4000 rays
 *    from points around and inside the seashell in random directions, a ray
 *    whose nearest hit (render_probe, the nearest-hit search) is at t is
 *    occluded up to 1.02 t and not up to 0.98 t, and a ray that misses is not
 *    occluded up to 1e30. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "colour/spectrum.h"
#include "harness.h"
#include "render_helpers.h"
#include "render/render.h"
#include "render/render_scene.h"
#include "scene/scene.h"

static const char *const mode_name[] = {"split", "probe", "one"};

/* A nacre plate (white base, mirror-like film) that mirrors a rect light,
 * with a wall behind the light and no environment. */
static const char rect_scene[] =
    "{\"camera\": {\"from\": [0, -2, 2], \"at\": [0, 0, 0], \"up\": [0, 0, 1], \"fov_deg\": 50,"
    " \"width\": 32, \"height\": 24},\n"
    " \"lights\": [{\"type\": \"rect\", \"corner\": [-1.5, 1.8, 1.2], \"edge_u\": [3, 0, 0], "
    "\"edge_v\": [0, 0.4, 1.2], \"spectrum\": \"d65\", \"intensity\": 2}],\n"
    " \"objects\": [{\"patches\": {\"patches\": [{\"degree\": [1, 1], \"points\": "
    "[[-1, -1, 0], [-1, 1, 0], [1, -1, 0], [1, 1, 0]]}]},\n"
    "   \"material\": {\"stack\": \"preset:nacre\", \"base\": {\"type\": \"diffuse\", \"albedo\": "
    "{\"constant\": 0.85}}}},\n"
    "  {\"patches\": {\"patches\": [{\"degree\": [1, 1], \"points\": "
    "[[-6, 4, -1], [-6, 4, 6], [6, 4, -1], [6, 4, 6]]}]},\n"
    "   \"material\": {\"stack\": \"preset:nacre\", \"base\": {\"type\": \"diffuse\", \"albedo\": "
    "{\"constant\": 0.5}}}}],\n"
    " \"render\": {\"spp\": 1024, \"wavelengths\": 16, \"max_depth\": 3, \"seed\": 5}}\n";

static int render_rect(irid_cl *cl, irid_branches mode, unsigned seed_xor, float *acc)
{
    irid_err err;
    irid_scene sc;
    if (!CHECK(irid_scene_parse(rect_scene, "rect.json", NULL, &sc, &err) == 0, "rect.json: %s", err.msg))
        return -1;
    sc.render.branches = mode;
    sc.render.seed ^= seed_xor;
    char what[64];
    snprintf(what, sizeof what, "rect.json (branches %s)", mode_name[mode]);
    return th_render_scene(cl, &sc, NULL, acc, NULL, what);
}

typedef struct setup {
    const char *file;
    int w, h;
    int sees_itself; /* light comes back from the object's other surfaces */
} setup;

static int render(irid_cl *cl, const char *path, int w, int h, int spp, unsigned seed_xor, irid_branches mode,
                  int no_env, float *acc)
{
    irid_scene sc;
    if (th_scene_load(path, w, h, spp, seed_xor, &sc) != 0)
        return -1;
    sc.render.branches = mode;
    if (no_env)
        sc.environment.intensity = 0;
    char what[1200];
    snprintf(what, sizeof what, "%s (spp %d, branches %s)", path, spp, mode_name[mode]);
    return th_render_scene(cl, &sc, NULL, acc, NULL, what);
}

static void scene_case(irid_cl *cl, const setup *s, const double white[3])
{
    const char *src = getenv("IRID_SOURCE_DIR");
    char path[1024];
    snprintf(path, sizeof path, "%s/scenes/%s", src ? src : ".", s->file);
    const int npix = s->w * s->h;
    enum { REF = 1024, MID = 256, LOW = 16, NM = 3 };
    /* [mode]: split, probe, one (irid_branches order) */
    float *ref = calloc(4 * (size_t)npix, sizeof(float)), *mid[NM], *low[NM];
    unsigned char *obj = calloc((size_t)npix, 1);
    int ok = ref && obj;
    for (int m = 0; m < NM; m++) {
        mid[m] = calloc(4 * (size_t)npix, sizeof(float));
        low[m] = calloc(4 * (size_t)npix, sizeof(float));
        ok = ok && mid[m] && low[m];
    }
    if (!ok) {
        CHECK(0, "out of memory");
        goto done;
    }
    if (render(cl, path, s->w, s->h, REF, 0x5eed0001u, IRID_BRANCHES_ONE, 0, ref) != 0)
        goto done;
    for (int m = 0; m < NM; m++)
        if (render(cl, path, s->w, s->h, MID, 0x5eed0002u + (unsigned)m, (irid_branches)m, 0, mid[m]) != 0 ||
            render(cl, path, s->w, s->h, LOW, 0, (irid_branches)m, 0, low[m]) != 0)
            goto done;
    /* the object's pixels: those whose reference differs from the top-left
     * pixel's (the sky there) by CIEDE2000 > 0.5 */
    double corner[3];
    th_pixel_xyz(ref, corner);
    int nobj = 0;
    for (int i = 0; i < npix; i++) {
        double a[3];
        th_pixel_xyz(ref + 4 * i, a);
        obj[i] = irid_ciede2000_xyz(a, corner, white) > 0.5;
        nobj += obj[i];
    }
    CHECK(nobj > npix / 10, "%s: the object covers part of the frame (%d of %d pixels)", s->file, nobj, npix);
    double y_ref = th_mean_y(ref, obj, npix), y[NM], e_mid[NM], e_low[NM];
    for (int m = 0; m < NM; m++) {
        y[m] = th_mean_y(mid[m], obj, npix);
        e_mid[m] = th_mean_de(mid[m], ref, obj, npix, white);
        e_low[m] = th_mean_de(low[m], ref, obj, npix, white);
        printf("%s (%dx%d, %d object pixels), branches %s: mean Y %.6f at %d spp against the one-branch %d-spp "
               "reference's %.6f (%+.3f%%); mean CIEDE2000 %.4f at %d spp, %.4f at %d spp\n",
               s->file, s->w, s->h, nobj, mode_name[m], y[m], MID, REF, y_ref, 100 * (y[m] / y_ref - 1), e_mid[m],
               MID, e_low[m], LOW);
    }
    const int one = IRID_BRANCHES_ONE, probe = IRID_BRANCHES_PROBE, split = IRID_BRANCHES_SPLIT;
    for (int m = split; m <= probe; m++) {
        CHECK(fabs(y[m] / y_ref - 1) < 0.005, "%s: the %s render's mean Y is within 0.5%% of the one-branch "
                                              "reference (%.6f against %.6f)", s->file, mode_name[m], y[m], y_ref);
        CHECK(e_mid[m] <= e_mid[one] + 0.05, "%s: at %d spp the %s render is no farther from the reference than "
                                            "a one-branch render with another seed, +0.05 (%.4f against %.4f)",
              s->file, MID, mode_name[m], e_mid[m], e_mid[one]);
        CHECK(memcmp(low[m], low[one], sizeof(float) * 4 * (size_t)npix) != 0,
              "%s: the %s and one-branch renders differ", s->file, mode_name[m]);
    }
    CHECK(e_low[probe] < 0.8 * e_low[one], "%s: at %d spp the probe lowers the mean CIEDE2000 below 0.8 times the "
                                           "one-branch render's (%.4f against %.4f)", s->file, LOW, e_low[probe],
          e_low[one]);
    if (s->sees_itself)
        CHECK(e_low[split] < 0.8 * e_low[probe], "%s: at %d spp the split lowers the mean CIEDE2000 below 0.8 "
                                                 "times the probed render's (%.4f against %.4f)", s->file, LOW,
              e_low[split], e_low[probe]);
    else
        CHECK(e_low[split] <= 1.1 * e_low[probe], "%s: at %d spp the split render's mean CIEDE2000 is at most 1.1 "
                                                  "times the probed one's (%.4f against %.4f)", s->file, LOW,
              e_low[split], e_low[probe]);
done:
    free(ref);
    for (int m = 0; m < NM; m++) {
        free(mid[m]);
        free(low[m]);
    }
    free(obj);
}

int main(void)
{
    irid_cl cl;
    th_open(&cl);
    double white[3];
    irid_d65_white_xyz(white);
    static const setup cases[] = {{"plates-uniform.json", 64, 36, 0}, {"seashell.json", 48, 36, 1}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++)
        scene_case(&cl, &cases[k], white);

    /* nothing to probe without an environment (the seashell's sphere light
     * alone): the same render either way, bit for bit */
    {
        const char *src = getenv("IRID_SOURCE_DIR");
        char path[1024];
        snprintf(path, sizeof path, "%s/scenes/seashell.json", src ? src : ".");
        enum { W = 24, H = 18 };
        float *a = calloc(4 * W * H, sizeof(float)), *b = calloc(4 * W * H, sizeof(float));
        if (a && b && render(&cl, path, W, H, 4, 0, IRID_BRANCHES_PROBE, 1, a) == 0 &&
            render(&cl, path, W, H, 4, 0, IRID_BRANCHES_ONE, 1, b) == 0)
            CHECK(memcmp(a, b, sizeof(float) * 4 * W * H) == 0,
                  "without an environment the probed and one-branch renders are bit-identical");
        free(a);
        free(b);
    }
    /* a rect light in a mirror, with a wall behind it: the split and the
     * probed frames against the one-branch frame */
    {
        enum { N = 32 * 24 };
        float *a = calloc(4 * N, sizeof(float)), *b = calloc(4 * N, sizeof(float));
        if (a && b && render_rect(&cl, IRID_BRANCHES_ONE, 0x22u, b) == 0) {
            for (int mode = IRID_BRANCHES_SPLIT; mode <= IRID_BRANCHES_PROBE; mode++) {
                if (render_rect(&cl, (irid_branches)mode, 0x11u + (unsigned)mode, a) != 0)
                    continue;
                double ya = 0, yb = 0, la = 0, lb = 0;
                int nl = 0;
                for (int i = 0; i < N; i++) {
                    double pa = a[4 * i + 1] / a[4 * i + 3], pb = b[4 * i + 1] / b[4 * i + 3];
                    ya += pa / N;
                    yb += pb / N;
                    if (pb > 0.2) { /* the pixels that mirror the light */
                        la += pa;
                        lb += pb;
                        nl++;
                    }
                }
                printf("rect light in a mirror: mean Y %s %.5f, one branch %.5f; over the %d pixels that mirror "
                       "the light: %.5f, %.5f\n", mode_name[mode], ya, yb, nl, nl ? la / nl : 0.0,
                       nl ? lb / nl : 0.0);
                CHECK(nl > 10, "some pixels mirror the light (%d)", nl);
                CHECK(fabs(ya / yb - 1) < 0.01, "the %s frame's mean Y within 1%% of one branch's (%.5f, %.5f)",
                      mode_name[mode], ya, yb);
                CHECK(nl > 0 && fabs(la / lb - 1) < 0.01, "%s: over the mirrored light within 1%% (%.5f, %.5f)",
                      mode_name[mode], nl ? la / nl : 0.0, nl ? lb / nl : 0.0);
            }
        }
        free(a);
        free(b);
    }

    /* shadow rays against the nearest hits */
    {
        const char *src = getenv("IRID_SOURCE_DIR");
        char path[1024];
        snprintf(path, sizeof path, "%s/scenes/seashell.json", src ? src : ".");
        irid_err err;
        irid_scene sc;
        irid_render_job job;
        enum { N = 4000 };
        float *rays = calloc(6 * N, sizeof(float)), *hits = calloc(8 * N, sizeof(float));
        float *sr = calloc(7 * 3 * N, sizeof(float)), *occ = calloc(3 * N, sizeof(float));
        if (rays && hits && sr && occ && CHECK(irid_scene_load(path, &sc, &err) == 0, "%s", err.msg)) {
            if (CHECK(irid_render_job_from_scene(&sc, &job, &err) == 0, "%s", err.msg)) {
                unsigned s = 12345u;
                for (int i = 0; i < N; i++) {
                    float q[6];
                    for (int c = 0; c < 6; c++) {
                        s = s * 1664525u + 1013904223u;
                        q[c] = (float)((s >> 8) * (1.0 / 16777216.0)) * 2.0f - 1.0f;
                    }
                    /* points in the valve's box (about [-1.2, 1.2] x [-0.7, 0.7] x [-0.6, 0.1]) */
                    rays[6 * i] = 1.2f * q[0];
                    rays[6 * i + 1] = 0.7f * q[1];
                    rays[6 * i + 2] = -0.25f + 0.35f * q[2];
                    rays[6 * i + 3] = q[3];
                    rays[6 * i + 4] = q[4];
                    rays[6 * i + 5] = q[5] + (q[3] == 0 && q[4] == 0 && q[5] == 0);
                }
                if (CHECK(irid_render_probe(&cl, &job, rays, N, hits, &err) == 0, "probe: %s", err.msg)) {
                    int nh = 0;
                    for (int i = 0; i < N; i++) {
                        float t = hits[8 * i];
                        nh += t > 0;
                        const float tm[3] = {t > 0 ? 0.98f * t : 1e30f, t > 0 ? 1.02f * t : 1e30f, 1e30f};
                        for (int k = 0; k < 3; k++) {
                            memcpy(sr + 7 * (3 * i + k), rays + 6 * i, sizeof(float) * 6);
                            sr[7 * (3 * i + k) + 6] = tm[k];
                        }
                    }
                    if (CHECK(irid_render_occluded(&cl, &job, sr, 3 * N, occ, &err) == 0, "occluded: %s",
                              err.msg)) {
                        int bad_below = 0, bad_above = 0, bad_miss = 0;
                        for (int i = 0; i < N; i++) {
                            if (hits[8 * i] > 0) {
                                bad_below += occ[3 * i] != 0.0f;
                                bad_above += occ[3 * i + 1] != 1.0f;
                            } else {
                                bad_miss += occ[3 * i] != 0.0f || occ[3 * i + 1] != 0.0f || occ[3 * i + 2] != 0.0f;
                            }
                        }
                        printf("shadow rays: %d of %d rays hit; occluded below 0.98 t: %d, not occluded up to "
                               "1.02 t: %d, misses occluded: %d\n",
                               nh, N, bad_below, bad_above, bad_miss);
                        CHECK(nh > N / 4 && nh < N, "both hits and misses among the rays (%d hits of %d)", nh, N);
                        CHECK(bad_below == 0, "no ray is occluded before its nearest hit (%d are)", bad_below);
                        CHECK(bad_above == 0, "every ray is occluded past its nearest hit (%d are not)", bad_above);
                        CHECK(bad_miss == 0, "no ray that misses is occluded (%d are)", bad_miss);
                    }
                }
                irid_render_job_free(&job);
            }
            irid_scene_free(&sc);
        }
        free(rays);
        free(hits);
        free(sr);
        free(occ);
    }
    return th_finish("test_render_branches");
}
