/* Tests for src/eval/skin.c: analytic cases with exact expected coordinates, and
 * the optimised kernels against the plain reference kernels on random data. */
#include <stdlib.h>

#include "eval/mat.h"
#include "eval/skin.h"
#include "test.h"

#define PI_F   3.14159265358979f
#define DEG(d) ((float)(d) * (PI_F / 180.0f))

/* ------------------------------------------------------------- helpers */

static uint32_t lcg_state;
static float rnd(float lo, float hi) /* fixed-seed LCG, uniform in [lo, hi) */
{
    lcg_state = lcg_state * 1664525u + 1013904223u;
    return lo + (hi - lo) * (float)(lcg_state >> 8) * (1.0f / 16777216.0f);
}

static void rnd_matrix(niffi_mat34 *m, niffi_mat34 *nm)
{
    float t[3], r[3], s[3];
    int k;
    for (k = 0; k < 3; k++) {
        t[k] = rnd(-2, 2);
        r[k] = rnd(-PI_F, PI_F);
        s[k] = rnd(0.5f, 1.5f) * (rnd(0, 1) < 0.2f ? -1.0f : 1.0f);
    }
    niffi_mat34_from_trs(m, t, r, s, NIFFI_ROT_ORDER_XYZ);
    niffi_mat34_normal(nm, m);
}

static float *falloc(size_t n)
{
    float *p = (float *)malloc((n ? n : 1) * sizeof(float));
    if (!p) {
        fprintf(stderr, "out of memory\n");
        exit(2);
    }
    return p;
}

/* 6 output arrays of n floats, prefilled with a sentinel so writes past the
 * contract (or missing writes) show up. */
typedef struct outs {
    float *a[6];
} outs;
#define SENTINEL 12345.0f
static void outs_init(outs *o, uint32_t n)
{
    int k;
    uint32_t i;
    for (k = 0; k < 6; k++) {
        o->a[k] = falloc((size_t)n + 1);
        for (i = 0; i <= n; i++) o->a[k][i] = SENTINEL;
    }
}
static void outs_free(outs *o)
{
    int k;
    for (k = 0; k < 6; k++) free(o->a[k]);
}

/* |got - want| <= eps · max(1, |want|) for every entry; reports the first miss. */
static int agree_(const char *what, int line, const float *got, const float *want, uint32_t n,
                  double eps)
{
    uint32_t i;
    for (i = 0; i < n; i++) {
        double w = want[i], tol = eps * (fabs(w) > 1.0 ? fabs(w) : 1.0);
        if (!(fabs((double)got[i] - w) <= tol)) {
            TEST_FAIL_("line %d: %s[%lu]: got %.9g, want %.9g", line, what, (unsigned long)i,
                       got[i], want[i]);
            return 0;
        }
    }
    return 1;
}
#define AGREE(got, want, n, eps) agree_(#got, __LINE__, got, want, n, eps)

static void check_xyz_(int line, const outs *o, int base, uint32_t i, float x, float y, float z,
                       double eps)
{
    float gx = o->a[base][i], gy = o->a[base + 1][i], gz = o->a[base + 2][i];
    if (!(fabs(gx - x) <= eps && fabs(gy - y) <= eps && fabs(gz - z) <= eps))
        TEST_FAIL_("line %d: %s %lu: got (%.9g, %.9g, %.9g), want (%.9g, %.9g, %.9g)", line,
                   base ? "normal" : "position", (unsigned long)i, gx, gy, gz, x, y, z);
}
#define CHECK_POS(o, i, x, y, z) check_xyz_(__LINE__, o, 0, i, x, y, z, 1e-5)
#define CHECK_NRM(o, i, x, y, z) check_xyz_(__LINE__, o, 3, i, x, y, z, 1e-6)

static void check_untouched_(int line, const outs *o, int from, int to, uint32_t n)
{
    int k;
    uint32_t i;
    for (k = from; k < to; k++)
        for (i = 0; i <= n; i++)
            if (o->a[k][i] != SENTINEL) {
                TEST_FAIL_("line %d: output %d[%lu] was written", line, k, (unsigned long)i);
                return;
            }
}
#define CHECK_UNTOUCHED(o, from, to, n) check_untouched_(__LINE__, o, from, to, n)
#define CHECK_END_SENTINEL(o, n)                                  \
    do {                                                          \
        int k_;                                                   \
        for (k_ = 0; k_ < 6; k_++) CHECK(o.a[k_][n] == SENTINEL); \
    } while (0)

