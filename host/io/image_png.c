/* irid: image_png.c -- PNG writing and reading through libpng. */
#define _POSIX_C_SOURCE 200809L
#include "io/image_png.h"

#include <errno.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "base/fileutil.h"

/* libpng reports errors through a callback that must not return; it
 * longjmps back to the setjmp in the function that drives libpng, after
 * leaving the message here. */
typedef struct png_failure {
    char msg[512];
} png_failure;

static void on_png_error(png_structp png, png_const_charp msg)
{
    png_failure *f = png_get_error_ptr(png);
    snprintf(f->msg, sizeof f->msg, "%s", msg ? msg : "unknown libpng error");
    png_longjmp(png, 1);
}

static void on_png_warning(png_structp png, png_const_charp msg)
{
    /* Warnings (an odd chunk in a file being read, say) do not stop us and
     * must not clutter stderr. */
    (void)png;
    (void)msg;
}

/* Everything between setjmp and the end of libpng's use lives in its own
 * function, with no local assigned after setjmp, so the longjmp cannot
 * leave a local in an indeterminate state. */
static int png_encode(FILE *f, const uint8_t *pixels, int width, int height, int channels,
                      png_failure *fail)
{
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, fail, on_png_error,
                                              on_png_warning);
    if (!png) {
        snprintf(fail->msg, sizeof fail->msg, "out of memory (libpng write struct)");
        return -1;
    }
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_write_struct(&png, NULL);
        snprintf(fail->msg, sizeof fail->msg, "out of memory (libpng info struct)");
        return -1;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return -1;
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8,
                 channels == 4 ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    png_write_info(png, info);
    size_t stride = (size_t)width * (size_t)channels;
    for (int y = 0; y < height; y++)
        png_write_row(png, pixels + (size_t)y * stride);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return 0;
}

int irid_png_write(const char *path, const uint8_t *pixels, int width, int height, int channels,
                   irid_err *err)
{
    if (width < 1 || height < 1)
        return irid_fail(err, "%s: cannot write a %d x %d image", path, width, height);
    if (channels != 3 && channels != 4)
        return irid_fail(err, "%s: PNG output takes 3 (RGB) or 4 (RGBA) channels, not %d", path,
                         channels);
    if (!pixels)
        return irid_fail(err, "%s: no pixel data", path);

    char tmp[4096];
    int fd = irid_temp_open(path, tmp, sizeof tmp, err);
    if (fd < 0)
        return -1;
    FILE *f = fdopen(fd, "wb");
    if (!f) {
        int e = errno;
        close(fd);
        unlink(tmp);
        return irid_fail(err, "%s: cannot open temporary file %s: %s", path, tmp, strerror(e));
    }
    png_failure fail = {{0}};
    int rc = png_encode(f, pixels, width, height, channels, &fail);
    int io_errno = 0;
    if (fflush(f) != 0 || (fsync(fileno(f)) != 0 && errno != EINVAL))
        io_errno = errno ? errno : EIO;
    if (fclose(f) != 0 && !io_errno)
        io_errno = errno ? errno : EIO;
    if (rc != 0 || io_errno) {
        remove(tmp);
        if (rc != 0)
            return irid_fail(err, "%s: PNG encoding failed: %s", path, fail.msg);
        return irid_fail(err, "%s: write failed: %s", path, strerror(io_errno));
    }
    return irid_commit_temp(tmp, path, err);
}

/* The decoder's state that outlives a longjmp: kept in memory the caller
 * owns rather than in locals. */
typedef struct png_decode {
    png_failure fail;
    irid_png_image *img;
    png_bytep *rows;
} png_decode;

static int png_decode_file(FILE *f, png_decode *d)
{
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &d->fail, on_png_error,
                                             on_png_warning);
    if (!png) {
        snprintf(d->fail.msg, sizeof d->fail.msg, "out of memory (libpng read struct)");
        return -1;
    }
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_read_struct(&png, NULL, NULL);
        snprintf(d->fail.msg, sizeof d->fail.msg, "out of memory (libpng info struct)");
        return -1;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, NULL);
        return -1;
    }
    png_init_io(png, f);
    png_set_sig_bytes(png, 8);
    png_read_info(png, info);

    /* Everything to 8-bit RGB or RGBA. */
    png_set_expand(png);
    png_set_strip_16(png);
    png_set_gray_to_rgb(png);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);

    irid_png_image *img = d->img;
    img->width = (int)png_get_image_width(png, info);
    img->height = (int)png_get_image_height(png, info);
    img->channels = (int)png_get_channels(png, info);
    int intent;
    img->srgb_intent = png_get_sRGB(png, info, &intent) ? intent : -1;
    if (img->channels != 3 && img->channels != 4)
        png_error(png, "unsupported channel layout after conversion");
    size_t stride = (size_t)img->width * (size_t)img->channels;
    if (png_get_rowbytes(png, info) != stride)
        png_error(png, "unexpected row size after conversion");
    if (img->height > 0 && stride > ((size_t)-1) / (size_t)img->height)
        png_error(png, "image too large");
    img->pixels = malloc(stride * (size_t)img->height);
    d->rows = malloc(sizeof *d->rows * (size_t)img->height);
    if (!img->pixels || !d->rows)
        png_error(png, "out of memory for the pixels");
    for (int y = 0; y < img->height; y++)
        d->rows[y] = img->pixels + (size_t)y * stride;
    png_read_image(png, d->rows);
    png_read_end(png, NULL);
    png_destroy_read_struct(&png, &info, NULL);
    return 0;
}

int irid_png_read(const char *path, irid_png_image *img, irid_err *err)
{
    memset(img, 0, sizeof *img);
    img->srgb_intent = -1;
    FILE *f = fopen(path, "rb");
    if (!f)
        return irid_fail(err, "%s: cannot open: %s", path, strerror(errno));
    unsigned char sig[8];
    size_t got = fread(sig, 1, sizeof sig, f);
    if (got != sizeof sig || png_sig_cmp(sig, 0, sizeof sig) != 0) {
        fclose(f);
        return irid_fail(err, "%s: not a PNG file (bad signature)", path);
    }
    png_decode d = {{{0}}, img, NULL};
    int rc = png_decode_file(f, &d);
    fclose(f);
    free(d.rows);
    if (rc != 0) {
        irid_png_free(img);
        return irid_fail(err, "%s: PNG decoding failed: %s", path, d.fail.msg);
    }
    return 0;
}

void irid_png_free(irid_png_image *img)
{
    free(img->pixels);
    img->pixels = NULL;
}
