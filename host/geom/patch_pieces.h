/* irid: patch_pieces.h -- what the marcher knows about each piece of a
 * patch set beyond its axis-aligned box (kernels/render.cl):
 *
 *  - an oriented box around the control net (the patch lies in the net's
 *    convex hull), its axes along the piece's mean S_u, the mean normal and
 *    their cross product.  For a small, nearly flat piece it is a thin slab,
 *    so the distance to it bounds the distance to the surface from below
 *    far more tightly than the axis-aligned box of a tilted piece does: the
 *    march skips up to the shell on such bounds without a distance query.
 *  - the neighbour across each of its four edges: the piece, and which of
 *    its edges, that continues the surface there, so that a seeded Newton
 *    query whose descent reaches an edge carries on over it instead of
 *    clipping from scratch (bezier_distance.h, "hand-over").
 *
 * Layouts (kernels/render_layout.h): IRID_PIECE_OBB_FLOATS floats per piece
 * (three rows axis.xyz, -axis . centre, then the half-extents and 0), and
 * 4 ints per piece, edge e = 0 (u = 0), 1 (u = 1), 2 (v = 0), 3 (v = 1):
 * 4 * neighbour + its edge, or -1 where the surface ends. */
#ifndef IRID_PATCH_PIECES_H
#define IRID_PATCH_PIECES_H

#include "base/irid_error.h"
#include "geom/patches.h"

/* obb[IRID_PIECE_OBB_FLOATS * m->count]: the oriented boxes, in float, each
 * widened by the rounding of the control points to float (so that it holds
 * the surface the kernel evaluates). */
void irid_pieces_obb(const irid_patch_model *m, float *obb);

/* nbr[4 * m->count]: the edge neighbours.  Edge e of piece p and edge f of
 * piece q are neighbours when three points of e (its ends and middle) lie
 * within tol of the curve of f and the two pieces lie on either side of it
 * (p != q).  A T-junction (e longer than f) links e to the piece whose edge
 * holds e's middle.  Returns -1 with a message on running out of memory. */
int irid_pieces_neighbours(const irid_patch_model *m, double tol, int *nbr, irid_err *err);

/* A piece and its box's lower x, for sweeps along x: irid_piece_x_cmp
 * orders them by that (qsort). */
typedef struct irid_piece_x {
    double x;
    int piece;
} irid_piece_x;
int irid_piece_x_cmp(const void *a, const void *b);

/* cone[4 * m->count]: each piece's chord cone (kernels/render.cl
 * leave_skip): the unit axis a of the cross products u_i x v_j of every
 * difference of the control net along u with every one along v, and
 * sin(theta) + 0.05, theta the largest angle from a to them; 2 where a
 * product vanishes or theta reaches 90 degrees (no cone).  A direction d
 * with |d . a| above it has d . (u_i x v_j) of one sign for all pairs, so
 * no chord of the piece is parallel to d. */
void irid_pieces_chord_cone(const irid_patch_model *m, float *cone);

/* The pieces that crowd each piece: for piece p, the pieces q whose
 * control-net boxes lie within 2 max(soft[p], soft[q]) of p's box (near),
 * less p's own sheet there: the near pieces reached from p over edge
 * neighbours (nbr, taken both ways) through near pieces whose mean normals
 * (the nets' corner diagonals crossed) stay within 60 degrees of p's.  The
 * marcher trusts a seeded distance inside the shell (within the softness
 * of piece p) only after checking these (render.cl hyper): a point within
 * d < s of p is more than d from any piece whose box is at least 2 s from
 * p's, and on p's own sheet, smooth over that distance, the seeded descent
 * walks to the closest point; another sheet (a nested one, a fold, a tight
 * bend) is not reached that way, so it is listed.  crowd[2 p], crowd[2 p + 1]: the first of p's entries
 * in *list and their count, or -1 for more than cap of them (then every
 * piece the boxes cannot rule out is checked).  *list is allocated (free
 * it), *nlist its length.  soft[p]: the softness of p's object.  Returns -1
 * with a message on running out of memory. */
int irid_pieces_crowded(const irid_patch_model *m, const double *soft, const int *nbr, int cap, int *crowd,
                        int **list, int *nlist, irid_err *err);

#endif
