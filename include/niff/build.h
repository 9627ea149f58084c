/* Building a model from nothing: for importers, examples and tests.
 *
 *   niff_error err;
 *   niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
 *   uint32_t name = niff_add_name(f, "shoulder", &err);
 *   uint32_t obj = niff_add_obj(f, name, NIFF_NONE, NULL, &err);
 *   ...
 *   niff_write_file(f, "out.niff", NULL, &err);
 *   niff_free(f);
 *
 * Every niff_add_* function appends one element to its list and returns the
 * element's index (its this_*_index), or NIFF_NONE with *err set (err may be
 * NULL) when an argument is out of range or memory runs out. A failed call
 * leaves the model as it was. All memory belongs to the model, comes from
 * the allocator it was made with (niff_new_opts) and is released by
 * niff_free().
 *
 * The builder fills every field it does not take as an argument with a
 * documented default: NIFF_NONE for "none" links and external references,
 * 0 for counts and flags. Size fields are left 0; niff_write_* computes
 * them. After building, any field may still be changed directly (the model
 * is plain data), but arrays must only be grown through these functions:
 * each array the builder appends to keeps room for the next power of two
 * of its count, so appends are amortised O(1) without a capacity field.
 * For the same reason the add functions refuse a model that was read from a
 * file (file_header.file_size != 0): its arrays have no spare room. An array
 * holds at most NIFF_DEFAULT_MAX_COUNT elements (what the reader accepts by
 * default), and the model at most max_alloc bytes (niff_build_opts; by
 * default NIFF_DEFAULT_MAX_ALLOC): a call that would go over it fails with
 * NIFF_E_LIMIT_ALLOC, one whose allocator fails with NIFF_E_OUT_OF_MEMORY.
 *
 * References are checked when they are made, so build in dependency order:
 * names and groups first, then the parts and elements that use them. */
#ifndef NIFF_BUILD_H
#define NIFF_BUILD_H

#include <stdint.h>

#include "niff/model.h"
#include "niff/niff.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The version word of files written by niff: creator code 0x7f ("niff"),
 * tool code 0, then the NIFF version (NIFF_VERSION_1_0 or NIFF_VERSION_2_0).
 * NIFF_BUILD_VERSION(NIFF_VERSION_2_0) == 0x7f000200. */
#define NIFF_BUILD_CREATOR 0x7fu
#define NIFF_BUILD_TOOL    0x00u
#define NIFF_BUILD_VERSION(niff_version) \
    ((NIFF_BUILD_CREATOR << 24) | (NIFF_BUILD_TOOL << 16) | ((uint32_t)(niff_version)&0xffffu))

/* The values the builder writes (NIFF_OBJ_STATE_ACTIVE, NIFF_SHAPE_TYPE_ZB, ...) are
 * spec constants: niff/model.h has them. */

/* ---- the model ----------------------------------------------------------- */

/* Options of a new model; all-zero (or NULL) means the defaults. */
typedef struct niff_build_opts {
    size_t max_alloc;         /* bytes the model's arena may request; 0: NIFF_DEFAULT_MAX_ALLOC */
    niff_allocator allocator; /* zero: the C library. The model keeps it: every block the
                                 builder adds to it comes from it, niff_free returns them */
} niff_build_opts;

/* An empty, valid model of `version` (low 16 bits NIFF_VERSION_1_0 or
 * NIFF_VERSION_2_0; use NIFF_BUILD_VERSION for our creator code). It has a
 * FileHeader, the SceneList with its SceneHeader (scene_cfg 0 = NTSC, no
 * links) and every list of that version, empty, in the canonical order
 * (list_order: NIFF_LIST_SCENE .. NIFF_LIST_NAME for NIFF 1.0, all 28 lists
 * for NIFF 2.0). The scene needs a name, so NameList holds one Name, index 0,
 * "scene" (rename it with niff_set_name). Returns NULL on failure
 * (NIFF_E_OUT_OF_MEMORY when the allocator fails). */
niff_file *niff_new_opts(uint32_t version, const niff_build_opts *opts, niff_error *err);

/* niff_new_opts with the default options (the C library's memory). */
niff_file *niff_new(uint32_t version, niff_error *err);

/* ---- names --------------------------------------------------------------- */

