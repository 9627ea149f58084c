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

/* ---- the schema's links, walked ---------------------------------------------- */

/* Every element of every list (and every sub-element) is visited with its
 * schema type; each U32 / ARR_U32 field with link facts is checked by
 * them (niffi_link_resolve), unless a rule below (NIFFI_LINK_RULE) or the
 * external-reference pairs (NIFFI_LINK_EXTERNAL) take it. */

enum { WALK_THIS, WALK_LINKS };

static void this_index(niffi_check *c, const niffi_at *at, const niffi_field *fl, uint32_t value,
                       uint32_t pos)
{
    char b[16];
    if (value != pos)
        niffi_check_field(c, NIFF_E_THIS_INDEX, at, fl->member, fl->name, NIFF_NONE,
                          "%s, but the element is at position %u", niffi_check_value(value, b),
                          pos);
}

/* Entry k (NIFF_NONE: the scalar) of link field fl. */
static void link_entry(niffi_check *c, const niffi_at *at, const niffi_field *fl, const void *elem,
                       uint32_t k)
{
    char b[16];
    niffi_link_at l;
    niffi_link_state st = niffi_link_resolve(c->f, fl, elem, k == NIFF_NONE ? 0 : k, &l);
    if (fl->link & NIFFI_LINK_KIND) {
        uint32_t tags[NIFFI_K_NUM], n = niffi_kind_tags(fl->kinds, tags);
        niffi_check_kind(c, at, fl->member, fl->name, k, l.value, tags, n);
        return;
    }
    switch (st) {
    case NIFFI_LINK_SWITCH_RANGE:
        niffi_check_field(c, NIFF_E_REF_SWITCH, at, fl->member, fl->name, k,
                          "0x%08x names Switch %u, out of range (SwitchList has %u Switches)",
                          l.value, l.index, l.count);
        return;
    case NIFFI_LINK_EXT_NODE_BAD: {
        const niffi_field *kf = niffi_field_of(at->type, fl->kind_member);
        niffi_check_field(c, NIFF_E_EXTERNAL, at, fl->member, fl->name, k,
                          "%s, but %s is 0xffffffff (external): must be 0xffffffff",
                          niffi_check_value(l.value, b), kf ? kf->name : "its kind");
        return;
    }
    case NIFFI_LINK_NONE_BAD:
    case NIFFI_LINK_RANGE:
        niffi_check_ref(c, at, fl->member, fl->name, k, l.value, l.ref,
                        !!(fl->link & NIFFI_LINK_NONE_OK));
        return;
    default: return; /* in range, absent, a Switch, the Shape's Mat, a bad kind (reported) */
    }
}
static void walk_elem(niffi_check *c, const niffi_at *at, const void *elem, uint32_t pos, int mode);

/* The sub-elements of array field fl of elem (or of a list). */
static void walk_array(niffi_check *c, const niffi_at *parent, const niffi_field *fl,
                       const void *elem, int mode)
{
    uint32_t n = niffi_field_count(fl, elem);
    const uint8_t *base = *(const uint8_t *const *)niffi_member(elem, fl->member);
    size_t size = niffi_item_size(fl);
    for (uint32_t j = 0; j < n && base; j++) {
        const void *item = base + (size_t)j * size;
        const niffi_type *t = niffi_elem_type(fl, item);
        if (!t) continue;
        niffi_at at;
        niffi_at_set(&at, t, item, parent, fl->name, j);
        walk_elem(c, &at, item, j, mode);
    }
}

static void walk_elem(niffi_check *c, const niffi_at *at, const void *elem, uint32_t pos, int mode)
{
    for (const niffi_field *fl = at->type->fields; fl->kind != NIFFI_END; fl++) {
        if (fl->kind == NIFFI_NEB && !c->niff2) return;
        if (fl->kind == NIFFI_ELEMS || fl->kind == NIFFI_VARIANT) {
            walk_array(c, at, fl, elem, mode);
            continue;
        }
        if ((!fl->link && !fl->ref) || (fl->kind != NIFFI_U32 && fl->kind != NIFFI_ARR_U32))
            continue;
        if (mode == WALK_THIS) {
            if (fl->link & NIFFI_LINK_THIS)
                this_index(c, at, fl, niffi_get_u32(elem, fl->member), pos);
            continue;
        }
        if (fl->link & (NIFFI_LINK_THIS | NIFFI_LINK_RULE | NIFFI_LINK_EXTERNAL)) continue;
        if (fl->kind == NIFFI_U32) {
            link_entry(c, at, fl, elem, NIFF_NONE);
            continue;
        }
        uint32_t n = niffi_field_count(fl, elem);
        if (!*(const uint32_t *const *)niffi_member(elem, fl->member)) continue;
        for (uint32_t k = 0; k < n; k++) link_entry(c, at, fl, elem, k);
    }
}

