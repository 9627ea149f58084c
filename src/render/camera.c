/* The camera of a picture (render_internal.h): one of the file's Cams,
 * placed as the glTF exporter places it (convert/camera.h), or the
 * automatic 3/4 view that frames the posed scene. The matrices are made in
 * double and kept in float; the rasterizer uses the float ones, the same
 * that --json prints. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "convert/camera.h"
#include "render/render_internal.h"
#include "util/error.h"

/* The automatic view: from above the +X +Z quadrant (azimuth 45 degrees,
 * elevation 30), vertical field of view 40 degrees, the scene filling the
 * picture but for a margin of 5 % on its longer side. */
#define AUTO_YFOV_DEG  40.0
#define AUTO_MARGIN    1.05
#define AUTO_ELEVATION 30.0
#define PI             3.14159265358979323846

static void look(niffi_camera *c, const double eye[3], const double x[3], const double y[3],
                 const double z[3])
{
    const double *ax[3] = {x, y, z};
    memset(c->view, 0, sizeof c->view);
    for (int r = 0; r < 3; r++) {
        for (int k = 0; k < 3; k++) c->view[4 * k + r] = (float)ax[r][k];
        c->view[12 + r] = (float)-(ax[r][0] * eye[0] + ax[r][1] * eye[1] + ax[r][2] * eye[2]);
        c->x[r] = (float)x[r];
        c->y[r] = (float)y[r];
        c->z[r] = (float)z[r];
        c->eye[r] = (float)eye[r];
    }
    c->view[15] = 1;
}

/* zfar 0: infinitely far. */
static void perspective(niffi_camera *c, double yfov, double aspect, double znear, double zfar)
{
    double f = 1.0 / tan(yfov / 2);
    memset(c->projection, 0, sizeof c->projection);
    c->projection[0] = (float)(f / aspect);
    c->projection[5] = (float)f;
    c->projection[11] = -1;
    if (zfar > znear) {
        c->projection[10] = (float)((zfar + znear) / (znear - zfar));
        c->projection[14] = (float)(2 * zfar * znear / (znear - zfar));
    } else {
        c->projection[10] = -1;
        c->projection[14] = (float)(-2 * znear);
    }
    c->ortho = 0;
}

static void orthographic(niffi_camera *c, double xmag, double ymag, double znear, double zfar)
{
    memset(c->projection, 0, sizeof c->projection);
    c->projection[0] = (float)(1 / xmag);
    c->projection[5] = (float)(1 / ymag);
    c->projection[10] = (float)(2 / (znear - zfar));
    c->projection[14] = (float)((zfar + znear) / (znear - zfar));
    c->projection[15] = 1;
    c->ortho = 1;
}

/* ------------------------------------------------------------ automatic */

/* The area of the triangles that face direction d (seen from far along d),
 * as the Shapes cull them: both faces count where nothing is culled. */
static double facing_area(const niff_view *s, const double d[3])
{
    double sum = 0;
    for (uint32_t i = 0; i < s->mesh_num; i++) {
        const niff_view_mesh *m = &s->mesh[i];
        for (uint32_t q = 0; q < m->prim_num; q++) {
            const niff_view_material *sm = &s->material[m->prim[q].material];
            for (uint32_t t = 0; t < m->prim[q].tri_num; t++) {
                const uint32_t *idx = &m->prim[q].index[3 * (size_t)t];
                const float *p0 = &m->posed_position[3 * (size_t)idx[0]];
                const float *p1 = &m->posed_position[3 * (size_t)idx[1]];
                const float *p2 = &m->posed_position[3 * (size_t)idx[2]];
                double a[3], b[3], n[3];
                for (int k = 0; k < 3; k++) {
                    a[k] = (double)p1[k] - p0[k];
                    b[k] = (double)p2[k] - p0[k];
                }
                n[0] = a[1] * b[2] - a[2] * b[1];
                n[1] = a[2] * b[0] - a[0] * b[2];
                n[2] = a[0] * b[1] - a[1] * b[0];
                double f = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
                if (!isfinite(f)) continue;
                if (sm->double_sided)
                    sum += fabs(f);
                else if (sm->cull_front ? f < 0 : f > 0)
                    sum += fabs(f);
            }
        }
    }
    return sum;
}

