/* glTF export: the poses sampled at every frame, the bind pose and its fit,
 * cameras and lights, and the nodes, scene and animation of the document.
 *
 * A node's glTF transform is its world matrix relative to its parent's,
 * both from niff_pose (IK, constraints and unique scale included), so the
 * glTF world matrix of every node is the one niff_pose computes whenever the
 * relative matrix is a TRS. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "convert/camera.h"
#include "convert/gltf_internal.h"
#include "util/vec3.h"

/* Frames past this are not sampled (a hostile key of 4e9 would ask for it). */
#define GLTF_FRAME_LIMIT 1000000u

/* ------------------------------------------------------------ the last frame */

static uint32_t max_u32(uint32_t a, uint32_t b)
{
    return a > b ? a : b;
}

#define CHANNEL_LAST(arr, num) \
    for (uint32_t k_ = 0; (arr) && k_ < (num); k_++) last = max_u32(last, (arr)[k_].key)

/* The last frame any AnimGroup or TriGroup shape animation keys (0: none). */
uint32_t niffi_view_last_frame(const niff_file *f)
{
    uint32_t last = 0;
    for (uint32_t g = 0; g < f->anim_list.anim_group_num; g++) {
        const niff_anim_group *ag = &f->anim_list.anim_group[g];
        for (uint32_t a = 0; a < ag->anim_num; a++) {
            const niff_anim *an = &ag->anim[a];
            if (an->anim_tag == NIFF_TAG_ANIM_FULL) last = max_u32(last, a);
            if (an->anim_tag == NIFF_TAG_ANIM_KEY) last = max_u32(last, an->key);
        }
        CHANNEL_LAST(ag->rotate_axis, ag->rotate_axis_num);
        CHANNEL_LAST(ag->rotate_x, ag->rotate_x_num);
        CHANNEL_LAST(ag->rotate_y, ag->rotate_y_num);
        CHANNEL_LAST(ag->rotate_z, ag->rotate_z_num);
        CHANNEL_LAST(ag->orientation_xy, ag->orientation_xy_num);
        CHANNEL_LAST(ag->translation, ag->translation_num);
        CHANNEL_LAST(ag->unique_scale, ag->unique_scale_num);
        CHANNEL_LAST(ag->classical_scale, ag->classical_scale_num);
    }
    for (uint32_t t = 0; t < f->tri_list.tri_group_num; t++) {
        const niff_tri_group *tg = &f->tri_list.tri_group[t];
        if (tg->tri_anim_type & (NIFF_TRI_ANIM_VTX_FULL | NIFF_TRI_ANIM_VTX_NV_FULL))
            last = max_u32(last, tg->tri_anim_frame_num);
        if (tg->tri_anim_type & NIFF_TRI_ANIM_VTX_KEY)
            for (uint32_t k = 0; tg->vtx.anim_key && k < tg->vtx.anim_key_num; k++)
                last = max_u32(last, tg->vtx.anim_key[k]);
        if (tg->tri_anim_type & NIFF_TRI_ANIM_VTX_NV_KEY)
            for (uint32_t k = 0; tg->vtx_nv.anim_key && k < tg->vtx_nv.anim_key_num; k++)
                last = max_u32(last, tg->vtx_nv.anim_key[k]);
    }
    return last;
}

/* ------------------------------------------------------------ cameras' transforms */

/* A glTF camera looks along its -Z with +Y up: the Cam placed as
 * niffi_cam_frame places it (convert/camera.c); without a look-at Obj it
 * takes the eye Obj's orientation, decomposed. */
static void camera_trs(const gltf_ctx *c, const niff_cam *cam, const niff_mat34 *world,
                       gltf_trs *out)
{
    float eye[3], x[3], y[3], z[3];
    int kind = niffi_cam_frame(c->f, cam, world, eye, x, y, z);
    memset(out, 0, sizeof *out);
    out->r[3] = 1;
    out->s[0] = out->s[1] = out->s[2] = 1;
    if (kind == NIFFI_CAM_NO_EYE) return;
    memcpy(out->t, eye, sizeof eye);
    if (cam->cam_lookat_obj >= c->f->obj_list.obj_num) {
        gltf_trs t;
        gltf_decompose(&world[cam->cam_eye_obj], &t);
        memcpy(out->r, t.r, sizeof t.r);
    } else if (kind == NIFFI_CAM_LOOK_AT) {
        gltf_quat_from_basis(x, y, z, out->r);
    }
}

/* ------------------------------------------------------------ sampling */

