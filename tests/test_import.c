/* The importer's library side (niff/import.h) on scene descriptions built
 * here: exact part layout, node-space coordinates, weights in percent,
 * EnvelopeTris as real files lay them out, null Objs for > 32 children,
 * textures, channels, MorphParts, the pose niff evaluates against skinning
 * computed here from the description (linear blend skinning with
 * slerp/lerp, written independently of src/import/), every output checked
 * with 0 errors and rewritten byte-identically, and the errors bad input
 * gets (code and path). */
#define _POSIX_C_SOURCE 200809L /* for test_util.h */
#include <math.h>
#include <stdlib.h>

#include <niff/build.h>
#include <niff/check.h>
#include <niff/eval.h>
#include <niff/gltf.h>
#include <niff/import.h>
#include <niff/niff.h>
#include <niff/view.h>

#include "test.h"
#include "test_util.h"

#define PI 3.14159265358979323846

/* ---- a reference skin, from the description alone ----------------------------- */

static void m4_identity(double m[16])
{
    for (int i = 0; i < 16; i++) m[i] = i % 5 == 0;
}

static void m4_mul(double o[16], const double a[16], const double b[16])
{
    double t[16];
    for (int r = 0; r < 4; r++)
        for (int c = 0; c < 4; c++) {
            t[r * 4 + c] = 0;
            for (int k = 0; k < 4; k++) t[r * 4 + c] += a[r * 4 + k] * b[k * 4 + c];
        }
    memcpy(o, t, sizeof t);
}

static void lerp_keys(const niff_import_vec_key *k, uint32_t n, double t, double out[3])
{
    if (t <= k[0].time || n == 1) {
        for (int c = 0; c < 3; c++) out[c] = k[0].value[c];
        return;
    }
    uint32_t i = 0;
    while (i + 1 < n && k[i + 1].time <= t) i++;
    if (i + 1 == n) {
        for (int c = 0; c < 3; c++) out[c] = k[i].value[c];
        return;
    }
    double u = (t - k[i].time) / (k[i + 1].time - k[i].time);
    for (int c = 0; c < 3; c++) out[c] = k[i].value[c] + (k[i + 1].value[c] - k[i].value[c]) * u;
}

static void slerp_keys(const niff_import_quat_key *k, uint32_t n, double t, double q[4])
{
    uint32_t i = 0;
    while (i + 1 < n && k[i + 1].time <= t) i++;
    double a[4], b[4], u = 0, d = 0;
    for (int c = 0; c < 4; c++) a[c] = k[i].value[c], b[c] = k[i + 1 < n ? i + 1 : i].value[c];
    if (i + 1 < n && t > k[i].time) u = (t - k[i].time) / (k[i + 1].time - k[i].time);
    for (int c = 0; c < 4; c++) d += a[c] * b[c];
    if (d < 0)
        for (int c = 0; c < 4; c++) b[c] = -b[c], d = -d;
    double w = acos(fmin(1.0, d)), sa = 1 - u, sb = u;
    if (w > 1e-9) sa = sin((1 - u) * w) / sin(w), sb = sin(u * w) / sin(w);
    double l = 0;
    for (int c = 0; c < 4; c++) q[c] = sa * a[c] + sb * b[c], l += q[c] * q[c];
    for (int c = 0; c < 4; c++) q[c] /= sqrt(l);
}

static void trs_matrix(const double t[3], const double q[4], const double s[3], double m[16])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    double r[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
                   2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                   2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
    m4_identity(m);
    for (int a = 0; a < 3; a++) {
        for (int b = 0; b < 3; b++) m[a * 4 + b] = r[a * 3 + b] * s[b];
        m[a * 4 + 3] = t[a];
    }
}

/* World matrices of the description's nodes at `ticks` (channels: T·R·S). */
static void ref_worlds(const niff_import_scene *s, const niff_import_animation *a, double ticks,
                       double (*world)[16])
{
    for (uint32_t i = 0; i < s->node_num; i++) {
        double local[16];
        for (int k = 0; k < 16; k++) local[k] = s->node[i].transform[k];
        for (uint32_t c = 0; a && c < a->channel_num; c++) {
            const niff_import_channel *ch = &a->channel[c];
            if (ch->node != i) continue;
            double t[3], q[4], sc[3];
            lerp_keys(ch->position, ch->position_num, ticks, t);
            slerp_keys(ch->rotation, ch->rotation_num, ticks, q);
            lerp_keys(ch->scale, ch->scale_num, ticks, sc);
            trs_matrix(t, q, sc, local);
        }
        if (s->node[i].parent == NIFF_NONE)
            memcpy(world[i], local, sizeof local);
        else
            m4_mul(world[i], world[s->node[i].parent], local);
    }
}

/* The documented pruning: drop weights below min (fraction), keep the
 * max_nodes largest, renormalise. */
static void ref_skin_vertex(const niff_import_mesh *m, uint32_t v, double (*world)[16], double min,
                            uint32_t max_nodes, double out[3])
{
    double w[64], pos[64][3];
    uint32_t n = 0;
    for (uint32_t b = 0; b < m->bone_num; b++) {
        for (uint32_t k = 0; k < m->bone[b].weight_num; k++) {
            if (m->bone[b].vertex[k] != v || !(m->bone[b].weight[k] > 0)) continue;
            double off[16], bw[16],
                p[3] = {m->position[v * 3], m->position[v * 3 + 1], m->position[v * 3 + 2]};
            for (int i = 0; i < 16; i++) off[i] = m->bone[b].offset[i];
            m4_mul(bw, world[m->bone[b].node], off);
            for (int r = 0; r < 3; r++)
                pos[n][r] =
                    bw[r * 4] * p[0] + bw[r * 4 + 1] * p[1] + bw[r * 4 + 2] * p[2] + bw[r * 4 + 3];
            w[n++] = m->bone[b].weight[k];
        }
    }
    /* sort by weight, descending (n is small) */
    for (uint32_t i = 0; i < n; i++)
        for (uint32_t j = i + 1; j < n; j++)
            if (w[j] > w[i]) {
                double t = w[i], tp[3];
                w[i] = w[j], w[j] = t;
                memcpy(tp, pos[i], sizeof tp), memcpy(pos[i], pos[j], sizeof tp),
                    memcpy(pos[j], tp, sizeof tp);
            }
    double sum = 0;
    uint32_t keep = 0;
    while (keep < n && keep < max_nodes && w[keep] >= min) sum += w[keep++];
    out[0] = out[1] = out[2] = 0;
    for (uint32_t i = 0; i < keep; i++)
        for (int r = 0; r < 3; r++) out[r] += w[i] / sum * pos[i][r];
}

/* ---- helpers -------------------------------------------------------------------- */

static void translation(float m[16], float x, float y, float z)
{
    for (int i = 0; i < 16; i++) m[i] = i % 5 == 0;
    m[3] = x, m[7] = y, m[11] = z;
}

/* Every diagnostic printed; errors and warnings counted (the importer's
 * output has neither). */
static uint32_t check_errors(const niff_file *f)
{
    niff_check_result r;
    niff_check(f, NULL, &r);
    for (uint32_t i = 0; i < r.diag_num; i++) {
        char line[512];
        niff_check_format(&r.diag[i], line, sizeof line);
        fprintf(stderr, "  %s\n", line);
    }
    uint32_t n = r.error_num + r.warning_num;
    niff_diag_list_free(&r);
    return n;
}

/* Written, read back and written again: the same bytes. */
static void check_rewrite(const niff_file *f)
{
    niff_error err;
    if (getenv("NIFF_TEST_KEEP")) {
        static int n;
        char path[64];
        snprintf(path, sizeof path, "/tmp/imp/t%d.niff", n++);
        niff_write_file(f, path, NULL, &err);
    }
    size_t n = niff_write_memory(f, NULL, NULL, 0, &err);
    CHECK(n > 0);
    if (!n) {
        fprintf(stderr, "  write: %s: %s\n", err.path, err.message);
        return;
    }
    uint8_t *a = malloc(n), *b = malloc(n);
    CHECK(niff_write_memory(f, NULL, a, n, &err) == n);
    niff_file *g = niff_read_memory(a, n, NULL, &err);
    CHECK(g != NULL);
    if (g) {
        CHECK(niff_write_memory(g, NULL, b, n, &err) == n);
        CHECK_MEM(a, b, n);
        niff_free(g);
    }
    free(a);
    free(b);
}

/* Largest distance between niff's pose at `frame` and the reference skin at
 * `ticks`, over every triangle corner of the node's skin (EnvelopeTris follow
 * the meshes' triangles in order). */
