/* Tests for src/eval/compile*.c, copies.c and sweep.c (niff_envelope_compile / _evaluate):
 * exact results for models built in memory with the builder (FullWeighted
 * under a known transform, Weighted blends, MorphParts whose tables encode a
 * known function of the angle, for every table_num and both angle
 * conventions), WeightedParts whose per-node copies are one copy moved per
 * node (or not) against a double-precision reference, the parallel entry,
 * compile errors, and the real SDK file (skipped when ../shared is absent):
 * the CLI runs, and the per-node copies of each WeightedPart vertex agree in
 * world space wherever the animation is in the bind pose.
 *
 * main() runs every test once per kernel level this CPU runs, each with the
 * default options and with NIFF_EVAL_PER_NODE_COPIES: compile() below adds
 * the level and the flag to every compile. */
#define _POSIX_C_SOURCE 200809L /* popen */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eval/envelope.h"
#include "niff/build.h"
#include "niff/eval.h"
#include "niff/niff.h"
#include "test.h"

#define PI_D   3.14159265358979323846
#define RAD(d) ((float)((d) * (PI_D / 180.0)))
#define EPS    1e-5

/* ---------------------------------------------------------------- helpers */

static niff_file *new_file(void)
{
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    if (!f) {
        fprintf(stderr, "niff_new: %s\n", err.message);
        exit(2);
    }
    return f;
}

static uint32_t must(uint32_t v, const niff_error *err, int line)
{
    if (v == NIFF_NONE) {
        fprintf(stderr, "test_eval.c:%d: builder failed: %s: %s\n", line, err->path, err->message);
        exit(2);
    }
    return v;
}
#define MUST(call) must((call), &err, __LINE__)

static uint32_t cfg_simd;  /* the level under test */
static uint32_t cfg_flags; /* NIFF_EVAL_* added to every compile */

static niff_compiled_envelope *compile(const niff_file *f, uint32_t envelope,
                                       const niff_eval_opts *opts, niff_error *err)
{
    niff_eval_opts o;
    niff_compiled_envelope *env;
    if (opts)
        o = *opts;
    else
        memset(&o, 0, sizeof o);
    o.simd = cfg_simd;
    o.flags |= cfg_flags;
    env = niff_envelope_compile(f, envelope, &o, err);
    if (env) CHECK_EQ_U32(env->simd, cfg_simd);
    return env;
}

/* An Obj with T, R (degrees, XYZ order) and S. */
static uint32_t add_obj(niff_file *f, const char *name, uint32_t parent, float tx, float ty,
                        float tz, double rx, double ry, double rz, float s)
{
    niff_error err;
    niff_transform xf = {
        {tx, ty, tz}, {RAD(rx), RAD(ry), RAD(rz)}, {s, s, s}, NIFF_ANIM_ROT_ORDER_XYZ};
    return MUST(niff_add_obj(f, MUST(niff_add_name(f, name, &err)), parent, &xf, &err));
}

static niff_groups no_groups(void)
{
    niff_groups g = {NIFF_NONE, NIFF_NONE, NIFF_NONE, NIFF_NONE, NIFF_NONE, NIFF_NONE};
    return g;
}

/* Pose at time 0, compile, evaluate: the output buffer (caller frees). */
static float *evaluate(const niff_file *f, uint32_t envelope, const niff_eval_opts *opts,
                       niff_pose **pose_out, niff_compiled_envelope **env_out)
{
    niff_error err;
    niff_pose *pose = niff_pose_create(f, NULL, &err);
    niff_compiled_envelope *env;
    float *out;
    if (!pose) {
        fprintf(stderr, "niff_pose_create: %s\n", err.message);
        exit(2);
    }
    env = compile(f, envelope, opts, &err);
    if (!env) {
        fprintf(stderr, "niff_envelope_compile: %s: %s\n", err.path, err.message);
        exit(2);
    }
    out = malloc(niff_envelope_output_floats(env) * sizeof(float) + 1);
    if (!out) exit(2);
    niff_envelope_evaluate(env, pose->world, out);
    *pose_out = pose;
    *env_out = env;
    return out;
}

#define CHECK_XYZ(out, p, i, ex, ey, ez)            \
    do {                                            \
        CHECK_NEAR((out)[(p)->x + (i)], (ex), EPS); \
        CHECK_NEAR((out)[(p)->y + (i)], (ey), EPS); \
        CHECK_NEAR((out)[(p)->z + (i)], (ez), EPS); \
    } while (0)
#define CHECK_NXYZ(out, p, i, ex, ey, ez)            \
    do {                                             \
        CHECK_NEAR((out)[(p)->nx + (i)], (ex), EPS); \
        CHECK_NEAR((out)[(p)->ny + (i)], (ey), EPS); \
        CHECK_NEAR((out)[(p)->nz + (i)], (ez), EPS); \
    } while (0)

/* ------------------------------------------------------ FullWeightedPart */

/* One Obj at T = (1, 2, 3), R = 90° about Z, S = (2, 1, 1): positions are
 * M·v, normals the inverse-transpose, renormalised. */
static void test_full_weighted_rotation_translation(void)
{
    niff_error err;
    niff_file *f = new_file();
    niff_transform xf = {{1, 2, 3}, {0, 0, RAD(90)}, {2, 1, 1}, NIFF_ANIM_ROT_ORDER_XYZ};
    uint32_t obj =
        MUST(niff_add_obj(f, MUST(niff_add_name(f, "bone", &err)), NIFF_NONE, &xf, &err));
    static const niff_vtx vtx[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const float r = 0.70710678f;
    /* 4 normals for 3 vertices: normals are indexed on their own (R10) */
    const niff_vector nv[4] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {r, r, 0}};
    niff_groups g = no_groups();
    g.vtx_group_index = MUST(niff_add_vtx_group(f, 0, vtx, 3, &err));
    g.vtx_nv_group_index = MUST(niff_add_vtx_nv_group(f, nv, 4, &err));
    uint32_t env = MUST(niff_add_envelope(f, 0, &err));
    MUST(niff_add_full_weighted_part(f, env, 0, NIFF_TAG_OBJ_LIST, obj, &g, &err));

    niff_pose *pose;
    niff_compiled_envelope *ce;
    float *out = evaluate(f, env, NULL, &pose, &ce);
    const niff_eval_part *p = niff_envelope_part(ce, NIFF_TAG_FULL_WEIGHTED_PART, 0);
    CHECK(p != NULL);
    CHECK_EQ_U32(ce->part_num, 1);
    CHECK_EQ_U32(p->vtx_num, 3);
    CHECK_EQ_U32(p->nv_num, 4);
    CHECK_EQ_U32(p->node_num, 1);
    CHECK_EQ_U32(p->node[0], obj);
    /* Rz(90)·diag(2,1,1): x -> (0, 2, 0), y -> (-1, 0, 0), z -> z */
    CHECK_XYZ(out, p, 0, 1, 4, 3);
    CHECK_XYZ(out, p, 1, 0, 2, 3);
    CHECK_XYZ(out, p, 2, 1, 2, 4);
    /* normal matrix Rz(90)·diag(1/2,1,1), renormalised */
    CHECK_NXYZ(out, p, 0, 0, 1, 0);
    CHECK_NXYZ(out, p, 1, -1, 0, 0);
    CHECK_NXYZ(out, p, 2, 0, 0, 1);
    /* (1,1,0) -> (0.5,1,0) -> normalised (1,2,0)/sqrt5 -> Rz(90): (-2,1,0)/sqrt5 */
    CHECK_NXYZ(out, p, 3, -2.0 / sqrt(5.0), 1.0 / sqrt(5.0), 0);
    /* the output arrays are 64-byte aligned relative to the buffer */
    CHECK_EQ_U64(p->x % 16, 0);
    CHECK_EQ_U64(p->nz % 16, 0);
    free(out);
    niff_envelope_free(ce);
    niff_pose_free(pose);
    niff_free(f);
}

