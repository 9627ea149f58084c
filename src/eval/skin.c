/* Envelope System kernels in portable C (see skin.h for the contracts), and
 * the plain reference kernels.
 *
 * This is the level every CPU runs (the only one off x86, e.g. on the
 * big-endian MIPS of the N64 toolchain), and what -march builds vectorise
 * by themselves. Its loops are shaped for that: one chunk of 16 vertices at
 * a time, fixed-length inner loops over restrict pointers, no branches in
 * the bodies (the zero-normal case is a bit mask), and a reciprocal square
 * root estimate instead of 1/sqrtf, which -fmath-errno keeps from
 * vectorising. Multiply-adds go through MADD: fmaf() where <math.h> says it
 * is fast (FP_FAST_FMAF), since GCC in ISO C mode does not contract a*b+c
 * by itself. */
#include "eval/skin.h"

#include <float.h>
#include <math.h>
#include <string.h>

#define C NIFFI_SKIN_CHUNK

#if defined(FP_FAST_FMAF)
#define MADD(a, b, c) fmaf(a, b, c)
#else
#define MADD(a, b, c) ((a) * (b) + (c))
#endif

/* 1/sqrt(s) for a normal float s (s >= FLT_MIN), else 0: a zero normal
 * stays zero, and so does one shorter than 1.1e-19 (whose s is denormal,
 * where the bit-trick estimate is wrong); NaN stays NaN. The estimate uses
 * the tuned constants of J. Kadlec's fast inverse square root (relative
 * error 6.5e-4 after its first step), then two Newton steps (the first
 * leaves 7.7e-7; the second, float rounding: about 1e-7). Written with
 * memcpy and a mask, and with no division, so that compilers vectorise it
 * under -fmath-errno. */
static inline float rsqrt_or_zero(float s)
{
    uint32_t u, mask;
    float y, ks = 0.703952253f * s, h = 0.5f * s;
    memcpy(&u, &s, sizeof u);
    u = 0x5f1ffff9u - (u >> 1);
    memcpy(&y, &u, sizeof y);
    y = y * MADD(-(ks * y), y, 1.68191391f); /* 0.703952253 * 2.38924456 */
    y = y * MADD(-(h * y), y, 1.5f);
    y = y * MADD(-(h * y), y, 1.5f);
    mask = 0u - (uint32_t)(s >= FLT_MIN);
    memcpy(&u, &y, sizeof u);
    u &= mask;
    memcpy(&y, &u, sizeof y);
    return y;
}

/* A matrix in a local array (so that the compiler knows no output aliases
 * it): e[4r + c] = m[r][c]. */
typedef struct mat12 {
    float e[12];
} mat12;

static inline mat12 local(const niff_mat34 *m)
{
    mat12 l;
    memcpy(l.e, m->m, sizeof l.e);
    return l;
}

/* Row r of a applied to the point (x, y, z, 1), to (x, y, z, w), and to the
 * direction (x, y, z). */
#define ROWP(a, r, x, y, z) \
    MADD((a)[4 * (r)], x, MADD((a)[4 * (r) + 1], y, MADD((a)[4 * (r) + 2], z, (a)[4 * (r) + 3])))
#define ROW4(a, r, x, y, z, w) \
    MADD((a)[4 * (r)], x,      \
         MADD((a)[4 * (r) + 1], y, MADD((a)[4 * (r) + 2], z, (a)[4 * (r) + 3] * (w))))
#define ROW3(a, r, x, y, z) MADD((a)[4 * (r)], x, MADD((a)[4 * (r) + 1], y, (a)[4 * (r) + 2] * (z)))

/* One chunk: o = m·p. */
static inline void chunk_pos(const float *a, const float *restrict x, const float *restrict y,
                             const float *restrict z, float *restrict ox, float *restrict oy,
                             float *restrict oz)
{
    for (uint32_t i = 0; i < C; i++) {
        float px = x[i], py = y[i], pz = z[i];
        ox[i] = ROWP(a, 0, px, py, pz);
        oy[i] = ROWP(a, 1, px, py, pz);
        oz[i] = ROWP(a, 2, px, py, pz);
    }
}

