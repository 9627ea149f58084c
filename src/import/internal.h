/* The importer's shared state (internal): one niffi_import lives for one
 * niff_import call. Each file of src/import/ does one job on it:
 * validate.c checks the description, nodes.c makes the Obj hierarchy and
 * the bind pose, mesh.c the TriGroups, skin.c (with skin_group.c and
 * skin_parts.c, skin.h) the Envelopes, morph.c the MorphParts, material.c
 * the Mats and Texs, anim.c the channels, frames.c the frame they count,
 * shape.c the TriGroups' shape animation from morph targets. */
#ifndef NIFF_IMPORT_INTERNAL_H
#define NIFF_IMPORT_INTERNAL_H

#include "niff/build.h"
#include "niff/import.h"

#include "import/xform.h"

/* Per node: the description's nodes first, then the nodes the importer
 * adds (nodes.c): one per bone that names no node, and one per node that
 * holds both rigid and skinned meshes (the TriGroup needs a Shape of its own). */
typedef struct niffi_import_node {
    const char *name;
    uint32_t parent;                                 /* node index or NIFF_NONE */
    uint32_t obj;                                    /* its Obj */
    uint32_t child_obj_first, child_num, child_seen; /* null Objs for > 32 children (nodes.c) */
    uint32_t rigid_node; /* the node whose Obj gets this node's TriGroup */
    int is_bone, animated;
    double rest_local[16]; /* the description's transform */
    double rest_world[16];
    double bind_world[16]; /* from the bones' offsets where it is a bone, else parent · rest */
    double bind_local[16]; /* parent's bind world⁻¹ · bind_world: the Obj's STATIC Anim */
    niffi_trs bind_trs;
} niffi_import_node;

typedef struct niffi_import {
    const niff_import_scene *scene;
    niff_import_opts opts;      /* defaults filled in */
    niff_import_report *report; /* never NULL (a local one when the caller gave none) */
    niff_error *err;            /* never NULL */
    niff_file *f;
    niffi_import_node *node; /* node_num: the description's, then the added ones */
    uint32_t node_num;
    uint32_t *bone_node; /* per mesh, per bone (from bone_base): the node that moves it */
    uint32_t *bone_base; /* mesh -> its first entry in bone_node */
    uint32_t *mat_of;    /* material -> Mat index */
    uint32_t *tex_of;    /* image -> TexImg index (NIFF_NONE until used) */
    double size;         /* model size: diagonal of the bind-pose bounding box */
    const niff_import_animation *anim; /* the animation imported, or NULL (niffi_import_timing) */
    double frames_per_tick;            /* NIFF frames per tick of anim (1 without one) */
    niff_import_mesh *baked_mesh;      /* the meshes, skinned targets baked (shape.c), or NULL */
    niff_import_scene baked_scene;     /* the scene with baked_mesh */
    niff_import_animation clips;       /* --animation all: the merged clips (clips.c) */
    void *clip_block[8];               /* clips.c's memory */
} niffi_import;

/* Sets *im->err (path printf-style) and returns 0. */
int niffi_import_fail(niffi_import *im, niff_code code, const char *message, const char *path_fmt,
                      ...)
#if defined(__GNUC__) || defined(__clang__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* Adds a note to the report (what was changed or left out, and why). */
void niffi_import_note(niffi_import *im, const char *fmt, ...)
#if defined(__GNUC__) || defined(__clang__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* A NameList entry for a description name: bytes outside 0x21-0x7e become
 * '_', an empty or NULL name becomes `fallback` followed by `index`. NIFF_NONE
 * on failure (*im->err set). */
uint32_t niffi_import_name(niffi_import *im, const char *name, const char *fallback,
                           uint32_t index);

/* A mesh or bone name for error paths: the name cut to 40 bytes, or "". */
const char *niffi_import_label(const char *name, char buf[48]);

/* The rotation order for node i's Obj: XYZ unless one of its rotations
 * (bind, rest, animation keys) comes near gimbal lock there (anim.c). */
uint32_t niffi_import_rot_order(const niffi_import *im, uint32_t node);

/* mesh.c: the unit normal of triangle t; the mesh's normal of vertex v
 * (renormalised) or, for a mesh without normals, entry v of `smooth`, which
 * niffi_import_smooth_normals makes (area-weighted face normals; NULL when
 * the mesh has normals or memory runs out). */
void niffi_import_face_normal(const niff_import_mesh *m, uint32_t t, double n[3]);
void niffi_import_vertex_normal(const niff_import_mesh *m, const double *smooth, uint32_t v,
                                double n[3]);
double *niffi_import_smooth_normals(const niff_import_mesh *m, const niff_allocator *alloc);

