/* The triangle corners of each kind of geometry a Shape can show: TriGroup
 * (NIFF 1.0 and 2.0), Envelope and ClusterShape, resolved to values with
 * every index checked; and the TriGroup shape keys. */
#include <stdlib.h>
#include <string.h>

#include "convert/view_internal.h"

/* ------------------------------------------------------------ group lookups */

const niff_vtx_group *niffi_vtx_group(const niff_file *f, uint32_t g)
{
    return g < f->vtx_list.vtx_group_num ? &f->vtx_list.vtx_group[g] : NULL;
}
const niff_vtx_nv_group *niffi_vtx_nv_group(const niff_file *f, uint32_t g)
{
    return g < f->vector_list.vtx_nv_group_num ? &f->vector_list.vtx_nv_group[g] : NULL;
}
const niff_tri_nv_group *niffi_tri_nv_group(const niff_file *f, uint32_t g)
{
    return g < f->vector_list.tri_nv_group_num ? &f->vector_list.tri_nv_group[g] : NULL;
}
const niff_vtx_color_group *niffi_vtx_color_group(const niff_file *f, uint32_t g)
{
    return g < f->color_list.vtx_color_group_num ? &f->color_list.vtx_color_group[g] : NULL;
}
const niff_tri_color_group *niffi_tri_color_group(const niff_file *f, uint32_t g)
{
    return g < f->color_list.tri_color_group_num ? &f->color_list.tri_color_group[g] : NULL;
}
const niff_st_group *niffi_st_group(const niff_file *f, uint32_t g)
{
    return g < f->st_list.st_group_num ? &f->st_list.st_group[g] : NULL;
}

/* Entry i of a group as floats; 0 when the group is missing or too short. */
static int vtx_at(const niff_file *f, uint32_t g, uint32_t i, float out[3])
{
    const niff_vtx_group *vg = niffi_vtx_group(f, g);
    if (!vg || i >= vg->vtx_num) return 0;
    out[0] = vg->vtx[i].x_coordinate;
    out[1] = vg->vtx[i].y_coordinate;
    out[2] = vg->vtx[i].z_coordinate;
    return 1;
}
static int vtx_nv_at(const niff_file *f, uint32_t g, uint32_t i, float out[3])
{
    const niff_vtx_nv_group *ng = niffi_vtx_nv_group(f, g);
    if (!ng || i >= ng->vtx_nv_num) return 0;
    out[0] = ng->vtx_nv[i].x_vector;
    out[1] = ng->vtx_nv[i].y_vector;
    out[2] = ng->vtx_nv[i].z_vector;
    return 1;
}
static int tri_nv_at(const niff_file *f, uint32_t g, uint32_t i, float out[3])
{
    const niff_tri_nv_group *ng = niffi_tri_nv_group(f, g);
    if (!ng || i >= ng->tri_nv_num) return 0;
    out[0] = ng->tri_nv[i].x_vector;
    out[1] = ng->tri_nv[i].y_vector;
    out[2] = ng->tri_nv[i].z_vector;
    return 1;
}
static int color_of(const niff_color *c, float out[4])
{
    out[0] = c->red_component;
    out[1] = c->green_component;
    out[2] = c->blue_component;
    out[3] = c->alpha_component;
    return 1;
}
static int vtx_color_at(const niff_file *f, uint32_t g, uint32_t i, float out[4])
{
    const niff_vtx_color_group *cg = niffi_vtx_color_group(f, g);
    return cg && i < cg->vtx_color_num ? color_of(&cg->vtx_color[i], out) : 0;
}
static int tri_color_at(const niff_file *f, uint32_t g, uint32_t i, float out[4])
{
    const niff_tri_color_group *cg = niffi_tri_color_group(f, g);
    return cg && i < cg->tri_color_num ? color_of(&cg->tri_color[i], out) : 0;
}
static int st_at(const niff_file *f, uint32_t g, uint32_t i, float out[2])
{
    const niff_st_group *sg = niffi_st_group(f, g);
    if (!sg || i >= sg->st_num) return 0;
    out[0] = sg->st[i].s_texture_coordinate;
    out[1] = sg->st[i].t_texture_coordinate;
    return 1;
}

