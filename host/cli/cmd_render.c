/* irid: cmd_render.c -- `irid render SCENE.json -o OUT.exr ...`: load the
 * scene, resolve it into a render job, render it in tiles and write the EXR
 * and the PNG preview; end with a one-line summary. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "render/merge.h"
#include "render/render.h"
#include "render/render_scene.h"
#include "scene/scene.h"

/* The progress bar on stderr (a terminal only), redrawn after each tile and
 * ended with a newline after the last. */
static void progress_bar(void *user, int done, int total, double el, long long samples)
{
    (void)user;
    double eta = done > 0 ? el * (total - done) / done : 0;
    int bar = 30, fill = total ? done * bar / total : bar;
    fprintf(stderr, "\r[");
    for (int i = 0; i < bar; i++)
        fputc(i < fill ? '#' : '.', stderr);
    fprintf(stderr, "] %d/%d tiles  %.3g samples/s  ETA %.0f s ", done, total,
            el > 0 ? samples / el : 0.0, eta);
    if (done >= total)
        fputc('\n', stderr);
    fflush(stderr);
}

static int usage(void)
{
    fprintf(stderr,
            "usage: irid render SCENE.json -o OUT.exr [--png OUT.png] [--width W --height H]\n"
            "                   [--spp N] [--wavelengths K] [--seed S] [--exposure EV]\n"
            "                   [--spectral-exr OUT.exr]\n"
            "                   [--crop X0,X1,Y0,Y1] [--samples A:B] [--tile I/N] [--piece]\n"
            "                   [--tile-size N]\n"
            "                   [--device N|N,M,...|all] [--verbose]\n"
            "  --crop, --samples, --tile and --piece write a piece (sums and header for\n"
            "  'irid merge'); --tile I/N: the I-th of N bands of rows (docs/renderer.md);\n"
            "  --tile-size: the render tile edge in pixels (pixels do not depend on it)\n");
    return 2;
}

/* ---- the piece options (--crop, --samples, --tile, --piece) ---- */
typedef struct piece_opts {
    int crop, samples, tile, piece; /* given */
    int x0, x1, y0, y1;
    int s0, s1;
    int tile_i, tile_n;
    int tile_size; /* --tile-size N: the render tile edge (0: the scene's) */
} piece_opts;

/* 1 when argv[*i] is a piece option (its value consumed), 0 when not one,
 * -1 when one with a bad value */
static int parse_piece_opt(int argc, char **argv, int *i, piece_opts *po)
{
    const char *a = argv[*i];
    const char *v = *i + 1 < argc ? argv[*i + 1] : NULL;
    char tail;
    if (strcmp(a, "--piece") == 0) {
        po->piece = 1;
        return 1;
    }
    if (strcmp(a, "--crop") == 0) {
        if (!v || sscanf(v, "%d,%d,%d,%d%c", &po->x0, &po->x1, &po->y0, &po->y1, &tail) != 4)
            return -1;
        po->crop = 1;
    } else if (strcmp(a, "--samples") == 0) {
        if (!v || sscanf(v, "%d:%d%c", &po->s0, &po->s1, &tail) != 2)
            return -1;
        po->samples = 1;
    } else if (strcmp(a, "--tile-size") == 0) {
        if (!v || sscanf(v, "%d%c", &po->tile_size, &tail) != 1 || po->tile_size < 1 ||
            po->tile_size > 4096)
            return -1;
    } else if (strcmp(a, "--tile") == 0) {
        if (!v || sscanf(v, "%d/%d%c", &po->tile_i, &po->tile_n, &tail) != 2)
            return -1;
        po->tile = 1;
    } else {
        return 0;
    }
    (*i)++;
    return 1;
}

/* The device names, joined, for the piece header */
static void device_names(const irid_cl *cls, int n, char *out, size_t cap)
{
    out[0] = '\0';
    for (int i = 0; i < n; i++) {
        size_t l = strlen(out);
        snprintf(out + l, cap - l, "%s%d: %s (%s, %s)", i ? " + " : "", cls[i].device_index,
                 cls[i].device_name, cls[i].platform_name, cls[i].driver_version);
    }
}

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

