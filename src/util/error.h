#ifndef NIFFI_ERROR_H
#define NIFFI_ERROR_H

#include "niff/niff.h"

#if defined(__GNUC__) || defined(__clang__)
#define NIFFI_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define NIFFI_PRINTF(a, b)
#endif

/* Fill *err (if not NULL); message is printf-style. */
void niffi_error_set(niff_error *err, niff_code code, int has_offset, uint32_t offset,
                     const char *path, const char *fmt, ...) NIFFI_PRINTF(6, 7);
void niffi_error_clear(niff_error *err);

#endif
