/* irid: env_map.c -- see env_map.h. */
#include "scene/env_map.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "kernels/env_uplift.h" /* kernels/: in double here */
#include "io/image_exr.h"
#include "kernels/render_layout.h"
#include "colour/spectrum.h"

static int mat3_inverse(const double a[3][3], double o[3][3])
{
    double c00 = a[1][1] * a[2][2] - a[1][2] * a[2][1], c01 = a[1][2] * a[2][0] - a[1][0] * a[2][2],
           c02 = a[1][0] * a[2][1] - a[1][1] * a[2][0];
    double det = a[0][0] * c00 + a[0][1] * c01 + a[0][2] * c02;
    if (!(fabs(det) > 0))
        return -1;
    o[0][0] = c00 / det;
    o[1][0] = c01 / det;
    o[2][0] = c02 / det;
    o[0][1] = (a[0][2] * a[2][1] - a[0][1] * a[2][2]) / det;
    o[1][1] = (a[0][0] * a[2][2] - a[0][2] * a[2][0]) / det;
    o[2][1] = (a[0][1] * a[2][0] - a[0][0] * a[2][1]) / det;
    o[0][2] = (a[0][1] * a[1][2] - a[0][2] * a[1][1]) / det;
    o[1][2] = (a[0][2] * a[1][0] - a[0][0] * a[1][2]) / det;
    o[2][2] = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) / det;
    return 0;
}

void irid_env_uplift_matrix(double K[3][3])
{
    /* P: the XYZ of D65 w_c on the renderer's 1 nm grid, Y(D65) = 1 */
    double P[3][3] = {{0}}, ysum = 0;
    for (int i = 0; i < IRID_SPEC_COUNT; i++) {
        double l = IRID_SPEC_FIRST + i, cmf[3], w[3], d65 = irid_d65(l) / 100.0;
        irid_cmf(l, cmf);
        irid_env_bands(l, &w[0], &w[1], &w[2]);
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++)
                P[r][c] += cmf[r] * d65 * w[c];
        ysum += cmf[1] * d65;
    }
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            P[r][c] /= ysum;
    double Pi[3][3], M[3][3];
    mat3_inverse(P, Pi); /* the three bands have independent colours: P is regular */
    for (int c = 0; c < 3; c++) {
        double e[3] = {c == 0, c == 1, c == 2}, x[3];
        irid_linear_srgb_to_xyz(e, x);
        for (int r = 0; r < 3; r++)
            M[r][c] = x[r];
    }
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            K[r][c] = Pi[r][0] * M[0][c] + Pi[r][1] * M[1][c] + Pi[r][2] * M[2][c];
}

double irid_env_uplift_radiance(const double K[3][3], const double rgb[3], double lambda_nm)
{
    double c[3];
    for (int r = 0; r < 3; r++)
        c[r] = K[r][0] * rgb[0] + K[r][1] * rgb[1] + K[r][2] * rgb[2];
    double s = irid_env_uplift(lambda_nm, c[0], c[1], c[2]);
    /* relative D65, 1 at 560 nm, like the render spectra of kind IRID_RSPEC_D65 */
    return fmax(s, 0.0) * irid_d65(lambda_nm) / irid_d65(560.0);
}

int irid_env_map_load(const char *path, irid_env_map *map, irid_err *err)
{
    memset(map, 0, sizeof *map);
    float *rgba = NULL;
    irid_exr_box data;
    if (irid_exr_read_rgba(path, &rgba, NULL, &data, err) != 0)
        return -1;
    int w = irid_exr_box_width(&data), h = irid_exr_box_height(&data);
    if (w < 1 || h < 1) {
        free(rgba);
        return irid_fail(err, "%s: the environment map has no pixels", path);
    }
    map->coef = malloc(sizeof(float) * 4 * (size_t)w * (size_t)h);
    if (!map->coef) {
        free(rgba);
        return irid_fail(err, "%s: out of memory for a %d x %d environment map", path, w, h);
    }
    map->width = w;
    map->height = h;
    double K[3][3];
    irid_env_uplift_matrix(K);
    for (size_t i = 0; i < (size_t)w * h; i++) {
        double rgb[3];
        int neg = 0;
        for (int c = 0; c < 3; c++) {
            float v = rgba[4 * i + c];
            if (!isfinite(v)) {
                int x = (int)(i % (size_t)w) + data.min_x, y = (int)(i / (size_t)w) + data.min_y;
                free(rgba);
                irid_env_map_free(map);
                return irid_fail(err, "%s: pixel (%d, %d) has a non-finite %c value (%g): an environment "
                                      "map must hold finite radiances",
                                 path, x, y, "RGB"[c], (double)v);
            }
            neg |= v < 0;
            rgb[c] = v < 0 ? 0.0 : v;
        }
        map->negative += neg;
        int clip = 0;
        for (int r = 0; r < 3; r++) {
            double cr = K[r][0] * rgb[0] + K[r][1] * rgb[1] + K[r][2] * rgb[2];
            clip |= cr < 0;
            map->coef[4 * i + r] = (float)cr;
        }
        map->coef[4 * i + 3] = 0.0f;
        map->clipped += clip;
    }
    free(rgba);
    return 0;
}

void irid_env_map_free(irid_env_map *map)
{
    free(map->coef);
    memset(map, 0, sizeof *map);
}

void irid_env_map_frame(const double up[3], double rt[9])
{
    double l = sqrt(up[0] * up[0] + up[1] * up[1] + up[2] * up[2]);
    double u[3] = {0, 1, 0};
    if (l > 0)
        for (int i = 0; i < 3; i++)
            u[i] = up[i] / l;
    /* Rodrigues: the rotation about a = y x u by the angle between them */
    double a[3] = {u[2], 0.0, -u[0]}, s = sqrt(a[0] * a[0] + a[2] * a[2]), c = u[1];
    double R[3][3];
    if (s < 1e-12) {
        /* +y itself, or -y: a half turn about x */
        double sg = c > 0 ? 1.0 : -1.0;
        double flip[3][3] = {{1, 0, 0}, {0, sg, 0}, {0, 0, sg}};
        memcpy(R, flip, sizeof R);
    } else {
        double k[3] = {a[0] / s, 0.0, a[2] / s}, t = 1.0 - c;
        R[0][0] = c + k[0] * k[0] * t;
        R[0][1] = k[0] * k[1] * t - k[2] * s;
        R[0][2] = k[0] * k[2] * t + k[1] * s;
        R[1][0] = k[1] * k[0] * t + k[2] * s;
        R[1][1] = c + k[1] * k[1] * t;
        R[1][2] = k[1] * k[2] * t - k[0] * s;
        R[2][0] = k[2] * k[0] * t - k[1] * s;
        R[2][1] = k[2] * k[1] * t + k[0] * s;
        R[2][2] = c + k[2] * k[2] * t;
    }
    for (int r = 0; r < 3; r++)
        for (int q = 0; q < 3; q++)
            rt[3 * r + q] = R[q][r];
}
