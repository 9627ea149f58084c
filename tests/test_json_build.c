/* niff build (niff_build_json): the JSON of niff dump --json back into the
 * same bytes for every real file of ../shared/real, every example and the
 * files niff import writes from Debian's assimp-testmodels; edits of a
 * dumped real file (a node renamed, a weight changed, a vertex deleted) that
 * build a file which checks clean and shows the edit in info / pose, with one
 * note per derived field; --keep-derived; bad JSON as one line with the JSON
 * pointer and nothing written. The JSON reader (util/json.c) on its own. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <niff/check.h>
#include <niff/json.h>
#include <niff/niff.h>

#include "test.h"
#include "test_util.h"
#include "util/arena.h"
#include "util/json.h"

#define REAL_DIR NIFF_SHARED_DIR "/real"

/* The imported files of .ci/run stage 9. */
static const char *const imported[] = {"glTF2/simple_skin/simple_skin.gltf",
                                       "X/anim_test.x",
                                       "FBX/huesitos.fbx",
                                       "MD5/SimpleCube.md5mesh",
                                       "X/Testwuson.X",
                                       "MDL/MDL (HL1)/man.mdl",
                                       "OBJ/spider.obj",
                                       "glTF2/BoxTextured-glTF/BoxTextured.gltf"};

/* The real files, sorted (*.nif*). */
static int real_files(char names[][256], int max)
{
    DIR *d = opendir(REAL_DIR);
    int n = 0;
    if (!d) return 0;
    for (struct dirent *e; (e = readdir(d)) != NULL && n < max;)
        if (strstr(e->d_name, ".nif")) snprintf(names[n++], 256, "%s", e->d_name);
    closedir(d);
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && strcmp(names[j - 1], names[j]) > 0; j--) {
            char t[256];
            memcpy(t, names[j], 256);
            memcpy(names[j], names[j - 1], 256);
            memcpy(names[j - 1], t, 256);
        }
    return n;
}

/* dump --json `path` into tmpdir/name.json; returns the text (free it). */
static char *dump_json(const char *path, const char *name, char *json_path, size_t cap)
{
    char redirect[700] = ">";
    snprintf(json_path, cap, "%s/%s.json", tmpdir, name);
    append_quoted(redirect, sizeof redirect, json_path);
    run_result r = run_cli_with(ARGS("dump", "--json", path), redirect);
    CHECK_EQ_INT(r.status, 0);
    run_free(&r);
    return read_file(json_path, NULL);
}

/* dump, build, compare: the same bytes and nothing on stderr. */
static void round_trip(const char *path, const char *name)
{
    char json[600], out[600];
    char *text = dump_json(path, name, json, sizeof json);
    CHECK(text != NULL);
    free(text);
    snprintf(out, sizeof out, "%s/%s.built", tmpdir, name);
    run_result r = run_cli(ARGS("build", json, "-o", out));
    CHECK_EQ_INT(r.status, 0);
    CHECK_EQ_U64(r.err.size, 0);
    run_free(&r);
    size_t a_n = 0, b_n = 0;
    void *a = read_file(path, &a_n), *b = read_file(out, &b_n);
    CHECK(a && b);
    CHECK_EQ_U64(b_n, a_n);
    if (a && b && a_n == b_n && memcmp(a, b, a_n) != 0) TEST_FAIL_("%s: built bytes differ", name);
    free(a);
    free(b);
}

static void test_round_trip_real(void)
{
    NEED_CLI();
    char names[64][256];
    int n = real_files(names, 64);
    if (n < 8) SKIP_SHARED("../shared/real is absent");
    for (int i = 0; i < n; i++) {
        char path[600];
        snprintf(path, sizeof path, "%s/%.255s", REAL_DIR, names[i]);
        round_trip(path, names[i]);
    }
}

static void test_round_trip_examples(void)
{
    NEED_CLI();
    round_trip(NIFF_SOURCE_DIR "/examples/arm.niff", "arm.niff");
    round_trip(NIFF_SOURCE_DIR "/examples/arm_bend.niff", "arm_bend.niff");
    round_trip(NIFF_SOURCE_DIR "/examples/cube_niff1.niff", "cube_niff1.niff");
}

