/* irid: test_film_chart -- host/film_chart.c, the `irid film --chart` PNG.
 * The stack is one 300 nm film of n = 2.0 on glass (n = 1.5) in air.
 * References and tolerances:
 *   - size: exactly IRID_CHART_WIDTH x IRID_CHART_HEIGHT, RGB, sRGB-tagged;
 *   - cells: the colour computed here from irid_film_reference on a stack
 *     built here with the cell's thickness (300 nm x scale) and angle, and
 *     the spectrum module's XYZ -> linear sRGB -> clip -> sRGB curve -> 8
 *     bits (written out here, not through the chart's own helper), within
 *     1 level of 255 per channel, at (0 deg, 1.0x) and at corner cells that
 *     pin the axes' orientation; every pixel of a cell is that one colour;
 *   - the legend: its first swatch is the (0 deg, 1.0x) cell's colour; a
 *     white (R = 1: 255, 255, 255) and a black swatch are present;
 *   - the axes: tick marks in ink where film_chart.h puts them and
 *     background between them;
 *   - colours change along both axes (many distinct colours per row and per
 *     column, and clearly different ends);
 *   - the OpenCL path (float kernel) gives the host reference's colours
 *     within 1 level in every cell;
 *   - failures (missing directory, a target that is a directory, a stack
 *     the chart cannot evaluate): -1, a message naming the path, no file or
 *     temporary left, an existing target byte-identical afterwards. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "base/fileutil.h"
#include "film/film_chart.h"
#include "film/film_eval.h"
#include "harness.h"
#include "ref/scratch_files.h"
#include "io/image_png.h"
#include "colour/spectrum.h"
#include "film/stack.h"

#define FILM_N 2.0
#define FILM_D 300.0
#define GLASS_N 1.5
#define PI 3.14159265358979323846

static char tmpdir[] = "/tmp/irid-test-film-chart-XXXXXX";

static int make_film(double d_nm, irid_stack *s)
{
    const double n[3] = {1.0, FILM_N, GLASS_N}, k[3] = {0, 0, 0}, d[3] = {0, d_nm, 0};
    irid_err err;
    if (irid_stack_from_arrays(3, n, k, d, s, &err) != 0) {
        printf("FAIL: stack: %s\n", err.msg);
        exit(1);
    }
    return 0;
}

static uint8_t encode8(double linear)
{
    double v = linear < 0 ? 0 : linear > 1 ? 1 : linear;
    return irid_quantize8(irid_srgb_encode(v));
}

/* The expected colour of a cell, from scratch. */
static void expected_cell(int angle_deg, double scale, uint8_t rgb[3])
{
    irid_stack s;
    make_film(FILM_D * scale, &s);
    double lam[IRID_CHART_NLAMBDA], out[4 * IRID_CHART_NLAMBDA], r[IRID_CHART_NLAMBDA];
    for (int l = 0; l < IRID_CHART_NLAMBDA; l++)
        lam[l] = 380.0 + 5.0 * l;
    irid_err err;
    if (irid_film_reference(&s, angle_deg * PI / 180.0, lam, IRID_CHART_NLAMBDA, out, &err) != 0) {
        printf("FAIL: reference: %s\n", err.msg);
        exit(1);
    }
    for (int l = 0; l < IRID_CHART_NLAMBDA; l++)
        r[l] = 0.5 * (out[4 * l] + out[4 * l + 1]);
    double xyz[3], lin[3];
    irid_reflectance_to_xyz(lam, r, IRID_CHART_NLAMBDA, xyz);
    irid_xyz_to_linear_srgb(xyz, lin);
    for (int c = 0; c < 3; c++)
        rgb[c] = encode8(lin[c]);
    irid_stack_free(&s);
}

static const uint8_t *pixel(const irid_png_image *img, int x, int y)
{
    return img->pixels + ((size_t)y * img->width + x) * img->channels;
}

static int row_of_scale(double scale)
{
    return IRID_CHART_SCALES - 1 - (int)lround((scale - IRID_CHART_SCALE_MIN) / 0.01);
}

static int max_diff(const uint8_t *a, const uint8_t *b)
{
    int m = 0;
    for (int c = 0; c < 3; c++) {
        int d = abs((int)a[c] - (int)b[c]);
        m = d > m ? d : m;
    }
    return m;
}

