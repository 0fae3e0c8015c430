/* irid: test_march_ball -- rays that leave a marched surface (kernels/render.cl
 * march: the ball jump of march_ball, the stale-seed restart of hyper), as
 * render_tile traces them: from a hit, offset by eps along the normal,
 * seeded by the hit's closest piece (render_leave, irid_render_leave).
 * Objects without a chain (H = D = 1 - (d/s)^2, threshold T), so the surface
 * is the offset of the patches at reach = s sqrt(1 - T):
 *
 *  - a concave trough z = k y^2 (a degree 1 x 2 patch), k = 2 and k = 5
 *    (curvature radius 1/(2k) at the bottom: 0.25 and 0.1, against a ball
 *    height of 0.9 s = 0.18): leaving rays in every direction of the
 *    normal's side, many meeting the opposite wall.  The reference is a
 *    host double sphere tracing of the offset surface with
 *    irid_ref_distance (host/geom/bezier_ref.c, which shares no code with
 *    the kernels): a ray the reference sees hit (and not at a grazing angle,
 *    |n . d| >= 0.05) must hit within 2 tol + 1e-4 / |n . d| of its t; a ray
 *    the reference sees miss, with every point beyond t = 0.05 at least
 *    1e-3 s outside the surface, must miss; the shadow ray agrees with the
 *    hit;
 *  - two parallel plates of one object, z = 0 and z = g (g = 1.75 s): rays
 *    from the lower one's surface upwards meet the upper one's offset at
 *    t = (g - 2 reach - eps) / cos, within (2 tol + 1e-5) / cos.  A ball
 *    seeded on the lower plate alone would reach past it (its height 0.9 s
 *    is within reach of the upper plate): the check against the other
 *    pieces must shorten it;
 *  - the convex sphere: every leaving ray misses, and most rays that leave
 *    at more than 6 degrees from the tangent plane do it by one ball (the
 *    lever is exercised, not only harmless). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "geom/bezier_ref.h"
#include "harness.h"
#include "render/render.h"
#include "render/specialize.h"

#define T 0.9
#define PI 3.14159265358979323846

static void job_init(irid_render_job *job, irid_render_object *ob, irid_stack *st, double soft)
{
    memset(job, 0, sizeof *job);
    memset(ob, 0, sizeof *ob);
    irid_patches_init(&ob->patches);
    ob->march = 1;
    ob->softness = soft;
    ob->threshold = T;
    ob->reach = irid_shell_reach(NULL, T, soft, 0);
    ob->step = soft / 20;
    ob->tol = soft / 1000; /* the scene default */
    ob->split_extent = 0;  /* automatic, as irid render splits */
    job->objects = ob;
    job->nobjects = 1;
    job->stacks[0] = st;
    job->nstacks = 1;
    job->from[2] = 5;
    job->up[1] = 1;
    job->fov_deg = 30;
    job->width = job->height = 4;
    job->spp = 1;
    job->wavelengths = 16;
    job->max_depth = 1;
    job->march_max_steps = 1024;
    job->normal_method = 2;
    job->march_hint = 1;
}

/* a deterministic uniform in [0, 1) */
static double rnd(unsigned *s)
{
    *s = *s * 1664525u + 1013904223u;
    return (*s >> 8) * (1.0 / 16777216.0);
}

/* a leaving direction in the hit's frame: cosine c to the normal in
 * [0.02, 1], uniform in azimuth */
static void leave_dir(unsigned *s, float *r)
{
    double c = 0.02 + 0.98 * rnd(s), ph = 2.0 * PI * rnd(s), sn = sqrt(1.0 - c * c);
    r[0] = (float)(sn * cos(ph));
    r[1] = (float)(sn * sin(ph));
    r[2] = (float)c;
}

/* The reference: sphere tracing of o + t d in double against the offset
 * surface dist = reach of m, from tmin.  Returns the first t where the
 * distance is within 1e-9 of reach (-1: none before tmax; -2: no answer in
 * 4000 steps, a grazing ray); *margin the least dist - reach seen beyond
 * t = 0.05, *cosn |n . d| at the hit (n = (p - S) / dist). */
