/* The builder (niff/build.h) and the example models of examples/make_examples.c:
 * exact counts, coordinates, weights and indices after a write and a read,
 * deterministic bytes, byte-identical rewrites, argument checks. */
#define _POSIX_C_SOURCE 200809L /* for test_util.h */
#include <stdlib.h>

#include <niff/build.h>
#include <niff/check.h>
#include <niff/niff.h>

#include "test.h"
#include "test_util.h"

#define NIFF_EXAMPLES_NO_MAIN
#include "../examples/make_examples.c"

/* ---- helpers ---------------------------------------------------------------- */

typedef struct bytes {
    uint8_t *data;
    size_t size;
} bytes;

static bytes write_model(const niff_file *f)
{
    bytes b = {NULL, 0};
    niff_error err;
    size_t n = niff_write_memory(f, NULL, NULL, 0, &err);
    if (n == 0) {
        fprintf(stderr, "write: %s: %s\n", err.path, err.message);
        return b;
    }
    b.data = malloc(n);
    if (b.data && niff_write_memory(f, NULL, b.data, n, &err) == n) b.size = n;
    return b;
}

/* Writes f, reads the bytes back; NULL (and a failed check) on error. */
static niff_file *round_trip(const niff_file *f, bytes *out)
{
    niff_error err;
    bytes b = write_model(f);
    CHECK(b.size > 0);
    niff_file *g = b.size ? niff_read_memory(b.data, b.size, NULL, &err) : NULL;
    if (b.size && !g) TEST_FAIL_("read back: 0x%x %s: %s", err.offset, err.path, err.message);
    if (out)
        *out = b;
    else
        free(b.data);
    return g;
}

#define CHECK_VTX(v, x, y, z)                                        \
    do {                                                             \
        CHECK_EQ_U32(float_bits_((v).x_coordinate), float_bits_(x)); \
        CHECK_EQ_U32(float_bits_((v).y_coordinate), float_bits_(y)); \
        CHECK_EQ_U32(float_bits_((v).z_coordinate), float_bits_(z)); \
    } while (0)

#define CHECK_VEC(v, x, y, z)                                    \
    do {                                                         \
        CHECK_EQ_U32(float_bits_((v).x_vector), float_bits_(x)); \
        CHECK_EQ_U32(float_bits_((v).y_vector), float_bits_(y)); \
        CHECK_EQ_U32(float_bits_((v).z_vector), float_bits_(z)); \
    } while (0)

/* Exact float comparison that also tells 0 from -0. */
static uint32_t float_bits_(float v)
{
    uint32_t b;
    memcpy(&b, &v, 4);
    return b;
}

static const char *name_at(const niff_file *f, uint32_t index)
{
    return index < f->name_list.name_num ? f->name_list.name[index].name : "(bad name index)";
}

/* ---- niff_new ------------------------------------------------------------------ */

static void test_new_niff2(void)
{
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    CHECK(f != NULL);
    if (!f) return;
    CHECK_EQ_U32(f->file_header.version, 0x7f000200);
    CHECK_EQ_U32(f->list_order_num, NIFF_LIST_COUNT);
    for (uint32_t i = 0; i < f->list_order_num; i++) CHECK_EQ_INT(f->list_order[i], i);
    CHECK_EQ_U32(f->name_list.name_num, 1);
    CHECK_STR(f->name_list.name[0].name, "scene");
    CHECK_EQ_U32(f->scene_list.scene_name_index, 0);
    bytes b;
    niff_file *g = round_trip(f, &b);
    /* FileHeader 136, SceneList 44 + NEB 20, 24 empty lists of 24 bytes and
     * ColorList, VectorList of 28 (two counts), NameList 24 + 4 + Name (16 +
     * "scene" + 3 NULs) */
    CHECK_EQ_U64(b.size, 136 + 64 + 24 * 24 + 2 * 28 + 52);
    if (g) {
        CHECK_EQ_U32(g->file_header.file_size, b.size);
        CHECK_EQ_U32(g->list_order_num, 28);
        CHECK_EQ_U32(g->obj_list.obj_num, 0);
        CHECK_EQ_U32(g->envelope_list.envelope_num, 0);
        CHECK_EQ_U32(g->name_list.name[0].name_size, 24);
        CHECK_EQ_U32(g->name_list.name[0].name_pad, 3);
    }
    free(b.data);
    niff_free(g);
    niff_free(f);
}

static void test_new_niff1(void)
{
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_1_0), &err);
    CHECK(f != NULL);
    if (!f) return;
    CHECK_EQ_U32(f->file_header.version, 0x7f000100);
    CHECK_EQ_U32(f->list_order_num, 19);
    CHECK_EQ_INT(f->list_order[18], NIFF_LIST_NAME);
    bytes b;
    niff_file *g = round_trip(f, &b);
    CHECK_EQ_U64(b.size, 100 + 44 + 15 * 24 + 2 * 28 + 52);
    free(b.data);
    niff_free(g);
    niff_free(f);
}

static void test_new_bad_version(void)
{
    niff_error err;
    CHECK(niff_new(0x7f000300, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_VERSION);
    CHECK_STR(err.path, "FileHeader.version");
    CHECK(niff_new(0, NULL) == NULL); /* err may be NULL */
}

/* ---- names -------------------------------------------------------------------------- */

static void test_name_padding(void)
{
    static const char *const names[] = {"", "a", "abc", "abcd", "abcde", "abcdefgh"};
    static const uint32_t pads[] = {4, 3, 1, 4, 3, 4};
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    if (!f) return;
    for (int i = 0; i < 6; i++) {
        uint32_t n = niff_add_name(f, names[i], &err);
        CHECK_EQ_U32(n, (uint32_t)i + 1);
        CHECK_EQ_U32(f->name_list.name[n].name_pad, pads[i]);
    }
    niff_file *g = round_trip(f, NULL);
    for (int i = 0; g && i < 6; i++) {
        const niff_name *n = &g->name_list.name[i + 1];
        CHECK_STR(n->name, names[i]);
        CHECK_EQ_U32(n->name_pad, pads[i]);
        CHECK_EQ_U32(n->name_size, 16 + strlen(names[i]) + pads[i]);
    }
    CHECK_EQ_INT(niff_set_name(f, 0, "root", &err), 0);
    CHECK_STR(f->name_list.name[0].name, "root");
    CHECK_EQ_U32(f->name_list.name[0].name_pad, 4);
    niff_free(g);
    niff_free(f);
}

static void test_name_rules(void)
{
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    if (!f) return;
    CHECK_EQ_U32(niff_add_name(f, "two words", &err), NIFF_NONE);
    CHECK_EQ_INT(err.code, NIFF_E_INVALID_ARGUMENT);
    CHECK_STR(err.path, "NameList.name[1].name");
    CHECK_EQ_U32(niff_add_name(f, "tab\there", &err), NIFF_NONE);
    CHECK_EQ_U32(niff_add_name(f, "caf\xc3\xa9", &err), NIFF_NONE);
    CHECK_EQ_U32(niff_add_name(f, NULL, &err), NIFF_NONE);
    CHECK_EQ_U32(f->name_list.name_num, 1); /* failed calls add nothing */
    CHECK_EQ_INT(niff_set_name(f, 1, "x", &err), -1);
    CHECK_STR(err.path, "NameList.name[1]");
    niff_free(f);
}

static void test_many_names(void)
{
    niff_error err;
    char buf[16];
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_1_0), &err);
    if (!f) return;
    for (int i = 0; i < 1000; i++) {
        snprintf(buf, sizeof buf, "n%d", i);
        CHECK_EQ_U32(niff_add_name(f, buf, &err), (uint32_t)i + 1);
    }
    CHECK_EQ_U32(f->name_list.name_num, 1001);
    for (int i = 0; i < 1000; i++) {
        snprintf(buf, sizeof buf, "n%d", i);
        CHECK_STR(f->name_list.name[i + 1].name, buf);
        CHECK_EQ_U32(f->name_list.name[i + 1].this_name_index, (uint32_t)i + 1);
    }
    niff_file *g = round_trip(f, NULL);
    if (g) CHECK_STR(g->name_list.name[1000].name, "n999");
    niff_free(g);
    niff_free(f);
}

