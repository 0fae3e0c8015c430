/* irid: film_chart.c -- `irid film --chart`: a picture a person reads at a
 * glance of how a stack's colour moves with viewing angle and thickness.
 * The layout is documented (and its numbers defined) in film_chart.h.
 *
 * Where it is evaluated: irid_film_chart(), which `irid film --chart` calls
 * without handing it a device, uses the host reference in double: it needs
 * no device and no kernel build, and on this project's 2-core CPU it takes
 * 1.1-1.7 s for buprestid (24 films) and 1.1-1.3 s for nacre (28 films)
 * over the 3690 cells x 81 wavelengths, depending on the load.  The device
 * path (irid_film_chart_ex with a device: one init and one kernel call per
 * thickness row, since an init fixes the stack's thicknesses) takes
 * 0.34-0.47 s on PoCL once film.cl is in the binary cache, but 2.3-3.9 s
 * when it has to compile it first.  It builds with irid film's default
 * options, so the program that `irid film` built for its CSV is the one it
 * finds in the cache.  For the presets both give the same 8-bit colours
 * (float against double; the test allows 1 level).  Both paths feed the
 * same colour pipeline. */
#include "film/film_chart.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "film/film_eval.h"
#include "io/image_png.h"
#include "colour/spectrum.h"

#define DEG_TO_RAD (3.14159265358979323846 / 180.0)

/* ------------------------------------------------------------ the font */

/* A 3x5 bitmap font: each glyph is five rows, top first, one octal digit per
 * row (4: left column, 2: middle, 1: right).  Drawn at FONT_SCALE, so a
 * glyph is 6 x 10 pixels and text advances 8 pixels per character.  Lower
 * case is drawn as upper case; anything else missing becomes '?'. */
static const struct {
    char c;
    char rows[6];
} font[] = {
    {'0', "75557"}, {'1', "26227"}, {'2', "71747"}, {'3', "71317"}, {'4', "55711"},
    {'5', "74717"}, {'6', "74757"}, {'7', "71222"}, {'8', "75757"}, {'9', "75717"},
    {'A', "25755"}, {'B', "65656"}, {'C', "34443"}, {'D', "65556"}, {'E', "74647"},
    {'F', "74644"}, {'G', "34553"}, {'H', "55755"}, {'I', "72227"}, {'J', "11152"},
    {'K', "55655"}, {'L', "44447"}, {'M', "57755"}, {'N', "65555"}, {'O', "25552"},
    {'P', "65644"}, {'Q', "25563"}, {'R', "65655"}, {'S', "34216"}, {'T', "72222"},
    {'U', "55557"}, {'V', "55552"}, {'W', "55775"}, {'X', "55255"}, {'Y', "55222"},
    {'Z', "71247"}, {'.', "00002"}, {',', "00024"}, {'=', "07070"}, {'(', "12221"},
    {')', "42224"}, {'/', "11244"}, {'+', "02720"}, {'-', "00700"}, {'_', "00007"},
    {':', "02020"}, {'%', "51245"}, {'?', "71302"}, {' ', "00000"},
};

#define FONT_SCALE 2
#define GLYPH_W (3 * FONT_SCALE)
#define GLYPH_H (5 * FONT_SCALE)
#define ADVANCE (4 * FONT_SCALE)

static const char *glyph(char c)
{
    if (c >= 'a' && c <= 'z')
        c = (char)(c - 'a' + 'A');
    for (size_t i = 0; i < sizeof font / sizeof font[0]; i++)
        if (font[i].c == c)
            return font[i].rows;
    return glyph('?');
}

/* ------------------------------------------------------------ drawing */

typedef struct canvas {
    uint8_t *px; /* RGB, rows top to bottom */
    int w, h;
} canvas;

static const uint8_t BACKGROUND[3] = {200, 200, 200};
static const uint8_t INK[3] = {0, 0, 0};

static void fill(canvas *cv, int x, int y, int w, int h, const uint8_t rgb[3])
{
    for (int yy = y; yy < y + h; yy++)
        for (int xx = x; xx < x + w; xx++)
            if (xx >= 0 && yy >= 0 && xx < cv->w && yy < cv->h)
                memcpy(cv->px + ((size_t)yy * cv->w + xx) * 3, rgb, 3);
}

