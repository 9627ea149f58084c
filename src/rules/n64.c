/* The N64's limits as functions (rules/n64.h): texel sizes, TMEM budgets and
 * the vertex-buffer batches of a triangle list. */
#include "rules/n64.h"

#include <string.h>

#include "util/alloc.h"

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

/* ---- triangle orders ------------------------------------------------------------- */

/* The built-in order: batches grown one triangle at a time, each time the
 * unused triangle that shares vertices with the batch and needs the fewest
 * new ones (the lowest index on a tie), a new batch from the first unused
 * triangle when none fits. */
int niffi_n64_greedy_order(const niff_allocator *a, const uint32_t *tri, uint32_t tri_num,
                           uint32_t vtx_num, uint32_t cache, uint32_t *order)
{
    size_t n3 = 3 * (size_t)tri_num;
    uint32_t *start = niffi_calloc(a, (size_t)vtx_num + 1, sizeof *start);
    uint32_t *adj = niffi_malloc(a, (n3 ? n3 : 1) * sizeof *adj);
    uint32_t *stamp = niffi_calloc(a, vtx_num ? vtx_num : 1, sizeof *stamp);
    unsigned char *used = niffi_calloc(a, tri_num ? tri_num : 1, 1);
    int rc = -1;
    if (!start || !adj || !stamp || !used) goto done;
    for (size_t i = 0; i < n3; i++) start[tri[i] + 1]++;
    for (uint32_t v = 0; v < vtx_num; v++) start[v + 1] += start[v];
    uint32_t *fill = stamp; /* borrowed, zeroed again below */
    for (size_t i = 0; i < n3; i++) adj[start[tri[i]] + fill[tri[i]]++] = (uint32_t)(i / 3);
    memset(stamp, 0, (vtx_num ? vtx_num : 1) * sizeof *stamp);
    uint32_t batch = 1, in_batch = 0, next = 0, k = 0;
    uint32_t members[NIFFI_N64_VTX_CACHE_MAX];
    while (k < tri_num) {
        /* the best triangle touching the batch */
        uint32_t best = UINT32_MAX, best_new = 4;
        for (uint32_t m = 0; m < in_batch && best_new > 0; m++) {
            uint32_t v = members[m];
            for (uint32_t e = start[v]; e < start[v + 1]; e++) {
                uint32_t t = adj[e];
                if (used[t]) continue;
                uint32_t fresh = 0;
                for (int c = 0; c < 3; c++) {
                    uint32_t w = tri[3 * (size_t)t + (size_t)c];
                    int dup = (c > 0 && w == tri[3 * (size_t)t]) ||
                              (c > 1 && w == tri[3 * (size_t)t + 1]);
                    fresh += stamp[w] != batch && !dup;
                }
                if (in_batch + fresh > cache) continue;
                if (fresh < best_new || (fresh == best_new && t < best)) {
                    best = t;
                    best_new = fresh;
                }
            }
        }
        if (best == UINT32_MAX) {
            while (used[next]) next++;
            best = next;
            batch++;
            in_batch = 0;
        }
        used[best] = 1;
        order[k++] = best;
        for (int c = 0; c < 3; c++) {
            uint32_t w = tri[3 * (size_t)best + (size_t)c];
            if (stamp[w] != batch) {
                stamp[w] = batch;
                members[in_batch++] = w;
            }
        }
    }
    rc = 0;
done:
    niffi_free(a, start);
    niffi_free(a, adj);
    niffi_free(a, stamp);
    niffi_free(a, used);
    return rc;
}

/* Vertex loads of the triangles in `order` (NULL: as they are). */
static uint64_t loads_of(const niff_allocator *a, const uint32_t *tri, uint32_t tri_num,
                         const uint32_t *order, uint32_t cache, int *oom)
{
    uint32_t *t = NULL;
    if (order) {
        t = niffi_malloc(a, 3 * (size_t)tri_num * sizeof *t);
        if (!t) {
            *oom = 1;
            return 0;
        }
        for (uint32_t k = 0; k < tri_num; k++)
            memcpy(t + 3 * (size_t)k, tri + 3 * (size_t)order[k], 12);
    }
    niffi_n64_loads l;
    niffi_n64_batches(t ? t : tri, tri_num, cache, NULL, NULL, &l);
    niffi_free(a, t);
    return l.batches;
}

int niffi_n64_best_order(const niff_allocator *a, const uint32_t *id, uint32_t tri_num,
                         const float *position, uint32_t vtx_num, uint32_t cache,
                         niffi_n64_order_fn fn, void *user, uint32_t *order, uint64_t *before,
                         uint64_t *after)
{
    int oom = 0;
    for (uint32_t k = 0; k < tri_num; k++) order[k] = k;
    *before = *after = loads_of(a, id, tri_num, NULL, cache, &oom);
    uint32_t *cand = niffi_malloc(a, (tri_num ? tri_num : 1) * sizeof *cand);
    if (!cand) return -1;
    for (int which = 0; which < 2 && !oom; which++) {
        int got;
        if (which == 0)
            got = niffi_n64_greedy_order(a, id, tri_num, vtx_num, cache, cand) == 0;
        else
            got = fn && fn(user, id, tri_num, position, vtx_num, cache, cand) == 0;
        if (which == 0 && !got) oom = 1;
        if (!got) continue;
        /* a permutation? (an order function's output is not trusted) */
        unsigned char *seen = niffi_calloc(a, tri_num ? tri_num : 1, 1);
        int ok = seen != NULL;
        for (uint32_t k = 0; ok && k < tri_num; k++) {
            ok = cand[k] < tri_num && !seen[cand[k]];
            if (ok) seen[cand[k]] = 1;
        }
        niffi_free(a, seen);
        if (!ok) continue;
        uint64_t l = loads_of(a, id, tri_num, cand, cache, &oom);
        if (!oom && l < *after) {
            *after = l;
            memcpy(order, cand, tri_num * sizeof *cand);
        }
    }
    niffi_free(a, cand);
    return oom ? -1 : 0;
}
