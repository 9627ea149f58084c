/* Tests for the two-bone IK of the N64 runtime (src/eval/ik.c,
 * include/niff/eval.h, docs/eval.md "IK"): the solver on hand-worked cases,
 * and chains in a pose: the plane by an UpVector object at several angles,
 * a PreferredAxis object, resplane_axis, a POSITION-constrained Effector,
 * out of reach, bone scale and the joint stretch, the caller's goal and up
 * overrides, forward evaluation, and chains of other shapes. Every expected
 * value is worked out in the comment above its check.
 *
 * The chain used throughout: an Obj "body" at (0, 10, 0), its ChainRoot,
 * Joint0 of length 3, Joint1 of length 2 at (3, 0, 0) in Joint0's space, the
 * Effector, and an Obj "foot" under the Effector. For a goal at distance 4
 * from the root: h² = (2·(9 + 4) − 16 − 25/16) / 4 = 2.109375, so
 * h = 1.4523687 and a = sqrt(9 − h²) = 2.625 (the knee's distance along the
 * root-goal line). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "niff/build.h"
#include "niff/eval.h"
#include "niff/niff.h"
#include "test.h"

#define PI_D   3.14159265358979323846
#define RAD(d) ((float)((d) * (PI_D / 180.0)))
#define EPS    2e-5
#define H      1.4523687
#define A      2.625

static uint32_t must(uint32_t v, const niff_error *err, int line)
{
    if (v == NIFF_NONE) {
        fprintf(stderr, "test_ik.c:%d: builder failed: %s: %s\n", line, err->path, err->message);
        exit(2);
    }
    return v;
}
#define MUST(call) must((call), &err, __LINE__)

#define CHECK_T(mat, x, y, z)                 \
    do {                                      \
        CHECK_NEAR((mat)->m[0][3], (x), EPS); \
        CHECK_NEAR((mat)->m[1][3], (y), EPS); \
        CHECK_NEAR((mat)->m[2][3], (z), EPS); \
    } while (0)
/* column c of the matrix (an axis, scaled) */
#define CHECK_COL(mat, c, x, y, z)            \
    do {                                      \
        CHECK_NEAR((mat)->m[0][c], (x), EPS); \
        CHECK_NEAR((mat)->m[1][c], (y), EPS); \
        CHECK_NEAR((mat)->m[2][c], (z), EPS); \
    } while (0)

static uint32_t add_obj(niff_file *f, const char *name, uint32_t parent, float tx, float ty,
                        float tz)
{
    niff_error err;
    niff_transform xf = {{tx, ty, tz}, {0, 0, 0}, {1, 1, 1}, NIFF_ANIM_ROT_ORDER_XYZ};
    return MUST(niff_add_obj(f, MUST(niff_add_name(f, name, &err)), parent, &xf, &err));
}

/* A fresh AnimGroup (static Anim: translation t, no rotation, scale s)
 * taken from a holder Obj the builder makes for it. */
static uint32_t new_group(niff_file *f, const float t[3], const float s[3])
{
    niff_error err;
    niff_transform xf = {
        {t[0], t[1], t[2]}, {0, 0, 0}, {s[0], s[1], s[2]}, NIFF_ANIM_ROT_ORDER_XYZ};
    uint32_t holder = MUST(niff_add_obj(f, 0, NIFF_NONE, &xf, &err));
    uint32_t g = f->obj_list.obj[holder].obj_anim_link;
    f->obj_list.obj[holder].obj_anim_link = NIFF_NONE;
    return g;
}

typedef struct chain {
    niff_file *f;
    uint32_t body, foot, cr, j0, j1, eff; /* node ids */
    uint32_t j0_index, j1_index, eff_index, cr_index;
} chain;

/* The chain above; Joint1 DOWN when `down`, the goal (the Effector's
 * translation) at `goal` in world space. */