static double pose_error(const niff_file *f, uint32_t envelope, const niff_import_scene *s,
                         uint32_t skin_node, const niff_import_animation *a, double ticks,
                         float frame, double min, uint32_t max_nodes)
{
    niff_error err;
    niff_pose *pose = niff_pose_create(f, NULL, &err);
    niff_compiled_envelope *env = niff_envelope_compile(f, envelope, NULL, &err);
    CHECK(pose && env);
    if (!pose || !env) {
        niff_pose_free(pose);
        niff_envelope_free(env);
        return 1e30;
    }
    niff_pose_set_time(pose, frame);
    niff_pose_update(pose);
    float *out = malloc(niff_envelope_output_floats(env) * sizeof *out);
    niff_envelope_evaluate(env, pose->world, out);
    double(*world)[16] = malloc(s->node_num * sizeof *world);
    ref_worlds(s, a, ticks, world);
    const niff_envelope *e = &f->envelope_list.envelope[envelope];
    double worst = 0;
    uint32_t t = 0;
    for (uint32_t m = 0; m < s->mesh_num; m++) {
        const niff_import_mesh *mesh = &s->mesh[m];
        if (mesh->node != skin_node || !mesh->bone_num) continue;
        for (uint32_t k = 0; k < mesh->triangle_num; k++, t++) {
            for (int c = 0; c < 3; c++) {
                const niff_envelope_vtx *v = &e->envelope_tri[t].envelope_vtx[c];
                const niff_eval_part *p =
                    niff_envelope_part(env, v->kind_of_envelope_part, v->envelope_part_index);
                double ref[3];
                ref_skin_vertex(mesh, mesh->triangle[k * 3 + c], world, min, max_nodes, ref);
                double d = sqrt(pow(out[p->x + v->vtx_index] - ref[0], 2) +
                                pow(out[p->y + v->vtx_index] - ref[1], 2) +
                                pow(out[p->z + v->vtx_index] - ref[2], 2));
                worst = fmax(worst, d);
            }
        }
    }
    if (getenv("NIFF_TEST_VERBOSE")) fprintf(stderr, "  pose error at %g: %.3g\n", ticks, worst);
    free(world);
    free(out);
    niff_envelope_free(env);
    niff_pose_free(pose);
    return worst;
}

/* ---- the arm: two bones, a strip of quads along X ---------------------------------- */

/* Nodes: 0 "arm" (identity), 1 "upper" (at the origin), 2 "lower" (at x = 2).
 * Vertices i = 0..9: x = i / 2, y = ±0.5 alternating (pairs at x = 0..4).
 * Weights: x < 2 upper 100 %, x = 2 half and half, x > 2 lower 100 %. */
typedef struct arm {
    niff_import_node node[3];
    float position[30];
    uint32_t triangle[24];
    niff_import_bone bone[2];
    uint32_t bv[2][10];
    float bw[2][10];
    niff_import_mesh mesh;
    niff_import_scene scene;
    niff_import_quat_key rot[3];
    niff_import_vec_key pos[1], scl[1];
    niff_import_channel channel;
    niff_import_animation anim;
} arm;

static void make_arm(arm *a)
{
    memset(a, 0, sizeof *a);
    a->node[0] = (niff_import_node){"arm", NIFF_NONE, {0}};
    a->node[1] = (niff_import_node){"upper", 0, {0}};
    a->node[2] = (niff_import_node){"lower", 1, {0}};
    translation(a->node[0].transform, 0, 0, 0);
    translation(a->node[1].transform, 0, 0, 0);
    translation(a->node[2].transform, 2, 0, 0);
    for (int i = 0; i < 10; i++) {
        a->position[i * 3] = (float)(i / 2);
        a->position[i * 3 + 1] = i % 2 ? 0.5f : -0.5f;
        a->position[i * 3 + 2] = 0;
    }
    for (int q = 0; q < 4; q++) { /* quad q: vertices 2q, 2q+1, 2q+2, 2q+3 */
        uint32_t *t = &a->triangle[q * 6];
        t[0] = 2 * q, t[1] = 2 * q + 2, t[2] = 2 * q + 1;
        t[3] = 2 * q + 1, t[4] = 2 * q + 2, t[5] = 2 * q + 3;
    }
    uint32_t nu = 0, nl = 0;
    for (uint32_t v = 0; v < 10; v++) {
        int x = (int)(v / 2);
        if (x <= 2) a->bv[0][nu] = v, a->bw[0][nu++] = x < 2 ? 1.0f : 0.5f;
        if (x >= 2) a->bv[1][nl] = v, a->bw[1][nl++] = x > 2 ? 1.0f : 0.5f;
    }
    a->bone[0] = (niff_import_bone){"upper", 1, {0}, nu, a->bv[0], a->bw[0]};
    a->bone[1] = (niff_import_bone){"lower", 2, {0}, nl, a->bv[1], a->bw[1]};
    translation(a->bone[0].offset, 0, 0, 0);
    translation(a->bone[1].offset, -2, 0, 0);
    a->mesh = (niff_import_mesh){"skin", 0, NIFF_NONE,   10, a->position, NULL, NULL,
                                 NULL,   8, a->triangle, 2,  a->bone,     0,    NULL};
    a->scene.node_num = 3;
    a->scene.node = a->node;
    a->scene.mesh_num = 1;
    a->scene.mesh = &a->mesh;
}

/* lower turns about Z: 0 at tick 0, 90° at tick 10, 150° at tick 20 (30 ticks/s). */
static void animate_arm(arm *a)
{
    double h[3] = {0, PI / 4, PI * 75 / 180};
    for (int k = 0; k < 3; k++)
        a->rot[k] = (niff_import_quat_key){10.0 * k, {(float)cos(h[k]), 0, 0, (float)sin(h[k])}};
    a->pos[0] = (niff_import_vec_key){0, {2, 0, 0}};
    a->scl[0] = (niff_import_vec_key){0, {1, 1, 1}};
    a->channel = (niff_import_channel){2, 1, 3, 1, a->pos, a->rot, a->scl};
    a->anim = (niff_import_animation){"bend", 30, 20, 1, &a->channel, 0, NULL};
    a->scene.animation_num = 1;
    a->scene.animation = &a->anim;
}

#define CHECK_VTX(v, x, y, z)                    \
    do {                                         \
        CHECK_NEAR((v).x_coordinate, (x), 1e-6); \
        CHECK_NEAR((v).y_coordinate, (y), 1e-6); \
        CHECK_NEAR((v).z_coordinate, (z), 1e-6); \
    } while (0)

static const char *name_of(const niff_file *f, uint32_t i)
{
    return i < f->name_list.name_num ? f->name_list.name[i].name : "(none)";
}

static void test_arm_layout(void)
{
    arm a;
    make_arm(&a);
    niff_import_report r;
    niff_error err;
    niff_file *f = niff_import(&a.scene, NULL, &r, &err);
    CHECK(f != NULL);
    if (!f) {
        fprintf(stderr, "  %s: %s\n", err.path, err.message);
        return;
    }
    /* Objs: NIFF_Scene_Root, arm, upper, lower */
    CHECK_EQ_U32(f->obj_list.obj_num, 4);
    CHECK_STR(name_of(f, f->obj_list.obj[0].obj_name_index), "NIFF_Scene_Root");
    CHECK_STR(name_of(f, f->obj_list.obj[3].obj_name_index), "lower");
    CHECK_EQ_U32(f->scene_list.scene_obj_link_num, 1);
    CHECK_EQ_U32(f->obj_list.obj[3].obj_parent_link, 2);
    CHECK_NEAR(f->anim_list.anim_group[f->obj_list.obj[3].obj_anim_link].anim[0].translate_x, 2, 0);
    CHECK_EQ_U32(f->obj_list.obj[1].obj_shape_link, 0);
    CHECK_EQ_U32(f->shape_list.shape[0].kind_of_node_for_geometry, NIFF_TAG_ENVELOPE);
    CHECK_EQ_U32(f->envelope_list.envelope_num, 1);
    const niff_envelope *e = &f->envelope_list.envelope[0];
    CHECK_EQ_U32(e->full_weighted_part_num, 2);
    CHECK_EQ_U32(e->weighted_part_num, 1);
    CHECK_EQ_U32(e->morph_part_num, 0);
    CHECK_EQ_U32(e->envelope_tri_num, 8);
    /* FullWeightedPart 0: upper (Obj 2), vertices 0-3 as they are */
    const niff_full_weighted_part *fw0 = &e->full_weighted_part[0],
                                  *fw1 = &e->full_weighted_part[1];
    CHECK_EQ_U32(fw0->kind_of_transform_node_full, NIFF_TAG_OBJ_LIST);
    CHECK_EQ_U32(fw0->transform_node_index_full, 2);
    CHECK_EQ_U32(fw1->transform_node_index_full, 3);
    const niff_vtx_group *g0 = &f->vtx_list.vtx_group[fw0->full_weighted_vtx_group_index];
    const niff_vtx_group *g1 = &f->vtx_list.vtx_group[fw1->full_weighted_vtx_group_index];
    CHECK_EQ_U32(g0->vtx_num, 4);
    CHECK_EQ_U32(g1->vtx_num, 4);
    CHECK_VTX(g0->vtx[3], 1, 0.5, 0);
    /* lower's vertices in lower's space: x - 2 */
    CHECK_VTX(g1->vtx[0], 1, -0.5, 0);
    CHECK_VTX(g1->vtx[3], 2, 0.5, 0);
    /* the WeightedPart: vertices 4, 5 (x = 2) in each node's space, 50 % each */
    const niff_weighted_part *w = &e->weighted_part[0];
    CHECK_EQ_U32(w->affected_node_num, 2);
    CHECK_EQ_U32(w->affected_node_index[0], 2);
    CHECK_EQ_U32(w->affected_node_index[1], 3);
    CHECK_VTX(f->vtx_list.vtx_group[w->weight_vtx_group_index[0]].vtx[1], 2, 0.5, 0);
    CHECK_VTX(f->vtx_list.vtx_group[w->weight_vtx_group_index[1]].vtx[1], 0, 0.5, 0);
    CHECK_NEAR(f->weight_list.weight_group[w->weight_group_index[0]].weight[0], 50, 0);
    CHECK_NEAR(f->weight_list.weight_group[w->weight_group_index[1]].weight[1], 50, 0);
    /* triangle 2 (quad 1: vertices 2, 4, 3) spans upper and the blend: the
     * WeightedPart owns it; weight_index_tri is the blend vertex's index */
    const niff_envelope_tri *t2 = &e->envelope_tri[2];
    CHECK_EQ_U32(t2->kind_of_envelope_for_tri, NIFF_TAG_WEIGHTED_PART);
    CHECK_EQ_U32(t2->envelope_vtx[0].kind_of_envelope_part, NIFF_TAG_FULL_WEIGHTED_PART);
    CHECK_EQ_U32(t2->envelope_vtx[0].vtx_index, 2);
    CHECK_EQ_U32(t2->envelope_vtx[1].kind_of_envelope_part, NIFF_TAG_WEIGHTED_PART);
    CHECK_EQ_U32(t2->envelope_vtx[1].vtx_index, 0);
    CHECK_EQ_U32(t2->envelope_vtx[1].weight_index, 0);
    CHECK_EQ_U32(t2->envelope_vtx[0].weight_index, NIFF_NONE);
    CHECK_EQ_U32(t2->weight_index_tri, 0);
    /* triangle 0 (vertices 0, 2, 1) lies in upper: its own TriNv entry 0 */
    CHECK_EQ_U32(e->envelope_tri[0].kind_of_envelope_for_tri, NIFF_TAG_FULL_WEIGHTED_PART);
    CHECK_EQ_U32(e->envelope_tri[0].tri_nv_index, 0);
    CHECK_EQ_U32(e->envelope_tri[1].tri_nv_index, 1);
    CHECK_EQ_U32(e->envelope_tri[0].weight_index_tri, NIFF_NONE);
    /* report */
    CHECK_EQ_U32(r.full_weighted_part_num, 2);
    CHECK_EQ_U32(r.weighted_part_num, 1);
    CHECK_EQ_U32(r.envelope_vtx_num, 10);
    CHECK_EQ_U32(r.weight_num, 12);
    CHECK_EQ_U32(r.pruned_weight_num, 0);
    CHECK_EQ_U32(r.renormalised_vtx_num, 0);
    CHECK_NEAR(r.model_size, sqrt(17.0), 1e-9);
    CHECK_EQ_U32(check_errors(f), 0);
    check_rewrite(f);
    CHECK_NEAR(pose_error(f, 0, &a.scene, 0, NULL, 0, 0, 0.01, 4), 0, 1e-6);
    niff_free(f);
}

