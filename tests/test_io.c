/* Safe output writing (niff_write_bytes, which niff_write_file uses) and "-"
 * for standard input and output in the CLI.
 *
 * The writer: a new file gets 0666 less the umask, a replaced one keeps its
 * mode and is a new inode (rename), symlinks are followed to their final
 * target and stay links, FIFOs and devices are written in place, a directory
 * or a symlink loop is an error, and a write that fails half-way leaves the
 * old file as it was and no temporary file behind.
 *
 * Devices are reached through symlinks in the scratch directory (to
 * /proc/self/fd/1, /dev/full, /dev/null), never by their own names, so a
 * writer that wrongly replaced what is at the path would replace the test's
 * own link, not the machine's /dev/stdout. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <niff/niff.h>

#include "test.h"
#include "test_util.h"

#define NIFF_EXAMPLES_NO_MAIN
#include "../examples/make_examples.c"

static const char new_bytes[] = "new contents\n";
static const char old_bytes[] = "the old contents, longer than the new\n";

static void spit(const char *path, const char *s)
{
    FILE *fp = fopen(path, "wb");
    if (!fp || fputs(s, fp) < 0 || fclose(fp) != 0) TEST_FAIL_("cannot write %s", path);
}

/* The file holds exactly `want`. */
static void check_contents(const char *path, const char *want)
{
    test_buf b = slurp(path);
    if (!b.data)
        TEST_FAIL_("cannot read %s", path);
    else
        CHECK_STR(b.data, want);
    free(b.data);
}

static int starts(const char *s, const char *prefix)
{
    return s && strncmp(s, prefix, strlen(prefix)) == 0;
}

static mode_t mode_of(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? st.st_mode & 07777 : (mode_t)-1;
}

static int write_str(const char *path, const char *s, niff_error *err)
{
    memset(err, 0, sizeof *err);
    return niff_write_bytes(path, s, strlen(s), err);
}

/* Files in tmpdir/sub, "." and ".." not counted (-1 if it cannot be listed). */
static int entries_in(const char *dir)
{
    char cmd[1024] = "ls -A", out[512];
    tmp_path(out, sizeof out, "ls.txt");
    append_quoted(cmd, sizeof cmd, dir);
    strncat(cmd, " >", sizeof cmd - strlen(cmd) - 1);
    append_quoted(cmd, sizeof cmd, out);
    if (system(cmd) != 0) return -1;
    test_buf b = slurp(out);
    int n = 0;
    for (size_t i = 0; i < b.size; i++) n += b.data[i] == '\n';
    free(b.data);
    return n;
}

/* A fresh directory tmpdir/NAME. */
static void fresh_dir(char *path, size_t size, const char *name)
{
    char cmd[1024] = "rm -rf";
    tmp_path(path, size, name);
    append_quoted(cmd, sizeof cmd, path);
    if (system(cmd) != 0 || mkdir(path, 0755) != 0) TEST_FAIL_("cannot make %s", path);
}

/* ---- the library's writer --------------------------------------------------------- */

static void test_new_file_mode_follows_umask(void)
{
    static const mode_t masks[3] = {022, 077, 0};
    char dir[512], path[600];
    niff_error err;
    fresh_dir(dir, sizeof dir, "umask");
    for (int i = 0; i < 3; i++) {
        snprintf(path, sizeof path, "%s/new%d.bin", dir, i);
        mode_t old = umask(masks[i]);
        CHECK_EQ_INT(write_str(path, new_bytes, &err), 0);
        umask(old);
        CHECK_EQ_U32(mode_of(path), 0666 & ~masks[i]);
        check_contents(path, new_bytes);
    }
    CHECK_EQ_INT(entries_in(dir), 3); /* no temporary file left */
}

