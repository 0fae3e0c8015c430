/* irid: patches.c -- Bezier patch models: loaders, device buffers,
 * synthetic test models, CSV query files.
 *
 * .bpt (the Utah teapot format): the first line is the patch count; then,
 * per patch, a line "du dv" followed by (du+1)(dv+1) lines "x y z", row by
 * row (for i in 0..du, for j in 0..dv).  Blank lines are ignored.
 *
 * JSON schema:
 *   {"patches": [
 *       {"degree": [du, dv],
 *        "points": [[x, y, z], ...]},   (du+1)(dv+1) points, same order
 *       ...]}
 * du and dv are integers in 1..7, coordinates finite numbers.  No other
 * keys are accepted, so that a misspelt key is an error, not a silent
 * default.  Syntax errors are reported with jansson's line and column;
 * schema errors with the line and column of the offending value (found by
 * re-scanning the text, since jansson keeps no positions) and its path,
 * e.g. "model.json:12:9: patches[1].points[4]: expected [x, y, z]".
 */
#include "geom/patches.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/fileutil.h"

#define MAX_DEGREE 7
#define MAX_PATCHES 10000000

void irid_patches_init(irid_patch_model *m) { memset(m, 0, sizeof *m); }

void irid_patches_free(irid_patch_model *m)
{
    free(m->deg);
    free(m->first);
    free(m->pts);
    memset(m, 0, sizeof *m);
}

int irid_patches_add(irid_patch_model *m, int du, int dv, const double *pts, irid_err *err)
{
    if (du < 1 || du > MAX_DEGREE || dv < 1 || dv > MAX_DEGREE)
        return irid_fail(err, "patch degree %d x %d is outside 1..%d", du, dv, MAX_DEGREE);
    int n = (du + 1) * (dv + 1);
    for (int k = 0; k < 3 * n; k++)
        if (!isfinite(pts[k]) || fabs(pts[k]) > 1e30)
            return irid_fail(err, "control point %d is not finite", k / 3);
    if (m->count >= MAX_PATCHES)
        return irid_fail(err, "too many patches (at most %d)", MAX_PATCHES);
    if (m->count == m->cap_patches) {
        int cap = m->cap_patches ? 2 * m->cap_patches : 16;
        int *deg = realloc(m->deg, sizeof(int) * 2 * (size_t)cap);
        if (!deg)
            return irid_fail(err, "out of memory");
        m->deg = deg;
        int *first = realloc(m->first, sizeof(int) * (size_t)cap);
        if (!first)
            return irid_fail(err, "out of memory");
        m->first = first;
        m->cap_patches = cap;
    }
    if (m->npts + n > m->cap_pts) {
        int cap = m->cap_pts ? m->cap_pts : 256;
        while (cap < m->npts + n)
            cap *= 2;
        double *p = realloc(m->pts, sizeof(double) * 3 * (size_t)cap);
        if (!p)
            return irid_fail(err, "out of memory");
        m->pts = p;
        m->cap_pts = cap;
    }
    m->deg[2 * m->count] = du;
    m->deg[2 * m->count + 1] = dv;
    m->first[m->count] = m->npts;
    memcpy(m->pts + 3 * (size_t)m->npts, pts, sizeof(double) * 3 * (size_t)n);
    m->npts += n;
    m->count++;
    return 0;
}

/* ------------------------------------------------------------------ .bpt */

typedef struct line_reader {
    const char *p;
    int line;     /* number of the line last returned */
    char buf[512];
} line_reader;

/* Next non-blank line (trimmed copy in r->buf, cut at 511 characters);
 * returns 0 at end of input. */
static int next_line(line_reader *r)
{
    while (*r->p) {
        const char *s = r->p;
        const char *e = strchr(s, '\n');
        if (!e)
            e = s + strlen(s);
        r->p = *e ? e + 1 : e;
        r->line++;
        while (s < e && isspace((unsigned char)*s))
            s++;
        const char *t = e;
        while (t > s && isspace((unsigned char)t[-1]))
            t--;
        if (t == s)
            continue;
        size_t n = (size_t)(t - s);
        if (n > sizeof r->buf - 1)
            n = sizeof r->buf - 1;
        memcpy(r->buf, s, n);
        r->buf[n] = '\0';
        return 1;
    }
    return 0;
}

