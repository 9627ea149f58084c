/* Skins (docs/import.md, "Skins"): the skinned meshes of one node become
 * one Envelope. Each vertex's weights are pruned (below min_weight, beyond
 * max_nodes) and renormalised to 100 %; vertices moved by the same set of
 * bones form one part: a set of one a FullWeightedPart (the vertex in that
 * node's space), a larger set a WeightedPart (per node the vertex in that
 * node's space, its normal and its weight in percent), or, for two nodes
 * that qualify and with opts.morph_table_num, a MorphPart. Triangles become
 * EnvelopeTris in the meshes' order; a Shape on the node's Obj draws them,
 * one Part per mesh. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "import/internal.h"
#include "util/alloc.h"

#define SET_MAX NIFF_IMPORT_MAX_NODES_LIMIT
/* working memory: the caller's allocator (every function here has its skin k) */
#define ALLOC (&k->im->opts.allocator)

typedef struct canon_bone {
    uint32_t node;
    double off[16];
} canon_bone;

typedef struct part_info {
    uint32_t kind;  /* NIFF_TAG_FULL_WEIGHTED_PART, _WEIGHTED_PART or _MORPH_PART */
    uint32_t index; /* among the parts of its kind */
    uint32_t first; /* its vertices: order[first .. first + vtx_num) */
    uint32_t vtx_num, tri_num;
    uint32_t n, bone[SET_MAX]; /* canonical bones, ascending */
    niffi_import_hinge hinge;  /* MorphParts */
    int node0_slot;            /* MorphParts: which of bone[0], bone[1] is node0 */
} part_info;

typedef struct skin {
    niffi_import *im;
    uint32_t node;
    uint32_t *mesh, mesh_num; /* the skinned meshes of the node, in order */
    uint32_t *vbase, *tbase;  /* per listed mesh: its first merged vertex / triangle */
    uint32_t vtx_num, tri_num;
    uint32_t *vmesh; /* merged vertex -> listed mesh */
    double **smooth; /* per listed mesh: normals made for it, or NULL */
    canon_bone *bone;
    uint32_t bone_num;
    uint32_t *bone_canon, *cbase; /* per listed mesh, per bone: its canonical bone */
    uint32_t max_nodes;
    uint8_t *inf_num;
    uint32_t *inf_bone; /* vtx_num * max_nodes, ascending */
    float *inf_w;       /* fractions, summing to 1 */
    uint32_t *order, *vpart, *vlocal;
    part_info *part;
    uint32_t part_num;
    uint32_t *tri_owner, *tri_local;
    uint32_t *owned, *owned_first; /* part p's triangles: owned[owned_first[p] ..], in order */
    int has_color, has_st;
    uint32_t envelope;
} skin;

static int oom(niffi_import *im)
{
    return niffi_import_fail(im, NIFF_E_OUT_OF_MEMORY, "out of memory", "%s", "import");
}

static void skin_free(skin *k)
{
    if (k->smooth)
        for (uint32_t i = 0; i < k->mesh_num; i++) niffi_free(ALLOC, k->smooth[i]);
    niffi_free(ALLOC, k->smooth);
    niffi_free(ALLOC, k->mesh);
    niffi_free(ALLOC, k->vbase);
    niffi_free(ALLOC, k->tbase);
    niffi_free(ALLOC, k->vmesh);
    niffi_free(ALLOC, k->bone);
    niffi_free(ALLOC, k->bone_canon);
    niffi_free(ALLOC, k->cbase);
    niffi_free(ALLOC, k->inf_num);
    niffi_free(ALLOC, k->inf_bone);
    niffi_free(ALLOC, k->inf_w);
    niffi_free(ALLOC, k->order);
    niffi_free(ALLOC, k->vpart);
    niffi_free(ALLOC, k->vlocal);
    niffi_free(ALLOC, k->part);
    niffi_free(ALLOC, k->tri_owner);
    niffi_free(ALLOC, k->tri_local);
    niffi_free(ALLOC, k->owned);
    niffi_free(ALLOC, k->owned_first);
}

static const niff_import_mesh *mesh_of(const skin *k, uint32_t listed)
{
    return &k->im->scene->mesh[k->mesh[listed]];
}

/* ---- gathering ------------------------------------------------------------ */

