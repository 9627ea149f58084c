/* A file that does not parse: its words by the layout tables, and what of
 * it reads (niff dump --raw, niff dump and niff check of a damaged file).
 *
 * niff_raw_walk needs only a FileHeader that reads far enough to give the
 * list sizes; it splits the rest of the bytes into the lists the FileHeader
 * names (docs/decisions.md, "Raw dump: where the lists are"), and each list
 * into its elements by its size array, naming every header word it can from
 * the schema. Nothing is taken on trust: a size that runs past the end of
 * the data shows the bytes that are there, with a note that says so. */
#ifndef NIFF_RAW_H
#define NIFF_RAW_H

#include "niff/niff.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Callbacks; any may be NULL. A non-zero return stops the walk and is
 * returned by niff_raw_walk. */
typedef struct niff_raw_visitor {
    void *user;
    /* A part of the file: "FileHeader", a list ("ObjList"), an element of a
     * list's array (name "obj", index i, type "Obj"), or "(after the lists)"
     * for bytes after the last list. `size` bytes from `offset`, within the
     * data. */
    int (*begin)(void *user, const char *name, uint32_t index, const char *type_name,
                 uint32_t offset, uint32_t size);
    int (*end)(void *user);
    /* One word of the field `name` at `offset` (index: NIFF_NONE, or the
     * entry of an array field). */
    int (*field)(void *user, uint32_t offset, const uint8_t *word, const char *name,
                 uint32_t index);
    /* `n` bytes (1 to 16; whole words except at the end of a part) at
     * `offset` of an area: `area` names it ("nintendo_extension_block",
     * "user_extension_block"), NULL for contents the schema does not name
     * from the bytes alone. */
    int (*words)(void *user, uint32_t offset, const uint8_t *bytes, uint32_t n, const char *area);
    /* Something about the part just begun: a size that disagrees, a tag
     * that is not the list's, bytes past the end of the data. */
    int (*note)(void *user, uint32_t offset, const char *message);
} niff_raw_visitor;

/* Walks every byte of `data`. Returns 0, the visitor's non-zero return, or
 * -1 with *err set when the FileHeader does not give the list sizes (fewer
 * than 16 bytes, a file_header_num_byte that does not fit). */
int niff_raw_walk(const void *data, size_t size, const niff_raw_visitor *visitor, niff_error *err);

/* How far niff_read_prefix got. */
typedef struct niff_read_extent {
    uint32_t complete; /* the part of the file the model holds ends here: at the damaged list
                          (0: the FileHeader is damaged; the file size: the file reads) */
    uint32_t read;     /* and the reading stopped here: past the bytes it took from the
                          damaged structure and past the word of the error's offset */
} niff_read_extent;

/* Like niff_read_memory, but a file that fails after its FileHeader gives
 * the model of the FileHeader and of every list that read whole before the
 * fault (in list_order; the damaged list and those after it are absent),
 * with *err the reader's error (code NIFF_E_OK when the file reads). NULL
 * when the FileHeader itself does not read, or on running out of memory.
 * `extent` may be NULL. */
niff_file *niff_read_prefix(const void *data, size_t size, const niff_read_opts *opts,
                            niff_read_extent *extent, niff_error *err);

#ifdef __cplusplus
}
#endif

#endif
