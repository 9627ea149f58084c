/* How one reference is checked, for every rule file: an index in range of
 * its target list (one code per target, so the number says which list),
 * 0xffffffff only where allowed, a kind_of_* among its allowed tags (the
 * index then read in the list the kind names), an external reference
 * complete and consistent. The references themselves are walked in
 * check_links.c, check_geometry.c, check_hierarchy.c and check_envelope.c. */
#include <stdio.h>
#include <string.h>

#include "check/check_internal.h"

/* ---- targets ------------------------------------------------------------------ */

typedef struct target {
    niff_code code;
    const char *list, *unit;
} target;

static const target targets[] = {
    {NIFF_E_REF_NAME, "NameList", "names"},
    {NIFF_E_REF_EXTERNAL_NAME, "ExternalNameList", "external names"},
    {NIFF_E_REF_VTX_GROUP, "VtxList", "groups"},
    {NIFF_E_REF_VTX_NV_GROUP, "VectorList", "VtxNvGroups"},
    {NIFF_E_REF_TRI_NV_GROUP, "VectorList", "TriNvGroups"},
    {NIFF_E_REF_VTX_COLOR_GROUP, "ColorList", "VtxColorGroups"},
    {NIFF_E_REF_TRI_COLOR_GROUP, "ColorList", "TriColorGroups"},
    {NIFF_E_REF_ST_GROUP, "StList", "groups"},
    {NIFF_E_REF_OBJ, "ObjList", "Objs"},
    {NIFF_E_REF_CHAIN_ROOT, "ChainRootList", "ChainRoots"},
    {NIFF_E_REF_JOINT, "JointList", "Joints"},
    {NIFF_E_REF_WEIGHT_GROUP, "WeightList", "groups"},
    {NIFF_E_REF_EFFECTOR, "EffectorList", "Effectors"},
    {NIFF_E_REF_SHAPE, "ShapeList", "Shapes"},
    {NIFF_E_REF_PART, "PartList", "Parts"},
    {NIFF_E_REF_MAT, "MatList", "Mats"},
    {NIFF_E_REF_TEX, "TexList", "Texs"},
    {NIFF_E_REF_TEX_IMG, "TexImgList", "TexImgs"},
    {NIFF_E_REF_ANIM_GROUP, "AnimList", "AnimGroups"},
    {NIFF_E_REF_TRI_GROUP, "TriList", "TriGroups"},
    {NIFF_E_REF_ENVELOPE, "EnvelopeList", "Envelopes"},
    {NIFF_E_REF_CLUSTER_SHAPE, "ClusterList", "ClusterShapes"},
    {NIFF_E_REF_ENV, "EnvList", "Envs"},
    {NIFF_E_REF_CAM, "CamList", "Cams"},
    {NIFF_E_REF_LIGHT, "LightList", "Lights"},
    {NIFF_E_REF_COLL_GROUP, "CollList", "CollGroups"},
    {NIFF_E_REF_SWITCH, "SwitchList", "Switches"},
    {NIFF_E_REF_COLOR_PALETTE, "ColorPaletteList", "ColorPalettes"},
};

static const target *find_target(niff_code code)
{
    for (size_t i = 0; i < sizeof targets / sizeof targets[0]; i++)
        if (targets[i].code == code) return &targets[i];
    return NULL;
}

uint32_t niffi_check_target_count(const niff_file *f, niff_code code)
{
    switch (code) {
    case NIFF_E_REF_NAME: return f->name_list.name_num;
    case NIFF_E_REF_EXTERNAL_NAME: return f->external_name_list.external_name_num;
    case NIFF_E_REF_OBJ: return f->obj_list.obj_num;
    case NIFF_E_REF_CHAIN_ROOT: return f->chain_root_list.chain_root_num;
    case NIFF_E_REF_JOINT: return f->joint_list.joint_num;
    case NIFF_E_REF_EFFECTOR: return f->effector_list.effector_num;
    case NIFF_E_REF_SHAPE: return f->shape_list.shape_num;
    case NIFF_E_REF_PART: return f->part_list.part_num;
    case NIFF_E_REF_MAT: return f->mat_list.mat_num;
    case NIFF_E_REF_TEX: return f->tex_list.tex_num;
    case NIFF_E_REF_TEX_IMG: return f->tex_img_list.tex_img_num;
    case NIFF_E_REF_ANIM_GROUP: return f->anim_list.anim_group_num;
    case NIFF_E_REF_TRI_GROUP: return f->tri_list.tri_group_num;
    case NIFF_E_REF_ENVELOPE: return f->envelope_list.envelope_num;
    case NIFF_E_REF_CLUSTER_SHAPE: return f->cluster_list.cluster_shape_num;
    case NIFF_E_REF_ENV: return f->env_list.env_num;
    case NIFF_E_REF_CAM: return f->cam_list.cam_num;
    case NIFF_E_REF_LIGHT: return f->light_list.light_num;
    case NIFF_E_REF_COLL_GROUP: return f->coll_list.coll_group_num;
    case NIFF_E_REF_SWITCH: return f->switch_list.switch_num;
    case NIFF_E_REF_COLOR_PALETTE: return f->color_palette_list.color_palette_num;
    default: return niffi_group_count(f, code); /* the group lists; 0 for others */
    }
}

