/* irid: test_noise -- Perlin's improved noise (kernels/noise.h), host double
 * and device float.
 *
 * References:
 *   - Perlin's published values of his reference implementation:
 *     noise(3.14, 42, 7) = 0.13691995878400012,
 *     noise(-4.2, 10, 6) = 0.14208000000000043;
 *   - an independent double implementation written here straight from the
 *     paper's formulas: the 16 gradient vectors spelled out, the doubled
 *     permutation indexed as P[P[P[X] + Y] + Z], and the noise as the sum of
 *     the eight corner terms weighted by products of fades (noise.h uses
 *     bit tests and nested lerps).  Tolerance 1e-12.
 * Properties: 0 at lattice points (exactly), range [-1, 1] on 1e6 points,
 * the documented extremes attained, slopes within the documented Lipschitz
 * bounds, period 256.
 * Device: float kernel against the host double on the same float inputs
 * (up to |p| = 1e4) within 2e-6; bitwise deterministic.
 *
 * `test_noise --measure` reruns the measurements behind noise.h's constants
 * (about a minute; not part of ctest). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "kernels/noise.h"

/* ------------------------------------------------ independent reference */

static const int ref_grad[16][3] = {
    {1, 1, 0},  {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0}, {1, 0, 1},  {-1, 0, 1},
    {1, 0, -1}, {-1, 0, -1}, {0, 1, 1}, {0, -1, 1},  {0, 1, -1}, {0, -1, -1},
    {1, 1, 0},  {0, -1, 1}, {-1, 1, 0}, {0, -1, -1}};

typedef struct ref_table {
    int p[512];
} ref_table;

static void ref_init(ref_table *t)
{
    for (int i = 0; i < 512; i++)
        t->p[i] = irid_perlin_perm[i % 256];
}

static double ref_fade(double t) { return 6 * pow(t, 5) - 15 * pow(t, 4) + 10 * pow(t, 3); }

static double ref_noise(const ref_table *t, double x, double y, double z)
{
    double fl[3] = {floor(x), floor(y), floor(z)};
    double f[3] = {x - fl[0], y - fl[1], z - fl[2]};
    int c[3];
    for (int k = 0; k < 3; k++)
        c[k] = (int)(((long long)fl[k] % 256 + 256) % 256);
    double sum = 0;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++)
            for (int k = 0; k < 2; k++) {
                int h = t->p[t->p[t->p[c[0] + i] + c[1] + j] + c[2] + k];
                const int *g = ref_grad[h % 16];
                double w = (i ? ref_fade(f[0]) : 1 - ref_fade(f[0])) *
                           (j ? ref_fade(f[1]) : 1 - ref_fade(f[1])) *
                           (k ? ref_fade(f[2]) : 1 - ref_fade(f[2]));
                sum += w * (g[0] * (f[0] - i) + g[1] * (f[1] - j) + g[2] * (f[2] - k));
            }
    return sum;
}

/* ------------------------------------------------------------- helpers */

typedef struct rng {
    uint64_t s;
} rng;

static double rnd(rng *r) /* uniform in [0, 1) */
{
    r->s ^= r->s << 13;
    r->s ^= r->s >> 7;
    r->s ^= r->s << 17;
    return (double)(r->s >> 11) * 0x1p-53;
}

static double sym(rng *r, double a) { return a * (2 * rnd(r) - 1); }

/* Where the measurements found the extremes (test_noise --measure). */
static const double max3_at[3] = {223.355256701, 61.518507791, 233.5};
static const double max1_at = 225.8929;
static const double steep3_at[3] = {249.496289492, 184.514199114, 67.514987183};

static double slope3(double x, double y, double z)
{
    const double h = 1e-6;
    double g[3] = {irid_noise3(x + h, y, z) - irid_noise3(x - h, y, z),
                   irid_noise3(x, y + h, z) - irid_noise3(x, y - h, z),
                   irid_noise3(x, y, z + h) - irid_noise3(x, y, z - h)};
    return sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]) / (2 * h);
}

/* ------------------------------------------------------------ host tests */

static void test_table(void)
{
    int seen[256] = {0};
    for (int i = 0; i < 256; i++)
        seen[irid_perlin_perm[i]]++;
    int ok = 1;
    for (int i = 0; i < 256; i++)
        ok &= seen[i] == 1;
    CHECK(ok, "the table is a permutation of 0..255");
    CHECK(irid_perlin_perm[0] == 151 && irid_perlin_perm[255] == 180, "table ends 151 .. 180");
}

