/* Damaged lists, as a user meets them: one byte overwritten in a list
 * header or an element of every list of every real file and example (the
 * list's tag and size word; the tag and size word of its first, middle and
 * last element). For each:
 *  - niff_read_prefix (niff dump) gives the FileHeader and exactly the lists
 *    before the damaged one, and says the damaged list is where the model
 *    ends;
 *  - niff_check_memory (niff check) reports the reader's error, reads on,
 *    and reports one damaged list (W1004); with a second byte damaged in a
 *    later list, it also reports that list's error with the code, offset and
 *    path the reader gives for that damage alone.
 * Then exact cases through the CLI: kirikobu.niff with byte 97 (in the
 * FileHeader's user_extension_block_size) overwritten, the case,
 * and the arm with a damaged Obj tag and a damaged Name. Never a crash: CI
 * runs this under ASan and UBSan. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <niff/check.h>
#include <niff/niff.h>
#include <niff/raw.h>

#include "format/schema.h"
#include "test.h"
#include "test_util.h"

#define REAL_DIR NIFF_SHARED_DIR "/real"

static uint32_t list_offset(const niff_file *f, niff_list_id id)
{
    return *(const uint32_t *)((const uint8_t *)f + niffi_lists[id].model_member);
}

/* Where the size word of a structure of type `t` is, from its start (the
 * schema's; 8 in every list, 12 in groups with a header size). */
static uint32_t size_pos(const niffi_type *t)
{
    for (const niffi_field *fl = t->fields; niffi_is_word_field(fl->kind); fl++) {
        uint32_t pos = 0;
        if (fl->kind == NIFFI_SIZE && niffi_fixed_field_pos(t, fl->member, &pos)) return pos;
    }
    return 8;
}

/* Offsets of up to 3 elements of list `id` (first, middle, last), and of
 * their size words. */
static int element_offsets(const niff_file *f, niff_list_id id, uint32_t out[3], uint32_t sz[3])
{
    const niffi_type *t = niffi_lists[id].type;
    const void *list = (const uint8_t *)f + niffi_lists[id].model_member;
    for (const niffi_field *fl = t->fields; fl->kind != NIFFI_END; fl++) {
        if (fl->kind != NIFFI_ELEMS && fl->kind != NIFFI_VARIANT) continue;
        uint32_t n = niffi_field_count(fl, list);
        const uint8_t *arr = *(const void *const *)((const uint8_t *)list + fl->member);
        if (!n || !arr) continue;
        size_t item = niffi_item_size(fl);
        uint32_t pick[3] = {0, n / 2, n - 1};
        int m = n == 1 ? 1 : n == 2 ? 2 : 3;
        if (n == 2) pick[1] = 1;
        for (int k = 0; k < m; k++) {
            const uint8_t *e = arr + pick[k] * item;
            const niffi_type *et = niffi_elem_type(fl, e);
            out[k] = niffi_get_u32(e, et->offset_member);
            sz[k] = out[k] + size_pos(et);
        }
        return m;
    }
    return 0;
}

typedef struct sweep {
    const char *name;
    const uint8_t *b;
    size_t n;
    niff_file *f;
    uint8_t *d;
    long cases, failures;
} sweep;

#define FAIL_ONCE(s, ...)                                 \
    do {                                                  \
        if ((s)->failures++ < 8) TEST_FAIL_(__VA_ARGS__); \
    } while (0)

/* The byte at `at` changed so that the word it is in no longer holds. */
static void spoil(uint8_t *d, size_t at, int size_word)
{
    d[at] ^= size_word ? 0x40 : 0x5a;
}

/* Reads `d` as it is; the error (code OK when it reads). */
static niff_error plain_error(const uint8_t *d, size_t n)
{
    niff_error err;
    niff_file *g = niff_read_memory(d, n, NULL, &err);
    niff_free(g);
    return err;
}

static const niff_error *find_diag(const niff_check_result *r, const niff_error *e)
{
    for (uint32_t i = 0; i < r->diag_num; i++)
        if (r->diag[i].code == e->code && r->diag[i].offset == e->offset &&
            strcmp(r->diag[i].path, e->path) == 0)
            return &r->diag[i];
    return NULL;
}