/* --------------------------------------------------------------- rigid */

static void test_rigid_known(void)
{
    enum { N = 37 }; /* a vector-wide main part and a tail */
    float t[3] = {1, 2, 3}, r[3] = {0, 0, DEG(90)}, s[3] = {1, 1, 1};
    float px[N], py[N], pz[N], nx[N], ny[N], nz[N];
    niffi_mat34 m, nm;
    outs o;
    uint32_t i;
    CHECK(niffi_mat34_from_trs(&m, t, r, s, NIFFI_ROT_ORDER_XYZ));
    niffi_mat34_normal(&nm, &m);
    for (i = 0; i < N; i++) {
        px[i] = (float)i;
        py[i] = 2.0f * (float)i;
        pz[i] = -(float)i;
        nx[i] = (float)(i % 3 == 0);
        ny[i] = (float)(i % 3 == 1) * 5.0f; /* not unit: renormalised */
        nz[i] = 0.0f;
    }
    nx[N - 1] = ny[N - 1] = nz[N - 1] = 0.0f; /* a zero normal stays zero */
    outs_init(&o, N);
    niffi_skin_rigid(&m, &nm, N, px, py, pz, nx, ny, nz, o.a[0], o.a[1], o.a[2], o.a[3], o.a[4],
                     o.a[5]);
    for (i = 0; i < N; i++) {
        float fi = (float)i; /* Rz 90: (x, y, z) -> (-y, x, z), then + (1, 2, 3) */
        CHECK_POS(&o, i, 1.0f - 2.0f * fi, 2.0f + fi, 3.0f - fi);
        if (i == N - 1)
            CHECK_NRM(&o, i, 0, 0, 0);
        else if (i % 3 == 0)
            CHECK_NRM(&o, i, 0, 1, 0);
        else if (i % 3 == 1)
            CHECK_NRM(&o, i, -1, 0, 0);
        else
            CHECK_NRM(&o, i, 0, 0, 0);
    }
    CHECK_END_SENTINEL(o, N);
    outs_free(&o);
}

static void test_rigid_scaled_normal(void)
{
    /* non-uniform scale: the normal of the plane x + y = 0 under diag(2, 1, 1)
     * is (1/2, 1, 0) normalised */
    niffi_mat34 m = {{{2, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}}}, nm;
    float p[1] = {1}, q[1] = {-1}, z[1] = {0}, n1[1] = {1}, n2[1] = {1};
    outs o;
    niffi_mat34_normal(&nm, &m);
    outs_init(&o, 1);
    niffi_skin_rigid(&m, &nm, 1, p, q, z, n1, n2, z, o.a[0], o.a[1], o.a[2], o.a[3], o.a[4],
                     o.a[5]);
    CHECK_POS(&o, 0, 2, -1, 0);
    CHECK_NRM(&o, 0, 0.447213595f, 0.894427191f, 0);
    outs_free(&o);
}

/* Below |n| = 1.1e-19 (|n|^2 denormal) the optimised kernels give (0, 0, 0),
 * as skin.h documents; just above it they still normalise. */
static void test_rigid_tiny_normal(void)
{
    niffi_mat34 m;
    float z[2] = {0, 0}, n[2] = {1e-20f, 1e-18f};
    outs o;
    niffi_mat34_identity(&m);
    outs_init(&o, 2);
    niffi_skin_rigid(&m, &m, 2, z, z, z, n, z, z, o.a[0], o.a[1], o.a[2], o.a[3], o.a[4], o.a[5]);
    CHECK_NRM(&o, 0, 0, 0, 0);
    CHECK_NRM(&o, 1, 1, 0, 0);
    outs_free(&o);
}

static void test_rigid_no_normals(void)
{
    enum { N = 20 };
    float px[N], py[N], pz[N];
    niffi_mat34 m;
    outs o;
    uint32_t i;
    niffi_mat34_rot_x(&m, DEG(90));
    for (i = 0; i < N; i++) px[i] = py[i] = pz[i] = (float)i;
    outs_init(&o, N);
    niffi_skin_rigid(&m, NULL, N, px, py, pz, NULL, NULL, NULL, o.a[0], o.a[1], o.a[2], o.a[3],
                     o.a[4], o.a[5]);
    for (i = 0; i < N; i++) CHECK_POS(&o, i, (float)i, -(float)i, (float)i);
    CHECK_UNTOUCHED(&o, 3, 6, N);
    /* normals given but no normal outputs: same */
    niffi_skin_rigid(&m, &m, N, px, py, pz, px, py, pz, o.a[0], o.a[1], o.a[2], NULL, NULL, NULL);
    CHECK_UNTOUCHED(&o, 3, 6, N);
    outs_free(&o);
}

