/* niff_upgrade and `niff upgrade` (issue 19 §2) on every NIFF 1.0 file there
 * is: the four of ../shared/real (cube, LMS-lod, xy_bgm, pump) and
 * examples/cube_niff1.niff, plus a 1.0 file with extension bytes of its own.
 * For each: the result is NIFF 2.0 with the creator and tool codes kept,
 * has exactly the bytes the added fields and lists take, checks with 0
 * errors, rewrites byte-identically, gives the input's bytes back when the
 * NIFF 2.0 part is taken away again (so the 1.0 content is unchanged), poses
 * the same at frames 0 and mid (every node's world matrix and every posed
 * triangle corner, bit for bit), and exports the same glTF (the GLB bytes are
 * equal, so every evaluation of it is). A NIFF 2.0 input (the real ones, the
 * examples) stays as it is, and the CLI copies its bytes.
 *
 * A missing ../shared file fails with NIFF_REQUIRE_REAL=1 and skips elsewhere
 * (SKIP_SHARED). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <niff/build.h>
#include <niff/check.h>
#include <niff/eval.h>
#include <niff/gltf.h>
#include <niff/niff.h>
#include <niff/upgrade.h>

#include "posed_tris.h"
#include "test.h"
#include "test_util.h"

#define REAL_DIR NIFF_SHARED_DIR "/real"

typedef struct one_file {
    const char *path;
    int shared;
    size_t size, upgraded_size; /* bytes before and after */
} one_file;

/* The 1.0 files, with the sizes their upgrades have: + 36 (FileHeader NEB)
 * + 20 (SceneHeader NEB) + 9 * 24 (empty lists) + 28 per Obj, 12 per Shape,
 * 24 per Cam, 104 per Mat, 20 per Tex, 4 per TexImg, 148 per AnimGroup
 * (added_bytes() says the same from the model). */
static const one_file niff1_files[] = {
    {REAL_DIR "/cube.niff", 1, 9008, 10428},
    {REAL_DIR "/LMS-lod.niff", 1, 18736, 20168},
    {REAL_DIR "/xy_bgm.niff", 1, 3224, 4516},
    {REAL_DIR "/pump.nif", 1, 17296, 0},
    {NIFF_SOURCE_DIR "/examples/cube_niff1.niff", 0, 0, 0},
};

static const char *const niff2_files[] = {
    REAL_DIR "/env_animal.niff",
    REAL_DIR "/kirikobu.niff",
    REAL_DIR "/bathroom.niff",
    REAL_DIR "/yellow-cube.niff",
    NIFF_SOURCE_DIR "/examples/arm.niff",
    NIFF_SOURCE_DIR "/examples/arm_bend.niff",
};

#define N_(a) (sizeof(a) / sizeof(a)[0])

static size_t added_bytes(const niff_file *f)
{
    return 36 + 20 + 9 * 24 + 28 * (size_t)f->obj_list.obj_num +
           12 * (size_t)f->shape_list.shape_num + 24 * (size_t)f->cam_list.cam_num +
           104 * (size_t)f->mat_list.mat_num + 20 * (size_t)f->tex_list.tex_num +
           4 * (size_t)f->tex_img_list.tex_img_num + 148 * (size_t)f->anim_list.anim_group_num;
}

static niff_gltf *export_of(const niff_file *f)
{
    niff_error err;
    niff_gltf *g = niff_gltf_export(f, NULL, &err);
    if (!g) fprintf(stderr, "export: %s\n", err.message);
    return g;
}

/* Takes the NIFF 2.0 part away again: the 1.0 writer then leaves the NIFF
 * 2.0 fields out, and the lists are not written. */
static void downgrade(niff_file *f, uint32_t version)
{
    f->file_header.version = version;
    uint32_t n = 0;
    for (uint32_t i = 0; i < f->list_order_num; i++)
        if (f->list_order[i] < NIFF_LIST_FIRST_NIFF2) f->list_order[n++] = f->list_order[i];
    f->list_order_num = n;
}