/* Append a Name. `name` must be printable ASCII without spaces (0x21-0x7e,
 * spec §3.16); it may be empty. New names are always followed by at least one
 * NUL: name_pad = 4 - strlen(name) % 4, i.e. 4 NULs when the length is a
 * multiple of 4 (docs/decisions.md, "Name padding of new names"). */
uint32_t niff_add_name(niff_file *f, const char *name, niff_error *err);

/* Replace the string of Name `name_index` (same rules and padding as
 * niff_add_name). Returns 0, or -1 with *err set. */
int niff_set_name(niff_file *f, uint32_t name_index, const char *name, niff_error *err);

/* ---- groups (VtxList, VectorList, ColorList, StList, WeightList) ---------
 * Each copies `num` items from the array (which may be NULL when num is 0).
 * Groups other than VtxGroup and WeightGroup have no name in the format. */

uint32_t niff_add_vtx_group(niff_file *f, uint32_t name_index, const niff_vtx *vtx,
                            uint32_t vtx_num, niff_error *err);
uint32_t niff_add_vtx_nv_group(niff_file *f, const niff_vector *vtx_nv, uint32_t vtx_nv_num,
                               niff_error *err);
uint32_t niff_add_tri_nv_group(niff_file *f, const niff_vector *tri_nv, uint32_t tri_nv_num,
                               niff_error *err);
uint32_t niff_add_vtx_color_group(niff_file *f, const niff_color *vtx_color, uint32_t vtx_color_num,
                                  niff_error *err);
uint32_t niff_add_tri_color_group(niff_file *f, const niff_color *tri_color, uint32_t tri_color_num,
                                  niff_error *err);
uint32_t niff_add_st_group(niff_file *f, const niff_st *st, uint32_t st_num, niff_error *err);
/* Weights are percent (0..100, spec §4.6). NIFF 2.0 only. */
uint32_t niff_add_weight_group(niff_file *f, uint32_t name_index, const float *weight,
                               uint32_t weight_num, niff_error *err);

/* The six groups a piece of geometry draws from: VtxList, VectorList
 * (vertex and triangle normals), ColorList (vertex and triangle colours) and
 * StList indices. Each must be a valid index or NIFF_NONE (no such data). */
typedef struct niff_groups {
    uint32_t vtx_group_index, vtx_nv_group_index, tri_nv_group_index;
    uint32_t vtx_color_group_index, tri_color_group_index, st_group_index;
} niff_groups;

/* ---- objects --------------------------------------------------------------- */

/* A node's rest transform, stored as one STATIC Anim (spec §3.14):
 * M = T · R · S with R built from rotate_axis (radians about the local X, Y,
 * Z axes) in the order anim_rot_mtx_order names (0 means
 * NIFF_ANIM_ROT_ORDER_XYZ). */
typedef struct niff_transform {
    float translate[3];
    float rotate_axis[3];
    float scale[3];
    uint32_t anim_rot_mtx_order;
} niff_transform;

/* Append an Obj under `parent` (an ObjList index, or NIFF_NONE for a root,
 * which is then linked from the SceneHeader's scene_obj_link_index). The
 * parent gets the new Obj appended to obj_child_link (at most 32 children,
 * spec §3.5) and the child's obj_parent_link names the parent. The Obj gets
 * its own AnimGroup (anim_name_index = name_index, anim_type STATIC,
 * frame_rate 30) with one STATIC Anim holding `xf` (NULL: identity), linked
 * by obj_anim_link. Defaults: obj_state ACTIVE, obj_type NULL (niff_add_shape
 * makes it 3D), render cycle 1CYC, obj_render_pri OPA_SURF (NIFF mode),
 * obj_render_type0/1 NIFF_NONE, no LOD, no shape, mat or collision
 * (NIFF_NONE); the NIFF 2.0 *_for_fog fields repeat the normal ones. */
uint32_t niff_add_obj(niff_file *f, uint32_t name_index, uint32_t parent, const niff_transform *xf,
                      niff_error *err);

/* ---- shapes, parts, materials ------------------------------------------- */

/* Append a Mat that shows its primitive colour `prim` (NULL: opaque white):
 * MAT_TYPE_NIFF, shade LIGHT_GLOBAL | SMOOTH, mat_color_type0/1
 * NIFF_MAT_CC_NIFF_PRIM and mat_alpha_type0/1 NIFF_MAT_CC_NIFF_PRIM_ALPHA
 * (cycle 1 repeats cycle 0; lit, the N64 takes the colour from the Mat, not
 * from vertex colours), no texture, local_light_index NIFF_NONE. NIFF 2.0:
 * ambient and diffuse = prim, emission 0, the *_for_fog fields repeat the
 * normal ones. For vertex or triangle colours, set the combiner words
 * (NIFF_MAT_CC_NIFF_VTX / _TRI, niff/model.h) after this call. */
