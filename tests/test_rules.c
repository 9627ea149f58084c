/* One rule, one place (issue 14): the checker, the evaluator's compile step
 * and the builder apply the same envelope rules (src/rules/), so a file that
 * checks clean compiles, and both name the same field at the same offset.
 * Each defect the issue lists is reproduced here first. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>

#include "format/schema.h"
#include "format/write.h"
#include "niff/build.h"
#include "niff/check.h"
#include "niff/eval.h"
#include "niff/niff.h"
#include "rules/rules.h"
#include "test_util.h"

#define ARM NIFF_SOURCE_DIR "/examples/arm.niff"

static niff_file *read_arm(void)
{
    niff_error err;
    niff_file *f = niff_read_file(ARM, NULL, &err);
    if (!f) TEST_FAIL_("%s: %s", ARM, err.message);
    return f;
}

/* The model as bytes and read back, so that the checker (on the bytes) and
 * the compile step (on the model read from them) see one layout. */
typedef struct both {
    uint8_t *data;
    size_t size;
    niff_file *g;
} both;

static both reread(const niff_file *f)
{
    both b = {NULL, 0, NULL};
    niff_error err;
    if (niffi_write_buffer(f, 0, NULL, &b.data, &b.size, &err) != 0) {
        TEST_FAIL_("write: %s", err.message);
        return b;
    }
    b.g = niff_read_memory(b.data, b.size, NULL, &err);
    if (!b.g) TEST_FAIL_("read back: %s", err.message);
    return b;
}

static void both_free(both *b)
{
    free(b->data);
    niff_free(b->g);
}

/* The checker's first error with this code, or NULL. */
static const niff_error *find(const niff_check_result *r, niff_code code)
{
    for (uint32_t i = 0; i < r->diag_num; i++)
        if (r->diag[i].code == code) return &r->diag[i];
    return NULL;
}

static uint32_t wp_field_offset(const niff_file *g, size_t member, uint32_t j)
{
    uint32_t off = 0;
    const niff_weighted_part *p = &g->envelope_list.envelope[0].weighted_part[0];
    if (!niffi_field_offset(g, &niffi_t_weighted_part, p, member, j, &off))
        TEST_FAIL_("no such field");
    return off;
}

/* The checker and the compile step agree: both fail with `code` on `path`,
 * at the field's own offset. */
static void expect_agree(const niff_file *f, niff_code code, const char *path, size_t member,
                         uint32_t j)
{
    both b = reread(f);
    if (!b.g) {
        both_free(&b);
        return;
    }
    niff_check_result r;
    CHECK_EQ_INT(niff_check_memory(b.data, b.size, NULL, &r), 1);
    const niff_error *d = find(&r, code);
    CHECK(d != NULL);
    uint32_t want = wp_field_offset(b.g, member, j);
    if (d) {
        CHECK_STR(d->path, path);
        CHECK_EQ_U32(d->offset, want);
    }
    niff_error err;
    niff_compiled_envelope *env = niff_envelope_compile(b.g, 0, NULL, &err);
    CHECK(env == NULL);
    CHECK_EQ_INT(err.code, code);
    CHECK_STR(err.path, path);
    CHECK_EQ_INT(err.has_offset, 1);
    CHECK_EQ_U32(err.offset, want);
    niff_envelope_free(env);
    niff_diag_list_free(&r);
    both_free(&b);
}

/* Defect 1: weight_vtx_nv_group_index[0] = 0xffffffff checked clean while
 * compile failed (E0504): 0xffffffff is a group of length 0 for both. */
static void test_none_vtx_nv_group(void)
{
    niff_file *f = read_arm();
    if (!f) return;
    f->envelope_list.envelope[0].weighted_part[0].weight_vtx_nv_group_index[0] = NIFF_NONE;
    expect_agree(f, NIFF_E_WP_VTX_NV_ALIGN,
                 "EnvelopeList.envelope[0].weighted_part[0].weight_vtx_nv_group_index[1]",
                 offsetof(niff_weighted_part, weight_vtx_nv_group_index), 1);
    niff_free(f);
}

