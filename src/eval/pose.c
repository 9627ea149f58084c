/* Node transforms (include/niff/eval.h, docs/eval.md): niff_pose_create,
 * the overrides, and niff_pose_update, which walks the nodes in dependency
 * order and runs each one's steps (xform.c), billboard, constraints and the
 * two-bone chains (ik.c). The links are in hierarchy.c, the sampling in
 * anim.c, the node numbering in nodes.c.
 *
 * Not a hot path: a pose is updated once per frame for a few dozen nodes,
 * so clarity wins over speed; niff_pose_update still allocates nothing. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "niff/eval.h"

#include "eval/pose_internal.h"
#include "util/alloc.h"
#include "util/bytes.h"
#include "util/diag.h"
#include "util/error.h"

/* --------------------------------------------------------------- warnings */

/* A warning whatever the code's usual severity: the pose goes on without
 * the bad link. One that cannot be stored fails niff_pose_create. */
void niffi_pose_warn(niff_pose *p, niff_code code, const char *path, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    if (!niffi_diag_addv(&p->warnings, code, NIFF_SEVERITY_WARNING, 0, 0, path, fmt, ap))
        p->internal_->oom = 1;
    va_end(ap);
}

/* ---------------------------------------------------------------- create */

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
    niff_pose_opts o;
    memset(&o, 0, sizeof o);
    if (opts) o = *opts;
    niffi_error_clear(err);
    if (!f) {
        niffi_error_set(err, NIFF_E_INVALID_ARGUMENT, 0, 0, "", "no file");
        return NULL;
    }
    p = niffi_calloc(&o.allocator, 1, sizeof *p);
    in = niffi_calloc(&o.allocator, 1, sizeof *in);
    size_t budget = o.max_alloc ? o.max_alloc : NIFF_DEFAULT_MAX_ALLOC;
    if (!p || !in || !(in->arena = niffi_arena_new(budget, &o.allocator))) {
        niffi_free(&o.allocator, p);
        niffi_free(&o.allocator, in);
        goto oom_early;
    }
    p->internal_ = in;
    in->allocator = o.allocator;
    niffi_diag_init(&p->warnings, &o.allocator);
    p->file = f;
    p->flags = o.flags;
    n = p->node_num = niff_node_num(f);
    for (int k = 0; k < NIFFI_KIND_NUM; k++) in->base[k + 1] = in->base[k] + niffi_list_num(f, k);
    chains = f->chain_root_list.chain_root_num;
    POSE_ALLOC(p->local, n);
    POSE_ALLOC(p->override_mask, n);
    POSE_ALLOC(p->parent, n);
    POSE_ALLOC(p->world, n);
    POSE_ALLOC(in->anim, n);
    POSE_ALLOC(in->order, n);
    POSE_ALLOC(in->xf, n);
    POSE_ALLOC(in->target, n);
    POSE_ALLOC(in->look, n);
    POSE_ALLOC(in->billboard, n);
    POSE_ALLOC(in->chain, chains);
    POSE_ALLOC(in->chain_of, n);
    POSE_ALLOC(in->key_order, f->anim_list.anim_group_num);
    POSE_ALLOC(in->fixed, f->anim_list.anim_group_num);
    POSE_ALLOC(in->is_fixed, f->anim_list.anim_group_num);
    POSE_ALLOC(in->rot, n);
    POSE_ALLOC(in->rot_valid, n);
    POSE_ALLOC(in->seen_local, n);
    POSE_ALLOC(in->seen_mask, n);
    POSE_ALLOC(in->moved, n);
    POSE_ALLOC(in->always, n);
    POSE_ALLOC(in->dep, n);
    POSE_ALLOC(in->dep_num, n);
    memset(in->rot_valid, 0, n ? n : 1);
    for (uint32_t g = 0; g < f->anim_list.anim_group_num; g++) {
        const niff_anim_group *ag = &f->anim_list.anim_group[g];
        niffi_key_order_of(ag, &in->key_order[g]);
        in->is_fixed[g] = (unsigned char)niffi_group_is_fixed(ag);
        if (in->is_fixed[g]) niffi_sample_group(ag, &in->key_order[g], 0.0f, &in->fixed[g]);
    }
    for (uint32_t id = 0; id < n; id++) {
        in->anim[id] = niffi_node_anim(f, id);
        if (in->anim[id] >= f->anim_list.anim_group_num) in->anim[id] = NIFF_NONE;
    }
    if (!niffi_pose_link(p) || in->oom) goto oom;
    for (uint32_t id = 0; id < n; id++) {
        uint32_t index;
        /* the solver reads more than a chain node's own links */
        in->always[id] =
            niffi_split_id(f, id, &index) != NIFFI_KIND_OBJ || in->chain_of[id] != NIFF_NONE;
        in->dep_num[id] = 0;
        for (int d = 0; d < NIFFI_DEP_NUM; d++) {
            uint32_t t = niffi_pose_dep(p, id, d);
            if (t != NIFF_NONE) in->dep[id][in->dep_num[id]++] = t;
        }
    }
    niff_pose_set_time(p, 0.0f);
    niff_pose_update(p);
    return p;
