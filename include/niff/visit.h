/* Generic walk over every field of a model, in file order, with the spec's
 * field names: what `niff dump` and any other field-by-field consumer
 * (diffing, printing, scripting bridges) are built on. */
#ifndef NIFF_VISIT_H
#define NIFF_VISIT_H

#include "niff/model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum niff_value_kind {
    NIFF_VALUE_U32,    /* value points to a uint32_t */
    NIFF_VALUE_F32,    /* value points to a float */
    NIFF_VALUE_STRING, /* value points to a NUL-terminated char array */
    NIFF_VALUE_BYTES   /* value points to `size` raw bytes */
} niff_value_kind;

/* Callbacks; any may be NULL. `name` is the spec field name; `index` is the
 * position inside the enclosing array, or NIFF_NONE outside arrays. `offset`
 * is the byte offset of the item in the file the model was read from (0 for
 * parts of built models that were never read). A non-zero return stops the
 * walk and is returned by niff_visit(). */
typedef struct niff_visitor {
    void *user;
    /* a structure: a list, an element, a record */
    int (*begin_struct)(void *user, const char *name, uint32_t index, const char *type_name,
                        uint32_t offset);
    int (*end_struct)(void *user);
    /* an array of values or structures */
    int (*begin_array)(void *user, const char *name, uint32_t count);
    int (*end_array)(void *user);
    int (*value)(void *user, const char *name, uint32_t index, niff_value_kind kind,
                 const void *value, uint32_t size, uint32_t offset);
} niff_visitor;

/* Walks FileHeader, then every present list in file order. */
int niff_visit(const niff_file *file, const niff_visitor *visitor);

#ifdef __cplusplus
}
#endif

#endif
