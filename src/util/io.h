/* Files as bytes, for the layers that give them a meaning (src/api/): the
 * whole of a file read into memory, and bytes written the way niff_write_bytes
 * writes them (io.c says how: symlinks, devices, atomic replacement, mode). */
#ifndef NIFFI_IO_H
#define NIFFI_IO_H

#include <stddef.h>
#include <stdint.h>

#include "niff/niff.h"

/* Read `path` (NULL: standard input) whole into *out (from `a`; the caller
 * frees it with `a`). Reading stops at `limit` + 1 bytes, so a file over the
 * limit comes back as a prefix longer than `limit` for the caller to refuse
 * (niff_read_file lets the reader's own size check name the limit,
 * niff_read_bytes says it itself). Returns 0, or -1 with *err set
 * (NIFF_E_IO naming the path and the system's reason, NIFF_E_OUT_OF_MEMORY)
 * and *out NULL. */
int niffi_read_bytes(const niff_allocator *a, const char *path, size_t limit, uint8_t **out,
                     size_t *out_size, niff_error *err);

/* niff_write_bytes, with the memory for paths from `a`. */
int niffi_write_bytes(const niff_allocator *a, const char *path, const void *data, size_t size,
                      niff_error *err);

#endif
