/* irid: test_images -- host/image_png.c and host/image_exr.c (no OpenCL
 * needed).  References and tolerances:
 *   - PNG: 8-bit pixels read back bit-identical, the sRGB chunk present;
 *   - EXR half channels: equal, exactly, to the input rounded to half on the
 *     host by an independent float -> half conversion written here (round to
 *     nearest, ties to even, overflow to infinity; cross-checked against the
 *     compiler's _Float16 where it has one); NaN only as "is NaN";
 *   - EXR float channels: bit-identical;
 *   - windows, channel names, attributes and compression: exactly as
 *     written, checked through OpenEXRCore directly as well as through our
 *     reader;
 *   - failures: -1, a message naming the path, no file (and no temporary
 *     file) left behind, an existing target byte-identical afterwards. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <openexr.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "base/fileutil.h"
#include "harness.h"
#include "ref/scratch_files.h"
#include "io/image_exr.h"
#include "io/image_png.h"

/* ------------------------------------------------------------ helpers */

static char tmpdir[] = "/tmp/irid-test-images-XXXXXX";

static int write_bytes(const char *path, const char *bytes, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return -1;
    size_t put = fwrite(bytes, 1, n, f);
    return (fclose(f) == 0 && put == n) ? 0 : -1;
}

/* 1 when the file holds exactly these bytes. */
static int file_is(const char *path, const char *bytes, size_t n)
{
    char *got;
    size_t len;
    irid_err err;
    if (irid_read_file(path, &got, &len, &err) != 0)
        return 0;
    int same = len == n && memcmp(got, bytes, n) == 0;
    free(got);
    return same;
}

static void truncate_file(const char *path, double keep_fraction)
{
    char *got;
    size_t len;
    irid_err err;
    if (irid_read_file(path, &got, &len, &err) != 0)
        return;
    write_bytes(path, got, (size_t)(len * keep_fraction));
    free(got);
}

/* Remove the scratch directory: files and one level of subdirectories. */
static void remove_tree(const char *dir, int depth)
{
    DIR *d = opendir(dir);
    if (!d)
        return;
    struct dirent *e;
    char p[4096];
    while ((e = readdir(d))) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        struct stat st;
        if (lstat(p, &st) == 0 && S_ISDIR(st.st_mode) && depth > 0) {
            chmod(p, 0755);
            remove_tree(p, depth - 1);
        } else {
            remove(p);
        }
    }
    closedir(d);
    rmdir(dir);
}

/* Root ignores directory permissions, so the read-only case only tests
 * something for other users. */
static int permissions_apply(void)
{
    return geteuid() != 0;
}

/* ---------------------------------------------- reference half rounding */

/* float -> IEEE binary16 bits, round to nearest, ties to even. */
static uint16_t ref_float_to_half(float f)
{
    uint32_t x;
    memcpy(&x, &f, sizeof x);
    uint16_t sign = (uint16_t)((x >> 16) & 0x8000u);
    uint32_t ax = x & 0x7fffffffu;
    if (ax > 0x7f800000u)
        return sign | 0x7e00u; /* NaN */
    if (ax >= 0x477ff000u)     /* >= 65520: rounds past 65504 to infinity */
        return sign | 0x7c00u;
    if (ax >= 0x38800000u) { /* half normal range, >= 2^-14 */
        uint32_t mant = ax & 0x7fffffu;
        uint32_t h = ((((ax >> 23) & 0xffu) - 127u + 15u) << 10) | (mant >> 13);
        uint32_t rem = mant & 0x1fffu;
        if (rem > 0x1000u || (rem == 0x1000u && (h & 1u)))
            h++; /* a carry into the exponent is the correct result */
        return (uint16_t)(sign | h);
    }
    /* Subnormal half (or zero): units of 2^-24, exact in double. */
    float a;
    memcpy(&a, &ax, sizeof a);
    double q = (double)a * 16777216.0;
    uint32_t h = (uint32_t)q;
    double frac = q - (double)h;
    if (frac > 0.5 || (frac == 0.5 && (h & 1u)))
        h++;
    return (uint16_t)(sign | h);
}

static float half_bits_to_float(uint16_t h)
{
    int e = (h >> 10) & 0x1f, m = h & 0x3ff;
    double v;
    if (e == 0)
        v = ldexp((double)m, -24);
    else if (e == 31)
        v = m ? NAN : INFINITY;
    else
        v = ldexp((double)(m | 0x400), e - 25);
    return (float)((h & 0x8000) ? -v : v);
}

static float ref_half_round(float f)
{
    return half_bits_to_float(ref_float_to_half(f));
}

/* Same float, bit for bit, or both NaN. */
static int same_float(float a, float b)
{
    if (isnan(a) || isnan(b))
        return isnan(a) && isnan(b);
    return memcmp(&a, &b, sizeof a) == 0;
}

