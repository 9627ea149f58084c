/* The exported glTF, read back by an independent evaluator (tests/gltf_eval.h,
 * cJSON), reproduces `niff pose FILE --time T --json` at the first, middle and
 * last frame of every real envelope file and of examples/arm.niff: every
 * skinned vertex within the reported skin-fit residual plus 1e-5 of the model
 * size (a WeightedPart vertex whose weights sum to S > 1 is compared with the
 * pose position / S, as the export renormalises those; one whose weights sum
 * to S < 1, as kirikobu's 97.4 %, with the pose position itself: the export
 * puts 1 - S on a weight sink joint at the origin, issue 20). Rigid
 * meshes are compared with the library's posed view. Needs cJSON (libcjson)
 * and the CLI; without cJSON (e.g. the MIPS cross build) it is skipped. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include <niff/gltf.h>
#include <niff/view.h>

#include "util/arena.h"

#ifdef NIFF_HAVE_CJSON
#include <cjson/cJSON.h>

#include "gltf_eval.h"

/* `niff pose FILE --time F --json`, parsed. */
static cJSON *pose_json(const char *file, float frame)
{
    char t[32];
    snprintf(t, sizeof t, "%.9g", (double)frame);
    run_result r = run_cli(ARGS("pose", file, "--time", t, "--json"));
    cJSON *j = r.status == 0 && r.out.data ? cJSON_Parse(r.out.data) : NULL;
    if (!j) fprintf(stderr, "niff pose %s --time %s: exit %d\n%s", file, t, r.status, r.err.data);
    run_free(&r);
    return j;
}

/* positions[x] of part (kind, index) of envelope e in the niff pose JSON. */
static int pose_position(const cJSON *pose, uint32_t e, uint32_t kind, uint32_t index, uint32_t x,
                         double out[3])
{
    const char *key = kind == NIFF_TAG_FULL_WEIGHTED_PART ? "full_weighted_parts"
                      : kind == NIFF_TAG_WEIGHTED_PART    ? "weighted_parts"
                                                          : "morph_parts";
    const cJSON *env, *part;
    cJSON_ArrayForEach(env, gl_get(pose, "envelopes"))
    {
        if (gl_int(env, "index", -1) != (int)e) continue;
        cJSON_ArrayForEach(part, gl_get(env, key))
        {
            if (gl_int(part, "index", -1) != (int)index) continue;
            const cJSON *p = cJSON_GetArrayItem(gl_get(part, "positions"), (int)x);
            if (cJSON_GetArraySize(p) != 3) return 0;
            for (int i = 0; i < 3; i++) out[i] = cJSON_GetArrayItem(p, i)->valuedouble;
            return 1;
        }
    }
    return 0;
}

/* The view mesh a glTF mesh came from (its extras), or -1. */
static int view_mesh_of(const gl_doc *d, const niff_view *v, int gl_mesh)
{
    const cJSON *x = gl_get(gl_at(d, "meshes", gl_mesh), "extras");
    int obj = gl_int(x, "niff_obj", -1), shape = gl_int(x, "niff_shape", -1);
    for (uint32_t i = 0; i < v->mesh_num; i++)
        if ((int)v->mesh[i].obj == obj && (int)v->mesh[i].shape == shape) return (int)i;
    return -1;
}

typedef struct residual {
    double skinned, rigid; /* largest distance */
    uint32_t skinned_num, rigid_num;
} residual;

