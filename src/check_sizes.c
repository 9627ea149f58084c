/* Size fields the reader does not need: the model is compared with its
 * canonical rewrite (every *_header_size computed, every other size
 * recomputed by the writer), read back, field by field.
 *
 * - a differing *_header_size is a warning (W0301): real tools ignore them,
 *   and our writer keeps stored values so files rewrite byte-identically;
 * - a differing FileHeader *_list_num_byte is an error (E0302): it is what
 *   niffb2t splits a file by;
 * - anything else that differs is an error (E0303), though the reader
 *   already rejects every layout-determining size with its own 01xx code. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check_internal.h"
#include "diff.h"
#include "write.h"

static int ends_with(const char *s, const char *tail)
{
    size_t n = strlen(s), m = strlen(tail);
    return n >= m && strcmp(s + n - m, tail) == 0;
}

/* The field name: the last path component without its [index]. */
static void last_name(const char *path, char *out, size_t size)
{
    const char *dot = strrchr(path, '.');
    snprintf(out, size, "%s", dot ? dot + 1 : path);
    char *br = strchr(out, '[');
    if (br) *br = 0;
}

static void on_diff(void *user, const char *path, uint32_t offset, niff_value_kind kind,
                    const void *a, const void *b)
{
    niffi_check *c = user;
    if (kind != NIFF_VALUE_U32 || !a || !b) {
        niffi_check_add(c, NIFF_E_SIZE_FIELD, 1, offset, path,
                        "the model and its canonical rewrite differ here");
        return;
    }
    uint32_t va, vb;
    memcpy(&va, a, 4);
    memcpy(&vb, b, 4);
    char name[NIFF_PATH_MAX];
    last_name(path, name, sizeof name);
    if (ends_with(name, "_header_size"))
        niffi_check_add(c, NIFF_E_HEADER_SIZE, 1, offset, path,
                        "%u, but the layout gives %u (readers ignore it; kept as stored)", va, vb);
    else if (ends_with(name, "_list_num_byte"))
        niffi_check_add(c, NIFF_E_LIST_NUM_BYTE, 1, offset, path,
                        vb ? "%u, but the list takes %u bytes" : "%u, but the list is absent (%u)",
                        va, vb);
    else
        niffi_check_add(c, NIFF_E_SIZE_FIELD, 1, offset, path, "%u, but the data needs %u", va, vb);
}

void niffi_check_sizes(niffi_check *c)
{
    /* a model the checker serialised itself has computed list sizes, so
     * with warnings off there is nothing left to find */
    if (c->serialised && (c->flags & NIFF_CHECK_NO_WARNINGS)) return;
    uint8_t *buf = NULL;
    size_t size = 0;
    niff_error err;
    if (niffi_write_buffer(c->f, NIFFI_WRITE_CANONICAL_HEADER_SIZES, &buf, &size, &err) != 0) {
        niffi_check_add_error(c, &err);
        return;
    }
    /* the usual case: the file already is its canonical rewrite */
    if (c->data && size == c->size && memcmp(buf, c->data, size) == 0) {
        free(buf);
        return;
    }
    niff_file *canon = niff_read_memory(buf, size, NULL, &err);
    free(buf);
    if (!canon) {
        niffi_check_add_error(c, &err);
        return;
    }
    if (niffi_diff(c->f, canon, on_diff, c) < 0) c->oom = 1;
    niff_free(canon);
}
