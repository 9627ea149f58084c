/* The posed scene as OBJ + MTL + PNG (include/niff/wavefront.h) and
 * `niff pose -o OUT.obj`: exact text of a small export, the whole scene of
 * real files (TriGroups next to the Envelope, NIFF 1.0 geometry), options. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include <niff/gltf.h>
#include <niff/view.h>
#include <niff/wavefront.h>

static niff_view *posed_view(const niff_file *f, float frame)
{
    niff_error err;
    niff_view *v = niff_view_create(f, NULL, &err);
    niff_pose *p = niff_pose_create(f, NULL, &err);
    if (v && p) {
        niff_pose_set_time(p, frame);
        niff_pose_update(p);
        niff_view_pose(v, p->world, frame);
    }
    niff_pose_free(p);
    return v;
}

static char *text_of(const niff_wavefront_file *file)
{
    char *s = malloc(file->size + 1);
    if (!s) return NULL;
    memcpy(s, file->data, file->size);
    s[file->size] = '\0';
    return s;
}

static int count_lines(const char *text, const char *prefix)
{
    int n = 0;
    size_t k = strlen(prefix);
    for (const char *p = text; p && *p;) {
        n += strncmp(p, prefix, k) == 0;
        p = strchr(p, '\n');
        if (p) p++;
    }
    return n;
}

static void test_cube_niff1_text(void)
{
    niff_error err;
    niff_file *f = niff_read_file(NIFF_SOURCE_DIR "/examples/cube_niff1.niff", NULL, &err);
    CHECK(f != NULL);
    if (!f) return;
    niff_view *v = posed_view(f, 0);
    niff_wavefront_opts o;
    memset(&o, 0, sizeof o);
    o.mtl_name = "cube.mtl";
    o.comment = "first line\nsecond line";
    niff_wavefront *w = v ? niff_wavefront_export(v, &o, &err) : NULL;
    CHECK(w != NULL);
    if (w) {
        CHECK_EQ_U32(w->file_num, 2); /* no texture */
        CHECK_STR(w->file[0].name, "");
        CHECK_STR(w->file[1].name, "cube.mtl");
        CHECK_EQ_U32(w->mesh_num, 1);
        CHECK_EQ_U32(w->face_num, 12);
        char *obj = text_of(&w->file[0]), *mtl = text_of(&w->file[1]);
        static const char want_head[] =
            "# first line\n# second line\nmtllib cube.mtl\no cube_tris\n"
            "v -0.500000 0.000000 -0.500000\n"
            "v 0.500000 0.000000 -0.500000\n";
        CHECK(obj && strncmp(obj, want_head, strlen(want_head)) == 0);
        CHECK(obj && strstr(obj, "\nv 0.500000 1.000000 0.500000\nvt 0.000000 0.000000\n"
                                 "vt 1.000000 0.000000\nvt 1.000000 1.000000\n"
                                 "vt 0.000000 1.000000\nvn 1.000000 0.000000 0.000000\n") != NULL);
        CHECK(obj && strstr(obj, "\nvn 0.000000 0.000000 -1.000000\nusemtl cube_mat\n"
                                 "f 2/1/1 4/2/1 8/3/1\nf 2/1/1 8/3/1 6/4/1\n") != NULL);
        CHECK(obj && strstr(obj, "\nf 1/1/6 4/3/6 2/4/6\n") != NULL);
        CHECK_EQ_INT(count_lines(obj, "v "), 8);
        CHECK_EQ_INT(count_lines(obj, "vt "), 4);
        CHECK_EQ_INT(count_lines(obj, "vn "), 6);
        CHECK_EQ_INT(count_lines(obj, "f "), 12);
        CHECK(mtl && strstr(mtl, "\nnewmtl cube_mat\nKd 1.000000 1.000000 1.000000\n"
                                 "Ks 0.000000 0.000000 0.000000\nillum 1\n") != NULL);
        free(obj);
        free(mtl);
    }
    niff_wavefront_free(w);

    /* without materials: no mtllib, no usemtl, one file */
    o.flags = NIFF_WAVEFRONT_NO_MATERIALS;
    w = v ? niff_wavefront_export(v, &o, &err) : NULL;
    CHECK(w && w->file_num == 1);
    if (w) {
        char *obj = text_of(&w->file[0]);
        CHECK(obj && !strstr(obj, "mtllib") && !strstr(obj, "usemtl") &&
              count_lines(obj, "f ") == 12);
        free(obj);
    }
    niff_wavefront_free(w);
    niff_view_free(v);
    niff_free(f);
}