oom:
    if (niffi_arena_over_budget(in->arena)) {
        niff_pose_free(p);
        niffi_error_set(err, NIFF_E_LIMIT_ALLOC, 0, 0, "",
                        "the pose would take more than max_alloc bytes");
        return NULL;
    }
    niff_pose_free(p);
oom_early:
    niffi_error_set(err, NIFF_E_OUT_OF_MEMORY, 0, 0, "", "out of memory building the pose");
    return NULL;
}

void niff_pose_free(niff_pose *p)
{
    if (!p) return;
    niff_allocator a = p->internal_->allocator;
    niff_diag_list_free(&p->warnings);
    niffi_arena_free(p->internal_->arena);
    niffi_free(&a, p->internal_);
    niffi_free(&a, p);
}

/* ------------------------------------------------------------- sampling */

void niff_pose_set_time(niff_pose *p, float frame)
{
    const niff_file *f = p->file;
    p->time = frame;
    for (uint32_t id = 0; id < p->node_num; id++) {
        niff_local_transform l, *dst = &p->local[id];
        uint32_t mask = p->override_mask[id], g = p->internal_->anim[id];
        if (!mask) { /* nothing to keep: straight into the pose */
            if (g == NIFF_NONE)
                niffi_local_identity(dst);
            else if (p->internal_->is_fixed[g])
                *dst = p->internal_->fixed[g];
            else
                niffi_sample_group(&f->anim_list.anim_group[g], &p->internal_->key_order[g], frame,
                                   dst);
            continue;
        }
        if (g == NIFF_NONE)
            niffi_local_identity(&l);
        else if (p->internal_->is_fixed[g])
            l = p->internal_->fixed[g]; /* what sampling gives at any frame */
        else
            niffi_sample_group(&f->anim_list.anim_group[g], &p->internal_->key_order[g], frame, &l);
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

/* ------------------------------------------------------------ overrides */

int niff_pose_set_translate(niff_pose *p, uint32_t node, const float translate[3])
{
    if (node >= p->node_num) return 0;
    memcpy(p->local[node].translate, translate, sizeof p->local[node].translate);
    p->override_mask[node] |= NIFF_POSE_OVERRIDE_TRANSLATE;
    return 1;
}

int niff_pose_set_rotate(niff_pose *p, uint32_t node, const float radians[3])
{
    niff_local_transform *l;
    if (node >= p->node_num) return 0;
    l = &p->local[node];
    memcpy(l->rotate, radians, sizeof l->rotate);
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) l->rotate_matrix[r][c] = r == c ? 1.0f : 0.0f;
    p->override_mask[node] |= NIFF_POSE_OVERRIDE_ROTATE;
    return 1;
}

int niff_pose_set_scale(niff_pose *p, uint32_t node, const float scale[3])
{
    niff_local_transform *l;
    if (node >= p->node_num) return 0;
    l = &p->local[node];
    memcpy(l->unique_scale, scale, sizeof l->unique_scale);
    for (int k = 0; k < 3; k++) l->scale[k] = 1.0f;
    p->override_mask[node] |= NIFF_POSE_OVERRIDE_SCALE;
    return 1;
}

/* The two-bone chain `node` belongs to (as ChainRoot, Joint or Effector). */
static niffi_chain *chain_of_node(niff_pose *p, uint32_t node)
{
    struct niffi_pose *in = p->internal_;
    uint32_t i;
    if (node >= p->node_num) return NULL;
    if (in->chain_of[node] != NIFF_NONE) return &in->chain[in->chain_of[node]];
    if (niffi_split_id(p->file, node, &i) == NIFFI_KIND_CHAIN_ROOT &&
        in->chain[i].joint0 != NIFF_NONE)
        return &in->chain[i];
    return NULL;
}

int niff_pose_set_ik_goal(niff_pose *p, uint32_t node, const float goal[3])
{
    niffi_chain *c = chain_of_node(p, node);
    if (!c) return 0;
    for (int k = 0; k < 3; k++) c->goal[k] = goal[k];
    c->has_goal = 1;
    return 1;
}

int niff_pose_set_ik_up(niff_pose *p, uint32_t node, const float point[3])
{
    niffi_chain *c = chain_of_node(p, node);
    if (!c) return 0;
    for (int k = 0; k < 3; k++) c->up[k] = point[k];
    c->has_up = 1;
    return 1;
}

void niff_pose_clear_overrides(niff_pose *p)
{
    memset(p->override_mask, 0, (size_t)p->node_num * sizeof *p->override_mask);
    for (uint32_t i = 0; i < p->file->chain_root_list.chain_root_num; i++)
        p->internal_->chain[i].has_goal = p->internal_->chain[i].has_up = 0;
}

/* ------------------------------------------------------------------ update */

static int chain_is_solved(const niff_pose *p, const niffi_chain *c)
{
    if (c->joint0 == NIFF_NONE || (p->flags & NIFF_POSE_NO_IK)) return 0;
    /* a caller's Joint rotation wins over the solver */
    return !((p->override_mask[c->joint0] | p->override_mask[c->joint1]) &
             NIFF_POSE_OVERRIDE_ROTATE);
}

/* The Joint an Effector hangs from, or NIFF_NONE. */
static uint32_t effector_joint(const niff_pose *p, uint32_t n)
{
    uint32_t i, parent = p->parent[n];
    if (niffi_split_id(p->file, n, &i) != NIFFI_KIND_EFFECTOR || parent == NIFF_NONE)
        return NIFF_NONE;
    return niffi_split_id(p->file, parent, &i) == NIFFI_KIND_JOINT ? parent : NIFF_NONE;
}

/* niffi_local_rotation of node n's local l, recomputed only when what it
 * depends on changed since the last time. */
static const niffi_m3 *local_rotation(niff_pose *p, uint32_t n, const niff_local_transform *l)
{
    struct niffi_pose *in = p->internal_;
    niffi_rot_memo *m = &in->rot[n];
    if (!in->rot_valid[n] || m->order != l->anim_rot_mtx_order ||
        !niffi_same_bytes(m->rotate, l->rotate, sizeof m->rotate) ||
        !niffi_same_bytes(m->rotate_matrix, l->rotate_matrix, sizeof m->rotate_matrix)) {
        niffi_local_rotation(l, &m->rot);
        memcpy(m->rotate, l->rotate, sizeof m->rotate);
        memcpy(m->rotate_matrix, l->rotate_matrix, sizeof m->rotate_matrix);
        m->order = l->anim_rot_mtx_order;
        in->rot_valid[n] = 1;
    }
    return &m->rot;
}

/* Node n's state from its parent's and its own steps. */
static void update_node(niff_pose *p, uint32_t n)
{
    struct niffi_pose *in = p->internal_;
    const niff_local_transform *l = &p->local[n];
    uint32_t ch = in->chain_of[n], parent = p->parent[n], joint;
    const niffi_chain *c = ch != NIFF_NONE ? &in->chain[ch] : NULL;
    int solved = c && chain_is_solved(p, c);
    niffi_xf *x = &in->xf[n];
    unsigned skip = 0;
    if (solved && n == c->joint0) niffi_chain_solve(p, c); /* Joint0, Joint1, Effector */
    if (solved && n != c->effector) return;                /* the solver placed the Joints */
    if (solved) {
        /* the Effector at the chain's end: its own rotations and scales */
        niffi_xf_apply_local(x, l, local_rotation(p, n, l), 0);
        skip = 1u << NIFFI_C_POSITION;
    } else if ((joint = effector_joint(p, n)) != NIFF_NONE) {
        /* an Effector always sits at the end of its Joint's bone: its
         * translation and POSITION target are a goal, never an offset */
        double len = niffi_bone_length(p, joint);
        *x = in->xf[joint];
        for (int k = 0; k < 3; k++) x->p[k] += len * in->xf[joint].r.m[k][0];
        niffi_xf_apply_local(x, l, local_rotation(p, n, l), 0);
        skip = 1u << NIFFI_C_POSITION;
    } else {
        if (parent != NIFF_NONE)
            *x = in->xf[parent];
        else
            niffi_xf_identity(x);
        niffi_xf_apply_local(x, l, local_rotation(p, n, l), 1);
        if (c && n == c->joint0) {
            /* a chain run forward: the bone stretch, and the UpVector /
             * PreferredAxis targets name a plane, not an orientation */
            x->s[0] *= niffi_joint_stretch(p, c);
            skip = 1u << NIFFI_C_UPVECTOR | 1u << NIFFI_C_PREFERRED_AXIS;
        }
        niffi_xf_billboard(p, n, x);
    }
    niffi_xf_constrain(p, n, x, skip);
}

/* Whether node n must be computed again: the first update or other flags,
 * a node of an IK chain (the solver reads more than the node's own links),
 * its local or overrides changed since the last update, or the state of a
 * node it depends on changed in this one. Otherwise every input is what it
 * was, and so is the result. */
static int must_update(const niff_pose *p, uint32_t n, int all)
{
    const struct niffi_pose *in = p->internal_;
    if (all || in->always[n] || p->override_mask[n] != in->seen_mask[n] ||
        !niffi_same_bytes(&p->local[n], &in->seen_local[n], sizeof p->local[n]))
        return 1;
    for (uint32_t d = 0; d < in->dep_num[n]; d++)
        if (in->moved[in->dep[n][d]]) return 1;
    return 0;
}

void niff_pose_update(niff_pose *p)
{
    struct niffi_pose *in = p->internal_;
    int all = !in->updated || in->seen_flags != p->flags;
    for (uint32_t k = 0; k < p->node_num; k++) {
        uint32_t n = in->order[k];
        if (!must_update(p, n, all)) {
            in->moved[n] = 0;
            continue;
        }
        if (all || in->chain_of[n] != NIFF_NONE) {
            /* the solver writes the states of a whole chain: count them moved */
            update_node(p, n);
            in->moved[n] = 1;
        } else {
            niffi_xf before = in->xf[n];
            update_node(p, n);
            in->moved[n] = (unsigned char)!niffi_same_bytes(&before, &in->xf[n], sizeof before);
        }
        in->seen_local[n] = p->local[n];
        in->seen_mask[n] = p->override_mask[n];
        if (in->moved[n]) niffi_xf_world(&in->xf[n], &p->world[n]);
    }
    in->updated = 1;
    in->seen_flags = p->flags;
}
