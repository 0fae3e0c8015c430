/* irid: tests/render_helpers.h -- what the render tests share: render a
 * loaded and adjusted scene at the library level, and the means they
 * compare (a pixel's XYZ from its sums, mean CIEDE2000 and mean Y over a
 * frame or the pixels of a mask). */
#ifndef IRID_TEST_RENDER_HELPERS_H
#define IRID_TEST_RENDER_HELPERS_H

#include "render/render.h"
#include "render/render_scene.h"
#include "scene/scene.h"

/* Load the scene at path into *sc at w x h and spp samples per pixel, its
 * seed xor seed_xor; a failure is a failed CHECK.  Returns 0 or -1. */
int th_scene_load(const char *path, int w, int h, int spp, unsigned seed_xor, irid_scene *sc);

/* Validate sc, make its job and render the region r (NULL: the whole frame)
 * into acc (4 floats per pixel: the sums of X, Y, Z and the weight), one
 * device; *st (may be NULL) gets the stats.  sc is freed.  A failure is a
 * failed CHECK naming `what`; returns 0 or -1. */
int th_render_scene(irid_cl *cl, irid_scene *sc, const irid_render_region *r, float *acc, irid_render_stats *st,
                    const char *what);

/* A pixel's XYZ: its sums over its weight (0 for no weight). */
void th_pixel_xyz(const float *a, double xyz[3]);

/* Mean CIEDE2000 of image a against ref over the npix pixels, or those with
 * mask[i] set (mask NULL: all; 0 when none is set), for the given white. */
double th_mean_de(const float *a, const float *ref, const unsigned char *mask, int npix, const double white[3]);

/* Mean Y over the npix pixels, or those with mask[i] set (mask NULL: all). */
double th_mean_y(const float *a, const unsigned char *mask, int npix);

#endif
