/* Fuzz target: the reader on arbitrary bytes.
 *
 * Properties (abort() when one breaks, so the fuzzer records the input):
 *  - a failed read fills the error object: a known error code, a message, and
 *    an offset inside the data when it has one;
 *  - a successful read leaves the error cleared, has file_size equal to the
 *    data's length and a list_order of distinct, known lists;
 *  - every value niff_visit() reports of a read model sits at its offset in
 *    the data (the visitor's offsets are what the CLI and the checker print).
 * The limits are tight so that the fuzzer measures the reader, not the
 * machine: the reader must fail with NIFF_E_LIMIT_ALLOC, not run out of RSS. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "niff/niff.h"
#include "niff/visit.h"

static const niff_read_opts fuzz_opts = {
    .max_file_size = (size_t)16 << 20,
    .max_count = 0, /* the default: the arena budget is the tighter bound */
    .max_alloc = (size_t)64 << 20,
};

static void check_error(const niff_error *err, size_t size)
{
    if (err->code == NIFF_E_OK || err->code >= NIFF_E_END_) abort();
    if (err->severity != NIFF_SEVERITY_ERROR) abort();
    if (err->message[0] == 0) abort();
    if (strcmp(niff_code_summary(err->code), "unknown code") == 0) abort();
    if (err->has_offset && err->offset > size) abort();
    if (memchr(err->path, 0, sizeof err->path) == NULL) abort();
}

typedef struct offsets {
    const uint8_t *data;
    size_t size;
} offsets;

static uint32_t be32(const uint8_t *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | (uint32_t)p[3];
}

static int value_at_offset(void *user, const char *name, uint32_t index, niff_value_kind kind,
                           const void *value, uint32_t size, uint32_t offset)
{
    const offsets *o = user;
    (void)index;
    switch (kind) {
    case NIFF_VALUE_U32:
    case NIFF_VALUE_F32: {
        /* name_pad / external_name_pad count NULs; they are not a file word */
        size_t len = strlen(name);
        if (len >= 4 && strcmp(name + len - 4, "_pad") == 0) return 0;
        uint32_t v;
        memcpy(&v, value, 4);
        if ((size_t)offset + 4 > o->size || be32(o->data + offset) != v) abort();
        return 0;
    }
    case NIFF_VALUE_STRING: {
        size_t n = strlen(value);
        if ((size_t)offset + n > o->size || memcmp(o->data + offset, value, n) != 0) abort();
        return 0;
    }
    case NIFF_VALUE_BYTES:
        if (size == 0) return 0;
        if (!value || (size_t)offset + size > o->size) abort();
        if (memcmp(o->data + offset, value, size) != 0) abort();
        return 0;
    }
    abort();
}

static void check_model(const niff_file *f, const uint8_t *data, size_t size)
{
    if (f->file_header.file_size != size) abort();
    if (f->list_order_num > NIFF_LIST_COUNT) abort();
    int seen[NIFF_LIST_COUNT] = {0};
    for (uint32_t k = 0; k < f->list_order_num; k++) {
        unsigned id = (unsigned)f->list_order[k];
        if (id >= NIFF_LIST_COUNT || seen[id]++) abort();
    }
    offsets o = {data, size};
    niff_visitor v = {&o, NULL, NULL, NULL, NULL, value_at_offset};
    if (niff_visit(f, &v) != 0) abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    niff_error err;
    niff_file *f = niff_read_memory(data, size, &fuzz_opts, &err);
    if (!f) {
        check_error(&err, size);
        return 0;
    }
    if (err.code != NIFF_E_OK) abort();
    check_model(f, data, size);
    niff_free(f);
    return 0;
}