static void test_replaced_file_keeps_mode(void)
{
    static const mode_t modes[3] = {0600, 0751, 0444};
    char dir[512], path[600];
    niff_error err;
    fresh_dir(dir, sizeof dir, "mode");
    snprintf(path, sizeof path, "%s/file.bin", dir);
    for (int i = 0; i < 3; i++) {
        struct stat before, after;
        spit(path, old_bytes);
        CHECK_EQ_INT(chmod(path, modes[i]), 0);
        CHECK_EQ_INT(stat(path, &before), 0);
        mode_t old = umask(077); /* the umask is for new files only */
        CHECK_EQ_INT(write_str(path, new_bytes, &err), 0);
        umask(old);
        CHECK_EQ_INT(stat(path, &after), 0);
        CHECK_EQ_U32(after.st_mode & 07777, modes[i]);
        CHECK(after.st_ino != before.st_ino); /* replaced by a rename, not rewritten */
        check_contents(path, new_bytes);
        CHECK_EQ_INT(chmod(path, 0600), 0);
    }
    CHECK_EQ_INT(entries_in(dir), 1);
}

/* The link stays a link with the same text; its final target gets the bytes. */
static void check_link(const char *link, const char *want_text)
{
    struct stat st;
    char text[512];
    CHECK(lstat(link, &st) == 0 && S_ISLNK(st.st_mode));
    ssize_t n = readlink(link, text, sizeof text - 1);
    text[n > 0 ? n : 0] = '\0';
    CHECK_STR(text, want_text);
}

static void test_symlinks_followed(void)
{
    char dir[512], target[600], link[600], chain[600], sub[600], deep[700];
    niff_error err;
    fresh_dir(dir, sizeof dir, "links");
    snprintf(target, sizeof target, "%s/target.bin", dir);
    snprintf(link, sizeof link, "%s/link.bin", dir);
    snprintf(chain, sizeof chain, "%s/chain.bin", dir);
    snprintf(sub, sizeof sub, "%s/sub", dir);
    snprintf(deep, sizeof deep, "%s/sub/up.bin", dir);
    spit(target, old_bytes);
    CHECK_EQ_INT(chmod(target, 0640), 0);
    CHECK_EQ_INT(symlink("target.bin", link), 0); /* relative to the link's directory */
    CHECK_EQ_INT(symlink("link.bin", chain), 0);  /* a link to a link */
    CHECK_EQ_INT(mkdir(sub, 0755), 0);
    CHECK_EQ_INT(symlink("../chain.bin", deep), 0); /* from another directory */

    CHECK_EQ_INT(write_str(link, "one\n", &err), 0);
    check_link(link, "target.bin");
    check_contents(target, "one\n");
    CHECK_EQ_U32(mode_of(target), 0640);

    CHECK_EQ_INT(write_str(deep, "two\n", &err), 0);
    check_link(deep, "../chain.bin");
    check_link(chain, "link.bin");
    check_link(link, "target.bin");
    check_contents(target, "two\n");
    CHECK_EQ_U32(mode_of(target), 0640);
    CHECK_EQ_INT(entries_in(dir), 4); /* target, link, chain, sub */
    CHECK_EQ_INT(entries_in(sub), 1);
}

static void test_dangling_symlink_creates_target(void)
{
    char dir[512], link[600], target[600], link2[600];
    niff_error err;
    fresh_dir(dir, sizeof dir, "dangling");
    snprintf(link, sizeof link, "%s/link.bin", dir);
    snprintf(link2, sizeof link2, "%s/link2.bin", dir);
    snprintf(target, sizeof target, "%s/made.bin", dir);
    CHECK_EQ_INT(symlink("made.bin", link), 0);
    CHECK_EQ_INT(symlink("link.bin", link2), 0);
    mode_t old = umask(027);
    CHECK_EQ_INT(write_str(link2, new_bytes, &err), 0);
    umask(old);
    check_link(link2, "link.bin");
    check_link(link, "made.bin");
    check_contents(target, new_bytes);
    CHECK_EQ_U32(mode_of(target), 0640);
}

