/* A JSON writer into a niffi_bytes buffer: compact output, commas placed by
 * the writer, strings escaped, floats written so that they read back as
 * the same float (non-finite values become 0). */
#ifndef NIFFI_JSON_OUT_H
#define NIFFI_JSON_OUT_H

#include <stdint.h>

#include "convert/bytes.h"

#define NIFFI_JSON_DEPTH 32

typedef struct niffi_json {
    niffi_bytes *out;
    int depth;
    int count[NIFFI_JSON_DEPTH];  /* values written at each level */
    char close[NIFFI_JSON_DEPTH]; /* the bracket that closes each level */
} niffi_json;

void niffi_json_init(niffi_json *j, niffi_bytes *out);
/* key is NULL inside arrays. */
void niffi_json_object(niffi_json *j, const char *key);
void niffi_json_array(niffi_json *j, const char *key);
void niffi_json_end(niffi_json *j); /* closes the innermost object or array */
void niffi_json_string(niffi_json *j, const char *key, const char *v);
void niffi_json_u32(niffi_json *j, const char *key, uint32_t v);
void niffi_json_f32(niffi_json *j, const char *key, float v);
/* A float written exactly as its double value ("%.17g"), for accessor
 * min / max, which readers compare with the data. */
void niffi_json_f32_exact(niffi_json *j, const char *key, float v);
void niffi_json_bool(niffi_json *j, const char *key, int v);
/* Already-formatted JSON text (e.g. an array built in another buffer). */
void niffi_json_raw(niffi_json *j, const char *key, const uint8_t *text, size_t n);

#endif
