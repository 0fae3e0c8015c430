/* irid: image_exr.c -- EXR files through the OpenEXRCore C API. */
#define _POSIX_C_SOURCE 200809L
#include "io/image_exr.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <openexr.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "base/fileutil.h"

/* Longest channel name EXR allows (with long-name support on); names over
 * 31 bytes need that flag, which readers from OpenEXR 1.7 on understand. */
#define EXR_NAME_MAX 255
#define EXR_SHORT_NAME_MAX 31

irid_exr_box irid_exr_box_size(int width, int height)
{
    irid_exr_box b = {0, 0, width - 1, height - 1};
    return b;
}

int irid_exr_box_width(const irid_exr_box *b)
{
    return b->max_x - b->min_x + 1;
}

int irid_exr_box_height(const irid_exr_box *b)
{
    return b->max_y - b->min_y + 1;
}

/* --------------------------------------------------------------- streams */

/* We give OpenEXR our own file I/O, so that its user-data pointer is ours:
 * the error handler then reaches this struct and keeps the library's
 * message for the irid_err (instead of the default handler printing to
 * stderr), and we own the temporary file of an atomic write. */
typedef struct exr_stream {
    int fd;
    const char *path; /* as the caller named it, for messages */
    char msg[1024];   /* latest message from OpenEXR's error handler */
} exr_stream;

static int64_t stream_size(exr_const_context_t ctxt, void *ud);

/* The stream of the read or write in progress on this thread.  The error
 * handler finds it here, not through exr_get_user_data: OpenEXRCore calls
 * the handler from inside calls that hold the context's lock (a failed
 * write callback during exr_write_header or exr_encoding_run), and
 * exr_get_user_data takes that lock again, which deadlocked. */
static _Thread_local exr_stream *current_stream;

long long irid_exr_test_fail_after_bytes = -1;

static void on_exr_error(exr_const_context_t ctxt, exr_result_t code, const char *msg)
{
    (void)ctxt;
    exr_stream *s = current_stream;
    if (!s)
        return;
    snprintf(s->msg, sizeof s->msg, "%s", msg ? msg : exr_get_default_error_message(code));
}

static int64_t stream_read(exr_const_context_t ctxt, void *ud, void *buffer, uint64_t sz,
                           uint64_t offset, exr_stream_error_func_ptr_t error_cb)
{
    exr_stream *s = ud;
    uint8_t *p = buffer;
    uint64_t done = 0;
    while (done < sz) {
        ssize_t n = pread(s->fd, p + done, (size_t)(sz - done), (off_t)(offset + done));
        if (n < 0) {
            if (errno == EINTR)
                continue;
            error_cb(ctxt, EXR_ERR_READ_IO, "read of %llu bytes at offset %llu failed: %s",
                     (unsigned long long)sz, (unsigned long long)offset, strerror(errno));
            return -1;
        }
        if (n == 0) /* end of file: a short read, which the library judges */
            break;
        done += (uint64_t)n;
    }
    return (int64_t)done;
}

static int64_t stream_size(exr_const_context_t ctxt, void *ud)
{
    (void)ctxt;
    exr_stream *s = ud;
    struct stat st;
    if (fstat(s->fd, &st) != 0)
        return -1; /* unknown size: the library skips its size checks */
    return (int64_t)st.st_size;
}

static int64_t stream_write(exr_const_context_t ctxt, void *ud, const void *buffer, uint64_t sz,
                            uint64_t offset, exr_stream_error_func_ptr_t error_cb)
{
    exr_stream *s = ud;
    const uint8_t *p = buffer;
    uint64_t done = 0;
    while (done < sz) {
        if (irid_exr_test_fail_after_bytes >= 0 &&
            (long long)(offset + done) >= irid_exr_test_fail_after_bytes) {
            error_cb(ctxt, EXR_ERR_WRITE_IO, "write of %llu bytes at offset %llu failed: %s",
                     (unsigned long long)sz, (unsigned long long)offset, strerror(ENOSPC));
            return -1;
        }
        ssize_t n = pwrite(s->fd, p + done, (size_t)(sz - done), (off_t)(offset + done));
        if (n < 0) {
            if (errno == EINTR)
                continue;
            error_cb(ctxt, EXR_ERR_WRITE_IO, "write of %llu bytes at offset %llu failed: %s",
                     (unsigned long long)sz, (unsigned long long)offset, strerror(errno));
            return -1;
        }
        done += (uint64_t)n;
    }
    return (int64_t)done;
}

