/* A growable byte buffer for the converters' outputs (glTF JSON and binary
 * chunks, OBJ and MTL text, PNG files). Binary words are written byte by
 * byte in little-endian order, so the output is the same on every host
 * whatever its byte order. After a failed allocation the buffer stays
 * failed: writes are ignored and niffi_bytes_ok() returns 0, so callers
 * check once at the end. */
#ifndef NIFFI_BYTES_H
#define NIFFI_BYTES_H

#include <stddef.h>
#include <stdint.h>

#include "niff/niff.h"

typedef struct niffi_bytes {
    const niff_allocator *alloc; /* NULL: the C library */
    uint8_t *data;
    size_t size, cap;
    size_t limit; /* 0: NIFF_DEFAULT_MAX_ALLOC; growing past it fails the buffer */
    int failed;   /* 0, 1 (out of memory) or NIFFI_BYTES_OVER_LIMIT */
} niffi_bytes;

#define NIFFI_BYTES_OVER_LIMIT 2

void niffi_bytes_free(niffi_bytes *b);
int niffi_bytes_ok(const niffi_bytes *b);
/* Room for n more bytes; 0 on failure. */
int niffi_bytes_reserve(niffi_bytes *b, size_t n);
void niffi_bytes_put(niffi_bytes *b, const void *data, size_t n);
void niffi_bytes_byte(niffi_bytes *b, uint8_t v);
void niffi_bytes_fill(niffi_bytes *b, uint8_t v, size_t n);
void niffi_bytes_str(niffi_bytes *b, const char *s);
void niffi_bytes_printf(niffi_bytes *b, const char *fmt, ...)
#if defined(__GNUC__) || defined(__clang__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* Little-endian words. */
void niffi_bytes_u16le(niffi_bytes *b, uint32_t v);
void niffi_bytes_u32le(niffi_bytes *b, uint32_t v);
void niffi_bytes_f32le(niffi_bytes *b, float v);
/* Zero bytes up to a multiple of `align`. */
void niffi_bytes_align(niffi_bytes *b, size_t align, uint8_t pad);
/* Hands the data over (the buffer is empty afterwards; free it with the
 * buffer's allocator); NULL if failed. */
uint8_t *niffi_bytes_take(niffi_bytes *b, size_t *size);

/* A float as text that reads back as the same float ("%.9g"), "0" for a
 * non-finite value, never "-0". buf holds at least 32 bytes. */
const char *niffi_float_text(float v, char buf[32]);

#endif
