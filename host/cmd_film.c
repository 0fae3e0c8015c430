/* irid: cmd_film.c -- `irid film` (not implemented yet). */
#include <stdio.h>

#include "cli.h"

int irid_cmd_film(const irid_cli *cli, int argc, char **argv)
{
    (void)cli;
    (void)argc;
    (void)argv;
    fprintf(stderr, "irid: 'film' is not implemented yet\n");
    return 2;
}
