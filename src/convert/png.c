#include "convert/png.h"

#ifdef NIFF_HAVE_SPNG
#include <spng.h>

#include "util/alloc.h"

#ifndef NIFFI_PNG_LEVEL
#define NIFFI_PNG_LEVEL 1
#endif
#ifndef NIFFI_PNG_FILTERS
#define NIFFI_PNG_FILTERS SPNG_FILTER_CHOICE_UP
#endif

int niffi_png_available(void)
{
    return 1;
}

/* libspng 0.7 takes an allocator (spng_ctx_new2) whose functions get no user
 * pointer, so the niff_allocator of the encode in progress reaches them
 * through a thread-local: set for the life of one spng context, which never
 * outlives niffi_png_encode nor leaves its thread, and restored afterwards
 * (docs/decisions.md, "libspng's memory"). The encoded bytes need no spng
 * buffer: libspng writes them through its stream callback, which does take a
 * user pointer, straight into `out`. */
typedef struct png_memory {
    const niff_allocator *alloc; /* NULL: the C library */
    int failed;                  /* an allocation was refused */
} png_memory;

static _Thread_local png_memory *png_current;

static void *png_malloc(size_t size)
{
    void *p = niffi_malloc(png_current->alloc, size);
    if (!p) png_current->failed = 1;
    return p;
}

static void *png_calloc(size_t n, size_t size)
{
    void *p = niffi_calloc(png_current->alloc, n, size);
    if (!p) png_current->failed = 1;
    return p;
}

static void *png_realloc(void *ptr, size_t size)
{
    void *p = niffi_realloc(png_current->alloc, ptr, size);
    if (!p) png_current->failed = 1;
    return p;
}

static void png_free(void *ptr)
{
    niffi_free(png_current->alloc, ptr);
}

static int png_write(spng_ctx *ctx, void *user, void *data, size_t n)
{
    niffi_bytes *out = user;
    (void)ctx;
    niffi_bytes_put(out, data, n);
    return niffi_bytes_ok(out) ? 0 : SPNG_IO_ERROR;
}

int niffi_png_encode(const uint8_t *rgba, uint32_t w, uint32_t h, niffi_bytes *out)
{
    struct spng_alloc alloc = {png_malloc, png_realloc, png_calloc, png_free};
    struct spng_ihdr ihdr = {0};
    png_memory memory = {out->alloc, 0};
    png_memory *outer = png_current; /* an encode inside an allocator's callback */
    size_t start = out->size;
    int rc = -1;
    if (w == 0 || h == 0 || (uint64_t)w * h > ((uint64_t)1 << 28)) return -1;
    if (!niffi_bytes_ok(out)) return NIFFI_PNG_NO_MEMORY;
    png_current = &memory;
    spng_ctx *ctx = spng_ctx_new2(&alloc, SPNG_CTX_ENCODER);
    if (ctx) {
        ihdr.width = w;
        ihdr.height = h;
        ihdr.bit_depth = 8;
        ihdr.color_type = SPNG_COLOR_TYPE_TRUECOLOR_ALPHA;
        size_t len = (size_t)w * h * 4;
        /* zlib level 1 and the Up filter alone: about 5x faster than libspng's
         * defaults (level 6, every filter tried per row) for about 29 %
         * more bytes (docs/decisions.md, "PNG encoder settings") */
        if (spng_set_png_stream(ctx, png_write, out) == 0 && spng_set_ihdr(ctx, &ihdr) == 0 &&
            spng_set_option(ctx, SPNG_IMG_COMPRESSION_LEVEL, NIFFI_PNG_LEVEL) == 0 &&
            spng_set_option(ctx, SPNG_FILTER_CHOICE, NIFFI_PNG_FILTERS) == 0 &&
            spng_encode_image(ctx, rgba, len, SPNG_FMT_PNG, SPNG_ENCODE_FINALIZE) == 0)
            rc = 0;
        spng_ctx_free(ctx);
    }
    png_current = outer;
    if (rc == 0) return 0;
    if (niffi_bytes_ok(out)) out->size = start;
    return memory.failed || !niffi_bytes_ok(out) ? NIFFI_PNG_NO_MEMORY : -1;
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
