/* Morph targets (docs/import.md, "Shape animation"). A rigid mesh's targets
 * and the animation's weights for its node become the node TriGroup's KEY
 * shape animation (spec §3.9): one VtxGroup (and, when a target moves the
 * normals, one VtxNvGroup) per key, the whole node's vertices at that frame.
 * The description's weights interpolate linearly, and so does a shape
 * linear in them; NIFF blends linearly between shape keys too
 * (docs/decisions.md), so keys at the frames of the source's keys are exact
 * at every frame between them. A source key between two whole frames is
 * bracketed by keys at both, as the node channels are (anim.c), so every
 * whole frame is exact.
 *
 * An Envelope has no shape animation: a skinned mesh keeps the shape its
 * targets' default weights give, with its skin, and a note says so. */
#include <math.h>
#include <string.h>

#include "import/internal.h"
#include "util/alloc.h"

/* Shape keys a TriGroup may get: keys x vertices at most this (the glTF
 * exporter's limit for shape keys, src/convert/view_geometry.c). */
#define MAX_KEY_VERTICES ((uint64_t)1 << 24)

static const niff_import_morph_channel *channel_of(const niffi_import *im, uint32_t node)
{
    const niff_import_animation *a = im->anim;
    if (!a) return NULL;
    for (uint32_t c = 0; c < a->morph_channel_num; c++)
        if (a->morph_channel[c].node == node) return &a->morph_channel[c];
    return NULL;
}

static int node_has_targets(const niffi_import *im, uint32_t node, int *normals)
{
    const niff_import_scene *s = im->scene;
    int any = 0;
    *normals = 0;
    for (uint32_t m = 0; m < s->mesh_num; m++) {
        const niff_import_mesh *mesh = &s->mesh[m];
        if (!niffi_import_is_rigid(mesh, node) || !mesh->target_num) continue;
        any = 1;
        for (uint32_t t = 0; t < mesh->target_num; t++)
            if (mesh->target[t].normal && mesh->normal) *normals = 1;
    }
    return any;
}

/* Target t's weight in key k (the sum, should a key name it twice). */
static double key_weight(const niff_import_weight_key *k, uint32_t t)
{
    double w = 0.0;
    for (uint32_t i = 0; i < k->value_num; i++)
        if (k->target[i] == t) w += k->weight[i];
    return w;
}

/* The weights of m's targets at `ticks`: the channel's, linear between
 * keys and held at its ends; the targets' default weights without one. */
static void weights_at(const niff_import_morph_channel *ch, const niff_import_mesh *m, double ticks,
                       double *w)
{
    if (!ch || ch->key_num == 0) {
        for (uint32_t t = 0; t < m->target_num; t++) w[t] = m->target[t].weight;
        return;
    }
    uint32_t i = 0;
    while (i + 1 < ch->key_num && !(ticks < ch->key[i + 1].time)) i++;
    const niff_import_weight_key *a = &ch->key[i];
    const niff_import_weight_key *b = i + 1 < ch->key_num ? &ch->key[i + 1] : a;
    double u = 0.0;
    if (b != a && ticks > a->time && b->time > a->time) u = (ticks - a->time) / (b->time - a->time);
    for (uint32_t t = 0; t < m->target_num; t++) {
        double wa = key_weight(a, t), wb = b == a ? wa : key_weight(b, t);
        w[t] = wa + u * (wb - wa);
    }
}

/* The node's rigid meshes at NIFF frame `frame`, concatenated in mesh order
 * as mesh.c lays them out: positions, and unit vertex normals (a mesh
 * without normals keeps its smooth ones, made from the base shape). */
