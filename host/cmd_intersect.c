/* irid: cmd_intersect.c -- `irid intersect` (not implemented yet). */
#include <stdio.h>

#include "cli.h"

int irid_cmd_intersect(const irid_cli *cli, int argc, char **argv)
{
    (void)cli;
    (void)argc;
    (void)argv;
    fprintf(stderr, "irid: 'intersect' is not implemented yet\n");
    return 2;
}
