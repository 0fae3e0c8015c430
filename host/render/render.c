/* irid: render.c -- the renderer's host side (see render.h). */
#define _POSIX_C_SOURCE 200809L
#include "render/render.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "geom/bezier_ref.h"
#include "geom/bvh.h"
#include "geom/patch_pieces.h"
#include "geom/patch_split.h"
#include "cl/cl_errors.h"
#include "scene/env_map.h"
#include "render/render_sky.h"
#include "scene/modulation.h"
#include "io/image_exr.h"
#include "io/image_png.h"
#include "kernels/render_buffers.h"
#include "kernels/render_layout.h"
#include "colour/spectrum.h"
#include "film/film_eval.h"
#include "base/log.h"

/* Kernel time aimed at per launch: long enough to amortise the launch, short
 * enough that no launch runs for long (GPU watchdogs, responsiveness). */
#define TARGET_LAUNCH_MS 150.0

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + ts.tv_nsec * 1e-9;
}

/* an allocation count that is never 0 or negative */
static size_t at_least_one(int n) { return n > 0 ? (size_t)n : 1; }

static int upload(irid_cl *cl, const void *data, size_t bytes, cl_mem *out, irid_err *err)
{
    cl_int rc;
    static const float dummy[4] = {0, 0, 0, 0};
    if (bytes == 0) {
        data = dummy;
        bytes = sizeof dummy;
    }
    *out = clCreateBuffer(cl->context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, bytes, (void *)data,
                          &rc);
    return rc == CL_SUCCESS ? 0 : irid_cl_fail(err, "clCreateBuffer", rc);
}

/* One light's floats (kernels/render_layout.h); a rect's area must be
 * positive. */
static int light_floats(const irid_render_light *L, float *lf, irid_err *err)
{
    lf[IRID_LIGHT_TYPE] = (float)L->type;
    for (int i = 0; i < 3; i++)
        lf[IRID_LIGHT_POS + i] = (float)L->pos[i];
    lf[IRID_LIGHT_RADIUS] = (float)L->radius;
    lf[IRID_LIGHT_INTENSITY] = (float)L->intensity;
    lf[IRID_LIGHT_SPEC_K] = (float)L->spectrum.kind;
    lf[IRID_LIGHT_SPEC_V] = (float)L->spectrum.value;
    if (L->type == IRID_RLIGHT_RECT) {
        const double *u = L->edge_u, *v = L->edge_v;
        double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
        double area = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (!(area > 0) || !isfinite(area))
            return irid_fail_code(err, IRID_E_RANGE, "a rect light with edges of zero area");
        for (int i = 0; i < 3; i++) {
            lf[IRID_LIGHT_EDGE_U + i] = (float)u[i];
            lf[IRID_LIGHT_EDGE_V + i] = (float)v[i];
        }
        lf[IRID_LIGHT_TWO_SIDED] = L->two_sided ? 1.0f : 0.0f;
        lf[IRID_LIGHT_AREA] = (float)area;
    }
    return 0;
}

/* Host-side copies of every buffer of kernels/render_layout.h. */
typedef struct render_data {
    float cam[IRID_CAM_FLOATS];
    irid_patch_buffers pb, mpb; /* exact and marched objects */
    irid_bvh_data bvh, mbvh;
    int *patch_object, *mpatch_object;
    float *mpiece_uv; /* 4 per marched piece (kernels/render_buffers.h) */
    float *piece_uv;  /* 4 per exact piece */
    float *mpiece_obb; /* IRID_PIECE_OBB_FLOATS per marched piece */
    int *mpiece_nbr;   /* 4 per marched piece */
    float *piece_cone; /* 4 per exact piece (irid_pieces_chord_cone) */
    float *piece_obb;  /* IRID_PIECE_OBB_FLOATS per exact piece (irid_pieces_obb) */
    int *mpiece_crowd; /* 2 per marched piece, into mpiece_crowd_list */
    int *mpiece_crowd_list;
    int ncrowd_list;
    int any_march;
    float *objects;
    int *stacks;
    float *media;
    float *mat_nk;
    float *mat_n550;
    float *stack_n0;
    float *stack_under; /* 2 per front stack and nm: mean underside R, substrate n^2 */
    int *stack_tab;     /* IRID_FILM_TAB_INTS per stack side (front, then back): its film tables
                           (kernels/render_layout.h) */
    float *film_tab;    /* 2 per table node (R, T), filled on the device (film_tables_build) */
    size_t film_tab_nodes;
    size_t film_key_count; /* floats of the tables' keys, written on the device too */
    int nmedia, nmat;
    float lights[IRID_RENDER_MAX_LIGHTS * IRID_LIGHT_FLOATS];
    int nlights; /* the job's, and the sky's sun */
    float env[IRID_ENV_FLOATS + IRID_ENV_TABLE_FLOATS];
    float spec[4 * IRID_SPEC_COUNT];
    float lam_cdf[IRID_SPEC_COUNT]; /* the wavelengths' importance CDF per nm (render.cl lam_sample) */
    double inv_ynorm, eps;
    int any_base;
} render_data;

static void render_data_free(render_data *d)
{
    irid_patch_buffers_free(&d->pb);
    irid_patch_buffers_free(&d->mpb);
    irid_bvh_free(&d->bvh);
    irid_bvh_free(&d->mbvh);
    free(d->patch_object);
    free(d->mpatch_object);
    free(d->mpiece_uv);
    free(d->piece_uv);
    free(d->mpiece_obb);
    free(d->mpiece_nbr);
    free(d->mpiece_crowd);
    free(d->piece_cone);
    free(d->piece_obb);
    free(d->mpiece_crowd_list);
    free(d->objects);
    free(d->stacks);
    free(d->media);
    free(d->mat_nk);
    free(d->mat_n550);
    free(d->stack_n0);
    free(d->stack_under);
    free(d->stack_tab);
    free(d->film_tab);
}

/* Film tables (kernels/render.cl, film_table_rt): the nodes of one, and the
 * error a table must stay within at random points (else its stack is
 * evaluated directly). */
#define FILM_TAB_NC 1025
#define FILM_TAB_NL 801

/* The tables' node counts: FILM_TAB_NC x FILM_TAB_NL, or IRID_FILM_TABLE_NODES
 * ("NC,NL", for studies of the tables' error: docs/renderer.md) when it
 * holds two counts in range; anything else there is ignored with a log line. */
static void film_tab_nodes(int *nc, int *nl)
{
    *nc = FILM_TAB_NC;
    *nl = FILM_TAB_NL;
    const char *e = getenv("IRID_FILM_TABLE_NODES");
    if (!e || !e[0])
        return;
    int a, b;
    char end;
    if (sscanf(e, "%d,%d%c", &a, &b, &end) == 2 && a >= 4 && a <= 4097 && b >= 4 && b <= 6401) {
        *nc = a;
        *nl = b;
    } else
        irid_logf(IRID_LOG_WARN, "IRID_FILM_TABLE_NODES=%s ignored: expected NC,NL with NC in 4..4097 and NL "
                                 "in 4..6401",
                  e);
}
#define FILM_TAB_MAX_ERR 1e-4
#define FILM_TAB_CHECK_POINTS 2048
#define FILM_TAB_MAX_TABLES 16 /* room for this many tables of the default size (6.6 MB each); further stacks are evaluated directly */

/* Which stacks get tables: those whose films no object modulates (one
 * table: every object on the stack film_uniform), and modulated ones with
 * slices (irid_render_object.film_slice, a table and a key each), front and,
 * where some object shows it (through a clear base), back.  Each object has
 * its own stack (render_scene.c), so a stack's slices are its object's. */
static int film_tables_layout(const irid_render_job *job, render_data *d, irid_err *err)
{
    int ns = 2 * job->nstacks;
    d->stack_tab = calloc((size_t)IRID_FILM_TAB_INTS * (size_t)(ns > 0 ? ns : 1), sizeof(int));
    if (!d->stack_tab)
        return irid_fail(err, "out of memory");
    int tnc, tnl;
    film_tab_nodes(&tnc, &tnl);
    /* each table is stored with a ghost node around it (kernels/render.cl, film_table_rt) */
    size_t nodes = 0, keys = 0, per = (size_t)(tnc + 2) * (size_t)(tnl + 2);
    for (int s = 0; s < ns; s++) {
        int front = s % job->nstacks, used = 0, uniform = !job->film_direct, slices = 0;
        for (int o = 0; o < job->nobjects; o++)
            if (job->objects[o].stack == front) {
                uniform &= job->objects[o].film_uniform;
                slices = job->objects[o].film_uniform ? 0 : job->objects[o].film_nslices;
                /* the back is seen only through a clear base (kernels/render.cl, render_tile) */
                const float *of = d->objects + IRID_OBJ_FLOATS * o;
                used |= s < job->nstacks || (of[IRID_OBJ_STACK_BACK] == (float)s && of[IRID_OBJ_ONESIDED] == 0.0f &&
                                             job->objects[o].base == IRID_RBASE_DIELECTRIC);
            }
        const irid_stack *st = job->stacks[front];
        int nkey = st->nmedia - 2 + st->nmaterials;
        if (job->film_direct || st->nmedia - 2 > IRID_RENDER_MAX_LAYERS || st->nmaterials > IRID_RENDER_MAX_MAT)
            slices = 0;
        int ntab = uniform ? 1 : slices;
        int *t = d->stack_tab + IRID_FILM_TAB_INTS * s;
        /* room for 16 tables of the default size, or 3 of a larger one
         * (IRID_FILM_TABLE_NODES studies) */
        size_t cap = (size_t)FILM_TAB_MAX_TABLES * (FILM_TAB_NC + 2) * (FILM_TAB_NL + 2);
        cap = cap > 3 * per ? cap : 3 * per;
        int room = nodes + (size_t)ntab * per <= cap;
        if (ntab > 0 && used && !room)
            irid_logf(IRID_LOG_VERBOSE, "render: stack %d (%s): no room left for its film table%s (%zu nodes in "
                                        "use): evaluated at every hit",
                      front, s < job->nstacks ? "front" : "back", ntab > 1 ? "s" : "", nodes);
        t[0] = ntab > 0 && used && room ? (int)nodes : -1;
        t[1] = tnc;
        t[2] = tnl;
        t[3] = t[0] >= 0 ? ntab : 0;
        t[4] = (int)keys;
        t[5] = uniform ? 0 : nkey;
        if (t[0] >= 0) {
            nodes += (size_t)ntab * per;
            keys += uniform ? 0 : (size_t)ntab * (size_t)nkey;
        }
    }
    d->film_tab_nodes = nodes;
    d->film_key_count = keys;
    d->film_tab = calloc(2 * (nodes > 0 ? nodes : 1), sizeof(float));
    if (!d->film_tab)
        return irid_fail(err, "out of memory for the film tables (%zu nodes)", nodes);
    return 0;
}

static void v3_sub(const double *a, const double *b, double *o)
{
    o[0] = a[0] - b[0];
    o[1] = a[1] - b[1];
    o[2] = a[2] - b[2];
}
static void v3_cross(const double *a, const double *b, double *o)
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}
static int v3_normalize(double *a)
{
    double l = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    if (!(l > 0) || !isfinite(l))
        return -1;
    a[0] /= l;
    a[1] /= l;
    a[2] /= l;
    return 0;
}

/* The reversed copy of stack s, for rays that meet the film from the back of
 * a patch (kernels/render.cl, film_side): the substrate is the incident
 * medium, the films follow in reverse order (thicknesses and modulation
 * layer numbers kept), the ambient is behind them.  stack_n0 holds the
 * substrate's index at 550 nm, but the kernel takes the incident index per
 * wavelength from the substrate's own table (sd[5]).  A
 * substrate that absorbs anywhere in 380-780 nm hides the film from the back
 * (IRID_OBJ_STACK_BACK = -1: the back shows the base only). */
/* For the diffuse base (kernels/render.cl, docs/renderer.md): per nm, the
 * film's underside reflectance seen from the substrate, averaged over the
 * hemisphere with the cosine weight, R = int_0^1 R_under(mu) 2 mu dmu (the
 * totally reflected part beyond the critical angle exactly, 64 midpoints in
 * mu^2 over the rest),
 * and the substrate's n^2, from the host double reference on the reversed
 * stack of the unmodulated films.  out: 2 floats per nm. */
static int stack_underside(const irid_stack *st, float *out, irid_err *err)
{
    irid_medium *rev = malloc(sizeof *rev * (size_t)st->nmedia);
    if (!rev)
        return irid_fail(err, "out of memory");
    for (int m = 0; m < st->nmedia; m++)
        rev[m] = st->media[st->nmedia - 1 - m];
    irid_stack r = *st;
    r.media = rev;
    int rc = 0;
    for (int i = 0; i < IRID_SPEC_COUNT && rc == 0; i++) {
        double l = IRID_SPEC_FIRST + i, ns = 1.0, ks = 0.0, na = 1.0, ka = 0.0, sum = 0;
        rc = irid_stack_nk(st, st->nmedia - 1, l, &ns, &ks, err);
        if (rc == 0)
            rc = irid_stack_nk(st, 0, l, &na, &ka, err);
        /* beyond the critical angle (mu^2 < uc) the film reflects totally: that
         * part of the integral is uc exactly, and the midpoints cover [uc, 1] */
        double uc = ns > na ? 1.0 - (na / ns) * (na / ns) : 0.0;
        enum { NMU = 64 };
        for (int j = 0; j < NMU && rc == 0; j++) {
            double mu = sqrt(uc + (1.0 - uc) * (j + 0.5) / NMU), o[4];
            rc = irid_film_reference(&r, acos(mu), &l, 1, o, err);
            sum += 0.5 * (o[0] + o[1]);
        }
        double rbar = uc + (1.0 - uc) * sum / NMU;
        out[2 * i] = (float)(rbar < 0 ? 0 : rbar > 1 ? 1 : rbar);
        out[2 * i + 1] = (float)(ns * ns);
    }
    free(rev);
    return rc;
}

