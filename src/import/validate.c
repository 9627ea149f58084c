/* Checks the scene description before anything is built, so that a bad
 * input fails with an error naming the mesh, bone, node or key, and the
 * passes after this one can index without checking. */
#include <math.h>
#include <stdio.h>

#include "import/internal.h"

#define SCENE(...)    niffi_import_fail(im, NIFF_E_IMPORT_SCENE, __VA_ARGS__)
#define GEOMETRY(...) niffi_import_fail(im, NIFF_E_IMPORT_GEOMETRY, __VA_ARGS__)

static int finite_n(const float *v, uint32_t n)
{
    for (uint32_t i = 0; i < n; i++)
        if (!isfinite(v[i])) return 0;
    return 1;
}

static int check_nodes(niffi_import *im)
{
    const niff_import_scene *s = im->scene;
    char b[48];
    if (s->node_num && !s->node) return SCENE("node is NULL", "%s", "scene.node");
    if (s->node_num > NIFF_DEFAULT_MAX_COUNT / 2)
        return SCENE("too many nodes", "scene.node_num = %u", s->node_num);
    for (uint32_t i = 0; i < s->node_num; i++) {
        const niff_import_node *n = &s->node[i];
        if (n->parent != NIFF_NONE && n->parent >= i)
            return SCENE("a node's parent must come before it", "node[%u](%s).parent", i,
                         niffi_import_label(n->name, b));
        if (!finite_n(n->transform, 16))
            return SCENE("transform is not finite", "node[%u](%s).transform", i,
                         niffi_import_label(n->name, b));
    }
    return 1;
}

static int check_bone(niffi_import *im, uint32_t m, uint32_t k)
{
    const niff_import_mesh *mesh = &im->scene->mesh[m];
    const niff_import_bone *bone = &mesh->bone[k];
    char mb[48], bb[48];
    const char *ml = niffi_import_label(mesh->name, mb), *bl = niffi_import_label(bone->name, bb);
    double off[16], inv[16];
    if (bone->node != NIFF_NONE && bone->node >= im->scene->node_num)
        return SCENE("bone names no node of the scene", "mesh[%u](%s).bone[%u](%s).node", m, ml, k,
                     bl);
    if (!finite_n(bone->offset, 16))
        return SCENE("offset matrix is not finite", "mesh[%u](%s).bone[%u](%s).offset", m, ml, k,
                     bl);
    niffi_m4_from_float(off, bone->offset);
    if (!niffi_m4_inverse(inv, off))
        return SCENE("offset matrix cannot be inverted", "mesh[%u](%s).bone[%u](%s).offset", m, ml,
                     k, bl);
    if (bone->weight_num && (!bone->vertex || !bone->weight))
        return SCENE("weights are NULL", "mesh[%u](%s).bone[%u](%s).weight", m, ml, k, bl);
    for (uint32_t w = 0; w < bone->weight_num; w++) {
        if (bone->vertex[w] >= mesh->vertex_num)
            return SCENE("weight names no vertex of the mesh",
                         "mesh[%u](%s).bone[%u](%s).vertex[%u]", m, ml, k, bl, w);
        if (!isfinite(bone->weight[w]) || bone->weight[w] < 0.0f)
            return niffi_import_fail(im, NIFF_E_IMPORT_WEIGHTS, "weight is negative or not finite",
                                     "mesh[%u](%s).bone[%u](%s).weight[%u]", m, ml, k, bl, w);
    }
    return 1;
}

static int check_attribute(niffi_import *im, uint32_t m, const float *v, uint32_t per,
                           const char *what)
{
    const niff_import_mesh *mesh = &im->scene->mesh[m];
    char b[48];
    if (!v) return 1;
    for (uint32_t i = 0; i < mesh->vertex_num; i++)
        if (!finite_n(v + (size_t)i * per, per))
            return GEOMETRY("value is not finite (NaN or infinite)", "mesh[%u](%s).vertex[%u].%s",
                            m, niffi_import_label(mesh->name, b), i, what);
    return 1;
}

