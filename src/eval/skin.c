/* Envelope System evaluation kernels (see skin.h for the contracts).
 *
 * How the loops are shaped, so GCC and clang vectorise them from portable C:
 * - SoA arrays behind restrict pointers, one matrix copied to locals before
 *   the loop (the compiler keeps its 12 entries in registers as broadcasts).
 * - Each loop runs a count that is visibly a multiple of NIFFI_SKIN_PAD
 *   (n & ~(PAD - 1)), then a short tail loop: GCC's -O2 vectoriser (the
 *   "very cheap" cost model) only takes loops whose trip count is known to
 *   be a multiple of the vector width.
 * - No branches in the bodies: the zero-normal case is a bit mask, and
 *   1/sqrt is a Newton-refined estimate, because sqrtf() may set errno and
 *   so is never vectorised unless the build uses -fno-math-errno (and a
 *   division would cost more than the estimate).
 * - Weighted parts run block by block (NIFFI_SKIN_BLOCK vertices) and, inside
 *   a block, two nodes at a time (one matrix pair in registers), accumulating
 *   into the output block while it is in L1; the compiled data is read front
 *   to back. Pairs beat one node per pass by 5-10 % (fewer accumulator
 *   loads and stores); a fully fused 4-node loop was slower (register
 *   pressure: 4 x 21 matrix entries), so it is not kept.
 * - Multiply-adds go through MADD, which is fmaf() when <math.h> says it is
 *   fast (FP_FAST_FMAF, e.g. with -march=native on x86-64): GCC in ISO C mode
 *   does not contract a*b+c into an FMA by itself (-ffp-contract=off). */
#include "eval/skin.h"

#include <float.h>
#include <math.h>
#include <string.h>

#define PADMASK (~(uint32_t)(NIFFI_SKIN_PAD - 1u))
/* floats of slack in a compiled weighted buffer, so that its data can start
 * on a 64-byte boundary wherever the caller's buffer starts */
#define ALIGN_SLACK 15u

#if defined(FP_FAST_FMAF)
#define MADD(a, b, c) fmaf(a, b, c)
#else
#define MADD(a, b, c) ((a) * (b) + (c))
#endif

/* Row r of a 3x4 matrix p (locals p##r##0 ...) applied to (x, y, z, w), and
 * of a 3x3 matrix to (x, y, z). */
#define ROW4(p, r, x, y, z, w) MADD(p##r##0, x, MADD(p##r##1, y, MADD(p##r##2, z, p##r##3 * (w))))
#define ROW3(p, r, x, y, z)    MADD(p##r##0, x, MADD(p##r##1, y, p##r##2 * (z)))
#define ROWP(p, r, x, y, z)    MADD(p##r##0, x, MADD(p##r##1, y, MADD(p##r##2, z, p##r##3)))

/* 1/sqrt(s) for a normal float s (s >= FLT_MIN), else 0: a zero normal
 * stays zero, and so does one shorter than 1.1e-19 (whose s is denormal,
 * where the bit-trick estimate is wrong); NaN stays NaN. The estimate uses
 * the tuned constants of J. Kadlec's fast inverse square root (relative
 * error 6.5e-4 after its first step), then one Newton step: the maximum
 * relative error over all normal floats is 7.7e-7 (the reference's
 * 1/sqrtf: 9e-8). Written with memcpy and a mask, and with no division,
 * so that both compilers vectorise it even under -fmath-errno. */
static inline float rsqrt_or_zero(float s)
{
    uint32_t u, mask;
    float y, ks = 0.703952253f * s, h = 0.5f * s;
    memcpy(&u, &s, sizeof u);
    u = 0x5f1ffff9u - (u >> 1);
    memcpy(&y, &u, sizeof y);
    y = y * MADD(-(ks * y), y, 1.68191391f); /* 0.703952253 * 2.38924456 */
    y = y * MADD(-(h * y), y, 1.5f);
    mask = 0u - (uint32_t)(s >= FLT_MIN);
    memcpy(&u, &y, sizeof u);
    u &= mask;
    memcpy(&y, &u, sizeof y);
    return y;
}

