/* irid: scene.h -- the scene a render reads: camera, lights, environment,
 * objects (patches, transform, film material, hypertexture, film
 * modulation) and render settings, parsed from a JSON scene file.
 *
 * The schema, units and defaults are documented in scenes/README.md; the
 * defaults below are the same.  Units: nm for thicknesses, scene units for
 * positions and lengths, degrees for angles.  Everything geometric is in
 * double; the renderer rounds to float when it builds device buffers.
 *
 * Errors name the file, line and column and the path of the offending value:
 *     scene.json:14:22: objects[2].material.base.type: unknown base type
 *     "metal" (expected diffuse, black, dielectric)
 * Unknown keys are errors, every number is range checked, stacks are loaded
 * and validated over 380-780 nm, inline patch sets and modulation chains are
 * parsed (their errors too come at load time, with the scene file's
 * positions).  Patch files are only checked to exist and be readable;
 * irid_scene_object_patches loads them.  A loaded scene keeps no JSON. */
#ifndef IRID_SCENE_H
#define IRID_SCENE_H

#include <stdint.h>

#include "base/irid_error.h"
#include "base/json.h"
#include "film/stack.h"
#include "geom/patches.h"
#include "scene/modulation.h"

#define IRID_SCENE_PATH_CAP 4096 /* file names */
#define IRID_SCENE_MAX_LIGHTS 256
#define IRID_SCENE_MAX_OBJECTS 4096
#define IRID_SCENE_MAX_SIZE 16384  /* image width and height */
#define IRID_SCENE_MIN_WAVELENGTHS 4
#define IRID_SCENE_MAX_WAVELENGTHS 64
#define IRID_SCENE_LAMBDA_MIN_NM 380.0 /* the spectral range rendered */
#define IRID_SCENE_LAMBDA_MAX_NM 780.0

/* ------------------------------------------------------------ spectra */

typedef enum irid_spectrum_kind {
    IRID_SPECTRUM_D65,       /* "d65": CIE D65, 1 at 560 nm */
    IRID_SPECTRUM_BLACKBODY, /* {"blackbody": K}: Planck, 1 at 560 nm */
    IRID_SPECTRUM_CONSTANT   /* {"constant": v}: v at every wavelength */
} irid_spectrum_kind;

/* A relative spectrum; the quantity it scales (radiance, irradiance,
 * albedo) comes from where it is used. */
typedef struct irid_scene_spectrum {
    irid_spectrum_kind kind;
    double value; /* blackbody: temperature in K; constant: the value */
} irid_scene_spectrum;

/* The spectrum's value at l_nm (D65 and blackbody normalised to 1 at
 * 560 nm). */
double irid_scene_spectrum_eval(const irid_scene_spectrum *s, double l_nm);

/* ------------------------------------------------------------- camera */

typedef struct irid_scene_camera {
    double from[3]; /* eye; default (0, 0, 5) */
    double at[3];   /* looked-at point; default (0, 0, 0) */
    double up[3];   /* default (0, 1, 0); need not be orthogonal to the view */
    double fov_deg; /* vertical field of view, in (0, 180); default 40 */
    int width;      /* pixels, 1..16384; default 640 */
    int height;     /* pixels, 1..16384; default 480 */
} irid_scene_camera;

/* ------------------------------------------------------------- lights */

typedef enum irid_light_type {
    IRID_LIGHT_POINT,       /* radiant intensity = intensity * spectrum, 1/r^2 */
    IRID_LIGHT_DIRECTIONAL, /* irradiance (normal to the direction) = intensity * spectrum */
    IRID_LIGHT_SPHERE,      /* emitted radiance = intensity * spectrum on its surface */
    IRID_LIGHT_RECT         /* a parallelogram, emitted radiance = intensity * spectrum */
} irid_light_type;

typedef struct irid_scene_light {
    irid_light_type type;
    double position[3];  /* point, sphere (required); rect: "corner" (required) */
    double direction[3]; /* directional (required): where the light travels, unit length */
    double radius;       /* sphere (required, > 0) */
    irid_scene_spectrum spectrum; /* default d65 */
    double intensity;    /* >= 0; default 1 */
    double edge_u[3], edge_v[3]; /* rect (required): the edges from the corner, spanning an area */
    int two_sided;       /* rect: 1 emits from both faces; default 0 (the side of edge_u x edge_v) */
} irid_scene_light;

/* -------------------------------------------------------- environment */

typedef enum irid_env_type {
    IRID_ENV_UNIFORM, /* radiance = intensity * spectrum in every direction */
    IRID_ENV_GRADIENT, /* intensity * lerp(horizon, zenith, max(0, dir . up)) */
    IRID_ENV_SKY       /* Preetham et al. 1999 daylight and sun (colour/sky.h) around up */
} irid_env_type;

