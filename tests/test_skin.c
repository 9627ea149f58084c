/* Tests for the kernels of src/eval/skin.h: analytic cases with exact
 * expected coordinates, and the optimised kernels against the plain
 * reference kernels on random data, to 1e-6 relative. Every case runs on
 * every instruction-set level this build has and this CPU runs (the first
 * line of output lists them); a level the CPU lacks is not tested here. */
#define _POSIX_C_SOURCE 200112L /* setenv */
#include <stdlib.h>

#include "eval/mat.h"
#include "eval/skin.h"
#include "rules/rules.h"
#include "test.h"

#define PI_F   3.14159265358979f
#define DEG(d) ((float)(d) * (PI_F / 180.0f))
#define C      NIFFI_SKIN_CHUNK

/* ------------------------------------------------------------- helpers */

static uint32_t lcg_state;
static float rnd(float lo, float hi) /* fixed-seed LCG, uniform in [lo, hi) */
{
    lcg_state = lcg_state * 1664525u + 1013904223u;
    return lo + (hi - lo) * (float)(lcg_state >> 8) * (1.0f / 16777216.0f);
}

static void rnd_mat(niffi_skin_mat *m)
{
    float t[3], r[3], s[3];
    for (int k = 0; k < 3; k++) {
        t[k] = rnd(-2, 2);
        r[k] = rnd(-PI_F, PI_F);
        s[k] = rnd(0.5f, 1.5f) * (rnd(0, 1) < 0.2f ? -1.0f : 1.0f);
    }
    niffi_mat34_from_trs(&m->m, t, r, s, NIFF_ANIM_ROT_ORDER_XYZ);
    niffi_mat34_normal(&m->n, &m->m);
}

static float *falloc(size_t n)
{
    float *p = (float *)calloc(n ? n : 1, sizeof(float));
    if (!p) {
        fprintf(stderr, "out of memory\n");
        exit(2);
    }
    return p;
}

/* The levels under test: every one this build has and this CPU runs. */
static const niffi_skin_kernels *levels[NIFFI_SIMD_LEVELS];
static int level_num;

#define FOR_LEVELS(k)                         \
    for (int li_ = 0; li_ < level_num; li_++) \
        for (const niffi_skin_kernels *k = levels[li_]; k; k = NULL)

/* 6 output arrays of chunks · 16 floats plus one, prefilled with a
 * sentinel, so that missing writes and writes past the padding show. */
typedef struct outs {
    float *a[6];
    uint32_t len; /* chunks · 16 */
} outs;
#define SENTINEL 12345.0f
static void outs_init(outs *o, uint32_t n)
{
    o->len = niffi_skin_chunks(n) * C;
    for (int k = 0; k < 6; k++) {
        o->a[k] = falloc((size_t)o->len + 1);
        for (uint32_t i = 0; i <= o->len; i++) o->a[k][i] = SENTINEL;
    }
}
static void outs_free(outs *o)
{
    for (int k = 0; k < 6; k++) free(o->a[k]);
}

/* A job over chunked input `in` writing the outputs of attrs into o. */
static niffi_skin_job job(const float *in, uint32_t n, uint32_t attrs, const niffi_skin_mat *mat,
                          outs *o)
{
    niffi_skin_job jb;
    memset(&jb, 0, sizeof jb);
    jb.in = in;
    jb.chunks = niffi_skin_chunks(n);
    jb.attrs = attrs;
    jb.mat = mat;
    for (int k = 0; k < 6; k++)
        if (attrs & (k < 3 ? NIFFI_SKIN_POS : NIFFI_SKIN_NRM)) jb.out[k] = o->a[k];
    return jb;
}

/* |got - want| <= 1e-6 · max(1, largest |want|) for the n entries: 1e-6
 * relative to the size of the result. */
static int agree_(const char *what, int line, const char *level, const float *got,
                  const float *want, uint32_t n, double eps)
{
    double scale = 1.0;
    for (uint32_t i = 0; i < n; i++)
        if (fabs(want[i]) > scale) scale = fabs(want[i]);
    for (uint32_t i = 0; i < n; i++) {
        if (!(fabs((double)got[i] - want[i]) <= eps * scale)) {
            TEST_FAIL_("line %d, %s: %s[%lu]: got %.9g, want %.9g (scale %g)", line, level, what,
                       (unsigned long)i, got[i], want[i], scale);
            return 0;
        }
    }
    return 1;
}
#define AGREE(k, got, want, n)          agree_(#got, __LINE__, (k)->name, got, want, n, 1e-6)
#define AGREE_EPS(k, got, want, n, eps) agree_(#got, __LINE__, (k)->name, got, want, n, eps)

static void check_xyz_(int line, const char *level, const outs *o, int base, uint32_t i, float x,
                       float y, float z, double eps)
{
    float gx = o->a[base][i], gy = o->a[base + 1][i], gz = o->a[base + 2][i];
    double scale = fmax(1.0, fmax(fabs(x), fmax(fabs(y), fabs(z))));
    eps *= scale; /* relative to the size of the vertex */
    if (!(fabs(gx - x) <= eps && fabs(gy - y) <= eps && fabs(gz - z) <= eps))
        TEST_FAIL_("line %d, %s: %s %lu: got (%.9g, %.9g, %.9g), want (%.9g, %.9g, %.9g)", line,
                   level, base ? "normal" : "position", (unsigned long)i, gx, gy, gz, x, y, z);
}
#define CHECK_POS(k, o, i, x, y, z) check_xyz_(__LINE__, (k)->name, o, 0, i, x, y, z, 1e-6)
#define CHECK_NRM(k, o, i, x, y, z) check_xyz_(__LINE__, (k)->name, o, 3, i, x, y, z, 1e-6)

/* Arrays from..to−1 hold only the sentinel; every array's entry past the
 * padding too. */
