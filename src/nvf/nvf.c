/* NIFF to NVF (include/niff/nvf.h, docs/nvf.md): the node graph. Every NIFF
 * node becomes a transform chain XLAT -> rotations (the last applied first,
 * ROTZ -> ROTY -> ROTX for XYZ) -> CSCL (classical scale, when used) -> SCAL
 * (unique scale), whose last node holds the node's children, its shapes and
 * its XFMI tap. Animation is the NIFF keys as the runtime's curves (anim.c),
 * or the evaluator's local transform sampled at every NIFF frame as linear
 * keys where they do not map, fed to the chains through ANMF nodes, which
 * FLOT " time" / " index" drive. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "convert/view_internal.h"
#include "eval/pose_internal.h"
#include "nvf/nvf_internal.h"
#include "rules/n64.h"
#include "util/alloc.h"
#include "util/error.h"

_Static_assert(NIFF_NVF_DEFAULT_VTXCACHE == NIFFI_N64_VTX_CACHE_DEFAULT &&
                   NIFF_NVF_DEFAULT_VTXLOAD == NIFFI_N64_VTX_LOAD_DEFAULT,
               "niff/nvf.h's defaults are rules/n64.h's");

void nvf_fail(nvf_cv *c, niff_code code, const char *path, const char *fmt, ...)
{
    if (c->failed) return;
    c->failed = 1;
    char msg[NIFF_MESSAGE_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    niffi_error_set(c->err, code, 0, 0, path, "%s", msg);
}

void nvf_note(nvf_cv *c, const char *fmt, ...)
{
    niff_nvf_result *r = c->res;
    char msg[sizeof r->note[0]];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    for (uint32_t i = 0; i < r->note_num; i++)
        if (strcmp(r->note[i], msg) == 0) return;
    r->note_count++;
    if (r->note_num < NIFF_NVF_NOTE_MAX) memcpy(r->note[r->note_num++], msg, sizeof msg);
}

/* ---- what the writer cannot express -------------------------------------- */

static const niffi_chain *chain_at_root(nvf_cv *c, uint32_t node);

static void refuse_unsupported(nvf_cv *c)
{
    const niff_file *f = c->f;
    const niff_scene *sc = &f->scene_list;
    char path[96];
    if (sc->external_obj_num || sc->external_env_num || sc->external_cam_num ||
        sc->external_light_num) {
        nvf_fail(c, NIFF_E_NVF_EXTERNAL, "SceneList", "the scene names external nodes");
        return;
    }
    for (uint32_t i = 0; i < f->obj_list.obj_num; i++) {
        const niff_obj *o = &f->obj_list.obj[i];
        snprintf(path, sizeof path, "ObjList.obj[%u]", (unsigned)i);
        if (o->external_obj_num || o->external_obj_lod_num) {
            nvf_fail(c, NIFF_E_NVF_EXTERNAL, path, "Obj %u links external Objs", (unsigned)i);
            return;
        }
        int billboard = o->obj_type == 2u;
        if (o->obj_anim_link < f->anim_list.anim_group_num) {
            const niff_anim_group *ag = &f->anim_list.anim_group[o->obj_anim_link];
            if (ag->anim_type == 4u) billboard = 1;
        }
        if (billboard) {
            nvf_fail(c, NIFF_E_NVF_BILLBOARD, path,
                     "Obj %u is a billboard, which NVF's node types cannot turn", (unsigned)i);
            return;
        }
    }
    for (uint32_t i = 0; i < f->chain_root_list.chain_root_num; i++)
        if (!chain_at_root(c, f->obj_list.obj_num + i)) {
            snprintf(path, sizeof path, "ChainRootList.chain_root[%u]", (unsigned)i);
            nvf_fail(c, NIFF_E_NVF_IK, path,
                     "IK chain %u is not ChainRoot -> Joint -> Joint -> Effector, the two-bone "
                     "chain SK22 solves",
                     (unsigned)i);
            return;
        }
    /* constraints: an UpVector (SKU2) or a PreferredAxis (SKP2) on a chain's
     * Joint0 and a position target of its Effector (the goal) are written;
     * the others not yet */
    const struct niffi_pose *in = c->pose->internal_;
    for (uint32_t n = 0; n < c->node_num; n++)
        for (int k = 0; k < NIFFI_C_NUM; k++) {
            if (in->target[n][k] == NIFF_NONE) continue;
            uint32_t ci = in->chain_of[n];
            const niffi_chain *ch = ci == NIFF_NONE ? NULL : &in->chain[ci];
            if (ch &&
                (((k == NIFFI_C_UPVECTOR || k == NIFFI_C_PREFERRED_AXIS) && n == ch->joint0) ||
                 (k == NIFFI_C_POSITION && n == ch->effector)))
                continue;
            /* on other nodes: ORIC, POSC, DIRC and DRUC (an UpVector with a direction) */
            int joint = ch && (n == ch->joint0 || n == ch->joint1);
            if (!joint && !(ch && n == ch->effector) &&
                (k == NIFFI_C_ORIENTATION || k == NIFFI_C_POSITION || k == NIFFI_C_DIRECTION ||
                 (k == NIFFI_C_UPVECTOR && in->target[n][NIFFI_C_DIRECTION] != NIFF_NONE)))
                continue;
            snprintf(path, sizeof path, "AnimList.anim_group[%u].use_animation_channel",
                     (unsigned)niffi_node_anim(f, n));
            nvf_fail(c, NIFF_E_NVF_CONSTRAINT, path,
                     "node %s: this constraint has no NVF node the writer uses (scale "
                     "constraints, a PreferredAxis off an IK chain's first Joint, an UpVector "
                     "without a direction, another constraint on an IK Joint)",
                     niff_node_name(f, n));
            return;
        }
    for (uint32_t i = 0; i < c->view->mesh_num; i++) {
        const niff_view_mesh *m = &c->view->mesh[i];
        snprintf(path, sizeof path, "ShapeList.shape[%u]", (unsigned)m->shape);
        for (uint32_t pi = 0; pi < m->part_num; pi++) {
            const niff_view_part *p = &m->part[pi];
            if (p->kind == NIFF_TAG_TRI_GROUP) continue;
            if (p->kind == NIFF_TAG_CLUSTER && p->node_num != 1) {
                nvf_fail(c, NIFF_E_NVF_ENVELOPE, path,
                         "Shape %u: a Cluster bound to %u nodes (the runtime binds one)",
                         (unsigned)m->shape, (unsigned)p->node_num);
                return;
            }
        }
        if (m->key_num && m->geometry_kind != NIFF_TAG_TRI_GROUP) {
            nvf_fail(c, NIFF_E_NVF_SHAPE_ANIM, path,
                     "Shape %u: shape animation of an envelope has no NVF chunk (AGEO/VTXI "
                     "take static vertex groups)",
                     (unsigned)m->shape);
            return;
        }
        if (m->key_num > 0xffffu) {
            nvf_fail(c, NIFF_E_NVF_LIMIT, path, "Shape %u: %u shape keys (VTXI counts 65535)",
                     (unsigned)m->shape, (unsigned)m->key_num);
            return;
        }
    }
}