/* Damage at `at` in list k (list_order index), and optionally at `at2` in a
 * later list k2. */
static void one_case(sweep *s, uint32_t k, size_t at, int size_word, uint32_t k2, size_t at2)
{
    niff_list_id id = s->f->list_order[k];
    memcpy(s->d, s->b, s->n);
    spoil(s->d, at, size_word);
    niff_error second = {0};
    if (at2) {
        spoil(s->d, at2, 1);
        /* what the reader says about the second damage alone */
        uint8_t *alone = malloc(s->n);
        memcpy(alone, s->b, s->n);
        spoil(alone, at2, 1);
        second = plain_error(alone, s->n);
        free(alone);
    }
    s->cases++;
    niff_read_extent x;
    niff_error err;
    niff_file *g = niff_read_prefix(s->d, s->n, NULL, &x, &err);
    uint32_t start = list_offset(s->f, id);
    if (err.code == NIFF_E_OK || !g || x.complete != start || g->list_order_num != k) {
        FAIL_ONCE(s, "%s, 0x%zx in %s: read_prefix code %d, model %p, complete 0x%x, %u lists",
                  s->name, at, niffi_lists[id].name, (int)err.code, (void *)g, x.complete,
                  g ? g->list_order_num : 0);
    } else {
        for (uint32_t j = 0; j < k; j++)
            if (g->list_order[j] != s->f->list_order[j])
                FAIL_ONCE(s, "%s: list %u is not the file's", s->name, j);
        if (err.offset < start || x.read <= err.offset)
            FAIL_ONCE(s, "%s, 0x%zx: error at 0x%x, read to 0x%x, list at 0x%x", s->name, at,
                      err.offset, x.read, start);
    }
    niff_free(g);
    niff_check_result r;
    int rc = niff_check_memory(s->d, s->n, NULL, &r);
    char want[200];
    uint32_t lists = s->f->list_order_num, damaged = at2 ? 2 : 1;
    snprintf(want, sizeof want, "read on past the fault: %u of %u lists read, %u damaged (%s%s%s)",
             lists - damaged, lists, damaged, niffi_lists[id].name, at2 ? ", " : "",
             at2 ? niffi_lists[s->f->list_order[k2]].name : "");
    const niff_error *w = NULL;
    for (uint32_t i = 0; i < r.diag_num; i++)
        if (r.diag[i].code == NIFF_E_READ_ON) w = &r.diag[i];
    if (rc != 1 || !find_diag(&r, &err) || !w || strncmp(w->message, want, strlen(want)) != 0)
        FAIL_ONCE(s, "%s, 0x%zx in %s: check rc %d, reader's error %s, W1004 '%s', want '%s'",
                  s->name, at, niffi_lists[id].name, rc, find_diag(&r, &err) ? "found" : "missing",
                  w ? w->message : "(none)", want);
    if (at2 && (second.code == NIFF_E_OK || !find_diag(&r, &second)))
        FAIL_ONCE(
            s, "%s, 0x%zx in %s: check does not report the later damage at 0x%zx (%d at 0x%x %s)",
            s->name, at, niffi_lists[id].name, at2, (int)second.code, second.offset, second.path);
    niff_diag_list_free(&r);
}