static exr_context_initializer_t stream_initializer(exr_stream *s)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = on_exr_error;
    init.user_data = s;
    init.read_fn = stream_read;
    init.size_fn = stream_size;
    init.write_fn = stream_write;
    return init;
}

/* Report a failed OpenEXR call: the path, what we were doing, the
 * library's own message when it gave one, the code's name and meaning. */
static int exr_fail(exr_stream *s, exr_result_t rc, const char *what, irid_err *err)
{
    if (s->msg[0])
        return irid_fail(err, "%s: %s: %s [%s: %s]", s->path, what, s->msg,
                         exr_get_error_code_as_string(rc), exr_get_default_error_message(rc));
    return irid_fail(err, "%s: %s: %s [%s]", s->path, what, exr_get_default_error_message(rc),
                     exr_get_error_code_as_string(rc));
}

/* Every OpenEXR call goes through this: clear the last message, call, and
 * on failure report and jump to the function's clean-up. */
#define EXR_TRY(stream, call, what)                                                               \
    do {                                                                                          \
        (stream)->msg[0] = '\0';                                                                  \
        exr_result_t rc_ = (call);                                                                \
        if (rc_ != EXR_ERR_SUCCESS) {                                                             \
            exr_fail((stream), rc_, (what), err);                                                 \
            goto fail;                                                                            \
        }                                                                                         \
    } while (0)

/* ---------------------------------------------------------------- writing */

static int check_box(const char *path, const char *which, const irid_exr_box *b, irid_err *err)
{
    long long w = (long long)b->max_x - b->min_x + 1, h = (long long)b->max_y - b->min_y + 1;
    if (w < 1 || h < 1)
        return irid_fail(err, "%s: empty %s window (%d,%d)-(%d,%d)", path, which, b->min_x,
                         b->min_y, b->max_x, b->max_y);
    if (w > INT32_MAX || h > INT32_MAX || (unsigned long long)(w * h) > SIZE_MAX / 16)
        return irid_fail(err, "%s: %s window (%d,%d)-(%d,%d) is too large", path, which, b->min_x,
                         b->min_y, b->max_x, b->max_y);
    return 0;
}

static int check_channels(const char *path, const irid_exr_channel *ch, int n, int *long_names,
                          irid_err *err)
{
    if (n < 1 || n > INT16_MAX)
        return irid_fail(err, "%s: cannot write %d channels", path, n);
    *long_names = 0;
    for (int i = 0; i < n; i++) {
        size_t len = ch[i].name ? strlen(ch[i].name) : 0;
        if (len == 0)
            return irid_fail(err, "%s: channel %d has no name", path, i);
        if (len > EXR_NAME_MAX)
            return irid_fail(err, "%s: channel name '%.40s...' is longer than %d bytes", path,
                             ch[i].name, EXR_NAME_MAX);
        if (len > EXR_SHORT_NAME_MAX)
            *long_names = 1;
        if (ch[i].type != IRID_EXR_HALF && ch[i].type != IRID_EXR_FLOAT)
            return irid_fail(err, "%s: channel '%s': only half and float channels can be written",
                             path, ch[i].name);
        if (!ch[i].data)
            return irid_fail(err, "%s: channel '%s' has no data", path, ch[i].name);
        for (int j = 0; j < i; j++)
            if (strcmp(ch[i].name, ch[j].name) == 0)
                return irid_fail(err, "%s: channel '%s' is given twice", path, ch[i].name);
    }
    return 0;
}

static exr_attr_box2i_t to_box2i(const irid_exr_box *b)
{
    exr_attr_box2i_t r;
    r.min.x = b->min_x;
    r.min.y = b->min_y;
    r.max.x = b->max_x;
    r.max.y = b->max_y;
    return r;
}

