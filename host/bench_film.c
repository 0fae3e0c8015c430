/* irid: bench_film.c -- `irid bench film` (not implemented yet). */
#include <stdio.h>

#include "cli.h"

int irid_bench_film(const irid_cli *cli, int argc, char **argv)
{
    (void)cli;
    (void)argc;
    (void)argv;
    fprintf(stderr, "irid: 'bench film' is not implemented yet\n");
    return 2;
}
