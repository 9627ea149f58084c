/* The CLI's JSON writer (json.h). */
#include "json.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void json_init(json_writer *w, FILE *out)
{
    w->out = out;
    w->depth = 0;
    w->has_item[0] = 0;
    w->buffered = 0;
    w->len = 0;
}

void json_init_buffered(json_writer *w, FILE *out)
{
    json_init(w, out);
    w->buffered = 1;
}

static void flush(json_writer *w)
{
    if (w->len) fwrite(w->buf, 1, w->len, w->out);
    w->len = 0;
}

/* n bytes of the document. */
static void emit(json_writer *w, const void *p, size_t n)
{
    if (!w->buffered) {
        fwrite(p, 1, n, w->out);
        return;
    }
    if (n > sizeof w->buf - w->len) {
        flush(w);
        if (n > sizeof w->buf) {
            fwrite(p, 1, n, w->out);
            return;
        }
    }
    memcpy(w->buf + w->len, p, n);
    w->len += n;
}

static void emit_char(json_writer *w, char c)
{
    if (!w->buffered) {
        fputc(c, w->out);
        return;
    }
    if (w->len == sizeof w->buf) flush(w);
    w->buf[w->len++] = c;
}

/* 1 for the bytes a JSON string holds as they are. */
static const unsigned char json_plain[256] = {
    0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
    1, 1, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1,
    1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 1, 1, 1,
    1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0,
    0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
    0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
    0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
    0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
};

/* s with its quotes, escaped, into buf (cap bytes); returns the length, or
 * 0 when it does not fit. */
static size_t escape_into(char *buf, size_t cap, const char *s)
{
    static const char hex[] = "0123456789abcdef";
    const unsigned char *p = (const unsigned char *)s;
    size_t n = 0;
    while (json_plain[p[n]]) n++; /* stops at the NUL, which is not plain */
    if (!p[n]) {                  /* nothing to escape: most keys and names */
        if (n + 2 > cap) return 0;
        buf[0] = '"';
        memcpy(buf + 1, s, n);
        buf[n + 1] = '"';
        return n + 2;
    }
    if (strlen(s) + 2 > cap) return 0;
    n = 0;
    buf[n++] = '"';
    for (; *p; p++) {
        if (n + 7 > cap) return 0; /* the longest escape and the closing quote */
        unsigned c = *p;
        if (c >= 0x20 && c < 0x7f && c != '"' && c != '\\') {
            buf[n++] = (char)c;
            continue;
        }
        buf[n++] = '\\';
        switch (c) {
        case '"': buf[n++] = '"'; break;
        case '\\': buf[n++] = '\\'; break;
        case '\n': buf[n++] = 'n'; break;
        case '\r': buf[n++] = 'r'; break;
        case '\t': buf[n++] = 't'; break;
        default:
            memcpy(buf + n, "u00", 3);
            n += 3;
            buf[n++] = hex[c >> 4];
            buf[n++] = hex[c & 15];
        }
    }
    buf[n++] = '"';
    return n;
}

void json_write_escaped(FILE *out, const char *s)
{
    char buf[256];
    size_t n = escape_into(buf, sizeof buf, s);
    if (n) {
        fwrite(buf, 1, n, out);
        return;
    }
    /* a long string: plain runs at once, escapes between them */
    const unsigned char *p = (const unsigned char *)s, *run = p;
    fputc('"', out);
    for (; *p; p++) {
        char e[8];
        if (*p >= 0x20 && *p < 0x7f && *p != '"' && *p != '\\') continue;
        fwrite(run, 1, (size_t)(p - run), out);
        run = p + 1;
        char one[2] = {(char)*p, 0};
        size_t k = escape_into(e, sizeof e, one); /* "\x" with its quotes */
        fwrite(e + 1, 1, k - 2, out);
    }
    fwrite(run, 1, (size_t)(p - run), out);
    fputc('"', out);
}

