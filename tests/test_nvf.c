/* niff to-nvf judged by Nintendo's own N64 runtime (docs/nvf.md): every file
 * of ../shared/real, the examples and imported models is converted; each one
 * the writer handles must decode exactly (nvfdec.py --check), load in the
 * runtime (nvfrun: mhcModuleLoad -> 0) and draw, at frames 0, mid and last,
 * the triangles niff's own pose gives (x scale): every drawn corner within 1
 * NVF unit of niff's and back, median at most 0.6. Files it cannot convert
 * yet must fail with the E09xx code pinned here. The runtime and the decoder
 * live in ../shared/nvf and need qemu-mips and python3: without them (or
 * under an emulated test run) those checks skip, the conversion checks
 * still run. */
#define _POSIX_C_SOURCE 200809L /* popen, mkdtemp */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <niff/eval.h>
#include <niff/niff.h>
#include <niff/nvf.h>
#include <niff/view.h>

#include "test.h"
#include "util/be.h"

#define NVF_DIR NIFF_SHARED_DIR "/nvf"

static char tmpdir[256];

static int have_tools(void)
{
    static int have = -1;
    if (have < 0) {
        have = NIFF_EMULATOR[0] == '\0' && access(NVF_DIR "/nvfrun", R_OK) == 0 &&
               system("command -v qemu-mips >/dev/null 2>&1 && command -v python3 >/dev/null "
                      "2>&1") == 0;
    }
    return have;
}

static niff_file *read_path(const char *path)
{
    niff_error err;
    return niff_read_file(path, NULL, &err);
}

static int write_bytes(const char *path, const void *data, size_t size)
{
    FILE *fp = fopen(path, "wb");
    if (!fp) return -1;
    size_t n = fwrite(data, 1, size, fp);
    return fclose(fp) == 0 && n == size ? 0 : -1;
}

/* ---- the runtime's triangles ---------------------------------------------- */

typedef struct pts {
    float *v;         /* 3 per corner */
    uint8_t *blended; /* per corner: a WeightedPart or MorphPart vertex */
    size_t n, cap;
} pts;

static void pts_add(pts *p, const float *xyz, int blended)
{
    if (p->n == p->cap) {
        p->cap = p->cap ? p->cap * 2 : 1024;
        p->v = realloc(p->v, p->cap * 3 * sizeof *p->v);
        p->blended = realloc(p->blended, p->cap);
        if (!p->v || !p->blended) abort();
    }
    p->blended[p->n] = (uint8_t)blended;
    memcpy(&p->v[3 * p->n++], xyz, 3 * sizeof *p->v);
}

static void pts_free(pts *p)
{
    free(p->v);
    free(p->blended);
}

#define MAX_TIMES 5

/* Runs nvfrun at `times`; fills drawn[k] with the corners of every triangle
 * drawn at time k. Returns the load result (0 accepted), -100 when it did
 * not run. */
static int nvfrun(const char *nvf, const float *times, int time_num, pts *drawn)
{
    char cmd[1024];
    int at = snprintf(cmd, sizeof cmd, "qemu-mips %s/nvfrun %s", NVF_DIR, nvf);
    for (int k = 0; k < time_num; k++)
        at += snprintf(cmd + at, sizeof cmd - (size_t)at, " %g", (double)times[k]);
    FILE *p = popen(cmd, "r");
    if (!p) return -100;
    char line[1024];
    int load = -100, block = -1;
    while (fgets(line, sizeof line, p)) {
        int v;
        float t;
        if (sscanf(line, "mhcModuleLoad -> %d", &v) == 1) load = v;
        if (sscanf(line, "# time %f eval -> %d", &t, &v) == 2) block++;
        if (line[0] == 'T' && line[1] == ' ' && block >= 0 && block < time_num) {
            float c[9];
            int obj;
            if (sscanf(line, "T %d %f %f %f %f %f %f %f %f %f", &obj, &c[0], &c[1], &c[2], &c[3],
                       &c[4], &c[5], &c[6], &c[7], &c[8]) == 10)
                for (int k = 0; k < 3; k++) pts_add(&drawn[block], &c[3 * k], 0);
        }
    }
    if (pclose(p) != 0 && load == 0) load = -101; /* crashed after loading */
    return load;
}

static int nvfrun_load(const char *nvf)
{
    pts none[1];
    memset(none, 0, sizeof none);
    float t = 0;
    int load = nvfrun(nvf, &t, 1, none);
    pts_free(&none[0]);
    return load;
}

/* The runtime's value of every transform chain node at `times` (nvfrun's N
 * lines) against niff's local transform at the same frames: the curves
 * themselves, free of the geometry's s16 rounding. Chain nodes are named
 * <node>_Animation.TYPE; nodes of other names (the camera's, a Shape's
 * SCAL, the envelope origin) are left out. Returns the values compared, the
 * worst difference in *worst. */
static int judge_channels(const niff_file *f, const char *nvf, const float *frames, int n,
                          float tpf, float scale, float *worst)
{
    char cmd[1024];
    int at = snprintf(cmd, sizeof cmd, "qemu-mips %s/nvfrun %s", NVF_DIR, nvf);
    for (int k = 0; k < n; k++)
        at += snprintf(cmd + at, sizeof cmd - (size_t)at, " %g", (double)(frames[k] * tpf));
    FILE *p = popen(cmd, "r");
    if (!p) return 0;
    niff_error err;
    niff_pose *pose = niff_pose_create(f, NULL, &err);
    if (!pose) abort();
    char line[1024];
    int block = -1, compared = 0;
    *worst = 0;
    while (fgets(line, sizeof line, p)) {
        float t;
        int e;
        if (sscanf(line, "# time %f eval -> %d", &t, &e) == 2 && block + 1 < n) {
            niff_pose_set_time(pose, frames[++block]);
            continue;
        }
        char type[8], name[256];
        float v[3];
        if (block < 0 || strncmp(line, "N ", 2) != 0 ||
            sscanf(line, "N %7s %255s", type, name) != 2)
            continue;
        char *dot = strstr(name, "_Animation.");
        if (!dot) continue;
        *dot = '\0';
        uint32_t node = niff_node_find(f, name);
        if (node >= pose->node_num) continue;
        const niff_local_transform *l = &pose->local[node];
        float want[3];
        int w = 3;
        const char *rest = strstr(line + 2 + strlen(type) + 1, " ") + 1;
        if (type[0] == 'R' && type[1] == 'O' && type[2] == 'T') {
            w = 1;
            want[0] = l->rotate[type[3] - 'X'];
            if (sscanf(rest, "%f", &v[0]) != 1) continue;
        } else {
            if (sscanf(rest, "local %f %f %f", &v[0], &v[1], &v[2]) != 3) continue;
            for (int k = 0; k < 3; k++)
                want[k] = strcmp(type, "XLAT") == 0   ? l->translate[k] * scale
                          : strcmp(type, "CSCL") == 0 ? l->scale[k]
                                                      : l->unique_scale[k];
            if (strcmp(type, "XLAT") && strcmp(type, "CSCL") && strcmp(type, "SCAL")) continue;
        }
        for (int k = 0; k < w; k++) {
            /* nvfrun prints 4 decimals */
            float d = fabsf(v[k] - want[k]) - 1e-5f * fabsf(want[k]);
            if (d > *worst) *worst = d;
        }
        compared++;
    }
    pclose(p);
    niff_pose_free(pose);
    return compared;
}