static int reversed_stack(const irid_render_job *job, int s, render_data *d, int *mi, irid_err *err)
{
    const irid_stack *st = job->stacks[s];
    const int *front = d->stacks + IRID_STACK_INTS * s;
    int *sd = d->stacks + IRID_STACK_INTS * (job->nstacks + s);
    const irid_material *sub = &st->materials[st->media[st->nmedia - 1].material];
    int opaque = 0;
    double n, k, ns;
    for (int i = 0; i < IRID_SPEC_COUNT; i++) {
        if (irid_material_nk(sub, IRID_SPEC_FIRST + i, &n, &k, err) != 0)
            return -1;
        opaque |= k > 0;
    }
    if (irid_material_nk(sub, 550, &ns, &k, err) != 0)
        return -1;
    sd[0] = *mi;
    for (int i = 1; i < IRID_STACK_INTS; i++)
        sd[i] = front[i];
    sd[5] = 1 + st->media[st->nmedia - 1].material; /* enters from the substrate, per wavelength */
    d->stack_n0[job->nstacks + s] = (float)ns;
    for (int m = 0; m < st->nmedia; m++)
        memcpy(d->media + 4 * (*mi + m), d->media + 4 * (front[0] + st->nmedia - 1 - m), sizeof(float) * 4);
    *mi += st->nmedia;
    for (int o = 0; o < job->nobjects; o++)
        if (job->objects[o].stack == s) {
            float *of = d->objects + IRID_OBJ_FLOATS * o;
            of[IRID_OBJ_STACK_BACK] = opaque ? -1.0f : (float)(job->nstacks + s);
        }
    return 0;
}

/* The march's local Lipschitz bounds (render.march.mode "lipschitz",
 * render.cl march): each marched piece's bound of |grad H| from its own
 * parameter speeds, |grad H| <= 2 (lip_base + lip_u / |S_u| + lip_v / |S_v|)
 * with the smallest |S_u|, |S_v| (in its source patch's parameters) on a
 * 9 x 9 grid over the piece (the 2: |grad u| grows off the surface with
 * curvature), then the largest of these over the pieces whose boxes lie
 * within 4 shells (the largest softness s) of its own, into obb[15] of each
 * piece.  A step of at most s from a point within s of piece p reaches
 * points whose closest piece lies within d + 2 s <= 3 s of the start, so
 * within 4 s of p's box: that bound holds along the whole step (render.cl
 * caps Lipschitz steps at the softness).  A degenerate edge (a collapsed
 * row, |S_u| -> 0) then slows only the steps near it, where the global bound
 * slows them everywhere.  An object whose bound was given whole (lip_* 0)
 * keeps it; one without a bound (fixed steps) gets 0. */

static int piece_lipschitz(const irid_render_job *job, const irid_patch_model *m, const int *obj,
                           const float *uv, float *obb, irid_err *err)
{
    const int n = m->count;
    double *L = malloc(sizeof(double) * at_least_one(n)), *box = malloc(sizeof(double) * 6 * at_least_one(n));
    if (!L || !box) {
        free(L);
        free(box);
        return irid_fail(err, "out of memory");
    }
    double soft = 0;
    int any = 0;
    for (int p = 0; p < n; p++) {
        const irid_render_object *ob = &job->objects[obj[p]];
        soft = fmax(soft, ob->softness);
        int np = (m->deg[2 * p] + 1) * (m->deg[2 * p + 1] + 1);
        const double *pt = m->pts + 3 * m->first[p];
        for (int k = 0; k < 3; k++)
            box[6 * p + k] = INFINITY, box[6 * p + 3 + k] = -INFINITY;
        for (int i = 0; i < np; i++)
            for (int k = 0; k < 3; k++) {
                box[6 * p + k] = fmin(box[6 * p + k], pt[3 * i + k]);
                box[6 * p + 3 + k] = fmax(box[6 * p + 3 + k], pt[3 * i + k]);
            }
        L[p] = 0;
        if (!(ob->lipschitz > 0))
            continue;
        any = 1;
        if (!(ob->lip_base + ob->lip_u + ob->lip_v > 0)) {
            L[p] = ob->lipschitz;
            continue;
        }
        double su = INFINITY, sv = INFINITY;
        const double h = 1e-4, eu = uv[4 * p + 1], ev = uv[4 * p + 3];
        for (int i = 0; i <= 8; i++)
            for (int j = 0; j <= 8; j++) {
                double s[3], a[3], b[3];
                irid_ref_eval(m, p, fmin(fmax(i / 8.0, h), 1 - h), fmin(fmax(j / 8.0, h), 1 - h), s, a, b);
                su = fmin(su, sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) / (eu > 0 ? eu : 1));
                sv = fmin(sv, sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]) / (ev > 0 ? ev : 1));
            }
        double l = 2.0 * (ob->lip_base + (ob->lip_u > 0 ? ob->lip_u / su : 0) + (ob->lip_v > 0 ? ob->lip_v / sv : 0));
        L[p] = isfinite(l) && l > 0 ? l : ob->lipschitz;
    }
    /* the neighbourhoods by a sweep along x over the pieces sorted by their
     * boxes' lower x: a piece within 4 s of p's box starts at most the widest
     * piece's width plus 4 s before p's box does */
    irid_piece_x *order = any ? malloc(sizeof *order * at_least_one(n)) : NULL;
    if (any && !order) {
        free(L);
        free(box);
        return irid_fail(err, "out of memory");
    }
    double wmax = 0;
    for (int p = 0; any && p < n; p++) {
        order[p].x = box[6 * p];
        order[p].piece = p;
        wmax = fmax(wmax, box[6 * p + 3] - box[6 * p]);
    }
    if (any)
        qsort(order, (size_t)n, sizeof *order, irid_piece_x_cmp);
    for (int i = 0; i < n; i++) {
        int p = any ? order[i].piece : i;
        double lm = L[p], r = 4.0 * soft;
        int j0 = i;
        while (any && j0 > 0 && order[j0 - 1].x >= box[6 * p] - r - wmax)
            j0--;
        for (int j = j0; any && j < n && order[j].x <= box[6 * p + 3] + r; j++) {
            int q = order[j].piece;
            if (!(L[q] > lm))
                continue;
            double g2 = 0;
            for (int k = 0; k < 3; k++) {
                double g = fmax(0.0, fmax(box[6 * q + k] - box[6 * p + 3 + k], box[6 * p + k] - box[6 * q + 3 + k]));
                g2 += g * g;
            }
            if (g2 <= r * r)
                lm = L[q];
        }
        float f = (float)lm;
        obb[IRID_PIECE_OBB_FLOATS * p + 15] = (double)f < lm ? nextafterf(f, INFINITY) : f;
    }
    free(order);
    free(L);
    free(box);
    return 0;
}

