/* niff check FILE... [--json] [--strict] [--max-issues N]: validate files
 * (niff_check_memory), as Khronos glTF-Validator reports glTF files.
 *
 * Text, per FILE: one compiler-style line per shown diagnostic on stdout,
 * in file order,
 *   FILE:0x00b684: error E0412 PATH: message
 * then "FILE: N errors, M warnings, K not shown" on stderr. --json: one
 * object per FILE, each on its own line (JSON Lines),
 *   {"file","errors","warnings","truncated","issues":[{"severity","code",
 *    "offset","path","message"}]}   (offset null when unknown).
 * A file that cannot be read is a diagnostic like any other (E0205 with the
 * system's reason, E0201, ...), in both forms. At most --max-issues
 * diagnostics are shown per file (default 100, 0 = all), errors before
 * warnings. Exit 0 when no file has an error (warnings allowed), 1 when one
 * has (with --strict: or a warning), 2 for a bad command line. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <niff/check.h>

#include "cli.h"
#include "json.h"
#include "n64.h"

#define CHECK_DEFAULT_MAX_ISSUES 100u

static const char *const check_flags[] = {"--json", "--strict", NULL};

static const cli_spec check_spec = {
    "FILE... [--json] [--strict] [--max-issues N] [--target n64[:scale=S,cache=N,budget=P]]",
    "Check each FILE against the NIFF 1.0/2.0 rules: tags and sizes, list order,\n"
    "every reference and index, the Envelope System rules, weights. Prints one\n"
    "line per diagnostic (FILE:0xOFFSET: error|warning CODE PATH: message; codes\n"
    "in docs/codes.md), then per file \"FILE: N errors, M warnings, K not shown\"\n"
    "on stderr. A file that cannot be read is reported the same way; a damaged\n"
    "file: the reader's error, then the errors of the other lists, each read from\n"
    "where the FileHeader's sizes put it, and W1004 saying how far it got.\n\n"
    "  --json          one JSON object per file and line: {\"file\",\"errors\",\n"
    "                  \"warnings\",\"truncated\",\"issues\":[{\"severity\",\"code\",\n"
    "                  \"offset\",\"path\",\"message\"}, ...]}\n"
    "  --strict        exit 1 on warnings too\n"
    "  --max-issues N  show at most N diagnostics per file, errors first\n"
    "                  (default 100; 0 shows all)\n"
    "  --target n64[:scale=S,cache=N,budget=P]\n"
    "                  also what niff2nvf and the N64 refuse (codes 08xx,\n"
    "                  docs/n64.md) at niff2nvf's scale S (default 20) with an\n"
    "                  N-entry vertex buffer (default 32), warning past P% of\n"
    "                  4 MB RDRAM (default 50); notes with the budget figures\n"
    "                  on stderr, and in --json an \"n64\" object per file\n\n"
    "exit codes: 0 no errors, 1 errors (or warnings with --strict) in some FILE,\n"
    "2 usage error\n",
    check_flags, 1};

/* What one file gave: the checker's result, or one diagnostic of its own
 * when the file cannot be read at all. */
typedef struct file_report {
    niff_check_result r;
    uint8_t *shown;     /* per stored diagnostic: is it shown */
    uint32_t shown_num; /* how many are */
    uint32_t not_shown; /* every counted diagnostic that is not */
    int has_budget;     /* --target n64, and the file reads */
    niff_n64_budget budget;
} file_report;

/* Mark what --max-issues lets through: errors first, then warnings, each
 * in file order (the result is sorted by offset). */
static int select_shown(file_report *fr, uint32_t max)
{
    const niff_check_result *r = &fr->r;
    fr->shown = r->diag_num ? calloc(r->diag_num, 1) : NULL;
    if (r->diag_num && !fr->shown) return -1;
    uint32_t left = max ? max : UINT32_MAX;
    for (int pass = 0; pass < 2; pass++)
        for (uint32_t i = 0; i < r->diag_num && left; i++) {
            int warning = r->diag[i].severity == NIFF_SEVERITY_WARNING;
            if (warning != pass) continue;
            fr->shown[i] = 1;
            fr->shown_num++;
            left--;
        }
    fr->not_shown = r->error_num + r->warning_num - fr->shown_num;
    return 0;
}

/* Check the bytes of one file. */
static int check_data(const void *data, size_t size, uint32_t max, const niff_check_opts *opts,
                      file_report *fr)
{
    memset(fr, 0, sizeof *fr);
    niff_check_memory(data, size, opts, &fr->r);
    niff_file *f =
        opts->target == NIFF_TARGET_N64 ? niff_read_memory(data, size, NULL, NULL) : NULL;
    if (f && niff_n64_budget_of(f, &opts->n64, NULL, &fr->budget, NULL) == 0) fr->has_budget = 1;
    niff_free(f);
    return select_shown(fr, max);
}

/* Check one file. A file that does not load becomes a result with its one
 * diagnostic (counted as an error), so every file is reported alike. */
static int check_one(const char *path, uint32_t max, const niff_check_opts *opts, file_report *fr)
{
    niff_error err;
    size_t size = 0;
    void *data = cli_load(path, &size, &err);
    if (data) {
        int rc = check_data(data, size, max, opts, fr);
        free(data);
        return rc;
    }
    memset(fr, 0, sizeof *fr);
    fr->r.diag = malloc(sizeof *fr->r.diag);
    if (!fr->r.diag) return -1;
    fr->r.diag[0] = err;
    fr->r.diag_num = 1;
    fr->r.error_num = 1;
    return select_shown(fr, max);
}