static void test_errors(void)
{
    char dir[512], a[600], b[600], missing[600];
    niff_error err;
    fresh_dir(dir, sizeof dir, "errors");
    snprintf(a, sizeof a, "%s/a", dir);
    snprintf(b, sizeof b, "%s/b", dir);
    snprintf(missing, sizeof missing, "%s/no/such/dir/file.bin", dir);

    CHECK_EQ_INT(write_str(dir, new_bytes, &err), -1);
    CHECK_EQ_INT(err.code, NIFF_E_IO);
    CHECK(strstr(err.message, ": Is a directory") != NULL);
    CHECK(strncmp(err.message, "cannot write ", 13) == 0 && strstr(err.message, dir) != NULL);

    CHECK_EQ_INT(symlink("b", a), 0);
    CHECK_EQ_INT(symlink("a", b), 0);
    CHECK_EQ_INT(write_str(a, new_bytes, &err), -1);
    CHECK_EQ_INT(err.code, NIFF_E_IO);
    CHECK(strstr(err.message, strerror(ELOOP)) != NULL);

    CHECK_EQ_INT(write_str(missing, new_bytes, &err), -1);
    CHECK_EQ_INT(err.code, NIFF_E_IO);
    CHECK(strstr(err.message, "cannot create a temporary file beside") != NULL);

    CHECK_EQ_INT(niff_write_bytes("", "x", 1, &err), -1);
    CHECK_EQ_INT(err.code, NIFF_E_INVALID_ARGUMENT);
    CHECK_EQ_INT(entries_in(dir), 2);
}

/* niff_read_bytes: the whole file, the size limit (one byte over is refused), the
 * system's reason for a file that cannot be read, and an empty file. */
