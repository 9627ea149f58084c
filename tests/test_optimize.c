/* niff_optimize and `niff optimize` (issue 19 §3) on every real file of
 * ../shared/real, every example and files `niff import` writes: the result
 * checks with 0 errors, rewrites byte-identically, is what a second run
 * leaves as it is, poses the same at frames 0 and mid (every node's world
 * matrix and every posed triangle corner, bit for bit; triangles compared as
 * sorted sets, since only their order and indices change), and has exactly
 * the pinned bytes and vertex loads. A model with duplicates, an unused group
 * and an unused name shows the exact merge; an index out of range is E1011
 * with the model unchanged.
 *
 * A missing ../shared file fails with NIFF_REQUIRE_REAL=1 and skips elsewhere
 * (SKIP_SHARED). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <niff/check.h>
#include <niff/eval.h>
#include <niff/gltf.h>
#include <niff/niff.h>
#include <niff/optimize.h>

#include "posed_tris.h"
#include "test.h"
#include "test_util.h"

#define REAL_DIR NIFF_SHARED_DIR "/real"
#define EX_DIR   NIFF_SOURCE_DIR "/examples"
#define MODELS   "/usr/share/assimp/models/"

/* What niff_optimize makes of a file at the default 32-entry buffer. */
typedef struct pinned {
    const char *path;
    int shared;
    size_t bytes, new_bytes;
    uint64_t loads, new_loads;
} pinned;

static const pinned files[] = {
    {REAL_DIR "/LMS-lod.niff", 1, 18736, 18684, 9, 9},
    {REAL_DIR "/bathroom.niff", 1, 179928, 168876, 31, 29},
    {REAL_DIR "/cube.niff", 1, 9008, 8752, 2, 1},
    {REAL_DIR "/env_animal.niff", 1, 68056, 67656, 2, 2},
    {REAL_DIR "/kirikobu.niff", 1, 81268, 81268, 0, 0},
    {REAL_DIR "/pump.nif", 1, 17296, 16924, 4, 4},
    {REAL_DIR "/xy_bgm.niff", 1, 3224, 3224, 1, 1},
    {REAL_DIR "/yellow-cube.niff", 1, 3172, 3044, 1, 1},
    {EX_DIR "/arm.niff", 0, 16064, 16064, 0, 0},
    {EX_DIR "/arm_bend.niff", 0, 16160, 16160, 0, 0},
    {EX_DIR "/cube_niff1.niff", 0, 3028, 2780, 1, 1},
};

#define N_(a) (sizeof(a) / sizeof(a)[0])

static float mid_frame(const niff_file *f)
{
    niff_gltf_opts go = {.flags = NIFF_GLTF_NO_IMAGES};
    niff_error err;
    niff_gltf *g = niff_gltf_export(f, &go, &err);
    float mid = g ? (float)((g->report.frame_first + g->report.frame_last) / 2) : 0;
    niff_gltf_free(g);
    return mid;
}

/* Optimises the file's bytes and checks everything; *out_bytes and the
 * loads for the caller's pins. */