/* Linear sRGB: the Rec. 709 primaries with the D65 white (IEC 61966-2-1). */
static const exr_attr_chromaticities_t srgb_chromaticities = {0.64f, 0.33f, 0.30f, 0.60f,
                                                              0.15f, 0.06f, 0.3127f, 0.3290f};

int irid_exr_write(const char *path, const irid_exr_header *hdr, const irid_exr_channel *channels,
                   int nchannels, irid_err *err)
{
    int long_names = 0;
    if (!hdr)
        return irid_fail(err, "%s: no EXR header given", path);
    if (check_box(path, "display", &hdr->display, err) != 0 ||
        check_box(path, "data", &hdr->data, err) != 0 ||
        check_channels(path, channels, nchannels, &long_names, err) != 0)
        return -1;
    for (int i = 0; i < hdr->nattrs; i++)
        if (!hdr->attrs[i].name || !hdr->attrs[i].name[0] || !hdr->attrs[i].value)
            return irid_fail(err, "%s: attribute %d needs a name and a value", path, i);

    const int width = irid_exr_box_width(&hdr->data);
    char tmp[4096];
    exr_stream s = {-1, path, {0}};
    s.fd = irid_temp_open(path, tmp, sizeof tmp, err);
    if (s.fd < 0)
        return -1;

    exr_context_initializer_t init = stream_initializer(&s);
    exr_stream *outer = current_stream;
    current_stream = &s;
    exr_context_t ctx = NULL;
    exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
    int have_enc = 0, part = 0;
    int *source = NULL; /* file channel index -> index in `channels` */

    EXR_TRY(&s, exr_start_write(&ctx, path, EXR_WRITE_FILE_DIRECTLY, &init), "cannot start");
    if (long_names)
        EXR_TRY(&s, exr_set_longname_support(ctx, 1), "cannot enable long channel names");
    EXR_TRY(&s, exr_add_part(ctx, NULL, EXR_STORAGE_SCANLINE, &part), "cannot add the image part");
    {
        exr_attr_box2i_t disp = to_box2i(&hdr->display), dw = to_box2i(&hdr->data);
        exr_attr_v2f_t centre;
        centre.x = centre.y = 0.0f;
        EXR_TRY(&s,
                exr_initialize_required_attr(ctx, part, &disp, &dw, 1.0f, &centre, 1.0f,
                                             EXR_LINEORDER_INCREASING_Y, EXR_COMPRESSION_ZIP),
                "cannot set the required attributes");
    }
    for (int i = 0; i < nchannels; i++)
        EXR_TRY(&s,
                exr_add_channel(ctx, part, channels[i].name, (exr_pixel_type_t)channels[i].type,
                                EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1),
                "cannot add a channel");
    if (hdr->srgb_chromaticities)
        EXR_TRY(&s, exr_attr_set_chromaticities(ctx, part, "chromaticities", &srgb_chromaticities),
                "cannot set the chromaticities");
    for (int i = 0; i < hdr->nattrs; i++)
        EXR_TRY(&s, exr_attr_set_string(ctx, part, hdr->attrs[i].name, hdr->attrs[i].value),
                "cannot set a string attribute");
    EXR_TRY(&s, exr_write_header(ctx), "cannot write the header");

    int32_t lines = 1;
    EXR_TRY(&s, exr_get_scanlines_per_chunk(ctx, part, &lines), "cannot query the chunk size");
    for (int y = hdr->data.min_y; y <= hdr->data.max_y; y += lines) {
        exr_chunk_info_t ci;
        EXR_TRY(&s, exr_write_scanline_chunk_info(ctx, part, y, &ci), "cannot start a chunk");
        if (!have_enc) {
            EXR_TRY(&s, exr_encoding_initialize(ctx, part, &ci, &enc),
                    "cannot set up the encoder");
            have_enc = 1;
            source = malloc(sizeof *source * (size_t)enc.channel_count);
            if (!source) {
                irid_fail(err, "%s: out of memory", path);
                goto fail;
            }
            for (int c = 0; c < enc.channel_count; c++) {
                source[c] = -1;
                for (int i = 0; i < nchannels; i++)
                    if (strcmp(enc.channels[c].channel_name, channels[i].name) == 0)
                        source[c] = i;
                if (source[c] < 0) {
                    irid_fail(err, "%s: channel '%s' appeared from nowhere", path,
                              enc.channels[c].channel_name);
                    goto fail;
                }
            }
        } else {
            EXR_TRY(&s, exr_encoding_update(ctx, part, &ci, &enc), "cannot move the encoder");
        }
        size_t row0 = (size_t)(ci.start_y - hdr->data.min_y);
        for (int c = 0; c < enc.channel_count; c++) {
            exr_coding_channel_info_t *cc = &enc.channels[c];
            cc->user_data_type = EXR_PIXEL_FLOAT;
            cc->user_bytes_per_element = 4;
            cc->user_pixel_stride = 4;
            cc->user_line_stride = 4 * width;
            cc->encode_from_ptr =
                (const uint8_t *)(channels[source[c]].data + row0 * (size_t)width);
        }
        if (y == hdr->data.min_y)
            EXR_TRY(&s, exr_encoding_choose_default_routines(ctx, part, &enc),
                    "cannot choose the encoder");
        EXR_TRY(&s, exr_encoding_run(ctx, part, &enc), "cannot encode a chunk");
    }
    have_enc = 0;
    EXR_TRY(&s, exr_encoding_destroy(ctx, &enc), "cannot free the encoder");
    /* exr_finish writes the chunk offset table: part of the file. */
    {
        exr_context_t done = ctx; /* exr_finish frees it even when it fails */
        ctx = NULL;
        EXR_TRY(&s, exr_finish(&done), "cannot finish the file");
    }
    free(source);
    source = NULL;

    int io_errno = 0;
    if (fsync(s.fd) != 0 && errno != EINVAL)
        io_errno = errno;
    if (close(s.fd) != 0 && !io_errno)
        io_errno = errno;
    s.fd = -1;
    current_stream = outer;
    if (io_errno) {
        unlink(tmp);
        return irid_fail(err, "%s: write failed: %s", path, strerror(io_errno));
    }
    return irid_commit_temp(tmp, path, err);

fail:
    if (have_enc)
        exr_encoding_destroy(ctx, &enc);
    if (ctx)
        exr_finish(&ctx);
    free(source);
    if (s.fd >= 0)
        close(s.fd);
    unlink(tmp);
    current_stream = outer;
    return -1;
}

