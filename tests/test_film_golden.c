/* irid: test_film_golden -- the thin-film recurrence against golden data from
 * an independent implementation, the Python tmm package (tests/oracle/):
 * 1200 rows, 600 random stacks of 0-40 films, k up to 3, dielectric,
 * absorbing and metal substrates, angles 0-89.9 degrees, TIR included.
 * Tolerances: host double within 1e-10 absolute; the float kernel within
 * 2e-5 absolute on Rs, Rp, Ts and Tp, on every code path (specialised
 * non-dispersive with angle-only precompute, and the general dispersive path),
 * at lane widths 16 and 4. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "film/film_eval.h"
#include "ref/data_dir.h"
#include "ref/film_golden.h"
#include "harness.h"

static const char *const names[4] = {"Rs", "Rp", "Ts", "Tp"};

int main(void)
{
    char path[1024];
    ref_data_path(path, sizeof path, "film_golden.csv");
    golden_row *rows;
    int n = golden_load(path, &rows);
    if (n < 0)
        return 1;
    CHECK(n >= 1000, "golden rows: %d", n);

    /* Host double reference. */
    double worst_ref = 0;
    int worst_ref_row = -1;
    for (int i = 0; i < n; i++) {
        golden_row *r = &rows[i];
        irid_stack s;
        irid_err err;
        if (!CHECK(irid_stack_from_arrays(r->nmedia, r->n, r->k, r->d, &s, &err) == 0, "row %d: %s",
                   i, err.msg))
            continue;
        double out[4];
        double th = r->angle_deg * (3.14159265358979323846 / 180.0);
        if (CHECK(irid_film_reference(&s, th, &r->lambda, 1, out, &err) == 0, "row %d: %s", i,
                  err.msg)) {
            for (int c = 0; c < 4; c++) {
                double e = fabs(out[c] - r->R[c]);
                if (!(e <= worst_ref)) {
                    worst_ref = isnan(e) ? INFINITY : e;
                    worst_ref_row = i;
                }
            }
        }
        irid_stack_free(&s);
    }
    printf("host double vs tmm: worst |error| %.3e (row %d)\n", worst_ref, worst_ref_row);
    CHECK(worst_ref <= 1e-10, "host double reference within 1e-10 of tmm (worst %.3e, row %d)",
          worst_ref, worst_ref_row);

    /* Conditioning (reported, not asserted): the double reference on inputs
     * rounded to float (n, k, d, lambda, cos theta0) -- how far rounding the
     * stack alone moves each row.  The kernel is given N^2 - n0^2 formed in
     * double, so it does better than this on the worst rows. */
    double *fref = malloc(sizeof(double) * 4 * n);
    double worst_cond = 0;
    int worst_cond_row = -1;
    for (int i = 0; i < n; i++) {
        golden_row r = rows[i];
        for (int m = 0; m < r.nmedia; m++) {
            r.n[m] = (float)r.n[m];
            r.k[m] = (float)r.k[m];
            r.d[m] = (float)r.d[m];
        }
        double l = (float)r.lambda;
        double th = acos((float)cos(r.angle_deg * (3.14159265358979323846 / 180.0)));
        irid_stack s;
        irid_err err;
        if (irid_stack_from_arrays(r.nmedia, r.n, r.k, r.d, &s, &err) != 0 ||
            irid_film_reference(&s, th, &l, 1, fref + 4 * i, &err) != 0) {
            CHECK(0, "row %d: %s", i, err.msg);
            continue;
        }
        irid_stack_free(&s);
        for (int c = 0; c < 4; c++)
            if (fabs(fref[4 * i + c] - rows[i].R[c]) > worst_cond) {
                worst_cond = fabs(fref[4 * i + c] - rows[i].R[c]);
                worst_cond_row = i;
            }
    }
    printf("conditioning: rounding the inputs to float moves the result by up to %.2e (row %d)\n",
           worst_cond, worst_cond_row);

    irid_cl cl;
    th_open(&cl);
    struct {
        int width, general;
        const char *what;
    } paths[] = {{16, 0, "specialised (non-dispersive precompute), 16 lanes"},
                 {16, 1, "general (dispersive tables), 16 lanes"},
                 {4, 0, "specialised, 4 lanes"}};
    for (int pi = 0; pi < 3; pi++) {
        double worst[4] = {0, 0, 0, 0}, worst_alg[4] = {0, 0, 0, 0};
        int worst_row[4] = {-1, -1, -1, -1}, worst_alg_row[4] = {-1, -1, -1, -1}, nonfinite = 0;
        for (int i = 0; i < n; i++) {
            golden_row *r = &rows[i];
            irid_stack s;
            irid_err err;
            if (irid_stack_from_arrays(r->nmedia, r->n, r->k, r->d, &s, &err) != 0)
                continue;
            irid_film_options o;
            irid_film_options_default(&o);
            o.width = paths[pi].width;
            o.general = paths[pi].general;
            o.runtime_layers = 1; /* one program for all layer counts */
            irid_film_device fd;
            float lam = (float)r->lambda, out[4];
            double th = r->angle_deg * (3.14159265358979323846 / 180.0);
            float sc[2] = {(float)sin(th), (float)cos(th)};
            int ok = irid_film_device_init(&fd, &cl, &s, r->lambda, r->lambda, &o, &err) == 0;
            ok = ok && irid_film_device_eval(&fd, 1, 1, &lam, sc, out, NULL, &err) == 0;
            if (ok)
                irid_film_device_free(&fd);
            irid_stack_free(&s);
            if (!CHECK(ok, "row %d: %s", i, err.msg))
                continue;
            for (int c = 0; c < 4; c++) {
                if (!isfinite(out[c]))
                    nonfinite++;
                double e = fabs(out[c] - r->R[c]);
                if (!(e <= worst[c])) {
                    worst[c] = isnan(e) ? INFINITY : e;
                    worst_row[c] = i;
                }
                e = fabs(out[c] - fref[4 * i + c]);
                if (!(e <= worst_alg[c])) {
                    worst_alg[c] = isnan(e) ? INFINITY : e;
                    worst_alg_row[c] = i;
                }
            }
        }
        printf("float kernel, %s:", paths[pi].what);
        for (int c = 0; c < 4; c++)
            printf(" %s %.2e (row %d)", names[c], worst[c], worst_row[c]);
        printf("\n  vs the double reference on float-rounded n, k, d:");
        for (int c = 0; c < 4; c++)
            printf(" %s %.2e (row %d)", names[c], worst_alg[c], worst_alg_row[c]);
        printf("\n");
        CHECK(nonfinite == 0, "%s: %d non-finite values", paths[pi].what, nonfinite);
        for (int c = 0; c < 4; c++)
            CHECK(worst[c] <= 2e-5, "%s: %s within 2e-5 of tmm (worst %.3e, row %d)",
                  paths[pi].what, names[c], worst[c], worst_row[c]);
    }
    free(rows);
    irid_cl_close(&cl);
    return th_finish("test_film_golden");
}
