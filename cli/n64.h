/* The N64 target on the command line: `--target n64[:scale=S,cache=N,budget=P]`
 * of niff check and niff import, and the budget figures as text and JSON
 * (docs/n64.md). */
#ifndef NIFF_CLI_N64_H
#define NIFF_CLI_N64_H

#include <stdio.h>

#include <niff/check.h>

#include "json.h"

/* Takes --target SPEC (or --target=SPEC) out of argv. *given = 1 when it was
 * there, with *o filled (unnamed options 0, the defaults). Returns CLI_OK, or
 * CLI_USAGE after printing the problem (usage is the command's usage line). */
int cli_take_target(int *argc, char **argv, const char *usage, int *given, niff_n64_opts *o);

/* The figures as notes on `out`: "NAME: note: n64 ..." lines, the file's
 * totals and one line per mesh. */
void cli_n64_print(FILE *out, const char *name, const niff_n64_budget *b);

/* The figures as the value of key "n64" of the open object. */
void cli_n64_json(json_writer *w, const niff_n64_budget *b);

#endif

/* ---- niff import --target n64 ------------------------------------------------------ */
#include <niff/n64.h>

/* What --target, --scale and --texture-format asked for. */
typedef struct cli_n64_import {
    int on;                /* --target n64 given */
    niff_n64_fit_opts fit; /* its options, with the meshoptimizer order where built */
    niff_n64_fit_report report;
    niff_check_result check; /* the written file checked at the target */
    niff_n64_budget before, after;
    int have_before, have_after, checked;
} cli_n64_import;

/* Takes --target, --scale K and --texture-format F out of argv (before the
 * command's own parsing). Returns CLI_OK or CLI_USAGE (printed). */
int cli_n64_import_args(int *argc, char **argv, const char *usage, cli_n64_import *n);
/* Fits model f when --target was given: 0, or -1 after printing the error. */
int cli_n64_import_fit(cli_n64_import *n, const char *name, niff_file *f);
/* Checks the written bytes at the target (for the notes). */
void cli_n64_import_check(cli_n64_import *n, const void *data, size_t size);
/* The report: notes on stderr, or the value of "n64" in the open JSON object. */
void cli_n64_import_print(const cli_n64_import *n, const char *name);
void cli_n64_import_json(json_writer *w, const cli_n64_import *n);
void cli_n64_import_free(cli_n64_import *n);

/* meshoptimizer's triangle order (cli/n64_meshopt.c), or NULL when niff was
 * built without it. */
niff_n64_order_fn cli_n64_meshopt_order(void);