/* niff_build_opts: max_alloc bounds what the model's arena requests; a
 * model over it fails with E0203 on the call that would exceed it (the
 * first error, which make_examples.c keeps), and all-zero options are
 * niff_new's. Allocator failures: tests/test_alloc.c. */
static void test_max_alloc(void)
{
    niff_error err;
    niff_build_opts tiny = {.max_alloc = 64}; /* less than the niff_file itself */
    CHECK(niff_new_opts(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &tiny, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_LIMIT_ALLOC);
    CHECK_STR(err.path, "");
    niff_build_opts small = {.max_alloc = 16u << 10};
    CHECK(make_arm_opts(&small, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_LIMIT_ALLOC);
    CHECK(err.path[0] != '\0');
    niff_build_opts zero = {0};
    niff_file *a = make_arm_opts(&zero, &err), *b = make_arm(&err);
    bytes wa = a ? write_model(a) : (bytes){NULL, 0};
    bytes wb = b ? write_model(b) : (bytes){NULL, 0};
    CHECK(wa.size > 0 && wa.size == wb.size && memcmp(wa.data, wb.data, wa.size) == 0);
    free(wa.data);
    free(wb.data);
    niff_free(a);
    niff_free(b);
}

/* ---- argument checks -------------------------------------------------------------------- */

static void test_obj_links_and_limits(void)
{
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    if (!f) return;
    uint32_t name = niff_add_name(f, "o", &err);
    CHECK_EQ_U32(niff_add_obj(f, name, 0, NULL, &err), NIFF_NONE); /* no Obj 0 yet */
    CHECK_EQ_INT(err.code, NIFF_E_INVALID_ARGUMENT);
    CHECK_STR(err.path, "ObjList.obj[0].obj_parent_link");
    CHECK_EQ_U32(niff_add_obj(f, 99, NIFF_NONE, NULL, &err), NIFF_NONE);
    CHECK_STR(err.path, "ObjList.obj[0].obj_name_index");
    niff_transform bad = {{0, 0, 0}, {0, 0, 0}, {1, 1, 1}, 0x00010101};
    CHECK_EQ_U32(niff_add_obj(f, name, NIFF_NONE, &bad, &err), NIFF_NONE);
    CHECK_STR(err.path, "AnimList.anim_group[0].anim_rot_mtx_order");
    CHECK_EQ_U32(f->obj_list.obj_num, 0);
    CHECK_EQ_U32(f->anim_list.anim_group_num, 0);
    CHECK_EQ_U32(f->scene_list.scene_obj_link_num, 0);

    uint32_t root = niff_add_obj(f, name, NIFF_NONE, NULL, &err);
    CHECK_EQ_U32(root, 0);
    for (uint32_t i = 0; i < 32; i++) CHECK_EQ_U32(niff_add_obj(f, name, root, NULL, &err), i + 1);
    CHECK_EQ_U32(niff_add_obj(f, name, root, NULL, &err), NIFF_NONE);
    CHECK_STR(err.path, "ObjList.obj[0].obj_child_num");
    CHECK_EQ_U32(f->obj_list.obj_num, 33);
    CHECK_EQ_U32(f->obj_list.obj[0].obj_child_num, 32);
    for (uint32_t i = 0; i < 32; i++) {
        CHECK_EQ_U32(f->obj_list.obj[0].obj_child_link[i], i + 1);
        CHECK_EQ_U32(f->obj_list.obj[i + 1].obj_parent_link, 0);
        CHECK_EQ_U32(f->obj_list.obj[i + 1].obj_anim_link, i + 1);
    }
    CHECK_EQ_U32(f->scene_list.scene_obj_link_num, 1);
    CHECK_EQ_U32(f->obj_list.obj[0].obj_parent_link, NIFF_NONE);
    CHECK_EQ_U32(f->obj_list.obj[0].obj_shape_link, NIFF_NONE);
    CHECK_EQ_U32(f->obj_list.obj[0].obj_state, 1);
    niff_free(f);
}

static void test_niff2_only(void)
{
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_1_0), &err);
    if (!f) return;
    CHECK_EQ_U32(niff_add_envelope(f, 0, &err), NIFF_NONE);
    CHECK_EQ_INT(err.code, NIFF_E_INVALID_ARGUMENT);
    CHECK_STR(err.path, "FileHeader.version");
    CHECK_EQ_U32(niff_add_weight_group(f, 0, NULL, 0, &err), NIFF_NONE);
    CHECK_EQ_U32(niff_add_chain_root(f, 0, NIFF_NONE, &err), NIFF_NONE);
    /* a NIFF 1.0 Shape can only have TriGroup geometry */
    CHECK_EQ_U32(niff_add_shape(f, 0, NIFF_NONE, NIFF_TAG_ENVELOPE, 0, NIFF_NONE, &err), NIFF_NONE);
    CHECK_STR(err.path, "ShapeList.shape[0].kind_of_node_for_geometry");
    niff_free(f);
}

static void test_read_model_refused(void)
{
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    niff_file *g = f ? round_trip(f, NULL) : NULL;
    if (g) {
        CHECK_EQ_U32(niff_add_name(g, "x", &err), NIFF_NONE);
        CHECK_EQ_INT(err.code, NIFF_E_INVALID_ARGUMENT);
        CHECK_STR(err.path, "FileHeader.file_size");
        CHECK_EQ_U32(g->name_list.name_num, 1);
    }
    CHECK_EQ_U32(niff_add_name(NULL, "x", &err), NIFF_NONE);
    niff_free(g);
    niff_free(f);
}

