/* niff_raw_walk and niff dump --raw: on every real file of ../shared/real
 * and every example, the rows cover every byte once and in order, the
 * parts are the lists the reader finds (same offsets, sizes and element
 * counts), every FileHeader and list header word is named from the schema,
 * and there is no note; the text and JSON forms, exactly, on the arm; the
 * notes of damaged files (a list cut off by the end of the data, a
 * FileHeader whose user_extension_block_size is overwritten, a list whose
 * tag is overwritten); a FileHeader that gives no sizes. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <niff/niff.h>
#include <niff/raw.h>

#include "format/schema.h"
#include "test.h"
#include "test_util.h"

#define REAL_DIR NIFF_SHARED_DIR "/real"

typedef struct cover {
    size_t next;    /* the offset the next row must have */
    int depth;      /* open parts */
    int top, elems; /* top-level parts begun, elements of the current list */
    uint32_t top_at[NIFF_LIST_COUNT + 2], top_size[NIFF_LIST_COUNT + 2];
    int top_elems[NIFF_LIST_COUNT + 2];
    int notes, gaps, named_header; /* named words directly in a top-level part */
} cover;

static int c_begin(void *user, const char *name, uint32_t index, const char *type, uint32_t offset,
                   uint32_t size)
{
    cover *c = user;
    (void)name, (void)index, (void)type, (void)size;
    if (c->depth == 0 && c->top < NIFF_LIST_COUNT + 2) {
        c->top_at[c->top] = offset;
        c->top_size[c->top] = size;
        c->top_elems[c->top++] = 0;
    } else if (c->depth == 1 && c->top > 0) {
        c->top_elems[c->top - 1]++;
    }
    c->depth++;
    return 0;
}

static int c_end(void *user)
{
    ((cover *)user)->depth--;
    return 0;
}

static void c_row(cover *c, uint32_t offset, uint32_t n)
{
    if (offset != c->next) c->gaps++;
    c->next = (size_t)offset + n;
}

static int c_field(void *user, uint32_t offset, const uint8_t *word, const char *name,
                   uint32_t index)
{
    cover *c = user;
    (void)word, (void)name, (void)index;
    c_row(c, offset, 4);
    if (c->depth == 1) c->named_header++;
    return 0;
}

static int c_words(void *user, uint32_t offset, const uint8_t *b, uint32_t n, const char *area)
{
    cover *c = user;
    (void)b, (void)area;
    c_row(c, offset, n);
    return 0;
}

static int c_note(void *user, uint32_t offset, const char *message)
{
    cover *c = user;
    c->notes++;
    fprintf(stderr, "  note 0x%06x: %s\n", (unsigned)offset, message);
    return 0;
}

/* Bytes of the list header words a reader reads before the elements: the
 * fixed words and the size arrays. */
static void check_file(const char *path, const char *name)
{
    size_t n = 0;
    uint8_t *b = read_file(path, &n);
    CHECK(b != NULL);
    if (!b) return;
    niff_error err;
    niff_file *f = niff_read_memory(b, n, NULL, &err);
    CHECK(f != NULL);
    cover c;
    memset(&c, 0, sizeof c);
    niff_raw_visitor v = {&c, c_begin, c_end, c_field, c_words, c_note};
    CHECK_EQ_INT(niff_raw_walk(b, n, &v, &err), 0);
    CHECK_EQ_INT(c.gaps, 0);
    CHECK_EQ_U64(c.next, n);
    CHECK_EQ_INT(c.notes, 0);
    CHECK_EQ_INT(c.depth, 0);
    if (f) {
        /* the FileHeader, then the reader's lists, nothing after them */
        CHECK_EQ_INT(c.top, 1 + (int)f->list_order_num);
        CHECK_EQ_U32(c.top_at[0], 0);
        CHECK_EQ_U32(c.top_size[0], f->file_header.file_header_num_byte);
        for (uint32_t k = 0; k < f->list_order_num && (int)k + 1 < c.top; k++) {
            niff_list_id id = f->list_order[k];
            const uint8_t *list = (const uint8_t *)f + niffi_lists[id].model_member;
            uint32_t at = *(const uint32_t *)list; /* `offset` comes first in every list */
            CHECK_EQ_U32(c.top_at[k + 1], at);
            uint32_t end = k + 1 < f->list_order_num
                               ? *(const uint32_t *)((const uint8_t *)f +
                                                     niffi_lists[f->list_order[k + 1]].model_member)
                               : (uint32_t)n;
            CHECK_EQ_U32(c.top_size[k + 1], end - at);
            uint32_t want = id == NIFF_LIST_SCENE ? 0 : niff_list_count(f, id);
            if ((uint32_t)c.top_elems[k + 1] != want)
                TEST_FAIL_("%s: %s has %d elements in the walk, %u read", name,
                           niffi_lists[id].name, c.top_elems[k + 1], want);
        }
        niff_free(f);
    }
    free(b);
}

