/* The one way the library grows an array (after ufbx's ufbxi_grow_array):
 * every growing buffer and list calls niffi_grow, so the overflow checks, the
 * allocator and the byte limit are written once. */
#ifndef NIFFI_GROW_H
#define NIFFI_GROW_H

#include <stddef.h>

#include "niff/niff.h"

/* Room for `need` elements in *items, an array of *cap elements (from `a`).
 * When need > *cap the capacity doubles, starting from `first`, until it holds
 * `need`; it stops at `limit` bytes (0: NIFF_DEFAULT_MAX_ALLOC), so the last
 * step may be smaller. Returns NIFF_E_OK; NIFF_E_LIMIT_ALLOC when `need`
 * elements would take more than `limit` bytes (or more than SIZE_MAX);
 * NIFF_E_OUT_OF_MEMORY when the allocator refuses. On failure *items and
 * *cap are unchanged (the old block stays allocated). */
niff_code niffi_grow_(const niff_allocator *a, void *items, size_t elem, size_t *cap, size_t need,
                      size_t first, size_t limit);

/* What a failed niffi_grow says: "out of memory", or over the limit. */
const char *niffi_grow_message(niff_code rc);

/* items: a T ** (the element size is taken from it). */
#define niffi_grow(a, items, cap, need, first, limit) \
    niffi_grow_((a), (items), sizeof **(items), (cap), (need), (first), (limit))

#endif