/* n entries of VtxGroup / VtxNvGroup g as 3n floats (zeros where missing). */
static float *copy_vtx(niff_view *s, uint32_t g, uint32_t n)
{
    float *out = niffi_view_alloc(s, n ? n : 1, 3 * sizeof(float));
    for (uint32_t i = 0; out && i < n; i++) vtx_at(s->file, g, i, &out[3 * (size_t)i]);
    return out;
}
static float *copy_vtx_nv(niff_view *s, uint32_t g, uint32_t n)
{
    float *out = niffi_view_alloc(s, n ? n : 1, 3 * sizeof(float));
    for (uint32_t i = 0; out && i < n; i++) vtx_nv_at(s->file, g, i, &out[3 * (size_t)i]);
    return out;
}

/* A part with node_num nodes and one copy slot per node. */
static int part_init(niff_view *s, niff_view_part *p, uint32_t kind, uint32_t index,
                     uint32_t name_index, uint32_t node_num)
{
    memset(p, 0, sizeof *p);
    p->kind = kind;
    p->index = index;
    p->name_index = name_index;
    p->node_num = node_num;
    p->node = niffi_view_alloc(s, node_num ? node_num : 1, sizeof *p->node);
    p->position = niffi_view_alloc(s, node_num ? node_num : 1, sizeof *p->position);
    p->normal = niffi_view_alloc(s, node_num ? node_num : 1, sizeof *p->normal);
    return p->node && p->position && p->normal;
}

/* Normal, colour and ST of a corner by the material's needs. */
typedef struct corner_src {
    uint32_t vtx_nv_group, vtx_nv_index; /* vertex normal (in the vertex's part) */
    int tri_normal_ok;                   /* the triangle normal is in the vertex's space */
    uint32_t tri_nv_group, tri_nv_index;
    uint32_t vtx_color_group, vtx_color_index;
    uint32_t tri_color_group, tri_color_index;
    uint32_t st_group, st_index;
} corner_src;

static void corner_fill(const niff_file *f, const niffi_corner_needs *needs, const corner_src *src,
                        uint32_t nv_num, niffi_corner *c)
{
    c->nv = NIFF_NONE;
    c->has_normal = 0;
    if (needs->flat && src->tri_normal_ok)
        c->has_normal = tri_nv_at(f, src->tri_nv_group, src->tri_nv_index, c->normal);
    if (!c->has_normal && src->vtx_nv_index < nv_num &&
        vtx_nv_at(f, src->vtx_nv_group, src->vtx_nv_index, c->normal)) {
        c->has_normal = 1;
        c->nv = src->vtx_nv_index;
    }
    if (!c->has_normal && src->tri_normal_ok)
        c->has_normal = tri_nv_at(f, src->tri_nv_group, src->tri_nv_index, c->normal);
    c->has_color = 0;
    if (needs->vertex_color) {
        if (needs->vertex_color == 2)
            c->has_color = tri_color_at(f, src->tri_color_group, src->tri_color_index, c->color);
        if (!c->has_color)
            c->has_color = vtx_color_at(f, src->vtx_color_group, src->vtx_color_index, c->color);
        if (!c->has_color)
            c->has_color = tri_color_at(f, src->tri_color_group, src->tri_color_index, c->color);
    }
    if (c->has_color && !needs->color_rgb) c->color[0] = c->color[1] = c->color[2] = 1.0f;
    if (c->has_color && !needs->color_alpha) c->color[3] = 1.0f;
    c->has_st = st_at(f, src->st_group, src->st_index, c->st);
    c->st_index = c->has_st ? src->st_index : NIFF_NONE;
}

/* ------------------------------------------------------------ TriGroup */

/* Entries of a reference area and its first group. */
static uint32_t area_num(const niff_tri_group *g, const niff_tri_ref_area *a, uint32_t full,
                         uint32_t key)
{
    if (!a->group_index) return 0;
    if (g->tri_anim_type & full)
        return g->tri_anim_frame_num < 0xffffffffu ? g->tri_anim_frame_num + 1 : 0;
    if (g->tri_anim_type & key) return a->anim_key_num;
    return 1;
}
static uint32_t area_group(const niff_tri_group *g, const niff_tri_ref_area *a, uint32_t full,
                           uint32_t key)
{
    return area_num(g, a, full, key) ? a->group_index[0] : NIFF_NONE;
}