static int list_meshes(skin *k)
{
    const niff_import_scene *s = k->im->scene;
    uint64_t v = 0, t = 0, b = 0;
    for (uint32_t m = 0; m < s->mesh_num; m++)
        if (s->mesh[m].node == k->node && s->mesh[m].bone_num && s->mesh[m].triangle_num)
            k->mesh_num++;
    if (k->mesh_num == 0) return 1;
    k->mesh = niffi_malloc(ALLOC, k->mesh_num * sizeof *k->mesh);
    k->vbase = niffi_malloc(ALLOC, k->mesh_num * sizeof *k->vbase);
    k->tbase = niffi_malloc(ALLOC, k->mesh_num * sizeof *k->tbase);
    k->cbase = niffi_malloc(ALLOC, k->mesh_num * sizeof *k->cbase);
    k->smooth = niffi_calloc(ALLOC, k->mesh_num, sizeof *k->smooth);
    if (!k->mesh || !k->vbase || !k->tbase || !k->cbase || !k->smooth) return oom(k->im);
    uint32_t i = 0;
    for (uint32_t m = 0; m < s->mesh_num; m++) {
        const niff_import_mesh *mesh = &s->mesh[m];
        if (mesh->node != k->node || !mesh->bone_num || !mesh->triangle_num) continue;
        k->mesh[i] = m;
        k->vbase[i] = (uint32_t)v;
        k->tbase[i] = (uint32_t)t;
        k->cbase[i] = (uint32_t)b;
        v += mesh->vertex_num;
        t += mesh->triangle_num;
        b += mesh->bone_num;
        if (mesh->color) k->has_color = 1;
        if (mesh->st) k->has_st = 1;
        if (!mesh->normal && !(k->smooth[i] = niffi_import_smooth_normals(mesh, ALLOC)))
            return oom(k->im);
        i++;
    }
    char nb[48];
    if (v > NIFF_DEFAULT_MAX_COUNT || t > NIFF_DEFAULT_MAX_COUNT)
        return niffi_import_fail(k->im, NIFF_E_IMPORT_GEOMETRY,
                                 "the node's skins have more than 2^24 vertices or triangles",
                                 "node[%u](%s)", k->node,
                                 niffi_import_label(s->node[k->node].name, nb));
    k->vtx_num = (uint32_t)v;
    k->tri_num = (uint32_t)t;
    k->vmesh = niffi_malloc(ALLOC, (size_t)k->vtx_num * sizeof *k->vmesh);
    k->bone = niffi_malloc(ALLOC, (size_t)b * sizeof *k->bone);
    k->bone_canon = niffi_malloc(ALLOC, (size_t)b * sizeof *k->bone_canon);
    if (!k->vmesh || !k->bone || !k->bone_canon) return oom(k->im);
    for (i = 0; i < k->mesh_num; i++)
        for (uint32_t x = 0; x < mesh_of(k, i)->vertex_num; x++) k->vmesh[k->vbase[i] + x] = i;
    return 1;
}

/* Bones that move the same node with the same offset are one influence. */
static void canon_bones(skin *k)
{
    niffi_import *im = k->im;
    for (uint32_t i = 0; i < k->mesh_num; i++) {
        const niff_import_mesh *mesh = mesh_of(k, i);
        for (uint32_t b = 0; b < mesh->bone_num; b++) {
            uint32_t node = im->bone_node[im->bone_base[k->mesh[i]] + b], c;
            double off[16];
            niffi_m4_from_float(off, mesh->bone[b].offset);
            for (c = 0; c < k->bone_num; c++)
                if (k->bone[c].node == node && niffi_m4_diff(k->bone[c].off, off) < 1e-9) break;
            if (c == k->bone_num) {
                k->bone[c].node = node;
                memcpy(k->bone[c].off, off, sizeof off);
                k->bone_num++;
            }
            k->bone_canon[k->cbase[i] + b] = c;
        }
    }
}

typedef struct influence {
    uint32_t bone;
    float w;
} influence;

static int by_weight(const void *a, const void *b)
{
    const influence *x = a, *y = b;
    if (x->w != y->w) return x->w > y->w ? -1 : 1;
    return x->bone < y->bone ? -1 : x->bone > y->bone;
}

static int by_bone(const void *a, const void *b)
{
    const influence *x = a, *y = b;
    return x->bone < y->bone ? -1 : x->bone > y->bone;
}

