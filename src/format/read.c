/* The reader: walks the bytes by the layout tables of schema.c.
 *
 * Every word goes through one bounded cursor. Each structure with a size
 * field narrows the cursor to what that size allows, so a count inside it can
 * never reach past its end, and the error for running out names the size
 * that was too small (element, list, extension block) or, at the top, the
 * end of the data. Counts are checked against the bytes that remain before
 * anything is allocated, so memory stays proportional to the input. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "format/raw.h"
#include "format/schema.h"
#include "niff/raw.h"
#include "util/arena.h"
#include "util/be.h"
#include "util/error.h"
#include "util/path.h"

typedef struct rd {
    const uint8_t *data;
    size_t size;
    size_t pos;
    size_t end;         /* current bound */
    niff_code end_code; /* what running past `end` means */
    /* The size word that set `end`, if one did: a fixed word that does not
     * fit is reported there (docs/decisions.md), with the path of the
     * structure at depth end_depth plus end_size_name. */
    const char *end_size_name;
    size_t end_size_at;
    int end_depth;
    niff_file *f;
    niff_error *err;
    uint32_t max_count;
    int niff2;
    int failed;
    niffi_path path;
    /* for niff_read_prefix: the FileHeader read whole; the list being read */
    int header_read, version_ok;
    size_t list_start;
    int list_id;
} rd;

/* The bound of the cursor, saved while a structure narrows it. */
typedef struct bound {
    size_t end;
    niff_code code;
    const char *size_name;
    size_t size_at;
    int depth;
} bound;

static int fail_at(rd *r, niff_code code, size_t offset, const char *fmt, ...) NIFFI_PRINTF(4, 5);

