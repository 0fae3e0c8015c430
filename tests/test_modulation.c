/* irid: test_modulation -- the modulation primitives (kernels/modulate.h)
 * and chains (host/modulation.c).
 *
 * References and tolerances:
 *   - primitives against hand-computed values (1e-12 in double);
 *   - eq. 23's band continuous at 0.6, 0.65, 0.75, 0.8 (|jump| <= 200 eps);
 *   - the float primitives on the device against the host double on the
 *     same inputs: 1e-5 max(1, |value|);
 *   - the documented example chains for eqs. 20-25, parsed, against the
 *     same composition written out by hand, in double (1e-12);
 *   - the emitted OpenCL C of every chain compiled into a test kernel on the
 *     device, against irid_mod_eval on the same float inputs: 1e-5 of the
 *     value's scale max(1, |value|, |input|), plus 8 times the chain's own
 *     float conditioning at that point (how far the host result moves when
 *     one input moves by one float ulp; see float_sensitivity), which float
 *     evaluation cannot avoid;
 *   - the emitted code also compiles as OpenCL C 1.2 for spir64 with clang;
 *   - Lipschitz bounds hold on random pairs of points, and the documented
 *     ones have the documented values;
 *   - bad chains give errors that name the file, the JSON path and the key.
 */
#include <float.h>
#include <jansson.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "cl/cl_errors.h"
#include "base/fileutil.h"
#include "harness.h"
#include "cl/kernel_source.h"
#include "kernels/modulate.h"
#include "scene/modulation.h"

typedef struct rng {
    uint64_t s;
} rng;

static double rnd(rng *r)
{
    r->s ^= r->s << 13;
    r->s ^= r->s >> 7;
    r->s ^= r->s << 17;
    return (double)(r->s >> 11) * 0x1p-53;
}

static double sym(rng *r, double a) { return a * (2 * rnd(r) - 1); }

static int close_to(double got, double want, double tol) { return fabs(got - want) <= tol; }

/* ---------------------------------------------------------- primitives */

static void test_primitives(void)
{
    /* ridge: h (1 - (s/w)^2)^2, s = frac(t) - 1/2. */
    static const struct {
        double t, h, w, want;
    } ridge[] = {
        {0.5, 0.2, 0.1, 0.2},      /* crest */
        {0.55, 0.2, 0.1, 0.1125},  /* s = w/2: (3/4)^2 = 0.5625 */
        {0.45, 0.2, 0.1, 0.1125},  /* symmetric */
        {3.55, 0.2, 0.1, 0.1125},  /* period 1 */
        {-0.45, 0.2, 0.1, 0.1125}, /* frac(-0.45) = 0.55 */
        {0.6, 0.2, 0.1, 0.0},      /* edge of the bump */
        {0.62, 0.2, 0.1, 0.0},     /* outside */
        {0.0, 0.2, 0.1, 0.0},      /* integer t */
        {0.5, 0.2, 0.0, 0.0},      /* width 0: no ridge */
        {0.5, 0.2, -1.0, 0.0},     /* negative width: no ridge */
        {0.25, 1.0, 0.8, 0.5625},  /* width clamped to 1/2: s/w = -1/2 */
        {0.0, 1.0, 0.8, 0.0},      /* ... and 0 at the period's ends */
        {0.5, -0.3, 0.2, -0.3},    /* negative height: a crest down */
    };
    for (size_t i = 0; i < sizeof ridge / sizeof ridge[0]; i++) {
        double g = irid_mod_ridge(ridge[i].t, ridge[i].h, ridge[i].w);
        CHECK(close_to(g, ridge[i].want, 1e-12), "ridge(%g, %g, %g) = %.15g, want %g", ridge[i].t,
              ridge[i].h, ridge[i].w, g, ridge[i].want);
    }
    /* The ridge's steepest slope is h * 8/(3 sqrt 3) / w at s = w / sqrt 3. */
    double s0 = 0.1 / sqrt(3.0), e = 1e-7;
    double slope = (irid_mod_ridge(0.5 + s0 + e, 1, 0.1) - irid_mod_ridge(0.5 + s0 - e, 1, 0.1)) /
                   (2 * e);
    CHECK(close_to(fabs(slope), IRID_RIDGE_SLOPE / 0.1, 1e-5), "ridge steepest slope %.9g = %.9g",
          slope, IRID_RIDGE_SLOPE / 0.1);
    CHECK(isnan(irid_mod_ridge(NAN, 1, 0.1)) && isnan(irid_mod_ridge(0.5, 1, NAN)),
          "ridge passes NaN through");

    /* eq. 23 */
    static const double g23[][2] = {{0.5, 0},    {0.6, 0},   {0.61, 2},  {0.625, 5},
                                    {0.65, 10},  {0.7, 10},  {0.75, 10}, {0.775, 5},
                                    {0.79, 2},   {0.8, 0},   {0.9, 0},   {-3, 0}};
    for (size_t i = 0; i < sizeof g23 / sizeof g23[0]; i++)
        CHECK(close_to(irid_mod_g23(g23[i][0]), g23[i][1], 1e-12), "g23(%g) = %.15g, want %g",
              g23[i][0], irid_mod_g23(g23[i][0]), g23[i][1]);
    CHECK(close_to(irid_mod_band(0.1, 0, 1, 0.25, 2), 0.8, 1e-12), "band ramp");
    CHECK(close_to(irid_mod_band(0.3, 0, 1, 0.25, 2), 2, 1e-12), "band plateau");
    CHECK(close_to(irid_mod_band(1.2, 0, 1, 0.25, 2), 0, 1e-12), "band outside");

    /* Continuity of eq. 23 at its four corners: the jump over [a-e, a+e]
     * is at most the ramp slope 200 times 2e. */
    static const double corner[4] = {0.6, 0.65, 0.75, 0.8}, at[4] = {0, 10, 10, 0};
    for (int k = 0; k < 4; k++) {
        double worst = 0;
        for (double eps = 1e-3; eps > 1e-13; eps *= 0.1) {
            double jump = fabs(irid_mod_g23(corner[k] + eps) - irid_mod_g23(corner[k] - eps));
            worst = fmax(worst, jump / (200 * 2 * eps) - 1);
        }
        CHECK(worst <= 1e-3, "g23 continuous at %g (jump/(200 * 2 eps) - 1 = %.3g)", corner[k],
              worst);
        CHECK(close_to(irid_mod_g23(corner[k]), at[k], 1e-12), "g23(%g) = %g", corner[k], at[k]);
    }

    /* f0(t) = (1 + noise1(t)) t in [0, 2t]. */
    for (double t = -7.25; t < 9; t += 0.37) {
        double f = irid_mod_f0(t);
        CHECK(close_to(f, (1 + irid_noise1(t)) * t, 1e-15) && f * t >= 0 &&
                  fabs(f) <= 2 * fabs(t) + 1e-15,
              "f0(%g) = %g", t, f);
    }
    CHECK(irid_mod_f0(0) == 0, "f0(0) = 0");

    CHECK(irid_mod_constant(5, 2.5) == 2.5 && irid_mod_scale(3, -2) == -6 &&
              irid_mod_offset(3, -2) == 1,
          "constant, scale, offset");
    CHECK(irid_mod_clamp(-1, 0, 2) == 0 && irid_mod_clamp(3, 0, 2) == 2 &&
              irid_mod_clamp(1.5, 0, 2) == 1.5 && irid_mod_at_least(-4, 0) == 0 &&
              irid_mod_at_most(4, 1) == 1 && irid_mod_at_most(0.5, 1) == 0.5,
          "clamps");
    CHECK(isnan(irid_mod_clamp(NAN, 0, 1)) && isnan(irid_mod_at_least(NAN, 0)),
          "clamps pass NaN through");
}

