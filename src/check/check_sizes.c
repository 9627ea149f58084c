/* Size fields the reader does not need: the model is compared with its
 * canonical rewrite (every *_header_size computed, every other size
 * recomputed by the writer), read back, field by field.
 *
 * - a differing *_header_size is a warning (W0301): real tools ignore them,
 *   and our writer keeps stored values so files rewrite byte-identically;
 * - a differing FileHeader *_list_num_byte is an error (E0302): it is what
 *   niffb2t splits a file by;
 * - anything else that differs is an error (E0303), though the reader
 *   already rejects every layout-determining size with its own 01xx code. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check/check_internal.h"
#include "format/diff.h"
#include "format/layout.h"
#include "format/write.h"
#include "util/alloc.h"

static int ends_with(const char *s, const char *tail)
{
    size_t n = strlen(s), m = strlen(tail);
    return n >= m && strcmp(s + n - m, tail) == 0;
}

/* The field name: the last path component without its [index]. */
static void last_name(const char *path, char *out, size_t size)
{
    const char *dot = strrchr(path, '.');
    snprintf(out, size, "%s", dot ? dot + 1 : path);
    char *br = strchr(out, '[');
    if (br) *br = 0;
}

static void on_diff(void *user, const char *path, uint32_t offset, niff_value_kind kind,
                    const void *a, const void *b)
{
    niffi_check *c = user;
    if (kind != NIFF_VALUE_U32 || !a || !b) {
        niffi_check_add(c, NIFF_E_SIZE_FIELD, 1, offset, path,
                        "the model and its canonical rewrite differ here");
        return;
    }
    uint32_t va, vb;
    memcpy(&va, a, 4);
    memcpy(&vb, b, 4);
    char name[NIFF_PATH_MAX];
    last_name(path, name, sizeof name);
    if (ends_with(name, "_header_size"))
        niffi_check_add(c, NIFF_E_HEADER_SIZE, 1, offset, path,
                        "%u, but the layout gives %u (readers ignore it; kept as stored)", va, vb);
    else if (ends_with(name, "_list_num_byte"))
        niffi_check_add(c, NIFF_E_LIST_NUM_BYTE, 1, offset, path,
                        vb ? "%u, but the list takes %u bytes" : "%u, but the list is absent (%u)",
                        va, vb);
    else
        niffi_check_add(c, NIFF_E_SIZE_FIELD, 1, offset, path, "%u, but the data needs %u", va, vb);
}

/* ---- the quick test: are the sizes already canonical? -------------------------
 * Walks every structure once, without writing: each *_header_size against
 * the value the writer would compute (the schema's fixed value, or for a
 * list header the bytes up to its elements) and each FileHeader
 * *_list_num_byte against its list. Only when something differs is the
 * canonical rewrite made and compared, and that comparison is what reports. */

static int header_sizes_canonical(const niff_file *f, const niffi_type *t, const void *e, int depth)
{
    if (depth > 8) return 0; /* no NIFF structure nests this deep: let the diff decide */
    for (const niffi_field *fl = t->fields; fl->kind != NIFFI_END; fl++) {
        if (fl->kind == NIFFI_HSIZE) {
            uint32_t want = fl->arg, got = niffi_get_u32(e, fl->member);
            if (want == 0) {
                /* a list header: up to its first element array */
                const niffi_field *el = fl;
                while (el->kind != NIFFI_END && el->kind != NIFFI_ELEMS &&
                       el->kind != NIFFI_VARIANT && el->kind != NIFFI_RAW_ELEMS)
                    el++;
                uint32_t at = 0;
                if (el->kind == NIFFI_END || !niffi_field_offset(f, t, e, el->member, 0, &at))
                    return 0;
                want = at - niffi_get_u32(e, t->offset_member);
            }
            if (got != want) return 0;
        } else if (fl->kind == NIFFI_ELEMS || fl->kind == NIFFI_VARIANT) {
            uint32_t n = niffi_field_count(fl, e);
            const uint8_t *arr = *(const uint8_t *const *)niffi_member(e, fl->member);
            size_t item = niffi_item_size(fl);
            for (uint32_t i = 0; arr && i < n; i++) {
                const niffi_type *et = niffi_elem_type(fl, arr + i * item);
                if (!et || !header_sizes_canonical(f, et, arr + i * item, depth + 1)) return 0;
            }
        }
    }
    return 1;
}

static int sizes_canonical(const niffi_check *c)
{
    const niff_file *f = c->f;
    int present[NIFF_LIST_COUNT] = {0};
    for (uint32_t k = 0; k < f->list_order_num; k++)
        if ((unsigned)f->list_order[k] < NIFF_LIST_COUNT) present[f->list_order[k]] = 1;
    for (int id = 0; id < NIFF_LIST_COUNT; id++) {
        const niffi_list_desc *d = &niffi_lists[id];
        if (!c->niff2 && id >= NIFF_LIST_FIRST_NIFF2) continue;
        const void *list = (const uint8_t *)f + d->model_member;
        uint32_t want = 0;
        if (present[id]) {
            const niffi_field *fl = d->type->fields;
            while (fl->kind != NIFFI_END && fl->kind != NIFFI_SIZE) fl++;
            if (fl->kind == NIFFI_END) return 0;
            want = niffi_get_u32(list, fl->member);
            if (!header_sizes_canonical(f, d->type, list, 0)) return 0;
        }
        if (*(const uint32_t *)((const uint8_t *)&f->file_header + d->header_member) != want)
            return 0;
    }
    return 1;
}

void niffi_check_sizes(niffi_check *c)
{
    /* a model the checker serialised itself has computed list sizes, so
     * with warnings off there is nothing left to find */
    if (c->serialised && (c->flags & NIFF_CHECK_NO_WARNINGS)) return;
    if (sizes_canonical(c)) return;
    uint8_t *buf = NULL;
    size_t size = 0;
    niff_error err;
    if (niffi_write_buffer(c->f, NIFFI_WRITE_CANONICAL_HEADER_SIZES, c->alloc, &buf, &size, &err) !=
        0) {
        niffi_check_add_error(c, &err);
        return;
    }
    /* the rewrite may still be byte-identical (then nothing differs) */
    if (c->data && size == c->size && memcmp(buf, c->data, size) == 0) {
        niffi_free(c->alloc, buf);
        return;
    }
    niff_read_opts ro = {0};
    ro.allocator = *c->alloc;
    niff_file *canon = niff_read_memory(buf, size, &ro, &err);
    niffi_free(c->alloc, buf);
    if (!canon) {
        niffi_check_add_error(c, &err);
        return;
    }
    if (niffi_diff(c->f, canon, c->alloc, on_diff, c) < 0) c->oom = 1;
    niff_free(canon);
}