static void test_weighted_part_alignment(void)
{
    static const niff_vtx v[3] = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    static const float w2[2] = {50, 50}, w3[3] = {50, 50, 50};
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    if (!f) return;
    uint32_t n = niff_add_name(f, "n", &err);
    uint32_t obj = niff_add_obj(f, n, NIFF_NONE, NULL, &err);
    uint32_t env = niff_add_envelope(f, n, &err);
    uint32_t g3 = niff_add_vtx_group(f, n, v, 3, &err), g2 = niff_add_vtx_group(f, n, v, 2, &err);
    uint32_t wg3 = niff_add_weight_group(f, n, w3, 3, &err);
    uint32_t wg2 = niff_add_weight_group(f, n, w2, 2, &err);
    niff_weighted_node node[2] = {
        {NIFF_TAG_OBJ_LIST, obj, wg3, g3, NIFF_NONE, NIFF_NONE, NIFF_NONE, NIFF_NONE},
        {NIFF_TAG_OBJ_LIST, obj, wg3, g2, NIFF_NONE, NIFF_NONE, NIFF_NONE, NIFF_NONE}};
    CHECK_EQ_U32(niff_add_weighted_part(f, env, n, NIFF_NONE, node, 2, &err), NIFF_NONE);
    CHECK_STR(err.path, "EnvelopeList.envelope[0].weighted_part[0].weight_vtx_group_index[1]");
    node[1].weight_vtx_group_index = g3;
    node[1].weight_group_index = wg2;
    CHECK_EQ_U32(niff_add_weighted_part(f, env, n, NIFF_NONE, node, 2, &err), NIFF_NONE);
    CHECK_STR(err.path, "EnvelopeList.envelope[0].weighted_part[0].weight_group_index[1]");
    node[1].weight_group_index = wg3;
    node[1].kind_of_affected_node = NIFF_TAG_JOINT_LIST; /* there are no Joints */
    CHECK_EQ_U32(niff_add_weighted_part(f, env, n, NIFF_NONE, node, 2, &err), NIFF_NONE);
    CHECK_STR(err.path, "EnvelopeList.envelope[0].weighted_part[0].affected_node_index[1]");
    node[1].kind_of_affected_node = NIFF_TAG_OBJ_LIST;
    node[1].weight_tri_nv_group_index = 7;
    CHECK_EQ_U32(niff_add_weighted_part(f, env, n, NIFF_NONE, node, 2, &err), NIFF_NONE);
    CHECK_STR(err.path, "EnvelopeList.envelope[0].weighted_part[0].weight_tri_nv_group_index[1]");
    CHECK_EQ_U32(f->envelope_list.envelope[0].weighted_part_num, 0);
    node[1].weight_tri_nv_group_index = NIFF_NONE;
    CHECK_EQ_U32(niff_add_weighted_part(f, env, n, NIFF_NONE, node, 2, &err), 0);

    /* corners must name existing parts and vertices */
    niff_envelope_tri t;
    memset(&t, 0, sizeof t);
    t.kind_of_envelope_for_tri = NIFF_TAG_WEIGHTED_PART;
    for (int c = 0; c < 3; c++) {
        t.envelope_vtx[c].kind_of_envelope_part = NIFF_TAG_WEIGHTED_PART;
        t.envelope_vtx[c].vtx_index = t.envelope_vtx[c].weight_index = (uint32_t)c;
    }
    t.envelope_vtx[2].vtx_index = 3;
    CHECK_EQ_U32(niff_add_envelope_tri(f, env, &t, &err), NIFF_NONE);
    CHECK_STR(err.path, "EnvelopeList.envelope[0].envelope_tri[0].envelope_vtx[2]");
    t.envelope_vtx[2].vtx_index = 2;
    t.envelope_vtx[2].weight_index = 3;
    CHECK_EQ_U32(niff_add_envelope_tri(f, env, &t, &err), NIFF_NONE);
    t.envelope_vtx[2].weight_index = 2;
    t.envelope_part_index_for_tri = 1;
    CHECK_EQ_U32(niff_add_envelope_tri(f, env, &t, &err), NIFF_NONE);
    CHECK_STR(err.path, "EnvelopeList.envelope[0].envelope_tri[0].envelope_part_index_for_tri");
    t.envelope_part_index_for_tri = 0;
    CHECK_EQ_U32(niff_add_envelope_tri(f, env, &t, &err), 0);
    CHECK_EQ_U32(f->envelope_list.envelope[0].envelope_tri[0].weight_index_tri, 2);
    niff_free(f);
}

static void test_morph_part_rules(void)
{
    static const niff_vtx v[2] = {{0, 0, 0}, {1, 0, 0}};
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    if (!f) return;
    uint32_t n = niff_add_name(f, "n", &err);
    uint32_t a = niff_add_obj(f, n, NIFF_NONE, NULL, &err), b = niff_add_obj(f, n, a, NULL, &err);
    uint32_t env = niff_add_envelope(f, n, &err);
    niff_morph_table table[17];
    uint32_t g2 = niff_add_vtx_group(f, n, v, 2, &err), g1 = niff_add_vtx_group(f, n, v, 1, &err);
    for (int t = 0; t < 17; t++) {
        niff_morph_table e = {g2, NIFF_NONE, NIFF_NONE, NIFF_NONE, NIFF_NONE};
        table[t] = e;
    }
    const uint32_t OBJ = NIFF_TAG_OBJ_LIST;
    CHECK_EQ_U32(niff_add_morph_part(f, env, n, OBJ, a, OBJ, b, NIFF_NONE, table, 10, &err),
                 NIFF_NONE);
    CHECK_STR(err.path, "EnvelopeList.envelope[0].morph_part[0].table_num");
    CHECK_EQ_U32(niff_add_morph_part(f, env, n, NIFF_TAG_CHAIN_ROOT_LIST, a, OBJ, b, NIFF_NONE,
                                     table, 17, &err),
                 NIFF_NONE);
    CHECK_STR(err.path, "EnvelopeList.envelope[0].morph_part[0].node_index0");
    table[16].morph_vtx_group_index = g1;
    CHECK_EQ_U32(niff_add_morph_part(f, env, n, OBJ, a, OBJ, b, NIFF_NONE, table, 17, &err),
                 NIFF_NONE);
    CHECK_STR(err.path, "EnvelopeList.envelope[0].morph_part[0].morph_vtx_group_index[16]");
    table[16].morph_vtx_group_index = g2;
    CHECK_EQ_U32(niff_add_morph_part(f, env, n, OBJ, a, OBJ, b, NIFF_NONE, table, 17, &err), 0);
    niff_file *g = round_trip(f, NULL);
    if (g) {
        const niff_morph_part *p = &g->envelope_list.envelope[0].morph_part[0];
        CHECK_EQ_U32(p->table_num, 17);
        CHECK_EQ_U32(p->node_index1, b);
        CHECK_EQ_U32(p->external_obj0_name_index, NIFF_NONE);
        CHECK_EQ_U32(p->morph_vtx_group_index[16], g2);
        CHECK_EQ_U32(p->morph_tri_color_group_index[16], NIFF_NONE);
    }
    niff_free(g);
    niff_free(f);
}

static void test_ik_chain(void)
{
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    if (!f) return;
    uint32_t n = niff_add_name(f, "ik", &err);
    uint32_t root = niff_add_obj(f, n, NIFF_NONE, NULL, &err);
    uint32_t bone = niff_add_obj(f, n, root, NULL, &err);
    uint32_t cr = niff_add_chain_root(f, n, root, &err);
    uint32_t j0 = niff_add_joint(f, n, NIFF2_1ST_JOINT, 2.0f, NIFF_TAG_CHAIN_ROOT_LIST, cr, &err);
    uint32_t j1 = niff_add_joint(f, n, NIFF2_2ND_JOINT | NIFF2_JOINT_DOWN, 1.5f,
                                 NIFF_TAG_JOINT_LIST, j0, &err);
    uint32_t eff = niff_add_effector(f, n, j1, &err);
    CHECK_EQ_U32(niff_add_ik_obj(f, NIFF_TAG_JOINT_LIST, j0, bone, &err), 0);
    CHECK_EQ_U32(niff_add_ik_obj(f, NIFF_TAG_EFFECTOR_LIST, eff, bone, &err), 0);
    CHECK_EQ_U32(niff_add_ik_obj(f, NIFF_TAG_OBJ_LIST, 0, bone, &err), NIFF_NONE);
    CHECK_EQ_U32(niff_add_joint(f, n, 0, 1.0f, NIFF_TAG_CHAIN_ROOT_LIST, 5, &err), NIFF_NONE);
    niff_file *g = round_trip(f, NULL);
    if (g) {
        CHECK_EQ_U32(g->obj_list.obj[0].obj_chain_root_link_num, 1);
        CHECK_EQ_U32(g->obj_list.obj[0].obj_chain_root_link[0], cr);
        CHECK_EQ_U32(g->chain_root_list.chain_root[0].joint_index, j0);
        CHECK_EQ_U32(g->joint_list.joint_num, 2);
        CHECK_EQ_U32(g->joint_list.joint[0].joint_index, j1);
        CHECK_EQ_U32(g->joint_list.joint[0].effector_index, NIFF_NONE);
        CHECK_EQ_U32(g->joint_list.joint[1].joint_type, 0x10001);
        CHECK_EQ_U32(g->joint_list.joint[1].joint_index, NIFF_NONE);
        CHECK_EQ_U32(g->joint_list.joint[1].effector_index, eff);
        CHECK_EQ_U32(float_bits_(g->joint_list.joint[1].joint_length), float_bits_(1.5f));
        CHECK_EQ_U32(float_bits_(g->joint_list.joint[0].resplane_axis_z), float_bits_(1.0f));
        CHECK_EQ_U32(g->joint_list.joint[0].obj_num, 1);
        CHECK_EQ_U32(g->joint_list.joint[0].obj_index[0], bone);
        CHECK_EQ_U32(g->effector_list.effector[0].effector_type, 1);
        CHECK_EQ_U32(g->effector_list.effector[0].obj_index[0], bone);
    }
    niff_free(g);
    niff_free(f);
}

