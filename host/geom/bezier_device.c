/* irid: bezier_device.c -- upload, specialise, run in batches. */
#include "geom/bezier_device.h"

#include <stdio.h>
#include <string.h>

#include "cl/cl_errors.h"
#include "kernels/patch_layout.h"

irid_bz_options irid_bz_options_default(void)
{
    irid_bz_options o;
    memset(&o, 0, sizeof o);
    return o;
}

static cl_mem make_buffer(irid_cl *cl, cl_mem_flags flags, size_t bytes, const void *host, irid_err *err)
{
    cl_int rc;
    /* A zero-sized buffer is not allowed; an unused argument still needs one. */
    int copy = host && bytes > 0;
    cl_mem m = clCreateBuffer(cl->context, flags | (copy ? CL_MEM_COPY_HOST_PTR : 0), bytes ? bytes : 16,
                              copy ? (void *)host : NULL, &rc);
    if (rc != CL_SUCCESS) {
        irid_cl_fail(err, "clCreateBuffer", rc);
        irid_fail_context(err, "%zu-byte Bezier buffer", bytes);
        return NULL;
    }
    return m;
}

/* -D options for this model and these options. */
static void program_options(const irid_bz_device *d, int intersect, char *out, size_t cap)
{
    size_t n = 0;
    out[0] = '\0';
    if (d->general)
        n += (size_t)snprintf(out + n, cap - n, "-DIRID_BZ_GENERAL=%d ", d->general);
    if (intersect)
        return;
    if (d->opt.method)
        n += (size_t)snprintf(out + n, cap - n, "-DIRID_BZ_METHOD=%d ", d->opt.method);
    if (d->opt.tol_uv > 0)
        n += (size_t)snprintf(out + n, cap - n, "-DIRID_BZ_TOL_UV=%.9g ", d->opt.tol_uv);
    if (d->opt.newton > 0)
        n += (size_t)snprintf(out + n, cap - n, "-DIRID_BZ_NEWTON=%d ", d->opt.newton);
    if (d->opt.samples > 1)
        n += (size_t)snprintf(out + n, cap - n, "-DIRID_BZ_SAMPLES=%d ", d->opt.samples);
    if (d->opt.seed_iters > 0)
        n += (size_t)snprintf(out + n, cap - n, "-DIRID_BZ_SEED_ITERS=%d ", d->opt.seed_iters);
    if (d->opt.seqlen > 0 && d->opt.hint == 2)
        n += (size_t)snprintf(out + n, cap - n, "-DIRID_BZ_HINT_VERIFY=1 ");
    (void)n;
}

int irid_bz_device_open(irid_cl *cl, const irid_patch_buffers *pb, const irid_bvh_data *bvh,
                        const irid_bz_options *opt, irid_bz_device *dev, irid_err *err)
{
    memset(dev, 0, sizeof *dev);
    dev->cl = cl;
    dev->opt = opt ? *opt : irid_bz_options_default();
    if (dev->opt.samples > 256)
        return irid_fail(err, "--samples %d is above 256", dev->opt.samples);
    if (dev->opt.seqlen < 0 || dev->opt.seqlen > IRID_BZ_BATCH || dev->opt.hint < 0 || dev->opt.hint > 2 ||
        (dev->opt.hint && dev->opt.seqlen == 0))
        return irid_fail(err, "sequence length %d / hint mode %d: hints need sequences of 1 to %d points",
                         dev->opt.seqlen, dev->opt.hint, IRID_BZ_BATCH);
    dev->count = pb->count;
    dev->nodes = dev->opt.brute ? 0 : bvh->nodes;
    int maxdeg = 0, bicubic = 1;
    for (int p = 0; p < pb->count; p++) {
        int du = pb->table[4 * p + 1], dv = pb->table[4 * p + 2];
        maxdeg = du > maxdeg ? du : maxdeg;
        maxdeg = dv > maxdeg ? dv : maxdeg;
        bicubic &= du == 3 && dv == 3;
    }
    dev->general = bicubic ? 0 : maxdeg;
    size_t cb = sizeof(float) * 3 * (size_t)pb->npts, tb = sizeof(int) * 4 * (size_t)pb->count,
           bb = sizeof(float) * 6 * (size_t)pb->count;
    size_t nb = sizeof(float) * 6 * (size_t)bvh->nodes, lb = sizeof(int) * 2 * (size_t)bvh->nodes,
           rb = sizeof(int) * (size_t)bvh->count;
    dev->model_bytes = cb + tb + bb + (dev->opt.brute ? 0 : nb + lb + rb);
    cl_mem_flags ro = CL_MEM_READ_ONLY;
    if (!(dev->ctrl = make_buffer(cl, ro, cb, pb->ctrl, err)) ||
        !(dev->table = make_buffer(cl, ro, tb, pb->table, err)) ||
        !(dev->pbox = make_buffer(cl, ro, bb, pb->pbox, err)) ||
        !(dev->bvh_box = make_buffer(cl, ro, nb, bvh->box, err)) ||
        !(dev->bvh_link = make_buffer(cl, ro, lb, bvh->link, err)) ||
        !(dev->bvh_prim = make_buffer(cl, ro, rb, bvh->prim, err)) ||
        !(dev->in = make_buffer(cl, ro, sizeof(float) * 6 * IRID_BZ_BATCH, NULL, err)) ||
        !(dev->outf = make_buffer(cl, CL_MEM_WRITE_ONLY, sizeof(float) * 9 * IRID_BZ_BATCH, NULL, err)) ||
        !(dev->outi = make_buffer(cl, CL_MEM_WRITE_ONLY, sizeof(int) * 3 * IRID_BZ_BATCH, NULL, err))) {
        irid_bz_device_close(dev);
        return -1;
    }
    program_options(dev, 0, dev->options, sizeof dev->options);
    return 0;
}

