/* irid: image_exr.h -- OpenEXR files through the OpenEXRCore C API:
 * scanline, ZIP-compressed, half or float channels, with display and data
 * windows; RGBA images and arbitrary named (spectral) channels; atomic
 * writes; reading back into float. */
#ifndef IRID_IMAGE_EXR_H
#define IRID_IMAGE_EXR_H

#include <stddef.h>

#include "base/irid_error.h"

/* A pixel rectangle with inclusive corners, as EXR stores its windows. */
typedef struct irid_exr_box {
    int min_x, min_y, max_x, max_y;
} irid_exr_box;

/* The box (0, 0) - (width - 1, height - 1). */
irid_exr_box irid_exr_box_size(int width, int height);
int irid_exr_box_width(const irid_exr_box *b);
int irid_exr_box_height(const irid_exr_box *b);

/* Storage type of a channel in the file.  Values are EXR's own codes. */
typedef enum irid_exr_type {
    IRID_EXR_UINT = 0, /* read only: converted to float (exact below 2^24) */
    IRID_EXR_HALF = 1,
    IRID_EXR_FLOAT = 2
} irid_exr_type;

/* One channel to write: planar float data covering the data window, rows
 * from min_y down, (max_x - min_x + 1) values per row.  HALF channels are
 * rounded to nearest (ties to even) by OpenEXR; finite values beyond the
 * half range (65504) become infinities, so use FLOAT for data that may be
 * that large. */
typedef struct irid_exr_channel {
    const char *name; /* non-empty, unique, at most 255 bytes */
    irid_exr_type type;
    const float *data;
} irid_exr_channel;

/* A string attribute to add to the header. */
typedef struct irid_exr_attr {
    const char *name;
    const char *value;
} irid_exr_attr;

/* Header of a file to write.  The data window is the rectangle the pixels
 * cover; it may be a crop of the display window (a tile, a crop window) or
 * reach beyond it (overscan). */
typedef struct irid_exr_header {
    irid_exr_box display;
    irid_exr_box data;
    int srgb_chromaticities;     /* 1: tag the RGB as linear sRGB/Rec. 709, D65 */
    const irid_exr_attr *attrs;  /* extra string attributes, may be NULL */
    int nattrs;
} irid_exr_header;

/* Write the named channels (in any order; EXR stores them sorted by name)
 * to path, scanline ZIP.  Atomic: a temporary file in the same directory,
 * flushed to disk, renamed over path; on failure nothing is left behind and
 * an existing file at path is untouched.  Errors name the path, and for
 * OpenEXR failures its error code name and message. */
int irid_exr_write(const char *path, const irid_exr_header *hdr, const irid_exr_channel *channels,
                   int nchannels, irid_err *err);

/* Write interleaved float RGBA (4 floats per pixel over the data window,
 * rows from min_y down) as half R, G, B, A, tagged as linear sRGB.  NULL
 * windows mean the full image of the other one; both NULL is an error. */
int irid_exr_write_rgba_half(const char *path, const irid_exr_box *display,
                             const irid_exr_box *data, const float *rgba, irid_err *err);

/* An image read back: every channel of the first part, as float planes
 * over the data window. */
typedef struct irid_exr_image {
    irid_exr_box display;
    irid_exr_box data;
    int width, height; /* of the data window */
    int nchannels;
    char **names;          /* channel names, sorted as in the file */
    irid_exr_type *types;  /* storage type in the file */
    float **planes;        /* width * height floats each */
} irid_exr_image;

/* The widest and tallest image irid_exr_read accepts: 16384 x 16384 (the
 * header is checked before any pixel memory is allocated). */
#define IRID_EXR_READ_MAX_SIDE 16384

/* Read a scanline or tiled (first level) EXR file.  Subsampled channels and
 * deep images are refused with an error, and so are data windows over
 * IRID_EXR_READ_MAX_SIDE on a side, blocks (tiles) of 0 rows or columns and
 * chunk tables that cannot fit in the file. */
int irid_exr_read(const char *path, irid_exr_image *img, irid_err *err);
void irid_exr_image_free(irid_exr_image *img);

/* The plane of channel `name`, or NULL when the image has none. */
const float *irid_exr_channel_data(const irid_exr_image *img, const char *name);

/* Read R, G, B (required) and A (1 where absent) into a malloc'd interleaved
 * float RGBA buffer over the data window; the windows are returned when the
 * pointers are non-NULL.  For previews, environment maps and tests. */
int irid_exr_read_rgba(const char *path, float **rgba, irid_exr_box *display, irid_exr_box *data,
                       irid_err *err);

/* Channel name of a spectral sample in the layout of Fichet, Pacanowski &
 * Wilkie, "An OpenEXR Layout for Spectral Images" (JCGT 10(3), 2021):
 * "S<stokes>.<wavelength with a comma as decimal separator>nm", e.g.
 * stokes 0 at 550 nm is "S0.550,000000nm".  Returns 0, or -1 (with err)
 * when stokes is not 0-3, the wavelength is not positive and finite, or the
 * name does not fit in cap bytes. */
int irid_exr_spectral_channel_name(int stokes, double lambda_nm, char *out, size_t cap,
                                   irid_err *err);

/* Parse such a name: returns 1 and fills stokes and lambda_nm when `name`
 * is a spectral channel in nm, 0 otherwise. */
int irid_exr_parse_spectral_channel(const char *name, int *stokes, double *lambda_nm);

/* Test hook: when >= 0, the writer's file callback fails (as on a full
 * disk, ENOSPC) for any byte at or past this offset.  -1 (the default): off. */
extern long long irid_exr_test_fail_after_bytes;

/* ------------------------------------------------ header string attributes */

/* The string attributes of a file's header (first part), in file order. */
typedef struct irid_exr_strings {
    int n;
    char **names;
    char **values;
} irid_exr_strings;

/* Read the windows (either pointer may be NULL) and every string attribute
 * of path's first part without decoding pixels.  Errors name the path. */
int irid_exr_read_strings(const char *path, irid_exr_box *display, irid_exr_box *data,
                          irid_exr_strings *out, irid_err *err);
void irid_exr_strings_free(irid_exr_strings *s);

/* The value of attribute `name`, or NULL when there is none. */
const char *irid_exr_strings_get(const irid_exr_strings *s, const char *name);

#endif
