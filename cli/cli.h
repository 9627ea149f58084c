/* Shared pieces of the niff command-line tool. The CLI uses only the public
 * API (include/niff/); see docs/cli.md for the commands and their output.
 *
 * A command is `int cli_<name>(int argc, char **argv)`, with argv[0] the
 * command's name and argv[1..] its arguments; it returns the exit code.
 * Commands are listed once, in CLI_COMMANDS in main.c, which declares them
 * too: adding a command is one line there plus its own cli/<name>.c. */
#ifndef NIFF_CLI_H
#define NIFF_CLI_H

#include <stdio.h>

#include <niff/niff.h>

/* Exit codes (docs/cli.md). */
enum {
    CLI_OK = 0,      /* done; for a checking command: no errors */
    CLI_INVALID = 1, /* the input is not a valid NIFF file, or a file cannot be read or written */
    CLI_USAGE = 2    /* bad command line */
};

/* Is `arg` a request for help ("--help" or "-h")? */
int cli_is_help(const char *arg);

/* The command line a command accepts: exactly `positional` operands and any
 * of `flags` (a NULL-terminated list such as {"--json", NULL}) in any order;
 * "--" makes every later argument an operand. */
typedef struct cli_spec {
    const char *usage;        /* e.g. "FILE [--json]" */
    const char *description;  /* printed by --help after the usage line */
    const char *const *flags; /* accepted flags (NULL: none) */
    int positional;
} cli_spec;

#define CLI_HELP_SHOWN (-1)

/* Parses argv (argv[0] = the command). Sets flag_set[i] for each flag given
 * and fills operand[0 .. positional-1]. Returns CLI_OK, CLI_USAGE after
 * printing the problem, or CLI_HELP_SHOWN after printing the help to stdout
 * (the command then exits with CLI_OK). */
int cli_parse(int argc, char **argv, const cli_spec *spec, int *flag_set, const char **operand);

/* Prints "niff CMD: <message>" and "usage: niff CMD <usage>" to stderr and
 * returns CLI_USAGE. */
int cli_usage_error(const char *cmd, const char *usage, const char *fmt, ...)
#if defined(__GNUC__) || defined(__clang__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Prints a diagnostic the way every command does:
 *   FILE:0xOFFSET: error E0101 PATH: message     (offset as %06x)
 * "warning W...." for warnings; without a known offset "FILE: error ...";
 * without a path "... E0101: message". */
void cli_print_diagnostic(FILE *out, const char *file, const niff_error *err);

/* Reads `path`; on failure prints the diagnostic to stderr and returns NULL. */
niff_file *cli_read(const char *path);

#endif
