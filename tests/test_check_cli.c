/* `niff check`, run as a program (NIFF_CLI_PATH, under NIFF_EMULATOR when
 * cross-built): the exact diagnostic line, summary line and JSON object for a
 * broken file, exit codes 0 / 1 / 2, --strict, --max-issues, several files,
 * unreadable (missing, a directory) and damaged input. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <sys/stat.h>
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
    snprintf(want, sizeof want,
             "{\"file\":\"%s\",\"errors\":0,\"warnings\":0,\"truncated\":false,\"issues\":[]}\n",
             path);
    CHECK_STR(r.out.data, want);
    CHECK_STR(r.err.data, "");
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
    snprintf(want, sizeof want, "%s: 1 error, 0 warnings, 0 not shown\n", path);
    CHECK_STR(r.err.data, want);
    run_free(&r);
    r = run_cli(ARGS("check", path, "--json"));
    CHECK_EQ_INT(r.status, 1);
    snprintf(want, sizeof want,
             "{\"file\":\"%s\",\"errors\":1,\"warnings\":0,\"truncated\":false,\"issues\":["
             "{\"severity\":\"error\",\"code\":\"E0401\",\"offset\":%u,\"path\":\"ObjList.obj[1]."
             "obj_name_index\",\"message\":\"9999 out of range (NameList has %u names)\"}]}\n",
             path, at, g->name_list.name_num);
    CHECK_STR(r.out.data, want);
    CHECK_STR(r.err.data, "");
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
    /* a file that cannot be read: a code, the system's reason, no offset */
    char missing[600], want[1400];
    tmp_path(missing, sizeof missing, "no-such-file.niff");
    r = run_cli(ARGS("check", missing));
    CHECK_EQ_INT(r.status, 1);
    snprintf(want, sizeof want, "%s: error E0205: cannot open %s: No such file or directory\n",
             missing, missing);
    CHECK_STR(r.out.data, want);
    snprintf(want, sizeof want, "%s: 1 error, 0 warnings, 0 not shown\n", missing);
    CHECK_STR(r.err.data, want);
    run_free(&r);
    r = run_cli(ARGS("check", "--json", missing));
    CHECK_EQ_INT(r.status, 1);
    snprintf(want, sizeof want,
             "{\"file\":\"%s\",\"errors\":1,\"warnings\":0,\"truncated\":false,\"issues\":["
             "{\"severity\":\"error\",\"code\":\"E0205\",\"offset\":null,\"path\":\"\","
             "\"message\":\"cannot open %s: No such file or directory\"}]}\n",
             missing, missing);
    CHECK_STR(r.out.data, want);
    run_free(&r);
    /* a directory opens, but does not read */
    r = run_cli(ARGS("check", tmpdir));
    CHECK_EQ_INT(r.status, 1);
    snprintf(want, sizeof want, "%s: error E0205: cannot read %s: Is a directory\n", tmpdir,
             tmpdir);
    CHECK_STR(r.out.data, want);
    run_free(&r);
    r = run_cli(ARGS("check", "--json", tmpdir));
    CHECK_EQ_INT(r.status, 1);
    CHECK(json_valid(r.out.data));
    CHECK(r.out.data && strstr(r.out.data, "\"code\":\"E0205\",\"offset\":null,"));
    run_free(&r);
    niff_free(g);
}

/* Several files: each its own report, exit 1 when one has an error. */
static void test_several_files(void)
{
    NEED_CLI();
    char clean[512], broken[512], missing[512], want[2048];
    niff_file *g, *h;
    if (write_arm("several_clean.niff", clean, sizeof clean, &g) != 0) return;
    if (write_arm("several_broken.niff", broken, sizeof broken, &h) != 0) {
        niff_free(g);
        return;
    }
    poke(broken,
         offset_of(h, &niffi_t_obj, &h->obj_list.obj[1], offsetof(niff_obj, obj_name_index)), 9999);
    tmp_path(missing, sizeof missing, "several_missing.niff");
    run_result r = run_cli(ARGS("check", clean, broken, missing));
    CHECK_EQ_INT(r.status, 1);
    snprintf(want, sizeof want,
             "%s: 0 errors, 0 warnings, 0 not shown\n%s: 1 error, 0 warnings, 0 not shown\n"
             "%s: 1 error, 0 warnings, 0 not shown\n",
             clean, broken, missing);
    CHECK_STR(r.err.data, want);
    int lines = 0;
    for (const char *p = r.out.data; p && *p; p++) lines += *p == '\n';
    CHECK_EQ_INT(lines, 2);
    run_free(&r);
    r = run_cli(ARGS("check", "--json", clean, broken, missing));
    CHECK_EQ_INT(r.status, 1);
    /* JSON Lines: one valid document per line, in operand order */
    const char *p = r.out.data ? r.out.data : "";
    const char *files[3] = {clean, broken, missing};
    for (int k = 0; k < 3; k++) {
        const char *nl = strchr(p, '\n');
        CHECK(nl != NULL);
        if (!nl) break;
        char *line = malloc((size_t)(nl - p) + 1);
        if (!line) break;
        memcpy(line, p, (size_t)(nl - p));
        line[nl - p] = '\0';
        CHECK(json_valid(line));
        snprintf(want, sizeof want, "{\"file\":\"%s\",\"errors\":%d,", files[k], k ? 1 : 0);
        CHECK(strncmp(line, want, strlen(want)) == 0);
        free(line);
        p = nl + 1;
    }
    CHECK_STR(p, "");
    run_free(&r);
    r = run_cli(ARGS("check", clean, clean));
    CHECK_EQ_INT(r.status, 0);
    run_free(&r);
    niff_free(g);
    niff_free(h);
}