/* Is m, a relative transform, a TRS? (its shear against its scale) */
static int is_trs(const niff_mat34 *m)
{
    gltf_trs t;
    float res = gltf_decompose(m, &t), big = 1;
    for (int k = 0; k < 3; k++)
        if (fabsf(t.s[k]) > big) big = fabsf(t.s[k]);
    return res <= 1e-5f * big;
}

/* Pass 1: the nodes whose transform relative to their parent is not a TRS
 * at some frame (the N64 runtime hands scale down per local axis, which a
 * TRS hierarchy cannot always express). They hang under the scene root in
 * glTF, with their world transform, which is a TRS. */
static int find_non_trs(gltf_ctx *c)
{
    uint32_t nodes = c->node_num;
    niff_pose *pose = c->pose;
    uint8_t *flag = niffi_calloc(GA(c), nodes ? nodes : 1, 1);
    if (!flag) return -1;
    for (uint32_t k = 0; k < c->frame_num; k++) {
        niff_pose_set_time(pose, c->frame[k]);
        niff_pose_update(pose);
        for (uint32_t id = 0; id < nodes; id++) {
            uint32_t parent = pose->parent[id];
            niff_mat34 inv, rel;
            if (parent == NIFF_NONE || flag[id]) continue;
            if (!niffi_mat34_inverse(&inv, &pose->world[parent])) {
                flag[id] = 2; /* a singular parent */
                continue;
            }
            niffi_mat34_mul(&rel, &inv, &pose->world[id]);
            if (!is_trs(&rel)) flag[id] = 1;
        }
    }
    for (uint32_t id = 0; id < nodes; id++) {
        c->gl_parent[id] = flag[id] ? NIFF_NONE : pose->parent[id];
        if (!flag[id]) continue;
        char name[96], parent[96];
        gltf_node_name(c, id, name, sizeof name);
        gltf_node_name(c, pose->parent[id], parent, sizeof parent);
        gltf_note(c,
                  "node %s: its transform relative to %s is %s: it hangs under the scene root "
                  "with its world transform",
                  name, parent,
                  flag[id] == 1 ? "not a TRS (scale handed down per axis)" : "singular");
        c->result->report.non_trs_node_num++;
    }
    niffi_free(GA(c), flag);
    return 0;
}

