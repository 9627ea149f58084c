/* Every real SDK file of ../shared/real (its README lists them): each one
 * reads, checks with 0 errors and exactly its pinned warnings (offset, code,
 * path; docs/codes.md says which file triggers which code), rewrites
 * byte-identically through the library and through `niff rewrite`,
 * `niff check` exits 0 on it, and `niff dump` prints it (JSON: valid, with
 * the spec's names).
 *
 * A user's clone without ../shared skips; with NIFF_REQUIRE_REAL=1 (as .ci/run sets it) a missing
 * file is a failure (SKIP_SHARED). */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <niff/check.h>
#include <niff/niff.h>

#include "test.h"
#include "test_util.h"

#define REAL_DIR NIFF_SHARED_DIR "/real"

typedef struct pinned {
    uint32_t offset;
    const char *code; /* "W0446" */
    const char *path;
} pinned;

typedef struct real_file {
    const char *name;
    size_t size;
    uint32_t list_num; /* lists present (README) */
    const pinned *warn;
    uint32_t warn_num;
} real_file;

#define N_(a) (uint32_t)(sizeof(a) / sizeof(a)[0])

static const pinned bathroom_warn[] = {
    {0x00031c, "W0446", "ObjList.obj[1].obj_parent_link"},
    {0x000390, "W0446", "ObjList.obj[2].obj_parent_link"},
    {0x0005e4, "W0446", "ObjList.obj[7].obj_parent_link"},
    {0x0008b0, "W0446", "ObjList.obj[13].obj_parent_link"},
    {0x000b7c, "W0446", "ObjList.obj[19].obj_parent_link"},
    {0x000ec0, "W0446", "ObjList.obj[26].obj_parent_link"},
    {0x000f34, "W0446", "ObjList.obj[27].obj_parent_link"},
    {0x000fa8, "W0446", "ObjList.obj[28].obj_parent_link"},
    {0x00106c, "W0603", "ShapeList.shape[0].shape_type"},
    {0x0013e0, "W0603", "ShapeList.shape[17].shape_type"},
    {0x00148c, "W0603", "ShapeList.shape[20].shape_type"},
};

static const pinned env_animal_warn[] = {
    {0x000318, "W0446", "ObjList.obj[1].obj_parent_link"},
    {0x000560, "W0446", "ObjList.obj[6].obj_parent_link"},
    {0x0005d4, "W0446", "ObjList.obj[7].obj_parent_link"},
    {0x000648, "W0446", "ObjList.obj[8].obj_parent_link"},
    {0x005578, "W0449", "PartList.part[0].tri_group_index"},
    {0x0056f4, "W0449", "PartList.part[1].tri_group_index"},
    {0x005870, "W0449", "PartList.part[2].tri_group_index"},
    {0x00589c, "W0449", "PartList.part[3].tri_group_index"},
    {0x00b6c4, "W0507",
     "EnvelopeList.envelope[0].weighted_part[0].weight_vtx_color_group_index[0]"},
};

static const pinned kirikobu_warn[] = {
    {0x000338, "W0446", "ObjList.obj[1].obj_parent_link"},
    {0x0003ac, "W0446", "ObjList.obj[2].obj_parent_link"},
    {0x00049c, "W0446", "ObjList.obj[4].obj_parent_link"},
    {0x000510, "W0446", "ObjList.obj[5].obj_parent_link"},
    {0x000584, "W0446", "ObjList.obj[6].obj_parent_link"},
    {0x004de8, "W0449", "PartList.part[0].tri_group_index"},
    {0x00517c, "W0449", "PartList.part[1].tri_group_index"},
    {0x0051c0, "W0449", "PartList.part[2].tri_group_index"},
    {0x0051f4, "W0449", "PartList.part[3].tri_group_index"},
    {0x00cda8, "W0517", "EnvelopeList.envelope[0].full_weighted_part[1]"},
    {0x00ce98, "W0507",
     "EnvelopeList.envelope[0].weighted_part[0].weight_vtx_color_group_index[1]"},
    {0x012324, "W0515", "EnvelopeList.envelope[0].envelope_tri[186].envelope_vtx[0].vtx_nv_index"},
    {0x013a3c, "W0514", "WeightList.weight_group[0].weight[18]"},
};

