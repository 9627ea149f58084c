/* Node transforms (include/niff/eval.h, docs/eval.md): the node numbering,
 * the hierarchy, sampling AnimGroups at a time (NIFF 1.0 STATIC / FULL / KEY
 * Anims and the NIFF 2.0 channels), and world matrices with constraints and
 * 2-bone IK (the solver itself is in ik.c).
 *
 * Not a hot path: a pose is updated once per frame for a few dozen nodes,
 * so clarity wins over speed; niff_pose_update still allocates nothing. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "niff/eval.h"

#include "eval/mat.h"
#include "util/arena.h"

/* NIFF 1.0 KEY interpolation (spec §3.14). */
#define INTERPOLATION_STATIC  0u
#define INTERPOLATION_LINEAR  1u
#define INTERPOLATION_SLOWIN  2u
#define INTERPOLATION_SLOWOUT 4u
#define INTERPOLATION_SLOW    6u
/* NIFF 2.0 channel interpolation. */
#define NIFF2_INTERPOLATION_TYPE_CONST   0u
#define NIFF2_INTERPOLATION_TYPE_FULL    1u
#define NIFF2_INTERPOLATION_TYPE_LINEAR  2u
#define NIFF2_INTERPOLATION_TYPE_HERMITE 3u
/* AnimGroup anim_type. */
#define ANIM_TYPE_STATIC        0u
#define ANIM_TYPE_FULL          2u
#define ANIM_TYPE_KEY           3u
#define ANIM_TYPE_BILLBOARD_OBJ 4u
/* Joint joint_type flag (spec §4.8). */
#define JOINT_DOWN 0x10000u

/* The four node lists, in node-id order. */
enum { KIND_OBJ, KIND_CHAIN_ROOT, KIND_JOINT, KIND_EFFECTOR, KIND_NUM };
static const uint32_t kind_tag[KIND_NUM] = {NIFF_TAG_OBJ_LIST, NIFF_TAG_CHAIN_ROOT_LIST,
                                            NIFF_TAG_JOINT_LIST, NIFF_TAG_EFFECTOR_LIST};
static const char *const kind_word[KIND_NUM] = {"obj", "chain_root", "joint", "effector"};

/* A 2-bone chain: ChainRoot -> Joint0 -> Joint1 -> Effector (node ids). */
typedef struct ik_chain {
    uint32_t root, joint0, joint1, effector;
} ik_chain;

/* Constraint targets of one node (node ids, NIFF_NONE when unused). */
typedef struct node_constraint {
    uint32_t orientation, position;
} node_constraint;

struct niffi_pose {
    niffi_arena *arena;
    uint32_t base[KIND_NUM + 1]; /* first id of each kind; base[KIND_NUM] = node_num */
    uint32_t *anim;              /* AnimGroup of each node, or NIFF_NONE */
    uint32_t *order;             /* evaluation order: parents and constraint targets first */
    niffi_mat34 *inherit;        /* world matrix without unique scale: what children inherit */
    node_constraint *constraint;
    /* IK: chain of each ChainRoot (joint0 = NIFF_NONE when not a 2-bone
     * chain), and for each Joint the local matrix the solver gave it */
    ik_chain *chain; /* chain_root_num */
    niffi_mat34 *ik_local;
    unsigned char *ik_solved;
    /* effector of which chain (index into chain), NIFF_NONE if none */
    uint32_t *effector_chain;
};

/* ------------------------------------------------------------------ nodes */

static uint32_t list_num(const niff_file *f, int kind)
{
    switch (kind) {
    case KIND_OBJ: return f->obj_list.obj_num;
    case KIND_CHAIN_ROOT: return f->chain_root_list.chain_root_num;
    case KIND_JOINT: return f->joint_list.joint_num;
    default: return f->effector_list.effector_num;
    }
}

/* Kind (KIND_*) and index of a node id; -1 when out of range. */
static int split_id(const niff_file *f, uint32_t node, uint32_t *index)
{
    uint32_t base = 0;
    *index = 0;
    for (int k = 0; k < KIND_NUM; k++) {
        uint32_t n = list_num(f, k);
        if (node - base < n) {
            *index = node - base;
            return k;
        }
        base += n;
    }
    return -1;
}

uint32_t niff_node_num(const niff_file *f)
{
    uint32_t n = 0;
    for (int k = 0; k < KIND_NUM; k++) n += list_num(f, k);
    return n;
}

uint32_t niff_node_id(const niff_file *f, uint32_t kind, uint32_t index)
{
    uint32_t base = 0;
    for (int k = 0; k < KIND_NUM; k++) {
        uint32_t n = list_num(f, k);
        if (kind == kind_tag[k]) return index < n ? base + index : NIFF_NONE;
        base += n;
    }
    return NIFF_NONE;
}

uint32_t niff_node_kind(const niff_file *f, uint32_t node, uint32_t *index)
{
    uint32_t i = 0;
    int k = split_id(f, node, &i);
    if (index) *index = i;
    return k < 0 ? NIFF_NONE : kind_tag[k];
}

const char *niff_node_kind_name(const niff_file *f, uint32_t node)
{
    uint32_t i;
    int k = split_id(f, node, &i);
    return k < 0 ? "" : kind_word[k];
}

static uint32_t node_name_index(const niff_file *f, int kind, uint32_t i)
{
    switch (kind) {
    case KIND_OBJ: return f->obj_list.obj[i].obj_name_index;
    case KIND_CHAIN_ROOT: return f->chain_root_list.chain_root[i].chain_root_name_index;
    case KIND_JOINT: return f->joint_list.joint[i].joint_name_index;
    default: return f->effector_list.effector[i].effector_name_index;
    }
}

