/* irid: scene.c -- scene files: defaults, the JSON parser with positioned
 * messages, range checks, and small helpers the renderer needs.
 *
 * The schema is scenes/README.md.  Every value is read through one of the
 * getters below, which check its type and range and, on failure, report the
 * value's line and column and its path through the JSON layer
 * (base/json.h).  Every object is first checked for unknown keys, so a
 * misspelt key is an error with a suggestion, never a silent default.  The
 * parts other parsers read -- inline stacks, inline patch sets, modulation
 * chains -- are read in the scene's document at their paths, so their
 * messages point into the scene file too; all of it happens at load time,
 * and the parsed scene keeps no JSON. */
#define _DEFAULT_SOURCE /* realpath */
#define _POSIX_C_SOURCE 200809L
#include "scene/scene.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <unistd.h>
#include <jansson.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "base/fileutil.h"
#include "colour/spectrum.h"

#define PATH_CAP IRID_JSON_PATH_CAP

/* What the parser works on; all of it borrowed. */
typedef struct ctx {
    irid_json_doc doc; /* the scene file: name and text */
    const char *dir;
    irid_err *err;
    const irid_scene_set *sets; /* the overrides applied to the JSON read */
    int nsets;
    const char *sandbox; /* irid_scene_load_sandboxed: the scene's folder, resolved (else NULL) */
} ctx;

/* ----------------------------------------------------------- overrides */

/* Room for "FILE (with --set KEY=VALUE)". */
#define DOC_NAME_CAP (IRID_SCENE_PATH_CAP + 512)

/* 1 when path is base or a value inside it (base non-empty). */
static int path_within(const char *path, const char *base)
{
    size_t n = strlen(base);
    return n && strncmp(path, base, n) == 0 &&
           (path[n] == '\0' || path[n] == '.' || path[n] == '[');
}

/* The length of the path of path's parent: path less its last step. */
static size_t parent_len(const char *path)
{
    size_t last = 0;
    for (size_t i = 0; path[i]; i++) {
        if (path[i] == '[' && path[i + 1] == '"') { /* ["key"], with JSON escapes */
            last = i;
            for (i += 2; path[i] && path[i] != '"'; i++)
                if (path[i] == '\\' && path[i + 1])
                    i++;
            if (!path[i])
                break;
        } else if (path[i] == '.' || path[i] == '[') {
            last = i;
        }
    }
    return last;
}

/* How a message about a value is reported. */
typedef enum doc_use {
    FOR_VALUE, /* a message about the value at path itself */
    FOR_PARSER /* a parser of the value (a stack, patches, a chain) reports inside it */
} doc_use;

/* The document a message about the value at `path` is reported in: the
 * scene file's, unless an override touches the value.  When one gave it
 * (its origin holds path; the last such, as it was applied last), a
 * document named by its label, without text: the value is in no file.  When
 * a parser is to read a value that holds an overridden one, a document
 * named "FILE (with --set ...)" in `name`, without text too: the parser's
 * paths may lead to values the file does not hold.  Otherwise the file's,
 * and *note is the override to name after the message (a message about a
 * value in the file that holds an overridden one, or about a sibling of
 * one, may well be caused by it), or NULL; the root holds everything and
 * gets no note. */
static const irid_json_doc *doc_for(const irid_json_doc *file, const irid_scene_set *sets, int n,
                                    const char *path, doc_use use, irid_json_doc *tmp,
                                    char *name, size_t cap, const irid_scene_set **note)
{
    *note = NULL;
    for (int i = n - 1; i >= 0; i--)
        if (path_within(path, sets[i].origin)) {
            *tmp = (irid_json_doc){sets[i].label, NULL, 0, 0};
            return tmp;
        }
    if (!path[0])
        return file;
    char parent[PATH_CAP];
    snprintf(parent, sizeof parent, "%.*s", (int)parent_len(path), path);
    for (int i = n - 1; i >= 0; i--) {
        const char *o = sets[i].origin;
        if (use == FOR_PARSER && path_within(o, path)) {
            snprintf(name, cap, "%s (with %s)", file->name, sets[i].arg);
            *tmp = (irid_json_doc){name, NULL, 0, 0};
            return tmp;
        }
        if (!*note && (path_within(o, path) || (parent[0] && path_within(o, parent))))
            *note = &sets[i];
    }
    return file;
}

/* After a failure reported in doc_for's document: an override's name is no
 * file, so the error's file becomes the scene file (no position); a note
 * names its override.  Returns -1. */
static int doc_done(const irid_json_doc *file, const irid_json_doc *doc,
                    const irid_scene_set *note, irid_err *err)
{
    if (!err)
        return -1;
    if (doc != file && strcmp(err->file, doc->name) == 0)
        irid_err_locate(err, err->code, file->name, 0, 0);
    if (note) {
        size_t l = strlen(err->msg);
        snprintf(err->msg + l, sizeof err->msg - l, " (with %s)", note->arg);
    }
    return -1;
}

/* "file:L:C: path: message" at the value of path, or at its key (doc_for's
 * forms where an override gave the value). */
static int fail_target(const ctx *c, const char *path, irid_json_target target, const char *fmt,
                       ...) __attribute__((format(printf, 4, 5)));
static int fail_target(const ctx *c, const char *path, irid_json_target target, const char *fmt,
                       ...)
{
    char msg[IRID_ERR_CAP / 2], name[DOC_NAME_CAP];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    irid_json_doc tmp;
    const irid_scene_set *note;
    const irid_json_doc *d =
        doc_for(&c->doc, c->sets, c->nsets, path, FOR_VALUE, &tmp, name, sizeof name, &note);
    irid_json_fail_at(d, c->err, path, target, "%s", msg);
    return doc_done(&c->doc, d, note, c->err);
}
#define fail(c, path, ...) fail_target(c, path, IRID_JSON_AT_VALUE, __VA_ARGS__)
#define fail_key(c, path, ...) fail_target(c, path, IRID_JSON_AT_KEY, __VA_ARGS__)

/* Paths are at most PATH_CAP; a cut path is only a worse message. */
static void sub_key(char *out, const char *base, const char *key)
{
    (void)irid_json_path_key(out, PATH_CAP, base, key);
}

static void sub_index(char *out, const char *base, size_t i)
{
    (void)irid_json_path_index(out, PATH_CAP, base, i);
}

static int expected(const ctx *c, const char *path, const char *what, const json_t *v)
{
    char buf[96];
    return fail(c, path, "expected %s, got %s", what, irid_json_describe(v, buf, sizeof buf));
}

/* ---------------------------------------------------------------- keys */

/* Every key of obj must be in `allowed` (base/json.h has the messages). */
static int check_keys(const ctx *c, json_t *obj, const char *path, const char *const *allowed,
                      const char *const *others, const char *what)
{
    const char *key = irid_json_unknown_key(obj, allowed);
    if (!key)
        return 0;
    char kp[PATH_CAP], name[DOC_NAME_CAP];
    sub_key(kp, path, key);
    irid_json_doc tmp;
    const irid_scene_set *note;
    const irid_json_doc *d =
        doc_for(&c->doc, c->sets, c->nsets, kp, FOR_VALUE, &tmp, name, sizeof name, &note);
    irid_json_check_keys(d, c->err, obj, path, allowed, others, what);
    return doc_done(&c->doc, d, note, c->err);
}

static int need_object(const ctx *c, json_t *v, const char *path, const char *what)
{
    if (json_is_object(v))
        return 0;
    return expected(c, path, what, v);
}

/* -------------------------------------------------------------- values */

typedef struct range {
    double lo, hi;      /* -INFINITY / INFINITY: unbounded */
    int lo_open, hi_open;
} range;

static const range ANY = {-INFINITY, INFINITY, 1, 1};
static const range NONNEG = {0, INFINITY, 0, 1};
static const range POSITIVE = {0, INFINITY, 1, 1};
static const range UNIT = {0, 1, 0, 0};

static int in_range(double x, range r)
{
    if (!isfinite(x))
        return 0;
    if (r.lo_open ? !(x > r.lo) : !(x >= r.lo))
        return 0;
    if (r.hi_open ? !(x < r.hi) : !(x <= r.hi))
        return 0;
    return 1;
}

static void range_text(range r, char *out, size_t cap)
{
    if (isinf(r.lo) && isinf(r.hi))
        snprintf(out, cap, "finite");
    else if (isinf(r.hi))
        snprintf(out, cap, "%s %g", r.lo_open ? ">" : ">=", r.lo);
    else if (isinf(r.lo))
        snprintf(out, cap, "%s %g", r.hi_open ? "<" : "<=", r.hi);
    else
        snprintf(out, cap, "in %c%g, %g%c", r.lo_open ? '(' : '[', r.lo, r.hi,
                 r.hi_open ? ')' : ']');
}

static int check_number(const ctx *c, json_t *v, const char *path, range r, double *out)
{
    if (!json_is_number(v))
        return expected(c, path, "a number", v);
    double x = json_number_value(v);
    if (!in_range(x, r)) {
        char t[96];
        range_text(r, t, sizeof t);
        fail(c, path, "%.17g is out of range: must be %s", x, t);
        c->err->code = IRID_E_RANGE;
        return -1;
    }
    *out = x;
    return 0;
}

/* obj's member key (NULL when absent), its path in p. */
static json_t *member(json_t *obj, const char *path, const char *key, char p[PATH_CAP])
{
    sub_key(p, path, key);
    return json_object_get(obj, key);
}

/* Optional number: 0 (absent, *out keeps its default), 1 (read) or -1. */
static int get_number(const ctx *c, json_t *obj, const char *path, const char *key, range r,
                      double *out)
{
    char p[PATH_CAP];
    json_t *v = member(obj, path, key, p);
    return !v ? 0 : check_number(c, v, p, r, out) == 0 ? 1 : -1;
}

/* An integer: a JSON integer, or a number with an integral value (1e3). */
static int check_int(const ctx *c, json_t *v, const char *path, long long lo, long long hi,
                     long long *out)
{
    long long x;
    if (json_is_integer(v)) {
        x = (long long)json_integer_value(v);
    } else if (json_is_real(v) && json_real_value(v) == floor(json_real_value(v)) &&
               fabs(json_real_value(v)) < 9e15) {
        x = (long long)json_real_value(v);
    } else {
        return expected(c, path, "an integer", v);
    }
    if (x < lo || x > hi) {
        fail(c, path, "%lld is out of range: must be in %lld..%lld", x, lo, hi);
        c->err->code = IRID_E_RANGE;
        return -1;
    }
    *out = x;
    return 0;
}