int niffi_import_rigid_shape(niffi_import *im, uint32_t node, double frame, niff_vtx *vtx,
                             niff_vector *nv)
{
    const niff_import_scene *s = im->scene;
    const niff_import_morph_channel *ch = channel_of(im, node);
    const niff_allocator *al = &im->opts.allocator;
    uint32_t v0 = 0;
    for (uint32_t m = 0; m < s->mesh_num; m++) {
        const niff_import_mesh *mesh = &s->mesh[m];
        if (!niffi_import_is_rigid(mesh, node)) continue;
        double *smooth = niffi_import_smooth_normals(mesh, al);
        double *w = mesh->target_num ? niffi_malloc(al, mesh->target_num * sizeof *w) : NULL;
        if ((!mesh->normal && !smooth) || (mesh->target_num && !w)) {
            niffi_free(al, smooth);
            niffi_free(al, w);
            return niffi_import_fail(im, NIFF_E_OUT_OF_MEMORY, "out of memory", "%s", "import");
        }
        if (w) weights_at(ch, mesh, frame / im->frames_per_tick, w);
        for (uint32_t v = 0; v < mesh->vertex_num; v++) {
            const float *bp = &mesh->position[(size_t)v * 3];
            const float *bn = mesh->normal ? &mesh->normal[(size_t)v * 3] : NULL;
            double p[3] = {bp[0], bp[1], bp[2]}, n[3];
            if (bn) {
                for (int k = 0; k < 3; k++) n[k] = bn[k];
            } else {
                for (int k = 0; k < 3; k++) n[k] = smooth[(size_t)v * 3 + k];
            }
            for (uint32_t t = 0; t < mesh->target_num; t++) {
                const niff_import_morph_target *x = &mesh->target[t];
                if (w[t] == 0.0) continue;
                for (int k = 0; k < 3; k++) p[k] += w[t] * ((double)x->position[v * 3 + k] - bp[k]);
                if (bn && x->normal)
                    for (int k = 0; k < 3; k++)
                        n[k] += w[t] * ((double)x->normal[v * 3 + k] - bn[k]);
            }
            if (bn) { /* smooth normals are unit already */
                double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
                for (int k = 0; k < 3; k++) n[k] = l > 0.0 ? n[k] / l : 0.0;
            }
            vtx[v0 + v] = (niff_vtx){(float)p[0], (float)p[1], (float)p[2]};
            nv[v0 + v] = (niff_vector){(float)n[0], (float)n[1], (float)n[2]};
        }
        niffi_free(al, smooth);
        niffi_free(al, w);
        v0 += mesh->vertex_num;
    }
    return 1;
}

/* The whole frames that carry the node's weight keys (frame[], room for
 * 2 * key_num), or 0 keys without a channel. */
static uint32_t key_frames(const niffi_import *im, const niff_import_morph_channel *ch,
                           uint32_t *frame)
{
    if (!ch || ch->key_num == 0) return 0;
    return niffi_import_key_frames(&ch->key[0].time, sizeof *ch->key, ch->key_num,
                                   im->frames_per_tick, frame);
}

double niffi_import_shape_frame(const niffi_import *im, uint32_t node)
{
    const niff_import_morph_channel *ch = channel_of(im, node);
    int normals;
    if (!ch || ch->key_num == 0 || !node_has_targets(im, node, &normals)) return 0.0;
    /* key 0's frame: the first key's, or the whole frame before it */
    double f = ch->key[0].time * im->frames_per_tick, r = floor(f + 0.5);
    if (fabs(f - r) <= NIFFI_IMPORT_FRAME_EPS) return r <= 0.0 ? 0.0 : r;
    return f <= 0.0 ? 0.0 : floor(f);
}

int niffi_import_shape_keys(niffi_import *im, uint32_t node, uint32_t tri_group)
{
    const niff_import_scene *s = im->scene;
    const niff_allocator *al = &im->opts.allocator;
    niff_file *f = im->f;
    int normals;
    if (!node_has_targets(im, node, &normals)) return 1;
    const niff_import_morph_channel *ch = channel_of(im, node);
    char b[48];
    const char *label = niffi_import_label(s->node[node].name, b);
    for (uint32_t m = 0; m < s->mesh_num; m++)
        if (niffi_import_is_rigid(&s->mesh[m], node))
            im->report->morph_target_num += s->mesh[m].target_num;
    if (!ch || ch->key_num == 0) {
        niffi_import_note(im,
                          "node %s: its meshes' morph targets have no animated weights here: the "
                          "shape at the targets' default weights is kept",
                          label);
        return 1;
    }
    const niff_tri_group *g = &f->tri_list.tri_group[tri_group];
    uint32_t vtx_num = f->vtx_list.vtx_group[g->vtx.group_index[0]].vtx_num;
    uint32_t *frame = niffi_malloc(al, (size_t)ch->key_num * 2 * sizeof *frame);
    if (!frame) return niffi_import_fail(im, NIFF_E_OUT_OF_MEMORY, "out of memory", "%s", "import");
    uint32_t key_num = key_frames(im, ch, frame);
    if (key_num < 2) {
        niffi_free(al, frame);
        return 1; /* one key: the shape there, which the static groups hold */
    }
    if ((uint64_t)key_num * vtx_num > MAX_KEY_VERTICES) {
        niffi_import_note(im,
                          "node %s: %u shape keys of %u vertices are too many (more than 2^24 "
                          "vertices in all): its shape at frame %u is kept, without animation",
                          label, key_num, vtx_num, frame[0]);
        niffi_free(al, frame);
        return 1;
    }
    uint32_t *vg = niffi_malloc(al, (size_t)key_num * sizeof *vg);
    uint32_t *ng = niffi_malloc(al, (size_t)key_num * sizeof *ng);
    niff_vtx *vtx = niffi_malloc(al, (size_t)vtx_num * sizeof *vtx);
    niff_vector *nv = niffi_malloc(al, (size_t)vtx_num * sizeof *nv);
    int ok = vg && ng && vtx && nv;
    if (!ok) niffi_import_fail(im, NIFF_E_OUT_OF_MEMORY, "out of memory", "%s", "import");
    if (ok) {
        vg[0] = g->vtx.group_index[0]; /* the static groups hold key 0 (mesh.c) */
        ng[0] = g->vtx_nv.group_index[0];
    }
    uint32_t name = g->tri_group_name_index;
    for (uint32_t k = 1; ok && k < key_num; k++) {
        ok = niffi_import_rigid_shape(im, node, frame[k], vtx, nv);
        if (ok) ok = (vg[k] = niff_add_vtx_group(f, name, vtx, vtx_num, im->err)) != NIFF_NONE;
        if (ok && normals)
            ok = (ng[k] = niff_add_vtx_nv_group(f, nv, vtx_num, im->err)) != NIFF_NONE;
    }
    if (ok)
        ok = niff_set_tri_group_vtx_keys(f, tri_group, frame, key_num, vg, normals ? ng : NULL,
                                         im->err) == 0;
    if (ok) im->report->shape_key_num += key_num;
    niffi_free(al, frame);
    niffi_free(al, vg);
    niffi_free(al, ng);
    niffi_free(al, vtx);
    niffi_free(al, nv);
    return ok;
}

