/* irid: render_layout.h -- the renderer's device buffers, shared by the host
 * (host/render.c fills them) and kernels/render.cl.  Flat float/int arrays.
 *
 * camera   float[IRID_CAM_FLOATS]: origin xyz, forward xyz (unit), right xyz
 *          and up xyz (scaled so that pixel (px, py) looks along
 *          forward + (2 px/W - 1) right + (1 - 2 py/H) up), width, height.
 * objects  float[IRID_OBJ_FLOATS] per object (fields below).
 * patch_object int[patches]: the object of each patch; the marched
 *          (shape-modulated) objects have their own patch set, BVH (boxes
 *          inflated by the shell) and mpatch_object.
 * stacks   int[IRID_STACK_INTS] per stack: first medium, media count,
 *          lossless (0/1), first material, material count, and 1 + the
 *          incident medium's material for a reversed stack (0: the front
 *          stack, entered from the ambient), and 1 + the ambient's material
 *          when its index varies with the wavelength (0: the constant
 *          stack_n0 of the front stack is exact).
 * media    float[4] per medium: material (0.. count-1 within its stack),
 *          d_nm, global layer index (for irid_mod_d), 0; the media of a
 *          stack run from the ambient down to the substrate.
 * mat_n550 float per material: n at 550 nm (the input of index chains).
 * stack_tab int[IRID_FILM_TAB_INTS] per stack side (front stacks, then
 *          their reversed ones): the offset of its first film table in
 *          film_tab in nodes (-1: the film is evaluated at every hit), the
 *          tables' cos and wavelength node counts, the number of tables,
 *          the offset of their keys in film_key and a key's length (0: one
 *          table, the stack is unmodulated), 0, 0 (render.cl, film_rt).
 * film_tab float2 (R, T) per node of the film tables, row by row in cos.
 * film_key float per key entry: a table's film parameters (modulated
 *          thicknesses of the films, then index shifts of the materials).
 * stack_n0 float per stack: the ambient's (real) index.
 * mat_nk   float[2] (n, k) per material per nm, IRID_SPEC_COUNT entries from
 *          IRID_SPEC_FIRST.
 * lights   float[IRID_LIGHT_FLOATS] per light.
 * env      float[IRID_ENV_FLOATS + IRID_ENV_TABLE_FLOATS]: the fields below,
 *          then the table of the sky (IRID_RENV_SKY; zeros otherwise): per nm
 *          from IRID_SPEC_FIRST, 4 floats: the CIE daylight basis S0, S1, S2
 *          and the sun's spectral radiance in the renderer's units.
 * envmap   float4 per texel of the lat-long map, row 0 at the zenith: band
 *          coefficients of kernels/env_uplift.h (one dummy texel without a map).
 * spec     float[4 * IRID_SPEC_COUNT]: CIE 1931 x, y, z and D65 / 100 per nm.
 * accum    float[4] per tile pixel: X, Y, Z, samples.
 *
 * Spectra (lights, environment, base albedo) are (kind, value) pairs, the
 * kind an irid_rspec_kind (kernels/spectrum_kinds.h): IRID_RSPEC_CONSTANT
 * value, IRID_RSPEC_D65 (relative, 1 at 560 nm) times value,
 * IRID_RSPEC_BLACKBODY of temperature value, normalised to 1 at 560 nm,
 * IRID_RSPEC_SUN the sky's sun (the env table's last column) times value.
 *
 * The kinds and types below are stored as floats in the float buffers;
 * compare them with (float)IRID_...  The kernel arguments that carry these
 * buffers are listed once, in kernels/render_buffers.h.
 */
#ifndef IRID_RENDER_LAYOUT_H
#define IRID_RENDER_LAYOUT_H

#include "spectrum_kinds.h"

/* IRID_OBJ_BASE: what lies under the film */
typedef enum irid_rbase {
    IRID_RBASE_BLACK = 0,     /* absorbs what the film transmits */
    IRID_RBASE_DIFFUSE = 1,   /* Lambertian, albedo IRID_OBJ_ALBEDO_K/V */
    IRID_RBASE_DIELECTRIC = 2 /* thin, index IRID_OBJ_BASE_N: light goes straight through */
} irid_rbase;

