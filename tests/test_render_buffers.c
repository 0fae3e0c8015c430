/* irid: test_render_buffers -- the one description of the render buffers
 * and the library's silence:
 *  - render.cl's kernels take the scene's arguments of
 *    kernels/render_buffers.h, in the list's order: render_tile and
 *    render_probe, built with -cl-kernel-arg-info, have as many arguments as
 *    their own ones plus the host's list (CL_KERNEL_NUM_ARGS), and the
 *    host's names in one unbroken run (CL_KERNEL_ARG_NAME);
 *  - a render through the library API writes nothing to stderr (fd 2 goes
 *    to a file, which must stay empty), hands its notes to the log sink
 *    (the render program's build note, at IRID_LOG_VERBOSE) and its progress
 *    to the job's callback (once per tile, the last with done == total). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "base/log.h"
#include "harness.h"
#include "render/render.h"

/* the kernels' own arguments before and after the scene's */
typedef struct kernel_shape {
    const char *name;
    const char *before_first; /* the argument just before the scene's */
    int own_args;
} kernel_shape;

static void check_kernel(cl_program prog, const kernel_shape *ks)
{
    cl_int rc;
    cl_kernel k = clCreateKernel(prog, ks->name, &rc);
    if (!CHECK(rc == CL_SUCCESS, "clCreateKernel(%s): %d", ks->name, (int)rc))
        return;
    cl_uint nargs = 0;
    rc = clGetKernelInfo(k, CL_KERNEL_NUM_ARGS, sizeof nargs, &nargs, NULL);
    int nscene = irid_render_scene_arg_count();
    CHECK(rc == CL_SUCCESS && (int)nargs == ks->own_args + nscene,
          "%s: %u arguments = %d of its own + %d of the scene (kernels/render_buffers.h)",
          ks->name, nargs, ks->own_args, nscene);
    /* find the first scene argument by name, then the whole list in order */
    int first = -1, named = 1;
    char name[128];
    for (cl_uint i = 0; i < nargs; i++) {
        rc = clGetKernelArgInfo(k, i, CL_KERNEL_ARG_NAME, sizeof name, name, NULL);
        if (rc != CL_SUCCESS) {
            named = 0;
            break;
        }
        if (strcmp(name, irid_render_scene_arg_name(0)) == 0) {
            first = (int)i;
            break;
        }
    }
    if (!CHECK(named, "%s: argument names available with -cl-kernel-arg-info (%d)", ks->name,
               (int)rc)) {
        clReleaseKernel(k);
        return;
    }
    CHECK(first > 0, "%s: the scene's first argument '%s' found after the kernel's own",
          ks->name, irid_render_scene_arg_name(0));
    if (first > 0) {
        clGetKernelArgInfo(k, (cl_uint)first - 1, CL_KERNEL_ARG_NAME, sizeof name, name, NULL);
        CHECK(strcmp(name, ks->before_first) == 0, "%s: argument %d is '%s' (want '%s')",
              ks->name, first - 1, name, ks->before_first);
        int bad = 0;
        for (int i = 0; i < nscene && first + i < (int)nargs; i++) {
            clGetKernelArgInfo(k, (cl_uint)(first + i), CL_KERNEL_ARG_NAME, sizeof name, name, NULL);
            if (strcmp(name, irid_render_scene_arg_name(i)) != 0) {
                CHECK(0, "%s: argument %d is '%s', the host's list says '%s'", ks->name, first + i,
                      name, irid_render_scene_arg_name(i));
                bad++;
            }
        }
        CHECK(bad == 0 && first + nscene <= (int)nargs,
              "%s: arguments %d..%d are the host's %d scene arguments in order", ks->name, first,
              first + nscene - 1, nscene);
    }
    clReleaseKernel(k);
}

static void test_kernel_args(irid_cl *cl)
{
    CHECK(irid_render_scene_arg_count() > 0 && irid_render_scene_arg_name(-1) == NULL &&
              irid_render_scene_arg_name(irid_render_scene_arg_count()) == NULL,
          "the host's list has %d names, NULL out of range", irid_render_scene_arg_count());
    irid_program prog;
    th_build(cl, "render.cl", "-DIRID_WIDTH=4 -DIRID_RENDER_GROUPS=1 -cl-kernel-arg-info", &prog);
    /* render_tile: cam .. inv_ynorm (14) before, accum, spec_acc, stats,
     * accum_sq, active and nactive after;
     * render_probe: eps before, rays, nrays, out after */
    const kernel_shape tile = {"render_tile", "inv_ynorm", 20};
    const kernel_shape probe = {"render_probe", "eps", 4};
    check_kernel(prog.program, &tile);
    check_kernel(prog.program, &probe);
    irid_program_release(&prog);
}

/* ------------------------------------------------- the library is silent */

typedef struct sink_log {
    int verbose, warn;
    int render_note; /* a note that names render.cl */
} sink_log;

static void capture(void *user, irid_log_level level, const char *msg)
{
    sink_log *l = user;
    if (level == IRID_LOG_VERBOSE)
        l->verbose++;
    else
        l->warn++;
    if (strstr(msg, "render.cl"))
        l->render_note++;
}

typedef struct progress_log {
    int calls, last_done, last_total, monotone;
} progress_log;

static void on_progress(void *user, int done, int total, double el, long long samples)
{
    progress_log *p = user;
    p->monotone &= done == p->last_done + 1 && el >= 0 && samples > 0;
    p->calls++;
    p->last_done = done;
    p->last_total = total;
}

static void plate(irid_patch_model *m)
{
    double pts[48];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double *p = pts + 3 * (4 * i + j);
            p[0] = -1.0 + 2.0 * i / 3.0;
            p[1] = -1.0 + 2.0 * j / 3.0;
            p[2] = 0.0;
        }
    irid_err err;
    irid_patches_init(m);
    irid_patches_add(m, 3, 3, pts, &err);
}

