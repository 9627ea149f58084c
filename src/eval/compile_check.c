/* Envelope compile, pass 1 (compile_internal.h): each part's nodes,
 * groups, table_num and index alignment checked with the shared rules of
 * src/rules/, every violation an error on its own field (path and file
 * offset); and the compile's error helpers. */
#include <stdarg.h>
#include <stdio.h>

#include "eval/compile_internal.h"
#include "rules/rules.h"

/* ------------------------------------------------------------------ errors */

static void fail(compile_ctx *c, niff_code code, int has_offset, uint32_t offset, const char *path,
                 const char *fmt, va_list ap)
{
    char msg[NIFF_MESSAGE_MAX];
    if (c->failed) return;
    c->failed = 1;
    vsnprintf(msg, sizeof msg, fmt, ap);
    niffi_error_set(c->err, code, has_offset, offset, path, "%s", msg);
}

/* An error without a field (out of memory, no such envelope). */
void niffi_compile_fail_at(compile_ctx *c, niff_code code, const char *path, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fail(c, code, 0, 0, path, fmt, ap);
    va_end(ap);
}

static void set_part(compile_ctx *c, const niffi_type *type, const void *part, const char *name,
                     uint32_t index)
{
    c->part_type = type;
    c->part = part;
    c->part_name = name;
    c->part_index = index;
}

/* An error on field `field` (entry j, or NIFF_NONE for a scalar) of the part
 * being checked: "EnvelopeList.envelope[E].<part>[P].<field>[J]", at the
 * field's own offset in the file (the schema knows it) when the model was
 * read from one; a built model has no offsets. */
static void fail_field(compile_ctx *c, niff_code code, size_t member, const char *field, uint32_t j,
                       const char *fmt, ...) NIFFI_PRINTF(6, 7);
static void fail_field(compile_ctx *c, niff_code code, size_t member, const char *field, uint32_t j,
                       const char *fmt, ...)
{
    char path[NIFF_PATH_MAX];
    uint32_t off = 0;
    int has = c->f->file_header.file_size != 0 &&
              niffi_field_offset(c->f, c->part_type, c->part, member, j == NIFF_NONE ? 0 : j, &off);
    if (j == NIFF_NONE)
        snprintf(path, sizeof path, "EnvelopeList.envelope[%u].%s[%u].%s", (unsigned)c->env_index,
                 c->part_name, (unsigned)c->part_index, field);
    else
        snprintf(path, sizeof path, "EnvelopeList.envelope[%u].%s[%u].%s[%u]",
                 (unsigned)c->env_index, c->part_name, (unsigned)c->part_index, field, (unsigned)j);
    va_list ap;
    va_start(ap, fmt);
    fail(c, code, has, off, path, fmt, ap);
    va_end(ap);
}

/* A field of the part's struct: its offsetof and spec name. */
#define FIELD_(st, m) offsetof(st, m), #m

/* ------------------------------------------------------------ group lookups */

/* A node id from a kind / index pair whose kind is one of `kinds`
 * (NIFFI_K_*, the schema's for the field), or fail (on the index field). */
static uint32_t node_ref(compile_ctx *c, uint32_t kind, uint32_t index, uint32_t kinds,
                         size_t member, const char *field, uint32_t j)
{
    uint32_t bit = niffi_kind_bit(kind);
    if (bit & kinds & NIFFI_K_NODES) {
        uint32_t id = niff_node_id(c->f, kind, index);
        if (id != NIFF_NONE) return id;
        fail_field(c, niffi_kind_ref(kind), member, field, j, "node index %u out of range",
                   (unsigned)index);
        return NIFF_NONE;
    }
    if (kind == NIFF_NONE) { /* external where allowed; where not, as unresolvable */
        fail_field(c, NIFF_E_EXTERNAL, member, field, j,
                   "external node (kind 0xffffffff): the evaluator does not resolve external "
                   "references");
        return NIFF_NONE;
    }
    if (bit & NIFFI_K_NODES) /* a node list, but not one this field may name */
        fail_field(c, NIFF_E_KIND, member, field, j, "kind %s is not allowed here",
                   niffi_kind_name(kind));
    else
        fail_field(c, NIFF_E_KIND, member, field, j, "kind 0x%08x is not a node list",
                   (unsigned)kind);
    return NIFF_NONE;
}

/* The kinds the schema allows for a BY_KIND field of type t. */
static uint32_t kinds_of(const niffi_type *t, size_t member)
{
    const niffi_field *fl = niffi_field_of(t, member);
    return fl ? fl->kinds : 0;
}

