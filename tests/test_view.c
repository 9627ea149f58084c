/* The scene view (include/niff/view.h): meshes, vertices, primitives,
 * materials and images of the examples and the real files, exact values;
 * posing; LOD levels; what damaged models drop. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include <niff/view.h>

#include "util/arena.h"

static niff_file *read_example(const char *name)
{
    char path[512];
    niff_error err;
    snprintf(path, sizeof path, "%s/examples/%s", NIFF_SOURCE_DIR, name);
    niff_file *f = niff_read_file(path, NULL, &err);
    if (!f) fprintf(stderr, "%s: %s\n", path, err.message);
    return f;
}

static niff_view *view_posed(const niff_file *f, const niff_view_opts *opts, float frame)
{
    niff_error err;
    niff_view *v = niff_view_create(f, opts, &err);
    niff_pose *p = niff_pose_create(f, NULL, &err);
    if (!v || !p) {
        niff_view_free(v);
        niff_pose_free(p);
        return NULL;
    }
    niff_pose_set_time(p, frame);
    niff_pose_update(p);
    niff_view_pose(v, p->world, frame);
    niff_pose_free(p);
    return v;
}

#define CHECK_VEC3(p, x, y, z)         \
    do {                               \
        CHECK_NEAR((p)[0], (x), 1e-6); \
        CHECK_NEAR((p)[1], (y), 1e-6); \
        CHECK_NEAR((p)[2], (z), 1e-6); \
    } while (0)

/* cube_niff1: 12 triangles, per-face normals and ST, so every face has its
 * own 4 vertices; the Obj's STATIC Anim lifts it by 0.5. */
static void test_cube_niff1(void)
{
    niff_file *f = read_example("cube_niff1.niff");
    CHECK(f != NULL);
    if (!f) return;
    niff_view *v = view_posed(f, NULL, 0);
    CHECK(v != NULL);
    if (!v) {
        niff_free(f);
        return;
    }
    CHECK_EQ_U32(v->mesh_num, 1);
    const niff_view_mesh *m = &v->mesh[0];
    CHECK_EQ_U32(m->obj, 0);
    CHECK_EQ_U32(m->shape, 0);
    CHECK_EQ_U32(m->geometry_kind, NIFF_TAG_TRI_GROUP);
    CHECK_EQ_U32(m->part_num, 1);
    CHECK_EQ_U32(m->part[0].kind, NIFF_TAG_TRI_GROUP);
    CHECK_EQ_U32(m->part[0].node[0], 0);
    CHECK_EQ_U32(m->part[0].vtx_num, 8);
    CHECK_EQ_U32(m->part[0].nv_num, 6);
    CHECK_EQ_U32(m->vtx_num, 24);
    CHECK(m->normal && m->st && !m->color); /* white material: no vertex colours */
    CHECK_EQ_U32(m->prim_num, 1);
    CHECK_EQ_U32(m->prim[0].tri_num, 12);
    /* Tri 0 = face +X corners 1, 3, 7 */
    CHECK_EQ_U32(m->prim[0].index[0], 0);
    CHECK_EQ_U32(m->prim[0].index[1], 1);
    CHECK_EQ_U32(m->prim[0].index[2], 2);
    CHECK_EQ_U32(m->prim[0].index[5], 3);
    CHECK_EQ_U32(m->vtx_index[0], 1);
    CHECK_EQ_U32(m->vtx_nv[0], 0);
    CHECK_VEC3(&m->position[0], 0.5, -0.5, -0.5);
    CHECK_VEC3(&m->normal[0], 1, 0, 0);
    CHECK_NEAR(m->st[0], 0, 0);
    CHECK_NEAR(m->st[1], 0, 0);
    CHECK_VEC3(&m->posed_position[0], 0.5, 0, -0.5);
    CHECK_VEC3(&m->position[3 * 2], 0.5, 0.5, 0.5); /* corner 7 */
    CHECK_NEAR(m->st[2 * 2], 1, 0);
    CHECK_NEAR(m->st[2 * 2 + 1], 1, 0);
    /* face -X starts at vertex 4: corner 0, normal -X */
    CHECK_EQ_U32(m->vtx_index[4], 0);
    CHECK_VEC3(&m->normal[3 * 4], -1, 0, 0);
    CHECK_VEC3(&m->posed_normal[3 * 4], -1, 0, 0);

    CHECK_EQ_U32(v->material_num, 1);
    const niff_view_material *mat = &v->material[0];
    CHECK_EQ_U32(mat->mat, 0);
    CHECK_EQ_U32(mat->alpha_mode, NIFF_VIEW_ALPHA_OPAQUE);
    CHECK_EQ_U32(mat->texture, NIFF_NONE);
    CHECK_EQ_U32(mat->vertex_color, 0);
    for (int i = 0; i < 4; i++) CHECK_NEAR(mat->base_color[i], 1, 0);
    CHECK_EQ_U32(v->dropped_tri_num, 0);
    CHECK_EQ_U32(v->note_count, 0);
    niff_view_free(v);
    niff_free(f);
}