static void sweep_file(const char *path, const char *name)
{
    sweep s;
    memset(&s, 0, sizeof s);
    s.name = name;
    uint8_t *b = read_file(path, &s.n);
    CHECK(b != NULL);
    if (!b) return;
    s.b = b;
    niff_error err;
    s.f = niff_read_memory(b, s.n, NULL, &err);
    CHECK(s.f != NULL);
    s.d = malloc(s.n);
    if (!s.f || !s.d) {
        free(b);
        free(s.d);
        niff_free(s.f);
        return;
    }
    uint32_t lists = s.f->list_order_num;
    for (uint32_t k = 0; k < lists; k++) {
        niff_list_id id = s.f->list_order[k];
        uint32_t start = list_offset(s.f, id);
        /* a later list's size word: the last list, or none when this is it */
        uint32_t k2 = lists - 1;
        const niffi_type *last = niffi_lists[s.f->list_order[k2]].type;
        size_t at2 = k2 > k ? list_offset(s.f, s.f->list_order[k2]) + size_pos(last) + 2 : 0;
        uint32_t lsize = start + size_pos(niffi_lists[id].type);
        one_case(&s, k, start + 1, 0, k2, 0);
        one_case(&s, k, lsize + 2, 1, k2, at2);
        uint32_t e[3], esize[3];
        int m = element_offsets(s.f, id, e, esize);
        for (int i = 0; i < m; i++) {
            one_case(&s, k, e[i] + 1, 0, k2, at2);
            one_case(&s, k, esize[i] + 2, 1, k2, 0);
        }
    }
    printf("%s: %ld damaged copies\n", name, s.cases);
    niff_free(s.f);
    free(s.d);
    free(b);
}

static void test_every_list(void)
{
    if (each_niff_file(sweep_file) < 8) SKIP_SHARED("../shared/real is absent");
}

/* ---- exact cases through the CLI ------------------------------------------------ */

static int has_line(const char *text, const char *want)
{
    size_t n = strlen(want);
    for (const char *p = text; p && *p; p = strchr(p, '\n') ? strchr(p, '\n') + 1 : NULL)
        if (strncmp(p, want, n) == 0 && (p[n] == '\n' || p[n] == 0)) return 1;
    return 0;
}

#define EXPECT_LINE(text, want)                                      \
    do {                                                             \
        if (!has_line(text, want)) TEST_FAIL_("no line '%s'", want); \
    } while (0)

static void write_patched(const char *src, const char *name, char *out, size_t cap,
                          const size_t *at, const uint8_t *value, int n)
{
    size_t size = 0;
    uint8_t *b = read_file(src, &size);
    CHECK(b != NULL);
    if (!b) return;
    for (int i = 0; i < n; i++) b[at[i]] = value[i];
    tmp_path(out, cap, name);
    FILE *fp = fopen(out, "wb");
    CHECK(fp != NULL);
    if (fp) {
        fwrite(b, 1, size, fp);
        fclose(fp);
    }
    free(b);
}

/* The case: one byte at 97 of kirikobu.niff, in the FileHeader's
 * user_extension_block_size (0x60..0x63), which then runs past the
 * FileHeader. */
static void test_kirikobu_97(void)
{
    NEED_CLI();
    if (access(REAL_DIR "/kirikobu.niff", R_OK) != 0) SKIP_SHARED("kirikobu.niff is absent");
    char path[600];
    size_t at = 97;
    uint8_t v = 0x55;
    write_patched(REAL_DIR "/kirikobu.niff", "kiri97.niff", path, sizeof path, &at, &v, 1);
    char err_line[900];
    snprintf(err_line, sizeof err_line,
             "%s:0x000060: error E0112 FileHeader.user_extension_block_size: 36 + 5570560 bytes "
             "of extension blocks do not fit in the 0 bytes left at 0x88",
             path);
    /* dump: the FileHeader's words up to the fault, then the error */
    run_result r = run_cli(ARGS("dump", path));
    CHECK_EQ_INT(r.status, 1);
    const char *o = r.out.data ? r.out.data : "";
    EXPECT_LINE(o, "-- damaged: the words from 0x000000 up to the fault (niff dump --raw shows "
                   "them all) --");
    EXPECT_LINE(o, "FileHeader @0x000000, 136 bytes");
    EXPECT_LINE(o, "  0x000058  00000824                             name_list_num_byte");
    EXPECT_LINE(o, "  0x000060  00550000                             user_extension_block_size");
    EXPECT_LINE(o, "  0x000084  00000018                             external_name_list_num_byte");
    CHECK(!strstr(o, "SceneList"));
    EXPECT_LINE(r.err.data, err_line);
    run_free(&r);
    /* check: the error, then every list read and checked: the clean file's warnings */
    run_result clean = run_cli(ARGS("check", REAL_DIR "/kirikobu.niff"));
    r = run_cli(ARGS("check", path));
    CHECK_EQ_INT(r.status, 1);
    o = r.out.data ? r.out.data : "";
    EXPECT_LINE(o, err_line);
    char w[700];
    snprintf(w, sizeof w,
             "%s: warning W1004: read on past the fault: all 28 lists read, and every rule was "
             "run on them",
             path);
    EXPECT_LINE(o, w);
    /* the clean file's diagnostics, line for line, after the file name */
    const char *c = clean.out.data ? clean.out.data : "";
    int lines = 0;
    for (const char *p = c; *p; p = strchr(p, '\n') + 1, lines++) {
        const char *colon = strchr(p, ':');
        char line[900];
        snprintf(line, sizeof line, "%s%.*s", path, (int)(strchr(p, '\n') - colon), colon);
        EXPECT_LINE(o, line);
    }
    CHECK(lines > 10);
    char sum[700];
    snprintf(sum, sizeof sum, "%s: 1 error, %d warnings, 0 not shown", path, lines + 1);
    EXPECT_LINE(r.err.data, sum);
    run_free(&r);
    run_free(&clean);
}

