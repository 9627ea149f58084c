/* docs/niff-dump.schema.json, the JSON Schema of niff dump --json: made here
 * from the layout tables of src/format/schema.c (so it cannot drift from the
 * dump, which walks the same tables), compared with the file in docs/, and
 * checked by a real validator (Debian's python3-jsonschema) against the dumps
 * of every real file, both examples and a damaged dump that must fail.
 *
 * NIFF_UPDATE_SCHEMA=1 ./test_dump_schema writes the file instead. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "format/schema.h"
#include "test.h"
#include "test_util.h"

#define REAL_DIR    NIFF_SHARED_DIR "/real"
#define SCHEMA_PATH NIFF_SOURCE_DIR "/docs/niff-dump.schema.json"

/* ---- the schema from the tables -------------------------------------------------------- */

#define MAX_TYPES 96

typedef struct gen {
    const niffi_type *type[MAX_TYPES];
    char name[MAX_TYPES][40];
    int n;
    FILE *fp;
} gen;

static int type_id(gen *g, const niffi_type *t);

static void add_types_of(gen *g, const niffi_type *t)
{
    for (const niffi_field *f = t->fields; f->kind != NIFFI_END; f++) {
        if (f->type) type_id(g, f->type);
        for (const niffi_variant *v = f->variants; v && v->type; v++) type_id(g, v->type);
    }
}

/* The index of t in the table, added (with the types it holds) if new. */
static int type_id(gen *g, const niffi_type *t)
{
    int same = 0;
    for (int i = 0; i < g->n; i++) {
        if (g->type[i] == t) return i;
        if (strcmp(g->type[i]->name, t->name) == 0) same++;
    }
    if (g->n == MAX_TYPES) return 0;
    int id = g->n++;
    g->type[id] = t;
    if (same)
        snprintf(g->name[id], sizeof g->name[id], "%s_%d", t->name, same + 1);
    else
        snprintf(g->name[id], sizeof g->name[id], "%s", t->name);
    add_types_of(g, t);
    return id;
}

static void ref(gen *g, const niffi_type *t)
{
    fprintf(g->fp, "{\"$ref\": \"#/$defs/%s\"}", g->name[type_id(g, t)]);
}

/* One property "name": schema, with its comma. */
static void prop_begin(gen *g, int *first, const char *name)
{
    fprintf(g->fp, "%s\n        \"%s\": ", *first ? "" : ",", name);
    *first = 0;
}

static void words(gen *g, const char *item, uint32_t exactly)
{
    if (exactly)
        fprintf(g->fp, "{\"type\": \"array\", \"items\": %s, \"minItems\": %u, \"maxItems\": %u}",
                item, (unsigned)exactly, (unsigned)exactly);
    else
        fprintf(g->fp, "{\"type\": \"array\", \"items\": %s}", item);
}

#define U32  "{\"$ref\": \"#/$defs/u32\"}"
#define F32  "{\"$ref\": \"#/$defs/f32\"}"
#define HEX  "{\"$ref\": \"#/$defs/hex\"}"
#define NAME "{\"type\": \"string\"}"