/* Hard values for half: signed zero, the largest half, the overflow
 * threshold on both sides, ties (even and odd) in the normal and subnormal
 * ranges, the smallest subnormal and half of it, infinities and NaN. */
static const float hard_values[] = {
    0.0f, -0.0f, 1.0f, -1.0f, 1.0f / 3.0f, 0.1f, 65504.0f, 65519.99f, 65520.0f, -65520.0f,
    1e5f, 1e-3f, 6.103515625e-5f /* 2^-14 */, 6.0e-5f, 5.9604645e-8f /* 2^-24 */,
    2.98023224e-8f /* 2^-25: tie, rounds to 0 */, 8.94069672e-8f /* 1.5 * 2^-24: tie up */,
    1.00048828125f /* 1 + 2^-11: tie, rounds to even 1 */,
    1.00146484375f /* 1 + 3 * 2^-11: tie, rounds up */, 2049.0f, 2051.0f, 3.14159265f,
    INFINITY, -INFINITY, NAN, 1e-30f, -7.25e-6f, 12345.678f,
};
#define NHARD ((int)(sizeof hard_values / sizeof hard_values[0]))

static void test_half_reference(void)
{
    /* The reference itself, on values whose half is known by hand. */
    CHECK(ref_half_round(65504.0f) == 65504.0f && isinf(ref_half_round(65520.0f)) &&
              ref_half_round(65519.99f) == 65504.0f,
          "reference: overflow threshold");
    CHECK(ref_half_round(2.98023224e-8f) == 0.0f && ref_half_round(8.94069672e-8f) == 1.1920929e-7f,
          "reference: subnormal ties to even");
    CHECK(ref_half_round(1.00048828125f) == 1.0f && ref_half_round(1.00146484375f) == 1.001953125f,
          "reference: normal ties to even");
    CHECK(signbit(ref_half_round(-0.0f)) && ref_half_round(-0.0f) == 0.0f, "reference: -0");
#ifdef __FLT16_MANT_DIG__
    /* Cross-check against the compiler's binary16 on many values. */
    int bad = 0;
    for (int i = 0; i < 200000; i++) {
        uint32_t bits = (uint32_t)i * 2654435761u; /* spread over all floats */
        float f;
        memcpy(&f, &bits, sizeof f);
        if (!same_float(ref_half_round(f), (float)(_Float16)f))
            bad++;
    }
    for (int i = 0; i < NHARD; i++)
        bad += !same_float(ref_half_round(hard_values[i]), (float)(_Float16)hard_values[i]);
    CHECK(bad == 0, "reference half rounding disagrees with _Float16 on %d values", bad);
#endif
}

/* ------------------------------------------------------------------ PNG */

