/* niff_visit(): every field of a model, in file order, by the schema. */
#include <stdio.h>
#include <string.h>

#include "format/layout.h"
#include "niff/visit.h"

typedef struct vis {
    const niff_visitor *v;
    int niff2;
} vis;

#define CALL(cb, ...) ((cb) ? (cb)(__VA_ARGS__) : 0)

static const void *member(const void *elem, uint16_t off)
{
    return (const uint8_t *)elem + off;
}

static int value(vis *s, const char *name, uint32_t index, niff_value_kind kind, const void *p,
                 uint32_t size, uint32_t offset)
{
    return CALL(s->v->value, s->v->user, name, index, kind, p, size, offset);
}

static int words(vis *s, const char *name, niff_value_kind kind, const uint32_t *a, uint32_t n,
                 uint32_t offset)
{
    int rc;
    if ((rc = CALL(s->v->begin_array, s->v->user, name, n))) return rc;
    for (uint32_t i = 0; i < n; i++)
        if (a && (rc = value(s, name, i, kind, &a[i], 4, offset + 4 * i))) return rc;
    return CALL(s->v->end_array, s->v->user);
}

static int visit_struct(vis *s, const niffi_type *t, const void *elem, const char *name,
                        uint32_t index, uint32_t pos);

static int visit_tex_area(vis *s, const niffi_field *f, const void *elem, uint32_t pos)
{
    const niff_tex *t = elem;
    const niff_tex_data_area *a = member(elem, f->member);
    int rc;
    if ((rc = CALL(s->v->begin_struct, s->v->user, f->name, NIFF_NONE, "TexDataArea", pos)))
        return rc;
    if ((rc = value(s, "tex_img_width", NIFF_NONE, NIFF_VALUE_U32, &a->tex_img_width, 4, pos)) ||
        (rc =
             value(s, "tex_img_height", NIFF_NONE, NIFF_VALUE_U32, &a->tex_img_height, 4, pos + 4)))
        return rc;
    pos += 8;
    if (t->tex_anim == 0) {
        /* the static form, with its own field names */
        static const char *const names[] = {"tex_tile_width", "tex_tile_height", "tex_offset_x",
                                            "tex_offset_y", "tex_img_index"};
        const uint32_t *const vals[] = {a->tex_tile_width, a->tex_tile_height, a->tex_tile_offset_x,
                                        a->tex_tile_offset_y, a->tex_tile_img_index};
        for (int i = 0; i < 5; i++, pos += 4)
            if (vals[i] && (rc = value(s, names[i], NIFF_NONE, NIFF_VALUE_U32, vals[i], 4, pos)))
                return rc;
    } else {
        const uint32_t nums[3] = {a->tex_tile_scale_num, a->tex_tile_offset_num,
                                  a->tex_tile_img_num};
        static const char *const num_names[] = {"tex_tile_scale_num", "tex_tile_offset_num",
                                                "tex_tile_img_num"};
        for (int i = 0; i < 3; i++, pos += 4)
            if ((rc = value(s, num_names[i], NIFF_NONE, NIFF_VALUE_U32, &nums[i], 4, pos)))
                return rc;
        struct {
            const char *name;
            const uint32_t *a;
            uint32_t n;
        } arr[] = {{"tex_tile_scale_key", a->tex_tile_scale_key, nums[0]},
                   {"tex_tile_width", a->tex_tile_width, nums[0]},
                   {"tex_tile_height", a->tex_tile_height, nums[0]},
                   {"tex_tile_offset_key", a->tex_tile_offset_key, nums[1]},
                   {"tex_tile_offset_x", a->tex_tile_offset_x, nums[1]},
                   {"tex_tile_offset_y", a->tex_tile_offset_y, nums[1]},
                   {"tex_tile_img_key", a->tex_tile_img_key, nums[2]},
                   {"tex_tile_img_index", a->tex_tile_img_index, nums[2]}};
        for (size_t i = 0; i < sizeof arr / sizeof arr[0]; i++) {
            if ((rc = words(s, arr[i].name, NIFF_VALUE_U32, arr[i].a, arr[i].n, pos))) return rc;
            pos += 4 * arr[i].n;
        }
    }
    return CALL(s->v->end_struct, s->v->user);
}