static void field_schema(gen *g, const niffi_field *f)
{
    switch (f->kind) {
    case NIFFI_TAG: fprintf(g->fp, "{\"const\": %u}", (unsigned)f->arg); return;
    case NIFFI_VTAG:
    case NIFFI_U32:
    case NIFFI_SIZE:
    case NIFFI_HSIZE:
    case NIFFI_NEBSIZE:
    case NIFFI_UEBSIZE: fputs(U32, g->fp); return;
    case NIFFI_F32: fputs(F32, g->fp); return;
    case NIFFI_ARR_U32:
    case NIFFI_REST_WORDS:
    case NIFFI_SIZEARR: words(g, U32, 0); return;
    case NIFFI_INLINE_U32: words(g, U32, f->arg); return;
    case NIFFI_ARR_F32: words(g, F32, 0); return;
    case NIFFI_RAW_ELEMS: words(g, HEX, 0); return;
    case NIFFI_NEB_END:
    case NIFFI_UEB:
    case NIFFI_REST_BYTES: fputs(HEX, g->fp); return;
    case NIFFI_NAME: fputs(NAME, g->fp); return;
    case NIFFI_RECS:
    case NIFFI_ELEMS:
    case NIFFI_INLINE_RECS:
        fputs("{\"type\": \"array\", \"items\": ", g->fp);
        ref(g, f->type);
        if (f->kind == NIFFI_INLINE_RECS)
            fprintf(g->fp, ", \"minItems\": %u, \"maxItems\": %u", (unsigned)f->arg,
                    (unsigned)f->arg);
        fputs("}", g->fp);
        return;
    case NIFFI_VARIANT:
        fputs("{\"type\": \"array\", \"items\": {\"anyOf\": [", g->fp);
        for (const niffi_variant *v = f->variants; v->type; v++) {
            int dup = 0; /* several tags share a type */
            for (const niffi_variant *w = f->variants; w < v; w++) dup |= w->type == v->type;
            if (dup) continue;
            if (v != f->variants) fputs(", ", g->fp);
            ref(g, v->type);
        }
        fputs("]}}", g->fp);
        return;
    case NIFFI_TEXAREA: fputs("{\"$ref\": \"#/$defs/TexDataArea\"}", g->fp); return;
    case NIFFI_REFAREA:
    case NIFFI_NEB:
    case NIFFI_END: return;
    }
}

/* A structure: its fields as properties; all are required except the
 * NIFF 2.0 fields of the NEB (absent in a NIFF 1.0 file) and the KEY form's
 * reference-area members. */
static void type_schema(gen *g, int id)
{
    const niffi_type *t = g->type[id];
    FILE *fp = g->fp;
    fprintf(fp, "    \"%s\": {\n      \"type\": \"object\",\n      \"properties\": {", g->name[id]);
    int first = 1;
    prop_begin(g, &first, "_type");
    fprintf(fp, "{\"const\": \"%s\"}", t->name);
    prop_begin(g, &first, "_offset");
    fputs(U32, fp);
    prop_begin(g, &first, "_nonfinite");
    fputs("{\"$ref\": \"#/$defs/nonfinite\"}", fp);
    for (const niffi_field *f = t->fields; f->kind != NIFFI_END; f++) {
        char name[80];
        if (f->kind == NIFFI_NEB) continue;
        if (f->kind == NIFFI_REFAREA) {
            static const char *const suffix[] = {"_anim_key_num", "_anim_key", "_group_index"};
            for (int k = 0; k < 3; k++) {
                snprintf(name, sizeof name, "%s%s", f->name, suffix[k]);
                prop_begin(g, &first, name);
                if (k == 0)
                    fputs(U32, fp);
                else
                    words(g, U32, 0);
            }
            continue;
        }
        prop_begin(g, &first, f->name);
        field_schema(g, f);
        if (f->kind == NIFFI_NAME) {
            prop_begin(g, &first, t == &niffi_t_external_name ? "_external_name_pad" : "_name_pad");
            fputs(U32, fp);
        }
    }
    fputs("\n      },\n      \"required\": [\"_type\", \"_offset\"", fp);
    int in_neb = 0;
    for (const niffi_field *f = t->fields; f->kind != NIFFI_END; f++) {
        if (f->kind == NIFFI_NEB) in_neb = 1;
        if (f->kind == NIFFI_NEB_END) in_neb = 0;
        if (in_neb || f->kind == NIFFI_NEB) continue;
        if (f->kind == NIFFI_REFAREA)
            fprintf(fp, ", \"%s_group_index\"", f->name);
        else
            fprintf(fp, ", \"%s\"", f->name);
        if (f->kind == NIFFI_NAME)
            fprintf(fp, ", \"%s\"",
                    t == &niffi_t_external_name ? "_external_name_pad" : "_name_pad");
    }
    fputs("],\n      \"additionalProperties\": false\n    }", fp);
}

