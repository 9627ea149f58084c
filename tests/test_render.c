/* niff_render_scene (include/niff/render.h) and `niff render`: exact
 * pixels of built scenes seen through known matrices (coverage and the
 * fill rule, depth order, culling as the Shape says, texture wrap / mirror /
 * clamp, the transparent background), the automatic camera's and a file
 * Cam's matrices, every example and real file drawn, the same bytes on
 * every machine (checksums pinned here, so the big-endian MIPS run compares
 * with x86-64), and the CLI's pictures, sheets and per-frame files. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <unistd.h>

#include <niff/build.h>
#include <niff/eval.h>
#include <niff/niff.h>
#include <niff/render.h>

#include "test.h"
#include "test_util.h"

#define NIFF_EXAMPLES_NO_MAIN
#include "../examples/make_examples.c"

#define REAL_DIR NIFF_SHARED_DIR "/real"

static const char *const real_files[] = {"LMS-lod.niff",    "bathroom.niff",   "cube.niff",
                                         "env_animal.niff", "kirikobu.niff",   "pump.nif",
                                         "xy_bgm.niff",     "yellow-cube.niff"};
#define REAL_NUM (sizeof real_files / sizeof real_files[0])

/* ------------------------------------------------------------ built scenes */

/* A NIFF 2.0 scene of one TriGroup: `vtx_num` corners, `tri_num`
 * triangles (three vertex indices each, also their S/T indices), one
 * unlit Mat of colour `prim` (shade LIGHT_OFF: the colour exactly). */
static niff_file *scene(const niff_vtx *vtx, uint32_t vtx_num, const niff_st *st,
                        const uint32_t *tri, uint32_t tri_num, const niff_color *prim)
{
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    if (!f) return NULL;
    uint32_t name = niff_add_name(f, "t", &err);
    uint32_t obj = niff_add_obj(f, name, NIFF_NONE, NULL, &err);
    niff_groups g = {niff_add_vtx_group(f, name, vtx, vtx_num, &err),
                     NIFF_NONE,
                     NIFF_NONE,
                     NIFF_NONE,
                     NIFF_NONE,
                     st ? niff_add_st_group(f, st, vtx_num, &err) : NIFF_NONE};
    uint32_t tg = niff_add_tri_group(f, name, &g, &err);
    uint32_t *all = calloc(tri_num, sizeof *all);
    for (uint32_t t = 0; t < tri_num; t++) {
        niff_tri tr;
        memset(&tr, 0, sizeof tr);
        tr.tri_nv_index = tr.tri_color_index = NIFF_NONE;
        tr.vtx_nv_index0 = tr.vtx_nv_index1 = tr.vtx_nv_index2 = NIFF_NONE;
        tr.vtx_color_index0 = tr.vtx_color_index1 = tr.vtx_color_index2 = NIFF_NONE;
        tr.vtx_index0 = tri[3 * t];
        tr.vtx_index1 = tri[3 * t + 1];
        tr.vtx_index2 = tri[3 * t + 2];
        tr.st_index0 = st ? tr.vtx_index0 : NIFF_NONE;
        tr.st_index1 = st ? tr.vtx_index1 : NIFF_NONE;
        tr.st_index2 = st ? tr.vtx_index2 : NIFF_NONE;
        niff_add_tri(f, tg, &tr, &err);
        all[t] = t;
    }
    uint32_t mat = niff_add_mat(f, name, prim, &err);
    uint32_t shape = niff_add_shape(f, name, obj, NIFF_TAG_TRI_GROUP, tg, mat, &err);
    niff_add_part(f, name, shape, mat, all, tri_num, &err);
    free(all);
    if (mat != NIFF_NONE) f->mat_list.mat[mat].mat_shade_type = 0x10; /* LIGHT_OFF, SMOOTH */
    return f;
}

/* The view volume -1..1 on every axis, seen down -Z: NDC = world, nearer
 * is larger z. */
static void ortho_opts(niff_render_opts *o, uint32_t w, uint32_t h)
{
    memset(o, 0, sizeof *o);
    o->width = w;
    o->height = h;
    o->camera_mode = NIFF_RENDER_CAMERA_MATRICES;
    for (int k = 0; k < 4; k++) o->view[5 * k] = 1;
    for (int k = 0; k < 4; k++) o->projection[5 * k] = k == 2 ? -1.0f : 1.0f;
}

