/* Geometry references: TriGroup reference areas and every per-triangle index
 * inside its group (§3.9); Shape geometry (kind_of_node_for_geometry +
 * shape_tri_link, §3.6); Part tri_index inside the Shape's geometry and
 * tri_group_index (§3.10, R12); ClusterShapes (§4.7). Group lengths come from
 * rules/groups.c.
 *
 * Decision (docs/decisions.md): a group index 0xffffffff means "no data of
 * that kind" (the builder writes it for absent normals, colours or St), and
 * then every per-vertex / per-triangle index into it must be 0xffffffff. */
#include <stdio.h>

#include "check/check_internal.h"
#include "util/alloc.h"

/* ---- groups ----------------------------------------------------------------------- */

void niffi_glen_init(niffi_glen *g, niff_code code)
{
    g->code = code;
    g->state = NIFFI_GLEN_NONE;
    g->n = 0;
    g->min = g->max = 0;
    g->group = NIFF_NONE;
}

void niffi_glen_add(const niff_file *f, niffi_glen *g, uint32_t i)
{
    if (i == NIFF_NONE || g->state == NIFFI_GLEN_BAD) return;
    if (i >= niffi_target_count(f, g->code)) {
        g->state = NIFFI_GLEN_BAD; /* reported by the reference rules */
        return;
    }
    uint32_t len = niffi_group_len(f, g->code, i);
    if (g->n == 0) {
        g->min = g->max = len;
        g->group = i;
    }
    if (len < g->min) g->min = len;
    if (len > g->max) g->max = len;
    g->n++;
    g->state = NIFFI_GLEN_OK;
}

void niffi_check_in_group(niffi_check *c, niff_code code, const niffi_at *at, size_t member,
                          const char *name, uint32_t index, uint32_t value, const niffi_glen *g,
                          int use_max, const char *owner)
{
    char b[16];
    if (g->state == NIFFI_GLEN_BAD) return;
    if (g->state == NIFFI_GLEN_NONE) {
        /* our convention, not the spec's, and no reader looks at data that
         * is not there: a warning */
        if (value != NIFF_NONE)
            niffi_check_field(c, NIFF_E_INDEX_NO_GROUP, at, member, name, index,
                              "%s, but %s has no %s (its group index is 0xffffffff): must be "
                              "0xffffffff",
                              niffi_check_value(value, b), owner, niffi_group_kind(g->code));
        return;
    }
    uint32_t lim = use_max ? g->max : g->min;
    /* where nothing reads the data, "none" is the honest value */
    if (value == NIFF_NONE && (code == NIFF_E_COLOR_INDEX_UNUSED || code == NIFF_E_ST_INDEX_UNUSED))
        return;
    if (value == NIFF_NONE) {
        niffi_check_field(c, NIFF_E_NONE_NOT_ALLOWED, at, member, name, index,
                          "0xffffffff not allowed here: %s has a %s", owner,
                          niffi_group_kind(g->code));
        return;
    }
    if (value < lim) return;
    /* W0453 / W0456 say why they are no error */
    const char *why = code == NIFF_E_COLOR_INDEX_UNUSED ? "; no Mat of its triangles reads it"
                      : code == NIFF_E_ST_INDEX_UNUSED  ? "; no Mat of its triangles is textured"
                                                        : "";
    const niffi_target *t = niffi_target_of(g->code);
    if (g->n == 1)
        niffi_check_field(c, code, at, member, name, index, "%s outside %s.%s[%u] (%u %s)%s",
                          niffi_check_value(value, b), t ? t->list_name : "?",
                          t ? t->array_name : "?", g->group, lim, niffi_group_unit(g->code), why);
    else
        niffi_check_field(c, code, at, member, name, index,
                          "%s outside the %u %ss of %s (the %s has %u %s)%s",
                          niffi_check_value(value, b), g->n, niffi_group_kind(g->code), owner,
                          use_max ? "longest" : "shortest", lim, niffi_group_unit(g->code), why);
}

