/* irid: test_patch_split -- host/geom/patch_split.c, the de Casteljau split
 * of patches into pieces with tight boxes, against an independent Bernstein
 * evaluation in double written here (it shares no code with the splitter):
 *  - every piece, at (s, t), is the source patch at the mapped
 *    (u0 + s (u1 - u0), v0 + t (v1 - v0)), within 1e-12 of the model's size;
 *  - the pieces' rectangles tile [0, 1]^2 (areas sum to 1, each inside);
 *  - every piece's control-net box is within max_extent, unless its patch
 *    reached max_pieces;
 *  - on long strips (scenes/patches/beetle_elytra_long.bpt, an earlier
 *    beetle's elytra: 48 degree 5 x 3 strips along the body's whole length)
 *    the pieces' boxes are far smaller than the strips' (the reason for the
 *    split), and the scene's own elytra split within max_extent;
 *  - bad options are errors;
 * and host/geom/patch_pieces.c, what the marcher knows of each piece:
 *  - its oriented box holds the piece (sampled surface points), and bounds
 *    the distance from points off the surface below but usefully (more
 *    tightly than the axis-aligned box on the sphere's tilted pieces);
 *  - its edge neighbours: across an edge inside a source patch, the piece
 *    whose rectangle continues it (by the split's maps); every edge of the
 *    closed sphere that is not a pole has one, and the edge's middle lies
 *    on the neighbour's edge (evaluated here). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "geom/patch_pieces.h"
#include "geom/patch_split.h"
#include "kernels/render_layout.h"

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

/* the unit normal of piece p at (u, v), by central differences */
static void normal_at(const irid_patch_model *m, int p, double u, double v, double n[3])
{
    const double h = 1e-6;
    double a[3], b[3], c[3], d[3], su[3], sv[3];
    eval(m, p, fmin(u + h, 1), v, a);
    eval(m, p, fmax(u - h, 0), v, b);
    eval(m, p, u, fmin(v + h, 1), c);
    eval(m, p, u, fmax(v - h, 0), d);
    for (int k = 0; k < 3; k++)
        su[k] = a[k] - b[k], sv[k] = c[k] - d[k];
    n[0] = su[1] * sv[2] - su[2] * sv[1];
    n[1] = su[2] * sv[0] - su[0] * sv[2];
    n[2] = su[0] * sv[1] - su[1] * sv[0];
    double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int k = 0; k < 3; k++)
        n[k] = l > 0 ? n[k] / l : 0;
}

static double obb_lb(const float *o, const double x[3])
{
    double s = 0;
    for (int k = 0; k < 3; k++) {
        double l = o[4 * k] * x[0] + o[4 * k + 1] * x[1] + o[4 * k + 2] * x[2] + o[4 * k + 3];
        double e = fmax(fabs(l) - o[12 + k], 0);
        s += e * e;
    }
    return sqrt(s);
}

static double aabb_lb(const irid_patch_model *m, int p, const double x[3])
{
    int n = (m->deg[2 * p] + 1) * (m->deg[2 * p + 1] + 1);
    const double *q = m->pts + 3 * (size_t)m->first[p];
    double s = 0;
    for (int c = 0; c < 3; c++) {
        double lo = INFINITY, hi = -INFINITY;
        for (int k = 0; k < n; k++) {
            lo = fmin(lo, q[3 * k + c]);
            hi = fmax(hi, q[3 * k + c]);
        }
        double e = fmax(fmax(lo - x[c], x[c] - hi), 0);
        s += e * e;
    }
    return sqrt(s);
}

/* edge e of piece p at t (e: 0 u = 0, 1 u = 1, 2 v = 0, 3 v = 1) */
static void edge_at(const irid_patch_model *m, int p, int e, double t, double x[3])
{
    eval(m, p, e == 0 ? 0 : e == 1 ? 1 : t, e == 2 ? 0 : e == 3 ? 1 : t, x);
}

static double dist3(const double a[3], const double b[3])
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

