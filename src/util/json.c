/* The JSON reader of json.h: recursive descent over a bounded cursor. */
#include "util/json.h"

#include <string.h>

#include "util/error.h"

typedef struct jp {
    const char *s;
    size_t size, pos;
    niffi_arena *arena;
    niff_error *err;
    int failed;
} jp;

static void *jalloc(jp *p, size_t n)
{
    void *m = niffi_arena_alloc(p->arena, n);
    if (!m && !p->failed) {
        p->failed = 1;
        if (niffi_arena_over_budget(p->arena))
            niffi_error_set(p->err, NIFF_E_LIMIT_ALLOC, 1, (uint32_t)p->pos, "",
                            "the JSON tree would need more than the max_alloc limit");
        else
            niffi_error_set(p->err, NIFF_E_OUT_OF_MEMORY, 1, (uint32_t)p->pos, "", "out of memory");
    }
    return m;
}

/* A syntax error at byte `at`, with its line and column. */
static void *syntax(jp *p, size_t at, const char *what)
{
    if (p->failed) return NULL;
    p->failed = 1;
    unsigned line = 1, col = 1;
    for (size_t i = 0; i < at && i < p->size; i++) {
        if (p->s[i] == '\n')
            line++, col = 1;
        else
            col++;
    }
    niffi_error_set(p->err, NIFF_E_JSON_SYNTAX, 1, (uint32_t)(at > UINT32_MAX ? UINT32_MAX : at),
                    "", "line %u, column %u: %s", line, col, what);
    return NULL;
}

static void skip_ws(jp *p)
{
    while (p->pos < p->size && (p->s[p->pos] == ' ' || p->s[p->pos] == '\t' ||
                                p->s[p->pos] == '\n' || p->s[p->pos] == '\r'))
        p->pos++;
}

static int peek(const jp *p)
{
    return p->pos < p->size ? (unsigned char)p->s[p->pos] : -1;
}

static int hex4(jp *p, uint32_t *out)
{
    uint32_t v = 0;
    if (p->size - p->pos < 4) return 0;
    for (int i = 0; i < 4; i++) {
        char c = p->s[p->pos + (size_t)i];
        v <<= 4;
        if (c >= '0' && c <= '9')
            v |= (uint32_t)(c - '0');
        else if (c >= 'a' && c <= 'f')
            v |= (uint32_t)(c - 'a' + 10);
        else if (c >= 'A' && c <= 'F')
            v |= (uint32_t)(c - 'A' + 10);
        else
            return 0;
    }
    p->pos += 4;
    *out = v;
    return 1;
}

static size_t put_utf8(char *o, uint32_t cp)
{
    if (cp < 0x80) {
        o[0] = (char)cp;
        return 1;
    }
    if (cp < 0x800) {
        o[0] = (char)(0xc0 | (cp >> 6));
        o[1] = (char)(0x80 | (cp & 0x3f));
        return 2;
    }
    if (cp < 0x10000) {
        o[0] = (char)(0xe0 | (cp >> 12));
        o[1] = (char)(0x80 | ((cp >> 6) & 0x3f));
        o[2] = (char)(0x80 | (cp & 0x3f));
        return 3;
    }
    o[0] = (char)(0xf0 | (cp >> 18));
    o[1] = (char)(0x80 | ((cp >> 12) & 0x3f));
    o[2] = (char)(0x80 | ((cp >> 6) & 0x3f));
    o[3] = (char)(0x80 | (cp & 0x3f));
    return 4;
}

/* Length of the valid UTF-8 sequence at s (n bytes left), 0 if invalid. */
static size_t utf8_len(const unsigned char *s, size_t n)
{
    size_t len;
    uint32_t cp;
    if (s[0] < 0x80) return 1;
    if (s[0] >= 0xc2 && s[0] <= 0xdf)
        len = 2, cp = s[0] & 0x1fu;
    else if (s[0] >= 0xe0 && s[0] <= 0xef)
        len = 3, cp = s[0] & 0x0fu;
    else if (s[0] >= 0xf0 && s[0] <= 0xf4)
        len = 4, cp = s[0] & 0x07u;
    else
        return 0;
    if (n < len) return 0;
    for (size_t i = 1; i < len; i++) {
        if ((s[i] & 0xc0) != 0x80) return 0;
        cp = cp << 6 | (s[i] & 0x3fu);
    }
    if ((len == 3 && (cp < 0x800 || (cp >= 0xd800 && cp <= 0xdfff))) ||
        (len == 4 && (cp < 0x10000 || cp > 0x10ffff)))
        return 0;
    return len;
}

