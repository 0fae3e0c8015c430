// irid: bench/opcount/opcount.cpp -- floating-point operation counts of the
// shared kernel headers, for "fraction of peak" figures where hardware
// counters are not available.  The headers (kernels/film.h, and
// kernels/bezier_distance.h with kernels/bvh.h) are compiled as C++ with
// `real` replaced by irid_oc_real, a float that counts every operation done
// on it (kernels/compat.h, IRID_HOST_OPCOUNT).  The values are computed in
// float, operation by operation, so the counted run takes the float
// kernels' branches; the tool checks that against the native float build.
//
// What is counted (see README.md):
//   - source-level operations on real values, as the abstract machine
//     executes them: no common-subexpression elimination, no FMA
//     contraction (a contracted mul + add is 2 flops either way);
//   - operations whose operands are all compile-time constants are folded
//     (not counted): literals and values converted from integers are
//     constants, values loaded from buffers and everything computed from
//     them are not;
//   - kinds: add/sub, mul, div, recip (native_recip), sqrt, fma, cmp
//     (comparisons of reals), select (IRID_SEL), minmax (fmin, fmax), sign
//     (negation, fabs, copysign), round (rint, floor) and the library calls
//     exp, sin, cos, hypot, each as one op.
// flops = 2 fma + 1 of every other counted op (the rule the report uses);
// arith_flops counts add/sub, mul, div, recip, sqrt and 2 fma only.
//
// Usage: irid_opcount [PATCHES.bpt]  (default tests/data/patches/teapot.bpt
// under the source directory, given at build time).
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

extern "C" {
#include "bench_common.h"
#include "bezier_native.h"
#include "film/film_eval.h"
#include "geom/patches.h"
#include "film/stack.h"
}

// ------------------------------------------------------------- the tally
enum oc_kind {
    OC_ADD, OC_MUL, OC_DIV, OC_RECIP, OC_SQRT, OC_FMA, OC_CMP, OC_SELECT,
    OC_MINMAX, OC_SIGN, OC_ROUND, OC_EXP, OC_SIN, OC_COS, OC_HYPOT, OC_KINDS
};
static const char *const oc_names[OC_KINDS] = {"add_sub", "mul",    "div",    "recip", "sqrt",
                                               "fma",     "cmp",    "select", "minmax", "sign",
                                               "round",   "exp",    "sin",    "cos",   "hypot"};

struct oc_tally {
    double n[OC_KINDS];
};

// The one piece of process state: the overloaded operators below cannot
// take a context argument, so they count into this tally.
static oc_tally &oc_counts()
{
    static oc_tally t;
    return t;
}

static void oc_reset() { std::memset(&oc_counts(), 0, sizeof(oc_tally)); }

static double oc_flops(const oc_tally &t)
{
    double f = 0;
    for (int k = 0; k < OC_KINDS; k++)
        f += (k == OC_FMA ? 2 : 1) * t.n[k];
    return f;
}

static double oc_arith_flops(const oc_tally &t)
{
    return t.n[OC_ADD] + t.n[OC_MUL] + t.n[OC_DIV] + t.n[OC_RECIP] + t.n[OC_SQRT] + 2 * t.n[OC_FMA];
}

// ------------------------------------------------------ the counting real
struct irid_oc_real {
    float v;
    bool konst; // a compile-time constant (folded, not counted)
    irid_oc_real() = default;
    irid_oc_real(double x) : v((float)x), konst(true) {}
    irid_oc_real(int x) : v((float)x), konst(true) {}
    irid_oc_real(float x) : v(x), konst(false) {} // a value from a buffer or from float code
    explicit operator float() const { return v; }
};
typedef irid_oc_real ocr;

static inline ocr oc_result(int kind, float v, bool konst)
{
    if (!konst)
        oc_counts().n[kind] += 1;
    ocr r;
    r.v = v;
    r.konst = konst;
    return r;
}

static inline ocr operator+(ocr a, ocr b) { return oc_result(OC_ADD, a.v + b.v, a.konst && b.konst); }
static inline ocr operator-(ocr a, ocr b) { return oc_result(OC_ADD, a.v - b.v, a.konst && b.konst); }
static inline ocr operator*(ocr a, ocr b) { return oc_result(OC_MUL, a.v * b.v, a.konst && b.konst); }
static inline ocr operator/(ocr a, ocr b) { return oc_result(OC_DIV, a.v / b.v, a.konst && b.konst); }
static inline ocr operator-(ocr a) { return oc_result(OC_SIGN, -a.v, a.konst); }
static inline ocr &operator+=(ocr &a, ocr b) { return a = a + b; }
static inline ocr &operator-=(ocr &a, ocr b) { return a = a - b; }
static inline ocr &operator*=(ocr &a, ocr b) { return a = a * b; }
static inline ocr &operator/=(ocr &a, ocr b) { return a = a / b; }