const char *niff_node_name(const niff_file *f, uint32_t node)
{
    uint32_t i, name;
    int k = split_id(f, node, &i);
    if (k < 0) return "";
    name = node_name_index(f, k, i);
    if (name >= f->name_list.name_num || !f->name_list.name[name].name) return "";
    return f->name_list.name[name].name;
}

uint32_t niff_node_find(const niff_file *f, const char *spec)
{
    uint32_t n = niff_node_num(f);
    if (!spec) return NIFF_NONE;
    for (int k = 0; k < KIND_NUM; k++) {
        size_t len = strlen(kind_word[k]);
        if (strncmp(spec, kind_word[k], len) == 0 && spec[len] == ':') {
            const char *p = spec + len + 1;
            uint32_t v = 0;
            if (*p == '\0') break;
            for (; *p; p++) {
                if (*p < '0' || *p > '9' || v > (UINT32_MAX - 9u) / 10u) return NIFF_NONE;
                v = v * 10u + (uint32_t)(*p - '0');
            }
            return niff_node_id(f, kind_tag[k], v);
        }
    }
    for (uint32_t id = 0; id < n; id++)
        if (strcmp(niff_node_name(f, id), spec) == 0) return id;
    return NIFF_NONE;
}

/* --------------------------------------------------------------- warnings */

#if defined(__GNUC__) || defined(__clang__)
__attribute__((format(printf, 4, 5)))
#endif
static void
warn(niff_pose *p, niff_code code, const char *path, const char *fmt, ...)
{
    niff_error *w;
    va_list ap;
    p->warning_count++;
    if (p->warning_num >= NIFF_POSE_WARNING_MAX) return;
    w = &p->warning[p->warning_num++];
    memset(w, 0, sizeof *w);
    w->code = code;
    w->severity = NIFF_SEVERITY_WARNING; /* the pose goes on without the bad link */
    snprintf(w->path, sizeof w->path, "%s", path);
    va_start(ap, fmt);
    vsnprintf(w->message, sizeof w->message, fmt, ap);
    va_end(ap);
}

/* -------------------------------------------------------------- hierarchy */

