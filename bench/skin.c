/* bench_skin: envelope evaluation through the public API
 * (niff_envelope_compile once, niff_envelope_evaluate per frame), on the
 * mesh of the ozz-animation race (../shared/bench/race.sh): n vertices cut
 * into parts of P (256, and one part of n), 64 nodes, k nodes per vertex,
 * positions + normals, single-threaded. Cases:
 *   rigid          FullWeightedParts (k = 1)
 *   weighted K     WeightedParts over K nodes whose per-node copies are one
 *                  copy (as from one bind pose): evaluated from that copy
 *   weighted K pn  the same parts with NIFF_EVAL_PER_NODE_COPIES: from the
 *                  per-node copies as the file stores them
 *   morph          MorphParts of 9 tables, at an angle between two tables
 * Columns, each the median of at least 51 calls and of enough calls to fill
 * min_seconds (CLOCK_MONOTONIC):
 *   B/v   bytes the kernels read and write per vertex (compiled layout)
 *   niff  Mvert/s of niff_envelope_evaluate; best = its fastest call
 *   ref   the plain per-vertex reference kernels (niffi_skin_*_ref) over
 *         the file's layout, part by part (normal matrices made beforehand)
 *   mem   memcpy moving the same bytes (reads + writes = B/v per vertex),
 *         as the Mvert/s evaluate would reach at memcpy speed
 * then niff/ref and niff/mem, and per case the kernels of every level this
 * CPU runs (opts.simd), and 2 threads (8 tasks) through
 * niff_envelope_evaluate_parallel against 1. Pin it to one core (taskset -c
 * 1) for the single-thread columns, not for the threads.
 *
 * Usage: bench_skin [min_seconds [case [vertices]]]
 *   min_seconds  time per measurement, default 0.2
 *   case         only the cases whose name contains this; "all": every case
 *   vertices     default 100000
 *        bench_skin --race [seconds [vertices]]
 *   the kernels against the memory bound (issue 22): rigid, weighted 2 and
 *   weighted 4 (parts of 256, one copy) against memcpy of the same bytes,
 *   alternated call by call in one process (medians of each), and the
 *   vector FP operations a vertex costs against the core's measured peak
 *   (the roofline of docs/bench.md). */
#define _POSIX_C_SOURCE 200809L /* clock_gettime, pthreads */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "niff/build.h"
#include "niff/eval.h"
#include "niff/niff.h"

#include "eval/mat.h"
#include "eval/skin.h"
#include "rules/rules.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define RACE_X86 1
#endif

#define MIN_RUNS  51
#define MAX_RUNS  20001
#define NODES     64
#define MAX_K     4
#define MORPH_TAB 9

static double min_seconds = 0.2;
static const char *only; /* case filter, NULL = all */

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

