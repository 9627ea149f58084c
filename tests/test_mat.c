/* Tests for src/eval/mat.c: exact expectations for the 3x4 affine helpers. */
#include "eval/mat.h"
#include "test.h"

#define PI_F   3.14159265358979f
#define DEG(d) ((float)(d) * (PI_F / 180.0f))

static void check_vec_(const char *what, int line, const float got[3], float x, float y, float z,
                       double eps)
{
    if (!(fabs(got[0] - x) <= eps && fabs(got[1] - y) <= eps && fabs(got[2] - z) <= eps))
        TEST_FAIL_("line %d: %s: got (%.9g, %.9g, %.9g), want (%.9g, %.9g, %.9g)", line, what,
                   got[0], got[1], got[2], x, y, z);
}
#define CHECK_VEC(got, x, y, z, eps) check_vec_(#got, __LINE__, got, x, y, z, eps)

static void check_mat_(const char *what, int line, const niff_mat34 *a, const niff_mat34 *b,
                       double eps)
{
    int r, c;
    for (r = 0; r < 3; r++)
        for (c = 0; c < 4; c++)
            if (!(fabs(a->m[r][c] - b->m[r][c]) <= eps)) {
                TEST_FAIL_("line %d: %s: [%d][%d] got %.9g, want %.9g", line, what, r, c,
                           a->m[r][c], b->m[r][c]);
                return;
            }
}
#define CHECK_MAT(a, b, eps) check_mat_(#a " vs " #b, __LINE__, a, b, eps)

static niff_mat34 mat(float a00, float a01, float a02, float a03, float a10, float a11, float a12,
                      float a13, float a20, float a21, float a22, float a23)
{
    niff_mat34 m = {{{a00, a01, a02, a03}, {a10, a11, a12, a13}, {a20, a21, a22, a23}}};
    return m;
}

static void test_identity_and_mul(void)
{
    niff_mat34 i, a, b, ab, want;
    float p[3] = {1, 2, 3}, o[3];
    niffi_mat34_identity(&i);
    want = mat(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0);
    CHECK_MAT(&i, &want, 0);
    a = mat(1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12);
    b = mat(2, 0, 1, 1, 0, 1, 0, 2, 1, 0, 3, 3);
    niffi_mat34_mul(&ab, &a, &b);
    /* rows of A times columns of B, translation = A3x3·tB + tA */
    want = mat(5, 2, 10, 18, 17, 6, 26, 46, 29, 10, 42, 74);
    CHECK_MAT(&ab, &want, 0);
    niffi_mat34_point(&ab, p, o);
    {
        float q[3];
        niffi_mat34_point(&b, p, q);
        niffi_mat34_point(&a, q, q); /* aliasing allowed */
        CHECK_VEC(o, q[0], q[1], q[2], 0);
    }
    niffi_mat34_mul(&a, &a, &i); /* out aliases a */
    want = mat(1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12);
    CHECK_MAT(&a, &want, 0);
    niffi_mat34_mul(&b, &i, &b); /* out aliases b */
    want = mat(2, 0, 1, 1, 0, 1, 0, 2, 1, 0, 3, 3);
    CHECK_MAT(&b, &want, 0);
}

static void test_point_dir(void)
{
    niff_mat34 a = mat(1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12);
    float v[3] = {1, -1, 2}, o[3];
    niffi_mat34_point(&a, v, o);
    CHECK_VEC(o, 9, 21, 33, 0);
    niffi_mat34_dir(&a, v, o);
    CHECK_VEC(o, 5, 13, 21, 0);
}

static void test_rotations(void)
{
    niff_mat34 r;
    float x[3] = {1, 0, 0}, y[3] = {0, 1, 0}, z[3] = {0, 0, 1}, o[3];
    niffi_mat34_rot_z(&r, DEG(90));
    niffi_mat34_point(&r, x, o);
    CHECK_VEC(o, 0, 1, 0, 1e-6);
    niffi_mat34_point(&r, y, o);
    CHECK_VEC(o, -1, 0, 0, 1e-6);
    niffi_mat34_rot_x(&r, DEG(90));
    niffi_mat34_point(&r, y, o);
    CHECK_VEC(o, 0, 0, 1, 1e-6);
    niffi_mat34_point(&r, z, o);
    CHECK_VEC(o, 0, -1, 0, 1e-6);
    niffi_mat34_rot_y(&r, DEG(90));
    niffi_mat34_point(&r, z, o);
    CHECK_VEC(o, 1, 0, 0, 1e-6);
    niffi_mat34_point(&r, x, o);
    CHECK_VEC(o, 0, 0, -1, 1e-6);
    niffi_mat34_rot_z(&r, DEG(30));
    niffi_mat34_point(&r, x, o);
    CHECK_VEC(o, 0.866025404f, 0.5f, 0, 1e-6);
    niffi_mat34_rot_z(&r, DEG(-45));
    niffi_mat34_point(&r, x, o);
    CHECK_VEC(o, 0.707106781f, -0.707106781f, 0, 1e-6);
}

