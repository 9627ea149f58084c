/* Tests for the pose (src/eval/nodes.c, hierarchy.c, anim.c, xform.c,
 * pose.c; include/niff/eval.h): node numbering, the hierarchy (child, LOD
 * and IK links, obj_parent_link fallback, cycles), each node's steps with
 * every rotation order, every key interpolation (NIFF 1.0 KEY and FULL
 * Anims, NIFF 2.0 channels), unique and classical scale, overrides; and
 * the `niff pose` CLI: the arm example posed at three elbow angles gives
 * exact OBJ vertex lines, JSON shape, exit codes. IK is in test_ik.c,
 * constraints and billboards in test_constraints.c. */
#define _POSIX_C_SOURCE 200809L /* mkdtemp, system */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "niff/build.h"
#include "niff/eval.h"
#include "niff/niff.h"
#include "test.h"
#include "test_util.h"

#define NIFF_EXAMPLES_NO_MAIN
#include "../examples/make_examples.c"

#define PI_D   3.14159265358979323846
#define RAD(d) ((float)((d) * (PI_D / 180.0)))
#define EPS    1e-5

/* ---------------------------------------------------------------- helpers */

static niff_file *new_file(void)
{
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    if (!f) exit(2);
    return f;
}

static uint32_t must(uint32_t v, const niff_error *err, int line)
{
    if (v == NIFF_NONE) {
        fprintf(stderr, "test_pose.c:%d: builder failed: %s: %s\n", line, err->path, err->message);
        exit(2);
    }
    return v;
}
#define MUST(call) must((call), &err, __LINE__)

static uint32_t add_obj_xf(niff_file *f, const char *name, uint32_t parent, const float t[3],
                           const double r_deg[3], const float s[3], uint32_t order)
{
    niff_error err;
    niff_transform xf = {{t[0], t[1], t[2]},
                         {RAD(r_deg[0]), RAD(r_deg[1]), RAD(r_deg[2])},
                         {s[0], s[1], s[2]},
                         order};
    return MUST(niff_add_obj(f, MUST(niff_add_name(f, name, &err)), parent, &xf, &err));
}

static uint32_t add_obj(niff_file *f, const char *name, uint32_t parent, float tx, float ty,
                        float tz, double rz)
{
    const float t[3] = {tx, ty, tz}, s[3] = {1, 1, 1};
    const double r[3] = {0, 0, rz};
    return add_obj_xf(f, name, parent, t, r, s, NIFF_ANIM_ROT_ORDER_XYZ);
}

static niff_pose *pose_of(const niff_file *f, uint32_t flags)
{
    niff_error err;
    niff_pose_opts o = {.flags = flags};
    niff_pose *p = niff_pose_create(f, &o, &err);
    if (!p) {
        fprintf(stderr, "niff_pose_create: %s\n", err.message);
        exit(2);
    }
    return p;
}

