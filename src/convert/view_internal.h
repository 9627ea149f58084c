/* Internals of the scene gathering (include/niff/view.h), shared by
 * view.c (meshes, posing), view_geometry.c (triangle corners of each kind
 * of geometry) and view_material.c (materials, textures, images). */
#ifndef NIFFI_VIEW_INTERNAL_H
#define NIFFI_VIEW_INTERNAL_H

#include <stdarg.h>
#include <stdint.h>

#include "niff/view.h"
#include "util/alloc.h"
#include "util/arena.h"
#include "util/grow.h"

/* The spec's flag words the gathering reads are niff/model.h's. */

/* One triangle corner, resolved to values. */
typedef struct niffi_corner {
    uint32_t part;     /* mesh part slot */
    uint32_t vtx;      /* vertex within the part */
    uint32_t nv;       /* vertex normal within the part, NIFF_NONE: none / triangle normal */
    uint32_t st_index; /* entry of the part's StGroup, NIFF_NONE: none */
    int has_normal, has_color, has_st;
    float normal[3], color[4], st[2];
} niffi_corner;

/* What a material needs from a corner (from niffi_view_material). */
typedef struct niffi_corner_needs {
    int flat;         /* triangle normals */
    int vertex_color; /* 0 none, 1 vertex colour first, 2 triangle colour first */
    int color_rgb;    /* the colour's red, green, blue are used (else 1) */
    int color_alpha;  /* its alpha is used (else 1) */
} niffi_corner_needs;

/* The scene while it is being built. */
typedef struct niffi_view {
    niffi_arena *arena;
    niff_view_opts opts;
    /* growable arrays (malloc), moved into the arena at the end */
    size_t mesh_cap, material_cap, texture_cap, image_cap;
    int over_limit; /* a growth went past max_alloc: NIFF_E_LIMIT_ALLOC */
    /* per Tex: scene texture + 1 (0: not made yet) */
    uint32_t *tex_texture;
    /* per (Mat, variant): scene material + 1 (view_material.c) */
    uint32_t *mat_cache;
    niffi_corner_needs *needs; /* per scene material */
} niffi_view;

/* Per mesh: the envelope compiled for posing. */
typedef struct niffi_view_mesh {
    niff_compiled_envelope *env;
    float *out; /* niff_envelope_output_floats(env) floats */
    /* per mesh part: index into env->part */
    uint32_t *eval_part;
} niffi_view_mesh;

/* A mesh under construction: its parts and the triangles' corners. */
typedef struct niffi_mesh_build {
    niff_view *scene;
    niff_view_mesh *mesh;
    uint32_t obj;         /* the Obj showing it */
    uint32_t shape;       /* its Shape */
    uint32_t tri_cap;     /* triangles the geometry has */
    uint32_t tri_num;     /* triangles kept */
    uint32_t *tri_mat;    /* per kept triangle: scene material */
    niffi_corner *corner; /* 3 per kept triangle */
} niffi_mesh_build;

/* The view's allocator (s is the niff_view being built). */
#define VA(s) (&(s)->allocator_)

/* niffi_grow with the view's allocator and max_alloc: 0, or -1 (a growth
 * past max_alloc marks the view, which then fails with NIFF_E_LIMIT_ALLOC). */
static inline int niffi_view_grow_(niff_view *s, void *items, size_t elem, size_t *cap, size_t need,
                                   size_t first)
{
    niff_code rc = niffi_grow_(VA(s), items, elem, cap, need, first, s->internal_->opts.max_alloc);
    if (rc == NIFF_E_LIMIT_ALLOC) s->internal_->over_limit = 1;
    return rc == NIFF_E_OK ? 0 : -1;
}
#define niffi_view_grow(s, items, cap, need, first) \
    niffi_view_grow_((s), (items), sizeof **(items), (cap), (need), (first))

/* view.c */
void niffi_view_note(niff_view *s, const char *fmt, ...)
#if defined(__GNUC__) || defined(__clang__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
void *niffi_view_alloc(niff_view *s, size_t n, size_t size);
/* Keeps triangle `t` (material m, its three corners); 0 when out of memory. */
int niffi_mesh_add_tri(niffi_mesh_build *b, uint32_t material, const niffi_corner c[3]);

/* view_material.c */
/* The scene material of a triangle: Part mat (unless USE_SHAPE_MAT), else
 * the Shape's, else the Obj's; NIFF_NONE when out of memory. */
uint32_t niffi_view_material(niff_view *s, uint32_t obj, uint32_t shape, uint32_t part);
/* The scene part-index of each triangle of the Shape's geometry: tri_part[t]
 * = the first Part of the Shape that lists t, NIFF_NONE for none. tri_num is
 * the geometry's triangle count. Returns NULL when out of memory (malloc). */
uint32_t *niffi_view_tri_parts(niff_view *s, uint32_t shape, uint32_t tri_num);
niffi_corner_needs niffi_view_needs(const niff_view *s, uint32_t material);

/* view_geometry.c: fill b with the parts and triangles of one kind of
 * geometry. 0 on success, -1 when out of memory; a geometry that cannot be
 * used is a note and 1 (the mesh is dropped). */
int niffi_view_tri_group(niffi_mesh_build *b, uint32_t tri_group);
int niffi_view_envelope(niffi_mesh_build *b, uint32_t envelope);
int niffi_view_cluster_shape(niffi_mesh_build *b, uint32_t cluster_shape);
/* After the vertices are merged: the TriGroup's shape keys (FULL / KEY
 * vertex and vertex-normal areas). 0, or -1 when out of memory. */
int niffi_view_tri_group_keys(niffi_mesh_build *b, uint32_t tri_group);

/* Group lookups that check every index: NULL when out of range. */
const niff_vtx_group *niffi_vtx_group(const niff_file *f, uint32_t g);
const niff_vtx_nv_group *niffi_vtx_nv_group(const niff_file *f, uint32_t g);
const niff_tri_nv_group *niffi_tri_nv_group(const niff_file *f, uint32_t g);
const niff_vtx_color_group *niffi_vtx_color_group(const niff_file *f, uint32_t g);
const niff_tri_color_group *niffi_tri_color_group(const niff_file *f, uint32_t g);
const niff_st_group *niffi_st_group(const niff_file *f, uint32_t g);

/* The last frame an AnimGroup or a TriGroup's shape animation keys (0: none);
 * the glTF animation and the NVF writer cover frames 0 to it. */
uint32_t niffi_view_last_frame(const niff_file *f);

#endif
