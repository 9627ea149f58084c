/* The builder: the EnvelopeList (Envelopes, their parts and triangles),
 * with the alignment rules of rules/envelope.c. */
#include <stdio.h>
#include <string.h>

#include "build/build_internal.h"
#include "rules/rules.h"
#include "util/arena.h"

/* ---- EnvelopeList -------------------------------------------------------------------------- */

static niff_envelope *envelope_at(niff_file *f, uint32_t envelope, niff_error *err)
{
    if (!niffi_build_model_ok(f, 1, err)) return NULL;
    if (!ref_ok(f, NIFF_E_REF_ENVELOPE, envelope)) {
        niffi_build_fail_arg(err, "no such Envelope", "EnvelopeList.envelope[%u]", envelope);
        return NULL;
    }
    return &f->envelope_list.envelope[envelope];
}

uint32_t niff_add_envelope(niff_file *f, uint32_t name_index, niff_error *err)
{
    if (!niffi_build_model_ok(f, 1, err)) return NIFF_NONE;
    niff_envelope_list *l = &f->envelope_list;
    if (!niffi_build_name_ok(f, name_index))
        return niffi_build_fail_arg(
            err, "no such name", "EnvelopeList.envelope[%u].envelope_name_index", l->envelope_num);
    APPEND_(f, l->envelope, l->envelope_num, "EnvelopeList.envelope", err);
    niff_envelope *e = &l->envelope[l->envelope_num];
    e->this_envelope_index = l->envelope_num;
    e->envelope_name_index = name_index;
    return l->envelope_num++;
}

uint32_t niff_add_full_weighted_part(niff_file *f, uint32_t envelope, uint32_t name_index,
                                     uint32_t kind_of_transform_node_full,
                                     uint32_t transform_node_index_full, const niff_groups *groups,
                                     niff_error *err)
{
    niff_envelope *e = envelope_at(f, envelope, err);
    if (!e) return NIFF_NONE;
    uint32_t index = e->full_weighted_part_num;
    const char *bad = niffi_build_bad_group(f, groups);
    if (!niffi_build_name_ok(f, name_index))
        return niffi_build_fail(err, NIFF_E_INVALID_ARGUMENT, "no such name",
                                "EnvelopeList.envelope[%u].full_weighted_part[%u]."
                                "full_weighted_part_name_index",
                                envelope, index);
    if (!in_range(transform_node_index_full,
                  niffi_build_node_list_num(f, kind_of_transform_node_full)))
        return niffi_build_fail(
            err, NIFF_E_INVALID_ARGUMENT, "no such transform node",
            "EnvelopeList.envelope[%u].full_weighted_part[%u].transform_node_index_full", envelope,
            index);
    if (bad)
        return niffi_build_fail(err, NIFF_E_INVALID_ARGUMENT, "no such group",
                                "EnvelopeList.envelope[%u].full_weighted_part[%u].full_weighted_%s",
                                envelope, index, bad);
    APPEND_(f, e->full_weighted_part, e->full_weighted_part_num,
            "EnvelopeList.envelope.full_weighted_part", err);
    niff_full_weighted_part *p = &e->full_weighted_part[index];
    p->this_full_weighted_part_index = index;
    p->full_weighted_part_name_index = name_index;
    p->kind_of_transform_node_full = kind_of_transform_node_full;
    p->transform_node_index_full = transform_node_index_full;
    p->external_transform_obj_file_name_index = NIFF_NONE;
    p->external_transform_obj_name_index = NIFF_NONE;
    p->full_weighted_vtx_group_index = groups->vtx_group_index;
    p->full_weighted_vtx_nv_group_index = groups->vtx_nv_group_index;
    p->full_weighted_tri_nv_group_index = groups->tri_nv_group_index;
    p->full_weighted_vtx_color_group_index = groups->vtx_color_group_index;
    p->full_weighted_tri_color_group_index = groups->tri_color_group_index;
    p->full_weighted_st_group_index = groups->st_group_index;
    return e->full_weighted_part_num++;
}

static niff_groups weighted_node_groups(const niff_weighted_node *n)
{
    niff_groups g = {n->weight_vtx_group_index,       n->weight_vtx_nv_group_index,
                     n->weight_tri_nv_group_index,    n->weight_vtx_color_group_index,
                     n->weight_tri_color_group_index, NIFF_NONE};
    return g;
}

/* What is wrong with node j of a WeightedPart, or NULL; *prefix is what the
 * spec name needs in front of the returned member name. */
static const char *bad_weighted_node(const niff_file *f, const niff_weighted_node *n,
                                     const char **prefix)
{
    niff_groups g = weighted_node_groups(n);
    const char *bad = niffi_build_bad_group(f, &g);
    *prefix = "";
    if (!in_range(n->affected_node_index, niffi_build_node_list_num(f, n->kind_of_affected_node)))
        return "affected_node_index";
    if (!ref_ok(f, NIFF_E_REF_WEIGHT_GROUP, n->weight_group_index)) return "weight_group_index";
    *prefix = "weight_";
    return bad;
}