/* ---- sampling -------------------------------------------------------------- */

static int sample(nvf_cv *c)
{
    uint32_t last = niffi_view_last_frame(c->f);
    c->frame_num = last + 1;
    c->res->first_frame = 0;
    c->res->last_frame = last;
    size_t n = (size_t)c->frame_num * c->node_num;
    c->sample = niffi_calloc(c->al, n ? n : 1, sizeof *c->sample);
    if (!c->sample) {
        nvf_fail(c, NIFF_E_OUT_OF_MEMORY, NULL, "out of memory (%u frames x %u nodes)",
                 (unsigned)c->frame_num, (unsigned)c->node_num);
        return -1;
    }
    c->max_scale = niffi_calloc(c->al, c->node_num + 1, sizeof *c->max_scale);
    c->world = niffi_calloc(c->al, n ? n : 1, sizeof *c->world);
    if (!c->max_scale || !c->world) {
        nvf_fail(c, NIFF_E_OUT_OF_MEMORY, NULL, "out of memory");
        return -1;
    }
    for (uint32_t fr = 0; fr < c->frame_num; fr++) {
        niff_pose_set_time(c->pose, (float)fr);
        memcpy(&c->sample[(size_t)fr * c->node_num], c->pose->local,
               c->node_num * sizeof *c->sample);
        niff_pose_update(c->pose);
        memcpy(&c->world[(size_t)fr * c->node_num], c->pose->world, c->node_num * sizeof *c->world);
        for (uint32_t n2 = 0; n2 < c->node_num; n2++)
            for (int k = 0; k < 3; k++) {
                const niff_mat34 *w = &c->pose->world[n2];
                float len = sqrtf(w->m[0][k] * w->m[0][k] + w->m[1][k] * w->m[1][k] +
                                  w->m[2][k] * w->m[2][k]);
                if (len > c->max_scale[n2]) c->max_scale[n2] = len;
            }
    }
    niff_pose_set_time(c->pose, 0.0f);
    niff_pose_update(c->pose);
    for (uint32_t fr = 0; fr < c->frame_num; fr++)
        for (uint32_t n2 = 0; n2 < c->node_num; n2++) {
            const niff_local_transform *l = &c->sample[(size_t)fr * c->node_num + n2];
            for (int r = 0; r < 3; r++)
                for (int k = 0; k < 3; k++)
                    if (fabsf(l->rotate_matrix[r][k] - (r == k ? 1.0f : 0.0f)) > 1e-6f) {
                        nvf_fail(c, NIFF_E_NVF_ROTATION, NULL,
                                 "node %s: RotateAxis / OrientationXY rotation is not written "
                                 "yet",
                                 niff_node_name(c->f, n2));
                        return -1;
                    }
        }
    return 0;
}

/* The time-per-frame rule (docs/nvf.md, "Time"): AnimGroups that all say
 * frame_rate 1 keep their frames (animal.nvf's keys are env_animal's frames);
 * any other rate is niff2nvf's 30 -> 60 doubling. */
static float time_per_frame(const niff_file *f)
{
    int any = 0;
    for (uint32_t g = 0; g < f->anim_list.anim_group_num; g++) {
        const niff_anim_group *ag = &f->anim_list.anim_group[g];
        if (ag->anim_num <= 1 && !(ag->use_animation_channel & 0xffu)) continue;
        any = 1;
        if (ag->frame_rate != 1u) return 2.0f;
    }
    return any ? 1.0f : 2.0f;
}

/* ---- transform chains -------------------------------------------------------- */

void nvf_channel_value(const niff_local_transform *l, channel ch, float *v, float scale)
{
    switch (ch) {
    case CH_TRANSLATE:
        for (int k = 0; k < 3; k++) v[k] = l->translate[k] * scale;
        break;
    case CH_ROT_X: v[0] = l->rotate[0]; break;
    case CH_ROT_Y: v[0] = l->rotate[1]; break;
    case CH_ROT_Z: v[0] = l->rotate[2]; break;
    case CH_SCALE: memcpy(v, l->scale, 3 * sizeof *v); break;
    case CH_UNIQUE: memcpy(v, l->unique_scale, 3 * sizeof *v); break;
    }
}

uint32_t nvf_channel_width(channel ch)
{
    return ch == CH_ROT_X || ch == CH_ROT_Y || ch == CH_ROT_Z ? 1u : 3u;
}

