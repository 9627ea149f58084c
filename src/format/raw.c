/* niff_raw_walk(): the words of a file, split into its FileHeader, lists
 * and elements, with the header words named by the layout tables of
 * schema.c; and niffi_split_lists(), where those lists lie.
 *
 * Nothing here trusts a count or a size: every one is held against the
 * bytes of the part it is in, and a field whose count comes from a word
 * that was not decoded is not named (the rest of the part is shown as
 * unnamed words). The NintendoExtensionBlock and UserExtensionBlock of a
 * structure are found from its end, by their size words. */
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "format/layout.h"
#include "format/raw.h"
#include "niff/raw.h"
#include "util/be.h"
#include "util/error.h"

#define RAW_MAX_DEPTH 8 /* FileHeader or list, element, part of an element, ... */
#define RAW_MAX_KNOWN 96
#define RAW_CHUNK     16 /* bytes of unnamed words per row */
/* The decoded words of a structure live on the stack (no allocation, so
 * the walk needs no allocator); every model struct is smaller. A larger
 * one would be shown unnamed. */
#define RAW_STRUCT_MAX 1024
#define AFTER_THE_LIST "(after the lists)"

typedef struct rw {
    const uint8_t *d;
    size_t size;
    const niff_raw_visitor *v;
    int niff2;
    int rc;
    const struct niffi_split *split; /* the notes of part `pending` go after its begin */
    const struct niffi_part *pending;
} rw;

/* One structure being walked: its words decoded into a zeroed model struct
 * (so that the schema's count helpers work on it), and which members hold
 * decoded words. */
typedef struct rs {
    const niffi_type *t;
    uint8_t *elem;
    uint16_t known[RAW_MAX_KNOWN];
    int known_num;
    uint32_t neb, ueb;
    int has_neb, has_ueb;
    int sa_num;
    uint16_t sa_member[2];
    uint32_t sa_at[2], sa_num_entries[2];
} rs;

#define CALL(w, cb, ...) \
    ((w)->rc == 0 && (w)->v && (w)->v->cb ? ((w)->rc = (w)->v->cb(__VA_ARGS__)) : 0)

static void note(rw *w, uint32_t offset, const char *fmt, ...) NIFFI_PRINTF(3, 4);