/* One mesh's weights, per vertex: merged by bone, pruned, renormalised. */
static int mesh_influences(skin *k, uint32_t i, uint32_t *count, uint32_t *start, influence *all)
{
    niffi_import *im = k->im;
    niff_import_report *r = im->report;
    const niff_import_mesh *mesh = mesh_of(k, i);
    uint32_t vn = mesh->vertex_num;
    memset(count, 0, (size_t)vn * sizeof *count);
    for (uint32_t b = 0; b < mesh->bone_num; b++)
        for (uint32_t w = 0; w < mesh->bone[b].weight_num; w++)
            if (mesh->bone[b].weight[w] > 0.0f) count[mesh->bone[b].vertex[w]]++;
    uint32_t total = 0;
    for (uint32_t v = 0; v < vn; v++) start[v] = total, total += count[v];
    memset(count, 0, (size_t)vn * sizeof *count);
    for (uint32_t b = 0; b < mesh->bone_num; b++) {
        for (uint32_t w = 0; w < mesh->bone[b].weight_num; w++) {
            float x = mesh->bone[b].weight[w];
            uint32_t v = mesh->bone[b].vertex[w];
            if (!(x > 0.0f)) continue;
            influence in = {k->bone_canon[k->cbase[i] + b], x};
            all[start[v] + count[v]++] = in;
        }
    }
    float min =
        (im->opts.flags & NIFF_IMPORT_KEEP_ALL_WEIGHTS) ? 0.0f : im->opts.min_weight / 100.0f;
    for (uint32_t v = 0; v < vn; v++) {
        influence *in = &all[start[v]];
        uint32_t n = count[v], m = 0;
        qsort(in, n, sizeof *in, by_bone);
        for (uint32_t j = 0; j < n; j++) { /* two bones on one node: one influence */
            if (m > 0 && in[m - 1].bone == in[j].bone)
                in[m - 1].w += in[j].w;
            else
                in[m++] = in[j];
        }
        r->weight_num += m;
        qsort(in, m, sizeof *in, by_weight);
        uint32_t keep = 0;
        double sum = 0.0;
        while (keep < m && keep < k->max_nodes && in[keep].w >= min) sum += in[keep++].w;
        r->pruned_weight_num += m - keep;
        if (keep == 0 || !(sum > 0.0)) {
            char mb[48];
            return niffi_import_fail(im, NIFF_E_IMPORT_WEIGHTS,
                                     m == 0 ? "skinned vertex has no weight (all are zero)"
                                            : "skinned vertex has no weight of at least min_weight",
                                     "mesh[%u](%s).vertex[%u]", k->mesh[i],
                                     niffi_import_label(mesh->name, mb), v);
        }
        if (fabs(sum - 1.0) > 1e-6) r->renormalised_vtx_num++;
        qsort(in, keep, sizeof *in, by_bone);
        uint32_t g = k->vbase[i] + v;
        k->inf_num[g] = (uint8_t)keep;
        for (uint32_t j = 0; j < keep; j++) {
            k->inf_bone[(size_t)g * k->max_nodes + j] = in[j].bone;
            k->inf_w[(size_t)g * k->max_nodes + j] = (float)(in[j].w / sum);
        }
    }
    return 1;
}

static int influences(skin *k)
{
    size_t slots = (size_t)k->vtx_num * k->max_nodes;
    k->inf_num = niffi_malloc(ALLOC, k->vtx_num);
    k->inf_bone = niffi_malloc(ALLOC, slots * sizeof *k->inf_bone);
    k->inf_w = niffi_malloc(ALLOC, slots * sizeof *k->inf_w);
    if (!k->inf_num || !k->inf_bone || !k->inf_w) return oom(k->im);
    for (uint32_t i = 0; i < k->mesh_num; i++) {
        const niff_import_mesh *mesh = mesh_of(k, i);
        uint64_t entries = 0;
        for (uint32_t b = 0; b < mesh->bone_num; b++) entries += mesh->bone[b].weight_num;
        uint32_t *count = niffi_malloc(ALLOC, (size_t)mesh->vertex_num * sizeof *count);
        uint32_t *start = niffi_malloc(ALLOC, (size_t)mesh->vertex_num * sizeof *start);
        influence *all = niffi_malloc(ALLOC, (size_t)(entries ? entries : 1) * sizeof *all);
        int ok = count && start && all ? mesh_influences(k, i, count, start, all) : oom(k->im);
        niffi_free(ALLOC, count);
        niffi_free(ALLOC, start);
        niffi_free(ALLOC, all);
        if (!ok) return 0;
    }
    return 1;
}

