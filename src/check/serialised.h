/* What the checker offers the layers above it beyond include/niff/check.h:
 * the check of bytes the writer just produced, for the write policy
 * (src/api/write_policy.c). */
#ifndef NIFFI_CHECK_SERIALISED_H
#define NIFFI_CHECK_SERIALISED_H

#include <stddef.h>

#include "niff/check.h"

/* niff_check_memory for bytes that niffi_write_buffer just produced (the
 * writer's refusal check): the size fields are computed, so with warnings
 * off the canonical-rewrite comparison is skipped. */
int niffi_check_serialised(const void *data, size_t size, const niff_check_opts *opts,
                           niff_check_result *out);

#endif