static int build_data(const irid_render_job *job, render_data *d, irid_err *err)
{
    memset(d, 0, sizeof *d);
    /* camera */
    double f[3], r[3], u[3];
    v3_sub(job->at, job->from, f);
    if (v3_normalize(f) != 0)
        return irid_fail(err, "camera: 'from' and 'at' coincide");
    v3_cross(f, job->up, r);
    if (v3_normalize(r) != 0)
        return irid_fail(err, "camera: 'up' is parallel to the view direction");
    v3_cross(r, f, u);
    double th = tan(job->fov_deg * (3.14159265358979323846 / 360.0));
    double aspect = (double)job->width / job->height;
    for (int i = 0; i < 3; i++) {
        d->cam[i] = (float)job->from[i];
        d->cam[3 + i] = (float)f[i];
        d->cam[6 + i] = (float)(r[i] * th * aspect);
        d->cam[9 + i] = (float)(u[i] * th);
    }
    d->cam[12] = (float)job->width;
    d->cam[13] = (float)job->height;

    /* geometry: the exactly intersected objects' patches in one set with one
     * BVH; the marched objects' in another, whose BVH boxes are inflated by
     * the largest shell */
    irid_patch_model all, mall;
    irid_patches_init(&all);
    irid_patches_init(&mall);
    /* the marched objects' patches split into pieces with tight boxes; and
     * the exact objects' curved ones (any degree above 1), into pieces at most
     * 1/8 of the object's diagonal wide (at most 16 a patch): Bezier clipping
     * then starts from a small, nearly flat net whose box few rays meet
     * (seashell 160x120, 16 spp: 3.8 against 5.1 s CPU unsplit) */
    irid_patch_model *split = calloc(at_least_one(job->nobjects), sizeof *split);
    irid_piece_map **maps = calloc(at_least_one(job->nobjects), sizeof *maps);
    if (!split || !maps) {
        free(split);
        free(maps);
        return irid_fail(err, "out of memory");
    }
    int total = 0, rc_split = 0;
    for (int o = 0; o < job->nobjects && rc_split == 0; o++) {
        const irid_render_object *ob = &job->objects[o];
        irid_patches_init(&split[o]);
        if (ob->march && ob->split_extent >= 0 && ob->patches.count > 0) {
            double ext = ob->split_extent;
            if (ext == 0)
                ext = fmax(4.0 * ob->softness, irid_patches_diagonal(&ob->patches) / 64.0);
            irid_split_opts so = {ext, IRID_RENDER_SPLIT_MAX_PIECES};
            rc_split = irid_patches_split(&ob->patches, &so, &split[o], &maps[o], err);
            total += split[o].count;
        } else if (!ob->march && !job->exact_split_off && irid_patches_max_degree(&ob->patches) > 1) {
            irid_split_opts so = {irid_patches_diagonal(&ob->patches) / IRID_RENDER_EXACT_SPLIT_DIV,
                                  IRID_RENDER_EXACT_SPLIT_MAX_PIECES};
            rc_split = irid_patches_split(&ob->patches, &so, &split[o], &maps[o], err);
            total += split[o].count;
        } else {
            total += ob->patches.count;
        }
    }
    d->patch_object = malloc(sizeof(int) * at_least_one(total));
    d->mpatch_object = malloc(sizeof(int) * at_least_one(total));
    d->mpiece_uv = malloc(sizeof(float) * 4 * at_least_one(total));
    d->piece_uv = malloc(sizeof(float) * 4 * at_least_one(total));
    d->objects = calloc(at_least_one(job->nobjects), sizeof(float) * IRID_OBJ_FLOATS);
    if (rc_split == 0 && (!d->patch_object || !d->mpatch_object || !d->mpiece_uv || !d->piece_uv || !d->objects))
        rc_split = irid_fail(err, "out of memory");
    int k = 0, mk = 0;
    double shell = 0, mreach = 0;
    for (int o = 0; o < job->nobjects && rc_split == 0; o++) {
        const irid_render_object *ob = &job->objects[o];
        const irid_patch_model *m = maps[o] ? &split[o] : &ob->patches;
        for (int p = 0; p < m->count; p++) {
            if (irid_patches_add(ob->march ? &mall : &all, m->deg[2 * p], m->deg[2 * p + 1],
                                 m->pts + 3 * m->first[p], err) != 0) {
                rc_split = -1;
                break;
            }
            {
                float *uv = ob->march ? d->mpiece_uv + 4 * mk : d->piece_uv + 4 * k;
                if (maps[o]) {
                    const irid_piece_map *pm = &maps[o][p];
                    uv[0] = (float)pm->u0, uv[1] = (float)(pm->u1 - pm->u0);
                    uv[2] = (float)pm->v0, uv[3] = (float)(pm->v1 - pm->v0);
                } else {
                    uv[0] = 0, uv[1] = 1, uv[2] = 0, uv[3] = 1;
                }
            }
            if (ob->march)
                d->mpatch_object[mk++] = o;
            else
                d->patch_object[k++] = o;
        }
        if (rc_split != 0)
            break;
        float *of = d->objects + IRID_OBJ_FLOATS * o;
        of[IRID_OBJ_STACK] = (float)ob->stack;
        of[IRID_OBJ_BASE] = (float)ob->base;
        of[IRID_OBJ_ALBEDO_K] = (float)ob->albedo.kind;
        of[IRID_OBJ_ALBEDO_V] = (float)ob->albedo.value;
        of[IRID_OBJ_BASE_N] = (float)ob->base_n;
        of[IRID_OBJ_ROUGH] = (float)ob->roughness;
        of[IRID_OBJ_ONESIDED] = (float)ob->one_sided;
        of[IRID_OBJ_MARCH] = (float)ob->march;
        of[IRID_OBJ_SOFT] = (float)(ob->softness > 0 ? ob->softness : 1.0);
        of[IRID_OBJ_LIPSCHITZ] = (float)ob->lipschitz;
        of[IRID_OBJ_DENSITY] = (float)ob->density_linear;
        of[IRID_OBJ_THRESHOLD] = (float)ob->threshold;
        of[IRID_OBJ_STEP] = (float)ob->step;
        of[IRID_OBJ_TOL] = (float)ob->tol;
        of[IRID_OBJ_GRAD_H] = (float)(ob->tol > 0 ? 4.0 * ob->tol : 1e-4);
        double reach = ob->reach > 0 && ob->reach < ob->softness ? ob->reach : ob->softness;
        of[IRID_OBJ_REACH] = (float)reach;
        /* (0, not set by irid_specialize_scene: the normal differentiates in everything) */
        unsigned su = ob->shape_uses ? ob->shape_uses : ~0u;
        of[IRID_OBJ_SHAPE_USES] = (float)((su & IRID_MOD_USES_X ? IRID_SHAPE_USES_X : 0) |
                                          (su & (IRID_MOD_USES_U | IRID_MOD_USES_V) ? IRID_SHAPE_USES_UV : 0) |
                                          (su & IRID_MOD_USES_IN ? IRID_SHAPE_USES_IN : 0) |
                                          (ob->shape_uses && ob->shape_in_affine ? IRID_SHAPE_IN_AFFINE : 0));
        of[IRID_OBJ_SHAPE_IN_SLOPE] = ob->shape_in_affine ? (float)ob->shape_in_slope : 0.0f;
        d->any_base |= ob->base != IRID_RBASE_BLACK;
        if (ob->march) {
            d->any_march = 1;
            shell = ob->softness > shell ? ob->softness : shell;
            mreach = reach > mreach ? reach : mreach;
        }
    }
    for (int o = 0; o < job->nobjects; o++) {
        irid_patches_free(&split[o]);
        free(maps[o]);
    }
    for (int o = 0; o < job->nobjects && rc_split == 0; o++)
        d->objects[IRID_OBJ_FLOATS * o + IRID_OBJ_MSHELL] = (float)mreach;
    free(split);
    free(maps);
    if (rc_split != 0) {
        irid_patches_free(&all);
        irid_patches_free(&mall);
        return -1;
    }
    double lo[3], hi[3], mlo[3], mhi[3];
    irid_patches_bounds(&all, lo, hi);
    if (mall.count) {
        irid_patches_bounds(&mall, mlo, mhi);
        for (int i = 0; i < 3; i++) {
            lo[i] = all.count ? fmin(lo[i], mlo[i]) : mlo[i];
            hi[i] = all.count ? fmax(hi[i], mhi[i]) : mhi[i];
        }
    }
    double diag = sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                       (hi[2] - lo[2]) * (hi[2] - lo[2]));
    d->eps = 1e-5 * (diag > 0 && isfinite(diag) ? diag : 1.0);
    int rc = irid_patches_to_buffers(&all, &d->pb, err);
    /* the exact pieces' chord cones and oriented boxes, from the control
     * points the kernel sees */
    if (rc == 0) {
        irid_patch_model af;
        d->piece_cone = malloc(sizeof(float) * 4 * at_least_one(all.count));
        d->piece_obb = malloc(sizeof(float) * IRID_PIECE_OBB_FLOATS * at_least_one(all.count));
        rc = d->piece_cone && d->piece_obb ? irid_patches_copy(&all, &af, err) : irid_fail(err, "out of memory");
        if (rc == 0) {
            irid_patches_round_to_float(&af);
            irid_pieces_chord_cone(&af, d->piece_cone);
            irid_pieces_obb(&af, d->piece_obb);
            irid_patches_free(&af);
        }
    }
    if (rc == 0)
        rc = irid_patches_to_buffers(&mall, &d->mpb, err);
    /* the marched pieces' oriented boxes and edge neighbours (edges within
     * 1e-6 of the scene's diagonal of each other are shared) */
    if (rc == 0) {
        d->mpiece_obb = malloc(sizeof(float) * IRID_PIECE_OBB_FLOATS * at_least_one(mall.count));
        d->mpiece_nbr = malloc(sizeof(int) * 4 * at_least_one(mall.count));
        d->mpiece_crowd = calloc(2 * at_least_one(mall.count), sizeof(int));
        if (!d->mpiece_obb || !d->mpiece_nbr || !d->mpiece_crowd)
            rc = irid_fail(err, "out of memory");
    }
    if (rc == 0) {
        irid_patch_model mf;
        rc = irid_patches_copy(&mall, &mf, err);
        if (rc == 0) {
            irid_patches_round_to_float(&mf);
            irid_pieces_obb(&mf, d->mpiece_obb);
            rc = piece_lipschitz(job, &mall, d->mpatch_object, d->mpiece_uv, d->mpiece_obb, err);
            if (rc == 0)
                rc = irid_pieces_neighbours(&mf, 1e-6 * (diag > 0 && isfinite(diag) ? diag : 1.0), d->mpiece_nbr,
                                        err);
            /* the pieces near another sheet: their seeded distances are
             * checked inside the shell too (render.cl hyper) */
            double *soft = rc == 0 ? malloc(sizeof(double) * at_least_one(mall.count)) : NULL;
            if (rc == 0 && !soft)
                rc = irid_fail(err, "out of memory");
            for (int p = 0; rc == 0 && p < mall.count; p++)
                soft[p] = job->objects[d->mpatch_object[p]].softness;
            if (rc == 0)
                rc = irid_pieces_crowded(&mf, soft, d->mpiece_nbr, IRID_PIECE_CROWD_CAP, d->mpiece_crowd,
                                         &d->mpiece_crowd_list, &d->ncrowd_list, err);
            free(soft);
            irid_patches_free(&mf);
        }
    }
    irid_patches_free(&all);
    irid_patches_free(&mall);
    if (rc != 0 || irid_bvh_build(d->pb.pbox, d->pb.count, 0.0, &d->bvh, err) != 0 ||
        irid_bvh_build(d->mpb.pbox, d->mpb.count, shell, &d->mbvh, err) != 0)
        return -1;

    /* stacks: media, and the n, k of each stack's materials per nm */
    int nmedia = 0, nmat = 0;
    for (int s = 0; s < job->nstacks; s++) {
        nmedia += job->stacks[s]->nmedia;
        nmat += job->stacks[s]->nmaterials;
    }
    /* stack s seen from the front at index s, its reversed copy (seen from the
     * back) at nstacks + s: the same materials, the media in reverse order */
    d->stacks = calloc(at_least_one(2 * job->nstacks), sizeof(int) * IRID_STACK_INTS);
    d->media = calloc(at_least_one(2 * nmedia), sizeof(float) * 4);
    d->mat_nk = calloc(at_least_one(nmat), sizeof(float) * 2 * IRID_SPEC_COUNT);
    d->mat_n550 = calloc(at_least_one(nmat), sizeof(float));
    d->stack_n0 = calloc(at_least_one(2 * job->nstacks), sizeof(float));
    d->stack_under = calloc(at_least_one(2 * IRID_SPEC_COUNT * job->nstacks), sizeof(float));
    if (!d->stacks || !d->media || !d->mat_nk || !d->mat_n550 || !d->stack_n0 || !d->stack_under)
        return irid_fail(err, "out of memory");
    int mi = 0, mm = 0, layer = 1;
    for (int s = 0; s < job->nstacks; s++) {
        const irid_stack *st = job->stacks[s];
        if (irid_stack_validate(st, IRID_SPEC_FIRST, IRID_SPEC_LAST, err) != 0)
            return -1;
        int *sd = d->stacks + IRID_STACK_INTS * s;
        sd[0] = mi;
        sd[1] = st->nmedia;
        sd[2] = !irid_stack_absorbs(st, IRID_SPEC_FIRST, IRID_SPEC_LAST);
        sd[3] = mm;
        sd[4] = st->nmaterials;
        double n0, k0;
        irid_stack_nk(st, 0, 550, &n0, &k0, err);
        d->stack_n0[s] = (float)n0;
        /* a dispersive ambient: its index per wavelength wherever the kernel
         * needs it (sd[6] = 1 + its material), else the constant stack_n0 */
        {
            const irid_material *amb = &st->materials[st->media[0].material];
            double lo = 1e300, hi = -1e300;
            for (int i = 0; i < IRID_SPEC_COUNT; i++) {
                double n, kk;
                if (irid_material_nk(amb, IRID_SPEC_FIRST + i, &n, &kk, err) != 0)
                    return -1;
                lo = fmin(lo, n), hi = fmax(hi, n);
            }
            sd[6] = hi - lo > 1e-7 * hi ? 1 + st->media[0].material : 0;
        }
        int diffuse = 0; /* the underside average only for stacks over a diffuse base */
        for (int o = 0; o < job->nobjects; o++)
            diffuse |= job->objects[o].stack == s && job->objects[o].base == IRID_RBASE_DIFFUSE;
        if (diffuse && stack_underside(st, d->stack_under + 2 * IRID_SPEC_COUNT * (size_t)s, err) != 0)
            return -1;
        for (int m = 0; m < st->nmedia; m++) {
            float *md = d->media + 4 * (mi + m);
            md[0] = (float)st->media[m].material;
            md[1] = (float)st->media[m].d_nm;
            md[2] = (m == 0 || m == st->nmedia - 1) ? 0.0f : (float)(layer++);
        }
        for (int t = 0; t < st->nmaterials; t++) {
            for (int i = 0; i < IRID_SPEC_COUNT; i++) {
                double n, kk;
                if (irid_material_nk(&st->materials[t], IRID_SPEC_FIRST + i, &n, &kk, err) != 0)
                    return -1;
                d->mat_nk[2 * ((mm + t) * IRID_SPEC_COUNT + i)] = (float)n;
                d->mat_nk[2 * ((mm + t) * IRID_SPEC_COUNT + i) + 1] = (float)kk;
            }
            double n, kk;
            irid_material_nk(&st->materials[t], 550, &n, &kk, err);
            d->mat_n550[mm + t] = (float)n;
        }
        mi += st->nmedia;
        if (reversed_stack(job, s, d, &mi, err) != 0)
            return -1;
        mm += st->nmaterials;
    }
    d->nmedia = 2 * nmedia;
    d->nmat = nmat;
    if (film_tables_layout(job, d, err) != 0)
        return -1;

    /* lights and environment */
    if (job->nlights < 0 || job->nlights > IRID_RENDER_MAX_LIGHTS)
        return irid_fail(err, "%d lights: at most %d", job->nlights, IRID_RENDER_MAX_LIGHTS);
    for (int l = 0; l < job->nlights; l++)
        if (light_floats(&job->lights[l], d->lights + IRID_LIGHT_FLOATS * l, err) != 0)
            return -1;
    d->nlights = job->nlights;
    d->env[IRID_ENV_TYPE] = (float)job->env_type;
    d->env[IRID_ENV_INTENSITY] = (float)job->env_intensity;
    d->env[IRID_ENV_ZENITH_K] = (float)job->env_zenith.kind;
    d->env[IRID_ENV_ZENITH_V] = (float)job->env_zenith.value;
    d->env[IRID_ENV_HORIZON_K] = (float)job->env_horizon.kind;
    d->env[IRID_ENV_HORIZON_V] = (float)job->env_horizon.value;
    double up[3] = {job->env_up[0], job->env_up[1], job->env_up[2]};
    if (v3_normalize(up) != 0)
        up[0] = 0, up[1] = 1, up[2] = 0;
    for (int i = 0; i < 3; i++)
        d->env[IRID_ENV_UP + i] = (float)up[i];
    if (job->env_map && job->env_map_w > 0 && job->env_map_h > 0) {
        double rt[9];
        irid_env_map_frame(job->env_up, rt);
        d->env[IRID_ENV_MAP_W] = (float)job->env_map_w;
        d->env[IRID_ENV_MAP_H] = (float)job->env_map_h;
        d->env[IRID_ENV_MAP_INTENSITY] = (float)job->env_map_intensity;
        for (int i = 0; i < 9; i++)
            d->env[IRID_ENV_MAP_FRAME + i] = (float)rt[i];
    }
    if (job->env_type == IRID_RENV_SKY) { /* the daylight sky and its sun (render_sky.h) */
        irid_render_light sun;
        int has_sun;
        if (irid_render_sky_fill(job, up, d->env, &sun, &has_sun, err) != 0)
            return -1;
        if (has_sun) {
            if (d->nlights >= IRID_RENDER_MAX_LIGHTS)
                return irid_fail(err, "%d lights and the sky's sun: at most %d lights in all", job->nlights,
                                 IRID_RENDER_MAX_LIGHTS);
            if (light_floats(&sun, d->lights + IRID_LIGHT_FLOATS * d->nlights, err) != 0)
                return -1;
            d->nlights++;
        }
    }

    /* CIE 1931 and D65/100 per nm; Y of the D65 environment normalises to 1 */
    double ysum = 0;
    for (int i = 0; i < IRID_SPEC_COUNT; i++) {
        double c[3], l = IRID_SPEC_FIRST + i;
        irid_cmf(l, c);
        d->spec[4 * i] = (float)c[0];
        d->spec[4 * i + 1] = (float)c[1];
        d->spec[4 * i + 2] = (float)c[2];
        d->spec[4 * i + 3] = (float)(irid_d65(l) / 100.0);
        ysum += irid_d65(l) / 100.0 * c[1];
    }
    d->inv_ynorm = 1.0 / ysum;
    /* The wavelengths' importance density (render.wavelength_sampling
     * "observer"): constant over each 1-nm bin, 0.8 of it in proportion to the
     * CIE 1931 observer's x + y + z there (the mean of the bin's ends) and 0.2
     * uniform, so that every wavelength keeps a density at least 0.2 of the
     * uniform one; its CDF at the bins' edges, from 0 to 1 exactly. */
    {
        double w[IRID_SPEC_COUNT - 1], sum = 0, acc = 0;
        for (int i = 0; i + 1 < IRID_SPEC_COUNT; i++) {
            const float *a = d->spec + 4 * i, *b = d->spec + 4 * (i + 1);
            w[i] = 0.5 * ((double)a[0] + a[1] + a[2] + b[0] + b[1] + b[2]);
            sum += w[i];
        }
        d->lam_cdf[0] = 0.0f;
        for (int i = 0; i + 1 < IRID_SPEC_COUNT; i++) {
            acc += 0.8 * w[i] / sum + 0.2 / (IRID_SPEC_COUNT - 1);
            d->lam_cdf[i + 1] = (float)acc;
        }
        d->lam_cdf[IRID_SPEC_COUNT - 1] = 1.0f;
    }
    return 0;
}

