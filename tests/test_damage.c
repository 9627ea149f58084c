/* Damage tests in the manner of ufbx: every sample file truncated at every
 * length, and every 4-byte word replaced in turn by 0, 0xffffffff,
 * 0x7fffffff and 0x80000000. The reader and the checker must return an error
 * or a valid model, never crash, leak or hang (CI runs this under ASan and
 * UBSan); a model they return must write and read back.
 *
 * Files: the fuzz seeds of fuzz/make_seeds.c (the hand-written samples with
 * every structure of tests/sample_bytes.h, and two minimal files), every
 * examples/<name>.niff, ../shared/real/env_animal.niff (skipped when
 * absent) and every crash input kept in tests/regress/.
 *
 * What is asserted beyond "no crash":
 *  - a failed read has a code, a message and an offset inside the data, and
 *    niff_check_memory reports that error and, where the FileHeader gives the
 *    list sizes, what it found reading on (W1004 once), else that error alone;
 *  - a truncated file fails with the exact code and offset the layout
 *    gives: inside the FileHeader, at its size word or the word cut off; after
 *    it, at file_size (E0108). With file_size patched to the new length it
 *    reads exactly when the cut falls at the end of the FileHeader or of a
 *    list, and otherwise fails at the cut list's size word (E0106) or, within
 *    the list's first three words, at the word that is cut (E0101);
 *  - a damaged file that reads gives a model that writes, reads back and
 *    checks (niff_check returns 0 or 1).
 *
 * Sampling. Files up to 8 KiB (the seeds, cube_niff1.niff) are damaged at
 * every byte and every word. A larger file is damaged at every offset of its
 * first 512 bytes, at every offset within 8 bytes of a list boundary (the end
 * of the FileHeader, each list start, the end of the data), and elsewhere at
 * every stride-th byte (truncation) or word (replacement): stride 3 up to
 * 32 KiB (arm.niff, 16 KB: 5959 cuts, 1499 of 4016 words), 67 beyond
 * (env_animal.niff, 68 KB: 1930 cuts, 498 of its 17014 words), so
 * that the whole run stays within about 30 s under ASan. The strides are odd,
 * so the samples fall on every alignment and every word of a record. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "format/schema.h"
#include "niff/check.h"
#include "niff/niff.h"
#include "test.h"
#include "test_util.h"
/* the fuzz seeds: tests/sample_bytes.h's two files and two minimal ones */
#define MAKE_SEEDS_NO_MAIN
#include "../fuzz/make_seeds.c"

#define REAL_FILE    NIFF_SHARED_DIR "/real/env_animal.niff"
#define EXAMPLES_DIR NIFF_SOURCE_DIR "/examples"
#define REGRESS_DIR  NIFF_SOURCE_DIR "/tests/regress"

#define SMALL_FILE    8192
#define MEDIUM_FILE   32768
#define LARGE_HEAD    512
#define NEAR_BOUNDARY 8

static uint32_t be32(const uint8_t *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | (uint32_t)p[3];
}

static void put_be32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 24);
    p[1] = (uint8_t)(v >> 16);
    p[2] = (uint8_t)(v >> 8);
    p[3] = (uint8_t)v;
}

/* One file under test, with the layout facts the expectations need. */
typedef struct subject {
    const char *name;
    const uint8_t *b;
    size_t n;
    uint32_t header_size;              /* file_header_num_byte */
    size_t bound[NIFF_LIST_COUNT + 2]; /* end of the FileHeader, list starts, end of data */
    int bound_num;
    long reads, cuts, words, failures, failed_checks, read_on;
} subject;

/* ---- one damaged input ---------------------------------------------------------- */

/* Reads `d`, checks what came back; returns the reader's code and sets
 * *offset to its offset (0 when the read succeeds). */