static void test_read_bytes(void)
{
    char dir[512], a[600], empty[600];
    niff_error err;
    size_t size = 99;
    fresh_dir(dir, sizeof dir, "read");
    snprintf(a, sizeof a, "%s/a", dir);
    snprintf(empty, sizeof empty, "%s/empty", dir);
    spit(a, old_bytes);
    spit(empty, "");
    char *got = niff_read_bytes(a, 0, NULL, &size, &err);
    CHECK(got && size == strlen(old_bytes) && memcmp(got, old_bytes, size) == 0);
    free(got);
    got = niff_read_bytes(a, strlen(old_bytes), NULL, &size, &err);
    CHECK(got && size == strlen(old_bytes));
    free(got);
    CHECK(niff_read_bytes(a, strlen(old_bytes) - 1, NULL, &size, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_LIMIT_FILE_SIZE);
    CHECK_EQ_U64(size, 0);
    char want[800];
    snprintf(want, sizeof want, "%s is larger than the max_file_size limit, %zu bytes", a,
             strlen(old_bytes) - 1);
    CHECK_STR(err.message, want);
    CHECK(niff_read_bytes(dir, 0, NULL, &size, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_IO);
    snprintf(want, sizeof want, "cannot read %s: Is a directory", dir);
    CHECK_STR(err.message, want);
    got = niff_read_bytes(empty, 0, NULL, &size, &err);
    CHECK(got != NULL && size == 0);
    free(got);
}

/* A FIFO is written in place: a reader on it gets the bytes, and it stays a FIFO. */
static void test_fifo_written_directly(void)
{
    char dir[512], fifo[600], got[600];
    niff_error err;
    struct stat st;
    fresh_dir(dir, sizeof dir, "fifo");
    snprintf(fifo, sizeof fifo, "%s/pipe", dir);
    snprintf(got, sizeof got, "%s/got.bin", dir);
    if (mkfifo(fifo, 0600) != 0) {
        TEST_FAIL_("mkfifo: %s", strerror(errno));
        return;
    }
    fflush(NULL);
    pid_t pid = fork();
    if (pid == 0) { /* the reader: copy the FIFO to got.bin */
        char buf[256];
        int in = open(fifo, O_RDONLY), out = open(got, O_WRONLY | O_CREAT | O_TRUNC, 0600);
        ssize_t n;
        if (in < 0 || out < 0) _exit(3);
        while ((n = read(in, buf, sizeof buf)) > 0)
            if (write(out, buf, (size_t)n) != n) _exit(4);
        _exit(n == 0 && close(out) == 0 ? 0 : 5);
    }
    CHECK(pid > 0);
    CHECK_EQ_INT(write_str(fifo, new_bytes, &err), 0);
    int status = -1;
    CHECK(waitpid(pid, &status, 0) == pid && WIFEXITED(status) && WEXITSTATUS(status) == 0);
    check_contents(got, new_bytes);
    CHECK(lstat(fifo, &st) == 0 && S_ISFIFO(st.st_mode));
    CHECK_EQ_INT(entries_in(dir), 2);
}

/* Devices (through links in the scratch directory): written, not replaced. */
static void test_devices_written_directly(void)
{
    char dir[512], null_link[600], full_link[600];
    niff_error err;
    fresh_dir(dir, sizeof dir, "devices");
    snprintf(null_link, sizeof null_link, "%s/null", dir);
    snprintf(full_link, sizeof full_link, "%s/full", dir);
    CHECK_EQ_INT(symlink("/dev/null", null_link), 0);
    CHECK_EQ_INT(symlink("/dev/full", full_link), 0);
    CHECK_EQ_INT(write_str(null_link, new_bytes, &err), 0);
    check_link(null_link, "/dev/null");
    CHECK_EQ_INT(write_str(full_link, new_bytes, &err), -1); /* /dev/full: every write fails */
    CHECK_EQ_INT(err.code, NIFF_E_IO);
    CHECK(strstr(err.message, strerror(ENOSPC)) != NULL);
    check_link(full_link, "/dev/full");
    CHECK_EQ_INT(entries_in(dir), 2);
}

/* A write that fails half-way (the file size limit, as a full disk would)
 * leaves the old file untouched and no temporary file. Run in a child, so
 * that the limit is the child's alone. */
static void test_failed_write_keeps_old_file(void)
{
    char dir[512], path[600];
    fresh_dir(dir, sizeof dir, "half");
    snprintf(path, sizeof path, "%s/file.bin", dir);
    spit(path, old_bytes);
    fflush(NULL);
    pid_t pid = fork();
    if (pid == 0) {
        static char big[1 << 16];
        struct rlimit limit = {4096, 4096};
        niff_error err;
        signal(SIGXFSZ, SIG_IGN); /* write() then fails with EFBIG */
        if (setrlimit(RLIMIT_FSIZE, &limit) != 0) _exit(3);
        memset(big, 'x', sizeof big);
        if (niff_write_bytes(path, big, sizeof big, &err) != -1) _exit(4);
        _exit(err.code == NIFF_E_IO && strstr(err.message, strerror(EFBIG)) ? 0 : 5);
    }
    int status = -1;
    CHECK(waitpid(pid, &status, 0) == pid && WIFEXITED(status));
    CHECK_EQ_INT(WEXITSTATUS(status), 0);
    check_contents(path, old_bytes);
    CHECK_EQ_INT(entries_in(dir), 1);
}

/* niff_write_file writes a model the same way: through a link, mode kept. */
static void test_write_file_through_link(void)
{
    char dir[512], target[600], link[600];
    niff_error err;
    fresh_dir(dir, sizeof dir, "model");
    snprintf(target, sizeof target, "%s/arm.niff", dir);
    snprintf(link, sizeof link, "%s/current.niff", dir);
    spit(target, old_bytes);
    CHECK_EQ_INT(chmod(target, 0604), 0);
    CHECK_EQ_INT(symlink("arm.niff", link), 0);
    niff_file *f = make_arm(&err);
    CHECK(f != NULL);
    CHECK_EQ_INT(niff_write_file(f, link, NULL, &err), 0);
    niff_free(f);
    check_link(link, "arm.niff");
    CHECK_EQ_U32(mode_of(target), 0604);
    test_buf b = slurp(target);
    CHECK_EQ_U64(b.size, 16064);
    free(b.data);
}

/* ---- "-" in the CLI --------------------------------------------------------------- */

/* "< 'path'" and the like. */
static const char *redir(char *buf, size_t size, const char *op, const char *path)
{
    snprintf(buf, size, "%s", op);
    append_quoted(buf, size, path);
    return buf;
}

static char arm[512];

static int have_arm(void)
{
    niff_error err;
    tmp_path(arm, sizeof arm, "arm.niff");
    niff_file *f = make_arm(&err);
    int rc = f ? niff_write_file(f, arm, NULL, &err) : -1;
    niff_free(f);
    if (rc != 0) TEST_FAIL_("writing arm.niff: %s", err.message);
    return rc == 0;
}

/* Every occurrence of `from` in s replaced by `to` (malloc'd). */
static char *replace_all(const char *s, const char *from, const char *to)
{
    size_t n = 0, lf = strlen(from), lt = strlen(to);
    for (const char *p = s; (p = strstr(p, from)); p += lf) n++;
    char *out = malloc(strlen(s) + n * (lt > lf ? lt - lf : 0) + 1), *o = out;
    for (const char *p; (p = strstr(s, from)); s = p + lf) {
        memcpy(o, s, (size_t)(p - s));
        o += p - s;
        memcpy(o, to, lt);
        o += lt;
    }
    strcpy(o, s);
    return out;
}

/* `niff CMD - < arm` prints what `niff CMD arm` prints, the name "<stdin>" for the path. */
static void check_stdin_same(const char *const *file_args, const char *const *stdin_args)
{
    char in[1024];
    run_result a = run_cli_with(file_args, "");
    run_result b = run_cli_with(stdin_args, redir(in, sizeof in, "<", arm));
    CHECK_EQ_INT(a.status, 0);
    CHECK_EQ_INT(b.status, 0);
    CHECK_EQ_U64(b.err.size, 0);
    if (a.out.data && b.out.data) {
        char *want = replace_all(a.out.data, arm, "<stdin>");
        CHECK(a.out.size > 100);
        CHECK_STR(b.out.data, want);
        free(want);
    }
    run_free(&a);
    run_free(&b);
}

static void test_stdin(void)
{
    char in[1024];
    NEED_CLI();
    if (!have_arm()) return;
    check_stdin_same(ARGS("info", arm), ARGS("info", "-"));
    check_stdin_same(ARGS("info", "--json", arm), ARGS("info", "--json", "-"));
    check_stdin_same(ARGS("dump", arm), ARGS("dump", "-"));
    check_stdin_same(ARGS("pose", arm, "--json", "--rotate", "elbow=0,0,30"),
                     ARGS("pose", "-", "--json", "--rotate", "elbow=0,0,30"));

    /* rewrite - OUT: byte for byte */
    char out[512];
    tmp_path(out, sizeof out, "from_stdin.niff");
    run_result r = run_cli_with(ARGS("rewrite", "-", out), redir(in, sizeof in, "<", arm));
    test_buf a = slurp(arm), b = slurp(out);
    CHECK_EQ_INT(r.status, 0);
    CHECK(a.size == 16064 && b.size == a.size && memcmp(a.data, b.data, a.size) == 0);
    free(a.data);
    free(b.data);
    run_free(&r);

    /* an empty standard input is a file of 0 bytes, reported as <stdin> */
    r = run_cli_with(ARGS("info", "-"), "</dev/null");
    CHECK_EQ_INT(r.status, 1);
    CHECK(starts(r.err.data, "<stdin>:0x000000: error E0101 FileHeader.version: "));
    CHECK_EQ_U64(r.out.size, 0);
    run_free(&r);
}

/* The v, vt, vn and f lines of an OBJ text (malloc'd). */
static char *obj_geometry(const char *text)
{
    char *out = calloc(strlen(text) + 1, 1);
    for (const char *p = text; out && *p;) {
        const char *end = strchr(p, '\n');
        size_t n = end ? (size_t)(end - p) + 1 : strlen(p);
        if (strncmp(p, "v ", 2) == 0 || strncmp(p, "vt ", 3) == 0 || strncmp(p, "vn ", 3) == 0 ||
            strncmp(p, "f ", 2) == 0)
            strncat(out, p, n);
        p += n;
    }
    return out;
}

static void test_stdout(void)
{
    char pipe_cmd[1024], obj[512];
    NEED_CLI();
    if (!have_arm()) return;
    test_buf want = slurp(arm);

    /* rewrite IN -: to a file, and through a pipe */
    run_result r = run_cli_with(ARGS("rewrite", arm, "-"), "");
    CHECK_EQ_INT(r.status, 0);
    CHECK_EQ_U64(r.err.size, 0);
    CHECK(r.out.size == want.size && memcmp(r.out.data, want.data, want.size) == 0);
    run_free(&r);
    char out[512];
    tmp_path(out, sizeof out, "stdout.txt");
    r = run_cli_with(ARGS("rewrite", arm, "-"), redir(pipe_cmd, sizeof pipe_cmd, "| cat >", out));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.out.size == want.size && memcmp(r.out.data, want.data, want.size) == 0);
    run_free(&r);

    /* pose -o -: the OBJ that -o FILE writes */
    tmp_path(obj, sizeof obj, "posed.obj");
    r = run_cli_with(ARGS("pose", arm, "--rotate", "elbow=0,0,45", "-o", obj), "");
    CHECK_EQ_INT(r.status, 0);
    run_free(&r);
    test_buf file = slurp(obj);
    r = run_cli_with(ARGS("pose", arm, "--rotate", "elbow=0,0,45", "-o", "-"), "");
    CHECK_EQ_INT(r.status, 0);
    /* the same geometry; on standard output there is no material library */
    char *g1 = file.data ? obj_geometry(file.data) : NULL;
    char *g2 = r.out.data ? obj_geometry(r.out.data) : NULL;
    CHECK(file.size > 1000 && g1 && g2 && strlen(g1) > 1000 && strcmp(g1, g2) == 0);
    free(g1);
    free(g2);
    CHECK(r.out.data && strstr(r.out.data, "\nmtllib ") == NULL &&
          strstr(r.out.data, "usemtl") == NULL);
    CHECK(file.data && strstr(file.data, "\nmtllib posed.mtl\n") != NULL);
    CHECK(starts(r.out.data, "# niff pose "));
    run_free(&r);
    free(file.data);

    /* both on standard output: a usage error, nothing written */
    r = run_cli_with(ARGS("pose", arm, "--json", "-o", "-"), "");
    CHECK_EQ_INT(r.status, 2);
    CHECK_EQ_U64(r.out.size, 0);
    CHECK(starts(r.err.data, "niff pose: -o - and --json would both write to standard output\n"));
    run_free(&r);
    free(want.data);
}

/* What /dev/stdout is (a link to /proc/self/fd/1), as a link of the test's
 * own: written through to a pipe, or to the file stdout is redirected to. */
static void test_stdout_link(void)
{
    char link[512], got[512], redirect[1024];
    NEED_CLI();
    if (!have_arm()) return;
    test_buf want = slurp(arm);
    tmp_path(link, sizeof link, "my_stdout");
    tmp_path(got, sizeof got, "piped.bin");
    remove(link);
    CHECK_EQ_INT(symlink("/proc/self/fd/1", link), 0);

    run_result r =
        run_cli_with(ARGS("rewrite", arm, link), redir(redirect, sizeof redirect, "| cat >", got));
    CHECK_EQ_INT(r.status, 0);
    CHECK_EQ_U64(r.err.size, 0);
    run_free(&r);
    test_buf b = slurp(got);
    CHECK(b.size == want.size && memcmp(b.data, want.data, want.size) == 0);
    free(b.data);
    check_link(link, "/proc/self/fd/1");

    r = run_cli_with(ARGS("rewrite", arm, link), ""); /* stdout: the regular file stdout.txt */
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.out.size == want.size && memcmp(r.out.data, want.data, want.size) == 0);
    run_free(&r);
    check_link(link, "/proc/self/fd/1");
    free(want.data);
}

