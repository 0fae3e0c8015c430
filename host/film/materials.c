/* irid: materials.c -- material models and the built-in library. */
#define _DEFAULT_SOURCE /* realpath */
#define _POSIX_C_SOURCE 200809L
#include "film/materials.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/fileutil.h"

/* Silver and gold: P. B. Johnson and R. W. Christy, "Optical constants of the
 * noble metals", Phys. Rev. B 6, 4370 (1972), rows 354-821 nm (also in
 * data/materials/). Rows: wavelength nm, n, k. */
static const double silver_jc[] = {
    354.2, 0.10, 1.419, 367.9, 0.07, 1.657, 381.5, 0.05, 1.864, 397.4, 0.05, 2.070,
    413.3, 0.05, 2.275, 430.5, 0.04, 2.462, 450.9, 0.04, 2.657, 471.4, 0.05, 2.869,
    495.9, 0.05, 3.093, 520.9, 0.05, 3.324, 548.6, 0.06, 3.586, 582.1, 0.05, 3.858,
    616.8, 0.06, 4.152, 659.5, 0.05, 4.483, 704.5, 0.04, 4.838, 756.0, 0.03, 5.242,
    821.1, 0.04, 5.727};
static const double gold_jc[] = {
    354.2, 1.50, 1.866, 367.9, 1.48, 1.895, 381.5, 1.46, 1.933, 397.4, 1.47, 1.952,
    413.3, 1.46, 1.958, 430.5, 1.45, 1.948, 450.9, 1.38, 1.914, 471.4, 1.31, 1.849,
    495.9, 1.04, 1.833, 520.9, 0.62, 2.081, 548.6, 0.43, 2.455, 582.1, 0.29, 2.863,
    616.8, 0.21, 3.272, 659.5, 0.14, 3.697, 704.5, 0.13, 4.103, 756.0, 0.14, 4.542,
    821.1, 0.16, 5.083};

#define WIDE_LO 200.0
#define WIDE_HI 2000.0

static irid_material constant(const char *name, double n, double k, const char *src)
{
    irid_material m;
    memset(&m, 0, sizeof m);
    snprintf(m.name, sizeof m.name, "%s", name);
    m.kind = IRID_MAT_CONSTANT;
    m.n = n;
    m.k = k;
    m.lmin = WIDE_LO;
    m.lmax = WIDE_HI;
    m.source = src;
    return m;
}

static irid_material cauchy(const char *name, double A, double B, double C, double k_amp,
                            double k_decay, const char *src)
{
    irid_material m = constant(name, 0, 0, src);
    m.kind = IRID_MAT_CAUCHY;
    m.A = A;
    m.B = B;
    m.C = C;
    m.k_amp = k_amp;
    m.k_decay = k_decay;
    m.lmin = 300.0; /* the fits are for the visible; allow near-UV to near-IR */
    m.lmax = 1000.0;
    return m;
}

static irid_material table(const char *name, const double *rows, int n, const char *src)
{
    irid_material m = constant(name, 0, 0, src);
    m.kind = IRID_MAT_TABLE;
    m.tab = rows;
    m.ntab = n;
    m.lmin = rows[0];
    m.lmax = rows[3 * (n - 1)];
    return m;
}

