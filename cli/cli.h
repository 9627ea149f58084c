/* Shared pieces of the niff command-line tool. The CLI uses only the public
 * API (include/niff/); see docs/cli.md for the commands and their output.
 *
 * A command is `int cli_<name>(int argc, char **argv)`, with argv[0] the
 * command's name and argv[1..] its arguments; it returns the exit code.
 * Commands are listed once, in CLI_COMMANDS in main.c, which declares them
 * too: adding a command is one line there plus its own cli/<name>.c. */
#ifndef NIFF_CLI_H
#define NIFF_CLI_H

#include <stdint.h>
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

/* The command line a command accepts: exactly `positional` operands (at
 * least that many for cli_parse_n, e.g. FILE...) and any of `flags` (a
 * NULL-terminated list such as {"--json", NULL}) in any order; "--" makes
 * every later argument an operand. */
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
/* The same for a command that takes `positional` operands or more (FILE...):
 * operand has room for argc entries, and *operand_num gets how many there are. */
int cli_parse_n(int argc, char **argv, const cli_spec *spec, int *flag_set, const char **operand,
                int *operand_num);

/* For commands of the form "IN -o OUT [flags]" (build, upgrade, optimize):
 * takes "-o OUT" / "-o=OUT" / "--output OUT" out of argv (in place: *argc
 * shrinks) into *out, so that cli_parse sees the rest. Returns CLI_OK, or
 * CLI_USAGE after printing the problem (no value, given twice, or missing). */
int cli_take_output(int *argc, char **argv, const cli_spec *spec, const char **out);

/* Writes model f to the output `out` (cli_write) as niff_write_memory makes
 * it, checked first unless no_check: a checker error refuses it with the
 * error printed and a hint naming `cmd` ("upgrade"), nothing written.
 * Returns CLI_OK with *written the bytes, or CLI_INVALID (reported). */
int cli_write_model(const char *cmd, const char *name, const niff_file *f, const char *out,
                    int no_check, size_t *written);

/* Prints "niff CMD: <message>" and "usage: niff CMD <usage>" to stderr and
 * returns CLI_USAGE. */
int cli_usage_error(const char *cmd, const char *usage, const char *fmt, ...)
#if defined(__GNUC__) || defined(__clang__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* A usage error that only reading FILE can reveal (a node name, an envelope
 * index): prints "niff CMD: FILE: <message>" and the usage line to stderr and
 * returns CLI_USAGE. Nothing has been written then. */
int cli_usage_error_in(const char *cmd, const char *usage, const char *file, const char *fmt, ...)
#if defined(__GNUC__) || defined(__clang__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* Prints a diagnostic the way every command does:
 *   FILE:0xOFFSET: error E0101 PATH: message     (offset as %06x)
 * "warning W...." for warnings; without a known offset "FILE: error ...";
 * without a path "... E0101: message". */
void cli_print_diagnostic(FILE *out, const char *file, const niff_error *err);

/* Prints "FILE: error CODE: message" to stderr (a diagnostic without offset
 * or path, for problems the command itself finds, e.g. out of memory). */
void cli_report(const char *file, niff_code code, const char *fmt, ...)
#if defined(__GNUC__) || defined(__clang__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* ---- inputs and outputs (cli/io.c) ----------------------------------------
 * Every file operand may be "-": standard input for an input, standard output
 * for an output. Messages name them "<stdin>" and "<stdout>". */

/* Is `path` "-"? */
int cli_is_stdio(const char *path);
/* How messages name an input or an output operand. */
const char *cli_input_name(const char *path);
const char *cli_output_name(const char *path);

/* niff_read_bytes of the input `path` ("-": standard input; malloc'd, free them).
 * NULL with *err filled on failure: NIFF_E_IO (cannot open or read, with the
 * system's reason), NIFF_E_LIMIT_FILE_SIZE (more than
 * NIFF_DEFAULT_MAX_FILE_SIZE bytes) or NIFF_E_OUT_OF_MEMORY. */
void *cli_load(const char *path, size_t *size, niff_error *err);

/* Reads the NIFF file `path`; on failure prints the diagnostic to stderr and
 * returns NULL. cli_read_err also gives the diagnostic in *err, the file's
 * size in *size and, when bytes is not NULL, the file's bytes in *bytes
 * (malloc'd, the caller frees them; only with a model). */
niff_file *cli_read(const char *path);
niff_file *cli_read_err(const char *path, niff_error *err, void **bytes, size_t *size);

/* Writes `size` bytes to the output `path`: standard output for "-",
 * otherwise niff_write_bytes() (atomic replacement, symlinks followed,
 * devices written directly, mode kept). Returns CLI_OK, or CLI_INVALID after
 * printing the diagnostic. */
int cli_write(const char *path, const void *data, size_t size);

/* An output written in one piece when it is complete, so that a command that
 * fails half-way writes nothing, not even to standard output:
 *
 *   cli_output o;
 *   FILE *fp = cli_output_open(&o, path);
 *   if (!fp) return CLI_INVALID;
 *   fprintf(fp, ...);
 *   return cli_output_close(&o, ok);    (ok = 0: discard, write nothing)
 */
typedef struct cli_output {
    const char *path; /* as given; "-" is standard output */
    FILE *fp;         /* a memory stream */
    char *data;
    size_t size;
} cli_output;

/* Returns the stream to write to, or NULL after printing why. */
FILE *cli_output_open(cli_output *o, const char *path);
/* Closes the stream and, when `keep` is non-zero, writes what it holds with
 * cli_write(). Returns CLI_OK, or CLI_INVALID (also when keep is 0). */
int cli_output_close(cli_output *o, int keep);

/* ---- the process (cli/io.c; main() calls both) ------------------------------ */

/* SIGINT, SIGTERM, SIGHUP and SIGXFSZ (unless ignored at start) remove the temporary
 * file of a write in progress (niff_write_remove_temp), then end the process
 * as the signal would. */
void cli_guard_signals(void);
/* Flushes and closes standard output: a command's exit code `rc`, or
 * CLI_INVALID with a message when what it printed could not be written
 * (a full disk, /dev/full, a closed pipe). */
int cli_finish(int rc);

/* ---- JSON of one command that niff view embeds too -------------------------
 * Each writes what `niff COMMAND --json` prints for one file (one line). */

/* niff info FILE --json (cli/info.c). CLI_OK, or CLI_INVALID after printing why. */
int cli_info_json(FILE *out, const char *name, const niff_file *f);
/* niff check FILE --json for the bytes of FILE, default --max-issues (cli/check.c). */
int cli_check_json(FILE *out, const char *name, const void *data, size_t size);
/* niff export FILE -o OUTPUT --json: the report of export `g`, made in
 * `format` (NIFF_GLTF_GLB or NIFF_GLTF_JSON) (cli/export.c). */
struct niff_gltf;
void cli_export_json(FILE *out, const char *file, const char *output, uint32_t format,
                     const struct niff_gltf *g);

#endif