/* The primitives in float on the device against the host double. */
static void test_device_primitives(irid_cl *cl, irid_program *prog)
{
    enum { N = 8192 };
    float *a = malloc(sizeof(float) * 6 * N), *out = malloc(sizeof(float) * 5 * N);
    rng r = {31337};
    for (int i = 0; i < N; i++) {
        float *p = a + 6 * i;
        p[0] = (float)(i % 4 == 0 ? rnd(&r) : sym(&r, 30)); /* t */
        p[1] = (float)sym(&r, 2);                           /* height */
        p[2] = (float)(i % 8 == 1 ? -rnd(&r) : 0.005 + 0.6 * rnd(&r)); /* width */
        p[3] = (float)(sym(&r, 1) - 0.5);                               /* lo */
        p[4] = p[3] + (float)(0.1 + rnd(&r));                           /* hi */
        p[5] = (float)(0.5 * (p[4] - p[3]) * (0.05 + 0.95 * rnd(&r)));  /* ramp */
    }
    int n = N;
    irid_arg args[] = {IRID_IN(a, sizeof(float) * 6 * N), IRID_OUT(out, sizeof(float) * 5 * N),
                       IRID_VALUE(&n)};
    irid_err err;
    int rc = irid_launch(cl, prog->program, "prims_eval", N, args, 3, NULL, &err);
    if (CHECK(rc == 0, "prims_eval ran: %s", rc ? err.msg : "")) {
        static const char *const what[5] = {"f0", "ridge", "band", "g23", "clamp"};
        double worst[5] = {0, 0, 0, 0, 0};
        for (int i = 0; i < N; i++) {
            const float *p = a + 6 * i;
            double t = p[0], h = p[1], w = p[2], lo = p[3], hi = p[4], ramp = p[5];
            double want[5] = {irid_mod_f0(t), irid_mod_ridge(t, h, w),
                              irid_mod_band(t, lo, hi, ramp, h), irid_mod_g23(t),
                              irid_mod_clamp(t, lo, hi)};
            for (int k = 0; k < 5; k++) {
                double e = fabs(out[k * N + i] - want[k]) / fmax(1, fabs(want[k]));
                if (!isfinite(out[k * N + i]))
                    e = INFINITY;
                worst[k] = fmax(worst[k], e);
            }
        }
        for (int k = 0; k < 5; k++)
            CHECK(worst[k] <= 1e-5, "device %s within 1e-5 of host double (worst %.3g)", what[k],
                  worst[k]);
        printf("  device primitives vs host double: f0 %.2g ridge %.2g band %.2g g23 %.2g clamp "
               "%.2g\n",
               worst[0], worst[1], worst[2], worst[3], worst[4]);
    }
    free(a);
    free(out);
}

/* The device's floor (compat.h irid_floor: truncation and a step down)
 * against the C library's floor of the same floats: equal values (-0 and +0
 * alike), NaN for NaN, at the edges (around 0, the integers, 2^23 where
 * floats lose their fractions, beyond the int range, infinities) and at
 * random points of several magnitudes. */
static void test_device_floor(irid_cl *cl, irid_program *prog)
{
    enum { N = 4096 };
    static const float edge[] = {0.0f, -0.0f, 0.5f, -0.5f, 1.0f, -1.0f, 0x1.fffffep-1f, -0x1.fffffep-1f,
                                 1e-30f, -1e-30f, 2.5f, -2.5f, 8388607.5f, -8388607.5f, 8388608.0f,
                                 -8388608.0f, 8388609.0f, -8388609.0f, 2147483648.0f, -2147483904.0f,
                                 1e10f, -1e10f, 3.0e38f, -3.0e38f, INFINITY, -INFINITY, NAN};
    int ne = (int)(sizeof edge / sizeof edge[0]);
    static float a[N], out[N];
    rng r = {4242};
    for (int i = 0; i < N; i++)
        a[i] = i < ne ? edge[i] : (float)(sym(&r, 1) * pow(10.0, (double)(i % 9) - 2.0));
    int n = N;
    irid_arg args[] = {IRID_IN(a, sizeof a), IRID_OUT(out, sizeof out), IRID_VALUE(&n)};
    irid_err err;
    int rc = irid_launch(cl, prog->program, "floor_eval", N, args, 3, NULL, &err);
    if (!CHECK(rc == 0, "floor_eval ran: %s", rc ? err.msg : ""))
        return;
    int bad = 0, first = -1;
    for (int i = 0; i < N; i++) {
        float want = floorf(a[i]);
        int ok = isnan(want) ? isnan(out[i]) : out[i] == want;
        if (!ok && first < 0)
            first = i;
        bad += !ok;
    }
    CHECK(bad == 0, "device irid_floor equals floorf at %d inputs, %d edge cases among them (%d differ%s%.9g)", N,
          ne, bad, first >= 0 ? "; first at " : "", first >= 0 ? (double)a[first] : 0.0);
}

/* ------------------------------------------------------------- chains */

#define FILE_NAME "scene.json"
#define CHAIN_PATH "objects[1].film.thickness"

