/* The printf search cli/json.c used for a float32's shortest text before
 * its integer-arithmetic printer: up to nine "%.*e" + strtof trials. The
 * reference that tests/test_json.c and bench/f32.c compare the printer
 * with. Include after json.h (JSON_F32_MAX), <stdio.h>, <stdlib.h>, <string.h>. */
#ifndef NIFF_TEST_F32_SEARCH_H
#define NIFF_TEST_F32_SEARCH_H

static const char *f32_search(char buf[JSON_F32_MAX], float v)
{
    int digits = 1;
    for (; digits < 9; digits++) {
        snprintf(buf, JSON_F32_MAX, "%.*e", digits - 1, (double)v);
        if (strtof(buf, NULL) == v) break;
    }
    snprintf(buf, JSON_F32_MAX, "%.*e", digits - 1, (double)v);
    const char *e = strchr(buf, 'e');
    int exp10 = e ? atoi(e + 1) : 0;
    if (exp10 < -4 || exp10 >= 16) return buf;
    int decimals = digits - 1 - exp10;
    if (decimals >= 0) {
        snprintf(buf, JSON_F32_MAX, "%.*f", decimals, (double)v);
    } else {
        char mant[16];
        size_t n = 0;
        for (const char *p = buf; p < e && n < sizeof mant - 1; p++)
            if (*p != '.') mant[n++] = *p;
        mant[n] = '\0';
        snprintf(buf, JSON_F32_MAX, "%s%.*s", mant, -decimals, "000000000000000");
    }
    if (!strchr(buf, '.')) strcat(buf, ".0");
    return buf;
}

#endif
