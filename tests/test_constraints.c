/* Tests for the NIFF 2.0 constraints, the scales and the billboards of the
 * pose (src/eval/xform.c, src/eval/hierarchy.c; docs/eval.md
 * "Constraints", "Billboards"): every constraint on ordinary nodes, the
 * unique scale's inheritance per local axis against the classical scale's
 * shear, cycles and bad targets, billboards facing their look-at Obj or the
 * scene's first camera. Every expected matrix is worked out in the comment
 * above its check; columns are the node's axes in world space. */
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
#define EPS    1e-5
#define R2     0.70710678118654752

static uint32_t must(uint32_t v, const niff_error *err, int line)
{
    if (v == NIFF_NONE) {
        fprintf(stderr, "test_constraints.c:%d: builder failed: %s: %s\n", line, err->path,
                err->message);
        exit(2);
    }
    return v;
}
#define MUST(call) must((call), &err, __LINE__)

static niff_file *new_file(void)
{
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    if (!f) exit(2);
    return f;
}

/* An Obj with a static Anim: translation, rotation about Z (degrees), scale
 * (the NIFF 1.0 Anim scale: a unique scale). */
static uint32_t add_obj_s(niff_file *f, const char *name, uint32_t parent, float tx, float ty,
                          float tz, double rz, float s)
{
    niff_error err;
    niff_transform xf = {{tx, ty, tz}, {0, 0, RAD(rz)}, {s, s, s}, NIFF_ANIM_ROT_ORDER_XYZ};
    return MUST(niff_add_obj(f, MUST(niff_add_name(f, name, &err)), parent, &xf, &err));
}

static uint32_t add_obj(niff_file *f, const char *name, uint32_t parent, float tx, float ty,
                        float tz, double rz)
{
    return add_obj_s(f, name, parent, tx, ty, tz, rz, 1);
}

static niff_anim_group *group_of(niff_file *f, uint32_t obj)
{
    return &f->anim_list.anim_group[f->obj_list.obj[obj].obj_anim_link];
}

/* Sets constraint `bit` of Obj `obj` to Obj `target`. */
static void constrain(niff_file *f, uint32_t obj, uint32_t bit, uint32_t target)
{
    niff_anim_group *g = group_of(f, obj);
    g->use_animation_channel |= bit;
    switch (bit) {
    case NIFF2_ANIM_CHANNEL_ORIENTATION_CONSTRAINT:
        g->kind_of_orientation_constraint_node = NIFF_TAG_OBJ_LIST;
        g->orientation_constraint_node = target;
        break;
    case NIFF2_ANIM_CHANNEL_DIRECTION_CONSTRAINT:
        g->kind_of_direction_constraint_node = NIFF_TAG_OBJ_LIST;
        g->direction_constraint_node = target;
        break;
    case NIFF2_ANIM_CHANNEL_UPVECTOR_CONSTRAINT:
        g->kind_of_upvector_constraint_node = NIFF_TAG_OBJ_LIST;
        g->upvector_constraint_node = target;
        break;
    case NIFF2_ANIM_CHANNEL_PREFERRED_AXIS_CONSTRAINT:
        g->kind_of_preferred_axis_constraint_node = NIFF_TAG_OBJ_LIST;
        g->preferred_axis_constraint_node = target;
        break;
    case NIFF2_ANIM_CHANNEL_POSITION_CONSTRAINT:
        g->kind_of_position_constraint_node = NIFF_TAG_OBJ_LIST;
        g->position_constraint_node = target;
        break;
    case NIFF2_ANIM_CHANNEL_UNIQUE_SCALE_CONSTRAINT:
        g->kind_of_unique_scale_constraint_node = NIFF_TAG_OBJ_LIST;
        g->unique_scale_constraint_node = target;
        break;
    default:
        g->kind_of_classical_scale_constraint_node = NIFF_TAG_OBJ_LIST;
        g->classical_scale_constraint_node = target;
        break;
    }
}

