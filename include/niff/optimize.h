/* niff_optimize: a smaller model that shows the same (`niff optimize`, the
 * SDK's niffopt, for NIFF 1.0 and 2.0; docs/cli.md): duplicate entries of
 * the Vtx, VtxNv, TriNv, VtxColor, TriColor and St groups merged, the
 * groups and names nothing references dropped, and each TriGroup's
 * triangles ordered for an N-entry vertex buffer. Only indices and order
 * change: every posed vertex is bit for bit where it was. What counts as a
 * reference, and what is kept although it may look unused, is in
 * docs/decisions.md ("What niff optimize merges and drops").
 *
 *   niff_optimize_opts o = {0};           // all-zero: a 32-entry buffer
 *   niff_optimize_report r;
 *   if (niff_optimize(f, &o, &r, &err) != 0) ...;
 *   ... niff_optimize_report_free(&r);
 */
#ifndef NIFF_OPTIMIZE_H
#define NIFF_OPTIMIZE_H

#include <stdint.h>

#include "niff/niff.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Orders the tri_num triangles of `tri` (3 vertex ids each, ids 0 ..
 * vtx_num - 1 at `position`, 3 floats each) for a `cache`-entry vertex
 * buffer: order[k] = the triangle drawn k-th. Returns 0, or -1 to keep the
 * order. The same type as niff_n64_order_fn (niff/n64.h). */
typedef int (*niff_optimize_order_fn)(void *user, const uint32_t *tri, uint32_t tri_num,
                                      const float *position, uint32_t vtx_num, uint32_t cache,
                                      uint32_t *order);

enum {
    NIFF_OPTIMIZE_NO_MERGE = 1u << 0, /* keep duplicate entries */
    NIFF_OPTIMIZE_NO_DROP = 1u << 1,  /* keep unreferenced groups and names */
    NIFF_OPTIMIZE_NO_ORDER = 1u << 2  /* keep the triangle order */
};

#define NIFF_OPTIMIZE_DEFAULT_CACHE 32u /* F3DEX's vertex buffer (niff2nvf -vtxcache) */

/* All-zero means the defaults. */
typedef struct niff_optimize_opts {
    uint32_t flags;               /* NIFF_OPTIMIZE_* */
    uint32_t cache;               /* vertex buffer entries, 3..1024; 0: 32 */
    niff_optimize_order_fn order; /* a better order to try (meshoptimizer's); NULL: none */
    void *order_user;
    niff_allocator allocator; /* scratch memory (the model's own comes from its arena) */
} niff_optimize_opts;

/* One TriGroup: N64 vertices (distinct vertex / St / normal / colour
 * combinations) and the loads of an N-entry buffer, before and after. */
typedef struct niff_optimize_tri_group {
    uint32_t index;     /* in the model before */
    uint32_t new_index; /* after; NIFF_NONE when dropped */
    uint32_t tri_num;
    uint32_t vertices, new_vertices;
    uint32_t loads, new_loads;
    uint32_t order_kept; /* 1: shown translucent, or its Parts are shared: order not changed */
} niff_optimize_tri_group;

/* What went, per kind of group: NIFF_OPTIMIZE_VTX .. NIFF_OPTIMIZE_WEIGHT. */
enum {
    NIFF_OPTIMIZE_VTX,
    NIFF_OPTIMIZE_VTX_NV,
    NIFF_OPTIMIZE_TRI_NV,
    NIFF_OPTIMIZE_VTX_COLOR,
    NIFF_OPTIMIZE_TRI_COLOR,
    NIFF_OPTIMIZE_ST,
    NIFF_OPTIMIZE_WEIGHT, /* WeightGroups are dropped when unused, never merged */
    NIFF_OPTIMIZE_KIND_COUNT
};

typedef struct niff_optimize_report {
    uint32_t cache;                                    /* the buffer the loads are counted for */
    uint64_t entries_merged[NIFF_OPTIMIZE_KIND_COUNT]; /* duplicate entries removed */
    uint32_t groups_dropped[NIFF_OPTIMIZE_KIND_COUNT]; /* unreferenced groups removed */
    uint32_t names_dropped;                            /* unreferenced NameList entries */
    uint32_t groups_kept_aligned; /* groups not merged: index-aligned with others (envelopes) */
    uint64_t loads, new_loads;    /* over every TriGroup */
    uint32_t tri_group_num;
    niff_optimize_tri_group *tri_group; /* one per TriGroup before */
    niff_allocator allocator_;          /* internal */
} niff_optimize_report;

/* Optimises model f in place. Returns 0, or -1 with *err: E0206 (options
 * out of range), E0204 (out of memory; the model may then be partly
 * changed), E1011 (an index the merge would follow is out of range: the
 * model does not check; nothing changed). */
int niff_optimize(niff_file *f, const niff_optimize_opts *opts, niff_optimize_report *report,
                  niff_error *err);

void niff_optimize_report_free(niff_optimize_report *report);

#ifdef __cplusplus
}
#endif

#endif