static void set_parent(niff_pose *p, uint32_t child, uint32_t parent, const char *how)
{
    if (child >= p->node_num || parent >= p->node_num) return;
    if (child == parent) {
        warn(p, NIFF_E_OBJ_CYCLE, "", "%s:%s links itself (%s); ignored",
             niff_node_kind_name(p->file, child), niff_node_name(p->file, child), how);
        return;
    }
    if (p->parent[child] == NIFF_NONE) {
        p->parent[child] = parent;
    } else if (p->parent[child] != parent) {
        warn(p, NIFF_E_OBJ_MULTI_PARENT, "",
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
                set_parent(p, base[KIND_CHAIN_ROOT] + o->obj_chain_root_link[k], i,
                           "obj_chain_root_link");
    }
    for (i = 0; i < f->chain_root_list.chain_root_num; i++) {
        const niff_chain_root *r = &f->chain_root_list.chain_root[i];
        if (r->joint_index < f->joint_list.joint_num)
            set_parent(p, base[KIND_JOINT] + r->joint_index, base[KIND_CHAIN_ROOT] + i,
                       "joint_index");
    }
    for (i = 0; i < f->joint_list.joint_num; i++) {
        const niff_joint *j = &f->joint_list.joint[i];
        if (j->joint_index < f->joint_list.joint_num)
            set_parent(p, base[KIND_JOINT] + j->joint_index, base[KIND_JOINT] + i, "joint_index");
        if (j->effector_index < f->effector_list.effector_num)
            set_parent(p, base[KIND_EFFECTOR] + j->effector_index, base[KIND_JOINT] + i,
                       "effector_index");
    }
    for (i = 0; i < f->chain_root_list.chain_root_num; i++) {
        const niff_chain_root *r = &f->chain_root_list.chain_root[i];
        hang_objs(p, base[KIND_CHAIN_ROOT] + i, r->obj_index, r->obj_num);
    }
    for (i = 0; i < f->joint_list.joint_num; i++) {
        const niff_joint *j = &f->joint_list.joint[i];
        hang_objs(p, base[KIND_JOINT] + i, j->obj_index, j->obj_num);
    }
    for (i = 0; i < f->effector_list.effector_num; i++) {
        const niff_effector *e = &f->effector_list.effector[i];
        hang_objs(p, base[KIND_EFFECTOR] + i, e->obj_index, e->obj_num);
    }
    for (i = 0; i < f->obj_list.obj_num; i++) {
        uint32_t link = f->obj_list.obj[i].obj_parent_link;
        if (p->parent[i] == NIFF_NONE && link < f->obj_list.obj_num && link != i)
            p->parent[i] = link;
    }
}

/* Dependency d of node (0: parent, 1: orientation target, 2: position target). */
static uint32_t dep(const niff_pose *p, uint32_t node, int d)
{
    const node_constraint *c = &p->internal_->constraint[node];
    return d == 0 ? p->parent[node] : d == 1 ? c->orientation : c->position;
}

static void break_dep(niff_pose *p, uint32_t node, int d)
{
    static const char *const what[3] = {"parent link", "orientation constraint",
                                        "position constraint"};
    warn(p, NIFF_E_OBJ_CYCLE, "", "%s \"%s\": %s closes a cycle; ignored",
         niff_node_kind_name(p->file, node), niff_node_name(p->file, node), what[d]);
    if (d == 0)
        p->parent[node] = NIFF_NONE;
    else if (d == 1)
        p->internal_->constraint[node].orientation = NIFF_NONE;
    else
        p->internal_->constraint[node].position = NIFF_NONE;
}

/* Depth-first order in which every node comes after its parent and its
 * constraint targets; a dependency that closes a cycle is dropped. */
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
            if (fr->next < 3) {
                int d = fr->next++;
                uint32_t t = dep(p, fr->node, d);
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

/* ---------------------------------------------------------- animation data */

static uint32_t node_anim(const niff_file *f, int kind, uint32_t i)
{
    switch (kind) {
    case KIND_OBJ: return f->obj_list.obj[i].obj_anim_link;
    case KIND_CHAIN_ROOT: return f->chain_root_list.chain_root[i].anim_index;
    case KIND_JOINT: return f->joint_list.joint[i].anim_index;
    default: return f->effector_list.effector[i].anim_index;
    }
}

static int valid_rot_order(uint32_t order)
{
    return order == NIFF_ANIM_ROT_ORDER_XYZ || order == NIFF_ANIM_ROT_ORDER_XZY ||
           order == NIFF_ANIM_ROT_ORDER_YXZ || order == NIFF_ANIM_ROT_ORDER_YZX ||
           order == NIFF_ANIM_ROT_ORDER_ZXY || order == NIFF_ANIM_ROT_ORDER_ZYX;
}

static void local_identity(niff_local_transform *l)
{
    memset(l, 0, sizeof *l);
    l->anim_rot_mtx_order = NIFF_ANIM_ROT_ORDER_XYZ;
    for (int k = 0; k < 3; k++) {
        l->rotate_matrix[k][k] = 1.0f;
        l->scale[k] = 1.0f;
        l->unique_scale[k] = 1.0f;
    }
}

/* The ten floats of an Anim: translate, rotate, scale. */
typedef struct trs {
    float t[3], r[3], s[3];
} trs;

static trs anim_trs(const niff_anim *a)
{
    trs v = {{a->translate_x, a->translate_y, a->translate_z},
             {a->rotate_axis_x, a->rotate_axis_y, a->rotate_axis_z},
             {a->scale_x, a->scale_y, a->scale_z}};
    return v;
}

static trs trs_lerp(const trs *a, const trs *b, float u)
{
    trs v;
    for (int k = 0; k < 3; k++) {
        v.t[k] = a->t[k] + (b->t[k] - a->t[k]) * u;
        v.r[k] = a->r[k] + (b->r[k] - a->r[k]) * u;
        v.s[k] = a->s[k] + (b->s[k] - a->s[k]) * u;
    }
    return v;
}

/* NIFF 1.0 KEY easing of the fraction u of a segment (docs/decisions.md):
 * cubic Hermite curves from 0 to 1 with end slopes 0 (slow) or 1 (as
 * linear): SLOWIN starts slowly, SLOWOUT ends slowly, SLOW does both. */
static float key_ease(uint32_t interpolation_type, float u)
{
    switch (interpolation_type) {
    case INTERPOLATION_STATIC: return 0.0f;
    case INTERPOLATION_SLOWIN: return u * u * (2.0f - u);
    case INTERPOLATION_SLOWOUT: return u * (1.0f + u - u * u);
    case INTERPOLATION_SLOW: return u * u * (3.0f - 2.0f * u);
    default: return u; /* LINEAR, and unknown values */
    }
}

/* Segment of `frame` among n keys key(0..n-1), ascending: i with
 * key(i) <= frame < key(i+1) and u in [0, 1); u = 0 before the first key,
 * i = n-1 (u = 0) at or after the last. */
typedef uint32_t (*key_at_fn)(const void *keys, uint32_t i);

static uint32_t find_segment(const void *keys, uint32_t n, key_at_fn key_at, float frame, float *u)
{
    uint32_t i = 0;
    *u = 0.0f;
    if (n == 0 || !(frame > (float)key_at(keys, 0))) return 0;
    while (i + 1 < n && (float)key_at(keys, i + 1) <= frame) i++;
    if (i + 1 < n) {
        float k0 = (float)key_at(keys, i), k1 = (float)key_at(keys, i + 1);
        if (k1 > k0) *u = (frame - k0) / (k1 - k0);
    }
    return i;
}

static uint32_t anim_key_at(const void *keys, uint32_t i)
{
    return ((const niff_anim *)keys)[i].key;
}

/* NIFF 1.0 Anims of a group at `frame` (spec §3.14). */
static trs sample_anims(const niff_anim_group *g, float frame)
{
    uint32_t type = g->anim_type, n = g->anim_num;
    trs a = anim_trs(&g->anim[0]);
    if (type != ANIM_TYPE_KEY && type != ANIM_TYPE_FULL) {
        /* STATIC, CONST, or an unknown type: classify by the tags */
        if (g->anim[0].anim_tag == NIFF_TAG_ANIM_KEY)
            type = ANIM_TYPE_KEY;
        else if (g->anim[0].anim_tag == NIFF_TAG_ANIM_FULL && n > 1)
            type = ANIM_TYPE_FULL;
    }
    if (type == ANIM_TYPE_FULL) {
        /* one Anim per frame, frames 0 .. n-1; linear between frames */
        float fl;
        uint32_t i;
        if (!(frame > 0.0f)) return a;
        if (frame >= (float)(n - 1)) return anim_trs(&g->anim[n - 1]);
        fl = floorf(frame);
        i = (uint32_t)fl;
        a = anim_trs(&g->anim[i]);
        trs b = anim_trs(&g->anim[i + 1]);
        return trs_lerp(&a, &b, frame - fl);
    }
    if (type == ANIM_TYPE_KEY) {
        float u;
        uint32_t i = find_segment(g->anim, n, anim_key_at, frame, &u);
        a = anim_trs(&g->anim[i]);
        if (u > 0.0f) {
            trs b = anim_trs(&g->anim[i + 1]);
            return trs_lerp(&a, &b, key_ease(g->anim[i].interpolation_type, u));
        }
    }
    return a;
}

/* NIFF 2.0 channel keys, unpacked: interpolation, key, up to 6 values and
 * their differentials. */
typedef struct chan_key {
    uint32_t interpolation_type, key;
    float v[6], d[6];
} chan_key;

typedef void (*chan_get_fn)(const void *keys, uint32_t i, chan_key *out);

static void get_rotate(const void *keys, uint32_t i, chan_key *o)
{
    const niff_rotate_key *k = (const niff_rotate_key *)keys + i;
    o->interpolation_type = k->interpolation_type;
    o->key = k->key;
    o->v[0] = k->rotate_angle;
    o->d[0] = k->differential_rotate_angle;
}

static void get_translation(const void *keys, uint32_t i, chan_key *o)
{
    const niff_translation_key *k = (const niff_translation_key *)keys + i;
    o->interpolation_type = k->interpolation_type;
    o->key = k->key;
    o->v[0] = k->translate_x, o->v[1] = k->translate_y, o->v[2] = k->translate_z;
    o->d[0] = k->differential_translate_x, o->d[1] = k->differential_translate_y;
    o->d[2] = k->differential_translate_z;
}

static void get_scale(const void *keys, uint32_t i, chan_key *o)
{
    const niff_scale_key *k = (const niff_scale_key *)keys + i;
    o->interpolation_type = k->interpolation_type;
    o->key = k->key;
    o->v[0] = k->scale_x, o->v[1] = k->scale_y, o->v[2] = k->scale_z;
    o->d[0] = k->differential_scale_x, o->d[1] = k->differential_scale_y;
    o->d[2] = k->differential_scale_z;
}

static void get_rotate_axis(const void *keys, uint32_t i, chan_key *o)
{
    const niff_rotate_axis_key *k = (const niff_rotate_axis_key *)keys + i;
    o->interpolation_type = k->interpolation_type;
    o->key = k->key;
    o->v[0] = k->axis_x, o->v[1] = k->axis_y, o->v[2] = k->axis_z, o->v[3] = k->rotation_angle;
    o->d[0] = k->differential_axis_x, o->d[1] = k->differential_axis_y;
    o->d[2] = k->differential_axis_z, o->d[3] = k->differential_rotation_angle;
}

static void get_orientation_xy(const void *keys, uint32_t i, chan_key *o)
{
    const niff_orientation_xy_key *k = (const niff_orientation_xy_key *)keys + i;
    o->interpolation_type = k->interpolation_type;
    o->key = k->key;
    o->v[0] = k->x_axis_x, o->v[1] = k->x_axis_y, o->v[2] = k->x_axis_z;
    o->v[3] = k->y_axis_x, o->v[4] = k->y_axis_y, o->v[5] = k->y_axis_z;
    o->d[0] = k->differential_x_axis_x, o->d[1] = k->differential_x_axis_y;
    o->d[2] = k->differential_x_axis_z, o->d[3] = k->differential_y_axis_x;
    o->d[4] = k->differential_y_axis_y, o->d[5] = k->differential_y_axis_z;
}

/* A channel at `frame`: the segment's interpolation is its first key's.
 * CONST holds; FULL (a key every frame) and LINEAR blend linearly; HERMITE
 * is the cubic Hermite curve with the keys' differentials as slopes per
 * frame (docs/eval.md). Before the first key: the first value; at or after
 * the last: the last value. */
static void sample_channel(const void *keys, uint32_t n, chan_get_fn get, int dim, float frame,
                           float *out)
{
    chan_key k0, k1;
    uint32_t i = 0;
    memset(&k0, 0, sizeof k0);
    memset(&k1, 0, sizeof k1);
    get(keys, 0, &k0);
    if (frame > (float)k0.key) {
        while (i + 1 < n) {
            get(keys, i + 1, &k1);
            if ((float)k1.key > frame) break;
            i++;
            k0 = k1;
        }
    }
    if (i + 1 >= n || !(frame > (float)k0.key) || k1.key <= k0.key ||
        k0.interpolation_type == NIFF2_INTERPOLATION_TYPE_CONST) {
        for (int c = 0; c < dim; c++) out[c] = k0.v[c];
        return;
    }
    float span = (float)(k1.key - k0.key), u = (frame - (float)k0.key) / span;
    if (k0.interpolation_type == NIFF2_INTERPOLATION_TYPE_HERMITE) {
        float u2 = u * u, u3 = u2 * u;
        float h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2,
              h11 = u3 - u2;
        for (int c = 0; c < dim; c++)
            out[c] = h00 * k0.v[c] + h10 * span * k0.d[c] + h01 * k1.v[c] + h11 * span * k1.d[c];
        return;
    }
    for (int c = 0; c < dim; c++) out[c] = k0.v[c] + (k1.v[c] - k0.v[c]) * u;
}

static void normalise3(double v[3])
{
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (l > 0.0)
        for (int k = 0; k < 3; k++) v[k] /= l;
}

static void cross3(const double a[3], const double b[3], double o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

/* Rotation by angle (radians) about an axis; identity for a zero axis. */
static void axis_angle_matrix(const float v[4], float m[3][3])
{
    double a[3] = {v[0], v[1], v[2]}, c = cos((double)v[3]), s = sin((double)v[3]), t = 1.0 - c;
    double l = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    if (!(l > 0.0)) {
        for (int r = 0; r < 3; r++)
            for (int k = 0; k < 3; k++) m[r][k] = r == k ? 1.0f : 0.0f;
        return;
    }
    normalise3(a);
    m[0][0] = (float)(t * a[0] * a[0] + c);
    m[0][1] = (float)(t * a[0] * a[1] - s * a[2]);
    m[0][2] = (float)(t * a[0] * a[2] + s * a[1]);
    m[1][0] = (float)(t * a[0] * a[1] + s * a[2]);
    m[1][1] = (float)(t * a[1] * a[1] + c);
    m[1][2] = (float)(t * a[1] * a[2] - s * a[0]);
    m[2][0] = (float)(t * a[0] * a[2] - s * a[1]);
    m[2][1] = (float)(t * a[1] * a[2] + s * a[0]);
    m[2][2] = (float)(t * a[2] * a[2] + c);
}

/* OrientationXY: the node's X and Y axes; Y is made perpendicular to X
 * (Gram-Schmidt) and Z = X × Y. */
static void orientation_matrix(const float v[6], float m[3][3])
{
    double x[3] = {v[0], v[1], v[2]}, y[3] = {v[3], v[4], v[5]}, z[3], d;
    normalise3(x);
    d = x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
    for (int k = 0; k < 3; k++) y[k] -= d * x[k];
    normalise3(y);
    cross3(x, y, z);
    for (int r = 0; r < 3; r++) {
        m[r][0] = (float)x[r];
        m[r][1] = (float)y[r];
        m[r][2] = (float)z[r];
    }
}

static void mat3_mul(float o[3][3], float a[3][3],
                     float b[3][3]) /* no const: C11 arrays of arrays */
{
    float t[3][3];
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            t[r][c] = a[r][0] * b[0][c] + a[r][1] * b[1][c] + a[r][2] * b[2][c];
    memcpy(o, t, sizeof t);
}

static int chan_on(const niff_anim_group *g, uint32_t bit, uint32_t num)
{
    return (g->use_animation_channel & bit) && num > 0;
}

/* The local transform of AnimGroup g at `frame`, into l (docs/eval.md). */
static void sample_group(const niff_anim_group *g, float frame, niff_local_transform *l)
{
    local_identity(l);
    l->anim_rot_mtx_order = g->anim_rot_mtx_order;
    if (g->anim_num > 0 && g->anim_type != ANIM_TYPE_BILLBOARD_OBJ &&
        g->anim[0].anim_tag != NIFF_TAG_ANIM_BILLBOARD_OBJ) {
        trs a = sample_anims(g, frame);
        memcpy(l->translate, a.t, sizeof a.t);
        memcpy(l->rotate, a.r, sizeof a.r);
        memcpy(l->scale, a.s, sizeof a.s);
    }
    if (chan_on(g, NIFF2_ANIM_CHANNEL_ROTATE_X, g->rotate_x_num))
        sample_channel(g->rotate_x, g->rotate_x_num, get_rotate, 1, frame, &l->rotate[0]);
    if (chan_on(g, NIFF2_ANIM_CHANNEL_ROTATE_Y, g->rotate_y_num))
        sample_channel(g->rotate_y, g->rotate_y_num, get_rotate, 1, frame, &l->rotate[1]);
    if (chan_on(g, NIFF2_ANIM_CHANNEL_ROTATE_Z, g->rotate_z_num))
        sample_channel(g->rotate_z, g->rotate_z_num, get_rotate, 1, frame, &l->rotate[2]);
    if (chan_on(g, NIFF2_ANIM_CHANNEL_TRANSLATION, g->translation_num))
        sample_channel(g->translation, g->translation_num, get_translation, 3, frame, l->translate);
    if (chan_on(g, NIFF2_ANIM_CHANNEL_CLASSICAL_SCALE, g->classical_scale_num))
        sample_channel(g->classical_scale, g->classical_scale_num, get_scale, 3, frame, l->scale);
    if (chan_on(g, NIFF2_ANIM_CHANNEL_UNIQUE_SCALE, g->unique_scale_num))
        sample_channel(g->unique_scale, g->unique_scale_num, get_scale, 3, frame, l->unique_scale);
    /* rotate_matrix = R_orientation_xy · R_rotate_axis (docs/eval.md) */
    if (chan_on(g, NIFF2_ANIM_CHANNEL_ROTATE_AXIS, g->rotate_axis_num)) {
        float v[4], m[3][3];
        sample_channel(g->rotate_axis, g->rotate_axis_num, get_rotate_axis, 4, frame, v);
        axis_angle_matrix(v, m);
        mat3_mul(l->rotate_matrix, m, l->rotate_matrix);
    }
    if (chan_on(g, NIFF2_ANIM_CHANNEL_ORIENTATION_XY, g->orientation_xy_num)) {
        float v[6], m[3][3];
        sample_channel(g->orientation_xy, g->orientation_xy_num, get_orientation_xy, 6, frame, v);
        orientation_matrix(v, m);
        mat3_mul(l->rotate_matrix, m, l->rotate_matrix);
    }
}

/* --------------------------------------------------------------- matrices */

static void to_public(niff_mat34 *o, const niffi_mat34 *m)
{
    memcpy(o->m, m->m, sizeof o->m);
}

/* local = T · rotate_matrix · R(rotate, order) · S (no unique scale). An
 * order the format does not define counts as XYZ (warned at create). */
static void local_matrix(const niff_local_transform *l, niffi_mat34 *out)
{
    static const float zero[3] = {0, 0, 0};
    uint32_t order =
        valid_rot_order(l->anim_rot_mtx_order) ? l->anim_rot_mtx_order : NIFF_ANIM_ROT_ORDER_XYZ;
    niffi_mat34 rs;
    niffi_mat34_from_trs(&rs, zero, l->rotate, l->scale, order);
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++)
            out->m[r][c] = l->rotate_matrix[r][0] * rs.m[0][c] +
                           l->rotate_matrix[r][1] * rs.m[1][c] +
                           l->rotate_matrix[r][2] * rs.m[2][c];
        out->m[r][3] = l->translate[r];
    }
}

/* The rotation part of l alone: rotate_matrix · R(rotate, order). */
static void local_rotation(const niff_local_transform *l, niffi_mat34 *out)
{
    niff_local_transform r = *l;
    for (int k = 0; k < 3; k++) r.translate[k] = 0.0f, r.scale[k] = 1.0f;
    local_matrix(&r, out);
}

/* ---------------------------------------------------------------- create */

static void find_constraints(niff_pose *p)
{
    const niff_file *f = p->file;
    struct niffi_pose *in = p->internal_;
    for (uint32_t id = 0; id < p->node_num; id++) {
        node_constraint *c = &in->constraint[id];
        const niff_anim_group *g;
        c->orientation = c->position = NIFF_NONE;
        if (in->anim[id] >= f->anim_list.anim_group_num) continue;
        g = &f->anim_list.anim_group[in->anim[id]];
        if (g->use_animation_channel & NIFF2_ANIM_CHANNEL_ORIENTATION_CONSTRAINT)
            c->orientation = niff_node_id(f, g->kind_of_orientation_constraint_node,
                                          g->orientation_constraint_node);
        if (g->use_animation_channel & NIFF2_ANIM_CHANNEL_POSITION_CONSTRAINT)
            c->position =
                niff_node_id(f, g->kind_of_position_constraint_node, g->position_constraint_node);
        if (c->orientation == id) c->orientation = NIFF_NONE;
        if (c->position == id) c->position = NIFF_NONE;
    }
}

/* The chains the solver handles: ChainRoot -> Joint0 -> Joint1 -> Effector
 * with Joint0 linking no Effector and Joint1 linking no further Joint. */
static void find_chains(niff_pose *p)
{
    const niff_file *f = p->file;
    struct niffi_pose *in = p->internal_;
    const uint32_t *base = in->base;
    for (uint32_t i = 0; i < p->node_num; i++) in->effector_chain[i] = NIFF_NONE;
    for (uint32_t i = 0; i < f->chain_root_list.chain_root_num; i++) {
        const niff_chain_root *r = &f->chain_root_list.chain_root[i];
        ik_chain *c = &in->chain[i];
        char path[64];
        c->root = base[KIND_CHAIN_ROOT] + i;
        c->joint0 = c->joint1 = c->effector = NIFF_NONE;
        snprintf(path, sizeof path, "ChainRootList.chain_root[%u]", (unsigned)i);
        if (r->joint_index >= f->joint_list.joint_num) continue;
        const niff_joint *j0 = &f->joint_list.joint[r->joint_index];
        if (j0->joint_index < f->joint_list.joint_num && j0->effector_index == NIFF_NONE) {
            const niff_joint *j1 = &f->joint_list.joint[j0->joint_index];
            if (j1->effector_index < f->effector_list.effector_num &&
                j1->joint_index == NIFF_NONE && j0->joint_index != r->joint_index) {
                c->joint0 = base[KIND_JOINT] + r->joint_index;
                c->joint1 = base[KIND_JOINT] + j0->joint_index;
                c->effector = base[KIND_EFFECTOR] + j1->effector_index;
                if (p->parent[c->joint0] == c->root && p->parent[c->joint1] == c->joint0 &&
                    p->parent[c->effector] == c->joint1) {
                    in->effector_chain[c->effector] = i;
                    continue;
                }
            }
        }
        c->joint0 = c->joint1 = c->effector = NIFF_NONE;
        warn(p, NIFF_E_JOINT_LINK, path,
             "IK chain \"%s\" is not ChainRoot -> Joint -> Joint -> Effector; evaluated forward "
             "from the Joints' animation",
             niff_node_name(f, base[KIND_CHAIN_ROOT] + i));
    }
}

static void check_rot_orders(niff_pose *p)
{
    const niff_file *f = p->file;
    for (uint32_t g = 0; g < f->anim_list.anim_group_num; g++) {
        uint32_t order = f->anim_list.anim_group[g].anim_rot_mtx_order;
        if (!valid_rot_order(order)) {
            char path[64];
            snprintf(path, sizeof path, "AnimList.anim_group[%u].anim_rot_mtx_order", (unsigned)g);
            warn(p, NIFF_E_KIND, path, "0x%08x is no ANIM_ROT_ORDER_*; using XYZ", (unsigned)order);
        }
    }
}

#define POSE_ALLOC(ptr, count)                                                \
    do {                                                                      \
        size_t bytes_;                                                        \
        if (!niffi_mul_size((count) ? (count) : 1, sizeof *(ptr), &bytes_) || \
            !((ptr) = niffi_arena_alloc(in->arena, bytes_)))                  \
            goto oom;                                                         \
    } while (0)

niff_pose *niff_pose_create(const niff_file *f, const niff_pose_opts *opts, niff_error *err)
{
    niff_pose *p;
    struct niffi_pose *in;
    uint32_t n, chains;
    if (err) memset(err, 0, sizeof *err);
    if (!f) {
        if (err) {
            err->code = NIFF_E_INVALID_ARGUMENT;
            snprintf(err->message, sizeof err->message, "no file");
        }
        return NULL;
    }
    p = calloc(1, sizeof *p);
    in = calloc(1, sizeof *in);
    if (!p || !in || !(in->arena = niffi_arena_new(SIZE_MAX))) {
        free(p);
        free(in);
        goto oom_early;
    }
    p->internal_ = in;
    p->file = f;
    p->flags = opts ? opts->flags : 0;
    n = p->node_num = niff_node_num(f);
    for (int k = 0; k < KIND_NUM; k++) in->base[k + 1] = in->base[k] + list_num(f, k);
    chains = f->chain_root_list.chain_root_num;
    POSE_ALLOC(p->local, n);
    POSE_ALLOC(p->override_mask, n);
    POSE_ALLOC(p->parent, n);
    POSE_ALLOC(p->world, n);
    POSE_ALLOC(in->anim, n);
    POSE_ALLOC(in->order, n);
    POSE_ALLOC(in->inherit, n);
    POSE_ALLOC(in->constraint, n);
    POSE_ALLOC(in->chain, chains);
    POSE_ALLOC(in->ik_local, n);
    POSE_ALLOC(in->ik_solved, n);
    POSE_ALLOC(in->effector_chain, n);
    for (uint32_t id = 0; id < n; id++) {
        uint32_t i;
        int k = split_id(f, id, &i);
        in->anim[id] = node_anim(f, k, i);
        if (in->anim[id] >= f->anim_list.anim_group_num) in->anim[id] = NIFF_NONE;
    }
    build_parents(p);
    find_constraints(p);
    if (!build_order(p)) goto oom;
    find_chains(p);
    check_rot_orders(p);
    niff_pose_set_time(p, 0.0f);
    niff_pose_update(p);
    return p;
oom:
    niff_pose_free(p);
oom_early:
    if (err) {
        err->code = NIFF_E_OUT_OF_MEMORY;
        err->severity = NIFF_SEVERITY_ERROR;
        snprintf(err->message, sizeof err->message, "out of memory building the pose");
    }
    return NULL;
}

void niff_pose_free(niff_pose *p)
{
    if (!p) return;
    if (p->internal_) niffi_arena_free(p->internal_->arena);
    free(p->internal_);
    free(p);
}

/* ------------------------------------------------------------ sampling */

void niff_pose_set_time(niff_pose *p, float frame)
{
    const niff_file *f = p->file;
    p->time = frame;
    for (uint32_t id = 0; id < p->node_num; id++) {
        niff_local_transform l, *dst = &p->local[id];
        uint32_t mask = p->override_mask[id], g = p->internal_->anim[id];
        if (g == NIFF_NONE)
            local_identity(&l);
        else
            sample_group(&f->anim_list.anim_group[g], frame, &l);
        if (mask & NIFF_POSE_OVERRIDE_TRANSLATE)
            memcpy(l.translate, dst->translate, sizeof l.translate);
        if (mask & NIFF_POSE_OVERRIDE_ROTATE) {
            memcpy(l.rotate, dst->rotate, sizeof l.rotate);
            memcpy(l.rotate_matrix, dst->rotate_matrix, sizeof l.rotate_matrix);
        }
        if (mask & NIFF_POSE_OVERRIDE_SCALE) {
            memcpy(l.scale, dst->scale, sizeof l.scale);
            memcpy(l.unique_scale, dst->unique_scale, sizeof l.unique_scale);
        }
        *dst = l;
    }
}

void niff_pose_set_translate(niff_pose *p, uint32_t node, const float translate[3])
{
    if (node >= p->node_num) return;
    memcpy(p->local[node].translate, translate, sizeof p->local[node].translate);
    p->override_mask[node] |= NIFF_POSE_OVERRIDE_TRANSLATE;
}

void niff_pose_set_rotate(niff_pose *p, uint32_t node, const float radians[3])
{
    niff_local_transform *l;
    if (node >= p->node_num) return;
    l = &p->local[node];
    memcpy(l->rotate, radians, sizeof l->rotate);
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) l->rotate_matrix[r][c] = r == c ? 1.0f : 0.0f;
    p->override_mask[node] |= NIFF_POSE_OVERRIDE_ROTATE;
}