/* Compares the glTF at frame `frame` with niff pose and the posed view. */
static void compare_frame(const char *file, const niff_file *f, const gl_doc *d, niff_view *v,
                          float frame, float spf, residual *res)
{
    cJSON *pose = pose_json(file, frame);
    niff_error err;
    niff_pose *np = niff_pose_create(f, NULL, &err);
    gl_scene s;
    CHECK(pose != NULL);
    CHECK(np != NULL);
    if (!pose || !np) {
        cJSON_Delete(pose);
        niff_pose_free(np);
        return;
    }
    niff_pose_set_time(np, frame);
    niff_pose_update(np);
    niff_view_pose(v, np->world, frame);
    CHECK_EQ_INT(gl_pose(d, (float)frame * spf, &s), 0);
    for (int n = 0; n < s.node_num; n++) {
        const cJSON *o = gl_at(d, "nodes", n);
        int gm = gl_int(o, "mesh", -1), count = 0;
        if (gm < 0) continue;
        int vm = view_mesh_of(d, v, gm);
        CHECK(vm >= 0);
        if (vm < 0) continue;
        const niff_view_mesh *m = &v->mesh[vm];
        double *world = gl_mesh_world(d, &s, n, &count);
        CHECK(world != NULL);
        if (!world) continue;
        CHECK_EQ_U32(count, m->vtx_num);
        for (uint32_t x = 0; x < m->vtx_num && (uint32_t)count == m->vtx_num; x++) {
            double want[3], dist = 0;
            const niff_view_part *p = &m->part[m->vtx_part[x]];
            int skinned = m->geometry_kind == NIFF_TAG_ENVELOPE;
            if (skinned) {
                if (!pose_position(pose, m->geometry_index, p->kind, p->index, m->vtx_index[x],
                                   want)) {
                    TEST_FAIL_("%s frame %g: vertex %u not in the niff pose JSON", file,
                               (double)frame, (unsigned)x);
                    break;
                }
                if (p->kind == NIFF_TAG_WEIGHTED_PART) {
                    double sum = 0;
                    for (uint32_t j = 0; j < p->node_num; j++) {
                        float w = p->weight[(size_t)j * p->vtx_num + m->vtx_index[x]];
                        if (w > 0) sum += w;
                    }
                    /* below 100 % the export keeps the sum (the weight
                     * sink); above it renormalises */
                    if (sum > 1)
                        for (int i = 0; i < 3; i++) want[i] /= sum;
                }
            } else {
                for (int i = 0; i < 3; i++) want[i] = m->posed_position[3 * (size_t)x + i];
            }
            for (int i = 0; i < 3; i++)
                dist += (world[3 * x + i] - want[i]) * (world[3 * x + i] - want[i]);
            dist = sqrt(dist);
            if (skinned) {
                if (dist > res->skinned) res->skinned = dist;
                res->skinned_num++;
            } else {
                if (dist > res->rigid) res->rigid = dist;
                res->rigid_num++;
            }
        }
        free(world);
    }
    gl_scene_free(&s);
    niff_pose_free(np);
    cJSON_Delete(pose);
}

/* Compares frames first, first + step, ... up to the last frame the export
 * samples (step 0: the first, middle and last, and extra_frame when it is not
 * negative). Every skinned vertex within the skin fit's residual plus 1e-5 of
 * the model size, and within max_relative of the model size. */