static void test_arm_animation(void)
{
    arm a;
    make_arm(&a);
    animate_arm(&a);
    niff_import_report r;
    niff_error err;
    niff_file *f = niff_import(&a.scene, NULL, &r, &err);
    CHECK(f != NULL);
    if (!f) {
        fprintf(stderr, "  %s: %s\n", err.path, err.message);
        return;
    }
    CHECK_EQ_U32(r.frame_rate, 30);
    CHECK_NEAR(r.seconds_per_frame, 1.0 / 30, 1e-12);
    CHECK_EQ_U32(r.animated_node_num, 1);
    const niff_anim_group *g = &f->anim_list.anim_group[f->obj_list.obj[3].obj_anim_link];
    CHECK_EQ_U32(g->use_animation_channel,
                 NIFF2_ANIM_CHANNEL_ROTATE_X | NIFF2_ANIM_CHANNEL_ROTATE_Y |
                     NIFF2_ANIM_CHANNEL_ROTATE_Z | NIFF2_ANIM_CHANNEL_TRANSLATION |
                     NIFF2_ANIM_CHANNEL_CLASSICAL_SCALE | NIFF2_ANIM_CHANNEL_UNIQUE_SCALE);
    CHECK_EQ_U32(g->unique_scale_num, 1);
    CHECK_NEAR(g->unique_scale[0].scale_y, 1, 0);
    CHECK_EQ_U32(g->frame_rate, 30);
    /* a turn about Z alone: Z follows the keys exactly, X and Y stay 0 */
    CHECK(g->rotate_z_num >= 3);
    CHECK_EQ_U32(g->rotate_z[0].key, 0);
    CHECK_NEAR(g->rotate_z[g->rotate_z_num - 1].rotate_angle, PI * 150 / 180, 1e-6);
    CHECK_EQ_U32(g->translation_num, 1);
    CHECK_EQ_U32(check_errors(f), 0);
    check_rewrite(f);
    double times[4] = {0, 5, 10, 17.25};
    for (int i = 0; i < 4; i++)
        CHECK_NEAR(pose_error(f, 0, &a.scene, 0, &a.anim, times[i], (float)times[i], 0.01, 4), 0,
                   1e-5);
    niff_free(f);
}

static niff_file *import_ok(const niff_import_scene *s, const niff_import_opts *o,
                            niff_import_report *r)
{
    niff_error err;
    niff_file *f = niff_import(s, o, r, &err);
    if (!f) TEST_FAIL_("niff_import: %s: %s", err.path, err.message);
    return f;
}

static void test_pruning(void)
{
    arm a;
    make_arm(&a);
    /* vertex 9 (x = 4): lower 99.5 %, upper 0.5 % */
    a.bv[0][6] = 9, a.bw[0][6] = 0.005f, a.bone[0].weight_num = 7;
    a.bw[1][5] = 0.995f;
    niff_import_report r;
    niff_file *f = import_ok(&a.scene, NULL, &r);
    if (!f) return;
    const niff_envelope *e = &f->envelope_list.envelope[0];
    CHECK_EQ_U32(e->weighted_part_num, 1);
    CHECK_EQ_U32(f->vtx_list.vtx_group[e->weighted_part[0].weight_vtx_group_index[0]].vtx_num, 2);
    CHECK_EQ_U32(r.weight_num, 13);
    CHECK_EQ_U32(r.pruned_weight_num, 1);
    CHECK_EQ_U32(r.renormalised_vtx_num, 1);
    CHECK_NEAR(pose_error(f, 0, &a.scene, 0, NULL, 0, 0, 0.01, 4), 0, 1e-6);
    niff_free(f);

    /* --min-weight 0: the 0.5 % stays, vertex 9 joins the blend */
    niff_import_opts o = {0};
    o.flags = NIFF_IMPORT_KEEP_ALL_WEIGHTS;
    f = import_ok(&a.scene, &o, &r);
    if (!f) return;
    e = &f->envelope_list.envelope[0];
    const niff_weighted_part *w = &e->weighted_part[0];
    CHECK_EQ_U32(f->vtx_list.vtx_group[w->weight_vtx_group_index[0]].vtx_num, 3);
    CHECK_NEAR(f->weight_list.weight_group[w->weight_group_index[0]].weight[2], 0.5, 1e-5);
    CHECK_NEAR(f->weight_list.weight_group[w->weight_group_index[1]].weight[2], 99.5, 1e-5);
    CHECK_EQ_U32(r.pruned_weight_num, 0);
    CHECK_EQ_U32(check_errors(f), 0);
    CHECK_NEAR(pose_error(f, 0, &a.scene, 0, NULL, 0, 0, 0, 4), 0, 1e-6);
    niff_free(f);

    /* --max-nodes 1: every vertex rigid; a tie goes to the first bone */
    o.flags = 0;
    o.max_nodes = 1;
    f = import_ok(&a.scene, &o, &r);
    if (!f) return;
    e = &f->envelope_list.envelope[0];
    CHECK_EQ_U32(e->weighted_part_num, 0);
    CHECK_EQ_U32(e->full_weighted_part_num, 2);
    CHECK_EQ_U32(
        f->vtx_list.vtx_group[e->full_weighted_part[0].full_weighted_vtx_group_index].vtx_num, 6);
    CHECK_EQ_U32(r.pruned_weight_num, 3);
    CHECK_EQ_U32(check_errors(f), 0);
    CHECK_NEAR(pose_error(f, 0, &a.scene, 0, NULL, 0, 0, 0.01, 1), 0, 1e-6);
    niff_free(f);
}

static void expect_error(const niff_import_scene *s, const niff_import_opts *o, niff_code code,
                         const char *path)
{
    niff_error err;
    niff_file *f = niff_import(s, o, NULL, &err);
    CHECK(f == NULL);
    niff_free(f);
    CHECK_EQ_INT(err.code, code);
    CHECK_STR(err.path, path);
}

static int has_note(const niff_import_report *r, const char *text)
{
    for (uint32_t i = 0; i < r->note_num && i < NIFF_IMPORT_NOTE_MAX; i++)
        if (strstr(r->note[i], text)) return 1;
    return 0;
}

/* The frame: opts.seconds_per_frame, or the source's key rate
 * (NIFF_IMPORT_SOURCE_RATE); the arm's keys are 10 ticks apart at 30 ticks
 * a second. The keys' frames, frame_rate, the report and the pose at and
 * between frames follow. */