static niff_pose *pose_of(const niff_file *f, uint32_t flags)
{
    niff_error err;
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

/* ------------------------------------------------------------ constraints */

/* POSITION copies the target's world position, ORIENTATION its world
 * orientation (O = SO = the target's: the follower's own classical scale
 * is dropped, its unique scale 3 kept). The target comes later in the
 * file: it is evaluated first. */
static void test_position_orientation(void)
{
    niff_file *f = new_file();
    uint32_t follower = add_obj_s(f, "follower", NIFF_NONE, 5, 5, 5, 0, 3);
    uint32_t target = add_obj(f, "target", NIFF_NONE, 1, 2, 3, 90);
    constrain(f, follower, NIFF2_ANIM_CHANNEL_POSITION_CONSTRAINT, target);
    constrain(f, follower, NIFF2_ANIM_CHANNEL_ORIENTATION_CONSTRAINT, target);
    niff_pose *p = pose_of(f, 0);
    CHECK_EQ_U32(p->warnings.diag_num, 0);
    CHECK_MAT(&p->world[follower], {{0, -3, 0, 1}, {3, 0, 0, 2}, {0, 0, 3, 3}});
    niff_pose_free(p);
    p = pose_of(f, NIFF_POSE_NO_CONSTRAINTS);
    CHECK_MAT(&p->world[follower], {{3, 0, 0, 5}, {0, 3, 0, 5}, {0, 0, 3, 5}});
    niff_pose_free(p);
    niff_free(f);
}

/* DIRECTION alone: at (1, 0, 0) aiming at (1, 0, 5): X = (0, 0, 1); Z = X ×
 * Y_current = (0, 0, 1) × (0, 1, 0) = (−1, 0, 0); Y = Z × X = (0, 1, 0).
 * DIRECTION with UPVECTOR: at the origin aiming at (2, 0, 0), up Obj at (0,
 * 0, 3): X = (1, 0, 0), Z = d × u ∝ (0, −6, 0), Y = Z × X = (0, 0, 1): Y
 * points at the up Obj. DIRECTION with PREFERRED_AXIS: aiming at (0, 2, 0)
 * with q at (0, 0, 5): Y = q × X ∝ (−5, 0, 0), Z = X × Y = (0, 0, 1): Z
 * towards q. */
static void test_direction(void)
{
    niff_file *f = new_file();
    uint32_t a = add_obj(f, "a", NIFF_NONE, 1, 0, 0, 0);
    uint32_t at = add_obj(f, "a_target", NIFF_NONE, 1, 0, 5, 0);
    uint32_t b = add_obj(f, "b", NIFF_NONE, 0, 0, 0, 30);
    uint32_t bt = add_obj(f, "b_target", NIFF_NONE, 2, 0, 0, 0);
    uint32_t bu = add_obj(f, "b_up", NIFF_NONE, 0, 0, 3, 0);
    uint32_t c = add_obj(f, "c", NIFF_NONE, 0, 0, 0, 0);
    uint32_t ct = add_obj(f, "c_target", NIFF_NONE, 0, 2, 0, 0);
    uint32_t cq = add_obj(f, "c_axis", NIFF_NONE, 0, 0, 5, 0);
    constrain(f, a, NIFF2_ANIM_CHANNEL_DIRECTION_CONSTRAINT, at);
    constrain(f, b, NIFF2_ANIM_CHANNEL_DIRECTION_CONSTRAINT, bt);
    constrain(f, b, NIFF2_ANIM_CHANNEL_UPVECTOR_CONSTRAINT, bu);
    constrain(f, c, NIFF2_ANIM_CHANNEL_DIRECTION_CONSTRAINT, ct);
    constrain(f, c, NIFF2_ANIM_CHANNEL_PREFERRED_AXIS_CONSTRAINT, cq);
    niff_pose *p = pose_of(f, 0);
    CHECK_MAT(&p->world[a], {{0, 0, -1, 1}, {0, 1, 0, 0}, {1, 0, 0, 0}});
    CHECK_MAT(&p->world[b], {{1, 0, 0, 0}, {0, 0, -1, 0}, {0, 1, 0, 0}});
    CHECK_MAT(&p->world[c], {{0, -1, 0, 0}, {1, 0, 0, 0}, {0, 0, 1, 0}});
    niff_pose_free(p);
    niff_free(f);
}

/* UPVECTOR alone keeps X and turns about it: X = (1, 0, 0), up Obj at (0,
 * 3, 3): Z = X × u ∝ (0, −3, 3), Y = Z × X = (0, √½, √½). PREFERRED_AXIS
 * alone: q at (0, 3, 0): Y = q × X ∝ (0, 0, −3), Z = X × Y = (0, 1, 0). */
static void test_upvector_preferred_alone(void)
{
    niff_file *f = new_file();
    uint32_t a = add_obj(f, "a", NIFF_NONE, 0, 0, 0, 0);
    uint32_t up = add_obj(f, "up", NIFF_NONE, 0, 3, 3, 0);
    uint32_t b = add_obj(f, "b", NIFF_NONE, 0, 0, 0, 0);
    uint32_t q = add_obj(f, "q", NIFF_NONE, 0, 3, 0, 0);
    constrain(f, a, NIFF2_ANIM_CHANNEL_UPVECTOR_CONSTRAINT, up);
    constrain(f, b, NIFF2_ANIM_CHANNEL_PREFERRED_AXIS_CONSTRAINT, q);
    niff_pose *p = pose_of(f, 0);
    CHECK_MAT(&p->world[a], {{1, 0, 0, 0}, {0, R2, -R2, 0}, {0, R2, R2, 0}});
    CHECK_MAT(&p->world[b], {{1, 0, 0, 0}, {0, 0, 1, 0}, {0, -1, 0, 0}});
    niff_pose_free(p);
    niff_free(f);
}

/* UNIQUE_SCALE copies the target's accumulated unique scale (its NIFF 1.0
 * scale 2, under a parent's 1.5: 3), which the node's child inherits.
 * CLASSICAL_SCALE gives the node the lengths of the target's axes (its
 * ClassicalScale channel (2, 1, 1)) on its own axes (turned 90° about Z:
 * X = 2·(0, 1, 0), Y = (−1, 0, 0)). */
static void test_scale_constraints(void)
{
    static niff_scale_key cs[1];
    niff_file *f = new_file();
    uint32_t big = add_obj_s(f, "big", NIFF_NONE, 0, 0, 0, 0, 1.5f);
    uint32_t ut = add_obj_s(f, "unique_target", big, 0, 0, 0, 0, 2);
    uint32_t a = add_obj(f, "a", NIFF_NONE, 0, 0, 0, 0);
    uint32_t child = add_obj(f, "child", a, 1, 0, 0, 0);
    uint32_t ct = add_obj(f, "classical_target", NIFF_NONE, 0, 0, 0, 0);
    uint32_t b = add_obj(f, "b", NIFF_NONE, 0, 0, 0, 90);
    niff_scale_key k = {0, 0, 2, 1, 1, 0, 0, 0};
    cs[0] = k;
    niff_anim_group *g = group_of(f, ct);
    g->use_animation_channel |= NIFF2_ANIM_CHANNEL_CLASSICAL_SCALE;
    g->classical_scale = cs, g->classical_scale_num = 1;
    constrain(f, a, NIFF2_ANIM_CHANNEL_UNIQUE_SCALE_CONSTRAINT, ut);
    constrain(f, b, NIFF2_ANIM_CHANNEL_CLASSICAL_SCALE_CONSTRAINT, ct);
    niff_pose *p = pose_of(f, 0);
    CHECK_MAT(&p->world[a], {{3, 0, 0, 0}, {0, 3, 0, 0}, {0, 0, 3, 0}});
    /* the child: at a's axes · (3 ⊙ (1, 0, 0)) = (3, 0, 0), scale 3 */
    CHECK_MAT(&p->world[child], {{3, 0, 0, 3}, {0, 3, 0, 0}, {0, 0, 3, 0}});
    CHECK_MAT(&p->world[b], {{0, -1, 0, 0}, {2, 0, 0, 0}, {0, 0, 1, 0}});
    niff_pose_free(p);
    niff_free(f);
}

/* A parent scaled (2, 1, 1) and a child turned 90° about Z. Unique scale is
 * handed down per local axis: the child's own X is scaled by 2, so its
 * axes are 2·(0, 1, 0) and (−1, 0, 0). Classical scale multiplies the
 * parent's axes: diag(2, 1, 1)·Rz(90) has columns (0, 1, 0) and (−2, 0, 0)
 * (the sheared product of a matrix hierarchy). */
static void test_unique_against_classical(void)
{
    static niff_scale_key us[1], cs[1];
    niff_file *f = new_file();
    uint32_t pu = add_obj(f, "unique_parent", NIFF_NONE, 0, 0, 0, 0);
    uint32_t cu = add_obj(f, "unique_child", pu, 0, 0, 0, 90);
    uint32_t pc = add_obj(f, "classical_parent", NIFF_NONE, 0, 0, 0, 0);
    uint32_t cc = add_obj(f, "classical_child", pc, 0, 0, 0, 90);
    niff_scale_key k = {0, 0, 2, 1, 1, 0, 0, 0};
    us[0] = cs[0] = k;
    niff_anim_group *g = group_of(f, pu);
    g->use_animation_channel |= NIFF2_ANIM_CHANNEL_UNIQUE_SCALE;
    g->unique_scale = us, g->unique_scale_num = 1;
    g = group_of(f, pc);
    g->use_animation_channel |= NIFF2_ANIM_CHANNEL_CLASSICAL_SCALE;
    g->classical_scale = cs, g->classical_scale_num = 1;
    niff_pose *p = pose_of(f, 0);
    CHECK_MAT(&p->world[cu], {{0, -1, 0, 0}, {2, 0, 0, 0}, {0, 0, 1, 0}});
    CHECK_MAT(&p->world[cc], {{0, -2, 0, 0}, {1, 0, 0, 0}, {0, 0, 1, 0}});
    niff_pose_free(p);
    niff_free(f);
}

/* A constraint that names its own node, or no node of the file, is warned
 * (W0606 with the field's path) and ignored; two nodes constrained to each
 * other form a cycle: one link is dropped, both get finite matrices. */
static void test_bad_constraints(void)
{
    niff_file *f = new_file();
    uint32_t a = add_obj(f, "a", NIFF_NONE, 1, 0, 0, 0);
    uint32_t b = add_obj(f, "b", NIFF_NONE, 0, 1, 0, 0);
    constrain(f, a, NIFF2_ANIM_CHANNEL_POSITION_CONSTRAINT, a);
    constrain(f, b, NIFF2_ANIM_CHANNEL_ORIENTATION_CONSTRAINT, 77);
    niff_pose *p = pose_of(f, 0);
    CHECK_EQ_U32(p->warnings.diag_num, 2);
    CHECK_EQ_INT(p->warnings.diag[0].code, NIFF_E_ANIM_CONSTRAINT);
    CHECK_STR(p->warnings.diag[0].path, "AnimList.anim_group[0].position_constraint_node");
    CHECK_STR(p->warnings.diag[1].path, "AnimList.anim_group[1].orientation_constraint_node");
    CHECK_MAT(&p->world[a], {{1, 0, 0, 1}, {0, 1, 0, 0}, {0, 0, 1, 0}});
    niff_pose_free(p);
    constrain(f, a, NIFF2_ANIM_CHANNEL_POSITION_CONSTRAINT, b);
    constrain(f, b, NIFF2_ANIM_CHANNEL_ORIENTATION_CONSTRAINT, a);
    p = pose_of(f, 0);
    CHECK_EQ_U32(p->warnings.diag_num, 1);
    CHECK_EQ_INT(p->warnings.diag[0].code, NIFF_E_OBJ_CYCLE);
    CHECK(isfinite(p->world[a].m[0][3]) && isfinite(p->world[b].m[1][3]));
    niff_pose_free(p);
    niff_free(f);
}

/* ------------------------------------------------------------- billboards */

/* A BILLBOARD_OBJ Anim at the origin facing its look-at Obj at (10, 0, 0)
 * with its upper Obj at (0, 5, 0): Z = (1, 0, 0), X = up × Z ∝ (0, 0, −5),
 * Y = Z × X = (0, 1, 0). Its child turns with it. NO_BILLBOARDS: identity. */
static void test_billboard_lookat(void)
{
    niff_file *f = new_file();
    uint32_t bb = add_obj(f, "billboard", NIFF_NONE, 0, 0, 0, 0);
    uint32_t child = add_obj(f, "child", bb, 0, 0, 1, 0);
    uint32_t at = add_obj(f, "at", NIFF_NONE, 10, 0, 0, 0);
    uint32_t up = add_obj(f, "up", NIFF_NONE, 0, 5, 0, 0);
    niff_anim_group *g = group_of(f, bb);
    g->anim_type = 4; /* ANIM_TYPE_BILLBOARD_OBJ */
    g->anim[0].anim_tag = NIFF_TAG_ANIM_BILLBOARD_OBJ;
    g->anim[0].lookat_obj_index = at;
    g->anim[0].upper_obj_index = up;
    niff_pose *p = pose_of(f, 0);
    CHECK_EQ_U32(p->warnings.diag_num, 0);
    CHECK_MAT(&p->world[bb], {{0, 0, 1, 0}, {0, 1, 0, 0}, {-1, 0, 0, 0}});
    /* the child at the billboard's local (0, 0, 1): world (1, 0, 0) */
    CHECK_MAT(&p->world[child], {{0, 0, 1, 1}, {0, 1, 0, 0}, {-1, 0, 0, 0}});
    niff_pose_free(p);
    p = pose_of(f, NIFF_POSE_NO_BILLBOARDS);
    CHECK_MAT(&p->world[bb], {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}});
    niff_pose_free(p);
    niff_free(f);
}