/* irid_noise1 evaluates the line (t, 0.5, 0.5) from its own table
 * (kernels/noise.h, irid_noise1_line); it must be the 3-D noise there, by
 * this file's independent reference, to rounding (1e-12, where values are
 * O(1)), shifted or not. */
static void test_line(void)
{
    ref_table t;
    ref_init(&t);
    rng r = {9191};
    double worst = 0, worst_shift = 0;
    for (int i = 0; i < 400000; i++) {
        double x = i < 1000 ? i * 0.25 - 125.0 : sym(&r, i < 200000 ? 300 : 1e4);
        double want = ref_noise(&t, x, IRID_NOISE1_Y, IRID_NOISE1_Z) / IRID_NOISE1_RAW_MAX;
        want = want < -1 ? -1 : want > 1 ? 1 : want;
        worst = fmax(worst, fabs(irid_noise1(x) - want));
        int sh = (int)(rnd(&r) * 600) - 300;
        double ws = ref_noise(&t, x + sh, IRID_NOISE1_Y, IRID_NOISE1_Z) / IRID_NOISE1_RAW_MAX;
        ws = ws < -1 ? -1 : ws > 1 ? 1 : ws;
        worst_shift = fmax(worst_shift, fabs(irid_noise1_shifted(x, sh) - ws));
    }
    printf("  noise1 against the 3-D reference on its line: %.3g, shifted %.3g\n", worst, worst_shift);
    CHECK(worst < 1e-12, "noise1 is the 3-D noise on (t, 0.5, 0.5) (worst %.3g on 4e5 points)", worst);
    CHECK(worst_shift < 1e-9, "noise1_shifted(t, s) is the 3-D noise at (t + s, 0.5, 0.5) (worst %.3g)",
          worst_shift);
}

static void test_reference_values(void)
{
    double a = irid_noise3_raw(3.14, 42, 7), b = irid_noise3_raw(-4.2, 10, 6);
    CHECK(fabs(a - 0.13691995878400012) < 1e-15, "Perlin's noise(3.14, 42, 7): %.17g", a);
    CHECK(fabs(b - 0.14208000000000043) < 1e-15, "Perlin's noise(-4.2, 10, 6): %.17g", b);

    ref_table t;
    ref_init(&t);
    CHECK(fabs(ref_noise(&t, 3.14, 42, 7) - 0.13691995878400012) < 1e-15,
          "the test's own reference gives Perlin's value too");
    rng r = {0x9E3779B97F4A7C15ull};
    double worst = 0;
    for (int i = 0; i < 200000; i++) {
        double s = i < 100000 ? 300 : 1e4;
        double x = sym(&r, s), y = sym(&r, s), z = sym(&r, s);
        worst = fmax(worst, fabs(irid_noise3_raw(x, y, z) - ref_noise(&t, x, y, z)));
    }
    CHECK(worst < 1e-12, "noise.h matches the independent reference on 2e5 points (worst %.3g)",
          worst);
    printf("  host vs independent reference: worst |diff| %.3g on 2e5 points\n", worst);
}

static void test_lattice(void)
{
    rng r = {12345};
    int nonzero = 0;
    for (int i = 0; i < 20000; i++) {
        double s = i < 10000 ? 300 : 1e4;
        double x = floor(sym(&r, s)), y = floor(sym(&r, s)), z = floor(sym(&r, s));
        nonzero += irid_noise3_raw(x, y, z) != 0 || irid_noise3(x, y, z) != 0;
    }
    CHECK(nonzero == 0, "0 at integer lattice points (%d of 2e4 were not)", nonzero);
}