static double ref_trace(const irid_patch_model *m, const double o[3], const double d[3], double tmin,
                        double tmax, double reach, double *margin, double *cosn)
{
    double t = tmin;
    *margin = 1e30;
    *cosn = 0;
    for (int k = 0; k < 4000; k++) {
        double p[3] = {o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]};
        irid_ref_dist r;
        irid_ref_distance(m, p, &r);
        double e = r.dist - reach;
        if (t > 0.05 && e < *margin)
            *margin = e;
        if (e < 1e-9) {
            double g = 0;
            for (int i = 0; i < 3; i++)
                g += (p[i] - r.point[i]) * d[i];
            *cosn = r.dist > 0 ? fabs(g) / r.dist : 0;
            return t;
        }
        t += e;
        if (t > tmax)
            return -1;
    }
    return -2;
}

/* Leaving rays checked against the reference (ref_trace) on the object's
 * own patches: rays (9 floats each, as irid_render_leave takes them). */
static void leave_case(irid_cl *cl, irid_render_job *job, irid_render_object *ob, const float *rays, int n,
                       const char *name)
{
    const double reach = ob->reach, soft = ob->softness, eps = 1e-5 * irid_patches_diagonal(&ob->patches);
    float *out = malloc(sizeof(float) * 16 * (size_t)n);
    int hits = 0, ref_hits = 0, ref_misses = 0, wrong = 0, wrong_occ = 0, balls = 0, reseeds = 0, skipped = 0;
    double worst = 0;
    irid_err err;
    if (out && CHECK(irid_render_leave(cl, job, rays, n, out, &err) == 0, "%s: leave: %s", name, err.msg)) {
        for (int i = 0; i < n; i++) {
            const float *o = out + 16 * i;
            if (o[0] < 0)
                continue;
            hits++;
            balls += o[6] > 0;
            reseeds += (int)o[7];
            /* the leaving ray as render_leave made it: from x + eps n (n the
             * side the ray came from) along its direction */
            double x[3] = {o[1], o[2], o[3]}, d[3] = {o[8], o[9], o[10]}, nn[3] = {o[11], o[12], o[13]};
            double o2[3] = {x[0] + eps * nn[0], x[1] + eps * nn[1], x[2] + eps * nn[2]}, margin, cosn;
            double tr = ref_trace(&ob->patches, o2, d, eps, 20.0, reach, &margin, &cosn);
            int bad = 0;
            if (tr >= 0 && cosn >= 0.05) {
                ref_hits++;
                double e = o[4] < 0 ? 1e30 : fabs(o[4] - tr), lim = 2.0 * ob->tol + 1e-4 / cosn;
                worst = fmax(worst, e / lim);
                bad = !(e <= lim);
            } else if (tr == -1 && margin > 1e-3 * soft) {
                ref_misses++;
                bad = o[4] >= 0;
            } else {
                skipped++;
                continue;
            }
            wrong += bad;
            wrong_occ += (o[5] == 1.0f) != (o[4] >= 0);
            if (bad && wrong <= 5)
                printf("  %s ray %d: kernel t %.6g, reference %.6g (|n.d| %.3g), balls %g\n", name, i, o[4], tr,
                       cosn, o[6]);
        }
    }
    printf("%s: %d of %d first rays hit; leaving rays: %d hits and %d misses by the reference (%d grazing "
           "skipped), %d wrong (worst %.3g of the tolerance), %d shadow rays disagree, %d left by a ball, %d "
           "stale seeds restarted\n",
           name, hits, n, ref_hits, ref_misses, skipped, wrong, worst, wrong_occ, balls, reseeds);
    CHECK(hits > n * 9 / 10, "%s: the first rays hit (%d of %d)", name, hits, n);
    CHECK(ref_hits > n / 10, "%s: leaving rays that hit are tested (%d)", name, ref_hits);
    CHECK(wrong == 0, "%s: leaving rays agree with the reference (%d wrong)", name, wrong);
    CHECK(wrong_occ == 0, "%s: shadow rays agree with the hits (%d)", name, wrong_occ);
    free(out);
}

/* The trough z = k y^2 over [-1, 1]^2: linear in u (x), quadratic in v (y),
 * the middle row at -k so that the parabola passes through 0. */
