/* irid: cmd_distance.c -- `irid distance` (not implemented yet). */
#include <stdio.h>

#include "cli.h"

int irid_cmd_distance(const irid_cli *cli, int argc, char **argv)
{
    (void)cli;
    (void)argc;
    (void)argv;
    fprintf(stderr, "irid: 'distance' is not implemented yet\n");
    return 2;
}
