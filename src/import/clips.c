/* --animation all (docs/import.md, "Several clips"). NIFF has one
 * AnimGroup per Obj and no list of clips (spec §3.14: an Obj links one
 * AnimGroup, whose keys are one timeline), so every animation of the scene
 * becomes a stretch of that timeline: clip i from frame first_i (its source
 * time 0) to last_i (its last key, rounded up to a whole frame as frames.c
 * does), the next clip one frame later. The clips are merged into one
 * description animation whose key times are NIFF frames (frames_per_tick
 * 1), so the passes after this one (anim.c, shape.c) see one animation:
 *  - a node a clip animates gets that clip's keys, shifted, plus a key at
 *    the clip's first and last frame holding its first and last value, so
 *    that it holds them inside the clip as the source does;
 *  - a node (or a key list) another clip animates and this one does not
 *    gets its rest value at the clip's first and last frame; morph weights
 *    their defaults;
 *  - between clips (last_i to first_i+1 = last_i + 1) the pose blends.
 * Every clip has the same frame: opts.seconds_per_frame (1/30 s), or with
 * NIFF_IMPORT_SOURCE_RATE the source's rate, which must then be one. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "import/internal.h"
#include "rules/rules.h"
#include "util/alloc.h"

typedef struct clip_at {
    double frames_per_tick;
    uint32_t first, last; /* NIFF frames */
} clip_at;

/* The frame of a key at `ticks` of clip c, inside the clip. */
static double frame_of(const clip_at *c, double ticks)
{
    double f = ticks * c->frames_per_tick;
    if (!(f > 0.0)) f = 0.0;
    if (f > c->last - c->first) f = c->last - c->first;
    return c->first + f;
}

static const niff_import_channel *clip_channel(const niff_import_animation *a, uint32_t node)
{
    for (uint32_t c = 0; c < a->channel_num; c++)
        if (a->channel[c].node == node) return &a->channel[c];
    return NULL;
}

static const niff_import_morph_channel *clip_morph(const niff_import_animation *a, uint32_t node)
{
    for (uint32_t c = 0; c < a->morph_channel_num; c++)
        if (a->morph_channel[c].node == node) return &a->morph_channel[c];
    return NULL;
}

/* Appends clip c's vector keys (or the rest value) to out. */
static uint32_t put_vec(const clip_at *c, const niff_import_vec_key *k, uint32_t n,
                        const double rest[3], niff_import_vec_key *out)
{
    uint32_t m = 0;
    if (n == 0) {
        out[m++] =
            (niff_import_vec_key){c->first, {(float)rest[0], (float)rest[1], (float)rest[2]}};
        if (c->last > c->first)
            out[m++] =
                (niff_import_vec_key){c->last, {(float)rest[0], (float)rest[1], (float)rest[2]}};
        return m;
    }
    if (frame_of(c, k[0].time) > c->first) {
        out[m] = k[0];
        out[m++].time = c->first;
    }
    for (uint32_t i = 0; i < n; i++) {
        out[m] = k[i];
        out[m++].time = frame_of(c, k[i].time);
    }
    if (out[m - 1].time < c->last) {
        out[m] = out[m - 1];
        out[m++].time = c->last;
    }
    return m;
}

static uint32_t put_quat(const clip_at *c, const niff_import_quat_key *k, uint32_t n,
                         const double rest[4], niff_import_quat_key *out)
{
    uint32_t m = 0;
    if (n == 0) {
        niff_import_quat_key r = {c->first,
                                  {(float)rest[0], (float)rest[1], (float)rest[2], (float)rest[3]}};
        out[m++] = r;
        r.time = c->last;
        if (c->last > c->first) out[m++] = r;
        return m;
    }
    if (frame_of(c, k[0].time) > c->first) {
        out[m] = k[0];
        out[m++].time = c->first;
    }
    for (uint32_t i = 0; i < n; i++) {
        out[m] = k[i];
        out[m++].time = frame_of(c, k[i].time);
    }
    if (out[m - 1].time < c->last) {
        out[m] = out[m - 1];
        out[m++].time = c->last;
    }
    return m;
}