/* Every list of the file (NIFF 1.0: the first 19), its elements in order. */
static void walk(niffi_check *c, int mode)
{
    int lists = c->niff2 ? NIFF_LIST_COUNT : NIFF_LIST_FIRST_NIFF2;
    for (int id = 0; id < lists; id++) {
        const niffi_list_desc *d = &niffi_lists[id];
        const void *list = (const uint8_t *)c->f + d->model_member;
        niffi_at at;
        niffi_at_set(&at, d->type, list, NULL, d->name, NIFFI_PATH_NO_INDEX);
        if (id == NIFF_LIST_SCENE) {
            walk_elem(c, &at, list, 0, mode); /* the SceneHeader is the list */
            continue;
        }
        for (const niffi_field *fl = d->type->fields; fl->kind != NIFFI_END; fl++)
            if (fl->kind == NIFFI_ELEMS || fl->kind == NIFFI_VARIANT)
                walk_array(c, &at, fl, list, mode);
    }
}

void niffi_check_this_index(niffi_check *c)
{
    walk(c, WALK_THIS);
}

/* ---- external references and rules, per list --------------------------------- */

/* A pair of ExternalNameList arrays: each entry an external reference. */
#define EXT_ARR(at, ST, e, fm, nm, num)                       \
    for (uint32_t k_ = 0; k_ < (e)->num; k_++) {              \
        niffi_ext x_ = NIFFI_EXT_AT(ST, e, fm, nm, k_);       \
        niffi_check_ext(c, at, &x_, 1, "listed as external"); \
    }

static void scene(niffi_check *c)
{
    const niff_scene *s = &c->f->scene_list;
    niffi_at at;
    if (!c->niff2) return;
    niffi_at_set(&at, &niffi_t_scene, s, NULL, "SceneList", NIFFI_PATH_NO_INDEX);
    EXT_ARR(&at, niff_scene, s, external_obj_file_name_index, external_obj_name_index,
            external_obj_num);
    EXT_ARR(&at, niff_scene, s, external_env_file_name_index, external_env_name_index,
            external_env_num);
    EXT_ARR(&at, niff_scene, s, external_cam_file_name_index, external_cam_name_index,
            external_cam_num);
    EXT_ARR(&at, niff_scene, s, external_light_file_name_index, external_light_name_index,
            external_light_num);
}

static void cams(niffi_check *c)
{
    const niff_file *f = c->f;
    niffi_at at;
    if (!c->niff2) return;
    for (uint32_t i = 0; i < f->cam_list.cam_num; i++) {
        const niff_cam *m = &f->cam_list.cam[i];
        niffi_at_set(&at, &niffi_t_cam, m, NULL, "CamList.cam", i);
        /* each of the three Objs is internal, external (§3.3) or absent: files
         * written by NIFFAPI leave all three 0xffffffff with no external name (R27) */
        struct {
            uint32_t obj;
            const char *name;
            niffi_ext ext;
        } o[3] = {
            {m->cam_lookat_obj, "cam_lookat_obj",
             NIFFI_EXT(niff_cam, m, external_lookat_obj_file_name_index,
                       external_lookat_obj_name_index)},
            {m->cam_eye_obj, "cam_eye_obj",
             NIFFI_EXT(niff_cam, m, external_eye_obj_file_name_index, external_eye_obj_name_index)},
            {m->cam_up_obj, "cam_up_obj",
             NIFFI_EXT(niff_cam, m, external_up_obj_file_name_index, external_up_obj_name_index)},
        };
        for (int k = 0; k < 3; k++) {
            char why[48];
            snprintf(why, sizeof why, "%s is given", o[k].name);
            niffi_check_ext(c, &at, &o[k].ext, o[k].obj != NIFF_NONE ? 0 : -1, why);
        }
    }
}

static void objs(niffi_check *c)
{
    const niff_file *f = c->f;
    if (!c->niff2) return;
    for (uint32_t i = 0; i < f->obj_list.obj_num; i++) {
        const niff_obj *o = &f->obj_list.obj[i];
        niffi_at at;
        niffi_at_set(&at, &niffi_t_obj, o, NULL, "ObjList.obj", i);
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
        ((m->mat_shade_type & NIFF_MAT_SHADE_LIGHT_MASK) == NIFF_MAT_SHADE_LIGHT_LOCAL && n > 0)) {
        niffi_check_ref(c, at, NIFFI_F(niff_mat, local_light_index), NIFF_NONE, v, NIFF_E_REF_LIGHT,
                        1);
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
        if (!c->niff2) break;
        niffi_at_set(&at, &niffi_t_shape, s, NULL, "ShapeList.shape", i);
        niffi_ext x =
            NIFFI_EXT(niff_shape, s, external_mat_file_name_index, external_mat_name_index);
        niffi_check_ext(c, &at, &x, s->shape_mat_link != NIFF_NONE ? 0 : -1,
                        "shape_mat_link is given");
    }
    for (uint32_t i = 0; i < f->mat_list.mat_num; i++) {
        const niff_mat *m = &f->mat_list.mat[i];
        niffi_at_set(&at, &niffi_t_mat, m, NULL, "MatList.mat", i);
        local_light(c, &at, m);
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
        /* the kind word itself is checked by its link facts */
        if (!(niffi_kind_bit(cs[k].kind) & (NIFFI_K_NODES | NIFFI_K_EXTERNAL))) continue;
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
                            niffi_kind_ref(cs[k].kind), 0);
            if (is_ext) {
                char why[96];
                snprintf(why, sizeof why, "%s is %s", cs[k].kn, niffi_kind_name(cs[k].kind));
                niffi_check_ext(c, at, &cs[k].ext, 0, why);
            }
        }
    }
}

