/* The builder: Shapes, Parts, Mats and textures, TriGroups and Tris. */
#include <stdio.h>
#include <string.h>

#include "build/build_internal.h"
#include "util/arena.h"

/* ---- shapes, parts, materials --------------------------------------------------------- */

uint32_t niff_add_mat(niff_file *f, uint32_t name_index, const niff_color *prim, niff_error *err)
{
    static const niff_color white = {1, 1, 1, 1};
    if (!niffi_build_model_ok(f, 0, err)) return NIFF_NONE;
    niff_mat_list *l = &f->mat_list;
    if (!niffi_build_name_ok(f, name_index))
        return niffi_build_fail_arg(err, "no such name", "MatList.mat[%u].mat_name_index",
                                    l->mat_num);
    if (!prim) prim = &white;
    APPEND_(f, l->mat, l->mat_num, "MatList.mat", err);
    niff_mat *m = &l->mat[l->mat_num];
    m->this_mat_index = l->mat_num;
    m->mat_name_index = name_index;
    m->mat_type = m->mat_type_for_fog = NIFF_MAT_TYPE_NIFF;
    m->mat_shade_type = NIFF_MAT_SHADE_LIGHT_GLOBAL | NIFF_MAT_SHADE_SMOOTH;
    /* lit, so the colour is the primitive colour (docs/decisions.md); both
     * cycles and the fog words say the same, as real files do */
    m->mat_color_type0 = m->mat_color_type1 = NIFF_MAT_CC_NIFF_PRIM;
    m->mat_color_type0_for_fog = m->mat_color_type1_for_fog = NIFF_MAT_CC_NIFF_PRIM;
    m->mat_alpha_type0 = m->mat_alpha_type1 = NIFF_MAT_CC_NIFF_PRIM_ALPHA;
    m->mat_alpha_type0_for_fog = m->mat_alpha_type1_for_fog = NIFF_MAT_CC_NIFF_PRIM_ALPHA;
    m->prim_red = m->prim_red_for_fog = m->ambient_red = m->diffuse_red = prim->red_component;
    m->prim_green = m->prim_green_for_fog = m->ambient_green = m->diffuse_green =
        prim->green_component;
    m->prim_blue = m->prim_blue_for_fog = m->ambient_blue = m->diffuse_blue = prim->blue_component;
    m->prim_alpha = m->prim_alpha_for_fog = m->ambient_alpha = m->diffuse_alpha =
        prim->alpha_component;
    m->local_light_index = NIFF_NONE;
    m->external_local_light_file_name_index = m->external_local_light_name_index = NIFF_NONE;
    return l->mat_num++;
}

/* Elements of the geometry list `kind` names, or -1 for a kind a Shape of
 * this version cannot have. */
static int64_t geometry_num(const niff_file *f, uint32_t kind)
{
    if (!(niffi_kind_bit(kind) & NIFFI_K_GEOMETRY)) return -1;
    if (kind != NIFF_TAG_TRI_GROUP && !niffi_is_niff2(f)) return -1; /* NIFF 1.0: TriGroups */
    return niffi_target_count(f, niffi_kind_ref(kind));
}

uint32_t niff_add_shape(niff_file *f, uint32_t name_index, uint32_t obj,
                        uint32_t kind_of_node_for_geometry, uint32_t shape_tri_link,
                        uint32_t shape_mat_link, niff_error *err)
{
    if (!niffi_build_model_ok(f, 0, err)) return NIFF_NONE;
    niff_shape_list *l = &f->shape_list;
    uint32_t index = l->shape_num;
    int64_t geometry = geometry_num(f, kind_of_node_for_geometry);
    if (!niffi_build_name_ok(f, name_index))
        return niffi_build_fail_arg(err, "no such name", "ShapeList.shape[%u].shape_name_index",
                                    index);
    if (!ref_or_none_ok(f, NIFF_E_REF_OBJ, obj))
        return niffi_build_fail_arg(err, "no such Obj", "ObjList.obj[%u].obj_shape_link", obj);
    if (geometry < 0)
        return niffi_build_fail_arg(err, "not a geometry kind of this NIFF version",
                                    "ShapeList.shape[%u].kind_of_node_for_geometry", index);
    if (shape_tri_link >= geometry)
        return niffi_build_fail_arg(err, "no such geometry", "ShapeList.shape[%u].shape_tri_link",
                                    index);
    if (!ref_or_none_ok(f, NIFF_E_REF_MAT, shape_mat_link))
        return niffi_build_fail_arg(err, "no such Mat", "ShapeList.shape[%u].shape_mat_link",
                                    index);
    APPEND_(f, l->shape, l->shape_num, "ShapeList.shape", err);
    niff_shape *s = &l->shape[index];
    s->this_shape_index = index;
    s->shape_name_index = name_index;
    s->shape_type = NIFF_SHAPE_TYPE_ZB | NIFF_SHAPE_TYPE_CULL_BACK;
    s->shape_tri_link = shape_tri_link;
    s->shape_mat_link = shape_mat_link;
    s->kind_of_node_for_geometry = kind_of_node_for_geometry;
    s->external_mat_file_name_index = s->external_mat_name_index = NIFF_NONE;
    if (obj != NIFF_NONE) {
        f->obj_list.obj[obj].obj_shape_link = index;
        f->obj_list.obj[obj].obj_type = NIFF_OBJ_TYPE_3D;
    }
    return l->shape_num++;
}