static void test_round_trip_imported(void)
{
    NEED_CLI();
    int done = 0;
    for (size_t i = 0; i < sizeof imported / sizeof imported[0]; i++) {
        char src[600], out[600], name[80];
        snprintf(src, sizeof src, "/usr/share/assimp/models/%s", imported[i]);
        if (access(src, R_OK) != 0) continue;
        snprintf(name, sizeof name, "imported_%zu.niff", i);
        tmp_path(out, sizeof out, name);
        run_result r = run_cli(ARGS("import", src, "-o", out));
        int ok = r.status == 0;
        run_free(&r);
        if (!ok) continue; /* a build without the Assimp front end */
        round_trip(out, name);
        done++;
    }
    if (!done) SKIP("no niff import here (no Assimp front end or no assimp-testmodels)");
    CHECK_EQ_INT(done, (int)(sizeof imported / sizeof imported[0]));
}

/* ---- editing a dump: a small JSON writer over the reader's tree ---------------------- */

static void put_string(FILE *fp, const char *s, size_t n)
{
    fputc('"', fp);
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c == '"' || c == '\\')
            fprintf(fp, "\\%c", c);
        else if (c < 0x20)
            fprintf(fp, "\\u%04x", c);
        else
            fputc(c, fp);
    }
    fputc('"', fp);
}

static void put_json(FILE *fp, const niffi_json *v)
{
    switch (v->kind) {
    case NIFFI_JSON_NULL: fputs("null", fp); return;
    case NIFFI_JSON_FALSE: fputs("false", fp); return;
    case NIFFI_JSON_TRUE: fputs("true", fp); return;
    case NIFFI_JSON_NUMBER: fputs(v->str, fp); return;
    case NIFFI_JSON_STRING: put_string(fp, v->str, v->len); return;
    case NIFFI_JSON_ARRAY:
    case NIFFI_JSON_OBJECT: {
        int obj = v->kind == NIFFI_JSON_OBJECT;
        fputc(obj ? '{' : '[', fp);
        for (const niffi_json *c = v->child; c; c = c->next) {
            if (c != v->child) fputc(',', fp);
            if (obj) {
                put_string(fp, c->key, strlen(c->key));
                fputc(':', fp);
            }
            put_json(fp, c);
        }
        fputc(obj ? '}' : ']', fp);
        return;
    }
    }
}

static niffi_json *member(niffi_json *o, const char *key)
{
    return (niffi_json *)niffi_json_get(o, key);
}

static niffi_json *item(niffi_json *a, uint32_t i)
{
    niffi_json *c = a ? a->child : NULL;
    while (c && i--) c = c->next;
    return c;
}

/* Removes item i of array a. */
static void remove_item(niffi_json *a, uint32_t i)
{
    niffi_json **p = &a->child;
    while (*p && i--) p = &(*p)->next;
    if (*p) {
        *p = (*p)->next;
        a->num--;
    }
}

static uint32_t num_u32(const niffi_json *v)
{
    return v && v->kind == NIFFI_JSON_NUMBER ? (uint32_t)strtoul(v->str, NULL, 10) : 0xffffffffu;
}

static int write_json(const char *path, const niffi_json *doc)
{
    FILE *fp = fopen(path, "w");
    if (!fp) return -1;
    put_json(fp, doc);
    return fclose(fp);
}

/* The notes on stderr, one a line, equal `want` (NULL-terminated). */
static void expect_lines(const test_buf *err, const char *const *want)
{
    const char *p = err->data ? err->data : "";
    for (; *want; want++) {
        size_t n = strlen(*want);
        if (strncmp(p, *want, n) != 0 || p[n] != '\n') {
            TEST_FAIL_("expected line '%s', got '%.*s'", *want, (int)strcspn(p, "\n"), p);
            return;
        }
        p += n + 1;
    }
    if (*p) TEST_FAIL_("more lines than expected: '%.*s'", (int)strcspn(p, "\n"), p);
}

/* Which corners of `part` (an array of parts with "positions") differ
 * between two poses, as text (the shortest float: equal text, equal bits):
 * the count, and the first differing part and vertex. */
