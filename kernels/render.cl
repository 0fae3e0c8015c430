/* irid: render.cl -- the spectral path tracer (one work item per pixel of
 * a tile, a bounded range of samples per launch).
 *
 * Per sample: a camera ray through a jittered point of the pixel, and
 * IRID_RENDER_K wavelengths stratified over 380-780 nm (IRID_RENDER_GROUPS
 * vectors of IRID_WIDTH lanes).  Along the path (at most max_depth hits):
 *   - the nearest hit over the Bezier patches, exactly (Nishita-Sederberg
 *     clipping, kernels/bezier_intersect.h) through the BVH;
 *   - the film at the hit: R and T (unpolarised) from kernels/film.h, with
 *     each layer's thickness and each material's index modulated at the hit
 *     point by the scene's generated functions irid_mod_d / irid_mod_n;
 *   - direct light from every light, through a shadow ray: the base under
 *     the film is lit through it, T(theta_l) albedo/pi T(theta_v), and a
 *     rough film (GGX alpha > 0) adds R(theta_d) D G / (4 cos cos);
 *   - the path continues by reflection off the film (probability
 *     proportional to R) or through it into the base and back out;
 *   - a path that leaves the scene collects the environment.
 * Nothing recurses; the path state is a handful of registers.
 *
 * Specialisation: IRID_WIDTH, IRID_RENDER_GROUPS, IRID_FILM_TRANSMIT (0 when
 * every base is black: no transmission is ever needed), IRID_RENDER_MAX_LAYERS,
 * IRID_RENDER_MAX_MAT.  The host prepends the scene's generated modulation
 * functions (host/specialize.c); defaults below are the identity.
 */
#include "bezier_intersect.h"
#include "film.h"
#if defined(IRID_RENDER_MARCH) && IRID_RENDER_MARCH
#include "bezier_distance.h"
#endif
#include "render_layout.h"
#include "rng.h"

#ifndef IRID_RENDER_MARCH_MAX_STEPS
#define IRID_RENDER_MARCH_MAX_STEPS 512
#endif
#ifndef IRID_RENDER_GROUPS
#define IRID_RENDER_GROUPS 2
#endif
#define IRID_RENDER_K (IRID_RENDER_GROUPS * IRID_WIDTH)
#ifndef IRID_RENDER_MAX_LAYERS
#define IRID_RENDER_MAX_LAYERS 128
#endif
#ifndef IRID_RENDER_MAX_MAT
#define IRID_RENDER_MAX_MAT 8
#endif
#ifndef IRID_RENDER_HAVE_MOD
/* no modulation in this scene */
IRID_FN float irid_mod_d(int layer, float d, irid_v3 x, float u, float v)
{
    (void)layer;
    (void)x;
    (void)u;
    (void)v;
    return d;
}
IRID_FN float irid_mod_n(int material, float n, irid_v3 x, float u, float v)
{
    (void)material;
    (void)x;
    (void)u;
    (void)v;
    return n;
}
#endif

#define PI_F 3.14159265358979323846f

typedef struct rscene {
    irid_patchset ps;   /* objects hit exactly */
    irid_bvh bvh;
    __global const int *patch_object;
    irid_patchset mps;  /* shape-modulated objects, ray marched */
    irid_bvh mbvh;      /* over mps, boxes inflated by each object's shell */
    __global const int *mpatch_object;
    __global const float *objects;
    __global const int *stacks;
    __global const float4 *media;
    __global const float2 *mat_nk;
    __global const float *mat_n550;
    __global const float *stack_n0;
    __global const float *lights;
    int nlights;
    __global const float *env;
    __global const float *spec;
} rscene;

/* lane index 0 .. IRID_WIDTH-1 as a vector */
IRID_FN rvec lane_iota(void)
{
#if IRID_WIDTH == 1
    return 0.0f;
#elif IRID_WIDTH == 2
    return (rvec)(0.0f, 1.0f);
#elif IRID_WIDTH == 4
    return (rvec)(0.0f, 1.0f, 2.0f, 3.0f);
#elif IRID_WIDTH == 8
    return (rvec)(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f);
#else
    return (rvec)(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f, 8.0f, 9.0f, 10.0f, 11.0f, 12.0f,
                  13.0f, 14.0f, 15.0f);
#endif
}

