/* libniff: read, check, write and evaluate Nintendo 64 NIFF 1.0 / 2.0 files.
 *
 *   niff_error err;
 *   niff_file *f = niff_read_file("arm.niff", NULL, &err);
 *   if (!f) { fprintf(stderr, "%s\n", err.message); return 1; }
 *   for (uint32_t i = 0; i < f->envelope_list.envelope_num; i++)
 *       printf("%u tris\n", f->envelope_list.envelope[i].envelope_tri_num);
 *   niff_free(f);
 *
 * One entry, one result, one free; options structs where all-zero means the
 * defaults; errors are objects with a code, a message, a byte offset and a
 * field path.
 *
 * What a call returns says how it failed, by the kind of result:
 * - a new object (niff_file *, niff_pose *, ...): NULL, with *err set;
 * - an action (int): 0 done, -1 failed with *err set (niff_check: 1 when the
 *   file has errors);
 * - an index of something added or found (uint32_t): NIFF_NONE when there is
 *   none, with *err set where the call takes one;
 * - a size (size_t, e.g. niff_write_memory): 0 on failure, with *err set;
 * - a setter on an existing object (int): 1 applied, 0 nothing changed (the
 *   id names nothing it can set), never silently ignored. */
#ifndef NIFF_NIFF_H
#define NIFF_NIFF_H

#include <stddef.h>
#include <stdint.h>

#include "niff/codes.h"
#include "niff/model.h"