static int visit_ref_area(vis *s, const niffi_field *f, const void *elem, uint32_t pos)
{
    const niff_tri_group *g = elem;
    const niff_tri_ref_area *a = member(elem, f->member);
    char name[48];
    int rc;
    uint32_t n = niffi_ref_area_groups(g, a, f->arg);
    if (niffi_ref_area_group_at(g, a, f->arg) != 0) { /* the KEY form: count and keys first */
        snprintf(name, sizeof name, "%s_anim_key_num", f->name);
        if ((rc = value(s, name, NIFF_NONE, NIFF_VALUE_U32, &a->anim_key_num, 4, pos))) return rc;
        snprintf(name, sizeof name, "%s_anim_key", f->name);
        if ((rc = words(s, name, NIFF_VALUE_U32, a->anim_key, a->anim_key_num, pos + 4))) return rc;
    }
    pos += niffi_ref_area_group_at(g, a, f->arg);
    snprintf(name, sizeof name, "%s_group_index", f->name);
    return words(s, name, NIFF_VALUE_U32, a->group_index, n, pos);
}

static int visit_elems(vis *s, const niffi_field *f, const void *elem, uint32_t pos)
{
    uint32_t n = f->kind == NIFFI_INLINE_RECS ? f->arg : niffi_field_count(f, elem);
    const uint8_t *arr = f->kind == NIFFI_INLINE_RECS
                             ? member(elem, f->member)
                             : *(const void *const *)member(elem, f->member);
    size_t item = f->kind == NIFFI_RECS || f->kind == NIFFI_INLINE_RECS ? f->type->struct_size
                                                                        : niffi_item_size(f);
    int rc;
    if ((rc = CALL(s->v->begin_array, s->v->user, f->name, n))) return rc;
    for (uint32_t i = 0; arr && i < n; i++) {
        const void *e = arr + i * item;
        if (f->kind == NIFFI_RAW_ELEMS) {
            const niff_blob *b = e;
            rc = value(s, f->name, i, NIFF_VALUE_BYTES, b->data, b->size, pos);
            pos += b->size;
        } else if (f->kind == NIFFI_RECS || f->kind == NIFFI_INLINE_RECS) {
            rc = visit_struct(s, f->type, e, f->name, i, pos);
            pos += niffi_record_bytes(f->type);
        } else {
            const niffi_type *t = niffi_elem_type(f, e);
            rc = t ? visit_struct(s, t, e, f->name, i, 0) : 0;
        }
        if (rc) return rc;
    }
    return CALL(s->v->end_array, s->v->user);
}

static int visit_size_array(vis *s, const niffi_type *t, const niffi_field *f, const void *elem,
                            uint32_t pos)
{
    /* not stored: the sizes of the elements it describes */
    const niffi_field *ef = niffi_sizearr_target(t, f);
    uint32_t n = niffi_field_count(ef, elem);
    const uint8_t *arr = *(const void *const *)member(elem, ef->member);
    size_t item = niffi_item_size(ef);
    int rc;
    if ((rc = CALL(s->v->begin_array, s->v->user, f->name, n))) return rc;
    for (uint32_t i = 0; arr && i < n; i++) {
        const void *e = arr + i * item;
        uint32_t size;
        if (ef->kind == NIFFI_RAW_ELEMS) {
            size = ((const niff_blob *)e)->size;
        } else {
            const niffi_type *et = niffi_elem_type(ef, e);
            size = 0;
            for (const niffi_field *g = et ? et->fields : NULL; g && g->kind != NIFFI_END; g++)
                if (g->kind == NIFFI_SIZE) size = niffi_get_u32(e, g->member);
        }
        if ((rc = value(s, f->name, i, NIFF_VALUE_U32, &size, 4, pos + 4 * i))) return rc;
    }
    return CALL(s->v->end_array, s->v->user);
}

