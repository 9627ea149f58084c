/* Tests for bind-pose recovery and the copy spread (src/eval/bind.c,
 * include/niff/eval.h) and the point-set fits under them (src/eval/fit.c):
 * fits of hand-made point sets, the arm example's copies at a bent elbow
 * (distances worked out by hand), synthetic skins whose bind matrices
 * (with rotation and non-uniform scale) are chosen first and their copies
 * derived from them, planar copies (the rigid fallback), errors, and the two
 * real envelope files. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eval/fit.h"
#include "niff/build.h"
#include "niff/eval.h"
#include "niff/niff.h"
#include "test.h"
#include "test_util.h"

#define NIFF_EXAMPLES_NO_MAIN
#include "../examples/make_examples.c"

#define PI_D   3.14159265358979323846
#define RAD(d) ((float)((d) * (PI_D / 180.0)))

static uint32_t must(uint32_t v, const niff_error *err, int line)
{
    if (v == NIFF_NONE) {
        fprintf(stderr, "test_bind.c:%d: builder failed: %s: %s\n", line, err->path, err->message);
        exit(2);
    }
    return v;
}
#define MUST(call) must((call), &err, __LINE__)

static void check_mat(const char *what, int line, const niff_mat34 *m, const double e[3][4],
                      double eps)
{
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 4; c++)
            if (!(fabs(m->m[r][c] - e[r][c]) <= eps)) {
                TEST_FAIL_("line %d: %s m[%d][%d]: got %.7f, want %.7f", line, what, r, c,
                           m->m[r][c], e[r][c]);
                return;
            }
}
#define CHECK_MAT(m, eps, ...)                 \
    do {                                       \
        const double e_[3][4] = __VA_ARGS__;   \
        check_mat(#m, __LINE__, (m), e_, eps); \
    } while (0)

/* ------------------------------------------------------------------- fits */

/* dst = M·src for a known affine M (shear and scale included): the fit
 * gives M back; four coplanar points leave it open. */
static void test_fit_affine(void)
{
    static const double m[3][4] = {{2, 1, 0, 1}, {0, 1, 0.5, -2}, {0, 0, 3, 4}};
    double src[6 * 3] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1, -2, 3, 0.5}, dst[6 * 3];
    niffi_aff out;
    for (int i = 0; i < 6; i++)
        for (int r = 0; r < 3; r++)
            dst[3 * i + r] = m[r][0] * src[3 * i] + m[r][1] * src[3 * i + 1] +
                             m[r][2] * src[3 * i + 2] + m[r][3];
    CHECK_EQ_INT(niffi_fit_affine(6, src, dst, NULL, &out), 1);
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 4; c++) CHECK_NEAR(out.m[r][c], m[r][c], 1e-12);
    /* weights: a 7th pair far off with weight 0 changes nothing */
    double src7[7 * 3], dst7[7 * 3], w[7] = {1, 1, 1, 1, 1, 1, 0};
    memcpy(src7, src, sizeof src);
    memcpy(dst7, dst, sizeof dst);
    for (int k = 0; k < 3; k++) src7[18 + k] = 5, dst7[18 + k] = -100;
    CHECK_EQ_INT(niffi_fit_affine(7, src7, dst7, w, &out), 1);
    CHECK_NEAR(out.m[1][2], 0.5, 1e-12);
    /* the unit square at z = 0: no affine map is determined */
    double flat[4 * 3] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    CHECK_EQ_INT(niffi_fit_affine(4, flat, flat, NULL, &out), 0);
    CHECK_NEAR(out.m[0][0], 1, 0); /* identity */
    CHECK_EQ_INT(niffi_fit_affine(3, src, dst, NULL, &out), 0);
}

/* A rotation of 90° about Z and a translation come back from a rigid fit;
 * a mirrored set still gives a proper rotation (det +1). */