/* ... and the same with weight_vtx_group_index[0] (E0503). */
static void test_none_vtx_group(void)
{
    niff_file *f = read_arm();
    if (!f) return;
    f->envelope_list.envelope[0].weighted_part[0].weight_vtx_group_index[0] = NIFF_NONE;
    expect_agree(f, NIFF_E_WP_VTX_ALIGN,
                 "EnvelopeList.envelope[0].weighted_part[0].weight_vtx_group_index[1]",
                 offsetof(niff_weighted_part, weight_vtx_group_index), 1);
    niff_free(f);
}

/* All of one kind 0xffffffff is "no normals": clean for both, no normals out. */
static void test_all_none_vtx_nv_groups(void)
{
    niff_file *f = read_arm();
    if (!f) return;
    niff_weighted_part *p = &f->envelope_list.envelope[0].weighted_part[0];
    for (uint32_t j = 0; j < p->affected_node_num; j++) p->weight_vtx_nv_group_index[j] = NIFF_NONE;
    /* the triangles' normal indices into the part then must be 0xffffffff too */
    niff_envelope *e = &f->envelope_list.envelope[0];
    for (uint32_t t = 0; t < e->envelope_tri_num; t++)
        for (int v = 0; v < 3; v++)
            if (e->envelope_tri[t].envelope_vtx[v].kind_of_envelope_part == NIFF_TAG_WEIGHTED_PART)
                e->envelope_tri[t].envelope_vtx[v].vtx_nv_index = NIFF_NONE;
    both b = reread(f);
    if (b.g) {
        niff_check_result r;
        niff_check_memory(b.data, b.size, NULL, &r);
        CHECK_EQ_U32(r.error_num, 0);
        niff_diag_list_free(&r);
        niff_error err;
        niff_compiled_envelope *env = niff_envelope_compile(b.g, 0, NULL, &err);
        CHECK(env != NULL);
        const niff_eval_part *ep = env ? niff_envelope_part(env, NIFF_TAG_WEIGHTED_PART, 0) : NULL;
        CHECK(ep != NULL);
        if (ep) {
            CHECK_EQ_U32(ep->vtx_num, 8);
            CHECK_EQ_U32(ep->nv_num, 0);
        }
        niff_envelope_free(env);
    }
    both_free(&b);
    niff_free(f);
}

/* Defect 2: compile accepted weight_num > vtx_num, which the checker
 * rejects (E0503): both now report the first WeightGroup. */
static void test_weight_num_over_vtx_num(void)
{
    niff_file *f = read_arm();
    if (!f) return;
    niff_weighted_part *p = &f->envelope_list.envelope[0].weighted_part[0];
    /* 7 vertices in every per-node VtxGroup, still 8 weights per WeightGroup */
    for (uint32_t j = 0; j < p->affected_node_num; j++)
        f->vtx_list.vtx_group[p->weight_vtx_group_index[j]].vtx_num = 7;
    expect_agree(f, NIFF_E_WP_VTX_ALIGN,
                 "EnvelopeList.envelope[0].weighted_part[0].weight_group_index[0]",
                 offsetof(niff_weighted_part, weight_group_index), 0);
    niff_free(f);
}

/* Defect 3: an evaluator error named the field but gave the part's offset
 * (0x2698 for weight_vtx_group_index[1]); now the field's, as niff check. */
static void test_error_offset_is_the_fields(void)
{
    niff_file *f = read_arm();
    if (!f) return;
    f->envelope_list.envelope[0].weighted_part[0].weight_vtx_group_index[1] = 999;
    expect_agree(f, NIFF_E_REF_VTX_GROUP,
                 "EnvelopeList.envelope[0].weighted_part[0].weight_vtx_group_index[1]",
                 offsetof(niff_weighted_part, weight_vtx_group_index), 1);
    /* by hand: the part starts at 0x2698; 9 fixed words, then 2 kinds, 2 node
     * indices, 2 weight_group_index, and weight_vtx_group_index[1] is the 8th
     * word after those: 0x2698 + 36 + 6 * 4 + 4 */
    niff_error err;
    niff_compiled_envelope *env = niff_envelope_compile(f, 0, NULL, &err);
    CHECK(env == NULL);
    CHECK_EQ_U32(f->envelope_list.envelope[0].weighted_part[0].offset, 0x2698);
    CHECK_EQ_U32(err.offset, 0x2698 + 36 + 6 * 4 + 4);
    niff_envelope_free(env);
    niff_free(f);
}