/* json_write_escaped into the document. */
static void write_escaped(json_writer *w, const char *s)
{
    char buf[256];
    size_t n = escape_into(buf, sizeof buf, s);
    if (n) {
        emit(w, buf, n);
        return;
    }
    flush(w);
    json_write_escaped(w->out, s);
}

/* The separator and key that precede every item. */
static void item(json_writer *w, const char *key)
{
    if (w->has_item[w->depth]) emit_char(w, ',');
    w->has_item[w->depth] = 1;
    if (key) {
        write_escaped(w, key);
        emit_char(w, ':');
    }
}

/* An item whose value is the text val (vlen bytes, at most 64): separator,
 * key and value in one write. */
static void item_value(json_writer *w, const char *key, const char *val, size_t vlen)
{
    char buf[256];
    size_t n = 0;
    if (w->has_item[w->depth]) buf[n++] = ',';
    if (key) {
        size_t k = escape_into(buf + n, sizeof buf - n - vlen - 1, key);
        if (!k) { /* a long key */
            item(w, key);
            emit(w, val, vlen);
            return;
        }
        n += k;
        buf[n++] = ':';
    }
    w->has_item[w->depth] = 1;
    memcpy(buf + n, val, vlen);
    emit(w, buf, n + vlen);
}

static void open_container(json_writer *w, const char *key, int bracket)
{
    char c = (char)bracket;
    item_value(w, key, &c, 1);
    /* deeper than any NIFF structure nests: keep the output valid, lose commas */
    if (w->depth < JSON_MAX_DEPTH - 1) w->has_item[++w->depth] = 0;
}