static void test_fit_rigid(void)
{
    double src[4 * 3] = {1, 0, 0, 0, 2, 0, 0, 0, 3, 1, 1, 1}, dst[4 * 3], mir[4 * 3];
    niffi_aff out;
    for (int i = 0; i < 4; i++) {
        /* Rz(90): (x, y, z) -> (-y, x, z), then + (5, 6, 7) */
        dst[3 * i] = -src[3 * i + 1] + 5;
        dst[3 * i + 1] = src[3 * i] + 6;
        dst[3 * i + 2] = src[3 * i + 2] + 7;
        mir[3 * i] = -src[3 * i], mir[3 * i + 1] = src[3 * i + 1], mir[3 * i + 2] = src[3 * i + 2];
    }
    CHECK_EQ_INT(niffi_fit_rigid(4, src, dst, NULL, &out), 1);
    static const double want[3][4] = {{0, -1, 0, 5}, {1, 0, 0, 6}, {0, 0, 1, 7}};
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 4; c++) CHECK_NEAR(out.m[r][c], want[r][c], 1e-12);
    CHECK_EQ_INT(niffi_fit_rigid(4, src, mir, NULL, &out), 1);
    double(*a)[4] = out.m;
    double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                 a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                 a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    CHECK_NEAR(det, 1, 1e-12);
    CHECK_EQ_INT(niffi_fit_rigid(0, src, dst, NULL, &out), 0);
    /* one point: the translation alone */
    CHECK_EQ_INT(niffi_fit_rigid(1, src, dst, NULL, &out), 1);
    CHECK_NEAR(out.m[0][3], 5 - 1, 1e-12);
    CHECK_NEAR(out.m[1][3], 7, 1e-12);
}

static void test_solve_spd(void)
{
    /* [[4,2],[2,3]]·x = [[2, 8], [1, 7]] -> x = [[0.5, 1.25], [0, 1.5]] */
    double a[4] = {4, 2, 2, 3}, b[4] = {2, 8, 1, 7};
    CHECK_EQ_INT(niffi_solve_spd(a, b, 2, 2), 1);
    CHECK_NEAR(b[0], 0.5, 1e-15);
    CHECK_NEAR(b[1], 1.25, 1e-15);
    CHECK_NEAR(b[2], 0, 1e-15);
    CHECK_NEAR(b[3], 1.5, 1e-15);
    double s[4] = {1, 1, 1, 1}, r[2] = {1, 1};
    CHECK_EQ_INT(niffi_solve_spd(s, r, 2, 1), 0);
}

static void test_eigen_sym4(void)
{
    /* diag(1, 2, 3, 4) turned by a rotation in the (0, 3) plane */
    double c = cos(0.3), s = sin(0.3), m[16] = {0}, val[4], vec[16];
    m[0] = c * c * 1 + s * s * 4, m[15] = s * s * 1 + c * c * 4;
    m[3] = m[12] = c * s * (4 - 1);
    m[5] = 2, m[10] = 3;
    niffi_eigen_sym4(m, val, vec);
    CHECK_NEAR(val[0], 4, 1e-12);
    CHECK_NEAR(val[1], 3, 1e-12);
    CHECK_NEAR(val[2], 2, 1e-12);
    CHECK_NEAR(val[3], 1, 1e-12);
    CHECK_NEAR(fabs(vec[0 * 4 + 0]), s, 1e-12); /* eigenvector of 4: (s, 0, 0, c) */
    CHECK_NEAR(fabs(vec[3 * 4 + 0]), c, 1e-12);
}

/* ------------------------------------------------------------- the spread */

/* The arm (examples/make_examples.c): the WeightedPart has two rings of 4
 * vertices (radius 0.5) at x = 1.5 and 2.5, stored in the shoulder's space
 * and in the elbow's (elbow at x = 2). Straight: the copies coincide. Elbow
 * turned 90° about Z: the shoulder's copy of (1.5, y, z) stays, the elbow's
 * (-0.5, y, z) goes to (2 - y, -0.5, z): distances 1 (y = ±0.5) and
 * sqrt(0.5) (y = 0), the same on the other ring; rms = sqrt(6/8). Model:
 * x 0..2.5, y -0.5..2, z -0.5..0.5, diagonal sqrt(13.5). */
static void test_spread_arm(void)
{
    niff_error err;
    niff_file *f = make_arm(&err);
    niff_copy_spread sp;
    CHECK(f != NULL);
    if (!f) return;
    niff_pose *p = niff_pose_create(f, NULL, &err);
    CHECK_EQ_INT(niff_copy_spread_measure(f, p->world, NULL, &sp, &err), 0);
    CHECK_EQ_U64(sp.pair_num, 8);
    CHECK_NEAR(sp.max, 0, 1e-6);
    CHECK_NEAR(sp.model_size, sqrt(18.0), 1e-6);
    const float r[3] = {0, 0, RAD(90)};
    niff_pose_set_rotate(p, niff_node_find(f, "elbow"), r);
    niff_pose_update(p);
    CHECK_EQ_INT(niff_copy_spread_measure(f, p->world, NULL, &sp, &err), 0);
    CHECK_NEAR(sp.max, 1, 1e-6);
    CHECK_NEAR(sp.rms, sqrt(0.75), 1e-6);
    CHECK_EQ_U64(sp.weighted_pair_num, 8); /* 75/25 and 25/75 weights */
    CHECK_NEAR(sp.weighted_max, 1, 1e-6);
    CHECK_NEAR(sp.model_size, sqrt(13.5), 1e-6);
    CHECK_NEAR(sp.max_relative, 1 / sqrt(13.5), 1e-6);
    CHECK_NEAR(sp.rms_relative, sqrt(0.75) / sqrt(13.5), 1e-6);
    CHECK_EQ_INT(niff_copy_spread_measure(NULL, p->world, NULL, &sp, &err), -1);
    CHECK_EQ_INT(err.code, NIFF_E_INVALID_ARGUMENT);
    niff_pose_free(p);
    niff_free(f);
}

