/* irid: bench_stability_film.c -- the thin-film rows of `irid-bench
 * stability`: the hard cases of tests/test_film_physics.c (and the two known
 * limits of docs/physics.md), each run through the float OpenCL kernel
 * (irid_film_device_*) and the host double reference (irid_film_reference),
 * with the analytic value where one exists (R = 1 under total internal
 * reflection; the Fresnel and Airy formulas of tests/ref/film_cases.c, in
 * C99 complex in the cos-theta form, independently of kernels/film.h's N^2
 * form).  The grids and both evaluations are film_cases.c's too.
 *
 * Angles are taken with cos(theta0) exact in float and wavelengths on exact
 * float values, so that both paths see the same input and float vs double
 * measures the arithmetic.  Every row also checks the tests' range bound:
 * every float value within 1e-6 of [0, 1] (1e-4 for the known limits). */
#include <complex.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_stability.h"
#include "film/film_eval.h"
#include "ref/film_cases.h"
#include "ref/rng.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define MAXA REF_FILM_MAXA
#define KERNEL "thin film"

static const char *const comp_name[6] = {"Rs", "Rp", "Ts", "Tp", "Rs+Ts", "Rp+Tp"};

/* ------------------------------------------------------------- the grid */

typedef ref_film_grid fgrid; /* with the report text filled in by grid_set */

static void grid_set(fgrid *g, int np, const double *deg, double l0, double l1, double step)
{
    ref_film_grid_angles(g, np, deg);
    ref_film_grid_lambda_step(g, l0, l1, step);
    char a[96] = "";
    if (np == 1)
        snprintf(a, sizeof a, "%.10g deg", deg[0]);
    else
        for (int p = 0; p < np; p++)
            stab_cat(a, sizeof a, "%s%.10g%s", p ? "/" : "", deg[p], p == np - 1 ? " deg" : "");
    if (g->nl == 1)
        snprintf(g->text, sizeof g->text, "%s, %.10g nm", a, l0);
    else
        snprintf(g->text, sizeof g->text, "%s, %.10g-%.10g nm step %.10g", a, l0, g->lam[g->nl - 1],
                 step);
}

#define AT(a, g, p, i, c) ((a)[((size_t)(p) * (g)->nl + (size_t)(i)) * 4 + (size_t)(c)])

static double *res_alloc(const fgrid *g)
{
    return calloc((size_t)g->np * (size_t)g->nl * 4, sizeof(double));
}

/* The float kernel and the double reference on grid g: res[(p nl + i) 4 + c]. */
static int film_eval(const stab_ctx *ctx, const irid_stack *s, const irid_film_options *o,
                     const fgrid *g, double *dev, double *ref, irid_err *err)
{
    double lmin = g->lam[0], lmax = g->lam[g->nl - 1];
    if (irid_stack_validate(s, lmin, lmax, err) != 0)
        return -1;
    if (ref && ref_film_eval_reference(s, g, ref, err) != 0)
        return -1;
    return dev ? ref_film_eval_device(ctx->cl, s, o, g, dev, err) : 0;
}

static irid_film_options opts_default(void)
{
    irid_film_options o;
    irid_film_options_default(&o);
    return o;
}

/* One program for every layer count, as the tests use for small stacks. */
static irid_film_options opts_runtime(void)
{
    irid_film_options o = opts_default();
    o.runtime_layers = 1;
    return o;
}

/* --------------------------------------------------- worst of many values */

/* The worst sample of one comparison, as a fraction of its bound. */
typedef struct check {
    const char *what; /* for the notes (secondary checks) */
    long count, nonfinite;
    double ratio, err, tol, ref, val, deg, lam;
    int comp;
    const char *where;    /* which stack */
    const char *alt_name; /* an analytic value beside the reference, or NULL */
    double alt;           /* its value at the worst sample */
} check;

static void check_init(check *c, const char *what)
{
    memset(c, 0, sizeof *c);
    c->what = what;
    c->ratio = -1;
    c->err = NAN;
    c->comp = -1;
}

static void check_add_alt(check *c, double ref, double val, double tol, double alt, double deg,
                          double lam, int comp, const char *where)
{
    c->count++;
    double e = fabs(val - ref);
    if (!isfinite(val) || !isfinite(ref))
        c->nonfinite++;
    double ratio = isfinite(e) ? e / tol : INFINITY;
    if (ratio > c->ratio) {
        c->ratio = ratio;
        c->err = isfinite(e) ? e : INFINITY;
        c->tol = tol;
        c->ref = ref;
        c->val = val;
        c->deg = deg;
        c->lam = lam;
        c->comp = comp;
        c->where = where;
        c->alt = alt;
    }
}

static void check_add(check *c, double ref, double val, double tol, double deg, double lam, int comp,
                      const char *where)
{
    check_add_alt(c, ref, val, tol, NAN, deg, lam, comp, where);
}

static int check_ok(const check *c) { return c->count > 0 && c->nonfinite == 0 && c->ratio <= 1; }

/* Every float value of a case: non-finite ones, and how far outside [0, 1]. */
typedef struct scan {
    long values, nonfinite;
    double outside;
} scan;

static void scan_add(scan *s, const double *dev, const fgrid *g)
{
    size_t n = (size_t)g->np * (size_t)g->nl * 4;
    for (size_t j = 0; j < n; j++) {
        s->values++;
        if (!isfinite(dev[j])) {
            s->nonfinite++;
            s->outside = INFINITY;
        } else {
            s->outside = fmax(s->outside, fmax(-dev[j], dev[j] - 1.0));
        }
    }
}

/* Fill row r from the main comparison, secondary checks and the scan.
 * ref_what says what the reference is ("double", "double = Airy"...). */