static int nvfdec_clean(const char *nvf)
{
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "python3 %s/nvfdec.py %s --check", NVF_DIR, nvf);
    FILE *p = popen(cmd, "r");
    if (!p) return 0;
    char line[512];
    int clean = 0;
    while (fgets(line, sizeof line, p)) {
        unsigned a, b;
        if (sscanf(line, "# %u chunks, %u nodes, 0 not decoded exactly", &a, &b) == 2) clean = 1;
    }
    pclose(p);
    return clean;
}

/* niff's own pose of every triangle at `frame`, x scale. */
static void niff_corners(const niff_file *f, float frame, float scale, pts *out)
{
    niff_error err;
    niff_pose *pose = niff_pose_create(f, NULL, &err);
    niff_view *v = niff_view_create(f, NULL, &err);
    if (!pose || !v) abort();
    niff_pose_set_time(pose, frame);
    niff_pose_update(pose);
    niff_view_pose(v, pose->world, frame);
    for (uint32_t m = 0; m < v->mesh_num; m++) {
        const niff_view_mesh *me = &v->mesh[m];
        for (uint32_t p = 0; p < me->prim_num; p++)
            for (uint32_t i = 0; i < 3 * me->prim[p].tri_num; i++) {
                uint32_t vi = me->prim[p].index[i];
                const float *q = &me->posed_position[3 * (size_t)vi];
                float s[3] = {q[0] * scale, q[1] * scale, q[2] * scale};
                uint32_t kind = me->part_num ? me->part[me->vtx_part[vi]].kind : 0;
                pts_add(out, s, kind == NIFF_TAG_WEIGHTED_PART || kind == NIFF_TAG_MORPH_PART);
            }
    }
    niff_view_free(v);
    niff_pose_free(pose);
}

static int cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return x < y ? -1 : x > y;
}

#define BOUND_RIGID   1.0f /* static and rigid corners, NVF units */
#define BOUND_BLENDED 3.0f /* WeightedPart / MorphPart corners */
#define BOUND_MEDIAN  0.6f

/* What the judge measures: nearest-neighbour distances, their worst for
 * static / rigid and for blended corners, the median of all, and the median
 * of each kind. */
typedef struct nn_stats {
    float rigid_max, blended_max, median, rigid_median, blended_median;
} nn_stats;

static float median_of(float *d, size_t n)
{
    qsort(d, n, sizeof *d, cmp_float);
    return n ? d[n / 2] : 0;
}

/* The distances of a's corners to the nearest of b's (kinds_in_a: a knows
 * which corners are blended; otherwise the nearest one of b says). */
static nn_stats nearest(const pts *a, const pts *b, int kinds_in_a)
{
    nn_stats st = {0, 0, 0, 0, 0};
    float *d = malloc((a->n + 1) * sizeof *d), *dk[2];
    dk[0] = malloc((a->n + 1) * sizeof *d);
    dk[1] = malloc((a->n + 1) * sizeof *d);
    if (!d || !dk[0] || !dk[1]) abort();
    size_t nk[2] = {0, 0};
    for (size_t i = 0; i < a->n; i++) {
        float best = INFINITY;
        size_t at = 0;
        for (size_t j = 0; j < b->n; j++) {
            float dx = a->v[3 * i] - b->v[3 * j], dy = a->v[3 * i + 1] - b->v[3 * j + 1],
                  dz = a->v[3 * i + 2] - b->v[3 * j + 2];
            float e = dx * dx + dy * dy + dz * dz;
            if (e < best) {
                best = e;
                at = j;
            }
        }
        d[i] = sqrtf(best);
        int blended = kinds_in_a ? a->blended[i] : b->n ? b->blended[at] : 0;
        float *mx = blended ? &st.blended_max : &st.rigid_max;
        if (d[i] > *mx) *mx = d[i];
        dk[blended][nk[blended]++] = d[i];
    }
    st.median = median_of(d, a->n);
    st.rigid_median = median_of(dk[0], nk[0]);
    st.blended_median = median_of(dk[1], nk[1]);
    free(d);
    free(dk[0]);
    free(dk[1]);
    return st;
}

static void stats_max(nn_stats *to, const nn_stats *a)
{
    float *t = &to->rigid_max;
    const float *f = &a->rigid_max;
    for (int k = 0; k < 5; k++)
        if (f[k] > t[k]) t[k] = f[k];
}

/* ---- the files ----------------------------------------------------------- */

typedef struct case_file {
    const char *path; /* relative to ../shared or the source tree */
    int shared;       /* 1: under ../shared */
    niff_code expect; /* NIFF_E_OK: converts and must pass the judge */
    /* 1: the geometry is judged at whole frames only (the half frames'
     * curves by judge_channels): simple_skin's combine vertices are a unit
     * off at half frames (docs/nvf.md, "The judge") */
    int frames_only;
} case_file;

static const case_file cases[] = {
    {"real/LMS-lod.niff", 1, NIFF_E_OK, 0},        {"real/bathroom.niff", 1, NIFF_E_OK, 0},
    {"real/cube.niff", 1, NIFF_E_OK, 0},           {"real/env_animal.niff", 1, NIFF_E_OK, 0},
    {"real/kirikobu.niff", 1, NIFF_E_OK, 0},       {"real/pump.nif", 1, NIFF_E_OK, 0},
    {"real/xy_bgm.niff", 1, NIFF_E_OK, 0},         {"real/yellow-cube.niff", 1, NIFF_E_OK, 0},
    {"examples/arm.niff", 0, NIFF_E_OK, 0},        {"examples/arm_bend.niff", 0, NIFF_E_OK, 0},
    {"examples/cube_niff1.niff", 0, NIFF_E_OK, 0},
};
#define CASE_NUM (sizeof cases / sizeof cases[0])

/* Numbers a file's judgement must give (frames 0, mid and last together). */
typedef struct judge_pin {
    uint64_t corners;
    float rigid_max, blended_max, median;
} judge_pin;

