/* Structure rules: which lists are present and in what order (warnings:
 * readers find lists by tag, R2/R3), and this_*_index = position for every
 * element (an error: Nintendo's checknb2 checks it).
 *
 * Tags, element and list sizes, size arrays, extension block sizes,
 * file_size, the version word, duplicated lists and bytes left over are
 * enforced by the reader (01xx codes): the checker always works on bytes that
 * were read, so a file that breaks one of those is reported with the
 * reader's code. The size fields the reader does not need (FileHeader
 * *_list_num_byte, every *_header_size) are compared in check_sizes.c. */
#include <stdio.h>

#include "check/check_internal.h"

/* ---- lists ------------------------------------------------------------------ */

static uint32_t list_offset(const niff_file *f, niff_list_id id)
{
    /* `offset` is the first member of every list struct and of niff_scene */
    return *(const uint32_t *)((const uint8_t *)f + niffi_lists[id].model_member);
}

static void check_lists(niffi_check *c)
{
    const niff_file *f = c->f;
    int present[NIFF_LIST_COUNT] = {0};
    for (uint32_t k = 0; k < f->list_order_num; k++)
        if ((unsigned)f->list_order[k] < NIFF_LIST_COUNT) present[f->list_order[k]] = 1;

    /* out of place: a list that comes after one the spec puts behind it */
    int max_id = -1;
    for (uint32_t k = 0; k < f->list_order_num; k++) {
        int id = (int)f->list_order[k];
        if ((unsigned)id >= NIFF_LIST_COUNT) continue;
        if (id < max_id)
            niffi_check_add(c, NIFF_E_LIST_ORDER, 1, list_offset(f, (niff_list_id)id),
                            niffi_lists[id].name, "comes after %s; spec section 2.1 puts it before",
                            niffi_lists[max_id].name);
        else
            max_id = id;
    }

    int want = c->niff2 ? NIFF_LIST_COUNT : NIFF_LIST_FIRST_NIFF2;
    for (int id = 0; id < want; id++) {
        if (present[id]) continue;
        /* where it would be: before the next present list of the spec order */
        uint32_t at = f->file_header.file_size;
        for (int n = id + 1; n < NIFF_LIST_COUNT; n++)
            if (present[n]) {
                at = list_offset(f, (niff_list_id)n);
                break;
            }
        if (c->niff2 && (id == NIFF_LIST_CLUSTER || id == NIFF_LIST_EXTERNAL_NAME))
            niffi_check_add(c, NIFF_E_LIST_ABSENT, 1, at, niffi_lists[id].name,
                            "absent; NIFF 2.0 files have all 28 lists, but real creator-3 files "
                            "lack this one (R3)");
        else
            niffi_check_add(c, NIFF_E_LIST_MISSING, 1, at, niffi_lists[id].name,
                            "missing; NIFF %s files have all %d lists", c->niff2 ? "2.0" : "1.0",
                            want);
    }
}

/* ---- this_*_index ---------------------------------------------------------- */

static void this_index(niffi_check *c, const niffi_at *at, size_t member, const char *name,
                       uint32_t value, uint32_t pos)
{
    char b[16];
    if (value != pos)
        niffi_check_field(c, NIFF_E_THIS_INDEX, at, member, name, NIFF_NONE,
                          "%s, but the element is at position %u", niffi_check_value(value, b),
                          pos);
}

