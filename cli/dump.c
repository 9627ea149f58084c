/* niff dump FILE... [--json]: every field, through niff_visit(). Several
 * files one after the other: in text each under a "==> FILE <==" line, in
 * JSON one document per line (JSON Lines), each starting with "_file". */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <niff/raw.h>
#include <niff/visit.h>

#include "cli.h"
#include "dump_raw.h"
#include "json.h"

static const char *const dump_flags[] = {"--json", "--raw", NULL};
static const cli_spec dump_spec = {
    "FILE... [--json] [--raw]",
    "Prints every field of each FILE in file order with the spec's field names:\n"
    "as indented 'name = value' lines, or with --json as one JSON object per file\n"
    "and line that mirrors the structure (docs/cli.md describes both). Several\n"
    "files: in text each under a '==> FILE <==' line; a file that cannot be read\n"
    "is reported (with --json also as {\"_file\",\"_error\"}) and the others are\n"
    "still dumped, with exit code 1. A file that is damaged: what read before\n"
    "the fault, then the damaged structure's words up to the fault, then the\n"
    "error (exit code 1).\n\n"
    "  --json  one JSON object per file and line\n"
    "  --raw   every 4-byte word in hex with its offset, split into the FileHeader,\n"
    "          the lists it names and their elements, header words named; for\n"
    "          files that do not read (needs only the FileHeader's first 16\n"
    "          bytes and its size); notes say where sizes disagree or run past\n"
    "          the end of the data. With --json: {\"_file\",\"size\",\"parts\"}\n",
    dump_flags, 1};

#define DUMP_MAX_DEPTH 32

static uint32_t float_bits(const void *p)
{
    uint32_t bits;
    memcpy(&bits, p, 4);
    return bits;
}

/* ---- text ------------------------------------------------------------------ */

typedef struct text_dump {
    int depth;
} text_dump;

static void indent(int depth)
{
    for (int i = 0; i < depth; i++) fputs("  ", stdout);
}

/* name, or name[index] inside an array */
static void print_name(const char *name, uint32_t index)
{
    if (index == NIFF_NONE)
        fputs(name, stdout);
    else
        printf("%s[%u]", name, (unsigned)index);
}

static void print_c_string(const char *s)
{
    putchar('"');
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p == '"' || *p == '\\')
            printf("\\%c", *p);
        else if (*p < 0x20 || *p >= 0x7f)
            printf("\\x%02x", *p);
        else
            putchar(*p);
    }
    putchar('"');
}

static int text_begin_struct(void *user, const char *name, uint32_t index, const char *type_name,
                             uint32_t offset)
{
    text_dump *d = user;
    indent(d->depth);
    print_name(name, index);
    printf(" (%s) @0x%06x\n", type_name, (unsigned)offset);
    if (d->depth < DUMP_MAX_DEPTH) d->depth++;
    return 0;
}

static int text_end_struct(void *user)
{
    text_dump *d = user;
    if (d->depth > 0) d->depth--;
    return 0;
}

static int text_begin_array(void *user, const char *name, uint32_t count)
{
    text_dump *d = user;
    if (count == 0) {
        indent(d->depth);
        printf("%s = []\n", name);
    }
    return 0;
}

static int text_value(void *user, const char *name, uint32_t index, niff_value_kind kind,
                      const void *value, uint32_t size, uint32_t offset)
{
    text_dump *d = user;
    (void)offset;
    indent(d->depth);
    print_name(name, index);
    fputs(" = ", stdout);
    switch (kind) {
    case NIFF_VALUE_U32: {
        uint32_t v;
        memcpy(&v, value, 4);
        if (v >= 0x10000)
            printf("%u (0x%08x)\n", (unsigned)v, (unsigned)v);
        else
            printf("%u\n", (unsigned)v);
        break;
    }
    case NIFF_VALUE_F32: {
        float v;
        memcpy(&v, value, 4);
        char buf[JSON_F32_MAX];
        if (isfinite(v))
            printf("%s\n", json_format_f32(buf, v));
        else
            printf("%s (0x%08x)\n",
                   isnan(v) ? "nan"
                   : v > 0  ? "inf"
                            : "-inf",
                   (unsigned)float_bits(value));
        break;
    }
    case NIFF_VALUE_STRING:
        print_c_string(value);
        putchar('\n');
        break;
    case NIFF_VALUE_BYTES:
        printf("<%u bytes>", (unsigned)size);
        if (size) putchar(' ');
        for (uint32_t i = 0; i < size; i++) printf("%02x", ((const unsigned char *)value)[i]);
        putchar('\n');
        break;
    }
    return 0;
}

