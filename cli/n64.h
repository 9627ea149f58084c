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
