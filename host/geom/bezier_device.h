/* irid: bezier_device.h -- the Bezier distance and intersection kernels on
 * an OpenCL device: the patch and BVH buffers uploaded once, the programs
 * built with -D options chosen from the model (bicubic fast path or the
 * general degree) and the caller's method and tolerances, queries run in
 * bounded batches. */
#ifndef IRID_BEZIER_DEVICE_H
#define IRID_BEZIER_DEVICE_H

#include <stddef.h>

#include "geom/bvh.h"
#include "cl/cl_runtime.h"
#include "geom/patches.h"

/* Queries per kernel launch, and work items per work group. */
#define IRID_BZ_BATCH 65536
#define IRID_BZ_LOCAL 64

typedef struct irid_bz_options {
    int method;      /* 0 Bezier clipping, 1 Newton from the BVH's patches, 2 dense sampling */
    double tol_uv;   /* clip region size that ends a search; 0: the kernel's default */
    int newton;      /* Newton steps per candidate; 0: default */
    int samples;     /* method 2: samples per direction; 0: default */
    int seed_iters;  /* method 1: Newton steps per patch; 0: default */
    int brute;       /* 1: test every patch instead of traversing the BVH */
    int seqlen;      /* > 0: the points come in sequences of seqlen (march samples along a ray) */
    int hint;        /* with seqlen: 0 each point from scratch; 1 seeded by the previous answer
                        (Newton, clipping fallback); 2 seeded and verified over the other patches */
    double hint_radius; /* hints are trusted only closer than this to the surface */
} irid_bz_options;

/* The defaults: Bezier clipping through the BVH. */
irid_bz_options irid_bz_options_default(void);

typedef struct irid_bz_device {
    irid_cl *cl;
    cl_mem ctrl, table, pbox, bvh_box, bvh_link, bvh_prim;
    cl_mem in, outf, outi; /* one batch */
    int count, nodes;
    int general; /* 0: bicubic fast path; else the largest degree */
    size_t dist_local, ray_local; /* work-group sizes */
    irid_bz_options opt;
    irid_program dist_prog, ray_prog;
    cl_kernel dist_kernel, ray_kernel;
    size_t model_bytes; /* patch table, boxes, control points and BVH on the device */
    char options[512];  /* -D options of the distance program */
} irid_bz_device;

/* Upload a patch set and its BVH (bvh may have 0 nodes). */
int irid_bz_device_open(irid_cl *cl, const irid_patch_buffers *pb, const irid_bvh_data *bvh,
                        const irid_bz_options *opt, irid_bz_device *dev, irid_err *err);
void irid_bz_device_close(irid_bz_device *dev);

/* Distances for n points (3 floats each; with opt.seqlen, n is a multiple of
 * it and each run of seqlen points is one sequence): outf gets IRID_DIST_OUT_FLOATS and
 * outi IRID_DIST_OUT_INTS per point (kernels/patch_layout.h).  *kernel_ms,
 * if given, receives the summed kernel time. */
int irid_bz_device_distance(irid_bz_device *dev, const float *points, int n, float *outf, int *outi,
                            double *kernel_ms, irid_err *err);

/* Nearest hits with t > tmin for n rays (origin, direction: 6 floats each):
 * IRID_RAY_OUT_FLOATS / IRID_RAY_OUT_INTS per ray. */
int irid_bz_device_intersect(irid_bz_device *dev, const float *rays, int n, float tmin, float *outf,
                             int *outi, double *kernel_ms, irid_err *err);

/* Convenience for one-shot use (CLI, tests): model -> buffers -> BVH ->
 * device. */
typedef struct irid_bz_scene {
    irid_patch_buffers buffers;
    irid_bvh_data bvh;
    irid_bz_device dev;
} irid_bz_scene;

int irid_bz_scene_open(irid_cl *cl, const irid_patch_model *m, const irid_bz_options *opt,
                       irid_bz_scene *s, irid_err *err);
void irid_bz_scene_close(irid_bz_scene *s);

#endif