static const uint8_t *px(const niff_render *r, uint32_t x, uint32_t y)
{
    return &r->rgba[4 * ((size_t)y * r->width + x)];
}

#define CHECK_PX(r, x, y, R, G, B, A)                                                           \
    do {                                                                                        \
        const uint8_t *p_ = px(r, x, y);                                                        \
        if (p_[0] != (R) || p_[1] != (G) || p_[2] != (B) || p_[3] != (A))                       \
            TEST_FAIL_("pixel (%d, %d): got %u %u %u %u, want %u %u %u %u", (int)(x), (int)(y), \
                       p_[0], p_[1], p_[2], p_[3], (unsigned)(R), (unsigned)(G), (unsigned)(B), \
                       (unsigned)(A));                                                          \
    } while (0)

static niff_render *draw(const niff_file *f, const niff_render_opts *o)
{
    niff_error err;
    niff_render *r = niff_render_scene(f, o, &err);
    if (!r) TEST_FAIL_("niff_render_scene: %s", err.message);
    return r;
}

/* The lower-left half of an 8 x 8 picture: below the diagonal, the
 * diagonal pixels on the edge go to one of the two triangles only. */
static void test_flat_triangle(void)
{
    static const niff_vtx v[4] = {{-1, -1, 0}, {1, -1, 0}, {-1, 1, 0}, {1, 1, 0}};
    static const uint32_t lower[3] = {0, 1, 2}, upper[3] = {1, 3, 2};
    niff_color c = {1.0f, 0.5f, 0.25f, 1.0f};
    niff_render_opts o;
    ortho_opts(&o, 8, 8);
    niff_file *a = scene(v, 4, NULL, lower, 1, &c), *b = scene(v, 4, NULL, upper, 1, &c);
    niff_render *ra = draw(a, &o), *rb = draw(b, &o);
    if (ra && rb) {
        CHECK_EQ_U64(ra->triangles_drawn, 1);
        CHECK_PX(ra, 0, 7, 255, 128, 64, 255); /* bottom left (row 0 is the top) */
        CHECK_PX(ra, 3, 4, 255, 128, 64, 255);
        CHECK_PX(ra, 7, 0, 0, 0, 0, 0); /* transparent where nothing is drawn */
        CHECK_PX(ra, 4, 3, 0, 0, 0, 0);
        /* 28 pixels below the diagonal, 28 above, the 8 on it shared out */
        CHECK(ra->pixels_drawn >= 28 && ra->pixels_drawn <= 36);
        CHECK_EQ_U64(ra->pixels_drawn + rb->pixels_drawn, 64);
        for (uint32_t i = 0; i < 8; i++) CHECK(px(ra, i, i)[3] != px(rb, i, i)[3]);
    }
    niff_render_free(ra);
    niff_render_free(rb);
    /* a background colour where nothing is drawn */
    o.background[0] = 10, o.background[1] = 20, o.background[2] = 30, o.background[3] = 255;
    ra = draw(a, &o);
    if (ra) {
        CHECK_PX(ra, 7, 0, 10, 20, 30, 255);
        CHECK_PX(ra, 0, 7, 255, 128, 64, 255);
    }
    niff_render_free(ra);
    niff_free(a);
    niff_free(b);
}

/* A lit white Mat in a file without DirLight: ambient 0.35 + 0.75 n . l,
 * l = (-0.35, 0.6, 0.72) / |...| in the camera's axes (here the world's):
 * n = +Z gives 0.35 + 0.75 * 0.719676 = 0.889757, byte 227. */
static void test_default_light(void)
{
    static const niff_vtx v[3] = {{-1, -1, 0}, {1, -1, 0}, {-1, 1, 0}};
    static const uint32_t tri[3] = {0, 1, 2};
    niff_render_opts o;
    ortho_opts(&o, 8, 8);
    niff_file *f = scene(v, 3, NULL, tri, 1, NULL);
    f->mat_list.mat[0].mat_shade_type = 0x12; /* LIGHT_GLOBAL, SMOOTH */
    niff_render *r = draw(f, &o);
    if (r) {
        CHECK_PX(r, 0, 7, 227, 227, 227, 255);
        CHECK(r->note_num >= 1 && strstr(r->note[r->note_num - 1].message, "no DirLight"));
    }
    niff_render_free(r);
    niff_free(f);
}

