/* irid: tests/ref/film_cases.h -- what the thin-film tests
 * (tests/test_film_physics.c) and the thin-film rows of `irid-bench
 * stability` share: grids of angles and wavelengths exact in float, the
 * float kernel and the host double reference evaluated on such a grid, and
 * the analytic Fresnel / Airy results in C99 double complex.
 *
 * The analytic formulas are the textbook cos-theta form with tmm's
 * convention for t_p, written independently of kernels/film.h's N^2 form:
 *   r = (r01 + r12 e^{2i delta}) / (1 + r01 r12 e^{2i delta}),
 *   t = t01 t12 e^{i delta} / (1 + r01 r12 e^{2i delta}),
 *   delta = 2 pi N1 cos(theta1) d / lambda,
 *   T_s = |t_s|^2 Re(N2 cos2) / Re(n0 cos0),
 *   T_p = |t_p|^2 Re(N2 conj cos2) / Re(n0 conj cos0). */
#ifndef IRID_TESTREF_FILM_CASES_H
#define IRID_TESTREF_FILM_CASES_H

#include <complex.h>

#include "cl/cl_runtime.h"
#include "film/film_eval.h"
#include "film/stack.h"

#define REF_FILM_MAXA 24  /* angles of a grid */
#define REF_FILM_MAXL 512 /* wavelengths of a grid */

/* Angles (radians, in the ambient; deg the nominal degrees they came from)
 * and wavelengths (nm) of one evaluation.  Results are laid out
 * res[(p nl + i) 4 + c], c = Rs, Rp, Ts, Tp. */
typedef struct ref_film_grid {
    int np, nl;
    double deg[REF_FILM_MAXA], theta[REF_FILM_MAXA];
    double lam[REF_FILM_MAXL];
    char text[160]; /* a description, for reports ("45-89.99 deg, 380-780 nm step 25") */
} ref_film_grid;

/* The angle nearest theta (radians) whose cosine is a float, so that the
 * kernel and the reference see the same input. */
double ref_film_exact_angle(double theta);

/* np angles given in degrees, each made exact (ref_film_exact_angle). */
void ref_film_grid_angles(ref_film_grid *g, int np, const double *deg);

/* Wavelengths l0, l0 + step, ... up to l1 (at most REF_FILM_MAXL). */
void ref_film_grid_lambda_step(ref_film_grid *g, double l0, double l1, double step);

/* The float kernel (options o) on stack s over g into out. */
int ref_film_eval_device(irid_cl *cl, const irid_stack *s, const irid_film_options *o, const ref_film_grid *g,
                         double *out, irid_err *err);

/* The host double reference irid_film_reference over g into out. */
int ref_film_eval_reference(const irid_stack *s, const ref_film_grid *g, double *out, irid_err *err);

/* N cos(theta) = sqrt(N^2 - (n0 sin theta0)^2) on the branch Im > 0, or
 * Re > 0 where it is real: the decaying or forward wave.  Written
 * N^2 - n0^2 + (n0 cos theta0)^2: at 89.99 degrees 1 - sin^2 would keep
 * only half the digits of cos^2 even in double. */
double complex ref_film_q(double complex N, double n0, double c0);

/* Fresnel coefficients from medium a to medium b. */
typedef struct ref_film_iface {
    double complex rs, ts, rp, tp;
} ref_film_iface;

ref_film_iface ref_film_fresnel(double complex Na, double complex Nb, double n0, double c0);

/* Ambient n0, optional single film (N1, d nm; nfilms 0 or 1), substrate N2,
 * at theta0 (radians) and lam (nm): out = Rs, Rp, Ts, Tp. */
void ref_film_airy(double n0, int nfilms, double complex N1, double d, double complex N2, double theta0,
                   double lam, double out[4]);

#endif /* IRID_TESTREF_FILM_CASES_H */
