/* irid: specialize.h -- what a scene needs compiled into the render kernel:
 * its modulation chains as generated OpenCL C (film thickness per layer,
 * index per material, shape per object), and each marched object's step
 * control (a Lipschitz bound of its hypertexture density). */
#ifndef IRID_SPECIALIZE_H
#define IRID_SPECIALIZE_H

#include "render/render.h"
#include "scene/scene.h"
#include "base/strbuf.h"

/* Fill the film-modulation code (irid_mod_d, irid_mod_n), the shape code
 * (irid_mod_shape) and the marching fields of job->objects from the scene.
 * The code is malloc'd into *film_code / *shape_code (NULL when the scene has
 * none); errors carry the scene position of the offending chain. */
int irid_specialize_scene(const irid_scene *sc, irid_render_job *job, char **film_code,
                          char **shape_code, irid_err *err);

/* How far from its patches a hypertexture's surface H = thr can lie (the
 * march skips up to there, irid_render_object.reach): from the chain's range
 * bounds (NULL: H = D), the largest density D0 below which H < thr for
 * sure, as the distance where the density (linear or quadratic, softness
 * soft) is D0; the softness where no such bound helps. */
double irid_shell_reach(const irid_mod_chain *c, double thr, double soft, int linear);

/* The points of object `so` (its patches in ro->patches) where its
 * modulated film takes the parameter sets it keeps over whole regions (the
 * plateaus of a band): ro->film_nslices and ro->film_slice
 * (host/render/film_slices.c).  -1 when out of memory. */
int irid_film_slices(const irid_scene_object *so, irid_render_object *ro);

#endif