static void test_png(void)
{
    char path[4096];
    irid_err err;
    /* Every byte value appears in both channel layouts. */
    const int w = 23, h = 17;
    uint8_t rgb[23 * 17 * 3], rgba[23 * 17 * 4];
    for (int i = 0; i < w * h * 3; i++)
        rgb[i] = (uint8_t)(i * 7 + (i / 3));
    for (int i = 0; i < w * h * 4; i++)
        rgba[i] = (uint8_t)(255 - i * 13);
    rgb[0] = 0;
    rgb[1] = 255;
    for (int ch = 3; ch <= 4; ch++) {
        const uint8_t *src = ch == 3 ? rgb : rgba;
        ref_path_in(path, sizeof path, tmpdir, ch == 3 ? "rgb.png" : "rgba.png");
        if (!CHECK(irid_png_write(path, src, w, h, ch, &err) == 0, "PNG write: %s", err.msg))
            continue;
        irid_png_image img;
        if (!CHECK(irid_png_read(path, &img, &err) == 0, "PNG read: %s", err.msg))
            continue;
        CHECK(img.width == w && img.height == h && img.channels == ch,
              "PNG %d channels: read %d x %d x %d", ch, img.width, img.height, img.channels);
        CHECK(img.width == w && img.height == h && img.channels == ch &&
                  memcmp(img.pixels, src, (size_t)(w * h * ch)) == 0,
              "PNG %d channels: pixels identical", ch);
        CHECK(img.srgb_intent == 0, "PNG has an sRGB chunk, perceptual intent (%d)",
              img.srgb_intent);
        irid_png_free(&img);
    }
    /* A 1 x 1 image. */
    ref_path_in(path, sizeof path, tmpdir, "one.png");
    const uint8_t px[3] = {1, 128, 254};
    irid_png_image one;
    CHECK(irid_png_write(path, px, 1, 1, 3, &err) == 0 && irid_png_read(path, &one, &err) == 0 &&
              one.width == 1 && memcmp(one.pixels, px, 3) == 0,
          "1 x 1 PNG round trip");
    irid_png_free(&one);
    CHECK(ref_count_temporaries(tmpdir) == 0, "no temporary files left after PNG writes");

    /* Bad arguments. */
    CHECK(irid_png_write(path, px, 0, 1, 3, &err) == -1 && strstr(err.msg, path), "0 width refused");
    CHECK(irid_png_write(path, px, 1, 1, 2, &err) == -1 && strstr(err.msg, "channels"),
          "2 channels refused: %s", err.msg);

    /* A missing directory: an error naming the path, no file, no directory. */
    char missing[4096], missing_dir[4096];
    ref_path_in(missing_dir, sizeof missing_dir, tmpdir, "no-such-dir");
    ref_path_in(missing, sizeof missing, tmpdir, "no-such-dir/out.png");
    CHECK(irid_png_write(missing, rgb, w, h, 3, &err) == -1, "PNG write into a missing directory fails");
    CHECK(strstr(err.msg, missing) != NULL, "message names the path: %s", err.msg);
    CHECK(!ref_file_exists(missing) && !ref_file_exists(missing_dir), "nothing created for the failed write");

    /* A regular file in place of the directory (fails even for root). */
    const char keep[] = "precious bytes\n";
    char keepf[4096], under[4096];
    ref_path_in(keepf, sizeof keepf, tmpdir, "keep.txt");
    write_bytes(keepf, keep, sizeof keep - 1);
    snprintf(under, sizeof under, "%s/out.png", keepf);
    CHECK(irid_png_write(under, rgb, w, h, 3, &err) == -1 && strstr(err.msg, under),
          "PNG write below a regular file fails: %s", err.msg);
    CHECK(file_is(keepf, keep, sizeof keep - 1), "the regular file is untouched");

    /* The target is a directory: the rename fails after the temporary file
     * was written; the temporary must be gone. */
    char dirtarget[4096], inside[4096];
    ref_path_in(dirtarget, sizeof dirtarget, tmpdir, "target.png");
    mkdir(dirtarget, 0755);
    snprintf(inside, sizeof inside, "%s/x", dirtarget);
    write_bytes(inside, "x", 1);
    CHECK(irid_png_write(dirtarget, rgb, w, h, 3, &err) == -1 && strstr(err.msg, dirtarget),
          "PNG write over a directory fails: %s", err.msg);
    CHECK(ref_count_temporaries(tmpdir) == 0, "no temporary file left after a failed rename");

    /* A read-only directory leaves the existing target untouched. */
    if (permissions_apply()) {
        char rodir[4096], rofile[4096];
        ref_path_in(rodir, sizeof rodir, tmpdir, "ro");
        mkdir(rodir, 0755);
        snprintf(rofile, sizeof rofile, "%s/old.png", rodir);
        write_bytes(rofile, keep, sizeof keep - 1);
        chmod(rodir, 0555);
        CHECK(irid_png_write(rofile, rgb, w, h, 3, &err) == -1 && strstr(err.msg, rofile),
              "PNG write into a read-only directory fails: %s", err.msg);
        CHECK(file_is(rofile, keep, sizeof keep - 1), "existing PNG target untouched");
        chmod(rodir, 0755);
    } else {
        printf("note: running as root, read-only directory case not applicable\n");
    }

    /* Reading bad files. */
    irid_png_image bad;
    CHECK(irid_png_read(keepf, &bad, &err) == -1 && strstr(err.msg, keepf) &&
              strstr(err.msg, "not a PNG"),
          "a text file is not a PNG: %s", err.msg);
    ref_path_in(path, sizeof path, tmpdir, "trunc.png");
    irid_png_write(path, rgb, w, h, 3, &err);
    truncate_file(path, 0.5);
    CHECK(irid_png_read(path, &bad, &err) == -1 && strstr(err.msg, path) && bad.pixels == NULL,
          "a truncated PNG fails cleanly: %s", err.msg);
    CHECK(irid_png_read(missing, &bad, &err) == -1 && strstr(err.msg, missing), "missing PNG");
}

/* ------------------------------------------------------------------ EXR */

/* A test image: hard values first, then a smooth ramp with negatives. */
static void fill_rgba(float *rgba, size_t npix)
{
    for (size_t i = 0; i < npix * 4; i++)
        rgba[i] = i < (size_t)NHARD ? hard_values[i] : (float)sin(0.37 * (double)i) * 3.0f * (float)(i % 97);
}

static int boxes_equal(const irid_exr_box *a, const irid_exr_box *b)
{
    return a->min_x == b->min_x && a->min_y == b->min_y && a->max_x == b->max_x &&
           a->max_y == b->max_y;
}

