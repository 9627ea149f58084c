/* The reader's errors on hand-made damage, with exact expectations: the code,
 * the byte offset and the field path of each one, worked out from
 * docs/format.md (the derivation is next to each file below), not taken
 * from the reader's output. docs/decisions.md: a layout size that disagrees
 * with the contents is reported at the offset of that size word. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "niff/niff.h"
#include "sample_bytes.h"
#include "test.h"

#define NONE 0xffffffffu

/* ---- building the files ----------------------------------------------------- */

/* The NIFF 1.0 FileHeader of real files: 25 words, NEB and UEB 0.
 * Returns where its list counts start (word 4, offset 16). */
static size_t header_niff1(sb *s)
{
    SB_W(s, 0x05000100, 0 /* file_size */, 0 /* header_tag */, 100);
    size_t counts = s->n;
    for (int i = 0; i < 19; i++) sb_w(s, 0);
    SB_W(s, 0, 0);
    return counts;
}

/* The NIFF 2.0 FileHeader with a NEB of `neb` bytes: as many of the nine
 * NIFF 2.0 list counts as fit (a real file has all nine, neb = 36). */
static size_t header_niff2(sb *s, uint32_t neb)
{
    SB_W(s, 0x02010200, 0, 0, 100 + neb);
    size_t counts = s->n;
    for (int i = 0; i < 19; i++) sb_w(s, 0);
    SB_W(s, neb, 0);
    for (uint32_t i = 0; i < neb / 4; i++) sb_w(s, 0);
    return counts;
}

/* An Obj without LODs, children or links: 22 words (88 bytes), then in a
 * NIFF 2.0 file a NEB of `neb` bytes holding the first neb/4 of its 7 NIFF 2.0
 * words (28 in real files). */
static void obj(sb *s, sb_list *l, int niff2, uint32_t neb)
{
    sb_elem_begin(s, l);
    sb_el e = sb_el_begin(s, 0x00020100, l->i);
    SB_W(s, 0 /* name */, 1 /* state */, 0, 0, 0, 0, 0 /* render_pri */, NONE, NONE, 0);
    SB_W(s, 0 /* lod */, 0 /* child */, NONE /* parent */, NONE, NONE, NONE, NONE);
    SB_W(s, niff2 ? neb : 0, 0);
    static const uint32_t neb_words[7] = {0, 0, NONE, NONE, 0, 0, 0};
    if (niff2) sb_ws(s, (int)(neb / 4), neb_words);
    sb_el_end(s, e);
    sb_elem_end(s, l);
}

static void obj_list(sb *s, size_t counts, int n, int niff2, uint32_t neb)
{
    size_t ls = s->n;
    sb_list l = sb_list_begin(s, 0x00020000, (uint32_t)n);
    for (int i = 0; i < n; i++) obj(s, &l, niff2, neb);
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_OBJ, ls);
}

static void empty_name_list(sb *s, size_t counts)
{
    size_t ls = s->n;
    sb_list l = sb_list_begin(s, 0x00110000, 0);
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_NAME, ls);
}

static void finish(sb *s)
{
    sb_patch(s, 4, (uint32_t)s->n);
}

/* File A, NIFF 1.0, 332 bytes:
 *     0 FileHeader (100)
 *   100 ObjList: 100 obj_list_tag, 104 obj_list_header_size (24 + 4*2 = 32),
 *       108 obj_list_size (208), 112 obj_num (2), 116 neb, 120 ueb,
 *       124 obj_num_byte[0], 128 obj_num_byte[1]
 *   132 obj[0]: 132 obj_tag, 136 this_obj_index, 140 obj_size (88), 184 obj_lod_num
 *       (word 13), 212 neb (word 20), 216 ueb (word 21)
 *   220 obj[1]: 220 obj_tag, 228 obj_size; ends at 308, the end of the ObjList
 *   308 NameList, empty (24 bytes) */
static sb file_a(void)
{
    sb s = {0};
    size_t counts = header_niff1(&s);
    obj_list(&s, counts, 2, 0, 0);
    empty_name_list(&s, counts);
    finish(&s);
    return s;
}

/* File B, NIFF 1.0, 152 bytes: one Name "abcde" padded with 3 NULs.
 *   100 NameList: 112 name_num (1), 124 name_num_byte[0]
 *   128 name[0]: 128 name_tag, 136 name_header_size (16), 140 name_size (24),
 *       144 'a' ... 148 'e', 149-151 NUL */
