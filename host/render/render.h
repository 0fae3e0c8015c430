/* irid: render.h -- the renderer's host side: a resolved render job (world
 * geometry, stacks, lights, camera, settings), its device buffers, the tile
 * loop with bounded launches, accumulation to XYZ and the output images. */
#ifndef IRID_RENDER_H
#define IRID_RENDER_H

#include <signal.h>

#include "cl/cl_runtime.h"
#include "geom/patches.h"
#include "film/stack.h"

#include "kernels/render_layout.h" /* the kinds and types of the fields below */

typedef struct irid_spec {
    int kind;     /* an irid_rspec_kind: IRID_RSPEC_CONSTANT, _D65 (relative, 1 at 560 nm) x
                     value, _BLACKBODY */
    double value; /* the constant, the D65 scale, or the temperature in K */
} irid_spec;

typedef struct irid_render_light {
    int type;      /* an irid_rlight: IRID_RLIGHT_POINT, _DIRECTIONAL, _SPHERE, _RECT (the
                      sky's IRID_RLIGHT_SUN is added by the renderer, not given here) */
    double pos[3]; /* position, the direction towards the light, or a rect's corner */
    double radius;
    double intensity; /* a rect: its radiance is intensity x spectrum */
    irid_spec spectrum;
    double edge_u[3], edge_v[3]; /* a rect's edges from pos; it faces edge_u x edge_v */
    int two_sided;               /* a rect: 1 emits from both faces */
} irid_render_light;

#define IRID_RENDER_FILM_SLICES 4 /* film tables of a modulated stack, at most */

typedef struct irid_render_object {
    irid_patch_model patches; /* world space */
    int stack;                /* index into irid_render_job.stacks */
    int base;                 /* an irid_rbase: IRID_RBASE_BLACK, _DIFFUSE, _DIELECTRIC (thin) */
    irid_spec albedo;
    double base_n;
    double roughness;         /* GGX alpha; 0 = mirror-like film */
    int one_sided;
    /* a shape-modulated hypertexture: ray marched instead of intersected */
    int march;
    double softness;          /* s: the density falls from 1 on the patches to 0 at d = s */
    int density_linear;       /* an irid_rdensity: 1 - d/s (IRID_RDENSITY_LINEAR) or
                                 1 - (d/s)^2 (IRID_RDENSITY_QUADRATIC) */
    double threshold;         /* the surface is H = threshold */
    double lipschitz;         /* bound of |grad H| (> 0: sphere tracing), else fixed steps */
    /* its parts, |grad H| <= lip_base + lip_u |grad u| + lip_v |grad v|
     * (lip_base = L_in |grad D| + L_x): the host bounds each marched piece
     * with its own parameter speeds (render.c piece_lipschitz) */
    double lip_base, lip_u, lip_v;
    unsigned shape_uses;      /* irid_mod_uses of the shape chain (IRID_MOD_USES_*; H = D: USES_IN) */
    int shape_in_affine;      /* 1: H = shape_in_slope * D + f(x, u, v) (irid_mod_in_slope) */
    double shape_in_slope;
    double reach;             /* no surface (H = threshold) lies farther than this from the
                                 patches, from the chain's range (<= 0 or above the
                                 softness: the softness); the march skips up to it */
    double step, tol;         /* fixed step; tolerance of the bisection and least step */
    /* marched patches are split (geom/patch_split.h) into pieces whose
     * control-net boxes are at most this wide; 0: automatic (4 softness
     * radii, at least 1/64 of the object's diagonal); < 0: not split */
    double split_extent;
    /* 1 (set by irid_specialize_scene): no chain modulates its films, so R and T
     * depend on the angle and the wavelength only and the renderer may tabulate
     * its stack (job->film_direct 0); 0: evaluated at every hit */
    int film_uniform;
    /* a modulated film (film_uniform 0): the points of the object whose film
     * parameters recur over regions of it (host/render/film_slices.c), each
     * with the share of the patch samples that had them; the renderer
     * tabulates the film at each (kernels/render.cl, film_rt) */
    int film_nslices;
    double film_slice[IRID_RENDER_FILM_SLICES][5]; /* x, y, z, u, v */
    int film_slice_count[IRID_RENDER_FILM_SLICES], film_slice_samples;
} irid_render_object;

/* Progress of irid_render_run, called after each finished tile (the last
 * call has tiles_done == tiles_total): elapsed seconds since the call began
 * and the samples rendered so far. */