static int get_int(const ctx *c, json_t *obj, const char *path, const char *key, long long lo,
                   long long hi, int *out)
{
    json_t *v = json_object_get(obj, key);
    if (!v)
        return 0;
    char p[PATH_CAP];
    sub_key(p, path, key);
    long long x;
    if (check_int(c, v, p, lo, hi, &x) != 0)
        return -1;
    *out = (int)x;
    return 1;
}

static int get_bool(const ctx *c, json_t *obj, const char *path, const char *key, int *out)
{
    json_t *v = json_object_get(obj, key);
    if (!v)
        return 0;
    char p[PATH_CAP];
    sub_key(p, path, key);
    if (!json_is_boolean(v))
        return expected(c, p, "true or false", v);
    *out = json_is_true(v);
    return 1;
}

static int check_vec3(const ctx *c, json_t *v, const char *path, double out[3])
{
    if (!json_is_array(v) || json_array_size(v) != 3)
        return expected(c, path, "[x, y, z]", v);
    for (size_t i = 0; i < 3; i++) {
        char p[PATH_CAP];
        sub_index(p, path, i);
        if (check_number(c, json_array_get(v, i), p, ANY, &out[i]) != 0)
            return -1;
    }
    return 0;
}

static int get_vec3(const ctx *c, json_t *obj, const char *path, const char *key, double out[3])
{
    char p[PATH_CAP];
    json_t *v = member(obj, path, key, p);
    return !v ? 0 : check_vec3(c, v, p, out) == 0 ? 1 : -1;
}

static double norm3(const double v[3]) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/* A direction: [x, y, z], not zero, normalised. */
static int get_dir3(const ctx *c, json_t *obj, const char *path, const char *key, double out[3])
{
    double v[3];
    int r = get_vec3(c, obj, path, key, v);
    if (r <= 0)
        return r;
    double n = norm3(v);
    if (!(n > 0) || !isfinite(n)) {
        char p[PATH_CAP];
        sub_key(p, path, key);
        return fail(c, p, "a direction must not be [0, 0, 0]");
    }
    for (int i = 0; i < 3; i++)
        out[i] = v[i] / n;
    return 1;
}

/* One of names, by string; *out is the index.  `what` names the choice in
 * the message ("unknown base type \"metal\""). */
static int get_enum(const ctx *c, json_t *obj, const char *path, const char *key,
                    const char *const *names, const char *what, int *out)
{
    json_t *v = json_object_get(obj, key);
    if (!v)
        return 0;
    char p[PATH_CAP], list[256];
    sub_key(p, path, key);
    irid_json_join_names(names, list, sizeof list);
    if (!json_is_string(v)) {
        char buf[96];
        return fail(c, p, "expected a string (%s), got %s", list, irid_json_describe(v, buf, sizeof buf));
    }
    for (int i = 0; names[i]; i++)
        if (strcmp(json_string_value(v), names[i]) == 0) {
            *out = i;
            return 1;
        }
    const char *s = irid_json_suggest(json_string_value(v), names);
    if (s)
        return fail(c, p, "unknown %s \"%s\" (did you mean \"%s\"? expected %s)", what,
                    json_string_value(v), s, list);
    return fail(c, p, "unknown %s \"%s\" (expected %s)", what, json_string_value(v), list);
}

/* -------------------------------------------------------------- files */

static void resolve(const char *dir, const char *p, char *out, size_t cap)
{
    if (p[0] == '/' || !dir || !dir[0])
        snprintf(out, cap, "%s", p);
    else
        snprintf(out, cap, "%s/%s", dir, p);
}

/* --sandbox: `file` (the scene's `given` at key `path`, resolved against
 * its folder) must lie inside c->sandbox after resolving "..", "." and
 * symbolic links (realpath); checked before the file is opened. */
static int sandboxed(const ctx *c, const char *path, const char *given, const char *file)
{
    if (!c->sandbox)
        return 0;
    char real[PATH_MAX];
    if (!realpath(file, real))
        return fail(c, path, "\"%s\": cannot resolve %s (%s); --sandbox takes only files inside "
                             "the scene's folder %s", given, file, strerror(errno), c->sandbox);
    size_t n = strlen(c->sandbox);
    int inside = strncmp(real, c->sandbox, n) == 0 &&
                 (real[n] == '/' || (n == 1 && c->sandbox[0] == '/'));
    if (!inside)
        return fail(c, path, "\"%s\" resolves to %s, outside the scene's folder %s (refused by "
                             "--sandbox)", given, real, c->sandbox);
    return 0;
}

/* --sandbox: every "table" file named in the stack JSON v (at path; its
 * relative names resolve against dir) must be inside the sandbox. */
static int sandboxed_tables(const ctx *c, json_t *v, const char *path, const char *dir)
{
    if (!c->sandbox)
        return 0;
    char sub[PATH_CAP];
    if (json_is_object(v)) {
        const char *key;
        json_t *x;
        json_object_foreach(v, key, x) {
            snprintf(sub, sizeof sub, "%s%s%s", path, path[0] ? "." : "", key);
            if (strcmp(key, "table") == 0 && json_is_string(x)) {
                const char *t = json_string_value(x);
                char file[IRID_SCENE_PATH_CAP];
                resolve(dir, t, file, sizeof file);
                if (sandboxed(c, sub, t, file) != 0)
                    return -1;
            } else if (sandboxed_tables(c, x, sub, dir) != 0) {
                return -1;
            }
        }
    } else if (json_is_array(v)) {
        size_t i;
        json_t *x;
        json_array_foreach(v, i, x) {
            snprintf(sub, sizeof sub, "%s[%zu]", path, i);
            if (sandboxed_tables(c, x, sub, dir) != 0)
                return -1;
        }
    }
    return 0;
}

/* --sandbox: the tables of the stack file `file` (named at path), before
 * the stack loader opens them.  A file that is not JSON is left to the
 * loader (its message quotes none of it). */
static int sandboxed_stack_file(const ctx *c, const char *path, const char *file)
{
    if (!c->sandbox)
        return 0;
    json_error_t je;
    json_t *root = json_load_file(file, 0, &je);
    if (!root)
        return 0;
    char dir[IRID_SCENE_PATH_CAP], where[PATH_CAP];
    snprintf(dir, sizeof dir, "%s", file);
    char *slash = strrchr(dir, '/');
    if (slash)
        *(slash == dir ? slash + 1 : slash) = '\0';
    else
        dir[0] = '\0';
    snprintf(where, sizeof where, "%s (stack file %s)", path, file);
    int rc = sandboxed_tables(c, root, where, dir);
    json_decref(root);
    return rc;
}

/* A regular file we can open for reading; why not in *why. */
static int readable(const char *file, const char **why)
{
    struct stat st;
    if (stat(file, &st) != 0) {
        *why = strerror(errno);
        return 0;
    }
    if (S_ISDIR(st.st_mode)) {
        *why = "it is a directory";
        return 0;
    }
    if (!S_ISREG(st.st_mode)) { /* a FIFO or a device would block or never end */
        *why = "it is not a regular file";
        return 0;
    }
    int fd = open(file, O_RDONLY | O_NONBLOCK);
    if (fd < 0) {
        *why = strerror(errno);
        return 0;
    }
    close(fd);
    return 1;
}

/* "file:L:C: path: " in front of err->msg.  Returns -1. */
static int context_at(const ctx *c, const char *path)
{
    char name[DOC_NAME_CAP];
    irid_json_doc tmp;
    const irid_scene_set *note;
    const irid_json_doc *d =
        doc_for(&c->doc, c->sets, c->nsets, path, FOR_VALUE, &tmp, name, sizeof name, &note);
    irid_json_context_at(d, c->err, path);
    return doc_done(&c->doc, d, note, c->err);
}

/* The document to hand a parser of the value at path (doc_for's). */
#define SUB_DOC(c, path, tmp, name, note) \
    doc_for(&(c)->doc, (c)->sets, (c)->nsets, path, FOR_PARSER, &(tmp), name, sizeof name, &(note))

/* ------------------------------------------------------------- spectra */

double irid_scene_spectrum_eval(const irid_scene_spectrum *s, double l_nm)
{
    switch (s->kind) {
    case IRID_SPECTRUM_D65: return irid_d65(l_nm) / irid_d65(560.0);
    case IRID_SPECTRUM_BLACKBODY: return irid_planck_relative(l_nm, s->value) / 100.0;
    case IRID_SPECTRUM_CONSTANT: return s->value;
    }
    return 0.0;
}

typedef enum spectrum_use { FOR_LIGHT, FOR_ALBEDO } spectrum_use;

static int parse_spectrum(const ctx *c, json_t *v, const char *path, spectrum_use use,
                          irid_scene_spectrum *out)
{
    static const char *const keys[] = {"blackbody", "constant", NULL};
    const char *forms = use == FOR_ALBEDO ? "{\"constant\": v} with v in [0, 1]"
                                          : "\"d65\", {\"blackbody\": K} or {\"constant\": v}";
    if (json_is_string(v)) {
        if (strcmp(json_string_value(v), "d65") != 0 && strcmp(json_string_value(v), "D65") != 0)
            return fail(c, path, "unknown spectrum \"%s\" (expected %s)", json_string_value(v),
                        forms);
        if (use == FOR_ALBEDO)
            return fail(c, path, "an albedo is a reflectance, not an illuminant: expected %s",
                        forms);
        out->kind = IRID_SPECTRUM_D65;
        out->value = 0;
        return 0;
    }
    if (!json_is_object(v))
        return expected(c, path, forms, v);
    if (check_keys(c, v, path, keys, NULL, "a spectrum") != 0)
        return -1;
    if (json_object_size(v) != 1)
        return fail(c, path, "a spectrum is exactly one of %s", forms);
    char p[PATH_CAP];
    if (json_object_get(v, "blackbody")) {
        sub_key(p, path, "blackbody");
        if (use == FOR_ALBEDO)
            return fail(c, p, "an albedo is a reflectance, not an illuminant: expected %s", forms);
        static const range kelvin = {100, 1e6, 0, 0};
        out->kind = IRID_SPECTRUM_BLACKBODY;
        return check_number(c, json_object_get(v, "blackbody"), p, kelvin, &out->value);
    }
    sub_key(p, path, "constant");
    out->kind = IRID_SPECTRUM_CONSTANT;
    return check_number(c, json_object_get(v, "constant"), p, use == FOR_ALBEDO ? UNIT : NONNEG,
                        &out->value);
}