/* The CLI's outputs: the umask for a new file, the mode of a replaced one. */
static void test_cli_output_modes(void)
{
    char dir[512], path[600], obj[600], cmd[2048];
    NEED_CLI();
    if (!have_arm()) return;
    fresh_dir(dir, sizeof dir, "cli_modes");
    snprintf(path, sizeof path, "%s/new.niff", dir);
    snprintf(obj, sizeof obj, "%s/new.obj", dir);
    snprintf(cmd, sizeof cmd, "umask 027 &&");
    snprintf(cmd + strlen(cmd), sizeof cmd - strlen(cmd), " %s", NIFF_EMULATOR);
    append_quoted(cmd, sizeof cmd, NIFF_CLI_PATH);
    size_t base = strlen(cmd);
    strncat(cmd, " rewrite", sizeof cmd - strlen(cmd) - 1);
    append_quoted(cmd, sizeof cmd, arm);
    append_quoted(cmd, sizeof cmd, path);
    CHECK_EQ_INT(system(cmd), 0);
    CHECK_EQ_U32(mode_of(path), 0640);
    cmd[base] = '\0';
    strncat(cmd, " pose -o", sizeof cmd - strlen(cmd) - 1);
    append_quoted(cmd, sizeof cmd, obj);
    append_quoted(cmd, sizeof cmd, arm);
    CHECK_EQ_INT(system(cmd), 0);
    CHECK_EQ_U32(mode_of(obj), 0640);

    CHECK_EQ_INT(chmod(path, 0600), 0);
    run_result r = run_cli_with(ARGS("rewrite", arm, path), "");
    CHECK_EQ_INT(r.status, 0);
    CHECK_EQ_U32(mode_of(path), 0600);
    run_free(&r);
    char mtl[600];
    snprintf(mtl, sizeof mtl, "%s/new.mtl", dir); /* the OBJ's material library, beside it */
    CHECK_EQ_U32(mode_of(mtl), 0640);
    CHECK_EQ_INT(entries_in(dir), 3); /* no temporary file left */
}