static chain make_chain(int down, float gx, float gy, float gz)
{
    niff_error err;
    chain c;
    const float one[3] = {1, 1, 1}, t1[3] = {3, 0, 0}, goal[3] = {gx, gy, gz};
    c.f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    if (!c.f) exit(2);
    c.body = add_obj(c.f, "body", NIFF_NONE, 0, 10, 0);
    c.foot = add_obj(c.f, "foot", NIFF_NONE, 0, 0, 0);
    c.cr_index = MUST(niff_add_chain_root(c.f, MUST(niff_add_name(c.f, "cr", &err)), c.body, &err));
    c.j0_index = MUST(niff_add_joint(c.f, MUST(niff_add_name(c.f, "j0", &err)), NIFF2_1ST_JOINT, 3,
                                     NIFF_TAG_CHAIN_ROOT_LIST, c.cr_index, &err));
    c.j1_index = MUST(niff_add_joint(c.f, MUST(niff_add_name(c.f, "j1", &err)),
                                     NIFF2_2ND_JOINT | (down ? NIFF2_JOINT_DOWN : 0u), 2,
                                     NIFF_TAG_JOINT_LIST, c.j0_index, &err));
    c.eff_index =
        MUST(niff_add_effector(c.f, MUST(niff_add_name(c.f, "eff", &err)), c.j1_index, &err));
    MUST(niff_add_ik_obj(c.f, NIFF_TAG_EFFECTOR_LIST, c.eff_index, c.foot, &err));
    c.f->joint_list.joint[c.j1_index].anim_index = new_group(c.f, t1, one);
    c.f->effector_list.effector[c.eff_index].anim_index = new_group(c.f, goal, one);
    return c;
}

/* Joint0 gets an AnimGroup whose constraint `bit` names Obj `obj`. */
static void constrain_joint0(chain *c, uint32_t bit, uint32_t obj)
{
    const float zero[3] = {0, 0, 0}, one[3] = {1, 1, 1};
    uint32_t g = new_group(c->f, zero, one);
    niff_anim_group *ag = &c->f->anim_list.anim_group[g];
    c->f->joint_list.joint[c->j0_index].anim_index = g;
    ag->use_animation_channel |= bit;
    if (bit == NIFF2_ANIM_CHANNEL_UPVECTOR_CONSTRAINT) {
        ag->kind_of_upvector_constraint_node = NIFF_TAG_OBJ_LIST;
        ag->upvector_constraint_node = obj;
    } else {
        ag->kind_of_preferred_axis_constraint_node = NIFF_TAG_OBJ_LIST;
        ag->preferred_axis_constraint_node = obj;
    }
}

/* The pose of c's file; c's node ids are set first (every Obj added after
 * make_chain moves the ids of the IK nodes, which come after the Objs). */
static niff_pose *pose_of(chain *c, uint32_t flags)
{
    niff_error err;
    const niff_file *f = c->f;
    c->cr = niff_node_id(f, NIFF_TAG_CHAIN_ROOT_LIST, c->cr_index);
    c->j0 = niff_node_id(f, NIFF_TAG_JOINT_LIST, c->j0_index);
    c->j1 = niff_node_id(f, NIFF_TAG_JOINT_LIST, c->j1_index);
    c->eff = niff_node_id(f, NIFF_TAG_EFFECTOR_LIST, c->eff_index);
    niff_pose_opts o;
    memset(&o, 0, sizeof o);
    o.flags = flags;
    niff_pose *p = niff_pose_create(f, &o, &err);
    if (!p) {
        fprintf(stderr, "niff_pose_create: %s\n", err.message);
        exit(2);
    }
    return p;
}

/* ------------------------------------------------------------- the solver */

