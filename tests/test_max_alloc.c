/* max_alloc travels with the allocator in every options struct: a call whose
 * memory would pass it fails with NIFF_E_LIMIT_ALLOC (E0203), cleanly, and
 * the same call with the default limit succeeds. One test per entry point,
 * on examples/arm.niff (two Objs, an envelope, a texture-less Mat). */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>

#include "niff/check.h"
#include "niff/eval.h"
#include "niff/import.h"
#include "niff/n64.h"
#include "niff/niff.h"
#include "niff/nvf.h"
#include "niff/view.h"
#include "niff/wavefront.h"
#include "test_util.h"

/* small enough for every call's first real allocation */
#define TINY 64

static niff_file *arm(void)
{
    niff_error err;
    niff_file *f = niff_read_file(NIFF_SOURCE_DIR "/examples/arm.niff", NULL, &err);
    if (!f) fprintf(stderr, "arm.niff: %s\n", err.message);
    return f;
}

static int has_code(const niff_check_result *r, niff_code code)
{
    for (uint32_t i = 0; i < r->diag_num; i++)
        if (r->diag[i].code == code) return 1;
    return 0;
}

static void test_check(void)
{
    niff_file *f = arm();
    if (!f) {
        CHECK(0);
        return;
    }
    niff_check_opts o = {0};
    niff_check_result r;
    CHECK_EQ_INT(niff_check(f, &o, &r), 0);
    CHECK(!has_code(&r, NIFF_E_LIMIT_ALLOC));
    niff_diag_list_free(&r);
    o.max_alloc = TINY;
    CHECK_EQ_INT(niff_check(f, &o, &r), -1);
    CHECK(has_code(&r, NIFF_E_LIMIT_ALLOC));
    CHECK(!has_code(&r, NIFF_E_OUT_OF_MEMORY));
    niff_diag_list_free(&r);
    niff_free(f);
}

