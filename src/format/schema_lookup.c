/* Questions about the layout tables of schema.c: counts of array fields,
 * the reference areas of a TriGroup, record sizes, variant types, where a
 * fixed field sits. */
#include "format/schema.h"

/* ---- TriGroup reference areas (§3.9, R7) ------------------------------------ */

niffi_area_form niffi_ref_area_form(const niff_tri_group *g, uint32_t full_flag)
{
    int full = (g->tri_anim_type & full_flag) != 0,
        key = (g->tri_anim_type & (full_flag << 1)) != 0;
    return full && key ? NIFFI_AREA_FULL_AND_KEY
           : key       ? NIFFI_AREA_KEY
           : full      ? NIFFI_AREA_FULL
                       : NIFFI_AREA_ONE;
}

uint32_t niffi_ref_area_groups(const niff_tri_group *g, const niff_tri_ref_area *a,
                               uint32_t full_flag)
{
    if (g->tri_anim_type & (full_flag << 1)) return a->anim_key_num;
    if (g->tri_anim_type & full_flag) return g->tri_anim_frame_num + 1u; /* R7 */
    return 1;
}

uint32_t niffi_ref_area_group_at(const niff_tri_group *g, const niff_tri_ref_area *a,
                                 uint32_t full_flag)
{
    /* KEY: anim_key_num, then the keys, then the group indices */
    return (g->tri_anim_type & (full_flag << 1)) ? 4u + 4u * a->anim_key_num : 0u;
}

/* ---- fields ------------------------------------------------------------------ */

int niffi_is_word_field(niffi_kind kind)
{
    switch (kind) {
    case NIFFI_TAG:
    case NIFFI_VTAG:
    case NIFFI_U32:
    case NIFFI_F32:
    case NIFFI_SIZE:
    case NIFFI_HSIZE:
    case NIFFI_NEBSIZE:
    case NIFFI_UEBSIZE: return 1;
    default: return 0;
    }
}

int niffi_fixed_field_pos(const niffi_type *t, size_t member, uint32_t *pos)
{
    uint32_t at = 0;
    for (const niffi_field *f = t->fields; niffi_is_word_field(f->kind); f++, at += 4)
        if (f->member == member) {
            *pos = at;
            return 1;
        }
    return 0; /* past the fixed words */
}

uint32_t niffi_tex_palette_count(const niff_tex *t)
{
    /* Present only with palettes; one entry per tile image (R16). */
    return t->use_color_palette ? t->tex_data_area.tex_tile_img_num : 0;
}

uint32_t niffi_field_count(const niffi_field *f, const void *elem)
{
    if (f->count_fn) return f->count_fn(elem);
    if (f->count == NIFFI_NO_MEMBER) return 0;
    uint32_t n = niffi_get_u32(elem, f->count);
    if (f->count2 != NIFFI_NO_MEMBER) {
        uint32_t n2 = niffi_get_u32(elem, f->count2);
        /* n + e saturates: the reader rejects it as over any limit */
        n = n > UINT32_MAX - n2 ? UINT32_MAX : n + n2;
    }
    return n;
}

const niffi_field *niffi_field_of(const niffi_type *t, size_t member)
{
    for (const niffi_field *f = t->fields; f->kind != NIFFI_END; f++)
        if (f->member == member) return f;
    return NULL;
}

uint32_t niffi_record_bytes(const niffi_type *t)
{
    uint32_t n = 0;
    for (const niffi_field *f = t->fields; f->kind != NIFFI_END; f++) n += 4;
    return n;
}

const niffi_type *niffi_variant_type(const niffi_variant *v, uint32_t tag)
{
    for (; v->type; v++)
        if (v->tag == tag) return v->type;
    return NULL;
}

const niffi_type *niffi_elem_type(const niffi_field *f, const void *item)
{
    if (f->kind != NIFFI_VARIANT) return f->type;
    /* a variant's first field is its stored tag */
    return niffi_variant_type(f->variants,
                              niffi_get_u32(item, f->variants[0].type->fields[0].member));
}

const niffi_field *niffi_sizearr_target(const niffi_type *t, const niffi_field *sizearr)
{
    const niffi_field *f = t->fields;
    while (f->kind != NIFFI_END && !(f->member == sizearr->arg && f->kind != NIFFI_SIZEARR)) f++;
    return f;
}

size_t niffi_item_size(const niffi_field *f)
{
    if (f->kind == NIFFI_RAW_ELEMS) return sizeof(niff_blob);
    if (f->kind == NIFFI_VARIANT) return f->variants[0].type->struct_size;
    return f->type->struct_size;
}

int niffi_record_is_flat(const niffi_type *t)
{
    size_t n = 0;
    for (const niffi_field *f = t->fields; f->kind != NIFFI_END; f++, n++)
        if ((f->kind != NIFFI_U32 && f->kind != NIFFI_F32) || f->member != 4 * n) return 0;
    return t->struct_size == 4 * n;
}
