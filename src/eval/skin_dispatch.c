/* Which kernels run (skin.h): the best level this build has and this CPU
 * runs, as cpuid tells (GCC's and clang's __builtin_cpu_supports, which
 * also check that the OS saves the AVX / AVX-512 registers), unless the
 * caller asks for a lower one (niff_eval_opts.simd, or niff_simd_select for
 * every compile that does not choose). The library reads no environment:
 * the CLI and the tests turn NIFF_SIMD into niff_simd_select. */
#include <string.h>

#include "niff/eval.h"

#include "eval/skin.h"

int niffi_skin_level_available(uint32_t level)
{
    switch (level) {
    case NIFFI_SIMD_PORTABLE: return 1;
#if defined(NIFFI_SKIN_X86)
    case NIFFI_SIMD_SSE2: return __builtin_cpu_supports("sse2") != 0;
    case NIFFI_SIMD_AVX2: return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case NIFFI_SIMD_AVX512: return __builtin_cpu_supports("avx512f") != 0;
#endif
    default: return 0;
    }
}

static const niffi_skin_kernels *table(uint32_t level)
{
    switch (level) {
#if defined(NIFFI_SKIN_X86)
    case NIFFI_SIMD_SSE2: return &niffi_skin_sse2;
    case NIFFI_SIMD_AVX2: return &niffi_skin_avx2;
    case NIFFI_SIMD_AVX512: return &niffi_skin_avx512;
#endif
    default: return &niffi_skin_portable;
    }
}

/* What a compile that does not choose gets (niff_simd_select); 0: the best. */
static uint32_t default_level;

niff_simd niff_simd_parse(const char *name)
{
    static const char *const names[NIFFI_SIMD_LEVELS] = {"", "portable", "sse2", "avx2", "avx512"};
    if (name)
        for (uint32_t l = NIFFI_SIMD_PORTABLE; l < NIFFI_SIMD_LEVELS; l++)
            if (strcmp(name, names[l]) == 0) return (niff_simd)l;
    return NIFF_SIMD_AUTO;
}

void niff_simd_select(niff_simd level)
{
    default_level = (uint32_t)level < NIFFI_SIMD_LEVELS ? (uint32_t)level : 0u;
}

const niffi_skin_kernels *niffi_skin_kernels_get(uint32_t level)
{
    if (level == 0) level = default_level ? default_level : NIFFI_SIMD_LEVELS - 1u;
    if (level >= NIFFI_SIMD_LEVELS) level = NIFFI_SIMD_LEVELS - 1u;
    while (level > NIFFI_SIMD_PORTABLE && !niffi_skin_level_available(level)) level--;
    return table(level);
}
