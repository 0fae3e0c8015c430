/* irid: specialize.c -- a scene's modulation chains (docs/modulation.md) as
 * the generated OpenCL C functions render.cl calls:
 *   float irid_mod_d(int layer, float d, irid_v3 x, float u, float v)
 *   int irid_mod_d_key(int layer)  (which thickness chain: -1 none)
 *   float irid_mod_n(int material, float n550, irid_v3 x, float u, float v)
 *   float irid_mod_shape(int object, float D, irid_v3 x, float u, float v)
 * `layer` numbers the films of every object's stack in object order from 1,
 * `material` the stacks' materials in the same order (as host/render.c lays
 * them out); each dispatches to one emitted chain function.  An index chain
 * applies to a material (every film of it), so two films of one material
 * cannot take different index chains. */
#include "render/specialize.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/log.h"
#include "scene/modulation.h"

/* de Casteljau on one patch of a model: S(u, v). */
static void eval_patch(const irid_patch_model *m, int p, double u, double v, double out[3])
{
    int du = m->deg[2 * p], dv = m->deg[2 * p + 1];
    const double *pts = m->pts + 3 * m->first[p];
    double row[8][3], col[8][3];
    for (int i = 0; i <= du; i++) {
        for (int j = 0; j <= dv; j++)
            for (int c = 0; c < 3; c++)
                col[j][c] = pts[3 * (i * (dv + 1) + j) + c];
        for (int r = 1; r <= dv; r++)
            for (int j = 0; j <= dv - r; j++)
                for (int c = 0; c < 3; c++)
                    col[j][c] = (1 - v) * col[j][c] + v * col[j + 1][c];
        for (int c = 0; c < 3; c++)
            row[i][c] = col[0][c];
    }
    for (int r = 1; r <= du; r++)
        for (int i = 0; i <= du - r; i++)
            for (int c = 0; c < 3; c++)
                row[i][c] = (1 - u) * row[i][c] + u * row[i + 1][c];
    memcpy(out, row[0], sizeof(double) * 3);
}

/* The smallest |S_u| and |S_v| over a 9 x 9 sample of every patch (central
 * differences): 1/min bounds |grad u| and |grad v| near the surface. */
static void min_speeds(const irid_patch_model *m, double *su, double *sv)
{
    *su = *sv = INFINITY;
    const double h = 1e-4;
    for (int p = 0; p < m->count; p++)
        for (int i = 0; i <= 8; i++)
            for (int j = 0; j <= 8; j++) {
                double u = fmin(fmax(i / 8.0, h), 1 - h), v = fmin(fmax(j / 8.0, h), 1 - h);
                double a[3], b[3], c[3], d[3];
                eval_patch(m, p, u + h, v, a);
                eval_patch(m, p, u - h, v, b);
                eval_patch(m, p, u, v + h, c);
                eval_patch(m, p, u, v - h, d);
                double lu = 0, lv = 0;
                for (int k = 0; k < 3; k++) {
                    lu += (a[k] - b[k]) * (a[k] - b[k]);
                    lv += (c[k] - d[k]) * (c[k] - d[k]);
                }
                *su = fmin(*su, sqrt(lu) / (2 * h));
                *sv = fmin(*sv, sqrt(lv) / (2 * h));
            }
}

/* The chains were parsed when the scene loaded (their errors are load-time
 * errors with the scene's positions); what is left can only fail here. */
static int emit(const irid_scene_chain *ch, const char *fn, irid_strbuf *out, irid_err *err)
{
    return irid_mod_emit(ch->chain, fn, out, err);
}

/* How far from the patches the surface H = thr can lie: the largest D0 in
 * [0, 1] with the chain below thr for every density in [0, D0] (by the
 * chain's range bounds, bisected), as a distance, s (1 - D0) or
 * s sqrt(1 - D0) (c NULL: H = D).  The softness where the chain may reach
 * thr at D = 0, or never does. */
double irid_shell_reach(const irid_mod_chain *c, double thr, double soft, int linear)
{
    double lo, hi, a = 0, b = 1;
    if (c) {
        irid_mod_range(c, 0.0, 0.0, &lo, &hi);
        if (!(hi < thr))
            return soft;
        irid_mod_range(c, 0.0, 1.0, &lo, &hi);
        if (hi < thr)
            return soft; /* never reaches thr: nothing to find, nothing gained */
        for (int it = 0; it < 60; it++) {
            double m = 0.5 * (a + b);
            irid_mod_range(c, 0.0, m, &lo, &hi);
            if (hi < thr)
                a = m;
            else
                b = m;
        }
    } else {
        if (!(thr > 0 && thr <= 1))
            return soft;
        a = thr * (1 - 1e-9);
    }
    double r = linear ? soft * (1 - a) : soft * sqrt(1 - a);
    return r > 0 && r < soft ? r : soft;
}

