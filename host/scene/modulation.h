/* irid: modulation.h -- chains of modulation functions (Hirayama et al. 2000,
 * eqs. 6, 8-9, 20-25): parsed from JSON, evaluated in double on the host as
 * the reference, emitted as an OpenCL C function for the kernels, and
 * bounded (Lipschitz constants) for sphere tracing.
 *
 * A chain is a JSON array of steps applied in order to an input value (a
 * layer thickness d, an index n, or a hypertexture density D); the steps'
 * expressions read the position x (3-D, scene units) and the closest
 * patch's (u, v).  The format is documented in docs/modulation.md, e.g. eq. 20:
 *   [{"add_noise": {"of": "x", "frequency": 0.02, "amplitude": 100}},
 *    {"clamp": [0, null]}]
 */
#ifndef IRID_MODULATION_H
#define IRID_MODULATION_H

#include "base/irid_error.h"
#include "base/json.h"
#include "base/strbuf.h"

typedef struct irid_mod_chain irid_mod_chain;

/* irid_mod_uses() flags. */
#define IRID_MOD_USES_X 1u     /* reads the position x */
#define IRID_MOD_USES_U 2u     /* reads the patch parameter u */
#define IRID_MOD_USES_V 4u     /* reads the patch parameter v */
#define IRID_MOD_USES_NOISE 8u /* evaluates noise (of x, u, v or a constant) */
#define IRID_MOD_USES_IN 16u   /* the output depends on the input value */

/* irid_mod_lipschitz() variables. */
#define IRID_MOD_WRT_X 0  /* |grad_x out|, Euclidean, scene units */
#define IRID_MOD_WRT_U 1  /* |d out / du| */
#define IRID_MOD_WRT_V 2  /* |d out / dv| */
#define IRID_MOD_WRT_IN 3 /* |d out / d in| */

/* Limits of one chain (a parse error beyond them). */
#define IRID_MOD_MAX_STEPS 64
#define IRID_MOD_MAX_NODES 512
#define IRID_MOD_MAX_DEPTH 24

/* Parse `chain` (a JSON array of jansson's).  `file` and `json_path` (the
 * chain's place in its file, e.g. "objects[1].film.thickness") name it in
 * errors, which also give the offending element's path
 * (objects[1].film.thickness[0].add) and key:
 *     scene.json: objects[1].film.thickness[0].add: ...
 * On success *out is a new chain (free with irid_mod_free). */
int irid_mod_parse(const struct json_t *chain, const char *file, const char *json_path,
                   irid_mod_chain **out, irid_err *err);

/* The same for a chain read in a document with its text (a scene): errors
 * then give the line and column of the offending value, through the JSON
 * layer (base/json.h):
 *     scene.json:31:39: objects[1].film.thickness[0].add: ... */
int irid_mod_parse_in(const struct json_t *chain, const irid_json_doc *doc, const char *json_path,
                      irid_mod_chain **out, irid_err *err);

/* The chain applied to `in` at position x (3 values) and patch parameters
 * (u, v), in double: the reference for the emitted device code.  A NULL
 * chain is the identity. */
double irid_mod_eval(const irid_mod_chain *c, double in, const double x[3], double u, double v);

/* Append an OpenCL C function
 *   IRID_FN float FN(float in, float3 x, float u, float v)
 * computing the chain in float with the kernels/modulate.h primitives, to
 * `out`.  The code is meant to follow #include "modulate.h" in a kernel
 * source, and is readable enough to print for --verbose.  Sub-expressions
 * that depend on nothing (f0(0.1) in eq. 24) are folded to float literals
 * computed in double, with the original expression in a comment. */
int irid_mod_emit(const irid_mod_chain *c, const char *fn_name, irid_strbuf *out, irid_err *err);

/* Upper bound of the chain's slope with respect to one variable
 * (IRID_MOD_WRT_*), the others held fixed, over all x, over u and v in
 * [0, 1] and over any input value; negative when no finite bound is known.
 * For a density chain H(D(x), x, u(x), v(x)) the marcher combines them:
 *   |grad H| <= L_in |grad D| + L_x + L_u |grad u| + L_v |grad v|. */
double irid_mod_lipschitz(const irid_mod_chain *c, int wrt);

/* The same for inputs known to lie in [in_lo, in_hi] (a density in [0, 1],
 * a fixed thickness [d, d]): scaling by a position-dependent factor has a
 * finite x-slope only for a bounded input. */
double irid_mod_lipschitz_range(const irid_mod_chain *c, int wrt, double in_lo, double in_hi);

/* Bounds [*lo, *hi] of the output for inputs in [in_lo, in_hi] (infinite
 * where unbounded): e.g. how far eq. 24 can move the iso-surface. */
void irid_mod_range(const irid_mod_chain *c, double in_lo, double in_hi, double *lo, double *hi);

/* IRID_MOD_USES_* flags of the chain.  Noise folded into a constant
 * (f0(0.1)) does not count.  A NULL chain is the identity: IRID_MOD_USES_IN. */
unsigned irid_mod_uses(const irid_mod_chain *c);

/* Whether the output is k * in + f(x, u, v) for a constant k (every step
 * adds or subtracts an expression, scales by a constant or sets; no clamp):
 * 1 and *k then, else 0.  A NULL chain is the identity: 1, k = 1.  (The
 * march's normal needs dH/dD: no finite difference where it is k.) */
int irid_mod_in_slope(const irid_mod_chain *c, double *k);

/* Number of steps. */
int irid_mod_steps(const irid_mod_chain *c);

void irid_mod_free(irid_mod_chain *c);

#endif