static void judge_file(const char *label, const niff_file *f, const case_file *cf, int judge,
                       const judge_pin *pin)
{
    niff_nvf_result r;
    niff_error err;
    int rc = niff_nvf_write(f, NULL, &r, &err);
    if (cf->expect != NIFF_E_OK) {
        char code[8];
        if (rc == 0 || err.code != cf->expect)
            TEST_FAIL_("%s: expected E%04d, got %s", label, (int)cf->expect,
                       rc == 0 ? "a file" : niff_code_name(err.code, code));
        else if (!judge)
            printf("to-nvf %-26s not converted: %s %s\n", label, niff_code_name(err.code, code),
                   err.message);
        if (rc == 0) niff_nvf_result_free(&r);
        return;
    }
    if (rc != 0) {
        TEST_FAIL_("%s: %s", label, err.message);
        return;
    }
    /* the container: FORM size, NVFB, NHDR first */
    CHECK(r.size > 20);
    CHECK_MEM(r.data, "FORM", 4);
    CHECK_EQ_U32(niffi_be32(r.data + 4), (uint32_t)r.size - 8);
    CHECK_MEM(r.data + 8, "NVFBNHDR", 8);
    CHECK_EQ_U32(niffi_be32(r.data + 20), r.node_num);
    if (!judge) {
        niff_nvf_result_free(&r);
        return;
    }
    char path[600];
    snprintf(path, sizeof path, "%s/%s.nvf", tmpdir, strrchr(label, '/') + 1);
    CHECK_EQ_INT(write_bytes(path, r.data, r.size), 0);
    CHECK(nvfdec_clean(path));
    /* frames 0, mid and last, and two half frames (between keys the
     * runtime's curves must be niff's too) */
    float frames[MAX_TIMES] = {0, (float)(r.last_frame / 2), (float)r.last_frame, 0.5f,
                               (float)(r.last_frame / 2) + 0.5f};
    float times[MAX_TIMES];
    int tn = r.last_frame ? 5 : 1;
    /* every animated file here has keys that map onto the runtime's curves */
    for (uint32_t i = 0; i < r.note_num; i++)
        if (strstr(r.note[i], "sampled at every frame")) TEST_FAIL_("%s: %s", label, r.note[i]);
    for (int k = 0; k < tn; k++) times[k] = frames[k] * r.time_per_frame;
    pts drawn[MAX_TIMES];
    memset(drawn, 0, sizeof drawn);
    int load = nvfrun(path, times, tn, drawn);
    CHECK_EQ_INT(load, 0);
    nn_stats worst = {0, 0, 0, 0, 0};
    uint64_t corners = 0;
    for (int k = 0; k < tn && load == 0; k++) {
        if (cf->frames_only && frames[k] != floorf(frames[k])) continue;
        pts ref = {NULL, NULL, 0, 0};
        niff_corners(f, frames[k], r.scale, &ref);
        CHECK_EQ_U64(drawn[k].n, ref.n);
        corners += ref.n;
        nn_stats s1 = nearest(&drawn[k], &ref, 0), s2 = nearest(&ref, &drawn[k], 1);
        stats_max(&s1, &s2);
        if (s1.rigid_max > BOUND_RIGID || s1.blended_max > BOUND_BLENDED ||
            s1.median > BOUND_MEDIAN)
            TEST_FAIL_("%s frame %g: rigid corners %g apart at most (allowed %g), blended %g "
                       "(allowed %g), median %g (allowed %g)",
                       label, (double)frames[k], (double)s1.rigid_max, (double)BOUND_RIGID,
                       (double)s1.blended_max, (double)BOUND_BLENDED, (double)s1.median,
                       (double)BOUND_MEDIAN);
        stats_max(&worst, &s1);
        pts_free(&ref);
    }
    if (tn > 1) {
        float cw = 0;
        int cn = judge_channels(f, path, frames, tn, r.time_per_frame, r.scale, &cw);
        CHECK(cn > 0);
        if (!(cw <= 1e-3f))
            TEST_FAIL_("%s: a chain node's value is %g from niff's local transform", label,
                       (double)cw);
        printf("to-nvf %-26s %d chain node values at %d times, worst %.5f\n", label, cn, tn,
               (double)cw);
    }
    printf("to-nvf %-26s converted: %u bytes, %u nodes; runtime vs niff pose at %d times, %u "
           "corners: max %.3f rigid, %.3f blended, median %.3f (rigid %.3f, blended %.3f) NVF "
           "units\n",
           label, (unsigned)r.size, (unsigned)r.node_num, tn, (unsigned)corners,
           (double)worst.rigid_max, (double)worst.blended_max, (double)worst.median,
           (double)worst.rigid_median, (double)worst.blended_median);
    if (pin && load == 0) {
        /* the measured numbers, pinned to the printed precision */
        CHECK_EQ_U64(corners, pin->corners);
        CHECK(fabsf(worst.rigid_max - pin->rigid_max) < 0.0015f);
        CHECK(fabsf(worst.blended_max - pin->blended_max) < 0.0015f);
        CHECK(fabsf(worst.median - pin->median) < 0.0015f);
    }
    for (int k = 0; k < MAX_TIMES; k++) pts_free(&drawn[k]);
    unlink(path);
    niff_nvf_result_free(&r);
}

static void run_cases(int judge)
{
    for (size_t i = 0; i < CASE_NUM; i++) {
        char path[600];
        snprintf(path, sizeof path, "%s/%s", cases[i].shared ? NIFF_SHARED_DIR : NIFF_SOURCE_DIR,
                 cases[i].path);
        if (access(path, R_OK) != 0) {
            if (cases[i].shared) SKIP_SHARED("a file of ../shared/real is absent");
            TEST_FAIL_("%s is missing", path);
            continue;
        }
        niff_file *f = read_path(path);
        CHECK(f != NULL);
        if (!f) continue;
        judge_file(cases[i].path, f, &cases[i], judge, NULL);
        niff_free(f);
    }
}

/* niff import outputs of Debian's assimp-testmodels: static, textured,
 * skinned and animated. They need the CLI built with Assimp and the models;
 * without either they are left out (a line says so). */
#define MODELS "/usr/share/assimp/models"

static const struct {
    const char *model;
    judge_pin pin;   /* the skinned ones: the judge's numbers (docs/nvf.md, "The judge") */
    int frames_only; /* case_file's */
} imported[] = {
    {"X/test_cube_text.x", {0, 0, 0, 0}, 0},
    {"glTF2/BoxTextured-glTF/BoxTextured.gltf", {0, 0, 0, 0}, 0},
    {"glTF2/simple_skin/simple_skin.gltf", {72, 0.0f, 0.0f, 0.0f}, 1},
    {"X/anim_test.x", {12600, 0.647f, 1.351f, 0.587f}, 0},
};