/* ---- the arm ------------------------------------------------------------------------------ */

static void check_arm_objects(const niff_file *g)
{
    CHECK_EQ_U32(g->file_header.version, 0x7f000200);
    CHECK_EQ_U32(g->obj_list.obj_num, 3);
    CHECK_STR(name_at(g, g->obj_list.obj[0].obj_name_index), "shoulder");
    CHECK_STR(name_at(g, g->obj_list.obj[1].obj_name_index), "elbow");
    CHECK_STR(name_at(g, g->obj_list.obj[2].obj_name_index), "arm_skin");
    CHECK_EQ_U32(g->scene_list.scene_obj_link_num, 2);
    CHECK_EQ_U32(g->scene_list.scene_obj_link_index[0], 0);
    CHECK_EQ_U32(g->scene_list.scene_obj_link_index[1], 2);
    CHECK_EQ_U32(g->obj_list.obj[0].obj_child_num, 1);
    CHECK_EQ_U32(g->obj_list.obj[0].obj_child_link[0], 1);
    CHECK_EQ_U32(g->obj_list.obj[0].obj_parent_link, NIFF_NONE);
    CHECK_EQ_U32(g->obj_list.obj[1].obj_parent_link, 0);
    CHECK_EQ_U32(g->obj_list.obj[1].obj_child_num, 0);
    CHECK_EQ_U32(g->obj_list.obj[2].obj_shape_link, 0);
    CHECK_EQ_U32(g->obj_list.obj[2].obj_type, NIFF_OBJ_TYPE_3D);
    CHECK_EQ_U32(g->obj_list.obj[0].obj_shape_link, NIFF_NONE);
    CHECK_EQ_U32(g->anim_list.anim_group_num, 3);
    for (uint32_t i = 0; i < 3; i++) {
        const niff_anim_group *a = &g->anim_list.anim_group[g->obj_list.obj[i].obj_anim_link];
        CHECK_EQ_U32(a->anim_num, 1);
        CHECK_EQ_U32(a->anim_rot_mtx_order, NIFF_ANIM_ROT_ORDER_XYZ);
        CHECK_EQ_U32(a->anim[0].anim_tag, NIFF_TAG_ANIM_STATIC);
        CHECK_EQ_U32(float_bits_(a->anim[0].translate_x), float_bits_(i == 1 ? 2.0f : 0.0f));
        CHECK_EQ_U32(float_bits_(a->anim[0].rotate_axis_z), 0);
        CHECK_EQ_U32(float_bits_(a->anim[0].scale_y), float_bits_(1.0f));
    }
}

static void check_arm_counts(const niff_file *g)
{
    CHECK_EQ_U32(g->vtx_list.vtx_group_num, 13);
    CHECK_EQ_U32(g->vector_list.vtx_nv_group_num, 13);
    CHECK_EQ_U32(g->vector_list.tri_nv_group_num, 13);
    CHECK_EQ_U32(g->color_list.vtx_color_group_num, 5);
    CHECK_EQ_U32(g->color_list.tri_color_group_num, 5);
    CHECK_EQ_U32(g->st_list.st_group_num, 4);
    CHECK_EQ_U32(g->weight_list.weight_group_num, 2);
    CHECK_EQ_U32(g->envelope_list.envelope_num, 1);
    const niff_envelope *e = &g->envelope_list.envelope[0];
    CHECK_STR(name_at(g, e->envelope_name_index), "arm_envelope");
    CHECK_EQ_U32(e->full_weighted_part_num, 2);
    CHECK_EQ_U32(e->weighted_part_num, 1);
    CHECK_EQ_U32(e->morph_part_num, 1);
    CHECK_EQ_U32(e->envelope_tri_num, 48);
    CHECK_EQ_U32(g->shape_list.shape_num, 1);
    CHECK_EQ_U32(g->shape_list.shape[0].kind_of_node_for_geometry, NIFF_TAG_ENVELOPE);
    CHECK_EQ_U32(g->shape_list.shape[0].shape_tri_link, 0);
    CHECK_EQ_U32(g->shape_list.shape[0].shape_mat_link, 0);
    CHECK_EQ_U32(g->shape_list.shape[0].shape_part_num, 1);
    CHECK_EQ_U32(g->part_list.part_num, 1);
    CHECK_EQ_U32(g->part_list.part[0].part_tri_num, 48);
    CHECK_EQ_U32(g->part_list.part[0].tri_index[47], 47);
    CHECK_EQ_U32(g->part_list.part[0].tri_group_index, 0);
    CHECK_EQ_U32(g->mat_list.mat_num, 1);
    CHECK_EQ_U32(g->tri_list.tri_group_num, 0);
}

