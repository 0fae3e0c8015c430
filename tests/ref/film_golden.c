/* irid: tests/film_golden.c */
#include "ref/film_golden.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/fileutil.h"

static int parse_row(char *line, golden_row *r)
{
    char *f[12];
    int nf = 0;
    for (char *p = line; nf < 12;) {
        f[nf++] = p;
        char *c = strchr(p, ',');
        if (!c)
            break;
        *c = '\0';
        p = c + 1;
    }
    if (nf != 11)
        return -1;
    r->stack = atoi(f[0]);
    r->angle_deg = strtod(f[1], NULL);
    r->lambda = strtod(f[2], NULL);
    r->n[0] = strtod(f[3], NULL);
    r->k[0] = 0;
    r->d[0] = 0;
    int m = 1;
    for (char *p = f[6]; *p && m < 63;) {
        char *e;
        r->n[m] = strtod(p, &e);
        if (*e != '/')
            return -1;
        r->k[m] = strtod(e + 1, &e);
        if (*e != '/')
            return -1;
        r->d[m] = strtod(e + 1, &e);
        m++;
        if (*e == ';')
            e++;
        p = e;
    }
    r->n[m] = strtod(f[4], NULL);
    r->k[m] = strtod(f[5], NULL);
    r->d[m] = 0;
    r->nmedia = m + 1;
    for (int c = 0; c < 4; c++)
        r->R[c] = strtod(f[7 + c], NULL);
    return 0;
}

int golden_load(const char *path, golden_row **rows)
{
    char *text;
    irid_err err;
    if (irid_read_file(path, &text, NULL, &err) != 0) {
        fprintf(stderr, "FAIL: %s\n", err.msg);
        return -1;
    }
    int cap = 2048, n = 0, header = 0;
    *rows = malloc(sizeof(golden_row) * cap);
    for (char *line = text; line && *line;) {
        char *nl = strchr(line, '\n');
        if (nl)
            *nl = '\0';
        if (line[0] != '#' && line[0]) {
            if (!header) {
                header = 1;
                if (strcmp(line, "stack,angle_deg,wavelength_nm,ambient_n,substrate_n,"
                                 "substrate_k,layers,Rs,Rp,Ts,Tp") != 0) {
                    fprintf(stderr, "FAIL: %s: unexpected header\n", path);
                    return -1;
                }
            } else {
                if (n == cap)
                    *rows = realloc(*rows, sizeof(golden_row) * (cap *= 2));
                if (parse_row(line, &(*rows)[n]) != 0) {
                    fprintf(stderr, "FAIL: %s: bad row %d\n", path, n + 1);
                    return -1;
                }
                n++;
            }
        }
        line = nl ? nl + 1 : NULL;
    }
    free(text);
    return n;
}
