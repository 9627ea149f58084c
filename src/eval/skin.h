/* Envelope System evaluation kernels (internal; spec §4.2-4.4, §6).
 *
 * The kernels work on flat structure-of-arrays (SoA) float buffers that a
 * compile step prepares once per part; per call they take node matrices
 * (niffi_mat34, see mat.h) and write positions and normals. Nothing here
 * allocates. Every kernel has a plain per-vertex reference version
 * (niffi_skin_*_ref) that tests compare against and the benchmark uses as a
 * baseline.
 *
 * Common rules:
 * - Output arrays must not overlap any input array (the kernels use
 *   restrict). Arrays need no particular alignment, but give the SoA inputs
 *   and the outputs 64-byte alignment where you can: AVX2 / AVX-512 builds
 *   otherwise split a cache line on every other or every vector access.
 *   (The compiled weighted data aligns itself.) No stack scratch beyond
 *   384 bytes; the kernels are reentrant and thread-safe on distinct
 *   outputs.
 * - Normals are optional: pass NULL for the input nx (or the output onx) and
 *   no normal is read or written; the normal matrix may then be NULL too.
 * - Normals are transformed by the normal matrix (niffi_mat34_normal) and
 *   renormalised; a normal that comes out as (0, 0, 0) stays (0, 0, 0), no
 *   NaN. The optimised kernels also give (0, 0, 0) for a transformed normal
 *   shorter than 1.1e-19 (the reference kernels still normalise it).
 * - Optimised and reference kernels agree to about 1e-6 relative; they are
 *   not bit-identical (summation order, FMA where the target has it, and a
 *   Newton-refined reciprocal square root that vectorises where 1/sqrtf
 *   does not under the default -fmath-errno). */
#ifndef NIFF_SKIN_H
#define NIFF_SKIN_H

#include <stddef.h>
#include <stdint.h>

#include "eval/mat.h"

/* ------------------------------------------------------------------ rigid */

/* FullWeightedPart (§4.2): every vertex follows one node 100 %.
 * o = m · p for the n positions; on = normalise(nm · n) for the normals. */
void niffi_skin_rigid(const niffi_mat34 *m, const niffi_mat34 *nm, uint32_t n, const float *px,
                      const float *py, const float *pz, const float *nx, const float *ny,
                      const float *nz, float *ox, float *oy, float *oz, float *onx, float *ony,
                      float *onz);
void niffi_skin_rigid_ref(const niffi_mat34 *m, const niffi_mat34 *nm, uint32_t n, const float *px,
                          const float *py, const float *pz, const float *nx, const float *ny,
                          const float *nz, float *ox, float *oy, float *oz, float *onx, float *ony,
                          float *onz);

/* --------------------------------------------------------------- weighted */

/* WeightedPart (§4.3): vertex i is stored once per node j, in node j's local
 * space, with weight w_ij in percent. The result is
 *   p_i = Σ_j (w_ij / 100) · (M_j · v_ij)
 *   n_i = normalise(Σ_j (w_ij / 100) · (N_j · n_ij))
 * Weights are used as given: a vertex whose weights sum to less than 100 %
 * (real files have ~97.4 %) is pulled towards the origin accordingly.
 *
 * Compiled layout (one float buffer, read strictly front to back):
 * vertices are padded with zero weights to vtx_pad, a multiple of
 * NIFFI_SKIN_PAD, and cut into blocks of NIFFI_SKIN_BLOCK vertices (the last
 * block holds nb = vtx_pad - b·NIFFI_SKIN_BLOCK). Block b starts at float
 * b · NIFFI_SKIN_BLOCK · node_num · stride; inside it node j's record starts
 * at j · stride · nb and holds `stride` arrays of nb floats each:
 *   w·x, w·y, w·z, w            (stride 4: positions only)
 *   w·x, w·y, w·z, w, w·nx, w·ny, w·nz   (stride 7: with normals)
 * with w = w_ij / 100. Per node the kernel then computes
 *   p += M3x3 · (w·v) + w · t   and   n += N3x3 · (w·n)
 * with two nodes' matrices held in registers while it sweeps a block.
 * The data starts at the first 64-byte boundary of the caller's buffer
 * (niffi_skin_weighted_size counts 15 floats of slack for that), so every
 * array is 64-byte aligned whatever the allocator returned. */
#define NIFFI_SKIN_BLOCK 512u
#define NIFFI_SKIN_PAD   16u

