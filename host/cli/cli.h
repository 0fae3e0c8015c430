/* irid: cli.h -- the subcommands and the options they share. */
#ifndef IRID_CLI_H
#define IRID_CLI_H

#define IRID_CLI_MAX_DEVICES 64

typedef struct irid_cli {
    int device;  /* --device N; -1: $IRID_DEVICE or 0.  With a list or 'all', the
                    first device (the one every command but render uses) */
    int verbose; /* --verbose */
    /* --device all (all_devices = 1) or --device 0,2 (ndevices > 1): the
       devices `irid render` splits its tiles across */
    int all_devices;
    int ndevices;
    int devices[IRID_CLI_MAX_DEVICES];
} irid_cli;

int irid_cmd_devices(const irid_cli *cli, int argc, char **argv);
int irid_cmd_selftest(const irid_cli *cli, int argc, char **argv);
int irid_cmd_film(const irid_cli *cli, int argc, char **argv);      /* cmd_film.c */
int irid_cmd_distance(const irid_cli *cli, int argc, char **argv);  /* cmd_distance.c */
int irid_cmd_intersect(const irid_cli *cli, int argc, char **argv); /* cmd_intersect.c */
int irid_cmd_render(const irid_cli *cli, int argc, char **argv);    /* cmd_render.c */
int irid_cmd_merge(const irid_cli *cli, int argc, char **argv);     /* cmd_merge.c */

#endif