static void check_frames(const char *path, int shared, float extra_frame, uint32_t step,
                         double max_relative)
{
    size_t size;
    niff_error err;
    niff_file *f = niff_read_file(path, NULL, &err);
    if (!f) {
        if (shared) SKIP_SHARED(path);
        TEST_FAIL_("%s: %s", path, err.message);
        return;
    }
    niff_gltf *g = niff_gltf_export(f, NULL, &err);
    CHECK(g != NULL);
    niff_view *v = niff_view_create(f, NULL, &err);
    CHECK(v != NULL);
    gl_doc d;
    if (!g || !v || gl_open(&d, g->data, g->size) != 0) {
        TEST_FAIL_("%s: the GLB does not open", path);
        niff_gltf_free(g);
        niff_view_free(v);
        niff_free(f);
        return;
    }
    (void)size;
    const niff_gltf_report *r = &g->report;
    double tol = r->bind_max + 1e-5 * r->model_size;
    if (tol > max_relative * r->model_size) tol = max_relative * r->model_size;
    float frames[4] = {0, (float)(r->frame_last / 2), (float)r->frame_last, extra_frame};
    uint32_t n = step ? (r->frame_last - r->frame_first) / step + 1 : extra_frame >= 0 ? 4 : 3;
    double worst = 0;
    for (uint32_t k = 0; k < n; k++) {
        residual res = {0, 0, 0, 0};
        float frame = step ? (float)(r->frame_first + k * step) : frames[k];
        compare_frame(path, f, &d, v, frame, r->seconds_per_frame, &res);
        if (!step || k + 1 == n)
            printf("%s frame %g: %u skinned vertices, max residual %.3g; %u rigid, max %.3g "
                   "(tolerance %.3g = fit %.3g + 1e-5 x %.4g, at most %.3g x the size)\n",
                   path, (double)frame, (unsigned)res.skinned_num, res.skinned,
                   (unsigned)res.rigid_num, res.rigid, tol, (double)r->bind_max,
                   (double)r->model_size, max_relative);
        if (!(res.skinned <= tol) || !(res.rigid <= tol))
            TEST_FAIL_("%s frame %g: residual %.9g / %.9g above %.9g", path, (double)frame,
                       res.skinned, res.rigid, tol);
        CHECK(res.skinned_num + res.rigid_num > 0);
        worst = fmax(worst, fmax(res.skinned, res.rigid));
    }
    if (step)
        printf("%s: frames %u .. %u every %u: largest residual %.3g (%.3g of the model size)\n",
               path, (unsigned)r->frame_first, (unsigned)r->frame_last, (unsigned)step, worst,
               worst / r->model_size);
    gl_close(&d);
    niff_gltf_free(g);
    niff_view_free(v);
    niff_free(f);
}

static void check_file_at(const char *path, int shared, float extra_frame)
{
    check_frames(path, shared, extra_frame, 0, 1.0);
}

static void check_file(const char *path, int shared)
{
    check_file_at(path, shared, -1);
}

/* The real envelope files at every frame, within 1e-4 of the model size
 * (issue 20). kirikobu has a vertex whose weights sum to 97.4 %: the export
 * keeps that sum (before issue 20 it renormalised, and the vertex was 0.106
 * from niff pose, 1 % of the model size). */
static void test_env_animal(void)
{
    NEED_CLI();
    check_frames(NIFF_SHARED_DIR "/real/env_animal.niff", 1, -1, 1, 1e-4);
}

static void test_kirikobu(void)
{
    NEED_CLI();
    check_frames(NIFF_SHARED_DIR "/real/kirikobu.niff", 1, -1, 1, 1e-4);
}

static void test_arm(void)
{
    NEED_CLI();
    check_file(NIFF_SOURCE_DIR "/examples/arm.niff", 0);
}

/* Writes the arm with its elbow bending from 0 to 150 degrees over 10 frames
 * (KEY Anims) to path; shift moves the WeightedPart's first vertex in its
 * second node's copy by that much along X. 0 on success. */
static int write_arm_bending(const char *path, float shift)
{
    niff_error err;
    niff_file *f = niff_read_file(NIFF_SOURCE_DIR "/examples/arm.niff", NULL, &err);
    CHECK(f != NULL);
    if (!f) return -1;
    niff_anim_group *g = &f->anim_list.anim_group[1]; /* the elbow's */
    niff_anim *a = niffi_alloc(f, 2 * sizeof *a);
    CHECK(a != NULL);
    if (!a) {
        niff_free(f);
        return -1;
    }
    for (int k = 0; k < 2; k++) {
        a[k] = g->anim[0];
        a[k].anim_tag = NIFF_TAG_ANIM_KEY;
        a[k].this_anim_index = (uint32_t)k;
        a[k].key = k ? 10u : 0u;
        a[k].next_key = 10;
        a[k].interpolation_type = 1; /* LINEAR */
        a[k].rotate_axis_z = k ? 2.61799388f : 0.0f;
    }
    g->anim = a;
    g->anim_num = 2;
    g->anim_type = 3; /* KEY */
    if (shift != 0) {
        const niff_weighted_part *wp = &f->envelope_list.envelope[0].weighted_part[0];
        f->vtx_list.vtx_group[wp->weight_vtx_group_index[1]].vtx[0].x_coordinate += shift;
    }
    niff_write_opts wo;
    memset(&wo, 0, sizeof wo);
    wo.flags = NIFF_WRITE_NO_CHECK;
    int rc = niff_write_file(f, path, &wo, &err);
    CHECK_EQ_INT(rc, 0);
    niff_free(f);
    return rc;
}