/* The scene's kernel arguments (kernels/render_buffers.h): one slot per
 * buffer and per scalar, in the list's order. */
#define RB_SLOT(T, name) RBUF_##name,
#define RB_NONE(T, name)
typedef enum rb_slot { IRID_RENDER_SCENE_ARGS(RB_SLOT, RB_NONE) RBUF_COUNT } rb_slot;
#define RV_SLOT(T, name) RVAL_##name,
typedef enum rv_slot { IRID_RENDER_SCENE_ARGS(RB_NONE, RV_SLOT) RVAL_COUNT } rv_slot;

/* the host types of the list's OpenCL C types */
typedef cl_int rb_host_int;
#define RB_ELEM_float sizeof(cl_float)
#define RB_ELEM_int sizeof(cl_int)
#define RB_ELEM_float2 sizeof(cl_float2)
#define RB_ELEM_float4 sizeof(cl_float4)
#define RB_ELEM(T, name) RB_ELEM_##T,
static const size_t rb_elem[RBUF_COUNT] = {IRID_RENDER_SCENE_ARGS(RB_ELEM, RB_NONE)};
#define RB_NAME(T, name) #name,
static const char *const scene_arg_names[] = {IRID_RENDER_SCENE_ARGS(RB_NAME, RB_NAME)};
#define SCENE_ARG_COUNT ((int)(sizeof scene_arg_names / sizeof scene_arg_names[0]))

int irid_render_scene_arg_count(void) { return SCENE_ARG_COUNT; }

const char *irid_render_scene_arg_name(int i)
{
    return i >= 0 && i < SCENE_ARG_COUNT ? scene_arg_names[i] : NULL;
}

/* What each buffer holds: host data and its element count (no default: the
 * compiler names a buffer of the list that has no case here). */
typedef struct rb_src {
    const void *data;
    size_t count; /* elements of the buffer's type */
} rb_src;

static rb_src scene_buffer(const render_data *d, const irid_render_job *job, rb_slot slot)
{
    switch (slot) {
    case RBUF_ctrl: return (rb_src){d->pb.ctrl, 3 * (size_t)d->pb.npts};
    case RBUF_table: return (rb_src){d->pb.table, 4 * (size_t)d->pb.count};
    case RBUF_pbox: return (rb_src){d->pb.pbox, 6 * (size_t)d->pb.count};
    case RBUF_bvh_box: return (rb_src){d->bvh.box, 6 * (size_t)d->bvh.nodes};
    case RBUF_bvh_link: return (rb_src){d->bvh.link, 2 * (size_t)d->bvh.nodes};
    case RBUF_bvh_prim: return (rb_src){d->bvh.prim, (size_t)d->bvh.count};
    case RBUF_patch_object: return (rb_src){d->patch_object, (size_t)d->pb.count};
    case RBUF_piece_uv: return (rb_src){d->piece_uv, (size_t)d->pb.count};
    case RBUF_piece_cone: return (rb_src){d->piece_cone, (size_t)d->pb.count};
    case RBUF_piece_obb: return (rb_src){d->piece_obb, IRID_PIECE_OBB_FLOATS / 4 * (size_t)d->pb.count};
    case RBUF_mctrl: return (rb_src){d->mpb.ctrl, 3 * (size_t)d->mpb.npts};
    case RBUF_mtable: return (rb_src){d->mpb.table, 4 * (size_t)d->mpb.count};
    case RBUF_mpbox: return (rb_src){d->mpb.pbox, 6 * (size_t)d->mpb.count};
    case RBUF_mbvh_box: return (rb_src){d->mbvh.box, 6 * (size_t)d->mbvh.nodes};
    case RBUF_mbvh_link: return (rb_src){d->mbvh.link, 2 * (size_t)d->mbvh.nodes};
    case RBUF_mbvh_prim: return (rb_src){d->mbvh.prim, (size_t)d->mbvh.count};
    case RBUF_mpatch_object: return (rb_src){d->mpatch_object, (size_t)d->mpb.count};
    case RBUF_mpiece_uv: return (rb_src){d->mpiece_uv, (size_t)d->mpb.count};
    case RBUF_mpiece_obb: return (rb_src){d->mpiece_obb, IRID_PIECE_OBB_FLOATS / 4 * (size_t)d->mpb.count};
    case RBUF_mpiece_nbr: return (rb_src){d->mpiece_nbr, 4 * (size_t)d->mpb.count};
    case RBUF_mpiece_crowd: return (rb_src){d->mpiece_crowd, 2 * (size_t)d->mpb.count};
    case RBUF_mpiece_crowd_list: return (rb_src){d->mpiece_crowd_list, (size_t)d->ncrowd_list};
    case RBUF_objects: return (rb_src){d->objects, IRID_OBJ_FLOATS * (size_t)job->nobjects};
    case RBUF_stacks: return (rb_src){d->stacks, IRID_STACK_INTS * 2 * (size_t)job->nstacks};
    case RBUF_media: return (rb_src){d->media, (size_t)d->nmedia};
    case RBUF_mat_nk: return (rb_src){d->mat_nk, IRID_SPEC_COUNT * (size_t)d->nmat};
    case RBUF_mat_n550: return (rb_src){d->mat_n550, (size_t)d->nmat};
    case RBUF_stack_n0: return (rb_src){d->stack_n0, 2 * (size_t)job->nstacks};
    case RBUF_stack_under: return (rb_src){d->stack_under, 2 * IRID_SPEC_COUNT * (size_t)job->nstacks};
    case RBUF_stack_tab: return (rb_src){d->stack_tab, IRID_FILM_TAB_INTS * 2 * (size_t)job->nstacks};
    case RBUF_film_tab: return (rb_src){d->film_tab, d->film_tab_nodes};
    case RBUF_film_key: return (rb_src){NULL, d->film_key_count};
    case RBUF_lights: return (rb_src){d->lights, sizeof d->lights / sizeof d->lights[0]};
    case RBUF_env: return (rb_src){d->env, IRID_ENV_FLOATS + IRID_ENV_TABLE_FLOATS};
    case RBUF_spec: return (rb_src){d->spec, 4 * IRID_SPEC_COUNT};
    case RBUF_lam_cdf: return (rb_src){d->lam_cdf, IRID_SPEC_COUNT};
    case RBUF_envmap:
        return (rb_src){job->env_map, job->env_map ? (size_t)job->env_map_w * job->env_map_h : 0};
    case RBUF_COUNT: break;
    }
    return (rb_src){NULL, 0};
}

static rb_host_int scene_value(const render_data *d, const irid_render_job *job, rv_slot slot)
{
    (void)job; /* every value is in d (nlights counts the sky's sun) */
    switch (slot) {
    case RVAL_npatches: return d->pb.count;
    case RVAL_nodes: return d->bvh.nodes;
    case RVAL_mnpatches: return d->mpb.count;
    case RVAL_mnodes: return d->mbvh.nodes;
    case RVAL_nlights: return d->nlights;
    case RVAL_COUNT: break;
    }
    return 0;
}

/* The scene's arguments of render.cl's kernels, from argument *a on. */
static int set_scene_args(cl_kernel k, cl_uint *a, const render_data *d, const cl_mem *bufs,
                          const irid_render_job *job, irid_err *err)
{
#define SET_BUF(T, name) IRID_CL_TRY(err, clSetKernelArg(k, (*a)++, sizeof(cl_mem), &bufs[RBUF_##name]));
#define SET_VAL(T, name)                                                                           \
    {                                                                                              \
        rb_host_##T v = scene_value(d, job, RVAL_##name);                                          \
        IRID_CL_TRY(err, clSetKernelArg(k, (*a)++, sizeof v, &v));                                 \
    }
    IRID_RENDER_SCENE_ARGS(SET_BUF, SET_VAL)
#undef SET_BUF
#undef SET_VAL
    return 0;
}

/* Everything a launch needs: host data, device buffers, the program. */
typedef struct render_ctx {
    render_data d;
    cl_mem cam;
    cl_mem bufs[RBUF_COUNT];
    irid_program prog;
    int have_data;
} render_ctx;

static void ctx_close(render_ctx *c)
{
    if (c->cam)
        clReleaseMemObject(c->cam);
    for (int i = 0; i < RBUF_COUNT; i++)
        if (c->bufs[i])
            clReleaseMemObject(c->bufs[i]);
    irid_program_release(&c->prog);
    if (c->have_data)
        render_data_free(&c->d);
    memset(c, 0, sizeof *c);
}

/* The arguments film_table_build and film_table_check share, from the
 * first: the ambient index, the scene, the stack, the table's node counts
 * and offset, and the point (x, y, z, u, v) whose film it holds (q; NULL:
 * the origin, an unmodulated stack's film is the same everywhere). */
static int table_args(cl_kernel k, cl_uint *a, cl_float n_amb, const render_data *d, const cl_mem *bufs,
                      const irid_render_job *job, cl_int stack, cl_int nc, cl_int nl, cl_int off, const double *q,
                      irid_err *err)
{
    IRID_CL_TRY(err, clSetKernelArg(k, (*a)++, sizeof n_amb, &n_amb));
    if (set_scene_args(k, a, d, bufs, job, err) != 0)
        return -1;
    IRID_CL_TRY(err, clSetKernelArg(k, (*a)++, sizeof stack, &stack));
    IRID_CL_TRY(err, clSetKernelArg(k, (*a)++, sizeof nc, &nc));
    IRID_CL_TRY(err, clSetKernelArg(k, (*a)++, sizeof nl, &nl));
    IRID_CL_TRY(err, clSetKernelArg(k, (*a)++, sizeof off, &off));
    for (int i = 0; i < 5; i++) {
        cl_float v = q ? (float)q[i] : 0.0f;
        IRID_CL_TRY(err, clSetKernelArg(k, (*a)++, sizeof v, &v));
    }
    return 0;
}

/* Fill the film tables on the device (film_table_build), check each at
 * FILM_TAB_CHECK_POINTS random points against direct evaluation
 * (film_table_check) and give up any whose error exceeds FILM_TAB_MAX_ERR
 * (its stack is then evaluated directly); the outcome is appended to
 * features (--verbose) and logged.  lanes: the kernel's wavelengths per
 * evaluation (IRID_RENDER_GROUPS x IRID_WIDTH). */
