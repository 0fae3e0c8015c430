/* irid: test_scene_beetle -- scenes/beetle.json's elytra (issue 16: the band
 * is a lengthwise stripe, the elytra read green).
 *
 * 1. The thickness band of eqs. 22-23, on a render of the scene at 128x96, 16
 *    samples, with the film made mirror-like, the light removed and the
 *    shape modulation switched off (its grooves put many normals into one
 *    pixel), so that each pixel shows R(theta) times the sky:
 *    - the pixels whose closest elytron parameter u lies in [0.65, 0.75] have
 *      the colour of the elytra's own stack (scenes/stacks/buprestid-green.json)
 *      with every layer 10 nm thicker at
 *      their own viewing angle (CIEDE2000 < 3 for 80% of them; the rest sit
 *      on steep flanks, where a pixel averages very different normals), and
 *      clearly not that of the unshifted stack;
 *    - the other way round, the elytra pixels whose colour is the thickened
 *      stack's (within 3, and nearer it than the unshifted stack) have u in
 *      the band's [0.6, 0.8] (90% of them: a pixel whose centre ray lands
 *      just outside the band still averages some of it);
 *    - the band is a stripe ALONG each elytron: on each side of the suture
 *      its pixels' hit points span at least 70% of the length (in y) that
 *      the elytron's own pixels span.  The earlier elytra (strips whose u ran
 *      along the body) put a belt across it: 11%, which fails.
 * 2. The scene as it is (light, grooves, rough film) at 96x72 and 16 samples:
 *    the mean colour of the elytra's pixels off the band (u outside [0.55,
 *    0.85]) has a CIELAB hue (D65 white) of 120 to 160 degrees: green.
 * 3. Issue 12's near-black speckle: at 120x90 and 4 samples, the share of the
 *    elytra's pixels darker than a tenth of their median Y, marched as the
 *    scene is, is at most 1 percentage point above the same share with the
 *    hypertexture removed (0.27% against 0.07%; the earlier long strips,
 *    narrower than the softness so that the closest patch flipped between
 *    them, give 1.62% and fail). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "ref/render_predict.h"
#include "render/render_scene.h"
#include "colour/spectrum.h"

#define W 128
#define H 96
#define HW 96
#define HH 72

/* One render of the scene at w x h and spp, and a probe of its camera rays
 * with the same job: xyz 3 floats a pixel, rays 6, out 8 (render.h
 * irid_render_probe). */
enum shot_kind {
    AS_IS,     /* the scene as it is */
    SMOOTH,    /* the hypertexture removed: the patches intersected exactly */
    MIRROR     /* SMOOTH, no light and roughness 0: each pixel R(theta) x the sky */
};
typedef struct shot {
    irid_scene sc;
    irid_render_job job;
    int w, h, loaded, jobbed;
    float *xyz, *rays, *out;
} shot;

static int shot_render(irid_cl *cl, const char *path, int w, int h, int spp, enum shot_kind kind, shot *s,
                       irid_err *err)
{
    memset(s, 0, sizeof *s);
    if (irid_scene_load(path, &s->sc, err) != 0)
        return -1;
    s->loaded = 1;
    s->w = s->sc.camera.width = w;
    s->h = s->sc.camera.height = h;
    s->sc.render.spp = spp;
    if (kind == MIRROR)
        s->sc.nlights = 0;
    for (int o = 0; o < s->sc.nobjects; o++) {
        if (kind != AS_IS)
            s->sc.objects[o].hypertexture.enabled = 0;
        if (kind == MIRROR)
            s->sc.objects[o].material.roughness = 0;
    }
    s->xyz = malloc(sizeof(float) * 3 * w * h);
    s->rays = malloc(sizeof(float) * 6 * w * h);
    s->out = malloc(sizeof(float) * 8 * w * h);
    if (!s->xyz || !s->rays || !s->out)
        return irid_fail(err, "out of memory");
    irid_render_stats st;
    if (irid_render_job_from_scene(&s->sc, &s->job, err) != 0)
        return -1;
    s->jobbed = 1;
    if (irid_render_run(cl, &s->job, s->xyz, &st, err) != 0)
        return -1;
    rp_camera_rays(&s->sc, w, h, s->rays);
    return irid_render_probe(cl, &s->job, s->rays, w * h, s->out, err);
}

static void shot_free(shot *s)
{
    free(s->xyz);
    free(s->rays);
    free(s->out);
    if (s->jobbed)
        irid_render_job_free(&s->job);
    if (s->loaded)
        irid_scene_free(&s->sc);
}