/* Linear interpolation of a per-nm table (stride floats per entry, column
 * off) at the lanes' wavelengths: a gather, one lookup per lane. */
IRID_FN rvec table_at(__global const float *tab, int stride, int off, rvec lam)
{
    rvec t = clamp(lam - RV((float)IRID_SPEC_FIRST), RV(0), RV((float)(IRID_SPEC_COUNT - 1) - 1e-3f));
    rvec fi = floor(t), fr = t - fi;
#if IRID_WIDTH == 1
    int i = (int)fi;
    return tab[i * stride + off] + fr * (tab[(i + 1) * stride + off] - tab[i * stride + off]);
#else
    float fl[IRID_WIDTH], a[IRID_WIDTH], b[IRID_WIDTH];
    IRID_VSTORE(fi, 0, fl);
    for (int l = 0; l < IRID_WIDTH; l++) {
        int i = (int)fl[l];
        a[l] = tab[i * stride + off];
        b[l] = tab[(i + 1) * stride + off];
    }
    rvec va = IRID_VLOAD(0, a);
    return va + fr * (IRID_VLOAD(0, b) - va);
#endif
}

/* A spectrum (kind, value) at the lanes' wavelengths. */
IRID_FN rvec spectrum_at(const rscene *s, float kind, float value, rvec lam)
{
    if (kind == 1.0f)
        return RV(value) * table_at(s->spec, 4, 3, lam);
    if (kind == 2.0f) {
        /* Planck, relative to 560 nm: (560/l)^5 (e^(c2/560T) - 1)/(e^(c2/lT) - 1) */
        float c2t = 1.438777e7f / value; /* c2 = hc/k in nm K */
        rvec r = RV(560.0f) / lam;
        return r * r * r * r * r * RV(exp(c2t / 560.0f) - 1.0f) / (exp(RV(c2t) / lam) - RV(1));
    }
    return RV(value);
}

IRID_FN real lanes_mean(rvec v)
{
#if IRID_WIDTH == 1
    return v;
#else
    float a[IRID_WIDTH];
    IRID_VSTORE(v, 0, a);
    float s = 0.0f;
    for (int l = 0; l < IRID_WIDTH; l++)
        s += a[l];
    return s * (1.0f / IRID_WIDTH);
#endif
}

/* The film of stack `stack` at incidence cos_i: unpolarised R and T per
 * wavelength, modulated at (x, u, v).  Index modulation (eqs. 9, 21) is a
 * shift of each material's whole curve: the scene's chain maps the
 * material's n at 550 nm, and the difference is added at every wavelength. */
IRID_FN void film_rt(const rscene *s, int stack, float cos_i, irid_v3 x, float u, float v,
                     const rvec *lam, rvec *R, rvec *T)
{
    __global const int *sd = s->stacks + IRID_STACK_INTS * stack;
    int first = sd[0], nm = sd[1], lossless = sd[2], mfirst = sd[3], nmat = sd[4];
    float n0 = s->stack_n0[stack];
    rvec q0 = RV(n0 * fmax(cos_i, 1e-6f));
    float dmod[IRID_RENDER_MAX_LAYERS], dn[IRID_RENDER_MAX_MAT];
    int nl = nm - 2 < IRID_RENDER_MAX_LAYERS ? nm - 2 : IRID_RENDER_MAX_LAYERS;
    for (int j = 1; j <= nl; j++) {
        float4 md = s->media[first + j];
        dmod[j - 1] = fmax(irid_mod_d((int)md.z, md.y, x, u, v), 0.0f);
    }
    for (int m = 0; m < nmat && m < IRID_RENDER_MAX_MAT; m++) {
        float n550 = s->mat_n550[mfirst + m];
        dn[m] = irid_mod_n(mfirst + m, n550, x, u, v) - n550;
    }
    for (int g = 0; g < IRID_RENDER_GROUPS; g++) {
        /* A = N^2 - n0^2 of each of the stack's materials at these wavelengths */
        cplx am[IRID_RENDER_MAX_MAT];
        for (int m = 0; m < nmat && m < IRID_RENDER_MAX_MAT; m++) {
            __global const float *tab = (__global const float *)(s->mat_nk + (mfirst + m) * IRID_SPEC_COUNT);
            rvec n = table_at(tab, 2, 0, lam[g]) + RV(dn[m]);
            rvec k = table_at(tab, 2, 1, lam[g]);
            am[m] = cplx_make(n * n - k * k - RV(n0 * n0), RV(2) * n * k);
        }
        irid_film_state st;
        irid_film_begin(&st, am[(int)s->media[first + nm - 1].x], RV(n0), q0, lam[g]);
        for (int j = nm - 2; j >= 0; j--) {
            float4 md = s->media[first + j];
            irid_film_push(&st, am[(int)md.x], RV(j >= 1 ? dmod[j - 1] : 0.0f));
        }
        irid_film_rt rt = irid_film_finish(&st, lossless);
        R[g] = RV(0.5f) * (rt.Rs + rt.Rp);
        T[g] = RV(0.5f) * (rt.Ts + rt.Tp);
    }
}

