/* The scene gathering (include/niff/view.h): one mesh per Obj that shows a
 * Shape, its triangle corners merged into vertices, its triangles grouped by
 * material; and posing the meshes with the public evaluation API. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "convert/view_internal.h"
#include "eval/mat.h"
#include "util/error.h"

/* ------------------------------------------------------------ small helpers */

void niffi_view_note(niff_view *s, const char *fmt, ...)
{
    va_list ap;
    s->note_count++;
    if (s->note_num >= NIFF_VIEW_NOTE_MAX) return;
    va_start(ap, fmt);
    vsnprintf(s->note[s->note_num].message, sizeof s->note[0].message, fmt, ap);
    va_end(ap);
    s->note_num++;
}

void *niffi_view_alloc(niff_view *s, size_t n, size_t size)
{
    size_t bytes;
    if (!niffi_mul_size(n, size, &bytes)) return NULL;
    return niffi_arena_alloc(s->internal_->arena, bytes);
}

const char *niff_view_name(const niff_file *f, uint32_t name_index)
{
    if (!f || name_index >= f->name_list.name_num) return NULL;
    return f->name_list.name[name_index].name;
}

/* ------------------------------------------------------ triangles and corners */

int niffi_mesh_add_tri(niffi_mesh_build *b, uint32_t material, const niffi_corner c[3])
{
    if (b->tri_num >= b->tri_cap) return 1; /* never more than the geometry has */
    b->tri_mat[b->tri_num] = material;
    memcpy(&b->corner[3 * (size_t)b->tri_num], c, 3 * sizeof *c);
    b->tri_num++;
    return 1;
}

/* A corner as the words that make it distinct (values, not indices, except
 * the part, vertex and normal index that shape animation follows). */
#define KEY_WORDS 13

static void corner_key(const niffi_corner *c, uint32_t key[KEY_WORDS])
{
    memset(key, 0, KEY_WORDS * sizeof key[0]);
    key[0] = c->part;
    key[1] = c->vtx;
    key[2] = c->nv;
    key[3] = (uint32_t)(c->has_normal | c->has_color << 1 | c->has_st << 2);
    if (c->has_normal) memcpy(&key[4], c->normal, 3 * sizeof(float));
    if (c->has_color) memcpy(&key[7], c->color, 4 * sizeof(float));
    if (c->has_st) memcpy(&key[11], c->st, 2 * sizeof(float));
}

static uint32_t key_hash(const uint32_t key[KEY_WORDS])
{
    uint32_t h = 2166136261u;
    for (int i = 0; i < KEY_WORDS; i++) {
        h ^= key[i];
        h *= 16777619u;
        h ^= h >> 15;
    }
    return h;
}

/* The face normal of corners a, b, c (their positions in their parts'
 * first node space), unit length, or 0 0 0. */
static void face_normal(const niff_view_mesh *m, const niffi_corner *c, float out[3])
{
    float p[3][3], u[3], v[3], len;
    for (int k = 0; k < 3; k++) {
        const niff_view_part *part = &m->part[c[k].part];
        memcpy(p[k], &part->position[0][3 * (size_t)c[k].vtx], sizeof p[k]);
    }
    for (int i = 0; i < 3; i++) {
        u[i] = p[1][i] - p[0][i];
        v[i] = p[2][i] - p[0][i];
    }
    out[0] = u[1] * v[2] - u[2] * v[1];
    out[1] = u[2] * v[0] - u[0] * v[2];
    out[2] = u[0] * v[1] - u[1] * v[0];
    len = sqrtf(out[0] * out[0] + out[1] * out[1] + out[2] * out[2]);
    if (len > 0 && isfinite(len)) {
        for (int i = 0; i < 3; i++) out[i] /= len;
    } else {
        out[0] = out[1] = out[2] = 0;
    }
}

/* Merges the kept corners into vertices and the triangles into one
 * primitive per material (in the order materials first appear). */
