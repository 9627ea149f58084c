/* niff rewrite IN OUT: read a file and write it again. */
#include <string.h>

#include "cli.h"

static const char *const rewrite_flags[] = {"--no-check", NULL};
static const cli_spec rewrite_spec = {
    "IN OUT [--no-check]",
    "Reads IN and writes the model to OUT, computing every size field. OUT is\n"
    "replaced atomically (a temporary file beside it, then a rename), so it is\n"
    "never left half-written; IN and OUT may be the same file. A file read\n"
    "without errors is written back byte for byte. --no-check writes even a\n"
    "model that the checker would refuse.\n",
    rewrite_flags, 2};

int cli_rewrite(int argc, char **argv)
{
    int no_check;
    const char *path[2];
    int rc = cli_parse(argc, argv, &rewrite_spec, &no_check, path);
    if (rc != CLI_OK) return rc == CLI_HELP_SHOWN ? CLI_OK : rc;
    niff_file *f = cli_read(path[0]);
    if (!f) return CLI_INVALID;
    niff_write_opts opts = {no_check ? NIFF_WRITE_NO_CHECK : 0u};
    niff_error err;
    memset(&err, 0, sizeof err);
    rc = niff_write_file(f, path[1], &opts, &err);
    niff_free(f);
    if (rc != 0) {
        cli_print_diagnostic(stderr, path[1], &err);
        return CLI_INVALID;
    }
    return CLI_OK;
}