typedef void (*irid_render_progress_fn)(void *user, int tiles_done, int tiles_total,
                                        double elapsed_s, long long samples);

#define IRID_RENDER_MAX_LIGHTS 16 /* the sky's sun, when there is one, takes one of them */
#define IRID_RENDER_MAX_STACKS 16
/* at most this many pieces per marched patch (irid_render_object.split_extent) */
#define IRID_RENDER_SPLIT_MAX_PIECES 64
/* exact (not marched) curved patches are split into pieces at most the
 * object's diagonal / IRID_RENDER_EXACT_SPLIT_DIV wide, at most
 * IRID_RENDER_EXACT_SPLIT_MAX_PIECES a patch (render.split "auto";
 * docs/renderer.md: 1/32 and 256 against 1/8 and 16 took the seashell's
 * render from 11.6 to 9.0-10.3 s CPU, the image the same to rounding) */
#define IRID_RENDER_EXACT_SPLIT_DIV 32
#define IRID_RENDER_EXACT_SPLIT_MAX_PIECES 256

/* How a path goes on from a hit whose film both reflects and transmits into a
 * base (render.branches; kernels/render.cl render_tile, docs/renderer.md). */
typedef enum irid_render_branches {
    IRID_RENDER_BRANCHES_SPLIT, /* both traced at the first hit, each with its own weight; later hits as PROBE */
    IRID_RENDER_BRANCHES_PROBE, /* one goes on, chosen by its share; the other probed for the light beyond it */
    IRID_RENDER_BRANCHES_ONE    /* one goes on, the other is not traced */
} irid_render_branches;

typedef struct irid_render_job {
    double from[3], at[3], up[3], fov_deg;
    int width, height;
    irid_render_light lights[IRID_RENDER_MAX_LIGHTS];
    int nlights;
    int env_type; /* an irid_renv: IRID_RENV_UNIFORM, _GRADIENT (horizon to zenith along env_up),
                     _SKY (Preetham et al. 1999 around env_up, host/colour/sky.h) */
    double env_up[3];
    double env_intensity; /* the sky: its Y in kcd/m^2 is env_intensity renderer units */
    irid_spec env_zenith, env_horizon;
    /* IRID_RENV_SKY: the turbidity (1.7-10), the unit direction towards the
     * sun (at or above the horizon of env_up), whether the sun's disc shines
     * (a light the renderer adds, sampled directly, and the disc seen in
     * mirror-like reflections) and the grey albedo of the ground below the
     * horizon */
    double sky_turbidity;
    double sky_sun[3];
    int sky_sun_disc;
    double sky_ground_albedo;
    /* a lat-long environment map (replaces the sky when env_map_w > 0): band
     * coefficients, 4 floats per texel (host/env_map.h), owned by the job */
    float *env_map;
    int env_map_w, env_map_h;
    double env_map_intensity;
    irid_render_object *objects;
    int nobjects;
    irid_stack *stacks[IRID_RENDER_MAX_STACKS]; /* not owned */
    int nstacks;
    int spp, wavelengths, max_depth, tile;
    int march_max_steps; /* per marched ray segment */
    int normal_method;   /* marched normals: 2 chain rule at the closest point, 1 central, 0 one-sided differences */
    double march_relax;  /* over-relaxed skips of the march (1: off; 0 taken as the default 1.6) */
    int march_hint;      /* distance queries in the march: 0 clipping from scratch, 1 seeded
                            by the previous step (Newton), 2 seeded and verified */
    unsigned seed;
    int film_direct;         /* 1: no film tables (render.film "direct"); 0: tables for the stacks
                              * of unmodulated films (irid_render_object.film_uniform) */
    int lam_observer;        /* 1: wavelengths importance-sampled by the CIE observer
                              * (render.wavelength_sampling "observer"); 0 (default): uniform */
    int mis;                 /* rect lights and the sun (render.mis): 0 (default, "glossy") their light
                              * samples weighted against the rough film's reflection by the power
                              * heuristic, 1 ("all") the diffuse base's lobe too, 2 ("off") light
                              * samples alone */
    int exact_split_off;     /* 1: exactly intersected patches are not split (render.split "off");
                              * 0 (default): curved ones are split into pieces with tight boxes */
    irid_render_branches branches; /* render.branches (below); default split */
    int independent_samples; /* 0 (default): scrambled Sobol pairs for a sample's first draws
                              * (kernels/rng.h); 1: a hash per draw */
    double adaptive_error; /* > 0: adaptive sampling (irid_render_run_region): a pixel stops at its
                            * estimated error below this, after adaptive_min_spp samples */
    int adaptive_min_spp;
    const char *modulation_code; /* generated OpenCL C: irid_mod_d, irid_mod_n (may be NULL) */
    const char *shape_code;      /* generated OpenCL C: irid_mod_shape (may be NULL) */
    const char *kernel_defines;  /* for tests: more build options of the render kernel ("-DNAME=V ..."),
                                    appended to the ones the job implies; NULL: none */
    /* --spectral-exr: when non-NULL, receives width * height * spectral_bins
     * values, the mean spectral radiance of each pixel in bins evenly spaced
     * from 380 to 780 nm (relative units: the D65 environment of intensity 1
     * is D65(lambda) / D65(560)) */
    float *spectral;
    int spectral_bins;
    /* when non-NULL, told of the progress (the library never prints) */
    irid_render_progress_fn progress;
    void *progress_user;
    /* when non-NULL and *cancel becomes non-zero (a signal handler of the
     * application sets it), the render stops before its next kernel launch
     * and fails with "render cancelled" */
    volatile sig_atomic_t *cancel;
    /* for tests (irid render's IRID_TEST_PAUSE_AFTER_LAUNCHES): when
     * test_pause_after > 0, every launch renders one sample, and before the
     * launch that would follow the first test_pause_after launches (all
     * devices together) test_pause(test_pause_user) is called; it returns
     * when the render may go on (the cancel flag is checked right after), so
     * a signal can stop the render at a known sample */
    int test_pause_after;
    void (*test_pause)(void *user);
    void *test_pause_user;
} irid_render_job;