static void test_rigid_vs_ref(void)
{
    static const uint32_t sizes[] = {0, 1, 3, 15, 16, 17, 100, 1027};
    size_t si;
    lcg_state = 1;
    for (si = 0; si < sizeof sizes / sizeof sizes[0]; si++) {
        uint32_t n = sizes[si], i;
        float *in[6];
        niffi_mat34 m, nm;
        outs a, b;
        int k;
        for (k = 0; k < 6; k++) {
            in[k] = falloc(n);
            for (i = 0; i < n; i++) in[k][i] = rnd(-2, 2);
        }
        if (n > 2) in[3][2] = in[4][2] = in[5][2] = 0.0f;
        rnd_matrix(&m, &nm);
        outs_init(&a, n);
        outs_init(&b, n);
        niffi_skin_rigid(&m, &nm, n, in[0], in[1], in[2], in[3], in[4], in[5], a.a[0], a.a[1],
                         a.a[2], a.a[3], a.a[4], a.a[5]);
        niffi_skin_rigid_ref(&m, &nm, n, in[0], in[1], in[2], in[3], in[4], in[5], b.a[0], b.a[1],
                             b.a[2], b.a[3], b.a[4], b.a[5]);
        for (k = 0; k < 6; k++) AGREE(a.a[k], b.a[k], n + 1, 1e-5);
        for (k = 0; k < 6; k++) free(in[k]);
        outs_free(&a);
        outs_free(&b);
    }
}

/* ------------------------------------------------------------ weighted */

/* Plain per-node inputs as the file stores them: xyz triples and percents. */
typedef struct plain {
    uint32_t nodes, n;
    float *pos[16], *nrm[16], *w[16];
} plain;

static void plain_alloc(plain *p, uint32_t nodes, uint32_t n)
{
    uint32_t j;
    p->nodes = nodes;
    p->n = n;
    for (j = 0; j < nodes; j++) {
        p->pos[j] = falloc((size_t)n * 3);
        p->nrm[j] = falloc((size_t)n * 3);
        p->w[j] = falloc(n);
    }
}
static void plain_free(plain *p)
{
    uint32_t j;
    for (j = 0; j < p->nodes; j++) {
        free(p->pos[j]);
        free(p->nrm[j]);
        free(p->w[j]);
    }
}

/* Compile p into a fresh buffer (the caller frees *buf). */
static int compile_at(const plain *p, int with_normals, niffi_skin_weighted_part *part, float **buf,
                      size_t shift)
{
    size_t floats;
    if (!niffi_skin_weighted_size(p->nodes, p->n, with_normals, &floats)) return 0;
    *buf = falloc(floats + shift);
    return niffi_skin_weighted_build(
        part, *buf + shift, floats, p->nodes, p->n, (const float *const *)p->pos,
        with_normals ? (const float *const *)p->nrm : NULL, (const float *const *)p->w);
}
static int compile(const plain *p, int with_normals, niffi_skin_weighted_part *part, float **buf)
{
    return compile_at(p, with_normals, part, buf, 0);
}

/* Two nodes: node0 = identity, node1 = 90° about Z then + (0, 0, 4). Every
 * vertex is (1, 0, 0) with normal (0, 1, 0) in both local spaces, so node0
 * puts it at (1, 0, 0) / (0, 1, 0) and node1 at (0, 1, 4) / (-1, 0, 0). */
