/* irid: film_eval.h -- evaluating a stack's Rs, Rp, Ts, Tp: on the OpenCL
 * device (film.cl, float, specialised to the stack) and on the host in double
 * (the same kernels/film.h compiled as C: the reference). */
#ifndef IRID_FILM_EVAL_H
#define IRID_FILM_EVAL_H

#include "cl/cl_runtime.h"
#include "film/stack.h"

typedef struct irid_film_options {
    int width;       /* lanes; 0: the device's preferred width */
    int fast_math;   /* build with -cl-fast-relaxed-math */
    int transmit;    /* compute T (1) or only R (0) */
    int runtime_layers; /* 1: layer count as a run-time argument, not compiled in */
    int general;        /* 1: treat the stack as dispersive and absorbing (no specialisation) */
} irid_film_options;

void irid_film_options_default(irid_film_options *o);

typedef struct irid_film_device {
    irid_cl *cl;
    irid_program prog;
    cl_kernel kernel;
    cl_mem media, planes, table;
    int nlayers, nmat, t_count, nm_pad;
    float n0, t_l0, t_inv_dl;
    int width;
    int lossless;       /* every k is 0: R + T = 1 is enforced */
    char options[512];  /* the -D options it was built with */
    char features[512]; /* the same, explained, for --verbose */
} irid_film_device;

/* Upload the stack (n, k tabulated at 1 nm over [lmin, lmax] when it
 * disperses) and build film.cl specialised to it. */
int irid_film_device_init(irid_film_device *fd, irid_cl *cl, const irid_stack *s, double lmin,
                          double lmax, const irid_film_options *o, irid_err *err);

/* Evaluate npoints shading points, each with nlambda wavelengths (lambda:
 * npoints x nlambda, nm) and its own angle (sincos: npoints pairs of
 * sin theta0, cos theta0 -- both, so that grazing angles keep precision). out:
 * npoints x 4 x nlambda (Rs, Rp, Ts, Tp planes per point).  Launches are
 * split so that each covers a bounded number of points. */
int irid_film_device_eval(irid_film_device *fd, int npoints, int nlambda, const float *lambda,
                          const float *sincos, float *out, double *kernel_ms, irid_err *err);

void irid_film_device_free(irid_film_device *fd);

/* Host double reference at one angle theta0 (radians, in the ambient):
 * out[4*i + c], c = Rs, Rp, Ts, Tp. */
int irid_film_reference(const irid_stack *s, double theta0, const double *lambda, int n,
                        double *out, irid_err *err);

#endif