/* ---- TriGroups ---------------------------------------------------------------- */

typedef struct area_desc {
    size_t member;
    const char *index_name; /* "<k>_group_index" */
    uint32_t full_flag;
    niff_code code;
} area_desc;

static const area_desc areas[6] = {
    {offsetof(niff_tri_group, vtx), "vtx_group_index", NIFF_TRI_ANIM_VTX_FULL,
     NIFF_E_REF_VTX_GROUP},
    {offsetof(niff_tri_group, tri_color), "tri_color_group_index", NIFF_TRI_ANIM_TRI_COLOR_FULL,
     NIFF_E_REF_TRI_COLOR_GROUP},
    {offsetof(niff_tri_group, vtx_color), "vtx_color_group_index", NIFF_TRI_ANIM_VTX_COLOR_FULL,
     NIFF_E_REF_VTX_COLOR_GROUP},
    {offsetof(niff_tri_group, tri_nv), "tri_nv_group_index", NIFF_TRI_ANIM_TRI_NV_FULL,
     NIFF_E_REF_TRI_NV_GROUP},
    {offsetof(niff_tri_group, vtx_nv), "vtx_nv_group_index", NIFF_TRI_ANIM_VTX_NV_FULL,
     NIFF_E_REF_VTX_NV_GROUP},
    {offsetof(niff_tri_group, st), "st_group_index", NIFF_TRI_ANIM_ST_FULL, NIFF_E_REF_ST_GROUP},
};
enum { A_VTX, A_TRI_COLOR, A_VTX_COLOR, A_TRI_NV, A_VTX_NV, A_ST };

static void tri_group_area(niffi_check *c, const niffi_at *at, const niff_tri_group *g,
                           const area_desc *d, niffi_glen *out)
{
    const niff_tri_ref_area *a = (const niff_tri_ref_area *)((const uint8_t *)g + d->member);
    uint32_t n = niffi_ref_area_groups(g, a, d->full_flag);
    niffi_glen_init(out, d->code);
    if (!a->group_index) return;
    uint32_t base = 0;
    niffi_field_offset(c->f, &niffi_t_tri_group, g, d->member, 0, &base);
    niffi_at ra;
    niffi_at_set_record(&ra, base + niffi_ref_area_group_at(g, a, d->full_flag), at, NULL,
                        NIFFI_PATH_NO_INDEX);
    for (uint32_t k = 0; k < n; k++) {
        uint32_t v = a->group_index[k];
        niffi_glen_add(c->f, out, v);
        niffi_check_ref(c, &ra, 0, d->index_name, k, v, d->code, 1);
    }
}

#define TRI_F(m) NIFFI_F(niff_tri, m)

/* `reads`: what a Mat of the group's triangles reads (niffi_geometry_reads).
 * A colour index outside its group where none is read is W0453, an ST index
 * where no Mat is textured W0456: the data never reaches the screen
 * (blend2niff gives a mesh without vertex colours a one-colour VtxColorGroup
 * and vtx_color_index = vtx_index). Group indices stay references (E0417). */
