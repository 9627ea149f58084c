/* Links between lists (§3, §4): every *_index / *_link that names an
 * element of another list is in range, 0xffffffff only where the spec (or
 * docs/decisions.md, "Where 0xffffffff is accepted") allows it, kinds among
 * their allowed tags, external references complete and consistent. Covers
 * the SceneHeader, Env, Cam, Light, Obj, Shape, Mat, Tex, AnimGroup, IK
 * nodes, names, and the nodes and groups of envelope parts. Geometry
 * indices are in check_geometry.c, the Obj hierarchy in check_hierarchy.c,
 * the indices inside envelope parts in check_envelope.c. */
#include <stdio.h>
#include <string.h>

#include "check/check_internal.h"
#include "format/layout.h"
#include "util/alloc.h"

#define USE_SHAPE_MAT         0x80000000u /* Part mat_index: use the Shape's Mat (§3.10) */
#define MAT_SHADE_LIGHT_MASK  0x3u /* mat_shade_type: LIGHT_OFF 0, LIGHT_LOCAL 1, LIGHT_GLOBAL 2 */
#define MAT_SHADE_LIGHT_LOCAL 0x1u

/* ---- helpers for the lists below -------------------------------------------- */

/* Every *_name_index passes none_ok = 1: real files of creators 3 and 5 write
 * 0xffffffff for an unnamed element (R25), and nothing downstream needs a name. */

#define REF(at, ST, m, v, code, none_ok) \
    niffi_check_ref(c, at, NIFFI_F(ST, m), NIFF_NONE, v, code, none_ok)
#define REF_ARR(at, ST, e, m, num, code, none_ok) \
    for (uint32_t k_ = 0; k_ < (e)->num; k_++)    \
    niffi_check_ref(c, at, NIFFI_F(ST, m), k_, (e)->m[k_], code, none_ok)
#define EXT_ARR(at, ST, e, fm, nm, num)                       \
    for (uint32_t k_ = 0; k_ < (e)->num; k_++) {              \
        niffi_ext x_ = NIFFI_EXT_AT(ST, e, fm, nm, k_);       \
        niffi_check_ext(c, at, &x_, 1, "listed as external"); \
    }

/* A link that may name a Switch instead: 0x80000000 | N (spec §3.15). */
static void ref_or_switch(niffi_check *c, const niffi_at *at, size_t member, const char *name,
                          uint32_t index, uint32_t v, niff_code code, int none_ok)
{
    if (v != NIFF_NONE && (v & 0x80000000u)) {
        uint32_t s = v & 0x7fffffffu, n = c->f->switch_list.switch_num;
        if (s >= n)
            niffi_check_field(c, NIFF_E_REF_SWITCH, at, member, name, index,
                              "0x%08x names Switch %u, out of range (SwitchList has %u Switches)",
                              v, s, n);
        return;
    }
    niffi_check_ref(c, at, member, name, index, v, code, none_ok);
}

/* ---- per list ---------------------------------------------------------------- */

static void scene(niffi_check *c)
{
    const niff_scene *s = &c->f->scene_list;
    niffi_at at;
    niffi_at_set(&at, &niffi_t_scene, s, NULL, "SceneList", NIFFI_PATH_NO_INDEX);
    REF(&at, niff_scene, scene_name_index, s->scene_name_index, NIFF_E_REF_NAME, 1);
    for (uint32_t k = 0; k < s->scene_obj_link_num; k++)
        ref_or_switch(c, &at, NIFFI_F(niff_scene, scene_obj_link_index), k,
                      s->scene_obj_link_index[k], NIFF_E_REF_OBJ, 0);
    REF_ARR(&at, niff_scene, s, scene_env_link_index, scene_env_link_num, NIFF_E_REF_ENV, 0);
    REF_ARR(&at, niff_scene, s, scene_cam_link_index, scene_cam_link_num, NIFF_E_REF_CAM, 0);
    REF_ARR(&at, niff_scene, s, scene_light_link_index, scene_light_link_num, NIFF_E_REF_LIGHT, 0);
    if (!c->niff2) return;
    REF_ARR(&at, niff_scene, s, scene_chain_root_link_index, scene_chain_root_link_num,
            NIFF_E_REF_CHAIN_ROOT, 0);
    EXT_ARR(&at, niff_scene, s, external_obj_file_name_index, external_obj_name_index,
            external_obj_num);
    EXT_ARR(&at, niff_scene, s, external_env_file_name_index, external_env_name_index,
            external_env_num);
    EXT_ARR(&at, niff_scene, s, external_cam_file_name_index, external_cam_name_index,
            external_cam_num);
    EXT_ARR(&at, niff_scene, s, external_light_file_name_index, external_light_name_index,
            external_light_num);
}

