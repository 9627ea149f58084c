/* NIFF keys as the runtime's curve functions (docs/nvf.md, "Animation").
 * The runtime (tested with nvfrun on hand-made files) holds the first value
 * before the first key and the last after the last; FNCC holds a key's value
 * until the next key; FNCL blends linearly; FNCH is the cubic Hermite curve
 * whose differentials are slopes per runtime time unit; at two keys of one
 * time it takes the later one from that time on. So a NIFF channel becomes
 * knots (time, value, slope in, slope out, segment kind) and then FNCC when
 * every segment holds, FNCL when every one is linear, else FNCH, with a
 * second knot at one time wherever the value jumps (a constant segment's end)
 * or the slopes in and out differ. The knots are checked against the
 * evaluator's samples at every frame before they are written. */
#include <math.h>
#include <string.h>

#include "eval/pose_internal.h"
#include "niff/model.h"
#include "nvf/nvf_internal.h"
#include "util/alloc.h"

enum { SEG_CONST, SEG_LINEAR, SEG_HERMITE };

/* One NIFF key of a channel: its frame, value, the slopes (per NIFF frame)
 * at its two sides and the kind of the segment it starts. */
typedef struct knot {
    float t, v[3], din[3], dout[3];
    int seg;
} knot;

/* The keys of channel ch of AnimGroup g as knots (slopes filled only for
 * the 2.0 HERMITE keys); returns the count, 0 when the channel has no keys
 * that map (FULL, unsorted, other channels). */
static uint32_t group_knots(const niff_anim_group *g, channel ch, float scale, knot *k,
                            uint32_t cap)
{
    uint32_t num = 0, bit = 0;
    switch (ch) {
    case CH_TRANSLATE: num = g->translation_num, bit = NIFF2_ANIM_CHANNEL_TRANSLATION; break;
    case CH_ROT_X: num = g->rotate_x_num, bit = NIFF2_ANIM_CHANNEL_ROTATE_X; break;
    case CH_ROT_Y: num = g->rotate_y_num, bit = NIFF2_ANIM_CHANNEL_ROTATE_Y; break;
    case CH_ROT_Z: num = g->rotate_z_num, bit = NIFF2_ANIM_CHANNEL_ROTATE_Z; break;
    case CH_SCALE: num = g->classical_scale_num, bit = NIFF2_ANIM_CHANNEL_CLASSICAL_SCALE; break;
    case CH_UNIQUE: num = g->unique_scale_num, bit = NIFF2_ANIM_CHANNEL_UNIQUE_SCALE; break;
    }
    if ((g->use_animation_channel & bit) && num > 0) {
        /* NIFF 2.0 channel keys */
        if (num > cap) return 0;
        for (uint32_t i = 0; i < num; i++) {
            memset(&k[i], 0, sizeof k[i]);
            uint32_t it = 0, key = 0;
            float v[3] = {0, 0, 0}, d[3] = {0, 0, 0};
            if (ch == CH_TRANSLATE) {
                const niff_translation_key *q = &g->translation[i];
                it = q->interpolation_type, key = q->key;
                v[0] = q->translate_x * scale, v[1] = q->translate_y * scale;
                v[2] = q->translate_z * scale;
                d[0] = q->differential_translate_x * scale;
                d[1] = q->differential_translate_y * scale;
                d[2] = q->differential_translate_z * scale;
            } else if (ch == CH_SCALE || ch == CH_UNIQUE) {
                const niff_scale_key *q =
                    ch == CH_SCALE ? &g->classical_scale[i] : &g->unique_scale[i];
                it = q->interpolation_type, key = q->key;
                v[0] = q->scale_x, v[1] = q->scale_y, v[2] = q->scale_z;
                d[0] = q->differential_scale_x, d[1] = q->differential_scale_y;
                d[2] = q->differential_scale_z;
            } else {
                const niff_rotate_key *q = ch == CH_ROT_X   ? &g->rotate_x[i]
                                           : ch == CH_ROT_Y ? &g->rotate_y[i]
                                                            : &g->rotate_z[i];
                it = q->interpolation_type, key = q->key;
                v[0] = q->rotate_angle;
                d[0] = q->differential_rotate_angle;
            }
            k[i].t = (float)key;
            memcpy(k[i].v, v, sizeof v);
            memcpy(k[i].din, d, sizeof d);
            memcpy(k[i].dout, d, sizeof d);
            k[i].seg = it == NIFF2_INTERPOLATION_TYPE_CONST     ? SEG_CONST
                       : it == NIFF2_INTERPOLATION_TYPE_HERMITE ? SEG_HERMITE
                                                                : SEG_LINEAR;
            if (i && k[i].t < k[i - 1].t) return 0; /* at one frame: the later counts */
        }
        return num;
    }
    if (ch == CH_SCALE || g->anim_num < 2) return 0;
    /* NIFF 1.0 KEY Anims (FULL ones are a key a frame: the caller's samples) */
    uint32_t type = g->anim_type;
    if (type != NIFFI_ANIM_TYPE_KEY && type != NIFFI_ANIM_TYPE_FULL &&
        g->anim[0].anim_tag == NIFF_TAG_ANIM_KEY)
        type = NIFFI_ANIM_TYPE_KEY;
    if (type != NIFFI_ANIM_TYPE_KEY || g->anim_num > cap) return 0;
    for (uint32_t i = 0; i < g->anim_num; i++) {
        const niff_anim *a = &g->anim[i];
        memset(&k[i], 0, sizeof k[i]);
        k[i].t = (float)a->key;
        if (ch == CH_TRANSLATE) {
            k[i].v[0] = a->translate_x * scale, k[i].v[1] = a->translate_y * scale;
            k[i].v[2] = a->translate_z * scale;
        } else if (ch == CH_UNIQUE) {
            k[i].v[0] = a->scale_x, k[i].v[1] = a->scale_y, k[i].v[2] = a->scale_z;
        } else {
            k[i].v[0] = ch == CH_ROT_X   ? a->rotate_axis_x
                        : ch == CH_ROT_Y ? a->rotate_axis_y
                                         : a->rotate_axis_z;
        }
        /* the easing of anim.c's key_ease: Hermite from 0 to 1 with end
         * slopes 0 (slow) or 1 (as linear) */
        uint32_t it = a->interpolation_type;
        k[i].seg = it == NIFFI_KEY_INTERP_STATIC ? SEG_CONST
                   : it == NIFFI_KEY_INTERP_SLOWIN || it == NIFFI_KEY_INTERP_SLOWOUT ||
                           it == NIFFI_KEY_INTERP_SLOW
                       ? SEG_HERMITE
                       : SEG_LINEAR;
        if (i && k[i].t < k[i - 1].t) return 0; /* at one frame: the later counts */
    }
    for (uint32_t i = 0; i + 1 < g->anim_num; i++) {
        uint32_t it = g->anim[i].interpolation_type;
        if (k[i].seg != SEG_HERMITE) continue;
        float s0 = it == NIFFI_KEY_INTERP_SLOWOUT ? 1.0f : 0.0f;
        float s1 = it == NIFFI_KEY_INTERP_SLOWIN ? 1.0f : 0.0f;
        for (int c = 0; c < 3; c++) {
            float span = k[i + 1].t - k[i].t;
            float slope = span > 0 ? (k[i + 1].v[c] - k[i].v[c]) / span : 0.0f;
            k[i].dout[c] = s0 * slope;
            k[i + 1].din[c] = s1 * slope;
        }
    }
    return g->anim_num;
}