int gltf_sample(gltf_ctx *c)
{
    const niff_file *f = c->f;
    uint32_t nodes = c->node_num, cams = f->cam_list.cam_num;
    uint32_t last = (c->opts.flags & NIFF_GLTF_NO_ANIMATION) ? 0 : niffi_view_last_frame(f),
             step = 1;
    size_t per = (size_t)nodes + cams + 1;
    niff_gltf_report *r = &c->result->report;
    int need_view = 0;

    if (last > GLTF_FRAME_LIMIT) {
        gltf_note(c, "keys up to frame %u: sampled up to frame %u only", (unsigned)last,
                  (unsigned)GLTF_FRAME_LIMIT);
        last = GLTF_FRAME_LIMIT;
    }
    size_t cap = c->opts.max_samples ? c->opts.max_samples : NIFF_GLTF_DEFAULT_MAX_SAMPLES;
    /* posing the view every frame (MorphParts) costs a pass over its vertices */
    for (uint32_t m = 0; m < c->view->mesh_num; m++)
        for (uint32_t p = 0; p < c->view->mesh[m].part_num; p++)
            if (c->view->mesh[m].part[p].kind == NIFF_TAG_MORPH_PART) {
                per += c->view->mesh[m].vtx_num / 16;
                break;
            }
    while (((size_t)(last / step) + 2) * per > cap && step < 0x40000000u) step *= 2;
    c->frame_step = step;
    c->frame_last = last;
    c->frame_num = last / step + 1 + (last % step ? 1 : 0);
    if (step > 1)
        gltf_note(c, "%u nodes over %u frames: sampled every %u frames", (unsigned)nodes,
                  (unsigned)last + 1, (unsigned)step);
    c->frame = niffi_malloc(GA(c), c->frame_num * sizeof *c->frame);
    c->trs = niffi_malloc(GA(c), (size_t)c->frame_num * (nodes ? nodes : 1) * sizeof *c->trs);
    c->cam_trs = niffi_malloc(GA(c), (size_t)c->frame_num * (cams ? cams : 1) * sizeof *c->cam_trs);
    c->world0 = niffi_malloc(GA(c), (nodes ? nodes : 1) * sizeof *c->world0);
    c->morph_angle = niffi_calloc(GA(c), c->view->mesh_num + 1u, sizeof *c->morph_angle);
    c->gl_parent = niffi_malloc(GA(c), (nodes ? nodes : 1) * sizeof *c->gl_parent);
    if (!c->frame || !c->trs || !c->cam_trs || !c->world0 || !c->morph_angle || !c->gl_parent)
        return -1;
    for (uint32_t k = 0; k < c->frame_num; k++)
        c->frame[k] = (float)(k + 1 == c->frame_num ? last : k * step);
    for (uint32_t m = 0; m < c->view->mesh_num; m++) {
        const niff_view_mesh *vm = &c->view->mesh[m];
        int morph = 0;
        for (uint32_t p = 0; p < vm->part_num; p++)
            morph |= vm->part[p].kind == NIFF_TAG_MORPH_PART;
        if (!morph) continue;
        need_view = 1;
        c->morph_angle[m] =
            niffi_malloc(GA(c), (size_t)c->frame_num * vm->part_num * sizeof(float));
        if (!c->morph_angle[m]) return -1;
    }
    if (find_non_trs(c) != 0) return -1;

    niff_pose *pose = c->pose;
    for (uint32_t k = 0; k < c->frame_num; k++) {
        niff_pose_set_time(pose, c->frame[k]);
        niff_pose_update(pose);
        if (k == 0) memcpy(c->world0, pose->world, nodes * sizeof *c->world0);
        for (uint32_t id = 0; id < nodes; id++) {
            uint32_t parent = c->gl_parent[id];
            niff_mat34 rel = pose->world[id], inv;
            if (parent != NIFF_NONE && niffi_mat34_inverse(&inv, &pose->world[parent]))
                niffi_mat34_mul(&rel, &inv, &pose->world[id]);
            float res = gltf_decompose(&rel, &c->trs[(size_t)k * nodes + id]);
            if (res > r->non_trs_max) r->non_trs_max = res;
            if (k > 0) { /* the shorter way round for LINEAR interpolation */
                float *q = c->trs[(size_t)k * nodes + id].r;
                const float *p = c->trs[(size_t)(k - 1) * nodes + id].r;
                if (q[0] * p[0] + q[1] * p[1] + q[2] * p[2] + q[3] * p[3] < 0)
                    for (int i = 0; i < 4; i++) q[i] = -q[i];
            }
        }
        for (uint32_t i = 0; i < cams; i++) {
            camera_trs(c, &f->cam_list.cam[i], pose->world, &c->cam_trs[(size_t)k * cams + i]);
            if (k > 0) {
                float *q = c->cam_trs[(size_t)k * cams + i].r;
                const float *p = c->cam_trs[(size_t)(k - 1) * cams + i].r;
                if (q[0] * p[0] + q[1] * p[1] + q[2] * p[2] + q[3] * p[3] < 0)
                    for (int j = 0; j < 4; j++) q[j] = -q[j];
            }
        }
        if (k == 0 || need_view) niff_view_pose(c->view, pose->world, c->frame[k]);
        if (k == 0) {
            /* the model's size: the bounding box of every posed vertex */
            float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
            for (uint32_t m = 0; m < c->view->mesh_num; m++) {
                const niff_view_mesh *vm = &c->view->mesh[m];
                for (size_t i = 0; i < 3 * (size_t)vm->vtx_num; i++) {
                    float v = vm->posed_position[i];
                    if (!isfinite(v)) continue;
                    if (v < lo[i % 3]) lo[i % 3] = v;
                    if (v > hi[i % 3]) hi[i % 3] = v;
                }
            }
            double d = 0;
            for (int i = 0; i < 3; i++)
                if (hi[i] >= lo[i]) d += ((double)hi[i] - lo[i]) * ((double)hi[i] - lo[i]);
            r->model_size = (float)sqrt(d);
        }
        for (uint32_t m = 0; m < c->view->mesh_num; m++) {
            if (!c->morph_angle[m]) continue;
            const niff_view_mesh *vm = &c->view->mesh[m];
            for (uint32_t p = 0; p < vm->part_num; p++)
                c->morph_angle[m][(size_t)k * vm->part_num + p] = vm->part[p].angle;
        }
    }
    r->frame_first = 0;
    r->frame_last = last;
    r->frame_step = step;
    r->frame_num = c->frame_num;
    return 0;
}

/* ------------------------------------------------------------ bind pose */

