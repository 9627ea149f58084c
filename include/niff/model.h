/* niff data model: plain C structs that mirror NIFF 1.0 / 2.0 on disk.
 *
 * Every struct member that corresponds to a word in the file carries the
 * field name the specification uses, so code and spec grep against each
 * other. Conventions (see docs/model.md):
 *
 *  - A count field (`obj_child_num`, `vtx_num`, ...) is the length of the
 *    array(s) it governs; arrays are plain pointers.
 *  - Size fields (`obj_size`, `*_list_size`, `*_num_byte`, extension block
 *    sizes, ...) hold what the reader found. The writer ignores them and
 *    computes every size from the data, except the `*_header_size` fields,
 *    which it writes as stored when non-zero (so files whose header sizes are
 *    unusual rewrite byte-identically) and computes when zero.
 *  - `offset` (first member of each element) is the byte offset of the
 *    element's first word in the file it was read from (0 in built models).
 *  - Extension blocks are kept as raw bytes. For the structures to which
 *    NIFF 2.0 adds fields at the start of the NintendoExtensionBlock, those
 *    fields are decoded into members and `nintendo_extension_block` holds only
 *    the "other extension data" that follows them.
 *  - 0xffffffff (NIFF_NONE) means "none / no link / external" where the spec
 *    allows it.
 *
 * All memory of a model read or built by libniff belongs to the niff_file and
 * is released by niff_free(). */
#ifndef NIFF_MODEL_H
#define NIFF_MODEL_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define NIFF_NONE 0xffffffffu

/* Version word: bits 31-24 creator, 23-16 tool, 15-0 NIFF version. */
#define NIFF_VERSION_1_0     0x0100u
#define NIFF_VERSION_2_0     0x0200u
#define NIFF_VERSION_NIFF(v) ((uint32_t)(v)&0xffffu)

/* ---- tags (spec §5) -------------------------------------------------- */
#define NIFF_TAG_HEADER              0x00000000u
#define NIFF_TAG_SCENE_LIST          0x00010000u
#define NIFF_TAG_SCENE_HEADER        0x00010000u
#define NIFF_TAG_OBJ_LIST            0x00020000u
#define NIFF_TAG_OBJ                 0x00020100u
#define NIFF_TAG_SHAPE_LIST          0x00030000u
#define NIFF_TAG_SHAPE               0x00030100u
#define NIFF_TAG_VTX_LIST            0x00040000u
#define NIFF_TAG_VTX_GROUP           0x00040100u
#define NIFF_TAG_COLOR_LIST          0x00050000u
#define NIFF_TAG_TRI_COLOR_GROUP     0x00050100u
#define NIFF_TAG_VTX_COLOR_GROUP     0x00050200u
#define NIFF_TAG_VECTOR_LIST         0x00060000u
#define NIFF_TAG_TRI_NV_GROUP        0x00060100u
#define NIFF_TAG_VTX_NV_GROUP        0x00060200u
#define NIFF_TAG_ST_LIST             0x00070000u
#define NIFF_TAG_ST_GROUP            0x00070100u
#define NIFF_TAG_TRI_LIST            0x00080000u
#define NIFF_TAG_TRI_GROUP           0x00080100u
#define NIFF_TAG_TRI                 0x00080101u
#define NIFF_TAG_PART_LIST           0x00090000u
#define NIFF_TAG_PART                0x00090100u
#define NIFF_TAG_MAT_LIST            0x000a0000u
#define NIFF_TAG_MAT                 0x000a0100u
#define NIFF_TAG_TEX_LIST            0x000b0000u
#define NIFF_TAG_TEX                 0x000b0100u
#define NIFF_TAG_ANIM_LIST           0x000c0000u
#define NIFF_TAG_ANIM_GROUP          0x000c0100u
#define NIFF_TAG_ANIM_STATIC         0x000c0101u
#define NIFF_TAG_ANIM_CONST          0x000c0102u
#define NIFF_TAG_ANIM_FULL           0x000c0103u
#define NIFF_TAG_ANIM_KEY            0x000c0104u
#define NIFF_TAG_ANIM_BILLBOARD_OBJ  0x000c0105u
#define NIFF_TAG_COLL_LIST           0x000d0000u
#define NIFF_TAG_COLL_GROUP          0x000d1000u
#define NIFF_TAG_COLL                0x000d0100u
#define NIFF_TAG_CAM_LIST            0x000e0000u
#define NIFF_TAG_CAM                 0x000e0100u
#define NIFF_TAG_LIGHT_LIST          0x000f0000u
#define NIFF_TAG_LIGHT               0x000f0100u
#define NIFF_TAG_DIR_LIGHT_DIRECTION 0x000f0101u
#define NIFF_TAG_DIR_LIGHT_POSITION  0x000f0102u
#define NIFF_TAG_ENV_LIST            0x00100000u
#define NIFF_TAG_ENV                 0x00100100u
#define NIFF_TAG_NAME_LIST           0x00110000u
#define NIFF_TAG_NAME                0x00110100u
#define NIFF_TAG_TEX_IMG_LIST        0x00120000u
#define NIFF_TAG_TEX_IMG             0x00120100u
#define NIFF_TAG_SWITCH_LIST         0x00130000u
#define NIFF_TAG_SWITCH              0x00130100u
#define NIFF_TAG_CI_IMG_LIST         0x00200000u
#define NIFF_TAG_CI_IMG              0x00200100u
#define NIFF_TAG_COLOR_PALETTE_LIST  0x00210000u
#define NIFF_TAG_COLOR_PALETTE       0x00210100u
#define NIFF_TAG_ENVELOPE_LIST       0x00220000u
#define NIFF_TAG_ENVELOPE            0x00220100u
#define NIFF_TAG_FULL_WEIGHTED_PART  0x00220110u
#define NIFF_TAG_WEIGHTED_PART       0x00220120u
#define NIFF_TAG_MORPH_PART          0x00220130u
#define NIFF_TAG_ENVELOPE_TRI        0x00220180u
#define NIFF_TAG_WEIGHT_LIST         0x00230000u
#define NIFF_TAG_WEIGHT_GROUP        0x00230100u
#define NIFF_TAG_CHAIN_ROOT_LIST     0x00240000u
#define NIFF_TAG_CHAIN_ROOT          0x00240100u
#define NIFF_TAG_JOINT_LIST          0x00250000u
#define NIFF_TAG_JOINT               0x00250100u
#define NIFF_TAG_EFFECTOR_LIST       0x00260000u
#define NIFF_TAG_EFFECTOR            0x00260100u
#define NIFF_TAG_EXTERNAL_NAME_LIST  0x00270000u
#define NIFF_TAG_EXTERNAL_NAME       0x00270100u
#define NIFF_TAG_CLUSTER_LIST        0x00280000u
#define NIFF_TAG_CLUSTER_SHAPE       0x00280100u
#define NIFF_TAG_CLUSTER             0x00280110u
#define NIFF_TAG_CLUSTER_TRI         0x00280180u