/* Triangles of a Shape's geometry. */
static uint32_t shape_tri_num(const niff_file *f, const niff_shape *s)
{
    switch (s->kind_of_node_for_geometry) {
    case NIFF_TAG_ENVELOPE: return f->envelope_list.envelope[s->shape_tri_link].envelope_tri_num;
    case NIFF_TAG_CLUSTER_SHAPE:
        return f->cluster_list.cluster_shape[s->shape_tri_link].cluster_tri_num;
    default: return f->tri_list.tri_group[s->shape_tri_link].tri_num;
    }
}

uint32_t niff_add_part(niff_file *f, uint32_t name_index, uint32_t shape, uint32_t mat_index,
                       const uint32_t *tri_index, uint32_t part_tri_num, niff_error *err)
{
    if (!niffi_build_model_ok(f, 0, err)) return NIFF_NONE;
    niff_part_list *l = &f->part_list;
    uint32_t index = l->part_num;
    if (!niffi_build_name_ok(f, name_index))
        return niffi_build_fail_arg(err, "no such name", "PartList.part[%u].part_name_index",
                                    index);
    if (!ref_ok(f, NIFF_E_REF_SHAPE, shape))
        return niffi_build_fail_arg(err, "no such Shape", "ShapeList.shape[%u]", shape);
    if (mat_index != NIFF_USE_SHAPE_MAT && !ref_ok(f, NIFF_E_REF_MAT, mat_index))
        return niffi_build_fail_arg(err, "no such Mat", "PartList.part[%u].mat_index", index);
    niff_shape *s = &f->shape_list.shape[shape];
    for (uint32_t i = 0; tri_index && i < part_tri_num; i++)
        if (!in_range(tri_index[i], shape_tri_num(f, s)))
            return niffi_build_fail_arg(err, "no such triangle in the Shape's geometry",
                                        "PartList.part[%u].tri_index", index);
    uint32_t *copy = niffi_build_copy_array(f, tri_index, part_tri_num, sizeof *tri_index,
                                            "PartList.part.tri_index", err);
    if (part_tri_num && !copy) return NIFF_NONE;
    APPEND_(f, l->part, l->part_num, "PartList.part", err);
    if (niffi_build_push_u32(f, &s->shape_part_link, &s->shape_part_num, index,
                             "ShapeList.shape.shape_part_link", err) == NIFF_NONE)
        return NIFF_NONE;
    niff_part *p = &l->part[index];
    p->this_part_index = index;
    p->part_name_index = name_index;
    p->mat_index = mat_index;
    p->tri_group_index = s->shape_tri_link;
    p->part_tri_num = part_tri_num;
    p->tri_index = copy;
    return l->part_num++;
}

/* ---- textures ------------------------------------------------------------------------------ */

uint32_t niff_add_tex_img(niff_file *f, const uint8_t *rgba, uint32_t width, uint32_t height,
                          niff_error *err)
{
    if (!niffi_build_model_ok(f, 0, err)) return NIFF_NONE;
    niff_tex_img_list *l = &f->tex_img_list;
    size_t bytes;
    if (width == 0 || height == 0 || !niffi_mul_size(width, height, &bytes) ||
        !niffi_mul_size(bytes, 4, &bytes) || bytes > 0xffffffffu - 64)
        return niffi_build_fail_arg(err, "an image needs 1 to 2^30 pixels",
                                    "TexImgList.tex_img[%u]", l->tex_img_num);
    if (!rgba)
        return niffi_build_fail_arg(err, "no pixels", "TexImgList.tex_img[%u]", l->tex_img_num);
    uint8_t *copy = niffi_alloc(f, bytes);
    if (!copy) return niffi_build_fail_alloc(f, err, "TexImgList.tex_img.tex_img_data");
    memcpy(copy, rgba, bytes);
    APPEND_(f, l->tex_img, l->tex_img_num, "TexImgList.tex_img", err);
    niff_tex_img *t = &l->tex_img[l->tex_img_num];
    t->this_tex_img_index = l->tex_img_num;
    t->tex_img_data.data = copy;
    t->tex_img_data.size = (uint32_t)bytes;
    return l->tex_img_num++;
}

