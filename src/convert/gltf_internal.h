/* Internals of the glTF writer (include/niff/gltf.h): gltf.c assembles the
 * document (buffer, accessors, materials, textures, cameras, lights, GLB /
 * data-URI packaging), gltf_nodes.c samples the poses and writes the nodes
 * and the animation, gltf_mesh.c the meshes, skins and morph targets. */
#ifndef NIFFI_GLTF_INTERNAL_H
#define NIFFI_GLTF_INTERNAL_H

#include <stdarg.h>
#include <stdint.h>

#include "convert/bytes.h"
#include "convert/json_out.h"
#include "eval/mat.h"
#include "niff/gltf.h"
#include "niff/view.h"
#include "util/alloc.h"
#include "util/grow.h"

/* glTF constants */
#define GLTF_FLOAT          5126u
#define GLTF_UNSIGNED_BYTE  5121u
#define GLTF_UNSIGNED_SHORT 5123u
#define GLTF_UNSIGNED_INT   5125u
#define GLTF_ARRAY_BUFFER   34962u
#define GLTF_ELEMENT_BUFFER 34963u

/* A local transform. */
typedef struct gltf_trs {
    float t[3], r[4], s[3]; /* r: quaternion x, y, z, w */
} gltf_trs;

/* A node that is not a NIFF node: a skinned mesh, a camera, a light, or the
 * root that gives the joints of a skin a common root. */
typedef struct gltf_extra_node {
    char name[96];
    uint32_t mesh, skin, camera, light; /* NIFF_NONE when absent */
    gltf_trs rest;
    gltf_trs *anim;        /* frame_num samples, or NULL */
    uint32_t weights_mesh; /* glTF mesh whose morph weights this node animates, or NIFF_NONE */
    int under_root;        /* a child of the common root (c->wrap), not a scene root */
} gltf_extra_node;

/* A morph weight channel: the node that shows the mesh, the sample times
 * (frames) and target_num weights per sample. */
typedef struct gltf_weights_channel {
    uint32_t node;
    uint32_t target_num, sample_num;
    int step;      /* STEP interpolation (nearest MorphPart table) */
    float *frame;  /* sample_num */
    float *weight; /* sample_num * target_num */
} gltf_weights_channel;

typedef struct gltf_ctx {
    const niff_file *f;
    niff_gltf_opts opts;
    niff_gltf *result;
    niff_view *view;
    niff_pose *pose;
    niff_pose_opts pose_opts;
    uint32_t node_num; /* NIFF nodes: glTF nodes 0 .. node_num-1 */

    /* samples (gltf_nodes.c) */
    uint32_t frame_num, frame_step, frame_last;
    float *frame;        /* frame_num */
    gltf_trs *trs;       /* frame_num * node_num */
    niff_mat34 *world0;  /* node_num: world matrices at frame 0 */
    uint32_t *gl_parent; /* node_num: the glTF parent (pose->parent, or NIFF_NONE for a
                            node whose relative transform is not a TRS) */
    niff_mat34 *bind;    /* node_num: bind pose */
    float **morph_angle; /* per view mesh: frame_num * part_num angles (MorphParts), or NULL */
    gltf_trs *cam_trs;   /* frame_num * cam_num: camera node transforms */
    uint8_t *cam_placed; /* cam_num: the camera has an eye Obj */
    int wrap;            /* the NIFF roots hang under one extra root node (skins need it) */

    /* the document */
    niffi_bytes bin;
    niffi_bytes b_meshes, b_accessors, b_views, b_materials, b_textures, b_samplers, b_images;
    niffi_bytes b_skins, b_cameras, b_lights, b_channels, b_anim_samplers;
    niffi_json j_meshes, j_accessors, j_views, j_materials, j_textures, j_samplers, j_images;
    niffi_json j_skins, j_cameras, j_lights, j_channels, j_anim_samplers;
    uint32_t mesh_num, accessor_num, view_num, material_num, texture_num, sampler_num;
    uint32_t image_num, skin_num, camera_num, light_num, channel_num, anim_sampler_num;
    uint32_t *node_mesh;           /* per NIFF node: glTF mesh, or NIFF_NONE */
    uint32_t *gl_material;         /* per view material x 2 (textured, untextured): glTF + 1 */
    uint8_t *gl_material_textured; /* per glTF material: it has a texture */
    uint32_t gl_material_textured_num;
    size_t gl_material_textured_cap;
    uint32_t *gl_texture; /* per view texture: glTF texture + 1 (NIFF_NONE: unusable) */
    uint32_t *gl_image;   /* per view image: glTF image + 1 */
    uint32_t gl_sampler[3 * 3 * 2];
    gltf_extra_node *extra;
    uint32_t extra_num;
    size_t extra_cap;
    gltf_weights_channel *weights;
    uint32_t weights_num;
    size_t weights_cap;
    uint32_t time_accessor; /* frames as seconds, NIFF_NONE until made */
    int used_unlit, non_finite;
    int over_limit; /* a growth went past max_alloc: NIFF_E_LIMIT_ALLOC */
    uint32_t zero_normals;
} gltf_ctx;