/* ---- parts ------------------------------------------------------------------- */

/* Sets compare by size, then bone by bone. */
static int set_cmp(const skin *k, uint32_t a, uint32_t b)
{
    if (k->inf_num[a] != k->inf_num[b]) return k->inf_num[a] < k->inf_num[b] ? -1 : 1;
    const uint32_t *x = &k->inf_bone[(size_t)a * k->max_nodes],
                   *y = &k->inf_bone[(size_t)b * k->max_nodes];
    for (uint32_t j = 0; j < k->inf_num[a]; j++)
        if (x[j] != y[j]) return x[j] < y[j] ? -1 : 1;
    return 0;
}

/* Stable merge sort of the vertex ids by set (qsort has no context). */
static void sort_by_set(const skin *k, uint32_t *v, uint32_t *tmp, uint32_t n)
{
    if (n < 2) return;
    uint32_t h = n / 2;
    sort_by_set(k, v, tmp, h);
    sort_by_set(k, v + h, tmp, n - h);
    uint32_t i = 0, j = h, o = 0;
    while (i < h && j < n) tmp[o++] = set_cmp(k, v[j], v[i]) < 0 ? v[j++] : v[i++];
    while (i < h) tmp[o++] = v[i++];
    while (j < n) tmp[o++] = v[j++];
    memcpy(v, tmp, (size_t)n * sizeof *v);
}

static void try_morph(skin *k, part_info *p)
{
    niffi_import *im = k->im;
    char why[160];
    uint32_t a = k->bone[p->bone[0]].node, b = k->bone[p->bone[1]].node;
    if (!niffi_import_morph_hinge(im, a, b, &p->hinge, why)) {
        niffi_import_note(
            im, "blend of %s and %s stays a WeightedPart: %s",
            im->f->name_list.name[im->f->obj_list.obj[im->node[a].obj].obj_name_index].name,
            im->f->name_list.name[im->f->obj_list.obj[im->node[b].obj].obj_name_index].name, why);
        return;
    }
    p->kind = NIFF_TAG_MORPH_PART;
    p->node0_slot = p->hinge.node0 == a ? 0 : 1;
}

static int make_parts(skin *k)
{
    uint32_t n = k->vtx_num, *tmp = niffi_malloc(ALLOC, (size_t)n * sizeof *tmp);
    k->order = niffi_malloc(ALLOC, (size_t)n * sizeof *k->order);
    k->vpart = niffi_malloc(ALLOC, (size_t)n * sizeof *k->vpart);
    k->vlocal = niffi_malloc(ALLOC, (size_t)n * sizeof *k->vlocal);
    if (!tmp || !k->order || !k->vpart || !k->vlocal) {
        niffi_free(ALLOC, tmp);
        return oom(k->im);
    }
    for (uint32_t v = 0; v < n; v++) k->order[v] = v;
    sort_by_set(k, k->order, tmp, n);
    niffi_free(ALLOC, tmp);
    uint32_t sets = 0;
    for (uint32_t i = 0; i < n; i++)
        if (i == 0 || set_cmp(k, k->order[i - 1], k->order[i]) != 0) sets++;
    k->part = niffi_malloc(ALLOC, (size_t)sets * sizeof *k->part);
    if (!k->part) return oom(k->im);
    uint32_t kinds[3] = {0, 0, 0};
    for (uint32_t i = 0; i < n; i++) {
        uint32_t v = k->order[i];
        if (i == 0 || set_cmp(k, k->order[i - 1], v) != 0) {
            part_info *p = &k->part[k->part_num++];
            memset(p, 0, sizeof *p);
            p->first = i;
            p->n = k->inf_num[v];
            memcpy(p->bone, &k->inf_bone[(size_t)v * k->max_nodes], p->n * sizeof *p->bone);
            p->kind = p->n == 1 ? NIFF_TAG_FULL_WEIGHTED_PART : NIFF_TAG_WEIGHTED_PART;
            if (p->n == 2 && k->im->opts.morph_table_num) try_morph(k, p);
            int kind = p->kind == NIFF_TAG_FULL_WEIGHTED_PART ? 0
                       : p->kind == NIFF_TAG_WEIGHTED_PART    ? 1
                                                              : 2;
            p->index = kinds[kind]++;
        }
        part_info *p = &k->part[k->part_num - 1];
        k->vpart[v] = k->part_num - 1;
        k->vlocal[v] = p->vtx_num++;
    }
    return 1;
}