static void test_weighted_known(void)
{
    enum { N = 21 };
    float t0[3] = {0, 0, 0}, t1[3] = {0, 0, 4}, r0[3] = {0, 0, 0}, r1[3] = {0, 0, DEG(90)};
    float s[3] = {1, 1, 1};
    niffi_mat34 m[2], nm[2];
    niffi_skin_weighted_part part;
    plain p;
    outs o;
    float *buf;
    uint32_t i, j;
    CHECK(niffi_mat34_from_trs(&m[0], t0, r0, s, NIFFI_ROT_ORDER_XYZ));
    CHECK(niffi_mat34_from_trs(&m[1], t1, r1, s, NIFFI_ROT_ORDER_XYZ));
    niffi_mat34_normal(&nm[0], &m[0]);
    niffi_mat34_normal(&nm[1], &m[1]);
    plain_alloc(&p, 2, N);
    for (i = 0; i < N; i++) {
        for (j = 0; j < 2; j++) {
            p.pos[j][i * 3] = 1;
            p.pos[j][i * 3 + 1] = 0;
            p.pos[j][i * 3 + 2] = 0;
            p.nrm[j][i * 3] = 0;
            p.nrm[j][i * 3 + 1] = 1;
            p.nrm[j][i * 3 + 2] = 0;
        }
        /* alternate 50/50, 25/75, 100/0, 0/100 */
        p.w[0][i] = (i % 4 == 0) ? 50.0f : (i % 4 == 1) ? 25.0f : (i % 4 == 2) ? 100.0f : 0.0f;
        p.w[1][i] = 100.0f - p.w[0][i];
    }
    CHECK(compile(&p, 1, &part, &buf));
    CHECK_EQ_U32(part.node_num, 2);
    CHECK_EQ_U32(part.vtx_num, N);
    CHECK_EQ_U32(part.vtx_pad, 32);
    CHECK_EQ_U32(part.stride, 7);
    outs_init(&o, N);
    niffi_skin_weighted(&part, m, nm, o.a[0], o.a[1], o.a[2], o.a[3], o.a[4], o.a[5]);
    for (i = 0; i < N; i++) {
        switch (i % 4) {
        case 0:
            CHECK_POS(&o, i, 0.5f, 0.5f, 2.0f);
            CHECK_NRM(&o, i, -0.707106781f, 0.707106781f, 0);
            break;
        case 1:
            CHECK_POS(&o, i, 0.25f, 0.75f, 3.0f);
            CHECK_NRM(&o, i, -0.948683298f, 0.316227766f, 0);
            break;
        case 2:
            CHECK_POS(&o, i, 1, 0, 0);
            CHECK_NRM(&o, i, 0, 1, 0);
            break;
        default:
            CHECK_POS(&o, i, 0, 1, 4);
            CHECK_NRM(&o, i, -1, 0, 0);
            break;
        }
    }
    CHECK_END_SENTINEL(o, N);
    /* and the reference agrees on the same analytic case */
    outs_free(&o);
    outs_init(&o, N);
    niffi_skin_weighted_ref(2, N, (const float *const *)p.pos, (const float *const *)p.nrm,
                            (const float *const *)p.w, m, nm, o.a[0], o.a[1], o.a[2], o.a[3],
                            o.a[4], o.a[5]);
    CHECK_POS(&o, 0, 0.5f, 0.5f, 2.0f);
    CHECK_POS(&o, 1, 0.25f, 0.75f, 3.0f);
    CHECK_NRM(&o, 1, -0.948683298f, 0.316227766f, 0);
    outs_free(&o);
    free(buf);
    plain_free(&p);
}

/* Opposite normals blended 50/50 cancel: the result is (0, 0, 0), not NaN. */
static void test_weighted_zero_normal(void)
{
    niffi_mat34 m[2];
    niffi_skin_weighted_part part;
    plain p;
    outs o;
    float *buf;
    uint32_t j, k;
    niffi_mat34_identity(&m[0]);
    niffi_mat34_identity(&m[1]);
    plain_alloc(&p, 2, 1);
    for (j = 0; j < 2; j++) {
        for (k = 0; k < 3; k++) p.pos[j][k] = (float)k;
        p.nrm[j][0] = j ? -1.0f : 1.0f;
        p.nrm[j][1] = p.nrm[j][2] = 0.0f;
        p.w[j][0] = 50.0f;
    }
    CHECK(compile(&p, 1, &part, &buf));
    outs_init(&o, 1);
    niffi_skin_weighted(&part, m, m, o.a[0], o.a[1], o.a[2], o.a[3], o.a[4], o.a[5]);
    CHECK_POS(&o, 0, 0, 1, 2);
    CHECK_NRM(&o, 0, 0, 0, 0);
    outs_free(&o);
    free(buf);
    plain_free(&p);
}