/* Check a whole cell against the expected colour: all its pixels. */
static void check_cell(const irid_png_image *img, int angle, double scale)
{
    uint8_t want[3];
    expected_cell(angle, scale, want);
    int j = row_of_scale(scale);
    int x0 = IRID_CHART_GRID_X + angle * IRID_CHART_CELL_W;
    int y0 = IRID_CHART_GRID_Y + j * IRID_CHART_CELL_H;
    int worst = 0;
    const uint8_t *got = pixel(img, x0, y0);
    for (int y = y0; y < y0 + IRID_CHART_CELL_H; y++)
        for (int x = x0; x < x0 + IRID_CHART_CELL_W; x++) {
            int d = max_diff(pixel(img, x, y), want);
            worst = d > worst ? d : worst;
        }
    CHECK(worst <= 1, "cell (%d deg, %.2fx) is %d,%d,%d; expected %d,%d,%d (worst pixel %d levels off)",
          angle, scale, got[0], got[1], got[2], want[0], want[1], want[2], worst);
}

/* Longest run of pixels equal to rgb along row y of the legend strip. */
static int longest_run(const irid_png_image *img, int y, const uint8_t rgb[3])
{
    int best = 0, run = 0;
    for (int x = 0; x < img->width; x++) {
        run = memcmp(pixel(img, x, y), rgb, 3) == 0 ? run + 1 : 0;
        best = run > best ? run : best;
    }
    return best;
}

static int distinct_colours(const uint8_t *rgb, int n, int stride)
{
    int count = 0;
    for (int i = 0; i < n; i++) {
        int seen = 0;
        for (int k = 0; k < i && !seen; k++)
            seen = memcmp(rgb + (size_t)i * stride, rgb + (size_t)k * stride, 3) == 0;
        count += !seen;
    }
    return count;
}

static int is_ink(const irid_png_image *img, int x, int y)
{
    const uint8_t *p = pixel(img, x, y);
    return p[0] == 0 && p[1] == 0 && p[2] == 0;
}

