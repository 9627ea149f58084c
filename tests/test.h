/* Minimal test harness shared by every test program.
 * Each test file defines static void test_*(void) functions, calls them with
 * RUN(fn) from main() and returns test_summary(), which prints the closing
 * line "N passed, N failed" that ctest logs. A check failure marks the current
 * test failed and continues, so one run lists every broken expectation. */
#ifndef NIFF_TEST_H
#define NIFF_TEST_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "niff/eval.h"

static int test_passed_, test_failed_, test_cur_failed_;
static const char *test_cur_name_;

#define TEST_FAIL_(...)                                                     \
    do {                                                                    \
        fprintf(stderr, "%s:%d: %s: ", __FILE__, __LINE__, test_cur_name_); \
        fprintf(stderr, __VA_ARGS__);                                       \
        fputc('\n', stderr);                                                \
        test_cur_failed_ = 1;                                               \
    } while (0)

#define CHECK(cond)                                         \
    do {                                                    \
        if (!(cond)) TEST_FAIL_("check failed: %s", #cond); \
    } while (0)

#define CHECK_EQ_U64(a, b)                                                                         \
    do {                                                                                           \
        unsigned long long a_ = (unsigned long long)(a), b_ = (unsigned long long)(b);             \
        if (a_ != b_)                                                                              \
            TEST_FAIL_("%s == %s: got %llu (0x%llx), want %llu (0x%llx)", #a, #b, a_, a_, b_, b_); \
    } while (0)
#define CHECK_EQ_U32(a, b) CHECK_EQ_U64(a, b)
#define CHECK_EQ_INT(a, b)                                                         \
    do {                                                                           \
        long long a_ = (long long)(a), b_ = (long long)(b);                        \
        if (a_ != b_) TEST_FAIL_("%s == %s: got %lld, want %lld", #a, #b, a_, b_); \
    } while (0)

#define CHECK_NEAR(a, b, eps)                                                                    \
    do {                                                                                         \
        double a_ = (double)(a), b_ = (double)(b);                                               \
        if (!(fabs(a_ - b_) <= (eps)))                                                           \
            TEST_FAIL_("%s ~= %s: got %.9g, want %.9g (eps %g)", #a, #b, a_, b_, (double)(eps)); \
    } while (0)

#define CHECK_STR(a, b)                                                                 \
    do {                                                                                \
        const char *a_ = (a), *b_ = (b);                                                \
        if (!a_ || !b_ || strcmp(a_, b_) != 0)                                          \
            TEST_FAIL_("%s == %s: got \"%s\", want \"%s\"", #a, #b, a_ ? a_ : "(null)", \
                       b_ ? b_ : "(null)");                                             \
    } while (0)

#define CHECK_MEM(a, b, n)                                                      \
    do {                                                                        \
        if (memcmp((a), (b), (n)) != 0) TEST_FAIL_("%s and %s differ", #a, #b); \
    } while (0)

/* NIFF_SIMD ("portable", "sse2", ...: .ci/run stage 4) picks the envelope
 * kernels of every compile that does not choose; the library reads no
 * environment, so the tests pass it on, before their first test. */
static inline void test_simd_from_env_(void)
{
    static int done;
    if (!done) niff_simd_select(niff_simd_parse(getenv("NIFF_SIMD")));
    done = 1;
}

#define RUN(fn)                                \
    do {                                       \
        test_simd_from_env_();                 \
        test_cur_name_ = #fn;                  \
        test_cur_failed_ = 0;                  \
        fn();                                  \
        if (test_cur_failed_) {                \
            test_failed_++;                    \
            fprintf(stderr, "FAIL %s\n", #fn); \
        } else {                               \
            test_passed_++;                    \
        }                                      \
    } while (0)

/* A test that cannot run here (e.g. the CLI is not built) counts as skipped. */
static int test_skipped_;
#define SKIP(why)                                              \
    do {                                                       \
        fprintf(stderr, "SKIP %s: %s\n", test_cur_name_, why); \
        test_skipped_++;                                       \
        test_passed_--;                                        \
        return;                                                \
    } while (0)

/* Must the ../shared files be there? The project's own variable, set by .ci/run:
 * NIFF_REQUIRE_REAL=1 (anything but empty, "0" or "false"). Not CI=true, which every
 * hosted CI sets, also for clones that have no ../shared beside them. */
static inline int test_require_shared(void)
{
    const char *v = getenv("NIFF_REQUIRE_REAL");
    return v && *v && strcmp(v, "false") != 0 && strcmp(v, "0") != 0;
}

/* A test whose ../shared file is absent: a user's clone may lack ../shared
 * and skips, but CI has it, so with NIFF_REQUIRE_REAL=1 a missing file fails
 * the test. Every test that needs a ../shared file ends this way when it is
 * missing. */
#define SKIP_SHARED(why)                                                                  \
    do {                                                                                  \
        if (test_require_shared()) {                                                      \
            TEST_FAIL_("%s (a ../shared file is missing, and NIFF_REQUIRE_REAL=1)", why); \
            return;                                                                       \
        }                                                                                 \
        SKIP(why);                                                                        \
    } while (0)

/* The exit status that tells ctest a program skipped (SKIP_RETURN_CODE in CMakeLists.txt). */
#define TEST_SKIP_STATUS 77

/* The closing line, and the exit status: 1 when a test failed, TEST_SKIP_STATUS when
 * none failed but some skipped (ctest then shows the program as Skipped, not Passed,
 * so a clone without ../shared does not claim checks it never ran), else 0. */
static int test_summary(void)
{
    if (test_skipped_)
        printf("%d passed, %d failed, %d skipped\n", test_passed_, test_failed_, test_skipped_);
    else
        printf("%d passed, %d failed\n", test_passed_, test_failed_);
    if (test_failed_) return 1;
    return test_skipped_ ? TEST_SKIP_STATUS : 0;
}

#endif
