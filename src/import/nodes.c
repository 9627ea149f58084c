/* The Obj hierarchy and the bind pose (docs/import.md, "Nodes").
 *
 * Obj 0 is NIFF_Scene_Root, an identity null Obj linked from the scene (as
 * real files have it); every node of the description follows in node order,
 * and the nodes the importer adds after them. A node with more than 32
 * children (spec §3.5) gets null Objs between it and its children, 32
 * children each. Each Obj's STATIC Anim is the node's bind-pose local
 * transform: a bone's bind-pose world matrix comes from its offset matrix,
 * every other node keeps its rest transform relative to its parent. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "import/internal.h"
#include "util/alloc.h"

#define CHILD_MAX NIFF_OBJ_CHILD_MAX

static int oom(niffi_import *im)
{
    return niffi_import_fail(im, NIFF_E_OUT_OF_MEMORY, "out of memory", "%s", "import");
}

static int has_triangles(const niff_import_mesh *m)
{
    return m->triangle_num > 0;
}

/* Two bones without a node are one added node when they sit under the same
 * mesh node with the same name and offset. */
static uint32_t find_added_bone(const niffi_import *im, uint32_t first, uint32_t parent,
                                const char *name, const double inv[16])
{
    for (uint32_t i = first; i < im->node_num; i++) {
        const niffi_import_node *n = &im->node[i];
        if (n->parent == parent && n->is_bone &&
            strcmp(n->name ? n->name : "", name ? name : "") == 0 &&
            niffi_m4_diff(n->rest_local, inv) < 1e-9)
            return i;
    }
    return NIFF_NONE;
}

/* Fills im->node: the description's nodes, then one node per bone that
 * names none (under the mesh's node, rest transform = inverse offset) and
 * one per node holding both rigid and skinned meshes. */
static int collect_nodes(niffi_import *im)
{
    const niff_import_scene *s = im->scene;
    uint32_t bones = 0, extra = 0;
    for (uint32_t m = 0; m < s->mesh_num; m++) {
        bones += s->mesh[m].bone_num;
        for (uint32_t k = 0; k < s->mesh[m].bone_num; k++)
            if (s->mesh[m].bone[k].node == NIFF_NONE) extra++;
    }
    extra += s->node_num; /* at most one rigid holder per node */
    im->node = niffi_calloc(&im->opts.allocator, (size_t)s->node_num + extra, sizeof *im->node);
    im->bone_node = niffi_calloc(&im->opts.allocator, bones ? bones : 1, sizeof *im->bone_node);
    im->bone_base =
        niffi_calloc(&im->opts.allocator, s->mesh_num ? s->mesh_num : 1, sizeof *im->bone_base);
    if (!im->node || !im->bone_node || !im->bone_base) return oom(im);
    for (uint32_t i = 0; i < s->node_num; i++) {
        niffi_import_node *n = &im->node[i];
        n->name = s->node[i].name;
        n->parent = s->node[i].parent;
        n->rigid_node = i;
        niffi_m4_from_float(n->rest_local, s->node[i].transform);
    }
    im->node_num = s->node_num;
    bones = 0;
    for (uint32_t m = 0; m < s->mesh_num; m++) {
        const niff_import_mesh *mesh = &s->mesh[m];
        im->bone_base[m] = bones;
        for (uint32_t k = 0; k < mesh->bone_num; k++, bones++) {
            const niff_import_bone *b = &mesh->bone[k];
            if (b->node != NIFF_NONE) {
                im->bone_node[bones] = b->node;
                continue;
            }
            double off[16], inv[16];
            niffi_m4_from_float(off, b->offset);
            niffi_m4_inverse(inv, off); /* validate.c: invertible */
            uint32_t id = find_added_bone(im, s->node_num, mesh->node, b->name, inv);
            if (id == NIFF_NONE) {
                char mb[48], bb[48];
                id = im->node_num++;
                niffi_import_node *n = &im->node[id];
                n->name = b->name;
                n->parent = mesh->node;
                n->rigid_node = id;
                n->is_bone = 1; /* marks it for find_added_bone; set again below */
                memcpy(n->rest_local, inv, sizeof inv);
                niffi_import_note(im,
                                  "mesh %s: bone %s names no node; it got an Obj of its own under "
                                  "the mesh's node, at its bind pose",
                                  niffi_import_label(mesh->name, mb),
                                  niffi_import_label(b->name, bb));
            }
            im->bone_node[bones] = id;
        }
    }
    for (uint32_t i = 0; i < s->node_num; i++) {
        int rigid = 0, skinned = 0;
        for (uint32_t m = 0; m < s->mesh_num; m++) {
            if (s->mesh[m].node != i || !has_triangles(&s->mesh[m])) continue;
            if (s->mesh[m].bone_num)
                skinned = 1;
            else
                rigid = 1;
        }
        if (rigid && skinned) {
            uint32_t id = im->node_num++;
            niffi_import_node *n = &im->node[id];
            n->name = NULL; /* named "<node>_rigid" in make_objs */
            n->parent = i;
            n->rigid_node = id;
            niffi_m4_identity(n->rest_local);
            im->node[i].rigid_node = id;
        }
    }
    return 1;
}