/* A 1-pixel outline just outside the rectangle (x, y, w, h). */
static void frame(canvas *cv, int x, int y, int w, int h)
{
    fill(cv, x - 1, y - 1, w + 2, 1, INK);
    fill(cv, x - 1, y + h, w + 2, 1, INK);
    fill(cv, x - 1, y, 1, h, INK);
    fill(cv, x + w, y, 1, h, INK);
}

static int text_width(const char *s)
{
    int n = (int)strlen(s);
    return n ? n * ADVANCE - (ADVANCE - GLYPH_W) : 0;
}

static void text(canvas *cv, int x, int y, const char *s)
{
    for (; *s; s++, x += ADVANCE) {
        const char *rows = glyph(*s);
        for (int r = 0; r < 5; r++)
            for (int c = 0; c < 3; c++)
                if ((rows[r] - '0') & (4 >> c))
                    fill(cv, x + c * FONT_SCALE, y + r * FONT_SCALE, FONT_SCALE, FONT_SCALE, INK);
    }
}

/* ------------------------------------------------------------ colour */

static double row_scale(int j)
{
    /* (80 + k) / 100 rather than 0.8 + 0.01 k: the 1.0x row is exactly 1. */
    return (100.0 * IRID_CHART_SCALE_MIN + (IRID_CHART_SCALES - 1 - j)) / 100.0;
}

static void wavelengths(double *lam)
{
    for (int l = 0; l < IRID_CHART_NLAMBDA; l++)
        lam[l] = IRID_CHART_LAMBDA_MIN + l * IRID_CHART_LAMBDA_STEP;
}

/* Reflectance spectrum at the chart's wavelengths -> 8-bit sRGB. */
static void spectrum_to_rgb8(const double *lam, const double *r, uint8_t rgb[3])
{
    double xyz[3], lin[3];
    irid_reflectance_to_xyz(lam, r, IRID_CHART_NLAMBDA, xyz);
    irid_xyz_to_linear_srgb(xyz, lin);
    irid_preview_encode8(lin, 0.0, rgb);
}

/* A copy of s sharing its materials, with every film's thickness times k.
 * Free only copy->media. */
static int scaled_stack(const irid_stack *s, double k, irid_stack *copy, irid_err *err)
{
    *copy = *s;
    copy->media = malloc(sizeof *copy->media * (size_t)s->nmedia);
    if (!copy->media)
        return irid_fail(err, "out of memory");
    for (int m = 0; m < s->nmedia; m++) {
        copy->media[m] = s->media[m];
        copy->media[m].d_nm = s->media[m].d_nm * k;
    }
    return 0;
}

/* One thickness row on the host in double. */
static int row_reference(const irid_stack *row, const double *lam, uint8_t *rgb, irid_err *err)
{
    double out[4 * IRID_CHART_NLAMBDA], r[IRID_CHART_NLAMBDA];
    for (int i = 0; i < IRID_CHART_ANGLES; i++) {
        if (irid_film_reference(row, i * DEG_TO_RAD, lam, IRID_CHART_NLAMBDA, out, err) != 0)
            return -1;
        for (int l = 0; l < IRID_CHART_NLAMBDA; l++)
            r[l] = 0.5 * (out[4 * l] + out[4 * l + 1]);
        spectrum_to_rgb8(lam, r, rgb + 3 * i);
    }
    return 0;
}

/* One thickness row on the device: one init (it uploads the thicknesses
 * with the stack) and one kernel call for all the angles. */
