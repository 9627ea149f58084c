/* Sampling an AnimGroup at a frame (include/niff/eval.h, docs/eval.md
 * "Local transform"): NIFF 1.0 STATIC / FULL / KEY Anims and the NIFF 2.0
 * channels, into a niff_local_transform. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "niff/eval.h"

#include "eval/pose_internal.h"
#include "util/vec3.h"

/* NIFF 1.0 KEY interpolation (spec §3.14; eval/pose_internal.h). */
#define INTERPOLATION_STATIC  NIFFI_KEY_INTERP_STATIC
#define INTERPOLATION_LINEAR  NIFFI_KEY_INTERP_LINEAR
#define INTERPOLATION_SLOWIN  NIFFI_KEY_INTERP_SLOWIN
#define INTERPOLATION_SLOWOUT NIFFI_KEY_INTERP_SLOWOUT
#define INTERPOLATION_SLOW    NIFFI_KEY_INTERP_SLOW
/* NIFF 2.0 channel interpolation: NIFF2_INTERPOLATION_TYPE_* (niff/model.h). */
/* AnimGroup anim_type. */
#define ANIM_TYPE_STATIC        NIFFI_ANIM_TYPE_STATIC
#define ANIM_TYPE_FULL          NIFFI_ANIM_TYPE_FULL
#define ANIM_TYPE_KEY           NIFFI_ANIM_TYPE_KEY
#define ANIM_TYPE_BILLBOARD_OBJ 4u

void niffi_local_identity(niff_local_transform *l)
{
    memset(l, 0, sizeof *l);
    l->anim_rot_mtx_order = NIFF_ANIM_ROT_ORDER_XYZ;
    for (int k = 0; k < 3; k++) {
        l->rotate_matrix[k][k] = 1.0f;
        l->scale[k] = 1.0f;
        l->unique_scale[k] = 1.0f;
    }
}

