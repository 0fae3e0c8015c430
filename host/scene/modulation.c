/* irid: modulation.c -- modulation chains: JSON parsing, the double
 * reference evaluator, the OpenCL C emitter and slope bounds.
 *
 * A chain (docs/modulation.md) is an array of steps applied in order to an
 * input value:
 *   {"add": E} {"sub": E} {"scale": E} {"set": E}   value (op) E
 *   {"clamp": [lo|null, hi|null]}
 *   {"add_noise": NOISE}                            value + noise, eq. 20
 * and expressions E are
 *   a number | "u" | "v"
 *   {"noise": NOISE}        NOISE = {"of": "x" | "u" | "v" | E,
 *                                    "frequency", "amplitude", "offset"}
 *   {"f0": E}               eq. 25
 *   {"ridge": [t, height, width]}  (or {"t", "height", "width"})   f1
 *   {"band": E}             eq. 23's g(E);  {"band": {"of": E, "from",
 *                           "to", "ramp", "height"}} a general trapezoid
 *   {"sum": [E, ...]} {"product": [E, ...]} {"neg": E}
 *
 * The chain is a small tree in flat arrays (nodes refer to their arguments
 * by index), so it can be copied, freed at once, and walked without
 * pointers.  The host walks it recursively; the depth is capped at parse
 * time and the emitted device code is one nested expression per step.
 */
#include "scene/modulation.h"

#include <float.h>
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kernels/modulate.h" /* the primitives, compiled here in double */

#define PATH_CAP 512
#define MAX_ARITY 64

typedef enum mod_kind {
    MK_CONST,   /* k[0] */
    MK_U,
    MK_V,
    MK_NOISE_X, /* k[6] * noise3(k[0..2] * x + k[3..5]) */
    MK_NOISE_T, /* k[2] * noise1(k[0] * arg0 + k[1]) */
    MK_F0,      /* f0(arg0) */
    MK_RIDGE,   /* f1(arg0, arg1, arg2) */
    MK_BAND,    /* band(arg0, from k[0], to k[1], ramp k[2], height k[3]) */
    MK_SUM,
    MK_PRODUCT,
    MK_NEG
} mod_kind;

typedef struct mod_node {
    mod_kind kind;
    int arg;   /* index of the first argument in chain->args */
    int nargs;
    double k[7];
    unsigned dep;  /* IRID_MOD_USES_X/U/V the value depends on; 0 = constant */
    unsigned uses; /* dep, plus IRID_MOD_USES_NOISE if noise is evaluated at run time */
} mod_node;

typedef enum step_kind { SK_ADD, SK_SUB, SK_SCALE, SK_SET, SK_CLAMP } step_kind;

static const char *const step_names[] = {"add", "sub", "scale", "set", "clamp"};

typedef struct mod_step {
    step_kind kind;
    int expr;      /* node index; -1 for clamp */
    double lo, hi; /* clamp bounds, -inf / +inf where open */
} mod_step;

struct irid_mod_chain {
    mod_step steps[IRID_MOD_MAX_STEPS];
    int nsteps;
    mod_node nodes[IRID_MOD_MAX_NODES];
    int nnodes;
    int args[IRID_MOD_MAX_NODES];
    int nargs;
    unsigned uses;
    char where[PATH_CAP]; /* "file: path", for emitted comments */
    char path[PATH_CAP];  /* the chain's JSON path, for step comments */
};

/* Eq. 23's constants: the defaults of "band". */
static const double g23_band[4] = {0.6, 0.8, 0.05, 10.0};

/* ================================================================ parsing */

typedef struct parse_ctx {
    irid_mod_chain *c;
    const irid_json_doc *doc; /* the chain's document (for positions, when it has a text) */
    irid_err *err;
} parse_ctx;

/* "file:L:C: message" at path (the message names the path itself), through
 * the JSON layer; "file: message" when the text is not known. */