static void finish_row(const stab_ctx *ctx, stab_row *r, const check *m, const char *ref_what,
                       const check *sec, int nsec, const scan *sc, double range_tol)
{
    r->err = m->err;
    r->tol = m->tol;
    r->count = m->count;
    r->nonfinite = sc->nonfinite > m->nonfinite ? sc->nonfinite : m->nonfinite;
    if (m->count > 0) {
        stab_cat(r->input, sizeof r->input, "; worst of %ld: ", m->count);
        if (m->where)
            stab_cat(r->input, sizeof r->input, "%s, ", m->where);
        stab_cat(r->input, sizeof r->input, "%.10g deg, %.10g nm, %s", m->deg, m->lam,
                 m->comp >= 0 ? comp_name[m->comp] : "-");
    }
    if (m->alt_name)
        snprintf(r->ref, sizeof r->ref, "%.9g (%s; %s %.9g)", m->ref, ref_what, m->alt_name,
                 m->alt);
    else
        snprintf(r->ref, sizeof r->ref, "%.9g (%s)", m->ref, ref_what);
    snprintf(r->val, sizeof r->val, "%.9g", m->val);
    for (int k = 0; k < nsec; k++) {
        int ok = check_ok(&sec[k]);
        stab_cat(r->note, sizeof r->note, "%s%s: %.2e (bound %.2g)%s", r->note[0] ? "; " : "",
                 sec[k].what, sec[k].err, sec[k].tol, ok ? "" : " FAILS");
        if (!ok)
            r->fail = 1;
    }
    if (!(sc->outside <= range_tol)) {
        stab_cat(r->note, sizeof r->note, "%sfloat outside [0, 1] by %.2e (bound %.0e) FAILS",
                 r->note[0] ? "; " : "", sc->outside, range_tol);
        r->fail = 1;
    } else if (sc->outside > 0) {
        stab_cat(r->note, sizeof r->note, "%sfloat outside [0, 1] by %.1e (bound %.0e)",
                 r->note[0] ? "; " : "", sc->outside, range_tol);
    }
    stab_emit(ctx->table, r);
}

/* A case that could not run: a failing row with the message. */
static void broken_row(const stab_ctx *ctx, stab_row *r, const char *msg)
{
    stab_row_broken(r, msg);
    stab_emit(ctx->table, r);
}

/* ----------------------------------------------------- analytic formulas */

/* The closed form of a bare interface, ambient n0 (lossless) onto medium
 * `medium` of stack s, at every point of g: an[(p nl + i) 4 + c]. */
static int an_bare(const irid_stack *s, int medium, double n0, const fgrid *g, double *an,
                   irid_err *err)
{
    for (int i = 0; i < g->nl; i++) {
        double n, k;
        if (irid_stack_nk(s, medium, g->lam[i], &n, &k, err) != 0)
            return -1;
        for (int p = 0; p < g->np; p++)
            ref_film_airy(n0, 0, 0, 0, n + I * k, g->theta[p], g->lam[i], &AT(an, g, p, i, 0));
    }
    return 0;
}

/* ------------------------------------------------------------- stacks */

/* Media 0..nmedia-1 of constant (n, k), films' thickness d (nm). */
typedef struct arr {
    int nmedia;
    double *n, *k, *d;
} arr;

static int arr_alloc(arr *a, int nmedia)
{
    a->nmedia = nmedia;
    a->n = calloc((size_t)nmedia, sizeof(double));
    a->k = calloc((size_t)nmedia, sizeof(double));
    a->d = calloc((size_t)nmedia, sizeof(double));
    return a->n && a->k && a->d ? 0 : -1;
}

static void arr_free(arr *a)
{
    free(a->n), free(a->k), free(a->d);
    memset(a, 0, sizeof *a);
}

/* "1.5 / 1 (100 nm) / 1.5": the stack as text, for the input column. */
static void arr_text(const arr *a, char *out, size_t cap)
{
    out[0] = '\0';
    for (int m = 0; m < a->nmedia; m++) {
        stab_cat(out, cap, "%s%.10g", m ? " / " : "", a->n[m]);
        if (a->k[m] > 0)
            stab_cat(out, cap, "+%.3gi", a->k[m]);
        if (m > 0 && m < a->nmedia - 1)
            stab_cat(out, cap, " (%.10g nm)", a->d[m]);
    }
}

/* splitmix64 (tests/ref/rng.h): deterministic random stacks. */
static double rnd_unit(uint64_t *s) { return ref_splitmix_unit(s); }
static double rnd_range(uint64_t *s, double a, double b) { return a + (b - a) * rnd_unit(s); }

/* -------------------------------------------------------------- the cases */

/* Total internal reflection: glass 1.5 onto air, bare and under lossless
 * films (one with an evanescent barrier), 45-89.99 degrees. */