static int mesh_finish(niffi_mesh_build *b)
{
    niff_view *s = b->scene;
    niff_view_mesh *m = b->mesh;
    size_t corners = 3 * (size_t)b->tri_num, cap = 16;
    uint32_t *table = NULL, *vtx_of = NULL, *prim_of = NULL, *prim_count = NULL;
    uint32_t key[KEY_WORDS], other[KEY_WORDS];
    int any_normal = 0, any_color = 0, any_st = 0, rc = -1;
    uint32_t vtx_num = 0;

    while (cap < 2 * corners) cap *= 2;
    table = niffi_malloc(VA(s), cap * sizeof *table);
    vtx_of = niffi_malloc(VA(s), (corners ? corners : 1) * sizeof *vtx_of);
    prim_of = niffi_malloc(VA(s), ((size_t)s->material_num + 1) * sizeof *prim_of);
    prim_count = niffi_calloc(VA(s), (size_t)s->material_num + 1, sizeof *prim_count);
    if (!table || !vtx_of || !prim_of || !prim_count) goto done;

    /* Corners without a normal take their face's, when the mesh has any. */
    for (size_t i = 0; i < corners; i++) any_normal |= b->corner[i].has_normal;
    if (any_normal) {
        for (uint32_t t = 0; t < b->tri_num; t++) {
            niffi_corner *c = &b->corner[3 * (size_t)t];
            if (c[0].has_normal && c[1].has_normal && c[2].has_normal) continue;
            float n[3];
            face_normal(m, c, n);
            for (int k = 0; k < 3; k++) {
                if (c[k].has_normal) continue;
                memcpy(c[k].normal, n, sizeof n);
                c[k].has_normal = 1;
            }
        }
    }

    memset(table, 0xff, cap * sizeof *table);
    for (size_t i = 0; i < corners; i++) {
        corner_key(&b->corner[i], key);
        size_t h = key_hash(key) & (cap - 1);
        for (;;) {
            uint32_t v = table[h];
            if (v == NIFF_NONE) {
                table[h] = (uint32_t)i; /* first corner of a new vertex */
                vtx_of[i] = vtx_num++;
                break;
            }
            corner_key(&b->corner[v], other);
            if (memcmp(key, other, sizeof key) == 0) {
                vtx_of[i] = vtx_of[v];
                break;
            }
            h = (h + 1) & (cap - 1);
        }
        any_color |= b->corner[i].has_color;
        any_st |= b->corner[i].has_st;
    }

    m->vtx_num = vtx_num;
    m->position = niffi_view_alloc(s, vtx_num, 3 * sizeof(float));
    m->vtx_part = niffi_view_alloc(s, vtx_num, sizeof(uint32_t));
    m->vtx_index = niffi_view_alloc(s, vtx_num, sizeof(uint32_t));
    m->vtx_nv = niffi_view_alloc(s, vtx_num, sizeof(uint32_t));
    m->vtx_st = niffi_view_alloc(s, vtx_num, sizeof(uint32_t));
    m->posed_position = niffi_view_alloc(s, vtx_num, 3 * sizeof(float));
    if (any_normal) m->normal = niffi_view_alloc(s, vtx_num, 3 * sizeof(float));
    if (any_normal) m->posed_normal = niffi_view_alloc(s, vtx_num, 3 * sizeof(float));
    if (any_color) m->color = niffi_view_alloc(s, vtx_num, 4 * sizeof(float));
    if (any_st) m->st = niffi_view_alloc(s, vtx_num, 2 * sizeof(float));
    if (!m->position || !m->vtx_part || !m->vtx_index || !m->vtx_nv || !m->vtx_st ||
        !m->posed_position || (any_normal && (!m->normal || !m->posed_normal)) ||
        (any_color && !m->color) || (any_st && !m->st))
        goto done;
    for (size_t i = 0; i < corners; i++) {
        const niffi_corner *c = &b->corner[i];
        uint32_t v = vtx_of[i]; /* every corner of a vertex holds the same values */
        const niff_view_part *part = &m->part[c->part];
        memcpy(&m->position[3 * (size_t)v], &part->position[0][3 * (size_t)c->vtx],
               3 * sizeof(float));
        m->vtx_part[v] = c->part;
        m->vtx_index[v] = c->vtx;
        m->vtx_nv[v] = c->nv;
        m->vtx_st[v] = c->st_index;
        if (m->normal) memcpy(&m->normal[3 * (size_t)v], c->normal, 3 * sizeof(float));
        if (m->color) {
            static const float white[4] = {1, 1, 1, 1};
            memcpy(&m->color[4 * (size_t)v], c->has_color ? c->color : white, 4 * sizeof(float));
        }
        if (m->st) {
            m->st[2 * (size_t)v] = c->has_st ? c->st[0] : 0.0f;
            m->st[2 * (size_t)v + 1] = c->has_st ? c->st[1] : 0.0f;
        }
    }

    /* primitives, in the order their materials first appear */
    memset(prim_of, 0xff, ((size_t)s->material_num + 1) * sizeof *prim_of);
    m->prim_num = 0;
    for (uint32_t t = 0; t < b->tri_num; t++) {
        uint32_t mat = b->tri_mat[t];
        if (prim_of[mat] == NIFF_NONE) prim_of[mat] = m->prim_num++;
        prim_count[prim_of[mat]]++;
    }
    m->prim = niffi_view_alloc(s, m->prim_num ? m->prim_num : 1, sizeof *m->prim);
    if (!m->prim) goto done;
    for (uint32_t mat = 0; mat < s->material_num; mat++) {
        uint32_t p = prim_of[mat];
        if (p == NIFF_NONE) continue;
        m->prim[p].material = mat;
        m->prim[p].index = niffi_view_alloc(s, prim_count[p], 3 * sizeof(uint32_t));
        if (!m->prim[p].index) goto done;
    }
    for (uint32_t t = 0; t < b->tri_num; t++) {
        niff_view_primitive *p = &m->prim[prim_of[b->tri_mat[t]]];
        for (int k = 0; k < 3; k++)
            p->index[3 * (size_t)p->tri_num + k] = vtx_of[3 * (size_t)t + k];
        p->tri_num++;
    }
    rc = 0;
done:
    niffi_free(VA(s), table);
    niffi_free(VA(s), vtx_of);
    niffi_free(VA(s), prim_of);
    niffi_free(VA(s), prim_count);
    return rc;
}