/* table_num: one rule for the three. */
static void test_table_num(void)
{
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    CHECK(f != NULL);
    if (!f) return;
    uint32_t name = niff_add_name(f, "m", &err);
    uint32_t o0 = niff_add_obj(f, name, NIFF_NONE, NULL, &err);
    uint32_t o1 = niff_add_obj(f, name, o0, NULL, &err);
    uint32_t env = niff_add_envelope(f, name, &err);
    niff_morph_table t[10];
    for (int i = 0; i < 10; i++) {
        niff_morph_table e = {NIFF_NONE, NIFF_NONE, NIFF_NONE, NIFF_NONE, NIFF_NONE};
        t[i] = e;
    }
    /* the builder refuses 10 ... */
    CHECK_EQ_U32(niff_add_morph_part(f, env, name, NIFF_TAG_OBJ_LIST, o0, NIFF_TAG_OBJ_LIST, o1,
                                     NIFF_NONE, t, 10, &err),
                 NIFF_NONE);
    CHECK_STR(err.path, "EnvelopeList.envelope[0].morph_part[0].table_num");
    /* ... takes 9; set to 10 afterwards, the checker and compile refuse it */
    CHECK_EQ_U32(niff_add_morph_part(f, env, name, NIFF_TAG_OBJ_LIST, o0, NIFF_TAG_OBJ_LIST, o1,
                                     NIFF_NONE, t, 9, &err),
                 0);
    f->envelope_list.envelope[0].morph_part[0].table_num = 8;
    niff_check_result r;
    niff_check(f, NULL, &r);
    const niff_error *d = find(&r, NIFF_E_TABLE_NUM);
    CHECK(d != NULL);
    if (d) CHECK_STR(d->path, "EnvelopeList.envelope[0].morph_part[0].table_num");
    niff_diag_list_free(&r);
    niff_compiled_envelope *ce = niff_envelope_compile(f, 0, NULL, &err);
    CHECK(ce == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_TABLE_NUM);
    CHECK_STR(err.path, "EnvelopeList.envelope[0].morph_part[0].table_num");
    niff_free(f);
}

/* Defect 4: niff_write_file(NULL, ...) crashed; now E0206 like
 * niff_write_memory(NULL, ...). */
static void test_write_null_file(void)
{
    char path[512];
    tmp_path(path, sizeof path, "null.niff");
    niff_error err;
    CHECK_EQ_INT(niff_write_file(NULL, path, NULL, &err), -1);
    CHECK_EQ_INT(err.code, NIFF_E_INVALID_ARGUMENT);
    CHECK_EQ_U64(niff_write_memory(NULL, NULL, NULL, 0, &err), 0);
    CHECK_EQ_INT(err.code, NIFF_E_INVALID_ARGUMENT);
    FILE *fp = fopen(path, "rb");
    CHECK(fp == NULL);
    if (fp) fclose(fp);
}

/* The six rotation orders, and words next to them. */
static void test_rot_order_ok(void)
{
    static const uint32_t ok[6] = {0x00010203u, 0x00010302u, 0x00020103u,
                                   0x00030102u, 0x00020301u, 0x00030201u};
    for (int i = 0; i < 6; i++) CHECK_EQ_INT(niffi_rot_order_ok(ok[i]), 1);
    CHECK_EQ_INT(niffi_rot_order_ok(0), 0);
    CHECK_EQ_INT(niffi_rot_order_ok(0x00010101u), 0);
    CHECK_EQ_INT(niffi_rot_order_ok(0x01010203u), 0);
    CHECK_EQ_INT(niffi_rot_order_ok(0x00030303u), 0);
    CHECK_EQ_INT(niffi_rot_order_ok(NIFF_NONE), 0);
}

/* The NIFF 2.0 words of an AnimGroup without channels or constraints:
 * every count 0, every constraint word 0xffffffff; the NIFF 1.0 words and
 * the Anims stay as they were. */