static void test_frames(void)
{
    arm a;
    make_arm(&a);
    animate_arm(&a);
    niff_import_opts o = {0};
    o.flags = NIFF_IMPORT_SOURCE_RATE;
    o.seconds_per_frame = 1.0 / 60; /* ignored: the flag wins */
    niff_import_report r;
    niff_error err;
    niff_file *f = niff_import(&a.scene, &o, &r, &err);
    CHECK(f != NULL);
    if (!f) return;
    CHECK_NEAR(r.seconds_per_frame, 1.0 / 3, 1e-15);
    CHECK_EQ_U32(r.frame_rate, 3);
    CHECK(has_note(&r, "frames at the source's key rate: 3 per second (keys 10 ticks apart at 30 "
                       "ticks per second)"));
    const niff_anim_group *g = &f->anim_list.anim_group[f->obj_list.obj[3].obj_anim_link];
    CHECK_EQ_U32(g->frame_rate, 3);
    CHECK_EQ_U32(f->anim_list.anim_group[0].frame_rate, 3);
    /* a key per source key, the middle one twice (90, then 60 degrees a frame):
     * a turn about Z is linear in RotateZ, so nothing between */
    CHECK_EQ_U32(g->rotate_z_num, 4);
    const uint32_t key[4] = {0, 1, 1, 2};
    const double slope[4] = {90, 90, 60, 60};
    for (uint32_t k = 0; k < g->rotate_z_num && k < 4; k++) {
        CHECK_EQ_U32(g->rotate_z[k].key, key[k]);
        CHECK_NEAR(g->rotate_z[k].differential_rotate_angle, PI * slope[k] / 180, 1e-5);
    }
    CHECK_NEAR(g->rotate_z[3].rotate_angle, PI * 150 / 180, 1e-6);
    CHECK_EQ_U32(check_errors(f), 0);
    for (int i = 0; i <= 8; i++) /* whole and between frames: ticks = 10 frames */
        CHECK_NEAR(pose_error(f, 0, &a.scene, 0, &a.anim, i * 2.5, (float)(i * 0.25), 0.01, 4), 0,
                   1e-5);
    niff_free(f);

    o.flags = 0; /* 60 frames a second: the keys at frames 0, 20, 40 */
    f = niff_import(&a.scene, &o, &r, &err);
    CHECK(f != NULL);
    if (!f) return;
    CHECK_NEAR(r.seconds_per_frame, 1.0 / 60, 0);
    CHECK_EQ_U32(r.frame_rate, 60);
    g = &f->anim_list.anim_group[f->obj_list.obj[3].obj_anim_link];
    CHECK_EQ_U32(g->frame_rate, 60);
    CHECK_EQ_U32(g->rotate_z[0].key, 0);
    CHECK_EQ_U32(g->rotate_z[g->rotate_z_num - 1].key, 40);
    CHECK_EQ_U32(check_errors(f), 0);
    const double ticks[4] = {0, 7.5, 15, 20};
    for (int i = 0; i < 4; i++)
        CHECK_NEAR(pose_error(f, 0, &a.scene, 0, &a.anim, ticks[i], (float)(ticks[i] * 2), 0.01, 4),
                   0, 1e-5);
    niff_free(f);

    o.seconds_per_frame = 2.5; /* frame_rate is the nearest whole number: 0 */
    f = import_ok(&a.scene, &o, &r);
    CHECK_EQ_U32(r.frame_rate, 0);
    niff_free(f);

    /* one key per list: no spacing, so 1/30 s, with a note */
    a.channel.rotation_num = 1;
    o.flags = NIFF_IMPORT_SOURCE_RATE;
    f = import_ok(&a.scene, &o, &r);
    CHECK_NEAR(r.seconds_per_frame, 1.0 / 30, 0);
    CHECK_EQ_U32(r.frame_rate, 30);
    CHECK(has_note(&r, "no spacing"));
    niff_free(f);
}

/* Frames that cannot be: a bad seconds_per_frame, keys off the source's
 * grid, a last key beyond frame 2^24. E0206 naming the option or the key. */
static void test_bad_frames(void)
{
    arm a;
    make_arm(&a);
    animate_arm(&a);
    niff_import_opts o = {0};
    const double bad[5] = {-1.0 / 30, NAN, INFINITY, 1e-7, -0.0 - 1e-300};
    for (int i = 0; i < 5; i++) {
        o.seconds_per_frame = bad[i];
        expect_error(&a.scene, &o, NIFF_E_INVALID_ARGUMENT, "opts.seconds_per_frame");
    }
    o.seconds_per_frame = NIFF_IMPORT_MIN_SECONDS_PER_FRAME; /* 10^6 a second: 20 ticks at frame
                                                               666,667, within 2^24 */
    niff_import_report r;
    niff_file *f = import_ok(&a.scene, &o, &r);
    CHECK_EQ_U32(r.frame_rate, 1000000);
    niff_free(f);
    a.rot[2].time = 600; /* 20 s: frame 2 * 10^7 */
    expect_error(&a.scene, &o, NIFF_E_INVALID_ARGUMENT, "opts.seconds_per_frame");
    o.seconds_per_frame = 0; /* 1/30 s, and a key at 10^6 s */
    a.rot[2].time = 30e6;
    expect_error(&a.scene, &o, NIFF_E_INVALID_ARGUMENT, "opts.seconds_per_frame");
    a.rot[2].time = 25; /* keys 0, 10, 25: spacing 10, 25 is off it */
    o.flags = NIFF_IMPORT_SOURCE_RATE;
    expect_error(&a.scene, &o, NIFF_E_INVALID_ARGUMENT, "animation[0].channel[0].rotation[2]");
    a.rot[2].time = 20;
    a.rot[1].time = 1e-6; /* keys 10^-6 ticks apart: 3 * 10^7 frames a second */
    expect_error(&a.scene, &o, NIFF_E_INVALID_ARGUMENT, "animation[0]");
}

static void test_bad_input(void)
{
    arm a;
    make_arm(&a);
    a.mesh.vertex_num = 0;
    expect_error(&a.scene, NULL, NIFF_E_IMPORT_GEOMETRY, "mesh[0](skin)");
    make_arm(&a);
    a.mesh.vertex_num = (1u << 24) + 1;
    expect_error(&a.scene, NULL, NIFF_E_IMPORT_GEOMETRY, "mesh[0](skin).vertex_num = 16777217");
    make_arm(&a);
    a.position[3 * 3 + 1] = NAN;
    expect_error(&a.scene, NULL, NIFF_E_IMPORT_GEOMETRY, "mesh[0](skin).vertex[3].position");
    make_arm(&a);
    a.bw[0][0] = a.bw[0][1] = 0.0f; /* vertices 0 and 1: upper only, now 0 */
    expect_error(&a.scene, NULL, NIFF_E_IMPORT_WEIGHTS, "mesh[0](skin).vertex[0]");
    make_arm(&a);
    a.bw[1][2] = -0.5f;
    expect_error(&a.scene, NULL, NIFF_E_IMPORT_WEIGHTS, "mesh[0](skin).bone[1](lower).weight[2]");
    make_arm(&a);
    a.bone[1].node = 7;
    expect_error(&a.scene, NULL, NIFF_E_IMPORT_SCENE, "mesh[0](skin).bone[1](lower).node");
    make_arm(&a);
    a.triangle[5] = 10;
    expect_error(&a.scene, NULL, NIFF_E_IMPORT_GEOMETRY, "mesh[0](skin).triangle[1][2]");
    make_arm(&a);
    a.node[1].parent = 2;
    expect_error(&a.scene, NULL, NIFF_E_IMPORT_SCENE, "node[1](upper).parent");
    make_arm(&a);
    for (int i = 0; i < 16; i++) a.bone[0].offset[i] = 0;
    expect_error(&a.scene, NULL, NIFF_E_IMPORT_SCENE, "mesh[0](skin).bone[0](upper).offset");
    make_arm(&a);
    animate_arm(&a);
    a.rot[2].time = 5;
    expect_error(&a.scene, NULL, NIFF_E_IMPORT_SCENE, "animation[0].channel[0].rotation[2]");
    make_arm(&a);
    niff_import_opts o = {0};
    o.max_nodes = 17;
    expect_error(&a.scene, &o, NIFF_E_INVALID_ARGUMENT, "opts.max_nodes");
    o.max_nodes = 0;
    o.morph_table_num = 10;
    expect_error(&a.scene, &o, NIFF_E_INVALID_ARGUMENT, "opts.morph_table_num");
}

/* 40 children: two null Objs under the hub hold 32 and 8. */
static void test_many_children(void)
{
    niff_import_node node[41];
    char names[41][8];
    for (int i = 0; i < 41; i++) {
        snprintf(names[i], sizeof names[i], "n%d", i);
        node[i].name = names[i];
        node[i].parent = i == 0 ? NIFF_NONE : 0;
        translation(node[i].transform, (float)i, 0, 0);
    }
    niff_import_scene s = {0};
    s.node_num = 41;
    s.node = node;
    niff_import_report r;
    niff_file *f = import_ok(&s, NULL, &r);
    if (!f) return;
    /* root, n0, two null Objs, n1..n40 */
    CHECK_EQ_U32(f->obj_list.obj_num, 44);
    CHECK_EQ_U32(r.null_obj_num, 2);
    const niff_obj *hub = &f->obj_list.obj[1];
    CHECK_EQ_U32(hub->obj_child_num, 2);
    CHECK_EQ_U32(f->obj_list.obj[hub->obj_child_link[0]].obj_child_num, 32);
    CHECK_EQ_U32(f->obj_list.obj[hub->obj_child_link[1]].obj_child_num, 8);
    CHECK_STR(name_of(f, f->obj_list.obj[2].obj_name_index), "null_group");
    CHECK_STR(name_of(f, f->obj_list.obj[43].obj_name_index), "n40");
    CHECK_EQ_U32(f->obj_list.obj[43].obj_parent_link, 3);
    CHECK(r.note_num >= 1);
    CHECK_EQ_U32(check_errors(f), 0);
    check_rewrite(f);
    /* the null Objs are identities: n40 sits at x = 40 */
    niff_error err;
    niff_pose *pose = niff_pose_create(f, NULL, &err);
    CHECK(pose != NULL);
    if (pose) CHECK_NEAR(pose->world[43].m[0][3], 40, 0);
    niff_pose_free(pose);
    niff_free(f);
}

/* A counting allocator that fails the `fail_at`-th allocation and, unless
 * `only`, every later one. */