/* The reference kernels' renormalisation: plain 1/sqrtf. */
static void ref_normalise(float *x, float *y, float *z)
{
    float s = *x * *x + *y * *y + *z * *z;
    float inv = s > 0.0f ? 1.0f / sqrtf(s) : 0.0f;
    *x *= inv;
    *y *= inv;
    *z *= inv;
}

/* Matrix entries as locals: a00 .. a23 for m, n00 .. n22 for the 3x3 of nm. */
#define LOAD_M(p, mat)                                                                  \
    const float p##00 = (mat)->m[0][0], p##01 = (mat)->m[0][1], p##02 = (mat)->m[0][2], \
                p##03 = (mat)->m[0][3], p##10 = (mat)->m[1][0], p##11 = (mat)->m[1][1], \
                p##12 = (mat)->m[1][2], p##13 = (mat)->m[1][3], p##20 = (mat)->m[2][0], \
                p##21 = (mat)->m[2][1], p##22 = (mat)->m[2][2], p##23 = (mat)->m[2][3]
#define LOAD_N(p, mat)                                                                  \
    const float p##00 = (mat)->m[0][0], p##01 = (mat)->m[0][1], p##02 = (mat)->m[0][2], \
                p##10 = (mat)->m[1][0], p##11 = (mat)->m[1][1], p##12 = (mat)->m[1][2], \
                p##20 = (mat)->m[2][0], p##21 = (mat)->m[2][1], p##22 = (mat)->m[2][2]

/* ================================================================== rigid */

static void rigid_pos(const niffi_mat34 *m, uint32_t n, const float *restrict px,
                      const float *restrict py, const float *restrict pz, float *restrict ox,
                      float *restrict oy, float *restrict oz)
{
    LOAD_M(a, m);
    uint32_t i, nv = n & PADMASK;
#define BODY                                   \
    {                                          \
        float x = px[i], y = py[i], z = pz[i]; \
        ox[i] = ROWP(a, 0, x, y, z);           \
        oy[i] = ROWP(a, 1, x, y, z);           \
        oz[i] = ROWP(a, 2, x, y, z);           \
    }
    for (i = 0; i < nv; i++) BODY for (; i < n; i++) BODY
#undef BODY
}

static void rigid_nrm(const niffi_mat34 *nm, uint32_t n, const float *restrict nx,
                      const float *restrict ny, const float *restrict nz, float *restrict ox,
                      float *restrict oy, float *restrict oz)
{
    LOAD_N(b, nm);
    uint32_t i, nv = n & PADMASK;
#define BODY                                                            \
    {                                                                   \
        float x = nx[i], y = ny[i], z = nz[i];                          \
        float tx = ROW3(b, 0, x, y, z);                                 \
        float ty = ROW3(b, 1, x, y, z);                                 \
        float tz = ROW3(b, 2, x, y, z);                                 \
        float inv = rsqrt_or_zero(MADD(tx, tx, MADD(ty, ty, tz * tz))); \
        ox[i] = tx * inv;                                               \
        oy[i] = ty * inv;                                               \
        oz[i] = tz * inv;                                               \
    }
    for (i = 0; i < nv; i++) BODY for (; i < n; i++) BODY
#undef BODY
}

void niffi_skin_rigid(const niffi_mat34 *m, const niffi_mat34 *nm, uint32_t n, const float *px,
                      const float *py, const float *pz, const float *nx, const float *ny,
                      const float *nz, float *ox, float *oy, float *oz, float *onx, float *ony,
                      float *onz)
{
    rigid_pos(m, n, px, py, pz, ox, oy, oz);
    if (nx && onx) rigid_nrm(nm, n, nx, ny, nz, onx, ony, onz);
}

void niffi_skin_rigid_ref(const niffi_mat34 *m, const niffi_mat34 *nm, uint32_t n, const float *px,
                          const float *py, const float *pz, const float *nx, const float *ny,
                          const float *nz, float *ox, float *oy, float *oz, float *onx, float *ony,
                          float *onz)
{
    uint32_t i;
    for (i = 0; i < n; i++) {
        float p[3] = {px[i], py[i], pz[i]}, o[3];
        niffi_mat34_point(m, p, o);
        ox[i] = o[0];
        oy[i] = o[1];
        oz[i] = o[2];
        if (nx && onx) {
            float v[3] = {nx[i], ny[i], nz[i]};
            niffi_mat34_dir(nm, v, o);
            ref_normalise(&o[0], &o[1], &o[2]);
            onx[i] = o[0];
            ony[i] = o[1];
            onz[i] = o[2];
        }
    }
}

