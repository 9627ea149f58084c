#include "util/diag.h"

#include <stdio.h>
#include <string.h>

#include "util/alloc.h"
#include "util/grow.h"

void niffi_diag_init(niff_diag_list *l, const niff_allocator *a)
{
    memset(l, 0, sizeof *l);
    l->allocator_ = niffi_allocator_of(a);
}

void niff_diag_list_free(niff_diag_list *l)
{
    if (!l) return;
    niffi_free(&l->allocator_, l->diag);
    memset(l, 0, sizeof *l);
}

int niffi_diag_push(niff_diag_list *l, niff_code code, niff_severity severity, niff_error **out)
{
    *out = NULL;
    if (severity == NIFF_SEVERITY_WARNING)
        l->warning_num++;
    else
        l->error_num++;
    if (l->diag_num >= NIFF_DIAG_MAX) return 1;
    size_t cap = l->cap_;
    if (niffi_grow(&l->allocator_, &l->diag, &cap, l->diag_num + 1u, 32,
                   NIFF_DIAG_MAX * sizeof *l->diag) != NIFF_E_OK)
        return 0;
    l->cap_ = (uint32_t)cap;
    niff_error *e = &l->diag[l->diag_num++];
    memset(e, 0, sizeof *e);
    e->code = code;
    e->severity = severity;
    *out = e;
    return 1;
}

int niffi_diag_addv(niff_diag_list *l, niff_code code, niff_severity severity, int has_offset,
                    uint32_t offset, const char *path, const char *fmt, va_list ap)
{
    niff_error *e;
    if (!niffi_diag_push(l, code, severity, &e)) return 0;
    if (!e) return 1;
    e->has_offset = has_offset;
    e->offset = offset;
    snprintf(e->path, sizeof e->path, "%s", path ? path : "");
    vsnprintf(e->message, sizeof e->message, fmt, ap);
    return 1;
}

int niffi_diag_add(niff_diag_list *l, niff_code code, niff_severity severity, int has_offset,
                   uint32_t offset, const char *path, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int ok = niffi_diag_addv(l, code, severity, has_offset, offset, path, fmt, ap);
    va_end(ap);
    return ok;
}

void niffi_diag_incomplete(niff_diag_list *l, niff_code code, const char *message)
{
    niff_error *e = NULL;
    if (!niffi_diag_push(l, code, NIFF_SEVERITY_ERROR, &e) || !e) {
        /* counted; no room: it takes the last slot */
        if (l->diag_num > 0) e = &l->diag[l->diag_num - 1];
        if (!e) return;
    }
    memset(e, 0, sizeof *e);
    e->code = code;
    e->severity = NIFF_SEVERITY_ERROR;
    snprintf(e->message, sizeof e->message, "%s", message);
}

/* ---- sorting: a stable merge sort by offset; when no buffer can be had, the
 * merges are done in place (by rotations), so a result is sorted even when
 * memory has run out. n <= NIFF_DIAG_MAX. */

static uint32_t key(const niff_error *e)
{
    return e->has_offset ? e->offset : 0;
}

static void reverse(niff_error *d, size_t lo, size_t hi)
{
    while (lo + 1 < hi) {
        niff_error t = d[lo];
        d[lo++] = d[--hi];
        d[hi] = t;
    }
}

/* [lo, mid) [mid, hi) -> [mid, hi) [lo, mid) */
static void rotate(niff_error *d, size_t lo, size_t mid, size_t hi)
{
    reverse(d, lo, mid);
    reverse(d, mid, hi);
    reverse(d, lo, hi);
}

/* First position in [lo, hi) whose key is >= k (lower) or > k (upper). */
static size_t bound(const niff_error *d, size_t lo, size_t hi, uint32_t k, int upper)
{
    while (lo < hi) {
        size_t m = lo + (hi - lo) / 2;
        if (key(&d[m]) < k || (upper && key(&d[m]) == k))
            lo = m + 1;
        else
            hi = m;
    }
    return lo;
}

static void merge(niff_error *d, size_t lo, size_t mid, size_t hi)
{
    if (lo == mid || mid == hi) return;
    if (hi - lo == 2) {
        if (key(&d[mid]) < key(&d[lo])) rotate(d, lo, mid, hi);
        return;
    }
    size_t cut1, cut2;
    if (mid - lo > hi - mid) {
        cut1 = lo + (mid - lo) / 2;
        cut2 = bound(d, mid, hi, key(&d[cut1]), 0);
    } else {
        cut2 = mid + (hi - mid) / 2;
        cut1 = bound(d, lo, mid, key(&d[cut2]), 1);
    }
    rotate(d, cut1, mid, cut2);
    size_t m = cut1 + (cut2 - mid);
    merge(d, lo, cut1, m);
    merge(d, m, cut2, hi);
}

/* With a buffer of n entries: the plain bottom-up merge sort. */
static void sort_buffered(niff_error *d, size_t n, niff_error *tmp)
{
    for (size_t width = 1; width < n; width *= 2) {
        for (size_t lo = 0; lo < n; lo += 2 * width) {
            size_t mid = lo + width < n ? lo + width : n;
            size_t hi = lo + 2 * width < n ? lo + 2 * width : n;
            size_t i = lo, j = mid, k = lo;
            while (i < mid && j < hi) tmp[k++] = key(&d[j]) < key(&d[i]) ? d[j++] : d[i++];
            while (i < mid) tmp[k++] = d[i++];
            while (j < hi) tmp[k++] = d[j++];
        }
        memcpy(d, tmp, n * sizeof *d);
    }
}

void niffi_diag_sort(niff_diag_list *l)
{
    size_t n = l->diag_num;
    if (n < 2) return;
    niff_error *tmp = niffi_malloc(&l->allocator_, n * sizeof *tmp);
    if (tmp) {
        sort_buffered(l->diag, n, tmp);
        niffi_free(&l->allocator_, tmp);
        return;
    }
    /* out of memory: slower, but the promise of a sorted result holds */
    for (size_t width = 1; width < n; width *= 2)
        for (size_t lo = 0; lo + width < n; lo += 2 * width)
            merge(l->diag, lo, lo + width, lo + 2 * width < n ? lo + 2 * width : n);
}