/* A string at the opening quote: its decoded bytes (never longer than the text). */
static const char *parse_string(jp *p, size_t *out_len)
{
    size_t start = p->pos++;
    size_t end = p->pos;
    while (end < p->size && p->s[end] != '"') end += p->s[end] == '\\' ? 2 : 1;
    if (end >= p->size) return syntax(p, start, "a string without its closing quote");
    char *o = jalloc(p, end - p->pos + 1);
    if (!o) return NULL;
    size_t n = 0;
    while (p->s[p->pos] != '"') {
        unsigned char c = (unsigned char)p->s[p->pos];
        if (c < 0x20) return syntax(p, p->pos, "a control character inside a string");
        if (c != '\\') {
            size_t l = utf8_len((const unsigned char *)p->s + p->pos, end - p->pos);
            if (!l) return syntax(p, p->pos, "a string that is not valid UTF-8");
            memcpy(o + n, p->s + p->pos, l);
            n += l;
            p->pos += l;
            continue;
        }
        size_t esc = p->pos++;
        char e = p->s[p->pos++];
        static const char from[] = "\"\\/bfnrt", to[] = "\"\\/\b\f\n\r\t";
        const char *k = e ? strchr(from, e) : NULL;
        if (k) {
            o[n++] = to[k - from];
            continue;
        }
        uint32_t cp, lo;
        if (e != 'u' || !hex4(p, &cp)) return syntax(p, esc, "an unknown escape in a string");
        if (cp >= 0xdc00 && cp <= 0xdfff) return syntax(p, esc, "a lone low surrogate");
        if (cp >= 0xd800 && cp <= 0xdbff) {
            if (p->size - p->pos < 2 || p->s[p->pos] != '\\' || p->s[p->pos + 1] != 'u')
                return syntax(p, esc, "a high surrogate without its low one");
            p->pos += 2;
            if (!hex4(p, &lo) || lo < 0xdc00 || lo > 0xdfff)
                return syntax(p, esc, "a high surrogate without its low one");
            cp = 0x10000 + ((cp - 0xd800) << 10) + (lo - 0xdc00);
        }
        n += put_utf8(o + n, cp); /* \uXXXX is 6 bytes of text, at most 4 of UTF-8 */
    }
    p->pos++;
    o[n] = 0;
    *out_len = n;
    return o;
}

static int is_digit(int c)
{
    return c >= '0' && c <= '9';
}

static const char *parse_number(jp *p, size_t *out_len)
{
    size_t start = p->pos;
    if (peek(p) == '-') p->pos++;
    if (peek(p) == '0')
        p->pos++;
    else if (is_digit(peek(p)))
        while (is_digit(peek(p))) p->pos++;
    else
        return syntax(p, start, "a number without digits");
    if (peek(p) == '.') {
        p->pos++;
        if (!is_digit(peek(p))) return syntax(p, start, "a number without digits after its '.'");
        while (is_digit(peek(p))) p->pos++;
    }
    if (peek(p) == 'e' || peek(p) == 'E') {
        p->pos++;
        if (peek(p) == '+' || peek(p) == '-') p->pos++;
        if (!is_digit(peek(p))) return syntax(p, start, "a number without exponent digits");
        while (is_digit(peek(p))) p->pos++;
    }
    size_t n = p->pos - start;
    char *o = jalloc(p, n + 1);
    if (!o) return NULL;
    memcpy(o, p->s + start, n);
    o[n] = 0;
    *out_len = n;
    return o;
}

static niffi_json *parse_value(jp *p, int depth);

