/* irid: test_patch_split -- host/geom/patch_split.c, the de Casteljau split
 * of patches into pieces with tight boxes, against an independent Bernstein
 * evaluation in double written here (it shares no code with the splitter):
 *  - every piece, at (s, t), is the source patch at the mapped
 *    (u0 + s (u1 - u0), v0 + t (v1 - v0)), within 1e-12 of the model's size;
 *  - the pieces' rectangles tile [0, 1]^2 (areas sum to 1, each inside);
 *  - every piece's control-net box is within max_extent, unless its patch
 *    reached max_pieces;
 *  - on the beetle's elytra (48 long degree 5 x 3 strips) the pieces' boxes
 *    are far smaller than the strips' (the reason for the split);
 *  - bad options are errors. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "geom/patch_split.h"

static double bern(int n, int i, double t)
{
    double c = 1;
    for (int k = 1; k <= i; k++)
        c = c * (n - i + k) / k;
    return c * pow(t, i) * pow(1 - t, n - i);
}

static void eval(const irid_patch_model *m, int p, double u, double v, double out[3])
{
    int du = m->deg[2 * p], dv = m->deg[2 * p + 1];
    const double *q = m->pts + 3 * (size_t)m->first[p];
    out[0] = out[1] = out[2] = 0;
    for (int i = 0; i <= du; i++)
        for (int j = 0; j <= dv; j++) {
            double w = bern(du, i, u) * bern(dv, j, v);
            for (int c = 0; c < 3; c++)
                out[c] += w * q[3 * (i * (dv + 1) + j) + c];
        }
}

static double net_extent(const irid_patch_model *m, int p)
{
    int n = (m->deg[2 * p] + 1) * (m->deg[2 * p + 1] + 1);
    const double *q = m->pts + 3 * (size_t)m->first[p];
    double e = 0;
    for (int c = 0; c < 3; c++) {
        double lo = INFINITY, hi = -INFINITY;
        for (int k = 0; k < n; k++) {
            lo = fmin(lo, q[3 * k + c]);
            hi = fmax(hi, q[3 * k + c]);
        }
        e = fmax(e, hi - lo);
    }
    return e;
}

static void check_model(const char *name, const irid_patch_model *in, double max_extent, int max_pieces)
{
    irid_split_opts o = {max_extent, max_pieces};
    irid_patch_model out;
    irid_piece_map *map;
    irid_err err;
    if (!CHECK(irid_patches_split(in, &o, &out, &map, &err) == 0, "%s: split: %s", name, err.msg))
        return;
    double size = irid_patches_diagonal(in);
    double worst = 0, worst_in_extent = 0, worst_out_extent = 0;
    int over = 0;
    double *area = calloc((size_t)in->count, sizeof(double));
    int *pieces = calloc((size_t)in->count, sizeof(int));
    int bad_rect = 0;
    for (int k = 0; k < out.count; k++) {
        const irid_piece_map *pm = &map[k];
        if (!(pm->source >= 0 && pm->source < in->count && pm->u0 >= 0 && pm->u1 <= 1 && pm->u0 < pm->u1 &&
              pm->v0 >= 0 && pm->v1 <= 1 && pm->v0 < pm->v1)) {
            bad_rect++;
            continue;
        }
        area[pm->source] += (pm->u1 - pm->u0) * (pm->v1 - pm->v0);
        pieces[pm->source]++;
        worst_out_extent = fmax(worst_out_extent, net_extent(&out, k));
        for (int a = 0; a <= 4; a++)
            for (int b = 0; b <= 4; b++) {
                double s = a / 4.0, t = b / 4.0, x[3], y[3];
                eval(&out, k, s, t, x);
                eval(in, pm->source, pm->u0 + s * (pm->u1 - pm->u0), pm->v0 + t * (pm->v1 - pm->v0), y);
                for (int c = 0; c < 3; c++)
                    worst = fmax(worst, fabs(x[c] - y[c]) / size);
            }
    }
    for (int k = 0; k < out.count; k++)
        if (map[k].source >= 0 && map[k].source < in->count && pieces[map[k].source] < max_pieces &&
            net_extent(&out, k) > max_extent * (1 + 1e-12))
            over++;
    double worst_area = 0;
    for (int p = 0; p < in->count; p++) {
        worst_area = fmax(worst_area, fabs(area[p] - 1.0));
        worst_in_extent = fmax(worst_in_extent, net_extent(in, p));
    }
    printf("%s: %d patches -> %d pieces; largest control-net box %.3g -> %.3g (max_extent %.3g); "
           "surface error %.2e of the diagonal\n",
           name, in->count, out.count, worst_in_extent, worst_out_extent, max_extent, worst);
    CHECK(bad_rect == 0, "%s: every piece's rectangle lies in [0, 1]^2 (%d do not)", name, bad_rect);
    CHECK(worst <= 1e-12, "%s: pieces are the source at the mapped parameters (%.2e)", name, worst);
    CHECK(worst_area <= 1e-12, "%s: the pieces of each patch tile [0, 1]^2 (area off by %.2e)", name,
          worst_area);
    CHECK(over == 0, "%s: every piece within max_extent unless its patch has max_pieces (%d over)", name,
          over);
    free(area);
    free(pieces);
    free(map);
    irid_patches_free(&out);
}

int main(void)
{
    irid_err err;
    irid_patch_model m;
    irid_patches_init(&m);
    if (CHECK(irid_patches_synthetic("sphere", &m, &err) == 0, "sphere: %s", err.msg))
        check_model("sphere", &m, 0.3, 64);
    irid_patches_free(&m);

    const char *src = getenv("IRID_SOURCE_DIR");
    if (CHECK(src && *src, "IRID_SOURCE_DIR is not set (ctest sets it to the source tree)")) {
        char path[4096];
        snprintf(path, sizeof path, "%s/scenes/patches/beetle_elytra.bpt", src);
        irid_patches_init(&m);
        if (CHECK(irid_patches_load(path, &m, &err) == 0, "elytra: %s", err.msg)) {
            check_model("elytra", &m, 0.25, 32);
            check_model("elytra, capped at 4 pieces", &m, 0.01, 4);
            /* the point of the split: boxes a fraction of the strips' */
            irid_split_opts o = {0.25, 32};
            irid_patch_model out;
            irid_piece_map *map;
            if (irid_patches_split(&m, &o, &out, &map, &err) == 0) {
                double in_max = 0, out_max = 0;
                for (int p = 0; p < m.count; p++)
                    in_max = fmax(in_max, net_extent(&m, p));
                for (int p = 0; p < out.count; p++)
                    out_max = fmax(out_max, net_extent(&out, p));
                CHECK(out_max <= 0.25 && in_max > 4 * out_max,
                      "elytra: pieces' boxes (%.3g) at most a quarter of the strips' (%.3g)", out_max, in_max);
                free(map);
                irid_patches_free(&out);
            }
        }
        irid_patches_free(&m);
    }

    /* bad options */
    irid_patches_init(&m);
    irid_patches_synthetic("sphere", &m, &err);
    irid_patch_model out;
    irid_piece_map *map;
    irid_split_opts bad1 = {0, 4}, bad2 = {1, 0};
    CHECK(irid_patches_split(&m, &bad1, &out, &map, &err) != 0 && strstr(err.msg, "max_extent"),
          "a zero max_extent is an error naming it");
    CHECK(irid_patches_split(&m, &bad2, &out, &map, &err) != 0 && strstr(err.msg, "max_pieces"),
          "max_pieces 0 is an error naming it");
    irid_patches_free(&m);
    return th_finish("test_patch_split");
}
