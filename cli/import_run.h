/* niff import's child process (cli/import_run.c). */
#ifndef NIFF_CLI_IMPORT_RUN_H
#define NIFF_CLI_IMPORT_RUN_H

/* Runs niff-import (the import command built with Assimp) with argv[1..] as
 * its arguments, standard input, output and error shared, and waits for it:
 * at most `time_limit` seconds (0: no limit), after which it is stopped
 * (SIGTERM, then SIGKILL). SIGINT, SIGTERM and SIGHUP that niff gets are
 * passed on, and then end niff as well. Returns the child's exit code; a
 * child that a signal ended (Assimp crashed) or that ran out of time is
 * CLI_INVALID after a diagnostic naming `model_name`. */
int cli_import_run(int argc, char **argv, const char *model_name, double time_limit);

#endif
