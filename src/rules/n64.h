/* What the Nintendo 64 and the SDK's converter (niff2nvf) impose on a NIFF
 * file, said once for every pass that needs it: `niff check --target n64`,
 * `niff import --target n64`, `niff optimize` and the NVF writer. The numbers
 * and where they come from are explained for users in docs/n64.md.
 *
 * The vertex-buffer rule (niffi_n64_batches) is the one place that decides
 * how a triangle list in its order is cut into the vertex loads the converter
 * makes; the checker counts them, the optimiser compares orders with it and
 * the NVF writer packs its vertex groups from its batches. */
#ifndef NIFFI_RULES_N64_H
#define NIFFI_RULES_N64_H

#include <stddef.h>
#include <stdint.h>

#include "niff/niff.h"

/* ---- coordinates ------------------------------------------------------------------ */

/* A position is stored as a signed 16-bit integer after multiplying by the
 * converter's scale (niff2nvf -scale, default 20; it multiplies by -scale,
 * and the runtime truncates toward zero). So at scale s a coordinate must lie
 * within +-NIFFI_N64_S16_MAX / s and the shape is quantised to 1/s. */
#define NIFFI_N64_S16_MAX       32767
#define NIFFI_N64_S16_MIN       (-32768)
#define NIFFI_N64_SCALE_DEFAULT 20.0

/* ---- vertex buffer ---------------------------------------------------------------- */

/* F3DEX holds 32 vertices (niff2nvf -vtxcache; 64 for F3DLX.Rej, 80 for F3DLP);
 * one gsSPVertex loads at most -vtxload (default 32) of them. */
#define NIFFI_N64_VTX_CACHE_DEFAULT 32u
#define NIFFI_N64_VTX_LOAD_DEFAULT  32u
#define NIFFI_N64_VTX_CACHE_MIN     3u /* one triangle must fit */
#define NIFFI_N64_VTX_CACHE_MAX     1024u

/* ---- textures --------------------------------------------------------------------- */

#define NIFFI_N64_TMEM_BYTES         4096u /* texture memory */
#define NIFFI_N64_TMEM_PALETTE_BYTES 2048u /* texels' share when a palette takes the other half */
#define NIFFI_N64_CI4_COLORS         16u   /* palette entries of a CI4 / CI8 texture */
#define NIFFI_N64_CI8_COLORS         256u

/* tex_type = form | depth (layout §3.12). */
#define NIFFI_TEX_FORM_MASK  0xffu
#define NIFFI_TEX_FORM_I     0x0u
#define NIFFI_TEX_FORM_IA    0x1u
#define NIFFI_TEX_FORM_CI    0x2u
#define NIFFI_TEX_FORM_YUV   0x3u
#define NIFFI_TEX_FORM_RGB   0x4u
#define NIFFI_TEX_FORM_RGBA  0x5u
#define NIFFI_TEX_DEPTH_MASK 0xff00u
#define NIFFI_TEX_DEPTH_4    0x0u
#define NIFFI_TEX_DEPTH_8    0x100u
#define NIFFI_TEX_DEPTH_16   0x200u
#define NIFFI_TEX_DEPTH_32   0x400u

/* Bits per texel of a tex_type (4, 8, 16 or 32); 0 for a depth word that is
 * none of TEX_DEPTH_4/8/16/32. */
unsigned niffi_n64_texel_bits(uint32_t tex_type);
/* Bytes of TMEM a width x height tile of tex_type takes (texels only, rounded
 * up to whole bytes). */
uint64_t niffi_n64_texel_bytes(uint32_t tex_type, uint32_t width, uint32_t height);
/* TMEM the texels may take: 4096 bytes, 2048 with a palette (a CI tex_type or
 * use_color_palette). */
uint32_t niffi_n64_tmem_budget(uint32_t tex_type, uint32_t use_color_palette);
/* 1 when v is a power of two (1, 2, 4, ...). */
int niffi_n64_pow2(uint32_t v);

/* ---- memory ----------------------------------------------------------------------- */