/* ------------------------------------------------------------ LOD levels */

/* hidden[node] = 1 for every node under an LOD level other than the chosen
 * one, in the hierarchy niff_pose builds. */
static uint8_t *lod_hidden(niff_view *s, const niff_pose *pose, uint32_t level)
{
    const niff_file *f = s->file;
    uint32_t n = pose->node_num;
    uint8_t *state =
        niffi_calloc(VA(s), n ? n : 1, 1); /* 0 unknown, 1 visible, 2 hidden, 3 hidden root */
    uint32_t *path = niffi_malloc(VA(s), (n ? n : 1) * sizeof *path);
    if (!state || !path) {
        niffi_free(VA(s), state);
        niffi_free(VA(s), path);
        return NULL;
    }
    for (uint32_t o = 0; o < f->obj_list.obj_num; o++) {
        const niff_obj *obj = &f->obj_list.obj[o];
        if (obj->obj_lod_num == 0) continue;
        uint32_t keep = level < obj->obj_lod_num ? level : obj->obj_lod_num - 1;
        for (uint32_t k = 0; k < obj->obj_lod_num; k++)
            if (k != keep && obj->obj_lod_link[k] < n && obj->obj_lod_link[k] != o)
                state[obj->obj_lod_link[k]] = 3;
    }
    for (uint32_t id = 0; id < n; id++) {
        uint32_t len = 0, x = id;
        uint8_t value = 1;
        while (x != NIFF_NONE && state[x] == 0 && len < n) {
            path[len++] = x;
            x = pose->parent[x];
        }
        if (x != NIFF_NONE && state[x] != 0) value = state[x] == 1 ? 1 : 2;
        for (uint32_t k = 0; k < len; k++) state[path[k]] = value;
    }
    niffi_free(VA(s), path);
    for (uint32_t id = 0; id < n; id++) state[id] = state[id] >= 2;
    return state;
}

/* ------------------------------------------------------------ the scene */