uint32_t niff_add_mat(niff_file *f, uint32_t name_index, const niff_color *prim, niff_error *err);

/* Append a Shape whose geometry is element `shape_tri_link` of the list that
 * kind_of_node_for_geometry names (NIFF_TAG_TRI_GROUP, and in NIFF 2.0 also
 * NIFF_TAG_ENVELOPE or NIFF_TAG_CLUSTER_SHAPE); shape_mat_link is a Mat or
 * NIFF_NONE. shape_type = ZB | CULL_BACK. If `obj` is not NIFF_NONE, that Obj
 * gets obj_shape_link = the new Shape and obj_type 3D. */
uint32_t niff_add_shape(niff_file *f, uint32_t name_index, uint32_t obj,
                        uint32_t kind_of_node_for_geometry, uint32_t shape_tri_link,
                        uint32_t shape_mat_link, niff_error *err);

/* Append a Part to Shape `shape` (appended to its shape_part_link) with the
 * given triangles of the shape's geometry: Tri of the TriGroup, EnvelopeTri
 * of the Envelope or ClusterTri of the ClusterShape (each index must exist
 * already). mat_index is a Mat or NIFF_USE_SHAPE_MAT. tri_group_index is the
 * shape's shape_tri_link, as the spec's rule says, for every kind of geometry
 * (real files write NIFF_NONE for Envelope geometry, R12; readers ignore it). */
uint32_t niff_add_part(niff_file *f, uint32_t name_index, uint32_t shape, uint32_t mat_index,
                       const uint32_t *tri_index, uint32_t part_tri_num, niff_error *err);

/* ---- TriList (NIFF 1.0 style geometry) ----------------------------------- */

/* Append a static TriGroup (tri_anim_type 0, tri_anim_frame_num 0): each of
 * its six reference areas holds the one group index from `groups`. */
uint32_t niff_add_tri_group(niff_file *f, uint32_t name_index, const niff_groups *groups,
                            niff_error *err);

/* Give TriGroup `tri_group` (static so far) KEY shape animation (spec
 * §3.9): key k, at frame frame[k], shows VtxGroup vtx_group_index[k] and,
 * unless vtx_nv_group_index is NULL, VtxNvGroup vtx_nv_group_index[k]. The
 * frames ascend strictly; every group has the length of the TriGroup's own
 * (static) one, which the Tris keep indexing. tri_anim_frame_num becomes the
 * last key's frame. Readers blend linearly between keys (docs/decisions.md,
 * "Shape animation blends linearly between keys"). Returns 0, or -1 with
 * *err set. */
int niff_set_tri_group_vtx_keys(niff_file *f, uint32_t tri_group, const uint32_t *frame,
                                uint32_t key_num, const uint32_t *vtx_group_index,
                                const uint32_t *vtx_nv_group_index, niff_error *err);

/* Append a Tri to TriGroup `tri_group`. Copied from `tri`: tri_nv_index,
 * tri_color_index and the vtx/st/vtx_nv/vtx_color indices of the three
 * corners; this_tri_index is set, sizes and extension blocks are 0. Vertex
 * indices are checked against the group's VtxGroup. Returns the Tri's index
 * within its group. */
uint32_t niff_add_tri(niff_file *f, uint32_t tri_group, const niff_tri *tri, niff_error *err);

/* ---- EnvelopeList (NIFF 2.0 only) ----------------------------------------- */

/* Append an empty Envelope (envelope_type 0). */
uint32_t niff_add_envelope(niff_file *f, uint32_t name_index, niff_error *err);

/* Append a FullWeightedPart to Envelope `envelope`: every vertex bound 100 %
 * to node `transform_node_index_full` of the list kind_of_transform_node_full
 * names (NIFF_TAG_OBJ_LIST, _CHAIN_ROOT_LIST, _JOINT_LIST, _EFFECTOR_LIST);
 * the external indices are NIFF_NONE. Returns the part's index within the
 * envelope. */
