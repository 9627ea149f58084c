/* Meshes without bones (docs/import.md, "Rigid meshes"): every such mesh of
 * one node goes into one TriGroup, drawn by one Shape on the node's Obj
 * (or, when the node also holds a skin, on its "<node>_rigid" child), with
 * one Part per mesh carrying the mesh's Mat. Vertices stay in the node's
 * space; every per-vertex group is index-aligned with the VtxGroup. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "import/internal.h"
#include "util/alloc.h"

void niffi_import_face_normal(const niff_import_mesh *m, uint32_t t, double n[3])
{
    const uint32_t *v = &m->triangle[(size_t)t * 3];
    const float *a = &m->position[(size_t)v[0] * 3], *b = &m->position[(size_t)v[1] * 3],
                *c = &m->position[(size_t)v[2] * 3];
    double e0[3] = {(double)b[0] - a[0], (double)b[1] - a[1], (double)b[2] - a[2]};
    double e1[3] = {(double)c[0] - a[0], (double)c[1] - a[1], (double)c[2] - a[2]};
    n[0] = e0[1] * e1[2] - e0[2] * e1[1];
    n[1] = e0[2] * e1[0] - e0[0] * e1[2];
    n[2] = e0[0] * e1[1] - e0[1] * e1[0];
    double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (l > 0.0 && isfinite(l)) {
        for (int k = 0; k < 3; k++) n[k] /= l;
    } else {
        n[0] = n[1] = 0.0, n[2] = 1.0; /* a degenerate triangle */
    }
}

void niffi_import_vertex_normal(const niff_import_mesh *m, const double *smooth, uint32_t v,
                                double n[3])
{
    if (m->normal) {
        const float *s = &m->normal[(size_t)v * 3];
        double l = sqrt((double)s[0] * s[0] + (double)s[1] * s[1] + (double)s[2] * s[2]);
        for (int k = 0; k < 3; k++) n[k] = l > 0.0 ? s[k] / l : 0.0;
        return;
    }
    for (int k = 0; k < 3; k++) n[k] = smooth[(size_t)v * 3 + k];
}

double *niffi_import_smooth_normals(const niff_import_mesh *m, const niff_allocator *alloc)
{
    if (m->normal) return NULL;
    double *n = niffi_calloc(alloc, (size_t)m->vertex_num * 3, sizeof *n);
    if (!n) return NULL;
    for (uint32_t t = 0; t < m->triangle_num; t++) {
        double f[3];
        niffi_import_face_normal(m, t, f);
        for (int c = 0; c < 3; c++)
            for (int k = 0; k < 3; k++) n[(size_t)m->triangle[(size_t)t * 3 + c] * 3 + k] += f[k];
    }
    for (uint32_t v = 0; v < m->vertex_num; v++) {
        double *p = &n[(size_t)v * 3], l = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        for (int k = 0; k < 3; k++) p[k] = l > 0.0 ? p[k] / l : 0.0;
    }
    return n;
}

typedef struct rigid_arrays {
    const niff_allocator *alloc;
    niff_vtx *vtx;
    niff_vector *nv, *tri_nv;
    niff_color *color;
    niff_st *st;
} rigid_arrays;

static void free_arrays(rigid_arrays *a)
{
    niffi_free(a->alloc, a->vtx);
    niffi_free(a->alloc, a->nv);
    niffi_free(a->alloc, a->tri_nv);
    niffi_free(a->alloc, a->color);
    niffi_free(a->alloc, a->st);
}