static const pinned yellow_cube_warn[] = {
    {0x000294, "W0446", "ObjList.obj[1].obj_parent_link"},
    {0x000c04, "W0306", "ClusterList"},
    {0x000c64, "W0306", "ExternalNameList"},
};

static const real_file real_files[] = {
    {"env_animal.niff", 68056, 28, env_animal_warn, N_(env_animal_warn)},
    {"kirikobu.niff", 81268, 28, kirikobu_warn, N_(kirikobu_warn)},
    {"bathroom.niff", 179928, 28, bathroom_warn, N_(bathroom_warn)},
    {"yellow-cube.niff", 3172, 26, yellow_cube_warn, N_(yellow_cube_warn)},
    {"LMS-lod.niff", 18736, 19, NULL, 0},
    {"cube.niff", 9008, 19, NULL, 0},
    {"xy_bgm.niff", 3224, 19, NULL, 0},
    {"pump.nif", 17296, 19, NULL, 0},
};
#define REAL_NUM N_(real_files)

static void real_path(char *out, size_t size, const real_file *rf)
{
    snprintf(out, size, "%s/%s", REAL_DIR, rf->name);
}

/* The diagnostics of r are exactly the pinned warnings, in order. */
static void expect_pinned(const char *name, const niff_check_result *r, const real_file *rf)
{
    CHECK_EQ_U32(r->error_num, 0);
    CHECK_EQ_U32(r->warning_num, rf->warn_num);
    CHECK_EQ_U32(r->diag_num, rf->warn_num);
    int bad = r->diag_num != rf->warn_num;
    for (uint32_t i = 0; i < r->diag_num && i < rf->warn_num; i++) {
        char code[8];
        const niff_error *d = &r->diag[i];
        niff_code_name(d->code, code);
        if (d->has_offset && d->offset == rf->warn[i].offset &&
            strcmp(code, rf->warn[i].code) == 0 && strcmp(d->path, rf->warn[i].path) == 0)
            continue;
        TEST_FAIL_("%s: diagnostic %u is 0x%06x %s %s, pinned 0x%06x %s %s", name, i, d->offset,
                   code, d->path, rf->warn[i].offset, rf->warn[i].code, rf->warn[i].path);
        bad = 1;
    }
    if (!bad) return;
    for (uint32_t i = 0; i < r->diag_num; i++) {
        char line[700];
        niff_check_format(&r->diag[i], line, sizeof line);
        fprintf(stderr, "    %s\n", line);
    }
}

/* Read, check (bytes and model), write back byte for byte. */
static void test_library(void)
{
    for (uint32_t k = 0; k < REAL_NUM; k++) {
        const real_file *rf = &real_files[k];
        char path[1024];
        real_path(path, sizeof path, rf);
        test_buf b = slurp(path);
        if (!b.data) SKIP_SHARED("a file of ../shared/real is absent");
        CHECK_EQ_U64(b.size, rf->size);

        niff_error err;
        memset(&err, 0, sizeof err);
        niff_file *f = niff_read_memory(b.data, b.size, NULL, &err);
        if (!f) {
            TEST_FAIL_("%s: read fails: 0x%06x %s", rf->name, err.offset, err.message);
            free(b.data);
            continue;
        }
        CHECK_EQ_U32(f->list_order_num, rf->list_num);

        niff_check_result r;
        CHECK_EQ_INT(niff_check_memory(b.data, b.size, NULL, &r), 0);
        expect_pinned(rf->name, &r, rf);
        niff_diag_list_free(&r);
        /* the model as read checks the same: niff_check serialises it first */
        CHECK_EQ_INT(niff_check(f, NULL, &r), 0);
        expect_pinned(rf->name, &r, rf);
        niff_diag_list_free(&r);

        /* default options: the read model is written back as it was */
        size_t n = niff_write_memory(f, NULL, NULL, 0, &err);
        CHECK_EQ_U64(n, b.size);
        uint8_t *out = n ? malloc(n) : NULL;
        if (out) {
            CHECK_EQ_U64(niff_write_memory(f, NULL, out, n, &err), n);
            if (n == b.size && memcmp(out, b.data, n) != 0)
                TEST_FAIL_("%s: the rewrite differs from the file", rf->name);
        }
        free(out);
        niff_free(f);
        free(b.data);
    }
}