static int get_spectrum(const ctx *c, json_t *obj, const char *path, const char *key,
                        spectrum_use use, irid_scene_spectrum *out)
{
    char p[PATH_CAP];
    json_t *v = member(obj, path, key, p);
    return !v ? 0 : parse_spectrum(c, v, p, use, out) == 0 ? 1 : -1;
}

/* --------------------------------------------------------------- camera */

static int parse_camera(const ctx *c, json_t *v, irid_scene_camera *cam)
{
    static const char *const keys[] = {"from", "at", "up", "fov_deg", "width", "height",
                                       "comment", NULL};
    const char *path = "camera";
    if (need_object(c, v, path, "an object") != 0 || check_keys(c, v, path, keys, NULL, "") != 0)
        return -1;
    static const range fov = {0, 180, 1, 1};
    if (get_vec3(c, v, path, "from", cam->from) < 0 || get_vec3(c, v, path, "at", cam->at) < 0 ||
        get_dir3(c, v, path, "up", cam->up) < 0 ||
        get_number(c, v, path, "fov_deg", fov, &cam->fov_deg) < 0 ||
        get_int(c, v, path, "width", 1, IRID_SCENE_MAX_SIZE, &cam->width) < 0 ||
        get_int(c, v, path, "height", 1, IRID_SCENE_MAX_SIZE, &cam->height) < 0)
        return -1;
    double view[3] = {cam->at[0] - cam->from[0], cam->at[1] - cam->from[1],
                      cam->at[2] - cam->from[2]};
    double vl = norm3(view);
    if (!(vl > 0))
        return fail(c, json_object_get(v, "at") ? "camera.at" : "camera.from",
                    "camera.at equals camera.from: the view direction is undefined");
    double cr[3] = {view[1] * cam->up[2] - view[2] * cam->up[1],
                    view[2] * cam->up[0] - view[0] * cam->up[2],
                    view[0] * cam->up[1] - view[1] * cam->up[0]};
    if (norm3(cr) <= 1e-9 * vl)
        return fail(c, json_object_get(v, "up") ? "camera.up" : "camera",
                    "camera.up is parallel to the view direction (at - from): the camera's roll "
                    "is undefined");
    return 0;
}

/* --------------------------------------------------------------- lights */

static int parse_light(const ctx *c, json_t *v, const char *path, irid_scene_light *l)
{
    static const char *const types[] = {"point", "directional", "sphere", "rect", NULL};
    static const char *const all[] = {"type", "position", "direction", "radius", "spectrum",
                                      "intensity", "corner", "edge_u", "edge_v", "two_sided",
                                      "comment", NULL};
    static const char *const point[] = {"type", "position", "spectrum", "intensity", "comment",
                                        NULL};
    static const char *const directional[] = {"type", "direction", "spectrum", "intensity",
                                              "comment", NULL};
    static const char *const sphere[] = {"type", "position", "radius", "spectrum", "intensity",
                                         "comment", NULL};
    static const char *const rect[] = {"type", "corner", "edge_u", "edge_v", "two_sided",
                                       "spectrum", "intensity", "comment", NULL};
    static const char *const *per_type[] = {point, directional, sphere, rect};
    static const char *const what[] = {"a point light", "a directional light", "a sphere light",
                                       "a rect light"};
    if (need_object(c, v, path, "a light object {\"type\": ...}") != 0)
        return -1;
    int type = -1;
    if (!json_object_get(v, "type"))
        return fail(c, path, "missing key \"type\" (point, directional, sphere or rect)");
    if (get_enum(c, v, path, "type", types, "light type", &type) < 0)
        return -1;
    l->type = (irid_light_type)type;
    if (check_keys(c, v, path, per_type[type], all, what[type]) != 0)
        return -1;
    if (type == IRID_LIGHT_RECT) {
        static const char *const req[] = {"corner", "edge_u", "edge_v"};
        double *dst[] = {l->position, l->edge_u, l->edge_v};
        for (int k = 0; k < 3; k++) {
            if (!json_object_get(v, req[k]))
                return fail(c, path, "missing key \"%s\" (a rect light is a corner and two edges)",
                            req[k]);
            if (get_vec3(c, v, path, req[k], dst[k]) < 0)
                return -1;
        }
        const double *u = l->edge_u, *w = l->edge_v;
        double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
        if (!(norm3(n) > 1e-12 * norm3(u) * norm3(w)) || !(norm3(n) > 0) || !isfinite(norm3(n))) {
            char p[PATH_CAP];
            sub_key(p, path, "edge_v");
            return fail(c, p, "a rect light's edge_u and edge_v span no area (one is zero, or they "
                              "are parallel)");
        }
        if (get_bool(c, v, path, "two_sided", &l->two_sided) < 0)
            return -1;
    } else if (type != IRID_LIGHT_DIRECTIONAL) {
        if (!json_object_get(v, "position"))
            return fail(c, path, "missing key \"position\" (%s needs one)", what[type]);
        if (get_vec3(c, v, path, "position", l->position) < 0)
            return -1;
    } else {
        if (!json_object_get(v, "direction"))
            return fail(c, path, "missing key \"direction\" (the way the light travels)");
        if (get_dir3(c, v, path, "direction", l->direction) < 0)
            return -1;
    }
    if (type == IRID_LIGHT_SPHERE) {
        if (!json_object_get(v, "radius"))
            return fail(c, path, "missing key \"radius\" (a sphere light needs one)");
        if (get_number(c, v, path, "radius", POSITIVE, &l->radius) < 0)
            return -1;
    }
    if (get_spectrum(c, v, path, "spectrum", FOR_LIGHT, &l->spectrum) < 0 ||
        get_number(c, v, path, "intensity", NONNEG, &l->intensity) < 0)
        return -1;
    return 0;
}

static int parse_lights(const ctx *c, json_t *v, irid_scene *s)
{
    if (!json_is_array(v))
        return expected(c, "lights", "an array of lights", v);
    size_t n = json_array_size(v);
    if (n > IRID_SCENE_MAX_LIGHTS)
        return fail(c, "lights", "%zu lights: at most %d", n, IRID_SCENE_MAX_LIGHTS);
    if (n == 0)
        return 0;
    s->lights = calloc(n, sizeof *s->lights);
    if (!s->lights)
        return irid_fail_code(c->err, IRID_E_NOMEM, "%s: out of memory", c->doc.name);
    for (size_t i = 0; i < n; i++) {
        irid_scene_light *l = &s->lights[i];
        memset(l, 0, sizeof *l);
        l->spectrum.kind = IRID_SPECTRUM_D65;
        l->intensity = 1.0;
        s->nlights = (int)i + 1;
        char p[PATH_CAP];
        sub_index(p, "lights", i);
        if (parse_light(c, json_array_get(v, i), p, l) != 0)
            return -1;
    }
    return 0;
}

/* ---------------------------------------------------------- environment */

/* The keys of a sky environment (Preetham, Shirley & Smits 1999). */
static int parse_sky(const ctx *c, json_t *v, irid_scene_environment *e)
{
    const char *path = "environment";
    static const range turbidity = {1.7, 10.0, 0, 0}; /* colour/sky.h's range */
    static const range elevation = {0.0, 90.0, 0, 0};
    if (get_number(c, v, path, "turbidity", turbidity, &e->turbidity) < 0 ||
        get_number(c, v, path, "sun_elevation_deg", elevation, &e->sun_elevation_deg) < 0 ||
        get_number(c, v, path, "sun_azimuth_deg", ANY, &e->sun_azimuth_deg) < 0 ||
        get_bool(c, v, path, "sun", &e->sun) < 0 ||
        get_number(c, v, path, "ground_albedo", UNIT, &e->ground_albedo) < 0 ||
        get_dir3(c, v, path, "up", e->up) < 0)
        return -1;
    int r = get_dir3(c, v, path, "sun_direction", e->sun_direction);
    if (r < 0)
        return -1;
    if (r > 0) {
        if (json_object_get(v, "sun_elevation_deg") || json_object_get(v, "sun_azimuth_deg"))
            return fail_key(c, "environment.sun_direction",
                            "give the sun as \"sun_direction\" or as \"sun_elevation_deg\" and "
                            "\"sun_azimuth_deg\", not both");
        double up = e->sun_direction[0] * e->up[0] + e->sun_direction[1] * e->up[1] +
                    e->sun_direction[2] * e->up[2];
        if (up < 0)
            return fail(c, "environment.sun_direction",
                        "the sun is %.4g degrees below the horizon (of \"up\"): it must be at or "
                        "above it",
                        -asin(fmax(-1.0, up)) * 180.0 / 3.14159265358979323846);
        e->has_sun_direction = 1;
    }
    return 0;
}