int irid_exr_write_rgba_half(const char *path, const irid_exr_box *display,
                             const irid_exr_box *data, const float *rgba, irid_err *err)
{
    if (!display && !data)
        return irid_fail(err, "%s: no window given", path);
    if (!rgba)
        return irid_fail(err, "%s: no pixel data", path);
    irid_exr_header hdr = {display ? *display : *data, data ? *data : *display, 1, NULL, 0};
    if (check_box(path, "data", &hdr.data, err) != 0)
        return -1;
    size_t npix = (size_t)irid_exr_box_width(&hdr.data) * (size_t)irid_exr_box_height(&hdr.data);
    float *planes = malloc(sizeof *planes * npix * 4);
    if (!planes)
        return irid_fail(err, "%s: out of memory", path);
    for (size_t p = 0; p < npix; p++)
        for (int c = 0; c < 4; c++)
            planes[(size_t)c * npix + p] = rgba[p * 4 + (size_t)c];
    const irid_exr_channel ch[4] = {
        {"R", IRID_EXR_HALF, planes},
        {"G", IRID_EXR_HALF, planes + npix},
        {"B", IRID_EXR_HALF, planes + 2 * npix},
        {"A", IRID_EXR_HALF, planes + 3 * npix},
    };
    int rc = irid_exr_write(path, &hdr, ch, 4, err);
    free(planes);
    return rc;
}

/* ---------------------------------------------------------------- reading */

void irid_exr_image_free(irid_exr_image *img)
{
    for (int c = 0; c < img->nchannels; c++) {
        if (img->names)
            free(img->names[c]);
        if (img->planes)
            free(img->planes[c]);
    }
    free(img->names);
    free(img->planes);
    free(img->types);
    memset(img, 0, sizeof *img);
}