static void note(rw *w, uint32_t offset, const char *fmt, ...)
{
    if (w->rc || !w->v || !w->v->note) return;
    char msg[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    w->rc = w->v->note(w->v->user, offset, msg);
}

static void named(rw *w, size_t at, const char *name, uint32_t index)
{
    CALL(w, field, w->v->user, (uint32_t)at, w->d + at, name, index);
}

/* Bytes [from, to) as rows of up to four words, the area `name` (or NULL). */
static void area(rw *w, size_t from, size_t to, const char *name)
{
    for (size_t at = from; at < to && !w->rc; at += RAW_CHUNK) {
        size_t n = to - at < RAW_CHUNK ? to - at : RAW_CHUNK;
        CALL(w, words, w->v->user, (uint32_t)at, w->d + at, (uint32_t)n, name);
    }
}

static int is_known(const rs *s, uint16_t member)
{
    if (member == NIFFI_NO_MEMBER) return 1;
    for (int i = 0; i < s->known_num; i++)
        if (s->known[i] == member) return 1;
    return 0;
}

/* A word of field f into the struct. */
static void decode(rs *s, const niffi_field *f, uint32_t v)
{
    if (f->member == NIFFI_NO_MEMBER || (size_t)f->member + 4 > s->t->struct_size) return;
    memcpy(s->elem + f->member, &v, 4);
    if (s->known_num < RAW_MAX_KNOWN) s->known[s->known_num++] = f->member;
}

static void walk_struct(rw *w, const niffi_type *t, const char *name, uint32_t index, size_t start,
                        size_t end, int depth, void *keep);
static void part_notes(rw *w, const niffi_split *s, const niffi_part *p);

/* The size of element i of an array at `at` within `end`: its size array's
 * entry, else its own size word (the third of every element). */
static uint32_t elem_size(const rw *w, const rs *s, const niffi_field *f, uint32_t i, size_t at,
                          size_t end)
{
    for (int k = 0; k < s->sa_num; k++)
        if (s->sa_member[k] == f->member && i < s->sa_num_entries[k])
            return niffi_be32(w->d + s->sa_at[k] + 4 * (size_t)i);
    return end - at >= 12 ? niffi_be32(w->d + at + 8) : 0;
}

static int walk_elems(rw *w, rs *s, const niffi_field *f, size_t *pos, size_t end, int depth)
{
    if (!is_known(s, f->count) || !is_known(s, f->count2)) return 0;
    uint32_t n = niffi_field_count(f, s->elem);
    for (uint32_t i = 0; i < n && !w->rc; i++) {
        size_t at = *pos, left = end - at;
        uint32_t size = elem_size(w, s, f, i, at, end);
        if (size < 4 || size > left) {
            note(w, (uint32_t)at, "%s[%u] of %u: its size %u %s", f->name, i, n, size,
                 size < 4 ? "is too small to split by" : "runs past its container");
            return 0;
        }
        if (depth + 1 >= RAW_MAX_DEPTH || f->kind == NIFFI_RAW_ELEMS) {
            CALL(w, begin, w->v->user, f->name, i, f->kind == NIFFI_RAW_ELEMS ? "bytes" : "?",
                 (uint32_t)at, size);
            area(w, at, at + size, NULL);
            CALL(w, end, w->v->user);
        } else {
            const niffi_type *et = f->type;
            if (f->kind == NIFFI_VARIANT)
                et = niffi_variant_type(f->variants, niffi_be32(w->d + at));
            if (et) {
                walk_struct(w, et, f->name, i, at, at + size, depth + 1, NULL);
            } else {
                CALL(w, begin, w->v->user, f->name, i, "?", (uint32_t)at, size);
                note(w, (uint32_t)at, "tag 0x%08x is not a known %s tag", niffi_be32(w->d + at),
                     f->variants[0].type->name);
                area(w, at, at + size, NULL);
                CALL(w, end, w->v->user);
            }
        }
        *pos += size;
    }
    return 1;
}

/* Names words of field f from *pos; 0 when it cannot (an undecoded count, a
 * kind that is not a run of words, not enough bytes): the caller shows the
 * rest unnamed. */
static int walk_field(rw *w, rs *s, const niffi_field *f, size_t *pos, size_t end, int depth)
{
    size_t left = end - *pos;
    uint32_t n;
    if (niffi_is_word_field(f->kind)) {
        if (left < 4) return 0;
        uint32_t v = niffi_be32(w->d + *pos);
        decode(s, f, v);
        if (f->kind == NIFFI_NEBSIZE) s->neb = v, s->has_neb = 1;
        if (f->kind == NIFFI_UEBSIZE) s->ueb = v, s->has_ueb = 1;
        named(w, *pos, f->name, NIFF_NONE);
        *pos += 4;
        return 1;
    }
    switch (f->kind) {
    case NIFFI_INLINE_U32: n = f->arg; break;
    case NIFFI_ARR_U32:
    case NIFFI_ARR_F32:
        if (f->count_fn || !is_known(s, f->count) || !is_known(s, f->count2)) return 0;
        n = niffi_field_count(f, s->elem);
        break;
    case NIFFI_SIZEARR: {
        const niffi_field *target = niffi_sizearr_target(s->t, f);
        if (target->kind == NIFFI_END || !is_known(s, target->count) ||
            !is_known(s, target->count2) || s->sa_num >= 2)
            return 0;
        n = niffi_field_count(target, s->elem);
        if (n > left / 4) return 0;
        s->sa_member[s->sa_num] = target->member;
        s->sa_at[s->sa_num] = (uint32_t)*pos;
        s->sa_num_entries[s->sa_num++] = n;
        break;
    }
    case NIFFI_ELEMS:
    case NIFFI_VARIANT:
    case NIFFI_RAW_ELEMS: return walk_elems(w, s, f, pos, end, depth);
    default: return 0;
    }
    if (n > left / 4) {
        note(w, (uint32_t)*pos, "%s: %u words do not fit in the %zu bytes left", f->name, n, left);
        return 0;
    }
    for (uint32_t i = 0; i < n && !w->rc; i++, *pos += 4) named(w, *pos, f->name, i);
    return 1;
}

/* The NIFF 2.0 fields of the NEB at [at, end), then the rest of it. */
static void walk_neb(rw *w, rs *s, const niffi_field *f, size_t at, size_t end, int depth)
{
    int naming = w->niff2;
    for (f++; f->kind != NIFFI_NEB_END && f->kind != NIFFI_END; f++)
        if (naming && !walk_field(w, s, f, &at, end, depth)) naming = 0;
    area(w, at, end, "nintendo_extension_block");
}

static void walk_struct(rw *w, const niffi_type *t, const char *name, uint32_t index, size_t start,
                        size_t end, int depth, void *keep)
{
    rs s;
    memset(&s, 0, sizeof s);
    s.t = t;
    _Alignas(max_align_t) uint8_t buf[RAW_STRUCT_MAX];
    s.elem = keep ? keep : buf;
    int nameable = keep || t->struct_size <= sizeof buf;
    if (!keep && nameable) memset(buf, 0, t->struct_size);
    CALL(w, begin, w->v->user, name, index, t->name, (uint32_t)start, (uint32_t)(end - start));
    if (w->pending) {
        const niffi_part *p = w->pending;
        w->pending = NULL;
        part_notes(w, w->split, p);
    }
    size_t pos = start;
    const niffi_field *f = t->fields;
    int stopped = 0;
    for (; f->kind != NIFFI_END && f->kind != NIFFI_NEB && f->kind != NIFFI_UEB; f++)
        if (!nameable || !walk_field(w, &s, f, &pos, end, depth)) {
            stopped = 1;
            break;
        }
    while (f->kind != NIFFI_END && f->kind != NIFFI_NEB && f->kind != NIFFI_UEB) f++;
    if (depth > 0)
        for (const niffi_field *g = t->fields; niffi_is_word_field(g->kind); g++)
            if (g->kind == NIFFI_SIZE && is_known(&s, g->member) &&
                niffi_get_u32(s.elem, g->member) != end - start)
                note(w, (uint32_t)start, "%s says %u bytes; split by %u", g->name,
                     niffi_get_u32(s.elem, g->member), (unsigned)(end - start));
    /* the extension blocks end the structure */
    size_t left = end - pos, neb_at = end, ueb_at = end;
    if (s.has_neb && s.has_ueb && (size_t)s.neb + s.ueb <= left) {
        ueb_at = end - s.ueb;
        neb_at = ueb_at - s.neb;
    } else if (s.has_neb || s.has_ueb) {
        note(w, (uint32_t)pos, "extension block sizes %u + %u do not fit in the %zu bytes left",
             s.neb, s.ueb, left);
        /* every field before the NEB named: it starts here, and the rest is the UEB */
        if (!stopped && s.neb <= left) neb_at = pos, ueb_at = pos + s.neb;
    }
    area(w, pos, neb_at, NULL);
    if (f->kind == NIFFI_NEB && neb_at < ueb_at) walk_neb(w, &s, f, neb_at, ueb_at, depth);
    area(w, ueb_at, end, "user_extension_block");
    CALL(w, end, w->v->user);
}

/* ---- the split ------------------------------------------------------------- */

static int find_list(uint32_t tag, niff_list_id *id)
{
    for (int i = 0; i < NIFF_LIST_COUNT; i++)
        if (niffi_lists[i].tag == tag) {
            *id = (niff_list_id)i;
            return 1;
        }
    return 0;
}

static uint32_t head_size(const niffi_split *s, niff_list_id id)
{
    return niffi_get_u32(&s->header, (uint16_t)niffi_lists[id].header_member);
}

/* Does a list (or the end of the data) start at `at`? */
static int list_starts(const uint8_t *d, size_t size, size_t at)
{
    niff_list_id id;
    return at == size || (at < size && size - at >= 4 && find_list(niffi_be32(d + at), &id));
}

/* The size of the list at `pos`: its own list_size and the FileHeader's
 * num_byte when they agree; else the one after which the next list (or the
 * end of the data) starts, the FileHeader's first. */
static uint32_t choose_size(const uint8_t *d, size_t size, size_t pos, niffi_part *p, int own_ok)
{
    int head_ok = p->head >= 12;
    own_ok = own_ok && p->own >= 12;
    if (own_ok && head_ok && p->own == p->head) return p->head;
    if (own_ok && head_ok) p->flags |= NIFFI_PART_SIZES_DISAGREE;
    if (head_ok && (!own_ok || p->head <= size - pos) && list_starts(d, size, pos + p->head))
        return p->head;
    if (own_ok && p->own <= size - pos && list_starts(d, size, pos + p->own)) {
        p->flags |= NIFFI_PART_TOOK_OWN;
        return p->own;
    }
    if (head_ok) return p->head;
    if (own_ok) {
        p->flags |= NIFFI_PART_TOOK_OWN;
        return p->own;
    }
    p->flags |= NIFFI_PART_NO_SIZE;
    return (uint32_t)(size - pos);
}

int niffi_split_lists(const uint8_t *d, size_t size, niffi_split *s, niff_error *err)
{
    memset(s, 0, sizeof *s);
    niffi_error_clear(err);
    if (size < 16) {
        niffi_error_set(err, NIFF_E_TRUNCATED, 1, (uint32_t)(size & ~(size_t)3), "FileHeader",
                        "%zu bytes: a FileHeader starts with 16", size);
        return -1;
    }
    uint32_t version = niffi_be32(d), hsize = niffi_be32(d + 12), niff = NIFF_VERSION_NIFF(version);
    if (hsize < 16 || hsize > size) {
        niffi_error_set(err, NIFF_E_ELEMENT_SIZE, 1, 12, "FileHeader.file_header_num_byte",
                        "%u does not fit in the %zu bytes of data", hsize, size);
        return -1;
    }
    s->niff2 = niff == NIFF_VERSION_2_0 || (niff != NIFF_VERSION_1_0 && hsize >= 136);
    rw w = {d, size, NULL, s->niff2, 0, NULL, NULL};
    walk_struct(&w, &niffi_t_file_header, "FileHeader", NIFF_NONE, 0, hsize, 0, &s->header);
    niffi_part *h = &s->part[s->part_num++];
    *h = (niffi_part){NIFFI_PART_HEADER, NIFF_LIST_SCENE, 0, hsize, hsize, 0, 0, 0, hsize};
    if (niff != NIFF_VERSION_1_0 && niff != NIFF_VERSION_2_0) h->flags |= NIFFI_PART_VERSION;
    if (s->header.file_size != size) h->flags |= NIFFI_PART_FILE_SIZE;
    int used[NIFF_LIST_COUNT] = {0};
    int lists = s->niff2 ? NIFF_LIST_COUNT : NIFF_LIST_FIRST_NIFF2, next = 0;
    size_t pos = hsize;
    while (pos < size && s->part_num < NIFF_LIST_COUNT + 1) {
        niffi_part *p = &s->part[s->part_num];
        memset(p, 0, sizeof *p);
        p->kind = NIFFI_PART_LIST;
        p->start = (uint32_t)pos;
        p->tag = size - pos >= 4 ? niffi_be32(d + pos) : NIFF_NONE;
        p->own = size - pos >= 12 ? niffi_be32(d + pos + 8) : 0;
        niff_list_id id;
        int tag_ok = find_list(p->tag, &id) && !used[id] && (int)id < lists;
        if (!tag_ok) {
            /* the next list the FileHeader names, in the order of the lists */
            while (next < lists && (used[next] || head_size(s, (niff_list_id)next) == 0)) next++;
            if (next == lists) break;
            id = (niff_list_id)next;
            p->flags |= NIFFI_PART_TAG_OTHER;
        }
        used[id] = 1;
        p->list = id;
        p->head = head_size(s, id);
        p->declared = choose_size(d, size, pos, p, tag_ok && size - pos >= 12);
        p->size = p->declared;
        if (p->declared > size - pos) {
            p->flags |= NIFFI_PART_PAST_END;
            p->size = (uint32_t)(size - pos);
        }
        pos += p->size;
        s->part_num++;
    }
    if (pos < size) {
        niffi_part *p = &s->part[s->part_num++];
        memset(p, 0, sizeof *p);
        p->kind = NIFFI_PART_REST;
        p->start = (uint32_t)pos;
        p->size = p->declared = (uint32_t)(size - pos);
    }
    return 0;
}

/* ---- the walk -------------------------------------------------------------- */

static void part_notes(rw *w, const niffi_split *s, const niffi_part *p)
{
    const char *hname = p->kind == NIFFI_PART_LIST ? niffi_lists[p->list].num_byte_name : "";
    if (p->flags & NIFFI_PART_VERSION)
        note(w, 0, "version 0x%08x is neither NIFF 1.0 nor 2.0: read as NIFF %s", s->header.version,
             s->niff2 ? "2.0" : "1.0");
    if (p->flags & NIFFI_PART_FILE_SIZE)
        note(w, 4, "file_size says %u bytes, the data has %zu", s->header.file_size, w->size);
    if (p->flags & NIFFI_PART_TAG_OTHER)
        note(w, p->start, "tag 0x%08x is not the %s tag 0x%08x: placed by FileHeader.%s", p->tag,
             niffi_lists[p->list].name, niffi_lists[p->list].tag, hname);
    if (p->flags & NIFFI_PART_SIZES_DISAGREE)
        note(w, p->start + 8, "its size word says %u bytes, FileHeader.%s %u: split by %s", p->own,
             hname, p->head, p->flags & NIFFI_PART_TOOK_OWN ? "its size word" : "the FileHeader");
    if (p->flags & NIFFI_PART_NO_SIZE)
        note(w, p->start, "neither its size word (%u) nor FileHeader.%s (%u) is a list size",
             p->own, hname, p->head);
    if (p->flags & NIFFI_PART_PAST_END)
        note(w, p->start, "%u bytes from 0x%06x run %u bytes past the end of the data (%zu bytes)",
             p->declared, p->start, p->declared - p->size, w->size);
}

int niff_raw_walk(const void *data, size_t size, const niff_raw_visitor *visitor, niff_error *err)
{
    niffi_split split, *s = &split;
    if (niffi_split_lists(data, size, s, err) != 0) return -1;
    rw w = {data, size, visitor, s->niff2, 0, s, NULL};
    for (int i = 0; i < s->part_num && !w.rc; i++) {
        const niffi_part *p = &s->part[i];
        size_t start = p->start, end = start + p->size;
        if (p->kind == NIFFI_PART_REST) {
            CALL(&w, begin, visitor->user, AFTER_THE_LIST, NIFF_NONE, "bytes", p->start, p->size);
            note(&w, p->start, "%u bytes after the lists the FileHeader names", p->size);
            area(&w, start, end, NULL);
            CALL(&w, end, visitor->user);
            continue;
        }
        const niffi_type *t =
            p->kind == NIFFI_PART_HEADER ? &niffi_t_file_header : niffi_lists[p->list].type;
        w.pending = p;
        walk_struct(&w, t, t->name, NIFF_NONE, start, end, 0, NULL);
    }
    return w.rc;
}