IRID_FN irid_v3 v3_norm(irid_v3 a) { return irid_v3_scale(a, 1.0f / irid_v3_len(a)); }

/* an orthonormal basis around n (Duff et al. 2017, "Building an Orthonormal
 * Basis, Revisited") */
IRID_FN void v3_basis(irid_v3 n, irid_v3 *t, irid_v3 *b)
{
    float sg = n.z >= 0.0f ? 1.0f : -1.0f;
    float a = -1.0f / (sg + n.z), c = n.x * n.y * a;
    *t = irid_v3_make(1.0f + sg * n.x * n.x * a, sg * c, -sg * n.x);
    *b = irid_v3_make(c, sg + n.y * n.y * a, -n.y);
}

IRID_FN irid_v3 v3_local(irid_v3 n, float x, float y, float z)
{
    irid_v3 t, b;
    v3_basis(n, &t, &b);
    return irid_v3_add(irid_v3_add(irid_v3_scale(t, x), irid_v3_scale(b, y)), irid_v3_scale(n, z));
}

/* A hit on either kind of object. */
typedef struct rhit {
    float t, u, v;
    irid_v3 n;  /* unit; faces where the object's normal points */
    int obj;
    int n_undefined;
} rhit;

#ifndef IRID_RENDER_MARCH
#define IRID_RENDER_MARCH 0
#endif
#ifndef IRID_RENDER_NORMAL_CENTRAL
#define IRID_RENDER_NORMAL_CENTRAL 1
#endif

#if IRID_RENDER_MARCH
#ifndef IRID_RENDER_HAVE_SHAPE
IRID_FN float irid_mod_shape(int object, float D, irid_v3 x, float u, float v)
{
    (void)object;
    (void)x;
    (void)u;
    (void)v;
    return D;
}
#endif

/* The hypertexture at p (paper eqs. 5-6): the distance to the nearest
 * marched patch, the density D (falling from 1 on the surface to 0 at the
 * softness s), then the object's shape chain. */
IRID_FN float hyper(const rscene *s, irid_v3 p, irid_bz_dist *dq, int *obj)
{
    *dq = irid_bz_distance(&s->mps, &s->mbvh, p);
    *obj = dq->patch >= 0 ? s->mpatch_object[dq->patch] : 0;
    __global const float *ob = s->objects + IRID_OBJ_FLOATS * *obj;
    float x = dq->dist / ob[IRID_OBJ_SOFT];
    float D = ob[IRID_OBJ_DENSITY] == 1.0f ? fmax(1.0f - x, 0.0f) : fmax(1.0f - x * x, 0.0f);
    return irid_mod_shape(*obj, D, p, dq->u, dq->v);
}

/* Ray marching through the inflated boxes of the marched objects only
 * (paper 3.2.2): outside every shell the ray skips by the distance to the
 * shell (the distance is 1-Lipschitz) and on to the next box; inside, it
 * steps by (threshold - H) / L where the host knows a Lipschitz bound L of H
 * (sphere tracing, Hart 1996), else by the fixed step; the first step past
 * the threshold is refined by bisection. */