static inline bool oc_cmp(bool r, ocr a, ocr b)
{
    if (!(a.konst && b.konst))
        oc_counts().n[OC_CMP] += 1;
    return r;
}
static inline bool operator<(ocr a, ocr b) { return oc_cmp(a.v < b.v, a, b); }
static inline bool operator<=(ocr a, ocr b) { return oc_cmp(a.v <= b.v, a, b); }
static inline bool operator>(ocr a, ocr b) { return oc_cmp(a.v > b.v, a, b); }
static inline bool operator>=(ocr a, ocr b) { return oc_cmp(a.v >= b.v, a, b); }
static inline bool operator==(ocr a, ocr b) { return oc_cmp(a.v == b.v, a, b); }
static inline bool operator!=(ocr a, ocr b) { return oc_cmp(a.v != b.v, a, b); }

// The math functions of kernels/compat.h's list, in float.
static inline ocr sqrt(ocr a) { return oc_result(OC_SQRT, std::sqrt(a.v), a.konst); }
static inline ocr exp(ocr a) { return oc_result(OC_EXP, std::exp(a.v), a.konst); }
static inline ocr sin(ocr a) { return oc_result(OC_SIN, std::sin(a.v), a.konst); }
static inline ocr cos(ocr a) { return oc_result(OC_COS, std::cos(a.v), a.konst); }
static inline ocr fabs(ocr a) { return oc_result(OC_SIGN, std::fabs(a.v), a.konst); }
static inline ocr floor(ocr a) { return oc_result(OC_ROUND, std::floor(a.v), a.konst); }
static inline ocr rint(ocr a) { return oc_result(OC_ROUND, std::rint(a.v), a.konst); }
static inline ocr hypot(ocr a, ocr b) { return oc_result(OC_HYPOT, std::hypot(a.v, b.v), a.konst && b.konst); }
static inline ocr copysign(ocr a, ocr b)
{
    return oc_result(OC_SIGN, std::copysign(a.v, b.v), a.konst && b.konst);
}
static inline ocr fmax(ocr a, ocr b) { return oc_result(OC_MINMAX, std::fmax(a.v, b.v), a.konst && b.konst); }
static inline ocr fmin(ocr a, ocr b) { return oc_result(OC_MINMAX, std::fmin(a.v, b.v), a.konst && b.konst); }
static inline ocr fma(ocr a, ocr b, ocr c)
{
    return oc_result(OC_FMA, std::fma(a.v, b.v, c.v), a.konst && b.konst && c.konst);
}
// OpenCL's select on a lane mask: both operands are evaluated, one blend.
static inline ocr irid_oc_select(bool c, ocr a, ocr b) { return oc_result(OC_SELECT, c ? a.v : b.v, false); }
// native_recip in the kernels.
static inline ocr irid_oc_recip(ocr a) { return oc_result(OC_RECIP, 1.0f / a.v, a.konst); }

#define IRID_HOST_OPCOUNT 1
#include "kernels/bezier_distance.h" // kernels/: bezier.h, bezier_clip.h, bvh.h, patch_layout.h
#include "kernels/film.h"            // kernels/: cplx.h

// ----------------------------------------------------------------- output
static void print_tally(const char *what, const oc_tally &t, double scale)
{
    std::printf("%s:", what);
    for (int k = 0; k < OC_KINDS; k++)
        if (t.n[k] != 0)
            std::printf(" %s=%.6g", oc_names[k], t.n[k] * scale);
    std::printf(" flops=%.6g arith_flops=%.6g\n", oc_flops(t) * scale, oc_arith_flops(t) * scale);
}

static void add_tally(oc_tally &sum, const oc_tally &t)
{
    for (int k = 0; k < OC_KINDS; k++)
        sum.n[k] += t.n[k];
}

static bool same_tally(const oc_tally &a, const oc_tally &b)
{
    return std::memcmp(&a, &b, sizeof a) == 0;
}

// ------------------------------------------------------------- thin film
// The stack's media as film.cl gets them: A = N^2 - n0^2 formed in double
// (host/film_device.c), thickness in nm; non-dispersive stacks only.
struct film_media {
    int nl; // films
    float n0;
    bool absorb;
    std::vector<float> are, aim, d;
};

