/* Replays inputs through a fuzz target without a fuzzer: every file named on
 * the command line, and every regular file in every directory named there
 * (sorted by name, not recursive), goes once through LLVMFuzzerTestOneInput.
 * A target signals a broken property by crashing or calling abort(), so the
 * exit status is 0 when every input ran and 1 when an input could not be
 * read. This is what ctest's fuzz_replay_<target> runs over
 * fuzz/corpus/<target>/, and how a crash file from libFuzzer is re-run under
 * a debugger, valgrind or qemu. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int run_file(const char *path, unsigned long *runs)
{
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        fprintf(stderr, "replay: cannot open %s: %s\n", path, strerror(errno));
        return 1;
    }
    size_t cap = 4096, n = 0;
    uint8_t *buf = malloc(cap);
    while (buf) {
        n += fread(buf + n, 1, cap - n, fp);
        if (n < cap) break;
        uint8_t *nb = realloc(buf, cap * 2);
        if (!nb) {
            free(buf);
            buf = NULL;
            break;
        }
        buf = nb;
        cap *= 2;
    }
    int bad = !buf || ferror(fp);
    fclose(fp);
    if (bad) {
        fprintf(stderr, "replay: cannot read %s\n", path);
        free(buf);
        return 1;
    }
    /* An exactly-sized copy, so that ASan sees a read one byte past the input. */
    uint8_t *exact = malloc(n ? n : 1);
    if (!exact) {
        free(buf);
        fprintf(stderr, "replay: out of memory for %s\n", path);
        return 1;
    }
    if (n) memcpy(exact, buf, n);
    free(buf);
    LLVMFuzzerTestOneInput(exact, n);
    free(exact);
    (*runs)++;
    return 0;
}

/* Hidden files (editor droppings, .gitkeep) are not inputs. */
static int visible(const struct dirent *e)
{
    return e->d_name[0] != '.';
}

static int run_path(const char *path, unsigned long *runs)
{
    struct stat st;
    if (stat(path, &st) != 0) {
        fprintf(stderr, "replay: %s: %s\n", path, strerror(errno));
        return 1;
    }
    if (!S_ISDIR(st.st_mode)) return run_file(path, runs);
    struct dirent **names;
    int n = scandir(path, &names, visible, alphasort);
    if (n < 0) {
        fprintf(stderr, "replay: cannot list %s: %s\n", path, strerror(errno));
        return 1;
    }
    int failed = 0;
    for (int i = 0; i < n; i++) {
        size_t len = strlen(path) + strlen(names[i]->d_name) + 2;
        char *full = malloc(len);
        if (full) {
            snprintf(full, len, "%s/%s", path, names[i]->d_name);
            struct stat fst;
            if (stat(full, &fst) == 0 && S_ISREG(fst.st_mode)) failed |= run_file(full, runs);
        } else {
            failed = 1;
        }
        free(full);
        free(names[i]);
    }
    free(names);
    return failed;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr,
                "usage: %s FILE_OR_DIR...\n"
                "Runs every input once through the fuzz target.\n",
                argv[0]);
        return 2;
    }
    unsigned long runs = 0;
    int failed = 0;
    for (int i = 1; i < argc; i++) failed |= run_path(argv[i], &runs);
    fprintf(stderr, "replay: %lu input%s done\n", runs, runs == 1 ? "" : "s");
    return failed;
}