/* Two overlapping quads: the nearer (larger z) wins in either order. */
static void test_depth_order(void)
{
    static const niff_vtx v[8] = {{-1, -1, -0.5f},   {0.5f, -1, -0.5f},    {0.5f, 0.5f, -0.5f},
                                  {-1, 0.5f, -0.5f}, {-0.5f, -0.5f, 0.5f}, {1, -0.5f, 0.5f},
                                  {1, 1, 0.5f},      {-0.5f, 1, 0.5f}};
    static const uint32_t far_first[12] = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
    static const uint32_t near_first[12] = {4, 5, 6, 4, 6, 7, 0, 1, 2, 0, 2, 3};
    niff_color white = {1, 1, 1, 1};
    niff_render_opts o;
    ortho_opts(&o, 8, 8);
    for (int order = 0; order < 2; order++) {
        niff_file *f = scene(v, 8, NULL, order ? near_first : far_first, 4, &white);
        /* the far quad grey through a vertex colour would need more groups:
         * its Part gets a Mat of its own instead */
        niff_error err;
        niff_color grey = {0.5f, 0.5f, 0.5f, 1};
        uint32_t m = niff_add_mat(f, 0, &grey, &err);
        f->mat_list.mat[m].mat_shade_type = 0x10;
        uint32_t far_tris[2] = {order ? 2u : 0u, order ? 3u : 1u};
        niff_add_part(f, 0, 0, m, far_tris, 2, &err);
        /* the Shape's first Part lists every triangle: a later one names only
         * its own, so the far quad's Part goes first */
        uint32_t *link = f->shape_list.shape[0].shape_part_link;
        uint32_t tmp = link[0];
        link[0] = link[1];
        link[1] = tmp;
        niff_render *r = draw(f, &o);
        if (r) {
            CHECK_PX(r, 3, 3, 255, 255, 255, 255); /* both cover it: the near one */
            CHECK_PX(r, 1, 6, 128, 128, 128, 255); /* the far one alone */
            CHECK_PX(r, 7, 7, 0, 0, 0, 0);
            CHECK_EQ_U64(r->triangles_drawn, 4);
        }
        niff_render_free(r);
        niff_free(f);
    }
}

/* A clockwise triangle (its back seen) under the Shape's culling bits. */
static void test_culling(void)
{
    static const niff_vtx v[3] = {{-1, -1, 0}, {-1, 1, 0}, {1, -1, 0}};
    static const uint32_t cw[3] = {0, 1, 2};
    niff_color c = {0, 1, 0, 1};
    niff_render_opts o;
    ortho_opts(&o, 8, 8);
    niff_file *f = scene(v, 3, NULL, cw, 1, &c);
    static const uint32_t cull[3] = {0x10u, 0x00u, 0x20u}; /* back, none, front */
    static const uint64_t drawn[3] = {0, 1, 1};
    for (int k = 0; k < 3; k++) {
        f->shape_list.shape[0].shape_type = NIFF_SHAPE_TYPE_ZB | cull[k];
        niff_render *r = draw(f, &o);
        if (r) {
            CHECK_EQ_U64(r->triangles_drawn, drawn[k]);
            if (drawn[k])
                CHECK_PX(r, 0, 7, 0, 255, 0, 255);
            else
                CHECK_EQ_U64(r->pixels_drawn, 0);
        }
        niff_render_free(r);
    }
    niff_free(f);
}

/* A 2 x 1 texture (red, green) on a quad whose S runs 0..2 across the
 * picture, point-sampled: pixel 5 has s = 1.375 (texel 2.75), pixel 7
 * s = 1.875 (texel 3.75). */
