#ifndef NIFFI_LAYOUT_H
#define NIFFI_LAYOUT_H

#include "format/schema.h"

/* Bytes a field takes in the file (ELEMS: the sum of the elements' size
 * fields, so this is for models read from a file). */
uint32_t niffi_field_bytes(const niffi_field *f, const void *elem);
uint32_t niffi_sizearr_count(const niffi_type *t, const niffi_field *f, const void *elem);

#endif
