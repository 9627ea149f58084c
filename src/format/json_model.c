/* JSON -> model by the layout tables (json_model.h). The walk mirrors
 * visit.c field by field: every key the dump writes is read back here. */
#include "format/json_model.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "format/schema.h"
#include "niff/visit.h"
#include "util/arena.h"
#include "util/error.h"

#define JM_MAX_FIELDS 96

/* ---- JSON pointers ---------------------------------------------------------------- */

typedef struct jptr {
    char s[NIFF_PATH_MAX];
    size_t len;
    size_t mark[NIFFI_JSON_MAX_DEPTH + 8];
    int depth;
} jptr;

static void ptr_key(jptr *p, const char *key)
{
    if (p->depth < (int)(sizeof p->mark / sizeof p->mark[0])) p->mark[p->depth] = p->len;
    p->depth++;
    if (p->len + 1 < sizeof p->s) p->s[p->len++] = '/';
    for (const char *c = key; *c && p->len + 2 < sizeof p->s; c++) {
        if (*c == '~' || *c == '/') { /* RFC 6901 */
            p->s[p->len++] = '~';
            p->s[p->len++] = *c == '~' ? '0' : '1';
        } else {
            p->s[p->len++] = *c;
        }
    }
    p->s[p->len] = 0;
}

static void ptr_index(jptr *p, uint32_t i)
{
    char b[16];
    snprintf(b, sizeof b, "%u", (unsigned)i);
    ptr_key(p, b);
}

static void ptr_pop(jptr *p)
{
    if (p->depth == 0) return;
    p->depth--;
    if (p->depth < (int)(sizeof p->mark / sizeof p->mark[0])) p->len = p->mark[p->depth];
    p->s[p->len] = 0;
}

/* ---- the walk ------------------------------------------------------------------------ */

typedef struct jm {
    niff_file *f;
    niff_error *err;
    int failed;
    int niff2;
    jptr ptr;
} jm;

static int fail(jm *m, niff_code code, const char *fmt, ...) NIFFI_PRINTF(3, 4);