void niffi_render_auto_camera(const niff_view *s, double aspect, niffi_camera *c)
{
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0}, center[3], eye[3];
    int any = 0;
    for (uint32_t i = 0; i < s->mesh_num; i++) {
        const niff_view_mesh *m = &s->mesh[i];
        for (uint32_t v = 0; v < m->vtx_num; v++) {
            const float *p = &m->posed_position[3 * (size_t)v];
            if (!isfinite(p[0]) || !isfinite(p[1]) || !isfinite(p[2])) continue;
            for (int k = 0; k < 3; k++) {
                if (!any || p[k] < lo[k]) lo[k] = p[k];
                if (!any || p[k] > hi[k]) hi[k] = p[k];
            }
            any = 1;
        }
    }
    for (int k = 0; k < 3; k++) center[k] = (lo[k] + hi[k]) / 2;
    memset(c, 0, sizeof *c);
    /* the first of the eight 3/4 directions (four sides, from above, then
     * from below) that sees at least half the front-facing area the best
     * one sees: a closed model is seen from +X +Y +Z, a plane from its front */
    static const double azimuth[4] = {45, 225, 135, 315};
    double score[8], best = 0, z[3];
    for (int k = 0; k < 8; k++) {
        double el = (k < 4 ? AUTO_ELEVATION : -AUTO_ELEVATION) * PI / 180;
        double az = azimuth[k % 4] * PI / 180;
        double d[3] = {cos(el) * sin(az), sin(el), cos(el) * cos(az)};
        score[k] = facing_area(s, d);
        if (score[k] > best) best = score[k];
    }
    int pick = 0;
    while (pick < 7 && !(score[pick] >= 0.5 * best)) pick++;
    {
        double el = (pick < 4 ? AUTO_ELEVATION : -AUTO_ELEVATION) * PI / 180;
        double az = azimuth[pick % 4] * PI / 180;
        z[0] = cos(el) * sin(az);
        z[1] = sin(el);
        z[2] = cos(el) * cos(az);
    }
    double x[3] = {z[2], 0, -z[0]}; /* (0, 1, 0) x z */
    double xl = sqrt(x[0] * x[0] + x[2] * x[2]);
    x[0] /= xl;
    x[2] /= xl;
    double y[3] = {z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]};
    double ty = tan(AUTO_YFOV_DEG * PI / 360), tx = ty * aspect;
    /* the distance from the centre at which every vertex is in the picture */
    double dist = 0, zmax = 0, zmin = 0;
    int first = 1;
    for (uint32_t i = 0; i < s->mesh_num; i++) {
        const niff_view_mesh *m = &s->mesh[i];
        for (uint32_t v = 0; v < m->vtx_num; v++) {
            const float *p = &m->posed_position[3 * (size_t)v];
            if (!isfinite(p[0]) || !isfinite(p[1]) || !isfinite(p[2])) continue;
            double d[3] = {p[0] - center[0], p[1] - center[1], p[2] - center[2]};
            double cx = d[0] * x[0] + d[1] * x[1] + d[2] * x[2];
            double cy = d[0] * y[0] + d[1] * y[1] + d[2] * y[2];
            double cz = d[0] * z[0] + d[1] * z[1] + d[2] * z[2];
            double need = cz + AUTO_MARGIN * fmax(fabs(cx) / tx, fabs(cy) / ty);
            if (first || need > dist) dist = need;
            if (first || cz > zmax) zmax = cz;
            if (first || cz < zmin) zmin = cz;
            first = 0;
        }
    }
    double size = fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2]));
    if (!(size > 0) || !isfinite(size)) size = 1;
    if (!(dist > 0) || !isfinite(dist)) dist = size;
    for (int k = 0; k < 3; k++) eye[k] = center[k] + dist * z[k];
    look(c, eye, x, y, z);
    /* near and far around the scene's depths, with room to spare */
    double znear = (dist - zmax) * 0.5, zfar = (dist - zmin) * 1.5 + size * 0.01;
    if (!(znear > zfar * 1e-4)) znear = zfar * 1e-4;
    perspective(c, AUTO_YFOV_DEG * PI / 180, aspect, znear, zfar);
    c->mode = NIFF_RENDER_CAMERA_AUTO;
    c->index = NIFF_NONE;
}

/* ------------------------------------------------------------ the file's Cams */