static void test_texture_wrap(void)
{
    static const niff_vtx v[4] = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    static const niff_st st[4] = {{0, 0}, {2, 0}, {2, 1}, {0, 1}};
    static const uint32_t quad[6] = {0, 1, 2, 0, 2, 3};
    static const uint8_t texels[8] = {255, 0, 0, 255, 0, 255, 0, 255};
    static const uint32_t wrap[3] = {NIFF_TEX_WRAP, NIFF_TEX_MIRROR_S, NIFF_TEX_CLAMP_S};
    /* per mode: the green byte at pixel 5 and at pixel 7 */
    static const uint8_t green5[3] = {0, 255, 255}, green7[3] = {255, 0, 255};
    niff_render_opts o;
    ortho_opts(&o, 8, 8);
    for (int k = 0; k < 3; k++) {
        niff_error err;
        niff_file *f = scene(v, 4, st, quad, 2, NULL);
        uint32_t img = niff_add_tex_img(f, texels, 2, 1, &err);
        uint32_t t = niff_add_tex(f, 0, img, 2, 1, NIFF_TEX_FORM_RGBA | NIFF_TEX_DEPTH_32, wrap[k],
                                  NIFF_TEX_WRAP, &err);
        niff_add_mat_tex(f, 0, t, &err);
        f->tex_list.tex[t].tex_filter = 0; /* POINT */
        niff_render *r = draw(f, &o);
        if (r) {
            CHECK_PX(r, 0, 4, 255, 0, 0, 255); /* s = 0.125: texel 0 in every mode */
            CHECK_PX(r, 2, 4, 0, 255, 0, 255); /* s = 0.625: texel 1 */
            CHECK_PX(r, 5, 4, 255 - green5[k], green5[k], 0, 255);
            CHECK_PX(r, 7, 4, 255 - green7[k], green7[k], 0, 255);
        }
        niff_render_free(r);
        niff_free(f);
    }
}

/* Perspective-correct S: a quad from z = 0 (near) to z = -2 (far), seen
 * through a 90-degree perspective from z = 1: the row half-way up the
 * picture is not s = 0.5 (as affine interpolation would give) but the
 * s of the depth the ray meets. */
static void test_perspective_st(void)
{
    static const niff_vtx v[4] = {{-1, -1, 0}, {1, -1, 0}, {1, -1, -2}, {-1, -1, -2}};
    static const niff_st st[4] = {{0, 0}, {0, 0}, {1, 0}, {1, 0}};
    static const uint32_t quad[6] = {0, 1, 2, 0, 2, 3};
    uint8_t texels[16 * 4];
    for (int i = 0; i < 16; i++) {
        texels[4 * i] = (uint8_t)(16 * i);
        texels[4 * i + 1] = texels[4 * i + 2] = 0;
        texels[4 * i + 3] = 255;
    }
    niff_error err;
    niff_file *f = scene(v, 4, st, quad, 2, NULL);
    /* S runs along the image's 16 columns */
    uint32_t img = niff_add_tex_img(f, texels, 16, 1, &err);
    uint32_t t = niff_add_tex(f, 0, img, 16, 1, NIFF_TEX_FORM_RGBA | NIFF_TEX_DEPTH_32,
                              NIFF_TEX_CLAMP_S, NIFF_TEX_WRAP, &err);
    niff_add_mat_tex(f, 0, t, &err);
    f->tex_list.tex[t].tex_filter = 0;
    f->shape_list.shape[0].shape_type = NIFF_SHAPE_TYPE_ZB; /* seen from above: both faces */
    niff_render_opts o;
    memset(&o, 0, sizeof o);
    o.width = o.height = 64;
    o.camera_mode = NIFF_RENDER_CAMERA_MATRICES;
    for (int k = 0; k < 4; k++) o.view[5 * k] = 1;
    o.view[14] = -1; /* the eye at z = 1 */
    /* yfov 90 degrees, aspect 1, near 0.5, far 10 */
    o.projection[0] = o.projection[5] = 1;
    o.projection[10] = -10.5f / 9.5f;
    o.projection[11] = -1;
    o.projection[14] = -10.0f / 9.5f;
    niff_render *r = draw(f, &o);
    if (r) {
        /* row 40's centre: NDC y = 1 - 40.5 / 32 = -0.265625; the floor
         * y = -1 is met at eye depth 1 / 0.265625 = 3.7647, world z =
         * -2.7647: past the quad's end (clamped to s = 1)? No: the quad ends
         * at z = -2 (depth 3, NDC y = -1/3, row 42.67): rows 43.. show the
         * quad. Row 50: NDC y = -0.578125, depth 1.7297, z = -0.7297,
         * s = 0.36486, texel 5 (5.84): red 80. Affine would give texel 8. */
        CHECK_PX(r, 32, 50, 80, 0, 0, 255);
        CHECK_PX(r, 32, 40, 0, 0, 0, 0); /* above the far edge: nothing */
    }
    niff_render_free(r);
    niff_free(f);
}