int niffi_view_tri_group(niffi_mesh_build *b, uint32_t tri_group)
{
    niff_view *s = b->scene;
    const niff_file *f = s->file;
    const niff_tri_group *g = &f->tri_list.tri_group[tri_group];
    niff_view_mesh *m = b->mesh;
    uint32_t vg = area_group(g, &g->vtx, NIFF_TRI_ANIM_VTX_FULL, NIFF_TRI_ANIM_VTX_KEY);
    uint32_t nvg = area_group(g, &g->vtx_nv, NIFF_TRI_ANIM_VTX_NV_FULL, NIFF_TRI_ANIM_VTX_NV_KEY);
    uint32_t tnvg = area_group(g, &g->tri_nv, NIFF_TRI_ANIM_TRI_NV_FULL, NIFF_TRI_ANIM_TRI_NV_KEY);
    uint32_t vcg =
        area_group(g, &g->vtx_color, NIFF_TRI_ANIM_VTX_COLOR_FULL, NIFF_TRI_ANIM_VTX_COLOR_KEY);
    uint32_t tcg =
        area_group(g, &g->tri_color, NIFF_TRI_ANIM_TRI_COLOR_FULL, NIFF_TRI_ANIM_TRI_COLOR_KEY);
    uint32_t stg = area_group(g, &g->st, NIFF_TRI_ANIM_ST_FULL, NIFF_TRI_ANIM_ST_KEY);
    const niff_vtx_group *vgroup = niffi_vtx_group(f, vg);
    const niff_vtx_nv_group *nvgroup = niffi_vtx_nv_group(f, nvg);
    uint32_t vtx_num = vgroup ? vgroup->vtx_num : 0, nv_num = nvgroup ? nvgroup->vtx_nv_num : 0;
    uint32_t *tri_part;

    m->part_num = 1;
    m->part = niffi_view_alloc(s, 1, sizeof *m->part);
    if (!m->part ||
        !part_init(s, &m->part[0], NIFF_TAG_TRI_GROUP, tri_group, g->tri_group_name_index, 1))
        return -1;
    niff_view_part *p = &m->part[0];
    p->node[0] = b->obj;
    p->vtx_num = vtx_num;
    p->nv_num = nv_num;
    p->position[0] = copy_vtx(s, vg, vtx_num);
    p->normal[0] = nv_num ? copy_vtx_nv(s, nvg, nv_num) : NULL;
    if (!p->position[0] || (nv_num && !p->normal[0])) return -1;

    tri_part = niffi_view_tri_parts(s, b->shape, g->tri_num);
    if (!tri_part) return -1;
    for (uint32_t t = 0; t < g->tri_num; t++) {
        const niff_tri *tri = &g->tri[t];
        const uint32_t vi[3] = {tri->vtx_index0, tri->vtx_index1, tri->vtx_index2};
        const uint32_t ni[3] = {tri->vtx_nv_index0, tri->vtx_nv_index1, tri->vtx_nv_index2};
        const uint32_t ci[3] = {tri->vtx_color_index0, tri->vtx_color_index1,
                                tri->vtx_color_index2};
        const uint32_t si[3] = {tri->st_index0, tri->st_index1, tri->st_index2};
        uint32_t mat = niffi_view_material(s, b->obj, b->shape, tri_part[t]);
        niffi_corner c[3];
        int ok = 1;
        if (mat == NIFF_NONE) {
            niffi_free(VA(s), tri_part);
            return -1;
        }
        niffi_corner_needs needs = niffi_view_needs(s, mat);
        for (int k = 0; k < 3 && ok; k++) {
            corner_src src = {
                nvg, ni[k], 1, tnvg, tri->tri_nv_index, vcg, ci[k], tcg, tri->tri_color_index,
                stg, si[k]};
            ok = vi[k] < vtx_num;
            c[k].part = 0;
            c[k].vtx = vi[k];
            corner_fill(f, &needs, &src, nv_num, &c[k]);
        }
        if (ok) niffi_mesh_add_tri(b, mat, c);
    }
    niffi_free(VA(s), tri_part);
    return 0;
}

