/* niff_n64_fit: make a model fit the N64 (`niff import --target n64`,
 * docs/n64.md): one uniform scale so that positions fit s16 at niff2nvf's
 * scale with the most precision, textures resized to powers of two that fit
 * TMEM in RGBA16, CI4 or CI8, and triangles ordered for the vertex buffer.
 * The pose is kept: every position and translation is multiplied by the
 * one model scale, so a pose of the result is the source's pose times it.
 *
 *   niff_n64_fit_opts o = {0};              // all-zero: niff2nvf's defaults
 *   niff_n64_fit_report r;
 *   if (niff_n64_fit(f, &o, &r, &err) != 0) ...;
 *   printf("scaled by %g\n", r.model_scale);
 */
#ifndef NIFF_N64_H
#define NIFF_N64_H

#include <stddef.h>
#include <stdint.h>

#include "niff/check.h"
#include "niff/niff.h"

#ifdef __cplusplus
extern "C" {
#endif

/* niff_n64_fit_opts.texture_format */
enum {
    NIFF_N64_TEX_AUTO = 0, /* per texture, the format that keeps the most detail */
    NIFF_N64_TEX_RGBA16,   /* 16-bit colour, 2048 texels */
    NIFF_N64_TEX_CI8,      /* 256-colour palette, 2048 texels */
    NIFF_N64_TEX_CI4       /* 16-colour palette, 4096 texels */
};

/* Orders the tri_num triangles of `tri` (3 vertex indices each, vertices
 * 0 .. vtx_num - 1 at `position`, 3 floats each) for a `cache`-entry vertex
 * buffer: writes the new order to `order` (order[k] = the triangle drawn
 * k-th). Returns 0, or -1 to keep the order. `user` is the options'. */
typedef int (*niff_n64_order_fn)(void *user, const uint32_t *tri, uint32_t tri_num,
                                 const float *position, uint32_t vtx_num, uint32_t cache,
                                 uint32_t *order);

enum {
    NIFF_N64_FIT_NO_TEXTURES = 1u << 0, /* leave the textures */
    NIFF_N64_FIT_NO_ORDER = 1u << 1     /* leave the triangle order */
};

/* All-zero means the defaults. */
typedef struct niff_n64_fit_opts {
    niff_n64_opts target;    /* niff2nvf's scale and vertex buffer (0: 20, 32) */
    double model_scale;      /* > 0: scale the model by this; 0: choose it */
    uint32_t texture_format; /* NIFF_N64_TEX_* */
    uint32_t flags;          /* NIFF_N64_FIT_* */
    niff_n64_order_fn order; /* NULL: the built-in greedy order */
    void *order_user;
    size_t max_alloc;         /* scratch bytes the fit may request; 0: NIFF_DEFAULT_MAX_ALLOC */
    niff_allocator allocator; /* scratch memory (the model's own comes from its arena) */
} niff_n64_fit_opts;

#define NIFF_N64_FIT_TEX_MAX 64

/* One TexImg as it was and as it became. */
typedef struct niff_n64_tex_fit {
    uint32_t tex_img;                 /* TexImgList index */
    uint32_t tex_num;                 /* Texs showing it */
    uint32_t width, height, tex_type; /* before (tex_type of its first Tex) */
    uint64_t bytes;                   /* TMEM bytes before */
    uint32_t new_width, new_height, new_tex_type;
    uint64_t new_bytes;
    uint32_t colours; /* distinct colours after (a CI palette's entries used) */
    double rms;       /* per-channel RMS difference from the source, 0..255 */
} niff_n64_tex_fit;

typedef struct niff_n64_fit_report {
    double model_scale;        /* what every position and translation was multiplied by */
    int scale_chosen;          /* 1: chosen for the most precision; 0: as given */
    double extent;             /* largest |coordinate| before, */
    double new_extent;         /* and after */
    double quantum;            /* 1 / scale: the step of positions in niff2nvf, in result units */
    uint64_t merged;           /* vertices that still merge at that step (W0802) */
    uint64_t loads, new_loads; /* vertex loads over every mesh before and after ordering */
    uint32_t tex_num;          /* TexImgs changed or kept (at most NIFF_N64_FIT_TEX_MAX listed) */
    niff_n64_tex_fit tex[NIFF_N64_FIT_TEX_MAX];
} niff_n64_fit_report;

/* Fits model f in place. Returns 0, or -1 with *err (E0206 options out of
 * range, E0204 out of memory; the model may then be partly changed). */
int niff_n64_fit(niff_file *f, const niff_n64_fit_opts *opts, niff_n64_fit_report *report,
                 niff_error *err);

#ifdef __cplusplus
}
#endif

#endif