/* ---------------------------------------------------------- the recovery */

/* The arm with the shoulder moved to (1, 2, 3) and the elbow bent by 90° in
 * the file's own pose: the elbow's bind matrix is the straight arm's,
 * T(3, 2, 3); the shoulder (the group's root) keeps its pose; arm_skin is in
 * no WeightedPart. */
static void test_bind_arm(void)
{
    niff_error err;
    niff_file *f = make_arm(&err);
    CHECK(f != NULL);
    if (!f) return;
    uint32_t shoulder = niff_node_find(f, "shoulder"), elbow = niff_node_find(f, "elbow");
    uint32_t skin = niff_node_find(f, "arm_skin");
    niff_anim *sa = &f->anim_list.anim_group[f->obj_list.obj[shoulder].obj_anim_link].anim[0];
    niff_anim *ea = &f->anim_list.anim_group[f->obj_list.obj[elbow].obj_anim_link].anim[0];
    sa->translate_x = 1, sa->translate_y = 2, sa->translate_z = 3;
    ea->rotate_axis_z = RAD(90);
    niff_bind_pose *b = niff_bind_pose_recover(f, NULL, &err);
    CHECK(b != NULL);
    if (!b) {
        niff_free(f);
        return;
    }
    CHECK_EQ_U32(b->node_num, 3);
    CHECK_EQ_U32(b->source[shoulder], NIFF_BIND_SOURCE_ANCHOR);
    CHECK_EQ_U32(b->source[elbow], NIFF_BIND_SOURCE_AFFINE);
    CHECK_EQ_U32(b->source[skin], NIFF_BIND_SOURCE_POSE);
    CHECK_EQ_U32(b->anchor[elbow], shoulder);
    CHECK_EQ_U32(b->anchor[shoulder], shoulder);
    CHECK_EQ_U32(b->anchor[skin], NIFF_NONE);
    CHECK_MAT(&b->world[shoulder], 1e-6, {{1, 0, 0, 1}, {0, 1, 0, 2}, {0, 0, 1, 3}});
    CHECK_MAT(&b->world[elbow], 1e-6, {{1, 0, 0, 3}, {0, 1, 0, 2}, {0, 0, 1, 3}});
    CHECK(b->spread.max < 1e-6);
    CHECK(b->node_rms[elbow] < 1e-6);
    CHECK_EQ_U64(b->spread.pair_num, 8);
    CHECK_NEAR(b->reference.max, 1, 1e-6);
    CHECK_NEAR(b->reference.rms, sqrt(0.75), 1e-6);
    CHECK_NEAR(b->spread.model_size, sqrt(18.0), 1e-5);
    niff_bind_pose_free(b);
    niff_free(f);
}

/* Bind matrices chosen first, in world space:
 *   A = T(1, 0, 0)                               (a root Obj: the anchor)
 *   B = T(1, 3, 0) · Rz(90) · S(2, 1, 1)         (x, y, z) -> (1 - y, 3 + 2x, z)
 *   C = T(1, 3, 4) · S(1, 1, 0.5)                (x, y, z) -> (1 + x, 3 + y, 4 + z/2)
 * Part 0 over A and B, part 1 over B and C (five points each, not coplanar),
 * each copy the inverse image of the world point. The file's own pose is
 * elsewhere (B turned 30° under A, C at B's origin). */
static const double part_p[2][5][3] = {{{1, 0, 0}, {2, 1, 0}, {1, 2, 1}, {3, 0, 2}, {0, 1, 1}},
                                       {{1, 3, 4}, {2, 3, 5}, {0, 4, 4.5}, {1, 2, 6}, {2, 5, 3}}};