/* One chunk: o = normalise(n·v). */
static inline void chunk_nrm(const float *a, const float *restrict x, const float *restrict y,
                             const float *restrict z, float *restrict ox, float *restrict oy,
                             float *restrict oz)
{
    for (uint32_t i = 0; i < C; i++) {
        float vx = x[i], vy = y[i], vz = z[i];
        float tx = ROW3(a, 0, vx, vy, vz), ty = ROW3(a, 1, vx, vy, vz), tz = ROW3(a, 2, vx, vy, vz);
        float inv = rsqrt_or_zero(MADD(tx, tx, MADD(ty, ty, tz * tz)));
        ox[i] = tx * inv;
        oy[i] = ty * inv;
        oz[i] = tz * inv;
    }
}

/* One chunk: o = normalise(v). */
static inline void chunk_normalise(const float *restrict x, const float *restrict y,
                                   const float *restrict z, float *restrict ox, float *restrict oy,
                                   float *restrict oz)
{
    for (uint32_t i = 0; i < C; i++) {
        float inv = rsqrt_or_zero(MADD(x[i], x[i], MADD(y[i], y[i], z[i] * z[i])));
        ox[i] = x[i] * inv;
        oy[i] = y[i] * inv;
        oz[i] = z[i] * inv;
    }
}

/* One chunk: t = (1 − f)·a + f·b for three arrays. */
static inline void chunk_lerp3(float f, const float *restrict a, const float *restrict b,
                               float *restrict t)
{
    const float g = 1.0f - f;
    for (uint32_t i = 0; i < 3 * C; i++) t[i] = MADD(g, a[i], f * b[i]);
}

static void rigid_portable(const niffi_skin_job *jb)
{
    const int pos = (jb->attrs & NIFFI_SKIN_POS) != 0, nrm = (jb->attrs & NIFFI_SKIN_NRM) != 0;
    const uint32_t arrays = niffi_skin_geom_arrays(jb->attrs);
    const mat12 m = local(&jb->mat[0].m), n = local(&jb->mat[0].n);
    float *const *o = jb->out;
    for (uint32_t c = 0; c < jb->chunks; c++) {
        const float *d = jb->in + (size_t)c * arrays * C;
        size_t at = (size_t)c * C;
        if (pos) chunk_pos(m.e, d, d + C, d + 2 * C, o[0] + at, o[1] + at, o[2] + at);
        if (nrm) {
            const float *v = d + (pos ? 3 * C : 0);
            chunk_nrm(n.e, v, v + C, v + 2 * C, o[3] + at, o[4] + at, o[5] + at);
        }
    }
}

static void morph_portable(const niffi_skin_job *jb)
{
    const int pos = (jb->attrs & NIFFI_SKIN_POS) != 0, nrm = (jb->attrs & NIFFI_SKIN_NRM) != 0;
    const uint32_t arrays = niffi_skin_geom_arrays(jb->attrs);
    const mat12 m = local(&jb->mat[0].m), n = local(&jb->mat[0].n);
    float *const *o = jb->out;
    float t[3 * C];
    for (uint32_t c = 0; c < jb->chunks; c++) {
        size_t off = (size_t)c * arrays * C, at = (size_t)c * C;
        const float *a = jb->in + off, *b = jb->in_b + off;
        if (pos) {
            chunk_lerp3(jb->frac, a, b, t);
            chunk_pos(m.e, t, t + C, t + 2 * C, o[0] + at, o[1] + at, o[2] + at);
        }
        if (nrm) {
            size_t v = pos ? 3 * C : 0;
            chunk_lerp3(jb->frac, a + v, b + v, t);
            chunk_nrm(n.e, t, t + C, t + 2 * C, o[3] + at, o[4] + at, o[5] + at);
        }
    }
}

/* acc += w · (a·p) for one chunk (the blend kernel's position step). */
static inline void blend_pos(const float *a, const float *restrict w, const float *restrict x,
                             const float *restrict y, const float *restrict z, float *restrict ax,
                             float *restrict ay, float *restrict az)
{
    for (uint32_t i = 0; i < C; i++) {
        float px = x[i], py = y[i], pz = z[i], wi = w[i];
        ax[i] = MADD(wi, ROWP(a, 0, px, py, pz), ax[i]);
        ay[i] = MADD(wi, ROWP(a, 1, px, py, pz), ay[i]);
        az[i] = MADD(wi, ROWP(a, 2, px, py, pz), az[i]);
    }
}

