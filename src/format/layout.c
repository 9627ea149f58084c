/* Walking a model by the schema without bytes: where each field sits in the
 * file (for the visitor, the differ and the checker's diagnostics). The
 * positions follow from the element's recorded offset and the sizes of the
 * fields before it, exactly as the writer lays them out. */
#include <string.h>

#include "format/layout.h"

static const void *member(const void *elem, uint16_t off)
{
    return (const uint8_t *)elem + off;
}

/* Size of a tagged element as the file gives it (its SIZE field). */
static uint32_t elem_bytes(const niffi_type *t, const void *e)
{
    for (const niffi_field *f = t->fields; f->kind != NIFFI_END; f++)
        if (f->kind == NIFFI_SIZE) return niffi_get_u32(e, f->member);
    return 0;
}

uint32_t niffi_field_bytes(const niffi_field *f, const void *elem)
{
    switch (f->kind) {
    case NIFFI_TAG:
    case NIFFI_VTAG:
    case NIFFI_U32:
    case NIFFI_F32:
    case NIFFI_SIZE:
    case NIFFI_HSIZE:
    case NIFFI_NEBSIZE:
    case NIFFI_UEBSIZE: return 4; /* niffi_is_word_field */
    case NIFFI_ARR_U32:
    case NIFFI_ARR_F32: return 4 * niffi_field_count(f, elem);
    case NIFFI_INLINE_U32: return 4 * f->arg;
    case NIFFI_RECS: return niffi_record_bytes(f->type) * niffi_field_count(f, elem);
    case NIFFI_INLINE_RECS: return niffi_record_bytes(f->type) * f->arg;
    case NIFFI_SIZEARR: return 0; /* its count is the element array's: niffi_sizearr_count */
    case NIFFI_ELEMS:
    case NIFFI_VARIANT:
    case NIFFI_RAW_ELEMS: {
        uint32_t n = niffi_field_count(f, elem), sum = 0;
        const uint8_t *arr = *(const void *const *)member(elem, f->member);
        size_t item = niffi_item_size(f);
        for (uint32_t i = 0; arr && i < n; i++) {
            const void *e = arr + i * item;
            if (f->kind == NIFFI_RAW_ELEMS) {
                sum += ((const niff_blob *)e)->size;
            } else {
                const niffi_type *t = niffi_elem_type(f, e);
                if (t) sum += elem_bytes(t, e);
            }
        }
        return sum;
    }
    case NIFFI_UEB:
    case NIFFI_NEB_END:
    case NIFFI_REST_BYTES: return ((const niff_blob *)member(elem, f->member))->size;
    case NIFFI_REST_WORDS: return 4 * niffi_get_u32(elem, f->count);
    case NIFFI_NAME: {
        const char *s = *(const char *const *)member(elem, f->member);
        return (uint32_t)(s ? strlen(s) : 0) + niffi_get_u32(elem, f->count);
    }
    case NIFFI_REFAREA: {
        const niff_tri_group *g = elem;
        const niff_tri_ref_area *a = member(elem, f->member);
        return niffi_ref_area_group_at(g, a, f->arg) + 4 * niffi_ref_area_groups(g, a, f->arg);
    }
    case NIFFI_TEXAREA: return ((const niff_tex *)elem)->tex_data_area_size;
    case NIFFI_NEB:
    case NIFFI_END: return 0;
    }
    return 0;
}

uint32_t niffi_tex_img_index_at(const niff_tex *t, uint32_t k)
{
    const niff_tex_data_area *a = &t->tex_data_area;
    /* static: width, height, tile width, tile height, offset x, offset y, img index */
    if (t->tex_anim == 0) return 24;
    /* animated: width, height, the three counts, then (scale key, width,
     * height) x scale_num, (offset key, x, y) x offset_num, img key x img_num */
    return 20 +
           4 * (3 * a->tex_tile_scale_num + 3 * a->tex_tile_offset_num + a->tex_tile_img_num + k);
}

/* Entries in a list-header size array: the count of the elements it sizes. */
uint32_t niffi_sizearr_count(const niffi_type *t, const niffi_field *f, const void *elem)
{
    const niffi_field *ef = niffi_sizearr_target(t, f);
    return ef->kind == NIFFI_END ? 0 : niffi_field_count(ef, elem);
}

int niffi_field_offset(const niff_file *file, const niffi_type *type, const void *elem,
                       size_t member_off, uint32_t index, uint32_t *out_offset)
{
    int niff2 = niffi_is_niff2(file);
    uint32_t pos =
        type->offset_member != NIFFI_NO_MEMBER ? niffi_get_u32(elem, type->offset_member) : 0;
    int in_neb = 0;
    for (const niffi_field *f = type->fields; f->kind != NIFFI_END; f++) {
        if (f->kind == NIFFI_NEB) {
            in_neb = 1;
            continue;
        }
        if (f->kind == NIFFI_NEB_END) in_neb = 0;
        if (in_neb && !niff2) continue;
        if (f->member == member_off && f->kind != NIFFI_SIZEARR && f->kind != NIFFI_NEB) {
            uint32_t step = 4;
            if (f->kind == NIFFI_RECS || f->kind == NIFFI_INLINE_RECS)
                step = niffi_record_bytes(f->type);
            *out_offset = pos + step * index;
            return 1;
        }
        pos += f->kind == NIFFI_SIZEARR ? 4 * niffi_sizearr_count(type, f, elem)
                                        : niffi_field_bytes(f, elem);
    }
    return 0;
}