static void tri_group(niffi_check *c, uint32_t gi, unsigned reads)
{
    const niff_tri_group *g = &c->f->tri_list.tri_group[gi];
    niffi_at at;
    niffi_at_set(&at, &niffi_t_tri_group, g, NULL, "TriList.tri_group", gi);
    niffi_glen gl[6];
    for (int k = 0; k < 6; k++) tri_group_area(c, &at, g, &areas[k], &gl[k]);
    char owner[32];
    snprintf(owner, sizeof owner, "TriGroup %u", gi);
    niff_code code[6];
    for (int k = 0; k < 6; k++) code[k] = NIFF_E_INDEX_IN_GROUP;
    code[A_VTX_COLOR] = niffi_index_code(reads, NIFFI_READS_VTX_COLOR, NIFF_E_INDEX_IN_GROUP);
    code[A_TRI_COLOR] = niffi_index_code(reads, NIFFI_READS_TRI_COLOR, NIFF_E_INDEX_IN_GROUP);
    code[A_ST] = niffi_index_code(reads, NIFFI_READS_ST, NIFF_E_INDEX_IN_GROUP);
    for (uint32_t t = 0; t < g->tri_num; t++) {
        const niff_tri *r = &g->tri[t];
        niffi_at ta;
        niffi_at_set(&ta, &niffi_t_tri, r, &at, "tri", t);
#define IN(area, m) \
    niffi_check_in_group(c, code[area], &ta, TRI_F(m), NIFF_NONE, r->m, &gl[area], 0, owner)
        IN(A_TRI_NV, tri_nv_index);
        IN(A_TRI_COLOR, tri_color_index);
/* an untextured corner has st_index 0xffffffff even when its TriGroup has an StGroup (R26) */
#define IN_ST(m) \
    if (r->m != NIFF_NONE) IN(A_ST, m)
        IN(A_VTX, vtx_index0);
        IN_ST(st_index0);
        IN(A_VTX_NV, vtx_nv_index0);
        IN(A_VTX_COLOR, vtx_color_index0);
        IN(A_VTX, vtx_index1);
        IN_ST(st_index1);
        IN(A_VTX_NV, vtx_nv_index1);
        IN(A_VTX_COLOR, vtx_color_index1);
        IN(A_VTX, vtx_index2);
        IN_ST(st_index2);
        IN(A_VTX_NV, vtx_nv_index2);
        IN(A_VTX_COLOR, vtx_color_index2);
#undef IN_ST
#undef IN
    }
}

/* ---- Shapes and Parts ----------------------------------------------------------- */

/* Triangles of the geometry a valid Shape names; NIFF_NONE if it names none. */
static uint32_t geometry_tris(const niffi_check *c, uint32_t kind, uint32_t link, const char **what)
{
    const niff_file *f = c->f;
    switch (kind) {
    case NIFF_TAG_TRI_GROUP:
        *what = "Tri";
        return link < f->tri_list.tri_group_num ? f->tri_list.tri_group[link].tri_num : NIFF_NONE;
    case NIFF_TAG_ENVELOPE:
        *what = "EnvelopeTri";
        return link < f->envelope_list.envelope_num
                   ? f->envelope_list.envelope[link].envelope_tri_num
                   : NIFF_NONE;
    case NIFF_TAG_CLUSTER_SHAPE:
        *what = "ClusterTri";
        return link < f->cluster_list.cluster_shape_num
                   ? f->cluster_list.cluster_shape[link].cluster_tri_num
                   : NIFF_NONE;
    default: *what = "?"; return NIFF_NONE;
    }
}

static const char *geometry_name(uint32_t kind)
{
    return kind == NIFF_TAG_TRI_GROUP  ? "TriGroup"
           : kind == NIFF_TAG_ENVELOPE ? "Envelope"
                                       : "ClusterShape";
}

/* Part `pi`'s tri_index inside the geometry of Shape `si`. */
static void part_tris(niffi_check *c, uint32_t pi, uint32_t si)
{
    const niff_part *p = &c->f->part_list.part[pi];
    const niff_shape *s = &c->f->shape_list.shape[si];
    uint32_t kind = niffi_shape_kind(c, s);
    const char *what;
    uint32_t n = geometry_tris(c, kind, s->shape_tri_link, &what);
    if (n == NIFF_NONE) return; /* the Shape's own error */
    niffi_at at;
    niffi_at_set(&at, &niffi_t_part, p, NULL, "PartList.part", pi);
    char b[16];
    for (uint32_t k = 0; k < p->part_tri_num; k++)
        if (p->tri_index[k] >= n)
            niffi_check_field(c, NIFF_E_REF_GEOMETRY_TRI, &at, NIFFI_F(niff_part, tri_index), k,
                              "%s out of range (%s %u of Shape %u has %u %ss)",
                              niffi_check_value(p->tri_index[k], b), geometry_name(kind),
                              s->shape_tri_link, si, n, what);
}