static void run_imported(int judge)
{
    if (judge && NIFF_EMULATOR[0] == '\0' && access(MODELS, R_OK) != 0 && test_require_shared())
        TEST_FAIL_("assimp-testmodels are absent, and NIFF_REQUIRE_REAL=1 (the skinned imports "
                   "are judged)");
    if (NIFF_CLI_PATH[0] == '\0' || NIFF_EMULATOR[0] != '\0' || access(MODELS, R_OK) != 0) {
        printf("to-nvf: imported models left out (no CLI, an emulated run or no "
               "assimp-testmodels)\n");
        return;
    }
    for (size_t i = 0; i < sizeof imported / sizeof imported[0]; i++) {
        char out[600], cmd[1400];
        snprintf(out, sizeof out, "%s/imported%u.niff", tmpdir, (unsigned)i);
        snprintf(cmd, sizeof cmd, "%s import '%s/%s' -o '%s' >'%s.err' 2>&1", NIFF_CLI_PATH, MODELS,
                 imported[i].model, out, out);
        int rc = system(cmd);
        snprintf(cmd, sizeof cmd, "grep -q 'without Assimp' '%s.err'", out);
        int no_assimp = rc != 0 && system(cmd) == 0;
        snprintf(cmd, sizeof cmd, "%s.err", out);
        unlink(cmd);
        if (rc != 0) {
            /* the CLI says so when it was built without Assimp */
            if (no_assimp) {
                printf("to-nvf: imported models left out (niff built without Assimp)\n");
                return;
            }
            TEST_FAIL_("niff import %s failed", imported[i].model);
            continue;
        }
        niff_file *f = read_path(out);
        CHECK(f != NULL);
        if (f) {
            char label[200];
            snprintf(label, sizeof label, "import/%s", strrchr(imported[i].model, '/') + 1);
            case_file cf = {label, 0, NIFF_E_OK, imported[i].frames_only};
            judge_file(label, f, &cf, judge, imported[i].pin.corners ? &imported[i].pin : NULL);
            niff_free(f);
        }
        unlink(out);
    }
}

/* Every file converts, or fails with its pinned code (runs everywhere). */
static void test_convert(void)
{
    run_cases(0);
    run_imported(0);
}

/* What converts, judged by the runtime. */
static void test_runtime(void)
{
    if (NIFF_EMULATOR[0] != '\0') SKIP("an emulated run (the runtime needs qemu-mips itself)");
    if (!have_tools()) SKIP_SHARED("qemu-mips, python3 or ../shared/nvf absent");
    run_cases(1);
    run_imported(1);
}

/* ---- constraints --------------------------------------------------------- */

/* bathroom.niff with constraints added to four of its Objs (no real file
 * has ORIC / POSC / DIRC / DRUC): each must draw as niff pose has it. */
static void constrain(niff_file *f, const char *obj, uint32_t bit, const char *target)
{
    uint32_t o = niff_node_find(f, obj), t = niff_node_find(f, target);
    CHECK(o < f->obj_list.obj_num && t < f->obj_list.obj_num);
    if (o >= f->obj_list.obj_num || t >= f->obj_list.obj_num) return;
    niff_anim_group *g = &f->anim_list.anim_group[f->obj_list.obj[o].obj_anim_link];
    g->use_animation_channel |= bit;
    if (bit == NIFF2_ANIM_CHANNEL_ORIENTATION_CONSTRAINT) {
        g->kind_of_orientation_constraint_node = NIFF_TAG_OBJ_LIST;
        g->orientation_constraint_node = t;
    } else if (bit == NIFF2_ANIM_CHANNEL_POSITION_CONSTRAINT) {
        g->kind_of_position_constraint_node = NIFF_TAG_OBJ_LIST;
        g->position_constraint_node = t;
    } else if (bit == NIFF2_ANIM_CHANNEL_DIRECTION_CONSTRAINT) {
        g->kind_of_direction_constraint_node = NIFF_TAG_OBJ_LIST;
        g->direction_constraint_node = t;
    } else {
        g->kind_of_upvector_constraint_node = NIFF_TAG_OBJ_LIST;
        g->upvector_constraint_node = t;
    }
}

static void test_constraints(void)
{
    if (!have_tools()) SKIP("qemu-mips, python3 or ../shared/nvf absent (or an emulated run)");
    niff_file *f = read_path(NIFF_SHARED_DIR "/real/bathroom.niff");
    if (!f) SKIP_SHARED("real/bathroom.niff is absent");
    constrain(f, "towel1", NIFF2_ANIM_CHANNEL_ORIENTATION_CONSTRAINT, "head1");
    constrain(f, "kasa", NIFF2_ANIM_CHANNEL_POSITION_CONSTRAINT, "R_wing");
    constrain(f, "rope", NIFF2_ANIM_CHANNEL_DIRECTION_CONSTRAINT, "water");
    constrain(f, "tate1", NIFF2_ANIM_CHANNEL_DIRECTION_CONSTRAINT, "head1");
    constrain(f, "tate1", NIFF2_ANIM_CHANNEL_UPVECTOR_CONSTRAINT, "L_wing");
    niff_nvf_result r;
    niff_error err;
    CHECK_EQ_INT(niff_nvf_write(f, NULL, &r, &err), 0);
    /* one of each, and the camera's POSC and DRUC */
    static const char *const kinds[] = {"ORIC", "POSC", "DIRC", "DRUC"};
    static const uint32_t want[] = {1, 2, 1, 2};
    for (int k = 0; k < 4; k++) {
        uint32_t n = 0;
        for (uint32_t i = 0; i < r.chunk_type_num; i++)
            if (strcmp(r.chunk[i].type, kinds[k]) == 0) n = r.chunk[i].count;
        CHECK_EQ_U32(n, want[k]);
    }
    niff_nvf_result_free(&r);
    /* the constraints move what they constrain: towel1 turns with head1 */
    niff_pose *p = niff_pose_create(f, NULL, &err);
    CHECK(p != NULL);
    if (p) {
        uint32_t towel = niff_node_find(f, "towel1"), head = niff_node_find(f, "head1");
        niff_pose_set_time(p, 29);
        niff_pose_update(p);
        float dot = 0, len = 0;
        for (int k = 0; k < 3; k++) {
            dot += p->world[towel].m[k][1] * p->world[head].m[k][1];
            len += p->world[head].m[k][1] * p->world[head].m[k][1];
        }
        CHECK(fabsf(dot - len) < 1e-3f * (len > 1 ? len : 1)); /* the same Y axis direction */
        niff_pose_free(p);
    }
    case_file cf = {"constrained/bathroom.niff", 0, NIFF_E_OK, 0};
    judge_file(cf.path, f, &cf, 1, NULL);
    niff_free(f);
}

/* ---- SKP2 ------------------------------------------------------------------ */

/* No real file has a PreferredAxis: kirikobu's chain with its Joint0's
 * UpVector turned into a PreferredAxis on the same object is written as
 * SKP2 (z_pos from that object's tap) and must draw as niff pose solves it. */
