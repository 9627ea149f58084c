/* Envelope System evaluation kernels (internal; spec §4.2-4.4, §6).
 *
 * The compile step (compile.c) copies each part into a chunked layout once;
 * per evaluation a kernel reads that data and the node matrices and writes
 * positions and normals as structure-of-arrays (SoA) output. Nothing here
 * allocates. Every kernel exists once in portable C (skin.c) and, on
 * x86-64 / x86 with GCC or clang, once per instruction-set level behind
 * target attributes (skin_sse2.c, skin_avx2.c, skin_avx512.c, all made from
 * skin_x86.h); niffi_skin_kernels() picks a level at run time (cpuid), so
 * one binary runs the best kernels the CPU has. The plain per-vertex
 * reference kernels (niffi_skin_*_ref) take the file's own layout; tests
 * compare every level against them and the benchmark uses them as a
 * baseline.
 *
 * Chunked layout: vertices go in chunks of NIFFI_SKIN_CHUNK (16); chunk c
 * holds `arrays` arrays of 16 floats one after the other, so array a of
 * vertex i is at niffi_skin_at(arrays, a, i). The vertices of the last
 * chunk past the count are padding, which the compile step fills with
 * zeros. A job's input is chunks · arrays · 16 floats; what the arrays are
 * depends on the kernel (below). Inputs need only float alignment; 64-byte
 * alignment (the compile step's) keeps AVX-512 loads on one cache line.
 *
 * Outputs: out[0..2] = x, y, z (written when attrs has NIFFI_SKIN_POS),
 * out[3..5] = normal x, y, z (when attrs has NIFFI_SKIN_NRM), each
 * chunks · 16 floats: the kernels write the padding entries too. Outputs
 * must not overlap the inputs or each other.
 *
 * Normals are transformed by the normal matrix (niffi_mat34_normal) and
 * renormalised; a normal that comes out as (0, 0, 0) stays (0, 0, 0), no
 * NaN, and so does one shorter than 1.1e-19 (|n|^2 below FLT_MIN; the
 * reference kernels still normalise that). The optimised kernels agree with
 * the reference to 1e-6 relative to the size of the result; they are not
 * bit-identical (summation order, FMA where the level has it, and a
 * Newton-refined reciprocal square root estimate). */
#ifndef NIFF_SKIN_H
#define NIFF_SKIN_H

#include <stddef.h>
#include <stdint.h>

#include "eval/mat.h"

#define NIFFI_SKIN_CHUNK 16u

/* What a job reads and writes: positions, normals, or both. */
#define NIFFI_SKIN_POS 1u
#define NIFFI_SKIN_NRM 2u

/* Offset of array a of vertex i in a chunked buffer of `arrays` arrays. */
static inline size_t niffi_skin_at(uint32_t arrays, uint32_t a, uint32_t i)
{
    return ((size_t)(i / NIFFI_SKIN_CHUNK) * arrays + a) * NIFFI_SKIN_CHUNK + i % NIFFI_SKIN_CHUNK;
}

/* Chunks that hold n vertices. */
static inline uint32_t niffi_skin_chunks(uint32_t n)
{
    return n / NIFFI_SKIN_CHUNK + (n % NIFFI_SKIN_CHUNK != 0);
}

/* The geometry arrays of one chunk: x y z (POS), nx ny nz (NRM), or both
 * (x y z nx ny nz). */
static inline uint32_t niffi_skin_geom_arrays(uint32_t attrs)
{
    return ((attrs & NIFFI_SKIN_POS) ? 3u : 0u) + ((attrs & NIFFI_SKIN_NRM) ? 3u : 0u);
}

/* A node's matrices for one evaluation: m for positions, n = its normal
 * matrix (translation 0). */
typedef struct niffi_skin_mat {
    niff_mat34 m, n;
} niffi_skin_mat;

