/* Decoding texture files for the Assimp front end: PNG (libspng) and JPEG
 * (libjpeg), each only when the build found that library. */
#ifndef NIFF_FRONTEND_IMAGE_H
#define NIFF_FRONTEND_IMAGE_H

#include <stddef.h>
#include <stdint.h>

/* Decodes an image file's bytes into RGBA8888 with row 0 at the bottom, as
 * NIFF stores images (spec §3.13). Returns the pixels (malloc'd) and sets
 * *width, *height; NULL with a reason in why (e.g. "a BMP image: only PNG
 * and JPEG are decoded") otherwise. Images above 2^26 pixels are refused. */
uint8_t *niffi_image_decode(const uint8_t *data, size_t size, uint32_t *width, uint32_t *height,
                            char why[128]);

#endif
