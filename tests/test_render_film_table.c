/* irid: test_render_film_table -- film tables (render.film "auto",
 * host/render/render.c film_tables_build, kernels/render.cl film_table_rt):
 *  - scenes/plates-uniform.json (three unmodulated stacks on black and
 *    diffuse bases): the buprestid stacks are tabulated within the 1e-4
 *    bound at 2048 random points (their check's largest error, from the
 *    features line), and a stack whose table misses the bound is evaluated
 *    directly (nacre: the line counts it);
 *  - the image with tables against render.film "direct", the same seed and
 *    samples: mean CIEDE2000 below 0.02 over the frame, the buprestid
 *    plates' mean Y within 1e-3 (relative);
 *  - scenes/plates-fluctuated.json (every stack modulated by noise): no
 *    table; render.film "direct": no table;
 *  - a buprestid plate whose layers follow eq. 23's band in u (d + g(u)):
 *    two tables, at the band's two plateaus (host/render/film_slices.c),
 *    most film evaluations read from them and the band's ramps evaluated
 *    (the render's counters), and the image within mean CIEDE2000 0.02 of
 *    render.film "direct" with the plate's mean Y within 1e-3 (relative). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "colour/spectrum.h"
#include "harness.h"
#include "render/render.h"
#include "render/render_scene.h"
#include "scene/scene.h"

#define W 48
#define H 27
#define NPIX (W * H)

/* A plate of the buprestid stack, its layers thickened by eq. 23's band in u
 * (u runs along x), seen from above under a D65 sky and a sun-like light. */
static const char band_scene[] =
    "{\"camera\": {\"from\": [0, -0.8, 3], \"at\": [0, 0, 0], \"up\": [0, 1, 0], \"fov_deg\": 45},\n"
    " \"lights\": [{\"type\": \"directional\", \"direction\": [0.3, 0.4, -1], \"spectrum\": \"d65\", "
    "\"intensity\": 2}],\n"
    " \"environment\": {\"type\": \"gradient\", \"zenith\": \"d65\", \"horizon\": {\"constant\": 0.15}, "
    "\"up\": [0, 0, 1], \"intensity\": 1},\n"
    " \"objects\": [{\"patches\": {\"patches\": [{\"degree\": [1, 1], \"points\": "
    "[[-1, -1, 0], [-1, 1, 0], [1, -1, 0], [1, 1, 0]]}]},\n"
    "   \"material\": {\"stack\": \"preset:buprestid\", \"base\": {\"type\": \"black\"}, \"roughness\": 0.05},\n"
    "   \"film\": {\"thickness\": [{\"layers\": \"all\", \"chain\": [{\"add\": {\"band\": \"u\"}}]}]}}],\n"
    " \"render\": {\"spp\": 16, \"wavelengths\": 32, \"max_depth\": 2, \"seed\": 3}}\n";

static int render_stats(irid_cl *cl, const char *path, int direct, float *acc, char *features, size_t fcap,
                        irid_render_stats *out);

static int render(irid_cl *cl, const char *path, int direct, float *acc, char *features, size_t fcap)
{
    return render_stats(cl, path, direct, acc, features, fcap, NULL);
}

static int render_stats(irid_cl *cl, const char *path, int direct, float *acc, char *features, size_t fcap,
                        irid_render_stats *out)
{
    irid_err err;
    irid_scene sc;
    irid_render_job job;
    int lrc = path ? irid_scene_load(path, &sc, &err) : irid_scene_parse(band_scene, "band.json", NULL, &sc, &err);
    if (!CHECK(lrc == 0, "%s: %s", path ? path : "band.json", err.msg))
        return -1;
    sc.camera.width = W;
    sc.camera.height = H;
    sc.render.spp = 16;
    sc.render.film_direct = direct;
    int rc = -1;
    if (CHECK(irid_render_job_from_scene(&sc, &job, &err) == 0, "%s: %s", path, err.msg)) {
        irid_render_region r = irid_render_region_full(&job);
        irid_render_stats st;
        rc = irid_render_run_region(cl, 1, &job, &r, acc, &st, NULL, &err);
        CHECK(rc == 0, "render %s (film %s): %s", path ? path : "band.json", direct ? "direct" : "auto",
              rc ? err.msg : "");
        snprintf(features, fcap, "%s", st.features);
        if (out)
            *out = st;
        irid_render_job_free(&job);
    }
    irid_scene_free(&sc);
    return rc;
}

/* Mean CIEDE2000 between two frames of sums (X, Y, Z, samples), the worst
 * pixel in *worst. */
static double mean_de(const float *a, const float *b, double *worst)
{
    double white[3], sum = 0;
    irid_d65_white_xyz(white);
    *worst = 0;
    for (int i = 0; i < NPIX; i++) {
        double x[3], y[3];
        for (int c = 0; c < 3; c++) {
            x[c] = a[4 * i + c] / a[4 * i + 3];
            y[c] = b[4 * i + c] / b[4 * i + 3];
        }
        double de = irid_ciede2000_xyz(x, y, white);
        sum += de;
        *worst = fmax(*worst, de);
    }
    return sum / NPIX;
}

static double mean_y(const float *a)
{
    double y = 0;
    for (int i = 0; i < NPIX; i++)
        y += a[4 * i + 1] / a[4 * i + 3];
    return y / NPIX;
}

