#ifndef NIFFI_LAYOUT_H
#define NIFFI_LAYOUT_H

#include "format/schema.h"

/* Bytes a field takes in the file (ELEMS: the sum of the elements' size
 * fields, so this is for models read from a file). */
uint32_t niffi_field_bytes(const niffi_field *f, const void *elem);
uint32_t niffi_sizearr_count(const niffi_type *t, const niffi_field *f, const void *elem);

/* Bytes from the start of a Tex's TexDataArea to tex_tile_img_index[k]
 * (§3.12): the static form (tex_anim 0) has one of each tile word, the
 * animated form three counts and then the key and value arrays. */
uint32_t niffi_tex_img_index_at(const niff_tex *t, uint32_t k);

#endif