/* arm.niff: the envelope's parts in compile order (FullWeightedParts,
 * WeightedPart, MorphPart), the per-node copies and weights, posing. */
static void test_arm(void)
{
    niff_file *f = read_example("arm.niff");
    CHECK(f != NULL);
    if (!f) return;
    niff_view *v = view_posed(f, NULL, 0);
    CHECK(v != NULL);
    if (!v) {
        niff_free(f);
        return;
    }
    CHECK_EQ_U32(v->mesh_num, 1);
    const niff_view_mesh *m = &v->mesh[0];
    CHECK_EQ_U32(m->obj, 2);
    CHECK_EQ_U32(m->geometry_kind, NIFF_TAG_ENVELOPE);
    CHECK_EQ_U32(m->part_num, 4);
    CHECK_EQ_U32(m->part[0].kind, NIFF_TAG_FULL_WEIGHTED_PART);
    CHECK_EQ_U32(m->part[1].kind, NIFF_TAG_FULL_WEIGHTED_PART);
    CHECK_EQ_U32(m->part[1].index, 1);
    CHECK_EQ_U32(m->part[1].node[0], 1); /* forearm: the elbow */
    const niff_view_part *wp = &m->part[2], *mp = &m->part[3];
    CHECK_EQ_U32(wp->kind, NIFF_TAG_WEIGHTED_PART);
    CHECK_EQ_U32(wp->node_num, 2);
    CHECK_EQ_U32(wp->node[0], 0);
    CHECK_EQ_U32(wp->node[1], 1);
    CHECK_EQ_U32(wp->vtx_num, 8);
    /* vertex 0: (1.5, 0.5, 0) in the shoulder, (-0.5, 0.5, 0) in the elbow, 75 / 25 */
    CHECK_VEC3(&wp->position[0][0], 1.5, 0.5, 0);
    CHECK_VEC3(&wp->position[1][0], -0.5, 0.5, 0);
    CHECK_NEAR(wp->weight[0], 0.75, 1e-7);
    CHECK_NEAR(wp->weight[8], 0.25, 1e-7);
    CHECK_NEAR(wp->weight[4], 0.25, 1e-7); /* ring 4: 25 / 75 */
    CHECK_EQ_U32(mp->kind, NIFF_TAG_MORPH_PART);
    CHECK_EQ_U32(mp->table_num, 9);
    CHECK_EQ_U32(mp->vtx_num, 4);
    CHECK_VEC3(&mp->table_position[8][0], 1.5, 0, 0); /* 180 degrees */
    CHECK_VEC3(&mp->table_normal[8][0], -1, 0, 0);
    CHECK_NEAR(mp->angle, 0, 1e-6);
    CHECK_EQ_U32(m->vtx_num, 35);
    CHECK_EQ_U32(m->prim_num, 1);
    CHECK_EQ_U32(m->prim[0].tri_num, 48);
    /* every vertex posed at rest is where the README's rings put it */
    for (uint32_t x = 0; x < m->vtx_num; x++) {
        const niff_view_part *p = &m->part[m->vtx_part[x]];
        float *pp = &m->posed_position[3 * (size_t)x];
        if (p->kind == NIFF_TAG_FULL_WEIGHTED_PART && p->index == 1)
            CHECK_NEAR(pp[0], p->position[0][3 * (size_t)m->vtx_index[x]] + 2, 1e-6);
        else
            CHECK_NEAR(pp[0], p->position[0][3 * (size_t)m->vtx_index[x]], 1e-6);
    }
    niff_view_free(v);

    /* the elbow bent 90 degrees: the MorphPart angle follows, table 4 is used */
    niff_error err;
    v = niff_view_create(f, NULL, &err);
    niff_pose *p = niff_pose_create(f, NULL, &err);
    CHECK(v && p);
    if (v && p) {
        float r[3] = {0, 0, 1.57079633f};
        niff_pose_set_rotate(p, 1, r);
        niff_pose_update(p);
        niff_view_pose(v, p->world, 0);
        m = &v->mesh[0];
        CHECK_NEAR(m->part[3].angle, 90, 1e-4);
        for (uint32_t x = 0; x < m->vtx_num; x++) {
            if (m->vtx_part[x] != 3 || m->vtx_index[x] != 0) continue;
            /* corner 0 of table 4: (2 - 0.5 sqrt(1/2), 0.5 sqrt(1/2), 0) */
            CHECK_VEC3(&m->posed_position[3 * (size_t)x], 1.64644659, 0.353553385, 0);
        }
    }
    niff_pose_free(p);
    niff_view_free(v);
    niff_free(f);
}