static int trough_patch(double k, irid_patch_model *m)
{
    double pts[18];
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 3; j++) {
            double *q = pts + 3 * (i * 3 + j);
            q[0] = i == 0 ? -1.0 : 1.0;
            q[1] = -1.0 + j;
            q[2] = j == 1 ? -k : k;
        }
    irid_err err;
    return CHECK(irid_patches_add(m, 1, 2, pts, &err) == 0, "trough: %s", err.msg);
}

/* n rays from above the trough at points of its inside, each with a leaving
 * direction (leave_dir); 9 floats each, allocated */
static float *trough_rays(double k, unsigned seed, int n)
{
    float *rays = malloc(sizeof(float) * 9 * (size_t)n);
    for (int i = 0; rays && i < n; i++) {
        float *r = rays + 9 * i;
        double x = -0.7 + 1.4 * rnd(&seed), y = -0.7 + 1.4 * rnd(&seed);
        r[0] = 0, r[1] = 0, r[2] = (float)(k + 1);
        r[3] = (float)x, r[4] = (float)y, r[5] = (float)(k * y * y - (k + 1));
        leave_dir(&seed, r + 6);
    }
    return rays;
}

static void trough_case(irid_cl *cl, irid_stack *st, double k, double soft)
{
    irid_render_job job;
    irid_render_object ob;
    job_init(&job, &ob, st, soft);
    if (!trough_patch(k, &ob.patches))
        return;
    enum { N = 600 };
    float *rays = trough_rays(k, 12345u + (unsigned)(k * 100), N);
    char name[64];
    snprintf(name, sizeof name, "trough k=%g s=%g", k, soft);
    leave_case(cl, &job, &ob, rays, N, name);
    free(rays);
    irid_patches_free(&ob.patches);
}

/* The same leaving rays from an exactly intersected trough (render.cl
 * leave_skip: a ray need not test the piece it leaves when no chord of the
 * piece is parallel to it), against the host double intersection
 * irid_ref_intersect from the same origin: the same hit or miss, t within
 * 2 eps (1 + t) / cos (eps the ray offset, 1e-5 of the diagonal; the
 * kernel's acceptance distance and rounding over the cosine of the
 * incidence; incidences within 1 degree of grazing left out); rays that
 * meet their own piece again (the trough is split into pieces, and a
 * shallow ray meets the wall of its own piece) keep their hit.  Some rays must have skipped their piece, some not. */