/* The documented layout, checked float by float. */
static void test_weighted_layout(void)
{
    enum { N = 20 };
    plain p;
    niffi_skin_weighted_part part;
    float *buf, *raw;
    size_t floats;
    uint32_t i, j;
    plain_alloc(&p, 2, N);
    for (j = 0; j < 2; j++)
        for (i = 0; i < N; i++) {
            p.pos[j][i * 3] = (float)(i + 1);
            p.pos[j][i * 3 + 1] = (float)(j + 1);
            p.pos[j][i * 3 + 2] = -4.0f;
            p.nrm[j][i * 3] = 8.0f;
            p.nrm[j][i * 3 + 1] = 16.0f;
            p.nrm[j][i * 3 + 2] = (float)i;
            p.w[j][i] = j ? 25.0f : 75.0f;
        }
    CHECK(niffi_skin_weighted_size(2, N, 1, &floats));
    CHECK_EQ_U64(floats, 2 * 7 * 32 + 15); /* + alignment slack */
    CHECK(niffi_skin_weighted_size(2, N, 0, &floats));
    CHECK_EQ_U64(floats, 2 * 4 * 32 + 15);
    CHECK(compile(&p, 1, &part, &raw));
    buf = (float *)part.data;
    CHECK((uintptr_t)buf % 64 == 0);
    CHECK(buf >= raw && buf < raw + 16);
    /* node 1 (w = 0.25), vertex 3, in a 32-vertex block */
    CHECK_EQ_INT(buf[7 * 32 + 0 * 32 + 3], 1); /* 0.25 · 4 */
    CHECK(buf[7 * 32 + 1 * 32 + 3] == 0.5f);   /* 0.25 · 2 */
    CHECK_EQ_INT(buf[7 * 32 + 2 * 32 + 3], -1);
    CHECK(buf[7 * 32 + 3 * 32 + 3] == 0.25f);
    CHECK_EQ_INT(buf[7 * 32 + 4 * 32 + 3], 2);
    CHECK_EQ_INT(buf[7 * 32 + 5 * 32 + 3], 4);
    CHECK(buf[7 * 32 + 6 * 32 + 3] == 0.75f);
    /* node 0 (w = 0.75), vertex 0 */
    CHECK(buf[0] == 0.75f && buf[3 * 32] == 0.75f);
    /* padding vertices 20..31 are all zero */
    for (j = 0; j < 2 * 7; j++)
        for (i = N; i < 32; i++) CHECK(buf[j * 32 + i] == 0.0f);
    free(raw);
    /* without normals: stride 4, node 1 starts at 4 · 32 */
    CHECK(compile(&p, 0, &part, &raw));
    buf = (float *)part.data;
    CHECK_EQ_U32(part.stride, 4);
    CHECK(buf[4 * 32 + 3 * 32 + 3] == 0.25f);
    free(raw);
    plain_free(&p);
}

static void test_weighted_build_limits(void)
{
    size_t floats = 7;
    niffi_skin_weighted_part part;
    plain p;
    float buf[4 * 16 + 15 - 1];
    const float *none[1] = {NULL};
    /* overflow */
    CHECK_EQ_INT(niffi_skin_weighted_size(1000, 1000000, 1, &floats), /* 7e9 floats */
                 sizeof(size_t) >= 8 ? 1 : 0);
    CHECK_EQ_INT(niffi_skin_weighted_size(0xffffffffu, 0xfffffff0u, 1, &floats), 0);
    CHECK_EQ_INT(niffi_skin_weighted_size(1, 0xfffffff9u, 1, &floats), 0); /* pad > 2^32 - 1 */
    CHECK_EQ_U64(floats, 0);
    /* empty part: no floats, builds, evaluates to nothing */
    CHECK(niffi_skin_weighted_size(3, 0, 1, &floats));
    CHECK_EQ_U64(floats, 0);
    CHECK(niffi_skin_weighted_build(&part, NULL, 0, 3, 0, none, NULL, none));
    CHECK_EQ_U32(part.vtx_num, 0);
    niffi_skin_weighted(&part, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL);
    /* buffer one float short */
    plain_alloc(&p, 1, 5);
    memset(p.pos[0], 0, 15 * sizeof(float));
    memset(p.w[0], 0, 5 * sizeof(float));
    CHECK_EQ_INT(niffi_skin_weighted_build(&part, buf, sizeof buf / sizeof buf[0], 1, 5,
                                           (const float *const *)p.pos, NULL,
                                           (const float *const *)p.w),
                 0);
    CHECK(part.data == NULL && part.vtx_num == 0);
    plain_free(&p);
}