/* ---- lost output, long names, signals (issue 20, section 4) ----------------------- */

/* Every command whose standard output cannot be written (/dev/full) exits 1
 * with a message; before, check --json, info, dump and pose --json exited 0. */
static void test_stdout_full(void)
{
    NEED_CLI();
    if (!have_arm()) return;
    const char *const *cmds[] = {
        ARGS("info", arm),
        ARGS("info", "--json", arm),
        ARGS("dump", arm),
        ARGS("dump", "--json", arm),
        ARGS("check", "--json", arm),
        ARGS("pose", arm, "--json"),
        ARGS("pose", arm, "-o", "-"),
        ARGS("export", arm, "-o", "-"),
        ARGS("rewrite", arm, "-"),
        ARGS("--version"),
        ARGS("help"),
        ARGS("help", "import"),
    };
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        run_result r = run_cli_with(cmds[i], "> /dev/full");
        if (r.status != 1)
            TEST_FAIL_("niff %s ... > /dev/full: exit %d (%s)", cmds[i][0], r.status,
                       r.err.data ? r.err.data : "");
        CHECK(r.err.data && strstr(r.err.data, "<stdout>: error E0205: cannot write <stdout>"));
        /* said once */
        CHECK(r.err.data && strstr(strstr(r.err.data, "E0205") + 1, "E0205") == NULL);
        run_free(&r);
    }
    /* plain check prints its diagnostics on stdout: a real file with warnings */
    const char *real = NIFF_SHARED_DIR "/real/bathroom.niff";
    if (access(real, R_OK) != 0) SKIP_SHARED("../shared/real/bathroom.niff is absent");
    run_result r = run_cli_with(ARGS("check", real), "> /dev/full");
    CHECK_EQ_INT(r.status, 1);
    CHECK(r.err.data && strstr(r.err.data, "<stdout>: error E0205: cannot write <stdout>"));
    run_free(&r);
}