static void env_cam_light(niffi_check *c)
{
    const niff_file *f = c->f;
    niffi_at at;
    for (uint32_t i = 0; i < f->env_list.env_num; i++) {
        const niff_env *e = &f->env_list.env[i];
        niffi_at_set(&at, &niffi_t_env, e, NULL, "EnvList.env", i);
        REF(&at, niff_env, env_name_index, e->env_name_index, NIFF_E_REF_NAME, 1);
    }
    for (uint32_t i = 0; i < f->cam_list.cam_num; i++) {
        const niff_cam *m = &f->cam_list.cam[i];
        niffi_at_set(&at, &niffi_t_cam, m, NULL, "CamList.cam", i);
        REF(&at, niff_cam, cam_name_index, m->cam_name_index, NIFF_E_REF_NAME, 1);
        /* each of the three Objs is internal, external (§3.3) or absent: files
         * written by NIFFAPI leave all three 0xffffffff with no external name (R27) */
        struct {
            uint32_t obj;
            size_t member;
            const char *name;
            niffi_ext ext;
        } o[3] = {
            {m->cam_lookat_obj, NIFFI_F(niff_cam, cam_lookat_obj),
             NIFFI_EXT(niff_cam, m, external_lookat_obj_file_name_index,
                       external_lookat_obj_name_index)},
            {m->cam_eye_obj, NIFFI_F(niff_cam, cam_eye_obj),
             NIFFI_EXT(niff_cam, m, external_eye_obj_file_name_index, external_eye_obj_name_index)},
            {m->cam_up_obj, NIFFI_F(niff_cam, cam_up_obj),
             NIFFI_EXT(niff_cam, m, external_up_obj_file_name_index, external_up_obj_name_index)},
        };
        for (int k = 0; k < 3; k++) {
            char why[48];
            snprintf(why, sizeof why, "%s is given", o[k].name);
            niffi_check_ref(c, &at, o[k].member, o[k].name, NIFF_NONE, o[k].obj, NIFF_E_REF_OBJ, 1);
            if (c->niff2) niffi_check_ext(c, &at, &o[k].ext, o[k].obj != NIFF_NONE ? 0 : -1, why);
        }
    }
    for (uint32_t i = 0; i < f->light_list.light_num; i++) {
        const niff_light *l = &f->light_list.light[i];
        niffi_at_set(&at, &niffi_t_light, l, NULL, "LightList.light", i);
        REF(&at, niff_light, light_name_index, l->light_name_index, NIFF_E_REF_NAME, 1);
    }
}

static void objs(niffi_check *c)
{
    const niff_file *f = c->f;
    for (uint32_t i = 0; i < f->obj_list.obj_num; i++) {
        const niff_obj *o = &f->obj_list.obj[i];
        niffi_at at;
        niffi_at_set(&at, &niffi_t_obj, o, NULL, "ObjList.obj", i);
        REF(&at, niff_obj, obj_name_index, o->obj_name_index, NIFF_E_REF_NAME, 1);
        REF(&at, niff_obj, obj_parent_link, o->obj_parent_link, NIFF_E_REF_OBJ, 1);
        REF(&at, niff_obj, obj_shape_link, o->obj_shape_link, NIFF_E_REF_SHAPE, 1);
        REF(&at, niff_obj, obj_mat_link, o->obj_mat_link, NIFF_E_REF_MAT, 1);
        REF(&at, niff_obj, obj_anim_link, o->obj_anim_link, NIFF_E_REF_ANIM_GROUP, 1);
        REF(&at, niff_obj, obj_coll_link, o->obj_coll_link, NIFF_E_REF_COLL_GROUP, 1);
        REF_ARR(&at, niff_obj, o, obj_lod_link, obj_lod_num, NIFF_E_REF_OBJ, 0);
        for (uint32_t k = 0; k < o->obj_child_num; k++)
            ref_or_switch(c, &at, NIFFI_F(niff_obj, obj_child_link), k, o->obj_child_link[k],
                          NIFF_E_REF_OBJ, 0);
        if (!c->niff2) continue;
        REF_ARR(&at, niff_obj, o, obj_chain_root_link, obj_chain_root_link_num,
                NIFF_E_REF_CHAIN_ROOT, 0);
        EXT_ARR(&at, niff_obj, o, external_obj_lod_file_name_index, external_obj_lod_name_index,
                external_obj_lod_num);
        EXT_ARR(&at, niff_obj, o, external_obj_file_name_index, external_obj_name_index,
                external_obj_num);
    }
}