static void test_anim_group_niff2_defaults(void)
{
    niff_anim_group g;
    memset(&g, 0x5a, sizeof g);
    niffi_anim_group_niff2_defaults(&g);
    CHECK_EQ_U32(g.use_animation_channel, 0);
    CHECK_EQ_U32(g.rotate_axis_num + g.rotate_x_num + g.rotate_y_num + g.rotate_z_num, 0);
    CHECK_EQ_U32(g.orientation_xy_num + g.translation_num + g.unique_scale_num, 0);
    CHECK_EQ_U32(g.classical_scale_num, 0);
    size_t first = offsetof(niff_anim_group, kind_of_orientation_constraint_node);
    size_t last = offsetof(niff_anim_group, external_classical_scale_constraint_obj_name_index);
    CHECK_EQ_U64(last - first, 27 * 4); /* 7 kinds + 7 nodes + 14 names, one word each */
    for (size_t at = first; at <= last; at += 4) {
        uint32_t w;
        memcpy(&w, (const unsigned char *)&g + at, 4);
        CHECK_EQ_U32(w, NIFF_NONE);
    }
    CHECK_EQ_U32(g.anim_type, 0x5a5a5a5au);
    CHECK_EQ_U32(g.anim_num, 0x5a5a5a5au);
    CHECK_EQ_U32(g.anim_rot_mtx_order, 0x5a5a5a5au);
}

/* The Mat of a triangle: Part, else Shape, else Obj. */
static void test_mat_of(void)
{
    CHECK_EQ_U32(niffi_mat_of(3, 5, 7), 3);
    CHECK_EQ_U32(niffi_mat_of(0, 5, 7), 0);
    CHECK_EQ_U32(niffi_mat_of(NIFF_USE_SHAPE_MAT, 5, 7), 5);
    CHECK_EQ_U32(niffi_mat_of(NIFF_NONE, 5, 7), 5);
    CHECK_EQ_U32(niffi_mat_of(NIFF_USE_SHAPE_MAT, NIFF_NONE, 7), 7);
    CHECK_EQ_U32(niffi_mat_of(NIFF_NONE, NIFF_NONE, NIFF_NONE), NIFF_NONE);
    /* an out-of-range index is the caller's (its own error) */
    CHECK_EQ_U32(niffi_mat_of(0x7fffffffu, 5, 7), 0x7fffffffu);
}

/* A MAT_TYPE_NIFF word's colour half and alpha half. */
static void test_cc_niff_inputs(void)
{
    uint32_t w = NIFF_MAT_CC_NIFF_VTX | NIFF_MAT_CC_NIFF_TEX0 | NIFF_MAT_CC_NIFF_PRIM_ALPHA |
                 NIFF_MAT_CC_NIFF_TEX1_ALPHA;
    CHECK_EQ_U32(niffi_cc_niff_inputs(w, 0), NIFFI_CC_VTX | NIFFI_CC_TEX0);
    CHECK_EQ_U32(niffi_cc_niff_inputs(w, 1), NIFFI_CC_PRIM | NIFFI_CC_TEX1);
    CHECK_EQ_U32(niffi_cc_niff_inputs(NIFF_MAT_CC_NIFF_TRI, 0), NIFFI_CC_TRI);
    CHECK_EQ_U32(niffi_cc_niff_inputs(NIFF_MAT_CC_NIFF_TRI, 1), 0);
    CHECK_EQ_U32(niffi_cc_niff_inputs(NIFF_NONE, 0), 0);
    CHECK_EQ_U32(niffi_cc_niff_inputs(NIFF_NONE, 1), 0);
    /* bits outside the five inputs are no input */
    CHECK_EQ_U32(niffi_cc_niff_inputs(0xffe0ffe0u, 0), 0);
    CHECK_EQ_U32(niffi_cc_niff_inputs(0xffe0ffe0u, 1), 0);
}

static void test_name_chars(void)
{
    CHECK_EQ_INT(niffi_name_char_ok('!'), 1);
    CHECK_EQ_INT(niffi_name_char_ok('~'), 1);
    CHECK_EQ_INT(niffi_name_char_ok(' '), 0);
    CHECK_EQ_INT(niffi_name_char_ok(0x7f), 0);
    CHECK_EQ_INT(niffi_name_char_ok(0xe9), 0);
    CHECK_EQ_U64(niffi_name_bad_char("arm_L.001"), NIFFI_NAME_OK);
    CHECK_EQ_U64(niffi_name_bad_char(""), NIFFI_NAME_OK);
    CHECK_EQ_U64(niffi_name_bad_char("left arm"), 4);
    CHECK_EQ_U64(niffi_name_bad_char("a\tb c"), 1);
}

