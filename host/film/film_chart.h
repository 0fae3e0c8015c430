/* irid: film_chart.h -- `irid film --chart`: the perceived sRGB colour of a
 * stack under D65 against viewing angle (0-89 degrees, horizontal) and a
 * thickness scale (0.8x-1.2x, vertical), with a legend strip.
 *
 * The picture (8-bit sRGB PNG, IRID_CHART_WIDTH x IRID_CHART_HEIGHT pixels,
 * light grey background, black 3x5 bitmap-font text drawn at 2x):
 *   - a title line with the stack's name;
 *   - the grid: IRID_CHART_ANGLES x IRID_CHART_SCALES cells of
 *     IRID_CHART_CELL_W x IRID_CHART_CELL_H pixels, top-left pixel at
 *     (IRID_CHART_GRID_X, IRID_CHART_GRID_Y).  Column i is the viewing angle
 *     i degrees (in the ambient medium); row j from the top is the thickness
 *     scale 1.2 - 0.01 j (every film's thickness times it), so the bottom row
 *     is 0.8x and row 20 is 1.0x.  Each cell is one flat colour:
 *     unpolarised reflectance (Rs + Rp) / 2 sampled at 380, 385, ..., 780 nm,
 *     to XYZ under D65 (host/spectrum.h, R = 1 everywhere is Y = 1), to
 *     linear sRGB, each channel clipped to [0, 1] (out-of-gamut colours
 *     saturate; no exposure, no tone curve), the sRGB curve, 8 bits;
 *   - tick marks below the grid every 10 degrees (at the cell centres of
 *     0, 10, ..., 80, labelled) and left of it every 0.1x (0.8X ... 1.2X);
 *   - a legend strip along the bottom: the colour at 0 degrees and 1.0x, a
 *     white reference swatch (R = 1) and a black one (R = 0), each framed
 *     in black and labelled. */
#ifndef IRID_FILM_CHART_H
#define IRID_FILM_CHART_H

#include <stdint.h>

#include "cl/cl_runtime.h"
#include "base/irid_error.h"
#include "film/stack.h"

#define IRID_CHART_ANGLES 90  /* 0, 1, ..., 89 degrees */
#define IRID_CHART_SCALES 41  /* 0.80, 0.81, ..., 1.20 */
#define IRID_CHART_SCALE_MIN 0.8
#define IRID_CHART_SCALE_STEP 0.01
#define IRID_CHART_LAMBDA_MIN 380.0
#define IRID_CHART_LAMBDA_MAX 780.0
#define IRID_CHART_LAMBDA_STEP 5.0
#define IRID_CHART_NLAMBDA 81

#define IRID_CHART_CELL_W 6
#define IRID_CHART_CELL_H 6
#define IRID_CHART_GRID_X 48
#define IRID_CHART_GRID_Y 40
#define IRID_CHART_WIDTH (IRID_CHART_GRID_X + IRID_CHART_ANGLES * IRID_CHART_CELL_W + 16)
#define IRID_CHART_HEIGHT (IRID_CHART_GRID_Y + IRID_CHART_SCALES * IRID_CHART_CELL_H + 88)
/* Top-left pixel of the legend's first swatch (0 degrees, 1.0x); the swatches
 * are IRID_CHART_SWATCH_W x IRID_CHART_SWATCH_H inside a 1-pixel frame. */
#define IRID_CHART_SWATCH_W 40
#define IRID_CHART_SWATCH_H 24
#define IRID_CHART_LEGEND_X IRID_CHART_GRID_X
#define IRID_CHART_LEGEND_Y (IRID_CHART_GRID_Y + IRID_CHART_SCALES * IRID_CHART_CELL_H + 52)

typedef struct irid_film_chart_options {
    /* Where to evaluate: an open OpenCL device (film.cl in float, one
     * device init and one kernel call per thickness row), or NULL for the
     * host reference in double (film_reference.c). */
    irid_cl *cl;
} irid_film_chart_options;

void irid_film_chart_options_default(irid_film_chart_options *o);

/* Write the chart of stack s to png_path (atomically: nothing is left behind
 * on failure).  Evaluates on the host reference (see film_chart.c for why). */
int irid_film_chart(const irid_stack *s, const char *png_path, irid_err *err);

int irid_film_chart_ex(const irid_stack *s, const char *png_path,
                       const irid_film_chart_options *o, irid_err *err);

/* The chart's colour grid alone: rgb[(j * IRID_CHART_ANGLES + i) * 3 + c]
 * for angle i degrees and row j from the top (scale 1.2 - 0.01 j). */
int irid_film_chart_colours(const irid_stack *s, const irid_film_chart_options *o, uint8_t *rgb,
                            irid_err *err);

#endif
