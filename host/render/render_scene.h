/* irid: render_scene.h -- from a scene to a render job. */
#ifndef IRID_RENDER_SCENE_H
#define IRID_RENDER_SCENE_H

#include "render/render.h"
#include "scene/scene.h"

/* The job borrows the scene's stacks: free the job before the scene. */
int irid_render_job_from_scene(const irid_scene *sc, irid_render_job *job, irid_err *err);
void irid_render_job_free(irid_render_job *job);

#endif
