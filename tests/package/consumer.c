/* A program built on the installed niff package, the way a user builds one:
 *   cc consumer.c $(pkg-config --cflags --libs niff)
 * or with CMake's find_package(niff) and niff::niff (tests/package/run.sh
 * does both, against a static and a shared libniff). It reads arm.niff,
 * checks it, bends the elbow 90 degrees about Z, deforms the envelope and
 * compares one vertex with the value worked out by hand, so the link needs
 * the reader, the checker and the evaluator of the library, and libm for
 * the library's sake only.
 * Exit 0 and one line "ok ..." when all is as expected. */
#include <stdio.h>
#include <stdlib.h>

#include <niff/check.h>
#include <niff/eval.h>
#include <niff/niff.h>

/* No libm here: what the link needs of it, libniff needs. */
static int near(float a, float b)
{
    return a - b < 1e-5f && b - a < 1e-5f;
}

int main(int argc, char **argv)
{
    niff_error err;
    if (argc != 2) {
        fprintf(stderr, "usage: consumer arm.niff\n");
        return 2;
    }
    niff_file *f = niff_read_file(argv[1], NULL, &err);
    if (!f) {
        fprintf(stderr, "%s: %s\n", argv[1], err.message);
        return 1;
    }
    niff_check_result r;
    niff_check(f, NULL, &r);
    unsigned problems = r.error_num + r.warning_num;
    niff_check_result_free(&r);

    /* The forearm's first vertex is (3, 0.5, 0) in the world, (1, 0.5, 0) from
     * the elbow at (2, 0, 0); a quarter turn about the elbow's Z takes it to
     * (2 - 0.5, 1, 0). examples/README.md describes the model. */
    niff_pose *pose = niff_pose_create(f, NULL, &err);
    niff_compiled_envelope *env = niff_envelope_compile(f, 0, NULL, &err);
    float *out = env ? malloc(niff_envelope_output_floats(env) * sizeof *out) : NULL;
    if (!pose || !env || !out) {
        fprintf(stderr, "%s: %s\n", argv[1], err.message);
        return 1;
    }
    const float quarter[3] = {0.0f, 0.0f, 1.57079632679489662f};
    niff_pose_set_rotate(pose, niff_node_find(f, "elbow"), quarter);
    niff_pose_update(pose);
    niff_envelope_evaluate(env, pose->world, out);
    const niff_eval_part *p = niff_envelope_part(env, NIFF_TAG_FULL_WEIGHTED_PART, 1);
    float x = out[p->x], y = out[p->y], z = out[p->z];
    int ok = problems == 0 && near(x, 1.5f) && near(y, 1.0f) && near(z, 0.0f);
    printf("%s libniff %s: %u diagnostics, forearm vertex 0 at %.4f %.4f %.4f\n",
           ok ? "ok" : "FAILED", niff_version_string(), problems, x, y, z);
    free(out);
    niff_envelope_free(env);
    niff_pose_free(pose);
    niff_free(f);
    return ok ? 0 : 1;
}
