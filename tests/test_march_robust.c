/* irid: test_march_robust -- the hypertexture marcher (kernels/render.cl,
 * march()) on the hard cases of softness, against analytic offset surfaces.
 * Shape-modulated objects without a chain (H = D = 1 - (d/s)^2, threshold
 * T), so the surface is the offset of the patches at s sqrt(1 - T):
 *
 *  - softness from 1e-4 to 50% of the object's size, around a closed bicubic
 *    sphere (radius 1 to about 1e-3) and a flat plate: a grid of camera-like
 *    rays hits exactly where a ray meets the offset sphere (the silhouette,
 *    except rays within half a "pixel" of its edge), at the offset's t within
 *    max(2 tol, 2e-3 of the radius's representation), with no ray running out
 *    of steps;
 *  - the hit is on the outside (H <= T there: |z| >= offset on the plate,
 *    within float rounding);
 *  - no acne: from every hit, a ray leaving by the renderer's offset (1e-5
 *    of the scene diagonal along the normal) in any direction on the normal's
 *    side misses the convex sphere and the plate, and a ray going into the
 *    surface (a ray through the film) leaves it: it misses the plate, and
 *    meets the sphere's sheet again only across the sphere.  Only a clear
 *    (dielectric) base sends a ray on into the surface, and only there is
 *    the hit refined to half the ray offset, so the cases run with a black
 *    base (outward rays) and again with a clear one (both);
 *  - the normal follows the patch (S_u x S_v), not the ray: the plate seen
 *    from below has the same normal as from above, so the film's back is
 *    shown from behind, as for an exactly intersected patch;
 *  - small softness at a distance (s = 1e-4, camera 6.5 away, tolerance
 *    1e-7, below a float ulp of t): no stall, no miss.
 * Tolerances are stated at each check. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "render/render.h"
#include "render/specialize.h"

#define T 0.5

/* 1: the objects have a clear (dielectric) base, whose straight-through
 * rays go into the surface; 0: a black base, every ray leaves outward */
static int g_clear;