/* One-element array holding `value` for the static TexDataArea. */
static uint32_t *one_u32(niff_file *f, uint32_t value)
{
    uint32_t *p = niffi_alloc(f, sizeof *p);
    if (p) *p = value;
    return p;
}

uint32_t niff_add_tex(niff_file *f, uint32_t name_index, uint32_t tex_img, uint32_t width,
                      uint32_t height, uint32_t tex_type, uint32_t tex_wrap_s, uint32_t tex_wrap_t,
                      niff_error *err)
{
    if (!niffi_build_model_ok(f, 0, err)) return NIFF_NONE;
    niff_tex_list *l = &f->tex_list;
    uint32_t index = l->tex_num;
    if (!niffi_build_name_ok(f, name_index))
        return niffi_build_fail_arg(err, "no such name", "TexList.tex[%u].tex_name_index", index);
    if (!ref_ok(f, NIFF_E_REF_TEX_IMG, tex_img))
        return niffi_build_fail_arg(err, "no such TexImg",
                                    "TexList.tex[%u].tex_data_area.tex_img_index", index);
    size_t bytes;
    if (!niffi_mul_size(width, height, &bytes) || !niffi_mul_size(bytes, 4, &bytes) ||
        bytes != f->tex_img_list.tex_img[tex_img].tex_img_data.size)
        return niffi_build_fail_arg(err, "width * height * 4 is not the TexImg's size",
                                    "TexList.tex[%u].tex_data_area.tex_img_width", index);
    niff_tex_data_area a;
    memset(&a, 0, sizeof a);
    a.tex_img_width = width;
    a.tex_img_height = height;
    a.tex_tile_scale_num = a.tex_tile_offset_num = a.tex_tile_img_num = 1;
    if (!(a.tex_tile_scale_key = one_u32(f, 0)) || !(a.tex_tile_width = one_u32(f, width)) ||
        !(a.tex_tile_height = one_u32(f, height)) || !(a.tex_tile_offset_key = one_u32(f, 0)) ||
        !(a.tex_tile_offset_x = one_u32(f, 0)) || !(a.tex_tile_offset_y = one_u32(f, 0)) ||
        !(a.tex_tile_img_key = one_u32(f, 0)) || !(a.tex_tile_img_index = one_u32(f, tex_img)))
        return niffi_build_fail_alloc(f, err, "TexList.tex.tex_data_area");
    APPEND_(f, l->tex, l->tex_num, "TexList.tex", err);
    niff_tex *t = &l->tex[index];
    t->this_tex_index = index;
    t->tex_name_index = name_index;
    t->tex_type = tex_type;
    t->tex_wrap_s = tex_wrap_s;
    t->tex_wrap_t = tex_wrap_t;
    t->tex_data_area = a;
    t->tex_filter = NIFF2_TEX_FILTER_BILERP;
    t->use_perspective_correction = 1;
    return l->tex_num++;
}

/* A MAT_TYPE_NIFF cycle's combiner words also multiply in the first texture
 * (a word of NIFF_NONE, an unused cycle, stays so). */
static void use_tex0(uint32_t *color, uint32_t *alpha)
{
    if (*color != NIFF_NONE) *color |= NIFF_MAT_CC_NIFF_TEX0;
    if (*alpha != NIFF_NONE) *alpha |= NIFF_MAT_CC_NIFF_TEX0_ALPHA;
}