int gltf_bind_pose(gltf_ctx *c)
{
    niff_gltf_report *r = &c->result->report;
    uint32_t wp = 0;
    niff_error err;

    c->bind = niffi_malloc(GA(c), (c->node_num ? c->node_num : 1) * sizeof *c->bind);
    if (!c->bind) return -1;
    memcpy(c->bind, c->world0, c->node_num * sizeof *c->bind);
    /* The pose the skins were bound in, recovered from the WeightedPart copies
     * (niff_bind_pose_recover); every other node is bound where it is at frame 0. */
    niff_bind_opts bo;
    memset(&bo, 0, sizeof bo);
    bo.pose = c->pose_opts;
    niff_bind_pose *bind = niff_bind_pose_recover(c->f, &bo, &err);
    if (bind) {
        memcpy(c->bind, bind->world, c->node_num * sizeof *c->bind);
        r->bind_max = (float)bind->spread.max;
        r->bind_rms = (float)bind->spread.rms;
        r->bind_max_relative = (float)bind->spread.max_relative;
        r->bind_rms_relative = (float)bind->spread.rms_relative;
        r->bind_model_size = (float)bind->spread.model_size;
        r->bind_pair_num =
            (uint32_t)(bind->spread.pair_num < 0xffffffffu ? bind->spread.pair_num : 0xffffffffu);
        r->frame0_max = (float)bind->reference.max;
        r->frame0_rms = (float)bind->reference.rms;
        niff_bind_pose_free(bind);
    } else if (err.code == NIFF_E_OUT_OF_MEMORY) {
        return -1;
    } else {
        gltf_note(c, "bind pose: %s%s%s: skins are bound at frame 0", err.path,
                  err.path[0] ? ": " : "", err.message);
    }

    for (uint32_t m = 0; m < c->view->mesh_num; m++) {
        const niff_view_mesh *vm = &c->view->mesh[m];
        for (uint32_t p = 0; p < vm->part_num; p++)
            wp += vm->part[p].kind == NIFF_TAG_WEIGHTED_PART;
    }
    r->weight_sum = niffi_calloc(GA(c), wp ? wp : 1, sizeof *r->weight_sum);
    if (!r->weight_sum) return -1;
    for (uint32_t m = 0; m < c->view->mesh_num; m++) {
        const niff_view_mesh *vm = &c->view->mesh[m];
        for (uint32_t p = 0; p < vm->part_num; p++) {
            const niff_view_part *part = &vm->part[p];
            if (part->kind != NIFF_TAG_WEIGHTED_PART) continue;
            niff_gltf_weight_sum *ws = &r->weight_sum[r->weight_sum_num++];
            ws->envelope = vm->geometry_index;
            ws->part = part->index;
            ws->min_sum = part->vtx_num ? INFINITY : 1;
            ws->max_sum = part->vtx_num ? -INFINITY : 1;
            for (uint32_t i = 0; i < part->vtx_num; i++) {
                float total = 0;
                for (uint32_t j = 0; j < part->node_num; j++)
                    total += part->weight[(size_t)j * part->vtx_num + i];
                if (total < ws->min_sum) ws->min_sum = total;
                if (total > ws->max_sum) ws->max_sum = total;
                if (fabsf(total - 1) > 0.001f) ws->off_num++;
            }
            /* below 100 %: kept, the rest on the skin's weight sink
             * (gltf_mesh.c); above: renormalised (no negative weights) */
            if (ws->off_num)
                gltf_note(c,
                          "Envelope %u WeightedPart %u: %u vertices' weights sum to %.1f%% .. "
                          "%.1f%%: %s",
                          (unsigned)ws->envelope, (unsigned)ws->part, (unsigned)ws->off_num,
                          100.0 * ws->min_sum, 100.0 * ws->max_sum,
                          ws->max_sum > 1.001f ? "those above 100% are renormalised to 100%"
                                               : "kept, the rest of 100% on the skin's "
                                                 "weight_sink joint (the origin, as niff pose)");
        }
    }
    return 0;
}

/* ------------------------------------------------------------ cameras, lights */