static void test_solver(void)
{
    niff_ik_solution s;
    const float w[3] = {0, 0, 1};
    /* e = (1, 1, 0), bones 1 and 1: |e|² = 2, h² = (2·2 − 2)/4 = 0.5,
     * a = sqrt((1 − 0.5)/2)·sqrt(2) = sqrt(0.5). ê = (1, 1, 0)/√2, Y' = w × ê
     * = (−1, 1, 0)/√2: knee = aê + hY' = (0, 1, 0), the second bone along +X. */
    const float e[3] = {1, 1, 0};
    CHECK_EQ_INT(niff_ik_two_bone(e, w, 1, 1, 0, &s), 1);
    CHECK_NEAR(s.knee[0], 0, 1e-6);
    CHECK_NEAR(s.knee[1], 1, 1e-6);
    CHECK_NEAR(s.end[0], 1, 1e-6);
    CHECK_NEAR(s.end[1], 1, 1e-6);
    CHECK_NEAR(s.axes0[1][0], 1, 1e-6);  /* X0 = (0, 1, 0) */
    CHECK_NEAR(s.axes0[0][1], -1, 1e-6); /* Y0 = Z × X0 = (−1, 0, 0) */
    CHECK_NEAR(s.axes0[2][2], 1, 1e-6);  /* Z = w */
    CHECK_NEAR(s.axes1[0][0], 1, 1e-6);  /* X1 = (1, 0, 0) */
    CHECK_NEAR(s.axes1[1][1], 1, 1e-6);  /* Y1 = (0, 1, 0) */
    /* flipped: knee = aê − hY' = (1, 0, 0) */
    CHECK_EQ_INT(niff_ik_two_bone(e, w, 1, 1, 1, &s), 1);
    CHECK_NEAR(s.knee[0], 1, 1e-6);
    CHECK_NEAR(s.knee[1], 0, 1e-6);
    CHECK_NEAR(s.axes1[1][0], 1, 1e-6);
    /* out of reach: h = 0, a = 1, the chain straight at the goal, ending at
     * (0, −2, 0) short of it */
    const float far[3] = {0, -5, 0};
    CHECK_EQ_INT(niff_ik_two_bone(far, w, 1, 1, 0, &s), 0);
    CHECK_NEAR(s.knee[1], -1, 1e-6);
    CHECK_NEAR(s.end[1], -2, 1e-6);
    CHECK_EQ_INT(s.reached, 0);
    /* full reach counts as reached */
    const float full[3] = {0, 2, 0};
    CHECK_EQ_INT(niff_ik_two_bone(full, w, 1, 1, 0, &s), 1);
    /* too close (bones 2 and 1, goal at 0.5): h = 0, a = 2, folded back:
     * the end at 2 − 1 = 1 */
    const float close[3] = {0.5f, 0, 0};
    CHECK_EQ_INT(niff_ik_two_bone(close, w, 2, 1, 0, &s), 0);
    CHECK_NEAR(s.knee[0], 2, 1e-6);
    CHECK_NEAR(s.end[0], 1, 1e-6);
    CHECK_NEAR(s.axes1[0][0], -1, 1e-6);
    /* the runtime takes a = sqrt(l0² − h²) ≥ 0: bones 1 and 2 and a goal at
     * 1.5 (reachable, with the knee behind the root: a = −0.25) give a =
     * +0.25, h² = (10 − 2.25 − 4)/4 = 0.9375, and miss the goal: the second
     * bone runs from (0.25, 0.9682) along (1.25, −0.9682)/√2.5 */
    const float behind[3] = {1.5f, 0, 0};
    CHECK_EQ_INT(niff_ik_two_bone(behind, w, 1, 2, 0, &s), 0);
    CHECK_NEAR(s.knee[0], 0.25, 1e-6);
    CHECK_NEAR(s.knee[1], sqrt(0.9375), 1e-6);
    CHECK_NEAR(s.end[0], 0.25 + 2 * 1.25 / sqrt(2.5), 1e-5);
    /* a plane vector along e is replaced by a perpendicular: still reached */
    CHECK_EQ_INT(niff_ik_two_bone(e, e, 1, 1, 0, &s), 1);
    /* the goal on the root (and no plane vector): a = 0, h = l0, the knee
     * 2 away in some plane, the second bone folded back to 1 from the root */
    const float zero[3] = {0, 0, 0}, nan3[3] = {NAN, 0, 0};
    CHECK_EQ_INT(niff_ik_two_bone(zero, zero, 2, 1, 0, &s), 0);
    CHECK_NEAR(sqrt(s.knee[0] * s.knee[0] + s.knee[1] * s.knee[1] + s.knee[2] * s.knee[2]), 2,
               1e-6);
    CHECK_NEAR(sqrt(s.end[0] * s.end[0] + s.end[1] * s.end[1] + s.end[2] * s.end[2]), 1, 1e-6);
    CHECK_EQ_INT(niff_ik_two_bone(nan3, w, 1, 1, 0, &s), 0);
}

/* ------------------------------------------------------------------ chains */

/* No constraint on Joint0: the plane's normal is the ChainRoot's Z (0, 0, 1)
 * made perpendicular to e; goal (4, 10, 0) -> e = (4, 0, 0), Y' = Z × ê =
 * (0, 1, 0). Joint1 UP: the knee at (2.625, 10 + h, 0); DOWN: at −h. The
 * Effector sits on the goal with Joint1's orientation, the foot with it. */