static sb file_b(void)
{
    sb s = {0};
    size_t counts = header_niff1(&s);
    size_t ls = s.n;
    sb_list l = sb_list_begin(&s, 0x00110000, 1);
    sb_elem_begin(&s, &l);
    sb_name(&s, 0x00110100, 0, "abcde", 3);
    sb_elem_end(&s, &l);
    sb_list_end(&s, &l);
    sb_set_count(&s, counts, H_NAME, ls);
    finish(&s);
    return s;
}

/* File C, NIFF 2.0: FileHeader with a NEB of `header_neb` bytes, then an
 * ObjList with one Obj whose NEB is `obj_neb` bytes. With the real sizes
 * (36, 28): 0 FileHeader (136), 136 ObjList (header 28), 164 obj[0]
 * (88 + 28 = 116 bytes, its NEB at 252), 280 end. */
static sb file_c(uint32_t header_neb, uint32_t obj_neb)
{
    sb s = {0};
    size_t counts = header_niff2(&s, header_neb);
    obj_list(&s, counts, 1, 1, obj_neb);
    finish(&s);
    return s;
}

/* ---- expectations ------------------------------------------------------------- */

static void expect_ok(sb s, int line)
{
    niff_error err;
    niff_file *f = niff_read_memory(s.b, s.n, NULL, &err);
    if (!f) TEST_FAIL_("line %d: read failed: %s: %s", line, err.path, err.message);
    niff_free(f);
}
#define EXPECT_OK(s) expect_ok((s), __LINE__)

/* Reads, expects the error, frees the bytes. */
static void expect_error(sb s, const niff_read_opts *opts, niff_code code, uint32_t offset,
                         const char *path, int line)
{
    niff_error err;
    niff_file *f = niff_read_memory(s.b, s.n, opts, &err);
    if (f) {
        TEST_FAIL_("line %d: read succeeded, want code %d at %u", line, (int)code, offset);
    } else if (err.code != code || !err.has_offset || err.offset != offset ||
               strcmp(err.path, path) != 0 || err.message[0] == 0) {
        TEST_FAIL_("line %d: got code %d at %u (has_offset %d) \"%s\": %s\n"
                   "    want code %d at %u \"%s\"",
                   line, (int)err.code, err.offset, err.has_offset, err.path, err.message,
                   (int)code, offset, path);
    }
    niff_free(f);
    free(s.b);
}
#define EXPECT_ERROR(s, code, offset, path) \
    expect_error((s), NULL, (code), (offset), (path), __LINE__)

/* s with word `at` replaced by v. */
static sb with_word(sb s, size_t at, uint32_t v)
{
    sb_patch(&s, at, v);
    return s;
}

/* ---- tests ---------------------------------------------------------------------- */

static void test_base_files_read(void)
{
    sb a = file_a(), b = file_b(), c = file_c(36, 28);
    CHECK_EQ_U64(a.n, 332);
    CHECK_EQ_U64(b.n, 152);
    CHECK_EQ_U64(c.n, 280);
    EXPECT_OK(a);
    EXPECT_OK(b);
    EXPECT_OK(c);
    niff_error err;
    niff_file *f = niff_read_memory(b.b, b.n, NULL, &err);
    if (f) {
        CHECK_STR(f->name_list.name[0].name, "abcde");
        CHECK_EQ_U32(f->name_list.name[0].name_pad, 3);
    }
    niff_free(f);
    free(a.b);
    free(b.b);
    free(c.b);
    /* the hand-written samples with every structure read as well */
    for (int niff2 = 0; niff2 <= 1; niff2++) {
        sb s = {0};
        s.b = sample_file(niff2, &s.n);
        EXPECT_OK(s);
        free(s.b);
    }
}

/* An element size 4 too large or too small, at the size word (140 or 228). */
static void test_element_size(void)
{
    /* obj[0] says 92: its 88 bytes end 4 before its size does */
    EXPECT_ERROR(with_word(file_a(), 140, 92), NIFF_E_ELEMENT_SIZE, 140, "ObjList.obj[0].obj_size");
    /* obj[0] says 84: its user_extension_block_size (216) lies past that */
    EXPECT_ERROR(with_word(file_a(), 140, 84), NIFF_E_ELEMENT_SIZE, 140, "ObjList.obj[0].obj_size");
    /* obj[1] says 92: 220 + 92 runs past the end of the ObjList (308) */
    EXPECT_ERROR(with_word(file_a(), 228, 92), NIFF_E_ELEMENT_SIZE, 228, "ObjList.obj[1].obj_size");
    /* file_header_num_byte 96: the UEB size word (96) is outside; 104: 4 bytes unused */
    EXPECT_ERROR(with_word(file_a(), 12, 96), NIFF_E_ELEMENT_SIZE, 12,
                 "FileHeader.file_header_num_byte");
    EXPECT_ERROR(with_word(file_a(), 12, 104), NIFF_E_ELEMENT_SIZE, 12,
                 "FileHeader.file_header_num_byte");
}

