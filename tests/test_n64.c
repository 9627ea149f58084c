/* The N64 limits of src/rules/n64.h: texel sizes, TMEM budgets and the
 * vertex-buffer batches (exact counts on lists worked out by hand). */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>

#include "import/n64_internal.h"
#include "niff/build.h"
#include "niff/check.h"
#include "niff/eval.h"
#include "niff/n64.h"
#include "niff/niff.h"
#include "rules/n64.h"
#include "test_util.h"
#include "util/arena.h"

#define ARM NIFF_SOURCE_DIR "/examples/arm.niff"

/* Triangle fan around vertex 0: (0, i, i + 1) for i = 1 .. n. */
static uint32_t *fan(uint32_t n)
{
    uint32_t *t = malloc(3 * sizeof *t * n);
    for (uint32_t i = 0; t && i < n; i++) {
        t[3 * i] = 0;
        t[3 * i + 1] = i + 1;
        t[3 * i + 2] = i + 2;
    }
    return t;
}

static void test_batches_small(void)
{
    niffi_n64_loads l;
    niffi_n64_batch b[4];
    CHECK_EQ_INT(niffi_n64_batches(NULL, 0, 32, b, NULL, &l), 0);
    CHECK_EQ_U32(l.batches, 0);
    CHECK_EQ_U64(l.vertices, 0);

    const uint32_t one[] = {0, 1, 2};
    CHECK_EQ_INT(niffi_n64_batches(one, 1, 32, b, NULL, &l), 0);
    CHECK_EQ_U32(l.batches, 1);
    CHECK_EQ_U64(l.vertices, 3);
    CHECK_EQ_U32(b[0].first_tri, 0);
    CHECK_EQ_U32(b[0].tri_num, 1);
    CHECK_EQ_U32(b[0].vtx_num, 3);

    /* two triangles on one edge: 4 vertices fit 4 entries, not 3 */
    const uint32_t quad[] = {0, 1, 2, 2, 1, 3};
    uint32_t vtx[6];
    CHECK_EQ_INT(niffi_n64_batches(quad, 2, 4, b, vtx, &l), 0);
    CHECK_EQ_U32(l.batches, 1);
    CHECK_EQ_U64(l.vertices, 4);
    const uint32_t want4[] = {0, 1, 2, 3};
    CHECK_MEM(vtx, want4, sizeof want4);
    CHECK_EQ_INT(niffi_n64_batches(quad, 2, 3, b, vtx, &l), 0);
    CHECK_EQ_U32(l.batches, 2);
    CHECK_EQ_U64(l.vertices, 6);
    CHECK_EQ_U32(b[1].first_tri, 1);
    CHECK_EQ_U32(b[1].tri_num, 1);
    CHECK_EQ_U32(b[1].vtx_num, 3);
    const uint32_t want3[] = {0, 1, 2, 2, 1, 3};
    CHECK_MEM(vtx, want3, sizeof want3);

    /* a degenerate triangle's repeated index is one entry */
    const uint32_t degen[] = {5, 5, 7, 7, 5, 9};
    CHECK_EQ_INT(niffi_n64_batches(degen, 2, 3, b, vtx, &l), 0);
    CHECK_EQ_U32(l.batches, 1);
    CHECK_EQ_U64(l.vertices, 3);
    const uint32_t wantd[] = {5, 7, 9};
    CHECK_MEM(vtx, wantd, sizeof wantd);
}

/* 40 triangles of a fan, 42 vertices: the first batch takes 30 triangles
 * (vertices 0..31 fill 32 entries), the 31st needs vertex 32 and starts a
 * batch of 0, 31, 32 .. 41 (12 vertices, 10 triangles). */
static void test_batches_fan(void)
{
    uint32_t *t = fan(40);
    niffi_n64_batch *b = malloc(40 * sizeof *b);
    uint32_t *vtx = malloc(120 * sizeof *vtx);
    if (!t || !b || !vtx) {
        TEST_FAIL_("out of memory");
        goto done;
    }
    niffi_n64_loads l;
    CHECK_EQ_INT(niffi_n64_batches(t, 40, 32, b, vtx, &l), 0);
    CHECK_EQ_U32(l.batches, 2);
    CHECK_EQ_U64(l.vertices, 44);
    CHECK_EQ_U32(b[0].first_tri, 0);
    CHECK_EQ_U32(b[0].tri_num, 30);
    CHECK_EQ_U32(b[0].vtx_num, 32);
    CHECK_EQ_U32(b[1].first_tri, 30);
    CHECK_EQ_U32(b[1].tri_num, 10);
    CHECK_EQ_U32(b[1].vtx_num, 12);
    for (uint32_t i = 0; i < 32; i++) CHECK_EQ_U32(vtx[i], i);
    CHECK_EQ_U32(vtx[32], 0);
    for (uint32_t i = 1; i < 12; i++) CHECK_EQ_U32(vtx[32 + i], 30 + i);

    /* the same without outputs gives the same counts */
    niffi_n64_loads m;
    CHECK_EQ_INT(niffi_n64_batches(t, 40, 32, NULL, NULL, &m), 0);
    CHECK_EQ_U32(m.batches, 2);
    CHECK_EQ_U64(m.vertices, 44);

    /* 3 entries: one batch per triangle; 64 entries: all in one */
    CHECK_EQ_INT(niffi_n64_batches(t, 40, 3, NULL, NULL, &m), 0);
    CHECK_EQ_U32(m.batches, 40);
    CHECK_EQ_U64(m.vertices, 120);
    CHECK_EQ_INT(niffi_n64_batches(t, 40, 64, NULL, NULL, &m), 0);
    CHECK_EQ_U32(m.batches, 1);
    CHECK_EQ_U64(m.vertices, 42);
done:
    free(t);
    free(b);
    free(vtx);
}

