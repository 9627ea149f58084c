/* Reader and writer throughput on a large generated NIFF 2.0 file, against
 * memcpy of the same bytes (the memory bound) in the same run.
 *
 *   cmake -B build-rel -DCMAKE_BUILD_TYPE=Release && cmake --build build-rel &&
 * ./build-rel/bench_read
 *
 * The file: the hand-written sample (every structure) plus one VtxGroup and
 * one VtxNvGroup of `verts` entries and a TriGroup of `tris` Tris (the
 * per-element path: 19 words and an element size each). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../tests/sample_bytes.h"
#include "niff/niff.h"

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

/* Big geometry grafted onto a read model, then written out: the bench file. */
static uint8_t *make_file(uint32_t verts, uint32_t tris, size_t *size)
{
    size_t n;
    uint8_t *sample = sample_file(1, &n);
    niff_error err;
    niff_file *f = niff_read_memory(sample, n, NULL, &err);
    free(sample);
    if (!f) return NULL;
    niff_vtx *v = malloc(sizeof *v * verts);
    niff_vector *nv = malloc(sizeof *nv * verts);
    niff_tri *t = calloc(tris, sizeof *t);
    for (uint32_t i = 0; i < verts; i++) {
        v[i] = (niff_vtx){(float)i, (float)(i % 7), (float)(i % 13)};
        nv[i] = (niff_vector){0, 0, 1};
    }
    for (uint32_t i = 0; i < tris; i++) {
        t[i].this_tri_index = i;
        t[i].vtx_index0 = i % verts, t[i].vtx_index1 = (i + 1) % verts,
        t[i].vtx_index2 = (i + 2) % verts;
    }
    f->vtx_list.vtx_group[0].vtx = v;
    f->vtx_list.vtx_group[0].vtx_num = verts;
    f->vector_list.vtx_nv_group[0].vtx_nv = nv;
    f->vector_list.vtx_nv_group[0].vtx_nv_num = verts;
    f->tri_list.tri_group[0].tri = t;
    f->tri_list.tri_group[0].tri_num = tris;
    niff_write_opts wo = {.flags = NIFF_WRITE_NO_CHECK};
    *size = niff_write_memory(f, &wo, NULL, 0, &err);
    uint8_t *out = malloc(*size);
    niff_write_memory(f, &wo, out, *size, &err);
    niff_free(f);
    free(v), free(nv), free(t);
    return out;
}

#define RUNS 21

int main(void)
{
    size_t size;
    uint8_t *file = make_file(2000000, 200000, &size);
    if (!file) return 1;
    uint8_t *copy = malloc(size);
    double t_read[RUNS], t_write[RUNS], t_copy[RUNS], t_fresh[RUNS];
    niff_error err;
    niff_write_opts wo = {.flags = NIFF_WRITE_NO_CHECK};
    uint8_t *out = malloc(size);
    for (int r = 0; r < RUNS; r++) {
        double t0 = now();
        niff_file *f = niff_read_memory(file, size, NULL, &err);
        double t1 = now();
        if (!f) return 1;
        size_t n = niff_write_memory(f, &wo, out, size, &err);
        double t2 = now();
        if (n != size || memcmp(out, file, size) != 0) return 1; /* the round trip must hold */
        niff_free(f);
        double t3 = now();
        memcpy(copy, file, size);
        double t4 = now();
        /* the reader fills memory it has just allocated: the same for memcpy */
        uint8_t *fresh = malloc(size);
        memcpy(fresh, file, size);
        double t5 = now();
        if (fresh[size - 1] != file[size - 1]) return 1;
        free(fresh);
        t_read[r] = t1 - t0, t_write[r] = t2 - t1, t_copy[r] = t4 - t3, t_fresh[r] = t5 - t4;
    }
    qsort(t_read, RUNS, sizeof(double), cmp_double);
    qsort(t_write, RUNS, sizeof(double), cmp_double);
    qsort(t_copy, RUNS, sizeof(double), cmp_double);
    qsort(t_fresh, RUNS, sizeof(double), cmp_double);
    double mb = (double)size / 1e6;
    double rd = mb / t_read[RUNS / 2], wrt = mb / t_write[RUNS / 2], cp = mb / t_copy[RUNS / 2];
    double fr = mb / t_fresh[RUNS / 2];
    printf(
        "file: %.1f MB (2,000,000 vertices + normals, 200,000 Tri elements), median of %d runs\n",
        mb, RUNS);
    printf("read   %8.0f MB/s   %.3f x memcpy, %.3f x memcpy into fresh memory\n", rd, rd / cp,
           rd / fr);
    printf("write  %8.0f MB/s   %.3f x memcpy, %.3f x memcpy into fresh memory\n", wrt, wrt / cp,
           wrt / fr);
    printf("memcpy %8.0f MB/s (warm destination), %.0f MB/s (freshly allocated destination)\n", cp,
           fr);
    free(file), free(copy), free(out);
    return 0;
}