/* morph.c: a WeightedPart over nodes a and b (either order) qualifies for
 * a MorphPart when one is the other's parent and the child only turns
 * about one axis relative to it, perpendicular to both nodes' X axes, to one
 * side (docs/import.md, "MorphParts"). */
typedef struct niffi_import_hinge {
    uint32_t node0, node1; /* node0 the parent: the tables are in its space */
    double axis[3];        /* unit hinge axis in node0's space */
    double side;           /* +1 or -1: the signed bend from node0's X axis to node1's */
    double psi_bind;       /* signed angle (radians) from node0's X axis to node1's at bind */
    double rel_bind[16];   /* node1's bind-pose transform in node0's space */
} niffi_import_hinge;

/* 1 when (a, b) qualifies, with *h filled; 0 with the reason in why. */
int niffi_import_morph_hinge(const niffi_import *im, uint32_t a, uint32_t b, niffi_import_hinge *h,
                             char why[160]);
/* node1's transform in node0's space when the axis-dot angle is theta. */
void niffi_import_morph_rel(const niffi_import_hinge *h, double theta, double rel[16]);

/* A source key this close (in frames) to a whole frame is on it. */
#define NIFFI_IMPORT_FRAME_EPS 1e-4

/* frames.c: the frame of animation `a` (opts.seconds_per_frame, its default
 * or the source's key rate) as NIFF frames per source tick; sets the
 * report's seconds_per_frame and frame_rate. 0 with *im->err set (E0206)
 * when there is no source rate or the last key lies beyond
 * NIFF_IMPORT_MAX_FRAME. */
int niffi_import_frames(niffi_import *im, uint32_t ai, const niff_import_animation *a,
                        double *frames_per_tick);
/* The latest key of `a` in ticks (0 without keys). */
double niffi_import_last_tick(const niff_import_animation *a);

/* anim.c: the T, R (unit quaternion w, x, y, z), S of a rest transform. */
void niffi_import_rest_trs(const double m[16], double t[3], double q[4], double s[3]);

/* clips.c: --animation all (docs/import.md, "Several clips"): every
 * animation one after another, merged into one (im->anim, frames_per_tick
 * 1), the clips listed in the report. niffi_import_clip_end is the whole
 * frame a clip whose last key is at `frame` ends on (frames.c's rounding). */
int niffi_import_clips(niffi_import *im);
uint32_t niffi_import_clip_end(double frame);
void niffi_import_free_clips(niffi_import *im);

/* anim.c: chooses the animation (im->anim) and its frame
 * (im->frames_per_tick, niffi_import_frames), with the notes about it. */
int niffi_import_timing(niffi_import *im);

/* A mesh of node `node` that goes into its TriGroup (mesh.c). */
static inline int niffi_import_is_rigid(const niff_import_mesh *m, uint32_t node)
{
    return m->node == node && m->bone_num == 0 && m->triangle_num > 0;
}

/* frames.c: the whole frames that carry keys at `time` (n times in ticks,
 * `stride` bytes apart, ascending): a key on a whole frame (within
 * NIFFI_IMPORT_FRAME_EPS) gives that frame, one between two frames both;
 * ascending, each once, clamped to 0 .. 2^32 - 2. out has room for 2n.
 * Returns the number written. */
uint32_t niffi_import_key_frames(const double *time, size_t stride, uint32_t n,
                                 double frames_per_tick, uint32_t *out);

/* shape.c: morph targets (docs/import.md, "Shape animation").
 * niffi_import_bake_skinned_targets gives skinned meshes with targets
 * their shape at the targets' default weights (in a copy of the scene's
 * meshes, freed by niffi_import_free_baked). niffi_import_rigid_shape is
 * node `node`'s rigid meshes at NIFF frame `frame`, in mesh.c's vertex
 * order (positions, unit normals); niffi_import_shape_frame the frame of
 * its TriGroup's key 0 (0 without animated weights), which the static
 * groups hold; niffi_import_shape_keys gives TriGroup `tri_group` the KEY
 * shape animation of the node's targets and im->anim's weights. */
int niffi_import_bake_skinned_targets(niffi_import *im);
void niffi_import_free_baked(niffi_import *im, const niff_import_scene *source);
int niffi_import_rigid_shape(niffi_import *im, uint32_t node, double frame, niff_vtx *vtx,
                             niff_vector *nv);
double niffi_import_shape_frame(const niffi_import *im, uint32_t node);
int niffi_import_shape_keys(niffi_import *im, uint32_t node, uint32_t tri_group);

int niffi_import_validate(niffi_import *im);
int niffi_import_nodes(niffi_import *im);
int niffi_import_materials(niffi_import *im);
int niffi_import_rigid_meshes(niffi_import *im);
int niffi_import_skins(niffi_import *im);
int niffi_import_animation(niffi_import *im);

#endif