static int parse_environment(const ctx *c, json_t *v, irid_scene_environment *e)
{
    static const char *const types[] = {"uniform", "gradient", "sky", NULL};
    static const char *const all[] = {"type", "spectrum", "zenith", "horizon", "intensity", "up",
                                      "map", "map_intensity", "turbidity", "sun_elevation_deg",
                                      "sun_azimuth_deg", "sun_direction", "sun", "ground_albedo",
                                      "comment", NULL};
    static const char *const uniform[] = {"type", "spectrum", "intensity", "up", "map",
                                          "map_intensity", "comment", NULL};
    static const char *const gradient[] = {"type", "zenith", "horizon", "intensity", "up", "map",
                                           "map_intensity", "comment", NULL};
    static const char *const sky[] = {"type", "turbidity", "sun_elevation_deg", "sun_azimuth_deg",
                                      "sun_direction", "sun", "ground_albedo", "intensity", "up",
                                      "comment", NULL};
    static const char *const *per_type[] = {uniform, gradient, sky};
    static const char *const what[] = {"a uniform environment", "a gradient environment",
                                       "a sky environment"};
    const char *path = "environment";
    if (need_object(c, v, path, "an object") != 0)
        return -1;
    e->present = 1;
    e->intensity = 1.0;
    int type = IRID_ENV_UNIFORM;
    if (get_enum(c, v, path, "type", types, "environment type", &type) < 0)
        return -1;
    e->type = (irid_env_type)type;
    if (check_keys(c, v, path, per_type[type], all, what[type]) != 0)
        return -1;
    if (type == IRID_ENV_SKY && parse_sky(c, v, e) != 0)
        return -1;
    if (get_spectrum(c, v, path, "spectrum", FOR_LIGHT, &e->spectrum) < 0 ||
        get_spectrum(c, v, path, "zenith", FOR_LIGHT, &e->zenith) < 0 ||
        get_spectrum(c, v, path, "horizon", FOR_LIGHT, &e->horizon) < 0 ||
        get_number(c, v, path, "intensity", NONNEG, &e->intensity) < 0 ||
        get_dir3(c, v, path, "up", e->up) < 0 ||
        get_number(c, v, path, "map_intensity", NONNEG, &e->map_intensity) < 0)
        return -1;
    json_t *map = json_object_get(v, "map");
    if (!map && json_object_get(v, "map_intensity"))
        return fail_key(c, "environment.map_intensity", "\"map_intensity\" needs a \"map\"");
    if (map) {
        if (!json_is_string(map))
            return expected(c, "environment.map", "a lat-long EXR file name", map);
        const char *why;
        resolve(c->dir, json_string_value(map), e->map, sizeof e->map);
        if (sandboxed(c, "environment.map", json_string_value(map), e->map) != 0)
            return -1;
        if (!irid_path_has_suffix(e->map, ".exr"))
            return fail(c, "environment.map", "\"%s\": an environment map is an OpenEXR file "
                                              "(.exr)",
                        json_string_value(map));
        if (!readable(e->map, &why))
            return fail(c, "environment.map", "cannot read \"%s\": %s", e->map, why);
        e->has_map = 1;
    }
    return 0;
}

/* ------------------------------------------------------------ transform */

static void mat_identity(double m[16])
{
    for (int i = 0; i < 16; i++)
        m[i] = (i % 5 == 0) ? 1.0 : 0.0;
}

/* out = a b (out may alias neither). */
static void mat_mul(const double a[16], const double b[16], double out[16])
{
    for (int r = 0; r < 4; r++)
        for (int k = 0; k < 4; k++) {
            double acc = 0;
            for (int j = 0; j < 4; j++)
                acc += a[4 * r + j] * b[4 * j + k];
            out[4 * r + k] = acc;
        }
}

/* Rotation by deg about the unit axis a (Rodrigues), right-handed. */
static void mat_rotation(const double a[3], double deg, double m[16])
{
    /* Exact quarter turns keep exact zeros (cos 90 degrees is not 0 in
     * double), so axis-aligned plates stay exactly axis-aligned. */
    double r = fmod(deg, 360.0);
    if (r < 0)
        r += 360.0;
    double cs, sn;
    if (r == 0) {
        cs = 1;
        sn = 0;
    } else if (r == 90) {
        cs = 0;
        sn = 1;
    } else if (r == 180) {
        cs = -1;
        sn = 0;
    } else if (r == 270) {
        cs = 0;
        sn = -1;
    } else {
        double t = r * (3.14159265358979323846 / 180.0);
        cs = cos(t);
        sn = sin(t);
    }
    double x = a[0], y = a[1], z = a[2], k = 1 - cs;
    mat_identity(m);
    m[0] = cs + x * x * k;
    m[1] = x * y * k - z * sn;
    m[2] = x * z * k + y * sn;
    m[4] = y * x * k + z * sn;
    m[5] = cs + y * y * k;
    m[6] = y * z * k - x * sn;
    m[8] = z * x * k - y * sn;
    m[9] = z * y * k + x * sn;
    m[10] = cs + z * z * k;
}

static int parse_rotation(const ctx *c, json_t *v, const char *path, double m[16])
{
    if (!json_is_array(v) || json_array_size(v) != 4)
        return expected(c, path, "a rotation [axis_x, axis_y, axis_z, degrees]", v);
    double q[4];
    for (size_t i = 0; i < 4; i++) {
        char p[PATH_CAP];
        sub_index(p, path, i);
        if (check_number(c, json_array_get(v, i), p, ANY, &q[i]) != 0)
            return -1;
    }
    double n = norm3(q);
    if (!(n > 0) || !isfinite(n))
        return fail(c, path, "the rotation axis must not be [0, 0, 0]");
    double axis[3] = {q[0] / n, q[1] / n, q[2] / n};
    mat_rotation(axis, q[3], m);
    return 0;
}

static int parse_transform(const ctx *c, json_t *v, const char *path, double m[16])
{
    static const char *const keys[] = {"translate", "scale", "rotate_deg", "comment", NULL};
    mat_identity(m);
    if (need_object(c, v, path, "an object {\"translate\", \"scale\", \"rotate_deg\"}") != 0 ||
        check_keys(c, v, path, keys, NULL, "") != 0)
        return -1;
    double t[3] = {0, 0, 0}, sc[3] = {1, 1, 1};
    if (get_vec3(c, v, path, "translate", t) < 0)
        return -1;
    json_t *js = json_object_get(v, "scale");
    char p[PATH_CAP];
    if (js) {
        sub_key(p, path, "scale");
        if (json_is_number(js)) {
            if (check_number(c, js, p, POSITIVE, &sc[0]) != 0)
                return -1;
            sc[1] = sc[2] = sc[0];
        } else if (json_is_array(js) && json_array_size(js) == 3) {
            for (size_t i = 0; i < 3; i++) {
                char q[PATH_CAP];
                sub_index(q, p, i);
                if (check_number(c, json_array_get(js, i), q, POSITIVE, &sc[i]) != 0)
                    return -1;
            }
        } else {
            return expected(c, p, "a scale factor or [sx, sy, sz]", js);
        }
    }
    /* M = T R_n ... R_1 S: scale first, then the rotations in the order
     * listed, then the translation. */
    double acc[16], tmp[16], r[16];
    mat_identity(acc);
    acc[0] = sc[0];
    acc[5] = sc[1];
    acc[10] = sc[2];
    json_t *jr = json_object_get(v, "rotate_deg");
    if (jr) {
        sub_key(p, path, "rotate_deg");
        if (json_is_array(jr) && json_array_size(jr) > 0 && json_is_array(json_array_get(jr, 0))) {
            for (size_t i = 0; i < json_array_size(jr); i++) {
                char q[PATH_CAP];
                sub_index(q, p, i);
                if (parse_rotation(c, json_array_get(jr, i), q, r) != 0)
                    return -1;
                mat_mul(r, acc, tmp);
                memcpy(acc, tmp, sizeof acc);
            }
        } else if (json_is_array(jr) && json_array_size(jr) == 0) {
            /* no rotation */
        } else {
            if (parse_rotation(c, jr, p, r) != 0)
                return -1;
            mat_mul(r, acc, tmp);
            memcpy(acc, tmp, sizeof acc);
        }
    }
    acc[3] = t[0];
    acc[7] = t[1];
    acc[11] = t[2];
    memcpy(m, acc, sizeof acc);
    return 0;
}

void irid_scene_transform_point(const double m[16], const double p[3], double out[3])
{
    double x = p[0], y = p[1], z = p[2];
    for (int r = 0; r < 3; r++)
        out[r] = m[4 * r] * x + m[4 * r + 1] * y + m[4 * r + 2] * z + m[4 * r + 3];
}

void irid_scene_transform_dir(const double m[16], const double d[3], double out[3])
{
    double x = d[0], y = d[1], z = d[2];
    for (int r = 0; r < 3; r++)
        out[r] = m[4 * r] * x + m[4 * r + 1] * y + m[4 * r + 2] * z;
}

/* ------------------------------------------------------------- material */

#define INLINE_STACK "inline stack"

static int load_stack(const ctx *c, json_t *v, const char *path, irid_scene_material *mat)
{
    irid_stack *st = &mat->stack;
    if (json_is_string(v)) {
        const char *sv = json_string_value(v);
        if (strncmp(sv, "preset:", 7) == 0) {
            if (!irid_stack_preset_json(sv + 7))
                return fail(c, path, "unknown stack preset \"%s\" (known: nacre, buprestid)",
                            sv + 7);
            snprintf(mat->stack_source, sizeof mat->stack_source, "%s", sv);
            if (irid_stack_preset(sv + 7, st, c->err) != 0)
                return context_at(c, path);
            return 0;
        }
        char file[IRID_SCENE_PATH_CAP];
        const char *why;
        resolve(c->dir, sv, file, sizeof file);
        if (sandboxed(c, path, sv, file) != 0)
            return -1;
        if (!readable(file, &why))
            return fail(c, path, "cannot read stack file \"%s\": %s%s%s%s", file, why,
                        irid_stack_preset_json(sv) ? " (a preset is written \"preset:" : "",
                        irid_stack_preset_json(sv) ? sv : "",
                        irid_stack_preset_json(sv) ? "\")" : "");
        snprintf(mat->stack_source, sizeof mat->stack_source, "%s", file);
        if (sandboxed_stack_file(c, path, file) != 0)
            return -1;
        /* The stack file's own positions, then which object's stack it was. */
        if (irid_stack_load_located(file, st, c->err) != 0)
            return context_at(c, path);
        return 0;
    }
    if (!json_is_object(v))
        return expected(c, path,
                        "a stack: \"preset:NAME\", a stack file name or an inline stack object",
                        v);
    snprintf(mat->stack_source, sizeof mat->stack_source, "inline");
    /* Read in the scene's document; relative "table" files resolve against
     * the scene's folder (an inline stack has no folder of its own). */
    char name[DOC_NAME_CAP];
    irid_json_doc tmp;
    const irid_scene_set *note;
    if (sandboxed_tables(c, v, path, c->dir) != 0)
        return -1;
    const irid_json_doc *d = SUB_DOC(c, path, tmp, name, note);
    if (irid_stack_from_json(v, d, path, c->dir, INLINE_STACK, st, c->err) != 0)
        return doc_done(&c->doc, d, note, c->err);
    return 0;
}

