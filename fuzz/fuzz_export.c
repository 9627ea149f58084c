/* Fuzz target: read + the scene view + glTF export + OBJ export.
 *
 * For every input that reads: gather the view, pose it at frame 0, write
 * the OBJ + MTL (+ PNG) files; export glTF as GLB and as .gltf (the input's
 * tail bits choose animation or not, the LOD level and the MorphPart
 * options), with a small sample budget so that hostile key ranges stay
 * fast. Properties (abort() when one breaks):
 *  - the view's meshes are consistent: every index of every primitive is a
 *    vertex, every vertex names a part and a vertex inside it, every
 *    primitive a material, every material's texture and every texture's
 *    image exist, images hold width x height pixels;
 *  - a glTF export either fails with an error code of the allocation or
 *    argument kind, or gives a GLB whose header, chunk lengths and JSON
 *    chunk ('{' ... '}' then spaces) are consistent, and a .gltf that is
 *    one JSON object followed by a newline;
 *  - the OBJ's first file is the OBJ, the MTL (when written) second.
 * The targets read with the same limits as the others (fuzz/README.md). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "niff/gltf.h"
#include "niff/niff.h"
#include "niff/view.h"
#include "niff/wavefront.h"

static const niff_read_opts fuzz_opts = {
    .max_file_size = (size_t)16 << 20,
    .max_count = 0,
    .max_alloc = (size_t)64 << 20,
};

static uint32_t tail_word(const uint8_t *data, size_t size)
{
    if (size < 4) return 0;
    const uint8_t *p = data + size - 4;
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | (uint32_t)p[3];
}

static uint32_t le32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void check_view(const niff_view *v)
{
    for (uint32_t i = 0; i < v->mesh_num; i++) {
        const niff_view_mesh *m = &v->mesh[i];
        for (uint32_t x = 0; x < m->vtx_num; x++) {
            if (m->vtx_part[x] >= m->part_num) abort();
            const niff_view_part *p = &m->part[m->vtx_part[x]];
            if (m->vtx_index[x] >= p->vtx_num) abort();
            if (m->vtx_nv[x] != NIFF_NONE && m->vtx_nv[x] >= p->nv_num) abort();
            if (p->node_num == 0) abort();
        }
        for (uint32_t k = 0; k < m->prim_num; k++) {
            const niff_view_primitive *pr = &m->prim[k];
            if (pr->material >= v->material_num) abort();
            for (size_t t = 0; t < 3 * (size_t)pr->tri_num; t++)
                if (pr->index[t] >= m->vtx_num) abort();
        }
    }
    for (uint32_t i = 0; i < v->material_num; i++)
        if (v->material[i].texture != NIFF_NONE && v->material[i].texture >= v->texture_num)
            abort();
    for (uint32_t i = 0; i < v->texture_num; i++)
        if (v->texture[i].image != NIFF_NONE && v->texture[i].image >= v->image_num) abort();
    for (uint32_t i = 0; i < v->image_num; i++)
        if (!v->image[i].rgba || v->image[i].width == 0 || v->image[i].height == 0) abort();
    if (v->note_num > NIFF_VIEW_NOTE_MAX || v->note_num > v->note_count) abort();
}

static void check_gltf(const niff_gltf *g, uint32_t format)
{
    if (!g->data || g->size == 0) abort();
    if (g->report.note_num > NIFF_GLTF_NOTE_MAX || g->report.note_num > g->report.note_count)
        abort();
    if (format == NIFF_GLTF_JSON) {
        if (g->data[0] != '{' || g->data[g->size - 1] != '\n' || g->data[g->size - 2] != '}')
            abort();
        return;
    }
    if (g->size < 20 || le32(g->data) != 0x46546c67u || le32(g->data + 4) != 2 ||
        le32(g->data + 8) != g->size)
        abort();
    uint32_t jlen = le32(g->data + 12);
    if (jlen % 4 || le32(g->data + 16) != 0x4e4f534au || 20 + (size_t)jlen > g->size) abort();
    const uint8_t *j = g->data + 20;
    size_t end = jlen;
    while (end > 0 && j[end - 1] == ' ') end--;
    if (j[0] != '{' || end == 0 || j[end - 1] != '}') abort();
    size_t at = 20 + (size_t)jlen;
    if (at < g->size) {
        if (at + 8 > g->size || le32(g->data + at + 4) != 0x004e4942u) abort();
        uint32_t blen = le32(g->data + at);
        if (blen % 4 || at + 8 + (size_t)blen != g->size) abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    niff_error err;
    niff_file *f = niff_read_memory(data, size, &fuzz_opts, &err);
    if (!f) return 0;
    uint32_t bits = tail_word(data, size);

    niff_view_opts vo;
    memset(&vo, 0, sizeof vo);
    vo.lod = bits & 3u;
    vo.max_alloc = (size_t)64 << 20;
    niff_view *v = niff_view_create(f, &vo, &err);
    if (v) {
        niff_pose *p = niff_pose_create(f, NULL, &err);
        if (p) {
            niff_view_pose(v, p->world, 0);
            check_view(v);
            niff_wavefront_opts wo;
            memset(&wo, 0, sizeof wo);
            wo.flags = (bits >> 4) & 1u ? NIFF_WAVEFRONT_NO_MATERIALS : 0u;
            niff_wavefront *w = niff_wavefront_export(v, &wo, &err);
            if (w) {
                if (w->file_num == 0 || w->file[0].name[0] != '\0') abort();
                if (!(wo.flags & NIFF_WAVEFRONT_NO_MATERIALS) && w->file_num < 2) abort();
            } else if (err.code != NIFF_E_OUT_OF_MEMORY) {
                abort();
            }
            niff_wavefront_free(w);
            niff_pose_free(p);
        }
        niff_view_free(v);
    } else if (err.code != NIFF_E_OUT_OF_MEMORY && err.code != NIFF_E_LIMIT_ALLOC) {
        abort();
    }

    for (uint32_t format = 0; format < 2; format++) {
        niff_gltf_opts go;
        memset(&go, 0, sizeof go);
        go.format = format;
        go.flags = (bits >> 1) & 1u ? NIFF_GLTF_NO_ANIMATION : 0u;
        go.lod = bits & 3u;
        go.eval.morph_angle = (bits >> 2) & 1u;
        go.eval.morph_interp = (bits >> 3) & 1u;
        go.max_alloc = (size_t)64 << 20;
        go.max_samples = 4096;
        niff_gltf *g = niff_gltf_export(f, &go, &err);
        if (g)
            check_gltf(g, format);
        else if (err.code != NIFF_E_OUT_OF_MEMORY && err.code != NIFF_E_LIMIT_ALLOC)
            abort();
        niff_gltf_free(g);
    }
    niff_free(f);
    return 0;
}