static void *xmalloc(size_t bytes)
{
    void *p = aligned_alloc(64, (bytes + 63) & ~(size_t)63);
    if (!p) {
        fprintf(stderr, "bench_skin: out of memory (%zu bytes)\n", bytes);
        exit(1);
    }
    return p;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

typedef struct subject {
    void (*run)(void *ctx);
    void *ctx;
} subject;

/* Median seconds of one call; *best (if not NULL) gets the fastest. */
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

#define MUST(x)                                                              \
    do {                                                                     \
        if ((x) == NIFF_NONE) {                                              \
            fprintf(stderr, "bench_skin: %s failed: %s\n", #x, err.message); \
            exit(1);                                                         \
        }                                                                    \
    } while (0)

/* ---------------------------------------------------------------- cases */

typedef struct bench_case {
    const char *name;
    uint32_t k;   /* nodes per vertex (rigid 1; morph: the part's two nodes, one matrix) */
    int per_node; /* NIFF_EVAL_PER_NODE_COPIES */
    int morph;
} bench_case;

static const bench_case cases[] = {
    {"rigid", 1, 0, 0},      {"weighted 2", 2, 0, 0},    {"weighted 2 pn", 2, 1, 0},
    {"weighted 4", 4, 0, 0}, {"weighted 4 pn", 4, 1, 0}, {"morph", 2, 0, 1},
};

/* One envelope and everything the benchmark does with it. */
typedef struct scene {
    uint32_t n, P, parts, k;
    const bench_case *bc;
    float *pos, *nrm;          /* n xyz triples: the bind-space mesh */
    float *w;                  /* n · k percents */
    float *wn[MAX_K];          /* the same per node, as the file's WeightGroups */
    float *wblock, *ref_block; /* wn and ref_out, staggered (see stagger) */
    uint32_t *node;            /* parts · k node ids */
    float *tab_pos, *tab_nrm;  /* morph: MORPH_TAB · n triples */
    niff_mat34 world[NODES];
    niff_mat34 m[NODES], nm[NODES];
    niff_file *f;
    niff_compiled_envelope *env;
    float *out, *ref_out[6];
    float frac; /* morph: the blend between the two tables it lands on */
    uint32_t i0, i1;
} scene;

/* `count` arrays of n floats in one block, each starting 1040 bytes
 * further into a 4 KiB page than the one before: separately allocated
 * arrays of this size all start at the same page offset, where their
 * streams fight over the same cache sets and the reference loses half its
 * speed to that alone. */
static float *stagger(float **arrays, uint32_t count, uint32_t n)
{
    size_t step = ((size_t)n + 1023u) / 1024u * 1024u + 260u; /* floats */
    float *block = xmalloc(sizeof(float) * (step * count + 1));
    for (uint32_t a = 0; a < count; a++) arrays[a] = block + a * step;
    return block;
}

static void random_world(niff_mat34 *w)
{
    float q[4], l = 0, x, y, z, s, t[3];
    for (int c = 0; c < 4; c++) {
        q[c] = rnd(-1, 1);
        l += q[c] * q[c];
    }
    l = sqrtf(l);
    for (int c = 0; c < 4; c++) q[c] /= l;
    x = q[0], y = q[1], z = q[2], s = rnd(0.5f, 1.5f);
    for (int c = 0; c < 3; c++) t[c] = rnd(-5, 5);
    float r[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * q[3]), 2 * (x * z + y * q[3])},
                     {2 * (x * y + z * q[3]), 1 - 2 * (x * x + z * z), 2 * (y * z - x * q[3])},
                     {2 * (x * z - y * q[3]), 2 * (y * z + x * q[3]), 1 - 2 * (x * x + y * y)}};
    for (int a = 0; a < 3; a++) {
        for (int b = 0; b < 3; b++) w->m[a][b] = r[a][b] * s;
        w->m[a][3] = t[a];
    }
}

