#include "util/arena.h"

#include <stdint.h>
#include <string.h>

#include "util/alloc.h"

/* Blocks of at least 64 KiB; larger requests get a block of their own. */
#define ARENA_BLOCK_MIN ((size_t)64 << 10)
#define ARENA_ALIGN     ((size_t)16)

typedef struct arena_block {
    struct arena_block *next;
    size_t size, used;
    /* data follows, aligned */
} arena_block;

struct niffi_arena {
    niff_allocator allocator;
    arena_block *head;
    size_t budget, total;
    int over_budget;
};

static size_t header_size(void)
{
    return (sizeof(arena_block) + ARENA_ALIGN - 1) & ~(ARENA_ALIGN - 1);
}

niffi_arena *niffi_arena_new(size_t budget, const niff_allocator *allocator)
{
    niffi_arena *a = niffi_calloc(allocator, 1, sizeof *a);
    if (!a) return NULL;
    a->allocator = niffi_allocator_of(allocator);
    a->budget = budget;
    return a;
}

void niffi_arena_free(niffi_arena *a)
{
    if (!a) return;
    arena_block *b = a->head;
    while (b) {
        arena_block *next = b->next;
        niffi_free(&a->allocator, b);
        b = next;
    }
    niffi_free(&a->allocator, a);
}

const niff_allocator *niffi_arena_allocator(const niffi_arena *a)
{
    return &a->allocator;
}

int niffi_arena_over_budget(const niffi_arena *a)
{
    return a->over_budget;
}
size_t niffi_arena_used(const niffi_arena *a)
{
    return a->total;
}

static void *arena_take(niffi_arena *a, size_t size);

void *niffi_arena_alloc(niffi_arena *a, size_t size)
{
    void *p = arena_take(a, size);
    if (p) memset(p, 0, size ? size : 1);
    return p;
}

void *niffi_arena_alloc_uninit(niffi_arena *a, size_t size)
{
    return arena_take(a, size);
}

static void *arena_take(niffi_arena *a, size_t size)
{
    if (size == 0) size = 1;
    if (size > SIZE_MAX - ARENA_ALIGN) return NULL;
    size = (size + ARENA_ALIGN - 1) & ~(ARENA_ALIGN - 1);
    arena_block *b = a->head;
    if (!b || b->size - b->used < size) {
        size_t cap = size > ARENA_BLOCK_MIN ? size : ARENA_BLOCK_MIN;
        /* The budget counts what is requested from the allocator, so a refused
         * request never touches the heap. */
        if (cap > a->budget || a->total > a->budget - cap) {
            /* a small block may still fit the remaining budget exactly */
            cap = size;
            if (cap > a->budget || a->total > a->budget - cap) {
                a->over_budget = 1;
                return NULL;
            }
        }
        b = niffi_malloc(&a->allocator, header_size() + cap);
        if (!b) return NULL;
        b->size = cap;
        b->used = 0;
        b->next = a->head;
        a->head = b;
        a->total += cap;
    }
    uint8_t *p = (uint8_t *)b + header_size() + b->used;
    b->used += size;
    return p;
}

void *niffi_alloc(niff_file *f, size_t size)
{
    return niffi_arena_alloc(f->arena_, size);
}

char *niffi_strdup(niff_file *f, const char *s)
{
    size_t n = strlen(s) + 1;
    char *p = niffi_alloc(f, n);
    if (p) memcpy(p, s, n);
    return p;
}

int niffi_mul_size(size_t n, size_t size, size_t *out)
{
    if (size != 0 && n > SIZE_MAX / size) return 0;
    *out = n * size;
    return 1;
}
