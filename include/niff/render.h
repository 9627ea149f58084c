/* A picture of a NIFF scene, drawn on the CPU (docs/render.md): the scene
 * the exporters gather (niff/view.h: meshes, materials, textures) posed at
 * a time (niff/eval.h), seen through one of the file's Cams or an automatic
 * 3/4 view, rasterised with a z-buffer into RGBA8. The same file and
 * options give the same pixels on every machine (x86-64 and big-endian
 * MIPS alike): the rasterizer's coverage is integer arithmetic, its
 * shading IEEE single precision without contraction.
 *
 *   niff_render_opts o = {0};                    // 640 x 480, frame 0, ...
 *   o.time = 12;
 *   niff_render *r = niff_render_scene(f, &o, &err);
 *   if (!r) { fprintf(stderr, "%s\n", err.message); return 1; }
 *   uint8_t *top_left = &r->rgba[0];            // row 0 is the top row
 *   printf("%u pixels drawn\n", (unsigned)r->pixels_drawn);
 *   niff_render_free(r);
 *
 * Conventions (glTF / OpenGL): right-handed, the camera looks down -Z with
 * +Y up, clip z in -1..1, NDC y = +1 at the top of the image. `view` maps
 * the world space of niff_pose (the space niff export writes; no axis is
 * changed) to eye space, `projection` eye to clip; both column-major:
 * element (row r, column c) is m[4 * c + r]. */
#ifndef NIFF_RENDER_H
#define NIFF_RENDER_H

#include <stddef.h>
#include <stdint.h>

#include "niff/eval.h"
#include "niff/niff.h"

#ifdef __cplusplus
extern "C" {
#endif

#define NIFF_RENDER_DEFAULT_WIDTH  640u
#define NIFF_RENDER_DEFAULT_HEIGHT 480u
#define NIFF_RENDER_MAX_SIDE       16384u /* width and height at most */

/* niff_render_opts.camera_mode */
enum {
    /* the file's first Cam that has an eye Obj, else NIFF_RENDER_CAMERA_AUTO */
    NIFF_RENDER_CAMERA_DEFAULT = 0,
    /* a 3/4 view from above (+X, +Y, +Z) framing the posed scene's bounds */
    NIFF_RENDER_CAMERA_AUTO = 1,
    NIFF_RENDER_CAMERA_CAM = 2, /* Cam `camera` of the file */
    /* the caller's `view` and `projection` (e.g. another picture's, or a
     * viewer's camera) */
    NIFF_RENDER_CAMERA_MATRICES = 3
};

/* niff_render_opts.shading */
enum {
    NIFF_RENDER_SHADING_MATERIAL = 0, /* the file's materials, textures and lights */
    NIFF_RENDER_SHADING_NORMALS = 1,  /* the world normal as colour, (n + 1) / 2 */
    NIFF_RENDER_SHADING_PARTS = 2,    /* each part kind its own colour (docs/render.md) */
    NIFF_RENDER_SHADING_WEIGHTS = 3   /* node `weight_node`'s weight, 0 blue .. 1 red */
};

typedef struct niff_render_opts {
    uint32_t width, height;         /* 0: NIFF_RENDER_DEFAULT_WIDTH / _HEIGHT */
    float time;                     /* the frame to pose at (niff_pose_set_time) */
    uint32_t camera_mode;           /* NIFF_RENDER_CAMERA_* */
    uint32_t camera;                /* Cam index for NIFF_RENDER_CAMERA_CAM */
    float view[16], projection[16]; /* NIFF_RENDER_CAMERA_MATRICES: column-major */
    /* where nothing is drawn, 8-bit RGBA; zero: transparent black */
    uint8_t background[4];
    uint32_t shading;     /* NIFF_RENDER_SHADING_* */
    uint32_t weight_node; /* node id (niff/eval.h) for NIFF_RENDER_SHADING_WEIGHTS */
    /* the pose to draw instead of the file's at `time` (its world matrices,
     * pose->time for shape animation); NULL: niff_render_scene poses it */
    const niff_pose *pose;
    uint32_t lod;             /* LOD level that keeps its geometry (niff_view_opts.lod) */
    niff_eval_opts eval;      /* MorphPart conventions; simd is always the portable level */
    size_t max_alloc;         /* bytes the scene may hold; 0: NIFF_DEFAULT_MAX_ALLOC */
    niff_allocator allocator; /* zero: the C library; the result keeps it */
} niff_render_opts;

typedef struct niff_render_note {
    char message[192];
} niff_render_note;

#define NIFF_RENDER_NOTE_MAX 64

typedef struct niff_render {
    uint32_t width, height;
    uint8_t *rgba; /* width * height * 4 bytes, row 0 the top row */
    float time;
    /* what was used: NIFF_RENDER_CAMERA_AUTO, _CAM or _MATRICES */
    uint32_t camera_mode;
    uint32_t camera;          /* the Cam used, NIFF_NONE for the automatic view */
    float view[16];           /* world to eye, column-major */
    float projection[16];     /* eye to clip, column-major */
    uint64_t triangles_drawn; /* triangles not culled that reach the image */
    uint64_t pixels_drawn;    /* pixels that something was drawn on */
    /* What was left out or approximated (the scene's notes, then the
     * renderer's): note_num kept (at most NIFF_RENDER_NOTE_MAX) of note_count. */
    uint32_t note_num, note_count;
    niff_render_note note[NIFF_RENDER_NOTE_MAX];
    niff_allocator allocator_; /* internal */
} niff_render;

/* Draws the scene of `f`. NULL with *err set when it cannot: no memory
 * (NIFF_E_OUT_OF_MEMORY, or NIFF_E_LIMIT_ALLOC past max_alloc), a size over
 * NIFF_RENDER_MAX_SIDE, a Cam or weight node that does not exist
 * (NIFF_E_RENDER_CAMERA, NIFF_E_RENDER_OPTION). A file it can read but not
 * wholly draw is drawn as far as it can be, with notes. */
niff_render *niff_render_scene(const niff_file *f, const niff_render_opts *opts, niff_error *err);

void niff_render_free(niff_render *r);

/* A PNG of a w x h RGBA8 image (row 0 the top row), through libspng.
 * Returns the bytes (from the C library: free() them) and their count, or
 * NULL with *err: NIFF_E_RENDER_NO_PNG when this build has no libspng,
 * NIFF_E_OUT_OF_MEMORY, NIFF_E_INVALID_ARGUMENT for an empty image. */
void *niff_render_png(const uint8_t *rgba, uint32_t w, uint32_t h, size_t *size, niff_error *err);

/* 1 when niff_render_png is built in. */
int niff_render_png_available(void);

#ifdef __cplusplus
}
#endif

#endif