int nvf_full_anim(nvf_cv *c, uint32_t node)
{
    uint32_t gi = niffi_node_anim(c->f, node);
    if (gi >= c->f->anim_list.anim_group_num) return 0;
    const niff_anim_group *g = &c->f->anim_list.anim_group[gi];
    if (g->anim_num < 2 || (g->use_animation_channel & 0xffu)) return 0;
    return g->anim_type == NIFFI_ANIM_TYPE_FULL ||
           (g->anim_type != NIFFI_ANIM_TYPE_KEY && g->anim[0].anim_tag == NIFF_TAG_ANIM_FULL);
}

/* The knots' curve at frame t, as the runtime evaluates it. */
static void knot_eval(const knot *k, uint32_t n, uint32_t w, float t, float *out)
{
    uint32_t i = 0;
    if (!(t > k[0].t)) {
        memcpy(out, k[0].v, w * sizeof *out);
        return;
    }
    while (i + 1 < n && !(k[i + 1].t > t)) i++;
    if (i + 1 >= n) {
        memcpy(out, k[n - 1].v, w * sizeof *out);
        return;
    }
    const knot *a = &k[i], *b = &k[i + 1];
    float span = b->t - a->t, u = (t - a->t) / span;
    for (uint32_t c = 0; c < w; c++) {
        if (a->seg == SEG_CONST) {
            out[c] = a->v[c];
        } else if (a->seg == SEG_LINEAR) {
            out[c] = a->v[c] + (b->v[c] - a->v[c]) * u;
        } else {
            float u2 = u * u, u3 = u2 * u;
            out[c] = (2 * u3 - 3 * u2 + 1) * a->v[c] + (u3 - 2 * u2 + u) * span * a->dout[c] +
                     (-2 * u3 + 3 * u2) * b->v[c] + (u3 - u2) * span * b->din[c];
        }
    }
}