static void check_one(const char *path, const void *in, size_t in_size, size_t *new_bytes,
                      uint64_t *loads, uint64_t *new_loads)
{
    niff_error err;
    niff_file *orig = niff_read_memory(in, in_size, NULL, &err);
    niff_file *f = niff_read_memory(in, in_size, NULL, &err);
    *new_bytes = 0;
    *loads = *new_loads = 0;
    CHECK(orig && f);
    if (!orig || !f) goto done;
    niff_optimize_report r;
    CHECK_EQ_INT(niff_optimize(f, NULL, &r, &err), 0);
    CHECK_EQ_U32(r.cache, 32);
    CHECK_EQ_U32(r.tri_group_num, orig->tri_list.tri_group_num);
    uint64_t sum = 0, new_sum = 0;
    for (uint32_t t = 0; t < r.tri_group_num; t++) {
        const niff_optimize_tri_group *x = &r.tri_group[t];
        CHECK_EQ_U32(x->index, t);
        CHECK_EQ_U32(x->tri_num, orig->tri_list.tri_group[t].tri_num);
        CHECK(x->new_loads <= x->loads);
        CHECK(x->new_vertices <= x->vertices);
        CHECK(x->tri_num == 0 || x->new_loads > 0);
        sum += x->loads;
        new_sum += x->new_loads;
    }
    CHECK_EQ_U64(sum, r.loads);
    CHECK_EQ_U64(new_sum, r.new_loads);
    *loads = r.loads;
    *new_loads = r.new_loads;
    niff_optimize_report_free(&r);

    size_t n;
    uint8_t *out = write_all(f, NIFF_WRITE_CHECK, &n);
    CHECK(out != NULL);
    if (!out) goto done;
    *new_bytes = n;
    CHECK(n <= in_size);
    niff_check_result cr;
    CHECK_EQ_INT(niff_check_memory(out, n, NULL, &cr), 0);
    CHECK_EQ_U32(cr.error_num, 0);
    niff_diag_list_free(&cr);
    niff_file *g = niff_read_memory(out, n, NULL, &err);
    CHECK(g != NULL);
    if (g) {
        size_t m;
        uint8_t *again = write_all(g, 0, &m);
        CHECK(again && m == n && memcmp(again, out, n) == 0);
        free(again);
        float mid = mid_frame(orig);
        check_same_pose(orig, g, 0);
        check_same_pose(orig, g, mid);
        /* a second run finds nothing more to do */
        CHECK_EQ_INT(niff_optimize(g, NULL, NULL, &err), 0);
        uint8_t *twice = write_all(g, NIFF_WRITE_CHECK, &m);
        CHECK(twice && m == n && memcmp(twice, out, n) == 0);
        free(twice);
        niff_free(g);
    }
    free(out);
done:
    if (test_cur_failed_) fprintf(stderr, "  in %s\n", path);
    niff_free(orig);
    niff_free(f);
}

static void test_every_file(void)
{
    int missing = 0;
    for (size_t i = 0; i < N_(files); i++) {
        size_t size;
        void *data = read_file(files[i].path, &size);
        if (!data) {
            if (files[i].shared)
                missing = 1;
            else
                CHECK(!"an example is missing");
            continue;
        }
        size_t nb;
        uint64_t l, nl;
        check_one(files[i].path, data, size, &nb, &l, &nl);
        if (getenv("NIFF_TEST_PRINT_PINS"))
            printf("    {\"%s\", %d, %zu, %zu, %llu, %llu},\n", files[i].path, files[i].shared,
                   size, nb, (unsigned long long)l, (unsigned long long)nl);
        CHECK_EQ_U64(size, files[i].bytes);
        CHECK_EQ_U64(nb, files[i].new_bytes);
        CHECK_EQ_U64(l, files[i].loads);
        CHECK_EQ_U64(nl, files[i].new_loads);
        free(data);
    }
    if (missing) SKIP_SHARED("a file of ../shared/real is missing");
}

/* Models niff import writes (Assimp's test models): the same checks, and
 * never larger, never more loads. */
static void test_imported(void)
{
    NEED_CLI();
#ifndef NIFF_TEST_HAVE_ASSIMP
    SKIP("no Assimp front end");
#else
    static const char *const models[] = {MODELS "glTF2/simple_skin/simple_skin.gltf",
                                         MODELS "X/anim_test.x", MODELS "OBJ/WusonOBJ.obj",
                                         MODELS "glTF2/BoxTextured-glTF/BoxTextured.gltf"};
    if (make_tmpdir("niff_optimize") != 0) {
        CHECK(!"no scratch directory");
        return;
    }
    int done = 0;
    for (size_t i = 0; i < N_(models); i++) {
        FILE *fp = fopen(models[i], "rb");
        if (!fp) continue;
        fclose(fp);
        char out[512];
        snprintf(out, sizeof out, "%s/import%zu.niff", tmpdir, i);
        run_result r = run_cli(ARGS("import", models[i], "-o", out));
        CHECK_EQ_INT(r.status, 0);
        run_free(&r);
        size_t size;
        void *data = read_file(out, &size);
        CHECK(data != NULL);
        if (!data) continue;
        size_t nb;
        uint64_t l, nl;
        check_one(models[i], data, size, &nb, &l, &nl);
        CHECK(nb > 0 && nb <= size);
        CHECK(nl <= l);
        free(data);
        done++;
    }
    remove_tmpdir();
    if (!done) SKIP("no assimp-testmodels");
#endif
}

