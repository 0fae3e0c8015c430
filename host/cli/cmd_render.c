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
#include "render_options.h"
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
            "                   [--device N] [--verbose]\n");
    return 2;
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
    int have_cl = 0;
    float *xyz = NULL;
    memset(&job, 0, sizeof job);
    if (irid_scene_validate(&sc, &err) != 0 || irid_render_job_from_scene(&sc, &job, &err) != 0)
        goto fail;
    if (irid_cl_open(&cl, cli->device, &err) != 0)
        goto fail;
    have_cl = 1;
    cl.verbose = cli->verbose;
    xyz = malloc(sizeof(float) * 3 * (size_t)job.width * job.height);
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
    if (irid_render_run(&cl, &job, xyz, &st, &err) != 0)
        goto fail;
    if (spectral_exr && irid_render_write_spectral(job.spectral, job.spectral_bins, job.width,
                                                   job.height, spectral_exr, &err) != 0)
        goto fail;
    if (cli->verbose)
        fprintf(stderr, "irid: %s\n", st.features);
    if (irid_render_write(xyz, job.width, job.height, exr, png, exposure, &err) != 0)
        goto fail;
    printf("rendered %s: %dx%d, %d spp, %d wavelengths in %.2f s, %.3g samples/s, peak RSS %.0f MB"
           " -> %s%s%s%s%s\n",
           scene_path, job.width, job.height, job.spp, job.wavelengths, st.seconds,
           st.samples_per_s, st.peak_rss_kb / 1024.0, exr, png ? ", " : "", png ? png : "",
           spectral_exr ? ", " : "", spectral_exr ? spectral_exr : "");
    if (st.march_steps > 0) {
        double ns = (double)job.width * job.height * job.spp;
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
    free(job.spectral);
    irid_render_job_free(&job);
    if (have_cl)
        irid_cl_close(&cl);
    irid_scene_free(&sc);
    return status;
}
