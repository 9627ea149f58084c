/* glTF export (include/niff/gltf.h): the GLB container and the exact JSON and
 * binary of small exports, skins and morph targets of the arm, the report,
 * options and errors, the CLI, and byte-identical output on every host (the
 * FNV-1a hashes below hold on x86-64 and on big-endian MIPS). */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include <niff/check.h>
#include <niff/gltf.h>

static niff_file *read_example(const char *name)
{
    char path[512];
    niff_error err;
    snprintf(path, sizeof path, "%s/examples/%s", NIFF_SOURCE_DIR, name);
    niff_file *f = niff_read_file(path, NULL, &err);
    if (!f) fprintf(stderr, "%s: %s\n", path, err.message);
    return f;
}

static uint32_t le32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static float lef32(const uint8_t *p)
{
    uint32_t w = le32(p);
    float v;
    memcpy(&v, &w, sizeof v);
    return v;
}

static uint64_t fnv1a64(const uint8_t *p, size_t n)
{
    uint64_t h = 14695981039346656037ull;
    for (size_t i = 0; i < n; i++) {
        h ^= p[i];
        h *= 1099511628211ull;
    }
    return h;
}

/* The JSON chunk of a GLB as a string (malloc), the BIN chunk in *bin. */
static char *glb_json(const niff_gltf *g, const uint8_t **bin, uint32_t *bin_size)
{
    if (g->size < 20 || le32(g->data) != 0x46546c67u || le32(g->data + 4) != 2 ||
        le32(g->data + 8) != g->size)
        return NULL;
    uint32_t n = le32(g->data + 12);
    if (le32(g->data + 16) != 0x4e4f534au || 20 + (size_t)n > g->size) return NULL;
    char *s = malloc((size_t)n + 1);
    if (!s) return NULL;
    memcpy(s, g->data + 20, n);
    s[n] = '\0';
    *bin = NULL;
    *bin_size = 0;
    if (20 + (size_t)n + 8 <= g->size && le32(g->data + 20 + n + 4) == 0x004e4942u) {
        *bin_size = le32(g->data + 20 + n);
        *bin = g->data + 28 + n;
    }
    return s;
}