/* ---- shape keys */

typedef struct area_keys {
    uint32_t num;
    const uint32_t *frame; /* NULL: FULL, frame k = k */
    const uint32_t *group;
} area_keys;

static area_keys keys_of(const niff_tri_group *g, const niff_tri_ref_area *a, uint32_t full,
                         uint32_t key)
{
    area_keys k = {0, NULL, NULL};
    if (!(g->tri_anim_type & (full | key))) return k;
    k.num = area_num(g, a, full, key);
    k.frame = (g->tri_anim_type & full) ? NULL : a->anim_key;
    k.group = a->group_index;
    if (!(g->tri_anim_type & full) && !a->anim_key) k.num = 0;
    return k;
}

static float key_frame(const area_keys *k, uint32_t i)
{
    return k->frame ? (float)k->frame[i] : (float)i;
}

/* The segment of `k` at `frame`: groups g0, g1 and the blend u. */
static void key_segment(const area_keys *k, float frame, uint32_t *g0, uint32_t *g1, float *u)
{
    uint32_t i = 0;
    while (i + 1 < k->num && !(frame < key_frame(k, i + 1))) i++;
    *g0 = *g1 = k->group[i];
    *u = 0;
    if (i + 1 < k->num && frame > key_frame(k, i)) {
        float f0 = key_frame(k, i), f1 = key_frame(k, i + 1);
        *g1 = k->group[i + 1];
        if (f1 > f0) *u = (frame - f0) / (f1 - f0);
    }
}

static int cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return x < y ? -1 : x > y;
}

int niffi_view_tri_group_keys(niffi_mesh_build *b, uint32_t tri_group)
{
    niff_view *s = b->scene;
    const niff_file *f = s->file;
    const niff_tri_group *g = &f->tri_list.tri_group[tri_group];
    niff_view_mesh *m = b->mesh;
    area_keys kv = keys_of(g, &g->vtx, NIFF_TRI_ANIM_VTX_FULL, NIFF_TRI_ANIM_VTX_KEY);
    area_keys kn = keys_of(g, &g->vtx_nv, NIFF_TRI_ANIM_VTX_NV_FULL, NIFF_TRI_ANIM_VTX_NV_KEY);
    uint32_t other = NIFF_TRI_ANIM_TRI_COLOR_FULL | NIFF_TRI_ANIM_TRI_COLOR_KEY |
                     NIFF_TRI_ANIM_VTX_COLOR_FULL | NIFF_TRI_ANIM_VTX_COLOR_KEY |
                     NIFF_TRI_ANIM_TRI_NV_FULL | NIFF_TRI_ANIM_TRI_NV_KEY | NIFF_TRI_ANIM_ST_FULL |
                     NIFF_TRI_ANIM_ST_KEY;
    uint32_t n = 0, total = kv.num + kn.num;
    float *frames;

    if (g->tri_anim_type & other)
        niffi_view_note(s,
                        "TriGroup %u: colour, triangle-normal and ST animation (tri_anim_type "
                        "0x%08x): only the first group is exported",
                        (unsigned)tri_group, (unsigned)g->tri_anim_type);
    if (total < 2 || kv.num + kn.num < kv.num) return 0;
    if ((uint64_t)total * m->vtx_num > ((uint64_t)1 << 24)) {
        niffi_view_note(s, "TriGroup %u: %u shape keys of %u vertices: too many, not exported",
                        (unsigned)tri_group, (unsigned)total, (unsigned)m->vtx_num);
        return 0;
    }
    frames = niffi_malloc(VA(s), total * sizeof *frames);
    if (!frames) return -1;
    for (uint32_t i = 0; i < kv.num; i++) frames[n++] = key_frame(&kv, i);
    for (uint32_t i = 0; i < kn.num; i++) frames[n++] = key_frame(&kn, i);
    qsort(frames, n, sizeof *frames, cmp_float);
    uint32_t u = 0;
    for (uint32_t i = 0; i < n; i++)
        if (u == 0 || frames[i] != frames[u - 1]) frames[u++] = frames[i];
    if (u < 2) {
        niffi_free(VA(s), frames);
        return 0;
    }
    m->key = niffi_view_alloc(s, u, sizeof *m->key);
    if (!m->key) {
        niffi_free(VA(s), frames);
        return -1;
    }
    m->key_num = u;
    for (uint32_t k = 0; k < u; k++) {
        niff_view_shape_key *key = &m->key[k];
        key->frame = frames[k];
        key->position = niffi_view_alloc(s, m->vtx_num ? m->vtx_num : 1, 3 * sizeof(float));
        if (m->normal && kn.num)
            key->normal = niffi_view_alloc(s, m->vtx_num ? m->vtx_num : 1, 3 * sizeof(float));
        if (!key->position || (m->normal && kn.num && !key->normal)) {
            niffi_free(VA(s), frames);
            return -1;
        }
        uint32_t pg0 = 0, pg1 = 0, ng0 = 0, ng1 = 0;
        float pu = 0, nu = 0;
        if (kv.num) key_segment(&kv, key->frame, &pg0, &pg1, &pu);
        if (kn.num) key_segment(&kn, key->frame, &ng0, &ng1, &nu);
        for (uint32_t v = 0; v < m->vtx_num; v++) {
            float *po = &key->position[3 * (size_t)v], a[3], c[3];
            memcpy(po, &m->position[3 * (size_t)v], 3 * sizeof(float));
            if (kv.num && vtx_at(f, pg0, m->vtx_index[v], a) && vtx_at(f, pg1, m->vtx_index[v], c))
                for (int i = 0; i < 3; i++) po[i] = a[i] + pu * (c[i] - a[i]);
            if (!key->normal) continue;
            float *no = &key->normal[3 * (size_t)v];
            memcpy(no, &m->normal[3 * (size_t)v], 3 * sizeof(float));
            if (m->vtx_nv[v] != NIFF_NONE && vtx_nv_at(f, ng0, m->vtx_nv[v], a) &&
                vtx_nv_at(f, ng1, m->vtx_nv[v], c))
                for (int i = 0; i < 3; i++) no[i] = a[i] + nu * (c[i] - a[i]);
        }
    }
    niffi_free(VA(s), frames);
    return 0;
}

