/* irid: test_march_lipschitz -- the march's local Lipschitz bounds
 * (render.march.mode "lipschitz"; host/render/render.c piece_lipschitz,
 * kernels/render.cl march), on a fan: a flat bilinear patch whose first row
 * is collapsed to a point (|S_v| -> 0 there, as at the seashell's umbo; at
 * the tips of the beetle's elytra it is |S_u|), marched with a shape chain that rises along
 * v, H = D + 0.5 v (threshold 0.6: the surface runs from 0.63 to 0.95
 * softness radii off the patch; the least Lipschitz step, 1/8 of the fixed
 * step, set to 1/400 of the softness).  The global bound divides the chain's v-slope by the
 * smallest |S_v| anywhere, near the collapsed row; the local bound of each
 * piece uses its own speeds, the largest over the pieces near it.
 *  - the same surface: rays through a 48 x 36 grid of the frame hit with the
 *    local bound where they hit with the global one (none more or fewer), at
 *    depths within 2 march tolerances (0.002 of the softness) of each
 *    other;
 *  - fewer steps: a 1-spp render takes under half the march steps with the
 *    local bound (the render's counters; measured here: 0.29 of them);
 *  - no ray segment runs out of steps with either. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "render/render.h"
#include "render/render_scene.h"
#include "scene/scene.h"

#define W 48
#define H 36

static const char fan_scene[] =
    "{\"camera\": {\"from\": [0.1, -1.2, 1.6], \"at\": [0.45, 0, 0], \"up\": [0, 0, 1], \"fov_deg\": 50},\n"
    " \"lights\": [{\"type\": \"directional\", \"direction\": [0.3, 0.4, 1], \"spectrum\": \"d65\", "
    "\"intensity\": 2}],\n"
    " \"environment\": {\"type\": \"uniform\", \"spectrum\": \"d65\", \"intensity\": 0.5},\n"
    " \"objects\": [{\"patches\": {\"patches\": [{\"degree\": [1, 1], \"points\": "
    "[[0, 0, 0], [0, 0, 0], [1, -0.5, 0], [1, 0.5, 0]]}]},\n"
    "   \"material\": {\"stack\": \"preset:buprestid\", \"base\": {\"type\": \"black\"}},\n"
    "   \"hypertexture\": {\"softness\": 0.05, \"threshold\": 0.6,\n"
    "                    \"shape\": [{\"add\": {\"product\": [0.5, \"v\"]}}]}}],\n"
    " \"render\": {\"spp\": 1, \"wavelengths\": 16, \"max_depth\": 1, \"seed\": 3,\n"
    "            \"march\": {\"mode\": \"lipschitz\", \"step\": 0.000125, \"max_steps\": 100000}}}\n";

/* The job of the fan scene; global: the object's bound given whole (the
 * host then bounds every piece by it) rather than in parts. */
static int fan_job(irid_scene *sc, irid_render_job *job, int global)
{
    irid_err err;
    if (!CHECK(irid_scene_parse(fan_scene, "fan.json", NULL, sc, &err) == 0, "fan.json: %s", err.msg))
        return -1;
    sc->camera.width = W;
    sc->camera.height = H;
    if (!CHECK(irid_render_job_from_scene(sc, job, &err) == 0, "fan.json: %s", err.msg)) {
        irid_scene_free(sc);
        return -1;
    }
    if (global)
        job->objects[0].lip_base = job->objects[0].lip_u = job->objects[0].lip_v = 0;
    return 0;
}

int main(void)
{
    irid_cl cl;
    th_open(&cl);
    float *rays = calloc(6 * W * H, sizeof(float)), *out[2] = {calloc(8 * W * H, sizeof(float)),
                                                               calloc(8 * W * H, sizeof(float))};
    float *acc = calloc(4 * W * H, sizeof(float));
    long long steps[2] = {0, 0}, exhausted[2] = {0, 0};
    double tol = 0, lip = 0;
    int ok = rays && out[0] && out[1] && acc;
    for (int g = 0; g < 2 && ok; g++) {
        irid_scene sc;
        irid_render_job job;
        irid_err err;
        if (fan_job(&sc, &job, g) != 0) {
            ok = 0;
            break;
        }
        tol = job.objects[0].tol;
        lip = job.objects[0].lipschitz;
        /* rays from the camera through the grid's points */
        const double *f = job.from, *a = job.at;
        double dir[3] = {a[0] - f[0], a[1] - f[1], a[2] - f[2]};
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) {
                float *r = rays + 6 * (y * W + x);
                r[0] = (float)f[0], r[1] = (float)f[1], r[2] = (float)f[2];
                r[3] = (float)(dir[0] + 1.2 * ((x + 0.5) / W - 0.5));
                r[4] = (float)(dir[1] + 0.9 * ((y + 0.5) / H - 0.5));
                r[5] = (float)dir[2];
            }
        ok = CHECK(irid_render_probe(&cl, &job, rays, W * H, out[g], &err) == 0, "probe (%s): %s",
                   g ? "global" : "local", err.msg);
        if (ok) {
            irid_render_region rg = irid_render_region_full(&job);
            irid_render_stats st;
            ok = CHECK(irid_render_run_region(&cl, 1, &job, &rg, acc, &st, NULL, &err) == 0, "render (%s): %s",
                       g ? "global" : "local", err.msg);
            steps[g] = st.march_steps;
            exhausted[g] = st.march_exhausted;
        }
        irid_render_job_free(&job);
        irid_scene_free(&sc);
    }
    if (ok) {
        int hits = 0, disagree = 0;
        double worst = 0;
        for (int i = 0; i < W * H; i++) {
            int h0 = out[0][8 * i] > 0, h1 = out[1][8 * i] > 0;
            hits += h1;
            disagree += h0 != h1;
            if (h0 && h1)
                worst = fmax(worst, fabs(out[0][8 * i] - out[1][8 * i]));
        }
        printf("fan (global bound %.4g, tolerance %.3g): %d of %d rays hit; local against global: %d disagree, "
               "depths within %.3g; march steps at 1 spp: local %lld, global %lld (%.2f); out of steps: %lld, "
               "%lld\n",
               lip, tol, hits, W * H, disagree, worst, steps[0], steps[1],
               steps[1] > 0 ? (double)steps[0] / steps[1] : 0.0, exhausted[0], exhausted[1]);
        CHECK(hits > W * H / 4 && hits < W * H, "the fan covers part of the frame (%d of %d rays)", hits, W * H);
        CHECK(disagree == 0, "the local bound hits where the global one does (%d rays disagree)", disagree);
        CHECK(worst <= 2 * tol, "depths within 2 tolerances (%.3g, tolerance %.3g)", worst, tol);
        CHECK(steps[1] > 0 && steps[0] < steps[1] / 2, "under half the march steps with the local bound (%lld "
                                                       "against %lld)", steps[0], steps[1]);
        CHECK(exhausted[0] == 0 && exhausted[1] == 0, "no segment out of steps (%lld, %lld)", exhausted[0],
              exhausted[1]);
    }
    free(rays);
    free(out[0]);
    free(out[1]);
    free(acc);
    return th_finish("test_march_lipschitz");
}
