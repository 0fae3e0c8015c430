/* irid: patches_json.c -- the JSON patch reader.
 *
 * Schema:
 *   {"patches": [
 *       {"degree": [du, dv],
 *        "points": [[x, y, z], ...]},   (du+1)(dv+1) points, row by row
 *       ...]}
 * du and dv are integers in 1..7, coordinates finite numbers.  No other
 * keys are accepted, so that a misspelt key is an error, not a silent
 * default.  Values are read through the JSON layer (base/json.h): syntax
 * errors carry jansson's line and column, schema errors the line and column
 * of the offending value and its path, e.g.
 *     model.json:12:9: patches[1].points[4]: expected a point [x, y, z] ...
 * A scene's inline patch set is read in the scene's document, so the same
 * messages point into the scene file. */
#include "geom/patches.h"

#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* "name:L:C: PATH: message" at the value of path; the root is "document"
 * in the message. */
static int pfail(const irid_json_doc *doc, irid_err *err, const char *path, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static int pfail(const irid_json_doc *doc, irid_err *err, const char *path, const char *fmt, ...)
{
    char msg[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return irid_json_fail_where(doc, err, path, IRID_JSON_AT_VALUE, "%s: %s",
                                *path ? path : "document", msg);
}

/* obj at path must be an object (else "expected <shape>") whose keys are
 * all in keys (else "unknown key (<which>)" at the key). */
static int object_of(const json_t *obj, const char *const *keys, const irid_json_doc *doc,
                     irid_err *err, const char *path, const char *shape, const char *which)
{
    if (!json_is_object(obj))
        return pfail(doc, err, path, "expected %s", shape);
    const char *bad = irid_json_unknown_key(obj, keys);
    if (!bad)
        return 0;
    char kp[IRID_JSON_PATH_CAP];
    irid_json_path_key(kp, sizeof kp, path, bad);
    return pfail(doc, err, kp, "unknown key (%s)", which);
}

/* obj's member key (NULL when absent), its path in sub. */
static json_t *member(const json_t *obj, const char *path, const char *key,
                      char sub[IRID_JSON_PATH_CAP])
{
    irid_json_path_key(sub, IRID_JSON_PATH_CAP, path, key);
    return json_object_get(obj, key);
}

/* One patch {"degree": [du, dv], "points": [...]} at path. */
static int read_patch(const json_t *pj, const irid_json_doc *doc, const char *path,
                      irid_patch_model *m, irid_err *err)
{
    static const char *const patch_keys[] = {"degree", "points", NULL};
    char sub[IRID_JSON_PATH_CAP], pt[IRID_JSON_PATH_CAP];
    if (object_of(pj, patch_keys, doc, err, path, "{\"degree\": [du, dv], \"points\": [...]}",
                  "expected \"degree\" and \"points\"") != 0)
        return -1;
    json_t *dj = member(pj, path, "degree", sub);
    if (!json_is_array(dj) || json_array_size(dj) != 2 || !json_is_integer(json_array_get(dj, 0)) ||
        !json_is_integer(json_array_get(dj, 1)))
        return pfail(doc, err, dj ? sub : path, "expected \"degree\": [du, dv], two integers");
    json_int_t du = json_integer_value(json_array_get(dj, 0));
    json_int_t dv = json_integer_value(json_array_get(dj, 1));
    if (du < 1 || du > IRID_PATCH_MAX_DEGREE || dv < 1 || dv > IRID_PATCH_MAX_DEGREE)
        return pfail(doc, err, sub, "degree [%lld, %lld] is outside 1..%d", (long long)du,
                     (long long)dv, IRID_PATCH_MAX_DEGREE);
    json_t *qj = member(pj, path, "points", sub);
    size_t n = (size_t)((du + 1) * (dv + 1));
    if (!json_is_array(qj) || json_array_size(qj) != n)
        return pfail(doc, err, qj ? sub : path,
                     "expected \"points\": %zu points [x, y, z] for degree [%lld, %lld], found %s%zu",
                     n, (long long)du, (long long)dv, json_is_array(qj) ? "" : "no array, ",
                     json_is_array(qj) ? json_array_size(qj) : (size_t)0);
    double pts[3 * (IRID_PATCH_MAX_DEGREE + 1) * (IRID_PATCH_MAX_DEGREE + 1)];
    for (size_t k = 0; k < n; k++) {
        json_t *xj = json_array_get(qj, k);
        int ok = json_is_array(xj) && json_array_size(xj) == 3;
        for (size_t c = 0; ok && c < 3; c++) {
            json_t *cj = json_array_get(xj, c);
            ok = json_is_number(cj) && isfinite(json_number_value(cj));
            if (ok)
                pts[3 * k + c] = json_number_value(cj);
        }
        if (!ok) {
            irid_json_path_index(pt, sizeof pt, sub, k);
            return pfail(doc, err, pt, "expected a point [x, y, z] of three finite numbers");
        }
    }
    if (irid_patches_add(m, (int)du, (int)dv, pts, err) != 0)
        return irid_json_context_at(doc, err, path);
    return 0;
}

int irid_patches_from_json(const json_t *root, const irid_json_doc *doc, const char *path,
                           irid_patch_model *m, irid_err *err)
{
    static const char *const top_keys[] = {"patches", NULL};
    char sub[IRID_JSON_PATH_CAP], pp[IRID_JSON_PATH_CAP];
    if (object_of(root, top_keys, doc, err, path, "an object {\"patches\": [...]}",
                  "the only key is \"patches\"") != 0)
        return -1;
    json_t *arr = member(root, path, "patches", sub);
    if (!json_is_array(arr) || json_array_size(arr) == 0)
        return pfail(doc, err, arr ? sub : path, "expected \"patches\": a non-empty array");
    for (size_t p = 0; p < json_array_size(arr); p++) {
        irid_json_path_index(pp, sizeof pp, sub, p);
        if (read_patch(json_array_get(arr, p), doc, pp, m, err) != 0)
            return -1;
    }
    return 0;
}

int irid_patches_parse_json(const char *text, const char *name, irid_patch_model *m, irid_err *err)
{
    irid_json_doc doc = {name, text, strlen(text), 0};
    json_t *root;
    if (irid_json_parse(&doc, "JSON syntax error: ", &root, err) != 0)
        return -1;
    int rc = irid_patches_from_json(root, &doc, "", m, err);
    json_decref(root);
    return rc;
}