static void test_chart_contents(const irid_stack *film)
{
    char path[512];
    ref_path_in(path, sizeof path, tmpdir, "chart.png");
    irid_err err;
    int rc = irid_film_chart(film, path, &err);
    CHECK(rc == 0, "irid_film_chart: %s", rc ? err.msg : "");
    if (rc != 0)
        return;
    irid_png_image img;
    rc = irid_png_read(path, &img, &err);
    CHECK(rc == 0, "read back: %s", rc ? err.msg : "");
    if (rc != 0)
        return;
    CHECK(img.width == IRID_CHART_WIDTH && img.height == IRID_CHART_HEIGHT,
          "size %dx%d, documented %dx%d", img.width, img.height, IRID_CHART_WIDTH,
          IRID_CHART_HEIGHT);
    CHECK(img.channels == 3 && img.srgb_intent >= 0, "RGB with an sRGB chunk (%d channels)",
          img.channels);
    if (img.width != IRID_CHART_WIDTH || img.height != IRID_CHART_HEIGHT || img.channels != 3) {
        irid_png_free(&img);
        return;
    }

    /* The reading cell, and the corners, which pin which way the axes run. */
    check_cell(&img, 0, 1.0);
    check_cell(&img, 89, 1.2);
    check_cell(&img, 89, 0.8);
    check_cell(&img, 0, 0.8);
    check_cell(&img, 45, 1.1);
    check_cell(&img, 60, 0.93);

    /* Colours along both axes, from the picture. */
    uint8_t row[IRID_CHART_ANGLES * 3], col[IRID_CHART_SCALES * 3];
    int j1 = row_of_scale(1.0);
    for (int i = 0; i < IRID_CHART_ANGLES; i++)
        memcpy(row + 3 * i,
               pixel(&img, IRID_CHART_GRID_X + i * IRID_CHART_CELL_W + 2,
                     IRID_CHART_GRID_Y + j1 * IRID_CHART_CELL_H + 2),
               3);
    for (int j = 0; j < IRID_CHART_SCALES; j++)
        memcpy(col + 3 * j,
               pixel(&img, IRID_CHART_GRID_X + 2, IRID_CHART_GRID_Y + j * IRID_CHART_CELL_H + 2),
               3);
    int dr = distinct_colours(row, IRID_CHART_ANGLES, 3);
    int dc = distinct_colours(col, IRID_CHART_SCALES, 3);
    CHECK(dr >= 30, "only %d distinct colours along the angle axis at 1.0x", dr);
    CHECK(dc >= 20, "only %d distinct colours along the thickness axis at 0 deg", dc);
    /* The spread from the reading cell: a colour cycle, so not just the ends
     * (300 nm x 0.8 and x 1.2 happen to look alike). */
    int spread_row = 0, spread_col = 0;
    for (int i = 0; i < IRID_CHART_ANGLES; i++) {
        int d = max_diff(row, row + 3 * i);
        spread_row = d > spread_row ? d : spread_row;
    }
    for (int j = 0; j < IRID_CHART_SCALES; j++) {
        int d = max_diff(col + 3 * j1, col + 3 * j);
        spread_col = d > spread_col ? d : spread_col;
    }
    printf("distinct colours: %d along angle, %d along thickness; spread %d and %d levels\n", dr,
           dc, spread_row, spread_col);
    CHECK(spread_row >= 60, "along the angle axis colours stray %d levels at most", spread_row);
    CHECK(spread_col >= 60, "along the thickness axis colours stray %d levels at most",
          spread_col);

    /* The legend: first swatch = the reading cell; white and black present. */
    const uint8_t *cell = row; /* angle 0, 1.0x */
    int sx = IRID_CHART_LEGEND_X, sy = IRID_CHART_LEGEND_Y;
    int worst = 0;
    for (int y = sy; y < sy + IRID_CHART_SWATCH_H; y++)
        for (int x = sx; x < sx + IRID_CHART_SWATCH_W; x++) {
            int d = max_diff(pixel(&img, x, y), cell);
            worst = d > worst ? d : worst;
        }
    CHECK(worst == 0, "legend swatch differs from the (0 deg, 1.0x) cell by %d levels", worst);
    CHECK(is_ink(&img, sx - 1, sy - 1) && is_ink(&img, sx + IRID_CHART_SWATCH_W, sy + 3),
          "legend swatch is framed");
    static const uint8_t white[3] = {255, 255, 255}, black[3] = {0, 0, 0};
    int mid = sy + IRID_CHART_SWATCH_H / 2;
    CHECK(longest_run(&img, mid, white) == IRID_CHART_SWATCH_W, "white swatch: run of %d px",
          longest_run(&img, mid, white));
    CHECK(longest_run(&img, mid, black) >= IRID_CHART_SWATCH_W, "black swatch: run of %d px",
          longest_run(&img, mid, black));

    /* Ticks: ink under the 10-degree columns and left of the 0.1x rows,
     * background between them; labels put ink below the ticks. */
    int gh = IRID_CHART_SCALES * IRID_CHART_CELL_H;
    int tick_y = IRID_CHART_GRID_Y + gh + 3;
    for (int a = 0; a <= 80; a += 10) {
        int x = IRID_CHART_GRID_X + a * IRID_CHART_CELL_W + IRID_CHART_CELL_W / 2;
        CHECK(is_ink(&img, x, tick_y), "tick at %d deg", a);
        CHECK(!is_ink(&img, x + 5 * IRID_CHART_CELL_W, tick_y), "no tick at %d deg", a + 5);
    }
    for (int j = 0; j < IRID_CHART_SCALES; j += 10) {
        int y = IRID_CHART_GRID_Y + j * IRID_CHART_CELL_H + IRID_CHART_CELL_H / 2;
        CHECK(is_ink(&img, IRID_CHART_GRID_X - 3, y), "tick at row %d", j);
        CHECK(!is_ink(&img, IRID_CHART_GRID_X - 3, y + 5 * IRID_CHART_CELL_H), "no tick at row %d",
              j + 5);
    }
    int label_ink = 0;
    for (int y = tick_y + 4; y < tick_y + 16; y++)
        for (int x = IRID_CHART_GRID_X; x < IRID_CHART_GRID_X + 90 * IRID_CHART_CELL_W; x++)
            label_ink += is_ink(&img, x, y);
    CHECK(label_ink > 50, "angle labels drawn (%d ink pixels)", label_ink);
    irid_png_free(&img);
}