static niff_envelope_tri env_tri(uint32_t owner, uint32_t k0, uint32_t k1, uint32_t k2)
{
    niff_envelope_tri t;
    memset(&t, 0, sizeof t);
    t.kind_of_envelope_for_tri = owner;
    uint32_t k[3] = {k0, k1, k2};
    for (int c = 0; c < 3; c++) {
        t.envelope_vtx[c].kind_of_envelope_part = k[c];
        t.envelope_vtx[c].weight_index = 10u + (uint32_t)c;
    }
    return t;
}

/* weight_index_tri: the last WeightedPart corner's weight_index. */
static void test_weight_index_tri(void)
{
    const uint32_t W = NIFF_TAG_WEIGHTED_PART, F = NIFF_TAG_FULL_WEIGHTED_PART,
                   M = NIFF_TAG_MORPH_PART;
    niff_envelope_tri t = env_tri(W, W, W, F);
    CHECK_EQ_INT(niffi_weight_tri_corner(&t, NULL), 1);
    CHECK_EQ_U32(niffi_weight_index_tri(&t), 11);
    t = env_tri(M, F, M, W);
    CHECK_EQ_INT(niffi_weight_tri_corner(&t, NULL), 2);
    CHECK_EQ_U32(niffi_weight_index_tri(&t), 12);
    t = env_tri(W, F, M, F);
    CHECK_EQ_INT(niffi_weight_tri_corner(&t, NULL), -1);
    CHECK_EQ_U32(niffi_weight_index_tri(&t), NIFF_NONE);
    /* a FullWeightedPart owner: 0xffffffff whatever the corners */
    t = env_tri(F, W, W, W);
    CHECK_EQ_INT(niffi_weight_tri_corner(&t, NULL), 2);
    CHECK_EQ_U32(niffi_weight_index_tri(&t), NIFF_NONE);
    /* the checker passes the corners whose part resolved */
    static const unsigned char first_two[3] = {1, 1, 0}, none[3] = {0, 0, 0};
    CHECK_EQ_INT(niffi_weight_tri_corner(&t, first_two), 1);
    CHECK_EQ_INT(niffi_weight_tri_corner(&t, none), -1);
}