static int film_tables_build(render_ctx *c, irid_cl *cl, const irid_render_job *job, int lanes,
                             char *features, size_t fcap, irid_err *err)
{
    render_data *d = &c->d;
    cl_int rc;
    int status = -1, ns = 2 * job->nstacks, changed = 0, ntab = 0, ndrop = 0, nslice = 0;
    double worst = 0;
    float *e = malloc(sizeof(float) * FILM_TAB_CHECK_POINTS);
    cl_mem eb = clCreateBuffer(cl->context, CL_MEM_WRITE_ONLY, sizeof(float) * FILM_TAB_CHECK_POINTS, NULL, &rc);
    cl_kernel kb = NULL, kc = NULL, kg = NULL;
    if (rc != CL_SUCCESS || !e) {
        irid_cl_fail(err, "clCreateBuffer", rc);
        goto out;
    }
    kb = clCreateKernel(c->prog.program, "film_table_build", &rc);
    if (rc == CL_SUCCESS)
        kc = clCreateKernel(c->prog.program, "film_table_check", &rc);
    if (rc == CL_SUCCESS)
        kg = clCreateKernel(c->prog.program, "film_table_ghosts", &rc);
    if (rc != CL_SUCCESS) {
        irid_cl_fail(err, "clCreateKernel", rc);
        goto out;
    }
    for (int s = 0; s < ns; s++) {
        int *t = d->stack_tab + IRID_FILM_TAB_INTS * s;
        if (t[0] < 0)
            continue;
        const irid_render_object *ob = NULL;
        for (int o = 0; o < job->nobjects; o++)
            if (job->objects[o].stack == s % job->nstacks)
                ob = &job->objects[o];
        /* both sides are entered with the front stack's ambient index (film_side) */
        cl_float n_amb = d->stack_n0[s % job->nstacks];
        double worst_s = 0;
        for (int k = 0; k < t[3]; k++) {
            /* a slice's table is built where its parameters were found; an
             * unmodulated stack's anywhere */
            const double *q = t[5] > 0 && ob ? ob->film_slice[k] : NULL;
            cl_int stack = s, nc = t[1], nl = t[2], off = t[0] + k * (t[1] + 2) * (t[2] + 2);
            cl_int npts = FILM_TAB_CHECK_POINTS;
            cl_int nkey = t[5], key_off = t[4] + k * t[5];
            cl_uint a = 0;
            if (table_args(kb, &a, n_amb, d, c->bufs, job, stack, nc, nl, off, q, err) != 0)
                goto out;
            IRID_CL_TRY(err, clSetKernelArg(kb, a++, sizeof nkey, &nkey));
            IRID_CL_TRY(err, clSetKernelArg(kb, a++, sizeof key_off, &key_off));
            IRID_CL_TRY(err, clSetKernelArg(kb, a++, sizeof(cl_mem), &c->bufs[RBUF_film_tab]));
            IRID_CL_TRY(err, clSetKernelArg(kb, a++, sizeof(cl_mem), &c->bufs[RBUF_film_key]));
            /* a work item per cos node and run of the kernel's lanes (wavelengths) */
            size_t items = (size_t)nc * (size_t)((nl + lanes - 1) / lanes);
            size_t local = 16, global = (items + local - 1) / local * local;
            IRID_CL_TRY(err, clEnqueueNDRangeKernel(cl->queue, kb, 1, NULL, &global, &local, 0, NULL, NULL));
            for (cl_int pass = 0; pass < 2; pass++) { /* the ghost nodes: row ends, then the end rows */
                a = 0;
                IRID_CL_TRY(err, clSetKernelArg(kg, a++, sizeof nc, &nc));
                IRID_CL_TRY(err, clSetKernelArg(kg, a++, sizeof nl, &nl));
                IRID_CL_TRY(err, clSetKernelArg(kg, a++, sizeof off, &off));
                IRID_CL_TRY(err, clSetKernelArg(kg, a++, sizeof pass, &pass));
                IRID_CL_TRY(err, clSetKernelArg(kg, a++, sizeof(cl_mem), &c->bufs[RBUF_film_tab]));
                size_t gn = pass == 0 ? (size_t)nc : (size_t)nl + 2, gg = (gn + local - 1) / local * local;
                IRID_CL_TRY(err, clEnqueueNDRangeKernel(cl->queue, kg, 1, NULL, &gg, &local, 0, NULL, NULL));
            }
            a = 0;
            if (table_args(kc, &a, n_amb, d, c->bufs, job, stack, nc, nl, off, q, err) != 0)
                goto out;
            IRID_CL_TRY(err, clSetKernelArg(kc, a++, sizeof npts, &npts));
            IRID_CL_TRY(err, clSetKernelArg(kc, a++, sizeof(cl_mem), &eb));
            global = ((size_t)npts + local - 1) / local * local;
            IRID_CL_TRY(err, clEnqueueNDRangeKernel(cl->queue, kc, 1, NULL, &global, &local, 0, NULL, NULL));
            IRID_CL_TRY(err, clEnqueueReadBuffer(cl->queue, eb, CL_TRUE, 0, sizeof(float) * npts, e, 0, NULL, NULL));
            double m = 0;
            for (int p = 0; p < npts && m == m; p++)
                m = !(e[p] <= m) ? e[p] : m; /* a NaN counts as too large, and stays */
            worst_s = m > worst_s || m != m ? m : worst_s;
        }
        if (!(worst_s <= FILM_TAB_MAX_ERR)) {
            irid_logf(IRID_LOG_VERBOSE,
                      "render: stack %d (%s): its %d x %d film table%s off by %.3g at %d random points "
                      "(more than %.0e): evaluated at every hit instead",
                      s % job->nstacks, s < job->nstacks ? "front" : "back", t[1], t[2],
                      t[3] > 1 ? "s are" : " is", worst_s, FILM_TAB_CHECK_POINTS, FILM_TAB_MAX_ERR);
            t[0] = -1;
            changed = 1;
            ndrop++;
        } else {
            if (t[5] > 0) {
                nslice += t[3];
                irid_logf(IRID_LOG_VERBOSE,
                          "render: stack %d (%s): its modulated film is tabulated at %d parameter set%s that "
                          "recur over regions of its object (%s)",
                          s % job->nstacks, s < job->nstacks ? "front" : "back", t[3], t[3] > 1 ? "s" : "",
                          "host/render/film_slices.c");
            } else
                ntab++;
            worst = worst_s > worst ? worst_s : worst;
        }
    }
    if (changed)
        IRID_CL_TRY(err, clEnqueueWriteBuffer(cl->queue, c->bufs[RBUF_stack_tab], CL_TRUE, 0,
                                              sizeof(int) * IRID_FILM_TAB_INTS * (size_t)ns, d->stack_tab, 0,
                                              NULL, NULL));
    size_t fl = strlen(features);
    snprintf(features + fl, fcap - fl,
             "; film tables (%d x %d nodes in cos and wavelength, cubic): %d stack sides tabulated and %d "
             "tables at the recurring parameters of modulated ones (largest error %.2g at %d random points "
             "each), %d evaluated directly (error above %.0e)",
             d->stack_tab[1], d->stack_tab[2], ntab, nslice, worst, FILM_TAB_CHECK_POINTS, ndrop, FILM_TAB_MAX_ERR);
    status = 0;
out:
    if (kb)
        clReleaseKernel(kb);
    if (kc)
        clReleaseKernel(kc);
    if (kg)
        clReleaseKernel(kg);
    if (eb)
        clReleaseMemObject(eb);
    free(e);
    return status;
}

/* Build the data, the specialised program and the device buffers. */
static int ctx_open(render_ctx *c, irid_cl *cl, const irid_render_job *job, char *features,
                    size_t fcap, irid_err *err)
{
    memset(c, 0, sizeof *c);
    render_data *dp = &c->d;
    cl_mem *bufs = c->bufs;
    cl_int rc = CL_SUCCESS;
    c->have_data = 1;
    if (build_data(job, dp, err) != 0)
        goto done;
#define d (*dp)
    int w = irid_cl_preferred_width(cl);
    if (job->wavelengths < w)
        w = job->wavelengths >= 16 ? 16 : job->wavelengths >= 8 ? 8 : job->wavelengths >= 4 ? 4 : 1;
    int groups = (job->wavelengths + w - 1) / w;
    int maxdeg = 0, bicubic = 1;
    for (int o = 0; o < job->nobjects; o++) {
        int md = irid_patches_max_degree(&job->objects[o].patches);
        maxdeg = md > maxdeg ? md : maxdeg;
        bicubic &= irid_patches_all_bicubic(&job->objects[o].patches);
    }
    /* A seeded answer is trusted within its object's shell only on a piece
     * that no other sheet comes near (irid_pieces_crowded); on the others it
     * is checked by seeded Newton against the pieces its boxes cannot rule
     * out (render.cl, verify_by_newton); "verified" (2) clips every such
     * patch instead. */
    const int hint = job->march_hint;
    int crowded = 0, many = 0;
    for (int p = 0; d.any_march && p < d.mpb.count; p++) {
        crowded += d.mpiece_crowd[2 * p + 1] != 0;
        many += d.mpiece_crowd[2 * p + 1] < 0;
    }
    char seeded[320];
    snprintf(seeded, sizeof seeded,
             ", plus ray marching of the shape-modulated hypertextures in their inflated boxes (distance "
             "seeded by the previous step: Newton with hand-over, checked by Newton against the pieces of "
             "other sheets near %d of the %d pieces (%d with more than %d such pieces: against all), "
             "clipping fallback)",
             crowded, d.mpb.count, many, IRID_PIECE_CROWD_CAP);
    char opts[1024], general[64] = "";
    if (!bicubic) /* the general-degree Bezier code only when a model needs it */
        snprintf(general, sizeof general, " -DIRID_BZ_GENERAL=%d", maxdeg);
    snprintf(opts, sizeof opts,
             "-DIRID_WIDTH=%d -DIRID_RENDER_GROUPS=%d -DIRID_FILM_TRANSMIT=%d -DIRID_RNG_LDS=%d%s%s%s%s", w,
             groups, d.any_base, !job->independent_samples,
             d.film_tab_nodes > 0 ? " -DIRID_RENDER_FILM_TABLES=1" : "",
             job->modulation_code ? " -DIRID_RENDER_HAVE_MOD=1" : "", general,
             d.any_march ? " -DIRID_RENDER_MARCH=1" : "");
    /* the probe of the branch not taken (render.branches "probe", render.cl):
     * only where a hit can have two branches (a base under some film) and a
     * ray that escapes can see light (an environment, a rect light) */
    int escape_light = d.env[IRID_ENV_INTENSITY] > 0.0f ||
                       (d.env[IRID_ENV_MAP_W] > 0.0f && d.env[IRID_ENV_MAP_INTENSITY] > 0.0f);
    for (int l = 0; l < d.nlights; l++)
        escape_light |= d.lights[IRID_LIGHT_FLOATS * l + IRID_LIGHT_TYPE] == (float)IRID_RLIGHT_RECT;
    const int probe = job->branches != IRID_RENDER_BRANCHES_ONE && d.any_base && escape_light;
    if (probe) {
        size_t n = strlen(opts);
        snprintf(opts + n, sizeof opts - n, " -DIRID_RENDER_PROBE=1");
    }
    /* both branches of the first hit (render.branches "split"): wherever a hit
     * can have two (a base under some film) and a path more than one segment */
    const int split = job->branches == IRID_RENDER_BRANCHES_SPLIT && d.any_base && job->max_depth > 1;
    if (split) {
        size_t n = strlen(opts);
        snprintf(opts + n, sizeof opts - n, " -DIRID_RENDER_SPLIT=1");
    }
    /* lights that rays meet too (rect lights, the sky's sun): their light
     * samples and the branches' rays weighted by the power heuristic
     * (render.mis) */
    int meetable = 0;
    for (int l = 0; l < d.nlights; l++)
        meetable |= d.lights[IRID_LIGHT_FLOATS * l + IRID_LIGHT_TYPE] >= (float)IRID_RLIGHT_SUN;
    const int mis = job->mis != 2 && meetable;
    if (mis) {
        size_t n = strlen(opts);
        snprintf(opts + n, sizeof opts - n, " -DIRID_RENDER_MIS=%d", job->mis == 1 ? 2 : 1);
    }
    if (job->lam_observer) {
        size_t n = strlen(opts);
        snprintf(opts + n, sizeof opts - n, " -DIRID_RENDER_LAM_IS=1");
    }
    if (job->spectral && job->spectral_bins > 1) {
        size_t n = strlen(opts);
        snprintf(opts + n, sizeof opts - n, " -DIRID_RENDER_SPECTRAL=%d", job->spectral_bins);
    }
    if (d.any_march) {
        size_t n = strlen(opts);
        snprintf(opts + n, sizeof opts - n,
                 " -DIRID_RENDER_MARCH_MAX_STEPS=%d -DIRID_RENDER_NORMAL=%d -DIRID_MARCH_RELAX=%.3ff"
                 " -DIRID_RENDER_MARCH_HINT=%d%s%s",
                 job->march_max_steps > 0 ? job->march_max_steps : 512, job->normal_method,
                 job->march_relax >= 1.0 ? job->march_relax : 1.6,
                 hint > 0, hint == 2 ? " -DIRID_BZ_HINT_VERIFY=1" : "",
                 job->shape_code ? " -DIRID_RENDER_HAVE_SHAPE=1" : "");
    }
    snprintf(features, fcap,
             "render kernel: %d wavelengths per sample as %d x %d lanes; transmission %s; "
             "exact Bezier-clipping intersection%s; "
             "patches %s%s",
             groups * w, groups, w,
             d.any_base ? "on (a base under a film)" : "off (every base is black)",
             d.any_march ? (hint == 0 ? ", plus ray marching of the shape-modulated "
                                                   "hypertextures in their inflated boxes (distance by "
                                                   "Bezier clipping at every step)"
                            : hint == 2 ? ", plus ray marching of the shape-modulated "
                                                     "hypertextures in their inflated boxes (distance "
                                                     "seeded by the previous step, verified)"
                                                   : seeded)
                         : "; no ray marching (no shape modulation)",
             bicubic ? "all bicubic (fast path)" : "of general degree",
             job->modulation_code ? "; generated film modulation functions" : "");
    {
        size_t fl = strlen(features);
        snprintf(features + fl, fcap - fl, "; wavelengths %s; %s",
                 job->lam_observer ? "importance-sampled by the CIE observer" : "uniform over 380-780 nm",
                 split && probe ? "both branches of the first hit traced, at later hits the branch not taken "
                                  "probed for the light beyond it"
                 : split ? "both branches of the first hit traced, one branch per later hit (nothing to probe: "
                           "no environment or rect light)"
                 : probe ? "the branch not taken at a hit probed for the light beyond it"
                 : job->branches == IRID_RENDER_BRANCHES_ONE ? "one branch per hit (render.branches \"one\")"
                                                             : "one branch per hit (nothing to split or probe: no base "
                                                               "under a film, a single segment, or no environment or "
                                                               "rect light)");
        fl = strlen(features);
        snprintf(features + fl, fcap - fl, "; %s",
                 mis && job->mis == 1 ? "rect lights and the sun by light samples and by the branches' rays, "
                                        "weighted by the power heuristic (render.mis \"all\")"
                 : mis ? "rect lights and the sun by light samples and by the rough film's reflected rays, weighted "
                         "by the power heuristic; the diffuse base's by light samples alone"
                 : meetable ? "rect lights and the sun by light samples alone (render.mis \"off\")"
                            : "every light by light samples alone (no rect light or sun)");
    }
    char *prelude = NULL;
    size_t pl = (job->modulation_code ? strlen(job->modulation_code) : 0) +
                (job->shape_code ? strlen(job->shape_code) : 0);
    if (pl) {
        prelude = malloc(pl + 2);
        if (!prelude) {
            irid_fail(err, "out of memory");
            goto done;
        }
        snprintf(prelude, pl + 2, "%s\n%s", job->modulation_code ? job->modulation_code : "",
                 job->shape_code ? job->shape_code : "");
    }
    if (job->kernel_defines && job->kernel_defines[0]) { /* a kernel variant, for tests */
        size_t n = strlen(opts);
        if (n + 1 + strlen(job->kernel_defines) >= sizeof opts) {
            irid_fail(err, "render: the kernel options with \"%s\" exceed %zu characters", job->kernel_defines,
                      sizeof opts - 1);
            free(prelude);
            goto done;
        }
        snprintf(opts + n, sizeof opts - n, " %s", job->kernel_defines);
    }
    rc = irid_program_build_ex(cl, "render.cl", prelude, opts, &c->prog, err);
    free(prelude);
    if (rc != 0)
        goto done;
    if (upload(cl, d.cam, sizeof d.cam, &c->cam, err) != 0)
        goto done;
    for (int b = 0; b < RBUF_COUNT; b++) {
        rb_src src = scene_buffer(dp, job, (rb_slot)b);
        if (b == RBUF_film_tab || b == RBUF_film_key) { /* written on the device, by film_table_build */
            bufs[b] = clCreateBuffer(cl->context, CL_MEM_READ_WRITE,
                                     rb_elem[b] * (src.count ? src.count : 1), NULL, &rc);
            if (rc != CL_SUCCESS) {
                irid_cl_fail(err, "clCreateBuffer", rc);
                goto done;
            }
            continue;
        }
        if (upload(cl, src.data, src.count * rb_elem[b], &bufs[b], err) != 0)
            goto done;
    }
    if (d.film_tab_nodes > 0 && film_tables_build(c, cl, job, groups * w, features, fcap, err) != 0)
        goto done;
#undef d
    return 0;
done:
    (void)rc;
    ctx_close(c);
    return -1;
}

