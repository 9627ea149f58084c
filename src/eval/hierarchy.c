/* The pose's links (docs/eval.md "Hierarchy", "Constraints", "Billboards",
 * "IK"): every node's parent, its constraint targets, its billboard
 * targets, the two-bone chains, and an evaluation order in which every node
 * follows all it depends on. Problems become warnings; a link that would
 * close a cycle is dropped. */
#include <stdio.h>
#include <string.h>

#include "niff/eval.h"

#include "eval/pose_internal.h"
#include "rules/rules.h"

#define OBJ_TYPE_BILLBOARD 2u

/* -------------------------------------------------------------- parents */

static void set_parent(niff_pose *p, uint32_t child, uint32_t parent, const char *how)
{
    if (child >= p->node_num || parent >= p->node_num) return;
    if (child == parent) {
        niffi_pose_warn(p, NIFF_E_OBJ_CYCLE, "", "%s:%s links itself (%s); ignored",
                        niff_node_kind_name(p->file, child), niff_node_name(p->file, child), how);
        return;
    }
    if (p->parent[child] == NIFF_NONE) {
        p->parent[child] = parent;
    } else if (p->parent[child] != parent) {
        niffi_pose_warn(
            p, NIFF_E_OBJ_MULTI_PARENT, "",
            "%s \"%s\" is linked by two nodes; keeping %s \"%s\", ignoring %s \"%s\" (%s)",
            niff_node_kind_name(p->file, child), niff_node_name(p->file, child),
            niff_node_kind_name(p->file, p->parent[child]),
            niff_node_name(p->file, p->parent[child]), niff_node_kind_name(p->file, parent),
            niff_node_name(p->file, parent), how);
    }
}

static void hang_objs(niff_pose *p, uint32_t ik_node, const uint32_t *obj_index, uint32_t obj_num)
{
    const niff_file *f = p->file;
    for (uint32_t k = 0; k < obj_num; k++)
        if (obj_index[k] < f->obj_list.obj_num) set_parent(p, obj_index[k], ik_node, "obj_index");
}

/* Parents, in order of precedence (spec R13): obj_child_link, obj_lod_link,
 * obj_chain_root_link and the IK links, the IK nodes' obj_index, and last
 * obj_parent_link for an Obj that nothing else places. */
static void build_parents(niff_pose *p)
{
    const niff_file *f = p->file;
    const uint32_t *base = p->internal_->base;
    uint32_t i, k;
    for (i = 0; i < p->node_num; i++) p->parent[i] = NIFF_NONE;
    for (i = 0; i < f->obj_list.obj_num; i++) {
        const niff_obj *o = &f->obj_list.obj[i];
        for (k = 0; k < o->obj_child_num; k++)
            if (o->obj_child_link[k] < f->obj_list.obj_num)
                set_parent(p, o->obj_child_link[k], i, "obj_child_link");
    }
    for (i = 0; i < f->obj_list.obj_num; i++) {
        const niff_obj *o = &f->obj_list.obj[i];
        for (k = 0; k < o->obj_lod_num; k++)
            if (o->obj_lod_link[k] < f->obj_list.obj_num)
                set_parent(p, o->obj_lod_link[k], i, "obj_lod_link");
        for (k = 0; k < o->obj_chain_root_link_num; k++)
            if (o->obj_chain_root_link[k] < f->chain_root_list.chain_root_num)
                set_parent(p, base[NIFFI_KIND_CHAIN_ROOT] + o->obj_chain_root_link[k], i,
                           "obj_chain_root_link");
    }
    for (i = 0; i < f->chain_root_list.chain_root_num; i++) {
        const niff_chain_root *r = &f->chain_root_list.chain_root[i];
        if (r->joint_index < f->joint_list.joint_num)
            set_parent(p, base[NIFFI_KIND_JOINT] + r->joint_index, base[NIFFI_KIND_CHAIN_ROOT] + i,
                       "joint_index");
    }
    for (i = 0; i < f->joint_list.joint_num; i++) {
        const niff_joint *j = &f->joint_list.joint[i];
        if (j->joint_index < f->joint_list.joint_num)
            set_parent(p, base[NIFFI_KIND_JOINT] + j->joint_index, base[NIFFI_KIND_JOINT] + i,
                       "joint_index");
        if (j->effector_index < f->effector_list.effector_num)
            set_parent(p, base[NIFFI_KIND_EFFECTOR] + j->effector_index, base[NIFFI_KIND_JOINT] + i,
                       "effector_index");
    }
    for (i = 0; i < f->chain_root_list.chain_root_num; i++) {
        const niff_chain_root *r = &f->chain_root_list.chain_root[i];
        hang_objs(p, base[NIFFI_KIND_CHAIN_ROOT] + i, r->obj_index, r->obj_num);
    }
    for (i = 0; i < f->joint_list.joint_num; i++) {
        const niff_joint *j = &f->joint_list.joint[i];
        hang_objs(p, base[NIFFI_KIND_JOINT] + i, j->obj_index, j->obj_num);
    }
    for (i = 0; i < f->effector_list.effector_num; i++) {
        const niff_effector *e = &f->effector_list.effector[i];
        hang_objs(p, base[NIFFI_KIND_EFFECTOR] + i, e->obj_index, e->obj_num);
    }
    for (i = 0; i < f->obj_list.obj_num; i++) {
        uint32_t link = f->obj_list.obj[i].obj_parent_link;
        if (p->parent[i] == NIFF_NONE && link < f->obj_list.obj_num && link != i)
            p->parent[i] = link;
    }
}