static void test_device_matches_host(irid_cl *cl, const irid_stack *film)
{
    size_t n = (size_t)IRID_CHART_ANGLES * IRID_CHART_SCALES * 3;
    uint8_t *host = malloc(n), *dev = malloc(n);
    irid_film_chart_options o;
    irid_film_chart_options_default(&o);
    irid_err err;
    int rc = irid_film_chart_colours(film, &o, host, &err);
    CHECK(rc == 0, "host colours: %s", rc ? err.msg : "");
    o.cl = cl;
    int rc2 = irid_film_chart_colours(film, &o, dev, &err);
    CHECK(rc2 == 0, "device colours: %s", rc2 ? err.msg : "");
    if (rc == 0 && rc2 == 0) {
        int worst = 0;
        size_t at = 0;
        for (size_t i = 0; i < n; i++) {
            int d = abs((int)host[i] - (int)dev[i]);
            if (d > worst) {
                worst = d;
                at = i / 3;
            }
        }
        CHECK(worst <= 1, "device differs from host by %d levels at angle %zu, row %zu", worst,
              at % IRID_CHART_ANGLES, at / IRID_CHART_ANGLES);
        printf("device vs host: worst %d level(s)\n", worst);
    }
    /* The device path writes the chart too. */
    char path[512];
    ref_path_in(path, sizeof path, tmpdir, "chart-device.png");
    rc = irid_film_chart_ex(film, path, &o, &err);
    CHECK(rc == 0 && ref_file_exists(path), "chart on the device: %s", rc ? err.msg : "");
    free(host);
    free(dev);
}

static void test_failures(const irid_stack *film)
{
    irid_err err;
    char missing[512];
    ref_path_in(missing, sizeof missing, tmpdir, "no-such-dir/chart.png");
    int rc = irid_film_chart(film, missing, &err);
    CHECK(rc == -1, "a missing directory fails");
    CHECK(rc == -1 && strstr(err.msg, missing), "message names the path: %s", err.msg);
    CHECK(!ref_file_exists(missing), "no file in a missing directory");

    char dirtarget[512];
    ref_path_in(dirtarget, sizeof dirtarget, tmpdir, "is-a-dir.png");
    mkdir(dirtarget, 0755);
    rc = irid_film_chart(film, dirtarget, &err);
    CHECK(rc == -1, "a target that is a directory fails");
    CHECK(ref_count_temporaries(tmpdir) == 0, "no temporary left after a failed rename");

    /* A stack whose material is tabulated only over 400-700 nm cannot be
     * charted over 380-780 nm: the error comes before any file is made, and
     * an existing chart stays as it was. */
    char csv[512], json[1024], keep[512];
    ref_path_in(csv, sizeof csv, tmpdir, "narrow.csv");
    ref_path_in(keep, sizeof keep, tmpdir, "keep.png");
    FILE *f = fopen(csv, "w");
    if (f) {
        fprintf(f, "wavelength_nm,n,k\n400,1.6,0\n550,1.6,0\n700,1.6,0\n");
        fclose(f);
    }
    snprintf(json, sizeof json,
             "{\"ambient\": {\"n\": 1.0}, \"layers\": [{\"table\": \"%s\", \"thickness_nm\": 100}],"
             " \"substrate\": {\"n\": 1.5}}",
             csv);
    irid_stack narrow;
    rc = irid_stack_parse(json, "narrow.json", &narrow, &err);
    CHECK(rc == 0, "narrow stack parses: %s", rc ? err.msg : "");
    if (rc != 0)
        return;
    static const char old[] = "not a png, but must survive";
    irid_write_file_atomic(keep, old, sizeof old, &err);
    rc = irid_film_chart(&narrow, keep, &err);
    CHECK(rc == -1, "a stack undefined over 380-780 nm fails");
    CHECK(rc == -1 && strstr(err.msg, keep), "message names the chart: %s", err.msg);
    char *got = NULL;
    size_t len = 0;
    CHECK(irid_read_file(keep, &got, &len, &err) == 0 && len == sizeof old &&
              memcmp(got, old, len) == 0,
          "existing target untouched");
    free(got);
    CHECK(ref_count_temporaries(tmpdir) == 0, "no temporary left after a failed chart");
    irid_stack_free(&narrow);
}

static void cleanup(void)
{
    const char *names[] = {"chart.png", "chart-device.png", "narrow.csv", "keep.png", NULL};
    char p[512];
    for (int i = 0; names[i]; i++) {
        ref_path_in(p, sizeof p, tmpdir, names[i]);
        remove(p);
    }
    ref_path_in(p, sizeof p, tmpdir, "is-a-dir.png");
    rmdir(p);
    rmdir(tmpdir);
}

int main(void)
{
    if (!mkdtemp(tmpdir)) {
        printf("FAIL: mkdtemp\n");
        return 1;
    }
    irid_cl cl;
    th_open(&cl);
    irid_stack film;
    make_film(FILM_D, &film);
    test_chart_contents(&film);
    test_device_matches_host(&cl, &film);
    test_failures(&film);
    irid_stack_free(&film);
    irid_cl_close(&cl);
    cleanup();
    return th_finish("test_film_chart");
}
