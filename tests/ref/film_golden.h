/* irid: tests/film_golden.h -- reader of tests/data/film_golden.csv (rows made
 * by tests/oracle/film_golden.py with the Python tmm package). */
#ifndef IRID_TEST_FILM_GOLDEN_H
#define IRID_TEST_FILM_GOLDEN_H

#include "film/stack.h"

typedef struct golden_row {
    int stack;
    double angle_deg, lambda;
    int nmedia;
    double n[64], k[64], d[64];
    double R[4]; /* Rs, Rp, Ts, Tp */
} golden_row;

/* Read all rows; returns the count, or -1 (message on stderr). */
int golden_load(const char *path, golden_row **rows);

#endif
