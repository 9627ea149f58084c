/* PNG encoding of RGBA8 images for the converters, through libspng when the
 * library is built with it (NIFF_HAVE_SPNG; CMake option NIFF_PNG). */
#ifndef NIFFI_PNG_H
#define NIFFI_PNG_H

#include <stdint.h>

#include "convert/bytes.h"

/* 1 when PNG encoding is built in. */
int niffi_png_available(void);

/* Appends a PNG of the w x h RGBA8 image (rows top-down) to out. 0 on
 * success; -1 when PNG is not built in, the image is empty, or encoding
 * fails. */
int niffi_png_encode(const uint8_t *rgba, uint32_t w, uint32_t h, niffi_bytes *out);

#endif