/* (1, 2, 3) turned 90° about each axis in the order each byte code names;
 * worked by hand with Rx:(x,y,z)->(x,-z,y), Ry:->(z,y,-x), Rz:->(-y,x,z). */
static void test_rot_order_known(void)
{
    static const struct {
        uint32_t order;
        float x, y, z;
    } cases[] = {
        {NIFF_ANIM_ROT_ORDER_XYZ, 3, 2, -1}, {NIFF_ANIM_ROT_ORDER_XZY, 2, 1, -3},
        {NIFF_ANIM_ROT_ORDER_YXZ, -1, 3, 2}, {NIFF_ANIM_ROT_ORDER_YZX, -2, 1, 3},
        {NIFF_ANIM_ROT_ORDER_ZXY, 1, -3, 2}, {NIFF_ANIM_ROT_ORDER_ZYX, 3, -2, 1},
    };
    float t[3] = {0, 0, 0}, r[3] = {DEG(90), DEG(90), DEG(90)}, s[3] = {1, 1, 1};
    float p[3] = {1, 2, 3}, o[3];
    size_t k;
    CHECK_EQ_U32(NIFF_ANIM_ROT_ORDER_XYZ, 0x00010203u);
    CHECK_EQ_U32(NIFF_ANIM_ROT_ORDER_ZYX, 0x00030201u);
    for (k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        niff_mat34 m;
        CHECK_EQ_INT(niffi_mat34_from_trs(&m, t, r, s, cases[k].order), 1);
        niffi_mat34_point(&m, p, o);
        if (!(fabs(o[0] - cases[k].x) <= 1e-5 && fabs(o[1] - cases[k].y) <= 1e-5 &&
              fabs(o[2] - cases[k].z) <= 1e-5))
            TEST_FAIL_("order 0x%08lx: got (%g, %g, %g), want (%g, %g, %g)",
                       (unsigned long)cases[k].order, o[0], o[1], o[2], cases[k].x, cases[k].y,
                       cases[k].z);
    }
}

/* Each order on general angles equals the explicit product of the three
 * axis rotations, last-applied on the left. */
static void test_rot_order_products(void)
{
    static const struct {
        uint32_t order;
        int first, mid, last; /* 0 = X, 1 = Y, 2 = Z */
    } cases[] = {
        {NIFF_ANIM_ROT_ORDER_XYZ, 0, 1, 2}, {NIFF_ANIM_ROT_ORDER_XZY, 0, 2, 1},
        {NIFF_ANIM_ROT_ORDER_YXZ, 1, 0, 2}, {NIFF_ANIM_ROT_ORDER_YZX, 1, 2, 0},
        {NIFF_ANIM_ROT_ORDER_ZXY, 2, 0, 1}, {NIFF_ANIM_ROT_ORDER_ZYX, 2, 1, 0},
    };
    float t[3] = {0, 0, 0}, r[3] = {0.3f, -0.7f, 1.1f}, s[3] = {1, 1, 1};
    niff_mat34 axis[3];
    size_t k;
    niffi_mat34_rot_x(&axis[0], r[0]);
    niffi_mat34_rot_y(&axis[1], r[1]);
    niffi_mat34_rot_z(&axis[2], r[2]);
    for (k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        niff_mat34 m, want;
        niffi_mat34_mul(&want, &axis[cases[k].mid], &axis[cases[k].first]);
        niffi_mat34_mul(&want, &axis[cases[k].last], &want);
        CHECK_EQ_INT(niffi_mat34_from_trs(&m, t, r, s, cases[k].order), 1);
        CHECK_MAT(&m, &want, 1e-6);
    }
}