void niff_pose_set_scale(niff_pose *p, uint32_t node, const float scale[3])
{
    niff_local_transform *l;
    if (node >= p->node_num) return;
    l = &p->local[node];
    memcpy(l->scale, scale, sizeof l->scale);
    for (int k = 0; k < 3; k++) l->unique_scale[k] = 1.0f;
    p->override_mask[node] |= NIFF_POSE_OVERRIDE_SCALE;
}

void niff_pose_clear_overrides(niff_pose *p)
{
    memset(p->override_mask, 0, (size_t)p->node_num * sizeof *p->override_mask);
}

/* ------------------------------------------------------------------ update */

/* Replaces the rotation of w (keeping the length of each of its columns)
 * by the rotation of target: columns normalised. */
static void copy_orientation(niffi_mat34 *w, const niffi_mat34 *target)
{
    for (int c = 0; c < 3; c++) {
        double tl = 0.0, wl = 0.0;
        for (int r = 0; r < 3; r++) {
            tl += (double)target->m[r][c] * (double)target->m[r][c];
            wl += (double)w->m[r][c] * (double)w->m[r][c];
        }
        tl = sqrt(tl);
        wl = sqrt(wl);
        if (!(tl > 0.0)) continue;
        for (int r = 0; r < 3; r++) w->m[r][c] = (float)((double)target->m[r][c] / tl * wl);
    }
}

