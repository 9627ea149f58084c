/* The animation's frame (docs/import.md, "Frames"): how many source seconds
 * one NIFF frame is. opts.seconds_per_frame (0: 1/30 s, the exporter's and
 * the runtime's frame) or, with NIFF_IMPORT_SOURCE_RATE, the source's own
 * key rate: the spacing of its keys, when every key of the animation lies
 * a whole number of those spacings from time 0. Either way the last key
 * must fall within NIFF_IMPORT_MAX_FRAME frames. */
#include <math.h>
#include <stdio.h>

#include "import/internal.h"

typedef struct key_walk {
    double step;        /* smallest positive spacing of two keys in one list, in ticks */
    double first, last; /* earliest and latest key, in ticks */
    uint32_t num;       /* keys seen */
} key_walk;

static void walk(key_walk *w, const double *time, size_t stride, uint32_t n)
{
    for (uint32_t i = 0; i < n; i++) {
        double t = *(const double *)((const char *)time + stride * i);
        w->first = w->num ? fmin(w->first, t) : t;
        w->last = w->num++ ? fmax(w->last, t) : t;
        if (i > 0) {
            double d = t - *(const double *)((const char *)time + stride * (i - 1));
            if (d > 0 && !(d >= w->step)) w->step = d;
        }
    }
}

static void walk_all(const niff_import_animation *a, key_walk *w)
{
    w->step = INFINITY, w->first = w->last = 0.0, w->num = 0;
    for (uint32_t c = 0; c < a->morph_channel_num; c++) {
        const niff_import_morph_channel *ch = &a->morph_channel[c];
        walk(w, ch->key_num ? &ch->key[0].time : NULL, sizeof *ch->key, ch->key_num);
    }
    for (uint32_t c = 0; c < a->channel_num; c++) {
        const niff_import_channel *ch = &a->channel[c];
        walk(w, ch->position_num ? &ch->position[0].time : NULL, sizeof *ch->position,
             ch->position_num);
        walk(w, ch->rotation_num ? &ch->rotation[0].time : NULL, sizeof *ch->rotation,
             ch->rotation_num);
        walk(w, ch->scale_num ? &ch->scale[0].time : NULL, sizeof *ch->scale, ch->scale_num);
    }
}

/* 1 when every key of `time` lies a whole number of steps from 0; else 0
 * with the first that does not in *bad. */
static int on_grid(const double *time, size_t stride, uint32_t n, double step, uint32_t *bad)
{
    for (uint32_t i = 0; i < n; i++) {
        double q = *(const double *)((const char *)time + stride * i) / step;
        if (!(fabs(q - floor(q + 0.5)) <= NIFFI_IMPORT_FRAME_EPS)) {
            *bad = i;
            return 0;
        }
    }
    return 1;
}

/* 1 when every key of the animation lies on the grid of `step`; else 0
 * with *err naming the first that does not. */
static int all_on_grid(niffi_import *im, uint32_t ai, const niff_import_animation *a, double step)
{
    for (uint32_t c = 0; c < a->morph_channel_num; c++) {
        const niff_import_morph_channel *ch = &a->morph_channel[c];
        uint32_t bad = 0;
        if (!on_grid(ch->key_num ? &ch->key[0].time : NULL, sizeof *ch->key, ch->key_num, step,
                     &bad)) {
            char message[200];
            snprintf(message, sizeof message,
                     "the source's keys are not evenly spaced (this key is not a whole number of "
                     "%.9g-tick spacings from 0), so there is no source rate: give "
                     "seconds_per_frame (--fps F)",
                     step);
            return niffi_import_fail(im, NIFF_E_INVALID_ARGUMENT, message,
                                     "animation[%u].morph_channel[%u].key[%u]", ai, c, bad);
        }
    }
    for (uint32_t c = 0; c < a->channel_num; c++) {
        const niff_import_channel *ch = &a->channel[c];
        uint32_t bad = 0;
        const char *list = NULL;
        if (!on_grid(ch->position_num ? &ch->position[0].time : NULL, sizeof *ch->position,
                     ch->position_num, step, &bad))
            list = "position";
        else if (!on_grid(ch->rotation_num ? &ch->rotation[0].time : NULL, sizeof *ch->rotation,
                          ch->rotation_num, step, &bad))
            list = "rotation";
        else if (!on_grid(ch->scale_num ? &ch->scale[0].time : NULL, sizeof *ch->scale,
                          ch->scale_num, step, &bad))
            list = "scale";
        if (list) {
            char message[200];
            snprintf(message, sizeof message,
                     "the source's keys are not evenly spaced (this key is not a whole number of "
                     "%.9g-tick spacings from 0), so there is no source rate: give "
                     "seconds_per_frame (--fps F)",
                     step);
            return niffi_import_fail(im, NIFF_E_INVALID_ARGUMENT, message,
                                     "animation[%u].channel[%u].%s[%u]", ai, c, list, bad);
        }
    }
    return 1;
}

/* The source's key spacing in ticks (0: no two keys of a list differ in
 * time), or -1 with *err set when the keys are not on one grid. */
