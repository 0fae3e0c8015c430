/* irid: film_chart.c -- placeholder until the colour module lands. */
#include "film_chart.h"

int irid_film_chart(const irid_stack *s, const char *png_path, irid_err *err)
{
    (void)s;
    return irid_fail(err, "%s: charts are not available yet", png_path);
}