/* cube_niff1: the whole JSON chunk, and the first vertex in the buffer. */
static void test_cube_glb(void)
{
    niff_error err;
    niff_file *f = read_example("cube_niff1.niff");
    CHECK(f != NULL);
    if (!f) return;
    niff_gltf *g = niff_gltf_export(f, NULL, &err);
    CHECK(g != NULL);
    if (!g) {
        niff_free(f);
        return;
    }
    const uint8_t *bin;
    uint32_t bin_size;
    char *json = glb_json(g, &bin, &bin_size);
    CHECK(json != NULL);
    if (json) {
        static const char fmt[] =
            "{\"asset\":{\"version\":\"2.0\",\"generator\":\"niff %s\"},"
            "\"nodes\":[{\"name\":\"cube\",\"translation\":[0,0.5,0],\"mesh\":0}],\"scene\":0,"
            "\"scenes\":[{\"name\":\"scene\",\"nodes\":[0]}],"
            "\"meshes\":[{\"name\":\"cube_shape\",\"primitives\":[{\"attributes\":{\"POSITION\":0,"
            "\"NORMAL\":1},\"indices\":2,\"material\":0}],\"extras\":{\"niff_obj\":0,"
            "\"niff_shape\":0,\"niff_geometry\":\"tri_group\",\"niff_geometry_index\":0}}],"
            "\"materials\":[{\"name\":\"cube_mat\",\"pbrMetallicRoughness\":{\"baseColorFactor\":"
            "[1,1,1,1],\"metallicFactor\":0,\"roughnessFactor\":1}}],"
            "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":24,\"type\":"
            "\"VEC3\",\"min\":[-0.5,-0.5,-0.5],\"max\":[0.5,0.5,0.5]},{\"bufferView\":1,"
            "\"componentType\":5126,\"count\":24,\"type\":\"VEC3\"},{\"bufferView\":2,"
            "\"componentType\":5123,\"count\":36,\"type\":\"SCALAR\"}],"
            "\"bufferViews\":[{\"buffer\":0,\"byteLength\":288,\"target\":34962},{\"buffer\":0,"
            "\"byteOffset\":288,\"byteLength\":288,\"target\":34962},{\"buffer\":0,"
            "\"byteOffset\":576,\"byteLength\":72,\"target\":34963}],"
            "\"buffers\":[{\"byteLength\":648}]}";
        char want[2048];
        snprintf(want, sizeof want, fmt, niff_version_string());
        size_t n = strlen(json);
        while (n && json[n - 1] == ' ') json[--n] = '\0'; /* the chunk's padding */
        CHECK_STR(json, want);
    }
    CHECK_EQ_U32(bin_size, 648);
    if (bin && bin_size >= 648) {
        /* vertex 0: corner 1 of face +X, little-endian floats */
        static const uint8_t v0[12] = {0, 0, 0, 0x3f, 0, 0, 0, 0xbf, 0, 0, 0, 0xbf};
        CHECK_MEM(bin, v0, 12);
        CHECK_NEAR(lef32(bin + 288), 1, 0); /* its normal, +X */
        /* indices: Tri 0 = 0 1 2, Tri 1 = 0 2 3 (unsigned short) */
        static const uint8_t tri[12] = {0, 0, 1, 0, 2, 0, 0, 0, 2, 0, 3, 0};
        CHECK_MEM(bin + 576, tri, 12);
    }
    CHECK_EQ_U32(g->report.node_num, 1);
    CHECK_EQ_U32(g->report.mesh_num, 1);
    CHECK_EQ_U32(g->report.vertex_num, 24);
    CHECK_EQ_U32(g->report.triangle_num, 12);
    CHECK_EQ_U32(g->report.animation_channel_num, 0);
    CHECK_NEAR(g->report.seconds_per_frame, 1.0f / 30.0f, 0);
    free(json);
    niff_gltf_free(g);
    niff_free(f);
}

/* arm: a skin over the shoulder and the elbow, bound at rest; the
 * MorphPart's 8 tables above table 0 are morph targets. */
static void test_arm_skin(void)
{
    niff_error err;
    niff_file *f = read_example("arm.niff");
    CHECK(f != NULL);
    if (!f) return;
    niff_gltf *g = niff_gltf_export(f, NULL, &err);
    CHECK(g != NULL);
    if (!g) {
        niff_free(f);
        return;
    }
    const uint8_t *bin;
    uint32_t bin_size;
    char *json = glb_json(g, &bin, &bin_size);
    CHECK(json != NULL);
    if (json) {
        CHECK(strstr(json,
                     "\"nodes\":[{\"name\":\"shoulder\",\"children\":[1]},{\"name\":\"elbow\","
                     "\"translation\":[2,0,0]},{\"name\":\"arm_skin\"},{\"name\":\"arm_shape\","
                     "\"mesh\":0,\"skin\":0}]") != NULL);
        CHECK(strstr(json, "\"skins\":[{\"inverseBindMatrices\":0,\"joints\":[0,1]}]") != NULL);
        CHECK(strstr(json, "\"weights\":[0,0,0,0,0,0,0,0]") != NULL);
        CHECK(strstr(json, "\"JOINTS_0\":3,\"WEIGHTS_0\":4") != NULL);
        /* accessor 0, the inverse bind matrices: identity, then T(-2, 0, 0) */
        CHECK(strstr(json,
                     "{\"bufferView\":0,\"componentType\":5126,\"count\":2,\"type\":\"MAT4\"}") !=
              NULL);
    }
    if (bin && bin_size >= 128) {
        for (int i = 0; i < 16; i++) CHECK_NEAR(lef32(bin + 4 * i), i % 5 == 0 ? 1 : 0, 0);
        CHECK_NEAR(lef32(bin + 64 + 48), -2, 0); /* column 3, row 0 */
        CHECK_NEAR(lef32(bin + 64 + 60), 1, 0);
    }
    CHECK_EQ_U32(g->report.skin_num, 1);
    CHECK_EQ_U32(g->report.joint_num, 2);
    CHECK_EQ_U32(g->report.morph_target_num, 8);
    CHECK_EQ_U32(g->report.weight_sum_num, 1);
    CHECK_NEAR(g->report.weight_sum[0].min_sum, 1, 1e-6);
    CHECK_NEAR(g->report.bind_max, 0, 1e-6);
    free(json);
    niff_gltf_free(g);
    niff_free(f);
}

