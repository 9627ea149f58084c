/* `niff check`, run as a program (NIFF_CLI_PATH, under NIFF_EMULATOR when
 * cross-built): the exact diagnostic line and JSON object for a broken file,
 * exit codes 0 / 1 / 2, --strict, unreadable and damaged input. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#define NIFF_EXAMPLES_NO_MAIN
#include "../examples/make_examples.c"

#include "schema.h"
#include "test.h"
#include "write.h"

static char tmpdir[256];

typedef struct run_result {
    int status;
    char *out, *err;
} run_result;

static char *slurp(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp) return NULL;
    size_t cap = 4096, n = 0;
    char *b = malloc(cap + 1);
    while (b) {
        size_t got = fread(b + n, 1, cap - n, fp);
        n += got;
        if (got == 0) break;
        if (n == cap) {
            char *p = realloc(b, 2 * cap + 1);
            if (!p) {
                free(b);
                b = NULL;
                break;
            }
            b = p;
            cap *= 2;
        }
    }
    if (b) b[n] = '\0';
    fclose(fp);
    return b;
}

static void quoted(char *cmd, size_t cap, const char *arg)
{
    size_t n = strlen(cmd);
    if (n + 4 < cap) cmd[n++] = ' ', cmd[n++] = '\'';
    for (; *arg && n + 6 < cap; arg++) {
        if (*arg == '\'') {
            memcpy(cmd + n, "'\\''", 4);
            n += 4;
        } else {
            cmd[n++] = *arg;
        }
    }
    if (n + 2 < cap) cmd[n++] = '\'';
    cmd[n] = '\0';
}

static run_result run(const char *const *args)
{
    char cmd[8192], out[512], err[512];
    snprintf(out, sizeof out, "%s/out.txt", tmpdir);
    snprintf(err, sizeof err, "%s/err.txt", tmpdir);
    snprintf(cmd, sizeof cmd, "%s", NIFF_EMULATOR);
    quoted(cmd, sizeof cmd, NIFF_CLI_PATH);
    for (; *args; args++) quoted(cmd, sizeof cmd, *args);
    strncat(cmd, " >", sizeof cmd - strlen(cmd) - 1);
    quoted(cmd, sizeof cmd, out);
    strncat(cmd, " 2>", sizeof cmd - strlen(cmd) - 1);
    quoted(cmd, sizeof cmd, err);
    int rc = system(cmd);
    run_result r = {rc != -1 && WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(out), slurp(err)};
    return r;
}

static void run_free(run_result *r)
{
    free(r->out);
    free(r->err);
}

#define ARGS(...) ((const char *const[]){__VA_ARGS__, NULL})
#define NEED_CLI()                                                \
    do {                                                          \
        if (!NIFF_CLI_PATH[0]) SKIP("the CLI is not built");      \
    } while (0)

/* The arm's bytes, written to tmpdir/name; *g gets the model read back for
 * offsets. */
static int write_arm(const char *name, char *path, size_t size, niff_file **g)
{
    niff_error err;
    niff_file *f = make_arm(&err);
    uint8_t *data = NULL;
    size_t n = 0;
    if (!f || niffi_write_buffer(f, 0, &data, &n, &err) != 0) {
        niff_free(f);
        TEST_FAIL_("cannot build the arm");
        return -1;
    }
    niff_free(f);
    *g = niff_read_memory(data, n, NULL, &err);
    snprintf(path, size, "%s/%s", tmpdir, name);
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
    run_result r = run(ARGS("check", path));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.out && !strstr(r.out, ": error "));
    char want[600];
    snprintf(want, sizeof want, "%s: 0 errors, ", path);
    CHECK(r.err && strncmp(r.err, want, strlen(want)) == 0);
    run_free(&r);
    r = run(ARGS("check", "--json", path));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.out && r.out[0] == '[' && !strstr(r.out, "\"error\""));
    run_free(&r);
    niff_free(g);
}