static void scene_build(scene *s, const bench_case *bc, uint32_t n, uint32_t P)
{
    niff_error err;
    uint32_t name, obj[NODES], env, k = bc->k;
    niff_vtx *vv = malloc(sizeof *vv * P);
    niff_vector *vn = malloc(sizeof *vn * P);
    float *vw = malloc(sizeof *vw * P);
    memset(s, 0, sizeof *s);
    memset(&err, 0, sizeof err);
    s->bc = bc;
    s->n = n, s->P = P, s->k = k, s->parts = (n + P - 1) / P;
    s->pos = malloc(sizeof(float) * 3 * n);
    s->nrm = malloc(sizeof(float) * 3 * n);
    s->w = malloc(sizeof(float) * k * n);
    s->node = malloc(sizeof(uint32_t) * k * s->parts);
    if (!vv || !vn || !vw || !s->pos || !s->nrm || !s->w || !s->node) exit(1);
    lcg = 12345u;
    for (uint32_t j = 0; j < NODES; j++) {
        random_world(&s->world[j]);
        memcpy(s->m[j].m, s->world[j].m, sizeof s->m[j].m);
        niffi_mat34_normal(&s->nm[j], &s->m[j]);
    }
    for (uint32_t i = 0; i < n; i++) {
        float l = 0;
        for (int c = 0; c < 3; c++) s->pos[3 * i + c] = rnd(-10, 10);
        for (int c = 0; c < 3; c++) {
            s->nrm[3 * i + c] = rnd(-1, 1);
            l += s->nrm[3 * i + c] * s->nrm[3 * i + c];
        }
        l = sqrtf(l) + 1e-6f;
        for (int c = 0; c < 3; c++) s->nrm[3 * i + c] /= l;
        float sum = 0;
        for (uint32_t a = 0; a < k; a++) sum += (s->w[k * i + a] = rnd(0.05f, 1));
        for (uint32_t a = 0; a < k; a++) s->w[k * i + a] *= 100.0f / sum;
    }
    s->wblock = stagger(s->wn, k, n);
    for (uint32_t a = 0; a < k; a++)
        for (uint32_t i = 0; i < n; i++) s->wn[a][i] = s->w[k * i + a];
    for (uint32_t p = 0; p < s->parts; p++)
        for (uint32_t a = 0; a < k; a++) {
            uint32_t j;
            int dup;
            do {
                j = (uint32_t)(rnd(0, 1) * NODES) % NODES;
                dup = 0;
                for (uint32_t b = 0; b < a; b++) dup |= s->node[p * k + b] == j;
            } while (dup);
            s->node[p * k + a] = j;
        }
    if (bc->morph) { /* table t = the mesh shifted by t/8 along x, normals tilted */
        s->tab_pos = malloc(sizeof(float) * 3 * n * MORPH_TAB);
        s->tab_nrm = malloc(sizeof(float) * 3 * n * MORPH_TAB);
        if (!s->tab_pos || !s->tab_nrm) exit(1);
        for (uint32_t t = 0; t < MORPH_TAB; t++)
            for (uint32_t i = 0; i < 3 * n; i++) {
                s->tab_pos[t * 3 * n + i] = s->pos[i] + (i % 3 == 0 ? (float)t / 8.0f : 0.0f);
                s->tab_nrm[t * 3 * n + i] = s->nrm[i] + (i % 3 == 1 ? (float)t / 16.0f : 0.0f);
            }
    }

    s->f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    if (!s->f) exit(1);
    MUST(name = niff_add_name(s->f, "n", &err));
    for (uint32_t j = 0; j < NODES; j++)
        MUST(obj[j] = niff_add_obj(s->f, name, NIFF_NONE, NULL, &err));
    MUST(env = niff_add_envelope(s->f, name, &err));
    for (uint32_t p = 0; p < s->parts; p++) {
        uint32_t b = p * P, c = n - b < P ? n - b : P;
        niff_weighted_node wn[MAX_K];
        niff_morph_table tab[MORPH_TAB];
        for (uint32_t a = 0; a < (bc->morph ? MORPH_TAB : k); a++) {
            const float *sp = bc->morph ? s->tab_pos + (size_t)a * 3 * n : s->pos;
            const float *sn = bc->morph ? s->tab_nrm + (size_t)a * 3 * n : s->nrm;
            uint32_t g, gn, gw = NIFF_NONE;
            for (uint32_t v = 0; v < c; v++) {
                vv[v].x_coordinate = sp[3 * (b + v)];
                vv[v].y_coordinate = sp[3 * (b + v) + 1];
                vv[v].z_coordinate = sp[3 * (b + v) + 2];
                vn[v].x_vector = sn[3 * (b + v)];
                vn[v].y_vector = sn[3 * (b + v) + 1];
                vn[v].z_vector = sn[3 * (b + v) + 2];
                if (!bc->morph) vw[v] = s->w[(b + v) * k + a];
            }
            MUST(g = niff_add_vtx_group(s->f, name, vv, c, &err));
            MUST(gn = niff_add_vtx_nv_group(s->f, vn, c, &err));
            if (!bc->morph && k > 1) MUST(gw = niff_add_weight_group(s->f, name, vw, c, &err));
            if (bc->morph) {
                niff_morph_table t = {g, gn, NIFF_NONE, NIFF_NONE, NIFF_NONE};
                tab[a] = t;
            } else if (k == 1) {
                niff_groups gr = {g, gn, NIFF_NONE, NIFF_NONE, NIFF_NONE, NIFF_NONE};
                MUST(niff_add_full_weighted_part(s->f, env, name, NIFF_TAG_OBJ_LIST,
                                                 obj[s->node[p]], &gr, &err));
            } else {
                niff_weighted_node x = {
                    NIFF_TAG_OBJ_LIST, obj[s->node[p * k + a]], gw, g, gn, NIFF_NONE, NIFF_NONE,
                    NIFF_NONE};
                wn[a] = x;
            }
        }
        if (bc->morph)
            MUST(niff_add_morph_part(s->f, env, name, NIFF_TAG_OBJ_LIST, obj[s->node[p * k]],
                                     NIFF_TAG_OBJ_LIST, obj[s->node[p * k + 1]], NIFF_NONE, tab,
                                     MORPH_TAB, &err));
        else if (k > 1)
            MUST(niff_add_weighted_part(s->f, env, name, NIFF_NONE, wn, k, &err));
    }
    free(vv);
    free(vn);
    free(vw);
}