/* The arm with its elbow bending from 0 to 150 degrees over 10 frames (KEY
 * Anims): the MorphPart's weights move through its tables. */
static void test_arm_bending(void)
{
    char path[512];
    NEED_CLI();
    tmp_path(path, sizeof path, "arm_bending.niff");
    if (write_arm_bending(path, 0) == 0) check_file(path, 0);
}

/* The bending arm with one WeightedPart copy moved 0.5 along X: no bind
 * pose puts its copies together, so no glTF skin reproduces the envelope
 * (before issue 20 the export skinned it anyway, silently up to 0.106 off,
 * 2.5 % of the model size).
 * It is exported as the mesh niff pose deforms, one morph target a frame
 * (baked_meshes 1, a note), and every frame matches niff pose within 1e-4
 * of the model size. */
static void test_arm_baked(void)
{
    char path[512];
    niff_error err;
    NEED_CLI();
    tmp_path(path, sizeof path, "arm_unskinnable.niff");
    if (write_arm_bending(path, 0.5f) != 0) return;
    niff_file *f = niff_read_file(path, NULL, &err);
    CHECK(f != NULL);
    niff_gltf *g = f ? niff_gltf_export(f, NULL, &err) : NULL;
    CHECK(g != NULL);
    if (g) {
        int found = 0;
        CHECK_EQ_U32(g->report.baked_mesh_num, 1);
        CHECK_EQ_U32(g->report.skin_num, 0);
        CHECK_EQ_U32(g->report.morph_target_num, 10);
        for (uint32_t i = 0; i < g->report.note_num; i++)
            found |= strstr(g->report.note[i], "no glTF skin reproduces its envelope") != NULL &&
                     strstr(g->report.note[i], "one morph target a frame") != NULL;
        CHECK(found);
        for (uint32_t i = 0; i < g->report.note_num; i++)
            CHECK(strstr(g->report.note[i], "zero-length normals") == NULL);
    }
    niff_gltf_free(g);
    niff_free(f);
    check_frames(path, 0, -1, 1, 1e-4);
    char out[512];
    tmp_path(out, sizeof out, "arm_unskinnable.glb");
    run_result r = run_cli(ARGS("export", path, "-o", out, "--json"));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.out.data && strstr(r.out.data, "\"baked_meshes\":1"));
    CHECK(r.out.data && strstr(r.out.data, "no glTF skin reproduces its envelope"));
    run_free(&r);
}

/* The NIFF 1.0 cube moved by KEY Anims that hold (STATIC interpolation):
 * the export's STEP channels give the held value between integer frames
 * too (at 9.5 the cube has not moved yet; LINEAR samples would be half way). */
