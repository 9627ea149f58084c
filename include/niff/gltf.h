/* Export to glTF 2.0: any NIFF 1.0 / 2.0 file as one .glb (binary, all in
 * one file) or .gltf (JSON with the buffer, images included, as a data URI).
 *
 *   niff_gltf *g = niff_gltf_export(f, NULL, &err);      // GLB, 30 frames a second
 *   if (!g) { fprintf(stderr, "%s\n", err.message); return 1; }
 *   fwrite(g->data, 1, g->size, out);
 *   printf("%u nodes, skin fit max %g\n", g->report.node_num, g->report.bind_max);
 *   niff_gltf_free(g);
 *
 * What goes where (docs/export.md): every Obj, ChainRoot, Joint and Effector
 * is a node, in the hierarchy niff_pose builds, its TRS the local transform
 * niff_pose gives at frame 0 (taken from the world matrices, so IK and
 * constraints are in it); every Shape is a mesh with one primitive per
 * material; Envelopes and ClusterShapes are skinned meshes (one root node
 * each) whose joints are the nodes their parts use, bound in the pose that
 * niff_bind_pose recovers; MorphParts and TriGroup shape animation are morph
 * targets; the animation samples every node at every frame; Cams are
 * cameras, Lights KHR_lights_punctual lights. The report says what was left
 * out or approximated. Binary data is little-endian on every host. */
#ifndef NIFF_GLTF_H
#define NIFF_GLTF_H

#include <stddef.h>
#include <stdint.h>

#include "niff/eval.h"
#include "niff/niff.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
    NIFF_GLTF_GLB = 0, /* binary glTF: JSON and buffer in one file (default) */
    NIFF_GLTF_JSON = 1 /* .gltf: the buffer as a base64 data URI */
};

enum {
    NIFF_GLTF_NO_ANIMATION = 1u << 0,  /* only the rest pose (frame 0) */
    NIFF_GLTF_NO_IMAGES = 1u << 1,     /* no PNG images (textures are left out) */
    NIFF_GLTF_NO_IK = 1u << 2,         /* NIFF_POSE_NO_IK */
    NIFF_GLTF_NO_CONSTRAINTS = 1u << 3 /* NIFF_POSE_NO_CONSTRAINTS */
};

/* NIFF frames to glTF seconds unless the options or the file say otherwise:
 * the N64 runtime plays one key unit per 1/30 s (docs/decisions.md). */
#define NIFF_GLTF_DEFAULT_SECONDS_PER_FRAME (1.0f / 30.0f)
/* The file says otherwise where every AnimGroup states the same frame_rate
 * in this range (frames a second; 0 and 1 mean "unset", as in the real SDK
 * files; the upper bound is the importer's, 10^6 a second). */
#define NIFF_GLTF_MIN_FRAME_RATE 2u
#define NIFF_GLTF_MAX_FRAME_RATE 1000000u

/* Where the report's seconds_per_frame came from. */
enum {
    NIFF_GLTF_RATE_DEFAULT = 0, /* 1/30 s: the file states no one plausible rate */
    NIFF_GLTF_RATE_FILE = 1,    /* 1 / the frame_rate every AnimGroup states */
    NIFF_GLTF_RATE_OPTION = 2   /* niff_gltf_opts.seconds_per_frame (--fps) */
};
#define NIFF_GLTF_DEFAULT_MAX_SAMPLES ((uint32_t)1 << 22)

typedef struct niff_gltf_opts {
    uint32_t format; /* NIFF_GLTF_GLB (0) or NIFF_GLTF_JSON */
    uint32_t flags;  /* NIFF_GLTF_* */
    /* 0: 1 / the file's frame_rate where every AnimGroup states the same
     * one from NIFF_GLTF_MIN_FRAME_RATE to _MAX_, else
     * NIFF_GLTF_DEFAULT_SECONDS_PER_FRAME */
    float seconds_per_frame;
    uint32_t lod;        /* LOD level that keeps its geometry (0: the nearest) */
    niff_eval_opts eval; /* MorphPart angle convention and interpolation */
    size_t max_alloc;    /* bytes the export may hold; 0: NIFF_DEFAULT_MAX_ALLOC */
    /* node samples (nodes x frames) the animation may take before it samples
     * every k-th frame only; 0: NIFF_GLTF_DEFAULT_MAX_SAMPLES */
    uint32_t max_samples;
    niff_allocator allocator; /* zero: the C library; the result keeps it */
} niff_gltf_opts;

