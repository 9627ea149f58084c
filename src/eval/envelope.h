/* The compiled form of an envelope (internal): what niff_envelope_compile
 * (compile.c) builds and niff_envelope_evaluate (sweep.c) runs.
 *
 * Each part becomes one or two streams: chunked kernel input (skin.h) with
 * the kernel to run and where its results go; positions and normals share
 * a stream when the part's normals are index-aligned with its vertices,
 * else each has its own. Streams are cut into units of at most
 * NIFFI_UNIT_CHUNKS chunks, the pieces that evaluation hands to threads;
 * one evaluation sweeps the units in order, so parts of any size cost one
 * kernel call per unit and nothing per part.
 *
 * Per evaluation the node matrices (and their normal matrices, computed
 * once per node, not per part) go into the output buffer's working space
 * at mat_at: mat_num niffi_skin_mat, slot s for node mat_node[s], then a
 * stamp of NIFFI_MAT_STAMP words (sweep.c) that says the slots hold what
 * an evaluation with this layout wrote: a node whose world matrix is the
 * one in its slot keeps its normal matrix. */
#ifndef NIFF_ENVELOPE_H
#define NIFF_ENVELOPE_H

#include <stdint.h>

#include "eval/skin.h"
#include "niff/eval.h"
#include "util/arena.h"

enum { NIFFI_STREAM_RIGID, NIFFI_STREAM_MORPH, NIFFI_STREAM_BLEND, NIFFI_STREAM_PERNODE };

/* Chunks per unit (1024 vertices): small enough to balance two or more
 * threads on one big part, large enough that the per-call cost vanishes. */
#define NIFFI_UNIT_CHUNKS 64u

/* Most nodes of a one-copy WeightedPart whose copies need transforms: the
 * products matrix · copy transform are made per unit on the stack. */
#define NIFFI_BLEND_COPY_MAX 8u

/* Floats of one matrix slot, and 32-bit words of the stamp after them. */
#define NIFFI_SKIN_MAT_FLOATS (sizeof(niffi_skin_mat) / sizeof(float))
#define NIFFI_MAT_STAMP       4u

typedef struct niffi_stream {
    uint32_t kind;  /* NIFFI_STREAM_* */
    uint32_t attrs; /* NIFFI_SKIN_POS and / or NIFFI_SKIN_NRM */
    uint32_t part;  /* index in niff_compiled_envelope.part */
    uint32_t chunks, arrays;
    /* chunks · arrays · 16 floats (skin.h); morph: table_num such tables */
    const float *data;
    uint32_t node_num;    /* blend, pernode: the part's nodes; rigid, morph: 1 */
    const uint32_t *slot; /* node_num matrix slots (morph: node0's) */
    /* blend: per node its copy transform (m: positions, n: normals),
     * or NULL when every node's copy is node 0's */
    const niffi_skin_mat *copy;
    uint32_t table_num; /* morph */
    size_t out[6];      /* output offsets of x y z nx ny nz (those in attrs) */
} niffi_stream;

/* Chunks [first, first + count) of one stream. */
typedef struct niffi_unit {
    uint32_t stream, first, count;
} niffi_unit;

struct niffi_compiled_envelope {
    niffi_arena *arena;
    const niffi_skin_kernels *kernels;
    niff_eval_part *part; /* = niff_compiled_envelope.part */
    niffi_stream *stream;
    uint32_t stream_num;
    niffi_unit *unit;
    uint32_t unit_num;
    /* begin[u]: the cost of units 0 .. u−1 (about the floats they move);
     * cost_total: of all. Tasks take equal shares of it. */
    uint64_t *begin;
    uint64_t cost_total;
    uint32_t *mat_node; /* node id of each matrix slot */
    uint32_t mat_num;
    size_t mat_at; /* output offset of the matrices */
    int morph_interior, morph_nearest;
};

#endif