static int channel_animated(nvf_cv *c, uint32_t node, channel ch)
{
    float v0[3], v[3];
    uint32_t w = nvf_channel_width(ch);
    nvf_channel_value(&c->sample[node], ch, v0, c->o.scale);
    for (uint32_t fr = 1; fr < c->frame_num; fr++) {
        nvf_channel_value(&c->sample[(size_t)fr * c->node_num + node], ch, v, c->o.scale);
        for (uint32_t k = 0; k < w; k++)
            if (v[k] != v0[k]) return 1;
    }
    return 0;
}

/* ANMF + FNCL for channel `ch` of `node`, feeding field 0 of `target`. */
static void animate(nvf_cv *c, uint32_t node, channel ch, uint32_t target, const char *tname)
{
    uint32_t w = nvf_channel_width(ch);
    float v[3];
    uint32_t fn = nvf_key_function(c, node, ch);
    if (fn == NIFF_NONE) {
        /* sampled: a linear key at every NIFF frame */
        if (!nvf_full_anim(c, node)) {
            nvf_note(c,
                     "node %s: keys that do not map onto FNCC/FNCL/FNCH sampled at every "
                     "frame (linear keys between frames)",
                     niff_node_name(c->f, node));
        }
        fn = nvfo_begin(&c->out, "FNCL", "");
        nvfo_u8(&c->out, w);
        nvfo_u8(&c->out, 0);
        nvfo_f32(&c->out, 0.0f);
        nvfo_u32(&c->out, c->frame_num);
        for (uint32_t fr = 0; fr < c->frame_num; fr++) {
            nvf_channel_value(&c->sample[(size_t)fr * c->node_num + node], ch, v, c->o.scale);
            nvfo_f32(&c->out, (float)fr * c->res->time_per_frame);
            nvfo_f32s(&c->out, v, w);
        }
        nvfo_end(&c->out);
    }
    char name[220];
    snprintf(name, sizeof name, "%s.0.ANMF", tname);
    nvf_channel_value(&c->sample[node], ch, v, c->o.scale);
    uint32_t an = nvfo_begin(&c->out, "ANMF", name);
    nvfo_u32(&c->out, 0);
    nvfo_f32(&c->out, 0.0f);
    nvfo_u32(&c->out, w);
    nvfo_f32s(&c->out, v, w);
    for (uint32_t k = 0; k < w; k++) nvfo_f32(&c->out, 0.0f);
    nvfo_nodes(&c->out, &fn, 1);
    nvfo_end(&c->out);
    nvfo_root(&c->out, an);
    nvfo_ref_add(&c->out, 0, (uint16_t)w, target, 0, 0, an, 2, 0);
    nvfo_ref_add(&c->out, 1, 1, an, 0, 0, c->flot_index, 0, 0);
    nvfo_ref_add(&c->out, 0, 1, an, 1, 0, c->flot_time, 0, 0);
}

/* One transform node of channel `ch` holding `kids`; returns its index. */
static uint32_t step(nvf_cv *c, uint32_t node, channel ch, const char *base, const nvfo_u32s *kids)
{
    static const char *const type[] = {"XLAT", "ROTX", "ROTY", "ROTZ", "CSCL", "SCAL"};
    char name[200];
    snprintf(name, sizeof name, "%s_Animation.%s", base, type[ch]);
    float v[3];
    nvf_channel_value(&c->sample[node], ch, v, c->o.scale);
    uint32_t n = nvfo_begin(&c->out, type[ch], name);
    nvfo_f32s(&c->out, v, nvf_channel_width(ch));
    nvfo_nodes(&c->out, kids->v, kids->n);
    nvfo_end(&c->out);
    if (channel_animated(c, node, ch)) animate(c, node, ch, n, name);
    return n;
}

static int needs_classical(nvf_cv *c, uint32_t node)
{
    const float *s = c->sample[node].scale;
    return s[0] != 1.0f || s[1] != 1.0f || s[2] != 1.0f || channel_animated(c, node, CH_SCALE);
}

static const char *node_base(nvf_cv *c, uint32_t node, char *fallback, size_t size)
{
    const char *base = niff_node_name(c->f, node);
    if (*base) return base;
    snprintf(fallback, size, "%s%u", niff_node_kind_name(c->f, node), (unsigned)node);
    return fallback;
}

/* Node `node`'s own steps holding `kids` (which it empties): (XLAT when
 * `translate`) -> rotations -> (CSCL) -> SCAL; `scale` 0 leaves out a SCAL
 * and CSCL that stay 1. Returns the top. */
