/* The skin.h kernels with SSE2 (4 floats, no FMA): the x86-64 baseline,
 * made from skin_x86.h. */
#include "eval/skin.h"

#if defined(NIFFI_SKIN_X86)
#include <emmintrin.h>
#include <float.h>

#define SK(name)  name##_sse2
#define SK_LEVEL  NIFFI_SIMD_SSE2
#define SK_NAME   "sse2"
#define SK_TARGET __attribute__((target("sse2")))
#define SK_W      4
typedef __m128 sk_v;

static inline SK_TARGET sk_v sk_load(const float *p)
{
    return _mm_loadu_ps(p);
}
static inline SK_TARGET void sk_store(float *p, sk_v v)
{
    _mm_storeu_ps(p, v);
}
static inline SK_TARGET sk_v sk_set1(float f)
{
    return _mm_set1_ps(f);
}
static inline SK_TARGET sk_v sk_zero(void)
{
    return _mm_setzero_ps();
}
static inline SK_TARGET sk_v sk_mul(sk_v a, sk_v b)
{
    return _mm_mul_ps(a, b);
}
static inline SK_TARGET sk_v sk_add(sk_v a, sk_v b)
{
    return _mm_add_ps(a, b);
}
static inline SK_TARGET sk_v sk_fmadd(sk_v a, sk_v b, sk_v c)
{
    return _mm_add_ps(_mm_mul_ps(a, b), c);
}
/* rsqrtps (relative error <= 1.5 * 2^-12), one Newton step: ~4e-7 */
static inline SK_TARGET sk_v sk_rsqrt0(sk_v s)
{
    sk_v r = _mm_rsqrt_ps(s), h = _mm_mul_ps(_mm_set1_ps(0.5f), s);
    r = _mm_mul_ps(r, _mm_sub_ps(_mm_set1_ps(1.5f), _mm_mul_ps(_mm_mul_ps(h, r), r)));
    return _mm_and_ps(r, _mm_cmpge_ps(s, _mm_set1_ps(FLT_MIN)));
}

#include "eval/skin_x86.h"
#else
typedef int niffi_skin_sse2_absent; /* ISO C wants a declaration in every file */
#endif
