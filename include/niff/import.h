/* Importing rigged models: a small scene description in, a NIFF 2.0 model out.
 *
 *   niff_import_scene scene = {0};     // filled by a front end (niff import uses
 *   ...                                // Assimp, cli/import.c + frontend/assimp.c)
 *   niff_import_report report;
 *   niff_error err;
 *   niff_file *f = niff_import(&scene, NULL, &report, &err);   // NULL opts: defaults
 *   if (!f) { fprintf(stderr, "%s: %s\n", err.path, err.message); return 1; }
 *   niff_write_file(f, "out.niff", NULL, &err);
 *   niff_free(f);
 *
 * The description is plain data that any front end can fill: a node tree
 * with rest transforms, triangle meshes (a mesh with bones is a skin), bones
 * with inverse bind matrices and per-vertex weights, materials, RGBA images
 * and node animations. Nothing in it belongs to a particular loader, so the
 * library has no dependency on one. niff_import copies what it needs; the
 * description may be freed as soon as it returns.
 *
 * What the model holds (docs/import.md has the detail and docs/decisions.md,
 * section "Importing", the choices):
 *  - ObjList: NIFF_Scene_Root (identity, linked from the scene), then one Obj
 *    per node in node order (node i is Obj i + 1 unless null Objs had to be
 *    inserted: at most 32 children per Obj, spec §3.5). Each Obj's STATIC Anim
 *    holds its bind-pose transform; where the pose the description evaluates
 *    to (animation, or rest transform) differs from that, NIFF 2.0 channels
 *    hold it.
 *  - Meshes without bones: one TriGroup Shape per node, one Part per mesh.
 *  - Meshes with bones: one Envelope each, its vertices grouped by the set of
 *    nodes that move them: one node -> FullWeightedPart, several ->
 *    WeightedPart (optionally also MorphParts, opts.morph_table_num).
 *  - Materials: one Mat each; an image becomes a Tex + TexImg (RGBA8888).
 *
 * Conventions of the description:
 *  - Matrices are 4x4, row-major, for column vectors (m[r*4+c], translation
 *    in m[3], m[7], m[11]; last row 0 0 0 1), as niff/eval.h.
 *  - A skinned vertex at a pose is sum_b w_b * W_b * O_b * v: W_b the world
 *    matrix of the bone's node at that pose, O_b the bone's offset (inverse
 *    bind) matrix, v the mesh vertex; the mesh's own node does not move it.
 *    A bone's bind-pose world matrix is W_mesh_rest * inverse(O_b).
 *  - Animation keys: positions and scales interpolate linearly, rotations
 *    (unit quaternions w, x, y, z) spherically along the shorter arc; before
 *    the first and after the last key a channel holds that key's value. A
 *    node the animation has no channel for keeps its rest transform. */
#ifndef NIFF_IMPORT_H
#define NIFF_IMPORT_H

#include <stdint.h>

#include "niff/model.h"
#include "niff/niff.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- the scene description ------------------------------------------------ */

typedef struct niff_import_node {
    const char *name;    /* any bytes; written as a NIFF name (docs/import.md) */
    uint32_t parent;     /* index of the parent node (lower than this node's), or NIFF_NONE */
    float transform[16]; /* rest transform relative to the parent */
} niff_import_node;

typedef struct niff_import_bone {
    const char *name;
    uint32_t node;    /* the node that moves it; NIFF_NONE: none (docs/import.md) */
    float offset[16]; /* inverse bind matrix: mesh space -> the node's space at bind time */
    uint32_t weight_num;
    const uint32_t *vertex; /* weight_num vertex indices of the mesh */
    const float *weight;    /* weight_num weights, 1 = 100 % */
} niff_import_bone;

/* A morph target (blend shape) of a mesh: every vertex's position, and
 * optionally normal, in the target (absolute, not relative to the base).
 * The mesh at weights w is base + sum_t w_t * (target_t - base), normals
 * alike (glTF's and Assimp's relative morphing). */
typedef struct niff_import_morph_target {
    const char *name;
    const float *position; /* 3 per vertex */
    const float *normal;   /* 3 per vertex, or NULL: the target does not move the normals */
    float weight;          /* its weight where no animation gives one */
} niff_import_morph_target;

typedef struct niff_import_mesh {
    const char *name;
    uint32_t node;         /* the node that holds the mesh */
    uint32_t material;     /* index into materials, or NIFF_NONE */
    uint32_t vertex_num;   /* at most NIFF_DEFAULT_MAX_COUNT (2^24) */
    const float *position; /* 3 per vertex */
    const float *normal;   /* 3 per vertex, or NULL */
    const float *color;    /* 4 per vertex (RGBA 0..1), or NULL */
    const float *st;       /* 2 per vertex (origin at the image's lower left), or NULL */
    uint32_t triangle_num;
    const uint32_t *triangle; /* 3 vertex indices per triangle, counter-clockwise front */
    uint32_t bone_num;        /* 0: a rigid mesh of its node */
    const niff_import_bone *bone;
    uint32_t target_num; /* morph targets (docs/import.md, "Shape animation") */
    const niff_import_morph_target *target;
} niff_import_mesh;