static void test_from_trs(void)
{
    float t[3] = {10, 20, 30}, r[3] = {0, 0, DEG(90)}, s[3] = {2, 3, 4};
    float p[3] = {1, 1, 1}, o[3];
    niff_mat34 m, ts, rs, ss, want;
    CHECK_EQ_INT(niffi_mat34_from_trs(&m, t, r, s, NIFF_ANIM_ROT_ORDER_XYZ), 1);
    niffi_mat34_point(&m, p, o); /* S: (2,3,4); Rz 90: (-3,2,4); T: (7,22,34) */
    CHECK_VEC(o, 7, 22, 34, 1e-5);

    /* general case equals T · Rz·Ry·Rx · S built by hand */
    r[0] = 0.4f;
    r[1] = -1.2f;
    r[2] = 2.5f;
    s[0] = -1.5f;
    CHECK_EQ_INT(niffi_mat34_from_trs(&m, t, r, s, NIFF_ANIM_ROT_ORDER_XYZ), 1);
    ts = mat(1, 0, 0, t[0], 0, 1, 0, t[1], 0, 0, 1, t[2]);
    ss = mat(s[0], 0, 0, 0, 0, s[1], 0, 0, 0, 0, s[2], 0);
    niffi_mat34_rot_x(&rs, r[0]);
    niffi_mat34_rot_y(&want, r[1]);
    niffi_mat34_mul(&rs, &want, &rs);
    niffi_mat34_rot_z(&want, r[2]);
    niffi_mat34_mul(&rs, &want, &rs);
    niffi_mat34_mul(&want, &rs, &ss);
    niffi_mat34_mul(&want, &ts, &want);
    CHECK_MAT(&m, &want, 1e-5);
}

static void test_from_trs_bad_order(void)
{
    static const uint32_t bad[] = {0,           0x00010201u, 0x00010103u, 0x01010203u, 0x00040102u,
                                   0x00000203u, 0x00010200u, 0xffffffffu, 0x10010203u};
    float t[3] = {0, 0, 0}, r[3] = {0, 0, 0}, s[3] = {1, 1, 1};
    niff_mat34 m = mat(7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7), keep = m;
    size_t k;
    for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        CHECK_EQ_INT(niffi_mat34_from_trs(&m, t, r, s, bad[k]), 0);
        CHECK_MAT(&m, &keep, 0);
    }
}

/* p = a product of m and its inverse: identity, 3x3 part to 2e-5, the
 * translation to a tolerance scaled by the translations' magnitude. */
static void check_inverse_product(const niff_mat34 *p, const niff_mat34 *m, const niff_mat34 *inv,
                                  int line)
{
    double mag = 1.0;
    int r, c;
    for (r = 0; r < 3; r++) {
        if (fabs(m->m[r][3]) > mag) mag = fabs(m->m[r][3]);
        if (fabs(inv->m[r][3]) > mag) mag = fabs(inv->m[r][3]);
    }
    for (r = 0; r < 3; r++)
        for (c = 0; c < 4; c++) {
            double want = (r == c) ? 1.0 : 0.0, eps = (c == 3) ? 2e-6 * mag : 2e-5;
            if (!(fabs(p->m[r][c] - want) <= eps))
                TEST_FAIL_("line %d: [%d][%d] got %.9g, want %g (eps %g)", line, r, c, p->m[r][c],
                           want, eps);
        }
}

static void test_inverse(void)
{
    static const float trs[][9] = {
        {1, 2, 3, 0.1f, 0.2f, 0.3f, 1, 1, 1},
        {-5, 0.5f, 7, 1.3f, -0.4f, 2.9f, 2, 0.5f, 3},
        {100, -200, 50, -2.0f, 1.0f, 0.5f, 0.01f, 0.02f, 0.05f},
        {0, 0, 0, 0.7f, 0.7f, -0.7f, -1, 1, 2},
    };
    niff_mat34 m, inv, p, keep;
    size_t k;
    for (k = 0; k < sizeof trs / sizeof trs[0]; k++) {
        CHECK(niffi_mat34_from_trs(&m, trs[k], trs[k] + 3, trs[k] + 6, NIFF_ANIM_ROT_ORDER_ZXY));
        CHECK_EQ_INT(niffi_mat34_inverse(&inv, &m), 1);
        niffi_mat34_mul(&p, &inv, &m);
        check_inverse_product(&p, &m, &inv, __LINE__);
        niffi_mat34_mul(&p, &m, &inv);
        check_inverse_product(&p, &m, &inv, __LINE__);
    }
    /* translation and scale only: exact */
    m = mat(2, 0, 0, 4, 0, 4, 0, -8, 0, 0, 0.5f, 1);
    CHECK_EQ_INT(niffi_mat34_inverse(&inv, &m), 1);
    p = mat(0.5f, 0, 0, -2, 0, 0.25f, 0, 2, 0, 0, 2, -2);
    CHECK_MAT(&inv, &p, 0);
    /* in place */
    CHECK_EQ_INT(niffi_mat34_inverse(&m, &m), 1);
    CHECK_MAT(&m, &p, 0);

    /* singular: zero scale, and two equal rows; out left unchanged */
    keep = mat(9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9);
    inv = keep;
    m = mat(1, 0, 0, 1, 0, 1, 0, 2, 0, 0, 0, 3);
    CHECK_EQ_INT(niffi_mat34_inverse(&inv, &m), 0);
    CHECK_MAT(&inv, &keep, 0);
    m = mat(1, 2, 3, 0, 1, 2, 3, 0, 0, 1, 5, 0);
    CHECK_EQ_INT(niffi_mat34_inverse(&inv, &m), 0);
    CHECK_MAT(&inv, &keep, 0);
    m = mat(0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0);
    CHECK_EQ_INT(niffi_mat34_inverse(&inv, &m), 0);
    /* small but regular scale is not singular */
    m = mat(1e-4f, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0);
    CHECK_EQ_INT(niffi_mat34_inverse(&inv, &m), 1);
    CHECK_NEAR(inv.m[0][0], 1e4, 1e-2);
}

