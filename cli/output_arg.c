/* cli_take_output (cli.h): the "-o OUT" of build, upgrade and optimize. */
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
