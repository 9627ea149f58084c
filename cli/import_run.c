/* niff import, the niff side: Assimp never runs in this process. The import
 * itself is niff-import (the same CLI sources with the Assimp front end,
 * CMakeLists.txt), run as a child, so that
 *  - niff's other commands never load libassimp (start-up cost, issue 22);
 *  - a crash inside Assimp (a double free on a damaged FBX, an abort on a
 *    truncated binary .x) ends the child, and niff reports it as an error;
 *  - a read that never ends (an .off whose counts promise 10^9 faces) is
 *    stopped after --time-limit seconds.
 * The child shares standard input, output and error, and writes OUT itself
 * (atomically, through niff_write_bytes); a child stopped by a signal removes
 * its temporary file (cli_guard_signals), and one that was not writing has
 * none. docs/decisions.md, "Assimp in a child process". */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "import_run.h"

#ifdef NIFF_IMPORT_HELPER

#ifndef NIFF_IMPORT_HELPER_REL
#define NIFF_IMPORT_HELPER_REL "../libexec/niff"
#endif

/* Seconds between the SIGTERM of a stopped child and its SIGKILL. */
#define STOP_GRACE 2.0

static int executable(const char *path)
{
    return access(path, X_OK) == 0;
}

/* Where niff-import is: beside this niff (the build tree), else where the
 * install puts it relative to bin/ (LIBEXECDIR/niff), else its configured
 * install path. 0 when none is there. */
static int find_helper(char *out, size_t size)
{
    char self[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n > 0) {
        self[n] = '\0';
        char *slash = strrchr(self, '/');
        if (slash) {
            *slash = '\0';
            snprintf(out, size, "%s/%s", self, NIFF_IMPORT_HELPER);
            if (executable(out)) return 1;
            snprintf(out, size, "%s/%s/%s", self, NIFF_IMPORT_HELPER_REL, NIFF_IMPORT_HELPER);
            if (executable(out)) return 1;
        }
    }
#ifdef NIFF_IMPORT_HELPER_FULL
    snprintf(out, size, "%s", NIFF_IMPORT_HELPER_FULL);
    if (executable(out)) return 1;
#endif
    return 0;
}

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

/* Waits for a signal of `set` until the monotonic time `deadline` (0:
 * forever). Returns the signal, or 0 when the time is up. */
static int wait_signal(const sigset_t *set, double deadline)
{
    for (;;) {
        int sig;
        if (deadline <= 0) {
            if (sigwait(set, &sig) == 0) return sig;
            continue;
        }
        double left = deadline - now();
        if (left <= 0) return 0;
        struct timespec ts;
        ts.tv_sec = (time_t)left;
        ts.tv_nsec = (long)((left - (double)ts.tv_sec) * 1e9);
        sig = sigtimedwait(set, NULL, &ts);
        if (sig > 0) return sig;
        if (errno == EAGAIN) return 0;
        /* EINTR: again */
    }
}

/* Has the child ended? Then *status is its wait status. */
static int reaped(pid_t pid, int *status)
{
    pid_t r;
    do r = waitpid(pid, status, WNOHANG);
    while (r < 0 && errno == EINTR);
    return r == pid;
}

int cli_import_run(int argc, char **argv, const char *model_name, double time_limit)
{
    char helper[PATH_MAX + 64];
    if (!find_helper(helper, sizeof helper)) {
        cli_report(model_name, NIFF_E_IMPORT_SOURCE,
                   "cannot find %s, the program that reads models with Assimp (it belongs "
                   "beside niff, or in %s relative to it)",
                   NIFF_IMPORT_HELPER, NIFF_IMPORT_HELPER_REL);
        return CLI_INVALID;
    }
    char **args = malloc(((size_t)argc + 1) * sizeof *args);
    if (!args) {
        cli_report(model_name, NIFF_E_OUT_OF_MEMORY, "out of memory");
        return CLI_INVALID;
    }
    args[0] = helper;
    for (int i = 1; i < argc; i++) args[i] = argv[i];
    args[argc] = NULL;

    /* The signals are taken with sigtimedwait, so they are blocked here from
     * before the fork; the child unblocks them before exec. */
    sigset_t set, old;
    sigemptyset(&set);
    sigaddset(&set, SIGCHLD);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    sigprocmask(SIG_BLOCK, &set, &old);
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid == 0) {
        sigprocmask(SIG_SETMASK, &old, NULL);
        execv(helper, args);
        const char *msg = "niff import: cannot run niff-import\n";
        if (write(2, msg, strlen(msg)) < 0) _exit(127);
        _exit(127);
    }
    free(args);
    if (pid < 0) {
        int e = errno;
        sigprocmask(SIG_SETMASK, &old, NULL);
        cli_report(model_name, NIFF_E_IO, "cannot start %s: %s", helper, strerror(e));
        return CLI_INVALID;
    }

    int status = 0, passed_on = 0, timed_out = 0, killed = 0;
    double deadline = time_limit > 0 ? now() + time_limit : 0;
    while (!reaped(pid, &status)) {
        int sig = wait_signal(&set, deadline);
        if (sig == SIGCHLD) continue;
        if (sig > 0) { /* passed on; the child's handler removes its temporary file */
            passed_on = sig;
            kill(pid, sig);
            deadline = now() + STOP_GRACE;
        } else if (!timed_out && !passed_on) { /* the time limit */
            timed_out = 1;
            kill(pid, SIGTERM);
            deadline = now() + STOP_GRACE;
        } else if (!killed) { /* it did not stop when asked */
            killed = 1;
            kill(pid, SIGKILL);
            deadline = 0;
        }
    }
    sigprocmask(SIG_SETMASK, &old, NULL);

    if (passed_on) { /* end as the signal would have ended niff */
        signal(passed_on, SIG_DFL);
        raise(passed_on);
        return CLI_INVALID;
    }
    if (timed_out) {
        cli_report(model_name, NIFF_E_IMPORT_SOURCE,
                   "reading and converting the model took longer than %g s (--time-limit): "
                   "stopped, nothing written",
                   time_limit);
        return CLI_INVALID;
    }
    if (WIFSIGNALED(status)) {
        int sig = WTERMSIG(status);
        cli_report(model_name, NIFF_E_IMPORT_SOURCE,
                   "the model reader (niff-import, Assimp) crashed: signal %d (%s); nothing "
                   "written",
                   sig, strsignal(sig));
        return CLI_INVALID;
    }
    if (!WIFEXITED(status)) return CLI_INVALID;
    int code = WEXITSTATUS(status);
    return code == 127 ? CLI_INVALID : code;
}

#else

int cli_import_run(int argc, char **argv, const char *model_name, double time_limit)
{
    (void)argc;
    (void)argv;
    (void)model_name;
    (void)time_limit;
    return CLI_INVALID;
}

#endif
