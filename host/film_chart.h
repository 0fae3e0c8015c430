/* irid: film_chart.h -- `irid film --chart`: the perceived sRGB colour of a
 * stack under D65 against viewing angle (0-89 degrees, horizontal) and a
 * thickness scale (0.8x-1.2x, vertical), with a legend strip. */
#ifndef IRID_FILM_CHART_H
#define IRID_FILM_CHART_H

#include "irid_error.h"
#include "stack.h"

int irid_film_chart(const irid_stack *s, const char *png_path, irid_err *err);

#endif