static int dump_text(const niff_file *f)
{
    text_dump d = {0};
    niff_visitor v = {&d, text_begin_struct, text_end_struct, text_begin_array, NULL, text_value};
    return niff_visit(f, &v);
}

/* ---- JSON ------------------------------------------------------------------- */

/* A non-finite float met inside the innermost open structure. */
typedef struct nonfinite {
    char key[80];
    uint32_t bits;
} nonfinite;

typedef struct json_dump {
    json_writer w;
    int depth;
    unsigned char in_array[DUMP_MAX_DEPTH]; /* per open container: array (1) or object (0) */
    size_t nonfinite_mark[DUMP_MAX_DEPTH];  /* per open container: first entry of its struct */
    nonfinite *nf;
    size_t nf_num, nf_cap;
    int failed;
} json_dump;

/* The member name of the next item: none inside an array. */
static const char *json_key(const json_dump *d, const char *name)
{
    return d->in_array[d->depth] ? NULL : name;
}

static int json_push(json_dump *d, int is_array)
{
    if (d->depth + 1 >= DUMP_MAX_DEPTH) return d->failed = 1;
    d->depth++;
    d->in_array[d->depth] = (unsigned char)is_array;
    d->nonfinite_mark[d->depth] = is_array ? d->nonfinite_mark[d->depth - 1] : d->nf_num;
    return 0;
}

static int json_begin_struct_cb(void *user, const char *name, uint32_t index, const char *type_name,
                                uint32_t offset)
{
    json_dump *d = user;
    (void)index;
    json_begin_object(&d->w, json_key(d, name));
    json_string(&d->w, "_type", type_name);
    json_u32(&d->w, "_offset", offset);
    return json_push(d, 0);
}

/* The non-finite floats of the closing structure, as "_nonfinite". */
static void json_flush_nonfinite(json_dump *d)
{
    size_t mark = d->nonfinite_mark[d->depth];
    if (d->nf_num == mark) return;
    json_begin_object(&d->w, "_nonfinite");
    for (size_t i = mark; i < d->nf_num; i++) json_u32(&d->w, d->nf[i].key, d->nf[i].bits);
    json_end_object(&d->w);
    d->nf_num = mark;
}

static int json_end_struct_cb(void *user)
{
    json_dump *d = user;
    json_flush_nonfinite(d);
    json_end_object(&d->w);
    if (d->depth > 0) d->depth--;
    return 0;
}

static int json_begin_array_cb(void *user, const char *name, uint32_t count)
{
    json_dump *d = user;
    (void)count;
    json_begin_array(&d->w, json_key(d, name));
    return json_push(d, 1);
}

static int json_end_array_cb(void *user)
{
    json_dump *d = user;
    json_end_array(&d->w);
    if (d->depth > 0) d->depth--;
    return 0;
}

static int record_nonfinite(json_dump *d, const char *name, uint32_t index, uint32_t bits)
{
    if (d->nf_num == d->nf_cap) {
        size_t cap = d->nf_cap ? 2 * d->nf_cap : 16;
        nonfinite *p = realloc(d->nf, cap * sizeof *p);
        if (!p) return d->failed = 1;
        d->nf = p;
        d->nf_cap = cap;
    }
    nonfinite *e = &d->nf[d->nf_num++];
    if (index == NIFF_NONE)
        snprintf(e->key, sizeof e->key, "%s", name);
    else
        snprintf(e->key, sizeof e->key, "%s[%u]", name, (unsigned)index);
    e->bits = bits;
    return 0;
}

static int json_value_cb(void *user, const char *name, uint32_t index, niff_value_kind kind,
                         const void *value, uint32_t size, uint32_t offset)
{
    json_dump *d = user;
    const char *key = json_key(d, name);
    (void)offset;
    switch (kind) {
    case NIFF_VALUE_U32: {
        uint32_t v;
        memcpy(&v, value, 4);
        json_u32(&d->w, key, v);
        return 0;
    }
    case NIFF_VALUE_F32: {
        float v;
        memcpy(&v, value, 4);
        if (json_f32(&d->w, key, v)) return 0;
        return record_nonfinite(d, name, d->in_array[d->depth] ? index : NIFF_NONE,
                                float_bits(value));
    }
    case NIFF_VALUE_STRING: json_string(&d->w, key, value); return 0;
    case NIFF_VALUE_BYTES: json_hex(&d->w, key, value, size); return 0;
    }
    return 0;
}

/* The JSON object of a file: its structures, and for a damaged file the
 * words of the damaged structure read before the fault and the error. */
