/* bench_f32: the JSON writer's shortest float32 text (cli/json.c,
 * json_format_f32) against the printf search it replaced (up to nine
 * "%.*e" + strtof trials per float, tests/f32_search.h).
 *
 *   bench_f32                 time both on 2^20 bit patterns spread over every exponent
 *   bench_f32 --check A B     check every bit pattern in [A, B) (hex), see below
 *   bench_f32 --check-digits A B   the one-step decimal digits against the limb
 *                             version for every float in [A, B) and its midpoints
 *
 * --check is the exhaustive test (docs/bench.md records the run over every
 * finite positive float; a negative float is the same text after a '-').
 * The printf search costs ~3 us a float, too slow for 2^31 of them, so it
 * checks what makes the search's answer, at a fraction of the cost: the
 * text reads back as the float (strtof), its digits are printf's "%.*e"
 * rounding at that many digits (the search's digits), and one digit fewer
 * does not read back (the search would have stopped there; rounding to
 * fewer digits is never closer, except at the bottom of a binade, where the
 * interval is lopsided: those floats, and every 4099th, are compared with
 * the whole search, text for text). */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../cli/json.c"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#include "../tests/f32_search.h"

static float from_bits(uint32_t u)
{
    float f;
    memcpy(&f, &u, 4);
    return f;
}

/* The significant digits of a text (leading zeros and the '.' dropped, the
 * exponent cut), trailing zeros kept up to `keep` digits. */
static int digits_of(const char *s, char *out, int max)
{
    int n = 0, started = 0;
    for (; *s && *s != 'e'; s++) {
        if (*s < '0' || *s > '9') continue;
        if (*s != '0') started = 1;
        if (started && n < max) out[n++] = *s;
    }
    out[n] = '\0';
    return n;
}

static int check_one(uint32_t bits)
{
    char got[JSON_F32_MAX], ref[64], dg[16], dr[16];
    float v = from_bits(bits);
    json_format_f32(got, v);
    if (v == 0.0f || (bits & 0x7fffff) == 0 || bits % 4099 == 0)
        return strcmp(got, f32_search(ref, v)) == 0
                   ? 0
                   : (printf("%08x: %s, search %s\n", (unsigned)bits, got, ref), 1);
    if (strtof(got, NULL) != v)
        return printf("%08x: %s does not read back\n", (unsigned)bits, got), 1;
    /* the digits, trailing zeros dropped: the search printed d significant digits */
    int n = digits_of(got, dg, 15);
    while (n > 1 && dg[n - 1] == '0') dg[--n] = '\0';
    snprintf(ref, sizeof ref, "%.*e", n - 1, (double)v);
    digits_of(ref, dr, 15);
    dr[n] = '\0';
    if (strcmp(dg, dr) != 0)
        return printf("%08x: %s, printf at %d digits %s\n", (unsigned)bits, got, n, ref), 1;
    if (n > 1) {
        snprintf(ref, sizeof ref, "%.*e", n - 2, (double)v);
        if (strtof(ref, NULL) == v)
            return printf("%08x: %s, but %s reads back\n", (unsigned)bits, got, ref), 1;
    }
    return 0;
}

/* The one-step digits (dec_digits_fast) against the limb version for the
 * float `bits` and the midpoints to its neighbours, as json_format_f32
 * asks for them; 1 on a mismatch. */
static int check_digits_one(uint32_t bits)
{
    uint32_t biased = bits >> 23 & 0xff, frac = bits & 0x7fffff;
    uint32_t mant = biased ? frac | 0x800000u : frac;
    int e2 = (biased ? (int)biased : 1) - 150;
    uint32_t below = biased > 1 && frac == 0 ? 1 : 2;
    const uint32_t m[3] = {mant, 4 * mant - below, 4 * mant + 2};
    const int e[3] = {e2, e2 - 2, e2 - 2};
    if (mant == 0) return 0;
    for (int i = 0; i < 3; i++) {
        dec a, b;
        if (!dec_digits_fast(m[i], e[i], &a)) continue;
        dec_digits_limbs(m[i], e[i], &b);
        if (a.v != b.v || a.exp10 != b.exp10 || a.sticky != b.sticky)
            return printf("%08x (%d): %llu e%d %d, limbs %llu e%d %d\n", (unsigned)bits, i,
                          (unsigned long long)a.v, a.exp10, a.sticky, (unsigned long long)b.v,
                          b.exp10, b.sticky),
                   1;
    }
    return 0;
}

static volatile char sink;

int main(int argc, char **argv)
{
    if (argc == 4 && (strcmp(argv[1], "--check") == 0 || strcmp(argv[1], "--check-digits") == 0)) {
        uint64_t a = strtoull(argv[2], NULL, 16), b = strtoull(argv[3], NULL, 16);
        uint64_t bad = 0;
        int digits = strcmp(argv[1], "--check-digits") == 0;
        double t0 = now();
        for (uint64_t u = a; u < b; u++) {
            if (((uint32_t)u & 0x7f800000u) == 0x7f800000u) continue; /* inf, NaN */
            bad += (uint64_t)(digits ? check_digits_one((uint32_t)u) : check_one((uint32_t)u));
            if (bad > 20) break;
        }
        printf("bench_f32: [%08llx, %08llx): %llu mismatches, %.0f s\n", (unsigned long long)a,
               (unsigned long long)b, (unsigned long long)bad, now() - t0);
        return bad != 0;
    }
    enum { N = 1 << 20 };
    static uint32_t bits[N];
    uint32_t x = 12345;
    for (int i = 0; i < N; i++) {
        x = x * 1664525u + 1013904223u; /* LCG: every exponent, both signs */
        bits[i] = x % 0xff000000u;
        if ((bits[i] & 0x7f800000u) == 0x7f800000u) bits[i] ^= 0x40000000u;
    }
    char buf[JSON_F32_MAX];
    double t0 = now();
    for (int i = 0; i < N; i++) sink = json_format_f32(buf, from_bits(bits[i]))[0];
    double t1 = now();
    for (int i = 0; i < N; i++) sink = f32_search(buf, from_bits(bits[i]))[0];
    double t2 = now();
    printf("json_format_f32 %.1f ns a float, printf search %.1f ns: %.1fx\n", (t1 - t0) * 1e9 / N,
           (t2 - t1) * 1e9 / N, (t2 - t1) / (t1 - t0));
    return 0;
}