static int builtin(int i, irid_material *m)
{
    switch (i) {
    case 0: /* Ciddor 1996, Appl. Opt. 35:1566: 1.000277-1.000283 over the visible */
        *m = constant("air", 1.00028, 0.0, "Ciddor 1996, Appl. Opt. 35:1566 (visible mean)");
        return 1;
    case 1: /* Cauchy through Hale & Querry 1973 (Appl. Opt. 12:555): n(400) = 1.339, n(700) = 1.331 */
        *m = cauchy("water", 1.32712, 1.9006e3, 0.0, 0.0, 0.0,
                    "Cauchy fit through Hale & Querry 1973, Appl. Opt. 12:555");
        return 1;
    case 2: /* c-axis normal to the tablets: near-normal light sees n_beta/n_gamma */
        *m = constant("aragonite", 1.68, 0.0,
                      "Omori 1948 (pearl aragonite; n_beta 1.681, n_gamma 1.685)");
        return 1;
    case 3:
        *m = constant("conchiolin", 1.43, 0.0,
                      "Nagata et al. 1997, IEEE TVCG 3:307 (protein layers of nacre)");
        return 1;
    case 4:
        *m = cauchy("keratin", 1.532, 5.89e3, 0.0, 0.0, 0.0,
                    "Leertouwer, Wilts & Stavenga 2011, Opt. Express 19:24061 (bird keratin)");
        return 1;
    case 5:
        *m = cauchy("melanin", 1.648, 2.37e4, 0.0, 0.56, 270.0,
                    "Stavenga et al. 2012, PLoS ONE 7:e49743");
        return 1;
    case 6:
        *m = cauchy("chitin", 1.517, 8.80e3, 0.0, 0.0, 0.0,
                    "Leertouwer, Wilts & Stavenga 2011, Opt. Express 19:24061");
        return 1;
    case 7: /* fused silica */
        *m = constant("SiO2", 0, 0, "Malitson 1965, J. Opt. Soc. Am. 55:1205 (Sellmeier)");
        m->kind = IRID_MAT_SELLMEIER;
        m->s_A = 1.0;
        m->s_B[0] = 0.6961663;
        m->s_C[0] = 0.0684043 * 0.0684043;
        m->s_B[1] = 0.4079426;
        m->s_C[1] = 0.1162414 * 0.1162414;
        m->s_B[2] = 0.8974794;
        m->s_C[2] = 9.896161 * 9.896161;
        m->lmin = 210.0;
        m->lmax = 2000.0;
        return 1;
    case 8:
        *m = table("silver", silver_jc, (int)(sizeof silver_jc / sizeof silver_jc[0] / 3),
                   "Johnson & Christy 1972, Phys. Rev. B 6:4370");
        return 1;
    case 9:
        *m = table("gold", gold_jc, (int)(sizeof gold_jc / sizeof gold_jc[0] / 3),
                   "Johnson & Christy 1972, Phys. Rev. B 6:4370");
        return 1;
    default:
        return 0;
    }
}

const char *irid_material_names(void)
{
    return "air, water, aragonite, conchiolin, keratin, melanin, chitin, SiO2, silver, gold";
}

int irid_material_builtin(const char *name, irid_material *out, irid_err *err)
{
    irid_material m;
    for (int i = 0; builtin(i, &m); i++) {
        if (strcmp(m.name, name) == 0 ||
            (strcmp(name, "Ag") == 0 && strcmp(m.name, "silver") == 0) ||
            (strcmp(name, "Au") == 0 && strcmp(m.name, "gold") == 0)) {
            *out = m;
            return 0;
        }
    }
    return irid_fail(err, "unknown material '%s' (known: %s)", name, irid_material_names());
}

int irid_material_is_constant(const irid_material *m)
{
    return m->kind == IRID_MAT_CONSTANT;
}

int irid_material_nk(const irid_material *m, double l, double *n, double *k, irid_err *err)
{
    if (!(l >= m->lmin && l <= m->lmax))
        return irid_fail(err, "wavelength %g nm is outside the data of material '%s' (%g-%g nm)",
                         l, m->name, m->lmin, m->lmax);
    switch (m->kind) {
    case IRID_MAT_CONSTANT:
        *n = m->n;
        *k = m->k;
        break;
    case IRID_MAT_CAUCHY: {
        double l2 = l * l;
        *n = m->A + m->B / l2 + m->C / (l2 * l2);
        *k = m->k_decay > 0 ? m->k_amp * exp(-l / m->k_decay) : m->k;
        break;
    }
    case IRID_MAT_SELLMEIER: {
        double u2 = (l * 1e-3) * (l * 1e-3), e = m->s_A;
        for (int i = 0; i < IRID_MAT_MAX_TERMS; i++)
            if (m->s_B[i] != 0.0)
                e += m->s_B[i] * u2 / (u2 - m->s_C[i]);
        *n = sqrt(e);
        *k = 0.0;
        break;
    }
    case IRID_MAT_TABLE: {
        int i = 0;
        while (i < m->ntab - 2 && m->tab[3 * (i + 1)] < l)
            i++;
        const double *a = m->tab + 3 * i, *b = a + 3;
        double t = (l - a[0]) / (b[0] - a[0]);
        *n = a[1] + t * (b[1] - a[1]);
        *k = a[2] + t * (b[2] - a[2]);
        break;
    }
    }
    return 0;
}

/* Where the first character of s lies in line (1-based). */
static int column_of(const char *line, const char *s)
{
    return (int)(s - line) + 1;
}