static void check_untouched_(int line, const outs *o, int from, int to)
{
    for (int k = 0; k < 6; k++)
        for (uint32_t i = k >= from && k < to ? 0 : o->len; i <= o->len; i++)
            if (o->a[k][i] != SENTINEL) {
                TEST_FAIL_("line %d: output %d[%lu] was written", line, k, (unsigned long)i);
                return;
            }
}
#define CHECK_UNTOUCHED(o, from, to) check_untouched_(__LINE__, o, from, to)

/* ------------------------------------------------------------- packing */

/* Plain inputs as the file stores them: per node xyz triples and percents. */
typedef struct plain {
    uint32_t nodes, n;
    float *pos[16], *nrm[16], *w[16];
} plain;

static void plain_alloc(plain *p, uint32_t nodes, uint32_t n)
{
    p->nodes = nodes;
    p->n = n;
    for (uint32_t j = 0; j < nodes; j++) {
        p->pos[j] = falloc((size_t)n * 3);
        p->nrm[j] = falloc((size_t)n * 3);
        p->w[j] = falloc(n);
    }
}
static void plain_free(plain *p)
{
    for (uint32_t j = 0; j < p->nodes; j++) {
        free(p->pos[j]);
        free(p->nrm[j]);
        free(p->w[j]);
    }
}

/* Arrays a .. a+2 of a chunked buffer from xyz triples, times s[i] / 100
 * when s is not NULL. */
static void put3(float *d, uint32_t arrays, uint32_t a, const float *xyz, uint32_t n,
                 const float *s)
{
    for (uint32_t i = 0; i < n; i++)
        for (uint32_t r = 0; r < 3; r++)
            d[niffi_skin_at(arrays, a + r, i)] = xyz[3 * i + r] * (s ? s[i] / 100.0f : 1.0f);
}

static float *pack_geom(const float *pos, const float *nrm, uint32_t n, uint32_t attrs)
{
    uint32_t arrays = niffi_skin_geom_arrays(attrs);
    float *d = falloc((size_t)niffi_skin_chunks(n) * arrays * C);
    if (attrs & NIFFI_SKIN_POS) put3(d, arrays, 0, pos, n, NULL);
    if (attrs & NIFFI_SKIN_NRM) put3(d, arrays, attrs & NIFFI_SKIN_POS ? 3 : 0, nrm, n, NULL);
    return d;
}

/* blend: node 0's copy, then the weights / 100 */
static float *pack_blend(const plain *p, uint32_t attrs)
{
    uint32_t g = niffi_skin_geom_arrays(attrs), arrays = g + p->nodes;
    float *d = falloc((size_t)niffi_skin_chunks(p->n) * arrays * C);
    if (p->nodes && (attrs & NIFFI_SKIN_POS)) put3(d, arrays, 0, p->pos[0], p->n, NULL);
    if (p->nodes && (attrs & NIFFI_SKIN_NRM))
        put3(d, arrays, attrs & NIFFI_SKIN_POS ? 3 : 0, p->nrm[0], p->n, NULL);
    for (uint32_t j = 0; j < p->nodes; j++)
        for (uint32_t i = 0; i < p->n; i++)
            d[niffi_skin_at(arrays, g + j, i)] = p->w[j][i] / 100.0f;
    return d;
}

/* pernode: per node w·x w·y w·z w, w·nx w·ny w·nz */
static float *pack_pernode(const plain *p, uint32_t attrs)
{
    int pos = (attrs & NIFFI_SKIN_POS) != 0, nrm = (attrs & NIFFI_SKIN_NRM) != 0;
    uint32_t rec = (pos ? 4u : 0u) + (nrm ? 3u : 0u), arrays = rec * p->nodes;
    float *d = falloc((size_t)niffi_skin_chunks(p->n) * (arrays ? arrays : 1) * C);
    for (uint32_t j = 0; j < p->nodes; j++) {
        if (pos) {
            put3(d, arrays, rec * j, p->pos[j], p->n, p->w[j]);
            for (uint32_t i = 0; i < p->n; i++)
                d[niffi_skin_at(arrays, rec * j + 3, i)] = p->w[j][i] / 100.0f;
        }
        if (nrm) put3(d, arrays, rec * j + (pos ? 4 : 0), p->nrm[j], p->n, p->w[j]);
    }
    return d;
}

/* ------------------------------------------------------------- levels */

static void test_levels(void)
{
    const niffi_skin_kernels *k;
    CHECK(niffi_skin_level_available(NIFFI_SIMD_PORTABLE));
    CHECK(!niffi_skin_level_available(0));
    CHECK(!niffi_skin_level_available(NIFFI_SIMD_LEVELS));
    k = niffi_skin_kernels_get(NIFFI_SIMD_PORTABLE);
    CHECK_EQ_U32(k->level, NIFFI_SIMD_PORTABLE);
    CHECK_STR(k->name, "portable");
    for (uint32_t l = NIFFI_SIMD_PORTABLE; l < NIFFI_SIMD_LEVELS; l++) {
        k = niffi_skin_kernels_get(l);
        CHECK(k->level <= l && niffi_skin_level_available(k->level));
        if (niffi_skin_level_available(l)) CHECK_EQ_U32(k->level, l);
        CHECK(k->rigid && k->morph && k->blend && k->pernode);
    }
    /* out of range: the best there is; 0: niff_simd_select's choice */
    CHECK_EQ_U32(niffi_skin_kernels_get(99)->level, levels[level_num - 1]->level);
    CHECK_EQ_INT(niff_simd_parse("portable"), NIFF_SIMD_PORTABLE);
    CHECK_EQ_INT(niff_simd_parse("avx512"), NIFF_SIMD_AVX512);
    CHECK_EQ_INT(niff_simd_parse("no such level"), NIFF_SIMD_AUTO);
    CHECK_EQ_INT(niff_simd_parse(NULL), NIFF_SIMD_AUTO);
    niff_simd_select(NIFF_SIMD_PORTABLE);
    CHECK_EQ_U32(niffi_skin_kernels_get(0)->level, NIFFI_SIMD_PORTABLE);
    CHECK_EQ_U32(niffi_skin_kernels_get(NIFFI_SIMD_AVX512)->level, levels[level_num - 1]->level);
    niff_simd_select((niff_simd)99);
    CHECK_EQ_U32(niffi_skin_kernels_get(0)->level, levels[level_num - 1]->level);
    niff_simd_select(NIFF_SIMD_PORTABLE);
    niff_simd_select(NIFF_SIMD_AUTO);
    CHECK_EQ_U32(niffi_skin_kernels_get(0)->level, levels[level_num - 1]->level);
#if defined(NIFFI_SKIN_X86) && defined(__x86_64__)
    CHECK(niffi_skin_level_available(NIFFI_SIMD_SSE2)); /* the x86-64 baseline */
#endif
#if !defined(NIFFI_SKIN_X86)
    CHECK_EQ_U32(niffi_skin_kernels_get(NIFFI_SIMD_AVX512)->level, NIFFI_SIMD_PORTABLE);
#endif
}