static void case_tir(const stab_ctx *ctx)
{
    static const double angles[] = {45, 50, 60, 75, 89, 89.99};
    fgrid g;
    grid_set(&g, 6, angles, 380, 780, ctx->quick ? 50 : 25);
    enum { NS = 3 };
    static const double fn[NS][3] = {{0}, {2.1, 1.25, 1.8}, {1.05, 1.9, 0}};
    static const double fd[NS][3] = {{0}, {73.5625, 211.25, 150}, {120, 240.5, 0}};
    static const int nf[NS] = {0, 3, 2};
    static const char *const label[NS] = {"bare", "3 films", "barrier + film"};
    check rf[2], rd[2], tf, td;
    scan sc[2] = {{0}, {0}}, sct = {0};
    char text[2][512] = {"", ""};
    check_init(&rf[0], "R"), check_init(&rf[1], "R");
    check_init(&rd[0], "double abs(R-1)"), check_init(&rd[1], "double abs(R-1)");
    check_init(&tf, "T"), check_init(&td, "double abs(T)");
    rf[0].alt_name = rf[1].alt_name = tf.alt_name = "double";
    irid_film_options o = opts_runtime();
    for (int id = 0; id < NS; id++) {
        arr a;
        irid_stack s;
        irid_err err;
        int w = id > 0;
        if (arr_alloc(&a, nf[id] + 2) != 0) {
            arr_free(&a);
            continue;
        }
        a.n[0] = 1.5;
        for (int m = 1; m <= nf[id]; m++)
            a.n[m] = fn[id][m - 1], a.d[m] = fd[id][m - 1];
        a.n[nf[id] + 1] = 1.0;
        char t[256];
        arr_text(&a, t, sizeof t);
        stab_cat(text[w], sizeof text[w], "%s%s", text[w][0] ? "; " : "", t);
        double *dev = res_alloc(&g), *ref = res_alloc(&g);
        int ok = dev && ref && irid_stack_from_arrays(a.nmedia, a.n, a.k, a.d, &s, &err) == 0;
        if (ok) {
            ok = film_eval(ctx, &s, &o, &g, dev, ref, &err) == 0;
            irid_stack_free(&s);
        }
        if (!ok) {
            stab_row r;
            stab_row_init(&r, KERNEL, "TIR");
            snprintf(r.input, sizeof r.input, "%s", t);
            broken_row(ctx, &r, err.msg);
        } else {
            scan_add(&sc[w], dev, &g);
            scan_add(&sct, dev, &g);
            for (int p = 0; p < g.np; p++)
                for (int i = 0; i < g.nl; i++)
                    for (int c = 0; c < 2; c++) {
                        check_add_alt(&rf[w], 1.0, AT(dev, &g, p, i, c), 1e-5,
                                      AT(ref, &g, p, i, c), g.deg[p], g.lam[i], c, label[id]);
                        check_add(&rd[w], 1.0, AT(ref, &g, p, i, c), 1e-12, g.deg[p], g.lam[i], c,
                                  label[id]);
                        check_add_alt(&tf, 0.0, AT(dev, &g, p, i, c + 2), 1e-30,
                                      AT(ref, &g, p, i, c + 2), g.deg[p], g.lam[i], c + 2,
                                      label[id]);
                        check_add(&td, 0.0, AT(ref, &g, p, i, c + 2), 1e-30, g.deg[p], g.lam[i],
                                  c + 2, label[id]);
                    }
        }
        free(dev), free(ref);
        arr_free(&a);
    }
    static const char *const rname[2] = {"TIR, bare interface: R", "TIR under lossless films: R"};
    for (int w = 0; w < 2; w++) {
        stab_row r;
        stab_row_init(&r, KERNEL, rname[w]);
        snprintf(r.input, sizeof r.input, "%s; %s", text[w], g.text);
        if (rf[w].count)
            finish_row(ctx, &r, &rf[w], "R = 1, analytic (TIR)", &rd[w], 1, &sc[w], 1e-6);
    }
    stab_row r;
    stab_row_init(&r, KERNEL, "TIR: T");
    snprintf(r.input, sizeof r.input, "the 3 TIR stacks above; %s", g.text);
    if (tf.count)
        finish_row(ctx, &r, &tf, "T = 0, analytic (TIR)", &td, 1, &sct, 1e-6);
}

/* Frustrated TIR: glass / air gap / glass at 60 degrees, against Airy. */
static void case_ftir(const stab_ctx *ctx)
{
    static const double gaps[] = {50, 100, 200, 300};
    static const double angle[] = {60};
    fgrid g;
    grid_set(&g, 1, angle, 380, 780, ctx->quick ? 20 : 10);
    check fvd, an, cons, mono;
    check_init(&fvd, "float vs double");
    fvd.alt_name = "Airy formula";
    check_init(&an, "double vs Airy");
    check_init(&cons, "float abs(R+T-1)");
    check_init(&mono, "float T rising with the gap");
    scan sc = {0};
    irid_film_options o = opts_runtime();
    double *prev = res_alloc(&g);
    stab_row r;
    stab_row_init(&r, KERNEL, "frustrated TIR");
    snprintf(r.input, sizeof r.input, "1.5 / 1 (gap 50, 100, 200, 300 nm) / 1.5; %s", g.text);
    for (int id = 0; id < 4; id++) {
        double n[3] = {1.5, 1.0, 1.5}, k[3] = {0, 0, 0}, d[3] = {0, gaps[id], 0};
        irid_stack s;
        irid_err err;
        double *dev = res_alloc(&g), *ref = res_alloc(&g);
        int ok = dev && ref && prev && irid_stack_from_arrays(3, n, k, d, &s, &err) == 0;
        if (ok) {
            ok = film_eval(ctx, &s, &o, &g, dev, ref, &err) == 0;
            irid_stack_free(&s);
        }
        if (!ok) {
            free(dev), free(ref), free(prev);
            broken_row(ctx, &r, err.msg);
            return;
        }
        scan_add(&sc, dev, &g);
        static const char *const gap_name[4] = {"gap 50 nm", "gap 100 nm", "gap 200 nm",
                                                "gap 300 nm"};
        for (int i = 0; i < g.nl; i++) {
            double a[4];
            ref_film_airy(1.5, 1, 1.0, gaps[id], 1.5, g.theta[0], g.lam[i], a);
            for (int c = 0; c < 4; c++) {
                check_add_alt(&fvd, AT(ref, &g, 0, i, c), AT(dev, &g, 0, i, c), 2e-5, a[c],
                              g.deg[0], g.lam[i], c, gap_name[id]);
                check_add(&an, a[c], AT(ref, &g, 0, i, c), 1e-12, g.deg[0], g.lam[i], c,
                          gap_name[id]);
            }
            for (int c = 0; c < 2; c++)
                check_add(&cons, 1.0, AT(dev, &g, 0, i, c) + AT(dev, &g, 0, i, c + 2), 1e-5,
                          g.deg[0], g.lam[i], c + 4, gap_name[id]);
            for (int c = 2; id > 0 && c < 4; c++) /* T falls as the gap widens */
                check_add(&mono, 0.0, fmax(0.0, AT(dev, &g, 0, i, c) - AT(prev, &g, 0, i, c)),
                          2e-5, g.deg[0], g.lam[i], c, gap_name[id]);
        }
        memcpy(prev, dev, sizeof(double) * 4 * (size_t)g.nl);
        free(dev), free(ref);
    }
    free(prev);
    check sec[3] = {an, cons, mono};
    finish_row(ctx, &r, &fvd, "double", sec, 3, &sc, 1e-6);
}

