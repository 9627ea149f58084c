/* Animation as NIFF 2.0 channels (docs/import.md, "Animation").
 *
 * Every Obj whose pose differs from its STATIC Anim (the bind pose) gets the
 * channels RotateX/Y/Z, Translation, ClassicalScale and UniqueScale: the
 * animated nodes their keys, the others one CONST key holding the rest
 * transform (where it differs from the bind pose), so that the file
 * evaluates to what the description does at every time. The scale is
 * classical (inherited as the matrix products of the description are);
 * UniqueScale holds 1 so that the STATIC Anim's scale, which the runtime
 * reads as a unique scale, does not apply twice. A node with a non-uniform
 * bind-pose scale gets channels for the same reason (unique and classical
 * scale differ only then).
 *
 * Frames are 1/30 s by default (NIFF_IMPORT_SECONDS_PER_FRAME, the glTF
 * exporter's and the N64 runtime's frame), else what frames.c settles
 * (opts.seconds_per_frame, or the source's key rate): a source key at t
 * seconds is at frame t / seconds_per_frame. Keys are whole frames, so a
 * source key between two frames is bracketed by keys at both (the source
 * sampled there), and the frame between them only approximates the source
 * (anim_fit_error says how well).
 *
 * Translation and scale interpolate linearly in the description and in
 * NIFF: LINEAR keys at the source's keys are exact (across a frame holding
 * a source key, a HERMITE segment with least-squares slopes). Rotation keys
 * interpolate spherically, which Euler angles cannot follow exactly: each
 * stretch between two keys is fitted with HERMITE keys (the slopes the
 * source has at its ends) and split at whole frames until its rotation
 * error is below ROT_TOL. Where the slopes on the two sides of a key differ,
 * the key is written twice at the same frame, once with each slope (the
 * builder's "break"). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "import/internal.h"
#include "util/alloc.h"
#include "util/grow.h"

#define ROT_TOL   1e-6 /* radians: the largest rotation error a fitted segment may have */
#define SLOPE_EPS 1e-7 /* radians per frame: slopes this close are one */
#define WALK_STEP 0.1  /* radians: Euler angles are followed in steps this small */

/* ---- the source -------------------------------------------------------------- */

static const niff_import_channel *channel_of(const niffi_import *im, uint32_t node)
{
    const niff_import_animation *a = im->anim;
    if (!a || node >= im->scene->node_num) return NULL;
    for (uint32_t c = 0; c < a->channel_num; c++)
        if (a->channel[c].node == node) return &a->channel[c];
    return NULL;
}

typedef struct node_src {
    const niff_allocator *alloc;
    const niff_import_channel *ch;
    double rest_t[3], rest_q[4], rest_s[3];
    double frames_per_tick;
    double size; /* model size: translation errors count relative to it */
} node_src;

/* The key a segment starts at: the last key before `ticks` (side > 0: at or
 * before), or 0. Binary search: keys are in time order. */
