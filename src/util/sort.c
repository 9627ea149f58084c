/* Merge sort of index arrays and numbering of distinct records (sort.h). */
#include "util/sort.h"

#include <string.h>

#include "util/alloc.h"

void niffi_merge_sort(uint32_t *idx, uint32_t *tmp, uint32_t n, niffi_cmp_fn cmp, const void *ctx)
{
    for (uint64_t w = 1; w < n; w *= 2) {
        for (uint64_t lo = 0; lo < n; lo += 2 * w) {
            uint32_t mid = (uint32_t)(lo + w < n ? lo + w : n);
            uint32_t hi = (uint32_t)(lo + 2 * w < n ? lo + 2 * w : n);
            uint32_t i = (uint32_t)lo, j = mid, k = (uint32_t)lo;
            while (i < mid && j < hi) tmp[k++] = cmp(ctx, idx[j], idx[i]) < 0 ? idx[j++] : idx[i++];
            while (i < mid) tmp[k++] = idx[i++];
            while (j < hi) tmp[k++] = idx[j++];
        }
        memcpy(idx, tmp, (size_t)n * sizeof *idx);
    }
}

int niffi_cmp_records(const void *ctx, uint32_t a, uint32_t b)
{
    const niffi_records *r = ctx;
    const uint32_t *x = r->rec + (size_t)a * r->stride, *y = r->rec + (size_t)b * r->stride;
    for (uint32_t i = 0; i < r->k; i++)
        if (x[i] != y[i]) return x[i] < y[i] ? -1 : 1;
    return 0;
}

uint32_t niffi_distinct_ids(const niff_allocator *a, const uint32_t *rec, uint32_t n, uint32_t k,
                            uint32_t *id)
{
    if (n == 0) return 0;
    uint32_t *idx = niffi_malloc(a, 2 * (size_t)n * sizeof *idx);
    if (!idx) return UINT32_MAX;
    for (uint32_t i = 0; i < n; i++) idx[i] = i;
    niffi_records r = {rec, k, k};
    niffi_merge_sort(idx, idx + n, n, niffi_cmp_records, &r);
    uint32_t num = 0;
    for (uint32_t i = 0; i < n; i++) {
        if (i > 0 && niffi_cmp_records(&r, idx[i - 1], idx[i]) != 0) num++;
        id[idx[i]] = num;
    }
    niffi_free(a, idx);
    return num + 1;
}