/* ---------------------------------------------------------- constraints */

static const uint32_t constraint_bit[NIFFI_C_NUM] = {
    NIFF2_ANIM_CHANNEL_ORIENTATION_CONSTRAINT,    NIFF2_ANIM_CHANNEL_DIRECTION_CONSTRAINT,
    NIFF2_ANIM_CHANNEL_UPVECTOR_CONSTRAINT,       NIFF2_ANIM_CHANNEL_PREFERRED_AXIS_CONSTRAINT,
    NIFF2_ANIM_CHANNEL_POSITION_CONSTRAINT,       NIFF2_ANIM_CHANNEL_UNIQUE_SCALE_CONSTRAINT,
    NIFF2_ANIM_CHANNEL_CLASSICAL_SCALE_CONSTRAINT};
static const char *const constraint_word[NIFFI_C_NUM] = {
    "orientation", "direction",    "upvector",       "preferred_axis",
    "position",    "unique_scale", "classical_scale"};

static void constraint_node(const niff_anim_group *g, int c, uint32_t *kind, uint32_t *node)
{
    switch (c) {
    case NIFFI_C_ORIENTATION:
        *kind = g->kind_of_orientation_constraint_node, *node = g->orientation_constraint_node;
        break;
    case NIFFI_C_DIRECTION:
        *kind = g->kind_of_direction_constraint_node, *node = g->direction_constraint_node;
        break;
    case NIFFI_C_UPVECTOR:
        *kind = g->kind_of_upvector_constraint_node, *node = g->upvector_constraint_node;
        break;
    case NIFFI_C_PREFERRED_AXIS:
        *kind = g->kind_of_preferred_axis_constraint_node;
        *node = g->preferred_axis_constraint_node;
        break;
    case NIFFI_C_POSITION:
        *kind = g->kind_of_position_constraint_node, *node = g->position_constraint_node;
        break;
    case NIFFI_C_UNIQUE_SCALE:
        *kind = g->kind_of_unique_scale_constraint_node, *node = g->unique_scale_constraint_node;
        break;
    default:
        *kind = g->kind_of_classical_scale_constraint_node;
        *node = g->classical_scale_constraint_node;
        break;
    }
}

/* Every constraint whose channel bit is set and whose node resolves; a set
 * bit whose node does not (external, out of range, the node itself) is
 * warned and ignored. */