static uint32_t segment_of(const double *time, size_t stride, uint32_t n, double ticks, int side)
{
    uint32_t lo = 0, hi = n; /* the first key not before ticks lies in [lo, hi] */
    while (lo < hi) {
        uint32_t mid = lo + (hi - lo) / 2;
        double t = *(const double *)((const char *)time + stride * mid);
        if (t < ticks || (side > 0 && t == ticks))
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo > 0 ? lo - 1 : 0;
}

/* Value of a vector key list at `ticks`; side < 0 takes the first of keys
 * at one time (the left limit), side > 0 the last. */
static void vec_at(const niff_import_vec_key *k, uint32_t n, const double rest[3], double ticks,
                   int side, double out[3])
{
    if (n == 0) {
        memcpy(out, rest, 3 * sizeof *out);
        return;
    }
    uint32_t i = segment_of(&k[0].time, sizeof *k, n, ticks, side);
    if (i + 1 >= n || ticks <= k[i].time) {
        const niff_import_vec_key *x = ticks <= k[0].time && side < 0 ? &k[0] : &k[i];
        for (int c = 0; c < 3; c++) out[c] = x->value[c];
        return;
    }
    double u = (ticks - k[i].time) / (k[i + 1].time - k[i].time);
    for (int c = 0; c < 3; c++)
        out[c] = k[i].value[c] + ((double)k[i + 1].value[c] - k[i].value[c]) * u;
}

static void quat_at(const niff_import_quat_key *k, uint32_t n, const double rest[4], double ticks,
                    int side, double out[4])
{
    if (n == 0) {
        memcpy(out, rest, 4 * sizeof *out);
        return;
    }
    uint32_t i = segment_of(&k[0].time, sizeof *k, n, ticks, side);
    double a[4], b[4];
    if (i + 1 >= n || ticks <= k[i].time) {
        const niff_import_quat_key *x = ticks <= k[0].time && side < 0 ? &k[0] : &k[i];
        for (int c = 0; c < 4; c++) a[c] = x->value[c];
        niffi_quat_slerp(a, a, 0.0, out);
        return;
    }
    for (int c = 0; c < 4; c++) a[c] = k[i].value[c], b[c] = k[i + 1].value[c];
    niffi_quat_slerp(a, b, (ticks - k[i].time) / (k[i + 1].time - k[i].time), out);
}

static void rot_at(const node_src *s, double frame, int side, double r[9])
{
    double q[4];
    quat_at(s->ch ? s->ch->rotation : NULL, s->ch ? s->ch->rotation_num : 0, s->rest_q,
            frame / s->frames_per_tick, side, q);
    niffi_quat_to_rot(q, r);
}

/* ---- rotation order ----------------------------------------------------------- */

static double worst_lock(const niffi_import *im, uint32_t node, uint32_t order)
{
    const niffi_import_node *n = &im->node[node];
    const niff_import_channel *ch = channel_of(im, node);
    double r[9], worst;
    niffi_m4_rotation(n->bind_local, r);
    worst = niffi_euler_lock(r, order);
    niffi_m4_rotation(n->rest_local, r);
    worst = fmax(worst, niffi_euler_lock(r, order));
    for (uint32_t k = 0; ch && k < ch->rotation_num; k++) {
        double q[4] = {ch->rotation[k].value[0], ch->rotation[k].value[1], ch->rotation[k].value[2],
                       ch->rotation[k].value[3]};
        niffi_quat_to_rot(q, r);
        worst = fmax(worst, niffi_euler_lock(r, order));
    }
    return worst;
}

uint32_t niffi_import_rot_order(const niffi_import *im, uint32_t node)
{
    /* XYZ, the order every real file uses, unless a rotation the node takes
     * is within about 8 degrees of its gimbal lock; then the order whose
     * worst case is farthest from it */
    static const uint32_t orders[6] = {NIFF_ANIM_ROT_ORDER_XYZ, NIFF_ANIM_ROT_ORDER_XZY,
                                       NIFF_ANIM_ROT_ORDER_YXZ, NIFF_ANIM_ROT_ORDER_YZX,
                                       NIFF_ANIM_ROT_ORDER_ZXY, NIFF_ANIM_ROT_ORDER_ZYX};
    double best = worst_lock(im, node, orders[0]);
    uint32_t order = orders[0];
    if (best < 0.99) return order;
    for (int i = 1; i < 6; i++) {
        double w = worst_lock(im, node, orders[i]);
        if (w < best) best = w, order = orders[i];
    }
    return order;
}

/* ---- keys ------------------------------------------------------------------ */

typedef struct rot_key {
    uint32_t frame;
    double e[3], d[3];
} rot_key;

typedef struct rot_fit {
    const node_src *src;
    const niff_allocator *alloc;
    uint32_t order;
    rot_key *key;
    uint32_t num;
    size_t cap;
    double worst;
    int oom;
} rot_fit;

static void push_key(rot_fit *fit, uint32_t frame, const double e[3], const double d[3])
{
    if (niffi_grow(fit->alloc, &fit->key, &fit->cap, (size_t)fit->num + 1, 16, 0) != NIFF_E_OK) {
        fit->oom = 1;
        return;
    }
    rot_key *k = &fit->key[fit->num++];
    k->frame = frame;
    memcpy(k->e, e, sizeof k->e);
    memcpy(k->d, d, sizeof k->d);
}

/* Euler angles at `to`, followed from (from, e_from) in small steps so that
 * they stay continuous; from and to lie in one source segment. */
static void euler_walk(const rot_fit *fit, double from, const double e_from[3], double to, int side,
                       double e[3])
{
    double r0[9], r1[9], near[3];
    rot_at(fit->src, from, side, r0);
    rot_at(fit->src, to, side, r1);
    int steps = (int)ceil(niffi_rot_angle_between(r0, r1) / WALK_STEP);
    if (steps < 1) steps = 1;
    memcpy(near, e_from, sizeof near);
    for (int i = 1; i <= steps; i++) {
        double r[9];
        rot_at(fit->src, from + (to - from) * i / steps, side, r);
        niffi_euler_from_rot(r, fit->order, near, e);
        memcpy(near, e, sizeof near);
    }
}

/* The slope of the Euler angles at f inside [a, b]: one-sided at the ends. */
static void slope(const rot_fit *fit, double a, double b, double f, const double e[3], double d[3])
{
    double h = fmin(1e-3, (b - a) / 4.0), e1[3], e2[3];
    if (f - a < 2 * h) {
        euler_walk(fit, f, e, f + h, 1, e1);
        euler_walk(fit, f, e, f + 2 * h, 1, e2);
        for (int c = 0; c < 3; c++) d[c] = (-3 * e[c] + 4 * e1[c] - e2[c]) / (2 * h);
    } else if (b - f < 2 * h) {
        euler_walk(fit, f, e, f - h, -1, e1);
        euler_walk(fit, f, e, f - 2 * h, -1, e2);
        for (int c = 0; c < 3; c++) d[c] = (3 * e[c] - 4 * e1[c] + e2[c]) / (2 * h);
    } else {
        euler_walk(fit, f, e, f + h, 1, e1);
        euler_walk(fit, f, e, f - h, 1, e2);
        for (int c = 0; c < 3; c++) d[c] = (e1[c] - e2[c]) / (2 * h);
    }
}

/* Largest rotation error of the HERMITE segment (a, ea, da) - (b, eb, db)
 * (the curve niff's pose evaluates) against the source. */
static double segment_error(const rot_fit *fit, double a, const double ea[3], const double da[3],
                            double b, const double eb[3], const double db[3])
{
    double worst = 0.0, span = b - a;
    for (int k = 1; k < 8; k++) {
        double u = k / 8.0, u2 = u * u, u3 = u2 * u, e[3], r[9], s[9];
        double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2,
               h11 = u3 - u2;
        for (int c = 0; c < 3; c++)
            e[c] = h00 * ea[c] + h10 * span * da[c] + h01 * eb[c] + h11 * span * db[c];
        niffi_rot_from_euler(r, e, fit->order);
        rot_at(fit->src, a + span * u, 1, s);
        worst = fmax(worst, niffi_rot_angle_between(r, s));
    }
    return worst;
}

/* Fits [a, b] (whole frames, no source key inside), appending the keys
 * strictly inside it. */
static void fit_segment(rot_fit *fit, uint32_t a, const double ea[3], const double da[3],
                        uint32_t b, const double eb[3], const double db[3], int depth)
{
    double err = segment_error(fit, a, ea, da, b, eb, db);
    if (err <= ROT_TOL || b - a < 2 || depth > 40) {
        fit->worst = fmax(fit->worst, err);
        return;
    }
    uint32_t m = a + (b - a) / 2;
    double em[3], dm[3];
    euler_walk(fit, a, ea, m, 1, em);
    slope(fit, a, b, m, em, dm);
    fit_segment(fit, a, ea, da, m, em, dm, depth + 1);
    push_key(fit, m, em, dm);
    fit_segment(fit, m, em, dm, b, eb, db, depth + 1);
}

static int same3(const double a[3], const double b[3], double eps)
{
    return fabs(a[0] - b[0]) <= eps && fabs(a[1] - b[1]) <= eps && fabs(a[2] - b[2]) <= eps;
}

/* A key list's frames: every source key on a whole frame is a break there;
 * one between frames is bracketed by breaks at the frames on both sides.
 * smooth[i] says whether the stretch from f[i] to f[i + 1] holds no source
 * key (then the source is one interpolation there and can be fitted as
 * closely as wanted). */
typedef struct breaks {
    const niff_allocator *alloc;
    uint32_t *f;
    unsigned char *smooth;
    uint32_t num;
} breaks;

static int make_breaks(const node_src *s, const double *times, size_t stride, uint32_t n, breaks *b)
{
    b->num = 0;
    b->alloc = s->alloc;
    b->f = niffi_malloc(s->alloc, ((size_t)n * 2 + 1) * sizeof *b->f);
    b->smooth = niffi_malloc(s->alloc, ((size_t)n * 2 + 1) * sizeof *b->smooth);
    if (!b->f || !b->smooth) return 0;
    b->num = niffi_import_key_frames(times, stride, n, s->frames_per_tick, b->f);
    for (uint32_t i = 0; i + 1 < b->num; i++) b->smooth[i] = 1;
    uint32_t i = 0; /* keys and breaks both ascend: one walk */
    for (uint32_t k = 0; k < n && b->num > 1; k++) {
        double f = *(const double *)((const char *)times + stride * k) * s->frames_per_tick;
        if (fabs(f - floor(f + 0.5)) <= NIFFI_IMPORT_FRAME_EPS) f = floor(f + 0.5);
        while (i + 2 < b->num && f >= b->f[i + 1]) i++;
        if (f > b->f[i] && f < b->f[i + 1]) b->smooth[i] = 0;
    }
    return 1;
}

static void free_breaks(breaks *b)
{
    niffi_free(b->alloc, b->f);
    niffi_free(b->alloc, b->smooth);
}

/* A stretch with a source key inside (a frame the key falls within): the
 * source has a kink there that one cubic cannot follow, so instead of the
 * end slopes the cubic takes the slopes that fit the source best (least
 * squares of the Euler angles at 31 points; the keys at a and b become
 * breaks where these differ from the neighbours'). */
static void best_slopes(const rot_fit *fit, double a, const double ea[3], double da[3], double b,
                        const double eb[3], double db[3])
{
    double span = b - a, m00 = 0, m01 = 0, m11 = 0, r0[3] = {0}, r1[3] = {0}, prev[3], e[3];
    memcpy(prev, ea, sizeof prev);
    for (int k = 1; k < 32; k++) {
        double u = k / 32.0, u2 = u * u, u3 = u2 * u;
        double h00 = 2 * u3 - 3 * u2 + 1, h10 = (u3 - 2 * u2 + u) * span, h01 = -2 * u3 + 3 * u2,
               h11 = (u3 - u2) * span;
        euler_walk(fit, a + span * (k - 1) / 32.0, prev, a + span * u, 1, e);
        memcpy(prev, e, sizeof prev);
        m00 += h10 * h10, m01 += h10 * h11, m11 += h11 * h11;
        for (int c = 0; c < 3; c++) {
            double r = e[c] - h00 * ea[c] - h01 * eb[c];
            r0[c] += h10 * r, r1[c] += h11 * r;
        }
    }
    double det = m00 * m11 - m01 * m01;
    if (!(fabs(det) > 0)) return;
    for (int c = 0; c < 3; c++) {
        da[c] = (m11 * r0[c] - m01 * r1[c]) / det;
        db[c] = (m00 * r1[c] - m01 * r0[c]) / det;
    }
}

/* Rotation keys for one node: a key at every break, the smooth stretches
 * between them fitted closely, the others (a source key inside a frame)
 * only measured. */
static void fit_rotation(rot_fit *fit, const breaks *br, const double near0[3])
{
    const node_src *s = fit->src;
    static const double zero[3] = {0, 0, 0};
    double r[9], e[3], ea[3], da[3], eb[3], db[3];
    uint32_t m = br->num;
    rot_at(s, m ? br->f[0] : 0.0, 1, r);
    niffi_euler_from_rot(r, fit->order, near0, e);
    if (m <= 1) {
        push_key(fit, m ? br->f[0] : 0, e, zero);
        return;
    }
    for (uint32_t j = 0; j + 1 < m; j++) {
        uint32_t a = br->f[j], b = br->f[j + 1];
        euler_walk(fit, a, e, a, 1, ea); /* the right limit at a, continuous with e */
        slope(fit, a, b, a, ea, da);
        euler_walk(fit, a, ea, b, -1, eb);
        slope(fit, a, b, b, eb, db);
        if (!br->smooth[j]) best_slopes(fit, a, ea, da, b, eb, db);
        rot_key *last = j > 0 && !fit->oom ? &fit->key[fit->num - 1] : NULL;
        if (last && same3(last->e, ea, 1e-9) && same3(last->d, da, SLOPE_EPS)) {
            for (int c = 0; c < 3; c++) last->d[c] = da[c] = 0.5 * (last->d[c] + da[c]);
        } else {
            push_key(fit, a, ea, da); /* the first key, or a break */
        }
        if (br->smooth[j])
            fit_segment(fit, a, ea, da, b, eb, db, 0);
        else
            fit->worst = fmax(fit->worst, segment_error(fit, a, ea, da, b, eb, db));
        push_key(fit, b, eb, db);
        memcpy(e, eb, sizeof e);
    }
}

/* ---- writing the channels ------------------------------------------------------ */

static int add_rotation(niffi_import *im, uint32_t group, const rot_fit *fit)
{
    static const uint32_t channel[3] = {NIFF2_ANIM_CHANNEL_ROTATE_X, NIFF2_ANIM_CHANNEL_ROTATE_Y,
                                        NIFF2_ANIM_CHANNEL_ROTATE_Z};
    for (int c = 0; c < 3; c++) {
        for (uint32_t i = 0; i < fit->num; i++) {
            const rot_key *k = &fit->key[i];
            niff_rotate_key key;
            key.interpolation_type =
                fit->num == 1 ? NIFF2_INTERPOLATION_TYPE_CONST : NIFF2_INTERPOLATION_TYPE_HERMITE;
            key.key = k->frame;
            key.rotate_angle = (float)k->e[c];
            key.differential_rotate_angle = (float)k->d[c];
            if (niff_add_rotate_key(im->f, group, channel[c], &key, im->err) == NIFF_NONE) return 0;
        }
    }
    im->report->anim_key_num += 3 * fit->num;
    return 1;
}

/* Translation or ClassicalScale at the breaks: LINEAR where the source is
 * one interpolation (exact), HERMITE with least-squares slopes across a
 * frame that holds a source key (the source's kink), one CONST key when
 * nothing moves. Returns the largest error between the breaks in *worst
 * (translation relative to the model size, scale as it is). */
typedef struct vec_seg {
    uint32_t interp;
    double d0[3], d1[3]; /* HERMITE: slopes at its start and end, per frame */
} vec_seg;

static void vec_best_slopes(const node_src *s, const niff_import_vec_key *k, uint32_t n,
                            const double rest[3], double a, double b, vec_seg *g, double unit,
                            double *worst)
{
    double span = b - a, m00 = 0, m01 = 0, m11 = 0, r0[3] = {0}, r1[3] = {0}, va[3], vb[3];
    double src[31][3], h[31][4];
    vec_at(k, n, rest, a / s->frames_per_tick, 1, va);
    vec_at(k, n, rest, b / s->frames_per_tick, -1, vb);
    for (int q = 0; q < 31; q++) {
        double u = (q + 1) / 32.0, u2 = u * u, u3 = u2 * u;
        h[q][0] = 2 * u3 - 3 * u2 + 1, h[q][1] = (u3 - 2 * u2 + u) * span;
        h[q][2] = -2 * u3 + 3 * u2, h[q][3] = (u3 - u2) * span;
        vec_at(k, n, rest, (a + span * u) / s->frames_per_tick, 1, src[q]);
        m00 += h[q][1] * h[q][1], m01 += h[q][1] * h[q][3], m11 += h[q][3] * h[q][3];
        for (int c = 0; c < 3; c++) {
            double r = src[q][c] - h[q][0] * va[c] - h[q][2] * vb[c];
            r0[c] += h[q][1] * r, r1[c] += h[q][3] * r;
        }
    }
    double det = m00 * m11 - m01 * m01;
    g->interp = NIFF2_INTERPOLATION_TYPE_HERMITE;
    for (int c = 0; c < 3; c++) {
        g->d0[c] = det != 0 ? (m11 * r0[c] - m01 * r1[c]) / det : 0;
        g->d1[c] = det != 0 ? (m00 * r1[c] - m01 * r0[c]) / det : 0;
    }
    for (int q = 0; q < 31; q++)
        for (int c = 0; c < 3; c++) {
            double fit =
                h[q][0] * va[c] + h[q][1] * g->d0[c] + h[q][2] * vb[c] + h[q][3] * g->d1[c];
            *worst = fmax(*worst, fabs(fit - src[q][c]) / unit);
        }
}

static int put_vector_key(niffi_import *im, uint32_t group, int scale, uint32_t interp,
                          uint32_t frame, const double v[3], const double d[3])
{
    im->report->anim_key_num++;
    if (scale) {
        niff_scale_key key = {interp,      frame,       (float)v[0], (float)v[1],
                              (float)v[2], (float)d[0], (float)d[1], (float)d[2]};
        return niff_add_scale_key(im->f, group, NIFF2_ANIM_CHANNEL_CLASSICAL_SCALE, &key,
                                  im->err) != NIFF_NONE;
    }
    niff_translation_key key = {interp,      frame,       (float)v[0], (float)v[1],
                                (float)v[2], (float)d[0], (float)d[1], (float)d[2]};
    return niff_add_translation_key(im->f, group, &key, im->err) != NIFF_NONE;
}

static int add_vector(niffi_import *im, uint32_t group, const node_src *s,
                      const niff_import_vec_key *k, uint32_t n, const double rest[3], int scale,
                      double *worst)
{
    static const double zero[3] = {0, 0, 0};
    breaks br;
    memset(&br, 0, sizeof br);
    if (!make_breaks(s, n ? &k[0].time : NULL, sizeof *k, n, &br)) {
        free_breaks(&br);
        return niffi_import_fail(im, NIFF_E_OUT_OF_MEMORY, "out of memory", "%s", "import");
    }
    int constant = 1;
    for (uint32_t i = 1; i < n; i++)
        for (int c = 0; c < 3; c++)
            if (k[i].value[c] != k[0].value[c]) constant = 0;
    if (n == 0)
        br.num = 1, br.f[0] = 0;
    else if (br.num <= 1 || constant)
        br.num = 1;
    double unit = scale ? 1.0 : s->size;
    int ok = 1;
    vec_seg in = {NIFF2_INTERPOLATION_TYPE_LINEAR, {0}, {0}}, out;
    for (uint32_t i = 0; i < br.num && ok; i++) {
        double ticks = br.f[i] / s->frames_per_tick, l[3], v[3];
        vec_at(k, n, rest, ticks, -1, l);
        vec_at(k, n, rest, ticks, 1, v);
        out.interp = br.num == 1 ? NIFF2_INTERPOLATION_TYPE_CONST : NIFF2_INTERPOLATION_TYPE_LINEAR;
        if (i + 1 < br.num && !br.smooth[i])
            vec_best_slopes(s, k, n, rest, br.f[i], br.f[i + 1], &out, unit, worst);
        int in_h = in.interp == NIFF2_INTERPOLATION_TYPE_HERMITE,
            out_h = out.interp == NIFF2_INTERPOLATION_TYPE_HERMITE;
        if (!same3(l, v, 0.0) || (in_h && out_h && !same3(in.d1, out.d0, 1e-9))) {
            /* a step, or two slopes: the segment before ends at the first key */
            ok = put_vector_key(im, group, scale, NIFF2_INTERPOLATION_TYPE_LINEAR, br.f[i], l,
                                in_h ? in.d1 : zero) &&
                 put_vector_key(im, group, scale, out.interp, br.f[i], v, out_h ? out.d0 : zero);
        } else {
            ok = put_vector_key(im, group, scale, out.interp, br.f[i], v,
                                out_h  ? out.d0
                                : in_h ? in.d1
                                       : zero);
        }
        in = out;
    }
    free_breaks(&br);
    return ok;
}

void niffi_import_rest_trs(const double m[16], double t[3], double q[4], double s[3])
{
    niffi_trs x;
    double r[9];
    x.order = NIFF_ANIM_ROT_ORDER_XYZ;
    niffi_m4_to_trs(m, NULL, &x);
    memcpy(t, x.t, sizeof x.t);
    memcpy(s, x.s, sizeof x.s);
    niffi_rot_from_euler(r, x.e, x.order);
    niffi_rot_to_quat(r, q);
}

/* The rest transform as the source's T, R (quaternion), S. */
static void rest_of(const niffi_import_node *n, node_src *s)
{
    niffi_import_rest_trs(n->rest_local, s->rest_t, s->rest_q, s->rest_s);
}

static int node_channels(niffi_import *im, uint32_t node, double frames_per_tick)
{
    niffi_import_node *n = &im->node[node];
    const niff_import_channel *ch = channel_of(im, node);
    node_src s;
    memset(&s, 0, sizeof s);
    s.ch = ch;
    s.frames_per_tick = frames_per_tick;
    s.size = im->size;
    s.alloc = &im->opts.allocator;
    rest_of(n, &s);
    /* without animation, only a rest pose that differs from the bind pose */
    if (!ch) {
        double d = 0.0;
        for (int r = 0; r < 3; r++) {
            for (int c = 0; c < 3; c++)
                d = fmax(d, fabs(n->rest_local[r * 4 + c] - n->bind_local[r * 4 + c]));
            d = fmax(d, fabs(n->rest_local[r * 4 + 3] - n->bind_local[r * 4 + 3]) / im->size);
        }
        /* the STATIC Anim's scale is the runtime's unique scale (docs/eval.md), which
         * matches the description's matrix products only when it is uniform */
        const double *sc = n->bind_trs.s;
        double big = fmax(fabs(sc[0]), fmax(fabs(sc[1]), fabs(sc[2])));
        int uniform = fabs(sc[0] - sc[1]) <= 1e-6 * big && fabs(sc[0] - sc[2]) <= 1e-6 * big;
        if (d <= 1e-6 && uniform) return 1;
        if (d > 1e-6) im->report->bind_channel_node_num++;
    } else {
        im->report->animated_node_num++;
    }
    uint32_t group = im->f->obj_list.obj[n->obj].obj_anim_link;
    rot_fit fit;
    memset(&fit, 0, sizeof fit);
    fit.src = &s;
    fit.alloc = &im->opts.allocator;
    fit.order = n->bind_trs.order;
    uint32_t rn = ch ? ch->rotation_num : 0;
    breaks br;
    memset(&br, 0, sizeof br);
    int ok = make_breaks(&s, rn ? &ch->rotation[0].time : NULL, sizeof *ch->rotation, rn, &br);
    if (ok) fit_rotation(&fit, &br, n->bind_trs.e);
    free_breaks(&br);
    ok = ok && !fit.oom;
    if (!ok) niffi_import_fail(im, NIFF_E_OUT_OF_MEMORY, "out of memory", "%s", "import");
    if (ok) ok = add_rotation(im, group, &fit);
    double worst = fit.worst;
    if (ok)
        ok = add_vector(im, group, &s, ch ? ch->position : NULL, ch ? ch->position_num : 0,
                        s.rest_t, 0, &worst);
    if (ok)
        ok = add_vector(im, group, &s, ch ? ch->scale : NULL, ch ? ch->scale_num : 0, s.rest_s, 1,
                        &worst);
    if (ok) { /* the channels' scale is classical: no unique scale from the STATIC Anim */
        niff_scale_key one = {NIFF2_INTERPOLATION_TYPE_CONST, 0, 1, 1, 1, 0, 0, 0};
        ok = niff_add_scale_key(im->f, group, NIFF2_ANIM_CHANNEL_UNIQUE_SCALE, &one, im->err) !=
             NIFF_NONE;
        im->report->anim_key_num++;
    }
    im->report->anim_fit_error = fmax(im->report->anim_fit_error, worst);
    niffi_free(&im->opts.allocator, fit.key);
    return ok;
}

int niffi_import_timing(niffi_import *im)
{
    const niff_import_scene *s = im->scene;
    im->frames_per_tick = 1.0;
    im->anim = NULL;
    int all = im->opts.animation == NIFF_IMPORT_ALL_ANIMATIONS;
    if (!(im->opts.flags & NIFF_IMPORT_NO_ANIMATION) && s->animation_num > 0)
        im->anim = all ? NULL : &s->animation[im->opts.animation];
    if (all && !(im->opts.flags & NIFF_IMPORT_NO_ANIMATION) && s->animation_num > 0) {
        for (uint32_t i = 0; i < s->animation_num; i++)
            if (s->animation[i].ticks_per_second <= 0.0) {
                niffi_import_note(im, "animation %u has no ticks per second: 25 assumed", i);
                break;
            }
        return niffi_import_clips(im);
    }
    const niff_import_animation *a = im->anim;
    if (a) {
        if (a->ticks_per_second <= 0.0)
            niffi_import_note(im, "animation has no ticks per second: 25 assumed");
        uint32_t seen = 0;
        double off_unit = 0.0;
        for (uint32_t c = 0; c < a->channel_num; c++) {
            if (channel_of(im, a->channel[c].node) != &a->channel[c]) seen++;
            for (uint32_t k = 0; k < a->channel[c].rotation_num; k++) {
                const float *q = a->channel[c].rotation[k].value;
                double l = sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2] +
                                (double)q[3] * q[3]);
                off_unit = fmax(off_unit, fabs(l - 1.0));
            }
        }
        for (uint32_t c = 0; c < a->morph_channel_num; c++)
            for (uint32_t d = 0; d < c; d++)
                if (a->morph_channel[d].node == a->morph_channel[c].node) {
                    seen++;
                    break;
                }
        if (off_unit > 1e-5)
            niffi_import_note(im, "rotation keys up to %.2g off unit length: normalised", off_unit);
        if (seen)
            niffi_import_note(im, "%u animation channels repeat a node: the first is used", seen);
    }
    if (a && !niffi_import_frames(im, im->opts.animation, a, &im->frames_per_tick)) return 0;
    if (a) {
        niff_import_clip *c = &im->report->clip[im->report->clip_num++];
        snprintf(c->name, sizeof c->name, "%s", a->name ? a->name : "");
        c->animation = im->opts.animation;
        c->first_frame = 0;
        c->last_frame = niffi_import_clip_end(niffi_import_last_tick(a) * im->frames_per_tick);
    }
    if (s->animation_num > 1 && !(im->opts.flags & NIFF_IMPORT_NO_ANIMATION))
        niffi_import_note(im, "the scene has %u animations: only animation %u is imported",
                          s->animation_num, im->opts.animation);
    if (!a) im->report->frame_rate = NIFF_IMPORT_FRAME_RATE;
    return 1;
}

int niffi_import_animation(niffi_import *im)
{
    for (uint32_t i = 0; i < im->node_num; i++)
        if (!node_channels(im, i, im->frames_per_tick)) return 0;
    for (uint32_t g = 0; g < im->f->anim_list.anim_group_num; g++)
        im->f->anim_list.anim_group[g].frame_rate = im->report->frame_rate;
    if (im->anim && im->report->anim_fit_error > 1e-5)
        niffi_import_note(im,
                          "between whole frames (of %.6g s) the pose is within %.2g (radians, or "
                          "of the model size) of the source (keys between frames, or fast turns)",
                          im->report->seconds_per_frame, im->report->anim_fit_error);
    return 1;
}