/* No nodes but vertices: zeros. */
static void test_weighted_no_nodes(void)
{
    niffi_skin_weighted_part part;
    outs o;
    const float *none[1] = {NULL};
    CHECK(niffi_skin_weighted_build(&part, NULL, 0, 0, 5, none, none, none));
    outs_init(&o, 5);
    niffi_skin_weighted(&part, NULL, NULL, o.a[0], o.a[1], o.a[2], o.a[3], o.a[4], o.a[5]);
    CHECK(o.a[0][4] == 0.0f && o.a[5][0] == 0.0f);
    CHECK_END_SENTINEL(o, 5);
    outs_free(&o);
}

static void weighted_random_case(uint32_t nodes, uint32_t n, int with_normals, int unit_sum)
{
    plain p;
    niffi_skin_weighted_part part;
    niffi_mat34 m[16], nm[16];
    outs a, b;
    float *buf;
    uint32_t i, j;
    int k;
    plain_alloc(&p, nodes, n);
    for (j = 0; j < nodes; j++) {
        rnd_matrix(&m[j], &nm[j]);
        for (i = 0; i < n * 3; i++) {
            p.pos[j][i] = rnd(-2, 2);
            p.nrm[j][i] = rnd(-1, 1);
        }
    }
    for (i = 0; i < n; i++) {
        float sum = 0.0f;
        for (j = 0; j < nodes; j++) sum += p.w[j][i] = rnd(0, 100);
        if (unit_sum)
            for (j = 0; j < nodes; j++) p.w[j][i] *= 100.0f / sum;
    }
    /* any start address works: shift the caller's buffer by 0..15 floats */
    if (!compile_at(&p, with_normals, &part, &buf, (size_t)(n % 16))) {
        TEST_FAIL_("compile failed for %u nodes, %u vertices", (unsigned)nodes, (unsigned)n);
        plain_free(&p);
        return;
    }
    outs_init(&a, n);
    outs_init(&b, n);
    niffi_skin_weighted(&part, m, nm, a.a[0], a.a[1], a.a[2], a.a[3], a.a[4], a.a[5]);
    niffi_skin_weighted_ref(
        nodes, n, (const float *const *)p.pos, with_normals ? (const float *const *)p.nrm : NULL,
        (const float *const *)p.w, m, nm, b.a[0], b.a[1], b.a[2], b.a[3], b.a[4], b.a[5]);
    for (k = 0; k < 6; k++)
        if (!AGREE(a.a[k], b.a[k], n + 1, 1e-5)) {
            fprintf(stderr, "  (nodes %u, vertices %u, normals %d, array %d)\n", (unsigned)nodes,
                    (unsigned)n, with_normals, k);
            break;
        }
    if (!with_normals) CHECK_UNTOUCHED(&a, 3, 6, n);
    outs_free(&a);
    outs_free(&b);
    free(buf);
    plain_free(&p);
}

