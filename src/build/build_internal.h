/* What the builder's files share (src/build/): argument checks, errors and
 * the growth of arrays without a capacity field (build.c says how). */
#ifndef NIFFI_BUILD_INTERNAL_H
#define NIFFI_BUILD_INTERNAL_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "format/schema.h"
#include "niff/build.h"
#include "rules/rules.h"
#include "util/error.h"

/* Sets *err (the path is printf-style) and returns NIFF_NONE. */
uint32_t niffi_build_fail(niff_error *err, niff_code code, const char *message,
                          const char *path_fmt, ...) NIFFI_PRINTF(4, 5);
/* NIFF_E_INVALID_ARGUMENT at a path with one index. */
uint32_t niffi_build_fail_arg(niff_error *err, const char *message, const char *path_fmt,
                              uint32_t i);
/* Out of memory, or over the model's allocation limit. */
uint32_t niffi_build_fail_alloc(niff_file *f, niff_error *err, const char *what);

/* A model made by niff_new (a read one has exactly sized arrays), of NIFF
 * 2.0 when needs_niff2; else 0 with *err set. */
int niffi_build_model_ok(const niff_file *f, int needs_niff2, niff_error *err);

/* An index that must name an existing element, or may also be NIFF_NONE. */
static inline int in_range(uint32_t index, uint32_t num)
{
    return index < num;
}
static inline int none_or_in_range(uint32_t index, uint32_t num)
{
    return index == NIFF_NONE || index < num;
}
/* The same against the list a REF_* code names, its count from the
 * schema's target table (rules/links.c). */
static inline int ref_ok(const niff_file *f, niff_code ref, uint32_t index)
{
    return niffi_link_check(f, ref, 0, index) == NIFFI_LINK_OK;
}
static inline int ref_or_none_ok(const niff_file *f, niff_code ref, uint32_t index)
{
    niffi_link_state s = niffi_link_check(f, ref, NIFFI_LINK_NONE_OK, index);
    return s == NIFFI_LINK_OK || s == NIFFI_LINK_ABSENT;
}

int niffi_build_name_ok(const niff_file *f, uint32_t name_index);
/* Elements in the list a kind_of_* word names (0 for other kinds). */
uint32_t niffi_build_node_list_num(const niff_file *f, uint32_t kind);
/* The member of `g` that names no group of its list, or NULL. The names
 * lack the prefix of the structure (full_weighted_, weight_, morph_). */
const char *niffi_build_bad_group(const niff_file *f, const niff_groups *g);
/* Vertices in VtxGroup `index` (0 for NIFF_NONE). */
uint32_t niffi_build_vtx_num_of(const niff_file *f, uint32_t index);

/* `array` with room for count + 1 elements (NULL with *err set). */
void *niffi_build_grow(niff_file *f, void *array, uint32_t count, size_t elem, const char *what,
                       niff_error *err);
/* A copy of n elements (NULL when n is 0, or on failure with *err set). */
void *niffi_build_copy_array(niff_file *f, const void *src, uint32_t n, size_t elem,
                             const char *what, niff_error *err);
/* Append one uint32_t to a link array; returns its position or NIFF_NONE. */
uint32_t niffi_build_push_u32(niff_file *f, uint32_t **array, uint32_t *num, uint32_t value,
                              const char *what, niff_error *err);

/* Makes room for element `num` of the array `arr` (grown as above) and
 * zeroes it, or returns NIFF_NONE from the calling function. */
#define APPEND_(f, arr, num, what, err)                                                   \
    do {                                                                                  \
        void *grown_ = niffi_build_grow((f), (arr), (num), sizeof *(arr), (what), (err)); \
        if (!grown_) return NIFF_NONE;                                                    \
        (arr) = grown_;                                                                   \
        memset(&(arr)[(num)], 0, sizeof *(arr));                                          \
    } while (0)

#endif
