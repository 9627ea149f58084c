/* A NIFF file from its JSON form, the output of `niff dump --json` (the
 * inverse of that dump; docs/cli.md describes the JSON, and
 * docs/niff-dump.schema.json states it as a JSON Schema).
 *
 *   niff_json_opts o = {0};
 *   void *bytes; size_t size; niff_error err;
 *   if (niff_build_json(text, text_size, &o, &bytes, &size, &err) != 0) ...
 *   free(bytes);   (with o.allocator when one is set)
 *
 * The dump of a file builds the same bytes. After an edit, the fields the
 * data decides (derived fields: counts, sizes, size arrays, FileHeader byte
 * counts, this_*_index, name padding, a list header size after its list's
 * counts changed) are written as the data needs them, and each one that
 * differs from the JSON is reported to `note`; NIFF_JSON_KEEP_DERIVED writes
 * them as given instead (for building broken files on purpose). */
#ifndef NIFF_JSON_H
#define NIFF_JSON_H

#include <stddef.h>
#include <stdint.h>

#include "niff/niff.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
    /* Write the derived fields as the JSON gives them (the notes say which
     * differ from what the data needs). The result is not checked. */
    NIFF_JSON_KEEP_DERIVED = 1u << 0,
    /* Do not run the checker on the built file (by default a file with a
     * checker error is refused: the error is returned, nothing is built). */
    NIFF_JSON_NO_CHECK = 1u << 1
};

typedef struct niff_json_opts {
    uint32_t flags;           /* NIFF_JSON_* */
    size_t max_alloc;         /* for the JSON tree and the model: 0 = NIFF_DEFAULT_MAX_ALLOC */
    niff_allocator allocator; /* zero: the C library; *out comes from it */
    /* Called once per derived field the written file has differently from
     * the JSON (or, with KEEP_DERIVED, that is kept although it differs):
     * `pointer` is its JSON pointer ("/ObjList/obj/2/this_obj_index"). */
    void (*note)(void *user, const char *pointer, uint32_t given, uint32_t written);
    void *note_user;
} niff_json_opts;

/* Builds the NIFF file the JSON text describes. Returns 0 with the bytes in
 * *out (free them with the options' allocator) and their count in *out_size,
 * or -1 with *err: NIFF_E_JSON_SYNTAX (offset: the byte in the text; the
 * message has the line and column), NIFF_E_JSON_VALUE / NIFF_E_JSON_MEMBER
 * (path: the JSON pointer of the bad value, e.g. "/VtxList/vtx_group/0/vtx/3/x";
 * the message says what was expected), or the checker's first error in the
 * built file (its own code, offset and field path). */
int niff_build_json(const char *text, size_t size, const niff_json_opts *opts, void **out,
                    size_t *out_size, niff_error *err);

#ifdef __cplusplus
}
#endif

#endif
