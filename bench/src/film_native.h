/* irid: film_native.h -- the shared film recurrence (kernels/film.h)
 * compiled natively in float with -O3 -march=native and OpenMP, as a
 * benchmark peer of the OpenCL kernel on the same CPU. */
#ifndef IRID_FILM_NATIVE_H
#define IRID_FILM_NATIVE_H

/* media: nmedia x 3 floats (Re A, Im A, d_nm) with A = N^2 - n0^2 (the
 * stack's values at one wavelength: non-dispersive stacks only).
 * lambda: npoints x nlambda; sincos: npoints x 2; out: npoints x 4 x nlambda. */
void irid_film_native_eval(int nmedia, const float *media, float n0, int lossless, int npoints,
                           int nlambda, const float *lambda, const float *sincos, float *out);

/* Threads OpenMP will use (1 when built without OpenMP). */
int irid_film_native_threads(void);

#endif
