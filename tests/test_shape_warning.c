/* irid: test_shape_warning -- the scene-to-job step warns (through the
 * library's log sink, base/log.h) when a shape chain lifts the surface out
 * of the hypertexture's shell: chain(D = 0) above the threshold, from the
 * chain's range bounds (host/render/specialize.c).  Reference: the chains'
 * values at D = 0 are worked out by hand below.
 *  - H = D + 0.5, threshold 0.3: warns, naming the file, the object, 0.5,
 *    the threshold and the excess 0.2;
 *  - H = D - ridges (the beetle's kind), H = D, H = D + 0.1 at threshold
 *    0.3: no warning;
 *  - the marched patches' split setting follows render.march.split
 *    (absent: automatic, 0: off, a number: that extent). */
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "base/log.h"
#include "render/render_scene.h"
#include "scene/scene.h"

static char last[4096];
static int nwarn;

static void sink(void *user, irid_log_level level, const char *msg)
{
    (void)user;
    if (level == IRID_LOG_WARN) {
        nwarn++;
        snprintf(last, sizeof last, "%s", msg);
    }
}

static int job_of(const char *text, irid_render_job *job)
{
    irid_scene sc;
    irid_err err;
    nwarn = 0;
    last[0] = 0;
    if (!CHECK(irid_scene_parse(text, "chain.json", ".", &sc, &err) == 0, "parse: %s", err.msg))
        return -1;
    memset(job, 0, sizeof *job);
    int rc = irid_render_job_from_scene(&sc, job, &err);
    CHECK(rc == 0, "job: %s", rc ? err.msg : "");
    irid_scene_free(&sc);
    return rc;
}

#define SCENE(shape, march)                                                                        \
    "{\"objects\": [{\"name\": \"shell\", \"patches\": \"synth:sphere\", "                         \
    "\"material\": {\"stack\": \"preset:nacre\"}, \"hypertexture\": {\"softness\": 0.2, "          \
    "\"threshold\": 0.3, \"shape\": " shape "}}], \"render\": {\"march\": {" march "}}}"

int main(void)
{
    irid_log_set_sink(sink, NULL);
    irid_render_job job;
    if (job_of(SCENE("[{\"add\": 0.5}]", "\"mode\": \"fixed\""), &job) == 0) {
        CHECK(nwarn == 1, "H = D + 0.5 above threshold 0.3 at D = 0: one warning (%d)", nwarn);
        CHECK(strstr(last, "chain.json") && strstr(last, "shell") && strstr(last, "0.5") &&
                  strstr(last, "0.3") && strstr(last, "0.2"),
              "the warning names the file, the object, H at D = 0, the threshold and the excess: %s", last);
        CHECK(job.objects[0].split_extent == 0.0, "split absent: automatic (0), got %g",
              job.objects[0].split_extent);
        irid_render_job_free(&job);
    }
    static const char *const quiet[] = {
        "[{\"sub\": {\"ridge\": [{\"f0\": {\"product\": [5, \"u\"]}}, {\"f0\": 0.2}, {\"f0\": 0.1}]}}]",
        "[{\"add\": 0.1}]",
        "[{\"scale\": 1}]",
    };
    for (int i = 0; i < 3; i++) {
        char text[2048];
        snprintf(text, sizeof text, SCENE("%s", "\"split\": 0"), quiet[i]);
        if (job_of(text, &job) == 0) {
            CHECK(nwarn == 0, "chain %s stays within the shell: no warning (%d: %s)", quiet[i], nwarn, last);
            CHECK(job.objects[0].split_extent < 0, "split 0: off (< 0), got %g", job.objects[0].split_extent);
            irid_render_job_free(&job);
        }
    }
    if (job_of(SCENE("[{\"add\": 0.1}]", "\"split\": 0.25"), &job) == 0) {
        CHECK(job.objects[0].split_extent == 0.25, "split 0.25: that extent, got %g",
              job.objects[0].split_extent);
        irid_render_job_free(&job);
    }
    irid_log_set_sink(NULL, NULL);
    return th_finish("test_shape_warning");
}