static void check_arm_full_weighted(const niff_file *g)
{
    const niff_envelope *e = &g->envelope_list.envelope[0];
    const niff_full_weighted_part *up = &e->full_weighted_part[0],
                                  *fore = &e->full_weighted_part[1];
    CHECK_STR(name_at(g, up->full_weighted_part_name_index), "upper_arm");
    CHECK_STR(name_at(g, fore->full_weighted_part_name_index), "forearm");
    CHECK_EQ_U32(up->kind_of_transform_node_full, NIFF_TAG_OBJ_LIST);
    CHECK_EQ_U32(up->transform_node_index_full, 0);
    CHECK_EQ_U32(fore->transform_node_index_full, 1);
    CHECK_EQ_U32(up->external_transform_obj_name_index, NIFF_NONE);
    CHECK_EQ_U32(up->full_weighted_vtx_group_index, 0);
    CHECK_EQ_U32(fore->full_weighted_vtx_group_index, 12);
    CHECK_EQ_U32(fore->full_weighted_st_group_index, 3);
    CHECK_EQ_U32(fore->full_weighted_vtx_color_group_index, 4);
    const niff_vtx_group *uv = &g->vtx_list.vtx_group[0], *fv = &g->vtx_list.vtx_group[12];
    CHECK_EQ_U32(uv->vtx_num, 8);
    CHECK_VTX(uv->vtx[0], 0.0f, 0.5f, 0.0f);
    CHECK_VTX(uv->vtx[5], 1.0f, 0.0f, 0.5f);
    CHECK_VTX(uv->vtx[6], 1.0f, -0.5f, 0.0f);
    /* the forearm is stored in the elbow's space: world x - 2 */
    CHECK_VTX(fv->vtx[0], 1.0f, 0.5f, 0.0f);
    CHECK_VTX(fv->vtx[7], 2.0f, 0.0f, -0.5f);
    CHECK_VEC(g->vector_list.vtx_nv_group[0].vtx_nv[3], 0.0f, 0.0f, -1.0f);
    CHECK_VEC(g->vector_list.vtx_nv_group[12].vtx_nv[4], 0.0f, 1.0f, 0.0f);
    const float s = (float)sqrt(0.5);
    CHECK_EQ_U32(g->vector_list.tri_nv_group[0].tri_nv_num, 16);
    CHECK_VEC(g->vector_list.tri_nv_group[0].tri_nv[0], 0.0f, s, s);
    CHECK_VEC(g->vector_list.tri_nv_group[0].tri_nv[5], 0.0f, -s, -s);
    const niff_color *red = &g->color_list.vtx_color_group[0].vtx_color[7];
    CHECK_EQ_U32(float_bits_(red->red_component), float_bits_(1.0f));
    CHECK_EQ_U32(float_bits_(red->green_component), 0);
    CHECK_EQ_U32(float_bits_(g->color_list.tri_color_group[0].tri_color[15].red_component),
                 float_bits_(0.5f));
    const niff_st_group *st = &g->st_list.st_group[3];
    CHECK_EQ_U32(st->st_num, 10);
    CHECK_EQ_U32(float_bits_(st->st[9].s_texture_coordinate), float_bits_(1.0f));
    CHECK_EQ_U32(float_bits_(st->st[9].t_texture_coordinate), float_bits_(1.0f));
    CHECK_EQ_U32(float_bits_(st->st[2].s_texture_coordinate), float_bits_(0.75f));
    CHECK_EQ_U32(float_bits_(st->st[2].t_texture_coordinate), float_bits_(0.5f));
}

static void check_arm_weighted(const niff_file *g)
{
    const niff_weighted_part *p = &g->envelope_list.envelope[0].weighted_part[0];
    CHECK_STR(name_at(g, p->weighted_part_name_index), "elbow_blend");
    CHECK_EQ_U32(p->affected_node_num, 2);
    CHECK_EQ_U32(p->external_affected_obj_num, 0);
    CHECK_EQ_U32(p->kind_of_affected_node[1], NIFF_TAG_OBJ_LIST);
    CHECK_EQ_U32(p->affected_node_index[0], 0);
    CHECK_EQ_U32(p->affected_node_index[1], 1);
    CHECK_EQ_U32(p->weight_st_group_index, 1);
    static const uint32_t vtx[2] = {1, 2}, color[2] = {1, 2}, weight[2] = {0, 1};
    for (int j = 0; j < 2; j++) {
        CHECK_EQ_U32(p->weight_vtx_group_index[j], vtx[j]);
        CHECK_EQ_U32(p->weight_vtx_nv_group_index[j], vtx[j]);
        CHECK_EQ_U32(p->weight_tri_nv_group_index[j], vtx[j]);
        CHECK_EQ_U32(p->weight_vtx_color_group_index[j], color[j]);
        CHECK_EQ_U32(p->weight_tri_color_group_index[j], color[j]);
        CHECK_EQ_U32(p->weight_group_index[j], weight[j]);
    }
    /* the same vertex in each node's space: x = 1.5 and 2.5 in the world */
    const niff_vtx *s = g->vtx_list.vtx_group[1].vtx, *e = g->vtx_list.vtx_group[2].vtx;
    CHECK_VTX(s[0], 1.5f, 0.5f, 0.0f);
    CHECK_VTX(e[0], -0.5f, 0.5f, 0.0f);
    CHECK_VTX(s[5], 2.5f, 0.0f, 0.5f);
    CHECK_VTX(e[5], 0.5f, 0.0f, 0.5f);
    const float *ws = g->weight_list.weight_group[0].weight,
                *we = g->weight_list.weight_group[1].weight;
    CHECK_EQ_U32(g->weight_list.weight_group[0].weight_num, 8);
    CHECK_STR(name_at(g, g->weight_list.weight_group[1].weight_group_name_index),
              "elbow_blend_weight_elbow");
    for (int i = 0; i < 8; i++) {
        CHECK_EQ_U32(float_bits_(ws[i]), float_bits_(i < 4 ? 75.0f : 25.0f));
        CHECK_EQ_U32(float_bits_(we[i]), float_bits_(i < 4 ? 25.0f : 75.0f));
    }
    CHECK_EQ_U32(float_bits_(g->color_list.vtx_color_group[2].vtx_color[0].green_component),
                 float_bits_(1.0f));
}

static void check_arm_morph(const niff_file *g)
{
    const niff_morph_part *p = &g->envelope_list.envelope[0].morph_part[0];
    CHECK_STR(name_at(g, p->morph_part_name_index), "elbow_morph");
    CHECK_EQ_U32(p->table_num, 9);
    CHECK_EQ_U32(p->kind_of_node0, NIFF_TAG_OBJ_LIST);
    CHECK_EQ_U32(p->node_index0, 0);
    CHECK_EQ_U32(p->node_index1, 1);
    CHECK_EQ_U32(p->morph_st_group_index, 2);
    for (uint32_t t = 0; t < 9; t++) {
        CHECK_EQ_U32(p->morph_vtx_group_index[t], 3 + t);
        CHECK_EQ_U32(p->morph_vtx_nv_group_index[t], 3 + t);
        CHECK_EQ_U32(p->morph_tri_nv_group_index[t], 3 + t);
        CHECK_EQ_U32(p->morph_vtx_color_group_index[t], 3);
        CHECK_EQ_U32(p->morph_tri_color_group_index[t], 3);
        CHECK_EQ_U32(g->vtx_list.vtx_group[3 + t].vtx_num, 4);
        CHECK_EQ_U32(g->vector_list.tri_nv_group[3 + t].tri_nv_num, 8);
    }
    const niff_vtx *t0 = g->vtx_list.vtx_group[3].vtx, *t8 = g->vtx_list.vtx_group[11].vtx;
    CHECK_VTX(t0[0], 2.0f, 0.5f, 0.0f);
    CHECK_VTX(t0[3], 2.0f, 0.0f, -0.5f);
    /* 180 degrees: the ring has turned by 90 about the elbow */
    CHECK_VTX(t8[0], 1.5f, 0.0f, 0.0f);
    CHECK_VTX(t8[1], 2.0f, 0.0f, 0.5f);
    CHECK_VTX(t8[2], 2.5f, 0.0f, 0.0f);
    CHECK_VEC(g->vector_list.vtx_nv_group[11].vtx_nv[0], -1.0f, 0.0f, 0.0f);
    CHECK_VEC(g->vector_list.vtx_nv_group[11].vtx_nv[2], 1.0f, 0.0f, 0.0f);
    /* 90 degrees (table 4): turned by 45 */
    const niff_vtx *t4 = g->vtx_list.vtx_group[7].vtx;
    CHECK_NEAR(t4[0].x_coordinate, 2.0 - 0.5 * sqrt(0.5), 1e-6);
    CHECK_NEAR(t4[0].y_coordinate, 0.5 * sqrt(0.5), 1e-6);
    CHECK_EQ_U32(float_bits_(t4[0].z_coordinate), 0);
    CHECK_NEAR(g->vector_list.vtx_nv_group[7].vtx_nv[0].x_vector, -sqrt(0.5), 1e-6);
    /* every table entry keeps the ring's radius 0.5 around the elbow */
    for (uint32_t t = 0; t < 9; t++)
        for (int k = 0; k < 4; k++) {
            const niff_vtx *v = &g->vtx_list.vtx_group[3 + t].vtx[k];
            double dx = v->x_coordinate - 2.0, dy = v->y_coordinate, dz = v->z_coordinate;
            CHECK_NEAR(sqrt(dx * dx + dy * dy + dz * dz), 0.5, 1e-6);
        }
}

