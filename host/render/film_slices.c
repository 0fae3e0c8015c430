/* irid: film_slices.c -- the film parameter sets a modulated stack keeps over
 * whole regions of its object, so that the renderer can tabulate the film
 * there as it does an unmodulated stack (kernels/render.cl, film_rt).
 *
 * A chain such as eq. 23's band, d + g(u), is constant on each plateau of g:
 * 0 outside the band and the band's height on it, so most of the beetle's
 * elytra see one of two films.  The object's patches are sampled on a grid
 * in (u, v); the film's parameters (every film's modulated thickness, every
 * material's index shift) are evaluated in double at each sample, and the
 * parameter sets that a large enough share of the samples have, together
 * with their neighbours in u and in v, become the stack's slices, each with
 * the first such sample.  The device
 * then builds a table at that sample's position and keys it by the
 * parameters it computes there; a hit whose parameters differ from every key
 * (the band's ramps, noise) is evaluated as before.  Nothing here decides
 * what a pixel shows: a slice that is never met costs its build only. */
#include "render/specialize.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "film/materials.h"
#include "geom/bezier_ref.h"
#include "scene/modulation.h"

#define GRID 16            /* samples per patch edge */
#define MIN_SHARE 0.05     /* a slice needs at least this share of the samples */
#define MAX_PARAMS 256     /* stacks with more films and materials get no slices */

typedef struct sample {
    uint64_t hash;
    int index;
} sample;

static int cmp_sample(const void *a, const void *b)
{
    const sample *x = a, *y = b;
    if (x->hash != y->hash)
        return x->hash < y->hash ? -1 : 1;
    return x->index - y->index;
}

/* The film parameters at (x, u, v), rounded to float as the device keeps
 * them: the thickness of films 1..N (clamped at 0, as the kernel does), then
 * the index shift of each material that an index chain modulates (0 for
 * the others). */
static void params_at(const irid_scene_object *so, const double x[3], double u, double v, float *p)
{
    const irid_stack *st = &so->material.stack;
    int nf = st->nmedia - 2;
    for (int j = 1; j <= nf; j++) {
        const irid_scene_film_mod *fm = irid_scene_film_mod_for(so, IRID_FILM_THICKNESS, j);
        double d = st->media[j].d_nm;
        if (fm)
            d = fmax(irid_mod_eval(fm->chain.chain, d, x, u, v), 0.0);
        p[j - 1] = (float)d + 0.0f; /* -0 as +0 */
    }
    for (int m = 0; m < st->nmaterials; m++)
        p[nf + m] = 0.0f;
    for (int j = 1; j <= nf; j++) {
        const irid_scene_film_mod *fm = irid_scene_film_mod_for(so, IRID_FILM_INDEX, j);
        int m = st->media[j].material;
        if (fm) {
            double n, k;
            if (irid_material_nk(&st->materials[m], 550, &n, &k, NULL) != 0)
                n = 1;
            n = (float)n;
            p[nf + m] = (float)(irid_mod_eval(fm->chain.chain, n, x, u, v) - n) + 0.0f; /* -0 as +0 */
        }
    }
}

static uint64_t hash_params(const float *p, int n)
{
    uint64_t h = 1469598103934665603ull;
    for (int i = 0; i < n; i++) {
        uint32_t b;
        float f = p[i] == 0.0f ? 0.0f : p[i]; /* -0 and +0 alike */
        memcpy(&b, &f, sizeof b);
        for (int k = 0; k < 4; k++) {
            h ^= (b >> (8 * k)) & 0xffu;
            h *= 1099511628211ull;
        }
    }
    return h;
}

int irid_film_slices(const irid_scene_object *so, irid_render_object *ro)
{
    ro->film_nslices = 0;
    const irid_stack *st = &so->material.stack;
    int np = ro->patches.count, npar = st->nmedia - 2 + st->nmaterials;
    if (np <= 0 || npar > MAX_PARAMS)
        return 0;
    int ns = np * GRID * GRID;
    float *par = malloc(sizeof(float) * (size_t)ns * (size_t)npar);
    double *pos = malloc(sizeof(double) * 5 * (size_t)ns);
    sample *smp = malloc(sizeof(sample) * (size_t)ns);
    if (!par || !pos || !smp) {
        free(par);
        free(pos);
        free(smp);
        return -1;
    }
    for (int p = 0, k = 0; p < np; p++)
        for (int i = 0; i < GRID; i++)
            for (int j = 0; j < GRID; j++, k++) {
                double u = (i + 0.5) / GRID, v = (j + 0.5) / GRID, *q = pos + 5 * k;
                irid_ref_eval(&ro->patches, p, u, v, q, NULL, NULL);
                q[3] = u;
                q[4] = v;
                params_at(so, q, u, v, par + (size_t)k * npar);
                smp[k].hash = hash_params(par + (size_t)k * npar, npar);
                smp[k].index = k;
            }
    /* a sample counts when its neighbours in u and in v (same patch) have its
     * parameters: a set met along a line only (one column of a ramp in u)
     * covers no region */
    int nin = 0;
    for (int k = 0; k < ns; k++) {
        int i = (k / GRID) % GRID, j = k % GRID;
        if (i + 1 < GRID && j + 1 < GRID && smp[k + GRID].hash == smp[k].hash && smp[k + 1].hash == smp[k].hash)
            smp[nin++] = smp[k];
    }
    qsort(smp, (size_t)nin, sizeof *smp, cmp_sample);
    /* runs of one hash whose parameters are equal (a collision splits a run
     * at worst, which only loses a slice) */
    int need = (int)ceil(MIN_SHARE * ns);
    for (int a = 0; a < nin;) {
        int b = a + 1;
        const float *pa = par + (size_t)smp[a].index * npar;
        while (b < nin && smp[b].hash == smp[a].hash &&
               memcmp(par + (size_t)smp[b].index * npar, pa, sizeof(float) * (size_t)npar) == 0)
            b++;
        int count = b - a;
        if (count >= need) {
            /* keep the largest IRID_RENDER_FILM_SLICES runs, largest first */
            int at = ro->film_nslices;
            while (at > 0 && ro->film_slice_count[at - 1] < count)
                at--;
            if (at < IRID_RENDER_FILM_SLICES) {
                int last = ro->film_nslices < IRID_RENDER_FILM_SLICES ? ro->film_nslices : IRID_RENDER_FILM_SLICES - 1;
                for (int m = last; m > at; m--) {
                    memcpy(ro->film_slice[m], ro->film_slice[m - 1], sizeof ro->film_slice[m]);
                    ro->film_slice_count[m] = ro->film_slice_count[m - 1];
                }
                memcpy(ro->film_slice[at], pos + 5 * smp[a].index, sizeof ro->film_slice[at]);
                ro->film_slice_count[at] = count;
                if (ro->film_nslices < IRID_RENDER_FILM_SLICES)
                    ro->film_nslices++;
            }
        }
        a = b;
    }
    ro->film_slice_samples = ns;
    free(par);
    free(pos);
    free(smp);
    return 0;
}