/* env_animal: the Envelope and the two ear TriGroups, textures as PNG. */
static void test_env_animal_scene(void)
{
    niff_error err;
    niff_file *f = niff_read_file(NIFF_SHARED_DIR "/real/env_animal.niff", NULL, &err);
    if (!f) SKIP_SHARED("env_animal.niff");
    niff_view *v = posed_view(f, 10);
    niff_wavefront_opts o;
    memset(&o, 0, sizeof o);
    o.mtl_name = "animal.mtl";
    o.image_prefix = "animal_";
    niff_wavefront *w = v ? niff_wavefront_export(v, &o, &err) : NULL;
    CHECK(w != NULL);
    if (w) {
        char *obj = text_of(&w->file[0]), *mtl = text_of(&w->file[1]);
        CHECK_EQ_U32(w->mesh_num, 3);
        CHECK_EQ_U32(w->face_num, 176 + 8 + 8);
        CHECK_EQ_INT(count_lines(obj, "o "), 3);
        CHECK(obj && strstr(obj, "\no body_envelope\n") != NULL);
        CHECK_EQ_INT(count_lines(obj, "usemtl "), 4 + 2 + 2);
        if (niff_gltf_has_png()) {
            CHECK_EQ_U32(w->file_num, 4);
            CHECK_EQ_U32(w->image_fail, 0);
            CHECK(mtl && strstr(mtl, "map_Kd animal_0.png\n") &&
                  strstr(mtl, "map_Kd animal_1.png\n"));
            for (uint32_t i = 2; i < w->file_num; i++) {
                static const uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
                CHECK(w->file[i].size > 8 && memcmp(w->file[i].data, sig, 8) == 0);
            }
            CHECK_STR(w->file[2].name, "animal_0.png");
        } else {
            CHECK_EQ_U32(w->file_num, 2);
            CHECK_EQ_U32(w->image_fail, 2);
            CHECK(mtl && !strstr(mtl, "map_Kd"));
        }
        free(obj);
        free(mtl);
    }
    niff_wavefront_free(w);

    /* only the envelope */
    o.flags = NIFF_WAVEFRONT_ONE_ENVELOPE;
    o.envelope = 0;
    w = v ? niff_wavefront_export(v, &o, &err) : NULL;
    CHECK(w && w->mesh_num == 1 && w->face_num == 176);
    niff_wavefront_free(w);
    niff_view_free(v);
    niff_free(f);
}

/* niff pose -o on a NIFF 1.0 file: its TriGroup, the MTL and the texture
 * beside it, and the command line in the header. */
static void test_cli_niff1(void)
{
    char obj[512], mtl[512], png[512];
    NEED_CLI();
    tmp_path(obj, sizeof obj, "cube.obj");
    tmp_path(mtl, sizeof mtl, "cube.mtl");
    tmp_path(png, sizeof png, "cube_0.png");
    FILE *in = fopen(NIFF_SHARED_DIR "/real/cube.niff", "rb");
    if (!in) SKIP_SHARED("cube.niff");
    fclose(in);
    run_result r =
        run_cli(ARGS("pose", NIFF_SHARED_DIR "/real/cube.niff", "--time", "0", "-o", obj));
    CHECK_EQ_INT(r.status, 0);
    run_free(&r);
    test_buf o = slurp(obj), m = slurp(mtl), p = slurp(png);
    CHECK(o.data && strstr(o.data, "# niff pose ") == o.data);
    CHECK(o.data && strstr(o.data, "/real/cube.niff --time 0 -o ") != NULL);
    CHECK(o.data && strstr(o.data, "\nmtllib cube.mtl\n") != NULL);
    CHECK_EQ_INT(count_lines(o.data, "f "), 12);
    if (niff_gltf_has_png()) {
        CHECK(m.data && strstr(m.data, "map_Kd cube_0.png") != NULL);
        CHECK(p.size > 8 && memcmp(p.data, "\x89PNG", 4) == 0);
    } else {
        CHECK(m.data && !strstr(m.data, "map_Kd"));
        CHECK(!p.data);
    }
    free(o.data);
    free(m.data);
    free(p.data);
}

int main(void)
{
    if (make_tmpdir("test_wavefront") != 0) return 1;
    RUN(test_cube_niff1_text);
    RUN(test_env_animal_scene);
    RUN(test_cli_niff1);
    remove_tmpdir();
    return test_summary();
}