void irid_bz_device_close(irid_bz_device *dev)
{
    cl_mem *mems[] = {&dev->ctrl, &dev->table, &dev->pbox, &dev->bvh_box, &dev->bvh_link,
                      &dev->bvh_prim, &dev->in, &dev->outf, &dev->outi};
    for (size_t i = 0; i < sizeof mems / sizeof mems[0]; i++)
        if (*mems[i]) {
            clReleaseMemObject(*mems[i]);
            *mems[i] = NULL;
        }
    if (dev->dist_kernel)
        clReleaseKernel(dev->dist_kernel);
    if (dev->ray_kernel)
        clReleaseKernel(dev->ray_kernel);
    dev->dist_kernel = dev->ray_kernel = NULL;
    irid_program_release(&dev->dist_prog);
    irid_program_release(&dev->ray_prog);
}

static int get_kernel(irid_bz_device *dev, int intersect, irid_err *err)
{
    cl_kernel *k = intersect ? &dev->ray_kernel : &dev->dist_kernel;
    if (*k)
        return 0;
    irid_program *prog = intersect ? &dev->ray_prog : &dev->dist_prog;
    char opts[512];
    program_options(dev, intersect, opts, sizeof opts);
    const char *entry = intersect ? "bezier_intersect.cl" : "bezier_distance.cl";
    if (irid_program_build(dev->cl, entry, opts, prog, err) != 0)
        return -1;
    cl_int rc;
    const char *name = intersect ? "irid_intersect_rays"
                       : dev->opt.seqlen > 0 ? "irid_distance_sequences"
                                             : "irid_distance_points";
    *k = clCreateKernel(prog->program, name, &rc);
    if (rc != CL_SUCCESS) {
        *k = NULL;
        return irid_cl_fail(err, "clCreateKernel", rc);
    }
    cl_uint a = 0;
    int np = dev->count, nn = dev->nodes;
    IRID_CL_TRY(err, clSetKernelArg(*k, a++, sizeof(cl_mem), &dev->ctrl));
    IRID_CL_TRY(err, clSetKernelArg(*k, a++, sizeof(cl_mem), &dev->table));
    IRID_CL_TRY(err, clSetKernelArg(*k, a++, sizeof(cl_mem), &dev->pbox));
    IRID_CL_TRY(err, clSetKernelArg(*k, a++, sizeof(int), &np));
    IRID_CL_TRY(err, clSetKernelArg(*k, a++, sizeof(cl_mem), &dev->bvh_box));
    IRID_CL_TRY(err, clSetKernelArg(*k, a++, sizeof(cl_mem), &dev->bvh_link));
    IRID_CL_TRY(err, clSetKernelArg(*k, a++, sizeof(cl_mem), &dev->bvh_prim));
    IRID_CL_TRY(err, clSetKernelArg(*k, a++, sizeof(int), &nn));
    IRID_CL_TRY(err, clSetKernelArg(*k, a++, sizeof(cl_mem), &dev->in));
    size_t wg = 0;
    IRID_CL_TRY(err, clGetKernelWorkGroupInfo(*k, dev->cl->device, CL_KERNEL_WORK_GROUP_SIZE, sizeof wg, &wg, NULL));
    *(intersect ? &dev->ray_local : &dev->dist_local) = wg >= IRID_BZ_LOCAL ? IRID_BZ_LOCAL : (wg ? wg : 1);
    return 0;
}