/* Parse exactly `n` whitespace-separated numbers from s; on failure *col is
 * the 1-based column (within the trimmed line) of the offending token. */
static int parse_numbers(const char *s, int n, double *out, int *col)
{
    const char *p = s;
    for (int k = 0; k < n; k++) {
        while (isspace((unsigned char)*p))
            p++;
        *col = (int)(p - s) + 1;
        if (!*p)
            return -1;
        char *end;
        errno = 0;
        double v = strtod(p, &end);
        if (end == p || (*end && !isspace((unsigned char)*end)) || !isfinite(v) || errno == ERANGE)
            return -1;
        out[k] = v;
        p = end;
    }
    while (isspace((unsigned char)*p))
        p++;
    *col = (int)(p - s) + 1;
    return *p ? -1 : 0;
}

static int parse_int_token(const char *p, const char **end, long *v)
{
    char *e;
    errno = 0;
    *v = strtol(p, &e, 10);
    if (e == p || errno == ERANGE || (*e && !isspace((unsigned char)*e)))
        return -1;
    *end = e;
    return 0;
}

int irid_patches_parse_bpt(const char *text, const char *name, irid_patch_model *m, irid_err *err)
{
    line_reader r = {text, 0, {0}};
    if (!next_line(&r))
        return irid_fail(err, "%s:%d: empty file: expected the patch count", name, r.line + 1);
    long count;
    const char *end;
    if (parse_int_token(r.buf, &end, &count) != 0 || *end || count < 1 || count > MAX_PATCHES)
        return irid_fail(err, "%s:%d:1: expected the patch count (an integer in 1..%d), found '%s'",
                         name, r.line, MAX_PATCHES, r.buf);
    double pts[3 * (MAX_DEGREE + 1) * (MAX_DEGREE + 1)];
    for (long p = 0; p < count; p++) {
        if (!next_line(&r))
            return irid_fail(err, "%s:%d: unexpected end of file: expected 'du dv' of patch %ld of %ld",
                             name, r.line, p + 1, count);
        long du, dv;
        const char *e1, *e2;
        const char *s = r.buf;
        int bad = parse_int_token(s, &e1, &du) != 0;
        if (!bad) {
            while (isspace((unsigned char)*e1))
                e1++;
            bad = parse_int_token(e1, &e2, &dv) != 0;
            if (!bad) {
                while (isspace((unsigned char)*e2))
                    e2++;
                bad = *e2 != '\0';
            }
        }
        if (bad)
            return irid_fail(err, "%s:%d:1: patch %ld: expected 'du dv' (two integer degrees), found '%s'",
                             name, r.line, p + 1, r.buf);
        if (du < 1 || du > MAX_DEGREE || dv < 1 || dv > MAX_DEGREE)
            return irid_fail(err, "%s:%d:1: patch %ld: degree %ld x %ld is outside 1..%d", name, r.line,
                             p + 1, du, dv, MAX_DEGREE);
        int n = (int)((du + 1) * (dv + 1));
        for (int k = 0; k < n; k++) {
            if (!next_line(&r))
                return irid_fail(err,
                                 "%s:%d: unexpected end of file: patch %ld needs %d control points, found %d",
                                 name, r.line, p + 1, n, k);
            int col;
            if (parse_numbers(r.buf, 3, pts + 3 * k, &col) != 0)
                return irid_fail(err,
                                 "%s:%d:%d: patch %ld, control point %d of %d: expected 'x y z' "
                                 "(three finite numbers), found '%s'",
                                 name, r.line, col, p + 1, k + 1, n, r.buf);
        }
        if (irid_patches_add(m, (int)du, (int)dv, pts, err) != 0)
            return irid_fail_context(err, "%s:%d: patch %ld", name, r.line, p + 1);
    }
    if (next_line(&r))
        return irid_fail(err, "%s:%d:1: unexpected content after the last of %ld patches: '%s'", name,
                         r.line, count, r.buf);
    return 0;
}

