/* A NIFF file as a viewer sees it (the "view"): every Shape's geometry as
 * indexed triangle meshes (positions, normals, colours, texture coordinates,
 * one primitive per material), the materials resolved from the Obj / Shape /
 * Part links, textures with their images decoded to RGBA8, and what each
 * vertex is bound to (node, envelope part, weights), so that a writer can
 * pose it (OBJ) or skin it (glTF). Built on the public model and the public
 * evaluation API only (niff/eval.h).
 *
 *   niff_view *v = niff_view_create(f, NULL, &err);
 *   niff_pose *pose = niff_pose_create(f, NULL, &err);
 *   niff_pose_set_time(pose, 12); niff_pose_update(pose);
 *   niff_view_pose(v, pose->world, 12);               // every mesh, world space
 *   const niff_view_mesh *m = &v->mesh[0];
 *   printf("%g\n", m->posed_position[3 * i + 0]);      // vertex i, x
 *   niff_view_free(v);
 *
 * Conventions (docs/export.md):
 *  - A mesh vertex is one distinct combination of what a triangle corner
 *    names: the vertex of its part, the normal (vertex normal, or the
 *    triangle's normal for flat-shaded materials), the colour and the
 *    texture coordinate. Corners that name the same combination share it.
 *  - `position` / `normal` hold each vertex in the space of the node of its
 *    part (for a WeightedPart: of the part's first node; the other nodes'
 *    copies are in the part). Normals are stored as the file has them.
 *  - `st` is the file's S/T as stored; `color` RGBA in 0..1.
 *  - Images are RGBA8, rows top-down (the file stores them bottom-up): the
 *    texel at S/T (s, t) is at column s·width, row (1 − t)·height.
 *  - Problems in the file (an index out of range, an envelope that does not
 *    compile) drop the triangle or the mesh and become notes; they never
 *    fail the gathering. */
#ifndef NIFF_VIEW_H
#define NIFF_VIEW_H

#include <stddef.h>
#include <stdint.h>

#include "niff/eval.h"
#include "niff/model.h"
#include "niff/niff.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A part that vertices are bound to: kind is the tag of what it comes from:
 * NIFF_TAG_TRI_GROUP (rigid on the Obj showing the Shape), NIFF_TAG_CLUSTER,
 * NIFF_TAG_FULL_WEIGHTED_PART, NIFF_TAG_WEIGHTED_PART or NIFF_TAG_MORPH_PART. */
typedef struct niff_view_part {
    uint32_t kind;
    uint32_t index; /* TriGroup index, Cluster within its ClusterShape, part within its kind */
    uint32_t name_index;
    uint32_t node_num; /* 1, except WeightedPart (its nodes) and MorphPart (node0, node1) */
    uint32_t *node;    /* node ids (niff/eval.h) */
    uint32_t vtx_num;  /* vertices of its VtxGroup (MorphPart: of one table) */
    uint32_t nv_num;   /* vertex normals of its VtxNvGroup */
    /* WeightedPart: node_num copies, copy j in node j's space: position[j][3*i..]
     * and normal[j][3*k..] (NULL when the part has no normals). Other kinds:
     * one (MorphPart: table 0). */
    float **position;
    float **normal;
    /* WeightedPart: weight[j * vtx_num + i] = the stored percentage / 100 of
     * node j for vertex i (not renormalised); NULL for other kinds. */
    float *weight;
    /* MorphPart: table_num tables in node0's space (table 0 = position[0]). */
    uint32_t table_num;
    float **table_position; /* table_num arrays of 3 * vtx_num */
    float **table_normal;   /* table_num arrays of 3 * nv_num, or NULL */
    /* MorphPart: the angle (degrees) of the last niff_view_pose. */
    float angle;
} niff_view_part;

/* TriGroup shape animation: the mesh's positions / normals at each key. */
typedef struct niff_view_shape_key {
    float frame;
    float *position; /* 3 * vtx_num, mesh vertex order, node space */
    float *normal;   /* 3 * vtx_num, or NULL when the normals are not animated */
} niff_view_shape_key;

typedef struct niff_view_primitive {
    uint32_t material; /* index into scene->material */
    uint32_t tri_num;
    uint32_t *index; /* 3 * tri_num mesh vertex indices, counter-clockwise front faces */
} niff_view_primitive;

/* One mesh per Obj that shows a Shape (an Obj links one Shape; a Shape
 * shown by two Objs gives two meshes, as their materials and render modes
 * may differ). Skinned meshes (Envelope, ClusterShape) are placed by their
 * parts' nodes, not by the Obj. */
typedef struct niff_view_mesh {
    uint32_t obj;            /* the Obj showing it */
    uint32_t shape;          /* Shape index */
    uint32_t geometry_kind;  /* NIFF_TAG_TRI_GROUP, NIFF_TAG_ENVELOPE or NIFF_TAG_CLUSTER_SHAPE */
    uint32_t geometry_index; /* TriGroup, Envelope or ClusterShape index */
    uint32_t name_index;     /* the Shape's name */
    uint32_t vtx_num;
    float *position;     /* 3 per vertex, in its part's (first) node space */
    float *normal;       /* 3 per vertex; NULL when no vertex has one */
    float *color;        /* 4 per vertex; NULL when no vertex has one */
    float *st;           /* 2 per vertex; NULL when no vertex has one */
    uint32_t *vtx_part;  /* per vertex: index into part[] */
    uint32_t *vtx_index; /* per vertex: vertex within its part */
    uint32_t *vtx_nv;    /* per vertex: vertex normal within its part, NIFF_NONE for a
                            triangle normal or none */
    uint32_t *vtx_st;    /* per vertex: entry of its part's StGroup, NIFF_NONE for none
                            (corners with equal S/T share a vertex: one of their entries) */
    uint32_t part_num;
    niff_view_part *part;
    uint32_t prim_num;
    niff_view_primitive *prim;
    /* Shape animation (TriGroup FULL/KEY vertex and vertex-normal areas):
     * key_num keys, 0 when the mesh is not animated; the positions of key 0
     * are `position`. Between keys the shape blends linearly. */
    uint32_t key_num;
    niff_view_shape_key *key;
    /* After niff_view_pose: every vertex in world space. */
    float *posed_position;
    float *posed_normal; /* unit length; NULL when normal is */
    struct niffi_view_mesh *internal_;
} niff_view_mesh;

