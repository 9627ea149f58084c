/* niff: the command-line tool. main() dispatches on the first argument
 * through the command table; shared helpers for the commands live here too. */
#include <stdarg.h>
#include <string.h>

#include "cli.h"

#ifndef NIFF_VERSION_STRING
#define NIFF_VERSION_STRING "unknown"
#endif

/* X(name, one-line help): cli_<name>() in cli/<name>.c. One line per command. */
#define CLI_COMMANDS(X)                                                          \
    X(info, "version, lists (offset, size, count) and envelopes of a file")      \
    X(dump, "every field of a file, as text or JSON")                            \
    X(rewrite, "read a file and write it again (atomically)")                    \
    X(check, "check a file against the NIFF rules (compiler-style diagnostics)") \
    X(pose, "node world matrices and deformed envelopes at a time (JSON or OBJ)")

#define CLI_DECLARE_(name, help) int cli_##name(int argc, char **argv);
CLI_COMMANDS(CLI_DECLARE_)
#undef CLI_DECLARE_

typedef struct cli_command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *help;
} cli_command;

static const cli_command commands[] = {
#define CLI_ENTRY_(name, help) {#name, cli_##name, help},
    CLI_COMMANDS(CLI_ENTRY_)
#undef CLI_ENTRY_
};

#define COMMAND_NUM (sizeof commands / sizeof commands[0])

int cli_is_help(const char *arg)
{
    return strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0;
}

int cli_parse(int argc, char **argv, const cli_spec *spec, int *flag_set, const char **operand)
{
    int n = 0, options_done = 0;
    for (int i = 0; spec->flags && spec->flags[i]; i++) flag_set[i] = 0;
    for (int a = 1; a < argc; a++) {
        const char *arg = argv[a];
        if (!options_done && strcmp(arg, "--") == 0) {
            options_done = 1;
        } else if (!options_done && cli_is_help(arg)) {
            printf("usage: niff %s %s\n\n%s", argv[0], spec->usage, spec->description);
            return CLI_HELP_SHOWN;
        } else if (!options_done && arg[0] == '-' && arg[1] != '\0') {
            int i = 0;
            while (spec->flags && spec->flags[i] && strcmp(spec->flags[i], arg) != 0) i++;
            if (!spec->flags || !spec->flags[i])
                return cli_usage_error(argv[0], spec->usage, "unknown option '%s'", arg);
            flag_set[i] = 1;
        } else if (n == spec->positional) {
            return cli_usage_error(argv[0], spec->usage, "unexpected argument '%s'", arg);
        } else {
            operand[n++] = arg;
        }
    }
    if (n < spec->positional)
        return cli_usage_error(argv[0], spec->usage, "missing %s",
                               n == 0 ? "arguments" : "argument");
    return CLI_OK;
}

int cli_usage_error(const char *cmd, const char *usage, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "niff %s: ", cmd);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\nusage: niff %s %s\n", cmd, usage);
    return CLI_USAGE;
}

void cli_print_diagnostic(FILE *out, const char *file, const niff_error *err)
{
    char code[8];
    const char *severity = err->severity == NIFF_SEVERITY_WARNING ? "warning" : "error";
    if (err->has_offset)
        fprintf(out, "%s:0x%06x: ", file, (unsigned)err->offset);
    else
        fprintf(out, "%s: ", file);
    fprintf(out, "%s %s", severity, niff_code_name(err->code, code));
    if (err->path[0]) fprintf(out, " %s", err->path);
    fprintf(out, ": %s\n", err->message);
}

void cli_report(const char *file, niff_code code, const char *fmt, ...)
{
    niff_error err;
    va_list ap;
    memset(&err, 0, sizeof err);
    err.code = code;
    err.severity = niff_code_severity(code);
    va_start(ap, fmt);
    vsnprintf(err.message, sizeof err.message, fmt, ap);
    va_end(ap);
    cli_print_diagnostic(stderr, file, &err);
}

static void print_help(FILE *out)
{
    fprintf(out, "usage: niff COMMAND [ARGS]   (niff COMMAND --help for its arguments)\n"
                 "       niff --help | --version\n\n"
                 "Read, inspect and write Nintendo 64 NIFF 1.0/2.0 files.\n\ncommands:\n");
    for (size_t i = 0; i < COMMAND_NUM; i++)
        fprintf(out, "  %-10s %s\n", commands[i].name, commands[i].help);
    fprintf(out, "\nexit codes: 0 ok, 1 invalid input or I/O error, 2 usage error\n");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        print_help(stderr);
        return CLI_USAGE;
    }
    if (cli_is_help(argv[1])) {
        print_help(stdout);
        return CLI_OK;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("niff %s (libniff %s)\n", NIFF_VERSION_STRING, niff_version_string());
        return CLI_OK;
    }
    for (size_t i = 0; i < COMMAND_NUM; i++)
        if (strcmp(argv[1], commands[i].name) == 0) return commands[i].run(argc - 1, argv + 1);
    fprintf(stderr, "niff: unknown command '%s' (niff --help lists them)\n", argv[1]);
    return CLI_USAGE;
}
