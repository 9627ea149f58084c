/* The skin.h kernels with AVX2 + FMA (8 floats, fused multiply-add), made
 * from skin_x86.h; run only where cpuid reports both. */
#include "eval/skin.h"

#if defined(NIFFI_SKIN_X86)
#include <float.h>
#include <immintrin.h>

#define SK(name)  name##_avx2
#define SK_LEVEL  NIFFI_SIMD_AVX2
#define SK_NAME   "avx2"
#define SK_TARGET __attribute__((target("avx2,fma")))
#define SK_W      8
typedef __m256 sk_v;

static inline SK_TARGET sk_v sk_load(const float *p)
{
    return _mm256_loadu_ps(p);
}
static inline SK_TARGET void sk_store(float *p, sk_v v)
{
    _mm256_storeu_ps(p, v);
}
static inline SK_TARGET sk_v sk_set1(float f)
{
    return _mm256_set1_ps(f);
}
static inline SK_TARGET sk_v sk_zero(void)
{
    return _mm256_setzero_ps();
}
static inline SK_TARGET sk_v sk_mul(sk_v a, sk_v b)
{
    return _mm256_mul_ps(a, b);
}
static inline SK_TARGET sk_v sk_add(sk_v a, sk_v b)
{
    return _mm256_add_ps(a, b);
}
static inline SK_TARGET sk_v sk_fmadd(sk_v a, sk_v b, sk_v c)
{
    return _mm256_fmadd_ps(a, b, c);
}
/* vrsqrtps (relative error <= 1.5 * 2^-12), one Newton step: ~3e-7 */
static inline SK_TARGET sk_v sk_rsqrt0(sk_v s)
{
    sk_v r = _mm256_rsqrt_ps(s), h = _mm256_mul_ps(_mm256_set1_ps(0.5f), s);
    r = _mm256_mul_ps(r, _mm256_fnmadd_ps(_mm256_mul_ps(h, r), r, _mm256_set1_ps(1.5f)));
    return _mm256_and_ps(r, _mm256_cmp_ps(s, _mm256_set1_ps(FLT_MIN), _CMP_GE_OQ));
}

#include "eval/skin_x86.h"
#else
typedef int niffi_skin_avx2_absent; /* ISO C wants a declaration in every file */
#endif