static int add_mesh(niff_view *s, uint32_t obj, uint32_t shape_index)
{
    const niff_file *f = s->file;
    const niff_shape *shape = &f->shape_list.shape[shape_index];
    uint32_t kind = shape->kind_of_node_for_geometry;
    uint32_t geometry = shape->shape_tri_link, tri_cap = 0;
    niffi_view *in = s->internal_;
    niffi_mesh_build b;
    int rc;

    if (NIFF_VERSION_NIFF(f->file_header.version) != NIFF_VERSION_2_0 || kind == 0)
        kind = NIFF_TAG_TRI_GROUP;
    if (kind == NIFF_TAG_TRI_GROUP && geometry < f->tri_list.tri_group_num)
        tri_cap = f->tri_list.tri_group[geometry].tri_num;
    else if (kind == NIFF_TAG_ENVELOPE && geometry < f->envelope_list.envelope_num)
        tri_cap = f->envelope_list.envelope[geometry].envelope_tri_num;
    else if (kind == NIFF_TAG_CLUSTER_SHAPE && geometry < f->cluster_list.cluster_shape_num)
        tri_cap = f->cluster_list.cluster_shape[geometry].cluster_tri_num;
    else {
        niffi_view_note(s, "Shape %u: geometry 0x%08x %u does not exist: not exported",
                        (unsigned)shape_index, (unsigned)kind, (unsigned)geometry);
        s->dropped_mesh_num++;
        return 0;
    }

    if (niffi_view_grow(s, &s->mesh, &in->mesh_cap, (size_t)s->mesh_num + 1, 8) != 0) return -1;
    niff_view_mesh *m = &s->mesh[s->mesh_num];
    memset(m, 0, sizeof *m);
    m->obj = obj;
    m->shape = shape_index;
    m->geometry_kind = kind;
    m->geometry_index = geometry;
    m->name_index = shape->shape_name_index;
    m->internal_ = niffi_view_alloc(s, 1, sizeof *m->internal_);
    if (!m->internal_) return -1;

    memset(&b, 0, sizeof b);
    b.scene = s;
    b.mesh = m;
    b.obj = obj;
    b.shape = shape_index;
    b.tri_cap = tri_cap;
    b.tri_mat = niffi_malloc(VA(s), (tri_cap ? tri_cap : 1) * sizeof *b.tri_mat);
    b.corner = niffi_malloc(VA(s), (tri_cap ? (size_t)tri_cap : 1) * 3 * sizeof *b.corner);
    if (!b.tri_mat || !b.corner) {
        niffi_free(VA(s), b.tri_mat);
        niffi_free(VA(s), b.corner);
        return -1;
    }
    if (kind == NIFF_TAG_TRI_GROUP)
        rc = niffi_view_tri_group(&b, geometry);
    else if (kind == NIFF_TAG_ENVELOPE)
        rc = niffi_view_envelope(&b, geometry);
    else
        rc = niffi_view_cluster_shape(&b, geometry);
    if (rc == 0) rc = mesh_finish(&b);
    if (rc == 0 && kind == NIFF_TAG_TRI_GROUP) rc = niffi_view_tri_group_keys(&b, geometry);
    niffi_free(VA(s), b.tri_mat);
    niffi_free(VA(s), b.corner);
    if (rc != 0) { /* the mesh is not counted: niff_view_free would not see these */
        if (m->internal_->env) niff_envelope_free(m->internal_->env);
        niffi_free(VA(s), m->internal_->out);
        if (rc < 0) return -1;
        s->dropped_mesh_num++;
        return 0;
    }
    s->dropped_tri_num += tri_cap - b.tri_num;
    s->mesh_num++;
    return 0;
}

static niff_view *fail(niff_view *s, niff_error *err)
{
    int over = s && s->internal_ &&
               (s->internal_->over_limit ||
                (s->internal_->arena && niffi_arena_over_budget(s->internal_->arena)));
    if (over)
        niffi_error_set(err, NIFF_E_LIMIT_ALLOC, 0, 0, "",
                        "the scene would take more than max_alloc bytes");
    else
        niffi_error_set(err, NIFF_E_OUT_OF_MEMORY, 0, 0, "", "out of memory gathering the scene");
    niff_view_free(s);
    return NULL;
}