/* ------------------------------------------------------------------ JSON */

/* One step of a path into a JSON document: an object key, or (key NULL)
 * an array index. */
typedef struct json_step {
    const char *key;
    int index;
} json_step;

static const char *jl_ws(const char *p)
{
    while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r')
        p++;
    return p;
}

static const char *jl_string_end(const char *p)
{
    p++;
    while (*p && *p != '"') {
        if (*p == '\\' && p[1])
            p++;
        p++;
    }
    return *p ? p + 1 : p;
}

/* Skip one value of text that jansson has already accepted. */
static const char *jl_skip(const char *p)
{
    p = jl_ws(p);
    if (*p == '"')
        return jl_string_end(p);
    if (*p == '{' || *p == '[') {
        int depth = 0;
        while (*p) {
            if (*p == '"') {
                p = jl_string_end(p);
                continue;
            }
            if (*p == '{' || *p == '[')
                depth++;
            else if (*p == '}' || *p == ']') {
                depth--;
                if (depth == 0)
                    return p + 1;
            }
            p++;
        }
        return p;
    }
    while (*p && *p != ',' && *p != ']' && *p != '}' && !isspace((unsigned char)*p))
        p++;
    return p;
}

/* The start of the value at path, or NULL. */
static const char *jl_locate(const char *text, const json_step *path, int n)
{
    const char *p = jl_ws(text);
    for (int s = 0; s < n; s++) {
        p = jl_ws(p);
        if (path[s].key) {
            if (*p != '{')
                return NULL;
            p++;
            size_t kl = strlen(path[s].key);
            for (;;) {
                p = jl_ws(p);
                if (*p != '"')
                    return NULL;
                int match = strncmp(p + 1, path[s].key, kl) == 0 && p[1 + kl] == '"';
                p = jl_ws(jl_string_end(p));
                if (*p != ':')
                    return NULL;
                p = jl_ws(p + 1);
                if (match)
                    break;
                p = jl_ws(jl_skip(p));
                if (*p != ',')
                    return NULL;
                p++;
            }
        } else {
            if (*p != '[')
                return NULL;
            p++;
            for (int i = 0;; i++) {
                p = jl_ws(p);
                if (*p == ']' || !*p)
                    return NULL;
                if (i == path[s].index)
                    break;
                p = jl_ws(jl_skip(p));
                if (*p != ',')
                    return NULL;
                p++;
            }
        }
    }
    return jl_ws(p);
}

static int json_fail_at(irid_err *err, const char *name, const char *text, const json_step *path,
                        int n, const char *fmt, ...) __attribute__((format(printf, 6, 7)));

