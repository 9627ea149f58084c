/* The builder: Objs with their static transforms, the NIFF 2.0 animation
 * channels and the IK chains (ChainRoot, Joint, Effector). */
#include <stdio.h>
#include <string.h>

#include "build/build_internal.h"
#include "rules/rules.h"
#include "util/arena.h"

/* ---- objects ----------------------------------------------------------------------- */

static void set_anim_group_defaults(niff_anim_group *g)
{
    g->anim_type = 0; /* ANIM_TYPE_STATIC */
    g->frame_rate = 30;
    g->anim_loop = 0; /* ANIM_LOOP_ENDLESS */
    niffi_anim_group_niff2_defaults(g);
}

static void set_static_anim(niff_anim *a, const niff_transform *xf)
{
    static const niff_transform identity = {{0, 0, 0}, {0, 0, 0}, {1, 1, 1}, 0};
    if (!xf) xf = &identity;
    a->anim_tag = NIFF_TAG_ANIM_STATIC;
    a->this_anim_index = 0;
    a->translate_x = xf->translate[0];
    a->translate_y = xf->translate[1];
    a->translate_z = xf->translate[2];
    a->rotate_axis_x = xf->rotate_axis[0];
    a->rotate_axis_y = xf->rotate_axis[1];
    a->rotate_axis_z = xf->rotate_axis[2];
    a->scale_x = xf->scale[0];
    a->scale_y = xf->scale[1];
    a->scale_z = xf->scale[2];
    a->lookat_obj_index = a->upper_obj_index = NIFF_NONE;
}

/* An AnimGroup with one STATIC Anim; returns its index or NIFF_NONE. */
static uint32_t add_static_anim_group(niff_file *f, uint32_t name_index, const niff_transform *xf,
                                      niff_error *err)
{
    niff_anim_list *l = &f->anim_list;
    uint32_t order =
        xf && xf->anim_rot_mtx_order ? xf->anim_rot_mtx_order : NIFF_ANIM_ROT_ORDER_XYZ;
    if (!niffi_rot_order_ok(order))
        return niffi_build_fail_arg(err, "not an ANIM_ROT_ORDER_* value",
                                    "AnimList.anim_group[%u].anim_rot_mtx_order",
                                    l->anim_group_num);
    niff_anim *anim = niffi_alloc(f, sizeof *anim);
    if (!anim) return niffi_build_fail_alloc(f, err, "AnimList.anim_group.anim");
    APPEND_(f, l->anim_group, l->anim_group_num, "AnimList.anim_group", err);
    niff_anim_group *g = &l->anim_group[l->anim_group_num];
    g->this_anim_group_index = l->anim_group_num;
    g->anim_name_index = name_index;
    g->anim_rot_mtx_order = order;
    set_anim_group_defaults(g);
    set_static_anim(anim, xf);
    g->anim_num = 1;
    g->anim = anim;
    return l->anim_group_num++;
}

static void set_obj_defaults(niff_obj *o)
{
    o->obj_state = NIFF_OBJ_STATE_ACTIVE;
    o->obj_type = NIFF_OBJ_TYPE_NULL;
    o->obj_render_pri = NIFF_OBJ_RENDER_PRI_OPA_SURF;
    o->obj_render_type0 = o->obj_render_type1 = NIFF_NONE;
    o->obj_parent_link = NIFF_NONE;
    o->obj_shape_link = o->obj_mat_link = o->obj_anim_link = o->obj_coll_link = NIFF_NONE;
    o->obj_render_cycle_type_for_fog = o->obj_render_cycle_type;
    o->obj_render_pri_for_fog = o->obj_render_pri;
    o->obj_render_type0_for_fog = o->obj_render_type0;
    o->obj_render_type1_for_fog = o->obj_render_type1;
}

/* Link `child` under `parent`, or from the scene when parent is NIFF_NONE. */
static uint32_t link_obj(niff_file *f, uint32_t parent, uint32_t child, niff_error *err)
{
    if (parent == NIFF_NONE) {
        niff_scene *s = &f->scene_list;
        return niffi_build_push_u32(f, &s->scene_obj_link_index, &s->scene_obj_link_num, child,
                                    "SceneList.scene_obj_link_index", err);
    }
    niff_obj *p = &f->obj_list.obj[parent];
    return niffi_build_push_u32(f, &p->obj_child_link, &p->obj_child_num, child,
                                "ObjList.obj.obj_child_link", err);
}