const niff_anim *niffi_billboard_anim(const niff_anim_group *g)
{
    if (g->anim_num == 0) return NULL;
    if (g->anim_type == ANIM_TYPE_BILLBOARD_OBJ ||
        g->anim[0].anim_tag == NIFF_TAG_ANIM_BILLBOARD_OBJ)
        return &g->anim[0];
    return NULL;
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

/* The frame of key i of a key list: n records of `stride` bytes, each with
 * its uint32 frame `off` bytes in. */
static uint32_t key_frame(const void *keys, size_t stride, size_t off, uint32_t i)
{
    uint32_t k;
    memcpy(&k, (const unsigned char *)keys + (size_t)i * stride + off, sizeof k);
    return k;
}

/* How many of n keys, from the first, are in ascending order. */
static uint32_t keys_in_order(const void *keys, size_t stride, size_t off, uint32_t n)
{
    uint32_t i = 1;
    if (n == 0) return 0;
    while (i < n && key_frame(keys, stride, off, i) >= key_frame(keys, stride, off, i - 1)) i++;
    return i;
}

/* The segment of `frame` (which is later than key 0) as a scan from the
 * first key finds it, keys in order or not: i such that key i + 1 is the
 * first key after key 0 that is later than `frame` (i = n - 1 when there is
 * none). The first `sorted` keys are in ascending order (keys_in_order),
 * so over them that key is the first of [1, sorted) whose frame is later,
 * one index whatever way it is found: the one the last call found
 * (*cursor) or the next (forward play) when it is that key, else by binary
 * search. Only past them (a file whose keys go back in time) is the scan
 * needed. Flat in the time sampled: a long clip costs at most log2(keys)
 * steps at its end as at its start. */
static uint32_t find_later_key(const void *keys, size_t stride, size_t off, uint32_t n,
                               uint32_t sorted, uint32_t *cursor, float frame)
{
    uint32_t end = sorted < n ? sorted : n, lo = 1, hi;
    if (end < 1) end = 1;
    hi = end;
    for (uint32_t c = *cursor, t = 0; t < 2; t++, c++) {
        if (c < 1 || c > end) break;
        if ((c == 1 || !((float)key_frame(keys, stride, off, c - 1) > frame)) &&
            (c == end || (float)key_frame(keys, stride, off, c) > frame)) {
            lo = hi = c;
            break;
        }
    }
    while (lo < hi) { /* the first in [lo, hi) later than frame, else hi */
        uint32_t mid = lo + (hi - lo) / 2;
        if ((float)key_frame(keys, stride, off, mid) > frame)
            hi = mid;
        else
            lo = mid + 1;
    }
    *cursor = lo;
    if (lo == end)
        while (lo < n && !((float)key_frame(keys, stride, off, lo) > frame)) lo++;
    return lo - 1;
}

/* Segment of `frame` among n keys: i with key(i) <= frame < key(i+1) and
 * u in [0, 1); u = 0 before the first key, i = n-1 (u = 0) at or after the
 * last. */
static uint32_t find_segment(const niff_anim *keys, uint32_t n, uint32_t sorted, uint32_t *cursor,
                             float frame, float *u)
{
    uint32_t i;
    *u = 0.0f;
    if (n == 0 || !(frame > (float)keys[0].key)) return 0;
    i = find_later_key(keys, sizeof *keys, offsetof(niff_anim, key), n, sorted, cursor, frame);
    if (i + 1 < n) {
        float k0 = (float)keys[i].key, k1 = (float)keys[i + 1].key;
        if (k1 > k0) *u = (frame - k0) / (k1 - k0);
    }
    return i;
}

/* NIFF 1.0 Anims of a group at `frame` (spec §3.14). */
static trs sample_anims(const niff_anim_group *g, uint32_t sorted, uint32_t *cursor, float frame)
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
        uint32_t i = find_segment(g->anim, n, sorted, cursor, frame, &u);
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

/* Where every NIFF 2.0 key type keeps its frame. */
#define KEY_OFF offsetof(niff_rotate_key, key)
_Static_assert(offsetof(niff_translation_key, key) == KEY_OFF &&
                   offsetof(niff_scale_key, key) == KEY_OFF &&
                   offsetof(niff_rotate_axis_key, key) == KEY_OFF &&
                   offsetof(niff_orientation_xy_key, key) == KEY_OFF,
               "NIFF 2.0 keys keep their frame at one offset");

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
static void sample_channel(const void *keys, uint32_t n, size_t stride, uint32_t sorted,
                           uint32_t *cursor, chan_get_fn get, int dim, float frame, float *out)
{
    chan_key k0, k1;
    uint32_t i = 0;
    memset(&k0, 0, sizeof k0);
    memset(&k1, 0, sizeof k1);
    get(keys, 0, &k0);
    if (frame > (float)k0.key) {
        /* every key type has its frame at the same place (KEY_OFF) */
        i = find_later_key(keys, stride, KEY_OFF, n, sorted, cursor, frame);
        get(keys, i, &k0);
        if (i + 1 < n) get(keys, i + 1, &k1);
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
    niffi_cross3(x, y, z);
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

/* The group's key lists in the order of niffi_key_order. */
#define GROUP_KEYS(g, X)                                                          \
    X(NIFFI_KEYS_ROTATE_X, (g)->rotate_x, (g)->rotate_x_num)                      \
    X(NIFFI_KEYS_ROTATE_Y, (g)->rotate_y, (g)->rotate_y_num)                      \
    X(NIFFI_KEYS_ROTATE_Z, (g)->rotate_z, (g)->rotate_z_num)                      \
    X(NIFFI_KEYS_TRANSLATION, (g)->translation, (g)->translation_num)             \
    X(NIFFI_KEYS_CLASSICAL_SCALE, (g)->classical_scale, (g)->classical_scale_num) \
    X(NIFFI_KEYS_UNIQUE_SCALE, (g)->unique_scale, (g)->unique_scale_num)          \
    X(NIFFI_KEYS_ROTATE_AXIS, (g)->rotate_axis, (g)->rotate_axis_num)             \
    X(NIFFI_KEYS_ORIENTATION_XY, (g)->orientation_xy, (g)->orientation_xy_num)

void niffi_key_order_of(const niff_anim_group *g, niffi_key_order *o)
{
    for (int k = 0; k < NIFFI_KEYS_NUM; k++) o->cursor[k] = 1;
    o->sorted[NIFFI_KEYS_ANIM] =
        keys_in_order(g->anim, sizeof *g->anim, offsetof(niff_anim, key), g->anim_num);
#define IN_ORDER(slot, keys, num) \
    o->sorted[slot] = keys_in_order(keys, sizeof *(keys), KEY_OFF, num);
    GROUP_KEYS(g, IN_ORDER)
#undef IN_ORDER
}

int niffi_group_is_fixed(const niff_anim_group *g)
{
    /* one key: sample_anims and sample_channel give key 0 at any frame */
    int fixed = g->anim_num <= 1;
#define ONE_KEY(slot, keys, num) fixed = fixed && (num) <= 1;
    GROUP_KEYS(g, ONE_KEY)
#undef ONE_KEY
    return fixed;
}

/* The local transform of AnimGroup g at `frame` (docs/eval.md). The NIFF
 * 1.0 Anim scale is a unique scale in the runtime (inherited per local
 * axis), so it goes to unique_scale, as the UniqueScale channel does. */
void niffi_sample_group(const niff_anim_group *g, niffi_key_order *o, float frame,
                        niff_local_transform *l)
{
    niffi_key_order none; /* every list scanned from its first key */
    if (!o) {
        memset(&none, 0, sizeof none);
        o = &none;
    }
    niffi_local_identity(l);
    l->anim_rot_mtx_order = g->anim_rot_mtx_order;
    if (g->anim_num > 0 && !niffi_billboard_anim(g)) {
        trs a = sample_anims(g, o->sorted[NIFFI_KEYS_ANIM], &o->cursor[NIFFI_KEYS_ANIM], frame);
        memcpy(l->translate, a.t, sizeof a.t);
        memcpy(l->rotate, a.r, sizeof a.r);
        memcpy(l->unique_scale, a.s, sizeof a.s);
    }
#define CHANNEL(bit, keys, num, slot, get, dim, out)                                              \
    if (chan_on(g, bit, num))                                                                     \
    sample_channel(keys, num, sizeof *(keys), o->sorted[slot], &o->cursor[slot], get, dim, frame, \
                   out)
    CHANNEL(NIFF2_ANIM_CHANNEL_ROTATE_X, g->rotate_x, g->rotate_x_num, NIFFI_KEYS_ROTATE_X,
            get_rotate, 1, &l->rotate[0]);
    CHANNEL(NIFF2_ANIM_CHANNEL_ROTATE_Y, g->rotate_y, g->rotate_y_num, NIFFI_KEYS_ROTATE_Y,
            get_rotate, 1, &l->rotate[1]);
    CHANNEL(NIFF2_ANIM_CHANNEL_ROTATE_Z, g->rotate_z, g->rotate_z_num, NIFFI_KEYS_ROTATE_Z,
            get_rotate, 1, &l->rotate[2]);
    CHANNEL(NIFF2_ANIM_CHANNEL_TRANSLATION, g->translation, g->translation_num,
            NIFFI_KEYS_TRANSLATION, get_translation, 3, l->translate);
    CHANNEL(NIFF2_ANIM_CHANNEL_CLASSICAL_SCALE, g->classical_scale, g->classical_scale_num,
            NIFFI_KEYS_CLASSICAL_SCALE, get_scale, 3, l->scale);
    CHANNEL(NIFF2_ANIM_CHANNEL_UNIQUE_SCALE, g->unique_scale, g->unique_scale_num,
            NIFFI_KEYS_UNIQUE_SCALE, get_scale, 3, l->unique_scale);
    /* rotate_matrix = R_orientation_xy · R_rotate_axis (docs/eval.md) */
    if (chan_on(g, NIFF2_ANIM_CHANNEL_ROTATE_AXIS, g->rotate_axis_num)) {
        float v[4], m[3][3];
        CHANNEL(NIFF2_ANIM_CHANNEL_ROTATE_AXIS, g->rotate_axis, g->rotate_axis_num,
                NIFFI_KEYS_ROTATE_AXIS, get_rotate_axis, 4, v);
        axis_angle_matrix(v, m);
        mat3_mul(l->rotate_matrix, m, l->rotate_matrix);
    }
    if (chan_on(g, NIFF2_ANIM_CHANNEL_ORIENTATION_XY, g->orientation_xy_num)) {
        float v[6], m[3][3];
        CHANNEL(NIFF2_ANIM_CHANNEL_ORIENTATION_XY, g->orientation_xy, g->orientation_xy_num,
                NIFFI_KEYS_ORIENTATION_XY, get_orientation_xy, 6, v);
        orientation_matrix(v, m);
        mat3_mul(l->rotate_matrix, m, l->rotate_matrix);
    }
#undef CHANNEL
}
