/* Every NIFF 1.0 / 2.0 structure, field by field, in file order
 * (docs/format.md §2-§4). The tables are the single statement of the
 * layout; read.c, write.c, visit.c and diff.c interpret them, and
 * schema_lookup.c answers questions about them. */
#include "format/schema.h"

#include <stddef.h>

/* The tables are laid out by hand, one spec field a line. */
/* clang-format off */
#define NO NIFFI_NO_MEMBER
/* Each table is written inside #define ST <its model struct>; the field
 * macros name members of ST. The _IN forms take the struct as an argument,
 * for GROUP and GLIST, which make a whole table from one line. */
#define M_IN(st, x) ((uint16_t)offsetof(st, x))
#define M(x) M_IN(ST, x)

#define TAG(n, t) {.kind = NIFFI_TAG, .name = n, .member = NO, .count = NO, .count2 = NO, .arg = t}
#define VTAG(x) {.kind = NIFFI_VTAG, .name = #x, .member = M(x), .count = NO, .count2 = NO}
#define U32_IN(st, x) {.kind = NIFFI_U32, .name = #x, .member = M_IN(st, x), .count = NO, .count2 = NO}
#define U32(x) U32_IN(ST, x)
#define F32(x) {.kind = NIFFI_F32, .name = #x, .member = M(x), .count = NO, .count2 = NO}
#define SIZE_IN(st, x) {.kind = NIFFI_SIZE, .name = #x, .member = M_IN(st, x), .count = NO, .count2 = NO}
#define SIZE(x) SIZE_IN(ST, x)
#define HSIZE_IN(st, x, v) {.kind = NIFFI_HSIZE, .name = #x, .member = M_IN(st, x), .count = NO, .count2 = NO, .arg = v}
#define HSIZE(x, v) HSIZE_IN(ST, x, v)
#define NEBSIZE_IN(st)                                                                     \
    {.kind = NIFFI_NEBSIZE, .name = "nintendo_extension_block_size",                      \
     .member = M_IN(st, nintendo_extension_block_size), .count = NO, .count2 = NO}
#define NEBSIZE NEBSIZE_IN(ST)
/* `count` names the block itself, whose length the writer puts here */
#define UEBSIZE_IN(st)                                                                     \
    {.kind = NIFFI_UEBSIZE, .name = "user_extension_block_size",                          \
     .member = M_IN(st, user_extension_block_size), .count = M_IN(st, user_extension_block), .count2 = NO}
#define UEBSIZE UEBSIZE_IN(ST)
#define AU32(x, c) {.kind = NIFFI_ARR_U32, .name = #x, .member = M(x), .count = M(c), .count2 = NO}
#define AU32_2(x, c, c2) {.kind = NIFFI_ARR_U32, .name = #x, .member = M(x), .count = M(c), .count2 = M(c2)}
#define AU32_FN(x, fn) {.kind = NIFFI_ARR_U32, .name = #x, .member = M(x), .count = NO, .count2 = NO, .count_fn = fn}
#define AF32(x, c) {.kind = NIFFI_ARR_F32, .name = #x, .member = M(x), .count = M(c), .count2 = NO}
#define RECS_IN(st, x, c, t) {.kind = NIFFI_RECS, .name = #x, .member = M_IN(st, x), .count = M_IN(st, c), .count2 = NO, .type = &t}
#define RECS(x, c, t) RECS_IN(ST, x, c, t)
#define ELEMS(x, c, t) {.kind = NIFFI_ELEMS, .name = #x, .member = M(x), .count = M(c), .count2 = NO, .type = &t}
#define ELEMS_IN(st, n, x, c, t) {.kind = NIFFI_ELEMS, .name = n, .member = M_IN(st, x), .count = M_IN(st, c), .count2 = NO, .type = &t}
#define VARIANT(x, c, v) {.kind = NIFFI_VARIANT, .name = #x, .member = M(x), .count = M(c), .count2 = NO, .variants = v}
#define RAW_ELEMS(n, x, c) {.kind = NIFFI_RAW_ELEMS, .name = n, .member = M(x), .count = M(c), .count2 = NO}
#define SIZEARR_IN(st, n, x) {.kind = NIFFI_SIZEARR, .name = n, .member = NO, .count = NO, .count2 = NO, .arg = M_IN(st, x)}
#define SIZEARR(n, x) SIZEARR_IN(ST, n, x)
#define INLINE_U32(x, n) {.kind = NIFFI_INLINE_U32, .name = #x, .member = M(x), .count = NO, .count2 = NO, .arg = n}
#define INLINE_RECS(x, n, t) {.kind = NIFFI_INLINE_RECS, .name = #x, .member = M(x), .count = NO, .count2 = NO, .arg = n, .type = &t}
#define NEB {.kind = NIFFI_NEB, .name = "NintendoExtensionBlock", .member = NO, .count = NO, .count2 = NO}
#define NEB_END_IN(st)                                                                     \
    {.kind = NIFFI_NEB_END, .name = "nintendo_extension_block", .member = M_IN(st, nintendo_extension_block), \
     .count = NO, .count2 = NO}
#define NEB_END NEB_END_IN(ST)
#define UEB_IN(st)                                                                         \
    {.kind = NIFFI_UEB, .name = "user_extension_block", .member = M_IN(st, user_extension_block), \
     .count = NO, .count2 = NO}
#define UEB UEB_IN(ST)
#define REFAREA(x, flag) {.kind = NIFFI_REFAREA, .name = #x, .member = M(x), .count = NO, .count2 = NO, .arg = flag}
#define TEXAREA(x, sz) {.kind = NIFFI_TEXAREA, .name = #x, .member = M(x), .count = M(sz), .count2 = NO}
#define REST_BYTES(x) {.kind = NIFFI_REST_BYTES, .name = #x, .member = M(x), .count = NO, .count2 = NO}
#define REST_WORDS(x, c) {.kind = NIFFI_REST_WORDS, .name = #x, .member = M(x), .count = M(c), .count2 = NO}
#define NAME(n, x, pad) {.kind = NIFFI_NAME, .name = n, .member = M(x), .count = M(pad), .count2 = NO}
#define END {.kind = NIFFI_END, .name = NULL, .member = NO, .count = NO, .count2 = NO}

/* Links (schema.h): LINK / ALINK an index into the list of REF_<r>, with
 * NIFFI_LINK_* flags fl; NAMEREF a NameList index (0xffffffff: unnamed,
 * R25); EXTREF an ExternalNameList index of an external reference; KINDF
 * a kind_of_* word of kinds ks; BYKIND an index into the list its kind_of_*
 * word k names; THIS a this_*_index. */
#define LINK_IN(st, x, r, fl) {.kind = NIFFI_U32, .name = #x, .member = M_IN(st, x), .count = NO, .count2 = NO, .ref = NIFF_E_REF_##r, .link = (fl)}
#define LINK(x, r, fl) LINK_IN(ST, x, r, fl)
#define ALINK(x, c, r, fl) {.kind = NIFFI_ARR_U32, .name = #x, .member = M(x), .count = M(c), .count2 = NO, .ref = NIFF_E_REF_##r, .link = (fl)}
#define ALINK_2(x, c, c2, r, fl) {.kind = NIFFI_ARR_U32, .name = #x, .member = M(x), .count = M(c), .count2 = M(c2), .ref = NIFF_E_REF_##r, .link = (fl)}
#define ALINK_FN(x, fn, r, fl) {.kind = NIFFI_ARR_U32, .name = #x, .member = M(x), .count = NO, .count2 = NO, .count_fn = fn, .ref = NIFF_E_REF_##r, .link = (fl)}
#define NAMEREF_IN(st, x) LINK_IN(st, x, NAME, NIFFI_LINK_NONE_OK)
#define NAMEREF(x) NAMEREF_IN(ST, x)
#define EXTREF(x) LINK(x, EXTERNAL_NAME, NIFFI_LINK_EXTERNAL)
#define AEXTREF(x, c) ALINK(x, c, EXTERNAL_NAME, NIFFI_LINK_EXTERNAL)
#define AEXTREF_2(x, c, c2) ALINK_2(x, c, c2, EXTERNAL_NAME, NIFFI_LINK_EXTERNAL)
#define KINDF(x, ks, fl) {.kind = NIFFI_U32, .name = #x, .member = M(x), .count = NO, .count2 = NO, .link = NIFFI_LINK_KIND | (fl), .kinds = (ks)}
#define AKINDF(x, c, ks, fl) {.kind = NIFFI_ARR_U32, .name = #x, .member = M(x), .count = M(c), .count2 = NO, .link = NIFFI_LINK_KIND | (fl), .kinds = (ks)}
#define BYKIND(x, k, ks, fl) {.kind = NIFFI_U32, .name = #x, .member = M(x), .count = NO, .count2 = NO, .link = NIFFI_LINK_BY_KIND | (fl), .kinds = (ks), .kind_member = M(k)}
#define ABYKIND(x, c, k, ks, fl) {.kind = NIFFI_ARR_U32, .name = #x, .member = M(x), .count = M(c), .count2 = NO, .link = NIFFI_LINK_BY_KIND | (fl), .kinds = (ks), .kind_member = M(k)}
#define THIS_IN(st, x) {.kind = NIFFI_U32, .name = #x, .member = M_IN(st, x), .count = NO, .count2 = NO, .link = NIFFI_LINK_THIS}
#define THIS(x) THIS_IN(ST, x)
#define N NIFFI_LINK_NONE_OK
#define RULE NIFFI_LINK_RULE
#define NODES_EXT (NIFFI_K_NODES | NIFFI_K_EXTERNAL)