static int parse_base(const ctx *c, json_t *v, const char *path, irid_scene_material *mat)
{
    static const char *const types[] = {"black", "diffuse", "dielectric", NULL};
    static const char *const all[] = {"type", "albedo", "n", "comment", NULL};
    static const char *const black[] = {"type", "comment", NULL};
    static const char *const diffuse[] = {"type", "albedo", "comment", NULL};
    static const char *const dielectric[] = {"type", "n", "comment", NULL};
    static const char *const *per_type[] = {black, diffuse, dielectric};
    static const char *const what[] = {"a black base", "a diffuse base", "a dielectric base"};
    if (need_object(c, v, path, "a base {\"type\": \"diffuse\" | \"black\" | \"dielectric\"}") !=
        0)
        return -1;
    if (!json_object_get(v, "type"))
        return fail(c, path, "missing key \"type\" (diffuse, black or dielectric)");
    int type = 0;
    if (get_enum(c, v, path, "type", types, "base type", &type) < 0)
        return -1;
    mat->base.type = (irid_base_type)type;
    if (check_keys(c, v, path, per_type[type], all, what[type]) != 0)
        return -1;
    static const range index = {0, 10, 1, 0};
    if (get_spectrum(c, v, path, "albedo", FOR_ALBEDO, &mat->base.albedo) < 0 ||
        get_number(c, v, path, "n", index, &mat->base.n) < 0)
        return -1;
    return 0;
}

static int parse_material(const ctx *c, json_t *v, const char *path, irid_scene_material *mat)
{
    static const char *const keys[] = {"stack", "thicken_nm", "base", "roughness", "one_sided",
                                       "comment", NULL};
    if (need_object(c, v, path, "a material object {\"stack\": ...}") != 0 ||
        check_keys(c, v, path, keys, NULL, "") != 0)
        return -1;
    json_t *js = json_object_get(v, "stack");
    if (!js)
        return fail(c, path, "missing key \"stack\" (\"preset:NAME\", a stack file or an inline "
                             "stack)");
    char sp[PATH_CAP];
    sub_key(sp, path, "stack");
    if (load_stack(c, js, sp, mat) != 0)
        return -1;
    static const range thicken = {-1e5, 1e5, 0, 0};
    mat->base.n = 0; /* 0: take the substrate's index below */
    if (get_number(c, v, path, "thicken_nm", thicken, &mat->thicken_nm) < 0)
        return -1;
    irid_stack_thicken(&mat->stack, mat->thicken_nm);
    if (irid_stack_validate(&mat->stack, IRID_SCENE_LAMBDA_MIN_NM, IRID_SCENE_LAMBDA_MAX_NM,
                            c->err) != 0) {
        if (strncmp(c->err->msg, INLINE_STACK ": ", strlen(INLINE_STACK) + 2) == 0)
            memmove(c->err->msg, c->err->msg + strlen(INLINE_STACK) + 2,
                    strlen(c->err->msg + strlen(INLINE_STACK) + 2) + 1);
        return context_at(c, sp);
    }
    json_t *jb = json_object_get(v, "base");
    if (jb) {
        char bp[PATH_CAP];
        sub_key(bp, path, "base");
        if (parse_base(c, jb, bp, mat) != 0)
            return -1;
    }
    if (mat->base.n == 0) {
        double n, k;
        if (irid_stack_nk(&mat->stack, mat->stack.nmedia - 1, 560.0, &n, &k, c->err) != 0)
            return context_at(c, sp);
        mat->base.n = n;
    }
    if (get_number(c, v, path, "roughness", UNIT, &mat->roughness) < 0 ||
        get_bool(c, v, path, "one_sided", &mat->one_sided) < 0)
        return -1;
    return 0;
}

/* --------------------------------------------------------- hypertexture */

static int get_chain(const ctx *c, json_t *obj, const char *path, const char *key,
                     irid_scene_chain *out)
{
    json_t *v = json_object_get(obj, key);
    if (!v)
        return 0;
    sub_key(out->path, path, key);
    if (json_is_null(v))
        return fail(c, out->path, "a modulation chain cannot be null (leave the key out for "
                                  "none; see docs/modulation.md)");
    return 1; /* parsed by parse_chains once the rest of the scene has */
}

/* Parse the chain v that get_chain found (at out->path). */
static int parse_chain(const ctx *c, json_t *v, irid_scene_chain *out)
{
    if (!v || !out->path[0])
        return 0;
    char name[DOC_NAME_CAP];
    irid_json_doc tmp;
    const irid_scene_set *note;
    const irid_json_doc *d = SUB_DOC(c, out->path, tmp, name, note);
    if (irid_mod_parse_in(v, d, out->path, &out->chain, c->err) != 0)
        return doc_done(&c->doc, d, note, c->err);
    return 0;
}

/* Every object's modulation chains, parsed in the scene's document: their
 * errors come at load time with the scene file's positions, after every
 * other error of the scene (as when the renderer parsed them), in the
 * renderer's order: thickness, index, shape. */
static int parse_chains(const ctx *c, json_t *root, irid_scene *s)
{
    json_t *objects = json_object_get(root, "objects");
    for (int i = 0; i < s->nobjects; i++) {
        irid_scene_object *o = &s->objects[i];
        json_t *jo = json_array_get(objects, (size_t)i);
        json_t *jf = json_object_get(jo, "film"), *jh = json_object_get(jo, "hypertexture");
        json_t *jt = json_object_get(jf, "thickness"), *jn = json_object_get(jf, "index");
        for (int k = 0; k < o->film.nthickness; k++)
            if (parse_chain(c, json_object_get(json_array_get(jt, (size_t)k), "chain"),
                            &o->film.thickness[k].chain) != 0)
                return -1;
        for (int k = 0; k < o->film.nindex; k++)
            if (parse_chain(c, json_object_get(json_array_get(jn, (size_t)k), "chain"),
                            &o->film.index[k].chain) != 0)
                return -1;
        if (parse_chain(c, json_object_get(jh, "shape"), &o->hypertexture.shape) != 0)
            return -1;
    }
    return 0;
}

static int parse_hypertexture(const ctx *c, json_t *v, const char *path,
                              irid_scene_hypertexture *h)
{
    static const char *const keys[] = {"softness", "density", "threshold", "shape", "comment",
                                       NULL};
    static const char *const densities[] = {"quadratic", "linear", NULL};
    if (need_object(c, v, path, "an object {\"softness\": s, ...}") != 0 ||
        check_keys(c, v, path, keys, NULL, "") != 0)
        return -1;
    if (!json_object_get(v, "softness"))
        return fail(c, path, "missing key \"softness\" (the thickness s of the soft region, in "
                             "scene units)");
    static const range threshold = {0, 1, 0, 1};
    int d = IRID_DENSITY_QUADRATIC;
    if (get_number(c, v, path, "softness", POSITIVE, &h->softness) < 0 ||
        get_enum(c, v, path, "density", densities, "density", &d) < 0 ||
        get_number(c, v, path, "threshold", threshold, &h->threshold) < 0 ||
        get_chain(c, v, path, "shape", &h->shape) < 0)
        return -1;
    h->density = (irid_density_kind)d;
    h->enabled = 1;
    return 0;
}

/* ----------------------------------------------------------------- film */

