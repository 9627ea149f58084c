/* When niff_write_* refuse a model (api/write_policy.c, docs/decisions.md
 * "When the writer refuses a model"): a built model with an error is refused
 * by default, a model read from a file is written as it is, NIFF_WRITE_CHECK
 * and NIFF_WRITE_NO_CHECK override, and `niff rewrite` copies any readable
 * file, printing the checker's errors as warnings. The broken model is the
 * arm of examples/make_examples.c with one Obj's obj_shape_link out of range. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <unistd.h>

#define NIFF_EXAMPLES_NO_MAIN
#include "../examples/make_examples.c"

#include "format/schema.h"
#include "test.h"
#include "test_util.h"

#define BAD_PATH "ObjList.obj[1].obj_shape_link"

/* The arm, built, with obj[1].obj_shape_link = 99 (ShapeList has 1 Shape). */
static niff_file *broken_arm(void)
{
    niff_error err;
    niff_file *f = make_arm(&err);
    if (!f) {
        TEST_FAIL_("make_arm: %s", err.message);
        return NULL;
    }
    f->obj_list.obj[1].obj_shape_link = 99;
    return f;
}

/* The model's bytes, written without the checker. */
static test_buf unchecked_bytes(const niff_file *f)
{
    test_buf b = {NULL, 0};
    niff_error err;
    niff_write_opts no = {.flags = NIFF_WRITE_NO_CHECK};
    size_t n = niff_write_memory(f, &no, NULL, 0, &err);
    CHECK(n > 0);
    b.data = n ? malloc(n) : NULL;
    if (b.data && niff_write_memory(f, &no, b.data, n, &err) == n) b.size = n;
    return b;
}

/* Offset of obj[1].obj_shape_link in `b`. */
static uint32_t bad_offset(const test_buf *b)
{
    niff_error err;
    uint32_t off = 0;
    niff_file *g = niff_read_memory(b->data, b->size, NULL, &err);
    CHECK(g != NULL);
    if (g)
        CHECK(niffi_field_offset(g, &niffi_t_obj, &g->obj_list.obj[1],
                                 offsetof(niff_obj, obj_shape_link), 0, &off));
    niff_free(g);
    CHECK(off != 0);
    return off;
}

static void expect_refused(const niff_file *f, const niff_write_opts *opts, uint32_t off)
{
    niff_error err;
    memset(&err, 0, sizeof err);
    CHECK_EQ_U64(niff_write_memory(f, opts, NULL, 0, &err), 0);
    CHECK_EQ_INT(err.code, NIFF_E_REF_SHAPE);
    CHECK_EQ_U32(err.offset, off);
    CHECK_STR(err.path, BAD_PATH);
}

/* Built: refused by default and with NIFF_WRITE_CHECK, written with NO_CHECK. */
static void test_built_model(void)
{
    niff_file *f = broken_arm();
    if (!f) return;
    test_buf b = unchecked_bytes(f);
    uint32_t off = bad_offset(&b);
    expect_refused(f, NULL, off);
    niff_write_opts check = {.flags = NIFF_WRITE_CHECK};
    expect_refused(f, &check, off);
    /* niff_write_file: refused, and nothing is left at the path */
    char path[512];
    niff_error err;
    tmp_path(path, sizeof path, "built.niff");
    CHECK_EQ_INT(niff_write_file(f, path, NULL, &err), -1);
    CHECK_EQ_INT(err.code, NIFF_E_REF_SHAPE);
    CHECK(access(path, F_OK) != 0);
    free(b.data);
    niff_free(f);
}

/* Read from bytes: written as read by default (memory and file), refused
 * with NIFF_WRITE_CHECK. */
static void test_read_model(void)
{
    niff_file *f = broken_arm();
    if (!f) return;
    test_buf b = unchecked_bytes(f);
    niff_free(f);
    uint32_t off = bad_offset(&b);
    niff_error err;
    niff_file *g = niff_read_memory(b.data, b.size, NULL, &err);
    CHECK(g != NULL);
    if (!g) {
        free(b.data);
        return;
    }
    CHECK_EQ_U64(niff_write_memory(g, NULL, NULL, 0, &err), b.size);
    uint8_t *out = malloc(b.size);
    CHECK(out != NULL);
    if (out) {
        CHECK_EQ_U64(niff_write_memory(g, NULL, out, b.size, &err), b.size);
        CHECK_MEM(out, b.data, b.size);
    }
    free(out);
    char path[512];
    tmp_path(path, sizeof path, "read.niff");
    CHECK_EQ_INT(niff_write_file(g, path, NULL, &err), 0);
    test_buf w = slurp(path);
    CHECK_EQ_U64(w.size, b.size);
    if (w.data && w.size == b.size) CHECK_MEM(w.data, b.data, b.size);
    free(w.data);
    niff_write_opts check = {.flags = NIFF_WRITE_CHECK};
    expect_refused(g, &check, off);
    /* a read model the user marks as new (file_size 0) is checked again */
    g->file_header.file_size = 0;
    expect_refused(g, NULL, off);
    niff_free(g);
    free(b.data);
}

