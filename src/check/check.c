/* niff_check: entry points, options, result and diagnostics plumbing.
 *
 * The rules never look at a model as built: niff_check serialises it and
 * reads the bytes back first (niff_check_memory reads the given bytes), so a
 * rule sees exactly what a reader of the file would see, with real offsets
 * and real size fields, and a model the reader cannot even parse is reported
 * with the reader's own code. The rules live in check_*.c, one job per file. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "check/check_internal.h"
#include "check/serialised.h"
#include "format/raw.h"
#include "format/write.h"
#include "util/alloc.h"
#include "util/diag.h"

/* ---- diagnostics ---------------------------------------------------------- */

int niffi_check_wants(const niffi_check *c, niff_code code)
{
    return !(c->flags & NIFF_CHECK_NO_WARNINGS) ||
           niff_code_severity(code) != NIFF_SEVERITY_WARNING;
}

static niff_error *new_diag(niffi_check *c, niff_code code)
{
    niff_error *e;
    if (!niffi_diag_push(c->out, code, niff_code_severity(code), &e)) c->oom = 1;
    return e;
}

static void vadd(niffi_check *c, niff_code code, int has_offset, uint32_t offset, const char *path,
                 const char *fmt, va_list ap)
{
    if (!niffi_check_wants(c, code)) return;
    niff_error *e = new_diag(c, code);
    if (!e) return;
    e->has_offset = has_offset;
    e->offset = offset;
    snprintf(e->path, sizeof e->path, "%s", path ? path : "");
    vsnprintf(e->message, sizeof e->message, fmt, ap);
}

void niffi_check_add(niffi_check *c, niff_code code, int has_offset, uint32_t offset,
                     const char *path, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vadd(c, code, has_offset, offset, path, fmt, ap);
    va_end(ap);
}

void niffi_check_add_error(niffi_check *c, const niff_error *err)
{
    niff_code code = err->code == NIFF_E_OK ? NIFF_E_MODEL : err->code;
    if (code == NIFF_E_OUT_OF_MEMORY) {
        c->oom = 1; /* finish() reports it */
        return;
    }
    if (!niffi_check_wants(c, code)) return;
    niff_error *e = new_diag(c, code);
    if (!e) return;
    *e = *err;
    e->code = code;
    e->severity = niff_code_severity(code);
}

/* at->path = parent's path + (name, index). */
static void at_path(niffi_at *at, const niffi_at *parent, const char *name, uint32_t index)
{
    if (parent) {
        int d = parent->path.depth < NIFFI_PATH_DEPTH ? parent->path.depth : NIFFI_PATH_DEPTH;
        memcpy(at->path.name, parent->path.name, (size_t)d * sizeof at->path.name[0]);
        memcpy(at->path.index, parent->path.index, (size_t)d * sizeof at->path.index[0]);
        at->path.depth = parent->path.depth;
    } else {
        niffi_path_reset(&at->path);
    }
    if (name) niffi_path_push(&at->path, name, index);
}

void niffi_at_set(niffi_at *at, const niffi_type *type, const void *elem, const niffi_at *parent,
                  const char *name, uint32_t index)
{
    at->type = type;
    at->elem = elem;
    at->base = 0;
    at_path(at, parent, name, index);
}

void niffi_at_set_record(niffi_at *at, uint32_t base, const niffi_at *parent, const char *name,
                         uint32_t index)
{
    at->type = NULL;
    at->elem = NULL;
    at->base = base;
    at_path(at, parent, name, index);
}

const char *niffi_at_path(const niffi_at *at, const char *name, uint32_t index, char *buf,
                          size_t size)
{
    niffi_path p = at->path;
    if (name) niffi_path_push(&p, name, index == NIFF_NONE ? NIFFI_PATH_NO_INDEX : index);
    niffi_path_format(&p, buf, size);
    return buf;
}

uint32_t niffi_check_offset(const niffi_check *c, const niffi_at *at, size_t member, uint32_t index)
{
    uint32_t off = 0;
    if (!at->type) return at->base + (uint32_t)member + 4u * (index == NIFF_NONE ? 0 : index);
    if (at->type && at->elem &&
        niffi_field_offset(c->f, at->type, at->elem, member, index == NIFF_NONE ? 0 : index, &off))
        return off;
    /* not a field of the table (e.g. inside a record): the element itself */
    if (at->type && at->elem && at->type->offset_member != NIFFI_NO_MEMBER)
        return niffi_get_u32(at->elem, at->type->offset_member);
    return 0;
}