static uint32_t differing_positions(niffi_json *a, niffi_json *b, uint32_t *first_part,
                                    uint32_t *first_vtx)
{
    uint32_t n = 0;
    CHECK(a && b && a->num == b->num);
    if (!a || !b || a->num != b->num) return 0xffffffffu;
    for (uint32_t p = 0; p < a->num; p++) {
        niffi_json *pa = member(item(a, p), "positions"), *pb = member(item(b, p), "positions");
        CHECK(pa && pb && pa->num == pb->num);
        if (!pa || !pb || pa->num != pb->num) return 0xffffffffu;
        for (uint32_t v = 0; v < pa->num; v++)
            for (uint32_t k = 0; k < 3; k++)
                if (strcmp(item(item(pa, v), k)->str, item(item(pb, v), k)->str) != 0) {
                    if (!n) *first_part = p, *first_vtx = v;
                    n++;
                    break;
                }
    }
    return n;
}

/* kirikobu: the Obj "kirikabu_1" renamed, weight 1 of WeightGroup 0 from
 * 46.6341 to 50: checks with 0 errors, info shows the name, the notes name
 * each size the longer name moved, and pose moves the one corner that
 * weight blends (WeightedPart 0, vertex 1) and nothing else. */
static void test_edit_rename_and_weight(void)
{
    NEED_CLI();
    if (access(REAL_DIR "/kirikobu.niff", R_OK) != 0) SKIP_SHARED("kirikobu.niff is absent");
    char json[600], edited[600], out[600];
    size_t size = 0;
    char *text = dump_json(REAL_DIR "/kirikobu.niff", "kiri", json, sizeof json);
    CHECK(text != NULL);
    if (!text) return;
    size = strlen(text);
    niffi_arena *arena = niffi_arena_new(1u << 30, NULL);
    niff_error err;
    niffi_json *doc = (niffi_json *)niffi_json_parse(text, size, arena, &err);
    CHECK(doc != NULL);
    niffi_json *name = item(member(member(doc, "NameList"), "name"), 3);
    niffi_json *nn = member(name, "node_name");
    CHECK(nn && strcmp(nn->str, "kirikabu_1") == 0);
    nn->str = "stump_of_the_tree";
    nn->len = strlen(nn->str);
    niffi_json *w =
        item(member(item(member(member(doc, "WeightList"), "weight_group"), 0), "weight"), 1);
    CHECK(w && strcmp(w->str, "46.6341") == 0);
    w->str = "50.0";
    tmp_path(edited, sizeof edited, "kiri_edited.json");
    CHECK_EQ_INT(write_json(edited, doc), 0);
    tmp_path(out, sizeof out, "kiri_edited.niff");
    run_result r = run_cli(ARGS("build", edited, "-o", out));
    CHECK_EQ_INT(r.status, 0);
    char l[6][900];
    const char *lines[7];
    const char *fmt[6][2] = {{"/FileHeader/file_size", "81268 in the JSON, 81276 written"},
                             {"/FileHeader/name_list_num_byte", "2084 in the JSON, 2092 written"},
                             {"/NameList/name_list_size", "2084 in the JSON, 2092 written"},
                             {"/NameList/name_num_byte/3", "28 in the JSON, 36 written"},
                             {"/NameList/name/3/name_size", "28 in the JSON, 36 written"},
                             {"/NameList/name/3/_name_pad", "2 in the JSON, 3 written"}};
    for (int i = 0; i < 6; i++) {
        snprintf(l[i], sizeof l[i], "%s: note: %s: %s (recomputed)", edited, fmt[i][0], fmt[i][1]);
        lines[i] = l[i];
    }
    lines[6] = NULL;
    expect_lines(&r.err, lines);
    run_free(&r);
    /* it reads, checks with 0 errors, and holds the edits */
    niff_file *f = niff_read_file(out, NULL, &err);
    CHECK(f != NULL);
    if (f) {
        niff_check_result cr;
        niff_check(f, NULL, &cr);
        CHECK_EQ_U32(cr.error_num, 0);
        niff_diag_list_free(&cr);
        CHECK_STR(f->name_list.name[3].name, "stump_of_the_tree");
        CHECK(f->weight_list.weight_group[0].weight[1] == 50.0f);
        niff_free(f);
    }
    r = run_cli(ARGS("info", out));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.out.data && strstr(r.out.data, "\"stump_of_the_tree\""));
    run_free(&r);
    /* the weight shows in the pose: at frame 10 only that corner moves */
    run_result before = run_cli(ARGS("pose", REAL_DIR "/kirikobu.niff", "--time", "10", "--json"));
    run_result after = run_cli(ARGS("pose", out, "--time", "10", "--json"));
    CHECK_EQ_INT(before.status, 0);
    CHECK_EQ_INT(after.status, 0);
    niffi_json *pb = before.out.data ? (niffi_json *)niffi_json_parse(before.out.data,
                                                                      before.out.size, arena, &err)
                                     : NULL;
    niffi_json *pa =
        after.out.data ? (niffi_json *)niffi_json_parse(after.out.data, after.out.size, arena, &err)
                       : NULL;
    CHECK(pb && pa);
    if (pb && pa) {
        niffi_json *eb = item(member(pb, "envelopes"), 0), *ea = item(member(pa, "envelopes"), 0);
        uint32_t part = 0xffffffffu, vtx = 0xffffffffu;
        CHECK_EQ_U32(differing_positions(member(eb, "weighted_parts"), member(ea, "weighted_parts"),
                                         &part, &vtx),
                     1);
        CHECK_EQ_U32(part, 0);
        CHECK_EQ_U32(vtx, 1);
        CHECK_EQ_U32(differing_positions(member(eb, "full_weighted_parts"),
                                         member(ea, "full_weighted_parts"), &part, &vtx),
                     0);
    }
    run_free(&before);
    run_free(&after);
    niffi_arena_free(arena);
    free(text);
}