static int visit_field(vis *s, const niffi_type *t, const niffi_field *f, const void *elem,
                       uint32_t pos)
{
    switch (f->kind) {
    case NIFFI_TAG: return value(s, f->name, NIFF_NONE, NIFF_VALUE_U32, &f->arg, 4, pos);
    case NIFFI_F32:
        return value(s, f->name, NIFF_NONE, NIFF_VALUE_F32, member(elem, f->member), 4, pos);
    case NIFFI_VTAG:
    case NIFFI_U32:
    case NIFFI_SIZE:
    case NIFFI_HSIZE:
    case NIFFI_NEBSIZE:
    case NIFFI_UEBSIZE:
        return value(s, f->name, NIFF_NONE, NIFF_VALUE_U32, member(elem, f->member), 4, pos);
    case NIFFI_ARR_U32:
    case NIFFI_ARR_F32:
        return words(s, f->name, f->kind == NIFFI_ARR_F32 ? NIFF_VALUE_F32 : NIFF_VALUE_U32,
                     *(const uint32_t *const *)member(elem, f->member), niffi_field_count(f, elem),
                     pos);
    case NIFFI_INLINE_U32:
        return words(s, f->name, NIFF_VALUE_U32, member(elem, f->member), f->arg, pos);
    case NIFFI_REST_WORDS:
        return words(s, f->name, NIFF_VALUE_U32, *(const uint32_t *const *)member(elem, f->member),
                     niffi_get_u32(elem, f->count), pos);
    case NIFFI_RECS:
    case NIFFI_INLINE_RECS:
    case NIFFI_ELEMS:
    case NIFFI_VARIANT:
    case NIFFI_RAW_ELEMS: return visit_elems(s, f, elem, pos);
    case NIFFI_SIZEARR: return visit_size_array(s, t, f, elem, pos);
    case NIFFI_NEB_END:
    case NIFFI_UEB:
    case NIFFI_REST_BYTES: {
        const niff_blob *b = member(elem, f->member);
        return value(s, f->name, NIFF_NONE, NIFF_VALUE_BYTES, b->data, b->size, pos);
    }
    case NIFFI_NAME: {
        /* the NUL fill after the string is no spec field: "_" marks its key */
        const char *str = *(const char *const *)member(elem, f->member);
        const char *pad_name = t == &niffi_t_external_name ? "_external_name_pad" : "_name_pad";
        int rc = value(s, f->name, NIFF_NONE, NIFF_VALUE_STRING, str ? str : "", 0, pos);
        return rc ? rc
                  : value(s, pad_name, NIFF_NONE, NIFF_VALUE_U32, member(elem, f->count), 4,
                          pos + (uint32_t)(str ? strlen(str) : 0));
    }
    case NIFFI_REFAREA: return visit_ref_area(s, f, elem, pos);
    case NIFFI_TEXAREA: return visit_tex_area(s, f, elem, pos);
    case NIFFI_NEB:
    case NIFFI_END: return 0;
    }
    return 0;
}

static int visit_struct(vis *s, const niffi_type *t, const void *elem, const char *name,
                        uint32_t index, uint32_t pos)
{
    if (t->offset_member != NIFFI_NO_MEMBER) pos = niffi_get_u32(elem, t->offset_member);
    int rc;
    if ((rc = CALL(s->v->begin_struct, s->v->user, name, index, t->name, pos))) return rc;
    int in_neb = 0;
    for (const niffi_field *f = t->fields; f->kind != NIFFI_END; f++) {
        if (f->kind == NIFFI_NEB) in_neb = 1;
        if (f->kind == NIFFI_NEB_END) in_neb = 0;
        if (in_neb && !s->niff2) continue;
        if ((rc = visit_field(s, t, f, elem, pos))) return rc;
        pos += f->kind == NIFFI_SIZEARR ? 4 * niffi_sizearr_count(t, f, elem)
                                        : niffi_field_bytes(f, elem);
    }
    return CALL(s->v->end_struct, s->v->user);
}

int niff_visit(const niff_file *file, const niff_visitor *visitor)
{
    vis s = {visitor, niffi_is_niff2(file)};
    int rc = visit_struct(&s, &niffi_t_file_header, &file->file_header, "FileHeader", NIFF_NONE, 0);
    for (uint32_t k = 0; !rc && k < file->list_order_num; k++) {
        const niffi_list_desc *d = &niffi_lists[file->list_order[k]];
        rc = visit_struct(&s, d->type, (const uint8_t *)file + d->model_member, d->name, NIFF_NONE,
                          0);
    }
    return rc;
}