/* Sign of Joint1's bend about the plane normal in its rest (animated)
 * rotation: the direction its X axis turns towards in Joint0's XY plane. A
 * straight rest pose falls back on the joint_type flag: DOWN bends
 * positive, UP negative (as in the one real file, docs/eval.md). */
static int bend_sign(const niff_pose *p, uint32_t joint1)
{
    niffi_mat34 r;
    uint32_t i;
    local_rotation(&p->local[joint1], &r);
    if (r.m[1][0] > 1e-6f) return 1;
    if (r.m[1][0] < -1e-6f) return -1;
    niff_node_kind(p->file, joint1, &i);
    return (p->file->joint_list.joint[i].joint_type & JOINT_DOWN) ? 1 : -1;
}

/* Solves chain c once its ChainRoot's world matrix is known: the local
 * matrices of Joint0 and Joint1 get the solver's rotations (translations and
 * scales stay the animated ones). The goal is the Effector's translation, in
 * world space. */
static void solve_chain(niff_pose *p, const ik_chain *c)
{
    struct niffi_pose *in = p->internal_;
    const niff_file *f = p->file;
    uint32_t j0i, j1i;
    niffi_mat34 inv, rot;
    float goal[3], local_goal[3], target[3], axis[3], rot0[3][3], angle1;
    niff_node_kind(f, c->joint0, &j0i);
    niff_node_kind(f, c->joint1, &j1i);
    const niff_joint *j0 = &f->joint_list.joint[j0i], *j1 = &f->joint_list.joint[j1i];
    const niff_local_transform *l0 = &p->local[c->joint0], *l1 = &p->local[c->joint1];
    if (!niffi_mat34_inverse(&inv, &in->inherit[c->root])) return;
    memcpy(goal, p->local[c->effector].translate, sizeof goal);
    niffi_mat34_point(&inv, goal, local_goal);
    for (int k = 0; k < 3; k++) target[k] = local_goal[k] - l0->translate[k];
    axis[0] = j0->resplane_axis_x, axis[1] = j0->resplane_axis_y, axis[2] = j0->resplane_axis_z;
    if (!(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2] > 0.0f))
        axis[0] = 0.0f, axis[1] = 0.0f, axis[2] = 1.0f;
    niff_ik_two_bone(target, axis, j0->joint_length, j1->joint_length, bend_sign(p, c->joint1),
                     rot0, &angle1);
    for (int r = 0; r < 3; r++) {
        for (int k = 0; k < 3; k++) in->ik_local[c->joint0].m[r][k] = rot0[r][k] * l0->scale[k];
        in->ik_local[c->joint0].m[r][3] = l0->translate[r];
    }
    niffi_mat34_rot_z(&rot, angle1);
    for (int r = 0; r < 3; r++) {
        for (int k = 0; k < 3; k++) in->ik_local[c->joint1].m[r][k] = rot.m[r][k] * l1->scale[k];
        in->ik_local[c->joint1].m[r][3] = l1->translate[r];
    }
    in->ik_solved[c->joint0] = in->ik_solved[c->joint1] = 1;
}

