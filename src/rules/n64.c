/* The N64's limits as functions (rules/n64.h): texel sizes, TMEM budgets and
 * the vertex-buffer batches of a triangle list. */
#include "rules/n64.h"

#include <string.h>

unsigned niffi_n64_texel_bits(uint32_t tex_type)
{
    switch (tex_type & NIFFI_TEX_DEPTH_MASK) {
    case NIFFI_TEX_DEPTH_4: return 4;
    case NIFFI_TEX_DEPTH_8: return 8;
    case NIFFI_TEX_DEPTH_16: return 16;
    case NIFFI_TEX_DEPTH_32: return 32;
    default: return 0;
    }
}

uint64_t niffi_n64_texel_bytes(uint32_t tex_type, uint32_t width, uint32_t height)
{
    uint64_t bits = (uint64_t)width * height * niffi_n64_texel_bits(tex_type);
    return (bits + 7) / 8;
}

uint32_t niffi_n64_tmem_budget(uint32_t tex_type, uint32_t use_color_palette)
{
    int ci = (tex_type & NIFFI_TEX_FORM_MASK) == NIFFI_TEX_FORM_CI;
    return ci || use_color_palette ? NIFFI_N64_TMEM_PALETTE_BYTES : NIFFI_N64_TMEM_BYTES;
}

int niffi_n64_pow2(uint32_t v)
{
    return v != 0 && (v & (v - 1)) == 0;
}

/* Index of v in set[0..n), or n. */
static uint32_t find(const uint32_t *set, uint32_t n, uint32_t v)
{
    uint32_t i = 0;
    while (i < n && set[i] != v) i++;
    return i;
}

int niffi_n64_batches(const uint32_t *tri, size_t tri_num, uint32_t cache, niffi_n64_batch *batch,
                      uint32_t *vtx, niffi_n64_loads *out)
{
    memset(out, 0, sizeof *out);
    if (cache < NIFFI_N64_VTX_CACHE_MIN || cache > NIFFI_N64_VTX_CACHE_MAX) return -1;
    /* the current batch's distinct vertices: in the caller's vtx when given,
     * else here */
    uint32_t own[NIFFI_N64_VTX_CACHE_MAX];
    uint64_t base = 0; /* where the current batch starts in vtx */
    uint32_t n = 0;    /* its distinct vertices */
    uint32_t first = 0;
    for (size_t t = 0; t < tri_num; t++) {
        uint32_t *set = vtx ? vtx + base : own;
        const uint32_t *v = tri + 3 * t;
        /* this triangle's vertices the batch lacks, counted once each */
        uint32_t add[3], k = 0;
        for (int j = 0; j < 3; j++)
            if (find(set, n, v[j]) == n && find(add, k, v[j]) == k) add[k++] = v[j];
        if (n + k > cache) { /* close the batch; the triangle starts the next */
            if (batch) batch[out->batches] = (niffi_n64_batch){first, (uint32_t)t - first, n};
            out->batches++;
            out->vertices += n;
            base += n;
            set = vtx ? vtx + base : own;
            first = (uint32_t)t;
            n = 0;
            k = 0;
            for (int j = 0; j < 3; j++)
                if (find(add, k, v[j]) == k) add[k++] = v[j];
        }
        for (uint32_t j = 0; j < k; j++) set[n++] = add[j];
    }
    if (tri_num > 0) {
        if (batch) batch[out->batches] = (niffi_n64_batch){first, (uint32_t)tri_num - first, n};
        out->batches++;
        out->vertices += n;
    }
    return 0;
}

uint32_t niffi_n64_vtx_commands(uint32_t vtx_num, uint32_t vtx_load)
{
    if (vtx_load == 0) vtx_load = NIFFI_N64_VTX_LOAD_DEFAULT;
    return (vtx_num + vtx_load - 1) / vtx_load;
}
