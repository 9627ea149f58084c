/* A Cam as a viewer places it (shared by the glTF exporter's cameras and the
 * renderer, so both see the same camera): where it sits and which way it
 * looks in a pose, and its lens with the fallbacks for values that are no
 * lens (docs/export.md, "Cameras and lights"). */
#ifndef NIFFI_CAMERA_H
#define NIFFI_CAMERA_H

#include "niff/eval.h"
#include "niff/model.h"

/* niffi_cam_frame's result: how the camera's axes were found. */
enum {
    NIFFI_CAM_NO_EYE = 0,     /* no eye Obj: at the origin, axes the world's */
    NIFFI_CAM_EYE_ONLY = 1,   /* at the eye; its look-at Obj is on it: axes the world's */
    NIFFI_CAM_LOOK_AT = 2,    /* at the eye looking at the look-at Obj, up from the up Obj */
    NIFFI_CAM_ORIENTATION = 3 /* no look-at Obj: the eye Obj's own orientation */
};

/* The camera of Cam `cam` in the pose `world` (niff_pose's node matrices):
 * its position and its axes, right-handed and unit length: x right, y up, z
 * backwards (it looks along -z, as a glTF camera). For
 * NIFFI_CAM_ORIENTATION the axes are the eye Obj's matrix columns made
 * orthonormal (the glTF exporter decomposes the matrix instead). */
int niffi_cam_frame(const niff_file *f, const niff_cam *cam, const niff_mat34 *world, float eye[3],
                    float x[3], float y[3], float z[3]);

/* Whether the up Obj's world position `up` reads as a point (the up is
 * up - eye) rather than as a direction, for a camera at `eye` whose
 * backwards axis is `back`: the reading nearer perpendicular to the view. */
int niffi_cam_up_is_point(const float eye[3], const float back[3], const float up[3]);

typedef struct niffi_cam_lens {
    int ortho;         /* cam_type 1 */
    float yfov;        /* perspective: radians (45 degrees where cam_fovy is none) */
    int yfov_default;  /* cam_fovy was no field of view */
    float aspect;      /* cam_aspect, 0 where it is none */
    float znear, zfar; /* zfar 0: none (perspective: infinite) */
    float xmag, ymag;  /* orthographic: half the clip rectangle */
} niffi_cam_lens;

void niffi_cam_lens_of(const niff_cam *cam, niffi_cam_lens *out);

#endif
