/* niff_upgrade (niff/upgrade.h): NIFF 1.0 -> 2.0 in place, as niff1to2.
 *
 * NIFF 2.0 adds its fields at the start of a structure's
 * NintendoExtensionBlock (layout §1), so a 1.0 model becomes a 2.0 one by
 * filling those members and changing the version word: the writer then puts
 * them in front of whatever NEB bytes the 1.0 file had (kept as "other
 * extension data") and computes every size. The defaults below are the 2.0
 * pages' where they name one, otherwise "none" (0 counts, 0xffffffff links)
 * or the value that keeps what a NIFF 1.0 reader saw (docs/decisions.md,
 * "What niff upgrade writes in the NIFF 2.0 fields"). */
#include <string.h>

#include "niff/upgrade.h"
#include "rules/rules.h"
#include "util/error.h"

/* NIFF2_TEX_FILTER_BILERP (niff/model.h) is the Tex page's default, and so is: */
#define NIFF2_PERSPECTIVE_CORRECTION 1u

static void scene_defaults(niff_scene *s)
{
    s->scene_chain_root_link_num = 0;
    s->external_obj_num = s->external_env_num = s->external_cam_num = s->external_light_num = 0;
}

static void cam_defaults(niff_cam *c)
{
    c->external_lookat_obj_file_name_index = c->external_lookat_obj_name_index = NIFF_NONE;
    c->external_eye_obj_file_name_index = c->external_eye_obj_name_index = NIFF_NONE;
    c->external_up_obj_file_name_index = c->external_up_obj_name_index = NIFF_NONE;
}

/* Fog renders as without fog: the *_for_fog fields repeat the normal ones. */
static void obj_defaults(niff_obj *o)
{
    o->obj_render_cycle_type_for_fog = o->obj_render_cycle_type;
    o->obj_render_pri_for_fog = o->obj_render_pri;
    o->obj_render_type0_for_fog = o->obj_render_type0;
    o->obj_render_type1_for_fog = o->obj_render_type1;
    o->obj_chain_root_link_num = o->external_obj_lod_num = o->external_obj_num = 0;
}

static void shape_defaults(niff_shape *s)
{
    s->kind_of_node_for_geometry = NIFF_TAG_TRI_GROUP; /* what a 1.0 Shape links */
    s->external_mat_file_name_index = s->external_mat_name_index = NIFF_NONE;
}

/* The Mat page: ambient and diffuse 1.0 unless the user sets them; no
 * emission (it would add to every lit colour); fog as without fog. */
static void mat_defaults(niff_mat *m)
{
    m->ambient_red = m->ambient_green = m->ambient_blue = m->ambient_alpha = 1.0f;
    m->emission_red = m->emission_green = m->emission_blue = m->emission_alpha = 0.0f;
    m->diffuse_red = m->diffuse_green = m->diffuse_blue = m->diffuse_alpha = 1.0f;
    m->mat_type_for_fog = m->mat_type;
    m->mat_color_type0_for_fog = m->mat_color_type0;
    m->mat_color_type1_for_fog = m->mat_color_type1;
    m->mat_alpha_type0_for_fog = m->mat_alpha_type0;
    m->mat_alpha_type1_for_fog = m->mat_alpha_type1;
    m->prim_red_for_fog = m->prim_red;
    m->prim_green_for_fog = m->prim_green;
    m->prim_blue_for_fog = m->prim_blue;
    m->prim_alpha_for_fog = m->prim_alpha;
    m->external_local_light_file_name_index = m->external_local_light_name_index = NIFF_NONE;
    m->external_tex_num = m->prim_color_anim_num = m->prim_color_anim_num_for_fog = 0;
}

/* The Tex page: bilinear filtering and perspective correction by default;
 * no mipmaps, no palette (the image is the 1.0 RGBA one), nothing external. */
static void tex_defaults(niff_tex *t)
{
    t->tex_filter = NIFF2_TEX_FILTER_BILERP;
    t->use_perspective_correction = NIFF2_PERSPECTIVE_CORRECTION;
    t->mipmap_level = 0;      /* NIFF2_NO_MIPMAP */
    t->use_color_palette = 0; /* NIFF2_NO_USE_COLOR_PALETTE */
    t->external_tex_img_num = 0;
}