static void inverse_a(const double p[3], niff_vtx *v)
{
    v->x_coordinate = (float)(p[0] - 1), v->y_coordinate = (float)p[1];
    v->z_coordinate = (float)p[2];
}

static void inverse_b(const double p[3], niff_vtx *v)
{
    /* (1 - y, 3 + 2x, z) = p  ->  x = (p1 - 3)/2, y = 1 - p0, z = p2 */
    v->x_coordinate = (float)((p[1] - 3) / 2), v->y_coordinate = (float)(1 - p[0]);
    v->z_coordinate = (float)p[2];
}

static void inverse_c(const double p[3], niff_vtx *v)
{
    v->x_coordinate = (float)(p[0] - 1), v->y_coordinate = (float)(p[1] - 3);
    v->z_coordinate = (float)((p[2] - 4) * 2);
}

typedef void (*inverse_fn)(const double p[3], niff_vtx *v);

static void add_part(niff_file *f, uint32_t env, const double (*pts)[3], uint32_t n,
                     const uint32_t obj[2], const inverse_fn inv[2])
{
    niff_error err;
    niff_weighted_node node[2];
    niff_vtx v[8];
    niff_vector nv[8];
    float w[8];
    for (int j = 0; j < 2; j++) {
        for (uint32_t i = 0; i < n; i++) {
            inv[j](pts[i], &v[i]);
            nv[i].x_vector = 1, nv[i].y_vector = 0, nv[i].z_vector = 0;
            w[i] = 50;
        }
        niff_weighted_node nd = {NIFF_TAG_OBJ_LIST,
                                 obj[j],
                                 MUST(niff_add_weight_group(f, 0, w, n, &err)),
                                 MUST(niff_add_vtx_group(f, 0, v, n, &err)),
                                 MUST(niff_add_vtx_nv_group(f, nv, n, &err)),
                                 NIFF_NONE,
                                 NIFF_NONE,
                                 NIFF_NONE};
        node[j] = nd;
    }
    MUST(niff_add_weighted_part(f, env, 0, NIFF_NONE, node, 2, &err));
}

static uint32_t add_obj(niff_file *f, const char *name, uint32_t parent, float tx, float ty,
                        float tz, double rz_deg)
{
    niff_error err;
    niff_transform xf = {{tx, ty, tz}, {0, 0, RAD(rz_deg)}, {1, 1, 1}, NIFF_ANIM_ROT_ORDER_XYZ};
    return MUST(niff_add_obj(f, MUST(niff_add_name(f, name, &err)), parent, &xf, &err));
}

/* The three-node skin; `flat` moves every point of part 0 onto z = 0 and
 * makes B rigid (no scale), so that part 0 alone cannot fix an affine B. */
static niff_file *three_node_skin(int flat, uint32_t id[4])
{
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    if (!f) exit(2);
    id[0] = add_obj(f, "A", NIFF_NONE, 1, 0, 0, 0);
    id[1] = add_obj(f, "B", id[0], 2, 0, 0, 30);
    id[2] = add_obj(f, "C", id[1], 0, 0, 0, 0);
    id[3] = add_obj(f, "D", NIFF_NONE, 0, 0, 7, 0);
    uint32_t env = MUST(niff_add_envelope(f, 0, &err));
    double p0[5][3];
    memcpy(p0, part_p[0], sizeof p0);
    if (flat)
        for (int i = 0; i < 5; i++) p0[i][2] = 0;
    const uint32_t ab[2] = {id[0], id[1]}, bc[2] = {id[1], id[2]};
    const inverse_fn inv_ab[2] = {inverse_a, inverse_b}, inv_bc[2] = {inverse_b, inverse_c};
    add_part(f, env, (const double(*)[3])p0, 5, ab, inv_ab);
    if (!flat) add_part(f, env, part_p[1], 5, bc, inv_bc);
    return f;
}

