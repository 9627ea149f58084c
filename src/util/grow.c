#include "util/grow.h"

#include <stdint.h>
#include <string.h>

#include "util/alloc.h"

const char *niffi_grow_message(niff_code rc)
{
    return rc == NIFF_E_LIMIT_ALLOC ? "more than max_alloc bytes" : "out of memory";
}

niff_code niffi_grow_(const niff_allocator *a, void *items, size_t elem, size_t *cap, size_t need,
                      size_t first, size_t limit)
{
    if (need <= *cap) return NIFF_E_OK;
    if (elem == 0) elem = 1;
    if (limit == 0) limit = NIFF_DEFAULT_MAX_ALLOC;
    size_t most = limit / elem; /* the elements `limit` bytes hold */
    if (need > most) return NIFF_E_LIMIT_ALLOC;
    size_t n = *cap ? *cap : (first ? first : 1);
    while (n < need) n = n > most / 2 ? most : 2 * n;
    if (n > most) n = most;
    /* the pointer is read and written as bytes: items is a T ** of any T */
    void *old;
    memcpy(&old, items, sizeof old);
    void *p = niffi_realloc(a, old, n * elem);
    if (!p) return NIFF_E_OUT_OF_MEMORY;
    memcpy(items, &p, sizeof p);
    *cap = n;
    return NIFF_E_OK;
}
