/* The N64 limits of src/rules/n64.h: texel sizes, TMEM budgets and the
 * vertex-buffer batches (exact counts on lists worked out by hand). */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>

#include "rules/n64.h"
#include "test_util.h"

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

int main(void)
{
    RUN(test_batches_small);
    RUN(test_batches_fan);
    RUN(test_batches_bad_cache);
    RUN(test_vtx_commands);
    RUN(test_texels);
    return test_summary();
}