static void check_one(const char *path, const void *in, size_t in_size, size_t want_size)
{
    niff_error err;
    niff_file *f = niff_read_memory(in, in_size, NULL, &err);
    niff_file *orig = niff_read_memory(in, in_size, NULL, &err);
    CHECK(f && orig);
    if (!f || !orig) goto done;
    uint32_t version = f->file_header.version;
    CHECK_EQ_U32(NIFF_VERSION_NIFF(version), NIFF_VERSION_1_0);
    niff_upgrade_report r;
    CHECK_EQ_INT(niff_upgrade(f, NULL, &r, &err), 0);
    CHECK_EQ_INT(r.upgraded, 1);
    CHECK_EQ_U32(r.lists_added, 9);
    CHECK_EQ_U32(r.version_before, version);
    CHECK_EQ_U32(r.version_after, (version & 0xffff0000u) | 0x0200u);
    CHECK_EQ_U32(f->file_header.version, r.version_after);
    CHECK_EQ_U32(r.obj_num, f->obj_list.obj_num);
    CHECK_EQ_U32(r.anim_group_num, f->anim_list.anim_group_num);

    size_t n;
    uint8_t *out = write_all(f, NIFF_WRITE_CHECK, &n);
    CHECK(out != NULL);
    if (!out) goto done;
    CHECK_EQ_U64(n, in_size + added_bytes(orig));
    if (want_size) CHECK_EQ_U64(n, want_size);
    niff_check_result cr;
    CHECK_EQ_INT(niff_check_memory(out, n, NULL, &cr), 0);
    CHECK_EQ_U32(cr.error_num, 0);
    niff_diag_list_free(&cr);

    /* read back: NIFF 2.0, 28 lists, rewrites byte for byte */
    niff_file *g = niff_read_memory(out, n, NULL, &err);
    CHECK(g != NULL);
    if (g) {
        CHECK_EQ_U32(g->list_order_num, 28);
        CHECK_EQ_U32(g->file_header.nintendo_extension_block_size, 36);
        size_t m;
        uint8_t *again = write_all(g, 0, &m);
        CHECK(again && m == n && memcmp(again, out, n) == 0);
        free(again);
        for (uint32_t i = 0; i < g->shape_list.shape_num; i++)
            CHECK_EQ_U32(g->shape_list.shape[i].kind_of_node_for_geometry, NIFF_TAG_TRI_GROUP);
        for (uint32_t i = 0; i < g->mat_list.mat_num; i++) {
            const niff_mat *mt = &g->mat_list.mat[i];
            CHECK(mt->ambient_red == 1.0f && mt->diffuse_alpha == 1.0f && mt->emission_red == 0);
            CHECK_EQ_U32(mt->mat_color_type0_for_fog, orig->mat_list.mat[i].mat_color_type0);
        }
        for (uint32_t i = 0; i < g->tex_list.tex_num; i++) {
            CHECK_EQ_U32(g->tex_list.tex[i].tex_filter, 1);
            CHECK_EQ_U32(g->tex_list.tex[i].use_perspective_correction, 1);
        }
        for (uint32_t i = 0; i < g->obj_list.obj_num; i++)
            CHECK_EQ_U32(g->obj_list.obj[i].obj_render_pri_for_fog,
                         orig->obj_list.obj[i].obj_render_pri);

        /* poses at frame 0 and mid, and the glTF export */
        niff_gltf *ea = export_of(orig), *eb = export_of(g);
        CHECK(ea && eb);
        if (ea && eb) {
            CHECK(ea->size == eb->size && memcmp(ea->data, eb->data, ea->size) == 0);
            float mid = (float)((ea->report.frame_first + ea->report.frame_last) / 2);
            check_same_pose(orig, g, 0);
            check_same_pose(orig, g, mid);
        }
        niff_gltf_free(ea);
        niff_gltf_free(eb);

        /* the 1.0 content is unchanged: without its 2.0 part it is the input */
        downgrade(g, version);
        uint8_t *back = write_all(g, NIFF_WRITE_NO_CHECK, &m);
        CHECK(back && m == in_size && memcmp(back, in, in_size) == 0);
        free(back);
        niff_free(g);
    }
    if (test_cur_failed_) fprintf(stderr, "  in %s\n", path);
    free(out);
done:
    niff_free(f);
    niff_free(orig);
}