static void exact_trough_case(irid_cl *cl, irid_stack *st, double k)
{
    irid_render_job job;
    irid_render_object ob;
    job_init(&job, &ob, st, 0.01);
    ob.march = 0;
    if (!trough_patch(k, &ob.patches))
        return;
    const double eps = 1e-5 * irid_patches_diagonal(&ob.patches);
    enum { N = 1000 };
    float *rays = trough_rays(k, 31337u, N), *out = malloc(sizeof(float) * 16 * N);
    irid_err err;
    int hits = 0, wrong = 0, ref_hits = 0, skipped = 0, wrong_occ = 0, left_out = 0;
    double worst = 0;
    if (CHECK(irid_render_leave(cl, &job, rays, N, out, &err) == 0, "leave: %s", err.msg)) {
        for (int i = 0; i < N; i++) {
            const float *o = out + 16 * i;
            if (o[0] < 0)
                continue;
            hits++;
            double d[3] = {o[8], o[9], o[10]}, o2[3];
            for (int a = 0; a < 3; a++)
                o2[a] = o[1 + a] + eps * o[11 + a];
            irid_ref_hit rh;
            irid_ref_intersect(&ob.patches, o2, d, eps, &rh);
            /* a reference hit within 1e-3 of the start or of the rim is
             * ill-posed in float: left out */
            if ((rh.t >= 0 && rh.t < 1e-3) || (rh.t >= 0 && (rh.v < 1e-3 || rh.v > 1 - 1e-3 || rh.u < 1e-3 ||
                                                             rh.u > 1 - 1e-3))) {
                skipped++;
                continue;
            }
            /* the kernel accepts a hit within a small distance of the
             * surface (bezier_intersect.h IRID_BZ_RAY_EPS, and the float
             * rounding of the ray's frame), so its t moves by that over the
             * cosine of the incidence: twice the ray offset (1e-5 of the
             * diagonal) is allowed */
            double cosn = 1.0;
            if (rh.t >= 0) {
                double sp[3], su[3], sv[3], nn[3];
                irid_ref_eval(&ob.patches, rh.patch, rh.u, rh.v, sp, su, sv);
                nn[0] = su[1] * sv[2] - su[2] * sv[1];
                nn[1] = su[2] * sv[0] - su[0] * sv[2];
                nn[2] = su[0] * sv[1] - su[1] * sv[0];
                double ln = sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
                cosn = ln > 0 ? fabs(nn[0] * d[0] + nn[1] * d[1] + nn[2] * d[2]) / ln : 0.0;
                if (cosn < 0.02) {
                    skipped++;
                    continue;
                }
            }
            ref_hits += rh.t >= 0;
            left_out += o[14] == 1.0f;
            double e = (rh.t >= 0) != (o[4] >= 0) ? 1e30 : rh.t >= 0 ? fabs(o[4] - rh.t) : 0.0,
                   lim = 2.0 * eps * (1.0 + (rh.t > 0 ? rh.t : 0.0)) / cosn;
            worst = fmax(worst, e / lim);
            wrong += !(e <= lim);
            wrong_occ += (o[5] == 1.0f) != (o[4] >= 0);
            if (!(e <= lim) && wrong <= 5)
                printf("  exact trough k=%g ray %d: kernel t %.6g, reference %.6g\n", k, i, o[4], rh.t);
        }
    }
    printf("exact trough k=%g: %d of %d first rays hit; leaving rays: %d hits by the reference (%d ill-posed or "
           "grazing left out), %d wrong (worst %.3g of the tolerance), %d shadow rays disagree, %d left their "
           "piece out\n",
           k, hits, N, ref_hits, skipped, wrong, worst, wrong_occ, left_out);
    CHECK(hits > N * 9 / 10, "exact trough k=%g: the first rays hit (%d of %d)", k, hits, N);
    CHECK(ref_hits > N / 10, "exact trough k=%g: leaving rays that hit are tested (%d)", k, ref_hits);
    CHECK(wrong == 0, "exact trough k=%g: leaving rays agree with the reference intersection (%d wrong)", k, wrong);
    CHECK(wrong_occ == 0, "exact trough k=%g: shadow rays agree with the hits (%d)", k, wrong_occ);
    CHECK(left_out > N / 10 && left_out < hits - N / 10,
          "exact trough k=%g: some leaving rays leave their piece out, some do not (%d of %d)", k, left_out, hits);
    free(rays);
    free(out);
    irid_patches_free(&ob.patches);
}

/* Two nested spheres of one object (radius 1 and 1 + g, g = s): from
 * between them, rays hit the inner one's outer offset surface and leave
 * it outwards, to meet the outer sheet's inner offset, at 1 + g - reach.
 * The ball from the inner sheet (height 0.9 s) reaches into the outer
 * sheet's shell: seeded on the inner sheet alone it would jump over that
 * shell (0.13 thick) along the normal; the check against the other pieces
 * must stop it. */
static void nested_case(irid_cl *cl, irid_stack *st, double soft)
{
    irid_render_job job;
    irid_render_object ob;
    job_init(&job, &ob, st, soft);
    irid_err err;
    irid_patch_model sph;
    irid_patches_init(&sph);
    if (!CHECK(irid_patches_synthetic("sphere", &sph, &err) == 0, "sphere: %s", err.msg))
        return;
    const double g = soft;
    for (int s2 = 0; s2 < 2; s2++)
        for (int p = 0; p < sph.count; p++) {
            int n = (sph.deg[2 * p] + 1) * (sph.deg[2 * p + 1] + 1);
            double *q = malloc(sizeof(double) * 3 * (size_t)n);
            for (int i = 0; i < 3 * n; i++)
                q[i] = sph.pts[3 * (size_t)sph.first[p] + (size_t)i] * (s2 ? 1.0 + g : 1.0);
            CHECK(irid_patches_add(&ob.patches, sph.deg[2 * p], sph.deg[2 * p + 1], q, &err) == 0, "nested: %s",
                  err.msg);
            free(q);
        }
    irid_patches_free(&sph);
    enum { N = 500 };
    float *rays = malloc(sizeof(float) * 9 * N);
    unsigned seed = 99u;
    const double mid = 1.0 + 0.5 * g;
    for (int i = 0; i < N; i++) {
        float *r = rays + 9 * i;
        double z = 1.0 - 2.0 * rnd(&seed), ph = 2.0 * PI * rnd(&seed), sn = sqrt(1.0 - z * z);
        double u[3] = {sn * cos(ph), sn * sin(ph), z};
        for (int a = 0; a < 3; a++) {
            r[a] = (float)(mid * u[a]);
            r[3 + a] = (float)-u[a];
        }
        leave_dir(&seed, r + 6);
    }
    char name[64];
    snprintf(name, sizeof name, "nested spheres g=%g s=%g", g, soft);
    leave_case(cl, &job, &ob, rays, N, name);
    free(rays);
    irid_patches_free(&ob.patches);
}

