/* niff rewrite IN OUT: read a file and write it again. The write policy
 * (docs/decisions.md, "When the writer refuses a model"): a file that reads is
 * written whatever the checker thinks of its contents; the checker's errors
 * are printed as warnings on stderr, and the exit code is 0. --strict refuses
 * a file with errors instead, --no-check skips the checker. "-" is standard
 * input (IN) or standard output (OUT). */
#include <stdlib.h>
#include <string.h>

#include <niff/check.h>

#include "cli.h"

/* Checker errors printed before the summary line. */
#define REWRITE_SHOWN_MAX 10

static const char *const rewrite_flags[] = {"--no-check", "--strict", NULL};
static const cli_spec rewrite_spec = {
    "IN OUT [--no-check | --strict]",
    "Reads IN and writes the model to OUT, computing every size field. OUT is\n"
    "replaced atomically (a temporary file beside it, then a rename), so it is\n"
    "never left half-written; IN and OUT may be the same file. Every file that\n"
    "reads is written back byte for byte, whatever the checker finds in it: its\n"
    "errors are printed as warnings (at most 10, then a count; niff check IN\n"
    "lists them all) and the exit code is 0.\n\n"
    "A symlink OUT is followed to the file it names; a device or FIFO is written\n"
    "directly; \"-\" is standard input (IN) or standard output (OUT).\n\n"
    "  --strict    refuse a file the checker finds errors in (exit 1, OUT untouched)\n"
    "  --no-check  do not run the checker\n",
    rewrite_flags, 2};

/* The checker's errors in the model as read, printed as warnings. */
static void warn_findings(const char *in, const niff_file *f)
{
    niff_check_opts co = {.flags = NIFF_CHECK_NO_WARNINGS};
    niff_check_result r;
    niff_check(f, &co, &r);
    uint32_t shown = 0;
    for (uint32_t i = 0; i < r.diag_num && shown < REWRITE_SHOWN_MAX; i++) {
        if (r.diag[i].severity != NIFF_SEVERITY_ERROR) continue;
        niff_error d = r.diag[i];
        d.severity = NIFF_SEVERITY_WARNING;
        cli_print_diagnostic(stderr, in, &d);
        shown++;
    }
    if (r.error_num)
        fprintf(stderr,
                "niff rewrite: %s: the checker finds %u error%s (%u not shown); written as read\n",
                in, r.error_num, r.error_num == 1 ? "" : "s", r.error_num - shown);
    niff_diag_list_free(&r);
}

/* niff_write_file, or for "-" the same bytes to standard output. 0 on success,
 * -1 with *err filled, 1 when the failure is already reported. */
static int write_out(const niff_file *f, const char *out, const niff_write_opts *opts,
                     niff_error *err)
{
    if (!cli_is_stdio(out)) return niff_write_file(f, out, opts, err);
    /* The size, then the bytes: a refused model is refused before anything is written. */
    size_t size = niff_write_memory(f, opts, NULL, 0, err);
    if (size == 0) return -1;
    void *data = malloc(size);
    if (!data) {
        cli_report(cli_output_name(out), NIFF_E_OUT_OF_MEMORY, "out of memory");
        return 1;
    }
    int rc = -1;
    if (niff_write_memory(f, opts, data, size, err) == size)
        rc = cli_write(out, data, size) == CLI_OK ? 0 : 1;
    free(data);
    return rc;
}

int cli_rewrite(int argc, char **argv)
{
    int flag[2];
    const char *path[2];
    int rc = cli_parse(argc, argv, &rewrite_spec, flag, path);
    if (rc != CLI_OK) return rc == CLI_HELP_SHOWN ? CLI_OK : rc;
    int no_check = flag[0], strict = flag[1];
    if (no_check && strict)
        return cli_usage_error("rewrite", rewrite_spec.usage,
                               "--no-check and --strict exclude each other");
    niff_file *f = cli_read(path[0]);
    if (!f) return CLI_INVALID;
    niff_write_opts opts = {.flags = strict     ? NIFF_WRITE_CHECK
                                     : no_check ? NIFF_WRITE_NO_CHECK
                                                : 0u};
    niff_error err;
    memset(&err, 0, sizeof err);
    rc = write_out(f, path[1], &opts, &err);
    if (rc == 0 && !strict && !no_check) warn_findings(cli_input_name(path[0]), f);
    niff_free(f);
    if (rc > 0) return CLI_INVALID; /* reported */
    if (rc != 0) {
        /* a checker finding is in IN (the model rewrites as read); 02xx is OUT's */
        cli_print_diagnostic(stderr,
                             err.code >= NIFF_E_WRITE_REFUSED ? cli_input_name(path[0])
                                                              : cli_output_name(path[1]),
                             &err);
        return CLI_INVALID;
    }
    return CLI_OK;
}