/* The first alignment rule of rules/envelope.c with error severity (the
 * checker's severity: warnings such as R11 do not refuse) that v breaks;
 * 1 when none is. */
static int aligned(const niff_file *f, const niffi_align_view *v, niffi_misalign *m)
{
    for (int r = 0; r < NIFFI_ALIGN_RULE_NUM; r++)
        if (!niffi_align_check(f, v, (niffi_align_rule)r, m) &&
            niff_code_severity(m->code) == NIFF_SEVERITY_ERROR)
            return 0;
    return 1;
}

/* out = member `m` of each of the n records, in a new array; on failure
 * returns NIFF_NONE from the calling function (`what` names the part). */
#define GATHER_(f, rec, n, m, what, err, out)                          \
    do {                                                               \
        (out) = niffi_alloc((f), (size_t)(n) * sizeof(uint32_t));      \
        if (!(out)) return niffi_build_fail_alloc((f), (err), (what)); \
        for (uint32_t j_ = 0; j_ < (n); j_++) (out)[j_] = (rec)[j_].m; \
    } while (0)

/* The per-node arrays of p from node[]: 0, or NIFF_NONE when out of memory. */
static uint32_t fill_weighted_part(niff_file *f, niff_weighted_part *p,
                                   const niff_weighted_node *node, uint32_t n, niff_error *err)
{
    const char *what = "EnvelopeList.envelope.weighted_part";
    GATHER_(f, node, n, kind_of_affected_node, what, err, p->kind_of_affected_node);
    GATHER_(f, node, n, affected_node_index, what, err, p->affected_node_index);
    GATHER_(f, node, n, weight_group_index, what, err, p->weight_group_index);
    GATHER_(f, node, n, weight_vtx_group_index, what, err, p->weight_vtx_group_index);
    GATHER_(f, node, n, weight_vtx_nv_group_index, what, err, p->weight_vtx_nv_group_index);
    GATHER_(f, node, n, weight_tri_nv_group_index, what, err, p->weight_tri_nv_group_index);
    GATHER_(f, node, n, weight_vtx_color_group_index, what, err, p->weight_vtx_color_group_index);
    GATHER_(f, node, n, weight_tri_color_group_index, what, err, p->weight_tri_color_group_index);
    p->affected_node_num = n;
    return 0;
}

uint32_t niff_add_weighted_part(niff_file *f, uint32_t envelope, uint32_t name_index,
                                uint32_t weight_st_group_index, const niff_weighted_node *node,
                                uint32_t affected_node_num, niff_error *err)
{
    niff_envelope *e = envelope_at(f, envelope, err);
    if (!e) return NIFF_NONE;
    uint32_t index = e->weighted_part_num;
    const char *path = "EnvelopeList.envelope[%u].weighted_part[%u].%s";
    if (!niffi_build_name_ok(f, name_index))
        return niffi_build_fail(err, NIFF_E_INVALID_ARGUMENT, "no such name", path, envelope, index,
                                "weighted_part_name_index");
    if (!ref_or_none_ok(f, NIFF_E_REF_ST_GROUP, weight_st_group_index))
        return niffi_build_fail(err, NIFF_E_INVALID_ARGUMENT, "no such StGroup", path, envelope,
                                index, "weight_st_group_index");
    if (affected_node_num && !node)
        return niffi_build_fail(err, NIFF_E_INVALID_ARGUMENT, "node array is NULL", path, envelope,
                                index, "affected_node_index");
    for (uint32_t j = 0; j < affected_node_num; j++) {
        const char *prefix, *bad = bad_weighted_node(f, &node[j], &prefix);
        if (bad)
            return niffi_build_fail(err, NIFF_E_INVALID_ARGUMENT,
                                    "bad affected node (groups must exist and be index-aligned)",
                                    "EnvelopeList.envelope[%u].weighted_part[%u].%s%s[%u]",
                                    envelope, index, prefix, bad, j);
    }
    niffi_align_view v = {0, affected_node_num, sizeof *node, {NULL}};
    niffi_misalign m;
    if (affected_node_num) {
        v.arrays[NIFFI_AG_WEIGHT] = &node[0].weight_group_index;
        v.arrays[NIFFI_AG_VTX] = &node[0].weight_vtx_group_index;
        v.arrays[NIFFI_AG_VTX_NV] = &node[0].weight_vtx_nv_group_index;
        v.arrays[NIFFI_AG_TRI_NV] = &node[0].weight_tri_nv_group_index;
        v.arrays[NIFFI_AG_VTX_COLOR] = &node[0].weight_vtx_color_group_index;
        v.arrays[NIFFI_AG_TRI_COLOR] = &node[0].weight_tri_color_group_index;
    }
    if (affected_node_num && !aligned(f, &v, &m))
        return niffi_build_fail(err, NIFF_E_INVALID_ARGUMENT,
                                "bad affected node (groups must exist and be index-aligned)",
                                "EnvelopeList.envelope[%u].weighted_part[%u].%s[%u]", envelope,
                                index, m.name, m.slot);
    APPEND_(f, e->weighted_part, e->weighted_part_num, "EnvelopeList.envelope.weighted_part", err);
    niff_weighted_part *p = &e->weighted_part[index];
    if (fill_weighted_part(f, p, node, affected_node_num, err) == NIFF_NONE) return NIFF_NONE;
    p->this_weighted_part_index = index;
    p->weighted_part_name_index = name_index;
    p->weight_st_group_index = weight_st_group_index;
    return e->weighted_part_num++;
}

