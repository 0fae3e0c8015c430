/* irid: test_scene_plates -- the Fig. 6 plates, measured on renders
 * (96x54 pixels, 16 samples per pixel) of scenes/plates-uniform.json and
 * scenes/plates-fluctuated.json:
 *  - uniform films: every pixel of the two buprestid plates (mirror-like
 *    films on black bases) has the colour predicted in double on the host,
 *    R(theta) of its stack at the pixel's own viewing angle times the sky in
 *    the mirrored direction (CIEDE2000 < 2 for 95% of pixels, < 5 for all):
 *    the colour changes along the plate only as the viewing angle does;
 *  - the right plate (every layer 20 nm thicker) differs from the left one
 *    (mean CIEDE2000 > 10), as the thicker stack predicts;
 *  - fluctuated films (eq. 20): the hue spread over each plate is at least 5
 *    times that of the uniform plate.
 * The plate a pixel shows, its viewing angle and mirrored direction come from
 * the renderer's own hit probe. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "film/film_eval.h"
#include "harness.h"
#include "ref/render_predict.h"
#include "render/render_scene.h"
#include "colour/spectrum.h"

#define W 96
#define H 54

typedef struct pix {
    int obj;
    double cos_i;
    double refl[3];
} pix;

/* render a scene at W x H and probe what every pixel centre sees */
static int render(irid_cl *cl, const char *path, float *xyz, pix *px)
{
    irid_err err;
    irid_scene sc;
    if (!CHECK(irid_scene_load(path, &sc, &err) == 0, "%s: %s", path, err.msg))
        return -1;
    sc.camera.width = W;
    sc.camera.height = H;
    sc.render.spp = 16;
    irid_render_job job;
    int rc = irid_render_job_from_scene(&sc, &job, &err);
    irid_render_stats st;
    if (rc == 0)
        rc = irid_render_run(cl, &job, xyz, &st, &err);
    float *rays = malloc(sizeof(float) * 6 * W * H), *out = malloc(sizeof(float) * 8 * W * H);
    rp_camera_rays(&sc, W, H, rays);
    if (rc == 0)
        rc = irid_render_probe(cl, &job, rays, W * H, out, &err);
    CHECK(rc == 0, "%s renders: %s", path, rc ? err.msg : "");
    for (int i = 0; rc == 0 && i < W * H; i++) {
        const float *o = out + 8 * i, *d = rays + 6 * i + 3;
        px[i].obj = o[0] > 0 ? (int)o[4] : -1;
        double n[3] = {o[1], o[2], o[3]}, dn = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
        if (dn > 0) {
            for (int k = 0; k < 3; k++)
                n[k] = -n[k];
            dn = -dn;
        }
        px[i].cos_i = -dn;
        for (int k = 0; k < 3; k++)
            px[i].refl[k] = d[k] - 2 * dn * n[k];
    }
    free(rays);
    free(out);
    irid_render_job_free(&job);
    irid_scene_free(&sc);
    return rc;
}

static double hue_spread(const float *xyz, const pix *px, int obj)
{
    double white[3], sx = 0, sy = 0;
    int n = 0;
    irid_d65_white_xyz(white);
    for (int i = 0; i < W * H; i++) {
        if (px[i].obj != obj)
            continue;
        double x[3] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]}, lab[3];
        irid_xyz_to_lab(x, white, lab);
        double c = hypot(lab[1], lab[2]);
        if (c < 1)
            continue;
        sx += lab[1] / c;
        sy += lab[2] / c;
        n++;
    }
    if (n == 0)
        return 0;
    /* circular spread of the hue angle, in degrees */
    double R = hypot(sx, sy) / n;
    return sqrt(-2 * log(fmax(R, 1e-12))) * (180.0 / 3.14159265358979323846);
}

