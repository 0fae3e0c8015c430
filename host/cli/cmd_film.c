/* irid: cmd_film.c -- `irid film`: a stack's Rs, Rp, Ts, Tp against
 * wavelength, as CSV on stdout; optionally a colour chart. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "film/film_chart.h"
#include "film/film_eval.h"
#include "film/stack.h"

#define MAX_LAMBDA 100000

static int usage(void)
{
    fprintf(stderr,
            "usage: irid film STACK.json|--preset NAME [--angle DEG] [--lambda START:STOP:STEP]\n"
            "                 [--reference] [--chart FILE.png]\n"
            "  --angle     incidence angle in the ambient medium, degrees in [0, 90) (default 0)\n"
            "  --lambda    wavelengths in nm, inclusive (default 380:780:5)\n"
            "  --reference evaluate on the host in double instead of the OpenCL kernel (float)\n"
            "  --chart     write a PNG of the perceived colour against angle and thickness\n"
            "  presets:    nacre, buprestid\n");
    return 2;
}

static int parse_double(const char *s, double *out)
{
    char *end;
    errno = 0;
    *out = strtod(s, &end);
    return end != s && *end == '\0' && !errno && isfinite(*out);
}

static int parse_lambda(const char *s, double *a, double *b, double *step)
{
    char buf[256];
    snprintf(buf, sizeof buf, "%s", s);
    char *c1 = strchr(buf, ':');
    char *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
    if (!c1 || !c2)
        return 0;
    *c1 = *c2 = '\0';
    return parse_double(buf, a) && parse_double(c1 + 1, b) && parse_double(c2 + 1, step);
}

int irid_cmd_film(const irid_cli *cli, int argc, char **argv)
{
    const char *file = NULL, *preset = NULL, *chart = NULL;
    double angle = 0, l0 = 380, l1 = 780, dl = 5;
    int reference = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int more = i + 1 < argc;
        if (strcmp(a, "--angle") == 0 && more) {
            if (!parse_double(argv[++i], &angle)) {
                fprintf(stderr, "irid film: --angle '%s' is not a number\n", argv[i]);
                return 2;
            }
        } else if (strcmp(a, "--lambda") == 0 && more) {
            if (!parse_lambda(argv[++i], &l0, &l1, &dl)) {
                fprintf(stderr, "irid film: --lambda '%s' must be START:STOP:STEP in nm\n",
                        argv[i]);
                return 2;
            }
        } else if (strcmp(a, "--preset") == 0 && more) {
            preset = argv[++i];
        } else if (strcmp(a, "--chart") == 0 && more) {
            chart = argv[++i];
        } else if (strcmp(a, "--reference") == 0) {
            reference = 1;
        } else if (a[0] == '-' && a[1]) {
            fprintf(stderr, "irid film: unknown or incomplete option '%s'\n", a);
            return usage();
        } else if (!file) {
            file = a;
        } else {
            return usage();
        }
    }
    if (!!file == !!preset) {
        fprintf(stderr, "irid film: give one STACK.json or --preset NAME\n");
        return usage();
    }
    if (!(angle >= 0 && angle < 90)) {
        fprintf(stderr, "irid film: --angle %g is outside [0, 90) degrees\n", angle);
        return 2;
    }
    if (!(dl > 0) || !(l1 >= l0) || !(l0 > 0)) {
        fprintf(stderr, "irid film: --lambda %g:%g:%g needs 0 < START <= STOP and STEP > 0\n", l0,
                l1, dl);
        return 2;
    }
    double count = floor((l1 - l0) / dl + 1e-9) + 1;
    if (count > MAX_LAMBDA) {
        fprintf(stderr, "irid film: --lambda gives %.0f wavelengths; the limit is %d\n", count,
                MAX_LAMBDA);
        return 2;
    }
    int n = (int)count;

    irid_err err;
    irid_stack stack;
    if ((file ? irid_stack_load(file, &stack, &err) : irid_stack_preset(preset, &stack, &err)) !=
        0) {
        fprintf(stderr, "irid film: %s\n", err.msg);
        return 1;
    }
    double lmax = l0 + (n - 1) * dl;
    if (irid_stack_validate(&stack, l0, lmax, &err) != 0) {
        fprintf(stderr, "irid film: %s\n", err.msg);
        irid_stack_free(&stack);
        return 1;
    }
    double *lam = malloc(sizeof(double) * n);
    double *res = malloc(sizeof(double) * 4 * n);
    if (!lam || !res) {
        fprintf(stderr, "irid film: out of memory\n");
        return 1;
    }
    for (int i = 0; i < n; i++)
        lam[i] = l0 + i * dl;
    double theta = angle * (3.14159265358979323846 / 180.0);
    int status = 1;
    irid_cl cl;
    int have_cl = 0;
    if (reference) {
        if (irid_film_reference(&stack, theta, lam, n, res, &err) != 0)
            goto fail;
    } else {
        if (irid_cl_open(&cl, cli->device, &err) != 0)
            goto fail;
        have_cl = 1;
        cl.verbose = cli->verbose;
        irid_film_options o;
        irid_film_options_default(&o);
        irid_film_device fd;
        if (irid_film_device_init(&fd, &cl, &stack, l0, lmax, &o, &err) != 0)
            goto fail;
        float *lf = malloc(sizeof(float) * n), *of = malloc(sizeof(float) * 4 * n);
        float sc[2] = {(float)sin(theta), (float)cos(theta)};
        if (!lf || !of) {
            irid_fail(&err, "out of memory");
            irid_film_device_free(&fd);
            goto fail;
        }
        for (int i = 0; i < n; i++)
            lf[i] = (float)lam[i];
        int rc = irid_film_device_eval(&fd, 1, n, lf, sc, of, NULL, &err);
        irid_film_device_free(&fd);
        for (int i = 0; rc == 0 && i < n; i++)
            for (int c = 0; c < 4; c++)
                res[4 * i + c] = of[c * n + i];
        free(lf);
        free(of);
        if (rc != 0)
            goto fail;
    }
    printf("wavelength_nm,Rs,Rp,Ts,Tp\n");
    for (int i = 0; i < n; i++)
        printf("%.10g,%.9g,%.9g,%.9g,%.9g\n", lam[i], res[4 * i], res[4 * i + 1], res[4 * i + 2],
               res[4 * i + 3]);
    if (chart) {
        /* the open device (its film program is cached by now), or the host
         * reference when --reference was asked for */
        irid_film_chart_options co = {reference ? NULL : &cl};
        if (irid_film_chart_ex(&stack, chart, &co, &err) != 0)
            goto fail;
    }
    if (chart)
        fprintf(stderr, "irid film: wrote %s\n", chart);
    status = 0;
fail:
    if (status)
        fprintf(stderr, "irid film: %s\n", err.msg);
    if (have_cl)
        irid_cl_close(&cl);
    free(lam);
    free(res);
    irid_stack_free(&stack);
    return status;
}