/* Evaluate a list of stacks against the double reference: float vs double
 * within tol over all components.  Stacks from JSON or presets. */
typedef struct named_stack {
    const char *label;
    const char *preset; /* or NULL */
    const char *json;   /* or NULL */
    const irid_stack *stack; /* or NULL */
} named_stack;

static int load_named(const named_stack *ns, irid_stack *s, int *owned, irid_err *err)
{
    *owned = 1;
    if (ns->stack) {
        *owned = 0;
        *s = *ns->stack;
        return 0;
    }
    if (ns->preset)
        return irid_stack_preset(ns->preset, s, err);
    return irid_stack_parse(ns->json, ns->label, s, err);
}

static void versus_double(const stab_ctx *ctx, const char *name, const char *input,
                          const named_stack *list, int count, const fgrid *g,
                          const irid_film_options *o, double tol, double range_tol,
                          const char *tol_text)
{
    stab_row r;
    stab_row_init(&r, KERNEL, name);
    snprintf(r.input, sizeof r.input, "%s; %s", input, g->text);
    check fvd;
    check_init(&fvd, "float vs double");
    scan sc = {0};
    for (int id = 0; id < count; id++) {
        irid_stack s;
        irid_err err;
        int owned = 0;
        double *dev = res_alloc(g), *ref = res_alloc(g);
        int ok = dev && ref && load_named(&list[id], &s, &owned, &err) == 0;
        if (ok) {
            ok = film_eval(ctx, &s, o, g, dev, ref, &err) == 0;
            if (owned)
                irid_stack_free(&s);
        }
        if (!ok) {
            free(dev), free(ref);
            broken_row(ctx, &r, err.msg);
            return;
        }
        scan_add(&sc, dev, g);
        for (int p = 0; p < g->np; p++)
            for (int i = 0; i < g->nl; i++)
                for (int c = 0; c < 4; c++)
                    check_add(&fvd, AT(ref, g, p, i, c), AT(dev, g, p, i, c), tol, g->deg[p],
                              g->lam[i], c, list[id].label);
        free(dev), free(ref);
    }
    if (tol_text)
        snprintf(r.tol_text, sizeof r.tol_text, "%s", tol_text);
    finish_row(ctx, &r, &fvd, "double", NULL, 0, &sc, range_tol);
}

/* Bare interfaces against the closed form: float within ftol, double within
 * dtol.  The substrate is medium 1; the ambient index is n0[id]. */
static void versus_closed_form(const stab_ctx *ctx, const char *name, const char *input,
                               const named_stack *list, const double *n0, int count,
                               const fgrid *g, double ftol, double dtol)
{
    stab_row r;
    stab_row_init(&r, KERNEL, name);
    snprintf(r.input, sizeof r.input, "%s; %s", input, g->text);
    check ff, dd;
    check_init(&ff, "float vs closed form");
    ff.alt_name = "double";
    check_init(&dd, "double vs closed form");
    scan sc = {0};
    irid_film_options o = opts_runtime();
    for (int id = 0; id < count; id++) {
        irid_stack s;
        irid_err err;
        int owned = 0;
        double *dev = res_alloc(g), *ref = res_alloc(g), *an = res_alloc(g);
        int ok = dev && ref && an && load_named(&list[id], &s, &owned, &err) == 0;
        if (ok) {
            ok = film_eval(ctx, &s, &o, g, dev, ref, &err) == 0 &&
                 an_bare(&s, s.nmedia - 1, n0[id], g, an, &err) == 0;
            if (owned)
                irid_stack_free(&s);
        }
        if (!ok) {
            free(dev), free(ref), free(an);
            broken_row(ctx, &r, err.msg);
            return;
        }
        scan_add(&sc, dev, g);
        for (int p = 0; p < g->np; p++)
            for (int i = 0; i < g->nl; i++)
                for (int c = 0; c < 4; c++) {
                    check_add_alt(&ff, AT(an, g, p, i, c), AT(dev, g, p, i, c), ftol,
                                  AT(ref, g, p, i, c), g->deg[p], g->lam[i], c, list[id].label);
                    check_add(&dd, AT(an, g, p, i, c), AT(ref, g, p, i, c), dtol, g->deg[p],
                              g->lam[i], c, list[id].label);
                }
        free(dev), free(ref), free(an);
    }
    finish_row(ctx, &r, &ff, "Fresnel closed form", &dd, 1, &sc, 1e-6);
}

static void case_grazing(const stab_ctx *ctx)
{
    static const double angle[] = {89.99};
    fgrid g;
    grid_set(&g, 1, angle, 380, 780, ctx->quick ? 40 : 20);
    static const named_stack bare[] = {
        {"air/glass", NULL, "{\"ambient\": {\"n\": 1.0}, \"substrate\": {\"n\": 1.5}}", NULL},
        {"air/metal", NULL, "{\"ambient\": {\"n\": 1.0}, \"substrate\": {\"n\": 0.2, \"k\": 3.5}}",
         NULL},
        {"glass/air", NULL, "{\"ambient\": {\"n\": 1.5}, \"substrate\": {\"n\": 1.0}}", NULL}};
    static const double n0[] = {1.0, 1.0, 1.5};
    versus_closed_form(ctx, "grazing incidence, bare interfaces",
                       "air / 1.5; air / 0.2+3.5i; 1.5 / air (TIR)", bare, n0, 3, &g, 1e-6, 1e-12);
    static const named_stack presets[] = {{"nacre", "nacre", NULL, NULL},
                                          {"buprestid", "buprestid", NULL, NULL}};
    irid_film_options o = opts_default();
    versus_double(ctx, "grazing incidence, presets", "preset nacre (28 films); preset buprestid "
                  "(24 films, dispersive, absorbing)", presets, 2, &g, &o, 2e-5, 1e-6, NULL);
}