/* The export's allocator (opts.allocator). */
#define GA(c) (&(c)->opts.allocator)

/* niffi_grow with the export's allocator and max_alloc: 0, or -1 (past
 * max_alloc marks the export, which then fails with NIFF_E_LIMIT_ALLOC). */
static inline int gltf_grow_(gltf_ctx *c, void *items, size_t elem, size_t *cap, size_t need,
                             size_t first)
{
    niff_code rc = niffi_grow_(GA(c), items, elem, cap, need, first, c->opts.max_alloc);
    if (rc == NIFF_E_LIMIT_ALLOC) c->over_limit = 1;
    return rc == NIFF_E_OK ? 0 : -1;
}
#define gltf_grow(c, items, cap, need, first) \
    gltf_grow_((c), (items), sizeof **(items), (cap), (need), (first))

/* gltf.c */
void gltf_note(gltf_ctx *c, const char *fmt, ...)
#if defined(__GNUC__) || defined(__clang__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* A bufferView over n bytes appended to the buffer (4-byte aligned); the
 * caller writes the bytes right after. target 0: none. */
uint32_t gltf_view_begin(gltf_ctx *c, size_t n, uint32_t target);
/* Accessors over float data (count elements of comp floats each); min /
 * max written when with_bounds. Non-finite values are written as 0. */
uint32_t gltf_accessor_f32(gltf_ctx *c, const float *data, uint32_t count, uint32_t comp,
                           const char *type, uint32_t target, int with_bounds);
/* Accessor over unsigned integers (indices, joints): component type from
 * the largest value (UNSIGNED_BYTE only when allowed). */
uint32_t gltf_accessor_uint(gltf_ctx *c, const uint32_t *data, uint32_t count, uint32_t comp,
                            const char *type, uint32_t target, int allow_byte, uint32_t max_value);
/* glTF material for view material m (without its texture when
 * untextured); NIFF_NONE when out of memory. */
uint32_t gltf_material(gltf_ctx *c, uint32_t m, int untextured);
int gltf_material_textured(const gltf_ctx *c, uint32_t gl_material);
/* A node name ("" becomes kind:index). */
void gltf_node_name(const gltf_ctx *c, uint32_t node, char *buf, size_t size);
gltf_extra_node *gltf_add_extra(gltf_ctx *c, const char *name);
/* Matrix helpers (column-vector 3x4). */
void gltf_normal(const niff_mat34 *m, const float n[3], float out[3]); /* unit */
/* Decomposes m into TRS; returns the largest difference between m's 3x3
 * part and the TRS's (0 for a TRS matrix). */
float gltf_decompose(const niff_mat34 *m, gltf_trs *out);
void gltf_quat_from_basis(const float x[3], const float y[3], const float z[3], float q[4]);

/* gltf_nodes.c */
int gltf_sample(gltf_ctx *c);    /* frames, TRS of every node per frame, world0 */
int gltf_bind_pose(gltf_ctx *c); /* c->bind and the fit residuals */
int gltf_cameras(gltf_ctx *c);   /* cameras and their nodes */
int gltf_lights(gltf_ctx *c);    /* KHR_lights_punctual and their nodes */
/* Writes "nodes", "scenes" and the animation into the document. */
int gltf_write_nodes(gltf_ctx *c, niffi_json *doc);
int gltf_write_animation(gltf_ctx *c, niffi_json *doc);

/* gltf_mesh.c */
int gltf_meshes(gltf_ctx *c); /* every view mesh: mesh, skin, morph targets */

#endif
