/* irid: main.c -- command-line front: global options, then a subcommand.
 * The CLI, not the library, owns the process: it installs the log sink that
 * prints the library's warnings (and, with --verbose, its notes) and points
 * PoCL's cache below irid's before any OpenCL call. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/log.h"
#include "cl/cl_runtime.h"
#include "cli.h"

#ifndef IRID_VERSION
#define IRID_VERSION "0.1.0"
#endif

typedef struct command {
    const char *name;
    int (*run)(const irid_cli *, int, char **);
    const char *help;
} command;

static const command commands[] = {
    {"devices", irid_cmd_devices, "list OpenCL devices"},
    {"selftest", irid_cmd_selftest, "check the complex-arithmetic kernels against host double"},
    {"film", irid_cmd_film, "reflectance and transmittance of a multilayer stack (CSV, chart)"},
    {"distance", irid_cmd_distance, "point-to-Bezier-surface distances (CSV)"},
    {"intersect", irid_cmd_intersect, "ray-Bezier-patch intersections (CSV)"},
    {"render", irid_cmd_render, "render a scene to EXR (and a PNG preview), or a piece of it"},
    {"merge", irid_cmd_merge, "assemble the pieces of a render into one image"},
};
#define NCOMMANDS ((int)(sizeof commands / sizeof commands[0]))

static void usage(FILE *f)
{
    fprintf(f, "irid %s -- spectral renderer of iridescent natural surfaces\n\n"
               "usage: irid [--device N|N,M,...|all] [--verbose] COMMAND [ARGS]\n\ncommands:\n",
            IRID_VERSION);
    for (int i = 0; i < NCOMMANDS; i++)
        fprintf(f, "  %-10s %s\n", commands[i].name, commands[i].help);
    fprintf(f, "\nenvironment: IRID_DEVICE (device number), IRID_KERNEL_DIR (load kernels from\n"
               "disk), IRID_CACHE_DIR (compiled-kernel cache, 'off' to disable), IRID_WIDTH\n"
               "(lane width override), IRID_FILM_TABLE_NODES (NC,NL: the film tables' cosine\n"
               "and wavelength nodes, for studies of their error; default 1025,801)\n");
}

/* "irid: MESSAGE" on stderr; verbose notes only with --verbose */
static void log_to_stderr(void *user, irid_log_level level, const char *msg)
{
    const irid_cli *cli = user;
    if (level == IRID_LOG_VERBOSE && !cli->verbose)
        return;
    fprintf(stderr, "irid: %s\n", msg);
}

/* POCL_CACHE_DIR below irid's cache unless the user set it; it must be set
 * before the ICD loader initialises PoCL (the first clGetPlatformIDs). */
static void pocl_cache_env(void)
{
    char dir[1200];
    irid_cl_pocl_cache_dir(dir, sizeof dir);
    if (dir[0] && !getenv("POCL_CACHE_DIR"))
        setenv("POCL_CACHE_DIR", dir, 0);
}

/* --device N, N,M,... (distinct, at most IRID_CLI_MAX_DEVICES) or all */
static int parse_devices(const char *s, irid_cli *cli)
{
    cli->all_devices = 0;
    cli->ndevices = 0;
    if (strcmp(s, "all") == 0) {
        cli->all_devices = 1;
        cli->device = 0;
        return 0;
    }
    const char *p = s;
    for (;;) {
        char *end;
        if (*p < '0' || *p > '9') {
            fprintf(stderr, "irid: --device '%s' is not a device number, a list N,M,... or 'all'\n", s);
            return -1;
        }
        long v = strtol(p, &end, 10);
        if ((*end && *end != ',') || v < 0 || v > 1000000) {
            fprintf(stderr, "irid: --device '%s' is not a device number, a list N,M,... or 'all'\n", s);
            return -1;
        }
        for (int k = 0; k < cli->ndevices; k++)
            if (cli->devices[k] == v) {
                fprintf(stderr, "irid: --device '%s' names device %ld twice\n", s, v);
                return -1;
            }
        if (cli->ndevices == IRID_CLI_MAX_DEVICES) {
            fprintf(stderr, "irid: --device '%s' names more than %d devices\n", s,
                    IRID_CLI_MAX_DEVICES);
            return -1;
        }
        cli->devices[cli->ndevices++] = (int)v;
        if (!*end)
            break;
        p = end + 1;
    }
    cli->device = cli->devices[0];
    return 0;
}

int main(int argc, char **argv)
{
    irid_cli cli;
    memset(&cli, 0, sizeof cli);
    cli.device = -1;
    /* Pull global options out of argv wherever they appear. */
    int n = 1;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--device") == 0) {
            if (i + 1 >= argc) {
                fprintf(stderr, "irid: --device needs a device number, a list N,M,... or 'all'\n");
                return 2;
            }
            if (parse_devices(argv[++i], &cli) != 0)
                return 2;
        } else if (strcmp(argv[i], "--verbose") == 0 || strcmp(argv[i], "-v") == 0) {
            cli.verbose = 1;
        } else {
            argv[n++] = argv[i];
        }
    }
    argc = n;
    irid_log_set_sink(log_to_stderr, &cli);
    pocl_cache_env();
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
        strcmp(argv[1], "help") == 0) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("irid %s\n", IRID_VERSION);
        return 0;
    }
    for (int i = 0; i < NCOMMANDS; i++)
        if (strcmp(argv[1], commands[i].name) == 0)
            return commands[i].run(&cli, argc - 1, argv + 1);
    fprintf(stderr, "irid: unknown command '%s' (try 'irid --help')\n", argv[1]);
    return 2;
}