static void test_batches_bad_cache(void)
{
    const uint32_t one[] = {0, 1, 2};
    niffi_n64_loads l = {7, 7};
    CHECK_EQ_INT(niffi_n64_batches(one, 1, 2, NULL, NULL, &l), -1);
    CHECK_EQ_U32(l.batches, 0);
    CHECK_EQ_U64(l.vertices, 0);
    CHECK_EQ_INT(niffi_n64_batches(one, 1, NIFFI_N64_VTX_CACHE_MAX + 1, NULL, NULL, &l), -1);
    CHECK_EQ_INT(niffi_n64_batches(one, 1, NIFFI_N64_VTX_CACHE_MAX, NULL, NULL, &l), 0);
    CHECK_EQ_U32(l.batches, 1);
}

static void test_vtx_commands(void)
{
    CHECK_EQ_U32(niffi_n64_vtx_commands(0, 0), 0);
    CHECK_EQ_U32(niffi_n64_vtx_commands(32, 0), 1);
    CHECK_EQ_U32(niffi_n64_vtx_commands(33, 32), 2);
    CHECK_EQ_U32(niffi_n64_vtx_commands(80, 0), 3);
    CHECK_EQ_U32(niffi_n64_vtx_commands(80, 80), 1);
}

static void test_texels(void)
{
    const uint32_t rgba16 = NIFFI_TEX_FORM_RGBA | NIFFI_TEX_DEPTH_16;
    const uint32_t ci4 = NIFFI_TEX_FORM_CI | NIFFI_TEX_DEPTH_4;
    CHECK_EQ_U32(niffi_n64_texel_bits(rgba16), 16);
    CHECK_EQ_U32(niffi_n64_texel_bits(NIFFI_TEX_FORM_RGBA | NIFFI_TEX_DEPTH_32), 32);
    CHECK_EQ_U32(niffi_n64_texel_bits(NIFFI_TEX_FORM_I | NIFFI_TEX_DEPTH_8), 8);
    CHECK_EQ_U32(niffi_n64_texel_bits(ci4), 4);
    CHECK_EQ_U32(niffi_n64_texel_bits(0x300u), 0);
    CHECK_EQ_U64(niffi_n64_texel_bytes(rgba16, 32, 32), 2048);
    CHECK_EQ_U64(niffi_n64_texel_bytes(rgba16, 64, 32), 4096);
    CHECK_EQ_U64(niffi_n64_texel_bytes(rgba16, 211, 211), 89042);
    CHECK_EQ_U64(niffi_n64_texel_bytes(ci4, 64, 64), 2048);
    CHECK_EQ_U64(niffi_n64_texel_bytes(ci4, 3, 3), 5);
    CHECK_EQ_U64(niffi_n64_texel_bytes(rgba16, 65535, 65535), 8589672450ull);
    CHECK_EQ_U32(niffi_n64_tmem_budget(rgba16, 0), 4096);
    CHECK_EQ_U32(niffi_n64_tmem_budget(rgba16, 1), 2048);
    CHECK_EQ_U32(niffi_n64_tmem_budget(ci4, 0), 2048);
    CHECK(niffi_n64_pow2(1) && niffi_n64_pow2(64) && niffi_n64_pow2(0x80000000u));
    CHECK(!niffi_n64_pow2(0) && !niffi_n64_pow2(30) && !niffi_n64_pow2(211));
}

/* ---- check --target n64 on built files ------------------------------------------ */

/* A quad (two triangles) at the given corners, with a texture of w x h
 * texels of `colours` colours when w is not 0. */
typedef struct quad_spec {
    niff_vtx v[4];
    uint32_t w, h, tex_type, wrap_s, wrap_t, colours;
} quad_spec;

static niff_file *quad(const quad_spec *q)
{
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    if (!f) return NULL;
    niff_st st[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    niff_groups g = {NIFF_NONE, NIFF_NONE, NIFF_NONE, NIFF_NONE, NIFF_NONE, NIFF_NONE};
    uint32_t name = niff_add_name(f, "quad", &err);
    g.vtx_group_index = niff_add_vtx_group(f, name, q->v, 4, &err);
    g.st_group_index = q->w ? niff_add_st_group(f, st, 4, &err) : NIFF_NONE;
    uint32_t tg = niff_add_tri_group(f, name, &g, &err);
    niff_tri t = {0};
    t.tri_nv_index = t.tri_color_index = NIFF_NONE;
    t.vtx_nv_index0 = t.vtx_nv_index1 = t.vtx_nv_index2 = NIFF_NONE;
    t.vtx_color_index0 = t.vtx_color_index1 = t.vtx_color_index2 = NIFF_NONE;
    const uint32_t corner[2][3] = {{0, 1, 2}, {0, 2, 3}};
    for (int k = 0; k < 2; k++) {
        t.vtx_index0 = t.st_index0 = corner[k][0];
        t.vtx_index1 = t.st_index1 = corner[k][1];
        t.vtx_index2 = t.st_index2 = corner[k][2];
        if (!q->w) t.st_index0 = t.st_index1 = t.st_index2 = NIFF_NONE;
        niff_add_tri(f, tg, &t, &err);
    }
    uint32_t mat = niff_add_mat(f, name, NULL, &err);
    if (q->w) {
        uint8_t *rgba = malloc(4 * (size_t)q->w * q->h);
        if (!rgba) {
            niff_free(f);
            return NULL;
        }
        for (uint32_t i = 0; i < q->w * q->h; i++) {
            uint32_t c = q->colours ? i % q->colours : 0;
            rgba[4 * i] = (uint8_t)c;
            rgba[4 * i + 1] = (uint8_t)(c >> 8);
            rgba[4 * i + 2] = 0;
            rgba[4 * i + 3] = 255;
        }
        uint32_t img = niff_add_tex_img(f, rgba, q->w, q->h, &err);
        free(rgba);
        uint32_t tex =
            niff_add_tex(f, name, img, q->w, q->h, q->tex_type, q->wrap_s, q->wrap_t, &err);
        niff_add_mat_tex(f, mat, tex, &err);
    }
    uint32_t obj = niff_add_obj(f, name, NIFF_NONE, NULL, &err);
    if (niff_add_shape(f, name, obj, NIFF_TAG_TRI_GROUP, tg, mat, &err) == NIFF_NONE) {
        TEST_FAIL_("build: %s", err.message);
        niff_free(f);
        return NULL;
    }
    return f;
}

static const quad_spec unit = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, 0, 0, 0, 0, 0, 0};
#define RGBA16 (NIFFI_TEX_FORM_RGBA | NIFFI_TEX_DEPTH_16)
#define CLAMP  (NIFF_TEX_CLAMP_S), (NIFF_TEX_CLAMP_T)

