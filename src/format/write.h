#ifndef NIFFI_WRITE_H
#define NIFFI_WRITE_H

#include <stddef.h>
#include <stdint.h>

#include "niff/niff.h"

enum {
    /* Compute every *_header_size instead of keeping stored non-zero values
     * (the checker compares a model against this canonical form). */
    NIFFI_WRITE_CANONICAL_HEADER_SIZES = 1u << 0
};

/* Serialise without checking (the writer never calls the checker; the
 * policy of niff_write_* that may refuse a model is api/write_policy.c).
 * *out comes from `alloc` (NULL: the C library); the caller frees it with
 * niffi_free(alloc, *out). */
int niffi_write_buffer(const niff_file *f, uint32_t flags, const niff_allocator *alloc,
                       uint8_t **out, size_t *out_size, niff_error *err);

#endif
