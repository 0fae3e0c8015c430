/* irid: cmd_merge.c -- `irid merge OUT.exr PIECES... [--png OUT.png]
 * [--allow-gaps]`: check the pieces of a render against each other (scene,
 * options, overlaps, gaps, sample ranges; render/merge.h) and write the
 * assembled image as `irid render` writes a one-shot render. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "render/merge.h"

static int usage(void)
{
    fprintf(stderr, "usage: irid merge OUT.exr PIECE.exr... [--png OUT.png] [--exposure EV]\n"
                    "                  [--allow-gaps]\n");
    return 2;
}

int irid_cmd_merge(const irid_cli *cli, int argc, char **argv)
{
    (void)cli;
    const char *out = NULL, *png = NULL;
    int allow_gaps = 0;
    double exposure = 0;
    const char **pieces = malloc(sizeof *pieces * (size_t)(argc > 0 ? argc : 1));
    int n = 0;
    if (!pieces) {
        fprintf(stderr, "irid merge: out of memory\n");
        return 1;
    }
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--png") == 0 && i + 1 < argc)
            png = argv[++i];
        else if (strcmp(a, "--exposure") == 0 && i + 1 < argc)
            exposure = atof(argv[++i]);
        else if (strcmp(a, "--allow-gaps") == 0)
            allow_gaps = 1;
        else if (a[0] == '-' && a[1]) {
            fprintf(stderr, "irid merge: bad or incomplete option '%s'\n", a);
            free(pieces);
            return usage();
        } else if (!out)
            out = a;
        else
            pieces[n++] = a;
    }
    if (!out || n < 1) {
        fprintf(stderr, "irid merge: give OUT.exr and at least one piece\n");
        free(pieces);
        return usage();
    }
    irid_err err;
    irid_merge_result m;
    float *xyz = NULL;
    int status = 1;
    if (irid_merge(pieces, n, allow_gaps, &m, &err) != 0)
        goto fail;
    size_t npix = (size_t)m.info.width * m.info.height;
    xyz = malloc(sizeof(float) * 3 * npix);
    if (!xyz) {
        irid_fail(&err, "out of memory");
        goto fail;
    }
    irid_render_accum_mean(m.accum, npix, xyz);
    if (irid_render_write(xyz, m.info.width, m.info.height, out, png, exposure, &err) != 0)
        goto fail;
    if (m.ndevices > 1)
        fprintf(stderr, "irid: note: the pieces come from %d different devices\n", m.ndevices);
    printf("merged %d pieces of %s (scene %s): %dx%d, %d spp%s -> %s%s%s\n", n, m.info.scene_file,
           m.info.scene_hash, m.info.width, m.info.height, m.info.spp,
           m.gap_pixels ? " (with gaps, black)" : "", out, png ? ", " : "", png ? png : "");
    if (m.gap_pixels)
        printf("gaps: %lld pixels not covered\n", m.gap_pixels);
    status = 0;
    irid_merge_result_free(&m);
fail:
    if (status)
        fprintf(stderr, "irid merge: %s\n", err.msg);
    free(xyz);
    free(pieces);
    return status;
}