int irid_render_run(irid_cl *cl, const irid_render_job *job, float *xyz, irid_render_stats *st,
                    irid_err *err)
{
    /* the whole image on one device: the region path (irid_render_run_region) */
    irid_render_region full = irid_render_region_full(job);
    float *accum = malloc(sizeof(float) * 4 * (size_t)job->width * (size_t)job->height);
    if (!accum) {
        memset(st, 0, sizeof *st);
        return irid_fail(err, "out of memory for a %dx%d image", job->width, job->height);
    }
    int rc = irid_render_run_region(cl, 1, job, &full, accum, st, NULL, err);
    if (rc == 0)
        irid_render_accum_mean(accum, (size_t)job->width * job->height, xyz);
    free(accum);
    return rc;
}

/* The arguments of one of render.cl's test kernels, from argument *a on,
 * given its input and output buffers. */
typedef int (*aux_args_fn)(cl_kernel k, cl_uint *a, render_ctx *c, const irid_render_job *job, cl_mem in,
                           cl_mem out, const void *user, irid_err *err);

/* Run the test kernel `name` over n work items: in_bytes of `in` uploaded,
 * out_floats floats per item read back into out. */
static int run_aux_kernel(irid_cl *cl, const irid_render_job *job, const char *name, const void *in,
                          size_t in_bytes, int n, int out_floats, float *out, aux_args_fn set_args,
                          const void *user, irid_err *err)
{
    render_ctx c;
    char features[1024];
    if (ctx_open(&c, cl, job, features, sizeof features, err) != 0)
        return -1;
    int status = -1;
    cl_int rc;
    cl_mem bi = NULL, bo = NULL;
    size_t out_bytes = sizeof(float) * (size_t)out_floats * (size_t)(n > 0 ? n : 1);
    cl_kernel k = clCreateKernel(c.prog.program, name, &rc);
    if (rc != CL_SUCCESS) {
        irid_cl_fail(err, "clCreateKernel", rc);
        irid_fail_context(err, "kernel %s", name);
        goto done;
    }
    bi = clCreateBuffer(cl->context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, in_bytes, (void *)in, &rc);
    if (rc == CL_SUCCESS)
        bo = clCreateBuffer(cl->context, CL_MEM_WRITE_ONLY, out_bytes, NULL, &rc);
    if (rc != CL_SUCCESS) {
        irid_cl_fail(err, "clCreateBuffer", rc);
        goto done;
    }
    cl_uint a = 0;
    if (set_args(k, &a, &c, job, bi, bo, user, err) != 0)
        goto done;
    size_t local = 16, global = ((size_t)n + local - 1) / local * local;
    rc = clEnqueueNDRangeKernel(cl->queue, k, 1, NULL, &global, &local, 0, NULL, NULL);
    if (rc == CL_SUCCESS)
        rc = clEnqueueReadBuffer(cl->queue, bo, CL_TRUE, 0, sizeof(float) * (size_t)out_floats * (size_t)n, out,
                                 0, NULL, NULL);
    if (rc != CL_SUCCESS) {
        irid_cl_fail(err, "clEnqueueNDRangeKernel/ReadBuffer", rc);
        irid_fail_context(err, "kernel %s", name);
        goto done;
    }
    status = 0;
done:
    if (bi)
        clReleaseMemObject(bi);
    if (bo)
        clReleaseMemObject(bo);
    if (k)
        clReleaseKernel(k);
    ctx_close(&c);
    return status;
}

#define AUX_ARG(v) IRID_CL_TRY(err, clSetKernelArg(k, (*a)++, sizeof(v), &(v)))

static int camera_rays_args(cl_kernel k, cl_uint *a, render_ctx *c, const irid_render_job *job, cl_mem in,
                            cl_mem out, const void *user, irid_err *err)
{
    cl_int ww = job->width, hh = job->height, spp = job->spp, npix = *(const int *)user;
    cl_uint seed = job->seed;
    AUX_ARG(c->cam);
    AUX_ARG(ww);
    AUX_ARG(hh);
    AUX_ARG(spp);
    AUX_ARG(seed);
    AUX_ARG(in);
    AUX_ARG(npix);
    AUX_ARG(out);
    return 0;
}

static int probe_args(cl_kernel k, cl_uint *a, render_ctx *c, const irid_render_job *job, cl_mem in, cl_mem out,
                      const void *user, irid_err *err)
{
    float eps = (float)c->d.eps;
    cl_int n = *(const int *)user;
    AUX_ARG(eps);
    if (set_scene_args(k, a, &c->d, c->bufs, job, err) != 0)
        return -1;
    AUX_ARG(in);
    AUX_ARG(n);
    AUX_ARG(out);
    return 0;
}

#undef AUX_ARG

int irid_render_camera_rays(irid_cl *cl, const irid_render_job *job, const int *pix, int npix,
                            float *out, irid_err *err)
{
    if (npix < 1 || job->spp < 1)
        return irid_fail(err, "camera rays: %d pixels, %d samples", npix, job->spp);
    return run_aux_kernel(cl, job, "render_camera_rays", pix, sizeof(int) * 2 * (size_t)npix, npix * job->spp, 5,
                          out, camera_rays_args, &npix, err);
}

int irid_render_probe(irid_cl *cl, const irid_render_job *job, const float *rays, int n,
                      float *out, irid_err *err)
{
    static const float none[6] = {0, 0, 0, 0, 0, 1};
    return run_aux_kernel(cl, job, "render_probe", n > 0 ? (const void *)rays : (const void *)none,
                          sizeof(float) * 6 * (size_t)(n > 0 ? n : 1), n, 8, out, probe_args, &n, err);
}

int irid_render_occluded(irid_cl *cl, const irid_render_job *job, const float *rays, int n, float *out,
                         irid_err *err)
{
    static const float none[7] = {0, 0, 0, 0, 0, 1, 1};
    return run_aux_kernel(cl, job, "render_occluded", n > 0 ? (const void *)rays : (const void *)none,
                          sizeof(float) * 7 * (size_t)(n > 0 ? n : 1), n, 1, out, probe_args, &n, err);
}

int irid_render_leave(irid_cl *cl, const irid_render_job *job, const float *rays, int n, float *out,
                      irid_err *err)
{
    static const float none[9] = {0, 0, 0, 0, 0, 1, 0, 0, 1};
    return run_aux_kernel(cl, job, "render_leave", n > 0 ? (const void *)rays : (const void *)none,
                          sizeof(float) * 9 * (size_t)(n > 0 ? n : 1), n, 16, out, probe_args, &n, err);
}

long irid_render_peak_rss_kb(void)
{
    struct rusage ru;
    if (getrusage(RUSAGE_SELF, &ru) != 0)
        return 0;
    return ru.ru_maxrss;
}

int irid_render_write_spectral(const float *spectral, int bins, int width, int height,
                               const char *path, irid_err *err)
{
    size_t n = (size_t)width * height;
    float *planes = malloc(sizeof(float) * n * (size_t)bins);
    irid_exr_channel *ch = malloc(sizeof *ch * (size_t)bins);
    char(*names)[64] = malloc(64 * (size_t)bins);
    int rc = -1;
    if (!planes || !ch || !names) {
        irid_fail(err, "out of memory for the spectral image");
        goto out;
    }
    for (int b = 0; b < bins; b++) {
        double l = IRID_SPEC_FIRST + (double)(IRID_SPEC_LAST - IRID_SPEC_FIRST) * b / (bins - 1);
        if (irid_exr_spectral_channel_name(0, l, names[b], 64, err) != 0)
            goto out;
        for (size_t i = 0; i < n; i++)
            planes[(size_t)b * n + i] = spectral[i * bins + b];
        ch[b].name = names[b];
        ch[b].type = IRID_EXR_FLOAT;
        ch[b].data = planes + (size_t)b * n;
    }
    /* the attributes of Fichet, Pacanowski & Wilkie 2021; irid's radiance
     * is relative (the D65 environment of intensity 1 is D65 / D65(560)) */
    irid_exr_attr attrs[2] = {{"spectralLayoutVersion", "1.0"},
                              {"emissiveUnits", "W.m^-2.sr^-1"}};
    irid_exr_header hdr;
    memset(&hdr, 0, sizeof hdr);
    hdr.display.max_x = hdr.data.max_x = width - 1;
    hdr.display.max_y = hdr.data.max_y = height - 1;
    hdr.attrs = attrs;
    hdr.nattrs = 2;
    rc = irid_exr_write(path, &hdr, ch, bins, err);
out:
    free(planes);
    free(ch);
    free(names);
    return rc;
}

int irid_render_write(const float *xyz, int width, int height, const char *exr_path,
                      const char *png_path, double exposure, irid_err *err)
{
    size_t n = (size_t)width * height;
    float *rgba = malloc(sizeof(float) * 4 * n);
    if (!rgba)
        return irid_fail(err, "out of memory");
    for (size_t i = 0; i < n; i++) {
        double x[3] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]}, rgb[3];
        irid_xyz_to_linear_srgb(x, rgb);
        rgba[4 * i] = (float)rgb[0];
        rgba[4 * i + 1] = (float)rgb[1];
        rgba[4 * i + 2] = (float)rgb[2];
        rgba[4 * i + 3] = 1.0f;
    }
    int rc = 0;
    irid_exr_box box = {0, 0, width - 1, height - 1};
    if (exr_path)
        rc = irid_exr_write_rgba_half(exr_path, &box, &box, rgba, err);
    if (rc == 0 && png_path) {
        uint8_t *px = malloc(3 * n);
        if (!px) {
            free(rgba);
            return irid_fail(err, "out of memory");
        }
        irid_preview_image8(rgba, 4, n, exposure, px, 3);
        rc = irid_png_write(png_path, px, width, height, 3, err);
        free(px);
    }
    free(rgba);
    return rc;
}

/* ------------------------------------------------- pieces, several devices
 * irid_render_run_region: a window and a sample range of the image, on one
 * or several devices (one host thread each, tiles from a shared queue).  Per
 * pixel the kernel adds the samples in order onto the accumulator it reads
 * back, so a pixel's sums depend only on its samples, never on the launch
 * split, the tile it fell in or the device that rendered it (of one kind). */
#include <pthread.h>

irid_render_region irid_render_region_full(const irid_render_job *job)
{
    irid_render_region r = {0, job->width, 0, job->height, 0, job->spp};
    return r;
}

