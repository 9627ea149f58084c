/* The group lists (VtxList, VectorList, ColorList, StList, WeightList): how
 * many groups each has, how long a group is, and their names. */
#include "rules/rules.h"

uint32_t niffi_group_count(const niff_file *f, niff_code code)
{
    switch (code) {
    case NIFF_E_REF_VTX_GROUP: return f->vtx_list.vtx_group_num;
    case NIFF_E_REF_VTX_NV_GROUP: return f->vector_list.vtx_nv_group_num;
    case NIFF_E_REF_TRI_NV_GROUP: return f->vector_list.tri_nv_group_num;
    case NIFF_E_REF_VTX_COLOR_GROUP: return f->color_list.vtx_color_group_num;
    case NIFF_E_REF_TRI_COLOR_GROUP: return f->color_list.tri_color_group_num;
    case NIFF_E_REF_ST_GROUP: return f->st_list.st_group_num;
    case NIFF_E_REF_WEIGHT_GROUP: return f->weight_list.weight_group_num;
    default: return 0;
    }
}

uint32_t niffi_group_len(const niff_file *f, niff_code code, uint32_t i)
{
    if (i >= niffi_group_count(f, code)) return 0;
    switch (code) {
    case NIFF_E_REF_VTX_GROUP: return f->vtx_list.vtx_group[i].vtx_num;
    case NIFF_E_REF_VTX_NV_GROUP: return f->vector_list.vtx_nv_group[i].vtx_nv_num;
    case NIFF_E_REF_TRI_NV_GROUP: return f->vector_list.tri_nv_group[i].tri_nv_num;
    case NIFF_E_REF_VTX_COLOR_GROUP: return f->color_list.vtx_color_group[i].vtx_color_num;
    case NIFF_E_REF_TRI_COLOR_GROUP: return f->color_list.tri_color_group[i].tri_color_num;
    case NIFF_E_REF_ST_GROUP: return f->st_list.st_group[i].st_num;
    case NIFF_E_REF_WEIGHT_GROUP: return f->weight_list.weight_group[i].weight_num;
    default: return 0;
    }
}

const char *niffi_group_kind(niff_code code)
{
    switch (code) {
    case NIFF_E_REF_VTX_GROUP: return "VtxGroup";
    case NIFF_E_REF_VTX_NV_GROUP: return "VtxNvGroup";
    case NIFF_E_REF_TRI_NV_GROUP: return "TriNvGroup";
    case NIFF_E_REF_VTX_COLOR_GROUP: return "VtxColorGroup";
    case NIFF_E_REF_TRI_COLOR_GROUP: return "TriColorGroup";
    case NIFF_E_REF_ST_GROUP: return "StGroup";
    case NIFF_E_REF_WEIGHT_GROUP: return "WeightGroup";
    default: return "group";
    }
}

const char *niffi_group_unit(niff_code code)
{
    switch (code) {
    case NIFF_E_REF_VTX_GROUP: return "vertices";
    case NIFF_E_REF_VTX_NV_GROUP:
    case NIFF_E_REF_TRI_NV_GROUP: return "normals";
    case NIFF_E_REF_VTX_COLOR_GROUP:
    case NIFF_E_REF_TRI_COLOR_GROUP: return "colours";
    case NIFF_E_REF_ST_GROUP: return "St entries";
    case NIFF_E_REF_WEIGHT_GROUP: return "weights";
    default: return "entries";
    }
}
