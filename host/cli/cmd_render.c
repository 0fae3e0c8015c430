/* irid: cmd_render.c -- `irid render SCENE.json -o OUT.exr ...`: load the
 * scene, resolve it into a render job, render it in tiles and write the EXR
 * and the PNG preview; end with a one-line summary. */
#define _DEFAULT_SOURCE /* realpath */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "base/fileutil.h"
#include "cli.h"
#include "render_options.h"
#include "render/merge.h"
#include "render/render.h"
#include "render/render_scene.h"
#include "scene/scene.h"

/* Wall-clock milliseconds, for the --verbose timing line (bench/tiles.sh reads
 * it to split a piece's time into its per-process overheads). */
static double wall_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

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
            "                   [--spectral-exr OUT.exr] [--force-memory]\n"
            "                   [--crop X0,X1,Y0,Y1] [--samples A:B] [--tile I/N] [--piece]\n"
            "                   [--tile-size N] [--set KEY=VALUE]... [--no-partial]\n"
            "                   [--resume PARTIAL.exr] [--sandbox]\n"
            "                   [--device N|N,M,...|all] [--verbose]\n"
            "  --set KEY=VALUE override a value of the scene file: KEY a dotted path into\n"
            "                  its JSON (camera.from, render.march.mode, objects.0.name;\n"
            "                  numbers index arrays), VALUE JSON ([0,3,5], 2.5, \"fixed\") or\n"
            "                  a bare word taken as a string (chain); checked as the file\n"
            "                  is; repeatable, in order (a later one wins).  --width,\n"
            "                  --height, --spp, --wavelengths, --seed and --tile-size win\n"
            "                  over the scene, --set included, wherever they stand\n"
            "  --force-memory  render even when the output buffers' estimate exceeds the\n"
            "                  physical memory (IRID_MEMORY_MB overrides that figure)\n"
            "  --crop, --samples, --tile and --piece write a piece (sums and header for\n"
            "  'irid merge'); --tile I/N: the I-th of N bands of rows (docs/renderer.md);\n"
            "  --tile-size: the render tile edge in pixels (pixels do not depend on it)\n"
            "  SIGINT/SIGTERM stop the render at the next launch and write the samples done\n"
            "  so far to -o as a partial render (its header: irid.done; --png: its preview;\n"
            "  exit 130/143); --no-partial writes nothing instead\n"
            "  --resume PARTIAL.exr  finish that partial render (give the same scene and\n"
            "                  options; -o may be the partial itself): the bytes of an\n"
            "                  uninterrupted render\n"
            "  --sandbox       refuse any file the scene names (patches, stacks, tables, the\n"
            "                  environment map) that resolves outside the scene's folder\n");
    return 2;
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

/* The signal that cancelled the render (0: none); set by the handler only. */
static volatile sig_atomic_t cancelled;

static void on_signal(int sig)
{
    cancelled = sig;
}

/* IRID_TEST_PAUSE_AFTER_LAUNCHES=N (tests only, docs/renderer.md): after N
 * launches of one sample each, say so and wait for a signal. */
static void test_pause(void *user)
{
    fprintf(stderr, "irid: test: paused after %d launches, waiting for a signal\n", *(int *)user);
    while (!cancelled)
        usleep(10000);
}

static int test_pause_after(void)
{
    const char *e = getenv("IRID_TEST_PAUSE_AFTER_LAUNCHES");
    if (!e || !*e)
        return 0;
    char *end;
    long n = strtol(e, &end, 10);
    return !*end && n > 0 && n < 1000000000L ? (int)n : 0;
}

static void catch_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

/* 1 when a and b name the same file: the same device and inode where both
 * exist, else the same resolved folder and file name. */
static int same_file(const char *a, const char *b)
{
    struct stat sa, sb;
    int ea = stat(a, &sa) == 0, eb = stat(b, &sb) == 0;
    if (ea && eb)
        return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
    if (ea != eb)
        return 0;
    char ca[PATH_MAX], cb[PATH_MAX], da[PATH_MAX], db[PATH_MAX];
    snprintf(ca, sizeof ca, "%s", a);
    snprintf(cb, sizeof cb, "%s", b);
    char *ra = realpath(dirname(ca), da), *rb = realpath(dirname(cb), db);
    snprintf(ca, sizeof ca, "%s", a);
    snprintf(cb, sizeof cb, "%s", b);
    if (!ra || !rb)
        return strcmp(a, b) == 0;
    return strcmp(da, db) == 0 && strcmp(basename(ca), basename(cb)) == 0;
}