static void test_chain_plain(void)
{
    for (int down = 0; down < 2; down++) {
        chain c = make_chain(down, 4, 10, 0);
        niff_pose *p = pose_of(&c, 0);
        double s = down ? -1 : 1;
        CHECK_EQ_U32(p->warnings.diag_num, 0);
        CHECK_T(&p->world[c.j0], 0, 10, 0);
        CHECK_T(&p->world[c.j1], A, 10 + s * H, 0);
        CHECK_T(&p->world[c.eff], 4, 10, 0);
        CHECK_T(&p->world[c.foot], 4, 10, 0);
        CHECK_COL(&p->world[c.j0], 0, A / 3, s * H / 3, 0);
        CHECK_COL(&p->world[c.j0], 2, 0, 0, 1);
        /* the second bone: (4 − 2.625, −s·h)/2 */
        CHECK_COL(&p->world[c.j1], 0, (4 - A) / 2, -s * H / 2, 0);
        for (int r = 0; r < 3; r++)
            for (int k = 0; k < 3; k++)
                CHECK_NEAR(p->world[c.eff].m[r][k], p->world[c.j1].m[r][k], EPS);
        niff_pose_free(p);
        niff_free(c.f);
    }
}

/* UpVector on Joint0: the plane passes through the root, the goal and the
 * up Obj. Up at (2, 10 + 3cos φ, 3sin φ) for φ = 0°, 90°, 180°, 225°:
 * u⊥ = (0, cos φ, sin φ), so the knee is at (2.625, 10 ± h cos φ, ± h sin φ)
 * (− with Joint1 DOWN, as in every real file) and Joint0's Z = ê × u⊥ =
 * (0, −sin φ, cos φ). */
static void test_chain_upvector_angles(void)
{
    static const double phis[4] = {0, 90, 180, 225};
    for (int down = 0; down < 2; down++)
        for (int k = 0; k < 4; k++) {
            double phi = phis[k] * PI_D / 180, s = down ? -1 : 1;
            chain c = make_chain(down, 4, 10, 0);
            uint32_t up =
                add_obj(c.f, "up", NIFF_NONE, 2, (float)(10 + 3 * cos(phi)), (float)(3 * sin(phi)));
            constrain_joint0(&c, NIFF2_ANIM_CHANNEL_UPVECTOR_CONSTRAINT, up);
            niff_pose *p = pose_of(&c, 0);
            CHECK_EQ_U32(p->warnings.diag_num, 0);
            CHECK_T(&p->world[c.j1], A, 10 + s * H * cos(phi), s * H * sin(phi));
            CHECK_T(&p->world[c.eff], 4, 10, 0);
            CHECK_COL(&p->world[c.j0], 2, 0, -sin(phi), cos(phi));
            /* Joint0's Y = Z × X, X = knee / 3 */
            double x[3] = {A / 3, s * H * cos(phi) / 3, s * H * sin(phi) / 3},
                   z[3] = {0, -sin(phi), cos(phi)};
            CHECK_COL(&p->world[c.j0], 1, z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2],
                      z[0] * x[1] - z[1] * x[0]);
            /* without constraints the ChainRoot's Z gives the plane again */
            niff_pose *q = pose_of(&c, NIFF_POSE_NO_CONSTRAINTS);
            CHECK_T(&q->world[c.j1], A, 10 + s * H, 0);
            niff_pose_free(q);
            niff_pose_free(p);
            niff_free(c.f);
        }
}

/* PreferredAxis on Joint0: the normal points at the target. Target at
 * (1, 10, 5): q⊥ = (0, 0, 5), Z = (0, 0, 1) as with no constraint; target
 * at (1, 13, 0): Z = (0, 1, 0), Y' = Z × ê = (0, 0, −1), knee (2.625, 10,
 * −h) (Joint1 UP). resplane_axis (0, 1, 0) without a constraint turns the
 * plane by 90° about e: w = Zroot × e = (0, 4, 0), Y' = w × ê ∝ (0, 0, −1):
 * the knee at (2.625, 10, −h). */
static void test_chain_preferred_axis_and_resplane(void)
{
    chain c = make_chain(0, 4, 10, 0);
    uint32_t q = add_obj(c.f, "q", NIFF_NONE, 1, 13, 0);
    constrain_joint0(&c, NIFF2_ANIM_CHANNEL_PREFERRED_AXIS_CONSTRAINT, q);
    niff_pose *p = pose_of(&c, 0);
    CHECK_T(&p->world[c.j1], A, 10, -H);
    CHECK_COL(&p->world[c.j0], 2, 0, 1, 0);
    niff_pose_free(p);
    niff_free(c.f);
    c = make_chain(0, 4, 10, 0);
    c.f->joint_list.joint[c.j0_index].resplane_axis_y = 1;
    c.f->joint_list.joint[c.j0_index].resplane_axis_z = 0;
    p = pose_of(&c, 0);
    CHECK_T(&p->world[c.j1], A, 10, -H);
    niff_pose_free(p);
    niff_free(c.f);
}