uint32_t niff_add_mat_tex(niff_file *f, uint32_t mat, uint32_t tex, niff_error *err)
{
    if (!niffi_build_model_ok(f, 0, err)) return NIFF_NONE;
    if (!ref_ok(f, NIFF_E_REF_MAT, mat))
        return niffi_build_fail_arg(err, "no such Mat", "MatList.mat[%u]", mat);
    if (!ref_ok(f, NIFF_E_REF_TEX, tex))
        return niffi_build_fail_arg(err, "no such Tex", "MatList.mat[%u].tex_index", mat);
    niff_mat *m = &f->mat_list.mat[mat];
    if (m->tex_num >= NIFF_MAT_TEX_MAX)
        return niffi_build_fail_arg(err, "a Mat has at most 2 textures", "MatList.mat[%u].tex_num",
                                    mat);
    uint32_t slot =
        niffi_build_push_u32(f, &m->tex_index, &m->tex_num, tex, "MatList.mat.tex_index", err);
    if (slot == 0) {
        if (m->mat_type == NIFF_MAT_TYPE_NIFF) {
            uint32_t *color[2] = {&m->mat_color_type0, &m->mat_color_type1};
            uint32_t *alpha[2] = {&m->mat_alpha_type0, &m->mat_alpha_type1};
            for (int i = 0; i < 2; i++) use_tex0(color[i], alpha[i]);
        }
        if (m->mat_type_for_fog == NIFF_MAT_TYPE_NIFF) {
            uint32_t *color[2] = {&m->mat_color_type0_for_fog, &m->mat_color_type1_for_fog};
            uint32_t *alpha[2] = {&m->mat_alpha_type0_for_fog, &m->mat_alpha_type1_for_fog};
            for (int i = 0; i < 2; i++) use_tex0(color[i], alpha[i]);
        }
    }
    return slot;
}

/* ---- TriList ---------------------------------------------------------------------------- */

/* A static reference area: one group index. */
static int set_ref_area(niff_file *f, niff_tri_ref_area *area, uint32_t group_index,
                        niff_error *err)
{
    area->group_index = niffi_alloc(f, sizeof *area->group_index);
    if (!area->group_index) {
        niffi_build_fail_alloc(f, err, "TriList.tri_group");
        return 0;
    }
    area->group_index[0] = group_index;
    return 1;
}

uint32_t niff_add_tri_group(niff_file *f, uint32_t name_index, const niff_groups *groups,
                            niff_error *err)
{
    if (!niffi_build_model_ok(f, 0, err)) return NIFF_NONE;
    niff_tri_list *l = &f->tri_list;
    uint32_t index = l->tri_group_num;
    if (!niffi_build_name_ok(f, name_index))
        return niffi_build_fail_arg(err, "no such name",
                                    "TriList.tri_group[%u].tri_group_name_index", index);
    const char *bad = niffi_build_bad_group(f, groups);
    if (bad) {
        niffi_build_fail(err, NIFF_E_INVALID_ARGUMENT, "no such group", "TriList.tri_group[%u].%s",
                         index, bad);
        return NIFF_NONE;
    }
    APPEND_(f, l->tri_group, l->tri_group_num, "TriList.tri_group", err);
    niff_tri_group *g = &l->tri_group[index];
    if (!set_ref_area(f, &g->vtx, groups->vtx_group_index, err) ||
        !set_ref_area(f, &g->tri_color, groups->tri_color_group_index, err) ||
        !set_ref_area(f, &g->vtx_color, groups->vtx_color_group_index, err) ||
        !set_ref_area(f, &g->tri_nv, groups->tri_nv_group_index, err) ||
        !set_ref_area(f, &g->vtx_nv, groups->vtx_nv_group_index, err) ||
        !set_ref_area(f, &g->st, groups->st_group_index, err))
        return NIFF_NONE;
    g->this_tri_group_index = index;
    g->tri_group_name_index = name_index;
    return l->tri_group_num++;
}

/* One reference area in the KEY form: the frames and their groups. */
static int set_key_area(niff_file *f, niff_tri_ref_area *area, const uint32_t *frame,
                        const uint32_t *group_index, uint32_t key_num, niff_error *err)
{
    uint32_t *k = niffi_alloc(f, (size_t)key_num * sizeof *k);
    uint32_t *g = niffi_alloc(f, (size_t)key_num * sizeof *g);
    if (!k || !g) {
        niffi_build_fail_alloc(f, err, "TriList.tri_group");
        return 0;
    }
    memcpy(k, frame, (size_t)key_num * sizeof *k);
    memcpy(g, group_index, (size_t)key_num * sizeof *g);
    area->anim_key_num = key_num;
    area->anim_key = k;
    area->group_index = g;
    return 1;
}