/* The conditioning of a constant-material stack as float sees it: the most
 * the double reference moves when every input (n, k, d of every medium,
 * each wavelength, cos theta0) is scaled by 1 + u 2^-24, |u| <= 1, over
 * `tries` draws (tests/test_film_physics.c holds float vs double to
 * tol + 2 spread on stacks of many films). */
static int ref_spread(const arr *a, const fgrid *g, const double *ref, int tries, uint64_t seed,
                      double *spread, irid_err *err)
{
    arr b;
    size_t n = (size_t)g->np * (size_t)g->nl * 4;
    if (arr_alloc(&b, a->nmedia) != 0) {
        arr_free(&b);
        return irid_fail(err, "out of memory");
    }
    memset(spread, 0, sizeof(double) * n);
    int rc = 0;
    for (int t = 0; rc == 0 && t < tries; t++) {
        for (int m = 0; m < a->nmedia; m++) {
            b.n[m] = a->n[m] * (1 + ldexp(rnd_range(&seed, -1, 1), -24));
            b.k[m] = a->k[m] * (1 + ldexp(rnd_range(&seed, -1, 1), -24));
            b.d[m] = a->d[m] * (1 + ldexp(rnd_range(&seed, -1, 1), -24));
        }
        irid_stack s;
        if (irid_stack_from_arrays(b.nmedia, b.n, b.k, b.d, &s, err) != 0) {
            rc = -1;
            break;
        }
        for (int p = 0; rc == 0 && p < g->np; p++) {
            double th = acos(fmin(1.0, cos(g->theta[p]) * (1 + ldexp(rnd_range(&seed, -1, 1), -24))));
            for (int i = 0; rc == 0 && i < g->nl; i++) {
                double l = g->lam[i] * (1 + ldexp(rnd_range(&seed, -1, 1), -24)), out[4];
                rc = irid_film_reference(&s, th, &l, 1, out, err);
                for (int c = 0; rc == 0 && c < 4; c++) {
                    size_t j = ((size_t)p * g->nl + i) * 4 + c;
                    spread[j] = fmax(spread[j], fabs(out[c] - ref[j]));
                }
            }
        }
        irid_stack_free(&s);
    }
    arr_free(&b);
    return rc;
}

/* 1000 films: lossless, weakly and strongly absorbing, n 1.3-1.8, d 20-200
 * nm (48 distinct materials), on glass 1.52. */
static void case_thousand(const stab_ctx *ctx)
{
    static const double angles[] = {0, 30, 60, 85};
    fgrid g;
    grid_set(&g, 4, angles, 380, 780, ctx->quick ? 50 : 25);
    static const double kmax[] = {0.0, 0.02, 3.0};
    static const char *const what[] = {"1000 films, lossless", "1000 films, weakly absorbing",
                                       "1000 films, strongly absorbing"};
    static const char *const ktext[] = {"k = 0", "k 0-0.02 on half the materials",
                                        "k 0-3 on half the materials"};
    enum { NF = 1000, PALETTE = 48 };
    irid_film_options o = opts_default();
    for (int id = 0; id < 3; id++) {
        stab_row r;
        stab_row_init(&r, KERNEL, what[id]);
        snprintf(r.input, sizeof r.input,
                 "air / 1000 films (n 1.3-1.8, %s, d 20-200 nm on a 1/16 nm grid, %d distinct "
                 "materials, splitmix64 seed %d) / 1.52; %s",
                 ktext[id], PALETTE, 1000 + id, g.text);
        arr a;
        irid_stack s;
        irid_err err;
        uint64_t seed = 1000u + (uint64_t)id;
        double *dev = res_alloc(&g), *ref = res_alloc(&g), *spread = res_alloc(&g);
        int ok = arr_alloc(&a, NF + 2) == 0 && dev && ref && spread;
        if (!ok)
            snprintf(err.msg, sizeof err.msg, "out of memory");
        if (ok) {
            a.n[0] = 1.0;
            for (int m = 1; m <= NF; m++) {
                if (m <= PALETTE) {
                    a.n[m] = (float)rnd_range(&seed, 1.3, 1.8);
                    a.k[m] = kmax[id] > 0 && rnd_unit(&seed) < 0.5
                                 ? (float)rnd_range(&seed, 0, kmax[id])
                                 : 0.0;
                } else {
                    int j = 1 + (int)(rnd_unit(&seed) * PALETTE);
                    j = j > PALETTE ? PALETTE : j;
                    a.n[m] = a.n[j], a.k[m] = a.k[j];
                }
                a.d[m] = floor(rnd_range(&seed, 20, 200) * 16.0) / 16.0;
            }
            a.n[NF + 1] = 1.52;
            ok = irid_stack_from_arrays(a.nmedia, a.n, a.k, a.d, &s, &err) == 0;
        }
        if (ok) {
            ok = film_eval(ctx, &s, &o, &g, dev, ref, &err) == 0 &&
                 ref_spread(&a, &g, ref, 4, 1001u + (uint64_t)id, spread, &err) == 0;
            irid_stack_free(&s);
        }
        if (!ok) {
            broken_row(ctx, &r, err.msg);
        } else {
            check fvd;
            check_init(&fvd, "float vs double");
            scan sc = {0};
            scan_add(&sc, dev, &g);
            double worst_spread = 0;
            for (int p = 0; p < g.np; p++)
                for (int i = 0; i < g.nl; i++)
                    for (int c = 0; c < 4; c++) {
                        double sp = AT(spread, &g, p, i, c);
                        worst_spread = fmax(worst_spread, sp);
                        check_add(&fvd, AT(ref, &g, p, i, c), AT(dev, &g, p, i, c), 2e-5 + 2 * sp,
                                  g.deg[p], g.lam[i], c, NULL);
                    }
            snprintf(r.tol_text, sizeof r.tol_text, "2e-5 + 2 spread");
            snprintf(r.note, sizeof r.note,
                     "spread: how far the double result moves under 2^-24 input perturbations "
                     "(4 draws), largest %.1e",
                     worst_spread);
            finish_row(ctx, &r, &fvd, "double", NULL, 0, &sc, 1e-6);
        }
        free(dev), free(ref), free(spread);
        arr_free(&a);
    }
}