static void test_normal_matrix(void)
{
    niff_mat34 m, n, want;
    float t[3] = {5, 6, 7}, r[3] = {0.3f, 1.2f, -0.8f}, s[3] = {3, 0.5f, 2};
    float tan_[3] = {1, 2, -1}, nrm[3] = {1, 1, 3}, a[3], b[3]; /* tan_ · nrm = 0 */
    /* diagonal scale: inverse, translation dropped */
    m = mat(2, 0, 0, 9, 0, 4, 0, 9, 0, 0, 8, 9);
    CHECK_EQ_INT(niffi_mat34_normal(&n, &m), 1);
    want = mat(0.5f, 0, 0, 0, 0, 0.25f, 0, 0, 0, 0, 0.125f, 0);
    CHECK_MAT(&n, &want, 0);
    /* rotation: the normal matrix is the rotation itself */
    niffi_mat34_rot_y(&m, 0.9f);
    CHECK_EQ_INT(niffi_mat34_normal(&n, &m), 1);
    CHECK_MAT(&n, &m, 1e-6);
    /* mirror keeps the sign of the true inverse-transpose */
    m = mat(-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0);
    CHECK_EQ_INT(niffi_mat34_normal(&n, &m), 1);
    CHECK_MAT(&n, &m, 0);
    /* a transformed normal stays perpendicular to a transformed tangent */
    CHECK(niffi_mat34_from_trs(&m, t, r, s, NIFF_ANIM_ROT_ORDER_XYZ));
    CHECK_EQ_INT(niffi_mat34_normal(&n, &m), 1);
    niffi_mat34_dir(&m, tan_, a);
    niffi_mat34_dir(&n, nrm, b);
    CHECK_NEAR(a[0] * b[0] + a[1] * b[1] + a[2] * b[2], 0, 1e-5);
    CHECK(n.m[0][3] == 0 && n.m[1][3] == 0 && n.m[2][3] == 0);
    /* singular: the cofactor matrix; flattening Z keeps the Z normal */
    m = mat(1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 0, 1);
    CHECK_EQ_INT(niffi_mat34_normal(&n, &m), 0);
    want = mat(0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0);
    CHECK_MAT(&n, &want, 0);
}

static void test_angle(void)
{
    float x[3] = {1, 0, 0}, y[3] = {0, 5, 0}, nx[3] = {-2, 0, 0}, d[3] = {1, 1, 0};
    float tiny[3] = {1e-3f, 1e-3f, 1e-3f}, big[3] = {3, 3, 3}, zero[3] = {0, 0, 0};
    float u[3] = {0.5f, 0.8660254f, 0};
    CHECK_NEAR(niffi_vec3_angle_deg(x, y), 90, 1e-5);
    CHECK_NEAR(niffi_vec3_angle_deg(x, x), 0, 1e-5);
    CHECK_NEAR(niffi_vec3_angle_deg(x, nx), 180, 1e-5);
    CHECK_NEAR(niffi_vec3_angle_deg(x, d), 45, 1e-5);
    CHECK_NEAR(niffi_vec3_angle_deg(x, u), 60, 1e-4);
    /* parallel vectors of very different length: clamped, never NaN */
    CHECK_NEAR(niffi_vec3_angle_deg(tiny, big), 0, 1e-2);
    CHECK_EQ_INT(niffi_vec3_angle_deg(x, zero), 0);
    CHECK_EQ_INT(niffi_vec3_angle_deg(zero, zero), 0);
}

static void test_to_mat44(void)
{
    niff_mat34 m = mat(1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12);
    float o[16];
    static const float want[16] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 0, 0, 0, 1};
    niffi_mat34_to_mat44(&m, o);
    CHECK_MEM(o, want, sizeof want);
}

int main(void)
{
    RUN(test_identity_and_mul);
    RUN(test_point_dir);
    RUN(test_rotations);
    RUN(test_rot_order_known);
    RUN(test_rot_order_products);
    RUN(test_from_trs);
    RUN(test_from_trs_bad_order);
    RUN(test_inverse);
    RUN(test_normal_matrix);
    RUN(test_angle);
    RUN(test_to_mat44);
    return test_summary();
}