/* Output names of 246 to 255 bytes (NAME_MAX): the temporary name keeps
 * within the limit (before, "NAME.tmpXXXXXX" did not, ENAMETOOLONG). */
static void test_long_names(void)
{
    char dir[512], path[1024], name[256];
    niff_error err;
    fresh_dir(dir, sizeof dir, "long");
    for (size_t len = 240; len <= 255; len++) {
        memset(name, 'n', len);
        name[len] = '\0';
        snprintf(path, sizeof path, "%s/%s", dir, name);
        CHECK_EQ_INT(write_str(path, new_bytes, &err), 0);
        check_contents(path, new_bytes);
        CHECK_EQ_INT(write_str(path, old_bytes, &err), 0); /* replacing it too */
        check_contents(path, old_bytes);
    }
    CHECK_EQ_INT(entries_in(dir), 16);
    NEED_CLI();
    if (!have_arm()) return;
    memset(name, 'c', 255);
    name[255] = '\0';
    snprintf(path, sizeof path, "%s/%s", dir, name);
    run_result r = run_cli(ARGS("rewrite", arm, path));
    CHECK_EQ_INT(r.status, 0);
    CHECK_EQ_U64(r.err.size, 0);
    run_free(&r);
    test_buf a = slurp(arm), b = slurp(path);
    CHECK(a.size == 16064 && b.size == a.size && memcmp(a.data, b.data, a.size) == 0);
    free(a.data);
    free(b.data);
    CHECK_EQ_INT(entries_in(dir), 17);
}