/* --max-issues: errors before warnings, the rest counted. The arm with
 * its 13 VtxGroup names out of range (13 errors, from offset 0x33c on) and
 * an obj_parent_link 0xffffffff (one warning, earlier in the file). */
static void test_max_issues(void)
{
    NEED_CLI();
    char path[512], want[1400];
    niff_file *g;
    if (write_arm("many.niff", path, sizeof path, &g) != 0) return;
    CHECK_EQ_U32(g->vtx_list.vtx_group_num, 13);
    uint32_t warn_at =
        offset_of(g, &niffi_t_obj, &g->obj_list.obj[1], offsetof(niff_obj, obj_parent_link));
    poke(path, warn_at, NIFF_NONE);
    for (uint32_t i = 0; i < g->vtx_list.vtx_group_num; i++)
        poke(path,
             offset_of(g, &niffi_t_vtx_group, &g->vtx_list.vtx_group[i],
                       offsetof(niff_vtx_group, vtx_group_name_index)),
             9999);
    run_result r = run_cli(ARGS("check", path));
    CHECK_EQ_INT(r.status, 1);
    snprintf(want, sizeof want, "%s: 13 errors, 1 warning, 0 not shown\n", path);
    CHECK_STR(r.err.data, want);
    run_free(&r);

    r = run_cli(ARGS("check", "--max-issues", "3", path));
    CHECK_EQ_INT(r.status, 1);
    snprintf(want, sizeof want, "%s: 13 errors, 1 warning, 11 not shown\n", path);
    CHECK_STR(r.err.data, want);
    int lines = 0;
    for (const char *p = r.out.data; p && *p; p++) lines += *p == '\n';
    CHECK_EQ_INT(lines, 3);
    CHECK(r.out.data && !strstr(r.out.data, " warning "));
    snprintf(want, sizeof want,
             "%s:0x%06x: error E0401 VtxList.vtx_group[0].vtx_group_name_index: ", path,
             offset_of(g, &niffi_t_vtx_group, &g->vtx_list.vtx_group[0],
                       offsetof(niff_vtx_group, vtx_group_name_index)));
    CHECK(r.out.data && strncmp(r.out.data, want, strlen(want)) == 0);
    run_free(&r);

    /* 14 fit: the warning comes first again, in file order */
    r = run_cli(ARGS("check", "--max-issues=14", path));
    snprintf(want, sizeof want, "%s:0x%06x: warning W0446 ObjList.obj[1].obj_parent_link: ", path,
             warn_at);
    CHECK(r.out.data && strncmp(r.out.data, want, strlen(want)) == 0);
    snprintf(want, sizeof want, "%s: 13 errors, 1 warning, 0 not shown\n", path);
    CHECK_STR(r.err.data, want);
    run_free(&r);

    r = run_cli(ARGS("check", "--json", "--max-issues", "1", path));
    CHECK_EQ_INT(r.status, 1);
    CHECK(json_valid(r.out.data));
    snprintf(want, sizeof want,
             "{\"file\":\"%s\",\"errors\":13,\"warnings\":1,\"truncated\":true,\"issues\":["
             "{\"severity\":\"error\",\"code\":\"E0401\",",
             path);
    CHECK(r.out.data && strncmp(r.out.data, want, strlen(want)) == 0);
    CHECK(r.out.data && !strstr(r.out.data, "},{"));
    run_free(&r);

    r = run_cli(ARGS("check", "--max-issues", "0", path));
    lines = 0;
    for (const char *p = r.out.data; p && *p; p++) lines += *p == '\n';
    CHECK_EQ_INT(lines, 14);
    run_free(&r);
    niff_free(g);
}