/* A POSITION-constrained Effector: the goal is the target's world position
 * (Obj "target" at (4, 0, 0) under an Obj at (0, 10, 0)), whatever the
 * Effector's own translation says (here (100, 100, 100)). */
static void test_chain_position_constrained_effector(void)
{
    chain c = make_chain(1, 100, 100, 100);
    uint32_t holder = add_obj(c.f, "holder", NIFF_NONE, 0, 10, 0);
    uint32_t target = add_obj(c.f, "target", holder, 4, 0, 0);
    niff_anim_group *g =
        &c.f->anim_list.anim_group[c.f->effector_list.effector[c.eff_index].anim_index];
    g->use_animation_channel |= NIFF2_ANIM_CHANNEL_POSITION_CONSTRAINT;
    g->kind_of_position_constraint_node = NIFF_TAG_OBJ_LIST;
    g->position_constraint_node = target;
    niff_pose *p = pose_of(&c, 0);
    CHECK_EQ_U32(p->warnings.diag_num, 0);
    CHECK_T(&p->world[c.eff], 4, 10, 0);
    CHECK_T(&p->world[c.j1], A, 10 - H, 0);
    CHECK_T(&p->world[c.foot], 4, 10, 0);
    niff_pose_free(p);
    /* without constraints the Effector's translation is the goal again: out
     * of reach, the chain points at (100, 100, 100) and ends 5 from the root */
    p = pose_of(&c, NIFF_POSE_NO_CONSTRAINTS);
    double d = sqrt(100 * 100 + 90 * 90 + 100 * 100);
    CHECK_T(&p->world[c.eff], 5 * 100 / d, 10 + 5 * 90 / d, 5 * 100 / d);
    niff_pose_free(p);
    niff_free(c.f);
}

/* Out of reach: goal (10, 10, 0). The chain lies straight along +X, the
 * Effector and the foot under it at the chain's end (5, 10, 0), not at the
 * goal. */
static void test_chain_out_of_reach(void)
{
    chain c = make_chain(1, 10, 10, 0);
    niff_pose *p = pose_of(&c, 0);
    CHECK_T(&p->world[c.j1], 3, 10, 0);
    CHECK_T(&p->world[c.eff], 5, 10, 0);
    CHECK_T(&p->world[c.foot], 5, 10, 0);
    CHECK_COL(&p->world[c.j1], 0, 1, 0, 0);
    niff_pose_free(p);
    niff_free(c.f);
}

/* Scale. Joint1's translation (2.5, 0, 0) with joint_length0 3 stretches
 * Joint0's X by 3 / 2.5 = 1.2, which Joint1 inherits; Joint1's own scale
 * (0.5, 1, 1) goes into its frame only: the bones are the declared
 * lengths, L1 = 2 (not 2·0.5), so a goal 5 away is exactly in reach,
 * straight along +X (knee at (3, 10, 0)); the ChainRoot's unique scale
 * (1, 1, 2) reaches both Joints. Joint0's geometry X axis: 1.2·(1, 0, 0);
 * Joint1's: 1.2·0.5 = 0.6. */
static void test_chain_scale(void)
{
    const float t1[3] = {2.5f, 0, 0}, s1[3] = {0.5f, 1, 1}, zero[3] = {0, 0, 0},
                s_root[3] = {1, 1, 2};
    chain c = make_chain(1, 5, 10, 0);
    c.f->joint_list.joint[c.j1_index].anim_index = new_group(c.f, t1, s1);
    c.f->chain_root_list.chain_root[c.cr_index].anim_index = new_group(c.f, zero, s_root);
    niff_pose *p = pose_of(&c, 0);
    CHECK_T(&p->world[c.j1], 3, 10, 0);
    CHECK_T(&p->world[c.eff], 5, 10, 0);
    CHECK_COL(&p->world[c.j0], 0, 1.2, 0, 0);
    CHECK_COL(&p->world[c.j0], 2, 0, 0, 2);
    CHECK_COL(&p->world[c.j1], 0, 0.6, 0, 0);
    CHECK_COL(&p->world[c.j1], 1, 0, 1, 0);
    CHECK_COL(&p->world[c.j1], 2, 0, 0, 2);
    /* forward (no IK): Joint1 at Joint0's stretched frame · (2.5, 0, 0) =
     * 3 along +X, the Effector L1 = 2 further */
    niff_pose *q = pose_of(&c, NIFF_POSE_NO_IK);
    CHECK_T(&q->world[c.j1], 3, 10, 0);
    CHECK_T(&q->world[c.eff], 5, 10, 0);
    niff_pose_free(q);
    niff_pose_free(p);
    niff_free(c.f);
}

