/* niff_pose on the real files of ../shared/real.
 *
 * env_animal.niff: every node's world matrix at 33 frames is pinned in
 * tests/golden/env_animal_world.txt (written by this program with
 * --write-golden animal before the pose rules of issue 9 changed): the file has a
 * plain IK chain (no constraint on Joint0, an Effector that carries its own
 * goal, joint lengths equal to the Joints' translations, no unique scale),
 * for which the N64 runtime's rules and niff's earlier ones agree, and
 * Nintendo's own runtime was checked against these poses.
 *
 * kirikobu.niff: its chain (Joint0 with an UpVector constraint, Joint1 at
 * 1.8 while joint_length0 says 1.908, Joint1 scaled 0.74) is set to the goal
 * and up point its recovered bind pose puts it at, and the WeightedPart
 * copies then coincide: to 1e-3 of the model size (they are 1.09 apart at
 * frame 0). At every frame of its clip the knee is where the spec's two
 * bones (the declared joint_length0 and joint_length1, issue 20) put it
 * between the chain root and the goal, and every node's world matrix at 46
 * frames is pinned in tests/golden/kirikobu_world.txt (written by this
 * program with --write-golden kirikobu after that fix).
 *
 * Both: an update that computes only the nodes whose inputs changed gives
 * what a full one gives, bit for bit, over a walk through the clip.
 *
 * A missing ../shared file fails with NIFF_REQUIRE_REAL=1 and skips elsewhere
 * (SKIP_SHARED). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "niff/eval.h"
#include "niff/niff.h"
#include "test.h"
#include "test_util.h"

#define ANIMAL          NIFF_SHARED_DIR "/real/env_animal.niff"
#define KIRIKOBU        NIFF_SHARED_DIR "/real/kirikobu.niff"
#define ANIMAL_GOLDEN   NIFF_SOURCE_DIR "/tests/golden/env_animal_world.txt"
#define KIRIKOBU_GOLDEN NIFF_SOURCE_DIR "/tests/golden/kirikobu_world.txt"

#define MAX_PINNED 64

/* env_animal's frames pinned: every second frame, the last one and two
 * between keys. */
static int animal_frames(float *frames)
{
    int n = 0;
    for (int t = 0; t <= 58; t += 2) frames[n++] = (float)t;
    frames[n++] = 59.0f;
    frames[n++] = 12.5f;
    frames[n++] = 33.25f;
    return n;
}

/* kirikobu's (a clip of 160 frames): every fourth, frames 1-3 (the leg
 * nearly straight), the last one and two between keys. */
