/* Files as bytes: read whole (niffi_read_bytes); write safely
 * (niff_write_bytes, niffi_write_bytes). What the bytes mean is for the layers
 * above: niff_read_file and niff_write_file are in src/api/.
 *
 * Writing follows what users expect of `cp SRC PATH` or `cmd > PATH`, with
 * the atomic replacement of a regular file added:
 * - a symlink is followed to its final target, which is the file written
 *   (the link stays a link; a dangling one gets its target created);
 * - a device, FIFO or socket that exists at PATH is opened and written
 *   directly (/dev/stdout, /dev/null, a named pipe): there is nothing to
 *   replace, and a rename would put a regular file in its place;
 * - a regular file (or a new one) is written to a temporary file beside the
 *   target, flushed, then renamed over it, so the target holds either the
 *   old bytes or all the new ones, never part of them;
 * - a new file gets mode 0666 less the umask (the kernel applies it at
 *   creation); a replaced file keeps its mode and, where the process may
 *   set them, its owner and group. Hard links to a replaced file keep the
 *   old contents, as with any rename-based writer (docs/decisions.md). */
#define _XOPEN_SOURCE 700 /* POSIX 2008 with XSI: realpath */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "util/io.h"

#include "niff/niff.h"
#include "util/alloc.h"
#include "util/error.h"
#include "util/grow.h"

int niffi_read_bytes(const niff_allocator *a, const char *path, size_t limit, uint8_t **out,
                     size_t *out_size, niff_error *err)
{
    const char *name = path ? path : "<stdin>";
    *out = NULL;
    *out_size = 0;
    FILE *fp = path ? fopen(path, "rb") : stdin;
    if (!fp) {
        niffi_error_set(err, NIFF_E_IO, 0, 0, "", "cannot open %s: %s", name, strerror(errno));
        return -1;
    }
    size_t cap = 0, n = 0;
    uint8_t *buf = NULL;
    int read_errno = 0;
    /* one byte over the limit is enough to know */
    size_t most = limit < SIZE_MAX ? limit + 1 : limit;
    for (;;) {
        if (niffi_grow(a, &buf, &cap, n + 1, (size_t)1 << 16, most) != NIFF_E_OK) {
            niffi_free(a, buf);
            buf = NULL;
            break;
        }
        errno = 0;
        n += fread(buf + n, 1, cap - n, fp);
        if (n < cap) { /* the end of the input, or an error */
            read_errno = errno;
            break;
        }
        if (n > limit) break;
    }
    int bad = ferror(fp);
    if (fp != stdin) fclose(fp);
    if (!buf) {
        niffi_error_set(err, NIFF_E_OUT_OF_MEMORY, 0, 0, "", "out of memory reading %s", name);
        return -1;
    }
    if (bad) {
        niffi_free(a, buf);
        niffi_error_set(err, NIFF_E_IO, 0, 0, "", "cannot read %s: %s", name,
                        strerror(read_errno ? read_errno : EIO));
        return -1;
    }
    *out = buf;
    *out_size = n;
    return 0;
}

void *niff_read_bytes(const char *path, size_t max_size, const niff_allocator *allocator,
                      size_t *size, niff_error *err)
{
    size_t limit = max_size ? max_size : NIFF_DEFAULT_MAX_FILE_SIZE;
    uint8_t *buf;
    size_t n;
    *size = 0;
    if (niffi_read_bytes(allocator, path, limit, &buf, &n, err) != 0) return NULL;
    if (n > limit) {
        niffi_free(allocator, buf);
        niffi_error_set(err, NIFF_E_LIMIT_FILE_SIZE, 0, 0, "",
                        "%s is larger than the max_file_size limit, %zu bytes",
                        path ? path : "<stdin>", limit);
        return NULL;
    }
    *size = n;
    return buf;
}

/* ------------------------------------------------------------------ writing */

/* Symlink hops followed before giving up, as the kernel's own limit (ELOOP). */
#define LINK_HOPS_MAX 40

static int io_error(niff_error *err, const char *what, const char *path, int e)
{
    niffi_error_set(err, NIFF_E_IO, 0, 0, "", "%s %s: %s", what, path, strerror(e));
    return -1;
}

/* A copy of `link`'s target (from `a`) as a path usable from here: a relative
 * target is relative to the directory that holds the link. NULL with errno
 * set on failure. */