/* TriGroup tri_anim_type flags selecting FULL / KEY reference areas (§3.9). */
#define NIFF_TRI_ANIM_VTX_FULL       0x1u
#define NIFF_TRI_ANIM_VTX_KEY        0x2u
#define NIFF_TRI_ANIM_TRI_COLOR_FULL 0x10u
#define NIFF_TRI_ANIM_TRI_COLOR_KEY  0x20u
#define NIFF_TRI_ANIM_VTX_COLOR_FULL 0x100u
#define NIFF_TRI_ANIM_VTX_COLOR_KEY  0x200u
#define NIFF_TRI_ANIM_TRI_NV_FULL    0x1000u
#define NIFF_TRI_ANIM_TRI_NV_KEY     0x2000u
#define NIFF_TRI_ANIM_VTX_NV_FULL    0x10000u
#define NIFF_TRI_ANIM_VTX_NV_KEY     0x20000u
#define NIFF_TRI_ANIM_ST_FULL        0x100000u
#define NIFF_TRI_ANIM_ST_KEY         0x200000u

/* Special index values. A link into ObjList (SceneHeader scene_obj_link_index,
 * Obj obj_child_link) with the top bit set names Switch (value & 0x7fffffff)
 * instead (§3.15); Part mat_index NIFF_USE_SHAPE_MAT takes the Shape's Mat
 * (§3.10). */
#define NIFF_LINK_SWITCH_BIT 0x80000000u
#define NIFF_USE_SHAPE_MAT   0x80000000u

/* Mat mat_shade_type (§3.11): the lighting in its low two bits. */
#define NIFF_MAT_SHADE_LIGHT_MASK   0x3u
#define NIFF_MAT_SHADE_LIGHT_OFF    0x0u
#define NIFF_MAT_SHADE_LIGHT_LOCAL  0x1u
#define NIFF_MAT_SHADE_LIGHT_GLOBAL 0x2u
#define NIFF_MAT_SHADE_SMOOTH       0x10u

/* Mat mat_type (§3.13): how mat_color_type0/1 and mat_alpha_type0/1 are read. */
#define NIFF_MAT_TYPE_NIFF 0x00000000u
#define NIFF_MAT_TYPE_N64  0x01010101u

/* MAT_TYPE_NIFF combiner bits (the SDK's MAT_CC_NIFF_* names): the inputs
 * multiplied into the colour (mat_color_type*) and the alpha
 * (mat_alpha_type*): vertex colour, triangle colour, the Mat's primitive
 * colour, its first and second texture. */
#define NIFF_MAT_CC_NIFF_VTX        0x00000001u
#define NIFF_MAT_CC_NIFF_TRI        0x00000002u
#define NIFF_MAT_CC_NIFF_PRIM       0x00000004u
#define NIFF_MAT_CC_NIFF_TEX0       0x00000008u
#define NIFF_MAT_CC_NIFF_TEX1       0x00000010u
#define NIFF_MAT_CC_NIFF_VTX_ALPHA  0x00010000u
#define NIFF_MAT_CC_NIFF_TRI_ALPHA  0x00020000u
#define NIFF_MAT_CC_NIFF_PRIM_ALPHA 0x00040000u
#define NIFF_MAT_CC_NIFF_TEX0_ALPHA 0x00080000u
#define NIFF_MAT_CC_NIFF_TEX1_ALPHA 0x00100000u

/* AnimGroup anim_rot_mtx_order (§3.14). */
#define NIFF_ANIM_ROT_ORDER_XYZ 0x00010203u
#define NIFF_ANIM_ROT_ORDER_XZY 0x00010302u
#define NIFF_ANIM_ROT_ORDER_YXZ 0x00020103u
#define NIFF_ANIM_ROT_ORDER_YZX 0x00030102u
#define NIFF_ANIM_ROT_ORDER_ZXY 0x00020301u
#define NIFF_ANIM_ROT_ORDER_ZYX 0x00030201u

/* use_animation_channel bits (§3.14, R1). */
#define NIFF2_ANIM_CHANNEL_ROTATE_AXIS                0x1u
#define NIFF2_ANIM_CHANNEL_ROTATE_X                   0x2u
#define NIFF2_ANIM_CHANNEL_ROTATE_Y                   0x4u
#define NIFF2_ANIM_CHANNEL_ROTATE_Z                   0x8u
#define NIFF2_ANIM_CHANNEL_ORIENTATION_XY             0x10u
#define NIFF2_ANIM_CHANNEL_TRANSLATION                0x20u
#define NIFF2_ANIM_CHANNEL_UNIQUE_SCALE               0x40u
#define NIFF2_ANIM_CHANNEL_CLASSICAL_SCALE            0x80u
#define NIFF2_ANIM_CHANNEL_ORIENTATION_CONSTRAINT     0x100u
#define NIFF2_ANIM_CHANNEL_DIRECTION_CONSTRAINT       0x200u
#define NIFF2_ANIM_CHANNEL_UPVECTOR_CONSTRAINT        0x400u
#define NIFF2_ANIM_CHANNEL_PREFERRED_AXIS_CONSTRAINT  0x800u
#define NIFF2_ANIM_CHANNEL_POSITION_CONSTRAINT        0x1000u
#define NIFF2_ANIM_CHANNEL_UNIQUE_SCALE_CONSTRAINT    0x2000u
#define NIFF2_ANIM_CHANNEL_CLASSICAL_SCALE_CONSTRAINT 0x4000u

/* Values of flag and type words (§3.5-§3.13, §4.8) that the builder writes
 * and the passes read. */
#define NIFF_OBJ_STATE_ACTIVE            1u
#define NIFF_OBJ_TYPE_NULL               0u
#define NIFF_OBJ_TYPE_3D                 1u
#define NIFF_OBJ_RENDER_PRI_OPA_SURF     0x00d00000u
#define NIFF_SHAPE_TYPE_ZB               0x4u
#define NIFF_SHAPE_TYPE_CULL_BACK        0x10u
#define NIFF_SHAPE_TYPE_CULL_FRONT       0x20u
#define NIFF2_1ST_JOINT                  0x0u
#define NIFF2_2ND_JOINT                  0x1u
#define NIFF2_JOINT_DOWN                 0x10000u
#define NIFF2_INTERPOLATION_TYPE_CONST   0u
#define NIFF2_INTERPOLATION_TYPE_FULL    1u
#define NIFF2_INTERPOLATION_TYPE_LINEAR  2u
#define NIFF2_INTERPOLATION_TYPE_HERMITE 3u
#define NIFF_TEX_FORM_RGBA               0x5u
#define NIFF_TEX_DEPTH_16                0x200u
#define NIFF_TEX_DEPTH_32                0x400u
#define NIFF_TEX_WRAP                    0x0u /* tex_wrap_s / tex_wrap_t: 0 repeats */
#define NIFF_TEX_CLAMP_S                 0x1u
#define NIFF_TEX_MIRROR_S                0x2u
#define NIFF_TEX_CLAMP_T                 0x100u
#define NIFF_TEX_MIRROR_T                0x200u
#define NIFF2_TEX_FILTER_BILERP          0x1u