static void test_step_keys(void)
{
    niff_error err;
    char path[512];
    NEED_CLI();
    niff_file *f = niff_read_file(NIFF_SOURCE_DIR "/examples/cube_niff1.niff", NULL, &err);
    CHECK(f != NULL);
    if (!f) return;
    niff_anim_group *g = &f->anim_list.anim_group[0];
    niff_anim *a = niffi_alloc(f, 2 * sizeof *a);
    CHECK(a != NULL);
    if (!a) {
        niff_free(f);
        return;
    }
    for (int k = 0; k < 2; k++) {
        a[k] = g->anim[0];
        a[k].anim_tag = NIFF_TAG_ANIM_KEY;
        a[k].this_anim_index = (uint32_t)k;
        a[k].key = k ? 10u : 0u;
        a[k].next_key = 10;
        a[k].interpolation_type = 0; /* STATIC: hold */
        a[k].translate_y = k ? 3.0f : 0.5f;
    }
    g->anim = a;
    g->anim_num = 2;
    g->anim_type = 3;
    tmp_path(path, sizeof path, "cube_steps.niff");
    niff_write_opts wo;
    memset(&wo, 0, sizeof wo);
    wo.flags = NIFF_WRITE_NO_CHECK;
    CHECK_EQ_INT(niff_write_file(f, path, &wo, &err), 0);
    niff_gltf *gl = niff_gltf_export(f, NULL, &err);
    CHECK(gl != NULL);
    gl_doc d;
    if (gl && gl_open(&d, gl->data, gl->size) == 0) {
        const cJSON *smp = cJSON_GetArrayItem(gl_get(gl_at(&d, "animations", 0), "samplers"), 0);
        CHECK_STR(cJSON_GetStringValue(gl_get(smp, "interpolation")), "STEP");
        gl_close(&d);
    }
    niff_gltf_free(gl);
    niff_free(f);
    check_file_at(path, 0, 9.5f);
}

/* The NIFF 1.0 cube with FULL shape animation (tri_anim_type VTX_FULL):
 * frame 1 stretches it to twice its height, frame 2 flattens it; the
 * export's morph targets and weights give the posed view's shape at every
 * frame and between frames (linear, like the view). */
static void test_shape_animation(void)
{
    niff_error err;
    char path[512];
    NEED_CLI();
    niff_file *f = niff_read_file(NIFF_SOURCE_DIR "/examples/cube_niff1.niff", NULL, &err);
    CHECK(f != NULL);
    if (!f) return;
    niff_tri_group *tg = &f->tri_list.tri_group[0];
    const niff_vtx_group *base = &f->vtx_list.vtx_group[tg->vtx.group_index[0]];
    /* two more VtxGroups (the builder extends only its own models) */
    uint32_t n = f->vtx_list.vtx_group_num, g[3] = {tg->vtx.group_index[0], n, n + 1};
    niff_vtx_group *groups = niffi_alloc(f, (n + 2) * sizeof *groups);
    CHECK(groups != NULL);
    if (!groups) {
        niff_free(f);
        return;
    }
    memcpy(groups, f->vtx_list.vtx_group, n * sizeof *groups);
    for (int k = 0; k < 2; k++) {
        niff_vtx_group *ng = &groups[n + k];
        *ng = *base;
        ng->this_vtx_group_index = n + (uint32_t)k;
        ng->vtx = niffi_alloc(f, 8 * sizeof *ng->vtx);
        CHECK(ng->vtx != NULL);
        if (!ng->vtx) {
            niff_free(f);
            return;
        }
        for (int i = 0; i < 8; i++) {
            ng->vtx[i] = base->vtx[i];
            ng->vtx[i].y_coordinate *= k ? 0.25f : 2.0f;
        }
    }
    f->vtx_list.vtx_group = groups;
    f->vtx_list.vtx_group_num = n + 2;
    uint32_t *gi = niffi_alloc(f, sizeof g);
    CHECK(gi != NULL);
    if (!gi) {
        niff_free(f);
        return;
    }
    memcpy(gi, g, sizeof g);
    tg->vtx.group_index = gi;
    tg->tri_anim_type = NIFF_TRI_ANIM_VTX_FULL;
    tg->tri_anim_frame_num = 2;
    tmp_path(path, sizeof path, "cube_shapes.niff");
    niff_write_opts wo;
    memset(&wo, 0, sizeof wo);
    wo.flags = NIFF_WRITE_NO_CHECK;
    CHECK_EQ_INT(niff_write_file(f, path, &wo, &err), 0);
    niff_gltf *gl = niff_gltf_export(f, NULL, &err);
    CHECK(gl && gl->report.morph_target_num == 2 && gl->report.frame_last == 2);
    niff_gltf_free(gl);
    /* the view's vertex 0 (corner 1, y = -0.5, lifted by 0.5) at frame 1 and 1.5 */
    niff_view *v = niff_view_create(f, NULL, &err);
    niff_pose *p = niff_pose_create(f, NULL, &err);
    CHECK(v && p && v->mesh[0].key_num == 3);
    if (v && p) {
        niff_view_pose(v, p->world, 1);
        CHECK_NEAR(v->mesh[0].posed_position[1], -0.5, 1e-6);
        niff_view_pose(v, p->world, 1.5f);
        CHECK_NEAR(v->mesh[0].posed_position[1], 0.5 - 0.5 * (2.0 + 0.25) / 2, 1e-6);
    }
    niff_pose_free(p);
    niff_view_free(v);
    niff_free(f);
    check_file_at(path, 0, 1.5f);
}

