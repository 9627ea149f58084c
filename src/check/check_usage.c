/* Unreferenced data (warnings): groups of VtxList, VectorList, ColorList,
 * StList and WeightList that no TriGroup, envelope part or Cluster names,
 * and geometry nodes (TriGroups, Envelopes, ClusterShapes) that no Shape
 * names. Envelope parts that no EnvelopeTri names are in check_envelope.c. */
#include <stdio.h>

#include "check/check_internal.h"
#include "util/alloc.h"

enum {
    U_VTX,
    U_VTX_NV,
    U_TRI_NV,
    U_VTX_COLOR,
    U_TRI_COLOR,
    U_ST,
    U_WEIGHT,
    U_TRI_GROUP,
    U_ENVELOPE,
    U_CLUSTER_SHAPE,
    U_NUM
};

typedef struct usage {
    uint8_t *used[U_NUM];
    uint32_t num[U_NUM];
} usage;

static void use(usage *u, int kind, uint32_t i)
{
    if (i < u->num[kind]) u->used[kind][i] = 1;
}

static void mark_tri_groups(const niff_file *f, usage *u)
{
    static const struct {
        size_t member;
        int kind;
    } areas[6] = {{offsetof(niff_tri_group, vtx), U_VTX},
                  {offsetof(niff_tri_group, tri_color), U_TRI_COLOR},
                  {offsetof(niff_tri_group, vtx_color), U_VTX_COLOR},
                  {offsetof(niff_tri_group, tri_nv), U_TRI_NV},
                  {offsetof(niff_tri_group, vtx_nv), U_VTX_NV},
                  {offsetof(niff_tri_group, st), U_ST}};
    static const uint32_t full[6] = {NIFF_TRI_ANIM_VTX_FULL,       NIFF_TRI_ANIM_TRI_COLOR_FULL,
                                     NIFF_TRI_ANIM_VTX_COLOR_FULL, NIFF_TRI_ANIM_TRI_NV_FULL,
                                     NIFF_TRI_ANIM_VTX_NV_FULL,    NIFF_TRI_ANIM_ST_FULL};
    for (uint32_t i = 0; i < f->tri_list.tri_group_num; i++) {
        const niff_tri_group *g = &f->tri_list.tri_group[i];
        for (int k = 0; k < 6; k++) {
            const niff_tri_ref_area *a =
                (const niff_tri_ref_area *)((const uint8_t *)g + areas[k].member);
            uint32_t n = niffi_ref_area_groups(g, a, full[k]);
            for (uint32_t e = 0; a->group_index && e < n; e++)
                use(u, areas[k].kind, a->group_index[e]);
        }
    }
}

static void mark_envelopes(const niff_file *f, usage *u)
{
    for (uint32_t i = 0; i < f->envelope_list.envelope_num; i++) {
        const niff_envelope *e = &f->envelope_list.envelope[i];
        for (uint32_t k = 0; k < e->full_weighted_part_num; k++) {
            const niff_full_weighted_part *p = &e->full_weighted_part[k];
            use(u, U_VTX, p->full_weighted_vtx_group_index);
            use(u, U_VTX_NV, p->full_weighted_vtx_nv_group_index);
            use(u, U_TRI_NV, p->full_weighted_tri_nv_group_index);
            use(u, U_VTX_COLOR, p->full_weighted_vtx_color_group_index);
            use(u, U_TRI_COLOR, p->full_weighted_tri_color_group_index);
            use(u, U_ST, p->full_weighted_st_group_index);
        }
        for (uint32_t k = 0; k < e->weighted_part_num; k++) {
            const niff_weighted_part *p = &e->weighted_part[k];
            for (uint32_t s = 0; s < p->affected_node_num + p->external_affected_obj_num; s++) {
                use(u, U_WEIGHT, p->weight_group_index[s]);
                use(u, U_VTX, p->weight_vtx_group_index[s]);
                use(u, U_VTX_NV, p->weight_vtx_nv_group_index[s]);
                use(u, U_TRI_NV, p->weight_tri_nv_group_index[s]);
                use(u, U_VTX_COLOR, p->weight_vtx_color_group_index[s]);
                use(u, U_TRI_COLOR, p->weight_tri_color_group_index[s]);
            }
            use(u, U_ST, p->weight_st_group_index);
        }
        for (uint32_t k = 0; k < e->morph_part_num; k++) {
            const niff_morph_part *p = &e->morph_part[k];
            for (uint32_t t = 0; t < p->table_num; t++) {
                use(u, U_VTX, p->morph_vtx_group_index[t]);
                use(u, U_VTX_NV, p->morph_vtx_nv_group_index[t]);
                use(u, U_TRI_NV, p->morph_tri_nv_group_index[t]);
                use(u, U_VTX_COLOR, p->morph_vtx_color_group_index[t]);
                use(u, U_TRI_COLOR, p->morph_tri_color_group_index[t]);
            }
            use(u, U_ST, p->morph_st_group_index);
        }
    }
    for (uint32_t i = 0; i < f->cluster_list.cluster_shape_num; i++) {
        const niff_cluster_shape *s = &f->cluster_list.cluster_shape[i];
        for (uint32_t k = 0; k < s->cluster_num; k++) {
            const niff_cluster *p = &s->cluster[k];
            use(u, U_VTX, p->cluster_vtx_group_index);
            use(u, U_VTX_NV, p->cluster_vtx_nv_group_index);
            use(u, U_TRI_NV, p->cluster_tri_nv_group_index);
            use(u, U_VTX_COLOR, p->cluster_vtx_color_group_index);
            use(u, U_TRI_COLOR, p->cluster_tri_color_group_index);
            use(u, U_ST, p->cluster_st_group_index);
        }
    }
}