static void check_mat(const char *what, int line, const niff_mat34 *m, const double e[3][4])
{
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 4; c++)
            if (!(fabs(m->m[r][c] - e[r][c]) <= EPS)) {
                TEST_FAIL_("line %d: %s m[%d][%d]: got %.7f, want %.7f", line, what, r, c,
                           m->m[r][c], e[r][c]);
                return;
            }
}
#define CHECK_MAT(m, ...)                    \
    do {                                     \
        const double e_[3][4] = __VA_ARGS__; \
        check_mat(#m, __LINE__, (m), e_);    \
    } while (0)

#define CHECK_T(mat, x, y, z)                 \
    do {                                      \
        CHECK_NEAR((mat)->m[0][3], (x), EPS); \
        CHECK_NEAR((mat)->m[1][3], (y), EPS); \
        CHECK_NEAR((mat)->m[2][3], (z), EPS); \
    } while (0)

/* The AnimGroup of Obj `obj` (the builder gives each Obj one). */
static niff_anim_group *group_of(niff_file *f, uint32_t obj)
{
    return &f->anim_list.anim_group[f->obj_list.obj[obj].obj_anim_link];
}

/* ------------------------------------------------------------------ nodes */

static void test_node_ids_and_names(void)
{
    niff_error err;
    niff_file *f = new_file();
    uint32_t a = add_obj(f, "a", NIFF_NONE, 0, 0, 0, 0);
    add_obj(f, "b", a, 0, 0, 0, 0);
    uint32_t cr = MUST(niff_add_chain_root(f, MUST(niff_add_name(f, "root", &err)), a, &err));
    uint32_t j0 = MUST(niff_add_joint(f, MUST(niff_add_name(f, "j0", &err)), NIFF2_1ST_JOINT, 1,
                                      NIFF_TAG_CHAIN_ROOT_LIST, cr, &err));
    uint32_t j1 =
        MUST(niff_add_joint(f, MUST(niff_add_name(f, "j1", &err)),
                            NIFF2_2ND_JOINT | NIFF2_JOINT_DOWN, 1, NIFF_TAG_JOINT_LIST, j0, &err));
    MUST(niff_add_effector(f, MUST(niff_add_name(f, "eff", &err)), j1, &err));
    CHECK_EQ_U32(niff_node_num(f), 6);
    CHECK_EQ_U32(niff_node_id(f, NIFF_TAG_OBJ_LIST, 1), 1);
    CHECK_EQ_U32(niff_node_id(f, NIFF_TAG_CHAIN_ROOT_LIST, 0), 2);
    CHECK_EQ_U32(niff_node_id(f, NIFF_TAG_JOINT_LIST, 1), 4);
    CHECK_EQ_U32(niff_node_id(f, NIFF_TAG_EFFECTOR_LIST, 0), 5);
    CHECK_EQ_U32(niff_node_id(f, NIFF_TAG_EFFECTOR_LIST, 1), NIFF_NONE);
    CHECK_EQ_U32(niff_node_id(f, NIFF_TAG_VTX_LIST, 0), NIFF_NONE);
    uint32_t index = 99;
    CHECK_EQ_U32(niff_node_kind(f, 4, &index), NIFF_TAG_JOINT_LIST);
    CHECK_EQ_U32(index, 1);
    CHECK_EQ_U32(niff_node_kind(f, 6, NULL), NIFF_NONE);
    CHECK_STR(niff_node_name(f, 3), "j0");
    CHECK_STR(niff_node_name(f, 77), "");
    CHECK_STR(niff_node_kind_name(f, 2), "chain_root");
    CHECK_EQ_U32(niff_node_find(f, "b"), 1);
    CHECK_EQ_U32(niff_node_find(f, "eff"), 5);
    CHECK_EQ_U32(niff_node_find(f, "obj:0"), 0);
    CHECK_EQ_U32(niff_node_find(f, "chain_root:0"), 2);
    CHECK_EQ_U32(niff_node_find(f, "joint:1"), 4);
    CHECK_EQ_U32(niff_node_find(f, "effector:0"), 5);
    CHECK_EQ_U32(niff_node_find(f, "joint:2"), NIFF_NONE);
    CHECK_EQ_U32(niff_node_find(f, "joint:"), NIFF_NONE);
    CHECK_EQ_U32(niff_node_find(f, "obj:1x"), NIFF_NONE);
    CHECK_EQ_U32(niff_node_find(f, "nobody"), NIFF_NONE);
    niff_free(f);
}

/* -------------------------------------------------------------- hierarchy */

/* Parents from obj_child_link even when obj_parent_link is 0xffffffff
 * (R13), LOD links, IK links and obj_index, obj_parent_link as a fallback;
 * world = parent · local. */
static void test_hierarchy(void)
{
    niff_error err;
    niff_file *f = new_file();
    uint32_t root = add_obj(f, "root", NIFF_NONE, 1, 0, 0, 90);
    uint32_t child = add_obj(f, "child", root, 2, 0, 0, 0);
    uint32_t lod = add_obj(f, "lod", NIFF_NONE, 0, 1, 0, 0);
    uint32_t loose = add_obj(f, "loose", NIFF_NONE, 0, 0, 1, 0);
    uint32_t hung = add_obj(f, "hung", NIFF_NONE, 0, 0, 5, 0);
    uint32_t cr = MUST(niff_add_chain_root(f, 0, child, &err));
    MUST(niff_add_ik_obj(f, NIFF_TAG_CHAIN_ROOT_LIST, cr, hung, &err));
    /* real files: the child's parent link is "none" */
    f->obj_list.obj[child].obj_parent_link = NIFF_NONE;
    /* a LOD object of root, linked only through obj_lod_link */
    static uint32_t lod_link[1];
    static float lod_dist[1] = {10};
    lod_link[0] = lod;
    f->obj_list.obj[root].obj_lod_num = 1;
    f->obj_list.obj[root].obj_lod_link = lod_link;
    f->obj_list.obj[root].obj_lod_dist = lod_dist;
    /* only obj_parent_link places this one */
    f->obj_list.obj[loose].obj_parent_link = child;

    niff_pose *p = pose_of(f, 0);
    uint32_t crn = niff_node_id(f, NIFF_TAG_CHAIN_ROOT_LIST, cr);
    CHECK_EQ_U32(p->parent[root], NIFF_NONE);
    CHECK_EQ_U32(p->parent[child], root);
    CHECK_EQ_U32(p->parent[lod], root);
    CHECK_EQ_U32(p->parent[loose], child);
    CHECK_EQ_U32(p->parent[crn], child);
    CHECK_EQ_U32(p->parent[hung], crn);
    CHECK_EQ_U32(p->warnings.diag_num, 0);
    /* root: T(1,0,0)·Rz(90); child at root·(2,0,0) = (1,2,0) */
    CHECK_MAT(&p->world[root], {{0, -1, 0, 1}, {1, 0, 0, 0}, {0, 0, 1, 0}});
    CHECK_T(&p->world[child], 1, 2, 0);
    CHECK_T(&p->world[lod], 0, 0, 0); /* (0,1,0) turned by 90° about Z: (-1,0,0) + (1,0,0) */
    CHECK_T(&p->world[loose], 1, 2, 1);
    CHECK_T(&p->world[hung], 1, 2, 5);
    niff_pose_free(p);
    niff_free(f);
}

static void test_hierarchy_cycle(void)
{
    niff_file *f = new_file();
    uint32_t a = add_obj(f, "a", NIFF_NONE, 1, 0, 0, 0);
    uint32_t b = add_obj(f, "b", a, 0, 1, 0, 0);
    static uint32_t back[1];
    back[0] = a;
    f->obj_list.obj[b].obj_child_num = 1;
    f->obj_list.obj[b].obj_child_link = back; /* b -> a -> b */
    niff_pose *p = pose_of(f, 0);
    CHECK(p->warnings.diag_num >= 1);
    CHECK_EQ_INT(p->warnings.diag[0].severity, NIFF_SEVERITY_WARNING);
    /* one of the two links is dropped; both nodes still get finite matrices */
    CHECK(p->parent[a] == NIFF_NONE || p->parent[b] == NIFF_NONE);
    CHECK(isfinite(p->world[a].m[0][3]) && isfinite(p->world[b].m[1][3]));
    niff_pose_free(p);
    niff_free(f);
}

/* ------------------------------------------------------- local transform */

/* M = T·R·S with R in the rotation order (XYZ: X first, R = Rz·Ry·Rx). */
static void test_trs_and_rotation_orders(void)
{
    niff_file *f = new_file();
    const float t[3] = {1, 2, 3}, s[3] = {2, 3, 4}, one[3] = {1, 1, 1}, zero[3] = {0, 0, 0};
    const double r[3] = {90, 90, 0};
    uint32_t xyz = add_obj_xf(f, "xyz", NIFF_NONE, t, r, s, NIFF_ANIM_ROT_ORDER_XYZ);
    uint32_t zyx = add_obj_xf(f, "zyx", NIFF_NONE, zero, r, one, NIFF_ANIM_ROT_ORDER_ZYX);
    const double r3[3] = {90, 90, 90};
    uint32_t yzx = add_obj_xf(f, "yzx", NIFF_NONE, zero, r3, one, NIFF_ANIM_ROT_ORDER_YZX);
    niff_pose *p = pose_of(f, 0);
    /* Ry(90)·Rx(90) = [[0,1,0],[0,0,-1],[-1,0,0]], columns scaled by S */
    CHECK_MAT(&p->world[xyz], {{0, 3, 0, 1}, {0, 0, -4, 2}, {-2, 0, 0, 3}});
    /* ZYX: Z first, then Y, then X: R = Rx(90)·Ry(90) */
    CHECK_MAT(&p->world[zyx], {{0, 0, 1, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}});
    /* YZX: Y first, then Z, then X: R = Rx·Rz·Ry, all 90° */
    CHECK_MAT(&p->world[yzx], {{0, -1, 0, 0}, {1, 0, 0, 0}, {0, 0, 1, 0}});
    niff_pose_free(p);
    niff_free(f);
}

/* ------------------------------------------------------ NIFF 1.0 Anims */

static niff_anim key_anim(uint32_t key, uint32_t next, uint32_t interp, float tx, float rz)
{
    niff_anim a;
    memset(&a, 0, sizeof a);
    a.anim_tag = NIFF_TAG_ANIM_KEY;
    a.key = key;
    a.next_key = next;
    a.interpolation_type = interp;
    a.translate_x = tx;
    a.rotate_axis_z = rz;
    a.scale_x = a.scale_y = a.scale_z = 1;
    return a;
}

/* KEY anims: STATIC 0 holds, LINEAR 1, SLOWIN 2 (starts slowly: u²(2-u)),
 * SLOWOUT 4 (ends slowly: u(1+u-u²)), SLOW 6 (both: u²(3-2u)); before the
 * first key and after the last the value holds. */
static void test_key_interpolation(void)
{
    static niff_anim anims[6];
    niff_file *f = new_file();
    uint32_t o = add_obj(f, "o", NIFF_NONE, 0, 0, 0, 0);
    niff_anim_group *g = group_of(f, o);
    anims[0] = key_anim(2, 6, 1, 0, 0);    /* linear 0 -> 4 over frames 2..6 */
    anims[1] = key_anim(6, 10, 0, 4, 0);   /* static: 4 until 10 */
    anims[2] = key_anim(10, 14, 2, 8, 0);  /* slow in 8 -> 12 */
    anims[3] = key_anim(14, 18, 4, 12, 0); /* slow out 12 -> 16 */
    anims[4] = key_anim(18, 22, 6, 16, 0); /* slow 16 -> 20 */
    anims[5] = key_anim(22, NIFF_NONE, 1, 20, 0);
    g->anim = anims;
    g->anim_num = 6;
    g->anim_type = 3; /* ANIM_TYPE_KEY */
    niff_pose *p = pose_of(f, 0);
    static const struct {
        float frame;
        double x;
    } want[] = {{0, 0},       {2, 0},   {3, 1},       {5, 3},    {6, 4},        {8, 4},
                {9.99f, 4},   {10, 8},  {11, 8.4375}, {12, 9.5}, {15, 13.1875}, {16, 14.5},
                {19, 16.625}, {20, 18}, {21, 19.375}, {22, 20},  {100, 20}};
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        niff_pose_set_time(p, want[i].frame);
        niff_pose_update(p);
        if (!(fabs(p->world[o].m[0][3] - want[i].x) <= 1e-4))
            TEST_FAIL_("frame %g: x %.6f, want %.6f", want[i].frame, p->world[o].m[0][3],
                       want[i].x);
    }
    niff_pose_free(p);
    niff_free(f);
}