static void close_container(json_writer *w, int bracket)
{
    emit_char(w, (char)bracket);
    if (w->depth > 0) w->depth--;
    if (w->depth == 0) flush(w);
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

/* "00" to "99": two decimal digits a step. */
static const char digit_pairs[201] = "00010203040506070809101112131415161718192021222324"
                                     "25262728293031323334353637383940414243444546474849"
                                     "50515253545556575859606162636465666768697071727374"
                                     "75767778798081828384858687888990919293949596979899";

/* v in decimal, without printf. */
static void u64_item(json_writer *w, const char *key, uint64_t v)
{
    char buf[24], *p = buf + sizeof buf;
    while (v >= 100) {
        p -= 2;
        memcpy(p, digit_pairs + 2 * (v % 100), 2);
        v /= 100;
    }
    if (v >= 10) {
        p -= 2;
        memcpy(p, digit_pairs + 2 * v, 2);
    } else {
        *--p = (char)('0' + v);
    }
    item_value(w, key, p, (size_t)(buf + sizeof buf - p));
}

void json_u32(json_writer *w, const char *key, uint32_t v)
{
    u64_item(w, key, v);
}

void json_u64(json_writer *w, const char *key, uint64_t v)
{
    u64_item(w, key, v);
}

/* ---- the shortest float32 text, exactly as the printf search found it
 *
 * The text is the fewest significant digits d (1..9) whose correctly
 * rounded value (the float's exact value rounded to d digits, ties to even,
 * as printf's %.*e rounds it) reads back as the same float32 (strtof: the
 * nearest float, ties to the even mantissa). That is decided here without
 * printf or strtof: the float's exact decimal digits, and those of the two
 * midpoints to its neighbours, come from integer arithmetic (dec_digits);
 * a d-digit candidate reads back as v when it lies between the midpoints
 * (on one only when v's mantissa is even). tests/test_json.c compares this
 * with the printf search; docs/bench.md records the check of every float. */

#define DEC_DIGITS 10 /* significant digits kept: enough to round to 9 */

/* The leading decimal digits of a positive x = mant * 2^e2 (mant < 2^27):
 * DEC_DIGITS digits as one integer v (10^9 <= v < 10^10), the power of ten
 * of its first digit, and whether any digit after them is non-zero. */
typedef struct dec {
    uint64_t v;
    int exp10;
    int sticky;
} dec;

static const uint64_t pow10_u64[DEC_DIGITS + 1] = {
    1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000, 1000000000, 10000000000u};

#define LIMBS 6 /* 32-bit limbs: 2^130 (integers) and 2^151 · 10 (fractions) fit */

/* n = n * k + carry over `len` limbs; returns the carry out. */
static uint32_t limbs_mul_small(uint32_t *n, int len, uint32_t k, uint32_t carry)
{
    for (int i = 0; i < len; i++) {
        uint64_t t = (uint64_t)n[i] * k + carry;
        n[i] = (uint32_t)t;
        carry = (uint32_t)(t >> 32);
    }
    return carry;
}

/* n /= k over `len` limbs (most significant last); returns the remainder. */
static uint32_t limbs_div_small(uint32_t *n, int len, uint32_t k)
{
    uint64_t r = 0;
    for (int i = len - 1; i >= 0; i--) {
        uint64_t t = r << 32 | n[i];
        n[i] = (uint32_t)(t / k);
        r = t % k;
    }
    return (uint32_t)r;
}

static void dec_put(dec *out, int *n, int digit)
{
    if (*n < DEC_DIGITS)
        out->v = out->v * 10 + (uint64_t)digit, ++*n;
    else if (digit)
        out->sticky = 1;
}

/* The digits of an integer (most significant first), at most 40 of them. */
static int integer_digits(uint32_t *n, int len, unsigned char *digits)
{
    unsigned char rev[48];
    int k = 0;
    for (;;) {
        int zero = 1;
        for (int i = 0; i < len; i++) zero &= n[i] == 0;
        if (zero) break;
        uint32_t chunk = limbs_div_small(n, len, 1000000000u);
        for (int j = 0; j < 9; j++, chunk /= 10) rev[k++] = (unsigned char)(chunk % 10);
    }
    while (k > 0 && rev[k - 1] == 0) k--; /* the zeros the last chunk padded */
    for (int i = 0; i < k; i++) digits[i] = rev[k - 1 - i];
    return k;
}

static void dec_digits_limbs(uint32_t mant, int e2, dec *out)
{
    int n = 0;
    out->sticky = 0;
    out->v = 0;
    if (e2 >= 0) {
        /* an integer: mant << e2 */
        unsigned char digits[48];
        int k;
        if (e2 <= 36) {
            uint64_t t = (uint64_t)mant << e2; /* < 2^63 */
            unsigned char rev[24];
            int m = 0;
            while (t) rev[m++] = (unsigned char)(t % 10), t /= 10;
            for (k = 0; k < m; k++) digits[k] = rev[m - 1 - k];
        } else {
            uint32_t limb[LIMBS] = {0};
            int word = e2 / 32, bit = e2 % 32;
            limb[word] = mant << bit;
            if (bit && word + 1 < LIMBS) limb[word + 1] = (uint32_t)((uint64_t)mant >> (32 - bit));
            k = integer_digits(limb, LIMBS, digits);
        }
        out->exp10 = k - 1;
        for (int i = 0; i < k; i++) dec_put(out, &n, digits[i]);
        while (n < DEC_DIGITS) out->v *= 10, n++;
        return;
    }
    int k = -e2; /* fractional bits */
    uint32_t ip = k < 32 ? mant >> k : 0;
    out->exp10 = -1;
    if (ip) {
        unsigned char digits[16];
        uint32_t t = ip;
        int m = 0;
        while (t) digits[m++] = (unsigned char)(t % 10), t /= 10;
        out->exp10 = m - 1;
        while (m) dec_put(out, &n, digits[--m]);
    }
    if (k <= 59) {
        /* the fraction in one word: f < 2^k, f * 10 < 2^63 */
        uint64_t mask = ((uint64_t)1 << k) - 1, f = (uint64_t)mant & mask;
        while (f && n < DEC_DIGITS) {
            f *= 10;
            int digit = (int)(f >> k);
            f &= mask;
            if (n == 0 && digit == 0)
                out->exp10--;
            else
                dec_put(out, &n, digit);
        }
        if (f) out->sticky = 1;
    } else {
        /* f = mant (< 2^27 < 2^k) with k fractional bits, in limbs; nine
         * digits a step: f * 10^9, whose bits from k up are the digits */
        uint32_t limb[LIMBS] = {mant, 0, 0, 0, 0, 0};
        int top = k / 32, bit = k % 32;
        for (;;) {
            int zero = 1;
            for (int i = 0; i < LIMBS; i++) zero &= limb[i] == 0;
            if (zero || n == DEC_DIGITS) {
                if (!zero) out->sticky = 1;
                break;
            }
            limbs_mul_small(limb, LIMBS, 1000000000u, 0);
            uint64_t hi = (uint64_t)limb[top] >> bit;
            if (top + 1 < LIMBS) hi |= (uint64_t)limb[top + 1] << (32 - bit);
            uint32_t chunk = (uint32_t)hi; /* < 10^9 */
            limb[top] &= ((uint32_t)1 << bit) - 1;
            for (int i = top + 1; i < LIMBS; i++) limb[i] = 0;
            unsigned char nine[9];
            for (int j = 8; j >= 0; j--, chunk /= 10) nine[j] = (unsigned char)(chunk % 10);
            for (int j = 0; j < 9; j++) {
                if (n == 0 && nine[j] == 0)
                    out->exp10--;
                else
                    dec_put(out, &n, nine[j]);
            }
        }
    }
    while (n < DEC_DIGITS) out->v *= 10, n++;
}

#if defined(__SIZEOF_INT128__)
__extension__ typedef unsigned __int128 u128;

static const uint64_t pow5_u64[28] = {1u,
                                      5u,
                                      25u,
                                      125u,
                                      625u,
                                      3125u,
                                      15625u,
                                      78125u,
                                      390625u,
                                      1953125u,
                                      9765625u,
                                      48828125u,
                                      244140625u,
                                      1220703125u,
                                      6103515625u,
                                      30517578125u,
                                      152587890625u,
                                      762939453125u,
                                      3814697265625u,
                                      19073486328125u,
                                      95367431640625u,
                                      476837158203125u,
                                      2384185791015625u,
                                      11920928955078125u,
                                      59604644775390625u,
                                      298023223876953125u,
                                      1490116119384765625u,
                                      7450580596923828125u};

/* dec_digits in one step where 128-bit integers suffice (every float from
 * 1e-18 to 2^63): with e = exp10's estimate from the bit length and
 * s = 9 - e, v = floor(x * 10^s) = floor(mant * 5^s * 2^(e2 + s)), one
 * multiply and one shift, sticky = the bits shifted out; one division by
 * 10 when the estimate was one low. Returns 0 (out unset) outside that
 * range, and where the estimate was too high (never seen; the limb
 * version then answers). bench_f32 --check-digits compares the two. */
static int dec_digits_fast(uint32_t mant, int e2, dec *out)
{
    int b = e2 + 31 - __builtin_clz(mant); /* 2^b <= x < 2^(b+1) */
    /* floor(b * log10(2)) for |b| <= 300, within one below */
    int e = b >= 0 ? (b * 78913) >> 18 : -((-b * 78913 + 262143) >> 18);
    int s = 9 - e, sticky;
    uint64_t v;
    if (e2 >= 0) {
        if (e2 > 36) return 0;
        uint64_t t = (uint64_t)mant << e2; /* < 2^63 */
        if (s >= 0) {
            v = t * pow10_u64[s]; /* t < 10^(e + 2): v < 10^11 */
            sticky = 0;
        } else {
            v = t / pow10_u64[-s];
            sticky = t % pow10_u64[-s] != 0;
        }
    } else {
        if (s < 0 || s > 27) return 0;
        u128 p = (u128)mant * pow5_u64[s];
        int sh = e2 + s;
        if (sh >= 0) {
            v = (uint64_t)(p << sh);
            sticky = 0;
        } else {
            if (sh <= -100) return 0;
            v = (uint64_t)(p >> -sh);
            sticky = (p & (((u128)1 << -sh) - 1)) != 0;
        }
    }
    while (v >= pow10_u64[DEC_DIGITS]) {
        sticky |= v % 10 != 0;
        v /= 10;
        e++;
    }
    if (v < pow10_u64[DEC_DIGITS - 1]) return 0;
    out->v = v;
    out->exp10 = e;
    out->sticky = sticky;
    return 1;
}
#else
static int dec_digits_fast(uint32_t mant, int e2, dec *out)
{
    (void)mant, (void)e2, (void)out;
    return 0;
}
#endif

static void dec_digits(uint32_t mant, int e2, dec *out)
{
    if (!dec_digits_fast(mant, e2, out)) dec_digits_limbs(mant, e2, out);
}

/* Compare the d-digit number q (10^(d-1) <= q < 10^d, power exp10 of its
 * first digit) with x: -1, 0, 1. */
static int dec_cmp(uint64_t q, int d, int exp10, const dec *x)
{
    if (exp10 != x->exp10) return exp10 < x->exp10 ? -1 : 1;
    uint64_t c = q * pow10_u64[DEC_DIGITS - d];
    if (c != x->v) return c < x->v ? -1 : 1;
    return x->sticky ? -1 : 0;
}

/* x's exact value rounded to d < DEC_DIGITS digits (ties to even): the
 * d-digit integer, and the power of ten of its first digit in *exp10 (one
 * more than x's when 9.99.. rounds up to 10). */
static uint64_t dec_round(const dec *x, int d, int *exp10)
{
    uint64_t p = pow10_u64[DEC_DIGITS - d], q = x->v / p, r = x->v % p, half = p / 2;
    *exp10 = x->exp10;
    if (r > half || (r == half && (x->sticky || (q & 1)))) {
        if (++q == pow10_u64[d]) {
            q = pow10_u64[d - 1];
            ++*exp10;
        }
    }
    return q;
}

/* 1 when x rounded to d digits (*q, *exp10) lies between the midpoints lo
 * and hi (on one only when `even`): it reads back as x. */
static inline int reads_back(const dec *x, const dec *lo, const dec *hi, int even, int d,
                             uint64_t *q, int *exp10)
{
    *q = dec_round(x, d, exp10);
    int a = dec_cmp(*q, d, *exp10, lo), b = dec_cmp(*q, d, *exp10, hi);
    return (a > 0 || (a == 0 && even)) && (b < 0 || (b == 0 && even));
}

/* Writes digits c[0..d-1] (power exp10 of c[0]) as the printf search did:
 * exponent form (1e+20, 1.5e-05) below 1e-4 and from 1e16, else plain with
 * a '.' (0.0001, 90.0, 123456790.0). */
static char *put_number(char *p, const unsigned char *c, int d, int exp10)
{
    if (exp10 < -4 || exp10 >= 16) {
        *p++ = (char)('0' + c[0]);
        if (d > 1) {
            *p++ = '.';
            for (int i = 1; i < d; i++) *p++ = (char)('0' + c[i]);
        }
        int e = exp10 < 0 ? -exp10 : exp10;
        *p++ = 'e';
        *p++ = exp10 < 0 ? '-' : '+';
        if (e >= 10)
            *p++ = (char)('0' + e / 10);
        else
            *p++ = '0';
        *p++ = (char)('0' + e % 10);
        return p;
    }
    if (exp10 < 0) {
        *p++ = '0';
        *p++ = '.';
        for (int i = 0; i < -exp10 - 1; i++) *p++ = '0';
        for (int i = 0; i < d; i++) *p++ = (char)('0' + c[i]);
        return p;
    }
    for (int i = 0; i <= exp10; i++) *p++ = (char)('0' + (i < d ? c[i] : 0));
    *p++ = '.';
    if (d - 1 <= exp10)
        *p++ = '0';
    else
        for (int i = exp10 + 1; i < d; i++) *p++ = (char)('0' + c[i]);
    return p;
}

const char *json_format_f32(char buf[JSON_F32_MAX], float v)
{
    uint32_t bits;
    memcpy(&bits, &v, 4);
    char *p = buf;
    if (bits >> 31) *p++ = '-';
    uint32_t biased = bits >> 23 & 0xff, frac = bits & 0x7fffff;
    if (biased == 0 && frac == 0) {
        memcpy(p, "0.0", 4);
        return buf;
    }
    /* v = mant * 2^e2; its neighbours' midpoints lo and hi, as 4*mant ± 2
     * (or - 1 at the bottom of a binade) times 2^(e2-2) */
    uint32_t mant = biased ? frac | 0x800000u : frac;
    int e2 = (biased ? (int)biased : 1) - 150;
    uint32_t below = biased > 1 && frac == 0 ? 1 : 2;
    dec x, lo, hi;
    dec_digits(mant, e2, &x);
    dec_digits(4 * mant - below, e2 - 2, &lo);
    dec_digits(4 * mant + 2, e2 - 2, &hi);
    int even = !(mant & 1);
    int d, exp10 = 0;
    uint64_t q = 0;
    /* d = 1, 2, .. 9 spelt out, so that every power of ten is a constant */
#define TRY_DIGITS(n)                                    \
    if (reads_back(&x, &lo, &hi, even, n, &q, &exp10)) { \
        d = n;                                           \
        goto found;                                      \
    }
    TRY_DIGITS(1)
    TRY_DIGITS(2)
    TRY_DIGITS(3)
    TRY_DIGITS(4)
    TRY_DIGITS(5)
    TRY_DIGITS(6)
    TRY_DIGITS(7)
    TRY_DIGITS(8)
#undef TRY_DIGITS
    q = dec_round(&x, d = 9, &exp10); /* 9 digits always read back */
found:;
    unsigned char c[DEC_DIGITS];
    for (int i = d - 1; i >= 0; i--, q /= 10) c[i] = (unsigned char)(q % 10);
    *put_number(p, c, d, exp10) = '\0';
    return buf;
}

int json_f32(json_writer *w, const char *key, float v)
{
    if (!isfinite(v)) {
        item_value(w, key, "null", 4);
        return 0;
    }
    char buf[JSON_F32_MAX];
    json_format_f32(buf, v);
    item_value(w, key, buf, strlen(buf));
    return 1;
}

void json_bool(json_writer *w, const char *key, int v)
{
    item_value(w, key, v ? "true" : "false", v ? 4 : 5);
}

void json_null(json_writer *w, const char *key)
{
    item_value(w, key, "null", 4);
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
    write_escaped(w, s);
}

void json_hex(json_writer *w, const char *key, const void *data, size_t size)
{
    const unsigned char *p = data;
    item(w, key);
    /* each byte's two digits, one 2-byte copy a byte */
#define HEX_ROW(h) \
    h "0" h "1" h "2" h "3" h "4" h "5" h "6" h "7" h "8" h "9" h "a" h "b" h "c" h "d" h "e" h "f"
    static const char pairs[513] = HEX_ROW("0") HEX_ROW("1") HEX_ROW("2") HEX_ROW("3") HEX_ROW("4")
        HEX_ROW("5") HEX_ROW("6") HEX_ROW("7") HEX_ROW("8") HEX_ROW("9") HEX_ROW("a") HEX_ROW("b")
            HEX_ROW("c") HEX_ROW("d") HEX_ROW("e") HEX_ROW("f");
#undef HEX_ROW
    char buf[4096];
    emit_char(w, '"');
    for (size_t i = 0; i < size;) {
        size_t n = 0;
        for (; i < size && n < sizeof buf; i++, n += 2) memcpy(buf + n, pairs + 2 * p[i], 2);
        emit(w, buf, n);
    }
    emit_char(w, '"');
}

void json_finish(json_writer *w)
{
    emit_char(w, '\n');
    flush(w);
    fflush(w->out);
}