/* A 100 um melanin film on keratin: T underflows to 0 (to 1e-30) at 380-700
 * nm, R equals the bare air/melanin interface. */
static void case_melanin(const stab_ctx *ctx)
{
    static const double angles[] = {0, 45, 80};
    fgrid g;
    grid_set(&g, 3, angles, 380, 780, ctx->quick ? 20 : 10);
    static const char *json = "{\"ambient\": {\"n\": 1.0}, \"layers\": [{\"material\": "
                              "\"melanin\", \"thickness_nm\": 100000}], \"substrate\": "
                              "{\"material\": \"keratin\"}}";
    const char *input = "air / melanin (100 um; n = 1.648 + 2.37e4/l^2, k = 0.56 exp(-l/270)) / "
                        "keratin";
    static const char *const names[3] = {"opaque melanin layer: R", "opaque melanin layer: T, "
                                         "380-700 nm", "opaque melanin layer: T, 710-780 nm"};
    irid_stack s;
    irid_err err;
    irid_film_options o = opts_runtime();
    double *dev = res_alloc(&g), *ref = res_alloc(&g), *an = res_alloc(&g);
    int ok = dev && ref && an && irid_stack_parse(json, "melanin 100 um", &s, &err) == 0;
    if (ok) {
        ok = film_eval(ctx, &s, &o, &g, dev, ref, &err) == 0 &&
             an_bare(&s, 1, 1.0, &g, an, &err) == 0;
        irid_stack_free(&s);
    }
    if (!ok) {
        for (int k = 0; k < 3; k++) {
            stab_row r;
            stab_row_init(&r, KERNEL, names[k]);
            snprintf(r.input, sizeof r.input, "%s; %s", input, g.text);
            broken_row(ctx, &r, err.msg);
        }
        free(dev), free(ref), free(an);
        return;
    }
    check rf, rd, tf, td, tl, tla;
    check_init(&rf, "R"), check_init(&rd, "double vs bare interface");
    check_init(&tf, "T"), check_init(&td, "double abs(T)");
    check_init(&tl, "float vs double"), check_init(&tla, "float abs(T)");
    rf.alt_name = tf.alt_name = "double";
    for (int p = 0; p < g.np; p++)
        for (int i = 0; i < g.nl; i++) {
            for (int c = 0; c < 2; c++) {
                check_add_alt(&rf, AT(an, &g, p, i, c), AT(dev, &g, p, i, c), 1e-6,
                              AT(ref, &g, p, i, c), g.deg[p], g.lam[i], c, NULL);
                check_add(&rd, AT(an, &g, p, i, c), AT(ref, &g, p, i, c), 1e-6, g.deg[p], g.lam[i],
                          c, NULL);
            }
            for (int c = 2; c < 4; c++) {
                double tfv = AT(dev, &g, p, i, c), tdv = AT(ref, &g, p, i, c);
                if (g.lam[i] <= 700) {
                    check_add_alt(&tf, 0.0, tfv, 1e-30, tdv, g.deg[p], g.lam[i], c, NULL);
                    check_add(&td, 0.0, tdv, 1e-30, g.deg[p], g.lam[i], c, NULL);
                } else {
                    check_add(&tl, tdv, tfv, 1e-30 + 1e-3 * fabs(tdv), g.deg[p], g.lam[i], c,
                              NULL);
                    check_add(&tla, 0.0, tfv, 1e-20, g.deg[p], g.lam[i], c, NULL);
                }
            }
        }
    scan sc = {0};
    scan_add(&sc, dev, &g);
    stab_row r;
    stab_row_init(&r, KERNEL, names[0]);
    snprintf(r.input, sizeof r.input, "%s; %s", input, g.text);
    finish_row(ctx, &r, &rf, "bare air/melanin interface, closed form", &rd, 1, &sc, 1e-6);
    stab_row_init(&r, KERNEL, names[1]);
    snprintf(r.input, sizeof r.input, "%s; %s, T at 380-700 nm", input, g.text);
    finish_row(ctx, &r, &tf, "T = 0 to 1e-30", &td, 1, &sc, 1e-6);
    stab_row_init(&r, KERNEL, names[2]);
    snprintf(r.input, sizeof r.input, "%s; %s, T at 710-780 nm (k = 0.031 at 780 nm lets 1e-22 "
             "through)", input, g.text);
    snprintf(r.tol_text, sizeof r.tol_text, "1e-30 + 1e-3 T");
    finish_row(ctx, &r, &tl, "double", &tla, 1, &sc, 1e-6);
    free(dev), free(ref), free(an);
}

