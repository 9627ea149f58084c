/* The builder (include/niff/build.h): makes and extends models in memory.
 *
 * Growth without a capacity field: an array the builder appends to always
 * has room for ceil_pow2(count) elements, so it only has to move when an
 * append crosses a power of two. The arena never frees, so a move leaves the
 * old copy behind; the copies sum to less than the final array, which keeps
 * the waste below 2x. */
#include "niff/build.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "format/schema.h"
#include "rules/rules.h"
#include "util/arena.h"
#include "util/error.h"

/* ---- errors and argument checks ------------------------------------------- */

static uint32_t fail(niff_error *err, niff_code code, const char *message, const char *path_fmt,
                     ...) NIFFI_PRINTF(4, 5);

/* Sets *err (the path is printf-style) and returns NIFF_NONE. */
static uint32_t fail(niff_error *err, niff_code code, const char *message, const char *path_fmt,
                     ...)
{
    char path[NIFF_PATH_MAX];
    va_list ap;
    va_start(ap, path_fmt);
    vsnprintf(path, sizeof path, path_fmt, ap);
    va_end(ap);
    niffi_error_set(err, code, 0, 0, path, "%s", message);
    return NIFF_NONE;
}

static uint32_t fail_arg(niff_error *err, const char *message, const char *path_fmt, uint32_t i)
{
    return fail(err, NIFF_E_INVALID_ARGUMENT, message, path_fmt, i);
}

static uint32_t fail_alloc(niff_file *f, niff_error *err, const char *what)
{
    if (niffi_arena_over_budget(f->arena_))
        return fail(err, NIFF_E_LIMIT_ALLOC, "model would exceed the allocation limit", "%s", what);
    return fail(err, NIFF_E_OUT_OF_MEMORY, "out of memory", "%s", what);
}

/* A model read from a file has exactly sized arrays: appending would run
 * past them, so only models from niff_new are extended. */
static int model_ok(const niff_file *f, int needs_niff2, niff_error *err)
{
    if (!f || !f->arena_) {
        fail(err, NIFF_E_INVALID_ARGUMENT, "no model", "%s", "");
        return 0;
    }
    if (f->file_header.file_size != 0) {
        fail(err, NIFF_E_INVALID_ARGUMENT, "the builder only extends models made by niff_new", "%s",
             "FileHeader.file_size");
        return 0;
    }
    if (needs_niff2 && !niffi_is_niff2(f)) {
        fail(err, NIFF_E_INVALID_ARGUMENT, "this element exists only in NIFF 2.0", "%s",
             "FileHeader.version");
        return 0;
    }
    return 1;
}

/* An index that must name an existing element, or may also be NIFF_NONE. */
static int in_range(uint32_t index, uint32_t num)
{
    return index < num;
}

static int none_or_in_range(uint32_t index, uint32_t num)
{
    return index == NIFF_NONE || index < num;
}

static int name_ok(const niff_file *f, uint32_t name_index)
{
    return in_range(name_index, f->name_list.name_num);
}

/* Elements in the list a kind_of_* word names (0 for other kinds). */
static uint32_t node_list_num(const niff_file *f, uint32_t kind)
{
    switch (kind) {
    case NIFF_TAG_OBJ_LIST: return f->obj_list.obj_num;
    case NIFF_TAG_CHAIN_ROOT_LIST: return f->chain_root_list.chain_root_num;
    case NIFF_TAG_JOINT_LIST: return f->joint_list.joint_num;
    case NIFF_TAG_EFFECTOR_LIST: return f->effector_list.effector_num;
    default: return 0;
    }
}

/* The member of `g` that names no group of its list, or NULL. The names
 * lack the prefix of the structure (full_weighted_, weight_, morph_). */
static const char *bad_group(const niff_file *f, const niff_groups *g)
{
    if (!none_or_in_range(g->vtx_group_index, f->vtx_list.vtx_group_num)) return "vtx_group_index";
    if (!none_or_in_range(g->vtx_nv_group_index, f->vector_list.vtx_nv_group_num))
        return "vtx_nv_group_index";
    if (!none_or_in_range(g->tri_nv_group_index, f->vector_list.tri_nv_group_num))
        return "tri_nv_group_index";
    if (!none_or_in_range(g->vtx_color_group_index, f->color_list.vtx_color_group_num))
        return "vtx_color_group_index";
    if (!none_or_in_range(g->tri_color_group_index, f->color_list.tri_color_group_num))
        return "tri_color_group_index";
    if (!none_or_in_range(g->st_group_index, f->st_list.st_group_num)) return "st_group_index";
    return NULL;
}

/* Vertices in VtxGroup `index` (0 for NIFF_NONE). */
static uint32_t vtx_num_of(const niff_file *f, uint32_t index)
{
    return index == NIFF_NONE ? 0 : f->vtx_list.vtx_group[index].vtx_num;
}

/* ---- memory ------------------------------------------------------------------ */

static int is_pow2_or_zero(uint32_t n)
{
    return (n & (n - 1)) == 0;
}

/* `array` with room for count + 1 elements: the same pointer unless count
 * is 0 or a power of two (the array is full), else a copy twice as large.
 * NULL with *err set on failure. */
static void *grow(niff_file *f, void *array, uint32_t count, size_t elem, const char *what,
                  niff_error *err)
{
    if (!is_pow2_or_zero(count)) return array;
    size_t bytes;
    uint32_t cap = count ? count * 2 : 1;
    if (count >= NIFF_DEFAULT_MAX_COUNT || !niffi_mul_size(cap, elem, &bytes)) {
        fail(err, NIFF_E_LIMIT_COUNT, "too many elements", "%s", what);
        return NULL;
    }
    void *p = niffi_alloc(f, bytes);
    if (!p) {
        fail_alloc(f, err, what);
        return NULL;
    }
    if (count) memcpy(p, array, (size_t)count * elem);
    return p;
}

/* A copy of n elements (NULL when n is 0, or on failure with *err set). */
static void *copy_array(niff_file *f, const void *src, uint32_t n, size_t elem, const char *what,
                        niff_error *err)
{
    size_t bytes;
    if (n == 0) return NULL;
    if (!src) {
        fail(err, NIFF_E_INVALID_ARGUMENT, "array is NULL but its count is not 0", "%s", what);
        return NULL;
    }
    if (n > NIFF_DEFAULT_MAX_COUNT || !niffi_mul_size(n, elem, &bytes)) {
        fail(err, NIFF_E_LIMIT_COUNT, "too many elements", "%s", what);
        return NULL;
    }
    void *p = niffi_alloc(f, bytes);
    if (!p)
        fail_alloc(f, err, what);
    else
        memcpy(p, src, bytes);
    return p;
}

/* Append one uint32_t to a link array; returns its position or NIFF_NONE. */
static uint32_t push_u32(niff_file *f, uint32_t **array, uint32_t *num, uint32_t value,
                         const char *what, niff_error *err)
{
    uint32_t *a = grow(f, *array, *num, sizeof *a, what, err);
    if (!a) return NIFF_NONE;
    a[*num] = value;
    *array = a;
    return (*num)++;
}

/* Makes room for element `num` of the array `arr` (grown as above) and
 * zeroes it, or returns NIFF_NONE from the calling function. */
#define APPEND_(f, arr, num, what, err)                                       \
    do {                                                                      \
        void *grown_ = grow((f), (arr), (num), sizeof *(arr), (what), (err)); \
        if (!grown_) return NIFF_NONE;                                        \
        (arr) = grown_;                                                       \
        memset(&(arr)[(num)], 0, sizeof *(arr));                              \
    } while (0)

/* ---- the model ----------------------------------------------------------------- */

static void set_list_order(niff_file *f)
{
    uint32_t n = niffi_is_niff2(f) ? NIFF_LIST_COUNT : NIFF_LIST_FIRST_NIFF2;
    for (uint32_t i = 0; i < n; i++) f->list_order[i] = (niff_list_id)i;
    f->list_order_num = n;
}