int irid_render_region_check(const irid_render_job *job, const irid_render_region *r, irid_err *err)
{
    if (r->x0 < 0 || r->y0 < 0 || r->x1 > job->width || r->y1 > job->height || r->x0 >= r->x1 ||
        r->y0 >= r->y1)
        return irid_fail(err, "crop %d,%d,%d,%d is not a non-empty window of the %dx%d image "
                              "(X0,X1,Y0,Y1 with 0 <= X0 < X1 <= %d, 0 <= Y0 < Y1 <= %d)",
                         r->x0, r->x1, r->y0, r->y1, job->width, job->height, job->width,
                         job->height);
    if (r->sample0 < 0 || r->sample1 > job->spp || r->sample0 >= r->sample1)
        return irid_fail(err, "samples %d:%d are not a non-empty range of the %d samples per pixel "
                              "(A:B with 0 <= A < B <= %d)",
                         r->sample0, r->sample1, job->spp, job->spp);
    return 0;
}

void irid_render_accum_mean(const float *accum, size_t npix, float *xyz)
{
    for (size_t i = 0; i < npix; i++) {
        const float *a = accum + 4 * i;
        float inv = a[3] > 0 ? 1.0f / a[3] : 0.0f;
        xyz[3 * i] = a[0] * inv;
        xyz[3 * i + 1] = a[1] * inv;
        xyz[3 * i + 2] = a[2] * inv;
    }
}

/* What the devices' threads share; mu guards next, done, failed, samples,
 * the progress call and the stats; build_mu runs one program build at a
 * time (the compiled-kernel cache and the compiler are not ours to race). */
typedef struct region_shared {
    const irid_render_job *job;
    const irid_render_region *r;
    float *accum;
    int tile, tiles_x, ntiles;
    int resume; /* accum holds a partial's sums (irid_render_run_region_resume) */
    int next, done, failed;
    int launches; /* so far, all devices (job->test_pause_after) */
    long long samples;
    double t0;
    pthread_mutex_t mu, build_mu;
} region_shared;

typedef struct region_worker {
    region_shared *sh;
    irid_cl *cl;
    int index; /* of the device in the list */
    int tiles;
    int status;
    irid_render_stats st; /* march counts and features of this device */
    irid_err err;
} region_worker;

/* A tile's device buffers (region_work allocates them for the largest tile). */
typedef struct tile_bufs {
    cl_mem accum, spec, stats, accum_sq, active;
} tile_bufs;

/* Launches of samples s_from..s_to-1 onto the tile's accumulators, for
 * every pixel of the tile (nactive 0) or the nactive pixels listed in
 * b->active; each launch as many samples as fill about TARGET_LAUNCH_MS.
 * On a cancel, *cancelled is set (the accumulators hold the launches
 * finished so far). */
static int tile_launches(irid_cl *cl, cl_kernel k, render_ctx *c, const irid_render_job *job,
                         region_shared *sh, int s_from, int s_to, int nactive, int x0, int y0, int tw,
                         int th, const tile_bufs *b, double *ms_per_sample, int *cancelled, irid_err *err)
{
    int tile = job->tile > 0 ? job->tile : 32;
    int nwork = nactive > 0 ? nactive : tw * th;
    float eps = (float)c->d.eps, inv_ynorm = (float)c->d.inv_ynorm;
    for (int s0 = s_from; s0 < s_to;) {
        if (job->test_pause_after > 0) {
            pthread_mutex_lock(&sh->mu);
            int n = sh->launches++;
            pthread_mutex_unlock(&sh->mu);
            if (n == job->test_pause_after && job->test_pause)
                job->test_pause(job->test_pause_user);
        }
        if (job->cancel && *job->cancel) { /* checked at every launch */
            *cancelled = 1;
            return irid_fail(err, "render cancelled");
        }
        int ns = *ms_per_sample > 0 ? (int)(TARGET_LAUNCH_MS / *ms_per_sample) : 1;
        if (ns < 1 || job->test_pause_after > 0)
            ns = 1;
        if (ns > s_to - s0)
            ns = s_to - s0;
        cl_uint a = 0;
        cl_uint seed = job->seed;
        cl_int ww = job->width, hh = job->height, spp = job->spp, depth = job->max_depth;
        cl_int cx0 = x0, cy0 = y0, ctw = tw, cth = th, cs0 = s0, cns = ns, cna = nactive;
#define RARG(v) IRID_CL_TRY(err, clSetKernelArg(k, a++, sizeof(v), &(v)))
        RARG(c->cam);
        RARG(ww);
        RARG(hh);
        RARG(cx0);
        RARG(cy0);
        RARG(ctw);
        RARG(cth);
        RARG(cs0);
        RARG(cns);
        RARG(spp);
        RARG(seed);
        RARG(depth);
        RARG(eps);
        RARG(inv_ynorm);
        if (set_scene_args(k, &a, &c->d, c->bufs, job, err) != 0)
            return -1;
        RARG(b->accum);
        RARG(b->spec);
        RARG(b->stats);
        RARG(b->accum_sq);
        RARG(b->active);
        RARG(cna);
#undef RARG
        size_t local = 16, global = ((size_t)nwork + local - 1) / local * local;
        cl_event ev;
        IRID_CL_TRY(err, clEnqueueNDRangeKernel(cl->queue, k, 1, NULL, &global, &local, 0, NULL, &ev));
        double ms = irid_event_ms(ev);
        clReleaseEvent(ev);
        if (ms > 0)
            *ms_per_sample = ms / ns * ((double)tile * tile / nwork);
        s0 += ns;
    }
    return 0;
}

/* Adaptive sampling's estimate of how far pixel a's mean (sums a, squares
 * q, 4 floats each) is from converged, in CIEDE2000 units: the standard
 * error of the mean of each of X, Y, Z (the samples' variance / n), each
 * turned into the CIEDE2000 between the mean and the mean moved by it, summed
 * in quadrature.  Infinite below 2 samples. */
static double pixel_error(const float *a, const float *q, const double white[3])
{
    double n = a[3];
    if (n < 2)
        return INFINITY;
    double m[3], se[3], e2 = 0;
    for (int ch = 0; ch < 3; ch++) {
        m[ch] = a[ch] / n;
        double var = (q[ch] / n - m[ch] * m[ch]) * n / (n - 1);
        se[ch] = sqrt(var > 0 ? var / n : 0);
    }
    for (int ch = 0; ch < 3; ch++) {
        double p[3] = {m[0], m[1], m[2]};
        p[ch] += se[ch];
        double e = irid_ciede2000_xyz(m, p, white);
        e2 += e * e;
    }
    return sqrt(e2);
}

/* The samples of adaptive round after n samples (of spp, first round m):
 * about half as many again, whole multiples of m. */
static int adaptive_next(int n, int m, int spp)
{
    int add = n / 2 / m * m;
    int next = n + (add > m ? add : m);
    return next < spp ? next : spp;
}

/* The launches of one tile (x0, y0, tw x th, image coordinates) on one
 * device: samples start..r->sample1-1 accumulated on the device onto acc's
 * sums when resume (else onto zero), read back into acc (4 floats per
 * pixel) and sta (the march counts).  With job->adaptive_error > 0 (and
 * then start 0, r->sample1 spp) every pixel first gets adaptive_min_spp
 * samples; then, round by round, the pixels whose estimated error
 * (pixel_error) is still above adaptive_error get more, until none is or
 * they have spp: a pixel's samples are always its first n, and whether it
 * gets more depends on its own sums only, so a crop or another tiling gives
 * the same pixels.  *samples gets the pixel-samples rendered.  On a cancel,
 * acc gets the sums of the launches finished so far and *cancelled is set. */
static int region_tile(irid_cl *cl, cl_kernel k, render_ctx *c, const irid_render_job *job,
                       region_shared *sh, int start, int resume, int x0, int y0, int tw, int th,
                       const tile_bufs *b, double *ms_per_sample, float *acc, float *acc_sq, int *act,
                       cl_uint *sta, float *sacc, long long *samples, int *cancelled, irid_err *err)
{
    const irid_render_region *r = sh->r;
    static const float zero = 0.0f;
    static const cl_uint uzero = 0;
    int nbins = job->spectral && job->spectral_bins > 1 ? job->spectral_bins : 0;
    size_t npx = (size_t)tw * th;
    if (resume)
        IRID_CL_TRY(err, clEnqueueWriteBuffer(cl->queue, b->accum, CL_TRUE, 0, sizeof(float) * 4 * npx, acc,
                                              0, NULL, NULL));
    else
        IRID_CL_TRY(err, clEnqueueFillBuffer(cl->queue, b->accum, &zero, sizeof zero, 0,
                                             sizeof(float) * 4 * npx, 0, NULL, NULL));
    IRID_CL_TRY(err, clEnqueueFillBuffer(cl->queue, b->accum_sq, &zero, sizeof zero, 0,
                                         sizeof(float) * 4 * npx, 0, NULL, NULL));
    if (nbins)
        IRID_CL_TRY(err, clEnqueueFillBuffer(cl->queue, b->spec, &zero, sizeof zero, 0,
                                             sizeof(float) * 2 * nbins * npx, 0, NULL, NULL));
    IRID_CL_TRY(err, clEnqueueFillBuffer(cl->queue, b->stats, &uzero, sizeof uzero, 0,
                                         sizeof(cl_uint) * IRID_RSTAT_COUNT * npx, 0, NULL, NULL));
    int rc;
    if (job->adaptive_error > 0) {
        double white[3];
        irid_d65_white_xyz(white);
        int m = job->adaptive_min_spp > 0 ? job->adaptive_min_spp : 16;
        int n = m < r->sample1 ? m : r->sample1;
        rc = tile_launches(cl, k, c, job, sh, 0, n, 0, x0, y0, tw, th, b, ms_per_sample, cancelled, err);
        *samples = (long long)n * (long long)npx;
        while (rc == 0 && n < r->sample1) {
            IRID_CL_TRY(err, clEnqueueReadBuffer(cl->queue, b->accum, CL_TRUE, 0, sizeof(float) * 4 * npx,
                                                 acc, 0, NULL, NULL));
            IRID_CL_TRY(err, clEnqueueReadBuffer(cl->queue, b->accum_sq, CL_TRUE, 0,
                                                 sizeof(float) * 4 * npx, acc_sq, 0, NULL, NULL));
            int na = 0;
            for (size_t i = 0; i < npx; i++)
                if (acc[4 * i + 3] == (float)n && pixel_error(acc + 4 * i, acc_sq + 4 * i, white) > job->adaptive_error)
                    act[na++] = (int)i;
            if (na == 0)
                break;
            IRID_CL_TRY(err, clEnqueueWriteBuffer(cl->queue, b->active, CL_TRUE, 0, sizeof(int) * (size_t)na,
                                                  act, 0, NULL, NULL));
            int next = adaptive_next(n, m, r->sample1);
            rc = tile_launches(cl, k, c, job, sh, n, next, na, x0, y0, tw, th, b, ms_per_sample, cancelled,
                               err);
            *samples += (long long)(next - n) * na;
            n = next;
        }
    } else {
        rc = tile_launches(cl, k, c, job, sh, start, r->sample1, 0, x0, y0, tw, th, b, ms_per_sample,
                           cancelled, err);
        *samples = (long long)(r->sample1 - start) * (long long)npx;
    }
    if (rc != 0) {
        if (*cancelled) /* the samples so far onto the sums it began with */
            IRID_CL_TRY(err, clEnqueueReadBuffer(cl->queue, b->accum, CL_TRUE, 0, sizeof(float) * 4 * npx,
                                                 acc, 0, NULL, NULL));
        return rc;
    }
    IRID_CL_TRY(err, clEnqueueReadBuffer(cl->queue, b->accum, CL_TRUE, 0, sizeof(float) * 4 * npx, acc, 0,
                                         NULL, NULL));
    IRID_CL_TRY(err, clEnqueueReadBuffer(cl->queue, b->stats, CL_TRUE, 0, sizeof(cl_uint) * IRID_RSTAT_COUNT * npx, sta, 0,
                                         NULL, NULL));
    if (nbins) { /* the spectral image: per bin, the radiance sum over its sample count */
        IRID_CL_TRY(err, clEnqueueReadBuffer(cl->queue, b->spec, CL_TRUE, 0, sizeof(float) * 2 * nbins * npx,
                                             sacc, 0, NULL, NULL));
        for (int y = 0; y < th; y++)
            for (int x = 0; x < tw; x++) {
                const float *a = sacc + 2 * (size_t)nbins * (y * tw + x);
                float *o = job->spectral + (size_t)nbins * ((size_t)(y0 + y) * job->width + x0 + x);
                for (int bn = 0; bn < nbins; bn++)
                    o[bn] = a[2 * bn + 1] > 0 ? a[2 * bn] / a[2 * bn + 1] : 0.0f;
            }
    }
    return 0;
}

/* One device's thread: build its program and buffers, then take tiles
 * until the queue is empty or another device failed. */