static void test_layout(void)
{
    CHECK_EQ_U32(niffi_skin_chunks(0), 0);
    CHECK_EQ_U32(niffi_skin_chunks(1), 1);
    CHECK_EQ_U32(niffi_skin_chunks(16), 1);
    CHECK_EQ_U32(niffi_skin_chunks(17), 2);
    CHECK_EQ_U32(niffi_skin_geom_arrays(NIFFI_SKIN_POS), 3);
    CHECK_EQ_U32(niffi_skin_geom_arrays(NIFFI_SKIN_NRM), 3);
    CHECK_EQ_U32(niffi_skin_geom_arrays(NIFFI_SKIN_POS | NIFFI_SKIN_NRM), 6);
    /* vertex 37 = chunk 2, lane 5; array 4 of 10 */
    CHECK_EQ_U64(niffi_skin_at(10, 4, 37), (2 * 10 + 4) * 16 + 5);
    CHECK_EQ_U64(niffi_skin_at(1, 0, 15), 15);
    CHECK_EQ_U64(sizeof(niffi_skin_mat), 24 * sizeof(float));
}

/* --------------------------------------------------------------- rigid */

static void test_rigid_known(void)
{
    enum { N = 37 }; /* two full chunks and a part one */
    float t[3] = {1, 2, 3}, r[3] = {0, 0, DEG(90)}, s[3] = {1, 1, 1}, pos[3 * N], nrm[3 * N];
    niffi_skin_mat m;
    uint32_t i;
    CHECK(niffi_mat34_from_trs(&m.m, t, r, s, NIFF_ANIM_ROT_ORDER_XYZ));
    niffi_mat34_normal(&m.n, &m.m);
    for (i = 0; i < N; i++) {
        pos[3 * i] = (float)i, pos[3 * i + 1] = 2.0f * (float)i, pos[3 * i + 2] = -(float)i;
        nrm[3 * i] = (float)(i % 3 == 0);
        nrm[3 * i + 1] = (float)(i % 3 == 1) * 5.0f; /* not unit: renormalised */
        nrm[3 * i + 2] = 0.0f;
    }
    float *d = pack_geom(pos, nrm, N, NIFFI_SKIN_POS | NIFFI_SKIN_NRM);
    FOR_LEVELS(k)
    {
        outs o;
        outs_init(&o, N);
        niffi_skin_job jb = job(d, N, NIFFI_SKIN_POS | NIFFI_SKIN_NRM, &m, &o);
        k->rigid(&jb);
        for (i = 0; i < N; i++) {
            float fi = (float)i; /* Rz 90: (x, y, z) -> (-y, x, z), then + (1, 2, 3) */
            CHECK_POS(k, &o, i, 1.0f - 2.0f * fi, 2.0f + fi, 3.0f - fi);
            if (i % 3 == 0)
                CHECK_NRM(k, &o, i, 0, 1, 0);
            else if (i % 3 == 1)
                CHECK_NRM(k, &o, i, -1, 0, 0);
            else
                CHECK_NRM(k, &o, i, 0, 0, 0); /* a zero normal stays zero */
        }
        /* the padding (vertices 37..47) comes out as the origin mapped */
        CHECK_POS(k, &o, 40, 1, 2, 3);
        CHECK_UNTOUCHED(&o, 0, 0);
        outs_free(&o);
    }
    free(d);
}

static void test_rigid_scaled_normal(void)
{
    /* non-uniform scale: the normal of the plane x + y = 0 under diag(2, 1, 1)
     * is (1/2, 1, 0) normalised */
    niffi_skin_mat m = {{{{2, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}}}, {{{0}}}};
    float pos[3] = {1, -1, 0}, nrm[3] = {1, 1, 0};
    niffi_mat34_normal(&m.n, &m.m);
    float *d = pack_geom(pos, nrm, 1, NIFFI_SKIN_POS | NIFFI_SKIN_NRM);
    FOR_LEVELS(k)
    {
        outs o;
        outs_init(&o, 1);
        niffi_skin_job jb = job(d, 1, NIFFI_SKIN_POS | NIFFI_SKIN_NRM, &m, &o);
        k->rigid(&jb);
        CHECK_POS(k, &o, 0, 2, -1, 0);
        CHECK_NRM(k, &o, 0, 0.447213595f, 0.894427191f, 0);
        outs_free(&o);
    }
    free(d);
}

/* Below |n| = 1.1e-19 (|n|^2 denormal) the optimised kernels give (0, 0, 0),
 * as skin.h documents; just above it they still normalise. */