static void find_constraints(niff_pose *p)
{
    const niff_file *f = p->file;
    struct niffi_pose *in = p->internal_;
    for (uint32_t id = 0; id < p->node_num; id++) {
        for (int c = 0; c < NIFFI_C_NUM; c++) in->target[id][c] = NIFF_NONE;
        if (in->anim[id] == NIFF_NONE) continue;
        const niff_anim_group *g = &f->anim_list.anim_group[in->anim[id]];
        for (int c = 0; c < NIFFI_C_NUM; c++) {
            uint32_t kind, node, t;
            if (!(g->use_animation_channel & constraint_bit[c])) continue;
            constraint_node(g, c, &kind, &node);
            t = niff_node_id(f, kind, node);
            if (t == NIFF_NONE || t == id) {
                char path[96];
                snprintf(path, sizeof path, "AnimList.anim_group[%u].%s_constraint_node",
                         (unsigned)in->anim[id], constraint_word[c]);
                niffi_pose_warn(p, NIFF_E_ANIM_CONSTRAINT, path,
                                "%s \"%s\": the %s constraint names %s; ignored",
                                niff_node_kind_name(f, id), niff_node_name(f, id),
                                constraint_word[c],
                                t == id ? "the node itself" : "no node of this file");
                continue;
            }
            in->target[id][c] = t;
        }
    }
}

/* ------------------------------------------------------------ billboards */

/* The scene's first camera: the SceneList's first camera link, else CamList
 * entry 0; NIFF_NONE without one. */
static uint32_t first_camera(const niff_file *f)
{
    const niff_scene *s = &f->scene_list;
    if (s->scene_cam_link_num > 0 && s->scene_cam_link_index &&
        s->scene_cam_link_index[0] < f->cam_list.cam_num)
        return s->scene_cam_link_index[0];
    return f->cam_list.cam_num > 0 ? 0 : NIFF_NONE;
}

static uint32_t obj_or_none(const niff_file *f, uint32_t obj)
{
    return obj < f->obj_list.obj_num ? obj : NIFF_NONE;
}

/* Billboards: an Obj whose AnimGroup is a BILLBOARD_OBJ one faces its
 * lookat_obj_index Obj with up towards its upper_obj_index Obj; an Obj of
 * OBJ_TYPE_BILLBOARD without such an Anim, and a billboard Anim without a
 * look-at Obj, face the eye Obj of the scene's first camera. */
static void find_billboards(niff_pose *p)
{
    const niff_file *f = p->file;
    struct niffi_pose *in = p->internal_;
    uint32_t cam = first_camera(f), eye = NIFF_NONE, cam_up = NIFF_NONE, cam_at = NIFF_NONE;
    if (cam != NIFF_NONE) {
        const niff_cam *c = &f->cam_list.cam[cam];
        eye = obj_or_none(f, c->cam_eye_obj);
        cam_up = obj_or_none(f, c->cam_up_obj);
        cam_at = obj_or_none(f, c->cam_lookat_obj);
    }
    for (uint32_t id = 0; id < p->node_num; id++) {
        const niff_anim *b = NULL;
        uint32_t *look = in->look[id];
        for (int k = 0; k < NIFFI_LOOK_NUM; k++) look[k] = NIFF_NONE;
        in->billboard[id] = NIFFI_BILLBOARD_NONE;
        if (id >= f->obj_list.obj_num) continue;
        if (in->anim[id] != NIFF_NONE)
            b = niffi_billboard_anim(&f->anim_list.anim_group[in->anim[id]]);
        if (!b && f->obj_list.obj[id].obj_type != OBJ_TYPE_BILLBOARD) continue;
        uint32_t at = b ? obj_or_none(f, b->lookat_obj_index) : NIFF_NONE;
        uint32_t up = b ? obj_or_none(f, b->upper_obj_index) : NIFF_NONE;
        if (at != NIFF_NONE && at != id) {
            look[NIFFI_LOOK_AT] = at;
            look[NIFFI_LOOK_UP] = up != id ? up : NIFF_NONE;
            in->billboard[id] = NIFFI_BILLBOARD_OBJ;
        } else if (eye != NIFF_NONE && eye != id) {
            look[NIFFI_LOOK_AT] = eye;
            look[NIFFI_LOOK_UP] = cam_up != id ? cam_up : NIFF_NONE;
            look[NIFFI_LOOK_CAM_AT] = cam_at != id ? cam_at : NIFF_NONE;
            in->billboard[id] = NIFFI_BILLBOARD_CAMERA;
        } else {
            char path[64];
            snprintf(path, sizeof path, "ObjList.obj[%u]", (unsigned)id);
            niffi_pose_warn(p, NIFF_E_REF_CAM, path,
                            "billboard \"%s\" has no object to face (no look-at Obj and no "
                            "camera eye Obj); it keeps its own rotation",
                            niff_node_name(f, id));
        }
    }
}