/* The defaults of the first mesh of `node` with targets, as a weight key
 * (targets 0 .. n-1); value_num 0 when no rigid mesh there has targets. */
static niff_import_weight_key defaults_of(const niffi_import *im, uint32_t node, uint32_t *index,
                                          float *weight, uint32_t room)
{
    niff_import_weight_key k = {0, 0, index, weight};
    const niff_import_scene *s = im->scene;
    for (uint32_t m = 0; m < s->mesh_num && !k.value_num; m++) {
        const niff_import_mesh *mesh = &s->mesh[m];
        if (mesh->node != node || !mesh->target_num) continue;
        for (uint32_t t = 0; t < mesh->target_num && t < room; t++) {
            index[t] = t;
            weight[t] = mesh->target[t].weight;
            k.value_num++;
        }
    }
    return k;
}

static uint32_t put_weights(const clip_at *c, const niff_import_morph_channel *ch,
                            niff_import_weight_key def, niff_import_weight_key *out)
{
    uint32_t m = 0;
    if (!ch || ch->key_num == 0) {
        def.time = c->first;
        out[m++] = def;
        def.time = c->last;
        if (c->last > c->first) out[m++] = def;
        return m;
    }
    if (frame_of(c, ch->key[0].time) > c->first) {
        out[m] = ch->key[0];
        out[m++].time = c->first;
    }
    for (uint32_t i = 0; i < ch->key_num; i++) {
        out[m] = ch->key[i];
        out[m++].time = frame_of(c, ch->key[i].time);
    }
    if (out[m - 1].time < c->last) {
        out[m] = out[m - 1];
        out[m++].time = c->last;
    }
    return m;
}

static void *block(niffi_import *im, int slot, size_t n, size_t size)
{
    im->clip_block[slot] = niffi_calloc(&im->opts.allocator, n ? n : 1, size);
    return im->clip_block[slot];
}

void niffi_import_free_clips(niffi_import *im)
{
    for (size_t i = 0; i < sizeof im->clip_block / sizeof im->clip_block[0]; i++) {
        niffi_free(&im->opts.allocator, im->clip_block[i]);
        im->clip_block[i] = NULL;
    }
}

/* Each clip's frame and place on the timeline. */
static int place(niffi_import *im, clip_at *at)
{
    const niff_import_scene *s = im->scene;
    niff_import_report *r = im->report;
    double spf = 0.0, next = 0.0;
    for (uint32_t i = 0; i < s->animation_num; i++) {
        const niff_import_animation *a = &s->animation[i];
        if (!niffi_import_frames(im, i, a, &at[i].frames_per_tick)) return 0;
        if (i == 0) spf = r->seconds_per_frame;
        if (fabs(r->seconds_per_frame - spf) > 1e-9 * spf) {
            char message[200];
            snprintf(message, sizeof message,
                     "the clips have different key rates (%.9g s a frame here, %.9g s in "
                     "animation 0): --animation all needs one frame for all, give --fps F",
                     r->seconds_per_frame, spf);
            return niffi_import_fail(im, NIFF_E_INVALID_ARGUMENT, message, "animation[%u]", i);
        }
        uint32_t len = niffi_import_clip_end(niffi_import_last_tick(a) * at[i].frames_per_tick);
        if (next + len > (double)NIFF_IMPORT_MAX_FRAME) {
            char message[200];
            snprintf(message, sizeof message,
                     "the clips one after another would end at frame %.0f: beyond frame 2^24 "
                     "(NIFF_IMPORT_MAX_FRAME); import fewer (--animation N)",
                     next + len);
            return niffi_import_fail(im, NIFF_E_INVALID_ARGUMENT, message, "animation[%u]", i);
        }
        at[i].first = (uint32_t)next;
        at[i].last = at[i].first + len;
        next = (double)at[i].last + 1.0;
        niff_import_clip *c = &r->clip[r->clip_num++];
        snprintf(c->name, sizeof c->name, "%s", a->name ? a->name : "");
        c->animation = i;
        c->first_frame = at[i].first;
        c->last_frame = at[i].last;
    }
    r->seconds_per_frame = spf;
    return 1;
}