static int fail_at(rd *r, niff_code code, size_t offset, const char *fmt, ...)
{
    if (r->failed) return 0;
    r->failed = 1;
    char msg[NIFF_MESSAGE_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    char path[NIFF_PATH_MAX];
    niffi_path_format(&r->path, path, sizeof path);
    niffi_error_set(r->err, code, 1, (uint32_t)offset, path, "%s", msg);
    return 0;
}

static int out_of_bytes(rd *r, size_t need)
{
    const char *what = r->end_code == NIFF_E_TRUNCATED   ? "the data ends"
                       : r->end_code == NIFF_E_NEB_SHORT ? "the NintendoExtensionBlock ends"
                       : r->end_code == NIFF_E_LIST_SIZE ? "the list's size ends it"
                       : r->end_code == NIFF_E_AREA_SIZE ? "the area's size ends it"
                                                         : "the element's size ends it";
    return fail_at(r, r->end_code, r->pos, "needs %zu more bytes, but %s %zu bytes after this",
                   need, what, r->end - r->pos);
}

/* A fixed word runs past the size of its structure: the size is too small. */
static int size_too_small(rd *r, size_t n)
{
    size_t pos = r->pos, left = r->end - r->pos;
    r->path.depth = r->end_depth;
    niffi_path_push(&r->path, r->end_size_name, NIFFI_PATH_NO_INDEX);
    return fail_at(r, r->end_code, r->end_size_at,
                   "too small: it ends at 0x%zx, %zu bytes into a %zu-byte field at 0x%zx", r->end,
                   left, n, pos);
}

static int need(rd *r, size_t n)
{
    if (r->failed) return 0;
    if (r->end - r->pos >= n) return 1;
    return r->end_size_name ? size_too_small(r, n) : out_of_bytes(r, n);
}

static int get_u32(rd *r, uint32_t *v)
{
    if (!need(r, 4)) return 0;
    *v = niffi_be32(r->data + r->pos);
    r->pos += 4;
    return 1;
}

/* Model memory for n items of `size` bytes; zeroed unless the caller fills
 * every byte (words, blobs, records). */
static void *alloc_as(rd *r, size_t n, size_t size, int zeroed)
{
    size_t bytes;
    if (!niffi_mul_size(n, size, &bytes)) {
        fail_at(r, NIFF_E_LIMIT_ALLOC, r->pos, "allocation size overflows");
        return NULL;
    }
    void *p = zeroed ? niffi_arena_alloc(r->f->arena_, bytes)
                     : niffi_arena_alloc_uninit(r->f->arena_, bytes);
    if (!p) {
        if (niffi_arena_over_budget(r->f->arena_))
            fail_at(r, NIFF_E_LIMIT_ALLOC, r->pos,
                    "model would need more than the max_alloc limit");
        else
            fail_at(r, NIFF_E_OUT_OF_MEMORY, r->pos, "out of memory");
    }
    return p;
}

static void *alloc(rd *r, size_t n, size_t size)
{
    return alloc_as(r, n, size, 1);
}
static void *alloc_filled(rd *r, size_t n, size_t size)
{
    return alloc_as(r, n, size, 0);
}

/* A count is sane if it is within the limit and its items (at least
 * `min_item_bytes` each) fit in the bytes that remain. */
static int check_count(rd *r, uint32_t count, size_t min_item_bytes)
{
    if (r->failed) return 0;
    if (count > r->max_count)
        return fail_at(r, NIFF_E_LIMIT_COUNT, r->pos, "count %u exceeds the max_count limit %u",
                       count, r->max_count);
    if ((size_t)count > (r->end - r->pos) / min_item_bytes)
        return out_of_bytes(r, (size_t)count * min_item_bytes);
    return 1;
}

static void *member(void *elem, uint16_t off)
{
    return (uint8_t *)elem + off;
}

static int read_blob(rd *r, niff_blob *b, size_t n)
{
    if (!need(r, n)) return 0;
    b->size = (uint32_t)n;
    b->data = NULL;
    if (n) {
        b->data = alloc_filled(r, n, 1);
        if (!b->data) return 0;
        memcpy(b->data, r->data + r->pos, n);
    }
    r->pos += n;
    return 1;
}

static int read_words(rd *r, uint32_t **out, uint32_t n)
{
    *out = NULL;
    if (!check_count(r, n, 4)) return 0;
    if (!n) return 1;
    uint32_t *a = alloc_filled(r, n, 4);
    if (!a) return 0;
    niffi_be32_words(a, r->data + r->pos, n);
    r->pos += 4 * (size_t)n;
    *out = a;
    return 1;
}

/* read_words for an array that is not a field of the schema: its name goes
 * on the path for the errors. */
static int read_named_words(rd *r, const char *name, uint32_t **out, uint32_t n)
{
    niffi_path_push(&r->path, name, NIFFI_PATH_NO_INDEX);
    if (!read_words(r, out, n)) return 0;
    niffi_path_pop(&r->path);
    return 1;
}

/* What one structure's fields leave for the ones after them. */
typedef struct sctx {
    size_t start;
    uint32_t neb, ueb;
    size_t neb_at, ueb_at; /* where the extension block size words are */
    int bounded;           /* its size field narrowed the cursor */
    uint32_t size;
    size_t size_offset; /* where the size field is */
    const char *size_name;
    bound saved;
    int sa_n; /* pending list-header size arrays */
    uint16_t sa_member[2];
    const char *sa_name[2];
    uint32_t *sa_values[2];
    size_t sa_offset[2];
} sctx;

static int read_struct(rd *r, const niffi_type *t, void *elem);
static int read_field(rd *r, const niffi_type *t, const niffi_field *f, void *elem, sctx *c);

static int read_one_elem(rd *r, const niffi_field *f, uint8_t *item, const uint32_t *sizes,
                         uint32_t i)
{
    if (f->kind == NIFFI_RAW_ELEMS) return read_blob(r, (niff_blob *)item, sizes[i]);
    const niffi_type *t = f->type;
    if (f->kind == NIFFI_VARIANT) {
        if (!need(r, 4)) return 0;
        uint32_t tag = niffi_be32(r->data + r->pos);
        t = niffi_variant_type(f->variants, tag);
        if (!t)
            return fail_at(r, NIFF_E_BAD_TAG, r->pos, "tag 0x%08x is not a known %s tag", tag,
                           f->variants[0].type->name);
    }
    return read_struct(r, t, item);
}

static int read_elems(rd *r, const niffi_field *f, void *elem, sctx *c)
{
    uint32_t n = niffi_field_count(f, elem);
    void **slot = member(elem, f->member);
    *slot = NULL;
    /* every element has at least a tag, an index and a size */
    niffi_path_push(&r->path, f->name, NIFFI_PATH_NO_INDEX);
    if (!check_count(r, n, f->kind == NIFFI_RAW_ELEMS ? 1 : 12)) return 0;
    niffi_path_pop(&r->path);
    const uint32_t *sizes = NULL;
    const char *sa_name = NULL;
    size_t sa_offset = 0;
    for (int k = 0; k < c->sa_n; k++)
        if (c->sa_member[k] == f->member)
            sizes = c->sa_values[k], sa_name = c->sa_name[k], sa_offset = c->sa_offset[k];
    size_t item = niffi_item_size(f);
    if (!n) return 1;
    uint8_t *arr = alloc(r, n, item);
    if (!arr) return 0;
    *slot = arr;
    for (uint32_t i = 0; i < n; i++) {
        size_t start = r->pos;
        if (f->kind == NIFFI_RAW_ELEMS && sizes[i] > r->end - r->pos) {
            /* a raw element's only size is its size array entry */
            niffi_path_push(&r->path, sa_name, i);
            return fail_at(r, NIFF_E_SIZE_ARRAY, sa_offset + 4 * (size_t)i,
                           "says %u bytes, but only %zu are left for %s[%u]", sizes[i],
                           r->end - r->pos, f->name, i);
        }
        niffi_path_push(&r->path, f->name, i);
        if (!read_one_elem(r, f, arr + i * item, sizes, i)) return 0;
        niffi_path_pop(&r->path);
        if (sizes && sizes[i] != r->pos - start) {
            niffi_path_push(&r->path, sa_name, i);
            return fail_at(r, NIFF_E_SIZE_ARRAY, sa_offset + 4 * (size_t)i,
                           "says %u bytes, but %s[%u] takes %zu", sizes[i], f->name, i,
                           r->pos - start);
        }
    }
    return 1;
}

static int read_size_array(rd *r, const niffi_type *t, const niffi_field *f, void *elem, sctx *c)
{
    /* the count is that of the element array the size array describes */
    uint32_t n = niffi_field_count(niffi_sizearr_target(t, f), elem);
    if (c->sa_n >= 2) return fail_at(r, NIFF_E_MODEL, r->pos, "internal: too many size arrays");
    int k = c->sa_n++;
    c->sa_member[k] = (uint16_t)f->arg;
    c->sa_name[k] = f->name;
    c->sa_offset[k] = r->pos;
    return read_words(r, &c->sa_values[k], n);
}

/* File offset of a fixed field of an element being read (from the schema:
 * its position among the element's leading words). */
static size_t fixed_at(const niffi_type *t, const void *elem, size_t member)
{
    uint32_t pos = 0;
    niffi_fixed_field_pos(t, member, &pos);
    return (size_t)niffi_get_u32(elem, t->offset_member) + pos;
}

static int read_ref_area(rd *r, const niffi_field *f, void *elem)
{
    const niff_tri_group *g = elem;
    niff_tri_ref_area *a = member(elem, f->member);
    uint32_t full = f->arg, key = f->arg << 1;
    niffi_area_form form = niffi_ref_area_form(g, full);
    char name[48];
    if (form == NIFFI_AREA_FULL_AND_KEY) {
        niffi_path_push(&r->path, "tri_anim_type", NIFFI_PATH_NO_INDEX);
        return fail_at(r, NIFF_E_ANIM_FORM,
                       fixed_at(&niffi_t_tri_group, g, offsetof(niff_tri_group, tri_anim_type)),
                       "tri_anim_type 0x%x sets both FULL (0x%x) and KEY (0x%x) for %s",
                       g->tri_anim_type, full, key, f->name);
    }
    uint32_t n;
    if (form == NIFFI_AREA_KEY) {
        snprintf(name, sizeof name, "%s_anim_key_num", f->name);
        niffi_path_push(&r->path, name, NIFFI_PATH_NO_INDEX);
        if (!get_u32(r, &a->anim_key_num)) return 0;
        niffi_path_pop(&r->path);
        snprintf(name, sizeof name, "%s_anim_key", f->name);
        if (!read_named_words(r, name, &a->anim_key, a->anim_key_num)) return 0;
        n = niffi_ref_area_groups(g, a, full);
    } else {
        n = niffi_ref_area_groups(g, a, full);
        if (n == 0) { /* frame_num 0xffffffff wraps to 0 entries */
            niffi_path_push(&r->path, "tri_anim_frame_num", NIFFI_PATH_NO_INDEX);
            return fail_at(
                r, NIFF_E_LIMIT_COUNT,
                fixed_at(&niffi_t_tri_group, g, offsetof(niff_tri_group, tri_anim_frame_num)),
                "tri_anim_frame_num 0x%x is too large", g->tri_anim_frame_num);
        }
    }
    snprintf(name, sizeof name, "%s_group_index", f->name);
    return read_named_words(r, name, &a->group_index, n);
}

/* Narrow the cursor to `n` bytes from here; `code` names what ran out.
 * `size_name` (NULL: none) is the size word at `size_at` that says so, a
 * field of the structure whose path has `depth` entries. */
static void narrow(rd *r, size_t n, niff_code code, const char *size_name, size_t size_at,
                   int depth, bound *saved)
{
    *saved = (bound){r->end, r->end_code, r->end_size_name, r->end_size_at, r->end_depth};
    r->end = r->pos + n;
    r->end_code = code;
    r->end_size_name = size_name;
    r->end_size_at = size_at;
    r->end_depth = depth;
}

static void widen(rd *r, const bound *saved)
{
    r->end = saved->end;
    r->end_code = saved->code;
    r->end_size_name = saved->size_name;
    r->end_size_at = saved->size_at;
    r->end_depth = saved->depth;
}

/* The TexDataArea, static or animated by tex_anim (§3.12), checked against
 * tex_data_area_size. */
static int read_tex_area(rd *r, const niffi_field *f, void *elem)
{
    const niff_tex *t = elem;
    niff_tex_data_area *a = member(elem, f->member);
    uint32_t declared = niffi_get_u32(elem, f->count);
    size_t start = r->pos;
    bound saved;
    if (declared > r->end - r->pos) {
        niffi_path_push(&r->path, "tex_data_area_size", NIFFI_PATH_NO_INDEX);
        return fail_at(r, NIFF_E_AREA_SIZE, fixed_at(&niffi_t_tex, t, f->count),
                       "%u runs past the Tex (%zu bytes left)", declared, r->end - r->pos);
    }
    niffi_path_push(&r->path, f->name, NIFFI_PATH_NO_INDEX);
    narrow(r, declared, NIFF_E_AREA_SIZE, "tex_data_area_size", fixed_at(&niffi_t_tex, t, f->count),
           r->path.depth - 1, &saved);
    if (!get_u32(r, &a->tex_img_width) || !get_u32(r, &a->tex_img_height)) return 0;
    if (t->tex_anim == 0) {
        a->tex_tile_scale_num = a->tex_tile_offset_num = a->tex_tile_img_num = 1;
        uint32_t *w = alloc(r, 8, 4);
        if (!w) return 0;
        a->tex_tile_scale_key = w + 0, a->tex_tile_offset_key = w + 1, a->tex_tile_img_key = w + 2;
        a->tex_tile_width = w + 3, a->tex_tile_height = w + 4;
        a->tex_tile_offset_x = w + 5, a->tex_tile_offset_y = w + 6, a->tex_tile_img_index = w + 7;
        if (!get_u32(r, a->tex_tile_width) || !get_u32(r, a->tex_tile_height) ||
            !get_u32(r, a->tex_tile_offset_x) || !get_u32(r, a->tex_tile_offset_y) ||
            !get_u32(r, a->tex_tile_img_index))
            return 0;
    } else {
        if (!get_u32(r, &a->tex_tile_scale_num) || !get_u32(r, &a->tex_tile_offset_num) ||
            !get_u32(r, &a->tex_tile_img_num))
            return 0;
        uint32_t ns = a->tex_tile_scale_num, no = a->tex_tile_offset_num, ni = a->tex_tile_img_num;
        if (!read_named_words(r, "tex_tile_scale_key", &a->tex_tile_scale_key, ns) ||
            !read_named_words(r, "tex_tile_width", &a->tex_tile_width, ns) ||
            !read_named_words(r, "tex_tile_height", &a->tex_tile_height, ns) ||
            !read_named_words(r, "tex_tile_offset_key", &a->tex_tile_offset_key, no) ||
            !read_named_words(r, "tex_tile_offset_x", &a->tex_tile_offset_x, no) ||
            !read_named_words(r, "tex_tile_offset_y", &a->tex_tile_offset_y, no) ||
            !read_named_words(r, "tex_tile_img_key", &a->tex_tile_img_key, ni) ||
            !read_named_words(r, "tex_tile_img_index", &a->tex_tile_img_index, ni))
            return 0;
    }
    if (r->pos != r->end) {
        niffi_path_pop(&r->path);
        niffi_path_push(&r->path, "tex_data_area_size", NIFFI_PATH_NO_INDEX);
        return fail_at(r, NIFF_E_AREA_SIZE, fixed_at(&niffi_t_tex, t, f->count),
                       "says %u bytes, the area takes %zu", declared, r->pos - start);
    }
    widen(r, &saved);
    niffi_path_pop(&r->path);
    return 1;
}

/* An extension block size that runs past its structure, at its size word. */
static int ext_too_big(rd *r, const sctx *c, int neb, size_t left)
{
    niffi_path_push(&r->path, neb ? "nintendo_extension_block_size" : "user_extension_block_size",
                    NIFFI_PATH_NO_INDEX);
    return fail_at(r, NIFF_E_EXT_SIZE, neb ? c->neb_at : c->ueb_at,
                   "%u + %u bytes of extension blocks do not fit in the %zu bytes left at 0x%zx",
                   c->neb, c->ueb, left, r->pos);
}

/* Bytes of a structure left before its extension blocks. */
static int rest_before_ext(rd *r, const sctx *c, size_t *n)
{
    size_t left = r->end - r->pos;
    if ((size_t)c->neb + c->ueb > left) {
        niffi_path_pop(&r->path); /* not the field being read: the size word is to blame */
        return ext_too_big(r, c, c->neb > left, left);
    }
    *n = left - c->neb - c->ueb;
    return 1;
}

static int read_rest_words(rd *r, const niffi_field *f, void *elem, const sctx *c)
{
    size_t n = 0;
    if (!rest_before_ext(r, c, &n)) return 0;
    if (n % 4)
        return fail_at(r, NIFF_E_ELEMENT_SIZE, r->pos, "%zu bytes left for %s, not whole words", n,
                       f->name);
    *(uint32_t *)member(elem, f->count) = (uint32_t)(n / 4);
    return read_words(r, member(elem, f->member), (uint32_t)(n / 4));
}

static int read_name(rd *r, const niffi_field *f, void *elem)
{
    size_t len = r->end - r->pos;
    const uint8_t *s = r->data + r->pos;
    const uint8_t *nul = memchr(s, 0, len);
    size_t slen = nul ? (size_t)(nul - s) : len;
    for (size_t i = slen; i < len; i++)
        if (s[i] != 0)
            return fail_at(r, NIFF_E_NAME_STRING, r->pos + i,
                           "byte 0x%02x after the string's NUL; padding must be NUL", s[i]);
    char *str = alloc(r, slen + 1, 1);
    if (!str) return 0;
    memcpy(str, s, slen);
    *(char **)member(elem, f->member) = str;
    *(uint32_t *)member(elem, f->count) = (uint32_t)(len - slen);
    r->pos += len;
    return 1;
}

/* The NEB: the NIFF 2.0 fields (in a 2.0 file), then the rest as bytes. */
static int read_neb(rd *r, const niffi_type *t, const niffi_field **pf, void *elem, sctx *c)
{
    const niffi_field *f = *pf;
    if (c->neb > r->end - r->pos) return ext_too_big(r, c, 1, r->end - r->pos);
    bound saved;
    /* a cut-off NIFF 2.0 field is reported where it would be */
    narrow(r, c->neb, NIFF_E_NEB_SHORT, NULL, 0, 0, &saved);
    for (f++; f->kind != NIFFI_NEB_END; f++)
        if (r->niff2 && !read_field(r, t, f, elem, c)) return 0;
    niffi_path_push(&r->path, f->name, NIFFI_PATH_NO_INDEX);
    if (!read_blob(r, member(elem, f->member), r->end - r->pos)) return 0;
    niffi_path_pop(&r->path);
    widen(r, &saved);
    *pf = f;
    return 1;
}

static int read_size_field(rd *r, const niffi_type *t, const niffi_field *f, void *elem, sctx *c)
{
    size_t at = r->pos;
    uint32_t v;
    if (!get_u32(r, &v)) return 0;
    *(uint32_t *)member(elem, f->member) = v;
    if (v < r->pos - c->start || v - (r->pos - c->start) > r->end - r->pos)
        return fail_at(r, t->size_code, at,
                       "%u bytes does not fit: %zu bytes from the %s's start to the end of %s", v,
                       r->end - c->start, t->name,
                       r->end_code == NIFF_E_TRUNCATED ? "the data" : "its container");
    c->bounded = 1;
    c->size = v;
    c->size_offset = at;
    c->size_name = f->name;
    narrow(r, c->start + v - r->pos, t->size_code, f->name, at, r->path.depth - 1, &c->saved);
    return 1;
}

static int read_field(rd *r, const niffi_type *t, const niffi_field *f, void *elem, sctx *c)
{
    uint32_t v;
    niffi_path_push(&r->path, f->name, NIFFI_PATH_NO_INDEX);
    switch (f->kind) {
    case NIFFI_TAG: {
        size_t at = r->pos;
        if (!get_u32(r, &v)) return 0;
        if (v != f->arg)
            return fail_at(r, NIFF_E_BAD_TAG, at, "0x%08x, expected 0x%08x (%s)", v, f->arg,
                           t->name);
        break;
    }
    case NIFFI_VTAG:
    case NIFFI_U32:
    case NIFFI_F32: /* floats are kept as their bits: memcpy, never arithmetic */
    case NIFFI_HSIZE:
        if (!get_u32(r, &v)) return 0;
        memcpy(member(elem, f->member), &v, 4);
        break;
    case NIFFI_NEBSIZE:
    case NIFFI_UEBSIZE:
        if (!get_u32(r, &v)) return 0;
        *(uint32_t *)member(elem, f->member) = v;
        if (f->kind == NIFFI_NEBSIZE)
            c->neb = v, c->neb_at = r->pos - 4;
        else
            c->ueb = v, c->ueb_at = r->pos - 4;
        break;
    case NIFFI_SIZE:
        if (!read_size_field(r, t, f, elem, c)) return 0;
        break;
    case NIFFI_ARR_U32:
    case NIFFI_ARR_F32:
        if (!read_words(r, member(elem, f->member), niffi_field_count(f, elem))) return 0;
        break;
    case NIFFI_INLINE_U32:
        for (uint32_t i = 0; i < f->arg; i++)
            if (!get_u32(r, (uint32_t *)member(elem, f->member) + i)) return 0;
        break;
    case NIFFI_RECS:
    case NIFFI_INLINE_RECS: {
        uint32_t n = f->kind == NIFFI_RECS ? niffi_field_count(f, elem) : f->arg;
        size_t rb = niffi_record_bytes(f->type);
        if (!check_count(r, n, rb)) return 0;
        uint8_t *arr = member(elem, f->member);
        if (f->kind == NIFFI_RECS) {
            *(void **)arr = NULL;
            if (!n) break;
            arr = niffi_record_is_flat(f->type) ? alloc_filled(r, n, f->type->struct_size)
                                                : alloc(r, n, f->type->struct_size);
            if (!arr) return 0;
            *(void **)member(elem, f->member) = arr;
        }
        niffi_path_pop(&r->path);
        if (niffi_record_is_flat(f->type)) {
            /* the struct is the record's words in order: decode in one pass
             * (the count check above made sure they are all there) */
            size_t words = (size_t)n * (rb / 4);
            niffi_be32_words(arr, r->data + r->pos, words);
            r->pos += 4 * words;
            return 1;
        }
        for (uint32_t i = 0; i < n; i++) {
            niffi_path_push(&r->path, f->name, i);
            if (!read_struct(r, f->type, arr + i * f->type->struct_size)) return 0;
            niffi_path_pop(&r->path);
        }
        return 1;
    }
    case NIFFI_ELEMS:
    case NIFFI_VARIANT:
    case NIFFI_RAW_ELEMS: niffi_path_pop(&r->path); return read_elems(r, f, elem, c);
    case NIFFI_SIZEARR:
        if (!read_size_array(r, t, f, elem, c)) return 0;
        break;
    case NIFFI_NEB: niffi_path_pop(&r->path); return 0; /* handled by read_struct */
    case NIFFI_NEB_END: break;
    case NIFFI_UEB:
        if (c->ueb > r->end - r->pos) {
            niffi_path_pop(&r->path);
            return ext_too_big(r, c, 0, r->end - r->pos);
        }
        if (!read_blob(r, member(elem, f->member), c->ueb)) return 0;
        break;
    case NIFFI_REFAREA: niffi_path_pop(&r->path); return read_ref_area(r, f, elem);
    case NIFFI_TEXAREA: niffi_path_pop(&r->path); return read_tex_area(r, f, elem);
    case NIFFI_REST_BYTES: {
        size_t n = 0;
        if (!rest_before_ext(r, c, &n) || !read_blob(r, member(elem, f->member), n)) return 0;
        break;
    }
    case NIFFI_REST_WORDS:
        if (!read_rest_words(r, f, elem, c)) return 0;
        break;
    case NIFFI_NAME:
        if (!read_name(r, f, elem)) return 0;
        break;
    case NIFFI_END: break;
    }
    niffi_path_pop(&r->path);
    return 1;
}

/* The fast path of read_struct: a one-word field that is there and right,
 * or an empty extension block, read without touching the path (1). Else 0,
 * and read_field reads it, or says what is wrong, from the same position. */
static int read_plain(rd *r, const niffi_field **pf, void *elem, sctx *c)
{
    const niffi_field *f = *pf;
    if (f->kind == NIFFI_NEB) {
        if (c->neb != 0 || f[1].kind != NIFFI_NEB_END) return 0;
        *(niff_blob *)member(elem, f[1].member) = (niff_blob){0};
        *pf = f + 1;
        return 1;
    }
    if (f->kind == NIFFI_UEB) {
        if (c->ueb != 0) return 0;
        *(niff_blob *)member(elem, f->member) = (niff_blob){0};
        return 1;
    }
    if (r->end - r->pos < 4) return 0;
    uint32_t v = niffi_be32(r->data + r->pos);
    switch (f->kind) {
    case NIFFI_TAG:
        if (v != f->arg) return 0;
        break;
    case NIFFI_VTAG:
    case NIFFI_U32:
    case NIFFI_F32:
    case NIFFI_HSIZE: memcpy(member(elem, f->member), &v, 4); break;
    case NIFFI_NEBSIZE:
        *(uint32_t *)member(elem, f->member) = v;
        c->neb = v, c->neb_at = r->pos;
        break;
    case NIFFI_UEBSIZE:
        *(uint32_t *)member(elem, f->member) = v;
        c->ueb = v, c->ueb_at = r->pos;
        break;
    default: return 0;
    }
    r->pos += 4;
    return 1;
}

static int read_struct(rd *r, const niffi_type *t, void *elem)
{
    sctx c;
    memset(&c, 0, sizeof c);
    c.start = r->pos;
    if (t->offset_member != NIFFI_NO_MEMBER)
        *(uint32_t *)member(elem, t->offset_member) = (uint32_t)r->pos;
    for (const niffi_field *f = t->fields; f->kind != NIFFI_END; f++) {
        if (read_plain(r, &f, elem, &c)) continue;
        if (f->kind == NIFFI_NEB) {
            if (!read_neb(r, t, &f, elem, &c)) return 0;
            continue;
        }
        if (!read_field(r, t, f, elem, &c)) return 0;
    }
    if (c.bounded) {
        if (r->pos != r->end) {
            niffi_path_push(&r->path, c.size_name, NIFFI_PATH_NO_INDEX);
            return fail_at(r, t->size_code, c.size_offset,
                           "%s size says %u bytes, its contents take %zu", t->name, c.size,
                           r->pos - c.start);
        }
        widen(r, &c.saved);
    }
    return 1;
}

/* ---- top level ------------------------------------------------------------ */

static int find_list(uint32_t tag, niff_list_id *id)
{
    for (int i = 0; i < NIFF_LIST_COUNT; i++)
        if (niffi_lists[i].tag == tag) {
            *id = (niff_list_id)i;
            return 1;
        }
    return 0;
}

/* The list at r->pos, into the model; `seen` marks the lists read. */
static int read_list_at(rd *r, int *seen)
{
    niff_file *f = r->f;
    niffi_path_reset(&r->path);
    r->list_start = r->pos;
    r->list_id = -1;
    if (!need(r, 4)) return 0;
    uint32_t tag = niffi_be32(r->data + r->pos);
    niff_list_id id;
    if (!find_list(tag, &id))
        return fail_at(r, NIFF_E_UNKNOWN_LIST, r->pos, "0x%08x is not a list tag", tag);
    const niffi_list_desc *d = &niffi_lists[id];
    niffi_path_push(&r->path, d->name, NIFFI_PATH_NO_INDEX);
    if (seen[id])
        return fail_at(r, NIFF_E_DUPLICATE_LIST, r->pos, "%s appears a second time", d->name);
    if (id >= NIFF_LIST_FIRST_NIFF2 && !r->niff2)
        return fail_at(r, NIFF_E_NIFF2_LIST_IN_NIFF1, r->pos,
                       "%s is a NIFF 2.0 list, but the version is 0x%08x", d->name,
                       f->file_header.version);
    seen[id] = 1;
    r->list_id = (int)id;
    if (!read_struct(r, d->type, (uint8_t *)f + d->model_member)) return 0;
    f->list_order[f->list_order_num++] = id;
    return 1;
}

static int read_lists(rd *r)
{
    int seen[NIFF_LIST_COUNT] = {0};
    while (!r->failed && r->pos < r->end)
        if (!read_list_at(r, seen)) return 0;
    return !r->failed;
}

static void resolve_opts(const niff_read_opts *o, niff_read_opts *out)
{
    memset(out, 0, sizeof *out);
    if (o) *out = *o;
    if (!out->max_file_size) out->max_file_size = NIFF_DEFAULT_MAX_FILE_SIZE;
    if (!out->max_count) out->max_count = NIFF_DEFAULT_MAX_COUNT;
    if (!out->max_alloc) out->max_alloc = NIFF_DEFAULT_MAX_ALLOC;
}

/* What a file that is not NIFF at all is, from its first bytes, for a
 * message better than a bad version (NULL: nothing known). */
static const char *foreign_format(const uint8_t *d, size_t n)
{
    static const struct {
        const char *magic;
        size_t len;
        const char *what;
    } known[] = {
        {"glTF", 4, "glTF binary"},
        {"Kaydara FBX Binary", 18, "FBX binary"},
        {"PK\x03\x04", 4, "ZIP archive"},
        {"\x89PNG\r\n\x1a\n", 8, "PNG image"},
        {"\xff\xd8\xff", 3, "JPEG image"},
        {"\x1f\x8b", 2, "gzip data"},
        {"\x7f"
         "ELF",
         4, "ELF executable"},
        {"%PDF", 4, "PDF document"},
        {"xof ", 4, "DirectX .x model"},
        {"NVF", 3, "NVF file"},
    };
    for (size_t i = 0; i < sizeof known / sizeof known[0]; i++)
        if (n >= known[i].len && memcmp(d, known[i].magic, known[i].len) == 0) return known[i].what;
    /* text: the first bytes (up to 64) printable ASCII, tabs or line ends */
    size_t m = n < 64 ? n : 64;
    for (size_t i = 0; i < m; i++)
        if (!((d[i] >= 0x20 && d[i] < 0x7f) || d[i] == '\t' || d[i] == '\n' || d[i] == '\r'))
            return NULL;
    if (m >= 4) return d[0] == '{' || d[0] == '[' ? "JSON text (a .gltf?)" : "text";
    return NULL;
}

static int read_file_header(rd *r)
{
    niff_file_header *h = &r->f->file_header;
    niffi_path_push(&r->path, "FileHeader", NIFFI_PATH_NO_INDEX);
    if (r->size < 4) {
        niffi_path_push(&r->path, "version", NIFFI_PATH_NO_INDEX);
        return out_of_bytes(r, 4);
    }
    uint32_t version = niffi_be32(r->data);
    uint32_t niff = NIFF_VERSION_NIFF(version);
    const char *foreign = foreign_format(r->data, r->size);
    if (niff != NIFF_VERSION_1_0 && niff != NIFF_VERSION_2_0 && foreign)
        return fail_at(r, NIFF_E_NOT_NIFF, 0, "not a NIFF file (looks like %s)", foreign);
    if (niff != NIFF_VERSION_1_0 && niff != NIFF_VERSION_2_0) {
        niffi_path_push(&r->path, "version", NIFFI_PATH_NO_INDEX);
        return fail_at(r, NIFF_E_VERSION, 0,
                       "0x%08x: NIFF version 0x%04x, expected 0x0100 or 0x0200", version, niff);
    }
    r->niff2 = niff == NIFF_VERSION_2_0;
    r->version_ok = 1;
    if (!read_struct(r, &niffi_t_file_header, h)) return 0;
    r->header_read = 1;
    r->list_start = h->file_header_num_byte;
    niffi_path_reset(&r->path);
    niffi_path_push(&r->path, "FileHeader", NIFFI_PATH_NO_INDEX);
    niffi_path_push(&r->path, "file_size", NIFFI_PATH_NO_INDEX);
    if (h->file_size > r->size)
        return fail_at(r, NIFF_E_FILE_SIZE, 4, "%u, but the data is only %zu bytes", h->file_size,
                       r->size);
    if (h->file_size < r->size)
        return fail_at(r, NIFF_E_TRAILING_BYTES, h->file_size, "%zu bytes after file_size %u",
                       r->size - h->file_size, h->file_size);
    return 1;
}

/* The model of `data`; with `extent` (niff_read_prefix), what read whole
 * before a fault after the FileHeader, and how far the reading went. */
static void read_on(rd *r, const niffi_split *sp, const niff_error *first, niffi_salvage *out);

static niff_file *read_model(const void *data, size_t size, const niff_read_opts *opts,
                             niff_error *err, niff_read_extent *extent, niffi_salvage *salvage)
{
    if (extent) extent->complete = extent->read = 0;
    niffi_error_clear(err);
    niff_read_opts o;
    resolve_opts(opts, &o);
    if (!data && size) {
        niffi_error_set(err, NIFF_E_INVALID_ARGUMENT, 0, 0, "", "data is NULL");
        return NULL;
    }
    if (size > o.max_file_size || size > UINT32_MAX) {
        niffi_error_set(err, NIFF_E_LIMIT_FILE_SIZE, 0, 0, "",
                        "%zu bytes exceeds the max_file_size limit %zu", size, o.max_file_size);
        return NULL;
    }
    niffi_arena *arena = niffi_arena_new(o.max_alloc, &o.allocator);
    niff_file *f = arena ? niffi_arena_alloc(arena, sizeof *f) : NULL;
    if (!f) {
        if (arena && niffi_arena_over_budget(arena))
            niffi_error_set(err, NIFF_E_LIMIT_ALLOC, 0, 0, "",
                            "max_alloc %zu is less than the model's own %zu bytes", o.max_alloc,
                            sizeof *f);
        else
            niffi_error_set(err, NIFF_E_OUT_OF_MEMORY, 0, 0, "", "out of memory");
        niffi_arena_free(arena);
        return NULL;
    }
    f->arena_ = arena;
    rd r;
    memset(&r, 0, sizeof r);
    r.data = data;
    r.size = size;
    r.end = size;
    r.end_code = NIFF_E_TRUNCATED;
    r.f = f;
    r.err = err;
    r.max_count = o.max_count;
    r.list_id = -1;
    if (salvage) {
        niffi_split sp;
        niff_error e;
        if (!read_file_header(&r) && !r.version_ok) {
            niff_free(f);
            return NULL;
        }
        if (niffi_split_lists(data, size, &sp, &e) != 0) {
            niff_free(f);
            return NULL;
        }
        read_on(&r, &sp, salvage->first, salvage);
        return f;
    }
    if (!read_file_header(&r) || !read_lists(&r)) {
        if (extent) {
            size_t got =
                err->has_offset && err->offset + (size_t)4 > r.pos ? err->offset + 4 : r.pos;
            extent->read = (uint32_t)(got < size ? got : size);
            extent->complete = r.header_read ? (uint32_t)r.list_start : 0;
        }
        if (extent && r.header_read && err->code != NIFF_E_OUT_OF_MEMORY) {
            /* the list that failed is left out, as if never read */
            if (r.list_id >= 0)
                memset((uint8_t *)f + niffi_lists[r.list_id].model_member, 0,
                       niffi_lists[r.list_id].type->struct_size);
            return f;
        }
        niff_free(f);
        return NULL;
    }
    if (extent) extent->complete = extent->read = (uint32_t)size;
    return f;
}

niff_file *niff_read_memory(const void *data, size_t size, const niff_read_opts *opts,
                            niff_error *err)
{
    return read_model(data, size, opts, err, NULL, NULL);
}

niff_file *niff_read_prefix(const void *data, size_t size, const niff_read_opts *opts,
                            niff_read_extent *extent, niff_error *err)
{
    niff_read_extent own_extent;
    niff_error own;
    return read_model(data, size, opts, err ? err : &own, extent ? extent : &own_extent, NULL);
}

void niff_free(niff_file *file)
{
    if (file) niffi_arena_free(file->arena_);
}

/* ---- reading on past a damaged list (niff check) ----------------------------- */

static int in_part(const niffi_part *p, const niff_error *e)
{
    return e && e->has_offset && e->offset >= p->start && e->offset - p->start < p->size;
}

/* Every list of the split but the one the first fault is in, each from its
 * own start with the whole data as its bound, as read_lists would. */
static void read_on(rd *r, const niffi_split *sp, const niff_error *first, niffi_salvage *out)
{
    int seen[NIFF_LIST_COUNT] = {0};
    for (int i = 0; i < sp->part_num; i++) {
        const niffi_part *p = &sp->part[i];
        if (p->kind != NIFFI_PART_LIST) continue;
        out->lists++;
        if (in_part(p, first)) {
            out->damaged[out->damaged_num++] = p->list;
            continue;
        }
        niff_error *e = &out->fault[out->fault_num];
        niffi_error_clear(e);
        r->err = e;
        r->failed = 0;
        r->pos = p->start;
        r->end = r->size;
        r->end_code = NIFF_E_TRUNCATED;
        r->end_size_name = NULL;
        r->end_depth = 0;
        if (read_list_at(r, seen)) continue;
        if (r->list_id >= 0)
            memset((uint8_t *)r->f + niffi_lists[r->list_id].model_member, 0,
                   niffi_lists[r->list_id].type->struct_size);
        out->damaged[out->damaged_num++] = r->list_id >= 0 ? (niff_list_id)r->list_id : p->list;
        out->fault_num++;
        if (e->code == NIFF_E_OUT_OF_MEMORY || e->code == NIFF_E_LIMIT_ALLOC) {
            out->incomplete = 1;
            return;
        }
    }
}

niff_file *niffi_read_salvage(const void *data, size_t size, const niff_read_opts *opts,
                              const niff_error *first, niffi_salvage *out)
{
    memset(out, 0, sizeof *out);
    out->first = first;
    niff_error e; /* what reading the FileHeader again finds: `first` already says it */
    return read_model(data, size, opts, &e, NULL, out);
}