static int cmp_int(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

/* The films a "layers" selector picks: "all", "material:NAME" or a list of
 * medium numbers 1..N. */
static int parse_selector(const ctx *c, json_t *v, const char *path, const irid_stack *st,
                          irid_scene_film_mod *mod)
{
    int nfilms = irid_stack_layers(st);
    if (nfilms <= 0)
        return fail(c, path, "the stack has no films to modulate (a bare interface)");
    mod->media = malloc(sizeof(int) * (size_t)nfilms);
    if (!mod->media)
        return irid_fail_code(c->err, IRID_E_NOMEM, "%s: out of memory", c->doc.name);
    mod->nmedia = 0;
    if (!v || (json_is_string(v) && strcmp(json_string_value(v), "all") == 0)) {
        for (int j = 1; j <= nfilms; j++)
            mod->media[mod->nmedia++] = j;
        return 0;
    }
    if (json_is_string(v) && strncmp(json_string_value(v), "material:", 9) == 0) {
        const char *name = json_string_value(v) + 9;
        for (int j = 1; j <= nfilms; j++)
            if (strcmp(st->materials[st->media[j].material].name, name) == 0)
                mod->media[mod->nmedia++] = j;
        if (mod->nmedia == 0) {
            char list[512];
            size_t w = 0;
            list[0] = '\0';
            for (int i = 0; i < st->nmaterials && w < sizeof list; i++) {
                int used = 0;
                for (int j = 1; j <= nfilms; j++)
                    used |= st->media[j].material == i;
                if (used)
                    w += (size_t)snprintf(list + w, sizeof list - w, "%s%s", w ? ", " : "",
                                          st->materials[i].name);
            }
            return fail(c, path, "no film of the stack is made of \"%s\" (its films are made of "
                                 "%s)",
                        name, list);
        }
        return 0;
    }
    if (json_is_string(v))
        return fail(c, path, "unknown layer selector \"%s\" (expected \"all\", \"material:NAME\" "
                             "or a list of film numbers 1..%d)",
                    json_string_value(v), nfilms);
    if (!json_is_array(v) || json_array_size(v) == 0)
        return expected(c, path,
                        "\"all\", \"material:NAME\" or a non-empty list of film numbers", v);
    if (json_array_size(v) > (size_t)nfilms)
        return fail(c, path, "%zu film numbers for a stack of %d films", json_array_size(v),
                    nfilms);
    for (size_t i = 0; i < json_array_size(v); i++) {
        char p[PATH_CAP];
        sub_index(p, path, i);
        long long j;
        if (check_int(c, json_array_get(v, i), p, LLONG_MIN, LLONG_MAX, &j) != 0)
            return -1;
        if (j < 1 || j > nfilms)
            return fail(c, p, "there is no film %lld: the stack's films are numbered 1..%d from "
                              "the ambient side (the paper's j)",
                        j, nfilms);
        for (int k = 0; k < mod->nmedia; k++)
            if (mod->media[k] == (int)j)
                return fail(c, p, "film %lld is listed twice", j);
        mod->media[mod->nmedia++] = (int)j;
    }
    qsort(mod->media, (size_t)mod->nmedia, sizeof(int), cmp_int);
    return 0;
}

static int parse_film_list(const ctx *c, json_t *v, const char *path, const irid_stack *st,
                           irid_scene_film_mod **out, int *nout)
{
    static const char *const keys[] = {"layers", "chain", "comment", NULL};
    if (!json_is_array(v))
        return expected(c, path, "an array of {\"layers\": ..., \"chain\": ...}", v);
    size_t n = json_array_size(v);
    if (n == 0)
        return 0;
    *out = calloc(n, sizeof **out);
    if (!*out)
        return irid_fail_code(c->err, IRID_E_NOMEM, "%s: out of memory", c->doc.name);
    for (size_t i = 0; i < n; i++) {
        irid_scene_film_mod *mod = &(*out)[i];
        *nout = (int)i + 1;
        char p[PATH_CAP], lp[PATH_CAP];
        sub_index(p, path, i);
        json_t *e = json_array_get(v, i);
        if (need_object(c, e, p, "an object {\"layers\": ..., \"chain\": ...}") != 0 ||
            check_keys(c, e, p, keys, NULL, "") != 0)
            return -1;
        if (!json_object_get(e, "chain"))
            return fail(c, p, "missing key \"chain\" (the modulation, docs/modulation.md)");
        sub_key(lp, p, "layers");
        if (parse_selector(c, json_object_get(e, "layers"), json_object_get(e, "layers") ? lp : p,
                           st, mod) != 0 ||
            get_chain(c, e, p, "chain", &mod->chain) < 0)
            return -1;
        /* One chain per film and quantity: two would leave their order
         * (compose? add?) to guesswork. */
        for (size_t k = 0; k < i; k++)
            for (int a = 0; a < mod->nmedia; a++)
                for (int b = 0; b < (*out)[k].nmedia; b++)
                    if (mod->media[a] == (*out)[k].media[b]) {
                        char kp[PATH_CAP];
                        sub_index(kp, path, k);
                        return fail(c, json_object_get(e, "layers") ? lp : p,
                                    "film %d is already modulated by %s", mod->media[a], kp);
                    }
    }
    return 0;
}

static int parse_film(const ctx *c, json_t *v, const char *path, const irid_stack *st,
                      irid_scene_film *f)
{
    static const char *const keys[] = {"thickness", "index", "comment", NULL};
    if (need_object(c, v, path, "an object {\"thickness\": [...], \"index\": [...]}") != 0 ||
        check_keys(c, v, path, keys, NULL, "") != 0)
        return -1;
    char p[PATH_CAP];
    json_t *t = json_object_get(v, "thickness"), *n = json_object_get(v, "index");
    if (t) {
        sub_key(p, path, "thickness");
        if (parse_film_list(c, t, p, st, &f->thickness, &f->nthickness) != 0)
            return -1;
    }
    if (n) {
        sub_key(p, path, "index");
        if (parse_film_list(c, n, p, st, &f->index, &f->nindex) != 0)
            return -1;
    }
    return 0;
}

/* -------------------------------------------------------------- objects */

static int parse_patches(const ctx *c, json_t *v, const char *path, irid_scene_object *o)
{
    if (json_is_string(v)) {
        const char *sv = json_string_value(v);
        if (strncmp(sv, "synth:", 6) == 0) {
            irid_patch_model m;
            irid_patches_init(&m);
            int rc = irid_patches_synthetic(sv + 6, &m, c->err);
            irid_patches_free(&m);
            if (rc != 0)
                return context_at(c, path);
            snprintf(o->patches_file, sizeof o->patches_file, "%s", sv);
            return 0;
        }
        resolve(c->dir, sv, o->patches_file, sizeof o->patches_file);
        if (sandboxed(c, path, sv, o->patches_file) != 0)
            return -1;
        if (!irid_path_has_suffix(sv, ".bpt") && !irid_path_has_suffix(sv, ".json"))
            return fail(c, path, "\"%s\": unknown patch file type (expected .bpt, .json or "
                                 "synth:NAME)",
                        sv);
        const char *why;
        if (!readable(o->patches_file, &why))
            return fail(c, path, "cannot read patch file \"%s\": %s", o->patches_file, why);
        return 0;
    }
    if (!json_is_object(v))
        return expected(c, path, "a patch file name or an inline {\"patches\": [...]}", v);
    /* The inline set is read now, in the scene's document (its errors come
     * with the scene's positions), and kept as a model. */
    o->patches_inline = malloc(sizeof *o->patches_inline);
    if (!o->patches_inline)
        return irid_fail_code(c->err, IRID_E_NOMEM, "%s: out of memory", c->doc.name);
    irid_patches_init(o->patches_inline);
    char name[DOC_NAME_CAP];
    irid_json_doc tmp;
    const irid_scene_set *note;
    const irid_json_doc *d = SUB_DOC(c, path, tmp, name, note);
    if (irid_patches_from_json(v, d, path, o->patches_inline, c->err) != 0)
        return doc_done(&c->doc, d, note, c->err);
    return 0;
}

static int parse_object(const ctx *c, json_t *v, const char *path, irid_scene_object *o)
{
    static const char *const keys[] = {"name", "patches", "transform", "material",
                                       "hypertexture", "film", "comment", NULL};
    if (need_object(c, v, path, "an object {\"patches\": ..., \"material\": ...}") != 0 ||
        check_keys(c, v, path, keys, NULL, "") != 0)
        return -1;
    json_t *jn = json_object_get(v, "name");
    if (jn) {
        char p[PATH_CAP];
        sub_key(p, path, "name");
        if (!json_is_string(jn))
            return expected(c, p, "a string", jn);
        snprintf(o->name, sizeof o->name, "%s", json_string_value(jn));
    }
    json_t *jp = json_object_get(v, "patches"), *jm = json_object_get(v, "material");
    if (!jp)
        return fail(c, path, "missing key \"patches\" (a .bpt or .json file, synth:NAME, or an "
                             "inline {\"patches\": [...]})");
    if (!jm)
        return fail(c, path, "missing key \"material\"");
    char p[PATH_CAP];
    sub_key(p, path, "patches");
    if (parse_patches(c, jp, p, o) != 0)
        return -1;
    json_t *jt = json_object_get(v, "transform");
    if (jt) {
        sub_key(p, path, "transform");
        if (parse_transform(c, jt, p, o->transform) != 0)
            return -1;
    }
    sub_key(p, path, "material");
    if (parse_material(c, jm, p, &o->material) != 0)
        return -1;
    json_t *jh = json_object_get(v, "hypertexture");
    if (jh) {
        sub_key(p, path, "hypertexture");
        if (parse_hypertexture(c, jh, p, &o->hypertexture) != 0)
            return -1;
    }
    json_t *jf = json_object_get(v, "film");
    if (jf) {
        sub_key(p, path, "film");
        if (parse_film(c, jf, p, &o->material.stack, &o->film) != 0)
            return -1;
    }
    return 0;
}

static void object_defaults(irid_scene_object *o, size_t i)
{
    memset(o, 0, sizeof *o);
    snprintf(o->path, sizeof o->path, "objects[%zu]", i);
    snprintf(o->name, sizeof o->name, "objects[%zu]", i);
    mat_identity(o->transform);
    o->material.base.type = IRID_BASE_BLACK;
    o->material.base.albedo.kind = IRID_SPECTRUM_CONSTANT;
    o->material.base.albedo.value = 0.8;
    o->hypertexture.density = IRID_DENSITY_QUADRATIC;
}

static int parse_objects(const ctx *c, json_t *v, irid_scene *s)
{
    if (!json_is_array(v))
        return expected(c, "objects", "an array of objects", v);
    size_t n = json_array_size(v);
    if (n == 0)
        return fail(c, "objects", "a scene needs at least one object");
    if (n > IRID_SCENE_MAX_OBJECTS)
        return fail(c, "objects", "%zu objects: at most %d", n, IRID_SCENE_MAX_OBJECTS);
    s->objects = calloc(n, sizeof *s->objects);
    if (!s->objects)
        return irid_fail_code(c->err, IRID_E_NOMEM, "%s: out of memory", c->doc.name);
    for (size_t i = 0; i < n; i++) {
        object_defaults(&s->objects[i], i);
        s->nobjects = (int)i + 1;
        if (parse_object(c, json_array_get(v, i), s->objects[i].path, &s->objects[i]) != 0)
            return -1;
    }
    return 0;
}

/* --------------------------------------------------------------- render */

static int parse_render(const ctx *c, json_t *v, irid_scene_render *r)
{
    static const char *const keys[] = {"spp", "wavelengths", "max_depth", "seed", "march",
                                       "normal", "tile", "sampler", "adaptive", "film", "branches", "split",
                                       "wavelength_sampling", "mis", "comment", NULL};
    static const char *const films[] = {"auto", "direct", NULL};
    static const char *const branches[] = {"split", "probe", "one", NULL};
    static const char *const splits[] = {"auto", "off", NULL};
    static const char *const mises[] = {"glossy", "all", "off", NULL};
    static const char *const lams[] = {"uniform", "observer", NULL};
    static const char *const adaptive_keys[] = {"error", "min_spp", "comment", NULL};
    static const char *const samplers[] = {"sobol", "independent", NULL};
    static const char *const march_keys[] = {"mode", "step", "tolerance", "max_steps",
                                             "distance", "split", "relax", "comment", NULL};
    static const char *const dists[] = {"seeded", "verified", "clip", NULL};
    static const char *const modes[] = {"lipschitz", "fixed", NULL};
    static const char *const normals[] = {"central", "one_sided", "chain", NULL};
    const char *path = "render";
    if (need_object(c, v, path, "an object") != 0 || check_keys(c, v, path, keys, NULL, "") != 0)
        return -1;
    int normal = (int)r->normal, sampler = (int)r->sampler, film = r->film_direct, branch = (int)r->branches,
        split = r->split_off, lamu = r->lam_observer, mis = r->mis;
    if (get_int(c, v, path, "spp", 1, 1 << 20, &r->spp) < 0 ||
        get_enum(c, v, path, "sampler", samplers, "sampler", &sampler) < 0 ||
        get_enum(c, v, path, "film", films, "film evaluation", &film) < 0 ||
        get_enum(c, v, path, "branches", branches, "branch sampling", &branch) < 0 ||
        get_enum(c, v, path, "split", splits, "patch splitting", &split) < 0 ||
        get_enum(c, v, path, "mis", mises, "multiple importance sampling", &mis) < 0 ||
        get_enum(c, v, path, "wavelength_sampling", lams, "wavelength sampling", &lamu) < 0 ||
        get_int(c, v, path, "wavelengths", IRID_SCENE_MIN_WAVELENGTHS,
                IRID_SCENE_MAX_WAVELENGTHS, &r->wavelengths) < 0 ||
        get_int(c, v, path, "max_depth", 1, 64, &r->max_depth) < 0 ||
        get_int(c, v, path, "tile", 1, 4096, &r->tile) < 0 ||
        get_enum(c, v, path, "normal", normals, "normal method", &normal) < 0)
        return -1;
    r->normal = (irid_normal_mode)normal;
    r->sampler = (irid_sampler)sampler;
    r->film_direct = film;
    r->branches = (irid_branches)branch;
    r->split_off = split;
    r->mis = mis;
    r->lam_observer = lamu;
    json_t *ja = json_object_get(v, "adaptive");
    if (ja) {
        const char *ap = "render.adaptive";
        if (need_object(c, ja, ap, "an object") != 0 ||
            check_keys(c, ja, ap, adaptive_keys, NULL, "") != 0 ||
            get_number(c, ja, ap, "error", NONNEG, &r->adaptive_error) < 0 ||
            get_int(c, ja, ap, "min_spp", 1, 1 << 20, &r->adaptive_min_spp) < 0)
            return -1;
    }
    json_t *js = json_object_get(v, "seed");
    if (js) {
        long long seed;
        if (check_int(c, js, "render.seed", 0, 4294967295LL, &seed) != 0)
            return -1;
        r->seed = (uint32_t)seed;
    }
    json_t *jm = json_object_get(v, "march");
    if (jm) {
        const char *mp = "render.march";
        int mode = (int)r->march_mode, dist = (int)r->march_distance;
        if (need_object(c, jm, mp, "an object") != 0 ||
            check_keys(c, jm, mp, march_keys, NULL, "") != 0 ||
            get_enum(c, jm, mp, "mode", modes, "march mode", &mode) < 0 ||
            get_number(c, jm, mp, "step", NONNEG, &r->march_step) < 0 ||
            get_number(c, jm, mp, "tolerance", NONNEG, &r->march_tolerance) < 0 ||
            get_int(c, jm, mp, "max_steps", 1, 1000000, &r->march_max_steps) < 0 ||
            get_number(c, jm, mp, "split", NONNEG, &r->march_split) < 0 ||
            get_number(c, jm, mp, "relax", NONNEG, &r->march_relax) < 0 ||
            get_enum(c, jm, mp, "distance", dists, "march distance method", &dist) < 0)
            return -1;
        r->march_mode = (irid_march_mode)mode;
        r->march_distance = (irid_march_distance)dist;
        if (r->march_relax < 1.0 || r->march_relax > 1.9)
            return fail(c, "render.march.relax",
                        "%g is out of range: must be in 1..1.9 (1: no over-relaxation; 2 or more could skip "
                        "past a surface)",
                        r->march_relax);
    }
    return 0;
}

/* ---------------------------------------------------------------- scene */

void irid_scene_defaults(irid_scene *s)
{
    memset(s, 0, sizeof *s);
    irid_scene_camera *cam = &s->camera;
    cam->from[2] = 5.0;
    cam->up[1] = 1.0;
    cam->fov_deg = 40.0;
    cam->width = 640;
    cam->height = 480;
    irid_scene_environment *e = &s->environment;
    e->type = IRID_ENV_UNIFORM;
    e->spectrum.kind = e->zenith.kind = e->horizon.kind = IRID_SPECTRUM_D65;
    e->up[1] = 1.0;
    e->intensity = 0.0; /* no environment: black; 1 once one is given */
    e->map_intensity = 1.0;
    e->turbidity = 3.0;
    e->sun_elevation_deg = 45.0;
    e->sun = 1;
    e->ground_albedo = 0.2;
    irid_scene_render *r = &s->render;
    r->spp = 16;
    r->wavelengths = 16;
    r->max_depth = 4;
    r->seed = 0;
    r->march_mode = IRID_MARCH_LIPSCHITZ;
    r->march_step = 0.0;
    r->march_tolerance = 0.0;
    r->march_split = -1.0; /* automatic */
    r->march_max_steps = 1024;
    r->march_distance = IRID_MARCH_DIST_SEEDED;
    r->march_relax = 1.6;
    r->normal = IRID_NORMAL_CHAIN;
    r->tile = 64;
    r->sampler = IRID_SAMPLER_SOBOL;
    r->adaptive_error = 0.0;
    r->adaptive_min_spp = 16;
}

static int parse_root(const ctx *c, json_t *root, irid_scene *s)
{
    static const char *const keys[] = {"camera", "lights", "environment", "objects", "render",
                                       "comment", NULL};
    if (!json_is_object(root))
        return expected(c, "", "a scene object {\"camera\": ..., \"objects\": [...]}", root);
    if (check_keys(c, root, "", keys, NULL, "") != 0)
        return -1;
    json_t *v;
    if ((v = json_object_get(root, "camera")) && parse_camera(c, v, &s->camera) != 0)
        return -1;
    if ((v = json_object_get(root, "lights")) && parse_lights(c, v, s) != 0)
        return -1;
    if ((v = json_object_get(root, "environment")) &&
        parse_environment(c, v, &s->environment) != 0)
        return -1;
    if ((v = json_object_get(root, "render")) && parse_render(c, v, &s->render) != 0)
        return -1;
    if (!(v = json_object_get(root, "objects")))
        return fail(c, "", "missing key \"objects\" (a scene needs at least one object)");
    if (parse_objects(c, v, s) != 0)
        return -1;
    return 0;
}

/* ------------------------------------------------------- applying sets */

/* s (n bytes) into out for a message: at most max bytes, cut at a character
 * boundary with "...", control characters as \xNN. */
static void shown(char *out, size_t cap, const char *s, size_t n, size_t max)
{
    size_t w = 0, keep = n;
    if (keep > max) {
        keep = max;
        while (keep > 0 && ((unsigned char)s[keep] & 0xC0) == 0x80)
            keep--;
    }
    out[0] = '\0';
    for (size_t i = 0; i < keep && w + 5 < cap; i++) {
        unsigned char ch = (unsigned char)s[i];
        if (ch < 0x20 || ch == 0x7f)
            w += (size_t)snprintf(out + w, cap - w, "\\x%02x", ch);
        else
            out[w++] = (char)ch, out[w] = '\0';
    }
    if (keep < n && w + 4 < cap)
        snprintf(out + w, cap - w, "...");
}

static char *dup_text(const char *a, const char *b, const char *c)
{
    size_t n = strlen(a) + strlen(b) + strlen(c) + 1;
    char *t = malloc(n);
    if (t)
        snprintf(t, n, "%s%s%s", a, b, c);
    return t;
}

/* Apply the overrides args[0..n-1] ("KEY=VALUE") to root, in order, and
 * keep them in s->sets. */
static int apply_sets(json_t *root, const char *const *args, int n, irid_scene *s, irid_err *err)
{
    if (n <= 0 || !json_is_object(root)) /* a root that is no object fails in parse_root */
        return 0;
    s->sets = calloc((size_t)n, sizeof *s->sets);
    if (!s->sets)
        return irid_fail_code(err, IRID_E_NOMEM, "%s: out of memory", s->file);
    for (int i = 0; i < n; i++) {
        const char *a = args[i], *eq = strchr(a, '=');
        size_t klen = eq ? (size_t)(eq - a) : strlen(a);
        irid_scene_set *st = &s->sets[s->nsets++];
        char key_shown[1024], value_shown[512], arg[1600];
        shown(key_shown, sizeof key_shown, a, klen, 200);
        shown(value_shown, sizeof value_shown, eq ? eq + 1 : "", eq ? strlen(eq + 1) : 0, 64);
        snprintf(arg, sizeof arg, "--set %s%s%s", key_shown, eq ? "=" : "", value_shown);
        st->arg = dup_text(arg, "", "");
        st->label = dup_text(s->file, ": ", arg);
        if (!st->arg || !st->label)
            return irid_fail_code(err, IRID_E_NOMEM, "%s: out of memory", s->file);
        if (!eq || klen == 0)
            return irid_fail_at(err, IRID_E_PARSE, s->file, 0, 0,
                                "%s: want KEY=VALUE, KEY a dotted path into the scene "
                                "(render.spp=64, camera.from=[0,3,5], objects.0.name=shell)",
                                st->label);
        char *key = malloc(klen + 1);
        if (!key)
            return irid_fail_code(err, IRID_E_NOMEM, "%s: out of memory", s->file);
        memcpy(key, a, klen);
        key[klen] = '\0';
        json_t *v;
        char *dump = NULL;
        int rc = irid_json_loose_value(eq + 1, &v, err);
        if (rc == 0 && !(dump = json_dumps(v, JSON_COMPACT | JSON_SORT_KEYS | JSON_ENCODE_ANY))) {
            json_decref(v);
            rc = irid_fail_code(err, IRID_E_NOMEM, "out of memory");
        }
        if (rc == 0)
            rc = irid_json_set_dotted(root, key, v, st->path, st->origin, sizeof st->path, err);
        free(key);
        if (rc == 0 && !(st->canon = dup_text(st->path, "=", dump)))
            rc = irid_fail_code(err, IRID_E_NOMEM, "out of memory");
        free(dump);
        if (rc != 0) {
            irid_fail_context(err, "%s", st->label);
            return irid_err_locate(err, err->code, s->file, 0, 0);
        }
    }
    return 0;
}

int irid_scene_parse(const char *text, const char *name, const char *dir, irid_scene *out,
                     irid_err *err)
{
    return irid_scene_parse_with(text, name, dir, NULL, 0, out, err);
}

static int parse_impl(const char *text, const char *name, const char *dir, const char *const *sets,
                      int nsets, const char *sandbox, irid_scene *out, irid_err *err);

int irid_scene_parse_with(const char *text, const char *name, const char *dir,
                          const char *const *sets, int nsets, irid_scene *out, irid_err *err)
{
    return parse_impl(text, name, dir, sets, nsets, NULL, out, err);
}

static int parse_impl(const char *text, const char *name, const char *dir, const char *const *sets,
                      int nsets, const char *sandbox, irid_scene *out, irid_err *err)
{
    irid_scene_defaults(out);
    snprintf(out->file, sizeof out->file, "%s", name);
    snprintf(out->dir, sizeof out->dir, "%s", dir ? dir : "");
    size_t len = strlen(text);
    out->text = malloc(len + 1);
    if (!out->text)
        return irid_fail_code(err, IRID_E_NOMEM, "%s: out of memory", name);
    memcpy(out->text, text, len + 1);
    out->text_len = len;
    ctx c = {{out->file, out->text, out->text_len, 1}, out->dir, err, NULL, 0, sandbox};
    json_t *root;
    if (irid_json_parse(&c.doc, "JSON syntax error: ", &root, err) != 0) {
        irid_scene_free(out);
        return -1;
    }
    if (apply_sets(root, sets, nsets, out, err) != 0) {
        json_decref(root);
        irid_scene_free(out);
        return -1;
    }
    c.sets = out->sets;
    c.nsets = out->nsets;
    int rc = parse_root(&c, root, out);
    if (rc == 0)
        rc = parse_chains(&c, root, out);
    json_decref(root); /* everything needed is parsed out of it */
    if (rc != 0 || irid_scene_validate(out, err) != 0) {
        irid_scene_free(out);
        return -1;
    }
    return 0;
}

int irid_scene_load(const char *path, irid_scene *out, irid_err *err)
{
    return irid_scene_load_with(path, NULL, 0, out, err);
}

int irid_scene_load_with(const char *path, const char *const *sets, int nsets, irid_scene *out,
                         irid_err *err)
{
    return irid_scene_load_sandboxed(path, sets, nsets, 0, out, err);
}

int irid_scene_load_sandboxed(const char *path, const char *const *sets, int nsets, int sandbox,
                              irid_scene *out, irid_err *err)
{
    char *text = NULL;
    size_t len = 0;
    irid_scene_defaults(out);
    if (irid_read_file(path, &text, &len, err) != 0)
        return -1;
    if (strlen(text) != len) {
        free(text);
        return irid_fail(err, "%s: the file contains a NUL byte; a scene is JSON text", path);
    }
    /* A UTF-8 byte order mark is not JSON, and no editor shows it as a
     * column: skip it. */
    const char *body = strncmp(text, "\xEF\xBB\xBF", 3) == 0 ? text + 3 : text;
    char dir[IRID_SCENE_PATH_CAP] = "";
    const char *slash = strrchr(path, '/');
    if (slash)
        snprintf(dir, sizeof dir, "%.*s", slash == path ? 1 : (int)(slash - path), path);
    char root[PATH_MAX];
    if (sandbox && !realpath(dir[0] ? dir : ".", root)) {
        int e = errno;
        free(text);
        return irid_fail(err, "%s: cannot resolve the scene's folder '%s' for --sandbox (%s)", path,
                         dir[0] ? dir : ".", strerror(e));
    }
    int rc = parse_impl(body, path, dir, sets, nsets, sandbox ? root : NULL, out, err);
    free(text);
    return rc;
}

static void chain_free(irid_scene_chain *ch)
{
    irid_mod_free(ch->chain);
    ch->chain = NULL;
}

static void film_list_free(irid_scene_film_mod *mods, int n)
{
    for (int i = 0; i < n; i++) {
        free(mods[i].media);
        chain_free(&mods[i].chain);
    }
    free(mods);
}

void irid_scene_free(irid_scene *s)
{
    for (int i = 0; i < s->nobjects; i++) {
        irid_scene_object *o = &s->objects[i];
        irid_stack_free(&o->material.stack);
        if (o->patches_inline)
            irid_patches_free(o->patches_inline);
        free(o->patches_inline);
        chain_free(&o->hypertexture.shape);
        film_list_free(o->film.thickness, o->film.nthickness);
        film_list_free(o->film.index, o->film.nindex);
    }
    free(s->objects);
    free(s->lights);
    free(s->text);
    for (int i = 0; i < s->nsets; i++) {
        free(s->sets[i].arg);
        free(s->sets[i].label);
        free(s->sets[i].canon);
    }
    free(s->sets);
    irid_scene_defaults(s);
}

/* ------------------------------------------------------------ validate */

int irid_scene_validate(const irid_scene *s, irid_err *err)
{
    const char *f = s->file;
    const irid_scene_camera *cam = &s->camera;
    const irid_scene_render *r = &s->render;
    if (cam->width < 1 || cam->width > IRID_SCENE_MAX_SIZE)
        return irid_fail(err, "%s: camera.width = %d is out of range: must be in 1..%d", f,
                         cam->width, IRID_SCENE_MAX_SIZE);
    if (cam->height < 1 || cam->height > IRID_SCENE_MAX_SIZE)
        return irid_fail(err, "%s: camera.height = %d is out of range: must be in 1..%d", f,
                         cam->height, IRID_SCENE_MAX_SIZE);
    if (!(cam->fov_deg > 0 && cam->fov_deg < 180))
        return irid_fail(err, "%s: camera.fov_deg = %g is out of range: must be in (0, 180)", f,
                         cam->fov_deg);
    if (r->spp < 1 || r->spp > (1 << 20))
        return irid_fail(err, "%s: render.spp = %d is out of range: must be in 1..%d", f, r->spp,
                         1 << 20);
    if (r->wavelengths < IRID_SCENE_MIN_WAVELENGTHS || r->wavelengths > IRID_SCENE_MAX_WAVELENGTHS)
        return irid_fail(err, "%s: render.wavelengths = %d is out of range: must be in %d..%d", f,
                         r->wavelengths, IRID_SCENE_MIN_WAVELENGTHS, IRID_SCENE_MAX_WAVELENGTHS);
    if (r->max_depth < 1 || r->max_depth > 64)
        return irid_fail(err, "%s: render.max_depth = %d is out of range: must be in 1..64", f,
                         r->max_depth);
    if (r->tile < 1 || r->tile > 4096)
        return irid_fail(err, "%s: render.tile = %d is out of range: must be in 1..4096", f,
                         r->tile);
    if (r->march_max_steps < 1 || r->march_max_steps > 1000000)
        return irid_fail(err, "%s: render.march.max_steps = %d is out of range: must be in "
                              "1..1000000",
                         f, r->march_max_steps);
    if (!(r->march_step >= 0) || !isfinite(r->march_step))
        return irid_fail(err, "%s: render.march.step = %g must be >= 0", f, r->march_step);
    if (!(r->march_tolerance >= 0) || !isfinite(r->march_tolerance))
        return irid_fail(err, "%s: render.march.tolerance = %g must be >= 0", f,
                         r->march_tolerance);
    if (s->nobjects < 1)
        return irid_fail(err, "%s: a scene needs at least one object", f);
    for (int i = 0; i < s->nobjects; i++) {
        const irid_scene_object *o = &s->objects[i];
        if (o->hypertexture.enabled && !(o->hypertexture.softness > 0))
            return irid_fail(err, "%s: %s.hypertexture.softness = %g must be > 0", f, o->path,
                             o->hypertexture.softness);
        if (o->material.stack.nmedia < 2)
            return irid_fail(err, "%s: %s.material.stack: no stack loaded", f, o->path);
    }
    return 0;
}

/* ------------------------------------------------------------- helpers */

int irid_scene_fail_at(const irid_scene *s, irid_err *err, const char *json_path,
                       const char *fmt, ...)
{
    char msg[IRID_ERR_CAP / 2];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    irid_json_doc file = {s->file, s->text, s->text_len, 1}, tmp;
    char name[DOC_NAME_CAP];
    const irid_scene_set *note;
    const irid_json_doc *d = doc_for(&file, s->sets, s->nsets, json_path, FOR_VALUE, &tmp, name,
                                     sizeof name, &note);
    irid_json_fail_at(d, err, json_path, IRID_JSON_AT_VALUE, "%s", msg);
    return doc_done(&file, d, note, err);
}

int irid_scene_object_patches(const irid_scene *s, int i, irid_patch_model *m, irid_err *err)
{
    irid_patches_init(m);
    if (i < 0 || i >= s->nobjects)
        return irid_fail(err, "%s: no object %d (the scene has %d)", s->file, i, s->nobjects);
    const irid_scene_object *o = &s->objects[i];
    char path[PATH_CAP];
    sub_key(path, o->path, "patches");
    int rc;
    if (o->patches_inline) {
        rc = irid_patches_copy(o->patches_inline, m, err); /* read at load time */
    } else {
        rc = irid_patches_load(o->patches_file, m, err);
        if (rc != 0) {
            irid_json_doc file = {s->file, s->text, s->text_len, 1}, tmp;
            char name[DOC_NAME_CAP];
            const irid_scene_set *note;
            const irid_json_doc *d = doc_for(&file, s->sets, s->nsets, path, FOR_VALUE, &tmp,
                                             name, sizeof name, &note);
            irid_json_context_at(d, err, path);
            doc_done(&file, d, note, err);
        }
    }
    if (rc != 0)
        irid_patches_free(m);
    return rc;
}

const irid_scene_film_mod *irid_scene_film_mod_for(const irid_scene_object *o,
                                                   irid_film_quantity q, int medium)
{
    const irid_scene_film_mod *mods = q == IRID_FILM_THICKNESS ? o->film.thickness : o->film.index;
    int n = q == IRID_FILM_THICKNESS ? o->film.nthickness : o->film.nindex;
    for (int i = 0; i < n; i++)
        for (int k = 0; k < mods[i].nmedia; k++)
            if (mods[i].media[k] == medium)
                return &mods[i];
    return NULL;
}

double irid_scene_march_step(const irid_scene *s, const irid_scene_object *o)
{
    if (s->render.march_step > 0)
        return s->render.march_step;
    return o->hypertexture.enabled ? o->hypertexture.softness / 8.0 : 0.0;
}

double irid_scene_march_tolerance(const irid_scene *s, const irid_scene_object *o)
{
    if (s->render.march_tolerance > 0)
        return s->render.march_tolerance;
    return o->hypertexture.enabled ? o->hypertexture.softness / 1000.0 : 0.0;
}