static void plates_case(irid_cl *cl, irid_stack *st, double soft)
{
    irid_render_job job;
    irid_render_object ob;
    job_init(&job, &ob, st, soft);
    const double g = 1.75 * soft;
    irid_err err;
    for (int p = 0; p < 2; p++) {
        double pts[12];
        for (int i = 0; i < 4; i++) {
            pts[3 * i] = (i & 1) ? 1.0 : -1.0;
            pts[3 * i + 1] = (i & 2) ? 1.0 : -1.0;
            pts[3 * i + 2] = p ? g : 0.0;
        }
        if (!CHECK(irid_patches_add(&ob.patches, 1, 1, pts, &err) == 0, "plates: %s", err.msg))
            return;
    }
    const double reach = ob.reach, eps = 1e-5 * irid_patches_diagonal(&ob.patches);
    enum { N = 400 };
    float rays[9 * N], out[16 * N];
    unsigned seed = 777u;
    for (int i = 0; i < N; i++) {
        float *r = rays + 9 * i;
        r[0] = (float)(-0.3 + 0.6 * rnd(&seed)), r[1] = (float)(-0.3 + 0.6 * rnd(&seed)), r[2] = (float)(0.5 * g);
        r[3] = 0, r[4] = 0, r[5] = -1;
        double c = 0.3 + 0.7 * rnd(&seed), ph = 2.0 * PI * rnd(&seed), sn = sqrt(1.0 - c * c);
        r[6] = (float)(sn * cos(ph)), r[7] = (float)(sn * sin(ph)), r[8] = (float)c;
    }
    int wrong = 0, balls = 0;
    double worst = 0;
    if (CHECK(irid_render_leave(cl, &job, rays, N, out, &err) == 0, "leave: %s", err.msg)) {
        for (int i = 0; i < N; i++) {
            const float *o = out + 16 * i, *r = rays + 9 * i;
            double c = r[8] / sqrt((double)r[6] * r[6] + (double)r[7] * r[7] + (double)r[8] * r[8]);
            double want = (g - reach - (o[3] + eps)) / c, lim = (2.0 * ob.tol + 1e-5) / c;
            double e = o[0] < 0 || o[4] < 0 ? 1e30 : fabs(o[4] - want);
            worst = fmax(worst, e / lim);
            wrong += !(e <= lim) || o[5] != 1.0f;
            balls += o[6] > 0;
        }
    }
    printf("plates g=%g s=%g: %d of %d leaving rays off the upper plate's offset (worst %.3g of the tolerance), "
           "%d left by a ball\n",
           g, soft, wrong, N, worst, balls);
    CHECK(wrong == 0, "plates s=%g: rays leaving the lower plate meet the upper one (%d wrong)", soft, wrong);
    irid_patches_free(&ob.patches);
}