/* cube.niff: the triangles of TriGroup 0 that use its VtxGroup's last
 * vertex deleted, then that vertex, which nothing needs any more: the
 * counts, this_tri_index and sizes follow with a note each, the file checks
 * with 0 errors, and info / pose show one vertex and those triangles fewer. */
static void test_edit_delete_vertex(void)
{
    NEED_CLI();
    if (access(REAL_DIR "/cube.niff", R_OK) != 0) SKIP_SHARED("cube.niff is absent");
    char json[600], edited[600], out[600];
    char *text = dump_json(REAL_DIR "/cube.niff", "cube", json, sizeof json);
    CHECK(text != NULL);
    if (!text) return;
    niffi_arena *arena = niffi_arena_new(1u << 30, NULL);
    niff_error err;
    niffi_json *doc = (niffi_json *)niffi_json_parse(text, strlen(text), arena, &err);
    CHECK(doc != NULL);
    niffi_json *tg = item(member(member(doc, "TriList"), "tri_group"), 0);
    uint32_t g = num_u32(item(member(tg, "vtx_group_index"), 0));
    niffi_json *vg = item(member(member(doc, "VtxList"), "vtx_group"), g);
    niffi_json *vtx = member(vg, "vtx");
    CHECK(vtx != NULL);
    if (!vtx) return;
    uint32_t last = vtx->num - 1, vtx_before = vtx->num;
    niffi_json *tris = member(tg, "tri");
    uint32_t tri_before = tris->num, removed = 0;
    uint32_t new_index[64]; /* old Tri index -> new one, or 0xffffffff when deleted */
    CHECK(tri_before <= 64);
    if (tri_before > 64) return;
    for (uint32_t i = 0, old = 0; old < tri_before; old++) {
        niffi_json *t = item(tris, i);
        if (num_u32(member(t, "vtx_index0")) == last || num_u32(member(t, "vtx_index1")) == last ||
            num_u32(member(t, "vtx_index2")) == last) {
            remove_item(tris, i);
            new_index[old] = 0xffffffffu;
            removed++;
        } else {
            new_index[old] = i++;
        }
    }
    CHECK(removed > 0 && removed < tri_before);
    remove_item(vtx, last);
    /* the Parts of TriGroup 0 lose the deleted Tris and renumber the others */
    static char numbers[64][12];
    for (uint32_t i = 0; i < 64; i++) snprintf(numbers[i], sizeof numbers[i], "%u", i);
    niffi_json *parts = member(member(doc, "PartList"), "part");
    for (uint32_t k = 0; parts && k < parts->num; k++) {
        niffi_json *part = item(parts, k);
        if (num_u32(member(part, "tri_group_index")) != 0) continue;
        niffi_json *ti = member(part, "tri_index");
        for (uint32_t i = 0; ti && i < ti->num;) {
            niffi_json *x = item(ti, i);
            uint32_t old = num_u32(x);
            if (old >= tri_before || new_index[old] == 0xffffffffu) {
                remove_item(ti, i);
                continue;
            }
            x->str = numbers[new_index[old]];
            x->len = strlen(x->str);
            i++;
        }
    }
    tmp_path(edited, sizeof edited, "cube_edited.json");
    CHECK_EQ_INT(write_json(edited, doc), 0);
    tmp_path(out, sizeof out, "cube_edited.niff");
    run_result r = run_cli(ARGS("build", edited, "-o", out));
    CHECK_EQ_INT(r.status, 0);
    /* every note is a derived field, recomputed */
    CHECK(r.err.data &&
          strstr(r.err.data, "/VtxList/vtx_group/0/vtx_num: 8 in the JSON, 7 written"));
    CHECK(r.err.data && strstr(r.err.data, "/TriList/tri_group/0/tri_num: 12 in the JSON"));
    for (const char *p = r.err.data ? r.err.data : ""; *p; p = strchr(p, '\n') + 1) {
        if (!strstr(p, ": note: ") || strstr(p, "(recomputed)") > strchr(p, '\n')) {
            TEST_FAIL_("not a note of a recomputed field: %.*s", (int)strcspn(p, "\n"), p);
            break;
        }
    }
    run_free(&r);
    niff_file *f = niff_read_file(out, NULL, &err);
    CHECK(f != NULL);
    if (f) {
        niff_check_result cr;
        niff_check(f, NULL, &cr);
        CHECK_EQ_U32(cr.error_num, 0);
        niff_diag_list_free(&cr);
        CHECK_EQ_U32(f->vtx_list.vtx_group[g].vtx_num, vtx_before - 1);
        CHECK_EQ_U32(f->tri_list.tri_group[0].tri_num, tri_before - removed);
        for (uint32_t i = 0; i < f->tri_list.tri_group[0].tri_num; i++)
            CHECK_EQ_U32(f->tri_list.tri_group[0].tri[i].this_tri_index, i);
        niff_free(f);
    }
    /* pose: the OBJ has one 'v' line fewer than the original's */
    char obj_a[600], obj_b[600];
    tmp_path(obj_a, sizeof obj_a, "cube_a.obj");
    tmp_path(obj_b, sizeof obj_b, "cube_b.obj");
    run_result pa = run_cli(ARGS("pose", REAL_DIR "/cube.niff", "-o", obj_a));
    run_result pb = run_cli(ARGS("pose", out, "-o", obj_b));
    CHECK_EQ_INT(pa.status, 0);
    CHECK_EQ_INT(pb.status, 0);
    run_free(&pa);
    run_free(&pb);
    char *a = read_file(obj_a, NULL), *b = read_file(obj_b, NULL);
    int va = 0, vb = 0, fa = 0, fb = 0;
    for (const char *p = a; p && *p; p = strchr(p, '\n') ? strchr(p, '\n') + 1 : p + strlen(p))
        va += strncmp(p, "v ", 2) == 0, fa += strncmp(p, "f ", 2) == 0;
    for (const char *p = b; p && *p; p = strchr(p, '\n') ? strchr(p, '\n') + 1 : p + strlen(p))
        vb += strncmp(p, "v ", 2) == 0, fb += strncmp(p, "f ", 2) == 0;
    CHECK_EQ_INT(vb, va - 1);
    CHECK_EQ_INT(fb, fa - (int)removed);
    free(a);
    free(b);
    niffi_arena_free(arena);
    free(text);
}

