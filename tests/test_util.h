/* Helpers shared by the test programs: reading a whole file, the program's
 * scratch directory, running the niff CLI with its output captured, and a
 * JSON syntax checker for what the CLI prints.
 * Header-only, every function static inline, so a program that uses only
 * some of them gets no unused-function warning.
 *
 * mkdtemp and the wait macros are POSIX, which a strict C11 build declares
 * only on request: a program that includes this header starts with
 * #define _POSIX_C_SOURCE 200809L, before its first #include. */
#ifndef NIFF_TEST_UTIL_H
#define NIFF_TEST_UTIL_H

#if !defined(_POSIX_C_SOURCE) || _POSIX_C_SOURCE < 200809L
#error "#define _POSIX_C_SOURCE 200809L before the first #include"
#endif

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "test.h"

/* ------------------------------------------------------------ file contents */

/* The bytes of the file at path, followed by a '\0' (not counted in *size) so
 * that text can go to strstr. NULL if it cannot be opened or read. *size, when
 * size is not NULL, gets the byte count (0 on failure). Reads in chunks, with
 * no fseek/ftell, so a file of any kind and size works. */
static inline void *read_file(const char *path, size_t *size)
{
    FILE *fp = fopen(path, "rb");
    size_t cap = 4096, n = 0;
    char *data = fp ? malloc(cap + 1) : NULL;
    while (data) {
        n += fread(data + n, 1, cap - n, fp);
        if (n < cap) break; /* end of file, or an error (ferror below) */
        char *p = realloc(data, 2 * cap + 1);
        if (!p) {
            free(data);
            data = NULL;
            break;
        }
        data = p;
        cap *= 2;
    }
    if (data && ferror(fp)) {
        free(data);
        data = NULL;
    }
    if (data) data[n] = '\0';
    if (fp) fclose(fp);
    if (size) *size = data ? n : 0;
    return data;
}

typedef struct test_buf {
    char *data; /* '\0'-terminated; NULL if the file could not be read */
    size_t size;
} test_buf;

static inline test_buf slurp(const char *path)
{
    test_buf b;
    b.data = read_file(path, &b.size);
    return b;
}

/* fn(path, name) for every .nif / .niff file of ../shared/real, then of
 * examples/; returns how many came from ../shared/real (a test skips with
 * SKIP_SHARED when that is too few). */
#if defined(NIFF_SHARED_DIR) && defined(NIFF_SOURCE_DIR)
static inline int each_niff_file(void (*fn)(const char *path, const char *name))
{
    int files = 0;
    const char *dirs[] = {NIFF_SHARED_DIR "/real", NIFF_SOURCE_DIR "/examples"};
    for (int k = 0; k < 2; k++) {
        DIR *d = opendir(dirs[k]);
        if (!d) continue;
        for (struct dirent *e; (e = readdir(d)) != NULL;) {
            if (!strstr(e->d_name, ".nif")) continue;
            char path[1024];
            snprintf(path, sizeof path, "%s/%s", dirs[k], e->d_name);
            fn(path, e->d_name);
            files += k == 0;
        }
        closedir(d);
    }
    return files;
}
#endif

/* -------------------------------------------------------- scratch directory */

/* The program's scratch directory, made by make_tmpdir() in main(). */
static char tmpdir[256];

/* Makes tmpdir: $TMPDIR/PREFIX_XXXXXX, or /tmp/PREFIX_XXXXXX without TMPDIR.
 * -1 (after perror) on failure. */
static inline int make_tmpdir(const char *prefix)
{
    const char *base = getenv("TMPDIR");
    snprintf(tmpdir, sizeof tmpdir, "%s/%s_XXXXXX", base && *base ? base : "/tmp", prefix);
    if (!mkdtemp(tmpdir)) {
        perror("mkdtemp");
        tmpdir[0] = '\0';
        return -1;
    }
    return 0;
}

/* out = tmpdir/name. */
static inline void tmp_path(char *out, size_t size, const char *name)
{
    snprintf(out, size, "%s/%s", tmpdir, name);
}

/* --------------------------------------------------------------- the shell */

/* Appends a space and arg in single quotes to the shell command cmd, so the
 * shell passes arg through as one word whatever it holds: inside single quotes
 * only ' itself is special, and it becomes '\'' (close, escaped ', reopen). */
static inline void append_quoted(char *cmd, size_t cap, const char *arg)
{
    size_t n = strlen(cmd);
    if (n + 4 < cap) cmd[n++] = ' ', cmd[n++] = '\'';
    for (; *arg && n + 6 < cap; arg++) {
        if (*arg == '\'') {
            memcpy(cmd + n, "'\\''", 4);
            n += 4;
        } else {
            cmd[n++] = *arg;
        }
    }
    if (n + 2 < cap) cmd[n++] = '\'';
    cmd[n] = '\0';
}

/* Removes tmpdir and whatever the tests left in it. */
static inline void remove_tmpdir(void)
{
    char cmd[600] = "rm -rf";
    if (!tmpdir[0]) return;
    append_quoted(cmd, sizeof cmd, tmpdir);
    if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", tmpdir);
}

/* ----------------------------------------------------------------- the CLI */

typedef struct run_result {
    int status; /* exit code, or -1 if the program did not exit normally */
    test_buf out, err;
} run_result;

/* A NULL-terminated argument list for run_cli. */
#define ARGS(...) ((const char *const[]){__VA_ARGS__, NULL})