static void test_every_niff1_file(void)
{
    int missing = 0;
    for (size_t i = 0; i < N_(niff1_files); i++) {
        const one_file *o = &niff1_files[i];
        size_t size;
        void *data = read_file(o->path, &size);
        if (!data) {
            if (o->shared)
                missing = 1;
            else
                CHECK(!"an example is missing");
            continue;
        }
        if (o->size) CHECK_EQ_U64(size, o->size);
        check_one(o->path, data, size, o->upgraded_size);
        free(data);
    }
    if (missing) SKIP_SHARED("a NIFF 1.0 file of ../shared/real is missing");
}

/* A NIFF 1.0 file whose Obj has NintendoExtensionBlock bytes of its own:
 * they stay, after the NIFF 2.0 fields ("other extension data"). */
static void test_own_extension_bytes_stay(void)
{
    size_t size;
    void *data = read_file(NIFF_SOURCE_DIR "/examples/cube_niff1.niff", &size);
    CHECK(data != NULL);
    if (!data) return;
    niff_error err;
    niff_file *f = niff_read_memory(data, size, NULL, &err);
    free(data);
    CHECK(f && f->obj_list.obj_num > 0);
    if (!f || !f->obj_list.obj_num) {
        niff_free(f);
        return;
    }
    static uint8_t own[8] = {0xde, 0xad, 0xbe, 0xef, 0, 1, 2, 3};
    niff_obj *o = &f->obj_list.obj[0];
    o->nintendo_extension_block.data = own;
    o->nintendo_extension_block.size = sizeof own;
    size_t n1;
    uint8_t *v1 = write_all(f, NIFF_WRITE_NO_CHECK, &n1);
    CHECK(v1 != NULL);
    o->nintendo_extension_block.data = NULL; /* not the model's memory */
    o->nintendo_extension_block.size = 0;
    niff_free(f);
    if (!v1) return;
    check_one("cube_niff1 with 8 NEB bytes", v1, n1, 0);
    f = niff_read_memory(v1, n1, NULL, &err);
    CHECK(f != NULL);
    if (f) {
        CHECK_EQ_INT(niff_upgrade(f, NULL, NULL, &err), 0);
        size_t n2;
        uint8_t *v2 = write_all(f, NIFF_WRITE_CHECK, &n2);
        niff_file *g = v2 ? niff_read_memory(v2, n2, NULL, &err) : NULL;
        CHECK(g != NULL);
        if (g) {
            const niff_obj *go = &g->obj_list.obj[0];
            CHECK_EQ_U32(go->nintendo_extension_block_size, 28 + 8);
            CHECK(go->nintendo_extension_block.size == 8 &&
                  memcmp(go->nintendo_extension_block.data, own, 8) == 0);
        }
        niff_free(g);
        free(v2);
    }
    niff_free(f);
    free(v1);
}

static void test_niff2_stays(void)
{
    int missing = 0;
    for (size_t i = 0; i < N_(niff2_files); i++) {
        size_t size;
        void *data = read_file(niff2_files[i], &size);
        if (!data) {
            missing = 1;
            continue;
        }
        niff_error err;
        niff_file *f = niff_read_memory(data, size, NULL, &err);
        CHECK(f != NULL);
        if (f) {
            niff_upgrade_report r;
            CHECK_EQ_INT(niff_upgrade(f, NULL, &r, &err), 0);
            CHECK_EQ_INT(r.upgraded, 0);
            CHECK_EQ_U32(r.lists_added, 0);
            CHECK_EQ_U32(r.version_after, r.version_before);
            size_t n;
            uint8_t *out = write_all(f, 0, &n);
            CHECK(out && n == size && memcmp(out, data, size) == 0);
            free(out);
        }
        niff_free(f);
        free(data);
    }
    if (missing) SKIP_SHARED("a NIFF 2.0 file of ../shared/real is missing");
}

