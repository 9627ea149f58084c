/* The CLI's JSON writer (cli/json.c, compiled in here): floats are the
 * shortest text that reads back as the same float32 and always look like a
 * float (a '.' or an exponent), strings are escaped. Checked on edge values
 * and on a sweep of bit patterns across the whole float32 range. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../cli/json.c"
#include "f32_search.h"
#include "test.h"

static float from_bits(uint32_t u)
{
    float f;
    memcpy(&f, &u, 4);
    return f;
}

/* Significant digits of a number as printed: digits before any exponent,
 * leading zeros not counted. */
static int significant(const char *s)
{
    int n = 0, started = 0, trailing = 0;
    for (; *s && *s != 'e'; s++) {
        if (*s < '0' || *s > '9') continue;
        if (*s != '0') started = 1;
        if (!started) continue;
        n++;
        trailing = *s == '0' ? trailing + 1 : 0;
    }
    return n - trailing; /* "90.0" has one */
}

static int failures;

static void check_one(float v)
{
    char buf[JSON_F32_MAX];
    if (failures > 10) return; /* enough to see what is wrong */
    json_format_f32(buf, v);
    if (strtof(buf, NULL) != v || signbit(strtof(buf, NULL)) != signbit(v)) {
        TEST_FAIL_("%s does not read back", buf);
        failures++;
        return;
    }
    if (!strpbrk(buf, ".e")) {
        TEST_FAIL_("%s does not look like a float", buf);
        failures++;
    }
    /* no shorter digit string reads back */
    int d = significant(buf);
    if (d > 1) {
        char shorter[64];
        snprintf(shorter, sizeof shorter, "%.*e", d - 2, (double)v);
        if (strtof(shorter, NULL) == v) {
            TEST_FAIL_("%s: %s is shorter", buf, shorter);
            failures++;
        }
    }
}

static void test_edges(void)
{
    char buf[JSON_F32_MAX];
    CHECK_STR(json_format_f32(buf, 1.0f), "1.0");
    CHECK_STR(json_format_f32(buf, -0.0f), "-0.0");
    CHECK_STR(json_format_f32(buf, 0.0f), "0.0");
    CHECK_STR(json_format_f32(buf, 0.4f), "0.4");
    CHECK_STR(json_format_f32(buf, 0.39999998f), "0.39999998");
    CHECK_STR(json_format_f32(buf, 90.0f), "90.0");
    CHECK_STR(json_format_f32(buf, 75.0f), "75.0");
    CHECK_STR(json_format_f32(buf, 1.6464466f), "1.6464466");
    CHECK_STR(json_format_f32(buf, 1e20f), "1e+20");
    CHECK_STR(json_format_f32(buf, 1e-5f), "1e-05");
    CHECK_STR(json_format_f32(buf, 0.0001f), "0.0001");
    CHECK_STR(json_format_f32(buf, 123456792.0f), "123456790.0");
    CHECK_STR(json_format_f32(buf, 3.4028235e38f), "3.4028235e+38");
    CHECK_STR(json_format_f32(buf, from_bits(1)), "1e-45"); /* the smallest subnormal */
    CHECK_STR(json_format_f32(buf, 16777216.0f), "16777216.0");
    check_one(from_bits(0x00800000u)); /* the smallest normal */
    check_one(from_bits(0x7f7fffffu));
}

/* Every 65521st bit pattern (a prime step, so every exponent and many
 * mantissas are met), both signs. */
static void test_sweep(void)
{
    uint32_t n = 0;
    for (uint64_t u = 0; u < 0x7f800000u; u += 65521) {
        check_one(from_bits((uint32_t)u));
        check_one(from_bits((uint32_t)u | 0x80000000u));
        n += 2;
    }
    CHECK(n > 60000);
}

/* The same text as the printf search it replaced (f32_search.h), text for
 * text: every 65521st bit pattern of both signs, and around every power of
 * two (the bottom of each binade, where the interval is lopsided) and the
 * subnormals' first patterns. bench_f32 --check covers every float. */
static int search_bad;

static void against_search(uint32_t b)
{
    char got[JSON_F32_MAX], want[JSON_F32_MAX];
    float v = from_bits(b);
    if ((b & 0x7f800000u) == 0x7f800000u || search_bad > 10) return; /* inf, NaN */
    if (strcmp(json_format_f32(got, v), f32_search(want, v)) != 0) {
        TEST_FAIL_("%08x: %s, the search gives %s", (unsigned)b, got, want);
        search_bad++;
    }
}

static void test_against_search(void)
{
    for (uint64_t u = 0; u < 0xff800000u; u += 65521) against_search((uint32_t)u);
    for (uint32_t sign = 0; sign < 2; sign++)
        for (uint32_t e = 0; e < 255; e++)
            for (uint32_t m = 0; m < 3; m++) {
                against_search(sign << 31 | e << 23 | m);
                against_search(sign << 31 | e << 23 | (0x7fffffu - m));
            }
    for (uint32_t b = 0; b < 4096; b++) {
        against_search(b);
        against_search(b | 0x80000000u);
    }
    CHECK_EQ_INT(search_bad, 0);
}

static void test_writer(void)
{
    FILE *fp = tmpfile();
    CHECK(fp != NULL);
    if (!fp) return;
    json_writer w;
    json_init(&w, fp);
    json_begin_object(&w, NULL);
    CHECK_EQ_INT(json_f32(&w, "a", 1.0f), 1);
    CHECK_EQ_INT(json_f32(&w, "b", from_bits(0x7fc00001u)), 0);
    json_string(&w, "c", "q\"\x01\xff");
    json_end_object(&w);
    json_finish(&w);
    rewind(fp);
    char out[128] = {0};
    size_t got = fread(out, 1, sizeof out - 1, fp);
    fclose(fp);
    out[got] = '\0';
    CHECK_STR(out, "{\"a\":1.0,\"b\":null,\"c\":\"q\\\"\\u0001\\u00ff\"}\n");
}

int main(void)
{
    RUN(test_edges);
    RUN(test_sweep);
    RUN(test_against_search);
    RUN(test_writer);
    return test_summary();
}