static void check_rgba_round_trip(const char *name, irid_exr_box display, irid_exr_box data)
{
    char path[4096];
    irid_err err;
    ref_path_in(path, sizeof path, tmpdir, name);
    size_t npix = (size_t)irid_exr_box_width(&data) * (size_t)irid_exr_box_height(&data);
    float *rgba = malloc(sizeof *rgba * npix * 4);
    fill_rgba(rgba, npix);
    if (CHECK(irid_exr_write_rgba_half(path, &display, &data, rgba, &err) == 0, "%s: %s", name,
              err.msg)) {
        float *back = NULL;
        irid_exr_box d2, w2;
        if (CHECK(irid_exr_read_rgba(path, &back, &d2, &w2, &err) == 0, "%s: read: %s", name,
                  err.msg)) {
            CHECK(boxes_equal(&d2, &display) && boxes_equal(&w2, &data),
                  "%s: windows preserved: display (%d,%d)-(%d,%d) data (%d,%d)-(%d,%d)", name,
                  d2.min_x, d2.min_y, d2.max_x, d2.max_y, w2.min_x, w2.min_y, w2.max_x, w2.max_y);
            int bad = 0;
            for (size_t i = 0; i < npix * 4; i++) {
                if (!same_float(back[i], ref_half_round(rgba[i]))) {
                    if (bad++ < 5)
                        CHECK(0, "%s: value %zu: wrote %.9g, read %.9g, half-rounded %.9g", name,
                              i, rgba[i], back[i], ref_half_round(rgba[i]));
                }
            }
            CHECK(bad == 0, "%s: %d of %zu half values differ from the host rounding", name, bad,
                  npix * 4);
            free(back);
        }
    }
    free(rgba);
}

/* Inspect a file with OpenEXRCore directly, independently of our reader. */
static void check_header_direct(const char *path)
{
    exr_context_t ctx = NULL;
    if (!CHECK(exr_start_read(&ctx, path, NULL) == EXR_ERR_SUCCESS, "OpenEXRCore opens %s", path))
        return;
    exr_compression_t comp = EXR_COMPRESSION_NONE;
    exr_storage_t st = EXR_STORAGE_TILED;
    exr_get_compression(ctx, 0, &comp);
    exr_get_storage(ctx, 0, &st);
    CHECK(comp == EXR_COMPRESSION_ZIP && st == EXR_STORAGE_SCANLINE, "ZIP scanline (%d, %d)",
          (int)comp, (int)st);
    exr_attr_chromaticities_t ch;
    CHECK(exr_attr_get_chromaticities(ctx, 0, "chromaticities", &ch) == EXR_ERR_SUCCESS &&
              ch.red_x == 0.64f && ch.green_y == 0.60f && ch.white_x == 0.3127f,
          "sRGB chromaticities attribute");
    const exr_attr_chlist_t *cl = NULL;
    exr_get_channels(ctx, 0, &cl);
    CHECK(cl && cl->num_channels == 4 && cl->entries[0].pixel_type == EXR_PIXEL_HALF &&
              strcmp(cl->entries[0].name.str, "A") == 0,
          "half channels A B G R");
    exr_finish(&ctx);
}

static void test_exr_rgba(void)
{
    /* Full image with a partial last ZIP chunk (23 rows = 16 + 7). */
    check_rgba_round_trip("full.exr", irid_exr_box_size(37, 23), irid_exr_box_size(37, 23));
    /* A crop window inside the display window, like a tile. */
    irid_exr_box crop = {10, 20, 41, 36};
    check_rgba_round_trip("crop.exr", irid_exr_box_size(100, 80), crop);
    /* Overscan: the data window reaches outside, with negative origin. */
    irid_exr_box over = {-5, -3, 20, 10};
    check_rgba_round_trip("overscan.exr", irid_exr_box_size(16, 8), over);
    /* One pixel. */
    irid_exr_box px = {7, 9, 7, 9};
    check_rgba_round_trip("pixel.exr", irid_exr_box_size(16, 16), px);
    char path[4096];
    ref_path_in(path, sizeof path, tmpdir, "full.exr");
    check_header_direct(path);
    CHECK(ref_count_temporaries(tmpdir) == 0, "no temporary files left after EXR writes");
}