static void sphere_case(irid_cl *cl, irid_stack *st, double soft)
{
    irid_render_job job;
    irid_render_object ob;
    job_init(&job, &ob, st, soft);
    irid_err err;
    if (!CHECK(irid_patches_synthetic("sphere", &ob.patches, &err) == 0, "sphere: %s", err.msg))
        return;
    enum { N = 600 };
    float rays[9 * N], out[16 * N];
    unsigned seed = 4242u;
    int steep = 0;
    for (int i = 0; i < N; i++) {
        float *r = rays + 9 * i;
        /* from 4 away towards a point near the centre */
        double z = 1.0 - 2.0 * rnd(&seed), ph = 2.0 * PI * rnd(&seed), sn = sqrt(1.0 - z * z);
        double from[3] = {4 * sn * cos(ph), 4 * sn * sin(ph), 4 * z};
        for (int a = 0; a < 3; a++) {
            r[a] = (float)from[a];
            r[3 + a] = (float)(0.3 * (rnd(&seed) - 0.5) - from[a]);
        }
        leave_dir(&seed, r + 6);
        steep += r[8] > 0.1f;
    }
    int hits = 0, wrong = 0, balls = 0, steep_balls = 0;
    if (CHECK(irid_render_leave(cl, &job, rays, N, out, &err) == 0, "leave: %s", err.msg)) {
        for (int i = 0; i < N; i++) {
            const float *o = out + 16 * i;
            hits += o[0] >= 0;
            wrong += o[0] >= 0 && (o[4] >= 0 || o[5] != 0.0f);
            balls += o[6] > 0;
            steep_balls += o[6] > 0 && rays[9 * i + 8] > 0.1f;
        }
    }
    printf("sphere s=%g: %d of %d first rays hit, %d leaving rays wrongly hit it again, %d left by a ball "
           "(%d of the %d leaving more than 6 degrees above the tangent plane)\n",
           soft, hits, N, wrong, balls, steep_balls, steep);
    CHECK(hits == N, "sphere s=%g: every first ray hits (%d of %d)", soft, hits, N);
    CHECK(wrong == 0, "sphere s=%g: no leaving ray hits the convex sphere again (%d)", soft, wrong);
    CHECK(steep_balls >= steep * 8 / 10, "sphere s=%g: rays leaving steeply do so by one ball (%d of %d)", soft,
          steep_balls, steep);
    irid_patches_free(&ob.patches);
}

/* The march's bound outside the shells from the ray's own pieces' intervals
 * (render.cl march_lb_pieces) against the BVH search it replaces
 * (-DIRID_RENDER_MARCH_PIECES=0): on the long narrow strips of
 * scenes/patches/beetle_elytra_long.bpt, whose boxes overlap widely (the
 * case it was built for), first rays from above and rays leaving their
 * hits must find the same surfaces: both miss, or both hit within 2
 * tolerances in t (each refines its bracket to one); a first ray meeting
 * the surface at a grazing angle (|n . d| < 0.05) is left out. */