static void anims(niffi_check *c)
{
    const niff_file *f = c->f;
    if (!c->niff2) return;
    for (uint32_t i = 0; i < f->anim_list.anim_group_num; i++) {
        const niff_anim_group *g = &f->anim_list.anim_group[i];
        niffi_at at;
        niffi_at_set(&at, &niffi_t_anim_group, g, NULL, "AnimList.anim_group", i);
        anim_constraints(c, &at, g);
    }
}

/* ---- IK (§4.8) ------------------------------------------------------------------ */

#define IK_EXT(ST, list, arr, lname)                                                \
    for (uint32_t i_ = 0; i_ < f->list.arr##_num; i_++) {                           \
        const ST *e_ = &f->list.arr[i_];                                            \
        niffi_at_set(&at, &niffi_t_##arr, e_, NULL, lname, i_);                     \
        EXT_ARR(&at, ST, e_, external_obj_file_name_index, external_obj_name_index, \
                external_obj_num);                                                  \
    }

static void ik(niffi_check *c)
{
    const niff_file *f = c->f;
    niffi_at at;
    IK_EXT(niff_chain_root, chain_root_list, chain_root, "ChainRootList.chain_root");
    IK_EXT(niff_joint, joint_list, joint, "JointList.joint");
    IK_EXT(niff_effector, effector_list, effector, "EffectorList.effector");
}
#undef IK_EXT

/* ---- Envelope parts: external nodes (§4.1-§4.4) ---------------------------------- */

static void envelopes(niffi_check *c)
{
    const niff_file *f = c->f;
    for (uint32_t i = 0; i < f->envelope_list.envelope_num; i++) {
        const niff_envelope *e = &f->envelope_list.envelope[i];
        niffi_at at, pat;
        niffi_at_set(&at, &niffi_t_envelope, e, NULL, "EnvelopeList.envelope", i);
        for (uint32_t k = 0; k < e->full_weighted_part_num; k++) {
            const niff_full_weighted_part *p = &e->full_weighted_part[k];
            niffi_at_set(&pat, &niffi_t_full_weighted_part, p, &at, "full_weighted_part", k);
            niffi_node n = NIFFI_NODE(
                niff_full_weighted_part, p, kind_of_transform_node_full, transform_node_index_full,
                external_transform_obj_file_name_index, external_transform_obj_name_index);
            niffi_check_node_ext(c, &pat, &n, NIFFI_K_NODES | NIFFI_K_EXTERNAL);
        }
        for (uint32_t k = 0; k < e->weighted_part_num; k++) {
            const niff_weighted_part *p = &e->weighted_part[k];
            niffi_at_set(&pat, &niffi_t_weighted_part, p, &at, "weighted_part", k);
            EXT_ARR(&pat, niff_weighted_part, p, external_affected_obj_file_name_index,
                    external_affected_obj_name_index, external_affected_obj_num);
        }
        for (uint32_t k = 0; k < e->morph_part_num; k++) {
            const niff_morph_part *p = &e->morph_part[k];
            niffi_at_set(&pat, &niffi_t_morph_part, p, &at, "morph_part", k);
            niffi_node n0 = NIFFI_NODE(niff_morph_part, p, kind_of_node0, node_index0,
                                       external_obj0_file_name_index, external_obj0_name_index);
            niffi_node n1 = NIFFI_NODE(niff_morph_part, p, kind_of_node1, node_index1,
                                       external_obj1_file_name_index, external_obj1_name_index);
            niffi_check_node_ext(c, &pat, &n0, NIFFI_K_OBJ | NIFFI_K_JOINT | NIFFI_K_EXTERNAL);
            niffi_check_node_ext(c, &pat, &n1, NIFFI_K_OBJ | NIFFI_K_JOINT | NIFFI_K_EXTERNAL);
        }
    }
}

void niffi_check_refs(niffi_check *c)
{
    walk(c, WALK_LINKS);
    scene(c);
    cams(c);
    objs(c);
    shapes_mats(c);
    texs(c);
    anims(c);
    if (!c->niff2) return;
    ik(c);
    envelopes(c);
}