typedef struct counting {
    long count, fail_at, live;
    int only;
} counting;

static int c_fails(counting *c)
{
    ++c->count;
    return c->fail_at > 0 && (c->only ? c->count == c->fail_at : c->count >= c->fail_at);
}

static void *c_alloc(void *user, size_t size)
{
    counting *c = user;
    if (c_fails(c)) return NULL;
    c->live++;
    return malloc(size);
}

static void *c_realloc(void *user, void *ptr, size_t size)
{
    counting *c = user;
    if (c_fails(c)) return NULL;
    if (!ptr) c->live++;
    return realloc(ptr, size);
}

static void c_free(void *user, void *ptr)
{
    counting *c = user;
    if (ptr) c->live--;
    free(ptr);
}

/* The file's bytes (malloc'd; NULL when it cannot be written). */
static uint8_t *bytes_of(const niff_file *f, size_t *n)
{
    niff_error err;
    *n = niff_write_memory(f, NULL, NULL, 0, &err);
    uint8_t *b = *n ? malloc(*n) : NULL;
    if (b && niff_write_memory(f, NULL, b, *n, &err) != *n) free(b), b = NULL;
    return b;
}

/* The importer's working memory and the model it returns come from
 * opts.allocator: the model holds blocks of it until niff_free, and with
 * the N-th allocation failing (only that one, then that one and every
 * later one), for every N, the import gives E0204 or the very bytes of the
 * full-memory import, and leaves nothing allocated. */
static void alloc_sweep(const niff_import_scene *s, niff_import_opts o, long min_total)
{
    counting c = {0, 0, 0, 0};
    o.allocator = (niff_allocator){c_alloc, c_realloc, c_free, &c};
    niff_error err;
    niff_file *f = niff_import(s, &o, NULL, &err);
    CHECK(f != NULL);
    if (!f) return;
    long total = c.count;
    CHECK(c.live > 0); /* the model's own blocks */
    size_t want_n;
    uint8_t *want = bytes_of(f, &want_n);
    CHECK(want != NULL);
    niff_free(f);
    CHECK_EQ_INT(c.live, 0);
    CHECK(total >= min_total);
    long failed = 0, whole = 0;
    for (int only = 0; only < 2; only++)
        for (long n = 1; n <= total; n++) {
            c = (counting){0, n, 0, only};
            f = niff_import(s, &o, NULL, &err);
            c.fail_at = 0;
            if (!f) {
                CHECK_EQ_INT(err.code, NIFF_E_OUT_OF_MEMORY);
                failed++;
            } else {
                size_t got_n;
                uint8_t *got = bytes_of(f, &got_n);
                CHECK(got && want && got_n == want_n && memcmp(got, want, got_n) == 0);
                free(got);
                whole++;
            }
            niff_free(f);
            CHECK_EQ_INT(c.live, 0);
        }
    CHECK(failed > 0);
    printf("  alloc sweep: %ld allocations, %ld runs failed with E0204, %ld gave the model\n",
           total, failed, whole);
    free(want);
}

/* The textured quad's material exported: the colour combiner multiplies the
 * texture by the Mat's colour, so glTF's material has the source's diffuse
 * colour as its factor and the texture (a PNG where the build has PNG
 * export; without, niff_view still has the texture and the glTF has none). */
static void check_textured_export(const niff_file *f)
{
    niff_error err;
    niff_view *v = niff_view_create(f, NULL, &err);
    CHECK(v != NULL);
    if (v) {
        CHECK_EQ_U32(v->material_num, 1);
        const niff_view_material *vm = &v->material[0];
        CHECK_EQ_U32(vm->mat, 0);
        CHECK_EQ_U32(vm->texture, 0);
        CHECK_EQ_U32(v->texture[0].tex, 0);
        CHECK_EQ_U32(vm->lit, 1);
        CHECK_NEAR(vm->base_color[0], 0.5, 0);
        CHECK_NEAR(vm->base_color[1], 0.25, 0);
        CHECK_NEAR(vm->base_color[2], 1, 0);
        CHECK_NEAR(vm->base_color[3], 0.75, 0);
        CHECK_EQ_U32(vm->combiner_approx, 0);
        niff_view_free(v);
    }
    niff_gltf_opts o = {0};
    o.format = NIFF_GLTF_JSON;
    niff_gltf *g = niff_gltf_export(f, &o, &err);
    CHECK(g != NULL);
    if (!g) return;
    char *json = malloc(g->size + 1);
    if (!json) {
        niff_gltf_free(g);
        return;
    }
    memcpy(json, g->data, g->size);
    json[g->size] = '\0';
    const char *want =
        niff_gltf_has_png()
            ? "\"materials\":[{\"name\":\"paint\",\"pbrMetallicRoughness\":{\"baseColorFactor\":"
              "[0.5,0.25,1,0.75],\"baseColorTexture\":{\"index\":0},\"metallicFactor\":0,"
              "\"roughnessFactor\":1}}]"
            : "\"materials\":[{\"name\":\"paint\",\"pbrMetallicRoughness\":{\"baseColorFactor\":"
              "[0.5,0.25,1,0.75],\"metallicFactor\":0,\"roughnessFactor\":1}}]";
    if (!strstr(json, want)) TEST_FAIL_("glTF material: want %s in %s", want, json);
    CHECK_EQ_U32(g->report.image_num, niff_gltf_has_png() ? 1 : 0);
    free(json);
    niff_gltf_free(g);
}

/* A textured quad without bones: a TriGroup, a Mat with its Tex. */
static void test_rigid_textured(void)
{
    niff_import_node node = {"board plane", NIFF_NONE, {0}};
    translation(node.transform, 0, 1, 0);
    float pos[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    float st[8] = {0, 0, 1, 0, 1, 1, 0, 1};
    uint32_t tri[6] = {0, 1, 2, 0, 2, 3};
    uint8_t rgba[16] = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 128};
    niff_import_image img = {"checker", 2, 2, rgba};
    niff_import_material mat = {
        "paint", {0.5f, 0.25f, 1, 0.75f}, {0.1f, 0.1f, 0.1f, 1}, {0, 0, 0, 1}, 0, 1, 0};
    niff_import_mesh mesh = {"", 0, 0, 4, pos, NULL, NULL, st, 2, tri, 0, NULL, 0, NULL};
    niff_import_scene s = {0};
    s.node_num = 1, s.node = &node;
    s.mesh_num = 1, s.mesh = &mesh;
    s.material_num = 1, s.material = &mat;
    s.image_num = 1, s.image = &img;
    niff_import_report r;
    niff_file *f = import_ok(&s, NULL, &r);
    if (!f) return;
    const niff_obj *o = &f->obj_list.obj[1];
    CHECK_STR(name_of(f, o->obj_name_index), "board_plane");
    CHECK_EQ_U32(o->obj_type, NIFF_OBJ_TYPE_3D);
    const niff_shape *sh = &f->shape_list.shape[o->obj_shape_link];
    CHECK_EQ_U32(sh->kind_of_node_for_geometry, NIFF_TAG_TRI_GROUP);
    CHECK_EQ_U32(sh->shape_part_num, 1);
    const niff_part *part = &f->part_list.part[sh->shape_part_link[0]];
    CHECK_STR(name_of(f, part->part_name_index), "mesh0");
    CHECK_EQ_U32(part->mat_index, 0);
    CHECK_EQ_U32(part->part_tri_num, 2);
    const niff_tri_group *tg = &f->tri_list.tri_group[0];
    CHECK_EQ_U32(tg->tri_num, 2);
    CHECK_EQ_U32(tg->tri[1].vtx_index2, 3);
    CHECK_EQ_U32(tg->tri[1].st_index2, 3);
    CHECK_EQ_U32(tg->tri[1].tri_nv_index, 1);
    CHECK_EQ_U32(tg->tri[1].vtx_color_index0, NIFF_NONE);
    const niff_vtx_nv_group *nv = &f->vector_list.vtx_nv_group[tg->vtx_nv.group_index[0]];
    CHECK_NEAR(nv->vtx_nv[2].z_vector, 1, 1e-7); /* made from the faces: +Z */
    const niff_mat *m = &f->mat_list.mat[0];
    CHECK_NEAR(m->prim_green, 0.25, 0);
    CHECK_NEAR(m->diffuse_alpha, 0.75, 0);
    CHECK_NEAR(m->ambient_red, 0.1f, 0);
    CHECK_EQ_U32(m->tex_num, 1);
    /* the colour combiner: texture times primitive colour, in colour and alpha */
    CHECK_EQ_U32(m->mat_type, NIFF_MAT_TYPE_NIFF);
    CHECK_EQ_U32(m->mat_color_type0, NIFF_MAT_CC_NIFF_PRIM | NIFF_MAT_CC_NIFF_TEX0);
    CHECK_EQ_U32(m->mat_color_type1, NIFF_MAT_CC_NIFF_PRIM | NIFF_MAT_CC_NIFF_TEX0);
    CHECK_EQ_U32(m->mat_alpha_type0, NIFF_MAT_CC_NIFF_PRIM_ALPHA | NIFF_MAT_CC_NIFF_TEX0_ALPHA);
    CHECK_EQ_U32(m->mat_alpha_type1, NIFF_MAT_CC_NIFF_PRIM_ALPHA | NIFF_MAT_CC_NIFF_TEX0_ALPHA);
    const niff_tex *t = &f->tex_list.tex[m->tex_index[0]];
    CHECK_STR(name_of(f, t->tex_name_index), "checker");
    CHECK_EQ_U32(t->tex_type, NIFF_TEX_FORM_RGBA | NIFF_TEX_DEPTH_16);
    CHECK_EQ_U32(t->tex_wrap_s, NIFF_TEX_CLAMP_S);
    CHECK_EQ_U32(t->tex_wrap_t, NIFF_TEX_WRAP);
    CHECK_EQ_U32(t->tex_data_area.tex_img_width, 2);
    CHECK_EQ_U32(t->tex_data_area.tex_tile_img_index[0], 0);
    CHECK_EQ_U32(f->tex_img_list.tex_img[0].tex_img_data.size, 16);
    CHECK_MEM(f->tex_img_list.tex_img[0].tex_img_data.data, rgba, 16);
    CHECK_EQ_U32(r.tri_num, 2);
    CHECK_EQ_U32(r.tex_num, 1);
    CHECK_EQ_U32(check_errors(f), 0);
    check_rewrite(f);
    check_textured_export(f);
    niff_free(f);
    niff_import_opts none = {0};
    alloc_sweep(&s, none, 10); /* TriGroup, Mat, Tex, TexImg, smooth normals */
}

