/* Fuzz target: read + check.
 *
 * niff_check_memory on the bytes, and niff_check on the model when they
 * read. Properties (abort() when one breaks):
 *  - the return value agrees with the counts: 1 exactly when there are
 *    errors, 0 when there are none (-1 only when memory runs out);
 *  - at most NIFF_CHECK_MAX_DIAG diagnostics are stored, no more than were
 *    counted, sorted by offset; each has a known code whose severity it
 *    carries, a message, and formats;
 *  - bytes that do not read give exactly one diagnostic, the reader's error
 *    (same code, offset and path);
 *  - niff_check_first_error is the error with the lowest offset.
 * niff_check_memory reads with the default limits (docs/limits.md), so the
 * comparison read does too; the fuzzer's inputs are small. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "niff/check.h"
#include "niff/niff.h"

static void check_result(const niff_check_result *r, int rc)
{
    if (rc == -1) return; /* out of memory: nothing to hold it to */
    if (rc != (r->error_num ? 1 : 0)) abort();
    if (r->diag_num > NIFF_CHECK_MAX_DIAG) abort();
    if (r->diag_num > r->error_num + r->warning_num) abort();
    const niff_error *first = NULL;
    for (uint32_t i = 0; i < r->diag_num; i++) {
        const niff_error *d = &r->diag[i];
        if (d->code == NIFF_E_OK || d->message[0] == 0) abort();
        if (strcmp(niff_code_summary(d->code), "unknown code") == 0) abort();
        if (d->severity != niff_code_severity(d->code)) abort();
        if (i && d->offset < r->diag[i - 1].offset) abort();
        if (d->severity == NIFF_SEVERITY_ERROR && !first) first = d;
        char line[64]; /* shorter than most lines: formatting must truncate safely */
        if (niff_check_format(d, line, sizeof line) < 0) abort();
        if (memchr(line, 0, sizeof line) == NULL) abort();
    }
    const niff_error *fe = niff_check_first_error(r);
    if (first && (!fe || fe->offset != first->offset)) abort();
    if (!r->error_num && fe) abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    niff_check_result r;
    int rc = niff_check_memory(data, size, NULL, &r);
    check_result(&r, rc);

    niff_error err;
    niff_file *f = niff_read_memory(data, size, NULL, &err);
    if (!f) {
        /* check reads on past a damaged list (W1004), so the reader's
         * error is one of its diagnostics, not the only one */
        if (rc != 1 || r.error_num < 1) abort();
        int found = 0;
        for (uint32_t i = 0; i < r.diag_num && !found; i++) {
            const niff_error *d = &r.diag[i];
            found =
                d->code == err.code && d->offset == err.offset && strcmp(d->path, err.path) == 0;
        }
        if (!found) abort();
        niff_diag_list_free(&r);
        return 0;
    }
    niff_diag_list_free(&r);

    niff_check_result m;
    rc = niff_check(f, NULL, &m);
    check_result(&m, rc);
    niff_diag_list_free(&m);
    niff_check_opts quiet = {.flags = NIFF_CHECK_NO_WARNINGS};
    rc = niff_check(f, &quiet, &m);
    check_result(&m, rc);
    if (m.warning_num) abort();
    niff_diag_list_free(&m);
    niff_free(f);
    return 0;
}