static void check_arm_tris(const niff_file *g)
{
    const niff_envelope *e = &g->envelope_list.envelope[0];
    for (uint32_t i = 0; i < 48; i++) CHECK_EQ_U32(e->envelope_tri[i].this_envelope_tri_index, i);
    /* tri 8: segment 1 (x 1 -> 1.5), owned by the upper arm, reaching into the WeightedPart */
    const niff_envelope_tri *t = &e->envelope_tri[8];
    CHECK_EQ_U32(t->kind_of_envelope_for_tri, NIFF_TAG_FULL_WEIGHTED_PART);
    CHECK_EQ_U32(t->envelope_part_index_for_tri, 0);
    CHECK_EQ_U32(t->tri_nv_index, 8);
    CHECK_EQ_U32(t->weight_index_tri, NIFF_NONE);
    CHECK_EQ_U32(t->envelope_vtx[0].vtx_index, 4);
    CHECK_EQ_U32(t->envelope_vtx[1].vtx_index, 5);
    CHECK_EQ_U32(t->envelope_vtx[2].kind_of_envelope_part, NIFF_TAG_WEIGHTED_PART);
    CHECK_EQ_U32(t->envelope_vtx[2].vtx_index, 1);
    CHECK_EQ_U32(t->envelope_vtx[2].weight_index, 1);
    CHECK_EQ_U32(t->envelope_vtx[0].weight_index, NIFF_NONE);
    /* tri 16: segment 2, owned by the WeightedPart, last corner in the MorphPart */
    t = &e->envelope_tri[16];
    CHECK_EQ_U32(t->kind_of_envelope_for_tri, NIFF_TAG_WEIGHTED_PART);
    CHECK_EQ_U32(t->tri_nv_index, 0);
    CHECK_EQ_U32(t->envelope_vtx[2].kind_of_envelope_part, NIFF_TAG_MORPH_PART);
    CHECK_EQ_U32(t->envelope_vtx[2].weight_index, NIFF_NONE);
    CHECK_EQ_U32(t->weight_index_tri, 1);
    /* tri 24: segment 3, owned by the MorphPart */
    t = &e->envelope_tri[24];
    CHECK_EQ_U32(t->kind_of_envelope_for_tri, NIFF_TAG_MORPH_PART);
    CHECK_EQ_U32(t->tri_color_index, 0);
    CHECK_EQ_U32(t->envelope_vtx[2].vtx_index, 5);
    CHECK_EQ_U32(t->weight_index_tri, 5);
    CHECK_EQ_U32(e->envelope_tri[33].tri_nv_index, 9); /* 2nd WeightedPart segment */
    CHECK_EQ_U32(e->envelope_tri[47].envelope_part_index_for_tri, 1);
    CHECK_EQ_U32(e->envelope_tri[47].tri_nv_index, 7);
    /* tri 7 closes the tube: its corner on corner 0 of ring 1 uses t = 1 */
    t = &e->envelope_tri[7];
    CHECK_EQ_U32(t->envelope_vtx[1].vtx_index, 4);
    CHECK_EQ_U32(t->envelope_vtx[1].st_index, 9);
    CHECK_EQ_U32(t->envelope_vtx[0].st_index, 3);
}

/* Rest position of a corner in the world: the nodes are unrotated, the
 * shoulder at x = 0 and the elbow at x = 2. */
static void arm_rest_world(const niff_file *g, const niff_envelope_vtx *v, double out[3])
{
    const niff_envelope *e = &g->envelope_list.envelope[0];
    static const double node_x[2] = {0, 2};
    memset(out, 0, 3 * sizeof *out);
    if (v->kind_of_envelope_part == NIFF_TAG_WEIGHTED_PART) {
        const niff_weighted_part *p = &e->weighted_part[v->envelope_part_index];
        for (uint32_t j = 0; j < p->affected_node_num; j++) {
            const niff_vtx *x =
                &g->vtx_list.vtx_group[p->weight_vtx_group_index[j]].vtx[v->vtx_index];
            double w =
                g->weight_list.weight_group[p->weight_group_index[j]].weight[v->weight_index] / 100;
            out[0] += w * (x->x_coordinate + node_x[p->affected_node_index[j]]);
            out[1] += w * x->y_coordinate;
            out[2] += w * x->z_coordinate;
        }
        return;
    }
    const niff_vtx *x;
    double node = 0;
    if (v->kind_of_envelope_part == NIFF_TAG_MORPH_PART) {
        x = &g->vtx_list.vtx_group[e->morph_part[0].morph_vtx_group_index[0]].vtx[v->vtx_index];
    } else {
        const niff_full_weighted_part *p = &e->full_weighted_part[v->envelope_part_index];
        x = &g->vtx_list.vtx_group[p->full_weighted_vtx_group_index].vtx[v->vtx_index];
        node = node_x[p->transform_node_index_full];
    }
    out[0] = x->x_coordinate + node, out[1] = x->y_coordinate, out[2] = x->z_coordinate;
}

/* Every triangle, put together from its three parts at rest, lies on the
 * tube (|y| + |z| = 0.5 at x in the ring list), winds outwards and matches
 * the face normal stored for it by its owner. */
