/* irid: cli.h -- the subcommands and the options they share. */
#ifndef IRID_CLI_H
#define IRID_CLI_H

typedef struct irid_cli {
    int device;  /* --device N; -1: $IRID_DEVICE or 0 */
    int verbose; /* --verbose */
} irid_cli;

int irid_cmd_devices(const irid_cli *cli, int argc, char **argv);
int irid_cmd_selftest(const irid_cli *cli, int argc, char **argv);
int irid_cmd_film(const irid_cli *cli, int argc, char **argv);      /* cmd_film.c */
int irid_cmd_distance(const irid_cli *cli, int argc, char **argv);  /* cmd_distance.c */
int irid_cmd_intersect(const irid_cli *cli, int argc, char **argv); /* cmd_intersect.c */
int irid_cmd_render(const irid_cli *cli, int argc, char **argv);    /* cmd_render.c */

#endif