static int check_mesh(niffi_import *im, uint32_t m)
{
    const niff_import_scene *s = im->scene;
    const niff_import_mesh *mesh = &s->mesh[m];
    char b[48];
    const char *ml = niffi_import_label(mesh->name, b);
    if (mesh->node >= s->node_num)
        return SCENE("mesh names no node of the scene", "mesh[%u](%s).node", m, ml);
    if (mesh->material != NIFF_NONE && mesh->material >= s->material_num)
        return SCENE("mesh names no material of the scene", "mesh[%u](%s).material", m, ml);
    if (mesh->vertex_num == 0) return GEOMETRY("mesh has no vertices", "mesh[%u](%s)", m, ml);
    if (mesh->vertex_num > NIFF_DEFAULT_MAX_COUNT)
        return GEOMETRY("mesh has more than 2^24 vertices (NIFF's per-group limit)",
                        "mesh[%u](%s).vertex_num = %u", m, ml, mesh->vertex_num);
    if (mesh->triangle_num > NIFF_DEFAULT_MAX_COUNT)
        return GEOMETRY("mesh has more than 2^24 triangles", "mesh[%u](%s).triangle_num = %u", m,
                        ml, mesh->triangle_num);
    if (!mesh->position) return GEOMETRY("position is NULL", "mesh[%u](%s).position", m, ml);
    if (mesh->triangle_num && !mesh->triangle)
        return GEOMETRY("triangle is NULL", "mesh[%u](%s).triangle", m, ml);
    if (mesh->bone_num && !mesh->bone) return SCENE("bone is NULL", "mesh[%u](%s).bone", m, ml);
    if (!check_attribute(im, m, mesh->position, 3, "position") ||
        !check_attribute(im, m, mesh->normal, 3, "normal") ||
        !check_attribute(im, m, mesh->color, 4, "color") ||
        !check_attribute(im, m, mesh->st, 2, "st"))
        return 0;
    for (uint32_t t = 0; t < mesh->triangle_num; t++)
        for (int c = 0; c < 3; c++)
            if (mesh->triangle[(size_t)t * 3 + c] >= mesh->vertex_num)
                return GEOMETRY("triangle names no vertex of the mesh",
                                "mesh[%u](%s).triangle[%u][%d]", m, ml, t, c);
    for (uint32_t k = 0; k < mesh->bone_num; k++)
        if (!check_bone(im, m, k)) return 0;
    if (mesh->target_num && !mesh->target)
        return SCENE("target is NULL", "mesh[%u](%s).target", m, ml);
    for (uint32_t t = 0; t < mesh->target_num; t++) {
        const niff_import_morph_target *x = &mesh->target[t];
        char what[48];
        if (!x->position)
            return GEOMETRY("position is NULL", "mesh[%u](%s).target[%u].position", m, ml, t);
        if (!isfinite(x->weight))
            return SCENE("weight is not finite", "mesh[%u](%s).target[%u].weight", m, ml, t);
        snprintf(what, sizeof what, "target[%u].position", t);
        if (!check_attribute(im, m, x->position, 3, what)) return 0;
        snprintf(what, sizeof what, "target[%u].normal", t);
        if (!check_attribute(im, m, x->normal, 3, what)) return 0;
    }
    return 1;
}

static int check_materials(niffi_import *im)
{
    const niff_import_scene *s = im->scene;
    char b[48];
    if (s->material_num && !s->material) return SCENE("material is NULL", "%s", "scene.material");
    if (s->image_num && !s->image) return SCENE("image is NULL", "%s", "scene.image");
    for (uint32_t i = 0; i < s->material_num; i++) {
        const niff_import_material *m = &s->material[i];
        if (m->image != NIFF_NONE && m->image >= s->image_num)
            return SCENE("material names no image of the scene", "material[%u](%s).image", i,
                         niffi_import_label(m->name, b));
        if (!finite_n(m->diffuse, 4) || !finite_n(m->ambient, 4) || !finite_n(m->emission, 4))
            return SCENE("colour is not finite", "material[%u](%s)", i,
                         niffi_import_label(m->name, b));
    }
    for (uint32_t i = 0; i < s->image_num; i++) {
        const niff_import_image *g = &s->image[i];
        if (g->width == 0 || g->height == 0 || !g->rgba ||
            (uint64_t)g->width * g->height > ((uint64_t)1 << 26))
            return SCENE("image needs 1 to 2^26 pixels and its RGBA data", "image[%u](%s)", i,
                         niffi_import_label(g->name, b));
    }
    return 1;
}

