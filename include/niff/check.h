/* niff_check: validate a model or a file against the NIFF 1.0 / 2.0 rules.
 *
 *   niff_check_result r;
 *   niff_check(file, NULL, &r);
 *   for (uint32_t i = 0; i < r.diag_num; i++)
 *       printf("0x%06x %s\n", r.diag[i].offset, r.diag[i].message);
 *   niff_check_result_free(&r);
 *
 * The checker serialises the model, reads the bytes back and runs its rules
 * on what it read, so every diagnostic carries the byte offset of the field
 * in the file the writer would produce (for niff_check_memory: in the given
 * bytes) and the field path with the spec's names. Diagnostics are errors
 * (the file breaks a rule) or warnings (a written rule that real SDK files
 * are known to break, docs/format.md §9/§10, or something suspicious).
 * Every code is listed in docs/codes.md. */
#ifndef NIFF_CHECK_H
#define NIFF_CHECK_H

#include <stddef.h>
#include <stdint.h>

#include "niff/niff.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Default tolerance of the per-vertex weight sum, in percent points. */
#define NIFF_CHECK_DEFAULT_WEIGHT_SUM_TOLERANCE 0.5f

/* At most this many diagnostics are stored; error_num and warning_num still
 * count every diagnostic found. */
#define NIFF_CHECK_MAX_DIAG NIFF_DIAG_MAX

enum {
    /* Do not report warnings (the writer's refusal check uses this). */
    NIFF_CHECK_NO_WARNINGS = 1u << 0
};

/* All-zero means the defaults. */
typedef struct niff_check_opts {
    float weight_sum_tolerance; /* percent points; 0 -> NIFF_CHECK_DEFAULT_WEIGHT_SUM_TOLERANCE */
    uint32_t flags;             /* NIFF_CHECK_* */
    niff_allocator allocator;   /* zero: the C library; the result keeps it */
} niff_check_opts;

/* The diagnostics, sorted by offset (stable). */
typedef niff_diag_list niff_check_result;

/* Check a model (read or built). Returns 0 when there is no error (warnings
 * allowed), 1 when there are errors, -1 when the checker itself ran out of
 * memory (out then holds one NIFF_E_OUT_OF_MEMORY diagnostic if it could be
 * stored). Always fills *out; free it with niff_check_result_free(). */
int niff_check(const niff_file *file, const niff_check_opts *opts, niff_check_result *out);

/* Check the bytes of a file. A read failure becomes the (only) diagnostic,
 * with the reader's code, offset and path. Same return values. */
int niff_check_memory(const void *data, size_t size, const niff_check_opts *opts,
                      niff_check_result *out);

/* The error with the lowest offset (the first in file order), or NULL when
 * there is none. */
const niff_error *niff_check_first_error(const niff_check_result *r);

/* One diagnostic as a compiler-style line, without the file name prefix and
 * newline: "0x00b684: error E0412 PATH: MESSAGE". Returns what snprintf
 * returns. */
int niff_check_format(const niff_error *d, char *buf, size_t size);

/* = niff_diag_list_free. */
void niff_check_result_free(niff_check_result *r);

#ifdef __cplusplus
}
#endif

#endif