/* ---- skinned meshes ------------------------------------------------------------ */

int niffi_import_bake_skinned_targets(niffi_import *im)
{
    const niff_import_scene *s = im->scene;
    const niff_allocator *al = &im->opts.allocator;
    for (uint32_t m = 0; m < s->mesh_num; m++) {
        const niff_import_mesh *mesh = &s->mesh[m];
        if (!mesh->bone_num || !mesh->target_num) continue;
        char b[48];
        int moved = 0;
        for (uint32_t t = 0; t < mesh->target_num; t++) moved |= mesh->target[t].weight != 0.0f;
        im->report->morph_target_num += mesh->target_num;
        im->report->morph_target_dropped_num += mesh->target_num;
        niffi_import_note(im,
                          "mesh %s: skinned, so its %u morph targets and their animated weights "
                          "are left out (an Envelope has no shape animation): its shape at the "
                          "targets' default weights%s is kept, with its skin",
                          niffi_import_label(mesh->name, b), mesh->target_num,
                          moved ? "" : " (all 0: the base shape)");
        if (!moved) continue;
        if (!im->baked_mesh) {
            im->baked_mesh = niffi_malloc(al, s->mesh_num * sizeof *im->baked_mesh);
            if (!im->baked_mesh)
                return niffi_import_fail(im, NIFF_E_OUT_OF_MEMORY, "out of memory", "%s", "import");
            memcpy(im->baked_mesh, s->mesh, s->mesh_num * sizeof *im->baked_mesh);
            im->baked_scene = *s;
            im->baked_scene.mesh = im->baked_mesh;
        }
        niff_import_mesh *x = &im->baked_mesh[m];
        size_t n3 = (size_t)mesh->vertex_num * 3;
        float *p = niffi_malloc(al, n3 * sizeof *p);
        float *n = mesh->normal ? niffi_malloc(al, n3 * sizeof *n) : NULL;
        if (!p || (mesh->normal && !n)) {
            niffi_free(al, p);
            niffi_free(al, n);
            return niffi_import_fail(im, NIFF_E_OUT_OF_MEMORY, "out of memory", "%s", "import");
        }
        for (size_t i = 0; i < n3; i++) {
            double pi = mesh->position[i], ni = n ? mesh->normal[i] : 0.0;
            for (uint32_t t = 0; t < mesh->target_num; t++) {
                const niff_import_morph_target *y = &mesh->target[t];
                pi += y->weight * ((double)y->position[i] - mesh->position[i]);
                if (n && y->normal) ni += y->weight * ((double)y->normal[i] - mesh->normal[i]);
            }
            p[i] = (float)pi;
            if (n) n[i] = (float)ni;
        }
        x->position = p;
        x->normal = n ? n : mesh->normal;
    }
    if (im->baked_mesh) im->scene = &im->baked_scene;
    return 1;
}

void niffi_import_free_baked(niffi_import *im, const niff_import_scene *source)
{
    if (!im->baked_mesh) return;
    for (uint32_t m = 0; m < source->mesh_num; m++) {
        if (im->baked_mesh[m].position != source->mesh[m].position)
            niffi_free(&im->opts.allocator, (void *)im->baked_mesh[m].position);
        if (im->baked_mesh[m].normal != source->mesh[m].normal)
            niffi_free(&im->opts.allocator, (void *)im->baked_mesh[m].normal);
    }
    niffi_free(&im->opts.allocator, im->baked_mesh);
    im->baked_mesh = NULL;
}