/* Checks f at the target; returns the result (free it). */
static niff_check_result check_n64(const niff_file *f, float scale, uint32_t budget)
{
    niff_check_opts o = {0};
    o.target = NIFF_TARGET_N64;
    o.n64.scale = scale;
    o.n64.budget_percent = budget;
    niff_check_result r;
    niff_check(f, &o, &r);
    return r;
}

static uint32_t count(const niff_check_result *r, niff_code code)
{
    uint32_t n = 0;
    for (uint32_t i = 0; i < r->diag_num; i++) n += r->diag[i].code == code;
    return n;
}

static const niff_error *find(const niff_check_result *r, niff_code code)
{
    for (uint32_t i = 0; i < r->diag_num; i++)
        if (r->diag[i].code == code) return &r->diag[i];
    return NULL;
}

/* No 08xx diagnostic on a small clamped quad; the figures are exact. */
static void test_clean_quad(void)
{
    quad_spec q = unit;
    q.w = q.h = 32;
    q.tex_type = RGBA16;
    q.wrap_s = NIFF_TEX_CLAMP_S;
    q.wrap_t = NIFF_TEX_CLAMP_T;
    niff_file *f = quad(&q);
    if (!f) return;
    niff_check_result r = check_n64(f, 0, 0);
    CHECK_EQ_U32(r.error_num, 0);
    CHECK_EQ_U32(r.warning_num, 0);
    niff_diag_list_free(&r);
    niff_n64_budget b;
    CHECK_EQ_INT(niff_n64_budget_of(f, NULL, NULL, &b, NULL), 0);
    CHECK_NEAR(b.scale, 20, 0);
    CHECK_EQ_U32(b.cache, 32);
    CHECK_NEAR(b.extent, 1, 0);
    CHECK_NEAR(b.scale_max, 32767, 0);
    CHECK_NEAR(b.finest, 1, 0);
    CHECK_NEAR(b.scale_min, 1, 0);
    CHECK_EQ_U32(b.mesh_num, 1);
    CHECK_EQ_U32(b.mesh[0].triangles, 2);
    CHECK_EQ_U32(b.mesh[0].vertices, 4);
    CHECK_EQ_U32(b.mesh[0].loads, 1);
    CHECK_EQ_U64(b.vertices_loaded, 4);
    CHECK_EQ_U64(b.vtx_bytes, 64);
    CHECK_EQ_U64(b.dl_commands, 4); /* one gsSPVertex, two triangles, the end */
    CHECK_EQ_U64(b.dl_bytes, 32);
    CHECK_EQ_U64(b.texture_bytes, 2048);
    CHECK_EQ_U64(b.bytes, 64 + 32 + 2048);
    niff_n64_budget_free(&b);
    niff_n64_opts bad = {0};
    bad.cache = 2;
    niff_error err;
    CHECK_EQ_INT(niff_n64_budget_of(f, &bad, NULL, &b, &err), -1);
    CHECK_EQ_INT(err.code, NIFF_E_INVALID_ARGUMENT);
    niff_free(f);
}

/* x = 2000 at scale 20 (limit 1638.35): W0801 on the coordinate, with the
 * scales that fit; at scale 10 (limit 3276.7) none. */
static void test_s16_range(void)
{
    quad_spec q = unit;
    q.v[1].x_coordinate = 2000;
    q.v[2].x_coordinate = 2000;
    niff_file *f = quad(&q);
    if (!f) return;
    niff_check_result r = check_n64(f, 0, 0);
    CHECK_EQ_U32(r.error_num, 0);
    CHECK_EQ_U32(count(&r, NIFF_E_N64_S16_RANGE), 1);
    const niff_error *d = find(&r, NIFF_E_N64_S16_RANGE);
    if (d) {
        CHECK_STR(d->path, "VtxList.vtx_group[0].vtx[1].x_coordinate");
        CHECK_STR(d->message, "2000 is beyond +-1638.35 (s16 at scale 20); 2 coordinates of "
                              "this group are; scales 1 to 16.3835 fit the model above its "
                              "detail 1");
    }
    niff_diag_list_free(&r);
    r = check_n64(f, 10, 0);
    CHECK_EQ_U32(count(&r, NIFF_E_N64_S16_RANGE), 0);
    niff_diag_list_free(&r);
    niff_free(f);
}

/* Corners 0.01 apart: at 1/20 all four become (0, 0, 0); at scale 200 they
 * stay apart (0, 2, 2, 0 units). */