/* The output's folder exists and a file can be created there (access and
 * an O_EXCL temporary file, removed at once). */
static int check_output(const char *path, irid_err *err)
{
    char buf[PATH_MAX];
    snprintf(buf, sizeof buf, "%s", path);
    const char *dir = dirname(buf);
    struct stat st;
    if (stat(dir, &st) != 0)
        return irid_fail(err, "%s: output folder '%s' does not exist (%s)", path, dir,
                         strerror(errno));
    if (!S_ISDIR(st.st_mode))
        return irid_fail(err, "%s: '%s' is not a folder", path, dir);
    if (access(dir, W_OK) != 0)
        return irid_fail(err, "%s: output folder '%s' is not writable (%s)", path, dir,
                         strerror(errno));
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
        return irid_fail(err, "%s: is a folder, not a file", path);
    char tmp[PATH_MAX + 64];
    int fd = irid_temp_open(path, tmp, sizeof tmp, err);
    if (fd < 0)
        return irid_fail_context(err, "%s: cannot create files in '%s'", path, dir);
    close(fd);
    unlink(tmp);
    return 0;
}

/* Bytes of memory the outputs need at once: the XYZ image, the EXR
 * writer's RGBA and planes, the PNG, the spectral image and its writer's
 * planes. */
static double output_bytes(long w, long h, int spectral)
{
    double px = (double)w * (double)h;
    return px * (12.0 + 16.0 + 16.0 + 4.0 + (spectral ? 2.0 * 41 * 4 : 0.0));
}

static double memory_bytes(void)
{
    const char *e = getenv("IRID_MEMORY_MB");
    if (e && *e) {
        char *end;
        double mb = strtod(e, &end);
        if (!*end && mb > 0)
            return mb * 1048576.0;
    }
    long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
    return pages > 0 && size > 0 ? (double)pages * (double)size : 0.0;
}

/* A note for each --set whose value an explicit option replaces (the
 * option wins wherever it stands: --spp 4 over --set render.spp=64). */
static void warn_shadowed(const irid_scene *sc, const irid_render_options *o)
{
    static const struct {
        const char *path, *option;
    } pairs[] = {{"camera.width", "--width"},          {"camera.height", "--height"},
                 {"render.spp", "--spp"},              {"render.wavelengths", "--wavelengths"},
                 {"render.seed", "--seed"},            {"render.tile", "--tile-size"}};
    int given[6] = {o->width != 0, o->height != 0, o->spp != 0, o->wavelengths != 0,
                    o->seed >= 0, o->po.tile_size != 0};
    for (int i = 0; i < sc->nsets; i++)
        for (int k = 0; k < 6; k++)
            if (given[k] && strcmp(sc->sets[i].path, pairs[k].path) == 0)
                fprintf(stderr, "irid: note: %s wins over %s\n", pairs[k].option,
                        sc->sets[i].arg);
}