static irid_mod_chain *parse_text(const char *text, irid_err *err)
{
    json_error_t je;
    json_t *j = json_loads(text, JSON_DECODE_ANY, &je);
    if (!j) {
        snprintf(err->msg, sizeof err->msg, "test JSON does not parse: %s", je.text);
        return NULL;
    }
    irid_mod_chain *c = NULL;
    irid_mod_parse(j, FILE_NAME, CHAIN_PATH, &c, err);
    json_decref(j);
    return c;
}

/* The documented examples (docs/modulation.md). */
static const char *const eq20 =
    "[{\"add_noise\": {\"of\": \"x\", \"frequency\": 0.02, \"amplitude\": 100}},"
    " {\"clamp\": [0, null]}]";
static const char *const eq21 =
    "[{\"add_noise\": {\"of\": \"x\", \"frequency\": 0.02, \"amplitude\": 0.01}}]";
static const char *const eq22 = "[{\"add\": {\"band\": \"u\"}}]";
static const char *const eq24 =
    "[{\"sub\": {\"ridge\": [{\"f0\": {\"product\": [5, \"u\"]}}, {\"f0\": 0.2}, {\"f0\": 0.1}]}},"
    " {\"sub\": {\"ridge\": [{\"f0\": {\"product\": [10, \"u\"]}}, {\"f0\": 0.05}, {\"f0\": "
    "0.01}]}},"
    " {\"sub\": {\"ridge\": [{\"f0\": {\"product\": [5, \"v\"]}}, {\"f0\": 0.2}, {\"f0\": 0.1}]}},"
    " {\"sub\": {\"ridge\": [{\"f0\": {\"product\": [10, \"v\"]}}, {\"f0\": 0.05}, {\"f0\": "
    "0.01}]}}]";

static double hand_eq20(double d, const double x[3])
{
    return fmax(d + 100 * irid_noise3(0.02 * x[0], 0.02 * x[1], 0.02 * x[2]), 0);
}
static double hand_eq21(double n, const double x[3])
{
    return n + 0.01 * irid_noise3(0.02 * x[0], 0.02 * x[1], 0.02 * x[2]);
}
static double hand_eq22(double d, double u) { return d + irid_mod_g23(u); }
static double hand_eq24(double D, double u, double v)
{
    double h1 = irid_mod_f0(0.2), w1 = irid_mod_f0(0.1);
    double h2 = irid_mod_f0(0.05), w2 = irid_mod_f0(0.01);
    return D - irid_mod_ridge(irid_mod_f0(5 * u), h1, w1) -
           irid_mod_ridge(irid_mod_f0(10 * u), h2, w2) -
           irid_mod_ridge(irid_mod_f0(5 * v), h1, w1) - irid_mod_ridge(irid_mod_f0(10 * v), h2, w2);
}

