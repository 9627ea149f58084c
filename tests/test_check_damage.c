/* Damaged input is reported, never a crash: every 4-byte word of the arm
 * example (and of the NIFF 1.0 cube) patched in turn with 0 and with 0xffffffff, each copy checked
 * (niff_check_memory), and -- when the damaged bytes still read -- the model
 * checked and handed to the writer, which must either write it or refuse it
 * with the checker's first error. Meant to run under ASan + UBSan (CI stage
 * 4); the invariants of every result are checked too. */
#define NIFF_EXAMPLES_NO_MAIN
#include "../examples/make_examples.c"

#include <stdlib.h>
#include <time.h>

#include "format/write.h"
#include "niff/check.h"
#include "test.h"

static void result_invariants(const niff_check_result *r, int rc)
{
    CHECK_EQ_INT(rc, r->error_num ? 1 : 0);
    CHECK(r->diag_num <= r->error_num + r->warning_num);
    CHECK(r->diag_num <= NIFF_CHECK_MAX_DIAG);
    for (uint32_t i = 0; i < r->diag_num; i++) {
        const niff_error *d = &r->diag[i];
        CHECK(d->code != NIFF_E_OK);
        CHECK(d->severity == niff_code_severity(d->code));
        CHECK(memchr(d->path, 0, sizeof d->path) != NULL);
        CHECK(memchr(d->message, 0, sizeof d->message) != NULL);
        if (i) {
            uint32_t a = r->diag[i - 1].has_offset ? r->diag[i - 1].offset : 0;
            uint32_t b = d->has_offset ? d->offset : 0;
            CHECK(a <= b);
        }
    }
}

/* Check one damaged copy. */
static void check_one(const uint8_t *data, size_t size, int deep)
{
    niff_check_result r;
    int rc = niff_check_memory(data, size, NULL, &r);
    result_invariants(&r, rc);
    if (!deep) {
        niff_diag_list_free(&r);
        return;
    }
    niff_error err;
    niff_file *f = niff_read_memory(data, size, NULL, &err);
    if (f) {
        niff_check_result m;
        result_invariants(&m, niff_check(f, NULL, &m));
        /* asked to check, the writer refuses exactly what the checker of its
         * own output rejects; by default it writes any model read from bytes */
        niff_write_opts check = {.flags = NIFF_WRITE_CHECK};
        size_t n = niff_write_memory(f, &check, NULL, 0, &err);
        const niff_error *first = niff_check_first_error(&m);
        if (first) {
            CHECK_EQ_U64(n, 0);
            CHECK_EQ_INT(err.code, first->code);
            CHECK_EQ_U32(err.offset, first->offset);
        } else {
            CHECK(n > 0);
        }
        CHECK(niff_write_memory(f, NULL, NULL, 0, &err) > 0);
        niff_diag_list_free(&m);
        niff_free(f);
    }
    niff_diag_list_free(&r);
}

static void sweep(const char *what, niff_file *(*make)(niff_error *), uint32_t deep_every)
{
    niff_error err;
    niff_file *f = make(&err);
    CHECK(f != NULL);
    if (!f) return;
    uint8_t *data = NULL;
    size_t size = 0;
    CHECK_EQ_INT(niffi_write_buffer(f, 0, NULL, &data, &size, &err), 0);
    niff_free(f);
    uint8_t *copy = malloc(size);
    CHECK(copy != NULL);
    if (!copy) {
        free(data);
        return;
    }
    clock_t start = clock();
    static const uint32_t values[2] = {0, 0xffffffffu};
    for (size_t at = 0; at + 4 <= size; at += 4) {
        for (int v = 0; v < 2; v++) {
            memcpy(copy, data, size);
            for (int k = 0; k < 4; k++) copy[at + (size_t)k] = (uint8_t)(values[v] >> (24 - 8 * k));
            /* the model and writer round on every few words keeps the run short */
            check_one(copy, size, (at / 4) % deep_every == 0);
        }
    }
    printf("%s: %zu words x 2 values checked in %.1f s\n", what, size / 4,
           (double)(clock() - start) / CLOCKS_PER_SEC);
    free(copy);
    free(data);
}

static void test_every_word_arm(void)
{
    sweep("arm", make_arm, 16);
}
static void test_every_word_cube(void)
{
    sweep("cube_niff1", make_cube_niff1, 1);
}

/* The arm example's bytes (the model too, when `model` is not NULL). */
static uint8_t *arm_bytes(niff_file **model, size_t *size)
{
    niff_error err;
    niff_file *f = make_arm(&err);
    uint8_t *data = NULL;
    *size = 0;
    CHECK(f != NULL);
    if (f) CHECK_EQ_INT(niffi_write_buffer(f, 0, NULL, &data, size, &err), 0);
    if (model && data)
        *model = f;
    else
        niff_free(f);
    return data;
}

/* Truncations at every word boundary: reader diagnostics, never a crash. */
static void test_truncated(void)
{
    size_t size = 0;
    uint8_t *data = arm_bytes(NULL, &size);
    if (!data) return;
    for (size_t n = 0; n < size; n += 4) {
        niff_check_result r;
        int rc = niff_check_memory(data, n, NULL, &r);
        result_invariants(&r, rc);
        CHECK_EQ_INT(rc, 1);
        niff_diag_list_free(&r);
    }
    free(data);
}

/* FileHeader.file_size is the file's word, not a promise: a damaged one must
 * not size what the writer (the checker's rewrite) allocates. A fuzz find: 0x80001618
 * made the writer ask for 4 GiB at once. */
static size_t largest_request;
static void *big_alloc(void *user, size_t size)
{
    (void)user;
    if (size > largest_request) largest_request = size;
    return malloc(size);
}
static void *big_realloc(void *user, void *ptr, size_t size)
{
    (void)user;
    if (size > largest_request) largest_request = size;
    return realloc(ptr, size);
}
static void big_free(void *user, void *ptr)
{
    (void)user;
    free(ptr);
}

static void test_file_size_is_no_promise(void)
{
    niff_error err;
    niff_file *f = NULL;
    size_t size = 0;
    uint8_t *data = arm_bytes(&f, &size);
    if (!data) return;
    const uint32_t lies[] = {0x80001618u, 0xfffffff0u, 0xffffffffu, 0x01000000u};
    for (size_t i = 0; i < sizeof lies / sizeof lies[0]; i++) {
        f->file_header.file_size = lies[i];
        niff_allocator a = {big_alloc, big_realloc, big_free, NULL};
        largest_request = 0;
        uint8_t *out = NULL;
        size_t out_size = 0;
        CHECK_EQ_INT(niffi_write_buffer(f, 0, &a, &out, &out_size, &err), 0);
        /* the arm is 16 KiB; the writer's first block is at most 1 MiB */
        CHECK(largest_request <= ((size_t)1 << 20));
        CHECK_EQ_INT((long)out_size, (long)size);
        CHECK(out && memcmp(out, data, size) == 0); /* file_size is recomputed */
        big_free(NULL, out);
    }
    niff_free(f);
    free(data);
}

int main(void)
{
    RUN(test_every_word_arm);
    RUN(test_every_word_cube);
    RUN(test_truncated);
    RUN(test_file_size_is_no_promise);
    return test_summary();
}