/* Copies `n` items of `size` bytes into a new array with room for `extra` more. */
static void *grown(const void *a, size_t n, size_t extra, size_t size)
{
    uint8_t *b = calloc(n + extra, size);
    if (b && n) memcpy(b, a, n * size);
    return b;
}

/* examples/cube_niff1.niff with two duplicate vertices (one used by a
 * triangle), an unused VtxGroup and an unused name: optimised, it is exactly
 * what the cube itself optimises to. */
static void test_exact_merge(void)
{
    size_t size;
    void *data = read_file(EX_DIR "/cube_niff1.niff", &size);
    CHECK(data != NULL);
    if (!data) return;
    niff_error err;
    niff_file *f = niff_read_memory(data, size, NULL, &err);
    niff_file *plain = niff_read_memory(data, size, NULL, &err);
    free(data);
    CHECK(f && plain && f->vtx_list.vtx_group_num == 1 && f->tri_list.tri_group_num == 1);
    if (!f || !plain || f->vtx_list.vtx_group_num != 1 || f->tri_list.tri_group_num != 1) goto done;
    niff_vtx_group *vg = &f->vtx_list.vtx_group[0];
    uint32_t vn = vg->vtx_num;
    niff_vtx *vtx = grown(vg->vtx, vn, 2, sizeof *vtx);
    niff_vtx_group *groups = grown(f->vtx_list.vtx_group, 1, 1, sizeof *groups);
    niff_name *names = grown(f->name_list.name, f->name_list.name_num, 1, sizeof *names);
    CHECK(vtx && groups && names);
    if (vtx && groups && names) {
        niff_tri *t0 = &f->tri_list.tri_group[0].tri[0];
        uint32_t old_index = t0->vtx_index0;
        vtx[vn] = vtx[old_index]; /* used by triangle 0 below */
        vtx[vn + 1] = vtx[0];     /* used by nothing */
        t0->vtx_index0 = vn;
        groups[0].vtx = vtx;
        groups[0].vtx_num = vn + 2;
        groups[1] = *vg; /* a copy of the group, named by nothing */
        groups[1].this_vtx_group_index = 1;
        niff_vtx_group *old_groups = f->vtx_list.vtx_group;
        f->vtx_list.vtx_group = groups;
        f->vtx_list.vtx_group_num = 2;
        niff_name *old_names = f->name_list.name;
        uint32_t nn = f->name_list.name_num;
        names[nn] = names[0];
        names[nn].this_name_index = nn;
        f->name_list.name = names;
        f->name_list.name_num = nn + 1;
        size_t n1;
        uint8_t *v1 = write_all(f, NIFF_WRITE_NO_CHECK, &n1);
        /* the model's own arrays back, for niff_free */
        f->vtx_list.vtx_group = old_groups;
        f->vtx_list.vtx_group_num = 1;
        f->name_list.name = old_names;
        f->name_list.name_num = nn;
        CHECK(v1 != NULL);
        niff_file *g = v1 ? niff_read_memory(v1, n1, NULL, &err) : NULL;
        CHECK(g != NULL);
        if (g) {
            CHECK_EQ_U32(g->vtx_list.vtx_group[0].vtx_num, vn + 2);
            niff_optimize_report r;
            CHECK_EQ_INT(niff_optimize(g, NULL, &r, &err), 0);
            niff_optimize_report plain_r;
            CHECK_EQ_INT(niff_optimize(plain, NULL, &plain_r, &err), 0);
            CHECK_EQ_U64(r.entries_merged[NIFF_OPTIMIZE_VTX],
                         plain_r.entries_merged[NIFF_OPTIMIZE_VTX] + 2);
            CHECK_EQ_U32(r.groups_dropped[NIFF_OPTIMIZE_VTX], 1);
            CHECK_EQ_U32(r.names_dropped, plain_r.names_dropped + 1);
            CHECK_EQ_U32(g->vtx_list.vtx_group_num, 1);
            CHECK_EQ_U32(g->tri_list.tri_group[0].tri[0].vtx_index0,
                         plain->tri_list.tri_group[0].tri[0].vtx_index0);
            niff_optimize_report_free(&r);
            niff_optimize_report_free(&plain_r);
            size_t a, b;
            uint8_t *x = write_all(g, NIFF_WRITE_CHECK, &a), *y = write_all(plain, 0, &b);
            CHECK(x && y && a == b && memcmp(x, y, a) == 0);
            free(x);
            free(y);
        }
        niff_free(g);
        free(v1);
    }
    free(vtx);
    free(groups);
    free(names);
done:
    niff_free(f);
    niff_free(plain);
}

