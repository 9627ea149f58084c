/* Resource limits of the reader (niff_read_opts, docs/limits.md): each limit
 * has its own code, a count the data cannot hold fails before anything is
 * allocated for it, and the limits apply to niff_read_file as well. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "niff/niff.h"
#include "niff/visit.h"
#include "sample_bytes.h"
#include "test.h"
#include "test_util.h"

#define REAL_FILE    NIFF_SHARED_DIR "/real/env_animal.niff"
#define EXAMPLES_DIR NIFF_SOURCE_DIR "/examples"

/* The files every test runs on: the two hand-written samples with every
 * structure, the examples (examples/<name>.niff) and the real SDK file. */
typedef struct sample {
    char name[256];
    char path[512]; /* "" for files built in memory */
    uint8_t *b;
    size_t n;
} sample;

static int load_samples(sample *s, int cap)
{
    int n = 0;
    for (int niff2 = 0; niff2 <= 1 && n < cap; niff2++, n++) {
        snprintf(s[n].name, sizeof s[n].name, "sample_file(%d)", niff2);
        s[n].path[0] = 0;
        s[n].b = sample_file(niff2, &s[n].n);
    }
    DIR *d = opendir(EXAMPLES_DIR);
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL && n < cap) {
        size_t len = strlen(e->d_name);
        if (len < 6 || strcmp(e->d_name + len - 5, ".niff") != 0) continue;
        snprintf(s[n].name, sizeof s[n].name, "examples/%.200s", e->d_name);
        snprintf(s[n].path, sizeof s[n].path, "%s/%s", EXAMPLES_DIR, e->d_name);
        if ((s[n].b = read_file(s[n].path, &s[n].n)) != NULL) n++;
    }
    if (d) closedir(d);
    if (n < cap && (s[n].b = read_file(REAL_FILE, &s[n].n)) != NULL) {
        snprintf(s[n].name, sizeof s[n].name, "env_animal.niff");
        snprintf(s[n].path, sizeof s[n].path, "%s", REAL_FILE);
        n++;
    }
    return n;
}

static void free_samples(sample *s, int n)
{
    for (int i = 0; i < n; i++) free(s[i].b);
}

#define MAX_SAMPLES 16

/* ---- counts -------------------------------------------------------------------- */

/* FileHeader + an ObjList header whose obj_num is 0xffffffff (124 bytes):
 * whatever the count limit, the reader refuses the count before it
 * allocates for it, so a 16 KiB budget (the model struct is ~2 KiB) is
 * never what stops it. */
static void test_count_all_ones_allocates_nothing(void)
{
    sb s = {0};
    SB_W(&s, 0x05000100, 124, 0, 100);
    for (int i = 0; i < 19; i++) sb_w(&s, i == H_OBJ ? 24 : 0);
    SB_W(&s, 0, 0);
    SB_W(&s, 0x00020000, 24, 24, 0xffffffff, 0, 0);
    CHECK_EQ_U64(s.n, 124);
    const struct {
        uint32_t max_count;
        niff_code code;
    } cases[] = {{0, NIFF_E_LIMIT_COUNT}, {UINT32_MAX, NIFF_E_LIST_SIZE}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        niff_read_opts o = {.max_count = cases[i].max_count, .max_alloc = (size_t)16 << 10};
        niff_error err;
        niff_file *f = niff_read_memory(s.b, s.n, &o, &err);
        CHECK(f == NULL);
        niff_free(f);
        CHECK_EQ_INT(err.code, cases[i].code);
        CHECK_EQ_U32(err.offset, 124); /* where obj_num_byte would start */
        CHECK_STR(err.path, "ObjList.obj_num_byte");
    }
    free(s.b);
}

/* Every word of every sample set to 0xffffffff in turn: no read may fail
 * for want of memory. A count of 0xffffffff that were allocated before its
 * data is checked would need at least 16 GiB, far over the 1 MiB budget,
 * which is some 100 times what these models need. No count limit, so the
 * check against the bytes that remain is what must catch each one. */
