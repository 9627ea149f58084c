/* bench_eval: evaluation through the public API (include/niff/eval.h).
 *
 * 1. env_animal.niff per frame:
 *      pose      niff_pose_set_time + niff_pose_update (13 nodes, one IK chain)
 *      envelope  niff_envelope_evaluate (4 FullWeightedParts, 1 WeightedPart
 *                with 4 nodes: 90 vertices and 90 normals)
 *      both      the two together, i.e. one animated frame of the skin
 *    cycling through frames 0-59.
 * 2. Flat in time: for the real animated files and every FILE named, a pose
 *    (set_time + update) over the first WINDOW frames of the clip against
 *    one over its last WINDOW frames, measured in alternating batches of the
 *    same run; "last/first" is the ratio of the medians (issue 22: at most
 *    1.25). A long clip is e.g. the BVH mocap imported at its own rate:
 *      niff import --fps source /usr/share/assimp/models/BVH/01_01.bvh -o /tmp/0101.niff
 *
 * Each figure is the median over batches (CLOCK_MONOTONIC). The kernels'
 * throughput on large inputs is bench_skin's job.
 *
 * Usage: bench_eval [seconds_per_measurement [FILE...]]   (default 0.2)
 *        bench_eval --poses FILE first|last CALLS   (CALLS poses, nothing timed:
 *                                                    for valgrind --tool=callgrind) */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "niff/eval.h"
#include "niff/niff.h"

#define REAL    NIFF_SHARED_DIR "/real/"
#define ANIMAL  REAL "env_animal.niff"
#define BATCHES 31
#define WINDOW  30

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double median(double *t, int n)
{
    qsort(t, (size_t)n, sizeof t[0], cmp_double);
    return t[n / 2];
}

enum { DO_POSE = 1, DO_ENVELOPE = 2 };

static volatile float sink;

/* Median seconds per call of `what` over BATCHES batches of `calls`. */
static double measure(niff_pose *pose, const niff_compiled_envelope *env, float *out, int what,
                      long calls)
{
    double t[BATCHES];
    for (int b = 0; b < BATCHES; b++) {
        double t0 = now();
        for (long i = 0; i < calls; i++) {
            if (what & DO_POSE) {
                niff_pose_set_time(pose, (float)(i % 60));
                niff_pose_update(pose);
            }
            if (what & DO_ENVELOPE) niff_envelope_evaluate(env, pose->world, out);
        }
        t[b] = (now() - t0) / (double)calls;
        sink = out[0];
    }
    return median(t, BATCHES);
}

static int animal(double seconds)
{
    niff_error err;
    niff_file *f = niff_read_file(ANIMAL, NULL, &err);
    if (!f) {
        printf("bench_eval: %s not readable (%s); nothing to measure\n", ANIMAL, err.message);
        return 0;
    }
    niff_pose *pose = niff_pose_create(f, NULL, &err);
    niff_compiled_envelope *env = pose ? niff_envelope_compile(f, 0, NULL, &err) : NULL;
    if (!env) {
        fprintf(stderr, "bench_eval: %s\n", err.message);
        return 1;
    }
    float *out = malloc(niff_envelope_output_floats(env) * sizeof(float));
    if (!out) return 1;
    uint32_t vtx = 0;
    for (uint32_t k = 0; k < env->part_num; k++) vtx += env->part[k].vtx_num;

    /* calibrate: enough calls per batch to fill seconds / BATCHES */
    long calls = 1;
    while (calls < (1L << 26)) {
        double t0 = now();
        for (long i = 0; i < calls; i++) {
            niff_pose_set_time(pose, (float)(i % 60));
            niff_pose_update(pose);
            niff_envelope_evaluate(env, pose->world, out);
        }
        if (now() - t0 >= seconds / BATCHES) break;
        calls *= 2;
    }
    double tp = measure(pose, env, out, DO_POSE, calls);
    double te = measure(pose, env, out, DO_ENVELOPE, calls);
    double tb = measure(pose, env, out, DO_POSE | DO_ENVELOPE, calls);
    printf("env_animal: %u nodes, %u envelope vertices, output buffer %zu floats\n",
           (unsigned)pose->node_num, (unsigned)vtx, niff_envelope_output_floats(env));
    printf("  pose      %8.3f us/frame\n", tp * 1e6);
    printf("  envelope  %8.3f us/frame  (%.1f Mvert/s)\n", te * 1e6, (double)vtx / te * 1e-6);
    printf("  both      %8.3f us/frame  (%.0f frames/s)\n\n", tb * 1e6, 1.0 / tb);
    free(out);
    niff_envelope_free(env);
    niff_pose_free(pose);
    niff_free(f);
    return 0;
}