int main(void)
{
    irid_cl cl;
    th_open(&cl);
    const char *src = getenv("IRID_SOURCE_DIR");
    char up[1024], fp[1024];
    snprintf(up, sizeof up, "%s/scenes/plates-uniform.json", src ? src : ".");
    snprintf(fp, sizeof fp, "%s/scenes/plates-fluctuated.json", src ? src : ".");
    float *xu = malloc(sizeof(float) * 3 * W * H), *xf = malloc(sizeof(float) * 3 * W * H);
    pix *pu = malloc(sizeof(pix) * W * H), *pf = malloc(sizeof(pix) * W * H);
    if (render(&cl, up, xu, pu) != 0 || render(&cl, fp, xf, pf) != 0)
        return th_finish("test_scene_plates");

    irid_err err;
    irid_stack left, right;
    irid_stack_preset("buprestid", &left, &err);
    irid_stack_preset("buprestid", &right, &err);
    irid_stack_thicken(&right, 20.0);
    double white[3];
    irid_d65_white_xyz(white);
    double mean_l[3] = {0, 0, 0}, mean_r[3] = {0, 0, 0};
    int nl = 0, nr = 0;
    for (int obj = 0; obj <= 2; obj += 2) {
        const irid_stack *st = obj == 0 ? &left : &right;
        int n = 0, over2 = 0;
        double worst = 0;
        for (int i = 0; i < W * H; i++) {
            if (pu[i].obj != obj)
                continue;
            /* skip pixels on the plate's outline (partly background) */
            int x = i % W, y = i / W, edge = 0;
            for (int dy = -1; dy <= 1; dy++)
                for (int dx = -1; dx <= 1; dx++) {
                    int xx = x + dx, yy = y + dy;
                    if (xx < 0 || yy < 0 || xx >= W || yy >= H || pu[yy * W + xx].obj != obj)
                        edge = 1;
                }
            if (edge)
                continue;
            double want[3], got[3] = {xu[3 * i], xu[3 * i + 1], xu[3 * i + 2]};
            static const double yup[3] = {0, 1, 0};
            rp_mirror_colour(st, pu[i].cos_i, pu[i].refl, yup, want);
            double e = irid_ciede2000_xyz(got, want, white);
            worst = fmax(worst, e);
            over2 += e >= 2;
            n++;
            for (int k = 0; k < 3; k++) {
                if (obj == 0)
                    mean_l[k] += got[k];
                else
                    mean_r[k] += got[k];
            }
        }
        if (obj == 0)
            nl = n;
        else
            nr = n;
        printf("uniform %s plate: %d interior pixels, worst CIEDE2000 vs prediction %.2f, %d >= 2\n",
               obj == 0 ? "left" : "right", n, worst, over2);
        CHECK(n > 50, "plate %d covers interior pixels (%d)", obj, n);
        CHECK(over2 <= n / 20, "plate %d: 95%% of pixels within CIEDE2000 2 of the prediction (%d of %d over)",
              obj, over2, n);
        CHECK(worst < 5, "plate %d: every pixel within CIEDE2000 5 of the prediction (%.2f)", obj, worst);
    }
    for (int k = 0; k < 3; k++) {
        mean_l[k] /= nl > 0 ? nl : 1;
        mean_r[k] /= nr > 0 ? nr : 1;
    }
    double dlr = irid_ciede2000_xyz(mean_l, mean_r, white);
    printf("left vs right (20 nm thicker) plate: mean colours differ by CIEDE2000 %.1f\n", dlr);
    CHECK(dlr > 10, "the 20 nm thicker plate differs clearly from the left one (%.1f)", dlr);

    for (int obj = 0; obj <= 2; obj++) {
        double su = hue_spread(xu, pu, obj), sf = hue_spread(xf, pf, obj);
        printf("plate %d: hue spread %.2f deg uniform, %.2f deg fluctuated (x%.1f)\n", obj, su, sf,
               su > 0 ? sf / su : 0.0);
        if (obj != 1) /* the nacre plate's white base dominates; its hue is near neutral */
            CHECK(sf >= 5 * su, "plate %d: fluctuation spreads the hue at least 5x (%.2f vs %.2f)",
                  obj, sf, su);
    }
    irid_stack_free(&left);
    irid_stack_free(&right);
    free(xu);
    free(xf);
    free(pu);
    free(pf);
    irid_cl_close(&cl);
    return th_finish("test_scene_plates");
}
