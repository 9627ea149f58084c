/* AnimGroup rules (§3.14): the rotation orders a file may name, and the
 * NIFF 2.0 words of an AnimGroup that animates by its Anims alone. */
#include "rules/rules.h"

int niffi_rot_order_ok(uint32_t order)
{
    switch (order) {
    case NIFF_ANIM_ROT_ORDER_XYZ:
    case NIFF_ANIM_ROT_ORDER_XZY:
    case NIFF_ANIM_ROT_ORDER_YXZ:
    case NIFF_ANIM_ROT_ORDER_YZX:
    case NIFF_ANIM_ROT_ORDER_ZXY:
    case NIFF_ANIM_ROT_ORDER_ZYX: return 1;
    default: return 0;
    }
}

void niffi_anim_group_niff2_defaults(niff_anim_group *g)
{
    g->use_animation_channel = 0;
    g->rotate_axis_num = g->rotate_x_num = g->rotate_y_num = g->rotate_z_num = 0;
    g->orientation_xy_num = g->translation_num = g->unique_scale_num = 0;
    g->classical_scale_num = 0;
    g->kind_of_orientation_constraint_node = g->orientation_constraint_node = NIFF_NONE;
    g->kind_of_direction_constraint_node = g->direction_constraint_node = NIFF_NONE;
    g->kind_of_upvector_constraint_node = g->upvector_constraint_node = NIFF_NONE;
    g->kind_of_preferred_axis_constraint_node = g->preferred_axis_constraint_node = NIFF_NONE;
    g->kind_of_position_constraint_node = g->position_constraint_node = NIFF_NONE;
    g->kind_of_unique_scale_constraint_node = g->unique_scale_constraint_node = NIFF_NONE;
    g->kind_of_classical_scale_constraint_node = g->classical_scale_constraint_node = NIFF_NONE;
    g->external_orientation_constraint_file_name_index = NIFF_NONE;
    g->external_orientation_constraint_obj_name_index = NIFF_NONE;
    g->external_direction_constraint_file_name_index = NIFF_NONE;
    g->external_direction_constraint_obj_name_index = NIFF_NONE;
    g->external_upvector_constraint_file_name_index = NIFF_NONE;
    g->external_upvector_constraint_obj_name_index = NIFF_NONE;
    g->external_preferred_axis_constraint_file_name_index = NIFF_NONE;
    g->external_preferred_axis_constraint_obj_name_index = NIFF_NONE;
    g->external_position_constraint_file_name_index = NIFF_NONE;
    g->external_position_constraint_obj_name_index = NIFF_NONE;
    g->external_unique_scale_constraint_file_name_index = NIFF_NONE;
    g->external_unique_scale_constraint_obj_name_index = NIFF_NONE;
    g->external_classical_scale_constraint_file_name_index = NIFF_NONE;
    g->external_classical_scale_constraint_obj_name_index = NIFF_NONE;
}