const float *irid_exr_channel_data(const irid_exr_image *img, const char *name)
{
    for (int c = 0; c < img->nchannels; c++)
        if (strcmp(img->names[c], name) == 0)
            return img->planes[c];
    return NULL;
}

/* Point the decoder's channels at the planes for a block whose first pixel
 * is (x0, y0) in data-window coordinates. */
static void aim_decoder(exr_decode_pipeline_t *dec, const irid_exr_image *img, const int *target,
                        int x0, int y0)
{
    for (int c = 0; c < dec->channel_count; c++) {
        exr_coding_channel_info_t *cc = &dec->channels[c];
        cc->user_data_type = EXR_PIXEL_FLOAT;
        cc->user_bytes_per_element = 4;
        cc->user_pixel_stride = 4;
        cc->user_line_stride = 4 * img->width;
        cc->decode_to_ptr =
            (uint8_t *)(img->planes[target[c]] + (size_t)y0 * (size_t)img->width + (size_t)x0);
    }
}

int irid_exr_read(const char *path, irid_exr_image *img, irid_err *err)
{
    memset(img, 0, sizeof *img);
    exr_stream s = {-1, path, {0}};
    s.fd = open(path, O_RDONLY | O_NONBLOCK);
    if (s.fd < 0)
        return irid_fail(err, "%s: cannot open: %s", path, strerror(errno));
    {
        struct stat st;
        if (fstat(s.fd, &st) != 0 || !S_ISREG(st.st_mode)) {
            close(s.fd);
            return irid_fail_code(err, IRID_E_IO, "%s: not a regular file", path);
        }
    }

    exr_context_initializer_t init = stream_initializer(&s);
    exr_stream *outer = current_stream;
    current_stream = &s;
    exr_context_t ctx = NULL;
    exr_decode_pipeline_t dec = EXR_DECODE_PIPELINE_INITIALIZER;
    int have_dec = 0;
    int *target = NULL; /* decoder channel index -> image channel index */

    EXR_TRY(&s, exr_start_read(&ctx, path, &init), "not a readable EXR file");
    exr_storage_t storage;
    EXR_TRY(&s, exr_get_storage(ctx, 0, &storage), "cannot query the storage");
    if (storage != EXR_STORAGE_SCANLINE && storage != EXR_STORAGE_TILED) {
        irid_fail(err, "%s: deep EXR images are not supported", path);
        goto fail;
    }
    exr_attr_box2i_t dw, disp;
    EXR_TRY(&s, exr_get_data_window(ctx, 0, &dw), "cannot read the data window");
    EXR_TRY(&s, exr_get_display_window(ctx, 0, &disp), "cannot read the display window");
    img->data = (irid_exr_box){dw.min.x, dw.min.y, dw.max.x, dw.max.y};
    img->display = (irid_exr_box){disp.min.x, disp.min.y, disp.max.x, disp.max.y};
    if (check_box(path, "data", &img->data, err) != 0)
        goto fail;
    img->width = irid_exr_box_width(&img->data);
    img->height = irid_exr_box_height(&img->data);
    if (img->width > IRID_EXR_READ_MAX_SIDE || img->height > IRID_EXR_READ_MAX_SIDE) {
        irid_fail_code(err, IRID_E_RANGE,
                       "%s: data window (%d,%d)-(%d,%d) is %d x %d pixels; irid reads EXR images "
                       "of at most %d x %d",
                       path, dw.min.x, dw.min.y, dw.max.x, dw.max.y, img->width, img->height,
                       IRID_EXR_READ_MAX_SIDE, IRID_EXR_READ_MAX_SIDE);
        goto fail;
    }
    const size_t npix = (size_t)img->width * (size_t)img->height;

    /* The block size and the chunk table, checked before any allocation:
     * a block of 0 rows or columns (whatever the library let through)
     * would divide by zero below, and a table that cannot fit in the file
     * means the header lies about the image. */
    int32_t bw = img->width, bh = 1;
    if (storage == EXR_STORAGE_SCANLINE) {
        EXR_TRY(&s, exr_get_scanlines_per_chunk(ctx, 0, &bh), "cannot query the chunk size");
    } else {
        uint32_t tx = 0, ty = 0;
        exr_tile_level_mode_t lm;
        exr_tile_round_mode_t rm;
        EXR_TRY(&s, exr_get_tile_descriptor(ctx, 0, &tx, &ty, &lm, &rm),
                "cannot read the tile description");
        if (tx < 1 || ty < 1 || tx > (uint32_t)IRID_EXR_READ_MAX_SIDE ||
            ty > (uint32_t)IRID_EXR_READ_MAX_SIDE) {
            irid_fail_code(err, IRID_E_PARSE, "%s: tile size %u x %u is outside 1..%d", path,
                           (unsigned)tx, (unsigned)ty, IRID_EXR_READ_MAX_SIDE);
            goto fail;
        }
        EXR_TRY(&s, exr_get_tile_sizes(ctx, 0, 0, 0, &bw, &bh), "cannot query the tile size");
    }
    if (bw < 1 || bh < 1) {
        irid_fail_code(err, IRID_E_PARSE, "%s: blocks of %d x %d pixels (must be at least 1 x 1)",
                       path, (int)bw, (int)bh);
        goto fail;
    }
    {
        int32_t chunks = 0;
        EXR_TRY(&s, exr_get_chunk_count(ctx, 0, &chunks), "cannot count the chunks");
        long long need = ((long long)img->width + bw - 1) / bw * (((long long)img->height + bh - 1) / bh);
        int64_t fsize = stream_size(ctx, &s);
        if (chunks < need || (fsize >= 0 && (long long)chunks * 8 > fsize)) {
            irid_fail_code(err, IRID_E_PARSE,
                           "%s: the chunk table has %d entries for %lld blocks of %d x %d in a "
                           "file of %lld bytes: a damaged or truncated file",
                           path, (int)chunks, need, (int)bw, (int)bh, (long long)fsize);
            goto fail;
        }
    }

    const exr_attr_chlist_t *chl = NULL;
    EXR_TRY(&s, exr_get_channels(ctx, 0, &chl), "cannot read the channel list");
    if (chl->num_channels < 1) {
        irid_fail(err, "%s: the image has no channels", path);
        goto fail;
    }
    img->names = calloc((size_t)chl->num_channels, sizeof *img->names);
    img->planes = calloc((size_t)chl->num_channels, sizeof *img->planes);
    img->types = calloc((size_t)chl->num_channels, sizeof *img->types);
    if (!img->names || !img->planes || !img->types)
        goto oom;
    img->nchannels = chl->num_channels;
    for (int c = 0; c < chl->num_channels; c++) {
        const exr_attr_chlist_entry_t *e = &chl->entries[c];
        if (e->x_sampling != 1 || e->y_sampling != 1) {
            irid_fail(err, "%s: channel '%s' is subsampled (%d x %d), which is not supported",
                      path, e->name.str, e->x_sampling, e->y_sampling);
            goto fail;
        }
        img->names[c] = strdup(e->name.str);
        img->planes[c] = malloc(sizeof(float) * npix);
        img->types[c] = (irid_exr_type)e->pixel_type;
        if (!img->names[c] || !img->planes[c])
            goto oom;
    }

    /* Walk the blocks: scanline chunks of `lines` rows, or the tiles of the
     * first level. */
    const int nbx = (img->width + bw - 1) / bw, nby = (img->height + bh - 1) / bh;
    for (int by = 0; by < nby; by++) {
        for (int bx = 0; bx < nbx; bx++) {
            exr_chunk_info_t ci;
            if (storage == EXR_STORAGE_SCANLINE)
                EXR_TRY(&s, exr_read_scanline_chunk_info(ctx, 0, img->data.min_y + by * bh, &ci),
                        "cannot find a scanline chunk");
            else
                EXR_TRY(&s, exr_read_tile_chunk_info(ctx, 0, bx, by, 0, 0, &ci),
                        "cannot find a tile");
            if (!have_dec) {
                EXR_TRY(&s, exr_decoding_initialize(ctx, 0, &ci, &dec),
                        "cannot set up the decoder");
                have_dec = 1;
                target = malloc(sizeof *target * (size_t)dec.channel_count);
                if (!target)
                    goto oom;
                for (int c = 0; c < dec.channel_count; c++) {
                    target[c] = -1;
                    for (int i = 0; i < img->nchannels; i++)
                        if (strcmp(dec.channels[c].channel_name, img->names[i]) == 0)
                            target[c] = i;
                    if (target[c] < 0) {
                        irid_fail(err, "%s: decoder channel '%s' is not in the channel list", path,
                                  dec.channels[c].channel_name);
                        goto fail;
                    }
                }
                aim_decoder(&dec, img, target, bx * bw, by * bh);
                EXR_TRY(&s, exr_decoding_choose_default_routines(ctx, 0, &dec),
                        "cannot choose the decoder");
            } else {
                EXR_TRY(&s, exr_decoding_update(ctx, 0, &ci, &dec), "cannot move the decoder");
                aim_decoder(&dec, img, target, bx * bw, by * bh);
            }
            EXR_TRY(&s, exr_decoding_run(ctx, 0, &dec), "cannot decode a block");
        }
    }
    have_dec = 0;
    EXR_TRY(&s, exr_decoding_destroy(ctx, &dec), "cannot free the decoder");
    {
        exr_context_t done = ctx; /* exr_finish frees it even when it fails */
        ctx = NULL;
        EXR_TRY(&s, exr_finish(&done), "cannot close the file");
    }
    free(target);
    close(s.fd);
    current_stream = outer;
    return 0;

oom:
    irid_fail(err, "%s: out of memory", path);
fail:
    if (have_dec)
        exr_decoding_destroy(ctx, &dec);
    if (ctx)
        exr_finish(&ctx);
    free(target);
    close(s.fd);
    irid_exr_image_free(img);
    current_stream = outer;
    return -1;
}