static void test_exr_channels(void)
{
    char path[4096];
    irid_err err;
    ref_path_in(path, sizeof path, tmpdir, "spectral.exr");
    const int w = 9, h = 19, nspec = 5;
    const int npix = w * h;
    irid_exr_box data = {3, 4, 3 + w - 1, 4 + h - 1};
    irid_exr_header hdr = {irid_exr_box_size(20, 30), data, 0, NULL, 0};
    const irid_exr_attr attrs[2] = {{"spectralLayoutVersion", "1.0"},
                                    {"emissiveUnits", "W.m^-2.sr^-1"}};
    hdr.attrs = attrs;
    hdr.nattrs = 2;

    /* Five spectral float channels given in decreasing wavelength (the
     * file sorts them), a half channel and a long-named float channel. */
    char names[7][300];
    float *planes[7];
    irid_exr_channel ch[7];
    for (int c = 0; c < 7; c++) {
        planes[c] = malloc(sizeof(float) * (size_t)npix);
        for (int i = 0; i < npix; i++) {
            uint32_t bits = (uint32_t)(c * 1000003 + i) * 2654435761u;
            float f;
            memcpy(&f, &bits, sizeof f);
            planes[c][i] = isfinite(f) ? f : (float)i; /* arbitrary bit patterns */
        }
        ch[c].data = planes[c];
        ch[c].type = IRID_EXR_FLOAT;
        ch[c].name = names[c];
    }
    for (int c = 0; c < nspec; c++)
        CHECK(irid_exr_spectral_channel_name(0, 700.0 - 75.0 * c, names[c], sizeof names[c], &err) == 0,
              "spectral name");
    snprintf(names[5], sizeof names[5], "Y");
    ch[5].type = IRID_EXR_HALF;
    for (int i = 0; i < npix; i++)
        planes[5][i] = (float)i * 0.1f - 3.0f;
    memset(names[6], 'L', 40);
    names[6][40] = '\0'; /* over 31 bytes: needs EXR long names */

    if (CHECK(irid_exr_write(path, &hdr, ch, 7, &err) == 0, "named channels: %s", err.msg)) {
        irid_exr_image img;
        if (CHECK(irid_exr_read(path, &img, &err) == 0, "read named channels: %s", err.msg)) {
            CHECK(img.nchannels == 7 && boxes_equal(&img.data, &data) &&
                      boxes_equal(&img.display, &hdr.display),
                  "7 channels, windows preserved");
            for (int i = 1; i < img.nchannels; i++)
                CHECK(strcmp(img.names[i - 1], img.names[i]) < 0, "channels sorted by name");
            for (int c = 0; c < 7; c++) {
                const float *got = irid_exr_channel_data(&img, names[c]);
                if (!CHECK(got != NULL, "channel '%s' read back", names[c]))
                    continue;
                int bad = 0;
                for (int i = 0; i < npix; i++) {
                    float want = ch[c].type == IRID_EXR_HALF ? ref_half_round(planes[c][i])
                                                             : planes[c][i];
                    bad += !same_float(got[i], want);
                }
                CHECK(bad == 0, "channel '%s': %d values differ", names[c], bad);
            }
            int found = 0;
            for (int c = 0; c < img.nchannels; c++) {
                int stokes;
                double lambda;
                if (irid_exr_parse_spectral_channel(img.names[c], &stokes, &lambda)) {
                    found++;
                    CHECK(stokes == 0 && fmod(700.0 - lambda, 75.0) == 0.0 &&
                              img.types[c] == IRID_EXR_FLOAT,
                          "spectral channel %s -> S%d %.6f nm", img.names[c], stokes, lambda);
                }
            }
            CHECK(found == nspec, "%d spectral channels recognised", found);
            irid_exr_image_free(&img);
        }
        /* The string attributes, through OpenEXRCore directly. */
        exr_context_t ctx = NULL;
        if (CHECK(exr_start_read(&ctx, path, NULL) == EXR_ERR_SUCCESS, "reopen")) {
            const char *v = NULL;
            int32_t len = 0;
            CHECK(exr_attr_get_string(ctx, 0, "emissiveUnits", &len, &v) == EXR_ERR_SUCCESS && v &&
                      strcmp(v, "W.m^-2.sr^-1") == 0,
                  "emissiveUnits attribute");
            CHECK(exr_attr_get_string(ctx, 0, "spectralLayoutVersion", &len, &v) == EXR_ERR_SUCCESS &&
                      v && strcmp(v, "1.0") == 0,
                  "spectralLayoutVersion attribute");
            exr_attr_chromaticities_t chroma;
            CHECK(exr_attr_get_chromaticities(ctx, 0, "chromaticities", &chroma) != EXR_ERR_SUCCESS,
                  "no chromaticities unless asked");
            exr_finish(&ctx);
        }
    }
    /* An RGB file without alpha reads with A = 1; without R it is refused. */
    ref_path_in(path, sizeof path, tmpdir, "rgb.exr");
    irid_exr_header h2 = {irid_exr_box_size(w, h), irid_exr_box_size(w, h), 1, NULL, 0};
    irid_exr_channel rgb[3] = {{"R", IRID_EXR_FLOAT, planes[0]},
                               {"G", IRID_EXR_FLOAT, planes[1]},
                               {"B", IRID_EXR_HALF, planes[5]}};
    float *back = NULL;
    if (CHECK(irid_exr_write(path, &h2, rgb, 3, &err) == 0, "RGB write: %s", err.msg) &&
        CHECK(irid_exr_read_rgba(path, &back, NULL, NULL, &err) == 0, "RGB read: %s", err.msg)) {
        CHECK(same_float(back[0], planes[0][0]) && same_float(back[4 * 5 + 1], planes[1][5]) &&
                  same_float(back[4 * 7 + 2], ref_half_round(planes[5][7])) && back[3] == 1.0f &&
                  back[4 * (npix - 1) + 3] == 1.0f,
              "RGB read as RGBA with A = 1");
        free(back);
    }
    ref_path_in(path, sizeof path, tmpdir, "spectral.exr");
    CHECK(irid_exr_read_rgba(path, &back, NULL, NULL, &err) == -1 && strstr(err.msg, "'R'") &&
              strstr(err.msg, path) && back == NULL,
          "no R channel: %s", err.msg);

    /* Bad channel sets are refused before anything is written. */
    char bad_path[4096];
    ref_path_in(bad_path, sizeof bad_path, tmpdir, "bad.exr");
    irid_exr_channel dup[2] = {{"R", IRID_EXR_HALF, planes[0]}, {"R", IRID_EXR_FLOAT, planes[1]}};
    CHECK(irid_exr_write(bad_path, &h2, dup, 2, &err) == -1 && strstr(err.msg, "twice") &&
              !ref_file_exists(bad_path),
          "duplicate channel refused: %s", err.msg);
    irid_exr_channel uint_ch[1] = {{"R", IRID_EXR_UINT, planes[0]}};
    CHECK(irid_exr_write(bad_path, &h2, uint_ch, 1, &err) == -1, "uint channel refused");
    irid_exr_header empty = {irid_exr_box_size(4, 4), {5, 5, 4, 4}, 0, NULL, 0};
    CHECK(irid_exr_write(bad_path, &empty, rgb, 3, &err) == -1 && strstr(err.msg, "empty data"),
          "empty data window refused: %s", err.msg);

    for (int c = 0; c < 7; c++)
        free(planes[c]);
}