#define ELEMENT_IN(st, var, spec_name, fields_)                                      \
    const niffi_type var = {spec_name, sizeof(st), M_IN(st, offset), NIFF_E_ELEMENT_SIZE, fields_}
#define ELEMENT(var, spec_name, fields_) ELEMENT_IN(ST, var, spec_name, fields_)
#define RECORD(var, spec_name, fields_) \
    const niffi_type var = {spec_name, sizeof(ST), NO, NIFF_E_ELEMENT_SIZE, fields_}
#define LIST_IN(st, var, spec_name, fields_) \
    static const niffi_type var = {spec_name, sizeof(st), M_IN(st, offset), NIFF_E_LIST_SIZE, fields_}
#define LIST(var, spec_name, fields_) LIST_IN(ST, var, spec_name, fields_)

/* ---- FileHeader ---------------------------------------------------------- */
#define ST niff_file_header
static const niffi_field file_header_fields[] = {
    U32(version), U32(file_size), TAG("header_tag", NIFF_TAG_HEADER), SIZE(file_header_num_byte),
    U32(scene_list_num_byte), U32(env_list_num_byte), U32(cam_list_num_byte),
    U32(light_list_num_byte), U32(obj_list_num_byte), U32(shape_list_num_byte),
    U32(vtx_list_num_byte), U32(color_list_num_byte), U32(vector_list_num_byte),
    U32(st_list_num_byte), U32(tri_list_num_byte), U32(part_list_num_byte),
    U32(mat_list_num_byte), U32(tex_list_num_byte), U32(tex_img_list_num_byte),
    U32(anim_list_num_byte), U32(coll_list_num_byte), U32(switch_list_num_byte),
    U32(name_list_num_byte), NEBSIZE, UEBSIZE,
    NEB, U32(ci_img_list_num_byte), U32(color_palette_list_num_byte),
    U32(envelope_list_num_byte), U32(cluster_list_num_byte), U32(weight_list_num_byte),
    U32(chain_root_list_num_byte), U32(joint_list_num_byte), U32(effector_list_num_byte),
    U32(external_name_list_num_byte), NEB_END, UEB, END};
const niffi_type niffi_t_file_header = {"FileHeader", sizeof(ST), NO, NIFF_E_ELEMENT_SIZE,
                                        file_header_fields};
#undef ST

/* ---- SceneList (one SceneHeader, §3.1) ---------------------------------- */
#define ST niff_scene
static const niffi_field scene_fields[] = {
    TAG("scene_header_tag", NIFF_TAG_SCENE_HEADER), HSIZE(scene_header_size, 44), SIZE(scene_size),
    U32(scene_cfg), NAMEREF(scene_name_index), U32(scene_obj_link_num), U32(scene_env_link_num),
    U32(scene_cam_link_num), U32(scene_light_link_num), NEBSIZE, UEBSIZE,
    ALINK(scene_obj_link_index, scene_obj_link_num, OBJ, NIFFI_LINK_SWITCH), ALINK(scene_env_link_index, scene_env_link_num, ENV, 0),
    ALINK(scene_cam_link_index, scene_cam_link_num, CAM, 0),
    ALINK(scene_light_link_index, scene_light_link_num, LIGHT, 0),
    NEB, U32(scene_chain_root_link_num), U32(external_obj_num), U32(external_env_num),
    U32(external_cam_num), U32(external_light_num),
    ALINK(scene_chain_root_link_index, scene_chain_root_link_num, CHAIN_ROOT, 0),
    AEXTREF(external_obj_file_name_index, external_obj_num), AEXTREF(external_obj_name_index, external_obj_num),
    AEXTREF(external_env_file_name_index, external_env_num), AEXTREF(external_env_name_index, external_env_num),
    AEXTREF(external_cam_file_name_index, external_cam_num), AEXTREF(external_cam_name_index, external_cam_num),
    AEXTREF(external_light_file_name_index, external_light_num),
    AEXTREF(external_light_name_index, external_light_num), NEB_END, UEB, END};
const niffi_type niffi_t_scene = {"SceneList", sizeof(ST), M(offset), NIFF_E_LIST_SIZE, scene_fields};
#undef ST

/* ---- Env, Cam, Light (§3.2-§3.4) ---------------------------------------- */
#define ST niff_env
static const niffi_field env_fields[] = {
    TAG("env_tag", NIFF_TAG_ENV), THIS(this_env_index), SIZE(env_size), NAMEREF(env_name_index),
    U32(fog), U32(fog_color), U32(fog_near), U32(fog_far), U32(fill_color), U32(fill_depth),
    U32(bg_sprite_img), U32(bg_sprite_depth), NEBSIZE, UEBSIZE, NEB, NEB_END, UEB, END};
ELEMENT(niffi_t_env, "Env", env_fields);
#undef ST

#define ST niff_cam
static const niffi_field cam_fields[] = {
    TAG("cam_tag", NIFF_TAG_CAM), THIS(this_cam_index), SIZE(cam_size), NAMEREF(cam_name_index),
    U32(cam_type), F32(cam_near_clip), F32(cam_far_clip), F32(cam_right_clip),
    F32(cam_left_clip), F32(cam_top_clip), F32(cam_bottom_clip), F32(cam_fovy),
    F32(cam_aspect), F32(cam_scale), LINK(cam_lookat_obj, OBJ, N), LINK(cam_eye_obj, OBJ, N), LINK(cam_up_obj, OBJ, N),
    NEBSIZE, UEBSIZE,
    NEB, EXTREF(external_lookat_obj_file_name_index), EXTREF(external_lookat_obj_name_index),
    EXTREF(external_eye_obj_file_name_index), EXTREF(external_eye_obj_name_index),
    EXTREF(external_up_obj_file_name_index), EXTREF(external_up_obj_name_index), NEB_END, UEB, END};
ELEMENT(niffi_t_cam, "Cam", cam_fields);
#undef ST

#define ST niff_dir_light
static const niffi_field dir_light_direction_fields[] = {
    VTAG(dir_light_tag), THIS(this_dir_light_index), SIZE(dir_light_size), F32(dir_color_r),
    F32(dir_color_g), F32(dir_color_b), F32(dir_x), F32(dir_y), F32(dir_z), END};
static const niffi_field dir_light_position_fields[] = {
    VTAG(dir_light_tag), THIS(this_dir_light_index), SIZE(dir_light_size), F32(dir_color_r),
    F32(dir_color_g), F32(dir_color_b), F32(pos_x), F32(pos_y), F32(pos_z), F32(dir_a1),
    F32(dir_a2), END};
ELEMENT(niffi_t_dir_light, "DirLight", dir_light_direction_fields);
static ELEMENT(dir_light_position, "DirLight", dir_light_position_fields);
static const niffi_variant dir_light_variants[] = {
    {NIFF_TAG_DIR_LIGHT_DIRECTION, &niffi_t_dir_light},
    {NIFF_TAG_DIR_LIGHT_POSITION, &dir_light_position},
    {0, NULL}};
#undef ST

#define ST niff_light
static const niffi_field light_fields[] = {
    TAG("light_tag", NIFF_TAG_LIGHT), THIS(this_light_index), HSIZE(light_header_size, 48),
    SIZE(light_size), NAMEREF(light_name_index), U32(light_type), F32(ambient_r), F32(ambient_g),
    F32(ambient_b), U32(dir_light_num), NEBSIZE, UEBSIZE,
    VARIANT(dir_light, dir_light_num, dir_light_variants), NEB, NEB_END, UEB, END};
ELEMENT(niffi_t_light, "Light", light_fields);
#undef ST