/* ------------------------------------------------------------ Envelope */

/* The groups a part's corners read, by kind. */
typedef struct env_groups {
    uint32_t vtx_nv, tri_nv, vtx_color, tri_color, st;
} env_groups;

static env_groups part_groups(const niff_file *f, const niff_envelope *e, uint32_t kind,
                              uint32_t index)
{
    env_groups g = {NIFF_NONE, NIFF_NONE, NIFF_NONE, NIFF_NONE, NIFF_NONE};
    if (kind == NIFF_TAG_FULL_WEIGHTED_PART && index < e->full_weighted_part_num) {
        const niff_full_weighted_part *p = &e->full_weighted_part[index];
        g.vtx_nv = p->full_weighted_vtx_nv_group_index;
        g.tri_nv = p->full_weighted_tri_nv_group_index;
        g.vtx_color = p->full_weighted_vtx_color_group_index;
        g.tri_color = p->full_weighted_tri_color_group_index;
        g.st = p->full_weighted_st_group_index;
    } else if (kind == NIFF_TAG_WEIGHTED_PART && index < e->weighted_part_num) {
        const niff_weighted_part *p = &e->weighted_part[index];
        uint32_t slots = p->affected_node_num + p->external_affected_obj_num;
        if (slots && p->weight_vtx_nv_group_index) g.vtx_nv = p->weight_vtx_nv_group_index[0];
        g.vtx_color = niff_weighted_part_vtx_color_group(f, p);
        for (uint32_t j = 0; j < slots && p->weight_tri_color_group_index; j++) {
            const niff_tri_color_group *tg =
                niffi_tri_color_group(f, p->weight_tri_color_group_index[j]);
            if (tg && tg->tri_color_num) {
                g.tri_color = p->weight_tri_color_group_index[j];
                break;
            }
        }
        g.st = p->weight_st_group_index;
    } else if (kind == NIFF_TAG_MORPH_PART && index < e->morph_part_num) {
        const niff_morph_part *p = &e->morph_part[index];
        if (p->table_num && p->morph_vtx_color_group_index) {
            g.vtx_nv = p->morph_vtx_nv_group_index[0]; /* table 0, as the positions */
            g.vtx_color = p->morph_vtx_color_group_index[0];
            g.tri_color = p->morph_tri_color_group_index[0];
        }
        g.st = p->morph_st_group_index;
    }
    return g;
}

