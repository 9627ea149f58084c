/* niff_build_json (include/niff/json.h): the JSON text as a tree
 * (util/json.c), the tree as a model (format/json_model.c), the model
 * written (format/write.c) and read back, the derived fields compared with
 * the JSON, and the result checked (the write policy of a built model). */
#include <string.h>

#include "check/serialised.h"
#include "format/json_model.h"
#include "format/write.h"
#include "niff/check.h"
#include "niff/json.h"
#include "util/alloc.h"
#include "util/arena.h"
#include "util/be.h"
#include "util/error.h"
#include "util/json.h"

typedef struct derived_ctx {
    const niff_json_opts *o;
    uint8_t *buf;
    size_t size;
} derived_ctx;

static int on_derived(void *user, const niffi_derived *d)
{
    derived_ctx *c = user;
    if (c->o->note) c->o->note(c->o->note_user, d->pointer, d->given, d->written);
    if ((c->o->flags & NIFF_JSON_KEEP_DERIVED) && d->is_word && d->offset <= c->size - 4)
        niffi_put_be32(c->buf + d->offset, d->given);
    return 0;
}

/* The bytes of the model, compared with the JSON; 0 or -1 with *err. */
static int write_and_compare(const niffi_json *doc, const niff_file *model, const niff_json_opts *o,
                             uint8_t **buf, size_t *size, niff_error *err)
{
    const niff_allocator *alloc = &o->allocator;
    if (niffi_write_buffer(model, 0, alloc, buf, size, err) != 0) return -1;
    niff_read_opts ro = {0};
    ro.allocator = o->allocator;
    ro.max_alloc = o->max_alloc;
    niff_file *written = niff_read_memory(*buf, *size, &ro, err);
    derived_ctx c = {o, *buf, *size};
    int rc = written ? niffi_json_derived(doc, written, on_derived, &c, err) : -1;
    niff_free(written);
    return rc;
}

static int check_built(const uint8_t *buf, size_t size, const niff_json_opts *o, niff_error *err)
{
    niff_check_opts co = {.flags = NIFF_CHECK_NO_WARNINGS};
    co.allocator = niffi_allocator_of(&o->allocator);
    niff_check_result r;
    int rc = niffi_check_serialised(buf, size, &co, &r);
    if (rc != 0) {
        const niff_error *e = rc > 0 ? niff_check_first_error(&r) : NULL;
        if (e && err)
            *err = *e;
        else if (!e)
            niffi_error_set(err, NIFF_E_OUT_OF_MEMORY, 0, 0, "", "out of memory while checking");
    }
    niff_diag_list_free(&r);
    return rc == 0 ? 0 : -1;
}

int niff_build_json(const char *text, size_t size, const niff_json_opts *opts, void **out,
                    size_t *out_size, niff_error *err)
{
    niffi_error_clear(err);
    niff_json_opts o;
    memset(&o, 0, sizeof o);
    if (opts) o = *opts;
    if (!o.max_alloc) o.max_alloc = NIFF_DEFAULT_MAX_ALLOC;
    if (!out || !out_size || (!text && size)) {
        niffi_error_set(err, NIFF_E_INVALID_ARGUMENT, 0, 0, "", "text, out or out_size is NULL");
        return -1;
    }
    *out = NULL;
    *out_size = 0;
    niffi_arena *arena = niffi_arena_new(o.max_alloc, &o.allocator);
    if (!arena) {
        niffi_error_set(err, NIFF_E_OUT_OF_MEMORY, 0, 0, "", "out of memory");
        return -1;
    }
    uint8_t *buf = NULL;
    size_t n = 0;
    niff_file *model = NULL;
    const niffi_json *doc = niffi_json_parse(text ? text : "", size, arena, err);
    int rc = -1;
    if (doc) model = niffi_json_to_model(doc, o.max_alloc, &o.allocator, err);
    if (model && write_and_compare(doc, model, &o, &buf, &n, err) == 0)
        rc = (o.flags & (NIFF_JSON_NO_CHECK | NIFF_JSON_KEEP_DERIVED))
                 ? 0
                 : check_built(buf, n, &o, err);
    niff_free(model);
    niffi_arena_free(arena);
    if (rc != 0) {
        niffi_free(&o.allocator, buf);
        return -1;
    }
    *out = buf;
    *out_size = n;
    return 0;
}