/* =============================================================== weighted */

int niffi_skin_weighted_size(uint32_t node_num, uint32_t vtx_num, int with_normals, size_t *floats)
{
    size_t pad = ((size_t)vtx_num + (NIFFI_SKIN_PAD - 1u)) & ~(size_t)(NIFFI_SKIN_PAD - 1u);
    size_t per_vtx = (size_t)(with_normals ? 7u : 4u);
    *floats = 0;
    if (pad < vtx_num || pad > UINT32_MAX) return 0;
    if (node_num != 0 && per_vtx > SIZE_MAX / node_num) return 0;
    per_vtx *= node_num;
    if (per_vtx != 0 && pad > SIZE_MAX / per_vtx) return 0;
    if (pad * per_vtx == 0) return 1; /* nothing to store, no slack either */
    if (pad * per_vtx > SIZE_MAX - ALIGN_SLACK) return 0;
    *floats = pad * per_vtx + ALIGN_SLACK;
    return 1;
}

/* The part's data starts at the first 64-byte boundary in buf: misaligned
 * 32- and 64-byte vector loads (AVX2, AVX-512) cross a cache line every or
 * every other time, which cost GCC's AVX-512 code up to half its speed. */
static float *align64(float *buf)
{
    uintptr_t a = (uintptr_t)buf;
    return buf + ((64u - (unsigned)(a & 63u)) & 63u) / sizeof(float);
}

int niffi_skin_weighted_build(niffi_skin_weighted_part *part, float *buf, size_t buf_floats,
                              uint32_t node_num, uint32_t vtx_num, const float *const *pos,
                              const float *const *nrm, const float *const *weight)
{
    size_t need;
    uint32_t stride = nrm ? 7u : 4u, pad, b0;
    memset(part, 0, sizeof *part);
    if (!niffi_skin_weighted_size(node_num, vtx_num, nrm != NULL, &need) || need > buf_floats)
        return 0;
    if (need != 0) buf = align64(buf);
    pad = (uint32_t)(((size_t)vtx_num + (NIFFI_SKIN_PAD - 1u)) & ~(size_t)(NIFFI_SKIN_PAD - 1u));
    for (b0 = 0; need != 0 && b0 < pad; b0 += NIFFI_SKIN_BLOCK) {
        uint32_t nb = pad - b0 < NIFFI_SKIN_BLOCK ? pad - b0 : NIFFI_SKIN_BLOCK, j, i;
        float *blk = buf + (size_t)b0 * node_num * stride;
        for (j = 0; j < node_num; j++) {
            float *d = blk + (size_t)j * stride * nb;
            for (i = 0; i < nb; i++) {
                uint32_t v = b0 + i, k;
                float w = 0.0f, x[6] = {0, 0, 0, 0, 0, 0};
                if (v < vtx_num) {
                    w = weight[j][v] / 100.0f;
                    for (k = 0; k < 3; k++) x[k] = pos[j][(size_t)v * 3 + k];
                    if (nrm)
                        for (k = 0; k < 3; k++) x[3 + k] = nrm[j][(size_t)v * 3 + k];
                }
                d[i] = w * x[0];
                d[nb + i] = w * x[1];
                d[2 * nb + i] = w * x[2];
                d[3 * nb + i] = w;
                if (nrm) {
                    d[4 * nb + i] = w * x[3];
                    d[5 * nb + i] = w * x[4];
                    d[6 * nb + i] = w * x[5];
                }
            }
        }
    }
    part->data = buf;
    part->node_num = node_num;
    part->vtx_num = vtx_num;
    part->vtx_pad = pad;
    part->stride = stride;
    return 1;
}

/* One node's contribution to cnt (a multiple of NIFFI_SKIN_PAD) vertices:
 * d points at the node's first array, the arrays are nb floats apart.
 * first != 0 stores instead of adding, so the outputs need no clearing. */