/* ---- Obj, Shape (§3.5, §3.6) ------------------------------------------- */
#define ST niff_obj
static const niffi_field obj_fields[] = {
    TAG("obj_tag", NIFF_TAG_OBJ), THIS(this_obj_index), SIZE(obj_size), NAMEREF(obj_name_index),
    U32(obj_state), U32(obj_type), U32(obj_group), U32(obj_pri), U32(obj_render_cycle_type),
    U32(obj_render_pri), U32(obj_render_type0), U32(obj_render_type1), U32(have_link_billboard),
    U32(obj_lod_num), U32(obj_child_num), LINK(obj_parent_link, OBJ, N), LINK(obj_shape_link, SHAPE, N),
    LINK(obj_mat_link, MAT, N), LINK(obj_anim_link, ANIM_GROUP, N), LINK(obj_coll_link, COLL_GROUP, N), NEBSIZE, UEBSIZE,
    AF32(obj_lod_dist, obj_lod_num), ALINK(obj_lod_link, obj_lod_num, OBJ, 0),
    ALINK(obj_child_link, obj_child_num, OBJ, NIFFI_LINK_SWITCH),
    NEB, U32(obj_render_cycle_type_for_fog), U32(obj_render_pri_for_fog),
    U32(obj_render_type0_for_fog), U32(obj_render_type1_for_fog), U32(obj_chain_root_link_num),
    U32(external_obj_lod_num), U32(external_obj_num),
    ALINK(obj_chain_root_link, obj_chain_root_link_num, CHAIN_ROOT, 0),
    AF32(external_obj_lod_dist, external_obj_lod_num),
    AEXTREF(external_obj_lod_file_name_index, external_obj_lod_num),
    AEXTREF(external_obj_lod_name_index, external_obj_lod_num),
    AEXTREF(external_obj_file_name_index, external_obj_num),
    AEXTREF(external_obj_name_index, external_obj_num), NEB_END, UEB, END};
ELEMENT(niffi_t_obj, "Obj", obj_fields);
#undef ST

#define ST niff_shape
static const niffi_field shape_fields[] = {
    TAG("shape_tag", NIFF_TAG_SHAPE), THIS(this_shape_index), SIZE(shape_size),
    NAMEREF(shape_name_index), U32(shape_type), BYKIND(shape_tri_link, kind_of_node_for_geometry, NIFFI_K_GEOMETRY, RULE), LINK(shape_mat_link, MAT, N),
    U32(shape_part_num), NEBSIZE, UEBSIZE, ALINK(shape_part_link, shape_part_num, PART, 0),
    NEB, KINDF(kind_of_node_for_geometry, NIFFI_K_GEOMETRY, RULE), EXTREF(external_mat_file_name_index),
    EXTREF(external_mat_name_index), NEB_END, UEB, END};
ELEMENT(niffi_t_shape, "Shape", shape_fields);
#undef ST

/* ---- geometry groups (§3.7, §3.8) -------------------------------------- */
#define ST niff_vtx
static const niffi_field vtx_fields[] = {F32(x_coordinate), F32(y_coordinate), F32(z_coordinate), END};
static RECORD(vtx_rec, "Vtx", vtx_fields);
#undef ST
#define ST niff_color
static const niffi_field color_fields[] = {F32(red_component), F32(green_component),
                                           F32(blue_component), F32(alpha_component), END};
static RECORD(color_rec, "Color", color_fields);
#undef ST
#define ST niff_vector
static const niffi_field vector_fields[] = {F32(x_vector), F32(y_vector), F32(z_vector), END};
static RECORD(vector_rec, "Vector", vector_fields);
#undef ST
#define ST niff_st
static const niffi_field st_fields[] = {F32(s_texture_coordinate), F32(t_texture_coordinate), END};
static RECORD(st_rec, "St", st_fields);
#undef ST

#define ST niff_vtx_group
static const niffi_field vtx_group_fields[] = {
    TAG("vtx_group_tag", NIFF_TAG_VTX_GROUP), THIS(this_vtx_group_index),
    HSIZE(vtx_group_header_size, 24), SIZE(vtx_group_size), NAMEREF(vtx_group_name_index),
    U32(vtx_num), RECS(vtx, vtx_num, vtx_rec), END};
ELEMENT(niffi_t_vtx_group, "VtxGroup", vtx_group_fields);
#undef ST

/* The five colour, normal and St groups share one shape: tag, index, header
 * size (20), size, count, items; no name, no extension blocks. */