/* The elytra's mean colour off the band in the scene as it is (part 2). */
static void check_hue(irid_cl *cl, const char *path)
{
    irid_err err;
    shot sh;
    int rc = shot_render(cl, path, HW, HH, 16, AS_IS, &sh, &err);
    const float *xyz = sh.xyz, *out = sh.out;
    if (CHECK(rc == 0, "beetle renders as it is: %s", rc ? err.msg : "")) {
        double sum[3] = {0, 0, 0}, white[3], lab[3];
        int n = 0;
        for (int i = 0; i < HW * HH; i++) {
            const float *o = out + 8 * i;
            if (o[0] < 0 || (int)o[4] != 0 || (o[5] >= 0.55f && o[5] <= 0.85f))
                continue;
            for (int k = 0; k < 3; k++)
                sum[k] += xyz[3 * i + k];
            n++;
        }
        irid_d65_white_xyz(white);
        for (int k = 0; k < 3; k++)
            sum[k] /= n > 0 ? n : 1;
        irid_xyz_to_lab(sum, white, lab);
        double hue = atan2(lab[2], lab[1]) * (180 / 3.14159265358979323846);
        if (hue < 0)
            hue += 360;
        printf("elytra off the band: %d pixels, mean XYZ %.4f %.4f %.4f, CIELAB L %.1f a %.1f b %.1f, "
               "hue %.1f deg\n",
               n, sum[0], sum[1], sum[2], lab[0], lab[1], lab[2], hue);
        CHECK(n >= 200, "the elytra cover pixels (%d)", n);
        CHECK(hue >= 120 && hue <= 160, "the elytra's mean hue is green, 120-160 degrees (%.1f)", hue);
    }
    shot_free(&sh);
}

/* Part 3: the share of the elytra's pixels that are near-black (Y below a
 * tenth of the elytra's median Y) at 120x90 and 4 samples, the scene as it
 * is (marched, grooves) against the same with the hypertexture removed (the
 * smooth patches, intersected exactly). */
static int cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

static double dark_share(irid_cl *cl, const char *path, int marched, int *npix)
{
    enum { SW = 120, SH = 90 };
    irid_err err;
    shot sh;
    *npix = 0;
    int rc = shot_render(cl, path, SW, SH, 4, marched ? AS_IS : SMOOTH, &sh, &err);
    const float *xyz = sh.xyz, *out = sh.out;
    float *ys = malloc(sizeof(float) * SW * SH);
    double share = -1;
    if (CHECK(rc == 0 && ys, "beetle renders (%s): %s", marched ? "marched" : "exact", rc ? err.msg : "")) {
        int n = 0;
        for (int i = 0; i < SW * SH; i++)
            if (out[8 * i] >= 0 && (int)out[8 * i + 4] == 0)
                ys[n++] = xyz[3 * i + 1];
        if (n > 0) {
            qsort(ys, (size_t)n, sizeof *ys, cmp_float);
            float med = ys[n / 2];
            int dark = 0;
            for (int k = 0; k < n; k++)
                dark += ys[k] < 0.1f * med;
            share = (double)dark / n;
            printf("%s: %d elytra pixels, median Y %.4f, %d near-black (%.2f%%)\n",
                   marched ? "marched" : "exact, no hypertexture", n, med, dark, 100 * share);
        }
        *npix = n;
    }
    free(ys);
    shot_free(&sh);
    return share;
}

static void check_speckle(irid_cl *cl, const char *path)
{
    int nm, ne;
    double m = dark_share(cl, path, 1, &nm), e = dark_share(cl, path, 0, &ne);
    CHECK(nm > 500 && ne > 500, "the elytra cover pixels (%d marched, %d exact)", nm, ne);
    CHECK(m >= 0 && e >= 0 && m <= e + 0.01,
          "the marched elytra have at most 1 point more near-black pixels than the smooth ones "
          "(%.2f%% against %.2f%%)", 100 * m, 100 * e);
}