static void scene_compile(scene *s, uint32_t simd)
{
    niff_error err;
    niff_eval_opts o;
    memset(&o, 0, sizeof o);
    o.simd = simd;
    o.flags = s->bc->per_node ? NIFF_EVAL_PER_NODE_COPIES : 0;
    niff_envelope_free(s->env);
    s->env = niff_envelope_compile(s->f, 0, &o, &err);
    if (!s->env) {
        fprintf(stderr, "bench_skin: compile: %s\n", err.message);
        exit(1);
    }
    free(s->out);
    s->out = xmalloc(niff_envelope_output_floats(s->env) * sizeof(float));
    memset(s->out, 0, niff_envelope_output_floats(s->env) * sizeof(float));
}

static void scene_free(scene *s)
{
    niff_envelope_free(s->env);
    niff_free(s->f);
    free(s->out);
    free(s->pos);
    free(s->nrm);
    free(s->w);
    free(s->node);
    free(s->tab_pos);
    free(s->tab_nrm);
    free(s->wblock);
    free(s->ref_block);
}

/* Bytes the kernels move per vertex in the compiled layout. */
static double bytes_per_vtx(const bench_case *bc)
{
    if (bc->morph) return 4.0 * (6 + 6 + 6);
    if (bc->k == 1) return 4.0 * (6 + 6);
    if (bc->per_node) return 4.0 * (7.0 * bc->k + 6);
    return 4.0 * (6 + bc->k + 6);
}

/* ------------------------------------------------------------- subjects */

static void run_eval(void *p)
{
    scene *s = p;
    niff_envelope_evaluate(s->env, s->world, s->out);
}

/* The reference kernels, part by part, over the file's layout. */
static void run_ref(void *p)
{
    scene *s = p;
    const uint32_t k = s->k;
    for (uint32_t q = 0; q < s->parts; q++) {
        uint32_t b = q * s->P, c = s->n - b < s->P ? s->n - b : s->P;
        float *o[6];
        for (int a = 0; a < 6; a++) o[a] = s->ref_out[a] + b;
        if (s->bc->morph) {
            uint32_t j = s->node[q * k];
            niffi_skin_morph_ref(&s->m[j], &s->nm[j], c, s->frac,
                                 s->tab_pos + (size_t)s->i0 * 3 * s->n + 3 * b,
                                 s->tab_nrm + (size_t)s->i0 * 3 * s->n + 3 * b,
                                 s->tab_pos + (size_t)s->i1 * 3 * s->n + 3 * b,
                                 s->tab_nrm + (size_t)s->i1 * 3 * s->n + 3 * b, o);
        } else if (k == 1) {
            uint32_t j = s->node[q];
            niffi_skin_rigid_ref(&s->m[j], &s->nm[j], c, s->pos + 3 * b, s->nrm + 3 * b, o);
        } else {
            const float *pos[MAX_K], *nrm[MAX_K], *w[MAX_K];
            niff_mat34 m[MAX_K], nm[MAX_K];
            for (uint32_t a = 0; a < k; a++) {
                uint32_t j = s->node[q * k + a];
                pos[a] = s->pos + 3 * b, nrm[a] = s->nrm + 3 * b, w[a] = s->wn[a] + b;
                m[a] = s->m[j], nm[a] = s->nm[j];
            }
            niffi_skin_weighted_ref(k, c, pos, nrm, w, m, nm, o);
        }
    }
}

typedef struct copy_ctx {
    size_t bytes;
    unsigned char *src, *dst;
} copy_ctx;

static void run_copy(void *p)
{
    copy_ctx *c = p;
    memcpy(c->dst, c->src, c->bytes);
    c->src[c->bytes / 2] ^= c->dst[c->bytes / 3]; /* keep the copy observable */
}

/* ------------------------------------------------------------- threads */

/* A minimal pool for niff_eval_parallel.parallel_for: `workers` threads
 * that sleep on a condition variable; the calling thread runs tasks too. */
typedef struct pool {
    pthread_mutex_t mu;
    pthread_cond_t go, done;
    pthread_t th[8];
    uint32_t workers, generation, next, task_num, finished;
    niff_task_fn task;
    void *task_ctx;
    int quit;
} pool;

/* Takes and runs tasks until none is left (mu held on entry and exit). */
static void pool_drain(pool *pl)
{
    while (pl->next < pl->task_num) {
        uint32_t i = pl->next++;
        pthread_mutex_unlock(&pl->mu);
        pl->task(pl->task_ctx, i);
        pthread_mutex_lock(&pl->mu);
        if (++pl->finished == pl->task_num) pthread_cond_broadcast(&pl->done);
    }
}

