/* Sampling an AnimGroup at a frame (include/niff/eval.h, docs/eval.md
 * "Local transform"): NIFF 1.0 STATIC / FULL / KEY Anims and the NIFF 2.0
 * channels, into a niff_local_transform. */
#include <math.h>
#include <string.h>

#include "niff/eval.h"

#include "eval/pose_internal.h"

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

int niffi_valid_rot_order(uint32_t order)
{
    return order == NIFF_ANIM_ROT_ORDER_XYZ || order == NIFF_ANIM_ROT_ORDER_XZY ||
           order == NIFF_ANIM_ROT_ORDER_YXZ || order == NIFF_ANIM_ROT_ORDER_YZX ||
           order == NIFF_ANIM_ROT_ORDER_ZXY || order == NIFF_ANIM_ROT_ORDER_ZYX;
}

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

/* The local transform of AnimGroup g at `frame` (docs/eval.md). The NIFF
 * 1.0 Anim scale is a unique scale in the runtime (inherited per local
 * axis), so it goes to unique_scale, as the UniqueScale channel does. */
void niffi_sample_group(const niff_anim_group *g, float frame, niff_local_transform *l)
{
    niffi_local_identity(l);
    l->anim_rot_mtx_order = g->anim_rot_mtx_order;
    if (g->anim_num > 0 && !niffi_billboard_anim(g)) {
        trs a = sample_anims(g, frame);
        memcpy(l->translate, a.t, sizeof a.t);
        memcpy(l->rotate, a.r, sizeof a.r);
        memcpy(l->unique_scale, a.s, sizeof a.s);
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
