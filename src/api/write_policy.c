/* niff_write_memory and niff_write_file: the layer above the writer and the
 * checker that decides, from the options and where the model came from,
 * whether the checker runs and whether its errors refuse the model
 * (docs/decisions.md, "When the writer refuses a model"). format/write.c only
 * serialises; the checker only judges; util/io.c only puts bytes in a file.
 *
 * By default a model read from a file (file_header.file_size != 0, as the
 * reader leaves it) is written as it is, whatever the checker thinks of its
 * contents, so every readable file rewrites byte-identically; a model made
 * with the builder (file_size 0) is refused when the checker finds an error.
 * NIFF_WRITE_CHECK refuses any model with errors, NIFF_WRITE_NO_CHECK none. */
#include <string.h>

#include "check/serialised.h"
#include "format/write.h"
#include "niff/check.h"
#include "niff/niff.h"
#include "util/alloc.h"
#include "util/error.h"
#include "util/io.h"

/* Does this write run the checker? -1: contradictory flags. */
static int wants_check(const niff_file *f, const niff_write_opts *opts)
{
    uint32_t flags = opts ? opts->flags : 0;
    int check = (flags & NIFF_WRITE_CHECK) != 0, no_check = (flags & NIFF_WRITE_NO_CHECK) != 0;
    if (check && no_check) return -1;
    if (check || no_check) return check;
    return f->file_header.file_size == 0; /* built, not read */
}

/* Serialise `f` into *out (from the options' allocator; the caller frees it)
 * as niff_write_* do. Returns 0, or -1 with *err set and *out NULL: the model
 * cannot be serialised, it is refused (the checker's first error in file
 * order, with its own code, offset and path), or the arguments are bad (f
 * NULL, both NIFF_WRITE_CHECK and NIFF_WRITE_NO_CHECK). */
static int write_checked(const niff_file *f, const niff_write_opts *opts,
                         const niff_allocator *alloc, uint8_t **out, size_t *out_size,
                         niff_error *err)
{
    *out = NULL;
    *out_size = 0;
    if (!f) {
        niffi_error_set(err, NIFF_E_INVALID_ARGUMENT, 0, 0, "", "file is NULL");
        return -1;
    }
    int check = wants_check(f, opts);
    if (check < 0) {
        niffi_error_set(err, NIFF_E_INVALID_ARGUMENT, 0, 0, "",
                        "NIFF_WRITE_CHECK and NIFF_WRITE_NO_CHECK exclude each other");
        return -1;
    }
    if (niffi_write_buffer(f, 0, alloc, out, out_size, err) != 0) return -1;
    if (!check) return 0;
    /* refuse what the checker rejects, reporting its first error in file
     * order (code, offset and path in the bytes just serialised) */
    niff_check_opts co = {.flags = NIFF_CHECK_NO_WARNINGS};
    co.allocator = niffi_allocator_of(alloc);
    niff_check_result r;
    int rc = niffi_check_serialised(*out, *out_size, &co, &r);
    if (rc != 0) {
        /* the checker's own out-of-memory is not the model's error */
        const niff_error *e = rc > 0 ? niff_check_first_error(&r) : NULL;
        if (e && err)
            *err = *e;
        else if (!e)
            niffi_error_set(err, NIFF_E_OUT_OF_MEMORY, 0, 0, "", "out of memory while checking");
        niff_diag_list_free(&r);
        niffi_free(alloc, *out);
        *out = NULL;
        *out_size = 0;
        return -1;
    }
    niff_diag_list_free(&r);
    return 0;
}

/* A failure of a write under `limit`: out of memory past max_alloc is
 * NIFF_E_LIMIT_ALLOC. */
static void limit_error(const niffi_limit *limit, niff_error *err)
{
    if (niffi_limit_over(limit))
        niffi_error_set(err, NIFF_E_LIMIT_ALLOC, 0, 0, "",
                        "writing would request more than max_alloc bytes");
}

size_t niff_write_memory(const niff_file *file, const niff_write_opts *opts, void *buffer,
                         size_t capacity, niff_error *err)
{
    niffi_limit limit;
    niff_allocator a =
        niffi_limit_begin(&limit, opts ? &opts->allocator : NULL, opts ? opts->max_alloc : 0);
    uint8_t *buf;
    size_t size;
    if (write_checked(file, opts, &a, &buf, &size, err) != 0) {
        limit_error(&limit, err);
        return 0;
    }
    if (buffer) memcpy(buffer, buf, size < capacity ? size : capacity);
    niffi_free(&a, buf);
    return size;
}

int niff_write_file(const niff_file *file, const char *path, const niff_write_opts *opts,
                    niff_error *err)
{
    niffi_limit limit;
    niff_allocator a =
        niffi_limit_begin(&limit, opts ? &opts->allocator : NULL, opts ? opts->max_alloc : 0);
    uint8_t *buf;
    size_t size;
    int rc = write_checked(file, opts, &a, &buf, &size, err);
    if (rc == 0) {
        rc = niffi_write_bytes(&a, path, buf, size, err);
        niffi_free(&a, buf);
    }
    if (rc != 0) limit_error(&limit, err);
    return rc;
}