/* env_animal: three meshes, materials from the N64 combiner, the textures'
 * images flipped to top-down rows. */
static void test_env_animal(void)
{
    niff_error err;
    niff_file *f = niff_read_file(NIFF_SHARED_DIR "/real/env_animal.niff", NULL, &err);
    if (!f) SKIP_SHARED("env_animal.niff");
    niff_view *v = view_posed(f, NULL, 0);
    CHECK(v != NULL);
    if (!v) {
        niff_free(f);
        return;
    }
    CHECK_EQ_U32(v->mesh_num, 3);
    CHECK_EQ_U32(v->mesh[0].geometry_kind, NIFF_TAG_ENVELOPE);
    CHECK_EQ_U32(v->mesh[0].vtx_num, 98);
    CHECK_EQ_U32(v->mesh[0].part_num, 5);
    CHECK_EQ_U32(v->mesh[0].prim_num, 4);
    CHECK_EQ_U32(v->mesh[1].geometry_kind, NIFF_TAG_TRI_GROUP); /* the ears */
    CHECK_EQ_U32(v->mesh[1].obj, 4);
    CHECK_EQ_U32(v->mesh[2].obj, 5);
    uint32_t tris = 0;
    for (uint32_t k = 0; k < v->mesh[0].prim_num; k++) tris += v->mesh[0].prim[k].tri_num;
    CHECK_EQ_U32(tris, 176);
    CHECK_EQ_U32(v->material_num, 8);
    /* Mat 0: PRIM x SHADE, lit: the primitive colour (yellow), no vertex colours */
    CHECK_EQ_U32(v->material[0].mat, 0);
    CHECK_EQ_U32(v->material[0].lit, 1);
    CHECK_EQ_U32(v->material[0].vertex_color, 0);
    CHECK_NEAR(v->material[0].base_color[0], 1, 0);
    CHECK_NEAR(v->material[0].base_color[2], 0, 0);
    /* Mat 2: TEX0 x SHADE: the texture of Tex 0 */
    CHECK_EQ_U32(v->material[2].texture, 0);
    CHECK_EQ_U32(v->texture_num, 2);
    CHECK_EQ_U32(v->texture[0].tex, 0);
    CHECK_EQ_U32(v->texture[0].wrap_s, NIFF_VIEW_WRAP_CLAMP);
    CHECK_EQ_U32(v->texture[0].wrap_t, NIFF_VIEW_WRAP_CLAMP);
    CHECK_EQ_U32(v->texture[0].filter, NIFF_VIEW_FILTER_LINEAR);
    CHECK_EQ_U32(v->image_num, 2);
    const niff_view_image *img = &v->image[v->texture[0].image];
    CHECK_EQ_U32(img->source_kind, NIFF_TAG_TEX_IMG);
    CHECK_EQ_U32(img->width, 30);
    CHECK_EQ_U32(img->height, 30);
    const niff_blob *data = &f->tex_img_list.tex_img[img->source_index].tex_img_data;
    /* the first row out is the file's last (the top of the picture) */
    CHECK_MEM(img->rgba, data->data + 29 * 30 * 4, 30 * 4);
    CHECK_MEM(img->rgba + 29 * 30 * 4, data->data, 30 * 4);
    CHECK_EQ_U32(v->dropped_tri_num, 0);
    CHECK_EQ_U32(v->dropped_mesh_num, 0);
    niff_view_free(v);
    niff_free(f);
}

/* LMS-lod: one Obj with three LOD levels; only the chosen one has geometry. */
static void test_lod_levels(void)
{
    niff_error err;
    niff_file *f = niff_read_file(NIFF_SHARED_DIR "/real/LMS-lod.niff", NULL, &err);
    if (!f) SKIP_SHARED("LMS-lod.niff");
    uint32_t want_obj[3][3] = {{7, 8, NIFF_NONE}, {0, 0, 0}, {0, 0, 0}};
    uint32_t count[3];
    for (uint32_t level = 0; level < 3; level++) {
        niff_view_opts o;
        memset(&o, 0, sizeof o);
        o.lod = level == 2 ? 99 : level; /* past the last: the last */
        niff_view *v = niff_view_create(f, &o, &err);
        CHECK(v != NULL);
        if (!v) continue;
        count[level] = v->mesh_num;
        CHECK_EQ_U32(v->mesh_num + v->hidden_shape_num, 7);
        if (level == 0) {
            CHECK_EQ_U32(v->mesh_num, 2);
            for (uint32_t i = 0; i < 2; i++) CHECK_EQ_U32(v->mesh[i].obj, want_obj[0][i]);
        }
        for (uint32_t i = 0; i < v->mesh_num; i++) {
            /* every mesh hangs under LOD link `level` of Obj 4 (Objs 5, 9, 15) */
            uint32_t lo = level == 0   ? 5
                          : level == 1 ? 9
                                       : 15,
                     hi = level == 0   ? 9
                          : level == 1 ? 15
                                       : 18;
            CHECK(v->mesh[i].obj >= lo && v->mesh[i].obj < hi);
        }
        niff_view_free(v);
    }
    CHECK(count[0] + count[1] + count[2] == 7);
    niff_free(f);
}