static void test_examples(void)
{
    irid_err err;
    irid_mod_chain *c20 = parse_text(eq20, &err), *c21 = parse_text(eq21, &err);
    irid_mod_chain *c22 = parse_text(eq22, &err), *c24 = parse_text(eq24, &err);
    if (!CHECK(c20 && c21 && c22 && c24, "the documented examples parse: %s", err.msg))
        goto done;
    rng r = {2024};
    double worst = 0;
    int grooves = 0;
    for (int i = 0; i < 20000; i++) {
        double x[3] = {sym(&r, 2000), sym(&r, 2000), sym(&r, 2000)};
        double u = rnd(&r), v = rnd(&r), d = 400 * rnd(&r), D = rnd(&r);
        worst = fmax(worst, fabs(irid_mod_eval(c20, d, x, u, v) - hand_eq20(d, x)));
        worst = fmax(worst, fabs(irid_mod_eval(c21, 1.5, x, u, v) - hand_eq21(1.5, x)));
        worst = fmax(worst, fabs(irid_mod_eval(c22, d, x, u, v) - hand_eq22(d, u)));
        double h = irid_mod_eval(c24, D, x, u, v);
        worst = fmax(worst, fabs(h - hand_eq24(D, u, v)));
        grooves += h < D;
    }
    CHECK(worst < 1e-12, "eqs. 20, 21, 22-23, 24-25 chains equal the hand-written composition "
                         "(worst %.3g)",
          worst);
    CHECK(grooves > 1000 && grooves < 19000, "eq. 24 carves grooves in part of the (u, v) square "
                                             "(%d of 20000 samples lowered)",
          grooves);
    const double origin[3] = {0, 0, 0};
    double lo_dummy = 0;
    CHECK(irid_mod_eval(c20, 20, origin, 0, 0) == 20 && irid_mod_eval(c20, -5, origin, 0, 0) == 0,
          "eq. 20: noise 0 at the origin, thickness clamped at 0");

    /* Uses. */
    CHECK(irid_mod_uses(c20) == (IRID_MOD_USES_X | IRID_MOD_USES_NOISE | IRID_MOD_USES_IN),
          "eq. 20 uses x, noise and the input (%#x)", irid_mod_uses(c20));
    CHECK(irid_mod_uses(c22) == (IRID_MOD_USES_U | IRID_MOD_USES_IN), "eq. 22 uses u (%#x)",
          irid_mod_uses(c22));
    CHECK(irid_mod_uses(c24) ==
              (IRID_MOD_USES_U | IRID_MOD_USES_V | IRID_MOD_USES_NOISE | IRID_MOD_USES_IN),
          "eq. 24 uses u, v, noise (%#x)", irid_mod_uses(c24));
    CHECK(irid_mod_uses(NULL) == IRID_MOD_USES_IN && irid_mod_eval(NULL, 3.5, origin, 0, 0) == 3.5,
          "a NULL chain is the identity");
    irid_mod_chain *cs = parse_text("[{\"set\": {\"ridge\": [{\"f0\": 0.3}, 1, 0.2]}}]", &err);
    CHECK(cs && irid_mod_uses(cs) == 0, "a constant chain uses nothing, folded noise included");
    irid_mod_free(cs);

    /* The slope in the input where the chain is affine in it (the march's
     * normal takes dH/dD from there): checked against central differences
     * of the evaluator in double, at random points; a clamp is not affine. */
    {
        static const struct {
            const char *text;
            int affine;
            double k;
        } sl[] = {
            {eq24, 1, 1},
            {"[{\"scale\": 2.5}, {\"sub\": {\"ridge\": [{\"f0\": {\"product\": [5, \"u\"]}}, 0.2, 0.1]}}]", 1, 2.5},
            {"[{\"add_noise\": {\"of\": \"x\", \"frequency\": 0.5}}, {\"scale\": {\"f0\": 0.3}}, {\"scale\": -2}]", 1, 0},
            {"[{\"scale\": \"u\"}]", 0, 0},
            {"[{\"sub\": 0.1}, {\"clamp\": [0, 1]}]", 0, 0},
            {"[{\"set\": \"v\"}, {\"add\": 0.5}]", 1, 0},
        };
        int bad = 0, parsed = 0;
        double worst = 0;
        for (size_t i = 0; i < sizeof sl / sizeof sl[0]; i++) {
            irid_mod_chain *c = parse_text(sl[i].text, &err);
            if (!c)
                continue;
            parsed++;
            double k = -1;
            int a = irid_mod_in_slope(c, &k);
            double want = sl[i].k;
            if (i == 2) /* (1 + noise(0.3)) 0.3 * -2, folded on the host */
                want = irid_mod_eval(c, 1, origin, 0, 0) - irid_mod_eval(c, 0, origin, 0, 0);
            bad += a != sl[i].affine || (a && fabs(k - want) > 1e-12 * fmax(1, fabs(want)));
            for (int j = 0; a && j < 200; j++) {
                double x[3] = {sym(&r, 20), sym(&r, 20), sym(&r, 20)};
                double u = rnd(&r), v = rnd(&r), D = rnd(&r), hD = 1e-4;
                double fd = (irid_mod_eval(c, D + hD, x, u, v) - irid_mod_eval(c, D - hD, x, u, v)) / (2 * hD);
                worst = fmax(worst, fabs(fd - k));
            }
            irid_mod_free(c);
        }
        CHECK(parsed == (int)(sizeof sl / sizeof sl[0]) && bad == 0,
              "irid_mod_in_slope: affine chains and their slope, a clamp or a scale by u not affine "
              "(%d of %d parsed, %d wrong)",
              parsed, (int)(sizeof sl / sizeof sl[0]), bad);
        CHECK(worst < 1e-8, "the slope equals the chains' central differences in the input (worst %.3g)",
              worst);
        CHECK(irid_mod_in_slope(NULL, &lo_dummy) == 1 && lo_dummy == 1, "a NULL chain has slope 1");
    }

    /* Documented slope bounds. */
    double L20 = irid_mod_lipschitz(c20, IRID_MOD_WRT_X);
    CHECK(close_to(L20, 100 * 0.02 * IRID_NOISE3_LIPSCHITZ, 1e-12), "eq. 20: L_x = %g", L20);
    CHECK(irid_mod_lipschitz(c20, IRID_MOD_WRT_U) == 0 &&
              irid_mod_lipschitz(c20, IRID_MOD_WRT_IN) == 1,
          "eq. 20: L_u = 0, L_in = 1");
    CHECK(close_to(irid_mod_lipschitz(c22, IRID_MOD_WRT_U), 200, 1e-9), "eq. 22: L_u = 200 (%g)",
          irid_mod_lipschitz(c22, IRID_MOD_WRT_U));
    double L24u = irid_mod_lipschitz(c24, IRID_MOD_WRT_U), L24v = irid_mod_lipschitz(c24, 2);
    CHECK(L24u > 0 && L24u == L24v && irid_mod_lipschitz(c24, IRID_MOD_WRT_X) == 0,
          "eq. 24: finite, equal L_u and L_v (%g), L_x = 0", L24u);
    double lo, hi;
    irid_mod_range(c20, 100, 300, &lo, &hi);
    CHECK(lo == 0 && hi == 400, "eq. 20 output range for d in [100, 300]: [%g, %g]", lo, hi);
    irid_mod_range(c24, 0, 1, &lo, &hi);
    CHECK(hi == 1 && lo < 0 && lo > -1, "eq. 24 output range for D in [0, 1]: [%g, %g]", lo, hi);
    printf("  eq. 20 L_x %.4g; eq. 22 L_u %.4g; eq. 24 L_u = L_v %.4g, range [%.4g, %.4g]\n", L20,
           irid_mod_lipschitz(c22, IRID_MOD_WRT_U), L24u, lo, hi);
done:
    irid_mod_free(c20);
    irid_mod_free(c21);
    irid_mod_free(c22);
    irid_mod_free(c24);
}

/* ------------------------------------------------------ random chains */

static json_t *random_expr(rng *r, int depth);

/* A positive, bounded expression (ridge widths). */
static json_t *random_width(rng *r)
{
    double k = rnd(r);
    if (k < 0.4)
        return json_real(0.01 + 0.3 * rnd(r));
    if (k < 0.7)
        return json_pack("{s:f}", "f0", 0.02 + 0.2 * rnd(r));
    return json_pack("{s:[f,{s:[f,s]}]}", "sum", 0.02 + 0.1 * rnd(r), "product",
                     0.05 * rnd(r), rnd(r) < 0.5 ? "u" : "v");
}

static json_t *random_noise(rng *r, int depth)
{
    json_t *n = json_object();
    double k = rnd(r);
    if (k < 0.5) {
        json_object_set_new(n, "of", json_string("x"));
        if (rnd(r) < 0.5)
            json_object_set_new(n, "frequency", json_real(0.001 + 0.05 * rnd(r)));
        else
            json_object_set_new(n, "frequency",
                                json_pack("[f,f,f]", 0.05 * rnd(r), 0.05 * rnd(r), 0.05 * rnd(r)));
        if (rnd(r) < 0.5)
            json_object_set_new(n, "offset", json_pack("[f,f,f]", sym(r, 50), sym(r, 50),
                                                       sym(r, 50)));
    } else {
        json_object_set_new(n, "of", k < 0.7 ? json_string(rnd(r) < 0.5 ? "u" : "v")
                                             : random_expr(r, depth + 1));
        json_object_set_new(n, "frequency", json_real(sym(r, 20)));
        if (rnd(r) < 0.5)
            json_object_set_new(n, "offset", json_real(sym(r, 10)));
    }
    if (rnd(r) < 0.7)
        json_object_set_new(n, "amplitude", json_real(sym(r, 5)));
    return n;
}