static void cam_camera(niff_render *r, const niff_file *f, uint32_t index, const niff_mat34 *world,
                       double aspect, niffi_camera *c)
{
    const niff_cam *cam = &f->cam_list.cam[index];
    float eye[3], x[3], y[3], z[3];
    niffi_cam_lens lens;
    int kind = niffi_cam_frame(f, cam, world, eye, x, y, z);
    double de[3], dx[3], dy[3], dz[3];
    for (int k = 0; k < 3; k++) de[k] = eye[k], dx[k] = x[k], dy[k] = y[k], dz[k] = z[k];
    look(c, de, dx, dy, dz);
    if (kind == NIFFI_CAM_NO_EYE)
        niffi_render_note(r, "Cam %u has no eye Obj: placed at the origin looking down -Z",
                          (unsigned)index);
    niffi_cam_lens_of(cam, &lens);
    if (lens.yfov_default)
        niffi_render_note(r, "Cam %u: cam_fovy %g is not a field of view: 45 degrees used",
                          (unsigned)index, (double)cam->cam_fovy);
    if (lens.aspect > 0 && fabs(lens.aspect - aspect) > 0.01 * aspect)
        niffi_render_note(r,
                          "Cam %u: aspect %g drawn at the picture's %g (the vertical extent "
                          "kept)",
                          (unsigned)index, (double)lens.aspect, aspect);
    if (lens.ortho)
        orthographic(c, (double)lens.ymag * aspect, lens.ymag, lens.znear, lens.zfar);
    else
        perspective(c, lens.yfov, aspect, lens.znear, lens.zfar);
    c->mode = NIFF_RENDER_CAMERA_CAM;
    c->index = index;
}

int niffi_render_camera(niff_render *r, const niff_view *s, const niff_mat34 *world,
                        const niff_render_opts *o, niffi_camera *c, niff_error *err)
{
    const niff_file *f = s->file;
    double aspect = (double)r->width / r->height;
    memset(c, 0, sizeof *c);
    if (o->camera_mode == NIFF_RENDER_CAMERA_MATRICES) {
        /* the eye and axes from the view's inverse (a rotation and a move) */
        memcpy(c->view, o->view, sizeof c->view);
        memcpy(c->projection, o->projection, sizeof c->projection);
        for (int k = 0; k < 3; k++) {
            c->x[k] = o->view[4 * k];
            c->y[k] = o->view[4 * k + 1];
            c->z[k] = o->view[4 * k + 2];
        }
        for (int k = 0; k < 3; k++)
            c->eye[k] = -(c->x[k] * o->view[12] + c->y[k] * o->view[13] + c->z[k] * o->view[14]);
        c->ortho = o->projection[3] == 0 && o->projection[7] == 0 && o->projection[11] == 0;
        c->mode = NIFF_RENDER_CAMERA_MATRICES;
        c->index = NIFF_NONE;
        return 0;
    }
    if (o->camera_mode == NIFF_RENDER_CAMERA_CAM) {
        if (o->camera >= f->cam_list.cam_num) {
            char msg[96];
            if (f->cam_list.cam_num == 0)
                snprintf(msg, sizeof msg, "Cam %u asked for, but the file has no Cam",
                         (unsigned)o->camera);
            else
                snprintf(msg, sizeof msg, "Cam %u asked for, but the file has %u (0-%u)",
                         (unsigned)o->camera, (unsigned)f->cam_list.cam_num,
                         (unsigned)f->cam_list.cam_num - 1);
            niffi_error_set(err, NIFF_E_RENDER_CAMERA, 0, 0, "", "%s", msg);
            return -1;
        }
        cam_camera(r, f, o->camera, world, aspect, c);
        return 0;
    }
    if (o->camera_mode == NIFF_RENDER_CAMERA_DEFAULT) {
        for (uint32_t i = 0; i < f->cam_list.cam_num; i++)
            if (f->cam_list.cam[i].cam_eye_obj < f->obj_list.obj_num) {
                cam_camera(r, f, i, world, aspect, c);
                return 0;
            }
        if (f->cam_list.cam_num)
            niffi_render_note(r, "no Cam has an eye Obj: the automatic view is used");
    }
    niffi_render_auto_camera(s, aspect, c);
    return 0;
}
