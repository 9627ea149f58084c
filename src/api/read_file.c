/* niff_read_file: a file's bytes (util/io.c) through the reader
 * (format/read.c), with the options' size limit and allocator. */
#include <stddef.h>
#include <stdint.h>

#include "niff/niff.h"
#include "util/alloc.h"
#include "util/io.h"

niff_file *niff_read_file(const char *path, const niff_read_opts *opts, niff_error *err)
{
    niff_read_opts o = {0};
    if (opts) o = *opts;
    size_t limit = o.max_file_size ? o.max_file_size : NIFF_DEFAULT_MAX_FILE_SIZE;
    uint8_t *buf;
    size_t n;
    if (niffi_read_bytes(&o.allocator, path, limit, &buf, &n, err) != 0) return NULL;
    niff_file *f = niff_read_memory(buf, n, opts, err);
    niffi_free(&o.allocator, buf);
    return f;
}
