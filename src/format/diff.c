#include "format/diff.h"

#include <stdio.h>
#include <string.h>

#include "niff/niff.h"
#include "util/alloc.h"
#include "util/grow.h"
#include "util/path.h"

/* b is flattened into its sequence of values, then a is walked against it. */
typedef struct flat_value {
    niff_value_kind kind;
    uint32_t size;
    const void *p;
} flat_value;

typedef struct flat {
    const niff_allocator *alloc;
    flat_value *v;
    size_t n, cap;
    int oom;
} flat;

static int flat_add(void *user, const char *name, uint32_t index, niff_value_kind kind,
                    const void *value, uint32_t size, uint32_t offset)
{
    (void)name, (void)index, (void)offset;
    flat *fl = user;
    if (niffi_grow(fl->alloc, &fl->v, &fl->cap, fl->n + 1, 1024, 0) != NIFF_E_OK) {
        fl->oom = 1;
        return 1;
    }
    if (kind == NIFF_VALUE_STRING) size = (uint32_t)strlen(value);
    fl->v[fl->n++] =
        (flat_value){kind, kind == NIFF_VALUE_U32 || kind == NIFF_VALUE_F32 ? 4 : size, value};
    return 0;
}

typedef struct walk {
    flat *b;
    size_t i;
    long count;
    niffi_diff_fn fn;
    void *user;
    niffi_path path;
} walk;

static int w_begin(void *user, const char *name, uint32_t index, const char *type, uint32_t off)
{
    (void)type, (void)off;
    walk *w = user;
    niffi_path_push(&w->path, name, index);
    return 0;
}

static int w_end(void *user)
{
    niffi_path_pop(&((walk *)user)->path);
    return 0;
}

static void report(walk *w, const char *name, uint32_t index, uint32_t offset, niff_value_kind kind,
                   const void *a, const void *b)
{
    char path[NIFF_PATH_MAX];
    niffi_path_push(&w->path, name, index);
    niffi_path_format(&w->path, path, sizeof path);
    niffi_path_pop(&w->path);
    w->count++;
    if (w->fn) w->fn(w->user, path, offset, kind, a, b);
}

static int w_value(void *user, const char *name, uint32_t index, niff_value_kind kind,
                   const void *value, uint32_t size, uint32_t offset)
{
    walk *w = user;
    if (w->i >= w->b->n) {
        report(w, name, index, offset, NIFF_VALUE_BYTES, NULL, NULL);
        return 1; /* shapes differ: the rest does not line up */
    }
    const flat_value *bv = &w->b->v[w->i++];
    if (kind == NIFF_VALUE_STRING) size = (uint32_t)strlen(value);
    if (kind == NIFF_VALUE_U32 || kind == NIFF_VALUE_F32) size = 4;
    int same = bv->kind == kind && bv->size == size &&
               (size == 0 || (value && bv->p && memcmp(value, bv->p, size) == 0));
    if (!same) report(w, name, index, offset, kind, value, bv->p);
    return 0;
}

long niffi_diff(const niff_file *a, const niff_file *b, const niff_allocator *alloc,
                niffi_diff_fn fn, void *user)
{
    flat fb = {0};
    fb.alloc = alloc;
    niff_visitor vb = {&fb, NULL, NULL, NULL, NULL, flat_add};
    niff_visit(b, &vb);
    if (fb.oom) {
        niffi_free(alloc, fb.v);
        return -1;
    }
    walk w = {&fb, 0, 0, fn, user, {0}};
    niff_visitor va = {&w, w_begin, w_end, NULL, NULL, w_value};
    int rc = niff_visit(a, &va);
    if (!rc && w.i != fb.n) {
        w.count++;
        if (fn) fn(user, "", 0, NIFF_VALUE_BYTES, NULL, NULL);
    }
    niffi_free(alloc, fb.v);
    return w.count;
}