typedef struct irid_scene_environment {
    int present;                 /* 0: no "environment" key, black (intensity 0) */
    irid_env_type type;          /* default uniform */
    irid_scene_spectrum spectrum; /* uniform; default d65 */
    irid_scene_spectrum zenith;  /* gradient; default d65 */
    irid_scene_spectrum horizon; /* gradient; default d65 */
    double up[3];                /* gradient and map orientation; unit; default (0, 1, 0) */
    double intensity;            /* >= 0; default 1 when present */
    int has_map;
    char map[IRID_SCENE_PATH_CAP]; /* lat-long EXR, resolved against the scene's folder */
    double map_intensity;        /* >= 0; default 1 */
    /* sky */
    double turbidity;            /* [1.7, 10]; default 3 */
    double sun_elevation_deg;    /* [0, 90] above the horizon; default 45 */
    double sun_azimuth_deg;      /* about up, 0 towards -z (as the map's centre), 90 towards +x;
                                    default 0 */
    int has_sun_direction;       /* "sun_direction" given: it replaces elevation and azimuth */
    double sun_direction[3];     /* unit, towards the sun, at or above the horizon */
    int sun;                     /* the sun's disc shines; default 1 */
    double ground_albedo;        /* [0, 1], the grey ground below the horizon; default 0.2 */
} irid_scene_environment;

/* ------------------------------------------------------------ objects */

/* A modulation chain, parsed at load time (scene/modulation.h), and its path
 * in the scene file, for irid_scene_fail_at. */
typedef struct irid_scene_chain {
    irid_mod_chain *chain; /* NULL: none; irid_scene_free frees it */
    char path[IRID_JSON_PATH_CAP];
} irid_scene_chain;

typedef enum irid_base_type {
    IRID_BASE_BLACK,      /* light transmitted through the film is absorbed */
    IRID_BASE_DIFFUSE,    /* a Lambertian body of the given albedo under the film */
    IRID_BASE_DIELECTRIC  /* a clear body of index n: light refracts through and on */
} irid_base_type;

typedef struct irid_scene_base {
    irid_base_type type;          /* default black */
    irid_scene_spectrum albedo;   /* diffuse: {"constant": v}, v in [0, 1]; default 0.8 */
    double n;                     /* dielectric: in (0, 10]; default the stack
                                     substrate's n at 560 nm */
} irid_scene_base;

typedef struct irid_scene_material {
    irid_stack stack;           /* loaded, validated, with thicken_nm applied */
    char stack_source[IRID_SCENE_PATH_CAP]; /* "preset:NAME", the resolved file, or "inline" */
    double thicken_nm;          /* added to every film (clamped at 0); default 0 */
    irid_scene_base base;
    double roughness;           /* [0, 1]; 0 is a perfect mirror; default 0 */
    int one_sided;              /* 1: the back side sees only the base; default 0 */
} irid_scene_material;

typedef enum irid_density_kind {
    IRID_DENSITY_QUADRATIC, /* D = 1 - (d/s)^2 (eq. 5, read as in docs/physics.md) */
    IRID_DENSITY_LINEAR     /* D = 1 - d/s */
} irid_density_kind;

typedef struct irid_scene_hypertexture {
    int enabled;
    double softness;        /* s > 0, scene units (after the transform) */
    irid_density_kind density; /* default quadratic */
    double threshold;       /* the surface is H = threshold, inside H > threshold;
                               in [0, 1); default 0 (the paper's H > 0) */
    irid_scene_chain shape; /* optional: the shape modulation (eqs. 6, 24) */
} irid_scene_hypertexture;

typedef enum irid_film_quantity {
    IRID_FILM_THICKNESS, /* d' = chain(x, u, v) applied to d (eqs. 8, 20, 22) */
    IRID_FILM_INDEX      /* n' = chain applied to n (eqs. 9, 21) */
} irid_film_quantity;

/* One "thickness" or "index" entry: the films it applies to, resolved to
 * medium numbers 1..N of the stack (the paper's j), ascending. */
typedef struct irid_scene_film_mod {
    int *media;
    int nmedia;
    irid_scene_chain chain;
} irid_scene_film_mod;

typedef struct irid_scene_film {
    irid_scene_film_mod *thickness;
    int nthickness;
    irid_scene_film_mod *index;
    int nindex;
} irid_scene_film;