/* An Obj of OBJ_TYPE_BILLBOARD faces the scene's first camera: the
 * SceneList's first camera link (camera 1 here), else CamList entry 0.
 * Camera 1: eye Obj at (0, 0, −10), look-at Obj at the origin, up Obj at
 * (0, 1, 0), an up direction as creators 2 and 3 write it: Z = (0, 0, −1),
 * X = up × Z = (−1, 0, 0), Y = (0, 1, 0). Without any camera: a warning,
 * and the Obj keeps its rotation. */
static void test_billboard_camera(void)
{
    static niff_cam cam[2];
    static uint32_t link[1] = {1};
    niff_file *f = new_file();
    uint32_t bb = add_obj(f, "billboard", NIFF_NONE, 0, 0, 0, 0);
    uint32_t eye0 = add_obj(f, "eye0", NIFF_NONE, 10, 0, 0, 0);
    uint32_t up0 = add_obj(f, "up0", NIFF_NONE, 10, 0, 1, 0);
    uint32_t eye1 = add_obj(f, "eye1", NIFF_NONE, 0, 0, -10, 0);
    uint32_t at = add_obj(f, "at", NIFF_NONE, 0, 0, 0, 0);
    uint32_t up1 = add_obj(f, "up1", NIFF_NONE, 0, 1, 0, 0);
    f->obj_list.obj[bb].obj_type = 2; /* OBJ_TYPE_BILLBOARD */
    niff_pose *p = pose_of(f, 0);
    CHECK_EQ_U32(p->warnings.diag_num, 1);
    CHECK_EQ_INT(p->warnings.diag[0].code, NIFF_E_REF_CAM);
    CHECK_STR(p->warnings.diag[0].path, "ObjList.obj[0]");
    CHECK_MAT(&p->world[bb], {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}});
    niff_pose_free(p);
    memset(cam, 0, sizeof cam);
    cam[0].cam_eye_obj = eye0, cam[0].cam_up_obj = up0, cam[0].cam_lookat_obj = at;
    cam[1].cam_eye_obj = eye1, cam[1].cam_up_obj = up1, cam[1].cam_lookat_obj = at;
    f->cam_list.cam = cam;
    f->cam_list.cam_num = 2;
    f->scene_list.scene_cam_link_index = link;
    f->scene_list.scene_cam_link_num = 1;
    p = pose_of(f, 0);
    CHECK_EQ_U32(p->warnings.diag_num, 0);
    CHECK_MAT(&p->world[bb], {{-1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, -1, 0}});
    niff_pose_free(p);
    /* camera 0, with the billboard moved to (0, 5, 0): its up Obj is the eye
     * + (0, 0, 1) (creator 5's way; (10, 0, 1) as a direction would lie
     * along the view), so up = (0, 0, 1). Z = (10, −5, 0)/√125, X = up × Z =
     * (1, 2, 0)/√5, Y = Z × X = (0, 0, 1). */
    f->scene_list.scene_cam_link_num = 0;
    f->anim_list.anim_group[f->obj_list.obj[bb].obj_anim_link].anim[0].translate_y = 5;
    p = pose_of(f, 0);
    const double a = 1 / sqrt(5.0);
    CHECK_MAT(&p->world[bb], {{a, 0, 2 * a, 0}, {2 * a, 0, -a, 5}, {0, 1, 0, 0}});
    niff_pose_free(p);
    f->cam_list.cam = NULL;
    f->cam_list.cam_num = 0;
    f->scene_list.scene_cam_link_index = NULL;
    niff_free(f);
}

int main(void)
{
    RUN(test_position_orientation);
    RUN(test_direction);
    RUN(test_upvector_preferred_alone);
    RUN(test_scale_constraints);
    RUN(test_unique_against_classical);
    RUN(test_bad_constraints);
    RUN(test_billboard_lookat);
    RUN(test_billboard_camera);
    return test_summary();
}