static void shapes(niffi_check *c, uint32_t *part_shape)
{
    static const uint32_t kinds[] = {NIFF_TAG_TRI_GROUP, NIFF_TAG_ENVELOPE, NIFF_TAG_CLUSTER_SHAPE};
    const niff_file *f = c->f;
    for (uint32_t i = 0; i < f->shape_list.shape_num; i++) {
        const niff_shape *s = &f->shape_list.shape[i];
        niffi_at at;
        niffi_at_set(&at, &niffi_t_shape, s, NULL, "ShapeList.shape", i);
        uint32_t kind = niffi_shape_kind(c, s);
        if (!niffi_check_kind(c, &at, NIFFI_F(niff_shape, kind_of_node_for_geometry), NIFF_NONE,
                              kind, kinds, 3))
            continue;
        niff_code code = kind == NIFF_TAG_TRI_GROUP  ? NIFF_E_REF_TRI_GROUP
                         : kind == NIFF_TAG_ENVELOPE ? NIFF_E_REF_ENVELOPE
                                                     : NIFF_E_REF_CLUSTER_SHAPE;
        niffi_check_ref(c, &at, NIFFI_F(niff_shape, shape_tri_link), NIFF_NONE, s->shape_tri_link,
                        code, 0);
        for (uint32_t k = 0; k < s->shape_part_num; k++) {
            uint32_t p = s->shape_part_link[k];
            if (p >= f->part_list.part_num) continue;
            if (part_shape[p] == NIFF_NONE) {
                part_shape[p] = i;
                continue;
            }
            const niff_shape *o = &f->shape_list.shape[part_shape[p]];
            if (niffi_shape_kind(c, o) == kind && o->shape_tri_link == s->shape_tri_link) continue;
            /* tri_index then counts in both geometries: each must hold it */
            niffi_check_field(c, NIFF_E_PART_SHAPES, &at, NIFFI_F(niff_shape, shape_part_link), k,
                              "Part %u is also linked by Shape %u, whose geometry differs", p,
                              part_shape[p]);
            part_tris(c, p, i);
        }
    }
}

static void parts(niffi_check *c, const uint32_t *part_shape)
{
    const niff_file *f = c->f;
    char b[16], b2[16];
    for (uint32_t i = 0; i < f->part_list.part_num; i++) {
        const niff_part *p = &f->part_list.part[i];
        niffi_at at;
        niffi_at_set(&at, &niffi_t_part, p, NULL, "PartList.part", i);
        /* no Shape says what tri_index counts (and R12: tri_group_index is
         * only meaningful next to the Shape's link): nothing to check */
        if (part_shape[i] == NIFF_NONE) continue;
        const niff_shape *s = &f->shape_list.shape[part_shape[i]];
        uint32_t kind = niffi_shape_kind(c, s);
        const char *what;
        if (geometry_tris(c, kind, s->shape_tri_link, &what) == NIFF_NONE) continue;
        part_tris(c, i, part_shape[i]);
        /* §3.10: equal to the Shape's; real files write 0xffffffff (R12) */
        if (p->tri_group_index == s->shape_tri_link) continue;
        if (p->tri_group_index == NIFF_NONE)
            niffi_check_field(c, NIFF_E_PART_TRI_GROUP_NONE, &at,
                              NIFFI_F(niff_part, tri_group_index), NIFF_NONE,
                              kind == NIFF_TAG_TRI_GROUP
                                  ? "0xffffffff; the rule says %u (Shape %u's shape_tri_link); "
                                    "readers take the geometry from the Shape (R12)"
                                  : "0xffffffff; the rule says %u (Shape %u's shape_tri_link); "
                                    "real files write 0xffffffff for Envelope and ClusterShape "
                                    "geometry (R12)",
                              s->shape_tri_link, part_shape[i]);
        else
            niffi_check_field(c, NIFF_E_PART_TRI_GROUP, &at, NIFFI_F(niff_part, tri_group_index),
                              NIFF_NONE, "%s, but Shape %u's shape_tri_link is %s",
                              niffi_check_value(p->tri_group_index, b), part_shape[i],
                              niffi_check_value(s->shape_tri_link, b2));
    }
}

