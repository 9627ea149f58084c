#include "convert/json_out.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void niffi_json_init(niffi_json *j, niffi_bytes *out)
{
    memset(j, 0, sizeof *j);
    j->out = out;
}

static void put_string(niffi_bytes *b, const char *s)
{
    niffi_bytes_byte(b, '"');
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p == '"' || *p == '\\') {
            niffi_bytes_byte(b, '\\');
            niffi_bytes_byte(b, *p);
        } else if (*p < 0x20 || *p >= 0x7f) {
            /* names are ASCII in the spec; anything else is kept as a byte escape */
            niffi_bytes_printf(b, "\\u%04x", (unsigned)*p);
        } else {
            niffi_bytes_byte(b, *p);
        }
    }
    niffi_bytes_byte(b, '"');
}

/* The comma and key before a value. */
static void begin_value(niffi_json *j, const char *key)
{
    if (j->count[j->depth]++) niffi_bytes_byte(j->out, ',');
    if (key) {
        put_string(j->out, key);
        niffi_bytes_byte(j->out, ':');
    }
}

static void open(niffi_json *j, const char *key, char c)
{
    begin_value(j, key);
    niffi_bytes_byte(j->out, (uint8_t)c);
    if (j->depth + 1 >= NIFFI_JSON_DEPTH) {
        j->out->failed = 1; /* deeper than any document the converters write */
        return;
    }
    j->depth++;
    j->count[j->depth] = 0;
    j->close[j->depth] = c == '{' ? '}' : ']';
}

void niffi_json_object(niffi_json *j, const char *key)
{
    open(j, key, '{');
}

void niffi_json_array(niffi_json *j, const char *key)
{
    open(j, key, '[');
}

void niffi_json_end(niffi_json *j)
{
    if (j->depth == 0) return;
    niffi_bytes_byte(j->out, (uint8_t)j->close[j->depth]);
    j->depth--;
}

void niffi_json_string(niffi_json *j, const char *key, const char *v)
{
    begin_value(j, key);
    put_string(j->out, v ? v : "");
}

void niffi_json_u32(niffi_json *j, const char *key, uint32_t v)
{
    begin_value(j, key);
    niffi_bytes_printf(j->out, "%lu", (unsigned long)v);
}

void niffi_json_f32(niffi_json *j, const char *key, float v)
{
    char buf[32];
    begin_value(j, key);
    niffi_bytes_str(j->out, niffi_float_text(v, buf));
}

void niffi_json_f32_exact(niffi_json *j, const char *key, float v)
{
    begin_value(j, key);
    if (!isfinite(v) || v == 0)
        niffi_bytes_byte(j->out, '0');
    else
        niffi_bytes_printf(j->out, "%.17g", (double)v);
}

void niffi_json_bool(niffi_json *j, const char *key, int v)
{
    begin_value(j, key);
    niffi_bytes_str(j->out, v ? "true" : "false");
}

void niffi_json_raw(niffi_json *j, const char *key, const uint8_t *text, size_t n)
{
    begin_value(j, key);
    niffi_bytes_put(j->out, text, n);
}