/* How far one WeightedPart's weights were from summing to 100 %. */
typedef struct niff_gltf_weight_sum {
    uint32_t envelope, part; /* Envelope index, WeightedPart index */
    float min_sum, max_sum;  /* over its vertices, as stored (1 = 100 %) */
    uint32_t off_num;        /* vertices whose sum is off by more than 0.001 */
} niff_gltf_weight_sum;

#define NIFF_GLTF_NOTE_MAX 96

typedef struct niff_gltf_report {
    /* what was written */
    uint32_t node_num, mesh_num, primitive_num, material_num, texture_num, image_num;
    uint32_t skin_num, joint_num, morph_target_num, camera_num, light_num;
    /* Envelopes no glTF skin reproduces (their WeightedPart copies stay
     * apart in the bind pose): written as the mesh niff pose deforms, one
     * morph target a frame, with a note */
    uint32_t baked_mesh_num;
    uint32_t animation_channel_num, vertex_num, triangle_num;
    /* time: frames first .. last, sampled every frame_step frames */
    uint32_t frame_first, frame_last, frame_step, frame_num;
    float seconds_per_frame;
    uint32_t rate_source; /* NIFF_GLTF_RATE_*: where seconds_per_frame came from */
    /* the skin fit (niff_bind_pose_recover): distance between the per-node
     * copies of the WeightedPart vertices under the bind pose, max and RMS,
     * absolute and relative to bind_model_size (the diagonal of the envelope
     * vertices' bounding box); frame0_* the same under the frame-0 pose */
    uint32_t bind_pair_num; /* pairs of copies measured */
    float bind_max, bind_rms, bind_max_relative, bind_rms_relative, bind_model_size;
    float frame0_max, frame0_rms;
    /* the diagonal of the bounding box of every exported vertex at frame 0 */
    float model_size;
    /* nodes whose transform relative to their parent is not a TRS at some
     * frame (shear): they hang under the scene root with their world
     * transform; non_trs_max is the worst difference left between a matrix
     * and the TRS written (0 when every world transform is a TRS) */
    uint32_t non_trs_node_num;
    float non_trs_max;
    /* ambient light (glTF has none): the sum of the Lights' ambient colours */
    uint32_t has_ambient;
    float ambient[3];
    uint32_t weight_sum_num;
    niff_gltf_weight_sum *weight_sum; /* one per WeightedPart */
    /* what was dropped or approximated, and why */
    uint32_t note_num, note_count; /* kept (at most NIFF_GLTF_NOTE_MAX), made */
    char note[NIFF_GLTF_NOTE_MAX][192];
} niff_gltf_report;

typedef struct niff_gltf {
    uint8_t *data; /* the .glb or .gltf file */
    size_t size;
    niff_gltf_report report;
    niff_allocator allocator_; /* internal: what the result was allocated with */
} niff_gltf;

/* Exports `f`. NULL with *err set when memory runs out, a limit is hit
 * (NIFF_E_LIMIT_ALLOC) or the options are invalid (NIFF_E_INVALID_ARGUMENT);
 * problems in the file are notes in the report, not failures. */
niff_gltf *niff_gltf_export(const niff_file *f, const niff_gltf_opts *opts, niff_error *err);

void niff_gltf_free(niff_gltf *g);

/* 1 when this build can write PNG images (libspng). */
int niff_gltf_has_png(void);

#ifdef __cplusplus
}
#endif

#endif