static json_t *random_expr(rng *r, int depth)
{
    int k = (int)(rnd(r) * (depth >= 3 ? 3 : 11));
    switch (k) {
    case 0:
        return json_real(sym(r, 3));
    case 1:
        return json_string(rnd(r) < 0.5 ? "u" : "v");
    case 2:
        return json_pack("{s:o}", "noise", random_noise(r, depth));
    case 3:
        return json_pack("{s:o}", "f0", random_expr(r, depth + 1));
    case 4:
        return json_pack("{s:[o,o,o]}", "ridge", random_expr(r, depth + 1),
                         random_expr(r, depth + 1), random_width(r));
    case 5:
        return json_pack("{s:o}", "band", random_expr(r, depth + 1));
    case 6: {
        double lo = sym(r, 1), hi = lo + 0.1 + rnd(r);
        return json_pack("{s:{s:o,s:f,s:f,s:f,s:f}}", "band", "of", random_expr(r, depth + 1),
                         "from", lo, "to", hi, "ramp", 0.5 * (hi - lo) * (0.1 + 0.9 * rnd(r)),
                         "height", sym(r, 4));
    }
    case 7:
    case 8: {
        json_t *l = json_array();
        int n = 1 + (int)(rnd(r) * 3);
        for (int i = 0; i < n; i++)
            json_array_append_new(l, random_expr(r, depth + 1));
        return json_pack("{s:o}", k == 7 ? "sum" : "product", l);
    }
    case 9:
        return json_pack("{s:o}", "neg", random_expr(r, depth + 1));
    default:
        return json_pack("{s:[f,o]}", "product", 1 + 9 * rnd(r), json_string("u"));
    }
}

static json_t *random_chain(rng *r)
{
    json_t *c = json_array();
    int n = 1 + (int)(rnd(r) * 5);
    for (int i = 0; i < n; i++) {
        double k = rnd(r);
        json_t *s;
        if (k < 0.3)
            s = json_pack("{s:o}", "add", random_expr(r, 1));
        else if (k < 0.45)
            s = json_pack("{s:o}", "sub", random_expr(r, 1));
        else if (k < 0.6)
            s = json_pack("{s:o}", "scale", random_expr(r, 2));
        else if (k < 0.65)
            s = json_pack("{s:o}", "set", random_expr(r, 1));
        else if (k < 0.8)
            s = json_pack("{s:o}", "add_noise", random_noise(r, 1));
        else {
            double lo = sym(r, 5), side = rnd(r); /* one side open, or neither */
            s = json_pack("{s:[o,o]}", "clamp", side < 0.25 ? json_null() : json_real(lo),
                          side > 0.75 ? json_null() : json_real(lo + 3 * rnd(r)));
        }
        json_array_append_new(c, s);
    }
    return c;
}

/* Random pairs differing in one variable: |d out| <= L |d var|. */
static int check_lipschitz(const irid_mod_chain *c, rng *r, double in_lo, double in_hi,
                           double *worst_ratio)
{
    int violations = 0;
    for (int wrt = 0; wrt < 4; wrt++) {
        double L = irid_mod_lipschitz_range(c, wrt, in_lo, in_hi);
        if (L < 0)
            continue;
        for (int i = 0; i < 3000; i++) {
            double x[3] = {sym(r, 500), sym(r, 500), sym(r, 500)}, y[3];
            double u = rnd(r), v = rnd(r), in = in_lo + (in_hi - in_lo) * rnd(r);
            double d = pow(10, -7 + 7 * rnd(r)), dist;
            memcpy(y, x, sizeof y);
            double u2 = u, v2 = v, in2 = in;
            if (wrt == IRID_MOD_WRT_X) {
                double dir[3] = {sym(r, 1), sym(r, 1), sym(r, 1)};
                double len = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
                for (int k = 0; k < 3; k++)
                    y[k] += dir[k] * d / len;
                dist = d;
            } else if (wrt == IRID_MOD_WRT_U) {
                u2 = fmin(1, u + d);
                dist = u2 - u;
            } else if (wrt == IRID_MOD_WRT_V) {
                v2 = fmin(1, v + d);
                dist = v2 - v;
            } else {
                in2 = fmin(in_hi, in + d * (in_hi - in_lo));
                dist = in2 - in;
            }
            double a = irid_mod_eval(c, in, x, u, v), b = irid_mod_eval(c, in2, y, u2, v2);
            double slack = 1e-12 * (1 + fabs(a));
            double ratio = L > 0 ? (fabs(a - b) - slack) / (L * dist) : (fabs(a - b) > slack);
            if (dist > 0 && ratio > *worst_ratio)
                *worst_ratio = ratio;
            violations += fabs(a - b) > L * dist + slack;
        }
    }
    return violations;
}

/* --------------------------------------------- emitted code on the device */

typedef struct chain_case {
    irid_mod_chain *c;
    char *text;           /* the JSON */
    double in_lo, in_hi;  /* inputs sampled from here */
} chain_case;

static const char *find_clang(char *buf, size_t cap)
{
    const char *env = getenv("IRID_CLANG");
    if (env && *env) {
        snprintf(buf, cap, "%s", env);
        return buf;
    }
    static const char *const names[] = {"clang", "clang-16", "clang-15", "clang-14", NULL};
    for (int i = 0; names[i]; i++) {
        char cmd[128];
        snprintf(cmd, sizeof cmd, "command -v %s >/dev/null 2>&1", names[i]);
        if (system(cmd) == 0) {
            snprintf(buf, cap, "%s", names[i]);
            return buf;
        }
    }
    return NULL;
}

static double chain_at(const irid_mod_chain *c, const double p[6])
{
    return irid_mod_eval(c, p[0], p + 1, p[4], p[5]);
}

/* How much the host result moves when any one float input moves by one
 * float ulp: the chain's own float conditioning at this point.  The device
 * rounds its intermediates at that level too (10u in f0(10u), f x in a noise
 * argument), so its error is a small multiple of this, however well the
 * arithmetic is done. */
static double float_sensitivity(const irid_mod_chain *c, const double p[6], double want)
{
    double s = 0;
    for (int j = 0; j < 6; j++) {
        double worst = 0;
        for (int d = -1; d <= 1; d += 2) {
            double q[6];
            memcpy(q, p, sizeof q);
            q[j] = nextafterf((float)p[j], d > 0 ? INFINITY : -INFINITY);
            if (j >= 4 && (q[j] < 0 || q[j] > 1))
                continue;
            double o = chain_at(c, q);
            if (isfinite(o))
                worst = fmax(worst, fabs(o - want));
        }
        s += worst;
    }
    return s;
}

