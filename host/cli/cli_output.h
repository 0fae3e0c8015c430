/* irid: cli_output.h -- what the CSV subcommands (irid distance, irid
 * intersect) share: their command line, and how they hand over their
 * output: atomically to --output FILE, or to stdout. */
#ifndef IRID_CLI_OUTPUT_H
#define IRID_CLI_OUTPUT_H

#include <stdio.h>

#include "base/strbuf.h"
#include "cli.h"
#include "cl/cl_runtime.h"
#include "geom/bezier_device.h"
#include "geom/patches.h"

/* `irid CMD PATCHES FILE.csv [--reference] [--brute] [--tmin T] [--output F]`. */
typedef struct irid_cli_csv_args {
    const char *paths[2]; /* PATCHES and the CSV */
    const char *output;   /* --output, or NULL for stdout */
    int reference;        /* --reference */
    int brute;            /* --brute */
    double tmin;          /* --tmin (0 unless given; accepted only with_tmin) */
} irid_cli_csv_args;

/* The usage text: head (the synopsis and the PATCHES and CSV lines), the
 * shared options, extra (a command's own option lines, or "") before
 * --output. */
void irid_cli_csv_usage(FILE *f, const char *head, const char *extra);

/* Parse argv[1..argc-1] into a.  Returns -1 when the command should go on,
 * else its exit status: 0 after --help / -h (usage on stdout), 2 on a usage
 * error (the message and usage on stderr). */
int irid_cli_csv_parse(const char *cmd, int argc, char **argv, int with_tmin, void (*usage)(FILE *),
                       irid_cli_csv_args *a);

/* One run of a CSV subcommand: its arguments, the model, the rows read,
 * and for the float kernel (no --reference) the device, the kernel's scene
 * and the rows as floats with room for the kernel's output. */
typedef struct irid_cli_csv_job {
    const char *cmd; /* "distance", "intersect" */
    irid_cli_csv_args args;
    irid_patch_model m;
    double *rows; /* n rows of cols values, as read */
    int n, cols;
    irid_cl cl;
    irid_bz_scene scene;
    float *in, *outf; /* kernel only: n cols floats; n out_floats floats */
    int *outi;        /* kernel only: n out_ints ints */
    int have_m, have_cl, have_scene;
    irid_strbuf sb; /* the CSV, starting with its header line */
} irid_cli_csv_job;

/* Parse the command line, load PATCHES, read the CSV and, unless
 * --reference, open the device and the kernel's scene.  Returns -1 when the
 * command should go on (and end with irid_cli_csv_finish), else its exit
 * status, everything released ("irid CMD: ..." printed). */
int irid_cli_csv_start(irid_cli_csv_job *j, const char *cmd, const irid_cli *cli, int argc, char **argv,
                       int with_tmin, void (*usage)(FILE *), int cols, const char *header, int out_floats,
                       int out_ints);

/* Write the CSV when ok (to --output, else stdout), release everything and
 * return the command's exit status. */
int irid_cli_csv_finish(irid_cli_csv_job *j, int ok);

/* Write sb to `path` (atomically) or, when path is NULL, to stdout.  On
 * failure prints "irid CMD: ..." to stderr and returns -1. */
int irid_cli_write_output(const char *cmd, const irid_strbuf *sb, const char *path);

#endif
