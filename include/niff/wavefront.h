/* The posed scene as Wavefront OBJ: every mesh of a posed niff_view (its
 * TriGroups, ClusterShapes and Envelopes), with a material library (.mtl)
 * and the textures as PNG files beside it. The writer fills memory; the
 * caller writes the files (the niff tool: `niff pose -o OUT.obj`).
 *
 *   niff_view *v = niff_view_create(f, NULL, &err);
 *   niff_view_pose(v, pose->world, frame);
 *   niff_wavefront_opts o = {0};
 *   o.mtl_name = "out.mtl"; o.image_prefix = "out_"; o.comment = "niff pose f.niff";
 *   niff_wavefront *obj = niff_wavefront_export(v, &o, &err);
 *   for (uint32_t i = 0; i < obj->file_num; i++)  // file[0]: the OBJ, then MTL, PNGs
 *       write(obj->file[i].name, obj->file[i].data, obj->file[i].size);
 *   niff_wavefront_free(obj);
 *
 * The OBJ (docs/export.md): a comment, `mtllib`, then per mesh `o NAME`, its
 * positions (`v x y z`, and `r g b` when its material uses vertex colours),
 * texture coordinates (`vt s t`, as stored: OBJ's origin is the lower left,
 * as NIFF's), normals (`vn`), and per material `usemtl` and its faces `f
 * v/vt/vn`. Positions are numbered per part vertex, texture coordinates per
 * StGroup entry and normals per vertex normal (then triangle normals), each
 * in part order, so corners that name the same vertex share its `v`.
 * Numbers are %.6f, never -0.000000. */
#ifndef NIFF_WAVEFRONT_H
#define NIFF_WAVEFRONT_H

#include <stddef.h>
#include <stdint.h>

#include "niff/niff.h"
#include "niff/view.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
    NIFF_WAVEFRONT_NO_MATERIALS = 1u << 0, /* no mtllib / usemtl and no MTL file (nor images) */
    NIFF_WAVEFRONT_NO_IMAGES = 1u << 1,    /* no PNG files (the MTL names no map_Kd) */
    NIFF_WAVEFRONT_ONE_ENVELOPE = 1u << 2  /* only the meshes of Envelope opts.envelope */
};

typedef struct niff_wavefront_opts {
    uint32_t flags;
    uint32_t envelope;        /* with NIFF_WAVEFRONT_ONE_ENVELOPE */
    const char *mtl_name;     /* the MTL's file name, as mtllib names it (NULL: "scene.mtl") */
    const char *image_prefix; /* PNG names: prefix + image number + ".png" (NULL: "texture_") */
    const char *comment;      /* comment lines at the top (newlines start new ones), or NULL */
    size_t max_alloc;         /* bytes the export may request; 0: NIFF_DEFAULT_MAX_ALLOC */
    niff_allocator allocator; /* zero: the C library; the result keeps it */
} niff_wavefront_opts;

typedef struct niff_wavefront_file {
    char *name; /* "" for the OBJ itself; the MTL's and PNGs' names as the OBJ/MTL cite them */
    uint8_t *data;
    size_t size;
} niff_wavefront_file;

typedef struct niff_wavefront {
    uint32_t file_num;
    niff_wavefront_file *file; /* [0] the OBJ, [1] the MTL (unless NO_MATERIALS), then the PNGs */
    uint32_t mesh_num;         /* meshes written */
    uint32_t face_num;         /* faces written */
    uint32_t image_fail;       /* images that could not be encoded (no PNG support: all) */
    niff_allocator allocator_;
} niff_wavefront;

/* Writes the posed meshes of `view` (after niff_view_pose). NULL with *err
 * set when memory runs out. */
niff_wavefront *niff_wavefront_export(const niff_view *view, const niff_wavefront_opts *opts,
                                      niff_error *err);

void niff_wavefront_free(niff_wavefront *obj);

#ifdef __cplusplus
}
#endif

#endif
