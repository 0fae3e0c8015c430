/* irid: bench_distance_native.c -- placeholder, being written. */
#include <stdio.h>

#include "cli.h"

int irid_bench_distance_native(const irid_cli *cli, int argc, char **argv)
{
    (void)cli;
    (void)argc;
    (void)argv;
    fprintf(stderr, "irid bench: not implemented yet\n");
    return 2;
}