static void test_spectral_names(void)
{
    char name[64];
    irid_err err;
    CHECK(irid_exr_spectral_channel_name(0, 550.0, name, sizeof name, &err) == 0 &&
              strcmp(name, "S0.550,000000nm") == 0,
          "S0 at 550 nm is '%s'", name);
    CHECK(irid_exr_spectral_channel_name(3, 412.3456789, name, sizeof name, &err) == 0 &&
              strcmp(name, "S3.412,345679nm") == 0,
          "S3 at 412.3456789 nm is '%s'", name);
    CHECK(irid_exr_spectral_channel_name(4, 550.0, name, sizeof name, &err) == -1, "S4 refused");
    CHECK(irid_exr_spectral_channel_name(0, -1.0, name, sizeof name, &err) == -1, "negative refused");
    CHECK(irid_exr_spectral_channel_name(0, 550.0, name, 8, &err) == -1, "short buffer refused");
    int s;
    double l;
    CHECK(irid_exr_parse_spectral_channel("S1.632,800000nm", &s, &l) && s == 1 && l == 632.8,
          "parse S1.632,800000nm");
    CHECK(irid_exr_parse_spectral_channel("S0.500nm", &s, &l) && l == 500.0, "parse integer nm");
    static const char *const not_spectral[] = {"R", "S4.500nm", "S0.nm", "S0.500", "S0.500,0um",
                                               "S0.5.0nm", "T.500nm", "S0.-500nm", ""};
    for (int i = 0; i < 9; i++)
        CHECK(!irid_exr_parse_spectral_channel(not_spectral[i], &s, &l), "'%s' is not spectral",
              not_spectral[i]);
}

/* A tiled file (as other tools write environment maps), made here with
 * OpenEXRCore directly: 2 x 2 tiles of 16 x 16 over a 27 x 20 image. */
static int write_tiled(const char *path, int w, int h, const float *plane)
{
    exr_context_t ctx = NULL;
    int part = 0, ok = 1;
    ok &= exr_start_write(&ctx, path, EXR_WRITE_FILE_DIRECTLY, NULL) == EXR_ERR_SUCCESS;
    if (!ok)
        return -1;
    ok &= exr_add_part(ctx, NULL, EXR_STORAGE_TILED, &part) == EXR_ERR_SUCCESS;
    ok &= exr_initialize_required_attr_simple(ctx, part, w, h, EXR_COMPRESSION_ZIP) ==
          EXR_ERR_SUCCESS;
    ok &= exr_set_tile_descriptor(ctx, part, 16, 16, EXR_TILE_ONE_LEVEL, EXR_TILE_ROUND_DOWN) ==
          EXR_ERR_SUCCESS;
    ok &= exr_add_channel(ctx, part, "Y", EXR_PIXEL_FLOAT, EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1) ==
          EXR_ERR_SUCCESS;
    ok &= exr_write_header(ctx) == EXR_ERR_SUCCESS;
    exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
    int first = 1;
    for (int ty = 0; ok && ty * 16 < h; ty++) {
        for (int tx = 0; ok && tx * 16 < w; tx++) {
            exr_chunk_info_t ci;
            ok &= exr_write_tile_chunk_info(ctx, part, tx, ty, 0, 0, &ci) == EXR_ERR_SUCCESS;
            ok &= (first ? exr_encoding_initialize(ctx, part, &ci, &enc)
                         : exr_encoding_update(ctx, part, &ci, &enc)) == EXR_ERR_SUCCESS;
            if (!ok)
                break;
            /* The default packer reads planar, contiguous blocks: copy the tile. */
            static float tile[16 * 16];
            for (int y = 0; y < ci.height; y++)
                for (int x = 0; x < ci.width; x++)
                    tile[y * ci.width + x] = plane[(ty * 16 + y) * w + tx * 16 + x];
            enc.channels[0].user_data_type = EXR_PIXEL_FLOAT;
            enc.channels[0].user_bytes_per_element = 4;
            enc.channels[0].user_pixel_stride = 4;
            enc.channels[0].user_line_stride = 4 * ci.width;
            enc.channels[0].encode_from_ptr = (const uint8_t *)tile;
            if (first)
                ok &= exr_encoding_choose_default_routines(ctx, part, &enc) == EXR_ERR_SUCCESS;
            ok &= exr_encoding_run(ctx, part, &enc) == EXR_ERR_SUCCESS;
            first = 0;
        }
    }
    if (!first)
        exr_encoding_destroy(ctx, &enc);
    ok &= exr_finish(&ctx) == EXR_ERR_SUCCESS;
    return ok ? 0 : -1;
}