static void job_init(irid_render_job *job, irid_render_object *ob, irid_stack *st, double soft,
                     int lipschitz)
{
    memset(job, 0, sizeof *job);
    memset(ob, 0, sizeof *ob);
    irid_patches_init(&ob->patches);
    ob->march = 1;
    ob->softness = soft;
    ob->threshold = T;
    ob->lipschitz = lipschitz ? 2.0 / soft * 1.01 : 0.0;
    /* fixed steps with the renderer's reach (the surface's distance from the
     * patches: skipped up to), Lipschitz steps with the whole shell */
    ob->reach = lipschitz ? 0.0 : irid_shell_reach(NULL, T, soft, 0);
    ob->step = soft / 20;
    ob->tol = soft / 1000; /* the scene default */
    ob->base = g_clear ? IRID_RBASE_DIELECTRIC : IRID_RBASE_BLACK;
    ob->base_n = 1.5;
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

static void flat_patch(irid_patch_model *m)
{
    double pts[48];
    for (int i = 0; i < 16; i++) {
        pts[3 * i] = -1.0 + 2.0 * (i / 4) / 3.0;
        pts[3 * i + 1] = -1.0 + 2.0 * (i % 4) / 3.0;
        pts[3 * i + 2] = 0;
    }
    irid_err err;
    irid_patches_add(m, 3, 3, pts, &err);
}

/* distance from the scene diagonal, as host/render/render.c computes eps */
static double scene_eps(const irid_patch_model *m, double soft)
{
    (void)soft;
    return 1e-5 * irid_patches_diagonal(m);
}

typedef struct counts {
    int rays, hits, wrong_hit, wrong_t, exhausted, acne, through, outside_bad;
    double worst_t;
} counts;

/* secondary rays from each hit: nsec directions on the normal's side
 * (first: along the normal; then tilted 60 and 85 degrees), and one into
 * the surface; all must miss (convex object or plane). */
static void secondary(irid_cl *cl, irid_render_job *job, const float *hits, const float *rays, int n,
                      double eps, double through_min, counts *c)
{
    enum { NSEC = 5 };
    float *sr = malloc(sizeof(float) * 6 * NSEC * (size_t)n), *so = malloc(sizeof(float) * 8 * NSEC * (size_t)n);
    int m = 0, nsec = job->objects[0].base == IRID_RBASE_DIELECTRIC ? NSEC : NSEC - 1;
    for (int i = 0; i < n; i++) {
        const float *o = hits + 8 * i, *r = rays + 6 * i;
        if (o[0] < 0)
            continue;
        double dl = sqrt(r[3] * r[3] + r[4] * r[4] + r[5] * r[5]);
        double d[3] = {r[3] / dl, r[4] / dl, r[5] / dl}, nn[3] = {o[1], o[2], o[3]};
        double x[3];
        for (int k = 0; k < 3; k++)
            x[k] = r[k] + o[0] * d[k];
        /* the renderer flips the normal to face the ray */
        if (nn[0] * d[0] + nn[1] * d[1] + nn[2] * d[2] > 0)
            for (int k = 0; k < 3; k++)
                nn[k] = -nn[k];
        /* a tangent */
        double tt[3] = {fabs(nn[0]) < 0.9 ? 1.0 : 0.0, fabs(nn[0]) < 0.9 ? 0.0 : 1.0, 0};
        double dn = tt[0] * nn[0] + tt[1] * nn[1] + tt[2] * nn[2];
        for (int k = 0; k < 3; k++)
            tt[k] -= dn * nn[k];
        double tl = sqrt(tt[0] * tt[0] + tt[1] * tt[1] + tt[2] * tt[2]);
        for (int k = 0; k < 3; k++)
            tt[k] /= tl;
        static const double tilt[NSEC - 1] = {0.0, 60.0, 85.0, -85.0};
        for (int s = 0; s < nsec; s++) {
            float *q = sr + 6 * m++;
            double sgn = s < NSEC - 1 ? 1.0 : -1.0; /* the last goes into the surface */
            double a = (s < NSEC - 1 ? tilt[s] : 30.0) * 3.14159265358979 / 180.0;
            for (int k = 0; k < 3; k++) {
                q[k] = (float)(x[k] + sgn * eps * nn[k]);
                q[3 + k] = (float)(sgn * cos(a) * nn[k] + sin(a) * tt[k]);
            }
        }
    }
    irid_err err;
    if (m > 0 && CHECK(irid_render_probe(cl, job, sr, m, so, &err) == 0, "probe: %s", err.msg)) {
        for (int k = 0; k < m; k++) {
            int into = k % nsec == NSEC - 1;
            if (so[8 * k] >= 0) {
                if (into) {
                    /* through the film: no hit before it has crossed the sheet */
                    if (so[8 * k] < through_min)
                        c->through++;
                } else
                    c->acne++;
            }
            c->exhausted += so[8 * k + 7] != 0.0f;
        }
    }
    free(sr);
    free(so);
}

/* The sphere (radius 1) from 4 radii away, a grid of parallel rays across
 * the offset sphere of radius R = 1 + s sqrt(1 - T). */
static void sphere_case(irid_cl *cl, irid_stack *st, double soft, int lipschitz)
{
    irid_render_job job;
    irid_render_object ob;
    job_init(&job, &ob, st, soft, lipschitz);
    irid_err err;
    if (irid_patches_synthetic("sphere", &ob.patches, &err) != 0) {
        CHECK(0, "sphere model: %s", err.msg);
        return;
    }
    const double R = 1.0 + soft * sqrt(1.0 - T), z0 = 4.0 + R;
    enum { G = 24 };
    const double px = 2.4 * R / G; /* the "pixel" */
    float rays[6 * G * G], out[8 * G * G];
    for (int j = 0; j < G; j++)
        for (int i = 0; i < G; i++) {
            float *r = rays + 6 * (j * G + i);
            r[0] = (float)(-1.2 * R + (i + 0.5) * px);
            r[1] = (float)(-1.2 * R + (j + 0.5) * px);
            r[2] = (float)z0;
            r[3] = 0, r[4] = 0, r[5] = -1;
        }
    counts c = {0};
    if (CHECK(irid_render_probe(cl, &job, rays, G * G, out, &err) == 0, "probe: %s", err.msg)) {
        /* the sphere model is bicubic: radius 1 within about 1e-3 */
        const double shape_err = 1.5e-3;
        for (int k = 0; k < G * G; k++) {
            const float *r = rays + 6 * k, *o = out + 8 * k;
            double rho = sqrt((double)r[0] * r[0] + (double)r[1] * r[1]);
            int want = rho < R;
            int got = o[0] >= 0;
            c.rays++;
            c.hits += got;
            c.exhausted += o[7] != 0.0f;
            if (fabs(rho - R) < 0.5 * px + shape_err)
                continue; /* within half a pixel of the silhouette */
            if (want != got) {
                c.wrong_hit++;
                continue;
            }
            if (got) {
                double tw = z0 - sqrt(R * R - rho * rho);
                /* the depth error grows as the ray grazes: shape error / cos */
                double cosg = sqrt(fmax(1e-6, 1.0 - (rho / R) * (rho / R)));
                double bound = 2.0 * ob.tol + shape_err / cosg + 1e-5;
                double e = fabs(o[0] - tw);
                c.worst_t = fmax(c.worst_t, e / bound);
                if (e > bound)
                    c.wrong_t++;
            }
        }
        /* through the sphere's sheet, the next hit is its inner side across the sphere */
        secondary(cl, &job, out, rays, G * G, scene_eps(&ob.patches, soft), soft * sqrt(1.0 - T), &c);
    }
    printf("sphere (%s base), softness %g, %s: %d/%d hits, %d wrong hit/miss, %d outside the depth bound (worst "
           "%.2f of it), %d out of steps, %d acne, %d through-rays hitting\n",
           g_clear ? "clear" : "black", soft, lipschitz ? "Lipschitz" : "fixed", c.hits, c.rays, c.wrong_hit,
           c.wrong_t, c.worst_t,
           c.exhausted, c.acne, c.through);
    CHECK(c.wrong_hit == 0, "sphere s=%g %s: silhouette of the offset sphere (%d rays off)", soft,
          lipschitz ? "lipschitz" : "fixed", c.wrong_hit);
    CHECK(c.wrong_t == 0, "sphere s=%g %s: hits on the offset sphere (%d off)", soft,
          lipschitz ? "lipschitz" : "fixed", c.wrong_t);
    CHECK(c.exhausted == 0, "sphere s=%g %s: no ray runs out of steps (%d)", soft,
          lipschitz ? "lipschitz" : "fixed", c.exhausted);
    CHECK(c.acne == 0, "sphere s=%g %s: no secondary ray hits the surface it leaves (%d)", soft,
          lipschitz ? "lipschitz" : "fixed", c.acne);
    CHECK(c.through == 0, "sphere s=%g %s, clear base: a ray into the surface leaves it and misses (%d)", soft,
          lipschitz ? "lipschitz" : "fixed", c.through);
    irid_patches_free(&ob.patches);
}

/* The flat plate z = 0 over [-1, 1]^2 from above and below at distance
 * `dist`, rays at 20 degrees off the axis. */
static void plate_case(irid_cl *cl, irid_stack *st, double soft, double dist, int lipschitz)
{
    irid_render_job job;
    irid_render_object ob;
    job_init(&job, &ob, st, soft, lipschitz);
    flat_patch(&ob.patches);
    const double off = soft * sqrt(1.0 - T);
    enum { N = 64 };
    float rays[6 * N], out[8 * N];
    const double sa = sin(20.0 * 3.14159265358979 / 180.0), ca = cos(20.0 * 3.14159265358979 / 180.0);
    for (int i = 0; i < N; i++) {
        int below = i >= N / 2;
        double x = -0.5 + 1.0 * (i % 8) / 7.0, y = -0.5 + 1.0 * ((i / 8) % 4) / 3.0;
        double dz = below ? 1.0 : -1.0;
        float *r = rays + 6 * i;
        /* aimed at (x, y, 0) from `dist` away */
        r[3] = (float)sa, r[4] = 0, r[5] = (float)(dz * ca);
        r[0] = (float)(x - dist * sa), r[1] = (float)y, r[2] = (float)(-dist * dz * ca);
    }
    counts c = {0};
    int wrong_normal = 0;
    double worst_out = 0;
    irid_err err;
    if (CHECK(irid_render_probe(cl, &job, rays, N, out, &err) == 0, "probe: %s", err.msg)) {
        for (int i = 0; i < N; i++) {
            const float *o = out + 8 * i, *r = rays + 6 * i;
            c.rays++;
            c.exhausted += o[7] != 0.0f;
            if (o[0] < 0) {
                c.wrong_hit++;
                continue;
            }
            c.hits++;
            double z = r[2] + o[0] * r[5];
            /* outside: |z| >= off, within the float rounding of the hit point
             * (a few ulps of the ray origin's coordinates) */
            double round = 8.0 * 1.2e-7 * (dist + 1.0);
            double below_by = off - fabs(z);
            worst_out = fmax(worst_out, below_by);
            if (below_by > round)
                c.outside_bad++;
            /* on the offset within 2 tol + rounding */
            if (fabs(fabs(z) - off) > 2.0 * ob.tol + round)
                c.wrong_t++;
            /* the normal is the patch's, +z, from both sides (within 0.5 degree) */
            if (!(o[3] > cos(0.5 * 3.14159265358979 / 180.0)))
                wrong_normal++;
        }
        secondary(cl, &job, out, rays, N, scene_eps(&ob.patches, soft), 1e30, &c);
    }
    printf("plate (%s base), softness %g at distance %g, %s: %d/%d hits, %d off the offset, %d inside (worst %.2e), "
           "%d normals not +z, %d out of steps, %d acne, %d through-rays hitting\n",
           g_clear ? "clear" : "black", soft, dist, lipschitz ? "Lipschitz" : "fixed", c.hits, c.rays, c.wrong_t,
           c.outside_bad,
           worst_out, wrong_normal, c.exhausted, c.acne, c.through);
    CHECK(c.wrong_hit == 0, "plate s=%g d=%g: every ray hits (%d misses)", soft, dist, c.wrong_hit);
    CHECK(c.wrong_t == 0, "plate s=%g d=%g: hits on the offset plane within 2 tol (%d off)", soft, dist,
          c.wrong_t);
    CHECK(c.outside_bad == 0, "plate s=%g d=%g: the hit is on the outside of the surface (%d inside)", soft,
          dist, c.outside_bad);
    CHECK(wrong_normal == 0, "plate s=%g d=%g: the normal is S_u x S_v from both sides (%d not)", soft, dist,
          wrong_normal);
    CHECK(c.exhausted == 0, "plate s=%g d=%g: no ray runs out of steps (%d)", soft, dist, c.exhausted);
    CHECK(c.acne == 0, "plate s=%g d=%g: no secondary ray hits the surface it leaves (%d)", soft, dist, c.acne);
    CHECK(c.through == 0, "plate s=%g d=%g, clear base: a ray into the film leaves it and misses (%d)", soft,
          dist, c.through);
    irid_patches_free(&ob.patches);
}

/* Two marched objects: a plate z = 0 (object 0) and a wall x = 0.3 (object
 * 1, y and z in [-1, 1]), softness 0.05.  Rays graze along the plate inside
 * its shell (at 0.8 softness radii, outside its offset surface) towards the
 * wall: they must hit the wall's offset surface at x = 0.3 - s sqrt(1 - T),
 * on object 1.  (A seeded answer inside a shell is checked by Newton
 * against the pieces of other sheets the host lists near its piece,
 * host/geom/patch_pieces.h irid_pieces_crowded, the wall's here; this case
 * also passes without that check, since the plate's seeds fall back to
 * clipping near the wall, so it guards the hits, not the check's need:
 * tests/test_march_ball.c's nested spheres do.) */
static void two_objects_case(irid_cl *cl, irid_stack *st)
{
    const double soft = 0.05, off = soft * sqrt(1.0 - T);
    irid_render_job job;
    irid_render_object ob[2];
    job_init(&job, &ob[0], st, soft, 0);
    job_init(&job, &ob[1], st, soft, 0);
    job.objects = ob;
    job.nobjects = 2;
    flat_patch(&ob[0].patches);
    double pts[48];
    for (int i = 0; i < 16; i++) {
        pts[3 * i] = 0.3;
        pts[3 * i + 1] = -1.0 + 2.0 * (i / 4) / 3.0;
        pts[3 * i + 2] = -1.0 + 2.0 * (i % 4) / 3.0;
    }
    irid_err err;
    irid_patches_add(&ob[1].patches, 3, 3, pts, &err);
    enum { N = 16 };
    float rays[6 * N], out[8 * N];
    for (int i = 0; i < N; i++) {
        float *r = rays + 6 * i;
        r[0] = -0.8f, r[1] = (float)(-0.6 + 1.2 * i / (N - 1)), r[2] = (float)(0.8 * soft);
        r[3] = 1, r[4] = 0, r[5] = 0;
    }
    int wrong = 0, exhausted = 0;
    double worst = 0;
    if (CHECK(irid_render_probe(cl, &job, rays, N, out, &err) == 0, "probe: %s", err.msg)) {
        for (int i = 0; i < N; i++) {
            const float *o = out + 8 * i;
            double want = 0.3 - off - (-0.8);
            double e = o[0] < 0 ? 1e30 : fabs(o[0] - want);
            worst = fmax(worst, e);
            wrong += !(e <= 2.0 * ob[1].tol + 1e-5) || o[4] != 1.0f;
            exhausted += o[7] != 0.0f;
        }
    }
    printf("two marched objects, rays grazing the plate towards the wall: %d of %d off the wall's offset "
           "surface (worst %.3g), %d out of steps\n",
           wrong, N, worst, exhausted);
    CHECK(wrong == 0, "two objects: rays inside one object's shell hit the other's surface (%d off)", wrong);
    CHECK(exhausted == 0, "two objects: no ray runs out of steps (%d)", exhausted);
    irid_patches_free(&ob[0].patches);
    irid_patches_free(&ob[1].patches);
}

int main(void)
{
    irid_cl cl;
    th_open(&cl);
    irid_err err;
    irid_stack st;
    irid_stack_preset("nacre", &st, &err);
    /* the reach of H = D is the offset s sqrt(1 - T), from above */
    {
        double r = irid_shell_reach(NULL, T, 0.2, 0), want = 0.2 * sqrt(1.0 - T);
        CHECK(r >= want && r <= want * (1 + 1e-6), "reach of H = D: %.9g, the offset %.9g", r, want);
    }
    /* softness from 1e-4 to 50% of the object's size (the sphere's diameter is 2) */
    static const double softs[] = {1e-4, 1e-2, 0.2, 1.0};
    for (g_clear = 0; g_clear < 2; g_clear++) {
        for (int i = 0; i < 4; i++)
            for (int lip = 0; lip < 2; lip++)
                sphere_case(&cl, &st, softs[i], lip);
        for (int lip = 0; lip < 2; lip++) {
            plate_case(&cl, &st, 1.0, 3.0, lip);  /* large softness: half the plate */
            plate_case(&cl, &st, 1e-4, 6.5, lip); /* small softness far away: tol below an ulp of t */
            plate_case(&cl, &st, 0.05, 2.0, lip);
        }
    }
    g_clear = 0;
    two_objects_case(&cl, &st);
    irid_stack_free(&st);
    irid_cl_close(&cl);
    return th_finish("test_march_robust");
}