#ifdef __cplusplus
extern "C" {
#endif

#define NIFF_VERSION_MAJOR 0
#define NIFF_VERSION_MINOR 1
#define NIFF_VERSION_PATCH 0
const char *niff_version_string(void);

/* The optional parts this libniff was built with (NIFF_FEATURE_* bits). */
#define NIFF_FEATURE_PNG 1u /* PNG texture encoding in exports (libspng) */
unsigned niff_features(void);

/* ---- memory ---------------------------------------------------------- */

/* Where libniff takes its memory from. Every options struct has one; all-zero
 * means the C library (malloc, realloc, free). A custom allocator sets all
 * three functions (if any of them is NULL, the C library is used for
 * everything). alloc_fn and realloc_fn return NULL on failure; libniff then
 * fails cleanly with NIFF_E_OUT_OF_MEMORY. Sizes are never 0. Memory is freed
 * with the allocator of the options it was allocated under: a model with the
 * niff_read_opts it was read with, a check result with its niff_check_opts,
 * a pose or compiled envelope with its own options. An options struct nested
 * in another (e.g. niff_view_opts.eval, niff_gltf_opts.eval) whose allocator
 * is not set (any function NULL) takes the outer struct's allocator; one that
 * is set is kept. With a custom allocator no libniff function allocates from
 * the C library (tests/test_alloc_promise.c). */
typedef struct niff_allocator {
    void *(*alloc_fn)(void *user, size_t size);
    void *(*realloc_fn)(void *user, void *ptr, size_t size);
    void (*free_fn)(void *user, void *ptr);
    void *user;
} niff_allocator;

/* ---- errors ---------------------------------------------------------- */

#define NIFF_PATH_MAX    256
#define NIFF_MESSAGE_MAX 256

/* A diagnostic: what went wrong, and where. `offset` is the byte offset in
 * the file (for a built model: where the field would be written) and is
 * meaningful when has_offset is non-zero. `path` names the field the way the
 * spec does, e.g. "EnvelopeList.envelope[0].weighted_part[2].weight_group_index[1]". */
typedef struct niff_error {
    niff_code code;
    niff_severity severity;
    int has_offset;
    uint32_t offset;
    char path[NIFF_PATH_MAX];
    char message[NIFF_MESSAGE_MAX];
} niff_error;

/* A list of diagnostics: the checker's result, a pose's warnings. At most
 * NIFF_DIAG_MAX are stored (in the order found, unless the producer says it
 * sorts them); error_num and warning_num count every diagnostic found, stored
 * or not. All-zero is an empty list; free it with niff_diag_list_free. */
#define NIFF_DIAG_MAX 4096u

typedef struct niff_diag_list {
    niff_error *diag; /* diag_num diagnostics */
    uint32_t diag_num;
    uint32_t error_num, warning_num;
    uint32_t cap_;             /* internal: diagnostics diag has room for */
    niff_allocator allocator_; /* internal: what diag was allocated with */
} niff_diag_list;

/* Frees the stored diagnostics and zeroes the list (NULL is fine). */
void niff_diag_list_free(niff_diag_list *list);

/* Stable printable code, e.g. "E0105" or "W0503". */
const char *niff_code_name(niff_code code, char buf[8]);
niff_severity niff_code_severity(niff_code code);
const char *niff_code_summary(niff_code code);

/* ---- reading --------------------------------------------------------- */

#define NIFF_DEFAULT_MAX_FILE_SIZE ((size_t)256 << 20) /* 256 MiB */
#define NIFF_DEFAULT_MAX_COUNT     ((uint32_t)1 << 24) /* elements in one array */
#define NIFF_DEFAULT_MAX_ALLOC     ((size_t)1 << 30)   /* 1 GiB for one model */

typedef struct niff_read_opts {
    size_t max_file_size;     /* 0: NIFF_DEFAULT_MAX_FILE_SIZE */
    uint32_t max_count;       /* 0: NIFF_DEFAULT_MAX_COUNT */
    size_t max_alloc;         /* 0: NIFF_DEFAULT_MAX_ALLOC */
    niff_allocator allocator; /* zero: the C library; the model keeps it for niff_free */
} niff_read_opts;

/* Parse a whole NIFF file. Returns NULL and fills *err (if err is not NULL)
 * on failure. The model does not point into `data`. */
niff_file *niff_read_memory(const void *data, size_t size, const niff_read_opts *opts,
                            niff_error *err);
niff_file *niff_read_file(const char *path, const niff_read_opts *opts, niff_error *err);

/* Free a model from niff_read_* or niff_new (NULL is fine). */
void niff_free(niff_file *file);

/* ---- writing --------------------------------------------------------- */

/* Whether niff_write_* run the checker first (docs/decisions.md, "When the
 * writer refuses a model"). By default (flags 0) a model read from a file
 * (file_header.file_size != 0) is written as it is, so every readable file
 * rewrites byte-identically whatever the checker thinks of its contents; a
 * model made with the builder (file_size 0) is refused when the checker
 * finds an error, which is reported with its own code, offset and path.
 * Warnings never refuse. */
enum {
    /* Never run the checker: write any model (e.g. to produce test damage). */
    NIFF_WRITE_NO_CHECK = 1u << 0,
    /* Always run it: refuse a model with errors even if it was read from a
     * file (e.g. one read and then edited). Not together with NO_CHECK. */
    NIFF_WRITE_CHECK = 1u << 1
};

typedef struct niff_write_opts {
    uint32_t flags;           /* NIFF_WRITE_* */
    size_t max_alloc;         /* bytes a write may request; 0: NIFF_DEFAULT_MAX_ALLOC */
    niff_allocator allocator; /* zero: the C library */
} niff_write_opts;

/* Serialise `file`, computing every size field. Writes at most `capacity`
 * bytes to `buffer` and returns the file's full size, or 0 on error. Pass
 * buffer = NULL to learn the size. */
size_t niff_write_memory(const niff_file *file, const niff_write_opts *opts, void *buffer,
                         size_t capacity, niff_error *err);

/* Write to `path` with niff_write_bytes(). Returns 0 on success, -1 on
 * error (nothing is written when the model cannot be serialised). */
int niff_write_file(const niff_file *file, const char *path, const niff_write_opts *opts,
                    niff_error *err);

/* The whole of a file, for a program on libniff that reads other files too
 * (the niff tool reads every input with it): `path`, or standard input when
 * path is NULL (called <stdin> in messages). At most max_size bytes (0:
 * NIFF_DEFAULT_MAX_FILE_SIZE); memory from `allocator` (NULL or zero: the C
 * library), freed by the caller with it. Returns the bytes and *size, or
 * NULL with *err set: NIFF_E_IO (naming the file and the system's reason),
 * NIFF_E_LIMIT_FILE_SIZE, NIFF_E_OUT_OF_MEMORY. An empty file gives a
 * non-NULL block and *size 0. */
void *niff_read_bytes(const char *path, size_t max_size, const niff_allocator *allocator,
                      size_t *size, niff_error *err);

/* Write `size` bytes to `path` the way niff_write_file() writes a model, for
 * the other files a program on libniff writes (the niff tool's OBJ, glTF, PNG):
 * - a regular file is replaced atomically: a temporary file beside it is
 *   written, flushed and renamed over it, so `path` holds either its old
 *   bytes or all the new ones, never part of them;
 * - a symlink is followed to its final target, which is the file replaced
 *   (the link stays; a dangling link gets its target created);
 * - a device or FIFO (/dev/stdout, /dev/null, a named pipe) is written
 *   directly; a directory is an error;
 * - a new file gets mode 0666 less the umask; a replaced one keeps its mode
 *   (and owner and group, where the process may set them).
 * Returns 0 on success, -1 with NIFF_E_IO (message naming `path` and the
 * system's reason) on failure. */
int niff_write_bytes(const char *path, const void *data, size_t size, niff_error *err);

/* Removes the temporary file that a niff_write_* call of this thread is
 * writing at this moment, if there is one. Async-signal-safe: for a SIGINT or
 * SIGTERM handler that then re-raises the signal, so that an interrupted
 * write leaves neither a partial target nor "PATH.tmpXXXXXX" behind (the
 * niff tool does this). */
void niff_write_remove_temp(void);

/* ---- names ------------------------------------------------------------- */

/* Spec name of a list ("EnvelopeList"), its tag, and the spec field name of
 * its FileHeader byte count ("envelope_list_num_byte"). */
const char *niff_list_name(niff_list_id id);
uint32_t niff_list_tag(niff_list_id id);
/* Elements in a list (for ColorList/VectorList: tri + vtx groups). */
uint32_t niff_list_count(const niff_file *file, niff_list_id id);

#ifdef __cplusplus
}
#endif

#endif
