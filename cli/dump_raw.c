/* niff dump --raw: the words of a file by niff_raw_walk, as text or JSON
 * (docs/cli.md, "dump --raw"); also the words of the damaged structure that
 * niff dump shows before a reading error. */
#include <stdlib.h>
#include <string.h>

#include <niff/raw.h>

#include "cli.h"
#include "dump_raw.h"
#include "json.h"

#define RAW_MAX_DEPTH 16

typedef struct raw_out {
    int json;
    json_writer own, *w;
    int depth;
    uint32_t from, to;                    /* only rows in [from, to) */
    unsigned char shown[RAW_MAX_DEPTH];   /* per open part: was its begin printed */
    unsigned char in_rows[RAW_MAX_DEPTH]; /* JSON: is its "rows" array open */
} raw_out;

static void indent(int depth)
{
    for (int i = 0; i < depth; i++) fputs("  ", stdout);
}

static int in_range(const raw_out *o, uint32_t offset, uint32_t size)
{
    return offset < o->to && (size ? offset + size > o->from : offset >= o->from);
}

/* The parts above a row open their JSON "rows" (text needs nothing). */
static void open_rows(raw_out *o)
{
    if (o->json && o->depth > 0 && !o->in_rows[o->depth - 1]) {
        json_begin_array(o->w, "rows");
        o->in_rows[o->depth - 1] = 1;
    }
}

static int raw_begin(void *user, const char *name, uint32_t index, const char *type_name,
                     uint32_t offset, uint32_t size)
{
    raw_out *o = user;
    int show = in_range(o, offset, size);
    if (o->depth >= RAW_MAX_DEPTH) return 1;
    if (show && o->json) {
        open_rows(o);
        json_begin_object(o->w, NULL);
        json_string(o->w, "name", name);
        if (index != NIFF_NONE) json_u32(o->w, "index", index);
        json_string(o->w, "type", type_name);
        json_u32(o->w, "offset", offset);
        json_u32(o->w, "size", size);
    } else if (show) {
        indent(o->depth);
        if (index != NIFF_NONE)
            printf("%s[%u] (%s)", name, (unsigned)index, type_name);
        else if (strcmp(name, type_name) != 0)
            printf("%s (%s)", name, type_name);
        else
            fputs(name, stdout);
        printf(" @0x%06x, %u bytes\n", (unsigned)offset, (unsigned)size);
    }
    o->shown[o->depth] = (unsigned char)show;
    o->in_rows[o->depth] = 0;
    o->depth++;
    return 0;
}

static int raw_end(void *user)
{
    raw_out *o = user;
    if (o->depth == 0) return 0;
    o->depth--;
    if (o->json && o->shown[o->depth]) {
        if (o->in_rows[o->depth]) json_end_array(o->w);
        json_end_object(o->w);
    }
    return 0;
}

static void hex_words(char *buf, const uint8_t *b, uint32_t n)
{
    char *p = buf;
    for (uint32_t i = 0; i < n; i++) {
        if (i && i % 4 == 0) *p++ = ' ';
        p += sprintf(p, "%02x", b[i]);
    }
    *p = 0;
}

/* One row: `n` bytes at `offset`, then `label` (NULL: none) and its index. */
static void row(raw_out *o, uint32_t offset, const uint8_t *bytes, uint32_t n, const char *key,
                const char *label, uint32_t index)
{
    char hex[2 * 16 + 4];
    hex_words(hex, bytes, n > 16 ? 16 : n);
    if (o->json) {
        open_rows(o);
        json_begin_object(o->w, NULL);
        json_u32(o->w, "offset", offset);
        json_string(o->w, "hex", hex);
        if (label) json_string(o->w, key, label);
        if (label && index != NIFF_NONE) json_u32(o->w, "index", index);
        json_end_object(o->w);
        return;
    }
    indent(o->depth);
    if (!label) {
        printf("0x%06x  %s\n", (unsigned)offset, hex);
        return;
    }
    printf("0x%06x  %-35s  %s", (unsigned)offset, hex, label);
    if (index != NIFF_NONE) printf("[%u]", (unsigned)index);
    fputc('\n', stdout);
}

static int raw_field(void *user, uint32_t offset, const uint8_t *word, const char *name,
                     uint32_t index)
{
    raw_out *o = user;
    if (in_range(o, offset, 4)) row(o, offset, word, 4, "field", name, index);
    return 0;
}

static int raw_words(void *user, uint32_t offset, const uint8_t *bytes, uint32_t n,
                     const char *area)
{
    raw_out *o = user;
    if (in_range(o, offset, n)) row(o, offset, bytes, n, "area", area, NIFF_NONE);
    return 0;
}

static int raw_note(void *user, uint32_t offset, const char *message)
{
    raw_out *o = user;
    if (!in_range(o, offset, 0) && !(o->depth > 0 && o->shown[o->depth - 1])) return 0;
    if (o->json) {
        open_rows(o);
        json_begin_object(o->w, NULL);
        json_u32(o->w, "offset", offset);
        json_string(o->w, "note", message);
        json_end_object(o->w);
    } else {
        indent(o->depth);
        printf("note: 0x%06x: %s\n", (unsigned)offset, message);
    }
    return 0;
}

static int walk(raw_out *o, const void *data, size_t size, niff_error *err)
{
    niff_raw_visitor v = {o, raw_begin, raw_end, raw_field, raw_words, raw_note};
    return niff_raw_walk(data, size, &v, err);
}

int cli_dump_raw(const char *name, const void *data, size_t size, int json)
{
    raw_out o;
    memset(&o, 0, sizeof o);
    o.json = json;
    o.to = UINT32_MAX;
    niff_error err;
    o.w = &o.own;
    if (json) {
        json_init(o.w, stdout);
        json_begin_object(o.w, NULL);
        json_string(o.w, "_file", name);
        json_u64(o.w, "size", size);
        json_begin_array(o.w, "parts");
    }
    int rc = walk(&o, data, size, &err);
    if (json) {
        json_end_array(o.w);
        if (rc == -1) {
            json_begin_object(o.w, "_error");
            json_diagnostic(o.w, &err);
            json_end_object(o.w);
        }
        json_end_object(o.w);
        json_finish(o.w);
    }
    fflush(stdout);
    if (rc == -1) cli_print_diagnostic(stderr, name, &err);
    return rc ? CLI_INVALID : CLI_OK;
}

int cli_dump_raw_range(const void *data, size_t size, uint32_t from, uint32_t to, json_writer *w)
{
    raw_out o;
    memset(&o, 0, sizeof o);
    o.from = from;
    o.to = to;
    niff_error err;
    o.w = w;
    if (w) {
        o.json = 1;
        json_begin_array(w, "_damaged");
    }
    int rc = walk(&o, data, size, &err);
    if (w) json_end_array(w);
    return rc;
}