static void mark_shapes(const niffi_check *c, usage *u)
{
    const niff_file *f = c->f;
    for (uint32_t i = 0; i < f->shape_list.shape_num; i++) {
        const niff_shape *s = &f->shape_list.shape[i];
        uint32_t kind = c->niff2 ? s->kind_of_node_for_geometry : NIFF_TAG_TRI_GROUP;
        if (kind == NIFF_TAG_TRI_GROUP) use(u, U_TRI_GROUP, s->shape_tri_link);
        if (kind == NIFF_TAG_ENVELOPE) use(u, U_ENVELOPE, s->shape_tri_link);
        if (kind == NIFF_TAG_CLUSTER_SHAPE) use(u, U_CLUSTER_SHAPE, s->shape_tri_link);
    }
}

/* Offset of element i of the list of kind k (`offset` is each element's first member). */
static uint32_t elem_offset(const niff_file *f, int k, uint32_t i)
{
    switch (k) {
    case U_VTX: return f->vtx_list.vtx_group[i].offset;
    case U_VTX_NV: return f->vector_list.vtx_nv_group[i].offset;
    case U_TRI_NV: return f->vector_list.tri_nv_group[i].offset;
    case U_VTX_COLOR: return f->color_list.vtx_color_group[i].offset;
    case U_TRI_COLOR: return f->color_list.tri_color_group[i].offset;
    case U_ST: return f->st_list.st_group[i].offset;
    case U_WEIGHT: return f->weight_list.weight_group[i].offset;
    case U_TRI_GROUP: return f->tri_list.tri_group[i].offset;
    case U_ENVELOPE: return f->envelope_list.envelope[i].offset;
    default: return f->cluster_list.cluster_shape[i].offset;
    }
}

static const char *const elem_path[U_NUM] = {
    "VtxList.vtx_group",         "VectorList.vtx_nv_group",   "VectorList.tri_nv_group",
    "ColorList.vtx_color_group", "ColorList.tri_color_group", "StList.st_group",
    "WeightList.weight_group",   "TriList.tri_group",         "EnvelopeList.envelope",
    "ClusterList.cluster_shape"};

void niffi_check_usage(niffi_check *c)
{
    if (!niffi_check_wants(c, NIFF_E_UNREFERENCED_GROUP)) return;
    const niff_file *f = c->f;
    usage u = {{0},
               {f->vtx_list.vtx_group_num, f->vector_list.vtx_nv_group_num,
                f->vector_list.tri_nv_group_num, f->color_list.vtx_color_group_num,
                f->color_list.tri_color_group_num, f->st_list.st_group_num,
                f->weight_list.weight_group_num, f->tri_list.tri_group_num,
                f->envelope_list.envelope_num, f->cluster_list.cluster_shape_num}};
    int ok = 1;
    for (int k = 0; k < U_NUM; k++)
        if (u.num[k] && !(u.used[k] = niffi_calloc(c->alloc, u.num[k], 1))) ok = 0;
    if (ok) {
        mark_tri_groups(f, &u);
        mark_envelopes(f, &u);
        mark_shapes(c, &u);
        for (int k = 0; k < U_NUM; k++)
            for (uint32_t i = 0; i < u.num[k]; i++) {
                if (u.used[k][i]) continue;
                char path[NIFF_PATH_MAX];
                snprintf(path, sizeof path, "%s[%u]", elem_path[k], i);
                if (k < U_TRI_GROUP)
                    niffi_check_add(c, NIFF_E_UNREFERENCED_GROUP, 1, elem_offset(f, k, i), path,
                                    k == U_WEIGHT ? "no WeightedPart names this group"
                                                  : "no TriGroup, envelope part or Cluster names "
                                                    "this group");
                else
                    niffi_check_add(c, NIFF_E_UNREFERENCED_NODE, 1, elem_offset(f, k, i), path,
                                    "no Shape names this geometry (shape_tri_link)");
            }
    } else {
        c->oom = 1;
    }
    for (int k = 0; k < U_NUM; k++) niffi_free(c->alloc, u.used[k]);
}