int irid_exr_read_rgba(const char *path, float **rgba, irid_exr_box *display, irid_exr_box *data,
                       irid_err *err)
{
    irid_exr_image img;
    *rgba = NULL;
    if (irid_exr_read(path, &img, err) != 0)
        return -1;
    static const char *const names[4] = {"R", "G", "B", "A"};
    const float *src[4];
    for (int c = 0; c < 4; c++) {
        src[c] = irid_exr_channel_data(&img, names[c]);
        if (!src[c] && c < 3) {
            irid_exr_image_free(&img);
            return irid_fail(err, "%s: no '%s' channel (an RGB or RGBA image is needed)", path,
                             names[c]);
        }
    }
    size_t npix = (size_t)img.width * (size_t)img.height;
    float *out = malloc(sizeof *out * npix * 4);
    if (!out) {
        irid_exr_image_free(&img);
        return irid_fail(err, "%s: out of memory", path);
    }
    for (size_t p = 0; p < npix; p++)
        for (int c = 0; c < 4; c++)
            out[p * 4 + (size_t)c] = src[c] ? src[c][p] : 1.0f;
    if (display)
        *display = img.display;
    if (data)
        *data = img.data;
    irid_exr_image_free(&img);
    *rgba = out;
    return 0;
}

/* ------------------------------------------------------ spectral names */