/* Silver and gold (Johnson & Christy), bare and under films. */
static void case_metals(const stab_ctx *ctx)
{
    static const double angles[] = {0, 30, 60, 85, 89.99};
    fgrid g;
    grid_set(&g, 5, angles, 360, 820, ctx->quick ? 40 : 20);
    static const named_stack bare[] = {
        {"air/silver", NULL, "{\"ambient\": {\"n\": 1.0}, \"substrate\": {\"material\": \"silver\"}}",
         NULL},
        {"air/gold", NULL, "{\"ambient\": {\"n\": 1.0}, \"substrate\": {\"material\": \"gold\"}}",
         NULL},
        {"water/gold", NULL, "{\"ambient\": {\"n\": 1.33}, \"substrate\": {\"material\": \"gold\"}}",
         NULL}};
    static const double n0[] = {1.0, 1.0, 1.33};
    versus_closed_form(ctx, "metal substrates, bare",
                       "air / silver; air / gold; 1.33 / gold (Johnson & Christy tables)", bare,
                       n0, 3, &g, 1e-6, 1e-12);
    static const named_stack films[] = {
        {"SiO2 on silver", NULL,
         "{\"ambient\": {\"n\": 1.0}, \"layers\": [{\"material\": \"SiO2\", \"thickness_nm\": 95}],"
         " \"substrate\": {\"material\": \"silver\"}}",
         NULL},
        {"keratin/melanin on gold", NULL,
         "{\"ambient\": {\"n\": 1.0}, \"layers\": [{\"repeat\": 5, \"layers\": ["
         "{\"material\": \"keratin\", \"thickness_nm\": 80}, {\"material\": \"melanin\","
         " \"thickness_nm\": 12}]}], \"substrate\": {\"material\": \"gold\"}}",
         NULL},
        {"gold film on glass", NULL,
         "{\"ambient\": {\"n\": 1.0}, \"layers\": [{\"material\": \"gold\", \"thickness_nm\": 30}],"
         " \"substrate\": {\"n\": 1.52}}",
         NULL}};
    irid_film_options o = opts_runtime();
    versus_double(ctx, "metal substrates, under films",
                  "air / SiO2 (95 nm) / silver; air / 5 x (keratin 80 nm, melanin 12 nm) / gold; "
                  "air / gold (30 nm) / 1.52",
                  films, 3, &g, &o, 2e-5, 1e-6, NULL);
}

/* Substrate k = 1e-8 against k = 0 (the absorbing program against the
 * lossless one), and energy conservation with it. */
static void case_tiny_k(const stab_ctx *ctx)
{
    static const double angles[] = {0, 40, 70, 89.9};
    fgrid g;
    grid_set(&g, 4, angles, 380, 780, ctx->quick ? 40 : 20);
    enum { NS = 4 };
    static const int nf[NS] = {0, 1, 3, 8};
    static const char *const label[NS] = {"0 films", "1 film", "3 films", "8 films"};
    static const double fn[NS][8] = {{0},
                                     {1.38},
                                     {2.3, 1.38, 2.3},
                                     {2.1, 1.45, 2.1, 1.45, 2.1, 1.45, 2.1, 1.45}};
    static const double fd[NS][8] = {{0},
                                     {99.625},
                                     {60.5, 100.25, 60.5},
                                     {65.0625, 94.25, 65.0625, 94.25, 65.0625, 94.25, 65.0625,
                                      94.25}};
    check ff, dd, fd8, cons, consd;
    check_init(&ff, "float k = 1e-8 vs float k = 0");
    check_init(&dd, "double k = 1e-8 vs double k = 0");
    check_init(&fd8, "float k = 1e-8 vs double k = 0");
    check_init(&cons, "float abs(R+T-1)");
    check_init(&consd, "double abs(R+T-1)");
    ff.alt_name = "double k = 1e-8";
    cons.alt_name = "double";
    scan sc_small = {0}, sc_big = {0}, sc_all = {0};
    irid_film_options o = opts_runtime();
    char broken[512] = "";
    for (int id = 0; id < NS && !broken[0]; id++) {
        double *res[2][2] = {{NULL, NULL}, {NULL, NULL}};
        for (int kk = 0; kk < 2 && !broken[0]; kk++) {
            arr a;
            irid_stack s;
            irid_err err;
            res[kk][0] = res_alloc(&g), res[kk][1] = res_alloc(&g);
            int ok = arr_alloc(&a, nf[id] + 2) == 0 && res[kk][0] && res[kk][1];
            if (ok) {
                a.n[0] = 1.0;
                for (int m = 1; m <= nf[id]; m++)
                    a.n[m] = fn[id][m - 1], a.d[m] = fd[id][m - 1];
                a.n[nf[id] + 1] = 1.52;
                a.k[nf[id] + 1] = kk ? 1e-8 : 0.0;
                ok = irid_stack_from_arrays(a.nmedia, a.n, a.k, a.d, &s, &err) == 0;
            } else {
                snprintf(err.msg, sizeof err.msg, "out of memory");
            }
            if (ok) {
                ok = film_eval(ctx, &s, &o, &g, res[kk][0], res[kk][1], &err) == 0;
                irid_stack_free(&s);
            }
            if (!ok)
                snprintf(broken, sizeof broken, "%s", err.msg);
            arr_free(&a);
        }
        if (!broken[0]) {
            const double *f1 = res[1][0], *d1 = res[1][1], *f0 = res[0][0], *d0 = res[0][1];
            scan_add(id <= 2 ? &sc_small : &sc_big, f1, &g);
            scan_add(&sc_all, f1, &g);
            for (int p = 0; p < g.np; p++)
                for (int i = 0; i < g.nl; i++) {
                    for (int c = 0; c < 4; c++) {
                        if (id <= 2)
                            check_add_alt(&ff, AT(f0, &g, p, i, c), AT(f1, &g, p, i, c), 1e-6,
                                          AT(d1, &g, p, i, c), g.deg[p], g.lam[i], c, label[id]);
                        else
                            check_add(&fd8, AT(d0, &g, p, i, c), AT(f1, &g, p, i, c), 2e-5,
                                      g.deg[p], g.lam[i], c, label[id]);
                        check_add(&dd, AT(d0, &g, p, i, c), AT(d1, &g, p, i, c), 1e-6, g.deg[p],
                                  g.lam[i], c, label[id]);
                    }
                    for (int c = 0; c < 2; c++) {
                        check_add_alt(&cons, 1.0, AT(f1, &g, p, i, c) + AT(f1, &g, p, i, c + 2),
                                      1e-5, AT(d1, &g, p, i, c) + AT(d1, &g, p, i, c + 2),
                                      g.deg[p], g.lam[i], c + 4, label[id]);
                        check_add(&consd, 1.0, AT(d1, &g, p, i, c) + AT(d1, &g, p, i, c + 2),
                                  1e-12, g.deg[p], g.lam[i], c + 4, label[id]);
                    }
                }
        }
        for (int kk = 0; kk < 2; kk++)
            free(res[kk][0]), free(res[kk][1]);
    }
    static const char *const names[3] = {"k = 1e-8 vs lossless, 0-3 films",
                                         "k = 1e-8 vs lossless, 8 films",
                                         "k = 1e-8: energy conservation"};
    static const char *const inputs[3] = {
        "air / [none; 1.38 (99.625 nm); 2.3 (60.5) 1.38 (100.25) 2.3 (60.5)] / 1.52+1e-8i, against "
        "the same on 1.52 (lossless program)",
        "air / 4 x (2.1 (65.0625 nm), 1.45 (94.25 nm)) / 1.52+1e-8i, against the double k = 0 "
        "result",
        "the 4 stacks above on 1.52+1e-8i (films lossless, so R + T = 1 exactly)"};
    for (int k = 0; k < 3; k++) {
        stab_row r;
        stab_row_init(&r, KERNEL, names[k]);
        snprintf(r.input, sizeof r.input, "%s; %s", inputs[k], g.text);
        if (broken[0]) {
            broken_row(ctx, &r, broken);
            continue;
        }
        if (k == 0)
            finish_row(ctx, &r, &ff, "float kernel, k = 0: the lossless program", &dd, 1,
                       &sc_small, 1e-6);
        else if (k == 1)
            finish_row(ctx, &r, &fd8, "double, k = 0", NULL, 0, &sc_big, 1e-6);
        else
            finish_row(ctx, &r, &cons, "R + T = 1, analytic", &consd, 1, &sc_all, 1e-6);
    }
}

