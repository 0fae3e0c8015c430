/* irid: bench_stability.h -- private to `irid-bench stability`: one table row
 * per hard case of the kernel tests, and the two halves that fill them
 * (bench_stability_film.c, bench_stability_bezier.c).  The command and the
 * table writer are in bench_stability.c. */
#ifndef IRID_BENCH_STABILITY_H
#define IRID_BENCH_STABILITY_H

#include <stdio.h>

#include "cl/cl_runtime.h"
#include "geom/patches.h"
#include "film/stack.h"

/* One row.  err and tol belong to the same sample (the worst of the case,
 * as a fraction of its tolerance), so that the status is err <= tol. */
typedef struct stab_row {
    const char *kernel;  /* "thin film", "point-patch distance", "ray-patch intersection" */
    char name[96];       /* the case */
    char input[768];     /* what was evaluated, and where the worst sample is */
    char ref[192];       /* the reference value at the worst sample, and what it is */
    char val[128];       /* the float kernel's value there */
    double err;          /* |kernel - reference| there (NaN: could not compare) */
    double tol;          /* the bound the tests assert there */
    char tol_text[96];   /* how that bound is made, when it is not a plain number */
    long count;          /* values compared */
    long nonfinite;      /* non-finite values in the kernel's output (or the reference) */
    int fail;            /* a secondary check failed, or the case could not run */
    int broken;          /* the case could not run at all */
    char note[384];      /* secondary checks, allowances, why it failed */
} stab_row;

/* Start a row of `kernel` named `name`. */
void stab_row_init(stab_row *r, const char *kernel, const char *name);

/* Append formatted text to a row field of capacity cap. */
void stab_cat(char *field, size_t cap, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* A row whose case could not run: printed as failing, with the message. */
void stab_row_broken(stab_row *r, const char *msg);

/* Where the rows go: printed as they are made, counted for the summary. */
typedef struct stab_table {
    FILE *out;
    int rows, failing, broken;
} stab_table;

void stab_emit(stab_table *t, const stab_row *r);

/* Everything the cases need from the command line. */
typedef struct stab_ctx {
    irid_cl *cl;
    stab_table *table;
    int quick;                       /* smaller sweeps */
    const irid_stack *guided_mode;   /* tests/data/stacks/repro_guided_mode.json */
    const irid_stack *tir_absorber;  /* tests/data/stacks/repro_tir_zero_absorber.json */
    const irid_patch_model *teapot;  /* tests/data/patches/teapot.bpt, rounded to float */
} stab_ctx;

/* The thin-film rows (bench_stability_film.c) and the Bezier rows
 * (bench_stability_bezier.c).  Each emits its rows into ctx->table; a case
 * that cannot run is emitted as a broken row. */
void stab_film_rows(const stab_ctx *ctx);
void stab_bezier_rows(const stab_ctx *ctx);

#endif