/* `niff check` exits 0 with the pinned count; `niff rewrite` copies exactly. */
static void test_cli(void)
{
    NEED_CLI();
    for (uint32_t k = 0; k < REAL_NUM; k++) {
        const real_file *rf = &real_files[k];
        char path[1024], out[512], summary[1200];
        real_path(path, sizeof path, rf);
        test_buf in = slurp(path);
        if (!in.data) SKIP_SHARED("a file of ../shared/real is absent");

        run_result r = run_cli(ARGS("check", path));
        CHECK_EQ_INT(r.status, 0);
        snprintf(summary, sizeof summary, "%s: 0 errors, %u warning%s, 0 not shown\n", path,
                 rf->warn_num, rf->warn_num == 1 ? "" : "s");
        CHECK_STR(r.err.data, summary);
        int lines = 0;
        for (const char *p = r.out.data; p && *p; p++) lines += *p == '\n';
        CHECK_EQ_INT(lines, (int)rf->warn_num);
        run_free(&r);

        tmp_path(out, sizeof out, "rewritten.niff");
        r = run_cli(ARGS("rewrite", path, out));
        CHECK_EQ_INT(r.status, 0);
        test_buf got = slurp(out);
        CHECK(got.data != NULL);
        CHECK_EQ_U64(got.size, in.size);
        if (got.data && got.size == in.size && memcmp(got.data, in.data, in.size) != 0)
            TEST_FAIL_("niff rewrite %s: output differs", rf->name);
        free(got.data);
        remove(out);
        run_free(&r);
        free(in.data);
    }
}

/* `niff dump --json` gives one valid JSON document with the spec's names;
 * `niff dump` (text) runs too. */
static void test_dump(void)
{
    NEED_CLI();
    for (uint32_t k = 0; k < REAL_NUM; k++) {
        const real_file *rf = &real_files[k];
        char path[1024];
        real_path(path, sizeof path, rf);
        if (access(path, R_OK) != 0) SKIP_SHARED("a file of ../shared/real is absent");
        run_result r = run_cli(ARGS("dump", "--json", path));
        CHECK_EQ_INT(r.status, 0);
        const char *j = r.out.data ? r.out.data : "";
        if (!json_valid(j)) TEST_FAIL_("niff dump --json %s: not one JSON document", rf->name);
        char want[1200];
        snprintf(want, sizeof want,
                 "{\"_file\":\"%s\",\"FileHeader\":{\"_type\":\"FileHeader\",\"_offset\":0,", path);
        CHECK(strncmp(j, want, strlen(want)) == 0);
        /* every real file has names */
        CHECK(strstr(j, "\"_type\":\"Name\",") && strstr(j, "\"node_name\":\"") &&
              strstr(j, "\"_name_pad\":"));
        CHECK(!strstr(j, "\"name_pad\"") && !strstr(j, "\"name\":\"") && !strstr(j, "\"switch_\""));
        CHECK_STR(r.err.data, "");
        run_free(&r);
        r = run_cli(ARGS("dump", path));
        CHECK_EQ_INT(r.status, 0);
        CHECK(r.out.size > rf->size); /* at least a line per word */
        run_free(&r);
    }
}

/* All eight files on one command line: `niff check` reports each, `niff
 * dump --json` gives one document per line. */
