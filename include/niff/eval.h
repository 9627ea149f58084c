/* Evaluating a NIFF file: node transforms (pose) and Envelope skinning.
 *
 *   niff_pose *pose = niff_pose_create(f, NULL, &err);        // the file's pose: time 0
 *   niff_pose_set_time(pose, 12.0f);                           // or any frame
 *   niff_pose_set_rotate(pose, niff_node_find(f, "elbow"), r); // override a node
 *   niff_pose_update(pose);                                    // pose->world[] is ready
 *
 *   niff_compiled_envelope *env = niff_envelope_compile(f, 0, NULL, &err);  // once
 *   float *out = malloc(niff_envelope_output_floats(env) * sizeof(float));
 *   niff_envelope_evaluate(env, pose->world, out);             // per frame: no allocation
 *   const niff_eval_part *p = &env->part[0];
 *   printf("%g %g %g\n", out[p->x], out[p->y], out[p->z]);     // vertex 0 of part 0
 *
 * Conventions (docs/eval.md, docs/decisions.md):
 *  - Matrices are 3x4, row-major, for column vectors: m[r][c], translation in
 *    column 3, implicit last row (0 0 0 1). A point maps to M·p; in A·B the
 *    matrix B applies first. Column c of a node's world matrix is its axis c
 *    (scaled).
 *  - Nodes are posed as Nintendo's N64 runtime posed them (docs/eval.md):
 *    each node's Translate, then its rotations about the local X, Y, Z axes
 *    in the order anim_rot_mtx_order names (XYZ: X first, R = Rz·Ry·Rx),
 *    then its scale, on the state its parent hands down; then constraints,
 *    billboards and two-bone IK. Angles are radians, as in the file.
 *  - Time is in frames, the unit of the file's keys (key, next_key); the
 *    AnimGroup's frame_rate is not applied, and times outside the keys clamp
 *    to the first / last key.
 *
 * The nodes an envelope can name (Obj, ChainRoot, Joint, Effector) share one
 * flat numbering, the node id: the Objs first (id = Obj index), then the
 * ChainRoots, the Joints and the Effectors, each in list order. */
#ifndef NIFF_EVAL_H
#define NIFF_EVAL_H

#include <stddef.h>
#include <stdint.h>

#include "niff/model.h"
#include "niff/niff.h"

