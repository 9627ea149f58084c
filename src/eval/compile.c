/* Envelope compile (include/niff/eval.h, docs/eval.md): check one Envelope
 * and copy it into the chunked streams of envelope.h, once; evaluation
 * (sweep.c) then deforms it per call with the kernels of skin.h. The
 * passes are in compile_check.c, copies.c and compile_streams.c
 * (compile_internal.h says what each does); here the public entry points
 * that run them. */
#include <string.h>

#include "niff/eval.h"

#include "eval/compile_internal.h"
#include "util/alloc.h"
#include "util/arena.h"
#include "util/error.h"

/* ----------------------------------------------------------------- compile */

niff_compiled_envelope *niff_envelope_compile(const niff_file *f, uint32_t envelope_index,
                                              const niff_eval_opts *opts, niff_error *err)
{
    compile_ctx c;
    niff_compiled_envelope *env = NULL;
    struct niffi_compiled_envelope *in = NULL;
    size_t floats = 0, bytes;
    uint32_t part_num, node_total, k, at, streams = 0;
    uint32_t *nodes;
    niff_eval_part *parts;
    memset(&c, 0, sizeof c);
    c.f = f;
    c.err = err;
    c.env_index = envelope_index;
    niff_eval_opts o;
    memset(&o, 0, sizeof o);
    if (opts) o = *opts;
    c.opts = &o;
    niffi_error_clear(err);
    if (!f) {
        niffi_error_set(err, NIFF_E_INVALID_ARGUMENT, 0, 0, "", "no file");
        return NULL;
    }
    if (envelope_index >= f->envelope_list.envelope_num) {
        niffi_compile_fail_at(&c, NIFF_E_REF_ENVELOPE, "EnvelopeList",
                              "envelope %u out of range (%u envelopes)", (unsigned)envelope_index,
                              (unsigned)f->envelope_list.envelope_num);
        return NULL;
    }
    c.env = &f->envelope_list.envelope[envelope_index];
    env = niffi_calloc(&o.allocator, 1, sizeof *env);
    in = niffi_calloc(&o.allocator, 1, sizeof *in);
    if (env) env->opts = o, env->internal_ = in; /* opts first: the free uses its allocator */
    if (!env || !in ||
        !(in->arena =
              niffi_arena_new(o.max_alloc ? o.max_alloc : NIFF_DEFAULT_MAX_ALLOC, &o.allocator)))
        goto oom;
    c.in = in;
    env->envelope_index = envelope_index;
    env->node_num = niff_node_num(f);
    c.flags = env->opts.flags;
    in->kernels = niffi_skin_kernels_get(env->opts.simd);
    env->simd = in->kernels->level;
    in->morph_interior = env->opts.morph_angle == NIFF_MORPH_ANGLE_INTERIOR;
    in->morph_nearest = env->opts.morph_interp == NIFF_MORPH_INTERP_NEAREST;
    env->full_weighted_part_num = c.env->full_weighted_part_num;
    env->weighted_part_num = c.env->weighted_part_num;
    env->morph_part_num = c.env->morph_part_num;
    /* counts of one envelope are bounded by the reader's max_count, so the
     * sums below fit comfortably (checked all the same) */
    part_num = c.env->full_weighted_part_num + c.env->weighted_part_num + c.env->morph_part_num;
    env->part_num = part_num;
    {
        size_t nt = (size_t)c.env->full_weighted_part_num + 2u * (size_t)c.env->morph_part_num;
        for (k = 0; k < c.env->weighted_part_num; k++)
            nt += c.env->weighted_part[k].affected_node_num;
        if (nt > UINT32_MAX / 2u || part_num < c.env->full_weighted_part_num) goto oom;
        node_total = (uint32_t)nt;
    }
    if (!niffi_mul_size(part_num ? part_num : 1, sizeof *parts, &bytes) ||
        !(parts = niffi_arena_alloc(in->arena, bytes)))
        goto oom;
    if (!niffi_mul_size(node_total ? node_total : 1, sizeof *nodes, &bytes) ||
        !(nodes = niffi_arena_alloc(in->arena, bytes)))
        goto oom;
    in->part = parts;
    env->part = parts;

    /* pass 1: check, give each part its node list */
    at = 0;
    for (k = 0; k < c.env->full_weighted_part_num && !c.failed; k++, at++) {
        parts[at].node = nodes;
        niffi_compile_check_fw(&c, k, &parts[at], nodes);
        nodes += 1;
    }
    for (k = 0; k < c.env->weighted_part_num && !c.failed; k++, at++) {
        parts[at].node = nodes;
        niffi_compile_check_w(&c, k, &parts[at], nodes);
        nodes += c.env->weighted_part[k].affected_node_num;
    }
    for (k = 0; k < c.env->morph_part_num && !c.failed; k++, at++) {
        parts[at].node = nodes;
        niffi_compile_check_m(&c, k, &parts[at], nodes);
        nodes += 2;
    }
    if (c.failed) goto fail;
    for (k = 0; k < part_num; k++) niffi_compile_layout_part(&c, &parts[k]);

    /* pass 2: plan the streams (and how each WeightedPart is evaluated) */
    c.wplan = niffi_calloc(&o.allocator, (size_t)c.env->weighted_part_num + 1u, sizeof *c.wplan);
    if (!c.wplan) goto oom;
    for (k = 0; k < part_num && !c.failed; k++)
        niffi_compile_plan_part(&c, &parts[k], &floats, &streams);
    if (c.failed) goto fail;

    /* the compiled buffer, 64-byte aligned, the streams and the slots */
    if (!niffi_mul_size(floats + 2u * NIFFI_ARRAY_ALIGN, sizeof(float), &bytes)) goto oom;
    {
        unsigned char *raw = niffi_arena_alloc_uninit(in->arena, bytes);
        uintptr_t a;
        if (!raw) goto oom;
        a = ((uintptr_t)raw + 63u) & ~(uintptr_t)63u;
        c.buf = (float *)(void *)(raw + (a - (uintptr_t)raw));
    }
    in->stream = niffi_arena_alloc(in->arena, ((size_t)streams + 1u) * sizeof *in->stream);
    in->mat_node = niffi_arena_alloc(in->arena, ((size_t)node_total + 1u) * sizeof *in->mat_node);
    c.slot_store = niffi_arena_alloc(in->arena, ((size_t)node_total + 1u) * sizeof *c.slot_store);
    c.slot_of = niffi_calloc(&o.allocator, (size_t)env->node_num + 1u, sizeof *c.slot_of);
    if (!in->stream || !in->mat_node || !c.slot_store || !c.slot_of) goto oom;
    for (k = 0; k < env->node_num; k++) c.slot_of[k] = NIFF_NONE;

    /* pass 3: copy the data into the streams */
    for (k = 0; k < part_num && !c.failed; k++) {
        if (parts[k].kind == NIFF_TAG_FULL_WEIGHTED_PART)
            niffi_compile_fill_fw(&c, k);
        else if (parts[k].kind == NIFF_TAG_WEIGHTED_PART)
            niffi_compile_fill_w(&c, k);
        else
            niffi_compile_fill_m(&c, k);
    }
    if (c.failed) goto fail;
    if (!niffi_compile_make_units(&c)) goto oom;
    /* working space after the results: the node matrices, their stamp */
    in->mat_at = niffi_compile_round_up(c.out_used);
    env->output_floats = in->mat_at + (size_t)in->mat_num * NIFFI_SKIN_MAT_FLOATS + NIFFI_MAT_STAMP;
    niffi_free(&o.allocator, c.wplan);
    niffi_free(&o.allocator, c.slot_of);
    return env;
oom:
    niffi_compile_fail_at(&c, NIFF_E_OUT_OF_MEMORY, "", "out of memory compiling the envelope");
fail:
    if (err && err->code == NIFF_E_OUT_OF_MEMORY && in && in->arena &&
        niffi_arena_over_budget(in->arena))
        niffi_error_set(err, NIFF_E_LIMIT_ALLOC, 0, 0, "",
                        "compiling the envelope would take more than max_alloc bytes");
    niffi_free(&o.allocator, c.wplan);
    niffi_free(&o.allocator, c.slot_of);
    if (env)
        niff_envelope_free(env);
    else
        niffi_free(&o.allocator, in); /* it has no arena yet */
    return NULL;
}
void niff_envelope_free(niff_compiled_envelope *env)
{
    if (!env) return;
    niff_allocator a = env->opts.allocator;
    if (env->internal_) niffi_arena_free(env->internal_->arena);
    niffi_free(&a, env->internal_);
    niffi_free(&a, env);
}

size_t niff_envelope_output_floats(const niff_compiled_envelope *env)
{
    return env->output_floats;
}

const niff_eval_part *niff_envelope_part(const niff_compiled_envelope *env, uint32_t kind,
                                         uint32_t index)
{
    for (uint32_t k = 0; k < env->part_num; k++)
        if (env->part[k].kind == kind && env->part[k].index == index) return &env->part[k];
    return NULL;
}

uint32_t niff_weighted_part_vtx_color_group(const niff_file *f, const niff_weighted_part *part)
{
    uint32_t slots = part->affected_node_num + part->external_affected_obj_num;
    for (uint32_t j = 0; j < slots; j++) {
        uint32_t g = part->weight_vtx_color_group_index[j];
        if (g < f->color_list.vtx_color_group_num &&
            f->color_list.vtx_color_group[g].vtx_color_num > 0)
            return g;
    }
    return NIFF_NONE;
}