static void *region_work(void *arg)
{
    region_worker *w = arg;
    region_shared *sh = w->sh;
    const irid_render_job *job = sh->job;
    const irid_render_region *r = sh->r;
    irid_cl *cl = w->cl;
    int tile = sh->tile;
    cl_int rc = CL_SUCCESS;
    cl_kernel k = NULL;
    tile_bufs b = {NULL, NULL, NULL, NULL, NULL};
    float *acc = NULL, *sacc = NULL, *acc_sq = NULL;
    int *act = NULL;
    cl_uint *sta = NULL;
    render_ctx c;
    int have_ctx = 0;
    int nbins = job->spectral && job->spectral_bins > 1 ? job->spectral_bins : 0;
    w->status = -1;
    pthread_mutex_lock(&sh->build_mu);
    int orc = ctx_open(&c, cl, job, w->st.features, sizeof w->st.features, &w->err);
    pthread_mutex_unlock(&sh->build_mu);
    if (orc != 0)
        goto done;
    have_ctx = 1;
    k = clCreateKernel(c.prog.program, "render_tile", &rc);
    if (rc != CL_SUCCESS) {
        irid_cl_fail(&w->err, "clCreateKernel", rc);
        goto done;
    }
    size_t tpx = (size_t)tile * tile;
    b.accum = clCreateBuffer(cl->context, CL_MEM_READ_WRITE, sizeof(float) * 4 * tpx, NULL, &rc);
    if (rc == CL_SUCCESS)
        b.spec = clCreateBuffer(cl->context, CL_MEM_READ_WRITE,
                                sizeof(float) * 2 * (size_t)(nbins ? nbins : 1) * tpx, NULL, &rc);
    if (rc == CL_SUCCESS)
        b.stats = clCreateBuffer(cl->context, CL_MEM_READ_WRITE, sizeof(cl_uint) * IRID_RSTAT_COUNT * tpx, NULL, &rc);
    if (rc == CL_SUCCESS)
        b.accum_sq = clCreateBuffer(cl->context, CL_MEM_READ_WRITE, sizeof(float) * 4 * tpx, NULL, &rc);
    if (rc == CL_SUCCESS)
        b.active = clCreateBuffer(cl->context, CL_MEM_READ_ONLY, sizeof(int) * tpx, NULL, &rc);
    acc = malloc(sizeof(float) * 4 * tpx);
    acc_sq = malloc(sizeof(float) * 4 * tpx);
    act = malloc(sizeof(int) * tpx);
    sta = malloc(sizeof(cl_uint) * IRID_RSTAT_COUNT * tpx);
    sacc = nbins ? malloc(sizeof(float) * 2 * (size_t)nbins * tpx) : NULL;
    if (rc != CL_SUCCESS || !acc || !acc_sq || !act || !sta || (nbins && !sacc)) {
        irid_cl_fail(&w->err, "clCreateBuffer", rc);
        goto done;
    }
    double ms_per_sample = -1;
    for (;;) {
        /* the first tile of each device is its own (tile = the device's
         * number), so that every device renders when there are enough tiles;
         * after it, the next tile of the queue */
        pthread_mutex_lock(&sh->mu);
        int t = -1;
        if (!sh->failed) {
            if (w->tiles == 0 && w->index < sh->ntiles)
                t = w->index;
            else if (sh->next < sh->ntiles)
                t = sh->next++;
        }
        pthread_mutex_unlock(&sh->mu);
        if (t < 0)
            break;
        int x0 = r->x0 + (t % sh->tiles_x) * tile, y0 = r->y0 + (t / sh->tiles_x) * tile;
        int tw = r->x1 - x0 < tile ? r->x1 - x0 : tile;
        int th = r->y1 - y0 < tile ? r->y1 - y0 : tile;
        int rw = r->x1 - r->x0;
        float *tacc = sh->accum + 4 * ((size_t)(y0 - r->y0) * rw + (x0 - r->x0));
        int start = r->sample0; /* the tile's first sample still to render */
        if (sh->resume) { /* the partial's sums (a count, the same over the tile: checked) */
            start += (int)tacc[3];
            for (int y = 0; y < th; y++)
                memcpy(acc + 4 * (size_t)y * tw, tacc + 4 * (size_t)y * rw, sizeof(float) * 4 * tw);
        }
        long long done_samples = 0;
        if (start < r->sample1) {
            int stopped = 0;
            int trc = region_tile(cl, k, &c, job, sh, start, sh->resume, x0, y0, tw, th, &b, &ms_per_sample,
                                  acc, acc_sq, act, sta, sacc, &done_samples, &stopped, &w->err);
            if (trc == 0 || stopped) /* a cancel keeps the samples finished so far */
                for (int y = 0; y < th; y++)
                    memcpy(tacc + 4 * (size_t)y * rw, acc + 4 * (size_t)y * tw, sizeof(float) * 4 * tw);
            if (trc != 0) {
                irid_fail_context(&w->err, "device %d (%s), tile at %d,%d", cl->device_index,
                                  cl->device_name, x0, y0);
                goto done;
            }
            for (int i = 0; i < tw * th; i++) {
                const cl_uint *si = sta + IRID_RSTAT_COUNT * i;
                w->st.march_queries += si[0];
                w->st.march_clipped += si[1];
                w->st.march_steps += si[2];
                w->st.march_exhausted += si[3];
                w->st.film_tabulated += si[4];
                w->st.film_evaluated += si[5];
                w->st.march_balls += si[6];
                w->st.march_reseeds += si[7];
            }
        }
        w->tiles++;
        pthread_mutex_lock(&sh->mu);
        sh->done++;
        sh->samples += done_samples;
        if (job->progress)
            job->progress(job->progress_user, sh->done, sh->ntiles, now_s() - sh->t0, sh->samples);
        pthread_mutex_unlock(&sh->mu);
    }
    w->status = 0;
done:
    if (w->status != 0) {
        pthread_mutex_lock(&sh->mu);
        sh->failed = 1;
        pthread_mutex_unlock(&sh->mu);
    }
    cl_mem *bl[] = {&b.accum, &b.spec, &b.stats, &b.accum_sq, &b.active};
    for (size_t i = 0; i < sizeof bl / sizeof bl[0]; i++)
        if (*bl[i])
            clReleaseMemObject(*bl[i]);
    if (k)
        clReleaseKernel(k);
    free(acc);
    free(acc_sq);
    free(act);
    free(sta);
    free(sacc);
    if (have_ctx)
        ctx_close(&c);
    return NULL;
}

#define REGION_MAX_DEVICES 64

int irid_render_run_region(irid_cl *cls, int ncl, const irid_render_job *job,
                           const irid_render_region *r, float *accum, irid_render_stats *st,
                           int *tiles_per_device, irid_err *err)
{
    return irid_render_run_region_resume(cls, ncl, job, r, accum, 0, st, tiles_per_device, err);
}

/* A partial's counts: whole numbers in 0..n, the same over each tile, and
 * no sums where nothing is done. */
static int check_partial(const irid_render_job *job, const irid_render_region *r, const float *accum,
                         irid_err *err)
{
    int tile = job->tile > 0 ? job->tile : 32, n = r->sample1 - r->sample0;
    int rw = r->x1 - r->x0;
    for (int y = r->y0; y < r->y1; y++)
        for (int x = r->x0; x < r->x1; x++) {
            const float *a = accum + 4 * ((size_t)(y - r->y0) * rw + (x - r->x0));
            int tx = r->x0 + (x - r->x0) / tile * tile, ty = r->y0 + (y - r->y0) / tile * tile;
            float first = accum[4 * ((size_t)(ty - r->y0) * rw + (tx - r->x0)) + 3];
            if (!(a[3] >= 0.0f && a[3] <= (float)n && a[3] == floorf(a[3])))
                return irid_fail(err, "partial render: pixel %d,%d has a sample count %g, not a "
                                      "whole number in 0..%d", x, y, (double)a[3], n);
            if (a[3] != first)
                return irid_fail(err, "partial render: pixel %d,%d has %g samples but its tile (at "
                                      "%d,%d, %d px) %g: render tiles of another size?",
                                 x, y, (double)a[3], tx, ty, tile, (double)first);
            if (a[3] == 0.0f && (a[0] != 0.0f || a[1] != 0.0f || a[2] != 0.0f))
                return irid_fail(err, "partial render: pixel %d,%d has no samples but non-zero sums",
                                 x, y);
        }
    return 0;
}

int irid_render_run_region_resume(irid_cl *cls, int ncl, const irid_render_job *job,
                                  const irid_render_region *r, float *accum, int resume,
                                  irid_render_stats *st, int *tiles_per_device, irid_err *err)
{
    memset(st, 0, sizeof *st);
    if (ncl < 1 || ncl > REGION_MAX_DEVICES)
        return irid_fail(err, "render: %d devices given (1..%d)", ncl, REGION_MAX_DEVICES);
    if (irid_render_region_check(job, r, err) != 0)
        return -1;
    if (job->spectral && (ncl != 1 || r->x0 != 0 || r->y0 != 0 || r->x1 != job->width ||
                          r->y1 != job->height || r->sample0 != 0 || r->sample1 != job->spp))
        return irid_fail(err, "render: the spectral image is not produced by a piece of a render "
                              "(render the whole image on one device)");
    if (resume && job->spectral)
        return irid_fail(err, "render: the spectral image cannot resume a partial render");
    if (job->adaptive_error > 0 && (resume || r->sample0 != 0 || r->sample1 != job->spp))
        return irid_fail(err, "render: adaptive sampling (render.adaptive) renders every sample of a pixel "
                              "it needs in one piece: it cannot %s",
                         resume ? "resume a partial render" : "render a sample range (--samples)");
    size_t npix0 = (size_t)(r->x1 - r->x0) * (size_t)(r->y1 - r->y0);
    if (resume && check_partial(job, r, accum, err) != 0)
        return -1;
    if (!resume) /* tiles a cancel leaves unrendered hold no samples */
        memset(accum, 0, sizeof(float) * 4 * npix0);
    region_shared sh;
    memset(&sh, 0, sizeof sh);
    sh.resume = resume;
    sh.job = job;
    sh.r = r;
    sh.accum = accum;
    sh.tile = job->tile > 0 ? job->tile : 32;
    sh.tiles_x = (r->x1 - r->x0 + sh.tile - 1) / sh.tile;
    sh.ntiles = sh.tiles_x * ((r->y1 - r->y0 + sh.tile - 1) / sh.tile);
    sh.next = ncl; /* tiles 0..ncl-1 are the devices' first (region_work) */
    sh.t0 = now_s();
    pthread_mutex_init(&sh.mu, NULL);
    pthread_mutex_init(&sh.build_mu, NULL);
    region_worker *w = calloc((size_t)ncl, sizeof *w);
    pthread_t *th = calloc((size_t)ncl, sizeof *th);
    int *started = calloc((size_t)ncl, sizeof *started);
    int status = -1;
    if (!w || !th || !started) {
        irid_fail(err, "out of memory");
        goto out;
    }
    for (int i = 0; i < ncl; i++) {
        w[i].sh = &sh;
        w[i].cl = &cls[i];
        w[i].index = i;
        w[i].status = -1;
    }
    if (ncl == 1) {
        region_work(&w[0]);
    } else {
        for (int i = 0; i < ncl; i++) {
            if (pthread_create(&th[i], NULL, region_work, &w[i]) != 0) {
                irid_fail(&w[i].err, "cannot start the thread of device %d", cls[i].device_index);
                pthread_mutex_lock(&sh.mu);
                sh.failed = 1;
                pthread_mutex_unlock(&sh.mu);
                continue;
            }
            started[i] = 1;
        }
        for (int i = 0; i < ncl; i++)
            if (started[i])
                pthread_join(th[i], NULL);
    }
    for (int i = 0; i < ncl; i++)
        if (w[i].status != 0) {
            if (err)
                *err = w[i].err;
            goto out;
        }
    snprintf(st->features, sizeof st->features, "%s", w[0].st.features);
    for (int i = 0; i < ncl; i++) {
        st->march_queries += w[i].st.march_queries;
        st->march_clipped += w[i].st.march_clipped;
        st->march_steps += w[i].st.march_steps;
        st->march_exhausted += w[i].st.march_exhausted;
        st->march_balls += w[i].st.march_balls;
        st->march_reseeds += w[i].st.march_reseeds;
        st->film_tabulated += w[i].st.film_tabulated;
        st->film_evaluated += w[i].st.film_evaluated;
        if (tiles_per_device)
            tiles_per_device[i] = w[i].tiles;
    }
    /* every value must be finite: a NaN or Inf is a bug, not something to hide */
    size_t rw = (size_t)(r->x1 - r->x0), npix = rw * (size_t)(r->y1 - r->y0);
    for (size_t i = 0; i < npix * 4; i++)
        if (!isfinite(accum[i])) {
            irid_fail(err, "pixel %d,%d has a non-finite value: a renderer bug",
                      r->x0 + (int)(i / 4 % rw), r->y0 + (int)(i / 4 / rw));
            goto out;
        }
    st->seconds = now_s() - sh.t0;
    st->samples_per_s = st->seconds > 0 ? sh.samples / st->seconds : 0;
    st->samples = sh.samples;
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    st->peak_rss_kb = ru.ru_maxrss;
    status = 0;
out:
    free(w);
    free(th);
    free(started);
    pthread_mutex_destroy(&sh.mu);
    pthread_mutex_destroy(&sh.build_mu);
    return status;
}