// film_a of film.cl: with IRID_FILM_ABSORB = 0 the imaginary part is the
// constant 0.
static cplx film_a(const film_media &fm, int m)
{
    return cplx_make(RV(fm.are[m]), fm.absorb ? RV(fm.aim[m]) : RV(0));
}

// The per-point precompute of film.cl's non-dispersive path at one lane
// (boundary b0 + 1 between media b0 and b0 + 1), stored as film.cl stores it.
struct film_pre {
    std::vector<float> rsr, rsi, tsr, tsi, rpr, rpi, tpr, tpi, qdh, qdl, qid;
};

static void film_precompute_boundary(const film_media &fm, ocr q02, ocr n02, int b0, film_pre &p)
{
    cplx aa = film_a(fm, b0), ab = film_a(fm, b0 + 1);
    ocr da = RV(fm.d[b0]);
    cplx qa = irid_film_q(aa, q02), qb = irid_film_q(ab, q02);
    irid_fresnel f = irid_film_fresnel(cplx_make(aa.re + n02, aa.im), qa, cplx_make(ab.re + n02, ab.im), qb);
    p.rsr[b0] = (float)f.rs.re;
    p.rsi[b0] = (float)f.rs.im;
    p.tsr[b0] = (float)f.ts.re;
    p.tsi[b0] = (float)f.ts.im;
    p.rpr[b0] = (float)f.rp.re;
    p.rpi[b0] = (float)f.rp.im;
    p.tpr[b0] = (float)f.tp.re;
    p.tpi[b0] = (float)f.tp.im;
    ocr ph = qa.re * da;
    p.qdh[b0] = (float)ph;
    p.qdl[b0] = (float)fma(qa.re, da, -ph);
    p.qid[b0] = (float)(qa.im * da);
}

// One wavelength of film.cl's group loop (IRID_WIDTH = 1).  The scalar
// tests of film.cl on the stored coefficients (which step to take, whether
// the layer decays) are plain float here: they are per lane group, not per
// lane, and are not counted.
static irid_film_rt film_wavelength(const film_media &fm, const film_pre &p, ocr q0, float lam_nm)
{
    const int nl = fm.nl, sub = nl + 1;
    ocr lam = RV(lam_nm);
    ocr inv_lam = RV(1) / lam;
    irid_film_state st;
    irid_film_begin(&st, film_a(fm, sub), RV(fm.n0), q0, lam);
    for (int b = sub; b >= 1; b--) {
        irid_fresnel f;
        int i = b - 1;
        f.rs = cplx_make(RV(p.rsr[i]), RV(p.rsi[i]));
        f.ts = cplx_make(RV(p.tsr[i]), RV(p.tsi[i]));
        f.rp = cplx_make(RV(p.rpr[i]), RV(p.rpi[i]));
        f.tp = cplx_make(RV(p.tpr[i]), RV(p.tpi[i]));
        cplx e = cplx_real(RV(1));
        if (b <= nl)
            e = irid_film_phase_parts(RV(p.qdh[b]), RV(p.qdl[b]), RV(p.qid[b]), lam, inv_lam, p.qid[b] != 0.0f);
        if (b != sub && p.rsi[i] == 0.0f && p.tsi[i] == 0.0f && p.rpi[i] == 0.0f && p.tpi[i] == 0.0f)
            irid_film_step_real(&st, RV(p.rsr[i]), RV(p.tsr[i]), RV(p.rpr[i]), RV(p.tpr[i]), e);
        else
            irid_film_step(&st, f, e, b == sub);
    }
    return irid_film_finish(&st, fm.absorb ? 0 : 1);
}