int main(void)
{
    irid_cl cl;
    th_open(&cl);
    const char *src = getenv("IRID_SOURCE_DIR");
    char uni[1024], fluct[1024], fa[1024], fd[1024];
    snprintf(uni, sizeof uni, "%s/scenes/plates-uniform.json", src ? src : ".");
    snprintf(fluct, sizeof fluct, "%s/scenes/plates-fluctuated.json", src ? src : ".");
    float *a = calloc(4 * NPIX, sizeof(float)), *b = calloc(4 * NPIX, sizeof(float));
    if (render(&cl, uni, 0, a, fa, sizeof fa) != 0 || render(&cl, uni, 1, b, fd, sizeof fd) != 0)
        return th_finish("test_render_film_table");
    const char *ft = strstr(fa, "film tables");
    int ntab = -1, ndirect = -1;
    double worst = -1;
    if (ft) {
        const char *p = strstr(ft, "): ");
        if (p)
            sscanf(p, "): %d stack sides tabulated and %*d tables at the recurring parameters of modulated ones "
                      "(largest error %lf",
                   &ntab, &worst);
        const char *q = strstr(ft, "each), ");
        if (q)
            sscanf(q, "each), %d evaluated directly", &ndirect);
    }
    printf("plates-uniform: %d stack sides tabulated (largest error %.3g), %d evaluated directly\n", ntab, worst,
           ndirect);
    CHECK(ntab >= 2, "the two buprestid stacks are tabulated (%d)", ntab);
    CHECK(worst >= 0 && worst <= 1e-4, "their tables are within 1e-4 of direct evaluation (%.3g)", worst);
    CHECK(ntab + ndirect == 3, "every front stack is tabulated or evaluated directly (%d + %d)", ntab, ndirect);
    CHECK(strstr(fd, "film tables") == NULL, "render.film direct builds no table");

    double worst_de, sum = mean_de(a, b, &worst_de) * NPIX;
    /* the left third of the frame holds the left buprestid plate (black base:
     * no random choice between R and T, so the same samples give the same
     * paths): its mean Y */
    double ya = 0, yb = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W / 3; x++) {
            int i = y * W + x;
            ya += a[4 * i + 1] / a[4 * i + 3];
            yb += b[4 * i + 1] / b[4 * i + 3];
        }
    printf("tables against direct: mean CIEDE2000 %.4f (worst pixel %.4f); left third mean Y %.6f against %.6f\n",
           sum / NPIX, worst_de, ya, yb);
    CHECK(sum / NPIX < 0.02, "tables and direct evaluation give the same image (mean CIEDE2000 %.4f)", sum / NPIX);
    CHECK(fabs(ya - yb) <= 1e-3 * fabs(yb), "the buprestid plate's mean Y within 1e-3 (%.6f, %.6f)", ya, yb);

    if (render(&cl, fluct, 0, a, fa, sizeof fa) == 0)
        CHECK(strstr(fa, "film tables") == NULL, "modulated stacks get no table (%s)", fa);

    /* the band: tables at its plateaus, the ramps evaluated */
    irid_render_stats sa, sd;
    if (render_stats(&cl, NULL, 0, a, fa, sizeof fa, &sa) == 0 && render_stats(&cl, NULL, 1, b, fd, sizeof fd, &sd) == 0) {
        int nslice = -1;
        double bworst = -1;
        const char *p = strstr(fa, "film tables");
        p = p ? strstr(p, "tabulated and ") : NULL;
        if (p)
            sscanf(p, "tabulated and %d tables at the recurring parameters of modulated ones (largest error %lf",
                   &nslice, &bworst);
        long long nt = sa.film_tabulated, ne = sa.film_evaluated;
        double share = nt + ne > 0 ? (double)nt / (double)(nt + ne) : 0;
        double bw, de = mean_de(a, b, &bw), y1 = mean_y(a), y2 = mean_y(b);
        printf("band plate: %d tables (largest error %.3g); %lld film evaluations from them, %lld evaluated "
               "(%.1f%% tabulated); direct: %lld from tables; against direct: mean CIEDE2000 %.4f (worst %.4f), "
               "mean Y %.6f against %.6f\n",
               nslice, bworst, nt, ne, 100 * share, sd.film_tabulated, de, bw, y1, y2);
        CHECK(nslice == 2, "the band's two plateaus are tabulated (%d tables)", nslice);
        CHECK(bworst >= 0 && bworst <= 1e-4, "the plateau tables are within 1e-4 (%.3g)", bworst);
        CHECK(share >= 0.7 && share < 1.0,
              "most film evaluations read a plateau's table and the ramps are evaluated (%.1f%% tabulated)",
              100 * share);
        CHECK(sd.film_tabulated == 0 && sd.film_evaluated > 0, "render.film direct reads no table");
        CHECK(de < 0.02, "the band plate with tables matches direct evaluation (mean CIEDE2000 %.4f)", de);
        CHECK(fabs(y1 - y2) <= 1e-3 * fabs(y2), "the band plate's mean Y within 1e-3 (%.6f, %.6f)", y1, y2);
    }
    free(a);
    free(b);
    irid_cl_close(&cl);
    return th_finish("test_render_film_table");
}