/* arm_bend: the arm of arm.niff with the elbow bending over frames 0-30
 * (examples/README.md): the export has the same skin and morph targets and
 * an animation of 31 samples at 30 fps, which arm.niff's has not. */
static void test_arm_bend_animates(void)
{
    niff_error err;
    niff_file *f = read_example("arm_bend.niff");
    CHECK(f != NULL);
    if (!f) return;
    niff_gltf *g = niff_gltf_export(f, NULL, &err);
    CHECK(g != NULL);
    if (!g) {
        niff_free(f);
        return;
    }
    const uint8_t *bin;
    uint32_t bin_size;
    char *json = glb_json(g, &bin, &bin_size);
    CHECK(json != NULL);
    if (json) CHECK(strstr(json, "\"animations\":[{") != NULL);
    CHECK_EQ_U32(g->report.skin_num, 1);
    CHECK_EQ_U32(g->report.joint_num, 2);
    CHECK_EQ_U32(g->report.morph_target_num, 8);
    CHECK_EQ_U32(g->report.frame_first, 0);
    CHECK_EQ_U32(g->report.frame_last, 30);
    CHECK_EQ_U32(g->report.frame_num, 31);
    CHECK(g->report.animation_channel_num > 0);
    CHECK_NEAR(g->report.seconds_per_frame, 1.0f / 30, 1e-7);
    free(json);
    niff_gltf_free(g);
    niff_free(f);
}

/* kirikobu: the bind pose fits to 1e-5, a vertex at 97.4 % is reported. */
static void test_kirikobu_report(void)
{
    niff_error err;
    niff_file *f = niff_read_file(NIFF_SHARED_DIR "/real/kirikobu.niff", NULL, &err);
    if (!f) SKIP_SHARED("kirikobu.niff");
    niff_gltf *g = niff_gltf_export(f, NULL, &err);
    CHECK(g != NULL);
    if (g) {
        const niff_gltf_report *r = &g->report;
        CHECK(r->bind_max < 1e-5f);
        CHECK(r->frame0_max > 0.5f); /* frame 0 is not the bind pose */
        CHECK_EQ_U32(r->weight_sum_num, 1);
        CHECK_NEAR(r->weight_sum[0].min_sum, 0.974347, 1e-6);
        CHECK_EQ_U32(r->weight_sum[0].off_num, 1);
        CHECK_EQ_U32(r->frame_last, 159);
        CHECK_EQ_U32(r->frame_num, 160);
        CHECK_EQ_U32(r->skin_num, 1);
        /* null1, jnt11_1, jnt11_2 and the weight sink that keeps the 97.4 % */
        CHECK_EQ_U32(r->joint_num, 4);
        CHECK_EQ_U32(r->camera_num, 1);
        CHECK_EQ_U32(r->has_ambient, 1);
        CHECK_NEAR(r->ambient[0], 0.3, 1e-6);
        int found = 0;
        for (uint32_t i = 0; i < r->note_num; i++)
            found |= strstr(r->note[i], "97.4%") != NULL &&
                     strstr(r->note[i], "kept, the rest of 100% on the skin's weight_sink joint");
        CHECK(found);
    }
    niff_gltf_free(g);
    niff_free(f);
}