static uint32_t f32_bits(float x)
{
    uint32_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

/* The table pick in both precisions: the same at table angles and halves,
 * apart by the float rounding of f elsewhere. */
static void test_morph_select_precisions(void)
{
    uint32_t i0, i1;
    float frac;
    for (int p = 0; p < 2; p++) {
        niffi_morph_precision pr = p ? NIFFI_MORPH_FLOAT : NIFFI_MORPH_DOUBLE;
        niffi_morph_select(9, 45.0f, 0, pr, &i0, &i1, &frac); /* entry 2 exactly */
        CHECK_EQ_U32(i0, 2);
        CHECK_EQ_U32(i1, 3);
        CHECK_EQ_U32(f32_bits(frac), f32_bits(0.0f));
        niffi_morph_select(9, 33.75f, 0, pr, &i0, &i1, &frac); /* 1.5 */
        CHECK_EQ_U32(i0, 1);
        CHECK_EQ_U32(i1, 2);
        CHECK_EQ_U32(f32_bits(frac), f32_bits(0.5f));
        niffi_morph_select(9, 33.75f, 1, pr, &i0, &i1, &frac); /* halves round up */
        CHECK_EQ_U32(i0, 2);
        CHECK_EQ_U32(i1, 2);
        CHECK_EQ_U32(f32_bits(frac), f32_bits(0.0f));
        niffi_morph_select(17, 180.0f, 0, pr, &i0, &i1, &frac); /* the last entry */
        CHECK_EQ_U32(i0, 16);
        CHECK_EQ_U32(i1, 16);
        CHECK_EQ_U32(f32_bits(frac), f32_bits(0.0f));
        niffi_morph_select(17, -1.0f, 0, pr, &i0, &i1, &frac);
        CHECK_EQ_U32(i0, 0);
        CHECK_EQ_U32(i1, 1);
        CHECK_EQ_U32(f32_bits(frac), f32_bits(0.0f));
    }
    /* 100 degrees of 9 tables: f = 800 / 180 = 4.444...; in double
     * frac rounds to 0x3ee38e39, in float f is 0x408e38e4 and frac 0x3ee38e40 */
    niffi_morph_select(9, 100.0f, 0, NIFFI_MORPH_DOUBLE, &i0, &i1, &frac);
    CHECK_EQ_U32(i0, 4);
    CHECK_EQ_U32(i1, 5);
    CHECK_EQ_U32(f32_bits(frac), 0x3ee38e39u);
    niffi_morph_select(9, 100.0f, 0, NIFFI_MORPH_FLOAT, &i0, &i1, &frac);
    CHECK_EQ_U32(i0, 4);
    CHECK_EQ_U32(i1, 5);
    CHECK_EQ_U32(f32_bits(frac), 0x3ee38e40u);
}

/* A MorphPart's node is an Obj or a Joint (or external): the checker says
 * E0441 for a ChainRoot or an Effector, and the compile step refuses them
 * too (it took any node list; docs/decisions.md, "MorphPart node kinds"). */
static void test_morph_part_node_kinds(void)
{
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    CHECK(f != NULL);
    if (!f) return;
    uint32_t name = niff_add_name(f, "m", &err);
    uint32_t o0 = niff_add_obj(f, name, NIFF_NONE, NULL, &err);
    uint32_t o1 = niff_add_obj(f, name, o0, NULL, &err);
    uint32_t root = niff_add_chain_root(f, name, o0, &err);
    uint32_t j0 =
        niff_add_joint(f, name, NIFF2_1ST_JOINT, 1.0f, NIFF_TAG_CHAIN_ROOT_LIST, root, &err);
    CHECK_EQ_U32(niff_add_effector(f, name, j0, &err), 0);
    uint32_t env = niff_add_envelope(f, name, &err);
    niff_morph_table t[9];
    for (int i = 0; i < 9; i++) {
        niff_morph_table e = {NIFF_NONE, NIFF_NONE, NIFF_NONE, NIFF_NONE, NIFF_NONE};
        t[i] = e;
    }
    CHECK_EQ_U32(niff_add_morph_part(f, env, name, NIFF_TAG_OBJ_LIST, o0, NIFF_TAG_JOINT_LIST, j0,
                                     NIFF_NONE, t, 9, &err),
                 0);
    niff_compiled_envelope *ce = niff_envelope_compile(f, 0, NULL, &err);
    CHECK(ce != NULL); /* Obj and Joint: taken */
    niff_envelope_free(ce);
    static const uint32_t refused[2] = {NIFF_TAG_CHAIN_ROOT_LIST, NIFF_TAG_EFFECTOR_LIST};
    static const char *const names[2] = {"TAG_CHAIN_ROOT_LIST", "TAG_EFFECTOR_LIST"};
    for (int k = 0; k < 2; k++) {
        niff_morph_part *p = &f->envelope_list.envelope[0].morph_part[0];
        p->kind_of_node1 = refused[k];
        p->node_index1 = 0; /* a ChainRoot 0 and an Effector 0 exist */
        niff_check_result r;
        niff_check(f, NULL, &r);
        const niff_error *d = find(&r, NIFF_E_KIND);
        CHECK(d != NULL);
        if (d) CHECK_STR(d->path, "EnvelopeList.envelope[0].morph_part[0].kind_of_node1");
        niff_diag_list_free(&r);
        ce = niff_envelope_compile(f, 0, NULL, &err);
        CHECK(ce == NULL);
        niff_envelope_free(ce);
        CHECK_EQ_INT(err.code, NIFF_E_KIND);
        CHECK_STR(err.path, "EnvelopeList.envelope[0].morph_part[0].node_index1");
        char want[64];
        snprintf(want, sizeof want, "kind %s is not allowed here", names[k]);
        CHECK(strstr(err.message, want) != NULL);
    }
    (void)o1;
    niff_free(f);
}

int main(void)
{
    if (make_tmpdir("niff_rules") != 0) return 1;
    RUN(test_none_vtx_nv_group);
    RUN(test_none_vtx_group);
    RUN(test_all_none_vtx_nv_groups);
    RUN(test_weight_num_over_vtx_num);
    RUN(test_error_offset_is_the_fields);
    RUN(test_table_num);
    RUN(test_write_null_file);
    RUN(test_rot_order_ok);
    RUN(test_anim_group_niff2_defaults);
    RUN(test_mat_of);
    RUN(test_cc_niff_inputs);
    RUN(test_name_chars);
    RUN(test_weight_index_tri);
    RUN(test_morph_select_precisions);
    RUN(test_morph_part_node_kinds);
    remove_tmpdir();
    return test_summary();
}