static niff_code damaged(subject *s, const uint8_t *d, size_t n, const char *what, size_t at,
                         uint32_t *offset)
{
    niff_error err;
    s->reads++;
    niff_file *f = niff_read_memory(d, n, NULL, &err);
    *offset = 0;
    if (!f) {
        *offset = err.offset;
        if (err.code == NIFF_E_OK || !err.message[0] || !err.has_offset || err.offset > n) {
            if (s->failures++ < 5)
                TEST_FAIL_("%s, %s at 0x%zx: bad error object: code %d, offset %u (%d), \"%s\"",
                           s->name, what, at, (int)err.code, err.offset, err.has_offset,
                           err.message);
        }
        /* check reports the reader's error, then reads on past it (W1004) where the
         * FileHeader gives the list sizes; a file it cannot read on in has that one error */
        niff_check_result r;
        int rc = niff_check_memory(d, n, NULL, &r);
        int found = 0, read_on = 0;
        for (uint32_t i = 0; i < r.diag_num; i++) {
            found |= r.diag[i].code == err.code && r.diag[i].offset == err.offset;
            read_on += r.diag[i].code == NIFF_E_READ_ON;
        }
        int alone = r.diag_num == 1 && r.error_num == 1;
        if (rc != 1 || !found || read_on > 1 || (!read_on && !alone)) {
            if (s->failures++ < 5)
                TEST_FAIL_("%s, %s at 0x%zx: niff_check_memory rc %d with %u diagnostics, "
                           "not the reader's error %d at %u (and W1004 once, or nothing else)",
                           s->name, what, at, rc, r.diag_num, (int)err.code, err.offset);
        }
        s->read_on += read_on;
        niff_diag_list_free(&r);
        return err.code;
    }
    /* A model: it writes, reads back and checks. niff_check does the first
     * two itself (it checks the bytes the writer makes), and reports a
     * failure of either as a reading (01xx) or writing (02xx) diagnostic. */
    niff_check_result r;
    int rc = niff_check(f, NULL, &r);
    if (rc != 0 && rc != 1 && s->failures++ < 5)
        TEST_FAIL_("%s, %s at 0x%zx: niff_check returned %d", s->name, what, at, rc);
    for (uint32_t i = 0; i < r.diag_num; i++)
        if (r.diag[i].code < NIFF_E_WRITE_REFUSED && s->failures++ < 5)
            TEST_FAIL_("%s, %s at 0x%zx: read, but does not write and read back: %s: %s", s->name,
                       what, at, r.diag[i].path, r.diag[i].message);
    s->failed_checks += rc == 1;
    niff_diag_list_free(&r);
    niff_free(f);
    return NIFF_E_OK;
}

/* ---- sampling -------------------------------------------------------------------- */

static int near_boundary(const subject *s, size_t at)
{
    for (int i = 0; i < s->bound_num; i++) {
        size_t b = s->bound[i];
        if (at + NEAR_BOUNDARY >= b && at <= b + NEAR_BOUNDARY) return 1;
    }
    return 0;
}

/* Under ASan a damaged env_animal.niff model costs ~15 ms to read and check
 * (arm.niff ~4 ms), so the stride grows faster than the size. */
static size_t stride(const subject *s)
{
    return s->n <= MEDIUM_FILE ? 3 : 67;
}

/* Is offset `at` (a byte for truncation, a word's first byte for
 * replacement) damaged? `unit` is 1 or 4. */
static int sampled(const subject *s, size_t at, size_t unit)
{
    if (s->n <= SMALL_FILE || at < LARGE_HEAD || near_boundary(s, at)) return 1;
    return (at / unit) % stride(s) == 0;
}

/* ---- truncation ------------------------------------------------------------------ */

static int is_bound(const subject *s, size_t len)
{
    for (int i = 0; i < s->bound_num; i++)
        if (s->bound[i] == len) return 1;
    return 0;
}

/* The list that the cut at `len` falls in: its start. */
static size_t cut_list_start(const subject *s, size_t len)
{
    size_t start = s->header_size;
    for (int i = 0; i < s->bound_num; i++)
        if (s->bound[i] < len && s->bound[i] > start) start = s->bound[i];
    return start;
}

static void expect(subject *s, niff_code got, niff_code code, uint32_t offset, uint32_t got_off,
                   const char *what, size_t len)
{
    if ((got != code || got_off != offset) && s->failures++ < 5)
        TEST_FAIL_("%s, %s to %zu bytes: code %d at %u, want %d at %u", s->name, what, len,
                   (int)got, got_off, (int)code, offset);
}

static void truncate_all(subject *s)
{
    uint8_t *d = malloc(s->n + 1);
    for (size_t len = 0; len < s->n; len++) {
        if (!sampled(s, len, 1)) continue;
        s->cuts++;
        /* the prefix as it is: file_size still says s->n */
        memcpy(d, s->b, len);
        uint32_t off;
        niff_code code = damaged(s, d, len, "truncated", len, &off);
        if (len < 16)
            expect(s, code, NIFF_E_TRUNCATED, (uint32_t)(len & ~(size_t)3), off, "truncated", len);
        else if (len < s->header_size)
            expect(s, code, NIFF_E_ELEMENT_SIZE, 12, off, "truncated", len);
        else
            expect(s, code, NIFF_E_FILE_SIZE, 4, off, "truncated", len);

        /* file_size patched to the new length: the reader walks the lists */
        if (len < 8) continue;
        put_be32(d + 4, (uint32_t)len);
        const char *what = "truncated with file_size";
        code = damaged(s, d, len, what, len, &off);
        if (len < 16) {
            expect(s, code, NIFF_E_TRUNCATED, (uint32_t)(len & ~(size_t)3), off, what, len);
        } else if (len < s->header_size) {
            expect(s, code, NIFF_E_ELEMENT_SIZE, 12, off, what, len);
        } else if (is_bound(s, len)) {
            expect(s, code, NIFF_E_OK, 0, off, what, len);
        } else {
            /* tag, header size, list size: then the list size runs past the data */
            size_t start = cut_list_start(s, len);
            if (len - start < 12)
                expect(s, code, NIFF_E_TRUNCATED, (uint32_t)(start + ((len - start) & ~(size_t)3)),
                       off, what, len);
            else
                expect(s, code, NIFF_E_LIST_SIZE, (uint32_t)(start + 8), off, what, len);
        }
    }
    free(d);
}