/* --keep-derived writes a changed count as given; without it, recomputed. */
static void test_keep_derived(void)
{
    NEED_CLI();
    char json[600], edited[600], out[600];
    char *text = dump_json(NIFF_SOURCE_DIR "/examples/arm.niff", "arm", json, sizeof json);
    CHECK(text != NULL);
    if (!text) return;
    char *p = strstr(text, "\"this_obj_index\":1,");
    CHECK(p != NULL);
    if (!p) return;
    p[strlen("\"this_obj_index\":")] = '7';
    tmp_path(edited, sizeof edited, "arm_keep.json");
    FILE *fp = fopen(edited, "w");
    CHECK(fp && fputs(text, fp) >= 0);
    if (fp) fclose(fp);
    tmp_path(out, sizeof out, "arm_keep.niff");
    run_result r = run_cli(ARGS("build", edited, "-o", out, "--keep-derived"));
    CHECK_EQ_INT(r.status, 0);
    char want[700];
    snprintf(want, sizeof want,
             "%s: note: /ObjList/obj/1/this_obj_index: 7 kept as given (the data needs 1)", edited);
    expect_lines(&r.err, ARGS(want));
    run_free(&r);
    niff_error err;
    niff_file *f = niff_read_file(out, NULL, &err);
    CHECK(f != NULL);
    if (f) {
        CHECK_EQ_U32(f->obj_list.obj[1].this_obj_index, 7);
        niff_check_result cr;
        niff_check(f, NULL, &cr);
        const niff_error *e = niff_check_first_error(&cr);
        CHECK(e && e->code == NIFF_E_THIS_INDEX);
        niff_diag_list_free(&cr);
        niff_free(f);
    }
    /* without --keep-derived: recomputed, and the bytes are the example's */
    r = run_cli(ARGS("build", edited, "-o", out));
    CHECK_EQ_INT(r.status, 0);
    snprintf(want, sizeof want,
             "%s: note: /ObjList/obj/1/this_obj_index: 7 in the JSON, 1 written (recomputed)",
             edited);
    expect_lines(&r.err, ARGS(want));
    run_free(&r);
    size_t a_n, b_n;
    void *a = read_file(NIFF_SOURCE_DIR "/examples/arm.niff", &a_n), *b = read_file(out, &b_n);
    CHECK(a && b && a_n == b_n && memcmp(a, b, a_n) == 0);
    free(a);
    free(b);
    free(text);
}

