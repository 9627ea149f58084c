/* The memory of one model: a chain of blocks freed all at once by
 * niff_free(), with a byte budget so hostile counts cannot make the reader
 * allocate without bound. */
#ifndef NIFFI_ARENA_H
#define NIFFI_ARENA_H

#include <stddef.h>

#include "niff/model.h"
#include "niff/niff.h"

typedef struct niffi_arena niffi_arena;

/* An empty arena whose blocks come from `allocator` (NULL: the C library);
 * it keeps a copy for niffi_arena_free. */
niffi_arena *niffi_arena_new(size_t budget, const niff_allocator *allocator);
/* The allocator the arena takes its blocks from. */
const niff_allocator *niffi_arena_allocator(const niffi_arena *a);
void niffi_arena_free(niffi_arena *a);
/* Zeroed memory aligned for any type; NULL when the budget or malloc fails
 * (niffi_arena_over_budget tells which). */
void *niffi_arena_alloc(niffi_arena *a, size_t size);
/* The same, not zeroed: for arrays the caller fills completely. */
void *niffi_arena_alloc_uninit(niffi_arena *a, size_t size);
int niffi_arena_over_budget(const niffi_arena *a);
size_t niffi_arena_used(const niffi_arena *a);

/* Model-level helpers used by the builder and by passes that add data. */
void *niffi_alloc(niff_file *f, size_t size);
char *niffi_strdup(niff_file *f, const char *s);

/* n * size without overflow; returns 0 and leaves *out untouched on overflow. */
int niffi_mul_size(size_t n, size_t size, size_t *out);

#endif
