/* niff_optimize on every file of ../shared/real: bytes before and after,
 * vertex loads of an N-entry buffer (niffi_n64_batches over every TriGroup)
 * before and after, and the time of one run (the median of 9, each on a
 * fresh read of the file, the read not counted). The library's built-in
 * greedy order only; `niff optimize` also tries meshoptimizer's
 * (docs/bench.md gives both).
 *
 *   cmake -B build-rel -DCMAKE_BUILD_TYPE=Release && cmake --build build-rel &&
 *   ./build-rel/bench_optimize [CACHE]          (default 32)
 *
 * Prints the Markdown table of docs/bench.md. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "niff/niff.h"
#include "niff/optimize.h"

#define REAL NIFF_SHARED_DIR "/real"
#define RUNS 9

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static int cmp_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static void *load(const char *path, size_t *size)
{
    FILE *fp = fopen(path, "rb");
    if (!fp) return NULL;
    size_t cap = 1 << 16, n = 0;
    unsigned char *d = malloc(cap);
    while (d) {
        n += fread(d + n, 1, cap - n, fp);
        if (n < cap) break;
        unsigned char *p = realloc(d, cap *= 2);
        if (!p) {
            free(d);
            d = NULL;
        }
        d = p;
    }
    fclose(fp);
    *size = n;
    return d;
}

/* One file's row; 0, or -1 when it cannot be read or optimised. */
static int bench_file(const char *name, uint32_t cache, uint64_t total[4])
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", REAL, name);
    size_t size;
    void *data = load(path, &size);
    if (!data) return -1;
    niff_optimize_opts o;
    memset(&o, 0, sizeof o);
    o.cache = cache;
    niff_error err;
    double t[RUNS];
    niff_optimize_report r;
    size_t after = 0;
    int rc = 0;
    for (int k = 0; k < RUNS && rc == 0; k++) {
        niff_file *f = niff_read_memory(data, size, NULL, &err);
        if (!f) {
            rc = -1;
            break;
        }
        double t0 = now();
        rc = niff_optimize(f, &o, &r, &err);
        t[k] = now() - t0;
        if (rc == 0 && k == RUNS - 1) {
            niff_write_opts wo = {.flags = NIFF_WRITE_NO_CHECK};
            after = niff_write_memory(f, &wo, NULL, 0, &err);
            printf("| %s | %zu | %zu | %.1f %% | %u | %llu | %llu |", name, size, after,
                   100.0 * (double)(size - after) / (double)size, (unsigned)r.tri_group_num,
                   (unsigned long long)r.loads, (unsigned long long)r.new_loads);
            total[0] += size;
            total[1] += after;
            total[2] += r.loads;
            total[3] += r.new_loads;
        }
        if (rc == 0) niff_optimize_report_free(&r);
        niff_free(f);
    }
    free(data);
    if (rc != 0) {
        fprintf(stderr, "%s: %s\n", name, err.message);
        return -1;
    }
    qsort(t, RUNS, sizeof *t, cmp_double);
    printf(" %.2f |\n", t[RUNS / 2] * 1e3);
    return 0;
}

int main(int argc, char **argv)
{
    uint32_t cache = argc > 1 ? (uint32_t)strtoul(argv[1], NULL, 10) : 32;
    DIR *d = opendir(REAL);
    if (!d) {
        fprintf(stderr, "%s: cannot open\n", REAL);
        return 1;
    }
    char *names[256];
    int n = 0;
    for (struct dirent *e; n < 256 && (e = readdir(d)) != NULL;) {
        size_t len = strlen(e->d_name);
        if (len > 4 &&
            (strcmp(e->d_name + len - 5, ".niff") == 0 || strcmp(e->d_name + len - 4, ".nif") == 0))
            names[n++] = strdup(e->d_name);
    }
    closedir(d);
    qsort(names, (size_t)n, sizeof *names, cmp_name);
    printf("| file | bytes | after | saved | TriGroups | loads (%u) | after | ms |\n", cache);
    printf("|---|---:|---:|---:|---:|---:|---:|---:|\n");
    uint64_t total[4] = {0, 0, 0, 0};
    int bad = 0;
    for (int i = 0; i < n; i++) {
        bad |= bench_file(names[i], cache, total) != 0;
        free(names[i]);
    }
    printf("| all | %llu | %llu | %.1f %% | | %llu | %llu | |\n", (unsigned long long)total[0],
           (unsigned long long)total[1],
           total[0] ? 100.0 * (double)(total[0] - total[1]) / (double)total[0] : 0.0,
           (unsigned long long)total[2], (unsigned long long)total[3]);
    return bad;
}