static void wnode_pos(const niffi_mat34 *m, const float *d, uint32_t nb, uint32_t cnt, int first,
                      float *restrict ox, float *restrict oy, float *restrict oz)
{
    const float *restrict wx = d, *restrict wy = d + nb, *restrict wz = d + 2 * (size_t)nb,
                          *restrict ww = d + 3 * (size_t)nb;
    LOAD_M(a, m);
    uint32_t i;
    cnt &= PADMASK;
    if (first) {
        for (i = 0; i < cnt; i++) {
            float x = wx[i], y = wy[i], z = wz[i], w = ww[i];
            ox[i] = ROW4(a, 0, x, y, z, w);
            oy[i] = ROW4(a, 1, x, y, z, w);
            oz[i] = ROW4(a, 2, x, y, z, w);
        }
    } else {
        for (i = 0; i < cnt; i++) {
            float x = wx[i], y = wy[i], z = wz[i], w = ww[i];
            ox[i] += ROW4(a, 0, x, y, z, w);
            oy[i] += ROW4(a, 1, x, y, z, w);
            oz[i] += ROW4(a, 2, x, y, z, w);
        }
    }
}

static void wnode_nrm(const niffi_mat34 *nm, const float *d, uint32_t nb, uint32_t cnt, int first,
                      float *restrict ox, float *restrict oy, float *restrict oz)
{
    const float *restrict wx = d + 4 * (size_t)nb, *restrict wy = d + 5 * (size_t)nb,
                          *restrict wz = d + 6 * (size_t)nb;
    LOAD_N(b, nm);
    uint32_t i;
    cnt &= PADMASK;
    if (first) {
        for (i = 0; i < cnt; i++) {
            float x = wx[i], y = wy[i], z = wz[i];
            ox[i] = ROW3(b, 0, x, y, z);
            oy[i] = ROW3(b, 1, x, y, z);
            oz[i] = ROW3(b, 2, x, y, z);
        }
    } else {
        for (i = 0; i < cnt; i++) {
            float x = wx[i], y = wy[i], z = wz[i];
            ox[i] += ROW3(b, 0, x, y, z);
            oy[i] += ROW3(b, 1, x, y, z);
            oz[i] += ROW3(b, 2, x, y, z);
        }
    }
}

/* Two nodes per pass: d0 and d1 are the two node records (arrays nb floats
 * apart), so each pass reads and writes the accumulators once for two
 * nodes. first != 0 stores instead of adding. */
static void wpair_pos(const niffi_mat34 *m0, const niffi_mat34 *m1, const float *d0,
                      const float *d1, uint32_t nb, uint32_t cnt, int first, float *restrict ox,
                      float *restrict oy, float *restrict oz)
{
    const float *restrict ax = d0, *restrict ay = d0 + nb, *restrict az = d0 + 2 * (size_t)nb,
                          *restrict aw = d0 + 3 * (size_t)nb;
    const float *restrict bx = d1, *restrict by = d1 + nb, *restrict bz = d1 + 2 * (size_t)nb,
                          *restrict bw = d1 + 3 * (size_t)nb;
    LOAD_M(a, m0);
    LOAD_M(b, m1);
    uint32_t i;
    cnt &= PADMASK;
#define PAIR(r) (ROW4(a, r, ax[i], ay[i], az[i], aw[i]) + ROW4(b, r, bx[i], by[i], bz[i], bw[i]))
    if (first) {
        for (i = 0; i < cnt; i++) {
            ox[i] = PAIR(0);
            oy[i] = PAIR(1);
            oz[i] = PAIR(2);
        }
    } else {
        for (i = 0; i < cnt; i++) {
            ox[i] += PAIR(0);
            oy[i] += PAIR(1);
            oz[i] += PAIR(2);
        }
    }
#undef PAIR
}

