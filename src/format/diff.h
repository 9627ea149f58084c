/* Field-by-field comparison of two models (the checker's size rules, the
 * round-trip property of the fuzz targets and tests). */
#ifndef NIFFI_DIFF_H
#define NIFFI_DIFF_H

#include "niff/niff.h"
#include "niff/visit.h"

/* Called for each value of `a` that differs from the value at the same
 * place in `b`; path names it, offset is where it is in a's file. For
 * U32/F32 values a and b point to the two words. When the two models differ
 * in shape (one has more values), the rest is reported once with kind
 * NIFF_VALUE_BYTES and NULL pointers. */
typedef void (*niffi_diff_fn)(void *user, const char *path, uint32_t offset, niff_value_kind kind,
                              const void *a, const void *b);

/* Number of differences found (0: equal, bit for bit), or -1 on out of
 * memory. Scratch memory comes from `alloc` (NULL: the C library). */
long niffi_diff(const niff_file *a, const niff_file *b, const niff_allocator *alloc,
                niffi_diff_fn fn, void *user);

#endif
