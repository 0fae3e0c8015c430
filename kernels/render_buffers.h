/* irid: render_buffers.h -- the scene's kernel arguments of kernels/render.cl,
 * listed once, in order, for the kernel and the host (host/render/render.c):
 * the kernels' parameter lists, the host's buffer uploads and its
 * clSetKernelArg sequence all expand from IRID_RENDER_SCENE_ARGS, so the two
 * sides cannot drift apart.  The buffers' contents are described in
 * kernels/render_layout.h.
 *
 * IRID_RENDER_SCENE_ARGS(BUF, VAL) expands, in argument order, to
 *   BUF(T, name)  a read-only buffer: __global const T *name in the kernel
 *                 (T float, int, float2 or float4);
 *   VAL(T, name)  a scalar passed by value: T name (T int).
 * The entries are not separated: each expansion supplies its own commas.
 */
#ifndef IRID_RENDER_BUFFERS_H
#define IRID_RENDER_BUFFERS_H

#define IRID_RENDER_SCENE_ARGS(BUF, VAL)                                                           \
    /* the exactly intersected objects: patches (kernels/patch_layout.h) */                        \
    BUF(float, ctrl)                                                                               \
    BUF(int, table)                                                                                \
    BUF(float, pbox)                                                                               \
    VAL(int, npatches)                                                                             \
    /* ... their BVH (kernels/bvh.h) */                                                            \
    BUF(float, bvh_box)                                                                            \
    BUF(int, bvh_link)                                                                             \
    BUF(int, bvh_prim)                                                                             \
    VAL(int, nodes)                                                                                \
    BUF(int, patch_object)                                                                         \
    /* ... each exact piece's rectangle in its source patch: u0, u1 - u0, v0, v1 - v0 */           \
    BUF(float4, piece_uv)                                                                          \
    /* ... and its chord cone: axis xyz, the sine of its half-angle + 0.05 (2: none; render.cl       \
     * leave_skip) */                                                                              \
    BUF(float4, piece_cone)                                                                        \
    /* ... and its oriented box (IRID_PIECE_OBB_FLOATS / 4 per piece, host/geom/patch_pieces.h;     \
     * bezier_intersect.h irid_bz_obb_ray) */                                                      \
    BUF(float4, piece_obb)                                                                         \
    /* the ray-marched (shape-modulated) objects: patches, BVH, objects */                          \
    BUF(float, mctrl)                                                                              \
    BUF(int, mtable)                                                                               \
    BUF(float, mpbox)                                                                              \
    VAL(int, mnpatches)                                                                            \
    BUF(float, mbvh_box)                                                                           \
    BUF(int, mbvh_link)                                                                            \
    BUF(int, mbvh_prim)                                                                            \
    VAL(int, mnodes)                                                                               \
    BUF(int, mpatch_object)                                                                        \
    /* ... each marched piece's rectangle in its source patch: u0, u1 - u0, v0, v1 - v0 */         \
    BUF(float4, mpiece_uv)                                                                         \
    /* ... each piece's oriented box and its edge neighbours (host/geom/patch_pieces.h) */         \
    BUF(float4, mpiece_obb)                                                                        \
    BUF(int, mpiece_nbr)                                                                           \
    /* ... the pieces of other sheets near it, whose distance is checked inside the shell: the     \
     * first of its entries in mpiece_crowd_list and their count, -1 for too many */               \
    BUF(int, mpiece_crowd)                                                                         \
    BUF(int, mpiece_crowd_list)                                                                    \
    /* materials, films, lights, environment, colour tables */                                     \
    BUF(float, objects)                                                                            \
    BUF(int, stacks)                                                                               \
    BUF(float4, media)                                                                             \
    BUF(float2, mat_nk)                                                                            \
    BUF(float, mat_n550)                                                                           \
    BUF(float, stack_n0)                                                                           \
    /* per front stack and nm: the film's underside reflectance averaged over the hemisphere in     \
     * the substrate (total reflection included) and the substrate's n^2 (the diffuse base) */     \
    BUF(float2, stack_under)                                                                       \
    /* per stack side (front, then back): its film tables (IRID_FILM_TAB_INTS each, render.cl      \
     * film_rt); the tables, (R, T) at each (cos, wavelength) node; their keys (the parameters of  \
     * a modulated stack each holds) */                                                            \
    BUF(int, stack_tab)                                                                            \
    BUF(float2, film_tab)                                                                          \
    BUF(float, film_key)                                                                           \
    BUF(float, lights)                                                                             \
    VAL(int, nlights)                                                                              \
    BUF(float, env)                                                                                \
    BUF(float, spec)                                                                               \
    /* the wavelengths' importance density: its CDF at 380, 381, ..., 780 nm (render.cl lam_sample) */ \
    BUF(float, lam_cdf)                                                                            \
    BUF(float4, envmap)

#endif