static int kirikobu_frames(float *frames)
{
    int n = 0;
    for (int t = 0; t <= 156; t += 4) frames[n++] = (float)t;
    for (int t = 1; t <= 3; t++) frames[n++] = (float)t;
    frames[n++] = 159.0f;
    frames[n++] = 2.5f;
    frames[n++] = 77.25f;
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

/* Writes the golden table of the file at path: "frame node m00 m01 ...
 * m23" per line. */
static int write_golden(const char *path, int (*frames_of)(float *), const char *out_path)
{
    niff_error err;
    niff_file *f = niff_read_file(path, NULL, &err);
    if (!f) {
        fprintf(stderr, "%s: %s\n", path, err.message);
        return 2;
    }
    niff_pose *p = niff_pose_create(f, NULL, &err);
    FILE *fp = fopen(out_path, "w");
    if (!p || !fp) return 2;
    float frames[MAX_PINNED];
    int n = frames_of(frames);
    const char *base = strrchr(path, '/');
    fprintf(fp, "# %s: frame, node id, world matrix rows (niff pose, 3x4)\n",
            base ? base + 1 : path);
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

/* The leg's stretch: |ChainRoot -> Effector| / (joint_length0 +
 * joint_length1), 1 when straight. */
static double leg_reach(const niff_file *f, const niff_pose *p)
{
    uint32_t root = niff_node_id(f, NIFF_TAG_CHAIN_ROOT_LIST, 0);
    uint32_t eff = niff_node_id(f, NIFF_TAG_EFFECTOR_LIST, 0);
    double d = 0;
    for (int r = 0; r < 3; r++) {
        double v = p->world[eff].m[r][3] - p->world[root].m[r][3];
        d += v * v;
    }
    return sqrt(d) /
           ((double)f->joint_list.joint[0].joint_length + f->joint_list.joint[1].joint_length);
}

/* Compares p's world matrices at the frames of frames_of with the golden
 * table at golden: tol(f, p) is the tolerance at the current frame. *worst
 * gets the largest difference where tol is below 1e-4, *worst_loose where
 * it is not. Returns the lines compared. */
static int compare_golden(const niff_file *f, niff_pose *p, const char *golden,
                          int (*frames_of)(float *),
                          double (*tol_of)(const niff_file *, const niff_pose *), double *worst,
                          double *worst_loose)
{
    char *text = read_file(golden, NULL);
    CHECK(text != NULL);
    if (!text) return 0;
    float frames[MAX_PINNED];
    int n = frames_of(frames), lines = 0, bad = 0;
    const char *s = strchr(text, '\n');
    *worst = *worst_loose = 0.0;
    for (int k = 0; k < n && s; k++) {
        niff_pose_set_time(p, frames[k]);
        niff_pose_update(p);
        double tol = tol_of(f, p);
        for (uint32_t id = 0; id < p->node_num && s; id++) {
            char *end;
            double frame = strtod(s + 1, &end);
            unsigned long node = strtoul(end, &end, 10);
            if (frame != (double)frames[k] || node != id) {
                TEST_FAIL_("%s line %d: frame %g node %lu, want %g %u", golden, lines + 2, frame,
                           node, frames[k], (unsigned)id);
                bad++;
                break;
            }
            for (int r = 0; r < 3; r++)
                for (int c = 0; c < 4; c++) {
                    double want = strtod(end, &end), got = p->world[id].m[r][c];
                    double d = fabs(got - want);
                    if (d > *worst && tol < 1e-4) *worst = d;
                    if (d > *worst_loose && tol > 1e-4) *worst_loose = d;
                    if (!(d <= tol) && bad++ < 10)
                        TEST_FAIL_("frame %g %s \"%s\" m[%d][%d]: got %.7f, want %.7f", frames[k],
                                   niff_node_kind_name(f, id), niff_node_name(f, id), r, c, got,
                                   want);
                }
            lines++;
            s = strchr(end, '\n');
        }
    }
    CHECK_EQ_INT(lines, n * (int)p->node_num);
    free(text);
    return lines;
}

/* env_animal's poses are those of the golden table, to 2e-5 (the model is
 * 22 units tall: float rounding of a different but equivalent formula),
 * except where the leg is within 1e-3 of straight (frames 8-34 of the
 * jump). There the knee is ill-conditioned (a relative change δ of the
 * root-goal distance moves it by about L·sqrt(2δ)), and the earlier solver,
 * which took the goal into the ChainRoot's space through a float inverse,
 * differs from the runtime's formula in double by up to 0.0017: the test
 * allows 2e-3 there (1e-4 of the model size). */
static double animal_tolerance(const niff_file *f, const niff_pose *p)
{
    return leg_reach(f, p) > 1 - 1e-3 ? 2e-3 : 2e-5;
}

static void test_animal_poses_pinned(void)
{
    niff_file *f;
    niff_error err;
    double worst, worst_straight;
    READ_REAL(f, ANIMAL);
    niff_pose *p = niff_pose_create(f, NULL, &err);
    CHECK(p != NULL);
    if (p) {
        CHECK_EQ_U32(p->warnings.diag_num, 0);
        int lines = compare_golden(f, p, ANIMAL_GOLDEN, animal_frames, animal_tolerance, &worst,
                                   &worst_straight);
        printf("env_animal: %d pinned world matrices, largest difference %.3g (leg within 1e-3 "
               "of straight: %.3g)\n",
               lines, worst, worst_straight);
    }
    niff_pose_free(p);
    niff_free(f);
}

/* kirikobu's table was written by the pose it pins: what may differ is a
 * platform's libm in the last float bit (the coordinates are below 6, a
 * float step 4.8e-7 there). */
static double kirikobu_tolerance(const niff_file *f, const niff_pose *p)
{
    (void)f, (void)p;
    return 1e-6;
}

/* Column c of m as a vector, and its length. */
static double column_of(const niff_mat34 *m, int c, double v[3])
{
    for (int r = 0; r < 3; r++) v[r] = m->m[r][c];
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/* Where kirikobu's bind pose puts its chain: the goal at the end of Joint1's
 * bone (Joint1's bind position + L1 along its bind X axis, L1 =
 * joint_length1 · Joint1's scale), and an up point one unit from Joint0 on
 * the side away from the knee (Joint1 is DOWN: the knee bends away from
 * the up object). */
static void kirikobu_bind_targets(const niff_file *f, const niff_bind_pose *b, const niff_pose *p,
                                  float goal[3], float up[3])
{
    uint32_t j0 = niff_node_id(f, NIFF_TAG_JOINT_LIST, 0),
             j1 = niff_node_id(f, NIFF_TAG_JOINT_LIST, 1);
    double x[3], r[3], k[3], e[3], kp[3], len = column_of(&b->world[j1], 0, x);
    double l1 = f->joint_list.joint[1].joint_length;
    (void)p;
    for (int i = 0; i < 3; i++) {
        r[i] = b->world[j0].m[i][3];
        k[i] = b->world[j1].m[i][3] - r[i];
        e[i] = k[i] + l1 * x[i] / len;
        goal[i] = (float)(r[i] + e[i]);
    }
    double el = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    double kd = (k[0] * e[0] + k[1] * e[1] + k[2] * e[2]) / el, kl = 0;
    for (int i = 0; i < 3; i++) kp[i] = k[i] - kd * e[i] / el, kl += kp[i] * kp[i];
    kl = sqrt(kl);
    for (int i = 0; i < 3; i++) up[i] = (float)(r[i] - kp[i] / kl);
}

static void test_kirikobu_reaches_its_bind_pose(void)
{
    niff_file *f;
    niff_error err;
    niff_copy_spread sp;
    READ_REAL(f, KIRIKOBU);
    niff_pose *p = niff_pose_create(f, NULL, &err);
    niff_bind_pose *b = niff_bind_pose_recover(f, NULL, &err);
    CHECK(p != NULL && b != NULL);
    if (!p || !b) {
        niff_bind_pose_free(b);
        niff_pose_free(p);
        niff_free(f);
        return;
    }
    CHECK_EQ_U32(p->warnings.diag_num, 0);
    uint32_t j0 = niff_node_id(f, NIFF_TAG_JOINT_LIST, 0),
             eff = niff_node_id(f, NIFF_TAG_EFFECTOR_LIST, 0);
    uint32_t root = niff_node_id(f, NIFF_TAG_CHAIN_ROOT_LIST, 0);
    CHECK_EQ_INT(niff_copy_spread_measure(f, p->world, NULL, &sp, &err), 0);
    printf("kirikobu frame 0: copies max %.4g rms %.4g (%.3g of the model size %.4g)\n", sp.max,
           sp.rms, sp.max_relative, sp.model_size);
    CHECK(sp.max > 0.5);
    float goal[3], up[3];
    kirikobu_bind_targets(f, b, p, goal, up);
    CHECK_EQ_INT(niff_pose_set_ik_goal(p, eff, goal), 1);
    CHECK_EQ_INT(niff_pose_set_ik_up(p, root, up), 1);
    niff_pose_update(p);
    CHECK_EQ_INT(niff_copy_spread_measure(f, p->world, NULL, &sp, &err), 0);
    printf("kirikobu at the bind pose's goal (%.9g, %.9g, %.9g) and up point (%.9g, %.9g, %.9g): "
           "copies max %.3g rms %.3g (%.3g / %.3g of the model size %.4g)\n",
           goal[0], goal[1], goal[2], up[0], up[1], up[2], sp.max, sp.rms, sp.max_relative,
           sp.rms_relative, sp.model_size);
    CHECK_EQ_U64(sp.pair_num, 129);
    CHECK(sp.max_relative < 1e-3);
    /* the joint stretch: Joint0's X axis 1.908 / 1.8 = 1.06 long, as in the
     * bind data; Joint1's 0.74 · 1.06 */
    double v[3];
    CHECK_NEAR(column_of(&p->world[j0], 0, v), 1.908 / 1.8, 1e-5);
    CHECK_NEAR(column_of(&b->world[j0], 0, v), 1.908 / 1.8, 1e-4);
    CHECK_NEAR(column_of(&p->world[j0 + 1], 0, v), 0.74 * 1.908 / 1.8, 1e-5);
    CHECK_NEAR(column_of(&b->world[j0 + 1], 0, v), 0.74 * 1.908 / 1.8, 1e-4);
    /* the same through the CLI's --ik-goal and --ik-up */
    if (NIFF_CLI_PATH[0]) {
        char g[128], u[128];
        snprintf(g, sizeof g, "eff11=%.9g,%.9g,%.9g", goal[0], goal[1], goal[2]);
        snprintf(u, sizeof u, "chn11=%.9g,%.9g,%.9g", up[0], up[1], up[2]);
        run_result r = run_cli(ARGS("pose", KIRIKOBU, "--ik-goal", g, "--ik-up", u, "--json"));
        CHECK_EQ_INT(r.status, 0);
        const char *rel = r.out.data ? strstr(r.out.data, "\"copy_spread\":") : NULL;
        rel = rel ? strstr(rel, "\"max_relative\":") : NULL;
        CHECK(rel != NULL);
        if (rel) CHECK(strtod(rel + strlen("\"max_relative\":"), NULL) < 1e-3);
        run_free(&r);
        r = run_cli(ARGS("pose", KIRIKOBU, "--ik-goal", "kirikabu_1=1,2,3", "--json"));
        CHECK_EQ_INT(r.status, 2);
        run_free(&r);
    }
    niff_bind_pose_free(b);
    niff_pose_free(p);
    niff_free(f);
}

/* The world position of the node a constraint names (kind, index). */
static void constraint_target(const niff_file *f, const niff_pose *p, uint32_t kind, uint32_t index,
                              double out[3])
{
    uint32_t id = niff_node_id(f, kind, index);
    for (int r = 0; r < 3; r++) out[r] = id < p->node_num ? p->world[id].m[r][3] : NAN;
}

static double dist3(const double a[3], const double b[3])
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                (a[2] - b[2]) * (a[2] - b[2]));
}

/* At every frame of kirikobu's clip: the thigh is joint_length0 (1.908) and
 * the shin joint_length1 (1.41192) long, the Effector on its POSITION goal
 * (the goal is 3.27 from the root at frame 0, within L0 + L1 = 3.32: a
 * standing leg), and the knee in the plane through the root, the goal and
 * the UpVector object, on the side away from it (Joint1 is DOWN). Those
 * fix the knee. Before issue 20 the shin was 1.045 (joint_length1 · 0.74)
 * and the goal out of reach for frames 0-14. */
static void test_kirikobu_knee_every_frame(void)
{
    niff_file *f;
    niff_error err;
    READ_REAL(f, KIRIKOBU);
    niff_pose *p = niff_pose_create(f, NULL, &err);
    CHECK(p != NULL);
    if (!p) {
        niff_free(f);
        return;
    }
    uint32_t root = niff_node_id(f, NIFF_TAG_CHAIN_ROOT_LIST, 0),
             j1 = niff_node_id(f, NIFF_TAG_JOINT_LIST, 1),
             eff = niff_node_id(f, NIFF_TAG_EFFECTOR_LIST, 0);
    const niff_anim_group *ge = &f->anim_list.anim_group[f->effector_list.effector[0].anim_index];
    const niff_anim_group *g0 = &f->anim_list.anim_group[f->joint_list.joint[0].anim_index];
    double l0 = f->joint_list.joint[0].joint_length, l1 = f->joint_list.joint[1].joint_length;
    double worst_len = 0, worst_goal = 0, worst_plane = 0, reach_min = 1e9, reach_max = 0;
    int frames = 0, away = 0, bad = 0;
    CHECK_NEAR(l0, 1.908, 1e-6);
    CHECK_NEAR(l1, 1.41192, 1e-5);
    for (int t = 0; t < 160; t++, frames++) {
        double r[3], k[3], e[3], g[3], u[3], rg[3], ru[3], n[3], rk[3];
        niff_pose_set_time(p, (float)t);
        niff_pose_update(p);
        for (int i = 0; i < 3; i++) {
            r[i] = p->world[root].m[i][3];
            k[i] = p->world[j1].m[i][3];
            e[i] = p->world[eff].m[i][3];
        }
        if (ge->use_animation_channel & NIFF2_ANIM_CHANNEL_POSITION_CONSTRAINT)
            constraint_target(f, p, ge->kind_of_position_constraint_node,
                              ge->position_constraint_node, g);
        else /* the Effector's translation, read as a world position */
            for (int i = 0; i < 3; i++) g[i] = p->local[eff].translate[i];
        constraint_target(f, p, g0->kind_of_upvector_constraint_node, g0->upvector_constraint_node,
                          u);
        double d0 = fabs(dist3(r, k) - l0), d1 = fabs(dist3(k, e) - l1), dg = dist3(e, g);
        double reach = dist3(r, g) / (l0 + l1);
        worst_len = fmax(worst_len, fmax(d0, d1));
        worst_goal = fmax(worst_goal, dg);
        reach_min = fmin(reach_min, reach), reach_max = fmax(reach_max, reach);
        for (int i = 0; i < 3; i++) rg[i] = g[i] - r[i], ru[i] = u[i] - r[i], rk[i] = k[i] - r[i];
        n[0] = rg[1] * ru[2] - rg[2] * ru[1];
        n[1] = rg[2] * ru[0] - rg[0] * ru[2];
        n[2] = rg[0] * ru[1] - rg[1] * ru[0];
        double nl = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        double plane = fabs(rk[0] * n[0] + rk[1] * n[1] + rk[2] * n[2]) / nl;
        worst_plane = fmax(worst_plane, plane);
        /* the up point's and the knee's offsets from the root-goal line */
        double rgl = sqrt(rg[0] * rg[0] + rg[1] * rg[1] + rg[2] * rg[2]), side = 0;
        double ku = (rk[0] * rg[0] + rk[1] * rg[1] + rk[2] * rg[2]) / (rgl * rgl),
               uu = (ru[0] * rg[0] + ru[1] * rg[1] + ru[2] * rg[2]) / (rgl * rgl);
        for (int i = 0; i < 3; i++) side += (rk[i] - ku * rg[i]) * (ru[i] - uu * rg[i]);
        away += side < 0;
        if (!(d0 < 1e-5 && d1 < 1e-5 && dg < 1e-5 && plane < 1e-5 && side < 0) && bad++ < 10)
            TEST_FAIL_("frame %d: thigh %.6f shin %.6f (want %.6f %.6f), Effector %.3g from "
                       "its goal, knee %.3g off the plane, side %.3g",
                       t, dist3(r, k), dist3(k, e), l0, l1, dg, plane, side);
    }
    CHECK_EQ_INT(away, frames);
    CHECK(reach_max < 1.0);
    printf("kirikobu: %d frames, bones within %.3g of joint_length0/1, Effector within %.3g of its "
           "goal, knee within %.3g of the plane; goal %.4f .. %.4f of L0 + L1 from the root\n",
           frames, worst_len, worst_goal, worst_plane, reach_min, reach_max);
    niff_pose_free(p);
    niff_free(f);
}

static void test_kirikobu_poses_pinned(void)
{
    niff_file *f;
    niff_error err;
    double worst, unused;
    READ_REAL(f, KIRIKOBU);
    niff_pose *p = niff_pose_create(f, NULL, &err);
    CHECK(p != NULL);
    if (p) {
        CHECK_EQ_U32(p->warnings.diag_num, 0);
        int lines = compare_golden(f, p, KIRIKOBU_GOLDEN, kirikobu_frames, kirikobu_tolerance,
                                   &worst, &unused);
        CHECK_EQ_INT(lines, 46 * 11);
        printf("kirikobu: %d pinned world matrices, largest difference %.3g\n", lines, worst);
    }
    niff_pose_free(p);
    niff_free(f);
}

/* niff_pose_update computes only the nodes whose inputs changed (pose.c):
 * a pose walked through a clip forwards (in whole and in small steps),
 * backwards, over the same frame twice, with an override set and cleared, gives at every step the
 * world matrices bit for bit of a pose that computes every node (its flags changed by a bit no rule
 * reads, which makes the update a full one). */
static void check_incremental(const niff_file *f)
{
    niff_error err;
    static const float frames[] = {0,  1,  2, 2, 2.5f,  3.25f, 40,    39,    12.5f, 12.5f,
                                   58, 59, 0, 7, 7.37f, 7.74f, 8.11f, 8.48f, 30};
    const float turn[3] = {0.3f, -0.2f, 0.1f};
    int differ = 0;
    niff_pose *a = niff_pose_create(f, NULL, &err);
    CHECK(a != NULL);
    for (size_t i = 0; a && i < sizeof frames / sizeof frames[0]; i++) {
        niff_pose *b = niff_pose_create(f, NULL, &err);
        CHECK(b != NULL);
        if (!b) break;
        if (i == 5 || i == 6) { /* an override on the first Obj with a parent, then cleared */
            for (uint32_t n = 0; n < a->node_num; n++)
                if (a->parent[n] != NIFF_NONE) {
                    niff_pose_set_rotate(a, n, turn);
                    niff_pose_set_rotate(b, n, turn);
                    break;
                }
        }
        if (i == 7) niff_pose_clear_overrides(a);
        niff_pose_set_time(a, frames[i]);
        niff_pose_update(a);
        b->flags |= 1u << 31;
        niff_pose_set_time(b, frames[i]);
        niff_pose_update(b);
        differ += memcmp(a->world, b->world, a->node_num * sizeof a->world[0]) != 0;
        /* sampling tries the segment it found last first (anim.c): the same locals */
        differ += memcmp(a->local, b->local, a->node_num * sizeof a->local[0]) != 0;
        niff_pose_free(b);
    }
    CHECK_EQ_INT(differ, 0);
    niff_pose_free(a);
}

static void test_incremental_updates(void)
{
    niff_file *f;
    READ_REAL(f, ANIMAL);
    check_incremental(f);
    niff_free(f);
    READ_REAL(f, KIRIKOBU);
    check_incremental(f);
    niff_free(f);
}

int main(int argc, char **argv)
{
    /* --write-golden animal|kirikobu OUT */
    if (argc == 4 && strcmp(argv[1], "--write-golden") == 0) {
        if (strcmp(argv[2], "animal") == 0) return write_golden(ANIMAL, animal_frames, argv[3]);
        if (strcmp(argv[2], "kirikobu") == 0)
            return write_golden(KIRIKOBU, kirikobu_frames, argv[3]);
        return 2;
    }
    if (make_tmpdir("niff_test_pose_real") != 0) return 2;
    RUN(test_animal_poses_pinned);
    RUN(test_kirikobu_reaches_its_bind_pose);
    RUN(test_kirikobu_knee_every_frame);
    RUN(test_kirikobu_poses_pinned);
    RUN(test_incremental_updates);
    remove_tmpdir();
    return test_summary();
}