static void test_exr_tiled(void)
{
    char path[4096];
    irid_err err;
    ref_path_in(path, sizeof path, tmpdir, "tiled.exr");
    const int w = 27, h = 20;
    float plane[27 * 20];
    for (int i = 0; i < w * h; i++)
        plane[i] = (float)i * 0.25f - 17.0f;
    if (!CHECK(write_tiled(path, w, h, plane) == 0, "OpenEXRCore wrote a tiled file"))
        return;
    irid_exr_image img;
    if (CHECK(irid_exr_read(path, &img, &err) == 0, "tiled read: %s", err.msg)) {
        const float *y = irid_exr_channel_data(&img, "Y");
        int bad = 0;
        for (int i = 0; y && i < w * h; i++)
            bad += !same_float(y[i], plane[i]);
        CHECK(y && img.width == w && img.height == h && bad == 0,
              "tiled image read exactly (%d values differ)", bad);
        irid_exr_image_free(&img);
    }
}

/* A UINT channel (object ids, say), written with OpenEXRCore directly, reads
 * back converted to float (exact below 2^24, rounded above). */
static void test_exr_uint(void)
{
    char path[4096];
    irid_err err;
    ref_path_in(path, sizeof path, tmpdir, "uint.exr");
    static const uint32_t ids[8] = {0, 1, 2, 3, 16777216u, 16777217u, 123456u, 4294967295u};
    exr_context_t ctx = NULL;
    int part = 0, ok = 1;
    if (!CHECK(exr_start_write(&ctx, path, EXR_WRITE_FILE_DIRECTLY, NULL) == EXR_ERR_SUCCESS,
               "start a UINT file"))
        return;
    ok &= exr_add_part(ctx, NULL, EXR_STORAGE_SCANLINE, &part) == EXR_ERR_SUCCESS;
    ok &= exr_initialize_required_attr_simple(ctx, part, 4, 2, EXR_COMPRESSION_ZIP) ==
          EXR_ERR_SUCCESS;
    ok &= exr_add_channel(ctx, part, "id", EXR_PIXEL_UINT, EXR_PERCEPTUALLY_LINEAR, 1, 1) ==
          EXR_ERR_SUCCESS;
    ok &= exr_write_header(ctx) == EXR_ERR_SUCCESS;
    exr_chunk_info_t ci;
    exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
    ok &= exr_write_scanline_chunk_info(ctx, part, 0, &ci) == EXR_ERR_SUCCESS;
    ok &= ok && exr_encoding_initialize(ctx, part, &ci, &enc) == EXR_ERR_SUCCESS;
    if (ok) {
        enc.channels[0].user_data_type = EXR_PIXEL_UINT;
        enc.channels[0].user_bytes_per_element = 4;
        enc.channels[0].user_pixel_stride = 4;
        enc.channels[0].user_line_stride = 16;
        enc.channels[0].encode_from_ptr = (const uint8_t *)ids;
        ok &= exr_encoding_choose_default_routines(ctx, part, &enc) == EXR_ERR_SUCCESS;
        ok &= exr_encoding_run(ctx, part, &enc) == EXR_ERR_SUCCESS;
        exr_encoding_destroy(ctx, &enc);
    }
    ok &= exr_finish(&ctx) == EXR_ERR_SUCCESS;
    if (!CHECK(ok, "OpenEXRCore wrote a UINT file"))
        return;
    irid_exr_image img;
    if (CHECK(irid_exr_read(path, &img, &err) == 0, "UINT read: %s", err.msg)) {
        const float *id = irid_exr_channel_data(&img, "id");
        int bad = 0;
        for (int i = 0; id && i < 8; i++)
            bad += id[i] != (float)ids[i];
        CHECK(id && img.types[0] == IRID_EXR_UINT && bad == 0,
              "UINT channel read as float (%d values differ)", bad);
        irid_exr_image_free(&img);
    }
}

