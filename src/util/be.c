/* Bulk big-endian words (be.h). The portable loop composes each word from
 * bytes like niffi_be32; where SSE2 is there (every x86-64, which is
 * little-endian), four words at a time: swap the bytes of each 16-bit half,
 * then the two halves of each word. */
#include "util/be.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

void niffi_be32_words(void *dst, const uint8_t *src, size_t n)
{
    uint8_t *d = dst;
    size_t i = 0;
#if defined(__SSE2__)
    for (; i + 8 <= n; i += 8) {
        __m128i a = _mm_loadu_si128((const __m128i *)(const void *)(src + 4 * i));
        __m128i b = _mm_loadu_si128((const __m128i *)(const void *)(src + 4 * i + 16));
        a = _mm_or_si128(_mm_slli_epi16(a, 8), _mm_srli_epi16(a, 8));
        b = _mm_or_si128(_mm_slli_epi16(b, 8), _mm_srli_epi16(b, 8));
        a = _mm_shufflehi_epi16(_mm_shufflelo_epi16(a, 0xb1), 0xb1);
        b = _mm_shufflehi_epi16(_mm_shufflelo_epi16(b, 0xb1), 0xb1);
        _mm_storeu_si128((__m128i *)(void *)(d + 4 * i), a);
        _mm_storeu_si128((__m128i *)(void *)(d + 4 * i + 16), b);
    }
#endif
    for (; i < n; i++) {
        uint32_t w = niffi_be32(src + 4 * i);
        memcpy(d + 4 * i, &w, 4);
    }
}