static void test_huge_counts_never_allocate(void)
{
    sample s[MAX_SAMPLES];
    int n = load_samples(s, MAX_SAMPLES);
    niff_read_opts o = {.max_count = UINT32_MAX, .max_alloc = (size_t)1 << 20};
    for (int k = 0; k < n; k++) {
        if (s[k].n > 32768) continue; /* env_animal: test_damage.c covers it */
        uint8_t *b = malloc(s[k].n);
        memcpy(b, s[k].b, s[k].n);
        long bad = 0;
        for (size_t at = 0; at + 4 <= s[k].n; at += 4) {
            memset(b + at, 0xff, 4);
            niff_error err;
            niff_file *f = niff_read_memory(b, s[k].n, &o, &err);
            if (!f && (err.code == NIFF_E_LIMIT_ALLOC || err.code == NIFF_E_OUT_OF_MEMORY) &&
                bad++ < 3)
                TEST_FAIL_("%s: word at 0x%zx = 0xffffffff: %s: %s", s[k].name, at, err.path,
                           err.message);
            niff_free(f);
            memcpy(b + at, s[k].b + at, 4);
        }
        free(b);
    }
    free_samples(s, n);
}

/* The largest array of a model, found with the visitor, and the path the
 * reader names for the first array that has that many items. */
typedef struct largest {
    char path[NIFF_PATH_MAX];
    uint32_t count;
    char stack[32][96];
    int depth;
} largest;

static int lg_begin_struct(void *user, const char *name, uint32_t index, const char *type,
                           uint32_t offset)
{
    largest *l = user;
    (void)type, (void)offset;
    if (l->depth < 32) {
        if (index == NIFF_NONE)
            snprintf(l->stack[l->depth], sizeof l->stack[0], "%s", name);
        else
            snprintf(l->stack[l->depth], sizeof l->stack[0], "%s[%u]", name, index);
    }
    l->depth++;
    return 0;
}

static int lg_end_struct(void *user)
{
    ((largest *)user)->depth--;
    return 0;
}

static int lg_begin_array(void *user, const char *name, uint32_t count)
{
    largest *l = user;
    /* reserved(12) / reserved(13) of CiImg and ColorPalette are fixed
     * words, not a count the file states */
    if (count <= l->count || strcmp(name, "reserved") == 0) return 0;
    l->count = count;
    size_t n = 0;
    for (int i = 0; i < l->depth && i < 32; i++)
        n += (size_t)snprintf(l->path + n, sizeof l->path - n, "%s.", l->stack[i]);
    snprintf(l->path + n, sizeof l->path - n, "%s", name);
    return 0;
}

/* max_count one below the largest array: NIFF_E_LIMIT_COUNT at that array;
 * max_count equal to it: the file reads. */
static void test_max_count(void)
{
    sample s[MAX_SAMPLES];
    int n = load_samples(s, MAX_SAMPLES);
    CHECK(n >= 2);
    for (int k = 0; k < n; k++) {
        niff_error err;
        niff_file *f = niff_read_memory(s[k].b, s[k].n, NULL, &err);
        CHECK(f != NULL);
        if (!f) continue;
        largest l = {{0}, 0, {{0}}, 0};
        niff_visitor v = {&l, lg_begin_struct, lg_end_struct, lg_begin_array, NULL, NULL};
        niff_visit(f, &v);
        niff_free(f);
        CHECK(l.count >= 2);

        niff_read_opts o = {.max_count = l.count - 1};
        f = niff_read_memory(s[k].b, s[k].n, &o, &err);
        CHECK(f == NULL);
        niff_free(f);
        if (err.code != NIFF_E_LIMIT_COUNT || strcmp(err.path, l.path) != 0)
            TEST_FAIL_("%s, max_count %u: got code %d at \"%s\", want %d at \"%s\"", s[k].name,
                       l.count - 1, (int)err.code, err.path, (int)NIFF_E_LIMIT_COUNT, l.path);
        CHECK(err.has_offset && err.offset < s[k].n);

        o.max_count = l.count;
        f = niff_read_memory(s[k].b, s[k].n, &o, &err);
        CHECK(f != NULL);
        niff_free(f);
    }
    free_samples(s, n);
}

/* ---- allocation ------------------------------------------------------------------ */