/* ---- ClusterShapes (§4.7) ------------------------------------------------------- */

typedef struct cluster_glen {
    niffi_glen vtx, vtx_nv, tri_nv, vtx_color, tri_color, st;
} cluster_glen;

static void cluster_groups(const niff_file *f, const niff_cluster *k, cluster_glen *g)
{
    niffi_glen_init(&g->vtx, NIFF_E_REF_VTX_GROUP);
    niffi_glen_init(&g->vtx_nv, NIFF_E_REF_VTX_NV_GROUP);
    niffi_glen_init(&g->tri_nv, NIFF_E_REF_TRI_NV_GROUP);
    niffi_glen_init(&g->vtx_color, NIFF_E_REF_VTX_COLOR_GROUP);
    niffi_glen_init(&g->tri_color, NIFF_E_REF_TRI_COLOR_GROUP);
    niffi_glen_init(&g->st, NIFF_E_REF_ST_GROUP);
    niffi_glen_add(f, &g->vtx, k->cluster_vtx_group_index);
    niffi_glen_add(f, &g->vtx_nv, k->cluster_vtx_nv_group_index);
    niffi_glen_add(f, &g->tri_nv, k->cluster_tri_nv_group_index);
    niffi_glen_add(f, &g->vtx_color, k->cluster_vtx_color_group_index);
    niffi_glen_add(f, &g->tri_color, k->cluster_tri_color_group_index);
    niffi_glen_add(f, &g->st, k->cluster_st_group_index);
}

/* A Cluster's name, node and groups are links (check_links.c); its
 * external names beside the node are checked here. */
static void cluster(niffi_check *c, const niffi_at *at, const niff_cluster *k)
{
    niffi_node n =
        NIFFI_NODE(niff_cluster, k, kind_of_transform_node, transform_node_index,
                   external_transform_obj_file_name_index, external_transform_obj_name_index);
    niffi_check_node_ext(c, at, &n, NIFFI_K_OBJ | NIFFI_K_EXTERNAL);
}

static void cluster_tri(niffi_check *c, const niffi_at *at, const niff_cluster_shape *s,
                        const niff_cluster_tri *t, const cluster_glen *cg, uint32_t *r10)
{
    static const uint32_t kinds[] = {NIFF_TAG_CLUSTER};
    char owner[48];
    if (niffi_check_kind(c, at, NIFFI_F(niff_cluster_tri, kind_of_cluster_for_tri), NIFF_NONE,
                         t->kind_of_cluster_for_tri, kinds, 1) &&
        niffi_check_ref_n(c, at, NIFFI_F(niff_cluster_tri, cluster_index_for_tri), NIFF_NONE,
                          t->cluster_index_for_tri, NIFF_E_REF_CLUSTER, s->cluster_num,
                          "Clusters in the ClusterShape", 0)) {
        const cluster_glen *g = &cg[t->cluster_index_for_tri];
        snprintf(owner, sizeof owner, "Cluster %u", t->cluster_index_for_tri);
        niffi_check_in_group(c, NIFF_E_INDEX_IN_GROUP, at, NIFFI_F(niff_cluster_tri, tri_nv_index),
                             NIFF_NONE, t->tri_nv_index, &g->tri_nv, 0, owner);
        niffi_check_in_group(c, NIFF_E_INDEX_IN_GROUP, at,
                             NIFFI_F(niff_cluster_tri, tri_color_index), NIFF_NONE,
                             t->tri_color_index, &g->tri_color, 0, owner);
    }
    for (uint32_t j = 0; j < 3; j++) {
        const niff_cluster_vtx *v = &t->cluster_vtx[j];
        niffi_at va;
        uint32_t vat = 0;
        niffi_field_offset(c->f, &niffi_t_cluster_tri, t, offsetof(niff_cluster_tri, cluster_vtx),
                           j, &vat);
        niffi_at_set_record(&va, vat, at, "cluster_vtx", j);
        if (!niffi_check_kind(c, &va, NIFFI_F(niff_cluster_vtx, kind_of_cluster), NIFF_NONE,
                              v->kind_of_cluster, kinds, 1) ||
            !niffi_check_ref_n(c, &va, NIFFI_F(niff_cluster_vtx, cluster_index), NIFF_NONE,
                               v->cluster_index, NIFF_E_REF_CLUSTER, s->cluster_num,
                               "Clusters in the ClusterShape", 0))
            continue;
        const cluster_glen *g = &cg[v->cluster_index];
        snprintf(owner, sizeof owner, "Cluster %u", v->cluster_index);
#define IN(m, gl)                                                                                \
    niffi_check_in_group(c, NIFF_E_INDEX_IN_GROUP, &va, NIFFI_F(niff_cluster_vtx, m), NIFF_NONE, \
                         v->m, &g->gl, 0, owner)
        IN(vtx_index, vtx);
        IN(st_index, st);
        IN(vtx_nv_index, vtx_nv);
        IN(vtx_color_index, vtx_color);
#undef IN
        if (v->vtx_nv_index != v->vtx_index && (*r10)++ == 0)
            niffi_check_field(c, NIFF_E_VTX_NV_INDEX, &va, NIFFI_F(niff_cluster_vtx, vtx_nv_index),
                              NIFF_NONE,
                              "%u differs from vtx_index %u; the spec wants them equal, some real "
                              "files index normals separately (R10; first in this ClusterShape)",
                              v->vtx_nv_index, v->vtx_index);
    }
}