/* ------------------------------------------------------------ cameras */

static void test_auto_camera(void)
{
    niff_error err;
    niff_file *f = make_cube_niff1(&err);
    niff_render_opts o;
    memset(&o, 0, sizeof o);
    o.camera_mode = NIFF_RENDER_CAMERA_AUTO;
    niff_render *r = draw(f, &o);
    if (r) {
        CHECK_EQ_U32(r->width, 640);
        CHECK_EQ_U32(r->height, 480);
        CHECK_EQ_U32(r->camera_mode, NIFF_RENDER_CAMERA_AUTO);
        CHECK_EQ_U32(r->camera, NIFF_NONE);
        /* looking from azimuth 45, elevation 30 degrees: the eye's backward
         * axis (cos 30 sin 45, sin 30, cos 30 cos 45) is row 2 of the view */
        double c30 = cos(3.14159265358979 / 6), s45 = sqrt(0.5);
        CHECK_NEAR(r->view[2], c30 * s45, 1e-7);
        CHECK_NEAR(r->view[6], 0.5, 1e-7);
        CHECK_NEAR(r->view[10], c30 * s45, 1e-7);
        CHECK_NEAR(r->view[0], s45, 1e-7); /* right: (cos 45, 0, -sin 45) */
        CHECK_NEAR(r->view[4], 0, 0);
        CHECK_NEAR(r->view[8], -s45, 1e-7);
        CHECK_NEAR(r->view[15], 1, 0);
        /* vertical field of view 40 degrees at the picture's aspect 4:3 */
        double fy = 1 / tan(20 * 3.14159265358979 / 180);
        CHECK_NEAR(r->projection[5], fy, 1e-6);
        CHECK_NEAR(r->projection[0], fy * 0.75, 1e-6);
        CHECK_NEAR(r->projection[11], -1, 0);
        CHECK_NEAR(r->projection[15], 0, 0);
        /* the cube's centre (0, 0.5, 0) is on the axis of the view */
        float c[3] = {0, 0.5f, 0}, e[3];
        for (int k = 0; k < 3; k++)
            e[k] =
                r->view[k] * c[0] + r->view[4 + k] * c[1] + r->view[8 + k] * c[2] + r->view[12 + k];
        CHECK_NEAR(e[0], 0, 1e-6);
        CHECK_NEAR(e[1], 0, 1e-6);
        CHECK(e[2] < -1);
        CHECK(r->pixels_drawn > 0);
    }
    niff_render_free(r);
    /* no such Cam */
    o.camera_mode = NIFF_RENDER_CAMERA_CAM;
    o.camera = 0;
    CHECK(niff_render_scene(f, &o, &err) == NULL);
    CHECK_EQ_U32(err.code, NIFF_E_RENDER_CAMERA);
    o.camera_mode = NIFF_RENDER_CAMERA_AUTO;
    o.width = NIFF_RENDER_MAX_SIDE + 1;
    CHECK(niff_render_scene(f, &o, &err) == NULL);
    CHECK_EQ_U32(err.code, NIFF_E_RENDER_OPTION);
    niff_free(f);
}

static niff_file *read_real(const char *name)
{
    char path[512];
    niff_error err;
    snprintf(path, sizeof path, "%s/%s", REAL_DIR, name);
    if (access(path, R_OK) != 0) return NULL;
    niff_file *f = niff_read_file(path, NULL, &err);
    if (!f) TEST_FAIL_("%s: %s", name, err.message);
    return f;
}

