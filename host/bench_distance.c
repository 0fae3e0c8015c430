/* irid: bench_distance.c -- `irid bench distance` (not implemented yet). */
#include <stdio.h>

#include "cli.h"

int irid_bench_distance(const irid_cli *cli, int argc, char **argv)
{
    (void)cli;
    (void)argc;
    (void)argv;
    fprintf(stderr, "irid: 'bench distance' is not implemented yet\n");
    return 2;
}