static void remove_temp_and_exit(int sig)
{
    (void)sig;
    niff_write_remove_temp();
    _exit(3);
}

/* A signal that ends the process in the middle of a write (here SIGXFSZ,
 * raised inside write() by a file size limit, so the moment is exact) with
 * a handler calling niff_write_remove_temp leaves no temporary file. */
static void test_signal_removes_temp(void)
{
    char dir[512], path[1024];
    fresh_dir(dir, sizeof dir, "signal");
    snprintf(path, sizeof path, "%s/out.bin", dir);
    pid_t pid = fork();
    if (pid == 0) {
        signal(SIGXFSZ, remove_temp_and_exit);
        struct rlimit lim = {100, 100};
        setrlimit(RLIMIT_FSIZE, &lim);
        static char big[4096];
        niff_error err;
        niff_write_bytes(path, big, sizeof big, &err);
        _exit(4); /* the write returned: no signal */
    }
    int status = 0;
    CHECK(pid > 0 && waitpid(pid, &status, 0) == pid);
    CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 3);
    CHECK_EQ_INT(entries_in(dir), 0);

    /* the CLI: its handler removes the temporary file, then the signal ends it */
    NEED_CLI();
    if (!have_arm()) return;
    char cmd[2048] = "ulimit -f 4; exec ";
    snprintf(cmd + strlen(cmd), sizeof cmd - strlen(cmd), "%s", NIFF_EMULATOR);
    append_quoted(cmd, sizeof cmd, NIFF_CLI_PATH);
    append_quoted(cmd, sizeof cmd, "rewrite");
    append_quoted(cmd, sizeof cmd, arm);
    append_quoted(cmd, sizeof cmd, path);
    strncat(cmd, " 2>/dev/null", sizeof cmd - strlen(cmd) - 1);
    pid = fork();
    if (pid == 0) {
        signal(SIGXFSZ, SIG_DFL);
        execl("/bin/sh", "sh", "-c", cmd, (char *)NULL);
        _exit(127);
    }
    CHECK(pid > 0 && waitpid(pid, &status, 0) == pid);
    CHECK(WIFSIGNALED(status) && WTERMSIG(status) == SIGXFSZ);
    CHECK_EQ_INT(entries_in(dir), 0);
}

int main(void)
{
    if (make_tmpdir("niff_test_io") != 0) return 1;
    RUN(test_new_file_mode_follows_umask);
    RUN(test_replaced_file_keeps_mode);
    RUN(test_symlinks_followed);
    RUN(test_dangling_symlink_creates_target);
    RUN(test_errors);
    RUN(test_read_bytes);
    RUN(test_fifo_written_directly);
    RUN(test_devices_written_directly);
    RUN(test_failed_write_keeps_old_file);
    RUN(test_write_file_through_link);
    RUN(test_stdin);
    RUN(test_stdout);
    RUN(test_stdout_link);
    RUN(test_cli_output_modes);
    RUN(test_stdout_full);
    RUN(test_long_names);
    RUN(test_signal_removes_temp);
    remove_tmpdir();
    return test_summary();
}