/* Copies what part k of the compiled envelope needs into mesh part k. */
static int envelope_part(niff_view *s, const niff_envelope *e, const niff_eval_part *ep,
                         niff_view_part *p)
{
    uint32_t vn = ep->vtx_num, nn = ep->nv_num;
    if (!part_init(s, p, ep->kind, ep->index, ep->name_index, ep->node_num)) return -1;
    memcpy(p->node, ep->node, ep->node_num * sizeof *p->node);
    p->vtx_num = vn;
    p->nv_num = nn;
    if (ep->kind == NIFF_TAG_FULL_WEIGHTED_PART) {
        const niff_full_weighted_part *fw = &e->full_weighted_part[ep->index];
        p->position[0] = copy_vtx(s, fw->full_weighted_vtx_group_index, vn);
        p->normal[0] = nn ? copy_vtx_nv(s, fw->full_weighted_vtx_nv_group_index, nn) : NULL;
        return p->position[0] && (!nn || p->normal[0]) ? 0 : -1;
    }
    if (ep->kind == NIFF_TAG_WEIGHTED_PART) {
        const niff_weighted_part *w = &e->weighted_part[ep->index];
        const niff_file *f = s->file;
        p->weight = niffi_view_alloc(s, (size_t)ep->node_num * (vn ? vn : 1), sizeof(float));
        if (!p->weight) return -1;
        for (uint32_t j = 0; j < ep->node_num; j++) {
            uint32_t wg = w->weight_group_index[j];
            p->position[j] = copy_vtx(s, w->weight_vtx_group_index[j], vn);
            p->normal[j] = nn ? copy_vtx_nv(s, w->weight_vtx_nv_group_index[j], nn) : NULL;
            if (!p->position[j] || (nn && !p->normal[j])) return -1;
            for (uint32_t i = 0; i < vn; i++)
                if (wg < f->weight_list.weight_group_num &&
                    i < f->weight_list.weight_group[wg].weight_num)
                    p->weight[(size_t)j * vn + i] =
                        f->weight_list.weight_group[wg].weight[i] / 100.0f;
        }
        return 0;
    }
    /* MorphPart: every table in node0's space */
    const niff_morph_part *mp = &e->morph_part[ep->index];
    p->table_num = mp->table_num;
    p->table_position = niffi_view_alloc(s, mp->table_num ? mp->table_num : 1, sizeof(float *));
    p->table_normal = niffi_view_alloc(s, mp->table_num ? mp->table_num : 1, sizeof(float *));
    if (!p->table_position || !p->table_normal) return -1;
    for (uint32_t t = 0; t < mp->table_num; t++) {
        p->table_position[t] = copy_vtx(s, mp->morph_vtx_group_index[t], vn);
        p->table_normal[t] = nn ? copy_vtx_nv(s, mp->morph_vtx_nv_group_index[t], nn) : NULL;
        if (!p->table_position[t] || (nn && !p->table_normal[t])) return -1;
    }
    p->position[0] = p->table_position[0];
    p->normal[0] = p->table_normal[0];
    for (uint32_t j = 1; j < p->node_num; j++) {
        p->position[j] = p->table_position[0];
        p->normal[j] = p->table_normal[0];
    }
    return 0;
}

/* Index of part (kind, index) in env->part, which lists the
 * FullWeightedParts, then the WeightedParts, then the MorphParts, each in
 * file order (niff/eval.h); NIFF_NONE when there is no such part. */
