/* The pose's internals, shared by the files that make it up (internal):
 *
 *   nodes.c       the flat node numbering and names (niff_node_*)
 *   anim.c        sampling an AnimGroup at a frame into a niff_local_transform
 *   hierarchy.c   parents, constraint / billboard / IK links, evaluation order
 *   xform.c       the runtime's transform state: local steps, constraints, billboards
 *   ik.c          the two-bone solver and the chain's plane rules
 *   pose.c        create, overrides, update (the public niff_pose_* calls)
 *
 * docs/eval.md states every rule and where it comes from. */
#ifndef NIFF_POSE_INTERNAL_H
#define NIFF_POSE_INTERNAL_H

#include <stdint.h>

#include "niff/eval.h"

#include "util/arena.h"
#include "util/error.h"

/* The four node lists, in node-id order. */
enum {
    NIFFI_KIND_OBJ,
    NIFFI_KIND_CHAIN_ROOT,
    NIFFI_KIND_JOINT,
    NIFFI_KIND_EFFECTOR,
    NIFFI_KIND_NUM
};

/* The seven NIFF 2.0 constraints, in the AnimGroup's field order. */
enum {
    NIFFI_C_ORIENTATION,
    NIFFI_C_DIRECTION,
    NIFFI_C_UPVECTOR,
    NIFFI_C_PREFERRED_AXIS,
    NIFFI_C_POSITION,
    NIFFI_C_UNIQUE_SCALE,
    NIFFI_C_CLASSICAL_SCALE,
    NIFFI_C_NUM
};

/* A billboard's targets (node ids, NIFF_NONE when unused): the point it
 * faces, the up object, and for a camera its look-at Obj. */
enum { NIFFI_LOOK_AT, NIFFI_LOOK_UP, NIFFI_LOOK_CAM_AT, NIFFI_LOOK_NUM };
/* niffi_pose.billboard: faces an Obj (up from itself to the up Obj), or a
 * camera's eye (up by the camera's up Obj, docs/eval.md "Billboards"). */
enum { NIFFI_BILLBOARD_NONE, NIFFI_BILLBOARD_OBJ, NIFFI_BILLBOARD_CAMERA };

/* Dependencies of a node in the evaluation order: its parent, its
 * constraint targets, its billboard targets, and for a chain's Joint0 the
 * Effector's POSITION target (the IK goal). */
enum {
    NIFFI_DEP_PARENT = 0,
    NIFFI_DEP_TARGET = 1,                            /* + NIFFI_C_* */
    NIFFI_DEP_LOOK = NIFFI_DEP_TARGET + NIFFI_C_NUM, /* + NIFFI_LOOK_* */
    NIFFI_DEP_GOAL = NIFFI_DEP_LOOK + NIFFI_LOOK_NUM,
    NIFFI_DEP_NUM
};

/* The runtime's transform state of a node (docs/eval.md, "Transform
 * state"), for column vectors: r holds the orientation O (its columns are
 * the node's unit axes in world space), a the same axes with classical
 * scale (SO), p the position, s the per-axis unique scale σ. The node's
 * geometry matrix is a·diag(s) with translation p. */
typedef struct niffi_m3 {
    double m[3][3];
} niffi_m3;

typedef struct niffi_xf {
    niffi_m3 r, a;
    double p[3], s[3];
} niffi_xf;

/* A two-bone chain ChainRoot -> Joint0 -> Joint1 -> Effector (node ids);
 * joint0 is NIFF_NONE when the ChainRoot's chain has another shape. */
typedef struct niffi_chain {
    uint32_t root, joint0, joint1, effector;
    int flip; /* the knee bends away from the plane's +Y (Joint1 NIFF2_JOINT_DOWN) */
    /* caller's overrides (niff_pose_set_ik_goal / _up), world space */
    int has_goal, has_up;
    double goal[3], up[3];
} niffi_chain;

