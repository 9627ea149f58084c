/* niff_pose on the real files of ../shared/real.
 *
 * env_animal.niff: every node's world matrix at 33 frames is pinned in
 * tests/golden/env_animal_world.txt (written by this program with
 * --write-golden before the pose rules of issue 9 changed): the file has a
 * plain IK chain (no constraint on Joint0, an Effector that carries its own
 * goal, joint lengths equal to the Joints' translations, no unique scale),
 * for which the N64 runtime's rules and niff's earlier ones agree, and
 * Nintendo's own runtime was checked against these poses.
 *
 * A missing ../shared file fails under CI=true and skips elsewhere
 * (SKIP_SHARED). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "niff/eval.h"
#include "niff/niff.h"
#include "test.h"
#include "test_util.h"

#define ANIMAL        NIFF_SHARED_DIR "/real/env_animal.niff"
#define ANIMAL_GOLDEN NIFF_SOURCE_DIR "/tests/golden/env_animal_world.txt"

/* The frames pinned: every second frame, the last one and two between keys. */
static int pinned_frames(float *frames)
{
    int n = 0;
    for (int t = 0; t <= 58; t += 2) frames[n++] = (float)t;
    frames[n++] = 59.0f;
    frames[n++] = 12.5f;
    frames[n++] = 33.25f;
    return n;
}

/* The file at path (*missing set when it is absent). */
static niff_file *read_real(const char *path, int *missing)
{
    niff_error err;
    FILE *probe = fopen(path, "rb");
    *missing = probe == NULL;
    if (!probe) return NULL;
    fclose(probe);
    niff_file *f = niff_read_file(path, NULL, &err);
    if (!f) TEST_FAIL_("reading %s: %s", path, err.message);
    return f;
}

#define READ_REAL(f, path)                            \
    do {                                              \
        int missing_;                                 \
        (f) = read_real((path), &missing_);           \
        if (missing_) SKIP_SHARED(path " is absent"); \
        if (!(f)) return;                             \
    } while (0)

/* Writes the golden table: "frame node m00 m01 ... m23" per line. */
static int write_golden(const char *out_path)
{
    niff_error err;
    niff_file *f = niff_read_file(ANIMAL, NULL, &err);
    if (!f) {
        fprintf(stderr, "%s: %s\n", ANIMAL, err.message);
        return 2;
    }
    niff_pose *p = niff_pose_create(f, NULL, &err);
    FILE *fp = fopen(out_path, "w");
    if (!p || !fp) return 2;
    float frames[40];
    int n = pinned_frames(frames);
    fprintf(fp, "# env_animal.niff: frame, node id, world matrix rows (niff pose, 3x4)\n");
    for (int k = 0; k < n; k++) {
        niff_pose_set_time(p, frames[k]);
        niff_pose_update(p);
        for (uint32_t id = 0; id < p->node_num; id++) {
            fprintf(fp, "%g %u", frames[k], (unsigned)id);
            for (int r = 0; r < 3; r++)
                for (int c = 0; c < 4; c++) fprintf(fp, " %.9g", p->world[id].m[r][c]);
            fputc('\n', fp);
        }
    }
    niff_pose_free(p);
    niff_free(f);
    return fclose(fp) == 0 ? 0 : 2;
}

/* env_animal's poses are those of the golden table, to 2e-5 (the model is
 * 20 units tall: float rounding of a different but equivalent formula). */
static void test_animal_poses_pinned(void)
{
    niff_file *f;
    niff_error err;
    READ_REAL(f, ANIMAL);
    char *text = read_file(ANIMAL_GOLDEN, NULL);
    CHECK(text != NULL);
    niff_pose *p = niff_pose_create(f, NULL, &err);
    CHECK(p != NULL);
    if (!text || !p) {
        free(text);
        niff_pose_free(p);
        niff_free(f);
        return;
    }
    CHECK_EQ_U32(p->warning_num, 0);
    float frames[40];
    int n = pinned_frames(frames), lines = 0, bad = 0;
    double worst = 0.0;
    const char *s = strchr(text, '\n');
    for (int k = 0; k < n && s; k++) {
        niff_pose_set_time(p, frames[k]);
        niff_pose_update(p);
        for (uint32_t id = 0; id < p->node_num && s; id++) {
            char *end;
            double frame = strtod(s + 1, &end);
            unsigned long node = strtoul(end, &end, 10);
            if (frame != (double)frames[k] || node != id) {
                TEST_FAIL_("golden line %d: frame %g node %lu, want %g %u", lines + 2, frame, node,
                           frames[k], (unsigned)id);
                bad++;
                break;
            }
            for (int r = 0; r < 3; r++)
                for (int c = 0; c < 4; c++) {
                    double want = strtod(end, &end), got = p->world[id].m[r][c];
                    double d = fabs(got - want);
                    if (d > worst) worst = d;
                    if (!(d <= 2e-5) && bad++ < 10)
                        TEST_FAIL_("frame %g %s \"%s\" m[%d][%d]: got %.7f, want %.7f", frames[k],
                                   niff_node_kind_name(f, id), niff_node_name(f, id), r, c, got,
                                   want);
                }
            lines++;
            s = strchr(end, '\n');
        }
    }
    CHECK_EQ_INT(lines, n * (int)p->node_num);
    printf("env_animal: %d pinned world matrices, largest difference %.3g\n", lines, worst);
    free(text);
    niff_pose_free(p);
    niff_free(f);
}

int main(int argc, char **argv)
{
    if (argc == 3 && strcmp(argv[1], "--write-golden") == 0) return write_golden(argv[2]);
    RUN(test_animal_poses_pinned);
    return test_summary();
}