/* acc += w · (a·v) for one chunk of directions. */
static inline void blend_nrm(const float *a, const float *restrict w, const float *restrict x,
                             const float *restrict y, const float *restrict z, float *restrict ax,
                             float *restrict ay, float *restrict az)
{
    for (uint32_t i = 0; i < C; i++) {
        float vx = x[i], vy = y[i], vz = z[i], wi = w[i];
        ax[i] = MADD(wi, ROW3(a, 0, vx, vy, vz), ax[i]);
        ay[i] = MADD(wi, ROW3(a, 1, vx, vy, vz), ay[i]);
        az[i] = MADD(wi, ROW3(a, 2, vx, vy, vz), az[i]);
    }
}

static void blend_portable(const niffi_skin_job *jb)
{
    const int pos = (jb->attrs & NIFFI_SKIN_POS) != 0, nrm = (jb->attrs & NIFFI_SKIN_NRM) != 0;
    const uint32_t geom = niffi_skin_geom_arrays(jb->attrs), arrays = geom + jb->node_num;
    float *const *o = jb->out;
    for (uint32_t c = 0; c < jb->chunks; c++) {
        const float *d = jb->in + (size_t)c * arrays * C, *v = d + (pos ? 3 * C : 0);
        size_t at = (size_t)c * C;
        float acc[6 * C];
        memset(acc, 0, sizeof acc);
        for (uint32_t j = 0; j < jb->node_num; j++) {
            const niffi_skin_mat *mj = &jb->mat[jb->slot[j]];
            const float *w = d + (size_t)(geom + j) * C;
            if (pos) blend_pos(&mj->m.m[0][0], w, d, d + C, d + 2 * C, acc, acc + C, acc + 2 * C);
            if (nrm)
                blend_nrm(&mj->n.m[0][0], w, v, v + C, v + 2 * C, acc + 3 * C, acc + 4 * C,
                          acc + 5 * C);
        }
        if (pos) {
            memcpy(o[0] + at, acc, C * sizeof(float));
            memcpy(o[1] + at, acc + C, C * sizeof(float));
            memcpy(o[2] + at, acc + 2 * C, C * sizeof(float));
        }
        if (nrm)
            chunk_normalise(acc + 3 * C, acc + 4 * C, acc + 5 * C, o[3] + at, o[4] + at, o[5] + at);
    }
}

/* acc += a·(w·x, w·y, w·z, w) for one chunk of one node's record. */
static inline void pernode_pos(const float *a, const float *restrict d, float *restrict ax,
                               float *restrict ay, float *restrict az)
{
    for (uint32_t i = 0; i < C; i++) {
        float x = d[i], y = d[C + i], z = d[2 * C + i], w = d[3 * C + i];
        ax[i] += ROW4(a, 0, x, y, z, w);
        ay[i] += ROW4(a, 1, x, y, z, w);
        az[i] += ROW4(a, 2, x, y, z, w);
    }
}

/* acc += a·(w·nx, w·ny, w·nz). */
static inline void pernode_nrm(const float *a, const float *restrict d, float *restrict ax,
                               float *restrict ay, float *restrict az)
{
    for (uint32_t i = 0; i < C; i++) {
        float x = d[i], y = d[C + i], z = d[2 * C + i];
        ax[i] += ROW3(a, 0, x, y, z);
        ay[i] += ROW3(a, 1, x, y, z);
        az[i] += ROW3(a, 2, x, y, z);
    }
}

static void pernode_portable(const niffi_skin_job *jb)
{
    const int pos = (jb->attrs & NIFFI_SKIN_POS) != 0, nrm = (jb->attrs & NIFFI_SKIN_NRM) != 0;
    const uint32_t rec = (pos ? 4u : 0u) + (nrm ? 3u : 0u), arrays = rec * jb->node_num;
    float *const *o = jb->out;
    for (uint32_t c = 0; c < jb->chunks; c++) {
        const float *d = jb->in + (size_t)c * arrays * C;
        size_t at = (size_t)c * C;
        float acc[6 * C];
        memset(acc, 0, sizeof acc);
        for (uint32_t j = 0; j < jb->node_num; j++, d += (size_t)rec * C) {
            const niffi_skin_mat *mj = &jb->mat[jb->slot[j]];
            if (pos) pernode_pos(&mj->m.m[0][0], d, acc, acc + C, acc + 2 * C);
            if (nrm)
                pernode_nrm(&mj->n.m[0][0], d + (pos ? 4 * C : 0), acc + 3 * C, acc + 4 * C,
                            acc + 5 * C);
        }
        if (pos) {
            memcpy(o[0] + at, acc, C * sizeof(float));
            memcpy(o[1] + at, acc + C, C * sizeof(float));
            memcpy(o[2] + at, acc + 2 * C, C * sizeof(float));
        }
        if (nrm)
            chunk_normalise(acc + 3 * C, acc + 4 * C, acc + 5 * C, o[3] + at, o[4] + at, o[5] + at);
    }
}