/* Concatenates the node's rigid meshes into a. */
static int gather(niffi_import *im, uint32_t node, rigid_arrays *a, uint32_t vtx_num,
                  uint32_t tri_num, int *has_color, int *has_st)
{
    const niff_import_scene *s = im->scene;
    a->vtx = niffi_malloc(&im->opts.allocator, (size_t)vtx_num * sizeof *a->vtx);
    a->nv = niffi_malloc(&im->opts.allocator, (size_t)vtx_num * sizeof *a->nv);
    a->tri_nv = niffi_malloc(&im->opts.allocator, (size_t)tri_num * sizeof *a->tri_nv);
    a->color = niffi_malloc(&im->opts.allocator, (size_t)vtx_num * sizeof *a->color);
    a->st = niffi_malloc(&im->opts.allocator, (size_t)vtx_num * sizeof *a->st);
    if (!a->vtx || !a->nv || !a->tri_nv || !a->color || !a->st)
        return niffi_import_fail(im, NIFF_E_OUT_OF_MEMORY, "out of memory", "%s", "import");
    /* positions and normals: the shape at the TriGroup's first shape key
     * (the base, or the targets' default weights, without one) */
    if (!niffi_import_rigid_shape(im, node, niffi_import_shape_frame(im, node), a->vtx, a->nv))
        return 0;
    uint32_t v0 = 0, t0 = 0;
    for (uint32_t m = 0; m < s->mesh_num; m++) {
        const niff_import_mesh *mesh = &s->mesh[m];
        if (!niffi_import_is_rigid(mesh, node)) continue;
        for (uint32_t v = 0; v < mesh->vertex_num; v++) {
            if (mesh->color) {
                const float *c = &mesh->color[(size_t)v * 4];
                a->color[v0 + v] = (niff_color){c[0], c[1], c[2], c[3]};
                *has_color = 1;
            } else {
                a->color[v0 + v] = (niff_color){1, 1, 1, 1};
            }
            if (mesh->st) {
                a->st[v0 + v] = (niff_st){mesh->st[(size_t)v * 2], mesh->st[(size_t)v * 2 + 1]};
                *has_st = 1;
            } else {
                a->st[v0 + v] = (niff_st){0, 0};
            }
        }
        for (uint32_t t = 0; t < mesh->triangle_num; t++) {
            double n[3];
            niffi_import_face_normal(mesh, t, n);
            a->tri_nv[t0 + t] = (niff_vector){(float)n[0], (float)n[1], (float)n[2]};
        }
        v0 += mesh->vertex_num;
        t0 += mesh->triangle_num;
    }
    return 1;
}

static uint32_t mat_index(const niffi_import *im, const niff_import_mesh *m)
{
    return m->material == NIFF_NONE ? NIFF_USE_SHAPE_MAT : im->mat_of[m->material];
}