static void test_bind_scaled_chain(void)
{
    niff_error err;
    uint32_t id[4];
    niff_file *f = three_node_skin(0, id);
    niff_bind_pose *b = niff_bind_pose_recover(f, NULL, &err);
    CHECK(b != NULL);
    if (!b) {
        niff_free(f);
        return;
    }
    CHECK_EQ_U32(b->source[id[0]], NIFF_BIND_SOURCE_ANCHOR);
    CHECK_EQ_U32(b->source[id[1]], NIFF_BIND_SOURCE_AFFINE);
    CHECK_EQ_U32(b->source[id[2]], NIFF_BIND_SOURCE_AFFINE);
    CHECK_EQ_U32(b->source[id[3]], NIFF_BIND_SOURCE_POSE);
    CHECK_EQ_U32(b->anchor[id[2]], id[0]);
    CHECK_MAT(&b->world[id[0]], 1e-6, {{1, 0, 0, 1}, {0, 1, 0, 0}, {0, 0, 1, 0}});
    CHECK_MAT(&b->world[id[1]], 1e-5, {{0, -1, 0, 1}, {2, 0, 0, 3}, {0, 0, 1, 0}});
    CHECK_MAT(&b->world[id[2]], 1e-5, {{1, 0, 0, 1}, {0, 1, 0, 3}, {0, 0, 0.5, 4}});
    CHECK_MAT(&b->world[id[3]], 1e-6, {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 7}});
    CHECK_EQ_U64(b->spread.pair_num, 10);
    CHECK(b->spread.max < 1e-5);
    CHECK(b->reference.max > 1);
    /* asked for rotations only: B's and C's scales cannot be met */
    niff_bind_opts rigid;
    memset(&rigid, 0, sizeof rigid);
    rigid.flags = NIFF_BIND_RIGID;
    niff_bind_pose *r = niff_bind_pose_recover(f, &rigid, &err);
    CHECK(r != NULL);
    if (r) {
        CHECK_EQ_U32(r->source[id[1]], NIFF_BIND_SOURCE_RIGID);
        CHECK_EQ_U32(r->source[id[2]], NIFF_BIND_SOURCE_RIGID);
        CHECK(r->spread.max > 0.1);
        niff_bind_pose_free(r);
    }
    /* the reference pose at another frame, under other options: the anchor
     * follows it, the fitted nodes follow the anchor */
    niff_pose *ref = niff_pose_create(f, NULL, &err);
    const float up5[3] = {1, 5, 0};
    niff_pose_set_translate(ref, id[0], up5);
    niff_pose_update(ref);
    niff_bind_opts with_ref;
    memset(&with_ref, 0, sizeof with_ref);
    with_ref.reference = ref;
    niff_bind_pose *from_ref = niff_bind_pose_recover(f, &with_ref, &err);
    CHECK(from_ref != NULL);
    if (from_ref) {
        CHECK_MAT(&from_ref->world[id[0]], 1e-6, {{1, 0, 0, 1}, {0, 1, 0, 5}, {0, 0, 1, 0}});
        CHECK_MAT(&from_ref->world[id[1]], 1e-5, {{0, -1, 0, 1}, {2, 0, 0, 8}, {0, 0, 1, 0}});
        niff_bind_pose_free(from_ref);
    }
    niff_pose_free(ref);
    niff_anim_group *g = &f->anim_list.anim_group[f->obj_list.obj[id[0]].obj_anim_link];
    g->anim[0].translate_y = 5;
    niff_bind_pose *moved = niff_bind_pose_recover(f, NULL, &err);
    CHECK(moved != NULL);
    if (moved) {
        CHECK_MAT(&moved->world[id[1]], 1e-5, {{0, -1, 0, 1}, {2, 0, 0, 8}, {0, 0, 1, 0}});
        niff_bind_pose_free(moved);
    }
    niff_bind_pose_free(b);
    niff_free(f);
}

/* All of part 0 on one plane: the affine system is singular (nothing fixes
 * B's Z column). The copies fix the rest, and the open column is drawn to
 * the reference pose's (issue 20: before, the whole group was fitted as
 * rotations, which cannot meet a scaled bind, as Monster.glb's pruned skin
 * showed), so B's bind matrix (rigid here: T(1, 3, 0)·Rz(90), i.e. B above
 * without the scale, whose Z column (0, 0, 1) is the reference pose's)
 * comes back as an affine fit. */
static void inverse_b_rigid(const double p[3], niff_vtx *v)
{
    v->x_coordinate = (float)(p[1] - 3), v->y_coordinate = (float)(1 - p[0]);
    v->z_coordinate = (float)p[2];
}