static int film_counts(const char *preset, irid_err *err)
{
    irid_stack s;
    if (irid_stack_preset(preset, &s, err) != 0)
        return -1;
    if (irid_stack_disperses(&s)) {
        irid_stack_free(&s);
        return irid_fail(err, "preset %s disperses: only the non-dispersive path is counted", preset);
    }
    film_media fm;
    fm.nl = irid_stack_layers(&s);
    fm.absorb = irid_stack_absorbs(&s, 380, 780) != 0;
    double n0, k0;
    irid_stack_nk(&s, 0, 380, &n0, &k0, err);
    fm.n0 = (float)n0;
    for (int m = 0; m < s.nmedia; m++) {
        double n, k;
        if (irid_stack_nk(&s, m, 380, &n, &k, err) != 0) {
            irid_stack_free(&s);
            return -1;
        }
        fm.are.push_back((float)(n * n - k * k - n0 * n0));
        fm.aim.push_back((float)(2 * n * k));
        fm.d.push_back((float)s.media[m].d_nm);
    }
    const int nb = fm.nl + 1; // boundaries
    film_pre p;
    for (std::vector<float> *v : {&p.rsr, &p.rsi, &p.tsr, &p.tsi, &p.rpr, &p.rpi, &p.tpr, &p.tpi, &p.qdh, &p.qdl,
                                  &p.qid})
        v->assign((size_t)nb + 1, 0.0f);

    const double theta_deg = 30.0, lam_nm = 550.0, pi = 3.14159265358979323846;
    oc_tally t_point, t_bound, t_lambda;
    // The same counts at every angle and wavelength? (no data-dependent
    // branch is expected on this path; checked, not assumed)
    bool same = true;
    double max_err = 0;
    for (int a = 0; a <= 17; a++) {
        double th = (a == 0 ? theta_deg : 5.0 * (a - 1)) * pi / 180.0;
        oc_reset();
        ocr q0 = RV(fm.n0) * RV((float)std::cos(th)); // film.cl: RV(n0 * angle[p].y)
        ocr q02 = q0 * q0;
        ocr n02 = RV(fm.n0) * RV(fm.n0); // film.cl: RV(n0 * n0), once per point
        oc_tally tp = oc_counts();
        oc_reset();
        film_precompute_boundary(fm, q02, n02, 0, p);
        oc_tally tb = oc_counts();
        for (int b0 = 1; b0 < nb; b0++) {
            oc_reset();
            film_precompute_boundary(fm, q02, n02, b0, p);
            same = same && same_tally(oc_counts(), tb);
        }
        for (int w = 0; w < 5; w++) {
            double lam = a == 0 && w == 0 ? lam_nm : 380.0 + 100.0 * w + 7.0 * a;
            oc_reset();
            irid_film_rt rt = film_wavelength(fm, p, q0, (float)lam);
            oc_tally tl = oc_counts();
            if (a == 0 && w == 0) {
                t_point = tp;
                t_bound = tb;
                t_lambda = tl;
            } else {
                same = same && same_tally(tl, t_lambda) && same_tally(tb, t_bound) && same_tally(tp, t_point);
            }
            double ref[4];
            if (irid_film_reference(&s, th, &lam, 1, ref, err) != 0) {
                irid_stack_free(&s);
                return -1;
            }
            const float got[4] = {(float)rt.Rs, (float)rt.Rp, (float)rt.Ts, (float)rt.Tp};
            for (int c = 0; c < 4; c++)
                max_err = std::fmax(max_err, std::fabs(got[c] - ref[c]));
        }
    }
    std::printf("film preset=%s films=%d boundaries=%d dispersive=0 absorbing=%d angle_deg=%g lambda_nm=%g "
                "(one evaluation: both polarisations, R and T; film.cl's non-dispersive path at 1 lane)\n",
                preset, fm.nl, nb, fm.absorb ? 1 : 0, theta_deg, lam_nm);
    std::printf("film same_counts_at_18_angles_x_5_wavelengths=%s max_abs_err_vs_double_reference=%.3g\n",
                same ? "yes" : "NO", max_err);
    print_tally("film precompute_per_boundary", t_bound, 1);
    oc_tally pre = t_point;
    for (int k = 0; k < OC_KINDS; k++)
        pre.n[k] += nb * t_bound.n[k];
    print_tally("film precompute_per_point (q0 + all boundaries at 1 lane)", pre, 1);
    print_tally("film per_wavelength", t_lambda, 1);
    // Shared over the 32 wavelengths of a shading point.  At 16 lanes the
    // precompute runs ceil(boundaries / 16) passes of 16 lanes each.
    const int K = 32, w16_lanes = (nb + 15) / 16 * 16;
    oc_tally e1 = t_lambda, e16 = t_lambda;
    for (int k = 0; k < OC_KINDS; k++) {
        e1.n[k] += pre.n[k] / K;
        e16.n[k] += (t_point.n[k] + w16_lanes * t_bound.n[k]) / K;
    }
    print_tally("film per_evaluation_with_precompute/32 (1 lane)", e1, 1);
    char what[160];
    std::snprintf(what, sizeof what, "film per_evaluation_with_precompute/32 (16 lanes: %d precompute lanes)",
                  w16_lanes);
    print_tally(what, e16, 1);
    irid_stack_free(&s);
    return 0;
}