/* 4 KiB holds the model struct but not the arrays of any non-trivial file. */
static void test_max_alloc(void)
{
    sample s[MAX_SAMPLES];
    int n = load_samples(s, MAX_SAMPLES);
    for (int k = 0; k < n; k++) {
        niff_read_opts o = {.max_alloc = 4096};
        niff_error err;
        niff_file *f = niff_read_memory(s[k].b, s[k].n, &o, &err);
        CHECK(f == NULL);
        niff_free(f);
        if (err.code != NIFF_E_LIMIT_ALLOC)
            TEST_FAIL_("%s, max_alloc 4096: got code %d (%s)", s[k].name, (int)err.code,
                       err.message);
        CHECK(err.has_offset && err.offset < s[k].n);
        /* a budget smaller than the model struct itself: the same code */
        o.max_alloc = 100;
        f = niff_read_memory(s[k].b, s[k].n, &o, &err);
        CHECK(f == NULL);
        CHECK_EQ_INT(err.code, NIFF_E_LIMIT_ALLOC);
        niff_free(f);
    }
    free_samples(s, n);
}

/* ---- file size ------------------------------------------------------------------- */

static void test_max_file_size(void)
{
    sample s[MAX_SAMPLES];
    int n = load_samples(s, MAX_SAMPLES);
    for (int k = 0; k < n; k++) {
        niff_read_opts o = {.max_file_size = s[k].n - 1};
        niff_error err;
        niff_file *f = niff_read_memory(s[k].b, s[k].n, &o, &err);
        CHECK(f == NULL);
        niff_free(f);
        CHECK_EQ_INT(err.code, NIFF_E_LIMIT_FILE_SIZE);
        o.max_file_size = s[k].n;
        f = niff_read_memory(s[k].b, s[k].n, &o, &err);
        CHECK(f != NULL);
        niff_free(f);
        if (!s[k].path[0]) continue;
        o.max_file_size = s[k].n - 1;
        f = niff_read_file(s[k].path, &o, &err);
        CHECK(f == NULL);
        niff_free(f);
        CHECK_EQ_INT(err.code, NIFF_E_LIMIT_FILE_SIZE);
        o.max_file_size = s[k].n;
        f = niff_read_file(s[k].path, &o, &err);
        CHECK(f != NULL);
        niff_free(f);
    }
    free_samples(s, n);
}

/* ---- defaults -------------------------------------------------------------------- */

/* All-zero options and NULL are the documented defaults. */
static void test_defaults(void)
{
    CHECK_EQ_U64(NIFF_DEFAULT_MAX_FILE_SIZE, (size_t)256 << 20);
    CHECK_EQ_U64(NIFF_DEFAULT_MAX_COUNT, (uint32_t)1 << 24);
    CHECK_EQ_U64(NIFF_DEFAULT_MAX_ALLOC, (size_t)1 << 30);
    size_t size;
    uint8_t *b = sample_file(1, &size);
    niff_read_opts zero = {0};
    niff_error err;
    niff_file *f = niff_read_memory(b, size, &zero, &err);
    CHECK(f != NULL);
    niff_free(f);
    f = niff_read_memory(b, size, NULL, &err);
    CHECK(f != NULL);
    niff_free(f);
    free(b);
    /* each limit has its own code */
    CHECK(NIFF_E_LIMIT_FILE_SIZE != NIFF_E_LIMIT_COUNT);
    CHECK(NIFF_E_LIMIT_COUNT != NIFF_E_LIMIT_ALLOC);
    CHECK(NIFF_E_LIMIT_ALLOC != NIFF_E_OUT_OF_MEMORY);
}

/* The sweeps above take env_animal.niff beside the examples where it is there. */
static void test_real_sample_present(void)
{
    FILE *fp = fopen(REAL_FILE, "rb");
    if (!fp) SKIP_SHARED(REAL_FILE " is missing: the limit sweeps ran on the examples only");
    fclose(fp);
}

int main(void)
{
    RUN(test_real_sample_present);
    RUN(test_count_all_ones_allocates_nothing);
    RUN(test_huge_counts_never_allocate);
    RUN(test_max_count);
    RUN(test_max_alloc);
    RUN(test_max_file_size);
    RUN(test_defaults);
    return test_summary();
}