/* An empty FullWeightedPart (no VtxGroup) as in real files. */
static void test_full_weighted_empty(void)
{
    niff_error err;
    niff_file *f = new_file();
    uint32_t obj = add_obj(f, "a", NIFF_NONE, 0, 0, 0, 0, 0, 0, 1);
    niff_groups g = no_groups();
    uint32_t env = MUST(niff_add_envelope(f, 0, &err));
    MUST(niff_add_full_weighted_part(f, env, 0, NIFF_TAG_OBJ_LIST, obj, &g, &err));
    niff_pose *pose;
    niff_compiled_envelope *ce;
    float *out = evaluate(f, env, NULL, &pose, &ce);
    CHECK_EQ_U32(ce->part[0].vtx_num, 0);
    CHECK_EQ_U32(ce->part[0].nv_num, 0);
    free(out);
    niff_envelope_free(ce);
    niff_pose_free(pose);
    niff_free(f);
}

/* ------------------------------------------------------------ WeightedPart */

/* Two nodes: A at the origin, unrotated; B at (0, 0, 2) turned 90° about Z.
 * Every vertex is stored as (1, 0, 0) with normal (1, 0, 0) in both nodes'
 * spaces, so A's copy is at (1, 0, 0) and B's at (0, 1, 2). Vertex 0 is a
 * 50/50 blend, vertex 1 25/75, vertex 2 100/0. */
static niff_file *two_node_blend(uint32_t nv_num)
{
    niff_error err;
    niff_file *f = new_file();
    uint32_t a = add_obj(f, "A", NIFF_NONE, 0, 0, 0, 0, 0, 0, 1);
    uint32_t b = add_obj(f, "B", NIFF_NONE, 0, 0, 2, 0, 0, 90, 1);
    static const niff_vtx vtx[3] = {{1, 0, 0}, {1, 0, 0}, {1, 0, 0}};
    static const niff_vector nv[4] = {{1, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 0, 0}};
    static const float wa[3] = {50, 25, 100}, wb[3] = {50, 75, 0};
    static const niff_color red = {1, 0, 0, 1};
    niff_weighted_node node[2];
    uint32_t env = MUST(niff_add_envelope(f, 0, &err));
    for (int j = 0; j < 2; j++) {
        niff_weighted_node n = {NIFF_TAG_OBJ_LIST, j == 0 ? a : b,
                                MUST(niff_add_weight_group(f, 0, j == 0 ? wa : wb, 3, &err)),
                                MUST(niff_add_vtx_group(f, 0, vtx, 3, &err)),
                                MUST(niff_add_vtx_nv_group(f, nv, nv_num, &err)), NIFF_NONE,
                                /* R11: only node 1 has vertex colours */
                                MUST(niff_add_vtx_color_group(f, &red, j == 1 ? 1u : 0u, &err)),
                                NIFF_NONE};
        node[j] = n;
    }
    MUST(niff_add_weighted_part(f, env, 0, NIFF_NONE, node, 2, &err));
    return f;
}

static void test_weighted_blends(void)
{
    niff_file *f = two_node_blend(3);
    niff_pose *pose;
    niff_compiled_envelope *ce;
    float *out = evaluate(f, 0, NULL, &pose, &ce);
    const niff_eval_part *p = niff_envelope_part(ce, NIFF_TAG_WEIGHTED_PART, 0);
    const double n25 = 1.0 / sqrt(0.25 * 0.25 + 0.75 * 0.75);
    CHECK(p != NULL);
    CHECK_EQ_U32(p->vtx_num, 3);
    CHECK_EQ_U32(p->nv_num, 3);
    CHECK_EQ_U32(p->node_num, 2);
    CHECK_XYZ(out, p, 0, 0.5, 0.5, 1.0);
    CHECK_XYZ(out, p, 1, 0.25, 0.75, 1.5);
    CHECK_XYZ(out, p, 2, 1.0, 0.0, 0.0);
    CHECK_NXYZ(out, p, 0, sqrt(0.5), sqrt(0.5), 0);
    CHECK_NXYZ(out, p, 1, 0.25 * n25, 0.75 * n25, 0);
    CHECK_NXYZ(out, p, 2, 1, 0, 0);
    /* R11: the colours come from the one non-empty per-node group */
    CHECK_EQ_U32(
        niff_weighted_part_vtx_color_group(f, &f->envelope_list.envelope[0].weighted_part[0]),
        f->envelope_list.envelope[0].weighted_part[0].weight_vtx_color_group_index[1]);
    free(out);
    niff_envelope_free(ce);
    niff_pose_free(pose);
    niff_free(f);
}

/* The same under a pose override (B turned to 180° about Z) and with other
 * matrices passed straight to evaluate. */
static void test_weighted_override_and_matrices(void)
{
    niff_file *f = two_node_blend(3);
    niff_error err;
    niff_pose *pose = niff_pose_create(f, NULL, &err);
    niff_compiled_envelope *ce = compile(f, 0, NULL, &err);
    float *out = malloc(niff_envelope_output_floats(ce) * sizeof(float));
    const float r180[3] = {0, 0, RAD(180)};
    const niff_eval_part *p = &ce->part[0];
    niff_pose_set_rotate(pose, 1, r180);
    niff_pose_update(pose);
    niff_envelope_evaluate(ce, pose->world, out);
    /* B's copy at (-1, 0, 2) */
    CHECK_XYZ(out, p, 0, 0.0, 0.0, 1.0);
    CHECK_XYZ(out, p, 1, 0.25 - 0.75, 0.0, 1.5);
    /* identity matrices: every copy at (1, 0, 0) */
    niff_mat34 id[2];
    memset(id, 0, sizeof id);
    for (int j = 0; j < 2; j++)
        for (int k = 0; k < 3; k++) id[j].m[k][k] = 1.0f;
    niff_envelope_evaluate(ce, id, out);
    CHECK_XYZ(out, p, 0, 1, 0, 0);
    CHECK_XYZ(out, p, 1, 1, 0, 0);
    free(out);
    niff_envelope_free(ce);
    niff_pose_free(pose);
    niff_free(f);
}

/* R10 in a WeightedPart: 4 normals for 3 vertices. Normal k takes the
 * weights of the vertex an EnvelopeTri corner pairs it with (normal 3 with
 * vertex 1 here), else of vertex k. */
static void test_weighted_normals_not_aligned(void)
{
    niff_error err;
    niff_file *f = two_node_blend(4);
    niff_envelope_tri tri;
    memset(&tri, 0, sizeof tri);
    tri.kind_of_envelope_for_tri = NIFF_TAG_WEIGHTED_PART;
    tri.tri_nv_index = tri.tri_color_index = NIFF_NONE;
    for (int c = 0; c < 3; c++) {
        niff_envelope_vtx v = {
            NIFF_TAG_WEIGHTED_PART, 0, (uint32_t)c, NIFF_NONE, (uint32_t)c, NIFF_NONE, (uint32_t)c};
        tri.envelope_vtx[c] = v;
    }
    tri.envelope_vtx[1].vtx_nv_index = 3;
    MUST(niff_add_envelope_tri(f, 0, &tri, &err));
    niff_pose *pose;
    niff_compiled_envelope *ce;
    float *out = evaluate(f, 0, NULL, &pose, &ce);
    const niff_eval_part *p = &ce->part[0];
    const double n25 = 1.0 / sqrt(0.25 * 0.25 + 0.75 * 0.75);
    CHECK_EQ_U32(p->nv_num, 4);
    CHECK_NXYZ(out, p, 0, sqrt(0.5), sqrt(0.5), 0);
    CHECK_NXYZ(out, p, 1, 0.25 * n25, 0.75 * n25, 0); /* no corner uses it: vertex 1 */
    CHECK_NXYZ(out, p, 2, 1, 0, 0);
    CHECK_NXYZ(out, p, 3, 0.25 * n25, 0.75 * n25, 0); /* paired with vertex 1 */
    CHECK_XYZ(out, p, 1, 0.25, 0.75, 1.5);
    free(out);
    niff_envelope_free(ce);
    niff_pose_free(pose);
    niff_free(f);
}

/* --------------------------------------------------------------- MorphPart */