static void test_range(void)
{
    rng r = {777};
    double lo = 0, hi = 0, lo1 = 0, hi1 = 0;
    int outside = 0;
    for (int i = 0; i < 1000000; i++) {
        double x = rnd(&r) * 256, y = rnd(&r) * 256, z = rnd(&r) * 256;
        double n = irid_noise3(x, y, z), m = irid_noise1(x);
        outside += !(n >= -1 && n <= 1) || !(m >= -1 && m <= 1);
        lo = fmin(lo, n);
        hi = fmax(hi, n);
        lo1 = fmin(lo1, m);
        hi1 = fmax(hi1, m);
    }
    CHECK(outside == 0, "noise3 and noise1 within [-1, 1] on 1e6 points (%d outside)", outside);
    CHECK(hi - lo > 1.8, "noise3 spans most of [-1, 1] on 1e6 points: [%.4f, %.4f]", lo, hi);
    CHECK(hi1 - lo1 > 1.7, "noise1 spans most of [-1, 1] on 1e6 points: [%.4f, %.4f]", lo1, hi1);
    printf("  1e6 random points: noise3 in [%.6f, %.6f], noise1 in [%.6f, %.6f]\n", lo, hi, lo1,
           hi1);

    /* The documented scale: the extremes found by the exhaustive search are
     * attained, at 1 exactly after the clamp. */
    double raw = irid_noise3_raw(max3_at[0], max3_at[1], max3_at[2]);
    CHECK(fabs(raw - IRID_NOISE_RAW_MAX) < 1e-7, "raw maximum %.10f = IRID_NOISE_RAW_MAX", raw);
    CHECK(irid_noise3(max3_at[0], max3_at[1], max3_at[2]) > 1 - 1e-7,
          "noise3 reaches 1 at its maximum");
    double raw1 = irid_noise3_raw(max1_at, IRID_NOISE1_Y, IRID_NOISE1_Z);
    CHECK(fabs(fabs(raw1) - IRID_NOISE1_RAW_MAX) < 1e-6, "noise1's raw extreme %.9f", raw1);
    CHECK(fabs(irid_noise1(max1_at)) > 1 - 1e-6, "noise1 reaches +-1 at its extreme");
}

static void test_slopes(void)
{
    rng r = {4242};
    double worst3 = 0, worst1 = 0; /* largest |dn| / (L |dp|) */
    for (int i = 0; i < 200000; i++) {
        double x = sym(&r, 300), y = sym(&r, 300), z = sym(&r, 300);
        double d = pow(10, -6 + 5.5 * rnd(&r)); /* 1e-6 .. 0.3 */
        double dx = sym(&r, 1), dy = sym(&r, 1), dz = sym(&r, 1);
        double len = sqrt(dx * dx + dy * dy + dz * dz);
        if (len < 1e-3)
            continue;
        dx *= d / len;
        dy *= d / len;
        dz *= d / len;
        double dn = fabs(irid_noise3(x + dx, y + dy, z + dz) - irid_noise3(x, y, z));
        worst3 = fmax(worst3, (dn - 1e-13) / (IRID_NOISE3_LIPSCHITZ * d));
        double dm = fabs(irid_noise1(x + dx) - irid_noise1(x));
        if (fabs(dx) > 0)
            worst1 = fmax(worst1, (dm - 1e-13) / (IRID_NOISE1_LIPSCHITZ * fabs(dx)));
    }
    CHECK(worst3 <= 1, "|dnoise3| <= %.2f |dp| on 2e5 random pairs (worst ratio %.3f)",
          IRID_NOISE3_LIPSCHITZ, worst3);
    CHECK(worst1 <= 1, "|dnoise1| <= %.2f |dt| on 2e5 random pairs (worst ratio %.3f)",
          IRID_NOISE1_LIPSCHITZ, worst1);

    /* Small steps give small changes: continuity across cell faces. */
    double jump = 0;
    for (int i = 0; i < 10000; i++) {
        double y = sym(&r, 100), z = sym(&r, 100);
        double x = floor(sym(&r, 100));
        jump = fmax(jump, fabs(irid_noise3(x - 1e-9, y, z) - irid_noise3(x + 1e-9, y, z)));
    }
    CHECK(jump < 1e-8, "continuous across lattice planes (largest jump %.3g over 2e-9)", jump);

    /* The bounds are not loose: the steepest point found is close. */
    double s = slope3(steep3_at[0], steep3_at[1], steep3_at[2]);
    CHECK(s <= IRID_NOISE3_LIPSCHITZ && s > IRID_NOISE3_LIPSCHITZ / 1.15,
          "steepest measured slope %.4f is within 15%% below the bound %.2f", s,
          IRID_NOISE3_LIPSCHITZ);
    printf("  slopes: worst |dn|/(L|dp|) %.3f (3-D), %.3f (1-D); steepest point %.4f vs L %.2f\n",
           worst3, worst1, s, IRID_NOISE3_LIPSCHITZ);

    double p = fabs(irid_noise3(3.3 + 256, -7.1 - 512, 2.9 + 768) - irid_noise3(3.3, -7.1, 2.9));
    CHECK(p < 1e-12, "period 256 (%.3g)", p);

    /* Integer shifts move the lattice exactly: the same as adding them. */
    double shift_err = 0;
    for (int i = 0; i < 20000; i++) {
        double x = sym(&r, 50), y = sym(&r, 50), z = sym(&r, 50);
        int sx = (int)sym(&r, 600), sy = (int)sym(&r, 600), sz = (int)sym(&r, 600);
        shift_err = fmax(shift_err, fabs(irid_noise3_shifted(x, y, z, sx, sy, sz) -
                                         irid_noise3(x + sx, y + sy, z + sz)));
        shift_err = fmax(shift_err, fabs(irid_noise1_shifted(x, sx) - irid_noise1(x + sx)));
    }
    CHECK(shift_err < 1e-12, "shifted noise equals noise of the shifted point (%.3g)", shift_err);
}

