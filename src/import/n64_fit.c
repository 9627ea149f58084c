/* niff_n64_fit (niff/n64.h): the model scale and the triangle order; the
 * textures are n64_tex.c's. docs/n64.md, "import --target n64". */
#include <math.h>
#include <string.h>

#include "format/schema.h"
#include "import/n64_internal.h"
#include "rules/n64.h"
#include "util/alloc.h"
#include "util/arena.h"
#include "util/error.h"
#include "util/sort.h"

/* ---- the model scale ----------------------------------------------------------------- */

static double extent_of(const niff_file *f)
{
    double e = 0;
    for (uint32_t g = 0; g < f->vtx_list.vtx_group_num; g++) {
        const niff_vtx_group *vg = &f->vtx_list.vtx_group[g];
        for (uint32_t j = 0; j < vg->vtx_num; j++) {
            const float c[3] = {vg->vtx[j].x_coordinate, vg->vtx[j].y_coordinate,
                                vg->vtx[j].z_coordinate};
            for (int k = 0; k < 3; k++)
                if (isfinite(c[k]) && fabs((double)c[k]) > e) e = fabs((double)c[k]);
        }
    }
    return e;
}

static void mul(float *v, double k)
{
    *v = (float)(*v * k);
}

/* Every length of the model times k: positions, translations (Anims and
 * translation keys with their slopes), positional lights, LOD distances,
 * joint lengths and camera clip distances. Rotations and scale factors stay,
 * so every world matrix's translation and every posed vertex scale by k. */
static void scale_model(niff_file *f, double k)
{
    for (uint32_t g = 0; g < f->vtx_list.vtx_group_num; g++) {
        niff_vtx_group *vg = &f->vtx_list.vtx_group[g];
        for (uint32_t j = 0; j < vg->vtx_num; j++) {
            mul(&vg->vtx[j].x_coordinate, k);
            mul(&vg->vtx[j].y_coordinate, k);
            mul(&vg->vtx[j].z_coordinate, k);
        }
    }
    for (uint32_t i = 0; i < f->anim_list.anim_group_num; i++) {
        niff_anim_group *ag = &f->anim_list.anim_group[i];
        for (uint32_t j = 0; j < ag->anim_num; j++) {
            mul(&ag->anim[j].translate_x, k);
            mul(&ag->anim[j].translate_y, k);
            mul(&ag->anim[j].translate_z, k);
        }
        for (uint32_t j = 0; j < ag->translation_num; j++) {
            niff_translation_key *t = &ag->translation[j];
            mul(&t->translate_x, k);
            mul(&t->translate_y, k);
            mul(&t->translate_z, k);
            mul(&t->differential_translate_x, k);
            mul(&t->differential_translate_y, k);
            mul(&t->differential_translate_z, k);
        }
    }
    for (uint32_t i = 0; i < f->light_list.light_num; i++)
        for (uint32_t j = 0; j < f->light_list.light[i].dir_light_num; j++) {
            niff_dir_light *d = &f->light_list.light[i].dir_light[j];
            mul(&d->pos_x, k);
            mul(&d->pos_y, k);
            mul(&d->pos_z, k);
        }
    for (uint32_t i = 0; i < f->obj_list.obj_num; i++) {
        niff_obj *o = &f->obj_list.obj[i];
        for (uint32_t j = 0; j < o->obj_lod_num; j++) mul(&o->obj_lod_dist[j], k);
        for (uint32_t j = 0; j < o->external_obj_lod_num; j++) mul(&o->external_obj_lod_dist[j], k);
    }
    for (uint32_t i = 0; i < f->joint_list.joint_num; i++)
        mul(&f->joint_list.joint[i].joint_length, k);
    for (uint32_t i = 0; i < f->cam_list.cam_num; i++) {
        mul(&f->cam_list.cam[i].cam_near_clip, k);
        mul(&f->cam_list.cam[i].cam_far_clip, k);
    }
}

/* The scale that puts the largest coordinate at the s16 limit (at 1/S
 * steps: the most precision), a little under it so that no coordinate
 * rounds past. */
static double chosen_scale(const niff_file *f, double s, double extent)
{
    (void)f;
    if (!(extent > 0)) return 1;
    double k = NIFFI_N64_S16_MAX / s / extent * (1 - 1e-6);
    return k;
}

/* ---- the triangle order --------------------------------------------------------------- */

/* One mesh to order: its triangles as N64 vertex ids, and where they are. */
typedef struct mesh_order {
    uint32_t tri_num;
    uint32_t *id;     /* 3 per triangle */
    uint32_t vtx_num; /* distinct ids */
    float *position;  /* per id (for an order function that wants them) */
    uint32_t *order;  /* the result */
} mesh_order;

/* The best of: the order as it is, the built-in one, the options' one
 * (rules/n64.h). Writes the chosen order to m->order; returns the loads
 * before and after. */
