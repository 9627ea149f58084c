/* Byte-for-byte equality of small fixed-size records (internal): what
 * memcmp(a, b, n) == 0 says, inlined, 8 bytes at a time (then 4, then 1). For the caches of
 * the evaluation (a pose's last inputs, an envelope's last matrices), where
 * n is a constant and a call into the C library's memcmp would cost more
 * than the comparison. */
#ifndef NIFF_UTIL_BYTES_H
#define NIFF_UTIL_BYTES_H

#include <stdint.h>
#include <string.h>

static inline int niffi_same_bytes(const void *a, const void *b, size_t n)
{
    const unsigned char *x = a, *y = b;
    uint64_t diff = 0;
    size_t i = 0;
    for (; i + 8 <= n; i += 8) {
        uint64_t u, v;
        memcpy(&u, x + i, sizeof u);
        memcpy(&v, y + i, sizeof v);
        diff |= u ^ v;
    }
    if (i + 4 <= n) {
        uint32_t u, v;
        memcpy(&u, x + i, sizeof u);
        memcpy(&v, y + i, sizeof v);
        diff |= u ^ v;
        i += 4;
    }
    for (; i < n; i++) diff |= (uint64_t)(x[i] ^ y[i]);
    return diff == 0;
}

#endif