uint32_t niff_add_full_weighted_part(niff_file *f, uint32_t envelope, uint32_t name_index,
                                     uint32_t kind_of_transform_node_full,
                                     uint32_t transform_node_index_full, const niff_groups *groups,
                                     niff_error *err);

/* One affected node of a WeightedPart with its own groups (spec §4.3). */
typedef struct niff_weighted_node {
    uint32_t kind_of_affected_node, affected_node_index;
    uint32_t weight_group_index, weight_vtx_group_index, weight_vtx_nv_group_index;
    uint32_t weight_tri_nv_group_index, weight_vtx_color_group_index;
    uint32_t weight_tri_color_group_index;
} niff_weighted_node;

/* Append a WeightedPart over `affected_node_num` internal nodes (no external
 * ones). The per-node groups must be index-aligned, as the checker requires:
 * every node's VtxGroup and WeightGroup have the same length (weight_num ==
 * vtx_num), and so have the nodes' groups of each other kind (0xffffffff
 * counts as length 0; an empty VtxColorGroup beside filled ones, R11, is
 * accepted). One StGroup
 * (weight_st_group_index, or NIFF_NONE) serves the whole part. Returns the
 * part's index within the envelope. */
uint32_t niff_add_weighted_part(niff_file *f, uint32_t envelope, uint32_t name_index,
                                uint32_t weight_st_group_index, const niff_weighted_node *node,
                                uint32_t affected_node_num, niff_error *err);

/* One table entry of a MorphPart: its five groups (spec §4.4). */
typedef struct niff_morph_table {
    uint32_t morph_vtx_group_index, morph_vtx_nv_group_index, morph_tri_nv_group_index;
    uint32_t morph_vtx_color_group_index, morph_tri_color_group_index;
} niff_morph_table;

/* Append a MorphPart between node0 and node1 (kinds NIFF_TAG_OBJ_LIST or
 * NIFF_TAG_JOINT_LIST; external indices NIFF_NONE). table_num must be 9, 17,
 * 33 or 65; entry t is the shape at t·180/(table_num-1) degrees, in node0's
 * space, and the entries are index-aligned (each kind of group has one
 * length; 0xffffffff counts as 0). Returns the part's
 * index within the envelope. */
uint32_t niff_add_morph_part(niff_file *f, uint32_t envelope, uint32_t name_index,
                             uint32_t kind_of_node0, uint32_t node_index0, uint32_t kind_of_node1,
                             uint32_t node_index1, uint32_t morph_st_group_index,
                             const niff_morph_table *table, uint32_t table_num, niff_error *err);

/* Append an EnvelopeTri to Envelope `envelope`. Copied from `tri`:
 * kind_of_envelope_for_tri, envelope_part_index_for_tri (the owner part),
 * tri_nv_index, tri_color_index and envelope_vtx[0..2]. Each part reference
 * must exist, and each vtx_index must lie in its part's vertices. Derived
 * fields are set the way real files have them (spec §4.5): weight_index is
 * NIFF_NONE for vertices not in a WeightedPart (and must be < weight_num for
 * those that are); weight_index_tri is the weight_index of the last of the
 * three vertices that lies in a WeightedPart, and NIFF_NONE when none does or
 * when a FullWeightedPart owns the triangle. Returns the triangle's index
 * within the envelope. */
uint32_t niff_add_envelope_tri(niff_file *f, uint32_t envelope, const niff_envelope_tri *tri,
                               niff_error *err);

/* ---- animation channels (NIFF 2.0 only, spec §3.14) ----------------------
 * Append one key to a channel of AnimGroup `anim_group` (an Obj's is its
 * obj_anim_link) and set the channel's bit in use_animation_channel; the
 * group's NIFF 1.0 Anims stay as they are. `channel` names the channel by its
 * bit: NIFF2_ANIM_CHANNEL_ROTATE_X / _Y / _Z for rotate keys, _CLASSICAL_SCALE
 * or _UNIQUE_SCALE for scale keys. interpolation_type is a
 * NIFF2_INTERPOLATION_TYPE_* value (it shapes the segment that starts at
 * this key) and `key` may not be earlier than the channel's last key; two
 * keys at one frame are allowed and make a break (the segment before ends
 * at the first, the one after starts at the second). Returns the key's index
 * in its channel. */
uint32_t niff_add_rotate_key(niff_file *f, uint32_t anim_group, uint32_t channel,
                             const niff_rotate_key *key, niff_error *err);