/* RGBA8888 pixels, row 0 at the bottom (as NIFF TexImgData, spec §3.13). */
typedef struct niff_import_image {
    const char *name;
    uint32_t width, height;
    const uint8_t *rgba; /* width * height * 4 bytes */
} niff_import_image;

typedef struct niff_import_material {
    const char *name;
    float diffuse[4]; /* RGBA 0..1; alpha is the material's opacity */
    float ambient[4];
    float emission[4];
    uint32_t image;          /* index into images, or NIFF_NONE */
    uint32_t wrap_s, wrap_t; /* 0 repeat, 1 clamp, 2 mirror */
} niff_import_material;

typedef struct niff_import_vec_key {
    double time; /* in ticks */
    float value[3];
} niff_import_vec_key;

typedef struct niff_import_quat_key {
    double time;
    float value[4]; /* w, x, y, z */
} niff_import_quat_key;

/* One node's animation. A key list may be empty: that part of the node's
 * transform then stays at its rest value. */
typedef struct niff_import_channel {
    uint32_t node;
    uint32_t position_num, rotation_num, scale_num;
    const niff_import_vec_key *position;
    const niff_import_quat_key *rotation;
    const niff_import_vec_key *scale;
} niff_import_channel;

/* Morph weights at one time: target[i] of the meshes has weight[i]; a
 * target the key does not name has weight 0 there. */
typedef struct niff_import_weight_key {
    double time; /* in ticks */
    uint32_t value_num;
    const uint32_t *target;
    const float *weight;
} niff_import_weight_key;

/* The morph weights of every mesh of one node that has targets (glTF
 * animates a node's weights): linear between keys, and before the first and
 * after the last key that key's weights. Keys are in time order. */
typedef struct niff_import_morph_channel {
    uint32_t node;
    uint32_t key_num;
    const niff_import_weight_key *key;
} niff_import_morph_channel;

typedef struct niff_import_animation {
    const char *name;
    double ticks_per_second; /* 0: unknown (docs/import.md) */
    double duration;         /* in ticks */
    uint32_t channel_num;
    const niff_import_channel *channel;
    uint32_t morph_channel_num;
    const niff_import_morph_channel *morph_channel;
} niff_import_animation;

typedef struct niff_import_scene {
    uint32_t node_num;
    const niff_import_node *node;
    uint32_t mesh_num;
    const niff_import_mesh *mesh;
    uint32_t material_num;
    const niff_import_material *material;
    uint32_t image_num;
    const niff_import_image *image;
    uint32_t animation_num;
    const niff_import_animation *animation;
} niff_import_scene;

/* ---- options and report ----------------------------------------------------- */

enum {
    /* Keep every non-zero weight (--min-weight 0); min_weight is ignored. */
    NIFF_IMPORT_KEEP_ALL_WEIGHTS = 1u << 0,
    /* Import no animation: the Objs get the bind pose and, where the rest
     * pose differs, the rest pose as channels. */
    NIFF_IMPORT_NO_ANIMATION = 1u << 1,
    /* Frames at the source's own key rate (seconds_per_frame is then
     * ignored): one frame per key spacing, the smallest time between two
     * keys of one key list, when every key of the animation lies a whole
     * number of spacings from time 0 (else NIFF_E_INVALID_ARGUMENT naming the
     * first key that does not); 1/30 s when no key list has two times. Every
     * source key is then on a whole frame (docs/import.md, "Frames"). */
    NIFF_IMPORT_SOURCE_RATE = 1u << 2
};

/* Frames the importer writes by default: 1/30 s each, the glTF exporter's
 * convention and what the N64 runtime plays (docs/decisions.md, "Frames to
 * seconds"); every AnimGroup's frame_rate then says 30. With another
 * seconds_per_frame it says the nearest whole number of frames a second. */
#define NIFF_IMPORT_SECONDS_PER_FRAME (1.0 / 30.0)
#define NIFF_IMPORT_FRAME_RATE        30u
/* seconds_per_frame is at least this (at most 10^6 frames a second) ... */
#define NIFF_IMPORT_MIN_SECONDS_PER_FRAME 1e-6
/* ... and the last key's frame at most this: every key's frame is then an
 * exact float time (niff_pose_set_time takes a float frame). */