/* IRID_OBJ_DENSITY: the hypertexture's density D of the distance d */
typedef enum irid_rdensity {
    IRID_RDENSITY_QUADRATIC = 0, /* 1 - (d/s)^2 */
    IRID_RDENSITY_LINEAR = 1     /* 1 - d/s */
} irid_rdensity;

/* IRID_LIGHT_TYPE */
typedef enum irid_rlight {
    IRID_RLIGHT_POINT = 0,
    IRID_RLIGHT_DIRECTIONAL = 1, /* IRID_LIGHT_POS is the direction towards the light */
    IRID_RLIGHT_SPHERE = 2,      /* sampled over its surface, IRID_LIGHT_RADIUS */
    /* the sky's sun (added by the host for IRID_RENV_SKY): a disc of directions
     * around the unit IRID_LIGHT_POS (towards the sun), IRID_LIGHT_RADIUS is
     * 1 - cos of its angular radius; radiance intensity x spectrum */
    IRID_RLIGHT_SUN = 3,
    /* a parallelogram, IRID_LIGHT_POS a corner, IRID_LIGHT_EDGE_U and _V its
     * edges, sampled by area; radiance intensity x spectrum from the side
     * edge_u x edge_v points to (both sides when IRID_LIGHT_TWO_SIDED is 1) */
    IRID_RLIGHT_RECT = 4
} irid_rlight;

/* IRID_ENV_TYPE */
typedef enum irid_renv {
    IRID_RENV_UNIFORM = 0,
    IRID_RENV_GRADIENT = 1, /* horizon to zenith along IRID_ENV_UP */
    IRID_RENV_SKY = 2       /* Preetham et al. 1999 (kernels/sky.h), IRID_ENV_SKY_* and the table */
} irid_renv;

#define IRID_SPEC_FIRST 380
#define IRID_SPEC_LAST 780
#define IRID_SPEC_COUNT 401

#define IRID_CAM_FLOATS 16
#define IRID_STACK_INTS 8
#define IRID_FILM_TAB_INTS 8
/* counters per pixel (render_tile's stats): distance queries, those answered
 * by clipping, march steps, marched segments out of steps, film evaluations
 * from a table, film evaluations layer by layer, the march's ball jumps and
 * its restarted stale seeds */
#define IRID_RSTAT_COUNT 8
/* the most pieces of other sheets listed near a marched piece
 * (mpiece_crowd; host/geom/patch_pieces.h irid_pieces_crowded) */
#define IRID_PIECE_CROWD_CAP 64
/* the kernel keeps the modulated thicknesses of a stack's first
 * IRID_RENDER_MAX_LAYERS films and the index shifts of its first
 * IRID_RENDER_MAX_MAT materials (render.cl, film_params); a film table's key
 * (stack_tab) covers a stack only within both */
#ifndef IRID_RENDER_MAX_LAYERS
#define IRID_RENDER_MAX_LAYERS 128
#endif
#ifndef IRID_RENDER_MAX_MAT
#define IRID_RENDER_MAX_MAT 8
#endif

#define IRID_OBJ_STACK 0     /* stack index */
#define IRID_OBJ_BASE 1      /* an irid_rbase */
#define IRID_OBJ_ALBEDO_K 2  /* base albedo spectrum kind (irid_rspec_kind) */
#define IRID_OBJ_ALBEDO_V 3  /* ... and value */
#define IRID_OBJ_BASE_N 4    /* dielectric base index */
#define IRID_OBJ_ROUGH 5     /* GGX alpha of the film's specular lobe */
#define IRID_OBJ_ONESIDED 6  /* 1: the back side shows the base only */
#define IRID_OBJ_MARCH 7     /* 1: shape-modulated hypertexture, ray marched */
#define IRID_OBJ_SOFT 8      /* hypertexture softness s */
#define IRID_OBJ_LIPSCHITZ 9 /* Lipschitz bound of H in space (<= 0: fixed steps) */
#define IRID_OBJ_DENSITY 10  /* an irid_rdensity */
#define IRID_OBJ_THRESHOLD 11 /* the surface is H = threshold */
#define IRID_OBJ_STEP 12     /* fixed march step, scene units */
#define IRID_OBJ_TOL 13      /* march tolerance (bisection, least step) */
#define IRID_OBJ_GRAD_H 14   /* finite-difference step of the gradient normal */
#define IRID_OBJ_MSHELL 16   /* the largest reach of any marched object (the same in every record) */
#define IRID_OBJ_REACH 17    /* no surface farther than this from the patches (at most the softness) */
#define IRID_OBJ_STACK_BACK 15 /* the reversed stack seen from the back; -1: none (opaque substrate) */
#define IRID_OBJ_SHAPE_USES 18 /* what a marched object's shape chain reads: IRID_SHAPE_USES_* bits */
#define IRID_OBJ_SHAPE_IN_SLOPE 19 /* dH/dD where IRID_SHAPE_IN_AFFINE is set */
#define IRID_OBJ_FLOATS 20

