/* Files: read whole, write atomically (temporary file beside the target,
 * then rename, so a failed write never leaves a half-written file). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check/write_policy.h"
#include "niff/niff.h"
#include "util/error.h"

niff_file *niff_read_file(const char *path, const niff_read_opts *opts, niff_error *err)
{
    niff_read_opts o = {0};
    if (opts) o = *opts;
    size_t limit = o.max_file_size ? o.max_file_size : NIFF_DEFAULT_MAX_FILE_SIZE;
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        niffi_error_set(err, NIFF_E_IO, 0, 0, "", "cannot open %s: %s", path, strerror(errno));
        return NULL;
    }
    size_t cap = 1 << 16, n = 0;
    uint8_t *buf = malloc(cap);
    for (;;) {
        if (!buf) break;
        n += fread(buf + n, 1, cap - n, fp);
        if (n < cap) break;
        if (cap > limit) break; /* over the limit: stop reading, report below */
        uint8_t *nb = realloc(buf, cap * 2);
        if (!nb) {
            free(buf);
            buf = NULL;
            break;
        }
        buf = nb;
        cap *= 2;
    }
    int bad = ferror(fp);
    fclose(fp);
    if (!buf) {
        niffi_error_set(err, NIFF_E_OUT_OF_MEMORY, 0, 0, "", "out of memory reading %s", path);
        return NULL;
    }
    if (bad) {
        free(buf);
        niffi_error_set(err, NIFF_E_IO, 0, 0, "", "cannot read %s", path);
        return NULL;
    }
    niff_file *f = niff_read_memory(buf, n, opts, err);
    free(buf);
    return f;
}

int niff_write_file(const niff_file *file, const char *path, const niff_write_opts *opts,
                    niff_error *err)
{
    uint8_t *buf;
    size_t size;
    if (niffi_write_checked(file, opts, &buf, &size, err) != 0) return -1;
    size_t plen = strlen(path);
    char *tmp = malloc(plen + 16);
    if (!tmp) {
        free(buf);
        niffi_error_set(err, NIFF_E_OUT_OF_MEMORY, 0, 0, "", "out of memory");
        return -1;
    }
    snprintf(tmp, plen + 16, "%s.tmpXXXXXX", path);
    int fd = mkstemp(tmp);
    if (fd < 0) {
        niffi_error_set(err, NIFF_E_IO, 0, 0, "", "cannot create a temporary file beside %s: %s",
                        path, strerror(errno));
        free(buf);
        free(tmp);
        return -1;
    }
    /* mkstemp creates the file 0600; a written model is an ordinary file */
    (void)fchmod(fd, 0644);
    size_t done = 0;
    int ok = 1;
    while (done < size) {
        ssize_t w = write(fd, buf + done, size - done);
        if (w < 0) {
            if (errno == EINTR) continue;
            ok = 0;
            break;
        }
        done += (size_t)w;
    }
    if (ok && fsync(fd) != 0) ok = 0;
    if (close(fd) != 0) ok = 0;
    if (ok && rename(tmp, path) != 0) ok = 0;
    if (!ok) {
        niffi_error_set(err, NIFF_E_IO, 0, 0, "", "cannot write %s: %s", path, strerror(errno));
        unlink(tmp);
    }
    free(buf);
    free(tmp);
    return ok ? 0 : -1;
}