/* The caller's goal and up point: goal (0, 6, 0) (e = (0, −4, 0)) and an up
 * point at (0, 10, 7) (u⊥ = (0, 0, 7)): Y' = (0, 0, 1), Joint1 DOWN, so the
 * knee is at (0, 10 − 2.625, −h). Any node of the chain names it; other
 * nodes are refused. The overrides survive set_time, clear_overrides drops
 * them. */
static void test_chain_overrides(void)
{
    chain c = make_chain(1, 4, 10, 0);
    niff_pose *p = pose_of(&c, 0);
    const float goal[3] = {0, 6, 0}, up[3] = {0, 10, 7};
    CHECK_EQ_INT(niff_pose_set_ik_goal(p, c.eff, goal), 1);
    CHECK_EQ_INT(niff_pose_set_ik_up(p, c.cr, up), 1);
    CHECK_EQ_INT(niff_pose_set_ik_up(p, c.body, up), 0);
    CHECK_EQ_INT(niff_pose_set_ik_goal(p, 999, goal), 0);
    niff_pose_set_time(p, 3);
    niff_pose_update(p);
    CHECK_T(&p->world[c.eff], 0, 6, 0);
    CHECK_T(&p->world[c.j1], 0, 10 - A, -H);
    CHECK_EQ_INT(niff_pose_set_ik_goal(p, c.j1, goal), 1);
    niff_pose_clear_overrides(p);
    niff_pose_update(p);
    CHECK_T(&p->world[c.eff], 4, 10, 0);
    /* overriding a Joint's rotation runs the chain forward: Joint0 turned
     * by −90° about Z points down, Joint1 at (0, 7, 0), the Effector at the
     * end of its bone, 2 further down */
    const float r0[3] = {0, 0, RAD(-90)};
    niff_pose_set_rotate(p, c.j0, r0);
    niff_pose_update(p);
    CHECK_T(&p->world[c.j1], 0, 7, 0);
    CHECK_T(&p->world[c.eff], 0, 5, 0);
    niff_pose_free(p);
    /* NO_IK: forward from the (identity) Joint animation, along +X */
    p = pose_of(&c, NIFF_POSE_NO_IK);
    CHECK_T(&p->world[c.eff], 5, 10, 0);
    niff_pose_free(p);
    niff_free(c.f);
}

/* A chain with one joint is not solved: warned, evaluated forward, its
 * Effector at the end of the Joint's bone. */
static void test_chain_other_shapes(void)
{
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    uint32_t body = add_obj(f, "body", NIFF_NONE, 0, 0, 0);
    uint32_t cr = MUST(niff_add_chain_root(f, 0, body, &err));
    uint32_t j0 =
        MUST(niff_add_joint(f, 0, NIFF2_1ST_JOINT, 3, NIFF_TAG_CHAIN_ROOT_LIST, cr, &err));
    uint32_t e = MUST(niff_add_effector(f, 0, j0, &err));
    niff_pose *p = niff_pose_create(f, NULL, &err);
    CHECK_EQ_U32(p->warnings.diag_num, 1);
    CHECK_EQ_INT(p->warnings.diag[0].code, NIFF_E_JOINT_LINK);
    CHECK_STR(p->warnings.diag[0].path, "ChainRootList.chain_root[0]");
    CHECK_T(&p->world[niff_node_id(f, NIFF_TAG_EFFECTOR_LIST, e)], 3, 0, 0);
    const float goal[3] = {1, 1, 1};
    CHECK_EQ_INT(niff_pose_set_ik_goal(p, niff_node_id(f, NIFF_TAG_CHAIN_ROOT_LIST, cr), goal), 0);
    niff_pose_free(p);
    niff_free(f);
}

int main(void)
{
    RUN(test_solver);
    RUN(test_chain_plain);
    RUN(test_chain_upvector_angles);
    RUN(test_chain_preferred_axis_and_resplane);
    RUN(test_chain_position_constrained_effector);
    RUN(test_chain_out_of_reach);
    RUN(test_chain_scale);
    RUN(test_chain_overrides);
    RUN(test_chain_other_shapes);
    return test_summary();
}
