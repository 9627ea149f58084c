/* Which per-corner data the Mats that can draw a geometry read: vertex
 * colours, triangle colours, texture coordinates. The index rules ask it
 * (docs/decisions.md, "Files written by blend2niff"): a colour or ST index
 * outside its group is an error only where some Mat reads that data; where
 * none does, it is a warning (W0453 / W0456). */
#include "check/check_internal.h"
#include "util/alloc.h"

uint32_t niffi_shape_kind(const niffi_check *c, const niff_shape *s)
{
    /* NIFF 1.0 has no NEB: the geometry is a TriGroup (§3.6) */
    return c->niff2 ? s->kind_of_node_for_geometry : NIFF_TAG_TRI_GROUP;
}

/* What Mat `mi` reads. MAT_TYPE_NIFF: the VTX / TRI / TEX bits (colour or
 * alpha) of both cycles and, in NIFF 2.0, of the fog words (0xffffffff: no
 * input); a Mat that names a Tex (tex_num > 0) is textured whatever its
 * combiner says, as the Tex it names must have its image (E0442). An N64
 * combiner is not decoded, and an index that names no Mat is its own error:
 * both may read anything. */
static unsigned mat_reads(const niffi_check *c, uint32_t mi)
{
    if (mi == NIFF_NONE) return 0;
    if (mi >= c->f->mat_list.mat_num) return NIFFI_READS_ANY;
    const niff_mat *m = &c->f->mat_list.mat[mi];
    uint32_t w[8] = {m->mat_color_type0,         m->mat_color_type1,
                     m->mat_alpha_type0,         m->mat_alpha_type1,
                     m->mat_color_type0_for_fog, m->mat_color_type1_for_fog,
                     m->mat_alpha_type0_for_fog, m->mat_alpha_type1_for_fog};
    int n = 4;
    if (m->mat_type != NIFF_MAT_TYPE_NIFF) return NIFFI_READS_ANY;
    if (c->niff2) {
        if (m->mat_type_for_fog != NIFF_MAT_TYPE_NIFF) return NIFFI_READS_ANY;
        n = 8;
    }
    unsigned r = m->tex_num > 0 ? NIFFI_READS_ST : 0;
    for (int k = 0; k < n; k++) {
        /* an input in either half of any word counts */
        unsigned in = niffi_cc_niff_inputs(w[k], 0) | niffi_cc_niff_inputs(w[k], 1);
        if (in & NIFFI_CC_VTX) r |= NIFFI_READS_VTX_COLOR;
        if (in & NIFFI_CC_TRI) r |= NIFFI_READS_TRI_COLOR;
        if (in & (NIFFI_CC_TEX0 | NIFFI_CC_TEX1)) r |= NIFFI_READS_ST;
    }
    return r;
}

/* What triangles read that find no Mat on their way up (Part, Shape, Obj:
 * the lowest Mat given wins, §2-2): the converter's default material, which
 * takes the vertex or triangle colours (the spec's colour nodes; niff export
 * does the same) and no texture. */
#define READS_NO_MAT (NIFFI_READS_VTX_COLOR | NIFFI_READS_TRI_COLOR)

unsigned char *niffi_geometry_reads(niffi_check *c, uint32_t kind, uint32_t n)
{
    const niff_file *f = c->f;
    uint32_t shape_num = f->shape_list.shape_num;
    if (!n) return NULL;
    unsigned char *r = niffi_calloc(c->alloc, n, 1);
    /* per Shape: some of its triangles have no Mat below the Obj */
    unsigned char *open = niffi_calloc(c->alloc, shape_num ? shape_num : 1, 1);
    if (!r || !open) {
        niffi_free(c->alloc, r);
        niffi_free(c->alloc, open);
        c->oom = 1;
        return NULL;
    }
    for (uint32_t i = 0; i < shape_num; i++) {
        const niff_shape *s = &f->shape_list.shape[i];
        if (niffi_shape_kind(c, s) != kind || s->shape_tri_link >= n) continue;
        unsigned u = mat_reads(c, s->shape_mat_link);
        open[i] = s->shape_mat_link == NIFF_NONE && s->shape_part_num == 0;
        for (uint32_t k = 0; k < s->shape_part_num; k++) {
            uint32_t p = s->shape_part_link[k];
            if (p >= f->part_list.part_num) continue;
            uint32_t mi =
                niffi_mat_of(f->part_list.part[p].mat_index, s->shape_mat_link, NIFF_NONE);
            u |= mat_reads(c, mi);
            if (mi == NIFF_NONE) open[i] = 1;
        }
        r[s->shape_tri_link] |= (unsigned char)u;
    }
    for (uint32_t i = 0; i < f->obj_list.obj_num; i++) {
        const niff_obj *o = &f->obj_list.obj[i];
        if (o->obj_shape_link >= shape_num) continue;
        const niff_shape *s = &f->shape_list.shape[o->obj_shape_link];
        if (niffi_shape_kind(c, s) != kind || s->shape_tri_link >= n) continue;
        unsigned u = mat_reads(c, o->obj_mat_link);
        if (open[o->obj_shape_link] && o->obj_mat_link == NIFF_NONE) u |= READS_NO_MAT;
        r[s->shape_tri_link] |= (unsigned char)u;
    }
    niffi_free(c->alloc, open);
    return r;
}

niff_code niffi_index_code(unsigned reads, unsigned data, niff_code error)
{
    if (reads & data) return error;
    return data == NIFFI_READS_ST ? NIFF_E_ST_INDEX_UNUSED : NIFF_E_COLOR_INDEX_UNUSED;
}