/* ------------------------------------------------------------------- IK */

/* The chains the solver handles: ChainRoot -> Joint0 -> Joint1 -> Effector
 * with Joint0 linking no Effector and Joint1 no further Joint, each the
 * parent of the next. Other shapes run forward, with a warning. */
static void find_chains(niff_pose *p)
{
    const niff_file *f = p->file;
    struct niffi_pose *in = p->internal_;
    const uint32_t *base = in->base;
    for (uint32_t i = 0; i < p->node_num; i++) in->chain_of[i] = NIFF_NONE;
    for (uint32_t i = 0; i < f->chain_root_list.chain_root_num; i++) {
        const niff_chain_root *r = &f->chain_root_list.chain_root[i];
        niffi_chain *c = &in->chain[i];
        char path[64];
        memset(c, 0, sizeof *c);
        c->root = base[NIFFI_KIND_CHAIN_ROOT] + i;
        c->joint0 = c->joint1 = c->effector = NIFF_NONE;
        snprintf(path, sizeof path, "ChainRootList.chain_root[%u]", (unsigned)i);
        if (r->joint_index >= f->joint_list.joint_num) continue;
        const niff_joint *j0 = &f->joint_list.joint[r->joint_index];
        if (j0->joint_index < f->joint_list.joint_num && j0->effector_index == NIFF_NONE) {
            const niff_joint *j1 = &f->joint_list.joint[j0->joint_index];
            if (j1->effector_index < f->effector_list.effector_num &&
                j1->joint_index == NIFF_NONE && j0->joint_index != r->joint_index) {
                c->joint0 = base[NIFFI_KIND_JOINT] + r->joint_index;
                c->joint1 = base[NIFFI_KIND_JOINT] + j0->joint_index;
                c->effector = base[NIFFI_KIND_EFFECTOR] + j1->effector_index;
                c->flip = (j1->joint_type & NIFF2_JOINT_DOWN) != 0;
                if (p->parent[c->joint0] == c->root && p->parent[c->joint1] == c->joint0 &&
                    p->parent[c->effector] == c->joint1) {
                    in->chain_of[c->joint0] = in->chain_of[c->joint1] = i;
                    in->chain_of[c->effector] = i;
                    continue;
                }
            }
        }
        c->joint0 = c->joint1 = c->effector = NIFF_NONE;
        niffi_pose_warn(p, NIFF_E_JOINT_LINK, path,
                        "IK chain \"%s\" is not ChainRoot -> Joint -> Joint -> Effector; "
                        "evaluated forward from the Joints' animation",
                        niff_node_name(f, base[NIFFI_KIND_CHAIN_ROOT] + i));
    }
}

static void check_rot_orders(niff_pose *p)
{
    const niff_file *f = p->file;
    for (uint32_t g = 0; g < f->anim_list.anim_group_num; g++) {
        uint32_t order = f->anim_list.anim_group[g].anim_rot_mtx_order;
        if (!niffi_rot_order_ok(order)) {
            char path[64];
            snprintf(path, sizeof path, "AnimList.anim_group[%u].anim_rot_mtx_order", (unsigned)g);
            niffi_pose_warn(p, NIFF_E_KIND, path, "0x%08x is no ANIM_ROT_ORDER_*; using XYZ",
                            (unsigned)order);
        }
    }
}

/* ---------------------------------------------------------------- order */

uint32_t niffi_pose_dep(const niff_pose *p, uint32_t n, int d)
{
    const struct niffi_pose *in = p->internal_;
    if (d == NIFFI_DEP_PARENT) return p->parent[n];
    if (d < NIFFI_DEP_LOOK) return in->target[n][d - NIFFI_DEP_TARGET];
    if (d < NIFFI_DEP_GOAL) return in->look[n][d - NIFFI_DEP_LOOK];
    /* the IK goal: Joint0 of a chain needs the Effector's POSITION target */
    if (in->chain_of[n] != NIFF_NONE && in->chain[in->chain_of[n]].joint0 == n)
        return in->target[in->chain[in->chain_of[n]].effector][NIFFI_C_POSITION];
    return NIFF_NONE;
}