static void test_exr_failures(void)
{
    char path[4096], missing[4096], missing_dir[4096];
    irid_err err;
    float rgba[4 * 4 * 4];
    fill_rgba(rgba, 16);
    irid_exr_box b = irid_exr_box_size(4, 4);

    /* A missing directory. */
    ref_path_in(missing_dir, sizeof missing_dir, tmpdir, "absent");
    ref_path_in(missing, sizeof missing, tmpdir, "absent/out.exr");
    CHECK(irid_exr_write_rgba_half(missing, &b, &b, rgba, &err) == -1 && strstr(err.msg, missing),
          "EXR write into a missing directory: %s", err.msg);
    CHECK(!ref_file_exists(missing) && !ref_file_exists(missing_dir), "nothing created");

    /* OpenEXR itself fails after the temporary file exists (an attribute
     * that clashes with a standard one of another type): the error carries
     * OpenEXR's code name, the old file is untouched, no temporary remains. */
    const char old[] = "an older render\n";
    ref_path_in(path, sizeof path, tmpdir, "existing.exr");
    write_bytes(path, old, sizeof old - 1);
    irid_exr_attr clash = {"compression", "none"};
    irid_exr_header hdr = {b, b, 0, &clash, 1};
    irid_exr_channel y = {"Y", IRID_EXR_HALF, rgba};
    CHECK(irid_exr_write(path, &hdr, &y, 1, &err) == -1 && strstr(err.msg, path) &&
              strstr(err.msg, "EXR_ERR_"),
          "OpenEXR failure reported with its code: %s", err.msg);
    CHECK(file_is(path, old, sizeof old - 1), "existing EXR target untouched");
    CHECK(ref_count_temporaries(tmpdir) == 0, "no temporary file left after an OpenEXR failure");

    /* Below a regular file, and over a directory. */
    char under[4200];
    snprintf(under, sizeof under, "%s/x.exr", path);
    CHECK(irid_exr_write_rgba_half(under, &b, &b, rgba, &err) == -1 && strstr(err.msg, under),
          "EXR below a regular file: %s", err.msg);
    CHECK(file_is(path, old, sizeof old - 1), "the regular file is untouched");
    char dirtarget[4096], inside[4200];
    ref_path_in(dirtarget, sizeof dirtarget, tmpdir, "dir.exr");
    mkdir(dirtarget, 0755);
    snprintf(inside, sizeof inside, "%s/keep", dirtarget);
    write_bytes(inside, "k", 1);
    CHECK(irid_exr_write_rgba_half(dirtarget, &b, &b, rgba, &err) == -1 &&
              strstr(err.msg, dirtarget),
          "EXR over a directory: %s", err.msg);
    CHECK(ref_count_temporaries(tmpdir) == 0, "no temporary file left after a failed rename");

    /* A read-only directory. */
    if (permissions_apply()) {
        char rodir[4096], rofile[4200];
        ref_path_in(rodir, sizeof rodir, tmpdir, "ro-exr");
        mkdir(rodir, 0755);
        snprintf(rofile, sizeof rofile, "%s/old.exr", rodir);
        write_bytes(rofile, old, sizeof old - 1);
        chmod(rodir, 0555);
        CHECK(irid_exr_write_rgba_half(rofile, &b, &b, rgba, &err) == -1 && strstr(err.msg, rofile),
              "EXR into a read-only directory: %s", err.msg);
        CHECK(file_is(rofile, old, sizeof old - 1), "existing EXR in a read-only directory untouched");
        chmod(rodir, 0755);
    }

    /* Reading: a missing file, a text file, a truncated file. */
    irid_exr_image img;
    CHECK(irid_exr_read(missing, &img, &err) == -1 && strstr(err.msg, missing) &&
              strstr(err.msg, "cannot open"),
          "missing EXR: %s", err.msg);
    CHECK(irid_exr_read(path, &img, &err) == -1 && strstr(err.msg, path) && strstr(err.msg, "EXR_ERR_"),
          "a text file is not EXR: %s", err.msg);
    ref_path_in(path, sizeof path, tmpdir, "trunc.exr");
    size_t n = 64 * 64;
    float *big = malloc(sizeof *big * n * 4);
    fill_rgba(big, n);
    irid_exr_box bb = irid_exr_box_size(64, 64);
    irid_exr_write_rgba_half(path, &bb, &bb, big, &err);
    free(big);
    truncate_file(path, 0.6);
    CHECK(irid_exr_read(path, &img, &err) == -1 && strstr(err.msg, path) && img.planes == NULL,
          "a truncated EXR fails cleanly: %s", err.msg);
}

int main(void)
{
    if (!mkdtemp(tmpdir)) {
        fprintf(stderr, "FAIL: cannot create a scratch directory: %s\n", strerror(errno));
        return 1;
    }
    test_half_reference();
    test_png();
    test_exr_rgba();
    test_exr_channels();
    test_spectral_names();
    test_exr_tiled();
    test_exr_uint();
    test_exr_failures();
    remove_tree(tmpdir, 2);
    return th_finish("test_images");
}