static void test_merge(void)
{
    quad_spec q = {{{0, 0, 0}, {0.01f, 0, 0}, {0.01f, 0.01f, 0}, {0, 0.01f, 0}}, 0, 0, 0, 0, 0, 0};
    niff_file *f = quad(&q);
    if (!f) return;
    niff_check_result r = check_n64(f, 0, 0);
    CHECK_EQ_U32(count(&r, NIFF_E_N64_MERGE), 1);
    const niff_error *d = find(&r, NIFF_E_N64_MERGE);
    if (d) {
        CHECK_STR(d->path, "VtxList.vtx_group[0].vtx[0].x_coordinate");
        CHECK_STR(d->message, "4 of 4 vertices fall on another distinct one at 1/20 = 0.05 "
                              "(vtx[0] and vtx[3], 0.01 apart, both become s16 (0, 0, "
                              "0)); a larger scale keeps them apart");
    }
    niff_diag_list_free(&r);
    r = check_n64(f, 200, 0);
    CHECK_EQ_U32(count(&r, NIFF_E_N64_MERGE), 0);
    CHECK_EQ_U32(r.warning_num, 0);
    niff_diag_list_free(&r);
    niff_free(f);
}

static void test_textures(void)
{
    quad_spec q = unit;
    q.w = q.h = 128; /* 32768 bytes at 16 bits */
    q.tex_type = RGBA16;
    q.wrap_s = NIFF_TEX_CLAMP_S;
    q.wrap_t = NIFF_TEX_CLAMP_T;
    niff_file *f = quad(&q);
    niff_check_result r = check_n64(f, 0, 0);
    CHECK_EQ_U32(r.warning_num, 1);
    const niff_error *d = find(&r, NIFF_E_N64_TMEM);
    if (d) {
        CHECK_STR(d->path, "TexList.tex[0].tex_type");
        CHECK_STR(d->message, "128x128 texels at 16 bits need 32768 bytes of TMEM, more than "
                              "4096; 32x64 fits (niff2nvf splits the texture per triangle "
                              "otherwise)");
    } else {
        TEST_FAIL_("no W0803");
    }
    niff_diag_list_free(&r);
    /* 1% of RDRAM is 41943 bytes: 32768 + Vtx and display list fit, so W0809 only at 1% of a
       256x128 */
    r = check_n64(f, 0, 1);
    CHECK_EQ_U32(count(&r, NIFF_E_N64_RDRAM), 0);
    niff_diag_list_free(&r);
    niff_free(f);

    q.w = 256;
    f = quad(&q);
    r = check_n64(f, 0, 1);
    CHECK_EQ_U32(count(&r, NIFF_E_N64_RDRAM), 1);
    d = find(&r, NIFF_E_N64_RDRAM);
    if (d)
        CHECK_STR(d->message, "65632 bytes (Vtx 64, display lists 32, textures 65536) are more "
                              "than 1% of the N64's 4 MB RDRAM, which also holds code, frame "
                              "buffers and the z-buffer");
    niff_diag_list_free(&r);
    niff_free(f);

    /* wrapped 30x30: W0804 on tex_wrap_s; clamped in S only: on tex_wrap_t */
    q.w = q.h = 30;
    q.wrap_s = q.wrap_t = 0;
    f = quad(&q);
    r = check_n64(f, 0, 0);
    CHECK_EQ_U32(r.warning_num, 1);
    d = find(&r, NIFF_E_N64_TEX_POW2);
    if (d) CHECK_STR(d->path, "TexList.tex[0].tex_wrap_s");
    niff_diag_list_free(&r);
    niff_free(f);
    q.wrap_s = NIFF_TEX_CLAMP_S;
    q.wrap_t = NIFF_TEX_MIRROR_T;
    f = quad(&q);
    r = check_n64(f, 0, 0);
    d = find(&r, NIFF_E_N64_TEX_POW2);
    if (d) CHECK_STR(d->path, "TexList.tex[0].tex_wrap_t");
    CHECK(d != NULL);
    niff_diag_list_free(&r);
    niff_free(f);

    /* YUV: the one error */
    q.w = q.h = 32;
    q.wrap_s = NIFF_TEX_CLAMP_S;
    q.wrap_t = NIFF_TEX_CLAMP_T;
    q.tex_type = NIFFI_TEX_FORM_YUV | NIFFI_TEX_DEPTH_16;
    f = quad(&q);
    r = check_n64(f, 0, 0);
    CHECK_EQ_U32(r.error_num, 1);
    CHECK_EQ_U32(count(&r, NIFF_E_N64_YUV), 1);
    niff_diag_list_free(&r);
    niff_free(f);

    /* CI4 with 16 colours is fine, with 17 W0806 */
    q.tex_type = NIFFI_TEX_FORM_CI | NIFFI_TEX_DEPTH_4;
    q.colours = 16;
    f = quad(&q);
    r = check_n64(f, 0, 0);
    CHECK_EQ_U32(r.warning_num, 0);
    niff_diag_list_free(&r);
    niff_free(f);
    q.colours = 17;
    f = quad(&q);
    r = check_n64(f, 0, 0);
    CHECK_EQ_U32(r.warning_num, 1);
    d = find(&r, NIFF_E_N64_PALETTE_COLORS);
    if (d)
        CHECK_STR(d->message, "TexImg 0 has 17 colours, more than the 16 entries of a CI4 "
                              "palette: niff2nvf reduces them to similar colours (and stops "
                              "with -noreduct)");
    else
        TEST_FAIL_("no W0806");
    niff_diag_list_free(&r);
    niff_free(f);
}

