/* irid: patches.c -- Bezier patch models: building, copying, loading by file
 * type, bounds and the float device buffers.  The readers are
 * patches_bpt.c (.bpt), patches_json.c (JSON) and patches_models.c (the
 * synthetic "synth:NAME" models). */
#include "geom/patches.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/fileutil.h"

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
    if (du < 1 || du > IRID_PATCH_MAX_DEGREE || dv < 1 || dv > IRID_PATCH_MAX_DEGREE)
        return irid_fail(err, "patch degree %d x %d is outside 1..%d", du, dv, IRID_PATCH_MAX_DEGREE);
    int n = (du + 1) * (dv + 1);
    for (int k = 0; k < 3 * n; k++)
        if (!isfinite(pts[k]) || fabs(pts[k]) > 1e30)
            return irid_fail(err, "control point %d is not finite", k / 3);
    if (m->count >= IRID_PATCH_MAX_COUNT)
        return irid_fail(err, "too many patches (at most %d)", IRID_PATCH_MAX_COUNT);
    if (m->count == m->cap_patches) {
        int cap = m->cap_patches ? 2 * m->cap_patches : 16;
        int *deg = realloc(m->deg, sizeof(int) * 2 * (size_t)cap);
        if (!deg)
            return irid_fail_code(err, IRID_E_NOMEM, "out of memory");
        m->deg = deg;
        int *first = realloc(m->first, sizeof(int) * (size_t)cap);
        if (!first)
            return irid_fail_code(err, IRID_E_NOMEM, "out of memory");
        m->first = first;
        m->cap_patches = cap;
    }
    if (m->npts + n > m->cap_pts) {
        int cap = m->cap_pts ? m->cap_pts : 256;
        while (cap < m->npts + n)
            cap *= 2;
        double *p = realloc(m->pts, sizeof(double) * 3 * (size_t)cap);
        if (!p)
            return irid_fail_code(err, IRID_E_NOMEM, "out of memory");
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


int irid_patches_copy(const irid_patch_model *src, irid_patch_model *dst, irid_err *err)
{
    irid_patches_init(dst);
    for (int p = 0; p < src->count; p++)
        if (irid_patches_add(dst, src->deg[2 * p], src->deg[2 * p + 1],
                             src->pts + 3 * (size_t)src->first[p], err) != 0) {
            irid_patches_free(dst);
            return -1;
        }
    return 0;
}

int irid_patches_load(const char *path, irid_patch_model *m, irid_err *err)
{
    irid_patches_init(m);
    if (strncmp(path, "synth:", 6) == 0)
        return irid_patches_synthetic(path + 6, m, err);
    int json = irid_path_has_suffix(path, ".json");
    if (!json && !irid_path_has_suffix(path, ".bpt"))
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

