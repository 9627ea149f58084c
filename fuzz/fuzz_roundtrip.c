/* Fuzz target: read -> write -> read.
 *
 * For every input x that reads into a model m1 (abort() when a property
 * breaks, so the fuzzer records the input):
 *  1. the writer serialises m1, y = write(m1), and y reads back into m2;
 *  2. the writer is at a fixed point: write(m2) == y;
 *  3. m1 and m2 differ only where the writer recomputes a field that the
 *     reader keeps without checking it (docs/decisions.md): a FileHeader
 *     *_list_num_byte, a *_header_size stored as 0, and a name's padding that
 *     does not bring the name to whole words (whose element, list and file
 *     sizes then follow);
 *  4. so x == y byte for byte when m1 == m2, and otherwise x and y differ
 *     exactly in the words of the fields of 3 (when no padding changed);
 *  5. the canonical form (every *_header_size computed, as the checker
 *     compares) also reads back, differing from m1 only in those fields.
 * Property 4 is "write(read(x)) == x" made exact: it holds as such for every
 * file whose FileHeader list sizes are right, whose header sizes are not 0
 * and whose names are padded to whole words (every real file).
 * The limits are tight so that the fuzzer does not run out of RSS. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "format/diff.h"
#include "format/write.h"
#include "niff/niff.h"

static const niff_read_opts fuzz_opts = {
    .max_file_size = (size_t)16 << 20,
    .max_count = 0, /* the default: the arena budget is the tighter bound */
    .max_alloc = (size_t)64 << 20,
};

/* How m1 and a re-read model differ, by the kind of field. */
typedef struct rt_diff {
    int any_header_size; /* canonical writes compute every *_header_size */
    long recomputed;     /* fields of property 3 */
    long pad;            /* name_pad / external_name_pad */
    long resized;        /* size fields (may follow a padding change) */
    long other;          /* anything else: a bug */
    uint8_t *z;          /* x with the recomputed words of m2 patched in, or NULL */
    size_t z_size;
} rt_diff;

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), k = strlen(suffix);
    return n >= k && memcmp(s + n - k, suffix, k) == 0;
}

/* The last component of a path, without its [index]. */
static void field_name(const char *path, char *out, size_t cap)
{
    const char *dot = strrchr(path, '.');
    const char *s = dot ? dot + 1 : path;
    size_t n = strcspn(s, "[");
    if (n >= cap) n = cap - 1;
    memcpy(out, s, n);
    out[n] = 0;
}

static void put_be32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 24);
    p[1] = (uint8_t)(v >> 16);
    p[2] = (uint8_t)(v >> 8);
    p[3] = (uint8_t)v;
}

static void classify(void *user, const char *path, uint32_t offset, niff_value_kind kind,
                     const void *a, const void *b)
{
    rt_diff *d = user;
    if (kind != NIFF_VALUE_U32 || !a || !b) {
        d->other++;
        return;
    }
    char name[64];
    field_name(path, name, sizeof name);
    uint32_t va, vb;
    memcpy(&va, a, 4);
    memcpy(&vb, b, 4);
    int list_num_byte = strncmp(path, "FileHeader.", 11) == 0 && ends_with(name, "_list_num_byte");
    int header_size = ends_with(name, "_header_size") && (va == 0 || d->any_header_size);
    if (list_num_byte || header_size) {
        d->recomputed++;
        if (d->z && (size_t)offset + 4 <= d->z_size) put_be32(d->z + offset, vb);
    } else if (ends_with(name, "_pad")) {
        d->pad++;
    } else if (ends_with(name, "_size") || ends_with(name, "_num_byte")) {
        d->resized++;
    } else {
        d->other++;
    }
}

static niff_file *reread(const uint8_t *bytes, size_t size)
{
    niff_error err;
    niff_file *f = niff_read_memory(bytes, size, &fuzz_opts, &err);
    /* the writer's output is at most the input plus name padding; a limit
     * the input passed cannot fail it, so any failure is a bug */
    if (!f) abort();
    return f;
}

static void check_diff(const niff_file *m1, const niff_file *m2, rt_diff *d)
{
    if (niffi_diff(m1, m2, NULL, classify, d) < 0) return; /* out of memory: nothing learnt */
    if (d->other) abort();
    if (d->resized && !d->pad) abort();
}

/* Properties 1-4. */
static void check_rewrite(const niff_file *m1, const uint8_t *x, size_t size)
{
    uint8_t *y, *y2;
    size_t ysize, y2size;
    niff_error err;
    if (niffi_write_buffer(m1, 0, NULL, &y, &ysize, &err) != 0) abort();
    niff_file *m2 = reread(y, ysize);

    rt_diff d = {0};
    d.z = malloc(size ? size : 1);
    d.z_size = size;
    if (d.z) memcpy(d.z, x, size);
    check_diff(m1, m2, &d);
    if (d.z && !d.pad && (ysize != size || memcmp(d.z, y, size) != 0)) abort();
    free(d.z);

    if (niffi_write_buffer(m2, 0, NULL, &y2, &y2size, &err) != 0) abort();
    if (y2size != ysize || memcmp(y2, y, ysize) != 0) abort();
    free(y2);
    niff_free(m2);
    free(y);
}

/* Property 5. */
static void check_canonical(const niff_file *m1)
{
    uint8_t *c;
    size_t csize;
    niff_error err;
    if (niffi_write_buffer(m1, NIFFI_WRITE_CANONICAL_HEADER_SIZES, NULL, &c, &csize, &err) != 0)
        abort();
    niff_file *m3 = reread(c, csize);
    rt_diff d = {0};
    d.any_header_size = 1;
    check_diff(m1, m3, &d);
    niff_free(m3);
    free(c);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    niff_error err;
    niff_file *m1 = niff_read_memory(data, size, &fuzz_opts, &err);
    if (!m1) return 0;
    check_rewrite(m1, data, size);
    check_canonical(m1);
    niff_free(m1);
    return 0;
}