static int json_fail_at(irid_err *err, const char *name, const char *text, const json_step *path,
                        int n, const char *fmt, ...)
{
    char where[256] = "";
    size_t w = 0;
    for (int s = 0; s < n && w < sizeof where - 24; s++) {
        if (path[s].key)
            w += (size_t)snprintf(where + w, sizeof where - w, "%s%s", s ? "." : "", path[s].key);
        else
            w += (size_t)snprintf(where + w, sizeof where - w, "[%d]", path[s].index);
    }
    int line = 1, col = 1;
    const char *at = jl_locate(text, path, n);
    if (at) {
        for (const char *p = text; p < at; p++) {
            if (*p == '\n') {
                line++;
                col = 1;
            } else {
                col++;
            }
        }
    }
    char msg[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (at)
        return irid_fail(err, "%s:%d:%d: %s: %s", name, line, col, n ? where : "document", msg);
    return irid_fail(err, "%s: %s: %s", name, n ? where : "document", msg);
}

static int json_only_keys(json_t *obj, const char *const *keys, int nkeys, const char **bad)
{
    const char *k;
    json_t *v;
    json_object_foreach(obj, k, v)
    {
        (void)v;
        int ok = 0;
        for (int i = 0; i < nkeys; i++)
            ok |= strcmp(k, keys[i]) == 0;
        if (!ok) {
            *bad = k;
            return 0;
        }
    }
    return 1;
}

int irid_patches_parse_json(const char *text, const char *name, irid_patch_model *m, irid_err *err)
{
    json_error_t je;
    json_t *root = json_loads(text, JSON_REJECT_DUPLICATES, &je);
    if (!root)
        return irid_fail(err, "%s:%d:%d: JSON syntax error: %s", name, je.line, je.column, je.text);
    int rc = -1;
    json_step path[4];
    memset(path, 0, sizeof path);
    const char *bad;
    static const char *const top_keys[] = {"patches"};
    static const char *const patch_keys[] = {"degree", "points"};
    if (!json_is_object(root)) {
        json_fail_at(err, name, text, path, 0, "expected an object {\"patches\": [...]}");
        goto done;
    }
    if (!json_only_keys(root, top_keys, 1, &bad)) {
        path[0].key = bad;
        json_fail_at(err, name, text, path, 1, "unknown key (the only key is \"patches\")");
        goto done;
    }
    json_t *arr = json_object_get(root, "patches");
    path[0].key = "patches";
    if (!json_is_array(arr) || json_array_size(arr) == 0) {
        json_fail_at(err, name, text, path, arr ? 1 : 0, "expected \"patches\": a non-empty array");
        goto done;
    }
    double pts[3 * (MAX_DEGREE + 1) * (MAX_DEGREE + 1)];
    for (size_t p = 0; p < json_array_size(arr); p++) {
        json_t *pj = json_array_get(arr, p);
        path[1].key = NULL;
        path[1].index = (int)p;
        if (!json_is_object(pj)) {
            json_fail_at(err, name, text, path, 2, "expected {\"degree\": [du, dv], \"points\": [...]}");
            goto done;
        }
        if (!json_only_keys(pj, patch_keys, 2, &bad)) {
            path[2].key = bad;
            json_fail_at(err, name, text, path, 3, "unknown key (expected \"degree\" and \"points\")");
            goto done;
        }
        json_t *dj = json_object_get(pj, "degree");
        path[2].key = "degree";
        if (!json_is_array(dj) || json_array_size(dj) != 2 || !json_is_integer(json_array_get(dj, 0)) ||
            !json_is_integer(json_array_get(dj, 1))) {
            json_fail_at(err, name, text, path, dj ? 3 : 2, "expected \"degree\": [du, dv], two integers");
            goto done;
        }
        json_int_t du = json_integer_value(json_array_get(dj, 0));
        json_int_t dv = json_integer_value(json_array_get(dj, 1));
        if (du < 1 || du > MAX_DEGREE || dv < 1 || dv > MAX_DEGREE) {
            json_fail_at(err, name, text, path, 3, "degree [%lld, %lld] is outside 1..%d", (long long)du,
                         (long long)dv, MAX_DEGREE);
            goto done;
        }
        json_t *qj = json_object_get(pj, "points");
        path[2].key = "points";
        size_t n = (size_t)((du + 1) * (dv + 1));
        if (!json_is_array(qj) || json_array_size(qj) != n) {
            json_fail_at(err, name, text, path, qj ? 3 : 2,
                         "expected \"points\": %zu points [x, y, z] for degree [%lld, %lld], found %s%zu",
                         n, (long long)du, (long long)dv, json_is_array(qj) ? "" : "no array, ",
                         json_is_array(qj) ? json_array_size(qj) : (size_t)0);
            goto done;
        }
        for (size_t k = 0; k < n; k++) {
            json_t *xj = json_array_get(qj, k);
            path[3].key = NULL;
            path[3].index = (int)k;
            int ok = json_is_array(xj) && json_array_size(xj) == 3;
            for (size_t c = 0; ok && c < 3; c++) {
                json_t *cj = json_array_get(xj, c);
                ok = json_is_number(cj) && isfinite(json_number_value(cj));
                if (ok)
                    pts[3 * k + c] = json_number_value(cj);
            }
            if (!ok) {
                json_fail_at(err, name, text, path, 4, "expected a point [x, y, z] of three finite numbers");
                goto done;
            }
        }
        if (irid_patches_add(m, (int)du, (int)dv, pts, err) != 0) {
            irid_fail_context(err, "%s: patches[%zu]", name, p);
            goto done;
        }
    }
    rc = 0;
done:
    json_decref(root);
    return rc;
}

static int ends_with(const char *s, const char *suffix)
{
    size_t a = strlen(s), b = strlen(suffix);
    if (a < b)
        return 0;
    for (size_t i = 0; i < b; i++)
        if (tolower((unsigned char)s[a - b + i]) != suffix[i])
            return 0;
    return 1;
}

int irid_patches_load(const char *path, irid_patch_model *m, irid_err *err)
{
    irid_patches_init(m);
    if (strncmp(path, "synth:", 6) == 0)
        return irid_patches_synthetic(path + 6, m, err);
    int json = ends_with(path, ".json");
    if (!json && !ends_with(path, ".bpt"))
        return irid_fail(err, "%s: unknown patch file type (expected .bpt, .json or synth:NAME)", path);
    char *text;
    if (irid_read_file(path, &text, NULL, err) != 0)
        return -1;
    int rc = json ? irid_patches_parse_json(text, path, m, err) : irid_patches_parse_bpt(text, path, m, err);
    free(text);
    if (rc != 0)
        irid_patches_free(m);
    return rc;
}

/* ------------------------------------------------------------ queries */

int irid_patches_max_degree(const irid_patch_model *m)
{
    int d = 0;
    for (int k = 0; k < 2 * m->count; k++)
        d = m->deg[k] > d ? m->deg[k] : d;
    return d;
}

int irid_patches_all_bicubic(const irid_patch_model *m)
{
    for (int k = 0; k < 2 * m->count; k++)
        if (m->deg[k] != 3)
            return 0;
    return 1;
}

void irid_patches_bounds(const irid_patch_model *m, double lo[3], double hi[3])
{
    for (int c = 0; c < 3; c++) {
        lo[c] = m->npts ? INFINITY : 0.0;
        hi[c] = m->npts ? -INFINITY : 0.0;
    }
    for (int k = 0; k < m->npts; k++)
        for (int c = 0; c < 3; c++) {
            lo[c] = fmin(lo[c], m->pts[3 * k + c]);
            hi[c] = fmax(hi[c], m->pts[3 * k + c]);
        }
}

double irid_patches_diagonal(const irid_patch_model *m)
{
    double lo[3], hi[3];
    irid_patches_bounds(m, lo, hi);
    return hypot(hypot(hi[0] - lo[0], hi[1] - lo[1]), hi[2] - lo[2]);
}

void irid_patches_round_to_float(irid_patch_model *m)
{
    for (int k = 0; k < 3 * m->npts; k++)
        m->pts[k] = (double)(float)m->pts[k];
}

int irid_patches_to_buffers(const irid_patch_model *m, irid_patch_buffers *b, irid_err *err)
{
    memset(b, 0, sizeof *b);
    b->ctrl = malloc(sizeof(float) * 3 * (size_t)(m->npts ? m->npts : 1));
    b->table = malloc(sizeof(int) * 4 * (size_t)(m->count ? m->count : 1));
    b->pbox = malloc(sizeof(float) * 6 * (size_t)(m->count ? m->count : 1));
    if (!b->ctrl || !b->table || !b->pbox) {
        irid_patch_buffers_free(b);
        return irid_fail(err, "out of memory for %d patches", m->count);
    }
    b->count = m->count;
    b->npts = m->npts;
    for (int k = 0; k < 3 * m->npts; k++)
        b->ctrl[k] = (float)m->pts[k];
    for (int p = 0; p < m->count; p++) {
        int du = m->deg[2 * p], dv = m->deg[2 * p + 1], first = m->first[p];
        b->table[4 * p] = first;
        b->table[4 * p + 1] = du;
        b->table[4 * p + 2] = dv;
        b->table[4 * p + 3] = 0;
        float *box = b->pbox + 6 * p;
        for (int c = 0; c < 3; c++) {
            box[c] = FLT_MAX;
            box[3 + c] = -FLT_MAX;
        }
        for (int k = 0; k < (du + 1) * (dv + 1); k++)
            for (int c = 0; c < 3; c++) {
                float x = b->ctrl[3 * (first + k) + c];
                box[c] = x < box[c] ? x : box[c];
                box[3 + c] = x > box[3 + c] ? x : box[3 + c];
            }
    }
    return 0;
}

void irid_patch_buffers_free(irid_patch_buffers *b)
{
    free(b->ctrl);
    free(b->table);
    free(b->pbox);
    memset(b, 0, sizeof *b);
}

size_t irid_patch_buffers_bytes(const irid_patch_buffers *b)
{
    return sizeof(float) * 3 * (size_t)b->npts + sizeof(int) * 4 * (size_t)b->count +
           sizeof(float) * 6 * (size_t)b->count;
}

/* --------------------------------------------------------- synthetic */

/* 4/3 tan(pi/8): the cubic Bezier quarter circle with the midpoint on the
 * circle (radial error below 2.8e-4). */
#define QUARTER_K 0.55228474983079340

static const double quarter[4][2] = {{1, 0}, {1, QUARTER_K}, {QUARTER_K, 1}, {0, 1}};

/* Surface of revolution about z of a cubic profile (r_j, z_j), j = 0..3,
 * over the quarter turn from +x to +y: u along the turn, v along the
 * profile. */
static int add_revolution(irid_patch_model *m, const double r[4], const double z[4], double rot,
                          int mirror, irid_err *err)
{
    double pts[48];
    double c = cos(rot), s = sin(rot);
    for (int i = 0; i < 4; i++) {
        int ii = mirror ? 3 - i : i; /* a mirrored copy runs u backwards to stay outward */
        for (int j = 0; j < 4; j++) {
            double x = r[j] * quarter[ii][0], y = r[j] * quarter[ii][1];
            double *p = pts + 3 * (i * 4 + j);
            p[0] = c * x - s * y;
            p[1] = s * x + c * y;
            p[2] = mirror ? -z[j] : z[j];
        }
    }
    return irid_patches_add(m, 3, 3, pts, err);
}

static uint64_t rng_next(uint64_t *s)
{
    /* xorshift64* (Vigna 2016) */
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return *s * 2685821657736338717ULL;
}

static double rng_unit(uint64_t *s) { return (double)(rng_next(s) >> 11) * 0x1.0p-53; }

static int make_random(irid_patch_model *m, long count, unsigned long seed, irid_err *err)
{
    if (count < 1 || count > 1000000)
        return irid_fail(err, "synth:random:P needs P in 1..1000000, not %ld", count);
    int nx = 1;
    for (int d = 1; (long)d * d <= count; d++)
        if (count % d == 0)
            nx = d;
    int ny = (int)(count / nx);
    uint64_t st = 0x9E3779B97F4A7C15ULL ^ (uint64_t)seed * 0xD1B54A32D192ED03ULL;
    if (!st)
        st = 1;
    double fx[6], fy[6], ph[6], amp[6];
    for (int k = 0; k < 6; k++) {
        fx[k] = 3.0 * rng_unit(&st) - 1.5;
        fy[k] = 3.0 * rng_unit(&st) - 1.5;
        ph[k] = 6.283185307179586 * rng_unit(&st);
        amp[k] = 0.35 / (1.0 + 0.3 * k);
    }
    double pts[48];
    for (int a = 0; a < nx; a++)
        for (int b = 0; b < ny; b++) {
            for (int i = 0; i < 4; i++)
                for (int j = 0; j < 4; j++) {
                    double x = a + i / 3.0, y = b + j / 3.0, z = 0.0;
                    for (int k = 0; k < 6; k++)
                        z += amp[k] * sin(fx[k] * x + fy[k] * y + ph[k]);
                    double *p = pts + 3 * (i * 4 + j);
                    p[0] = x;
                    p[1] = y;
                    p[2] = z;
                }
            if (irid_patches_add(m, 3, 3, pts, err) != 0)
                return -1;
        }
    return 0;
}

int irid_patches_synthetic(const char *spec, irid_patch_model *m, irid_err *err)
{
    static const double sphere_r[4] = {1, 1, QUARTER_K, 0}, sphere_z[4] = {0, QUARTER_K, 1, 1};
    double pts[3 * 64];
    if (strcmp(spec, "octant") == 0)
        return add_revolution(m, sphere_r, sphere_z, 0.0, 0, err);
    if (strcmp(spec, "sphere") == 0) {
        for (int q = 0; q < 8; q++)
            if (add_revolution(m, sphere_r, sphere_z, 1.5707963267948966 * (q % 4), q >= 4, err) != 0)
                return -1;
        return 0;
    }
    if (strcmp(spec, "bowl") == 0) {
        /* r(v) = 0.2 + v, z = r^2 (quadratic, so exact as a cubic: blossom
         * values a^2, a^2 + 2ab/3, a^2 + 4ab/3 + b^2/3, (a+b)^2) */
        static const double r[4] = {0.2, 0.2 + 1.0 / 3.0, 0.2 + 2.0 / 3.0, 1.2};
        static const double z[4] = {0.04, 0.04 + 0.4 / 3.0, 0.04 + 0.8 / 3.0 + 1.0 / 3.0, 1.44};
        return add_revolution(m, r, z, 0.0, 0, err);
    }
    if (strcmp(spec, "saddle") == 0) {
        static const double sq[4] = {1, -1.0 / 3.0, -1.0 / 3.0, 1}; /* (2t-1)^2 as a cubic */
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) {
                double *p = pts + 3 * (i * 4 + j);
                p[0] = -1.0 + 2.0 * i / 3.0;
                p[1] = -1.0 + 2.0 * j / 3.0;
                p[2] = sq[i] - sq[j];
            }
        return irid_patches_add(m, 3, 3, pts, err);
    }
    if (strcmp(spec, "flat") == 0) {
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) {
                double *p = pts + 3 * (i * 4 + j);
                p[0] = i / 3.0;
                p[1] = j / 3.0;
                p[2] = 1e-4 * sin(3.0 * i + 1.0) * cos(2.0 * j + 0.5);
            }
        return irid_patches_add(m, 3, 3, pts, err);
    }
    if (strcmp(spec, "cone") == 0) {
        /* apex (0, 0, 1) at u = 0; rows on circles of radius i/3 */
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) {
                double *p = pts + 3 * (i * 4 + j);
                p[0] = (i / 3.0) * quarter[j][0];
                p[1] = (i / 3.0) * quarter[j][1];
                p[2] = 1.0 - i / 3.0;
            }
        return irid_patches_add(m, 3, 3, pts, err);
    }
    if (strcmp(spec, "curved") == 0) {
        /* a U turn of width 0.3 along u, swept and flared along v */
        static const double cu[4][2] = {{0, 0}, {1, 0}, {1, 0.3}, {0, 0.3}};
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) {
                double *p = pts + 3 * (i * 4 + j);
                double flare = 1.0 + 0.25 * j / 3.0;
                p[0] = cu[i][0] * flare;
                p[1] = cu[i][1] * flare + 0.1 * (j % 2);
                p[2] = j / 3.0 + 0.15 * ((i == 1 || i == 2) && j == 2);
            }
        return irid_patches_add(m, 3, 3, pts, err);
    }
    if (strcmp(spec, "mixed") == 0) {
        static const int degs[6][2] = {{1, 1}, {2, 5}, {7, 7}, {3, 1}, {1, 4}, {5, 2}};
        for (int q = 0; q < 6; q++) {
            int du = degs[q][0], dv = degs[q][1];
            double x0 = q % 3, y0 = q / 3;
            for (int i = 0; i <= du; i++)
                for (int j = 0; j <= dv; j++) {
                    double *p = pts + 3 * (i * (dv + 1) + j);
                    p[0] = x0 + (double)i / du;
                    p[1] = y0 + (double)j / dv;
                    p[2] = 0.3 * sin(2.1 * p[0] + 0.7) * cos(1.3 * p[1]) + 0.05 * ((i + j) % 2);
                }
            if (irid_patches_add(m, du, dv, pts, err) != 0)
                return -1;
        }
        return 0;
    }
    if (strncmp(spec, "random:", 7) == 0) {
        char *end;
        long count = strtol(spec + 7, &end, 10);
        unsigned long seed = 1;
        if (*end == ':')
            seed = strtoul(end + 1, &end, 10);
        if (*end || end == spec + 7)
            return irid_fail(err, "synth:%s: expected random:P or random:P:SEED", spec);
        return make_random(m, count, seed, err);
    }
    return irid_fail(err,
                     "synth:%s: unknown synthetic model (octant, sphere, bowl, saddle, flat, cone, "
                     "curved, mixed, random:P[:SEED])",
                     spec);
}