int niff_set_tri_group_vtx_keys(niff_file *f, uint32_t tri_group, const uint32_t *frame,
                                uint32_t key_num, const uint32_t *vtx_group_index,
                                const uint32_t *vtx_nv_group_index, niff_error *err)
{
    if (!niffi_build_model_ok(f, 0, err)) return -1;
    if (!ref_ok(f, NIFF_E_REF_TRI_GROUP, tri_group)) {
        niffi_build_fail_arg(err, "no such TriGroup", "TriList.tri_group[%u]", tri_group);
        return -1;
    }
    niff_tri_group *g = &f->tri_list.tri_group[tri_group];
    if (g->tri_anim_type != 0) {
        niffi_build_fail_arg(err, "the TriGroup is animated already",
                             "TriList.tri_group[%u].tri_anim_type", tri_group);
        return -1;
    }
    if (key_num == 0 || !frame || !vtx_group_index) {
        niffi_build_fail_arg(err, "no keys", "TriList.tri_group[%u].vtx_anim_key_num", tri_group);
        return -1;
    }
    uint32_t vtx_num = niffi_build_vtx_num_of(f, g->vtx.group_index[0]);
    uint32_t nv_group = g->vtx_nv.group_index[0];
    uint32_t nv_num = nv_group == NIFF_NONE ? 0 : f->vector_list.vtx_nv_group[nv_group].vtx_nv_num;
    for (uint32_t k = 0; k < key_num; k++) {
        if (k > 0 && !(frame[k] > frame[k - 1])) {
            niffi_build_fail(err, NIFF_E_INVALID_ARGUMENT, "key frames must ascend",
                             "TriList.tri_group[%u].vtx_anim_key[%u]", tri_group, k);
            return -1;
        }
        uint32_t v = vtx_group_index[k];
        if (!ref_ok(f, NIFF_E_REF_VTX_GROUP, v) || f->vtx_list.vtx_group[v].vtx_num != vtx_num) {
            niffi_build_fail(err, NIFF_E_INVALID_ARGUMENT,
                             "not a VtxGroup of the TriGroup's vertex count",
                             "TriList.tri_group[%u].vtx_group_index[%u]", tri_group, k);
            return -1;
        }
        if (!vtx_nv_group_index) continue;
        uint32_t n = vtx_nv_group_index[k];
        if (!ref_ok(f, NIFF_E_REF_VTX_NV_GROUP, n) ||
            f->vector_list.vtx_nv_group[n].vtx_nv_num != nv_num) {
            niffi_build_fail(err, NIFF_E_INVALID_ARGUMENT,
                             "not a VtxNvGroup of the TriGroup's normal count",
                             "TriList.tri_group[%u].vtx_nv_group_index[%u]", tri_group, k);
            return -1;
        }
    }
    if (!set_key_area(f, &g->vtx, frame, vtx_group_index, key_num, err)) return -1;
    g->tri_anim_type = NIFF_TRI_ANIM_VTX_KEY;
    if (vtx_nv_group_index) {
        if (!set_key_area(f, &g->vtx_nv, frame, vtx_nv_group_index, key_num, err)) return -1;
        g->tri_anim_type |= NIFF_TRI_ANIM_VTX_NV_KEY;
    }
    g->tri_anim_frame_num = frame[key_num - 1];
    return 0;
}

uint32_t niff_add_tri(niff_file *f, uint32_t tri_group, const niff_tri *tri, niff_error *err)
{
    if (!niffi_build_model_ok(f, 0, err)) return NIFF_NONE;
    if (!ref_ok(f, NIFF_E_REF_TRI_GROUP, tri_group))
        return niffi_build_fail_arg(err, "no such TriGroup", "TriList.tri_group[%u]", tri_group);
    niff_tri_group *g = &f->tri_list.tri_group[tri_group];
    uint32_t vtx_num = niffi_build_vtx_num_of(f, g->vtx.group_index[0]);
    if (!tri || tri->vtx_index0 >= vtx_num || tri->vtx_index1 >= vtx_num ||
        tri->vtx_index2 >= vtx_num)
        return niffi_build_fail_arg(err, "vertex index outside the TriGroup's VtxGroup",
                                    "TriList.tri_group[%u].tri.vtx_index", tri_group);
    APPEND_(f, g->tri, g->tri_num, "TriList.tri_group.tri", err);
    niff_tri *t = &g->tri[g->tri_num];
    *t = *tri;
    t->offset = 0;
    t->this_tri_index = g->tri_num;
    t->tri_size = 0;
    t->nintendo_extension_block_size = t->user_extension_block_size = 0;
    memset(&t->nintendo_extension_block, 0, sizeof t->nintendo_extension_block);
    memset(&t->user_extension_block, 0, sizeof t->user_extension_block);
    return g->tri_num++;
}