static void test_rigid_tiny_normal(void)
{
    niffi_skin_mat m;
    float nrm[6] = {1e-20f, 0, 0, 1e-18f, 0, 0};
    niffi_mat34_identity(&m.m);
    niffi_mat34_identity(&m.n);
    float *d = pack_geom(NULL, nrm, 2, NIFFI_SKIN_NRM);
    FOR_LEVELS(k)
    {
        outs o;
        outs_init(&o, 2);
        niffi_skin_job jb = job(d, 2, NIFFI_SKIN_NRM, &m, &o);
        k->rigid(&jb);
        CHECK_NRM(k, &o, 0, 0, 0, 0);
        CHECK_NRM(k, &o, 1, 1, 0, 0);
        CHECK_UNTOUCHED(&o, 0, 3); /* normals only: no positions */
        outs_free(&o);
    }
    free(d);
}

static void test_rigid_positions_only(void)
{
    enum { N = 20 };
    float pos[3 * N];
    niffi_skin_mat m;
    niffi_mat34_rot_x(&m.m, DEG(90));
    niffi_mat34_normal(&m.n, &m.m);
    for (uint32_t i = 0; i < 3 * N; i++) pos[i] = (float)(i / 3);
    float *d = pack_geom(pos, NULL, N, NIFFI_SKIN_POS);
    FOR_LEVELS(k)
    {
        outs o;
        outs_init(&o, N);
        niffi_skin_job jb = job(d, N, NIFFI_SKIN_POS, &m, &o);
        k->rigid(&jb);
        for (uint32_t i = 0; i < N; i++) CHECK_POS(k, &o, i, (float)i, -(float)i, (float)i);
        CHECK_UNTOUCHED(&o, 3, 6);
        outs_free(&o);
    }
    free(d);
}

static void test_rigid_vs_ref(void)
{
    static const uint32_t sizes[] = {0, 1, 3, 15, 16, 17, 100, 1027};
    static const uint32_t attrs[] = {NIFFI_SKIN_POS | NIFFI_SKIN_NRM, NIFFI_SKIN_POS,
                                     NIFFI_SKIN_NRM};
    lcg_state = 1;
    for (size_t si = 0; si < sizeof sizes / sizeof sizes[0]; si++)
        for (size_t ai = 0; ai < 3; ai++) {
            uint32_t n = sizes[si], at = attrs[ai];
            float *pos = falloc(3 * (size_t)n), *nrm = falloc(3 * (size_t)n);
            niffi_skin_mat m;
            outs want;
            for (uint32_t i = 0; i < 3 * n; i++) pos[i] = rnd(-2, 2), nrm[i] = rnd(-2, 2);
            if (n > 2) nrm[6] = nrm[7] = nrm[8] = 0.0f;
            rnd_mat(&m);
            float *d = pack_geom(pos, nrm, n, at);
            outs_init(&want, n);
            niffi_skin_rigid_ref(&m.m, &m.n, n, at & NIFFI_SKIN_POS ? pos : NULL,
                                 at & NIFFI_SKIN_NRM ? nrm : NULL, want.a);
            FOR_LEVELS(k)
            {
                outs o;
                outs_init(&o, n);
                niffi_skin_job jb = job(d, n, at, &m, &o);
                k->rigid(&jb);
                for (int a = 0; a < 6; a++)
                    if (at & (a < 3 ? NIFFI_SKIN_POS : NIFFI_SKIN_NRM))
                        AGREE(k, o.a[a], want.a[a], n);
                CHECK_UNTOUCHED(&o, at & NIFFI_SKIN_POS ? 3 : 0,
                                at == (NIFFI_SKIN_POS | NIFFI_SKIN_NRM) ? 0
                                : at & NIFFI_SKIN_POS                   ? 6
                                                                        : 3);
                outs_free(&o);
            }
            outs_free(&want);
            free(d);
            free(pos);
            free(nrm);
        }
}

/* ------------------------------------------------------------ weighted */

/* Runs a weighted job (blend or pernode) of p on every level and compares
 * with the reference. */
static void weighted_vs_ref(const plain *p, const niffi_skin_mat *mat, uint32_t attrs, int blend,
                            double nrm_eps)
{
    niff_mat34 m[16], nm[16];
    uint32_t slot[16];
    outs want;
    float *d = blend ? pack_blend(p, attrs) : pack_pernode(p, attrs);
    for (uint32_t j = 0; j < p->nodes; j++) {
        slot[j] = p->nodes - 1 - j; /* the slots pick the matrices */
        m[j] = mat[slot[j]].m;
        nm[j] = mat[slot[j]].n;
    }
    outs_init(&want, p->n);
    niffi_skin_weighted_ref(p->nodes, p->n,
                            attrs & NIFFI_SKIN_POS ? (const float *const *)p->pos : NULL,
                            attrs & NIFFI_SKIN_NRM ? (const float *const *)p->nrm : NULL,
                            (const float *const *)p->w, m, nm, want.a);
    FOR_LEVELS(k)
    {
        outs o;
        outs_init(&o, p->n);
        niffi_skin_job jb = job(d, p->n, attrs, mat, &o);
        jb.node_num = p->nodes;
        jb.slot = slot;
        (blend ? k->blend : k->pernode)(&jb);
        for (int a = 0; a < 6; a++)
            if ((attrs & (a < 3 ? NIFFI_SKIN_POS : NIFFI_SKIN_NRM)) &&
                !AGREE_EPS(k, o.a[a], want.a[a], p->n, a < 3 ? 1e-6 : nrm_eps)) {
                fprintf(stderr, "  (%s, %u nodes, %u vertices, attrs %u, array %d)\n",
                        blend ? "blend" : "pernode", (unsigned)p->nodes, (unsigned)p->n,
                        (unsigned)attrs, a);
                break;
            }
        if (attrs != (NIFFI_SKIN_POS | NIFFI_SKIN_NRM))
            CHECK_UNTOUCHED(&o, attrs & NIFFI_SKIN_POS ? 3 : 0, attrs & NIFFI_SKIN_POS ? 6 : 3);
        else
            CHECK_UNTOUCHED(&o, 0, 0);
        outs_free(&o);
    }
    outs_free(&want);
    free(d);
}