/* FULL anims: one Anim per frame, linear between frames, clamped. */
static void test_full_anims(void)
{
    static niff_anim anims[3];
    niff_file *f = new_file();
    uint32_t o = add_obj(f, "o", NIFF_NONE, 0, 0, 0, 0);
    niff_anim_group *g = group_of(f, o);
    for (int k = 0; k < 3; k++) {
        anims[k] = key_anim(0, 0, 0, (float)(k * k), RAD(30 * k));
        anims[k].anim_tag = NIFF_TAG_ANIM_FULL;
    }
    g->anim = anims;
    g->anim_num = 3;
    g->anim_type = 2; /* ANIM_TYPE_FULL */
    niff_pose *p = pose_of(f, 0);
    niff_pose_set_time(p, 1.5f);
    niff_pose_update(p);
    CHECK_T(&p->world[o], 2.5, 0, 0);
    CHECK_NEAR(p->world[o].m[0][0], cos(PI_D * 45 / 180), EPS);
    CHECK_NEAR(p->world[o].m[1][0], sin(PI_D * 45 / 180), EPS);
    niff_pose_set_time(p, 7);
    niff_pose_update(p);
    CHECK_T(&p->world[o], 4, 0, 0);
    niff_pose_free(p);
    niff_free(f);
}

/* ------------------------------------------------------- NIFF 2.0 channels */

