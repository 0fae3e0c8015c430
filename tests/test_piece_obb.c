/* irid: test_piece_obb -- the exact intersection's two shortcuts
 * (kernels/bezier_intersect.h) against the plain clipping search, both in
 * double on the host, on the paper's models split into pieces as the
 * renderer splits exact patches (host/render/render.h: at most
 * 1/IRID_RENDER_EXACT_SPLIT_DIV of the object's diagonal,
 * IRID_RENDER_EXACT_SPLIT_MAX_PIECES pieces a patch), the boxes and cones made from the
 * float-rounded pieces as there:
 *   - the oriented-box slab test (irid_bz_obb_ray; the boxes of
 *     host/geom/patch_pieces.c irid_pieces_obb) never turns away a ray from
 *     a piece it hits: for rays aimed at random points of random pieces from
 *     random directions, grazing ones included, the nearest hit the plain
 *     search finds passes its piece's oriented box over [tmin, t];
 *   - with the slab test and the early Newton where the chord cone proves
 *     one hit (irid_bz_cone_unique; irid_pieces_chord_cone), the search
 *     finds the same nearest hit: hit or miss alike, t within
 *     1e-9 (1 + t) (clipping and Newton both converge to rounding in double);
 *   - and the slab test does something: of the (ray, piece) pairs whose
 *     axis-aligned box test passes, it turns away more than 10% on each
 *     model (printed).
 * Tolerances are stated at each check. */
#define IRID_BZ_GENERAL 7
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kernels/bezier_intersect.h"
#include "kernels/render_layout.h"
#include "geom/bvh.h"
#include "geom/patch_pieces.h"
#include "geom/patch_split.h"
#include "geom/patches.h"
#include "render/render.h"
#include "harness.h"
#include "ref/rng.h"

static uint64_t rng = 0x5EEDC0DE12345677ULL;
static double unit(void) { return ref_xorshift_unit(&rng); }

static irid_v3 random_dir(void)
{
    for (;;) {
        irid_v3 v = irid_v3_make(2 * unit() - 1, 2 * unit() - 1, 2 * unit() - 1);
        double l = irid_v3_len(v);
        if (l > 1e-3 && l <= 1)
            return irid_v3_scale(v, 1 / l);
    }
}

