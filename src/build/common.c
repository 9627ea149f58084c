/* The builder's shared plumbing (build_internal.h): errors, argument checks,
 * array growth. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "build/build_internal.h"
#include "util/arena.h"

/* ---- errors and argument checks ------------------------------------------- */

/* Sets *err (the path is printf-style) and returns NIFF_NONE. */
uint32_t niffi_build_fail(niff_error *err, niff_code code, const char *message,
                          const char *path_fmt, ...)
{
    char path[NIFF_PATH_MAX];
    va_list ap;
    va_start(ap, path_fmt);
    vsnprintf(path, sizeof path, path_fmt, ap);
    va_end(ap);
    niffi_error_set(err, code, 0, 0, path, "%s", message);
    return NIFF_NONE;
}

uint32_t niffi_build_fail_arg(niff_error *err, const char *message, const char *path_fmt,
                              uint32_t i)
{
    return niffi_build_fail(err, NIFF_E_INVALID_ARGUMENT, message, path_fmt, i);
}

uint32_t niffi_build_fail_alloc(niff_file *f, niff_error *err, const char *what)
{
    if (niffi_arena_over_budget(f->arena_))
        return niffi_build_fail(err, NIFF_E_LIMIT_ALLOC, "model would exceed the allocation limit",
                                "%s", what);
    return niffi_build_fail(err, NIFF_E_OUT_OF_MEMORY, "out of memory", "%s", what);
}

/* A model read from a file has exactly sized arrays: appending would run
 * past them, so only models from niff_new are extended. */
int niffi_build_model_ok(const niff_file *f, int needs_niff2, niff_error *err)
{
    if (!f || !f->arena_) {
        niffi_build_fail(err, NIFF_E_INVALID_ARGUMENT, "no model", "%s", "");
        return 0;
    }
    if (f->file_header.file_size != 0) {
        niffi_build_fail(err, NIFF_E_INVALID_ARGUMENT,
                         "the builder only extends models made by niff_new", "%s",
                         "FileHeader.file_size");
        return 0;
    }
    if (needs_niff2 && !niffi_is_niff2(f)) {
        niffi_build_fail(err, NIFF_E_INVALID_ARGUMENT, "this element exists only in NIFF 2.0", "%s",
                         "FileHeader.version");
        return 0;
    }
    return 1;
}

int niffi_build_name_ok(const niff_file *f, uint32_t name_index)
{
    return ref_ok(f, NIFF_E_REF_NAME, name_index);
}

/* Elements in the list a kind_of_* word names (0 for other kinds). */
uint32_t niffi_build_node_list_num(const niff_file *f, uint32_t kind)
{
    return niffi_kind_bit(kind) & NIFFI_K_NODES ? niffi_target_count(f, niffi_kind_ref(kind)) : 0;
}

/* The member of `g` that names no group of its list, or NULL. The names
 * lack the prefix of the structure (full_weighted_, weight_, morph_). */
const char *niffi_build_bad_group(const niff_file *f, const niff_groups *g)
{
    if (!ref_or_none_ok(f, NIFF_E_REF_VTX_GROUP, g->vtx_group_index)) return "vtx_group_index";
    if (!ref_or_none_ok(f, NIFF_E_REF_VTX_NV_GROUP, g->vtx_nv_group_index))
        return "vtx_nv_group_index";
    if (!ref_or_none_ok(f, NIFF_E_REF_TRI_NV_GROUP, g->tri_nv_group_index))
        return "tri_nv_group_index";
    if (!ref_or_none_ok(f, NIFF_E_REF_VTX_COLOR_GROUP, g->vtx_color_group_index))
        return "vtx_color_group_index";
    if (!ref_or_none_ok(f, NIFF_E_REF_TRI_COLOR_GROUP, g->tri_color_group_index))
        return "tri_color_group_index";
    if (!ref_or_none_ok(f, NIFF_E_REF_ST_GROUP, g->st_group_index)) return "st_group_index";
    return NULL;
}

/* Vertices in VtxGroup `index` (0 for NIFF_NONE). */
uint32_t niffi_build_vtx_num_of(const niff_file *f, uint32_t index)
{
    return index == NIFF_NONE ? 0 : f->vtx_list.vtx_group[index].vtx_num;
}

/* ---- memory ------------------------------------------------------------------ */

static int is_pow2_or_zero(uint32_t n)
{
    return (n & (n - 1)) == 0;
}

/* `array` with room for count + 1 elements: the same pointer unless count
 * is 0 or a power of two (the array is full), else a copy twice as large.
 * NULL with *err set on failure. */
void *niffi_build_grow(niff_file *f, void *array, uint32_t count, size_t elem, const char *what,
                       niff_error *err)
{
    if (!is_pow2_or_zero(count)) return array;
    size_t bytes;
    uint32_t cap = count ? count * 2 : 1;
    if (count >= NIFF_DEFAULT_MAX_COUNT || !niffi_mul_size(cap, elem, &bytes)) {
        niffi_build_fail(err, NIFF_E_LIMIT_COUNT, "too many elements", "%s", what);
        return NULL;
    }
    void *p = niffi_alloc(f, bytes);
    if (!p) {
        niffi_build_fail_alloc(f, err, what);
        return NULL;
    }
    if (count) memcpy(p, array, (size_t)count * elem);
    return p;
}

/* A copy of n elements (NULL when n is 0, or on failure with *err set). */
void *niffi_build_copy_array(niff_file *f, const void *src, uint32_t n, size_t elem,
                             const char *what, niff_error *err)
{
    size_t bytes;
    if (n == 0) return NULL;
    if (!src) {
        niffi_build_fail(err, NIFF_E_INVALID_ARGUMENT, "array is NULL but its count is not 0", "%s",
                         what);
        return NULL;
    }
    if (n > NIFF_DEFAULT_MAX_COUNT || !niffi_mul_size(n, elem, &bytes)) {
        niffi_build_fail(err, NIFF_E_LIMIT_COUNT, "too many elements", "%s", what);
        return NULL;
    }
    void *p = niffi_alloc(f, bytes);
    if (!p)
        niffi_build_fail_alloc(f, err, what);
    else
        memcpy(p, src, bytes);
    return p;
}

/* Append one uint32_t to a link array; returns its position or NIFF_NONE. */
uint32_t niffi_build_push_u32(niff_file *f, uint32_t **array, uint32_t *num, uint32_t value,
                              const char *what, niff_error *err)
{
    uint32_t *a = niffi_build_grow(f, *array, *num, sizeof *a, what, err);
    if (!a) return NIFF_NONE;
    a[*num] = value;
    *array = a;
    return (*num)++;
}