/* IRID_OBJ_SHAPE_USES bits (host/scene/modulation.h irid_mod_uses): the
 * march's normal differentiates the chain only in what it reads */
#define IRID_SHAPE_USES_X 1  /* the position x */
#define IRID_SHAPE_USES_UV 6 /* the patch parameters u or v */
#define IRID_SHAPE_USES_IN 16 /* the density D */
#define IRID_SHAPE_IN_AFFINE 32 /* H = k D + f(x, u, v), k in IRID_OBJ_SHAPE_IN_SLOPE (no clamp) */

/* Per marched piece (host/geom/patch_pieces.h): its oriented box, three rows
 * (axis.xyz, -axis . centre) then the half-extents (and 0), and the edge
 * neighbours, 4 ints: 4 * piece + its edge, or -1. */
#define IRID_PIECE_OBB_FLOATS 16

#define IRID_LIGHT_TYPE 0 /* an irid_rlight */
#define IRID_LIGHT_POS 1  /* position, or direction towards the light */
#define IRID_LIGHT_RADIUS 4
#define IRID_LIGHT_INTENSITY 5
#define IRID_LIGHT_SPEC_K 6
#define IRID_LIGHT_SPEC_V 7
#define IRID_LIGHT_EDGE_U 8      /* rect: 8, 9, 10 */
#define IRID_LIGHT_EDGE_V 11     /* rect: 11, 12, 13 */
#define IRID_LIGHT_TWO_SIDED 14  /* rect: 1 emits from both faces */
#define IRID_LIGHT_AREA 15       /* rect: |edge_u x edge_v| */
#define IRID_LIGHT_FLOATS 16

#define IRID_ENV_TYPE 0 /* an irid_renv */
#define IRID_ENV_INTENSITY 1
#define IRID_ENV_ZENITH_K 2
#define IRID_ENV_ZENITH_V 3
#define IRID_ENV_HORIZON_K 4
#define IRID_ENV_HORIZON_V 5
#define IRID_ENV_UP 6 /* unit vector: 6, 7, 8 */
#define IRID_ENV_MAP_W 9 /* > 0: a lat-long map replaces the sky (envmap buffer) */
#define IRID_ENV_MAP_H 10
#define IRID_ENV_MAP_INTENSITY 11
#define IRID_ENV_MAP_FRAME 12 /* 9 floats, rows of R^T: map direction = R^T d */
/* the sky (IRID_RENV_SKY), IRID_ENV_UP its zenith: */
#define IRID_ENV_SKY_PEREZ 24 /* 3 x 6 floats, for Y, x and y: A, B, C, D, E and the zenith
                                 value / F(0, theta_s) */
#define IRID_ENV_SKY_SUN 42   /* unit direction towards the sun: 42, 43, 44 */
#define IRID_ENV_SKY_BASIS_Y 45 /* the Y of S0, S1, S2 (the table's), renderer units: 45, 46, 47 */
#define IRID_ENV_SKY_GROUND 48  /* below the horizon: radiance c0 S0 + c1 S1 + c2 S2 + c3 sun,
                                   times IRID_ENV_INTENSITY: 48..51 */
#define IRID_ENV_SKY_SUN_H 52   /* 1 - cos of the sun disc's angular radius; 0: no disc */
#define IRID_ENV_FLOATS 56
#define IRID_ENV_TABLE IRID_ENV_FLOATS /* offset of the sky's table in env */
#define IRID_ENV_TABLE_FLOATS (4 * IRID_SPEC_COUNT)

#endif