niff_view *niff_view_create(const niff_file *f, const niff_view_opts *opts, niff_error *err)
{
    niff_view *s;
    niff_pose *pose;
    uint8_t *hidden;
    niff_error perr;

    niffi_error_clear(err);
    if (!f) {
        niffi_error_set(err, NIFF_E_INVALID_ARGUMENT, 0, 0, "", "no file");
        return NULL;
    }
    s = niffi_calloc(opts ? &opts->allocator : NULL, 1, sizeof *s);
    if (!s) return fail(s, err);
    s->allocator_ = niffi_allocator_of(opts ? &opts->allocator : NULL);
    s->file = f;
    s->internal_ = niffi_calloc(VA(s), 1, sizeof *s->internal_);
    if (!s->internal_) return fail(s, err);
    if (opts) s->internal_->opts = *opts;
    s->internal_->opts.eval.allocator =
        niffi_allocator_nested(&s->internal_->opts.eval.allocator, &s->allocator_);
    s->internal_->arena = niffi_arena_new(
        s->internal_->opts.max_alloc ? s->internal_->opts.max_alloc : NIFF_DEFAULT_MAX_ALLOC,
        VA(s));
    s->internal_->tex_texture = niffi_calloc(VA(s), f->tex_list.tex_num + 1u, sizeof(uint32_t));
    if (!s->internal_->arena || !s->internal_->tex_texture) return fail(s, err);

    niff_pose_opts po;
    memset(&po, 0, sizeof po);
    po.allocator = s->allocator_;
    pose = niff_pose_create(f, &po, &perr);
    if (!pose) return fail(s, err);
    hidden = lod_hidden(s, pose, s->internal_->opts.lod);
    niff_pose_free(pose);
    if (!hidden) return fail(s, err);

    for (uint32_t o = 0; o < f->obj_list.obj_num; o++) {
        uint32_t shape = f->obj_list.obj[o].obj_shape_link;
        if (shape == NIFF_NONE) continue;
        if (shape >= f->shape_list.shape_num) {
            niffi_view_note(s, "Obj %u: obj_shape_link %u is out of range: not exported",
                            (unsigned)o, (unsigned)shape);
            s->dropped_mesh_num++;
            continue;
        }
        if (hidden[o]) {
            s->hidden_shape_num++;
            continue;
        }
        if (add_mesh(s, o, shape) != 0) {
            niffi_free(VA(s), hidden);
            return fail(s, err);
        }
    }
    niffi_free(VA(s), hidden);
    if (s->hidden_shape_num)
        niffi_view_note(s, "%u Shape(s) under other LOD levels than %u: not exported",
                        (unsigned)s->hidden_shape_num, (unsigned)s->internal_->opts.lod);
    if (s->dropped_tri_num)
        niffi_view_note(s, "%u triangle(s) naming a vertex or part that does not exist: dropped",
                        (unsigned)s->dropped_tri_num);
    return s;
}

void niff_view_free(niff_view *s)
{
    if (!s) return;
    for (uint32_t i = 0; i < s->mesh_num; i++) {
        niffi_view_mesh *in = s->mesh[i].internal_;
        if (!in) continue;
        niff_envelope_free(in->env);
        niffi_free(VA(s), in->out);
    }
    niffi_free(VA(s), s->mesh);
    niffi_free(VA(s), s->material);
    niffi_free(VA(s), s->texture);
    niffi_free(VA(s), s->image);
    if (s->internal_) {
        niffi_arena_free(s->internal_->arena);
        niffi_free(VA(s), s->internal_->tex_texture);
        niffi_free(VA(s), s->internal_->mat_cache);
        niffi_free(VA(s), s->internal_->needs);
        niffi_free(VA(s), s->internal_);
    }
    niff_allocator a = s->allocator_;
    niffi_free(&a, s);
}

/* ------------------------------------------------------------ posing */

/* The normal matrix (cofactors of the 3x3 part: the inverse-transpose times
 * the determinant, which the renormalisation removes; a mirror flips the
 * sign back). */
static void normal_matrix(const niff_mat34 *m, float n[3][3])
{
    const float(*a)[4] = m->m;
    n[0][0] = a[1][1] * a[2][2] - a[1][2] * a[2][1];
    n[0][1] = a[1][2] * a[2][0] - a[1][0] * a[2][2];
    n[0][2] = a[1][0] * a[2][1] - a[1][1] * a[2][0];
    n[1][0] = a[2][1] * a[0][2] - a[2][2] * a[0][1];
    n[1][1] = a[2][2] * a[0][0] - a[2][0] * a[0][2];
    n[1][2] = a[2][0] * a[0][1] - a[2][1] * a[0][0];
    n[2][0] = a[0][1] * a[1][2] - a[0][2] * a[1][1];
    n[2][1] = a[0][2] * a[1][0] - a[0][0] * a[1][2];
    n[2][2] = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    float det = a[0][0] * n[0][0] + a[0][1] * n[0][1] + a[0][2] * n[0][2];
    if (det < 0)
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++) n[r][c] = -n[r][c];
}