/* Obj obj_render_pri (§3.5): a flag byte (0x00 NIFF, 0x04 N64GBI) over the
 * render mode in the low 24 bits; obj_render_cycle_type 1 is two-cycle. */
#define NIFF_OBJ_RENDER_FLAG_MASK  0xff000000u
#define NIFF_OBJ_RENDER_MODE_MASK  0x00ffffffu
#define NIFF_OBJ_RENDER_TEX_EDGE   0x700000u
#define NIFF_OBJ_RENDER_XLU_SURF   0x500000u
#define NIFF_OBJ_RENDER_XLU_INTER  0x300000u
#define NIFF_OBJ_RENDER_XLU_DECAL  0x100000u
#define NIFF_OBJ_RENDER_CYCLE_2CYC 1u

/* Counts the spec bounds: an Obj has at most 32 children (§3.5), a Mat at
 * most 2 textures (§3.11). */
#define NIFF_OBJ_CHILD_MAX 32u
#define NIFF_MAT_TEX_MAX   2u

/* ---- shared pieces --------------------------------------------------- */

/* Raw bytes kept verbatim (extension blocks, image data, unparsed lists). */
typedef struct niff_blob {
    uint8_t *data;
    uint32_t size;
} niff_blob;

/* The lists, in the order of the spec's file figure (§2.1). This is also
 * the order a built model is written in. */
typedef enum niff_list_id {
    NIFF_LIST_SCENE,
    NIFF_LIST_ENV,
    NIFF_LIST_CAM,
    NIFF_LIST_LIGHT,
    NIFF_LIST_OBJ,
    NIFF_LIST_SHAPE,
    NIFF_LIST_VTX,
    NIFF_LIST_TRI,
    NIFF_LIST_COLOR,
    NIFF_LIST_VECTOR,
    NIFF_LIST_ST,
    NIFF_LIST_PART,
    NIFF_LIST_MAT,
    NIFF_LIST_TEX,
    NIFF_LIST_TEX_IMG,
    NIFF_LIST_ANIM,
    NIFF_LIST_COLL,
    NIFF_LIST_SWITCH,
    NIFF_LIST_NAME,
    NIFF_LIST_CI_IMG, /* first NIFF 2.0 list */
    NIFF_LIST_COLOR_PALETTE,
    NIFF_LIST_ENVELOPE,
    NIFF_LIST_CLUSTER,
    NIFF_LIST_WEIGHT,
    NIFF_LIST_CHAIN_ROOT,
    NIFF_LIST_JOINT,
    NIFF_LIST_EFFECTOR,
    NIFF_LIST_EXTERNAL_NAME,
    NIFF_LIST_COUNT
} niff_list_id;
#define NIFF_LIST_FIRST_NIFF2 NIFF_LIST_CI_IMG

/* ---- FileHeader (§2.2) ----------------------------------------------- */
typedef struct niff_file_header {
    uint32_t version;
    uint32_t file_size;
    uint32_t file_header_num_byte;
    uint32_t scene_list_num_byte, env_list_num_byte, cam_list_num_byte, light_list_num_byte;
    uint32_t obj_list_num_byte, shape_list_num_byte, vtx_list_num_byte, color_list_num_byte;
    uint32_t vector_list_num_byte, st_list_num_byte, tri_list_num_byte, part_list_num_byte;
    uint32_t mat_list_num_byte, tex_list_num_byte, tex_img_list_num_byte, anim_list_num_byte;
    uint32_t coll_list_num_byte, switch_list_num_byte, name_list_num_byte;
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    /* NIFF 2.0 (start of the NEB) */
    uint32_t ci_img_list_num_byte, color_palette_list_num_byte, envelope_list_num_byte;
    uint32_t cluster_list_num_byte, weight_list_num_byte, chain_root_list_num_byte;
    uint32_t joint_list_num_byte, effector_list_num_byte, external_name_list_num_byte;
    niff_blob nintendo_extension_block, user_extension_block;
} niff_file_header;

/* ---- SceneList: one SceneHeader (§3.1) ------------------------------- */
typedef struct niff_scene {
    uint32_t offset;
    uint32_t scene_header_size, scene_size, scene_cfg, scene_name_index;
    uint32_t scene_obj_link_num, scene_env_link_num, scene_cam_link_num, scene_light_link_num;
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    uint32_t *scene_obj_link_index, *scene_env_link_index;
    uint32_t *scene_cam_link_index, *scene_light_link_index;
    /* NIFF 2.0 */
    uint32_t scene_chain_root_link_num, external_obj_num, external_env_num;
    uint32_t external_cam_num, external_light_num;
    uint32_t *scene_chain_root_link_index;
    uint32_t *external_obj_file_name_index, *external_obj_name_index;
    uint32_t *external_env_file_name_index, *external_env_name_index;
    uint32_t *external_cam_file_name_index, *external_cam_name_index;
    uint32_t *external_light_file_name_index, *external_light_name_index;
    niff_blob nintendo_extension_block, user_extension_block;
} niff_scene;

/* ---- Env (§3.2) ------------------------------------------------------ */
typedef struct niff_env {
    uint32_t offset;
    uint32_t this_env_index, env_size, env_name_index;
    uint32_t fog, fog_color, fog_near, fog_far, fill_color, fill_depth;
    uint32_t bg_sprite_img, bg_sprite_depth;
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    niff_blob nintendo_extension_block, user_extension_block;
} niff_env;

/* ---- Cam (§3.3) ------------------------------------------------------ */
typedef struct niff_cam {
    uint32_t offset;
    uint32_t this_cam_index, cam_size, cam_name_index, cam_type;
    float cam_near_clip, cam_far_clip, cam_right_clip, cam_left_clip;
    float cam_top_clip, cam_bottom_clip, cam_fovy, cam_aspect, cam_scale;
    uint32_t cam_lookat_obj, cam_eye_obj, cam_up_obj;
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    /* NIFF 2.0 */
    uint32_t external_lookat_obj_file_name_index, external_lookat_obj_name_index;
    uint32_t external_eye_obj_file_name_index, external_eye_obj_name_index;
    uint32_t external_up_obj_file_name_index, external_up_obj_name_index;
    niff_blob nintendo_extension_block, user_extension_block;
} niff_cam;