static int chain_is_solved(const niff_pose *p, const ik_chain *c)
{
    if (c->joint0 == NIFF_NONE || (p->flags & NIFF_POSE_NO_IK)) return 0;
    /* a caller's Joint rotation wins over the solver */
    return !((p->override_mask[c->joint0] | p->override_mask[c->joint1]) &
             NIFF_POSE_OVERRIDE_ROTATE);
}

/* The Effector of a chain sits at the end of Joint1's bone (its local +X
 * at joint_length) with Joint1's orientation and its own rotation and
 * scale; its translation is the IK goal, not an offset. */
static void effector_local(const niff_pose *p, uint32_t effector, niffi_mat34 *out)
{
    const ik_chain *c = &p->internal_->chain[p->internal_->effector_chain[effector]];
    niff_local_transform l = p->local[effector];
    uint32_t j1i;
    niff_node_kind(p->file, c->joint1, &j1i);
    l.translate[0] = p->file->joint_list.joint[j1i].joint_length;
    l.translate[1] = l.translate[2] = 0.0f;
    local_matrix(&l, out);
}

void niff_pose_update(niff_pose *p)
{
    struct niffi_pose *in = p->internal_;
    memset(in->ik_solved, 0, p->node_num);
    for (uint32_t k = 0; k < p->node_num; k++) {
        uint32_t id = in->order[k], parent = p->parent[id], i;
        const niff_local_transform *l = &p->local[id];
        const node_constraint *cn = &in->constraint[id];
        niffi_mat34 local, *w = &in->inherit[id];
        if (in->ik_solved[id])
            local = in->ik_local[id];
        else if (in->effector_chain[id] != NIFF_NONE)
            effector_local(p, id, &local);
        else
            local_matrix(l, &local);
        if (parent != NIFF_NONE)
            niffi_mat34_mul(w, &in->inherit[parent], &local);
        else
            *w = local;
        if (!(p->flags & NIFF_POSE_NO_CONSTRAINTS)) {
            if (cn->orientation != NIFF_NONE) copy_orientation(w, &in->inherit[cn->orientation]);
            if (cn->position != NIFF_NONE)
                for (int r = 0; r < 3; r++) w->m[r][3] = in->inherit[cn->position].m[r][3];
        }
        /* the geometry matrix: unique scale on top, not inherited */
        niffi_mat34 g = *w;
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++) g.m[r][c] *= l->unique_scale[c];
        to_public(&p->world[id], &g);
        if (niff_node_kind(p->file, id, &i) == NIFF_TAG_CHAIN_ROOT_LIST &&
            chain_is_solved(p, &in->chain[i]))
            solve_chain(p, &in->chain[i]);
    }
}