/* An index the merge would follow out of range: E1011, the model unchanged. */
static void test_bad_index(void)
{
    size_t size;
    void *data = read_file(EX_DIR "/cube_niff1.niff", &size);
    CHECK(data != NULL);
    if (!data) return;
    niff_error err;
    niff_file *f = niff_read_memory(data, size, NULL, &err);
    free(data);
    CHECK(f != NULL);
    if (!f) return;
    f->tri_list.tri_group[0].tri[3].vtx_index1 = 1000;
    size_t a, b;
    uint8_t *x = write_all(f, NIFF_WRITE_NO_CHECK, &a);
    CHECK_EQ_INT(niff_optimize(f, NULL, NULL, &err), -1);
    CHECK_EQ_U32(err.code, NIFF_E_OPTIMIZE_INPUT);
    CHECK(strstr(err.message, "1000 is out of range") != NULL);
    uint8_t *y = write_all(f, NIFF_WRITE_NO_CHECK, &b);
    CHECK(x && y && a == b && memcmp(x, y, a) == 0);
    free(x);
    free(y);
    f->tri_list.tri_group[0].tri[3].vtx_index1 = 1;
    f->obj_list.obj[0].obj_name_index = 77;
    CHECK_EQ_INT(niff_optimize(f, NULL, NULL, &err), -1);
    CHECK_EQ_U32(err.code, NIFF_E_OPTIMIZE_INPUT);
    CHECK(strstr(err.message, "name index 77") != NULL);
    niff_optimize_opts o = {.cache = 2};
    CHECK_EQ_INT(niff_optimize(f, &o, NULL, &err), -1);
    CHECK_EQ_U32(err.code, NIFF_E_INVALID_ARGUMENT);
    niff_free(f);
}

/* The CLI: the report, --vertex-cache, usage errors, help. */
static void test_cli(void)
{
    NEED_CLI();
    if (make_tmpdir("niff_optimize_cli") != 0) {
        CHECK(!"no scratch directory");
        return;
    }
    char out[512];
    tmp_path(out, sizeof out, "cube.niff");
    const char *cube = EX_DIR "/cube_niff1.niff";
    run_result r = run_cli(ARGS("optimize", cube, "-o", out, "--json"));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.out.data && json_valid(r.out.data));
    CHECK(r.out.data && strstr(r.out.data, "\"bytes_before\":3028,") &&
          strstr(r.out.data, "\"vertex_cache\":32,") &&
          strstr(r.out.data, "\"tri_groups\":[{\"index\":0,\"triangles\":12,"));
    run_free(&r);
    size_t n;
    void *got = read_file(out, &n);
    niff_check_result cr;
    CHECK(got && niff_check_memory(got, n, NULL, &cr) == 0);
    if (got) niff_diag_list_free(&cr);
    free(got);
    r = run_cli(ARGS("optimize", cube, "-o", out, "--vertex-cache", "16", "--json"));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.out.data && strstr(r.out.data, "\"vertex_cache\":16,"));
    run_free(&r);
    r = run_cli(ARGS("optimize", cube, "-o", out, "--vertex-cache=2"));
    CHECK_EQ_INT(r.status, 2);
    CHECK(r.err.data && strstr(r.err.data, "not a number from 3 to 1024"));
    run_free(&r);
    r = run_cli(ARGS("optimize", cube));
    CHECK_EQ_INT(r.status, 2);
    run_free(&r);
    r = run_cli(ARGS("help", "optimize"));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.out.data && strstr(r.out.data, "--vertex-cache N"));
    run_free(&r);
    remove_tmpdir();
}

int main(void)
{
    RUN(test_every_file);
    RUN(test_imported);
    RUN(test_exact_merge);
    RUN(test_bad_index);
    RUN(test_cli);
    return test_summary();
}