/* Two nodes: node0 = identity, node1 = 90° about Z then + (0, 0, 4). Every
 * vertex is (1, 0, 0) with normal (0, 1, 0) in both local spaces, so node0
 * puts it at (1, 0, 0) / (0, 1, 0) and node1 at (0, 1, 4) / (-1, 0, 0). The
 * copies are the same, so blend and pernode must agree. */
static void test_weighted_known(void)
{
    enum { N = 21 };
    float t0[3] = {0, 0, 0}, t1[3] = {0, 0, 4}, r0[3] = {0, 0, 0}, r1[3] = {0, 0, DEG(90)};
    float s[3] = {1, 1, 1};
    niffi_skin_mat m[2];
    const uint32_t slot[2] = {0, 1};
    plain p;
    uint32_t i, j;
    CHECK(niffi_mat34_from_trs(&m[0].m, t0, r0, s, NIFF_ANIM_ROT_ORDER_XYZ));
    CHECK(niffi_mat34_from_trs(&m[1].m, t1, r1, s, NIFF_ANIM_ROT_ORDER_XYZ));
    niffi_mat34_normal(&m[0].n, &m[0].m);
    niffi_mat34_normal(&m[1].n, &m[1].m);
    plain_alloc(&p, 2, N);
    for (i = 0; i < N; i++) {
        for (j = 0; j < 2; j++) {
            p.pos[j][i * 3] = 1;
            p.nrm[j][i * 3 + 1] = 1;
        }
        /* alternate 50/50, 25/75, 100/0, 0/100 */
        p.w[0][i] = (i % 4 == 0) ? 50.0f : (i % 4 == 1) ? 25.0f : (i % 4 == 2) ? 100.0f : 0.0f;
        p.w[1][i] = 100.0f - p.w[0][i];
    }
    for (int blend = 0; blend < 2; blend++) {
        float *d = blend ? pack_blend(&p, 3) : pack_pernode(&p, 3);
        FOR_LEVELS(k)
        {
            outs o;
            outs_init(&o, N);
            niffi_skin_job jb = job(d, N, NIFFI_SKIN_POS | NIFFI_SKIN_NRM, m, &o);
            jb.node_num = 2;
            jb.slot = slot;
            (blend ? k->blend : k->pernode)(&jb);
            for (i = 0; i < N; i++) {
                switch (i % 4) {
                case 0:
                    CHECK_POS(k, &o, i, 0.5f, 0.5f, 2.0f);
                    CHECK_NRM(k, &o, i, -0.707106781f, 0.707106781f, 0);
                    break;
                case 1:
                    CHECK_POS(k, &o, i, 0.25f, 0.75f, 3.0f);
                    CHECK_NRM(k, &o, i, -0.948683298f, 0.316227766f, 0);
                    break;
                case 2:
                    CHECK_POS(k, &o, i, 1, 0, 0);
                    CHECK_NRM(k, &o, i, 0, 1, 0);
                    break;
                default:
                    CHECK_POS(k, &o, i, 0, 1, 4);
                    CHECK_NRM(k, &o, i, -1, 0, 0);
                    break;
                }
            }
            /* padding vertices have weight 0: zeros */
            CHECK_POS(k, &o, 25, 0, 0, 0);
            CHECK_NRM(k, &o, 25, 0, 0, 0);
            CHECK_UNTOUCHED(&o, 0, 0);
            outs_free(&o);
        }
        free(d);
    }
    /* and the reference agrees on the same analytic case */
    {
        niff_mat34 mm[2] = {m[0].m, m[1].m}, nn[2] = {m[0].n, m[1].n};
        outs o;
        outs_init(&o, N);
        niffi_skin_weighted_ref(2, N, (const float *const *)p.pos, (const float *const *)p.nrm,
                                (const float *const *)p.w, mm, nn, o.a);
        CHECK_POS(levels[0], &o, 0, 0.5f, 0.5f, 2.0f);
        CHECK_POS(levels[0], &o, 1, 0.25f, 0.75f, 3.0f);
        CHECK_NRM(levels[0], &o, 1, -0.948683298f, 0.316227766f, 0);
        outs_free(&o);
    }
    plain_free(&p);
}

/* Opposite normals blended 50/50 cancel: the result is (0, 0, 0), not NaN.
 * Node 1 turns by 180° about Z exactly (diag(-1, -1, 1)). */
static void test_weighted_zero_normal(void)
{
    niffi_skin_mat m[2] = {{{{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}}}, {{{0}}}},
                           {{{{-1, 0, 0, 0}, {0, -1, 0, 0}, {0, 0, 1, 0}}}, {{{0}}}}};
    const uint32_t slot[2] = {0, 1};
    plain p;
    niffi_mat34_normal(&m[0].n, &m[0].m);
    niffi_mat34_normal(&m[1].n, &m[1].m);
    plain_alloc(&p, 2, 1);
    for (uint32_t j = 0; j < 2; j++) {
        for (int k = 0; k < 3; k++) p.pos[j][k] = (float)k;
        p.nrm[j][0] = 1.0f; /* node 1 turns it to (-1, 0, 0) */
        p.w[j][0] = 50.0f;
    }
    for (int blend = 0; blend < 2; blend++) {
        float *d = blend ? pack_blend(&p, 3) : pack_pernode(&p, 3);
        FOR_LEVELS(k)
        {
            outs o;
            outs_init(&o, 1);
            niffi_skin_job jb = job(d, 1, NIFFI_SKIN_POS | NIFFI_SKIN_NRM, m, &o);
            jb.node_num = 2;
            jb.slot = slot;
            (blend ? k->blend : k->pernode)(&jb);
            CHECK_POS(k, &o, 0, 0, 0, 2); /* (0, 1, 2) and (0, -1, 2) */
            CHECK(o.a[3][0] == 0.0f && o.a[4][0] == 0.0f && o.a[5][0] == 0.0f);
            outs_free(&o);
        }
        free(d);
    }
    plain_free(&p);
}

