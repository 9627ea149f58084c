/* Skins, the parts' data (skin.h): per part the groups the builder takes
 * (vertices in each node's space, normals, colours, STs, triangle normals,
 * weights in percent, or a MorphPart's tables) and the part itself, of
 * each kind in index order. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "import/skin.h"
#include "util/alloc.h"

/* ---- per-part data ------------------------------------------------------------ */

/* The bind-space (mesh space) position and normal of merged vertex g. */
static void vertex_of(const skin *k, uint32_t g, double p[3], double n[3])
{
    uint32_t i = k->vmesh[g], v = g - k->vbase[i];
    const niff_import_mesh *mesh = niffi_skin_mesh(k, i);
    for (int c = 0; c < 3; c++) p[c] = mesh->position[(size_t)v * 3 + c];
    niffi_import_vertex_normal(mesh, k->smooth[i], v, n);
}

static niff_color color_of(const skin *k, uint32_t g)
{
    uint32_t i = k->vmesh[g], v = g - k->vbase[i];
    const float *c = niffi_skin_mesh(k, i)->color;
    if (!c) return (niff_color){1, 1, 1, 1};
    return (niff_color){c[(size_t)v * 4], c[(size_t)v * 4 + 1], c[(size_t)v * 4 + 2],
                        c[(size_t)v * 4 + 3]};
}

static niff_st st_of(const skin *k, uint32_t g)
{
    uint32_t i = k->vmesh[g], v = g - k->vbase[i];
    const float *s = niffi_skin_mesh(k, i)->st;
    if (!s) return (niff_st){0, 0};
    return (niff_st){s[(size_t)v * 2], s[(size_t)v * 2 + 1]};
}

/* Merged triangle g's mesh-space face normal. */
static void face_of(const skin *k, uint32_t g, double n[3])
{
    uint32_t i = 0;
    while (i + 1 < k->mesh_num && k->tbase[i + 1] <= g) i++;
    niffi_import_face_normal(niffi_skin_mesh(k, i), g - k->tbase[i], n);
}

static niff_vtx to_vtx(const double p[3])
{
    return (niff_vtx){(float)p[0], (float)p[1], (float)p[2]};
}

static niff_vector to_vector(const double n[3])
{
    return (niff_vector){(float)n[0], (float)n[1], (float)n[2]};
}

/* Scratch arrays for one part's groups. */
typedef struct part_arrays {
    const niff_allocator *alloc;
    niff_vtx *vtx;
    niff_vector *nv, *tri_nv;
    niff_color *color;
    niff_st *st;
    float *weight;
} part_arrays;

static int arrays_alloc(part_arrays *a, const niff_allocator *alloc, uint32_t vn, uint32_t tn)
{
    memset(a, 0, sizeof *a);
    a->alloc = alloc;
    a->vtx = niffi_malloc(a->alloc, ((size_t)vn + 1) * sizeof *a->vtx);
    a->nv = niffi_malloc(a->alloc, ((size_t)vn + 1) * sizeof *a->nv);
    a->tri_nv = niffi_malloc(a->alloc, ((size_t)tn + 1) * sizeof *a->tri_nv);
    a->color = niffi_malloc(a->alloc, ((size_t)vn + 1) * sizeof *a->color);
    a->st = niffi_malloc(a->alloc, ((size_t)vn + 1) * sizeof *a->st);
    a->weight = niffi_malloc(a->alloc, ((size_t)vn + 1) * sizeof *a->weight);
    return a->vtx && a->nv && a->tri_nv && a->color && a->st && a->weight;
}

static void arrays_free(part_arrays *a)
{
    niffi_free(a->alloc, a->vtx);
    niffi_free(a->alloc, a->nv);
    niffi_free(a->alloc, a->tri_nv);
    niffi_free(a->alloc, a->color);
    niffi_free(a->alloc, a->st);
    niffi_free(a->alloc, a->weight);
}

/* Positions and normals of the part's vertices, and its owned triangles'
 * normals, moved by `m` (a bone's offset, or a morph table's transform). */