static void unit(float v[3])
{
    float len = sqrtf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (len > 0 && isfinite(len)) {
        for (int i = 0; i < 3; i++) v[i] /= len;
    } else {
        v[0] = v[1] = v[2] = 0;
    }
}

/* Position and normal of vertex v at `frame` in its node space (shape keys). */
static void shape_at(const niff_view_mesh *m, uint32_t v, float frame, float p[3], float n[3])
{
    memcpy(p, &m->position[3 * (size_t)v], 3 * sizeof(float));
    if (m->normal) memcpy(n, &m->normal[3 * (size_t)v], 3 * sizeof(float));
    if (m->key_num == 0) return;
    uint32_t k = 0;
    while (k + 1 < m->key_num && !(frame < m->key[k + 1].frame)) k++;
    const niff_view_shape_key *a = &m->key[k], *b = k + 1 < m->key_num ? &m->key[k + 1] : a;
    float u = 0;
    if (b != a && b->frame > a->frame && frame > a->frame)
        u = (frame - a->frame) / (b->frame - a->frame);
    if (!(frame > m->key[0].frame)) {
        a = b = &m->key[0];
        u = 0;
    }
    for (int i = 0; i < 3; i++) {
        size_t x = 3 * (size_t)v + (size_t)i;
        p[i] = a->position[x] + u * (b->position[x] - a->position[x]);
        if (m->normal && a->normal && b->normal)
            n[i] = a->normal[x] + u * (b->normal[x] - a->normal[x]);
    }
}

void niff_view_pose(niff_view *s, const niff_mat34 *node_world, float frame)
{
    if (!s || !node_world) return;
    for (uint32_t i = 0; i < s->mesh_num; i++) {
        niff_view_mesh *m = &s->mesh[i];
        niffi_view_mesh *in = m->internal_;
        if (in->env) {
            niff_envelope_evaluate(in->env, node_world, in->out);
            for (uint32_t k = 0; k < m->part_num; k++) {
                const niff_eval_part *ep = &in->env->part[in->eval_part[k]];
                if (ep->kind == NIFF_TAG_MORPH_PART) m->part[k].angle = in->out[ep->angle];
            }
        }
        for (uint32_t v = 0; v < m->vtx_num; v++) {
            const niff_view_part *part = &m->part[m->vtx_part[v]];
            float *po = &m->posed_position[3 * (size_t)v];
            float *no = m->posed_normal ? &m->posed_normal[3 * (size_t)v] : NULL;
            if (in->env) {
                const niff_eval_part *ep = &in->env->part[in->eval_part[m->vtx_part[v]]];
                uint32_t x = m->vtx_index[v], nv = m->vtx_nv[v];
                po[0] = in->out[ep->x + x];
                po[1] = in->out[ep->y + x];
                po[2] = in->out[ep->z + x];
                if (no && nv != NIFF_NONE && nv < ep->nv_num) {
                    no[0] = in->out[ep->nx + nv];
                    no[1] = in->out[ep->ny + nv];
                    no[2] = in->out[ep->nz + nv];
                } else if (no) {
                    /* a face normal made by the gathering: the part's first node */
                    float nm[3][3];
                    const float *n0 = &m->normal[3 * (size_t)v];
                    normal_matrix(&node_world[part->node[0]], nm);
                    for (int r = 0; r < 3; r++)
                        no[r] = nm[r][0] * n0[0] + nm[r][1] * n0[1] + nm[r][2] * n0[2];
                    unit(no);
                }
                continue;
            }
            float p[3], n[3] = {0, 0, 0}, nm[3][3];
            const niff_mat34 *w = &node_world[part->node[0]];
            shape_at(m, v, frame, p, n);
            niffi_mat34_point(w, p, po);
            if (no) {
                normal_matrix(w, nm);
                for (int r = 0; r < 3; r++)
                    no[r] = nm[r][0] * n[0] + nm[r][1] * n[1] + nm[r][2] * n[2];
                unit(no);
            }
        }
    }
}
