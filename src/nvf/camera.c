/* NIFF Cams as NVF cameras (docs/nvf.md, "Cameras"): a PCAM under the
 * transforms that place it, fed by REFR from the Cam's Objs' XFMI taps. A Cam
 * with an eye and a look-at Obj is a root POSC (the eye's world position) ->
 * DRUC (X towards the look-at Obj, Y towards the up point) -> PCAM, the
 * chain stage.nvf has; the up point is the up Obj itself or, where its
 * position reads as a direction (convert/camera.h), the eye plus it, which
 * an XLAT under the POSC gives. A Cam without a look-at Obj takes its eye
 * Obj's orientation (ORIC) turned so that X is the eye's -Z; one without an
 * eye Obj sits at the origin looking down -Z. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "convert/camera.h"
#include "convert/view_internal.h"
#include "nvf/nvf_internal.h"

/* The Cam's Obj `obj` as a node id whose XFMI the camera reads, or
 * NIFF_NONE. */
static uint32_t cam_obj(nvf_cv *c, uint32_t obj)
{
    return obj < c->f->obj_list.obj_num && obj < c->node_num ? obj : NIFF_NONE;
}

void nvf_camera_taps(nvf_cv *c)
{
    const niff_cam_list *cl = &c->f->cam_list;
    for (uint32_t i = 0; i < cl->cam_num; i++) {
        const niff_cam *cam = &cl->cam[i];
        if (cam->cam_type == 1u) continue;
        uint32_t eye = cam_obj(c, cam->cam_eye_obj), at = cam_obj(c, cam->cam_lookat_obj);
        uint32_t up = cam_obj(c, cam->cam_up_obj);
        if (eye == NIFF_NONE) continue;
        c->tap[eye] = 0;
        if (at != NIFF_NONE) {
            c->tap[at] = 0;
            if (up != NIFF_NONE) c->tap[up] = 0;
        }
    }
}

static void pos(const niff_mat34 *w, float p[3])
{
    for (int k = 0; k < 3; k++) p[k] = w->m[k][3];
}

/* One node with a zero vector of `n` floats and children `kids`. */
static uint32_t vec_node(nvf_cv *c, const char *type, const char *name, const float *v, uint32_t n,
                         const uint32_t *kids, uint32_t kid_num)
{
    uint32_t node = nvfo_begin(&c->out, type, name);
    nvfo_f32s(&c->out, v, n);
    nvfo_nodes(&c->out, kids, kid_num);
    nvfo_end(&c->out);
    return node;
}

void nvf_cameras(nvf_cv *c)
{
    const niff_cam_list *cl = &c->f->cam_list;
    static const float zero[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    for (uint32_t i = 0; i < cl->cam_num && !c->failed; i++) {
        const niff_cam *cam = &cl->cam[i];
        if (cam->cam_type == 1u) {
            nvf_note(c, "Cam %u is orthographic: left out (PCAM is a perspective camera)",
                     (unsigned)i);
            continue;
        }
        const char *cn = niff_view_name(c->f, cam->cam_name_index);
        char base[160], name[200];
        if (cn && *cn)
            snprintf(base, sizeof base, "%s", cn);
        else
            snprintf(base, sizeof base, "Cam%u", (unsigned)i);
        snprintf(name, sizeof name, "%s.PCAM", base);
        uint32_t pcam = nvfo_begin(&c->out, "PCAM", name);
        nvfo_f32(&c->out, cam->cam_fovy);
        nvfo_f32(&c->out, cam->cam_aspect);
        nvfo_f32(&c->out, cam->cam_near_clip * c->o.scale);
        nvfo_f32(&c->out, cam->cam_far_clip * c->o.scale);
        float tan_clip[4] = {cam->cam_left_clip, cam->cam_right_clip, cam->cam_top_clip,
                             cam->cam_bottom_clip};
        nvfo_f32s(&c->out, tan_clip, 4);
        nvfo_u32(&c->out, NVF_PCAM_ALL_GROUPS);
        nvfo_end(&c->out);

        uint32_t eye = cam_obj(c, cam->cam_eye_obj), at = cam_obj(c, cam->cam_lookat_obj);
        uint32_t up = cam_obj(c, cam->cam_up_obj);
        const float quarter = 1.57079632679f; /* X becomes the parent's -Z */
        uint32_t top;
        if (eye == NIFF_NONE) {
            snprintf(name, sizeof name, "%s.ROTY", base);
            top = vec_node(c, "ROTY", name, &quarter, 1, &pcam, 1);
        } else if (at == NIFF_NONE) {
            snprintf(name, sizeof name, "%s.ROTY", base);
            uint32_t ry = vec_node(c, "ROTY", name, &quarter, 1, &pcam, 1);
            snprintf(name, sizeof name, "%s.ORIC", base);
            uint32_t oric = vec_node(c, "ORIC", name, zero, 9, &ry, 1);
            nvfo_ref_add(&c->out, 0, 9, oric, 0, 0, NVFO_TAP_BIT | eye, 3, 0);
            snprintf(name, sizeof name, "%s.POSC", base);
            top = vec_node(c, "POSC", name, zero, 3, &oric, 1);
            nvfo_ref_add(&c->out, 0, 3, top, 0, 0, NVFO_TAP_BIT | eye, 2, 0);
        } else {
            /* the up point: the up Obj's tap, or an XLAT (the up Obj's
             * position, or +Y without one) under the eye's position */
            uint32_t kids[2], kid_num = 0, up_src = NIFF_NONE;
            float e[3], a[3], u[3], back[3];
            pos(&c->pose->world[eye], e);
            pos(&c->pose->world[at], a);
            for (int k = 0; k < 3; k++) back[k] = e[k] - a[k];
            if (up != NIFF_NONE) pos(&c->pose->world[up], u);
            if (up != NIFF_NONE && niffi_cam_up_is_point(e, back, u)) {
                up_src = NVFO_TAP_BIT | up;
            } else {
                float y[3] = {0, 1, 0};
                snprintf(name, sizeof name, "%s.up.XFMI", base);
                up_src = nvfo_begin(&c->out, "XFMI", name);
                nvfo_end(&c->out);
                snprintf(name, sizeof name, "%s.up.XLAT", base);
                kids[kid_num++] = vec_node(c, "XLAT", name, y, 3, &up_src, 1);
                if (up != NIFF_NONE)
                    nvfo_ref_add(&c->out, 0, 3, kids[kid_num - 1], 0, 0, NVFO_TAP_BIT | up, 2, 0);
            }
            snprintf(name, sizeof name, "%s.DRUC", base);
            uint32_t druc = vec_node(c, "DRUC", name, zero, 6, &pcam, 1);
            nvfo_ref_add(&c->out, 0, 3, druc, 0, 0, NVFO_TAP_BIT | at, 2, 0);
            nvfo_ref_add(&c->out, 0, 3, druc, 1, 0, up_src, 2, 0);
            kids[kid_num++] = druc;
            snprintf(name, sizeof name, "%s.POSC", base);
            top = vec_node(c, "POSC", name, zero, 3, kids, kid_num);
            nvfo_ref_add(&c->out, 0, 3, top, 0, 0, NVFO_TAP_BIT | eye, 2, 0);
        }
        nvfo_root(&c->out, top);
    }
}
