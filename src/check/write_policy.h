/* The layer above the writer and the checker: what niff_write_memory and
 * niff_write_file do before they hand out bytes (docs/decisions.md, "When the
 * writer refuses a model"). format/write.c only serialises; the checker only
 * judges; this decides, from the options and where the model came from,
 * whether the checker runs and whether its errors refuse the model. */
#ifndef NIFFI_WRITE_POLICY_H
#define NIFFI_WRITE_POLICY_H

#include <stddef.h>
#include <stdint.h>

#include "niff/niff.h"

/* Serialise `f` into *out (malloc'd; the caller frees it) as niff_write_*
 * do. Returns 0, or -1 with *err set and *out NULL: the model cannot be
 * serialised, it is refused (the checker's first error in file order, with
 * its own code, offset and path), or the arguments are bad (f NULL, both
 * NIFF_WRITE_CHECK and NIFF_WRITE_NO_CHECK). */
int niffi_write_checked(const niff_file *f, const niff_write_opts *opts, uint8_t **out,
                        size_t *out_size, niff_error *err);

#endif