/* Options: format, animation, frame rate, errors, limits. */
static void test_options(void)
{
    niff_error err;
    niff_file *f = niff_read_file(NIFF_SHARED_DIR "/real/pump.nif", NULL, &err);
    if (!f) SKIP_SHARED("pump.nif");
    niff_gltf_opts o;
    memset(&o, 0, sizeof o);
    niff_gltf *g = niff_gltf_export(f, &o, &err);
    CHECK(g && g->report.animation_channel_num > 0 && g->report.frame_last == 30);
    niff_gltf_free(g);

    o.flags = NIFF_GLTF_NO_ANIMATION;
    g = niff_gltf_export(f, &o, &err);
    CHECK(g && g->report.animation_channel_num == 0 && g->report.frame_num == 1);
    niff_gltf_free(g);

    o.flags = 0;
    o.format = NIFF_GLTF_JSON;
    o.seconds_per_frame = 0.5f;
    g = niff_gltf_export(f, &o, &err);
    CHECK(g != NULL);
    if (g) {
        CHECK(g->size > 0 && g->data[0] == '{' && g->data[g->size - 1] == '\n');
        char *s = malloc(g->size + 1);
        memcpy(s, g->data, g->size);
        s[g->size] = '\0';
        CHECK(strstr(s, "\"uri\":\"data:application/octet-stream;base64,") != NULL);
        /* frame 30 at half a second a frame: the last key time is 15 s */
        CHECK(strstr(s, "\"max\":[15]") != NULL);
        free(s);
        CHECK_NEAR(g->report.seconds_per_frame, 0.5, 0);
    }
    niff_gltf_free(g);

    o.format = 7;
    CHECK(niff_gltf_export(f, &o, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_INVALID_ARGUMENT);
    o.format = 0;
    o.seconds_per_frame = -1;
    CHECK(niff_gltf_export(f, &o, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_INVALID_ARGUMENT);
    o.seconds_per_frame = 0;
    o.max_alloc = 4096;
    CHECK(niff_gltf_export(f, &o, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_LIMIT_ALLOC);
    CHECK(niff_gltf_export(NULL, NULL, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_INVALID_ARGUMENT);
    niff_free(f);
}

/* The same bytes on every host: hashes of the examples' exports without
 * images (PNG is a build option), checked natively and under qemu-mips.
 * (.ci/run's MIPS stage also compares real files' exports with the native
 * build's, byte for byte.) */
static void test_same_bytes_everywhere(void)
{
    static const struct {
        const char *path;
        int shared;
        uint64_t glb, gltf;
    } files[] = {
        {NIFF_SOURCE_DIR "/examples/cube_niff1.niff", 0, 0x9cdf0ecccaeb1ab8ull,
         0xc4fa4f85a1cd1ea6ull},
        {NIFF_SOURCE_DIR "/examples/arm.niff", 0, 0x76b2ed787c82f6edull, 0x8821fdd4cc618d73ull},
        {NIFF_SOURCE_DIR "/examples/arm_bend.niff", 0, 0xd77d217f03720534ull,
         0xda30378fa273d844ull},
    };
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        niff_error err;
        niff_file *f = niff_read_file(files[i].path, NULL, &err);
        if (!f && files[i].shared) SKIP_SHARED(files[i].path);
        CHECK(f != NULL);
        if (!f) continue;
        for (int fmt = 0; fmt < 2; fmt++) {
            niff_gltf_opts o;
            memset(&o, 0, sizeof o);
            o.format = (uint32_t)fmt;
            o.flags = NIFF_GLTF_NO_IMAGES;
            niff_gltf *g = niff_gltf_export(f, &o, &err);
            CHECK(g != NULL);
            if (!g) continue;
            uint64_t h = fnv1a64(g->data, g->size), want = fmt ? files[i].gltf : files[i].glb;
            if (h != want)
                TEST_FAIL_("%s (%s): FNV-1a 0x%016llxull, want 0x%016llxull", files[i].path,
                           fmt ? "gltf" : "glb", (unsigned long long)h, (unsigned long long)want);
            niff_gltf_free(g);
        }
        niff_free(f);
    }
}

static int has_note(const niff_gltf *g, const char *text)
{
    for (uint32_t i = 0; g && i < g->report.note_num; i++)
        if (strstr(g->report.note[i], text)) return 1;
    return 0;
}

/* The frame length (docs/decisions.md "Frames to seconds"): the file's
 * frame_rate where every AnimGroup states the same one from 2 up, else 1/30
 * s; seconds_per_frame overrides. pump.nif's groups state 0 and 2 (1/30 s,
 * and a note); set to 120, as `niff import --fps 120` writes them, the
 * export plays at 120 a second (before issue 20: 1/30 s, 4x slower, with no
 * note); all 1, as the other real files say: 1/30 s, no note. */
static void test_frame_rate(void)
{
    niff_error err;
    char path[512];
    niff_file *f = niff_read_file(NIFF_SHARED_DIR "/real/pump.nif", NULL, &err);
    if (!f) SKIP_SHARED("pump.nif");
    niff_gltf_opts o;
    memset(&o, 0, sizeof o);
    niff_gltf *g = niff_gltf_export(f, &o, &err);
    CHECK(g != NULL);
    if (g) {
        CHECK_EQ_U32(g->report.rate_source, NIFF_GLTF_RATE_DEFAULT);
        CHECK_NEAR(g->report.seconds_per_frame, 1.0f / 30.0f, 0);
        CHECK(has_note(g, "AnimGroups state frame_rate 0 .. 2, not one rate: animation at 30 "
                          "frames a second"));
    }
    niff_gltf_free(g);
    for (uint32_t i = 0; i < f->anim_list.anim_group_num; i++)
        f->anim_list.anim_group[i].frame_rate = 120;
    o.format = NIFF_GLTF_JSON;
    g = niff_gltf_export(f, &o, &err);
    CHECK(g != NULL);
    if (g) {
        CHECK_EQ_U32(g->report.rate_source, NIFF_GLTF_RATE_FILE);
        CHECK_NEAR(g->report.seconds_per_frame, 1.0f / 120.0f, 0);
        CHECK(has_note(g, "animation at 120 frames a second: every AnimGroup's frame_rate"));
        char *s = malloc(g->size + 1);
        memcpy(s, g->data, g->size);
        s[g->size] = '\0';
        /* frame 30 at 1/120 s: the last key time is 0.25 s */
        CHECK(strstr(s, "\"max\":[0.25]") != NULL);
        free(s);
    }
    niff_gltf_free(g);
    o.seconds_per_frame = 1.0f / 60.0f;
    g = niff_gltf_export(f, &o, &err);
    CHECK(g && g->report.rate_source == NIFF_GLTF_RATE_OPTION);
    CHECK(g && g->report.seconds_per_frame == 1.0f / 60.0f);
    CHECK(!has_note(g, "frames a second"));
    niff_gltf_free(g);
    o.seconds_per_frame = 0;
    f->anim_list.anim_group[0].frame_rate = 24;
    g = niff_gltf_export(f, &o, &err);
    CHECK(g && g->report.rate_source == NIFF_GLTF_RATE_DEFAULT);
    CHECK(has_note(g, "AnimGroups state frame_rate 24 .. 120, not one rate"));
    niff_gltf_free(g);
    for (uint32_t i = 0; i < f->anim_list.anim_group_num; i++)
        f->anim_list.anim_group[i].frame_rate = 1;
    g = niff_gltf_export(f, &o, &err);
    CHECK(g && g->report.rate_source == NIFF_GLTF_RATE_DEFAULT);
    CHECK(g && g->report.seconds_per_frame == NIFF_GLTF_DEFAULT_SECONDS_PER_FRAME);
    CHECK(!has_note(g, "frames a second"));
    niff_gltf_free(g);
    /* the CLI: the report says which it used */
    for (uint32_t i = 0; i < f->anim_list.anim_group_num; i++)
        f->anim_list.anim_group[i].frame_rate = 120;
    tmp_path(path, sizeof path, "pump120.niff");
    CHECK_EQ_INT(niff_write_file(f, path, NULL, &err), 0);
    niff_free(f);
    if (!NIFF_CLI_PATH[0]) return;
    char out[512];
    tmp_path(out, sizeof out, "pump120.glb");
    run_result r = run_cli(ARGS("export", path, "-o", out, "--json"));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.out.data && strstr(r.out.data, "\"samples\":31},\"seconds_per_frame_from\":\"file\""));
    CHECK(r.out.data && strstr(r.out.data, "\"seconds_per_frame\":0.008333334,"));
    run_free(&r);
    r = run_cli(ARGS("export", path, "-o", out, "--fps", "30", "--json"));
    CHECK(r.out.data &&
          strstr(r.out.data, "\"samples\":31},\"seconds_per_frame_from\":\"option\""));
    CHECK(r.out.data && strstr(r.out.data, "\"seconds_per_frame\":0.033333335,"));
    run_free(&r);
    r = run_cli(ARGS("export", path, "-o", out));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.err.data && strstr(r.err.data, "note: animation at 120 frames a second"));
    run_free(&r);
}

/* niff export: exit codes and outputs. */
static void test_cli(void)
{
    char out[512], bad[512];
    NEED_CLI();
    tmp_path(out, sizeof out, "arm.glb");
    run_result r = run_cli(ARGS("export", NIFF_SOURCE_DIR "/examples/arm.niff", "-o", out));
    CHECK_EQ_INT(r.status, 0);
    test_buf b = slurp(out);
    CHECK(b.data && b.size > 20 && memcmp(b.data, "glTF", 4) == 0);
    free(b.data);
    run_free(&r);

    r = run_cli(ARGS("export", NIFF_SOURCE_DIR "/examples/arm.niff", "-o", out, "--json"));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.out.data && strstr(r.out.data, "\"seconds_per_frame\":0.033333335") != NULL);
    CHECK(r.out.data && strstr(r.out.data, "\"skins\":1,\"joints\":2,\"morph_targets\":8") != NULL);
    run_free(&r);

    tmp_path(out, sizeof out, "arm.gltf");
    r = run_cli(ARGS("export", NIFF_SOURCE_DIR "/examples/arm.niff", "-o", out, "--fps", "60"));
    CHECK_EQ_INT(r.status, 0);
    b = slurp(out);
    CHECK(b.data && b.data[0] == '{');
    free(b.data);
    run_free(&r);

    r = run_cli(ARGS("export", NIFF_SOURCE_DIR "/examples/arm.niff"));
    CHECK_EQ_INT(r.status, 2);
    CHECK(r.err.data && strstr(r.err.data, "give -o OUT.glb") != NULL);
    run_free(&r);
    r = run_cli(ARGS("export", NIFF_SOURCE_DIR "/examples/arm.niff", "-o", "x.obj"));
    CHECK_EQ_INT(r.status, 2);
    run_free(&r);
    r = run_cli(ARGS("export", NIFF_SOURCE_DIR "/examples/arm.niff", "-o", out, "--fps", "0"));
    CHECK_EQ_INT(r.status, 2);
    run_free(&r);

    tmp_path(bad, sizeof bad, "missing.niff");
    r = run_cli(ARGS("export", bad, "-o", out));
    CHECK_EQ_INT(r.status, 1);
    CHECK(r.err.data && strstr(r.err.data, "E0205") != NULL);
    run_free(&r);
    /* an output directory that does not exist: no file, exit 1 */
    tmp_path(bad, sizeof bad, "no/such/dir/x.glb");
    r = run_cli(ARGS("export", NIFF_SOURCE_DIR "/examples/arm.niff", "-o", bad));
    CHECK_EQ_INT(r.status, 1);
    run_free(&r);
}