/* The owner of a triangle (spec §4.5: it decides only whose TriNvGroup the
 * triangle's normal is in): the part of all three corners; else the
 * Weighted or Morph part most corners are in (the first corner's on a tie);
 * else the FullWeightedPart most corners are in. */
static uint32_t owner_of(const skin *k, const uint32_t c[3])
{
    uint32_t p[3] = {k->vpart[c[0]], k->vpart[c[1]], k->vpart[c[2]]};
    if (p[0] == p[1] && p[1] == p[2]) return p[0];
    uint32_t best = NIFF_NONE, best_n = 0;
    for (int pass = 0; pass < 2 && best == NIFF_NONE; pass++) {
        for (int i = 0; i < 3; i++) {
            int blended = k->part[p[i]].kind != NIFF_TAG_FULL_WEIGHTED_PART;
            if (pass == 0 && !blended) continue;
            uint32_t n = (p[0] == p[i]) + (p[1] == p[i]) + (p[2] == p[i]);
            if (n > best_n) best = p[i], best_n = n;
        }
    }
    return best;
}

static int owners(skin *k)
{
    k->tri_owner = niffi_malloc(ALLOC, (size_t)k->tri_num * sizeof *k->tri_owner);
    k->tri_local = niffi_malloc(ALLOC, (size_t)k->tri_num * sizeof *k->tri_local);
    if (!k->tri_owner || !k->tri_local) return oom(k->im);
    for (uint32_t i = 0; i < k->mesh_num; i++) {
        const niff_import_mesh *mesh = mesh_of(k, i);
        for (uint32_t t = 0; t < mesh->triangle_num; t++) {
            uint32_t c[3], g = k->tbase[i] + t;
            for (int j = 0; j < 3; j++) c[j] = k->vbase[i] + mesh->triangle[(size_t)t * 3 + j];
            k->tri_owner[g] = owner_of(k, c);
            k->tri_local[g] = k->part[k->tri_owner[g]].tri_num++;
        }
    }
    k->owned = niffi_malloc(ALLOC, ((size_t)k->tri_num + 1) * sizeof *k->owned);
    k->owned_first = niffi_malloc(ALLOC, ((size_t)k->part_num + 1) * sizeof *k->owned_first);
    if (!k->owned || !k->owned_first) return oom(k->im);
    k->owned_first[0] = 0;
    for (uint32_t p = 0; p < k->part_num; p++)
        k->owned_first[p + 1] = k->owned_first[p] + k->part[p].tri_num;
    for (uint32_t t = 0; t < k->tri_num; t++)
        k->owned[k->owned_first[k->tri_owner[t]] + k->tri_local[t]] = t;
    return 1;
}

/* ---- per-part data ------------------------------------------------------------ */

/* The bind-space (mesh space) position and normal of merged vertex g. */
static void vertex_of(const skin *k, uint32_t g, double p[3], double n[3])
{
    uint32_t i = k->vmesh[g], v = g - k->vbase[i];
    const niff_import_mesh *mesh = mesh_of(k, i);
    for (int c = 0; c < 3; c++) p[c] = mesh->position[(size_t)v * 3 + c];
    niffi_import_vertex_normal(mesh, k->smooth[i], v, n);
}

static niff_color color_of(const skin *k, uint32_t g)
{
    uint32_t i = k->vmesh[g], v = g - k->vbase[i];
    const float *c = mesh_of(k, i)->color;
    if (!c) return (niff_color){1, 1, 1, 1};
    return (niff_color){c[(size_t)v * 4], c[(size_t)v * 4 + 1], c[(size_t)v * 4 + 2],
                        c[(size_t)v * 4 + 3]};
}

static niff_st st_of(const skin *k, uint32_t g)
{
    uint32_t i = k->vmesh[g], v = g - k->vbase[i];
    const float *s = mesh_of(k, i)->st;
    if (!s) return (niff_st){0, 0};
    return (niff_st){s[(size_t)v * 2], s[(size_t)v * 2 + 1]};
}

