/* irid: stack.c -- stack files (JSON), presets, validation.
 *
 * Schema (docs/stack-format.md):
 *   { "ambient":   MEDIUM,
 *     "layers":    [ LAYER | {"repeat": R, "layers": [ ... ]} , ... ],
 *     "substrate": MEDIUM }
 *   MEDIUM = {"n": N, "k": K} | {"material": NAME} | {"cauchy": [A, B, C?], "k": K}
 *          | {"table": "file.csv"}   (relative to the stack file)
 *   LAYER  = MEDIUM plus "thickness_nm".
 */
#include "film/stack.h"

#include "base/fileutil.h"

#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_GROUP_DEPTH 8

typedef struct parse_ctx {
    irid_stack *s;
    const char *what; /* file name for messages */
    irid_json_doc doc; /* the document read (text NULL: messages without positions) */
    const char *base; /* the stack's path in it ("" for a stack file) */
    char dir[1024];   /* directory of the stack file, for relative tables */
    int cap;          /* media allocated */
    int mat_cap;      /* materials allocated */
} parse_ctx;

/* "name:L:C: message" at path (the message names the path itself). */
static int sfail(parse_ctx *c, irid_err *err, const char *path, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static int sfail(parse_ctx *c, irid_err *err, const char *path, const char *fmt, ...)
{
    char msg[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return irid_json_fail_where(&c->doc, err, path, IRID_JSON_AT_VALUE, "%s", msg);
}

/* The same for a message about the whole stack: "name:L:C: BASE: message"
 * (no BASE for a stack file). */
static int rfail(parse_ctx *c, irid_err *err, const char *path, irid_json_target t,
                 const char *fmt, ...) __attribute__((format(printf, 5, 6)));
static int rfail(parse_ctx *c, irid_err *err, const char *path, irid_json_target t,
                 const char *fmt, ...)
{
    char msg[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return irid_json_fail_where(&c->doc, err, path, t, "%s%s%s", c->base,
                                c->base[0] ? ": " : "", msg);
}

static int add_material(parse_ctx *c, const irid_material *m, irid_err *err)
{
    irid_stack *s = c->s;
    for (int i = 0; i < s->nmaterials; i++) {
        const irid_material *o = &s->materials[i];
        if ((o->table_path != NULL) != (m->table_path != NULL) ||
            (o->table_path && strcmp(o->table_path, m->table_path) != 0))
            continue; /* tables are the same material only when the same file */
        if (strcmp(o->name, m->name) == 0 && o->kind == m->kind && o->n == m->n &&
            o->k == m->k && o->A == m->A && o->B == m->B && o->C == m->C)
            return i;
    }
    if (s->nmaterials >= IRID_STACK_MAX_MATERIALS)
        return rfail(c, err, c->base, IRID_JSON_AT_VALUE, "more than %d distinct materials",
                     IRID_STACK_MAX_MATERIALS);
    if (s->nmaterials == c->mat_cap) {
        int cap = c->mat_cap ? 2 * c->mat_cap : 8;
        irid_material *nm = realloc(s->materials, sizeof *nm * (size_t)cap);
        if (!nm)
            return irid_fail_code(err, IRID_E_NOMEM, "out of memory");
        s->materials = nm;
        c->mat_cap = cap;
    }
    s->materials[s->nmaterials] = *m;
    return s->nmaterials++;
}

static int number(json_t *v, double *out)
{
    if (!json_is_number(v))
        return 0;
    *out = json_number_value(v);
    return isfinite(*out);
}

/* Parse a MEDIUM object (plus thickness when is_layer); returns the material
 * index or -1. */
static int parse_medium(parse_ctx *c, json_t *o, const char *path, int is_layer, double *d,
                        irid_err *err)
{
    static const char *const known[] = {"n", "k", "material", "cauchy", "table",
                                        "thickness_nm", "comment", NULL};
    char kp[IRID_JSON_PATH_CAP];
    if (!json_is_object(o))
        return sfail(c, err, path, "%s must be an object", path);
    const char *key = irid_json_unknown_key(o, known);
    if (key) {
        char text[1024];
        irid_json_unknown_key_text(text, sizeof text, key, known,
                                   "n, k, material, cauchy, table, thickness_nm");
        irid_json_path_key(kp, sizeof kp, path, key);
        irid_json_fail_where(&c->doc, err, kp, IRID_JSON_AT_KEY, "%s: %s", path, text);
        return -1;
    }
    json_t *jn = json_object_get(o, "n"), *jk = json_object_get(o, "k");
    json_t *jm = json_object_get(o, "material"), *jc = json_object_get(o, "cauchy");
    json_t *jt = json_object_get(o, "table"), *jd = json_object_get(o, "thickness_nm");
    int kinds = (jn != NULL) + (jm != NULL) + (jc != NULL) + (jt != NULL);
    if (kinds != 1)
        return sfail(c, err, path,
                     "%s: give exactly one of \"n\", \"material\", \"cauchy\" or \"table\"",
                     path);
    irid_material m;
    memset(&m, 0, sizeof m);
    if (jm) {
        irid_json_path_key(kp, sizeof kp, path, "material");
        if (!json_is_string(jm))
            return sfail(c, err, kp, "%s must be a string", kp);
        if (irid_material_builtin(json_string_value(jm), &m, err) != 0)
            return irid_json_context_at(&c->doc, err, path);
        if (jk)
            return sfail(c, err, path, "%s: \"k\" cannot be combined with \"material\"", path);
    } else if (jt) {
        irid_json_path_key(kp, sizeof kp, path, "table");
        if (!json_is_string(jt))
            return sfail(c, err, kp, "%s must be a file name", kp);
        char p[2048];
        const char *t = json_string_value(jt);
        if (t[0] == '/' || !c->dir[0])
            snprintf(p, sizeof p, "%s", t);
        else
            snprintf(p, sizeof p, "%s/%s", c->dir, t);
        if (irid_material_load_csv(p, &m, err) != 0)
            return irid_json_context_at(&c->doc, err, path);
    } else {
        double n = 0, k = 0;
        irid_json_path_key(kp, sizeof kp, path, "k");
        if (jk && !number(jk, &k))
            return sfail(c, err, kp, "%s must be a number", kp);
        if (jn) {
            irid_json_path_key(kp, sizeof kp, path, "n");
            if (!number(jn, &n))
                return sfail(c, err, kp, "%s must be a number", kp);
            if (!(n > 0) || n > IRID_MAT_N_MAX) {
                sfail(c, err, kp, "%s = %g is outside the allowed range (0, %g]", kp, n,
                      IRID_MAT_N_MAX);
                err->code = IRID_E_RANGE;
                return -1;
            }
            m.kind = IRID_MAT_CONSTANT;
            m.n = n;
            snprintf(m.name, sizeof m.name, "n=%.9g k=%.9g", n, k);
        } else {
            double abc[3] = {0, 0, 0};
            size_t nc = json_is_array(jc) ? json_array_size(jc) : 0;
            irid_json_path_key(kp, sizeof kp, path, "cauchy");
            if (nc < 1 || nc > 3)
                return sfail(c, err, kp, "%s must be [A, B] or [A, B, C] (nm)", kp);
            for (size_t i = 0; i < nc; i++)
                if (!number(json_array_get(jc, i), &abc[i])) {
                    char ip[IRID_JSON_PATH_CAP];
                    irid_json_path_index(ip, sizeof ip, kp, i);
                    return sfail(c, err, ip, "%s must be a number", ip);
                }
            m.kind = IRID_MAT_CAUCHY;
            m.A = abc[0];
            m.B = abc[1];
            m.C = abc[2];
            snprintf(m.name, sizeof m.name, "cauchy(%.6g,%.6g,%.6g) k=%.6g", abc[0], abc[1],
                     abc[2], k);
        }
        if (k < 0) {
            irid_json_path_key(kp, sizeof kp, path, "k");
            sfail(c, err, kp, "%s = %g < 0 would be a gain medium; irid needs k >= 0", kp, k);
            err->code = IRID_E_PHYSICS;
            return -1;
        }
        if (k > IRID_MAT_K_MAX) {
            irid_json_path_key(kp, sizeof kp, path, "k");
            sfail(c, err, kp, "%s = %g is outside the allowed range [0, %g]", kp, k,
                  IRID_MAT_K_MAX);
            err->code = IRID_E_RANGE;
            return -1;
        }
        m.k = k;
        m.lmin = m.kind == IRID_MAT_CONSTANT ? 1.0 : 300.0;
        m.lmax = m.kind == IRID_MAT_CONSTANT ? 1e6 : 1000.0;
        m.source = "stack file";
    }
    if (is_layer) {
        irid_json_path_key(kp, sizeof kp, path, "thickness_nm");
        if (!jd || !number(jd, d))
            return sfail(c, err, jd ? kp : path, "%s needs \"thickness_nm\" (a number)", path);
        if (*d < 0 || *d > IRID_MAT_THICKNESS_MAX) {
            if (*d < 0)
                sfail(c, err, kp, "%s = %g: a thickness cannot be negative (allowed range [0, %g] nm)",
                      kp, *d, IRID_MAT_THICKNESS_MAX);
            else
                sfail(c, err, kp, "%s = %g is outside the allowed range [0, %g] nm", kp, *d,
                      IRID_MAT_THICKNESS_MAX);
            err->code = IRID_E_RANGE;
            return -1;
        }
    } else if (jd) {
        return sfail(c, err, path,
                     "%s: ambient and substrate are half-spaces and take no \"thickness_nm\"",
                     path);
    }
    int idx = add_material(c, &m, err);
    if (idx < 0 || c->s->materials[idx].tab != m.tab) /* failed, or merged into an equal one */
        irid_material_free(&m);
    return idx;
}

static int push_medium(parse_ctx *c, int mat, double d, irid_err *err)
{
    irid_stack *s = c->s;
    if (s->nmedia >= IRID_STACK_MAX_MEDIA)
        return rfail(c, err, c->base, IRID_JSON_AT_VALUE, "more than %d layers",
                     IRID_STACK_MAX_MEDIA - 2);
    if (s->nmedia == c->cap) {
        int cap = c->cap ? c->cap * 2 : 64;
        irid_medium *nm = realloc(s->media, sizeof *nm * (size_t)cap);
        if (!nm)
            return irid_fail_code(err, IRID_E_NOMEM, "out of memory");
        s->media = nm;
        c->cap = cap;
    }
    s->media[s->nmedia].material = mat;
    s->media[s->nmedia].d_nm = d;
    s->nmedia++;
    return 0;
}

/* The number of layers `arr` expands to, its repeat groups multiplied
 * out, counted without expanding anything and capped at limit + 1 (so
 * that nested repeats of empty or huge groups cannot overflow or take
 * repeat^depth steps).  Malformed entries count as one layer; the parser
 * reports them. */
static long long count_layers(json_t *arr, int depth, long long limit)
{
    if (!json_is_array(arr) || depth > MAX_GROUP_DEPTH)
        return 0;
    long long total = 0;
    size_t i;
    json_t *e;
    json_array_foreach(arr, i, e)
    {
        json_t *rep = json_is_object(e) ? json_object_get(e, "repeat") : NULL;
        if (rep && json_is_integer(rep) && json_integer_value(rep) >= 0) {
            long long r = json_integer_value(rep);
            if (r == 0)
                continue;
            long long inner = count_layers(json_object_get(e, "layers"), depth + 1, limit);
            if (inner > 0 && r > (limit + 1) / inner)
                return limit + 1;
            total += r * inner; /* r * inner <= limit + 1, total <= limit: no overflow */
        } else {
            total++;
        }
        if (total > limit)
            return limit + 1;
    }
    return total;
}

static int parse_layers(parse_ctx *c, json_t *arr, const char *path, int depth, irid_err *err)
{
    if (!json_is_array(arr))
        return sfail(c, err, path, "%s must be an array", path);
    if (depth > MAX_GROUP_DEPTH)
        return sfail(c, err, path, "%s: repeat groups nested deeper than %d", path,
                     MAX_GROUP_DEPTH);
    size_t i;
    json_t *e;
    json_array_foreach(arr, i, e)
    {
        char sub[IRID_JSON_PATH_CAP];
        irid_json_path_index(sub, sizeof sub, path, i);
        json_t *rep = json_is_object(e) ? json_object_get(e, "repeat") : NULL;
        if (rep) {
            json_t *inner = json_object_get(e, "layers");
            if (!json_is_integer(rep) || json_integer_value(rep) < 0 ||
                json_integer_value(rep) > IRID_STACK_MAX_MEDIA)
            {
                char rp[IRID_JSON_PATH_CAP];
                irid_json_path_key(rp, sizeof rp, sub, "repeat");
                return sfail(c, err, rp, "%s must be a non-negative integer", rp);
            }
            if (!inner || json_object_size(e) != 2)
                return sfail(c, err, sub,
                             "%s: a repeat group has exactly \"repeat\" and \"layers\"", sub);
            char in[IRID_JSON_PATH_CAP];
            irid_json_path_key(in, sizeof in, sub, "layers");
            /* Parse the group once and copy its layers: the work is the
             * number of layers made, whatever the nesting (an empty group
             * repeated 4098 times inside another is no work at all). */
            json_int_t reps = json_integer_value(rep);
            if (reps == 0)
                continue;
            int first = c->s->nmedia;
            if (parse_layers(c, inner, in, depth + 1, err) != 0)
                return -1;
            int made = c->s->nmedia - first;
            for (json_int_t r = 1; r < reps && made > 0; r++)
                for (int k = 0; k < made; k++) {
                    irid_medium md = c->s->media[first + k];
                    if (push_medium(c, md.material, md.d_nm, err) != 0)
                        return -1;
                }
            continue;
        }
        double d = 0;
        int mat = parse_medium(c, e, sub, 1, &d, err);
        if (mat < 0 || push_medium(c, mat, d, err) != 0)
            return -1;
    }
    return 0;
}

static int parse_root(parse_ctx *c, json_t *root, irid_err *err)
{
    static const char *const known[] = {"ambient", "layers", "substrate", "comment", "name",
                                        NULL};
    if (!json_is_object(root))
        return rfail(c, err, c->base, IRID_JSON_AT_VALUE, "the stack must be a JSON object");
    const char *key = irid_json_unknown_key(root, known);
    if (key) {
        char text[1024], kp[IRID_JSON_PATH_CAP];
        irid_json_unknown_key_text(text, sizeof text, key, known, "ambient, layers, substrate");
        irid_json_path_key(kp, sizeof kp, c->base, key);
        return rfail(c, err, kp, IRID_JSON_AT_KEY, "%s", text);
    }
    json_t *amb = json_object_get(root, "ambient"), *sub = json_object_get(root, "substrate");
    json_t *lay = json_object_get(root, "layers");
    if (!amb || !sub)
        return rfail(c, err, c->base, IRID_JSON_AT_VALUE,
                     "a stack needs \"ambient\" and \"substrate\"");
    char ap[IRID_JSON_PATH_CAP], lp[IRID_JSON_PATH_CAP], sp[IRID_JSON_PATH_CAP];
    irid_json_path_key(ap, sizeof ap, c->base, "ambient");
    irid_json_path_key(lp, sizeof lp, c->base, "layers");
    irid_json_path_key(sp, sizeof sp, c->base, "substrate");
    double d = 0;
    int m = parse_medium(c, amb, ap, 0, &d, err);
    if (m < 0 || push_medium(c, m, 0, err) != 0)
        return -1;
    if (lay) {
        const long long limit = IRID_STACK_MAX_MEDIA - 2;
        long long total = count_layers(lay, 0, limit);
        if (total > limit)
            return rfail(c, err, lp, IRID_JSON_AT_VALUE,
                         "%s expands to more than %lld layers (repeat groups multiplied out); "
                         "the limit is %lld",
                         lp, limit, limit);
    }
    if (lay && parse_layers(c, lay, lp, 0, err) != 0)
        return -1;
    m = parse_medium(c, sub, sp, 0, &d, err);
    if (m < 0 || push_medium(c, m, 0, err) != 0)
        return -1;
    return 0;
}

/* Read the stack root (at `path` in doc); tables relative to dir (NULL:
 * the current folder); the stack is named `name`. */
static int parse_json(const json_t *root, const irid_json_doc *doc, const char *path,
                      const char *dir, const char *name, irid_stack *out, irid_err *err)
{
    memset(out, 0, sizeof *out);
    parse_ctx c;
    memset(&c, 0, sizeof c);
    c.s = out;
    c.what = doc->name;
    c.doc = *doc;
    c.base = path ? path : "";
    snprintf(c.dir, sizeof c.dir, "%s", dir ? dir : "");
    snprintf(out->name, sizeof out->name, "%s", name);
    int rc = parse_root(&c, (json_t *)root, err);
    if (rc != 0)
        irid_stack_free(out);
    return rc;
}

/* The folder of a file path ("" for the current one). */
static void dir_of(const char *path, char *out, size_t cap)
{
    const char *slash = strrchr(path, '/');
    snprintf(out, cap, "%.*s", slash ? (int)(slash - path) : 0, path);
}

int irid_stack_from_json(const struct json_t *v, const irid_json_doc *doc, const char *path,
                         const char *dir, const char *name, irid_stack *out, irid_err *err)
{
    return parse_json(v, doc, path, dir, name, out, err);
}

int irid_stack_load(const char *path, irid_stack *out, irid_err *err)
{
    json_error_t je;
    memset(out, 0, sizeof *out);
    char *text = NULL;
    size_t len = 0;
    if (irid_read_file(path, &text, &len, err) != 0) /* regular files only, size capped */
        return -1;
    json_t *root = json_loadb(text, len, JSON_REJECT_DUPLICATES, &je);
    free(text);
    if (!root) {
        char jt[256];
        irid_json_error_text(je.text, 0, jt, sizeof jt);
        return irid_fail_at(err, IRID_E_PARSE, path, je.line, je.column, "%s:%d:%d: %s", path,
                            je.line, je.column, jt);
    }
    char dir[1024];
    dir_of(path, dir, sizeof dir);
    irid_json_doc doc = {path, NULL, 0, 0}; /* schema messages as "file: path: ..." */
    int rc = parse_json(root, &doc, "", dir, path, out, err);
    json_decref(root);
    return rc;
}

int irid_stack_load_located(const char *path, irid_stack *out, irid_err *err)
{
    char *text = NULL;
    size_t len = 0;
    memset(out, 0, sizeof *out);
    if (irid_read_file(path, &text, &len, err) != 0)
        return -1;
    irid_json_doc doc = {path, text, len, 0};
    json_t *root;
    int rc = irid_json_parse(&doc, "", &root, err);
    if (rc == 0) {
        char dir[1024];
        dir_of(path, dir, sizeof dir);
        rc = parse_json(root, &doc, "", dir, path, out, err);
        json_decref(root);
    }
    free(text);
    return rc;
}

int irid_stack_parse(const char *text, const char *what, irid_stack *out, irid_err *err)
{
    irid_json_doc doc = {what, text, strlen(text), 1};
    json_t *root;
    memset(out, 0, sizeof *out);
    if (irid_json_parse(&doc, "", &root, err) != 0)
        return -1;
    int rc = parse_json(root, &doc, "", NULL, what, out, err);
    json_decref(root);
    return rc;
}

/* Presets (docs/physics.md gives the reasoning and sources).
 * nacre: 14 pairs of aragonite tablets (300-500 nm thick, Nat. Commun. 6:10097,
 *   2015) and conchiolin protein sheets (8-30 nm, PMC2572677), on aragonite.
 * buprestid: the paper's 6 sets of keratin, melanin, keratin and air (sec. 4.1),
 *   on keratin.  The thicknesses put the first-order Bragg peak,
 *   2 sum(n_i d_i) = 2 (1.553 * 62 + 1.732 * 58 + 1.0 * 78) = 549 nm by the
 *   quarter-wave estimate, and at 532 nm in the full calculation (irid film
 *   --preset buprestid --reference --lambda 380:780:1), near the 530 nm
 *   reflectance peak of green Chrysochroa fulgidissima elytra (Stavenga et
 *   al. 2011, Phil. Trans. R. Soc. B 366:709). */
static const char nacre_json[] =
    "{\"ambient\": {\"n\": 1.0},\n"
    " \"layers\": [{\"repeat\": 14, \"layers\": [\n"
    "    {\"material\": \"aragonite\", \"thickness_nm\": 350},\n"
    "    {\"material\": \"conchiolin\", \"thickness_nm\": 25}]}],\n"
    " \"substrate\": {\"material\": \"aragonite\"}}\n";
static const char buprestid_json[] =
    "{\"ambient\": {\"n\": 1.0},\n"
    " \"layers\": [{\"repeat\": 6, \"layers\": [\n"
    "    {\"material\": \"keratin\", \"thickness_nm\": 31},\n"
    "    {\"material\": \"melanin\", \"thickness_nm\": 58},\n"
    "    {\"material\": \"keratin\", \"thickness_nm\": 31},\n"
    "    {\"material\": \"air\", \"thickness_nm\": 78}]}],\n"
    " \"substrate\": {\"material\": \"keratin\"}}\n";

const char *irid_stack_preset_json(const char *name)
{
    if (strcmp(name, "nacre") == 0)
        return nacre_json;
    if (strcmp(name, "buprestid") == 0)
        return buprestid_json;
    return NULL;
}

int irid_stack_preset(const char *name, irid_stack *out, irid_err *err)
{
    const char *j = irid_stack_preset_json(name);
    if (!j)
        return irid_fail(err, "unknown preset '%s' (known: nacre, buprestid)", name);
    if (irid_stack_parse(j, name, out, err) != 0)
        return -1;
    snprintf(out->name, sizeof out->name, "preset %s", name);
    return 0;
}

int irid_stack_from_arrays(int nmedia, const double *n, const double *k, const double *d,
                           irid_stack *out, irid_err *err)
{
    memset(out, 0, sizeof *out);
    if (nmedia < 2 || nmedia > IRID_STACK_MAX_MEDIA)
        return irid_fail(err, "a stack has 2..%d media, not %d", IRID_STACK_MAX_MEDIA, nmedia);
    parse_ctx c;
    memset(&c, 0, sizeof c);
    c.s = out;
    c.what = "array stack";
    snprintf(out->name, sizeof out->name, "array stack");
    for (int i = 0; i < nmedia; i++) {
        irid_material m;
        memset(&m, 0, sizeof m);
        m.kind = IRID_MAT_CONSTANT;
        m.n = n[i];
        m.k = k[i];
        m.lmin = 1.0;
        m.lmax = 1e6;
        snprintf(m.name, sizeof m.name, "n=%.17g k=%.17g", n[i], k[i]);
        if (d[i] < 0 || k[i] < 0 || !(n[i] > 0)) {
            irid_stack_free(out);
            return irid_fail(err, "medium %d: need n > 0, k >= 0, d >= 0", i);
        }
        int idx = add_material(&c, &m, err);
        if (idx < 0 || push_medium(&c, idx, (i == 0 || i == nmedia - 1) ? 0 : d[i], err) != 0) {
            irid_stack_free(out);
            return -1;
        }
    }
    return 0;
}

void irid_stack_thicken(irid_stack *s, double delta)
{
    for (int m = 1; m < s->nmedia - 1; m++)
        s->media[m].d_nm = fmax(0.0, s->media[m].d_nm + delta);
}

int irid_stack_nk(const irid_stack *s, int m, double l, double *n, double *k, irid_err *err)
{
    return irid_material_nk(&s->materials[s->media[m].material], l, n, k, err);
}

int irid_stack_validate(const irid_stack *s, double lmin, double lmax, irid_err *err)
{
    for (int i = 0; i < s->nmaterials; i++) {
        const irid_material *m = &s->materials[i];
        if (lmin < m->lmin || lmax > m->lmax)
            return irid_fail_code(err, IRID_E_PHYSICS, "%s: wavelengths %g-%g nm are outside the data of material "
                                  "'%s' (%g-%g nm)",
                             s->name, lmin, lmax, m->name, m->lmin, m->lmax);
    }
    /* Sample every 1 nm (and the ends) for k >= 0 and a lossless ambient. */
    for (double l = lmin;; l = fmin(lmax, l + 1.0)) {
        for (int mi = 0; mi < s->nmedia; mi++) {
            double n, k;
            if (irid_stack_nk(s, mi, l, &n, &k, err) != 0)
                return -1;
            if (k < 0)
                return irid_fail_code(err, IRID_E_PHYSICS, "%s: medium %d has k = %g < 0 at %g nm (a gain medium)",
                                 s->name, mi, k, l);
            if (mi == 0 && k != 0)
                return irid_fail_code(err, IRID_E_PHYSICS, "%s: the ambient medium absorbs (k = %g at %g nm); it "
                                      "must be lossless",
                                 s->name, k, l);
            if (!(n > 0))
                return irid_fail_code(err, IRID_E_PHYSICS, "%s: medium %d has n = %g at %g nm", s->name, mi, n, l);
        }
        if (l >= lmax)
            break;
    }
    return 0;
}

int irid_stack_absorbs(const irid_stack *s, double lmin, double lmax)
{
    for (int i = 0; i < s->nmaterials; i++) {
        const irid_material *m = &s->materials[i];
        switch (m->kind) {
        case IRID_MAT_CONSTANT:
        case IRID_MAT_CAUCHY:
            if (m->k > 0 || (m->k_decay > 0 && m->k_amp > 0))
                return 1;
            break;
        case IRID_MAT_SELLMEIER:
            break;
        case IRID_MAT_TABLE:
            for (int r = 0; r < m->ntab; r++)
                if (m->tab[3 * r + 2] > 0 && m->tab[3 * r] >= lmin - 100 &&
                    m->tab[3 * r] <= lmax + 100)
                    return 1;
            break;
        }
    }
    return 0;
}

int irid_stack_disperses(const irid_stack *s)
{
    for (int i = 0; i < s->nmaterials; i++)
        if (!irid_material_is_constant(&s->materials[i]))
            return 1;
    return 0;
}

void irid_stack_free(irid_stack *s)
{
    for (int i = 0; i < s->nmaterials; i++)
        irid_material_free(&s->materials[i]);
    free(s->materials);
    s->materials = NULL;
    free(s->media);
    s->media = NULL;
    s->nmedia = 0;
    s->nmaterials = 0;
}