/* The arm with one external name: W0807 on ExternalNameList. */
static void test_external(void)
{
    niff_error err;
    niff_file *f = niff_read_file(ARM, NULL, &err);
    if (!f) {
        TEST_FAIL_("%s: %s", ARM, err.message);
        return;
    }
    niff_check_result r = check_n64(f, 0, 0);
    CHECK_EQ_U32(r.error_num + r.warning_num, 0);
    niff_diag_list_free(&r);
    niff_external_name_list *l = &f->external_name_list;
    /* from the model's arena, which niff_free releases */
    l->external_name = niffi_alloc(f, sizeof *l->external_name);
    if (!l->external_name) return;
    l->external_name[0].external_name = niffi_strdup(f, "lib.nif");
    l->external_name_num = 1;
    r = check_n64(f, 0, 0);
    CHECK_EQ_U32(count(&r, NIFF_E_N64_EXTERNAL), 1);
    const niff_error *d = find(&r, NIFF_E_N64_EXTERNAL);
    if (d) CHECK_STR(d->path, "ExternalNameList");
    niff_diag_list_free(&r);
    niff_free(f);
}

/* The arm with a 128x64 CI8 CiImg (8192 bytes, past the 2048 beside a
 * palette): W0803 on the CiImg with the size that fits. */
static void test_ci_img(void)
{
    niff_error err;
    niff_file *f = niff_read_file(ARM, NULL, &err);
    if (!f) {
        TEST_FAIL_("%s: %s", ARM, err.message);
        return;
    }
    niff_ci_img_list *l = &f->ci_img_list;
    l->ci_img = niffi_alloc(f, sizeof *l->ci_img);
    uint32_t *px = niffi_alloc(f, 128 * 64 / 4);
    if (!l->ci_img || !px) return;
    l->ci_img_num = 1;
    l->ci_img[0].ci_img_name_index = 0;
    l->ci_img[0].ci_img_width = 128;
    l->ci_img[0].ci_img_height = 64;
    l->ci_img[0].ci_img_pixel_depth = 8;
    l->ci_img[0].pixel_index_array = px;
    l->ci_img[0].pixel_index_array_num = 128 * 64 / 4;
    niff_check_result r = check_n64(f, 0, 0);
    CHECK_EQ_U32(count(&r, NIFF_E_N64_TMEM), 1);
    const niff_error *d = find(&r, NIFF_E_N64_TMEM);
    if (d) {
        CHECK_STR(d->path, "CiImgList.ci_img[0].ci_img_width");
        CHECK_STR(d->message, "128x64 texels at 8 bits need 8192 bytes of TMEM, more than 2048 "
                              "(the palette takes half); 32x64 fits");
    }
    niff_diag_list_free(&r);
    niff_n64_budget b;
    CHECK_EQ_INT(niff_n64_budget_of(f, NULL, NULL, &b, NULL), 0);
    CHECK_EQ_U64(b.texture_bytes, 8192);
    niff_n64_budget_free(&b);
    niff_free(f);
}

/* The arm with a Light of ambient 0 and no DirLight: W0808; with ambient
 * 0.2 none. */
static void test_dark_light(void)
{
    niff_error err;
    niff_file *f = niff_read_file(ARM, NULL, &err);
    if (!f) {
        TEST_FAIL_("%s: %s", ARM, err.message);
        return;
    }
    niff_light_list *l = &f->light_list;
    l->light = niffi_alloc(f, sizeof *l->light);
    if (!l->light) return;
    l->light_num = 1;
    l->light[0].light_name_index = 0;
    niff_check_result r = check_n64(f, 0, 0);
    CHECK_EQ_U32(r.error_num, 0);
    CHECK_EQ_U32(count(&r, NIFF_E_N64_DARK_LIGHT), 1);
    const niff_error *d = find(&r, NIFF_E_N64_DARK_LIGHT);
    if (d) {
        CHECK_STR(d->path, "LightList.light[0].ambient_r");
        CHECK_STR(d->message, "ambient 0, 0, 0 and no DirLight: niff2nvf drops this light (what "
                              "it lit would be black)");
    }
    niff_diag_list_free(&r);
    l->light[0].ambient_g = 0.2f;
    r = check_n64(f, 0, 0);
    CHECK_EQ_U32(count(&r, NIFF_E_N64_DARK_LIGHT), 0);
    niff_diag_list_free(&r);
    niff_free(f);
}

/* ---- the real files: none gets an error; their 08xx warnings, pinned ----------- */

#define REAL NIFF_SHARED_DIR "/real/"
static const struct {
    const char *name;
    const char *warn; /* the 08xx warnings "CODE path; ..." */
} real_n64[] = {
    {"LMS-lod.niff", ""},  {"bathroom.niff", "W0806 TexList.tex[4].tex_type; "},
    {"cube.niff", ""},     {"env_animal.niff", ""},
    {"kirikobu.niff", ""}, {"pump.nif", ""},
    {"xy_bgm.niff", ""},   {"yellow-cube.niff", ""},
};