static int choose_order(const niff_allocator *a, const niff_n64_fit_opts *o, uint32_t cache,
                        mesh_order *m, uint64_t *before, uint64_t *after)
{
    return niffi_n64_best_order(a, m->id, m->tri_num, m->position, m->vtx_num, cache, o->order,
                                o->order_user, m->order, before, after);
}

/* Parts of Shapes whose geometry is element `index` of list `kind`: their
 * tri_index follow the triangles to their new places. */
static void remap_parts(niff_file *f, uint32_t kind, uint32_t index, const uint32_t *new_of,
                        uint32_t tri_num)
{
    for (uint32_t i = 0; i < f->part_list.part_num; i++) {
        niff_part *p = &f->part_list.part[i];
        int mine = 0;
        for (uint32_t s = 0; s < f->shape_list.shape_num && !mine; s++) {
            const niff_shape *sh = &f->shape_list.shape[s];
            uint32_t k = niffi_is_niff2(f) ? sh->kind_of_node_for_geometry : NIFF_TAG_TRI_GROUP;
            if (k != kind || sh->shape_tri_link != index) continue;
            for (uint32_t j = 0; j < sh->shape_part_num && !mine; j++)
                mine = sh->shape_part_link[j] == i;
        }
        if (!mine) continue;
        for (uint32_t j = 0; j < p->part_tri_num; j++)
            if (p->tri_index[j] < tri_num) p->tri_index[j] = new_of[p->tri_index[j]];
    }
}

static int order_meshes(niff_file *f, const niff_n64_fit_opts *o, uint32_t cache,
                        niff_n64_fit_report *r, niff_error *err)
{
    const niff_allocator *a = &o->allocator;
    uint32_t mesh_num = f->tri_list.tri_group_num + f->envelope_list.envelope_num;
    for (uint32_t mi = 0; mi < mesh_num; mi++) {
        int env = mi >= f->tri_list.tri_group_num;
        uint32_t index = env ? mi - f->tri_list.tri_group_num : mi;
        niff_tri_group *tg = env ? NULL : &f->tri_list.tri_group[index];
        niff_envelope *en = env ? &f->envelope_list.envelope[index] : NULL;
        uint32_t n = env ? en->envelope_tri_num : tg->tri_num, k = env ? 7 : 4;
        if (n == 0) continue;
        mesh_order m = {n, NULL, 0, NULL, NULL};
        uint32_t *rec = niffi_malloc(a, 3 * (size_t)n * k * sizeof *rec);
        m.id = niffi_malloc(a, 3 * (size_t)n * sizeof *m.id);
        m.order = niffi_malloc(a, (size_t)n * sizeof *m.order);
        uint32_t *new_of = niffi_malloc(a, (size_t)n * sizeof *new_of);
        int rc = -1;
        if (!rec || !m.id || !m.order || !new_of) goto next;
        for (uint32_t t = 0; t < n; t++) {
            uint32_t *w = rec + 3 * (size_t)t * k;
            if (env) {
                for (int c = 0; c < 3; c++) {
                    const niff_envelope_vtx *v = &en->envelope_tri[t].envelope_vtx[c];
                    const uint32_t x[7] = {v->kind_of_envelope_part,
                                           v->envelope_part_index,
                                           v->vtx_index,
                                           v->st_index,
                                           v->vtx_nv_index,
                                           v->vtx_color_index,
                                           v->weight_index};
                    memcpy(w + 7 * c, x, sizeof x);
                }
            } else {
                const niff_tri *q = &tg->tri[t];
                const uint32_t x[12] = {
                    q->vtx_index0, q->st_index0, q->vtx_nv_index0, q->vtx_color_index0,
                    q->vtx_index1, q->st_index1, q->vtx_nv_index1, q->vtx_color_index1,
                    q->vtx_index2, q->st_index2, q->vtx_nv_index2, q->vtx_color_index2};
                memcpy(w, x, sizeof x);
            }
        }
        m.vtx_num = niffi_distinct_ids(a, rec, 3 * n, k, m.id);
        if (m.vtx_num == UINT32_MAX) goto next;
        /* positions per id: a TriGroup's from its VtxGroup, an envelope's left 0 */
        m.position = niffi_calloc(a, (size_t)m.vtx_num * 3, sizeof *m.position);
        if (!m.position) goto next;
        if (!env && tg->vtx.group_index && tg->vtx.group_index[0] < f->vtx_list.vtx_group_num) {
            const niff_vtx_group *vg = &f->vtx_list.vtx_group[tg->vtx.group_index[0]];
            for (size_t i = 0; i < 3 * (size_t)n; i++) {
                uint32_t v = rec[i * k];
                if (v >= vg->vtx_num) continue;
                float *p = m.position + 3 * (size_t)m.id[i];
                p[0] = vg->vtx[v].x_coordinate;
                p[1] = vg->vtx[v].y_coordinate;
                p[2] = vg->vtx[v].z_coordinate;
            }
        }
        uint64_t before, after;
        if (choose_order(a, o, cache, &m, &before, &after) != 0) goto next;
        r->loads += before;
        r->new_loads += after;
        if (after < before) {
            /* permute the triangles through a copy from the model's arena */
            size_t sz = env ? sizeof *en->envelope_tri : sizeof *tg->tri;
            void *old = env ? (void *)en->envelope_tri : (void *)tg->tri;
            uint8_t *copy = niffi_alloc(f, sz * n);
            if (!copy) goto next;
            for (uint32_t t = 0; t < n; t++) {
                memcpy(copy + sz * t, (const uint8_t *)old + sz * m.order[t], sz);
                new_of[m.order[t]] = t;
            }
            if (env) {
                en->envelope_tri = (niff_envelope_tri *)(void *)copy;
                for (uint32_t t = 0; t < n; t++) en->envelope_tri[t].this_envelope_tri_index = t;
            } else {
                tg->tri = (niff_tri *)(void *)copy;
                for (uint32_t t = 0; t < n; t++) tg->tri[t].this_tri_index = t;
            }
            remap_parts(f, env ? NIFF_TAG_ENVELOPE : NIFF_TAG_TRI_GROUP, index, new_of, n);
        }
        rc = 0;
    next:
        niffi_free(a, rec);
        niffi_free(a, m.id);
        niffi_free(a, m.order);
        niffi_free(a, m.position);
        niffi_free(a, new_of);
        if (rc != 0) {
            niffi_error_set(err, NIFF_E_OUT_OF_MEMORY, 0, 0, "", "out of memory");
            return -1;
        }
    }
    return 0;
}