/* ../shared/models/Monster.glb (a Khronos sample) through `niff import` with
 * its default weight pruning: some joints then share only a few, nearly
 * coplanar vertices with the others, which leaves their affine bind matrices
 * open. Before issue 20 the bind-pose recovery fell back to rigid fits
 * there (skin_fit.max_relative 0.092) and the GLB deformed up to 0.38 of the
 * model size away from `niff pose`; now every frame is within 1e-4 of the
 * model size. Needs the CLI's Assimp front end (skipped without it). */
static void test_monster_import(void)
{
    char out[512];
    NEED_CLI();
    FILE *probe = fopen(NIFF_SHARED_DIR "/models/Monster.glb", "rb");
    if (!probe) SKIP_SHARED(NIFF_SHARED_DIR "/models/Monster.glb is absent");
    fclose(probe);
    tmp_path(out, sizeof out, "monster.niff");
    run_result r = run_cli(ARGS("import", NIFF_SHARED_DIR "/models/Monster.glb", "-o", out));
#ifndef NIFF_TEST_HAVE_ASSIMP
    if (r.status == 1 && r.err.data && strstr(r.err.data, "without Assimp")) {
        run_free(&r);
        SKIP("this niff has no Assimp front end");
    }
#endif
    int status = r.status;
    CHECK_EQ_INT(status, 0);
    run_free(&r);
    if (status == 0) check_frames(out, 0, -1, 1, 1e-4);
    /* imported at 120 frames a second, it exports at 120 (docs/decisions.md
     * "Frames to seconds"; before issue 20 at 30, 4x slower, no note) */
    char glb[512];
    tmp_path(glb, sizeof glb, "monster120.glb");
    r = run_cli(ARGS("import", NIFF_SHARED_DIR "/models/Monster.glb", "-o", out, "--fps", "120"));
    CHECK_EQ_INT(r.status, 0);
    run_free(&r);
    r = run_cli(ARGS("export", out, "-o", glb, "--json"));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.out.data && strstr(r.out.data, "\"seconds_per_frame_from\":\"file\""));
    CHECK(r.out.data && strstr(r.out.data, "\"seconds_per_frame\":0.008333334,"));
    CHECK(r.out.data && strstr(r.out.data, "animation at 120 frames a second"));
    run_free(&r);
}

static void test_rigid_files(void)
{
    static const char *const files[] = {"bathroom.niff", "pump.nif", "LMS-lod.niff", "cube.niff"};
    NEED_CLI();
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        char path[512];
        snprintf(path, sizeof path, "%s/real/%s", NIFF_SHARED_DIR, files[i]);
        check_file(path, 1);
    }
}

int main(void)
{
    if (make_tmpdir("test_gltf_eval") != 0) return 1;
    RUN(test_env_animal);
    RUN(test_kirikobu);
    RUN(test_arm);
    RUN(test_arm_bending);
    RUN(test_arm_baked);
    RUN(test_step_keys);
    RUN(test_shape_animation);
    RUN(test_rigid_files);
    RUN(test_monster_import);
    remove_tmpdir();
    return test_summary();
}

#else

static void test_needs_cjson(void)
{
    SKIP("built without cJSON (libcjson-dev): the independent glTF evaluator is not built");
}

int main(void)
{
    RUN(test_needs_cjson);
    return test_summary();
}

#endif