typedef struct irid_scene_object {
    char name[128];                 /* "name", default "objects[I]" */
    char path[IRID_JSON_PATH_CAP];  /* "objects[I]", for messages */
    /* Patches: exactly one of a file (resolved against the scene's folder,
     * or "synth:NAME") and an inline {"patches": [...]} value. */
    char patches_file[IRID_SCENE_PATH_CAP];
    irid_patch_model *patches_inline; /* the inline set, parsed at load time, or NULL */
    double transform[16];           /* row-major 4x4, p' = M p, M = T R S */
    irid_scene_material material;
    irid_scene_hypertexture hypertexture;
    irid_scene_film film;
} irid_scene_object;

/* ------------------------------------------------------------- render */

typedef enum irid_march_mode {
    IRID_MARCH_LIPSCHITZ, /* sphere tracing on a Lipschitz bound of the density */
    IRID_MARCH_FIXED      /* a constant step */
} irid_march_mode;

typedef enum irid_normal_mode {
    IRID_NORMAL_CENTRAL,   /* central differences of the density (eq. 7, 6 queries) */
    IRID_NORMAL_ONE_SIDED, /* eq. 7 as printed (3 extra queries) */
    IRID_NORMAL_CHAIN      /* the chain rule through the closest point (no extra query; default) */
} irid_normal_mode;

typedef enum irid_march_distance {
    IRID_MARCH_DIST_SEEDED,   /* Newton from the previous step's closest point, clipping fallback */
    IRID_MARCH_DIST_VERIFIED, /* seeded, then the other patches clipped against its distance */
    IRID_MARCH_DIST_CLIP      /* Bezier clipping from scratch at every step */
} irid_march_distance;

/* render.branches: how a path goes on from a hit whose film both reflects and
 * transmits into a base (docs/renderer.md, "Per sample") */
typedef enum irid_branches {
    IRID_BRANCHES_SPLIT, /* "split" (default): both traced at the first hit, then "probe" */
    IRID_BRANCHES_PROBE, /* "probe": one branch goes on, the other probed for the light beyond it */
    IRID_BRANCHES_ONE    /* "one": one branch goes on, the other is not traced */
} irid_branches;

typedef enum irid_sampler {
    IRID_SAMPLER_SOBOL,      /* scrambled Sobol pairs for a sample's first draws (kernels/rng.h) */
    IRID_SAMPLER_INDEPENDENT /* a hash per draw */
} irid_sampler;

typedef struct irid_scene_render {
    int spp;           /* samples per pixel, 1..1048576; default 16 */
    int wavelengths;   /* per sample, 4..64; default 16 */
    int max_depth;     /* surface interactions per path, 1..64; default 4 */
    uint32_t seed;     /* 0..4294967295; default 0 */
    irid_march_mode march_mode; /* default lipschitz */
    double march_step;      /* scene units, >= 0; 0: softness / 8 (see irid_scene_march_step) */
    double march_tolerance; /* scene units, >= 0; 0: softness / 1000 */
    int march_max_steps;    /* per ray and marched object, 1..1000000; default 1024 */
    double march_split;     /* largest piece of a split marched patch, scene units; 0: no split;
                             * < 0 (the default when absent): automatic */
    irid_march_distance march_distance; /* default seeded */
    double march_relax;     /* over-relaxed skips, 1..1.9 (1: off); default 1.6 */
    irid_normal_mode normal; /* default central */
    int tile;          /* square tile edge in pixels, 1..4096; default 64 */
    irid_sampler sampler; /* default sobol */
    int film_direct;      /* render.film "direct": no film tables; default 0 ("auto") */
    irid_branches branches; /* default split */
    int mis;              /* render.mis: 0 "glossy" (default), 1 "all", 2 "off" (render/render.h irid_render_job) */
    int split_off;        /* render.split "off": exactly intersected patches are not split; default 0 ("auto") */
    int lam_observer;     /* render.wavelength_sampling "observer"; default 0 ("uniform") */
    double adaptive_error; /* render.adaptive.error: a pixel stops once its estimated error (about
                            * CIEDE2000 units) is below it; 0 (the default): every pixel gets spp */
    int adaptive_min_spp;  /* render.adaptive.min_spp: samples every pixel gets first; default 16 */
} irid_scene_render;

/* ---------------------------------------------------------- overrides */

/* An override of the scene file's JSON, KEY=VALUE (irid render --set; see
 * irid_scene_load_with), as applied. */
typedef struct irid_scene_set {
    char *arg;   /* "--set KEY=VALUE" as given (VALUE cut at 64 characters), for messages */
    char *label; /* "FILE: --set KEY=VALUE": the document name of messages about its value */
    char *canon; /* "PATH=JSON": its path and the value as compact JSON, keys sorted (for the
                    content hash and a piece's header) */
    char path[IRID_JSON_PATH_CAP];   /* the value's path: objects[0].hypertexture.softness */
    char origin[IRID_JSON_PATH_CAP]; /* the shallowest value it created or replaced */
} irid_scene_set;