static void cluster_shapes(niffi_check *c)
{
    const niff_file *f = c->f;
    for (uint32_t i = 0; i < f->cluster_list.cluster_shape_num; i++) {
        const niff_cluster_shape *s = &f->cluster_list.cluster_shape[i];
        niffi_at at, ka;
        niffi_at_set(&at, &niffi_t_cluster_shape, s, NULL, "ClusterList.cluster_shape", i);
        cluster_glen *cg =
            s->cluster_num ? niffi_calloc(c->alloc, s->cluster_num, sizeof *cg) : NULL;
        if (s->cluster_num && !cg) {
            c->oom = 1;
            return;
        }
        for (uint32_t k = 0; k < s->cluster_num; k++) {
            niffi_at_set(&ka, &niffi_t_cluster, &s->cluster[k], &at, "cluster", k);
            cluster(c, &ka, &s->cluster[k]);
            cluster_groups(f, &s->cluster[k], &cg[k]);
        }
        uint32_t r10 = 0;
        for (uint32_t k = 0; k < s->cluster_tri_num; k++) {
            niffi_at_set(&ka, &niffi_t_cluster_tri, &s->cluster_tri[k], &at, "cluster_tri", k);
            cluster_tri(c, &ka, s, &s->cluster_tri[k], cg, &r10);
        }
        niffi_free(c->alloc, cg);
    }
}

void niffi_check_geometry(niffi_check *c)
{
    const niff_file *f = c->f;
    unsigned char *reads = niffi_geometry_reads(c, NIFF_TAG_TRI_GROUP, f->tri_list.tri_group_num);
    for (uint32_t i = 0; i < f->tri_list.tri_group_num; i++)
        tri_group(c, i, reads ? reads[i] : NIFFI_READS_ANY);
    niffi_free(c->alloc, reads);
    uint32_t *part_shape = NULL;
    if (f->part_list.part_num) {
        part_shape = niffi_calloc(c->alloc, f->part_list.part_num, sizeof *part_shape);
        if (!part_shape) {
            c->oom = 1;
            return;
        }
        for (uint32_t i = 0; i < f->part_list.part_num; i++) part_shape[i] = NIFF_NONE;
    }
    shapes(c, part_shape);
    parts(c, part_shape);
    niffi_free(c->alloc, part_shape);
    if (c->niff2) cluster_shapes(c);
}