/* ---------------------------------------------------------- device tests */

static void test_device(irid_cl *cl)
{
    irid_program prog;
    th_build(cl, "modulate_selftest.cl", "", &prog);
    enum { N = 65536 };
    float *p = malloc(sizeof(float) * 3 * N);
    float *out = malloc(sizeof(float) * 3 * N), *again = malloc(sizeof(float) * 3 * N);
    rng r = {99};
    for (int i = 0; i < N; i++) {
        for (int k = 0; k < 3; k++) {
            double v;
            switch (i % 6) {
            case 0:
                v = sym(&r, 4); /* around the origin, negative cells */
                break;
            case 1:
                v = sym(&r, 300);
                break;
            case 2:
                v = sym(&r, 1e4); /* large coordinates */
                break;
            case 3:
                v = floor(sym(&r, 1e4)) + sym(&r, 1e-3); /* just beside lattice planes */
                break;
            case 4:
                v = floor(sym(&r, 1e4)); /* lattice points */
                break;
            default:
                v = k == 0 ? max3_at[0] + sym(&r, 1e-3) : max3_at[k];
                break;
            }
            p[3 * i + k] = (float)v;
        }
    }
    int n = N;
    irid_arg args[] = {IRID_IN(p, sizeof(float) * 3 * N), IRID_OUT(out, sizeof(float) * 3 * N),
                       IRID_VALUE(&n)};
    irid_arg args2[] = {IRID_IN(p, sizeof(float) * 3 * N),
                        IRID_OUT(again, sizeof(float) * 3 * N), IRID_VALUE(&n)};
    irid_err err;
    int rc = irid_launch(cl, prog.program, "noise_eval", N, args, 3, NULL, &err);
    if (CHECK(rc == 0, "noise_eval ran: %s", rc ? err.msg : "")) {
        double worst[3] = {0, 0, 0};
        int worst_i[3] = {0, 0, 0}, lattice_nonzero = 0, nonfinite = 0;
        for (int i = 0; i < N; i++) {
            double x = p[3 * i], y = p[3 * i + 1], z = p[3 * i + 2];
            double want[3] = {irid_noise3_raw(x, y, z), irid_noise3(x, y, z), irid_noise1(x)};
            for (int k = 0; k < 3; k++) {
                double got = out[k * N + i];
                nonfinite += !isfinite(got);
                double e = fabs(got - want[k]);
                if (e > worst[k]) {
                    worst[k] = e;
                    worst_i[k] = i;
                }
            }
            if (i % 6 == 4)
                lattice_nonzero += out[i] != 0 || out[N + i] != 0;
        }
        static const char *const what[3] = {"noise3_raw", "noise3", "noise1"};
        for (int k = 0; k < 3; k++) {
            int i = worst_i[k];
            CHECK(worst[k] <= 2e-6, "device %s within 2e-6 of host double (worst %.3g at %.9g %.9g "
                                    "%.9g)",
                  what[k], worst[k], p[3 * i], p[3 * i + 1], p[3 * i + 2]);
        }
        printf("  device float vs host double on %d points up to |p| = 1e4: worst %.3g (raw), "
               "%.3g (noise3), %.3g (noise1)\n",
               N, worst[0], worst[1], worst[2]);
        CHECK(nonfinite == 0, "device results finite (%d were not)", nonfinite);
        CHECK(lattice_nonzero == 0, "device noise is 0 at lattice points (%d were not)",
              lattice_nonzero);
        rc = irid_launch(cl, prog.program, "noise_eval", N, args2, 3, NULL, &err);
        CHECK(rc == 0 && memcmp(out, again, sizeof(float) * 3 * N) == 0,
              "device noise is deterministic (bitwise equal on a second run)");
    }
    free(p);
    free(out);
    free(again);
    irid_program_release(&prog);
}

/* ------------------------------------------------- the measurements */