/* The Scene's name lists the clips, "clips:NAME=FIRST-LAST,...": NIFF has no
 * other place for them (docs/decisions.md). Name bytes outside 0x21-0x7e,
 * ',' and '=' become '_'; an unnamed clip is "animationI". */
static int name_scene(niffi_import *im)
{
    const niff_import_report *r = im->report;
    size_t cap = 8 + (size_t)r->clip_num * (sizeof r->clip[0].name + 32), n = 0;
    char *buf = niffi_malloc(&im->opts.allocator, cap);
    if (!buf) return niffi_import_fail(im, NIFF_E_OUT_OF_MEMORY, "out of memory", "%s", "import");
    n += (size_t)snprintf(buf, cap, "clips:");
    for (uint32_t i = 0; i < r->clip_num; i++) {
        const niff_import_clip *c = &r->clip[i];
        if (i) buf[n++] = ',';
        size_t start = n;
        for (const char *p = c->name; *p; p++) {
            unsigned char b = (unsigned char)*p;
            buf[n++] = niffi_name_char_ok(b) && b != ',' && b != '=' ? (char)b : '_';
        }
        if (n == start) n += (size_t)snprintf(buf + n, cap - n, "animation%u", c->animation);
        n += (size_t)snprintf(buf + n, cap - n, "=%u-%u", c->first_frame, c->last_frame);
    }
    int ok = niff_set_name(im->f, im->f->scene_list.scene_name_index, buf, im->err) == 0;
    niffi_free(&im->opts.allocator, buf);
    return ok;
}

