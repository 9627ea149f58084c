#include "util/alloc.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* A custom allocator is used only when it is complete, so that one model's
 * blocks never come from two different allocators. */
static int custom(const niff_allocator *a)
{
    return a && a->alloc_fn && a->realloc_fn && a->free_fn;
}

void *niffi_malloc(const niff_allocator *a, size_t size)
{
    if (size == 0) size = 1;
    return custom(a) ? a->alloc_fn(a->user, size) : malloc(size);
}

void *niffi_calloc(const niff_allocator *a, size_t n, size_t size)
{
    if (size != 0 && n > SIZE_MAX / size) return NULL;
    size_t bytes = n * size;
    if (bytes == 0) bytes = 1;
    void *p = niffi_malloc(a, bytes);
    if (p) memset(p, 0, bytes);
    return p;
}

void *niffi_realloc(const niff_allocator *a, void *ptr, size_t size)
{
    if (size == 0) size = 1;
    if (!ptr) return niffi_malloc(a, size);
    return custom(a) ? a->realloc_fn(a->user, ptr, size) : realloc(ptr, size);
}

void niffi_free(const niff_allocator *a, void *ptr)
{
    if (!ptr) return;
    if (custom(a))
        a->free_fn(a->user, ptr);
    else
        free(ptr);
}

niff_allocator niffi_allocator_of(const niff_allocator *a)
{
    niff_allocator out;
    memset(&out, 0, sizeof out);
    if (a) out = *a;
    return out;
}

static void *limit_take(niffi_limit *l, size_t size)
{
    if (size > l->left) {
        l->over = 1;
        return NULL;
    }
    l->left -= size;
    return l;
}

static void *limit_alloc(void *user, size_t size)
{
    niffi_limit *l = user;
    return limit_take(l, size) ? niffi_malloc(&l->inner, size) : NULL;
}

static void *limit_realloc(void *user, void *ptr, size_t size)
{
    niffi_limit *l = user;
    return limit_take(l, size) ? niffi_realloc(&l->inner, ptr, size) : NULL;
}

static void limit_free(void *user, void *ptr)
{
    niffi_limit *l = user;
    niffi_free(&l->inner, ptr);
}

niff_allocator niffi_limit_begin(niffi_limit *l, const niff_allocator *inner, size_t max_alloc)
{
    l->inner = niffi_allocator_of(custom(inner) ? inner : NULL);
    l->left = max_alloc ? max_alloc : NIFF_DEFAULT_MAX_ALLOC;
    l->over = 0;
    niff_allocator a = {limit_alloc, limit_realloc, limit_free, l};
    return a;
}

int niffi_limit_over(const niffi_limit *l)
{
    return l->over;
}

niff_allocator niffi_allocator_nested(const niff_allocator *nested, const niff_allocator *outer)
{
    return niffi_allocator_of(custom(nested) ? nested : outer);
}
