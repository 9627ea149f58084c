/* PNG and JPEG decoding for textures (see image.h). */
#include "image.h"

#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef NIFF_HAVE_SPNG
#include <spng.h>
#endif
#ifdef NIFF_HAVE_JPEG
#include <jpeglib.h>
#endif

#define MAX_PIXELS ((uint64_t)1 << 26)

#ifdef NIFF_HAVE_SPNG
/* Rows top-first (as files store them) to bottom-first (as NIFF does). */
static void flip_rows(uint8_t *p, uint32_t width, uint32_t height)
{
    size_t row = (size_t)width * 4;
    uint8_t *tmp = malloc(row);
    if (!tmp) return;
    for (uint32_t y = 0; y < height / 2; y++) {
        uint8_t *a = p + row * y, *b = p + row * (height - 1 - y);
        memcpy(tmp, a, row);
        memcpy(a, b, row);
        memcpy(b, tmp, row);
    }
    free(tmp);
}

static uint8_t *decode_png(const uint8_t *data, size_t size, uint32_t *w, uint32_t *h, char *why)
{
    spng_ctx *ctx = spng_ctx_new(0);
    struct spng_ihdr ihdr;
    size_t len = 0;
    uint8_t *out = NULL;
    int rc = ctx ? 0 : SPNG_EMEM;
    if (!rc) rc = spng_set_image_limits(ctx, 1u << 16, 1u << 16);
    if (!rc) rc = spng_set_png_buffer(ctx, data, size);
    if (!rc) rc = spng_get_ihdr(ctx, &ihdr);
    if (!rc && (uint64_t)ihdr.width * ihdr.height > MAX_PIXELS) rc = SPNG_EWIDTH;
    if (!rc) rc = spng_decoded_image_size(ctx, SPNG_FMT_RGBA8, &len);
    if (!rc && !(out = malloc(len))) rc = SPNG_EMEM;
    if (!rc) rc = spng_decode_image(ctx, out, len, SPNG_FMT_RGBA8, SPNG_DECODE_TRNS);
    if (rc) {
        snprintf(why, 128, "PNG: %s", spng_strerror(rc));
        free(out);
        out = NULL;
    } else {
        *w = ihdr.width;
        *h = ihdr.height;
        flip_rows(out, *w, *h);
    }
    spng_ctx_free(ctx);
    return out;
}
#endif

#ifdef NIFF_HAVE_JPEG
typedef struct jpeg_fail {
    struct jpeg_error_mgr mgr;
    jmp_buf jump;
    char message[JMSG_LENGTH_MAX];
} jpeg_fail;

static void jpeg_exit(j_common_ptr c)
{
    jpeg_fail *f = (jpeg_fail *)c->err;
    c->err->format_message(c, f->message);
    longjmp(f->jump, 1);
}

static void jpeg_quiet(j_common_ptr c, int level)
{
    (void)c;
    (void)level;
}

static uint8_t *decode_jpeg(const uint8_t *data, size_t size, uint32_t *w, uint32_t *h, char *why)
{
    struct jpeg_decompress_struct d;
    jpeg_fail fail;
    uint8_t *volatile out = NULL;
    uint8_t *volatile row = NULL;
    d.err = jpeg_std_error(&fail.mgr);
    fail.mgr.error_exit = jpeg_exit;
    fail.mgr.emit_message = jpeg_quiet;
    if (setjmp(fail.jump)) {
        snprintf(why, 128, "JPEG: %.100s", fail.message);
        jpeg_destroy_decompress(&d);
        free(out);
        free(row);
        return NULL;
    }
    jpeg_create_decompress(&d);
    jpeg_mem_src(&d, (unsigned char *)data, (unsigned long)size);
    jpeg_read_header(&d, TRUE);
    d.out_color_space = JCS_RGB;
    if ((uint64_t)d.image_width * d.image_height > MAX_PIXELS || d.image_width == 0) {
        snprintf(why, 128, "JPEG: %ux%u is too large", (unsigned)d.image_width,
                 (unsigned)d.image_height);
        jpeg_destroy_decompress(&d);
        return NULL;
    }
    jpeg_start_decompress(&d);
    *w = d.output_width;
    *h = d.output_height;
    out = malloc((size_t)*w * *h * 4);
    row = malloc((size_t)*w * 3);
    if (!out || !row) {
        snprintf(why, 128, "JPEG: out of memory");
        jpeg_destroy_decompress(&d);
        free(out);
        free(row);
        return NULL;
    }
    while (d.output_scanline < d.output_height) {
        /* top row first in the file: it goes to the last NIFF row */
        uint8_t *dst = out + (size_t)(*h - 1 - d.output_scanline) * *w * 4;
        JSAMPROW rows[1] = {row};
        jpeg_read_scanlines(&d, rows, 1);
        for (uint32_t x = 0; x < *w; x++) {
            dst[x * 4] = row[x * 3];
            dst[x * 4 + 1] = row[x * 3 + 1];
            dst[x * 4 + 2] = row[x * 3 + 2];
            dst[x * 4 + 3] = 255;
        }
    }
    jpeg_finish_decompress(&d);
    jpeg_destroy_decompress(&d);
    free(row);
    return out;
}
#endif

uint8_t *niffi_image_decode(const uint8_t *data, size_t size, uint32_t *width, uint32_t *height,
                            char why[128])
{
    static const uint8_t png_sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (size >= 8 && memcmp(data, png_sig, 8) == 0) {
#ifdef NIFF_HAVE_SPNG
        return decode_png(data, size, width, height, why);
#else
        snprintf(why, 128, "a PNG image: this niff was built without libspng");
        return NULL;
#endif
    }
    if (size >= 3 && data[0] == 0xff && data[1] == 0xd8 && data[2] == 0xff) {
#ifdef NIFF_HAVE_JPEG
        return decode_jpeg(data, size, width, height, why);
#else
        snprintf(why, 128, "a JPEG image: this niff was built without libjpeg");
        return NULL;
#endif
    }
    const char *kind = size >= 2 && data[0] == 'B' && data[1] == 'M'   ? "a BMP image"
                       : size >= 4 && memcmp(data, "DDS ", 4) == 0     ? "a DDS image"
                       : size >= 4 && memcmp(data, "\0\0\2\0", 4) == 0 ? "a TGA image"
                                                                       : "not an image niff knows";
    snprintf(why, 128, "%s: only PNG and JPEG are decoded", kind);
    return NULL;
}