static double ascend(double (*f)(const double *), double *p)
{
    double best = f(p), step = 0.05;
    while (step > 1e-10) {
        int improved = 0;
        for (int d = 0; d < 3; d++)
            for (int s = -1; s <= 1; s += 2) {
                double q[3] = {p[0], p[1], p[2]};
                q[d] += s * step;
                double v = f(q);
                if (v > best) {
                    best = v;
                    memcpy(p, q, sizeof q);
                    improved = 1;
                }
            }
        if (!improved)
            step *= 0.5;
    }
    return best;
}

static double abs_raw(const double *p) { return fabs(irid_noise3_raw(p[0], p[1], p[2])); }

static double grad_raw(const double *p)
{
    const double h = 1e-6;
    double g[3] = {
        irid_noise3_raw(p[0] + h, p[1], p[2]) - irid_noise3_raw(p[0] - h, p[1], p[2]),
        irid_noise3_raw(p[0], p[1] + h, p[2]) - irid_noise3_raw(p[0], p[1] - h, p[2]),
        irid_noise3_raw(p[0], p[1], p[2] + h) - irid_noise3_raw(p[0], p[1], p[2] - h)};
    return sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]) / (2 * h);
}

#define TOP 2048
typedef struct top_list {
    double p[TOP][3];
    double v[TOP];
    int min;
} top_list;

static void top_push(top_list *t, const double *p, double v)
{
    if (v <= t->v[t->min])
        return;
    memcpy(t->p[t->min], p, sizeof t->p[0]);
    t->v[t->min] = v;
    for (int k = 0; k < TOP; k++)
        if (t->v[k] < t->v[t->min])
            t->min = k;
}

/* Bound over every choice of corner gradients: the noise is a sum of one
 * term per corner, w_i(p) g_i.(p - c_i), so max over gradients separates
 * into a per-corner max.  Evaluated on a grid of the cell (by symmetry the
 * wedge 1/2 >= x >= y >= z >= 0 suffices). */
static double config_free_bound(int n)
{
    double best = 0;
    for (int a = 0; a <= n; a++)
        for (int b = 0; b <= a; b++)
            for (int c = 0; c <= b; c++) {
                double p[3] = {0.5 * a / n, 0.5 * b / n, 0.5 * c / n}, s = 0;
                for (int i = 0; i < 8; i++) {
                    int ci[3] = {i & 1, (i >> 1) & 1, (i >> 2) & 1};
                    double w = 1, d[3];
                    for (int k = 0; k < 3; k++) {
                        double f = irid_noise_fade(p[k]);
                        w *= ci[k] ? f : 1 - f;
                        d[k] = p[k] - ci[k];
                    }
                    double m = -1e300;
                    for (int g = 0; g < 12; g++)
                        m = fmax(m, w * (ref_grad[g][0] * d[0] + ref_grad[g][1] * d[1] +
                                         ref_grad[g][2] * d[2]));
                    s += m;
                }
                best = fmax(best, s);
            }
    return best;
}

/* The same for the slope: |grad n| = max over unit e of e.grad n, and for a
 * fixed e the maximum over gradient choices separates per corner again.
 * Grid of the wedge (step 1/40) times 1500 directions (a Fibonacci sphere). */
static double config_free_slope_bound(void)
{
    enum { NE = 1500, NG = 20 };
    static double dir[NE][3];
    for (int i = 0; i < NE; i++) {
        double z = 1 - 2 * (i + 0.5) / NE, r = sqrt(1 - z * z), a = i * 2.399963229728653;
        dir[i][0] = r * cos(a);
        dir[i][1] = r * sin(a);
        dir[i][2] = z;
    }
    double best = 0;
    for (int a = 0; a <= NG; a++)
        for (int b = 0; b <= a; b++)
            for (int c = 0; c <= b; c++) {
                double p[3] = {0.5 * a / NG, 0.5 * b / NG, 0.5 * c / NG};
                double f[3], df[3];
                for (int k = 0; k < 3; k++) {
                    f[k] = irid_noise_fade(p[k]);
                    df[k] = 30 * p[k] * p[k] * (p[k] - 1) * (p[k] - 1);
                }
                /* v[i][g] = grad of w_i(p) g.(p - c_i), per corner and gradient */
                double v[8][12][3];
                for (int i = 0; i < 8; i++) {
                    int ci[3] = {i & 1, (i >> 1) & 1, (i >> 2) & 1};
                    double wk[3], dw[3], d[3];
                    for (int k = 0; k < 3; k++) {
                        wk[k] = ci[k] ? f[k] : 1 - f[k];
                        d[k] = p[k] - ci[k];
                    }
                    for (int k = 0; k < 3; k++)
                        dw[k] = (ci[k] ? df[k] : -df[k]) * wk[(k + 1) % 3] * wk[(k + 2) % 3];
                    double w = wk[0] * wk[1] * wk[2];
                    for (int g = 0; g < 12; g++) {
                        const int *G = ref_grad[g];
                        double dot = G[0] * d[0] + G[1] * d[1] + G[2] * d[2];
                        for (int k = 0; k < 3; k++)
                            v[i][g][k] = dw[k] * dot + w * G[k];
                    }
                }
                for (int e = 0; e < NE; e++) {
                    double s = 0;
                    for (int i = 0; i < 8; i++) {
                        double m = -1e300;
                        for (int g = 0; g < 12; g++)
                            m = fmax(m, dir[e][0] * v[i][g][0] + dir[e][1] * v[i][g][1] +
                                            dir[e][2] * v[i][g][2]);
                        s += m;
                    }
                    best = fmax(best, s);
                }
            }
    return best;
}

