/* Internals of the NVF writer (include/niff/nvf.h, docs/nvf.md): nvf.c runs
 * the conversion and writes the node graph, geom.c the drawable chunks
 * (GEOM, MTRL, SHAP, TXTR, TXIM), out.c the container. */
#ifndef NIFFI_NVF_INTERNAL_H
#define NIFFI_NVF_INTERNAL_H

#include <stdint.h>

#include "niff/eval.h"
#include "niff/nvf.h"
#include "niff/view.h"
#include "nvf/out.h"

/* NVF's fixed numbers (spec/nvf-format.md §2; docs/nvf.md). */
#define NVF_SEGMENT_VTX       5u
#define NVF_SEGMENT_IMAGE     6u
#define NVF_SHAP_GROUP        4u
#define NVF_SHAP_CULL_FRONT   0x01u
#define NVF_SHAP_CULL_BACK    0x02u
#define NVF_SHAP_ZBUFFER      0x04u
#define NVF_SHAP_VTX_ALPHA    0x08u
#define NVF_SHAP_VTX_COLOR    0x10u
#define NVF_RM_OPA_SURF       0x2078u /* AA_EN Z_CMP Z_UPD IM_RD ALPHA_CVG_SEL */
#define NVF_RM_XLU_SURF       0x49d8u /* AA_EN Z_CMP IM_RD CLR_ON_CVG CVG_DST_WRAP ZMODE_XLU FORCE_BL */
#define NVF_CC_COMBINED       0u
#define NVF_CC_TEX0           1u
#define NVF_CC_PRIM           3u
#define NVF_CC_SHADE          4u
#define NVF_CC_ONE            6u /* alpha 1.0 */
#define NVF_CC_COLOR_ZERO     31u
#define NVF_CC_ALPHA_ZERO     7u
#define NVF_TEX_FMT_RGBA16    5u
#define NVF_TEX_FILTER_BILERP 1u
#define NVF_TEX_CLAMP         2u
#define NVF_TEX_MIRROR        1u
#define NVF_VTXI_CONSTANT     0u /* a VTXI table's interpolation */
#define NVF_VTXI_LINEAR       1u
#define NVF_PCAM_ALL_GROUPS   0xffffffffu /* a PCAM's group mask: every SHAP group */

/* The writer's state. */
typedef struct nvf_cv {
    const niff_file *f;
    niff_nvf_opts o;
    const niff_allocator *al;
    niff_nvf_result *res;
    niff_error *err;
    int failed;
    nvfo out;
    niff_pose *pose;
    niff_view *view;
    uint32_t node_num;            /* NIFF nodes (niff/eval.h ids) */
    uint32_t frame_num;           /* frames 0 .. frame_num-1 are sampled */
    niff_local_transform *sample; /* frame_num * node_num */
    uint32_t flot_time, flot_index;
    uint32_t *tap;       /* per node id: its XFMI, NIFF_NONE */
    uint32_t *mtrl;      /* per view material: its MTRL, NIFF_NONE until written */
    uint32_t *txtr;      /* per view texture */
    uint32_t *ltst;      /* per Light: its LTST, NIFF_NONE */
    float *max_scale;    /* per node: its world matrix's largest axis over the frames */
    niff_mat34 *world;   /* frame_num * node_num: every node's world matrix per frame */
    float vtx_mul;       /* GEOM coordinates are stored times this (geom.c) */
    uint32_t origin_tap; /* an XFMI at the world origin (envelope.c), NIFF_NONE until needed */
} nvf_cv;

void nvf_fail(nvf_cv *c, niff_code code, const char *path, const char *fmt, ...)
#if defined(__GNUC__) || defined(__clang__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
void nvf_note(nvf_cv *c, const char *fmt, ...)
#if defined(__GNUC__) || defined(__clang__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* A Vtx as NVF stores it (14 bytes): s16 coordinates, normal or RGBA, S/T. */
typedef struct nvf_vtx {
    int32_t x, y, z;
    uint8_t cn[4];
    int32_t s, t;
} nvf_vtx;

/* Vertex i of mesh m as a Vtx at NIFF position pos (normal nrm, NULL for
 * none), S/T for a tw x th texture (0: none). -1 (failed) when out of range. */
int nvf_vtx14(nvf_cv *c, const niff_view_mesh *m, const niff_view_material *vm, uint32_t i,
              const float *pos, const float *nrm, uint32_t tw, uint32_t th, nvf_vtx *v);
void nvf_vtx_st(const niff_view_mesh *m, uint32_t i, uint32_t tw, uint32_t th, int32_t *s,
                int32_t *t);
void nvf_put_vtx(nvf_cv *c, const nvf_vtx *v);
/* The TMEM size of view texture t (written already). */
void nvf_texture_size(nvf_cv *c, uint32_t t, uint32_t *w, uint32_t *h);

/* The ENVG (and its EVVN / EVVC) of primitive `pi` of envelope mesh m,
 * named base.ENVG; NIFF_NONE when failed. */
uint32_t nvf_envelope(nvf_cv *c, const niff_view_mesh *m, uint32_t pi, const char *base);

/* A transform chain's channels, one node each. */
typedef enum { CH_TRANSLATE, CH_ROT_X, CH_ROT_Y, CH_ROT_Z, CH_SCALE, CH_UNIQUE } channel;

/* Channel ch of local transform l (translation x scale), 1 or 3 floats. */
void nvf_channel_value(const niff_local_transform *l, channel ch, float *v, float scale);
uint32_t nvf_channel_width(channel ch);

/* The function (FNCC / FNCL / FNCH, anim.c) of channel ch of node `node`
 * from its NIFF keys, when they map exactly onto the runtime's curves;
 * NIFF_NONE (nothing written) when they do not. */
uint32_t nvf_key_function(nvf_cv *c, uint32_t node, channel ch);
/* Whether node's animation is a NIFF 1.0 FULL one (a key every frame, which
 * per-frame linear keys give exactly). */
int nvf_full_anim(nvf_cv *c, uint32_t node);

/* Cameras (camera.c): nvf_camera_taps marks the Objs the Cams read as
 * wanting an XFMI (before the hierarchy is written), nvf_cameras writes a
 * PCAM chain per perspective Cam. */
void nvf_camera_taps(nvf_cv *c);
void nvf_cameras(nvf_cv *c);

/* The SHAPs of view mesh `m` (one per primitive), appended to kids. */
void nvf_mesh_shapes(nvf_cv *c, const niff_view_mesh *m, nvfo_u32s *kids);

#endif