static void test_real_files(void)
{
    for (size_t k = 0; k < sizeof real_n64 / sizeof real_n64[0]; k++) {
        char path[512];
        snprintf(path, sizeof path, "%s%s", REAL, real_n64[k].name);
        size_t size;
        void *data = read_file(path, &size);
        if (!data) SKIP_SHARED("a file of ../shared/real is absent");
        niff_check_opts o = {0};
        o.target = NIFF_TARGET_N64;
        niff_check_result r;
        niff_check_memory(data, size, &o, &r);
        free(data);
        CHECK_EQ_U32(r.error_num, 0);
        char got[512] = "";
        for (uint32_t i = 0; i < r.diag_num; i++) {
            const niff_error *d = &r.diag[i];
            if (d->code < 800 || d->code >= 900) continue;
            char code[8];
            size_t len = strlen(got);
            snprintf(got + len, sizeof got - len, "%s %s; ", niff_code_name(d->code, code),
                     d->path);
        }
        if (strcmp(got, real_n64[k].warn) != 0)
            TEST_FAIL_("%s: got \"%s\", want \"%s\"", real_n64[k].name, got, real_n64[k].warn);
        niff_diag_list_free(&r);
        /* fitted, each checks with no error and no N64 diagnostic */
        niff_error err;
        niff_file *f = niff_read_file(path, NULL, &err);
        if (!f) {
            TEST_FAIL_("%s: %s", real_n64[k].name, err.message);
            continue;
        }
        CHECK_EQ_INT(niff_n64_fit(f, NULL, NULL, &err), 0);
        niff_check(f, &o, &r);
        CHECK_EQ_U32(r.error_num, 0);
        uint32_t n64 = 0;
        for (uint32_t i = 0; i < r.diag_num; i++)
            n64 += r.diag[i].code >= 800 && r.diag[i].code < 900;
        if (n64) TEST_FAIL_("%s fitted: %u N64 diagnostics", real_n64[k].name, n64);
        niff_diag_list_free(&r);
        niff_free(f);
    }
}

/* niff check --json --target n64:cache=16: the figures of the real cube. */
static void test_cli_json(void)
{
    NEED_CLI();
    const char *cube = REAL "cube.niff";
    FILE *fp = fopen(cube, "rb");
    if (!fp) SKIP_SHARED("../shared/real/cube.niff is absent");
    fclose(fp);
    run_result r = run_cli(ARGS("check", "--json", "--target", "n64:cache=16", cube));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.out.data &&
          strstr(r.out.data,
                 "\"n64\":{\"scale\":20.0,\"cache\":16,\"extent\":10.0,\"scale_max\":3276.7,"
                 "\"finest\":20.0,\"scale_min\":0.05,\"outside\":0,\"merged\":0,\"loads\":3,"
                 "\"vertices_loaded\":36,\"vtx_bytes\":576,\"dl_commands\":16,\"dl_bytes\":128,"
                 "\"texture_bytes\":2048,\"bytes\":2752,\"rdram_bytes\":4194304,\"meshes\":[{"
                 "\"kind\":\"TriGroup\",\"index\":0,\"triangles\":12,\"vertices\":36,"
                 "\"loads\":3,\"vertices_loaded\":36}]}}\n"));
    run_free(&r);
    r = run_cli(ARGS("check", "--target", "n64:cache=2", cube));
    CHECK_EQ_INT(r.status, 2);
    CHECK(r.err.data && strstr(r.err.data, "cache wants a count of vertex buffer entries"));
    run_free(&r);
    r = run_cli(ARGS("check", "--target", "gc", cube));
    CHECK_EQ_INT(r.status, 2);
    run_free(&r);
}

/* ---- niff_n64_fit -------------------------------------------------------------- */

/* Posed with the elbow bent 90 degrees: every world translation and every
 * deformed envelope vertex of the fitted arm is the source's times the
 * model scale, the rotations unchanged. */
static void pose_both(const niff_file *f, niff_pose **pose, niff_compiled_envelope **env,
                      float **out)
{
    niff_error err;
    *pose = niff_pose_create(f, NULL, &err);
    *env = niff_envelope_compile(f, 0, NULL, &err);
    *out = NULL;
    if (!*pose || !*env) return;
    const float bend[3] = {0, 0, 1.5707964f};
    niff_pose_set_rotate(*pose, 1, bend);
    niff_pose_update(*pose);
    *out = malloc(niff_envelope_output_floats(*env) * sizeof **out);
    if (*out) niff_envelope_evaluate(*env, (*pose)->world, *out);
}