/* One kernel call.
 *
 * rigid (FullWeightedPart, §4.2): arrays = geom_arrays(attrs), the vertices
 *   in the node's space; o = mat[0].m · p, on = normalise(mat[0].n · n).
 * morph (MorphPart, §4.4): `in` and `in_b` are the two table entries
 *   (layout as rigid); the vertex is (1 − frac) · a + frac · b, then as
 *   rigid with mat[0].
 * blend (WeightedPart whose per-node copies are consistent, §4.3): one copy
 *   of each vertex and weights: arrays = geom_arrays(attrs) + node_num, the
 *   geometry then w_0 .. w_(k−1) (w = weight / 100);
 *     p = Σ_j w_j · (mat[slot[j]].m · v),  n = normalise(Σ_j w_j · (mat[slot[j]].n · n))
 *   The compile step finds each node's fixed copy transform (copies.c)
 *   and evaluation folds it into the matrices (sweep.c), so this is exactly
 *   the per-node result.
 * pernode (WeightedPart, the file's per-node copies as they are): per node
 *   j a record of 4 arrays w·x, w·y, w·z, w (POS) then 3 arrays w·nx, w·ny,
 *   w·nz (NRM), nodes one after the other: arrays = node_num · record;
 *     p = Σ_j mat[slot[j]].m · (w·v, w),  n = normalise(Σ_j mat[slot[j]].n · (w·n))
 * A weighted job with node_num 0 writes zeros. */
typedef struct niffi_skin_job {
    const float *in;
    const float *in_b; /* morph only */
    float frac;        /* morph only: in (0, 1) */
    uint32_t chunks;
    uint32_t attrs;    /* NIFFI_SKIN_POS | NIFFI_SKIN_NRM */
    uint32_t node_num; /* blend, pernode */
    const niffi_skin_mat *mat;
    const uint32_t *slot; /* blend, pernode: node j uses mat[slot[j]] */
    float *out[6];
} niffi_skin_job;

typedef void (*niffi_skin_fn)(const niffi_skin_job *job);

/* Instruction-set levels, best last; the values of niff_simd (eval.h). */
enum {
    NIFFI_SIMD_PORTABLE = 1,
    NIFFI_SIMD_SSE2 = 2,
    NIFFI_SIMD_AVX2 = 3, /* AVX2 + FMA */
    NIFFI_SIMD_AVX512 = 4,
    NIFFI_SIMD_LEVELS = 5
};

typedef struct niffi_skin_kernels {
    uint32_t level;
    const char *name; /* "portable", "sse2", "avx2", "avx512" */
    niffi_skin_fn rigid, morph, blend, pernode;
} niffi_skin_kernels;

/* The kernels of `level` if this build has them and this CPU runs them,
 * else of the best level below it (portable at least). level 0 means the
 * level niff_simd_select chose (none chosen: the best). Never NULL. */
const niffi_skin_kernels *niffi_skin_kernels_get(uint32_t level);

/* 1 if `level`'s kernels are in this build and this CPU runs them. */
int niffi_skin_level_available(uint32_t level);

/* The tables of each level (skin.c, skin_sse2.c, ...); a level absent from
 * the build (another architecture or compiler) has none. */
extern const niffi_skin_kernels niffi_skin_portable;
#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
#define NIFFI_SKIN_X86 1
extern const niffi_skin_kernels niffi_skin_sse2, niffi_skin_avx2, niffi_skin_avx512;
#endif

/* ------------------------------------------------------------ reference */

/* The plain per-vertex kernels, on the file's layout: xyz triples per
 * vertex (pos[3i..3i+2]), weights in percent, no padding. NULL normal
 * inputs (or outputs) skip the normals. Outputs are SoA, n entries. */

/* FullWeightedPart: o = m · p, on = normalise(nm · n). */
void niffi_skin_rigid_ref(const niff_mat34 *m, const niff_mat34 *nm, uint32_t n, const float *pos,
                          const float *nrm, float *const out[6]);

/* WeightedPart (§4.3): vertex i is stored once per node j, in node j's local
 * space, with weight w_ij in percent:
 *   p_i = Σ_j (w_ij / 100) · (M_j · v_ij)
 *   n_i = normalise(Σ_j (w_ij / 100) · (N_j · n_ij))
 * Weights are used as given: a vertex whose weights sum to less than 100 %
 * (real files have ~97.4 %) is pulled towards the origin accordingly. */
void niffi_skin_weighted_ref(uint32_t node_num, uint32_t n, const float *const *pos,
                             const float *const *nrm, const float *const *weight,
                             const niff_mat34 *node_m, const niff_mat34 *node_nm,
                             float *const out[6]);

/* MorphPart: o = m · ((1 − frac) · a + frac · b), normals blended the same
 * way, then nm, then renormalised. */
void niffi_skin_morph_ref(const niff_mat34 *m, const niff_mat34 *nm, uint32_t n, float frac,
                          const float *pos_a, const float *nrm_a, const float *pos_b,
                          const float *nrm_b, float *const out[6]);

#endif