static char *read_link(const niff_allocator *a, const char *link)
{
    size_t cap = 0;
    char *target = NULL;
    for (;;) {
        /* a target is at most 2 MiB long */
        niff_code rc = niffi_grow(a, &target, &cap, cap + 1, 256, (size_t)1 << 21);
        if (rc != NIFF_E_OK) {
            niffi_free(a, target);
            errno = rc == NIFF_E_LIMIT_ALLOC ? ENAMETOOLONG : ENOMEM;
            return NULL;
        }
        ssize_t n = readlink(link, target, cap);
        if (n < 0) {
            niffi_free(a, target);
            return NULL;
        }
        if ((size_t)n < cap) {
            target[n] = '\0';
            if (target[0] == '/') return target;
            const char *slash = strrchr(link, '/');
            size_t dir = slash ? (size_t)(slash - link) + 1 : 0;
            char *joined = niffi_malloc(a, dir + (size_t)n + 1);
            if (joined) {
                memcpy(joined, link, dir);
                memcpy(joined + dir, target, (size_t)n + 1);
            }
            niffi_free(a, target);
            return joined;
        }
    }
}

/* Where writing `path` has to land: the final target of its symlinks
 * (from `a`). *exists says whether something is there, *st what. NULL (err
 * filled) on failure. */
static char *output_target(const niff_allocator *a, const char *path, struct stat *st, int *exists,
                           niff_error *err)
{
    char *cur = niffi_malloc(a, strlen(path) + 1);
    if (!cur) {
        niffi_error_set(err, NIFF_E_OUT_OF_MEMORY, 0, 0, "", "out of memory");
        return NULL;
    }
    strcpy(cur, path);
    for (int hop = 0;; hop++) {
        if (lstat(cur, st) != 0) {
            if (errno != ENOENT) {
                io_error(err, "cannot write", path, errno);
                niffi_free(a, cur);
                return NULL;
            }
            *exists = 0; /* a new file, or the target of a dangling link */
            return cur;
        }
        if (!S_ISLNK(st->st_mode)) {
            *exists = 1;
            return cur;
        }
        /* A link to something that exists: realpath resolves it the way the
         * kernel does, which also covers /proc/self/fd/N magic links (what
         * /dev/stdout is) when they stand for a regular file. */
        struct stat target_st;
        if (stat(cur, &target_st) == 0) {
            *st = target_st;
            *exists = 1;
            if (!S_ISREG(target_st.st_mode)) return cur; /* a device or FIFO: opened as named */
            /* into a buffer of our own: realpath(cur, NULL) would take the C library's */
            char *real = niffi_malloc(a, PATH_MAX);
            if (!real)
                niffi_error_set(err, NIFF_E_OUT_OF_MEMORY, 0, 0, "", "out of memory");
            else if (!realpath(cur, real)) {
                io_error(err, "cannot resolve", path, errno);
                niffi_free(a, real);
                real = NULL;
            }
            niffi_free(a, cur);
            return real;
        }
        if (errno != ENOENT) {
            io_error(err, "cannot write", path, errno);
            niffi_free(a, cur);
            return NULL;
        }
        if (hop == LINK_HOPS_MAX) {
            io_error(err, "cannot write", path, ELOOP);
            niffi_free(a, cur);
            return NULL;
        }
        char *next = read_link(a, cur);
        if (!next) {
            io_error(err, "cannot write", path, errno);
            niffi_free(a, cur);
            return NULL;
        }
        niffi_free(a, cur);
        cur = next;
    }
}

static int write_all(int fd, const void *data, size_t size)
{
    const unsigned char *p = data;
    while (size > 0) {
        ssize_t w = write(fd, p, size);
        if (w < 0) {
            if (errno == EINTR) continue;
            return -1;
        }
        p += w;
        size -= (size_t)w;
    }
    return 0;
}

/* A device or FIFO: written in place, in file order. */
static int write_direct(const char *path, const char *shown, const void *data, size_t size,
                        niff_error *err)
{
    int fd = open(path, O_WRONLY | O_NOCTTY);
    if (fd < 0) return io_error(err, "cannot open", shown, errno);
    int failed = write_all(fd, data, size) != 0;
    int e = errno;
    if (close(fd) != 0 && !failed) {
        failed = 1;
        e = errno;
    }
    return failed ? io_error(err, "cannot write", shown, e) : 0;
}

/* The temporary file being written, for niff_write_remove_temp() in a signal
 * handler: its name is complete before `temp_live` says so, and `temp_live`
 * drops before the name is renamed, unlinked or freed. Per thread, as the
 * write is (a handler runs on the thread the signal interrupted). */
static _Thread_local char temp_name[PATH_MAX];
static _Thread_local volatile sig_atomic_t temp_live;

void niff_write_remove_temp(void)
{
    if (temp_live) {
        temp_live = 0;
        unlink(temp_name); /* async-signal-safe */
    }
}

#ifndef NAME_MAX
#define NAME_MAX 255
#endif
#define TEMP_SUFFIX_LEN 10 /* ".tmp" and six hex digits */