#ifdef __cplusplus
extern "C" {
#endif

/* 3x4 affine matrix, conventions above. */
typedef struct niff_mat34 {
    float m[3][4];
} niff_mat34;

/* ---- nodes ----------------------------------------------------------------- */

/* Number of nodes: obj_num + chain_root_num + joint_num + effector_num. */
uint32_t niff_node_num(const niff_file *f);

/* Node id of element `index` of the list `kind` names: NIFF_TAG_OBJ_LIST,
 * NIFF_TAG_CHAIN_ROOT_LIST, NIFF_TAG_JOINT_LIST or NIFF_TAG_EFFECTOR_LIST
 * (the values of the file's kind_of_* fields). NIFF_NONE when the kind is
 * not one of these or the index is out of range. */
uint32_t niff_node_id(const niff_file *f, uint32_t kind, uint32_t index);

/* The list tag of node `node` (one of the four above), and its index in
 * that list in *index (may be NULL). NIFF_NONE for an id out of range. */
uint32_t niff_node_kind(const niff_file *f, uint32_t node, uint32_t *index);

/* The node's name from the NameList, or "" when its name index is out of
 * range. Never NULL. */
const char *niff_node_name(const niff_file *f, uint32_t node);

/* Short kind word: "obj", "chain_root", "joint", "effector" ("" when out of
 * range). */
const char *niff_node_kind_name(const niff_file *f, uint32_t node);

/* Finds a node by "obj:I", "chain_root:I", "joint:I", "effector:I" (I
 * decimal), or else by its name (the first node in id order with that name).
 * NIFF_NONE when nothing matches. */
uint32_t niff_node_find(const niff_file *f, const char *spec);

/* ---- pose: node transforms ------------------------------------------------- */

/* A node's own steps, as sampled from its AnimGroup (docs/eval.md, "Local
 * transform"): translate, then rotate_matrix · R(rotate, anim_rot_mtx_order),
 * then the two scales. `scale` is the classical scale (the ClassicalScale
 * channel): it scales the node's axes, and a rotated child inherits it as a
 * matrix product does (with shear). `unique_scale` (the NIFF 1.0 Anim scale
 * and the UniqueScale channel) is the runtime's per-axis scale: it scales the
 * node's geometry and is handed down to children per local axis, without
 * shear. rotate_matrix is the identity unless the NIFF 2.0 RotateAxis /
 * OrientationXY channels are used. */
typedef struct niff_local_transform {
    float translate[3];
    float rotate[3]; /* radians about the local X, Y, Z axes */
    uint32_t anim_rot_mtx_order;
    float rotate_matrix[3][3];
    float scale[3];
    float unique_scale[3];
} niff_local_transform;

enum {
    /* Evaluate IK chains forward from the Joints' own animation instead of
     * solving them for the Effector (docs/eval.md, "IK"). */
    NIFF_POSE_NO_IK = 1u << 0,
    /* Ignore the NIFF 2.0 constraints (each node keeps its own channels;
     * IK goals are the Effectors' translations, planes the ChainRoots' Z). */
    NIFF_POSE_NO_CONSTRAINTS = 1u << 1,
    /* Billboards keep their own rotation instead of facing their target. */
    NIFF_POSE_NO_BILLBOARDS = 1u << 2
};

typedef struct niff_pose_opts {
    uint32_t flags;           /* NIFF_POSE_* */
    size_t max_alloc;         /* bytes the pose may take; 0: NIFF_DEFAULT_MAX_ALLOC */
    niff_allocator allocator; /* zero: the C library; the pose keeps it */
} niff_pose_opts;

/* Override bits (niff_pose.override_mask): a channel set by the caller,
 * which niff_pose_set_time keeps. */
enum {
    NIFF_POSE_OVERRIDE_TRANSLATE = 1u << 0,
    NIFF_POSE_OVERRIDE_ROTATE = 1u << 1,
    NIFF_POSE_OVERRIDE_SCALE = 1u << 2
};

/* Node transforms of one file. Plain data: read `world` after
 * niff_pose_update; `local` may also be changed directly before an update
 * (the setters below also mark the override so that a later
 * niff_pose_set_time keeps it, and so that an IK chain whose Joint rotation
 * is overridden is evaluated forward). The pose refers to the niff_file it
 * was made from, which must outlive it and not change. */
typedef struct niff_pose {
    const niff_file *file;
    uint32_t node_num;
    uint32_t flags;              /* NIFF_POSE_* from the options */
    float time;                  /* frame last sampled */
    niff_local_transform *local; /* node_num */
    uint32_t *override_mask;     /* node_num, NIFF_POSE_OVERRIDE_* */
    /* The hierarchy, from obj_child_link, obj_lod_link, obj_chain_root_link,
     * the IK links and the IK nodes' obj_index, then obj_parent_link for
     * Objs nothing else places (spec R13). NIFF_NONE for a root. */
    uint32_t *parent; /* node_num */
    /* World matrix of each node: its geometry matrix, the one the envelope
     * vertices bound to the node use (unique and classical scale included). */
    niff_mat34 *world; /* node_num */
    /* Problems met while building the hierarchy (cycles, a node with two
     * parents, an unknown rotation order, an unsupported IK chain, ...), as
     * warnings (severity NIFF_SEVERITY_WARNING, whatever their code's usual
     * severity), in the order found; freed by niff_pose_free. */
    niff_diag_list warnings;
    struct niffi_pose *internal_;
} niff_pose;

/* Builds the hierarchy, samples the animation at time 0 (the file's own
 * pose) and updates the world matrices. Problems in the file's links become
 * warnings in the pose, never failures; NULL with *err set only when memory
 * runs out (NIFF_E_OUT_OF_MEMORY, also for the warnings) or f is NULL. */
niff_pose *niff_pose_create(const niff_file *f, const niff_pose_opts *opts, niff_error *err);

/* Samples every node's AnimGroup at `frame` into pose->local, keeping the
 * overridden channels; does not update world (call niff_pose_update). The
 * cost does not grow with the frame: a segment is found by binary search
 * over the keys that niff_pose_create found in ascending order (a list
 * whose keys go back in time is scanned past that point, with the same
 * result). Keys moved out of order after the pose was made need a new pose. */
void niff_pose_set_time(niff_pose *pose, float frame);

/* Override one channel of a node's local transform. Returns 1, or 0 (nothing
 * changed) when `node` is out of range. Rotation in radians about the node's own X, Y, Z axes,
 * applied in its own anim_rot_mtx_order; it replaces the file's rotation, including any RotateAxis
 * / OrientationXY channel (rotate_matrix becomes the identity). niff_pose_set_scale sets
 * `unique_scale` (the NIFF 1.0 kind) and resets the classical `scale` to 1. An Effector's
 * translation is its chain's goal, never an offset. */
int niff_pose_set_translate(niff_pose *pose, uint32_t node, const float translate[3]);
int niff_pose_set_rotate(niff_pose *pose, uint32_t node, const float radians[3]);
int niff_pose_set_scale(niff_pose *pose, uint32_t node, const float scale[3]);

/* Override a two-bone chain's goal, or the point its bend plane passes
 * through (the UpVector rule with this point as the up object, whatever
 * plane rule the file gives), in world space. `node` is any node of the
 * chain: its ChainRoot, a Joint or the Effector. Returns 1, or 0 (nothing
 * changed) when node is not part of a chain the solver handles. Kept by
 * niff_pose_set_time like the other overrides. */
int niff_pose_set_ik_goal(niff_pose *pose, uint32_t node, const float goal[3]);
int niff_pose_set_ik_up(niff_pose *pose, uint32_t node, const float point[3]);

/* Forget every override (the next niff_pose_set_time restores the file). */
void niff_pose_clear_overrides(niff_pose *pose);

/* Computes pose->world from pose->local: every node after its parent and
 * its targets, its own steps, then billboard, constraints and the two-bone
 * chains (docs/eval.md). No allocation. A node whose local transform and
 * overrides are what the last update read and whose parent and targets did
 * not move is not computed again: its world matrix stays as that update
 * wrote it (the same result, bit for bit). */
void niff_pose_update(niff_pose *pose);

void niff_pose_free(niff_pose *pose);

/* ---- IK ------------------------------------------------------------------------ */

/* The two-bone solver of the N64 runtime (docs/eval.md, "IK"), in world
 * space relative to Joint0's origin. */
typedef struct niff_ik_solution {
    float knee[3];     /* Joint1's origin */
    float end[3];      /* the end of the second bone: where the Effector sits */
    float axes0[3][3]; /* Joint0's unit axes as columns: X towards the knee, Y, Z */
    float axes1[3][3]; /* Joint1's: X along the second bone, Y, the same Z */
    int reached;       /* end == goal (to 1e-5 of the chain's length) */
} niff_ik_solution;

/* e = goal − Joint0's origin; w = the plane vector: the bend plane's normal
 * Z is w made perpendicular to e, and the knee lies towards Y' = w × e
 * (away from it when flip is set: Joint1 NIFF2_JOINT_DOWN). l0, l1: the bone
 * lengths. With h² = max(0, (2(l0²+l1²) − |e|² − (l0²−l1²)²/|e|²)/4), the
 * knee is sqrt(l0² − h²)·ê ± h·Ŷ'. A goal out of reach gives the chain
 * straight at it, one too close the chain folded towards it. w along e is
 * replaced by some perpendicular. Returns `reached`; 0 also when the input
 * has no direction at all (out zeroed). */
int niff_ik_two_bone(const float e[3], const float w[3], float l0, float l1, int flip,
                     niff_ik_solution *out);

/* ---- bind pose ------------------------------------------------------------------ */

/* A WeightedPart stores each vertex once per affected node, in that node's
 * space, all taken from the one pose the skin was bound in: under the bind
 * pose's world matrices the per-node copies of a vertex coincide. How far
 * apart they are under some matrices measures how far those matrices are
 * from the bind pose (docs/eval.md, "Bind pose"). */
typedef struct niff_copy_spread {
    /* Pairs of copies measured: for every WeightedPart vertex of every
     * envelope, every pair of its per-node copies. 0: no WeightedPart. */
    uint64_t pair_num;
    double max, rms; /* distance between the two copies of a pair */
    /* The same over the pairs whose two weights are both above 0 (the
     * copies the blend really mixes). */
    uint64_t weighted_pair_num;
    double weighted_max, weighted_rms;
    /* Diagonal of the bounding box of every envelope vertex under the same
     * matrices (each FullWeightedPart vertex, each WeightedPart copy), and
     * max / rms divided by it (0 when it is 0). */
    double model_size;
    double max_relative, rms_relative;
} niff_copy_spread;

typedef struct niff_copy_spread_opts {
    size_t max_alloc;         /* bytes the measure may request; 0: NIFF_DEFAULT_MAX_ALLOC */
    niff_allocator allocator; /* zero: the C library; the working memory of the measure */
} niff_copy_spread_opts;

/* The spread of the WeightedPart copies of every envelope of f under the
 * world matrices `world` (niff_node_num(f) of them, e.g. pose->world); opts
 * may be NULL (defaults). Returns 0, or -1 with *err set (err may be NULL):
 * an envelope that does not compile (niff_envelope_compile's errors), out of
 * memory. */
int niff_copy_spread_measure(const niff_file *f, const niff_mat34 *world,
                             const niff_copy_spread_opts *opts, niff_copy_spread *out,
                             niff_error *err);

/* Where a node's bind-pose matrix came from (niff_bind_pose.source). */
typedef enum niff_bind_source {
    /* In no WeightedPart: its world matrix in the reference pose (frame
     * niff_bind_opts.frame, normally 0). */
    NIFF_BIND_SOURCE_POSE = 0,
    /* The anchor of its group of WeightedPart nodes (nodes linked by sharing
     * a WeightedPart): the group's node nearest the hierarchy's root (the
     * lowest id among equals) keeps its reference-pose matrix, which fixes
     * the placement of the whole group. */
    NIFF_BIND_SOURCE_ANCHOR = 1,
    /* Fitted to the copies as an affine matrix (the default). */
    NIFF_BIND_SOURCE_AFFINE = 2,
    /* Fitted as a rotation and translation: NIFF_BIND_RIGID was asked for,
     * or the group's copies do not determine an affine fit (e.g. all on one
     * plane). */
    NIFF_BIND_SOURCE_RIGID = 3
} niff_bind_source;

enum {
    /* Fit rotations and translations only (no scale, no shear). */
    NIFF_BIND_RIGID = 1u << 0
};

typedef struct niff_bind_opts {
    uint32_t flags; /* NIFF_BIND_* */
    /* The reference pose, for the anchors and the nodes in no WeightedPart:
     * the world matrices of `reference` as last updated (a pose of the same
     * file, overrides and all), or, when it is NULL, frame `frame` (0 = the
     * file's own pose) under the pose options `pose` (zero = the defaults of
     * niff_pose_create). pose.allocator also serves the recovery and its
     * result. */
    const niff_pose *reference;
    float frame;
    niff_pose_opts pose;
} niff_bind_opts;

/* Every node's bind-pose world matrix, recovered from the envelope data: per
 * group of nodes that share WeightedParts, the matrices minimising the sum
 * of squared distances between the copies of every vertex (least squares
 * over all parts of all envelopes at once, with the anchor's matrix held),
 * and the reference pose for the rest. */
typedef struct niff_bind_pose {
    uint32_t node_num; /* niff_node_num() */
    niff_mat34 *world; /* node_num: the bind-pose world matrix (geometry matrix) */
    uint32_t *source;  /* node_num: niff_bind_source */
    uint32_t *anchor;  /* node_num: the anchor of the node's group (itself for
                          an anchor), NIFF_NONE for NIFF_BIND_SOURCE_POSE */
    /* node_num: RMS distance of the node's copies from the mean of the other
     * copies of the same vertices, at the bind pose; 0 for a node in no
     * WeightedPart. */
    double *node_rms;
    niff_copy_spread spread;    /* of the copies at the bind pose */
    niff_copy_spread reference; /* of the copies at the reference pose */
    struct niffi_bind_pose *internal_;
} niff_bind_pose;

/* Recovers the bind pose of f (opts NULL = defaults). NULL with *err set
 * (err may be NULL): f NULL or a reference pose of another file (E0206), an
 * envelope that does not compile
 * (niff_envelope_compile's errors, e.g. E0443 for an external node), out of
 * memory. A file without WeightedParts gives the reference pose, every
 * source NIFF_BIND_SOURCE_POSE. */
niff_bind_pose *niff_bind_pose_recover(const niff_file *f, const niff_bind_opts *opts,
                                       niff_error *err);

void niff_bind_pose_free(niff_bind_pose *bind);

/* ---- Envelope evaluation ------------------------------------------------------ */

typedef enum niff_morph_angle {
    /* NVF runtime: acos(x̂0 · x̂1) of the two nodes' world X axes; straight
     * limb = 0°. The default (docs/decisions.md). */
    NIFF_MORPH_ANGLE_AXIS_DOT = 0,
    /* Spec appendix figure: the angle at the joint between the bones,
     * angle(−x̂0, x̂1) = 180° − axis-dot; straight limb = 180°. */
    NIFF_MORPH_ANGLE_INTERIOR = 1
} niff_morph_angle;

typedef enum niff_morph_interp {
    NIFF_MORPH_INTERP_LINEAR = 0, /* blend the two neighbouring table entries (default) */
    NIFF_MORPH_INTERP_NEAREST = 1 /* the nearest entry (halves round up) */
} niff_morph_interp;

/* Instruction-set level of the evaluation kernels. One build carries every
 * level its compiler and CPU family allow (x86: SSE2, AVX2 + FMA,
 * AVX-512F, picked by cpuid when the envelope is compiled); other CPUs run
 * the portable C kernels. All levels agree to 1e-6 relative. */
typedef enum niff_simd {
    /* The level niff_simd_select chose, else the best this CPU runs. */
    NIFF_SIMD_AUTO = 0,
    NIFF_SIMD_PORTABLE = 1, /* plain C, as the compiler vectorises it */
    NIFF_SIMD_SSE2 = 2,
    NIFF_SIMD_AVX2 = 3, /* AVX2 and FMA */
    NIFF_SIMD_AVX512 = 4
} niff_simd;

/* The level every later compile that asks for NIFF_SIMD_AUTO gets (a level
 * this build or CPU lacks gives the best one below it); NIFF_SIMD_AUTO, or
 * anything not a level, goes back to the best this CPU runs. Process-wide:
 * call it before other threads compile. The library reads no environment
 * variable; the niff tool and the tests pass their NIFF_SIMD through this. */
void niff_simd_select(niff_simd level);

/* The level a name gives: "portable", "sse2", "avx2", "avx512"; anything
 * else (or NULL) gives NIFF_SIMD_AUTO. */
niff_simd niff_simd_parse(const char *name);

enum {
    /* Evaluate every WeightedPart from its per-node copies as stored, also
     * where one copy and a fixed transform per node reproduce them (which
     * halves the bytes read at 4 nodes; docs/decisions.md, "Consistent
     * copies"). */
    NIFF_EVAL_PER_NODE_COPIES = 1u << 0
};

typedef struct niff_eval_opts {
    uint32_t morph_angle;     /* niff_morph_angle; 0 = NIFF_MORPH_ANGLE_AXIS_DOT */
    uint32_t morph_interp;    /* niff_morph_interp; 0 = linear */
    size_t max_alloc;         /* bytes the compiled envelope may take; 0: NIFF_DEFAULT_MAX_ALLOC */
    niff_allocator allocator; /* zero: the C library; the compiled envelope keeps it */
    /* niff_simd; 0 = auto. A level this build or CPU lacks gives the best
     * one below it: niff_compiled_envelope.simd says which runs. */
    uint32_t simd;
    uint32_t flags; /* NIFF_EVAL_* */
} niff_eval_opts;

/* niff_eval_part.flags */
enum {
    /* A WeightedPart whose per-node copies are one copy moved by a fixed
     * transform per node: evaluated from that one copy, with each node's
     * matrix times its copy transform. */
    NIFF_EVAL_PART_ONE_COPY = 1u << 0
};

/* One part of a compiled envelope and where evaluate writes its results.
 * Offsets count floats from the start of the output buffer; every array
 * starts at a multiple of 16 floats, so with a 64-byte aligned buffer every
 * array is 64-byte aligned. The floats between the end of one array and
 * the start of the next are working space: evaluate overwrites them. */
typedef struct niff_eval_part {
    uint32_t kind;  /* NIFF_TAG_FULL_WEIGHTED_PART, _WEIGHTED_PART or _MORPH_PART */
    uint32_t index; /* among the envelope's parts of that kind */
    uint32_t name_index;
    /* Positions: the part's VtxGroup (WeightedPart: the length of its
     * aligned per-node VtxGroups; MorphPart: of one table entry), in world
     * space. Position i is vertex i, i.e. EnvelopeVtx.vtx_index. */
    uint32_t vtx_num;
    /* Normals: the part's VtxNvGroup, indexed independently by
     * EnvelopeVtx.vtx_nv_index (R10); 0 when the part has none. Unit length
     * (or 0 0 0 for a zero input). */
    uint32_t nv_num;
    /* The nodes (ids) the part uses: 1 for a FullWeightedPart, node0 and
     * node1 for a MorphPart, the affected nodes of a WeightedPart. */
    uint32_t node_num;
    const uint32_t *node;
    size_t x, y, z;    /* vtx_num floats each */
    size_t nx, ny, nz; /* nv_num floats each */
    size_t angle;      /* MorphPart: the angle used, degrees (after the convention); else 0 */
    uint32_t flags;    /* NIFF_EVAL_PART_* */
} niff_eval_part;

/* An envelope compiled into flat structure-of-arrays buffers; independent
 * of the niff_file after niff_envelope_compile returns. Read-only while
 * evaluating, so one compiled envelope may be evaluated by several threads
 * at once, each with its own output buffer. */
typedef struct niff_compiled_envelope {
    uint32_t envelope_index;
    /* Matrices evaluate reads: niff_node_num() of the file, indexed by node id. */
    uint32_t node_num;
    niff_eval_opts opts;
    uint32_t simd; /* the kernels' level (niff_simd, never NIFF_SIMD_AUTO) */
    uint32_t full_weighted_part_num, weighted_part_num, morph_part_num;
    /* Every part: the FullWeightedParts, then the WeightedParts, then the
     * MorphParts, each in file order. */
    uint32_t part_num;
    const niff_eval_part *part;
    /* Floats the output buffer holds: the results, then working space. */
    size_t output_floats;
    struct niffi_compiled_envelope *internal_;
} niff_compiled_envelope;

/* Checks envelope `envelope_index` and copies what evaluation needs into
 * flat buffers, and picks the kernels (opts->simd). Errors (NULL, *err set, err may be NULL): an
 * index out of range (E04xx with the field path), per-node or per-table groups that are not aligned
 * (E0503, E0504, E0508), table_num not 9/17/33/65 (E0502), a kind_of_* that is not a node list
 * (E0441), an external node (E0443: not supported), out of memory. */
niff_compiled_envelope *niff_envelope_compile(const niff_file *f, uint32_t envelope_index,
                                              const niff_eval_opts *opts, niff_error *err);

/* Floats the output buffer of niff_envelope_evaluate needs (= output_floats). */
size_t niff_envelope_output_floats(const niff_compiled_envelope *env);

/* The part of `kind` (NIFF_TAG_*_PART) and index, or NULL. */
const niff_eval_part *niff_envelope_part(const niff_compiled_envelope *env, uint32_t kind,
                                         uint32_t index);

/* Deforms every part: node_world[id] is the world matrix of node id
 * (env->node_num of them, e.g. pose->world); `out` holds output_floats
 * floats and must not overlap node_world. Writes the positions, normals and
 * morph angles at the offsets of env->part[]. No allocation, no checks.
 * The working space keeps each node's matrices for the next call with the
 * same buffer: a node whose world matrix is unchanged (bit for bit) keeps
 * its normal matrix. A buffer last used by another envelope is recognised;
 * one whose working space the caller wrote into is not. */
void niff_envelope_evaluate(const niff_compiled_envelope *env, const niff_mat34 *node_world,
                            float *out);

/* A caller's job system: runs task(task_ctx, i) once for every i in
 * [0, task_num), in any order and on any threads, and returns when all
 * have finished (after them in the memory order too, as a join does). */
typedef void (*niff_task_fn)(void *task_ctx, uint32_t index);
typedef void (*niff_parallel_for_fn)(void *user, uint32_t task_num, niff_task_fn task,
                                     void *task_ctx);

typedef struct niff_eval_parallel {
    uint32_t task_num; /* pieces to cut the work into, of about equal cost; 0 = 1 */
    /* NULL: the tasks run one after another in the calling thread */
    niff_parallel_for_fn parallel_for;
    void *user; /* passed to parallel_for */
} niff_eval_parallel;

/* niff_envelope_evaluate with the parts (and the vertices of large parts)
 * split into par->task_num tasks that par->parallel_for runs: first the
 * calling thread prepares the node matrices (in out's working space), then
 * the tasks deform disjoint pieces. Same results as niff_envelope_evaluate;
 * par may be NULL (one task). No allocation. */
void niff_envelope_evaluate_parallel(const niff_compiled_envelope *env,
                                     const niff_mat34 *node_world, float *out,
                                     const niff_eval_parallel *par);

void niff_envelope_free(niff_compiled_envelope *env);

/* The VtxColorGroup to take a WeightedPart's vertex colours from: the first
 * per-node weight_vtx_color_group_index whose group is non-empty (real files
 * may fill only one, R11); NIFF_NONE if none is. */
uint32_t niff_weighted_part_vtx_color_group(const niff_file *f, const niff_weighted_part *part);

#ifdef __cplusplus
}
#endif

#endif