/* ---- Light / DirLight (§3.4) ----------------------------------------- */
typedef struct niff_dir_light {
    uint32_t offset;
    uint32_t dir_light_tag; /* DIRECTION (36 bytes) or POSITION (44 bytes) */
    uint32_t this_dir_light_index, dir_light_size;
    float dir_color_r, dir_color_g, dir_color_b;
    float dir_x, dir_y, dir_z;                 /* directional */
    float pos_x, pos_y, pos_z, dir_a1, dir_a2; /* positional */
} niff_dir_light;

typedef struct niff_light {
    uint32_t offset;
    uint32_t this_light_index, light_header_size, light_size, light_name_index, light_type;
    float ambient_r, ambient_g, ambient_b;
    uint32_t dir_light_num;
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    niff_dir_light *dir_light;
    niff_blob nintendo_extension_block, user_extension_block;
} niff_light;

/* ---- Obj (§3.5) ------------------------------------------------------ */
typedef struct niff_obj {
    uint32_t offset;
    uint32_t this_obj_index, obj_size, obj_name_index, obj_state, obj_type;
    uint32_t obj_group, obj_pri, obj_render_cycle_type, obj_render_pri;
    uint32_t obj_render_type0, obj_render_type1, have_link_billboard;
    uint32_t obj_lod_num, obj_child_num, obj_parent_link;
    uint32_t obj_shape_link, obj_mat_link, obj_anim_link, obj_coll_link;
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    float *obj_lod_dist;      /* obj_lod_num */
    uint32_t *obj_lod_link;   /* obj_lod_num */
    uint32_t *obj_child_link; /* obj_child_num */
    /* NIFF 2.0 */
    uint32_t obj_render_cycle_type_for_fog, obj_render_pri_for_fog;
    uint32_t obj_render_type0_for_fog, obj_render_type1_for_fog;
    uint32_t obj_chain_root_link_num, external_obj_lod_num, external_obj_num;
    uint32_t *obj_chain_root_link;              /* obj_chain_root_link_num */
    float *external_obj_lod_dist;               /* external_obj_lod_num */
    uint32_t *external_obj_lod_file_name_index; /* external_obj_lod_num */
    uint32_t *external_obj_lod_name_index;      /* external_obj_lod_num */
    uint32_t *external_obj_file_name_index;     /* external_obj_num */
    uint32_t *external_obj_name_index;          /* external_obj_num */
    niff_blob nintendo_extension_block, user_extension_block;
} niff_obj;

/* ---- Shape (§3.6) ---------------------------------------------------- */
typedef struct niff_shape {
    uint32_t offset;
    uint32_t this_shape_index, shape_size, shape_name_index, shape_type;
    uint32_t shape_tri_link, shape_mat_link, shape_part_num;
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    uint32_t *shape_part_link; /* shape_part_num */
    /* NIFF 2.0 */
    uint32_t kind_of_node_for_geometry, external_mat_file_name_index, external_mat_name_index;
    niff_blob nintendo_extension_block, user_extension_block;
} niff_shape;

/* ---- VtxList, ColorList, VectorList, StList groups (§3.7, §3.8) ------ */
typedef struct niff_vtx {
    float x_coordinate, y_coordinate, z_coordinate;
} niff_vtx;

typedef struct niff_vtx_group {
    uint32_t offset;
    uint32_t this_vtx_group_index, vtx_group_header_size, vtx_group_size;
    uint32_t vtx_group_name_index, vtx_num;
    niff_vtx *vtx; /* vtx_num */
} niff_vtx_group;

typedef struct niff_color {
    float red_component, green_component, blue_component, alpha_component;
} niff_color;

typedef struct niff_tri_color_group {
    uint32_t offset;
    uint32_t this_tri_color_group_index, tri_color_group_header_size, tri_color_group_size;
    uint32_t tri_color_num;
    niff_color *tri_color;
} niff_tri_color_group;

typedef struct niff_vtx_color_group {
    uint32_t offset;
    uint32_t this_vtx_color_group_index, vtx_color_group_header_size, vtx_color_group_size;
    uint32_t vtx_color_num;
    niff_color *vtx_color;
} niff_vtx_color_group;

typedef struct niff_vector {
    float x_vector, y_vector, z_vector;
} niff_vector;

typedef struct niff_tri_nv_group {
    uint32_t offset;
    uint32_t this_tri_nv_group_index, tri_nv_group_header_size, tri_nv_group_size;
    uint32_t tri_nv_num;
    niff_vector *tri_nv;
} niff_tri_nv_group;

typedef struct niff_vtx_nv_group {
    uint32_t offset;
    uint32_t this_vtx_nv_group_index, vtx_nv_group_header_size, vtx_nv_group_size;
    uint32_t vtx_nv_num;
    niff_vector *vtx_nv;
} niff_vtx_nv_group;

typedef struct niff_st {
    float s_texture_coordinate, t_texture_coordinate;
} niff_st;

typedef struct niff_st_group {
    uint32_t offset;
    uint32_t this_st_group_index, st_group_header_size, st_group_size;
    uint32_t st_num;
    niff_st *st;
} niff_st_group;

/* ---- TriList (§3.9) -------------------------------------------------- */

/* One reference area of a TriGroup. Its form follows the group's
 * tri_anim_type flags: neither flag -> group_index has 1 entry; FULL ->
 * tri_anim_frame_num + 1 entries; KEY -> anim_key_num keys and as many
 * group indices. In the spec the words are named <k>_anim_key_num,
 * <k>_anim_key and <k>_group_index (k = vtx, tri_color, ...). */
typedef struct niff_tri_ref_area {
    uint32_t anim_key_num; /* KEY form only */
    uint32_t *anim_key;    /* anim_key_num */
    uint32_t *group_index; /* see above */
} niff_tri_ref_area;

typedef struct niff_tri {
    uint32_t offset;
    uint32_t this_tri_index, tri_size, tri_nv_index, tri_color_index;
    uint32_t vtx_index0, st_index0, vtx_nv_index0, vtx_color_index0;
    uint32_t vtx_index1, st_index1, vtx_nv_index1, vtx_color_index1;
    uint32_t vtx_index2, st_index2, vtx_nv_index2, vtx_color_index2;
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    niff_blob nintendo_extension_block, user_extension_block;
} niff_tri;

typedef struct niff_tri_group {
    uint32_t offset;
    uint32_t this_tri_group_index, tri_group_header_size, tri_group_size;
    uint32_t tri_group_name_index, tri_anim_type, tri_anim_frame_num, tri_num;
    /* the six reference areas, in file order */
    niff_tri_ref_area vtx, tri_color, vtx_color, tri_nv, vtx_nv, st;
    niff_tri *tri; /* tri_num */
} niff_tri_group;