/* VtxGroup `index`; NULL for NIFF_NONE (no vertices) or on failure. */
static const niff_vtx_group *vtx_group(compile_ctx *c, uint32_t index, size_t member,
                                       const char *field, uint32_t j)
{
    if (index == NIFF_NONE) return NULL;
    if (index >= c->f->vtx_list.vtx_group_num) {
        fail_field(c, NIFF_E_REF_VTX_GROUP, member, field, j, "VtxGroup %u out of range",
                   (unsigned)index);
        return NULL;
    }
    return &c->f->vtx_list.vtx_group[index];
}

/* VtxNvGroup `index`; NULL for NIFF_NONE (no normals) or on failure. */
static const niff_vtx_nv_group *nv_group(compile_ctx *c, uint32_t index, size_t member,
                                         const char *field, uint32_t j)
{
    if (index == NIFF_NONE) return NULL;
    if (index >= c->f->vector_list.vtx_nv_group_num) {
        fail_field(c, NIFF_E_REF_VTX_NV_GROUP, member, field, j, "VtxNvGroup %u out of range",
                   (unsigned)index);
        return NULL;
    }
    return &c->f->vector_list.vtx_nv_group[index];
}

/* The alignment rule of rules/envelope.c the evaluation relies on, as an
 * error on the offending field. */
static int aligned(compile_ctx *c, const niffi_align_view *v, niffi_align_rule rule)
{
    niffi_misalign m;
    if (niffi_align_check(c->f, v, rule, &m)) return 1;
    fail_field(c, m.code, m.member, m.name, m.slot,
               "%s %u has %u %s, %s %u's %u (the %s must be index-aligned)",
               niffi_group_kind(m.list), (unsigned)m.group, (unsigned)m.len,
               niffi_group_unit(m.list), v->morph ? "table entry" : "slot", (unsigned)m.ref_slot,
               (unsigned)m.ref_len, v->morph ? "table entries" : "per-node groups");
    return 0;
}

static uint32_t vtx_num_of(const niff_vtx_group *g)
{
    return g ? g->vtx_num : 0;
}
static uint32_t nv_num_of(const niff_vtx_nv_group *g)
{
    return g ? g->vtx_nv_num : 0;
}

/* ------------------------------------------------------ FullWeightedPart */

void niffi_compile_check_fw(compile_ctx *c, uint32_t k, niff_eval_part *ep, uint32_t *node_store)
{
    const niff_full_weighted_part *p = &c->env->full_weighted_part[k];
    const niff_vtx_group *vg;
    const niff_vtx_nv_group *ng;
    set_part(c, &niffi_t_full_weighted_part, p, "full_weighted_part", k);
    uint32_t node = node_ref(c, p->kind_of_transform_node_full, p->transform_node_index_full,
                             kinds_of(&niffi_t_full_weighted_part,
                                      offsetof(niff_full_weighted_part, transform_node_index_full)),
                             FIELD_(niff_full_weighted_part, transform_node_index_full), NIFF_NONE);
    vg = vtx_group(c, p->full_weighted_vtx_group_index,
                   FIELD_(niff_full_weighted_part, full_weighted_vtx_group_index), NIFF_NONE);
    ng = nv_group(c, p->full_weighted_vtx_nv_group_index,
                  FIELD_(niff_full_weighted_part, full_weighted_vtx_nv_group_index), NIFF_NONE);
    if (c->failed) return;
    *node_store = node;
    ep->kind = NIFF_TAG_FULL_WEIGHTED_PART;
    ep->index = k;
    ep->name_index = p->full_weighted_part_name_index;
    ep->vtx_num = vtx_num_of(vg);
    ep->nv_num = nv_num_of(ng);
    ep->node_num = 1;
}

/* ------------------------------------------------------------ WeightedPart */