static void *pool_main(void *arg)
{
    pool *pl = arg;
    uint32_t seen = 0;
    pthread_mutex_lock(&pl->mu);
    for (;;) {
        while (!pl->quit && pl->generation == seen) pthread_cond_wait(&pl->go, &pl->mu);
        if (pl->quit) break;
        seen = pl->generation;
        pool_drain(pl);
    }
    pthread_mutex_unlock(&pl->mu);
    return NULL;
}

static void pool_for(void *user, uint32_t task_num, niff_task_fn task, void *task_ctx)
{
    pool *pl = user;
    pthread_mutex_lock(&pl->mu);
    pl->task = task, pl->task_ctx = task_ctx, pl->task_num = task_num;
    pl->next = pl->finished = 0;
    pl->generation++;
    pthread_cond_broadcast(&pl->go);
    pool_drain(pl);
    while (pl->finished < pl->task_num) pthread_cond_wait(&pl->done, &pl->mu);
    pthread_mutex_unlock(&pl->mu);
}

static void pool_start(pool *pl, uint32_t workers)
{
    memset(pl, 0, sizeof *pl);
    pthread_mutex_init(&pl->mu, NULL);
    pthread_cond_init(&pl->go, NULL);
    pthread_cond_init(&pl->done, NULL);
    pl->workers = workers;
    for (uint32_t i = 0; i < workers; i++) pthread_create(&pl->th[i], NULL, pool_main, pl);
}

static void pool_stop(pool *pl)
{
    pthread_mutex_lock(&pl->mu);
    pl->quit = 1;
    pthread_cond_broadcast(&pl->go);
    pthread_mutex_unlock(&pl->mu);
    for (uint32_t i = 0; i < pl->workers; i++) pthread_join(pl->th[i], NULL);
    pthread_cond_destroy(&pl->go);
    pthread_cond_destroy(&pl->done);
    pthread_mutex_destroy(&pl->mu);
}

typedef struct par_ctx {
    scene *s;
    niff_eval_parallel par;
} par_ctx;

static void run_par(void *p)
{
    par_ctx *c = p;
    niff_envelope_evaluate_parallel(c->s->env, c->s->world, c->s->out, &c->par);
}

/* --------------------------------------------------------------- report */

static double mvs(uint32_t n, double seconds)
{
    return (double)n / seconds * 1e-6;
}

static void bench(const bench_case *bc, uint32_t n, uint32_t P, pool *pl)
{
    scene s;
    double t_opt, t_best, t_ref, t_mem, bpv = bytes_per_vtx(bc);
    copy_ctx cc;
    subject opt = {run_eval, &s}, ref = {run_ref, &s}, copy = {run_copy, &cc};
    char lv[128] = "";
    scene_build(&s, bc, n, P);
    scene_compile(&s, 0);
    s.ref_block = stagger(s.ref_out, 6, n);
    if (bc->morph) { /* the angle of part 0 (every part's differs; the ref uses this one) */
        const niff_eval_part *p0 = &s.env->part[0];
        run_eval(&s);
        niffi_morph_select(MORPH_TAB, s.out[p0->angle], 0, NIFFI_MORPH_DOUBLE, &s.i0, &s.i1,
                           &s.frac);
    }
    cc.bytes = (size_t)(bpv * n / 2.0);
    cc.src = xmalloc(cc.bytes);
    cc.dst = xmalloc(cc.bytes);
    memset(cc.src, 1, cc.bytes);
    memset(cc.dst, 2, cc.bytes);
    t_opt = median_seconds(opt, &t_best);
    t_ref = median_seconds(ref, NULL);
    t_mem = median_seconds(copy, NULL);
    printf("| %-13s | %6u | %3.0f | %6s | %6.0f | %6.0f | %5.0f | %6.0f | %6.2f | %5.2f |",
           bc->name, (unsigned)s.parts, bpv,
           s.env->simd == NIFF_SIMD_AVX512 ? "avx512"
           : s.env->simd == NIFF_SIMD_AVX2 ? "avx2"
           : s.env->simd == NIFF_SIMD_SSE2 ? "sse2"
                                           : "port",
           mvs(n, t_opt), mvs(n, t_best), mvs(n, t_ref), mvs(n, t_mem), t_ref / t_opt,
           t_mem / t_opt);
    /* every level, as a ratio to memcpy */
    for (uint32_t l = NIFF_SIMD_PORTABLE; l <= NIFF_SIMD_AVX512; l++) {
        char one[24];
        if (!niffi_skin_level_available(l)) {
            snprintf(one, sizeof one, "    - |");
        } else {
            scene_compile(&s, l);
            snprintf(one, sizeof one, " %4.0f |", mvs(n, median_seconds(opt, NULL)));
        }
        strncat(lv, one, sizeof lv - strlen(lv) - 1);
    }
    scene_compile(&s, 0);
    /* threads: 1 worker + the caller sharing 8 tasks (so a worker that
     * wakes late still gets its share), against 1 thread */
    {
        par_ctx pc = {&s, {8, pool_for, pl}};
        subject par = {run_par, &pc};
        double t2 = median_seconds(par, NULL);
        printf("%s %5.0f | %4.2f |\n", lv, mvs(n, t2), t_opt / t2);
    }
    fflush(stdout);
    free(cc.src);
    free(cc.dst);
    scene_free(&s);
}

