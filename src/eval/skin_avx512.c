/* The skin.h kernels with AVX-512F (16 floats: one chunk per vector, FMA),
 * made from skin_x86.h; run only where cpuid reports AVX-512F. */
#include "eval/skin.h"

#if defined(NIFFI_SKIN_X86)
#include <float.h>
#include <immintrin.h>

#define SK(name)  name##_avx512
#define SK_LEVEL  NIFFI_SIMD_AVX512
#define SK_NAME   "avx512"
#define SK_TARGET __attribute__((target("avx512f")))
#define SK_W      16
typedef __m512 sk_v;

static inline SK_TARGET sk_v sk_load(const float *p)
{
    return _mm512_loadu_ps(p);
}
static inline SK_TARGET void sk_store(float *p, sk_v v)
{
    _mm512_storeu_ps(p, v);
}
static inline SK_TARGET sk_v sk_set1(float f)
{
    return _mm512_set1_ps(f);
}
static inline SK_TARGET sk_v sk_zero(void)
{
    return _mm512_setzero_ps();
}
static inline SK_TARGET sk_v sk_mul(sk_v a, sk_v b)
{
    return _mm512_mul_ps(a, b);
}
static inline SK_TARGET sk_v sk_add(sk_v a, sk_v b)
{
    return _mm512_add_ps(a, b);
}
static inline SK_TARGET sk_v sk_fmadd(sk_v a, sk_v b, sk_v c)
{
    return _mm512_fmadd_ps(a, b, c);
}
/* vrsqrt14ps (relative error <= 2^-14), one Newton step: ~1e-7 */
static inline SK_TARGET sk_v sk_rsqrt0(sk_v s)
{
    sk_v r = _mm512_rsqrt14_ps(s), h = _mm512_mul_ps(_mm512_set1_ps(0.5f), s);
    r = _mm512_mul_ps(r, _mm512_fnmadd_ps(_mm512_mul_ps(h, r), r, _mm512_set1_ps(1.5f)));
    return _mm512_maskz_mov_ps(_mm512_cmp_ps_mask(s, _mm512_set1_ps(FLT_MIN), _CMP_GE_OQ), r);
}

#include "eval/skin_x86.h"
#else
typedef int niffi_skin_avx512_absent; /* ISO C wants a declaration in every file */
#endif