/* Merged triangle g's mesh-space face normal. */
static void face_of(const skin *k, uint32_t g, double n[3])
{
    uint32_t i = 0;
    while (i + 1 < k->mesh_num && k->tbase[i + 1] <= g) i++;
    niffi_import_face_normal(mesh_of(k, i), g - k->tbase[i], n);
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
        const uint32_t *c = &mesh_of(k, i)->triangle[(size_t)(t - k->tbase[i]) * 3];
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
static int build_parts(skin *k)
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
                return oom(k->im);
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

static niff_envelope_vtx corner(const skin *k, uint32_t g)
{
    const part_info *p = &k->part[k->vpart[g]];
    niff_envelope_vtx v;
    v.kind_of_envelope_part = p->kind;
    v.envelope_part_index = p->index;
    v.vtx_index = v.vtx_nv_index = k->vlocal[g];
    v.st_index = k->has_st ? k->vlocal[g] : NIFF_NONE;
    v.vtx_color_index = k->has_color ? k->vlocal[g] : NIFF_NONE;
    v.weight_index = p->kind == NIFF_TAG_WEIGHTED_PART ? k->vlocal[g] : NIFF_NONE;
    return v;
}

static int build_tris(skin *k)
{
    niffi_import *im = k->im;
    niff_file *f = im->f;
    uint32_t obj = im->node[k->node].obj;
    uint32_t name = f->obj_list.obj[obj].obj_name_index;
    const niff_import_mesh *first = mesh_of(k, 0);
    for (uint32_t i = 0; i < k->mesh_num; i++) {
        const niff_import_mesh *mesh = mesh_of(k, i);
        for (uint32_t t = 0; t < mesh->triangle_num; t++) {
            uint32_t g = k->tbase[i] + t;
            const part_info *owner = &k->part[k->tri_owner[g]];
            niff_envelope_tri tri;
            memset(&tri, 0, sizeof tri);
            tri.kind_of_envelope_for_tri = owner->kind;
            tri.envelope_part_index_for_tri = owner->index;
            tri.tri_nv_index = k->tri_local[g];
            tri.tri_color_index = NIFF_NONE;
            for (int c = 0; c < 3; c++)
                tri.envelope_vtx[c] = corner(k, k->vbase[i] + mesh->triangle[(size_t)t * 3 + c]);
            if (niff_add_envelope_tri(f, k->envelope, &tri, im->err) == NIFF_NONE) return 0;
        }
    }
    uint32_t shape = niff_add_shape(
        f, name, obj, NIFF_TAG_ENVELOPE, k->envelope,
        first->material == NIFF_NONE ? NIFF_NONE : im->mat_of[first->material], im->err);
    if (shape == NIFF_NONE) return 0;
    for (uint32_t i = 0; i < k->mesh_num; i++) {
        const niff_import_mesh *mesh = mesh_of(k, i);
        uint32_t *tri_index = niffi_malloc(ALLOC, (size_t)mesh->triangle_num * sizeof *tri_index);
        if (!tri_index) return oom(im);
        for (uint32_t t = 0; t < mesh->triangle_num; t++) tri_index[t] = k->tbase[i] + t;
        uint32_t pn = niffi_import_name(im, mesh->name, "mesh", k->mesh[i]);
        uint32_t mat =
            mesh->material == NIFF_NONE ? NIFF_USE_SHAPE_MAT : im->mat_of[mesh->material];
        uint32_t part = pn == NIFF_NONE ? NIFF_NONE
                                        : niff_add_part(f, pn, shape, mat, tri_index,
                                                        mesh->triangle_num, im->err);
        niffi_free(ALLOC, tri_index);
        if (part == NIFF_NONE) return 0;
    }
    im->report->envelope_tri_num += k->tri_num;
    return 1;
}

static int skin_node(niffi_import *im, uint32_t node)
{
    skin k;
    memset(&k, 0, sizeof k);
    k.im = im;
    k.node = node;
    k.max_nodes = im->opts.max_nodes;
    int ok = list_meshes(&k);
    if (ok && k.mesh_num) {
        canon_bones(&k);
        ok = influences(&k) && make_parts(&k) && owners(&k);
        if (ok) {
            niff_file *f = im->f;
            uint32_t name = f->obj_list.obj[im->node[node].obj].obj_name_index;
            k.envelope = niff_add_envelope(f, name, im->err);
            ok = k.envelope != NIFF_NONE && build_parts(&k) && build_tris(&k);
        }
    }
    skin_free(&k);
    return ok;
}

int niffi_import_skins(niffi_import *im)
{
    for (uint32_t node = 0; node < im->scene->node_num; node++)
        if (!skin_node(im, node)) return 0;
    return 1;
}