static void wpair_nrm(const niffi_mat34 *n0, const niffi_mat34 *n1, const float *d0,
                      const float *d1, uint32_t nb, uint32_t cnt, int first, float *restrict ox,
                      float *restrict oy, float *restrict oz)
{
    const float *restrict ax = d0 + 4 * (size_t)nb, *restrict ay = d0 + 5 * (size_t)nb,
                          *restrict az = d0 + 6 * (size_t)nb;
    const float *restrict bx = d1 + 4 * (size_t)nb, *restrict by = d1 + 5 * (size_t)nb,
                          *restrict bz = d1 + 6 * (size_t)nb;
    LOAD_N(a, n0);
    LOAD_N(b, n1);
    uint32_t i;
    cnt &= PADMASK;
#define PAIR(r) (ROW3(a, r, ax[i], ay[i], az[i]) + ROW3(b, r, bx[i], by[i], bz[i]))
    if (first) {
        for (i = 0; i < cnt; i++) {
            ox[i] = PAIR(0);
            oy[i] = PAIR(1);
            oz[i] = PAIR(2);
        }
    } else {
        for (i = 0; i < cnt; i++) {
            ox[i] += PAIR(0);
            oy[i] += PAIR(1);
            oz[i] += PAIR(2);
        }
    }
#undef PAIR
}

static void normalise_soa(uint32_t n, float *restrict x, float *restrict y, float *restrict z)
{
    uint32_t i, nv = n & PADMASK;
#define BODY                                                                        \
    {                                                                               \
        float inv = rsqrt_or_zero(MADD(x[i], x[i], MADD(y[i], y[i], z[i] * z[i]))); \
        x[i] *= inv;                                                                \
        y[i] *= inv;                                                                \
        z[i] *= inv;                                                                \
    }
    for (i = 0; i < nv; i++) BODY for (; i < n; i++) BODY
#undef BODY
}

/* cnt vertices (a multiple of NIFFI_SKIN_PAD) of one block, starting at
 * vertex off of the block. */
static void wblock(const niffi_skin_weighted_part *p, const float *blk, uint32_t nb, uint32_t off,
                   uint32_t cnt, const niffi_mat34 *node_m, const niffi_mat34 *node_nm, int do_nrm,
                   float *ox, float *oy, float *oz, float *onx, float *ony, float *onz)
{
    size_t rec = (size_t)p->stride * nb; /* floats per node record */
    uint32_t j;
    for (j = 0; j + 1 < p->node_num; j += 2) {
        const float *d = blk + j * rec + off;
        wpair_pos(&node_m[j], &node_m[j + 1], d, d + rec, nb, cnt, j == 0, ox, oy, oz);
        if (do_nrm)
            wpair_nrm(&node_nm[j], &node_nm[j + 1], d, d + rec, nb, cnt, j == 0, onx, ony, onz);
    }
    if (j < p->node_num) { /* odd node count: the last node alone */
        const float *d = blk + j * rec + off;
        wnode_pos(&node_m[j], d, nb, cnt, j == 0, ox, oy, oz);
        if (do_nrm) wnode_nrm(&node_nm[j], d, nb, cnt, j == 0, onx, ony, onz);
    }
    if (do_nrm) normalise_soa(cnt, onx, ony, onz);
}

