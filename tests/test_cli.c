/* The niff CLI, run as a program (NIFF_CLI_PATH, under NIFF_EMULATOR when
 * cross-built) on the example models: exact `info --json` output computed
 * from the file's bytes, field values in `dump`, exit codes, diagnostics
 * with offset and path, byte-identical `rewrite`. */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stdlib.h>
#include <unistd.h>

#include <niff/build.h>
#include <niff/niff.h>

#include "test.h"
#include "test_util.h"

#define NIFF_EXAMPLES_NO_MAIN
#include "../examples/make_examples.c"

static int spit(const char *path, const void *data, size_t size)
{
    FILE *fp = fopen(path, "wb");
    if (!fp) return -1;
    size_t n = fwrite(data, 1, size, fp);
    return fclose(fp) == 0 && n == size ? 0 : -1;
}

static int contains(const test_buf *b, const char *s)
{
    return b->data && strstr(b->data, s) != NULL;
}

static int starts_with(const test_buf *b, const char *s)
{
    return b->data && strncmp(b->data, s, strlen(s)) == 0;
}

/* Writes a model from make_examples.c into the temporary directory. */
static int write_example(const char *name, niff_file *(*make)(niff_error *), char *path,
                         size_t size)
{
    niff_error err;
    tmp_path(path, size, name);
    niff_file *f = make(&err);
    int rc = f ? niff_write_file(f, path, NULL, &err) : -1;
    if (rc != 0) TEST_FAIL_("writing %s: %s: %s", name, err.path, err.message);
    niff_free(f);
    return rc;
}

static void test_json_checker(void)
{
    CHECK(json_valid("{\"a\":[1,-2.5e+3,null,true,\"x\\u00e9\"],\"b\":{}}\n"));
    CHECK(!json_valid("{\"a\":[1,]}"));
    CHECK(!json_valid("{\"a\":nan}"));
    CHECK(!json_valid("{\"a\":1}{"));
    CHECK(!json_valid("[01]"));
}

/* ---- info ------------------------------------------------------------------------- */