static void fill_moved(const skin *k, const part_info *p, uint32_t part, const double m[16],
                       part_arrays *a)
{
    for (uint32_t i = 0; i < p->vtx_num; i++) {
        double v[3], n[3], q[3];
        vertex_of(k, k->order[p->first + i], v, n);
        niffi_m4_point(m, v, q);
        a->vtx[i] = to_vtx(q);
        niffi_m4_normal(m, n, q);
        a->nv[i] = to_vector(q);
    }
    for (uint32_t o = 0; o < p->tri_num; o++) {
        uint32_t t = k->owned[k->owned_first[part] + o];
        double n[3], q[3];
        face_of(k, t, n);
        niffi_m4_normal(m, n, q);
        a->tri_nv[k->tri_local[t]] = to_vector(q);
    }
}

static void fill_colors(const skin *k, const part_info *p, part_arrays *a)
{
    for (uint32_t i = 0; i < p->vtx_num; i++) {
        a->color[i] = color_of(k, k->order[p->first + i]);
        a->st[i] = st_of(k, k->order[p->first + i]);
    }
}

static uint32_t part_name(skin *k, const part_info *p)
{
    niff_file *f = k->im->f;
    const char *env =
        f->name_list.name[f->envelope_list.envelope[k->envelope].envelope_name_index].name;
    char buf[256];
    if (p->kind == NIFF_TAG_FULL_WEIGHTED_PART) {
        uint32_t obj = k->im->node[k->bone[p->bone[0]].node].obj;
        snprintf(buf, sizeof buf, "%.120s_%.120s", env,
                 f->name_list.name[f->obj_list.obj[obj].obj_name_index].name);
    } else {
        snprintf(buf, sizeof buf, "%.200s_%s%u", env,
                 p->kind == NIFF_TAG_WEIGHTED_PART ? "blend" : "morph", p->index);
    }
    return niff_add_name(f, buf, k->im->err);
}

/* The groups every part kind has: VtxGroup, VtxNvGroup, TriNvGroup from a,
 * colours and ST shared per part. */
static niff_groups add_groups(skin *k, uint32_t name, const part_arrays *a, uint32_t vn,
                              uint32_t tn, uint32_t *color_group, int *ok)
{
    niff_file *f = k->im->f;
    niff_groups g;
    g.vtx_group_index = niff_add_vtx_group(f, name, a->vtx, vn, k->im->err);
    g.vtx_nv_group_index = niff_add_vtx_nv_group(f, a->nv, vn, k->im->err);
    g.tri_nv_group_index = niff_add_tri_nv_group(f, a->tri_nv, tn, k->im->err);
    g.tri_color_group_index = NIFF_NONE;
    g.st_group_index = NIFF_NONE;
    g.vtx_color_group_index = NIFF_NONE;
    if (k->has_color && color_group) {
        if (*color_group == NIFF_NONE)
            *color_group = niff_add_vtx_color_group(f, a->color, vn, k->im->err);
        g.vtx_color_group_index = *color_group;
    }
    *ok = g.vtx_group_index != NIFF_NONE && g.vtx_nv_group_index != NIFF_NONE &&
          g.tri_nv_group_index != NIFF_NONE &&
          (!k->has_color || !color_group || g.vtx_color_group_index != NIFF_NONE);
    return g;
}

static uint32_t add_st(skin *k, const part_arrays *a, uint32_t vn)
{
    return k->has_st ? niff_add_st_group(k->im->f, a->st, vn, k->im->err) : NIFF_NONE;
}

static int full_weighted_part(skin *k, uint32_t part, part_arrays *a)
{
    part_info *p = &k->part[part];
    const canon_bone *b = &k->bone[p->bone[0]];
    int ok;
    uint32_t name = part_name(k, p);
    if (name == NIFF_NONE) return 0;
    fill_moved(k, p, part, b->off, a);
    fill_colors(k, p, a);
    uint32_t color = NIFF_NONE;
    niff_groups g = add_groups(k, name, a, p->vtx_num, p->tri_num, &color, &ok);
    if (!ok) return 0;
    g.st_group_index = add_st(k, a, p->vtx_num);
    if (k->has_st && g.st_group_index == NIFF_NONE) return 0;
    return niff_add_full_weighted_part(k->im->f, k->envelope, name, NIFF_TAG_OBJ_LIST,
                                       k->im->node[b->node].obj, &g, k->im->err) != NIFF_NONE;
}