/* A count whose array does not fit: reported at the array (the count may be
 * what is wrong), with the code of the size that bounds it. */
static void test_array_past_element(void)
{
    /* obj[0] obj_lod_num 1: obj_lod_dist would start at 220, where obj[0] ends */
    EXPECT_ERROR(with_word(file_a(), 184, 1), NIFF_E_ELEMENT_SIZE, 220,
                 "ObjList.obj[0].obj_lod_dist");
}

static void test_list_size(void)
{
    /* 212: the ObjList would end at 312, its contents end at 308 */
    EXPECT_ERROR(with_word(file_a(), 108, 212), NIFF_E_LIST_SIZE, 108, "ObjList.obj_list_size");
    /* 236: 100 + 236 runs past the data (332) */
    EXPECT_ERROR(with_word(file_a(), 108, 236), NIFF_E_LIST_SIZE, 108, "ObjList.obj_list_size");
    /* 204: the list ends at 304, so obj[1] (220 + 88) no longer fits in it; the
     * reader cannot tell which of the two sizes is wrong and names the inner one */
    EXPECT_ERROR(with_word(file_a(), 108, 204), NIFF_E_ELEMENT_SIZE, 228,
                 "ObjList.obj[1].obj_size");
}

static void test_size_array(void)
{
    EXPECT_ERROR(with_word(file_a(), 124, 92), NIFF_E_SIZE_ARRAY, 124, "ObjList.obj_num_byte[0]");
    EXPECT_ERROR(with_word(file_a(), 128, 84), NIFF_E_SIZE_ARRAY, 128, "ObjList.obj_num_byte[1]");
}

static void test_file_size(void)
{
    EXPECT_ERROR(with_word(file_a(), 4, 336), NIFF_E_FILE_SIZE, 4, "FileHeader.file_size");
    /* the 4 bytes from 328 on are past file_size */
    EXPECT_ERROR(with_word(file_a(), 4, 328), NIFF_E_TRAILING_BYTES, 328, "FileHeader.file_size");
    /* 4 more bytes than file_size says */
    sb s = file_a();
    sb_w(&s, 0);
    EXPECT_ERROR(s, NIFF_E_TRAILING_BYTES, 332, "FileHeader.file_size");
    /* file_size counting 4 zero bytes after the NameList: a word 0 is no list tag */
    s = file_a();
    sb_w(&s, 0);
    finish(&s);
    EXPECT_ERROR(s, NIFF_E_UNKNOWN_LIST, 332, "");
}

static void test_bad_tag(void)
{
    EXPECT_ERROR(with_word(file_a(), 220, 0x00020101), NIFF_E_BAD_TAG, 220,
                 "ObjList.obj[1].obj_tag");
    EXPECT_ERROR(with_word(file_a(), 8, 1), NIFF_E_BAD_TAG, 8, "FileHeader.header_tag");
}

static void test_lists(void)
{
    /* 0x00140000 is no list; an empty NameList has the shape of an empty
     * ObjList, EnvelopeList, ... so retagging it makes the other cases */
    EXPECT_ERROR(with_word(file_a(), 308, 0x00140000), NIFF_E_UNKNOWN_LIST, 308, "");
    EXPECT_ERROR(with_word(file_a(), 308, 0x00020000), NIFF_E_DUPLICATE_LIST, 308, "ObjList");
    EXPECT_ERROR(with_word(file_a(), 308, 0x00220000), NIFF_E_NIFF2_LIST_IN_NIFF1, 308,
                 "EnvelopeList");
    /* the same EnvelopeList is fine in a NIFF 2.0 file */
    sb s = file_c(36, 28);
    sb_list l = sb_list_begin(&s, 0x00220000, 0);
    sb_list_end(&s, &l);
    finish(&s);
    EXPECT_OK(s);
    free(s.b);
}

static void test_version(void)
{
    EXPECT_ERROR(with_word(file_a(), 0, 0x05000300), NIFF_E_VERSION, 0, "FileHeader.version");
}

/* A file that is not NIFF at all says what it looks like (E0117), not that
 * its version is wrong (E0110, as before for every one of these). */