/* The TexDataArea: static (one word per tile field) or animated (counts and arrays). */
static const char tex_area[] =
    "    \"TexDataArea\": {\n"
    "      \"type\": \"object\",\n"
    "      \"properties\": {\n"
    "        \"_type\": {\"const\": \"TexDataArea\"},\n"
    "        \"_offset\": " U32 ",\n"
    "        \"tex_img_width\": " U32 ",\n"
    "        \"tex_img_height\": " U32 ",\n"
    "        \"tex_tile_width\": {\"anyOf\": [" U32 ", {\"type\": \"array\", \"items\": " U32
    "}]},\n"
    "        \"tex_tile_height\": {\"anyOf\": [" U32 ", {\"type\": \"array\", \"items\": " U32
    "}]},\n"
    "        \"tex_offset_x\": " U32 ",\n"
    "        \"tex_offset_y\": " U32 ",\n"
    "        \"tex_img_index\": " U32 ",\n"
    "        \"tex_tile_scale_num\": " U32 ",\n"
    "        \"tex_tile_offset_num\": " U32 ",\n"
    "        \"tex_tile_img_num\": " U32 ",\n"
    "        \"tex_tile_scale_key\": {\"type\": \"array\", \"items\": " U32 "},\n"
    "        \"tex_tile_offset_key\": {\"type\": \"array\", \"items\": " U32 "},\n"
    "        \"tex_tile_offset_x\": {\"type\": \"array\", \"items\": " U32 "},\n"
    "        \"tex_tile_offset_y\": {\"type\": \"array\", \"items\": " U32 "},\n"
    "        \"tex_tile_img_key\": {\"type\": \"array\", \"items\": " U32 "},\n"
    "        \"tex_tile_img_index\": {\"type\": \"array\", \"items\": " U32 "}\n"
    "      },\n"
    "      \"required\": [\"_type\", \"_offset\", \"tex_img_width\", \"tex_img_height\", "
    "\"tex_tile_width\", \"tex_tile_height\"],\n"
    "      \"additionalProperties\": false\n"
    "    }";

static void write_schema(FILE *fp)
{
    gen g;
    memset(&g, 0, sizeof g);
    g.fp = fp;
    type_id(&g, &niffi_t_file_header);
    for (int i = 0; i < NIFF_LIST_COUNT; i++) type_id(&g, niffi_lists[i].type);
    fputs("{\n"
          "  \"$schema\": \"https://json-schema.org/draft/2020-12/schema\",\n"
          "  \"$id\": \"https://github.com/niff/niff/docs/niff-dump.schema.json\",\n"
          "  \"title\": \"niff dump --json: one NIFF 1.0 / 2.0 file\",\n"
          "  \"description\": \"Made by tests/test_dump_schema.c from the layout tables of "
          "src/format/schema.c; docs/cli.md describes the JSON. One line of niff dump --json: "
          "a dumped file, or a file that could not be read.\",\n"
          "  \"oneOf\": [\n"
          "    {\n"
          "      \"type\": \"object\",\n"
          "      \"properties\": {\n"
          "        \"_file\": {\"type\": \"string\"},\n"
          "        \"FileHeader\": {\"$ref\": \"#/$defs/FileHeader\"}",
          fp);
    for (int i = 0; i < NIFF_LIST_COUNT; i++)
        fprintf(fp, ",\n        \"%s\": {\"$ref\": \"#/$defs/%s\"}", niffi_lists[i].name,
                g.name[type_id(&g, niffi_lists[i].type)]);
    fputs("\n      },\n"
          "      \"required\": [\"_file\", \"FileHeader\"],\n"
          "      \"additionalProperties\": false\n"
          "    },\n"
          "    {\n"
          "      \"type\": \"object\",\n"
          "      \"properties\": {\n"
          "        \"_file\": {\"type\": \"string\"},\n"
          "        \"_error\": {\n"
          "          \"type\": \"object\",\n"
          "          \"properties\": {\n"
          "            \"code\": {\"type\": \"string\", \"pattern\": \"^[EW][0-9]{4}$\"},\n"
          "            \"offset\": {\"anyOf\": [" U32 ", {\"type\": \"null\"}]},\n"
          "            \"path\": {\"type\": \"string\"},\n"
          "            \"message\": {\"type\": \"string\"}\n"
          "          },\n"
          "          \"required\": [\"code\", \"offset\", \"path\", \"message\"],\n"
          "          \"additionalProperties\": false\n"
          "        }\n"
          "      },\n"
          "      \"required\": [\"_file\", \"_error\"],\n"
          "      \"additionalProperties\": false\n"
          "    }\n"
          "  ],\n"
          "  \"$defs\": {\n"
          "    \"u32\": {\"type\": \"integer\", \"minimum\": 0, \"maximum\": 4294967295},\n"
          "    \"f32\": {\"description\": \"a float32; null when it is not finite (its bits are "
          "in the structure's _nonfinite)\", \"type\": [\"number\", \"null\"]},\n"
          "    \"hex\": {\"type\": \"string\", \"pattern\": \"^([0-9a-f]{2})*$\"},\n"
          "    \"nonfinite\": {\"type\": \"object\", \"additionalProperties\": " U32 "},\n",
          fp);
    fputs(tex_area, fp);
    for (int i = 0; i < g.n; i++) {
        fputs(",\n", fp);
        type_schema(&g, i);
    }
    fputs("\n  }\n}\n", fp);
}