static void test_bad_arguments(void)
{
    niff_error err;
    niff_write_opts both = {.flags = NIFF_WRITE_CHECK | NIFF_WRITE_NO_CHECK};
    niff_file *f = broken_arm();
    if (!f) return;
    memset(&err, 0, sizeof err);
    CHECK_EQ_U64(niff_write_memory(f, &both, NULL, 0, &err), 0);
    CHECK_EQ_INT(err.code, NIFF_E_INVALID_ARGUMENT);
    niff_free(f);
    memset(&err, 0, sizeof err);
    CHECK_EQ_U64(niff_write_memory(NULL, NULL, NULL, 0, &err), 0);
    CHECK_EQ_INT(err.code, NIFF_E_INVALID_ARGUMENT);
    char path[512];
    tmp_path(path, sizeof path, "null.niff");
    memset(&err, 0, sizeof err);
    CHECK_EQ_INT(niff_write_file(NULL, path, NULL, &err), -1);
    CHECK_EQ_INT(err.code, NIFF_E_INVALID_ARGUMENT);
    CHECK(access(path, F_OK) != 0);
}

/* Writes the bytes to tmpdir/name. */
static void put_file(const char *name, const test_buf *b, char *path, size_t size)
{
    tmp_path(path, size, name);
    FILE *fp = fopen(path, "wb");
    CHECK(fp != NULL);
    if (!fp) return;
    CHECK_EQ_U64(fwrite(b->data, 1, b->size, fp), b->size);
    CHECK_EQ_INT(fclose(fp), 0);
}

static void expect_copy(const char *path, const test_buf *b)
{
    test_buf w = slurp(path);
    CHECK(w.data != NULL);
    CHECK_EQ_U64(w.size, b->size);
    if (w.data && w.size == b->size) CHECK_MEM(w.data, b->data, b->size);
    free(w.data);
}

/* niff rewrite: a copy with the error as a warning; --strict refuses,
 * --no-check is silent, both together are a usage error. */
static void test_cli_rewrite(void)
{
    NEED_CLI();
    niff_file *f = broken_arm();
    if (!f) return;
    test_buf b = unchecked_bytes(f);
    niff_free(f);
    char in[512], out[512], want[1024];
    put_file("broken.niff", &b, in, sizeof in);
    tmp_path(out, sizeof out, "out.niff");

    run_result r = run_cli(ARGS("rewrite", in, out));
    CHECK_EQ_INT(r.status, 0);
    expect_copy(out, &b);
    snprintf(want, sizeof want, "%s:0x%06x: warning E0414 " BAD_PATH ": 99 out of range", in,
             bad_offset(&b));
    if (!r.err.data || !strstr(r.err.data, want))
        TEST_FAIL_("stderr lacks \"%s\": %s", want, r.err.data ? r.err.data : "(none)");
    snprintf(want, sizeof want,
             "niff rewrite: %s: the checker finds 1 error (0 not shown); written as read\n", in);
    if (!r.err.data || !strstr(r.err.data, want))
        TEST_FAIL_("stderr lacks \"%s\": %s", want, r.err.data ? r.err.data : "(none)");
    run_free(&r);
    remove(out);

    r = run_cli(ARGS("rewrite", "--strict", in, out));
    CHECK_EQ_INT(r.status, 1);
    CHECK(access(out, F_OK) != 0);
    snprintf(want, sizeof want, "%s:0x%06x: error E0414 " BAD_PATH ": 99 out of range", in,
             bad_offset(&b));
    if (!r.err.data || !strstr(r.err.data, want))
        TEST_FAIL_("stderr lacks \"%s\": %s", want, r.err.data ? r.err.data : "(none)");
    run_free(&r);

    r = run_cli(ARGS("rewrite", in, out, "--no-check"));
    CHECK_EQ_INT(r.status, 0);
    CHECK_STR(r.err.data, "");
    expect_copy(out, &b);
    run_free(&r);

    r = run_cli(ARGS("rewrite", in, out, "--no-check", "--strict"));
    CHECK_EQ_INT(r.status, 2);
    run_free(&r);
    free(b.data);
}

/* Thirteen errors: ten lines, then the count of the others. */
static void test_cli_rewrite_many(void)
{
    NEED_CLI();
    niff_error err;
    niff_file *f = make_arm(&err);
    CHECK(f != NULL);
    if (!f) return;
    CHECK_EQ_U32(f->vtx_list.vtx_group_num, 13);
    for (uint32_t i = 0; i < f->vtx_list.vtx_group_num; i++)
        f->vtx_list.vtx_group[i].vtx_group_name_index = 9999;
    test_buf b = unchecked_bytes(f);
    niff_free(f);
    char in[512], out[512], want[1024];
    put_file("many.niff", &b, in, sizeof in);
    tmp_path(out, sizeof out, "many_out.niff");
    run_result r = run_cli(ARGS("rewrite", in, out));
    CHECK_EQ_INT(r.status, 0);
    expect_copy(out, &b);
    int lines = 0;
    for (const char *p = r.err.data; p && (p = strstr(p, ": warning E0401 ")) != NULL; p++) lines++;
    CHECK_EQ_INT(lines, 10);
    snprintf(want, sizeof want,
             "niff rewrite: %s: the checker finds 13 errors (3 not shown); written as read\n", in);
    if (!r.err.data || !strstr(r.err.data, want))
        TEST_FAIL_("stderr lacks \"%s\": %s", want, r.err.data ? r.err.data : "(none)");
    run_free(&r);
    free(b.data);
}

int main(void)
{
    if (make_tmpdir("niff_test_write_policy") != 0) return 1;
    RUN(test_built_model);
    RUN(test_read_model);
    RUN(test_bad_arguments);
    RUN(test_cli_rewrite);
    RUN(test_cli_rewrite_many);
    remove_tmpdir();
    return test_summary();
}
