/* niff check FILE [--json] [--strict]: validate a file (niff_check_memory).
 *
 * Text: one compiler-style line per diagnostic on stdout, sorted by offset,
 *   FILE:0x00b684: error E0412 PATH: message
 * then a count on stderr. --json: one array on stdout of
 *   {"severity","code","offset","path","message"} (offset null when unknown).
 * Exit 0 when there is no error (warnings allowed), 1 when there are errors
 * (with --strict also when there are warnings) or the file cannot be read,
 * 2 for a bad command line. A damaged file is a diagnostic, never a crash. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <niff/check.h>

#include "cli.h"
#include "json.h"

static const char *const check_flags[] = {"--json", "--strict", NULL};

static const cli_spec check_spec = {
    "FILE [--json] [--strict]",
    "Check FILE against the NIFF 1.0/2.0 rules: tags and sizes, list order, every\n"
    "reference and index, the Envelope System rules, weights. Prints one line per\n"
    "diagnostic (FILE:0xOFFSET: error|warning CODE PATH: message; codes in\n"
    "docs/codes.md), or a JSON array with --json.\n\n"
    "  --json    print [{\"severity\",\"code\",\"offset\",\"path\",\"message\"}, ...]\n"
    "  --strict  exit 1 on warnings too\n\n"
    "exit codes: 0 no errors, 1 errors (or warnings with --strict) or unreadable file,\n"
    "2 usage error\n",
    check_flags, 1};

/* The whole file, or NULL (message printed). */
static unsigned char *slurp(const char *path, size_t *size)
{
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        fprintf(stderr, "niff check: cannot open %s\n", path);
        return NULL;
    }
    size_t cap = 1 << 16, n = 0;
    unsigned char *buf = malloc(cap);
    while (buf) {
        if (n == cap) {
            unsigned char *b = cap <= NIFF_DEFAULT_MAX_FILE_SIZE ? realloc(buf, cap * 2) : NULL;
            if (!b) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = b;
            cap *= 2;
        }
        size_t got = fread(buf + n, 1, cap - n, fp);
        n += got;
        if (got == 0) break;
    }
    int bad = ferror(fp);
    fclose(fp);
    if (!buf || bad) {
        fprintf(stderr, "niff check: cannot read %s%s\n", path, buf ? "" : " (too large)");
        free(buf);
        return NULL;
    }
    *size = n;
    return buf;
}

static void print_json(const niff_check_result *r)
{
    json_writer w;
    json_init(&w, stdout);
    json_begin_array(&w, NULL);
    for (uint32_t i = 0; i < r->diag_num; i++) {
        const niff_error *d = &r->diag[i];
        char code[8];
        json_begin_object(&w, NULL);
        json_string(&w, "severity", d->severity == NIFF_SEVERITY_WARNING ? "warning" : "error");
        json_string(&w, "code", niff_code_name(d->code, code));
        if (d->has_offset)
            json_u32(&w, "offset", d->offset);
        else
            json_null(&w, "offset");
        json_string(&w, "path", d->path);
        json_string(&w, "message", d->message);
        json_end_object(&w);
    }
    json_end_array(&w);
    json_finish(&w);
}

int cli_check(int argc, char **argv)
{
    int flag[2];
    const char *file;
    int rc = cli_parse(argc, argv, &check_spec, flag, &file);
    if (rc == CLI_HELP_SHOWN) return CLI_OK;
    if (rc != CLI_OK) return rc;
    int json = flag[0], strict = flag[1];

    size_t size = 0;
    unsigned char *data = slurp(file, &size);
    if (!data) return CLI_INVALID;
    niff_check_result r;
    niff_check_memory(data, size, NULL, &r);
    free(data);

    if (json) {
        print_json(&r);
    } else {
        for (uint32_t i = 0; i < r.diag_num; i++) cli_print_diagnostic(stdout, file, &r.diag[i]);
        fprintf(stderr, "%s: %u error%s, %u warning%s\n", file, r.error_num,
                r.error_num == 1 ? "" : "s", r.warning_num, r.warning_num == 1 ? "" : "s");
    }
    if (r.error_num + r.warning_num > r.diag_num)
        fprintf(stderr, "niff check: only the first %u diagnostics are shown\n", r.diag_num);
    int failed = r.error_num > 0 || (strict && r.warning_num > 0);
    niff_check_result_free(&r);
    return failed ? CLI_INVALID : CLI_OK;
}