/* env_animal's Cam 0: at its eye Obj, looking at its look-at Obj. */
static void test_file_camera(void)
{
    niff_file *f = read_real("env_animal.niff");
    if (!f) SKIP_SHARED("../shared/real/env_animal.niff is absent");
    niff_render_opts o;
    niff_error err;
    memset(&o, 0, sizeof o);
    niff_render *r = draw(f, &o);
    niff_pose *pose = niff_pose_create(f, NULL, &err);
    if (r && pose) {
        CHECK_EQ_U32(r->camera_mode, NIFF_RENDER_CAMERA_CAM);
        CHECK_EQ_U32(r->camera, 0);
        const niff_cam *cam = &f->cam_list.cam[0];
        const niff_mat34 *eye = &pose->world[cam->cam_eye_obj];
        const niff_mat34 *at = &pose->world[cam->cam_lookat_obj];
        float pe[3], pa[3];
        for (int k = 0; k < 3; k++) {
            pe[k] = r->view[k] * eye->m[0][3] + r->view[4 + k] * eye->m[1][3] +
                    r->view[8 + k] * eye->m[2][3] + r->view[12 + k];
            pa[k] = r->view[k] * at->m[0][3] + r->view[4 + k] * at->m[1][3] +
                    r->view[8 + k] * at->m[2][3] + r->view[12 + k];
        }
        for (int k = 0; k < 3; k++) CHECK_NEAR(pe[k], 0, 1e-4);
        CHECK_NEAR(pa[0], 0, 1e-4);
        CHECK_NEAR(pa[1], 0, 1e-4);
        CHECK(pa[2] < 0);
        /* the exact floats --json prints (docs/render.md): cam_fovy 41 at
         * 640x480, near 10, far 32768 */
        static const float view[16] = {
            1.0f, 0.0f,         0.0f,       0.0f, 0.0f,  0.9950374f,    0.09950175f, 0.0f,
            0.0f, -0.09950175f, 0.9950374f, 0.0f, -0.0f, 2.698962e-07f, -50.180023f, 1.0f};
        static const float proj[16] = {2.0059662f, 0,           0,     0, 0, 2.6746216f,  0, 0, 0,
                                       0,          -1.0006106f, -1.0f, 0, 0, -20.006105f, 0};
        for (int k = 0; k < 16; k++) {
            if (r->view[k] != view[k])
                TEST_FAIL_("view[%d] = %.9g, want %.9g", k, r->view[k], view[k]);
            if (r->projection[k] != proj[k])
                TEST_FAIL_("projection[%d] = %.9g, want %.9g", k, r->projection[k], proj[k]);
        }
    }
    niff_pose_free(pose);
    niff_render_free(r);
    niff_free(f);
}

/* ------------------------------------------------------------ files */

static uint32_t fnv(const uint8_t *p, size_t n)
{
    uint32_t h = 2166136261u;
    for (size_t i = 0; i < n; i++) h = (h ^ p[i]) * 16777619u;
    return h;
}

/* The checksum of the 160x120 picture of f at `frame`; 0 when not drawn. */
static uint32_t picture_hash(const niff_file *f, float frame, uint64_t *pixels, uint32_t *mode)
{
    niff_render_opts o;
    memset(&o, 0, sizeof o);
    o.width = 160;
    o.height = 120;
    o.time = frame;
    niff_render *r = draw(f, &o);
    if (!r) return 0;
    uint32_t h = fnv(r->rgba, (size_t)r->width * r->height * 4);
    if (pixels) *pixels = r->pixels_drawn;
    if (mode) *mode = r->camera_mode;
    niff_render_free(r);
    return h;
}

/* Every example and real file draws something. The examples' pictures are
 * pinned by checksum; the real files' checksums are printed by
 * `test_render --checksums`, which .ci/run compares between the native
 * and the big-endian MIPS build (pinned here, they would change with every
 * improvement of the pose). */
static void test_files(void)
{
    static const uint32_t example_hash[3][2] = {
        {0xe26ea7ca, 0xe26ea7ca}, {0xe26ea7ca, 0x8cd7ce44}, {0xfe307612, 0xfe307612}};
    niff_error err;
    niff_file *ex[3] = {make_arm(&err), make_arm_bend(&err), make_cube_niff1(&err)};
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 2; k++) {
            uint64_t pixels = 0;
            uint32_t h = picture_hash(ex[i], k ? 7.0f : 0.0f, &pixels, NULL);
            CHECK(pixels > 0);
            if (h != example_hash[i][k])
                TEST_FAIL_("example %d frame %d: checksum 0x%08x, want 0x%08x", i, k ? 7 : 0,
                           (unsigned)h, (unsigned)example_hash[i][k]);
        }
    for (int i = 0; i < 3; i++) niff_free(ex[i]);
    for (size_t i = 0; i < REAL_NUM; i++) {
        niff_file *f = read_real(real_files[i]);
        if (!f) SKIP_SHARED("a file of ../shared/real is absent");
        for (int k = 0; k < 2; k++) {
            uint64_t pixels = 0;
            uint32_t mode = 0;
            picture_hash(f, k ? 7.0f : 0.0f, &pixels, &mode);
            if (pixels == 0) TEST_FAIL_("%s: nothing drawn", real_files[i]);
            /* no Cam with an eye Obj, and a Cam that sees only the plane's back */
            if (strcmp(real_files[i], "xy_bgm.niff") == 0 ||
                strcmp(real_files[i], "yellow-cube.niff") == 0)
                CHECK_EQ_U32(mode, NIFF_RENDER_CAMERA_AUTO);
            else
                CHECK_EQ_U32(mode, NIFF_RENDER_CAMERA_CAM);
        }
        niff_free(f);
    }
}