int irid_exr_spectral_channel_name(int stokes, double lambda_nm, char *out, size_t cap,
                                   irid_err *err)
{
    if (stokes < 0 || stokes > 3)
        return irid_fail(err, "Stokes component S%d does not exist (0-3)", stokes);
    if (!(lambda_nm > 0.0) || !isfinite(lambda_nm))
        return irid_fail(err, "bad wavelength %g nm for a spectral channel", lambda_nm);
    int n = snprintf(out, cap, "S%d.%.6fnm", stokes, lambda_nm);
    if (n < 0 || (size_t)n >= cap)
        return irid_fail(err, "spectral channel name for %g nm does not fit in %zu bytes",
                         lambda_nm, cap);
    /* The layer separator is '.', so the wavelength's decimal point is a
     * comma (Fichet et al. 2021).  The first '.' is the layer's own. */
    char *dot = strchr(out + 3, '.');
    if (dot)
        *dot = ',';
    return 0;
}

int irid_exr_parse_spectral_channel(const char *name, int *stokes, double *lambda_nm)
{
    if (name[0] != 'S' || name[1] < '0' || name[1] > '3' || name[2] != '.')
        return 0;
    /* Syntax: digits, optionally a comma and digits, then "nm". */
    const char *p = name + 3, *start = p;
    while (*p >= '0' && *p <= '9')
        p++;
    if (p == start)
        return 0;
    if (*p == ',') {
        p++;
        while (*p >= '0' && *p <= '9')
            p++;
    }
    if (strcmp(p, "nm") != 0 || (size_t)(p - start) >= 64)
        return 0;
    /* strtod with a '.' for the comma gives the correctly rounded value. */
    char num[64];
    memcpy(num, start, (size_t)(p - start));
    num[p - start] = '\0';
    char *comma = strchr(num, ',');
    if (comma)
        *comma = '.';
    double v = strtod(num, NULL);
    if (!(v > 0.0))
        return 0;
    *stokes = name[1] - '0';
    *lambda_nm = v;
    return 1;
}

