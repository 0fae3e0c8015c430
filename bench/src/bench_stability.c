/* irid: bench_stability.c -- `irid-bench stability [--quick] [--data DIR]`:
 * every hard case of the kernel tests, one Markdown table row each: its
 * input, the host double reference (and the analytic value where there is
 * one), the float OpenCL kernel's value, the error, the bound the tests
 * assert, whether anything non-finite appeared, and pass or FAIL.  A case
 * with many samples reports its worst one (as a fraction of its bound).
 * Failing rows are printed like any other.  The summary line
 * "stability: N rows, F failing" goes to stderr.  Exit 0 when the table was
 * produced; 1 when something could not run (no device, a data file missing,
 * a case that could not be evaluated -- printed as a failing row). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_stability.h"
#include "bench.h"
#include "ref/data_dir.h"

void stab_row_init(stab_row *r, const char *kernel, const char *name)
{
    memset(r, 0, sizeof *r);
    r->kernel = kernel;
    snprintf(r->name, sizeof r->name, "%s", name);
    r->err = NAN;
}

void stab_cat(char *field, size_t cap, const char *fmt, ...)
{
    size_t n = strlen(field);
    if (n + 1 >= cap)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(field + n, cap - n, fmt, ap);
    va_end(ap);
}

void stab_row_broken(stab_row *r, const char *msg)
{
    r->broken = 1;
    r->fail = 1;
    snprintf(r->note, sizeof r->note, "could not run: %s", msg);
}

/* One table cell: '|' would end the cell, a newline the row. */
static void cell(FILE *f, const char *s)
{
    fputc(' ', f);
    for (; *s; s++) {
        if (*s == '|')
            fputs("\\|", f);
        else if (*s == '\n' || *s == '\r')
            fputc(' ', f);
        else
            fputc(*s, f);
    }
    fputs(" |", f);
}

static int row_passes(const stab_row *r)
{
    return !r->broken && !r->fail && r->nonfinite == 0 && r->count > 0 && r->err <= r->tol;
}

void stab_emit(stab_table *t, const stab_row *r)
{
    char err[64], tol[160], nf[64];
    if (isnan(r->err))
        snprintf(err, sizeof err, "-");
    else
        snprintf(err, sizeof err, "%.2e", r->err);
    if (r->broken)
        snprintf(tol, sizeof tol, "-");
    else if (r->tol_text[0])
        snprintf(tol, sizeof tol, "%s = %.2g", r->tol_text, r->tol);
    else
        snprintf(tol, sizeof tol, "%.2g", r->tol);
    if (r->broken)
        snprintf(nf, sizeof nf, "-");
    else if (r->nonfinite)
        snprintf(nf, sizeof nf, "yes, %ld value%s", r->nonfinite, r->nonfinite == 1 ? "" : "s");
    else
        snprintf(nf, sizeof nf, "no");
    int pass = row_passes(r);
    fputc('|', t->out);
    cell(t->out, r->kernel);
    cell(t->out, r->name);
    cell(t->out, r->input);
    cell(t->out, r->broken ? "-" : r->ref);
    cell(t->out, r->broken ? "-" : r->val);
    cell(t->out, err);
    cell(t->out, tol);
    cell(t->out, nf);
    cell(t->out, pass ? "pass" : "FAIL");
    cell(t->out, r->note);
    fputc('\n', t->out);
    fflush(t->out);
    t->rows++;
    t->failing += !pass;
    t->broken += r->broken;
}

static int usage(void)
{
    fprintf(stderr, "usage: irid-bench stability [--quick] [--data DIR]\n"
                    "  --quick  smaller sweeps (fewer angles, wavelengths and query points)\n"
                    "  --data   the test data directory (default $IRID_SOURCE_DIR/tests/data,\n"
                    "           else the source tree's tests/data this binary was built from)\n");
    return 2;
}

int irid_bench_stability(const irid_bench_opts *cli, int argc, char **argv)
{
    int quick = 0;
    const char *data = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--quick") == 0)
            quick = 1;
        else if (strcmp(argv[i], "--data") == 0 && i + 1 < argc)
            data = argv[++i];
        else
            return usage();
    }
    char dir[1024];
    if (data)
        snprintf(dir, sizeof dir, "%s", data);
    else
        ref_data_dir(dir, sizeof dir);

    /* The data files first: a missing one stops the run before any work. */
    irid_err err;
    char path[1200];
    irid_stack guided, tir;
    irid_patch_model teapot;
    int have_guided = 0, have_tir = 0, have_teapot = 0, status = 1;
    snprintf(path, sizeof path, "%s/stacks/repro_guided_mode.json", dir);
    if (irid_stack_load(path, &guided, &err) != 0)
        goto data_fail;
    have_guided = 1;
    snprintf(path, sizeof path, "%s/stacks/repro_tir_zero_absorber.json", dir);
    if (irid_stack_load(path, &tir, &err) != 0)
        goto data_fail;
    have_tir = 1;
    snprintf(path, sizeof path, "%s/patches/teapot.bpt", dir);
    if (irid_patches_load(path, &teapot, &err) != 0)
        goto data_fail;
    have_teapot = 1;
    irid_patches_round_to_float(&teapot); /* the reference sees the kernels' geometry */

    irid_cl cl;
    if (irid_cl_open(&cl, cli->device, &err) != 0) {
        fprintf(stderr, "irid-bench stability: no OpenCL device: %s\n", err.msg);
        goto done;
    }
    cl.verbose = cli->verbose;

    stab_table table = {stdout, 0, 0, 0};
    stab_ctx ctx = {&cl, &table, quick, &guided, &tir, &teapot};
    printf("| kernel | case | input | reference (double) | float kernel | abs error | tolerance | "
           "non-finite | status | notes |\n"
           "|---|---|---|---|---|---|---|---|---|---|\n");
    fflush(stdout);
    stab_film_rows(&ctx);
    stab_bezier_rows(&ctx);
    irid_cl_close(&cl);
    if (table.broken)
        fprintf(stderr, "irid-bench stability: %d case%s could not run (rows marked \"could not "
                        "run\")\n",
                table.broken, table.broken == 1 ? "" : "s");
    fprintf(stderr, "stability: %d rows, %d failing\n", table.rows, table.failing);
    status = table.broken ? 1 : 0;
    goto done;

data_fail:
    fprintf(stderr, "irid-bench stability: %s\n  (the hard cases read the test data: set IRID_SOURCE_DIR "
                    "or pass --data DIR)\n",
            err.msg);
done:
    if (have_guided)
        irid_stack_free(&guided);
    if (have_tir)
        irid_stack_free(&tir);
    if (have_teapot)
        irid_patches_free(&teapot);
    return status;
}