int irid_cmd_render(const irid_cli *cli, int argc, char **argv)
{
    const char *scene_path = NULL, *exr = NULL, *png = NULL, *spectral_exr = NULL;
    long width = 0, height = 0, spp = 0, wl = 0, seed = -1;
    double exposure = 0;
    piece_opts po;
    memset(&po, 0, sizeof po);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int more = i + 1 < argc;
        int pr = parse_piece_opt(argc, argv, &i, &po);
        if (pr < 0) {
            fprintf(stderr, "irid render: bad or incomplete option '%s' (--crop X0,X1,Y0,Y1, "
                            "--samples A:B, --tile I/N)\n", a);
            return usage();
        }
        if (pr > 0)
            continue;
        if ((strcmp(a, "-o") == 0 || strcmp(a, "--output") == 0) && more)
            exr = argv[++i];
        else if (strcmp(a, "--png") == 0 && more)
            png = argv[++i];
        else if (strcmp(a, "--spectral-exr") == 0 && more)
            spectral_exr = argv[++i];
        else if (strcmp(a, "--width") == 0 && more && parse_int(argv[i + 1], 1, 16384, &width))
            i++;
        else if (strcmp(a, "--height") == 0 && more && parse_int(argv[i + 1], 1, 16384, &height))
            i++;
        else if (strcmp(a, "--spp") == 0 && more && parse_int(argv[i + 1], 1, 1048576, &spp))
            i++;
        else if (strcmp(a, "--wavelengths") == 0 && more && parse_int(argv[i + 1], 4, 64, &wl))
            i++;
        else if (strcmp(a, "--seed") == 0 && more && parse_int(argv[i + 1], 0, 4294967295L, &seed))
            i++;
        else if (strcmp(a, "--exposure") == 0 && more)
            exposure = atof(argv[++i]);
        else if (a[0] != '-' && !scene_path)
            scene_path = a;
        else {
            fprintf(stderr, "irid render: bad or incomplete option '%s'\n", a);
            return usage();
        }
    }
    if (!scene_path || !exr) {
        fprintf(stderr, "irid render: give a SCENE.json and -o OUT.exr\n");
        return usage();
    }
    irid_err err;
    irid_scene sc;
    if (irid_scene_load(scene_path, &sc, &err) != 0) {
        fprintf(stderr, "irid render: %s\n", err.msg);
        return 1;
    }
    if (width)
        sc.camera.width = (int)width;
    if (height)
        sc.camera.height = (int)height;
    if (spp)
        sc.render.spp = (int)spp;
    if (wl)
        sc.render.wavelengths = (int)wl;
    if (seed >= 0)
        sc.render.seed = (uint32_t)seed;
    int status = 1;
    irid_render_job job;
    irid_cl cl;
    memset(&cl, 0, sizeof cl);
    int have_cl = 0;
    irid_cl *cls = NULL; /* several devices */
    int ncl = 0;
    int tiles_per_device[IRID_CLI_MAX_DEVICES] = {0};
    float *xyz = NULL, *accum = NULL;
    memset(&job, 0, sizeof job);
    if (irid_scene_validate(&sc, &err) != 0 || irid_render_job_from_scene(&sc, &job, &err) != 0)
        goto fail;
    if (po.tile_size)
        job.tile = po.tile_size;
    int is_piece = po.crop || po.samples || po.tile || po.piece;
    int multi = cli->all_devices || cli->ndevices > 1;
    if (po.crop && po.tile) {
        irid_fail(&err, "--crop and --tile both choose the window: give one");
        goto fail;
    }
    if (spectral_exr && (is_piece || multi)) {
        irid_fail(&err, "--spectral-exr renders the whole image on one device: not with --crop, "
                        "--samples, --tile, --piece or several devices");
        goto fail;
    }
    if (multi) {
        cls = calloc(IRID_CLI_MAX_DEVICES, sizeof *cls);
        if (!cls) {
            irid_fail(&err, "out of memory");
            goto fail;
        }
        if (irid_cl_open_many(cls, IRID_CLI_MAX_DEVICES, cli->all_devices ? NULL : cli->devices,
                              cli->ndevices, &ncl, &err) != 0)
            goto fail;
    } else {
        if (irid_cl_open(&cl, cli->device, &err) != 0)
            goto fail;
        have_cl = 1;
    }
    cl.verbose = cli->verbose;
    irid_render_region reg = irid_render_region_full(&job);
    if (po.crop)
        reg.x0 = po.x0, reg.x1 = po.x1, reg.y0 = po.y0, reg.y1 = po.y1;
    if (po.tile && irid_render_tile_split(&job, po.tile_i, po.tile_n, &reg, &err) != 0)
        goto fail;
    if (po.samples)
        reg.sample0 = po.s0, reg.sample1 = po.s1;
    if (irid_render_region_check(&job, &reg, &err) != 0)
        goto fail;
    int rw = reg.x1 - reg.x0, rh = reg.y1 - reg.y0;
    xyz = malloc(sizeof(float) * 3 * (size_t)rw * rh);
    if (!xyz) {
        irid_fail(&err, "out of memory for a %dx%d image", job.width, job.height);
        goto fail;
    }
    if (spectral_exr) { /* 41 bins, 380-780 nm every 10 nm */
        job.spectral_bins = 41;
        job.spectral = malloc(sizeof(float) * 41 * (size_t)job.width * job.height);
        if (!job.spectral) {
            irid_fail(&err, "out of memory for a %dx%d spectral image", job.width, job.height);
            goto fail;
        }
    }
    if (isatty(2))
        job.progress = progress_bar;
    irid_render_stats st;
    irid_cl *use = multi ? cls : &cl;
    int nuse = multi ? ncl : 1;
    if (!is_piece && !multi) {
        if (irid_render_run(&cl, &job, xyz, &st, &err) != 0)
            goto fail;
    } else {
        accum = malloc(sizeof(float) * 4 * (size_t)rw * rh);
        if (!accum) {
            irid_fail(&err, "out of memory for a %dx%d image", rw, rh);
            goto fail;
        }
        if (irid_render_run_region(use, nuse, &job, &reg, accum, &st, tiles_per_device, &err) != 0)
            goto fail;
        irid_render_accum_mean(accum, (size_t)rw * rh, xyz);
    }
    if (spectral_exr && irid_render_write_spectral(job.spectral, job.spectral_bins, job.width,
                                                   job.height, spectral_exr, &err) != 0)
        goto fail;
    if (cli->verbose)
        fprintf(stderr, "irid: %s\n", st.features);
    if (is_piece) {
        irid_piece_info info;
        memset(&info, 0, sizeof info);
        irid_piece_info_from_job(&info, &job);
        info.region = reg;
        snprintf(info.version, sizeof info.version, "%s", IRID_VERSION);
        device_names(use, nuse, info.device, sizeof info.device);
        snprintf(info.scene_file, sizeof info.scene_file, "%s", scene_path);
        if (po.tile)
            snprintf(info.split, sizeof info.split, "%d/%d", po.tile_i, po.tile_n);
        if (irid_scene_content_hash(&sc, info.scene_hash, &err) != 0 ||
            irid_piece_write(exr, &info, accum, &err) != 0 ||
            (png && irid_render_write(xyz, rw, rh, NULL, png, exposure, &err) != 0))
            goto fail;
        printf("piece of %s: crop %d,%d,%d,%d of %dx%d, samples %d:%d of %d, scene %s\n", scene_path,
               reg.x0, reg.x1, reg.y0, reg.y1, job.width, job.height, reg.sample0, reg.sample1,
               job.spp, info.scene_hash);
    } else if (irid_render_write(xyz, job.width, job.height, exr, png, exposure, &err) != 0) {
        goto fail;
    }
    if (multi) {
        printf("devices:");
        for (int i = 0; i < ncl; i++)
            printf(" %d (%s) %d tiles%s", use[i].device_index, use[i].device_name,
                   tiles_per_device[i], i + 1 < ncl ? "," : "\n");
    }
    printf("rendered %s: %dx%d, %d spp, %d wavelengths in %.2f s, %.3g samples/s, peak RSS %.0f MB"
           " -> %s%s%s%s%s\n",
           scene_path, rw, rh, reg.sample1 - reg.sample0, job.wavelengths, st.seconds,
           st.samples_per_s, st.peak_rss_kb / 1024.0, exr, png ? ", " : "", png ? png : "",
           spectral_exr ? ", " : "", spectral_exr ? spectral_exr : "");
    if (st.march_steps > 0) {
        double ns = (double)rw * rh * (reg.sample1 - reg.sample0);
        printf("march: %.3g steps and %.3g distance queries per sample (%.1f%% by Bezier clipping), "
               "%lld ray segments out of steps\n",
               st.march_steps / ns, st.march_queries / ns,
               st.march_queries ? 100.0 * st.march_clipped / st.march_queries : 0.0, st.march_exhausted);
        if (st.march_exhausted > 0)
            fprintf(stderr,
                    "irid: warning: %lld marched ray segments ran out of steps (render.march.max_steps = %d) "
                    "and were taken as misses; raise max_steps or the step\n",
                    st.march_exhausted, job.march_max_steps);
    }
    status = 0;
fail:
    if (status)
        fprintf(stderr, "irid render: %s\n", err.msg);
    free(xyz);
    free(accum);
    if (cls)
        irid_cl_close_many(cls, ncl);
    free(cls);
    free(job.spectral);
    irid_render_job_free(&job);
    if (have_cl)
        irid_cl_close(&cl);
    irid_scene_free(&sc);
    return status;
}