/* Mat local_light_index is a reference when the Mat is lit by its local light
 * and the file has a Light to name. Otherwise nothing reads it, and an index
 * out of range is W0454: a Mat lit globally or not at all (real files write 0
 * there), or a file with no Light (blend2niff writes 0 and LIGHT_LOCAL for a
 * scene without lights). */
static void local_light(niffi_check *c, const niffi_at *at, const niff_mat *m)
{
    uint32_t v = m->local_light_index, n = c->f->light_list.light_num;
    char b[16];
    if (v == NIFF_NONE || v < n ||
        ((m->mat_shade_type & MAT_SHADE_LIGHT_MASK) == MAT_SHADE_LIGHT_LOCAL && n > 0)) {
        REF(at, niff_mat, local_light_index, v, NIFF_E_REF_LIGHT, 1);
        return;
    }
    if (n == 0)
        niffi_check_field(c, NIFF_E_LOCAL_LIGHT_UNUSED, at, NIFFI_F(niff_mat, local_light_index),
                          NIFF_NONE, "%s, but the file has no Light: nothing to light the Mat with",
                          niffi_check_value(v, b));
    else
        niffi_check_field(c, NIFF_E_LOCAL_LIGHT_UNUSED, at, NIFFI_F(niff_mat, local_light_index),
                          NIFF_NONE,
                          "%s out of range (LightList has %u Lights), but mat_shade_type 0x%x "
                          "does not light the Mat by a local light: nothing reads it",
                          niffi_check_value(v, b), n, m->mat_shade_type);
}

static void shapes_mats(niffi_check *c)
{
    const niff_file *f = c->f;
    niffi_at at;
    for (uint32_t i = 0; i < f->shape_list.shape_num; i++) {
        const niff_shape *s = &f->shape_list.shape[i];
        niffi_at_set(&at, &niffi_t_shape, s, NULL, "ShapeList.shape", i);
        REF(&at, niff_shape, shape_name_index, s->shape_name_index, NIFF_E_REF_NAME, 1);
        REF(&at, niff_shape, shape_mat_link, s->shape_mat_link, NIFF_E_REF_MAT, 1);
        REF_ARR(&at, niff_shape, s, shape_part_link, shape_part_num, NIFF_E_REF_PART, 0);
        if (!c->niff2) continue;
        niffi_ext x =
            NIFFI_EXT(niff_shape, s, external_mat_file_name_index, external_mat_name_index);
        niffi_check_ext(c, &at, &x, s->shape_mat_link != NIFF_NONE ? 0 : -1,
                        "shape_mat_link is given");
    }
    for (uint32_t i = 0; i < f->mat_list.mat_num; i++) {
        const niff_mat *m = &f->mat_list.mat[i];
        niffi_at_set(&at, &niffi_t_mat, m, NULL, "MatList.mat", i);
        REF(&at, niff_mat, mat_name_index, m->mat_name_index, NIFF_E_REF_NAME, 1);
        local_light(c, &at, m);
        REF_ARR(&at, niff_mat, m, tex_index, tex_num, NIFF_E_REF_TEX, 0);
        if (!c->niff2) continue;
        niffi_ext x = NIFFI_EXT(niff_mat, m, external_local_light_file_name_index,
                                external_local_light_name_index);
        niffi_check_ext(c, &at, &x, m->local_light_index != NIFF_NONE ? 0 : -1,
                        "local_light_index is given");
        EXT_ARR(&at, niff_mat, m, external_tex_file_name_index, external_tex_name_index,
                external_tex_num);
    }
}

