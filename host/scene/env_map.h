/* irid: env_map.h -- lat-long (equirectangular) environment maps: read an
 * RGB OpenEXR file, uplift every texel to band coefficients
 * (kernels/env_uplift.h), and the frame that orients the map. */
#ifndef IRID_HOST_ENV_MAP_H
#define IRID_HOST_ENV_MAP_H

#include "base/irid_error.h"

typedef struct irid_env_map {
    int width, height;
    float *coef;   /* 4 floats per texel, row 0 = zenith: c_b, c_g, c_r, 0 */
    int clipped;   /* texels whose coefficients include a negative one */
    int negative;  /* texels with a negative RGB value (read as 0) */
} irid_env_map;

/* K of env_uplift.h: band coefficients = K (r, g, b). */
void irid_env_uplift_matrix(double K[3][3]);

/* The uplifted radiance of linear sRGB rgb at lambda (nm), relative like
 * the renderer's spectra (D65 is 1 at 560 nm), clipped at 0; K from
 * irid_env_uplift_matrix. */
double irid_env_uplift_radiance(const double K[3][3], const double rgb[3], double lambda_nm);

/* Read path: R, G, B over the data window.  A non-finite value is an error
 * naming the file and the pixel; negative values are read as 0 (counted). */
int irid_env_map_load(const char *path, irid_env_map *map, irid_err *err);
void irid_env_map_free(irid_env_map *map);

/* The rows of R^T, R the shortest rotation taking +y to `up` (unit or not,
 * not zero): a world direction d is looked up in the map at R^T d. */
void irid_env_map_frame(const double up[3], double rt[9]);

#endif