int irid_material_load_csv(const char *path, irid_material *out, irid_err *err)
{
    char *text = NULL;
    if (irid_read_file(path, &text, NULL, err) != 0)
        return -1;
    int cap = 64, n = 0;
    double *rows = malloc(sizeof(double) * 3 * cap);
    if (!rows) {
        free(text);
        return irid_fail_code(err, IRID_E_NOMEM, "out of memory");
    }
    static const char *const names[3] = {"wavelength", "n", "k"};
    int lineno = 0;
    char *save = NULL;
    /* Every failure below formats its message while text (which line points
     * into) is alive, then frees; no message quotes the file's content (a
     * table may be any file on the machine). */
    for (char *line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        lineno++;
        char *start = line;
        while (*line == ' ' || *line == '\t')
            line++;
        size_t len = strlen(line);
        if (len && line[len - 1] == '\r')
            line[--len] = '\0';
        if (len == 0 || line[0] == '#')
            continue;
        double v[3];
        char *p = line, *end;
        int ok = 1, bad_col = 0;
        for (int c = 0; c < 3 && ok; c++) {
            errno = 0;
            v[c] = strtod(p, &end);
            if (end == p || errno) {
                ok = 0;
                bad_col = column_of(start, p);
                break;
            }
            p = end;
            while (*p == ' ' || *p == '\t')
                p++;
            if (c < 2) {
                if (*p != ',') {
                    ok = 0;
                    bad_col = column_of(start, p);
                } else {
                    p++;
                }
            }
        }
        if (ok && *p != '\0') {
            ok = 0;
            bad_col = column_of(start, p);
        }
        if (!ok) {
            if (n == 0 && strstr(line, "n") != NULL && strchr(line, ',')) /* header */
                continue;
            irid_fail_at(err, IRID_E_PARSE, path, lineno, bad_col,
                         "%s:%d:%d: expected a row 'wavelength_nm,n,k' (three numbers separated "
                         "by commas)",
                         path, lineno, bad_col);
            goto fail;
        }
        for (int c = 0; c < 3; c++)
            if (!isfinite(v[c])) {
                irid_fail_at(err, IRID_E_RANGE, path, lineno, 0,
                             "%s:%d: %s is %g: table values must be finite numbers", path, lineno,
                             names[c], v[c]);
                goto fail;
            }
        if (v[2] < 0) {
            irid_fail_at(err, IRID_E_PHYSICS, path, lineno, 0,
                         "%s:%d: k = %g < 0 describes a gain medium; irid needs k in [0, %g]",
                         path, lineno, v[2], IRID_MAT_K_MAX);
            goto fail;
        }
        if (!(v[0] > 0 && v[0] <= IRID_MAT_LAMBDA_MAX)) {
            irid_fail_at(err, IRID_E_RANGE, path, lineno, 0,
                         "%s:%d: wavelength %g nm is outside (0, %g] nm", path, lineno, v[0],
                         IRID_MAT_LAMBDA_MAX);
            goto fail;
        }
        if (!(v[1] > 0 && v[1] <= IRID_MAT_N_MAX)) {
            irid_fail_at(err, IRID_E_RANGE, path, lineno, 0,
                         "%s:%d: n = %g is outside the allowed range (0, %g]", path, lineno, v[1],
                         IRID_MAT_N_MAX);
            goto fail;
        }
        if (v[2] > IRID_MAT_K_MAX) {
            irid_fail_at(err, IRID_E_RANGE, path, lineno, 0,
                         "%s:%d: k = %g is outside the allowed range [0, %g]", path, lineno, v[2],
                         IRID_MAT_K_MAX);
            goto fail;
        }
        if (n > 0 && !(v[0] > rows[3 * (n - 1)])) {
            irid_fail_at(err, IRID_E_PARSE, path, lineno, 0, "%s:%d: wavelengths must increase",
                         path, lineno);
            goto fail;
        }
        if (n == cap) {
            cap *= 2;
            double *nr = realloc(rows, sizeof(double) * 3 * cap);
            if (!nr) {
                irid_fail_code(err, IRID_E_NOMEM, "out of memory");
                goto fail;
            }
            rows = nr;
        }
        memcpy(rows + 3 * n, v, sizeof v);
        n++;
    }
    free(text);
    text = NULL;
    if (n < 2) {
        free(rows);
        return irid_fail_at(err, IRID_E_PARSE, path, 0, 0, "%s: a table needs at least two rows",
                            path);
    }
    /* Materials are told apart by the resolved path of their table, not by
     * its file name: two tables called n.csv in different folders are two
     * materials. */
    char *key = realpath(path, NULL);
    if (!key)
        key = strdup(path);
    if (!key) {
        free(rows);
        return irid_fail_code(err, IRID_E_NOMEM, "out of memory");
    }
    const char *base = strrchr(path, '/');
    *out = table(base ? base + 1 : path, rows, n, "user table");
    out->tab_owned = 1;
    out->table_path = key;
    return 0;

fail:
    free(rows);
    free(text);
    return -1;
}

void irid_material_free(irid_material *m)
{
    if (m->tab_owned) {
        free((void *)m->tab);
        free(m->table_path);
    }
    m->tab = NULL;
    m->table_path = NULL;
    m->tab_owned = 0;
}