/* A triangle naming a vertex that does not exist is dropped and counted. */
static void test_damaged_triangle(void)
{
    niff_error err;
    niff_file *f = read_example("cube_niff1.niff");
    CHECK(f != NULL);
    if (!f) return;
    f->tri_list.tri_group[0].tri[0].vtx_index1 = 1000;
    f->tri_list.tri_group[0].tri[5].st_index2 = 77; /* no ST: kept, without it */
    niff_view *v = niff_view_create(f, NULL, &err);
    CHECK(v != NULL);
    if (v) {
        CHECK_EQ_U32(v->dropped_tri_num, 1);
        CHECK_EQ_U32(v->mesh[0].prim[0].tri_num, 11);
        CHECK(v->note_num >= 1);
        CHECK(strstr(v->note[v->note_num - 1].message, "1 triangle(s)") != NULL);
    }
    niff_view_free(v);
    /* an Obj linking a Shape that does not exist */
    f->obj_list.obj[0].obj_shape_link = 9;
    v = niff_view_create(f, NULL, &err);
    CHECK(v != NULL);
    if (v) {
        CHECK_EQ_U32(v->mesh_num, 0);
        CHECK_EQ_U32(v->dropped_mesh_num, 1);
        CHECK(strstr(v->note[0].message, "obj_shape_link 9") != NULL);
    }
    niff_view_free(v);
    niff_free(f);
}

/* An envelope that does not compile is left out, with the compiler's error. */
static void test_envelope_not_compiling(void)
{
    niff_error err;
    niff_file *f = read_example("arm.niff");
    CHECK(f != NULL);
    if (!f) return;
    f->envelope_list.envelope[0].weighted_part[0].weight_vtx_group_index[1] = 500;
    niff_view *v = niff_view_create(f, NULL, &err);
    CHECK(v != NULL);
    if (v) {
        CHECK_EQ_U32(v->mesh_num, 0);
        CHECK_EQ_U32(v->dropped_mesh_num, 1);
        CHECK(strstr(v->note[0].message, "Envelope 0: ") == v->note[0].message);
        CHECK(strstr(v->note[0].message, "weight_vtx_group_index[1]") != NULL);
    }
    niff_view_free(v);
    niff_free(f);
}

/* Render modes become alpha modes; culling becomes double-sidedness. */
static void test_render_modes(void)
{
    niff_error err;
    niff_file *f = read_example("cube_niff1.niff");
    CHECK(f != NULL);
    if (!f) return;
    static const struct {
        uint32_t pri, alpha;
    } modes[] = {{0x00d00000, NIFF_VIEW_ALPHA_OPAQUE},
                 {0x00700000, NIFF_VIEW_ALPHA_MASK},
                 {0x00500000, NIFF_VIEW_ALPHA_BLEND},
                 {0x04300000, NIFF_VIEW_ALPHA_BLEND},
                 {0x00100000, NIFF_VIEW_ALPHA_BLEND}};
    for (size_t i = 0; i < sizeof modes / sizeof modes[0]; i++) {
        f->obj_list.obj[0].obj_render_pri = modes[i].pri;
        f->shape_list.shape[0].shape_type = i % 2 ? 0x5u : 0x15u; /* no culling / back */
        niff_view *v = niff_view_create(f, NULL, &err);
        CHECK(v != NULL);
        if (!v) continue;
        CHECK_EQ_U32(v->material[0].alpha_mode, modes[i].alpha);
        CHECK_EQ_U32(v->material[0].double_sided, i % 2);
        niff_view_free(v);
    }
    niff_free(f);
}

int main(void)
{
    RUN(test_cube_niff1);
    RUN(test_arm);
    RUN(test_env_animal);
    RUN(test_lod_levels);
    RUN(test_damaged_triangle);
    RUN(test_envelope_not_compiling);
    RUN(test_render_modes);
    return test_summary();
}
