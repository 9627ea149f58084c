/* bench_eval: end-to-end evaluation of the real SDK file env_animal.niff
 * through the public API (include/niff/eval.h), per frame:
 *   pose      niff_pose_set_time + niff_pose_update (13 nodes, one IK chain)
 *   envelope  niff_envelope_evaluate (4 FullWeightedParts, 1 WeightedPart
 *             with 4 nodes: 90 vertices and 90 normals)
 *   both      the two together, i.e. one animated frame of the skin
 * Each figure is the median over batches of calls cycling through frames
 * 0-59 (CLOCK_MONOTONIC). The kernels' own throughput on large inputs is
 * bench_skin's job; this shows the fixed costs around them.
 *
 * Usage: bench_eval [seconds_per_measurement]   (default 0.2) */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "niff/eval.h"
#include "niff/niff.h"

#define ANIMAL  NIFF_SHARED_DIR "/real/env_animal.niff"
#define BATCHES 31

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
    qsort(t, BATCHES, sizeof t[0], cmp_double);
    return t[BATCHES / 2];
}

int main(int argc, char **argv)
{
    double seconds = argc > 1 ? atof(argv[1]) : 0.2;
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
    printf("  both      %8.3f us/frame  (%.0f frames/s)\n", tb * 1e6, 1.0 / tb);
    free(out);
    niff_envelope_free(env);
    niff_pose_free(pose);
    niff_free(f);
    return 0;
}