/* One function key: time (runtime units), value, differential (FNCH). */
static void put_key(nvf_cv *c, float t, const float *v, const float *d, uint32_t w)
{
    nvfo_f32(&c->out, t * c->res->time_per_frame);
    nvfo_f32s(&c->out, v, w);
    if (d) {
        float dr[3];
        for (uint32_t k = 0; k < w; k++) dr[k] = d[k] / c->res->time_per_frame;
        nvfo_f32s(&c->out, dr, w);
    }
}

uint32_t nvf_key_function(nvf_cv *c, uint32_t node, channel ch)
{
    const niff_file *f = c->f;
    uint32_t gi = niffi_node_anim(f, node);
    if (gi >= f->anim_list.anim_group_num) return NIFF_NONE;
    const niff_anim_group *g = &f->anim_list.anim_group[gi];
    uint32_t w = nvf_channel_width(ch);
    uint32_t cap = g->anim_num;
    uint32_t nums[] = {g->translation_num, g->rotate_x_num,        g->rotate_y_num,
                       g->rotate_z_num,    g->classical_scale_num, g->unique_scale_num};
    for (int i = 0; i < 6; i++)
        if (nums[i] > cap) cap = nums[i];
    if (cap < 2 || cap > (1u << 20)) return NIFF_NONE;
    knot *k = niffi_calloc(c->al, cap, sizeof *k);
    if (!k) return NIFF_NONE;
    uint32_t n = group_knots(g, ch, ch == CH_TRANSLATE ? c->o.scale : 1.0f, k, cap);
    uint32_t fn = NIFF_NONE;
    if (n < 2) goto done;
    /* the knots must give the evaluator's value at every frame */
    for (uint32_t fr = 0; fr < c->frame_num; fr++) {
        float want[3], got[3];
        nvf_channel_value(&c->sample[(size_t)fr * c->node_num + node], ch, want, c->o.scale);
        knot_eval(k, n, w, (float)fr, got);
        for (uint32_t q = 0; q < w; q++)
            if (!(fabsf(got[q] - want[q]) <= 1e-4f * (1.0f + fabsf(want[q])))) goto done;
    }
    int all_const = 1, all_linear = 1;
    for (uint32_t i = 0; i + 1 < n; i++) {
        if (k[i].seg != SEG_CONST) all_const = 0;
        if (k[i].seg != SEG_LINEAR) all_linear = 0;
    }
    if (all_const || all_linear) {
        fn = nvfo_begin(&c->out, all_const ? "FNCC" : "FNCL", "");
        nvfo_u8(&c->out, w);
        nvfo_u8(&c->out, 0);
        nvfo_f32(&c->out, 0.0f);
        nvfo_u32(&c->out, n);
        for (uint32_t i = 0; i < n; i++) put_key(c, k[i].t, k[i].v, NULL, w);
        nvfo_end(&c->out);
        goto done;
    }
    /* FNCH: per knot the slopes of the segments on its two sides (a linear
     * segment's is its slope, a constant one's 0 and a jump at its end) */
    for (uint32_t i = 0; i + 1 < n; i++) {
        if (k[i].seg == SEG_HERMITE) continue;
        for (uint32_t q = 0; q < w; q++) {
            float span = k[i + 1].t - k[i].t;
            float s =
                k[i].seg == SEG_LINEAR && span > 0 ? (k[i + 1].v[q] - k[i].v[q]) / span : 0.0f;
            k[i].dout[q] = s;
            k[i + 1].din[q] = s;
        }
    }
    /* two passes: count the keys, then write them */
    uint32_t keys = 0;
    for (int pass = 0; pass < 2; pass++) {
        if (pass) {
            fn = nvfo_begin(&c->out, "FNCH", "");
            nvfo_u8(&c->out, w);
            nvfo_u8(&c->out, 0);
            nvfo_f32(&c->out, 0.0f);
            nvfo_u32(&c->out, keys);
        }
        for (uint32_t i = 0; i < n; i++) {
            const knot *a = &k[i];
            int jump = i > 0 && k[i - 1].seg == SEG_CONST;
            int split = jump;
            for (uint32_t q = 0; q < w && i > 0 && i + 1 < n; q++)
                if (a->din[q] != a->dout[q]) split = 1;
            if (split) {
                /* the end of the segment before, then this key's start */
                if (pass) put_key(c, a->t, jump ? k[i - 1].v : a->v, a->din, w);
                keys += !pass;
            }
            if (pass) put_key(c, a->t, a->v, i + 1 == n && !split ? a->din : a->dout, w);
            keys += !pass;
        }
    }
    nvfo_end(&c->out);
done:
    niffi_free(c->al, k);
    return fn;
}