static void pieces_case(irid_cl *cl, irid_stack *st)
{
    const char *src = getenv("IRID_SOURCE_DIR");
    char path[1024];
    snprintf(path, sizeof path, "%s/scenes/patches/beetle_elytra_long.bpt", src ? src : ".");
    irid_render_job job;
    irid_render_object ob;
    job_init(&job, &ob, st, 0.04);
    irid_err err;
    if (!CHECK(irid_patches_load(path, &ob.patches, &err) == 0, "pieces: %s", err.msg))
        return;
    enum { N = 1500 };
    static float rays[9 * N], out[2][16 * N], probe[2][8 * N];
    unsigned seed = 9090u;
    for (int i = 0; i < N; i++) {
        float *r = rays + 9 * i;
        /* towards a point of the elytra's box: half from above, a quarter from
         * the side low over the strips (crossing many pieces' boxes before
         * the surface), a quarter from below (inside the body) */
        double at[3] = {-0.7 + 1.4 * rnd(&seed), -1.7 + 2.3 * rnd(&seed), 0.1 + 0.3 * rnd(&seed)};
        double from[3] = {2.0 * (rnd(&seed) - 0.5), 2.0 * (rnd(&seed) - 0.5) - 0.5, 2.5};
        if (i % 4 == 1) {
            double ph = 2.0 * PI * rnd(&seed);
            from[0] = 3.0 * cos(ph);
            from[1] = 3.0 * sin(ph) - 0.5;
            from[2] = 0.3 + 0.6 * rnd(&seed);
        } else if (i % 4 == 3) {
            from[0] = 0.4 * (rnd(&seed) - 0.5);
            from[1] = -0.5 + 1.6 * (rnd(&seed) - 0.5);
            from[2] = -0.2;
        }
        for (int a = 0; a < 3; a++) {
            r[a] = (float)from[a];
            r[3 + a] = (float)(at[a] - from[a]);
        }
        leave_dir(&seed, r + 6);
    }
    float pr[6 * N];
    for (int i = 0; i < N; i++)
        for (int a = 0; a < 6; a++)
            pr[6 * i + a] = rays[9 * i + a];
    int ok = 1;
    for (int v = 0; v < 2 && ok; v++) {
        job.kernel_defines = v ? "-DIRID_RENDER_MARCH_PIECES=0" : NULL;
        ok = CHECK(irid_render_probe(cl, &job, pr, N, probe[v], &err) == 0, "pieces probe (%s): %s",
                   v ? "BVH bound" : "pieces' bound", err.msg) &&
             CHECK(irid_render_leave(cl, &job, rays, N, out[v], &err) == 0, "pieces leave (%s): %s",
                   v ? "BVH bound" : "pieces' bound", err.msg);
    }
    job.kernel_defines = NULL;
    if (ok) {
        const double lim = 2.0 * ob.tol;
        int hits = 0, leave_hits = 0, leaving = 0, grazing = 0, wrong = 0, wrong_leave = 0;
        double worst = 0;
        for (int i = 0; i < N; i++) {
            const float *a = probe[0] + 8 * i, *b = probe[1] + 8 * i, *r = pr + 6 * i;
            double dl = sqrt((double)r[3] * r[3] + (double)r[4] * r[4] + (double)r[5] * r[5]);
            const float *hn = a[0] >= 0 ? a + 1 : b + 1;
            double cosn = fabs(hn[0] * r[3] + hn[1] * r[4] + hn[2] * r[5]) / dl;
            if ((a[0] >= 0 || b[0] >= 0) && cosn < 0.05) {
                grazing++;
                continue;
            }
            hits += a[0] >= 0;
            if ((a[0] >= 0) != (b[0] >= 0) || (a[0] >= 0 && !(fabs(a[0] - b[0]) <= lim * dl))) {
                wrong++;
                if (wrong <= 3)
                    printf("  pieces ray %d: first hit t %.7g against %.7g with the BVH bound\n", i, a[0], b[0]);
                continue;
            }
            if (a[0] >= 0)
                worst = fmax(worst, fabs(a[0] - b[0]) / (lim * dl));
            const float *la = out[0] + 16 * i, *lb = out[1] + 16 * i;
            if (la[0] < 0 || lb[0] < 0)
                continue;
            leaving++;
            leave_hits += la[4] >= 0;
            if ((la[4] >= 0) != (lb[4] >= 0) || (la[4] >= 0 && !(fabs(la[4] - lb[4]) <= lim))) {
                wrong_leave++;
                if (wrong_leave <= 3)
                    printf("  pieces ray %d: leaving hit t %.7g against %.7g with the BVH bound\n", i, la[4], lb[4]);
            }
        }
        printf("pieces' bound on the long strips: %d of %d first rays hit (%d grazing left out), %d leaving rays "
               "compared, %d of them hit again; %d first and %d leaving rays differ from the BVH bound's (worst "
               "%.3g of 2 tolerances)\n",
               hits, N, grazing, leaving, leave_hits, wrong, wrong_leave, worst);
        CHECK(hits > N / 3 && leaving > N / 3, "pieces: the rays meet the strips (%d first hits, %d leaving rays)",
              hits, leaving);
        CHECK(wrong == 0 && wrong_leave == 0,
              "pieces: the march's hits with the pieces' bound are those with the BVH bound (%d first, %d leaving "
              "differ)",
              wrong, wrong_leave);
    }
    irid_patches_free(&ob.patches);
}

int main(void)
{
    irid_cl cl;
    th_open(&cl);
    irid_err err;
    irid_stack st;
    irid_stack_preset("nacre", &st, &err);
    trough_case(&cl, &st, 2.0, 0.2);
    trough_case(&cl, &st, 5.0, 0.2);
    trough_case(&cl, &st, 2.0, 0.02);
    plates_case(&cl, &st, 0.2);
    nested_case(&cl, &st, 0.2);
    exact_trough_case(&cl, &st, 2.0);
    exact_trough_case(&cl, &st, 5.0);
    sphere_case(&cl, &st, 0.2);
    sphere_case(&cl, &st, 0.01);
    pieces_case(&cl, &st);
    irid_stack_free(&st);
    irid_cl_close(&cl);
    return th_finish("test_march_ball");
}