/* The rest pose bends the elbow by 30° while the skin was bound straight:
 * the Obj keeps the bind pose, a CONST channel the rest pose. */
static void test_rest_differs_from_bind(void)
{
    arm a;
    make_arm(&a);
    float c = (float)cos(PI / 6), s = (float)sin(PI / 6);
    float *m = a.node[2].transform;
    m[0] = c, m[1] = -s, m[4] = s, m[5] = c;
    niff_import_report r;
    niff_file *f = import_ok(&a.scene, NULL, &r);
    if (!f) return;
    CHECK_EQ_U32(r.bind_channel_node_num, 1);
    const niff_anim_group *g = &f->anim_list.anim_group[f->obj_list.obj[3].obj_anim_link];
    CHECK_NEAR(g->anim[0].rotate_axis_z, 0, 1e-7);
    CHECK_EQ_U32(g->rotate_z_num, 1);
    CHECK_EQ_U32(g->rotate_z[0].interpolation_type, NIFF2_INTERPOLATION_TYPE_CONST);
    CHECK_NEAR(g->rotate_z[0].rotate_angle, PI / 6, 1e-6);
    CHECK_EQ_U32(check_errors(f), 0);
    check_rewrite(f);
    CHECK_NEAR(pose_error(f, 0, &a.scene, 0, NULL, 0, 0, 0.01, 4), 0, 1e-6);
    niff_free(f);
}

/* A general 4x4 affine inverse, for bind matrices made here. */
static void inverse(double o[16], const double m[16])
{
    double c[9] = {
        m[5] * m[10] - m[6] * m[9], m[2] * m[9] - m[1] * m[10], m[1] * m[6] - m[2] * m[5],
        m[6] * m[8] - m[4] * m[10], m[0] * m[10] - m[2] * m[8], m[2] * m[4] - m[0] * m[6],
        m[4] * m[9] - m[5] * m[8],  m[1] * m[8] - m[0] * m[9],  m[0] * m[5] - m[1] * m[4]};
    double det = m[0] * c[0] + m[1] * c[3] + m[2] * c[6];
    m4_identity(o);
    for (int r = 0; r < 3; r++)
        for (int k = 0; k < 3; k++) o[r * 4 + k] = c[r * 3 + k] / det;
    for (int r = 0; r < 3; r++)
        o[r * 4 + 3] = -(o[r * 4] * m[3] + o[r * 4 + 1] * m[7] + o[r * 4 + 2] * m[11]);
}

/* Scales as a description's matrix products have them: the arm's root
 * scaled 10 (uniform), upper by (1, 2, 1) with lower turned under it (the
 * non-uniform case, where the runtime's unique scale would differ from the
 * classical one), bound where it rests, then animated. */
static void test_scales(void)
{
    arm a;
    make_arm(&a);
    animate_arm(&a);
    float *root = a.node[0].transform, *up = a.node[1].transform;
    root[0] = root[5] = root[10] = 10;
    up[5] = 2;
    double w[3][16], mesh[16], off[16];
    ref_worlds(&a.scene, NULL, 0, w);
    memcpy(mesh, w[0], sizeof mesh);
    for (int b = 0; b < 2; b++) { /* O = (bind world)⁻¹ · mesh node's world */
        double inv[16];
        inverse(inv, w[b + 1]);
        m4_mul(off, inv, mesh);
        for (int k = 0; k < 16; k++) a.bone[b].offset[k] = (float)off[k];
    }
    niff_import_report r;
    niff_file *f = import_ok(&a.scene, NULL, &r);
    if (!f) return;
    /* upper's non-uniform scale needs channels even though it is not animated */
    const niff_anim_group *g = &f->anim_list.anim_group[f->obj_list.obj[2].obj_anim_link];
    CHECK_EQ_U32(g->classical_scale_num, 1);
    CHECK_NEAR(g->classical_scale[0].scale_y, 2, 1e-6);
    CHECK_NEAR(g->anim[0].scale_y, 2, 1e-6);
    CHECK_EQ_U32(f->anim_list.anim_group[f->obj_list.obj[1].obj_anim_link].classical_scale_num, 0);
    CHECK_EQ_U32(check_errors(f), 0);
    CHECK_NEAR(r.model_size, 10 * sqrt(4 * 4 + 1), 1e-4);
    double times[3] = {0, 7.5, 20};
    for (int i = 0; i < 3; i++)
        CHECK_NEAR(pose_error(f, 0, &a.scene, 0, &a.anim, times[i], (float)times[i], 0.01, 4), 0,
                   1e-4);
    niff_free(f);
}

static void test_morph(void)
{
    arm a;
    make_arm(&a);
    animate_arm(&a);
    niff_import_opts o = {0};
    o.morph_table_num = 9;
    niff_import_report r;
    niff_file *f = import_ok(&a.scene, &o, &r);
    if (!f) return;
    const niff_envelope *e = &f->envelope_list.envelope[0];
    CHECK_EQ_U32(e->weighted_part_num, 0);
    CHECK_EQ_U32(e->morph_part_num, 1);
    CHECK_EQ_U32(r.morph_part_num, 1);
    const niff_morph_part *mp = &e->morph_part[0];
    CHECK_EQ_U32(mp->node_index0, 2); /* upper */
    CHECK_EQ_U32(mp->node_index1, 3);
    CHECK_EQ_U32(mp->table_num, 9);
    /* entry 4 = 90°: vertex 1 (2, 0.5) blends (2, 0.5) and (1.5, 0) */
    const niff_vtx_group *g4 = &f->vtx_list.vtx_group[mp->morph_vtx_group_index[4]];
    CHECK_VTX(g4->vtx[1], 1.75, 0.25, 0);
    const niff_vtx_group *g0 = &f->vtx_list.vtx_group[mp->morph_vtx_group_index[0]];
    CHECK_VTX(g0->vtx[1], 2, 0.5, 0);
    CHECK_EQ_U32(e->envelope_tri[2].envelope_vtx[1].kind_of_envelope_part, NIFF_TAG_MORPH_PART);
    CHECK_EQ_U32(e->envelope_tri[2].envelope_vtx[1].weight_index, NIFF_NONE);
    CHECK_EQ_U32(check_errors(f), 0);
    check_rewrite(f);
    /* at table angles (45°, 90°) niff's morph is the skin; between, close */
    CHECK_NEAR(pose_error(f, 0, &a.scene, 0, &a.anim, 5, 5, 0.01, 4), 0, 1e-5);
    CHECK_NEAR(pose_error(f, 0, &a.scene, 0, &a.anim, 10, 10, 0.01, 4), 0, 1e-5);
    double between = pose_error(f, 0, &a.scene, 0, &a.anim, 17.25, 17.25f, 0.01, 4);
    CHECK(between > 1e-4 && between < 0.05);
    niff_free(f);

    /* without animation the joint never turns: it stays a WeightedPart */
    make_arm(&a);
    f = import_ok(&a.scene, &o, &r);
    if (!f) return;
    CHECK_EQ_U32(f->envelope_list.envelope[0].weighted_part_num, 1);
    CHECK(r.note_num >= 1 && strstr(r.note[0], "never turns") != NULL);
    niff_free(f);
}