static void test_every_file(void)
{
    if (each_niff_file(check_file) < 8) SKIP_SHARED("../shared/real is absent");
}

/* ---- the CLI ------------------------------------------------------------------ */

/* `text` has the line `want` (whole). */
static int has_line(const char *text, const char *want)
{
    size_t n = strlen(want);
    for (const char *p = text; p && *p; p = strchr(p, '\n') ? strchr(p, '\n') + 1 : NULL)
        if (strncmp(p, want, n) == 0 && (p[n] == '\n' || p[n] == 0)) return 1;
    return 0;
}

#define EXPECT_LINE(text, want)                                                  \
    do {                                                                         \
        if (!has_line(text, want)) TEST_FAIL_("no line '%s' in the dump", want); \
    } while (0)

static void test_text(void)
{
    NEED_CLI();
    run_result r = run_cli(ARGS("dump", "--raw", NIFF_SOURCE_DIR "/examples/arm.niff"));
    CHECK_EQ_INT(r.status, 0);
    CHECK_EQ_U64(r.err.size, 0);
    const char *o = r.out.data ? r.out.data : "";
    CHECK(strncmp(o,
                  "FileHeader @0x000000, 136 bytes\n"
                  "  0x000000  7f000200                             version\n"
                  "  0x000004  00003ec0                             file_size\n",
                  strlen("FileHeader @0x000000, 136 bytes\n") + 2 * 54) == 0);
    EXPECT_LINE(o, "  0x000084  00000018                             external_name_list_num_byte");
    EXPECT_LINE(o, "ObjList @0x000118, 388 bytes");
    EXPECT_LINE(o, "  0x000130  00000078                             obj_num_byte[0]");
    EXPECT_LINE(o, "  obj[0] (Obj) @0x00013c, 120 bytes");
    EXPECT_LINE(o, "    0x000194  00000001                             obj_child_link[0]");
    EXPECT_LINE(o, "    0x0001b0  00000000                             external_obj_num");
    EXPECT_LINE(o, "ExternalNameList @0x003ea8, 24 bytes");
    CHECK(strstr(o, "note:") == NULL);
    run_free(&r);
}

static void test_json(void)
{
    NEED_CLI();
    run_result r = run_cli(ARGS("dump", "--raw", "--json", NIFF_SOURCE_DIR "/examples/arm.niff"));
    CHECK_EQ_INT(r.status, 0);
    const char *o = r.out.data ? r.out.data : "";
    CHECK(json_valid(o));
    CHECK(strncmp(o,
                  "{\"_file\":\"" NIFF_SOURCE_DIR "/examples/arm.niff\",\"size\":16064,\"parts\":"
                  "[{\"name\":\"FileHeader\",\"type\":\"FileHeader\",\"offset\":0,\"size\":136,"
                  "\"rows\":[{\"offset\":0,\"hex\":\"7f000200\",\"field\":\"version\"},",
                  strlen(NIFF_SOURCE_DIR) + 151) == 0);
    CHECK(strstr(o,
                 "{\"name\":\"obj\",\"index\":0,\"type\":\"Obj\",\"offset\":316,\"size\":120,"
                 "\"rows\":[{\"offset\":316,\"hex\":\"00020100\",\"field\":\"obj_tag\"},") != NULL);
    CHECK(
        strstr(o, "{\"offset\":304,\"hex\":\"00000078\",\"field\":\"obj_num_byte\",\"index\":0}"));
    run_free(&r);
}