static int fail(jm *m, niff_code code, const char *fmt, ...)
{
    if (m->failed) return 0;
    m->failed = 1;
    char msg[NIFF_MESSAGE_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    niffi_error_set(m->err, code, 0, 0, m->ptr.len ? m->ptr.s : "/", "%s", msg);
    return 0;
}

static void *jm_alloc(jm *m, size_t n, size_t size)
{
    size_t bytes;
    if (!niffi_mul_size(n, size, &bytes)) {
        fail(m, NIFF_E_LIMIT_ALLOC, "allocation size overflows");
        return NULL;
    }
    if (bytes == 0) bytes = 1;
    void *p = niffi_arena_alloc(m->f->arena_, bytes);
    if (!p) {
        if (niffi_arena_over_budget(m->f->arena_))
            fail(m, NIFF_E_LIMIT_ALLOC, "model would need more than the max_alloc limit");
        else
            fail(m, NIFF_E_OUT_OF_MEMORY, "out of memory");
    }
    return p;
}

static void *mem(void *elem, uint16_t off)
{
    return (uint8_t *)elem + off;
}

/* A short form of a value for messages: its text, or its kind. */
static const char *shown(const niffi_json *v, char buf[40])
{
    if (v->kind == NIFFI_JSON_NUMBER || v->kind == NIFFI_JSON_STRING) {
        snprintf(buf, 40, v->kind == NIFFI_JSON_STRING ? "\"%.30s\"" : "%.30s", v->str);
        return buf;
    }
    if (v->kind == NIFFI_JSON_TRUE) return "true";
    if (v->kind == NIFFI_JSON_FALSE) return "false";
    return niffi_json_kind_name(v->kind);
}

static int expect_kind(jm *m, const niffi_json *v, niffi_json_kind kind)
{
    char b[40];
    if (v->kind == kind) return 1;
    return fail(m, NIFF_E_JSON_VALUE, "expected %s, got %s", niffi_json_kind_name(kind),
                shown(v, b));
}

/* The member `key` of `obj`; pushes its name onto the pointer (pop it after). */
static const niffi_json *get(jm *m, const niffi_json *obj, const char *key)
{
    ptr_key(&m->ptr, key);
    const niffi_json *v = niffi_json_get(obj, key);
    if (!v) {
        ptr_pop(&m->ptr);
        fail(m, NIFF_E_JSON_MEMBER, "member \"%s\" missing", key);
    }
    return v;
}

/* A uint32_t: the digits of a non-negative integer up to 4294967295. */
static int parse_u32(const niffi_json *v, uint32_t *out)
{
    if (v->kind != NIFFI_JSON_NUMBER || v->len == 0 || v->len > 10) return 0;
    uint64_t x = 0;
    for (size_t i = 0; i < v->len; i++) {
        if (v->str[i] < '0' || v->str[i] > '9') return 0;
        x = x * 10 + (uint64_t)(v->str[i] - '0');
    }
    if (x > UINT32_MAX) return 0;
    *out = (uint32_t)x;
    return 1;
}

static int json_u32(jm *m, const niffi_json *v, uint32_t *out)
{
    char b[40];
    if (parse_u32(v, out)) return 1;
    return fail(m, NIFF_E_JSON_VALUE, "expected an integer 0..4294967295, got %s", shown(v, b));
}

/* A float32 as its bits: a number read as a float (strtof, correctly
 * rounded), or null for a float that is not finite, whose bits the
 * structure's "_nonfinite" object holds under `nf_key`. */
static int json_f32(jm *m, const niffi_json *v, const niffi_json *nonfinite, const char *nf_key,
                    uint32_t *bits)
{
    char b[40];
    if (v->kind == NIFFI_JSON_NULL) {
        const niffi_json *nb = niffi_json_get(nonfinite, nf_key);
        if (nb && parse_u32(nb, bits)) return 1;
        return fail(m, NIFF_E_JSON_VALUE,
                    "null, but the structure's \"_nonfinite\" has no bits for \"%s\"", nf_key);
    }
    if (v->kind != NIFFI_JSON_NUMBER)
        return fail(m, NIFF_E_JSON_VALUE, "expected a number (a float), got %s", shown(v, b));
    errno = 0;
    char *end;
    float x = strtof(v->str, &end);
    if (*end || (errno == ERANGE && (x > 1.0f || x < -1.0f)))
        return fail(m, NIFF_E_JSON_VALUE, "%s is outside the range of a float32", shown(v, b));
    memcpy(bits, &x, 4);
    return 1;
}

static int hex_digit(char c)
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

static int json_hex(jm *m, const niffi_json *v, niff_blob *out)
{
    if (!expect_kind(m, v, NIFFI_JSON_STRING)) return 0;
    if (v->len % 2)
        return fail(m, NIFF_E_JSON_VALUE, "expected hex digits in pairs, got an odd count");
    out->size = (uint32_t)(v->len / 2);
    out->data = NULL;
    if (!out->size) return 1;
    uint8_t *d = jm_alloc(m, out->size, 1);
    if (!d) return 0;
    for (size_t i = 0; i < out->size; i++) {
        int hi = hex_digit(v->str[2 * i]), lo = hex_digit(v->str[2 * i + 1]);
        if (hi < 0 || lo < 0)
            return fail(m, NIFF_E_JSON_VALUE, "expected hex digits, got '%c' at %zu",
                        hi < 0 ? v->str[2 * i] : v->str[2 * i + 1], hi < 0 ? 2 * i : 2 * i + 1);
        d[i] = (uint8_t)(hi << 4 | lo);
    }
    out->data = d;
    return 1;
}

/* A name: the dump writes each byte as one character (0x80-0xff as
 * \u0080-\u00ff), so every character is one byte U+0001..U+00FF. */
static int json_name(jm *m, const niffi_json *v, char **out)
{
    if (!expect_kind(m, v, NIFFI_JSON_STRING)) return 0;
    char *s = jm_alloc(m, v->len + 1, 1);
    if (!s) return 0;
    size_t n = 0;
    const unsigned char *u = (const unsigned char *)v->str;
    for (size_t i = 0; i < v->len;) {
        uint32_t cp = u[i];
        if (cp >= 0xc2 && cp <= 0xc3 && i + 1 < v->len) {
            cp = (cp & 0x1fu) << 6 | (u[i + 1] & 0x3fu);
            i += 2;
        } else if (cp >= 0x80) {
            return fail(m, NIFF_E_JSON_VALUE,
                        "character %zu is beyond U+00FF: a name holds bytes (U+0001..U+00FF)", n);
        } else {
            i++;
        }
        if (cp == 0) return fail(m, NIFF_E_JSON_VALUE, "a name cannot hold U+0000");
        s[n++] = (char)cp;
    }
    s[n] = 0;
    *out = s;
    return 1;
}

/* ---- structures ---------------------------------------------------------------------- */

/* What one structure's arrays said about their counts. */
typedef struct jstruct {
    const niffi_type *t;
    void *elem;
    uint32_t len[JM_MAX_FIELDS];
    unsigned char has_len[JM_MAX_FIELDS];
    int count_changed;
} jstruct;

static int j_struct(jm *m, const niffi_type *t, const niffi_json *obj, void *elem,
                    uint32_t position);

static const char *member_name(const niffi_type *t, uint16_t member)
{
    for (const niffi_field *f = t->fields; f->kind != NIFFI_END; f++)
        if (f->member == member && f->kind == NIFFI_U32) return f->name;
    return "its count";
}

/* An array of `n` items was given for field `f`: its count member becomes n. */
static int set_count(jm *m, jstruct *s, const niffi_field *f, uint32_t n)
{
    size_t idx = (size_t)(f - s->t->fields);
    if (idx < JM_MAX_FIELDS) s->len[idx] = n, s->has_len[idx] = 1;
    if (f->count_fn || f->count == NIFFI_NO_MEMBER) return 1; /* checked at the end */
    uint32_t *c = mem(s->elem, f->count);
    if (f->count2 != NIFFI_NO_MEMBER) {
        uint32_t c2 = *(uint32_t *)mem(s->elem, f->count2);
        if ((uint64_t)*c + c2 == n) return 1;
        return fail(m, NIFF_E_JSON_VALUE,
                    "%u entries, but %s + %s = %u + %u: change them to say which grew", n,
                    member_name(s->t, f->count), member_name(s->t, f->count2), *c, c2);
    }
    if (*c != n) s->count_changed = 1;
    *c = n;
    return 1;
}

/* Every array of the structure has as many entries as its count now says. */
static int check_counts(jm *m, const jstruct *s, const niffi_json *obj)
{
    for (size_t idx = 0; idx < JM_MAX_FIELDS && s->t->fields[idx].kind != NIFFI_END; idx++) {
        const niffi_field *f = &s->t->fields[idx];
        if (!s->has_len[idx]) continue;
        uint32_t want = niffi_field_count(f, s->elem);
        if (want == s->len[idx]) continue;
        ptr_key(&m->ptr, f->name);
        (void)obj;
        if (f->count_fn)
            return fail(m, NIFF_E_JSON_VALUE,
                        "%u entries, but the structure's other fields need %u", s->len[idx], want);
        return fail(m, NIFF_E_JSON_VALUE,
                    "%u entries, but another array counted by %s has %u: give them one length",
                    s->len[idx], member_name(s->t, f->count), want);
    }
    return 1;
}

/* The items of array member `key`; *out the node (its children are the items). */
static const niffi_json *get_array(jm *m, const niffi_json *obj, const char *key)
{
    const niffi_json *a = get(m, obj, key);
    if (!a) return NULL;
    if (!expect_kind(m, a, NIFFI_JSON_ARRAY)) return NULL;
    return a;
}

/* Words of an array member: `n` of them (n NULL: as many as given). */
static int get_words(jm *m, const niffi_json *obj, const char *key, int is_float,
                     const niffi_json *nonfinite, uint32_t **out, uint32_t *n)
{
    const niffi_json *a = get_array(m, obj, key);
    if (!a) return 0;
    *out = NULL;
    if (a->num) {
        *out = jm_alloc(m, a->num, 4);
        if (!*out) return 0;
    }
    uint32_t i = 0;
    for (const niffi_json *v = a->child; v; v = v->next, i++) {
        ptr_index(&m->ptr, i);
        char key_i[96];
        snprintf(key_i, sizeof key_i, "%s[%u]", key, (unsigned)i);
        if (!(is_float ? json_f32(m, v, nonfinite, key_i, &(*out)[i]) : json_u32(m, v, &(*out)[i])))
            return 0;
        ptr_pop(&m->ptr);
    }
    ptr_pop(&m->ptr);
    *n = a->num;
    return 1;
}

/* A scalar word member. */
static int get_u32(jm *m, const niffi_json *obj, const char *key, uint32_t *out)
{
    const niffi_json *v = get(m, obj, key);
    if (!v || !json_u32(m, v, out)) return 0;
    ptr_pop(&m->ptr);
    return 1;
}

static int j_elems(jm *m, jstruct *s, const niffi_field *f, const niffi_json *obj)
{
    const niffi_json *a = get_array(m, obj, f->name);
    if (!a) return 0;
    int inline_recs = f->kind == NIFFI_INLINE_RECS;
    if (inline_recs && a->num != f->arg)
        return fail(m, NIFF_E_JSON_VALUE, "%u entries, expected exactly %u", a->num, f->arg);
    size_t item = f->kind == NIFFI_RECS || inline_recs ? f->type->struct_size : niffi_item_size(f);
    uint8_t *arr = inline_recs ? mem(s->elem, f->member) : NULL;
    if (!inline_recs && a->num) {
        arr = jm_alloc(m, a->num, item);
        if (!arr) return 0;
    }
    if (!inline_recs) *(void **)mem(s->elem, f->member) = arr;
    uint32_t i = 0;
    for (const niffi_json *v = a->child; v; v = v->next, i++) {
        ptr_index(&m->ptr, i);
        void *e = arr + i * item;
        if (f->kind == NIFFI_RAW_ELEMS) {
            if (!json_hex(m, v, e)) return 0;
        } else {
            const niffi_type *t = f->type;
            if (f->kind == NIFFI_VARIANT) {
                const niffi_field *tag_field = &f->variants[0].type->fields[0];
                uint32_t tag;
                if (!expect_kind(m, v, NIFFI_JSON_OBJECT) || !get_u32(m, v, tag_field->name, &tag))
                    return 0;
                t = niffi_variant_type(f->variants, tag);
                if (!t) {
                    ptr_key(&m->ptr, tag_field->name);
                    return fail(m, NIFF_E_JSON_VALUE, "0x%08x is not a known %s tag", tag,
                                f->variants[0].type->name);
                }
            }
            if (!j_struct(m, t, v, e,
                          f->kind == NIFFI_ELEMS || f->kind == NIFFI_VARIANT ? i : NIFF_NONE))
                return 0;
        }
        ptr_pop(&m->ptr);
    }
    ptr_pop(&m->ptr);
    return inline_recs || set_count(m, s, f, a->num);
}

static int j_ref_area(jm *m, const niffi_field *f, const niffi_json *obj, void *elem)
{
    niff_tri_group *g = elem;
    niff_tri_ref_area *a = mem(elem, f->member);
    niffi_area_form form = niffi_ref_area_form(g, f->arg);
    char name[64];
    memset(a, 0, sizeof *a);
    if (form == NIFFI_AREA_FULL_AND_KEY) {
        ptr_key(&m->ptr, "tri_anim_type");
        return fail(m, NIFF_E_JSON_VALUE, "0x%x sets both FULL and KEY for %s", g->tri_anim_type,
                    f->name);
    }
    if (form == NIFFI_AREA_KEY) {
        uint32_t given, n;
        snprintf(name, sizeof name, "%s_anim_key_num", f->name);
        if (!get_u32(m, obj, name, &given)) return 0;
        snprintf(name, sizeof name, "%s_anim_key", f->name);
        if (!get_words(m, obj, name, 0, NULL, &a->anim_key, &n)) return 0;
        a->anim_key_num = n;
    }
    uint32_t want = niffi_ref_area_groups(g, a, f->arg), n;
    snprintf(name, sizeof name, "%s_group_index", f->name);
    if (!get_words(m, obj, name, 0, NULL, &a->group_index, &n)) return 0;
    if (n != want) {
        ptr_key(&m->ptr, name);
        return fail(m, NIFF_E_JSON_VALUE,
                    "%u entries, but the area's form (tri_anim_type 0x%x) needs %u", n,
                    g->tri_anim_type, want);
    }
    return 1;
}

static int j_tex_area(jm *m, const niffi_field *f, const niffi_json *obj, void *elem)
{
    const niff_tex *t = elem;
    niff_tex_data_area *a = mem(elem, f->member);
    const niffi_json *o = get(m, obj, f->name);
    if (!o || !expect_kind(m, o, NIFFI_JSON_OBJECT)) return 0;
    memset(a, 0, sizeof *a);
    if (!get_u32(m, o, "tex_img_width", &a->tex_img_width) ||
        !get_u32(m, o, "tex_img_height", &a->tex_img_height))
        return 0;
    if (t->tex_anim == 0) {
        /* the static form: entry 0 of each tile array, as the reader keeps it */
        uint32_t *w = jm_alloc(m, 8, 4);
        if (!w) return 0;
        a->tex_tile_scale_num = a->tex_tile_offset_num = a->tex_tile_img_num = 1;
        a->tex_tile_scale_key = w + 0, a->tex_tile_offset_key = w + 1, a->tex_tile_img_key = w + 2;
        a->tex_tile_width = w + 3, a->tex_tile_height = w + 4;
        a->tex_tile_offset_x = w + 5, a->tex_tile_offset_y = w + 6, a->tex_tile_img_index = w + 7;
        if (!get_u32(m, o, "tex_tile_width", a->tex_tile_width) ||
            !get_u32(m, o, "tex_tile_height", a->tex_tile_height) ||
            !get_u32(m, o, "tex_offset_x", a->tex_tile_offset_x) ||
            !get_u32(m, o, "tex_offset_y", a->tex_tile_offset_y) ||
            !get_u32(m, o, "tex_img_index", a->tex_tile_img_index))
            return 0;
    } else {
        uint32_t given[3];
        static const char *const num_names[] = {"tex_tile_scale_num", "tex_tile_offset_num",
                                                "tex_tile_img_num"};
        for (int i = 0; i < 3; i++)
            if (!get_u32(m, o, num_names[i], &given[i])) return 0;
        struct {
            const char *name;
            uint32_t **a;
            uint32_t *num;
        } arr[] = {{"tex_tile_scale_key", &a->tex_tile_scale_key, &a->tex_tile_scale_num},
                   {"tex_tile_width", &a->tex_tile_width, &a->tex_tile_scale_num},
                   {"tex_tile_height", &a->tex_tile_height, &a->tex_tile_scale_num},
                   {"tex_tile_offset_key", &a->tex_tile_offset_key, &a->tex_tile_offset_num},
                   {"tex_tile_offset_x", &a->tex_tile_offset_x, &a->tex_tile_offset_num},
                   {"tex_tile_offset_y", &a->tex_tile_offset_y, &a->tex_tile_offset_num},
                   {"tex_tile_img_key", &a->tex_tile_img_key, &a->tex_tile_img_num},
                   {"tex_tile_img_index", &a->tex_tile_img_index, &a->tex_tile_img_num}};
        for (size_t i = 0; i < sizeof arr / sizeof arr[0]; i++) {
            uint32_t n;
            if (!get_words(m, o, arr[i].name, 0, NULL, arr[i].a, &n)) return 0;
            /* the first array of each group sets its count, the others follow it */
            int first = i == 0 || i == 3 || i == 6;
            if (!first && n != *arr[i].num) {
                ptr_key(&m->ptr, arr[i].name);
                return fail(m, NIFF_E_JSON_VALUE, "%u entries, but the arrays beside it have %u", n,
                            *arr[i].num);
            }
            *arr[i].num = n;
        }
    }
    ptr_pop(&m->ptr);
    return 1;
}

/* Is `key` a member the dump writes for structure `t`? */
static int known_key(const jm *m, const niffi_type *t, const char *key)
{
    static const char *const meta[] = {"_type", "_offset", "_nonfinite", "_name_pad",
                                       "_external_name_pad"};
    for (size_t i = 0; i < sizeof meta / sizeof meta[0]; i++)
        if (strcmp(key, meta[i]) == 0) return 1;
    int in_neb = 0;
    for (const niffi_field *f = t->fields; f->kind != NIFFI_END; f++) {
        if (f->kind == NIFFI_NEB) in_neb = 1;
        if (f->kind == NIFFI_NEB_END) in_neb = 0;
        if ((in_neb && !m->niff2) || f->kind == NIFFI_NEB) continue;
        if (f->kind == NIFFI_REFAREA) {
            size_t n = strlen(f->name);
            if (strncmp(key, f->name, n) == 0 &&
                (strcmp(key + n, "_anim_key_num") == 0 || strcmp(key + n, "_anim_key") == 0 ||
                 strcmp(key + n, "_group_index") == 0))
                return 1;
        } else if (strcmp(key, f->name) == 0) {
            return 1;
        }
    }
    return 0;
}

static int is_this_index(const niffi_field *f)
{
    return f->kind == NIFFI_U32 && strncmp(f->name, "this_", 5) == 0;
}

static int j_field(jm *m, jstruct *s, const niffi_field *f, const niffi_json *obj,
                   const niffi_json *nonfinite, uint32_t position)
{
    void *elem = s->elem;
    uint32_t v, n;
    switch (f->kind) {
    case NIFFI_TAG:
        if (!get_u32(m, obj, f->name, &v)) return 0;
        if (v != f->arg) {
            ptr_key(&m->ptr, f->name);
            return fail(m, NIFF_E_JSON_VALUE, "%u, but a %s's tag is %u (0x%08x)", v, s->t->name,
                        f->arg, f->arg);
        }
        return 1;
    case NIFFI_VTAG:
    case NIFFI_U32:
    case NIFFI_SIZE:
    case NIFFI_HSIZE:
    case NIFFI_NEBSIZE:
    case NIFFI_UEBSIZE:
        if (!get_u32(m, obj, f->name, &v)) return 0;
        /* an element's own index is its position (the note says when it moved) */
        if (is_this_index(f) && position != NIFF_NONE) v = position;
        *(uint32_t *)mem(elem, f->member) = v;
        return 1;
    case NIFFI_F32: {
        const niffi_json *j = get(m, obj, f->name);
        if (!j || !json_f32(m, j, nonfinite, f->name, mem(elem, f->member))) return 0;
        ptr_pop(&m->ptr);
        return 1;
    }
    case NIFFI_ARR_U32:
    case NIFFI_ARR_F32:
        return get_words(m, obj, f->name, f->kind == NIFFI_ARR_F32, nonfinite, mem(elem, f->member),
                         &n) &&
               set_count(m, s, f, n);
    case NIFFI_INLINE_U32: {
        uint32_t *w;
        if (!get_words(m, obj, f->name, 0, NULL, &w, &n)) return 0;
        if (n != f->arg) {
            ptr_key(&m->ptr, f->name);
            return fail(m, NIFF_E_JSON_VALUE, "%u entries, expected exactly %u", n, f->arg);
        }
        memcpy(mem(elem, f->member), w, 4 * (size_t)n);
        return 1;
    }
    case NIFFI_REST_WORDS:
        if (!get_words(m, obj, f->name, 0, NULL, mem(elem, f->member), &n)) return 0;
        *(uint32_t *)mem(elem, f->count) = n;
        return 1;
    case NIFFI_RECS:
    case NIFFI_INLINE_RECS:
    case NIFFI_ELEMS:
    case NIFFI_VARIANT:
    case NIFFI_RAW_ELEMS: return j_elems(m, s, f, obj);
    case NIFFI_SIZEARR: {
        /* the sizes of the elements: the writer measures them */
        uint32_t *w;
        return get_words(m, obj, f->name, 0, NULL, &w, &n);
    }
    case NIFFI_NEB_END:
    case NIFFI_UEB:
    case NIFFI_REST_BYTES: {
        const niffi_json *j = get(m, obj, f->name);
        if (!j || !json_hex(m, j, mem(elem, f->member))) return 0;
        ptr_pop(&m->ptr);
        return 1;
    }
    case NIFFI_NAME: {
        const niffi_json *j = get(m, obj, f->name);
        if (!j || !json_name(m, j, mem(elem, f->member))) return 0;
        ptr_pop(&m->ptr);
        return get_u32(m, obj, s->t == &niffi_t_external_name ? "_external_name_pad" : "_name_pad",
                       mem(elem, f->count));
    }
    case NIFFI_REFAREA: return j_ref_area(m, f, obj, elem);
    case NIFFI_TEXAREA: return j_tex_area(m, f, obj, elem);
    case NIFFI_NEB:
    case NIFFI_END: return 1;
    }
    return 1;
}

static int j_struct(jm *m, const niffi_type *t, const niffi_json *obj, void *elem,
                    uint32_t position)
{
    if (!expect_kind(m, obj, NIFFI_JSON_OBJECT)) return 0;
    for (const niffi_json *k = obj->child; k; k = k->next)
        if (!known_key(m, t, k->key)) {
            ptr_key(&m->ptr, k->key);
            return fail(m, NIFF_E_JSON_MEMBER, "\"%s\" is no field of a NIFF %s.0 %s", k->key,
                        m->niff2 ? "2" : "1", t->name);
        }
    const niffi_json *nonfinite = niffi_json_get(obj, "_nonfinite");
    jstruct s;
    memset(&s, 0, sizeof s);
    s.t = t;
    s.elem = elem;
    int in_neb = 0;
    for (const niffi_field *f = t->fields; f->kind != NIFFI_END; f++) {
        if (f->kind == NIFFI_NEB) in_neb = 1;
        if (f->kind == NIFFI_NEB_END) in_neb = 0;
        if (in_neb && !m->niff2) continue;
        if (!j_field(m, &s, f, obj, nonfinite, position)) return 0;
    }
    if (!check_counts(m, &s, obj)) return 0;
    if (s.count_changed) /* elements came or went: the list header size follows them */
        for (const niffi_field *f = t->fields; f->kind != NIFFI_END; f++)
            if (f->kind == NIFFI_HSIZE && f->arg == 0) *(uint32_t *)mem(elem, f->member) = 0;
    return 1;
}

static int find_list(const char *name, niff_list_id *id)
{
    for (int i = 0; i < NIFF_LIST_COUNT; i++)
        if (strcmp(niffi_lists[i].name, name) == 0) {
            *id = (niff_list_id)i;
            return 1;
        }
    return 0;
}

static int j_file(jm *m, const niffi_json *doc)
{
    niff_file *f = m->f;
    if (!expect_kind(m, doc, NIFFI_JSON_OBJECT)) return 0;
    const niffi_json *h = get(m, doc, "FileHeader");
    if (!h) return 0;
    uint32_t version;
    if (!expect_kind(m, h, NIFFI_JSON_OBJECT) || !get_u32(m, h, "version", &version)) return 0;
    uint32_t niff = NIFF_VERSION_NIFF(version);
    if (niff != NIFF_VERSION_1_0 && niff != NIFF_VERSION_2_0) {
        ptr_key(&m->ptr, "version");
        return fail(m, NIFF_E_JSON_VALUE, "0x%08x is neither NIFF 1.0 nor NIFF 2.0", version);
    }
    m->niff2 = niff == NIFF_VERSION_2_0;
    if (!j_struct(m, &niffi_t_file_header, h, &f->file_header, NIFF_NONE)) return 0;
    ptr_pop(&m->ptr);
    int seen[NIFF_LIST_COUNT] = {0};
    for (const niffi_json *k = doc->child; k; k = k->next) {
        if (strcmp(k->key, "_file") == 0 || strcmp(k->key, "FileHeader") == 0) continue;
        niff_list_id id;
        ptr_key(&m->ptr, k->key);
        if (!find_list(k->key, &id))
            return fail(m, NIFF_E_JSON_MEMBER, "\"%s\" is not a list name (SceneList, ...)",
                        k->key);
        if (seen[id]) return fail(m, NIFF_E_JSON_MEMBER, "%s appears twice", k->key);
        if (id >= NIFF_LIST_FIRST_NIFF2 && !m->niff2)
            return fail(m, NIFF_E_JSON_MEMBER, "%s is a NIFF 2.0 list; the version is NIFF 1.0",
                        k->key);
        seen[id] = 1;
        const niffi_list_desc *d = &niffi_lists[id];
        if (!j_struct(m, d->type, k, (uint8_t *)f + d->model_member, NIFF_NONE)) return 0;
        f->list_order[f->list_order_num++] = id;
        ptr_pop(&m->ptr);
    }
    return 1;
}

niff_file *niffi_json_to_model(const niffi_json *doc, size_t max_alloc,
                               const niff_allocator *allocator, niff_error *err)
{
    niffi_error_clear(err);
    niffi_arena *arena = niffi_arena_new(max_alloc ? max_alloc : NIFF_DEFAULT_MAX_ALLOC, allocator);
    niff_file *f = arena ? niffi_arena_alloc(arena, sizeof *f) : NULL;
    if (!f) {
        niffi_error_set(err, NIFF_E_OUT_OF_MEMORY, 0, 0, "", "out of memory");
        niffi_arena_free(arena);
        return NULL;
    }
    f->arena_ = arena;
    jm m;
    memset(&m, 0, sizeof m);
    m.f = f;
    m.err = err;
    if (!j_file(&m, doc)) {
        niff_free(f);
        return NULL;
    }
    return f;
}

/* ---- the written file against the JSON ------------------------------------------------ */

typedef struct jframe {
    const niffi_json *node;
    const niffi_json *next_item; /* inside an array: the next item */
    uint32_t next_index;
} jframe;

typedef struct jd {
    jframe st[NIFFI_JSON_MAX_DEPTH];
    int depth;
    jptr ptr;
    int (*fn)(void *user, const niffi_derived *d);
    void *user;
    niff_error *err;
    int failed;
} jd;

static int jd_fail(jd *d, const char *what)
{
    if (!d->failed)
        niffi_error_set(d->err, NIFF_E_MODEL, 0, 0, d->ptr.s,
                        "internal: the written file has %s where the JSON has not", what);
    d->failed = 1;
    return 1;
}

/* The JSON node of the next item `name`: the next array item, or the member. */
static const niffi_json *jd_next(jd *d, const char *name)
{
    jframe *top = &d->st[d->depth];
    if (top->node->kind == NIFFI_JSON_ARRAY) {
        const niffi_json *v = top->next_item;
        ptr_index(&d->ptr, top->next_index);
        if (v) top->next_item = v->next, top->next_index++;
        return v;
    }
    ptr_key(&d->ptr, name);
    return niffi_json_get(top->node, name);
}

static int jd_push(jd *d, const char *name, niffi_json_kind kind)
{
    const niffi_json *v = jd_next(d, name);
    if (!v || v->kind != kind) return jd_fail(d, name);
    if (d->depth + 1 >= NIFFI_JSON_MAX_DEPTH) return jd_fail(d, "deeper nesting");
    d->depth++;
    d->st[d->depth] = (jframe){v, v->child, 0};
    return 0;
}

static int jd_begin_struct(void *user, const char *name, uint32_t index, const char *type_name,
                           uint32_t offset)
{
    (void)index, (void)type_name, (void)offset;
    return jd_push(user, name, NIFFI_JSON_OBJECT);
}

static int jd_begin_array(void *user, const char *name, uint32_t count)
{
    (void)count;
    return jd_push(user, name, NIFFI_JSON_ARRAY);
}

static int jd_end(void *user)
{
    jd *d = user;
    d->depth--;
    ptr_pop(&d->ptr);
    return 0;
}

static int jd_value(void *user, const char *name, uint32_t index, niff_value_kind kind,
                    const void *value, uint32_t size, uint32_t offset)
{
    jd *d = user;
    (void)index, (void)size;
    const niffi_json *v = jd_next(d, name);
    if (!v) return jd_fail(d, name);
    int rc = 0;
    if (kind == NIFF_VALUE_U32) {
        uint32_t given, written;
        memcpy(&written, value, 4);
        if (!parse_u32(v, &given)) {
            rc = jd_fail(d, "a word");
        } else if (given != written) {
            niffi_derived x;
            snprintf(x.pointer, sizeof x.pointer, "%s", d->ptr.s);
            x.given = given;
            x.written = written;
            x.offset = offset;
            x.is_word = name[0] != '_';
            rc = d->fn(d->user, &x);
        }
    }
    ptr_pop(&d->ptr);
    return rc;
}

int niffi_json_derived(const niffi_json *doc, const niff_file *written,
                       int (*fn)(void *user, const niffi_derived *d), void *user, niff_error *err)
{
    jd d;
    memset(&d, 0, sizeof d);
    d.st[0] = (jframe){doc, NULL, 0};
    d.fn = fn;
    d.user = user;
    d.err = err;
    niff_visitor v = {&d, jd_begin_struct, jd_end, jd_begin_array, jd_end, jd_value};
    int rc = niff_visit(written, &v);
    return rc || d.failed ? -1 : 0;
}