/* ---- Part (§3.10) ---------------------------------------------------- */
typedef struct niff_part {
    uint32_t offset;
    uint32_t this_part_index, part_size, part_name_index, mat_index;
    uint32_t tri_group_index, part_tri_num;
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    uint32_t *tri_index; /* part_tri_num */
    niff_blob nintendo_extension_block, user_extension_block;
} niff_part;

/* ---- Mat (§3.11) ----------------------------------------------------- */
typedef struct niff_prim_color_anim {
    uint32_t interpolation_type, key;
    float prim_color_anim_red, prim_color_anim_green, prim_color_anim_blue, prim_color_anim_alpha;
} niff_prim_color_anim;

typedef struct niff_mat {
    uint32_t offset;
    uint32_t this_mat_index, mat_size, mat_name_index, mat_type, mat_shade_type;
    uint32_t mat_color_type0, mat_color_type1, mat_alpha_type0, mat_alpha_type1;
    float prim_red, prim_green, prim_blue, prim_alpha;
    uint32_t user_flag0, user_flag1, user_flag2, user_flag3;
    uint32_t user_flag4, user_flag5, user_flag6, user_flag7;
    uint32_t local_light_index, tex_num;
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    uint32_t *tex_index; /* tex_num */
    /* NIFF 2.0 */
    float ambient_red, ambient_green, ambient_blue, ambient_alpha;
    float emission_red, emission_green, emission_blue, emission_alpha;
    float diffuse_red, diffuse_green, diffuse_blue, diffuse_alpha;
    uint32_t mat_type_for_fog, mat_color_type0_for_fog, mat_color_type1_for_fog;
    uint32_t mat_alpha_type0_for_fog, mat_alpha_type1_for_fog;
    float prim_red_for_fog, prim_green_for_fog, prim_blue_for_fog, prim_alpha_for_fog;
    uint32_t external_local_light_file_name_index, external_local_light_name_index;
    uint32_t external_tex_num, prim_color_anim_num, prim_color_anim_num_for_fog;
    uint32_t *external_tex_file_name_index;        /* external_tex_num */
    uint32_t *external_tex_name_index;             /* external_tex_num */
    niff_prim_color_anim *prim_color_anim;         /* prim_color_anim_num */
    niff_prim_color_anim *prim_color_anim_for_fog; /* prim_color_anim_num_for_fog */
    niff_blob nintendo_extension_block, user_extension_block;
} niff_mat;

/* ---- Tex (§3.12) ----------------------------------------------------- */

/* TexDataArea. When tex_anim is 0 the file holds the 7-word static form
 * (width, height, tile width/height, offset x/y, img index); it is kept here
 * as the animated form with every *_num = 1 and the key arrays set to 0,
 * which is how the spec describes a static area. */
typedef struct niff_tex_data_area {
    uint32_t tex_img_width, tex_img_height;
    uint32_t tex_tile_scale_num, tex_tile_offset_num, tex_tile_img_num;
    uint32_t *tex_tile_scale_key, *tex_tile_width, *tex_tile_height;       /* tex_tile_scale_num */
    uint32_t *tex_tile_offset_key, *tex_tile_offset_x, *tex_tile_offset_y; /* tex_tile_offset_num */
    uint32_t *tex_tile_img_key, *tex_tile_img_index;                       /* tex_tile_img_num */
} niff_tex_data_area;

typedef struct niff_tex {
    uint32_t offset;
    uint32_t this_tex_index, tex_header_size, tex_size, tex_name_index;
    uint32_t tex_type, tex_wrap_s, tex_wrap_t, tex_anim, tex_data_area_size;
    uint32_t tex_anim_frame_rate;
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    niff_tex_data_area tex_data_area;
    /* NIFF 2.0 */
    uint32_t tex_filter, use_perspective_correction, mipmap_level, use_color_palette;
    uint32_t external_tex_img_num;
    /* present only when use_color_palette is 1, then tex_tile_img_num long
     * (docs/decisions.md) */
    uint32_t *color_palette_index, *tlut_palette_number;
    uint32_t *external_tex_img_file_name_index,
        *external_tex_img_name_index;                 /* external_tex_img_num */
    uint32_t *external_color_palette_file_name_index; /* external_tex_img_num */
    uint32_t *external_color_palette_name_index;      /* external_tex_img_num */
    niff_blob nintendo_extension_block, user_extension_block;
} niff_tex;

/* ---- TexImg (§3.13) -------------------------------------------------- */
typedef struct niff_tex_img {
    uint32_t offset;
    uint32_t this_tex_img_index, tex_img_header_size, tex_img_size;
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    niff_blob tex_img_data; /* RGBA8888, width*height*4 bytes */
    /* NIFF 2.0 */
    uint32_t mipmap_max_level;
    uint32_t *mipmap_img_offset; /* mipmap_max_level */
    niff_blob nintendo_extension_block, user_extension_block;
} niff_tex_img;

/* ---- AnimList (§3.14) ------------------------------------------------ */

/* One Anim; which members are on disk depends on anim_tag:
 * STATIC / CONST / FULL: translate .. scale (52 bytes);
 * KEY: key, next_key, interpolation_type, translate .. scale (64 bytes);
 * BILLBOARD_OBJ: lookat_obj_index, upper_obj_index (20 bytes). */
typedef struct niff_anim {
    uint32_t offset;
    uint32_t anim_tag, this_anim_index, anim_size;
    uint32_t key, next_key, interpolation_type;
    float translate_x, translate_y, translate_z;
    float rotate_axis_x, rotate_axis_y, rotate_axis_z;
    float rotate_expand_flag;
    float scale_x, scale_y, scale_z;
    uint32_t lookat_obj_index, upper_obj_index;
} niff_anim;

typedef struct niff_rotate_axis_key {
    uint32_t interpolation_type, key;
    float axis_x, axis_y, axis_z, rotation_angle;
    float differential_axis_x, differential_axis_y, differential_axis_z;
    float differential_rotation_angle;
} niff_rotate_axis_key;

typedef struct niff_rotate_key {
    uint32_t interpolation_type, key;
    float rotate_angle, differential_rotate_angle;
} niff_rotate_key;

typedef struct niff_orientation_xy_key {
    uint32_t interpolation_type, key;
    float x_axis_x, x_axis_y, x_axis_z, y_axis_x, y_axis_y, y_axis_z;
    float differential_x_axis_x, differential_x_axis_y, differential_x_axis_z;
    float differential_y_axis_x, differential_y_axis_y, differential_y_axis_z;
} niff_orientation_xy_key;

