/* The code table (niff/codes.h) and how errors are filled in. */
#include "util/error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

typedef struct code_info {
    niff_code code;
    niff_severity severity;
    const char *summary;
} code_info;

static const code_info codes[] = {
#define CODE_INFO_(name, num, sev, text) {NIFF_E_##name, NIFF_SEVERITY_##sev, text},
    NIFF_CODES(CODE_INFO_)
#undef CODE_INFO_
};

static const code_info *find(niff_code code)
{
    for (size_t i = 0; i < sizeof codes / sizeof codes[0]; i++)
        if (codes[i].code == code) return &codes[i];
    return NULL;
}

const char *niff_code_name(niff_code code, char buf[8])
{
    snprintf(buf, 8, "%c%04u", niff_code_severity(code) == NIFF_SEVERITY_WARNING ? 'W' : 'E',
             (unsigned)code % 10000u);
    return buf;
}

niff_severity niff_code_severity(niff_code code)
{
    const code_info *c = find(code);
    return c ? c->severity : NIFF_SEVERITY_ERROR;
}

const char *niff_code_summary(niff_code code)
{
    const code_info *c = find(code);
    return c ? c->summary : "unknown code";
}

void niffi_error_set(niff_error *err, niff_code code, int has_offset, uint32_t offset,
                     const char *path, const char *fmt, ...)
{
    if (!err) return;
    memset(err, 0, sizeof *err);
    err->code = code;
    err->severity = niff_code_severity(code);
    err->has_offset = has_offset;
    err->offset = offset;
    if (path) snprintf(err->path, sizeof err->path, "%s", path);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->message, sizeof err->message, fmt, ap);
    va_end(ap);
}

void niffi_error_clear(niff_error *err)
{
    if (err) memset(err, 0, sizeof *err);
}