static void test_bind_planar_copies(void)
{
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    uint32_t a = add_obj(f, "A", NIFF_NONE, 1, 0, 0, 0);
    uint32_t bb = add_obj(f, "B", a, 2, 0, 0, 30);
    uint32_t env = MUST(niff_add_envelope(f, 0, &err));
    double p0[5][3];
    memcpy(p0, part_p[0], sizeof p0);
    for (int i = 0; i < 5; i++) p0[i][2] = 0;
    const uint32_t ab[2] = {a, bb};
    const inverse_fn inv[2] = {inverse_a, inverse_b_rigid};
    add_part(f, env, (const double(*)[3])p0, 5, ab, inv);
    niff_bind_pose *b = niff_bind_pose_recover(f, NULL, &err);
    CHECK(b != NULL);
    if (b) {
        CHECK_EQ_U32(b->source[bb], NIFF_BIND_SOURCE_AFFINE);
        CHECK_MAT(&b->world[bb], 1e-5, {{0, -1, 0, 1}, {1, 0, 0, 3}, {0, 0, 1, 0}});
        CHECK(b->spread.max < 1e-5);
        niff_bind_pose_free(b);
    }
    niff_free(f);
}

/* The same plane with B scaled (T(1, 3, 0)·Rz(90)·S(2, 1, 1)), as weight
 * pruning leaves a joint of a scaled skin: no rotation meets the copies
 * (the rigid fallback of before issue 20 left them 0.5 apart); the affine
 * fit, its open Z column drawn to the reference pose's (0, 0, 1), does. */
static void test_bind_planar_scaled(void)
{
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    uint32_t a = add_obj(f, "A", NIFF_NONE, 1, 0, 0, 0);
    uint32_t bb = add_obj(f, "B", a, 2, 0, 0, 30);
    uint32_t env = MUST(niff_add_envelope(f, 0, &err));
    double p0[5][3];
    memcpy(p0, part_p[0], sizeof p0);
    for (int i = 0; i < 5; i++) p0[i][2] = 0;
    const uint32_t ab[2] = {a, bb};
    const inverse_fn inv[2] = {inverse_a, inverse_b};
    add_part(f, env, (const double(*)[3])p0, 5, ab, inv);
    niff_bind_pose *b = niff_bind_pose_recover(f, NULL, &err);
    CHECK(b != NULL);
    if (b) {
        CHECK_EQ_U32(b->source[bb], NIFF_BIND_SOURCE_AFFINE);
        CHECK_MAT(&b->world[bb], 1e-5, {{0, -1, 0, 1}, {2, 0, 0, 3}, {0, 0, 1, 0}});
        CHECK(b->spread.max < 1e-5);
        niff_bind_pose_free(b);
    }
    niff_free(f);
}