/* No nodes but vertices: zeros. */
static void test_weighted_no_nodes(void)
{
    plain p;
    plain_alloc(&p, 0, 5);
    for (int blend = 0; blend < 2; blend++) {
        float *d = blend ? pack_blend(&p, 3) : pack_pernode(&p, 3);
        FOR_LEVELS(k)
        {
            outs o;
            outs_init(&o, 5);
            niffi_skin_job jb = job(d, 5, NIFFI_SKIN_POS | NIFFI_SKIN_NRM, NULL, &o);
            (blend ? k->blend : k->pernode)(&jb);
            for (int a = 0; a < 6; a++)
                for (uint32_t i = 0; i < 16; i++) CHECK(o.a[a][i] == 0.0f);
            CHECK_UNTOUCHED(&o, 0, 0);
            outs_free(&o);
        }
        free(d);
    }
}

/* A unit vector with random direction. */
static void rnd_unit(float *v)
{
    float l;
    do {
        for (int r = 0; r < 3; r++) v[r] = rnd(-1, 1);
        l = sqrtf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    } while (l < 0.1f);
    for (int r = 0; r < 3; r++) v[r] /= l;
}

/* node matrices of one skinned pose: a common transform times a small
 * rotation, scale and shift per node */
static void pose_mats(niffi_skin_mat *mat, uint32_t nodes)
{
    niffi_skin_mat base;
    rnd_mat(&base);
    for (uint32_t j = 0; j < nodes; j++) {
        float t[3], r[3], s[3];
        niff_mat34 d;
        for (int k = 0; k < 3; k++) {
            t[k] = rnd(-0.5f, 0.5f);
            r[k] = rnd(-0.5f, 0.5f);
            s[k] = rnd(0.8f, 1.2f);
        }
        niffi_mat34_from_trs(&d, t, r, s, NIFF_ANIM_ROT_ORDER_XYZ);
        niffi_mat34_mul(&mat[j].m, &base.m, &d);
        niffi_mat34_normal(&mat[j].n, &mat[j].m);
    }
}

static void random_weights(plain *p, int unit_sum)
{
    for (uint32_t i = 0; i < p->n; i++) {
        float sum = 0.0f;
        for (uint32_t j = 0; j < p->nodes; j++) sum += p->w[j][i] = rnd(0, 100);
        if (unit_sum)
            for (uint32_t j = 0; j < p->nodes; j++) p->w[j][i] *= 100.0f / sum;
    }
}

/* Weighted parts of three kinds against the reference:
 * - skinned: each node's copy is one world-space vertex and normal taken
 *   into the node's space, with noise (the file's copies, as a tool writes
 *   them): pernode, to 1e-6;
 * - one copy for every node and matrices of one pose: blend, to 1e-6;
 * - copies and matrices at random (normals of opposite directions cancel,
 *   which amplifies rounding in both kernels alike): pernode and blend, to
 *   1e-6 for positions, 1e-4 for normals. */