int gltf_cameras(gltf_ctx *c)
{
    const niff_file *f = c->f;
    for (uint32_t i = 0; i < f->cam_list.cam_num; i++) {
        const niff_cam *cam = &f->cam_list.cam[i];
        niffi_json *j = &c->j_cameras;
        const char *nm = niff_view_name(f, cam->cam_name_index);
        char name[96];
        snprintf(name, sizeof name, "%s", nm && nm[0] ? nm : "camera");
        niffi_cam_lens lens;
        niffi_cam_lens_of(cam, &lens);
        niffi_json_object(j, NULL);
        niffi_json_string(j, "name", name);
        if (lens.ortho) {
            niffi_json_string(j, "type", "orthographic");
            niffi_json_object(j, "orthographic");
            niffi_json_f32(j, "xmag", lens.xmag);
            niffi_json_f32(j, "ymag", lens.ymag);
            niffi_json_f32(j, "zfar", lens.zfar);
            niffi_json_f32(j, "znear", lens.znear);
            niffi_json_end(j);
        } else {
            if (lens.yfov_default)
                gltf_note(c, "Cam %u: cam_fovy %g is not a field of view: 45 degrees used",
                          (unsigned)i, (double)cam->cam_fovy);
            niffi_json_string(j, "type", "perspective");
            niffi_json_object(j, "perspective");
            if (lens.aspect > 0) niffi_json_f32(j, "aspectRatio", lens.aspect);
            niffi_json_f32(j, "yfov", lens.yfov);
            if (lens.zfar > 0) niffi_json_f32(j, "zfar", lens.zfar);
            niffi_json_f32(j, "znear", lens.znear);
            niffi_json_end(j);
        }
        niffi_json_end(j);
        gltf_extra_node *e = gltf_add_extra(c, name);
        if (!e) return -1;
        e->camera = c->camera_num++;
        e->rest = c->cam_trs[i];
        if (cam->cam_eye_obj >= f->obj_list.obj_num)
            gltf_note(c, "Cam %u has no eye Obj: placed at the origin looking down -Z",
                      (unsigned)i);
        /* animated when the eye, look-at or up Obj moves */
        for (uint32_t k = 1; k < c->frame_num && !e->anim; k++)
            if (memcmp(&c->cam_trs[(size_t)k * f->cam_list.cam_num + i], &e->rest,
                       sizeof e->rest)) {
                e->anim = niffi_malloc(GA(c), c->frame_num * sizeof *e->anim);
                if (!e->anim) return -1;
                for (uint32_t s = 0; s < c->frame_num; s++)
                    e->anim[s] = c->cam_trs[(size_t)s * f->cam_list.cam_num + i];
            }
    }
    return niffi_bytes_ok(&c->b_cameras) ? 0 : -1;
}

/* A rotation whose +Z is d (a directional light shines along its -Z). */
static void rotation_to(const float d[3], float q[4])
{
    float z[3] = {d[0], d[1], d[2]}, x[3], y[3], up[3] = {0, 1, 0};
    if (!niffi_unit3f(z, 1e-12f)) {
        q[0] = q[1] = q[2] = 0;
        q[3] = 1;
        return;
    }
    if (fabsf(z[1]) > 0.99f) up[1] = 0, up[2] = 1;
    niffi_cross3f(up, z, x);
    niffi_unit3f(x, 1e-12f);
    niffi_cross3f(z, x, y);
    gltf_quat_from_basis(x, y, z, q);
}

int gltf_lights(gltf_ctx *c)
{
    const niff_file *f = c->f;
    niff_gltf_report *r = &c->result->report;
    for (uint32_t i = 0; i < f->light_list.light_num; i++) {
        const niff_light *l = &f->light_list.light[i];
        const char *nm = niff_view_name(f, l->light_name_index);
        r->has_ambient = 1;
        r->ambient[0] += l->ambient_r;
        r->ambient[1] += l->ambient_g;
        r->ambient[2] += l->ambient_b;
        for (uint32_t k = 0; k < l->dir_light_num; k++) {
            const niff_dir_light *d = &l->dir_light[k];
            int point = d->dir_light_tag == NIFF_TAG_DIR_LIGHT_POSITION;
            float col[3] = {d->dir_color_r, d->dir_color_g, d->dir_color_b}, top = 0;
            char name[96];
            for (int a = 0; a < 3; a++) {
                if (!(col[a] > 0) || !isfinite(col[a])) col[a] = 0;
                if (col[a] > top) top = col[a];
            }
            if (top > 1)
                for (int a = 0; a < 3; a++) col[a] /= top;
            snprintf(name, sizeof name, "%s_%u", nm && nm[0] ? nm : "light", (unsigned)k);
            niffi_json *j = &c->j_lights;
            niffi_json_object(j, NULL);
            niffi_json_string(j, "name", name);
            niffi_json_string(j, "type", point ? "point" : "directional");
            niffi_json_array(j, "color");
            for (int a = 0; a < 3; a++) niffi_json_f32(j, NULL, col[a]);
            niffi_json_end(j);
            niffi_json_f32(j, "intensity", top > 1 ? top : 1);
            niffi_json_end(j);
            gltf_extra_node *e = gltf_add_extra(c, name);
            if (!e) return -1;
            e->light = c->light_num++;
            if (point) {
                e->rest.t[0] = isfinite(d->pos_x) ? d->pos_x : 0;
                e->rest.t[1] = isfinite(d->pos_y) ? d->pos_y : 0;
                e->rest.t[2] = isfinite(d->pos_z) ? d->pos_z : 0;
                if (d->dir_a1 != 0 || d->dir_a2 != 0)
                    gltf_note(c,
                              "Light %u: point light attenuation (%g, %g) becomes glTF's "
                              "inverse-square falloff",
                              (unsigned)i, (double)d->dir_a1, (double)d->dir_a2);
            } else {
                /* dir points from the scene towards the light (the N64's convention) */
                float dir[3] = {d->dir_x, d->dir_y, d->dir_z};
                rotation_to(dir, e->rest.r);
            }
        }
    }
    if (r->has_ambient)
        gltf_note(c, "ambient light (%g, %g, %g) has no glTF equivalent: left out",
                  (double)r->ambient[0], (double)r->ambient[1], (double)r->ambient[2]);
    return niffi_bytes_ok(&c->b_lights) ? 0 : -1;
}