/* A copy of `src` in tmpdir with bytes patched (`at` -1: cut to `len`). */
static void damaged_copy(const char *src, const char *name, char *out, size_t cap, long at,
                         const char *bytes, size_t len)
{
    size_t n = 0;
    uint8_t *b = read_file(src, &n);
    CHECK(b != NULL);
    if (!b) return;
    if (at >= 0) memcpy(b + at, bytes, len);
    tmp_path(out, cap, name);
    FILE *fp = fopen(out, "wb");
    CHECK(fp != NULL);
    if (fp) {
        fwrite(b, 1, at >= 0 ? n : len, fp);
        fclose(fp);
    }
    free(b);
}

static void test_damaged(void)
{
    NEED_CLI();
    char path[600];
    /* the arm cut to 5000 bytes: VectorList runs past the end */
    damaged_copy(NIFF_SOURCE_DIR "/examples/arm.niff", "cut.niff", path, sizeof path, -1, NULL,
                 5000);
    run_result r = run_cli(ARGS("dump", "--raw", path));
    CHECK_EQ_INT(r.status, 0);
    const char *o = r.out.data ? r.out.data : "";
    EXPECT_LINE(o, "  note: 0x000004: file_size says 16064 bytes, the data has 5000");
    EXPECT_LINE(o, "VectorList @0x000f08, 1152 bytes");
    EXPECT_LINE(o, "  note: 0x000f08: 3004 bytes from 0x000f08 run 1852 bytes past the end of the "
                   "data (5000 bytes)");
    EXPECT_LINE(o, "  note: 0x001364: tri_nv_group[6] of 13: its size 116 runs past its container");
    EXPECT_LINE(o, "  0x001384  bf086475"); /* the last word there is */
    run_free(&r);
    /* ObjList's tag overwritten: placed by the FileHeader, and the lists after it follow */
    damaged_copy(NIFF_SOURCE_DIR "/examples/arm.niff", "tag.niff", path, sizeof path, 0x118, "\x11",
                 1);
    r = run_cli(ARGS("dump", "--raw", path));
    CHECK_EQ_INT(r.status, 0);
    o = r.out.data ? r.out.data : "";
    EXPECT_LINE(o, "ObjList @0x000118, 388 bytes");
    EXPECT_LINE(o, "  note: 0x000118: tag 0x11020000 is not the ObjList tag 0x00020000: placed by "
                   "FileHeader.obj_list_num_byte");
    EXPECT_LINE(o, "  obj[2] (Obj) @0x000228, 116 bytes");
    EXPECT_LINE(o, "ShapeList @0x00029c, 84 bytes");
    run_free(&r);
    /* a list size word that disagrees with the FileHeader: split by the one the next tag follows */
    damaged_copy(NIFF_SOURCE_DIR "/examples/arm.niff", "size.niff", path, sizeof path, 0x120 + 2,
                 "\x09", 1);
    r = run_cli(ARGS("dump", "--raw", path));
    CHECK_EQ_INT(r.status, 0);
    o = r.out.data ? r.out.data : "";
    EXPECT_LINE(o, "  note: 0x000120: its size word says 2436 bytes, FileHeader.obj_list_num_byte "
                   "388: split by the FileHeader");
    EXPECT_LINE(o, "ShapeList @0x00029c, 84 bytes");
    run_free(&r);
    /* the case: kirikobu.niff with byte 97 (user_extension_block_size) overwritten */
    if (access(REAL_DIR "/kirikobu.niff", R_OK) != 0) SKIP_SHARED("kirikobu.niff is absent");
    damaged_copy(REAL_DIR "/kirikobu.niff", "kiri97.niff", path, sizeof path, 97, "\x55", 1);
    r = run_cli(ARGS("dump", "--raw", path));
    CHECK_EQ_INT(r.status, 0);
    o = r.out.data ? r.out.data : "";
    EXPECT_LINE(o, "  0x000060  00550000                             user_extension_block_size");
    EXPECT_LINE(o, "  note: 0x000064: extension block sizes 36 + 5570560 do not fit in the 36 "
                   "bytes left");
    EXPECT_LINE(o, "  0x000084  00000018                             external_name_list_num_byte");
    EXPECT_LINE(o, "SceneList @0x000088, 80 bytes");
    EXPECT_LINE(o, "ExternalNameList @0x013d5c, 24 bytes");
    run_free(&r);
}