static void test_bind_errors(void)
{
    niff_error err;
    uint32_t id[4];
    CHECK(niff_bind_pose_recover(NULL, NULL, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_INVALID_ARGUMENT);
    niff_file *f = three_node_skin(0, id);
    /* a reference pose of another file */
    niff_file *other = three_node_skin(1, id);
    niff_pose *op = niff_pose_create(other, NULL, &err);
    niff_bind_opts bad;
    memset(&bad, 0, sizeof bad);
    bad.reference = op;
    CHECK(niff_bind_pose_recover(f, &bad, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_INVALID_ARGUMENT);
    niff_pose_free(op);
    niff_free(other);
    f->envelope_list.envelope[0].weighted_part[1].weight_vtx_group_index[1] = 999;
    CHECK(niff_bind_pose_recover(f, NULL, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_REF_VTX_GROUP);
    CHECK_STR(err.path, "EnvelopeList.envelope[0].weighted_part[1].weight_vtx_group_index[1]");
    niff_free(f);
    /* no envelope: every node keeps its pose */
    f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    uint32_t o = add_obj(f, "o", NIFF_NONE, 1, 2, 3, 0);
    niff_bind_pose *b = niff_bind_pose_recover(f, NULL, &err);
    CHECK(b != NULL);
    if (b) {
        CHECK_EQ_U32(b->source[o], NIFF_BIND_SOURCE_POSE);
        CHECK_EQ_U64(b->spread.pair_num, 0);
        CHECK_MAT(&b->world[o], 0, {{1, 0, 0, 1}, {0, 1, 0, 2}, {0, 0, 1, 3}});
        niff_bind_pose_free(b);
    }
    niff_bind_pose_free(NULL);
    niff_free(f);
}

/* A group of 140 nodes (more than the dense system takes: coordinate
 * descent with affine fits). Obj i is bound at B_i = T(2i, 0, 0) ·
 * diag(1, 1 + i/100, 1); part i joins Obj i and Obj i+1 with five points
 * around x = 2i + 1. Every Obj's own pose is the identity at the origin, so
 * Obj 0 (the anchor: all are roots, lowest id) keeps B_0 = I. */
static void test_bind_long_chain(void)
{
    enum { N = 140 };
    static const double off[5][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    uint32_t env = MUST(niff_add_envelope(f, 0, &err));
    for (int i = 0; i < N; i++) add_obj(f, "o", NIFF_NONE, 0, 0, 0, 0);
    for (uint32_t i = 0; i + 1 < N; i++) {
        niff_weighted_node node[2];
        for (uint32_t j = 0; j < 2; j++) {
            niff_vtx v[5];
            niff_vector nv[5];
            float w[5];
            double k = (double)(i + j);
            for (int q = 0; q < 5; q++) {
                double px = 2.0 * i + 1 + off[q][0], py = off[q][1] - 0.5, pz = off[q][2];
                v[q].x_coordinate = (float)(px - 2 * k);
                v[q].y_coordinate = (float)(py / (1 + k / 100));
                v[q].z_coordinate = (float)pz;
                nv[q].x_vector = 1, nv[q].y_vector = nv[q].z_vector = 0;
                w[q] = 50;
            }
            niff_weighted_node nd = {NIFF_TAG_OBJ_LIST,
                                     i + j,
                                     MUST(niff_add_weight_group(f, 0, w, 5, &err)),
                                     MUST(niff_add_vtx_group(f, 0, v, 5, &err)),
                                     MUST(niff_add_vtx_nv_group(f, nv, 5, &err)),
                                     NIFF_NONE,
                                     NIFF_NONE,
                                     NIFF_NONE};
            node[j] = nd;
        }
        MUST(niff_add_weighted_part(f, env, 0, NIFF_NONE, node, 2, &err));
    }
    niff_bind_pose *b = niff_bind_pose_recover(f, NULL, &err);
    CHECK(b != NULL);
    if (b) {
        CHECK_EQ_U32(b->source[0], NIFF_BIND_SOURCE_ANCHOR);
        CHECK_EQ_U32(b->source[N - 1], NIFF_BIND_SOURCE_AFFINE);
        CHECK_EQ_U32(b->anchor[N - 1], 0);
        CHECK_MAT(&b->world[N - 1], 1e-4,
                  {{1, 0, 0, 2.0 * (N - 1)}, {0, 1 + (N - 1) / 100.0, 0, 0}, {0, 0, 1, 0}});
        CHECK_MAT(&b->world[70], 1e-4, {{1, 0, 0, 140}, {0, 1.7, 0, 0}, {0, 0, 1, 0}});
        CHECK(b->spread.max < 1e-4);
        niff_bind_pose_free(b);
    }
    niff_free(f);
}

/* -------------------------------------------------------------- real files */

/* The real envelope files: their copies coincide at the recovered bind pose
 * to float precision (1e-6 of the model size), far from frame 0. A missing
 * file fails with NIFF_REQUIRE_REAL=1 and skips elsewhere. */
static void bind_real(const char *name, double frame0_max_at_least)
{
    char path[512];
    niff_error err;
    snprintf(path, sizeof path, "%s/real/%s", NIFF_SHARED_DIR, name);
    FILE *probe = fopen(path, "rb");
    if (!probe) SKIP_SHARED("../shared/real is absent");
    fclose(probe);
    niff_file *f = niff_read_file(path, NULL, &err);
    CHECK(f != NULL);
    if (!f) return;
    niff_bind_pose *b = niff_bind_pose_recover(f, NULL, &err);
    CHECK(b != NULL);
    if (b) {
        printf("%s: copies at the recovered bind pose max %.3g rms %.3g (%.2g / %.2g of the model "
               "size %.4g); at frame 0 max %.4g rms %.4g\n",
               name, b->spread.max, b->spread.rms, b->spread.max_relative, b->spread.rms_relative,
               b->spread.model_size, b->reference.max, b->reference.rms);
        CHECK(b->spread.pair_num > 100);
        CHECK(b->spread.max_relative < 1e-6);
        CHECK(b->reference.max > frame0_max_at_least);
        for (uint32_t i = 0; i < b->node_num; i++)
            if (b->source[i] != NIFF_BIND_SOURCE_POSE)
                CHECK(b->source[i] == NIFF_BIND_SOURCE_ANCHOR ||
                      b->source[i] == NIFF_BIND_SOURCE_AFFINE);
        niff_bind_pose_free(b);
    }
    niff_free(f);
}

static void test_bind_real_files(void)
{
    bind_real("env_animal.niff", 1.0);
    bind_real("kirikobu.niff", 0.0);
}

/* ------------------------------------------------------------------- CLI */

/* The number after the first `key` (e.g. "\"max\":") that follows `after`
 * in the JSON text j; NAN when either is missing. */
static double json_number(const char *j, const char *after, const char *key)
{
    const char *p = strstr(j, after);
    p = p ? strstr(p, key) : NULL;
    return p ? strtod(p + strlen(key), NULL) : NAN;
}

/* niff pose --bind: the arm with the elbow bent by --rotate is posed in its
 * bind pose (the elbow straight again at x = 2), with the spreads reported
 * in JSON ("copy_spread" of the matrices used, "bind" with its nodes) and a
 * line on stderr. Without --bind the bent elbow's spread is the one worked
 * out in test_spread_arm. */
static void test_cli_bind(void)
{
    niff_error err;
    char arm[512];
    NEED_CLI();
    niff_file *f = make_arm(&err);
    tmp_path(arm, sizeof arm, "arm.niff");
    CHECK_EQ_INT(f ? niff_write_file(f, arm, NULL, &err) : -1, 0);
    niff_free(f);
    run_result r = run_cli(ARGS("pose", arm, "--rotate", "elbow=0,0,90", "--bind", "--json"));
    CHECK_EQ_INT(r.status, 0);
    const char *j = r.out.data ? r.out.data : "";
    CHECK(strstr(j, "{\"kind\":\"obj\",\"index\":1,\"name\":\"elbow\",\"id\":1,\"parent\":0,"
                    "\"world\":[[1.0,0.0,0.0,2.0],[0.0,1.0,0.0,0.0],[0.0,0.0,1.0,0.0],"
                    "[0.0,0.0,0.0,1.0]]}") != NULL);
    CHECK(strstr(j, "\"copy_spread\":{\"pairs\":8,\"max\":") != NULL);
    CHECK(json_number(j, "\"copy_spread\":", "\"max\":") < 1e-6);
    CHECK(json_number(j, "\"bind\":{\"spread\":", "\"max\":") < 1e-6);
    CHECK_NEAR(json_number(j, "\"reference_spread\":", "\"max\":"), 1, 1e-6);
    CHECK_NEAR(json_number(j, "\"reference_spread\":", "\"rms\":"), sqrt(0.75), 1e-6);
    CHECK_NEAR(json_number(j, "\"reference_spread\":", "\"model_size\":"), sqrt(13.5), 1e-6);
    CHECK(strstr(j, "\"nodes\":[{\"id\":0,\"source\":\"anchor\",\"anchor\":0,\"rms\":") != NULL);
    CHECK(strstr(j, "{\"id\":1,\"source\":\"affine\",\"anchor\":0,\"rms\":") != NULL);
    CHECK(strstr(j, "{\"id\":2,\"source\":\"pose\",\"anchor\":null,\"rms\":0.0}]}") != NULL);
    /* the straight arm's blended ring: x = 1.5 */
    CHECK(strstr(j, "\"weighted_parts\":[{\"index\":0,\"name\":\"elbow_blend\",\"nodes\":[0,1],"
                    "\"positions\":[[1.5,0.5,0.0],") != NULL);
    CHECK(r.err.data && strstr(r.err.data, ": bind pose: WeightedPart copies ") != NULL);
    CHECK(r.err.data && strstr(r.err.data, " of the model size 4.243)\n") != NULL);
    run_free(&r);
    r = run_cli(ARGS("pose", arm, "--rotate", "elbow=0,0,90", "--json"));
    CHECK_EQ_INT(r.status, 0);
    CHECK_NEAR(json_number(r.out.data ? r.out.data : "", "\"copy_spread\":", "\"max\":"), 1, 1e-6);
    CHECK(r.out.data && strstr(r.out.data, "\"bind\"") == NULL);
    run_free(&r);
    r = run_cli(ARGS("pose", arm, "--bind=1", "--json"));
    CHECK_EQ_INT(r.status, 2);
    run_free(&r);
}

int main(void)
{
    if (make_tmpdir("niff_test_bind") != 0) return 2;
    RUN(test_fit_affine);
    RUN(test_fit_rigid);
    RUN(test_solve_spd);
    RUN(test_eigen_sym4);
    RUN(test_spread_arm);
    RUN(test_bind_arm);
    RUN(test_bind_scaled_chain);
    RUN(test_bind_planar_copies);
    RUN(test_bind_planar_scaled);
    RUN(test_bind_errors);
    RUN(test_bind_long_chain);
    RUN(test_bind_real_files);
    RUN(test_cli_bind);
    remove_tmpdir();
    return test_summary();
}