/* ------------------------------------------------ header string attributes */

void irid_exr_strings_free(irid_exr_strings *s)
{
    for (int i = 0; i < s->n; i++) {
        free(s->names[i]);
        free(s->values[i]);
    }
    free(s->names);
    free(s->values);
    memset(s, 0, sizeof *s);
}

const char *irid_exr_strings_get(const irid_exr_strings *s, const char *name)
{
    for (int i = 0; i < s->n; i++)
        if (strcmp(s->names[i], name) == 0)
            return s->values[i];
    return NULL;
}

int irid_exr_read_strings(const char *path, irid_exr_box *display, irid_exr_box *data,
                          irid_exr_strings *out, irid_err *err)
{
    memset(out, 0, sizeof *out);
    exr_stream s = {-1, path, {0}};
    s.fd = open(path, O_RDONLY);
    if (s.fd < 0)
        return irid_fail(err, "%s: cannot open: %s", path, strerror(errno));
    exr_context_initializer_t init = stream_initializer(&s);
    exr_context_t ctx = NULL;
    EXR_TRY(&s, exr_start_read(&ctx, path, &init), "not a readable EXR file");
    exr_attr_box2i_t dw, disp;
    EXR_TRY(&s, exr_get_data_window(ctx, 0, &dw), "cannot read the data window");
    EXR_TRY(&s, exr_get_display_window(ctx, 0, &disp), "cannot read the display window");
    if (data)
        *data = (irid_exr_box){dw.min.x, dw.min.y, dw.max.x, dw.max.y};
    if (display)
        *display = (irid_exr_box){disp.min.x, disp.min.y, disp.max.x, disp.max.y};
    int32_t count = 0;
    EXR_TRY(&s, exr_get_attribute_count(ctx, 0, &count), "cannot count the attributes");
    out->names = calloc((size_t)(count > 0 ? count : 1), sizeof *out->names);
    out->values = calloc((size_t)(count > 0 ? count : 1), sizeof *out->values);
    if (!out->names || !out->values) {
        irid_fail(err, "%s: out of memory", path);
        goto fail;
    }
    for (int32_t i = 0; i < count; i++) {
        const exr_attribute_t *a = NULL;
        EXR_TRY(&s, exr_get_attribute_by_index(ctx, 0, EXR_ATTR_LIST_FILE_ORDER, i, &a),
                "cannot read an attribute");
        if (a->type != EXR_ATTR_STRING || !a->string)
            continue;
        char *name = strdup(a->name);
        char *value = malloc((size_t)a->string->length + 1);
        if (!name || !value) {
            free(name);
            free(value);
            irid_fail(err, "%s: out of memory", path);
            goto fail;
        }
        memcpy(value, a->string->str ? a->string->str : "", (size_t)a->string->length);
        value[a->string->length] = '\0';
        out->names[out->n] = name;
        out->values[out->n] = value;
        out->n++;
    }
    {
        exr_context_t done = ctx;
        ctx = NULL;
        EXR_TRY(&s, exr_finish(&done), "cannot close the file");
    }
    close(s.fd);
    return 0;
fail:
    if (ctx)
        exr_finish(&ctx);
    close(s.fd);
    irid_exr_strings_free(out);
    return -1;
}
