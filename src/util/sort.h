/* Sorting index arrays with a caller's comparison (a stable merge sort:
 * C11's qsort takes no context), and numbering distinct records. */
#ifndef NIFFI_SORT_H
#define NIFFI_SORT_H

#include <stdint.h>

#include "niff/niff.h"

/* <0, 0 or >0 as element a sorts before, with or after element b. */
typedef int (*niffi_cmp_fn)(const void *ctx, uint32_t a, uint32_t b);

/* Sorts idx[0..n) by cmp, stably; tmp has room for n entries. */
void niffi_merge_sort(uint32_t *idx, uint32_t *tmp, uint32_t n, niffi_cmp_fn cmp, const void *ctx);

/* Records of `stride` words at rec[i * stride], compared on their first k
 * words (a niffi_cmp_fn context). */
typedef struct niffi_records {
    const uint32_t *rec;
    uint32_t stride, k;
} niffi_records;
int niffi_cmp_records(const void *ctx, uint32_t a, uint32_t b);

/* id[i] = the number of the distinct record (k words each) record i equals,
 * numbered in sorted order from 0; returns how many distinct records there
 * are, or UINT32_MAX when memory runs out. */
uint32_t niffi_distinct_ids(const niff_allocator *a, const uint32_t *rec, uint32_t n, uint32_t k,
                            uint32_t *id);

#endif