int niffi_check_ref_n(niffi_check *c, const niffi_at *at, size_t member, const char *name,
                      uint32_t index, uint32_t value, niff_code code, uint32_t count,
                      const char *what, int none_ok)
{
    char b[16];
    if (value == NIFF_NONE) {
        if (!none_ok)
            niffi_check_field(c, NIFF_E_NONE_NOT_ALLOWED, at, member, name, index,
                              "0xffffffff not allowed here: needs one of the %u %s", count, what);
        return 0;
    }
    if (value >= count) {
        niffi_check_field(c, code, at, member, name, index, "%s out of range (%u %s)",
                          niffi_check_value(value, b), count, what);
        return 0;
    }
    return 1;
}

int niffi_check_ref(niffi_check *c, const niffi_at *at, size_t member, const char *name,
                    uint32_t index, uint32_t value, niff_code code, int none_ok)
{
    const target *t = find_target(code);
    uint32_t count = niffi_check_target_count(c->f, code);
    char b[16];
    if (value == NIFF_NONE) {
        if (!none_ok)
            niffi_check_field(c, NIFF_E_NONE_NOT_ALLOWED, at, member, name, index,
                              "0xffffffff not allowed here: needs an index into %s (%u %s)",
                              t ? t->list : "?", count, t ? t->unit : "elements");
        return 0;
    }
    if (value >= count) {
        niffi_check_field(c, code, at, member, name, index, "%s out of range (%s has %u %s)",
                          niffi_check_value(value, b), t ? t->list : "?", count,
                          t ? t->unit : "elements");
        return 0;
    }
    return 1;
}

/* ---- kinds --------------------------------------------------------------------- */

const char *niffi_check_tag_name(uint32_t tag)
{
    switch (tag) {
    case NIFF_TAG_OBJ_LIST: return "TAG_OBJ_LIST";
    case NIFF_TAG_CHAIN_ROOT_LIST: return "TAG_CHAIN_ROOT_LIST";
    case NIFF_TAG_JOINT_LIST: return "TAG_JOINT_LIST";
    case NIFF_TAG_EFFECTOR_LIST: return "TAG_EFFECTOR_LIST";
    case NIFF_TAG_TRI_GROUP: return "TAG_TRI_GROUP";
    case NIFF_TAG_ENVELOPE: return "TAG_ENVELOPE";
    case NIFF_TAG_CLUSTER_SHAPE: return "TAG_CLUSTER_SHAPE";
    case NIFF_TAG_FULL_WEIGHTED_PART: return "TAG_FULL_WEIGHTED_PART";
    case NIFF_TAG_WEIGHTED_PART: return "TAG_WEIGHTED_PART";
    case NIFF_TAG_MORPH_PART: return "TAG_MORPH_PART";
    case NIFF_TAG_CLUSTER: return "TAG_CLUSTER";
    case NIFF_NONE: return "0xffffffff (external)";
    default: return "?";
    }
}

niff_code niffi_check_node_code(uint32_t kind)
{
    switch (kind) {
    case NIFF_TAG_OBJ_LIST: return NIFF_E_REF_OBJ;
    case NIFF_TAG_CHAIN_ROOT_LIST: return NIFF_E_REF_CHAIN_ROOT;
    case NIFF_TAG_JOINT_LIST: return NIFF_E_REF_JOINT;
    case NIFF_TAG_EFFECTOR_LIST: return NIFF_E_REF_EFFECTOR;
    default: return NIFF_E_OK;
    }
}