/* test_render --checksums: one line per picture, for .ci/run to compare. */
static int print_checksums(void)
{
    static const float frames[3] = {0, 7, 20};
    niff_error err;
    niff_file *ex[3] = {make_arm(&err), make_arm_bend(&err), make_cube_niff1(&err)};
    for (int i = 0; i < 3; i++) {
        for (int k = 0; k < 3; k++)
            printf("example %d frame %g: 0x%08x\n", i, (double)frames[k],
                   (unsigned)picture_hash(ex[i], frames[k], NULL, NULL));
        niff_free(ex[i]);
    }
    for (size_t i = 0; i < REAL_NUM; i++) {
        niff_file *f = read_real(real_files[i]);
        if (!f) {
            printf("%s: absent\n", real_files[i]);
            continue;
        }
        for (int k = 0; k < 3; k++)
            printf("%s frame %g: 0x%08x\n", real_files[i], (double)frames[k],
                   (unsigned)picture_hash(f, frames[k], NULL, NULL));
        niff_free(f);
    }
    return test_failed_ ? 1 : 0;
}

/* ------------------------------------------------------------ the CLI */

static uint32_t be32(const uint8_t *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

/* The PNG's IHDR size; 0 0 when it is no PNG. */
static void png_size(const char *path, uint32_t *w, uint32_t *h)
{
    test_buf b = slurp(path);
    *w = *h = 0;
    if (b.data && b.size > 24 && memcmp(b.data, "\x89PNG\r\n\x1a\n", 8) == 0 &&
        memcmp(b.data + 12, "IHDR", 4) == 0) {
        *w = be32((const uint8_t *)b.data + 16);
        *h = be32((const uint8_t *)b.data + 20);
    }
    free(b.data);
}

static void test_cli_json(void)
{
    NEED_CLI();
    char arm[512];
    niff_error err;
    tmp_path(arm, sizeof arm, "arm.niff");
    niff_file *f = make_arm(&err);
    CHECK(f && niff_write_file(f, arm, NULL, &err) == 0);
    niff_free(f);
    run_result r = run_cli(ARGS("render", arm, "--json", "--size", "64x48"));
    CHECK_EQ_INT(r.status, 0);
    CHECK(json_valid(r.out.data));
    CHECK(r.out.data && strstr(r.out.data, "\"image\":{\"width\":64,\"height\":48},\"time\":0.0,"
                                           "\"camera\":{\"source\":\"auto\",\"index\":null,"
                                           "\"view\":[0.70710677,") != NULL);
    CHECK(r.out.data && strstr(r.out.data, "\"triangles_drawn\":") &&
          strstr(r.out.data, "\"notes\":["));
    run_free(&r);
    /* bad input: one line, exit 1 */
    char bad[512];
    tmp_path(bad, sizeof bad, "bad.niff");
    FILE *fp = fopen(bad, "wb");
    if (fp) {
        fputs("not a niff file", fp);
        fclose(fp);
    }
    r = run_cli(ARGS("render", bad, "--json"));
    CHECK_EQ_INT(r.status, 1);
    CHECK(r.err.data && strchr(r.err.data, '\n') == r.err.data + r.err.size - 1);
    run_free(&r);
    r = run_cli(ARGS("render", arm, "--json", "--camera", "0"));
    CHECK_EQ_INT(r.status, 2);
    CHECK(r.err.data && strstr(r.err.data, "--camera 0, but it has no Cam"));
    run_free(&r);
    r = run_cli(ARGS("render", arm, "--json", "--shading", "weights=elbow"));
    CHECK_EQ_INT(r.status, 0);
    run_free(&r);
    r = run_cli(ARGS("render", arm, "--json", "--shading", "weights=knee"));
    CHECK_EQ_INT(r.status, 2);
    run_free(&r);
}

static void test_cli_png(void)
{
    NEED_CLI();
    if (!niff_render_png_available()) {
        char arm[512], out[512];
        tmp_path(arm, sizeof arm, "arm.niff");
        tmp_path(out, sizeof out, "no.png");
        run_result r = run_cli(ARGS("render", arm, "-o", out));
        CHECK_EQ_INT(r.status, 1);
        CHECK(r.err.data && strstr(r.err.data, "E1103"));
        run_free(&r);
        SKIP("this build writes no PNG (no libspng)");
    }
    char arm[512], out[512], pattern[512];
    tmp_path(arm, sizeof arm, "arm.niff");
    tmp_path(out, sizeof out, "arm.png");
    uint32_t w, h;
    run_result r = run_cli(ARGS("render", arm, "-o", out, "--size", "100x80"));
    CHECK_EQ_INT(r.status, 0);
    run_free(&r);
    png_size(out, &w, &h);
    CHECK_EQ_U32(w, 100);
    CHECK_EQ_U32(h, 80);
    /* a contact sheet: 3 x 2 cells of 40 x 30, a 16-pixel label under each */
    tmp_path(out, sizeof out, "sheet.png");
    r = run_cli(
        ARGS("render", arm, "-o", out, "--size", "40x30", "--frames", "0:10:2", "--sheet", "3x2"));
    CHECK_EQ_INT(r.status, 0);
    run_free(&r);
    png_size(out, &w, &h);
    CHECK_EQ_U32(w, 120);
    CHECK_EQ_U32(h, 92);
    /* one PNG per frame, named by its frame number */
    tmp_path(pattern, sizeof pattern, "f_%03d.png");
    r = run_cli(ARGS("render", arm, "-o", pattern, "--size", "20x10", "--frames", "3:7:2"));
    CHECK_EQ_INT(r.status, 0);
    run_free(&r);
    static const char *const names[3] = {"f_003.png", "f_005.png", "f_007.png"};
    for (int k = 0; k < 3; k++) {
        tmp_path(out, sizeof out, names[k]);
        png_size(out, &w, &h);
        CHECK_EQ_U32(w, 20);
        CHECK_EQ_U32(h, 10);
    }
    tmp_path(out, sizeof out, "f_004.png");
    CHECK(access(out, F_OK) != 0);
    r = run_cli(ARGS("render", arm, "-o", pattern, "--frames", "0:1", "--sheet", "2x1"));
    CHECK_EQ_INT(r.status, 2); /* a %d name is not a sheet */
    run_free(&r);
}

/* Every real file and example through the CLI: exit 0, something drawn. */
static void test_cli_files(void)
{
    NEED_CLI();
    char path[512];
    for (size_t i = 0; i < REAL_NUM + 1; i++) {
        if (i < REAL_NUM)
            snprintf(path, sizeof path, "%s/%s", REAL_DIR, real_files[i]);
        else
            snprintf(path, sizeof path, "%s/examples/cube_niff1.niff", NIFF_SOURCE_DIR);
        if (access(path, R_OK) != 0) SKIP_SHARED("a file of ../shared/real is absent");
        run_result r = run_cli(ARGS("render", path, "--json", "--size", "80x60"));
        CHECK_EQ_INT(r.status, 0);
        const char *p = r.out.data ? strstr(r.out.data, "\"pixels_drawn\":") : NULL;
        if (!p || atol(p + 15) <= 0) TEST_FAIL_("%s: nothing drawn", path);
        run_free(&r);
    }
}

int main(int argc, char **argv)
{
    if (argc == 2 && strcmp(argv[1], "--checksums") == 0) return print_checksums();
    if (make_tmpdir("niff_test_render") != 0) return 1;
    RUN(test_flat_triangle);
    RUN(test_default_light);
    RUN(test_depth_order);
    RUN(test_culling);
    RUN(test_texture_wrap);
    RUN(test_perspective_st);
    RUN(test_auto_camera);
    RUN(test_file_camera);
    RUN(test_files);
    RUN(test_cli_json);
    RUN(test_cli_png);
    RUN(test_cli_files);
    remove_tmpdir();
    return test_summary();
}
