/* Inputs and outputs of the commands: "-" is standard input or standard
 * output; files are read whole and written with niff_write_bytes(). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

int cli_is_stdio(const char *path)
{
    return strcmp(path, "-") == 0;
}

const char *cli_input_name(const char *path)
{
    return cli_is_stdio(path) ? "<stdin>" : path;
}

const char *cli_output_name(const char *path)
{
    return cli_is_stdio(path) ? "<stdout>" : path;
}

/* Fills *err as the library does for an error without offset or path. */
static void set_error(niff_error *err, niff_code code, const char *fmt, ...)
#if defined(__GNUC__) || defined(__clang__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static void set_error(niff_error *err, niff_code code, const char *fmt, ...)
{
    va_list ap;
    memset(err, 0, sizeof *err);
    err->code = code;
    err->severity = niff_code_severity(code);
    va_start(ap, fmt);
    vsnprintf(err->message, sizeof err->message, fmt, ap);
    va_end(ap);
}

void *cli_load(const char *path, size_t *size, niff_error *err)
{
    return niff_read_bytes(cli_is_stdio(path) ? NULL : path, NIFF_DEFAULT_MAX_FILE_SIZE, NULL, size,
                           err);
}

niff_file *cli_read_err(const char *path, niff_error *err, void **bytes, size_t *size)
{
    size_t n = 0;
    niff_file *f = NULL;
    void *data = cli_load(path, &n, err);
    if (data) f = niff_read_memory(data, n, NULL, err);
    if (!f) cli_print_diagnostic(stderr, cli_input_name(path), err);
    if (size) *size = n;
    if (f && bytes)
        *bytes = data;
    else
        free(data);
    return f;
}

niff_file *cli_read(const char *path)
{
    niff_error err;
    return cli_read_err(path, &err, NULL, NULL);
}

/* cli_write has said that standard output failed (cli_finish then need not) */
static int stdout_reported;

int cli_write(const char *path, const void *data, size_t size)
{
    niff_error err;
    memset(&err, 0, sizeof err);
    if (cli_is_stdio(path)) {
        if ((size && fwrite(data, 1, size, stdout) != size) || fflush(stdout) != 0) {
            set_error(&err, NIFF_E_IO, "cannot write %s: %s", cli_output_name(path),
                      strerror(errno));
            cli_print_diagnostic(stderr, cli_output_name(path), &err);
            stdout_reported = 1;
            return CLI_INVALID;
        }
        return CLI_OK;
    }
    if (niff_write_bytes(path, data, size, &err) != 0) {
        cli_print_diagnostic(stderr, path, &err);
        return CLI_INVALID;
    }
    return CLI_OK;
}

static void out_of_memory(const char *path)
{
    cli_report(cli_output_name(path), NIFF_E_OUT_OF_MEMORY, "out of memory");
}

FILE *cli_output_open(cli_output *o, const char *path)
{
    memset(o, 0, sizeof *o);
    o->path = path;
    o->fp = open_memstream(&o->data, &o->size);
    if (!o->fp) out_of_memory(path);
    return o->fp;
}

int cli_output_close(cli_output *o, int keep)
{
    int rc = CLI_INVALID;
    if (!o->fp) return rc;
    int bad = ferror(o->fp) != 0;
    if (fclose(o->fp) != 0) bad = 1;
    o->fp = NULL;
    if (bad && keep) out_of_memory(o->path);
    if (!bad && keep) rc = cli_write(o->path, o->data, o->size);
    free(o->data);
    o->data = NULL;
    o->size = 0;
    return rc;
}

/* ---- the process as a whole ------------------------------------------------ */

static void on_fatal_signal(int sig)
{
    niff_write_remove_temp();
    signal(sig, SIG_DFL);
    raise(sig);
}

void cli_guard_signals(void)
{
    static const int sigs[] = {SIGINT, SIGTERM, SIGHUP, SIGXFSZ};
    for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++) {
        struct sigaction sa, old;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_fatal_signal;
        sigemptyset(&sa.sa_mask);
        /* a signal ignored when niff started (nohup, a background job) stays ignored */
        if (sigaction(sigs[i], NULL, &old) == 0 && old.sa_handler != SIG_IGN)
            sigaction(sigs[i], &sa, NULL);
    }
}

int cli_finish(int rc)
{
    /* errno is known only when this flush fails; an earlier automatic flush that
     * failed left only the stream's error flag */
    int bad = 0, e = 0;
    errno = 0;
    if (fflush(stdout) != 0) bad = 1, e = errno;
    if (ferror(stdout)) bad = 1;
    if (fclose(stdout) != 0 && !bad) bad = 1, e = errno;
    if (!bad) return rc;
    if (!stdout_reported && e)
        cli_report("<stdout>", NIFF_E_IO, "cannot write <stdout>: %s", strerror(e));
    else if (!stdout_reported)
        cli_report("<stdout>", NIFF_E_IO, "cannot write <stdout>: the output is incomplete");
    return rc == CLI_OK ? CLI_INVALID : rc;
}
