/* Big-endian words composed from bytes with shifts, so the host byte order
 * never matters (the N64 and our MIPS CI target are big-endian, x86 is not). */
#ifndef NIFFI_BE_H
#define NIFFI_BE_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

static inline uint32_t niffi_be32(const uint8_t *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | (uint32_t)p[3];
}

/* n big-endian words from `src` into `dst`, in host order (any alignment;
 * the two must not overlap): the reader's arrays, at memory speed (be.c). */
void niffi_be32_words(void *dst, const uint8_t *src, size_t n);

static inline void niffi_put_be32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 24);
    p[1] = (uint8_t)(v >> 16);
    p[2] = (uint8_t)(v >> 8);
    p[3] = (uint8_t)v;
}

static inline void niffi_put_be16(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 8);
    p[1] = (uint8_t)v;
}

static inline float niffi_bits_f32(uint32_t bits)
{
    float f;
    memcpy(&f, &bits, 4);
    return f;
}

static inline uint32_t niffi_f32_bits(float f)
{
    uint32_t bits;
    memcpy(&bits, &f, 4);
    return bits;
}

#endif