typedef struct irid_render_stats {
    double seconds;
    double samples_per_s;
    long long samples; /* pixel-samples rendered (with adaptive sampling, fewer than pixels * spp) */
    double rays_per_s;
    long long rays;
    long peak_rss_kb; /* at the end of irid_render_run; an application that writes
                         the output afterwards samples irid_render_peak_rss_kb() again */
    /* the march's work, summed over every pixel and sample (0 without
     * marched objects): distance queries, those answered by Bezier clipping
     * rather than from a seed, march steps, and marched ray segments that
     * ran out of steps (render.march.max_steps) and were taken as misses */
    long long march_queries, march_clipped, march_steps, march_exhausted;
    /* rays that left a surface by one ball instead of a climb of steps, and
     * queries whose seed was too far away and started afresh (render.cl
     * march_ball, hyper) */
    long long march_balls, march_reseeds;
    /* film evaluations read from a table and evaluated layer by layer */
    long long film_tabulated, film_evaluated;
    char features[1024]; /* the kernel specialisation, explained */
} irid_render_stats;

/* Render the job.  xyz receives width * height * 3 floats (CIE XYZ, Y = 1 for
 * a white diffuse reflector under the D65 environment of intensity 1).
 * Progress goes to job->progress, if set; nothing is printed. */
int irid_render_run(irid_cl *cl, const irid_render_job *job, float *xyz, irid_render_stats *st,
                    irid_err *err);

/* The camera rays of samples 0..job->spp-1 of each of npix pixels (px, py
 * pairs in pix), with job->seed: out gets 5 floats per ray, pixel-major:
 * the film-plane position fx, fy (pixel units) and the unit direction.  For
 * tests. */
int irid_render_camera_rays(irid_cl *cl, const irid_render_job *job, const int *pix, int npix,
                            float *out, irid_err *err);

/* The scene's kernel arguments of render.cl (kernels/render_buffers.h): how
 * many, and the name of the i-th (NULL out of range).  For tests. */
int irid_render_scene_arg_count(void);
const char *irid_render_scene_arg_name(int i);

/* Scene hits for n rays (origin xyz, direction xyz each): out gets 8 floats
 * per ray: t (-1 on a miss), normal xyz, object, u, v, 0.  For tests. */
int irid_render_probe(irid_cl *cl, const irid_render_job *job, const float *rays, int n,
                      float *out, irid_err *err);

/* Shadow rays: for n rays (origin xyz, direction xyz, tmax: 7 floats each)
 * out gets 1 where the scene has a surface between the ray offset and tmax,
 * else 0 (render.cl scene_occluded).  For tests. */
int irid_render_occluded(irid_cl *cl, const irid_render_job *job, const float *rays, int n, float *out,
                         irid_err *err);

