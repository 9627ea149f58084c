/* The JSON of `niff dump --json` back into a model, by the layout tables of
 * schema.c (the inverse of niff_visit with the dump's JSON visitor), and the
 * comparison of a written file with the JSON it came from.
 *
 * Every value is taken as given except the fields the data decides (the
 * derived fields): an array's count member is its length, this_*_index is
 * the element's position, a list header size is recomputed when its list's
 * counts changed, and sizes, size arrays, FileHeader byte counts and name
 * padding are left to the writer. niffi_json_derived then says which of them
 * the written file has differently from the JSON (docs/decisions.md,
 * "niff build: derived fields"). */
#ifndef NIFFI_JSON_MODEL_H
#define NIFFI_JSON_MODEL_H

#include <stddef.h>
#include <stdint.h>

#include "niff/niff.h"
#include "util/json.h"

/* The model of the dump `doc` in a new arena (budget max_alloc, memory from
 * `allocator`, NULL: the C library), or NULL with *err: NIFF_E_JSON_VALUE /
 * NIFF_E_JSON_MEMBER with the JSON pointer of the bad value in err->path and
 * what was expected in the message. */
niff_file *niffi_json_to_model(const niffi_json *doc, size_t max_alloc,
                               const niff_allocator *allocator, niff_error *err);

/* One derived field the written file has differently from the JSON. */
typedef struct niffi_derived {
    char pointer[NIFF_PATH_MAX]; /* JSON pointer of the field */
    uint32_t given, written;
    uint32_t offset; /* of the word in the written file */
    int is_word;     /* a word of the file (a name's padding is not) */
} niffi_derived;

/* Calls `fn` for every value of `written` (a model read from the bytes
 * written from niffi_json_to_model(doc)) that differs from `doc`. Returns 0,
 * or -1 with *err when the two do not have the same structure (an internal
 * error) or fn returns non-zero. */
int niffi_json_derived(const niffi_json *doc, const niff_file *written,
                       int (*fn)(void *user, const niffi_derived *d), void *user, niff_error *err);

#endif