IRID_FN int march(const rscene *s, irid_v3 o, irid_v3 d, float tmin, float tmax, rhit *h)
{
    if (s->mps.count == 0)
        return 0;
    irid_ray ray = irid_ray_make(o, d);
    float t;
    if (!irid_bvh_ray_enter(&s->mbvh, &ray, tmin, tmax, &t))
        return 0;
    t = fmax(t, tmin);
    float t_prev = t;
    irid_bz_dist dq;
    int obj;
    for (int i = 0; i < IRID_RENDER_MARCH_MAX_STEPS && t < tmax; i++) {
        irid_v3 p = irid_v3_add(o, irid_v3_scale(d, t));
        float H = hyper(s, p, &dq, &obj);
        __global const float *ob = s->objects + IRID_OBJ_FLOATS * obj;
        float soft = ob[IRID_OBJ_SOFT], thr = ob[IRID_OBJ_THRESHOLD], tol = ob[IRID_OBJ_TOL];
        if (dq.patch < 0)
            return 0;
        if (dq.dist >= soft) { /* outside every shell: skip to it, or to the next box */
            float tn = t + (dq.dist - soft) + tol;
            float te;
            if (!irid_bvh_ray_enter(&s->mbvh, &ray, tn, tmax, &te))
                return 0;
            t_prev = t;
            t = fmax(tn, te);
            continue;
        }
        if (H > thr) { /* crossed: bisect on [t_prev, t] */
            float a = t_prev, b = t;
            for (int k = 0; k < 24 && b - a > tol; k++) {
                float m = 0.5f * (a + b);
                if (hyper(s, irid_v3_add(o, irid_v3_scale(d, m)), &dq, &obj) > thr)
                    b = m;
                else
                    a = m;
            }
            irid_v3 x = irid_v3_add(o, irid_v3_scale(d, b));
            float Hx = hyper(s, x, &dq, &obj);
            ob = s->objects + IRID_OBJ_FLOATS * obj;
            float e = ob[IRID_OBJ_GRAD_H];
            /* the normal from the density gradient (eq. 7): outward is -grad H */
            int o2;
            irid_bz_dist dd;
            float gx, gy, gz;
#if IRID_RENDER_NORMAL_CENTRAL
            gx = hyper(s, irid_v3_add(x, irid_v3_make(e, 0, 0)), &dd, &o2) -
                 hyper(s, irid_v3_add(x, irid_v3_make(-e, 0, 0)), &dd, &o2);
            gy = hyper(s, irid_v3_add(x, irid_v3_make(0, e, 0)), &dd, &o2) -
                 hyper(s, irid_v3_add(x, irid_v3_make(0, -e, 0)), &dd, &o2);
            gz = hyper(s, irid_v3_add(x, irid_v3_make(0, 0, e)), &dd, &o2) -
                 hyper(s, irid_v3_add(x, irid_v3_make(0, 0, -e)), &dd, &o2);
#else
            gx = Hx - hyper(s, irid_v3_add(x, irid_v3_make(-e, 0, 0)), &dd, &o2);
            gy = Hx - hyper(s, irid_v3_add(x, irid_v3_make(0, -e, 0)), &dd, &o2);
            gz = Hx - hyper(s, irid_v3_add(x, irid_v3_make(0, 0, -e)), &dd, &o2);
#endif
            irid_v3 g = irid_v3_make(-gx, -gy, -gz);
            float gl = irid_v3_len(g);
            h->t = b;
            h->u = dq.u;
            h->v = dq.v;
            h->obj = obj;
            h->n_undefined = !(gl > 0.0f);
            h->n = gl > 0.0f ? irid_v3_scale(g, 1.0f / gl) : irid_v3_scale(d, -1.0f);
            return 1;
        }
        float L = ob[IRID_OBJ_LIPSCHITZ];
        float step = L > 0.0f ? fmax((thr - H) / L, tol) : ob[IRID_OBJ_STEP];
        t_prev = t;
        t += step;
    }
    return 0;
}
#endif

/* The nearest hit with t in (tmin, tmax): exact on the unmodulated objects,
 * marched on the shape-modulated ones (only up to the exact hit). */