/* The arm with obj[1]'s tag and the last Name's size damaged: dump shows
 * the lists before ObjList and ObjList's words up to obj[1]'s tag; check
 * reports both, and which lists read. */
static void test_arm_two_lists(void)
{
    NEED_CLI();
    char path[600];
    size_t at[2] = {0x1b4 + 3, 0x3e90 + 8 + 3};
    uint8_t v[2] = {0x01, 0x7f};
    write_patched(NIFF_SOURCE_DIR "/examples/arm.niff", "arm2.niff", path, sizeof path, at, v, 2);
    niff_error e;
    size_t n;
    uint8_t *b = read_file(path, &n);
    niff_file *f = niff_read_memory(b, n, NULL, &e);
    CHECK(f == NULL);
    CHECK_EQ_INT(e.code, NIFF_E_BAD_TAG);
    CHECK_EQ_U32(e.offset, 0x1b4);
    free(b);
    run_result r = run_cli(ARGS("dump", path));
    CHECK_EQ_INT(r.status, 1);
    const char *o = r.out.data ? r.out.data : "";
    EXPECT_LINE(o, "LightList (LightList) @0x000100");
    CHECK(!strstr(o, "ObjList (ObjList)"));
    EXPECT_LINE(o, "-- damaged: the words from 0x000118 up to the fault (niff dump --raw shows "
                   "them all) --");
    EXPECT_LINE(o, "ObjList @0x000118, 388 bytes");
    EXPECT_LINE(o, "  obj[1] (Obj) @0x0001b4, 116 bytes");
    EXPECT_LINE(o, "    0x0001b4  00020101                             obj_tag");
    CHECK(!strstr(o, "this_obj_index\n    0x0001b8")); /* nothing after the fault */
    CHECK(!strstr(o, "obj[2]"));
    char line[900];
    snprintf(line, sizeof line,
             "%s:0x0001b4: error E0102 ObjList.obj[1].obj_tag: 0x00020101, expected 0x00020100 "
             "(Obj)",
             path);
    EXPECT_LINE(r.err.data, line);
    run_free(&r);
    r = run_cli(ARGS("check", path));
    CHECK_EQ_INT(r.status, 1);
    o = r.out.data ? r.out.data : "";
    EXPECT_LINE(o, line);
    snprintf(line, sizeof line,
             "%s: warning W1004: read on past the fault: 26 of 28 lists read, 2 damaged (ObjList, "
             "EffectorList); the rules over the model were not run",
             path);
    EXPECT_LINE(o, line);
    CHECK(strstr(o, ":0x003e98: error E0106 EffectorList.effector_list_size: ") != NULL);
    run_free(&r);
}

int main(void)
{
    if (make_tmpdir("niff_damage_lists") != 0) return 1;
    RUN(test_every_list);
    RUN(test_kirikobu_97);
    RUN(test_arm_two_lists);
    remove_tmpdir();
    return test_summary();
}
