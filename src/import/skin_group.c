/* Skins, grouping (skin.h): which part each skinned vertex and triangle
 * goes to. The node's skinned meshes are merged, bones with one node and
 * offset become one canonical bone, each vertex's weights are pruned
 * (below min_weight, beyond max_nodes) and renormalised, vertices with the
 * same set of bones form one part (a MorphPart where two nodes qualify and
 * opts.morph_table_num asks for them), and each triangle gets the part that
 * owns it (docs/decisions.md, "Triangle owners"). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "import/skin.h"
#include "util/alloc.h"

/* ---- gathering ------------------------------------------------------------ */

int niffi_skin_list_meshes(skin *k)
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
    if (!k->mesh || !k->vbase || !k->tbase || !k->cbase || !k->smooth) return niffi_skin_oom(k->im);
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
            return niffi_skin_oom(k->im);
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
    if (!k->vmesh || !k->bone || !k->bone_canon) return niffi_skin_oom(k->im);
    for (i = 0; i < k->mesh_num; i++)
        for (uint32_t x = 0; x < niffi_skin_mesh(k, i)->vertex_num; x++)
            k->vmesh[k->vbase[i] + x] = i;
    return 1;
}

/* Bones that move the same node with the same offset are one influence. */
void niffi_skin_canon_bones(skin *k)
{
    niffi_import *im = k->im;
    for (uint32_t i = 0; i < k->mesh_num; i++) {
        const niff_import_mesh *mesh = niffi_skin_mesh(k, i);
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
    const niff_import_mesh *mesh = niffi_skin_mesh(k, i);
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

int niffi_skin_influences(skin *k)
{
    size_t slots = (size_t)k->vtx_num * k->max_nodes;
    k->inf_num = niffi_malloc(ALLOC, k->vtx_num);
    k->inf_bone = niffi_malloc(ALLOC, slots * sizeof *k->inf_bone);
    k->inf_w = niffi_malloc(ALLOC, slots * sizeof *k->inf_w);
    if (!k->inf_num || !k->inf_bone || !k->inf_w) return niffi_skin_oom(k->im);
    for (uint32_t i = 0; i < k->mesh_num; i++) {
        const niff_import_mesh *mesh = niffi_skin_mesh(k, i);
        uint64_t entries = 0;
        for (uint32_t b = 0; b < mesh->bone_num; b++) entries += mesh->bone[b].weight_num;
        uint32_t *count = niffi_malloc(ALLOC, (size_t)mesh->vertex_num * sizeof *count);
        uint32_t *start = niffi_malloc(ALLOC, (size_t)mesh->vertex_num * sizeof *start);
        influence *all = niffi_malloc(ALLOC, (size_t)(entries ? entries : 1) * sizeof *all);
        int ok = count && start && all ? mesh_influences(k, i, count, start, all)
                                       : niffi_skin_oom(k->im);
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

int niffi_skin_make_parts(skin *k)
{
    uint32_t n = k->vtx_num, *tmp = niffi_malloc(ALLOC, (size_t)n * sizeof *tmp);
    k->order = niffi_malloc(ALLOC, (size_t)n * sizeof *k->order);
    k->vpart = niffi_malloc(ALLOC, (size_t)n * sizeof *k->vpart);
    k->vlocal = niffi_malloc(ALLOC, (size_t)n * sizeof *k->vlocal);
    if (!tmp || !k->order || !k->vpart || !k->vlocal) {
        niffi_free(ALLOC, tmp);
        return niffi_skin_oom(k->im);
    }
    for (uint32_t v = 0; v < n; v++) k->order[v] = v;
    sort_by_set(k, k->order, tmp, n);
    niffi_free(ALLOC, tmp);
    uint32_t sets = 0;
    for (uint32_t i = 0; i < n; i++)
        if (i == 0 || set_cmp(k, k->order[i - 1], k->order[i]) != 0) sets++;
    k->part = niffi_malloc(ALLOC, (size_t)sets * sizeof *k->part);
    if (!k->part) return niffi_skin_oom(k->im);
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

int niffi_skin_owners(skin *k)
{
    k->tri_owner = niffi_malloc(ALLOC, (size_t)k->tri_num * sizeof *k->tri_owner);
    k->tri_local = niffi_malloc(ALLOC, (size_t)k->tri_num * sizeof *k->tri_local);
    if (!k->tri_owner || !k->tri_local) return niffi_skin_oom(k->im);
    for (uint32_t i = 0; i < k->mesh_num; i++) {
        const niff_import_mesh *mesh = niffi_skin_mesh(k, i);
        for (uint32_t t = 0; t < mesh->triangle_num; t++) {
            uint32_t c[3], g = k->tbase[i] + t;
            for (int j = 0; j < 3; j++) c[j] = k->vbase[i] + mesh->triangle[(size_t)t * 3 + j];
            k->tri_owner[g] = owner_of(k, c);
            k->tri_local[g] = k->part[k->tri_owner[g]].tri_num++;
        }
    }
    k->owned = niffi_malloc(ALLOC, ((size_t)k->tri_num + 1) * sizeof *k->owned);
    k->owned_first = niffi_malloc(ALLOC, ((size_t)k->part_num + 1) * sizeof *k->owned_first);
    if (!k->owned || !k->owned_first) return niffi_skin_oom(k->im);
    k->owned_first[0] = 0;
    for (uint32_t p = 0; p < k->part_num; p++)
        k->owned_first[p + 1] = k->owned_first[p] + k->part[p].tri_num;
    for (uint32_t t = 0; t < k->tri_num; t++)
        k->owned[k->owned_first[k->tri_owner[t]] + k->tri_local[t]] = t;
    return 1;
}