static int check_vec_keys(niffi_import *im, const niff_import_vec_key *k, uint32_t n, uint32_t a,
                          uint32_t c, const char *what)
{
    if (n && !k) return SCENE("keys are NULL", "animation[%u].channel[%u].%s", a, c, what);
    for (uint32_t i = 0; i < n; i++) {
        if (!isfinite(k[i].time) || !finite_n(k[i].value, 3))
            return SCENE("key is not finite", "animation[%u].channel[%u].%s[%u]", a, c, what, i);
        if (i > 0 && k[i].time < k[i - 1].time)
            return SCENE("keys go back in time", "animation[%u].channel[%u].%s[%u]", a, c, what, i);
    }
    return 1;
}

static int check_animation(niffi_import *im, uint32_t a)
{
    const niff_import_animation *an = &im->scene->animation[a];
    if (!isfinite(an->ticks_per_second) || an->ticks_per_second < 0.0 || !isfinite(an->duration))
        return SCENE("ticks_per_second or duration is not a finite, non-negative number",
                     "animation[%u]", a);
    if (an->channel_num && !an->channel) return SCENE("channel is NULL", "animation[%u]", a);
    for (uint32_t c = 0; c < an->channel_num; c++) {
        const niff_import_channel *ch = &an->channel[c];
        if (ch->node >= im->scene->node_num)
            return SCENE("channel names no node of the scene", "animation[%u].channel[%u].node", a,
                         c);
        if (!check_vec_keys(im, ch->position, ch->position_num, a, c, "position") ||
            !check_vec_keys(im, ch->scale, ch->scale_num, a, c, "scale"))
            return 0;
        if (ch->rotation_num && !ch->rotation)
            return SCENE("keys are NULL", "animation[%u].channel[%u].rotation", a, c);
        for (uint32_t i = 0; i < ch->rotation_num; i++) {
            const niff_import_quat_key *k = &ch->rotation[i];
            float l = k->value[0] * k->value[0] + k->value[1] * k->value[1] +
                      k->value[2] * k->value[2] + k->value[3] * k->value[3];
            if (!isfinite(k->time) || !finite_n(k->value, 4) || !(l > 1e-12f))
                return SCENE("key is not a finite, non-zero quaternion",
                             "animation[%u].channel[%u].rotation[%u]", a, c, i);
            if (i > 0 && k->time < ch->rotation[i - 1].time)
                return SCENE("keys go back in time", "animation[%u].channel[%u].rotation[%u]", a, c,
                             i);
        }
    }
    if (an->morph_channel_num && !an->morph_channel)
        return SCENE("morph_channel is NULL", "animation[%u]", a);
    for (uint32_t c = 0; c < an->morph_channel_num; c++) {
        const niff_import_morph_channel *ch = &an->morph_channel[c];
        if (ch->node >= im->scene->node_num)
            return SCENE("channel names no node of the scene",
                         "animation[%u].morph_channel[%u].node", a, c);
        if (ch->key_num && !ch->key)
            return SCENE("keys are NULL", "animation[%u].morph_channel[%u].key", a, c);
        for (uint32_t i = 0; i < ch->key_num; i++) {
            const niff_import_weight_key *k = &ch->key[i];
            if (!isfinite(k->time))
                return SCENE("key is not finite", "animation[%u].morph_channel[%u].key[%u]", a, c,
                             i);
            if (i > 0 && k->time < ch->key[i - 1].time)
                return SCENE("keys go back in time", "animation[%u].morph_channel[%u].key[%u]", a,
                             c, i);
            if (k->value_num && (!k->target || !k->weight))
                return SCENE("values are NULL", "animation[%u].morph_channel[%u].key[%u]", a, c, i);
            for (uint32_t j = 0; j < k->value_num; j++)
                if (!isfinite(k->weight[j]))
                    return SCENE("weight is not finite",
                                 "animation[%u].morph_channel[%u].key[%u].weight[%u]", a, c, i, j);
        }
    }
    return 1;
}

int niffi_import_validate(niffi_import *im)
{
    const niff_import_scene *s = im->scene;
    if (!check_nodes(im)) return 0;
    if (s->mesh_num && !s->mesh) return SCENE("mesh is NULL", "%s", "scene.mesh");
    for (uint32_t m = 0; m < s->mesh_num; m++)
        if (!check_mesh(im, m)) return 0;
    if (!check_materials(im)) return 0;
    if (s->animation_num && !s->animation)
        return SCENE("animation is NULL", "%s", "scene.animation");
    for (uint32_t a = 0; a < s->animation_num; a++)
        if (!check_animation(im, a)) return 0;
    return 1;
}