void niffi_check_field(niffi_check *c, niff_code code, const niffi_at *at, size_t member,
                       const char *name, uint32_t index, const char *fmt, ...)
{
    if (!niffi_check_wants(c, code)) return;
    if (c->out->diag_num >= NIFF_CHECK_MAX_DIAG) {
        new_diag(c, code); /* counted, not stored: skip the offset walk */
        return;
    }
    char path[NIFF_PATH_MAX];
    niffi_at_path(at, name, index, path, sizeof path);
    va_list ap;
    va_start(ap, fmt);
    vadd(c, code, 1, niffi_check_offset(c, at, member, index), path, fmt, ap);
    va_end(ap);
}

const char *niffi_check_value(uint32_t v, char buf[16])
{
    if (v >= 0x10000000u)
        snprintf(buf, 16, "0x%08x", v);
    else
        snprintf(buf, 16, "%u", v);
    return buf;
}

/* ---- result ---------------------------------------------------------------- */

static void init(niffi_check *c, const niff_check_opts *opts, niff_check_result *out)
{
    memset(c, 0, sizeof *c);
    /* max_alloc bounds the working memory; the list, bounded by NIFF_DIAG_MAX,
     * is outside it, so that it can say the check stopped at the limit */
    niffi_diag_init(out, opts ? &opts->allocator : NULL);
    c->limited =
        niffi_limit_begin(&c->limit, opts ? &opts->allocator : NULL, opts ? opts->max_alloc : 0);
    c->out = out;
    c->alloc = &c->limited;
    c->weight_sum_tolerance = NIFF_CHECK_DEFAULT_WEIGHT_SUM_TOLERANCE;
    if (opts) {
        /* a negative or NaN tolerance makes no sense: keep the default */
        if (opts->weight_sum_tolerance > 0) c->weight_sum_tolerance = opts->weight_sum_tolerance;
        c->flags = opts->flags;
        c->max_alloc = opts->max_alloc;
        c->target = opts->target;
        c->n64 = opts->n64;
    }
}

static int finish(niffi_check *c)
{
    niff_check_result *r = c->out;
    /* report it even if warnings are off: the result is incomplete (it has
     * no offset, so it sorts first) */
    if (c->oom && niffi_limit_over(&c->limit))
        niffi_diag_incomplete(
            r, NIFF_E_LIMIT_ALLOC,
            "the check would request more than max_alloc bytes: it is incomplete");
    else if (c->oom)
        niffi_diag_incomplete(r, NIFF_E_OUT_OF_MEMORY, "out of memory: the check is incomplete");
    niffi_diag_sort(r);
    if (c->oom) return -1;
    return r->error_num ? 1 : 0;
}

/* Every rule, on a model read from bytes. */
static void run_rules(niffi_check *c, const niff_file *f)
{
    c->f = f;
    c->niff2 = niffi_is_niff2(f);
    niffi_check_structure(c);
    niffi_check_sizes(c);
    niffi_check_refs(c);
    niffi_check_geometry(c);
    niffi_check_hierarchy(c);
    niffi_check_envelope(c);
    niffi_check_weights(c);
    niffi_check_usage(c);
    niffi_check_semantics(c);
    if (c->target == NIFF_TARGET_N64) niffi_check_n64(c, &c->n64);
}

/* A file the reader rejected with `first`, a reading error (01xx): every
 * other list is read on its own, from where the FileHeader's sizes put it
 * (niffi_read_salvage), and its errors reported; when every list reads, the
 * rules run on them. W1004 says how far it got (docs/decisions.md). */