/* Colour and ST indices past their groups where no Mat reads them (W0453 /
 * W0456, no error: docs/decisions.md) are not read: no TEXCOORD_0 or COLOR_0
 * from what lies past the groups, every triangle exported. The cube's Tris
 * export as the unbroken file; the arm's EnvelopeVtx and EnvelopeTri too, but
 * for fewer vertices (in the unbroken arm, unread STs still split corners). */
static void export_same(niff_file *f, niff_file *broken, int same_bytes)
{
    niff_error err;
    niff_check_result r;
    CHECK_EQ_INT(niff_check(broken, NULL, &r), 0);
    CHECK_EQ_U32(r.error_num, 0);
    CHECK(r.warning_num > 0);
    niff_diag_list_free(&r);
    niff_gltf *a = niff_gltf_export(f, NULL, &err), *b = niff_gltf_export(broken, NULL, &err);
    CHECK(a != NULL && b != NULL);
    if (a && b) {
        CHECK_EQ_U32(b->report.triangle_num, a->report.triangle_num);
        CHECK(b->report.vertex_num <= a->report.vertex_num);
        if (same_bytes) CHECK_EQ_U64(b->size, a->size);
        if (same_bytes && a->size == b->size) CHECK_MEM(b->data, a->data, a->size);
        const uint8_t *bin;
        uint32_t bin_size;
        char *json = glb_json(b, &bin, &bin_size);
        CHECK(json != NULL);
        CHECK(json && !strstr(json, "TEXCOORD_0") && !strstr(json, "COLOR_0"));
        free(json);
    }
    niff_gltf_free(a);
    niff_gltf_free(b);
    niff_free(f);
    niff_free(broken);
}