static int rigid_node(niffi_import *im, uint32_t node)
{
    const niff_import_scene *s = im->scene;
    niff_file *f = im->f;
    uint64_t vtx_num = 0, tri_num = 0;
    for (uint32_t m = 0; m < s->mesh_num; m++)
        if (niffi_import_is_rigid(&s->mesh[m], node))
            vtx_num += s->mesh[m].vertex_num, tri_num += s->mesh[m].triangle_num;
    if (vtx_num == 0) return 1;
    char b[48];
    if (vtx_num > NIFF_DEFAULT_MAX_COUNT || tri_num > NIFF_DEFAULT_MAX_COUNT)
        return niffi_import_fail(im, NIFF_E_IMPORT_GEOMETRY,
                                 "the node's meshes have more than 2^24 vertices or triangles",
                                 "node[%u](%s)", node, niffi_import_label(s->node[node].name, b));
    rigid_arrays a;
    memset(&a, 0, sizeof a);
    a.alloc = &im->opts.allocator;
    int has_color = 0, has_st = 0, ok = 0;
    if (!gather(im, node, &a, (uint32_t)vtx_num, (uint32_t)tri_num, &has_color, &has_st)) goto done;
    uint32_t obj = im->node[im->node[node].rigid_node].obj;
    /* the Shape and its groups take the mesh's name where the node holds one
     * named mesh (glTF's "Cylinder", not its unnamed node's "nodes[1]"), the
     * node's otherwise; each Part has its mesh's name either way */
    uint32_t name = f->obj_list.obj[obj].obj_name_index, rigid_num = 0, only = NIFF_NONE;
    for (uint32_t m = 0; m < s->mesh_num; m++)
        if (niffi_import_is_rigid(&s->mesh[m], node)) rigid_num++, only = m;
    if (rigid_num == 1 && s->mesh[only].name && s->mesh[only].name[0]) {
        name = niffi_import_name(im, s->mesh[only].name, "mesh", only);
        if (name == NIFF_NONE) goto done;
    }
    niff_groups g;
    g.vtx_group_index = niff_add_vtx_group(f, name, a.vtx, (uint32_t)vtx_num, im->err);
    g.vtx_nv_group_index = niff_add_vtx_nv_group(f, a.nv, (uint32_t)vtx_num, im->err);
    g.tri_nv_group_index = niff_add_tri_nv_group(f, a.tri_nv, (uint32_t)tri_num, im->err);
    g.vtx_color_group_index =
        has_color ? niff_add_vtx_color_group(f, a.color, (uint32_t)vtx_num, im->err) : NIFF_NONE;
    g.tri_color_group_index = NIFF_NONE;
    g.st_group_index = has_st ? niff_add_st_group(f, a.st, (uint32_t)vtx_num, im->err) : NIFF_NONE;
    if (g.vtx_group_index == NIFF_NONE || g.vtx_nv_group_index == NIFF_NONE ||
        g.tri_nv_group_index == NIFF_NONE || (has_color && g.vtx_color_group_index == NIFF_NONE) ||
        (has_st && g.st_group_index == NIFF_NONE))
        goto done;
    uint32_t tg = niff_add_tri_group(f, name, &g, im->err);
    if (tg == NIFF_NONE) goto done;
    uint32_t first_mesh = NIFF_NONE;
    for (uint32_t m = 0; m < s->mesh_num && first_mesh == NIFF_NONE; m++)
        if (niffi_import_is_rigid(&s->mesh[m], node)) first_mesh = m;
    uint32_t shape = niff_add_shape(f, name, obj, NIFF_TAG_TRI_GROUP, tg,
                                    s->mesh[first_mesh].material == NIFF_NONE
                                        ? NIFF_NONE
                                        : im->mat_of[s->mesh[first_mesh].material],
                                    im->err);
    if (shape == NIFF_NONE) goto done;
    uint32_t v0 = 0, t0 = 0;
    for (uint32_t m = 0; m < s->mesh_num; m++) {
        const niff_import_mesh *mesh = &s->mesh[m];
        if (!niffi_import_is_rigid(mesh, node)) continue;
        uint32_t *tri_index =
            niffi_malloc(&im->opts.allocator, (size_t)mesh->triangle_num * sizeof *tri_index);
        if (!tri_index) {
            niffi_import_fail(im, NIFF_E_OUT_OF_MEMORY, "out of memory", "%s", "import");
            goto done;
        }
        for (uint32_t t = 0; t < mesh->triangle_num; t++) {
            const uint32_t *c = &mesh->triangle[(size_t)t * 3];
            niff_tri tri;
            memset(&tri, 0, sizeof tri);
            tri.tri_nv_index = t0 + t;
            tri.tri_color_index = NIFF_NONE;
            tri.vtx_index0 = tri.vtx_nv_index0 = v0 + c[0];
            tri.vtx_index1 = tri.vtx_nv_index1 = v0 + c[1];
            tri.vtx_index2 = tri.vtx_nv_index2 = v0 + c[2];
            tri.st_index0 = has_st ? v0 + c[0] : NIFF_NONE;
            tri.st_index1 = has_st ? v0 + c[1] : NIFF_NONE;
            tri.st_index2 = has_st ? v0 + c[2] : NIFF_NONE;
            tri.vtx_color_index0 = has_color ? v0 + c[0] : NIFF_NONE;
            tri.vtx_color_index1 = has_color ? v0 + c[1] : NIFF_NONE;
            tri.vtx_color_index2 = has_color ? v0 + c[2] : NIFF_NONE;
            tri_index[t] = niff_add_tri(f, tg, &tri, im->err);
            if (tri_index[t] == NIFF_NONE) {
                niffi_free(&im->opts.allocator, tri_index);
                goto done;
            }
        }
        uint32_t part_name = niffi_import_name(im, mesh->name, "mesh", m);
        uint32_t part = part_name == NIFF_NONE
                            ? NIFF_NONE
                            : niff_add_part(f, part_name, shape, mat_index(im, mesh), tri_index,
                                            mesh->triangle_num, im->err);
        niffi_free(&im->opts.allocator, tri_index);
        if (part == NIFF_NONE) goto done;
        v0 += mesh->vertex_num;
        t0 += mesh->triangle_num;
    }
    if (!niffi_import_shape_keys(im, node, tg)) goto done;
    im->report->tri_num += (uint32_t)tri_num;
    ok = 1;
done:
    free_arrays(&a);
    return ok;
}

int niffi_import_rigid_meshes(niffi_import *im)
{
    const niff_import_scene *s = im->scene;
    for (uint32_t m = 0; m < s->mesh_num; m++) {
        im->report->vertex_num += s->mesh[m].vertex_num;
        if (s->mesh[m].triangle_num == 0) {
            char b[48];
            niffi_import_note(im, "mesh %s has no triangles: left out",
                              niffi_import_label(s->mesh[m].name, b));
        }
    }
    for (uint32_t node = 0; node < s->node_num; node++)
        if (!rigid_node(im, node)) return 0;
    return 1;
}