static void print_text(const char *name, const file_report *fr)
{
    const niff_check_result *r = &fr->r;
    for (uint32_t i = 0; i < r->diag_num; i++)
        if (fr->shown[i]) cli_print_diagnostic(stdout, name, &r->diag[i]);
    /* the summary after the diagnostics it sums up, even though it goes to stderr */
    fflush(stdout);
    if (fr->has_budget) cli_n64_print(stderr, name, &fr->budget);
    fprintf(stderr, "%s: %u error%s, %u warning%s, %u not shown\n", name, r->error_num,
            r->error_num == 1 ? "" : "s", r->warning_num, r->warning_num == 1 ? "" : "s",
            fr->not_shown);
}

static void print_json(FILE *out, const char *name, const file_report *fr)
{
    const niff_check_result *r = &fr->r;
    json_writer w;
    json_init(&w, out);
    json_begin_object(&w, NULL);
    json_string(&w, "file", name);
    json_u32(&w, "errors", r->error_num);
    json_u32(&w, "warnings", r->warning_num);
    json_bool(&w, "truncated", fr->not_shown > 0);
    json_begin_array(&w, "issues");
    for (uint32_t i = 0; i < r->diag_num; i++) {
        if (!fr->shown[i]) continue;
        const niff_error *d = &r->diag[i];
        json_begin_object(&w, NULL);
        json_string(&w, "severity", d->severity == NIFF_SEVERITY_WARNING ? "warning" : "error");
        json_diagnostic(&w, d);
        json_end_object(&w);
    }
    json_end_array(&w);
    if (fr->has_budget) cli_n64_json(&w, &fr->budget);
    json_end_object(&w);
    json_finish(&w);
}

/* Takes --max-issues N (or --max-issues=N) out of argv, which cli_parse_n
 * then reads as usual. Returns CLI_OK or CLI_USAGE (printed). */
static int take_max_issues(int *argc, char **argv, uint32_t *max)
{
    int out = 1;
    *max = CHECK_DEFAULT_MAX_ISSUES;
    for (int a = 1; a < *argc; a++) {
        const char *arg = argv[a], *value = NULL;
        if (strcmp(arg, "--") == 0) {
            while (a < *argc) argv[out++] = argv[a++];
            break;
        }
        if (strcmp(arg, "--max-issues") == 0) {
            if (a + 1 >= *argc)
                return cli_usage_error(argv[0], check_spec.usage, "--max-issues needs a number");
            value = argv[++a];
        } else if (strncmp(arg, "--max-issues=", 13) == 0) {
            value = arg + 13;
        } else {
            argv[out++] = argv[a];
            continue;
        }
        char *end;
        errno = 0;
        unsigned long n = strtoul(value, &end, 10);
        if (!*value || *end || value[0] == '-' || errno || n > UINT32_MAX)
            return cli_usage_error(argv[0], check_spec.usage,
                                   "--max-issues wants a count (0 = all), not '%s'", value);
        *max = (uint32_t)n;
    }
    *argc = out;
    return CLI_OK;
}

int cli_check_json(FILE *out, const char *name, const void *data, size_t size)
{
    file_report fr;
    niff_check_opts opts = {0};
    int rc = check_data(data, size, CHECK_DEFAULT_MAX_ISSUES, &opts, &fr);
    if (rc == 0) print_json(out, name, &fr); /* what check --json prints for the file */
    free(fr.shown);
    niff_diag_list_free(&fr.r);
    return rc == 0 ? CLI_OK : CLI_INVALID;
}

int cli_check(int argc, char **argv)
{
    uint32_t max;
    int rc = take_max_issues(&argc, argv, &max);
    if (rc != CLI_OK) return rc;
    niff_check_opts opts = {0};
    int target;
    rc = cli_take_target(&argc, argv, check_spec.usage, &target, &opts.n64);
    if (rc != CLI_OK) return rc;
    if (target) opts.target = NIFF_TARGET_N64;
    int flag[2], n;
    const char **path = malloc((size_t)(argc > 0 ? argc : 1) * sizeof *path);
    if (!path) {
        cli_report("niff check", NIFF_E_OUT_OF_MEMORY, "out of memory");
        return CLI_INVALID;
    }
    rc = cli_parse_n(argc, argv, &check_spec, flag, path, &n);
    if (rc != CLI_OK) {
        free(path);
        return rc == CLI_HELP_SHOWN ? CLI_OK : rc;
    }
    int json = flag[0], strict = flag[1], failed = 0;
    for (int i = 0; i < n; i++) {
        const char *name = cli_input_name(path[i]);
        file_report fr;
        if (check_one(path[i], max, &opts, &fr) != 0) {
            cli_report(name, NIFF_E_OUT_OF_MEMORY, "out of memory");
            failed = 1;
        } else {
            if (json)
                print_json(stdout, name, &fr);
            else
                print_text(name, &fr);
            if (fr.r.error_num > 0 || (strict && fr.r.warning_num > 0)) failed = 1;
        }
        free(fr.shown);
        niff_diag_list_free(&fr.r);
        niff_n64_budget_free(&fr.budget);
    }
    free(path);
    if (fflush(stdout) != 0) failed = 1;
    return failed ? CLI_INVALID : CLI_OK;
}