static void test_fit_keeps_pose(void)
{
    niff_error err;
    niff_file *a = niff_read_file(ARM, NULL, &err), *b = niff_read_file(ARM, NULL, &err);
    if (!a || !b) {
        TEST_FAIL_("%s: %s", ARM, err.message);
        niff_free(a);
        niff_free(b);
        return;
    }
    niff_n64_fit_report r;
    CHECK_EQ_INT(niff_n64_fit(b, NULL, &r, &err), 0);
    /* the arm's VtxGroups (in joint space) reach 2.5: 32767 / 20 / 2.5 = 655.34, a
       millionth under */
    CHECK_NEAR(r.extent, 2.5, 0);
    CHECK_NEAR(r.model_scale, 32767.0 / 20 / 2.5 * (1 - 1e-6), 1e-9);
    CHECK_EQ_INT(r.scale_chosen, 1);
    CHECK_NEAR(r.new_extent, 1638.35, 0.01);
    CHECK_NEAR(r.quantum, 0.05, 1e-12);
    CHECK_EQ_U64(r.merged, 0);
    CHECK(r.new_loads <= r.loads);
    CHECK_EQ_U32(r.tex_num, 0);
    niff_check_result cr = check_n64(b, 0, 0);
    CHECK_EQ_U32(cr.error_num, 0);
    CHECK_EQ_U32(cr.warning_num, 0);
    niff_diag_list_free(&cr);

    niff_pose *pa, *pb;
    niff_compiled_envelope *ea, *eb;
    float *oa, *ob;
    pose_both(a, &pa, &ea, &oa);
    pose_both(b, &pb, &eb, &ob);
    double k = r.model_scale;
    if (oa && ob) {
        for (uint32_t n = 0; n < pa->node_num; n++)
            for (int i = 0; i < 3; i++) {
                for (int j = 0; j < 3; j++)
                    CHECK_NEAR(pb->world[n].m[i][j], pa->world[n].m[i][j], 1e-6);
                CHECK_NEAR(pb->world[n].m[i][3], k * pa->world[n].m[i][3], 1e-3);
            }
        uint32_t checked = 0;
        for (uint32_t p = 0; p < ea->part_num; p++) {
            const niff_eval_part *q = &ea->part[p];
            for (uint32_t v = 0; v < q->vtx_num; v++, checked++) {
                CHECK_NEAR(ob[q->x + v], k * oa[q->x + v], 2e-3);
                CHECK_NEAR(ob[q->y + v], k * oa[q->y + v], 2e-3);
                CHECK_NEAR(ob[q->z + v], k * oa[q->z + v], 2e-3);
            }
        }
        CHECK(checked >= 28);
    } else {
        TEST_FAIL_("pose failed");
    }
    free(oa);
    free(ob);
    niff_envelope_free(ea);
    niff_envelope_free(eb);
    niff_pose_free(pa);
    niff_pose_free(pb);

    /* as given: --scale 2 doubles it */
    niff_n64_fit_opts o = {0};
    o.model_scale = 2;
    niff_free(b);
    b = niff_read_file(ARM, NULL, &err);
    CHECK_EQ_INT(niff_n64_fit(b, &o, &r, &err), 0);
    CHECK_NEAR(r.model_scale, 2, 0);
    CHECK_EQ_INT(r.scale_chosen, 0);
    CHECK_NEAR(r.new_extent, 5, 0);
    o.model_scale = -1;
    CHECK_EQ_INT(niff_n64_fit(b, &o, &r, &err), -1);
    CHECK_EQ_INT(err.code, NIFF_E_INVALID_ARGUMENT);
    niff_free(a);
    niff_free(b);
}

/* A 128x128 texture (32768 bytes at RGBA16) becomes 32x64 RGBA16 (4096),
 * 32x64 CI8 (2048) or 64x64 CI4 (2048) as asked; auto takes the one closest
 * to the source; each result checks with no N64 diagnostic. */
static void test_fit_textures(void)
{
    static const struct {
        uint32_t format, w, h, tex_type;
        uint64_t bytes;
    } want[] = {
        {NIFF_N64_TEX_RGBA16, 32, 64, 0x205, 4096},
        {NIFF_N64_TEX_CI8, 32, 64, 0x102, 2048},
        {NIFF_N64_TEX_CI4, 64, 64, 0x002, 2048},
    };
    quad_spec q = unit;
    q.w = q.h = 128;
    q.tex_type = RGBA16;
    q.colours = 8; /* 8 colours in stripes: CI4 keeps them exactly at 64x64 */
    for (size_t i = 0; i < 4; i++) {
        niff_file *f = quad(&q);
        if (!f) return;
        niff_n64_fit_opts o = {0};
        o.texture_format = i < 3 ? want[i].format : NIFF_N64_TEX_AUTO;
        niff_n64_fit_report r;
        niff_error err;
        CHECK_EQ_INT(niff_n64_fit(f, &o, &r, &err), 0);
        CHECK_EQ_U32(r.tex_num, 1);
        size_t w = i < 3 ? i : 2; /* auto: CI4 */
        CHECK_EQ_U32(r.tex[0].width, 128);
        CHECK_EQ_U32(r.tex[0].height, 128);
        CHECK_EQ_U64(r.tex[0].bytes, 32768);
        CHECK_EQ_U32(r.tex[0].new_width, want[w].w);
        CHECK_EQ_U32(r.tex[0].new_height, want[w].h);
        CHECK_EQ_U32(r.tex[0].new_tex_type, want[w].tex_type);
        CHECK_EQ_U64(r.tex[0].new_bytes, want[w].bytes);
        CHECK_EQ_U32(f->tex_list.tex[0].tex_type, want[w].tex_type);
        CHECK_EQ_U32(f->tex_list.tex[0].tex_data_area.tex_img_width, want[w].w);
        CHECK_EQ_U32(f->tex_img_list.tex_img[0].tex_img_data.size, 4 * want[w].w * want[w].h);
        if (w != 0) CHECK(r.tex[0].colours <= (w == 1 ? 256u : 16u));
        niff_check_result cr = check_n64(f, 0, 0);
        CHECK_EQ_U32(cr.error_num, 0);
        CHECK_EQ_U32(cr.warning_num, 0);
        niff_diag_list_free(&cr);
        niff_free(f);
    }
}

/* The built-in order on a strip of 2 x 40 quads whose triangles come
 * column-wise interleaved badly (every other quad first): 80 triangles,
 * 82 vertices. */
static void test_greedy_order(void)
{
    enum { Q = 40, T = 2 * Q };
    uint32_t tri[3 * T], order[T], sorted[3 * T];
    /* quad i: vertices 2i, 2i+1, 2i+2, 2i+3; even quads first, then odd */
    uint32_t k = 0;
    for (int pass = 0; pass < 2; pass++)
        for (uint32_t i = (uint32_t)pass; i < Q; i += 2) {
            const uint32_t t[6] = {2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 2, 2 * i + 1, 2 * i + 3};
            memcpy(tri + 6 * k, t, sizeof t);
            k++;
        }
    niffi_n64_loads before, after;
    niffi_n64_batches(tri, T, 32, NULL, NULL, &before);
    /* the even quads share no vertex: 8, 8 and 4 of them fill 32, 32 and 16 entries, the
       last batch then takes odd quads 1-7, and 9-23, 25-39 fill two more */
    CHECK_EQ_U32(before.batches, 5);
    CHECK_EQ_U64(before.vertices, 160);
    niff_allocator a = {0};
    CHECK_EQ_INT(niffi_n64_greedy_order(&a, tri, T, 2 * Q + 2, 32, order), 0);
    for (uint32_t t = 0; t < T; t++) memcpy(sorted + 3 * t, tri + 3 * order[t], 12);
    niffi_n64_batches(sorted, T, 32, NULL, NULL, &after);
    /* along the strip: 32 vertices take 15 quads, then 15 more (2 shared), then 10 */
    CHECK_EQ_U32(after.batches, 3);
    CHECK_EQ_U64(after.vertices, 86);
}

