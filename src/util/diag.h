/* niff_diag_list plumbing (include/niff/niff.h): every diagnostic is
 * counted, the first NIFF_DIAG_MAX are stored, memory comes from the list's
 * allocator. Used by the checker (its result) and the pose (its warnings). */
#ifndef NIFFI_DIAG_H
#define NIFFI_DIAG_H

#include <stdarg.h>
#include <stdint.h>

#include "niff/niff.h"
#include "util/error.h"

/* An empty list whose memory will come from `a` (NULL: the C library). */
void niffi_diag_init(niff_diag_list *l, const niff_allocator *a);

/* Counts a diagnostic of `severity` and, while fewer than NIFF_DIAG_MAX are
 * stored, appends it: *out is then the new entry (zeroed, code and severity
 * set), else NULL. Returns 0 only when memory ran out (*out NULL). */
int niffi_diag_push(niff_diag_list *l, niff_code code, niff_severity severity, niff_error **out);

/* Push and fill in; the message is printf-style. Returns 0 when memory ran
 * out. */
int niffi_diag_add(niff_diag_list *l, niff_code code, niff_severity severity, int has_offset,
                   uint32_t offset, const char *path, const char *fmt, ...) NIFFI_PRINTF(7, 8);
int niffi_diag_addv(niff_diag_list *l, niff_code code, niff_severity severity, int has_offset,
                    uint32_t offset, const char *path, const char *fmt, va_list ap);

/* Records that the list is incomplete because memory ran out: one error
 * `code` (NIFF_E_OUT_OF_MEMORY, or NIFF_E_LIMIT_ALLOC past max_alloc) with
 * `message`, appended, or when that fails in place of the last stored
 * diagnostic (none stored: only counted). */
void niffi_diag_incomplete(niff_diag_list *l, niff_code code, const char *message);

/* Sorts the stored diagnostics by offset (those without one first), stably,
 * without allocating. */
void niffi_diag_sort(niff_diag_list *l);

#endif