static int morph_node_ok(const niff_file *f, uint32_t kind, uint32_t index)
{
    return (kind == NIFF_TAG_OBJ_LIST || kind == NIFF_TAG_JOINT_LIST) &&
           in_range(index, niffi_build_node_list_num(f, kind));
}

static niff_groups morph_table_groups(const niff_morph_table *t)
{
    niff_groups g = {t->morph_vtx_group_index,       t->morph_vtx_nv_group_index,
                     t->morph_tri_nv_group_index,    t->morph_vtx_color_group_index,
                     t->morph_tri_color_group_index, NIFF_NONE};
    return g;
}

/* What is wrong with the tables, or NULL: a group that does not exist, or
 * entries that are not index-aligned (rules/envelope.c). */
static const char *bad_morph_tables(const niff_file *f, const niff_morph_table *table,
                                    uint32_t table_num, uint32_t *bad_t)
{
    for (uint32_t t = 0; t < table_num; t++) {
        niff_groups g = morph_table_groups(&table[t]);
        const char *bad = niffi_build_bad_group(f, &g);
        *bad_t = t;
        if (bad) return bad;
    }
    niffi_align_view v = {1, table_num, sizeof *table, {NULL}};
    niffi_misalign m;
    v.arrays[NIFFI_AG_VTX] = &table[0].morph_vtx_group_index;
    v.arrays[NIFFI_AG_VTX_NV] = &table[0].morph_vtx_nv_group_index;
    v.arrays[NIFFI_AG_TRI_NV] = &table[0].morph_tri_nv_group_index;
    v.arrays[NIFFI_AG_VTX_COLOR] = &table[0].morph_vtx_color_group_index;
    v.arrays[NIFFI_AG_TRI_COLOR] = &table[0].morph_tri_color_group_index;
    if (aligned(f, &v, &m)) return NULL;
    *bad_t = m.slot;
    return m.name + strlen("morph_"); /* the caller puts "morph_" in front */
}

/* The per-table arrays of p from table[]: 0, or NIFF_NONE when out of memory. */
static uint32_t fill_morph_tables(niff_file *f, niff_morph_part *p, const niff_morph_table *table,
                                  uint32_t n, niff_error *err)
{
    const char *what = "EnvelopeList.envelope.morph_part";
    GATHER_(f, table, n, morph_vtx_group_index, what, err, p->morph_vtx_group_index);
    GATHER_(f, table, n, morph_vtx_nv_group_index, what, err, p->morph_vtx_nv_group_index);
    GATHER_(f, table, n, morph_tri_nv_group_index, what, err, p->morph_tri_nv_group_index);
    GATHER_(f, table, n, morph_vtx_color_group_index, what, err, p->morph_vtx_color_group_index);
    GATHER_(f, table, n, morph_tri_color_group_index, what, err, p->morph_tri_color_group_index);
    p->table_num = n;
    return 0;
}