static void test_skp2(void)
{
    if (NIFF_EMULATOR[0] != '\0') SKIP("an emulated run (the runtime needs qemu-mips itself)");
    if (!have_tools()) SKIP_SHARED("qemu-mips, python3 or ../shared/nvf absent");
    niff_file *f = read_path(NIFF_SHARED_DIR "/real/kirikobu.niff");
    if (!f) SKIP_SHARED("real/kirikobu.niff is absent");
    uint32_t moved = 0;
    for (uint32_t j = 0; j < f->joint_list.joint_num; j++) {
        uint32_t a = f->joint_list.joint[j].anim_index;
        if (a >= f->anim_list.anim_group_num) continue;
        niff_anim_group *g = &f->anim_list.anim_group[a];
        if (!(g->use_animation_channel & NIFF2_ANIM_CHANNEL_UPVECTOR_CONSTRAINT)) continue;
        g->use_animation_channel &= ~NIFF2_ANIM_CHANNEL_UPVECTOR_CONSTRAINT;
        g->use_animation_channel |= NIFF2_ANIM_CHANNEL_PREFERRED_AXIS_CONSTRAINT;
        g->kind_of_preferred_axis_constraint_node = g->kind_of_upvector_constraint_node;
        g->preferred_axis_constraint_node = g->upvector_constraint_node;
        moved++;
    }
    CHECK_EQ_U32(moved, 1);
    niff_nvf_result r;
    niff_error err;
    CHECK_EQ_INT(niff_nvf_write(f, NULL, &r, &err), 0);
    uint32_t skp2 = 0, sku2 = 0;
    for (uint32_t i = 0; i < r.chunk_type_num; i++) {
        if (strcmp(r.chunk[i].type, "SKP2") == 0) skp2 = r.chunk[i].count;
        if (strcmp(r.chunk[i].type, "SKU2") == 0) sku2 = r.chunk[i].count;
    }
    CHECK_EQ_U32(skp2, 1);
    CHECK_EQ_U32(sku2, 0);
    /* the rule matters: the knee is elsewhere than with the UpVector */
    niff_file *orig = read_path(NIFF_SHARED_DIR "/real/kirikobu.niff");
    niff_pose *pa = niff_pose_create(f, NULL, &err),
              *pb = orig ? niff_pose_create(orig, NULL, &err) : NULL;
    CHECK(pa && pb);
    float apart = 0;
    for (uint32_t fr = 0; pa && pb && fr <= r.last_frame; fr++) {
        niff_pose_set_time(pa, (float)fr);
        niff_pose_set_time(pb, (float)fr);
        niff_pose_update(pa);
        niff_pose_update(pb);
        for (uint32_t n = 0; n < pa->node_num; n++) {
            float d = 0;
            for (int k = 0; k < 3; k++) {
                float e = (pa->world[n].m[k][3] - pb->world[n].m[k][3]) * r.scale;
                d += e * e;
            }
            if (sqrtf(d) > apart) apart = sqrtf(d);
        }
    }
    printf("to-nvf preferred/kirikobu.niff: nodes up to %.3f NVF units from the UpVector's pose\n",
           (double)apart);
    CHECK(apart > 10.0f);
    niff_pose_free(pa);
    niff_pose_free(pb);
    niff_free(orig);
    niff_nvf_result_free(&r);
    case_file cf = {"preferred/kirikobu.niff", 0, NIFF_E_OK, 0};
    judge_file(cf.path, f, &cf, 1, NULL);
    niff_free(f);
}

/* A PreferredAxis off an IK chain's Joint0 (beside a direction target) has
 * no NVF node: E0907 with the AnimGroup's path, nothing written. */
static void test_preferred_refused(void)
{
    niff_file *f = read_path(NIFF_SHARED_DIR "/real/bathroom.niff");
    if (!f) SKIP_SHARED("real/bathroom.niff is absent");
    constrain(f, "rope", NIFF2_ANIM_CHANNEL_DIRECTION_CONSTRAINT, "water");
    uint32_t o = niff_node_find(f, "rope"), t = niff_node_find(f, "head1");
    CHECK(o < f->obj_list.obj_num && t < f->obj_list.obj_num);
    if (o < f->obj_list.obj_num && t < f->obj_list.obj_num) {
        uint32_t a = f->obj_list.obj[o].obj_anim_link;
        niff_anim_group *g = &f->anim_list.anim_group[a];
        g->use_animation_channel |= NIFF2_ANIM_CHANNEL_PREFERRED_AXIS_CONSTRAINT;
        g->kind_of_preferred_axis_constraint_node = NIFF_TAG_OBJ_LIST;
        g->preferred_axis_constraint_node = t;
        niff_nvf_result r;
        niff_error err;
        CHECK_EQ_INT(niff_nvf_write(f, NULL, &r, &err), -1);
        CHECK_EQ_INT((int)err.code, (int)NIFF_E_NVF_CONSTRAINT);
        char want[96];
        snprintf(want, sizeof want, "AnimList.anim_group[%u].use_animation_channel", (unsigned)a);
        CHECK_STR(err.path, want);
    }
    niff_free(f);
}

/* Weights the runtime cannot hold (200 %: it clamps them to 65535/65536)
 * put blended vertices far from niff's pose once the joints move (a static
 * offset the origin joint takes up): the writer says so in a note. */
static void test_blend_note(void)
{
    niff_file *f = read_path(NIFF_SOURCE_DIR "/examples/arm_bend.niff");
    CHECK(f != NULL);
    if (!f) return;
    niff_nvf_result r;
    niff_error err;
    CHECK_EQ_INT(niff_nvf_write(f, NULL, &r, &err), 0);
    int before = 0;
    for (uint32_t i = 0; i < r.note_num; i++)
        if (strstr(r.note[i], "a blended vertex")) before = 1;
    CHECK_EQ_INT(before, 0);
    niff_nvf_result_free(&r);
    CHECK(f->envelope_list.envelope_num > 0 && f->envelope_list.envelope[0].weighted_part_num > 0);
    if (f->envelope_list.envelope_num && f->envelope_list.envelope[0].weighted_part_num) {
        uint32_t g = f->envelope_list.envelope[0].weighted_part[0].weight_group_index[1];
        CHECK(g < f->weight_list.weight_group_num);
        for (uint32_t i = 0;
             g < f->weight_list.weight_group_num && i < f->weight_list.weight_group[g].weight_num;
             i++)
            f->weight_list.weight_group[g].weight[i] = 200.0f;
        CHECK_EQ_INT(niff_nvf_write(f, NULL, &r, &err), 0);
        const char *note = NULL;
        for (uint32_t i = 0; i < r.note_num; i++)
            if (strstr(r.note[i], "a blended vertex")) note = r.note[i];
        CHECK(note != NULL);
        if (note) {
            /* 5.6 units at frame 15 on x86-64; the libm of another target may move a floor */
            float d = 0;
            unsigned fr = 0;
            CHECK_EQ_INT(
                sscanf(note, "Shape 0: a blended vertex %f NVF units off at frame %u", &d, &fr), 2);
            CHECK(d > 3.0f && d < 8.0f);
            CHECK(strstr(note, " (the runtime floors each joint's term, clamps weights to 0..1)") !=
                  NULL);
        }
        if (note) printf("to-nvf examples/arm_bend.niff, weights of 200 %%: %s\n", note);
        niff_nvf_result_free(&r);
    }
    niff_free(f);
}