static char *schema_text(size_t *size)
{
    char *buf = NULL;
    FILE *fp = open_memstream(&buf, size);
    if (!fp) return NULL;
    write_schema(fp);
    fclose(fp);
    return buf;
}

static void test_schema_current(void)
{
    size_t n = 0, have_n = 0;
    char *text = schema_text(&n);
    CHECK(text != NULL);
    const char *update = getenv("NIFF_UPDATE_SCHEMA");
    if (update && strcmp(update, "1") == 0) {
        FILE *fp = fopen(SCHEMA_PATH, "w");
        CHECK(fp && fwrite(text, 1, n, fp) == n);
        if (fp) fclose(fp);
    }
    char *have = read_file(SCHEMA_PATH, &have_n);
    CHECK(have != NULL);
    if (have && text && (have_n != n || memcmp(have, text, n) != 0))
        TEST_FAIL_("docs/niff-dump.schema.json is not what the tables give: "
                   "run NIFF_UPDATE_SCHEMA=1 build/test_dump_schema");
    free(have);
    free(text);
}

/* ---- a real validator over real dumps ----------------------------------------------- */

/* The python3 that has jsonschema: the one on PATH, or Debian's own (python3-jsonschema
 * installs for /usr/bin/python3, which a pyenv or venv on PATH hides). */
static const char *python = "python3";

/* 0 when a python3 with jsonschema is there (and `python` names it). */
static int have_validator(void)
{
    static const char *const candidates[] = {"python3", "/usr/bin/python3"};
    for (size_t i = 0; i < sizeof candidates / sizeof candidates[0]; i++) {
        char cmd[128];
        snprintf(cmd, sizeof cmd, "%s -c 'import jsonschema' >/dev/null 2>&1", candidates[i]);
        if (system(cmd) == 0) {
            python = candidates[i];
            return 0;
        }
    }
    return -1;
}

/* Validates each JSON file against the schema; returns the validator's exit
 * status (0: all valid), its report in tmpdir/validate.txt. */