#define NIFFI_N64_RDRAM_BYTES            (4u * 1024u * 1024u) /* 8 MB with the Expansion Pak */
#define NIFFI_N64_RDRAM_EXPANDED_BYTES   (8u * 1024u * 1024u)
#define NIFFI_N64_FRAMEBUFFER_BYTES      (320u * 240u * 2u) /* one 320x240 16-bit buffer */
#define NIFFI_N64_ZBUFFER_BYTES          (320u * 240u * 2u)
#define NIFFI_N64_VTX_BYTES              16u /* one Vtx of the Vtx table */
#define NIFFI_N64_DL_CMD_BYTES           8u  /* one display-list command */
#define NIFFI_N64_BUDGET_PERCENT_DEFAULT 50u /* check warns past this share of RDRAM */

/* ---- the vertex-buffer rule ------------------------------------------------------- */

/* One batch: triangles [first_tri, first_tri + tri_num) of the list, drawn
 * after one load of their vtx_num distinct vertices. */
typedef struct niffi_n64_batch {
    uint32_t first_tri, tri_num;
    uint32_t vtx_num;
} niffi_n64_batch;

/* What cutting a triangle list into batches costs. */
typedef struct niffi_n64_loads {
    uint32_t batches;  /* vertex loads (a batch of more than -vtxload vertices is more
                          than one gsSPVertex; see niffi_n64_vtx_commands) */
    uint64_t vertices; /* vertices loaded, summed over the batches */
} niffi_n64_loads;

/* Cuts the tri_num triangles of `tri` (3 vertex indices each, in drawing
 * order) into batches the way the converter loads them: greedily, a triangle
 * joins the current batch while the batch's distinct vertices with the
 * triangle's still fit `cache` entries, and starts a new batch otherwise.
 * A vertex used by two batches is loaded twice; a degenerate triangle's
 * repeated index counts once.
 *
 * batch (NULL or room for tri_num) receives the batches; vtx (NULL or room
 * for 3 * tri_num) receives each batch's distinct vertex indices in the order
 * they are first used, batch after batch (batch b's at the sum of the earlier
 * vtx_num), which is the order they are loaded into the buffer. Returns 0, or
 * -1 when cache is outside NIFFI_N64_VTX_CACHE_MIN..MAX (then *out is zero and
 * nothing is written). No allocation. */
int niffi_n64_batches(const uint32_t *tri, size_t tri_num, uint32_t cache, niffi_n64_batch *batch,
                      uint32_t *vtx, niffi_n64_loads *out);

/* ---- triangle orders for the vertex buffer ----------------------------------------- */

/* Orders tri_num triangles (3 vertex ids each, ids 0 .. vtx_num - 1 at
 * `position`, 3 floats each) for a `cache`-entry buffer: order[k] = the
 * triangle drawn k-th. 0, or -1 to keep the order. The same type as
 * niff_n64_order_fn (niff/n64.h) and niff_optimize_opts.order. */
typedef int (*niffi_n64_order_fn)(void *user, const uint32_t *tri, uint32_t tri_num,
                                  const float *position, uint32_t vtx_num, uint32_t cache,
                                  uint32_t *order);

/* The built-in order: batches grown one triangle at a time, each time the
 * unused triangle that shares vertices with the batch and needs the fewest
 * new ones (the lowest index on a tie), a new batch from the first unused
 * triangle when none fits. 0, or -1 out of memory. */
int niffi_n64_greedy_order(const niff_allocator *a, const uint32_t *tri, uint32_t tri_num,
                           uint32_t vtx_num, uint32_t cache, uint32_t *order);

/* The order with the fewest vertex loads (niffi_n64_batches) of: the order
 * as it is, the built-in one and fn's (NULL: none; an answer that is no
 * permutation is ignored), the earlier on a tie, into order; *before and
 * *after the loads of the order as it is and of the one chosen. 0, or -1
 * out of memory. */
int niffi_n64_best_order(const niff_allocator *a, const uint32_t *id, uint32_t tri_num,
                         const float *position, uint32_t vtx_num, uint32_t cache,
                         niffi_n64_order_fn fn, void *user, uint32_t *order, uint64_t *before,
                         uint64_t *after);

/* gsSPVertex commands for a batch of vtx_num vertices when one command loads
 * at most vtx_load (0: NIFFI_N64_VTX_LOAD_DEFAULT). */
uint32_t niffi_n64_vtx_commands(uint32_t vtx_num, uint32_t vtx_load);

#endif