typedef struct niffi_skin_weighted_part {
    const float *data; /* the compiled buffer, layout above */
    uint32_t node_num; /* nodes (slots n + e of the WeightedPart) */
    uint32_t vtx_num;  /* vertices, = the length of every output array */
    uint32_t vtx_pad;  /* vtx_num rounded up to NIFFI_SKIN_PAD */
    uint32_t stride;   /* arrays per node record: 7 with normals, 4 without */
} niffi_skin_weighted_part;

/* Floats that the compiled buffer needs (the layout above plus 15 floats of
 * alignment slack; 0 for a part with no vertices or no nodes). Returns 0
 * (and *floats = 0) when the size does not fit in size_t, else 1. */
int niffi_skin_weighted_size(uint32_t node_num, uint32_t vtx_num, int with_normals, size_t *floats);

/* Fills buf (buf_floats floats, at least niffi_skin_weighted_size) and *part
 * from plain per-node inputs, as the file stores them:
 *   pos[j]    vtx_num xyz triples: node j's VtxGroup (local space of node j)
 *   nrm       NULL (no normals), or nrm[j]: vtx_num xyz triples (VtxNvGroup)
 *   weight[j] vtx_num percents (WeightGroup)
 * Returns 1, or 0 (part zeroed, buf untouched) if buf is too small or the
 * size overflows. part->data points into buf (at its first 64-byte
 * boundary), and buf must outlive the part. buf needs no alignment. */
int niffi_skin_weighted_build(niffi_skin_weighted_part *part, float *buf, size_t buf_floats,
                              uint32_t node_num, uint32_t vtx_num, const float *const *pos,
                              const float *const *nrm, const float *const *weight);

/* Evaluates a compiled part. node_m[j] / node_nm[j] are node j's matrix and
 * normal matrix (j in slot order). Writes part->vtx_num entries of every
 * output array. Normals are written only if the part has them (stride 7)
 * and onx is not NULL. A part with node_num 0 yields zeros. */
void niffi_skin_weighted(const niffi_skin_weighted_part *part, const niffi_mat34 *node_m,
                         const niffi_mat34 *node_nm, float *ox, float *oy, float *oz, float *onx,
                         float *ony, float *onz);

/* Reference: the same result straight from the plain inputs of
 * niffi_skin_weighted_build (no compile step, no blocking). */
void niffi_skin_weighted_ref(uint32_t node_num, uint32_t vtx_num, const float *const *pos,
                             const float *const *nrm, const float *const *weight,
                             const niffi_mat34 *node_m, const niffi_mat34 *node_nm, float *ox,
                             float *oy, float *oz, float *onx, float *ony, float *onz);

/* ------------------------------------------------------------------ morph */

/* MorphPart (§4.4, §6): table_num ∈ {9, 17, 33, 65} tables, entry t at angle
 * t · 180 / (table_num − 1) degrees, all in node0's local space.
 *
 * Selection for an angle theta_deg (computed by the caller, §6.2): with
 * f = theta_deg · (table_num − 1) / 180 clamped to [0, table_num − 1]
 * (a NaN angle counts as 0),
 *   linear  (nearest == 0): i0 = ⌊f⌋, i1 = min(i0 + 1, table_num − 1),
 *                            frac = f − ⌊f⌋ (0 at the last entry)
 *   nearest (nearest != 0): i0 = i1 = ⌊f + 0.5⌋ (halves round up), frac = 0
 * table_num < 2 gives i0 = i1 = 0, frac = 0 (the caller validates
 * table_num; any value >= 2 works). */
void niffi_morph_select(uint32_t table_num, float theta_deg, int nearest, uint32_t *i0,
                        uint32_t *i1, float *frac);

/* One table entry as SoA arrays; nx == NULL means no normals. */
typedef struct niffi_skin_soa {
    const float *px, *py, *pz;
    const float *nx, *ny, *nz;
} niffi_skin_soa;

/* o = m · ((1 − frac) · a + frac · b) for the n positions; normals blended
 * the same way, then nm, then renormalised. Normals are written only if
 * both a->nx and b->nx and onx are non-NULL. frac <= 0 reads only a,
 * frac >= 1 only b (then it costs the same as niffi_skin_rigid). */
void niffi_skin_morph(const niffi_mat34 *m, const niffi_mat34 *nm, uint32_t n,
                      const niffi_skin_soa *a, const niffi_skin_soa *b, float frac, float *ox,
                      float *oy, float *oz, float *onx, float *ony, float *onz);
void niffi_skin_morph_ref(const niffi_mat34 *m, const niffi_mat34 *nm, uint32_t n,
                          const niffi_skin_soa *a, const niffi_skin_soa *b, float frac, float *ox,
                          float *oy, float *oz, float *onx, float *ony, float *onz);

#endif