static void test_weighted_vs_ref(void)
{
    static const uint32_t nodes[] = {1, 2, 3, 4, 5, 8, 13};
    static const uint32_t sizes[] = {1, 7, 16, 17, 511, 512, 513, 1000, 1553};
    size_t a, b;
    lcg_state = 2;
    for (a = 0; a < sizeof nodes / sizeof nodes[0]; a++)
        for (b = 0; b < sizeof sizes / sizeof sizes[0]; b++) {
            weighted_random_case(nodes[a], sizes[b], 1, 1);
            weighted_random_case(nodes[a], sizes[b], 0, (int)(b & 1));
        }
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
        niffi_morph_select(n, 0.0f, 0, &i0, &i1, &frac);
        CHECK(i0 == 0 && i1 == 1 && frac == 0.0f);
        niffi_morph_select(n, 0.0f, 1, &i0, &i1, &frac);
        CHECK(i0 == 0 && i1 == 0 && frac == 0.0f);
        niffi_morph_select(n, 180.0f, 0, &i0, &i1, &frac);
        CHECK(i0 == last && i1 == last && frac == 0.0f);
        niffi_morph_select(n, 180.0f, 1, &i0, &i1, &frac);
        CHECK(i0 == last && i1 == last && frac == 0.0f);
        /* clamped, and NaN counts as 0 */
        niffi_morph_select(n, -30.0f, 0, &i0, &i1, &frac);
        CHECK(i0 == 0 && i1 == 1 && frac == 0.0f);
        niffi_morph_select(n, 400.0f, 1, &i0, &i1, &frac);
        CHECK(i0 == last && i1 == last && frac == 0.0f);
        niffi_morph_select(n, (float)NAN, 0, &i0, &i1, &frac);
        CHECK(i0 == 0 && i1 == 1 && frac == 0.0f);
        for (t = 0; t < last; t++) {
            float at = (float)t * step;
            /* exactly on entry t */
            niffi_morph_select(n, at, 0, &i0, &i1, &frac);
            if (!(i0 == t && i1 == t + 1 && frac == 0.0f))
                TEST_FAIL_("N %u at %g: linear got %u %u %g", (unsigned)n, at, (unsigned)i0,
                           (unsigned)i1, frac);
            niffi_morph_select(n, at, 1, &i0, &i1, &frac);
            CHECK(i0 == t && i1 == t && frac == 0.0f);
            /* a quarter, a half (rounds up) and three quarters of a step on */
            niffi_morph_select(n, at + 0.25f * step, 0, &i0, &i1, &frac);
            CHECK(i0 == t && i1 == t + 1);
            CHECK_NEAR(frac, 0.25, 1e-6);
            niffi_morph_select(n, at + 0.25f * step, 1, &i0, &i1, &frac);
            CHECK(i0 == t && i1 == t && frac == 0.0f);
            niffi_morph_select(n, at + 0.5f * step, 0, &i0, &i1, &frac);
            CHECK(i0 == t && i1 == t + 1 && frac == 0.5f);
            niffi_morph_select(n, at + 0.5f * step, 1, &i0, &i1, &frac);
            if (!(i0 == t + 1 && i1 == t + 1 && frac == 0.0f))
                TEST_FAIL_("N %u half past %u: nearest got %u %u %g", (unsigned)n, (unsigned)t,
                           (unsigned)i0, (unsigned)i1, frac);
            niffi_morph_select(n, at + 0.75f * step, 0, &i0, &i1, &frac);
            CHECK(i0 == t && i1 == t + 1);
            CHECK_NEAR(frac, 0.75, 1e-6);
            niffi_morph_select(n, at + 0.75f * step, 1, &i0, &i1, &frac);
            CHECK(i0 == t + 1 && i1 == t + 1 && frac == 0.0f);
        }
    }
    /* a value off the table grid: 30° with 9 tables = entry 1 + 1/3 */
    {
        uint32_t i0, i1;
        float frac;
        niffi_morph_select(9, 30.0f, 0, &i0, &i1, &frac);
        CHECK(i0 == 1 && i1 == 2);
        CHECK_NEAR(frac, 1.0 / 3.0, 1e-6);
        niffi_morph_select(9, 30.0f, 1, &i0, &i1, &frac);
        CHECK(i0 == 1 && i1 == 1 && frac == 0.0f);
        niffi_morph_select(1, 90.0f, 0, &i0, &i1, &frac);
        CHECK(i0 == 0 && i1 == 0 && frac == 0.0f);
    }
}