uint32_t niff_add_obj(niff_file *f, uint32_t name_index, uint32_t parent, const niff_transform *xf,
                      niff_error *err)
{
    if (!niffi_build_model_ok(f, 0, err)) return NIFF_NONE;
    niff_obj_list *l = &f->obj_list;
    uint32_t index = l->obj_num;
    if (!niffi_build_name_ok(f, name_index))
        return niffi_build_fail_arg(err, "no such name", "ObjList.obj[%u].obj_name_index", index);
    if (!ref_or_none_ok(f, NIFF_E_REF_OBJ, parent))
        return niffi_build_fail_arg(err, "no such parent Obj", "ObjList.obj[%u].obj_parent_link",
                                    index);
    if (parent != NIFF_NONE && l->obj[parent].obj_child_num >= NIFF_OBJ_CHILD_MAX)
        return niffi_build_fail_arg(err, "an Obj has at most 32 children",
                                    "ObjList.obj[%u].obj_child_num", parent);
    /* Make room first so that no failure can leave a half-linked Obj. */
    APPEND_(f, l->obj, l->obj_num, "ObjList.obj", err);
    uint32_t anim = add_static_anim_group(f, name_index, xf, err);
    if (anim == NIFF_NONE) return NIFF_NONE;
    if (link_obj(f, parent, index, err) == NIFF_NONE) {
        f->anim_list.anim_group_num--;
        return NIFF_NONE;
    }
    niff_obj *o = &l->obj[index];
    o->this_obj_index = index;
    o->obj_name_index = name_index;
    set_obj_defaults(o);
    o->obj_parent_link = parent;
    o->obj_anim_link = anim;
    return l->obj_num++;
}

/* ---- IK chains ------------------------------------------------------------------------------ */

uint32_t niff_add_chain_root(niff_file *f, uint32_t name_index, uint32_t obj, niff_error *err)
{
    if (!niffi_build_model_ok(f, 1, err)) return NIFF_NONE;
    niff_chain_root_list *l = &f->chain_root_list;
    uint32_t index = l->chain_root_num;
    if (!niffi_build_name_ok(f, name_index))
        return niffi_build_fail_arg(err, "no such name",
                                    "ChainRootList.chain_root[%u].chain_root_name_index", index);
    if (!ref_or_none_ok(f, NIFF_E_REF_OBJ, obj))
        return niffi_build_fail_arg(err, "no such Obj", "ObjList.obj[%u].obj_chain_root_link", obj);
    APPEND_(f, l->chain_root, l->chain_root_num, "ChainRootList.chain_root", err);
    if (obj != NIFF_NONE) {
        niff_obj *o = &f->obj_list.obj[obj];
        if (niffi_build_push_u32(f, &o->obj_chain_root_link, &o->obj_chain_root_link_num, index,
                                 "ObjList.obj.obj_chain_root_link", err) == NIFF_NONE)
            return NIFF_NONE;
    }
    niff_chain_root *c = &l->chain_root[index];
    c->this_chain_root_index = index;
    c->chain_root_name_index = name_index;
    c->anim_index = c->joint_index = NIFF_NONE;
    return l->chain_root_num++;
}

uint32_t niff_add_joint(niff_file *f, uint32_t name_index, uint32_t joint_type, float joint_length,
                        uint32_t kind_of_prev, uint32_t prev_index, niff_error *err)
{
    if (!niffi_build_model_ok(f, 1, err)) return NIFF_NONE;
    niff_joint_list *l = &f->joint_list;
    uint32_t index = l->joint_num;
    if (!niffi_build_name_ok(f, name_index))
        return niffi_build_fail_arg(err, "no such name", "JointList.joint[%u].joint_name_index",
                                    index);
    if ((kind_of_prev != NIFF_TAG_CHAIN_ROOT_LIST && kind_of_prev != NIFF_TAG_JOINT_LIST) ||
        !in_range(prev_index, niffi_build_node_list_num(f, kind_of_prev)))
        return niffi_build_fail_arg(err, "the predecessor must be an existing ChainRoot or Joint",
                                    "JointList.joint[%u]", index);
    APPEND_(f, l->joint, l->joint_num, "JointList.joint", err);
    niff_joint *j = &l->joint[index];
    j->this_joint_index = index;
    j->joint_name_index = name_index;
    j->joint_type = joint_type;
    j->joint_length = joint_length;
    j->resplane_axis_z = 1.0f;
    j->joint_index = j->effector_index = j->anim_index = NIFF_NONE;
    if (kind_of_prev == NIFF_TAG_CHAIN_ROOT_LIST)
        f->chain_root_list.chain_root[prev_index].joint_index = index;
    else
        l->joint[prev_index].joint_index = index;
    return l->joint_num++;
}