/* ---- the driver ----------------------------------------------------------------------- */

static int fit(niff_file *f, const niff_n64_fit_opts *opts, double s, uint32_t cache,
               niff_n64_fit_report *r, niff_error *err);

int niff_n64_fit(niff_file *f, const niff_n64_fit_opts *opts, niff_n64_fit_report *r,
                 niff_error *err)
{
    niff_n64_fit_opts o;
    niff_n64_fit_report local;
    if (!r) r = &local;
    memset(r, 0, sizeof *r);
    if (opts)
        o = *opts;
    else
        memset(&o, 0, sizeof o);
    double s = o.target.scale != 0 ? o.target.scale : NIFFI_N64_SCALE_DEFAULT;
    uint32_t cache = o.target.cache ? o.target.cache : NIFFI_N64_VTX_CACHE_DEFAULT;
    if (!f || !(s > 0) || !isfinite(s) || cache < NIFFI_N64_VTX_CACHE_MIN ||
        cache > NIFFI_N64_VTX_CACHE_MAX || o.model_scale < 0 || !isfinite(o.model_scale) ||
        o.texture_format > NIFF_N64_TEX_CI4) {
        niffi_error_set(err, NIFF_E_INVALID_ARGUMENT, 0, 0, "", "%s",
                        !f ? "no model"
                           : "N64 fit options out of range (scale > 0, cache 3..1024, model "
                             "scale >= 0, a NIFF_N64_TEX_* format)");
        return -1;
    }
    niffi_limit limit;
    o.allocator = niffi_limit_begin(&limit, &o.allocator, o.max_alloc);
    if (fit(f, &o, s, cache, r, err) == 0) return 0;
    if (niffi_limit_over(&limit))
        niffi_error_set(err, NIFF_E_LIMIT_ALLOC, 0, 0, "",
                        "the fit would request more than max_alloc bytes of scratch memory");
    return -1;
}

/* The steps of niff_n64_fit, with its checked options. */
static int fit(niff_file *f, const niff_n64_fit_opts *opts, double s, uint32_t cache,
               niff_n64_fit_report *r, niff_error *err)
{
    niff_n64_fit_opts o = *opts;
    r->extent = extent_of(f);
    r->scale_chosen = !(o.model_scale > 0);
    r->model_scale = r->scale_chosen ? chosen_scale(f, s, r->extent) : o.model_scale;
    if (r->model_scale != 1) scale_model(f, r->model_scale);
    r->new_extent = extent_of(f);
    r->quantum = 1.0 / s;
    if (!(o.flags & NIFF_N64_FIT_NO_TEXTURES) && niffi_n64_fit_textures(f, &o, r, err) != 0)
        return -1;
    if (!(o.flags & NIFF_N64_FIT_NO_ORDER) && order_meshes(f, &o, cache, r, err) != 0) return -1;
    niff_n64_budget b;
    niff_n64_opts t = o.target;
    if (niff_n64_budget_of(f, &t, &o.allocator, &b, err) != 0) return -1;
    r->merged = b.merged;
    niff_n64_budget_free(&b);
    return 0;
}