#define NIFF_IMPORT_MAX_FRAME 16777216u /* 2^24 */

/* opts.animation: every animation, one clip after another on the timeline
 * (docs/import.md, "Several clips"), at most NIFF_IMPORT_MAX_CLIPS of them. */
#define NIFF_IMPORT_ALL_ANIMATIONS 0xffffffffu
#define NIFF_IMPORT_MAX_CLIPS      256u

#define NIFF_IMPORT_DEFAULT_MIN_WEIGHT 1.0f /* percent */
#define NIFF_IMPORT_DEFAULT_MAX_NODES  4u
#define NIFF_IMPORT_MAX_NODES_LIMIT    16u

typedef struct niff_import_opts {
    uint32_t flags;           /* NIFF_IMPORT_* */
    float min_weight;         /* percent; weights below it are pruned. 0: 1 % */
    uint32_t max_nodes;       /* influences kept per vertex, 1..16. 0: 4 */
    uint32_t morph_table_num; /* 0: no MorphParts; else 9, 17, 33 or 65 */
    uint32_t animation;       /* which animation to import (default the first), or
                                 NIFF_IMPORT_ALL_ANIMATIONS */
    double seconds_per_frame; /* source seconds per NIFF frame, at least
                                 NIFF_IMPORT_MIN_SECONDS_PER_FRAME; 0: 1/30 s */
    size_t max_alloc;         /* bytes the model may take; 0: NIFF_DEFAULT_MAX_ALLOC */
    niff_allocator allocator; /* the importer's working memory and the model it returns (which
                                 keeps it, as niff_new_opts does; niff_free returns its blocks
                                 there); zero: the C library */
} niff_import_opts;

#define NIFF_IMPORT_NOTE_MAX 32
#define NIFF_IMPORT_NOTE_LEN 200

/* One imported animation on the NIFF timeline: frames first_frame ..
 * last_frame (its source time 0 at first_frame). */
typedef struct niff_import_clip {
    char name[48]; /* the animation's name, cut to 47 bytes */
    uint32_t animation;
    uint32_t first_frame, last_frame;
} niff_import_clip;

/* What niff_import made and what it changed or left out. */
typedef struct niff_import_report {
    uint32_t obj_num, null_obj_num; /* Objs in all; null Objs inserted for > 32 children */
    uint32_t tri_group_num, envelope_num;
    uint32_t full_weighted_part_num, weighted_part_num, morph_part_num;
    uint32_t vertex_num;                /* source vertices, all meshes */
    uint32_t envelope_vtx_num;          /* vertices in envelope parts (each counted once) */
    uint32_t envelope_tri_num, tri_num; /* EnvelopeTris, Tris */
    uint32_t mat_num, tex_num;
    uint32_t weight_num;               /* non-zero source weights */
    uint32_t pruned_weight_num;        /* below min_weight or beyond max_nodes */
    uint32_t renormalised_vtx_num;     /* vertices whose kept weights were rescaled */
    uint32_t bind_channel_node_num;    /* Objs whose rest pose differs from the bind pose */
    uint32_t animated_node_num;        /* Objs with animation channels */
    uint32_t anim_key_num;             /* channel keys written */
    uint32_t shape_key_num;            /* TriGroup shape keys written (morph targets) */
    uint32_t morph_target_num;         /* morph targets of the meshes, kept or not */
    uint32_t morph_target_dropped_num; /* of those, left out (a skinned mesh's) */
    double seconds_per_frame;          /* source seconds per NIFF frame used (0: no animation) */
    uint32_t frame_rate;   /* the AnimGroups' frame_rate: 1 / seconds_per_frame rounded */
    double anim_fit_error; /* largest channel fit error, in model-size units */
    double model_size;     /* bounding-box diagonal of the meshes at rest */
    uint32_t clip_num;     /* animations imported (0 or 1, or all of them) */
    niff_import_clip clip[NIFF_IMPORT_MAX_CLIPS];
    uint32_t note_num; /* notes made (at most NIFF_IMPORT_NOTE_MAX kept) */
    char note[NIFF_IMPORT_NOTE_MAX][NIFF_IMPORT_NOTE_LEN];
} niff_import_report;

/* Builds a NIFF 2.0 model from `scene`. opts may be NULL (defaults), report
 * may be NULL. Returns NULL with *err set when the description is invalid:
 * the path names the mesh, bone, node or key ("mesh[2](body).vertex[17]")
 * and the code is NIFF_E_IMPORT_* (docs/codes.md). Free with niff_free. */
niff_file *niff_import(const niff_import_scene *scene, const niff_import_opts *opts,
                       niff_import_report *report, niff_error *err);

#ifdef __cplusplus
}
#endif

#endif