/* RotateZ with CONST, LINEAR, HERMITE and FULL segments; Translation with
 * HERMITE (differentials are slopes per frame). */
static void test_channels(void)
{
    static niff_rotate_key rz[5];
    static niff_translation_key tr[2];
    niff_file *f = new_file();
    uint32_t o = add_obj(f, "o", NIFF_NONE, 0, 0, 0, 0);
    niff_anim_group *g = group_of(f, o);
    niff_rotate_key k0 = {0, 0, RAD(10), 0};  /* CONST 0..4: 10° */
    niff_rotate_key k1 = {2, 4, RAD(20), 0};  /* LINEAR 4..8: 20° -> 60° */
    niff_rotate_key k2 = {3, 8, RAD(60), 0};  /* HERMITE 8..10, slopes 0: smoothstep */
    niff_rotate_key k3 = {1, 10, RAD(80), 0}; /* FULL 10..11: linear */
    niff_rotate_key k4 = {1, 11, RAD(90), 0};
    rz[0] = k0, rz[1] = k1, rz[2] = k2, rz[3] = k3, rz[4] = k4;
    /* translation x: Hermite from 0 (slope 1/frame) to 0 (slope 1) over 0..2:
     * p(u) = h10·2·1 + h11·2·1 = 2(u³-2u²+u) + 2(u³-u²) */
    niff_translation_key t0 = {3, 0, 0, 0, 0, 1, 0, 0};
    niff_translation_key t1 = {3, 2, 0, 5, 0, 1, 0, 0};
    tr[0] = t0, tr[1] = t1;
    g->anim_num = 0;
    g->anim_type = 0;
    g->use_animation_channel = NIFF2_ANIM_CHANNEL_ROTATE_Z | NIFF2_ANIM_CHANNEL_TRANSLATION;
    g->rotate_z = rz;
    g->rotate_z_num = 5;
    g->translation = tr;
    g->translation_num = 2;
    niff_pose *p = pose_of(f, 0);
    static const struct {
        float frame;
        double deg, x, y;
    } want[] = {{0, 10, 0, 0},  {3.9f, 10, 0, 5},  {4, 20, 0, 5},  {6, 40, 0, 5},
                {9, 70, 0, 5},  {10.5f, 85, 0, 5}, {20, 90, 0, 5}, {0.5f, 10, 0.1875, 0.78125},
                {1, 10, 0, 2.5}};
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        niff_pose_set_time(p, want[i].frame);
        niff_pose_update(p);
        double deg = atan2(p->world[o].m[1][0], p->world[o].m[0][0]) * 180 / PI_D;
        if (!(fabs(deg - want[i].deg) <= 1e-3) || !(fabs(p->world[o].m[0][3] - want[i].x) <= EPS))
            TEST_FAIL_("frame %g: %.5f° x %.6f, want %.5f° x %.6f", want[i].frame, deg,
                       p->world[o].m[0][3], want[i].deg, want[i].x);
        (void)want[i].y;
    }
    niff_pose_free(p);
    niff_free(f);
}

/* x of Obj o at each frame, against want (1e-4). */
static void check_x_at(niff_pose *p, uint32_t o, const float *frame, const double *want, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        niff_pose_set_time(p, frame[i]);
        niff_pose_update(p);
        if (!(fabs(p->world[o].m[0][3] - want[i]) <= 1e-4))
            TEST_FAIL_("frame %g: x %.6f, want %.6f", frame[i], p->world[o].m[0][3], want[i]);
    }
}

/* Finding the segment (binary search over keys in order): a long LINEAR
 * channel at its start, middle and end, equal keys (the last of them holds
 * from its frame on), and keys that go back in time, which take what the
 * runtime's scan from the first key takes: the segment before the first
 * key after key 0 that is later than the frame (frame 25 among keys 0 10
 * 20 5 30: the segment 5 -> 30). NIFF 1.0 KEY Anims alike. A channel that
 * loses keys after the pose was made is sampled over the keys it has. */