/* File offset of tex_tile_img_index[k] (the area's place from the schema,
 * the place inside it from layout.c). */
static uint32_t tex_img_index_offset(const niff_file *f, const niff_tex *t, uint32_t k)
{
    uint32_t area = 0;
    niffi_field_offset(f, &niffi_t_tex, t, offsetof(niff_tex, tex_data_area), 0, &area);
    return area + niffi_tex_img_index_at(t, k);
}

/* A Tex no Mat names is drawn by nothing: its missing image is W0455
 * (blend2niff writes a Tex per image texture node, with no TexImg and no Mat
 * naming it). */
static void texs(niffi_check *c)
{
    const niff_file *f = c->f;
    char b[16];
    unsigned char *used = NULL;
    if (f->tex_list.tex_num) {
        used = niffi_calloc(c->alloc, f->tex_list.tex_num, 1);
        if (!used) {
            c->oom = 1;
            return;
        }
        for (uint32_t m = 0; m < f->mat_list.mat_num; m++)
            for (uint32_t k = 0; k < f->mat_list.mat[m].tex_num && f->mat_list.mat[m].tex_index;
                 k++)
                if (f->mat_list.mat[m].tex_index[k] < f->tex_list.tex_num)
                    used[f->mat_list.mat[m].tex_index[k]] = 1;
    }
    for (uint32_t i = 0; i < f->tex_list.tex_num; i++) {
        const niff_tex *t = &f->tex_list.tex[i];
        niffi_at at;
        niffi_at_set(&at, &niffi_t_tex, t, NULL, "TexList.tex", i);
        REF(&at, niff_tex, tex_name_index, t->tex_name_index, NIFF_E_REF_NAME, 1);
        const niff_tex_data_area *a = &t->tex_data_area;
        uint32_t n = f->tex_img_list.tex_img_num;
        for (uint32_t k = 0; k < a->tex_tile_img_num && a->tex_tile_img_index; k++) {
            uint32_t v = a->tex_tile_img_index[k];
            if (v < n) continue;
            char path[NIFF_PATH_MAX];
            niffi_at_path(&at, "tex_data_area.tex_tile_img_index", k, path, sizeof path);
            if (!used[i])
                niffi_check_add(c, NIFF_E_TEX_IMG_UNUSED, 1, tex_img_index_offset(f, t, k), path,
                                "%s, and TexImgList has %u TexImgs; no Mat names this Tex, so "
                                "nothing draws it",
                                niffi_check_value(v, b), n);
            else if (v == NIFF_NONE)
                niffi_check_add(c, NIFF_E_NONE_NOT_ALLOWED, 1, tex_img_index_offset(f, t, k), path,
                                "0xffffffff not allowed here: needs an index into TexImgList "
                                "(%u TexImgs)",
                                n);
            else
                niffi_check_add(c, NIFF_E_REF_TEX_IMG, 1, tex_img_index_offset(f, t, k), path,
                                "%s out of range (TexImgList has %u TexImgs)",
                                niffi_check_value(v, b), n);
        }
        if (!c->niff2) continue;
        uint32_t pn = niffi_tex_palette_count(t);
        for (uint32_t k = 0; k < pn && t->color_palette_index; k++)
            niffi_check_ref(c, &at, NIFFI_F(niff_tex, color_palette_index), k,
                            t->color_palette_index[k], NIFF_E_REF_COLOR_PALETTE, 0);
        EXT_ARR(&at, niff_tex, t, external_tex_img_file_name_index, external_tex_img_name_index,
                external_tex_img_num);
        /* an external image need not have an external palette */
        for (uint32_t k = 0; k < t->external_tex_img_num; k++) {
            niffi_ext x = NIFFI_EXT_AT(niff_tex, t, external_color_palette_file_name_index,
                                       external_color_palette_name_index, k);
            niffi_check_ext(c, &at, &x, -1, "");
        }
    }
    niffi_free(c->alloc, used);
}

