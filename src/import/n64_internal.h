/* Internals of niff_n64_fit (niff/n64.h): n64_fit.c drives it (scale, triangle
 * order), n64_tex.c fits the textures. */
#ifndef NIFFI_IMPORT_N64_INTERNAL_H
#define NIFFI_IMPORT_N64_INTERNAL_H

#include "niff/model.h"
#include "niff/n64.h"

/* Resizes and converts every TexImg that a Tex shows, fills r->tex.
 * Returns 0, or -1 with *err (out of memory). */
int niffi_n64_fit_textures(niff_file *f, const niff_n64_fit_opts *o, niff_n64_fit_report *r,
                           niff_error *err);

#endif
