/* irid: test_scale -- pieces of a render and several devices, at the
 * library level, on scenes/plates-uniform.json at 24x16:
 *  - irid_render_run_region over the whole image gives irid_render_run's
 *    image bit for bit (the means of its sums);
 *  - a crop's sums are the full render's window, bit for bit; as a piece
 *    file its data window is the crop inside the full display window, its
 *    header records scene hash, size, spp, seed, wavelengths, samples, crop,
 *    version and device, and it reads back bit for bit;
 *  - sample ranges 0:5, 5:11, 11:16 merged agree with the one-shot 16 spp
 *    render within the documented bound (docs/renderer.md): per pixel and
 *    channel |merged - one-shot| <= (2n + 1) 2^-24 |one-shot| for n spp;
 *    the counts exactly;
 *  - --tile I/N's split covers every row exactly once, in bands of whole
 *    tiles when there are enough tile rows, for many sizes;
 *  - two devices (PoCL's POCL_DEVICES="pthread pthread", set here unless the
 *    environment sets it) give the one-device sums bit for bit, each device
 *    rendering at least one tile. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "harness.h"
#include "io/image_exr.h"
#include "render/merge.h"
#include "render/render.h"
#include "render/render_scene.h"
#include "scene/scene.h"

#define W 24
#define H 16
#define SPP 16

static int load_job(const char *path, irid_scene *sc, irid_render_job *job)
{
    irid_err err;
    memset(job, 0, sizeof *job);
    if (!CHECK(irid_scene_load(path, sc, &err) == 0, "%s: %s", path, err.msg))
        return -1;
    sc->camera.width = W;
    sc->camera.height = H;
    sc->render.spp = SPP;
    sc->render.tile = 8;
    if (!CHECK(irid_scene_validate(sc, &err) == 0 && irid_render_job_from_scene(sc, job, &err) == 0,
               "%s: %s", path, err.msg))
        return -1;
    return 0;
}

static int region(irid_cl *cl, int ncl, const irid_render_job *job, irid_render_region r, float *acc,
                  int *tiles)
{
    irid_err err;
    irid_render_stats st;
    return CHECK(irid_render_run_region(cl, ncl, job, &r, acc, &st, tiles, &err) == 0,
                 "render region %d,%d,%d,%d samples %d:%d on %d devices: %s", r.x0, r.x1, r.y0,
                 r.y1, r.sample0, r.sample1, ncl, err.msg)
               ? 0
               : -1;
}

static void check_split(void)
{
    static const int heights[] = {1, 7, 16, 64, 100, 257};
    static const int tiles[] = {1, 8, 32, 64};
    int bad = 0, cases = 0;
    for (size_t hi = 0; hi < sizeof heights / sizeof heights[0]; hi++)
        for (size_t ti = 0; ti < sizeof tiles / sizeof tiles[0]; ti++)
            for (int n = 1; n <= heights[hi] && n <= 40; n++) {
                irid_render_job job;
                memset(&job, 0, sizeof job);
                job.width = 5;
                job.height = heights[hi];
                job.tile = tiles[ti];
                job.spp = 3;
                int rows_of_tiles = (job.height + job.tile - 1) / job.tile;
                int next = 0;
                cases++;
                for (int i = 0; i < n; i++) {
                    irid_render_region r;
                    irid_err err;
                    if (irid_render_tile_split(&job, i, n, &r, &err) != 0 || r.y0 != next ||
                        r.y1 <= r.y0 || r.x0 != 0 || r.x1 != 5 || r.sample0 != 0 || r.sample1 != 3 ||
                        (rows_of_tiles >= n && r.y0 % job.tile != 0)) {
                        if (bad++ < 5)
                            printf("split %d/%d of height %d, tile %d: rows %d..%d after %d\n", i, n,
                                   job.height, job.tile, r.y0, r.y1, next);
                    }
                    next = r.y1;
                }
                if (next != job.height && bad++ < 5)
                    printf("split into %d of height %d, tile %d ends at row %d\n", n, job.height,
                           job.tile, next);
                irid_render_region r;
                irid_err err;
                if (irid_render_tile_split(&job, n, n, &r, &err) == 0 ||
                    irid_render_tile_split(&job, 0, job.height + 1, &r, &err) == 0)
                    bad++;
            }
    CHECK(bad == 0, "--tile I/N: %d of %d splits do not cover the rows once in order", bad, cases);
}

int main(void)
{
    if (!getenv("POCL_DEVICES"))
        setenv("POCL_DEVICES", "pthread pthread", 1);
    irid_cl cl;
    th_open(&cl);
    check_split();
    const char *src = getenv("IRID_SOURCE_DIR");
    char path[1024];
    snprintf(path, sizeof path, "%s/scenes/plates-uniform.json", src ? src : ".");
    irid_scene sc;
    irid_render_job job;
    irid_err err;
    if (load_job(path, &sc, &job) != 0)
        return th_finish("test_scale");
    const size_t npix = (size_t)W * H;
    float *xyz = malloc(sizeof(float) * 3 * npix), *xyz2 = malloc(sizeof(float) * 3 * npix);
    float *full = malloc(sizeof(float) * 4 * npix), *part = malloc(sizeof(float) * 4 * npix);
    irid_render_stats st;
    if (!CHECK(irid_render_run(&cl, &job, xyz, &st, &err) == 0, "one-shot render: %s", err.msg))
        return th_finish("test_scale");

    /* the whole image through the region path: the same image bit for bit */
    irid_render_region all = irid_render_region_full(&job);
    if (region(&cl, 1, &job, all, full, NULL) != 0)
        return th_finish("test_scale");
    irid_render_accum_mean(full, npix, xyz2);
    CHECK(memcmp(xyz, xyz2, sizeof(float) * 3 * npix) == 0,
          "the region path over the whole image gives irid_render_run's image bit for bit");
    int nonneg = 1, counts = 1;
    for (size_t i = 0; i < npix; i++) {
        nonneg &= full[4 * i] >= 0 && full[4 * i + 1] >= 0 && full[4 * i + 2] >= 0;
        counts &= full[4 * i + 3] == SPP;
    }
    CHECK(nonneg, "the XYZ sums are >= 0 (the summation bound assumes it)");
    CHECK(counts, "every pixel counts %d samples", SPP);

    /* a crop: the full render's window bit for bit, as a piece file too */
    irid_render_region crop = {5, 19, 3, 11, 0, SPP};
    int cw = crop.x1 - crop.x0, ch = crop.y1 - crop.y0;
    if (region(&cl, 1, &job, crop, part, NULL) == 0) {
        int same = 1;
        for (int y = 0; y < ch; y++)
            same &= memcmp(part + 4 * (size_t)y * cw,
                           full + 4 * ((size_t)(crop.y0 + y) * W + crop.x0), sizeof(float) * 4 * cw) == 0;
        CHECK(same, "crop 5,19,3,11: the full render's window bit for bit");
        char piece[256];
        snprintf(piece, sizeof piece, "test_scale_crop_%ld.exr", (long)getpid());
        irid_piece_info info, back;
        memset(&info, 0, sizeof info);
        irid_piece_info_from_job(&info, &job);
        info.region = crop;
        snprintf(info.version, sizeof info.version, "test");
        snprintf(info.device, sizeof info.device, "%s", cl.device_name);
        snprintf(info.scene_file, sizeof info.scene_file, "%s", path);
        float *rd = NULL;
        if (CHECK(irid_scene_content_hash(&sc, info.scene_hash, &err) == 0, "hash: %s", err.msg) &&
            CHECK(irid_piece_write(piece, &info, part, &err) == 0, "write piece: %s", err.msg)) {
            irid_exr_box disp, data;
            irid_exr_strings s;
            if (CHECK(irid_exr_read_strings(piece, &disp, &data, &s, &err) == 0, "%s", err.msg)) {
                CHECK(disp.min_x == 0 && disp.min_y == 0 && disp.max_x == W - 1 && disp.max_y == H - 1,
                      "piece display window is the full image");
                CHECK(data.min_x == 5 && data.max_x == 18 && data.min_y == 3 && data.max_y == 10,
                      "piece data window is the crop (%d,%d)-(%d,%d)", data.min_x, data.min_y,
                      data.max_x, data.max_y);
                static const char *const keys[] = {"irid.scene", "irid.size", "irid.spp",
                                                   "irid.seed", "irid.wavelengths", "irid.samples",
                                                   "irid.crop", "irid.version", "irid.device"};
                for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++)
                    CHECK(irid_exr_strings_get(&s, keys[k]) != NULL, "piece header has %s", keys[k]);
                const char *v = irid_exr_strings_get(&s, "irid.crop");
                CHECK(v && strcmp(v, "5,19,3,11") == 0, "irid.crop = %s", v ? v : "(none)");
                v = irid_exr_strings_get(&s, "irid.scene");
                CHECK(v && strcmp(v, info.scene_hash) == 0 && strlen(v) == 16, "irid.scene = %s",
                      v ? v : "(none)");
                irid_exr_strings_free(&s);
            }
            if (CHECK(irid_piece_read(piece, &back, &rd, &err) == 0, "read piece: %s", err.msg)) {
                CHECK(memcmp(rd, part, sizeof(float) * 4 * cw * ch) == 0,
                      "the piece's sums read back bit for bit");
                CHECK(back.spp == SPP && back.width == W && back.height == H &&
                          back.seed == job.seed && back.wavelengths == job.wavelengths &&
                          back.region.x0 == 5 && back.region.y1 == 11,
                      "the piece's options read back");
            }
            free(rd);
        }
        remove(piece);
    }

    /* sample ranges: merged within the bound */
    static const int cuts[4] = {0, 5, 11, SPP};
    char names[3][256];
    const char *order[3];
    int ok = 1;
    for (int p = 0; p < 3 && ok; p++) {
        irid_render_region r = all;
        r.sample0 = cuts[p];
        r.sample1 = cuts[p + 1];
        snprintf(names[p], sizeof names[p], "test_scale_s%d_%ld.exr", p, (long)getpid());
        order[2 - p] = names[p];
        irid_piece_info info;
        memset(&info, 0, sizeof info);
        irid_piece_info_from_job(&info, &job);
        info.region = r;
        snprintf(info.version, sizeof info.version, "test");
        ok = region(&cl, 1, &job, r, part, NULL) == 0 &&
             CHECK(irid_scene_content_hash(&sc, info.scene_hash, &err) == 0 &&
                       irid_piece_write(names[p], &info, part, &err) == 0,
                   "piece %s: %s", names[p], err.msg);
    }
    irid_merge_result m;
    if (ok && CHECK(irid_merge(order, 3, 0, &m, &err) == 0, "merge the sample ranges: %s", err.msg)) {
        double bound = (2.0 * SPP + 1) * ldexp(1.0, -24), worst = 0;
        int within = 1, differ = 0, cnt = 1;
        irid_render_accum_mean(m.accum, npix, xyz2);
        for (size_t i = 0; i < npix; i++) {
            cnt &= m.accum[4 * i + 3] == SPP;
            for (int c = 0; c < 3; c++) {
                double a = xyz2[3 * i + c], b = xyz[3 * i + c], d = fabs(a - b);
                differ += a != b;
                within &= d <= bound * fabs(b);
                if (b > 0 && d / b > worst)
                    worst = d / b;
            }
        }
        printf("sample ranges 0:5 + 5:11 + 11:16: %d of %zu values differ from the one-shot render, "
               "worst relative %.3g (bound %.3g)\n", differ, 3 * npix, worst, bound);
        CHECK(within, "merged sample ranges within (2n + 1) 2^-24 of the one-shot render");
        CHECK(cnt, "merged counts are %d", SPP);
        irid_merge_result_free(&m);
    }
    for (int p = 0; p < 3; p++)
        remove(names[p]);

    /* two devices: the one-device sums bit for bit, both rendering */
    irid_cl two[2];
    int nopen = 0;
    int count = 0;
    irid_cl_device_count(&count, &err);
    if (CHECK(count >= 2, "at least two OpenCL devices (POCL_DEVICES=\"pthread pthread\"): %d", count) &&
        CHECK(irid_cl_open_many(two, 2, (const int[]){0, 1}, 2, &nopen, &err) == 0, "open 2: %s",
              err.msg)) {
        int tiles[2] = {0, 0};
        if (region(two, 2, &job, all, part, tiles) == 0) {
            CHECK(memcmp(part, full, sizeof(float) * 4 * npix) == 0,
                  "two devices give the one-device sums bit for bit");
            CHECK(tiles[0] >= 1 && tiles[1] >= 1 && tiles[0] + tiles[1] == 6,
                  "both devices render tiles: %d + %d of 6", tiles[0], tiles[1]);
        }
        if (region(two, 2, &job, crop, part, tiles) == 0) {
            int same = 1;
            for (int y = 0; y < ch; y++)
                same &= memcmp(part + 4 * (size_t)y * cw,
                               full + 4 * ((size_t)(crop.y0 + y) * W + crop.x0), sizeof(float) * 4 * cw) == 0;
            CHECK(same, "a crop on two devices: the full render's window bit for bit");
        }
        irid_cl_close_many(two, nopen);
    }

    free(xyz);
    free(xyz2);
    free(full);
    free(part);
    irid_render_job_free(&job);
    irid_scene_free(&sc);
    irid_cl_close(&cl);
    return th_finish("test_scale");
}
