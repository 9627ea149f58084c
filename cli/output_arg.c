/* cli_take_output and cli_write_model (cli.h): the "-o OUT" of build, upgrade
 * and optimize, and writing their model there. */
#include <stdlib.h>
#include <string.h>

#include "cli.h"

int cli_take_output(int *argc, char **argv, const cli_spec *spec, const char **out)
{
    *out = NULL;
    int n = 1;
    for (int i = 1; i < *argc; i++) {
        const char *arg = argv[i], *v = NULL;
        if (strcmp(arg, "--") == 0) { /* operands only from here */
            while (i < *argc) argv[n++] = argv[i++];
            break;
        }
        if (strcmp(arg, "-o") == 0 || strcmp(arg, "--output") == 0) {
            if (i + 1 >= *argc)
                return cli_usage_error(argv[0], spec->usage, "%s needs a value", arg);
            v = argv[++i];
        } else if (strncmp(arg, "-o=", 3) == 0) {
            v = arg + 3;
        } else if (strncmp(arg, "--output=", 9) == 0) {
            v = arg + 9;
        } else {
            argv[n++] = argv[i];
            continue;
        }
        if (*out) return cli_usage_error(argv[0], spec->usage, "-o given twice");
        *out = v;
    }
    *argc = n;
    if (*out) return CLI_OK;
    for (int i = 1; i < n; i++)
        if (cli_is_help(argv[i])) return CLI_OK; /* cli_parse prints the help */
    return cli_usage_error(argv[0], spec->usage, "missing -o OUT");
}

int cli_write_model(const char *cmd, const char *name, const niff_file *f, const char *out,
                    int no_check, size_t *written)
{
    niff_write_opts wo = {.flags = no_check ? NIFF_WRITE_NO_CHECK : NIFF_WRITE_CHECK};
    niff_error err;
    memset(&err, 0, sizeof err);
    *written = 0;
    size_t n = niff_write_memory(f, &wo, NULL, 0, &err);
    void *bytes = n ? malloc(n) : NULL;
    int rc = CLI_INVALID;
    if (n && !bytes) {
        cli_report(name, NIFF_E_OUT_OF_MEMORY, "out of memory");
    } else if (n && niff_write_memory(f, &wo, bytes, n, &err) == n) {
        rc = cli_write(out, bytes, n);
        if (rc == CLI_OK) *written = n;
    } else {
        cli_print_diagnostic(stderr, name, &err);
        if (err.code >= NIFF_E_WRITE_REFUSED && err.code < NIFF_E_IMPORT_SOURCE)
            fprintf(stderr,
                    "niff %s: %s: the result has checker errors; nothing written (niff %s "
                    "--no-check writes it)\n",
                    cmd, name, cmd);
    }
    free(bytes);
    return rc;
}
