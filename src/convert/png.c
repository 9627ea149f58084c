#include "convert/png.h"

#include <stdlib.h>

#ifdef NIFF_HAVE_SPNG
#include <spng.h>

int niffi_png_available(void)
{
    return 1;
}

int niffi_png_encode(const uint8_t *rgba, uint32_t w, uint32_t h, niffi_bytes *out)
{
    struct spng_ihdr ihdr = {0};
    size_t len = 0;
    int error = 0, rc = -1;
    void *png;
    if (w == 0 || h == 0 || (uint64_t)w * h > ((uint64_t)1 << 28)) return -1;
    spng_ctx *ctx = spng_ctx_new(SPNG_CTX_ENCODER);
    if (!ctx) return -1;
    ihdr.width = w;
    ihdr.height = h;
    ihdr.bit_depth = 8;
    ihdr.color_type = SPNG_COLOR_TYPE_TRUECOLOR_ALPHA;
    if (spng_set_option(ctx, SPNG_ENCODE_TO_BUFFER, 1) == 0 && spng_set_ihdr(ctx, &ihdr) == 0 &&
        spng_encode_image(ctx, rgba, (size_t)w * h * 4, SPNG_FMT_PNG, SPNG_ENCODE_FINALIZE) == 0) {
        png = spng_get_png_buffer(ctx, &len, &error);
        if (png && !error) {
            niffi_bytes_put(out, png, len);
            rc = niffi_bytes_ok(out) ? 0 : -1;
        }
        free(png);
    }
    spng_ctx_free(ctx);
    return rc;
}

#else

int niffi_png_available(void)
{
    return 0;
}

int niffi_png_encode(const uint8_t *rgba, uint32_t w, uint32_t h, niffi_bytes *out)
{
    (void)rgba;
    (void)w;
    (void)h;
    (void)out;
    return -1;
}

#endif