/* Run one kernel over n queries of `in_floats` floats each, in batches. */
static int run_batches(irid_bz_device *dev, int intersect, const float *in, int n, float tmin, float *outf,
                       int *outi, double *kernel_ms, irid_err *err)
{
    if (kernel_ms)
        *kernel_ms = 0.0;
    if (n < 0)
        return irid_fail(err, "negative query count");
    if (get_kernel(dev, intersect, err) != 0)
        return -1;
    cl_kernel k = intersect ? dev->ray_kernel : dev->dist_kernel;
    const int in_floats = intersect ? 6 : 3;
    const int nf = intersect ? IRID_RAY_OUT_FLOATS : IRID_DIST_OUT_FLOATS;
    const int ni = intersect ? IRID_RAY_OUT_INTS : IRID_DIST_OUT_INTS;
    cl_command_queue q = dev->cl->queue;
    const int seq = intersect ? 0 : dev->opt.seqlen;
    if (seq > 0 && n % seq != 0)
        return irid_fail(err, "%d points do not make whole sequences of %d", n, seq);
    const int batch = seq > 0 ? IRID_BZ_BATCH / seq * seq : IRID_BZ_BATCH;
    for (int start = 0; start < n; start += batch) {
        int m = n - start < batch ? n - start : batch;
        IRID_CL_TRY(err, clEnqueueWriteBuffer(q, dev->in, CL_FALSE, 0, sizeof(float) * (size_t)in_floats * m,
                                              in + (size_t)in_floats * start, 0, NULL, NULL));
        cl_uint a = 9;
        int items = seq > 0 ? m / seq : m;
        IRID_CL_TRY(err, clSetKernelArg(k, a++, sizeof(int), &items));
        if (seq > 0) {
            int use_hint = dev->opt.hint > 0;
            float rmax = (float)dev->opt.hint_radius;
            IRID_CL_TRY(err, clSetKernelArg(k, a++, sizeof(int), &seq));
            IRID_CL_TRY(err, clSetKernelArg(k, a++, sizeof(int), &use_hint));
            IRID_CL_TRY(err, clSetKernelArg(k, a++, sizeof(float), &rmax));
        }
        if (intersect)
            IRID_CL_TRY(err, clSetKernelArg(k, a++, sizeof(float), &tmin));
        IRID_CL_TRY(err, clSetKernelArg(k, a++, sizeof(cl_mem), &dev->outf));
        IRID_CL_TRY(err, clSetKernelArg(k, a++, sizeof(cl_mem), &dev->outi));
        /* A fixed work-group size, so that every batch (the last one too)
         * runs the same compiled work-group function: PoCL compiles one per
         * local size, which would otherwise land inside a timed run. */
        size_t local = intersect ? dev->ray_local : dev->dist_local,
               global = ((size_t)items + local - 1) / local * local;
        cl_event ev = NULL;
        cl_int rc = clEnqueueNDRangeKernel(q, k, 1, NULL, &global, &local, 0, NULL, &ev);
        if (rc != CL_SUCCESS)
            return irid_cl_fail(err, "clEnqueueNDRangeKernel", rc);
        if (kernel_ms)
            *kernel_ms += irid_event_ms(ev);
        clReleaseEvent(ev);
        IRID_CL_TRY(err, clEnqueueReadBuffer(q, dev->outf, CL_TRUE, 0, sizeof(float) * (size_t)nf * m,
                                             outf + (size_t)nf * start, 0, NULL, NULL));
        IRID_CL_TRY(err, clEnqueueReadBuffer(q, dev->outi, CL_TRUE, 0, sizeof(int) * (size_t)ni * m,
                                             outi + (size_t)ni * start, 0, NULL, NULL));
    }
    return 0;
}

int irid_bz_device_distance(irid_bz_device *dev, const float *points, int n, float *outf, int *outi,
                            double *kernel_ms, irid_err *err)
{
    return run_batches(dev, 0, points, n, 0.0f, outf, outi, kernel_ms, err);
}

int irid_bz_device_intersect(irid_bz_device *dev, const float *rays, int n, float tmin, float *outf,
                             int *outi, double *kernel_ms, irid_err *err)
{
    return run_batches(dev, 1, rays, n, tmin, outf, outi, kernel_ms, err);
}

int irid_bz_scene_open(irid_cl *cl, const irid_patch_model *m, const irid_bz_options *opt,
                       irid_bz_scene *s, irid_err *err)
{
    memset(s, 0, sizeof *s);
    if (m->count < 1)
        return irid_fail(err, "the model has no patches");
    if (irid_patches_to_buffers(m, &s->buffers, err) != 0)
        return -1;
    if (irid_bvh_build(s->buffers.pbox, s->buffers.count, 0.0, &s->bvh, err) != 0 ||
        irid_bz_device_open(cl, &s->buffers, &s->bvh, opt, &s->dev, err) != 0) {
        irid_bvh_free(&s->bvh);
        irid_patch_buffers_free(&s->buffers);
        return -1;
    }
    return 0;
}

void irid_bz_scene_close(irid_bz_scene *s)
{
    irid_bz_device_close(&s->dev);
    irid_bvh_free(&s->bvh);
    irid_patch_buffers_free(&s->buffers);
}