/* The shape the tables encode, as a function of the table angle (degrees):
 * vertex 0 is linear in the angle (so linear interpolation reproduces it
 * between entries), vertex 1 lies on the unit circle (so it shows the
 * chord between neighbours). */
static void morph_shape(double deg, int v, double out[3])
{
    if (v == 0) {
        out[0] = deg / 180.0;
        out[1] = 2.0 - deg / 90.0;
        out[2] = 0.5;
    } else {
        out[0] = cos(deg * PI_D / 180.0);
        out[1] = sin(deg * PI_D / 180.0);
        out[2] = -1.0;
    }
}

/* node0 "upper" at T0 = (10, 20, 30) turned 90° about X; node1 "lower", its
 * child, turned phi about Z. The world X axes differ by phi (axis-dot
 * angle phi, interior 180 - phi). Table entry t holds morph_shape(t·step). */
static niff_file *morph_model(uint32_t table_num)
{
    niff_error err;
    niff_file *f = new_file();
    uint32_t upper = add_obj(f, "upper", NIFF_NONE, 10, 20, 30, 90, 0, 0, 1);
    uint32_t lower = add_obj(f, "lower", upper, 3, 0, 0, 0, 0, 0, 1);
    niff_morph_table table[65];
    uint32_t env = MUST(niff_add_envelope(f, 0, &err));
    for (uint32_t t = 0; t < table_num; t++) {
        niff_vtx vtx[2];
        niff_vector nv[2];
        double deg = t * 180.0 / (table_num - 1), p[3];
        for (int v = 0; v < 2; v++) {
            morph_shape(deg, v, p);
            vtx[v].x_coordinate = (float)p[0];
            vtx[v].y_coordinate = (float)p[1];
            vtx[v].z_coordinate = (float)p[2];
        }
        /* normal 0 turns with the angle in the XY plane, normal 1 stays +Z */
        nv[0].x_vector = (float)cos(deg * PI_D / 180.0);
        nv[0].y_vector = (float)sin(deg * PI_D / 180.0);
        nv[0].z_vector = 0.0f;
        nv[1].x_vector = 0.0f, nv[1].y_vector = 0.0f, nv[1].z_vector = 1.0f;
        niff_morph_table e = {MUST(niff_add_vtx_group(f, 0, vtx, 2, &err)),
                              MUST(niff_add_vtx_nv_group(f, nv, 2, &err)), NIFF_NONE, NIFF_NONE,
                              NIFF_NONE};
        table[t] = e;
    }
    MUST(niff_add_morph_part(f, env, 0, NIFF_TAG_OBJ_LIST, upper, NIFF_TAG_OBJ_LIST, lower,
                             NIFF_NONE, table, table_num, &err));
    return f;
}

/* Expected world position of vertex v for table angle theta (degrees):
 * the tables blended as the evaluator must, then node0's matrix
 * T0 · Rx(90): (x, y, z) -> (x + 10, -z + 20, y + 30). */
static void morph_expect(uint32_t table_num, double theta, int nearest, int v, double out[3])
{
    double step = 180.0 / (table_num - 1), f = theta / step, a[3], b[3];
    double i0 = floor(f + 1e-9), frac;
    if (nearest) {
        i0 = floor(f + 0.5);
        frac = 0.0;
    } else {
        if (i0 >= table_num - 1) i0 = table_num - 1;
        frac = f - i0;
        if (frac < 0) frac = 0;
    }
    morph_shape(i0 * step, v, a);
    morph_shape((i0 + 1 < table_num ? i0 + 1 : i0) * step, v, b);
    double p[3] = {a[0] + (b[0] - a[0]) * frac, a[1] + (b[1] - a[1]) * frac,
                   a[2] + (b[2] - a[2]) * frac};
    out[0] = p[0] + 10.0;
    out[1] = -p[2] + 20.0;
    out[2] = p[1] + 30.0;
}

static void morph_check(uint32_t table_num, int interior, int nearest, double phi)
{
    niff_file *f = morph_model(table_num);
    niff_error err;
    niff_eval_opts opts = {
        .morph_angle = interior ? NIFF_MORPH_ANGLE_INTERIOR : NIFF_MORPH_ANGLE_AXIS_DOT,
        .morph_interp = nearest ? NIFF_MORPH_INTERP_NEAREST : NIFF_MORPH_INTERP_LINEAR};
    niff_pose *pose = niff_pose_create(f, NULL, &err);
    niff_compiled_envelope *ce = compile(f, 0, &opts, &err);
    float *out, r[3] = {0, 0, RAD(phi)};
    double theta = interior ? 180.0 - phi : phi, e[3];
    CHECK(pose != NULL && ce != NULL);
    if (!pose || !ce) return;
    out = malloc(niff_envelope_output_floats(ce) * sizeof(float));
    niff_pose_set_rotate(pose, 1, r);
    niff_pose_update(pose);
    niff_envelope_evaluate(ce, pose->world, out);
    const niff_eval_part *p = niff_envelope_part(ce, NIFF_TAG_MORPH_PART, 0);
    CHECK_NEAR(out[p->angle], theta, 1e-3);
    for (int v = 0; v < 2; v++) {
        morph_expect(table_num, theta, nearest, v, e);
        if (fabs(out[p->x + v] - e[0]) > EPS || fabs(out[p->y + v] - e[1]) > EPS ||
            fabs(out[p->z + v] - e[2]) > EPS)
            TEST_FAIL_("table_num %u %s %s phi %.4f vertex %d: got (%.7f %.7f %.7f) want (%.7f "
                       "%.7f %.7f)",
                       (unsigned)table_num, interior ? "interior" : "axis-dot",
                       nearest ? "nearest" : "linear", phi, v, out[p->x + v], out[p->y + v],
                       out[p->z + v], e[0], e[1], e[2]);
    }
    /* normal 1 is +Z in node0's space in every entry: Rx(90) makes it -Y */
    CHECK_NXYZ(out, p, 1, 0, -1, 0);
    free(out);
    niff_envelope_free(ce);
    niff_pose_free(pose);
    niff_free(f);
}

/* At 0° and 180°, on every table angle and between them (a third and a
 * half of a step past it), for each table_num, both conventions, linear;
 * nearest at a few points. */
static void test_morph_tables(void)
{
    static const uint32_t nums[4] = {9, 17, 33, 65};
    for (int n = 0; n < 4; n++) {
        uint32_t tn = nums[n];
        double step = 180.0 / (tn - 1);
        for (int interior = 0; interior < 2; interior++) {
            morph_check(tn, interior, 0, 0.0);
            morph_check(tn, interior, 0, 180.0);
            for (uint32_t t = 0; t < tn; t++) {
                morph_check(tn, interior, 0, t * step);
                if (t + 1 < tn) {
                    morph_check(tn, interior, 0, (t + 1.0 / 3.0) * step);
                    morph_check(tn, interior, 0, (t + 0.5) * step);
                }
            }
            morph_check(tn, interior, 1, 0.0);
            morph_check(tn, interior, 1, 180.0);
            morph_check(tn, interior, 1, 2.3 * step);
            morph_check(tn, interior, 1, 2.7 * step);
        }
    }
}

/* The blend between entries of the circle vertex is the chord, so linear
 * and nearest differ there; at an entry they agree. Spot values for 9. */
static void test_morph_spot_values(void)
{
    niff_file *f = morph_model(9);
    niff_error err;
    niff_pose *pose = niff_pose_create(f, NULL, &err);
    niff_compiled_envelope *ce = compile(f, 0, NULL, &err);
    float *out = malloc(niff_envelope_output_floats(ce) * sizeof(float));
    float r[3] = {0, 0, RAD(11.25)}; /* half-way between entries 0 and 1 */
    const niff_eval_part *p = &ce->part[0];
    niff_pose_set_rotate(pose, 1, r);
    niff_pose_update(pose);
    niff_envelope_evaluate(ce, pose->world, out);
    /* vertex 1: ((1 + cos 22.5)/2, sin 22.5 / 2, -1) in node0 space */
    CHECK_NEAR(out[p->x + 1], 10.0 + (1.0 + cos(PI_D / 8)) / 2, EPS);
    CHECK_NEAR(out[p->y + 1], 21.0, EPS);
    CHECK_NEAR(out[p->z + 1], 30.0 + sin(PI_D / 8) / 2, EPS);
    /* normal 0: the blend of (1,0,0) and (cos 22.5, sin 22.5, 0), renormalised: 11.25° */
    CHECK_NXYZ(out, p, 0, cos(PI_D / 16), 0, sin(PI_D / 16));
    free(out);
    niff_envelope_free(ce);
    niff_pose_free(pose);
    niff_free(f);
}

