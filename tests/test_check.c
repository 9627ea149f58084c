/* The checker, rule by rule: each test breaks exactly one rule in a file
 * made with the builder (examples/make_examples.c: the arm, NIFF 2.0 with
 * every envelope part kind, and the NIFF 1.0 cube) -- by patching one word of
 * the written bytes, or by changing the model -- and asserts the code, the
 * byte offset and the field path of the diagnostic, that nothing else new is
 * reported, and that the writer refuses the broken model with the same code.
 * Offsets are found with the layout (niffi_field_offset on the model read
 * back from the bytes), and every patched word is read back at that offset
 * to prove the offset names the field. */
#define _POSIX_C_SOURCE 200809L /* for test_util.h */
#define NIFF_EXAMPLES_NO_MAIN
#include "../examples/make_examples.c"

#include <stdlib.h>

#include "format/layout.h"
#include "format/schema.h"
#include "format/write.h"
#include "niff/check.h"
#include "test.h"
#include "test_util.h"
#include "util/arena.h"

/* ---- fixtures ---------------------------------------------------------------- */

typedef struct bytes {
    uint8_t *data;
    size_t size;
    niff_file *g; /* the bytes read back: offsets for the expectations */
} bytes;

static niff_file *arm(void)
{
    niff_error err;
    niff_file *f = make_arm(&err);
    if (!f) TEST_FAIL_("make_arm: %s: %s", err.path, err.message);
    return f;
}

static niff_file *cube(void)
{
    niff_error err;
    niff_file *f = make_cube_niff1(&err);
    if (!f) TEST_FAIL_("make_cube_niff1: %s: %s", err.path, err.message);
    return f;
}

static bytes to_bytes(const niff_file *f)
{
    bytes b = {NULL, 0, NULL};
    niff_error err;
    if (!f || niffi_write_buffer(f, 0, NULL, &b.data, &b.size, &err) != 0) {
        TEST_FAIL_("niffi_write_buffer failed");
        return b;
    }
    b.g = niff_read_memory(b.data, b.size, NULL, &err);
    if (!b.g) TEST_FAIL_("read back: %s: %s", err.path, err.message);
    return b;
}

/* The bytes of a model made for one test (the model is freed). */
static bytes fresh(niff_file *f)
{
    bytes b = to_bytes(f);
    niff_free(f);
    return b;
}

static void bytes_free(bytes *b)
{
    free(b->data);
    niff_free(b->g);
    memset(b, 0, sizeof *b);
}

static uint32_t field_off(const niff_file *g, const niffi_type *t, const void *e, size_t member,
                          uint32_t index)
{
    uint32_t o = 0;
    if (!niffi_field_offset(g, t, e, member, index, &o)) TEST_FAIL_("no such field");
    return o;
}
#define OFF(g, T, e, ST, m, i) field_off(g, &T, e, offsetof(ST, m), i)

static uint32_t get_word(const bytes *b, uint32_t off)
{
    const uint8_t *p = b->data + off;
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

/* Patch the word at `off`, which must hold `was` (proving the offset). */
static void patch(bytes *b, uint32_t off, uint32_t was, uint32_t v)
{
    if (off + 4 > b->size) {
        TEST_FAIL_("offset 0x%x past the end", off);
        return;
    }
    CHECK_EQ_U32(get_word(b, off), was);
    uint8_t *p = b->data + off;
    p[0] = (uint8_t)(v >> 24), p[1] = (uint8_t)(v >> 16), p[2] = (uint8_t)(v >> 8),
    p[3] = (uint8_t)v;
}

static uint32_t f2u(float f)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    return u;
}

/* ---- expectations ------------------------------------------------------------ */

typedef struct want {
    niff_code code;
    uint32_t offset;
    const char *path;
} want;

static void print_diags(const niff_check_result *r)
{
    char line[700];
    for (uint32_t i = 0; i < r->diag_num; i++) {
        niff_check_format(&r->diag[i], line, sizeof line);
        fprintf(stderr, "    %s\n", line);
    }
}

static int in_baseline(const niff_check_result *base, const niff_error *d)
{
    for (uint32_t i = 0; base && i < base->diag_num; i++)
        if (base->diag[i].code == d->code && strcmp(base->diag[i].path, d->path) == 0) return 1;
    return 0;
}

/* Every wanted diagnostic is there (code, offset, path); anything else is a
 * diagnostic of the unbroken file or a warning that some group or node is
 * no longer referenced (the natural echo of re-pointing a reference). */
static void expect(const niff_check_result *r, const niff_check_result *base, const want *w, int n)
{
    int bad = 0;
    for (int k = 0; k < n; k++) {
        int found = 0;
        for (uint32_t i = 0; i < r->diag_num && !found; i++)
            found = r->diag[i].code == w[k].code && r->diag[i].has_offset &&
                    r->diag[i].offset == w[k].offset && strcmp(r->diag[i].path, w[k].path) == 0;
        if (!found) {
            char code[8];
            TEST_FAIL_("missing %s at 0x%06x %s", niff_code_name(w[k].code, code), w[k].offset,
                       w[k].path);
            bad = 1;
        }
    }
    for (uint32_t i = 0; i < r->diag_num; i++) {
        const niff_error *d = &r->diag[i];
        int wanted = 0;
        for (int k = 0; k < n; k++)
            wanted |= d->code == w[k].code && strcmp(d->path, w[k].path) == 0;
        if (wanted || in_baseline(base, d)) continue;
        if (d->code == NIFF_E_UNREFERENCED_GROUP || d->code == NIFF_E_UNREFERENCED_NODE) continue;
        /* after a reading error, how far check read on (tests/test_damage_lists.c) */
        if (d->code == NIFF_E_READ_ON) continue;
        char line[700];
        niff_check_format(d, line, sizeof line);
        TEST_FAIL_("unexpected %s", line);
        bad = 1;
    }
    /* NIFF_TEST_VERBOSE=1 shows what each test's file produces */
    if (bad || getenv("NIFF_TEST_VERBOSE")) print_diags(r);
}

/* The writer refuses `f` with the first wanted error when asked to check
 * (NIFF_WRITE_CHECK). With the default options it refuses a built model the
 * same way, and writes a model read from a file as it is (decisions.md). */
static void expect_refused(const niff_file *f, const want *w)
{
    niff_error err;
    memset(&err, 0, sizeof err);
    niff_write_opts check = {.flags = NIFF_WRITE_CHECK};
    size_t n = niff_write_memory(f, &check, NULL, 0, &err);
    CHECK_EQ_U64(n, 0);
    CHECK_EQ_INT(err.code, w->code);
    CHECK_EQ_U32(err.offset, w->offset);
    CHECK_STR(err.path, w->path);
    memset(&err, 0, sizeof err);
    n = niff_write_memory(f, NULL, NULL, 0, &err);
    if (f->file_header.file_size != 0) {
        CHECK(n > 0);
        return;
    }
    CHECK_EQ_U64(n, 0);
    CHECK_EQ_INT(err.code, w->code);
    CHECK_EQ_U32(err.offset, w->offset);
    CHECK_STR(err.path, w->path);
}

static niff_check_result base_arm, base_cube;

/* Check the bytes; if they read, the writer must refuse the model too
 * (when the first want is an error the writer does not recompute). */
static void expect_bytes(const bytes *b, const niff_check_result *base, const want *w, int n,
                         int refuse)
{
    niff_check_result r;
    niff_check_memory(b->data, b->size, NULL, &r);
    expect(&r, base, w, n);
    niff_diag_list_free(&r);
    if (!refuse) return;
    niff_error err;
    niff_file *m = niff_read_memory(b->data, b->size, NULL, &err);
    CHECK(m != NULL);
    if (m) expect_refused(m, &w[0]);
    niff_free(m);
}

/* Check a changed model; the offsets in `w` are those of its written bytes. */
static void expect_model(const niff_file *f, const niff_check_result *base, const want *w, int n,
                         int refuse)
{
    niff_check_result r;
    niff_check(f, NULL, &r);
    expect(&r, base, w, n);
    niff_diag_list_free(&r);
    if (refuse) expect_refused(f, &w[0]);
}

#define WANT1(code, off, path) ((want[]){{NIFF_E_##code, off, path}}), 1

/* Shorthands into a read-back arm. */
#define ENV0(g)    (&(g)->envelope_list.envelope[0])
#define FWP(g, k)  (&ENV0(g)->full_weighted_part[k])
#define WP0(g)     (&ENV0(g)->weighted_part[0])
#define MP0(g)     (&ENV0(g)->morph_part[0])
#define ETRI(g, t) (&ENV0(g)->envelope_tri[t])

/* Offset of field m of EnvelopeVtx j of EnvelopeTri t. */
static uint32_t env_vtx_off(const niff_file *g, uint32_t t, uint32_t j, size_t m)
{
    return OFF(g, niffi_t_envelope_tri, ETRI(g, t), niff_envelope_tri, envelope_vtx, j) +
           (uint32_t)m;
}

/* ---- the examples and the real file --------------------------------------------- */

static void test_examples_clean(void)
{
    niff_file *a = arm(), *c = cube();
    niff_check_result r;
    CHECK_EQ_INT(niff_check(a, NULL, &r), 0);
    CHECK_EQ_U32(r.error_num, 0);
    if (r.error_num) print_diags(&r);
    niff_diag_list_free(&r);
    CHECK_EQ_INT(niff_check(c, NULL, &r), 0);
    CHECK_EQ_U32(r.error_num, 0);
    CHECK_EQ_U32(r.warning_num, 0);
    if (r.diag_num) print_diags(&r);
    niff_diag_list_free(&r);
    niff_free(a);
    niff_free(c);
}

static void test_example_files_clean(void)
{
    static const char *const names[] = {"arm.niff", "arm_bend.niff", "cube_niff1.niff"};
    int found = 0;
    for (int i = 0; i < 3; i++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/examples/%s", NIFF_SOURCE_DIR, names[i]);
        size_t size = 0;
        uint8_t *data = read_file(path, &size);
        if (!data) continue;
        found++;
        niff_check_result r;
        CHECK_EQ_INT(niff_check_memory(data, size, NULL, &r), 0);
        CHECK_EQ_U32(r.error_num, 0);
        if (r.error_num) print_diags(&r);
        niff_diag_list_free(&r);
        free(data);
    }
    if (!found) SKIP("examples/*.niff not generated");
}

/* ---- structure: the reader's codes ----------------------------------------------- */

static void test_tag(void)
{
    bytes b = fresh(arm());
    const niff_obj *o = &b.g->obj_list.obj[1];
    patch(&b, o->offset, NIFF_TAG_OBJ, 0x00020101);
    expect_bytes(&b, NULL, WANT1(BAD_TAG, o->offset, "ObjList.obj[1].obj_tag"), 0);
    bytes_free(&b);
}

static void test_element_size(void)
{
    bytes b = fresh(arm());
    const niff_obj *o = &b.g->obj_list.obj[1];
    uint32_t at = OFF(b.g, niffi_t_obj, o, niff_obj, obj_size, 0);
    patch(&b, at, o->obj_size, o->obj_size + 4);
    expect_bytes(&b, NULL, WANT1(ELEMENT_SIZE, at, "ObjList.obj[1].obj_size"), 0);
    bytes_free(&b);
}

