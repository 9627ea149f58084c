/* The builder (include/niff/build.h): makes and extends models in memory.
 * This file: the model itself, names and the group lists; objects.c the
 * Objs, their animation and the IK chains; geometry.c Shapes, Parts, Mats,
 * textures and TriGroups; envelope.c the EnvelopeList; common.c what they
 * share.
 *
 * Growth without a capacity field: an array the builder appends to always
 * has room for ceil_pow2(count) elements, so it only has to move when an
 * append crosses a power of two. The arena never frees, so a move leaves the
 * old copy behind; the copies sum to less than the final array, which keeps
 * the waste below 2x. */
#include <stdio.h>
#include <string.h>

#include "build/build_internal.h"
#include "rules/rules.h"
#include "util/arena.h"

/* ---- the model ----------------------------------------------------------------- */

static void set_list_order(niff_file *f)
{
    uint32_t n = niffi_is_niff2(f) ? NIFF_LIST_COUNT : NIFF_LIST_FIRST_NIFF2;
    for (uint32_t i = 0; i < n; i++) f->list_order[i] = (niff_list_id)i;
    f->list_order_num = n;
}

niff_file *niff_new(uint32_t version, niff_error *err)
{
    return niff_new_opts(version, NULL, err);
}

niff_file *niff_new_opts(uint32_t version, const niff_build_opts *opts, niff_error *err)
{
    uint32_t niff_version = NIFF_VERSION_NIFF(version);
    if (niff_version != NIFF_VERSION_1_0 && niff_version != NIFF_VERSION_2_0) {
        niffi_build_fail(err, NIFF_E_VERSION, "version is neither NIFF 1.0 nor NIFF 2.0", "%s",
                         "FileHeader.version");
        return NULL;
    }
    size_t budget = opts && opts->max_alloc ? opts->max_alloc : NIFF_DEFAULT_MAX_ALLOC;
    /* every later allocation of the builder is a block of this arena */
    niffi_arena *arena = niffi_arena_new(budget, opts ? &opts->allocator : NULL);
    niff_file *f = arena ? niffi_arena_alloc(arena, sizeof *f) : NULL;
    if (!f) {
        if (arena && niffi_arena_over_budget(arena))
            niffi_build_fail(err, NIFF_E_LIMIT_ALLOC, "model would exceed the allocation limit",
                             "%s", "");
        else
            niffi_build_fail(err, NIFF_E_OUT_OF_MEMORY, "out of memory", "%s", "");
        niffi_arena_free(arena);
        return NULL;
    }
    f->arena_ = arena;
    f->file_header.version = version;
    set_list_order(f);
    uint32_t scene_name = niff_add_name(f, "scene", err);
    if (scene_name == NIFF_NONE) {
        niff_free(f);
        return NULL;
    }
    f->scene_list.scene_name_index = scene_name;
    return f;
}

/* ---- names --------------------------------------------------------------------- */

/* Store `name` in `n` with the padding of new names (always >= 1 NUL). */
static int store_name(niff_file *f, niff_name *n, const char *name, niff_error *err)
{
    if (!name || niffi_name_bad_char(name) != NIFFI_NAME_OK) {
        niffi_build_fail_arg(err, "a name must be printable ASCII without spaces (0x21-0x7e)",
                             "NameList.name[%u].name", n->this_name_index);
        return 0;
    }
    size_t len = strlen(name);
    if (len > NIFF_DEFAULT_MAX_ALLOC / 2) {
        niffi_build_fail_arg(err, "name too long", "NameList.name[%u].name", n->this_name_index);
        return 0;
    }
    char *copy = niffi_strdup(f, name);
    if (!copy) {
        niffi_build_fail_alloc(f, err, "NameList.name");
        return 0;
    }
    n->name = copy;
    n->name_pad = 4 - (uint32_t)(len % 4);
    return 1;
}

uint32_t niff_add_name(niff_file *f, const char *name, niff_error *err)
{
    if (!niffi_build_model_ok(f, 0, err)) return NIFF_NONE;
    niff_name_list *l = &f->name_list;
    APPEND_(f, l->name, l->name_num, "NameList.name", err);
    niff_name *n = &l->name[l->name_num];
    n->this_name_index = l->name_num;
    if (!store_name(f, n, name, err)) return NIFF_NONE;
    return l->name_num++;
}

int niff_set_name(niff_file *f, uint32_t name_index, const char *name, niff_error *err)
{
    if (!niffi_build_model_ok(f, 0, err)) return -1;
    if (!niffi_build_name_ok(f, name_index)) {
        niffi_build_fail_arg(err, "no such name", "NameList.name[%u]", name_index);
        return -1;
    }
    return store_name(f, &f->name_list.name[name_index], name, err) ? 0 : -1;
}

/* ---- groups ---------------------------------------------------------------------- */

uint32_t niff_add_vtx_group(niff_file *f, uint32_t name_index, const niff_vtx *vtx,
                            uint32_t vtx_num, niff_error *err)
{
    if (!niffi_build_model_ok(f, 0, err)) return NIFF_NONE;
    niff_vtx_list *l = &f->vtx_list;
    if (!niffi_build_name_ok(f, name_index))
        return niffi_build_fail_arg(err, "no such name",
                                    "VtxList.vtx_group[%u].vtx_group_name_index", l->vtx_group_num);
    niff_vtx *copy =
        niffi_build_copy_array(f, vtx, vtx_num, sizeof *vtx, "VtxList.vtx_group.vtx", err);
    if (vtx_num && !copy) return NIFF_NONE;
    APPEND_(f, l->vtx_group, l->vtx_group_num, "VtxList.vtx_group", err);
    niff_vtx_group *g = &l->vtx_group[l->vtx_group_num];
    g->this_vtx_group_index = l->vtx_group_num;
    g->vtx_group_name_index = name_index;
    g->vtx_num = vtx_num;
    g->vtx = copy;
    return l->vtx_group_num++;
}