/* ------------------------------------------------------------ nodes, scene */

static void write_trs(niffi_json *j, const gltf_trs *t)
{
    if (t->t[0] != 0 || t->t[1] != 0 || t->t[2] != 0) {
        niffi_json_array(j, "translation");
        for (int i = 0; i < 3; i++) niffi_json_f32(j, NULL, t->t[i]);
        niffi_json_end(j);
    }
    if (t->r[0] != 0 || t->r[1] != 0 || t->r[2] != 0 || t->r[3] != 1) {
        niffi_json_array(j, "rotation");
        for (int i = 0; i < 4; i++) niffi_json_f32(j, NULL, t->r[i]);
        niffi_json_end(j);
    }
    if (t->s[0] != 1 || t->s[1] != 1 || t->s[2] != 1) {
        niffi_json_array(j, "scale");
        for (int i = 0; i < 3; i++) niffi_json_f32(j, NULL, t->s[i]);
        niffi_json_end(j);
    }
}

int gltf_write_nodes(gltf_ctx *c, niffi_json *doc)
{
    uint32_t nodes = c->node_num, total;
    const uint32_t *parent = c->gl_parent;
    if (c->wrap && !gltf_add_extra(c, "niff_root")) return -1; /* last: see below */
    total = nodes + c->extra_num;
    uint32_t *first = niffi_malloc(GA(c), (nodes + 1u) * sizeof *first),
             *child = niffi_malloc(GA(c), (nodes + 1u) * sizeof *child);
    if (!first || !child) {
        niffi_free(GA(c), first);
        niffi_free(GA(c), child);
        return -1;
    }
    /* children of each node, in id order (a counting sort by parent) */
    memset(first, 0, (nodes + 1u) * sizeof *first);
    for (uint32_t id = 0; id < nodes; id++)
        if (parent[id] != NIFF_NONE) first[parent[id] + 1]++;
    for (uint32_t id = 0; id < nodes; id++) first[id + 1] += first[id];
    {
        uint32_t *fill = niffi_malloc(GA(c), (nodes + 1u) * sizeof *fill);
        if (!fill) {
            niffi_free(GA(c), first);
            niffi_free(GA(c), child);
            return -1;
        }
        memcpy(fill, first, (nodes + 1u) * sizeof *fill);
        for (uint32_t id = 0; id < nodes; id++)
            if (parent[id] != NIFF_NONE) child[fill[parent[id]]++] = id;
        niffi_free(GA(c), fill);
    }

    niffi_json_array(doc, "nodes");
    for (uint32_t id = 0; id < nodes; id++) {
        char name[96];
        gltf_node_name(c, id, name, sizeof name);
        niffi_json_object(doc, NULL);
        niffi_json_string(doc, "name", name);
        if (first[id + 1] > first[id]) {
            niffi_json_array(doc, "children");
            for (uint32_t k = first[id]; k < first[id + 1]; k++)
                niffi_json_u32(doc, NULL, child[k]);
            niffi_json_end(doc);
        }
        write_trs(doc, &c->trs[id]);
        if (c->node_mesh[id] != NIFF_NONE) niffi_json_u32(doc, "mesh", c->node_mesh[id]);
        niffi_json_end(doc);
    }
    for (uint32_t i = 0; i < c->extra_num; i++) {
        const gltf_extra_node *e = &c->extra[i];
        niffi_json_object(doc, NULL);
        niffi_json_string(doc, "name", e->name);
        if (c->wrap && i + 1 == c->extra_num) { /* the common root of the NIFF roots */
            niffi_json_array(doc, "children");
            for (uint32_t id = 0; id < nodes; id++)
                if (parent[id] == NIFF_NONE) niffi_json_u32(doc, NULL, id);
            for (uint32_t k = 0; k < c->extra_num; k++)
                if (c->extra[k].under_root) niffi_json_u32(doc, NULL, nodes + k);
            niffi_json_end(doc);
        }
        write_trs(doc, &e->rest);
        if (e->mesh != NIFF_NONE) niffi_json_u32(doc, "mesh", e->mesh);
        if (e->skin != NIFF_NONE) niffi_json_u32(doc, "skin", e->skin);
        if (e->camera != NIFF_NONE) niffi_json_u32(doc, "camera", e->camera);
        if (e->light != NIFF_NONE) {
            niffi_json_object(doc, "extensions");
            niffi_json_object(doc, "KHR_lights_punctual");
            niffi_json_u32(doc, "light", e->light);
            niffi_json_end(doc);
            niffi_json_end(doc);
        }
        niffi_json_end(doc);
    }
    niffi_json_end(doc);

    niffi_json_u32(doc, "scene", 0);
    niffi_json_array(doc, "scenes");
    niffi_json_object(doc, NULL);
    const char *sn = niff_view_name(c->f, c->f->scene_list.scene_name_index);
    niffi_json_string(doc, "name", sn && sn[0] ? sn : "scene");
    niffi_json_array(doc, "nodes");
    for (uint32_t id = 0; id < nodes && !c->wrap; id++)
        if (parent[id] == NIFF_NONE) niffi_json_u32(doc, NULL, id);
    for (uint32_t i = 0; i < c->extra_num; i++)
        if (!c->extra[i].under_root) niffi_json_u32(doc, NULL, nodes + i);
    niffi_json_end(doc);
    niffi_json_end(doc);
    niffi_json_end(doc);
    c->result->report.node_num = total;
    niffi_free(GA(c), first);
    niffi_free(GA(c), child);
    return 0;
}