static int weighted_part(skin *k, uint32_t part, part_arrays *a)
{
    part_info *p = &k->part[part];
    niff_weighted_node node[SET_MAX];
    int ok;
    uint32_t name = part_name(k, p), color = NIFF_NONE;
    if (name == NIFF_NONE) return 0;
    fill_colors(k, p, a);
    for (uint32_t j = 0; j < p->n; j++) {
        const canon_bone *b = &k->bone[p->bone[j]];
        fill_moved(k, p, part, b->off, a);
        for (uint32_t i = 0; i < p->vtx_num; i++) {
            uint32_t g = k->order[p->first + i];
            a->weight[i] = 100.0f * k->inf_w[(size_t)g * k->max_nodes + j];
        }
        /* every node's colour group is the same (aligned, R11) */
        niff_groups g = add_groups(k, name, a, p->vtx_num, p->tri_num, &color, &ok);
        if (!ok) return 0;
        node[j].kind_of_affected_node = NIFF_TAG_OBJ_LIST;
        node[j].affected_node_index = k->im->node[b->node].obj;
        node[j].weight_group_index =
            niff_add_weight_group(k->im->f, name, a->weight, p->vtx_num, k->im->err);
        if (node[j].weight_group_index == NIFF_NONE) return 0;
        node[j].weight_vtx_group_index = g.vtx_group_index;
        node[j].weight_vtx_nv_group_index = g.vtx_nv_group_index;
        node[j].weight_tri_nv_group_index = g.tri_nv_group_index;
        node[j].weight_vtx_color_group_index = g.vtx_color_group_index;
        node[j].weight_tri_color_group_index = NIFF_NONE;
    }
    uint32_t st = add_st(k, a, p->vtx_num);
    if (k->has_st && st == NIFF_NONE) return 0;
    return niff_add_weighted_part(k->im->f, k->envelope, name, st, node, p->n, k->im->err) !=
           NIFF_NONE;
}

/* Table entry at angle theta: each vertex blended in node0's space,
 * w0 · (O0 · v) + w1 · (rel(theta) · O1 · v), normals likewise. */
static void morph_entry(const skin *k, const part_info *p, uint32_t part, double theta,
                        part_arrays *a)
{
    const canon_bone *b0 = &k->bone[p->bone[p->node0_slot]],
                     *b1 = &k->bone[p->bone[1 - p->node0_slot]];
    double rel[16], m1[16];
    niffi_import_morph_rel(&p->hinge, theta, rel);
    niffi_m4_mul(m1, rel, b1->off);
    for (uint32_t i = 0; i < p->vtx_num; i++) {
        uint32_t g = k->order[p->first + i];
        double w0 = k->inf_w[(size_t)g * k->max_nodes + p->node0_slot],
               w1 = k->inf_w[(size_t)g * k->max_nodes + 1 - p->node0_slot];
        double v[3], n[3], q0[3], q1[3], out[3], l = 0.0;
        vertex_of(k, g, v, n);
        niffi_m4_point(b0->off, v, q0);
        niffi_m4_point(m1, v, q1);
        for (int c = 0; c < 3; c++) out[c] = w0 * q0[c] + w1 * q1[c];
        a->vtx[i] = to_vtx(out);
        niffi_m4_normal(b0->off, n, q0);
        niffi_m4_normal(m1, n, q1);
        for (int c = 0; c < 3; c++) out[c] = w0 * q0[c] + w1 * q1[c], l += out[c] * out[c];
        l = sqrt(l);
        for (int c = 0; c < 3; c++) out[c] = l > 0.0 ? out[c] / l : 0.0;
        a->nv[i] = to_vector(out);
    }
    for (uint32_t o = 0; o < p->tri_num; o++) {
        uint32_t t = k->owned[k->owned_first[part] + o];
        /* the face of the blended positions */
        uint32_t i = 0;
        while (i + 1 < k->mesh_num && k->tbase[i + 1] <= t) i++;
        const uint32_t *c = &niffi_skin_mesh(k, i)->triangle[(size_t)(t - k->tbase[i]) * 3];
        double n[3] = {0, 0, 1}, q[3], e0[3], e1[3];
        uint32_t x[3];
        int inside = 1;
        for (int j = 0; j < 3; j++) {
            x[j] = k->vbase[i] + c[j];
            if (k->vpart[x[j]] != part) inside = 0;
        }
        if (inside) {
            const niff_vtx *p0 = &a->vtx[k->vlocal[x[0]]], *p1 = &a->vtx[k->vlocal[x[1]]],
                           *p2 = &a->vtx[k->vlocal[x[2]]];
            e0[0] = p1->x_coordinate - p0->x_coordinate,
            e0[1] = p1->y_coordinate - p0->y_coordinate;
            e0[2] = p1->z_coordinate - p0->z_coordinate;
            e1[0] = p2->x_coordinate - p0->x_coordinate,
            e1[1] = p2->y_coordinate - p0->y_coordinate;
            e1[2] = p2->z_coordinate - p0->z_coordinate;
            q[0] = e0[1] * e1[2] - e0[2] * e1[1];
            q[1] = e0[2] * e1[0] - e0[0] * e1[2];
            q[2] = e0[0] * e1[1] - e0[1] * e1[0];
            double l = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
            if (l > 0.0)
                for (int j = 0; j < 3; j++) n[j] = q[j] / l;
        } else { /* corners elsewhere: node0's copy of the bind-pose face */
            face_of(k, t, q);
            niffi_m4_normal(b0->off, q, n);
        }
        a->tri_nv[k->tri_local[t]] = to_vector(n);
    }
}

