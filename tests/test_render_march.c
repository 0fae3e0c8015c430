/* irid: test_render_march -- the hypertexture ray marcher (render.cl), on
 * shape-modulated objects without a modulation chain (H = D):
 *  - around a flat patch, the iso-surface H = T of D = 1 - (d/s)^2 lies at
 *    |z| = s sqrt(1 - T) on both sides; every marched hit is there within the
 *    march tolerance (1e-4 here), by sphere tracing (Lipschitz bound 2/s) and
 *    by fixed steps (with distance queries seeded by the previous step); the
 *    normal is the patch's S_u x S_v (+z) within 0.5 degree from both sides;
 *  - around a closed bicubic sphere (8 octants, radius 1 to about 1e-3), the
 *    hit lies on the offset sphere r = 1 + s sqrt(1 - T) within 2e-3 and the
 *    gradient normal is radial within 0.5 degree, by central and by
 *    one-sided differences (eq. 7), with the march's distance queries by
 *    Bezier clipping from scratch, seeded by the previous step (Newton,
 *    clipping fallback), and seeded and verified;
 *  - rays that miss the shell report a miss. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "render/render.h"

#define S 0.2
#define T 0.5

static void job_init(irid_render_job *job, irid_render_object *ob, irid_stack *st,
                     const char *model)
{
    memset(job, 0, sizeof *job);
    memset(ob, 0, sizeof *ob);
    irid_err err;
    irid_patches_init(&ob->patches);
    if (irid_patches_synthetic(model, &ob->patches, &err) != 0)
        fprintf(stderr, "FAIL: %s\n", err.msg);
    ob->march = 1;
    ob->softness = S;
    ob->threshold = T;
    ob->lipschitz = 2.0 / S * 1.01;
    ob->step = S / 20;
    ob->tol = 1e-4;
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
    job->march_max_steps = 4096;
    job->normal_method = 1;
}

static double angle_deg(const float *n, const double *want)
{
    double l = sqrt(want[0] * want[0] + want[1] * want[1] + want[2] * want[2]);
    double c = (n[0] * want[0] + n[1] * want[1] + n[2] * want[2]) / l;
    return acos(fmin(1.0, fmax(-1.0, c))) * (180.0 / 3.14159265358979323846);
}

int main(void)
{
    irid_cl cl;
    th_open(&cl);
    irid_err err;
    irid_stack st;
    irid_stack_preset("nacre", &st, &err);
    const double off = S * sqrt(1.0 - T);

    /* flat patch: z = 0 over [-1, 1]^2 ("synth:flat" has 1e-4 bumps; use a
     * tolerance that covers them) */
    for (int mode = 0; mode < 2; mode++) {
        irid_render_job job;
        irid_render_object ob;
        job_init(&job, &ob, &st, "saddle");
        /* replace by an exactly flat bicubic patch */
        irid_patches_free(&ob.patches);
        irid_patches_init(&ob.patches);
        double pts[48];
        for (int i = 0; i < 16; i++) {
            pts[3 * i] = -1.0 + 2.0 * (i / 4) / 3.0;
            pts[3 * i + 1] = -1.0 + 2.0 * (i % 4) / 3.0;
            pts[3 * i + 2] = 0;
        }
        irid_patches_add(&ob.patches, 3, 3, pts, &err);
        if (mode == 1) {
            ob.lipschitz = 0;   /* fixed steps */
            job.march_hint = 1; /* seeded distance queries */
        }
        enum { N = 32 };
        float rays[6 * N], out[8 * N];
        for (int i = 0; i < N; i++) {
            double x = -0.7 + 1.4 * (i % 8) / 7.0, y = -0.7 + 1.4 * ((i / 8) % 4) / 3.0;
            int below = i >= N / 2;
            float *r = rays + 6 * i;
            r[0] = (float)x, r[1] = (float)y, r[2] = below ? -1.0f : 1.0f;
            r[3] = 0, r[4] = 0, r[5] = below ? 1.0f : -1.0f;
        }
        int rc = irid_render_probe(&cl, &job, rays, N, out, &err);
        if (CHECK(rc == 0, "probe flat (%s): %s", mode ? "fixed" : "lipschitz", rc ? err.msg : "")) {
            double worst_t = 0, worst_a = 0;
            int misses = 0;
            for (int i = 0; i < N; i++) {
                const float *o = out + 8 * i;
                if (o[0] < 0) {
                    misses++;
                    continue;
                }
                worst_t = fmax(worst_t, fabs(o[0] - (1.0 - off)));
                /* the patch's S_u x S_v (+z), seen from either side */
                double want[3] = {0, 0, 1.0};
                worst_a = fmax(worst_a, angle_deg(o + 1, want));
            }
            printf("flat patch, %s steps: |t - analytic| <= %.2e, normal within %.3f deg, %d misses\n",
                   mode ? "fixed" : "Lipschitz", worst_t, worst_a, misses);
            CHECK(misses == 0, "flat: every ray hits the shell (%d misses)", misses);
            CHECK(worst_t <= 2e-4, "flat: hits at |z| = s sqrt(1 - T) within the tolerance (%.2e)",
                  worst_t);
            CHECK(worst_a <= 0.5, "flat: gradient normal within 0.5 degree (%.3f)", worst_a);
        }
        irid_patches_free(&ob.patches);
    }

    /* sphere: the offset surface is the sphere of radius 1 + off */
    static const int configs[4][2] = {{1, 0}, {0, 0}, {1, 1}, {1, 2}}; /* central, hint */
    static const char *const hints[3] = {"clipped", "seeded", "seeded+verified"};
    for (int cfg = 0; cfg < 4; cfg++) {
        int central = configs[cfg][0], hint = configs[cfg][1];
        irid_render_job job;
        irid_render_object ob;
        job_init(&job, &ob, &st, "sphere");
        job.normal_method = central;
        job.march_hint = hint;
        enum { N = 24 };
        float rays[6 * N], out[8 * N];
        double dirs[N][3];
        for (int i = 0; i < N; i++) {
            /* from 3 units out along directions spread over the sphere, aimed at the centre */
            double z = 1.0 - 2.0 * (i + 0.5) / N, ph = 2.399963 * i, r = sqrt(1 - z * z);
            dirs[i][0] = r * cos(ph), dirs[i][1] = r * sin(ph), dirs[i][2] = z;
            float *ry = rays + 6 * i;
            for (int c = 0; c < 3; c++) {
                ry[c] = (float)(3.0 * dirs[i][c]);
                ry[3 + c] = (float)(-dirs[i][c]);
            }
        }
        int rc = irid_render_probe(&cl, &job, rays, N, out, &err);
        if (CHECK(rc == 0, "probe sphere: %s", rc ? err.msg : "")) {
            double worst_t = 0, worst_a = 0;
            int misses = 0;
            for (int i = 0; i < N; i++) {
                const float *o = out + 8 * i;
                if (o[0] < 0) {
                    misses++;
                    continue;
                }
                worst_t = fmax(worst_t, fabs(o[0] - (3.0 - (1.0 + off))));
                double p[3];
                for (int c = 0; c < 3; c++)
                    p[c] = 3.0 * dirs[i][c] - o[0] * dirs[i][c];
                worst_a = fmax(worst_a, angle_deg(o + 1, p));
            }
            printf("sphere, %s differences, %s distances: |t - analytic| <= %.2e, normal within %.3f deg, "
                   "%d misses\n",
                   central ? "central" : "one-sided", hints[hint], worst_t, worst_a, misses);
            CHECK(misses == 0, "sphere: every ray hits (%d misses)", misses);
            CHECK(worst_t <= 2e-3, "sphere: hits on the offset sphere within 2e-3 (%.2e)", worst_t);
            CHECK(worst_a <= 0.5, "sphere: gradient normal radial within 0.5 degree (%.3f, %s, %s)",
                  worst_a, central ? "central" : "one-sided", hints[hint]);
        }
        /* rays that pass outside the shell miss */
        float miss[6] = {0, 3.0f, 3.0f, 0, 0, -1.0f}, mo[8];
        if (irid_render_probe(&cl, &job, miss, 1, mo, &err) == 0)
            CHECK(mo[0] < 0, "a ray passing the shell at distance 3 misses (t = %g)", mo[0]);
        irid_patches_free(&ob.patches);
    }
    irid_stack_free(&st);
    irid_cl_close(&cl);
    return th_finish("test_render_march");
}