/* ---- niff import --target n64 on assimp-testmodels ------------------------------- */

#define MODELS "/usr/share/assimp/models/"

/* Imports `model` with --target n64 into the scratch directory, then checks
 * the result at the target; returns both outputs (free them). */
static int import_n64(const char *model, const char *out, run_result *imp, run_result *chk)
{
    memset(imp, 0, sizeof *imp);
    memset(chk, 0, sizeof *chk);
#ifndef NIFF_TEST_HAVE_ASSIMP
    (void)model;
    (void)out;
    return 0;
#else
    FILE *fp = fopen(model, "rb");
    if (!fp) return 0;
    fclose(fp);
    char path[512];
    tmp_path(path, sizeof path, out);
    *imp = run_cli(ARGS("import", model, "-o", path, "--target", "n64"));
    *chk = run_cli(ARGS("check", "--target", "n64", path));
    return 1;
#endif
}

static int has(const run_result *r, const char *text)
{
    return r->err.data && strstr(r->err.data, text) != NULL;
}

/* spider.obj: five textures far past TMEM (250x250 to 768x768) become 64x64 CI4 or 32x64
 * CI8; the result gets no N64 warning. */
static void test_import_big_textures(void)
{
    NEED_CLI();
    run_result imp, chk;
    if (!import_n64(MODELS "OBJ/spider.obj", "spider.niff", &imp, &chk))
        SKIP("no Assimp front end or no assimp-testmodels");
    CHECK_EQ_INT(imp.status, 0);
    CHECK(has(&imp, "n64: TexImg 0 (1 Tex): 250x250 RGBA16 125000 bytes -> 64x64 CI4 2048 bytes"));
    CHECK(has(&imp, "n64: TexImg 3 (1 Tex): 768x768 RGBA16 1179648 bytes -> 64x64 CI4 2048 "));
    CHECK(has(&imp, "textures 1586916 -> 10880)"));
    CHECK_EQ_INT(chk.status, 0);
    CHECK(has(&chk, ": 0 errors, 0 warnings, 0 not shown"));
    run_free(&imp);
    run_free(&chk);
}

/* E-AT-AT.q3o reaches 1920, past +-1638.35 at scale 20 (86 coordinates): scaled by
 * 0.853306493 it fits; 4 vertices closer than 1/20 still merge (reported, W0802). */
static void test_import_overflow(void)
{
    NEED_CLI();
    run_result imp, chk;
    if (!import_n64(MODELS "Q3D/E-AT-AT.q3o", "atat.niff", &imp, &chk))
        SKIP("no Assimp front end or no assimp-testmodels");
    CHECK_EQ_INT(imp.status, 0);
    CHECK(has(&imp, "n64: model scale 0.853306493 (chosen for the most precision): extent 1920 "
                    "-> 1638.35"));
    CHECK(has(&imp, "n64: 4 vertices still merge at 1/20 (W0802 below)"));
    CHECK_EQ_INT(chk.status, 0);
    CHECK(has(&chk, "0 coordinates outside, 4 vertices merge"));
    CHECK(has(&chk, ": 0 errors, 1 warning, 0 not shown"));
    CHECK(!has(&chk, "W0801"));
    run_free(&imp);
    run_free(&chk);
}

/* sphere.dae, radius 1 with vertices 0.035 apart: 16 merge at 1/20; scaled by 1638.35
 * none does. */
static void test_import_too_fine(void)
{
    NEED_CLI();
    run_result imp, chk;
    if (!import_n64(MODELS "Collada/sphere.dae", "sphere.niff", &imp, &chk))
        SKIP("no Assimp front end or no assimp-testmodels");
    CHECK_EQ_INT(imp.status, 0);
    CHECK(has(&imp, "n64: model scale 1638.34836 (chosen for the most precision): extent 1 -> "
                    "1638.35"));
    CHECK(has(&imp, "positions step by 1/20 = 0.05 (3.05185e-05 in the source's units)"));
    CHECK_EQ_INT(chk.status, 0);
    CHECK(has(&chk, ": 0 errors, 0 warnings, 0 not shown"));
    run_free(&imp);
    run_free(&chk);
}

int main(void)
{
    if (make_tmpdir("niff_test_n64") != 0) return 1;
    RUN(test_batches_small);
    RUN(test_batches_fan);
    RUN(test_batches_bad_cache);
    RUN(test_vtx_commands);
    RUN(test_texels);
    RUN(test_clean_quad);
    RUN(test_s16_range);
    RUN(test_merge);
    RUN(test_textures);
    RUN(test_external);
    RUN(test_dark_light);
    RUN(test_ci_img);
    RUN(test_real_files);
    RUN(test_cli_json);
    RUN(test_fit_keeps_pose);
    RUN(test_fit_textures);
    RUN(test_greedy_order);
    RUN(test_import_big_textures);
    RUN(test_import_overflow);
    RUN(test_import_too_fine);
    remove_tmpdir();
    return test_summary();
}