static void rest_pose(niffi_import *im)
{
    for (uint32_t i = 0; i < im->node_num; i++) {
        niffi_import_node *n = &im->node[i];
        if (n->parent == NIFF_NONE)
            memcpy(n->rest_world, n->rest_local, sizeof n->rest_world);
        else
            niffi_m4_mul(n->rest_world, im->node[n->parent].rest_world, n->rest_local);
        n->is_bone = 0;
    }
}

/* Bind world matrices and bind locals. */
static void bind_pose(niffi_import *im)
{
    const niff_import_scene *s = im->scene;
    /* a bone's bind-pose world matrix: mesh node's rest world · offset⁻¹ */
    for (uint32_t m = 0; m < s->mesh_num; m++) {
        const niff_import_mesh *mesh = &s->mesh[m];
        for (uint32_t k = 0; k < mesh->bone_num; k++) {
            niffi_import_node *n = &im->node[im->bone_node[im->bone_base[m] + k]];
            double off[16], inv[16], bw[16];
            niffi_m4_from_float(off, mesh->bone[k].offset);
            niffi_m4_inverse(inv, off);
            niffi_m4_mul(bw, im->node[mesh->node].rest_world, inv);
            if (!n->is_bone) {
                n->is_bone = 1;
                memcpy(n->bind_world, bw, sizeof bw);
            } else if (niffi_m4_diff(n->bind_world, bw) > 1e-4 * im->size) {
                char mb[48], bb[48];
                niffi_import_note(im,
                                  "mesh %s: bone %s is bound at another pose than in an earlier "
                                  "mesh; the first bind pose is the Obj's",
                                  niffi_import_label(mesh->name, mb),
                                  niffi_import_label(mesh->bone[k].name, bb));
            }
        }
    }
    for (uint32_t i = 0; i < im->node_num; i++) {
        niffi_import_node *n = &im->node[i];
        const double *pw = n->parent == NIFF_NONE ? NULL : im->node[n->parent].bind_world;
        if (!n->is_bone) {
            if (pw)
                niffi_m4_mul(n->bind_world, pw, n->rest_local);
            else
                memcpy(n->bind_world, n->rest_local, sizeof n->bind_world);
        }
        double pinv[16];
        if (pw && niffi_m4_inverse(pinv, pw))
            niffi_m4_mul(n->bind_local, pinv, n->bind_world);
        else
            memcpy(n->bind_local, pw ? n->rest_local : n->bind_world, sizeof n->bind_local);
    }
}

/* The model size: the diagonal of the rest-pose bounding box of every mesh
 * (a skin's vertices are where its mesh node puts them at bind time). */
static void model_size(niffi_import *im)
{
    const niff_import_scene *s = im->scene;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (uint32_t m = 0; m < s->mesh_num; m++) {
        const niff_import_mesh *mesh = &s->mesh[m];
        const double *w = im->node[mesh->node].rest_world;
        for (uint32_t v = 0; v < mesh->vertex_num; v++) {
            double p[3] = {mesh->position[3 * (size_t)v], mesh->position[3 * (size_t)v + 1],
                           mesh->position[3 * (size_t)v + 2]},
                   q[3];
            niffi_m4_point(w, p, q);
            for (int c = 0; c < 3; c++) lo[c] = fmin(lo[c], q[c]), hi[c] = fmax(hi[c], q[c]);
        }
    }
    double d = 0.0;
    if (lo[0] <= hi[0])
        d = sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                 (hi[2] - lo[2]) * (hi[2] - lo[2]));
    im->size = d > 0.0 && isfinite(d) ? d : 1.0;
}

static niff_transform to_transform(const niffi_trs *x)
{
    niff_transform t;
    for (int c = 0; c < 3; c++) {
        t.translate[c] = (float)x->t[c];
        t.rotate_axis[c] = (float)x->e[c];
        t.scale[c] = (float)x->s[c];
    }
    t.anim_rot_mtx_order = x->order;
    return t;
}

/* Null Objs under `obj` so that `n` children find room, 32 each; returns the
 * first of the ceil(n/32) Objs the children hang under (they are
 * consecutive), or NIFF_NONE. */