static void check_arm_geometry(const niff_file *g)
{
    const niff_envelope *e = &g->envelope_list.envelope[0];
    for (uint32_t i = 0; i < e->envelope_tri_num; i++) {
        const niff_envelope_tri *t = &e->envelope_tri[i];
        double p[3][3];
        for (int c = 0; c < 3; c++) {
            arm_rest_world(g, &t->envelope_vtx[c], p[c]);
            CHECK_NEAR(fabs(p[c][1]) + fabs(p[c][2]), 0.5, 1e-6);
            CHECK_NEAR(p[c][0], arm_ring_x[i / 8 + (p[c][0] > arm_ring_x[i / 8] + 0.01)], 1e-6);
        }
        double a[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
        double b[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
        double n[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                       a[0] * b[1] - a[1] * b[0]};
        double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        double centre[3] = {0, (p[0][1] + p[1][1] + p[2][1]) / 3,
                            (p[0][2] + p[1][2] + p[2][2]) / 3};
        CHECK(n[1] * centre[1] + n[2] * centre[2] > 0); /* outwards */
        uint32_t group;
        switch (t->kind_of_envelope_for_tri) {
        case NIFF_TAG_FULL_WEIGHTED_PART:
            group = e->full_weighted_part[t->envelope_part_index_for_tri]
                        .full_weighted_tri_nv_group_index;
            break;
        case NIFF_TAG_WEIGHTED_PART:
            group = e->weighted_part[0].weight_tri_nv_group_index[0];
            break;
        default: group = e->morph_part[0].morph_tri_nv_group_index[0]; break;
        }
        const niff_vector *s = &g->vector_list.tri_nv_group[group].tri_nv[t->tri_nv_index];
        CHECK_NEAR(s->x_vector, n[0] / len, 1e-6);
        CHECK_NEAR(s->y_vector, n[1] / len, 1e-6);
        CHECK_NEAR(s->z_vector, n[2] / len, 1e-6);
    }
}

static void test_arm(void)
{
    niff_error err;
    niff_file *f = make_arm(&err);
    if (!f) TEST_FAIL_("make_arm: %s: %s", err.path, err.message);
    if (!f) return;
    bytes b1, b2;
    niff_file *g = round_trip(f, &b1);
    if (g) {
        check_arm_objects(g);
        check_arm_counts(g);
        check_arm_full_weighted(g);
        check_arm_weighted(g);
        check_arm_morph(g);
        check_arm_tris(g);
        check_arm_geometry(g);
        /* read -> write gives the same bytes */
        b2 = write_model(g);
        CHECK_EQ_U64(b2.size, b1.size);
        if (b2.size == b1.size) CHECK_MEM(b1.data, b2.data, b1.size);
        free(b2.data);
    }
    /* writing twice, and building twice, gives the same bytes */
    b2 = write_model(f);
    CHECK(b2.size == b1.size && memcmp(b1.data, b2.data, b1.size) == 0);
    free(b2.data);
    niff_file *f2 = make_arm(&err);
    b2 = f2 ? write_model(f2) : (bytes){NULL, 0};
    CHECK(b2.size == b1.size && memcmp(b1.data, b2.data, b1.size) == 0);
    free(b2.data);
    free(b1.data);
    niff_free(f2);
    niff_free(g);
    niff_free(f);
}

/* ---- the NIFF 1.0 cube ---------------------------------------------------------------- */

static void test_cube(void)
{
    niff_error err;
    niff_file *f = make_cube_niff1(&err);
    if (!f) TEST_FAIL_("make_cube_niff1: %s: %s", err.path, err.message);
    if (!f) return;
    bytes b;
    niff_file *g = round_trip(f, &b);
    if (g) {
        CHECK_EQ_U32(g->file_header.version, 0x7f000100);
        CHECK_EQ_U32(g->list_order_num, 19);
        CHECK_EQ_U32(g->obj_list.obj_num, 1);
        CHECK_EQ_U32(g->obj_list.obj[0].obj_shape_link, 0);
        CHECK_EQ_U32(float_bits_(g->anim_list.anim_group[0].anim[0].translate_y),
                     float_bits_(0.5f));
        CHECK_EQ_U32(g->vtx_list.vtx_group[0].vtx_num, 8);
        CHECK_VTX(g->vtx_list.vtx_group[0].vtx[0], -0.5f, -0.5f, -0.5f);
        CHECK_VTX(g->vtx_list.vtx_group[0].vtx[6], -0.5f, 0.5f, 0.5f);
        CHECK_EQ_U32(g->vector_list.vtx_nv_group[0].vtx_nv_num, 6);
        CHECK_EQ_U32(g->vector_list.tri_nv_group[0].tri_nv_num, 12);
        CHECK_VEC(g->vector_list.tri_nv_group[0].tri_nv[11], 0.0f, 0.0f, -1.0f);
        CHECK_EQ_U32(g->color_list.vtx_color_group[0].vtx_color_num, 8);
        CHECK_EQ_U32(float_bits_(g->color_list.vtx_color_group[0].vtx_color[5].blue_component),
                     float_bits_(1.0f));
        CHECK_EQ_U32(g->st_list.st_group[0].st_num, 4);
        const niff_tri_group *tg = &g->tri_list.tri_group[0];
        CHECK_STR(name_at(g, tg->tri_group_name_index), "cube_tris");
        CHECK_EQ_U32(tg->tri_num, 12);
        CHECK_EQ_U32(tg->vtx.group_index[0], 0);
        CHECK_EQ_U32(tg->st.group_index[0], 0);
        const niff_tri *t = &tg->tri[3]; /* 2nd triangle of the -X face (0, 4, 6, 2) */
        CHECK_EQ_U32(t->this_tri_index, 3);
        CHECK_EQ_U32(t->vtx_index0, 0);
        CHECK_EQ_U32(t->vtx_index1, 6);
        CHECK_EQ_U32(t->vtx_index2, 2);
        CHECK_EQ_U32(t->vtx_nv_index1, 1);
        CHECK_EQ_U32(t->st_index2, 3);
        CHECK_EQ_U32(t->tri_nv_index, 3);
        CHECK_EQ_U32(g->shape_list.shape[0].shape_tri_link, 0);
        CHECK_EQ_U32(g->part_list.part[0].tri_group_index, 0);
        CHECK_EQ_U32(g->part_list.part[0].part_tri_num, 12);
        CHECK_EQ_U32(g->mat_list.mat[0].mat_color_type0, NIFF_MAT_CC_NIFF_PRIM);
        CHECK_EQ_U32(g->mat_list.mat[0].mat_alpha_type1, NIFF_MAT_CC_NIFF_PRIM_ALPHA);
        /* every triangle winds outwards along its stored normal */
        for (uint32_t i = 0; i < 12; i++) {
            const niff_tri *r = &tg->tri[i];
            const niff_vtx *v = g->vtx_list.vtx_group[0].vtx;
            const niff_vtx *p0 = &v[r->vtx_index0], *p1 = &v[r->vtx_index1],
                           *p2 = &v[r->vtx_index2];
            float a[3] = {p1->x_coordinate - p0->x_coordinate, p1->y_coordinate - p0->y_coordinate,
                          p1->z_coordinate - p0->z_coordinate};
            float c[3] = {p2->x_coordinate - p0->x_coordinate, p2->y_coordinate - p0->y_coordinate,
                          p2->z_coordinate - p0->z_coordinate};
            const niff_vector *n = &g->vector_list.tri_nv_group[0].tri_nv[r->tri_nv_index];
            CHECK_NEAR(a[1] * c[2] - a[2] * c[1], n->x_vector, 1e-6);
            CHECK_NEAR(a[2] * c[0] - a[0] * c[2], n->y_vector, 1e-6);
            CHECK_NEAR(a[0] * c[1] - a[1] * c[0], n->z_vector, 1e-6);
        }
        bytes b2 = write_model(g);
        CHECK(b2.size == b.size && memcmp(b.data, b2.data, b.size) == 0);
        free(b2.data);
    }
    free(b.data);
    niff_free(g);
    niff_free(f);
}

/* The colour combiner of a built Mat (docs/decisions.md "A built Mat shows
 * its colour"): niff_add_mat's shows the primitive colour in both cycles and
 * under fog, the first niff_add_mat_tex multiplies TEX0 into every
 * MAT_TYPE_NIFF word (not NIFF_NONE ones), the second adds nothing, and an
 * N64 combiner is the caller's. The words survive writing and reading. */
static void test_mat_combiner(void)
{
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    CHECK(f != NULL);
    if (!f) return;
    uint32_t name = niff_add_name(f, "m", &err);
    static const niff_color red = {1, 0, 0, 0.5f};
    uint32_t plain = niff_add_mat(f, name, &red, &err);
    uint32_t textured = niff_add_mat(f, name, &red, &err);
    uint32_t vtx = niff_add_mat(f, name, NULL, &err);
    uint32_t n64 = niff_add_mat(f, name, NULL, &err);
    CHECK_EQ_U32(n64, 3);
    const uint32_t prim = NIFF_MAT_CC_NIFF_PRIM, prim_a = NIFF_MAT_CC_NIFF_PRIM_ALPHA;
    const uint32_t tex = NIFF_MAT_CC_NIFF_TEX0, tex_a = NIFF_MAT_CC_NIFF_TEX0_ALPHA;
    niff_mat *m = &f->mat_list.mat[plain];
    CHECK_EQ_U32(m->mat_type, NIFF_MAT_TYPE_NIFF);
    CHECK_EQ_U32(m->mat_color_type0, 0x4);
    CHECK_EQ_U32(m->mat_color_type1, 0x4);
    CHECK_EQ_U32(m->mat_alpha_type0, 0x40000);
    CHECK_EQ_U32(m->mat_alpha_type1, 0x40000);
    CHECK_EQ_U32(m->mat_type_for_fog, NIFF_MAT_TYPE_NIFF);
    CHECK_EQ_U32(m->mat_color_type0_for_fog, prim);
    CHECK_EQ_U32(m->mat_color_type1_for_fog, prim);
    CHECK_EQ_U32(m->mat_alpha_type0_for_fog, prim_a);
    CHECK_EQ_U32(m->mat_alpha_type1_for_fog, prim_a);
    /* vertex colours chosen by the caller, cycle 1 unused */
    m = &f->mat_list.mat[vtx];
    m->mat_color_type0 = NIFF_MAT_CC_NIFF_VTX;
    m->mat_alpha_type0 = NIFF_MAT_CC_NIFF_VTX_ALPHA;
    m->mat_color_type1 = m->mat_alpha_type1 = NIFF_NONE;
    /* a MAT_TYPE_N64 combiner (bathroom.niff's TEXEL0 x SHADE words) */
    m = &f->mat_list.mat[n64];
    m->mat_type = m->mat_type_for_fog = NIFF_MAT_TYPE_N64;
    m->mat_color_type0 = m->mat_color_type0_for_fog = 0x010f040f;
    m->mat_alpha_type0 = m->mat_alpha_type0_for_fog = 0x0f0f0f04;
    m->mat_color_type1 = m->mat_alpha_type1 = 0xffffffff;
    uint8_t px[16] = {0};
    uint32_t img = niff_add_tex_img(f, px, 2, 2, &err);
    uint32_t t = niff_add_tex(f, name, img, 2, 2, NIFF_TEX_FORM_RGBA | NIFF_TEX_DEPTH_16,
                              NIFF_TEX_WRAP, NIFF_TEX_WRAP, &err);
    CHECK_EQ_U32(t, 0);
    for (uint32_t i = textured; i <= n64; i++) CHECK_EQ_U32(niff_add_mat_tex(f, i, t, &err), 0);
    CHECK_EQ_U32(niff_add_mat_tex(f, textured, t, &err), 1); /* the second: no TEX1 */
    bytes b;
    niff_file *g = round_trip(f, &b);
    CHECK(g != NULL);
    if (g) {
        m = &g->mat_list.mat[plain];
        CHECK_EQ_U32(m->mat_color_type0, prim);
        CHECK_EQ_U32(m->mat_alpha_type1_for_fog, prim_a);
        m = &g->mat_list.mat[textured];
        CHECK_EQ_U32(m->tex_num, 2);
        CHECK_EQ_U32(m->mat_color_type0, 0xc); /* as bathroom.niff's textured Mat */
        CHECK_EQ_U32(m->mat_color_type1, prim | tex);
        CHECK_EQ_U32(m->mat_alpha_type0, 0xc0000);
        CHECK_EQ_U32(m->mat_alpha_type1, prim_a | tex_a);
        CHECK_EQ_U32(m->mat_color_type0_for_fog, prim | tex);
        CHECK_EQ_U32(m->mat_color_type1_for_fog, prim | tex);
        CHECK_EQ_U32(m->mat_alpha_type0_for_fog, prim_a | tex_a);
        CHECK_EQ_U32(m->mat_alpha_type1_for_fog, prim_a | tex_a);
        m = &g->mat_list.mat[vtx];
        CHECK_EQ_U32(m->mat_color_type0, 0x9); /* VTX | TEX0 */
        CHECK_EQ_U32(m->mat_alpha_type0, 0x90000);
        CHECK_EQ_U32(m->mat_color_type1, NIFF_NONE);
        CHECK_EQ_U32(m->mat_alpha_type1, NIFF_NONE);
        CHECK_EQ_U32(m->mat_color_type0_for_fog, prim | tex); /* fog kept niff_add_mat's */
        m = &g->mat_list.mat[n64];
        CHECK_EQ_U32(m->mat_color_type0, 0x010f040f);
        CHECK_EQ_U32(m->mat_alpha_type0, 0x0f0f0f04);
        CHECK_EQ_U32(m->mat_color_type1, 0xffffffff);
        CHECK_EQ_U32(m->mat_color_type0_for_fog, 0x010f040f);
        CHECK_EQ_U32(m->mat_color_type1_for_fog, prim); /* N64 words are the caller's */
    }
    free(b.data);
    niff_free(g);
    niff_free(f);
}

/* What the builder makes passes the checker without a single diagnostic. */
static void check_clean(niff_file *f, const char *what)
{
    niff_check_result r;
    CHECK(f != NULL);
    if (!f) return;
    CHECK_EQ_INT(niff_check(f, NULL, &r), 0);
    if (r.error_num + r.warning_num) {
        char line[512];
        niff_check_format(&r.diag[0], line, sizeof line);
        TEST_FAIL_("%s: %u errors, %u warnings, first: %s", what, r.error_num, r.warning_num, line);
    }
    niff_diag_list_free(&r);
    niff_free(f);
}

static void test_checker_accepts(void)
{
    niff_error err;
    check_clean(niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_1_0), &err), "empty NIFF 1.0");
    check_clean(niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err), "empty NIFF 2.0");
    check_clean(make_arm(&err), "arm");
    check_clean(make_arm_bend(&err), "arm_bend");
    check_clean(make_cube_niff1(&err), "cube");
}