static void test_list_size(void)
{
    bytes b = fresh(arm());
    const niff_obj_list *l = &b.g->obj_list;
    patch(&b, l->offset + 8, l->obj_list_size, l->obj_list_size + 4);
    expect_bytes(&b, NULL, WANT1(LIST_SIZE, l->offset + 8, "ObjList.obj_list_size"), 0);
    bytes_free(&b);
}

static void test_size_array(void)
{
    bytes b = fresh(arm());
    const niff_obj_list *l = &b.g->obj_list;
    uint32_t at = l->offset + 24 + 4; /* obj_num_byte[1] */
    patch(&b, at, l->obj[1].obj_size, l->obj[1].obj_size + 4);
    expect_bytes(&b, NULL, WANT1(SIZE_ARRAY, at, "ObjList.obj_num_byte[1]"), 0);
    bytes_free(&b);
}

static void test_file_size(void)
{
    bytes b = fresh(arm());
    uint32_t size = (uint32_t)b.size;
    patch(&b, 4, size, size + 4);
    expect_bytes(&b, NULL, WANT1(FILE_SIZE, 4, "FileHeader.file_size"), 0);
    bytes_free(&b);
}

static void test_version(void)
{
    bytes b = fresh(arm());
    patch(&b, 0, NIFF_BUILD_VERSION(NIFF_VERSION_2_0), NIFF_BUILD_VERSION(0x0300));
    expect_bytes(&b, NULL, WANT1(VERSION, 0, "FileHeader.version"), 0);
    bytes_free(&b);
}

static void test_trailing_bytes(void)
{
    bytes b = fresh(arm());
    uint32_t size = (uint32_t)b.size;
    uint8_t *d = realloc(b.data, b.size + 4);
    CHECK(d != NULL);
    if (!d) return;
    b.data = d;
    memset(b.data + b.size, 0, 4);
    b.size += 4;
    expect_bytes(&b, NULL, WANT1(TRAILING_BYTES, size, "FileHeader.file_size"), 0);
    bytes_free(&b);
}

/* SwitchList a second time at the end (file_size fixed up). */
static void test_duplicate_list(void)
{
    bytes b = fresh(arm());
    uint32_t size = (uint32_t)b.size, at = b.g->switch_list.offset;
    uint32_t n = b.g->switch_list.switch_list_size;
    uint8_t *d = realloc(b.data, b.size + n);
    CHECK(d != NULL);
    if (!d) {
        bytes_free(&b); /* the old block is still b.data */
        return;
    }
    b.data = d;
    memcpy(b.data + b.size, b.data + at, n);
    b.size += n;
    patch(&b, 4, size, size + n);
    expect_bytes(&b, NULL, WANT1(DUPLICATE_LIST, size, "SwitchList"), 0);
    bytes_free(&b);
}

/* ---- structure: the checker's ------------------------------------------------------- */

static void test_list_num_byte(void)
{
    bytes b = fresh(arm());
    uint32_t at = 4 * 8; /* FileHeader word 8 */
    patch(&b, at, b.g->obj_list.obj_list_size, b.g->obj_list.obj_list_size + 4);
    /* the writer recomputes it: nothing to refuse */
    expect_bytes(&b, &base_arm, WANT1(LIST_NUM_BYTE, at, "FileHeader.obj_list_num_byte"), 0);
    bytes_free(&b);
}

static void test_header_size(void)
{
    bytes b = fresh(arm());
    const niff_obj_list *l = &b.g->obj_list;
    patch(&b, l->offset + 4, l->obj_list_header_size, l->obj_list_header_size + 4);
    expect_bytes(&b, &base_arm, WANT1(HEADER_SIZE, l->offset + 4, "ObjList.obj_list_header_size"),
                 0);
    bytes_free(&b);
}

static void test_this_index(void)
{
    bytes b = fresh(arm());
    const niff_obj *o = &b.g->obj_list.obj[1];
    uint32_t at = OFF(b.g, niffi_t_obj, o, niff_obj, this_obj_index, 0);
    patch(&b, at, 1, 5);
    expect_bytes(&b, &base_arm, WANT1(THIS_INDEX, at, "ObjList.obj[1].this_obj_index"), 1);
    bytes_free(&b);
}

static void remove_list(niff_file *f, niff_list_id id)
{
    uint32_t n = 0;
    for (uint32_t k = 0; k < f->list_order_num; k++)
        if (f->list_order[k] != id) f->list_order[n++] = f->list_order[k];
    f->list_order_num = n;
}

static void test_list_missing(void)
{
    niff_file *f = arm();
    remove_list(f, NIFF_LIST_SWITCH);
    bytes b = to_bytes(f);
    /* where it belongs: in front of NameList */
    expect_model(f, &base_arm, WANT1(LIST_MISSING, b.g->name_list.offset, "SwitchList"), 0);
    bytes_free(&b);
    niff_free(f);
}

static void test_list_absent_r3(void)
{
    niff_file *f = arm();
    remove_list(f, NIFF_LIST_CLUSTER);
    remove_list(f, NIFF_LIST_EXTERNAL_NAME);
    bytes b = to_bytes(f);
    want w[] = {{NIFF_E_LIST_ABSENT, b.g->weight_list.offset, "ClusterList"},
                {NIFF_E_LIST_ABSENT, (uint32_t)b.size, "ExternalNameList"}};
    expect_model(f, &base_arm, w, 2, 0);
    bytes_free(&b);
    niff_free(f);
}

static void test_list_order(void)
{
    niff_file *f = arm();
    CHECK_EQ_INT(f->list_order[1], NIFF_LIST_ENV);
    CHECK_EQ_INT(f->list_order[2], NIFF_LIST_CAM);
    f->list_order[1] = NIFF_LIST_CAM;
    f->list_order[2] = NIFF_LIST_ENV;
    bytes b = to_bytes(f);
    expect_model(f, &base_arm, WANT1(LIST_ORDER, b.g->env_list.offset, "EnvList"), 0);
    bytes_free(&b);
    niff_free(f);
}

/* ---- references ------------------------------------------------------------------- */