static uint32_t part_slot(const niff_compiled_envelope *env, uint32_t kind, uint32_t index)
{
    uint32_t fw = env->full_weighted_part_num, w = env->weighted_part_num, m = env->morph_part_num;
    if (kind == NIFF_TAG_FULL_WEIGHTED_PART && index < fw) return index;
    if (kind == NIFF_TAG_WEIGHTED_PART && index < w) return fw + index;
    if (kind == NIFF_TAG_MORPH_PART && index < m) return fw + w + index;
    return NIFF_NONE;
}

int niffi_view_envelope(niffi_mesh_build *b, uint32_t envelope)
{
    niff_view *s = b->scene;
    const niff_file *f = s->file;
    const niff_envelope *e = &f->envelope_list.envelope[envelope];
    niff_view_mesh *m = b->mesh;
    niffi_view_mesh *in = m->internal_;
    niff_error err;
    uint32_t *tri_part;

    in->env = niff_envelope_compile(f, envelope, &s->internal_->opts.eval, &err);
    if (!in->env) {
        if (err.code == NIFF_E_OUT_OF_MEMORY) return -1;
        niffi_view_note(s, "Envelope %u: %s%s%s: not exported", (unsigned)envelope, err.path,
                        err.path[0] ? ": " : "", err.message);
        return 1;
    }
    in->out =
        niffi_malloc(VA(s), niff_envelope_output_floats(in->env) * sizeof(float) + sizeof(float));
    m->part_num = in->env->part_num;
    m->part = niffi_view_alloc(s, m->part_num ? m->part_num : 1, sizeof *m->part);
    in->eval_part = niffi_view_alloc(s, m->part_num ? m->part_num : 1, sizeof(uint32_t));
    if (!in->out || !m->part || !in->eval_part) return -1;
    for (uint32_t k = 0; k < m->part_num; k++) {
        const niff_eval_part *ep = &in->env->part[k];
        if (part_slot(in->env, ep->kind, ep->index) != k) return 1; /* not the documented order */
        in->eval_part[k] = k;
        if (envelope_part(s, e, ep, &m->part[k]) != 0) return -1;
    }

    tri_part = niffi_view_tri_parts(s, b->shape, e->envelope_tri_num);
    if (!tri_part) return -1;
    for (uint32_t t = 0; t < e->envelope_tri_num; t++) {
        const niff_envelope_tri *tri = &e->envelope_tri[t];
        env_groups owner =
            part_groups(f, e, tri->kind_of_envelope_for_tri, tri->envelope_part_index_for_tri);
        uint32_t mat = niffi_view_material(s, b->obj, b->shape, tri_part[t]);
        niffi_corner c[3];
        int ok = 1;
        if (mat == NIFF_NONE) {
            niffi_free(VA(s), tri_part);
            return -1;
        }
        niffi_corner_needs needs = niffi_view_needs(s, mat);
        needs.flat = 0; /* vertex normals: the owner's triangle normals are in another space */
        for (int k = 0; k < 3 && ok; k++) {
            const niff_envelope_vtx *x = &tri->envelope_vtx[k];
            uint32_t slot = part_slot(in->env, x->kind_of_envelope_part, x->envelope_part_index);
            ok = slot != NIFF_NONE && x->vtx_index < m->part[slot].vtx_num;
            if (!ok) break;
            env_groups g = part_groups(f, e, x->kind_of_envelope_part, x->envelope_part_index);
            corner_src src = {g.vtx_nv,
                              x->vtx_nv_index,
                              0,
                              NIFF_NONE,
                              NIFF_NONE,
                              g.vtx_color,
                              x->vtx_color_index,
                              owner.tri_color,
                              tri->tri_color_index,
                              g.st,
                              x->st_index};
            c[k].part = slot;
            c[k].vtx = x->vtx_index;
            corner_fill(f, &needs, &src, m->part[slot].nv_num, &c[k]);
            /* the normal is the part's own copy (node 0's, as position) */
            if (c[k].nv != NIFF_NONE)
                memcpy(c[k].normal, &m->part[slot].normal[0][3 * (size_t)c[k].nv],
                       3 * sizeof(float));
        }
        if (ok) niffi_mesh_add_tri(b, mat, c);
    }
    niffi_free(VA(s), tri_part);
    return 0;
}

