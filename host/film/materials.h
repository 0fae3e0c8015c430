/* irid: materials.h -- optical materials: complex refractive index
 * N = n + ik (k >= 0 absorbing) as a function of wavelength, and the
 * built-in library. */
#ifndef IRID_MATERIALS_H
#define IRID_MATERIALS_H

#include "base/irid_error.h"

typedef enum irid_material_kind {
    IRID_MAT_CONSTANT,  /* n, k */
    IRID_MAT_CAUCHY,    /* n = A + B/l^2 + C/l^4 (l in nm); k = k_amp exp(-l / k_decay) */
    IRID_MAT_SELLMEIER, /* n^2 = A + sum_i B_i l^2 / (l^2 - C_i), l in um; k = 0 */
    IRID_MAT_TABLE      /* tabulated (l, n, k), linear interpolation */
} irid_material_kind;

#define IRID_MAT_NAME 64
#define IRID_MAT_MAX_TERMS 3

/* The physical ranges a table row or a stack's constant medium must lie in
 * (docs/stack-format.md): n in (0, 100], k in [0, 100], wavelengths in
 * (0, 1e5] nm, film thickness in [0, 1e6] nm. */
#define IRID_MAT_N_MAX 100.0
#define IRID_MAT_K_MAX 100.0
#define IRID_MAT_LAMBDA_MAX 1e5
#define IRID_MAT_THICKNESS_MAX 1e6

typedef struct irid_material {
    char name[IRID_MAT_NAME];
    irid_material_kind kind;
    double n, k;                    /* constant */
    double A, B, C;                 /* Cauchy */
    double k_amp, k_decay;          /* exponential absorption (k_decay 0: none) */
    double s_A, s_B[IRID_MAT_MAX_TERMS], s_C[IRID_MAT_MAX_TERMS]; /* Sellmeier */
    int ntab;
    const double *tab;              /* ntab rows of (l_nm, n, k); owned when tab_owned */
    int tab_owned;
    char *table_path;               /* a loaded table: its resolved path (owned with tab), else NULL */
    double lmin, lmax;              /* valid wavelength range, nm */
    const char *source;             /* citation */
} irid_material;

/* n and k at wavelength l (nm).  Fails outside the material's range. */
int irid_material_nk(const irid_material *m, double l_nm, double *n, double *k, irid_err *err);

/* 1 when n and k do not depend on wavelength. */
int irid_material_is_constant(const irid_material *m);

/* Look a built-in material up by name; the error lists the known names. */
int irid_material_builtin(const char *name, irid_material *out, irid_err *err);

/* Comma-separated list of the built-in names. */
const char *irid_material_names(void);

/* Load a tabulated material from a CSV file: optional '#' comment lines, an
 * optional header, then rows "wavelength_nm,n,k" in increasing wavelength,
 * every value finite and in range (n in (0, 100], k in [0, 100]).  Errors
 * name the file and line (and column for a syntax error) but never quote
 * the file's text. */
int irid_material_load_csv(const char *path, irid_material *out, irid_err *err);

void irid_material_free(irid_material *m);

#endif