niff_file *niff_new(uint32_t version, niff_error *err)
{
    uint32_t niff_version = NIFF_VERSION_NIFF(version);
    if (niff_version != NIFF_VERSION_1_0 && niff_version != NIFF_VERSION_2_0) {
        fail(err, NIFF_E_VERSION, "version is neither NIFF 1.0 nor NIFF 2.0", "%s",
             "FileHeader.version");
        return NULL;
    }
    niffi_arena *arena = niffi_arena_new(NIFF_DEFAULT_MAX_ALLOC, NULL);
    niff_file *f = arena ? niffi_arena_alloc(arena, sizeof *f) : NULL;
    if (!f) {
        niffi_arena_free(arena);
        fail(err, NIFF_E_OUT_OF_MEMORY, "out of memory", "%s", "");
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

static int name_chars_ok(const char *s)
{
    for (; *s; s++)
        if ((unsigned char)*s < 0x21 || (unsigned char)*s > 0x7e) return 0;
    return 1;
}

/* Store `name` in `n` with the padding of new names (always >= 1 NUL). */
static int store_name(niff_file *f, niff_name *n, const char *name, niff_error *err)
{
    if (!name || !name_chars_ok(name)) {
        fail_arg(err, "a name must be printable ASCII without spaces (0x21-0x7e)",
                 "NameList.name[%u].name", n->this_name_index);
        return 0;
    }
    size_t len = strlen(name);
    if (len > NIFF_DEFAULT_MAX_ALLOC / 2) {
        fail_arg(err, "name too long", "NameList.name[%u].name", n->this_name_index);
        return 0;
    }
    char *copy = niffi_strdup(f, name);
    if (!copy) {
        fail_alloc(f, err, "NameList.name");
        return 0;
    }
    n->name = copy;
    n->name_pad = 4 - (uint32_t)(len % 4);
    return 1;
}

uint32_t niff_add_name(niff_file *f, const char *name, niff_error *err)
{
    if (!model_ok(f, 0, err)) return NIFF_NONE;
    niff_name_list *l = &f->name_list;
    APPEND_(f, l->name, l->name_num, "NameList.name", err);
    niff_name *n = &l->name[l->name_num];
    n->this_name_index = l->name_num;
    if (!store_name(f, n, name, err)) return NIFF_NONE;
    return l->name_num++;
}

int niff_set_name(niff_file *f, uint32_t name_index, const char *name, niff_error *err)
{
    if (!model_ok(f, 0, err)) return -1;
    if (!name_ok(f, name_index)) {
        fail_arg(err, "no such name", "NameList.name[%u]", name_index);
        return -1;
    }
    return store_name(f, &f->name_list.name[name_index], name, err) ? 0 : -1;
}

/* ---- groups ---------------------------------------------------------------------- */

uint32_t niff_add_vtx_group(niff_file *f, uint32_t name_index, const niff_vtx *vtx,
                            uint32_t vtx_num, niff_error *err)
{
    if (!model_ok(f, 0, err)) return NIFF_NONE;
    niff_vtx_list *l = &f->vtx_list;
    if (!name_ok(f, name_index))
        return fail_arg(err, "no such name", "VtxList.vtx_group[%u].vtx_group_name_index",
                        l->vtx_group_num);
    niff_vtx *copy = copy_array(f, vtx, vtx_num, sizeof *vtx, "VtxList.vtx_group.vtx", err);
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
    if (!model_ok(f, 0, err)) return NIFF_NONE;
    niff_vector_list *l = &f->vector_list;
    niff_vector *copy =
        copy_array(f, vtx_nv, vtx_nv_num, sizeof *vtx_nv, "VectorList.vtx_nv_group.vtx_nv", err);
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
    if (!model_ok(f, 0, err)) return NIFF_NONE;
    niff_vector_list *l = &f->vector_list;
    niff_vector *copy =
        copy_array(f, tri_nv, tri_nv_num, sizeof *tri_nv, "VectorList.tri_nv_group.tri_nv", err);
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
    if (!model_ok(f, 0, err)) return NIFF_NONE;
    niff_color_list *l = &f->color_list;
    niff_color *copy = copy_array(f, vtx_color, vtx_color_num, sizeof *vtx_color,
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
    if (!model_ok(f, 0, err)) return NIFF_NONE;
    niff_color_list *l = &f->color_list;
    niff_color *copy = copy_array(f, tri_color, tri_color_num, sizeof *tri_color,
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
    if (!model_ok(f, 0, err)) return NIFF_NONE;
    niff_st_list *l = &f->st_list;
    niff_st *copy = copy_array(f, st, st_num, sizeof *st, "StList.st_group.st", err);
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
    if (!model_ok(f, 1, err)) return NIFF_NONE;
    niff_weight_list *l = &f->weight_list;
    if (!name_ok(f, name_index))
        return fail_arg(err, "no such name", "WeightList.weight_group[%u].weight_group_name_index",
                        l->weight_group_num);
    float *copy =
        copy_array(f, weight, weight_num, sizeof *weight, "WeightList.weight_group.weight", err);
    if (weight_num && !copy) return NIFF_NONE;
    APPEND_(f, l->weight_group, l->weight_group_num, "WeightList.weight_group", err);
    niff_weight_group *g = &l->weight_group[l->weight_group_num];
    g->this_weight_group_index = l->weight_group_num;
    g->weight_group_name_index = name_index;
    g->weight_num = weight_num;
    g->weight = copy;
    return l->weight_group_num++;
}

/* ---- objects ----------------------------------------------------------------------- */

static void set_anim_group_defaults(niff_anim_group *g)
{
    g->anim_type = 0; /* ANIM_TYPE_STATIC */
    g->frame_rate = 30;
    g->anim_loop = 0; /* ANIM_LOOP_ENDLESS */
    g->kind_of_orientation_constraint_node = g->orientation_constraint_node = NIFF_NONE;
    g->kind_of_direction_constraint_node = g->direction_constraint_node = NIFF_NONE;
    g->kind_of_upvector_constraint_node = g->upvector_constraint_node = NIFF_NONE;
    g->kind_of_preferred_axis_constraint_node = g->preferred_axis_constraint_node = NIFF_NONE;
    g->kind_of_position_constraint_node = g->position_constraint_node = NIFF_NONE;
    g->kind_of_unique_scale_constraint_node = g->unique_scale_constraint_node = NIFF_NONE;
    g->kind_of_classical_scale_constraint_node = g->classical_scale_constraint_node = NIFF_NONE;
    g->external_orientation_constraint_file_name_index = NIFF_NONE;
    g->external_orientation_constraint_obj_name_index = NIFF_NONE;
    g->external_direction_constraint_file_name_index = NIFF_NONE;
    g->external_direction_constraint_obj_name_index = NIFF_NONE;
    g->external_upvector_constraint_file_name_index = NIFF_NONE;
    g->external_upvector_constraint_obj_name_index = NIFF_NONE;
    g->external_preferred_axis_constraint_file_name_index = NIFF_NONE;
    g->external_preferred_axis_constraint_obj_name_index = NIFF_NONE;
    g->external_position_constraint_file_name_index = NIFF_NONE;
    g->external_position_constraint_obj_name_index = NIFF_NONE;
    g->external_unique_scale_constraint_file_name_index = NIFF_NONE;
    g->external_unique_scale_constraint_obj_name_index = NIFF_NONE;
    g->external_classical_scale_constraint_file_name_index = NIFF_NONE;
    g->external_classical_scale_constraint_obj_name_index = NIFF_NONE;
}

static void set_static_anim(niff_anim *a, const niff_transform *xf)
{
    static const niff_transform identity = {{0, 0, 0}, {0, 0, 0}, {1, 1, 1}, 0};
    if (!xf) xf = &identity;
    a->anim_tag = NIFF_TAG_ANIM_STATIC;
    a->this_anim_index = 0;
    a->translate_x = xf->translate[0];
    a->translate_y = xf->translate[1];
    a->translate_z = xf->translate[2];
    a->rotate_axis_x = xf->rotate_axis[0];
    a->rotate_axis_y = xf->rotate_axis[1];
    a->rotate_axis_z = xf->rotate_axis[2];
    a->scale_x = xf->scale[0];
    a->scale_y = xf->scale[1];
    a->scale_z = xf->scale[2];
    a->lookat_obj_index = a->upper_obj_index = NIFF_NONE;
}

static int rot_order_ok(uint32_t order)
{
    switch (order) {
    case NIFF_ANIM_ROT_ORDER_XYZ:
    case NIFF_ANIM_ROT_ORDER_XZY:
    case NIFF_ANIM_ROT_ORDER_YXZ:
    case NIFF_ANIM_ROT_ORDER_YZX:
    case NIFF_ANIM_ROT_ORDER_ZXY:
    case NIFF_ANIM_ROT_ORDER_ZYX: return 1;
    default: return 0;
    }
}

/* An AnimGroup with one STATIC Anim; returns its index or NIFF_NONE. */
static uint32_t add_static_anim_group(niff_file *f, uint32_t name_index, const niff_transform *xf,
                                      niff_error *err)
{
    niff_anim_list *l = &f->anim_list;
    uint32_t order =
        xf && xf->anim_rot_mtx_order ? xf->anim_rot_mtx_order : NIFF_ANIM_ROT_ORDER_XYZ;
    if (!rot_order_ok(order))
        return fail_arg(err, "not an ANIM_ROT_ORDER_* value",
                        "AnimList.anim_group[%u].anim_rot_mtx_order", l->anim_group_num);
    niff_anim *anim = niffi_alloc(f, sizeof *anim);
    if (!anim) return fail_alloc(f, err, "AnimList.anim_group.anim");
    APPEND_(f, l->anim_group, l->anim_group_num, "AnimList.anim_group", err);
    niff_anim_group *g = &l->anim_group[l->anim_group_num];
    g->this_anim_group_index = l->anim_group_num;
    g->anim_name_index = name_index;
    g->anim_rot_mtx_order = order;
    set_anim_group_defaults(g);
    set_static_anim(anim, xf);
    g->anim_num = 1;
    g->anim = anim;
    return l->anim_group_num++;
}

static void set_obj_defaults(niff_obj *o)
{
    o->obj_state = NIFF_OBJ_STATE_ACTIVE;
    o->obj_type = NIFF_OBJ_TYPE_NULL;
    o->obj_render_pri = NIFF_OBJ_RENDER_PRI_OPA_SURF;
    o->obj_render_type0 = o->obj_render_type1 = NIFF_NONE;
    o->obj_parent_link = NIFF_NONE;
    o->obj_shape_link = o->obj_mat_link = o->obj_anim_link = o->obj_coll_link = NIFF_NONE;
    o->obj_render_cycle_type_for_fog = o->obj_render_cycle_type;
    o->obj_render_pri_for_fog = o->obj_render_pri;
    o->obj_render_type0_for_fog = o->obj_render_type0;
    o->obj_render_type1_for_fog = o->obj_render_type1;
}

/* Link `child` under `parent`, or from the scene when parent is NIFF_NONE. */
static uint32_t link_obj(niff_file *f, uint32_t parent, uint32_t child, niff_error *err)
{
    if (parent == NIFF_NONE) {
        niff_scene *s = &f->scene_list;
        return push_u32(f, &s->scene_obj_link_index, &s->scene_obj_link_num, child,
                        "SceneList.scene_obj_link_index", err);
    }
    niff_obj *p = &f->obj_list.obj[parent];
    return push_u32(f, &p->obj_child_link, &p->obj_child_num, child, "ObjList.obj.obj_child_link",
                    err);
}

uint32_t niff_add_obj(niff_file *f, uint32_t name_index, uint32_t parent, const niff_transform *xf,
                      niff_error *err)
{
    if (!model_ok(f, 0, err)) return NIFF_NONE;
    niff_obj_list *l = &f->obj_list;
    uint32_t index = l->obj_num;
    if (!name_ok(f, name_index))
        return fail_arg(err, "no such name", "ObjList.obj[%u].obj_name_index", index);
    if (!none_or_in_range(parent, l->obj_num))
        return fail_arg(err, "no such parent Obj", "ObjList.obj[%u].obj_parent_link", index);
    if (parent != NIFF_NONE && l->obj[parent].obj_child_num >= 32)
        return fail_arg(err, "an Obj has at most 32 children", "ObjList.obj[%u].obj_child_num",
                        parent);
    /* Make room first so that no failure can leave a half-linked Obj. */
    APPEND_(f, l->obj, l->obj_num, "ObjList.obj", err);
    uint32_t anim = add_static_anim_group(f, name_index, xf, err);
    if (anim == NIFF_NONE) return NIFF_NONE;
    if (link_obj(f, parent, index, err) == NIFF_NONE) {
        f->anim_list.anim_group_num--;
        return NIFF_NONE;
    }
    niff_obj *o = &l->obj[index];
    o->this_obj_index = index;
    o->obj_name_index = name_index;
    set_obj_defaults(o);
    o->obj_parent_link = parent;
    o->obj_anim_link = anim;
    return l->obj_num++;
}

/* ---- shapes, parts, materials --------------------------------------------------------- */

uint32_t niff_add_mat(niff_file *f, uint32_t name_index, const niff_color *prim, niff_error *err)
{
    static const niff_color white = {1, 1, 1, 1};
    if (!model_ok(f, 0, err)) return NIFF_NONE;
    niff_mat_list *l = &f->mat_list;
    if (!name_ok(f, name_index))
        return fail_arg(err, "no such name", "MatList.mat[%u].mat_name_index", l->mat_num);
    if (!prim) prim = &white;
    APPEND_(f, l->mat, l->mat_num, "MatList.mat", err);
    niff_mat *m = &l->mat[l->mat_num];
    m->this_mat_index = l->mat_num;
    m->mat_name_index = name_index;
    m->mat_shade_type = NIFF_MAT_SHADE_LIGHT_GLOBAL | NIFF_MAT_SHADE_SMOOTH;
    m->prim_red = m->prim_red_for_fog = m->ambient_red = m->diffuse_red = prim->red_component;
    m->prim_green = m->prim_green_for_fog = m->ambient_green = m->diffuse_green =
        prim->green_component;
    m->prim_blue = m->prim_blue_for_fog = m->ambient_blue = m->diffuse_blue = prim->blue_component;
    m->prim_alpha = m->prim_alpha_for_fog = m->ambient_alpha = m->diffuse_alpha =
        prim->alpha_component;
    m->local_light_index = NIFF_NONE;
    m->external_local_light_file_name_index = m->external_local_light_name_index = NIFF_NONE;
    return l->mat_num++;
}

/* Elements of the geometry list `kind` names, or -1 for a kind a Shape of
 * this version cannot have. */
static int64_t geometry_num(const niff_file *f, uint32_t kind)
{
    if (kind == NIFF_TAG_TRI_GROUP) return f->tri_list.tri_group_num;
    if (!niffi_is_niff2(f)) return -1;
    if (kind == NIFF_TAG_ENVELOPE) return f->envelope_list.envelope_num;
    if (kind == NIFF_TAG_CLUSTER_SHAPE) return f->cluster_list.cluster_shape_num;
    return -1;
}

uint32_t niff_add_shape(niff_file *f, uint32_t name_index, uint32_t obj,
                        uint32_t kind_of_node_for_geometry, uint32_t shape_tri_link,
                        uint32_t shape_mat_link, niff_error *err)
{
    if (!model_ok(f, 0, err)) return NIFF_NONE;
    niff_shape_list *l = &f->shape_list;
    uint32_t index = l->shape_num;
    int64_t geometry = geometry_num(f, kind_of_node_for_geometry);
    if (!name_ok(f, name_index))
        return fail_arg(err, "no such name", "ShapeList.shape[%u].shape_name_index", index);
    if (!none_or_in_range(obj, f->obj_list.obj_num))
        return fail_arg(err, "no such Obj", "ObjList.obj[%u].obj_shape_link", obj);
    if (geometry < 0)
        return fail_arg(err, "not a geometry kind of this NIFF version",
                        "ShapeList.shape[%u].kind_of_node_for_geometry", index);
    if (shape_tri_link >= geometry)
        return fail_arg(err, "no such geometry", "ShapeList.shape[%u].shape_tri_link", index);
    if (!none_or_in_range(shape_mat_link, f->mat_list.mat_num))
        return fail_arg(err, "no such Mat", "ShapeList.shape[%u].shape_mat_link", index);
    APPEND_(f, l->shape, l->shape_num, "ShapeList.shape", err);
    niff_shape *s = &l->shape[index];
    s->this_shape_index = index;
    s->shape_name_index = name_index;
    s->shape_type = NIFF_SHAPE_TYPE_ZB | NIFF_SHAPE_TYPE_CULL_BACK;
    s->shape_tri_link = shape_tri_link;
    s->shape_mat_link = shape_mat_link;
    s->kind_of_node_for_geometry = kind_of_node_for_geometry;
    s->external_mat_file_name_index = s->external_mat_name_index = NIFF_NONE;
    if (obj != NIFF_NONE) {
        f->obj_list.obj[obj].obj_shape_link = index;
        f->obj_list.obj[obj].obj_type = NIFF_OBJ_TYPE_3D;
    }
    return l->shape_num++;
}

/* Triangles of a Shape's geometry. */
static uint32_t shape_tri_num(const niff_file *f, const niff_shape *s)
{
    switch (s->kind_of_node_for_geometry) {
    case NIFF_TAG_ENVELOPE: return f->envelope_list.envelope[s->shape_tri_link].envelope_tri_num;
    case NIFF_TAG_CLUSTER_SHAPE:
        return f->cluster_list.cluster_shape[s->shape_tri_link].cluster_tri_num;
    default: return f->tri_list.tri_group[s->shape_tri_link].tri_num;
    }
}

uint32_t niff_add_part(niff_file *f, uint32_t name_index, uint32_t shape, uint32_t mat_index,
                       const uint32_t *tri_index, uint32_t part_tri_num, niff_error *err)
{
    if (!model_ok(f, 0, err)) return NIFF_NONE;
    niff_part_list *l = &f->part_list;
    uint32_t index = l->part_num;
    if (!name_ok(f, name_index))
        return fail_arg(err, "no such name", "PartList.part[%u].part_name_index", index);
    if (!in_range(shape, f->shape_list.shape_num))
        return fail_arg(err, "no such Shape", "ShapeList.shape[%u]", shape);
    if (mat_index != NIFF_USE_SHAPE_MAT && !in_range(mat_index, f->mat_list.mat_num))
        return fail_arg(err, "no such Mat", "PartList.part[%u].mat_index", index);
    niff_shape *s = &f->shape_list.shape[shape];
    for (uint32_t i = 0; tri_index && i < part_tri_num; i++)
        if (!in_range(tri_index[i], shape_tri_num(f, s)))
            return fail_arg(err, "no such triangle in the Shape's geometry",
                            "PartList.part[%u].tri_index", index);
    uint32_t *copy =
        copy_array(f, tri_index, part_tri_num, sizeof *tri_index, "PartList.part.tri_index", err);
    if (part_tri_num && !copy) return NIFF_NONE;
    APPEND_(f, l->part, l->part_num, "PartList.part", err);
    if (push_u32(f, &s->shape_part_link, &s->shape_part_num, index,
                 "ShapeList.shape.shape_part_link", err) == NIFF_NONE)
        return NIFF_NONE;
    niff_part *p = &l->part[index];
    p->this_part_index = index;
    p->part_name_index = name_index;
    p->mat_index = mat_index;
    p->tri_group_index = s->shape_tri_link;
    p->part_tri_num = part_tri_num;
    p->tri_index = copy;
    return l->part_num++;
}

/* ---- TriList ---------------------------------------------------------------------------- */

/* A static reference area: one group index. */
static int set_ref_area(niff_file *f, niff_tri_ref_area *area, uint32_t group_index,
                        niff_error *err)
{
    area->group_index = niffi_alloc(f, sizeof *area->group_index);
    if (!area->group_index) {
        fail_alloc(f, err, "TriList.tri_group");
        return 0;
    }
    area->group_index[0] = group_index;
    return 1;
}

uint32_t niff_add_tri_group(niff_file *f, uint32_t name_index, const niff_groups *groups,
                            niff_error *err)
{
    if (!model_ok(f, 0, err)) return NIFF_NONE;
    niff_tri_list *l = &f->tri_list;
    uint32_t index = l->tri_group_num;
    if (!name_ok(f, name_index))
        return fail_arg(err, "no such name", "TriList.tri_group[%u].tri_group_name_index", index);
    const char *bad = bad_group(f, groups);
    if (bad) {
        fail(err, NIFF_E_INVALID_ARGUMENT, "no such group", "TriList.tri_group[%u].%s", index, bad);
        return NIFF_NONE;
    }
    APPEND_(f, l->tri_group, l->tri_group_num, "TriList.tri_group", err);
    niff_tri_group *g = &l->tri_group[index];
    if (!set_ref_area(f, &g->vtx, groups->vtx_group_index, err) ||
        !set_ref_area(f, &g->tri_color, groups->tri_color_group_index, err) ||
        !set_ref_area(f, &g->vtx_color, groups->vtx_color_group_index, err) ||
        !set_ref_area(f, &g->tri_nv, groups->tri_nv_group_index, err) ||
        !set_ref_area(f, &g->vtx_nv, groups->vtx_nv_group_index, err) ||
        !set_ref_area(f, &g->st, groups->st_group_index, err))
        return NIFF_NONE;
    g->this_tri_group_index = index;
    g->tri_group_name_index = name_index;
    return l->tri_group_num++;
}

uint32_t niff_add_tri(niff_file *f, uint32_t tri_group, const niff_tri *tri, niff_error *err)
{
    if (!model_ok(f, 0, err)) return NIFF_NONE;
    if (!in_range(tri_group, f->tri_list.tri_group_num))
        return fail_arg(err, "no such TriGroup", "TriList.tri_group[%u]", tri_group);
    niff_tri_group *g = &f->tri_list.tri_group[tri_group];
    uint32_t vtx_num = vtx_num_of(f, g->vtx.group_index[0]);
    if (!tri || tri->vtx_index0 >= vtx_num || tri->vtx_index1 >= vtx_num ||
        tri->vtx_index2 >= vtx_num)
        return fail_arg(err, "vertex index outside the TriGroup's VtxGroup",
                        "TriList.tri_group[%u].tri.vtx_index", tri_group);
    APPEND_(f, g->tri, g->tri_num, "TriList.tri_group.tri", err);
    niff_tri *t = &g->tri[g->tri_num];
    *t = *tri;
    t->offset = 0;
    t->this_tri_index = g->tri_num;
    t->tri_size = 0;
    t->nintendo_extension_block_size = t->user_extension_block_size = 0;
    memset(&t->nintendo_extension_block, 0, sizeof t->nintendo_extension_block);
    memset(&t->user_extension_block, 0, sizeof t->user_extension_block);
    return g->tri_num++;
}

/* ---- EnvelopeList -------------------------------------------------------------------------- */

static niff_envelope *envelope_at(niff_file *f, uint32_t envelope, niff_error *err)
{
    if (!model_ok(f, 1, err)) return NULL;
    if (!in_range(envelope, f->envelope_list.envelope_num)) {
        fail_arg(err, "no such Envelope", "EnvelopeList.envelope[%u]", envelope);
        return NULL;
    }
    return &f->envelope_list.envelope[envelope];
}

uint32_t niff_add_envelope(niff_file *f, uint32_t name_index, niff_error *err)
{
    if (!model_ok(f, 1, err)) return NIFF_NONE;
    niff_envelope_list *l = &f->envelope_list;
    if (!name_ok(f, name_index))
        return fail_arg(err, "no such name", "EnvelopeList.envelope[%u].envelope_name_index",
                        l->envelope_num);
    APPEND_(f, l->envelope, l->envelope_num, "EnvelopeList.envelope", err);
    niff_envelope *e = &l->envelope[l->envelope_num];
    e->this_envelope_index = l->envelope_num;
    e->envelope_name_index = name_index;
    return l->envelope_num++;
}

uint32_t niff_add_full_weighted_part(niff_file *f, uint32_t envelope, uint32_t name_index,
                                     uint32_t kind_of_transform_node_full,
                                     uint32_t transform_node_index_full, const niff_groups *groups,
                                     niff_error *err)
{
    niff_envelope *e = envelope_at(f, envelope, err);
    if (!e) return NIFF_NONE;
    uint32_t index = e->full_weighted_part_num;
    const char *bad = bad_group(f, groups);
    if (!name_ok(f, name_index))
        return fail(err, NIFF_E_INVALID_ARGUMENT, "no such name",
                    "EnvelopeList.envelope[%u].full_weighted_part[%u]."
                    "full_weighted_part_name_index",
                    envelope, index);
    if (!in_range(transform_node_index_full, node_list_num(f, kind_of_transform_node_full)))
        return fail(err, NIFF_E_INVALID_ARGUMENT, "no such transform node",
                    "EnvelopeList.envelope[%u].full_weighted_part[%u].transform_node_index_full",
                    envelope, index);
    if (bad)
        return fail(err, NIFF_E_INVALID_ARGUMENT, "no such group",
                    "EnvelopeList.envelope[%u].full_weighted_part[%u].full_weighted_%s", envelope,
                    index, bad);
    APPEND_(f, e->full_weighted_part, e->full_weighted_part_num,
            "EnvelopeList.envelope.full_weighted_part", err);
    niff_full_weighted_part *p = &e->full_weighted_part[index];
    p->this_full_weighted_part_index = index;
    p->full_weighted_part_name_index = name_index;
    p->kind_of_transform_node_full = kind_of_transform_node_full;
    p->transform_node_index_full = transform_node_index_full;
    p->external_transform_obj_file_name_index = NIFF_NONE;
    p->external_transform_obj_name_index = NIFF_NONE;
    p->full_weighted_vtx_group_index = groups->vtx_group_index;
    p->full_weighted_vtx_nv_group_index = groups->vtx_nv_group_index;
    p->full_weighted_tri_nv_group_index = groups->tri_nv_group_index;
    p->full_weighted_vtx_color_group_index = groups->vtx_color_group_index;
    p->full_weighted_tri_color_group_index = groups->tri_color_group_index;
    p->full_weighted_st_group_index = groups->st_group_index;
    return e->full_weighted_part_num++;
}

static niff_groups weighted_node_groups(const niff_weighted_node *n)
{
    niff_groups g = {n->weight_vtx_group_index,       n->weight_vtx_nv_group_index,
                     n->weight_tri_nv_group_index,    n->weight_vtx_color_group_index,
                     n->weight_tri_color_group_index, NIFF_NONE};
    return g;
}

/* What is wrong with node j of a WeightedPart, or NULL; *prefix is what the
 * spec name needs in front of the returned member name. */
static const char *bad_weighted_node(const niff_file *f, const niff_weighted_node *n,
                                     const char **prefix)
{
    niff_groups g = weighted_node_groups(n);
    const char *bad = bad_group(f, &g);
    *prefix = "";
    if (!in_range(n->affected_node_index, node_list_num(f, n->kind_of_affected_node)))
        return "affected_node_index";
    if (!in_range(n->weight_group_index, f->weight_list.weight_group_num))
        return "weight_group_index";
    *prefix = "weight_";
    return bad;
}

/* The first alignment rule of rules/envelope.c with error severity (the
 * checker's severity: warnings such as R11 do not refuse) that v breaks;
 * 1 when none is. */
static int aligned(const niff_file *f, const niffi_align_view *v, niffi_misalign *m)
{
    for (int r = 0; r < NIFFI_ALIGN_RULE_NUM; r++)
        if (!niffi_align_check(f, v, (niffi_align_rule)r, m) &&
            niff_code_severity(m->code) == NIFF_SEVERITY_ERROR)
            return 0;
    return 1;
}

/* out = member `m` of each of the n records, in a new array; on failure
 * returns NIFF_NONE from the calling function (`what` names the part). */
#define GATHER_(f, rec, n, m, what, err, out)                          \
    do {                                                               \
        (out) = niffi_alloc((f), (size_t)(n) * sizeof(uint32_t));      \
        if (!(out)) return fail_alloc((f), (err), (what));             \
        for (uint32_t j_ = 0; j_ < (n); j_++) (out)[j_] = (rec)[j_].m; \
    } while (0)

/* The per-node arrays of p from node[]: 0, or NIFF_NONE when out of memory. */
static uint32_t fill_weighted_part(niff_file *f, niff_weighted_part *p,
                                   const niff_weighted_node *node, uint32_t n, niff_error *err)
{
    const char *what = "EnvelopeList.envelope.weighted_part";
    GATHER_(f, node, n, kind_of_affected_node, what, err, p->kind_of_affected_node);
    GATHER_(f, node, n, affected_node_index, what, err, p->affected_node_index);
    GATHER_(f, node, n, weight_group_index, what, err, p->weight_group_index);
    GATHER_(f, node, n, weight_vtx_group_index, what, err, p->weight_vtx_group_index);
    GATHER_(f, node, n, weight_vtx_nv_group_index, what, err, p->weight_vtx_nv_group_index);
    GATHER_(f, node, n, weight_tri_nv_group_index, what, err, p->weight_tri_nv_group_index);
    GATHER_(f, node, n, weight_vtx_color_group_index, what, err, p->weight_vtx_color_group_index);
    GATHER_(f, node, n, weight_tri_color_group_index, what, err, p->weight_tri_color_group_index);
    p->affected_node_num = n;
    return 0;
}

uint32_t niff_add_weighted_part(niff_file *f, uint32_t envelope, uint32_t name_index,
                                uint32_t weight_st_group_index, const niff_weighted_node *node,
                                uint32_t affected_node_num, niff_error *err)
{
    niff_envelope *e = envelope_at(f, envelope, err);
    if (!e) return NIFF_NONE;
    uint32_t index = e->weighted_part_num;
    const char *path = "EnvelopeList.envelope[%u].weighted_part[%u].%s";
    if (!name_ok(f, name_index))
        return fail(err, NIFF_E_INVALID_ARGUMENT, "no such name", path, envelope, index,
                    "weighted_part_name_index");
    if (!none_or_in_range(weight_st_group_index, f->st_list.st_group_num))
        return fail(err, NIFF_E_INVALID_ARGUMENT, "no such StGroup", path, envelope, index,
                    "weight_st_group_index");
    if (affected_node_num && !node)
        return fail(err, NIFF_E_INVALID_ARGUMENT, "node array is NULL", path, envelope, index,
                    "affected_node_index");
    for (uint32_t j = 0; j < affected_node_num; j++) {
        const char *prefix, *bad = bad_weighted_node(f, &node[j], &prefix);
        if (bad)
            return fail(err, NIFF_E_INVALID_ARGUMENT,
                        "bad affected node (groups must exist and be index-aligned)",
                        "EnvelopeList.envelope[%u].weighted_part[%u].%s%s[%u]", envelope, index,
                        prefix, bad, j);
    }
    niffi_align_view v = {0, affected_node_num, sizeof *node, {NULL}};
    niffi_misalign m;
    if (affected_node_num) {
        v.arrays[NIFFI_AG_WEIGHT] = &node[0].weight_group_index;
        v.arrays[NIFFI_AG_VTX] = &node[0].weight_vtx_group_index;
        v.arrays[NIFFI_AG_VTX_NV] = &node[0].weight_vtx_nv_group_index;
        v.arrays[NIFFI_AG_TRI_NV] = &node[0].weight_tri_nv_group_index;
        v.arrays[NIFFI_AG_VTX_COLOR] = &node[0].weight_vtx_color_group_index;
        v.arrays[NIFFI_AG_TRI_COLOR] = &node[0].weight_tri_color_group_index;
    }
    if (affected_node_num && !aligned(f, &v, &m))
        return fail(err, NIFF_E_INVALID_ARGUMENT,
                    "bad affected node (groups must exist and be index-aligned)",
                    "EnvelopeList.envelope[%u].weighted_part[%u].%s[%u]", envelope, index, m.name,
                    m.slot);
    APPEND_(f, e->weighted_part, e->weighted_part_num, "EnvelopeList.envelope.weighted_part", err);
    niff_weighted_part *p = &e->weighted_part[index];
    if (fill_weighted_part(f, p, node, affected_node_num, err) == NIFF_NONE) return NIFF_NONE;
    p->this_weighted_part_index = index;
    p->weighted_part_name_index = name_index;
    p->weight_st_group_index = weight_st_group_index;
    return e->weighted_part_num++;
}

static int morph_node_ok(const niff_file *f, uint32_t kind, uint32_t index)
{
    return (kind == NIFF_TAG_OBJ_LIST || kind == NIFF_TAG_JOINT_LIST) &&
           in_range(index, node_list_num(f, kind));
}

static niff_groups morph_table_groups(const niff_morph_table *t)
{
    niff_groups g = {t->morph_vtx_group_index,       t->morph_vtx_nv_group_index,
                     t->morph_tri_nv_group_index,    t->morph_vtx_color_group_index,
                     t->morph_tri_color_group_index, NIFF_NONE};
    return g;
}

/* What is wrong with the tables, or NULL: a group that does not exist, or
 * entries that are not index-aligned (rules/envelope.c). */
static const char *bad_morph_tables(const niff_file *f, const niff_morph_table *table,
                                    uint32_t table_num, uint32_t *bad_t)
{
    for (uint32_t t = 0; t < table_num; t++) {
        niff_groups g = morph_table_groups(&table[t]);
        const char *bad = bad_group(f, &g);
        *bad_t = t;
        if (bad) return bad;
    }
    niffi_align_view v = {1, table_num, sizeof *table, {NULL}};
    niffi_misalign m;
    v.arrays[NIFFI_AG_VTX] = &table[0].morph_vtx_group_index;
    v.arrays[NIFFI_AG_VTX_NV] = &table[0].morph_vtx_nv_group_index;
    v.arrays[NIFFI_AG_TRI_NV] = &table[0].morph_tri_nv_group_index;
    v.arrays[NIFFI_AG_VTX_COLOR] = &table[0].morph_vtx_color_group_index;
    v.arrays[NIFFI_AG_TRI_COLOR] = &table[0].morph_tri_color_group_index;
    if (aligned(f, &v, &m)) return NULL;
    *bad_t = m.slot;
    return m.name + strlen("morph_"); /* the caller puts "morph_" in front */
}

/* The per-table arrays of p from table[]: 0, or NIFF_NONE when out of memory. */
static uint32_t fill_morph_tables(niff_file *f, niff_morph_part *p, const niff_morph_table *table,
                                  uint32_t n, niff_error *err)
{
    const char *what = "EnvelopeList.envelope.morph_part";
    GATHER_(f, table, n, morph_vtx_group_index, what, err, p->morph_vtx_group_index);
    GATHER_(f, table, n, morph_vtx_nv_group_index, what, err, p->morph_vtx_nv_group_index);
    GATHER_(f, table, n, morph_tri_nv_group_index, what, err, p->morph_tri_nv_group_index);
    GATHER_(f, table, n, morph_vtx_color_group_index, what, err, p->morph_vtx_color_group_index);
    GATHER_(f, table, n, morph_tri_color_group_index, what, err, p->morph_tri_color_group_index);
    p->table_num = n;
    return 0;
}

uint32_t niff_add_morph_part(niff_file *f, uint32_t envelope, uint32_t name_index,
                             uint32_t kind_of_node0, uint32_t node_index0, uint32_t kind_of_node1,
                             uint32_t node_index1, uint32_t morph_st_group_index,
                             const niff_morph_table *table, uint32_t table_num, niff_error *err)
{
    niff_envelope *e = envelope_at(f, envelope, err);
    if (!e) return NIFF_NONE;
    uint32_t index = e->morph_part_num, bad_t = 0;
    const char *path = "EnvelopeList.envelope[%u].morph_part[%u].%s";
    const char *bad = NULL;
    if (!name_ok(f, name_index))
        bad = "morph_part_name_index";
    else if (!morph_node_ok(f, kind_of_node0, node_index0))
        bad = "node_index0";
    else if (!morph_node_ok(f, kind_of_node1, node_index1))
        bad = "node_index1";
    else if (!none_or_in_range(morph_st_group_index, f->st_list.st_group_num))
        bad = "morph_st_group_index";
    else if (!niffi_table_num_ok(table_num) || !table)
        bad = "table_num";
    if (bad) return fail(err, NIFF_E_INVALID_ARGUMENT, "bad argument", path, envelope, index, bad);
    bad = bad_morph_tables(f, table, table_num, &bad_t);
    if (bad)
        return fail(err, NIFF_E_INVALID_ARGUMENT,
                    "bad table entry (groups must exist and be index-aligned)",
                    "EnvelopeList.envelope[%u].morph_part[%u].morph_%s[%u]", envelope, index, bad,
                    bad_t);
    APPEND_(f, e->morph_part, e->morph_part_num, "EnvelopeList.envelope.morph_part", err);
    niff_morph_part *p = &e->morph_part[index];
    if (fill_morph_tables(f, p, table, table_num, err) == NIFF_NONE) return NIFF_NONE;
    p->this_morph_part_index = index;
    p->morph_part_name_index = name_index;
    p->kind_of_node0 = kind_of_node0;
    p->node_index0 = node_index0;
    p->kind_of_node1 = kind_of_node1;
    p->node_index1 = node_index1;
    p->external_obj0_file_name_index = p->external_obj0_name_index = NIFF_NONE;
    p->external_obj1_file_name_index = p->external_obj1_name_index = NIFF_NONE;
    p->morph_st_group_index = morph_st_group_index;
    return e->morph_part_num++;
}

/* Vertices of part `index` of kind `kind` in envelope e; -1 if no such part. */
static int64_t part_vtx_num(const niff_file *f, const niff_envelope *e, uint32_t kind,
                            uint32_t index)
{
    switch (kind) {
    case NIFF_TAG_FULL_WEIGHTED_PART:
        if (index >= e->full_weighted_part_num) return -1;
        return vtx_num_of(f, e->full_weighted_part[index].full_weighted_vtx_group_index);
    case NIFF_TAG_WEIGHTED_PART:
        if (index >= e->weighted_part_num) return -1;
        if (e->weighted_part[index].affected_node_num == 0) return 0;
        return vtx_num_of(f, e->weighted_part[index].weight_vtx_group_index[0]);
    case NIFF_TAG_MORPH_PART:
        if (index >= e->morph_part_num) return -1;
        return vtx_num_of(f, e->morph_part[index].morph_vtx_group_index[0]);
    default: return -1;
    }
}

/* Check corner c and normalise its weight_index; returns 0 if it is bad. */
static int envelope_vtx_ok(const niff_file *f, const niff_envelope *e, niff_envelope_vtx *v)
{
    int64_t vtx_num = part_vtx_num(f, e, v->kind_of_envelope_part, v->envelope_part_index);
    if (vtx_num < 0 || v->vtx_index >= vtx_num) return 0;
    if (v->kind_of_envelope_part != NIFF_TAG_WEIGHTED_PART)
        v->weight_index = NIFF_NONE;
    else if (v->weight_index >= vtx_num)
        return 0;
    return 1;
}

/* weight_index_tri as real files have it (spec §4.5). */
static uint32_t weight_index_tri_of(const niff_envelope_tri *t)
{
    uint32_t w = NIFF_NONE;
    if (t->kind_of_envelope_for_tri == NIFF_TAG_FULL_WEIGHTED_PART) return NIFF_NONE;
    for (int c = 0; c < 3; c++)
        if (t->envelope_vtx[c].kind_of_envelope_part == NIFF_TAG_WEIGHTED_PART)
            w = t->envelope_vtx[c].weight_index;
    return w;
}

uint32_t niff_add_envelope_tri(niff_file *f, uint32_t envelope, const niff_envelope_tri *tri,
                               niff_error *err)
{
    niff_envelope *e = envelope_at(f, envelope, err);
    if (!e) return NIFF_NONE;
    uint32_t index = e->envelope_tri_num;
    if (!tri ||
        part_vtx_num(f, e, tri->kind_of_envelope_for_tri, tri->envelope_part_index_for_tri) < 0)
        return fail(err, NIFF_E_INVALID_ARGUMENT, "no such owner part",
                    "EnvelopeList.envelope[%u].envelope_tri[%u].envelope_part_index_for_tri",
                    envelope, index);
    niff_envelope_tri t = *tri;
    for (int c = 0; c < 3; c++)
        if (!envelope_vtx_ok(f, e, &t.envelope_vtx[c]))
            return fail(err, NIFF_E_INVALID_ARGUMENT,
                        "no such part or vertex (or weight_index outside the part)",
                        "EnvelopeList.envelope[%u].envelope_tri[%u].envelope_vtx[%d]", envelope,
                        index, c);
    APPEND_(f, e->envelope_tri, e->envelope_tri_num, "EnvelopeList.envelope.envelope_tri", err);
    t.offset = 0;
    t.this_envelope_tri_index = index;
    t.envelope_tri_size = 0;
    t.weight_index_tri = weight_index_tri_of(&t);
    e->envelope_tri[index] = t;
    return e->envelope_tri_num++;
}

/* ---- IK chains ------------------------------------------------------------------------------ */

uint32_t niff_add_chain_root(niff_file *f, uint32_t name_index, uint32_t obj, niff_error *err)
{
    if (!model_ok(f, 1, err)) return NIFF_NONE;
    niff_chain_root_list *l = &f->chain_root_list;
    uint32_t index = l->chain_root_num;
    if (!name_ok(f, name_index))
        return fail_arg(err, "no such name", "ChainRootList.chain_root[%u].chain_root_name_index",
                        index);
    if (!none_or_in_range(obj, f->obj_list.obj_num))
        return fail_arg(err, "no such Obj", "ObjList.obj[%u].obj_chain_root_link", obj);
    APPEND_(f, l->chain_root, l->chain_root_num, "ChainRootList.chain_root", err);
    if (obj != NIFF_NONE) {
        niff_obj *o = &f->obj_list.obj[obj];
        if (push_u32(f, &o->obj_chain_root_link, &o->obj_chain_root_link_num, index,
                     "ObjList.obj.obj_chain_root_link", err) == NIFF_NONE)
            return NIFF_NONE;
    }
    niff_chain_root *c = &l->chain_root[index];
    c->this_chain_root_index = index;
    c->chain_root_name_index = name_index;
    c->anim_index = c->joint_index = NIFF_NONE;
    return l->chain_root_num++;
}

uint32_t niff_add_joint(niff_file *f, uint32_t name_index, uint32_t joint_type, float joint_length,
                        uint32_t kind_of_prev, uint32_t prev_index, niff_error *err)
{
    if (!model_ok(f, 1, err)) return NIFF_NONE;
    niff_joint_list *l = &f->joint_list;
    uint32_t index = l->joint_num;
    if (!name_ok(f, name_index))
        return fail_arg(err, "no such name", "JointList.joint[%u].joint_name_index", index);
    if ((kind_of_prev != NIFF_TAG_CHAIN_ROOT_LIST && kind_of_prev != NIFF_TAG_JOINT_LIST) ||
        !in_range(prev_index, node_list_num(f, kind_of_prev)))
        return fail_arg(err, "the predecessor must be an existing ChainRoot or Joint",
                        "JointList.joint[%u]", index);
    APPEND_(f, l->joint, l->joint_num, "JointList.joint", err);
    niff_joint *j = &l->joint[index];
    j->this_joint_index = index;
    j->joint_name_index = name_index;
    j->joint_type = joint_type;
    j->joint_length = joint_length;
    j->resplane_axis_z = 1.0f;
    j->joint_index = j->effector_index = j->anim_index = NIFF_NONE;
    if (kind_of_prev == NIFF_TAG_CHAIN_ROOT_LIST)
        f->chain_root_list.chain_root[prev_index].joint_index = index;
    else
        l->joint[prev_index].joint_index = index;
    return l->joint_num++;
}

uint32_t niff_add_effector(niff_file *f, uint32_t name_index, uint32_t joint, niff_error *err)
{
    if (!model_ok(f, 1, err)) return NIFF_NONE;
    niff_effector_list *l = &f->effector_list;
    uint32_t index = l->effector_num;
    if (!name_ok(f, name_index))
        return fail_arg(err, "no such name", "EffectorList.effector[%u].effector_name_index",
                        index);
    if (!in_range(joint, f->joint_list.joint_num))
        return fail_arg(err, "no such Joint", "JointList.joint[%u].effector_index", joint);
    APPEND_(f, l->effector, l->effector_num, "EffectorList.effector", err);
    niff_effector *e = &l->effector[index];
    e->this_effector_index = index;
    e->effector_name_index = name_index;
    e->effector_type = 1;
    e->anim_index = NIFF_NONE;
    f->joint_list.joint[joint].effector_index = index;
    return l->effector_num++;
}

uint32_t niff_add_ik_obj(niff_file *f, uint32_t kind, uint32_t node_index, uint32_t obj,
                         niff_error *err)
{
    if (!model_ok(f, 1, err)) return NIFF_NONE;
    if (!in_range(obj, f->obj_list.obj_num))
        return fail_arg(err, "no such Obj", "ObjList.obj[%u]", obj);
    if (kind == NIFF_TAG_OBJ_LIST || !in_range(node_index, node_list_num(f, kind)))
        return fail_arg(err, "no such ChainRoot, Joint or Effector", "obj_index of node %u",
                        node_index);
    switch (kind) {
    case NIFF_TAG_CHAIN_ROOT_LIST: {
        niff_chain_root *c = &f->chain_root_list.chain_root[node_index];
        return push_u32(f, &c->obj_index, &c->obj_num, obj, "ChainRootList.chain_root.obj_index",
                        err);
    }
    case NIFF_TAG_JOINT_LIST: {
        niff_joint *j = &f->joint_list.joint[node_index];
        return push_u32(f, &j->obj_index, &j->obj_num, obj, "JointList.joint.obj_index", err);
    }
    default: {
        niff_effector *e = &f->effector_list.effector[node_index];
        return push_u32(f, &e->obj_index, &e->obj_num, obj, "EffectorList.effector.obj_index", err);
    }
    }
}

/* ---- animation channels (NIFF 2.0) ---------------------------------------------------------- */

static niff_anim_group *anim_group_at(niff_file *f, uint32_t anim_group, niff_error *err)
{
    if (!model_ok(f, 1, err)) return NULL;
    if (!in_range(anim_group, f->anim_list.anim_group_num)) {
        fail_arg(err, "no such AnimGroup", "AnimList.anim_group[%u]", anim_group);
        return NULL;
    }
    return &f->anim_list.anim_group[anim_group];
}

/* The checks every channel key shares: a known interpolation type and a key
 * no earlier than the channel's last one. */
static int channel_key_ok(uint32_t interpolation_type, uint32_t key, uint32_t num,
                          uint32_t last_key, uint32_t anim_group, const char *channel,
                          niff_error *err)
{
    if (interpolation_type > NIFF2_INTERPOLATION_TYPE_HERMITE) {
        fail(err, NIFF_E_INVALID_ARGUMENT, "not a NIFF2_INTERPOLATION_TYPE_* value",
             "AnimList.anim_group[%u].%s[%u].interpolation_type", anim_group, channel, num);
        return 0;
    }
    if (num > 0 && key < last_key) {
        fail(err, NIFF_E_INVALID_ARGUMENT, "keys must not go back in time",
             "AnimList.anim_group[%u].%s[%u].key", anim_group, channel, num);
        return 0;
    }
    return 1;
}

uint32_t niff_add_rotate_key(niff_file *f, uint32_t anim_group, uint32_t channel,
                             const niff_rotate_key *key, niff_error *err)
{
    niff_anim_group *g = anim_group_at(f, anim_group, err);
    if (!g) return NIFF_NONE;
    niff_rotate_key **keys;
    uint32_t *num;
    const char *name;
    switch (channel) {
    case NIFF2_ANIM_CHANNEL_ROTATE_X:
        keys = &g->rotate_x, num = &g->rotate_x_num, name = "rotate_x";
        break;
    case NIFF2_ANIM_CHANNEL_ROTATE_Y:
        keys = &g->rotate_y, num = &g->rotate_y_num, name = "rotate_y";
        break;
    case NIFF2_ANIM_CHANNEL_ROTATE_Z:
        keys = &g->rotate_z, num = &g->rotate_z_num, name = "rotate_z";
        break;
    default:
        return fail_arg(err, "not NIFF2_ANIM_CHANNEL_ROTATE_X, _Y or _Z",
                        "AnimList.anim_group[%u].use_animation_channel", anim_group);
    }
    if (!key) return fail_arg(err, "no key", "AnimList.anim_group[%u]", anim_group);
    if (!channel_key_ok(key->interpolation_type, key->key, *num, *num ? (*keys)[*num - 1].key : 0,
                        anim_group, name, err))
        return NIFF_NONE;
    APPEND_(f, *keys, *num, "AnimList.anim_group.rotate", err);
    (*keys)[*num] = *key;
    g->use_animation_channel |= channel;
    return (*num)++;
}

uint32_t niff_add_translation_key(niff_file *f, uint32_t anim_group,
                                  const niff_translation_key *key, niff_error *err)
{
    niff_anim_group *g = anim_group_at(f, anim_group, err);
    if (!g) return NIFF_NONE;
    if (!key) return fail_arg(err, "no key", "AnimList.anim_group[%u]", anim_group);
    uint32_t n = g->translation_num;
    if (!channel_key_ok(key->interpolation_type, key->key, n, n ? g->translation[n - 1].key : 0,
                        anim_group, "translation", err))
        return NIFF_NONE;
    APPEND_(f, g->translation, g->translation_num, "AnimList.anim_group.translation", err);
    g->translation[n] = *key;
    g->use_animation_channel |= NIFF2_ANIM_CHANNEL_TRANSLATION;
    return g->translation_num++;
}

uint32_t niff_add_scale_key(niff_file *f, uint32_t anim_group, uint32_t channel,
                            const niff_scale_key *key, niff_error *err)
{
    niff_anim_group *g = anim_group_at(f, anim_group, err);
    if (!g) return NIFF_NONE;
    niff_scale_key **keys;
    uint32_t *num;
    const char *name;
    if (channel == NIFF2_ANIM_CHANNEL_CLASSICAL_SCALE)
        keys = &g->classical_scale, num = &g->classical_scale_num, name = "classical_scale";
    else if (channel == NIFF2_ANIM_CHANNEL_UNIQUE_SCALE)
        keys = &g->unique_scale, num = &g->unique_scale_num, name = "unique_scale";
    else
        return fail_arg(err, "not NIFF2_ANIM_CHANNEL_CLASSICAL_SCALE or _UNIQUE_SCALE",
                        "AnimList.anim_group[%u].use_animation_channel", anim_group);
    if (!key) return fail_arg(err, "no key", "AnimList.anim_group[%u]", anim_group);
    if (!channel_key_ok(key->interpolation_type, key->key, *num, *num ? (*keys)[*num - 1].key : 0,
                        anim_group, name, err))
        return NIFF_NONE;
    APPEND_(f, *keys, *num, "AnimList.anim_group.scale", err);
    (*keys)[*num] = *key;
    g->use_animation_channel |= channel;
    return (*num)++;
}

/* ---- textures ------------------------------------------------------------------------------ */

uint32_t niff_add_tex_img(niff_file *f, const uint8_t *rgba, uint32_t width, uint32_t height,
                          niff_error *err)
{
    if (!model_ok(f, 0, err)) return NIFF_NONE;
    niff_tex_img_list *l = &f->tex_img_list;
    size_t bytes;
    if (width == 0 || height == 0 || !niffi_mul_size(width, height, &bytes) ||
        !niffi_mul_size(bytes, 4, &bytes) || bytes > 0xffffffffu - 64)
        return fail_arg(err, "an image needs 1 to 2^30 pixels", "TexImgList.tex_img[%u]",
                        l->tex_img_num);
    if (!rgba) return fail_arg(err, "no pixels", "TexImgList.tex_img[%u]", l->tex_img_num);
    uint8_t *copy = niffi_alloc(f, bytes);
    if (!copy) return fail_alloc(f, err, "TexImgList.tex_img.tex_img_data");
    memcpy(copy, rgba, bytes);
    APPEND_(f, l->tex_img, l->tex_img_num, "TexImgList.tex_img", err);
    niff_tex_img *t = &l->tex_img[l->tex_img_num];
    t->this_tex_img_index = l->tex_img_num;
    t->tex_img_data.data = copy;
    t->tex_img_data.size = (uint32_t)bytes;
    return l->tex_img_num++;
}

/* One-element array holding `value` for the static TexDataArea. */
static uint32_t *one_u32(niff_file *f, uint32_t value)
{
    uint32_t *p = niffi_alloc(f, sizeof *p);
    if (p) *p = value;
    return p;
}

uint32_t niff_add_tex(niff_file *f, uint32_t name_index, uint32_t tex_img, uint32_t width,
                      uint32_t height, uint32_t tex_type, uint32_t tex_wrap_s, uint32_t tex_wrap_t,
                      niff_error *err)
{
    if (!model_ok(f, 0, err)) return NIFF_NONE;
    niff_tex_list *l = &f->tex_list;
    uint32_t index = l->tex_num;
    if (!name_ok(f, name_index))
        return fail_arg(err, "no such name", "TexList.tex[%u].tex_name_index", index);
    if (!in_range(tex_img, f->tex_img_list.tex_img_num))
        return fail_arg(err, "no such TexImg", "TexList.tex[%u].tex_data_area.tex_img_index",
                        index);
    size_t bytes;
    if (!niffi_mul_size(width, height, &bytes) || !niffi_mul_size(bytes, 4, &bytes) ||
        bytes != f->tex_img_list.tex_img[tex_img].tex_img_data.size)
        return fail_arg(err, "width * height * 4 is not the TexImg's size",
                        "TexList.tex[%u].tex_data_area.tex_img_width", index);
    niff_tex_data_area a;
    memset(&a, 0, sizeof a);
    a.tex_img_width = width;
    a.tex_img_height = height;
    a.tex_tile_scale_num = a.tex_tile_offset_num = a.tex_tile_img_num = 1;
    if (!(a.tex_tile_scale_key = one_u32(f, 0)) || !(a.tex_tile_width = one_u32(f, width)) ||
        !(a.tex_tile_height = one_u32(f, height)) || !(a.tex_tile_offset_key = one_u32(f, 0)) ||
        !(a.tex_tile_offset_x = one_u32(f, 0)) || !(a.tex_tile_offset_y = one_u32(f, 0)) ||
        !(a.tex_tile_img_key = one_u32(f, 0)) || !(a.tex_tile_img_index = one_u32(f, tex_img)))
        return fail_alloc(f, err, "TexList.tex.tex_data_area");
    APPEND_(f, l->tex, l->tex_num, "TexList.tex", err);
    niff_tex *t = &l->tex[index];
    t->this_tex_index = index;
    t->tex_name_index = name_index;
    t->tex_type = tex_type;
    t->tex_wrap_s = tex_wrap_s;
    t->tex_wrap_t = tex_wrap_t;
    t->tex_data_area = a;
    t->tex_filter = NIFF2_TEX_FILTER_BILERP;
    t->use_perspective_correction = 1;
    return l->tex_num++;
}

uint32_t niff_add_mat_tex(niff_file *f, uint32_t mat, uint32_t tex, niff_error *err)
{
    if (!model_ok(f, 0, err)) return NIFF_NONE;
    if (!in_range(mat, f->mat_list.mat_num))
        return fail_arg(err, "no such Mat", "MatList.mat[%u]", mat);
    if (!in_range(tex, f->tex_list.tex_num))
        return fail_arg(err, "no such Tex", "MatList.mat[%u].tex_index", mat);
    niff_mat *m = &f->mat_list.mat[mat];
    if (m->tex_num >= 2)
        return fail_arg(err, "a Mat has at most 2 textures", "MatList.mat[%u].tex_num", mat);
    return push_u32(f, &m->tex_index, &m->tex_num, tex, "MatList.mat.tex_index", err);
}