static uint32_t be32(const uint8_t *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

static void append(char *out, size_t cap, const char *fmt, ...)
{
    size_t n = strlen(out);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(out + n, cap - n, fmt, ap);
    va_end(ap);
}

/* The "lists" member of `info --json --lists` for the file at `path`,
 * computed from its bytes (list offsets, sizes and counts from each list
 * header) with the model only for the list names; and in *head the members
 * before "counts", from the FileHeader. */
static char *expected_lists_json(const char *path, char *head, size_t head_cap)
{
    test_buf b = slurp(path);
    niff_error err;
    niff_file *f = niff_read_file(path, NULL, &err);
    size_t cap = 16384;
    char *out = calloc(1, cap);
    if (!f || !out || b.size < 8) {
        TEST_FAIL_("cannot read %s", path);
        niff_free(f);
        free(b.data);
        return out;
    }
    const uint8_t *d = (const uint8_t *)b.data;
    uint32_t v = be32(d);
    snprintf(
        head, head_cap,
        "{\"file\":\"%s\",\"version\":%u,\"creator\":%u,\"tool\":%u,\"niff_version\":\"%u.%u\","
        "\"file_size\":%u,\"counts\":{",
        path, v, v >> 24, v >> 16 & 0xff, v >> 8 & 0xff, v & 0xff, be32(d + 4));
    append(out, cap, "\"lists\":[");
    uint32_t pos = be32(d + 12); /* file_header_num_byte */
    for (uint32_t k = 0; k < f->list_order_num && pos + 20 <= b.size; k++) {
        uint32_t tag = be32(d + pos), size = be32(d + pos + 8), count;
        if (tag == NIFF_TAG_SCENE_LIST)
            count = 1;
        else if (tag == NIFF_TAG_COLOR_LIST || tag == NIFF_TAG_VECTOR_LIST)
            count = be32(d + pos + 12) + be32(d + pos + 16);
        else
            count = be32(d + pos + 12);
        CHECK_EQ_U32(niff_list_tag(f->list_order[k]), tag);
        append(out, cap, "%s{\"name\":\"%s\",\"tag\":%u,\"offset\":%u,\"size\":%u,\"count\":%u}",
               k ? "," : "", niff_list_name(f->list_order[k]), tag, pos, size, count);
        pos += size;
    }
    CHECK_EQ_U64(pos, b.size);
    append(out, cap, "]}\n");
    niff_free(f);
    free(b.data);
    return out;
}

/* --lists: the layout, last; without it, no layout. */
static void check_info_lists(const char *path)
{
    char head[1024];
    char *want = expected_lists_json(path, head, sizeof head);
    run_result r = run_cli(ARGS("info", path, "--json", "--lists"));
    CHECK_EQ_INT(r.status, 0);
    CHECK(starts_with(&r.out, head));
    size_t n = strlen(want);
    CHECK(r.out.data && r.out.size > n && r.out.data[r.out.size - n - 1] == ',' &&
          strcmp(r.out.data + r.out.size - n, want) == 0);
    CHECK_EQ_U64(r.err.size, 0);
    CHECK(json_valid(r.out.data));
    run_free(&r);
    r = run_cli(ARGS("info", path, "--json"));
    CHECK(starts_with(&r.out, head));
    CHECK(!contains(&r.out, "\"lists\""));
    run_free(&r);
    free(want);
}

/* The content of the examples, as examples/README.md describes them. */
static void test_info_json(void)
{
    char arm[512], cube[512], want[4096];
    NEED_CLI();
    if (write_example("arm.niff", make_arm, arm, sizeof arm) ||
        write_example("cube_niff1.niff", make_cube_niff1, cube, sizeof cube))
        return;
    check_info_lists(arm);
    check_info_lists(cube);
    run_result r = run_cli(ARGS("info", "--json", arm));
    snprintf(
        want, sizeof want,
        "{\"file\":\"%s\",\"version\":2130706944,\"creator\":127,\"tool\":0,\"niff_version\":\"2."
        "0\","
        "\"file_size\":16064,\"counts\":{\"objs\":3,\"shapes\":1,\"shapes_on_tri_groups\":0,"
        "\"shapes_on_envelopes\":1,\"shapes_on_cluster_shapes\":0,\"tri_groups\":0,\"envelopes\":1,"
        "\"cluster_shapes\":0,\"vertices\":28,\"triangles\":48,\"materials\":1,\"textures\":0,"
        "\"tex_imgs\":0,\"ci_imgs\":0,\"ik_chains\":0,\"joints\":0,\"effectors\":0,\"cameras\":0,"
        "\"lights\":0,\"anim_groups\":3},"
        "\"envelopes\":[{\"index\":0,\"name\":\"arm_envelope\",\"full_weighted_part_num\":2,"
        "\"weighted_part_num\":1,\"morph_part_num\":1,\"envelope_tri_num\":48,\"vertices\":28,"
        "\"nodes\":[0,1]}],\"textures\":[],\"ik_chains\":[],"
        "\"nodes\":[{\"id\":0,\"kind\":\"obj\",\"index\":0,\"name\":\"shoulder\",\"parent\":null,"
        "\"shape\":null},{\"id\":1,\"kind\":\"obj\",\"index\":1,\"name\":\"elbow\",\"parent\":0,"
        "\"shape\":null},{\"id\":2,\"kind\":\"obj\",\"index\":2,\"name\":\"arm_skin\","
        "\"parent\":null,\"shape\":0}],"
        "\"anim_groups\":[{\"index\":0,\"name\":\"shoulder\",\"anim_type\":0,\"anim_num\":1,"
        "\"use_animation_channel\":0,\"first_frame\":0,\"last_frame\":0,\"frame_rate\":30,"
        "\"anim_loop\":0},{\"index\":1,\"name\":\"elbow\",\"anim_type\":0,\"anim_num\":1,"
        "\"use_animation_channel\":0,\"first_frame\":0,\"last_frame\":0,\"frame_rate\":30,"
        "\"anim_loop\":0},{\"index\":2,\"name\":\"arm_skin\",\"anim_type\":0,\"anim_num\":1,"
        "\"use_animation_channel\":0,\"first_frame\":0,\"last_frame\":0,\"frame_rate\":30,"
        "\"anim_loop\":0}]}\n",
        arm);
    CHECK_EQ_INT(r.status, 0);
    CHECK_STR(r.out.data, want);
    CHECK_EQ_U64(r.err.size, 0);
    run_free(&r);
    r = run_cli(ARGS("info", "--json", cube));
    snprintf(want, sizeof want,
             "\"counts\":{\"objs\":1,\"shapes\":1,\"shapes_on_tri_groups\":1,"
             "\"shapes_on_envelopes\":0,\"shapes_on_cluster_shapes\":0,\"tri_groups\":1,"
             "\"envelopes\":0,\"cluster_shapes\":0,\"vertices\":8,\"triangles\":12,");
    CHECK(contains(&r.out, want));
    CHECK(contains(&r.out, "\"envelopes\":[],\"textures\":[],\"ik_chains\":[],\"nodes\":[{\"id\":0,"
                           "\"kind\":\"obj\",\"index\":0,\"name\":\"cube\",\"parent\":null,"
                           "\"shape\":0}],"));
    run_free(&r);
}

/* env_animal: an envelope over Objs and IK Joints, two TriGroup ears,
 * textures, an IK chain, KEY animation (README of ../shared/real). */
static void test_info_real_file(void)
{
    char path[1024];
    NEED_CLI();
    snprintf(path, sizeof path, "%s/real/env_animal.niff", NIFF_SHARED_DIR);
    if (access(path, R_OK) != 0) SKIP_SHARED("../shared/real/env_animal.niff is absent");
    check_info_lists(path);
    run_result r = run_cli(ARGS("info", path));
    CHECK_EQ_INT(r.status, 0);
    CHECK(contains(&r.out, "\n  objs            9\n"
                           "  shapes          3 (on TriGroups 2, Envelopes 1, ClusterShapes 0)\n"
                           "  tri groups      2\n  envelopes       1\n  cluster shapes  0\n"
                           "  vertices        110\n  triangles       192\n  materials       8\n"
                           "  textures        2 (images: 2 TexImg, 0 CiImg)\n"
                           "  ik chains       1 (joints 2, effectors 1)\n"));
    CHECK(contains(&r.out, "  envelope[0] \"body_envelope\": 4 FullWeightedPart, 1 WeightedPart, "
                           "0 MorphPart; 90 vertices, 176 triangles; nodes obj[3] \"head_null_1\", "
                           "joint[0] \"jnt2_1\", joint[1] \"jnt2_2\", obj[2] \"foot_null1\"\n"));
    CHECK(contains(&r.out, "  tex[0] \"eye_red1_texture_2\": 30x30, 1 image\n"));
    CHECK(contains(&r.out, "ik chains:\n  chain_root[0] \"chn2\", joint[0] \"jnt2_1\", joint[1] "
                           "\"jnt2_2\", effector[0] \"eff2\"\n"));
    CHECK(contains(&r.out, "\n    obj[1] \"body\": shape[0] \"body_AnimatedShape\" (Envelope 0)\n"
                           "      chain_root[0] \"chn2\"\n"));
    CHECK(contains(&r.out, "\n        obj[5] \"ear_L\": shape[2] \"ear_L_Shape\" (TriGroup 1)\n"
                           "        joint[0] \"jnt2_1\"\n          joint[1] \"jnt2_2\"\n"
                           "            effector[0] \"eff2\"\n"
                           "              obj[2] \"foot_null1\"\n"));
    CHECK(contains(&r.out, "  anim_group[0] \"body_Animation\": KEY, 52 Anims, frames 0-59, "
                           "frame_rate 1\n"));
    run_free(&r);
}

static void test_info_text(void)
{
    char arm[512], want[4096];
    NEED_CLI();
    if (write_example("arm.niff", make_arm, arm, sizeof arm)) return;
    run_result r = run_cli(ARGS("info", arm));
    snprintf(want, sizeof want,
             "%s: NIFF 2.0, version 0x7f000200 (creator 0x7f, tool 0x00), 16064 bytes\n"
             "  objs            3\n"
             "  shapes          1 (on TriGroups 0, Envelopes 1, ClusterShapes 0)\n"
             "  tri groups      0\n"
             "  envelopes       1\n"
             "  cluster shapes  0\n"
             "  vertices        28\n"
             "  triangles       48\n"
             "  materials       1\n"
             "  textures        0 (images: 0 TexImg, 0 CiImg)\n"
             "  ik chains       0 (joints 0, effectors 0)\n"
             "  cameras         0\n"
             "  lights          0\n"
             "  anim groups     3\n"
             "envelopes:\n"
             "  envelope[0] \"arm_envelope\": 2 FullWeightedPart, 1 WeightedPart, 1 MorphPart; "
             "28 vertices, 48 triangles; nodes obj[0] \"shoulder\", obj[1] \"elbow\"\n"
             "nodes:\n"
             "  obj[0] \"shoulder\"\n"
             "    obj[1] \"elbow\"\n"
             "  obj[2] \"arm_skin\": shape[0] \"arm_shape\" (Envelope 0)\n"
             "anim groups:\n"
             "  anim_group[0] \"shoulder\": STATIC, 1 Anim, frames 0-0, frame_rate 30\n"
             "  anim_group[1] \"elbow\": STATIC, 1 Anim, frames 0-0, frame_rate 30\n"
             "  anim_group[2] \"arm_skin\": STATIC, 1 Anim, frames 0-0, frame_rate 30\n",
             arm);
    CHECK_EQ_INT(r.status, 0);
    CHECK_STR(r.out.data, want);
    run_free(&r);
    /* --lists appends the layout */
    r = run_cli(ARGS("info", "--lists", arm));
    CHECK(starts_with(&r.out, want));
    CHECK(contains(&r.out, "lists (28, in file order):\n"));
    CHECK(contains(&r.out, "  EnvelopeList       0x00220000 0x000025d0       6112        1\n"));
    run_free(&r);
}

/* A hierarchy deeper than any real one (a chain of 5000 Objs): printed
 * without recursion, every node once, the indent stopping at 32 levels. */
static void test_info_deep_tree(void)
{
    enum { DEPTH = 5000 };
    char path[512], want[128];
    niff_error err;
    NEED_CLI();
    niff_file *f = niff_new(NIFF_VERSION_2_0, &err);
    uint32_t parent = NIFF_NONE;
    for (int i = 0; f && i < DEPTH; i++) {
        char name[32];
        snprintf(name, sizeof name, "n%d", i);
        parent = niff_add_obj(f, niff_add_name(f, name, &err), parent, NULL, &err);
        if (parent == NIFF_NONE) TEST_FAIL_("niff_add_obj %d: %s", i, err.message);
    }
    tmp_path(path, sizeof path, "deep.niff");
    CHECK(f && niff_write_file(f, path, NULL, &err) == 0);
    niff_free(f);
    run_result r = run_cli(ARGS("info", path));
    CHECK_EQ_INT(r.status, 0);
    CHECK(contains(&r.out, "\nnodes:\n  obj[0] \"n0\"\n    obj[1] \"n1\"\n"));
    snprintf(want, sizeof want, "\n%*sobj[32] \"n32\"\n", 66, "");
    CHECK(contains(&r.out, want));
    snprintf(want, sizeof want, "%*s(depth 33) obj[33] \"n33\"\n", 66, "");
    CHECK(contains(&r.out, want));
    snprintf(want, sizeof want, "%*s(depth %d) obj[%d] \"n%d\"\nanim groups:\n", 66, "", DEPTH - 1,
             DEPTH - 1, DEPTH - 1);
    CHECK(contains(&r.out, want));
    size_t lines = 0;
    for (const char *p = r.out.data ? strstr(r.out.data, "\nnodes:\n") : NULL; p && *p; p++) {
        if (strncmp(p, "\nanim groups:", 13) == 0) break;
        lines += *p == '\n';
    }
    CHECK_EQ_U64(lines, 1 + DEPTH); /* the header's newline and one per node */
    run_free(&r);
}

/* Several files: each in turn (text: a blank line between; JSON: one line
 * each, an "error" object for one that cannot be read); exit 1 if any fails. */
static void test_info_several_files(void)
{
    char arm[512], cube[512], missing[512];
    NEED_CLI();
    if (write_example("arm.niff", make_arm, arm, sizeof arm) ||
        write_example("cube_niff1.niff", make_cube_niff1, cube, sizeof cube))
        return;
    tmp_path(missing, sizeof missing, "missing.niff");
    run_result a = run_cli(ARGS("info", arm)), c = run_cli(ARGS("info", cube));
    run_result both = run_cli(ARGS("info", arm, cube));
    CHECK_EQ_INT(both.status, 0);
    if (a.out.data && c.out.data && both.out.data) {
        CHECK_EQ_U64(both.out.size, a.out.size + 1 + c.out.size);
        CHECK(strncmp(both.out.data, a.out.data, a.out.size) == 0);
        CHECK(both.out.data[a.out.size] == '\n');
        CHECK_STR(both.out.data + a.out.size + 1, c.out.data);
    }
    run_free(&a);
    run_free(&c);
    run_free(&both);

    a = run_cli(ARGS("info", "--json", arm));
    c = run_cli(ARGS("info", "--json", cube));
    both = run_cli(ARGS("info", "--json", arm, missing, cube));
    char want_err[2048];
    snprintf(want_err, sizeof want_err,
             "{\"file\":\"%s\",\"error\":{\"code\":\"E0205\",\"offset\":null,\"path\":\"\","
             "\"message\":\"cannot open %s: No such file or directory\"}}\n",
             missing, missing);
    CHECK_EQ_INT(both.status, 1);
    if (a.out.data && c.out.data && both.out.data) {
        size_t n = a.out.size, m = strlen(want_err);
        CHECK_EQ_U64(both.out.size, n + m + c.out.size);
        CHECK(strncmp(both.out.data, a.out.data, n) == 0);
        CHECK(strncmp(both.out.data + n, want_err, m) == 0);
        CHECK_STR(both.out.data + n + m, c.out.data);
    }
    CHECK(contains(&both.err, ": error E0205: cannot open "));
    run_free(&a);
    run_free(&c);
    run_free(&both);
}

/* ---- dump ------------------------------------------------------------------------ */

static void test_dump_json(void)
{
    char arm[512], want[1024];
    NEED_CLI();
    if (write_example("arm.niff", make_arm, arm, sizeof arm)) return;
    niff_error err;
    niff_file *f = niff_read_file(arm, NULL, &err);
    if (!f) return;
    run_result r = run_cli(ARGS("dump", "--json", arm));
    CHECK_EQ_INT(r.status, 0);
    CHECK(json_valid(r.out.data));
    snprintf(want, sizeof want,
             "{\"_file\":\"%s\",\"FileHeader\":{\"_type\":\"FileHeader\",\"_offset\":0,"
             "\"version\":2130706944,\"file_size\":16064,",
             arm);
    CHECK(starts_with(&r.out, want));
    /* the first vertex of the first VtxGroup, 24 bytes into the group */
    snprintf(want, sizeof want,
             "\"vtx_num\":8,\"vtx\":[{\"_type\":\"Vtx\",\"_offset\":%u,\"x_coordinate\":0.0,"
             "\"y_coordinate\":0.5,\"z_coordinate\":0.0},",
             f->vtx_list.vtx_group[0].offset + 24);
    CHECK(contains(&r.out, want));
    /* table 4 of the MorphPart: the shortest text that reads back as the
     * same float32 (%.9g would give 1.64644659 and 0.353553385) */
    const niff_vtx *t4 = &f->vtx_list.vtx_group[7].vtx[0];
    CHECK_EQ_U32(strtof("1.6464466", NULL) == t4->x_coordinate, 1);
    CHECK_EQ_U32(strtof("0.35355338", NULL) == t4->y_coordinate, 1);
    CHECK(contains(&r.out, "\"x_coordinate\":1.6464466,\"y_coordinate\":0.35355338,"
                           "\"z_coordinate\":0.0}"));
    CHECK(contains(&r.out, "\"weight_num\":8,\"nintendo_extension_block_size\":0,"
                           "\"user_extension_block_size\":0,"
                           "\"weight\":[75.0,75.0,75.0,75.0,25.0,25.0,25.0,25.0]"));
    CHECK(contains(&r.out, "\"node_name\":\"shoulder\",\"_name_pad\":4}"));
    CHECK(contains(&r.out, "\"envelope_tri_num\":48,"));
    CHECK(contains(&r.out, "\"table_num\":9,"));
    CHECK(contains(&r.out, "\"nintendo_extension_block\":\"\""));
    run_free(&r);
    niff_free(f);
}

static void test_dump_text(void)
{
    char arm[512], want[512];
    NEED_CLI();
    if (write_example("arm.niff", make_arm, arm, sizeof arm)) return;
    niff_error err;
    niff_file *f = niff_read_file(arm, NULL, &err);
    if (!f) return;
    run_result r = run_cli(ARGS("dump", arm));
    CHECK_EQ_INT(r.status, 0);
    CHECK(starts_with(&r.out, "FileHeader (FileHeader) @0x000000\n"
                              "  version = 2130706944 (0x7f000200)\n"
                              "  file_size = 16064\n"));
    snprintf(want, sizeof want,
             "  vtx_group[0] (VtxGroup) @0x%06x\n    vtx_group_tag = 262400 (0x00040100)\n",
             f->vtx_list.vtx_group[0].offset);
    CHECK(contains(&r.out, want));
    CHECK(contains(&r.out, "      x_coordinate = 0.0\n      y_coordinate = 0.5\n"));
    CHECK(contains(&r.out, "    node_name = \"elbow\"\n    _name_pad = 3\n"));
    CHECK(contains(&r.out, "  scene_obj_link_index[1] = 2\n  scene_env_link_index = []\n"));
    CHECK(contains(&r.out, "    obj_parent_link = 4294967295 (0xffffffff)\n"));
    run_free(&r);
    niff_free(f);
}

/* NaN and infinity have no JSON number: null, bits under "_nonfinite". */
static void test_dump_nonfinite(void)
{
    char path[512];
    NEED_CLI();
    niff_error err;
    niff_file *f = make_arm(&err);
    if (!f) return;
    static const uint32_t nan_bits = 0x7fc00001u, inf_bits = 0xff800000u;
    niff_anim *a = &f->anim_list.anim_group[0].anim[0];
    memcpy(&a->translate_x, &nan_bits, 4);
    memcpy(&a->rotate_axis_y, &inf_bits, 4);
    tmp_path(path, sizeof path, "nonfinite.niff");
    niff_write_opts opts = {.flags = NIFF_WRITE_NO_CHECK};
    CHECK_EQ_INT(niff_write_file(f, path, &opts, &err), 0);
    niff_free(f);
    run_result r = run_cli(ARGS("dump", "--json", path));
    CHECK_EQ_INT(r.status, 0);
    CHECK(json_valid(r.out.data));
    CHECK(contains(&r.out, "\"translate_x\":null,"));
    CHECK(contains(&r.out, "\"rotate_axis_y\":null,"));
    CHECK(contains(&r.out, "\"scale_z\":1.0,\"_nonfinite\":{\"translate_x\":2143289345,"
                           "\"rotate_axis_y\":4286578688}}"));
    run_free(&r);
    r = run_cli(ARGS("dump", path));
    CHECK(contains(&r.out, "      translate_x = nan (0x7fc00001)\n"));
    CHECK(contains(&r.out, "      rotate_axis_y = -inf (0xff800000)\n"));
    run_free(&r);
}

/* ---- errors and usage ------------------------------------------------------------ */

static void test_truncated(void)
{
    char arm[512], cut[512], out[512], want[2048], code[8];
    NEED_CLI();
    if (write_example("arm.niff", make_arm, arm, sizeof arm)) return;
    test_buf b = slurp(arm);
    tmp_path(cut, sizeof cut, "truncated.niff");
    tmp_path(out, sizeof out, "truncated_out.niff");
    CHECK_EQ_INT(spit(cut, b.data, 9000), 0);
    niff_error err;
    niff_file *f = niff_read_memory(b.data, 9000, NULL, &err);
    CHECK(f == NULL);
    niff_free(f);
    CHECK(err.has_offset);
    CHECK(err.path[0] != '\0');
    snprintf(want, sizeof want, "%s:0x%06x: error %s %s: %s\n", cut, err.offset,
             niff_code_name(err.code, code), err.path, err.message);
    static const char *const commands[3] = {"info", "dump", "rewrite"};
    for (int i = 0; i < 3; i++) {
        run_result r = i < 2 ? run_cli(ARGS(commands[i], cut)) : run_cli(ARGS("rewrite", cut, out));
        CHECK_EQ_INT(r.status, 1);
        CHECK_STR(r.err.data, want);
        /* dump shows what read before the fault: here the FileHeader (file_size is the fault) */
        if (i == 1)
            CHECK(r.out.data &&
                  strncmp(r.out.data, "FileHeader (FileHeader) @0x000000\n", 34) == 0 &&
                  !strstr(r.out.data, "SceneList"));
        else
            CHECK_EQ_U64(r.out.size, 0);
        run_free(&r);
    }
    CHECK(access(out, F_OK) != 0); /* nothing written */
    free(b.data);
}

static void test_missing_file(void)
{
    char path[512];
    NEED_CLI();
    tmp_path(path, sizeof path, "no_such_file.niff");
    run_result r = run_cli(ARGS("info", path));
    CHECK_EQ_INT(r.status, 1);
    CHECK(starts_with(&r.err, path));
    CHECK(contains(&r.err, ": error E0205"));
    run_free(&r);
}

static void check_usage(const char *const *args)
{
    run_result r = run_cli(args);
    if (r.status != 2) TEST_FAIL_("niff %s ...: exit %d, want 2", args[0] ? args[0] : "", r.status);
    CHECK(r.err.size > 0);
    CHECK_EQ_U64(r.out.size, 0);
    run_free(&r);
}

static void test_usage_errors(void)
{
    char arm[512];
    NEED_CLI();
    if (write_example("arm.niff", make_arm, arm, sizeof arm)) return;
    check_usage((const char *const[]){NULL});
    check_usage(ARGS("frobnicate"));
    check_usage(ARGS("--frobnicate"));
    check_usage(ARGS("info"));
    check_usage(ARGS("info", "--xml", arm));
    check_usage(ARGS("dump", "--json"));
    check_usage(ARGS("rewrite", arm));
    check_usage(ARGS("rewrite", arm, "a", "b"));
    run_result r = run_cli(ARGS("info", "--bogus", arm));
    CHECK(contains(
        &r.err,
        "niff info: unknown option '--bogus'\nusage: niff info FILE... [--json] [--lists]\n"));
    run_free(&r);
}

static void test_help_and_version(void)
{
    NEED_CLI();
    run_result r = run_cli(ARGS("--help"));
    CHECK_EQ_INT(r.status, 0);
    CHECK(contains(&r.out, "\n  info "));
    CHECK(contains(&r.out, "\n  dump "));
    CHECK(contains(&r.out, "\n  rewrite "));
    run_free(&r);
    static const char *const commands[3] = {"info", "dump", "rewrite"};
    for (int i = 0; i < 3; i++) {
        char want[64];
        r = run_cli(ARGS(commands[i], "--help"));
        snprintf(want, sizeof want, "usage: niff %s ", commands[i]);
        CHECK_EQ_INT(r.status, 0);
        CHECK(starts_with(&r.out, want));
        run_free(&r);
    }
    r = run_cli(ARGS("--version"));
    char want[128];
    snprintf(want, sizeof want, "(libniff %s)\n", niff_version_string());
    CHECK_EQ_INT(r.status, 0);
    CHECK(starts_with(&r.out, "niff "));
    CHECK(contains(&r.out, want));
    /* the second line lists the optional parts, the library's as niff_features() says */
    snprintf(want, sizeof want, "\nfeatures: png %s, assimp ",
             niff_features() & NIFF_FEATURE_PNG ? "yes" : "no");
    CHECK(contains(&r.out, want));
    snprintf(want, sizeof want, ", meshoptimizer ");
    CHECK(contains(&r.out, want));
    run_free(&r);
}

/* niff help [COMMAND]: the overview, or the command's --help. */
static void test_help_command(void)
{
    NEED_CLI();
    run_result overview = run_cli(ARGS("--help")), r = run_cli(ARGS("help"));
    CHECK_EQ_INT(r.status, 0);
    CHECK(overview.out.size > 200);
    CHECK_STR(r.out.data, overview.out.data);
    CHECK(contains(&r.out, "\n  help       "));
    run_free(&r);
    r = run_cli(ARGS("help", "help"));
    CHECK_STR(r.out.data, overview.out.data);
    run_free(&r);
    run_free(&overview);
    static const char *const commands[4] = {"info", "dump", "rewrite", "pose"};
    for (int i = 0; i < 4; i++) {
        run_result own = run_cli(ARGS(commands[i], "--help"));
        r = run_cli(ARGS("help", commands[i]));
        CHECK_EQ_INT(r.status, 0);
        CHECK(own.out.size > 50);
        CHECK_STR(r.out.data, own.out.data);
        run_free(&r);
        run_free(&own);
    }
    r = run_cli(ARGS("help", "nope"));
    CHECK_EQ_INT(r.status, 2);
    CHECK_STR(r.err.data, "niff help: no command 'nope' (niff help lists them)\n"
                          "usage: niff help [COMMAND]\n");
    CHECK_EQ_U64(r.out.size, 0);
    run_free(&r);
    check_usage(ARGS("help", "info", "dump"));
    r = run_cli(ARGS("frobnicate"));
    CHECK_STR(r.err.data, "niff: unknown command 'frobnicate' (niff help lists them)\n");
    run_free(&r);
}

/* Usage errors that only reading the file reveals: "niff CMD: FILE: ...",
 * the usage line, exit 2, nothing written (docs/cli.md). */
static void test_usage_errors_after_reading(void)
{
    char arm[512], cube[512], obj[512], want[1024];
    NEED_CLI();
    if (write_example("arm.niff", make_arm, arm, sizeof arm) ||
        write_example("cube_niff1.niff", make_cube_niff1, cube, sizeof cube))
        return;
    tmp_path(obj, sizeof obj, "never_written.obj");
    remove(obj);
    run_result r = run_cli(ARGS("pose", arm, "--rotate", "wrist=0,0,90", "-o", obj));
    snprintf(want, sizeof want,
             "niff pose: %s: no node 'wrist'; the nodes are shoulder, elbow, arm_skin (or name "
             "one as obj:I, chain_root:I, joint:I or effector:I)\nusage: niff pose FILE ",
             arm);
    CHECK_EQ_INT(r.status, 2);
    CHECK(starts_with(&r.err, want));
    CHECK_EQ_U64(r.out.size, 0);
    CHECK(access(obj, F_OK) != 0);
    run_free(&r);

    r = run_cli(ARGS("pose", arm, "--envelope", "3", "--json"));
    snprintf(want, sizeof want,
             "niff pose: %s: --envelope 3, but it has 1 envelope (0)\nusage: niff pose FILE ", arm);
    CHECK_EQ_INT(r.status, 2);
    CHECK(starts_with(&r.err, want));
    CHECK_EQ_U64(r.out.size, 0);
    run_free(&r);
    r = run_cli(ARGS("pose", cube, "--envelope", "0", "-o", obj));
    snprintf(want, sizeof want,
             "niff pose: %s: --envelope 0, but it has no envelopes\nusage: niff pose FILE ", cube);
    CHECK_EQ_INT(r.status, 2);
    CHECK(starts_with(&r.err, want));
    CHECK(access(obj, F_OK) != 0);
    run_free(&r);

    /* a malformed override is found before the file is read: no FILE in the message */
    r = run_cli(ARGS("pose", "no_such_file.niff", "--rotate", "elbow=1,2", "--json"));
    CHECK_EQ_INT(r.status, 2);
    CHECK(starts_with(&r.err, "niff pose: 'elbow=1,2': expected three numbers a,b,c\n"));
    run_free(&r);
}

/* ---- rewrite ------------------------------------------------------------------ */

static void check_rewrite(const char *in)
{
    char out[512];
    tmp_path(out, sizeof out, "rewritten.niff");
    remove(out);
    run_result r = run_cli(ARGS("rewrite", in, out));
    test_buf a = slurp(in), b = slurp(out);
    CHECK_EQ_INT(r.status, 0);
    CHECK_EQ_U64(r.out.size + r.err.size, 0);
    CHECK(a.size > 0);
    CHECK_EQ_U64(b.size, a.size);
    if (a.size == b.size && a.size) CHECK_MEM(a.data, b.data, a.size);
    free(a.data);
    free(b.data);
    run_free(&r);
    remove(out);
}

static void test_rewrite(void)
{
    char arm[512], cube[512], real[1024];
    NEED_CLI();
    if (write_example("arm.niff", make_arm, arm, sizeof arm) ||
        write_example("cube_niff1.niff", make_cube_niff1, cube, sizeof cube))
        return;
    check_rewrite(arm);
    check_rewrite(cube);
    snprintf(real, sizeof real, "%s/real/env_animal.niff", NIFF_SHARED_DIR);
    int have_real = access(real, R_OK) == 0;
    if (have_real) check_rewrite(real);
    /* in place */
    test_buf before = slurp(cube);
    run_result r = run_cli(ARGS("rewrite", cube, cube));
    test_buf after = slurp(cube);
    CHECK_EQ_INT(r.status, 0);
    CHECK(before.size == after.size && memcmp(before.data, after.data, after.size) == 0);
    free(before.data);
    free(after.data);
    run_free(&r);
    if (!have_real) SKIP_SHARED("real/env_animal.niff is missing: its rewrite was not tried");
}

/* ---- main ------------------------------------------------------------------------- */

int main(void)
{
    if (make_tmpdir("niff_test_cli") != 0) return 1;
    RUN(test_json_checker);
    RUN(test_info_json);
    RUN(test_info_real_file);
    RUN(test_info_text);
    RUN(test_info_several_files);
    RUN(test_info_deep_tree);
    RUN(test_dump_json);
    RUN(test_dump_text);
    RUN(test_dump_nonfinite);
    RUN(test_truncated);
    RUN(test_missing_file);
    RUN(test_usage_errors);
    RUN(test_help_and_version);
    RUN(test_help_command);
    RUN(test_usage_errors_after_reading);
    RUN(test_rewrite);
    remove_tmpdir();
    return test_summary();
}