/* ------------------------------------------------------------ animation */

static uint32_t times(gltf_ctx *c, const float *frames, uint32_t n)
{
    float *t = niffi_malloc(GA(c), (n ? n : 1) * sizeof *t);
    if (!t) return NIFF_NONE;
    for (uint32_t i = 0; i < n; i++) t[i] = frames[i] * c->opts.seconds_per_frame;
    uint32_t a = gltf_accessor_f32(c, t, n, 1, "SCALAR", 0, 1);
    niffi_free(GA(c), t);
    return a;
}

static int channel(gltf_ctx *c, uint32_t input, uint32_t output, uint32_t node, const char *path,
                   const char *interp)
{
    niffi_json *s = &c->j_anim_samplers, *ch = &c->j_channels;
    niffi_json_object(s, NULL);
    niffi_json_u32(s, "input", input);
    niffi_json_string(s, "interpolation", interp);
    niffi_json_u32(s, "output", output);
    niffi_json_end(s);
    niffi_json_object(ch, NULL);
    niffi_json_u32(ch, "sampler", c->anim_sampler_num++);
    niffi_json_object(ch, "target");
    niffi_json_u32(ch, "node", node);
    niffi_json_string(ch, "path", path);
    niffi_json_end(ch);
    niffi_json_end(ch);
    c->channel_num++;
    return 0;
}

/* Does node `id` hold every key's value until the next key (NIFF 1.0 KEY
 * Anims with STATIC interpolation, NIFF 2.0 channel keys with CONST)? Then
 * its channels are STEP. Not for nodes that IK, constraints or billboards
 * move, nor for one that hangs under the scene root (its world transform
 * also follows its parent). */
static int node_steps(const gltf_ctx *c, uint32_t id)
{
    const niff_file *f = c->f;
    uint32_t index, kind = niff_node_kind(f, id, &index), ag = NIFF_NONE;
    if (c->gl_parent[id] != c->pose->parent[id]) return 0;
    if (kind == NIFF_TAG_OBJ_LIST) {
        if (f->obj_list.obj[index].obj_type == 2) return 0; /* OBJ_TYPE_BILLBOARD */
        ag = f->obj_list.obj[index].obj_anim_link;
    } else if (kind == NIFF_TAG_CHAIN_ROOT_LIST) {
        ag = f->chain_root_list.chain_root[index].anim_index;
    } else {
        return 0; /* Joints and Effectors: the IK solver moves them */
    }
    if (ag >= f->anim_list.anim_group_num) return 0;
    const niff_anim_group *g = &f->anim_list.anim_group[ag];
    int keys = 0;
    if (g->use_animation_channel & 0x7f00u) return 0; /* constraints */
    for (uint32_t a = 0; a < g->anim_num; a++) {
        const niff_anim *an = &g->anim[a];
        if (an->anim_tag == NIFF_TAG_ANIM_FULL || an->anim_tag == NIFF_TAG_ANIM_BILLBOARD_OBJ)
            return 0;
        if (an->anim_tag != NIFF_TAG_ANIM_KEY) continue;
        if (a + 1 < g->anim_num && an->interpolation_type != 0) return 0;
        keys++;
    }
#define STEP_KEYS_(arr, num)                                               \
    for (uint32_t k_ = 0; (arr) && k_ < (num); k_++) {                     \
        if (k_ + 1 < (num) && (arr)[k_].interpolation_type != 0) return 0; \
        keys++;                                                            \
    }
    STEP_KEYS_(g->rotate_axis, g->rotate_axis_num)
    STEP_KEYS_(g->rotate_x, g->rotate_x_num)
    STEP_KEYS_(g->rotate_y, g->rotate_y_num)
    STEP_KEYS_(g->rotate_z, g->rotate_z_num)
    STEP_KEYS_(g->orientation_xy, g->orientation_xy_num)
    STEP_KEYS_(g->translation, g->translation_num)
    STEP_KEYS_(g->unique_scale, g->unique_scale_num)
    STEP_KEYS_(g->classical_scale, g->classical_scale_num)
#undef STEP_KEYS_
    return keys > 1;
}