static const char *dep_word(int d)
{
    if (d == NIFFI_DEP_PARENT) return "parent link";
    if (d < NIFFI_DEP_LOOK) return constraint_word[d - NIFFI_DEP_TARGET];
    if (d < NIFFI_DEP_GOAL) return "billboard target";
    return "IK goal (the Effector's position constraint)";
}

/* Drops dependency d of node n (it closes a cycle). */
static void break_dep(niff_pose *p, uint32_t n, int d)
{
    struct niffi_pose *in = p->internal_;
    niffi_pose_warn(p, NIFF_E_OBJ_CYCLE, "", "%s \"%s\": %s closes a cycle; ignored",
                    niff_node_kind_name(p->file, n), niff_node_name(p->file, n), dep_word(d));
    if (d == NIFFI_DEP_PARENT) {
        p->parent[n] = NIFF_NONE;
    } else if (d < NIFFI_DEP_LOOK) {
        in->target[n][d - NIFFI_DEP_TARGET] = NIFF_NONE;
    } else if (d < NIFFI_DEP_GOAL) {
        for (int k = 0; k < NIFFI_LOOK_NUM; k++) in->look[n][k] = NIFF_NONE;
        in->billboard[n] = NIFFI_BILLBOARD_NONE;
    } else {
        in->target[in->chain[in->chain_of[n]].effector][NIFFI_C_POSITION] = NIFF_NONE;
    }
}

/* Depth-first order in which every node comes after its dependencies; a
 * dependency that closes a cycle is dropped. */
static int build_order(niff_pose *p)
{
    struct frame {
        uint32_t node;
        int next;
    } * stack;
    unsigned char *state; /* 0 new, 1 on the stack, 2 placed */
    uint32_t n = p->node_num, placed = 0;
    size_t bytes;
    if (!niffi_mul_size(n ? n : 1, sizeof *stack, &bytes)) return 0;
    stack = niffi_arena_alloc(p->internal_->arena, bytes);
    state = niffi_arena_alloc(p->internal_->arena, n ? n : 1);
    if (!stack || !state) return 0;
    for (uint32_t s = 0; s < n; s++) {
        uint32_t top = 0;
        if (state[s]) continue;
        state[s] = 1;
        stack[top].node = s;
        stack[top++].next = 0;
        while (top) {
            struct frame *fr = &stack[top - 1];
            if (fr->next < NIFFI_DEP_NUM) {
                int d = fr->next++;
                uint32_t t = niffi_pose_dep(p, fr->node, d);
                if (t == NIFF_NONE || t >= n || state[t] == 2) continue;
                if (state[t] == 1) {
                    break_dep(p, fr->node, d);
                    continue;
                }
                state[t] = 1;
                stack[top].node = t;
                stack[top++].next = 0;
            } else {
                state[fr->node] = 2;
                p->internal_->order[placed++] = fr->node;
                top--;
            }
        }
    }
    return 1;
}

/* A chain whose links lost a parent to a cycle runs forward. */
static void recheck_chains(niff_pose *p)
{
    struct niffi_pose *in = p->internal_;
    for (uint32_t i = 0; i < p->file->chain_root_list.chain_root_num; i++) {
        niffi_chain *c = &in->chain[i];
        if (c->joint0 == NIFF_NONE) continue;
        if (p->parent[c->joint0] == c->root && p->parent[c->joint1] == c->joint0 &&
            p->parent[c->effector] == c->joint1)
            continue;
        in->chain_of[c->joint0] = in->chain_of[c->joint1] = in->chain_of[c->effector] = NIFF_NONE;
        niffi_pose_warn(p, NIFF_E_JOINT_LINK, "",
                        "IK chain \"%s\" lost a link to a cycle; evaluated forward",
                        niff_node_name(p->file, c->root));
        c->joint0 = c->joint1 = c->effector = NIFF_NONE;
    }
}

int niffi_pose_link(niff_pose *p)
{
    build_parents(p);
    find_constraints(p);
    find_chains(p);
    find_billboards(p);
    check_rot_orders(p);
    if (!build_order(p)) return 0;
    recheck_chains(p);
    return 1;
}