/* The committed examples/ files are what make_examples writes today. */
static void test_committed_examples(void)
{
    static const char *const files[3] = {"arm.niff", "arm_bend.niff", "cube_niff1.niff"};
    niff_file *(*const make[3])(niff_error *) = {make_arm, make_arm_bend, make_cube_niff1};
    for (int i = 0; i < 3; i++) {
        char path[1024];
        niff_error err;
        snprintf(path, sizeof path, "%s/examples/%s", NIFF_SOURCE_DIR, files[i]);
        bytes disk = {NULL, 0};
        disk.data = read_file(path, &disk.size);
        niff_file *f = make[i](&err);
        bytes built = f ? write_model(f) : (bytes){NULL, 0};
        if (disk.size != built.size || memcmp(disk.data, built.data, built.size) != 0)
            TEST_FAIL_("%s differs from what make_examples writes (run make_examples %s/examples)",
                       path, NIFF_SOURCE_DIR);
        free(disk.data);
        free(built.data);
        niff_free(f);
    }
}

int main(void)
{
    RUN(test_new_niff2);
    RUN(test_new_niff1);
    RUN(test_new_bad_version);
    RUN(test_name_padding);
    RUN(test_name_rules);
    RUN(test_many_names);
    RUN(test_max_alloc);
    RUN(test_obj_links_and_limits);
    RUN(test_niff2_only);
    RUN(test_read_model_refused);
    RUN(test_weighted_part_alignment);
    RUN(test_morph_part_rules);
    RUN(test_ik_chain);
    RUN(test_arm);
    RUN(test_cube);
    RUN(test_mat_combiner);
    RUN(test_checker_accepts);
    RUN(test_committed_examples);
    return test_summary();
}