static int validate(const char *const *files, int n)
{
    char cmd[16384];
    snprintf(cmd, sizeof cmd,
             "%s -c 'import json, sys, jsonschema\n"
             "s = json.load(open(sys.argv[1]))\n"
             "jsonschema.Draft202012Validator.check_schema(s)\n"
             "v = jsonschema.Draft202012Validator(s)\n"
             "bad = 0\n"
             "for p in sys.argv[2:]:\n"
             "    errors = list(v.iter_errors(json.load(open(p))))\n"
             "    if errors:\n"
             "        e = jsonschema.exceptions.best_match(errors)\n"
             "        print(p, list(e.absolute_path)[:8], e.message[:200]); bad = 1\n"
             "sys.exit(bad)'",
             python);
    append_quoted(cmd, sizeof cmd, SCHEMA_PATH);
    for (int i = 0; i < n; i++) append_quoted(cmd, sizeof cmd, files[i]);
    char out[600];
    tmp_path(out, sizeof out, "validate.txt");
    strncat(cmd, " >", sizeof cmd - strlen(cmd) - 1);
    append_quoted(cmd, sizeof cmd, out);
    strncat(cmd, " 2>&1", sizeof cmd - strlen(cmd) - 1);
    int rc = system(cmd);
    return rc != -1 && WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

static void dump_to(const char *path, const char *json)
{
    char redirect[700] = ">";
    append_quoted(redirect, sizeof redirect, json);
    run_result r = run_cli_with(ARGS("dump", "--json", path), redirect);
    CHECK_EQ_INT(r.status, 0);
    run_free(&r);
}

static void test_dumps_valid(void)
{
    NEED_CLI();
    if (have_validator() != 0) {
        if (test_require_shared())
            TEST_FAIL_("python3-jsonschema is missing (.ci/run stage 1 installs it)");
        SKIP("no python3 with jsonschema");
    }
    static char json[40][600];
    const char *files[40];
    int n = 0;
    DIR *d = opendir(REAL_DIR);
    for (struct dirent *e; d && (e = readdir(d)) != NULL && n < 36;) {
        if (!strstr(e->d_name, ".nif")) continue;
        char path[600];
        snprintf(path, sizeof path, "%s/%s", REAL_DIR, e->d_name);
        snprintf(json[n], sizeof json[n], "%s/real_%d.json", tmpdir, n);
        dump_to(path, json[n]);
        files[n] = json[n];
        n++;
    }
    if (d) closedir(d);
    int real = n;
    snprintf(json[n], sizeof json[n], "%s/arm.json", tmpdir);
    dump_to(NIFF_SOURCE_DIR "/examples/arm.niff", json[n]);
    files[n] = json[n];
    n++;
    snprintf(json[n], sizeof json[n], "%s/cube1.json", tmpdir);
    dump_to(NIFF_SOURCE_DIR "/examples/cube_niff1.niff", json[n]);
    files[n] = json[n];
    n++;
    int rc = validate(files, n);
    if (rc != 0) {
        char out[600];
        tmp_path(out, sizeof out, "validate.txt");
        char *report = read_file(out, NULL);
        TEST_FAIL_("the validator says (%d): %.2000s", rc, report ? report : "");
        free(report);
    }
    if (real < 8) SKIP_SHARED("../shared/real is absent");
}

/* The validator is no rubber stamp: a dump with a word out of range, an
 * unknown member, a string for a float, a missing field each fail. */
static void test_invalid_dumps_fail(void)
{
    NEED_CLI();
    if (have_validator() != 0) {
        if (test_require_shared())
            TEST_FAIL_("python3-jsonschema is missing (.ci/run stage 1 installs it)");
        SKIP("no python3 with jsonschema");
    }
    char json[600];
    tmp_path(json, sizeof json, "arm.json");
    dump_to(NIFF_SOURCE_DIR "/examples/arm.niff", json);
    char *text = read_file(json, NULL);
    CHECK(text != NULL);
    if (!text) return;
    static const struct {
        const char *from, *to, *want;
    } cases[] = {{"\"vtx_num\":8", "\"vtx_num\":4294967296", "4294967296 is greater than"},
                 {"\"x_coordinate\":", "\"x_coordinate\":\"0\",\"_x\":", "'0' is not of type"},
                 {"\"obj_tag\":131328,", "", "'obj_tag' is a required property"},
                 {"\"scene_cfg\":", "\"scene_cfg\":0,\"scene_cgf\":", "Additional properties"}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const char *p = strstr(text, cases[i].from);
        CHECK(p != NULL);
        if (!p) continue;
        char path[600];
        snprintf(path, sizeof path, "%s/bad_%zu.json", tmpdir, i);
        FILE *fp = fopen(path, "w");
        if (!fp) continue;
        fwrite(text, 1, (size_t)(p - text), fp);
        fputs(cases[i].to, fp);
        fputs(p + strlen(cases[i].from), fp);
        fclose(fp);
        const char *one[] = {path};
        CHECK_EQ_INT(validate(one, 1), 1);
        char out[600];
        tmp_path(out, sizeof out, "validate.txt");
        char *report = read_file(out, NULL);
        if (!report || !strstr(report, cases[i].want))
            TEST_FAIL_("case %zu: no '%s' in: %.500s", i, cases[i].want, report ? report : "");
        free(report);
    }
    free(text);
}

int main(void)
{
    if (make_tmpdir("niff_dump_schema") != 0) return 1;
    RUN(test_schema_current);
    RUN(test_dumps_valid);
    RUN(test_invalid_dumps_fail);
    remove_tmpdir();
    return test_summary();
}