/* An AnimGroup's key lists: the NIFF 1.0 Anims, then the NIFF 2.0 channels. */
enum {
    NIFFI_KEYS_ANIM,
    NIFFI_KEYS_ROTATE_X,
    NIFFI_KEYS_ROTATE_Y,
    NIFFI_KEYS_ROTATE_Z,
    NIFFI_KEYS_TRANSLATION,
    NIFFI_KEYS_CLASSICAL_SCALE,
    NIFFI_KEYS_UNIQUE_SCALE,
    NIFFI_KEYS_ROTATE_AXIS,
    NIFFI_KEYS_ORIENTATION_XY,
    NIFFI_KEYS_NUM
};

/* How many keys of each list, from the first, are in ascending order of
 * frame (the whole list in a well-made file): sampling finds a segment
 * among them by binary search (anim.c), after trying the one it found last
 * (cursor: that segment's end key) and the next. */
typedef struct niffi_key_order {
    uint32_t sorted[NIFFI_KEYS_NUM];
    uint32_t cursor[NIFFI_KEYS_NUM];
} niffi_key_order;

/* A node's local rotation as last computed, and what it was computed from:
 * an unchanged rotation is not recomputed (pose.c). */
typedef struct niffi_rot_memo {
    float rotate[3];
    float rotate_matrix[3][3];
    uint32_t order;
    niffi_m3 rot;
} niffi_rot_memo;

struct niffi_pose {
    niffi_arena *arena;
    niff_allocator allocator;          /* of the options: frees the pose itself */
    int oom;                           /* a warning could not be stored */
    uint32_t base[NIFFI_KIND_NUM + 1]; /* first id of each kind; [NUM] = node_num */
    uint32_t *anim;                    /* AnimGroup of each node, or NIFF_NONE */
    niffi_key_order *key_order;        /* per AnimGroup, read at creation */
    uint32_t *order;                   /* evaluation order: every node after its dependencies */
    niffi_xf *xf;                      /* the state of each node after update */
    uint32_t (*target)[NIFFI_C_NUM];   /* constraint targets (node ids or NIFF_NONE) */
    uint32_t (*look)[NIFFI_LOOK_NUM];  /* billboard targets; look[n][AT] NIFF_NONE: none */
    unsigned char *billboard;          /* NIFFI_BILLBOARD_* */
    niffi_chain *chain;                /* chain_root_num */
    uint32_t *chain_of;                /* per node: the chain it is Joint0/Joint1/Effector of */
    /* Work saved between calls (pose.c); every result is what the full
     * computation gives, bit for bit: */
    niff_local_transform *fixed; /* per AnimGroup: its local when no key list has two keys */
    unsigned char *is_fixed;     /* per AnimGroup: 1 when `fixed` applies */
    niffi_rot_memo *rot;         /* per node */
    unsigned char *rot_valid;    /* per node: rot holds a computed rotation */
    /* the last update: the locals and overrides it read, the nodes whose
     * state it changed, its flags; updated 0 before the first */
    niff_local_transform *seen_local;
    uint32_t *seen_mask;
    unsigned char *moved;
    unsigned char *always;          /* per node: computed at every update (IK nodes) */
    uint32_t (*dep)[NIFFI_DEP_NUM]; /* per node: its dependencies (niffi_pose_dep), */
    unsigned char *dep_num;         /* dep_num[n] of them */
    uint32_t seen_flags;
    int updated;
};

/* ---- nodes.c */
uint32_t niffi_list_num(const niff_file *f, int kind);
/* Kind (NIFFI_KIND_*) and index of a node id; -1 when out of range. */
int niffi_split_id(const niff_file *f, uint32_t node, uint32_t *index);
/* The AnimGroup index a node's list entry names (not range-checked). */
uint32_t niffi_node_anim(const niff_file *f, uint32_t node);