/* ----------------------------------------------------------------- race */

/* Vector FP operations per vertex of the AVX-512 / AVX2 kernels
 * (src/eval/skin_x86.h), multiply-adds, multiplies, adds and the
 * normalisation alike: rigid 9 (position) + 9 (normal) + 13 (normalise:
 * 3 for the squared length, rsqrt14, 5 for its Newton step and the mask,
 * 3 multiplies); one-copy weighted 24 a node (12 position, 12 normal:
 * the matrix row and the weight) + 13. */
static double ops_per_vtx(uint32_t k)
{
    return k == 1 ? 31.0 : 24.0 * k + 13.0;
}

#if RACE_X86
/* 12 independent multiply-add chains in registers (more than latency x
 * pipes): the core's peak, in lane operations a second. */
#define PEAK_CHAINS(X) X(0) X(1) X(2) X(3) X(4) X(5) X(6) X(7) X(8) X(9) X(10) X(11)
#define PEAK_BODY(V, SET1, FMADD, ADD, STORE, LANES)                                  \
    V m = SET1(0.999999f), c = SET1(1e-7f);                                           \
    PEAK_CHAINS(PEAK_DECL)                                                            \
    double t0 = now();                                                                \
    for (long n = 0; n < iters; n++) {                                                \
        PEAK_CHAINS(PEAK_STEP)                                                        \
        __asm__ volatile("" ::: "memory");                                            \
    }                                                                                 \
    double t = now() - t0;                                                            \
    float out[LANES];                                                                 \
    STORE(out, ADD(ADD(ADD(ADD(a0, a1), ADD(a2, a3)), ADD(ADD(a4, a5), ADD(a6, a7))), \
                   ADD(ADD(a8, a9), ADD(a10, a11))));                                 \
    if (out[0] == 12345.0f) printf(" ");                                              \
    return 12.0 * LANES * (double)iters / t;
#define PEAK_DECL(i) V a##i = SET1((float)(i));
#define PEAK_STEP(i) a##i = FMADD(a##i, m, c);
__attribute__((target("avx512f"))) static double fma_peak_512(long iters)
{
#define V     __m512
#define SET1  _mm512_set1_ps
#define FMADD _mm512_fmadd_ps
    PEAK_BODY(__m512, _mm512_set1_ps, _mm512_fmadd_ps, _mm512_add_ps, _mm512_storeu_ps, 16)
#undef V
#undef SET1
#undef FMADD
}
__attribute__((target("avx2,fma"))) static double fma_peak_256(long iters)
{
#define V     __m256
#define SET1  _mm256_set1_ps
#define FMADD _mm256_fmadd_ps
    PEAK_BODY(__m256, _mm256_set1_ps, _mm256_fmadd_ps, _mm256_add_ps, _mm256_storeu_ps, 8)
#undef V
#undef SET1
#undef FMADD
}
#endif

/* Lane operations a second at the kernels' level, median of 31 runs; 0
 * when there is no x86 vector level to measure. */
static double fma_peak(uint32_t simd)
{
    double t[31];
#if RACE_X86
    for (int r = 0; r < 31; r++)
        t[r] = simd == NIFF_SIMD_AVX512 ? fma_peak_512(200000)
               : simd == NIFF_SIMD_AVX2 ? fma_peak_256(200000)
                                        : 0.0;
#else
    (void)simd;
    for (int r = 0; r < 31; r++) t[r] = 0.0;
#endif
    qsort(t, 31, sizeof t[0], cmp_double);
    return t[15];
}