static void test_error_line_and_json(void)
{
    NEED_CLI();
    char path[512];
    niff_file *g;
    if (write_arm("broken.niff", path, sizeof path, &g) != 0) return;
    uint32_t at = offset_of(g, &niffi_t_obj, &g->obj_list.obj[1],
                            offsetof(niff_obj, obj_name_index));
    poke(path, at, 9999);
    char want[1024];
    run_result r = run(ARGS("check", path));
    CHECK_EQ_INT(r.status, 1);
    snprintf(want, sizeof want,
             "%s:0x%06x: error E0401 ObjList.obj[1].obj_name_index: 9999 out of range "
             "(NameList has %u names)\n",
             path, at, g->name_list.name_num);
    CHECK_STR(r.out, want);
    run_free(&r);
    r = run(ARGS("check", path, "--json"));
    CHECK_EQ_INT(r.status, 1);
    snprintf(want, sizeof want,
             "[{\"severity\":\"error\",\"code\":\"E0401\",\"offset\":%u,\"path\":\"ObjList.obj[1]."
             "obj_name_index\",\"message\":\"9999 out of range (NameList has %u names)\"}]\n",
             at, g->name_list.name_num);
    CHECK_STR(r.out, want);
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
    uint32_t at = offset_of(g, &niffi_t_obj, &g->obj_list.obj[1],
                            offsetof(niff_obj, obj_parent_link));
    poke(path, at, NIFF_NONE); /* R13 */
    run_result r = run(ARGS("check", path));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.out && strstr(r.out, ": warning W0446 ObjList.obj[1].obj_parent_link: "));
    run_free(&r);
    r = run(ARGS("check", "--strict", path));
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
    run_result r = run(ARGS("check", path));
    CHECK_EQ_INT(r.status, 1);
    CHECK(r.out && strstr(r.out, ": error E01")); /* a reader code */
    run_free(&r);
    char missing[600];
    snprintf(missing, sizeof missing, "%s/no-such-file.niff", tmpdir);
    r = run(ARGS("check", missing));
    CHECK_EQ_INT(r.status, 1);
    run_free(&r);
    niff_free(g);
}

static void test_usage(void)
{
    NEED_CLI();
    run_result r = run(ARGS("check"));
    CHECK_EQ_INT(r.status, 2);
    run_free(&r);
    r = run(ARGS("check", "a.niff", "b.niff"));
    CHECK_EQ_INT(r.status, 2);
    run_free(&r);
    r = run(ARGS("check", "--frobnicate", "a.niff"));
    CHECK_EQ_INT(r.status, 2);
    run_free(&r);
    r = run(ARGS("check", "--help"));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.out && strstr(r.out, "usage: niff check FILE [--json] [--strict]"));
    run_free(&r);
}

static void test_env_animal(void)
{
    NEED_CLI();
    const char *path = NIFF_SHARED_DIR "/real/env_animal.niff";
    if (access(path, R_OK) != 0) SKIP("../shared/real/env_animal.niff is absent");
    run_result r = run(ARGS("check", path));
    CHECK_EQ_INT(r.status, 0);
    int lines = 0;
    for (const char *p = r.out; p && *p; p++) lines += *p == '\n';
    CHECK_EQ_INT(lines, 9);
    CHECK(r.out && !strstr(r.out, ": error "));
    run_free(&r);
}

int main(void)
{
    snprintf(tmpdir, sizeof tmpdir, "%s", "/tmp/niff_test_check_cli_XXXXXX");
    if (!mkdtemp(tmpdir)) {
        perror("mkdtemp");
        return 1;
    }
    RUN(test_clean);
    RUN(test_error_line_and_json);
    RUN(test_strict);
    RUN(test_damaged_and_unreadable);
    RUN(test_usage);
    RUN(test_env_animal);
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", tmpdir);
    return test_summary();
}
