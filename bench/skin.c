/* bench_skin: vertices per second of the skinning kernels (src/eval/skin.c).
 *
 * For each case (rigid, 2-node and 4-node weighted, morph; positions and
 * normals) and size (10k, 100k, 1M vertices) it prints, single-threaded:
 *   opt   the optimised kernel (median; "opt best" = its fastest call, which
 *         shows how much a busy machine slowed the median down)
 *   ref   the plain per-vertex reference kernel (baseline a)
 *   mem   memcpy moving the same traffic as the kernel (baseline b): the
 *         kernel reads R and writes W bytes, so memcpy copies (R + W) / 2
 *         bytes (reading and writing R + W in all); reported as the Mvert/s
 *         the kernel would reach if it ran at memcpy speed
 * and the ratios opt/ref and opt/mem (of medians), and the bytes per second
 * the kernel moves (B/v = bytes read + written per vertex). Every figure is
 * the median of at least 51 timed calls and of enough calls to fill 0.2 s
 * (CLOCK_MONOTONIC). All arrays are 64-byte aligned, as skin.h recommends
 * (malloc's 16-byte alignment costs AVX2 / AVX-512 builds a cache-line split
 * on every other or every vector load).
 *
 * Usage: bench_skin [min_seconds [case [vertices]]]
 *   min_seconds  time per measurement, default 0.2
 *   case         run only the cases whose name contains this (rigid,
 *                weighted, "weighted 4", morph); "all" or absent: every case
 *   vertices     one size instead of 10k, 100k and 1M */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "eval/mat.h"
#include "eval/skin.h"

#define MIN_RUNS 51
#define MAX_RUNS 20001

static double min_seconds = 0.2;
static const char *only; /* case filter, NULL = all */