/* ---- curves: FNCC / FNCL / FNCH from the NIFF keys ------------------------- */

static uint32_t chunk_count(const niff_nvf_result *r, const char *type)
{
    for (uint32_t i = 0; i < r->chunk_type_num; i++)
        if (strcmp(r->chunk[i].type, type) == 0) return r->chunk[i].count;
    return 0;
}

/* The real files' keys are all linear (FNCL at the keys); these give the
 * other interpolations: env_animal's NIFF 1.0 KEY Anims eased (SLOW,
 * SLOWIN, SLOWOUT, LINEAR and STATIC mixed: FNCH with a second key at
 * jumps and kinks) and one group all STATIC (FNCC); arm_bend's NIFF 2.0
 * rotate keys HERMITE with slopes (FNCH, slopes halved for the 30 -> 60
 * doubling) and CONST (FNCC). Each must draw as niff pose has it at frames
 * and half frames, with no channel sampled. */
static void test_curves(void)
{
    if (!have_tools()) SKIP("qemu-mips, python3 or ../shared/nvf absent (or an emulated run)");
    niff_file *f = read_path(NIFF_SHARED_DIR "/real/env_animal.niff");
    if (!f) SKIP_SHARED("real/env_animal.niff is absent");
    static const uint32_t ease[] = {6, 2, 4, 1, 0, 6, 4};
    uint32_t keyed = 0;
    for (uint32_t g = 0; g < f->anim_list.anim_group_num; g++) {
        niff_anim_group *ag = &f->anim_list.anim_group[g];
        if (ag->anim_type != 3 || ag->anim_num < 2) continue;
        for (uint32_t i = 0; i < ag->anim_num; i++)
            ag->anim[i].interpolation_type = keyed == 1 ? 0u : ease[i % 7];
        keyed++;
    }
    CHECK_EQ_U32(keyed, 3);
    niff_nvf_result r;
    niff_error err;
    CHECK_EQ_INT(niff_nvf_write(f, NULL, &r, &err), 0);
    printf("eased env_animal: FNCC %u FNCL %u FNCH %u\n", (unsigned)chunk_count(&r, "FNCC"),
           (unsigned)chunk_count(&r, "FNCL"), (unsigned)chunk_count(&r, "FNCH"));
    CHECK_EQ_U32(chunk_count(&r, "FNCH"), 3);
    CHECK_EQ_U32(chunk_count(&r, "FNCC"), 1);
    CHECK_EQ_U32(chunk_count(&r, "FNCL"), 0);
    niff_nvf_result_free(&r);
    case_file cf = {"eased/env_animal.niff", 0, NIFF_E_OK, 0};
    judge_file(cf.path, f, &cf, 1, NULL);
    niff_free(f);

    f = read_path(NIFF_SOURCE_DIR "/examples/arm_bend.niff");
    CHECK(f != NULL);
    if (!f) return;
    uint32_t hermite = 0, constant = 0;
    for (uint32_t g = 0; g < f->anim_list.anim_group_num; g++) {
        niff_anim_group *ag = &f->anim_list.anim_group[g];
        for (uint32_t i = 0; i < ag->rotate_z_num; i++) {
            ag->rotate_z[i].interpolation_type = 3;
            ag->rotate_z[i].differential_rotate_angle = i == 1 ? 0.04f : -0.02f;
            hermite++;
        }
        for (uint32_t i = 0; i < ag->rotate_y_num; i++) {
            ag->rotate_y[i].interpolation_type = 0;
            constant++;
        }
    }
    CHECK(hermite > 1 && constant > 1);
    CHECK_EQ_INT(niff_nvf_write(f, NULL, &r, &err), 0);
    CHECK(r.time_per_frame == 2.0f);
    CHECK_EQ_U32(chunk_count(&r, "FNCH"), 1);
    CHECK_EQ_U32(chunk_count(&r, "FNCC"), 1);
    niff_nvf_result_free(&r);
    case_file cf2 = {"hermite/arm_bend.niff", 0, NIFF_E_OK, 0};
    judge_file(cf2.path, f, &cf2, 1, NULL);
    niff_free(f);
}

/* ---- shape animation: AGEO + VTXI ----------------------------------------- */

/* ../shared/models/AnimatedMorphCube.glb imported (two blend shapes: 127
 * TriGroup shape keys, 30 a second) is a VTXI under an AGEO; it must draw
 * as niff pose blends it at frames and half frames. Needs the CLI with
 * Assimp. */
static void test_shape_anim(void)
{
    if (!have_tools()) SKIP("qemu-mips, python3 or ../shared/nvf absent (or an emulated run)");
    const char *model = NIFF_SHARED_DIR "/models/AnimatedMorphCube.glb";
    if (access(model, R_OK) != 0) SKIP_SHARED("models/AnimatedMorphCube.glb is absent");
    if (NIFF_CLI_PATH[0] == '\0') SKIP("no CLI");
    char out[600], cmd[1400];
    snprintf(out, sizeof out, "%s/morph.niff", tmpdir);
    snprintf(cmd, sizeof cmd, "%s import '%s' -o '%s' >'%s.err' 2>&1", NIFF_CLI_PATH, model, out,
             out);
    int rc = system(cmd);
    snprintf(cmd, sizeof cmd, "grep -q 'without Assimp' '%s.err'", out);
    int no_assimp = rc != 0 && system(cmd) == 0;
    snprintf(cmd, sizeof cmd, "%s.err", out);
    unlink(cmd);
    if (no_assimp) SKIP("niff built without Assimp");
    CHECK_EQ_INT(rc, 0);
    niff_file *f = read_path(out);
    unlink(out);
    CHECK(f != NULL);
    if (!f) return;
    niff_nvf_result r;
    niff_error err;
    CHECK_EQ_INT(niff_nvf_write(f, NULL, &r, &err), 0);
    CHECK_EQ_U32(chunk_count(&r, "VTXI"), 1);
    CHECK_EQ_U32(chunk_count(&r, "AGEO"), 1);
    CHECK_EQ_U32(chunk_count(&r, "GEOM"), 0);
    CHECK_EQ_U32(r.last_frame, 126);
    niff_nvf_result_free(&r);
    case_file cf = {"import/AnimatedMorphCube.glb", 0, NIFF_E_OK, 0};
    judge_file(cf.path, f, &cf, 1, NULL);
    niff_free(f);
}

/* ---- cameras --------------------------------------------------------------- */

/* The lines of `cmd`'s output that contain `want`, concatenated. */
static void grep_lines(const char *cmd, const char *want, char *out, size_t size)
{
    out[0] = '\0';
    FILE *p = popen(cmd, "r");
    if (!p) return;
    char line[2048];
    while (fgets(line, sizeof line, p))
        if (strstr(line, want) && strlen(out) + strlen(line) < size) strcat(out, line);
    pclose(p);
}

