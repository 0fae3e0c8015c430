/* irid: stack.h -- a multilayer stack: ambient (medium 0), films 1..N,
 * substrate N+1; loaded from JSON or a named preset, validated for physics. */
#ifndef IRID_STACK_H
#define IRID_STACK_H

#include "base/irid_error.h"
#include "base/json.h"
#include "film/materials.h"

#define IRID_STACK_MAX_MEDIA 4098 /* up to 4096 films */
#define IRID_STACK_MAX_MATERIALS 4098

typedef struct irid_medium {
    int material;   /* index into irid_stack.materials */
    double d_nm;    /* thickness (films only; 0 for ambient and substrate) */
} irid_medium;

typedef struct irid_stack {
    irid_material *materials; /* nmaterials distinct materials */
    int nmaterials;
    irid_medium *media; /* nmedia = nlayers + 2 */
    int nmedia;
    char name[256];     /* file name or preset name */
} irid_stack;

static inline int irid_stack_layers(const irid_stack *s) { return s->nmedia - 2; }

/* Parse a stack from a JSON file.  Syntax errors give file, line and
 * column; schema errors file and path ("stack.json: layers[1]: ..."). */
int irid_stack_load(const char *path, irid_stack *out, irid_err *err);

/* The same with every error at its line and column
 * ("stack.json:5:5: layers[1]: ..."): for a stack file a scene names. */
int irid_stack_load_located(const char *path, irid_stack *out, irid_err *err);

/* Parse a stack from a JSON text (`what` names it in errors, which give
 * line and column). */
int irid_stack_parse(const char *json, const char *what, irid_stack *out, irid_err *err);

/* Read the stack value v that lies at `path` in doc (an inline stack of a
 * scene is read in the scene's document, so that its messages point into
 * the scene file: "scene.json:8:36: objects[0].material.stack.layers[1]...").
 * Relative "table" files resolve against dir (NULL: the current folder);
 * the stack is named `name` (irid_stack.name). */
int irid_stack_from_json(const struct json_t *v, const irid_json_doc *doc, const char *path,
                         const char *dir, const char *name, irid_stack *out, irid_err *err);

/* The named presets: "nacre" and "buprestid" (see docs/physics.md). */
int irid_stack_preset(const char *name, irid_stack *out, irid_err *err);
const char *irid_stack_preset_json(const char *name);

/* Build a stack from plain arrays: media 0..nmedia-1 with constant (n, k)
 * and thickness (used by tests and benchmarks). */
int irid_stack_from_arrays(int nmedia, const double *n, const double *k, const double *d,
                           irid_stack *out, irid_err *err);

/* Add `delta` nm to every film (a stack "20 nm thicker"); clamps at 0. */
void irid_stack_thicken(irid_stack *s, double delta_nm);

/* n, k of medium m at wavelength l. */
int irid_stack_nk(const irid_stack *s, int m, double l_nm, double *n, double *k, irid_err *err);

/* Check the physics over [lmin, lmax]: k >= 0 everywhere, lossless ambient,
 * and every material defined there.  Thickness >= 0 is checked on load. */
int irid_stack_validate(const irid_stack *s, double lmin, double lmax, irid_err *err);

/* Whether any medium absorbs (k > 0 somewhere in [lmin, lmax]) and whether
 * any material's n or k depends on wavelength. */
int irid_stack_absorbs(const irid_stack *s, double lmin, double lmax);
int irid_stack_disperses(const irid_stack *s);

void irid_stack_free(irid_stack *s);

#endif