/* NIFF_CLI_PATH is "" when the CLI is not built: the test is skipped. */
#define NEED_CLI()                                           \
    do {                                                     \
        if (!NIFF_CLI_PATH[0]) SKIP("the CLI is not built"); \
    } while (0)

/* Runs `niff ARGS...` through the shell, stdout and stderr going to
 * tmpdir/stdout.txt and tmpdir/stderr.txt, and returns its exit status and
 * both outputs (free them with run_free).
 *
 * The command starts with NIFF_EMULATOR, unquoted as it may be a command with
 * arguments ("qemu-aarch64 -L /usr/aarch64-linux-gnu"). In a cross build the
 * test itself runs under qemu-user, but the shell that system() starts is a
 * host program, and it could not exec the target-architecture CLI on its own.
 * NIFF_EMULATOR is CMAKE_CROSSCOMPILING_EMULATOR there, and "" natively. */
static inline run_result run_cli_with(const char *const *args, const char *redirect);

static inline run_result run_cli(const char *const *args)
{
    return run_cli_with(args, "");
}

/* run_cli with `redirect` appended to the command as it is (shell syntax:
 * "< 'in.niff'", "| cat > 'out.bin'"). When it holds a '>', it decides where
 * stdout goes and tmpdir/stdout.txt is what it leaves there (it may name
 * that file). stdout.txt is removed first, so a command that writes nothing
 * leaves it empty or absent. */
static inline run_result run_cli_with(const char *const *args, const char *redirect)
{
    char cmd[8192], out[512], err[512];
    run_result r;
    memset(&r, 0, sizeof r);
    tmp_path(out, sizeof out, "stdout.txt");
    tmp_path(err, sizeof err, "stderr.txt");
    remove(out);
    snprintf(cmd, sizeof cmd, "%s", NIFF_EMULATOR);
    append_quoted(cmd, sizeof cmd, NIFF_CLI_PATH);
    for (; *args; args++) append_quoted(cmd, sizeof cmd, *args);
    strncat(cmd, " 2>", sizeof cmd - strlen(cmd) - 1);
    append_quoted(cmd, sizeof cmd, err);
    strncat(cmd, " ", sizeof cmd - strlen(cmd) - 1);
    strncat(cmd, redirect, sizeof cmd - strlen(cmd) - 1);
    if (!strchr(redirect, '>')) {
        strncat(cmd, " >", sizeof cmd - strlen(cmd) - 1);
        append_quoted(cmd, sizeof cmd, out);
    }
    int rc = system(cmd);
    r.status = rc != -1 && WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
}

static inline void run_free(run_result *r)
{
    free(r->out.data);
    free(r->err.data);
    memset(r, 0, sizeof *r);
}

/* -------------------------------------------------------------------- JSON */

/* A small JSON syntax checker (RFC 8259): json_valid(s) is 1 when s is one
 * JSON value and nothing but white space after it. */

static inline const char *json_ws(const char *p)
{
    while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') p++;
    return p;
}

static inline const char *json_value(const char *p, int depth);

static inline const char *json_string_end(const char *p)
{
    if (*p++ != '"') return NULL;
    for (; *p != '"'; p++) {
        if ((unsigned char)*p < 0x20) return NULL;
        if (*p == '\\') {
            p++;
            if (*p == 'u') {
                for (int i = 1; i <= 4; i++)
                    if (!strchr("0123456789abcdefABCDEF", p[i]) || !p[i]) return NULL;
                p += 4;
            } else if (!*p || !strchr("\"\\/bfnrt", *p)) {
                return NULL;
            }
        }
    }
    return p + 1;
}

static inline const char *json_number_end(const char *p)
{
    const char *start;
    if (*p == '-') p++;
    if (*p == '0')
        p++;
    else if (*p >= '1' && *p <= '9')
        while (*p >= '0' && *p <= '9') p++;
    else
        return NULL;
    if (*p == '.') {
        start = ++p;
        while (*p >= '0' && *p <= '9') p++;
        if (p == start) return NULL;
    }
    if (*p == 'e' || *p == 'E') {
        p++;
        if (*p == '+' || *p == '-') p++;
        start = p;
        while (*p >= '0' && *p <= '9') p++;
        if (p == start) return NULL;
    }
    return p;
}

static inline const char *json_container(const char *p, int depth, char close, int keyed)
{
    p = json_ws(p + 1);
    if (*p == close) return p + 1;
    for (;;) {
        if (keyed) {
            p = json_string_end(json_ws(p));
            if (!p) return NULL;
            p = json_ws(p);
            if (*p++ != ':') return NULL;
        }
        p = json_value(p, depth + 1);
        if (!p) return NULL;
        p = json_ws(p);
        if (*p == close) return p + 1;
        if (*p++ != ',') return NULL;
    }
}

static inline const char *json_value(const char *p, int depth)
{
    p = json_ws(p);
    if (depth > 100) return NULL;
    switch (*p) {
    case '{': return json_container(p, depth, '}', 1);
    case '[': return json_container(p, depth, ']', 0);
    case '"': return json_string_end(p);
    case 't': return strncmp(p, "true", 4) == 0 ? p + 4 : NULL;
    case 'f': return strncmp(p, "false", 5) == 0 ? p + 5 : NULL;
    case 'n': return strncmp(p, "null", 4) == 0 ? p + 4 : NULL;
    default: return json_number_end(p);
    }
}

static inline int json_valid(const char *s)
{
    const char *p = s ? json_value(s, 0) : NULL;
    return p && *json_ws(p) == '\0';
}

#endif