static void test_key_search(void)
{
    static niff_translation_key tr[1001], back[5];
    static niff_anim anims[4];
    niff_file *f = new_file();
    uint32_t a = add_obj(f, "a", NIFF_NONE, 0, 0, 0, 0);
    uint32_t b = add_obj(f, "b", NIFF_NONE, 0, 0, 0, 0);
    uint32_t c = add_obj(f, "c", NIFF_NONE, 0, 0, 0, 0);
    niff_anim_group *g = group_of(f, a);
    for (uint32_t k = 0; k < 1000; k++) {
        niff_translation_key t = {2, 3 * k, (float)k, 0, 0, 0, 0, 0};
        tr[k] = t;
    }
    /* keys 500 and 501 at the same frame 1500, x 500 and 700 */
    for (uint32_t k = 1000; k > 501; k--) tr[k] = tr[k - 1];
    tr[501].key = 1500, tr[501].translate_x = 700;
    g->use_animation_channel = NIFF2_ANIM_CHANNEL_TRANSLATION;
    g->translation = tr, g->translation_num = 1001;
    static const float back_frame[] = {0, 7, 15, 20, 22, 25, 40};
    static const double back_x[] = {0, 7, 15, 38, 36.4, 34, 30};
    static const uint32_t back_key[] = {0, 10, 20, 5, 30};
    static const float back_val[] = {0, 10, 20, 50, 30};
    for (int k = 0; k < 5; k++) {
        niff_translation_key t = {2, back_key[k], back_val[k], 0, 0, 0, 0, 0};
        back[k] = t;
    }
    g = group_of(f, b);
    g->use_animation_channel = NIFF2_ANIM_CHANNEL_TRANSLATION;
    g->translation = back, g->translation_num = 5;
    anims[0] = key_anim(0, 10, 1, 0, 0);
    anims[1] = key_anim(10, 4, 1, 10, 0);
    anims[2] = key_anim(4, 20, 1, 40, 0);
    anims[3] = key_anim(20, NIFF_NONE, 1, 20, 0);
    g = group_of(f, c);
    g->anim = anims, g->anim_num = 4, g->anim_type = 3; /* KEY */
    niff_pose *p = pose_of(f, 0);
    static const float long_frame[] = {-1,   0,       1.5f,    4,    1497, 1498.5f,
                                       1500, 1501.5f, 2995.5f, 2997, 3000};
    static const double long_x[] = {0, 0, 0.5, 4.0 / 3, 499, 499.5, 700, 600.5, 998.5, 999, 999};
    check_x_at(p, a, long_frame, long_x, sizeof long_frame / sizeof long_frame[0]);
    check_x_at(p, b, back_frame, back_x, sizeof back_frame / sizeof back_frame[0]);
    static const float key_frame[] = {8, 12, 30};
    static const double key_x[] = {8, 30, 20};
    check_x_at(p, c, key_frame, key_x, sizeof key_frame / sizeof key_frame[0]);
    group_of(f, a)->translation_num = 3; /* after the pose read the key order */
    static const float short_frame[] = {4.5f, 100};
    static const double short_x[] = {1.5, 2};
    check_x_at(p, a, short_frame, short_x, 2);
    niff_pose_free(p);
    niff_free(f);
}

/* y translation of the Hermite case above, and the y key: a separate check
 * of the per-component Hermite (y: 0 -> 5, slopes 0: 5·smoothstep). */
static void test_channel_hermite_components(void)
{
    static niff_translation_key tr[2];
    niff_file *f = new_file();
    uint32_t o = add_obj(f, "o", NIFF_NONE, 0, 0, 0, 0);
    niff_anim_group *g = group_of(f, o);
    niff_translation_key t0 = {3, 0, 0, 0, 0, 1, 0, 0};
    niff_translation_key t1 = {3, 2, 0, 5, 0, 1, 0, 0};
    tr[0] = t0, tr[1] = t1;
    g->anim_num = 0;
    g->use_animation_channel = NIFF2_ANIM_CHANNEL_TRANSLATION;
    g->translation = tr;
    g->translation_num = 2;
    niff_pose *p = pose_of(f, 0);
    niff_pose_set_time(p, 0.5f); /* u = 0.25 */
    niff_pose_update(p);
    CHECK_NEAR(p->world[o].m[0][3], 2 * (0.015625 - 0.125 + 0.25) + 2 * (0.015625 - 0.0625), EPS);
    CHECK_NEAR(p->world[o].m[1][3], 5 * (3 * 0.0625 - 2 * 0.015625), EPS);
    niff_pose_free(p);
    niff_free(f);
}

/* UniqueScale (as the NIFF 1.0 Anim scale) scales the node and is handed
 * down per local axis, translations of children included; ClassicalScale
 * scales the node's axes. RotateAxis and OrientationXY give rotation
 * matrices. */
static void test_scales_and_rotation_channels(void)
{
    static niff_scale_key us[1], cs[1];
    static niff_rotate_axis_key ra[1];
    static niff_orientation_xy_key oxy[1];
    niff_file *f = new_file();
    uint32_t a = add_obj(f, "a", NIFF_NONE, 0, 0, 0, 0);
    uint32_t b = add_obj(f, "b", a, 1, 0, 0, 0);
    uint32_t c = add_obj(f, "c", NIFF_NONE, 0, 0, 0, 0);
    uint32_t d = add_obj(f, "d", NIFF_NONE, 0, 0, 0, 0);
    niff_scale_key u = {0, 0, 2, 2, 2, 0, 0, 0}, k = {0, 0, 3, 1, 1, 0, 0, 0};
    us[0] = u, cs[0] = k;
    niff_anim_group *g = group_of(f, a);
    g->use_animation_channel = NIFF2_ANIM_CHANNEL_UNIQUE_SCALE | NIFF2_ANIM_CHANNEL_CLASSICAL_SCALE;
    g->unique_scale = us, g->unique_scale_num = 1;
    g->classical_scale = cs, g->classical_scale_num = 1;
    niff_rotate_axis_key r = {0, 0, 0, 0, 2, RAD(90), 0, 0, 0, 0};
    ra[0] = r;
    g = group_of(f, c);
    g->use_animation_channel = NIFF2_ANIM_CHANNEL_ROTATE_AXIS;
    g->rotate_axis = ra, g->rotate_axis_num = 1;
    niff_orientation_xy_key ox = {0, 0, 0, 1, 0, -2, 0.5f, 0, 0, 0, 0, 0, 0, 0};
    oxy[0] = ox;
    g = group_of(f, d);
    g->use_animation_channel = NIFF2_ANIM_CHANNEL_ORIENTATION_XY;
    g->orientation_xy = oxy, g->orientation_xy_num = 1;
    niff_pose *p = pose_of(f, 0);
    /* a's geometry: classical (3,1,1) times unique 2 */
    CHECK_MAT(&p->world[a], {{6, 0, 0, 0}, {0, 2, 0, 0}, {0, 0, 2, 0}});
    /* b at a's axes · (σ ⊙ t) = diag(3,1,1)·(2,0,0) = (6,0,0), with a's axes
     * and unique scale: diag(6,2,2) */
    CHECK_MAT(&p->world[b], {{6, 0, 0, 6}, {0, 2, 0, 0}, {0, 0, 2, 0}});
    /* 90° about +Z (axis given unnormalised) */
    CHECK_MAT(&p->world[c], {{0, -1, 0, 0}, {1, 0, 0, 0}, {0, 0, 1, 0}});
    /* X axis (0,1,0), Y made perpendicular: (-1,0,0), Z = X × Y = (0,0,1) */
    CHECK_MAT(&p->world[d], {{0, -1, 0, 0}, {1, 0, 0, 0}, {0, 0, 1, 0}});
    niff_pose_free(p);
    niff_free(f);
}

