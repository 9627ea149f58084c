/* The CLI's JSON writer (json.h). */
#include "json.h"

#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void json_init(json_writer *w, FILE *out)
{
    w->out = out;
    w->depth = 0;
    w->has_item[0] = 0;
}

void json_write_escaped(FILE *out, const char *s)
{
    fputc('"', out);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        switch (*p) {
        case '"': fputs("\\\"", out); break;
        case '\\': fputs("\\\\", out); break;
        case '\n': fputs("\\n", out); break;
        case '\r': fputs("\\r", out); break;
        case '\t': fputs("\\t", out); break;
        default:
            if (*p < 0x20 || *p >= 0x7f)
                fprintf(out, "\\u%04x", *p);
            else
                fputc(*p, out);
        }
    }
    fputc('"', out);
}

/* The separator and key that precede every item. */
static void item(json_writer *w, const char *key)
{
    if (w->has_item[w->depth]) fputc(',', w->out);
    w->has_item[w->depth] = 1;
    if (key) {
        json_write_escaped(w->out, key);
        fputc(':', w->out);
    }
}

static void open_container(json_writer *w, const char *key, int bracket)
{
    item(w, key);
    fputc(bracket, w->out);
    /* deeper than any NIFF structure nests: keep the output valid, lose commas */
    if (w->depth < JSON_MAX_DEPTH - 1) w->has_item[++w->depth] = 0;
}

static void close_container(json_writer *w, int bracket)
{
    fputc(bracket, w->out);
    if (w->depth > 0) w->depth--;
}

void json_begin_object(json_writer *w, const char *key)
{
    open_container(w, key, '{');
}
void json_end_object(json_writer *w)
{
    close_container(w, '}');
}
void json_begin_array(json_writer *w, const char *key)
{
    open_container(w, key, '[');
}
void json_end_array(json_writer *w)
{
    close_container(w, ']');
}

void json_u32(json_writer *w, const char *key, uint32_t v)
{
    item(w, key);
    fprintf(w->out, "%" PRIu32, v);
}

void json_u64(json_writer *w, const char *key, uint64_t v)
{
    item(w, key);
    fprintf(w->out, "%" PRIu64, v);
}

const char *json_format_f32(char buf[JSON_F32_MAX], float v)
{
    /* the fewest significant digits that read back as the same float32
     * (9 always do), found in exponent form */
    int digits = 1;
    for (; digits < 9; digits++) {
        snprintf(buf, JSON_F32_MAX, "%.*e", digits - 1, (double)v);
        if (strtof(buf, NULL) == v) break;
    }
    snprintf(buf, JSON_F32_MAX, "%.*e", digits - 1, (double)v);
    /* as Python's repr: plain notation for exponents -4 .. 15, so 90.0, not 9e+01 */
    const char *e = strchr(buf, 'e');
    int exp10 = e ? atoi(e + 1) : 0;
    if (exp10 < -4 || exp10 >= 16) return buf;
    int decimals = digits - 1 - exp10;
    if (decimals >= 0) {
        snprintf(buf, JSON_F32_MAX, "%.*f", decimals, (double)v);
    } else {
        /* an integer with more places than digits: the digits, then zeros
         * (33584490.0, not the exact 33584488.0) */
        char mant[16];
        size_t n = 0;
        for (const char *p = buf; p < e && n < sizeof mant - 1; p++)
            if (*p != '.') mant[n++] = *p;
        mant[n] = '\0';
        snprintf(buf, JSON_F32_MAX, "%s%.*s", mant, -decimals, "000000000000000");
    }
    /* 1 -> 1.0, -0 -> -0.0: a JSON reader must see a float, not an integer */
    if (!strchr(buf, '.')) strcat(buf, ".0");
    return buf;
}

int json_f32(json_writer *w, const char *key, float v)
{
    item(w, key);
    if (!isfinite(v)) {
        fputs("null", w->out);
        return 0;
    }
    char buf[JSON_F32_MAX];
    fputs(json_format_f32(buf, v), w->out);
    return 1;
}

void json_bool(json_writer *w, const char *key, int v)
{
    item(w, key);
    fputs(v ? "true" : "false", w->out);
}

void json_null(json_writer *w, const char *key)
{
    item(w, key);
    fputs("null", w->out);
}

void json_diagnostic(json_writer *w, const niff_error *e)
{
    char code[8];
    json_string(w, "code", niff_code_name(e->code, code));
    if (e->has_offset)
        json_u32(w, "offset", e->offset);
    else
        json_null(w, "offset");
    json_string(w, "path", e->path);
    json_string(w, "message", e->message);
}

void json_string(json_writer *w, const char *key, const char *s)
{
    item(w, key);
    json_write_escaped(w->out, s);
}

void json_hex(json_writer *w, const char *key, const void *data, size_t size)
{
    const unsigned char *p = data;
    item(w, key);
    fputc('"', w->out);
    for (size_t i = 0; i < size; i++) fprintf(w->out, "%02x", p[i]);
    fputc('"', w->out);
}

void json_finish(json_writer *w)
{
    fputc('\n', w->out);
    fflush(w->out);
}