static void read_on(niffi_check *c, const niff_read_opts *ro, const void *data, size_t size,
                    const niff_error *first)
{
    niffi_salvage *s = niffi_malloc(c->alloc, sizeof *s);
    if (!s) {
        c->oom = 1;
        return;
    }
    niff_file *g = niffi_read_salvage(data, size, ro, first, s);
    if (g) {
        for (int i = 0; i < s->fault_num; i++) niffi_check_add_error(c, &s->fault[i]);
        if (s->damaged_num == 0 && !s->incomplete) {
            c->data = data;
            c->size = size;
            run_rules(c, g);
            niffi_check_add(c, NIFF_E_READ_ON, 0, 0, "",
                            "read on past the fault: all %d lists read, and every rule was run "
                            "on them",
                            s->lists);
        } else if (!s->incomplete) {
            char names[NIFF_MESSAGE_MAX / 2] = "";
            for (int i = 0; i < s->damaged_num; i++)
                snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s", i ? ", " : "",
                         niff_list_name(s->damaged[i]));
            niffi_check_add(c, NIFF_E_READ_ON, 0, 0, "",
                            "read on past the fault: %d of %d lists read, %d damaged (%s); the "
                            "rules over the model were not run",
                            s->lists - s->damaged_num, s->lists, s->damaged_num, names);
        }
        niff_free(g);
    }
    niffi_free(c->alloc, s);
}

/* Read `data`; a failure becomes the diagnostic. */
static void check_bytes(niffi_check *c, const void *data, size_t size)
{
    niff_error err;
    niff_read_opts ro = {0};
    ro.allocator = *c->alloc;
    ro.max_alloc = c->max_alloc;
    niff_file *g = niff_read_memory(data, size, &ro, &err);
    if (!g) {
        niffi_check_add_error(c, &err);
        /* damage: a reading error, or a count so large that it passes the limit */
        int damage = (err.code > NIFF_E_OK && err.code < NIFF_E_LIMIT_FILE_SIZE &&
                      err.code != NIFF_E_NOT_NIFF) ||
                     err.code == NIFF_E_LIMIT_COUNT;
        if (damage && !c->serialised) read_on(c, &ro, data, size, &err);
        return;
    }
    c->data = data;
    c->size = size;
    run_rules(c, g);
    niff_free(g);
}

int niff_check(const niff_file *file, const niff_check_opts *opts, niff_check_result *out)
{
    niffi_check c;
    niff_check_result dummy;
    if (!out) out = &dummy;
    init(&c, opts, out);
    if (!file) {
        niffi_check_add(&c, NIFF_E_INVALID_ARGUMENT, 0, 0, "", "no model to check");
    } else {
        uint8_t *buf = NULL;
        size_t size = 0;
        niff_error err;
        memset(&err, 0, sizeof err);
        c.serialised = 1;
        if (niffi_write_buffer(file, 0, c.alloc, &buf, &size, &err) != 0)
            niffi_check_add_error(&c, &err);
        else
            check_bytes(&c, buf, size);
        niffi_free(c.alloc, buf);
    }
    int rc = finish(&c);
    if (out == &dummy) niff_diag_list_free(&dummy);
    return rc;
}

int niff_check_memory(const void *data, size_t size, const niff_check_opts *opts,
                      niff_check_result *out)
{
    niffi_check c;
    niff_check_result dummy;
    if (!out) out = &dummy;
    init(&c, opts, out);
    check_bytes(&c, data, size);
    int rc = finish(&c);
    if (out == &dummy) niff_diag_list_free(&dummy);
    return rc;
}

int niffi_check_serialised(const void *data, size_t size, const niff_check_opts *opts,
                           niff_check_result *out)
{
    niffi_check c;
    init(&c, opts, out);
    c.serialised = 1;
    check_bytes(&c, data, size);
    return finish(&c);
}

const niff_error *niff_check_first_error(const niff_check_result *r)
{
    if (!r) return NULL;
    for (uint32_t i = 0; i < r->diag_num; i++)
        if (r->diag[i].severity == NIFF_SEVERITY_ERROR) return &r->diag[i];
    return NULL;
}

int niff_check_format(const niff_error *d, char *buf, size_t size)
{
    char code[8], off[16] = "";
    if (d->has_offset) snprintf(off, sizeof off, "0x%06x: ", (unsigned)d->offset);
    return snprintf(buf, size, "%s%s %s%s%s: %s", off,
                    d->severity == NIFF_SEVERITY_WARNING ? "warning" : "error",
                    niff_code_name(d->code, code), d->path[0] ? " " : "", d->path, d->message);
}
