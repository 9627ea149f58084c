#include "convert/bytes.h"

#include "util/alloc.h"
#include "util/grow.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void niffi_bytes_free(niffi_bytes *b)
{
    niffi_free(b->alloc, b->data);
    b->data = NULL;
    b->size = b->cap = 0;
}

int niffi_bytes_ok(const niffi_bytes *b)
{
    return !b->failed;
}

int niffi_bytes_reserve(niffi_bytes *b, size_t n)
{
    if (b->failed) return 0;
    if (n <= b->cap - b->size) return 1;
    niff_code rc = n > SIZE_MAX - b->size
                       ? NIFF_E_LIMIT_ALLOC
                       : niffi_grow(b->alloc, &b->data, &b->cap, b->size + n, 256, b->limit);
    if (rc != NIFF_E_OK) {
        b->failed = rc == NIFF_E_LIMIT_ALLOC ? NIFFI_BYTES_OVER_LIMIT : 1;
        return 0;
    }
    return 1;
}

void niffi_bytes_put(niffi_bytes *b, const void *data, size_t n)
{
    if (n == 0 || !niffi_bytes_reserve(b, n)) return;
    memcpy(b->data + b->size, data, n);
    b->size += n;
}

void niffi_bytes_byte(niffi_bytes *b, uint8_t v)
{
    if (!niffi_bytes_reserve(b, 1)) return;
    b->data[b->size++] = v;
}

void niffi_bytes_fill(niffi_bytes *b, uint8_t v, size_t n)
{
    if (n == 0 || !niffi_bytes_reserve(b, n)) return;
    memset(b->data + b->size, v, n);
    b->size += n;
}

void niffi_bytes_str(niffi_bytes *b, const char *s)
{
    niffi_bytes_put(b, s, strlen(s));
}

void niffi_bytes_printf(niffi_bytes *b, const char *fmt, ...)
{
    char small[256];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (n < 0) {
        b->failed = 1;
        return;
    }
    if ((size_t)n < sizeof small) {
        niffi_bytes_put(b, small, (size_t)n);
        return;
    }
    if (!niffi_bytes_reserve(b, (size_t)n + 1)) return;
    va_start(ap, fmt);
    vsnprintf((char *)b->data + b->size, (size_t)n + 1, fmt, ap);
    va_end(ap);
    b->size += (size_t)n;
}

void niffi_bytes_u16le(niffi_bytes *b, uint32_t v)
{
    if (!niffi_bytes_reserve(b, 2)) return;
    b->data[b->size++] = (uint8_t)(v & 0xffu);
    b->data[b->size++] = (uint8_t)((v >> 8) & 0xffu);
}

void niffi_bytes_u32le(niffi_bytes *b, uint32_t v)
{
    if (!niffi_bytes_reserve(b, 4)) return;
    for (int i = 0; i < 4; i++) b->data[b->size++] = (uint8_t)((v >> (8 * i)) & 0xffu);
}

void niffi_bytes_f32le(niffi_bytes *b, float v)
{
    uint32_t w;
    memcpy(&w, &v, sizeof w); /* the float's bits as an integer, in host order */
    niffi_bytes_u32le(b, w);
}

void niffi_bytes_align(niffi_bytes *b, size_t align, uint8_t pad)
{
    size_t r = b->size % align;
    if (r) niffi_bytes_fill(b, pad, align - r);
}

uint8_t *niffi_bytes_take(niffi_bytes *b, size_t *size)
{
    uint8_t *p = b->failed ? NULL : b->data;
    if (b->failed) niffi_free(b->alloc, b->data);
    if (size) *size = p ? b->size : 0;
    b->data = NULL;
    b->size = b->cap = 0;
    return p;
}

const char *niffi_float_text(float v, char buf[32])
{
    if (!isfinite(v) || v == 0) return "0";
    snprintf(buf, 32, "%.9g", (double)v);
    return buf;
}