static void check_model(const char *name, const char *const *files, int nfiles)
{
    const char *src = getenv("IRID_SOURCE_DIR");
    irid_err err;
    irid_patch_model all, pieces, pf;
    irid_patches_init(&all);
    for (int f = 0; f < nfiles; f++) {
        char path[1024];
        /* a bare name is a scene's patch file, a path from the source tree a test model */
        snprintf(path, sizeof path, strchr(files[f], '/') ? "%s/%s" : "%s/scenes/patches/%s", src ? src : ".",
                 files[f]);
        irid_patch_model m;
        if (!CHECK(irid_patches_load(path, &m, &err) == 0, "%s: %s", path, err.msg))
            return;
        for (int p = 0; p < m.count; p++) {
            int du = m.deg[2 * p], dv = m.deg[2 * p + 1];
            irid_patches_add(&all, du, dv, m.pts + 3 * m.first[p], &err);
        }
        irid_patches_free(&m);
    }
    irid_piece_map *map = NULL;
    irid_split_opts so = {irid_patches_diagonal(&all) / IRID_RENDER_EXACT_SPLIT_DIV, IRID_RENDER_EXACT_SPLIT_MAX_PIECES};
    if (!CHECK(irid_patches_split(&all, &so, &pieces, &map, &err) == 0, "%s: split: %s", name, err.msg))
        return;
    free(map);
    irid_patches_copy(&pieces, &pf, &err);
    irid_patches_round_to_float(&pf);
    float *obb = malloc(sizeof(float) * IRID_PIECE_OBB_FLOATS * (size_t)pf.count);
    float *cone = malloc(sizeof(float) * 4 * (size_t)pf.count);
    irid_pieces_obb(&pf, obb);
    irid_pieces_chord_cone(&pf, cone);
    irid_patch_buffers pb;
    irid_bvh_data bv;
    if (!CHECK(irid_patches_to_buffers(&pieces, &pb, &err) == 0 && irid_bvh_build(pb.pbox, pb.count, 0.0, &bv, &err) == 0,
               "%s: buffers: %s", name, err.msg))
        return;
    irid_patchset s = irid_patchset_make(pb.ctrl, pb.table, pb.pbox, pb.count);
    irid_bvh b = irid_bvh_make(bv.box, bv.link, bv.prim, bv.nodes);
    const double diag = irid_patches_diagonal(&pieces), tmin = 1e-5 * diag;
    enum { N = 6000 };
    int rays = 0, hits = 0, turned_away_hit = 0, differ = 0, unique = 0;
    long box_pass = 0, obb_reject = 0;
    for (int i = 0; i < N; i++) {
        /* a random point of a random piece, from a random direction at up
         * to a diagonal away; every fourth ray grazes (within 2 degrees of
         * the tangent plane) */
        int p = (int)(unit() * s.count) % s.count;
        double u = unit(), v = unit();
        irid_v3 c = irid_bz_box_centre(&s, p);
        irid_bz_patch bp;
        irid_bz_load(&s, p, c, &bp);
        irid_bz_jet j = irid_bz_eval(&bp, u, v);
        irid_v3 x = irid_v3_add(c, j.s), n = irid_v3_cross(j.su, j.sv);
        double nl = irid_v3_len(n);
        irid_v3 w = random_dir();
        if (i % 4 == 3 && nl > 0) {
            n = irid_v3_scale(n, 1 / nl);
            w = irid_v3_sub(w, irid_v3_scale(n, irid_v3_dot(w, n)));
            double wl = irid_v3_len(w);
            if (!(wl > 1e-6))
                continue;
            w = irid_v3_add(irid_v3_scale(w, 1 / wl), irid_v3_scale(n, tan((2 * unit() - 1) * 2.0 * 3.14159265358979 / 180)));
            w = irid_v3_scale(w, 1 / irid_v3_len(w));
        }
        irid_v3 o = irid_v3_add(x, irid_v3_scale(w, diag * (0.05 + unit())));
        irid_v3 d = irid_v3_scale(w, -1.0);
        rays++;
        irid_bz_hit h0 = irid_bz_intersect_cone(&s, &b, o, d, tmin, -1, NULL, NULL);
        irid_bz_hit h1 = irid_bz_intersect_cone(&s, &b, o, d, tmin, -1, cone, obb);
        if (h0.patch >= 0) {
            hits++;
            turned_away_hit += !irid_bz_obb_ray(obb, h0.patch, o, d, tmin, h0.t);
            unique += irid_bz_cone_unique(cone, h0.patch, d);
        }
        if ((h0.patch >= 0) != (h1.patch >= 0) ||
            (h0.patch >= 0 && !(fabs(h0.t - h1.t) <= 1e-9 * (1 + fabs(h0.t)))))
            differ++;
        /* how many of the pieces whose axis-aligned box the ray meets the
         * slab test turns away */
        irid_ray ray = irid_ray_make(o, d);
        for (int q = 0; q < s.count; q++) {
            real te;
            if (irid_box_ray(s.pbox + IRID_BOX_FLOATS * q, &ray, tmin, 3.0e38, &te)) {
                box_pass++;
                obb_reject += !irid_bz_obb_ray(obb, q, o, d, tmin, 3.0e38);
            }
        }
    }
    double share = box_pass ? (double)obb_reject / (double)box_pass : 0;
    printf("%s: %d pieces, %d rays, %d hits (%d on a piece whose cone proves one hit), %d hits turned away by "
           "the slab test, %d nearest hits that differ with the shortcuts; the slab test turns away %.1f%% of "
           "the %ld (ray, piece) pairs whose axis-aligned box test passes\n",
           name, s.count, rays, hits, unique, turned_away_hit, differ, 100 * share, box_pass);
    CHECK(hits > rays / 2, "%s: most rays aimed at a piece hit something (%d of %d)", name, hits, rays);
    CHECK(turned_away_hit == 0, "%s: the oriented-box test never turns away a piece's hit (%d did)", name,
          turned_away_hit);
    CHECK(differ == 0, "%s: with the slab test and the early Newton the nearest hit is the same (%d differ)", name,
          differ);
    CHECK(unique > hits / 10, "%s: the cone proves one hit for a share of the hits (%d of %d)", name, unique, hits);
    CHECK(share > 0.10, "%s: the slab test turns away more than 10%% of the box-passing pairs (%.1f%%)", name,
          100 * share);
    free(obb);
    free(cone);
    irid_bvh_free(&bv);
    irid_patch_buffers_free(&pb);
    irid_patches_free(&pf);
    irid_patches_free(&pieces);
    irid_patches_free(&all);
}

int main(void)
{
    static const char *const shell[] = {"seashell.bpt", "seashell_outside.bpt"};
    static const char *const beetle[] = {"beetle_elytra.bpt", "beetle_body.bpt"};
    check_model("seashell", shell, 2);
    check_model("beetle", beetle, 2);
    /* the earlier beetle's elytra: 48 strips along the body's whole length */
    static const char *const strips[] = {"scenes/patches/beetle_elytra_long.bpt"};
    check_model("long strips", strips, 1);
    return th_finish("test_piece_obb");
}