/* ------------------------------------------------------------------ errors */

static void test_compile_errors(void)
{
    niff_error err;
    niff_file *f = two_node_blend(3);
    niff_weighted_part *wp = &f->envelope_list.envelope[0].weighted_part[0];
    CHECK(compile(f, 1, NULL, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_REF_ENVELOPE);

    wp->affected_node_index[1] = 99;
    CHECK(compile(f, 0, NULL, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_REF_OBJ);
    CHECK_STR(err.path, "EnvelopeList.envelope[0].weighted_part[0].affected_node_index[1]");
    wp->affected_node_index[1] = 1;

    wp->kind_of_affected_node[1] = NIFF_TAG_VTX_LIST;
    CHECK(compile(f, 0, NULL, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_KIND);
    wp->kind_of_affected_node[1] = NIFF_TAG_OBJ_LIST;

    uint32_t saved = wp->weight_vtx_group_index[1];
    wp->weight_vtx_group_index[1] = 12345;
    CHECK(compile(f, 0, NULL, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_REF_VTX_GROUP);
    CHECK_STR(err.path, "EnvelopeList.envelope[0].weighted_part[0].weight_vtx_group_index[1]");
    wp->weight_vtx_group_index[1] = saved;

    /* node 1's VtxNvGroup shorter than node 0's */
    static const niff_vector one[1] = {{0, 0, 1}};
    saved = wp->weight_vtx_nv_group_index[1];
    wp->weight_vtx_nv_group_index[1] = MUST(niff_add_vtx_nv_group(f, one, 1, &err));
    CHECK(compile(f, 0, NULL, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_WP_VTX_NV_ALIGN);
    wp->weight_vtx_nv_group_index[1] = saved;

    wp->kind_of_affected_node[0] = NIFF_NONE;
    wp->affected_node_index[0] = NIFF_NONE;
    CHECK(compile(f, 0, NULL, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_EXTERNAL);
    niff_free(f);

    f = morph_model(9);
    f->envelope_list.envelope[0].morph_part[0].table_num = 8;
    CHECK(compile(f, 0, NULL, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_TABLE_NUM);
    f->envelope_list.envelope[0].morph_part[0].table_num = 9;
    f->envelope_list.envelope[0].morph_part[0].morph_vtx_group_index[3] = 0; /* 2 vtx */
    niff_envelope_free(compile(f, 0, NULL, &err));                           /* same length: fine */
    static const niff_vtx three[3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    f->envelope_list.envelope[0].morph_part[0].morph_vtx_group_index[3] =
        MUST(niff_add_vtx_group(f, 0, three, 3, &err));
    CHECK(compile(f, 0, NULL, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_MORPH_ALIGN);
    CHECK_STR(err.path, "EnvelopeList.envelope[0].morph_part[0].morph_vtx_group_index[3]");
    niff_free(f);
}

/* ------------------------------------------------------------- real file */

#define ANIMAL NIFF_SHARED_DIR "/real/env_animal.niff"

static niff_file *read_animal(void)
{
    niff_error err;
    FILE *probe = fopen(ANIMAL, "rb");
    if (!probe) return NULL;
    fclose(probe);
    niff_file *f = niff_read_file(ANIMAL, NULL, &err);
    if (!f) TEST_FAIL_("reading %s: %s", ANIMAL, err.message);
    return f;
}

/* Distances between the world positions of the per-node copies of every
 * WeightedPart vertex: over all pairs of copies, and over pairs whose both
 * weights are non-zero (the copies the blend mixes). */
typedef struct closeness {
    double max_all, mean_all, max_w, mean_w;
} closeness;

static closeness copies_closeness(const niff_file *f, const niff_pose *pose)
{
    closeness c = {0, 0, 0, 0};
    unsigned long n_all = 0, n_w = 0;
    const niff_envelope *e = &f->envelope_list.envelope[0];
    for (uint32_t k = 0; k < e->weighted_part_num; k++) {
        const niff_weighted_part *wp = &e->weighted_part[k];
        uint32_t vn = f->vtx_list.vtx_group[wp->weight_vtx_group_index[0]].vtx_num;
        for (uint32_t i = 0; i < vn; i++) {
            double p[32][3];
            float w[32];
            uint32_t nodes = wp->affected_node_num < 32 ? wp->affected_node_num : 32;
            for (uint32_t j = 0; j < nodes; j++) {
                const niff_vtx *v = &f->vtx_list.vtx_group[wp->weight_vtx_group_index[j]].vtx[i];
                const niff_mat34 *m = &pose->world[niff_node_id(f, wp->kind_of_affected_node[j],
                                                                wp->affected_node_index[j])];
                for (int r = 0; r < 3; r++)
                    p[j][r] = m->m[r][0] * v->x_coordinate + m->m[r][1] * v->y_coordinate +
                              m->m[r][2] * v->z_coordinate + m->m[r][3];
                w[j] = f->weight_list.weight_group[wp->weight_group_index[j]].weight[i];
            }
            for (uint32_t a = 0; a < nodes; a++)
                for (uint32_t b = a + 1; b < nodes; b++) {
                    double d = sqrt((p[a][0] - p[b][0]) * (p[a][0] - p[b][0]) +
                                    (p[a][1] - p[b][1]) * (p[a][1] - p[b][1]) +
                                    (p[a][2] - p[b][2]) * (p[a][2] - p[b][2]));
                    if (d > c.max_all) c.max_all = d;
                    c.mean_all += d, n_all++;
                    if (w[a] > 0 && w[b] > 0) {
                        if (d > c.max_w) c.max_w = d;
                        c.mean_w += d, n_w++;
                    }
                }
        }
    }
    if (n_all) c.mean_all /= (double)n_all;
    if (n_w) c.mean_w /= (double)n_w;
    return c;
}

/* env_animal is a hopping animal: at frame 0 (the file's own pose) it
 * crouches, with the leg bent by the IK chain; during the jump (frames
 * 9-30) the leg is stretched straight, which is the pose the skin was bound
 * in. So the copies agree during the jump (this checks the node transforms,
 * the hierarchy, and the IK: solving the chain for the Effector's world
 * translation), and are legitimately apart at frame 0. Both are printed. */
static void test_animal_weighted_copies(void)
{
    niff_file *f = read_animal();
    niff_error err;
    if (!f) SKIP_SHARED("../shared/real/env_animal.niff is absent");
    niff_pose *pose = niff_pose_create(f, NULL, &err);
    CHECK(pose != NULL);
    if (!pose) {
        niff_free(f);
        return;
    }
    CHECK_EQ_U32(pose->warnings.diag_num, 0);
    closeness c0 = copies_closeness(f, pose);
    printf("env_animal frame 0 (crouch): copies max %.6f mean %.6f; weighted pairs max %.6f mean "
           "%.6f\n",
           c0.max_all, c0.mean_all, c0.max_w, c0.mean_w);
    double worst_all = 0, worst_w = 0;
    for (int t = 9; t <= 30; t++) {
        niff_pose_set_time(pose, (float)t);
        niff_pose_update(pose);
        closeness c = copies_closeness(f, pose);
        if (c.max_all > worst_all) worst_all = c.max_all;
        if (c.max_w > worst_w) worst_w = c.max_w;
        if (t == 19)
            printf("env_animal frame 19 (leg straight): copies max %.6f mean %.6f; weighted pairs "
                   "max %.6f mean %.6f\n",
                   c.max_all, c.mean_all, c.max_w, c.mean_w);
    }
    printf("env_animal frames 9-30: worst copies max %.6f, weighted pairs %.6f\n", worst_all,
           worst_w);
    /* the model is about 20 units tall */
    CHECK(worst_all < 0.11);
    CHECK(worst_w < 0.012);
    /* without IK the chain stays in its static crouch and the copies split */
    niff_pose_opts no_ik = {.flags = NIFF_POSE_NO_IK};
    niff_pose *fwd = niff_pose_create(f, &no_ik, &err);
    niff_pose_set_time(fwd, 19.0f);
    niff_pose_update(fwd);
    closeness cf = copies_closeness(f, fwd);
    CHECK(cf.max_w > 1.0);
    niff_pose_free(fwd);
    niff_pose_free(pose);
    niff_free(f);
}

/* The foot (foot_null1, under the Effector) carries keyed rotations that
 * cancel the chain's rotation, so with the chain solved its world rotation
 * is the identity at every frame: an independent check of the IK. */
static void test_animal_foot_stays_level(void)
{
    niff_file *f = read_animal();
    niff_error err;
    if (!f) SKIP_SHARED("../shared/real/env_animal.niff is absent");
    niff_pose *pose = niff_pose_create(f, NULL, &err);
    uint32_t foot = niff_node_find(f, "foot_null1");
    double worst = 0;
    CHECK(foot != NIFF_NONE);
    for (int t = 0; t <= 59; t++) {
        niff_pose_set_time(pose, (float)t);
        niff_pose_update(pose);
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++) {
                double d = fabs(pose->world[foot].m[r][c] - (r == c ? 1.0 : 0.0));
                if (d > worst) worst = d;
            }
    }
    printf("env_animal foot_null1 world rotation: largest deviation from identity over frames "
           "0-59: %.6f\n",
           worst);
    CHECK(worst < 0.01);
    niff_pose_free(pose);
    niff_free(f);
}

/* The whole envelope evaluates; the WeightedPart result lies among its
 * copies; the FullWeightedPart bound to the foot sits below the foot. */
static void test_animal_evaluate(void)
{
    niff_file *f = read_animal();
    niff_error err;
    if (!f) SKIP_SHARED("../shared/real/env_animal.niff is absent");
    niff_pose *pose = niff_pose_create(f, NULL, &err);
    niff_compiled_envelope *ce = compile(f, 0, NULL, &err);
    CHECK(ce != NULL);
    if (!ce) {
        niff_pose_free(pose);
        niff_free(f);
        return;
    }
    CHECK_EQ_U32(ce->full_weighted_part_num, 4);
    CHECK_EQ_U32(ce->weighted_part_num, 1);
    CHECK_EQ_U32(ce->part[4].vtx_num, 19);
    CHECK_EQ_U32(ce->part[4].node_num, 4);
    float *out = malloc(niff_envelope_output_floats(ce) * sizeof(float));
    niff_envelope_evaluate(ce, pose->world, out);
    const niff_eval_part *foot = &ce->part[3];
    for (uint32_t i = 0; i < foot->vtx_num; i++)
        CHECK(out[foot->y + i] < -4.0f + 0.01f); /* the foot null is at y = -4 */
    /* normals are unit length */
    for (uint32_t k = 0; k < ce->part_num; k++)
        for (uint32_t i = 0; i < ce->part[k].nv_num; i++) {
            const niff_eval_part *p = &ce->part[k];
            double l = sqrt(out[p->nx + i] * out[p->nx + i] + out[p->ny + i] * out[p->ny + i] +
                            out[p->nz + i] * out[p->nz + i]);
            CHECK_NEAR(l, 1.0, 1e-5);
        }
    free(out);
    niff_envelope_free(ce);
    niff_pose_free(pose);
    niff_free(f);
}

/* The results of every part of ce in a and b are the same bits. */
static void check_same_results(const niff_compiled_envelope *ce, const float *a, const float *b)
{
    for (uint32_t k = 0; k < ce->part_num; k++) {
        const niff_eval_part *p = &ce->part[k];
        CHECK_MEM(a + p->x, b + p->x, p->vtx_num * sizeof(float));
        CHECK_MEM(a + p->y, b + p->y, p->vtx_num * sizeof(float));
        CHECK_MEM(a + p->z, b + p->z, p->vtx_num * sizeof(float));
        CHECK_MEM(a + p->nx, b + p->nx, p->nv_num * sizeof(float));
        CHECK_MEM(a + p->ny, b + p->ny, p->nv_num * sizeof(float));
        CHECK_MEM(a + p->nz, b + p->nz, p->nv_num * sizeof(float));
    }
}

/* A buffer evaluated frame after frame keeps the normal matrices of the
 * nodes that did not move (sweep.c): its results are those of a fresh
 * buffer, bit for bit, also when another envelope (kirikobu's, another
 * layout) used the buffer in between, or a node's matrix is changed by hand. */
static void test_kept_normal_matrices(void)
{
    niff_file *f = read_animal(), *g;
    niff_error err;
    if (!f) SKIP_SHARED("../shared/real/env_animal.niff is absent");
    g = niff_read_file(NIFF_SHARED_DIR "/real/kirikobu.niff", NULL, &err);
    if (!g) {
        niff_free(f);
        SKIP_SHARED("../shared/real/kirikobu.niff is absent");
    }
    niff_pose *pose = niff_pose_create(f, NULL, &err), *gpose = niff_pose_create(g, NULL, &err);
    niff_compiled_envelope *ce = compile(f, 0, NULL, &err), *ge = compile(g, 0, NULL, &err);
    CHECK(pose && gpose && ce && ge);
    if (pose && gpose && ce && ge) {
        size_t floats = niff_envelope_output_floats(ce);
        if (niff_envelope_output_floats(ge) > floats) floats = niff_envelope_output_floats(ge);
        float *kept = calloc(floats, sizeof(float)), *fresh = malloc(floats * sizeof(float));
        niff_mat34 *world = malloc(ce->node_num * sizeof *world);
        for (int step = 0; step < 40; step++) {
            niff_pose_set_time(pose, 0.37f * (float)step);
            niff_pose_update(pose);
            memcpy(world, pose->world, ce->node_num * sizeof *world);
            if (step % 7 == 3) world[ce->part[0].node[0]].m[1][1] *= 1.5f; /* by hand */
            if (step % 5 == 4) {
                niff_pose_set_time(gpose, 0.37f * (float)step);
                niff_pose_update(gpose);
                niff_envelope_evaluate(ge, gpose->world, kept);
            }
            memset(fresh, 0xff, floats * sizeof(float));
            niff_envelope_evaluate(ce, world, fresh);
            niff_envelope_evaluate(ce, world, kept);
            check_same_results(ce, fresh, kept);
        }
        /* the working space is evaluate's: a slot whose matrix is the world
         * matrix is trusted while the stamp after the slots holds, and
         * recomputed once it does not */
        const struct niffi_compiled_envelope *in = ce->internal_;
        niffi_skin_mat *slot = (niffi_skin_mat *)(void *)(kept + in->mat_at);
        uint32_t *stamp =
            (uint32_t *)(void *)(kept + in->mat_at + in->mat_num * NIFFI_SKIN_MAT_FLOATS);
        uint32_t node = in->mat_node[0];
        slot[0].n.m[0][0] += 1.0f;
        niff_envelope_evaluate(ce, world, kept);
        int differs = 0;
        for (uint32_t k = 0; k < ce->part_num; k++)
            if (ce->part[k].node_num == 1 && ce->part[k].node[0] == node && ce->part[k].nv_num)
                differs |= memcmp(kept + ce->part[k].nx, fresh + ce->part[k].nx,
                                  ce->part[k].nv_num * sizeof(float)) != 0;
        CHECK(differs);
        slot[0].n.m[0][0] += 1.0f;
        stamp[0] ^= 1u;
        niff_envelope_evaluate(ce, world, kept);
        check_same_results(ce, fresh, kept);
        free(world);
        free(kept);
        free(fresh);
    }
    niff_envelope_free(ce);
    niff_envelope_free(ge);
    niff_pose_free(pose);
    niff_pose_free(gpose);
    niff_free(f);
    niff_free(g);
}

static void test_animal_cli_json(void)
{
    char cmd[2048], buf[256];
    FILE *probe = fopen(ANIMAL, "rb"), *p;
    size_t got;
    if (!probe) SKIP_SHARED("../shared/real/env_animal.niff is absent");
    fclose(probe);
    if (NIFF_CLI_PATH[0] == '\0') SKIP("the CLI is not built");
    snprintf(cmd, sizeof cmd, "%s \"%s\" pose \"%s\" --json", NIFF_EMULATOR, NIFF_CLI_PATH, ANIMAL);
    p = popen(cmd, "r");
    CHECK(p != NULL);
    if (!p) return;
    got = fread(buf, 1, sizeof buf - 1, p);
    buf[got] = '\0';
    while (fread(cmd, 1, sizeof cmd, p) > 0) {
    }
    CHECK_EQ_INT(pclose(p), 0);
    CHECK(strncmp(buf, "{\"file\":", 8) == 0);
    CHECK(strstr(buf, "\"nodes\":[{\"kind\":\"obj\",\"index\":0,\"name\":\"NIFF_Scene_Root\"") !=
          NULL);
}

/* ------------------------------------------------- one copy or per node */

static uint32_t lcg_state = 7u;
static double rnd(double lo, double hi) /* fixed-seed LCG, uniform in [lo, hi) */
{
    lcg_state = lcg_state * 1664525u + 1013904223u;
    return lo + (hi - lo) * (double)(lcg_state >> 8) * (1.0 / 16777216.0);
}

/* m = Rz(c)·Ry(b)·Rx(a)·diag(s) + t, in double; uniform: one scale, 2: no
 * scale (a rigid motion) */
static void rnd_affine(double m[3][4], int uniform)
{
    double a = rnd(-3, 3), b = rnd(-3, 3), c = rnd(-3, 3), s[3], r[3][3];
    double ca = cos(a), sa = sin(a), cb = cos(b), sb = sin(b), cc = cos(c), sc = sin(c);
    s[0] = uniform == 2 ? 1.0 : rnd(0.5, 2);
    s[1] = uniform ? s[0] : rnd(0.5, 2);
    s[2] = uniform ? s[0] : rnd(0.5, 2);
    r[0][0] = cc * cb, r[0][1] = cc * sb * sa - sc * ca, r[0][2] = cc * sb * ca + sc * sa;
    r[1][0] = sc * cb, r[1][1] = sc * sb * sa + cc * ca, r[1][2] = sc * sb * ca - cc * sa;
    r[2][0] = -sb, r[2][1] = cb * sa, r[2][2] = cb * ca;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) m[i][j] = r[i][j] * s[j];
        m[i][3] = rnd(-3, 3);
    }
}

/* The inverse-transpose of m's 3x3, in double. */
static void normal_matrix(double m[3][4], double n[3][3])
{
    double det;
    n[0][0] = m[1][1] * m[2][2] - m[1][2] * m[2][1];
    n[0][1] = m[1][2] * m[2][0] - m[1][0] * m[2][2];
    n[0][2] = m[1][0] * m[2][1] - m[1][1] * m[2][0];
    n[1][0] = m[0][2] * m[2][1] - m[0][1] * m[2][2];
    n[1][1] = m[0][0] * m[2][2] - m[0][2] * m[2][0];
    n[1][2] = m[0][1] * m[2][0] - m[0][0] * m[2][1];
    n[2][0] = m[0][1] * m[1][2] - m[0][2] * m[1][1];
    n[2][1] = m[0][2] * m[1][0] - m[0][0] * m[1][2];
    n[2][2] = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    det = m[0][0] * n[0][0] + m[0][1] * n[0][1] + m[0][2] * n[0][2];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) n[i][j] /= det;
}

/* A WeightedPart whose node j copy is T_j applied to one base copy (T_0 =
 * identity): transform 0 = every T_j the identity, 1 = similarities, 2 =
 * non-uniform scales (normals then are not a linear map of node 0's), 3 =
 * rigid motions;
 * noise is added to the copies of nodes 1.. With zero_weights node j >= 1
 * has weight 0 at the vertices i % (nodes + 1) == j, where its copy is
 * garbage. Normals index-aligned when `normals`. */
typedef struct copies_spec {
    uint32_t nodes, n;
    int normals, transform, zero_weights;
    double noise;
    int flat; /* every base vertex on the plane z = 1 (an affine map is then undetermined) */
} copies_spec;

#define MAX_NODES 12

static double copy_t[MAX_NODES][3][4]; /* the last copies_model's T_j */

static niff_file *copies_model(const copies_spec *cs)
{
    niff_error err;
    niff_file *f = new_file();
    uint32_t n = cs->n, env;
    niff_vtx *base = malloc(sizeof *base * n), *v = malloc(sizeof *v * n);
    niff_vector *nbase = malloc(sizeof *nbase * n), *nv = malloc(sizeof *nv * n);
    float *w = malloc(sizeof *w * n * MAX_NODES);
    niff_weighted_node node[MAX_NODES];
    if (!base || !v || !nbase || !nv || !w) exit(2);
    env = MUST(niff_add_envelope(f, 0, &err));
    for (uint32_t i = 0; i < n; i++) {
        double l, q[3];
        base[i].x_coordinate = (float)rnd(-3, 3);
        base[i].y_coordinate = (float)rnd(-3, 3);
        base[i].z_coordinate = cs->flat ? 1.0f : (float)rnd(-3, 3);
        do {
            for (int c = 0; c < 3; c++) q[c] = rnd(-1, 1);
            l = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
        } while (l < 0.1);
        nbase[i].x_vector = (float)(q[0] / l);
        nbase[i].y_vector = (float)(q[1] / l);
        nbase[i].z_vector = (float)(q[2] / l);
        double sum = 0;
        for (uint32_t j = 0; j < cs->nodes; j++) {
            int zero = cs->zero_weights && j > 0 && i % (cs->nodes + 1) == j;
            sum += w[j * n + i] = zero ? 0.0f : (float)rnd(0.05, 1);
        }
        for (uint32_t j = 0; j < cs->nodes; j++) w[j * n + i] = (float)(w[j * n + i] * 100.0 / sum);
    }
    for (uint32_t j = 0; j < cs->nodes; j++) {
        double t[3][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}}, tn[3][3];
        char name[16];
        snprintf(name, sizeof name, "n%u", (unsigned)j);
        uint32_t obj = add_obj(f, name, NIFF_NONE, 0, 0, 0, 0, 0, 0, 1);
        if (j > 0 && cs->transform)
            rnd_affine(t, cs->transform == 1 ? 1 : cs->transform == 3 ? 2 : 0);
        memcpy(copy_t[j], t, sizeof t);
        normal_matrix(t, tn);
        for (uint32_t i = 0; i < n; i++) {
            const double b[3] = {base[i].x_coordinate, base[i].y_coordinate, base[i].z_coordinate};
            const double nb[3] = {nbase[i].x_vector, nbase[i].y_vector, nbase[i].z_vector};
            double o[3], on[3], l;
            for (int r = 0; r < 3; r++) {
                o[r] = t[r][0] * b[0] + t[r][1] * b[1] + t[r][2] * b[2] + t[r][3];
                on[r] = tn[r][0] * nb[0] + tn[r][1] * nb[1] + tn[r][2] * nb[2];
                if (j > 0) o[r] += rnd(-cs->noise, cs->noise);
            }
            l = sqrt(on[0] * on[0] + on[1] * on[1] + on[2] * on[2]);
            for (int r = 0; r < 3; r++)
                on[r] = on[r] / l + (j > 0 ? rnd(-cs->noise, cs->noise) : 0);
            if (w[j * n + i] == 0.0f) o[0] = 1000, o[1] = -1000, o[2] = 7, on[0] = on[1] = 0;
            v[i].x_coordinate = (float)o[0], v[i].y_coordinate = (float)o[1];
            v[i].z_coordinate = (float)o[2];
            nv[i].x_vector = (float)on[0], nv[i].y_vector = (float)on[1];
            nv[i].z_vector = (float)on[2];
        }
        niff_weighted_node x = {NIFF_TAG_OBJ_LIST,
                                obj,
                                MUST(niff_add_weight_group(f, 0, w + j * n, n, &err)),
                                MUST(niff_add_vtx_group(f, 0, v, n, &err)),
                                cs->normals ? MUST(niff_add_vtx_nv_group(f, nv, n, &err))
                                            : NIFF_NONE,
                                NIFF_NONE,
                                NIFF_NONE,
                                NIFF_NONE};
        node[j] = x;
    }
    MUST(niff_add_weighted_part(f, env, 0, NIFF_NONE, node, cs->nodes, &err));
    free(base);
    free(v);
    free(nbase);
    free(nv);
    free(w);
    return f;
}

/* The node matrices of a pose of the last copies_model: node j gets
 * W·D_j·T_j⁻¹ for one random W (rotation, non-uniform scale, shift) and a
 * small D_j per node, so that every node takes its copy near one world
 * point, as in a skinned pose (copies far apart in world space make the
 * normals cancel, where float rounding in any evaluation grows). */
static niff_mat34 *pose_world(const niff_file *f, uint32_t copies)
{
    uint32_t nodes = niff_node_num(f);
    niff_mat34 *m = malloc(sizeof *m * (nodes ? nodes : 1));
    double w[3][4];
    if (!m) exit(2);
    rnd_affine(w, 0);
    for (uint32_t j = 0; j < nodes; j++) {
        double d[3][4], inv[3][4], n[3][3], wd[3][4];
        int jj = j < copies ? (int)j : 0;
        for (int r = 0; r < 3; r++) /* D_j: identity + 0.1 */
            for (int c = 0; c < 4; c++) d[r][c] = (r == c) + rnd(-0.1, 0.1);
        normal_matrix(copy_t[jj], n); /* T⁻¹ = [nᵀ | −nᵀ·t] */
        for (int r = 0; r < 3; r++) {
            for (int c = 0; c < 3; c++) inv[r][c] = n[c][r];
            inv[r][3] = -(n[0][r] * copy_t[jj][0][3] + n[1][r] * copy_t[jj][1][3] +
                          n[2][r] * copy_t[jj][2][3]);
        }
        for (int r = 0; r < 3; r++) /* W·D */
            for (int c = 0; c < 4; c++)
                wd[r][c] = w[r][0] * d[0][c] + w[r][1] * d[1][c] + w[r][2] * d[2][c] +
                           (c == 3 ? w[r][3] : 0.0);
        for (int r = 0; r < 3; r++) /* (W·D)·T⁻¹ */
            for (int c = 0; c < 4; c++)
                m[j].m[r][c] = (float)(wd[r][0] * inv[0][c] + wd[r][1] * inv[1][c] +
                                       wd[r][2] * inv[2][c] + (c == 3 ? wd[r][3] : 0.0));
    }
    return m;
}

/* The largest difference between evaluate's WeightedPart results and the
 * file's per-node copies evaluated in double: positions relative to the
 * part's largest coordinate, normals absolute. */
static void weighted_error(const niff_file *f, const niff_compiled_envelope *ce,
                           const niff_mat34 *world, const float *out, double *pos_err,
                           double *nrm_err)
{
    const niff_envelope *e = &f->envelope_list.envelope[ce->envelope_index];
    *pos_err = *nrm_err = 0;
    for (uint32_t k = 0; k < e->weighted_part_num; k++) {
        const niff_weighted_part *wp = &e->weighted_part[k];
        const niff_eval_part *p = niff_envelope_part(ce, NIFF_TAG_WEIGHTED_PART, k);
        double scale = 1, worst = 0;
        for (uint32_t i = 0; i < p->vtx_num; i++) {
            double q[3] = {0, 0, 0}, qn[3] = {0, 0, 0}, l;
            for (uint32_t j = 0; j < wp->affected_node_num; j++) {
                const niff_vtx *v = &f->vtx_list.vtx_group[wp->weight_vtx_group_index[j]].vtx[i];
                const niff_mat34 *m = &world[p->node[j]];
                double md[3][4], nm[3][3];
                double wt =
                    f->weight_list.weight_group[wp->weight_group_index[j]].weight[i] / 100.0;
                for (int r = 0; r < 3; r++)
                    for (int c = 0; c < 4; c++) md[r][c] = m->m[r][c];
                normal_matrix(md, nm);
                for (int r = 0; r < 3; r++)
                    q[r] += wt * (md[r][0] * v->x_coordinate + md[r][1] * v->y_coordinate +
                                  md[r][2] * v->z_coordinate + md[r][3]);
                if (p->nv_num) {
                    const niff_vector *n =
                        &f->vector_list.vtx_nv_group[wp->weight_vtx_nv_group_index[j]].vtx_nv[i];
                    for (int r = 0; r < 3; r++)
                        qn[r] += wt * (nm[r][0] * n->x_vector + nm[r][1] * n->y_vector +
                                       nm[r][2] * n->z_vector);
                }
            }
            for (int r = 0; r < 3; r++)
                if (fabs(q[r]) > scale) scale = fabs(q[r]);
            worst = fmax(worst, fabs(out[p->x + i] - q[0]));
            worst = fmax(worst, fabs(out[p->y + i] - q[1]));
            worst = fmax(worst, fabs(out[p->z + i] - q[2]));
            if (p->nv_num) {
                l = sqrt(qn[0] * qn[0] + qn[1] * qn[1] + qn[2] * qn[2]);
                *nrm_err = fmax(*nrm_err, fabs(out[p->nx + i] - qn[0] / l));
                *nrm_err = fmax(*nrm_err, fabs(out[p->ny + i] - qn[1] / l));
                *nrm_err = fmax(*nrm_err, fabs(out[p->nz + i] - qn[2] / l));
            }
        }
        *pos_err = fmax(*pos_err, worst / scale);
    }
}

/* Compiles and evaluates a copies_model with random matrices; checks the
 * path taken (one copy or not) and the results to 1e-6. */
static void copies_case(const copies_spec *cs, int want_one_copy, const char *what)
{
    niff_error err;
    niff_file *f = copies_model(cs);
    niff_compiled_envelope *ce = compile(f, 0, NULL, &err);
    niff_mat34 *world = pose_world(f, cs->nodes);
    double pe, ne;
    CHECK(ce != NULL);
    if (!ce) {
        niff_free(f);
        free(world);
        return;
    }
    float *out = malloc(niff_envelope_output_floats(ce) * sizeof(float));
    if (cfg_flags & NIFF_EVAL_PER_NODE_COPIES) want_one_copy = 0;
    if (((ce->part[0].flags & NIFF_EVAL_PART_ONE_COPY) != 0) != want_one_copy)
        TEST_FAIL_("%s: one copy %d, want %d", what, (int)(ce->part[0].flags & 1), want_one_copy);
    niff_envelope_evaluate(ce, world, out);
    weighted_error(f, ce, world, out, &pe, &ne);
    if (!(pe <= 1e-6 && ne <= 1e-6))
        TEST_FAIL_("%s: position error %.3g (relative), normal error %.3g", what, pe, ne);
    free(out);
    free(world);
    niff_envelope_free(ce);
    niff_free(f);
}

static void test_one_copy(void)
{
    lcg_state = 11;
    for (uint32_t nodes = 1; nodes <= 4; nodes++)
        for (int normals = 0; normals < 2; normals++) {
            copies_spec cs = {nodes, 2500, normals, 0, 0, 0.0, 0}; /* three units */
            copies_case(&cs, 1, "identical copies");
            cs.transform = 1;
            copies_case(&cs, 1, "similar copies");
            cs.zero_weights = 1;
            copies_case(&cs, 1, "similar copies, garbage where the weight is 0");
            cs.transform = 2, cs.zero_weights = 0;
            /* positions map affinely; normals do not map linearly */
            copies_case(&cs, nodes == 1 || !normals, "non-uniformly scaled copies");
            cs.transform = 1;
            cs.noise = 1e-3;
            copies_case(&cs, nodes == 1, "copies 1e-3 apart");
            cs.noise = 1e-7; /* below the tolerance (2^-22 of the size, 7e-7 here) */
            copies_case(&cs, 1, "copies 1e-7 apart");
            cs.noise = 0, cs.flat = 1; /* the rigid fit takes over */
            copies_case(&cs, nodes == 1, "similar copies of a flat part");
            cs.transform = 3;
            copies_case(&cs, 1, "rigidly moved copies of a flat part");
        }
    /* more than NIFFI_BLEND_COPY_MAX (8) nodes: one copy only if no
     * transform is needed */
    copies_spec big = {MAX_NODES, 300, 1, 1, 0, 0.0, 0};
    copies_case(&big, 0, "12 similar copies");
    big.transform = 0;
    copies_case(&big, 1, "12 identical copies");
}

/* The real files' WeightedParts are evaluated per node: env_animal's
 * position copies agree with an affine map to 1 ulp but its normals only to
 * 1.1e-6 (docs/decisions.md, "Consistent copies"). */
static void test_animal_copies_per_node(void)
{
    niff_file *f = read_animal();
    niff_error err;
    if (!f) SKIP("../shared/real/env_animal.niff absent");
    niff_compiled_envelope *ce = compile(f, 0, NULL, &err);
    CHECK(ce != NULL);
    if (ce) CHECK_EQ_U32(ce->part[4].flags, 0);
    niff_envelope_free(ce);
    niff_free(f);
}

/* ---------------------------------------------------------------- tasks */

/* A parallel_for that runs the tasks last to first, counting calls. */
static uint32_t ran;
static void backwards(void *user, uint32_t task_num, niff_task_fn task, void *task_ctx)
{
    CHECK(user == &ran);
    for (uint32_t i = task_num; i-- > 0;) task(task_ctx, i), ran++;
}

static void test_parallel(void)
{
    static const uint32_t tasks[] = {0, 1, 2, 3, 5, 64, 1000};
    niff_error err;
    copies_spec cs = {3, 5000, 1, 1, 0, 0.0, 0};
    niff_file *f = copies_model(&cs);
    niff_mat34 *world;
    /* more parts: a FullWeightedPart and a second envelope's worth */
    static const niff_vtx vtx[40] = {{1, 2, 3}, {4, 5, 6}};
    niff_groups g = no_groups();
    g.vtx_group_index = MUST(niff_add_vtx_group(f, 0, vtx, 40, &err));
    MUST(niff_add_full_weighted_part(f, 0, 0, NIFF_TAG_OBJ_LIST, 1, &g, &err));
    world = pose_world(f, cs.nodes);
    niff_compiled_envelope *ce = compile(f, 0, NULL, &err);
    CHECK(ce != NULL);
    if (!ce) return;
    size_t floats = niff_envelope_output_floats(ce);
    float *a = malloc(floats * sizeof(float)), *b = malloc(floats * sizeof(float));
    niff_envelope_evaluate(ce, world, a);
    for (size_t t = 0; t < sizeof tasks / sizeof tasks[0]; t++) {
        niff_eval_parallel par = {tasks[t], backwards, &ran};
        for (size_t i = 0; i < floats; i++) b[i] = -1.0f;
        ran = 0;
        niff_envelope_evaluate_parallel(ce, world, b, &par);
        CHECK_EQ_U32(ran, tasks[t] ? tasks[t] : 1);
        for (uint32_t k = 0; k < ce->part_num; k++) {
            const niff_eval_part *p = &ce->part[k];
            CHECK_MEM(a + p->x, b + p->x, p->vtx_num * sizeof(float));
            CHECK_MEM(a + p->z, b + p->z, p->vtx_num * sizeof(float));
            CHECK_MEM(a + p->ny, b + p->ny, p->nv_num * sizeof(float));
        }
    }
    /* no job system: the tasks run in the calling thread; no options at all */
    niff_eval_parallel serial = {4, NULL, NULL};
    memset(b, 0, floats * sizeof(float));
    niff_envelope_evaluate_parallel(ce, world, b, &serial);
    CHECK_MEM(a + ce->part[0].x, b + ce->part[0].x, ce->part[0].vtx_num * sizeof(float));
    memset(b, 0, floats * sizeof(float));
    niff_envelope_evaluate_parallel(ce, world, b, NULL);
    CHECK_MEM(a + ce->part[1].y, b + ce->part[1].y, ce->part[1].vtx_num * sizeof(float));
    free(a);
    free(b);
    free(world);
    niff_envelope_free(ce);
    niff_free(f);
}

/* opts.simd picks the level; an unknown one the best there is. */
static void test_simd_choice(void)
{
    niff_error err;
    niff_file *f = two_node_blend(3);
    niff_eval_opts o;
    memset(&o, 0, sizeof o);
    o.simd = NIFF_SIMD_PORTABLE;
    niff_compiled_envelope *ce = niff_envelope_compile(f, 0, &o, &err);
    CHECK(ce && ce->simd == NIFF_SIMD_PORTABLE);
    niff_envelope_free(ce);
    o.simd = 77;
    ce = niff_envelope_compile(f, 0, &o, &err);
    CHECK(ce && ce->simd >= NIFF_SIMD_PORTABLE && ce->simd <= NIFF_SIMD_AVX512);
    uint32_t best = ce ? ce->simd : 0;
    niff_envelope_free(ce);
    /* niff_simd_select: what a compile that does not choose gets (NIFF_SIMD's way in) */
    o.simd = NIFF_SIMD_AUTO;
    niff_simd_select(NIFF_SIMD_PORTABLE);
    ce = niff_envelope_compile(f, 0, &o, &err);
    CHECK(ce && ce->simd == NIFF_SIMD_PORTABLE);
    niff_envelope_free(ce);
    o.simd = NIFF_SIMD_AVX512; /* a compile that chooses is not overruled */
    ce = niff_envelope_compile(f, 0, &o, &err);
    CHECK(ce && ce->simd == best);
    niff_envelope_free(ce);
    o.simd = NIFF_SIMD_AUTO;
    niff_simd_select(NIFF_SIMD_AUTO);
    ce = niff_envelope_compile(f, 0, &o, &err);
    CHECK(ce && ce->simd == best);
    niff_envelope_free(ce);
    niff_simd_select(niff_simd_parse(getenv("NIFF_SIMD"))); /* as test.h left it */
    niff_free(f);
}

int main(void)
{
    /* every level this CPU runs, each with and without per-node copies */
    for (uint32_t level = NIFF_SIMD_PORTABLE; level <= NIFF_SIMD_AVX512; level++)
        for (int per_node = 0; per_node < 2; per_node++) {
            niff_eval_opts probe;
            niff_error err;
            niff_file *f = two_node_blend(3);
            memset(&probe, 0, sizeof probe);
            probe.simd = level;
            niff_compiled_envelope *ce = niff_envelope_compile(f, 0, &probe, &err);
            int have = ce && ce->simd == level;
            niff_envelope_free(ce);
            niff_free(f);
            if (!have) {
                printf("level %u: not in this build or not run by this CPU: skipped\n",
                       (unsigned)level);
                break;
            }
            cfg_simd = level;
            cfg_flags = per_node ? NIFF_EVAL_PER_NODE_COPIES : 0;
            printf("level %u%s\n", (unsigned)level, per_node ? ", per-node copies" : "");
            RUN(test_full_weighted_rotation_translation);
            RUN(test_full_weighted_empty);
            RUN(test_weighted_blends);
            RUN(test_weighted_override_and_matrices);
            RUN(test_weighted_normals_not_aligned);
            RUN(test_morph_tables);
            RUN(test_morph_spot_values);
            RUN(test_compile_errors);
            RUN(test_one_copy);
            RUN(test_parallel);
            RUN(test_animal_evaluate);
            RUN(test_animal_copies_per_node);
            RUN(test_kept_normal_matrices);
        }
    RUN(test_simd_choice);
    RUN(test_animal_weighted_copies);
    RUN(test_animal_foot_stays_level);
    RUN(test_animal_cli_json);
    return test_summary();
}