static void test_emitted(irid_cl *cl, chain_case *cases, int ncases)
{
    irid_err err;
    char *base = NULL;
    if (!CHECK(irid_kernel_source(cl->kernel_dir, "modulate_selftest.cl", &base, &err) == 0,
               "selftest source: %s", err.msg))
        return;
    irid_strbuf sb;
    irid_sb_init(&sb);
    irid_sb_puts(&sb, base);
    free(base);
    irid_sb_puts(&sb, "\n");
    size_t base_len = sb.len;
    int emitted = 1;
    for (int k = 0; k < ncases; k++) {
        char name[32];
        snprintf(name, sizeof name, "chain_%d", k);
        if (!CHECK(irid_mod_emit(cases[k].c, name, &sb, &err) == 0, "emit %s: %s", name, err.msg))
            emitted = 0;
    }
    irid_sb_puts(&sb, "__kernel void run_chain(__global const float *in, __global const float *xs,"
                      " __global const float *uv, __global float *out, int n, int which)\n{\n"
                      "    int i = (int)get_global_id(0);\n    if (i >= n)\n        return;\n"
                      "    float3 x = (float3)(xs[3 * i], xs[3 * i + 1], xs[3 * i + 2]);\n"
                      "    float r = NAN;\n    switch (which) {\n");
    for (int k = 0; k < ncases; k++)
        irid_sb_printf(&sb,
                       "    case %d: r = chain_%d(in[i], x, uv[2 * i], uv[2 * i + 1]); break;\n", k,
                       k);
    irid_sb_puts(&sb, "    }\n    out[i] = r;\n}\n");
    if (!emitted || sb.oom) {
        irid_sb_free(&sb);
        return;
    }
    CHECK(strstr(sb.data + base_len, "double") == NULL, "the emitted code never says double");

    /* spir64, as the portability test does for every kernel entry file. */
    char clang[256];
    if (CHECK(find_clang(clang, sizeof clang) != NULL, "clang found (set IRID_CLANG)")) {
        const char *path = "test_modulation_emitted.cl";
        if (CHECK(irid_write_file_atomic(path, sb.data, sb.len, &err) == 0, "write %s: %s", path,
                  err.msg)) {
            char cmd[1024];
            snprintf(cmd, sizeof cmd,
                     "%s -cc1 -triple spir64 -cl-std=CL1.2 -finclude-default-header "
                     "-emit-llvm-bc -o /dev/null %s",
                     clang, path);
            CHECK(system(cmd) == 0, "emitted chains compile for spir64: %s", cmd);
        }
    }

    /* The device. */
    const char *src = sb.data;
    cl_int rc;
    cl_program prog = clCreateProgramWithSource(cl->context, 1, &src, NULL, &rc);
    if (!CHECK(rc == CL_SUCCESS, "clCreateProgramWithSource: %s", irid_cl_error_name(rc))) {
        irid_sb_free(&sb);
        return;
    }
    rc = clBuildProgram(prog, 1, &cl->device, "-cl-std=CL1.2", NULL, NULL);
    if (rc != CL_SUCCESS) {
        char log[16384] = "";
        clGetProgramBuildInfo(prog, cl->device, CL_PROGRAM_BUILD_LOG, sizeof log - 1, log, NULL);
        CHECK(0, "emitted chains build on the device: %s\n%s", irid_cl_error_name(rc), log);
        clReleaseProgram(prog);
        irid_sb_free(&sb);
        return;
    }
    enum { N = 4096 };
    float *in = malloc(sizeof(float) * N), *xs = malloc(sizeof(float) * 3 * N);
    float *uv = malloc(sizeof(float) * 2 * N), *out = malloc(sizeof(float) * N);
    rng r = {5150};
    double worst_all = 0;
    int worst_k = -1;
    for (int k = 0; k < ncases; k++) {
        for (int i = 0; i < N; i++) {
            in[i] = (float)(cases[k].in_lo + (cases[k].in_hi - cases[k].in_lo) * rnd(&r));
            double s = i % 3 == 0 ? 1e4 : 500;
            for (int j = 0; j < 3; j++)
                xs[3 * i + j] = (float)sym(&r, s);
            static const float corners[] = {0.6f, 0.65f, 0.75f, 0.8f, 0.0f, 1.0f};
            uv[2 * i] = i % 7 == 0 ? corners[(i / 7) % 6] : (float)rnd(&r);
            uv[2 * i + 1] = (float)rnd(&r);
        }
        int n = N, which = k;
        irid_arg args[] = {IRID_IN(in, sizeof(float) * N),     IRID_IN(xs, sizeof(float) * 3 * N),
                           IRID_IN(uv, sizeof(float) * 2 * N), IRID_OUT(out, sizeof(float) * N),
                           IRID_VALUE(&n),                     IRID_VALUE(&which)};
        if (!CHECK(irid_launch(cl, prog, "run_chain", N, args, 6, NULL, &err) == 0,
                   "run_chain %d: %s", k, err.msg))
            continue;
        double worst = 0, worst_use = 0, worst_near = 0; /* near: |x| <= 500 */
        int bad = 0, first_bad = -1, nonfinite = 0, loose = 0;
        for (int i = 0; i < N; i++) {
            double p[6] = {in[i], xs[3 * i], xs[3 * i + 1], xs[3 * i + 2], uv[2 * i],
                           uv[2 * i + 1]};
            double want = chain_at(cases[k].c, p);
            if (!isfinite(want) || fabs(want) > 1e30)
                continue;
            nonfinite += !isfinite(out[i]);
            double e = fabs(out[i] - want);
            double scale = fmax(1, fmax(fabs(want), fabs(p[0])));
            double tol = 1e-5 * scale + 8 * float_sensitivity(cases[k].c, p, want);
            loose += tol >= 1e-3 * scale; /* would miss an error of 1e-3 */
            if (!(e <= tol)) {
                bad++;
                if (first_bad < 0)
                    first_bad = i;
            }
            worst = fmax(worst, e / scale);
            if (i % 3 != 0)
                worst_near = fmax(worst_near, e / scale);
            worst_use = fmax(worst_use, e / tol);
        }
        if (worst_use > worst_all) {
            worst_all = worst_use;
            worst_k = k;
        }
        if (!CHECK(bad == 0 && nonfinite == 0,
                   "chain %d on the device equals the host (%d of %d outside tolerance, worst "
                   "relative %.3g): %s",
                   k, bad, N, worst, cases[k].text) &&
            first_bad >= 0) {
            int i = first_bad;
            double x[3] = {xs[3 * i], xs[3 * i + 1], xs[3 * i + 2]};
            printf("    e.g. in %.9g x (%.9g %.9g %.9g) u %.9g v %.9g: device %.9g host %.9g\n",
                   in[i], x[0], x[1], x[2], uv[2 * i], uv[2 * i + 1], out[i],
                   irid_mod_eval(cases[k].c, in[i], x, uv[2 * i], uv[2 * i + 1]));
        }
        if (k < 4)
            CHECK(loose <= N / 100, "example %d: the tolerance catches an error of 1e-3 of the "
                                    "scale at %d of %d points",
                  k, N - loose, N);
        if (k < 4)
            printf("  example %d on the device: error / scale %.3g (|x| <= 500: %.3g), error / "
                   "tolerance %.3g\n",
                   k, worst, worst_near, worst_use);
    }
    printf("  %d emitted chains on the device: largest error / tolerance %.3g (chain %d)\n",
           ncases, worst_all, worst_k);
    free(in);
    free(xs);
    free(uv);
    free(out);
    clReleaseProgram(prog);
    irid_sb_free(&sb);
}