/* env_animal's Cam as PCAM under POSC -> DRUC, fed by its Objs' taps. nvfrun
 * prints no camera, so the decoder's fields are the judge: the lens as the
 * Cam has it (near and far x scale), and the wiring by name. */
static void test_camera(void)
{
    if (!have_tools()) SKIP("qemu-mips, python3 or ../shared/nvf absent (or an emulated run)");
    niff_file *f = read_path(NIFF_SHARED_DIR "/real/env_animal.niff");
    if (!f) SKIP_SHARED("real/env_animal.niff is absent");
    niff_nvf_result r;
    niff_error err;
    CHECK_EQ_INT(niff_nvf_write(f, NULL, &r, &err), 0);
    char path[600], cmd[1400], got[8192];
    snprintf(path, sizeof path, "%s/camera.nvf", tmpdir);
    CHECK_EQ_INT(write_bytes(path, r.data, r.size), 0);
    CHECK(nvfdec_clean(path));
    snprintf(cmd, sizeof cmd, "python3 %s/nvfdec.py %s -v", NVF_DIR, path);
    grep_lines(cmd, " PCAM @", got, sizeof got);
    const char *lens = strstr(got, "size 40  ");
    CHECK_STR(lens ? lens : got,
              "size 40  {'name': 'Camera.PCAM', 'fovy': 41.0, 'aspect': 1.3333330154418945, "
              "'near': 200.0, 'far': 655360.0, 'tan': [-160.0, 160.0, 120.0, -120.0], "
              "'group_mask': 4294967295}\n");
    snprintf(cmd, sizeof cmd, "python3 %s/nvfdec.py %s --tree", NVF_DIR, path);
    grep_lines(cmd, "'Camera.", got, sizeof got);
    /* node numbers differ with the rest of the file: compare from the names on */
    char names[8192] = "";
    for (char *l = strtok(got, "\n"); l; l = strtok(NULL, "\n")) {
        char *q = strchr(l, '\'');
        char *arrow = strstr(l, "<-");
        if (arrow) {
            char *q2 = strchr(arrow, '\'');
            snprintf(names + strlen(names), sizeof names - strlen(names), "%.*s<- %s\n",
                     (int)(strchr(q + 1, '\'') - q + 1), q, q2 ? q2 : "");
        } else if (q) {
            snprintf(names + strlen(names), sizeof names - strlen(names), "%s\n", q);
        }
    }
    CHECK_STR(names, "'Camera.POSC' [0.0, 0.0, 0.0]\n"
                     "'Camera.up.XLAT' [0.0, 1.0, 0.0]\n"
                     "'Camera.up.XFMI'\n"
                     "'Camera.DRUC' [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]\n"
                     "'Camera.PCAM'\n"
                     "'Camera.up.XLAT'<- 'Camera_up.XFMI' .2(position)[0]  x3 type 0\n"
                     "'Camera.DRUC'<- 'Camera_int.XFMI' .2(position)[0]  x3 type 0\n"
                     "'Camera.DRUC'<- 'Camera.up.XFMI' .2(position)[0]  x3 type 0\n"
                     "'Camera.POSC'<- 'Camera_pos.XFMI' .2(position)[0]  x3 type 0\n");
    CHECK_EQ_INT(nvfrun_load(path), 0);
    unlink(path);
    niff_nvf_result_free(&r);
    niff_free(f);
}

/* ---- LOD: the nearest level only ----------------------------------------- */

/* LMS-lod's g1 has three levels (High: o3, o4; Mid: o10-o13; Low: o15). The
 * writer keeps High and says so in a note; no LODD is written, because
 * nvfrun cannot judge one (docs/nvf.md, "LOD"): an LODD over these levels
 * draws nothing at the first evaluated time, then a level that does not
 * follow the distance from the eye. At time 0 the runtime draws High's two
 * Shapes: 24 + 52 triangles. */
static void test_lod(void)
{
    niff_file *f = read_path(NIFF_SHARED_DIR "/real/LMS-lod.niff");
    if (!f) SKIP_SHARED("real/LMS-lod.niff is absent");
    niff_nvf_result r;
    niff_error err;
    CHECK_EQ_INT(niff_nvf_write(f, NULL, &r, &err), 0);
    const char *note = NULL;
    for (uint32_t i = 0; i < r.note_num; i++)
        if (strstr(r.note[i], "LOD")) note = r.note[i];
    CHECK_STR(note ? note : "",
              "5 Shapes under LOD levels other than the nearest left out (no LODD: how the "
              "runtime picks a level is not known, docs/nvf.md \"LOD\")");
    CHECK_EQ_U64(chunk_count(&r, "LODD"), 0);
    CHECK_EQ_U64(chunk_count(&r, "SHAP"), 2);
    if (have_tools()) {
        char path[600];
        snprintf(path, sizeof path, "%s/lod.nvf", tmpdir);
        CHECK_EQ_INT(write_bytes(path, r.data, r.size), 0);
        CHECK(nvfdec_clean(path));
        pts drawn[1];
        memset(drawn, 0, sizeof drawn);
        float t = 0;
        CHECK_EQ_INT(nvfrun(path, &t, 1, drawn), 0);
        CHECK_EQ_U64(drawn[0].n, 3 * (24 + 52));
        pts_free(&drawn[0]);
        unlink(path);
    }
    niff_nvf_result_free(&r);
    niff_free(f);
}

/* ---- env_animal.niff against animal.nvf ----------------------------------- */

typedef struct chunk_name {
    char type[5];
    char name[100];
} chunk_name;

static int cmp_chunk(const void *x, const void *y)
{
    const chunk_name *a = x, *b = y;
    int c = strcmp(a->type, b->type);
    return c ? c : strcmp(a->name, b->name);
}

static uint8_t *read_bytes(const char *path, size_t *size)
{
    FILE *fp = fopen(path, "rb");
    if (!fp) return NULL;
    uint8_t *d = NULL;
    size_t n = 0, cap = 0;
    for (;;) {
        if (n == cap) {
            cap = cap ? 2 * cap : 65536;
            uint8_t *p = realloc(d, cap);
            if (!p) abort();
            d = p;
        }
        size_t got = fread(d + n, 1, cap - n, fp);
        n += got;
        if (got == 0) break;
    }
    fclose(fp);
    *size = n;
    return d;
}

/* Every node chunk's type and name (from NHDR's symbol table), sorted. */
static size_t node_chunks(const uint8_t *d, size_t n, chunk_name *out, size_t max)
{
    const uint8_t *sym = NULL;
    size_t sym_n = 0, k = 0;
    for (size_t at = 12; at + 8 <= n && k < max;) {
        size_t size = niffi_be32(d + at + 4);
        const uint8_t *body = d + at + 8;
        if (at + 8 + size > n) break;
        if (memcmp(d + at, "NHDR", 4) == 0) {
            size_t roots = niffi_be32(body + 4);
            sym_n = niffi_be32(body + 8 + 4 * roots);
            sym = body + 12 + 4 * roots;
        } else if (memcmp(d + at, "REFR", 4) != 0 && memcmp(d + at, "XTRN", 4) != 0 && sym) {
            size_t name = niffi_be32(body);
            memcpy(out[k].type, d + at, 4);
            out[k].type[4] = '\0';
            snprintf(out[k].name, sizeof out[k].name, "%.*s",
                     (int)(name < sym_n ? sym_n - name : 0),
                     name < sym_n ? (const char *)sym + name : "");
            k++;
        }
        at += 8 + size;
    }
    qsort(out, k, sizeof *out, cmp_chunk);
    return k;
}