int niffi_check_kind(niffi_check *c, const niffi_at *at, size_t member, const char *name,
                     uint32_t index, uint32_t kind, const uint32_t *allowed, uint32_t n)
{
    for (uint32_t i = 0; i < n; i++)
        if (kind == allowed[i]) return 1;
    char list[200] = "", b[16];
    size_t len = 0;
    for (uint32_t i = 0; i < n && len < sizeof list; i++) {
        int w = allowed[i] == NIFF_NONE
                    ? snprintf(list + len, sizeof list - len, "%s0xffffffff", i ? ", " : "")
                    : snprintf(list + len, sizeof list - len, "%s%s 0x%08x", i ? ", " : "",
                               niffi_check_tag_name(allowed[i]), allowed[i]);
        if (w < 0) break;
        len += (size_t)w;
    }
    (void)b;
    niffi_check_field(c, NIFF_E_KIND, at, member, name, index, "0x%08x is not one of %s", kind,
                      list);
    return 0;
}

/* ---- external references ------------------------------------------------------- */

/* `state`: 1 the reference is external (both names needed), 0 it is not
 * (both must be 0xffffffff), -1 optional (both or neither). Returns 1 when
 * the reference is external and both indices are in range. */
int niffi_check_ext(niffi_check *c, const niffi_at *at, const niffi_ext *e, int state,
                    const char *why)
{
    char b[16];
    int fset = e->file != NIFF_NONE, nset = e->name != NIFF_NONE;
    if (state == 0) {
        /* the internal link decides (niff2nvf has no external references):
         * external indices beside it are ignored, a warning */
        if (fset)
            niffi_check_field(c, NIFF_E_EXTERNAL_IGNORED, at, e->file_member, e->file_field,
                              e->index, "%s, but the reference is not external (%s): ignored",
                              niffi_check_value(e->file, b), why);
        if (nset)
            niffi_check_field(c, NIFF_E_EXTERNAL_IGNORED, at, e->name_member, e->name_field,
                              e->index, "%s, but the reference is not external (%s): ignored",
                              niffi_check_value(e->name, b), why);
        return 0;
    }
    if (state < 0 && !fset && !nset) return 0;
    if (!fset)
        niffi_check_field(c, NIFF_E_EXTERNAL, at, e->file_member, e->file_field, e->index,
                          "0xffffffff, but the reference is external (%s): the file name is "
                          "missing",
                          state > 0 ? why : "the node name is given");
    if (!nset)
        niffi_check_field(c, NIFF_E_EXTERNAL, at, e->name_member, e->name_field, e->index,
                          "0xffffffff, but the reference is external (%s): the node name is "
                          "missing",
                          state > 0 ? why : "the file name is given");
    int ok = fset && nset;
    if (fset && !niffi_check_ref(c, at, e->file_member, e->file_field, e->index, e->file,
                                 NIFF_E_REF_EXTERNAL_NAME, 0))
        ok = 0;
    if (nset && !niffi_check_ref(c, at, e->name_member, e->name_field, e->index, e->name,
                                 NIFF_E_REF_EXTERNAL_NAME, 0))
        ok = 0;
    return ok;
}

/* A node named by kind + index that may instead be external (kind and index
 * 0xffffffff, then the two ExternalNameList indices). */
void niffi_check_node(niffi_check *c, const niffi_at *at, const niffi_node *n,
                      const uint32_t *allowed, uint32_t allowed_num)
{
    char b[16];
    if (!niffi_check_kind(c, at, n->kind_member, n->kind_field, NIFF_NONE, n->kind, allowed,
                          allowed_num))
        return;
    if (n->kind == NIFF_NONE) {
        if (n->index != NIFF_NONE)
            niffi_check_field(c, NIFF_E_EXTERNAL, at, n->index_member, n->index_field, NIFF_NONE,
                              "%s, but %s is 0xffffffff (external): must be 0xffffffff",
                              niffi_check_value(n->index, b), n->kind_field);
        if (n->has_ext) niffi_check_ext(c, at, &n->ext, 1, "kind 0xffffffff");
        return;
    }
    niffi_check_ref(c, at, n->index_member, n->index_field, NIFF_NONE, n->index,
                    niffi_check_node_code(n->kind), 0);
    if (n->has_ext) {
        char why[64];
        snprintf(why, sizeof why, "%s is %s", n->kind_field, niffi_check_tag_name(n->kind));
        niffi_check_ext(c, at, &n->ext, 0, why);
    }
}