static char *copy_text(const char *s)
{
    char *t = malloc(strlen(s) + 1);
    if (t)
        strcpy(t, s);
    return t;
}

static void test_chains(irid_cl *cl)
{
    enum { NRANDOM = 40 };
    chain_case cases[4 + NRANDOM];
    int n = 0;
    irid_err err;
    static const char *const docs[4] = {eq20, eq21, eq22, eq24};
    static const double docs_in[4][2] = {{0, 500}, {1.3, 1.8}, {0, 500}, {0, 1}};
    for (int k = 0; k < 4; k++) {
        cases[n].c = parse_text(docs[k], &err);
        cases[n].text = copy_text(docs[k]);
        cases[n].in_lo = docs_in[k][0];
        cases[n].in_hi = docs_in[k][1];
        if (CHECK(cases[n].c, "example %d parses: %s", k, err.msg))
            n++;
        else
            free(cases[n].text);
    }
    rng r = {8675309};
    for (int k = 0; k < NRANDOM; k++) {
        json_t *j = random_chain(&r);
        char *text = json_dumps(j, JSON_COMPACT | JSON_REAL_PRECISION(9));
        irid_mod_chain *c = NULL;
        int rc = irid_mod_parse(j, FILE_NAME, CHAIN_PATH, &c, &err);
        json_decref(j);
        if (!CHECK(rc == 0, "random chain %d parses: %s (%s)", k, rc ? err.msg : "", text)) {
            free(text);
            continue;
        }
        cases[n].c = c;
        cases[n].text = text;
        cases[n].in_lo = -2;
        cases[n].in_hi = 3;
        n++;
    }

    /* Lipschitz bounds on random pairs. */
    int violations = 0, finite = 0;
    double worst_ratio = 0;
    for (int k = 0; k < n; k++) {
        int v = check_lipschitz(cases[k].c, &r, cases[k].in_lo, cases[k].in_hi, &worst_ratio);
        if (!CHECK(v == 0, "chain %d: %d random pairs exceed its Lipschitz bounds: %s", k, v,
                   cases[k].text))
            violations += v;
        for (int wrt = 0; wrt < 4; wrt++)
            finite += irid_mod_lipschitz_range(cases[k].c, wrt, cases[k].in_lo,
                                               cases[k].in_hi) >= 0;
    }
    CHECK(finite > 3 * n, "most bounds are finite (%d of %d)", finite, 4 * n);
    printf("  Lipschitz bounds on %d chains x 4 variables x 3000 pairs: %d violations, largest "
           "|d out| / (L |d var|) = %.3f; %d of %d bounds finite\n",
           n, violations, worst_ratio, finite, 4 * n);

    /* Output ranges contain what the chains produce. */
    int outside = 0;
    for (int k = 0; k < n; k++) {
        double lo, hi;
        irid_mod_range(cases[k].c, cases[k].in_lo, cases[k].in_hi, &lo, &hi);
        for (int i = 0; i < 2000; i++) {
            double x[3] = {sym(&r, 1e3), sym(&r, 1e3), sym(&r, 1e3)};
            double in = cases[k].in_lo + (cases[k].in_hi - cases[k].in_lo) * rnd(&r);
            double o = irid_mod_eval(cases[k].c, in, x, rnd(&r), rnd(&r));
            outside += o < lo - 1e-9 * (1 + fabs(lo)) || o > hi + 1e-9 * (1 + fabs(hi));
        }
    }
    CHECK(outside == 0, "irid_mod_range contains every sampled output (%d outside)", outside);

    test_emitted(cl, cases, n);

    /* The emitted text of eq. 20, for the record (and a spot check). */
    irid_strbuf sb;
    irid_sb_init(&sb);
    if (CHECK(irid_mod_emit(cases[0].c, "film_thickness_0", &sb, &err) == 0, "emit: %s",
              err.msg)) {
        CHECK(strstr(sb.data, "irid_noise3(0.02f * x.x, 0.02f * x.y, 0.02f * x.z)") &&
                  strstr(sb.data, "irid_mod_at_least(m, 0.0f)"),
              "eq. 20 emits noise and a one-sided clamp:\n%s", sb.data);
        printf("%s", sb.data);
    }
    irid_sb_free(&sb);
    irid_sb_init(&sb);
    if (CHECK(irid_mod_emit(cases[3].c, "density_shape", &sb, &err) == 0, "emit: %s", err.msg)) {
        CHECK(strstr(sb.data, "/* irid_mod_f0(0.2f) */") != NULL,
              "eq. 24 folds f0(0.2) to a literal with a comment");
        printf("%s", sb.data);
    }
    irid_sb_free(&sb);
    CHECK(irid_mod_emit(cases[0].c, "2bad", &sb, &err) != 0 && strstr(err.msg, "identifier"),
          "a bad function name is refused");
    irid_sb_free(&sb);

    for (int k = 0; k < n; k++) {
        irid_mod_free(cases[k].c);
        free(cases[k].text);
    }
}

/* ----------------------------------------------------------- bad input */

