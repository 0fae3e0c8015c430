/* irid: patch_split.h -- splitting Bezier patches into pieces with tight
 * boxes (de Casteljau subdivision in double), for the marcher.
 *
 * A long, curved patch (such as the strips of an earlier beetle's elytra,
 * tests/data/patches/elytra_long_strips.bpt, each the length of the body)
 * has a box that overlaps many others, so a point query near it must
 * try many patches.  Its pieces, each the exact restriction of the patch to
 * a parameter rectangle [u0, u1] x [v0, v1], describe the same surface with
 * small boxes.  Each piece remembers its source patch and rectangle, so a
 * closest point (piece, s, t) maps back to the source's
 * (u0 + s (u1 - u0), v0 + t (v1 - v0)) for the modulation functions. */
#ifndef IRID_PATCH_SPLIT_H
#define IRID_PATCH_SPLIT_H

#include "base/irid_error.h"
#include "geom/patches.h"

/* Where piece k of a split came from. */
typedef struct irid_piece_map {
    int source;       /* patch index in the input model */
    double u0, u1, v0, v1;
} irid_piece_map;

typedef struct irid_split_opts {
    double max_extent;   /* split until a piece's control-net box is at most this wide (scene units) */
    int max_pieces;      /* per source patch (>= 1) */
} irid_split_opts;

/* Split every patch of `in` into out (initialised here) and map[out->count]
 * (allocated here; free() it).  A patch is halved, in the parameter whose
 * control polygon is longer, until every piece's control-net box has a
 * largest side <= max_extent or the patch has max_pieces pieces. */
int irid_patches_split(const irid_patch_model *in, const irid_split_opts *o, irid_patch_model *out,
                       irid_piece_map **map, irid_err *err);

#endif