IRID_FN int scene_hit(const rscene *s, irid_v3 o, irid_v3 d, float tmin, float tmax, rhit *h)
{
    irid_bz_hit e = irid_bz_intersect(&s->ps, &s->bvh, o, d, tmin);
    int found = e.patch >= 0 && e.t < tmax;
    if (found) {
        h->t = e.t;
        h->u = e.u;
        h->v = e.v;
        h->obj = s->patch_object[e.patch];
        h->n = e.normal;
        h->n_undefined = e.normal_undefined;
        tmax = e.t;
    }
#if IRID_RENDER_MARCH
    rhit m;
    if (march(s, o, d, tmin, tmax, &m)) {
        *h = m;
        found = 1;
    }
#endif
    return found;
}

IRID_FN rvec environment(const rscene *s, irid_v3 d, rvec lam)
{
    __global const float *e = s->env;
    rvec z = spectrum_at(s, e[IRID_ENV_ZENITH_K], e[IRID_ENV_ZENITH_V], lam);
    if (e[IRID_ENV_TYPE] == 1.0f) {
        rvec hz = spectrum_at(s, e[IRID_ENV_HORIZON_K], e[IRID_ENV_HORIZON_V], lam);
        float t = fmax(d.x * e[IRID_ENV_UP] + d.y * e[IRID_ENV_UP + 1] + d.z * e[IRID_ENV_UP + 2],
                       0.0f);
        z = hz + RV(t) * (z - hz);
    }
    return RV(e[IRID_ENV_INTENSITY]) * z;
}

IRID_FN float ggx_d(float nh, float a2)
{
    float k = nh * nh * (a2 - 1.0f) + 1.0f;
    return a2 / (PI_F * k * k);
}

IRID_FN float ggx_g1(float nv, float a2)
{
    return 2.0f * nv / (nv + sqrt(a2 + (1.0f - a2) * nv * nv));
}

/* The scene's buffers, in the same order for every kernel of this file. */
#define RSCENE_PARAMS                                                                              \
    __global const float *ctrl, __global const int *table, __global const float *pbox,             \
        int npatches, __global const float *bvh_box, __global const int *bvh_link,                 \
        __global const int *bvh_prim, int nodes, __global const int *patch_object,                 \
        __global const float *mctrl, __global const int *mtable, __global const float *mpbox,      \
        int mnpatches, __global const float *mbvh_box, __global const int *mbvh_link,              \
        __global const int *mbvh_prim, int mnodes, __global const int *mpatch_object,              \
        __global const float *objects, __global const int *stacks, __global const float4 *media,   \
        __global const float2 *mat_nk, __global const float *mat_n550,                             \
        __global const float *stack_n0, __global const float *lights, int nlights,                 \
        __global const float *env, __global const float *spec

IRID_FN rscene rscene_make(RSCENE_PARAMS)
{
    rscene S;
    S.ps = irid_patchset_make(ctrl, table, pbox, npatches);
    S.bvh = irid_bvh_make(bvh_box, bvh_link, bvh_prim, nodes);
    S.patch_object = patch_object;
    S.mps = irid_patchset_make(mctrl, mtable, mpbox, mnpatches);
    S.mbvh = irid_bvh_make(mbvh_box, mbvh_link, mbvh_prim, mnodes);
    S.mpatch_object = mpatch_object;
    S.objects = objects;
    S.stacks = stacks;
    S.media = media;
    S.mat_nk = mat_nk;
    S.mat_n550 = mat_n550;
    S.stack_n0 = stack_n0;
    S.lights = lights;
    S.nlights = nlights;
    S.env = env;
    S.spec = spec;
    return S;
}
#define RSCENE_ARGS                                                                                \
    ctrl, table, pbox, npatches, bvh_box, bvh_link, bvh_prim, nodes, patch_object, mctrl, mtable,  \
        mpbox, mnpatches, mbvh_box, mbvh_link, mbvh_prim, mnodes, mpatch_object, objects, stacks,  \
        media, mat_nk, mat_n550, stack_n0, lights, nlights, env, spec

