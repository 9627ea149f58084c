/* Skins (docs/import.md, "Skins"): the skinned meshes of one node become
 * one Envelope. Each vertex's weights are pruned (below min_weight, beyond
 * max_nodes) and renormalised to 100 %; vertices moved by the same set of
 * bones form one part: a set of one a FullWeightedPart (the vertex in that
 * node's space), a larger set a WeightedPart (per node the vertex in that
 * node's space, its normal and its weight in percent), or, for two nodes
 * that qualify and with opts.morph_table_num, a MorphPart. Triangles become
 * EnvelopeTris in the meshes' order; a Shape on the node's Obj draws them,
 * one Part per mesh.
 *
 * This file drives one skin's steps (skin.h) and writes its EnvelopeTris
 * and Shape; skin_group.c decides the parts, skin_parts.c writes them. */
#include <string.h>

#include "import/skin.h"
#include "util/alloc.h"

int niffi_skin_oom(niffi_import *im)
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

const niff_import_mesh *niffi_skin_mesh(const skin *k, uint32_t listed)
{
    return &k->im->scene->mesh[k->mesh[listed]];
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
    const niff_import_mesh *first = niffi_skin_mesh(k, 0);
    for (uint32_t i = 0; i < k->mesh_num; i++) {
        const niff_import_mesh *mesh = niffi_skin_mesh(k, i);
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
        const niff_import_mesh *mesh = niffi_skin_mesh(k, i);
        uint32_t *tri_index = niffi_malloc(ALLOC, (size_t)mesh->triangle_num * sizeof *tri_index);
        if (!tri_index) return niffi_skin_oom(im);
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
    int ok = niffi_skin_list_meshes(&k);
    if (ok && k.mesh_num) {
        niffi_skin_canon_bones(&k);
        ok = niffi_skin_influences(&k) && niffi_skin_make_parts(&k) && niffi_skin_owners(&k);
        if (ok) {
            niff_file *f = im->f;
            uint32_t name = f->obj_list.obj[im->node[node].obj].obj_name_index;
            k.envelope = niff_add_envelope(f, name, im->err);
            ok = k.envelope != NIFF_NONE && niffi_skin_build_parts(&k) && build_tris(&k);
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