/* ---- pose.c: a warning in the pose (the pose goes on without the link) */
void niffi_pose_warn(niff_pose *p, niff_code code, const char *path, const char *fmt, ...)
    NIFFI_PRINTF(4, 5);

/* ---- anim.c */
/* NIFF 1.0 KEY Anim interpolation_type (spec §3.14) and AnimGroup anim_type. */
#define NIFFI_KEY_INTERP_STATIC  0u
#define NIFFI_KEY_INTERP_LINEAR  1u
#define NIFFI_KEY_INTERP_SLOWIN  2u
#define NIFFI_KEY_INTERP_SLOWOUT 4u
#define NIFFI_KEY_INTERP_SLOW    6u
#define NIFFI_ANIM_TYPE_STATIC   0u
#define NIFFI_ANIM_TYPE_FULL     2u
#define NIFFI_ANIM_TYPE_KEY      3u
void niffi_local_identity(niff_local_transform *l);
/* The local transform of AnimGroup g at `frame`; o from niffi_key_order_of,
 * its cursors updated (NULL: every key list scanned from its first key, the
 * same result). */
void niffi_sample_group(const niff_anim_group *g, niffi_key_order *o, float frame,
                        niff_local_transform *l);
void niffi_key_order_of(const niff_anim_group *g, niffi_key_order *o);
/* 1 when no key list of g has more than one key: its local transform is
 * the same at every frame. */
int niffi_group_is_fixed(const niff_anim_group *g);

/* The group's billboard Anim (BILLBOARD_OBJ type or tag), or NULL. */
const niff_anim *niffi_billboard_anim(const niff_anim_group *g);

/* ---- hierarchy.c: fills parent, target, look, billboard, chain, order;
 * returns 0 when out of memory. */
int niffi_pose_link(niff_pose *p);
/* Dependency d (NIFFI_DEP_*) of node n, NIFF_NONE when there is none. */
uint32_t niffi_pose_dep(const niff_pose *p, uint32_t n, int d);

/* ---- xform.c */
void niffi_xf_identity(niffi_xf *x);
/* The rotation of l, rotate_matrix · R(rotate, order), column form. */
void niffi_local_rotation(const niff_local_transform *l, niffi_m3 *out);
/* The node's own steps on the state inherited from its parent: Translate,
 * the rotations (rot: niffi_local_rotation of l), classical then unique
 * scale (with_translate 0: all but the translation). */
void niffi_xf_apply_local(niffi_xf *x, const niff_local_transform *l, const niffi_m3 *rot,
                          int with_translate);
/* Constraints of node n on its state x (position first, then orientation,
 * direction / up vector / preferred axis, then the scales); targets'
 * states are final. skip: 1u << NIFFI_C_* of constraints that mean
 * something else here (an Effector's POSITION target is its chain's goal,
 * Joint0's UPVECTOR and PREFERRED_AXIS targets its chain's plane). */
void niffi_xf_constrain(const niff_pose *p, uint32_t n, niffi_xf *x, unsigned skip);
/* A billboard: +Z towards its target, +Y towards its up direction. */
void niffi_xf_billboard(const niff_pose *p, uint32_t n, niffi_xf *x);
/* The geometry matrix a·diag(s) | p. */
void niffi_xf_world(const niffi_xf *x, niff_mat34 *out);

/* ---- ik.c */
/* Solves chain c once its root's state and its goal and plane targets are
 * final: writes the states of Joint0, Joint1 and the Effector (the latter
 * before its own rotations and scales). */
void niffi_chain_solve(niff_pose *p, const niffi_chain *c);
/* Joint0's X stretch: joint_length0 / |Joint1 translation| (1 when that is
 * 0): the factor the runtime's bone stretch hands down (docs/eval.md). */
double niffi_joint_stretch(const niff_pose *p, const niffi_chain *c);
/* The bone's world length: the declared joint_length (docs/eval.md "IK"). */
double niffi_bone_length(const niff_pose *p, uint32_t joint);

#endif