/* Bad values: exit 1, one line with the JSON pointer, nothing written. */
static void bad_json(const char *text, const char *want_line)
{
    char in[600], out[600], want[900];
    tmp_path(in, sizeof in, "bad.json");
    tmp_path(out, sizeof out, "bad.niff");
    remove(out);
    FILE *fp = fopen(in, "w");
    CHECK(fp && fputs(text, fp) >= 0);
    if (fp) fclose(fp);
    run_result r = run_cli(ARGS("build", in, "-o", out));
    CHECK_EQ_INT(r.status, 1);
    snprintf(want, sizeof want, "%s%s", in, want_line);
    expect_lines(&r.err, ARGS(want));
    run_free(&r);
    CHECK(access(out, F_OK) != 0);
}

/* text with the first `from` replaced by `to` (free it). */
static char *replace(const char *text, const char *from, const char *to)
{
    const char *p = strstr(text, from);
    CHECK(p != NULL);
    if (!p) return NULL;
    size_t n = strlen(text) - strlen(from) + strlen(to);
    char *s = malloc(n + 1);
    size_t at = (size_t)(p - text);
    memcpy(s, text, at);
    memcpy(s + at, to, strlen(to));
    strcpy(s + at + strlen(to), p + strlen(from));
    return s;
}

static void test_bad_json(void)
{
    NEED_CLI();
    char json[600];
    char *text = dump_json(NIFF_SOURCE_DIR "/examples/arm.niff", "arm", json, sizeof json);
    CHECK(text != NULL);
    if (!text) return;
    static const struct {
        const char *from, *to, *line;
    } cases[] = {
        {"\"x_coordinate\":", "\"x_coordinate\":\"a\",\"_x\":",
         ": error E1003 /VtxList/vtx_group/0/vtx/0/_x: \"_x\" is no field of a NIFF 2.0 Vtx"},
        {"\"z_coordinate\":", "\"z_coordinate\":true,\"_\":",
         ": error E1003 /VtxList/vtx_group/0/vtx/0/_: \"_\" is no field of a NIFF 2.0 Vtx"},
        {"\"vtx_num\":", "\"vtx_num\":-",
         ": error E1002 /VtxList/vtx_group/0/vtx_num: expected an integer 0..4294967295, got -8"},
        {"\"vtx_num\":8,", "\"vtx_num\":4294967296,",
         ": error E1002 /VtxList/vtx_group/0/vtx_num: expected an integer 0..4294967295, got "
         "4294967296"},
        {"\"obj_tag\":131328", "\"obj_tag\":131329",
         ": error E1002 /ObjList/obj/0/obj_tag: 131329, but a Obj's tag is 131328 (0x00020100)"},
        {"\"weight_num\":", "\"weight_nun\":",
         ": error E1003 /WeightList/weight_group/0/weight_nun: \"weight_nun\" is no field of a "
         "NIFF 2.0 WeightGroup"},
        {"{\"_file\"", "{}{\"_file\"",
         ":0x000002: error E1001: line 1, column 3: text after the JSON value"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char *s = replace(text, cases[i].from, cases[i].to);
        if (s) bad_json(s, cases[i].line);
        free(s);
    }
    free(text);
}

/* The first key of each type-mismatch: a float given as a string. */
static void test_bad_value_pointer(void)
{
    NEED_CLI();
    char json[600];
    char *text = dump_json(NIFF_SOURCE_DIR "/examples/arm.niff", "arm", json, sizeof json);
    CHECK(text != NULL);
    if (!text) return;
    /* the 4th vertex's x */
    const char *p = text;
    for (int i = 0; i < 4 && p; i++) p = strstr(p + 1, "\"x_coordinate\":");
    CHECK(p != NULL);
    if (!p) return;
    size_t at = (size_t)(p - text) + strlen("\"x_coordinate\":");
    size_t end = at + strcspn(text + at, ",}");
    char *s = malloc(strlen(text) + 8);
    memcpy(s, text, at);
    strcpy(s + at, "\"1.5\"");
    strcat(s, text + end);
    bad_json(s, ": error E1002 /VtxList/vtx_group/0/vtx/3/x_coordinate: expected a number (a "
                "float), got \"1.5\"");
    free(s);
    free(text);
}

/* ---- the JSON reader ------------------------------------------------------------------ */

static void parse_fails(const char *text, const char *message)
{
    niffi_arena *a = niffi_arena_new(1u << 20, NULL);
    niff_error err;
    CHECK(niffi_json_parse(text, strlen(text), a, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_JSON_SYNTAX);
    CHECK_STR(err.message, message);
    niffi_arena_free(a);
}

static void test_reader(void)
{
    niffi_arena *a = niffi_arena_new(1u << 20, NULL);
    niff_error err;
    const char *text = " {\"a\" : [1, -0.0, 1e+20, \"\\u00e9\\ud83d\\ude00\\n\"], \"b\":{}} ";
    const niffi_json *v = niffi_json_parse(text, strlen(text), a, &err);
    CHECK(v && v->kind == NIFFI_JSON_OBJECT && v->num == 2);
    const niffi_json *arr = niffi_json_get(v, "a");
    CHECK(arr && arr->num == 4);
    if (arr && arr->num == 4) {
        CHECK_STR(arr->child->str, "1");
        CHECK_STR(arr->child->next->str, "-0.0");
        CHECK_STR(arr->child->next->next->str, "1e+20");
        const niffi_json *s = arr->child->next->next->next;
        CHECK_EQ_U64(s->len, 2 + 4 + 1);
        CHECK(memcmp(s->str, "\xc3\xa9\xf0\x9f\x98\x80\n", 7) == 0);
    }
    niffi_arena_free(a);
    parse_fails("", "line 1, column 1: the text ends where a value is expected");
    parse_fails("[1,]", "line 1, column 4: a value expected");
    parse_fails("{\"a\" 1}", "line 1, column 6: ':' expected after a member name");
    parse_fails("[01]", "line 1, column 3: ',' or ']' expected");
    parse_fails("\n [1.]", "line 2, column 3: a number without digits after its '.'");
    parse_fails("\"\\ud800\"", "line 1, column 2: a high surrogate without its low one");
    parse_fails("\"\t\"", "line 1, column 2: a control character inside a string");
    parse_fails("\"\xc3\"", "line 1, column 2: a string that is not valid UTF-8");
    char deep[200];
    memset(deep, '[', 100);
    deep[100] = 0;
    parse_fails(deep, "line 1, column 66: nested too deeply");
}

int main(void)
{
    if (make_tmpdir("niff_json_build") != 0) return 1;
    RUN(test_reader);
    RUN(test_round_trip_real);
    RUN(test_round_trip_examples);
    RUN(test_round_trip_imported);
    RUN(test_edit_rename_and_weight);
    RUN(test_edit_delete_vertex);
    RUN(test_keep_derived);
    RUN(test_bad_json);
    RUN(test_bad_value_pointer);
    remove_tmpdir();
    return test_summary();
}