int irid_specialize_scene(const irid_scene *sc, irid_render_job *job, char **film_code,
                          char **shape_code, irid_err *err)
{
    *film_code = *shape_code = NULL;
    irid_strbuf fns, dsw, ksw, nsw, ssw;
    irid_sb_init(&fns);
    irid_sb_init(&dsw);
    irid_sb_init(&ksw);
    irid_sb_init(&nsw);
    irid_sb_init(&ssw);
    int any_film = 0, any_shape = 0, layer0 = 1, mat0 = 0, status = -1, dkey = 0;
    for (int o = 0; o < sc->nobjects; o++) {
        const irid_scene_object *so = &sc->objects[o];
        const irid_stack *st = &so->material.stack;
        int nfilms = st->nmedia - 2;
        /* thickness: one function per entry, dispatched per layer */
        for (int e = 0; e < so->film.nthickness; e++) {
            const irid_scene_film_mod *fm = &so->film.thickness[e];
            char fn[64];
            snprintf(fn, sizeof fn, "irid_gen_d_%d_%d", o, e);
            if (emit(&fm->chain, fn, &fns, err) != 0)
                goto done;
            for (int k = 0; k < fm->nmedia; k++) {
                irid_sb_printf(&dsw, "    case %d:\n", layer0 + fm->media[k] - 1);
                irid_sb_printf(&ksw, "    case %d:\n", layer0 + fm->media[k] - 1);
            }
            irid_sb_printf(&dsw, "        return %s(d, x3, u, v);\n", fn);
            irid_sb_printf(&ksw, "        return %d;\n", dkey++);
            any_film = 1;
        }
        /* index: per material */
        int chain_of_mat[64];
        for (int m = 0; m < 64; m++)
            chain_of_mat[m] = -1;
        for (int e = 0; e < so->film.nindex; e++) {
            const irid_scene_film_mod *fm = &so->film.index[e];
            char fn[64];
            snprintf(fn, sizeof fn, "irid_gen_n_%d_%d", o, e);
            if (emit(&fm->chain, fn, &fns, err) != 0)
                goto done;
            for (int k = 0; k < fm->nmedia; k++) {
                int mat = st->media[fm->media[k]].material;
                if (mat >= 64 || (chain_of_mat[mat] >= 0 && chain_of_mat[mat] != e)) {
                    irid_scene_fail_at(sc, err, fm->chain.path,
                                       "film %d shares its material with a film that has another "
                                       "index chain; index modulation applies per material",
                                       fm->media[k]);
                    goto done;
                }
                if (chain_of_mat[mat] < 0) {
                    chain_of_mat[mat] = e;
                    irid_sb_printf(&nsw, "    case %d:\n        return %s(n, x3, u, v);\n",
                                   mat0 + mat, fn);
                }
            }
            any_film = 1;
        }
        /* shape: the marched objects */
        irid_render_object *ro = &job->objects[o];
        ro->film_uniform = so->film.nthickness == 0 && so->film.nindex == 0;
        if (!ro->film_uniform && !sc->render.film_direct && irid_film_slices(so, ro) != 0) {
            irid_fail(err, "out of memory");
            goto done;
        }
        const irid_scene_hypertexture *ht = &so->hypertexture;
        if (ht->enabled && ht->shape.chain) {
            char fn[64];
            snprintf(fn, sizeof fn, "irid_gen_shape_%d", o);
            const irid_mod_chain *c = ht->shape.chain;
            if (emit(&ht->shape, fn, &fns, err) != 0)
                goto done;
            irid_sb_printf(&ssw, "    case %d:\n        return %s(D, x3, u, v);\n", o, fn);
            any_shape = 1;
            ro->march = 1;
            ro->softness = ht->softness;
            ro->density_linear = ht->density == IRID_DENSITY_LINEAR;
            ro->threshold = ht->threshold;
            ro->step = irid_scene_march_step(sc, so);
            ro->tol = irid_scene_march_tolerance(sc, so);
            ro->reach = irid_shell_reach(c, ht->threshold, ht->softness, ro->density_linear);
            /* A chain that is above the threshold where D = 0 (at the shell's
             * edge and beyond) lifts the surface out of the shell: it is cut
             * at the shell, with kinked normals.  From the chain's range. */
            double h0lo, h0hi;
            irid_mod_range(c, 0.0, 0.0, &h0lo, &h0hi);
            if (h0hi > ht->threshold) {
                irid_logf(IRID_LOG_WARN,
                          "%s: %s: its shape chain reaches H = %.4g at the edge of the "
                          "hypertexture's shell (D = 0), above the threshold %.4g, so the surface is cut at "
                          "the shell (softness %.4g) with kinked normals; keep the chain at most %.4g where "
                          "D = 0 (e.g. lower its positive terms by %.4g) or raise the threshold above %.4g",
                          sc->file, so->name, h0hi,
                          ht->threshold, ht->softness, ht->threshold, h0hi - ht->threshold, h0hi);
            }
            /* |grad H| <= L_in |grad D| + L_x + L_u |grad u| + L_v |grad v| */
            double lin = irid_mod_lipschitz_range(c, IRID_MOD_WRT_IN, 0, 1);
            double lx = irid_mod_lipschitz_range(c, IRID_MOD_WRT_X, 0, 1);
            double lu = irid_mod_lipschitz_range(c, IRID_MOD_WRT_U, 0, 1);
            double lv = irid_mod_lipschitz_range(c, IRID_MOD_WRT_V, 0, 1);
            double su, sv;
            min_speeds(&ro->patches, &su, &sv);
            double gd = (ro->density_linear ? 1.0 : 2.0) / ht->softness;
            double L = lin * gd + lx + (lu > 0 ? lu / su : 0) + (lv > 0 ? lv / sv : 0);
            /* 2x: |grad u| grows off the surface with curvature; fixed steps when
             * no finite bound is known or the scene asks for them */
            ro->lipschitz = (sc->render.march_mode == IRID_MARCH_LIPSCHITZ && lin >= 0 && lx >= 0 &&
                             lu >= 0 && lv >= 0 && isfinite(L) && su > 0 && sv > 0)
                                ? 2.0 * L
                                : 0.0;
            ro->lip_base = lin * gd + lx;
            ro->lip_u = lu > 0 ? lu : 0;
            ro->lip_v = lv > 0 ? lv : 0;
            ro->shape_uses = irid_mod_uses(c);
            ro->shape_in_affine = irid_mod_in_slope(c, &ro->shape_in_slope);
        } else if (ht->enabled) {
            ro->march = 1; /* a hypertexture without a shape chain: H = D */
            ro->softness = ht->softness;
            ro->density_linear = ht->density == IRID_DENSITY_LINEAR;
            ro->threshold = ht->threshold;
            ro->step = irid_scene_march_step(sc, so);
            ro->tol = irid_scene_march_tolerance(sc, so);
            ro->reach = irid_shell_reach(NULL, ht->threshold, ht->softness, ro->density_linear);
            ro->lipschitz = sc->render.march_mode == IRID_MARCH_LIPSCHITZ
                                ? 2.0 * (ro->density_linear ? 1.0 : 2.0) / ht->softness
                                : 0.0;
            ro->lip_base = (ro->density_linear ? 1.0 : 2.0) / ht->softness;
            ro->shape_uses = IRID_MOD_USES_IN;
            ro->shape_in_affine = 1;
            ro->shape_in_slope = 1;
            ro->lip_u = ro->lip_v = 0;
        }
        layer0 += nfilms;
        mat0 += st->nmaterials;
    }
    irid_strbuf out;
    irid_sb_init(&out);
    if (any_film) {
        irid_sb_printf(&out, "/* generated from %s: the film modulation chains */\n%s\n", sc->file,
                       fns.data ? fns.data : "");
        irid_sb_printf(&out,
                       "IRID_FN float irid_mod_d(int layer, float d, irid_v3 x, float u, float v)\n"
                       "{\n    float3 x3 = (float3)(x.x, x.y, x.z);\n    switch (layer) {\n%s"
                       "    default:\n        return d;\n    }\n}\n",
                       dsw.data ? dsw.data : "");
        /* which entry's chain modulates a layer (-1: none): layers with the
         * same chain and thickness have the same modulated thickness at a point,
         * computed once (render.cl, film_params) */
        irid_sb_printf(&out,
                       "IRID_FN int irid_mod_d_key(int layer)\n"
                       "{\n    switch (layer) {\n%s"
                       "    default:\n        return -1;\n    }\n}\n",
                       ksw.data ? ksw.data : "");
        irid_sb_printf(&out,
                       "IRID_FN float irid_mod_n(int material, float n, irid_v3 x, float u, float v)\n"
                       "{\n    float3 x3 = (float3)(x.x, x.y, x.z);\n    switch (material) {\n%s"
                       "    default:\n        return n;\n    }\n}\n",
                       nsw.data ? nsw.data : "");
        *film_code = irid_sb_take(&out);
    }
    if (any_shape) {
        irid_sb_init(&out);
        if (!any_film)
            irid_sb_printf(&out, "/* generated from %s */\n%s\n", sc->file, fns.data ? fns.data : "");
        irid_sb_printf(&out,
                       "IRID_FN float irid_mod_shape(int object, float D, irid_v3 x, float u, float v)\n"
                       "{\n    float3 x3 = (float3)(x.x, x.y, x.z);\n    switch (object) {\n%s"
                       "    default:\n        return D;\n    }\n}\n",
                       ssw.data);
        *shape_code = irid_sb_take(&out);
    }
    status = 0;
done:
    irid_sb_free(&fns);
    irid_sb_free(&dsw);
    irid_sb_free(&ksw);
    irid_sb_free(&nsw);
    irid_sb_free(&ssw);
    return status;
}