uint32_t niff_add_effector(niff_file *f, uint32_t name_index, uint32_t joint, niff_error *err)
{
    if (!niffi_build_model_ok(f, 1, err)) return NIFF_NONE;
    niff_effector_list *l = &f->effector_list;
    uint32_t index = l->effector_num;
    if (!niffi_build_name_ok(f, name_index))
        return niffi_build_fail_arg(err, "no such name",
                                    "EffectorList.effector[%u].effector_name_index", index);
    if (!ref_ok(f, NIFF_E_REF_JOINT, joint))
        return niffi_build_fail_arg(err, "no such Joint", "JointList.joint[%u].effector_index",
                                    joint);
    APPEND_(f, l->effector, l->effector_num, "EffectorList.effector", err);
    niff_effector *e = &l->effector[index];
    e->this_effector_index = index;
    e->effector_name_index = name_index;
    e->effector_type = 1;
    e->anim_index = NIFF_NONE;
    f->joint_list.joint[joint].effector_index = index;
    return l->effector_num++;
}

uint32_t niff_add_ik_obj(niff_file *f, uint32_t kind, uint32_t node_index, uint32_t obj,
                         niff_error *err)
{
    if (!niffi_build_model_ok(f, 1, err)) return NIFF_NONE;
    if (!ref_ok(f, NIFF_E_REF_OBJ, obj))
        return niffi_build_fail_arg(err, "no such Obj", "ObjList.obj[%u]", obj);
    if (kind == NIFF_TAG_OBJ_LIST || !in_range(node_index, niffi_build_node_list_num(f, kind)))
        return niffi_build_fail_arg(err, "no such ChainRoot, Joint or Effector",
                                    "obj_index of node %u", node_index);
    switch (kind) {
    case NIFF_TAG_CHAIN_ROOT_LIST: {
        niff_chain_root *c = &f->chain_root_list.chain_root[node_index];
        return niffi_build_push_u32(f, &c->obj_index, &c->obj_num, obj,
                                    "ChainRootList.chain_root.obj_index", err);
    }
    case NIFF_TAG_JOINT_LIST: {
        niff_joint *j = &f->joint_list.joint[node_index];
        return niffi_build_push_u32(f, &j->obj_index, &j->obj_num, obj, "JointList.joint.obj_index",
                                    err);
    }
    default: {
        niff_effector *e = &f->effector_list.effector[node_index];
        return niffi_build_push_u32(f, &e->obj_index, &e->obj_num, obj,
                                    "EffectorList.effector.obj_index", err);
    }
    }
}

/* ---- animation channels (NIFF 2.0) ---------------------------------------------------------- */

static niff_anim_group *anim_group_at(niff_file *f, uint32_t anim_group, niff_error *err)
{
    if (!niffi_build_model_ok(f, 1, err)) return NULL;
    if (!ref_ok(f, NIFF_E_REF_ANIM_GROUP, anim_group)) {
        niffi_build_fail_arg(err, "no such AnimGroup", "AnimList.anim_group[%u]", anim_group);
        return NULL;
    }
    return &f->anim_list.anim_group[anim_group];
}

/* The checks every channel key shares: a known interpolation type and a key
 * no earlier than the channel's last one. */
static int channel_key_ok(uint32_t interpolation_type, uint32_t key, uint32_t num,
                          uint32_t last_key, uint32_t anim_group, const char *channel,
                          niff_error *err)
{
    if (interpolation_type > NIFF2_INTERPOLATION_TYPE_HERMITE) {
        niffi_build_fail(err, NIFF_E_INVALID_ARGUMENT, "not a NIFF2_INTERPOLATION_TYPE_* value",
                         "AnimList.anim_group[%u].%s[%u].interpolation_type", anim_group, channel,
                         num);
        return 0;
    }
    if (num > 0 && key < last_key) {
        niffi_build_fail(err, NIFF_E_INVALID_ARGUMENT, "keys must not go back in time",
                         "AnimList.anim_group[%u].%s[%u].key", anim_group, channel, num);
        return 0;
    }
    return 1;
}