/* The builder calls the importer added: channel keys, TexImg, Tex, Mat textures. */
static void test_builder_additions(void)
{
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    uint32_t name = niff_add_name(f, "o", &err);
    uint32_t obj = niff_add_obj(f, name, NIFF_NONE, NULL, &err);
    uint32_t g = f->obj_list.obj[obj].obj_anim_link;
    niff_rotate_key r0 = {NIFF2_INTERPOLATION_TYPE_HERMITE, 4, 0.5f, 0.25f};
    niff_rotate_key r1 = {NIFF2_INTERPOLATION_TYPE_LINEAR, 4, 1.0f, 0.0f};
    niff_rotate_key back = {NIFF2_INTERPOLATION_TYPE_LINEAR, 3, 1.0f, 0.0f};
    niff_rotate_key bad = {4, 9, 1.0f, 0.0f};
    CHECK_EQ_U32(niff_add_rotate_key(f, g, NIFF2_ANIM_CHANNEL_ROTATE_Y, &r0, &err), 0);
    CHECK_EQ_U32(niff_add_rotate_key(f, g, NIFF2_ANIM_CHANNEL_ROTATE_Y, &r1, &err),
                 1); /* a break */
    CHECK_EQ_U32(niff_add_rotate_key(f, g, NIFF2_ANIM_CHANNEL_ROTATE_Y, &back, &err), NIFF_NONE);
    CHECK_STR(err.path, "AnimList.anim_group[0].rotate_y[2].key");
    CHECK_EQ_U32(niff_add_rotate_key(f, g, NIFF2_ANIM_CHANNEL_ROTATE_Y, &bad, &err), NIFF_NONE);
    CHECK_STR(err.path, "AnimList.anim_group[0].rotate_y[2].interpolation_type");
    CHECK_EQ_U32(niff_add_rotate_key(f, g, NIFF2_ANIM_CHANNEL_TRANSLATION, &r0, &err), NIFF_NONE);
    CHECK_EQ_U32(niff_add_rotate_key(f, 5, NIFF2_ANIM_CHANNEL_ROTATE_X, &r0, &err), NIFF_NONE);
    niff_translation_key t = {NIFF2_INTERPOLATION_TYPE_LINEAR, 0, 1, 2, 3, 0, 0, 0};
    CHECK_EQ_U32(niff_add_translation_key(f, g, &t, &err), 0);
    niff_scale_key s = {NIFF2_INTERPOLATION_TYPE_CONST, 0, 2, 2, 2, 0, 0, 0};
    CHECK_EQ_U32(niff_add_scale_key(f, g, NIFF2_ANIM_CHANNEL_UNIQUE_SCALE, &s, &err), 0);
    CHECK_EQ_U32(niff_add_scale_key(f, g, NIFF2_ANIM_CHANNEL_ROTATE_Z, &s, &err), NIFF_NONE);
    const niff_anim_group *ag = &f->anim_list.anim_group[g];
    CHECK_EQ_U32(ag->use_animation_channel, NIFF2_ANIM_CHANNEL_ROTATE_Y |
                                                NIFF2_ANIM_CHANNEL_TRANSLATION |
                                                NIFF2_ANIM_CHANNEL_UNIQUE_SCALE);
    CHECK_EQ_U32(ag->rotate_y_num, 2);
    CHECK_NEAR(ag->rotate_y[1].rotate_angle, 1, 0);
    /* the break: just before frame 4 the first key's value, from 4 on the second's */
    niff_pose *pose = niff_pose_create(f, NULL, &err);
    CHECK(pose != NULL);
    if (pose) {
        niff_pose_set_time(pose, 4.5f);
        CHECK_NEAR(pose->local[obj].rotate[1], 1, 0);
        niff_pose_set_time(pose, 3.5f);
        CHECK_NEAR(pose->local[obj].rotate[1], 0.5, 0);
        niff_pose_free(pose);
    }
    uint8_t px[24] = {0};
    uint32_t img = niff_add_tex_img(f, px, 3, 2, &err);
    CHECK_EQ_U32(img, 0);
    CHECK_EQ_U32(niff_add_tex_img(f, px, 0, 2, &err), NIFF_NONE);
    CHECK_EQ_U32(niff_add_tex(f, name, img, 2, 2, 0, 0, 0, &err), NIFF_NONE); /* 16 != 24 bytes */
    uint32_t tex = niff_add_tex(f, name, img, 3, 2, NIFF_TEX_FORM_RGBA | NIFF_TEX_DEPTH_32,
                                NIFF_TEX_MIRROR_S, NIFF_TEX_CLAMP_T, &err);
    CHECK_EQ_U32(tex, 0);
    uint32_t mat = niff_add_mat(f, name, NULL, &err);
    CHECK_EQ_U32(niff_add_mat_tex(f, mat, tex, &err), 0);
    CHECK_EQ_U32(niff_add_mat_tex(f, mat, tex, &err), 1);
    CHECK_EQ_U32(niff_add_mat_tex(f, mat, tex, &err), NIFF_NONE);
    CHECK_STR(err.path, "MatList.mat[0].tex_num");
    CHECK_EQ_U32(check_errors(f), 0);
    check_rewrite(f);
    niff_free(f);
}

/* W0607 covers TriGroup KEY areas (the export samples every frame up to
 * the last shape key): the last vertex key moved 70000 frames on, in the
 * bytes, is a warning at its word. */
static void far_shape_key(const niff_file *f)
{
    niff_error err;
    size_t n = niff_write_memory(f, NULL, NULL, 0, &err);
    uint8_t *b = malloc(n ? n : 1);
    CHECK(n > 0 && b && niff_write_memory(f, NULL, b, n, &err) == n);
    niff_file *g = b ? niff_read_memory(b, n, NULL, &err) : NULL;
    CHECK(g != NULL);
    if (g) {
        niff_tri_ref_area *a = &g->tri_list.tri_group[0].vtx;
        a->anim_key[a->anim_key_num - 1] = 70030;
        niff_check_result r;
        niff_check(g, NULL, &r);
        int seen = 0;
        for (uint32_t i = 0; i < r.diag_num; i++) {
            if (r.diag[i].code != NIFF_E_KEY_FRAME_FAR) continue;
            seen++;
            CHECK_STR(r.diag[i].path, "TriList.tri_group[0].vtx_anim_key[4]");
            CHECK_STR(r.diag[i].message, "frame 70030 is 70009 frames after the area's key "
                                         "before it, frame 21 (at 30 frames a second 0.648 hours "
                                         "more); every frame up to it is played and sampled");
            /* the word: the area starts with the key count, then the keys */
            uint32_t at = r.diag[i].offset;
            CHECK(at + 4 <= n && b[at] == 0 && b[at + 1] == 0 && b[at + 2] == 0 && b[at + 3] == 30);
        }
        CHECK_EQ_INT(seen, 1);
        niff_diag_list_free(&r);
        niff_free(g);
    }
    free(b);
}

/* Morph targets of a rigid mesh become TriGroup KEY shape animation
 * (docs/import.md, "Shape animation"): a key at each weight key's frame,
 * two around one between frames (tick 20.5), the whole node's vertices at
 * the source's weights there; the normals too, as a target moves them. A
 * skinned mesh keeps the shape at its targets' default weights, noted. */