static uint32_t make_slots(niffi_import *im, uint32_t obj, uint32_t n, uint32_t name)
{
    uint32_t groups = (n + CHILD_MAX - 1) / CHILD_MAX;
    uint32_t parent_first = obj, parents = 1;
    if (groups > CHILD_MAX) {
        parent_first = make_slots(im, obj, groups, name);
        if (parent_first == NIFF_NONE) return NIFF_NONE;
        parents = (groups + CHILD_MAX - 1) / CHILD_MAX;
    }
    uint32_t first = im->f->obj_list.obj_num;
    for (uint32_t g = 0; g < groups; g++) {
        uint32_t p = parents == 1 ? obj : parent_first + g / CHILD_MAX;
        if (niff_add_obj(im->f, name, p, NULL, im->err) == NIFF_NONE) return NIFF_NONE;
        im->report->null_obj_num++;
    }
    return first;
}

/* Children per Obj parent: the nodes (the roots count as children of
 * NIFF_Scene_Root, index node_num here). */
static int make_objs(niffi_import *im)
{
    niff_file *f = im->f;
    uint32_t root_children = 0, root_first = 0;
    for (uint32_t i = 0; i < im->node_num; i++) {
        uint32_t p = im->node[i].parent;
        if (p == NIFF_NONE)
            root_children++;
        else
            im->node[p].child_num++;
    }
    uint32_t root_name = niff_add_name(f, "NIFF_Scene_Root", im->err);
    if (root_name == NIFF_NONE || niff_add_obj(f, root_name, NIFF_NONE, NULL, im->err) == NIFF_NONE)
        return 0;
    uint32_t null_name = NIFF_NONE, root_seen = 0;
    if (root_children > CHILD_MAX || im->node_num > 0) {
        null_name = niff_add_name(f, "null_group", im->err);
        if (null_name == NIFF_NONE) return 0;
    }
    if (root_children > CHILD_MAX) {
        root_first = make_slots(im, 0, root_children, null_name);
        if (root_first == NIFF_NONE) return 0;
        niffi_import_note(im, "NIFF_Scene_Root has %u children: null Objs hold 32 each",
                          root_children);
    }
    for (uint32_t i = 0; i < im->node_num; i++) {
        niffi_import_node *n = &im->node[i];
        uint32_t parent_obj;
        if (n->parent == NIFF_NONE) {
            parent_obj = root_children > CHILD_MAX ? root_first + root_seen / CHILD_MAX : 0;
            root_seen++;
        } else {
            niffi_import_node *p = &im->node[n->parent];
            parent_obj =
                p->child_num > CHILD_MAX ? p->child_obj_first + p->child_seen / CHILD_MAX : p->obj;
            p->child_seen++;
        }
        uint32_t name;
        if (n->name || i < im->scene->node_num) {
            name = niffi_import_name(im, n->name, "node", i);
        } else { /* a rigid holder: "<node>_rigid" */
            char buf[256];
            const char *pn =
                im->f->name_list.name[f->obj_list.obj[im->node[n->parent].obj].obj_name_index].name;
            snprintf(buf, sizeof buf, "%.240s_rigid", pn);
            name = niff_add_name(f, buf, im->err);
        }
        if (name == NIFF_NONE) return 0;
        niff_transform xf = to_transform(&n->bind_trs);
        n->obj = niff_add_obj(f, name, parent_obj, &xf, im->err);
        if (n->obj == NIFF_NONE) return 0;
        if (n->child_num > CHILD_MAX) {
            n->child_obj_first = make_slots(im, n->obj, n->child_num, null_name);
            if (n->child_obj_first == NIFF_NONE) return 0;
            char b[48];
            niffi_import_note(im, "node %s has %u children: null Objs hold 32 each",
                              niffi_import_label(n->name, b), n->child_num);
        }
    }
    return 1;
}

int niffi_import_nodes(niffi_import *im)
{
    if (!collect_nodes(im)) return 0;
    rest_pose(im);
    model_size(im);
    bind_pose(im);
    double worst = 0.0;
    for (uint32_t i = 0; i < im->node_num; i++) {
        niffi_import_node *n = &im->node[i];
        n->bind_trs.order = niffi_import_rot_order(im, i);
        double r = niffi_m4_to_trs(n->bind_local, NULL, &n->bind_trs);
        worst = fmax(worst, r);
    }
    if (worst > 1e-5 * im->size)
        niffi_import_note(im,
                          "a bind-pose transform has shear that T*R*S cannot hold (largest matrix "
                          "difference %.3g)",
                          worst);
    return make_objs(im);
}