static void weighted_random_case(uint32_t nodes, uint32_t n, uint32_t attrs, int unit_sum)
{
    plain p;
    niffi_skin_mat mat[16];
    memset(mat, 0, sizeof mat);
    plain_alloc(&p, nodes, n);
    random_weights(&p, unit_sum);
    pose_mats(mat, nodes);
    for (uint32_t i = 0; i < n; i++) {
        float wp[3], wn[3];
        for (int r = 0; r < 3; r++) wp[r] = rnd(-2, 2);
        rnd_unit(wn);
        for (uint32_t j = 0; j < nodes; j++) {
            niff_mat34 inv;
            float *v = p.pos[j] + 3 * i, *q = p.nrm[j] + 3 * i, l;
            CHECK(niffi_mat34_inverse(&inv, &mat[j].m));
            niffi_mat34_point(&inv, wp, v);
            for (int r = 0; r < 3; r++) /* Mᵀ·n: the normal in the node's space */
                q[r] =
                    mat[j].m.m[0][r] * wn[0] + mat[j].m.m[1][r] * wn[1] + mat[j].m.m[2][r] * wn[2];
            l = sqrtf(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
            for (int r = 0; r < 3; r++) {
                q[r] = q[r] / l + rnd(-1e-3f, 1e-3f);
                v[r] += rnd(-1e-3f, 1e-3f);
            }
        }
    }
    weighted_vs_ref(&p, mat, attrs, 0, 1e-6);
    for (uint32_t j = 1; j < nodes; j++) { /* every node's copy is node 0's */
        memcpy(p.pos[j], p.pos[0], (size_t)n * 3 * sizeof(float));
        memcpy(p.nrm[j], p.nrm[0], (size_t)n * 3 * sizeof(float));
    }
    weighted_vs_ref(&p, mat, attrs, 1, 1e-6);
    for (uint32_t j = 0; j < nodes; j++) {
        rnd_mat(&mat[j]);
        for (uint32_t i = 0; i < n * 3; i++) {
            p.pos[j][i] = rnd(-2, 2);
            p.nrm[j][i] = rnd(-1, 1);
        }
    }
    weighted_vs_ref(&p, mat, attrs, 0, 1e-4);
    for (uint32_t j = 1; j < nodes; j++) {
        memcpy(p.pos[j], p.pos[0], (size_t)n * 3 * sizeof(float));
        memcpy(p.nrm[j], p.nrm[0], (size_t)n * 3 * sizeof(float));
    }
    weighted_vs_ref(&p, mat, attrs, 1, 1e-4);
    plain_free(&p);
}

static void test_weighted_vs_ref(void)
{
    static const uint32_t nodes[] = {1, 2, 3, 4, 5, 8, 13};
    static const uint32_t sizes[] = {1, 7, 16, 17, 256, 1000};
    static const uint32_t attrs[] = {NIFFI_SKIN_POS | NIFFI_SKIN_NRM, NIFFI_SKIN_POS,
                                     NIFFI_SKIN_NRM};
    lcg_state = 2;
    for (size_t a = 0; a < sizeof nodes / sizeof nodes[0]; a++)
        for (size_t b = 0; b < sizeof sizes / sizeof sizes[0]; b++)
            for (size_t c = 0; c < 3; c++)
                weighted_random_case(nodes[a], sizes[b], attrs[c], (int)((a + b) & 1));
}

/* --------------------------------------------------------------- morph */

static void test_morph_select(void)
{
    static const uint32_t tables[] = {9, 17, 33, 65};
    size_t k;
    for (k = 0; k < sizeof tables / sizeof tables[0]; k++) {
        uint32_t n = tables[k], last = n - 1, t, i0, i1;
        float step = 180.0f / (float)last, frac;
        /* ends */
        niffi_morph_select(n, 0.0f, 0, NIFFI_MORPH_DOUBLE, &i0, &i1, &frac);
        CHECK(i0 == 0 && i1 == 1 && frac == 0.0f);
        niffi_morph_select(n, 0.0f, 1, NIFFI_MORPH_DOUBLE, &i0, &i1, &frac);
        CHECK(i0 == 0 && i1 == 0 && frac == 0.0f);
        niffi_morph_select(n, 180.0f, 0, NIFFI_MORPH_DOUBLE, &i0, &i1, &frac);
        CHECK(i0 == last && i1 == last && frac == 0.0f);
        niffi_morph_select(n, 180.0f, 1, NIFFI_MORPH_DOUBLE, &i0, &i1, &frac);
        CHECK(i0 == last && i1 == last && frac == 0.0f);
        /* clamped, and NaN counts as 0 */
        niffi_morph_select(n, -30.0f, 0, NIFFI_MORPH_DOUBLE, &i0, &i1, &frac);
        CHECK(i0 == 0 && i1 == 1 && frac == 0.0f);
        niffi_morph_select(n, 400.0f, 1, NIFFI_MORPH_DOUBLE, &i0, &i1, &frac);
        CHECK(i0 == last && i1 == last && frac == 0.0f);
        niffi_morph_select(n, (float)NAN, 0, NIFFI_MORPH_DOUBLE, &i0, &i1, &frac);
        CHECK(i0 == 0 && i1 == 1 && frac == 0.0f);
        for (t = 0; t < last; t++) {
            float at = (float)t * step;
            /* exactly on entry t */
            niffi_morph_select(n, at, 0, NIFFI_MORPH_DOUBLE, &i0, &i1, &frac);
            if (!(i0 == t && i1 == t + 1 && frac == 0.0f))
                TEST_FAIL_("N %u at %g: linear got %u %u %g", (unsigned)n, at, (unsigned)i0,
                           (unsigned)i1, frac);
            niffi_morph_select(n, at, 1, NIFFI_MORPH_DOUBLE, &i0, &i1, &frac);
            CHECK(i0 == t && i1 == t && frac == 0.0f);
            /* a quarter, a half (rounds up) and three quarters of a step on */
            niffi_morph_select(n, at + 0.25f * step, 0, NIFFI_MORPH_DOUBLE, &i0, &i1, &frac);
            CHECK(i0 == t && i1 == t + 1);
            CHECK_NEAR(frac, 0.25, 1e-6);
            niffi_morph_select(n, at + 0.25f * step, 1, NIFFI_MORPH_DOUBLE, &i0, &i1, &frac);
            CHECK(i0 == t && i1 == t && frac == 0.0f);
            niffi_morph_select(n, at + 0.5f * step, 0, NIFFI_MORPH_DOUBLE, &i0, &i1, &frac);
            CHECK(i0 == t && i1 == t + 1 && frac == 0.5f);
            niffi_morph_select(n, at + 0.5f * step, 1, NIFFI_MORPH_DOUBLE, &i0, &i1, &frac);
            if (!(i0 == t + 1 && i1 == t + 1 && frac == 0.0f))
                TEST_FAIL_("N %u half past %u: nearest got %u %u %g", (unsigned)n, (unsigned)t,
                           (unsigned)i0, (unsigned)i1, frac);
            niffi_morph_select(n, at + 0.75f * step, 0, NIFFI_MORPH_DOUBLE, &i0, &i1, &frac);
            CHECK(i0 == t && i1 == t + 1);
            CHECK_NEAR(frac, 0.75, 1e-6);
            niffi_morph_select(n, at + 0.75f * step, 1, NIFFI_MORPH_DOUBLE, &i0, &i1, &frac);
            CHECK(i0 == t + 1 && i1 == t + 1 && frac == 0.0f);
        }
    }
    /* a value off the table grid: 30° with 9 tables = entry 1 + 1/3 */
    {
        uint32_t i0, i1;
        float frac;
        niffi_morph_select(9, 30.0f, 0, NIFFI_MORPH_DOUBLE, &i0, &i1, &frac);
        CHECK(i0 == 1 && i1 == 2);
        CHECK_NEAR(frac, 1.0 / 3.0, 1e-6);
        niffi_morph_select(9, 30.0f, 1, NIFFI_MORPH_DOUBLE, &i0, &i1, &frac);
        CHECK(i0 == 1 && i1 == 1 && frac == 0.0f);
        niffi_morph_select(1, 90.0f, 0, NIFFI_MORPH_DOUBLE, &i0, &i1, &frac);
        CHECK(i0 == 0 && i1 == 0 && frac == 0.0f);
    }
}

static void test_morph_known(void)
{
    enum { N = 19 };
    float pa[3 * N], pb[3 * N], na[3 * N], nb[3 * N];
    niffi_skin_mat m = {{{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 1}}}, {{{0}}}};
    static const float fracs[] = {0.25f, 0.5f};
    niffi_mat34_normal(&m.n, &m.m);
    for (uint32_t i = 0; i < N; i++) {
        pa[3 * i] = 1, pa[3 * i + 1] = 0, pa[3 * i + 2] = (float)i;
        pb[3 * i] = 0, pb[3 * i + 1] = 1, pb[3 * i + 2] = (float)i;
        na[3 * i] = 1, na[3 * i + 1] = 0, na[3 * i + 2] = 0;
        nb[3 * i] = 0, nb[3 * i + 1] = 1, nb[3 * i + 2] = 0;
    }
    float *a = pack_geom(pa, na, N, 3), *b = pack_geom(pb, nb, N, 3);
    float *ap = pack_geom(pa, na, N, NIFFI_SKIN_POS), *bp = pack_geom(pb, nb, N, NIFFI_SKIN_POS);
    FOR_LEVELS(k)
    {
        for (int f = 0; f < 2; f++) {
            outs o;
            outs_init(&o, N);
            niffi_skin_job jb = job(a, N, 3, &m, &o);
            jb.in_b = b;
            jb.frac = fracs[f];
            k->morph(&jb);
            for (uint32_t i = 0; i < N; i++) {
                if (f == 0) {
                    CHECK_POS(k, &o, i, 0.75f, 0.25f, (float)i + 1.0f);
                    CHECK_NRM(k, &o, i, 0.948683298f, 0.316227766f, 0);
                } else {
                    CHECK_POS(k, &o, i, 0.5f, 0.5f, (float)i + 1.0f);
                    CHECK_NRM(k, &o, i, 0.707106781f, 0.707106781f, 0);
                }
            }
            CHECK_UNTOUCHED(&o, 0, 0);
            outs_free(&o);
        }
        /* positions only: normal outputs untouched */
        outs o;
        outs_init(&o, N);
        niffi_skin_job jb = job(ap, N, NIFFI_SKIN_POS, &m, &o);
        jb.in_b = bp;
        jb.frac = 0.5f;
        k->morph(&jb);
        CHECK_POS(k, &o, 0, 0.5f, 0.5f, 1.0f);
        CHECK_UNTOUCHED(&o, 3, 6);
        outs_free(&o);
    }
    free(a);
    free(b);
    free(ap);
    free(bp);
}

