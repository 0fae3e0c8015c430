/* irid: patches_bpt.c -- the .bpt reader (the Utah teapot format).
 *
 * The first line is the patch count; then, per patch, a line "du dv"
 * followed by (du+1)(dv+1) lines "x y z", row by row (for i in 0..du, for j
 * in 0..dv).  Blank lines are ignored.  Errors name file:line:column. */
#include "geom/patches.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>



#define BPT_LINE_MAX 511

typedef struct line_reader {
    const char *p;
    int line;     /* number of the line last returned */
    char buf[BPT_LINE_MAX + 1];
} line_reader;

/* Next non-blank line (trimmed copy in r->buf; no line is longer than
 * BPT_LINE_MAX, which check_line_lengths made sure of); returns 0 at end
 * of input. */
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

/* Fail on the first line whose trimmed text is over BPT_LINE_MAX
 * characters (it would otherwise be cut and misread). */
static int check_line_lengths(const char *text, const char *name, irid_err *err)
{
    int line = 0;
    for (const char *s = text; *s;) {
        const char *e = strchr(s, '\n');
        if (!e)
            e = s + strlen(s);
        line++;
        const char *a = s, *b = e;
        while (a < b && isspace((unsigned char)*a))
            a++;
        while (b > a && isspace((unsigned char)b[-1]))
            b--;
        if ((size_t)(b - a) > BPT_LINE_MAX)
            return irid_fail_at(err, IRID_E_PARSE, name, line, 0,
                                "%s:%d: the line is %zu characters long; .bpt lines are at most %d",
                                name, line, (size_t)(b - a), BPT_LINE_MAX);
        s = *e ? e + 1 : e;
    }
    return 0;
}

/* No message quotes the file's text: a .bpt a scene names may be any file. */
int irid_patches_parse_bpt(const char *text, const char *name, irid_patch_model *m, irid_err *err)
{
    line_reader r = {text, 0, {0}};
    if (check_line_lengths(text, name, err) != 0)
        return -1;
    if (!next_line(&r))
        return irid_fail(err, "%s:%d: empty file: expected the patch count", name, r.line + 1);
    long count;
    const char *end;
    if (parse_int_token(r.buf, &end, &count) != 0 || *end || count < 1 || count > IRID_PATCH_MAX_COUNT)
        return irid_fail(err, "%s:%d:1: expected the patch count (an integer in 1..%d)",
                         name, r.line, IRID_PATCH_MAX_COUNT);
    double pts[3 * (IRID_PATCH_MAX_DEGREE + 1) * (IRID_PATCH_MAX_DEGREE + 1)];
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
            return irid_fail(err, "%s:%d:1: patch %ld: expected 'du dv' (two integer degrees)",
                             name, r.line, p + 1);
        if (du < 1 || du > IRID_PATCH_MAX_DEGREE || dv < 1 || dv > IRID_PATCH_MAX_DEGREE)
            return irid_fail(err, "%s:%d:1: patch %ld: degree %ld x %ld is outside 1..%d", name, r.line,
                             p + 1, du, dv, IRID_PATCH_MAX_DEGREE);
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
                                 "(three finite numbers)",
                                 name, r.line, col, p + 1, k + 1, n);
        }
        if (irid_patches_add(m, (int)du, (int)dv, pts, err) != 0)
            return irid_fail_context(err, "%s:%d: patch %ld", name, r.line, p + 1);
    }
    if (next_line(&r))
        return irid_fail(err, "%s:%d:1: unexpected content after the last of %ld patches", name,
                         r.line, count);
    return 0;
}

