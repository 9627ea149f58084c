/* A strict JSON reader (RFC 8259) into a tree in an arena, for `niff build`
 * (docs/decisions.md, "JSON input: our own reader"). Numbers keep their text,
 * so a caller parses them exactly as the type it needs (strtof for a float32,
 * digits for a uint32_t) instead of through a double. Strings are decoded to
 * UTF-8. Nesting is bounded by NIFFI_JSON_MAX_DEPTH; every node comes from
 * the arena, whose budget bounds the memory. */
#ifndef NIFFI_JSON_H
#define NIFFI_JSON_H

#include <stddef.h>
#include <stdint.h>

#include "niff/niff.h"
#include "util/arena.h"

#define NIFFI_JSON_MAX_DEPTH 64

typedef enum niffi_json_kind {
    NIFFI_JSON_NULL,
    NIFFI_JSON_FALSE,
    NIFFI_JSON_TRUE,
    NIFFI_JSON_NUMBER,
    NIFFI_JSON_STRING,
    NIFFI_JSON_ARRAY,
    NIFFI_JSON_OBJECT
} niffi_json_kind;

typedef struct niffi_json niffi_json;
struct niffi_json {
    niffi_json_kind kind;
    uint32_t pos;    /* byte offset of the value in the text */
    const char *key; /* member name inside an object (UTF-8, NUL-terminated), else NULL */
    /* NUMBER: its text; STRING: its decoded bytes; both NUL-terminated */
    const char *str;
    size_t len;
    niffi_json *child; /* ARRAY / OBJECT: the first item or member */
    niffi_json *next;  /* the next item or member of the container */
    uint32_t num;      /* ARRAY / OBJECT: how many */
};

/* Parses the whole text (one value, whitespace around it). NULL with *err
 * set on failure: NIFF_E_JSON_SYNTAX with the byte offset, the line and
 * column in the message; NIFF_E_OUT_OF_MEMORY / NIFF_E_LIMIT_ALLOC. */
niffi_json *niffi_json_parse(const char *text, size_t size, niffi_arena *arena, niff_error *err);

/* The member `key` of an object, or NULL. */
const niffi_json *niffi_json_get(const niffi_json *object, const char *key);

/* A name for the kind, for messages ("an object", "a number"). */
const char *niffi_json_kind_name(niffi_json_kind kind);

#endif