uint32_t niff_add_vtx_nv_group(niff_file *f, const niff_vector *vtx_nv, uint32_t vtx_nv_num,
                               niff_error *err)
{
    if (!niffi_build_model_ok(f, 0, err)) return NIFF_NONE;
    niff_vector_list *l = &f->vector_list;
    niff_vector *copy = niffi_build_copy_array(f, vtx_nv, vtx_nv_num, sizeof *vtx_nv,
                                               "VectorList.vtx_nv_group.vtx_nv", err);
    if (vtx_nv_num && !copy) return NIFF_NONE;
    APPEND_(f, l->vtx_nv_group, l->vtx_nv_group_num, "VectorList.vtx_nv_group", err);
    niff_vtx_nv_group *g = &l->vtx_nv_group[l->vtx_nv_group_num];
    g->this_vtx_nv_group_index = l->vtx_nv_group_num;
    g->vtx_nv_num = vtx_nv_num;
    g->vtx_nv = copy;
    return l->vtx_nv_group_num++;
}

uint32_t niff_add_tri_nv_group(niff_file *f, const niff_vector *tri_nv, uint32_t tri_nv_num,
                               niff_error *err)
{
    if (!niffi_build_model_ok(f, 0, err)) return NIFF_NONE;
    niff_vector_list *l = &f->vector_list;
    niff_vector *copy = niffi_build_copy_array(f, tri_nv, tri_nv_num, sizeof *tri_nv,
                                               "VectorList.tri_nv_group.tri_nv", err);
    if (tri_nv_num && !copy) return NIFF_NONE;
    APPEND_(f, l->tri_nv_group, l->tri_nv_group_num, "VectorList.tri_nv_group", err);
    niff_tri_nv_group *g = &l->tri_nv_group[l->tri_nv_group_num];
    g->this_tri_nv_group_index = l->tri_nv_group_num;
    g->tri_nv_num = tri_nv_num;
    g->tri_nv = copy;
    return l->tri_nv_group_num++;
}

uint32_t niff_add_vtx_color_group(niff_file *f, const niff_color *vtx_color, uint32_t vtx_color_num,
                                  niff_error *err)
{
    if (!niffi_build_model_ok(f, 0, err)) return NIFF_NONE;
    niff_color_list *l = &f->color_list;
    niff_color *copy = niffi_build_copy_array(f, vtx_color, vtx_color_num, sizeof *vtx_color,
                                              "ColorList.vtx_color_group.vtx_color", err);
    if (vtx_color_num && !copy) return NIFF_NONE;
    APPEND_(f, l->vtx_color_group, l->vtx_color_group_num, "ColorList.vtx_color_group", err);
    niff_vtx_color_group *g = &l->vtx_color_group[l->vtx_color_group_num];
    g->this_vtx_color_group_index = l->vtx_color_group_num;
    g->vtx_color_num = vtx_color_num;
    g->vtx_color = copy;
    return l->vtx_color_group_num++;
}

uint32_t niff_add_tri_color_group(niff_file *f, const niff_color *tri_color, uint32_t tri_color_num,
                                  niff_error *err)
{
    if (!niffi_build_model_ok(f, 0, err)) return NIFF_NONE;
    niff_color_list *l = &f->color_list;
    niff_color *copy = niffi_build_copy_array(f, tri_color, tri_color_num, sizeof *tri_color,
                                              "ColorList.tri_color_group.tri_color", err);
    if (tri_color_num && !copy) return NIFF_NONE;
    APPEND_(f, l->tri_color_group, l->tri_color_group_num, "ColorList.tri_color_group", err);
    niff_tri_color_group *g = &l->tri_color_group[l->tri_color_group_num];
    g->this_tri_color_group_index = l->tri_color_group_num;
    g->tri_color_num = tri_color_num;
    g->tri_color = copy;
    return l->tri_color_group_num++;
}

uint32_t niff_add_st_group(niff_file *f, const niff_st *st, uint32_t st_num, niff_error *err)
{
    if (!niffi_build_model_ok(f, 0, err)) return NIFF_NONE;
    niff_st_list *l = &f->st_list;
    niff_st *copy = niffi_build_copy_array(f, st, st_num, sizeof *st, "StList.st_group.st", err);
    if (st_num && !copy) return NIFF_NONE;
    APPEND_(f, l->st_group, l->st_group_num, "StList.st_group", err);
    niff_st_group *g = &l->st_group[l->st_group_num];
    g->this_st_group_index = l->st_group_num;
    g->st_num = st_num;
    g->st = copy;
    return l->st_group_num++;
}

uint32_t niff_add_weight_group(niff_file *f, uint32_t name_index, const float *weight,
                               uint32_t weight_num, niff_error *err)
{
    if (!niffi_build_model_ok(f, 1, err)) return NIFF_NONE;
    niff_weight_list *l = &f->weight_list;
    if (!niffi_build_name_ok(f, name_index))
        return niffi_build_fail_arg(err, "no such name",
                                    "WeightList.weight_group[%u].weight_group_name_index",
                                    l->weight_group_num);
    float *copy = niffi_build_copy_array(f, weight, weight_num, sizeof *weight,
                                         "WeightList.weight_group.weight", err);
    if (weight_num && !copy) return NIFF_NONE;
    APPEND_(f, l->weight_group, l->weight_group_num, "WeightList.weight_group", err);
    niff_weight_group *g = &l->weight_group[l->weight_group_num];
    g->this_weight_group_index = l->weight_group_num;
    g->weight_group_name_index = name_index;
    g->weight_num = weight_num;
    g->weight = copy;
    return l->weight_group_num++;
}