static void test_morph_known(void)
{
    enum { N = 19 };
    float ax[N], ay[N], az[N], bx[N], by[N], bz[N], an[N], bn[N], zero[N];
    niffi_mat34 m = {{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 1}}}, nm;
    niffi_skin_soa a = {ax, ay, az, an, zero, zero}, b = {bx, by, bz, zero, bn, zero};
    outs o;
    uint32_t i;
    niffi_mat34_normal(&nm, &m);
    for (i = 0; i < N; i++) {
        ax[i] = 1, ay[i] = 0, az[i] = (float)i;
        bx[i] = 0, by[i] = 1, bz[i] = (float)i;
        an[i] = 1, bn[i] = 1, zero[i] = 0;
    }
    outs_init(&o, N);
    niffi_skin_morph(&m, &nm, N, &a, &b, 0.25f, o.a[0], o.a[1], o.a[2], o.a[3], o.a[4], o.a[5]);
    for (i = 0; i < N; i++) {
        CHECK_POS(&o, i, 0.75f, 0.25f, (float)i + 1.0f);
        CHECK_NRM(&o, i, 0.948683298f, 0.316227766f, 0);
    }
    niffi_skin_morph(&m, &nm, N, &a, &b, 0.5f, o.a[0], o.a[1], o.a[2], o.a[3], o.a[4], o.a[5]);
    CHECK_POS(&o, 18, 0.5f, 0.5f, 19.0f);
    CHECK_NRM(&o, 18, 0.707106781f, 0.707106781f, 0);
    /* exact entries read one table */
    niffi_skin_morph(&m, &nm, N, &a, &b, 0.0f, o.a[0], o.a[1], o.a[2], o.a[3], o.a[4], o.a[5]);
    CHECK_POS(&o, 3, 1, 0, 4);
    CHECK_NRM(&o, 3, 1, 0, 0);
    niffi_skin_morph(&m, &nm, N, &a, &b, 1.0f, o.a[0], o.a[1], o.a[2], o.a[3], o.a[4], o.a[5]);
    CHECK_POS(&o, 3, 0, 1, 4);
    CHECK_NRM(&o, 3, 0, 1, 0);
    CHECK_END_SENTINEL(o, N);
    outs_free(&o);
    /* no normals in a table: normal outputs untouched */
    outs_init(&o, N);
    a.nx = NULL;
    niffi_skin_morph(&m, &nm, N, &a, &b, 0.5f, o.a[0], o.a[1], o.a[2], o.a[3], o.a[4], o.a[5]);
    CHECK_POS(&o, 0, 0.5f, 0.5f, 1.0f);
    CHECK_UNTOUCHED(&o, 3, 6, N);
    niffi_skin_morph(&m, &nm, N, &a, &b, 0.0f, o.a[0], o.a[1], o.a[2], o.a[3], o.a[4], o.a[5]);
    CHECK_UNTOUCHED(&o, 3, 6, N);
    outs_free(&o);
}

static void test_morph_vs_ref(void)
{
    static const uint32_t sizes[] = {0, 1, 5, 16, 33, 700};
    static const float fracs[] = {0.0f, 0.3f, 0.5f, 0.999f, 1.0f};
    size_t si, fi;
    lcg_state = 3;
    for (si = 0; si < sizeof sizes / sizeof sizes[0]; si++) {
        uint32_t n = sizes[si], i;
        float *in[12];
        niffi_mat34 m, nm;
        niffi_skin_soa a, b;
        int k;
        for (k = 0; k < 12; k++) {
            in[k] = falloc(n);
            for (i = 0; i < n; i++) in[k][i] = rnd(-2, 2);
        }
        a.px = in[0], a.py = in[1], a.pz = in[2], a.nx = in[3], a.ny = in[4], a.nz = in[5];
        b.px = in[6], b.py = in[7], b.pz = in[8], b.nx = in[9], b.ny = in[10], b.nz = in[11];
        rnd_matrix(&m, &nm);
        for (fi = 0; fi < sizeof fracs / sizeof fracs[0]; fi++) {
            outs x, y;
            outs_init(&x, n);
            outs_init(&y, n);
            niffi_skin_morph(&m, &nm, n, &a, &b, fracs[fi], x.a[0], x.a[1], x.a[2], x.a[3], x.a[4],
                             x.a[5]);
            niffi_skin_morph_ref(&m, &nm, n, &a, &b, fracs[fi], y.a[0], y.a[1], y.a[2], y.a[3],
                                 y.a[4], y.a[5]);
            for (k = 0; k < 6; k++) AGREE(x.a[k], y.a[k], n + 1, 1e-5);
            outs_free(&x);
            outs_free(&y);
        }
        for (k = 0; k < 12; k++) free(in[k]);
    }
}

int main(void)
{
    RUN(test_rigid_known);
    RUN(test_rigid_scaled_normal);
    RUN(test_rigid_tiny_normal);
    RUN(test_rigid_no_normals);
    RUN(test_rigid_vs_ref);
    RUN(test_weighted_known);
    RUN(test_weighted_zero_normal);
    RUN(test_weighted_layout);
    RUN(test_weighted_build_limits);
    RUN(test_weighted_no_nodes);
    RUN(test_weighted_vs_ref);
    RUN(test_morph_select);
    RUN(test_morph_known);
    RUN(test_morph_vs_ref);
    return test_summary();
}