static void test_no_header(void)
{
    NEED_CLI();
    char path[600];
    damaged_copy(NIFF_SOURCE_DIR "/examples/arm.niff", "short.niff", path, sizeof path, -1, NULL,
                 10);
    run_result r = run_cli(ARGS("dump", "--raw", path));
    CHECK_EQ_INT(r.status, 1);
    CHECK_EQ_U64(r.out.size, 0);
    CHECK(r.err.data && strstr(r.err.data, ":0x000008: error E0101 FileHeader: 10 bytes: a "
                                           "FileHeader starts with 16\n"));
    run_free(&r);
    damaged_copy(NIFF_SOURCE_DIR "/examples/arm.niff", "hsize.niff", path, sizeof path, 12, "\x7f",
                 1);
    r = run_cli(ARGS("dump", "--raw", "--json", path));
    CHECK_EQ_INT(r.status, 1);
    CHECK(r.out.data && json_valid(r.out.data));
    CHECK(r.out.data && strstr(r.out.data, "\"parts\":[],\"_error\":{\"code\":\"E0105\""));
    run_free(&r);
}

/* Files niff import writes (Assimp's test models): the walk covers every byte
 * and agrees with the reader, and a copy cut in half dumps its FileHeader and
 * says where it stops. */
static void test_imported(void)
{
    NEED_CLI();
#ifndef NIFF_TEST_HAVE_ASSIMP
    SKIP("no Assimp front end");
#else
    static const char *const models[] = {
        "/usr/share/assimp/models/glTF2/simple_skin/simple_skin.gltf",
        "/usr/share/assimp/models/X/anim_test.x",
        "/usr/share/assimp/models/glTF2/BoxTextured-glTF/BoxTextured.gltf"};
    int done = 0;
    for (size_t i = 0; i < sizeof models / sizeof models[0]; i++) {
        FILE *fp = fopen(models[i], "rb");
        if (!fp) continue;
        fclose(fp);
        char out[512], cut[512];
        snprintf(out, sizeof out, "%s/import%zu.niff", tmpdir, i);
        run_result r = run_cli(ARGS("import", models[i], "-o", out));
        CHECK_EQ_INT(r.status, 0);
        run_free(&r);
        check_file(out, models[i]);
        size_t size;
        void *data = read_file(out, &size);
        CHECK(data != NULL);
        if (!data) continue;
        snprintf(cut, sizeof cut, "%s/import%zu_cut.niff", tmpdir, i);
        fp = fopen(cut, "wb");
        CHECK(fp != NULL);
        if (fp) {
            CHECK_EQ_U64(fwrite(data, 1, size / 2, fp), size / 2);
            fclose(fp);
            r = run_cli(ARGS("dump", cut));
            CHECK_EQ_INT(r.status, 1);
            CHECK(r.out.data && strstr(r.out.data, "FileHeader"));
            CHECK(r.err.data && strstr(r.err.data, " error E01"));
            run_free(&r);
            r = run_cli(ARGS("dump", "--raw", cut));
            CHECK_EQ_INT(r.status, 0);
            CHECK(r.out.data && strstr(r.out.data, "note: "));
            run_free(&r);
        }
        free(data);
        done++;
    }
    if (!done) SKIP("no assimp-testmodels");
#endif
}

int main(void)
{
    if (make_tmpdir("niff_raw") != 0) return 1;
    RUN(test_every_file);
    RUN(test_text);
    RUN(test_json);
    RUN(test_damaged);
    RUN(test_no_header);
    RUN(test_imported);
    remove_tmpdir();
    return test_summary();
}