static void test_all_at_once(void)
{
    NEED_CLI();
    /* room for any of path[k] (gcc sizes %s by the whole array) and the text */
    char path[REAL_NUM][1024], want[REAL_NUM * 1024 + 2048];
    const char *argv[REAL_NUM + 3];
    for (uint32_t k = 0; k < REAL_NUM; k++) {
        real_path(path[k], sizeof path[k], &real_files[k]);
        if (access(path[k], R_OK) != 0) SKIP_SHARED("a file of ../shared/real is absent");
        argv[k + 2] = path[k];
    }
    argv[0] = "check";
    argv[1] = "--json";
    argv[REAL_NUM + 2] = NULL;
    run_result r = run_cli(argv);
    CHECK_EQ_INT(r.status, 0);
    const char *p = r.out.data ? r.out.data : "";
    for (uint32_t k = 0; k < REAL_NUM; k++) {
        snprintf(want, sizeof want,
                 "{\"file\":\"%s\",\"errors\":0,\"warnings\":%u,\"truncated\":false,"
                 "\"issues\":[",
                 path[k], real_files[k].warn_num);
        CHECK(strncmp(p, want, strlen(want)) == 0);
        const char *nl = strchr(p, '\n');
        if (!nl) break;
        p = nl + 1;
    }
    CHECK_STR(p, "");
    run_free(&r);
    argv[0] = "dump";
    r = run_cli(argv);
    CHECK_EQ_INT(r.status, 0);
    p = r.out.data ? r.out.data : "";
    for (uint32_t k = 0; k < REAL_NUM; k++) {
        snprintf(want, sizeof want, "{\"_file\":\"%s\",\"FileHeader\":", path[k]);
        CHECK(strncmp(p, want, strlen(want)) == 0);
        const char *nl = strchr(p, '\n');
        if (!nl) break;
        p = nl + 1;
    }
    CHECK_STR(p, "");
    run_free(&r);
    /* a file that cannot be read gets its line too, and exit 1 */
    char missing[512];
    tmp_path(missing, sizeof missing, "missing.niff");
    r = run_cli(ARGS("dump", "--json", missing, path[0]));
    CHECK_EQ_INT(r.status, 1);
    snprintf(want, sizeof want,
             "{\"_file\":\"%s\",\"_error\":{\"code\":\"E0205\",\"offset\":null,\"path\":\"\","
             "\"message\":\"cannot open %s: No such file or directory\"}}\n{\"_file\":\"%s\",",
             missing, missing, path[0]);
    CHECK(r.out.data && strncmp(r.out.data, want, strlen(want)) == 0);
    snprintf(want, sizeof want, "%s: error E0205: cannot open %s: No such file or directory\n",
             missing, missing);
    CHECK_STR(r.err.data, want);
    run_free(&r);
    /* text: each file under its own header line */
    r = run_cli(ARGS("dump", path[0], path[1]));
    CHECK_EQ_INT(r.status, 0);
    snprintf(want, sizeof want, "==> %s <==\nFileHeader (FileHeader) @0x000000\n", path[0]);
    CHECK(r.out.data && strncmp(r.out.data, want, strlen(want)) == 0);
    snprintf(want, sizeof want, "\n\n==> %s <==\nFileHeader (FileHeader) @0x000000\n", path[1]);
    CHECK(r.out.data && strstr(r.out.data, want));
    run_free(&r);
}

/* docs/codes.md's last column names exactly the real files whose pinned
 * list has the code. */
static void test_codes_md(void)
{
    char *text = read_file(NIFF_SOURCE_DIR "/docs/codes.md", NULL);
    if (!text) {
        TEST_FAIL_("docs/codes.md is missing");
        return;
    }
    static const char prefix[] = "EW";
    for (int sev = 0; sev < 2; sev++)
        for (int num = 300; num < 700; num++) {
            char row[16];
            snprintf(row, sizeof row, "| %c%04d |", prefix[sev], num);
            const char *line = strstr(text, row);
            if (!line) continue;
            const char *end = strchr(line, '\n');
            size_t len = end ? (size_t)(end - line) : strlen(line);
            char cell[512];
            /* the last cell: between the last two '|' of the row */
            const char *last = line + len - 1;
            while (last > line && *last != '|') last--;
            const char *open = last - 1;
            while (open > line && *open != '|') open--;
            snprintf(cell, sizeof cell, "%.*s", (int)(last - open - 1), open + 1);
            for (uint32_t k = 0; k < REAL_NUM; k++) {
                const real_file *rf = &real_files[k];
                int has = 0;
                for (uint32_t i = 0; i < rf->warn_num; i++)
                    has |= strncmp(rf->warn[i].code, row + 2, 5) == 0;
                /* the cell lists names separated by ", " */
                int listed = 0;
                size_t n = strlen(rf->name);
                for (const char *p = cell; (p = strstr(p, rf->name)) != NULL; p += n)
                    listed |= (p == cell || p[-1] == ' ') && (p[n] == ',' || p[n] == ' ');
                if (has != listed)
                    TEST_FAIL_("docs/codes.md row %.5s: %s is %s but %s", row + 2, rf->name,
                               has ? "pinned" : "not pinned", listed ? "listed" : "not listed");
            }
        }
    free(text);
}

int main(void)
{
    if (make_tmpdir("niff_test_real") != 0) return 1;
    RUN(test_library);
    RUN(test_cli);
    RUN(test_dump);
    RUN(test_all_at_once);
    RUN(test_codes_md);
    remove_tmpdir();
    return test_summary();
}
