/* What names what, for niff_optimize: the NameList references (found in
 * the layout tables, so no structure is missed), the geometry a Shape
 * links, and whether an Obj shows a TriGroup where its triangle order
 * shows. */
#include <string.h>

#include "edit/optimize_internal.h"
#include "util/alloc.h"
#include "util/error.h"

uint32_t niffi_opt_shape_kind(const niff_file *f, const niff_shape *s)
{
    if (!niffi_is_niff2(f) || s->kind_of_node_for_geometry == 0) return NIFF_TAG_TRI_GROUP;
    return s->kind_of_node_for_geometry;
}

int niffi_opt_order_kept(const niff_file *f, uint32_t t)
{
    for (uint32_t i = 0; i < f->obj_list.obj_num; i++) {
        const niff_obj *o = &f->obj_list.obj[i];
        if (o->obj_shape_link >= f->shape_list.shape_num) continue;
        const niff_shape *s = &f->shape_list.shape[o->obj_shape_link];
        if (niffi_opt_shape_kind(f, s) != NIFF_TAG_TRI_GROUP || s->shape_tri_link != t) continue;
        uint32_t pri[2] = {o->obj_render_pri, o->obj_render_pri_for_fog};
        for (int k = 0; k < (niffi_is_niff2(f) ? 2 : 1); k++) {
            uint32_t mode = pri[k] & NIFF_OBJ_RENDER_MODE_MASK;
            if ((pri[k] & NIFF_OBJ_RENDER_FLAG_MASK) != 0 || mode == NIFF_OBJ_RENDER_XLU_SURF ||
                mode == NIFF_OBJ_RENDER_XLU_INTER || mode == NIFF_OBJ_RENDER_XLU_DECAL)
                return 1;
        }
    }
    return 0;
}

/* ---- name references, by the layout tables ------------------------------------------ */

/* A word that names a NameList entry: a stored word called *_name_index,
 * except this_*_index and the external_* ones (ExternalNameList). */
static int is_name_ref(const niffi_field *fl)
{
    size_t n = strlen(fl->name), k = strlen("_name_index");
    return fl->kind == NIFFI_U32 && n > k && strcmp(fl->name + n - k, "_name_index") == 0 &&
           strncmp(fl->name, "this_", 5) != 0 && strncmp(fl->name, "external_", 9) != 0;
}

typedef void (*name_fn)(void *user, uint32_t *ref);

static void walk_struct(const niffi_type *t, void *elem, int niff2, name_fn fn, void *user);

static void walk_elems(const niffi_field *fl, void *elem, int niff2, name_fn fn, void *user)
{
    int inline_recs = fl->kind == NIFFI_INLINE_RECS;
    uint32_t n = inline_recs ? fl->arg : niffi_field_count(fl, elem);
    uint8_t *arr = inline_recs ? (uint8_t *)elem + fl->member
                               : *(uint8_t **)(void *)((uint8_t *)elem + fl->member);
    size_t item =
        fl->kind == NIFFI_RECS || inline_recs ? fl->type->struct_size : niffi_item_size(fl);
    for (uint32_t i = 0; arr && i < n; i++) {
        void *e = arr + i * item;
        const niffi_type *et =
            fl->kind == NIFFI_RECS || inline_recs ? fl->type : niffi_elem_type(fl, e);
        if (et) walk_struct(et, e, niff2, fn, user);
    }
}

static void walk_struct(const niffi_type *t, void *elem, int niff2, name_fn fn, void *user)
{
    int in_neb = 0;
    for (const niffi_field *fl = t->fields; fl->kind != NIFFI_END; fl++) {
        if (fl->kind == NIFFI_NEB) in_neb = 1;
        if (fl->kind == NIFFI_NEB_END) in_neb = 0;
        if (in_neb && !niff2) continue;
        if (is_name_ref(fl))
            fn(user, (uint32_t *)(void *)((uint8_t *)elem + fl->member));
        else if (fl->kind == NIFFI_ELEMS || fl->kind == NIFFI_VARIANT || fl->kind == NIFFI_RECS ||
                 fl->kind == NIFFI_INLINE_RECS)
            walk_elems(fl, elem, niff2, fn, user);
    }
}

static void walk_names(niff_file *f, name_fn fn, void *user)
{
    int niff2 = niffi_is_niff2(f);
    for (uint32_t k = 0; k < f->list_order_num; k++) {
        niff_list_id id = f->list_order[k];
        if (id == NIFF_LIST_NAME || id == NIFF_LIST_EXTERNAL_NAME) continue;
        const niffi_list_desc *d = &niffi_lists[id];
        walk_struct(d->type, (uint8_t *)f + d->model_member, niff2, fn, user);
    }
}

typedef struct names {
    uint32_t num;
    unsigned char *used;
    uint32_t *map;
    int bad;
    uint32_t bad_value;
} names;

static void mark_name(void *user, uint32_t *ref)
{
    names *s = user;
    if (*ref == NIFF_NONE) return;
    if (*ref >= s->num) {
        if (!s->bad) s->bad_value = *ref;
        s->bad = 1;
        return;
    }
    s->used[*ref] = 1;
}

static void renumber_name(void *user, uint32_t *ref)
{
    const names *s = user;
    if (*ref != NIFF_NONE) *ref = s->map[*ref];
}

int niffi_opt_names(niff_file *f, const niff_allocator *a, int dry, uint32_t *dropped,
                    niff_error *err, int *bad, int *oom)
{
    niff_name_list *l = &f->name_list;
    names s = {l->name_num, NULL, NULL, 0, 0};
    s.used = niffi_calloc(a, (size_t)l->name_num + 1, 1);
    s.map = niffi_malloc(a, ((size_t)l->name_num + 1) * sizeof *s.map);
    if (!s.used || !s.map) {
        niffi_free(a, s.used);
        niffi_free(a, s.map);
        *oom = 1;
        return -1;
    }
    walk_names(f, mark_name, &s);
    if (s.bad) {
        *bad = 1;
        niffi_error_set(err, NIFF_E_OPTIMIZE_INPUT, 0, 0, "",
                        "a name index %u is out of range (%u names): the model does not check "
                        "(niff check says where); nothing changed",
                        (unsigned)s.bad_value, (unsigned)l->name_num);
    } else if (!dry) {
        /* names before the first one anything names stay: creator-5 tools
         * sign the file there ("NIFF_V1.00_$Id:...", docs/decisions.md) */
        for (uint32_t i = 0; i < l->name_num && !s.used[i]; i++) s.used[i] = 1;
        uint32_t kept = 0;
        for (uint32_t i = 0; i < l->name_num; i++) {
            if (!s.used[i]) {
                s.map[i] = NIFF_NONE;
                continue;
            }
            s.map[i] = kept;
            if (kept != i) l->name[kept] = l->name[i];
            l->name[kept].this_name_index = kept;
            kept++;
        }
        if (dropped) *dropped = l->name_num - kept;
        l->name_num = kept;
        walk_names(f, renumber_name, &s);
    }
    niffi_free(a, s.used);
    niffi_free(a, s.map);
    return 0;
}