static void test_not_niff(void)
{
    static const struct {
        const char *bytes;
        size_t size;
        const char *message;
    } cases[] = {
        {"glTF\x02\0\0\0\x10\0\0\0JSON", 16, "not a NIFF file (looks like glTF binary)"},
        {"Kaydara FBX Binary  \0\x1a\0", 23, "not a NIFF file (looks like FBX binary)"},
        {"PK\x03\x04\x14\0\0\0", 8, "not a NIFF file (looks like ZIP archive)"},
        {"\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16, "not a NIFF file (looks like PNG image)"},
        {"xof 0303bin 0032", 16, "not a NIFF file (looks like DirectX .x model)"},
        {"{\"asset\":{\"version\":\"2.0\"}}", 27,
         "not a NIFF file (looks like JSON text (a .gltf?))"},
        {"# Blender OBJ\nv 0 0 0\n", 22, "not a NIFF file (looks like text)"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        niff_error err;
        niff_file *f = niff_read_memory(cases[i].bytes, cases[i].size, NULL, &err);
        CHECK(f == NULL);
        CHECK_EQ_INT(err.code, NIFF_E_NOT_NIFF);
        CHECK(err.has_offset && err.offset == 0);
        CHECK_STR(err.path, "FileHeader");
        CHECK_STR(err.message, cases[i].message);
        niff_free(f);
    }
    /* binary bytes of no known format keep E0110 */
    EXPECT_ERROR(with_word(file_a(), 0, 0x00000003), NIFF_E_VERSION, 0, "FileHeader.version");
}

/* NIFF 2.0 fields that do not fit in their NintendoExtensionBlock: at the
 * first field that is cut off. */
static void test_neb_short(void)
{
    /* FileHeader NEB 32: 8 of the 9 list counts; the 9th would be at 100 + 32 */
    EXPECT_ERROR(file_c(32, 28), NIFF_E_NEB_SHORT, 132, "FileHeader.external_name_list_num_byte");
    /* Obj NEB 24 (header 136, ObjList 136, obj[0] 164, NEB 252): the 7th word at 276 */
    EXPECT_ERROR(file_c(36, 24), NIFF_E_NEB_SHORT, 276, "ObjList.obj[0].external_obj_num");
    EXPECT_ERROR(file_c(36, 0), NIFF_E_NEB_SHORT, 252,
                 "ObjList.obj[0].obj_render_cycle_type_for_fog");
}

/* Extension block sizes that run past their structure: at the size word. */
static void test_ext_size(void)
{
    EXPECT_ERROR(with_word(file_a(), 212, 8), NIFF_E_EXT_SIZE, 212,
                 "ObjList.obj[0].nintendo_extension_block_size");
    EXPECT_ERROR(with_word(file_a(), 216, 4), NIFF_E_EXT_SIZE, 216,
                 "ObjList.obj[0].user_extension_block_size");
}

static void test_name_padding(void)
{
    sb s = file_b();
    s.b[150] = 'x';
    EXPECT_ERROR(s, NIFF_E_NAME_STRING, 150, "NameList.name[0].node_name");
}

/* obj_num 0xffffffff: the first array it sizes is obj_num_byte (124). Over
 * the default max_count it is a limit error; with no count limit, its 16 GiB
 * do not fit in the 24-byte ObjList (so no error is ever an allocation). */
static void test_count_all_ones(void)
{
    sb s = {0};
    size_t counts = header_niff1(&s);
    size_t ls = s.n;
    SB_W(&s, 0x00020000, 24, 24, NONE, 0, 0);
    sb_set_count(&s, counts, H_OBJ, ls);
    finish(&s);
    CHECK_EQ_U64(s.n, 124);
    sb t = {0};
    sb_bytes(&t, s.b, s.n);
    EXPECT_ERROR(s, NIFF_E_LIMIT_COUNT, 124, "ObjList.obj_num_byte");
    niff_read_opts unlimited = {.max_count = UINT32_MAX, .max_alloc = (size_t)16 << 10};
    expect_error(t, &unlimited, NIFF_E_LIST_SIZE, 124, "ObjList.obj_num_byte", __LINE__);
}

int main(void)
{
    RUN(test_base_files_read);
    RUN(test_element_size);
    RUN(test_array_past_element);
    RUN(test_list_size);
    RUN(test_size_array);
    RUN(test_file_size);
    RUN(test_bad_tag);
    RUN(test_lists);
    RUN(test_version);
    RUN(test_not_niff);
    RUN(test_neb_short);
    RUN(test_ext_size);
    RUN(test_name_padding);
    RUN(test_count_all_ones);
    return test_summary();
}