/* ----------------------------------------------------------- CSV files */

int irid_read_csv_rows(const char *path, int ncols, double **rows, int *nrows, irid_err *err)
{
    char *text;
    *rows = NULL;
    *nrows = 0;
    if (irid_read_file(path, &text, NULL, err) != 0)
        return -1;
    size_t cap = 1024, n = 0;
    double *out = malloc(sizeof(double) * (size_t)ncols * cap);
    if (!out) {
        free(text);
        return irid_fail(err, "%s: out of memory", path);
    }
    int line = 0, seen = 0;
    const char *p = text;
    while (*p) {
        const char *s = p, *e = strchr(p, '\n');
        if (!e)
            e = p + strlen(p);
        p = *e ? e + 1 : e;
        line++;
        const char *t = e;
        while (t > s && isspace((unsigned char)t[-1]))
            t--;
        const char *q = s;
        while (q < t && isspace((unsigned char)*q))
            q++;
        if (q == t)
            continue;
        if (n == cap) {
            cap *= 2;
            double *nb = realloc(out, sizeof(double) * (size_t)ncols * cap);
            if (!nb) {
                free(out);
                free(text);
                return irid_fail(err, "%s: out of memory", path);
            }
            out = nb;
        }
        double *row = out + (size_t)ncols * n;
        int bad = 0, col = 1;
        const char *f = s;
        for (int c = 0; c < ncols && !bad; c++) {
            while (f < t && (*f == ' ' || *f == '\t'))
                f++;
            col = (int)(f - s) + 1;
            char *end;
            errno = 0;
            double v = strtod(f, &end);
            if (end == f || end > t || !isfinite(v) || errno == ERANGE) {
                bad = 1;
                break;
            }
            const char *g = end;
            while (g < t && (*g == ' ' || *g == '\t'))
                g++;
            if (c + 1 < ncols ? (g >= t || *g != ',') : g != t) {
                col = (int)(g - s) + 1;
                bad = 1;
                break;
            }
            row[c] = v;
            f = g + 1;
        }
        if (bad) {
            /* The first non-blank line may be a header. */
            const char *h = q;
            int header = !seen && !(isdigit((unsigned char)*h) || *h == '-' || *h == '+' || *h == '.');
            seen = 1;
            if (header)
                continue;
            int len = (int)(t - s) < 80 ? (int)(t - s) : 80;
            irid_fail(err, "%s:%d:%d: expected %d comma-separated numbers, found '%.*s'", path, line, col, ncols,
                      len, s);
            free(out);
            free(text);
            return -1;
        }
        seen = 1;
        n++;
    }
    free(text);
    if (n > 100000000) {
        free(out);
        return irid_fail(err, "%s: too many rows", path);
    }
    *rows = out;
    *nrows = (int)n;
    return 0;
}