static int row_device(irid_cl *cl, const irid_stack *row, const double *lam, uint8_t *rgb,
                      irid_err *err)
{
    enum { NP = IRID_CHART_ANGLES, NL = IRID_CHART_NLAMBDA };
    float lf[NP * NL], sc[2 * NP];
    float *out = malloc(sizeof(float) * NP * 4 * NL);
    if (!out)
        return irid_fail(err, "out of memory");
    for (int i = 0; i < NP; i++) {
        /* sin and cos in double, then rounded: grazing angles keep precision. */
        sc[2 * i] = (float)sin(i * DEG_TO_RAD);
        sc[2 * i + 1] = (float)cos(i * DEG_TO_RAD);
        for (int l = 0; l < NL; l++)
            lf[i * NL + l] = (float)lam[l];
    }
    /* The default options, T included though unused: the program is then
     * the one `irid film` builds for its CSV, already in the binary cache. */
    irid_film_options fo;
    irid_film_options_default(&fo);
    irid_film_device fd;
    int rc = irid_film_device_init(&fd, cl, row, IRID_CHART_LAMBDA_MIN, IRID_CHART_LAMBDA_MAX,
                                   &fo, err);
    if (rc == 0) {
        rc = irid_film_device_eval(&fd, NP, NL, lf, sc, out, NULL, err);
        irid_film_device_free(&fd);
    }
    for (int i = 0; rc == 0 && i < NP; i++) {
        double r[NL];
        const float *p = out + (size_t)i * 4 * NL; /* Rs plane, then Rp */
        for (int l = 0; l < NL; l++)
            r[l] = 0.5 * ((double)p[l] + (double)p[NL + l]);
        spectrum_to_rgb8(lam, r, rgb + 3 * i);
    }
    free(out);
    return rc;
}

void irid_film_chart_options_default(irid_film_chart_options *o)
{
    o->cl = NULL;
}

int irid_film_chart_colours(const irid_stack *s, const irid_film_chart_options *o, uint8_t *rgb,
                            irid_err *err)
{
    double lam[IRID_CHART_NLAMBDA];
    wavelengths(lam);
    /* The widest scale does not change the materials' wavelength range, so
     * one check covers every row. */
    if (irid_stack_validate(s, IRID_CHART_LAMBDA_MIN, IRID_CHART_LAMBDA_MAX, err) != 0)
        return -1;
    for (int j = 0; j < IRID_CHART_SCALES; j++) {
        irid_stack row;
        if (scaled_stack(s, row_scale(j), &row, err) != 0)
            return -1;
        uint8_t *dst = rgb + (size_t)j * IRID_CHART_ANGLES * 3;
        int rc = o && o->cl ? row_device(o->cl, &row, lam, dst, err)
                            : row_reference(&row, lam, dst, err);
        free(row.media);
        if (rc != 0)
            return irid_fail_context(err, "thickness %.2fx", row_scale(j));
    }
    return 0;
}

/* ------------------------------------------------------------ layout */

#define TITLE_NOTE "(RS+RP)/2 UNDER D65, SRGB"

/* The stack's name as a title: its last path component, cut to leave room
 * for TITLE_NOTE at the right. */
static void title_of(const irid_stack *s, char *out, size_t cap)
{
    const char *name = strrchr(s->name, '/');
    name = name ? name + 1 : s->name;
    int fit = (IRID_CHART_WIDTH - 8 - text_width(TITLE_NOTE)) / ADVANCE - 2;
    snprintf(out, cap, "%.*s", fit < (int)cap - 1 ? fit : (int)cap - 1,
             name[0] ? name : "stack");
}

static void draw_axes(canvas *cv)
{
    const int gx = IRID_CHART_GRID_X, gy = IRID_CHART_GRID_Y;
    const int gw = IRID_CHART_ANGLES * IRID_CHART_CELL_W;
    const int gh = IRID_CHART_SCALES * IRID_CHART_CELL_H;
    frame(cv, gx, gy, gw, gh);
    char label[16];
    /* Angle ticks at the centres of the 0, 10, ..., 80 degree columns. */
    for (int a = 0; a < IRID_CHART_ANGLES; a += 10) {
        int cx = gx + a * IRID_CHART_CELL_W + IRID_CHART_CELL_W / 2 - 1;
        fill(cv, cx, gy + gh + 1, 2, 5, INK);
        snprintf(label, sizeof label, "%d", a);
        text(cv, cx + 1 - text_width(label) / 2, gy + gh + 8, label);
    }
    const char *xcap = "VIEWING ANGLE (DEG)";
    text(cv, gx + (gw - text_width(xcap)) / 2, gy + gh + 22, xcap);
    /* Thickness ticks at the centres of the 0.8, 0.9, ..., 1.2 rows. */
    for (int j = 0; j < IRID_CHART_SCALES; j += 10) {
        int cy = gy + j * IRID_CHART_CELL_H + IRID_CHART_CELL_H / 2 - 1;
        fill(cv, gx - 6, cy, 5, 2, INK);
        snprintf(label, sizeof label, "%.1fX", row_scale(j));
        text(cv, gx - 8 - text_width(label), cy + 1 - GLYPH_H / 2, label);
    }
    text(cv, 4, gy - 16, "THICKNESS");
}