static double source_step(niffi_import *im, uint32_t ai, const niff_import_animation *a)
{
    key_walk w;
    walk_all(a, &w);
    if (!isfinite(w.step)) return 0.0;
    if (!all_on_grid(im, ai, a, w.step)) return -1.0;
    /* the smallest spacing carries the keys' rounding: the grid's own
     * spacing is the farthest key's time over its number of steps */
    double far = fmax(fabs(w.first), fabs(w.last)), n = floor(far / w.step + 0.5);
    if (n < 1.0) return w.step;
    return all_on_grid(im, ai, a, far / n) ? far / n : -1.0;
}

double niffi_import_last_tick(const niff_import_animation *a)
{
    key_walk w;
    walk_all(a, &w);
    return w.num ? w.last : 0.0;
}

int niffi_import_frames(niffi_import *im, uint32_t ai, const niff_import_animation *a,
                        double *frames_per_tick)
{
    niff_import_report *r = im->report;
    double tps = a->ticks_per_second > 0.0 ? a->ticks_per_second : 25.0;
    double spf = im->opts.seconds_per_frame;
    if (spf == 0.0) spf = NIFF_IMPORT_SECONDS_PER_FRAME;
    if (im->opts.flags & NIFF_IMPORT_SOURCE_RATE) {
        double step = source_step(im, ai, a);
        if (step < 0.0) return 0;
        if (step == 0.0) {
            spf = NIFF_IMPORT_SECONDS_PER_FRAME;
            niffi_import_note(im, "the animation's keys have no spacing (no list has two times): "
                                  "frames of 1/30 s");
        } else {
            spf = step / tps;
            niffi_import_note(im,
                              "frames at the source's key rate: %.9g per second (keys %.9g "
                              "ticks apart at %.9g ticks per second)",
                              1.0 / spf, step, tps);
        }
        if (!(spf >= NIFF_IMPORT_MIN_SECONDS_PER_FRAME)) {
            char message[160];
            snprintf(message, sizeof message,
                     "the source's keys are %.9g s apart: more than 10^6 frames a second", spf);
            return niffi_import_fail(im, NIFF_E_INVALID_ARGUMENT, message, "animation[%u]", ai);
        }
    }
    /* every key's frame, as a float time (niff_pose_set_time), must be exact */
    key_walk w;
    walk_all(a, &w);
    *frames_per_tick = 1.0 / (tps * spf);
    double last = w.num ? w.last * *frames_per_tick : 0.0;
    if (!(last <= (double)NIFF_IMPORT_MAX_FRAME)) {
        char message[200];
        snprintf(message, sizeof message,
                 "the last key (%.9g s) would be frame %.9g at %.9g s per frame: beyond frame "
                 "2^24 (NIFF_IMPORT_MAX_FRAME)",
                 w.last / tps, last, spf);
        return niffi_import_fail(im, NIFF_E_INVALID_ARGUMENT, message, "%s",
                                 "opts.seconds_per_frame");
    }
    /* NIFF key frames are whole numbers: a clip whose last key falls between
     * two frames plays on to the next one (docs/decisions.md, "Clip ends") */
    double slack = 1e-4 + 1e-6 * last, whole = niffi_import_clip_end(last);
    char which[32] = "";
    if (im->opts.animation == NIFF_IMPORT_ALL_ANIMATIONS)
        snprintf(which, sizeof which, "animation %u: ", ai);
    if (w.num && whole - last > slack)
        niffi_import_note(im,
                          "%sthe clip ends at %.9g s (frame %.9g), between whole frames: NIFF "
                          "keys are on whole frames, so it ends at frame %.0f (%.9g s), %.3g s "
                          "later",
                          which, w.last / tps, last, whole, whole * spf, (whole - last) * spf);
    r->seconds_per_frame = spf;
    double rate = floor(1.0 / spf + 0.5);
    r->frame_rate = (uint32_t)rate; /* at most 10^6 */
    return 1;
}

static int add_frame(uint32_t *out, uint32_t *num, double f)
{
    uint32_t v = f <= 0.0 ? 0u : f >= 4294967294.0 ? 4294967294u : (uint32_t)f;
    if (*num && out[*num - 1] >= v) return out[*num - 1] == v;
    out[(*num)++] = v;
    return 1;
}

uint32_t niffi_import_key_frames(const double *time, size_t stride, uint32_t n,
                                 double frames_per_tick, uint32_t *out)
{
    uint32_t num = 0;
    for (uint32_t i = 0; i < n; i++) {
        double f = *(const double *)((const char *)time + stride * i) * frames_per_tick;
        double r = floor(f + 0.5);
        if (fabs(f - r) <= NIFFI_IMPORT_FRAME_EPS) {
            add_frame(out, &num, r);
        } else {
            add_frame(out, &num, floor(f));
            add_frame(out, &num, floor(f) + 1.0);
        }
    }
    return num;
}

uint32_t niffi_import_clip_end(double frame)
{
    double whole = ceil(frame - (1e-4 + 1e-6 * frame));
    return whole <= 0.0 ? 0u : whole >= 4294967294.0 ? 4294967294u : (uint32_t)whole;
}