/* Scene hits for a list of rays (origin xyz, direction xyz): t (-1 on a
 * miss), the normal, the object.  For tests and tools. */
__kernel void render_probe(RSCENE_PARAMS, float eps, __global const float *rays, int nrays,
                           __global float *out)
{
    int i = (int)get_global_id(0);
    if (i >= nrays)
        return;
    rscene S = rscene_make(RSCENE_ARGS);
    __global const float *r = rays + 6 * i;
    rhit h;
    int hit = scene_hit(&S, irid_v3_make(r[0], r[1], r[2]), v3_norm(irid_v3_make(r[3], r[4], r[5])),
                        eps, 3.0e38f, &h);
    __global float *o = out + 8 * i;
    o[0] = hit ? h.t : -1.0f;
    o[1] = hit ? h.n.x : 0.0f;
    o[2] = hit ? h.n.y : 0.0f;
    o[3] = hit ? h.n.z : 0.0f;
    o[4] = hit ? (float)h.obj : -1.0f;
    o[5] = hit ? h.u : 0.0f;
    o[6] = hit ? h.v : 0.0f;
    o[7] = 0.0f;
}

__kernel void render_tile(__global const float *cam, int img_w, int img_h, int tx0, int ty0, int tw,
                          int th, int sample0, int nsamples, uint seed, int max_depth, float eps,
                          float inv_ynorm, RSCENE_PARAMS, __global float4 *accum)
{
    int gid = (int)get_global_id(0);
    if (gid >= tw * th)
        return;
    int px = tx0 + gid % tw, py = ty0 + gid / tw;
    rscene S = rscene_make(RSCENE_ARGS);
    irid_v3 origin = irid_v3_make(cam[0], cam[1], cam[2]);
    irid_v3 fwd = irid_v3_make(cam[3], cam[4], cam[5]);
    irid_v3 right = irid_v3_make(cam[6], cam[7], cam[8]);
    irid_v3 up = irid_v3_make(cam[9], cam[10], cam[11]);
    float4 acc = accum[gid];
    const float dl = 400.0f / (float)IRID_RENDER_K;

    for (int smp = sample0; smp < sample0 + nsamples; smp++) {
        irid_rng rng = irid_rng_make((uint)(py * img_w + px), (uint)smp, seed);
        float fx = (float)px + irid_rand(&rng), fy = (float)py + irid_rand(&rng);
        float xi = irid_rand(&rng);
        rvec lam[IRID_RENDER_GROUPS], thr[IRID_RENDER_GROUPS], L[IRID_RENDER_GROUPS];
        for (int g = 0; g < IRID_RENDER_GROUPS; g++) {
            lam[g] = RV((float)IRID_SPEC_FIRST) +
                     (RV((float)(g * IRID_WIDTH) + xi) + lane_iota()) * RV(dl);
            thr[g] = RV(1);
            L[g] = RV(0);
        }
        irid_v3 d = v3_norm(irid_v3_add(
            fwd, irid_v3_add(irid_v3_scale(right, 2.0f * fx / (float)img_w - 1.0f),
                             irid_v3_scale(up, 1.0f - 2.0f * fy / (float)img_h))));
        irid_v3 o = origin;
        for (int depth = 0; depth < max_depth; depth++) {
            rhit h;
            if (!scene_hit(&S, o, d, eps, 3.0e38f, &h)) {
                for (int g = 0; g < IRID_RENDER_GROUPS; g++)
                    L[g] += thr[g] * environment(&S, d, lam[g]);
                break;
            }
            irid_v3 x = irid_v3_add(o, irid_v3_scale(d, h.t));
            __global const float *ob = objects + IRID_OBJ_FLOATS * h.obj;
            irid_v3 n = h.n_undefined ? irid_v3_scale(d, -1.0f) : h.n;
            int front = irid_v3_dot(n, d) < 0.0f;
            if (!front)
                n = irid_v3_scale(n, -1.0f);
            float cos_i = fmax(-irid_v3_dot(n, d), 1e-6f);
            int film = front || ob[IRID_OBJ_ONESIDED] == 0.0f;
            int stack = (int)ob[IRID_OBJ_STACK];
            int base = (int)ob[IRID_OBJ_BASE];
            float alpha = ob[IRID_OBJ_ROUGH], a2 = alpha * alpha;
            rvec R[IRID_RENDER_GROUPS], T[IRID_RENDER_GROUPS];
            if (film) {
                film_rt(&S, stack, cos_i, x, h.u, h.v, lam, R, T);
            } else {
                for (int g = 0; g < IRID_RENDER_GROUPS; g++) {
                    R[g] = RV(0);
                    T[g] = RV(1);
                }
            }
            irid_v3 xo = irid_v3_add(x, irid_v3_scale(n, eps));
            /* direct light */
            for (int li = 0; li < nlights; li++) {
                __global const float *lt = lights + IRID_LIGHT_FLOATS * li;
                irid_v3 lp = irid_v3_make(lt[IRID_LIGHT_POS], lt[IRID_LIGHT_POS + 1],
                                          lt[IRID_LIGHT_POS + 2]);
                irid_v3 wi;
                float dist = 3.0e38f, fall = 1.0f;
                if (lt[IRID_LIGHT_TYPE] == 1.0f) {
                    wi = v3_norm(lp);
                } else {
                    if (lt[IRID_LIGHT_TYPE] == 2.0f) { /* a point on the sphere */
                        float z = 1.0f - 2.0f * irid_rand(&rng), ph = 2.0f * PI_F * irid_rand(&rng);
                        float r = sqrt(fmax(0.0f, 1.0f - z * z)), rad = lt[IRID_LIGHT_RADIUS];
                        lp = irid_v3_add(lp, irid_v3_make(rad * r * cos(ph), rad * r * sin(ph), rad * z));
                    }
                    irid_v3 to = irid_v3_sub(lp, xo);
                    dist = irid_v3_len(to);
                    wi = irid_v3_scale(to, 1.0f / dist);
                    fall = 1.0f / (dist * dist);
                }
                float cos_l = irid_v3_dot(n, wi);
                if (cos_l <= 0.0f)
                    continue;
                rhit hs;
                if (scene_hit(&S, xo, wi, eps, dist, &hs))
                    continue;
                float scale = lt[IRID_LIGHT_INTENSITY] * fall * cos_l;
                rvec Rl[IRID_RENDER_GROUPS], Tl[IRID_RENDER_GROUPS], Rx[IRID_RENDER_GROUPS];
                int need_t = base == 1;
                int need_r = film && alpha > 0.0f;
                float spec_w = 0.0f;
                if (need_r) { /* the film's R at the half-vector angle */
                    irid_v3 hv = v3_norm(irid_v3_sub(wi, d));
                    float nh = fmax(irid_v3_dot(n, hv), 0.0f), cd = fmax(irid_v3_dot(wi, hv), 1e-6f);
                    spec_w = ggx_d(nh, a2) * ggx_g1(cos_i, a2) * ggx_g1(cos_l, a2) /
                             (4.0f * cos_i * cos_l);
                    film_rt(&S, stack, cd, x, h.u, h.v, lam, Rl, Tl);
                }
                if (need_t && film) /* the film's T on the way in to the base */
                    film_rt(&S, stack, cos_l, x, h.u, h.v, lam, Rx, Tl);
                for (int g = 0; g < IRID_RENDER_GROUPS; g++) {
                    rvec Le = spectrum_at(&S, lt[IRID_LIGHT_SPEC_K], lt[IRID_LIGHT_SPEC_V], lam[g]) *
                              RV(scale);
                    rvec f = RV(0);
                    if (need_r)
                        f += Rl[g] * RV(spec_w);
                    if (need_t) {
                        rvec Tin = film ? Tl[g] : RV(1);
                        f += Tin * T[g] *
                             spectrum_at(&S, ob[IRID_OBJ_ALBEDO_K], ob[IRID_OBJ_ALBEDO_V], lam[g]) *
                             RV(1.0f / PI_F);
                    }
                    L[g] += thr[g] * f * Le;
                }
            }
            /* continue the path: reflect off the film, or go through it */
            float rm = 0.0f, tm = 0.0f;
            for (int g = 0; g < IRID_RENDER_GROUPS; g++) {
                rm += lanes_mean(R[g] * thr[g]);
                tm += base != 0 ? lanes_mean(T[g] * thr[g]) : 0.0f;
            }
            if (!(rm + tm > 1e-12f))
                break;
            float pr = rm / (rm + tm);
            if (irid_rand(&rng) < pr) {
                if (alpha > 0.0f) { /* a GGX half vector, weight F G1(l) for D(h) cos pdf */
                    float e1 = irid_rand(&rng), e2 = irid_rand(&rng);
                    float t2 = a2 * e1 / fmax(1.0f - e1, 1e-7f), ct = 1.0f / sqrt(1.0f + t2);
                    float st = sqrt(fmax(0.0f, 1.0f - ct * ct)), ph = 2.0f * PI_F * e2;
                    irid_v3 hv = v3_local(n, st * cos(ph), st * sin(ph), ct);
                    float vh = -irid_v3_dot(d, hv);
                    if (vh <= 0.0f)
                        break;
                    irid_v3 nd = irid_v3_add(d, irid_v3_scale(hv, 2.0f * vh));
                    float cl = irid_v3_dot(n, nd);
                    if (cl <= 0.0f)
                        break;
                    rvec Rh[IRID_RENDER_GROUPS], Th[IRID_RENDER_GROUPS];
                    film_rt(&S, stack, vh, x, h.u, h.v, lam, Rh, Th);
                    float w = ggx_g1(cos_i, a2) * ggx_g1(cl, a2) * vh / (cos_i * ct) / pr;
                    for (int g = 0; g < IRID_RENDER_GROUPS; g++)
                        thr[g] *= Rh[g] * RV(w);
                    d = nd;
                } else {
                    for (int g = 0; g < IRID_RENDER_GROUPS; g++)
                        thr[g] *= R[g] * RV(1.0f / pr);
                    d = irid_v3_add(d, irid_v3_scale(n, 2.0f * cos_i));
                }
                o = xo;
            } else if (base == 1) { /* into the diffuse base and back out */
                float e1 = irid_rand(&rng), e2 = irid_rand(&rng);
                float r = sqrt(e1), ph = 2.0f * PI_F * e2;
                irid_v3 nd = v3_local(n, r * cos(ph), r * sin(ph), sqrt(fmax(0.0f, 1.0f - e1)));
                rvec Ro[IRID_RENDER_GROUPS], To[IRID_RENDER_GROUPS];
                if (film)
                    film_rt(&S, stack, fmax(irid_v3_dot(n, nd), 1e-6f), x, h.u, h.v, lam, Ro, To);
                for (int g = 0; g < IRID_RENDER_GROUPS; g++)
                    thr[g] *= T[g] * (film ? To[g] : RV(1)) *
                              spectrum_at(&S, ob[IRID_OBJ_ALBEDO_K], ob[IRID_OBJ_ALBEDO_V], lam[g]) *
                              RV(1.0f / (1.0f - pr));
                d = nd;
                o = xo;
            } else { /* a thin dielectric base: straight through, out of the back */
                float nb = ob[IRID_OBJ_BASE_N], f0 = (nb - 1.0f) / (nb + 1.0f);
                float tb = (1.0f - f0 * f0) * (1.0f - f0 * f0);
                for (int g = 0; g < IRID_RENDER_GROUPS; g++)
                    thr[g] *= T[g] * RV(tb / (1.0f - pr));
                o = irid_v3_sub(x, irid_v3_scale(n, eps));
            }
        }
        /* spectral samples to XYZ */
        float X = 0.0f, Y = 0.0f, Z = 0.0f;
        for (int g = 0; g < IRID_RENDER_GROUPS; g++) {
            X += lanes_mean(L[g] * table_at(spec, 4, 0, lam[g]));
            Y += lanes_mean(L[g] * table_at(spec, 4, 1, lam[g]));
            Z += lanes_mean(L[g] * table_at(spec, 4, 2, lam[g]));
        }
        float k = (float)IRID_WIDTH * dl * inv_ynorm;
        acc += (float4)(X * k, Y * k, Z * k, 1.0f);
    }
    accum[gid] = acc;
}