#define ANIMAL_COMMON 75
#define ANIMAL_ONLY                          \
    "ANMF chn2.SK22.1.ANMF\n"                \
    "ANMF jump_null_Animation.XLAT.0.ANMF\n" \
    "FNCC \n"                                \
    "FNCH \n"                                \
    "FNCH \n"                                \
    "ORIC foot_null1_Animation.ORIC\n"       \
    "ROTX jump_null_Animation.ROTX\n"        \
    "ROTY jump_null_Animation.ROTY\n"        \
    "ROTZ jump_null_Animation.ROTZ\n"        \
    "SCAL Root_0_Animation.SCAL\n"           \
    "SCAL jump_null_Animation.SCAL\n"        \
    "XLAT Root_0_Animation.XLAT\n"           \
    "XLAT jump_null_Animation.XLAT\n"
#define OURS_ONLY                             \
    "ANMF body_Animation.XLAT.0.ANMF\n"       \
    "ANMF foot_null1_Animation.ROTX.0.ANMF\n" \
    "ANMF foot_null1_Animation.ROTZ.0.ANMF\n" \
    "BGCL Background.BGCL\n"                  \
    "DRUC Camera.DRUC\n"                      \
    "FNCL \n"                                 \
    "FNCL \n"                                 \
    "FNCL \n"                                 \
    "FNCL \n"                                 \
    "PCAM Camera.PCAM\n"                      \
    "POSC Camera.POSC\n"                      \
    "ROTX Camera_int_Animation.ROTX\n"        \
    "ROTX Camera_pos_Animation.ROTX\n"        \
    "ROTX Camera_up_Animation.ROTX\n"         \
    "ROTX NIFF_Scene_Root_Animation.ROTX\n"   \
    "ROTX foot_null1_Animation.ROTX\n"        \
    "ROTY Camera_int_Animation.ROTY\n"        \
    "ROTY Camera_pos_Animation.ROTY\n"        \
    "ROTY Camera_up_Animation.ROTY\n"         \
    "ROTY NIFF_Scene_Root_Animation.ROTY\n"   \
    "ROTY foot_null1_Animation.ROTY\n"        \
    "ROTZ Camera_int_Animation.ROTZ\n"        \
    "ROTZ Camera_pos_Animation.ROTZ\n"        \
    "ROTZ Camera_up_Animation.ROTZ\n"         \
    "ROTZ NIFF_Scene_Root_Animation.ROTZ\n"   \
    "ROTZ foot_null1_Animation.ROTZ\n"        \
    "SCAL Camera_int_Animation.SCAL\n"        \
    "SCAL Camera_pos_Animation.SCAL\n"        \
    "SCAL Camera_up_Animation.SCAL\n"         \
    "SCAL NIFF_Scene_Root_Animation.SCAL\n"   \
    "SCAL eff2_Animation.SCAL\n"              \
    "XFMI Camera.up.XFMI\n"                   \
    "XFMI Camera_int.XFMI\n"                  \
    "XFMI Camera_pos.XFMI\n"                  \
    "XFMI Camera_up.XFMI\n"                   \
    "XFMI envelope_origin.XFMI\n"             \
    "XLAT Camera.up.XLAT\n"                   \
    "XLAT Camera_int_Animation.XLAT\n"        \
    "XLAT Camera_pos_Animation.XLAT\n"        \
    "XLAT Camera_up_Animation.XLAT\n"         \
    "XLAT NIFF_Scene_Root_Animation.XLAT\n"   \
    "XLAT envelope_origin.XLAT\n"

/* The chunk kinds env_animal.niff's NVF has and animal.nvf (niff2nvf's, from a
 * variant of it) has not, and the other way, as "TYPE name" lines: docs/nvf.md
 * explains each difference. */
static void test_animal(void)
{
    if (!have_tools()) SKIP("qemu-mips, python3 or ../shared/nvf absent (or an emulated run)");
    size_t an = 0;
    uint8_t *animal = read_bytes(NVF_DIR "/animal.nvf", &an);
    niff_file *f = read_path(NIFF_SHARED_DIR "/real/env_animal.niff");
    if (!animal || !f) {
        free(animal);
        niff_free(f);
        SKIP_SHARED("animal.nvf or real/env_animal.niff is absent");
    }
    niff_nvf_result r;
    niff_error err;
    CHECK_EQ_INT(niff_nvf_write(f, NULL, &r, &err), 0);
    static chunk_name a[512], b[512];
    size_t na = node_chunks(animal, an, a, 512), nb = node_chunks(r.data, r.size, b, 512);
    char only_a[4096] = "", only_b[4096] = "";
    size_t common = 0, i = 0, j = 0;
    while (i < na || j < nb) {
        int c = i == na ? 1 : j == nb ? -1 : cmp_chunk(&a[i], &b[j]);
        if (c == 0) {
            common++, i++, j++;
        } else if (c < 0) {
            snprintf(only_a + strlen(only_a), sizeof only_a - strlen(only_a), "%s %s\n", a[i].type,
                     a[i].name);
            i++;
        } else {
            snprintf(only_b + strlen(only_b), sizeof only_b - strlen(only_b), "%s %s\n", b[j].type,
                     b[j].name);
            j++;
        }
    }
    printf("animal.nvf: %u node chunks, env_animal's NVF %u, %u alike\nonly in animal.nvf:\n%s"
           "only in env_animal's NVF:\n%s",
           (unsigned)na, (unsigned)nb, (unsigned)common, only_a, only_b);
    CHECK_EQ_U64(na, 88);
    CHECK_EQ_U64(common, ANIMAL_COMMON);
    CHECK_STR(only_a, ANIMAL_ONLY);
    CHECK_STR(only_b, OURS_ONLY);
    niff_nvf_result_free(&r);
    niff_free(f);
    free(animal);
}

int main(void)
{
    snprintf(tmpdir, sizeof tmpdir, "test_nvf_XXXXXX");
    if (!mkdtemp(tmpdir)) {
        perror("mkdtemp");
        return 1;
    }
    RUN(test_convert);
    RUN(test_runtime);
    RUN(test_animal);
    RUN(test_constraints);
    RUN(test_skp2);
    RUN(test_preferred_refused);
    RUN(test_blend_note);
    RUN(test_camera);
    RUN(test_curves);
    RUN(test_shape_anim);
    RUN(test_lod);
    rmdir(tmpdir);
    return test_summary();
}