// --------------------------------------------------------------- distance
static int distance_counts(const char *path, int npoints, irid_err *err)
{
    irid_patch_model m;
    if (irid_patches_load(path, &m, err) != 0)
        return -1;
    irid_patches_round_to_float(&m); // as both benchmarks do
    int status = -1;
    irid_patch_buffers pb;
    irid_bvh_data bvh;
    int have_pb = 0, have_bvh = 0;
    std::vector<float> pts(3 * (size_t)npoints), nf(IRID_DIST_OUT_FLOATS * (size_t)npoints);
    std::vector<int> ni(IRID_DIST_OUT_INTS * (size_t)npoints);
    if (!irid_patches_all_bicubic(&m)) {
        irid_fail(err, "%s: the count is of the bicubic path; not every patch is bicubic", path);
        goto done;
    }
    irid_bench_distance_points(&m, 1, npoints, pts.data());
    if (irid_patches_to_buffers(&m, &pb, err) != 0)
        goto done;
    have_pb = 1;
    if (irid_bvh_build(pb.pbox, pb.count, 0.0, &bvh, err) != 0)
        goto done;
    have_bvh = 1;
    // The native float build of the same header, for the check below.
    if (irid_bz_native_distance(&pb, &bvh, pts.data(), npoints, nf.data(), ni.data(), err) != 0)
        goto done;
    {
        irid_patchset s = irid_patchset_make(pb.ctrl, pb.table, pb.pbox, pb.count);
        irid_bvh b = irid_bvh_make(bvh.box, bvh.link, bvh.prim, bvh.nodes);
        oc_tally sum;
        std::memset(&sum, 0, sizeof sum);
        double fmin_q = 1e300, fmax_q = 0;
        int same = 0;
        double max_dd = 0;
        for (int g = 0; g < npoints; g++) {
            oc_reset();
            irid_v3 q = irid_v3_make(RV(pts[3 * g]), RV(pts[3 * g + 1]), RV(pts[3 * g + 2]));
            irid_bz_dist r = irid_bz_distance(&s, &b, q);
            const oc_tally &t = oc_counts();
            add_tally(sum, t);
            fmin_q = std::fmin(fmin_q, oc_flops(t));
            fmax_q = std::fmax(fmax_q, oc_flops(t));
            const float *f = &nf[IRID_DIST_OUT_FLOATS * (size_t)g];
            same += r.patch == ni[IRID_DIST_OUT_INTS * (size_t)g] && (float)r.dist == f[0] && (float)r.u == f[1] &&
                    (float)r.v == f[2];
            max_dd = std::fmax(max_dd, std::fabs((double)(float)r.dist - (double)f[0]));
        }
        std::printf("distance model=%s patches=%d points=%d (irid bench distance's set, seed 1) method=clip-bicubic-bvh "
                    "tol_uv=%g newton=%d\n",
                    path, m.count, npoints, (double)IRID_BZ_TOL_UV, IRID_BZ_NEWTON);
        std::printf("distance identical_to_native_float_build=%d/%d max_abs_dist_diff=%.3g\n", same, npoints, max_dd);
        print_tally("distance mean_per_query", sum, 1.0 / npoints);
        std::printf("distance flops_per_query_min=%.0f max=%.0f\n", fmin_q, fmax_q);
    }
    status = 0;
done:
    if (have_bvh)
        irid_bvh_free(&bvh);
    if (have_pb)
        irid_patch_buffers_free(&pb);
    irid_patches_free(&m);
    return status;
}

int main(int argc, char **argv)
{
    const char *patches = argc > 1 ? argv[1] : IRID_OPCOUNT_TEAPOT;
    if (argc > 2 || (argc == 2 && argv[1][0] == '-')) {
        std::fprintf(stderr, "usage: irid_opcount [PATCHES]  (bicubic patches; default %s)\n", IRID_OPCOUNT_TEAPOT);
        return 2;
    }
    std::printf("opcount: operations on real in the shared headers, counted in float; flops = 2 x fma + 1 x every "
                "other counted op; arith_flops = add_sub + mul + div + recip + sqrt + 2 x fma; ops on compile-time "
                "constants folded, nothing else (see bench/opcount/README.md)\n");
    irid_err err;
    if (film_counts("nacre", &err) != 0 || distance_counts(patches, 1000, &err) != 0) {
        std::fprintf(stderr, "irid_opcount: %s\n", err.msg);
        return 1;
    }
    return 0;
}