enum { NIFF_VIEW_WRAP_REPEAT = 0, NIFF_VIEW_WRAP_CLAMP = 1, NIFF_VIEW_WRAP_MIRROR = 2 };
enum { NIFF_VIEW_FILTER_LINEAR = 0, NIFF_VIEW_FILTER_NEAREST = 1 };
enum { NIFF_VIEW_ALPHA_OPAQUE = 0, NIFF_VIEW_ALPHA_MASK = 1, NIFF_VIEW_ALPHA_BLEND = 2 };

typedef struct niff_view_image {
    uint32_t source_kind;  /* NIFF_TAG_TEX_IMG or NIFF_TAG_CI_IMG */
    uint32_t source_index; /* TexImg or CiImg index */
    uint32_t palette;      /* ColorPalette index for a CiImg, else NIFF_NONE */
    uint32_t width, height;
    uint8_t *rgba; /* width * height * 4, rows top-down */
} niff_view_image;

typedef struct niff_view_texture {
    uint32_t tex;            /* Tex index */
    uint32_t image;          /* scene image, NIFF_NONE when the Tex's image cannot be used */
    uint32_t wrap_s, wrap_t; /* NIFF_VIEW_WRAP_* */
    uint32_t filter;         /* NIFF_VIEW_FILTER_* */
    uint32_t flipbook;       /* the Tex animates its image: only the first one is here */
} niff_view_texture;

typedef struct niff_view_material {
    uint32_t mat;             /* Mat index; NIFF_NONE for the default material */
    uint32_t alpha_mode;      /* NIFF_VIEW_ALPHA_*, from the Obj's render mode */
    uint32_t double_sided;    /* the Shape culls no face */
    uint32_t cull_front;      /* the Shape culls front faces (back faces shown) */
    uint32_t lit;             /* mat_shade_type LIGHT_LOCAL / LIGHT_GLOBAL */
    uint32_t flat;            /* flat shading: triangle normals */
    uint32_t vertex_color;    /* the colour combiner uses vertex / triangle colours */
    float base_color[4];      /* the colour combiner's constant factor (primitive colour) */
    uint32_t texture;         /* scene texture, NIFF_NONE for none */
    uint32_t combiner_approx; /* the combiner is more than a product of its inputs */
} niff_view_material;

/* A note on what the gathering dropped or approximated, and why. */
typedef struct niff_view_note {
    char message[192];
} niff_view_note;

#define NIFF_VIEW_NOTE_MAX 64

typedef struct niff_view_opts {
    /* Which LOD level of every LOD Obj keeps its geometry (0 = the nearest,
     * the default; a level past the last takes the last). */
    uint32_t lod;
    niff_eval_opts eval;      /* MorphPart angle and interpolation */
    size_t max_alloc;         /* bytes the view may hold; 0: NIFF_DEFAULT_MAX_ALLOC */
    niff_allocator allocator; /* zero: the C library; the view keeps it (also for its
                                 pose and compiled envelopes) */
} niff_view_opts;

typedef struct niff_view {
    const niff_file *file;
    uint32_t mesh_num;
    niff_view_mesh *mesh;
    uint32_t material_num;
    niff_view_material *material;
    uint32_t texture_num;
    niff_view_texture *texture;
    uint32_t image_num;
    niff_view_image *image;
    /* Counts of what was left out, for reports. */
    uint32_t dropped_tri_num;      /* triangles naming something that does not exist */
    uint32_t dropped_mesh_num;     /* meshes that could not be built */
    uint32_t hidden_shape_num;     /* Shapes under LOD levels other than opts.lod */
    uint32_t note_num, note_count; /* notes kept (at most NIFF_VIEW_NOTE_MAX) / made */
    niff_view_note note[NIFF_VIEW_NOTE_MAX];
    niff_allocator allocator_; /* internal: opts.allocator, for every allocation */
    struct niffi_view *internal_;
} niff_view;

/* Gathers the scene of `f`, which must outlive it and not change. NULL with
 * *err set only when memory runs out (or f is NULL); problems in the file are
 * notes. A scene over max_alloc is NIFF_E_LIMIT_ALLOC. */
niff_view *niff_view_create(const niff_file *f, const niff_view_opts *opts, niff_error *err);

/* Poses every mesh: node_world[id] is each node's world matrix (e.g.
 * pose->world after niff_pose_update), `frame` the time for shape
 * animation. Fills posed_position / posed_normal and the MorphParts'
 * angle. Envelopes are evaluated with niff_envelope_evaluate. */
void niff_view_pose(niff_view *scene, const niff_mat34 *node_world, float frame);

void niff_view_free(niff_view *scene);

/* The name of NameList entry `name_index`, or NULL when out of range. */
const char *niff_view_name(const niff_file *f, uint32_t name_index);

#ifdef __cplusplus
}
#endif

#endif
