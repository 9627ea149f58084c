/* PNG encoding of RGBA8 images for the converters, through libspng when the
 * library is built with it (NIFF_HAVE_SPNG; CMake option NIFF_PNG). Every
 * block libspng (and its zlib) takes comes from the allocator of `out`. */
#ifndef NIFFI_PNG_H
#define NIFFI_PNG_H

#include <stdint.h>

#include "convert/bytes.h"

/* 1 when PNG encoding is built in. */
int niffi_png_available(void);

/* niffi_png_encode's failure that is the memory's, not the image's: an
 * allocation failed (libspng's, or out's, which then says why: out of memory
 * or NIFFI_BYTES_OVER_LIMIT). A caller fails as it fails for its own memory. */
#define NIFFI_PNG_NO_MEMORY (-2)

/* Appends a PNG of the w x h RGBA8 image (rows top-down) to out. 0 on
 * success; NIFFI_PNG_NO_MEMORY; -1 when PNG is not built in, the image is
 * empty or too large, or libspng refuses it. On failure out holds what it
 * held before (or is failed). */
int niffi_png_encode(const uint8_t *rgba, uint32_t w, uint32_t h, niffi_bytes *out);

#endif