/* The seven constraint nodes of a NIFF 2.0 AnimGroup (§3.14). */
static void anim_constraints(niffi_check *c, const niffi_at *at, const niff_anim_group *g)
{
    static const uint32_t kinds[] = {NIFF_TAG_OBJ_LIST, NIFF_TAG_CHAIN_ROOT_LIST,
                                     NIFF_TAG_JOINT_LIST, NIFF_TAG_EFFECTOR_LIST, NIFF_NONE};
#define CN(cn)                                                                                 \
    {                                                                                          \
        NIFFI_F(niff_anim_group, kind_of_##cn##_constraint_node),                              \
            g->kind_of_##cn##_constraint_node, NIFFI_F(niff_anim_group, cn##_constraint_node), \
            g->cn##_constraint_node,                                                           \
            NIFFI_EXT(niff_anim_group, g, external_##cn##_constraint_file_name_index,          \
                      external_##cn##_constraint_obj_name_index)                               \
    }
    struct {
        size_t km;
        const char *kn;
        uint32_t kind;
        size_t nm;
        const char *nn;
        uint32_t node;
        niffi_ext ext;
    } cs[7] = {CN(orientation), CN(direction),    CN(upvector),       CN(preferred_axis),
               CN(position),    CN(unique_scale), CN(classical_scale)};
#undef CN
    char b[16];
    for (int k = 0; k < 7; k++) {
        if (!niffi_check_kind(c, at, cs[k].km, cs[k].kn, NIFF_NONE, cs[k].kind, kinds, 5)) continue;
        int is_ext = cs[k].ext.file != NIFF_NONE || cs[k].ext.name != NIFF_NONE;
        if (cs[k].kind == NIFF_NONE) {
            /* no constraint node, or an external one */
            if (cs[k].node != NIFF_NONE)
                niffi_check_field(c, NIFF_E_EXTERNAL, at, cs[k].nm, cs[k].nn, NIFF_NONE,
                                  "%s, but %s is 0xffffffff: must be 0xffffffff",
                                  niffi_check_value(cs[k].node, b), cs[k].kn);
            niffi_check_ext(c, at, &cs[k].ext, -1, "");
        } else {
            niffi_check_ref(c, at, cs[k].nm, cs[k].nn, NIFF_NONE, cs[k].node,
                            niffi_check_node_code(cs[k].kind), 0);
            if (is_ext) {
                char why[96];
                snprintf(why, sizeof why, "%s is %s", cs[k].kn, niffi_check_tag_name(cs[k].kind));
                niffi_check_ext(c, at, &cs[k].ext, 0, why);
            }
        }
    }
}

static void anims(niffi_check *c)
{
    const niff_file *f = c->f;
    for (uint32_t i = 0; i < f->anim_list.anim_group_num; i++) {
        const niff_anim_group *g = &f->anim_list.anim_group[i];
        niffi_at at;
        niffi_at_set(&at, &niffi_t_anim_group, g, NULL, "AnimList.anim_group", i);
        REF(&at, niff_anim_group, anim_name_index, g->anim_name_index, NIFF_E_REF_NAME, 1);
        for (uint32_t k = 0; k < g->anim_num; k++) {
            const niff_anim *a = &g->anim[k];
            if (a->anim_tag != NIFF_TAG_ANIM_BILLBOARD_OBJ) continue;
            niffi_at aat;
            niffi_at_set(&aat, &niffi_t_anim_billboard, a, &at, "anim", k);
            REF(&aat, niff_anim, lookat_obj_index, a->lookat_obj_index, NIFF_E_REF_OBJ, 0);
            REF(&aat, niff_anim, upper_obj_index, a->upper_obj_index, NIFF_E_REF_OBJ, 0);
        }
        if (c->niff2) anim_constraints(c, &at, g);
    }
}

static void names_of_niff2(niffi_check *c)
{
    const niff_file *f = c->f;
    niffi_at at;
    for (uint32_t i = 0; i < f->ci_img_list.ci_img_num; i++) {
        const niff_ci_img *e = &f->ci_img_list.ci_img[i];
        niffi_at_set(&at, &niffi_t_ci_img, e, NULL, "CiImgList.ci_img", i);
        REF(&at, niff_ci_img, ci_img_name_index, e->ci_img_name_index, NIFF_E_REF_NAME, 1);
    }
    for (uint32_t i = 0; i < f->color_palette_list.color_palette_num; i++) {
        const niff_color_palette *e = &f->color_palette_list.color_palette[i];
        niffi_at_set(&at, &niffi_t_color_palette, e, NULL, "ColorPaletteList.color_palette", i);
        REF(&at, niff_color_palette, color_palette_name_index, e->color_palette_name_index,
            NIFF_E_REF_NAME, 1);
    }
    for (uint32_t i = 0; i < f->weight_list.weight_group_num; i++) {
        const niff_weight_group *e = &f->weight_list.weight_group[i];
        niffi_at_set(&at, &niffi_t_weight_group, e, NULL, "WeightList.weight_group", i);
        REF(&at, niff_weight_group, weight_group_name_index, e->weight_group_name_index,
            NIFF_E_REF_NAME, 1);
    }
}

static void geometry_names(niffi_check *c)
{
    const niff_file *f = c->f;
    niffi_at at;
    for (uint32_t i = 0; i < f->vtx_list.vtx_group_num; i++) {
        const niff_vtx_group *g = &f->vtx_list.vtx_group[i];
        niffi_at_set(&at, &niffi_t_vtx_group, g, NULL, "VtxList.vtx_group", i);
        REF(&at, niff_vtx_group, vtx_group_name_index, g->vtx_group_name_index, NIFF_E_REF_NAME, 1);
    }
    for (uint32_t i = 0; i < f->tri_list.tri_group_num; i++) {
        const niff_tri_group *g = &f->tri_list.tri_group[i];
        niffi_at_set(&at, &niffi_t_tri_group, g, NULL, "TriList.tri_group", i);
        REF(&at, niff_tri_group, tri_group_name_index, g->tri_group_name_index, NIFF_E_REF_NAME, 1);
    }
    for (uint32_t i = 0; i < f->part_list.part_num; i++) {
        const niff_part *p = &f->part_list.part[i];
        niffi_at_set(&at, &niffi_t_part, p, NULL, "PartList.part", i);
        REF(&at, niff_part, part_name_index, p->part_name_index, NIFF_E_REF_NAME, 1);
        if (p->mat_index != USE_SHAPE_MAT)
            REF(&at, niff_part, mat_index, p->mat_index, NIFF_E_REF_MAT, 0);
    }
}

/* ---- IK (§4.8) ------------------------------------------------------------------ */

#define IK_COMMON(at, ST, e)                                                      \
    do {                                                                          \
        REF_ARR(at, ST, e, obj_index, obj_num, NIFF_E_REF_OBJ, 0);                \
        EXT_ARR(at, ST, e, external_obj_file_name_index, external_obj_name_index, \
                external_obj_num);                                                \
        REF(at, ST, anim_index, (e)->anim_index, NIFF_E_REF_ANIM_GROUP, 1);       \
    } while (0)

static void ik(niffi_check *c)
{
    const niff_file *f = c->f;
    niffi_at at;
    for (uint32_t i = 0; i < f->chain_root_list.chain_root_num; i++) {
        const niff_chain_root *r = &f->chain_root_list.chain_root[i];
        niffi_at_set(&at, &niffi_t_chain_root, r, NULL, "ChainRootList.chain_root", i);
        REF(&at, niff_chain_root, chain_root_name_index, r->chain_root_name_index, NIFF_E_REF_NAME,
            1);
        IK_COMMON(&at, niff_chain_root, r);
        REF(&at, niff_chain_root, joint_index, r->joint_index, NIFF_E_REF_JOINT, 1);
    }
    for (uint32_t i = 0; i < f->joint_list.joint_num; i++) {
        const niff_joint *j = &f->joint_list.joint[i];
        niffi_at_set(&at, &niffi_t_joint, j, NULL, "JointList.joint", i);
        REF(&at, niff_joint, joint_name_index, j->joint_name_index, NIFF_E_REF_NAME, 1);
        IK_COMMON(&at, niff_joint, j);
        REF(&at, niff_joint, joint_index, j->joint_index, NIFF_E_REF_JOINT, 1);
        REF(&at, niff_joint, effector_index, j->effector_index, NIFF_E_REF_EFFECTOR, 1);
    }
    for (uint32_t i = 0; i < f->effector_list.effector_num; i++) {
        const niff_effector *e = &f->effector_list.effector[i];
        niffi_at_set(&at, &niffi_t_effector, e, NULL, "EffectorList.effector", i);
        REF(&at, niff_effector, effector_name_index, e->effector_name_index, NIFF_E_REF_NAME, 1);
        IK_COMMON(&at, niff_effector, e);
    }
}

/* ---- Envelope parts: names, nodes, groups (§4.1-§4.4) ---------------------------- */

static const uint32_t node_kinds_any[] = {NIFF_TAG_OBJ_LIST, NIFF_TAG_CHAIN_ROOT_LIST,
                                          NIFF_TAG_JOINT_LIST, NIFF_TAG_EFFECTOR_LIST, NIFF_NONE};
static const uint32_t node_kinds_morph[] = {NIFF_TAG_OBJ_LIST, NIFF_TAG_JOINT_LIST, NIFF_NONE};

#define GROUP_REF(at, ST, e, m, code) REF(at, ST, m, (e)->m, code, 1)

static void full_weighted_part(niffi_check *c, const niffi_at *at, const niff_full_weighted_part *p)
{
    REF(at, niff_full_weighted_part, full_weighted_part_name_index,
        p->full_weighted_part_name_index, NIFF_E_REF_NAME, 1);
    niffi_node n = NIFFI_NODE(niff_full_weighted_part, p, kind_of_transform_node_full,
                              transform_node_index_full, external_transform_obj_file_name_index,
                              external_transform_obj_name_index);
    niffi_check_node(c, at, &n, node_kinds_any, 5);
    GROUP_REF(at, niff_full_weighted_part, p, full_weighted_vtx_group_index, NIFF_E_REF_VTX_GROUP);
    GROUP_REF(at, niff_full_weighted_part, p, full_weighted_vtx_nv_group_index,
              NIFF_E_REF_VTX_NV_GROUP);
    GROUP_REF(at, niff_full_weighted_part, p, full_weighted_tri_nv_group_index,
              NIFF_E_REF_TRI_NV_GROUP);
    GROUP_REF(at, niff_full_weighted_part, p, full_weighted_vtx_color_group_index,
              NIFF_E_REF_VTX_COLOR_GROUP);
    GROUP_REF(at, niff_full_weighted_part, p, full_weighted_tri_color_group_index,
              NIFF_E_REF_TRI_COLOR_GROUP);
    GROUP_REF(at, niff_full_weighted_part, p, full_weighted_st_group_index, NIFF_E_REF_ST_GROUP);
}

static void weighted_part(niffi_check *c, const niffi_at *at, const niff_weighted_part *p)
{
    REF(at, niff_weighted_part, weighted_part_name_index, p->weighted_part_name_index,
        NIFF_E_REF_NAME, 1);
    GROUP_REF(at, niff_weighted_part, p, weight_st_group_index, NIFF_E_REF_ST_GROUP);
    /* internal slots name a node by kind + index; external ones have none */
    for (uint32_t k = 0; k < p->affected_node_num; k++) {
        uint32_t kind = p->kind_of_affected_node[k];
        if (niffi_check_kind(c, at, NIFFI_F(niff_weighted_part, kind_of_affected_node), k, kind,
                             node_kinds_any, 4))
            niffi_check_ref(c, at, NIFFI_F(niff_weighted_part, affected_node_index), k,
                            p->affected_node_index[k], niffi_check_node_code(kind), 0);
    }
    EXT_ARR(at, niff_weighted_part, p, external_affected_obj_file_name_index,
            external_affected_obj_name_index, external_affected_obj_num);
    uint32_t slots = p->affected_node_num + p->external_affected_obj_num;
    for (uint32_t k = 0; k < slots; k++) {
#define SLOT(m, code, none_ok) \
    niffi_check_ref(c, at, NIFFI_F(niff_weighted_part, m), k, p->m[k], code, none_ok)
        SLOT(weight_group_index, NIFF_E_REF_WEIGHT_GROUP, 0);
        SLOT(weight_vtx_group_index, NIFF_E_REF_VTX_GROUP, 1);
        SLOT(weight_vtx_nv_group_index, NIFF_E_REF_VTX_NV_GROUP, 1);
        SLOT(weight_tri_nv_group_index, NIFF_E_REF_TRI_NV_GROUP, 1);
        SLOT(weight_vtx_color_group_index, NIFF_E_REF_VTX_COLOR_GROUP, 1);
        SLOT(weight_tri_color_group_index, NIFF_E_REF_TRI_COLOR_GROUP, 1);
#undef SLOT
    }
}

static void morph_part(niffi_check *c, const niffi_at *at, const niff_morph_part *p)
{
    REF(at, niff_morph_part, morph_part_name_index, p->morph_part_name_index, NIFF_E_REF_NAME, 1);
    niffi_node n0 = NIFFI_NODE(niff_morph_part, p, kind_of_node0, node_index0,
                               external_obj0_file_name_index, external_obj0_name_index);
    niffi_node n1 = NIFFI_NODE(niff_morph_part, p, kind_of_node1, node_index1,
                               external_obj1_file_name_index, external_obj1_name_index);
    niffi_check_node(c, at, &n0, node_kinds_morph, 3);
    niffi_check_node(c, at, &n1, node_kinds_morph, 3);
    GROUP_REF(at, niff_morph_part, p, morph_st_group_index, NIFF_E_REF_ST_GROUP);
    for (uint32_t t = 0; t < p->table_num; t++) {
#define ENTRY(m, code) niffi_check_ref(c, at, NIFFI_F(niff_morph_part, m), t, p->m[t], code, 1)
        ENTRY(morph_vtx_group_index, NIFF_E_REF_VTX_GROUP);
        ENTRY(morph_vtx_nv_group_index, NIFF_E_REF_VTX_NV_GROUP);
        ENTRY(morph_tri_nv_group_index, NIFF_E_REF_TRI_NV_GROUP);
        ENTRY(morph_vtx_color_group_index, NIFF_E_REF_VTX_COLOR_GROUP);
        ENTRY(morph_tri_color_group_index, NIFF_E_REF_TRI_COLOR_GROUP);
#undef ENTRY
    }
}

static void envelopes(niffi_check *c)
{
    const niff_file *f = c->f;
    for (uint32_t i = 0; i < f->envelope_list.envelope_num; i++) {
        const niff_envelope *e = &f->envelope_list.envelope[i];
        niffi_at at, pat;
        niffi_at_set(&at, &niffi_t_envelope, e, NULL, "EnvelopeList.envelope", i);
        REF(&at, niff_envelope, envelope_name_index, e->envelope_name_index, NIFF_E_REF_NAME, 1);
        for (uint32_t k = 0; k < e->full_weighted_part_num; k++) {
            niffi_at_set(&pat, &niffi_t_full_weighted_part, &e->full_weighted_part[k], &at,
                         "full_weighted_part", k);
            full_weighted_part(c, &pat, &e->full_weighted_part[k]);
        }
        for (uint32_t k = 0; k < e->weighted_part_num; k++) {
            niffi_at_set(&pat, &niffi_t_weighted_part, &e->weighted_part[k], &at, "weighted_part",
                         k);
            weighted_part(c, &pat, &e->weighted_part[k]);
        }
        for (uint32_t k = 0; k < e->morph_part_num; k++) {
            niffi_at_set(&pat, &niffi_t_morph_part, &e->morph_part[k], &at, "morph_part", k);
            morph_part(c, &pat, &e->morph_part[k]);
        }
    }
}

void niffi_check_refs(niffi_check *c)
{
    scene(c);
    env_cam_light(c);
    objs(c);
    shapes_mats(c);
    texs(c);
    anims(c);
    geometry_names(c);
    if (!c->niff2) return;
    names_of_niff2(c);
    ik(c);
    envelopes(c);
}
