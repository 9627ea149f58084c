/* A tiny streaming JSON writer for the CLI: compact output (no spaces or
 * newlines inside the document), commas handled by a nesting stack.
 *
 * Numbers: uint32_t and uint64_t in decimal; a float as the shortest text
 * that reads back as the same float32 (0.39999998, not 0.399999976), always
 * with a '.' or an exponent (1.0, -0.0, 1e+20), so that every JSON reader
 * takes it for a float. A float that is not finite (NaN, ±inf) has no JSON
 * number: json_f32 writes null, and the caller records the raw bits
 * elsewhere (docs/cli.md says where).
 * Strings are escaped per RFC 8259; bytes 0x00-0x1f, 0x7f and 0x80-0xff are
 * written as \u00XX, i.e. the input is read as Latin-1, so any byte string
 * becomes valid UTF-8 JSON. */
#ifndef NIFF_CLI_JSON_H
#define NIFF_CLI_JSON_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <niff/niff.h>

#define JSON_MAX_DEPTH 64

#define JSON_BUFFER 16384

typedef struct json_writer {
    FILE *out;
    int depth;
    /* per open container: has it got an item yet (then the next needs a comma) */
    unsigned char has_item[JSON_MAX_DEPTH];
    /* json_init_buffered: the text not yet written to `out` */
    int buffered;
    size_t len;
    char buf[JSON_BUFFER];
} json_writer;

void json_init(json_writer *w, FILE *out);
/* The same, but the text is collected here and written in large pieces: at
 * the end of the document (the close of its outermost container) and at
 * json_finish. Only for a caller that writes nothing else to `out` while
 * the document is open. */
void json_init_buffered(json_writer *w, FILE *out);

/* `key` is the member name inside an object, NULL inside an array or for
 * the document itself. */
void json_begin_object(json_writer *w, const char *key);
void json_end_object(json_writer *w);
void json_begin_array(json_writer *w, const char *key);
void json_end_array(json_writer *w);

void json_u32(json_writer *w, const char *key, uint32_t v);
void json_u64(json_writer *w, const char *key, uint64_t v);
/* A finite float as json_f32 writes it, into buf; returns buf. */
#define JSON_F32_MAX 32
const char *json_format_f32(char buf[JSON_F32_MAX], float v);
/* Writes null for a non-finite float; returns 0 then, 1 otherwise. */
int json_f32(json_writer *w, const char *key, float v);
void json_null(json_writer *w, const char *key);
void json_bool(json_writer *w, const char *key, int v);
void json_string(json_writer *w, const char *key, const char *s);
/* Bytes as a string of lowercase hex digits, two per byte. */
void json_hex(json_writer *w, const char *key, const void *data, size_t size);

/* A diagnostic's members, into the object being written: "code" (E0412),
 * "offset" (null when the error has none), "path", "message". */
void json_diagnostic(json_writer *w, const niff_error *e);

/* Ends the document with a newline. */
void json_finish(json_writer *w);

/* The JSON-escaped form of s, quotes included, written to `out`. */
void json_write_escaped(FILE *out, const char *s);

#endif
