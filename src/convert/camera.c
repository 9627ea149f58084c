/* Cams placed and their lenses (convert/camera.h). */
#include "convert/camera.h"
#include "util/vec3.h"

#include <math.h>
#include <string.h>

static void world_pos(const niff_mat34 *w, float p[3])
{
    for (int i = 0; i < 3; i++) p[i] = w->m[i][3];
}

static void world_axes(float x[3], float y[3], float z[3])
{
    static const float ax[3] = {1, 0, 0}, ay[3] = {0, 1, 0}, az[3] = {0, 0, 1};
    memcpy(x, ax, sizeof ax);
    memcpy(y, ay, sizeof ay);
    memcpy(z, az, sizeof az);
}

/* The eye Obj's columns, Gram-Schmidt from z (its backwards axis) then y. */
static int orientation(const niff_mat34 *w, float x[3], float y[3], float z[3])
{
    for (int i = 0; i < 3; i++) {
        y[i] = w->m[i][1];
        z[i] = w->m[i][2];
    }
    if (!niffi_unit3f(z, 1e-12f)) return 0;
    niffi_cross3f(y, z, x);
    if (!niffi_unit3f(x, 1e-12f)) return 0;
    niffi_cross3f(z, x, y);
    return 1;
}

int niffi_cam_up_is_point(const float eye[3], const float back[3], const float up[3])
{
    float rel[3];
    niffi_sub3f(up, eye, rel);
    const float *z = back, *u = up;
    double cu = fabs((double)u[0] * z[0] + (double)u[1] * z[1] + (double)u[2] * z[2]) /
                (sqrt((double)u[0] * u[0] + (double)u[1] * u[1] + (double)u[2] * u[2]) + 1e-300);
    double cr = fabs((double)rel[0] * z[0] + (double)rel[1] * z[1] + (double)rel[2] * z[2]) /
                (sqrt((double)rel[0] * rel[0] + (double)rel[1] * rel[1] + (double)rel[2] * rel[2]) +
                 1e-300);
    return cr < cu;
}

/* The camera sits at the eye Obj and looks at the look-at Obj; its up is
 * the up Obj's position read as a direction (creators 2 and 3: the up Obj
 * at (0, 1, 0)) or as the eye plus the direction (creator 5), whichever is
 * nearer perpendicular to the view, as niff_pose reads it for billboards
 * facing the camera (docs/eval.md). */
int niffi_cam_frame(const niff_file *f, const niff_cam *cam, const niff_mat34 *world, float eye[3],
                    float x[3], float y[3], float z[3])
{
    uint32_t n = f->obj_list.obj_num;
    float at[3], up[3] = {0, 1, 0};
    world_axes(x, y, z);
    eye[0] = eye[1] = eye[2] = 0;
    if (cam->cam_eye_obj >= n) return NIFFI_CAM_NO_EYE;
    world_pos(&world[cam->cam_eye_obj], eye);
    if (cam->cam_lookat_obj >= n) {
        if (orientation(&world[cam->cam_eye_obj], x, y, z)) return NIFFI_CAM_ORIENTATION;
        world_axes(x, y, z);
        return NIFFI_CAM_EYE_ONLY;
    }
    world_pos(&world[cam->cam_lookat_obj], at);
    niffi_sub3f(eye, at, z); /* -forward */
    if (!niffi_unit3f(z, 1e-12f)) {
        world_axes(x, y, z);
        return NIFFI_CAM_EYE_ONLY;
    }
    if (cam->cam_up_obj < n) {
        float u[3], rel[3];
        world_pos(&world[cam->cam_up_obj], u);
        niffi_sub3f(u, eye, rel);
        memcpy(up, niffi_cam_up_is_point(eye, z, u) ? rel : u, sizeof up);
    }
    niffi_cross3f(up, z, x);
    if (!niffi_unit3f(x, 1e-12f)) {
        float alt[3] = {0, 1, 0};
        if (fabsf(z[1]) > 0.9f) alt[1] = 0, alt[2] = 1;
        niffi_cross3f(alt, z, x);
        if (!niffi_unit3f(x, 1e-12f)) {
            world_axes(x, y, z);
            return NIFFI_CAM_EYE_ONLY;
        }
    }
    niffi_cross3f(z, x, y);
    return NIFFI_CAM_LOOK_AT;
}

void niffi_cam_lens_of(const niff_cam *cam, niffi_cam_lens *out)
{
    float znear = cam->cam_near_clip, zfar = cam->cam_far_clip;
    memset(out, 0, sizeof *out);
    if (!(znear > 0) || !isfinite(znear)) znear = zfar > 0 && isfinite(zfar) ? zfar * 1e-4f : 0.01f;
    out->znear = znear;
    if (cam->cam_aspect > 0 && isfinite(cam->cam_aspect)) out->aspect = cam->cam_aspect;
    if (cam->cam_type == 1) {
        float xm = fabsf(cam->cam_right_clip - cam->cam_left_clip) / 2;
        float ym = fabsf(cam->cam_top_clip - cam->cam_bottom_clip) / 2;
        if (!(xm > 0) || !isfinite(xm)) xm = 1;
        if (!(ym > 0) || !isfinite(ym)) ym = 1;
        if (!(zfar > znear) || !isfinite(zfar)) zfar = znear + 1;
        out->ortho = 1;
        out->xmag = xm;
        out->ymag = ym;
        out->zfar = zfar;
        return;
    }
    out->yfov = cam->cam_fovy * 3.14159265358979f / 180.0f;
    if (!(out->yfov > 0) || !(out->yfov < 3.1f)) {
        out->yfov_default = 1;
        out->yfov = 0.785398163f;
    }
    out->zfar = zfar > znear && isfinite(zfar) ? zfar : 0;
}