/* TRS channels of one node whose samples are trs[k * stride]. */
static int node_channels(gltf_ctx *c, uint32_t node, const gltf_trs *trs, size_t stride,
                         const char *interp)
{
    static const char *const path[3] = {"translation", "rotation", "scale"};
    uint32_t n = c->frame_num;
    for (int p = 0; p < 3; p++) {
        uint32_t comp = p == 1 ? 4 : 3;
        int moves = 0;
        for (uint32_t k = 1; k < n && !moves; k++) {
            const float *a = p == 0 ? trs[0].t : p == 1 ? trs[0].r : trs[0].s;
            const float *b = p == 0   ? trs[k * stride].t
                             : p == 1 ? trs[k * stride].r
                                      : trs[k * stride].s;
            for (uint32_t i = 0; i < comp; i++) moves |= a[i] != b[i];
        }
        if (!moves) continue;
        float *out = niffi_malloc(GA(c), (size_t)n * comp * sizeof *out);
        if (!out) return -1;
        for (uint32_t k = 0; k < n; k++) {
            const float *b = p == 0   ? trs[k * stride].t
                             : p == 1 ? trs[k * stride].r
                                      : trs[k * stride].s;
            memcpy(&out[(size_t)k * comp], b, comp * sizeof(float));
        }
        if (c->time_accessor == NIFF_NONE) c->time_accessor = times(c, c->frame, n);
        uint32_t a = gltf_accessor_f32(c, out, n, comp, comp == 4 ? "VEC4" : "VEC3", 0, 0);
        niffi_free(GA(c), out);
        if (c->time_accessor == NIFF_NONE) return -1;
        channel(c, c->time_accessor, a, node, path[p], interp);
    }
    return 0;
}

int gltf_write_animation(gltf_ctx *c, niffi_json *doc)
{
    if (c->frame_num > 1) {
        for (uint32_t id = 0; id < c->node_num; id++)
            if (node_channels(c, id, &c->trs[id], c->node_num,
                              node_steps(c, id) ? "STEP" : "LINEAR") != 0)
                return -1;
        for (uint32_t i = 0; i < c->extra_num; i++)
            if (c->extra[i].anim &&
                node_channels(c, c->node_num + i, c->extra[i].anim, 1, "LINEAR") != 0)
                return -1;
    }
    for (uint32_t w = 0; w < c->weights_num; w++) {
        const gltf_weights_channel *wc = &c->weights[w];
        if (wc->sample_num < 2) continue;
        uint32_t in = times(c, wc->frame, wc->sample_num);
        uint32_t out =
            gltf_accessor_f32(c, wc->weight, wc->sample_num * wc->target_num, 1, "SCALAR", 0, 0);
        if (in == NIFF_NONE) return -1;
        channel(c, in, out, wc->node, "weights", wc->step ? "STEP" : "LINEAR");
    }
    if (!c->channel_num) return 0;
    niffi_json_array(doc, "animations");
    niffi_json_object(doc, NULL);
    const char *sn = niff_view_name(c->f, c->f->scene_list.scene_name_index);
    niffi_json_string(doc, "name", sn && sn[0] ? sn : "animation");
    niffi_json_array(doc, "channels");
    niffi_bytes_put(doc->out, c->b_channels.data, c->b_channels.size);
    doc->count[doc->depth] = (int)c->channel_num;
    niffi_json_end(doc);
    niffi_json_array(doc, "samplers");
    niffi_bytes_put(doc->out, c->b_anim_samplers.data, c->b_anim_samplers.size);
    doc->count[doc->depth] = (int)c->anim_sampler_num;
    niffi_json_end(doc);
    niffi_json_end(doc);
    niffi_json_end(doc);
    return niffi_bytes_ok(doc->out) ? 0 : -1;
}