/* Creates a new file "<target>.tmpXXXXXX" (mode `mode` less the umask) and
 * returns its descriptor, its name in *tmp (from `a`). Where the target's
 * last component leaves no room for the suffix within NAME_MAX, the
 * temporary name keeps only its first NAME_MAX - 10 bytes (docs/decisions.md,
 * "Temporary files"). */
static int create_temp(const niff_allocator *a, const char *target, mode_t mode, char **tmp)
{
    static unsigned long counter;
    const char *slash = strrchr(target, '/');
    size_t dir = slash ? (size_t)(slash - target) + 1 : 0, base = strlen(target) - dir;
    if (base > NAME_MAX - TEMP_SUFFIX_LEN) base = NAME_MAX - TEMP_SUFFIX_LEN;
    size_t len = dir + base + TEMP_SUFFIX_LEN + 1;
    *tmp = niffi_malloc(a, len);
    if (!*tmp) {
        errno = ENOMEM;
        return -1;
    }
    unsigned long seed = (unsigned long)getpid() * 2654435761ul ^ (unsigned long)time(NULL);
    for (int attempt = 0; attempt < 100; attempt++) {
        unsigned long r = (seed + ++counter * 0x9e3779b9ul) & 0xffffff;
        snprintf(*tmp, len, "%.*s.tmp%06lx", (int)(dir + base), target, r);
        int fd = open(*tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOCTTY, mode);
        if (fd >= 0 && len <= sizeof temp_name) {
            memcpy(temp_name, *tmp, len);
            temp_live = 1;
        }
        if (fd >= 0 || errno != EEXIST) return fd;
    }
    errno = EEXIST;
    return -1;
}

/* A regular file or a new one: temporary file, then rename. */
static int write_replace(const niff_allocator *a, const char *target, const char *shown,
                         const struct stat *old, const void *data, size_t size, niff_error *err)
{
    char *tmp = NULL;
    /* new: 0666 & ~umask from the kernel; replaced: private until it has the old mode */
    int fd = create_temp(a, target, old ? 0600 : 0666, &tmp);
    if (fd < 0 && !tmp) {
        niffi_error_set(err, NIFF_E_OUT_OF_MEMORY, 0, 0, "", "out of memory");
        return -1;
    }
    if (fd < 0) {
        int e = errno;
        niffi_free(a, tmp);
        niffi_error_set(err, NIFF_E_IO, 0, 0, "", "cannot create a temporary file beside %s: %s",
                        shown, strerror(e));
        return -1;
    }
    int e = 0; /* the first failure's errno; 0 while all goes well */
    if (old) {
        /* Owner first: chown may clear set-ID bits that fchmod then restores. An
         * unprivileged process cannot give a file away: it keeps the new file as its
         * own (with the old group where it may) and, as `cp -p` does, without set-ID bits. */
        mode_t mode = old->st_mode & 07777;
        if (fchown(fd, old->st_uid, old->st_gid) != 0) {
            mode &= ~(mode_t)06000;
            if (fchown(fd, (uid_t)-1, old->st_gid) != 0) mode &= ~(mode_t)02000;
        }
        if (fchmod(fd, mode) != 0) e = errno;
    }
    if (!e && write_all(fd, data, size) != 0) e = errno;
    if (!e && fsync(fd) != 0) e = errno;
    if (close(fd) != 0 && !e) e = errno;
    if (!e && rename(tmp, target) != 0) e = errno;
    if (e) unlink(tmp);
    temp_live = 0; /* after: a signal before it unlinks a name that is gone or going */
    if (e) io_error(err, "cannot write", shown, e);
    niffi_free(a, tmp);
    return e ? -1 : 0;
}

int niffi_write_bytes(const niff_allocator *a, const char *path, const void *data, size_t size,
                      niff_error *err)
{
    struct stat st;
    int exists = 0, rc;
    if (!path || !*path || (!data && size)) {
        niffi_error_set(err, NIFF_E_INVALID_ARGUMENT, 0, 0, "",
                        !path || !*path ? "no output path" : "data is NULL");
        return -1;
    }
    char *target = output_target(a, path, &st, &exists, err);
    if (!target) return -1;
    if (exists && S_ISDIR(st.st_mode))
        rc = io_error(err, "cannot write", path, EISDIR);
    else if (exists && !S_ISREG(st.st_mode))
        rc = write_direct(target, path, data, size, err);
    else
        rc = write_replace(a, target, path, exists ? &st : NULL, data, size, err);
    niffi_free(a, target);
    if (rc == 0) niffi_error_clear(err);
    return rc;
}

int niff_write_bytes(const char *path, const void *data, size_t size, niff_error *err)
{
    return niffi_write_bytes(NULL, path, data, size, err);
}