#define GROUP(var, spec, st, tagname, tag, idx, hsz, sz, num, items, rec)                        \
    static const niffi_field var##_fields[] = {TAG(tagname, tag), THIS_IN(st, idx), HSIZE_IN(st, hsz, 20), \
                                               SIZE_IN(st, sz), U32_IN(st, num),                  \
                                               RECS_IN(st, items, num, rec), END};                \
    ELEMENT_IN(st, niffi_t_##var, spec, var##_fields)

GROUP(tri_color_group, "TriColorGroup", niff_tri_color_group, "tri_color_group_tag",
      NIFF_TAG_TRI_COLOR_GROUP, this_tri_color_group_index, tri_color_group_header_size,
      tri_color_group_size, tri_color_num, tri_color, color_rec);
GROUP(vtx_color_group, "VtxColorGroup", niff_vtx_color_group, "vtx_color_group_tag",
      NIFF_TAG_VTX_COLOR_GROUP, this_vtx_color_group_index, vtx_color_group_header_size,
      vtx_color_group_size, vtx_color_num, vtx_color, color_rec);
GROUP(tri_nv_group, "TriNvGroup", niff_tri_nv_group, "tri_nv_group_tag", NIFF_TAG_TRI_NV_GROUP,
      this_tri_nv_group_index, tri_nv_group_header_size, tri_nv_group_size, tri_nv_num,
      tri_nv, vector_rec);
GROUP(vtx_nv_group, "VtxNvGroup", niff_vtx_nv_group, "vtx_nv_group_tag", NIFF_TAG_VTX_NV_GROUP,
      this_vtx_nv_group_index, vtx_nv_group_header_size, vtx_nv_group_size, vtx_nv_num,
      vtx_nv, vector_rec);
GROUP(st_group, "StGroup", niff_st_group, "st_group_tag", NIFF_TAG_ST_GROUP, this_st_group_index,
      st_group_header_size, st_group_size, st_num, st, st_rec);
#undef GROUP

/* ---- TriList (§3.9) ------------------------------------------------------ */
#define ST niff_tri
static const niffi_field tri_fields[] = {
    TAG("tri_tag", NIFF_TAG_TRI), THIS(this_tri_index), SIZE(tri_size), U32(tri_nv_index),
    U32(tri_color_index), U32(vtx_index0), U32(st_index0), U32(vtx_nv_index0),
    U32(vtx_color_index0), U32(vtx_index1), U32(st_index1), U32(vtx_nv_index1),
    U32(vtx_color_index1), U32(vtx_index2), U32(st_index2), U32(vtx_nv_index2),
    U32(vtx_color_index2), NEBSIZE, UEBSIZE, NEB, NEB_END, UEB, END};
ELEMENT(niffi_t_tri, "Tri", tri_fields);
#undef ST

#define ST niff_tri_group
static const niffi_field tri_group_fields[] = {
    TAG("tri_group_tag", NIFF_TAG_TRI_GROUP), THIS(this_tri_group_index),
    HSIZE(tri_group_header_size, 32), SIZE(tri_group_size), NAMEREF(tri_group_name_index),
    U32(tri_anim_type), U32(tri_anim_frame_num), U32(tri_num),
    REFAREA(vtx, NIFF_TRI_ANIM_VTX_FULL), REFAREA(tri_color, NIFF_TRI_ANIM_TRI_COLOR_FULL),
    REFAREA(vtx_color, NIFF_TRI_ANIM_VTX_COLOR_FULL), REFAREA(tri_nv, NIFF_TRI_ANIM_TRI_NV_FULL),
    REFAREA(vtx_nv, NIFF_TRI_ANIM_VTX_NV_FULL), REFAREA(st, NIFF_TRI_ANIM_ST_FULL),
    ELEMS(tri, tri_num, niffi_t_tri), END};
ELEMENT(niffi_t_tri_group, "TriGroup", tri_group_fields);
#undef ST

/* ---- Part, Mat (§3.10, §3.11) ------------------------------------------ */
#define ST niff_part
static const niffi_field part_fields[] = {
    TAG("part_tag", NIFF_TAG_PART), THIS(this_part_index), SIZE(part_size), NAMEREF(part_name_index),
    LINK(mat_index, MAT, NIFFI_LINK_SHAPE_MAT), LINK(tri_group_index, TRI_GROUP, N | RULE), U32(part_tri_num), NEBSIZE, UEBSIZE,
    ALINK(tri_index, part_tri_num, GEOMETRY_TRI, RULE), NEB, NEB_END, UEB, END};
ELEMENT(niffi_t_part, "Part", part_fields);
#undef ST

#define ST niff_prim_color_anim
static const niffi_field prim_color_anim_fields[] = {
    U32(interpolation_type), U32(key), F32(prim_color_anim_red), F32(prim_color_anim_green),
    F32(prim_color_anim_blue), F32(prim_color_anim_alpha), END};
static RECORD(prim_color_anim_rec, "PrimColorAnim", prim_color_anim_fields);
#undef ST

#define ST niff_mat
static const niffi_field mat_fields[] = {
    TAG("mat_tag", NIFF_TAG_MAT), THIS(this_mat_index), SIZE(mat_size), NAMEREF(mat_name_index),
    U32(mat_type), U32(mat_shade_type), U32(mat_color_type0), U32(mat_color_type1),
    U32(mat_alpha_type0), U32(mat_alpha_type1), F32(prim_red), F32(prim_green), F32(prim_blue),
    F32(prim_alpha), U32(user_flag0), U32(user_flag1), U32(user_flag2), U32(user_flag3),
    U32(user_flag4), U32(user_flag5), U32(user_flag6), U32(user_flag7), LINK(local_light_index, LIGHT, N | RULE),
    U32(tex_num), NEBSIZE, UEBSIZE, ALINK(tex_index, tex_num, TEX, 0),
    NEB, F32(ambient_red), F32(ambient_green), F32(ambient_blue), F32(ambient_alpha),
    F32(emission_red), F32(emission_green), F32(emission_blue), F32(emission_alpha),
    F32(diffuse_red), F32(diffuse_green), F32(diffuse_blue), F32(diffuse_alpha),
    U32(mat_type_for_fog), U32(mat_color_type0_for_fog), U32(mat_color_type1_for_fog),
    U32(mat_alpha_type0_for_fog), U32(mat_alpha_type1_for_fog), F32(prim_red_for_fog),
    F32(prim_green_for_fog), F32(prim_blue_for_fog), F32(prim_alpha_for_fog),
    EXTREF(external_local_light_file_name_index), EXTREF(external_local_light_name_index),
    U32(external_tex_num), U32(prim_color_anim_num), U32(prim_color_anim_num_for_fog),
    AEXTREF(external_tex_file_name_index, external_tex_num),
    AEXTREF(external_tex_name_index, external_tex_num),
    RECS(prim_color_anim, prim_color_anim_num, prim_color_anim_rec),
    RECS(prim_color_anim_for_fog, prim_color_anim_num_for_fog, prim_color_anim_rec),
    NEB_END, UEB, END};
ELEMENT(niffi_t_mat, "Mat", mat_fields);
#undef ST

/* ---- Tex, TexImg (§3.12, §3.13) ---------------------------------------- */
static uint32_t tex_palette_count(const void *elem)
{
    return niffi_tex_palette_count(elem);
}

#define ST niff_tex
static const niffi_field tex_fields[] = {
    TAG("tex_tag", NIFF_TAG_TEX), THIS(this_tex_index), HSIZE(tex_header_size, 52), SIZE(tex_size),
    NAMEREF(tex_name_index), U32(tex_type), U32(tex_wrap_s), U32(tex_wrap_t), U32(tex_anim),
    U32(tex_data_area_size), U32(tex_anim_frame_rate), NEBSIZE, UEBSIZE,
    TEXAREA(tex_data_area, tex_data_area_size),
    NEB, U32(tex_filter), U32(use_perspective_correction), U32(mipmap_level),
    U32(use_color_palette), U32(external_tex_img_num),
    ALINK_FN(color_palette_index, tex_palette_count, COLOR_PALETTE, 0), AU32_FN(tlut_palette_number, tex_palette_count),
    AEXTREF(external_tex_img_file_name_index, external_tex_img_num),
    AEXTREF(external_tex_img_name_index, external_tex_img_num),
    AEXTREF(external_color_palette_file_name_index, external_tex_img_num),
    AEXTREF(external_color_palette_name_index, external_tex_img_num), NEB_END, UEB, END};
ELEMENT(niffi_t_tex, "Tex", tex_fields);
#undef ST

#define ST niff_tex_img
static const niffi_field tex_img_fields[] = {
    TAG("tex_img_tag", NIFF_TAG_TEX_IMG), THIS(this_tex_img_index), HSIZE(tex_img_header_size, 24),
    SIZE(tex_img_size), NEBSIZE, UEBSIZE, REST_BYTES(tex_img_data),
    NEB, U32(mipmap_max_level), AU32(mipmap_img_offset, mipmap_max_level), NEB_END, UEB, END};
ELEMENT(niffi_t_tex_img, "TexImg", tex_img_fields);
#undef ST

/* ---- AnimList (§3.14) ---------------------------------------------------- */
#define ST niff_anim
#define ANIM_TRS                                                                           \
    F32(translate_x), F32(translate_y), F32(translate_z), F32(rotate_axis_x),             \
        F32(rotate_axis_y), F32(rotate_axis_z), F32(rotate_expand_flag), F32(scale_x),    \
        F32(scale_y), F32(scale_z)
static const niffi_field anim_static_fields[] = {VTAG(anim_tag), THIS(this_anim_index),
                                                 SIZE(anim_size), ANIM_TRS, END};
static const niffi_field anim_key_fields[] = {VTAG(anim_tag), THIS(this_anim_index), SIZE(anim_size),
                                              U32(key), U32(next_key), U32(interpolation_type),
                                              ANIM_TRS, END};
static const niffi_field anim_billboard_fields[] = {VTAG(anim_tag), THIS(this_anim_index),
                                                    SIZE(anim_size), LINK(lookat_obj_index, OBJ, 0),
                                                    LINK(upper_obj_index, OBJ, 0), END};
#undef ANIM_TRS
ELEMENT(niffi_t_anim_static, "Anim", anim_static_fields);
ELEMENT(niffi_t_anim_key, "Anim", anim_key_fields);
ELEMENT(niffi_t_anim_billboard, "Anim", anim_billboard_fields);
static const niffi_variant anim_variants[] = {
    {NIFF_TAG_ANIM_STATIC, &niffi_t_anim_static},   {NIFF_TAG_ANIM_CONST, &niffi_t_anim_static},
    {NIFF_TAG_ANIM_FULL, &niffi_t_anim_static},     {NIFF_TAG_ANIM_KEY, &niffi_t_anim_key},
    {NIFF_TAG_ANIM_BILLBOARD_OBJ, &niffi_t_anim_billboard}, {0, NULL}};
#undef ST

#define ST niff_rotate_axis_key
static const niffi_field rotate_axis_key_fields[] = {
    U32(interpolation_type), U32(key), F32(axis_x), F32(axis_y), F32(axis_z),
    F32(rotation_angle), F32(differential_axis_x), F32(differential_axis_y),
    F32(differential_axis_z), F32(differential_rotation_angle), END};
static RECORD(rotate_axis_key_rec, "RotateAxis", rotate_axis_key_fields);
#undef ST
#define ST niff_rotate_key
static const niffi_field rotate_key_fields[] = {U32(interpolation_type), U32(key), F32(rotate_angle),
                                                F32(differential_rotate_angle), END};
static RECORD(rotate_key_rec, "Rotate", rotate_key_fields);
#undef ST
#define ST niff_orientation_xy_key
static const niffi_field orientation_xy_key_fields[] = {
    U32(interpolation_type), U32(key), F32(x_axis_x), F32(x_axis_y), F32(x_axis_z),
    F32(y_axis_x), F32(y_axis_y), F32(y_axis_z), F32(differential_x_axis_x),
    F32(differential_x_axis_y), F32(differential_x_axis_z), F32(differential_y_axis_x),
    F32(differential_y_axis_y), F32(differential_y_axis_z), END};
static RECORD(orientation_xy_key_rec, "OrientationXY", orientation_xy_key_fields);
#undef ST
#define ST niff_translation_key
static const niffi_field translation_key_fields[] = {
    U32(interpolation_type), U32(key), F32(translate_x), F32(translate_y), F32(translate_z),
    F32(differential_translate_x), F32(differential_translate_y), F32(differential_translate_z),
    END};
static RECORD(translation_key_rec, "Translation", translation_key_fields);
#undef ST
#define ST niff_scale_key
static const niffi_field scale_key_fields[] = {
    U32(interpolation_type), U32(key), F32(scale_x), F32(scale_y), F32(scale_z),
    F32(differential_scale_x), F32(differential_scale_y), F32(differential_scale_z), END};
static RECORD(scale_key_rec, "Scale", scale_key_fields);
#undef ST

#define ST niff_anim_group
static const niffi_field anim_group_fields[] = {
    TAG("anim_group_tag", NIFF_TAG_ANIM_GROUP), THIS(this_anim_group_index),
    HSIZE(anim_group_header_size, 48), SIZE(anim_group_size), NAMEREF(anim_name_index),
    U32(anim_type), U32(frame_rate), U32(anim_num), U32(anim_loop), U32(anim_rot_mtx_order),
    NEBSIZE, UEBSIZE, VARIANT(anim, anim_num, anim_variants),
    NEB, U32(use_animation_channel), U32(rotate_axis_num), U32(rotate_x_num), U32(rotate_y_num),
    U32(rotate_z_num), U32(orientation_xy_num), U32(translation_num), U32(unique_scale_num),
    U32(classical_scale_num),
    KINDF(kind_of_orientation_constraint_node, NODES_EXT, 0), BYKIND(orientation_constraint_node, kind_of_orientation_constraint_node, NODES_EXT, RULE),
    KINDF(kind_of_direction_constraint_node, NODES_EXT, 0), BYKIND(direction_constraint_node, kind_of_direction_constraint_node, NODES_EXT, RULE),
    KINDF(kind_of_upvector_constraint_node, NODES_EXT, 0), BYKIND(upvector_constraint_node, kind_of_upvector_constraint_node, NODES_EXT, RULE),
    KINDF(kind_of_preferred_axis_constraint_node, NODES_EXT, 0), BYKIND(preferred_axis_constraint_node, kind_of_preferred_axis_constraint_node, NODES_EXT, RULE),
    KINDF(kind_of_position_constraint_node, NODES_EXT, 0), BYKIND(position_constraint_node, kind_of_position_constraint_node, NODES_EXT, RULE),
    KINDF(kind_of_unique_scale_constraint_node, NODES_EXT, 0), BYKIND(unique_scale_constraint_node, kind_of_unique_scale_constraint_node, NODES_EXT, RULE),
    KINDF(kind_of_classical_scale_constraint_node, NODES_EXT, 0), BYKIND(classical_scale_constraint_node, kind_of_classical_scale_constraint_node, NODES_EXT, RULE),
    EXTREF(external_orientation_constraint_file_name_index),
    EXTREF(external_orientation_constraint_obj_name_index),
    EXTREF(external_direction_constraint_file_name_index),
    EXTREF(external_direction_constraint_obj_name_index),
    EXTREF(external_upvector_constraint_file_name_index),
    EXTREF(external_upvector_constraint_obj_name_index),
    EXTREF(external_preferred_axis_constraint_file_name_index),
    EXTREF(external_preferred_axis_constraint_obj_name_index),
    EXTREF(external_position_constraint_file_name_index),
    EXTREF(external_position_constraint_obj_name_index),
    EXTREF(external_unique_scale_constraint_file_name_index),
    EXTREF(external_unique_scale_constraint_obj_name_index),
    EXTREF(external_classical_scale_constraint_file_name_index),
    EXTREF(external_classical_scale_constraint_obj_name_index),
    RECS(rotate_axis, rotate_axis_num, rotate_axis_key_rec),
    RECS(rotate_x, rotate_x_num, rotate_key_rec), RECS(rotate_y, rotate_y_num, rotate_key_rec),
    RECS(rotate_z, rotate_z_num, rotate_key_rec),
    RECS(orientation_xy, orientation_xy_num, orientation_xy_key_rec),
    RECS(translation, translation_num, translation_key_rec),
    RECS(unique_scale, unique_scale_num, scale_key_rec),
    RECS(classical_scale, classical_scale_num, scale_key_rec), NEB_END, UEB, END};
ELEMENT(niffi_t_anim_group, "AnimGroup", anim_group_fields);
#undef ST

/* ---- Switch, Name, ExternalName (§3.15, §3.16) ------------------------- */
#define ST niff_switch
static const niffi_field switch_fields[] = {
    TAG("switch_tag", NIFF_TAG_SWITCH), THIS(this_switch_index), SIZE(switch_size),
    U32(link_list_type), U32(default_link_index), U32(case_node_num), U32(switch_condition),
    NEBSIZE, UEBSIZE, AU32(case_val, case_node_num), AU32(case_dest_index, case_node_num),
    NEB, NEB_END, UEB, END};
ELEMENT(niffi_t_switch, "Switch", switch_fields);
#undef ST

#define ST niff_name
static const niffi_field name_fields[] = {TAG("name_tag", NIFF_TAG_NAME), THIS(this_name_index),
                                          HSIZE(name_header_size, 16), SIZE(name_size),
                                          NAME("node_name", name, name_pad), END};
ELEMENT(niffi_t_name, "Name", name_fields);
#undef ST

#define ST niff_external_name
static const niffi_field external_name_fields[] = {
    TAG("external_name_tag", NIFF_TAG_EXTERNAL_NAME), THIS(this_external_name_index),
    HSIZE(external_name_header_size, 16), SIZE(external_name_size),
    NAME("external_node_name", external_name, external_name_pad), END};
ELEMENT(niffi_t_external_name, "ExternalName", external_name_fields);
#undef ST

/* ---- CiImg, ColorPalette (§4.9) ---------------------------------------- */
#define ST niff_ci_img
static const niffi_field ci_img_fields[] = {
    TAG("ci_img_tag", NIFF_TAG_CI_IMG), THIS(this_ci_img_index), SIZE(ci_img_size),
    NAMEREF(ci_img_name_index), U32(ci_img_width), U32(ci_img_height), U32(ci_img_pixel_depth),
    INLINE_U32(reserved, 12), NEBSIZE, UEBSIZE,
    REST_WORDS(pixel_index_array, pixel_index_array_num), NEB, NEB_END, UEB, END};
ELEMENT(niffi_t_ci_img, "CiImg", ci_img_fields);
#undef ST

#define ST niff_color_palette
static const niffi_field color_palette_fields[] = {
    TAG("color_palette_tag", NIFF_TAG_COLOR_PALETTE), THIS(this_color_palette_index),
    SIZE(color_palette_size), NAMEREF(color_palette_name_index), U32(color_num), U32(color_type),
    INLINE_U32(reserved, 13), NEBSIZE, UEBSIZE, REST_WORDS(color_array, color_array_num),
    NEB, NEB_END, UEB, END};
ELEMENT(niffi_t_color_palette, "ColorPalette", color_palette_fields);
#undef ST

/* ---- EnvelopeList (§4.1-§4.5) ------------------------------------------ */
#define ST niff_full_weighted_part
static const niffi_field full_weighted_part_fields[] = {
    TAG("full_weighted_part_tag", NIFF_TAG_FULL_WEIGHTED_PART),
    THIS(this_full_weighted_part_index), SIZE(full_weighted_part_size),
    NAMEREF(full_weighted_part_name_index), KINDF(kind_of_transform_node_full, NODES_EXT, 0),
    BYKIND(transform_node_index_full, kind_of_transform_node_full, NODES_EXT, 0), EXTREF(external_transform_obj_file_name_index),
    EXTREF(external_transform_obj_name_index), LINK(full_weighted_vtx_group_index, VTX_GROUP, N),
    LINK(full_weighted_vtx_nv_group_index, VTX_NV_GROUP, N), LINK(full_weighted_tri_nv_group_index, TRI_NV_GROUP, N),
    LINK(full_weighted_vtx_color_group_index, VTX_COLOR_GROUP, N), LINK(full_weighted_tri_color_group_index, TRI_COLOR_GROUP, N),
    LINK(full_weighted_st_group_index, ST_GROUP, N), NEBSIZE, UEBSIZE, NEB, NEB_END, UEB, END};
ELEMENT(niffi_t_full_weighted_part, "FullWeightedPart", full_weighted_part_fields);
#undef ST

#define ST niff_weighted_part
static const niffi_field weighted_part_fields[] = {
    TAG("weighted_part_tag", NIFF_TAG_WEIGHTED_PART), THIS(this_weighted_part_index),
    SIZE(weighted_part_size), NAMEREF(weighted_part_name_index), U32(affected_node_num),
    LINK(weight_st_group_index, ST_GROUP, N), U32(external_affected_obj_num), NEBSIZE, UEBSIZE,
    AKINDF(kind_of_affected_node, affected_node_num, NIFFI_K_NODES, 0),
    ABYKIND(affected_node_index, affected_node_num, kind_of_affected_node, NIFFI_K_NODES, 0),
    AEXTREF(external_affected_obj_file_name_index, external_affected_obj_num),
    AEXTREF(external_affected_obj_name_index, external_affected_obj_num),
    ALINK_2(weight_group_index, affected_node_num, external_affected_obj_num, WEIGHT_GROUP, 0),
    ALINK_2(weight_vtx_group_index, affected_node_num, external_affected_obj_num, VTX_GROUP, N),
    ALINK_2(weight_vtx_nv_group_index, affected_node_num, external_affected_obj_num, VTX_NV_GROUP, N),
    ALINK_2(weight_tri_nv_group_index, affected_node_num, external_affected_obj_num, TRI_NV_GROUP, N),
    ALINK_2(weight_vtx_color_group_index, affected_node_num, external_affected_obj_num, VTX_COLOR_GROUP, N),
    ALINK_2(weight_tri_color_group_index, affected_node_num, external_affected_obj_num, TRI_COLOR_GROUP, N),
    NEB, NEB_END, UEB, END};
ELEMENT(niffi_t_weighted_part, "WeightedPart", weighted_part_fields);
#undef ST

#define ST niff_morph_part
static const niffi_field morph_part_fields[] = {
    TAG("morph_part_tag", NIFF_TAG_MORPH_PART), THIS(this_morph_part_index), SIZE(morph_part_size),
    NAMEREF(morph_part_name_index), KINDF(kind_of_node0, NIFFI_K_OBJ | NIFFI_K_JOINT | NIFFI_K_EXTERNAL, 0), BYKIND(node_index0, kind_of_node0, NIFFI_K_OBJ | NIFFI_K_JOINT | NIFFI_K_EXTERNAL, 0),
    EXTREF(external_obj0_file_name_index), EXTREF(external_obj0_name_index), KINDF(kind_of_node1, NIFFI_K_OBJ | NIFFI_K_JOINT | NIFFI_K_EXTERNAL, 0),
    BYKIND(node_index1, kind_of_node1, NIFFI_K_OBJ | NIFFI_K_JOINT | NIFFI_K_EXTERNAL, 0), EXTREF(external_obj1_file_name_index), EXTREF(external_obj1_name_index),
    LINK(morph_st_group_index, ST_GROUP, N), U32(table_num), NEBSIZE, UEBSIZE,
    ALINK(morph_vtx_group_index, table_num, VTX_GROUP, N), ALINK(morph_vtx_nv_group_index, table_num, VTX_NV_GROUP, N),
    ALINK(morph_tri_nv_group_index, table_num, TRI_NV_GROUP, N), ALINK(morph_vtx_color_group_index, table_num, VTX_COLOR_GROUP, N),
    ALINK(morph_tri_color_group_index, table_num, TRI_COLOR_GROUP, N), NEB, NEB_END, UEB, END};
ELEMENT(niffi_t_morph_part, "MorphPart", morph_part_fields);
#undef ST

#define ST niff_envelope_vtx
static const niffi_field envelope_vtx_fields[] = {
    KINDF(kind_of_envelope_part, NIFFI_K_PARTS, RULE), BYKIND(envelope_part_index, kind_of_envelope_part, NIFFI_K_PARTS, RULE), U32(vtx_index), U32(st_index),
    U32(vtx_nv_index), U32(vtx_color_index), U32(weight_index), END};
static RECORD(envelope_vtx_rec, "EnvelopeVtx", envelope_vtx_fields);
#undef ST

#define ST niff_envelope_tri
static const niffi_field envelope_tri_fields[] = {
    TAG("envelope_tri_tag", NIFF_TAG_ENVELOPE_TRI), THIS(this_envelope_tri_index),
    SIZE(envelope_tri_size), KINDF(kind_of_envelope_for_tri, NIFFI_K_PARTS, RULE), BYKIND(envelope_part_index_for_tri, kind_of_envelope_for_tri, NIFFI_K_PARTS, RULE),
    U32(tri_nv_index), U32(tri_color_index), U32(weight_index_tri),
    INLINE_RECS(envelope_vtx, 3, envelope_vtx_rec), END};
ELEMENT(niffi_t_envelope_tri, "EnvelopeTri", envelope_tri_fields);
#undef ST

#define ST niff_envelope
static const niffi_field envelope_fields[] = {
    TAG("envelope_tag", NIFF_TAG_ENVELOPE), THIS(this_envelope_index), SIZE(envelope_size),
    NAMEREF(envelope_name_index), U32(envelope_type), U32(full_weighted_part_num),
    U32(weighted_part_num), U32(morph_part_num), U32(envelope_tri_num), NEBSIZE, UEBSIZE,
    ELEMS(full_weighted_part, full_weighted_part_num, niffi_t_full_weighted_part),
    ELEMS(weighted_part, weighted_part_num, niffi_t_weighted_part),
    ELEMS(morph_part, morph_part_num, niffi_t_morph_part),
    ELEMS(envelope_tri, envelope_tri_num, niffi_t_envelope_tri), NEB, NEB_END, UEB, END};
ELEMENT(niffi_t_envelope, "Envelope", envelope_fields);
#undef ST

/* ---- WeightList (§4.6) --------------------------------------------------- */
#define ST niff_weight_group
static const niffi_field weight_group_fields[] = {
    TAG("weight_group_tag", NIFF_TAG_WEIGHT_GROUP), THIS(this_weight_group_index),
    SIZE(weight_group_size), NAMEREF(weight_group_name_index), U32(weight_num), NEBSIZE, UEBSIZE,
    AF32(weight, weight_num), NEB, NEB_END, UEB, END};
ELEMENT(niffi_t_weight_group, "WeightGroup", weight_group_fields);
#undef ST

/* ---- ClusterList (§4.7) -------------------------------------------------- */
#define ST niff_cluster
static const niffi_field cluster_fields[] = {
    TAG("cluster_tag", NIFF_TAG_CLUSTER), THIS(this_cluster_index), SIZE(cluster_size),
    NAMEREF(cluster_name_index), KINDF(kind_of_transform_node, NIFFI_K_OBJ | NIFFI_K_EXTERNAL, 0), BYKIND(transform_node_index, kind_of_transform_node, NIFFI_K_OBJ | NIFFI_K_EXTERNAL, 0),
    EXTREF(external_transform_obj_file_name_index), EXTREF(external_transform_obj_name_index),
    LINK(cluster_vtx_group_index, VTX_GROUP, N), LINK(cluster_vtx_nv_group_index, VTX_NV_GROUP, N),
    LINK(cluster_tri_nv_group_index, TRI_NV_GROUP, N), LINK(cluster_vtx_color_group_index, VTX_COLOR_GROUP, N),
    LINK(cluster_tri_color_group_index, TRI_COLOR_GROUP, N), LINK(cluster_st_group_index, ST_GROUP, N), END};
ELEMENT(niffi_t_cluster, "Cluster", cluster_fields);
#undef ST

#define ST niff_cluster_vtx
static const niffi_field cluster_vtx_fields[] = {KINDF(kind_of_cluster, NIFFI_K_CLUSTER, RULE), BYKIND(cluster_index, kind_of_cluster, NIFFI_K_CLUSTER, RULE),
                                                 U32(vtx_index), U32(st_index),
                                                 U32(vtx_nv_index), U32(vtx_color_index), END};
static RECORD(cluster_vtx_rec, "ClusterVtx", cluster_vtx_fields);
#undef ST

#define ST niff_cluster_tri
static const niffi_field cluster_tri_fields[] = {
    TAG("cluster_tri_tag", NIFF_TAG_CLUSTER_TRI), THIS(this_cluster_tri_index),
    SIZE(cluster_tri_size), KINDF(kind_of_cluster_for_tri, NIFFI_K_CLUSTER, RULE), BYKIND(cluster_index_for_tri, kind_of_cluster_for_tri, NIFFI_K_CLUSTER, RULE),
    U32(tri_nv_index), U32(tri_color_index), INLINE_RECS(cluster_vtx, 3, cluster_vtx_rec), END};
ELEMENT(niffi_t_cluster_tri, "ClusterTri", cluster_tri_fields);
#undef ST

#define ST niff_cluster_shape
static const niffi_field cluster_shape_fields[] = {
    TAG("cluster_shape_tag", NIFF_TAG_CLUSTER_SHAPE), THIS(this_cluster_shape_index),
    SIZE(cluster_shape_size), NAMEREF(cluster_shape_name_index), U32(cluster_shape_type),
    U32(cluster_num), U32(cluster_tri_num), NEBSIZE, UEBSIZE,
    ELEMS(cluster, cluster_num, niffi_t_cluster),
    ELEMS(cluster_tri, cluster_tri_num, niffi_t_cluster_tri), NEB, NEB_END, UEB, END};
ELEMENT(niffi_t_cluster_shape, "ClusterShape", cluster_shape_fields);
#undef ST

/* ---- ChainRoot, Joint, Effector (§4.8) --------------------------------- */
#define IK_ARRAYS                                                              \
    ALINK(obj_index, obj_num, OBJ, 0), AEXTREF(external_obj_file_name_index, external_obj_num), \
        AEXTREF(external_obj_name_index, external_obj_num)

#define ST niff_chain_root
static const niffi_field chain_root_fields[] = {
    TAG("chain_root_tag", NIFF_TAG_CHAIN_ROOT), THIS(this_chain_root_index), SIZE(chain_root_size),
    NAMEREF(chain_root_name_index), U32(chain_root_type), U32(obj_num), U32(external_obj_num),
    LINK(anim_index, ANIM_GROUP, N), LINK(joint_index, JOINT, N), NEBSIZE, UEBSIZE, IK_ARRAYS, NEB, NEB_END, UEB, END};
ELEMENT(niffi_t_chain_root, "ChainRoot", chain_root_fields);
#undef ST

#define ST niff_joint
static const niffi_field joint_fields[] = {
    TAG("joint_tag", NIFF_TAG_JOINT), THIS(this_joint_index), SIZE(joint_size),
    NAMEREF(joint_name_index), U32(joint_type), F32(joint_length), F32(resplane_axis_x),
    F32(resplane_axis_y), F32(resplane_axis_z), U32(obj_num), U32(external_obj_num),
    LINK(joint_index, JOINT, N), LINK(effector_index, EFFECTOR, N), LINK(anim_index, ANIM_GROUP, N), NEBSIZE, UEBSIZE, IK_ARRAYS,
    NEB, NEB_END, UEB, END};
ELEMENT(niffi_t_joint, "Joint", joint_fields);
#undef ST

#define ST niff_effector
static const niffi_field effector_fields[] = {
    TAG("effector_tag", NIFF_TAG_EFFECTOR), THIS(this_effector_index), SIZE(effector_size),
    NAMEREF(effector_name_index), U32(effector_type), U32(obj_num), U32(external_obj_num),
    LINK(anim_index, ANIM_GROUP, N), NEBSIZE, UEBSIZE, IK_ARRAYS, NEB, NEB_END, UEB, END};
ELEMENT(niffi_t_effector, "Effector", effector_fields);
#undef ST
#undef IK_ARRAYS

/* ---- the generic lists (§2.3) ------------------------------------------- */
/* One line per list: its spec name and tag, its prefix x (model struct
 * niff_<x>_list), the element count and array, the size array's spec name,
 * the element type. GLIST_AS when the array's spec name is not the member's
 * (SwitchList's `switch`, a C keyword, is the member switch_). */
#define GLIST_AS(lname, tag, x, num, arr, arr_name, szname, elem_type)                           \
    static const niffi_field x##_list_fields[] = {                                               \
        TAG(#x "_list_tag", tag), HSIZE_IN(niff_##x##_list, x##_list_header_size, 0),             \
        SIZE_IN(niff_##x##_list, x##_list_size), U32_IN(niff_##x##_list, num),                   \
        NEBSIZE_IN(niff_##x##_list), UEBSIZE_IN(niff_##x##_list),                                \
        SIZEARR_IN(niff_##x##_list, szname, arr), ELEMS_IN(niff_##x##_list, arr_name, arr, num, elem_type), \
        NEB, NEB_END_IN(niff_##x##_list), UEB_IN(niff_##x##_list), END};                         \
    LIST_IN(niff_##x##_list, x##_list_type, lname, x##_list_fields)
#define GLIST(lname, tag, x, num, arr, szname, elem_type) \
    GLIST_AS(lname, tag, x, num, arr, #arr, szname, elem_type)

GLIST("EnvList", NIFF_TAG_ENV_LIST, env, env_num, env, "env_num_byte", niffi_t_env);
GLIST("CamList", NIFF_TAG_CAM_LIST, cam, cam_num, cam, "cam_num_byte", niffi_t_cam);
GLIST("LightList", NIFF_TAG_LIGHT_LIST, light, light_num, light, "light_num_byte", niffi_t_light);
GLIST("ObjList", NIFF_TAG_OBJ_LIST, obj, obj_num, obj, "obj_num_byte", niffi_t_obj);
GLIST("ShapeList", NIFF_TAG_SHAPE_LIST, shape, shape_num, shape, "shape_num_byte", niffi_t_shape);
GLIST("VtxList", NIFF_TAG_VTX_LIST, vtx, vtx_group_num, vtx_group,
      "vtx_group_num_byte", niffi_t_vtx_group);
GLIST("TriList", NIFF_TAG_TRI_LIST, tri, tri_group_num, tri_group,
      "tri_group_num_byte", niffi_t_tri_group);
GLIST("StList", NIFF_TAG_ST_LIST, st, st_group_num, st_group, "st_group_size", niffi_t_st_group);
GLIST("PartList", NIFF_TAG_PART_LIST, part, part_num, part, "part_num_byte", niffi_t_part);
GLIST("MatList", NIFF_TAG_MAT_LIST, mat, mat_num, mat, "mat_num_byte", niffi_t_mat);
GLIST("TexList", NIFF_TAG_TEX_LIST, tex, tex_num, tex, "tex_num_byte", niffi_t_tex);
GLIST("TexImgList", NIFF_TAG_TEX_IMG_LIST, tex_img, tex_img_num, tex_img,
      "tex_img_num_byte", niffi_t_tex_img);
GLIST("AnimList", NIFF_TAG_ANIM_LIST, anim, anim_group_num, anim_group,
      "anim_group_num_byte", niffi_t_anim_group);
GLIST_AS("SwitchList", NIFF_TAG_SWITCH_LIST, switch, switch_num, switch_, "switch",
         "switch_num_byte", niffi_t_switch);
GLIST("NameList", NIFF_TAG_NAME_LIST, name, name_num, name, "name_num_byte", niffi_t_name);
GLIST("CiImgList", NIFF_TAG_CI_IMG_LIST, ci_img, ci_img_num, ci_img,
      "ci_img_num_byte", niffi_t_ci_img);
GLIST("ColorPaletteList", NIFF_TAG_COLOR_PALETTE_LIST, color_palette, color_palette_num, color_palette,
      "color_palette_num_byte", niffi_t_color_palette);
GLIST("EnvelopeList", NIFF_TAG_ENVELOPE_LIST, envelope, envelope_num, envelope,
      "envelope_size", niffi_t_envelope);
GLIST("ClusterList", NIFF_TAG_CLUSTER_LIST, cluster, cluster_shape_num, cluster_shape,
      "cluster_shape_size", niffi_t_cluster_shape);
GLIST("WeightList", NIFF_TAG_WEIGHT_LIST, weight, weight_group_num, weight_group,
      "weight_group_num_byte", niffi_t_weight_group);
GLIST("ChainRootList", NIFF_TAG_CHAIN_ROOT_LIST, chain_root, chain_root_num, chain_root,
      "chain_root_num_byte", niffi_t_chain_root);
GLIST("JointList", NIFF_TAG_JOINT_LIST, joint, joint_num, joint, "joint_num_byte", niffi_t_joint);
GLIST("EffectorList", NIFF_TAG_EFFECTOR_LIST, effector, effector_num, effector,
      "effector_num_byte", niffi_t_effector);
GLIST("ExternalNameList", NIFF_TAG_EXTERNAL_NAME_LIST, external_name, external_name_num, external_name,
      "external_name_num_byte", niffi_t_external_name);
#undef GLIST
#undef GLIST_AS

/* ColorList and VectorList: two counts, two size arrays, Tri groups first. */
#define ST niff_color_list
static const niffi_field color_list_fields[] = {
    TAG("color_list_tag", NIFF_TAG_COLOR_LIST), HSIZE(color_list_header_size, 0), SIZE(color_list_size),
    U32(tri_color_group_num), U32(vtx_color_group_num), NEBSIZE, UEBSIZE,
    SIZEARR("tri_color_group_size", tri_color_group), SIZEARR("vtx_color_group_size", vtx_color_group),
    ELEMS(tri_color_group, tri_color_group_num, niffi_t_tri_color_group),
    ELEMS(vtx_color_group, vtx_color_group_num, niffi_t_vtx_color_group), NEB, NEB_END, UEB, END};
LIST(color_list_type, "ColorList", color_list_fields);
#undef ST
#define ST niff_vector_list
static const niffi_field vector_list_fields[] = {
    TAG("vector_list_tag", NIFF_TAG_VECTOR_LIST), HSIZE(vector_list_header_size, 0), SIZE(vector_list_size),
    U32(tri_nv_group_num), U32(vtx_nv_group_num), NEBSIZE, UEBSIZE,
    SIZEARR("tri_nv_group_size", tri_nv_group), SIZEARR("vtx_nv_group_size", vtx_nv_group),
    ELEMS(tri_nv_group, tri_nv_group_num, niffi_t_tri_nv_group),
    ELEMS(vtx_nv_group, vtx_nv_group_num, niffi_t_vtx_nv_group), NEB, NEB_END, UEB, END};
LIST(vector_list_type, "VectorList", vector_list_fields);
#undef ST
/* CollList: CollGroups kept whole as raw bytes (no real file has any). */
#define ST niff_coll_list
static const niffi_field coll_list_fields[] = {
    TAG("coll_list_tag", NIFF_TAG_COLL_LIST), HSIZE(coll_list_header_size, 0), SIZE(coll_list_size),
    U32(coll_group_num), NEBSIZE, UEBSIZE, SIZEARR("coll_group_num_byte", coll_group),
    RAW_ELEMS("coll_group", coll_group, coll_group_num), NEB, NEB_END, UEB, END};
LIST(coll_list_type, "CollList", coll_list_fields);
#undef ST

/* ---- list table ----------------------------------------------------------- */
/* [NIFF_LIST_<ID>]: spec name, FileHeader byte count, tag NIFF_TAG_<ID>_LIST. */
#define L(id, lname, x, type_)                                                                  \
    [NIFF_LIST_##id] = {lname, #x "_list_num_byte", NIFF_TAG_##id##_LIST, offsetof(niff_file, x##_list), \
                        offsetof(niff_file_header, x##_list_num_byte), &type_}

const niffi_list_desc niffi_lists[NIFF_LIST_COUNT] = {
    L(SCENE, "SceneList", scene, niffi_t_scene),
    L(ENV, "EnvList", env, env_list_type),
    L(CAM, "CamList", cam, cam_list_type),
    L(LIGHT, "LightList", light, light_list_type),
    L(OBJ, "ObjList", obj, obj_list_type),
    L(SHAPE, "ShapeList", shape, shape_list_type),
    L(VTX, "VtxList", vtx, vtx_list_type),
    L(TRI, "TriList", tri, tri_list_type),
    L(COLOR, "ColorList", color, color_list_type),
    L(VECTOR, "VectorList", vector, vector_list_type),
    L(ST, "StList", st, st_list_type),
    L(PART, "PartList", part, part_list_type),
    L(MAT, "MatList", mat, mat_list_type),
    L(TEX, "TexList", tex, tex_list_type),
    L(TEX_IMG, "TexImgList", tex_img, tex_img_list_type),
    L(ANIM, "AnimList", anim, anim_list_type),
    L(COLL, "CollList", coll, coll_list_type),
    L(SWITCH, "SwitchList", switch, switch_list_type),
    L(NAME, "NameList", name, name_list_type),
    L(CI_IMG, "CiImgList", ci_img, ci_img_list_type),
    L(COLOR_PALETTE, "ColorPaletteList", color_palette, color_palette_list_type),
    L(ENVELOPE, "EnvelopeList", envelope, envelope_list_type),
    L(CLUSTER, "ClusterList", cluster, cluster_list_type),
    L(WEIGHT, "WeightList", weight, weight_list_type),
    L(CHAIN_ROOT, "ChainRootList", chain_root, chain_root_list_type),
    L(JOINT, "JointList", joint, joint_list_type),
    L(EFFECTOR, "EffectorList", effector, effector_list_type),
    L(EXTERNAL_NAME, "ExternalNameList", external_name, external_name_list_type),
};
#undef L

/* ---- link targets and kinds ------------------------------------------------ */
/* [REF_<code> - REF_NAME]: list, unit, element, its entries; the list
 * struct niff_<x>_list, its count and array members, and for a group list
 * the member that counts one group's entries. */
#define T(code, lname, unit, ename, entries, x, num, arr, len)                                      \
    [NIFF_E_REF_##code - NIFF_E_REF_NAME] = {NIFF_E_REF_##code, lname, #arr, unit, ename, entries,   \
        offsetof(niff_file, x##_list), M_IN(niff_##x##_list, num), M_IN(niff_##x##_list, arr),      \
        sizeof(*((niff_##x##_list *)0)->arr), len}
#define GLEN(st, m) M_IN(st, m)
static const niffi_target targets[] = {
    T(NAME, "NameList", "names", "Name", "entries", name, name_num, name, NO),
    T(EXTERNAL_NAME, "ExternalNameList", "external names", "ExternalName", "entries", external_name, external_name_num, external_name, NO),
    T(VTX_GROUP, "VtxList", "groups", "VtxGroup", "vertices", vtx, vtx_group_num, vtx_group, GLEN(niff_vtx_group, vtx_num)),
    T(VTX_NV_GROUP, "VectorList", "VtxNvGroups", "VtxNvGroup", "normals", vector, vtx_nv_group_num, vtx_nv_group, GLEN(niff_vtx_nv_group, vtx_nv_num)),
    T(TRI_NV_GROUP, "VectorList", "TriNvGroups", "TriNvGroup", "normals", vector, tri_nv_group_num, tri_nv_group, GLEN(niff_tri_nv_group, tri_nv_num)),
    T(VTX_COLOR_GROUP, "ColorList", "VtxColorGroups", "VtxColorGroup", "colours", color, vtx_color_group_num, vtx_color_group, GLEN(niff_vtx_color_group, vtx_color_num)),
    T(TRI_COLOR_GROUP, "ColorList", "TriColorGroups", "TriColorGroup", "colours", color, tri_color_group_num, tri_color_group, GLEN(niff_tri_color_group, tri_color_num)),
    T(ST_GROUP, "StList", "groups", "StGroup", "St entries", st, st_group_num, st_group, GLEN(niff_st_group, st_num)),
    T(OBJ, "ObjList", "Objs", "Obj", "entries", obj, obj_num, obj, NO),
    T(CHAIN_ROOT, "ChainRootList", "ChainRoots", "ChainRoot", "entries", chain_root, chain_root_num, chain_root, NO),
    T(JOINT, "JointList", "Joints", "Joint", "entries", joint, joint_num, joint, NO),
    T(WEIGHT_GROUP, "WeightList", "groups", "WeightGroup", "weights", weight, weight_group_num, weight_group, GLEN(niff_weight_group, weight_num)),
    T(EFFECTOR, "EffectorList", "Effectors", "Effector", "entries", effector, effector_num, effector, NO),
    T(SHAPE, "ShapeList", "Shapes", "Shape", "entries", shape, shape_num, shape, NO),
    T(PART, "PartList", "Parts", "Part", "entries", part, part_num, part, NO),
    T(MAT, "MatList", "Mats", "Mat", "entries", mat, mat_num, mat, NO),
    T(TEX, "TexList", "Texs", "Tex", "entries", tex, tex_num, tex, NO),
    T(TEX_IMG, "TexImgList", "TexImgs", "TexImg", "entries", tex_img, tex_img_num, tex_img, NO),
    T(ANIM_GROUP, "AnimList", "AnimGroups", "AnimGroup", "entries", anim, anim_group_num, anim_group, NO),
    T(TRI_GROUP, "TriList", "TriGroups", "TriGroup", "entries", tri, tri_group_num, tri_group, NO),
    T(ENVELOPE, "EnvelopeList", "Envelopes", "Envelope", "entries", envelope, envelope_num, envelope, NO),
    T(CLUSTER_SHAPE, "ClusterList", "ClusterShapes", "ClusterShape", "entries", cluster, cluster_shape_num, cluster_shape, NO),
    T(ENV, "EnvList", "Envs", "Env", "entries", env, env_num, env, NO),
    T(CAM, "CamList", "Cams", "Cam", "entries", cam, cam_num, cam, NO),
    T(LIGHT, "LightList", "Lights", "Light", "entries", light, light_num, light, NO),
    T(COLL_GROUP, "CollList", "CollGroups", "CollGroup", "entries", coll, coll_group_num, coll_group, NO),
    T(SWITCH, "SwitchList", "Switches", "Switch", "entries", switch, switch_num, switch_, NO),
    T(COLOR_PALETTE, "ColorPaletteList", "ColorPalettes", "ColorPalette", "entries", color_palette, color_palette_num, color_palette, NO),
};
#undef GLEN
#undef T

const niffi_target *niffi_target_of(niff_code code)
{
    uint32_t i = (uint32_t)code - (uint32_t)NIFF_E_REF_NAME;
    return i < sizeof targets / sizeof targets[0] ? &targets[i] : NULL;
}

const niffi_kind_tag niffi_kinds[NIFFI_K_NUM] = {
    {NIFF_TAG_OBJ_LIST, "TAG_OBJ_LIST", NIFF_E_REF_OBJ},
    {NIFF_TAG_CHAIN_ROOT_LIST, "TAG_CHAIN_ROOT_LIST", NIFF_E_REF_CHAIN_ROOT},
    {NIFF_TAG_JOINT_LIST, "TAG_JOINT_LIST", NIFF_E_REF_JOINT},
    {NIFF_TAG_EFFECTOR_LIST, "TAG_EFFECTOR_LIST", NIFF_E_REF_EFFECTOR},
    {NIFF_NONE, "0xffffffff (external)", NIFF_E_OK},
    {NIFF_TAG_TRI_GROUP, "TAG_TRI_GROUP", NIFF_E_REF_TRI_GROUP},
    {NIFF_TAG_ENVELOPE, "TAG_ENVELOPE", NIFF_E_REF_ENVELOPE},
    {NIFF_TAG_CLUSTER_SHAPE, "TAG_CLUSTER_SHAPE", NIFF_E_REF_CLUSTER_SHAPE},
    {NIFF_TAG_FULL_WEIGHTED_PART, "TAG_FULL_WEIGHTED_PART", NIFF_E_OK},
    {NIFF_TAG_WEIGHTED_PART, "TAG_WEIGHTED_PART", NIFF_E_OK},
    {NIFF_TAG_MORPH_PART, "TAG_MORPH_PART", NIFF_E_OK},
    {NIFF_TAG_CLUSTER, "TAG_CLUSTER", NIFF_E_OK},
};

/* clang-format on */
