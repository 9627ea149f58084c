/* The writer: walks the model by the layout tables of schema.c and emits
 * big-endian words. Size fields are written as placeholders and patched once
 * what they measure is written, so every size comes from the data; only
 * *_header_size fields keep a stored non-zero value (model.h). */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "format/schema.h"
#include "format/write.h"
#include "util/alloc.h"
#include "util/be.h"
#include "util/error.h"
#include "util/grow.h"
#include "util/path.h"

typedef struct wr {
    const niff_allocator *alloc;
    uint8_t *buf;
    size_t size, cap;
    const niff_file *f;
    niff_error *err;
    uint32_t flags;
    int niff2;
    int failed;
    niffi_path path;
} wr;

static int fail(wr *w, niff_code code, const char *fmt, ...) NIFFI_PRINTF(3, 4);

static int fail(wr *w, niff_code code, const char *fmt, ...)
{
    if (w->failed) return 0;
    w->failed = 1;
    char msg[NIFF_MESSAGE_MAX], path[NIFF_PATH_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    niffi_path_format(&w->path, path, sizeof path);
    niffi_error_set(w->err, code, 1, (uint32_t)(w->size > UINT32_MAX ? UINT32_MAX : w->size), path,
                    "%s", msg);
    return 0;
}

/* the largest first block a FileHeader.file_size may ask for (1 MiB) */
#define NIFFI_WRITE_HINT_MAX ((size_t)1 << 20)

static int reserve(wr *w, size_t n)
{
    if (w->failed) return 0;
    /* every size field is 32 bits: a file cannot be larger */
    if (n > (size_t)UINT32_MAX - w->size) return fail(w, NIFF_E_MODEL, "file would exceed 4 GiB");
    if (w->cap - w->size >= n) return 1;
    niff_code rc = niffi_grow(w->alloc, &w->buf, &w->cap, w->size + n, 4096, 0);
    if (rc != NIFF_E_OK) return fail(w, rc, "%s", niffi_grow_message(rc));
    return 1;
}

static int put_u32(wr *w, uint32_t v)
{
    if (!reserve(w, 4)) return 0;
    niffi_put_be32(w->buf + w->size, v);
    w->size += 4;
    return 1;
}

static int put_bytes(wr *w, const void *p, size_t n)
{
    if (!n) return 1;
    if (!reserve(w, n)) return 0;
    memcpy(w->buf + w->size, p, n);
    w->size += n;
    return 1;
}

static void patch(wr *w, size_t at, uint32_t v)
{
    if (!w->failed) niffi_put_be32(w->buf + at, v);
}

static const void *member(const void *elem, uint16_t off)
{
    return (const uint8_t *)elem + off;
}

static int put_words(wr *w, const niffi_field *f, const uint32_t *a, uint32_t n)
{
    if (n && !a) return fail(w, NIFF_E_MODEL, "%s is NULL but its count is %u", f->name, n);
    if (!reserve(w, 4 * (size_t)n)) return 0;
    for (uint32_t i = 0; i < n; i++) niffi_put_be32(w->buf + w->size + 4 * (size_t)i, a[i]);
    w->size += 4 * (size_t)n;
    return 1;
}

static int put_blob(wr *w, const niffi_field *f, const niff_blob *b)
{
    if (b->size && !b->data)
        return fail(w, NIFF_E_MODEL, "%s has size %u but no data", f->name, b->size);
    return put_bytes(w, b->data, b->size);
}

/* Per structure: where its size words went, to patch them later. */
typedef struct wctx {
    size_t start;
    size_t size_at, hsize_at, neb_at;
    int has_size, hsize_pending, has_neb;
    int sa_n;
    uint16_t sa_member[2];
    size_t sa_at[2];
    size_t field_at[96]; /* position of each field's first word */
} wctx;

static int write_struct(wr *w, const niffi_type *t, const void *elem, wctx *out_ctx);
static int write_field(wr *w, const niffi_type *t, const niffi_field *f, const void *elem, wctx *c);

static int write_elems(wr *w, const niffi_field *f, const void *elem, wctx *c)
{
    uint32_t n = niffi_field_count(f, elem);
    const uint8_t *arr = *(const void *const *)member(elem, f->member);
    if (n && !arr) return fail(w, NIFF_E_MODEL, "%s is NULL but its count is %u", f->name, n);
    size_t sa_at = 0;
    int has_sa = 0;
    for (int k = 0; k < c->sa_n; k++)
        if (c->sa_member[k] == f->member) sa_at = c->sa_at[k], has_sa = 1;
    if (c->hsize_pending) { /* the list header ends where its elements begin */
        patch(w, c->hsize_at, (uint32_t)(w->size - c->start));
        c->hsize_pending = 0;
    }
    size_t item = niffi_item_size(f);
    for (uint32_t i = 0; i < n; i++) {
        size_t start = w->size;
        const uint8_t *e = arr + i * item;
        niffi_path_push(&w->path, f->name, i);
        if (f->kind == NIFFI_RAW_ELEMS) {
            if (!put_blob(w, f, (const niff_blob *)e)) return 0;
        } else {
            const niffi_type *t = niffi_elem_type(f, e);
            if (!t)
                return fail(w, NIFF_E_MODEL, "tag 0x%08x is not a known %s tag",
                            niffi_get_u32(e, f->variants[0].type->fields[0].member),
                            f->variants[0].type->name);
            wctx sub;
            if (!write_struct(w, t, e, &sub)) return 0;
        }
        niffi_path_pop(&w->path);
        if (has_sa) patch(w, sa_at + 4 * (size_t)i, (uint32_t)(w->size - start));
    }
    return 1;
}

static int write_ref_area(wr *w, const niffi_field *f, const void *elem)
{
    const niff_tri_group *g = elem;
    const niff_tri_ref_area *a = member(elem, f->member);
    niffi_area_form form = niffi_ref_area_form(g, f->arg);
    if (form == NIFFI_AREA_FULL_AND_KEY)
        return fail(w, NIFF_E_ANIM_FORM, "tri_anim_type 0x%x sets both FULL and KEY for %s",
                    g->tri_anim_type, f->name);
    if (form == NIFFI_AREA_KEY &&
        (!put_u32(w, a->anim_key_num) || !put_words(w, f, a->anim_key, a->anim_key_num)))
        return 0;
    return put_words(w, f, a->group_index, niffi_ref_area_groups(g, a, f->arg));
}

static int write_tex_area(wr *w, const niffi_field *f, const void *elem, const wctx *c)
{
    const niff_tex *t = elem;
    const niff_tex_data_area *a = member(elem, f->member);
    size_t start = w->size;
    if (!put_u32(w, a->tex_img_width) || !put_u32(w, a->tex_img_height)) return 0;
    if (t->tex_anim == 0) {
        /* the static form: entry 0 of each animated array */
        if (!a->tex_tile_width || !a->tex_tile_height || !a->tex_tile_offset_x ||
            !a->tex_tile_offset_y || !a->tex_tile_img_index)
            return fail(w, NIFF_E_MODEL, "static tex_data_area needs entry 0 of each tile array");
        if (!put_u32(w, a->tex_tile_width[0]) || !put_u32(w, a->tex_tile_height[0]) ||
            !put_u32(w, a->tex_tile_offset_x[0]) || !put_u32(w, a->tex_tile_offset_y[0]) ||
            !put_u32(w, a->tex_tile_img_index[0]))
            return 0;
    } else {
        if (!put_u32(w, a->tex_tile_scale_num) || !put_u32(w, a->tex_tile_offset_num) ||
            !put_u32(w, a->tex_tile_img_num) ||
            !put_words(w, f, a->tex_tile_scale_key, a->tex_tile_scale_num) ||
            !put_words(w, f, a->tex_tile_width, a->tex_tile_scale_num) ||
            !put_words(w, f, a->tex_tile_height, a->tex_tile_scale_num) ||
            !put_words(w, f, a->tex_tile_offset_key, a->tex_tile_offset_num) ||
            !put_words(w, f, a->tex_tile_offset_x, a->tex_tile_offset_num) ||
            !put_words(w, f, a->tex_tile_offset_y, a->tex_tile_offset_num) ||
            !put_words(w, f, a->tex_tile_img_key, a->tex_tile_img_num) ||
            !put_words(w, f, a->tex_tile_img_index, a->tex_tile_img_num))
            return 0;
    }
    /* tex_data_area_size is the field the TEXAREA names as its count */
    const niffi_field *sf = niffi_t_tex.fields;
    size_t idx = 0;
    while (sf[idx].member != f->count || sf[idx].kind != NIFFI_U32) idx++;
    patch(w, c->field_at[idx], (uint32_t)(w->size - start));
    return 1;
}

/* Name strings keep their padding when it is a valid one (R19); otherwise
 * (e.g. a built name with pad 0) they get the NULs up to the next word. */
static int write_name(wr *w, const niffi_field *f, const void *elem)
{
    const char *s = *(const char *const *)member(elem, f->member);
    uint32_t pad = *(const uint32_t *)member(elem, f->count);
    if (!s) return fail(w, NIFF_E_MODEL, "%s is NULL", f->name);
    size_t len = strlen(s);
    if ((len + pad) % 4 != 0 || pad > 64) pad = (uint32_t)(4 - len % 4);
    static const uint8_t zeros[64];
    return put_bytes(w, s, len) && put_bytes(w, zeros, pad);
}

static int write_field(wr *w, const niffi_type *t, const niffi_field *f, const void *elem, wctx *c)
{
    size_t idx = (size_t)(f - t->fields);
    if (idx < sizeof c->field_at / sizeof c->field_at[0]) c->field_at[idx] = w->size;
    niffi_path_push(&w->path, f->name, NIFFI_PATH_NO_INDEX);
    int ok = 1;
    switch (f->kind) {
    case NIFFI_TAG: ok = put_u32(w, f->arg); break;
    case NIFFI_VTAG:
    case NIFFI_U32:
    case NIFFI_F32: {
        uint32_t v;
        memcpy(&v, member(elem, f->member), 4);
        ok = put_u32(w, v);
        break;
    }
    case NIFFI_SIZE:
        c->has_size = 1;
        c->size_at = w->size;
        ok = put_u32(w, 0);
        break;
    case NIFFI_HSIZE: {
        uint32_t v = *(const uint32_t *)member(elem, f->member);
        if (v == 0 || (w->flags & NIFFI_WRITE_CANONICAL_HEADER_SIZES)) {
            v = f->arg;
            if (v == 0) { /* a list header: patched where its elements begin */
                c->hsize_pending = 1;
                c->hsize_at = w->size;
            }
        }
        ok = put_u32(w, v);
        break;
    }
    case NIFFI_NEBSIZE:
        c->has_neb = 1;
        c->neb_at = w->size;
        ok = put_u32(w, 0);
        break;
    case NIFFI_UEBSIZE: /* the UEB's length, from the blob the field names */
        ok = put_u32(w, ((const niff_blob *)member(elem, f->count))->size);
        break;
    case NIFFI_ARR_U32:
    case NIFFI_ARR_F32:
        ok = put_words(w, f, *(const uint32_t *const *)member(elem, f->member),
                       niffi_field_count(f, elem));
        break;
    case NIFFI_INLINE_U32:
        ok = put_words(w, f, (const uint32_t *)member(elem, f->member), f->arg);
        break;
    case NIFFI_RECS:
    case NIFFI_INLINE_RECS: {
        uint32_t n = f->kind == NIFFI_RECS ? niffi_field_count(f, elem) : f->arg;
        const uint8_t *arr = f->kind == NIFFI_RECS ? *(const void *const *)member(elem, f->member)
                                                   : member(elem, f->member);
        if (n && !arr) {
            ok = fail(w, NIFF_E_MODEL, "%s is NULL but its count is %u", f->name, n);
            break;
        }
        niffi_path_pop(&w->path);
        if (niffi_record_is_flat(f->type)) {
            size_t words = (size_t)n * (f->type->struct_size / 4);
            if (!reserve(w, 4 * words)) return 0;
            for (size_t i = 0; i < words; i++) {
                uint32_t v;
                memcpy(&v, arr + 4 * i, 4);
                niffi_put_be32(w->buf + w->size + 4 * i, v);
            }
            w->size += 4 * words;
            return 1;
        }
        for (uint32_t i = 0; i < n && ok; i++) {
            wctx sub;
            niffi_path_push(&w->path, f->name, i);
            ok = write_struct(w, f->type, arr + i * f->type->struct_size, &sub);
            niffi_path_pop(&w->path);
        }
        return ok;
    }
    case NIFFI_ELEMS:
    case NIFFI_VARIANT:
    case NIFFI_RAW_ELEMS: niffi_path_pop(&w->path); return write_elems(w, f, elem, c);
    case NIFFI_SIZEARR: {
        uint32_t n = niffi_field_count(niffi_sizearr_target(t, f), elem);
        if (c->sa_n < 2) {
            c->sa_member[c->sa_n] = (uint16_t)f->arg;
            c->sa_at[c->sa_n++] = w->size;
        }
        if (!reserve(w, 4 * (size_t)n)) return 0;
        memset(w->buf + w->size, 0, 4 * (size_t)n);
        w->size += 4 * (size_t)n;
        break;
    }
    case NIFFI_NEB:
    case NIFFI_NEB_END: break; /* handled by write_struct */
    case NIFFI_UEB: ok = put_blob(w, f, member(elem, f->member)); break;
    case NIFFI_REFAREA: ok = write_ref_area(w, f, elem); break;
    case NIFFI_TEXAREA: ok = write_tex_area(w, f, elem, c); break;
    case NIFFI_REST_BYTES: ok = put_blob(w, f, member(elem, f->member)); break;
    case NIFFI_REST_WORDS:
        ok = put_words(w, f, *(const uint32_t *const *)member(elem, f->member),
                       *(const uint32_t *)member(elem, f->count));
        break;
    case NIFFI_NAME: ok = write_name(w, f, elem); break;
    case NIFFI_END: break;
    }
    niffi_path_pop(&w->path);
    return ok;
}

static int write_struct(wr *w, const niffi_type *t, const void *elem, wctx *c)
{
    /* field_at is written before it is read; the rest starts empty */
    c->start = w->size;
    c->size_at = c->hsize_at = c->neb_at = 0;
    c->has_size = c->hsize_pending = c->has_neb = 0;
    c->sa_n = 0;
    for (const niffi_field *f = t->fields; f->kind != NIFFI_END; f++) {
        if (f->kind == NIFFI_NEB) {
            size_t neb_start = w->size;
            if (c->hsize_pending) { /* a list without elements before its NEB */
                patch(w, c->hsize_at, (uint32_t)(w->size - c->start));
                c->hsize_pending = 0;
            }
            for (f++; f->kind != NIFFI_NEB_END; f++)
                if (w->niff2 && !write_field(w, t, f, elem, c)) return 0;
            niffi_path_push(&w->path, f->name, NIFFI_PATH_NO_INDEX);
            if (!put_blob(w, f, member(elem, f->member))) return 0;
            niffi_path_pop(&w->path);
            if (c->has_neb) patch(w, c->neb_at, (uint32_t)(w->size - neb_start));
            continue;
        }
        if (!write_field(w, t, f, elem, c)) return 0;
    }
    if (c->hsize_pending) patch(w, c->hsize_at, (uint32_t)(w->size - c->start));
    if (c->has_size) patch(w, c->size_at, (uint32_t)(w->size - c->start));
    return !w->failed;
}

static size_t header_field_index(size_t header_member)
{
    size_t i = 0;
    while (niffi_t_file_header.fields[i].member != header_member) i++;
    return i;
}

int niffi_write_buffer(const niff_file *f, uint32_t flags, const niff_allocator *alloc,
                       uint8_t **out, size_t *out_size, niff_error *err)
{
    niffi_error_clear(err);
    *out = NULL;
    *out_size = 0;
    wr w;
    memset(&w, 0, sizeof w);
    w.alloc = alloc;
    w.f = f;
    w.err = err;
    w.flags = flags;
    w.niff2 = niffi_is_niff2(f);
    /* a model read from a file says how large it will be; the field is the
     * file's word, not a promise, so it only sizes the first block */
    size_t hint = f->file_header.file_size;
    if (hint > NIFFI_WRITE_HINT_MAX) hint = NIFFI_WRITE_HINT_MAX;
    if (hint && !reserve(&w, hint)) return -1;
    uint32_t niff = NIFF_VERSION_NIFF(f->file_header.version);
    if (niff != NIFF_VERSION_1_0 && niff != NIFF_VERSION_2_0) {
        niffi_error_set(err, NIFF_E_VERSION, 1, 0, "FileHeader.version",
                        "0x%08x is neither NIFF 1.0 nor NIFF 2.0", f->file_header.version);
        return -1;
    }
    wctx hc;
    niffi_path_push(&w.path, "FileHeader", NIFFI_PATH_NO_INDEX);
    write_struct(&w, &niffi_t_file_header, &f->file_header, &hc);
    niffi_path_reset(&w.path);
    /* FileHeader byte counts of lists not written stay 0 */
    for (int i = 0; i < NIFF_LIST_COUNT && !w.failed; i++) {
        size_t idx = header_field_index(niffi_lists[i].header_member);
        if (!w.niff2 && i >= NIFF_LIST_FIRST_NIFF2) continue; /* not in a NIFF 1.0 header */
        patch(&w, hc.field_at[idx], 0);
    }
    int seen[NIFF_LIST_COUNT] = {0};
    for (uint32_t k = 0; k < f->list_order_num && !w.failed; k++) {
        niff_list_id id = f->list_order[k];
        if ((unsigned)id >= NIFF_LIST_COUNT || seen[id]) {
            fail(&w, NIFF_E_MODEL, "list_order[%u] = %d is not a list or repeats one", k, (int)id);
            break;
        }
        seen[id] = 1;
        const niffi_list_desc *d = &niffi_lists[id];
        niffi_path_push(&w.path, d->name, NIFFI_PATH_NO_INDEX);
        if (id >= NIFF_LIST_FIRST_NIFF2 && !w.niff2) {
            fail(&w, NIFF_E_NIFF2_LIST_IN_NIFF1, "%s is a NIFF 2.0 list, the version is NIFF 1.0",
                 d->name);
            break;
        }
        size_t start = w.size;
        wctx lc;
        if (!write_struct(&w, d->type, (const uint8_t *)f + d->model_member, &lc)) break;
        patch(&w, hc.field_at[header_field_index(d->header_member)], (uint32_t)(w.size - start));
        niffi_path_pop(&w.path);
    }
    if (w.failed) {
        niffi_free(alloc, w.buf);
        return -1;
    }
    patch(&w, hc.field_at[1], (uint32_t)w.size); /* file_size */
    *out = w.buf;
    *out_size = w.size;
    return 0;
}