/* One element array of a list: ARR elements of struct ST, schema type T. */
#define THIS_LIST(lst, arr, num, ST, T, field, lname)                      \
    for (uint32_t i_ = 0; i_ < f->lst.num; i_++) {                         \
        niffi_at at_;                                                      \
        niffi_at_set(&at_, &T, &f->lst.arr[i_], NULL, lname "." #arr, i_); \
        this_index(c, &at_, NIFFI_F(ST, field), f->lst.arr[i_].field, i_); \
    }

/* Sub-elements of one element (path prefix `parent`). */
#define THIS_SUB(parent_at, e, arr, num, ST, T, field)                    \
    for (uint32_t j_ = 0; j_ < (e)->num; j_++) {                          \
        niffi_at sat_;                                                    \
        niffi_at_set(&sat_, &T, &(e)->arr[j_], (parent_at), #arr, j_);    \
        this_index(c, &sat_, NIFFI_F(ST, field), (e)->arr[j_].field, j_); \
    }

static void check_this_niff1(niffi_check *c)
{
    const niff_file *f = c->f;
    THIS_LIST(env_list, env, env_num, niff_env, niffi_t_env, this_env_index, "EnvList");
    THIS_LIST(cam_list, cam, cam_num, niff_cam, niffi_t_cam, this_cam_index, "CamList");
    for (uint32_t i = 0; i < f->light_list.light_num; i++) {
        const niff_light *l = &f->light_list.light[i];
        niffi_at at;
        niffi_at_set(&at, &niffi_t_light, l, NULL, "LightList.light", i);
        this_index(c, &at, NIFFI_F(niff_light, this_light_index), l->this_light_index, i);
        /* both DirLight forms have this_dir_light_index as their 2nd word */
        THIS_SUB(&at, l, dir_light, dir_light_num, niff_dir_light, niffi_t_dir_light,
                 this_dir_light_index);
    }
    THIS_LIST(obj_list, obj, obj_num, niff_obj, niffi_t_obj, this_obj_index, "ObjList");
    THIS_LIST(shape_list, shape, shape_num, niff_shape, niffi_t_shape, this_shape_index,
              "ShapeList");
    THIS_LIST(vtx_list, vtx_group, vtx_group_num, niff_vtx_group, niffi_t_vtx_group,
              this_vtx_group_index, "VtxList");
    for (uint32_t i = 0; i < f->tri_list.tri_group_num; i++) {
        const niff_tri_group *g = &f->tri_list.tri_group[i];
        niffi_at at;
        niffi_at_set(&at, &niffi_t_tri_group, g, NULL, "TriList.tri_group", i);
        this_index(c, &at, NIFFI_F(niff_tri_group, this_tri_group_index), g->this_tri_group_index,
                   i);
        THIS_SUB(&at, g, tri, tri_num, niff_tri, niffi_t_tri, this_tri_index);
    }
    THIS_LIST(color_list, tri_color_group, tri_color_group_num, niff_tri_color_group,
              niffi_t_tri_color_group, this_tri_color_group_index, "ColorList");
    THIS_LIST(color_list, vtx_color_group, vtx_color_group_num, niff_vtx_color_group,
              niffi_t_vtx_color_group, this_vtx_color_group_index, "ColorList");
    THIS_LIST(vector_list, tri_nv_group, tri_nv_group_num, niff_tri_nv_group, niffi_t_tri_nv_group,
              this_tri_nv_group_index, "VectorList");
    THIS_LIST(vector_list, vtx_nv_group, vtx_nv_group_num, niff_vtx_nv_group, niffi_t_vtx_nv_group,
              this_vtx_nv_group_index, "VectorList");
    THIS_LIST(st_list, st_group, st_group_num, niff_st_group, niffi_t_st_group, this_st_group_index,
              "StList");
    THIS_LIST(part_list, part, part_num, niff_part, niffi_t_part, this_part_index, "PartList");
    THIS_LIST(mat_list, mat, mat_num, niff_mat, niffi_t_mat, this_mat_index, "MatList");
    THIS_LIST(tex_list, tex, tex_num, niff_tex, niffi_t_tex, this_tex_index, "TexList");
    THIS_LIST(tex_img_list, tex_img, tex_img_num, niff_tex_img, niffi_t_tex_img, this_tex_img_index,
              "TexImgList");
    for (uint32_t i = 0; i < f->anim_list.anim_group_num; i++) {
        const niff_anim_group *g = &f->anim_list.anim_group[i];
        niffi_at at;
        niffi_at_set(&at, &niffi_t_anim_group, g, NULL, "AnimList.anim_group", i);
        this_index(c, &at, NIFFI_F(niff_anim_group, this_anim_group_index),
                   g->this_anim_group_index, i);
        /* every Anim form has this_anim_index as its 2nd word */
        THIS_SUB(&at, g, anim, anim_num, niff_anim, niffi_t_anim_static, this_anim_index);
    }
    THIS_LIST(switch_list, switch_, switch_num, niff_switch, niffi_t_switch, this_switch_index,
              "SwitchList");
    THIS_LIST(name_list, name, name_num, niff_name, niffi_t_name, this_name_index, "NameList");
}

static void check_this_niff2(niffi_check *c)
{
    const niff_file *f = c->f;
    THIS_LIST(ci_img_list, ci_img, ci_img_num, niff_ci_img, niffi_t_ci_img, this_ci_img_index,
              "CiImgList");
    THIS_LIST(color_palette_list, color_palette, color_palette_num, niff_color_palette,
              niffi_t_color_palette, this_color_palette_index, "ColorPaletteList");
    for (uint32_t i = 0; i < f->envelope_list.envelope_num; i++) {
        const niff_envelope *e = &f->envelope_list.envelope[i];
        niffi_at at;
        niffi_at_set(&at, &niffi_t_envelope, e, NULL, "EnvelopeList.envelope", i);
        this_index(c, &at, NIFFI_F(niff_envelope, this_envelope_index), e->this_envelope_index, i);
        THIS_SUB(&at, e, full_weighted_part, full_weighted_part_num, niff_full_weighted_part,
                 niffi_t_full_weighted_part, this_full_weighted_part_index);
        THIS_SUB(&at, e, weighted_part, weighted_part_num, niff_weighted_part,
                 niffi_t_weighted_part, this_weighted_part_index);
        THIS_SUB(&at, e, morph_part, morph_part_num, niff_morph_part, niffi_t_morph_part,
                 this_morph_part_index);
        THIS_SUB(&at, e, envelope_tri, envelope_tri_num, niff_envelope_tri, niffi_t_envelope_tri,
                 this_envelope_tri_index);
    }
    for (uint32_t i = 0; i < f->cluster_list.cluster_shape_num; i++) {
        const niff_cluster_shape *s = &f->cluster_list.cluster_shape[i];
        niffi_at at;
        niffi_at_set(&at, &niffi_t_cluster_shape, s, NULL, "ClusterList.cluster_shape", i);
        this_index(c, &at, NIFFI_F(niff_cluster_shape, this_cluster_shape_index),
                   s->this_cluster_shape_index, i);
        THIS_SUB(&at, s, cluster, cluster_num, niff_cluster, niffi_t_cluster, this_cluster_index);
        THIS_SUB(&at, s, cluster_tri, cluster_tri_num, niff_cluster_tri, niffi_t_cluster_tri,
                 this_cluster_tri_index);
    }
    THIS_LIST(weight_list, weight_group, weight_group_num, niff_weight_group, niffi_t_weight_group,
              this_weight_group_index, "WeightList");
    THIS_LIST(chain_root_list, chain_root, chain_root_num, niff_chain_root, niffi_t_chain_root,
              this_chain_root_index, "ChainRootList");
    THIS_LIST(joint_list, joint, joint_num, niff_joint, niffi_t_joint, this_joint_index,
              "JointList");
    THIS_LIST(effector_list, effector, effector_num, niff_effector, niffi_t_effector,
              this_effector_index, "EffectorList");
    THIS_LIST(external_name_list, external_name, external_name_num, niff_external_name,
              niffi_t_external_name, this_external_name_index, "ExternalNameList");
}

void niffi_check_structure(niffi_check *c)
{
    check_lists(c);
    check_this_niff1(c);
    if (c->niff2) check_this_niff2(c);
}