typedef struct niff_translation_key {
    uint32_t interpolation_type, key;
    float translate_x, translate_y, translate_z;
    float differential_translate_x, differential_translate_y, differential_translate_z;
} niff_translation_key;

typedef struct niff_scale_key {
    uint32_t interpolation_type, key;
    float scale_x, scale_y, scale_z;
    float differential_scale_x, differential_scale_y, differential_scale_z;
} niff_scale_key;

typedef struct niff_anim_group {
    uint32_t offset;
    uint32_t this_anim_group_index, anim_group_header_size, anim_group_size;
    uint32_t anim_name_index, anim_type, frame_rate, anim_num, anim_loop;
    uint32_t anim_rot_mtx_order;
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    niff_anim *anim; /* anim_num */
    /* NIFF 2.0 */
    uint32_t use_animation_channel;
    uint32_t rotate_axis_num, rotate_x_num, rotate_y_num, rotate_z_num;
    uint32_t orientation_xy_num, translation_num, unique_scale_num, classical_scale_num;
    uint32_t kind_of_orientation_constraint_node, orientation_constraint_node;
    uint32_t kind_of_direction_constraint_node, direction_constraint_node;
    uint32_t kind_of_upvector_constraint_node, upvector_constraint_node;
    uint32_t kind_of_preferred_axis_constraint_node, preferred_axis_constraint_node;
    uint32_t kind_of_position_constraint_node, position_constraint_node;
    uint32_t kind_of_unique_scale_constraint_node, unique_scale_constraint_node;
    uint32_t kind_of_classical_scale_constraint_node, classical_scale_constraint_node;
    uint32_t external_orientation_constraint_file_name_index;
    uint32_t external_orientation_constraint_obj_name_index;
    uint32_t external_direction_constraint_file_name_index;
    uint32_t external_direction_constraint_obj_name_index;
    uint32_t external_upvector_constraint_file_name_index;
    uint32_t external_upvector_constraint_obj_name_index;
    uint32_t external_preferred_axis_constraint_file_name_index;
    uint32_t external_preferred_axis_constraint_obj_name_index;
    uint32_t external_position_constraint_file_name_index;
    uint32_t external_position_constraint_obj_name_index;
    uint32_t external_unique_scale_constraint_file_name_index;
    uint32_t external_unique_scale_constraint_obj_name_index;
    uint32_t external_classical_scale_constraint_file_name_index;
    uint32_t external_classical_scale_constraint_obj_name_index;
    niff_rotate_axis_key *rotate_axis;       /* rotate_axis_num */
    niff_rotate_key *rotate_x;               /* rotate_x_num */
    niff_rotate_key *rotate_y;               /* rotate_y_num */
    niff_rotate_key *rotate_z;               /* rotate_z_num */
    niff_orientation_xy_key *orientation_xy; /* orientation_xy_num */
    niff_translation_key *translation;       /* translation_num */
    niff_scale_key *unique_scale;            /* unique_scale_num */
    niff_scale_key *classical_scale;         /* classical_scale_num */
    niff_blob nintendo_extension_block, user_extension_block;
} niff_anim_group;

/* ---- Switch (§3.15) -------------------------------------------------- */
typedef struct niff_switch {
    uint32_t offset;
    uint32_t this_switch_index, switch_size, link_list_type, default_link_index;
    uint32_t case_node_num, switch_condition;
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    uint32_t *case_val, *case_dest_index; /* case_node_num */
    niff_blob nintendo_extension_block, user_extension_block;
} niff_switch;

/* ---- Name, ExternalName (§3.16) -------------------------------------- */
typedef struct niff_name {
    uint32_t offset;
    uint32_t this_name_index, name_header_size, name_size;
    char *name;        /* NUL-terminated copy of the string */
    uint32_t name_pad; /* NUL bytes after the string in the file (0 ok when length % 4 == 0) */
} niff_name;

typedef struct niff_external_name {
    uint32_t offset;
    uint32_t this_external_name_index, external_name_header_size, external_name_size;
    char *external_name;
    uint32_t external_name_pad;
} niff_external_name;

/* ---- CiImg, ColorPalette (§4.9) -------------------------------------- */
typedef struct niff_ci_img {
    uint32_t offset;
    uint32_t this_ci_img_index, ci_img_size, ci_img_name_index;
    uint32_t ci_img_width, ci_img_height, ci_img_pixel_depth;
    uint32_t reserved[12];
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    uint32_t pixel_index_array_num; /* words on disk (not a file field) */
    uint32_t *pixel_index_array;
    niff_blob nintendo_extension_block, user_extension_block;
} niff_ci_img;

typedef struct niff_color_palette {
    uint32_t offset;
    uint32_t this_color_palette_index, color_palette_size, color_palette_name_index;
    uint32_t color_num, color_type;
    uint32_t reserved[13];
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    uint32_t color_array_num; /* words on disk (not a file field); color_num / 2 when valid */
    uint32_t *color_array;
    niff_blob nintendo_extension_block, user_extension_block;
} niff_color_palette;

/* ---- EnvelopeList (§4.1 - §4.5) -------------------------------------- */
typedef struct niff_full_weighted_part {
    uint32_t offset;
    uint32_t this_full_weighted_part_index, full_weighted_part_size;
    uint32_t full_weighted_part_name_index;
    uint32_t kind_of_transform_node_full, transform_node_index_full;
    uint32_t external_transform_obj_file_name_index, external_transform_obj_name_index;
    uint32_t full_weighted_vtx_group_index, full_weighted_vtx_nv_group_index;
    uint32_t full_weighted_tri_nv_group_index, full_weighted_vtx_color_group_index;
    uint32_t full_weighted_tri_color_group_index, full_weighted_st_group_index;
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    niff_blob nintendo_extension_block, user_extension_block;
} niff_full_weighted_part;

typedef struct niff_weighted_part {
    uint32_t offset;
    uint32_t this_weighted_part_index, weighted_part_size, weighted_part_name_index;
    uint32_t affected_node_num, weight_st_group_index, external_affected_obj_num;
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    uint32_t *kind_of_affected_node;                 /* affected_node_num */
    uint32_t *affected_node_index;                   /* affected_node_num */
    uint32_t *external_affected_obj_file_name_index; /* external_affected_obj_num */
    uint32_t *external_affected_obj_name_index;      /* external_affected_obj_num */
    /* one slot per node: affected_node_num + external_affected_obj_num */
    uint32_t *weight_group_index, *weight_vtx_group_index, *weight_vtx_nv_group_index;
    uint32_t *weight_tri_nv_group_index, *weight_vtx_color_group_index;
    uint32_t *weight_tri_color_group_index;
    niff_blob nintendo_extension_block, user_extension_block;
} niff_weighted_part;