static void test_shape_keys(void)
{
    niff_import_node node = {"flag", NIFF_NONE, {0}};
    translation(node.transform, 0, 0, 0);
    float pos[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    float nrm[12] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    float up2[12] = {0, 0, 0, 1, 0, 0, 1, 1, 1, 0, 1, 0};  /* vertex 2 up by 1 */
    float up3[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 2};  /* vertex 3 up by 2 */
    float tilt[12] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 1, 0, 0}; /* vertex 3's normal to +X */
    uint32_t tri[6] = {0, 1, 2, 0, 2, 3};
    niff_import_morph_target tg[2] = {{"lift", up2, NULL, 0}, {"raise", up3, tilt, 0}};
    niff_import_mesh mesh = {"cloth", 0, NIFF_NONE, 4, pos,  nrm, NULL,
                             NULL,    2, tri,       0, NULL, 2,   tg};
    uint32_t both[2] = {0, 1};
    float w0[2] = {0, 0}, w1[2] = {1, 0}, w2[2] = {0.5f, 1}, w3[2] = {0, 0};
    niff_import_weight_key keys[4] = {
        {0, 2, both, w0}, {15, 2, both, w1}, {20.5, 2, both, w2}, {30, 2, both, w3}};
    niff_import_morph_channel mc = {0, 4, keys};
    niff_import_animation an = {"wave", 30, 30, 0, NULL, 1, &mc};
    niff_import_scene s = {0};
    s.node_num = 1, s.node = &node;
    s.mesh_num = 1, s.mesh = &mesh;
    s.animation_num = 1, s.animation = &an;
    niff_import_report r;
    niff_file *f = import_ok(&s, NULL, &r);
    if (!f) return;
    const niff_tri_group *g = &f->tri_list.tri_group[0];
    CHECK_EQ_U32(g->tri_anim_type, NIFF_TRI_ANIM_VTX_KEY | NIFF_TRI_ANIM_VTX_NV_KEY);
    CHECK_EQ_U32(g->tri_anim_frame_num, 30);
    CHECK_EQ_U32(g->vtx.anim_key_num, 5);
    static const uint32_t frames[5] = {0, 15, 20, 21, 30};
    for (uint32_t k = 0; k < 5 && g->vtx.anim_key_num == 5; k++) {
        CHECK_EQ_U32(g->vtx.anim_key[k], frames[k]);
        CHECK_EQ_U32(g->vtx_nv.anim_key[k], frames[k]);
    }
    CHECK_EQ_U32(r.morph_target_num, 2);
    CHECK_EQ_U32(r.morph_target_dropped_num, 0);
    CHECK_EQ_U32(r.shape_key_num, 5);
    if (g->vtx.anim_key_num == 5) {
        /* key 0 is the TriGroup's own (static) groups */
        CHECK_EQ_U32(g->vtx.group_index[0], 0);
        const niff_vtx *k1 = f->vtx_list.vtx_group[g->vtx.group_index[1]].vtx;
        const niff_vtx *k2 = f->vtx_list.vtx_group[g->vtx.group_index[2]].vtx;
        const niff_vtx *k3 = f->vtx_list.vtx_group[g->vtx.group_index[3]].vtx;
        CHECK_VTX(k1[2], 1, 1, 1);
        CHECK_VTX(k1[3], 0, 1, 0);
        double u = 5 / 5.5, v = 5.5 / 5.5; /* frame 20: 5 of 5.5 ticks to key 2; frame 21 past it */
        CHECK_VTX(k2[2], 1, 1, 1 - 0.5 * u);
        CHECK_VTX(k2[3], 0, 1, 2 * u);
        CHECK_VTX(k3[2], 1, 1, 0.5 * (1 - 0.5 / 9.5) * v);
        CHECK_VTX(k3[3], 0, 1, 2 * (1 - 0.5 / 9.5));
        const niff_vector *n1 = &f->vector_list.vtx_nv_group[g->vtx_nv.group_index[2]].vtx_nv[3];
        double nz = 1 - u, nx = u, l = sqrt(nx * nx + nz * nz);
        CHECK_NEAR(n1->x_vector, nx / l, 1e-6);
        CHECK_NEAR(n1->z_vector, nz / l, 1e-6);
    }
    CHECK_EQ_U32(check_errors(f), 0);
    check_rewrite(f);
    far_shape_key(f);
    niff_free(f);
    niff_import_opts none = {0};
    alloc_sweep(&s, none, 10);

    /* --no-animation: the default weights (here 0.5 of "lift"), static */
    tg[0].weight = 0.5f;
    niff_import_opts still = {0};
    still.flags = NIFF_IMPORT_NO_ANIMATION;
    f = import_ok(&s, &still, &r);
    if (f) {
        CHECK_EQ_U32(f->tri_list.tri_group[0].tri_anim_type, 0);
        CHECK_VTX(f->vtx_list.vtx_group[0].vtx[2], 1, 1, 0.5);
        CHECK(has_note(&r, "node flag: its meshes' morph targets have no animated weights here"));
        niff_free(f);
    }

    /* --animation all: "wave" (frames 0-30), then "still" (no keys: frame 31), which sets
     * no weights: the default weights (0.5 of "lift") there */
    niff_import_animation clips[2] = {an, {"still", 30, 0, 0, NULL, 0, NULL}};
    s.animation_num = 2, s.animation = clips;
    niff_import_opts all = {0};
    all.animation = NIFF_IMPORT_ALL_ANIMATIONS;
    f = import_ok(&s, &all, &r);
    if (f) {
        const niff_tri_group *h = &f->tri_list.tri_group[0];
        static const uint32_t at[6] = {0, 15, 20, 21, 30, 31};
        CHECK_EQ_U32(h->vtx.anim_key_num, 6);
        for (uint32_t k = 0; k < 6 && h->vtx.anim_key_num == 6; k++)
            CHECK_EQ_U32(h->vtx.anim_key[k], at[k]);
        if (h->vtx.anim_key_num == 6) {
            CHECK_VTX(f->vtx_list.vtx_group[h->vtx.group_index[1]].vtx[2], 1, 1, 1);
            CHECK_VTX(f->vtx_list.vtx_group[h->vtx.group_index[5]].vtx[2], 1, 1, 0.5);
        }
        CHECK_EQ_U32(r.clip_num, 2);
        CHECK_EQ_U32(r.clip[1].first_frame, 31);
        CHECK_EQ_U32(r.clip[1].last_frame, 31);
        CHECK_STR(name_of(f, f->scene_list.scene_name_index), "clips:wave=0-30,still=31-31");
        CHECK_EQ_U32(check_errors(f), 0);
        niff_free(f);
    }
    alloc_sweep(&s, all, 10);
    s.animation_num = 1, s.animation = &an;

    /* a skin keeps its shape at the default weights (vertex 0 up by 0.5 of 2) */
    arm a;
    make_arm(&a);
    float moved[30];
    memcpy(moved, a.position, sizeof moved);
    moved[1] += 2;
    niff_import_morph_target st = {"bulge", moved, NULL, 0.25f};
    a.mesh.target_num = 1, a.mesh.target = &st;
    f = import_ok(&a.scene, NULL, &r);
    if (f) {
        const niff_envelope *e = &f->envelope_list.envelope[0];
        const niff_vtx *v0 =
            f->vtx_list.vtx_group[e->full_weighted_part[0].full_weighted_vtx_group_index].vtx;
        CHECK_VTX(v0[0], 0, 0, 0);
        CHECK_EQ_U32(r.morph_target_num, 1);
        CHECK_EQ_U32(r.morph_target_dropped_num, 1);
        CHECK(has_note(&r, "mesh skin: skinned, so its 1 morph targets and their animated weights "
                           "are left out (an Envelope has no shape animation): its shape at the "
                           "targets' default weights is kept, with its skin"));
        niff_free(f);
    }
    alloc_sweep(&a.scene, none, 10);
}

/* --animation all: the arm's bend (ticks 0-20 at 30 a second: frames 0-20)
 * twice is clips 0-20 and 21-41, the second's keys 21 frames later; more
 * than NIFF_IMPORT_MAX_CLIPS animations is E0206 naming opts.animation. */
static void test_all_clips(void)
{
    static arm a;
    make_arm(&a);
    animate_arm(&a);
    niff_import_animation two[2] = {a.anim, a.anim};
    two[1].name = "again";
    a.scene.animation_num = 2;
    a.scene.animation = two;
    niff_import_opts o = {0};
    o.animation = NIFF_IMPORT_ALL_ANIMATIONS;
    niff_import_report r;
    niff_file *f = import_ok(&a.scene, &o, &r);
    if (!f) return;
    CHECK_EQ_U32(r.clip_num, 2);
    CHECK_STR(r.clip[0].name, "bend");
    CHECK_EQ_U32(r.clip[0].first_frame, 0);
    CHECK_EQ_U32(r.clip[0].last_frame, 20);
    CHECK_STR(r.clip[1].name, "again");
    CHECK_EQ_U32(r.clip[1].animation, 1);
    CHECK_EQ_U32(r.clip[1].first_frame, 21);
    CHECK_EQ_U32(r.clip[1].last_frame, 41);
    CHECK_STR(name_of(f, f->scene_list.scene_name_index), "clips:bend=0-20,again=21-41");
    /* lower's RotateZ: every key of clip 0 again in clip 1, 21 frames later
     * (clip 0's last key is doubled: its slope changes into the blend) */
    const niff_anim_group *g = &f->anim_list.anim_group[f->obj_list.obj[3].obj_anim_link];
    const niff_rotate_key *z = g->rotate_z;
    uint32_t n = g->rotate_z_num, half = 0, found = 0;
    for (uint32_t k = 0; k < n; k++)
        if (z[k].key <= 20) half = k + 1;
    CHECK(half >= 3 && n > half);
    for (uint32_t k = 0; k < half; k++)
        for (uint32_t j = half; j < n; j++)
            if (z[j].key == z[k].key + 21 && fabsf(z[j].rotate_angle - z[k].rotate_angle) < 1e-6f) {
                found++;
                break;
            }
    CHECK_EQ_U32(found, half);
    CHECK_EQ_U32(z[n - 1].key, 41);
    CHECK_EQ_U32(check_errors(f), 0);
    niff_free(f);
    niff_import_opts one = {0};
    f = import_ok(&a.scene, &one, &r);
    CHECK_EQ_U32(r.clip_num, 1);
    CHECK_EQ_U32(r.clip[0].last_frame, 20);
    niff_free(f);

    static niff_import_animation many[NIFF_IMPORT_MAX_CLIPS + 1];
    for (uint32_t i = 0; i <= NIFF_IMPORT_MAX_CLIPS; i++) many[i] = a.anim;
    a.scene.animation_num = NIFF_IMPORT_MAX_CLIPS + 1;
    a.scene.animation = many;
    niff_error err;
    CHECK(niff_import(&a.scene, &o, &r, &err) == NULL);
    CHECK_EQ_INT(err.code, NIFF_E_INVALID_ARGUMENT);
    CHECK_STR(err.path, "opts.animation");
    CHECK_STR(err.message, "the scene has 257 animations: --animation all takes at most 256 "
                           "(NIFF_IMPORT_MAX_CLIPS); import one (--animation N)");
    a.scene.animation_num = 2;
    a.scene.animation = two;
    alloc_sweep(&a.scene, o, 20);
}

static void test_allocation_failures(void)
{
    arm a;
    make_arm(&a);
    animate_arm(&a);
    niff_import_opts o = {0};
    o.morph_table_num = 9;
    alloc_sweep(&a.scene, o, 20);
}

/* A niff built without Assimp still has the command, which says why it
 * cannot read models (the MIPS stage builds this way; tests/assimp/ tests the other). */
#ifndef NIFF_TEST_HAVE_ASSIMP
static void test_cli_without_assimp(void)
{
    NEED_CLI();
    char out[512];
    tmp_path(out, sizeof out, "out.niff");
    run_result r = run_cli(ARGS("import", "model.gltf", "-o", out));
    CHECK_EQ_INT(r.status, 1);
    CHECK(r.err.data && strstr(r.err.data, "error E0701") && strstr(r.err.data, "without Assimp"));
    CHECK(read_file(out, NULL) == NULL);
    run_free(&r);
    r = run_cli(ARGS("import", "model.gltf"));
    CHECK_EQ_INT(r.status, 2);
    run_free(&r);
}
#endif

int main(void)
{
    if (make_tmpdir("niff_import") != 0) return 1;
    RUN(test_arm_layout);
    RUN(test_arm_animation);
    RUN(test_frames);
    RUN(test_bad_frames);
    RUN(test_pruning);
    RUN(test_bad_input);
    RUN(test_many_children);
    RUN(test_rigid_textured);
    RUN(test_rest_differs_from_bind);
    RUN(test_scales);
    RUN(test_morph);
    RUN(test_shape_keys);
    RUN(test_all_clips);
    RUN(test_builder_additions);
    RUN(test_allocation_failures);
#ifndef NIFF_TEST_HAVE_ASSIMP
    RUN(test_cli_without_assimp);
#endif
    remove_tmpdir();
    return test_summary();
}