/* A NIFF 1.0 model holds no NIFF 2.0 list, and none of their elements. */
static int holds_niff2_list(const niff_file *f)
{
    for (uint32_t i = 0; i < f->list_order_num; i++)
        if (f->list_order[i] >= NIFF_LIST_FIRST_NIFF2) return 1;
    return f->ci_img_list.ci_img_num || f->color_palette_list.color_palette_num ||
           f->envelope_list.envelope_num || f->cluster_list.cluster_shape_num ||
           f->weight_list.weight_group_num || f->chain_root_list.chain_root_num ||
           f->joint_list.joint_num || f->effector_list.effector_num ||
           f->external_name_list.external_name_num;
}

int niff_upgrade(niff_file *f, const niff_upgrade_opts *opts, niff_upgrade_report *report,
                 niff_error *err)
{
    niff_upgrade_report local;
    niff_upgrade_report *r = report ? report : &local;
    memset(r, 0, sizeof *r);
    if (!f || (opts && opts->flags != 0)) {
        niffi_error_set(err, NIFF_E_INVALID_ARGUMENT, 0, 0, "", "%s",
                        !f ? "no model" : "unknown niff_upgrade_opts flags");
        return -1;
    }
    uint32_t version = f->file_header.version;
    r->version_before = r->version_after = version;
    if (NIFF_VERSION_NIFF(version) == NIFF_VERSION_2_0) return 0;
    if (NIFF_VERSION_NIFF(version) != NIFF_VERSION_1_0) {
        niffi_error_set(err, NIFF_E_UPGRADE_INPUT, 1, 0, "FileHeader.version",
                        "version 0x%08x is neither NIFF 1.0 nor NIFF 2.0", (unsigned)version);
        return -1;
    }
    if (holds_niff2_list(f)) {
        niffi_error_set(err, NIFF_E_UPGRADE_INPUT, 0, 0, "",
                        "the NIFF 1.0 model already holds NIFF 2.0 lists");
        return -1;
    }
    /* creator and tool codes stay: the file is still theirs */
    f->file_header.version = (version & 0xffff0000u) | NIFF_VERSION_2_0;
    scene_defaults(&f->scene_list);
    for (uint32_t i = 0; i < f->cam_list.cam_num; i++) cam_defaults(&f->cam_list.cam[i]);
    for (uint32_t i = 0; i < f->obj_list.obj_num; i++) obj_defaults(&f->obj_list.obj[i]);
    for (uint32_t i = 0; i < f->shape_list.shape_num; i++) shape_defaults(&f->shape_list.shape[i]);
    for (uint32_t i = 0; i < f->mat_list.mat_num; i++) mat_defaults(&f->mat_list.mat[i]);
    for (uint32_t i = 0; i < f->tex_list.tex_num; i++) tex_defaults(&f->tex_list.tex[i]);
    for (uint32_t i = 0; i < f->tex_img_list.tex_img_num; i++)
        f->tex_img_list.tex_img[i].mipmap_max_level = 0; /* NIFF2_NO_MIPMAP */
    for (uint32_t i = 0; i < f->anim_list.anim_group_num; i++)
        niffi_anim_group_niff2_defaults(&f->anim_list.anim_group[i]); /* the 1.0 Anims stay */
    /* the nine lists, empty, in the order of their FileHeader fields (§2.1) */
    for (uint32_t id = NIFF_LIST_FIRST_NIFF2; id < NIFF_LIST_COUNT; id++) {
        if (f->list_order_num >= NIFF_LIST_COUNT) break;
        f->list_order[f->list_order_num++] = (niff_list_id)id;
        r->lists_added++;
    }
    r->version_after = f->file_header.version;
    r->upgraded = 1;
    r->obj_num = f->obj_list.obj_num;
    r->shape_num = f->shape_list.shape_num;
    r->cam_num = f->cam_list.cam_num;
    r->mat_num = f->mat_list.mat_num;
    r->tex_num = f->tex_list.tex_num;
    r->tex_img_num = f->tex_img_list.tex_img_num;
    r->anim_group_num = f->anim_list.anim_group_num;
    return 0;
}