/* The presets over an angle and wavelength sweep: the baseline. */
static void case_presets(const stab_ctx *ctx)
{
    double angles[MAXA];
    int na = 0;
    for (double a = 0; a <= 85 + 1e-9; a += ctx->quick ? 17 : 5)
        angles[na++] = a;
    fgrid g;
    grid_set(&g, na, angles, 380, 780, ctx->quick ? 20 : 10);
    snprintf(g.text, sizeof g.text, "0-85 deg step %d (%d angles), 380-780 nm step %d",
             ctx->quick ? 17 : 5, na, ctx->quick ? 20 : 10);
    irid_film_options o = opts_default();
    static const named_stack nacre[] = {{"nacre", "nacre", NULL, NULL}};
    static const named_stack bup[] = {{"buprestid", "buprestid", NULL, NULL}};
    versus_double(ctx, "baseline: preset nacre",
                  "preset nacre: 14 x (aragonite 1.68 350 nm, conchiolin 1.43 25 nm) on aragonite",
                  nacre, 1, &g, &o, 2e-5, 1e-6, NULL);
    versus_double(ctx, "baseline: preset buprestid",
                  "preset buprestid: 6 x (keratin 31, melanin 58, keratin 31, air 78 nm) on "
                  "keratin (dispersive, absorbing)",
                  bup, 1, &g, &o, 2e-5, 1e-6, NULL);
}

/* The two documented limits of the float recurrence (docs/physics.md), at
 * their 2e-4 bound, values within 1e-4 of [0, 1]. */
static void case_known_limits(const stab_ctx *ctx)
{
    static const double gm_angle[] = {64.103737331485604};
    fgrid g;
    grid_set(&g, 1, gm_angle, 472.5, 473.25, 0.0625);
    const named_stack gm[] = {{"default program", NULL, NULL, ctx->guided_mode}};
    const named_stack gm_rt[] = {{"run-time layer count", NULL, NULL, ctx->guided_mode}};
    irid_film_options od = opts_default(), orun = opts_runtime();
    versus_double(ctx, "known limit: guided mode between evanescent barriers over a metal",
                  "tests/data/stacks/repro_guided_mode.json (1.526 / 5 films, barriers 1.046, "
                  "1.170, 1.235 / 0.741+3.84i), default program",
                  gm, 1, &g, &od, 2e-4, 1e-4, "documented limit");
    versus_double(ctx, "known limit: guided mode, run-time layer count",
                  "tests/data/stacks/repro_guided_mode.json, program with the layer count as an "
                  "argument",
                  gm_rt, 1, &g, &orun, 2e-4, 1e-4, "documented limit");

    static const double tz_angle[] = {55.407725541150114};
    fgrid gt;
    grid_set(&gt, 1, tz_angle, 660.125, 660.125, 1);
    stab_row r;
    stab_row_init(&r, KERNEL, "known limit: TIR under 31 films with a zero-thickness absorber");
    snprintf(r.input, sizeof r.input,
             "tests/data/stacks/repro_tir_zero_absorber.json (1.597 / 31 lossless films, one of "
             "0 nm with k = 1.90 / 1.085); %s",
             gt.text);
    double dev[4], ref[4];
    irid_err err;
    if (film_eval(ctx, ctx->tir_absorber, &od, &gt, dev, ref, &err) != 0) {
        broken_row(ctx, &r, err.msg);
        return;
    }
    check fvd, an;
    check_init(&fvd, "float vs double");
    check_init(&an, "double vs R = 1 (TIR)");
    fvd.alt_name = "TIR, analytic";
    for (int c = 0; c < 4; c++)
        check_add_alt(&fvd, ref[c], dev[c], 2e-4, c < 2 ? 1.0 : 0.0, gt.deg[0], gt.lam[0], c,
                      NULL);
    for (int c = 0; c < 2; c++)
        check_add(&an, 1.0, ref[c], 1e-12, gt.deg[0], gt.lam[0], c, NULL);
    scan sc = {0};
    scan_add(&sc, dev, &gt);
    snprintf(r.tol_text, sizeof r.tol_text, "documented limit");
    finish_row(ctx, &r, &fvd, "double", &an, 1, &sc, 1e-4);
}

void stab_film_rows(const stab_ctx *ctx)
{
    case_tir(ctx);
    case_ftir(ctx);
    case_grazing(ctx);
    case_thousand(ctx);
    case_melanin(ctx);
    case_metals(ctx);
    case_tiny_k(ctx);
    case_presets(ctx);
    case_known_limits(ctx);
}