/* Overrides replace the file's value and survive set_time until cleared. */
static void test_overrides(void)
{
    static niff_anim anims[2];
    niff_file *f = new_file();
    uint32_t o = add_obj(f, "o", NIFF_NONE, 0, 0, 0, 0);
    niff_anim_group *g = group_of(f, o);
    anims[0] = key_anim(0, 10, 1, 0, 0);
    anims[1] = key_anim(10, NIFF_NONE, 1, 10, RAD(90));
    g->anim = anims;
    g->anim_num = 2;
    g->anim_type = 3;
    niff_pose *p = pose_of(f, 0);
    const float r[3] = {0, 0, RAD(180)}, s[3] = {2, 2, 2};
    CHECK_EQ_INT(niff_pose_set_rotate(p, o, r), 1);
    CHECK_EQ_INT(niff_pose_set_scale(p, o, s), 1);
    niff_pose_set_time(p, 5);
    niff_pose_update(p);
    CHECK_MAT(&p->world[o], {{-2, 0, 0, 5}, {0, -2, 0, 0}, {0, 0, 2, 0}});
    const float t[3] = {7, 8, 9};
    CHECK_EQ_INT(niff_pose_set_translate(p, o, t), 1);
    niff_pose_set_time(p, 10);
    niff_pose_update(p);
    CHECK_T(&p->world[o], 7, 8, 9);
    niff_pose_clear_overrides(p);
    niff_pose_set_time(p, 10);
    niff_pose_update(p);
    CHECK_MAT(&p->world[o], {{0, -1, 0, 10}, {1, 0, 0, 0}, {0, 0, 1, 0}});
    /* out of range: said, and nothing changes */
    CHECK_EQ_INT(niff_pose_set_rotate(p, 99, r), 0);
    CHECK_EQ_INT(niff_pose_set_translate(p, 99, t), 0);
    CHECK_EQ_INT(niff_pose_set_scale(p, 99, s), 0);
    niff_pose_update(p);
    CHECK_MAT(&p->world[o], {{0, -1, 0, 10}, {1, 0, 0, 0}, {0, 0, 1, 0}});
    niff_pose_free(p);
    niff_free(f);
}

/* --------------------------------------------------------------------- CLI */

/* The exit status of `niff ARGS...`; the output is not looked at. */
static int cli_status(const char *const *args)
{
    run_result r = run_cli(args);
    int status = r.status;
    run_free(&r);
    return status;
}

static int write_arm(char *path, size_t size)
{
    niff_error err;
    niff_file *f = make_arm(&err);
    tmp_path(path, size, "arm.niff");
    int rc = f ? niff_write_file(f, path, NULL, &err) : -1;
    niff_free(f);
    return rc;
}

/* The arm of examples/ with the elbow turned 0°, 90° and 180° about Z: the
 * OBJ's vertex lines, in part order (upper_arm, forearm, elbow_blend,
 * elbow_morph), are the analytic positions of make_examples.c's arm_pose(),
 * rings 0, 1, 5, 6, 2, 4, 3. */
static const char *const arm_v0 = "v 0.000000 0.500000 0.000000\nv 0.000000 0.000000 0.500000\n"
                                  "v 0.000000 -0.500000 0.000000\nv 0.000000 0.000000 -0.500000\n"
                                  "v 1.000000 0.500000 0.000000\nv 1.000000 0.000000 0.500000\n"
                                  "v 1.000000 -0.500000 0.000000\nv 1.000000 0.000000 -0.500000\n"
                                  "v 3.000000 0.500000 0.000000\nv 3.000000 0.000000 0.500000\n"
                                  "v 3.000000 -0.500000 0.000000\nv 3.000000 0.000000 -0.500000\n"
                                  "v 4.000000 0.500000 0.000000\nv 4.000000 0.000000 0.500000\n"
                                  "v 4.000000 -0.500000 0.000000\nv 4.000000 0.000000 -0.500000\n"
                                  "v 1.500000 0.500000 0.000000\nv 1.500000 0.000000 0.500000\n"
                                  "v 1.500000 -0.500000 0.000000\nv 1.500000 0.000000 -0.500000\n"
                                  "v 2.500000 0.500000 0.000000\nv 2.500000 0.000000 0.500000\n"
                                  "v 2.500000 -0.500000 0.000000\nv 2.500000 0.000000 -0.500000\n"
                                  "v 2.000000 0.500000 0.000000\nv 2.000000 0.000000 0.500000\n"
                                  "v 2.000000 -0.500000 0.000000\nv 2.000000 0.000000 -0.500000\n";