static niffi_json *parse_container(jp *p, niffi_json *v, int depth)
{
    int object = v->kind == NIFFI_JSON_OBJECT;
    char close = object ? '}' : ']';
    p->pos++;
    skip_ws(p);
    if (peek(p) == close) {
        p->pos++;
        return v;
    }
    niffi_json **tail = &v->child;
    for (;;) {
        const char *key = NULL;
        size_t key_len;
        skip_ws(p);
        if (object) {
            if (peek(p) != '"') return syntax(p, p->pos, "a member name (a string) expected");
            if (!(key = parse_string(p, &key_len))) return NULL;
            skip_ws(p);
            if (peek(p) != ':') return syntax(p, p->pos, "':' expected after a member name");
            p->pos++;
        }
        niffi_json *item = parse_value(p, depth + 1);
        if (!item) return NULL;
        item->key = key;
        *tail = item;
        tail = &item->next;
        v->num++;
        skip_ws(p);
        if (peek(p) == ',') {
            p->pos++;
            continue;
        }
        if (peek(p) == close) {
            p->pos++;
            return v;
        }
        return syntax(p, p->pos, object ? "',' or '}' expected" : "',' or ']' expected");
    }
}

static niffi_json *parse_value(jp *p, int depth)
{
    skip_ws(p);
    if (depth > NIFFI_JSON_MAX_DEPTH) return syntax(p, p->pos, "nested too deeply");
    niffi_json *v = jalloc(p, sizeof *v);
    if (!v) return NULL;
    v->pos = (uint32_t)(p->pos > UINT32_MAX ? UINT32_MAX : p->pos);
    int c = peek(p);
    static const struct {
        const char *word;
        niffi_json_kind kind;
    } words[] = {{"null", NIFFI_JSON_NULL}, {"false", NIFFI_JSON_FALSE}, {"true", NIFFI_JSON_TRUE}};
    for (size_t i = 0; i < 3; i++) {
        size_t n = strlen(words[i].word);
        if (p->size - p->pos >= n && memcmp(p->s + p->pos, words[i].word, n) == 0) {
            p->pos += n;
            v->kind = words[i].kind;
            return v;
        }
    }
    if (c == '{' || c == '[') {
        v->kind = c == '{' ? NIFFI_JSON_OBJECT : NIFFI_JSON_ARRAY;
        return parse_container(p, v, depth);
    }
    if (c == '"') {
        v->kind = NIFFI_JSON_STRING;
        v->str = parse_string(p, &v->len);
        return v->str ? v : NULL;
    }
    if (c == '-' || is_digit(c)) {
        v->kind = NIFFI_JSON_NUMBER;
        v->str = parse_number(p, &v->len);
        return v->str ? v : NULL;
    }
    return syntax(p, p->pos,
                  c < 0 ? "the text ends where a value is expected" : "a value expected");
}

niffi_json *niffi_json_parse(const char *text, size_t size, niffi_arena *arena, niff_error *err)
{
    niffi_error_clear(err);
    jp p = {text, size, 0, arena, err, 0};
    niffi_json *v = parse_value(&p, 0);
    if (!v) return NULL;
    skip_ws(&p);
    if (p.pos != size) return syntax(&p, p.pos, "text after the JSON value");
    return v;
}

const niffi_json *niffi_json_get(const niffi_json *object, const char *key)
{
    if (!object || object->kind != NIFFI_JSON_OBJECT) return NULL;
    for (const niffi_json *m = object->child; m; m = m->next)
        if (strcmp(m->key, key) == 0) return m;
    return NULL;
}

const char *niffi_json_kind_name(niffi_json_kind kind)
{
    switch (kind) {
    case NIFFI_JSON_NULL: return "null";
    case NIFFI_JSON_FALSE:
    case NIFFI_JSON_TRUE: return "a boolean";
    case NIFFI_JSON_NUMBER: return "a number";
    case NIFFI_JSON_STRING: return "a string";
    case NIFFI_JSON_ARRAY: return "an array";
    case NIFFI_JSON_OBJECT: return "an object";
    }
    return "a value";
}