static uint32_t steps(nvf_cv *c, uint32_t node, nvfo_u32s *kids, int translate, int scale)
{
    char fallback[32];
    const char *base = node_base(c, node, fallback, sizeof fallback);
    uint32_t n = NIFF_NONE;
    const float *us = c->sample[node].unique_scale;
    if (scale || us[0] != 1.0f || us[1] != 1.0f || us[2] != 1.0f ||
        channel_animated(c, node, CH_UNIQUE)) {
        n = step(c, node, CH_UNIQUE, base, kids);
        kids->n = 0;
        nvfo_u32s_push(&c->out, kids, n);
    }
    if (needs_classical(c, node)) {
        n = step(c, node, CH_SCALE, base, kids);
        kids->n = 0;
        nvfo_u32s_push(&c->out, kids, n);
    }
    const struct niffi_pose *in = c->pose->internal_;
    uint32_t ori = in->target[node][NIFFI_C_ORIENTATION];
    uint32_t dir = in->target[node][NIFFI_C_DIRECTION];
    uint32_t upv = in->target[node][NIFFI_C_UPVECTOR];
    uint32_t pos = translate ? in->target[node][NIFFI_C_POSITION] : NIFF_NONE;
    char name[220];
    if (dir != NIFF_NONE) {
        /* DIRC (DRUC with an UpVector): X at the target, after the node's rotations */
        int up = upv != NIFF_NONE;
        snprintf(name, sizeof name, "%s_Animation.%s", base, up ? "DRUC" : "DIRC");
        float zero[6] = {0, 0, 0, 0, 0, 0};
        n = nvfo_begin(&c->out, up ? "DRUC" : "DIRC", name);
        nvfo_f32s(&c->out, zero, up ? 6u : 3u);
        nvfo_nodes(&c->out, kids->v, kids->n);
        nvfo_end(&c->out);
        nvfo_ref_add(&c->out, 0, 3, n, 0, 0, NVFO_TAP_BIT | dir, 2, 0);
        if (up) nvfo_ref_add(&c->out, 0, 3, n, 1, 0, NVFO_TAP_BIT | upv, 2, 0);
        kids->n = 0;
        nvfo_u32s_push(&c->out, kids, n);
    }
    if (ori != NIFF_NONE) {
        /* ORIC: the target's world orientation replaces the node's rotations */
        snprintf(name, sizeof name, "%s_Animation.ORIC", base);
        float zero[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
        n = nvfo_begin(&c->out, "ORIC", name);
        nvfo_f32s(&c->out, zero, 9);
        nvfo_nodes(&c->out, kids->v, kids->n);
        nvfo_end(&c->out);
        nvfo_ref_add(&c->out, 0, 9, n, 0, 0, NVFO_TAP_BIT | ori, 3, 0);
        kids->n = 0;
        nvfo_u32s_push(&c->out, kids, n);
    } else {
        /* rotations: the one applied last is the outermost */
        uint32_t order = c->sample[node].anim_rot_mtx_order;
        uint32_t axis[3] = {(order >> 16) & 0xffu, (order >> 8) & 0xffu, order & 0xffu};
        int valid = 1;
        for (int k = 0; k < 3; k++)
            if (axis[k] < 1 || axis[k] > 3) valid = 0;
        if (!valid || axis[0] == axis[1] || axis[1] == axis[2] || axis[0] == axis[2]) {
            axis[0] = 1;
            axis[1] = 2;
            axis[2] = 3;
        }
        for (int k = 0; k < 3; k++) {
            n = step(c, node, (channel)(CH_ROT_X + (axis[k] - 1)), base, kids);
            kids->n = 0;
            nvfo_u32s_push(&c->out, kids, n);
        }
    }
    if (pos != NIFF_NONE) {
        /* POSC: the target's world position replaces the node's translation */
        snprintf(name, sizeof name, "%s_Animation.POSC", base);
        float zero[3] = {0, 0, 0};
        n = nvfo_begin(&c->out, "POSC", name);
        nvfo_f32s(&c->out, zero, 3);
        nvfo_nodes(&c->out, kids->v, kids->n);
        nvfo_end(&c->out);
        nvfo_ref_add(&c->out, 0, 3, n, 0, 0, NVFO_TAP_BIT | pos, 2, 0);
        kids->n = 0;
        nvfo_u32s_push(&c->out, kids, n);
    } else if (translate) {
        n = step(c, node, CH_TRANSLATE, base, kids);
        kids->n = 0;
        nvfo_u32s_push(&c->out, kids, n);
    }
    return n;
}

/* The solved two-bone chain whose ChainRoot is `node`, or NULL. */
static const niffi_chain *chain_at_root(nvf_cv *c, uint32_t node)
{
    const niff_file *f = c->f;
    uint32_t first = f->obj_list.obj_num;
    if (node < first || node >= first + f->chain_root_list.chain_root_num) return NULL;
    const niffi_chain *ch = &c->pose->internal_->chain[node - first];
    return ch->joint0 == NIFF_NONE ? NULL : ch;
}

static uint32_t emit_node(nvf_cv *c, uint32_t node, int depth);

/* The chains of node's children (but `skip`), its shapes and its tap,
 * appended to kids. */
static void contents(nvf_cv *c, uint32_t node, uint32_t skip, int depth, nvfo_u32s *kids)
{
    for (uint32_t ch = 0; ch < c->node_num && !c->failed; ch++)
        if (c->pose->parent[ch] == node && ch != skip) {
            uint32_t k = emit_node(c, ch, depth + 1);
            if (k != NIFF_NONE) nvfo_u32s_push(&c->out, kids, k);
        }
    for (uint32_t i = 0; i < c->view->mesh_num && !c->failed; i++)
        if (c->view->mesh[i].obj == node) nvf_mesh_shapes(c, &c->view->mesh[i], kids);
    if (c->failed) return;
    if (c->tap[node] == 0) { /* wanted: write it */
        char fallback[32], name[200];
        snprintf(name, sizeof name, "%s.XFMI", node_base(c, node, fallback, sizeof fallback));
        c->tap[node] = nvfo_begin(&c->out, "XFMI", name);
        nvfo_end(&c->out);
        nvfo_u32s_push(&c->out, kids, c->tap[node]);
    }
}

/* A joint's scale as the solver takes it (field 1 / 2 of SK22) at frame fr:
 * its unique and classical scales, and for Joint0 the stretch of the bone
 * to its declared length (niff pose's rule, docs/eval.md). */
static void joint_scale(nvf_cv *c, const niffi_chain *ch, uint32_t joint, uint32_t fr, float v[3])
{
    const niff_local_transform *l = &c->sample[(size_t)fr * c->node_num + joint];
    for (int k = 0; k < 3; k++) v[k] = l->unique_scale[k] * l->scale[k];
    if (joint == ch->joint0) {
        const float *t = c->sample[(size_t)fr * c->node_num + ch->joint1].translate;
        double len = sqrt((double)t[0] * t[0] + (double)t[1] * t[1] + (double)t[2] * t[2]);
        double jl =
            c->f->joint_list
                .joint[joint - c->f->obj_list.obj_num - c->f->chain_root_list.chain_root_num]
                .joint_length;
        if (len > 1e-12 && jl > 0.0) v[0] *= (float)(jl / len);
    }
}

/* ANMF + FNCL feeding `width` floats of field `field` of `target` from
 * per-frame values vals[fr * width ..]. */
static void animate_values(nvf_cv *c, const float *vals, uint32_t width, uint32_t target,
                           uint16_t field, const char *name)
{
    nvf_note(c, "%s: sampled at every frame (linear keys between frames)", name);
    uint32_t fn = nvfo_begin(&c->out, "FNCL", "");
    nvfo_u8(&c->out, width);
    nvfo_u8(&c->out, 0);
    nvfo_f32(&c->out, 0.0f);
    nvfo_u32(&c->out, c->frame_num);
    for (uint32_t fr = 0; fr < c->frame_num; fr++) {
        nvfo_f32(&c->out, (float)fr * c->res->time_per_frame);
        nvfo_f32s(&c->out, vals + (size_t)fr * width, width);
    }
    nvfo_end(&c->out);
    uint32_t an = nvfo_begin(&c->out, "ANMF", name);
    nvfo_u32(&c->out, 0);
    nvfo_f32(&c->out, 0.0f);
    nvfo_u32(&c->out, width);
    nvfo_f32s(&c->out, vals, width);
    for (uint32_t k = 0; k < width; k++) nvfo_f32(&c->out, 0.0f);
    nvfo_nodes(&c->out, &fn, 1);
    nvfo_end(&c->out);
    nvfo_root(&c->out, an);
    nvfo_ref_add(&c->out, 0, (uint16_t)width, target, field, 0, an, 2, 0);
    nvfo_ref_add(&c->out, 1, 1, an, 0, 0, c->flot_index, 0, 0);
    nvfo_ref_add(&c->out, 0, 1, an, 1, 0, c->flot_time, 0, 0);
}

/* SK22 (SKU2 with an UpVector on Joint0, SKP2 with a PreferredAxis and no
 * UpVector, niff pose's precedence) for chain ch, as animal.nvf has it:
 * under the ChainRoot; children1 / children2 hold what hangs from the
 * two Joints (and their taps), children_e the Effector's rotations and what
 * hangs from it. The goal is a root chain XLAT -> SCAL -> XFMI of the
 * Effector's translation (world space), or the Effector's position
 * target's tap. */
static uint32_t skeleton(nvf_cv *c, const niffi_chain *ch, int depth)
{
    nvfo_u32s k1 = {NULL, 0, 0}, k2 = {NULL, 0, 0}, ke = {NULL, 0, 0}, goal = {NULL, 0, 0};
    const struct niffi_pose *in = c->pose->internal_;
    uint32_t up = in->target[ch->joint0][NIFFI_C_UPVECTOR];
    uint32_t pref = up == NIFF_NONE ? in->target[ch->joint0][NIFFI_C_PREFERRED_AXIS] : NIFF_NONE;
    uint32_t plane = up != NIFF_NONE ? up : pref; /* field 5's point */
    const char *kind = up != NIFF_NONE ? "SKU2" : pref != NIFF_NONE ? "SKP2" : "SK22";
    uint32_t pos = in->target[ch->effector][NIFFI_C_POSITION];
    uint32_t sk = NIFF_NONE, e_top = NIFF_NONE, goal_tap = NIFF_NONE;
    float *js = NULL;
    contents(c, ch->joint0, ch->joint1, depth, &k1);
    contents(c, ch->joint1, ch->effector, depth, &k2);
    contents(c, ch->effector, NIFF_NONE, depth, &ke);
    if (c->failed) goto done;
    e_top = steps(c, ch->effector, &ke, 0, 0);
    if (pos == NIFF_NONE) {
        char name[200], fallback[32];
        snprintf(name, sizeof name, "%s", "");
        goal_tap = nvfo_begin(&c->out, "XFMI", name);
        nvfo_end(&c->out);
        nvfo_u32s_push(&c->out, &goal, goal_tap);
        char base[200];
        snprintf(base, sizeof base, "%s", node_base(c, ch->effector, fallback, sizeof fallback));
        uint32_t n = step(c, ch->effector, CH_UNIQUE, base, &goal);
        goal.n = 0;
        nvfo_u32s_push(&c->out, &goal, n);
        n = step(c, ch->effector, CH_TRANSLATE, base, &goal);
        nvfo_root(&c->out, n);
    }
    const niff_file *f = c->f;
    const niff_joint *j0 =
        &f->joint_list.joint[ch->joint0 - f->obj_list.obj_num - f->chain_root_list.chain_root_num];
    const niff_joint *j1 =
        &f->joint_list.joint[ch->joint1 - f->obj_list.obj_num - f->chain_root_list.chain_root_num];
    float axis[3] = {j0->resplane_axis_x, j0->resplane_axis_y, j0->resplane_axis_z};
    if (axis[0] == 0.0f && axis[1] == 0.0f && axis[2] == 0.0f) axis[2] = 1.0f; /* unset */
    js = niffi_calloc(c->al, 8 * (size_t)c->frame_num, sizeof *js);
    if (!js) {
        nvf_fail(c, NIFF_E_OUT_OF_MEMORY, NULL, "out of memory");
        goto done;
    }
    /* js: the two joint scales, then the bone lengths, per frame. The
     * runtime makes bone i joint_scale_i.x times bone_length_i long (tested
     * with nvfrun); niff's bones are the declared lengths (docs/eval.md), so
     * the writer divides by the scale. */
    float *bl = js + 6 * (size_t)c->frame_num;
    int moves[3] = {0, 0, 0};
    for (uint32_t fr = 0; fr < c->frame_num; fr++) {
        joint_scale(c, ch, ch->joint0, fr, &js[3 * (size_t)fr]);
        joint_scale(c, ch, ch->joint1, fr, &js[3 * ((size_t)c->frame_num + fr)]);
        for (int j = 0; j < 2; j++) {
            float sx = js[3 * ((size_t)j * c->frame_num + fr)];
            float len = (j ? j1 : j0)->joint_length * c->o.scale;
            bl[2 * (size_t)fr + (size_t)j] = sx != 0.0f ? len / sx : len;
            if (bl[2 * (size_t)fr + (size_t)j] != bl[j]) moves[2] = 1;
            for (int k = 0; k < 3; k++)
                if (js[3 * ((size_t)j * c->frame_num + fr) + (size_t)k] !=
                    js[3 * (size_t)j * c->frame_num + (size_t)k])
                    moves[j] = 1;
        }
    }
    char fallback[32], name[220];
    snprintf(name, sizeof name, "%s.%s", node_base(c, ch->root, fallback, sizeof fallback), kind);
    sk = nvfo_begin(&c->out, kind, name);
    if (plane != NIFF_NONE) {
        float zero[3] = {0, 0, 0};
        nvfo_f32s(&c->out, zero, 3); /* resplane_pos / z_pos, from the node's tap */
    }
    nvfo_u32(&c->out, (uint32_t)ch->flip);
    nvfo_f32s(&c->out, bl, 2);
    nvfo_f32s(&c->out, &js[0], 3);
    nvfo_f32s(&c->out, &js[3 * (size_t)c->frame_num], 3);
    float zero[3] = {0, 0, 0};
    nvfo_f32s(&c->out, zero, 3); /* the effector: from the goal */
    nvfo_f32s(&c->out, axis, 3);
    nvfo_nodes(&c->out, k1.v, k1.n);
    nvfo_nodes(&c->out, k2.v, k2.n);
    nvfo_nodes(&c->out, &e_top, 1);
    nvfo_end(&c->out);
    if (plane != NIFF_NONE) nvfo_ref_add(&c->out, 0, 3, sk, 5, 0, NVFO_TAP_BIT | plane, 2, 0);
    nvfo_ref_add(&c->out, 0, 3, sk, 3, 0, pos == NIFF_NONE ? goal_tap : NVFO_TAP_BIT | pos, 2, 0);
    for (int j = 0; j < 3; j++)
        if (moves[j]) {
            char full[240];
            snprintf(full, sizeof full, "%s.%s.%d.ANMF", node_base(c, ch->root, fallback, 32), kind,
                     (j + 1) % 3);
            if (j < 2)
                animate_values(c, &js[3 * (size_t)j * c->frame_num], 3, sk, (uint16_t)(1 + j),
                               full);
            else
                animate_values(c, bl, 2, sk, 0, full);
        }
done:
    niffi_free(c->al, js);
    nvfo_u32s_free(&c->out, &k1);
    nvfo_u32s_free(&c->out, &k2);
    nvfo_u32s_free(&c->out, &ke);
    nvfo_u32s_free(&c->out, &goal);
    return c->failed ? NIFF_NONE : sk;
}

/* The chain of NIFF node `node` and everything under it; returns its top. */
static uint32_t emit_node(nvf_cv *c, uint32_t node, int depth)
{
    nvfo_u32s kids = {NULL, 0, 0};
    uint32_t top = NIFF_NONE;
    if (depth > 256) {
        nvf_fail(c, NIFF_E_NVF_LIMIT, NULL, "the node hierarchy is deeper than 256");
        return NIFF_NONE;
    }
    const niffi_chain *ch = chain_at_root(c, node);
    contents(c, node, ch ? ch->joint0 : NIFF_NONE, depth, &kids);
    if (ch && !c->failed) {
        uint32_t sk = skeleton(c, ch, depth + 1);
        if (sk != NIFF_NONE) nvfo_u32s_push(&c->out, &kids, sk);
    }
    if (!c->failed) top = steps(c, node, &kids, 1, 1);
    nvfo_u32s_free(&c->out, &kids);
    return c->failed ? NIFF_NONE : top;
}

/* ---- scene chunks -------------------------------------------------------------- */

static void lights(nvf_cv *c)
{
    const niff_light_list *ll = &c->f->light_list;
    for (uint32_t l = 0; l < ll->light_num; l++) {
        const niff_light *li = &ll->light[l];
        int lit = li->ambient_r != 0 || li->ambient_g != 0 || li->ambient_b != 0;
        for (uint32_t d = 0; d < li->dir_light_num; d++) {
            const niff_dir_light *dl = &li->dir_light[d];
            if (dl->dir_color_r != 0 || dl->dir_color_g != 0 || dl->dir_color_b != 0) lit = 1;
        }
        if (!lit) {
            nvf_note(c, "Light %u has no colour: left out, as niff2nvf does", (unsigned)l);
            continue;
        }
        const char *ln = niff_view_name(c->f, li->light_name_index);
        char name[200];
        nvfo_u32s kids = {NULL, 0, 0};
        for (uint32_t d = 0; d < li->dir_light_num; d++) {
            const niff_dir_light *dl = &li->dir_light[d];
            float col[3] = {dl->dir_color_r, dl->dir_color_g, dl->dir_color_b};
            if (dl->dir_light_tag == 0x000f0101u) {
                snprintf(name, sizeof name, "%s.LGTD", ln ? ln : "");
                float v[3] = {dl->dir_x, dl->dir_y, dl->dir_z};
                float len = sqrtf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
                if (len > 1e-12f)
                    for (int k = 0; k < 3; k++) v[k] /= len;
                nvfo_u32s_push(&c->out, &kids, nvfo_begin(&c->out, "LGTD", name));
                nvfo_f32s(&c->out, v, 3);
                nvfo_f32s(&c->out, col, 3);
            } else {
                snprintf(name, sizeof name, "%s.LGTP", ln ? ln : "");
                float p[3] = {dl->pos_x * c->o.scale, dl->pos_y * c->o.scale,
                              dl->pos_z * c->o.scale};
                nvfo_u32s_push(&c->out, &kids, nvfo_begin(&c->out, "LGTP", name));
                nvfo_f32s(&c->out, p, 3);
                nvfo_f32s(&c->out, col, 3);
                nvfo_f32(&c->out, 1.0f);
                nvfo_f32(&c->out, dl->dir_a1 / c->o.scale);
                nvfo_f32(&c->out, dl->dir_a2 / (c->o.scale * c->o.scale));
            }
            nvfo_end(&c->out);
        }
        snprintf(name, sizeof name, "%s.LTST", ln ? ln : "");
        float amb[3] = {li->ambient_r, li->ambient_g, li->ambient_b};
        c->ltst[l] = nvfo_begin(&c->out, "LTST", name);
        nvfo_f32s(&c->out, amb, 3);
        nvfo_nodes(&c->out, kids.v, kids.n);
        nvfo_end(&c->out);
        nvfo_root(&c->out, c->ltst[l]);
        nvfo_u32s_free(&c->out, &kids);
    }
}

static void rgba(uint32_t packed, float out[4])
{
    for (int k = 0; k < 4; k++) out[k] = (float)((packed >> (24 - 8 * k)) & 0xffu);
}

static void environment(nvf_cv *c)
{
    if (c->f->env_list.env_num == 0) return;
    const niff_env *e = &c->f->env_list.env[0];
    float col[4];
    if (e->fill_color != NIFF_NONE) {
        rgba(e->fill_color, col);
        nvfo_root(&c->out, nvfo_begin(&c->out, "BGCL", "Background.BGCL"));
        nvfo_f32s(&c->out, col, 4);
        nvfo_u16(&c->out, 0xfffcu);
        nvfo_end(&c->out);
    }
    if (e->fog != 0 && e->fog != NIFF_NONE) {
        if (c->o.flags & NIFF_NVF_FOG_OFF) {
            nvf_note(c, "fog left out (--fog-off)");
        } else {
            rgba(e->fog_color, col);
            nvfo_root(&c->out, nvfo_begin(&c->out, "DFOG", "Fog.DFOG"));
            nvfo_f32(&c->out, (float)e->fog_near);
            nvfo_f32(&c->out, (float)e->fog_far);
            nvfo_f32s(&c->out, col, 4);
            nvfo_end(&c->out);
        }
    }
    if (c->f->env_list.env_num > 1)
        nvf_note(c, "Env 1 to %u left out (NVF has one background)",
                 (unsigned)(c->f->env_list.env_num - 1));
}

static uint32_t flot(nvf_cv *c, const char *name)
{
    uint32_t n = nvfo_begin(&c->out, "FLOT", name);
    nvfo_u32(&c->out, 1);
    nvfo_f32(&c->out, 0.0f);
    nvfo_end(&c->out);
    nvfo_root(&c->out, n);
    return n;
}

/* ---- the whole -------------------------------------------------------------------- */

static int options(const niff_nvf_opts *in, niff_nvf_opts *o, niff_error *err)
{
    *o = in ? *in : (niff_nvf_opts){0};
    if (o->scale == 0.0f) o->scale = NIFF_NVF_DEFAULT_SCALE;
    if (o->vtx_cache == 0) o->vtx_cache = NIFF_NVF_DEFAULT_VTXCACHE;
    if (o->vtx_load == 0)
        o->vtx_load =
            o->vtx_cache < NIFF_NVF_DEFAULT_VTXLOAD ? o->vtx_cache : NIFF_NVF_DEFAULT_VTXLOAD;
    if (!(o->scale > 0.0f && o->scale < 1e6f)) {
        niffi_error_set(err, NIFF_E_INVALID_ARGUMENT, 0, 0, NULL, "scale %g is not positive",
                        (double)o->scale);
        return -1;
    }
    if (o->vtx_cache < NIFFI_N64_VTX_CACHE_MIN || o->vtx_cache > 80 || o->vtx_load > o->vtx_cache) {
        niffi_error_set(err, NIFF_E_INVALID_ARGUMENT, 0, 0, NULL,
                        "vertex cache %u / load %u: the cache holds 3 to 80 vertices and a load "
                        "at most the cache",
                        (unsigned)o->vtx_cache, (unsigned)o->vtx_load);
        return -1;
    }
    return 0;
}

int niff_nvf_write(const niff_file *f, const niff_nvf_opts *opts, niff_nvf_result *result,
                   niff_error *err)
{
    niffi_error_clear(err);
    if (!f || !result) {
        niffi_error_set(err, NIFF_E_INVALID_ARGUMENT, 0, 0, NULL, "no file or no result");
        return -1;
    }
    memset(result, 0, sizeof *result);
    nvf_cv cv, *c = &cv;
    memset(c, 0, sizeof *c);
    if (options(opts, &c->o, err)) return -1;
    /* the call's allocations count against max_alloc; the result keeps the
     * caller's allocator */
    niffi_limit limit;
    result->allocator_ = niffi_limit_begin(&limit, &c->o.allocator, c->o.max_alloc);
    c->al = &result->allocator_;
    c->f = f;
    c->res = result;
    c->err = err;
    c->out.al = c->al;
    c->out.nodes.alloc = c->al;
    c->out.sym.alloc = c->al;
    c->out.result = result;
    result->scale = c->o.scale;
    result->time_per_frame = time_per_frame(f);

    niff_error e2;
    niff_pose_opts po = {.allocator = result->allocator_};
    niff_view_opts vo;
    memset(&vo, 0, sizeof vo);
    vo.allocator = result->allocator_;
    niffi_bytes file = {c->al, NULL, 0, 0, 0, 0};
    c->pose = niff_pose_create(f, &po, &e2);
    if (!c->pose) {
        if (err) *err = e2;
        c->failed = 1;
        goto done;
    }
    c->view = niff_view_create(f, &vo, &e2);
    if (!c->view) {
        if (err) *err = e2;
        c->failed = 1;
        goto done;
    }
    c->node_num = c->pose->node_num;
    refuse_unsupported(c);
    if (c->failed || sample(c)) goto done;
    c->tap = niffi_calloc(c->al, c->node_num + 1, sizeof *c->tap);
    c->mtrl = niffi_calloc(c->al, c->view->material_num + 1, sizeof *c->mtrl);
    c->txtr = niffi_calloc(c->al, c->view->texture_num + 1, sizeof *c->txtr);
    c->ltst = niffi_calloc(c->al, f->light_list.light_num + 1, sizeof *c->ltst);
    if (!c->tap || !c->mtrl || !c->txtr || !c->ltst) {
        nvf_fail(c, NIFF_E_OUT_OF_MEMORY, NULL, "out of memory");
        goto done;
    }
    /* tap[id]: 0 = wanted, NIFF_NONE = not wanted, else the XFMI (node 0 is a FLOT) */
    for (uint32_t i = 0; i < c->node_num; i++) c->tap[i] = NIFF_NONE;
    for (uint32_t i = 0; i < c->view->material_num; i++) c->mtrl[i] = NIFF_NONE;
    for (uint32_t i = 0; i < c->view->texture_num; i++) c->txtr[i] = NIFF_NONE;
    for (uint32_t i = 0; i < f->light_list.light_num; i++) c->ltst[i] = NIFF_NONE;
    /* constraint targets publish their transforms through an XFMI */
    for (uint32_t n = 0; n < c->node_num; n++)
        for (int k = 0; k < NIFFI_C_NUM; k++) {
            uint32_t t = c->pose->internal_->target[n][k];
            if (t < c->node_num) c->tap[t] = 0;
        }
    /* the chains' plane and goal targets publish their positions through an XFMI */
    for (uint32_t i = 0; i < f->chain_root_list.chain_root_num; i++) {
        const niffi_chain *ch = chain_at_root(c, f->obj_list.obj_num + i);
        const struct niffi_pose *in = c->pose->internal_;
        uint32_t up = ch ? in->target[ch->joint0][NIFFI_C_UPVECTOR] : NIFF_NONE;
        uint32_t pos = ch ? in->target[ch->effector][NIFFI_C_POSITION] : NIFF_NONE;
        if (up < c->node_num) c->tap[up] = 0;
        if (pos < c->node_num) c->tap[pos] = 0;
    }
    /* every node an envelope binds to publishes its matrix through an XFMI */
    for (uint32_t i = 0; i < c->view->mesh_num; i++) {
        const niff_view_mesh *m = &c->view->mesh[i];
        for (uint32_t pi = 0; pi < m->part_num; pi++)
            if (m->part[pi].kind != NIFF_TAG_TRI_GROUP)
                for (uint32_t j = 0; j < m->part[pi].node_num; j++)
                    if (m->part[pi].node[j] < c->node_num) c->tap[m->part[pi].node[j]] = 0;
    }

    nvf_camera_taps(c);
    c->origin_tap = NIFF_NONE;
    c->vtx_mul = 1.0f;
    c->flot_index = flot(c, " index");
    c->flot_time = flot(c, " time");
    lights(c);
    environment(c);
    for (uint32_t n = 0; n < c->node_num && !c->failed; n++)
        if (c->pose->parent[n] == NIFF_NONE) {
            uint32_t top = emit_node(c, n, 0);
            if (top != NIFF_NONE) nvfo_root(&c->out, top);
        }
    if (c->failed) goto done;
    nvf_cameras(c);
    if (c->failed) goto done;
    if (c->view->hidden_shape_num)
        nvf_note(c,
                 "%u Shapes under LOD levels other than the nearest left out (no LODD: how the "
                 "runtime picks a level is not known, docs/nvf.md \"LOD\")",
                 (unsigned)c->view->hidden_shape_num);
    if (c->view->dropped_tri_num)
        nvf_note(c, "%u triangles that name missing data left out",
                 (unsigned)c->view->dropped_tri_num);
    if (nvfo_assemble(&c->out, c->tap, c->node_num, &file)) {
        nvf_fail(c, NIFF_E_OUT_OF_MEMORY, NULL, "out of memory");
        goto done;
    }
    result->node_num = c->out.node_num;
    result->root_num = c->out.roots.n;
    result->ref_num = c->out.ref_num;
    result->data = niffi_bytes_take(&file, &result->size);
done:
    niffi_bytes_free(&file);
    nvfo_free(&c->out);
    niffi_free(c->al, c->sample);
    niffi_free(c->al, c->max_scale);
    niffi_free(c->al, c->world);
    niffi_free(c->al, c->tap);
    niffi_free(c->al, c->mtrl);
    niffi_free(c->al, c->txtr);
    niffi_free(c->al, c->ltst);
    if (c->view) niff_view_free(c->view);
    if (c->pose) niff_pose_free(c->pose);
    result->allocator_ = limit.inner;
    if (c->failed || !result->data) {
        niff_allocator keep = result->allocator_;
        niff_nvf_result_free(result);
        memset(result, 0, sizeof *result);
        result->allocator_ = keep;
        if (niffi_limit_over(&limit))
            niffi_error_set(err, NIFF_E_LIMIT_ALLOC, 0, 0, NULL,
                            "the NVF conversion would request more than max_alloc bytes");
        else if (!c->failed)
            niffi_error_set(err, NIFF_E_OUT_OF_MEMORY, 0, 0, NULL, "out of memory");
        return -1;
    }
    return 0;
}

void niff_nvf_result_free(niff_nvf_result *result)
{
    if (!result) return;
    niffi_free(&result->allocator_, result->data);
    result->data = NULL;
    result->size = 0;
}