static const char *const arm_v90 = "v 0.000000 0.500000 0.000000\nv 0.000000 0.000000 0.500000\n"
                                   "v 0.000000 -0.500000 0.000000\nv 0.000000 0.000000 -0.500000\n"
                                   "v 1.000000 0.500000 0.000000\nv 1.000000 0.000000 0.500000\n"
                                   "v 1.000000 -0.500000 0.000000\nv 1.000000 0.000000 -0.500000\n"
                                   "v 1.500000 1.000000 0.000000\nv 2.000000 1.000000 0.500000\n"
                                   "v 2.500000 1.000000 0.000000\nv 2.000000 1.000000 -0.500000\n"
                                   "v 1.500000 2.000000 0.000000\nv 2.000000 2.000000 0.500000\n"
                                   "v 2.500000 2.000000 0.000000\nv 2.000000 2.000000 -0.500000\n"
                                   "v 1.500000 0.250000 0.000000\nv 1.625000 -0.125000 0.500000\n"
                                   "v 1.750000 -0.500000 0.000000\nv 1.625000 -0.125000 -0.500000\n"
                                   "v 1.750000 0.500000 0.000000\nv 2.125000 0.375000 0.500000\n"
                                   "v 2.500000 0.250000 0.000000\nv 2.125000 0.375000 -0.500000\n"
                                   "v 1.646447 0.353553 0.000000\nv 2.000000 0.000000 0.500000\n"
                                   "v 2.353553 -0.353553 0.000000\nv 2.000000 0.000000 -0.500000\n";
static const char *const arm_v180 = "v 0.000000 0.500000 0.000000\nv 0.000000 0.000000 0.500000\n"
                                    "v 0.000000 -0.500000 0.000000\nv 0.000000 0.000000 -0.500000\n"
                                    "v 1.000000 0.500000 0.000000\nv 1.000000 0.000000 0.500000\n"
                                    "v 1.000000 -0.500000 0.000000\nv 1.000000 0.000000 -0.500000\n"
                                    "v 1.000000 -0.500000 0.000000\nv 1.000000 0.000000 0.500000\n"
                                    "v 1.000000 0.500000 0.000000\nv 1.000000 0.000000 -0.500000\n"
                                    "v 0.000000 -0.500000 0.000000\nv 0.000000 0.000000 0.500000\n"
                                    "v 0.000000 0.500000 0.000000\nv 0.000000 0.000000 -0.500000\n"
                                    "v 1.750000 0.250000 0.000000\nv 1.750000 0.000000 0.500000\n"
                                    "v 1.750000 -0.250000 0.000000\nv 1.750000 0.000000 -0.500000\n"
                                    "v 1.750000 -0.250000 0.000000\nv 1.750000 0.000000 0.500000\n"
                                    "v 1.750000 0.250000 0.000000\nv 1.750000 0.000000 -0.500000\n"
                                    "v 1.500000 0.000000 0.000000\nv 2.000000 0.000000 0.500000\n"
                                    "v 2.500000 0.000000 0.000000\nv 2.000000 0.000000 -0.500000\n";

/* The "v " lines of an OBJ file, concatenated. */
static char *vertex_lines(const char *obj)
{
    char *out = calloc(strlen(obj) + 1, 1);
    const char *p = obj;
    while (out && *p) {
        const char *end = strchr(p, '\n');
        size_t n = end ? (size_t)(end - p) + 1 : strlen(p);
        if (strncmp(p, "v ", 2) == 0) strncat(out, p, n);
        p += n;
    }
    return out;
}

static void test_cli_arm_obj(void)
{
    static const struct {
        int deg;
        const char *const *want;
    } cases[] = {{0, &arm_v0}, {90, &arm_v90}, {180, &arm_v180}};
    char arm[512], rotate[64], obj[512];
    NEED_CLI();
    CHECK_EQ_INT(write_arm(arm, sizeof arm), 0);
    tmp_path(obj, sizeof obj, "arm.obj");
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        snprintf(rotate, sizeof rotate, "elbow=0,0,%d", cases[i].deg);
        CHECK_EQ_INT(cli_status(ARGS("pose", arm, "--rotate", rotate, "-o", obj)), 0);
        char *text = read_file(obj, NULL), *v = text ? vertex_lines(text) : NULL;
        CHECK(v != NULL);
        if (v && strcmp(v, *cases[i].want) != 0)
            TEST_FAIL_("elbow %d°: vertex lines\n%s\nwant\n%s", cases[i].deg, v, *cases[i].want);
        /* 28 positions, 28 normals, 48 faces with v/vt/vn corners */
        if (text) {
            CHECK(strstr(text, "\no arm_envelope\n") != NULL);
            CHECK(strstr(text, "\nf 1/1/1 2/2/2 6/7/6\n") != NULL);
            int faces = 0, normals = 0;
            for (const char *p = text; (p = strchr(p, '\n')) != NULL; p++) {
                faces += strncmp(p + 1, "f ", 2) == 0;
                normals += strncmp(p + 1, "vn ", 3) == 0;
            }
            CHECK_EQ_INT(faces, 48);
            CHECK_EQ_INT(normals, 28);
        }
        free(v);
        free(text);
    }
    /* the same by node id, and the morph angle convention changes the morph ring */
    CHECK_EQ_INT(cli_status(ARGS("pose", arm, "--rotate", "obj:1=0,0,90", "--morph-angle=interior",
                                 "-o", obj)),
                 0);
    char *text = read_file(obj, NULL), *v = text ? vertex_lines(text) : NULL;
    /* interior angle 90 as well: the same table entry */
    CHECK(v && strcmp(v, arm_v90) == 0);
    free(v);
    free(text);
    CHECK_EQ_INT(cli_status(ARGS("pose", arm, "--morph-angle", "interior", "-o", obj)), 0);
    text = read_file(obj, NULL);
    /* straight arm read as 180° (entry 8: the ring turned by 90°) */
    CHECK(text && strstr(text, "\nv 1.500000 0.000000 0.000000\n") != NULL);
    free(text);
}