uint32_t niff_add_translation_key(niff_file *f, uint32_t anim_group,
                                  const niff_translation_key *key, niff_error *err);
uint32_t niff_add_scale_key(niff_file *f, uint32_t anim_group, uint32_t channel,
                            const niff_scale_key *key, niff_error *err);

/* ---- textures ------------------------------------------------------------
 * A TexImg holds width * height RGBA8888 pixels, row 0 at the bottom (spec
 * §3.13, R17); niff_add_tex_img copies width * height * 4 bytes. */
uint32_t niff_add_tex_img(niff_file *f, const uint8_t *rgba, uint32_t width, uint32_t height,
                          niff_error *err);

/* Append a static Tex (tex_anim 0) showing all of TexImg `tex_img`, whose
 * size must be width * height * 4: tile = the whole image, offset 0.
 * tex_type is a TEX_FORM_* | TEX_DEPTH_* value (the format the converter
 * makes; the TexImg stays RGBA8888), tex_wrap_s / tex_wrap_t the wrap words
 * (NIFF_TEX_WRAP, _CLAMP_S, _MIRROR_S, _CLAMP_T, _MIRROR_T). NIFF 2.0 fields:
 * tex_filter BILERP, perspective correction on, no mipmaps, no palette. */
uint32_t niff_add_tex(niff_file *f, uint32_t name_index, uint32_t tex_img, uint32_t width,
                      uint32_t height, uint32_t tex_type, uint32_t tex_wrap_s, uint32_t tex_wrap_t,
                      niff_error *err);

/* Append Tex `tex` to Mat `mat`'s tex_index (a Mat has at most 2, spec §3.11).
 * Returns its position there. The first Tex is also put into the combiner:
 * where mat_type (and, separately, mat_type_for_fog) is MAT_TYPE_NIFF, every
 * colour and alpha word of both cycles that is not NIFF_NONE gains
 * NIFF_MAT_CC_NIFF_TEX0 / NIFF_MAT_CC_NIFF_TEX0_ALPHA, so niff_add_mat's
 * Mat becomes PRIM | TEX0 (the texture times the Mat's colour) and a Mat set
 * to vertex colours VTX | TEX0. A MAT_TYPE_N64 combiner is the caller's and
 * is left alone, and so is every combiner on the second Tex (TEX1). */
uint32_t niff_add_mat_tex(niff_file *f, uint32_t mat, uint32_t tex, niff_error *err);

/* ---- IK chains (NIFF 2.0 only, spec §4.8) ------------------------------- */

/* Append a ChainRoot (chain_root_type 0, anim_index NIFF_NONE, joint_index
 * NIFF_NONE until a Joint is added after it). If `obj` is not NIFF_NONE, that
 * Obj gets the ChainRoot appended to obj_chain_root_link. */
uint32_t niff_add_chain_root(niff_file *f, uint32_t name_index, uint32_t obj, niff_error *err);

/* Append a Joint of `joint_type` (NIFF2_1ST_JOINT, NIFF2_2ND_JOINT, with
 * NIFF2_JOINT_DOWN) and `joint_length`, resplane axis (0, 0, 1), linked from
 * its predecessor: kind_of_prev NIFF_TAG_CHAIN_ROOT_LIST or NIFF_TAG_JOINT_LIST
 * and prev_index, whose joint_index becomes the new Joint. joint_index and
 * effector_index of the new Joint are NIFF_NONE, anim_index NIFF_NONE. */
uint32_t niff_add_joint(niff_file *f, uint32_t name_index, uint32_t joint_type, float joint_length,
                        uint32_t kind_of_prev, uint32_t prev_index, niff_error *err);

/* Append an Effector (effector_type 1, as in real files; anim_index
 * NIFF_NONE) that ends the chain at Joint `joint` (its effector_index). */
uint32_t niff_add_effector(niff_file *f, uint32_t name_index, uint32_t joint, niff_error *err);

/* Hang Obj `obj` under an IK node: append it to the obj_index array of the
 * ChainRoot, Joint or Effector `node_index` of the list `kind` names. Returns
 * the position in that array. */
uint32_t niff_add_ik_obj(niff_file *f, uint32_t kind, uint32_t node_index, uint32_t obj,
                         niff_error *err);

#ifdef __cplusplus
}
#endif

#endif
