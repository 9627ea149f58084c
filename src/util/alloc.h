/* Every allocation of the library goes through these, with the allocator of
 * the options the caller gave (include/niff/niff.h, niff_allocator): NULL or
 * all-zero means the C library. Sizes of 0 ask for 1 byte, so a NULL return
 * always means failure. */
#ifndef NIFFI_ALLOC_H
#define NIFFI_ALLOC_H

#include <stddef.h>

#include "niff/niff.h"

void *niffi_malloc(const niff_allocator *a, size_t size);
/* n * size bytes, zeroed; NULL on overflow too. */
void *niffi_calloc(const niff_allocator *a, size_t n, size_t size);
/* Like realloc: on failure the old block stays valid (and allocated). */
void *niffi_realloc(const niff_allocator *a, void *ptr, size_t size);
void niffi_free(const niff_allocator *a, void *ptr);

/* The allocator to keep (a copy of *a, or all-zero for NULL). */
niff_allocator niffi_allocator_of(const niff_allocator *a);

/* The allocator of a nested options struct: its own when it is set (all
 * three functions), else the outer one's (include/niff/niff.h). */
niff_allocator niffi_allocator_nested(const niff_allocator *nested, const niff_allocator *outer);

/* max_alloc for a call that has no arena: an allocator over `inner` that
 * refuses once the call's requests (each alloc and realloc counts its full
 * size) would pass `max_alloc` bytes (0: NIFF_DEFAULT_MAX_ALLOC). Blocks are
 * `inner`'s own, so what the call returns keeps `inner` (niffi_limit_inner)
 * and is freed there; the limited allocator lives as long as *l. */
typedef struct niffi_limit {
    niff_allocator inner;
    size_t left; /* bytes the call may still request */
    int over;    /* a request was refused for the limit */
} niffi_limit;

niff_allocator niffi_limit_begin(niffi_limit *l, const niff_allocator *inner, size_t max_alloc);
/* Whether a request went past max_alloc: the call's out of memory is then
 * NIFF_E_LIMIT_ALLOC. */
int niffi_limit_over(const niffi_limit *l);

#endif