typedef struct niff_morph_part {
    uint32_t offset;
    uint32_t this_morph_part_index, morph_part_size, morph_part_name_index;
    uint32_t kind_of_node0, node_index0;
    uint32_t external_obj0_file_name_index, external_obj0_name_index;
    uint32_t kind_of_node1, node_index1;
    uint32_t external_obj1_file_name_index, external_obj1_name_index;
    uint32_t morph_st_group_index, table_num;
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    /* one entry per table: table_num */
    uint32_t *morph_vtx_group_index, *morph_vtx_nv_group_index, *morph_tri_nv_group_index;
    uint32_t *morph_vtx_color_group_index, *morph_tri_color_group_index;
    niff_blob nintendo_extension_block, user_extension_block;
} niff_morph_part;

typedef struct niff_envelope_vtx {
    uint32_t kind_of_envelope_part, envelope_part_index;
    uint32_t vtx_index, st_index, vtx_nv_index, vtx_color_index, weight_index;
} niff_envelope_vtx;

typedef struct niff_envelope_tri {
    uint32_t offset;
    uint32_t this_envelope_tri_index, envelope_tri_size;
    uint32_t kind_of_envelope_for_tri, envelope_part_index_for_tri;
    uint32_t tri_nv_index, tri_color_index, weight_index_tri;
    niff_envelope_vtx envelope_vtx[3];
} niff_envelope_tri;

typedef struct niff_envelope {
    uint32_t offset;
    uint32_t this_envelope_index, envelope_size, envelope_name_index, envelope_type;
    uint32_t full_weighted_part_num, weighted_part_num, morph_part_num, envelope_tri_num;
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    niff_full_weighted_part *full_weighted_part;
    niff_weighted_part *weighted_part;
    niff_morph_part *morph_part;
    niff_envelope_tri *envelope_tri;
    niff_blob nintendo_extension_block, user_extension_block;
} niff_envelope;

/* ---- WeightList (§4.6) ----------------------------------------------- */
typedef struct niff_weight_group {
    uint32_t offset;
    uint32_t this_weight_group_index, weight_group_size, weight_group_name_index, weight_num;
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    float *weight; /* weight_num, percent (0..100) */
    niff_blob nintendo_extension_block, user_extension_block;
} niff_weight_group;

/* ---- ClusterList (§4.7) ---------------------------------------------- */
typedef struct niff_cluster {
    uint32_t offset;
    uint32_t this_cluster_index, cluster_size, cluster_name_index;
    uint32_t kind_of_transform_node, transform_node_index;
    uint32_t external_transform_obj_file_name_index, external_transform_obj_name_index;
    uint32_t cluster_vtx_group_index, cluster_vtx_nv_group_index, cluster_tri_nv_group_index;
    uint32_t cluster_vtx_color_group_index, cluster_tri_color_group_index;
    uint32_t cluster_st_group_index;
} niff_cluster;

typedef struct niff_cluster_vtx {
    uint32_t kind_of_cluster, cluster_index, vtx_index, st_index, vtx_nv_index, vtx_color_index;
} niff_cluster_vtx;

typedef struct niff_cluster_tri {
    uint32_t offset;
    uint32_t this_cluster_tri_index, cluster_tri_size;
    uint32_t kind_of_cluster_for_tri, cluster_index_for_tri, tri_nv_index, tri_color_index;
    niff_cluster_vtx cluster_vtx[3];
} niff_cluster_tri;

typedef struct niff_cluster_shape {
    uint32_t offset;
    uint32_t this_cluster_shape_index, cluster_shape_size, cluster_shape_name_index;
    uint32_t cluster_shape_type, cluster_num, cluster_tri_num;
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    niff_cluster *cluster;         /* cluster_num */
    niff_cluster_tri *cluster_tri; /* cluster_tri_num */
    niff_blob nintendo_extension_block, user_extension_block;
} niff_cluster_shape;

/* ---- ChainRoot, Joint, Effector (§4.8) ------------------------------- */
typedef struct niff_chain_root {
    uint32_t offset;
    uint32_t this_chain_root_index, chain_root_size, chain_root_name_index, chain_root_type;
    uint32_t obj_num, external_obj_num, anim_index, joint_index;
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    uint32_t *obj_index;                                              /* obj_num */
    uint32_t *external_obj_file_name_index, *external_obj_name_index; /* external_obj_num */
    niff_blob nintendo_extension_block, user_extension_block;
} niff_chain_root;

typedef struct niff_joint {
    uint32_t offset;
    uint32_t this_joint_index, joint_size, joint_name_index, joint_type;
    float joint_length, resplane_axis_x, resplane_axis_y, resplane_axis_z;
    uint32_t obj_num, external_obj_num, joint_index, effector_index, anim_index;
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    uint32_t *obj_index;
    uint32_t *external_obj_file_name_index, *external_obj_name_index;
    niff_blob nintendo_extension_block, user_extension_block;
} niff_joint;

typedef struct niff_effector {
    uint32_t offset;
    uint32_t this_effector_index, effector_size, effector_name_index, effector_type;
    uint32_t obj_num, external_obj_num, anim_index;
    uint32_t nintendo_extension_block_size, user_extension_block_size;
    uint32_t *obj_index;
    uint32_t *external_obj_file_name_index, *external_obj_name_index;
    niff_blob nintendo_extension_block, user_extension_block;
} niff_effector;

/* ---- lists ------------------------------------------------------------
 * Every list except SceneList has the generic header (§2.3): tag,
 * header size, list size, count(s), extension block sizes, the per-element
 * size array(s) (recomputed by the writer, not kept), the elements, then the
 * list's own extension blocks. */
#define NIFF_LIST_HEAD_(x) \
    uint32_t offset;       \
    uint32_t x##_list_header_size, x##_list_size;

#define NIFF_LIST_TAIL_                                                \
    uint32_t nintendo_extension_block_size, user_extension_block_size; \
    niff_blob nintendo_extension_block, user_extension_block;