uint32_t niff_add_morph_part(niff_file *f, uint32_t envelope, uint32_t name_index,
                             uint32_t kind_of_node0, uint32_t node_index0, uint32_t kind_of_node1,
                             uint32_t node_index1, uint32_t morph_st_group_index,
                             const niff_morph_table *table, uint32_t table_num, niff_error *err)
{
    niff_envelope *e = envelope_at(f, envelope, err);
    if (!e) return NIFF_NONE;
    uint32_t index = e->morph_part_num, bad_t = 0;
    const char *path = "EnvelopeList.envelope[%u].morph_part[%u].%s";
    const char *bad = NULL;
    if (!niffi_build_name_ok(f, name_index))
        bad = "morph_part_name_index";
    else if (!morph_node_ok(f, kind_of_node0, node_index0))
        bad = "node_index0";
    else if (!morph_node_ok(f, kind_of_node1, node_index1))
        bad = "node_index1";
    else if (!ref_or_none_ok(f, NIFF_E_REF_ST_GROUP, morph_st_group_index))
        bad = "morph_st_group_index";
    else if (!niffi_table_num_ok(table_num) || !table)
        bad = "table_num";
    if (bad)
        return niffi_build_fail(err, NIFF_E_INVALID_ARGUMENT, "bad argument", path, envelope, index,
                                bad);
    bad = bad_morph_tables(f, table, table_num, &bad_t);
    if (bad)
        return niffi_build_fail(err, NIFF_E_INVALID_ARGUMENT,
                                "bad table entry (groups must exist and be index-aligned)",
                                "EnvelopeList.envelope[%u].morph_part[%u].morph_%s[%u]", envelope,
                                index, bad, bad_t);
    APPEND_(f, e->morph_part, e->morph_part_num, "EnvelopeList.envelope.morph_part", err);
    niff_morph_part *p = &e->morph_part[index];
    if (fill_morph_tables(f, p, table, table_num, err) == NIFF_NONE) return NIFF_NONE;
    p->this_morph_part_index = index;
    p->morph_part_name_index = name_index;
    p->kind_of_node0 = kind_of_node0;
    p->node_index0 = node_index0;
    p->kind_of_node1 = kind_of_node1;
    p->node_index1 = node_index1;
    p->external_obj0_file_name_index = p->external_obj0_name_index = NIFF_NONE;
    p->external_obj1_file_name_index = p->external_obj1_name_index = NIFF_NONE;
    p->morph_st_group_index = morph_st_group_index;
    return e->morph_part_num++;
}

/* Vertices of part `index` of kind `kind` in envelope e; -1 if no such part. */
static int64_t part_vtx_num(const niff_file *f, const niff_envelope *e, uint32_t kind,
                            uint32_t index)
{
    switch (kind) {
    case NIFF_TAG_FULL_WEIGHTED_PART:
        if (index >= e->full_weighted_part_num) return -1;
        return niffi_build_vtx_num_of(f,
                                      e->full_weighted_part[index].full_weighted_vtx_group_index);
    case NIFF_TAG_WEIGHTED_PART:
        if (index >= e->weighted_part_num) return -1;
        if (e->weighted_part[index].affected_node_num == 0) return 0;
        return niffi_build_vtx_num_of(f, e->weighted_part[index].weight_vtx_group_index[0]);
    case NIFF_TAG_MORPH_PART:
        if (index >= e->morph_part_num) return -1;
        return niffi_build_vtx_num_of(f, e->morph_part[index].morph_vtx_group_index[0]);
    default: return -1;
    }
}

/* Check corner c and normalise its weight_index; returns 0 if it is bad. */
static int envelope_vtx_ok(const niff_file *f, const niff_envelope *e, niff_envelope_vtx *v)
{
    int64_t vtx_num = part_vtx_num(f, e, v->kind_of_envelope_part, v->envelope_part_index);
    if (vtx_num < 0 || v->vtx_index >= vtx_num) return 0;
    if (v->kind_of_envelope_part != NIFF_TAG_WEIGHTED_PART)
        v->weight_index = NIFF_NONE;
    else if (v->weight_index >= vtx_num)
        return 0;
    return 1;
}

uint32_t niff_add_envelope_tri(niff_file *f, uint32_t envelope, const niff_envelope_tri *tri,
                               niff_error *err)
{
    niff_envelope *e = envelope_at(f, envelope, err);
    if (!e) return NIFF_NONE;
    uint32_t index = e->envelope_tri_num;
    if (!tri ||
        part_vtx_num(f, e, tri->kind_of_envelope_for_tri, tri->envelope_part_index_for_tri) < 0)
        return niffi_build_fail(
            err, NIFF_E_INVALID_ARGUMENT, "no such owner part",
            "EnvelopeList.envelope[%u].envelope_tri[%u].envelope_part_index_for_tri", envelope,
            index);
    niff_envelope_tri t = *tri;
    for (int c = 0; c < 3; c++)
        if (!envelope_vtx_ok(f, e, &t.envelope_vtx[c]))
            return niffi_build_fail(err, NIFF_E_INVALID_ARGUMENT,
                                    "no such part or vertex (or weight_index outside the part)",
                                    "EnvelopeList.envelope[%u].envelope_tri[%u].envelope_vtx[%d]",
                                    envelope, index, c);
    APPEND_(f, e->envelope_tri, e->envelope_tri_num, "EnvelopeList.envelope.envelope_tri", err);
    t.offset = 0;
    t.this_envelope_tri_index = index;
    t.envelope_tri_size = 0;
    t.weight_index_tri = niffi_weight_index_tri(&t);
    e->envelope_tri[index] = t;
    return e->envelope_tri_num++;
}