static int mfail(parse_ctx *p, const char *path, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static int mfail(parse_ctx *p, const char *path, const char *fmt, ...)
{
    char msg[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return irid_json_fail_where(p->doc, p->err, path, IRID_JSON_AT_VALUE, "%s", msg);
}

/* An unknown key of the object at path: at the key, with a suggestion. */
static int unknown_key(parse_ctx *p, const char *path, const char *key,
                       const char *const *known, const char *expect)
{
    char text[1024], kp[PATH_CAP];
    irid_json_unknown_key_text(text, sizeof text, key, known, expect);
    irid_json_path_key(kp, sizeof kp, path, key);
    return irid_json_fail_where(p->doc, p->err, kp, IRID_JSON_AT_KEY, "%s: %s", path, text);
}

static int new_node(parse_ctx *p, mod_kind kind, const char *path)
{
    irid_mod_chain *c = p->c;
    if (c->nnodes >= IRID_MOD_MAX_NODES)
        return mfail(p, path, "%s: the chain has more than %d expression nodes", path, IRID_MOD_MAX_NODES);
    mod_node *n = &c->nodes[c->nnodes];
    memset(n, 0, sizeof *n);
    n->kind = kind;
    n->arg = c->nargs;
    return c->nnodes++;
}

/* Attach already parsed argument nodes to node i (contiguous in args). */
static int set_args(parse_ctx *p, int i, const int *a, int na, const char *path)
{
    irid_mod_chain *c = p->c;
    if (c->nargs + na > IRID_MOD_MAX_NODES)
        return mfail(p, path, "%s: the chain has too many expression arguments", path);
    mod_node *n = &c->nodes[i];
    n->arg = c->nargs;
    n->nargs = na;
    for (int j = 0; j < na; j++) {
        c->args[c->nargs++] = a[j];
        n->dep |= c->nodes[a[j]].dep;
        n->uses |= c->nodes[a[j]].uses;
    }
    return 0;
}

/* A finite JSON number that fits in float (the device's type). */
static int get_number(parse_ctx *p, const json_t *v, const char *path, const char *what,
                      double *out)
{
    if (!json_is_number(v))
        return mfail(p, path, "%s: %s must be a number", path, what);
    double d = json_number_value(v);
    if (!isfinite(d) || fabs(d) > FLT_MAX)
        return mfail(p, path, "%s: %s = %g does not fit in a float", path, what,
                         d);
    *out = d;
    return 0;
}

/* A number, or (when n3 is set) an array of three numbers, into out[0..2]. */
static int get_number3(parse_ctx *p, const json_t *v, const char *path, const char *what,
                       int allow3, double out[3])
{
    if (allow3 && json_is_array(v)) {
        if (json_array_size(v) != 3)
            return mfail(p, path, "%s: \"%s\" must be a number or [x, y, z]", path, what);
        for (int i = 0; i < 3; i++) {
            char w[64];
            snprintf(w, sizeof w, "%s[%d]", what, i);
            if (get_number(p, json_array_get(v, (size_t)i), path, w, &out[i]) != 0)
                return -1;
        }
        return 0;
    }
    char w[64];
    snprintf(w, sizeof w, "\"%s\"", what);
    if (get_number(p, v, path, w, &out[0]) != 0)
        return -1;
    out[1] = out[2] = out[0];
    return 0;
}

/* Every key of o must be one of `known` (NULL-terminated); `expect` lists
 * them for the message. */
static int check_keys(parse_ctx *p, const json_t *o, const char *path,
                      const char *const *known, const char *expect)
{
    const char *key = irid_json_unknown_key(o, known);
    return key ? unknown_key(p, path, key, known, expect) : 0;
}

static int parse_expr(parse_ctx *p, const json_t *e, const char *path, int depth);

/* NOISE = {"of": "x" | E, "frequency", "amplitude", "offset"}. */
static int parse_noise(parse_ctx *p, const json_t *o, const char *path, int depth)
{
    static const char *const known[] = {"of", "frequency", "amplitude", "offset", NULL};
    if (!json_is_object(o))
        return mfail(p, path, "%s must be an object {\"of\": \"x\", \"frequency\": F, "
                                 "\"amplitude\": A, \"offset\": O}", path);
    if (check_keys(p, o, path, known, "of, frequency, amplitude, offset") != 0)
        return -1;
    const json_t *of = json_object_get(o, "of");
    if (!of)
        return mfail(p, path, "%s: missing key \"of\" (\"x\" for the position, \"u\", "
                                 "\"v\" or an expression)", path);
    int is_x = json_is_string(of) && strcmp(json_string_value(of), "x") == 0;
    double freq[3] = {1, 1, 1}, off[3] = {0, 0, 0}, amp = 1;
    const json_t *jf = json_object_get(o, "frequency"), *jo = json_object_get(o, "offset");
    const json_t *ja = json_object_get(o, "amplitude");
    if (jf && get_number3(p, jf, path, "frequency", is_x, freq) != 0)
        return -1;
    if (jo && get_number3(p, jo, path, "offset", is_x, off) != 0)
        return -1;
    if (ja && get_number(p, ja, path, "\"amplitude\"", &amp) != 0)
        return -1;
    if (is_x) {
        int i = new_node(p, MK_NOISE_X, path);
        if (i < 0)
            return -1;
        mod_node *n = &p->c->nodes[i];
        for (int k = 0; k < 3; k++) {
            n->k[k] = freq[k];
            n->k[3 + k] = off[k];
        }
        n->k[6] = amp;
        n->dep = IRID_MOD_USES_X;
        n->uses = IRID_MOD_USES_X | IRID_MOD_USES_NOISE;
        return i;
    }
    char sub[PATH_CAP];
    snprintf(sub, sizeof sub, "%s.of", path);
    int a = parse_expr(p, of, sub, depth + 1);
    if (a < 0)
        return -1;
    int i = new_node(p, MK_NOISE_T, path);
    if (i < 0 || set_args(p, i, &a, 1, path) != 0)
        return -1;
    mod_node *n = &p->c->nodes[i];
    n->k[0] = freq[0];
    n->k[1] = off[0];
    n->k[2] = amp;
    n->uses |= IRID_MOD_USES_NOISE;
    return i;
}

/* {"ridge": [t, height, width]} or {"ridge": {"t", "height", "width"}}. */
static int parse_ridge(parse_ctx *p, const json_t *r, const char *path, int depth)
{
    static const char *const names[3] = {"t", "height", "width"};
    static const char *const known[] = {"t", "height", "width", NULL};
    const json_t *part[3];
    char sub[3][PATH_CAP];
    if (json_is_array(r) && json_array_size(r) == 3) {
        for (int k = 0; k < 3; k++) {
            part[k] = json_array_get(r, (size_t)k);
            snprintf(sub[k], sizeof sub[k], "%s[%d]", path, k);
        }
    } else if (json_is_object(r)) {
        if (check_keys(p, r, path, known, "t, height, width") != 0)
            return -1;
        for (int k = 0; k < 3; k++) {
            part[k] = json_object_get(r, names[k]);
            if (!part[k])
                return mfail(p, path, "%s: missing key \"%s\"", path, names[k]);
            snprintf(sub[k], sizeof sub[k], "%s.%s", path, names[k]);
        }
    } else {
        return mfail(p, path, "%s must be [t, height, width] or {\"t\": ..., \"height\": "
                                 "..., \"width\": ...}", path);
    }
    int a[3];
    for (int k = 0; k < 3; k++)
        if ((a[k] = parse_expr(p, part[k], sub[k], depth + 1)) < 0)
            return -1;
    int i = new_node(p, MK_RIDGE, path);
    if (i < 0 || set_args(p, i, a, 3, path) != 0)
        return -1;
    return i;
}

/* {"band": E} (eq. 23) or {"band": {"of": E, "from", "to", "ramp", "height"}}. */
static int parse_band(parse_ctx *p, const json_t *b, const char *path, int depth)
{
    static const char *const known[] = {"of", "from", "to", "ramp", "height", NULL};
    static const char *const pname[4] = {"from", "to", "ramp", "height"};
    double k[4] = {g23_band[0], g23_band[1], g23_band[2], g23_band[3]};
    const json_t *of = b;
    char sub[PATH_CAP];
    snprintf(sub, sizeof sub, "%s", path);
    if (json_is_object(b) && !json_object_get(b, "of") &&
        (json_object_get(b, "from") || json_object_get(b, "to") || json_object_get(b, "ramp") ||
         json_object_get(b, "height")))
        return mfail(p, path, "%s: missing key \"of\" (the band's argument, e.g. \"u\")", path);
    if (json_is_object(b) && json_object_get(b, "of")) {
        if (check_keys(p, b, path, known, "of, from, to, ramp, height") != 0)
            return -1;
        of = json_object_get(b, "of");
        snprintf(sub, sizeof sub, "%s.of", path);
        for (int j = 0; j < 4; j++) {
            const json_t *v = json_object_get(b, pname[j]);
            char w[32];
            snprintf(w, sizeof w, "\"%s\"", pname[j]);
            if (v && get_number(p, v, path, w, &k[j]) != 0)
                return -1;
        }
        if (!(k[0] < k[1]))
            return mfail(p, path, "%s: \"from\" (%g) must be below \"to\" (%g)", path, k[0], k[1]);
        if (!(k[2] > 0 && k[2] <= 0.5 * (k[1] - k[0])))
            return mfail(p, path, "%s: \"ramp\" = %g must be in (0, (to - from)/2 = %g]", path, k[2], 0.5 * (k[1] - k[0]));
    }
    int a = parse_expr(p, of, sub, depth + 1);
    if (a < 0)
        return -1;
    int i = new_node(p, MK_BAND, path);
    if (i < 0 || set_args(p, i, &a, 1, path) != 0)
        return -1;
    memcpy(p->c->nodes[i].k, k, sizeof k);
    return i;
}

/* {"sum": [...]}, {"product": [...]}: one or more expressions. */
static int parse_list(parse_ctx *p, mod_kind kind, const json_t *l, const char *path, int depth)
{
    size_t n = json_is_array(l) ? json_array_size(l) : 0;
    if (n < 1)
        return mfail(p, path, "%s must be a non-empty array of expressions", path);
    if (n > MAX_ARITY)
        return mfail(p, path, "%s has %zu terms (at most %d)", path, n,
                         MAX_ARITY);
    int a[MAX_ARITY];
    for (size_t j = 0; j < n; j++) {
        char sub[PATH_CAP];
        snprintf(sub, sizeof sub, "%s[%zu]", path, j);
        if ((a[j] = parse_expr(p, json_array_get(l, j), sub, depth + 1)) < 0)
            return -1;
    }
    int i = new_node(p, kind, path);
    if (i < 0 || set_args(p, i, a, (int)n, path) != 0)
        return -1;
    return i;
}

static int parse_expr(parse_ctx *p, const json_t *e, const char *path, int depth)
{
    if (depth > IRID_MOD_MAX_DEPTH)
        return mfail(p, path, "%s: expressions nested deeper than %d", path,
                         IRID_MOD_MAX_DEPTH);
    if (json_is_number(e)) {
        double d;
        if (get_number(p, e, path, "the constant", &d) != 0)
            return -1;
        int i = new_node(p, MK_CONST, path);
        if (i >= 0)
            p->c->nodes[i].k[0] = d;
        return i;
    }
    if (json_is_string(e)) {
        const char *s = json_string_value(e);
        if (strcmp(s, "u") == 0 || strcmp(s, "v") == 0) {
            int i = new_node(p, s[0] == 'u' ? MK_U : MK_V, path);
            if (i >= 0)
                p->c->nodes[i].dep = p->c->nodes[i].uses =
                    s[0] == 'u' ? IRID_MOD_USES_U : IRID_MOD_USES_V;
            return i;
        }
        if (strcmp(s, "x") == 0)
            return mfail(p, path, "%s: \"x\" is the 3-D position and not a number; use it "
                                     "through {\"noise\": {\"of\": \"x\", ...}}", path);
        return mfail(p, path, "%s: unknown variable \"%s\" (expected \"u\" or \"v\")", path, s);
    }
    if (!json_is_object(e))
        return mfail(p, path, "%s: expected a number, \"u\", \"v\" or an object such as "
                                 "{\"noise\": ...}", path);
    if (json_object_size(e) != 1)
        return mfail(p, path, "%s: an expression object has exactly one key (noise, f0, "
                                 "ridge, band, sum, product, neg); this one has %zu", path, json_object_size(e));
    const char *key = json_object_iter_key(json_object_iter((json_t *)e));
    const json_t *v = json_object_iter_value(json_object_iter((json_t *)e));
    char sub[PATH_CAP];
    snprintf(sub, sizeof sub, "%s.%s", path, key);
    if (strcmp(key, "noise") == 0)
        return parse_noise(p, v, sub, depth);
    if (strcmp(key, "ridge") == 0)
        return parse_ridge(p, v, sub, depth);
    if (strcmp(key, "band") == 0)
        return parse_band(p, v, sub, depth);
    if (strcmp(key, "sum") == 0)
        return parse_list(p, MK_SUM, v, sub, depth);
    if (strcmp(key, "product") == 0)
        return parse_list(p, MK_PRODUCT, v, sub, depth);
    if (strcmp(key, "f0") == 0 || strcmp(key, "neg") == 0) {
        int a = parse_expr(p, v, sub, depth + 1);
        if (a < 0)
            return -1;
        int f0 = key[0] == 'f';
        int i = new_node(p, f0 ? MK_F0 : MK_NEG, sub);
        if (i < 0 || set_args(p, i, &a, 1, sub) != 0)
            return -1;
        if (f0)
            p->c->nodes[i].uses |= IRID_MOD_USES_NOISE;
        return i;
    }
    return mfail(p, path, "%s: unknown key \"%s\" (expected noise, f0, ridge, band, sum, "
                             "product, neg)", path, key);
}

static int parse_clamp(parse_ctx *p, const json_t *b, const char *path, mod_step *s)
{
    if (!json_is_array(b) || json_array_size(b) != 2)
        return mfail(p, path, "%s must be [lo, hi] (null for an open side)", path);
    double lh[2] = {-INFINITY, INFINITY};
    for (int k = 0; k < 2; k++) {
        const json_t *v = json_array_get(b, (size_t)k);
        if (json_is_null(v))
            continue;
        char w[32];
        snprintf(w, sizeof w, "%s", k ? "hi" : "lo");
        if (get_number(p, v, path, w, &lh[k]) != 0)
            return -1;
    }
    if (isinf(lh[0]) && isinf(lh[1]))
        return mfail(p, path, "%s: a clamp needs at least one bound", path);
    if (lh[0] > lh[1])
        return mfail(p, path, "%s: lo = %g is above hi = %g", path, lh[0],
                         lh[1]);
    s->kind = SK_CLAMP;
    s->expr = -1;
    s->lo = lh[0];
    s->hi = lh[1];
    return 0;
}

static int parse_step(parse_ctx *p, const json_t *o, const char *path, mod_step *s)
{
    static const char *const expect = "add, sub, scale, set, clamp, add_noise; plus an optional "
                                      "comment";
    if (!json_is_object(o))
        return mfail(p, path, "%s: a step must be an object such as {\"add\": ...} or "
                                 "{\"clamp\": [0, null]}", path);
    const char *op = NULL, *key;
    const json_t *arg = NULL;
    json_t *v;
    json_object_foreach((json_t *)o, key, v)
    {
        if (strcmp(key, "comment") == 0) {
            if (!json_is_string(v))
                return mfail(p, path, "%s.comment must be a string", path);
            continue;
        }
        static const char *const ops[] = {"add", "sub", "scale", "set", "clamp", "add_noise",
                                          "comment", NULL};
        if (!irid_json_in_list(key, ops))
            return unknown_key(p, path, key, ops, expect);
        if (op)
            return mfail(p, path, "%s: a step has one operation; found \"%s\" and \"%s\"", path, op, key);
        op = key;
        arg = v;
    }
    if (!op)
        return mfail(p, path, "%s: the step has no operation (expected %s)", path,
                         expect);
    char sub[PATH_CAP];
    snprintf(sub, sizeof sub, "%s.%s", path, op);
    if (strcmp(op, "clamp") == 0)
        return parse_clamp(p, arg, sub, s);
    int e = strcmp(op, "add_noise") == 0 ? parse_noise(p, arg, sub, 1) : parse_expr(p, arg, sub, 1);
    if (e < 0)
        return -1;
    s->expr = e;
    s->lo = -INFINITY;
    s->hi = INFINITY;
    s->kind = strcmp(op, "sub") == 0     ? SK_SUB
              : strcmp(op, "scale") == 0 ? SK_SCALE
              : strcmp(op, "set") == 0   ? SK_SET
                                         : SK_ADD;
    return 0;
}

int irid_mod_parse_in(const struct json_t *chain, const irid_json_doc *doc, const char *json_path,
                      irid_mod_chain **out, irid_err *err)
{
    *out = NULL;
    irid_json_doc nameless = {"(modulation chain)", NULL, 0, 0};
    if (!doc || !doc->name || !doc->name[0])
        doc = &nameless;
    if (!json_path || !json_path[0])
        json_path = "chain";
    parse_ctx p = {NULL, doc, err};
    if (!json_is_array(chain))
        return mfail(&p, json_path,
                     "%s: a modulation chain must be an array of steps, e.g. "
                     "[{\"add_noise\": {\"of\": \"x\", \"frequency\": 0.02, "
                     "\"amplitude\": 100}}, {\"clamp\": [0, null]}]",
                     json_path);
    size_t n = json_array_size(chain);
    if (n > IRID_MOD_MAX_STEPS)
        return mfail(&p, json_path, "%s: %zu steps (at most %d)", json_path, n,
                     IRID_MOD_MAX_STEPS);
    irid_mod_chain *c = calloc(1, sizeof *c);
    if (!c)
        return irid_fail_code(err, IRID_E_NOMEM, "out of memory");
    snprintf(c->where, sizeof c->where, "%s: %s", doc->name, json_path);
    snprintf(c->path, sizeof c->path, "%s", json_path);
    p.c = c;
    int dep_in = 1;
    for (size_t i = 0; i < n; i++) {
        char path[PATH_CAP];
        irid_json_path_index(path, sizeof path, json_path, i);
        mod_step *s = &c->steps[c->nsteps];
        if (parse_step(&p, json_array_get(chain, i), path, s) != 0) {
            free(c);
            return -1;
        }
        c->nsteps++;
        if (s->kind == SK_SET)
            dep_in = 0;
        if (s->expr >= 0)
            c->uses |= c->nodes[s->expr].dep ? c->nodes[s->expr].uses : 0;
    }
    if (dep_in)
        c->uses |= IRID_MOD_USES_IN;
    *out = c;
    return 0;
}

int irid_mod_parse(const struct json_t *chain, const char *file, const char *json_path,
                   irid_mod_chain **out, irid_err *err)
{
    irid_json_doc doc = {file, NULL, 0, 0};
    return irid_mod_parse_in(chain, &doc, json_path, out, err);
}

void irid_mod_free(irid_mod_chain *c) { free(c); }

unsigned irid_mod_uses(const irid_mod_chain *c) { return c ? c->uses : IRID_MOD_USES_IN; }

int irid_mod_steps(const irid_mod_chain *c) { return c ? c->nsteps : 0; }

/* ============================================================ evaluation */

static double eval_node(const irid_mod_chain *c, int i, const double x[3], double u, double v)
{
    const mod_node *n = &c->nodes[i];
    const int *a = &c->args[n->arg];
    switch (n->kind) {
    case MK_CONST:
        return n->k[0];
    case MK_U:
        return u;
    case MK_V:
        return v;
    case MK_NOISE_X:
        return n->k[6] * irid_noise3(n->k[0] * x[0] + n->k[3], n->k[1] * x[1] + n->k[4],
                                     n->k[2] * x[2] + n->k[5]);
    case MK_NOISE_T:
        return n->k[2] * irid_noise1(n->k[0] * eval_node(c, a[0], x, u, v) + n->k[1]);
    case MK_F0:
        return irid_mod_f0(eval_node(c, a[0], x, u, v));
    case MK_RIDGE:
        return irid_mod_ridge(eval_node(c, a[0], x, u, v), eval_node(c, a[1], x, u, v),
                              eval_node(c, a[2], x, u, v));
    case MK_BAND:
        return irid_mod_band(eval_node(c, a[0], x, u, v), n->k[0], n->k[1], n->k[2], n->k[3]);
    case MK_SUM: {
        double s = 0;
        for (int j = 0; j < n->nargs; j++)
            s += eval_node(c, a[j], x, u, v);
        return s;
    }
    case MK_PRODUCT: {
        double s = 1;
        for (int j = 0; j < n->nargs; j++)
            s *= eval_node(c, a[j], x, u, v);
        return s;
    }
    case MK_NEG:
        return -eval_node(c, a[0], x, u, v);
    }
    return NAN;
}

/* The value of a node that depends on nothing. */
static double const_value(const irid_mod_chain *c, int i)
{
    static const double origin[3] = {0, 0, 0};
    return eval_node(c, i, origin, 0, 0);
}

int irid_mod_in_slope(const irid_mod_chain *c, double *k)
{
    *k = 1;
    for (int i = 0; c && i < c->nsteps; i++) {
        const mod_step *st = &c->steps[i];
        switch (st->kind) {
        case SK_ADD:
        case SK_SUB: /* an expression never reads the input value */
            break;
        case SK_SCALE:
            if (c->nodes[st->expr].dep != 0)
                return 0;
            *k *= const_value(c, st->expr);
            break;
        case SK_SET:
            *k = 0;
            break;
        case SK_CLAMP:
        default:
            return 0;
        }
    }
    return isfinite(*k) && fabs(*k) <= FLT_MAX; /* (the kernel takes it as a float) */
}

double irid_mod_eval(const irid_mod_chain *c, double in, const double x[3], double u, double v)
{
    if (!c)
        return in;
    double m = in;
    for (int s = 0; s < c->nsteps; s++) {
        const mod_step *st = &c->steps[s];
        double e = st->expr >= 0 ? eval_node(c, st->expr, x, u, v) : 0;
        switch (st->kind) {
        case SK_ADD:
            m += e;
            break;
        case SK_SUB:
            m -= e;
            break;
        case SK_SCALE:
            m *= e;
            break;
        case SK_SET:
            m = e;
            break;
        case SK_CLAMP:
            m = irid_mod_clamp(m, st->lo, st->hi);
            break;
        }
    }
    return m;
}

/* ================================================================ emitter */

/* A float literal for d ("1.5f", "(-0.25f)", "100.0f"). */
static void emit_literal(irid_strbuf *sb, double d)
{
    char t[64];
    snprintf(t, sizeof t, "%.9g", d);
    int has_point = strpbrk(t, ".eE") != NULL;
    if (d < 0)
        irid_sb_printf(sb, "(%s%sf)", t, has_point ? "" : ".0");
    else
        irid_sb_printf(sb, "%s%sf", t, has_point ? "" : ".0");
}

static int emit_node(const irid_mod_chain *c, int i, int fold, irid_strbuf *sb, irid_err *err);

/* A noise offset o as an integer lattice shift in [0, 255] (the noise has
 * period 256) plus *frac in [0, 1): the device then adds only the fraction
 * to its float coordinate, and the shift moves the lattice exactly. */
static int split_offset(double o, double *frac)
{
    double whole = floor(o);
    *frac = o - whole;
    return (int)(whole - 256 * floor(whole / 256));
}

static int emit_args(const irid_mod_chain *c, const mod_node *n, const char *sep, int fold,
                     irid_strbuf *sb, irid_err *err)
{
    for (int j = 0; j < n->nargs; j++) {
        if (j)
            irid_sb_puts(sb, sep);
        if (emit_node(c, c->args[n->arg + j], fold, sb, err) != 0)
            return -1;
    }
    return 0;
}

/* `scale * (arg) + offset` with the trivial parts left out. */
static void emit_affine_open(irid_strbuf *sb, double scale)
{
    if (scale != 1.0) {
        emit_literal(sb, scale);
        irid_sb_puts(sb, " * ");
    }
}

static void emit_affine_close(irid_strbuf *sb, double offset)
{
    if (offset != 0.0) {
        irid_sb_puts(sb, " + ");
        emit_literal(sb, offset);
    }
}

static int emit_node(const irid_mod_chain *c, int i, int fold, irid_strbuf *sb, irid_err *err)
{
    const mod_node *n = &c->nodes[i];
    if (fold && n->dep == 0 && n->kind != MK_CONST) {
        /* Folded in double; the expression it replaces goes in a comment
         * (emitted without folding, so it holds no comment itself). */
        double d = const_value(c, i);
        if (!isfinite(d) || fabs(d) > FLT_MAX)
            return irid_fail(err, "%s: a constant sub-expression evaluates to %g, which is not a "
                                  "finite float",
                             c->where, d);
        emit_literal(sb, d);
        irid_sb_puts(sb, " /* ");
        if (emit_node(c, i, 0, sb, err) != 0)
            return -1;
        irid_sb_puts(sb, " */");
        return 0;
    }
    switch (n->kind) {
    case MK_CONST:
        emit_literal(sb, n->k[0]);
        return 0;
    case MK_U:
        irid_sb_puts(sb, "u");
        return 0;
    case MK_V:
        irid_sb_puts(sb, "v");
        return 0;
    case MK_NOISE_X: {
        static const char *const comp[3] = {"x.x", "x.y", "x.z"};
        double frac[3];
        int shift[3], shifted = 0;
        for (int k = 0; k < 3; k++)
            shifted |= (shift[k] = split_offset(n->k[3 + k], &frac[k])) != 0;
        if (n->k[6] != 1.0) {
            emit_literal(sb, n->k[6]);
            irid_sb_puts(sb, " * ");
        }
        irid_sb_puts(sb, shifted ? "irid_noise3_shifted(" : "irid_noise3(");
        for (int k = 0; k < 3; k++) {
            if (k)
                irid_sb_puts(sb, ", ");
            emit_affine_open(sb, n->k[k]);
            irid_sb_puts(sb, comp[k]);
            emit_affine_close(sb, frac[k]);
        }
        if (shifted)
            irid_sb_printf(sb, ", %d, %d, %d", shift[0], shift[1], shift[2]);
        irid_sb_puts(sb, ")");
        return 0;
    }
    case MK_NOISE_T: {
        double frac;
        int shift = split_offset(n->k[1], &frac);
        if (n->k[2] != 1.0) {
            emit_literal(sb, n->k[2]);
            irid_sb_puts(sb, " * ");
        }
        irid_sb_puts(sb, shift ? "irid_noise1_shifted(" : "irid_noise1(");
        emit_affine_open(sb, n->k[0]);
        if (n->k[0] != 1.0)
            irid_sb_puts(sb, "(");
        if (emit_args(c, n, "", fold, sb, err) != 0)
            return -1;
        if (n->k[0] != 1.0)
            irid_sb_puts(sb, ")");
        emit_affine_close(sb, frac);
        if (shift)
            irid_sb_printf(sb, ", %d", shift);
        irid_sb_puts(sb, ")");
        return 0;
    }
    case MK_F0:
        irid_sb_puts(sb, "irid_mod_f0(");
        if (emit_args(c, n, "", fold, sb, err) != 0)
            return -1;
        irid_sb_puts(sb, ")");
        return 0;
    case MK_RIDGE:
        irid_sb_puts(sb, "irid_mod_ridge(");
        if (emit_args(c, n, ", ", fold, sb, err) != 0)
            return -1;
        irid_sb_puts(sb, ")");
        return 0;
    case MK_BAND:
        if (memcmp(n->k, g23_band, sizeof g23_band) == 0) {
            irid_sb_puts(sb, "irid_mod_g23(");
            if (emit_args(c, n, "", fold, sb, err) != 0)
                return -1;
            irid_sb_puts(sb, ")");
            return 0;
        }
        irid_sb_puts(sb, "irid_mod_band(");
        if (emit_args(c, n, "", fold, sb, err) != 0)
            return -1;
        for (int k = 0; k < 4; k++) {
            irid_sb_puts(sb, ", ");
            emit_literal(sb, n->k[k]);
        }
        irid_sb_puts(sb, ")");
        return 0;
    case MK_SUM:
    case MK_PRODUCT:
        irid_sb_puts(sb, "(");
        if (emit_args(c, n, n->kind == MK_SUM ? " + " : " * ", fold, sb, err) != 0)
            return -1;
        irid_sb_puts(sb, ")");
        return 0;
    case MK_NEG:
        irid_sb_puts(sb, "(-");
        if (emit_args(c, n, "", fold, sb, err) != 0)
            return -1;
        irid_sb_puts(sb, ")");
        return 0;
    }
    return irid_fail(err, "%s: internal error: unknown node kind %d", c->where, (int)n->kind);
}

/* Text for a C comment: no comment terminator, no line breaks. */
static void emit_comment_text(irid_strbuf *sb, const char *s)
{
    for (; *s; s++) {
        if (s[0] == '*' && s[1] == '/')
            irid_sb_puts(sb, "* ");
        else if (*s == '\n' || *s == '\r')
            irid_sb_puts(sb, " ");
        else
            irid_sb_append(sb, s, 1);
    }
}

static int valid_identifier(const char *s)
{
    if (!s || !(s[0] == '_' || (s[0] >= 'a' && s[0] <= 'z') || (s[0] >= 'A' && s[0] <= 'Z')))
        return 0;
    size_t n = 0;
    for (; s[n]; n++)
        if (!(s[n] == '_' || (s[n] >= 'a' && s[n] <= 'z') || (s[n] >= 'A' && s[n] <= 'Z') ||
              (s[n] >= '0' && s[n] <= '9')))
            return 0;
    return n < 128;
}

int irid_mod_emit(const irid_mod_chain *c, const char *fn_name, irid_strbuf *out, irid_err *err)
{
    if (!valid_identifier(fn_name))
        return irid_fail(err, "irid_mod_emit: \"%s\" is not a C identifier",
                         fn_name ? fn_name : "(null)");
    irid_strbuf sb;
    irid_sb_init(&sb);
    irid_sb_puts(&sb, "/* modulation chain ");
    emit_comment_text(&sb, c ? c->where : "(identity)");
    irid_sb_printf(&sb, " (%d steps) */\n", c ? c->nsteps : 0);
    irid_sb_printf(&sb, "IRID_FN float %s(float in, float3 x, float u, float v)\n{\n", fn_name);
    irid_sb_puts(&sb, "    float m = in;\n    (void)x;\n    (void)u;\n    (void)v;\n");
    for (int s = 0; c && s < c->nsteps; s++) {
        const mod_step *st = &c->steps[s];
        irid_sb_puts(&sb, "    /* ");
        char label[PATH_CAP + 32];
        snprintf(label, sizeof label, "%s[%d]: %s", c->path, s, step_names[st->kind]);
        emit_comment_text(&sb, label);
        irid_sb_puts(&sb, " */\n    m = ");
        int rc = 0;
        switch (st->kind) {
        case SK_ADD:
        case SK_SUB:
        case SK_SCALE:
            irid_sb_puts(&sb, st->kind == SK_ADD ? "m + " : st->kind == SK_SUB ? "m - " : "m * ");
            rc = emit_node(c, st->expr, 1, &sb, err);
            break;
        case SK_SET:
            rc = emit_node(c, st->expr, 1, &sb, err);
            break;
        case SK_CLAMP:
            if (isinf(st->hi)) {
                irid_sb_puts(&sb, "irid_mod_at_least(m, ");
                emit_literal(&sb, st->lo);
            } else if (isinf(st->lo)) {
                irid_sb_puts(&sb, "irid_mod_at_most(m, ");
                emit_literal(&sb, st->hi);
            } else {
                irid_sb_puts(&sb, "irid_mod_clamp(m, ");
                emit_literal(&sb, st->lo);
                irid_sb_puts(&sb, ", ");
                emit_literal(&sb, st->hi);
            }
            irid_sb_puts(&sb, ")");
            break;
        }
        if (rc != 0) {
            irid_sb_free(&sb);
            return -1;
        }
        irid_sb_puts(&sb, ";\n");
    }
    irid_sb_puts(&sb, "    return m;\n}\n");
    if (sb.oom) {
        irid_sb_free(&sb);
        return irid_fail(err, "out of memory");
    }
    irid_sb_append(out, sb.data, sb.len);
    irid_sb_free(&sb);
    if (out->oom)
        return irid_fail(err, "out of memory");
    return 0;
}

/* ========================================================= slope bounds */

/* A value range and slope bounds (x, u, v) of a node, or of the running
 * value of a chain (with the input slope in L[3]).  Infinite where unknown. */
typedef struct bound {
    double lo, hi;
    double L[4];
} bound;

/* a * b for non-negative slope factors, with 0 * inf = 0: a zero slope
 * stays zero however large the other factor. */
static double mul0(double a, double b) { return (a == 0 || b == 0) ? 0 : a * b; }

static double maxabs(const bound *b) { return fmax(fabs(b->lo), fabs(b->hi)); }

/* Interval product, with 0 * inf = 0 at the corners (a [0, 0] factor makes
 * the product 0 even when the other is unbounded). */
static void range_mul(const bound *a, const bound *b, double *lo, double *hi)
{
    double p[4] = {a->lo * b->lo, a->lo * b->hi, a->hi * b->lo, a->hi * b->hi};
    double q[4][2] = {{a->lo, b->lo}, {a->lo, b->hi}, {a->hi, b->lo}, {a->hi, b->hi}};
    *lo = INFINITY;
    *hi = -INFINITY;
    for (int k = 0; k < 4; k++) {
        double v = (q[k][0] == 0 || q[k][1] == 0) ? 0 : p[k];
        *lo = fmin(*lo, v);
        *hi = fmax(*hi, v);
    }
}

static bound zero_bound(void)
{
    bound b = {0, 0, {0, 0, 0, 0}};
    return b;
}

static bound node_bound(const irid_mod_chain *c, int i)
{
    const mod_node *n = &c->nodes[i];
    const int *a = &c->args[n->arg];
    bound r = zero_bound();
    if (n->dep == 0) { /* a constant: exact */
        r.lo = r.hi = const_value(c, i);
        return r;
    }
    switch (n->kind) {
    case MK_CONST:
        break;
    case MK_U:
    case MK_V:
        r.lo = 0;
        r.hi = 1;
        r.L[n->kind == MK_U ? 1 : 2] = 1;
        break;
    case MK_NOISE_X: {
        double f = fmax(fabs(n->k[0]), fmax(fabs(n->k[1]), fabs(n->k[2])));
        r.hi = fabs(n->k[6]);
        r.lo = -r.hi;
        r.L[0] = mul0(r.hi, f) * IRID_NOISE3_LIPSCHITZ;
        break;
    }
    case MK_NOISE_T: {
        bound t = node_bound(c, a[0]);
        r.hi = fabs(n->k[2]);
        r.lo = -r.hi;
        double g = mul0(r.hi, fabs(n->k[0])) * IRID_NOISE1_LIPSCHITZ;
        for (int k = 0; k < 3; k++)
            r.L[k] = mul0(g, t.L[k]);
        break;
    }
    case MK_F0: {
        /* (1 + n) t with 1 + n in [0, 2]; slope 2 + |t| L1. */
        bound t = node_bound(c, a[0]);
        r.lo = fmin(0, 2 * t.lo);
        r.hi = fmax(0, 2 * t.hi);
        double g = 2 + maxabs(&t) * IRID_NOISE1_LIPSCHITZ;
        for (int k = 0; k < 3; k++)
            r.L[k] = mul0(g, t.L[k]);
        break;
    }
    case MK_RIDGE: {
        bound t = node_bound(c, a[0]), h = node_bound(c, a[1]), w = node_bound(c, a[2]);
        if (w.hi <= 0) /* never a ridge */
            break;
        r.lo = fmin(0, h.lo);
        r.hi = fmax(0, h.hi);
        if (w.lo <= 0) { /* the ridge can appear from nothing: no slope bound */
            r.L[0] = r.L[1] = r.L[2] = INFINITY;
            break;
        }
        double wmin = fmin(w.lo, 0.5), H = maxabs(&h);
        for (int k = 0; k < 3; k++)
            r.L[k] = mul0(H * IRID_RIDGE_SLOPE / wmin, t.L[k]) + h.L[k] +
                     mul0(H * IRID_RIDGE_WIDTH_SLOPE / wmin, w.L[k]);
        break;
    }
    case MK_BAND: {
        bound t = node_bound(c, a[0]);
        r.lo = fmin(0, n->k[3]);
        r.hi = fmax(0, n->k[3]);
        for (int k = 0; k < 3; k++)
            r.L[k] = mul0(fabs(n->k[3]) / n->k[2], t.L[k]);
        break;
    }
    case MK_SUM:
        for (int j = 0; j < n->nargs; j++) {
            bound t = node_bound(c, a[j]);
            r.lo += t.lo;
            r.hi += t.hi;
            for (int k = 0; k < 3; k++)
                r.L[k] += t.L[k];
        }
        break;
    case MK_PRODUCT:
        r.lo = r.hi = 1;
        for (int j = 0; j < n->nargs; j++) {
            bound t = node_bound(c, a[j]), p = r;
            range_mul(&p, &t, &r.lo, &r.hi);
            for (int k = 0; k < 3; k++)
                r.L[k] = mul0(maxabs(&p), t.L[k]) + mul0(maxabs(&t), p.L[k]);
        }
        break;
    case MK_NEG: {
        bound t = node_bound(c, a[0]);
        r = t;
        r.lo = -t.hi;
        r.hi = -t.lo;
        break;
    }
    }
    return r;
}

/* The running value's bound after every step, from an input in [lo, hi]. */
static bound chain_bound(const irid_mod_chain *c, double in_lo, double in_hi)
{
    bound m = {in_lo, in_hi, {0, 0, 0, 1}};
    for (int s = 0; c && s < c->nsteps; s++) {
        const mod_step *st = &c->steps[s];
        bound e = st->expr >= 0 ? node_bound(c, st->expr) : zero_bound();
        bound p = m;
        switch (st->kind) {
        case SK_ADD:
            m.lo += e.lo;
            m.hi += e.hi;
            for (int k = 0; k < 3; k++)
                m.L[k] += e.L[k];
            break;
        case SK_SUB:
            m.lo -= e.hi;
            m.hi -= e.lo;
            for (int k = 0; k < 3; k++)
                m.L[k] += e.L[k];
            break;
        case SK_SCALE:
            range_mul(&p, &e, &m.lo, &m.hi);
            for (int k = 0; k < 3; k++)
                m.L[k] = mul0(maxabs(&p), e.L[k]) + mul0(maxabs(&e), p.L[k]);
            m.L[3] = mul0(maxabs(&e), p.L[3]);
            break;
        case SK_SET:
            m = e;
            m.L[3] = 0;
            break;
        case SK_CLAMP:
            m.lo = irid_mod_clamp(m.lo, st->lo, st->hi);
            m.hi = irid_mod_clamp(m.hi, st->lo, st->hi);
            break;
        }
    }
    return m;
}

double irid_mod_lipschitz_range(const irid_mod_chain *c, int wrt, double in_lo, double in_hi)
{
    if (wrt < IRID_MOD_WRT_X || wrt > IRID_MOD_WRT_IN)
        return -1;
    bound b = chain_bound(c, in_lo, in_hi);
    double L = b.L[wrt];
    return isfinite(L) ? L : -1;
}

double irid_mod_lipschitz(const irid_mod_chain *c, int wrt)
{
    return irid_mod_lipschitz_range(c, wrt, -INFINITY, INFINITY);
}

void irid_mod_range(const irid_mod_chain *c, double in_lo, double in_hi, double *lo, double *hi)
{
    bound b = chain_bound(c, in_lo, in_hi);
    *lo = b.lo;
    *hi = b.hi;
}