/* The pieces of `in` split at max_extent: oriented boxes and neighbours. */
static void check_pieces(const char *name, const irid_patch_model *in, double max_extent, int closed,
                         int tilted)
{
    irid_split_opts o = {max_extent, 64};
    irid_patch_model out;
    irid_piece_map *map;
    irid_err err;
    if (!CHECK(irid_patches_split(in, &o, &out, &map, &err) == 0, "%s: split: %s", name, err.msg))
        return;
    double size = irid_patches_diagonal(in);
    float *obb = malloc(sizeof(float) * IRID_PIECE_OBB_FLOATS * (size_t)out.count);
    int *nbr = malloc(sizeof(int) * 4 * (size_t)out.count);
    irid_pieces_obb(&out, obb);
    int nrc = irid_pieces_neighbours(&out, 1e-6 * size, nbr, &err);
    CHECK(nrc == 0, "%s: neighbours: %s", name, err.msg);
    /* the oriented box holds the piece */
    double worst_out = 0, sum_obb = 0, sum_aabb = 0;
    int nfar = 0;
    for (int p = 0; p < out.count; p++) {
        for (int a = 0; a <= 8; a++)
            for (int b = 0; b <= 8; b++) {
                double x[3];
                eval(&out, p, a / 8.0, b / 8.0, x);
                worst_out = fmax(worst_out, obb_lb(obb + IRID_PIECE_OBB_FLOATS * p, x) / size);
            }
        /* a point off the middle of the piece by a tenth of max_extent */
        double x[3], n[3], y[3], h = 0.1 * max_extent;
        eval(&out, p, 0.5, 0.5, x);
        normal_at(&out, p, 0.5, 0.5, n);
        for (int k = 0; k < 3; k++)
            y[k] = x[k] + h * n[k];
        sum_obb += obb_lb(obb + IRID_PIECE_OBB_FLOATS * p, y) / h;
        sum_aabb += aabb_lb(&out, p, y) / h;
        nfar++;
    }
    double mean_obb = sum_obb / nfar, mean_aabb = sum_aabb / nfar;
    printf("%s: %d pieces; surface outside its oriented box by %.2e of the diagonal at most; at a tenth of "
           "max_extent off a piece's middle the oriented box bounds %.2f of the distance, the axis-aligned "
           "box %.2f\n",
           name, out.count, worst_out, mean_obb, mean_aabb);
    CHECK(worst_out == 0, "%s: every piece lies in its oriented box (outside by %.2e)", name, worst_out);
    CHECK(mean_obb > 0.5 && mean_obb <= 1 + 1e-9, "%s: the oriented box's bound is a useful lower bound (%.2f)",
          name, mean_obb);
    if (tilted)
        CHECK(mean_obb > mean_aabb + 0.1, "%s: tighter than the axis-aligned box (%.2f against %.2f)", name,
              mean_obb, mean_aabb);
    /* neighbours */
    int bad_split = 0, bad_geom = 0, missing = 0, links = 0;
    for (int p = 0; p < out.count && nrc == 0; p++)
        for (int e = 0; e < 4; e++) {
            const irid_piece_map *a = &map[p];
            double e0[3], e1[3], mid[3];
            edge_at(&out, p, e, 0, e0);
            edge_at(&out, p, e, 1, e1);
            edge_at(&out, p, e, 0.5, mid);
            int collapsed = dist3(e0, e1) < 1e-9 * size && dist3(e0, mid) < 1e-9 * size;
            int inner = e == 0 ? a->u0 > 0 : e == 1 ? a->u1 < 1 : e == 2 ? a->v0 > 0 : a->v1 < 1;
            int code = nbr[4 * p + e];
            if (code < 0) {
                missing += !collapsed && (inner || closed);
                continue;
            }
            links++;
            int q = code >> 2, f = code & 3;
            const irid_piece_map *b = &map[q];
            if (inner) { /* inside the source patch: the rectangle that continues it */
                double lo = e < 2 ? fmax(a->v0, b->v0) : fmax(a->u0, b->u0);
                double hi = e < 2 ? fmin(a->v1, b->v1) : fmin(a->u1, b->u1);
                int ok = b->source == a->source && hi > lo &&
                         (e == 0 ? f == 1 && b->u1 == a->u0
                          : e == 1 ? f == 0 && b->u0 == a->u1
                          : e == 2 ? f == 3 && b->v1 == a->v0
                                   : f == 2 && b->v0 == a->v1);
                bad_split += !ok;
            }
            double best = INFINITY, len = dist3(e0, e1);
            for (int k = 0; k <= 4000; k++) {
                double y[3];
                edge_at(&out, q, f, k / 4000.0, y);
                best = fmin(best, dist3(y, mid));
            }
            bad_geom += !(best <= 1e-3 * len + 1e-9 * size);
        }
    printf("%s: %d edge links, %d edges without a neighbour that should have one, %d not the split's "
           "neighbour, %d whose middle is off the neighbour's edge\n",
           name, links, missing, bad_split, bad_geom);
    CHECK(links > 0 && missing == 0, "%s: every inner (or closed) edge has a neighbour (%d missing)", name,
          missing);
    CHECK(bad_split == 0, "%s: inside a patch, the neighbour is the piece that continues it (%d not)", name,
          bad_split);
    CHECK(bad_geom == 0, "%s: an edge's middle lies on its neighbour's edge (%d not)", name, bad_geom);
    free(obb);
    free(nbr);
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
    if (CHECK(m.count > 0, "sphere loaded"))
        check_pieces("sphere", &m, 0.3, 1, 1);
    irid_patches_free(&m);

    const char *src = getenv("IRID_SOURCE_DIR");
    if (CHECK(src && *src, "IRID_SOURCE_DIR is not set (ctest sets it to the source tree)")) {
        char path[4096];
        snprintf(path, sizeof path, "%s/scenes/patches/beetle_elytra.bpt", src);
        irid_patches_init(&m);
        if (CHECK(irid_patches_load(path, &m, &err) == 0, "elytra: %s", err.msg)) {
            check_model("elytra", &m, 0.25, 32);
            check_model("elytra, capped at 4 pieces", &m, 0.01, 4);
            check_pieces("elytra", &m, 0.16, 0, 0);
        }
        irid_patches_free(&m);
        snprintf(path, sizeof path, "%s/scenes/patches/beetle_elytra_long.bpt", src);
        irid_patches_init(&m);
        if (CHECK(irid_patches_load(path, &m, &err) == 0, "long strips: %s", err.msg)) {
            check_model("long strips", &m, 0.25, 32);
            check_pieces("long strips", &m, 0.16, 0, 0);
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
                      "long strips: pieces' boxes (%.3g) at most a quarter of the strips' (%.3g)", out_max,
                      in_max);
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