/* Run a 12 x 8 render (tiles of 4: 6 tiles), with redirect stderr in a file;
 * returns the file's size (0 without redirect), or -1 when the render
 * failed. */
static long run_plate(irid_cl *cl, irid_stack *st, progress_log *pl, int redirect)
{
    irid_render_job job;
    irid_render_object ob;
    memset(&job, 0, sizeof job);
    memset(&ob, 0, sizeof ob);
    plate(&ob.patches);
    ob.base = IRID_RBASE_DIFFUSE;
    ob.albedo.kind = IRID_RSPEC_CONSTANT;
    ob.albedo.value = 0.5;
    job.objects = &ob;
    job.nobjects = 1;
    job.stacks[0] = st;
    job.nstacks = 1;
    job.from[2] = 4.0;
    job.up[1] = 1.0;
    job.fov_deg = 30.0;
    job.width = 12;
    job.height = 8;
    job.env_type = IRID_RENV_GRADIENT;
    job.env_up[2] = 1.0;
    job.env_intensity = 1.0;
    job.env_zenith.kind = IRID_RSPEC_BLACKBODY;
    job.env_zenith.value = 6500.0;
    job.env_horizon.kind = IRID_RSPEC_D65;
    job.env_horizon.value = 0.5;
    job.nlights = 1;
    job.lights[0].type = IRID_RLIGHT_SPHERE;
    job.lights[0].pos[2] = 3.0;
    job.lights[0].radius = 0.2;
    job.lights[0].intensity = 2.0;
    job.lights[0].spectrum.kind = IRID_RSPEC_D65;
    job.lights[0].spectrum.value = 1.0;
    job.spp = 2;
    job.wavelengths = 16;
    job.max_depth = 3;
    job.tile = 4;
    job.seed = 3;
    if (pl) {
        memset(pl, 0, sizeof *pl);
        pl->monotone = 1;
        job.progress = on_progress;
        job.progress_user = pl;
    }
    float xyz[3 * 12 * 8];
    irid_render_stats rs;
    irid_err err;

    if (!redirect) {
        int rc = irid_render_run(cl, &job, xyz, &rs, &err);
        irid_patches_free(&ob.patches);
        CHECK(rc == 0, "warm-up render: %s", rc ? err.msg : "");
        return 0;
    }
    char path[128];
    snprintf(path, sizeof path, "/tmp/irid-test-render-buffers-%ld.err", (long)getpid());
    fflush(stderr);
    int saved = dup(2);
    FILE *f = fopen(path, "w");
    if (saved < 0 || !f) {
        CHECK(0, "redirect stderr to %s", path);
        irid_patches_free(&ob.patches);
        return -1;
    }
    dup2(fileno(f), 2);
    int rc = irid_render_run(cl, &job, xyz, &rs, &err);
    fflush(stderr);
    dup2(saved, 2);
    close(saved);
    fclose(f);
    struct stat sb;
    long size = stat(path, &sb) == 0 ? (long)sb.st_size : -2;
    if (size > 0) { /* show what leaked */
        char cmd[256];
        snprintf(cmd, sizeof cmd, "cat '%s'", path);
        if (system(cmd) != 0)
            printf("(could not show %s)\n", path);
    }
    remove(path);
    irid_patches_free(&ob.patches);
    if (!CHECK(rc == 0, "render through the library: %s", rc ? err.msg : ""))
        return -1;
    int finite = 1;
    for (int i = 0; i < 3 * 12 * 8; i++)
        finite &= isfinite(xyz[i]);
    CHECK(finite, "every pixel finite");
    return size;
}

static long silent_render(irid_cl *cl, irid_stack *st, progress_log *pl)
{
    return run_plate(cl, st, pl, 1);
}

static void silent_render_warm(irid_cl *cl, irid_stack *st, progress_log *pl)
{
    run_plate(cl, st, pl, 0);
}

static void test_silence(irid_cl *cl)
{
    irid_err err;
    irid_stack st;
    if (!CHECK(irid_stack_preset("buprestid", &st, &err) == 0, "preset: %s", err.msg))
        return;
    /* a first render, not redirected, builds the program (and fills the
     * kernel cache): a compile from source may let the OpenCL driver itself
     * (PoCL: "N warnings generated.") write to stderr, which is not the
     * library's doing */
    {
        progress_log warm;
        silent_render_warm(cl, &st, &warm);
    }
    /* with a sink: the notes go to it, nothing to stderr */
    sink_log log = {0, 0, 0};
    irid_log_set_sink(capture, &log);
    progress_log pl;
    long size = silent_render(cl, &st, &pl);
    irid_log_set_sink(NULL, NULL);
    CHECK(size == 0, "a render with a sink installed wrote %ld bytes to stderr (want 0)", size);
    CHECK(log.verbose >= 1 && log.render_note >= 1,
          "the sink received the render program's note (%d verbose, %d naming render.cl)",
          log.verbose, log.render_note);
    CHECK(pl.calls == 6 && pl.last_done == 6 && pl.last_total == 6 && pl.monotone,
          "progress: %d calls, last %d/%d (want 6 calls, one per tile, ending at 6/6)", pl.calls,
          pl.last_done, pl.last_total);
    /* without a sink and without a progress callback: silent */
    size = silent_render(cl, &st, NULL);
    CHECK(size == 0, "a render without a sink wrote %ld bytes to stderr (want 0)", size);
    irid_stack_free(&st);
}

int main(void)
{
    irid_cl cl;
    th_open(&cl);
    test_kernel_args(&cl);
    test_silence(&cl);
    irid_cl_close(&cl);
    return th_finish("test_render_buffers");
}