static void test_unread_indices(void)
{
    niff_file *f = read_example("cube_niff1.niff"), *g = read_example("cube_niff1.niff");
    CHECK(f && g);
    if (!f || !g) return;
    niff_tri_group *tg = &g->tri_list.tri_group[0];
    for (uint32_t t = 0; t < tg->tri_num; t++) {
        niff_tri *x = &tg->tri[t];
        x->st_index0 = x->st_index1 = x->st_index2 = 0x7fffffffu - t;
        x->vtx_color_index0 = x->vtx_color_index1 = x->vtx_color_index2 = 1000 + t;
        x->tri_color_index = 2000 + t;
    }
    export_same(f, g, 1);

    f = read_example("arm.niff"), g = read_example("arm.niff");
    CHECK(f && g);
    if (!f || !g) return;
    niff_envelope *e = &g->envelope_list.envelope[0];
    for (uint32_t t = 0; t < e->envelope_tri_num; t++) {
        niff_envelope_tri *x = &e->envelope_tri[t];
        x->tri_color_index = 0x7fffffffu - t;
        for (int k = 0; k < 3; k++) {
            x->envelope_vtx[k].st_index = 1000 + t;
            x->envelope_vtx[k].vtx_color_index = 2000 + t;
        }
    }
    export_same(f, g, 0);
}

int main(void)
{
    if (make_tmpdir("test_gltf") != 0) return 1;
    RUN(test_cube_glb);
    RUN(test_arm_skin);
    RUN(test_arm_bend_animates);
    RUN(test_unread_indices);
    RUN(test_kirikobu_report);
    RUN(test_options);
    RUN(test_frame_rate);
    RUN(test_same_bytes_everywhere);
    RUN(test_cli);
    remove_tmpdir();
    return test_summary();
}