/* ------------------------------------------------------------ flat in time */

/* The last key frame of any AnimGroup (FULL Anims: anim_num - 1), and the
 * number of keys. */
static uint32_t clip_end(const niff_file *f, unsigned long *keys)
{
    uint32_t end = 0;
    *keys = 0;
    for (uint32_t i = 0; i < f->anim_list.anim_group_num; i++) {
        const niff_anim_group *g = &f->anim_list.anim_group[i];
        *keys += g->anim_num;
        for (uint32_t k = 0; k < g->anim_num; k++)
            if (g->anim[k].key > end) end = g->anim[k].key;
        if (g->anim_type == 2 && g->anim_num > end) end = g->anim_num - 1; /* FULL */
#define LAST(member)                                            \
    do {                                                        \
        *keys += g->member##_num;                               \
        for (uint32_t k = 0; k < g->member##_num; k++)          \
            if (g->member[k].key > end) end = g->member[k].key; \
    } while (0)
        LAST(rotate_x);
        LAST(rotate_y);
        LAST(rotate_z);
        LAST(translation);
        LAST(classical_scale);
        LAST(unique_scale);
        LAST(rotate_axis);
        LAST(orientation_xy);
#undef LAST
    }
    return end;
}

/* `calls` poses cycling over WINDOW frames (one every 0.5) from `from`. */
static double poses(niff_pose *pose, double from, long calls)
{
    double t0 = now();
    for (long i = 0; i < calls; i++) {
        niff_pose_set_time(pose, (float)(from + 0.5 * (double)(i % (2 * WINDOW))));
        niff_pose_update(pose);
    }
    sink = pose->world[0].m[0][3];
    return (now() - t0) / (double)calls;
}

static double window_start(uint32_t end, int last)
{
    return last && end > WINDOW ? (double)(end - WINDOW) : 0.0;
}

static void flat(const char *path, double seconds)
{
    niff_error err;
    niff_file *f = niff_read_file(path, NULL, &err);
    niff_pose *pose = f ? niff_pose_create(f, NULL, &err) : NULL;
    const char *name = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
    if (!pose) {
        printf("%-18s not measured: %s\n", name, err.message);
        niff_free(f);
        return;
    }
    unsigned long keys;
    uint32_t end = clip_end(f, &keys);
    long calls = 1;
    while (calls < (1L << 24) &&
           poses(pose, window_start(end, 1), calls) * (double)calls < seconds / (2 * BATCHES))
        calls *= 2;
    double first[BATCHES], last[BATCHES];
    for (int b = 0; b < BATCHES; b++) {
        first[b] = poses(pose, window_start(end, 0), calls);
        last[b] = poses(pose, window_start(end, 1), calls);
    }
    double tf = median(first, BATCHES), tl = median(last, BATCHES);
    printf("%-18s %5u %8lu %6u %10.3f %10.3f %6.2f\n", name, (unsigned)pose->node_num, keys,
           (unsigned)end, tf * 1e6, tl * 1e6, tl / tf);
    niff_pose_free(pose);
    niff_free(f);
}

static int poses_only(const char *path, const char *which, long calls)
{
    niff_error err;
    niff_file *f = niff_read_file(path, NULL, &err);
    niff_pose *pose = f ? niff_pose_create(f, NULL, &err) : NULL;
    unsigned long keys;
    if (!pose) {
        fprintf(stderr, "bench_eval: %s: %s\n", path, err.message);
        niff_free(f);
        return 1;
    }
    poses(pose, window_start(clip_end(f, &keys), strcmp(which, "last") == 0), calls);
    niff_pose_free(pose);
    niff_free(f);
    return 0;
}

int main(int argc, char **argv)
{
    static const char *const real[] = {REAL "env_animal.niff", REAL "kirikobu.niff",
                                       REAL "pump.nif"};
    if (argc == 5 && strcmp(argv[1], "--poses") == 0)
        return poses_only(argv[2], argv[3], atol(argv[4]));
    double seconds = argc > 1 ? atof(argv[1]) : 0.2;
    if (animal(seconds)) return 1;
    printf("pose (set_time + update) over the first and the last %d frames, medians of %d\n",
           WINDOW, BATCHES);
    printf("%-18s %5s %8s %6s %10s %10s %6s\n", "file", "nodes", "keys", "frames", "first us",
           "last us", "last/first");
    for (size_t i = 0; i < sizeof real / sizeof real[0]; i++) flat(real[i], seconds);
    for (int i = 2; i < argc; i++) flat(argv[i], seconds);
    return 0;
}
