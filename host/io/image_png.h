/* irid: image_png.h -- 8-bit sRGB PNG files through libpng: an atomic
 * writer that tags the image as sRGB, and a reader (for tests and tools). */
#ifndef IRID_IMAGE_PNG_H
#define IRID_IMAGE_PNG_H

#include <stdint.h>

#include "base/irid_error.h"

/* A decoded 8-bit image, rows top to bottom, channels interleaved. */
typedef struct irid_png_image {
    int width, height;
    int channels;    /* 3: RGB, 4: RGBA (straight, not premultiplied, alpha) */
    int srgb_intent; /* rendering intent of the file's sRGB chunk; -1 if none */
    uint8_t *pixels; /* width * channels bytes per row, malloc'd */
} irid_png_image;

/* Write width x height pixels of sRGB-encoded bytes (channels 3 or 4,
 * interleaved, rows top to bottom with no padding) to path.  The file gets
 * an sRGB chunk (perceptual intent) with the matching gAMA and cHRM chunks
 * for older readers.  Atomic: written to a temporary file in the same
 * directory, flushed to disk and renamed over path; on any failure no file
 * is left behind and an existing path is untouched.  Errors name the path. */
int irid_png_write(const char *path, const uint8_t *pixels, int width, int height, int channels,
                   irid_err *err);

/* Read any PNG as 8-bit RGB (no alpha in the file) or RGBA: palette and
 * grey images are expanded, 16-bit samples reduced to 8 bits. */
int irid_png_read(const char *path, irid_png_image *img, irid_err *err);
void irid_png_free(irid_png_image *img);

#endif