void niffi_skin_weighted(const niffi_skin_weighted_part *p, const niffi_mat34 *node_m,
                         const niffi_mat34 *node_nm, float *ox, float *oy, float *oz, float *onx,
                         float *ony, float *onz)
{
    int do_nrm = onx != NULL && p->stride == 7u;
    uint32_t b0;
    if (p->node_num == 0) {
        size_t bytes = (size_t)p->vtx_num * sizeof(float);
        if (bytes == 0) return;
        memset(ox, 0, bytes);
        memset(oy, 0, bytes);
        memset(oz, 0, bytes);
        if (onx) {
            memset(onx, 0, bytes);
            memset(ony, 0, bytes);
            memset(onz, 0, bytes);
        }
        return;
    }
    for (b0 = 0; b0 < p->vtx_num; b0 += NIFFI_SKIN_BLOCK) {
        uint32_t nb = p->vtx_pad - b0 < NIFFI_SKIN_BLOCK ? p->vtx_pad - b0 : NIFFI_SKIN_BLOCK;
        uint32_t live = p->vtx_num - b0 < nb ? p->vtx_num - b0 : nb;
        uint32_t direct = live & PADMASK, rest = live - direct;
        const float *blk = p->data + (size_t)b0 * p->node_num * p->stride;
        if (direct)
            wblock(p, blk, nb, 0, direct, node_m, node_nm, do_nrm, ox + b0, oy + b0, oz + b0,
                   do_nrm ? onx + b0 : NULL, do_nrm ? ony + b0 : NULL, do_nrm ? onz + b0 : NULL);
        if (rest) {
            /* the last few vertices: evaluate a whole padded group into a
             * scratch block, copy out the live ones */
            float t[6][NIFFI_SKIN_PAD];
            uint32_t k, at = b0 + direct;
            wblock(p, blk, nb, direct, NIFFI_SKIN_PAD, node_m, node_nm, do_nrm, t[0], t[1], t[2],
                   t[3], t[4], t[5]);
            for (k = 0; k < rest; k++) {
                ox[at + k] = t[0][k];
                oy[at + k] = t[1][k];
                oz[at + k] = t[2][k];
                if (do_nrm) {
                    onx[at + k] = t[3][k];
                    ony[at + k] = t[4][k];
                    onz[at + k] = t[5][k];
                }
            }
        }
    }
}

void niffi_skin_weighted_ref(uint32_t node_num, uint32_t vtx_num, const float *const *pos,
                             const float *const *nrm, const float *const *weight,
                             const niffi_mat34 *node_m, const niffi_mat34 *node_nm, float *ox,
                             float *oy, float *oz, float *onx, float *ony, float *onz)
{
    uint32_t i, j;
    int do_nrm = nrm != NULL && onx != NULL;
    for (i = 0; i < vtx_num; i++) {
        float p[3] = {0, 0, 0}, q[3] = {0, 0, 0}, o[3];
        for (j = 0; j < node_num; j++) {
            float w = weight[j][i] / 100.0f;
            niffi_mat34_point(&node_m[j], &pos[j][(size_t)i * 3], o);
            p[0] += w * o[0];
            p[1] += w * o[1];
            p[2] += w * o[2];
            if (do_nrm) {
                niffi_mat34_dir(&node_nm[j], &nrm[j][(size_t)i * 3], o);
                q[0] += w * o[0];
                q[1] += w * o[1];
                q[2] += w * o[2];
            }
        }
        ox[i] = p[0];
        oy[i] = p[1];
        oz[i] = p[2];
        if (do_nrm) {
            ref_normalise(&q[0], &q[1], &q[2]);
            onx[i] = q[0];
            ony[i] = q[1];
            onz[i] = q[2];
        }
    }
}

/* ================================================================== morph */

void niffi_morph_select(uint32_t table_num, float theta_deg, int nearest, uint32_t *i0,
                        uint32_t *i1, float *frac)
{
    double last, f, fl;
    uint32_t k;
    if (table_num < 2) {
        *i0 = *i1 = 0;
        *frac = 0.0f;
        return;
    }
    last = (double)(table_num - 1u);
    /* exact at every table angle: t·180/(N−1) · (N−1) / 180 rounds to t */
    f = (double)theta_deg * last / 180.0;
    if (!(f > 0.0)) f = 0.0; /* also NaN */
    if (f > last) f = last;
    if (nearest) {
        k = (uint32_t)floor(f + 0.5);
        if (k > table_num - 1u) k = table_num - 1u;
        *i0 = *i1 = k;
        *frac = 0.0f;
        return;
    }
    fl = floor(f);
    k = (uint32_t)fl;
    *i0 = k;
    *i1 = k + 1u < table_num ? k + 1u : k;
    *frac = *i1 == k ? 0.0f : (float)(f - fl);
}