static void test_errors(void)
{
    static const struct {
        const char *json;
        const char *path; /* after "scene.json: " */
        const char *key;  /* also in the message */
    } bad[] = {
        {"{\"add\": 1}", CHAIN_PATH ":", "must be an array"},
        {"[5]", CHAIN_PATH "[0]:", "a step must be an object"},
        {"[{\"ad\": 1}]", CHAIN_PATH "[0]:", "unknown key \"ad\""},
        {"[{\"add\": 1}, {\"add\": {\"nois\": {}}}]", CHAIN_PATH "[1].add:",
         "unknown key \"nois\""},
        {"[{\"add_noise\": {\"of\": \"x\", \"frequncy\": 1}}]", CHAIN_PATH "[0].add_noise:",
         "unknown key \"frequncy\""},
        {"[{\"add_noise\": {\"frequency\": 1}}]", CHAIN_PATH "[0].add_noise:",
         "missing key \"of\""},
        {"[{\"add\": {\"noise\": {\"of\": \"x\", \"frequency\": [1, 2]}}}]",
         CHAIN_PATH "[0].add.noise:", "\"frequency\" must be a number or [x, y, z]"},
        {"[{\"add\": {\"noise\": {\"of\": \"u\", \"frequency\": [1, 2, 3]}}}]",
         CHAIN_PATH "[0].add.noise:", "\"frequency\" must be a number"},
        {"[{\"add\": {\"noise\": {\"of\": \"x\", \"amplitude\": \"big\"}}}]",
         CHAIN_PATH "[0].add.noise:", "\"amplitude\" must be a number"},
        {"[{\"add\": \"w\"}]", CHAIN_PATH "[0].add:", "unknown variable \"w\""},
        {"[{\"add\": \"x\"}]", CHAIN_PATH "[0].add:", "\"x\" is the 3-D position"},
        {"[{\"add\": [1]}]", CHAIN_PATH "[0].add:", "expected a number, \"u\", \"v\""},
        {"[{\"scale\": true}]", CHAIN_PATH "[0].scale:", "expected a number"},
        {"[{\"add\": 1e39}]", CHAIN_PATH "[0].add:", "does not fit in a float"},
        {"[{\"add\": 1, \"sub\": 2}]", CHAIN_PATH "[0]:", "one operation"},
        {"[{\"comment\": \"nothing\"}]", CHAIN_PATH "[0]:", "no operation"},
        {"[{\"add\": 1, \"comment\": 3}]", CHAIN_PATH "[0].comment", "must be a string"},
        {"[{\"add\": {\"f0\": 1, \"neg\": 2}}]", CHAIN_PATH "[0].add:", "exactly one key"},
        {"[{\"clamp\": [1, 0]}]", CHAIN_PATH "[0].clamp:", "lo = 1 is above hi = 0"},
        {"[{\"clamp\": [null, null]}]", CHAIN_PATH "[0].clamp:", "at least one bound"},
        {"[{\"clamp\": 0}]", CHAIN_PATH "[0].clamp", "must be [lo, hi]"},
        {"[{\"clamp\": [0, \"max\"]}]", CHAIN_PATH "[0].clamp:", "hi must be a number"},
        {"[{\"add\": {\"ridge\": [1, 2]}}]", CHAIN_PATH "[0].add.ridge",
         "must be [t, height, width]"},
        {"[{\"add\": {\"ridge\": {\"t\": 1, \"height\": 2}}}]", CHAIN_PATH "[0].add.ridge:",
         "missing key \"width\""},
        {"[{\"add\": {\"ridge\": {\"t\": 1, \"height\": 2, \"widht\": 3}}}]",
         CHAIN_PATH "[0].add.ridge:", "unknown key \"widht\""},
        {"[{\"add\": {\"ridge\": [1, 2, {\"f0\": \"q\"}]}}]", CHAIN_PATH "[0].add.ridge[2].f0:",
         "unknown variable \"q\""},
        {"[{\"add\": {\"band\": {\"of\": \"u\", \"from\": 0.8, \"to\": 0.6}}}]",
         CHAIN_PATH "[0].add.band:", "\"from\" (0.8) must be below \"to\" (0.6)"},
        {"[{\"add\": {\"band\": {\"of\": \"u\", \"ramp\": 0.5}}}]", CHAIN_PATH "[0].add.band:",
         "\"ramp\" = 0.5 must be in (0, (to - from)/2"},
        {"[{\"add\": {\"band\": {\"from\": 0.1}}}]", CHAIN_PATH "[0].add.band:",
         "missing key \"of\""},
        {"[{\"add\": {\"sum\": []}}]", CHAIN_PATH "[0].add.sum", "non-empty array"},
        {"[{\"add\": {\"product\": [1, {\"sum\": [2, {\"neg\": \"z\"}]}]}}]",
         CHAIN_PATH "[0].add.product[1].sum[1].neg:", "unknown variable \"z\""},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        irid_err err;
        err.msg[0] = '\0';
        irid_mod_chain *c = parse_text(bad[i].json, &err);
        char want_path[256];
        snprintf(want_path, sizeof want_path, FILE_NAME ": %s", bad[i].path);
        CHECK(!c && strstr(err.msg, want_path) && strstr(err.msg, bad[i].key),
              "bad chain %s\n    gives: %s\n    wanted: \"%s\" ... \"%s\"", bad[i].json, err.msg,
              want_path, bad[i].key);
        irid_mod_free(c);
    }

    /* Too deep. */
    char deep[2048] = "[{\"add\": ";
    for (int i = 0; i < 40; i++)
        strcat(deep, "{\"neg\": ");
    strcat(deep, "1");
    for (int i = 0; i < 40; i++)
        strcat(deep, "}");
    strcat(deep, "}]");
    irid_err err;
    irid_mod_chain *c = parse_text(deep, &err);
    CHECK(!c && strstr(err.msg, "nested deeper than"), "40 nested expressions: %s", err.msg);
    irid_mod_free(c);

    /* An example of the message, for the record. */
    c = parse_text("[{\"add_noise\": {\"of\": \"x\", \"frequency\": 0.02}}, {\"clmap\": [0, 1]}]",
                   &err);
    printf("  bad chain message: %s\n", err.msg);
    irid_mod_free(c);
}

int main(void)
{
    test_primitives();
    test_examples();
    test_errors();

    irid_cl cl;
    th_open(&cl);
    irid_program prog;
    th_build(&cl, "modulate_selftest.cl", "", &prog);
    test_device_primitives(&cl, &prog);
    test_device_floor(&cl, &prog);
    irid_program_release(&prog);
    test_chains(&cl);
    irid_cl_close(&cl);
    return th_finish("test_modulation");
}