static void test_usage(void)
{
    NEED_CLI();
    run_result r = run_cli(ARGS("check"));
    CHECK_EQ_INT(r.status, 2);
    run_free(&r);
    static const char *const bad[] = {"-1", "x", "", "3x", "99999999999"};
    for (int k = 0; k < 5; k++) {
        r = run_cli(ARGS("check", "--max-issues", bad[k], "a.niff"));
        CHECK_EQ_INT(r.status, 2);
        CHECK(r.err.data && strstr(r.err.data, "usage: niff check FILE..."));
        run_free(&r);
    }
    r = run_cli(ARGS("check", "a.niff", "--max-issues"));
    CHECK_EQ_INT(r.status, 2);
    run_free(&r);
    r = run_cli(ARGS("check", "--frobnicate", "a.niff"));
    CHECK_EQ_INT(r.status, 2);
    run_free(&r);
    r = run_cli(ARGS("check", "--help"));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.out.data &&
          strstr(r.out.data, "usage: niff check FILE... [--json] [--strict] [--max-issues N]"));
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

/* env_animal.niff (68 KB) with the frame of its first KEY Anim set to
 * 0x7fffffff (issue 20, section 4): check warns (W0607, before: nothing);
 * export keeps to --max-samples (default 2^18 node samples: a 3 MB GLB,
 * before 41-55 MB) and says how it sampled. */
static void test_far_key_frame(void)
{
    NEED_CLI();
    const char *src = NIFF_SHARED_DIR "/real/env_animal.niff";
    if (access(src, R_OK) != 0) SKIP_SHARED("../shared/real/env_animal.niff is absent");
    niff_error err;
    niff_file *g = niff_read_file(src, NULL, &err);
    CHECK(g != NULL);
    if (!g) return;
    uint32_t gi = 0, ai = 0, found = 0;
    for (gi = 0; gi < g->anim_list.anim_group_num && !found; gi++)
        for (ai = 0; ai < g->anim_list.anim_group[gi].anim_num && !found; ai++)
            found = g->anim_list.anim_group[gi].anim[ai].anim_tag == NIFF_TAG_ANIM_KEY;
    CHECK(found);
    gi--, ai--;
    const niff_anim *an = &g->anim_list.anim_group[gi].anim[ai];
    uint32_t off = offset_of(g, &niffi_t_anim_key, an, offsetof(niff_anim, key));
    char path[512], want[1024], glb[512];
    test_buf b = slurp(src);
    tmp_path(path, sizeof path, "far_key.niff");
    FILE *fp = fopen(path, "wb");
    CHECK(fp && b.data && fwrite(b.data, 1, b.size, fp) == b.size);
    if (fp) fclose(fp);
    free(b.data);
    poke(path, off, 0x7fffffff);

    run_result r = run_cli(ARGS("check", path));
    CHECK_EQ_INT(r.status, 0); /* a warning */
    snprintf(want, sizeof want,
             "%s:0x%06x: warning W0607 AnimList.anim_group[%u].anim[%u].key: frame 2147483647 is "
             "2147483588 frames after the group's key before it, frame 59",
             path, (unsigned)off, (unsigned)gi, (unsigned)ai);
    CHECK(r.out.data && strstr(r.out.data, want));
    if (!(r.out.data && strstr(r.out.data, want))) fprintf(stderr, "  got: %s\n", r.out.data);
    run_free(&r);

    tmp_path(glb, sizeof glb, "far_key.glb");
    r = run_cli(ARGS("export", path, "-o", glb));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.err.data && strstr(r.err.data, "sampled every"));
    run_free(&r);
    struct stat st;
    CHECK(stat(glb, &st) == 0 && st.st_size > 5000000 && st.st_size < 12000000);
    if (stat(glb, &st) == 0) fprintf(stderr, "  far key: GLB of %ld bytes\n", (long)st.st_size);
    r = run_cli(ARGS("export", path, "-o", glb, "--max-samples", "65536"));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.err.data &&
          strstr(r.err.data, "13 nodes over 1000001 frames: sampled every 256 frames"));
    run_free(&r);
    CHECK(stat(glb, &st) == 0 && st.st_size < 1000000);
    r = run_cli(ARGS("export", path, "-o", glb, "--max-samples", "1"));
    CHECK_EQ_INT(r.status, 2);
    run_free(&r);
    niff_free(g);
}

int main(void)
{
    if (make_tmpdir("niff_test_check_cli") != 0) return 1;
    RUN(test_clean);
    RUN(test_error_line_and_json);
    RUN(test_strict);
    RUN(test_damaged_and_unreadable);
    RUN(test_several_files);
    RUN(test_max_issues);
    RUN(test_usage);
    RUN(test_env_animal);
    RUN(test_far_key_frame);
    remove_tmpdir();
    return test_summary();
}