int niffi_import_clips(niffi_import *im)
{
    const niff_import_scene *s = im->scene;
    if (s->animation_num > NIFF_IMPORT_MAX_CLIPS) {
        char message[200];
        snprintf(message, sizeof message,
                 "the scene has %u animations: --animation all takes at most %u "
                 "(NIFF_IMPORT_MAX_CLIPS); import one (--animation N)",
                 s->animation_num, NIFF_IMPORT_MAX_CLIPS);
        return niffi_import_fail(im, NIFF_E_INVALID_ARGUMENT, message, "%s", "opts.animation");
    }
    clip_at *at = block(im, 0, s->animation_num, sizeof *at);
    unsigned char *seen = niffi_calloc(&im->opts.allocator, (size_t)s->node_num * 2 + 1, 1);
    int ok = at && seen;
    if (ok)
        ok = place(im, at);
    else
        niffi_import_fail(im, NIFF_E_OUT_OF_MEMORY, "out of memory", "%s", "import");
    /* nodes any clip animates (or sets the weights of) */
    uint32_t node_num = 0, morph_num = 0;
    size_t vec = 0, quat = 0, wk = 0, targets = 0;
    for (uint32_t i = 0; ok && i < s->animation_num; i++) {
        const niff_import_animation *a = &s->animation[i];
        for (uint32_t c = 0; c < a->channel_num; c++) {
            const niff_import_channel *x = &a->channel[c];
            if (!seen[x->node]) seen[x->node] = 1, node_num++;
            vec += (size_t)x->position_num + x->scale_num, quat += x->rotation_num;
        }
        for (uint32_t c = 0; c < a->morph_channel_num; c++) {
            const niff_import_morph_channel *x = &a->morph_channel[c];
            if (!seen[s->node_num + x->node]) seen[s->node_num + x->node] = 1, morph_num++;
            wk += x->key_num;
        }
    }
    niffi_free(&im->opts.allocator, seen);
    if (!ok) return 0;
    /* each clip adds at most two keys to each list: its first and last frame */
    size_t per = 2 * (size_t)s->animation_num;
    for (uint32_t m = 0; m < s->mesh_num; m++) targets += s->mesh[m].target_num;
    niff_import_channel *ch = block(im, 1, node_num, sizeof *ch);
    niff_import_vec_key *vk = block(im, 2, vec + 2 * per * node_num, sizeof *vk);
    niff_import_quat_key *qk = block(im, 3, quat + per * node_num, sizeof *qk);
    niff_import_morph_channel *mc = block(im, 4, morph_num, sizeof *mc);
    niff_import_weight_key *wkey = block(im, 5, wk + per * morph_num, sizeof *wkey);
    uint32_t *def_index = block(im, 6, targets, sizeof *def_index);
    float *def_weight = block(im, 7, targets, sizeof *def_weight);
    if (!ch || !vk || !qk || !mc || !wkey || !def_index || !def_weight)
        return niffi_import_fail(im, NIFF_E_OUT_OF_MEMORY, "out of memory", "%s", "import");
    size_t vi = 0, qi = 0, wi = 0, di = 0;
    uint32_t cn = 0, mn = 0;
    for (uint32_t n = 0; n < s->node_num; n++) {
        int moves = 0, morphs = 0;
        for (uint32_t i = 0; i < s->animation_num; i++) {
            moves |= clip_channel(&s->animation[i], n) != NULL;
            morphs |= clip_morph(&s->animation[i], n) != NULL;
        }
        if (moves) {
            double m[16], t[3], q[4], sc[3];
            niffi_m4_from_float(m, s->node[n].transform);
            niffi_import_rest_trs(m, t, q, sc);
            niff_import_channel *y = &ch[cn++];
            y->node = n;
            y->position = &vk[vi];
            for (uint32_t i = 0; i < s->animation_num; i++) {
                const niff_import_channel *x = clip_channel(&s->animation[i], n);
                y->position_num += put_vec(&at[i], x ? x->position : NULL, x ? x->position_num : 0,
                                           t, &vk[vi + y->position_num]);
            }
            vi += y->position_num;
            y->scale = &vk[vi];
            for (uint32_t i = 0; i < s->animation_num; i++) {
                const niff_import_channel *x = clip_channel(&s->animation[i], n);
                y->scale_num += put_vec(&at[i], x ? x->scale : NULL, x ? x->scale_num : 0, sc,
                                        &vk[vi + y->scale_num]);
            }
            vi += y->scale_num;
            y->rotation = &qk[qi];
            for (uint32_t i = 0; i < s->animation_num; i++) {
                const niff_import_channel *x = clip_channel(&s->animation[i], n);
                y->rotation_num += put_quat(&at[i], x ? x->rotation : NULL, x ? x->rotation_num : 0,
                                            q, &qk[qi + y->rotation_num]);
            }
            qi += y->rotation_num;
        }
        if (morphs) {
            niff_import_weight_key def =
                defaults_of(im, n, &def_index[di], &def_weight[di], (uint32_t)(targets - di));
            di += def.value_num;
            niff_import_morph_channel *y = &mc[mn++];
            y->node = n;
            y->key = &wkey[wi];
            for (uint32_t i = 0; i < s->animation_num; i++)
                y->key_num += put_weights(&at[i], clip_morph(&s->animation[i], n), def,
                                          &wkey[wi + y->key_num]);
            wi += y->key_num;
        }
    }
    niff_import_animation *all = &im->clips;
    memset(all, 0, sizeof *all);
    all->name = "all";
    all->ticks_per_second = 1.0 / im->report->seconds_per_frame; /* a tick is a frame */
    all->duration = at[s->animation_num - 1].last;
    all->channel_num = cn;
    all->channel = ch;
    all->morph_channel_num = mn;
    all->morph_channel = mc;
    im->anim = all;
    im->frames_per_tick = 1.0;
    im->report->frame_rate = (uint32_t)floor(1.0 / im->report->seconds_per_frame + 0.5);
    return name_scene(im);
}