static int morph_part(skin *k, uint32_t part, part_arrays *a)
{
    part_info *p = &k->part[part];
    niffi_import *im = k->im;
    uint32_t table_num = im->opts.morph_table_num, name = part_name(k, p), color = NIFF_NONE;
    niff_morph_table table[65];
    int ok;
    if (name == NIFF_NONE) return 0;
    fill_colors(k, p, a);
    for (uint32_t t = 0; t < table_num; t++) {
        double theta = 3.14159265358979323846 * (double)t / (double)(table_num - 1);
        morph_entry(k, p, part, theta, a);
        niff_groups g = add_groups(k, name, a, p->vtx_num, p->tri_num, &color, &ok);
        if (!ok) return 0;
        table[t].morph_vtx_group_index = g.vtx_group_index;
        table[t].morph_vtx_nv_group_index = g.vtx_nv_group_index;
        table[t].morph_tri_nv_group_index = g.tri_nv_group_index;
        table[t].morph_vtx_color_group_index = g.vtx_color_group_index;
        table[t].morph_tri_color_group_index = NIFF_NONE;
    }
    uint32_t st = add_st(k, a, p->vtx_num);
    if (k->has_st && st == NIFF_NONE) return 0;
    return niff_add_morph_part(im->f, k->envelope, name, NIFF_TAG_OBJ_LIST,
                               im->node[p->hinge.node0].obj, NIFF_TAG_OBJ_LIST,
                               im->node[p->hinge.node1].obj, st, table, table_num,
                               im->err) != NIFF_NONE;
}

/* Parts of each kind are appended in their index order. */
int niffi_skin_build_parts(skin *k)
{
    static const uint32_t kinds[3] = {NIFF_TAG_FULL_WEIGHTED_PART, NIFF_TAG_WEIGHTED_PART,
                                      NIFF_TAG_MORPH_PART};
    niff_import_report *r = k->im->report;
    for (int kind = 0; kind < 3; kind++) {
        for (uint32_t i = 0; i < k->part_num; i++) {
            part_info *p = &k->part[i];
            if (p->kind != kinds[kind]) continue;
            part_arrays a;
            int ok = arrays_alloc(&a, ALLOC, p->vtx_num, p->tri_num);
            if (!ok) {
                arrays_free(&a);
                return niffi_skin_oom(k->im);
            }
            ok = kind == 0   ? full_weighted_part(k, i, &a)
                 : kind == 1 ? weighted_part(k, i, &a)
                             : morph_part(k, i, &a);
            arrays_free(&a);
            if (!ok) return 0;
            r->envelope_vtx_num += p->vtx_num;
            if (kind == 0) r->full_weighted_part_num++;
            if (kind == 1) r->weighted_part_num++;
            if (kind == 2) r->morph_part_num++;
        }
    }
    return 1;
}