int irid_cmd_render(const irid_cli *cli, int argc, char **argv)
{
    irid_render_options opt;
    char msg[4096];
    if (irid_cli_parse_render_options(argc, argv, &opt, msg, sizeof msg) != 0) {
        fprintf(stderr, "irid render: %s\n", msg);
        return usage();
    }
    const char *scene_path = opt.scene_path, *exr = opt.exr, *png = opt.png,
               *spectral_exr = opt.spectral_exr;
    long width = opt.width, height = opt.height, spp = opt.spp, wl = opt.wavelengths,
         seed = opt.seed;
    double exposure = opt.exposure;
    int force_memory = opt.force_memory;
    irid_piece_opts po = opt.po;
    /* No file may be two of the scene, the outputs and the partial (but -o
     * may replace the partial it finishes). */
    {
        const char *files[5] = {scene_path, exr, png, spectral_exr, opt.resume};
        static const char *const roles[5] = {"the scene", "-o", "--png", "--spectral-exr",
                                             "--resume"};
        for (int i = 0; i < 5; i++)
            for (int j = i + 1; j < 5; j++)
                if (files[i] && files[j] && !(i == 1 && j == 4) && same_file(files[i], files[j])) {
                    fprintf(stderr, "irid render: %s '%s' and %s '%s' are the same file; refusing "
                            "to overwrite it\n", roles[i], files[i], roles[j], files[j]);
                    return 2;
                }
    }
    catch_signals(); /* from here a signal only sets `cancelled` */
    irid_err err;
    irid_scene sc;
    double t_scene = wall_ms();
    if (irid_scene_load_sandboxed(scene_path, opt.sets, opt.nsets, opt.sandbox, &sc, &err) != 0) {
        fprintf(stderr, "irid render: %s\n", err.msg);
        return 1;
    }
    t_scene = wall_ms() - t_scene;
    warn_shadowed(&sc, &opt);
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
    {
        irid_err oerr;
        const char *outs[3] = {exr, png, spectral_exr};
        for (int i = 0; i < 3; i++)
            if (outs[i] && check_output(outs[i], &oerr) != 0) {
                fprintf(stderr, "irid render: %s\n", oerr.msg);
                irid_scene_free(&sc);
                return 1;
            }
        double need = output_bytes(sc.camera.width, sc.camera.height, spectral_exr != NULL);
        double have = memory_bytes();
        if (have > 0 && need > have && !force_memory) {
            fprintf(stderr, "irid render: a %dx%d render needs about %.1f GiB for its output "
                    "buffers, more than the %.1f GiB of memory; lower --width/--height, or "
                    "give --force-memory to try anyway\n",
                    sc.camera.width, sc.camera.height, need / 1073741824.0, have / 1073741824.0);
            irid_scene_free(&sc);
            return 1;
        }
    }
    irid_render_job job;
    irid_cl cl;
    memset(&cl, 0, sizeof cl);
    int have_cl = 0;
    irid_cl *cls = NULL; /* several devices */
    int ncl = 0;
    int tiles_per_device[IRID_CLI_MAX_DEVICES] = {0};
    float *xyz = NULL, *accum = NULL, *resumed = NULL;
    irid_piece_info partial;
    memset(&partial, 0, sizeof partial);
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
    if (spectral_exr && opt.resume) {
        irid_fail(&err, "--spectral-exr cannot --resume: a partial render holds no spectral sums");
        goto fail;
    }
    if (opt.resume) { /* its tile edge, unless given: --tile I/N depends on it */
        if (irid_piece_read(opt.resume, &partial, &resumed, &err) != 0) {
            irid_fail_context(&err, "--resume");
            goto fail;
        }
        if (!po.tile_size)
            job.tile = partial.tile;
    }
    double t_cl = wall_ms();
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
    t_cl = wall_ms() - t_cl;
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
    irid_piece_info info; /* this render, as a piece or partial's header says */
    memset(&info, 0, sizeof info);
    irid_piece_info_from_job(&info, &job);
    info.region = reg;
    snprintf(info.version, sizeof info.version, "%s", IRID_VERSION);
    snprintf(info.scene_file, sizeof info.scene_file, "%s", scene_path);
    if (po.tile)
        snprintf(info.split, sizeof info.split, "%d/%d", po.tile_i, po.tile_n);
    irid_piece_sets_text(&sc, info.sets, sizeof info.sets);
    if (irid_scene_content_hash(&sc, info.scene_hash, &err) != 0)
        goto fail;
    if (opt.resume && irid_piece_check_resume(opt.resume, &partial, &info, &err) != 0)
        goto fail;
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
    job.cancel = &cancelled;
    int pause_after = test_pause_after();
    if (pause_after) {
        job.test_pause_after = pause_after;
        job.test_pause = test_pause;
        job.test_pause_user = &pause_after;
    }
    irid_render_stats st;
    irid_cl *use = multi ? cls : &cl;
    int nuse = multi ? ncl : 1;
    device_names(use, nuse, info.device, sizeof info.device);
    if (resumed) {
        accum = resumed; /* the partial's sums, to go on from */
        resumed = NULL;
    } else {
        accum = malloc(sizeof(float) * 4 * (size_t)rw * rh);
    }
    if (!accum) {
        irid_fail(&err, "out of memory for a %dx%d image", rw, rh);
        goto fail;
    }
    if (irid_render_run_region_resume(use, nuse, &job, &reg, accum, opt.resume != NULL, &st,
                                      tiles_per_device, &err) != 0 ||
        cancelled) {
        if (cancelled && !opt.no_partial)
            goto partial_out;
        goto fail;
    }
    double t_write = wall_ms();
    irid_render_accum_mean(accum, (size_t)rw * rh, xyz);
    if (spectral_exr && irid_render_write_spectral(job.spectral, job.spectral_bins, job.width,
                                                   job.height, spectral_exr, &err) != 0)
        goto fail;
    if (cli->verbose)
        fprintf(stderr, "irid: %s\n", st.features);
    if (cancelled) { /* during the spectral image's writing */
        if (!opt.no_partial)
            goto partial_out;
        goto fail;
    }
    if (is_piece) {
        if (irid_piece_write(exr, &info, accum, &err) != 0 ||
            (png && irid_render_write(xyz, rw, rh, NULL, png, exposure, &err) != 0))
            goto fail;
        printf("piece of %s: crop %d,%d,%d,%d of %dx%d, samples %d:%d of %d, scene %s\n", scene_path,
               reg.x0, reg.x1, reg.y0, reg.y1, job.width, job.height, reg.sample0, reg.sample1,
               job.spp, info.scene_hash);
    } else if (cancelled || irid_render_write(xyz, job.width, job.height, exr, png, exposure, &err) != 0) {
        goto fail;
    }
    t_write = wall_ms() - t_write;
    st.peak_rss_kb = irid_render_peak_rss_kb(); /* the writers' buffers included */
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
    if (job.adaptive_error > 0)
        printf("adaptive: %.2f samples per pixel on average (%d to %d, error %.3g)\n",
               (double)st.samples / ((double)rw * rh), job.adaptive_min_spp < job.spp ? job.adaptive_min_spp : job.spp,
               job.spp, job.adaptive_error);
    if (st.march_steps > 0) {
        double ns = st.samples > 0 ? (double)st.samples : (double)rw * rh * (reg.sample1 - reg.sample0);
        printf("march: %.3g steps and %.3g distance queries per sample (%.1f%% by Bezier clipping), "
               "%lld ray segments out of steps; per sample %.3g tangent balls taken and %.3g "
               "stale seeds restarted\n",
               st.march_steps / ns, st.march_queries / ns,
               st.march_queries ? 100.0 * st.march_clipped / st.march_queries : 0.0, st.march_exhausted,
               st.march_balls / ns, st.march_reseeds / ns);
        if (st.march_exhausted > 0)
            fprintf(stderr,
                    "irid: warning: %lld marched ray segments ran out of steps (render.march.max_steps = %d) "
                    "and were taken as misses; raise max_steps or the step\n",
                    st.march_exhausted, job.march_max_steps);
    }
    if (cli->verbose && st.film_tabulated + st.film_evaluated > 0)
        fprintf(stderr, "irid: film: %.3g evaluations per sample, %.1f%% read from film tables\n",
                (double)(st.film_tabulated + st.film_evaluated) /
                    (st.samples > 0 ? (double)st.samples : (double)rw * rh * (reg.sample1 - reg.sample0)),
                100.0 * (double)st.film_tabulated / (double)(st.film_tabulated + st.film_evaluated));
    if (cli->verbose)
        fprintf(stderr,
                "irid: timing: scene load %.1f ms, OpenCL set-up %.1f ms, render %.1f ms (the kernel "
                "programs' build or cache load included), output %.1f ms\n",
                t_scene, t_cl, st.seconds * 1e3, t_write);
    status = 0;
    goto fail;
partial_out: /* a signal: the samples done so far, as a partial render */
    {
        info.partial = 1;
        irid_render_accum_mean(accum, (size_t)rw * rh, xyz);
        irid_err werr;
        const char *sig = cancelled == SIGINT ? "SIGINT" : "SIGTERM";
        status = cancelled == SIGINT ? 130 : 143;
        if (irid_piece_write(exr, &info, accum, &werr) != 0 ||
            (png && irid_render_write(xyz, rw, rh, NULL, png, exposure, &werr) != 0)) {
            fprintf(stderr, "irid render: interrupted by %s; the partial render was not written: %s\n",
                    sig, werr.msg);
        } else {
            int dmin = reg.sample1 - reg.sample0, dmax = 0;
            for (size_t i = 0; i < (size_t)rw * rh; i++) {
                int n = (int)accum[4 * i + 3];
                dmin = n < dmin ? n : dmin;
                dmax = n > dmax ? n : dmax;
            }
            char done[64];
            if (dmin == dmax)
                snprintf(done, sizeof done, "%d", dmin);
            else
                snprintf(done, sizeof done, "%d to %d", dmin, dmax);
            fprintf(stderr, "irid render: interrupted by %s; partial render (%s of %d samples per "
                    "pixel) written to %s%s%s%s; finish it with --resume %s\n", sig, done,
                    reg.sample1 - reg.sample0, exr, png ? " (preview " : "", png ? png : "",
                    png ? ")" : "", exr);
        }
        goto cleanup;
    }
fail:
    if (status && cancelled) {
        /* the writers removed their temporary files on the way out */
        fprintf(stderr, "irid render: interrupted by %s; no output written\n",
                cancelled == SIGINT ? "SIGINT" : "SIGTERM");
        status = cancelled == SIGINT ? 130 : 143;
    } else if (status) {
        fprintf(stderr, "irid render: %s\n", err.msg);
    }
cleanup:
    free(xyz);
    free(accum);
    free(resumed);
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