static void test_bad_input(void)
{
    niff_error err;
    CHECK_EQ_INT(niff_upgrade(NULL, NULL, NULL, &err), -1);
    CHECK_EQ_U32(err.code, NIFF_E_INVALID_ARGUMENT);
    niff_file *f = niff_new(NIFF_VERSION_1_0, &err);
    CHECK(f != NULL);
    if (!f) return;
    niff_upgrade_opts o = {.flags = 1};
    CHECK_EQ_INT(niff_upgrade(f, &o, NULL, &err), -1);
    CHECK_EQ_U32(err.code, NIFF_E_INVALID_ARGUMENT);
    f->file_header.version = 0x0300;
    CHECK_EQ_INT(niff_upgrade(f, NULL, NULL, &err), -1);
    CHECK_EQ_U32(err.code, NIFF_E_UPGRADE_INPUT);
    CHECK_STR(err.path, "FileHeader.version");
    f->file_header.version = NIFF_VERSION_1_0;
    f->list_order[f->list_order_num++] = NIFF_LIST_ENVELOPE;
    CHECK_EQ_INT(niff_upgrade(f, NULL, NULL, &err), -1);
    CHECK_EQ_U32(err.code, NIFF_E_UPGRADE_INPUT);
    niff_free(f);
}

/* The CLI: 1.0 upgraded and checked, 2.0 copied with a note, bad input
 * exit 1 with nothing written, a missing -o exit 2. */
static void test_cli(void)
{
    NEED_CLI();
    if (make_tmpdir("niff_upgrade") != 0) {
        CHECK(!"no scratch directory");
        return;
    }
    char out[512], out2[512], bad[512], never[512];
    tmp_path(out, sizeof out, "cube.niff");
    tmp_path(out2, sizeof out2, "arm.niff");
    tmp_path(bad, sizeof bad, "bad.niff");
    tmp_path(never, sizeof never, "never.niff");
    const char *cube = NIFF_SOURCE_DIR "/examples/cube_niff1.niff";
    const char *arm = NIFF_SOURCE_DIR "/examples/arm.niff";

    run_result r = run_cli(ARGS("upgrade", cube, "-o", out, "--json"));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.out.data && json_valid(r.out.data));
    CHECK(r.out.data && strstr(r.out.data, "\"upgraded\":true,") &&
          strstr(r.out.data, "\"lists_added\":9,") && strstr(r.out.data, "\"notes\":[]"));
    run_free(&r);
    size_t n;
    void *got = read_file(out, &n);
    niff_check_result cr;
    CHECK(got && niff_check_memory(got, n, NULL, &cr) == 0);
    if (got) niff_diag_list_free(&cr);
    free(got);

    r = run_cli(ARGS("upgrade", arm, "-o", out2, "--json"));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.err.data && strstr(r.err.data, "note: already NIFF 2.0 (version 0x"));
    CHECK(r.out.data && strstr(r.out.data, "\"upgraded\":false,") &&
          strstr(r.out.data, "already NIFF 2.0: written unchanged"));
    run_free(&r);
    size_t a, b;
    void *x = read_file(out2, &a), *y = read_file(arm, &b);
    CHECK(x && y && a == b && memcmp(x, y, a) == 0);
    free(x);
    free(y);

    FILE *fp = fopen(bad, "wb");
    CHECK(fp != NULL);
    if (fp) {
        fputs("not a NIFF file at all", fp);
        fclose(fp);
    }
    r = run_cli(ARGS("upgrade", bad, "-o", never));
    CHECK_EQ_INT(r.status, 1);
    CHECK(r.err.data && strstr(r.err.data, "error E"));
    run_free(&r);
    CHECK(read_file(never, NULL) == NULL);
    r = run_cli(ARGS("upgrade", arm));
    CHECK_EQ_INT(r.status, 2);
    CHECK(r.err.data && strstr(r.err.data, "missing -o OUT"));
    run_free(&r);
    r = run_cli(ARGS("help", "upgrade"));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.out.data && strstr(r.out.data, "niff1to2"));
    run_free(&r);
    remove_tmpdir();
}

int main(void)
{
    RUN(test_every_niff1_file);
    RUN(test_own_extension_bytes_stay);
    RUN(test_niff2_stays);
    RUN(test_bad_input);
    RUN(test_cli);
    return test_summary();
}