uint32_t niff_add_rotate_key(niff_file *f, uint32_t anim_group, uint32_t channel,
                             const niff_rotate_key *key, niff_error *err)
{
    niff_anim_group *g = anim_group_at(f, anim_group, err);
    if (!g) return NIFF_NONE;
    niff_rotate_key **keys;
    uint32_t *num;
    const char *name;
    switch (channel) {
    case NIFF2_ANIM_CHANNEL_ROTATE_X:
        keys = &g->rotate_x, num = &g->rotate_x_num, name = "rotate_x";
        break;
    case NIFF2_ANIM_CHANNEL_ROTATE_Y:
        keys = &g->rotate_y, num = &g->rotate_y_num, name = "rotate_y";
        break;
    case NIFF2_ANIM_CHANNEL_ROTATE_Z:
        keys = &g->rotate_z, num = &g->rotate_z_num, name = "rotate_z";
        break;
    default:
        return niffi_build_fail_arg(err, "not NIFF2_ANIM_CHANNEL_ROTATE_X, _Y or _Z",
                                    "AnimList.anim_group[%u].use_animation_channel", anim_group);
    }
    if (!key) return niffi_build_fail_arg(err, "no key", "AnimList.anim_group[%u]", anim_group);
    if (!channel_key_ok(key->interpolation_type, key->key, *num, *num ? (*keys)[*num - 1].key : 0,
                        anim_group, name, err))
        return NIFF_NONE;
    APPEND_(f, *keys, *num, "AnimList.anim_group.rotate", err);
    (*keys)[*num] = *key;
    g->use_animation_channel |= channel;
    return (*num)++;
}

uint32_t niff_add_translation_key(niff_file *f, uint32_t anim_group,
                                  const niff_translation_key *key, niff_error *err)
{
    niff_anim_group *g = anim_group_at(f, anim_group, err);
    if (!g) return NIFF_NONE;
    if (!key) return niffi_build_fail_arg(err, "no key", "AnimList.anim_group[%u]", anim_group);
    uint32_t n = g->translation_num;
    if (!channel_key_ok(key->interpolation_type, key->key, n, n ? g->translation[n - 1].key : 0,
                        anim_group, "translation", err))
        return NIFF_NONE;
    APPEND_(f, g->translation, g->translation_num, "AnimList.anim_group.translation", err);
    g->translation[n] = *key;
    g->use_animation_channel |= NIFF2_ANIM_CHANNEL_TRANSLATION;
    return g->translation_num++;
}

uint32_t niff_add_scale_key(niff_file *f, uint32_t anim_group, uint32_t channel,
                            const niff_scale_key *key, niff_error *err)
{
    niff_anim_group *g = anim_group_at(f, anim_group, err);
    if (!g) return NIFF_NONE;
    niff_scale_key **keys;
    uint32_t *num;
    const char *name;
    if (channel == NIFF2_ANIM_CHANNEL_CLASSICAL_SCALE)
        keys = &g->classical_scale, num = &g->classical_scale_num, name = "classical_scale";
    else if (channel == NIFF2_ANIM_CHANNEL_UNIQUE_SCALE)
        keys = &g->unique_scale, num = &g->unique_scale_num, name = "unique_scale";
    else
        return niffi_build_fail_arg(err, "not NIFF2_ANIM_CHANNEL_CLASSICAL_SCALE or _UNIQUE_SCALE",
                                    "AnimList.anim_group[%u].use_animation_channel", anim_group);
    if (!key) return niffi_build_fail_arg(err, "no key", "AnimList.anim_group[%u]", anim_group);
    if (!channel_key_ok(key->interpolation_type, key->key, *num, *num ? (*keys)[*num - 1].key : 0,
                        anim_group, name, err))
        return NIFF_NONE;
    APPEND_(f, *keys, *num, "AnimList.anim_group.scale", err);
    (*keys)[*num] = *key;
    g->use_animation_channel |= channel;
    return (*num)++;
}
