/* What a viewer sees of a model at a frame, as data two models can be
 * compared on exactly: every posed triangle of every mesh (niff_view after
 * niff_pose), each as the bit patterns of its three corners' world
 * positions, the triangles of a mesh sorted. Two models whose triangles
 * differ only in order and in how their corners are indexed (niff optimize)
 * give the same arrays; so do a NIFF 1.0 file and its upgrade.
 * check_same_pose() also compares every node's world matrix, and
 * write_all() serialises a model, for the tests of upgrade and optimize.
 * Header-only, every function static inline. */
#ifndef NIFF_TEST_POSED_TRIS_H
#define NIFF_TEST_POSED_TRIS_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "niff/eval.h"
#include "niff/view.h"
#include "test.h"

typedef struct posed_tris {
    uint32_t mesh_num;
    uint32_t *tri_num;  /* per mesh */
    uint32_t **tri;     /* per mesh: 9 words a triangle, sorted */
    uint64_t vtx_total; /* corner positions in all (3 per triangle) */
} posed_tris;

static inline int posed_tri_cmp_(const void *a, const void *b)
{
    const uint32_t *x = a, *y = b;
    for (int i = 0; i < 9; i++)
        if (x[i] != y[i]) return x[i] < y[i] ? -1 : 1;
    return 0;
}

static inline void posed_tris_free(posed_tris *p)
{
    for (uint32_t m = 0; p->tri && m < p->mesh_num; m++) free(p->tri[m]);
    free(p->tri);
    free(p->tri_num);
    memset(p, 0, sizeof *p);
}

/* 0, or -1 when the model cannot be posed or viewed (memory). */
static inline int posed_tris_of(const niff_file *f, float frame, posed_tris *out)
{
    memset(out, 0, sizeof *out);
    niff_error err;
    niff_pose *pose = niff_pose_create(f, NULL, &err);
    niff_view *v = pose ? niff_view_create(f, NULL, &err) : NULL;
    if (!v) {
        niff_pose_free(pose);
        return -1;
    }
    niff_pose_set_time(pose, frame);
    niff_pose_update(pose);
    niff_view_pose(v, pose->world, frame);
    out->mesh_num = v->mesh_num;
    out->tri_num = calloc(v->mesh_num + 1, sizeof *out->tri_num);
    out->tri = calloc(v->mesh_num + 1, sizeof *out->tri);
    int rc = out->tri_num && out->tri ? 0 : -1;
    for (uint32_t m = 0; rc == 0 && m < v->mesh_num; m++) {
        const niff_view_mesh *mesh = &v->mesh[m];
        uint32_t n = 0;
        for (uint32_t p = 0; p < mesh->prim_num; p++) n += mesh->prim[p].tri_num;
        uint32_t *t = malloc(9 * (size_t)(n ? n : 1) * sizeof *t);
        if (!t) {
            rc = -1;
            break;
        }
        uint32_t k = 0;
        for (uint32_t p = 0; p < mesh->prim_num; p++)
            for (uint32_t i = 0; i < 3 * mesh->prim[p].tri_num; i++, k++)
                memcpy(t + 3 * (size_t)k, mesh->posed_position + 3 * (size_t)mesh->prim[p].index[i],
                       12);
        qsort(t, n, 9 * sizeof *t, posed_tri_cmp_);
        out->tri[m] = t;
        out->tri_num[m] = n;
        out->vtx_total += 3 * (uint64_t)n;
    }
    niff_view_free(v);
    niff_pose_free(pose);
    if (rc != 0) posed_tris_free(out);
    return rc;
}

/* 1 when a and b hold the same triangles, bit for bit. */
static inline int posed_tris_equal(const posed_tris *a, const posed_tris *b)
{
    if (a->mesh_num != b->mesh_num) return 0;
    for (uint32_t m = 0; m < a->mesh_num; m++)
        if (a->tri_num[m] != b->tri_num[m] ||
            memcmp(a->tri[m], b->tri[m], 36 * (size_t)a->tri_num[m]) != 0)
            return 0;
    return 1;
}

/* The bytes niff_write_memory makes of f with `flags` (malloc'd), *n their
 * count; NULL (with the reason on stderr) when it refuses. */
static inline void *write_all(const niff_file *f, uint32_t flags, size_t *n)
{
    niff_write_opts o = {.flags = flags};
    niff_error err;
    *n = niff_write_memory(f, &o, NULL, 0, &err);
    void *b = *n ? malloc(*n) : NULL;
    if (b && niff_write_memory(f, &o, b, *n, &err) != *n) {
        free(b);
        b = NULL;
    }
    if (!b) fprintf(stderr, "write: %s %s\n", err.path, err.message);
    return b;
}

/* Models a and b pose the same at `frame`: every node's world matrix and
 * every posed triangle, bit for bit. */
static inline void check_same_pose(const niff_file *a, const niff_file *b, float frame)
{
    niff_error err;
    niff_pose *pa = niff_pose_create(a, NULL, &err), *pb = niff_pose_create(b, NULL, &err);
    CHECK(pa && pb);
    if (pa && pb) {
        niff_pose_set_time(pa, frame);
        niff_pose_set_time(pb, frame);
        niff_pose_update(pa);
        niff_pose_update(pb);
        CHECK_EQ_U32(pa->node_num, pb->node_num);
        if (pa->node_num == pb->node_num)
            CHECK_MEM(pa->world, pb->world, pa->node_num * sizeof *pa->world);
    }
    niff_pose_free(pa);
    niff_pose_free(pb);
    posed_tris ta, tb;
    CHECK(posed_tris_of(a, frame, &ta) == 0);
    CHECK(posed_tris_of(b, frame, &tb) == 0);
    CHECK(posed_tris_equal(&ta, &tb));
    posed_tris_free(&ta);
    posed_tris_free(&tb);
}

#endif