static void test_pose(void)
{
    niff_file *f = arm();
    if (!f) {
        CHECK(0);
        return;
    }
    niff_pose_opts o = {0};
    niff_error err;
    niff_pose *p = niff_pose_create(f, &o, &err);
    CHECK(p != NULL);
    niff_pose_free(p);
    o.max_alloc = TINY;
    CHECK(niff_pose_create(f, &o, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_LIMIT_ALLOC);
    niff_free(f);
}

static void test_spread_measure(void)
{
    niff_file *f = arm();
    if (!f) {
        CHECK(0);
        return;
    }
    niff_error err;
    niff_pose *p = niff_pose_create(f, NULL, &err);
    if (!p) {
        CHECK(0);
        return;
    }
    niff_copy_spread_opts o = {0};
    niff_copy_spread s;
    CHECK_EQ_INT(niff_copy_spread_measure(f, p->world, &o, &s, &err), 0);
    o.max_alloc = TINY;
    CHECK_EQ_INT(niff_copy_spread_measure(f, p->world, &o, &s, &err), -1);
    CHECK_EQ_INT(err.code, NIFF_E_LIMIT_ALLOC);
    niff_pose_free(p);
    niff_free(f);
}

static void test_eval(void)
{
    niff_file *f = arm();
    if (!f) {
        CHECK(0);
        return;
    }
    CHECK(f->envelope_list.envelope_num > 0);
    niff_eval_opts o = {0};
    niff_error err;
    niff_compiled_envelope *env = niff_envelope_compile(f, 0, &o, &err);
    CHECK(env != NULL);
    niff_envelope_free(env);
    o.max_alloc = TINY;
    CHECK(niff_envelope_compile(f, 0, &o, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_LIMIT_ALLOC);
    niff_free(f);
}

static void test_import(void)
{
    static const float pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    static const uint32_t tri[] = {0, 1, 2};
    niff_import_node node = {0};
    node.name = "root";
    node.parent = NIFF_NONE;
    for (int i = 0; i < 3; i++) node.transform[i * 5] = 1;
    node.transform[15] = 1;
    niff_import_mesh mesh = {0};
    mesh.name = "tri";
    mesh.material = NIFF_NONE;
    mesh.vertex_num = 3;
    mesh.position = pos;
    mesh.triangle_num = 1;
    mesh.triangle = tri;
    niff_import_scene s = {0};
    s.node_num = 1;
    s.node = &node;
    s.mesh_num = 1;
    s.mesh = &mesh;
    niff_import_opts o = {0};
    niff_error err;
    niff_file *f = niff_import(&s, &o, NULL, &err);
    CHECK(f != NULL);
    niff_free(f);
    o.max_alloc = TINY;
    CHECK(niff_import(&s, &o, NULL, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_LIMIT_ALLOC);
}

static void test_n64(void)
{
    niff_n64_fit_opts o = {0};
    niff_error err;
    niff_file *f = arm();
    if (!f) {
        CHECK(0);
        return;
    }
    CHECK_EQ_INT(niff_n64_fit(f, &o, NULL, &err), 0);
    niff_free(f);
    f = arm();
    if (!f) {
        CHECK(0);
        return;
    }
    o.max_alloc = TINY;
    CHECK_EQ_INT(niff_n64_fit(f, &o, NULL, &err), -1);
    CHECK_EQ_INT(err.code, NIFF_E_LIMIT_ALLOC);
    niff_free(f);
}

static void test_write(void)
{
    niff_file *f = arm();
    if (!f) {
        CHECK(0);
        return;
    }
    niff_write_opts o = {0};
    niff_error err;
    size_t size = niff_write_memory(f, &o, NULL, 0, &err);
    CHECK(size > 0);
    o.max_alloc = TINY;
    CHECK_EQ_U64(niff_write_memory(f, &o, NULL, 0, &err), 0);
    CHECK_EQ_INT(err.code, NIFF_E_LIMIT_ALLOC);
    char path[300];
    snprintf(path, sizeof path, "%s/arm.niff", tmpdir);
    CHECK_EQ_INT(niff_write_file(f, path, &o, &err), -1);
    CHECK_EQ_INT(err.code, NIFF_E_LIMIT_ALLOC);
    o.max_alloc = 0;
    CHECK_EQ_INT(niff_write_file(f, path, &o, &err), 0);
    niff_free(f);
}

static void test_nvf(void)
{
    niff_file *f = arm();
    if (!f) {
        CHECK(0);
        return;
    }
    niff_nvf_opts o = {0};
    niff_nvf_result r;
    niff_error err;
    CHECK_EQ_INT(niff_nvf_write(f, &o, &r, &err), 0);
    niff_nvf_result_free(&r);
    o.max_alloc = TINY;
    CHECK_EQ_INT(niff_nvf_write(f, &o, &r, &err), -1);
    CHECK_EQ_INT(err.code, NIFF_E_LIMIT_ALLOC);
    niff_free(f);
}

static void test_wavefront(void)
{
    niff_file *f = arm();
    if (!f) {
        CHECK(0);
        return;
    }
    niff_error err;
    niff_view *v = niff_view_create(f, NULL, &err);
    if (!v) {
        CHECK(0);
        return;
    }
    niff_wavefront_opts o = {0};
    niff_wavefront *w = niff_wavefront_export(v, &o, &err);
    CHECK(w != NULL);
    niff_wavefront_free(w);
    o.max_alloc = TINY;
    CHECK(niff_wavefront_export(v, &o, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_LIMIT_ALLOC);
    niff_view_free(v);
    niff_free(f);
}

int main(void)
{
    if (make_tmpdir("niff_max_alloc") != 0) return 1;
    RUN(test_check);
    RUN(test_pose);
    RUN(test_spread_measure);
    RUN(test_eval);
    RUN(test_import);
    RUN(test_n64);
    RUN(test_write);
    RUN(test_nvf);
    RUN(test_wavefront);
    remove_tmpdir();
    return test_summary();
}
