/* irid: csv.h -- CSV files of numbers. */
#ifndef IRID_CSV_H
#define IRID_CSV_H

#include "base/irid_error.h"

/* A CSV file of rows of `ncols` numbers separated by commas (spaces around
 * them allowed).  The first line may be a header (it is skipped when its
 * first field is not a number); blank lines are skipped.  *rows receives
 * ncols * *nrows doubles (malloc'd).  A bad line is an error naming
 * path:line:column. */
int irid_read_csv_rows(const char *path, int ncols, double **rows, int *nrows, irid_err *err);

#endif