/* ---- word replacement ------------------------------------------------------------ */

static void replace_words(subject *s)
{
    static const uint32_t values[] = {0, 0xffffffffu, 0x7fffffffu, 0x80000000u};
    uint8_t *d = malloc(s->n + 1);
    memcpy(d, s->b, s->n);
    for (size_t at = 0; at + 4 <= s->n; at += 4) {
        if (!sampled(s, at, 4)) continue;
        s->words++;
        uint32_t orig = be32(s->b + at);
        for (size_t k = 0; k < sizeof values / sizeof values[0]; k++) {
            if (values[k] == orig) continue;
            put_be32(d + at, values[k]);
            char what[40];
            snprintf(what, sizeof what, "word = 0x%08x", values[k]);
            uint32_t off;
            damaged(s, d, s->n, what, at, &off);
        }
        put_be32(d + at, orig);
    }
    free(d);
}

/* ---- the files ------------------------------------------------------------------- */

/* Sets up the layout facts from the undamaged file; 0 if it does not read. */
static int subject_init(subject *s, const char *name, const uint8_t *b, size_t n)
{
    memset(s, 0, sizeof *s);
    s->name = name;
    s->b = b;
    s->n = n;
    niff_error err;
    niff_file *f = niff_read_memory(b, n, NULL, &err);
    if (!f) {
        TEST_FAIL_("%s does not read: %s: %s", name, err.path, err.message);
        return 0;
    }
    s->header_size = f->file_header.file_header_num_byte;
    s->bound[s->bound_num++] = s->header_size;
    /* `offset` is the first member of every list struct and of niff_scene */
    for (uint32_t k = 0; k < f->list_order_num; k++)
        s->bound[s->bound_num++] =
            *(const uint32_t *)((const uint8_t *)f + niffi_lists[f->list_order[k]].model_member);
    s->bound[s->bound_num++] = n;
    niff_free(f);
    return 1;
}

static void damage_file(const char *name, const uint8_t *b, size_t n)
{
    subject s;
    if (!subject_init(&s, name, b, n)) return;
    clock_t t0 = clock();
    truncate_all(&s);
    clock_t t1 = clock();
    replace_words(&s);
    clock_t t2 = clock();
    CHECK_EQ_INT(s.failures, 0);
    printf("%s: %zu bytes; %ld cuts (%.1f s), %ld of %zu words replaced (%.1f s); %ld reads, "
           "%ld damaged models with checker errors\n",
           name, n, s.cuts, (double)(t1 - t0) / CLOCKS_PER_SEC, s.words, n / 4,
           (double)(t2 - t1) / CLOCKS_PER_SEC, s.reads, s.failed_checks);
}

static void test_seeds(void)
{
    seed s[SEED_NUM];
    make_seeds(s);
    for (int i = 0; i < SEED_NUM; i++) damage_file(s[i].name, s[i].b, s[i].n);
    free_seeds(s);
}

static void test_examples(void)
{
    DIR *d = opendir(EXAMPLES_DIR);
    if (!d) SKIP("no examples directory");
    struct dirent *e;
    int files = 0;
    while ((e = readdir(d)) != NULL) {
        size_t len = strlen(e->d_name);
        if (len < 6 || strcmp(e->d_name + len - 5, ".niff") != 0) continue;
        char path[1024];
        snprintf(path, sizeof path, "%s/%s", EXAMPLES_DIR, e->d_name);
        size_t n;
        uint8_t *b = read_file(path, &n);
        CHECK(b != NULL);
        if (b) damage_file(e->d_name, b, n);
        free(b);
        files++;
    }
    closedir(d);
    if (!files) SKIP("no examples/<name>.niff yet");
}

static void test_real_file(void)
{
    size_t n;
    uint8_t *b = read_file(REAL_FILE, &n);
    if (!b) SKIP_SHARED("../shared/real/env_animal.niff is absent");
    damage_file("env_animal.niff", b, n);
    free(b);
}

/* Every input a fuzzer crashed on, kept as a must-not-crash test. */
static void test_regress_inputs(void)
{
    DIR *d = opendir(REGRESS_DIR);
    if (!d) SKIP("no tests/regress directory");
    struct dirent *e;
    int files = 0;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.' || strcmp(e->d_name, "README.md") == 0) continue;
        char path[1024];
        snprintf(path, sizeof path, "%s/%s", REGRESS_DIR, e->d_name);
        size_t n;
        uint8_t *b = read_file(path, &n);
        if (!b) continue; /* a directory */
        subject s;
        memset(&s, 0, sizeof s);
        s.name = e->d_name;
        uint32_t off;
        damaged(&s, b, n, "as found", 0, &off);
        CHECK_EQ_INT(s.failures, 0);
        free(b);
        files++;
    }
    closedir(d);
    printf("tests/regress: %d inputs\n", files);
}

int main(void)
{
    RUN(test_seeds);
    RUN(test_examples);
    RUN(test_real_file);
    RUN(test_regress_inputs);
    return test_summary();
}