typedef struct niff_env_list {
    NIFF_LIST_HEAD_(env) uint32_t env_num;
    niff_env *env;
    NIFF_LIST_TAIL_
} niff_env_list;
typedef struct niff_cam_list {
    NIFF_LIST_HEAD_(cam) uint32_t cam_num;
    niff_cam *cam;
    NIFF_LIST_TAIL_
} niff_cam_list;
typedef struct niff_light_list {
    NIFF_LIST_HEAD_(light) uint32_t light_num;
    niff_light *light;
    NIFF_LIST_TAIL_
} niff_light_list;
typedef struct niff_obj_list {
    NIFF_LIST_HEAD_(obj) uint32_t obj_num;
    niff_obj *obj;
    NIFF_LIST_TAIL_
} niff_obj_list;
typedef struct niff_shape_list {
    NIFF_LIST_HEAD_(shape) uint32_t shape_num;
    niff_shape *shape;
    NIFF_LIST_TAIL_
} niff_shape_list;
typedef struct niff_vtx_list {
    NIFF_LIST_HEAD_(vtx) uint32_t vtx_group_num;
    niff_vtx_group *vtx_group;
    NIFF_LIST_TAIL_
} niff_vtx_list;
typedef struct niff_tri_list {
    NIFF_LIST_HEAD_(tri) uint32_t tri_group_num;
    niff_tri_group *tri_group;
    NIFF_LIST_TAIL_
} niff_tri_list;
typedef struct niff_color_list {
    NIFF_LIST_HEAD_(color)
    uint32_t tri_color_group_num, vtx_color_group_num;
    niff_tri_color_group *tri_color_group;
    niff_vtx_color_group *vtx_color_group;
    NIFF_LIST_TAIL_
} niff_color_list;
typedef struct niff_vector_list {
    NIFF_LIST_HEAD_(vector)
    uint32_t tri_nv_group_num, vtx_nv_group_num;
    niff_tri_nv_group *tri_nv_group;
    niff_vtx_nv_group *vtx_nv_group;
    NIFF_LIST_TAIL_
} niff_vector_list;
typedef struct niff_st_list {
    NIFF_LIST_HEAD_(st) uint32_t st_group_num;
    niff_st_group *st_group;
    NIFF_LIST_TAIL_
} niff_st_list;
typedef struct niff_part_list {
    NIFF_LIST_HEAD_(part) uint32_t part_num;
    niff_part *part;
    NIFF_LIST_TAIL_
} niff_part_list;
typedef struct niff_mat_list {
    NIFF_LIST_HEAD_(mat) uint32_t mat_num;
    niff_mat *mat;
    NIFF_LIST_TAIL_
} niff_mat_list;
typedef struct niff_tex_list {
    NIFF_LIST_HEAD_(tex) uint32_t tex_num;
    niff_tex *tex;
    NIFF_LIST_TAIL_
} niff_tex_list;
typedef struct niff_tex_img_list {
    NIFF_LIST_HEAD_(tex_img) uint32_t tex_img_num;
    niff_tex_img *tex_img;
    NIFF_LIST_TAIL_
} niff_tex_img_list;
typedef struct niff_anim_list {
    NIFF_LIST_HEAD_(anim) uint32_t anim_group_num;
    niff_anim_group *anim_group;
    NIFF_LIST_TAIL_
} niff_anim_list;
/* No real file has collision data: CollGroups are kept as raw bytes, each
 * blob one whole CollGroup starting with its tag. */
typedef struct niff_coll_list {
    NIFF_LIST_HEAD_(coll) uint32_t coll_group_num;
    niff_blob *coll_group;
    NIFF_LIST_TAIL_
} niff_coll_list;
typedef struct niff_switch_list {
    NIFF_LIST_HEAD_(switch) uint32_t switch_num;
    niff_switch *switch_;
    NIFF_LIST_TAIL_
} niff_switch_list;
typedef struct niff_name_list {
    NIFF_LIST_HEAD_(name) uint32_t name_num;
    niff_name *name;
    NIFF_LIST_TAIL_
} niff_name_list;
typedef struct niff_ci_img_list {
    NIFF_LIST_HEAD_(ci_img) uint32_t ci_img_num;
    niff_ci_img *ci_img;
    NIFF_LIST_TAIL_
} niff_ci_img_list;
typedef struct niff_color_palette_list {
    NIFF_LIST_HEAD_(color_palette) uint32_t color_palette_num;
    niff_color_palette *color_palette;
    NIFF_LIST_TAIL_
} niff_color_palette_list;
typedef struct niff_envelope_list {
    NIFF_LIST_HEAD_(envelope) uint32_t envelope_num;
    niff_envelope *envelope;
    NIFF_LIST_TAIL_
} niff_envelope_list;
typedef struct niff_cluster_list {
    NIFF_LIST_HEAD_(cluster) uint32_t cluster_shape_num;
    niff_cluster_shape *cluster_shape;
    NIFF_LIST_TAIL_
} niff_cluster_list;
typedef struct niff_weight_list {
    NIFF_LIST_HEAD_(weight) uint32_t weight_group_num;
    niff_weight_group *weight_group;
    NIFF_LIST_TAIL_
} niff_weight_list;
typedef struct niff_chain_root_list {
    NIFF_LIST_HEAD_(chain_root) uint32_t chain_root_num;
    niff_chain_root *chain_root;
    NIFF_LIST_TAIL_
} niff_chain_root_list;
typedef struct niff_joint_list {
    NIFF_LIST_HEAD_(joint) uint32_t joint_num;
    niff_joint *joint;
    NIFF_LIST_TAIL_
} niff_joint_list;
typedef struct niff_effector_list {
    NIFF_LIST_HEAD_(effector) uint32_t effector_num;
    niff_effector *effector;
    NIFF_LIST_TAIL_
} niff_effector_list;
typedef struct niff_external_name_list {
    NIFF_LIST_HEAD_(external_name) uint32_t external_name_num;
    niff_external_name *external_name;
    NIFF_LIST_TAIL_
} niff_external_name_list;

#undef NIFF_LIST_HEAD_
#undef NIFF_LIST_TAIL_

/* ---- the file -------------------------------------------------------- */
typedef struct niff_file {
    niff_file_header file_header;
    niff_scene scene_list;
    niff_env_list env_list;
    niff_cam_list cam_list;
    niff_light_list light_list;
    niff_obj_list obj_list;
    niff_shape_list shape_list;
    niff_vtx_list vtx_list;
    niff_tri_list tri_list;
    niff_color_list color_list;
    niff_vector_list vector_list;
    niff_st_list st_list;
    niff_part_list part_list;
    niff_mat_list mat_list;
    niff_tex_list tex_list;
    niff_tex_img_list tex_img_list;
    niff_anim_list anim_list;
    niff_coll_list coll_list;
    niff_switch_list switch_list;
    niff_name_list name_list;
    niff_ci_img_list ci_img_list;
    niff_color_palette_list color_palette_list;
    niff_envelope_list envelope_list;
    niff_cluster_list cluster_list;
    niff_weight_list weight_list;
    niff_chain_root_list chain_root_list;
    niff_joint_list joint_list;
    niff_effector_list effector_list;
    niff_external_name_list external_name_list;

    /* The lists present, in file order. The writer writes exactly these, in
     * this order; a list not named here is absent from the file (a NIFF 2.0
     * file may lack ClusterList and ExternalNameList, R3). */
    uint32_t list_order_num;
    niff_list_id list_order[NIFF_LIST_COUNT];

    struct niffi_arena *arena_; /* owns every allocation of the model */
} niff_file;

#ifdef __cplusplus
}
#endif

#endif