static int wanted(const char *name)
{
    return !only || strcmp(only, "all") == 0 || strstr(name, only) != NULL;
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static uint32_t lcg = 12345u;
static float rnd(float lo, float hi)
{
    lcg = lcg * 1664525u + 1013904223u;
    return lo + (hi - lo) * (float)(lcg >> 8) * (1.0f / 16777216.0f);
}

/* Every array 64-byte aligned, as skin.h recommends for the SoA inputs and
 * the outputs (the compiled weighted data aligns itself). */
static void *xmalloc(size_t bytes)
{
    void *p = aligned_alloc(64, (bytes + 63) & ~(size_t)63);
    if (!p) {
        fprintf(stderr, "bench_skin: out of memory (%zu bytes)\n", bytes);
        exit(1);
    }
    return p;
}

static float *rnd_array(size_t n, float lo, float hi)
{
    float *p = (float *)xmalloc(n * sizeof(float));
    size_t i;
    for (i = 0; i < n; i++) p[i] = rnd(lo, hi);
    return p;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* One benchmark subject: run() does one full call over the data. */
typedef struct subject {
    void (*run)(void *ctx);
    void *ctx;
} subject;

/* Median time of one call; *best (if not NULL) gets the fastest. */
static double median_seconds(subject s, double *best)
{
    static double t[MAX_RUNS];
    double start, total = 0.0;
    int runs = 0;
    s.run(s.ctx); /* warm up: page in outputs, train caches */
    start = now();
    while (runs < MAX_RUNS && (runs < MIN_RUNS || total < min_seconds)) {
        double t0 = now();
        s.run(s.ctx);
        t[runs] = now() - t0;
        total = now() - start;
        runs++;
    }
    qsort(t, (size_t)runs, sizeof t[0], cmp_double);
    if (best) *best = t[0];
    return t[runs / 2];
}

/* ------------------------------------------------------------- contexts */

typedef struct outputs {
    float *o[6];
} outputs;

static void outputs_alloc(outputs *o, uint32_t n)
{
    int k;
    for (k = 0; k < 6; k++) o->o[k] = rnd_array(n, 0, 1);
}
static void outputs_free(outputs *o)
{
    int k;
    for (k = 0; k < 6; k++) free(o->o[k]);
}

typedef struct rigid_ctx {
    uint32_t n;
    niffi_mat34 m, nm;
    float *in[6];
    outputs out;
} rigid_ctx;

static void run_rigid(void *p)
{
    rigid_ctx *c = (rigid_ctx *)p;
    niffi_skin_rigid(&c->m, &c->nm, c->n, c->in[0], c->in[1], c->in[2], c->in[3], c->in[4],
                     c->in[5], c->out.o[0], c->out.o[1], c->out.o[2], c->out.o[3], c->out.o[4],
                     c->out.o[5]);
}
static void run_rigid_ref(void *p)
{
    rigid_ctx *c = (rigid_ctx *)p;
    niffi_skin_rigid_ref(&c->m, &c->nm, c->n, c->in[0], c->in[1], c->in[2], c->in[3], c->in[4],
                         c->in[5], c->out.o[0], c->out.o[1], c->out.o[2], c->out.o[3], c->out.o[4],
                         c->out.o[5]);
}

typedef struct weighted_ctx {
    uint32_t n, nodes;
    niffi_mat34 m[8], nm[8];
    float *pos[8], *nrm[8], *w[8]; /* plain inputs, for the reference */
    float *buf;
    niffi_skin_weighted_part part;
    outputs out;
} weighted_ctx;

static void run_weighted(void *p)
{
    weighted_ctx *c = (weighted_ctx *)p;
    niffi_skin_weighted(&c->part, c->m, c->nm, c->out.o[0], c->out.o[1], c->out.o[2], c->out.o[3],
                        c->out.o[4], c->out.o[5]);
}
static void run_weighted_ref(void *p)
{
    weighted_ctx *c = (weighted_ctx *)p;
    niffi_skin_weighted_ref(c->nodes, c->n, (const float *const *)c->pos,
                            (const float *const *)c->nrm, (const float *const *)c->w, c->m, c->nm,
                            c->out.o[0], c->out.o[1], c->out.o[2], c->out.o[3], c->out.o[4],
                            c->out.o[5]);
}

typedef struct morph_ctx {
    uint32_t n;
    float frac;
    niffi_mat34 m, nm;
    float *in[12];
    niffi_skin_soa a, b;
    outputs out;
} morph_ctx;

static void run_morph(void *p)
{
    morph_ctx *c = (morph_ctx *)p;
    niffi_skin_morph(&c->m, &c->nm, c->n, &c->a, &c->b, c->frac, c->out.o[0], c->out.o[1],
                     c->out.o[2], c->out.o[3], c->out.o[4], c->out.o[5]);
}
static void run_morph_ref(void *p)
{
    morph_ctx *c = (morph_ctx *)p;
    niffi_skin_morph_ref(&c->m, &c->nm, c->n, &c->a, &c->b, c->frac, c->out.o[0], c->out.o[1],
                         c->out.o[2], c->out.o[3], c->out.o[4], c->out.o[5]);
}

typedef struct copy_ctx {
    size_t bytes;
    unsigned char *src, *dst;
} copy_ctx;

static void run_copy(void *p)
{
    copy_ctx *c = (copy_ctx *)p;
    memcpy(c->dst, c->src, c->bytes);
    /* keep the copy observable */
    c->src[c->bytes / 2] ^= c->dst[c->bytes / 3];
}

static void rnd_matrix(niffi_mat34 *m, niffi_mat34 *nm)
{
    float t[3], r[3], s[3];
    int k;
    for (k = 0; k < 3; k++) {
        t[k] = rnd(-2, 2);
        r[k] = rnd(-3, 3);
        s[k] = rnd(0.5f, 1.5f);
    }
    niffi_mat34_from_trs(m, t, r, s, NIFFI_ROT_ORDER_XYZ);
    niffi_mat34_normal(nm, m);
}

/* ---------------------------------------------------------------- report */

static void report(const char *name, uint32_t n, double bytes_per_vtx, subject opt, subject ref)
{
    copy_ctx cc;
    subject copy = {run_copy, &cc};
    double t_opt, t_best, t_ref, t_mem, v_opt, v_ref, v_mem;
    cc.bytes = (size_t)(bytes_per_vtx * (double)n / 2.0);
    cc.src = (unsigned char *)xmalloc(cc.bytes);
    cc.dst = (unsigned char *)xmalloc(cc.bytes);
    memset(cc.src, 1, cc.bytes);
    memset(cc.dst, 2, cc.bytes);
    t_opt = median_seconds(opt, &t_best);
    t_ref = median_seconds(ref, NULL);
    t_mem = median_seconds(copy, NULL);
    free(cc.src);
    free(cc.dst);
    v_opt = (double)n / t_opt * 1e-6;
    v_ref = (double)n / t_ref * 1e-6;
    v_mem = (double)n / t_mem * 1e-6;
    printf("| %-11s | %9lu | %4.0f | %8.0f | %8.0f | %8.0f | %8.0f | %6.2f | %6.2f | %8.1f |\n",
           name, (unsigned long)n, bytes_per_vtx, v_opt, (double)n / t_best * 1e-6, v_ref, v_mem,
           v_opt / v_ref, v_opt / v_mem, v_opt * bytes_per_vtx * 1e-3);
    fflush(stdout);
}

static void bench_rigid(uint32_t n)
{
    rigid_ctx c;
    subject opt = {run_rigid, &c}, ref = {run_rigid_ref, &c};
    int k;
    if (!wanted("rigid")) return;
    c.n = n;
    rnd_matrix(&c.m, &c.nm);
    for (k = 0; k < 6; k++) c.in[k] = rnd_array(n, -1, 1);
    outputs_alloc(&c.out, n);
    report("rigid", n, 4.0 * (6 + 6), opt, ref);
    for (k = 0; k < 6; k++) free(c.in[k]);
    outputs_free(&c.out);
}

static void bench_weighted(uint32_t n, uint32_t nodes)
{
    weighted_ctx c;
    subject opt = {run_weighted, &c}, ref = {run_weighted_ref, &c};
    size_t floats;
    uint32_t i, j;
    char name[32];
    snprintf(name, sizeof name, "weighted %u", (unsigned)nodes);
    if (!wanted(name)) return;
    c.n = n;
    c.nodes = nodes;
    for (j = 0; j < nodes; j++) {
        rnd_matrix(&c.m[j], &c.nm[j]);
        c.pos[j] = rnd_array((size_t)n * 3, -1, 1);
        c.nrm[j] = rnd_array((size_t)n * 3, -1, 1);
        c.w[j] = rnd_array(n, 0, 100);
    }
    for (i = 0; i < n; i++) {
        float sum = 0.0f;
        for (j = 0; j < nodes; j++) sum += c.w[j][i];
        for (j = 0; j < nodes; j++) c.w[j][i] *= 100.0f / sum;
    }
    if (!niffi_skin_weighted_size(nodes, n, 1, &floats)) exit(1);
    c.buf = (float *)xmalloc(floats * sizeof(float));
    if (!niffi_skin_weighted_build(&c.part, c.buf, floats, nodes, n, (const float *const *)c.pos,
                                   (const float *const *)c.nrm, (const float *const *)c.w))
        exit(1);
    outputs_alloc(&c.out, n);
    report(name, n, 4.0 * (7 * nodes + 6), opt, ref);
    for (j = 0; j < nodes; j++) {
        free(c.pos[j]);
        free(c.nrm[j]);
        free(c.w[j]);
    }
    free(c.buf);
    outputs_free(&c.out);
}

static void bench_morph(uint32_t n)
{
    morph_ctx c;
    subject opt = {run_morph, &c}, ref = {run_morph_ref, &c};
    int k;
    if (!wanted("morph")) return;
    c.n = n;
    c.frac = 0.375f;
    rnd_matrix(&c.m, &c.nm);
    for (k = 0; k < 12; k++) c.in[k] = rnd_array(n, -1, 1);
    c.a.px = c.in[0], c.a.py = c.in[1], c.a.pz = c.in[2];
    c.a.nx = c.in[3], c.a.ny = c.in[4], c.a.nz = c.in[5];
    c.b.px = c.in[6], c.b.py = c.in[7], c.b.pz = c.in[8];
    c.b.nx = c.in[9], c.b.ny = c.in[10], c.b.nz = c.in[11];
    outputs_alloc(&c.out, n);
    report("morph", n, 4.0 * (12 + 6), opt, ref);
    for (k = 0; k < 12; k++) free(c.in[k]);
    outputs_free(&c.out);
}

int main(int argc, char **argv)
{
    static uint32_t sizes[] = {10000, 100000, 1000000};
    size_t s, nsizes = sizeof sizes / sizeof sizes[0];
    if (argc > 1) min_seconds = atof(argv[1]);
    if (argc > 2) only = argv[2];
    if (argc > 3) {
        sizes[0] = (uint32_t)strtoul(argv[3], NULL, 10);
        nsizes = 1;
    }
    printf("bench_skin: Mvert/s, single thread, positions + normals; median of >= %d calls"
           " and >= %.2f s each\n",
           MIN_RUNS, min_seconds);
    printf("compiler: %s; vector ISA:%s%s%s%s; block %u vertices\n\n",
#if defined(__clang__)
           "clang " __clang_version__,
#elif defined(__GNUC__)
           "gcc " __VERSION__,
#else
           "unknown",
#endif
#if defined(__AVX512F__)
           " avx512f",
#else
           "",
#endif
#if defined(__AVX2__)
           " avx2",
#else
           "",
#endif
#if defined(__FMA__)
           " fma",
#else
           "",
#endif
#if defined(__SSE2__)
           " sse2",
#else
           "",
#endif
           (unsigned)NIFFI_SKIN_BLOCK);
    printf("| case        |  vertices | B/v  |      opt | opt best |  ref (a) |  mem (b) |  opt/a "
           "|  opt/b | opt GB/s |\n");
    printf("|-------------|-----------|------|----------|----------|----------|----------|--------|"
           "--------|----------|\n");
    for (s = 0; s < nsizes; s++) {
        bench_rigid(sizes[s]);
        bench_weighted(sizes[s], 2);
        bench_weighted(sizes[s], 4);
        bench_morph(sizes[s]);
    }
    return 0;
}