/* -------------------------------------------------------------- scene */

typedef struct irid_scene {
    char file[IRID_SCENE_PATH_CAP]; /* the path given to irid_scene_load */
    char dir[IRID_SCENE_PATH_CAP];  /* its folder ("" for the current one) */
    char *text;                     /* the file's text, for irid_scene_fail_at */
    size_t text_len;
    irid_scene_camera camera;
    irid_scene_light *lights;
    int nlights;
    irid_scene_environment environment;
    irid_scene_object *objects;
    int nobjects;
    irid_scene_render render;
    irid_scene_set *sets; /* the overrides applied to the file, in order */
    int nsets;
} irid_scene;

/* Every field at its default, no objects, no lights. */
void irid_scene_defaults(irid_scene *s);

/* Parse and check a scene file.  On failure *out is left empty (safe to
 * irid_scene_free) and err holds "file:line:col: path: message". */
int irid_scene_load(const char *path, irid_scene *out, irid_err *err);

/* The same from a text; `name` stands for the file in messages and `dir`
 * resolves relative paths (NULL: the current folder). */
int irid_scene_parse(const char *text, const char *name, const char *dir, irid_scene *out,
                     irid_err *err);

/* The same with overrides: each sets[i] is "KEY=VALUE" (KEY a dotted path
 * into the scene's JSON, VALUE JSON or a bare word; base/json.h,
 * irid_json_set_dotted and irid_json_loose_value), applied in order to the
 * parsed JSON before anything is read from it, so a later one wins and the
 * overridden scene is checked exactly as a file would be.  A message about a
 * value an override gave (or created an object for) names it instead of a
 * position in the file, which does not hold that value:
 *     scene.json: --set render.spp=lots: render.spp: expected an integer ...
 * and one about a value that holds an overridden one names the override too:
 *     scene.json (with --set lights.0.type=sphere): lights[0]: missing key ...
 * (err->file is the scene file; line and column 0).  A KEY that cannot be
 * set (an index past an array's end, a step into a number) or a VALUE that
 * is not JSON although it starts as JSON fails with "FILE: --set
 * KEY=VALUE: why".  The overrides are kept in out->sets (see
 * irid_scene_content_hash). */
int irid_scene_load_with(const char *path, const char *const *sets, int nsets, irid_scene *out,
                         irid_err *err);
int irid_scene_parse_with(const char *text, const char *name, const char *dir,
                          const char *const *sets, int nsets, irid_scene *out, irid_err *err);

/* irid_scene_load_with that, when sandbox is non-zero (irid render
 * --sandbox), refuses every file the scene references (patch files, stack
 * files and their tables, inline stacks' tables, the environment map) whose
 * path, after resolving ".." and symbolic links (realpath), lies outside the
 * scene file's folder; checked before the file is opened, the message names
 * the key, the path given and where it resolves. */
int irid_scene_load_sandboxed(const char *path, const char *const *sets, int nsets, int sandbox,
                              irid_scene *out, irid_err *err);

void irid_scene_free(irid_scene *s);

/* Range checks of the values a command line may override (width, height,
 * spp, wavelengths, seed) and of everything else that has a range, for use
 * after the overrides.  Messages name the value's path (no position: the
 * value may not come from the file). */
int irid_scene_validate(const irid_scene *s, irid_err *err);

/* Fail with the position of `json_path` in the scene file:
 * "file:line:col: json_path: message" (for the modulation parser and the
 * renderer), or where an override gave that value, naming the override as
 * irid_scene_load_with does.  Returns -1. */
int irid_scene_fail_at(const irid_scene *s, irid_err *err, const char *json_path,
                       const char *fmt, ...) __attribute__((format(printf, 4, 5)));

/* Load object i's patches (its file, or the inline set) untransformed into
 * m (initialised here; free with irid_patches_free). */
int irid_scene_object_patches(const irid_scene *s, int i, irid_patch_model *m, irid_err *err);

/* p' = M p for a point, and the same without translation for a direction. */
void irid_scene_transform_point(const double m[16], const double p[3], double out[3]);
void irid_scene_transform_dir(const double m[16], const double d[3], double out[3]);

/* The modulation entry of object o for film medium j (1..N), or NULL. */
const irid_scene_film_mod *irid_scene_film_mod_for(const irid_scene_object *o,
                                                   irid_film_quantity q, int medium);

/* The march step and bisection tolerance for object o, in scene units
 * (render.march.step / tolerance, or the defaults relative to the object's
 * softness when those are 0). */
double irid_scene_march_step(const irid_scene *s, const irid_scene_object *o);
double irid_scene_march_tolerance(const irid_scene *s, const irid_scene_object *o);

#endif