static void test_morph_vs_ref(void)
{
    static const uint32_t sizes[] = {1, 5, 16, 33, 700};
    static const float fracs[] = {0.001f, 0.3f, 0.5f, 0.999f};
    static const uint32_t attrs[] = {NIFFI_SKIN_POS | NIFFI_SKIN_NRM, NIFFI_SKIN_POS,
                                     NIFFI_SKIN_NRM};
    lcg_state = 3;
    for (size_t si = 0; si < sizeof sizes / sizeof sizes[0]; si++)
        for (size_t ai = 0; ai < 3; ai++) {
            uint32_t n = sizes[si], at = attrs[ai];
            float *in[4];
            niffi_skin_mat m;
            for (int k = 0; k < 4; k++) {
                in[k] = falloc(3 * (size_t)n);
                for (uint32_t i = 0; i < 3 * n; i++) in[k][i] = rnd(-2, 2);
            }
            rnd_mat(&m);
            float *a = pack_geom(in[0], in[1], n, at), *b = pack_geom(in[2], in[3], n, at);
            for (size_t fi = 0; fi < sizeof fracs / sizeof fracs[0]; fi++) {
                outs want;
                outs_init(&want, n);
                niffi_skin_morph_ref(&m.m, &m.n, n, fracs[fi], at & 1 ? in[0] : NULL,
                                     at & 2 ? in[1] : NULL, in[2], in[3], want.a);
                FOR_LEVELS(k)
                {
                    outs o;
                    outs_init(&o, n);
                    niffi_skin_job jb = job(a, n, at, &m, &o);
                    jb.in_b = b;
                    jb.frac = fracs[fi];
                    k->morph(&jb);
                    for (int c = 0; c < 6; c++)
                        if (at & (c < 3 ? NIFFI_SKIN_POS : NIFFI_SKIN_NRM))
                            AGREE(k, o.a[c], want.a[c], n);
                    outs_free(&o);
                }
                outs_free(&want);
            }
            free(a);
            free(b);
            for (int k = 0; k < 4; k++) free(in[k]);
        }
}

int main(void)
{
    printf("kernel levels tested:");
    for (uint32_t l = NIFFI_SIMD_PORTABLE; l < NIFFI_SIMD_LEVELS; l++)
        if (niffi_skin_level_available(l)) {
            levels[level_num++] = niffi_skin_kernels_get(l);
            printf(" %s", levels[level_num - 1]->name);
        }
    printf("\n");
    RUN(test_levels);
    RUN(test_layout);
    RUN(test_rigid_known);
    RUN(test_rigid_scaled_normal);
    RUN(test_rigid_tiny_normal);
    RUN(test_rigid_positions_only);
    RUN(test_rigid_vs_ref);
    RUN(test_weighted_known);
    RUN(test_weighted_zero_normal);
    RUN(test_weighted_no_nodes);
    RUN(test_weighted_vs_ref);
    RUN(test_morph_select);
    RUN(test_morph_known);
    RUN(test_morph_vs_ref);
    return test_summary();
}
