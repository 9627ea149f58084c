/* The envelope compile step's internals, shared by the files that make it
 * up (internal; include/niff/eval.h, docs/eval.md):
 *
 *   compile.c          the public entry points: niff_envelope_compile runs
 *                      the three passes below; free, output size, part lookup
 *   compile_check.c    pass 1: every part's node, group, table_num and
 *                      alignment checks (the shared rules of src/rules/), as
 *                      errors on the offending field; the compile errors
 *   copies.c           whether a WeightedPart's per-node copies are one copy
 *                      moved by a fixed transform per node (src/eval/fit.h),
 *                      and the weights of its normals when they are not
 *                      index-aligned with its vertices
 *   compile_streams.c  pass 2 and 3: the output layout, the streams' plan and
 *                      sizes, filling the chunked streams (envelope.h), units
 *
 * Compile checks every index and alignment rule the evaluation relies on
 * and copies the data, so the per-call path reads only its own buffers and
 * the caller's matrices: no checks, no allocation. It also decides, per
 * WeightedPart, whether the per-node copies are one copy moved by a fixed
 * transform per node (then the stream holds that one copy and the
 * weights), and picks the kernels' instruction-set level. Every float
 * array (compiled and output) starts at a multiple of NIFFI_ARRAY_ALIGN
 * floats, so with a 64-byte aligned buffer the kernels see 64-byte aligned
 * arrays. */
#ifndef NIFF_COMPILE_INTERNAL_H
#define NIFF_COMPILE_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "niff/eval.h"

#include "eval/envelope.h"
#include "eval/skin.h"
#include "format/schema.h"
#include "util/error.h"

#define NIFFI_ARRAY_ALIGN 16u /* floats: 64 bytes */

/* How a WeightedPart is evaluated, decided before the buffer is sized. */
typedef struct w_plan {
    int one_copy;         /* blend streams from node 0's copy (else per node) */
    niffi_skin_mat *copy; /* one_copy: per node its copy transform; NULL: all the same */
} w_plan;

/* ------------------------------------------------------------ compile state */

typedef struct compile_ctx {
    const niff_file *f;
    const niff_envelope *env;
    uint32_t env_index;
    struct niffi_compiled_envelope *in;
    const niff_eval_opts *opts; /* resolved: never NULL */
    niff_error *err;
    int failed;
    float *buf;           /* compiled buffer (aligned) being filled */
    size_t used;          /* floats of it handed out */
    size_t out_used;      /* output layout assigned so far */
    uint32_t flags;       /* NIFF_EVAL_* */
    w_plan *wplan;        /* weighted_part_num */
    uint32_t *slot_of;    /* node id -> matrix slot, NIFF_NONE while unused */
    uint32_t *slot_store; /* the parts' slot lists */
    size_t slot_used;
    /* the part being checked, for the paths and offsets of its errors */
    const niffi_type *part_type;
    const void *part;
    const char *part_name; /* "weighted_part" */
    uint32_t part_index;
} compile_ctx;

/* n rounded up to a multiple of NIFFI_ARRAY_ALIGN. */
static inline size_t niffi_compile_round_up(size_t n)
{
    return (n + (NIFFI_ARRAY_ALIGN - 1u)) & ~(size_t)(NIFFI_ARRAY_ALIGN - 1u);
}

/* ---------------------------------------------------- compile_check.c */

/* An error without a field (out of memory, no such envelope); only the
 * first error of a compile is kept. */
void niffi_compile_fail_at(compile_ctx *c, niff_code code, const char *path, const char *fmt, ...)
    NIFFI_PRINTF(4, 5);

/* Check part k of its kind and fill its niff_eval_part (kind, index, name,
 * vtx_num, nv_num, node_num) and its node ids into node_store; on a
 * violation c->failed is set and c->err names the field. */
void niffi_compile_check_fw(compile_ctx *c, uint32_t k, niff_eval_part *ep, uint32_t *node_store);
void niffi_compile_check_w(compile_ctx *c, uint32_t k, niff_eval_part *ep, uint32_t *node_store);
void niffi_compile_check_m(compile_ctx *c, uint32_t k, niff_eval_part *ep, uint32_t *node_store);

/* ----------------------------------------------------------- copies.c */

/* The weights (percent) the normals of WeightedPart k take when they are
 * not index-aligned with its n vertices; NULL when memory runs out. */
float *niffi_compile_normal_weights(const compile_ctx *c, uint32_t k, uint32_t n, uint32_t nn);

/* Whether WeightedPart k's per-node copies fit one copy + a transform per
 * node; *copy gets the transforms (NULL: all node 0's copy). */
int niffi_compile_consistent_copies(compile_ctx *c, uint32_t k, uint32_t n, uint32_t nn,
                                    niffi_skin_mat **copy);

/* -------------------------------------------------- compile_streams.c */

/* Output arrays of one part. */
void niffi_compile_layout_part(compile_ctx *c, niff_eval_part *p);

/* Counts the streams of part ep and their floats; a WeightedPart first
 * gets its plan. */
void niffi_compile_plan_part(compile_ctx *c, const niff_eval_part *ep, size_t *floats,
                             uint32_t *streams);

/* Pass 3: the streams of part `at` (of each kind), filled from the file. */
void niffi_compile_fill_fw(compile_ctx *c, uint32_t at);
void niffi_compile_fill_w(compile_ctx *c, uint32_t at);
void niffi_compile_fill_m(compile_ctx *c, uint32_t at);

/* Cuts the streams into units and sums their costs; 0 when out of memory. */
int niffi_compile_make_units(compile_ctx *c);

#endif
