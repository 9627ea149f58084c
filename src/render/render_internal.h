/* Internals of the renderer (include/niff/render.h): render.c drives
 * (scene, pose, per-vertex shading, notes), camera.c makes the view and
 * projection matrices, raster.c clips, rasterises and samples textures.
 *
 * Determinism: this room is compiled with -ffp-contract=off (CMakeLists.txt),
 * coverage and the fill rule are integer arithmetic on positions snapped to
 * 1/16 pixel, and every float operation is IEEE single or double precision
 * in a fixed order, so x86-64 and big-endian MIPS give the same bytes. */
#ifndef NIFFI_RENDER_INTERNAL_H
#define NIFFI_RENDER_INTERNAL_H

#include <stdint.h>

#include "niff/render.h"
#include "niff/view.h"

/* Values a corner carries to the pixels: colour (RGBA 0..1) and S/T. */
#define NIFFI_VARY 6

typedef struct niffi_rvertex {
    float clip[4];
    float vary[NIFFI_VARY];
} niffi_rvertex;

/* How one triangle's pixels are finished. */
typedef struct niffi_rstate {
    const niff_view_image *image; /* NULL: no texture */
    uint32_t wrap_s, wrap_t, filter;
    uint32_t alpha_mode; /* NIFF_VIEW_ALPHA_* */
} niffi_rstate;

typedef struct niffi_target {
    uint32_t width, height;
    uint8_t *rgba;
    float *depth;
    uint8_t *drawn;
} niffi_target;

/* camera.c: the view and projection (column-major) for the options, the
 * camera's world axes for the default light. 0, or an error in *err. */
typedef struct niffi_camera {
    uint32_t mode;  /* NIFF_RENDER_CAMERA_AUTO or _CAM */
    uint32_t index; /* the Cam, NIFF_NONE for auto */
    float view[16], projection[16];
    float x[3], y[3], z[3]; /* camera axes in the world (z backwards) */
    float eye[3];
    int ortho;
} niffi_camera;

int niffi_render_camera(niff_render *r, const niff_view *scene, const niff_mat34 *world,
                        const niff_render_opts *o, niffi_camera *cam, niff_error *err);
/* The automatic view (NIFF_RENDER_CAMERA_AUTO). */
void niffi_render_auto_camera(const niff_view *scene, double aspect, niffi_camera *cam);

/* raster.c: draws one triangle (corners in clip space, colours already
 * lit); returns 1 when some part of it lies in the image. */
int niffi_raster_tri(niffi_target *t, const niffi_rvertex v[3], const niffi_rstate *st);

/* render.c */
void niffi_render_note(niff_render *r, const char *fmt, ...)
#if defined(__GNUC__) || defined(__clang__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

#endif