/* One framed legend swatch with its label; returns the x after it. */
static int swatch(canvas *cv, int x, const uint8_t rgb[3], const char *label)
{
    const int y = IRID_CHART_LEGEND_Y;
    fill(cv, x, y, IRID_CHART_SWATCH_W, IRID_CHART_SWATCH_H, rgb);
    frame(cv, x, y, IRID_CHART_SWATCH_W, IRID_CHART_SWATCH_H);
    int tx = x + IRID_CHART_SWATCH_W + 6;
    text(cv, tx, y + (IRID_CHART_SWATCH_H - GLYPH_H) / 2, label);
    return tx + text_width(label) + 24;
}

int irid_film_chart_ex(const irid_stack *s, const char *png_path,
                       const irid_film_chart_options *o, irid_err *err)
{
    const size_t ncell = (size_t)IRID_CHART_ANGLES * IRID_CHART_SCALES;
    uint8_t *grid = malloc(ncell * 3);
    canvas cv = {malloc((size_t)IRID_CHART_WIDTH * IRID_CHART_HEIGHT * 3), IRID_CHART_WIDTH,
                 IRID_CHART_HEIGHT};
    int status = -1;
    if (!grid || !cv.px) {
        irid_fail(err, "%s: out of memory", png_path);
        goto done;
    }
    if (irid_film_chart_colours(s, o, grid, err) != 0) {
        irid_fail_context(err, "chart %s", png_path);
        goto done;
    }
    fill(&cv, 0, 0, cv.w, cv.h, BACKGROUND);
    char title[128];
    title_of(s, title, sizeof title);
    text(&cv, 4, 6, title);
    text(&cv, IRID_CHART_WIDTH - 4 - text_width(TITLE_NOTE), 6, TITLE_NOTE);
    for (int j = 0; j < IRID_CHART_SCALES; j++)
        for (int i = 0; i < IRID_CHART_ANGLES; i++)
            fill(&cv, IRID_CHART_GRID_X + i * IRID_CHART_CELL_W,
                 IRID_CHART_GRID_Y + j * IRID_CHART_CELL_H, IRID_CHART_CELL_W, IRID_CHART_CELL_H,
                 grid + ((size_t)j * IRID_CHART_ANGLES + i) * 3);
    draw_axes(&cv);

    /* Legend: the colour at 0 degrees and 1.0x, and the references R = 1
     * and R = 0 through the same pipeline (white is the D65 white point). */
    double lam[IRID_CHART_NLAMBDA], one[IRID_CHART_NLAMBDA], zero[IRID_CHART_NLAMBDA];
    wavelengths(lam);
    for (int l = 0; l < IRID_CHART_NLAMBDA; l++) {
        one[l] = 1.0;
        zero[l] = 0.0;
    }
    uint8_t white[3], black[3];
    spectrum_to_rgb8(lam, one, white);
    spectrum_to_rgb8(lam, zero, black);
    int j1 = IRID_CHART_SCALES - 1 - (int)lround((1.0 - IRID_CHART_SCALE_MIN) /
                                                 IRID_CHART_SCALE_STEP);
    int x = IRID_CHART_LEGEND_X;
    x = swatch(&cv, x, grid + (size_t)j1 * IRID_CHART_ANGLES * 3, "0 DEG, 1.0X");
    x = swatch(&cv, x, white, "R=1");
    swatch(&cv, x, black, "R=0");

    status = irid_png_write(png_path, cv.px, cv.w, cv.h, 3, err);
done:
    free(grid);
    free(cv.px);
    return status;
}

int irid_film_chart(const irid_stack *s, const char *png_path, irid_err *err)
{
    irid_film_chart_options o;
    irid_film_chart_options_default(&o);
    return irid_film_chart_ex(s, png_path, &o, err);
}