static int measure(void)
{
    static top_list tv, tg;
    const double o[3] = {0.2, 0.5, 0.8};
    double sampled = 0;
    for (int X = 0; X < 256; X++)
        for (int Y = 0; Y < 256; Y++)
            for (int Z = 0; Z < 256; Z++) {
                double bv = 0, pv[3] = {0, 0, 0};
                for (int a = 0; a < 27; a++) {
                    double q[3] = {X + o[a % 3], Y + o[(a / 3) % 3], Z + o[a / 9]};
                    double v = abs_raw(q);
                    if (v > bv) {
                        bv = v;
                        memcpy(pv, q, sizeof q);
                    }
                }
                double c[3] = {X + 0.5, Y + 0.5, Z + 0.5};
                sampled = fmax(sampled, bv);
                top_push(&tv, pv, bv);
                top_push(&tg, c, grad_raw(c));
            }
    double bv = 0, bg = 0, pv[3] = {0, 0, 0}, pg[3] = {0, 0, 0};
    for (int k = 0; k < TOP; k++) {
        double v = ascend(abs_raw, tv.p[k]), g = ascend(grad_raw, tg.p[k]);
        if (v > bv) {
            bv = v;
            memcpy(pv, tv.p[k], sizeof pv);
        }
        if (g > bg) {
            bg = g;
            memcpy(pg, tg.p[k], sizeof pg);
        }
    }
    printf("all 256^3 cells, 27 samples each: max |raw| sampled %.9f, best %d refined %.9f at "
           "(%.9f, %.9f, %.9f)\n",
           sampled, TOP, bv, pv[0], pv[1], pv[2]);
    printf("bound over every gradient choice (grid 1/200): %.9f\n", config_free_bound(100));
    printf("slope bound over every gradient choice (grid 1/40, 1500 directions): %.6f\n",
           config_free_slope_bound());
    printf("steepest raw slope (cell centres, best %d refined): %.6f at (%.9f, %.9f, %.9f); "
           "scaled %.6f\n",
           TOP, bg, pg[0], pg[1], pg[2], bg / IRID_NOISE_RAW_MAX);
    long n1 = 25600000;
    double h = 256.0 / (double)n1, m1 = 0, t1 = 0, s1 = 0;
    double prev = irid_noise3_raw(0, IRID_NOISE1_Y, IRID_NOISE1_Z);
    for (long i = 1; i <= n1; i++) {
        double t = (double)i * h, v = irid_noise3_raw(t, IRID_NOISE1_Y, IRID_NOISE1_Z);
        if (fabs(v) > m1) {
            m1 = fabs(v);
            t1 = t;
        }
        s1 = fmax(s1, fabs(v - prev) / h);
        prev = v;
    }
    printf("line (t, %.1f, %.1f) over its period every %.0e: max |raw| %.9f at t = %.5f, max "
           "slope %.6f raw, %.6f scaled\n",
           IRID_NOISE1_Y, IRID_NOISE1_Z, h, m1, t1, s1, s1 / IRID_NOISE1_RAW_MAX);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "--measure") == 0)
        return measure();
    test_table();
    test_line();
    test_reference_values();
    test_lattice();
    test_range();
    test_slopes();

    irid_cl cl;
    th_open(&cl);
    test_device(&cl);
    irid_cl_close(&cl);
    return th_finish("test_noise");
}