static int race(double seconds, uint32_t n)
{
    static const bench_case *const rc[] = {&cases[0], &cases[1], &cases[3]};
    double peak = 0.0;
    printf("bench_skin --race: %u vertices in parts of 256, %u nodes, positions + normals; "
           "niff and memcpy of the same bytes alternated, medians\n",
           (unsigned)n, NODES);
    printf("| k | B/v | level | niff Mvert/s | memcpy Mvert/s | niff/memcpy | ops/vertex | "
           "peak Gops/s | compute bound Mvert/s | niff/bound |\n");
    printf("|---|---|---|---|---|---|---|---|---|---|\n");
    for (size_t c = 0; c < sizeof rc / sizeof rc[0]; c++) {
        scene s;
        copy_ctx cc;
        double bpv = bytes_per_vtx(rc[c]), tn[401], tm[401], start;
        int runs = 0;
        scene_build(&s, rc[c], n, 256);
        scene_compile(&s, 0);
        if (c == 0) peak = fma_peak(s.env->simd);
        cc.bytes = (size_t)(bpv * n / 2.0);
        cc.src = xmalloc(cc.bytes);
        cc.dst = xmalloc(cc.bytes);
        memset(cc.src, 1, cc.bytes);
        memset(cc.dst, 2, cc.bytes);
        run_eval(&s);
        run_copy(&cc);
        start = now();
        while (runs < 401 && (runs < 51 || now() - start < seconds)) {
            double t0 = now();
            run_eval(&s);
            double t1 = now();
            run_copy(&cc);
            tn[runs] = t1 - t0;
            tm[runs++] = now() - t1;
        }
        qsort(tn, (size_t)runs, sizeof tn[0], cmp_double);
        qsort(tm, (size_t)runs, sizeof tm[0], cmp_double);
        double vn = mvs(n, tn[runs / 2]), vm = mvs(n, tm[runs / 2]);
        double bound = peak / ops_per_vtx(rc[c]->k) * 1e-6;
        printf("| %u | %.0f | %s | %.0f | %.0f | %.2f | %.0f | %.0f | %.0f | %.2f |\n",
               (unsigned)rc[c]->k, bpv, niffi_skin_kernels_get(s.env->simd)->name, vn, vm, vn / vm,
               ops_per_vtx(rc[c]->k), peak * 1e-9, bound, bound > 0 ? vn / bound : 0.0);
        fflush(stdout);
        free(cc.src);
        free(cc.dst);
        scene_free(&s);
    }
    return 0;
}

int main(int argc, char **argv)
{
    uint32_t n = 100000, sizes[2] = {256, 0};
    pool pl;
    if (argc > 1 && strcmp(argv[1], "--race") == 0)
        return race(argc > 2 ? atof(argv[2]) : 1.0,
                    argc > 3 ? (uint32_t)strtoul(argv[3], NULL, 10) : 100000u);
    if (argc > 1) min_seconds = atof(argv[1]);
    if (argc > 2 && strcmp(argv[2], "all") != 0) only = argv[2];
    if (argc > 3) n = (uint32_t)strtoul(argv[3], NULL, 10);
    sizes[1] = n;
    pool_start(&pl, 1);
    printf("bench_skin: %u vertices, %u nodes, positions + normals; Mvert/s, medians of >= %d "
           "calls and >= %.2f s\n",
           (unsigned)n, NODES, MIN_RUNS, min_seconds);
    printf("compiler: %s; build ISA:%s%s%s; kernels picked at run time: %s\n\n",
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
           niffi_skin_kernels_get(0)->name);
    printf("| case          |  parts | B/v |  level |   niff |   best |   ref |    mem | niff/ref "
           "| niff/mem | port | sse2 | avx2 | avx512 | 2 thr | 2/1 |\n");
    printf("|---------------|--------|-----|--------|--------|--------|-------|--------|--------|"
           "-------|------|------|------|--------|-------|-----|\n");
    for (int sz = 0; sz < 2; sz++)
        for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++)
            if (!only || strstr(cases[c].name, only)) bench(&cases[c], n, sizes[sz], &pl);
    pool_stop(&pl);
    return 0;
}