int main(void)
{
    irid_cl cl;
    th_open(&cl);
    const char *src = getenv("IRID_SOURCE_DIR");
    char path[1024];
    snprintf(path, sizeof path, "%s/scenes/beetle.json", src ? src : ".");
    irid_err err;
    shot sh;
    int rc = shot_render(&cl, path, W, H, 16, MIRROR, &sh, &err);
    const irid_scene *scp = &sh.sc;
    const float *xyz = sh.xyz, *rays = sh.rays, *out = sh.out;
    if (CHECK(rc == 0, "beetle renders: %s", rc ? err.msg : "")) {
        /* the elytra's own stack (a preset or a stack file), and the same
         * with every layer 10 nm thicker: the band's top */
        irid_stack base, shifted;
        const char *ss = scp->objects[0].material.stack_source;
        int ok = strncmp(ss, "preset:", 7) == 0
                     ? irid_stack_preset(ss + 7, &base, &err) == 0 &&
                           irid_stack_preset(ss + 7, &shifted, &err) == 0
                     : irid_stack_load(ss, &base, &err) == 0 && irid_stack_load(ss, &shifted, &err) == 0;
        if (!CHECK(ok, "the elytra's stack %s loads: %s", ss, err.msg)) {
            shot_free(&sh);
            irid_cl_close(&cl);
            return th_finish("test_scene_beetle");
        }
        irid_stack_thicken(&shifted, 10.0);
        double white[3];
        irid_d65_white_xyz(white);
        int n = 0, close_shift = 0, close_base = 0, like_shift = 0, like_in_band = 0;
        /* y extents (hit points) of each elytron (x < 0, x > 0), of its
         * pixels and of its band-coloured pixels */
        double ylo[2] = {1e9, 1e9}, yhi[2] = {-1e9, -1e9}, blo[2] = {1e9, 1e9}, bhi[2] = {-1e9, -1e9};
        for (int i = 0; i < W * H; i++) {
            const float *o = out + 8 * i, *r = rays + 6 * i, *d = r + 3;
            if (o[0] < 0 || (int)o[4] != 0)
                continue;
            double nn[3] = {o[1], o[2], o[3]}, dn = d[0] * nn[0] + d[1] * nn[1] + d[2] * nn[2];
            if (dn > 0) {
                for (int k = 0; k < 3; k++)
                    nn[k] = -nn[k];
                dn = -dn;
            }
            double px = r[0] + o[0] * d[0], py = r[1] + o[0] * d[1];
            int side = px > 0;
            double refl[3] = {d[0] - 2 * dn * nn[0], d[1] - 2 * dn * nn[1], d[2] - 2 * dn * nn[2]};
            double got[3] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]}, ws[3], wb[3];
            rp_mirror_colour(&shifted, -dn, refl, scp->environment.up, ws);
            rp_mirror_colour(&base, -dn, refl, scp->environment.up, wb);
            double es = irid_ciede2000_xyz(got, ws, white), eb = irid_ciede2000_xyz(got, wb, white);
            ylo[side] = fmin(ylo[side], py);
            yhi[side] = fmax(yhi[side], py);
            if (es < 3 && es < eb) {
                like_shift++;
                if (o[5] >= 0.6f && o[5] <= 0.8f) {
                    like_in_band++;
                    blo[side] = fmin(blo[side], py);
                    bhi[side] = fmax(bhi[side], py);
                }
            }
            if (o[5] < 0.65f || o[5] > 0.75f)
                continue;
            close_shift += es < 3;
            close_base += eb < 3 && es >= eb;
            n++;
        }
        printf("band pixels (u in [0.65, 0.75]): %d; within CIEDE2000 3 of the +10 nm stack: %d; "
               "closer to the unshifted stack: %d\n",
               n, close_shift, close_base);
        printf("pixels coloured like the +10 nm stack: %d, with u in [0.6, 0.8]: %d\n", like_shift,
               like_in_band);
        CHECK(n >= 30, "the band covers pixels (%d)", n);
        CHECK(close_shift >= 0.8 * n, "80%% of band pixels have the +10 nm stack's colour (%d of %d)",
              close_shift, n);
        CHECK(close_base < 0.1 * n, "few band pixels look like the unshifted stack (%d of %d)",
              close_base, n);
        CHECK(like_in_band >= 0.9 * like_shift,
              "90%% of the pixels coloured like the band lie in its u range (%d of %d)", like_in_band,
              like_shift);
        for (int side = 0; side < 2; side++) {
            double len = yhi[side] - ylo[side], blen = bhi[side] - blo[side];
            printf("elytron %s: its pixels span y %.3f..%.3f, the band's %.3f..%.3f (%.0f%%)\n",
                   side ? "x > 0" : "x < 0", ylo[side], yhi[side], blo[side], bhi[side],
                   len > 0 ? 100 * blen / len : 0);
            CHECK(len > 0.5 && blen >= 0.7 * len,
                  "the band runs along the %s elytron: %.0f%% of its length (at least 70%%)",
                  side ? "x > 0" : "x < 0", len > 0 ? 100 * blen / len : 0);
        }
        irid_stack_free(&base);
        irid_stack_free(&shifted);
    }
    shot_free(&sh);
    check_hue(&cl, path);
    check_speckle(&cl, path);
    irid_cl_close(&cl);
    return th_finish("test_scene_beetle");
}