static int dump_json(const char *name, const niff_file *f, const void *data, size_t size,
                     const niff_read_extent *x, const niff_error *err)
{
    json_dump d;
    memset(&d, 0, sizeof d);
    json_init_buffered(&d.w, stdout);
    niff_visitor v = {&d,
                      json_begin_struct_cb,
                      json_end_struct_cb,
                      json_begin_array_cb,
                      json_end_array_cb,
                      json_value_cb};
    json_begin_object(&d.w, NULL);
    json_string(&d.w, "_file", name);
    int rc = f ? niff_visit(f, &v) : 0;
    if (!rc && err) {
        if (x->read > x->complete) cli_dump_raw_range(data, size, x->complete, x->read, &d.w);
        json_begin_object(&d.w, "_error");
        json_diagnostic(&d.w, err);
        json_end_object(&d.w);
    }
    json_end_object(&d.w);
    json_finish(&d.w);
    free(d.nf);
    return rc || d.failed;
}

/* For --json: a file that cannot be read still gets its line. */
static void dump_json_error(const char *name, const niff_error *err)
{
    json_writer w;
    json_init(&w, stdout);
    json_begin_object(&w, NULL);
    json_string(&w, "_file", name);
    json_begin_object(&w, "_error");
    json_diagnostic(&w, err);
    json_end_object(&w);
    json_end_object(&w);
    json_finish(&w);
}

static int dump_raw_one(const char *path, int json, int several, int first)
{
    const char *name = cli_input_name(path);
    niff_error err;
    size_t size = 0;
    fflush(stdout);
    void *data = cli_load(path, &size, &err);
    if (!data) {
        cli_print_diagnostic(stderr, name, &err);
        if (json) dump_json_error(name, &err);
        return CLI_INVALID;
    }
    if (!json && several) printf("%s==> %s <==\n", first ? "" : "\n", name);
    int rc = cli_dump_raw(name, data, size, json);
    free(data);
    return rc;
}

/* A damaged file in text: the words of the damaged structure that the
 * reader took before the fault (the error follows on stderr). */
static void dump_text_damaged(const void *data, size_t size, const niff_read_extent *x)
{
    if (x->read <= x->complete) return;
    printf("-- damaged: the words from 0x%06x up to the fault (niff dump --raw shows them "
           "all) --\n",
           (unsigned)x->complete);
    cli_dump_raw_range(data, size, x->complete, x->read, NULL);
}

static int dump_one(const char *path, int json, int several, int first)
{
    const char *name = cli_input_name(path);
    niff_error err;
    size_t size = 0;
    fflush(stdout); /* a diagnostic on stderr comes after what is already out */
    void *data = cli_load(path, &size, &err);
    if (!data) {
        cli_print_diagnostic(stderr, name, &err);
        if (json) dump_json_error(name, &err);
        return CLI_INVALID;
    }
    niff_read_extent x;
    niff_file *f = niff_read_prefix(data, size, NULL, &x, &err);
    /* out of memory, a limit: nothing of the file to show */
    int damaged = err.code != NIFF_E_OK;
    int nothing = damaged && (err.code == NIFF_E_OUT_OF_MEMORY || err.code == NIFF_E_LIMIT_ALLOC ||
                              err.code == NIFF_E_LIMIT_FILE_SIZE || err.code == NIFF_E_NOT_NIFF);
    int rc = 0;
    if (nothing) {
        if (json) dump_json_error(name, &err);
    } else {
        if (!json && several) printf("%s==> %s <==\n", first ? "" : "\n", name);
        if (json)
            rc = dump_json(name, f, data, size, &x, damaged ? &err : NULL);
        else {
            rc = f ? dump_text(f) : 0;
            if (!rc && damaged) dump_text_damaged(data, size, &x);
        }
    }
    niff_free(f);
    free(data);
    fflush(stdout);
    if (damaged) cli_print_diagnostic(stderr, name, &err);
    if (rc) fprintf(stderr, "niff dump: %s: structure nests too deeply or out of memory\n", name);
    return rc || damaged ? CLI_INVALID : CLI_OK;
}

int cli_dump(int argc, char **argv)
{
    int flag[2], n;
    const char **path = malloc((size_t)(argc > 0 ? argc : 1) * sizeof *path);
    if (!path) {
        cli_report("niff dump", NIFF_E_OUT_OF_MEMORY, "out of memory");
        return CLI_INVALID;
    }
    int rc = cli_parse_n(argc, argv, &dump_spec, flag, path, &n);
    if (rc == CLI_OK) {
        for (int i = 0; i < n; i++)
            if ((flag[1] ? dump_raw_one : dump_one)(path[i], flag[0], n > 1, i == 0) != CLI_OK)
                rc = CLI_INVALID;
        if (fflush(stdout) != 0) rc = CLI_INVALID;
    } else if (rc == CLI_HELP_SHOWN) {
        rc = CLI_OK;
    }
    free(path);
    return rc;
}
