/* `niff check`, run as a program (NIFF_CLI_PATH, under NIFF_EMULATOR when
 * cross-built): the exact diagnostic line and JSON object for a broken file,
 * exit codes 0 / 1 / 2, --strict, unreadable and damaged input. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <unistd.h>

#define NIFF_EXAMPLES_NO_MAIN
#include "../examples/make_examples.c"

#include "format/schema.h"
#include "format/write.h"
#include "test.h"
#include "test_util.h"

/* The arm's bytes, written to tmpdir/name; *g gets the model read back for
 * offsets. */
static int write_arm(const char *name, char *path, size_t size, niff_file **g)
{
    niff_error err;
    niff_file *f = make_arm(&err);
    uint8_t *data = NULL;
    size_t n = 0;
    if (!f || niffi_write_buffer(f, 0, NULL, &data, &n, &err) != 0) {
        niff_free(f);
        TEST_FAIL_("cannot build the arm");
        return -1;
    }
    niff_free(f);
    *g = niff_read_memory(data, n, NULL, &err);
    tmp_path(path, size, name);
    FILE *fp = fopen(path, "wb");
    int ok = fp && fwrite(data, 1, n, fp) == n;
    if (fp && fclose(fp) != 0) ok = 0;
    free(data);
    if (!ok || !*g) TEST_FAIL_("cannot write %s", path);
    return ok && *g ? 0 : -1;
}

static void poke(const char *path, uint32_t off, uint32_t v)
{
    FILE *fp = fopen(path, "r+b");
    CHECK(fp != NULL);
    if (!fp) return;
    uint8_t w[4] = {(uint8_t)(v >> 24), (uint8_t)(v >> 16), (uint8_t)(v >> 8), (uint8_t)v};
    CHECK(fseek(fp, (long)off, SEEK_SET) == 0);
    CHECK(fwrite(w, 1, 4, fp) == 4);
    fclose(fp);
}

static uint32_t offset_of(const niff_file *g, const niffi_type *t, const void *e, size_t m)
{
    uint32_t o = 0;
    CHECK(niffi_field_offset(g, t, e, m, 0, &o));
    return o;
}

static void test_clean(void)
{
    NEED_CLI();
    char path[512];
    niff_file *g;
    if (write_arm("clean.niff", path, sizeof path, &g) != 0) return;
    run_result r = run_cli(ARGS("check", path));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.out.data && !strstr(r.out.data, ": error "));
    char want[600];
    snprintf(want, sizeof want, "%s: 0 errors, ", path);
    CHECK(r.err.data && strncmp(r.err.data, want, strlen(want)) == 0);
    run_free(&r);
    r = run_cli(ARGS("check", "--json", path));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.out.data && r.out.data[0] == '[' && !strstr(r.out.data, "\"error\""));
    run_free(&r);
    niff_free(g);
}

static void test_error_line_and_json(void)
{
    NEED_CLI();
    char path[512];
    niff_file *g;
    if (write_arm("broken.niff", path, sizeof path, &g) != 0) return;
    uint32_t at =
        offset_of(g, &niffi_t_obj, &g->obj_list.obj[1], offsetof(niff_obj, obj_name_index));
    poke(path, at, 9999);
    char want[1024];
    run_result r = run_cli(ARGS("check", path));
    CHECK_EQ_INT(r.status, 1);
    snprintf(want, sizeof want,
             "%s:0x%06x: error E0401 ObjList.obj[1].obj_name_index: 9999 out of range "
             "(NameList has %u names)\n",
             path, at, g->name_list.name_num);
    CHECK_STR(r.out.data, want);
    run_free(&r);
    r = run_cli(ARGS("check", path, "--json"));
    CHECK_EQ_INT(r.status, 1);
    snprintf(want, sizeof want,
             "[{\"severity\":\"error\",\"code\":\"E0401\",\"offset\":%u,\"path\":\"ObjList.obj[1]."
             "obj_name_index\",\"message\":\"9999 out of range (NameList has %u names)\"}]\n",
             at, g->name_list.name_num);
    CHECK_STR(r.out.data, want);
    run_free(&r);
    niff_free(g);
}

/* Warnings alone exit 0, or 1 with --strict. */
static void test_strict(void)
{
    NEED_CLI();
    char path[512];
    niff_file *g;
    if (write_arm("warning.niff", path, sizeof path, &g) != 0) return;
    uint32_t at =
        offset_of(g, &niffi_t_obj, &g->obj_list.obj[1], offsetof(niff_obj, obj_parent_link));
    poke(path, at, NIFF_NONE); /* R13 */
    run_result r = run_cli(ARGS("check", path));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.out.data && strstr(r.out.data, ": warning W0446 ObjList.obj[1].obj_parent_link: "));
    run_free(&r);
    r = run_cli(ARGS("check", "--strict", path));
    CHECK_EQ_INT(r.status, 1);
    run_free(&r);
    niff_free(g);
}

static void test_damaged_and_unreadable(void)
{
    NEED_CLI();
    char path[512];
    niff_file *g;
    if (write_arm("short.niff", path, sizeof path, &g) != 0) return;
    CHECK(truncate(path, 100) == 0);
    run_result r = run_cli(ARGS("check", path));
    CHECK_EQ_INT(r.status, 1);
    CHECK(r.out.data && strstr(r.out.data, ": error E01")); /* a reader code */
    run_free(&r);
    char missing[600];
    tmp_path(missing, sizeof missing, "no-such-file.niff");
    r = run_cli(ARGS("check", missing));
    CHECK_EQ_INT(r.status, 1);
    run_free(&r);
    niff_free(g);
}

static void test_usage(void)
{
    NEED_CLI();
    run_result r = run_cli(ARGS("check"));
    CHECK_EQ_INT(r.status, 2);
    run_free(&r);
    r = run_cli(ARGS("check", "a.niff", "b.niff"));
    CHECK_EQ_INT(r.status, 2);
    run_free(&r);
    r = run_cli(ARGS("check", "--frobnicate", "a.niff"));
    CHECK_EQ_INT(r.status, 2);
    run_free(&r);
    r = run_cli(ARGS("check", "--help"));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.out.data && strstr(r.out.data, "usage: niff check FILE [--json] [--strict]"));
    run_free(&r);
}

static void test_env_animal(void)
{
    NEED_CLI();
    const char *path = NIFF_SHARED_DIR "/real/env_animal.niff";
    if (access(path, R_OK) != 0) SKIP_SHARED("../shared/real/env_animal.niff is absent");
    run_result r = run_cli(ARGS("check", path));
    CHECK_EQ_INT(r.status, 0);
    int lines = 0;
    for (const char *p = r.out.data; p && *p; p++) lines += *p == '\n';
    CHECK_EQ_INT(lines, 9);
    CHECK(r.out.data && !strstr(r.out.data, ": error "));
    run_free(&r);
}

int main(void)
{
    if (make_tmpdir("niff_test_check_cli") != 0) return 1;
    RUN(test_clean);
    RUN(test_error_line_and_json);
    RUN(test_strict);
    RUN(test_damaged_and_unreadable);
    RUN(test_usage);
    RUN(test_env_animal);
    remove_tmpdir();
    return test_summary();
}
