/* irid: render_options.c -- the command line of `irid render`. */
#include "render_options.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int parse_int(const char *s, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno || end == s || *end || v < lo || v > hi)
        return 0;
    *out = v;
    return 1;
}

int irid_cli_parse_render_options(int argc, char **argv, irid_render_options *out, char *err,
                                  size_t cap)
{
    memset(out, 0, sizeof *out);
    out->seed = -1;
    if (cap)
        err[0] = '\0';
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int more = i + 1 < argc;
        if ((strcmp(a, "-o") == 0 || strcmp(a, "--output") == 0) && more)
            out->exr = argv[++i];
        else if (strcmp(a, "--png") == 0 && more)
            out->png = argv[++i];
        else if (strcmp(a, "--spectral-exr") == 0 && more)
            out->spectral_exr = argv[++i];
        else if (strcmp(a, "--width") == 0 && more && parse_int(argv[i + 1], 1, 16384, &out->width))
            i++;
        else if (strcmp(a, "--height") == 0 && more &&
                 parse_int(argv[i + 1], 1, 16384, &out->height))
            i++;
        else if (strcmp(a, "--spp") == 0 && more && parse_int(argv[i + 1], 1, 1048576, &out->spp))
            i++;
        else if (strcmp(a, "--wavelengths") == 0 && more &&
                 parse_int(argv[i + 1], 4, 64, &out->wavelengths))
            i++;
        else if (strcmp(a, "--seed") == 0 && more &&
                 parse_int(argv[i + 1], 0, 4294967295L, &out->seed))
            i++;
        else if (strcmp(a, "--exposure") == 0 && more)
            out->exposure = atof(argv[++i]);
        else if (a[0] != '-' && !out->scene_path)
            out->scene_path = a;
        else {
            snprintf(err, cap, "bad or incomplete option '%s'", a);
            return -1;
        }
    }
    if (!out->scene_path || !out->exr) {
        snprintf(err, cap, "give a SCENE.json and -o OUT.exr");
        return -1;
    }
    return 0;
}