/* Rays that leave a hit (render.cl render_leave): for n rays (origin xyz,
 * direction xyz, then the leaving direction in the hit's frame: tangent,
 * bitangent, normal on the side the ray came from; 9 floats each) out gets
 * 16 floats: the first hit's t (-1 on a miss) and point xyz, the leaving
 * ray's nearest hit t from its origin x + eps n (-1 on a miss), whether it
 * is occluded (1/0), its ball jumps and its restarted seeds, its direction
 * xyz, the normal n xyz, whether it skipped the exact piece it left (1/0)
 * and 0.  For tests. */
int irid_render_leave(irid_cl *cl, const irid_render_job *job, const float *rays, int n, float *out,
                      irid_err *err);

/* The process's peak resident set so far, in KB (getrusage). */
long irid_render_peak_rss_kb(void);

/* XYZ to linear sRGB RGBA half EXR and an sRGB PNG preview (exposure in
 * stops; values above 1 clip), both written atomically.  Either path may be
 * NULL. */
int irid_render_write(const float *xyz, int width, int height, const char *exr_path,
                      const char *png_path, double exposure, irid_err *err);

/* The job's spectral bins as a spectral EXR (Fichet, Pacanowski & Wilkie
 * 2021: one FLOAT channel per bin named like S0.550,000000nm), atomically. */
int irid_render_write_spectral(const float *spectral, int bins, int width, int height,
                               const char *path, irid_err *err);


/* ------------------------------------------------- pieces, several devices */

/* A piece of a render: pixels x0..x1-1 by y0..y1-1 (half-open) of the job's
 * width x height image and samples sample0..sample1-1 of job->spp: exactly
 * the samples a one-shot render of job->spp draws for those pixels (the
 * kernel's random numbers hash pixel, sample and seed; the stratification
 * uses job->spp). */
typedef struct irid_render_region {
    int x0, x1, y0, y1;
    int sample0, sample1;
} irid_render_region;

/* The whole image, every sample. */
irid_render_region irid_render_region_full(const irid_render_job *job);

/* 0 when r is a non-empty window inside the image and a non-empty sample
 * range inside 0..job->spp; else -1 with a message. */
int irid_render_region_check(const irid_render_job *job, const irid_render_region *r, irid_err *err);

/* Render region r on ncl >= 1 devices (cls[0..ncl-1], opened by the caller).
 * The region is cut into tiles of job->tile pixels from its corner; with
 * several devices one host thread per device (each with its own program,
 * buffers and launches on its own context and queue) takes the next tile
 * from a shared queue until none is left.  accum receives 4 floats per pixel
 * of the region, row-major: the sums of X, Y, Z over the samples and the
 * sample count, as the kernel accumulated them (per pixel in sample order,
 * whatever the launch split, the tile or the device), so the result does
 * not depend on the split over devices.  job->spectral must be NULL.
 * tiles_per_device (may be NULL) gets each device's tile count; st sums the
 * devices' work (features: the first device's).  Nothing is printed. */
int irid_render_run_region(irid_cl *cls, int ncl, const irid_render_job *job,
                           const irid_render_region *r, float *accum, irid_render_stats *st,
                           int *tiles_per_device, irid_err *err);

/* irid_render_run_region that can stop part way and go on later.  When
 * resume is 0, accum is cleared first; when 1, accum holds on entry the sums
 * of a partial render of the same job and region (irid_piece_read of a
 * partial): each pixel's count says how many of its samples sample0.. are
 * done, which must be a whole number in 0..sample1-sample0 and the same over
 * each render tile (the tile edge of the partial), and the render adds the
 * remaining samples onto those sums (bit-exactly what one render gives: the
 * kernel adds a pixel's samples in order onto the accumulator it reads
 * back).  On a cancel (*job->cancel) it fails with "render cancelled" and
 * accum holds the samples finished so far: every finished tile, and the
 * samples of the tiles in progress up to their last finished launch; the
 * count channel says how many per pixel (a partial render). */
int irid_render_run_region_resume(irid_cl *cls, int ncl, const irid_render_job *job,
                                  const irid_render_region *r, float *accum, int resume,
                                  irid_render_stats *st, int *tiles_per_device, irid_err *err);

/* The mean XYZ of npix accumulated pixels (sums / count, 0 where the count
 * is 0), computed exactly as irid_render_run computes its output. */
void irid_render_accum_mean(const float *accum, size_t npix, float *xyz);

#endif