/* Patch one u32 field of an element of the written arm and expect `code`. */
#define ARM_PATCH(T, ST, elem_expr, m, idx, newv, CODE, path)                   \
    do {                                                                        \
        bytes b_ = fresh(arm());                                                \
        const ST *e_ = elem_expr(b_.g);                                         \
        uint32_t at_ = OFF(b_.g, T, e_, ST, m, idx);                            \
        patch(&b_, at_, get_word(&b_, at_), newv);                              \
        expect_bytes(&b_, &base_arm, WANT1(CODE, at_, path),                    \
                     niff_code_severity(NIFF_E_##CODE) == NIFF_SEVERITY_ERROR); \
        bytes_free(&b_);                                                        \
    } while (0)

#define OBJ1(g)   (&(g)->obj_list.obj[1])
#define OBJ2(g)   (&(g)->obj_list.obj[2])
#define SHAPE0(g) (&(g)->shape_list.shape[0])
#define PART0(g)  (&(g)->part_list.part[0])
#define FWP0(g)   FWP(g, 0)
#define FWP1(g)   FWP(g, 1)
#define ETRI0(g)  ETRI(g, 0)

static void test_ref_name(void)
{
    ARM_PATCH(niffi_t_obj, niff_obj, OBJ1, obj_name_index, 0, 9999, REF_NAME,
              "ObjList.obj[1].obj_name_index");
}

static void test_ref_external_name(void)
{
    niff_file *f = arm();
    niff_full_weighted_part *p = FWP(f, 0);
    p->kind_of_transform_node_full = NIFF_NONE;
    p->transform_node_index_full = NIFF_NONE;
    p->external_transform_obj_file_name_index = 3;
    p->external_transform_obj_name_index = 4;
    bytes b = to_bytes(f);
    const niff_full_weighted_part *q = FWP(b.g, 0);
    want w[] = {
        {NIFF_E_REF_EXTERNAL_NAME,
         OFF(b.g, niffi_t_full_weighted_part, q, niff_full_weighted_part,
             external_transform_obj_file_name_index, 0),
         "EnvelopeList.envelope[0].full_weighted_part[0].external_transform_obj_file_name_index"},
        {NIFF_E_REF_EXTERNAL_NAME,
         OFF(b.g, niffi_t_full_weighted_part, q, niff_full_weighted_part,
             external_transform_obj_name_index, 0),
         "EnvelopeList.envelope[0].full_weighted_part[0].external_transform_obj_name_index"}};
    expect_model(f, &base_arm, w, 2, 1);
    bytes_free(&b);
    niff_free(f);
}

static void test_ref_vtx_group(void)
{
    ARM_PATCH(niffi_t_full_weighted_part, niff_full_weighted_part, FWP0,
              full_weighted_vtx_group_index, 0, 9999, REF_VTX_GROUP,
              "EnvelopeList.envelope[0].full_weighted_part[0].full_weighted_vtx_group_index");
}

static void test_ref_vtx_nv_group(void)
{
    ARM_PATCH(niffi_t_weighted_part, niff_weighted_part, WP0, weight_vtx_nv_group_index, 1, 9999,
              REF_VTX_NV_GROUP,
              "EnvelopeList.envelope[0].weighted_part[0].weight_vtx_nv_group_index[1]");
}

static void test_ref_tri_nv_group(void)
{
    ARM_PATCH(niffi_t_morph_part, niff_morph_part, MP0, morph_tri_nv_group_index, 3, 9999,
              REF_TRI_NV_GROUP,
              "EnvelopeList.envelope[0].morph_part[0].morph_tri_nv_group_index[3]");
}

static void test_ref_vtx_color_group(void)
{
    bytes b = fresh(cube());
    const niff_tri_group *g = &b.g->tri_list.tri_group[0];
    uint32_t at = OFF(b.g, niffi_t_tri_group, g, niff_tri_group, vtx_color, 0);
    patch(&b, at, g->vtx_color.group_index[0], 9999);
    expect_bytes(&b, &base_cube,
                 WANT1(REF_VTX_COLOR_GROUP, at, "TriList.tri_group[0].vtx_color_group_index[0]"),
                 1);
    bytes_free(&b);
}

static void test_ref_tri_color_group(void)
{
    ARM_PATCH(niffi_t_full_weighted_part, niff_full_weighted_part, FWP1,
              full_weighted_tri_color_group_index, 0, 9999, REF_TRI_COLOR_GROUP,
              "EnvelopeList.envelope[0].full_weighted_part[1].full_weighted_tri_color_group_index");
}

static void test_ref_st_group(void)
{
    ARM_PATCH(niffi_t_weighted_part, niff_weighted_part, WP0, weight_st_group_index, 0, 9999,
              REF_ST_GROUP, "EnvelopeList.envelope[0].weighted_part[0].weight_st_group_index");
}

/* kind_of_* chooses the list the node index reads in */
static void test_ref_obj(void)
{
    ARM_PATCH(niffi_t_full_weighted_part, niff_full_weighted_part, FWP0, transform_node_index_full,
              0, 9999, REF_OBJ,
              "EnvelopeList.envelope[0].full_weighted_part[0].transform_node_index_full");
}

static void kind_test(uint32_t kind, niff_code code)
{
    bytes b = fresh(arm());
    const niff_full_weighted_part *p = FWP(b.g, 0);
    uint32_t kat = OFF(b.g, niffi_t_full_weighted_part, p, niff_full_weighted_part,
                       kind_of_transform_node_full, 0);
    uint32_t iat = OFF(b.g, niffi_t_full_weighted_part, p, niff_full_weighted_part,
                       transform_node_index_full, 0);
    patch(&b, kat, NIFF_TAG_OBJ_LIST, kind);
    CHECK_EQ_U32(get_word(&b, iat), 0); /* the shoulder: no ChainRoot/Joint/Effector 0 exists */
    want w[] = {
        {code, iat, "EnvelopeList.envelope[0].full_weighted_part[0].transform_node_index_full"}};
    expect_bytes(&b, &base_arm, w, 1, 1);
    bytes_free(&b);
}

static void test_ref_chain_root(void)
{
    kind_test(NIFF_TAG_CHAIN_ROOT_LIST, NIFF_E_REF_CHAIN_ROOT);
}
static void test_ref_joint(void)
{
    kind_test(NIFF_TAG_JOINT_LIST, NIFF_E_REF_JOINT);
}
static void test_ref_effector(void)
{
    kind_test(NIFF_TAG_EFFECTOR_LIST, NIFF_E_REF_EFFECTOR);
}

/* The example line. */
static void test_ref_weight_group(void)
{
    bytes b = fresh(arm());
    const niff_weighted_part *p = WP0(b.g);
    uint32_t at = OFF(b.g, niffi_t_weighted_part, p, niff_weighted_part, weight_group_index, 0);
    patch(&b, at, p->weight_group_index[0], 9999);
    const char *path = "EnvelopeList.envelope[0].weighted_part[0].weight_group_index[0]";
    expect_bytes(&b, &base_arm, WANT1(REF_WEIGHT_GROUP, at, path), 1);
    niff_check_result r;
    niff_check_memory(b.data, b.size, NULL, &r);
    const niff_error *e = niff_check_first_error(&r);
    CHECK(e != NULL);
    if (e) {
        char line[700], want_line[700];
        niff_check_format(e, line, sizeof line);
        snprintf(want_line, sizeof want_line,
                 "0x%06x: error E0412 %s: 9999 out of range (WeightList has %u groups)", at, path,
                 b.g->weight_list.weight_group_num);
        CHECK_STR(line, want_line);
    }
    niff_diag_list_free(&r);
    bytes_free(&b);
}

static void test_ref_shape(void)
{
    ARM_PATCH(niffi_t_obj, niff_obj, OBJ2, obj_shape_link, 0, 9999, REF_SHAPE,
              "ObjList.obj[2].obj_shape_link");
}

static void test_ref_part(void)
{
    ARM_PATCH(niffi_t_shape, niff_shape, SHAPE0, shape_part_link, 0, 9999, REF_PART,
              "ShapeList.shape[0].shape_part_link[0]");
}

static void test_ref_mat(void)
{
    ARM_PATCH(niffi_t_shape, niff_shape, SHAPE0, shape_mat_link, 0, 9999, REF_MAT,
              "ShapeList.shape[0].shape_mat_link");
}

static void test_ref_tex(void)
{
    niff_file *f = arm();
    niff_mat *m = &f->mat_list.mat[0];
    m->tex_num = 1;
    m->tex_index = niffi_alloc(f, 4);
    m->tex_index[0] = 7;
    bytes b = to_bytes(f);
    expect_model(f, &base_arm,
                 WANT1(REF_TEX,
                       OFF(b.g, niffi_t_mat, &b.g->mat_list.mat[0], niff_mat, tex_index, 0),
                       "MatList.mat[0].tex_index[0]"),
                 1);
    bytes_free(&b);
    niff_free(f);
}

static void test_ref_anim_group(void)
{
    ARM_PATCH(niffi_t_obj, niff_obj, OBJ1, obj_anim_link, 0, 9999, REF_ANIM_GROUP,
              "ObjList.obj[1].obj_anim_link");
}

static void test_ref_tri_group(void)
{
    bytes b = fresh(cube());
    const niff_shape *s = &b.g->shape_list.shape[0];
    uint32_t at = OFF(b.g, niffi_t_shape, s, niff_shape, shape_tri_link, 0);
    patch(&b, at, 0, 5);
    expect_bytes(&b, &base_cube, WANT1(REF_TRI_GROUP, at, "ShapeList.shape[0].shape_tri_link"), 1);
    bytes_free(&b);
}

static void test_ref_envelope(void)
{
    ARM_PATCH(niffi_t_shape, niff_shape, SHAPE0, shape_tri_link, 0, 3, REF_ENVELOPE,
              "ShapeList.shape[0].shape_tri_link");
}

static void test_ref_geometry_tri(void)
{
    ARM_PATCH(niffi_t_part, niff_part, PART0, tri_index, 5, 500, REF_GEOMETRY_TRI,
              "PartList.part[0].tri_index[5]");
}

static void test_ref_envelope_part(void)
{
    ARM_PATCH(niffi_t_envelope_tri, niff_envelope_tri, ETRI0, envelope_part_index_for_tri, 0, 7,
              REF_ENVELOPE_PART,
              "EnvelopeList.envelope[0].envelope_tri[0].envelope_part_index_for_tri");
}

/* NIFF 1.0: every per-triangle index inside its group */
static void test_index_in_group(void)
{
    bytes b = fresh(cube());
    const niff_tri *t = &b.g->tri_list.tri_group[0].tri[3];
    uint32_t at = OFF(b.g, niffi_t_tri, t, niff_tri, vtx_index1, 0);
    patch(&b, at, t->vtx_index1, 8);
    expect_bytes(&b, &base_cube,
                 WANT1(INDEX_IN_GROUP, at, "TriList.tri_group[0].tri[3].vtx_index1"), 1);
    bytes_free(&b);
}

static void test_kind(void)
{
    ARM_PATCH(niffi_t_full_weighted_part, niff_full_weighted_part, FWP0,
              kind_of_transform_node_full, 0, NIFF_TAG_SHAPE_LIST, KIND,
              "EnvelopeList.envelope[0].full_weighted_part[0].kind_of_transform_node_full");
}

static void test_kind_envelope_vtx(void)
{
    bytes b = fresh(arm());
    uint32_t at = env_vtx_off(b.g, 0, 2, offsetof(niff_envelope_vtx, kind_of_envelope_part));
    patch(&b, at, NIFF_TAG_FULL_WEIGHTED_PART, NIFF_TAG_ENVELOPE_TRI);
    expect_bytes(
        &b, &base_arm,
        WANT1(KIND, at,
              "EnvelopeList.envelope[0].envelope_tri[0].envelope_vtx[2].kind_of_envelope_part"),
        1);
    bytes_free(&b);
}

static void test_none_not_allowed(void)
{
    ARM_PATCH(niffi_t_shape, niff_shape, SHAPE0, shape_part_link, 0, NIFF_NONE, NONE_NOT_ALLOWED,
              "ShapeList.shape[0].shape_part_link[0]");
}

/* An index into data the TriGroup does not have (its group index is
 * 0xffffffff): no reader looks there, so a warning. */
static void test_index_no_group(void)
{
    niff_file *f = cube();
    niff_tri_group *g = &f->tri_list.tri_group[0];
    CHECK_EQ_U32(niffi_ref_area_groups(g, &g->vtx_color, NIFF_TRI_ANIM_VTX_COLOR_FULL), 1);
    g->vtx_color.group_index[0] = NIFF_NONE;
    for (uint32_t t = 0; t < g->tri_num; t++)
        g->tri[t].vtx_color_index0 = g->tri[t].vtx_color_index1 = g->tri[t].vtx_color_index2 =
            NIFF_NONE;
    g->tri[0].vtx_color_index1 = 0;
    bytes b = to_bytes(f);
    expect_model(f, &base_cube,
                 WANT1(INDEX_NO_GROUP,
                       OFF(b.g, niffi_t_tri, &b.g->tri_list.tri_group[0].tri[0], niff_tri,
                           vtx_color_index1, 0),
                       "TriList.tri_group[0].tri[0].vtx_color_index1"),
                 0);
    bytes_free(&b);
    niff_free(f);
}

/* R25: an unnamed element (name index 0xffffffff) is no finding at all. */
static void test_unnamed_accepted(void)
{
    bytes b = fresh(arm());
    uint32_t at = OFF(b.g, niffi_t_obj, OBJ1(b.g), niff_obj, obj_name_index, 0);
    patch(&b, at, get_word(&b, at), NIFF_NONE);
    expect_bytes(&b, &base_arm, NULL, 0, 0);
    bytes_free(&b);
}

/* An external node (kind and index 0xffffffff) without its two names. */
static void test_external(void)
{
    bytes b = fresh(arm());
    const niff_full_weighted_part *p = FWP0(b.g);
    uint32_t kind = OFF(b.g, niffi_t_full_weighted_part, p, niff_full_weighted_part,
                        kind_of_transform_node_full, 0);
    uint32_t index = OFF(b.g, niffi_t_full_weighted_part, p, niff_full_weighted_part,
                         transform_node_index_full, 0);
    uint32_t file = OFF(b.g, niffi_t_full_weighted_part, p, niff_full_weighted_part,
                        external_transform_obj_file_name_index, 0);
    uint32_t name = OFF(b.g, niffi_t_full_weighted_part, p, niff_full_weighted_part,
                        external_transform_obj_name_index, 0);
    patch(&b, kind, p->kind_of_transform_node_full, NIFF_NONE);
    patch(&b, index, p->transform_node_index_full, NIFF_NONE);
    const want w[] = {
        {NIFF_E_EXTERNAL, file,
         "EnvelopeList.envelope[0].full_weighted_part[0].external_transform_obj_file_name_index"},
        {NIFF_E_EXTERNAL, name,
         "EnvelopeList.envelope[0].full_weighted_part[0].external_transform_obj_name_index"},
    };
    expect_bytes(&b, &base_arm, w, 2, 1);
    bytes_free(&b);
}

/* External indices beside an internal node: ignored, a warning. */
static void test_external_ignored(void)
{
    ARM_PATCH(
        niffi_t_full_weighted_part, niff_full_weighted_part, FWP0,
        external_transform_obj_file_name_index, 0, 0, EXTERNAL_IGNORED,
        "EnvelopeList.envelope[0].full_weighted_part[0].external_transform_obj_file_name_index");
}

/* ---- the Obj hierarchy (NIFF 1.0 links) ----------------------------------------------- */

/* ---- blend2niff's patterns (docs/decisions.md, "Files written by blend2niff") ---- */

/* A colour index past its group where no Mat of the triangles reads that
 * colour is W0453 (blend2niff: a one-colour VtxColorGroup for a mesh without
 * vertex colours, PRIM-only Mats); E0440 once a combiner word takes it, or
 * the Mat is an N64 combiner. */
static void test_color_index_unused(void)
{
    bytes b = fresh(cube());
    const niff_tri *t = &b.g->tri_list.tri_group[0].tri[3];
    const niff_mat *m = &b.g->mat_list.mat[0];
    CHECK_EQ_U32(b.g->color_list.vtx_color_group[0].vtx_color_num, 8);
    uint32_t at = OFF(b.g, niffi_t_tri, t, niff_tri, vtx_color_index1, 0);
    patch(&b, at, t->vtx_color_index1, 8);
    expect_bytes(&b, &base_cube,
                 WANT1(COLOR_INDEX_UNUSED, at, "TriList.tri_group[0].tri[3].vtx_color_index1"), 0);
    niff_check_result r;
    niff_check_memory(b.data, b.size, NULL, &r);
    int said = 0;
    for (uint32_t i = 0; i < r.diag_num; i++)
        said |= r.diag[i].code == NIFF_E_COLOR_INDEX_UNUSED &&
                strcmp(r.diag[i].message, "8 outside ColorList.vtx_color_group[0] (8 colours); no "
                                          "Mat of its triangles reads it") == 0;
    CHECK(said);
    niff_diag_list_free(&r);
    /* the Mat's second cycle multiplies in the vertex colour */
    uint32_t cc = OFF(b.g, niffi_t_mat, m, niff_mat, mat_color_type1, 0);
    patch(&b, cc, NIFF_MAT_CC_NIFF_PRIM, NIFF_MAT_CC_NIFF_PRIM | NIFF_MAT_CC_NIFF_VTX);
    expect_bytes(&b, &base_cube,
                 WANT1(INDEX_IN_GROUP, at, "TriList.tri_group[0].tri[3].vtx_color_index1"), 1);
    patch(&b, cc, NIFF_MAT_CC_NIFF_PRIM | NIFF_MAT_CC_NIFF_VTX, NIFF_MAT_CC_NIFF_PRIM);
    /* an N64 combiner is not decoded: it may read the colour */
    uint32_t ty = OFF(b.g, niffi_t_mat, m, niff_mat, mat_type, 0);
    patch(&b, ty, NIFF_MAT_TYPE_NIFF, NIFF_MAT_TYPE_N64);
    expect_bytes(&b, &base_cube,
                 WANT1(INDEX_IN_GROUP, at, "TriList.tri_group[0].tri[3].vtx_color_index1"), 1);
    patch(&b, ty, NIFF_MAT_TYPE_N64, NIFF_MAT_TYPE_NIFF);
    /* no Mat on the way up (Part, Shape, Obj): the default material takes
     * the vertex colours */
    const niff_shape *sh = &b.g->shape_list.shape[0];
    const niff_part *pa = &b.g->part_list.part[0];
    uint32_t sm = OFF(b.g, niffi_t_shape, sh, niff_shape, shape_mat_link, 0);
    uint32_t pm = OFF(b.g, niffi_t_part, pa, niff_part, mat_index, 0);
    CHECK_EQ_U32(b.g->obj_list.obj[0].obj_mat_link, NIFF_NONE);
    patch(&b, sm, 0, NIFF_NONE);
    expect_bytes(&b, &base_cube,
                 WANT1(COLOR_INDEX_UNUSED, at, "TriList.tri_group[0].tri[3].vtx_color_index1"), 0);
    patch(&b, pm, 0, 0x80000000u); /* the Part takes the Shape's Mat, which is none */
    expect_bytes(&b, &base_cube,
                 WANT1(INDEX_IN_GROUP, at, "TriList.tri_group[0].tri[3].vtx_color_index1"), 1);
    /* the Obj's Mat takes over */
    const niff_obj *ob = &b.g->obj_list.obj[0];
    uint32_t om = OFF(b.g, niffi_t_obj, ob, niff_obj, obj_mat_link, 0);
    patch(&b, om, NIFF_NONE, 0);
    expect_bytes(&b, &base_cube,
                 WANT1(COLOR_INDEX_UNUSED, at, "TriList.tri_group[0].tri[3].vtx_color_index1"), 0);
    patch(&b, om, 0, NIFF_NONE);
    patch(&b, pm, 0x80000000u, 0);
    patch(&b, sm, NIFF_NONE, 0);
    patch(&b, at, 8, t->vtx_color_index1);
    /* a triangle colour: the alpha word takes TRI_ALPHA */
    uint32_t tn = b.g->color_list.tri_color_group[0].tri_color_num;
    uint32_t tat = OFF(b.g, niffi_t_tri, t, niff_tri, tri_color_index, 0);
    patch(&b, tat, t->tri_color_index, tn);
    expect_bytes(&b, &base_cube,
                 WANT1(COLOR_INDEX_UNUSED, tat, "TriList.tri_group[0].tri[3].tri_color_index"), 0);
    uint32_t ca = OFF(b.g, niffi_t_mat, m, niff_mat, mat_alpha_type0, 0);
    patch(&b, ca, NIFF_MAT_CC_NIFF_PRIM_ALPHA, NIFF_MAT_CC_NIFF_TRI_ALPHA);
    expect_bytes(&b, &base_cube,
                 WANT1(INDEX_IN_GROUP, tat, "TriList.tri_group[0].tri[3].tri_color_index"), 1);
    bytes_free(&b);
}

#define MAT_SHADE_LIGHT_LOCAL 0x1u /* the builder only makes globally lit Mats */

/* One Light, added to a built model (the builder has no call for Lights). */
static void add_light(niff_file *f)
{
    niff_light *l = niffi_alloc(f, sizeof *l);
    memset(l, 0, sizeof *l);
    l->light_header_size = 48;
    l->light_name_index = NIFF_NONE;
    f->light_list.light = l;
    f->light_list.light_num = 1;
}

/* Mat local_light_index outside LightList: W0454 where no local light is read
 * (no Light in the file, as blend2niff writes 0 and LIGHT_LOCAL for a scene
 * without lights; or a Mat not lit by a local light), E0425 for a LIGHT_LOCAL
 * Mat in a file with Lights. */
static void test_local_light_unused(void)
{
    bytes b = fresh(cube());
    const niff_mat *m = &b.g->mat_list.mat[0];
    CHECK_EQ_U32(b.g->light_list.light_num, 0);
    uint32_t at = OFF(b.g, niffi_t_mat, m, niff_mat, local_light_index, 0);
    patch(&b, at, NIFF_NONE, 0);
    expect_bytes(&b, &base_cube, WANT1(LOCAL_LIGHT_UNUSED, at, "MatList.mat[0].local_light_index"),
                 0);
    uint32_t sh = OFF(b.g, niffi_t_mat, m, niff_mat, mat_shade_type, 0);
    patch(&b, sh, NIFF_MAT_SHADE_LIGHT_GLOBAL | NIFF_MAT_SHADE_SMOOTH,
          MAT_SHADE_LIGHT_LOCAL | NIFF_MAT_SHADE_SMOOTH);
    expect_bytes(&b, &base_cube, WANT1(LOCAL_LIGHT_UNUSED, at, "MatList.mat[0].local_light_index"),
                 0);
    bytes_free(&b);

    niff_file *f = cube();
    add_light(f);
    f->mat_list.mat[0].local_light_index = 0; /* in range: nothing */
    f->mat_list.mat[0].mat_shade_type = MAT_SHADE_LIGHT_LOCAL | NIFF_MAT_SHADE_SMOOTH;
    niff_check_result r;
    niff_check(f, NULL, &r);
    CHECK_EQ_U32(r.error_num, 0);
    niff_diag_list_free(&r);
    f->mat_list.mat[0].local_light_index = 1;
    b = to_bytes(f);
    at = OFF(b.g, niffi_t_mat, &b.g->mat_list.mat[0], niff_mat, local_light_index, 0);
    expect_model(f, &base_cube, WANT1(REF_LIGHT, at, "MatList.mat[0].local_light_index"), 1);
    f->mat_list.mat[0].mat_shade_type = NIFF_MAT_SHADE_LIGHT_GLOBAL | NIFF_MAT_SHADE_SMOOTH;
    expect_model(f, &base_cube, WANT1(LOCAL_LIGHT_UNUSED, at, "MatList.mat[0].local_light_index"),
                 0);
    bytes_free(&b);
    niff_free(f);
}

/* A Tex no Mat names may lack its image (W0455: blend2niff writes a Tex per
 * image texture node, no TexImg); a Tex a Mat names may not (E0442). */
static void test_tex_img_unused(void)
{
    niff_file *f = arm();
    niff_error err;
    static const uint8_t rgba[4] = {255, 0, 0, 255};
    uint32_t img = niff_add_tex_img(f, rgba, 1, 1, &err);
    uint32_t tex =
        niff_add_tex(f, niff_add_name(f, "brick.tex", &err), img, 1, 1,
                     NIFF_TEX_FORM_RGBA | NIFF_TEX_DEPTH_32, NIFF_TEX_WRAP, NIFF_TEX_WRAP, &err);
    CHECK_EQ_U32(tex, 0);
    if (tex != 0) {
        niff_free(f);
        return;
    }
    f->tex_list.tex[0].tex_data_area.tex_tile_img_index[0] = NIFF_NONE;
    bytes b = to_bytes(f);
    const niff_tex *t = &b.g->tex_list.tex[0];
    uint32_t at =
        OFF(b.g, niffi_t_tex, t, niff_tex, tex_data_area, 0) + niffi_tex_img_index_at(t, 0);
    CHECK_EQ_U32(get_word(&b, at), NIFF_NONE);
    const char *path = "TexList.tex[0].tex_data_area.tex_tile_img_index[0]";
    expect_model(f, &base_arm, WANT1(TEX_IMG_UNUSED, at, path), 0);
    f->tex_list.tex[0].tex_data_area.tex_tile_img_index[0] = 7;
    expect_model(f, &base_arm, WANT1(TEX_IMG_UNUSED, at, path), 0);
    f->tex_list.tex[0].tex_data_area.tex_tile_img_index[0] = NIFF_NONE;
    CHECK_EQ_U32(niff_add_mat_tex(f, 0, tex, &err), 0);
    bytes_free(&b);
    b = to_bytes(f); /* the Mat's tex_index moves what follows it */
    t = &b.g->tex_list.tex[0];
    at = OFF(b.g, niffi_t_tex, t, niff_tex, tex_data_area, 0) + niffi_tex_img_index_at(t, 0);
    expect_model(f, &base_arm, WANT1(NONE_NOT_ALLOWED, at, path), 1);
    bytes_free(&b);
    niff_free(f);
}

/* All three at once, as blend2niff writes a scene without lights or vertex
 * colours but with an image texture: a built model with a one-colour
 * VtxColorGroup (vtx_color_index = vtx_index), a LIGHT_LOCAL Mat naming Light
 * 0 in a file without Lights, and a Tex without TexImg no Mat names. 0
 * errors, so the writer does not refuse it. */
static void test_blend2niff_style(void)
{
    niff_file *f = cube();
    niff_error err;
    niff_vtx_color_group *vc = &f->color_list.vtx_color_group[0];
    CHECK_EQ_U32(vc->vtx_color_num, 8);
    vc->vtx_color_num = 1;
    f->mat_list.mat[0].local_light_index = 0;
    f->mat_list.mat[0].mat_shade_type = MAT_SHADE_LIGHT_LOCAL | NIFF_MAT_SHADE_SMOOTH;
    static const uint8_t rgba[4] = {0, 0, 255, 255};
    uint32_t img = niff_add_tex_img(f, rgba, 1, 1, &err);
    uint32_t tex =
        niff_add_tex(f, niff_add_name(f, "brick.tex", &err), img, 1, 1,
                     NIFF_TEX_FORM_RGBA | NIFF_TEX_DEPTH_32, NIFF_TEX_WRAP, NIFF_TEX_WRAP, &err);
    CHECK_EQ_U32(tex, 0);
    if (tex == 0) f->tex_list.tex[0].tex_data_area.tex_tile_img_index[0] = NIFF_NONE;
    niff_check_result r;
    niff_check(f, NULL, &r);
    CHECK_EQ_U32(r.error_num, 0);
    uint32_t n453 = 0, n454 = 0, n455 = 0;
    for (uint32_t i = 0; i < r.diag_num; i++) {
        n453 += r.diag[i].code == NIFF_E_COLOR_INDEX_UNUSED;
        n454 += r.diag[i].code == NIFF_E_LOCAL_LIGHT_UNUSED;
        n455 += r.diag[i].code == NIFF_E_TEX_IMG_UNUSED;
    }
    /* every corner but those of vertex 0: 12 triangles, 36 corners */
    uint32_t corners = 0;
    for (uint32_t t = 0; t < f->tri_list.tri_group[0].tri_num; t++) {
        const niff_tri *x = &f->tri_list.tri_group[0].tri[t];
        corners +=
            (x->vtx_color_index0 != 0) + (x->vtx_color_index1 != 0) + (x->vtx_color_index2 != 0);
    }
    CHECK(corners > 0);
    CHECK_EQ_U32(n453, corners);
    CHECK_EQ_U32(n454, 1);
    CHECK_EQ_U32(n455, 1);
    if (r.error_num) print_diags(&r);
    niff_diag_list_free(&r);
    CHECK(niff_write_memory(f, NULL, NULL, 0, &err) > 0);
    niff_free(f);
}

/* A Tri st_index past its StGroup where no Mat of the triangles is textured
 * is W0456 (no TEX0 / TEX1 bit in any combiner word, tex_num 0, no N64
 * combiner); E0440 once a Mat reads texture coordinates: a TEX bit in a
 * colour or alpha word of either cycle, an N64 combiner, or a Tex named. */
static void test_st_index_unused(void)
{
    bytes b = fresh(cube());
    const niff_tri *t = &b.g->tri_list.tri_group[0].tri[3];
    const niff_mat *m = &b.g->mat_list.mat[0];
    CHECK_EQ_U32(b.g->st_list.st_group[0].st_num, 4);
    CHECK_EQ_U32(m->tex_num, 0);
    const char *path = "TriList.tri_group[0].tri[3].st_index1";
    uint32_t at = OFF(b.g, niffi_t_tri, t, niff_tri, st_index1, 0);
    patch(&b, at, t->st_index1, 4);
    expect_bytes(&b, &base_cube, WANT1(ST_INDEX_UNUSED, at, path), 0);
    /* the message says why it is no error */
    niff_check_result r;
    niff_check_memory(b.data, b.size, NULL, &r);
    CHECK_EQ_U32(r.error_num, 0);
    int said = 0;
    for (uint32_t i = 0; i < r.diag_num; i++)
        said |= r.diag[i].code == NIFF_E_ST_INDEX_UNUSED &&
                strcmp(r.diag[i].message,
                       "4 outside StList.st_group[0] (4 St entries); no Mat of its triangles is "
                       "textured") == 0;
    CHECK(said);
    if (!said) print_diags(&r);
    niff_diag_list_free(&r);
    /* a TEX bit in any word of either cycle makes it read */
    static const struct {
        size_t member;
        uint32_t was, tex;
    } words[] = {
        {offsetof(niff_mat, mat_color_type0), NIFF_MAT_CC_NIFF_PRIM, NIFF_MAT_CC_NIFF_TEX0},
        {offsetof(niff_mat, mat_color_type1), NIFF_MAT_CC_NIFF_PRIM, NIFF_MAT_CC_NIFF_TEX1},
        {offsetof(niff_mat, mat_alpha_type0), NIFF_MAT_CC_NIFF_PRIM_ALPHA,
         NIFF_MAT_CC_NIFF_TEX0_ALPHA},
        {offsetof(niff_mat, mat_alpha_type1), NIFF_MAT_CC_NIFF_PRIM_ALPHA,
         NIFF_MAT_CC_NIFF_TEX1_ALPHA},
    };
    for (size_t k = 0; k < sizeof words / sizeof words[0]; k++) {
        uint32_t w = field_off(b.g, &niffi_t_mat, m, words[k].member, 0);
        patch(&b, w, words[k].was, words[k].was | words[k].tex);
        expect_bytes(&b, &base_cube, WANT1(INDEX_IN_GROUP, at, path), 1);
        patch(&b, w, words[k].was | words[k].tex, words[k].was);
    }
    /* the VTX / TRI bits read colours, not texture coordinates */
    uint32_t cc = OFF(b.g, niffi_t_mat, m, niff_mat, mat_color_type0, 0);
    patch(&b, cc, NIFF_MAT_CC_NIFF_PRIM,
          NIFF_MAT_CC_NIFF_PRIM | NIFF_MAT_CC_NIFF_VTX | NIFF_MAT_CC_NIFF_TRI);
    expect_bytes(&b, &base_cube, WANT1(ST_INDEX_UNUSED, at, path), 0);
    patch(&b, cc, NIFF_MAT_CC_NIFF_PRIM | NIFF_MAT_CC_NIFF_VTX | NIFF_MAT_CC_NIFF_TRI,
          NIFF_MAT_CC_NIFF_PRIM);
    /* an N64 combiner is not decoded: it may sample a texture */
    uint32_t ty = OFF(b.g, niffi_t_mat, m, niff_mat, mat_type, 0);
    patch(&b, ty, NIFF_MAT_TYPE_NIFF, NIFF_MAT_TYPE_N64);
    expect_bytes(&b, &base_cube, WANT1(INDEX_IN_GROUP, at, path), 1);
    bytes_free(&b);

    /* a Mat that names a Tex is textured whatever its combiner says */
    niff_file *f = cube();
    niff_error err;
    static const uint8_t rgba[4] = {255, 0, 0, 255};
    uint32_t img = niff_add_tex_img(f, rgba, 1, 1, &err);
    uint32_t tex =
        niff_add_tex(f, niff_add_name(f, "brick.tex", &err), img, 1, 1,
                     NIFF_TEX_FORM_RGBA | NIFF_TEX_DEPTH_32, NIFF_TEX_WRAP, NIFF_TEX_WRAP, &err);
    CHECK_EQ_U32(niff_add_mat_tex(f, 0, tex, &err), 0);
    niff_mat *fm = &f->mat_list.mat[0];
    fm->mat_color_type0 = fm->mat_color_type1 = NIFF_MAT_CC_NIFF_PRIM;
    fm->mat_alpha_type0 = fm->mat_alpha_type1 = NIFF_MAT_CC_NIFF_PRIM_ALPHA;
    f->tri_list.tri_group[0].tri[3].st_index1 = 4;
    b = to_bytes(f);
    at = OFF(b.g, niffi_t_tri, &b.g->tri_list.tri_group[0].tri[3], niff_tri, st_index1, 0);
    expect_model(f, &base_cube, WANT1(INDEX_IN_GROUP, at, path), 1);
    bytes_free(&b);
    niff_free(f);
}

/* The arm's Mat takes PRIM only: a colour or ST index of an EnvelopeVtx or
 * EnvelopeTri outside its part's groups is W0453 / W0456, and 0xffffffff is
 * accepted there; E0509 / E0510 (E0442 for 0xffffffff) once a combiner word
 * of the Envelope's Shape's Mat -- here a fog word -- reads the data. */
static void test_env_index_unused(void)
{
    bytes b = fresh(arm());
    const niff_envelope_vtx *v = &ETRI(b.g, 0)->envelope_vtx[1];
    const niff_mat *m = &b.g->mat_list.mat[0];
    CHECK_EQ_U32(b.g->mat_list.mat_num, 1);
    CHECK_EQ_U32(v->kind_of_envelope_part, NIFF_TAG_FULL_WEIGHTED_PART);
    const char *st_path = "EnvelopeList.envelope[0].envelope_tri[0].envelope_vtx[1].st_index";
    const char *vc_path =
        "EnvelopeList.envelope[0].envelope_tri[0].envelope_vtx[1].vtx_color_index";
    const char *tc_path = "EnvelopeList.envelope[0].envelope_tri[0].tri_color_index";
    uint32_t st = env_vtx_off(b.g, 0, 1, offsetof(niff_envelope_vtx, st_index));
    uint32_t vc = env_vtx_off(b.g, 0, 1, offsetof(niff_envelope_vtx, vtx_color_index));
    uint32_t tc =
        OFF(b.g, niffi_t_envelope_tri, ETRI(b.g, 0), niff_envelope_tri, tri_color_index, 0);
    uint32_t st_was = v->st_index, vc_was = v->vtx_color_index,
             tc_was = ETRI(b.g, 0)->tri_color_index;
    CHECK(st_was != NIFF_NONE && vc_was != NIFF_NONE && tc_was != NIFF_NONE);
    uint32_t fog = OFF(b.g, niffi_t_mat, m, niff_mat, mat_color_type1_for_fog, 0);
    uint32_t fog_alpha = OFF(b.g, niffi_t_mat, m, niff_mat, mat_alpha_type0_for_fog, 0);

    patch(&b, st, st_was, 99);
    expect_bytes(&b, &base_arm, WANT1(ST_INDEX_UNUSED, st, st_path), 0);
    patch(&b, fog, NIFF_MAT_CC_NIFF_PRIM, NIFF_MAT_CC_NIFF_PRIM | NIFF_MAT_CC_NIFF_TEX0);
    expect_bytes(&b, &base_arm, WANT1(ENV_VTX_INDEX, st, st_path), 1);
    patch(&b, st, 99, NIFF_NONE);
    expect_bytes(&b, &base_arm, WANT1(NONE_NOT_ALLOWED, st, st_path), 1);
    patch(&b, fog, NIFF_MAT_CC_NIFF_PRIM | NIFF_MAT_CC_NIFF_TEX0, NIFF_MAT_CC_NIFF_PRIM);
    expect_bytes(&b, &base_arm, NULL, 0, 0);
    patch(&b, st, NIFF_NONE, st_was);

    patch(&b, vc, vc_was, 99);
    expect_bytes(&b, &base_arm, WANT1(COLOR_INDEX_UNUSED, vc, vc_path), 0);
    patch(&b, fog, NIFF_MAT_CC_NIFF_PRIM, NIFF_MAT_CC_NIFF_PRIM | NIFF_MAT_CC_NIFF_VTX);
    expect_bytes(&b, &base_arm, WANT1(ENV_VTX_INDEX, vc, vc_path), 1);
    patch(&b, fog, NIFF_MAT_CC_NIFF_PRIM | NIFF_MAT_CC_NIFF_VTX, NIFF_MAT_CC_NIFF_PRIM);
    patch(&b, vc, 99, vc_was);

    patch(&b, tc, tc_was, 99);
    expect_bytes(&b, &base_arm, WANT1(COLOR_INDEX_UNUSED, tc, tc_path), 0);
    patch(&b, fog_alpha, NIFF_MAT_CC_NIFF_PRIM_ALPHA,
          NIFF_MAT_CC_NIFF_PRIM_ALPHA | NIFF_MAT_CC_NIFF_TRI_ALPHA);
    expect_bytes(&b, &base_arm, WANT1(ENV_TRI_INDEX, tc, tc_path), 1);
    bytes_free(&b);
}

/* Where no Mat reads the colour, 0xffffffff is an honest "none": accepted;
 * E0442 once the Mat takes the vertex colour. */
static void test_unread_none(void)
{
    bytes b = fresh(cube());
    const niff_tri *t = &b.g->tri_list.tri_group[0].tri[3];
    const niff_mat *m = &b.g->mat_list.mat[0];
    uint32_t at = OFF(b.g, niffi_t_tri, t, niff_tri, vtx_color_index1, 0);
    patch(&b, at, t->vtx_color_index1, NIFF_NONE);
    expect_bytes(&b, &base_cube, NULL, 0, 0);
    uint32_t cc = OFF(b.g, niffi_t_mat, m, niff_mat, mat_color_type0, 0);
    patch(&b, cc, NIFF_MAT_CC_NIFF_PRIM, NIFF_MAT_CC_NIFF_PRIM | NIFF_MAT_CC_NIFF_VTX);
    expect_bytes(&b, &base_cube,
                 WANT1(NONE_NOT_ALLOWED, at, "TriList.tri_group[0].tri[3].vtx_color_index1"), 1);
    bytes_free(&b);
}

static void test_obj_cycle(void)
{
    niff_file *f = arm();
    niff_obj *shoulder = &f->obj_list.obj[0], *elbow = &f->obj_list.obj[1];
    CHECK_EQ_U32(elbow->obj_parent_link, 0);
    elbow->obj_child_num = 1;
    elbow->obj_child_link = niffi_alloc(f, 4);
    elbow->obj_child_link[0] = 0;
    shoulder->obj_parent_link = 1;
    bytes b = to_bytes(f);
    expect_model(f, &base_arm,
                 WANT1(OBJ_CYCLE,
                       OFF(b.g, niffi_t_obj, &b.g->obj_list.obj[1], niff_obj, obj_child_link, 0),
                       "ObjList.obj[1].obj_child_link[0]"),
                 1);
    bytes_free(&b);
    niff_free(f);
}

static void test_obj_parent(void)
{
    ARM_PATCH(niffi_t_obj, niff_obj, OBJ1, obj_parent_link, 0, 2, OBJ_PARENT,
              "ObjList.obj[1].obj_parent_link");
}

static void test_obj_parent_none(void)
{
    ARM_PATCH(niffi_t_obj, niff_obj, OBJ1, obj_parent_link, 0, NIFF_NONE, OBJ_PARENT_NONE,
              "ObjList.obj[1].obj_parent_link");
}

static void test_obj_multi_parent(void)
{
    niff_file *f = arm();
    niff_obj *skin = &f->obj_list.obj[2];
    skin->obj_child_num = 1;
    skin->obj_child_link = niffi_alloc(f, 4);
    skin->obj_child_link[0] = 1; /* the elbow, the shoulder's child */
    bytes b = to_bytes(f);
    expect_model(f, &base_arm,
                 WANT1(OBJ_MULTI_PARENT,
                       OFF(b.g, niffi_t_obj, &b.g->obj_list.obj[2], niff_obj, obj_child_link, 0),
                       "ObjList.obj[2].obj_child_link[0]"),
                 1);
    bytes_free(&b);
    niff_free(f);
}

/* ---- Shape / Part --------------------------------------------------------------------- */

static void test_part_tri_group(void)
{
    bytes b = fresh(cube());
    const niff_part *p = &b.g->part_list.part[0];
    uint32_t at = OFF(b.g, niffi_t_part, p, niff_part, tri_group_index, 0);
    patch(&b, at, 0, 3);
    expect_bytes(&b, &base_cube, WANT1(PART_TRI_GROUP, at, "PartList.part[0].tri_group_index"), 0);
    bytes_free(&b);
}

static void test_part_tri_group_none(void)
{
    bytes b = fresh(cube());
    const niff_part *p = &b.g->part_list.part[0];
    uint32_t at = OFF(b.g, niffi_t_part, p, niff_part, tri_group_index, 0);
    patch(&b, at, 0, NIFF_NONE);
    expect_bytes(&b, &base_cube, WANT1(PART_TRI_GROUP_NONE, at, "PartList.part[0].tri_group_index"),
                 0);
    bytes_free(&b);
}

static void test_part_shapes(void)
{
    niff_file *f = cube();
    niff_error err;
    const niff_tri_group *g0 = &f->tri_list.tri_group[0];
    niff_groups g = {g0->vtx.group_index[0],       g0->vtx_nv.group_index[0],
                     g0->tri_nv.group_index[0],    g0->vtx_color.group_index[0],
                     g0->tri_color.group_index[0], g0->st.group_index[0]};
    uint32_t name = niff_add_name(f, "second", &err);
    uint32_t tg = niff_add_tri_group(f, name, &g, &err);
    /* the same triangles, so that the Part's tri_index holds in both */
    for (uint32_t t = 0; t < f->tri_list.tri_group[0].tri_num; t++) {
        niff_tri tri = f->tri_list.tri_group[0].tri[t];
        CHECK_EQ_U32(niff_add_tri(f, tg, &tri, &err), t);
    }
    uint32_t s = niff_add_shape(f, name, NIFF_NONE, NIFF_TAG_TRI_GROUP, tg, NIFF_NONE, &err);
    CHECK(s == 1);
    niff_shape *sh = &f->shape_list.shape[s];
    sh->shape_part_num = 1;
    sh->shape_part_link = niffi_alloc(f, 4);
    sh->shape_part_link[0] = 0;
    bytes b = to_bytes(f);
    expect_model(
        f, &base_cube,
        WANT1(PART_SHAPES,
              OFF(b.g, niffi_t_shape, &b.g->shape_list.shape[1], niff_shape, shape_part_link, 0),
              "ShapeList.shape[1].shape_part_link[0]"),
        0);
    /* a tri_index the second geometry lacks is out of range there */
    f->tri_list.tri_group[1].tri_num--;
    uint32_t last = f->part_list.part[0].part_tri_num - 1;
    CHECK_EQ_U32(f->part_list.part[0].tri_index[last], f->tri_list.tri_group[1].tri_num);
    bytes_free(&b);
    b = to_bytes(f);
    char path[64];
    snprintf(path, sizeof path, "PartList.part[0].tri_index[%u]", last);
    const want w[] = {
        {NIFF_E_PART_SHAPES,
         OFF(b.g, niffi_t_shape, &b.g->shape_list.shape[1], niff_shape, shape_part_link, 0),
         "ShapeList.shape[1].shape_part_link[0]"},
        {NIFF_E_REF_GEOMETRY_TRI,
         OFF(b.g, niffi_t_part, &b.g->part_list.part[0], niff_part, tri_index, last), path},
    };
    expect_model(f, &base_cube, w, 2, 0);
    bytes_free(&b);
    niff_free(f);
}

/* ---- Envelope System -------------------------------------------------------------------- */

static void test_envelope_type(void)
{
    ARM_PATCH(niffi_t_envelope, niff_envelope, ENV0, envelope_type, 0, 1, ENVELOPE_TYPE,
              "EnvelopeList.envelope[0].envelope_type");
}

static void test_table_num(void)
{
    niff_file *f = arm();
    CHECK_EQ_U32(MP0(f)->table_num, 9);
    MP0(f)->table_num = 8;
    bytes b = to_bytes(f);
    expect_model(f, &base_arm,
                 WANT1(TABLE_NUM,
                       OFF(b.g, niffi_t_morph_part, MP0(b.g), niff_morph_part, table_num, 0),
                       "EnvelopeList.envelope[0].morph_part[0].table_num"),
                 1);
    bytes_free(&b);
    niff_free(f);
}

/* Point slot 1 of the WeightedPart at a group of another length. */
#define WP_ALIGN(m, other, CODE)                                                                  \
    do {                                                                                          \
        bytes b_ = fresh(arm());                                                                  \
        const niff_weighted_part *p_ = WP0(b_.g);                                                 \
        uint32_t at_ = OFF(b_.g, niffi_t_weighted_part, p_, niff_weighted_part, m, 1);            \
        patch(&b_, at_, p_->m[1], other);                                                         \
        expect_bytes(&b_, &base_arm,                                                              \
                     WANT1(CODE, at_, "EnvelopeList.envelope[0].weighted_part[0]." #m "[1]"), 1); \
        bytes_free(&b_);                                                                          \
    } while (0)

static void test_wp_vtx_align(void)
{
    niff_file *f = arm();
    uint32_t g = MP0(f)->morph_vtx_group_index[0]; /* 4 vertices, the part has 8 */
    niff_free(f);
    WP_ALIGN(weight_vtx_group_index, g, WP_VTX_ALIGN);
}

static void test_wp_vtx_nv_align(void)
{
    niff_file *f = arm();
    uint32_t g = MP0(f)->morph_vtx_nv_group_index[0];
    niff_free(f);
    WP_ALIGN(weight_vtx_nv_group_index, g, WP_VTX_NV_ALIGN);
}

static void test_wp_tri_align(void)
{
    niff_file *f = arm();
    uint32_t g = MP0(f)->morph_tri_nv_group_index[0]; /* 8 triangles, the part owns 16 */
    niff_free(f);
    WP_ALIGN(weight_tri_nv_group_index, g, WP_TRI_ALIGN);
}

static void test_wp_vtx_color_align(void)
{
    niff_file *f = arm();
    uint32_t g = MP0(f)->morph_vtx_color_group_index[0];
    niff_free(f);
    WP_ALIGN(weight_vtx_color_group_index, g, WP_VTX_COLOR_ALIGN);
}

/* R11: only one per-node VtxColorGroup filled -- a warning */
static void test_wp_vtx_color_one(void)
{
    niff_file *f = arm();
    niff_error err;
    uint32_t empty = niff_add_vtx_color_group(f, NULL, 0, &err);
    CHECK(empty != NIFF_NONE);
    WP0(f)->weight_vtx_color_group_index[1] = empty;
    bytes b = to_bytes(f);
    expect_model(f, &base_arm,
                 WANT1(WP_VTX_COLOR_ONE,
                       OFF(b.g, niffi_t_weighted_part, WP0(b.g), niff_weighted_part,
                           weight_vtx_color_group_index, 1),
                       "EnvelopeList.envelope[0].weighted_part[0].weight_vtx_color_group_index[1]"),
                 0);
    CHECK_EQ_U64(niff_write_memory(f, NULL, NULL, 0, &err), b.size); /* a warning: written */
    bytes_free(&b);
    niff_free(f);
}

static void test_morph_align(void)
{
    niff_file *f = arm();
    uint32_t g = FWP(f, 0)->full_weighted_vtx_group_index; /* 8 vertices, the tables have 4 */
    niff_free(f);
    ARM_PATCH(niffi_t_morph_part, niff_morph_part, MP0, morph_vtx_group_index, 2, g, MORPH_ALIGN,
              "EnvelopeList.envelope[0].morph_part[0].morph_vtx_group_index[2]");
}

static void test_env_vtx_index(void)
{
    bytes b = fresh(arm());
    /* (the texture coordinates: test_env_index_unused) */
    uint32_t at = env_vtx_off(b.g, 0, 1, offsetof(niff_envelope_vtx, vtx_index));
    uint32_t nv = env_vtx_off(b.g, 0, 1, offsetof(niff_envelope_vtx, vtx_nv_index));
    patch(&b, at, ETRI(b.g, 0)->envelope_vtx[1].vtx_index, 99);
    /* vtx_nv_index now differs from vtx_index: R10's warning too */
    want w[2] = {{NIFF_E_ENV_VTX_INDEX, at,
                  "EnvelopeList.envelope[0].envelope_tri[0].envelope_vtx[1].vtx_index"},
                 {NIFF_E_VTX_NV_INDEX, nv,
                  "EnvelopeList.envelope[0].envelope_tri[0].envelope_vtx[1].vtx_nv_index"}};
    expect_bytes(&b, &base_arm, w, 2, 1);
    bytes_free(&b);
}

static void test_env_tri_index(void)
{
    ARM_PATCH(niffi_t_envelope_tri, niff_envelope_tri, ETRI0, tri_nv_index, 0, 99, ENV_TRI_INDEX,
              "EnvelopeList.envelope[0].envelope_tri[0].tri_nv_index");
}

/* Triangle 16 belongs to the WeightedPart (segment 2); its first two corners
 * lie in the WeightedPart, the third in the MorphPart. */
static void test_weight_index(void)
{
    bytes b = fresh(arm());
    CHECK_EQ_U32(ETRI(b.g, 16)->envelope_vtx[0].kind_of_envelope_part, NIFF_TAG_WEIGHTED_PART);
    uint32_t at = env_vtx_off(b.g, 16, 0, offsetof(niff_envelope_vtx, weight_index));
    patch(&b, at, ETRI(b.g, 16)->envelope_vtx[0].weight_index, NIFF_NONE);
    expect_bytes(&b, &base_arm,
                 WANT1(WEIGHT_INDEX, at,
                       "EnvelopeList.envelope[0].envelope_tri[16].envelope_vtx[0].weight_index"),
                 1);
    bytes_free(&b);
}

static void test_weight_index_not_weighted(void)
{
    bytes b = fresh(arm());
    uint32_t at = env_vtx_off(b.g, 0, 0, offsetof(niff_envelope_vtx, weight_index));
    patch(&b, at, NIFF_NONE, 0);
    expect_bytes(&b, &base_arm,
                 WANT1(WEIGHT_INDEX_UNUSED, at,
                       "EnvelopeList.envelope[0].envelope_tri[0].envelope_vtx[0].weight_index"),
                 0);
    bytes_free(&b);
}

static void test_weight_index_tri(void)
{
    bytes b = fresh(arm());
    const niff_envelope_tri *t = ETRI(b.g, 16);
    CHECK(t->weight_index_tri != NIFF_NONE);
    uint32_t at = OFF(b.g, niffi_t_envelope_tri, t, niff_envelope_tri, weight_index_tri, 0);
    patch(&b, at, t->weight_index_tri, NIFF_NONE);
    expect_bytes(
        &b, &base_arm,
        WANT1(WEIGHT_INDEX_TRI, at, "EnvelopeList.envelope[0].envelope_tri[16].weight_index_tri"),
        1);
    bytes_free(&b);
}

static void test_weight_range(void)
{
    bytes b = fresh(arm());
    const niff_weight_group *g = &b.g->weight_list.weight_group[0];
    uint32_t at = OFF(b.g, niffi_t_weight_group, g, niff_weight_group, weight, 0);
    patch(&b, at, f2u(g->weight[0]), f2u(150.0f));
    expect_bytes(&b, &base_arm, WANT1(WEIGHT_RANGE, at, "WeightList.weight_group[0].weight[0]"), 0);
    bytes_free(&b);
}

static void test_weight_not_finite(void)
{
    bytes b = fresh(arm());
    const niff_weight_group *g = &b.g->weight_list.weight_group[0];
    uint32_t at = OFF(b.g, niffi_t_weight_group, g, niff_weight_group, weight, 0);
    patch(&b, at, f2u(g->weight[0]), 0x7fc00000u);
    expect_bytes(&b, &base_arm,
                 WANT1(WEIGHT_NOT_FINITE, at, "WeightList.weight_group[0].weight[0]"), 1);
    bytes_free(&b);
}

/* A sum of 97.4 % (as in a real file): a warning, silenced by a wider tolerance. */
static void test_weight_sum(void)
{
    bytes b = fresh(arm());
    const niff_weight_group *g = &b.g->weight_list.weight_group[0];
    uint32_t at = OFF(b.g, niffi_t_weight_group, g, niff_weight_group, weight, 0);
    CHECK_NEAR(g->weight[0], 75.0, 0);
    patch(&b, at, f2u(g->weight[0]), f2u(72.4f));
    expect_bytes(&b, &base_arm, WANT1(WEIGHT_SUM, at, "WeightList.weight_group[0].weight[0]"), 0);
    niff_check_opts o = {.weight_sum_tolerance = 3.0f};
    niff_check_result r;
    CHECK_EQ_INT(niff_check_memory(b.data, b.size, &o, &r), 0);
    for (uint32_t i = 0; i < r.diag_num; i++) CHECK(r.diag[i].code != NIFF_E_WEIGHT_SUM);
    niff_diag_list_free(&r);
    bytes_free(&b);
}

static void test_vtx_nv_index(void)
{
    bytes b = fresh(arm());
    uint32_t at = env_vtx_off(b.g, 0, 0, offsetof(niff_envelope_vtx, vtx_nv_index));
    patch(&b, at, 0, 1);
    expect_bytes(&b, &base_arm,
                 WANT1(VTX_NV_INDEX, at,
                       "EnvelopeList.envelope[0].envelope_tri[0].envelope_vtx[0].vtx_nv_index"),
                 0);
    bytes_free(&b);
}

static void test_unreferenced_group(void)
{
    niff_file *f = arm();
    niff_error err;
    niff_vtx v = {0, 0, 0};
    uint32_t g = niff_add_vtx_group(f, 0, &v, 1, &err);
    CHECK(g != NIFF_NONE);
    bytes b = to_bytes(f);
    niff_check_result r;
    niff_check(f, NULL, &r);
    char path[64];
    snprintf(path, sizeof path, "VtxList.vtx_group[%u]", g);
    want w[] = {{NIFF_E_UNREFERENCED_GROUP, b.g->vtx_list.vtx_group[g].offset, path}};
    expect(&r, &base_arm, w, 1);
    CHECK_EQ_U32(r.warning_num, base_arm.warning_num + 1);
    niff_diag_list_free(&r);
    bytes_free(&b);
    niff_free(f);
}

static void test_unreferenced_node(void)
{
    niff_file *f = arm();
    niff_error err;
    CHECK_EQ_U32(niff_add_envelope(f, 0, &err), 1);
    const niff_full_weighted_part *p0 = FWP(f, 0);
    niff_groups g = {
        p0->full_weighted_vtx_group_index,       p0->full_weighted_vtx_nv_group_index,
        p0->full_weighted_tri_nv_group_index,    p0->full_weighted_vtx_color_group_index,
        p0->full_weighted_tri_color_group_index, p0->full_weighted_st_group_index};
    CHECK_EQ_U32(niff_add_full_weighted_part(f, 0, 0, NIFF_TAG_OBJ_LIST, 0, &g, &err), 2);
    bytes b = to_bytes(f);
    want w[] = {{NIFF_E_UNREFERENCED_NODE, FWP(b.g, 2)->offset,
                 "EnvelopeList.envelope[0].full_weighted_part[2]"},
                {NIFF_E_UNREFERENCED_NODE, b.g->envelope_list.envelope[1].offset,
                 "EnvelopeList.envelope[1]"}};
    niff_check_result r;
    niff_check(f, NULL, &r);
    expect(&r, &base_arm, w, 2);
    CHECK_EQ_U32(r.warning_num, base_arm.warning_num + 2);
    niff_diag_list_free(&r);
    bytes_free(&b);
    niff_free(f);
}

/* ---- other semantics (06xx) ------------------------------------------------------------ */

static void test_name_chars(void)
{
    bytes b = fresh(arm());
    const niff_name *n = &b.g->name_list.name[1];
    uint32_t at = OFF(b.g, niffi_t_name, n, niff_name, name, 0);
    CHECK(strlen(n->name) >= 2);
    b.data[at + 1] = ' ';
    expect_bytes(&b, &base_arm, WANT1(NAME_CHARS, at + 1, "NameList.name[1].node_name"), 0);
    bytes_free(&b);
}

static void test_obj_child_num(void)
{
    niff_file *f = arm();
    niff_error err;
    uint32_t kids[33];
    for (int k = 0; k < 33; k++) kids[k] = niff_add_obj(f, 0, NIFF_NONE, NULL, &err);
    niff_obj *sh = &f->obj_list.obj[0];
    uint32_t *links = niffi_alloc(f, 34 * 4);
    links[0] = sh->obj_child_link[0];
    for (int k = 0; k < 33; k++) {
        links[k + 1] = kids[k];
        f->obj_list.obj[kids[k]].obj_parent_link = 0;
    }
    sh->obj_child_link = links;
    sh->obj_child_num = 34;
    bytes b = to_bytes(f);
    expect_model(f, &base_arm,
                 WANT1(OBJ_CHILD_NUM,
                       OFF(b.g, niffi_t_obj, &b.g->obj_list.obj[0], niff_obj, obj_child_num, 0),
                       "ObjList.obj[0].obj_child_num"),
                 1);
    bytes_free(&b);
    niff_free(f);
}

static void test_shape_type(void)
{
    ARM_PATCH(niffi_t_shape, niff_shape, SHAPE0, shape_type, 0, 0x17, SHAPE_TYPE,
              "ShapeList.shape[0].shape_type");
}

static void test_mat_tex_num(void)
{
    niff_file *f = arm();
    niff_mat *m = &f->mat_list.mat[0];
    m->tex_num = 3;
    m->tex_index = niffi_alloc(f, 12);
    bytes b = to_bytes(f);
    const niff_mat *q = &b.g->mat_list.mat[0];
    /* there is no Tex, so the three indices are out of range too */
    want w[] = {{NIFF_E_MAT_TEX_NUM, OFF(b.g, niffi_t_mat, q, niff_mat, tex_num, 0),
                 "MatList.mat[0].tex_num"},
                {NIFF_E_REF_TEX, OFF(b.g, niffi_t_mat, q, niff_mat, tex_index, 0),
                 "MatList.mat[0].tex_index[0]"},
                {NIFF_E_REF_TEX, OFF(b.g, niffi_t_mat, q, niff_mat, tex_index, 1),
                 "MatList.mat[0].tex_index[1]"},
                {NIFF_E_REF_TEX, OFF(b.g, niffi_t_mat, q, niff_mat, tex_index, 2),
                 "MatList.mat[0].tex_index[2]"}};
    expect_model(f, &base_arm, w, 4, 1);
    bytes_free(&b);
    niff_free(f);
}

static void test_joint_link(void)
{
    niff_file *f = arm();
    niff_error err;
    uint32_t root = niff_add_chain_root(f, 0, NIFF_NONE, &err);
    uint32_t j = niff_add_joint(f, 0, NIFF2_1ST_JOINT, 1.0f, NIFF_TAG_CHAIN_ROOT_LIST, root, &err);
    CHECK_EQ_U32(j, 0);
    bytes b = to_bytes(f);
    expect_model(
        f, &base_arm,
        WANT1(JOINT_LINK,
              OFF(b.g, niffi_t_joint, &b.g->joint_list.joint[0], niff_joint, joint_index, 0),
              "JointList.joint[0].joint_index"),
        1);
    bytes_free(&b);
    niff_free(f);
}

static void test_anim_constraint(void)
{
    bytes b = fresh(arm());
    const niff_anim_group *g = &b.g->anim_list.anim_group[0];
    uint32_t at = OFF(b.g, niffi_t_anim_group, g, niff_anim_group, use_animation_channel, 0);
    uint32_t kat =
        OFF(b.g, niffi_t_anim_group, g, niff_anim_group, kind_of_orientation_constraint_node, 0);
    patch(&b, at, 0, NIFF2_ANIM_CHANNEL_ORIENTATION_CONSTRAINT);
    expect_bytes(
        &b, &base_arm,
        WANT1(ANIM_CONSTRAINT, kat, "AnimList.anim_group[0].kind_of_orientation_constraint_node"),
        0);
    bytes_free(&b);
}

/* W0607 covers the NIFF 2.0 channel keys (issue 20, section 4): arm_bend's
 * last shoulder key (RotateY, frame 30) set to 0x7fffffff in the bytes is a
 * warning at that key's word (before: nothing), counted from the group's key
 * before it (frame 15). */
static void test_far_channel_key(void)
{
    niff_error err;
    niff_file *f = make_arm_bend(&err);
    if (!f) TEST_FAIL_("make_arm_bend: %s: %s", err.path, err.message);
    bytes b = fresh(f);
    if (!b.g) return;
    const niff_anim_group *g = &b.g->anim_list.anim_group[0];
    CHECK_EQ_U32(g->rotate_y_num, 3);
    uint32_t at = OFF(b.g, niffi_t_anim_group, g, niff_anim_group, rotate_y, 2) +
                  (uint32_t)offsetof(niff_rotate_key, key);
    patch(&b, at, 30, 0x7fffffff);
    niff_check_result base;
    niff_check(b.g, NULL, &base); /* the unpatched model */
    expect_bytes(&b, &base, WANT1(KEY_FRAME_FAR, at, "AnimList.anim_group[0].rotate_y[2].key"), 0);
    niff_check_result r;
    niff_check_memory(b.data, b.size, NULL, &r);
    int seen = 0;
    for (uint32_t i = 0; i < r.diag_num; i++) {
        if (r.diag[i].code != NIFF_E_KEY_FRAME_FAR) continue;
        seen++;
        CHECK_EQ_U32(r.diag[i].offset, at);
        CHECK_STR(r.diag[i].message, "frame 2147483647 is 2147483632 frames after the group's key "
                                     "before it, frame 15 (at 30 frames a second 1.99e+04 hours "
                                     "more); every frame up to it is played and sampled");
    }
    CHECK_EQ_INT(seen, 1);
    niff_diag_list_free(&r);
    niff_diag_list_free(&base);
    bytes_free(&b);
}

/* ---- plumbing ------------------------------------------------------------------------ */

static void test_sorted_and_formatted(void)
{
    bytes b = fresh(arm());
    /* two errors, patched back to front */
    const niff_obj *o = &b.g->obj_list.obj[1];
    const niff_weight_group *g = &b.g->weight_list.weight_group[0];
    uint32_t late = OFF(b.g, niffi_t_weight_group, g, niff_weight_group, weight, 0);
    uint32_t early = OFF(b.g, niffi_t_obj, o, niff_obj, obj_name_index, 0);
    patch(&b, late, f2u(g->weight[0]), 0x7fc00000u);
    patch(&b, early, o->obj_name_index, 9999);
    niff_check_result r;
    CHECK_EQ_INT(niff_check_memory(b.data, b.size, NULL, &r), 1);
    CHECK_EQ_U32(r.error_num, 2);
    for (uint32_t i = 1; i < r.diag_num; i++) CHECK(r.diag[i - 1].offset <= r.diag[i].offset);
    const niff_error *e = niff_check_first_error(&r);
    CHECK(e && e->offset == early && e->code == NIFF_E_REF_NAME);
    niff_check_opts quiet = {.flags = NIFF_CHECK_NO_WARNINGS};
    niff_check_result q;
    niff_check_memory(b.data, b.size, &quiet, &q);
    CHECK_EQ_U32(q.warning_num, 0);
    CHECK_EQ_U32(q.error_num, 2);
    niff_diag_list_free(&q);
    niff_diag_list_free(&r);
    /* NULL / empty input is a diagnostic, not a crash */
    CHECK_EQ_INT(niff_check(NULL, NULL, &r), 1);
    CHECK_EQ_INT(r.diag[0].code, NIFF_E_INVALID_ARGUMENT);
    niff_diag_list_free(&r);
    CHECK_EQ_INT(niff_check_memory("", 0, NULL, &r), 1);
    CHECK_EQ_INT(r.diag[0].code, NIFF_E_TRUNCATED);
    niff_diag_list_free(&r);
    bytes_free(&b);
}

/* docs/codes.md has a row for every code of the table. */
static void test_codes_documented(void)
{
    char *text = read_file(NIFF_SOURCE_DIR "/docs/codes.md", NULL);
    if (!text) {
        TEST_FAIL_("docs/codes.md is missing");
        return;
    }
    static const niff_code all[] = {
#define CODE_(name, num, sev, summary) NIFF_E_##name,
        NIFF_CODES(CODE_)
#undef CODE_
    };
    for (size_t i = 1; i < sizeof all / sizeof all[0]; i++) {
        char code[8], row[16];
        snprintf(row, sizeof row, "| %s |", niff_code_name(all[i], code));
        if (!strstr(text, row)) TEST_FAIL_("docs/codes.md has no row %s", row);
    }
    free(text);
}

int main(void)
{
    niff_file *a = arm(), *c = cube();
    niff_check(a, NULL, &base_arm);
    niff_check(c, NULL, &base_cube);
    niff_free(a);
    niff_free(c);

    RUN(test_examples_clean);
    RUN(test_example_files_clean);

    RUN(test_tag);
    RUN(test_element_size);
    RUN(test_list_size);
    RUN(test_size_array);
    RUN(test_file_size);
    RUN(test_version);
    RUN(test_trailing_bytes);
    RUN(test_duplicate_list);
    RUN(test_list_num_byte);
    RUN(test_header_size);
    RUN(test_this_index);
    RUN(test_list_missing);
    RUN(test_list_absent_r3);
    RUN(test_list_order);

    RUN(test_ref_name);
    RUN(test_ref_external_name);
    RUN(test_ref_vtx_group);
    RUN(test_ref_vtx_nv_group);
    RUN(test_ref_tri_nv_group);
    RUN(test_ref_vtx_color_group);
    RUN(test_ref_tri_color_group);
    RUN(test_ref_st_group);
    RUN(test_ref_obj);
    RUN(test_ref_chain_root);
    RUN(test_ref_joint);
    RUN(test_ref_weight_group);
    RUN(test_ref_effector);
    RUN(test_ref_shape);
    RUN(test_ref_part);
    RUN(test_ref_mat);
    RUN(test_ref_tex);
    RUN(test_ref_anim_group);
    RUN(test_ref_tri_group);
    RUN(test_ref_envelope);
    RUN(test_ref_geometry_tri);
    RUN(test_ref_envelope_part);
    RUN(test_index_in_group);
    RUN(test_kind);
    RUN(test_kind_envelope_vtx);
    RUN(test_none_not_allowed);
    RUN(test_unnamed_accepted);
    RUN(test_index_no_group);
    RUN(test_external);
    RUN(test_external_ignored);
    RUN(test_color_index_unused);
    RUN(test_local_light_unused);
    RUN(test_tex_img_unused);
    RUN(test_st_index_unused);
    RUN(test_env_index_unused);
    RUN(test_unread_none);
    RUN(test_blend2niff_style);
    RUN(test_obj_cycle);
    RUN(test_obj_parent);
    RUN(test_obj_parent_none);
    RUN(test_obj_multi_parent);
    RUN(test_part_tri_group);
    RUN(test_part_tri_group_none);
    RUN(test_part_shapes);

    RUN(test_envelope_type);
    RUN(test_table_num);
    RUN(test_wp_vtx_align);
    RUN(test_wp_vtx_nv_align);
    RUN(test_wp_tri_align);
    RUN(test_wp_vtx_color_align);
    RUN(test_wp_vtx_color_one);
    RUN(test_morph_align);
    RUN(test_env_vtx_index);
    RUN(test_env_tri_index);
    RUN(test_weight_index);
    RUN(test_weight_index_not_weighted);
    RUN(test_weight_index_tri);
    RUN(test_weight_range);
    RUN(test_weight_not_finite);
    RUN(test_weight_sum);
    RUN(test_vtx_nv_index);
    RUN(test_unreferenced_group);
    RUN(test_unreferenced_node);

    RUN(test_name_chars);
    RUN(test_obj_child_num);
    RUN(test_shape_type);
    RUN(test_mat_tex_num);
    RUN(test_joint_link);
    RUN(test_anim_constraint);
    RUN(test_far_channel_key);
    RUN(test_sorted_and_formatted);
    RUN(test_codes_documented);

    niff_diag_list_free(&base_arm);
    niff_diag_list_free(&base_cube);
    return test_summary();
}
