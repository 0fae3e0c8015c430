/* irid: tests/render_predict.h -- what image-level tests predict on the host:
 * pixel-centre camera rays of a scene, and the colour of a mirror-like film
 * under a horizon-to-zenith sky. */
#ifndef IRID_TEST_RENDER_PREDICT_H
#define IRID_TEST_RENDER_PREDICT_H

#include "scene/scene.h"
#include "film/stack.h"

/* w x h rays (origin xyz, unit direction xyz) through the pixel centres. */
void rp_camera_rays(const irid_scene *sc, int w, int h, float *rays);

/* The unit direction through film-plane position (fx, fy), in pixels of a
 * w x h image (the pixel centres are at half-integers). */
void rp_camera_dir(const irid_scene *sc, int w, int h, double fx, double fy, double d[3]);

/* XYZ of R(theta) of the stack (unpolarised, host double) times the sky
 * seen in the mirrored direction refl: a constant 0.15 at and below the
 * horizon blending linearly to D65 at the zenith along `up`, normalised as
 * the renderer normalises (D65 environment of intensity 1: Y = 1). */
void rp_mirror_colour(const irid_stack *st, double cos_i, const double refl[3], const double up[3],
                      double xyz[3]);

#endif