static void test_cli_arm_json(void)
{
    char arm[512];
    NEED_CLI();
    CHECK_EQ_INT(write_arm(arm, sizeof arm), 0);
    run_result r = run_cli(ARGS("pose", arm, "--rotate", "elbow=0,0,90", "--json"));
    CHECK_EQ_INT(r.status, 0);
    char *j = r.out.data;
    CHECK(j != NULL);
    if (!j) {
        run_free(&r);
        return;
    }
    CHECK(strstr(j, "\"nodes\":[{\"kind\":\"obj\",\"index\":0,\"name\":\"shoulder\"") != NULL);
    CHECK(strstr(j, "{\"kind\":\"obj\",\"index\":1,\"name\":\"elbow\",\"id\":1,\"parent\":0,"
                    "\"world\":[[") != NULL);
    CHECK(strstr(j, ",0.0,0.0,1.0]]}") != NULL);
    CHECK(strstr(j, "\"envelopes\":[{\"index\":0,\"name\":\"arm_envelope\","
                    "\"full_weighted_parts\":[{\"index\":0,\"name\":\"upper_arm\",\"nodes\":[0],"
                    "\"positions\":[[0.0,0.5,0.0],[0.0,0.0,0.5],") != NULL);
    CHECK(strstr(j, "\"weighted_parts\":[{\"index\":0,\"name\":\"elbow_blend\",\"nodes\":[0,1],"
                    "\"positions\":[[1.5,0.25,0.0],") != NULL);
    CHECK(strstr(j, "\"node_copies\":[[[1.5,0.5,0.0],") != NULL); /* shoulder's copy of vertex 0 */
    CHECK(strstr(j, "\"morph_parts\":[{\"index\":0,\"name\":\"elbow_morph\",\"nodes\":[0,1],"
                    "\"angle\":90.0,\"positions\":[[") != NULL);
    CHECK(j[strlen(j) - 1] == '\n');
    run_free(&r);
}

static void test_cli_exit_codes(void)
{
    char arm[512], missing[512], no_dir[512];
    NEED_CLI();
    CHECK_EQ_INT(write_arm(arm, sizeof arm), 0);
    CHECK_EQ_INT(cli_status(ARGS("pose", arm)), 2); /* neither -o nor --json */
    CHECK_EQ_INT(cli_status(ARGS("pose", arm, "--json", "--bogus")), 2);
    CHECK_EQ_INT(cli_status(ARGS("pose", arm, "--json", "--rotate", "nobody=1,2,3")), 2);
    CHECK_EQ_INT(cli_status(ARGS("pose", arm, "--json", "--rotate", "elbow=1,2")), 2);
    CHECK_EQ_INT(cli_status(ARGS("pose", arm, "--json", "--time", "abc")), 2);
    CHECK_EQ_INT(cli_status(ARGS("pose", arm, "--json", "--envelope", "1")), 2);
    CHECK_EQ_INT(cli_status(ARGS("pose", arm, "--json", "--morph-angle=sideways")), 2);
    tmp_path(missing, sizeof missing, "missing.niff");
    CHECK_EQ_INT(cli_status(ARGS("pose", missing, "--json")), 1);
    CHECK_EQ_INT(cli_status(ARGS("pose", arm, "--json", "--envelope=0", "--time=2",
                                 "--morph-interp", "nearest")),
                 0);
    CHECK_EQ_INT(cli_status(ARGS("pose", "--help")), 0);
    /* an output directory that does not exist: 1, and no file appears */
    tmp_path(no_dir, sizeof no_dir, "no/such/dir/x.obj");
    CHECK_EQ_INT(cli_status(ARGS("pose", arm, "-o", no_dir)), 1);
}

int main(void)
{
    if (make_tmpdir("niff_test_pose") != 0) return 2;
    RUN(test_node_ids_and_names);
    RUN(test_hierarchy);
    RUN(test_hierarchy_cycle);
    RUN(test_trs_and_rotation_orders);
    RUN(test_key_interpolation);
    RUN(test_full_anims);
    RUN(test_channels);
    RUN(test_channel_hermite_components);
    RUN(test_key_search);
    RUN(test_scales_and_rotation_channels);
    RUN(test_overrides);
    RUN(test_cli_arm_obj);
    RUN(test_cli_arm_json);
    RUN(test_cli_exit_codes);
    remove_tmpdir();
    return test_summary();
}