/* ------------------------------------------------------------ ClusterShape */

int niffi_view_cluster_shape(niffi_mesh_build *b, uint32_t cluster_shape)
{
    niff_view *s = b->scene;
    const niff_file *f = s->file;
    const niff_cluster_shape *cs = &f->cluster_list.cluster_shape[cluster_shape];
    niff_view_mesh *m = b->mesh;
    uint32_t *tri_part;

    m->part_num = cs->cluster_num;
    m->part = niffi_view_alloc(s, m->part_num ? m->part_num : 1, sizeof *m->part);
    if (!m->part) return -1;
    for (uint32_t k = 0; k < cs->cluster_num; k++) {
        const niff_cluster *cl = &cs->cluster[k];
        niff_view_part *p = &m->part[k];
        uint32_t node = niff_node_id(f, cl->kind_of_transform_node, cl->transform_node_index);
        const niff_vtx_group *vg = niffi_vtx_group(f, cl->cluster_vtx_group_index);
        const niff_vtx_nv_group *ng = niffi_vtx_nv_group(f, cl->cluster_vtx_nv_group_index);
        if (!part_init(s, p, NIFF_TAG_CLUSTER, k, cl->cluster_name_index, 1)) return -1;
        p->node[0] = node;
        if (node == NIFF_NONE) {
            niffi_view_note(s,
                            "ClusterShape %u: Cluster %u has no node (external or out of "
                            "range): its triangles are not exported",
                            (unsigned)cluster_shape, (unsigned)k);
            vg = NULL;
            ng = NULL;
        }
        p->vtx_num = vg ? vg->vtx_num : 0;
        p->nv_num = ng ? ng->vtx_nv_num : 0;
        p->position[0] = copy_vtx(s, cl->cluster_vtx_group_index, p->vtx_num);
        p->normal[0] = p->nv_num ? copy_vtx_nv(s, cl->cluster_vtx_nv_group_index, p->nv_num) : NULL;
        if (!p->position[0] || (p->nv_num && !p->normal[0])) return -1;
    }

    tri_part = niffi_view_tri_parts(s, b->shape, cs->cluster_tri_num);
    if (!tri_part) return -1;
    for (uint32_t t = 0; t < cs->cluster_tri_num; t++) {
        const niff_cluster_tri *tri = &cs->cluster_tri[t];
        uint32_t owner = tri->cluster_index_for_tri;
        const niff_cluster *oc = owner < cs->cluster_num ? &cs->cluster[owner] : NULL;
        uint32_t mat = niffi_view_material(s, b->obj, b->shape, tri_part[t]);
        niffi_corner c[3];
        int ok = 1;
        if (mat == NIFF_NONE) {
            niffi_free(VA(s), tri_part);
            return -1;
        }
        niffi_corner_needs needs = niffi_view_needs(s, mat);
        for (int k = 0; k < 3 && ok; k++) {
            const niff_cluster_vtx *x = &tri->cluster_vtx[k];
            ok = x->kind_of_cluster == NIFF_TAG_CLUSTER && x->cluster_index < cs->cluster_num &&
                 x->vtx_index < m->part[x->cluster_index].vtx_num;
            if (!ok) break;
            const niff_cluster *cl = &cs->cluster[x->cluster_index];
            corner_src src = {cl->cluster_vtx_nv_group_index,
                              x->vtx_nv_index,
                              oc == cl,
                              oc ? oc->cluster_tri_nv_group_index : NIFF_NONE,
                              tri->tri_nv_index,
                              cl->cluster_vtx_color_group_index,
                              x->vtx_color_index,
                              oc ? oc->cluster_tri_color_group_index : NIFF_NONE,
                              tri->tri_color_index,
                              cl->cluster_st_group_index,
                              x->st_index};
            c[k].part = x->cluster_index;
            c[k].vtx = x->vtx_index;
            corner_fill(f, &needs, &src, m->part[x->cluster_index].nv_num, &c[k]);
        }
        if (ok) niffi_mesh_add_tri(b, mat, c);
    }
    niffi_free(VA(s), tri_part);
    return 0;
}