const niffi_skin_kernels niffi_skin_portable = {NIFFI_SIMD_PORTABLE, "portable",
                                                rigid_portable,      morph_portable,
                                                blend_portable,      pernode_portable};

/* ============================================================ reference */

/* The plain formulas, one vertex at a time: o = m·(v, w) (w = 1 for a
 * point, 0 for a direction), as mat.h's niffi_mat34_point / _dir. Static
 * so that the compiler keeps o in registers. */
static inline void ref_xform(const niff_mat34 *m, const float *v, float w, float o[3])
{
    for (int r = 0; r < 3; r++)
        o[r] = m->m[r][0] * v[0] + m->m[r][1] * v[1] + m->m[r][2] * v[2] + m->m[r][3] * w;
}

static inline void ref_normalise(float v[3])
{
    float s = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    float inv = s > 0.0f ? 1.0f / sqrtf(s) : 0.0f;
    v[0] *= inv;
    v[1] *= inv;
    v[2] *= inv;
}

static inline void ref_store(float *const out[6], int base, uint32_t i, const float v[3])
{
    out[base][i] = v[0];
    out[base + 1][i] = v[1];
    out[base + 2][i] = v[2];
}

void niffi_skin_rigid_ref(const niff_mat34 *m, const niff_mat34 *nm, uint32_t n, const float *pos,
                          const float *nrm, float *const out[6])
{
    for (uint32_t i = 0; i < n; i++) {
        float o[3];
        if (pos) {
            ref_xform(m, pos + 3 * (size_t)i, 1.0f, o);
            ref_store(out, 0, i, o);
        }
        if (nrm) {
            ref_xform(nm, nrm + 3 * (size_t)i, 0.0f, o);
            ref_normalise(o);
            ref_store(out, 3, i, o);
        }
    }
}

void niffi_skin_weighted_ref(uint32_t node_num, uint32_t n, const float *const *pos,
                             const float *const *nrm, const float *const *weight,
                             const niff_mat34 *node_m, const niff_mat34 *node_nm,
                             float *const out[6])
{
    for (uint32_t i = 0; i < n; i++) {
        float p[3] = {0, 0, 0}, q[3] = {0, 0, 0}, o[3];
        for (uint32_t j = 0; j < node_num; j++) {
            float w = weight[j][i] / 100.0f;
            if (pos) {
                ref_xform(&node_m[j], &pos[j][(size_t)i * 3], 1.0f, o);
                for (int r = 0; r < 3; r++) p[r] += w * o[r];
            }
            if (nrm) {
                ref_xform(&node_nm[j], &nrm[j][(size_t)i * 3], 0.0f, o);
                for (int r = 0; r < 3; r++) q[r] += w * o[r];
            }
        }
        if (pos) ref_store(out, 0, i, p);
        if (nrm) {
            ref_normalise(q);
            ref_store(out, 3, i, q);
        }
    }
}

void niffi_skin_morph_ref(const niff_mat34 *m, const niff_mat34 *nm, uint32_t n, float frac,
                          const float *pos_a, const float *nrm_a, const float *pos_b,
                          const float *nrm_b, float *const out[6])
{
    float g = 1.0f - frac;
    for (uint32_t i = 0; i < n; i++) {
        float p[3], o[3];
        size_t at = 3 * (size_t)i;
        if (pos_a) {
            for (int r = 0; r < 3; r++) p[r] = g * pos_a[at + r] + frac * pos_b[at + r];
            ref_xform(m, p, 1.0f, o);
            ref_store(out, 0, i, o);
        }
        if (nrm_a) {
            for (int r = 0; r < 3; r++) p[r] = g * nrm_a[at + r] + frac * nrm_b[at + r];
            ref_xform(nm, p, 0.0f, o);
            ref_normalise(o);
            ref_store(out, 3, i, o);
        }
    }
}