void niffi_compile_check_w(compile_ctx *c, uint32_t k, niff_eval_part *ep, uint32_t *node_store)
{
    const niff_weighted_part *p = &c->env->weighted_part[k];
    const niff_file *f = c->f;
    uint32_t n, nn, j;
    set_part(c, &niffi_t_weighted_part, p, "weighted_part", k);
    if (p->external_affected_obj_num != 0) {
        fail_field(c, NIFF_E_EXTERNAL, FIELD_(niff_weighted_part, external_affected_obj_num),
                   NIFF_NONE,
                   "%u external affected Objs: the evaluator does not resolve external references",
                   (unsigned)p->external_affected_obj_num);
        return;
    }
    for (j = 0; j < p->affected_node_num && !c->failed; j++) {
        node_store[j] = node_ref(
            c, p->kind_of_affected_node[j], p->affected_node_index[j],
            kinds_of(&niffi_t_weighted_part, offsetof(niff_weighted_part, affected_node_index)),
            FIELD_(niff_weighted_part, affected_node_index), j);
        vtx_group(c, p->weight_vtx_group_index[j],
                  FIELD_(niff_weighted_part, weight_vtx_group_index), j);
        nv_group(c, p->weight_vtx_nv_group_index[j],
                 FIELD_(niff_weighted_part, weight_vtx_nv_group_index), j);
    }
    if (c->failed) return;
    /* vertex i is entry i of every node's VtxGroup, VtxNvGroup and WeightGroup */
    niffi_align_view v = niffi_align_view_weighted(p);
    if (!aligned(c, &v, NIFFI_ALIGN_VTX) || !aligned(c, &v, NIFFI_ALIGN_VTX_NV)) return;
    n = p->affected_node_num
            ? niffi_group_len(f, NIFF_E_REF_VTX_GROUP, p->weight_vtx_group_index[0])
            : 0;
    nn = p->affected_node_num
             ? niffi_group_len(f, NIFF_E_REF_VTX_NV_GROUP, p->weight_vtx_nv_group_index[0])
             : 0;
    for (j = 0; j < p->affected_node_num && n > 0; j++)
        if (p->weight_group_index[j] >= f->weight_list.weight_group_num) {
            fail_field(c, NIFF_E_REF_WEIGHT_GROUP, FIELD_(niff_weighted_part, weight_group_index),
                       j, "WeightGroup %u out of range", (unsigned)p->weight_group_index[j]);
            return;
        }
    ep->kind = NIFF_TAG_WEIGHTED_PART;
    ep->index = k;
    ep->name_index = p->weighted_part_name_index;
    ep->vtx_num = n;
    ep->nv_num = nn;
    ep->node_num = p->affected_node_num;
}

/* --------------------------------------------------------------- MorphPart */

void niffi_compile_check_m(compile_ctx *c, uint32_t k, niff_eval_part *ep, uint32_t *node_store)
{
    const niff_morph_part *p = &c->env->morph_part[k];
    uint32_t n, nn;
    set_part(c, &niffi_t_morph_part, p, "morph_part", k);
    node_store[0] = node_ref(c, p->kind_of_node0, p->node_index0,
                             kinds_of(&niffi_t_morph_part, offsetof(niff_morph_part, node_index0)),
                             FIELD_(niff_morph_part, node_index0), NIFF_NONE);
    node_store[1] = node_ref(c, p->kind_of_node1, p->node_index1,
                             kinds_of(&niffi_t_morph_part, offsetof(niff_morph_part, node_index1)),
                             FIELD_(niff_morph_part, node_index1), NIFF_NONE);
    if (c->failed) return;
    if (!niffi_table_num_ok(p->table_num)) {
        fail_field(c, NIFF_E_TABLE_NUM, FIELD_(niff_morph_part, table_num), NIFF_NONE,
                   "table_num %u is not 9, 17, 33 or 65", (unsigned)p->table_num);
        return;
    }
    for (uint32_t t = 0; t < p->table_num && !c->failed; t++) {
        vtx_group(c, p->morph_vtx_group_index[t], FIELD_(niff_morph_part, morph_vtx_group_index),
                  t);
        nv_group(c, p->morph_vtx_nv_group_index[t],
                 FIELD_(niff_morph_part, morph_vtx_nv_group_index), t);
    }
    if (c->failed) return;
    niffi_align_view v = niffi_align_view_morph(p);
    if (!aligned(c, &v, NIFFI_ALIGN_VTX) || !aligned(c, &v, NIFFI_ALIGN_VTX_NV)) return;
    n = niffi_group_len(c->f, NIFF_E_REF_VTX_GROUP, p->morph_vtx_group_index[0]);
    nn = niffi_group_len(c->f, NIFF_E_REF_VTX_NV_GROUP, p->morph_vtx_nv_group_index[0]);
    ep->kind = NIFF_TAG_MORPH_PART;
    ep->index = k;
    ep->name_index = p->morph_part_name_index;
    ep->vtx_num = n;
    ep->nv_num = nn;
    ep->node_num = 2;
}