static void morph_pos(const niffi_mat34 *m, uint32_t n, float frac, const float *restrict ax,
                      const float *restrict ay, const float *restrict az, const float *restrict bx,
                      const float *restrict by, const float *restrict bz, float *restrict ox,
                      float *restrict oy, float *restrict oz)
{
    LOAD_M(a, m);
    const float f = frac, g = 1.0f - frac;
    uint32_t i, nv = n & PADMASK;
#define BODY                                                                \
    {                                                                       \
        float x = MADD(g, ax[i], f * bx[i]), y = MADD(g, ay[i], f * by[i]); \
        float z = MADD(g, az[i], f * bz[i]);                                \
        ox[i] = ROWP(a, 0, x, y, z);                                        \
        oy[i] = ROWP(a, 1, x, y, z);                                        \
        oz[i] = ROWP(a, 2, x, y, z);                                        \
    }
    for (i = 0; i < nv; i++) BODY for (; i < n; i++) BODY
#undef BODY
}

static void morph_nrm(const niffi_mat34 *nm, uint32_t n, float frac, const float *restrict ax,
                      const float *restrict ay, const float *restrict az, const float *restrict bx,
                      const float *restrict by, const float *restrict bz, float *restrict ox,
                      float *restrict oy, float *restrict oz)
{
    LOAD_N(b, nm);
    const float f = frac, g = 1.0f - frac;
    uint32_t i, nv = n & PADMASK;
#define BODY                                                                \
    {                                                                       \
        float x = MADD(g, ax[i], f * bx[i]), y = MADD(g, ay[i], f * by[i]); \
        float z = MADD(g, az[i], f * bz[i]);                                \
        float tx = ROW3(b, 0, x, y, z);                                     \
        float ty = ROW3(b, 1, x, y, z);                                     \
        float tz = ROW3(b, 2, x, y, z);                                     \
        float inv = rsqrt_or_zero(MADD(tx, tx, MADD(ty, ty, tz * tz)));     \
        ox[i] = tx * inv;                                                   \
        oy[i] = ty * inv;                                                   \
        oz[i] = tz * inv;                                                   \
    }
    for (i = 0; i < nv; i++) BODY for (; i < n; i++) BODY
#undef BODY
}

void niffi_skin_morph(const niffi_mat34 *m, const niffi_mat34 *nm, uint32_t n,
                      const niffi_skin_soa *a, const niffi_skin_soa *b, float frac, float *ox,
                      float *oy, float *oz, float *onx, float *ony, float *onz)
{
    int do_nrm = onx != NULL && a->nx != NULL && b->nx != NULL;
    if (!(frac > 0.0f) || !(frac < 1.0f) || a == b) {
        /* an exact table entry: one table, no blend (NaN frac reads a) */
        const niffi_skin_soa *t = frac >= 1.0f ? b : a;
        niffi_skin_rigid(m, nm, n, t->px, t->py, t->pz, do_nrm ? t->nx : NULL, t->ny, t->nz, ox, oy,
                         oz, onx, ony, onz);
        return;
    }
    morph_pos(m, n, frac, a->px, a->py, a->pz, b->px, b->py, b->pz, ox, oy, oz);
    if (do_nrm) morph_nrm(nm, n, frac, a->nx, a->ny, a->nz, b->nx, b->ny, b->nz, onx, ony, onz);
}

void niffi_skin_morph_ref(const niffi_mat34 *m, const niffi_mat34 *nm, uint32_t n,
                          const niffi_skin_soa *a, const niffi_skin_soa *b, float frac, float *ox,
                          float *oy, float *oz, float *onx, float *ony, float *onz)
{
    int do_nrm = onx != NULL && a->nx != NULL && b->nx != NULL;
    float g = 1.0f - frac;
    uint32_t i;
    for (i = 0; i < n; i++) {
        float p[3], o[3];
        p[0] = g * a->px[i] + frac * b->px[i];
        p[1] = g * a->py[i] + frac * b->py[i];
        p[2] = g * a->pz[i] + frac * b->pz[i];
        niffi_mat34_point(m, p, o);
        ox[i] = o[0];
        oy[i] = o[1];
        oz[i] = o[2];
        if (do_nrm) {
            p[0] = g * a->nx[i] + frac * b->nx[i];
            p[1] = g * a->ny[i] + frac * b->ny[i];
            p[2] = g * a->nz[i] + frac * b->nz[i];
            niffi_mat34_dir(nm, p, o);
            ref_normalise(&o[0], &o[1], &o[2]);
            onx[i] = o[0];
            ony[i] = o[1];
            onz[i] = o[2];
        }
    }
}
