/* niff_optimize (niff/optimize.h): merge duplicate group entries, drop what
 * nothing references, order each TriGroup's triangles for the vertex buffer.
 *
 * Everything is checked before anything changes: an index that the merge
 * or the drop would follow and that is out of range is E1011, and the model
 * is left as it was. docs/decisions.md, "What niff optimize merges and
 * drops", says what counts as a reference and why. */
#include <string.h>

#include "edit/optimize_internal.h"
#include "rules/n64.h"
#include "util/alloc.h"
#include "util/error.h"
#include "util/sort.h"

/* ---- the groups, as one table ------------------------------------------------------ */

static uint32_t *group_num_of(niff_file *f, int kind)
{
    switch (kind) {
    case NIFF_OPTIMIZE_VTX: return &f->vtx_list.vtx_group_num;
    case NIFF_OPTIMIZE_VTX_NV: return &f->vector_list.vtx_nv_group_num;
    case NIFF_OPTIMIZE_TRI_NV: return &f->vector_list.tri_nv_group_num;
    case NIFF_OPTIMIZE_VTX_COLOR: return &f->color_list.vtx_color_group_num;
    case NIFF_OPTIMIZE_TRI_COLOR: return &f->color_list.tri_color_group_num;
    case NIFF_OPTIMIZE_ST: return &f->st_list.st_group_num;
    default: return &f->weight_list.weight_group_num;
    }
}

/* Group g of a kind: its entries, their count, its this_*_index. */
typedef struct group_ref {
    uint8_t *entry;
    uint32_t *num;
    uint32_t *this_index;
    size_t entry_size;
} group_ref;

static group_ref group_at(niff_file *f, int kind, uint32_t g)
{
    group_ref r = {NULL, NULL, NULL, 0};
    switch (kind) {
    case NIFF_OPTIMIZE_VTX: {
        niff_vtx_group *x = &f->vtx_list.vtx_group[g];
        r = (group_ref){(uint8_t *)x->vtx, &x->vtx_num, &x->this_vtx_group_index, sizeof *x->vtx};
        break;
    }
    case NIFF_OPTIMIZE_VTX_NV: {
        niff_vtx_nv_group *x = &f->vector_list.vtx_nv_group[g];
        r = (group_ref){(uint8_t *)x->vtx_nv, &x->vtx_nv_num, &x->this_vtx_nv_group_index,
                        sizeof *x->vtx_nv};
        break;
    }
    case NIFF_OPTIMIZE_TRI_NV: {
        niff_tri_nv_group *x = &f->vector_list.tri_nv_group[g];
        r = (group_ref){(uint8_t *)x->tri_nv, &x->tri_nv_num, &x->this_tri_nv_group_index,
                        sizeof *x->tri_nv};
        break;
    }
    case NIFF_OPTIMIZE_VTX_COLOR: {
        niff_vtx_color_group *x = &f->color_list.vtx_color_group[g];
        r = (group_ref){(uint8_t *)x->vtx_color, &x->vtx_color_num, &x->this_vtx_color_group_index,
                        sizeof *x->vtx_color};
        break;
    }
    case NIFF_OPTIMIZE_TRI_COLOR: {
        niff_tri_color_group *x = &f->color_list.tri_color_group[g];
        r = (group_ref){(uint8_t *)x->tri_color, &x->tri_color_num, &x->this_tri_color_group_index,
                        sizeof *x->tri_color};
        break;
    }
    case NIFF_OPTIMIZE_ST: {
        niff_st_group *x = &f->st_list.st_group[g];
        r = (group_ref){(uint8_t *)x->st, &x->st_num, &x->this_st_group_index, sizeof *x->st};
        break;
    }
    default: {
        niff_weight_group *x = &f->weight_list.weight_group[g];
        r = (group_ref){(uint8_t *)x->weight, &x->weight_num, &x->this_weight_group_index,
                        sizeof *x->weight};
        break;
    }
    }
    return r;
}

/* Moves group `from` to position `to` (to <= from) of its list. */
static void move_group(niff_file *f, int kind, uint32_t from, uint32_t to)
{
#define MOVE_(arr) (arr)[to] = (arr)[from]
    switch (kind) {
    case NIFF_OPTIMIZE_VTX: MOVE_(f->vtx_list.vtx_group); break;
    case NIFF_OPTIMIZE_VTX_NV: MOVE_(f->vector_list.vtx_nv_group); break;
    case NIFF_OPTIMIZE_TRI_NV: MOVE_(f->vector_list.tri_nv_group); break;
    case NIFF_OPTIMIZE_VTX_COLOR: MOVE_(f->color_list.vtx_color_group); break;
    case NIFF_OPTIMIZE_TRI_COLOR: MOVE_(f->color_list.tri_color_group); break;
    case NIFF_OPTIMIZE_ST: MOVE_(f->st_list.st_group); break;
    default: MOVE_(f->weight_list.weight_group); break;
    }
#undef MOVE_
}

/* ---- every group reference ---------------------------------------------------------- */

/* Calls fn on every word that names a group: the TriGroups' reference
 * areas, the envelope parts' groups and the Clusters' groups. `owner` says
 * who names it (NIFFI_OPT_TRI_GROUP with the TriGroup, or NIFFI_OPT_SKIN for
 * an envelope part or a Cluster, whose groups are index-aligned). */
void niffi_opt_group_refs(niff_file *f, niffi_opt_group_fn fn, void *user)
{
    static const int area_kind[6] = {NIFF_OPTIMIZE_VTX,       NIFF_OPTIMIZE_TRI_COLOR,
                                     NIFF_OPTIMIZE_VTX_COLOR, NIFF_OPTIMIZE_TRI_NV,
                                     NIFF_OPTIMIZE_VTX_NV,    NIFF_OPTIMIZE_ST};
    static const uint32_t area_flag[6] = {
        NIFF_TRI_ANIM_VTX_FULL,    NIFF_TRI_ANIM_TRI_COLOR_FULL, NIFF_TRI_ANIM_VTX_COLOR_FULL,
        NIFF_TRI_ANIM_TRI_NV_FULL, NIFF_TRI_ANIM_VTX_NV_FULL,    NIFF_TRI_ANIM_ST_FULL};
    for (uint32_t t = 0; t < f->tri_list.tri_group_num; t++) {
        niff_tri_group *g = &f->tri_list.tri_group[t];
        niff_tri_ref_area *area[6] = {&g->vtx,    &g->tri_color, &g->vtx_color,
                                      &g->tri_nv, &g->vtx_nv,    &g->st};
        for (int a = 0; a < 6; a++) {
            uint32_t n = niffi_ref_area_groups(g, area[a], area_flag[a]);
            for (uint32_t k = 0; area[a]->group_index && k < n; k++)
                fn(user, area_kind[a], &area[a]->group_index[k], NIFFI_OPT_TRI_GROUP, t);
        }
    }
    for (uint32_t e = 0; e < f->envelope_list.envelope_num; e++) {
        niff_envelope *en = &f->envelope_list.envelope[e];
        for (uint32_t i = 0; i < en->full_weighted_part_num; i++) {
            niff_full_weighted_part *p = &en->full_weighted_part[i];
            fn(user, NIFF_OPTIMIZE_VTX, &p->full_weighted_vtx_group_index, NIFFI_OPT_SKIN, e);
            fn(user, NIFF_OPTIMIZE_VTX_NV, &p->full_weighted_vtx_nv_group_index, NIFFI_OPT_SKIN, e);
            fn(user, NIFF_OPTIMIZE_TRI_NV, &p->full_weighted_tri_nv_group_index, NIFFI_OPT_SKIN, e);
            fn(user, NIFF_OPTIMIZE_VTX_COLOR, &p->full_weighted_vtx_color_group_index,
               NIFFI_OPT_SKIN, e);
            fn(user, NIFF_OPTIMIZE_TRI_COLOR, &p->full_weighted_tri_color_group_index,
               NIFFI_OPT_SKIN, e);
            fn(user, NIFF_OPTIMIZE_ST, &p->full_weighted_st_group_index, NIFFI_OPT_SKIN, e);
        }
        for (uint32_t i = 0; i < en->weighted_part_num; i++) {
            niff_weighted_part *p = &en->weighted_part[i];
            uint32_t n = p->affected_node_num + p->external_affected_obj_num;
            fn(user, NIFF_OPTIMIZE_ST, &p->weight_st_group_index, NIFFI_OPT_SKIN, e);
            for (uint32_t j = 0; j < n; j++) {
                fn(user, NIFF_OPTIMIZE_WEIGHT, &p->weight_group_index[j], NIFFI_OPT_SKIN, e);
                fn(user, NIFF_OPTIMIZE_VTX, &p->weight_vtx_group_index[j], NIFFI_OPT_SKIN, e);
                fn(user, NIFF_OPTIMIZE_VTX_NV, &p->weight_vtx_nv_group_index[j], NIFFI_OPT_SKIN, e);
                fn(user, NIFF_OPTIMIZE_TRI_NV, &p->weight_tri_nv_group_index[j], NIFFI_OPT_SKIN, e);
                fn(user, NIFF_OPTIMIZE_VTX_COLOR, &p->weight_vtx_color_group_index[j],
                   NIFFI_OPT_SKIN, e);
                fn(user, NIFF_OPTIMIZE_TRI_COLOR, &p->weight_tri_color_group_index[j],
                   NIFFI_OPT_SKIN, e);
            }
        }
        for (uint32_t i = 0; i < en->morph_part_num; i++) {
            niff_morph_part *p = &en->morph_part[i];
            fn(user, NIFF_OPTIMIZE_ST, &p->morph_st_group_index, NIFFI_OPT_SKIN, e);
            for (uint32_t j = 0; j < p->table_num; j++) {
                fn(user, NIFF_OPTIMIZE_VTX, &p->morph_vtx_group_index[j], NIFFI_OPT_SKIN, e);
                fn(user, NIFF_OPTIMIZE_VTX_NV, &p->morph_vtx_nv_group_index[j], NIFFI_OPT_SKIN, e);
                fn(user, NIFF_OPTIMIZE_TRI_NV, &p->morph_tri_nv_group_index[j], NIFFI_OPT_SKIN, e);
                fn(user, NIFF_OPTIMIZE_VTX_COLOR, &p->morph_vtx_color_group_index[j],
                   NIFFI_OPT_SKIN, e);
                fn(user, NIFF_OPTIMIZE_TRI_COLOR, &p->morph_tri_color_group_index[j],
                   NIFFI_OPT_SKIN, e);
            }
        }
    }
    for (uint32_t c = 0; c < f->cluster_list.cluster_shape_num; c++) {
        niff_cluster_shape *cs = &f->cluster_list.cluster_shape[c];
        for (uint32_t i = 0; i < cs->cluster_num; i++) {
            niff_cluster *x = &cs->cluster[i];
            fn(user, NIFF_OPTIMIZE_VTX, &x->cluster_vtx_group_index, NIFFI_OPT_SKIN, c);
            fn(user, NIFF_OPTIMIZE_VTX_NV, &x->cluster_vtx_nv_group_index, NIFFI_OPT_SKIN, c);
            fn(user, NIFF_OPTIMIZE_TRI_NV, &x->cluster_tri_nv_group_index, NIFFI_OPT_SKIN, c);
            fn(user, NIFF_OPTIMIZE_VTX_COLOR, &x->cluster_vtx_color_group_index, NIFFI_OPT_SKIN, c);
            fn(user, NIFF_OPTIMIZE_TRI_COLOR, &x->cluster_tri_color_group_index, NIFFI_OPT_SKIN, c);
            fn(user, NIFF_OPTIMIZE_ST, &x->cluster_st_group_index, NIFFI_OPT_SKIN, c);
        }
    }
}

/* ---- the state of one run ------------------------------------------------------------ */

typedef struct opt {
    niff_file *f;
    const niff_allocator *a;
    niff_error *err;
    niff_optimize_report *r;
    int bad; /* an out-of-range index was found (E1011 set) */
    int oom;
    uint32_t base[NIFF_OPTIMIZE_KIND_COUNT + 1]; /* global group id = base[kind] + group */
    uint32_t *parent;                            /* union-find over global group ids */
    unsigned char *skin;                         /* per id: named by an envelope part / Cluster */
    unsigned char *used;                         /* per id: named by anything */
    uint32_t *map;                               /* per id: new group index (drop) */
} opt;

static void fail_range(opt *o, const char *what, uint32_t v, uint32_t n)
{
    if (o->bad) return;
    o->bad = 1;
    niffi_error_set(o->err, NIFF_E_OPTIMIZE_INPUT, 0, 0, "",
                    "%s %u is out of range (%u there): the model does not check "
                    "(niff check says where); nothing changed",
                    what, (unsigned)v, (unsigned)n);
}

static uint32_t find(uint32_t *parent, uint32_t x)
{
    while (parent[x] != x) {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    return x;
}

/* ---- pass 1: who names which group --------------------------------------------------- */

typedef struct link_state {
    opt *o;
    uint32_t last_kind, last_owner, last_id; /* the previous group of the same area */
    int have_last;
} link_state;

static void note_group(void *user, int kind, uint32_t *ref, int owner_kind, uint32_t owner)
{
    link_state *s = user;
    opt *o = s->o;
    if (*ref == NIFF_NONE) return;
    uint32_t n = *group_num_of(o->f, kind);
    if (*ref >= n) {
        fail_range(o, "a group index", *ref, n);
        return;
    }
    uint32_t id = o->base[kind] + *ref;
    o->used[id] = 1;
    if (owner_kind == NIFFI_OPT_SKIN) o->skin[id] = 1;
    /* the groups of one TriGroup area share one index space */
    if (owner_kind == NIFFI_OPT_TRI_GROUP && s->have_last && s->last_kind == (uint32_t)kind &&
        s->last_owner == owner) {
        uint32_t x = find(o->parent, id), y = find(o->parent, s->last_id);
        if (x != y) o->parent[x > y ? x : y] = x > y ? y : x;
    }
    s->have_last = owner_kind == NIFFI_OPT_TRI_GROUP;
    s->last_kind = (uint32_t)kind;
    s->last_owner = owner;
    s->last_id = id;
}

/* ---- pass 2: merge duplicate entries within each family of groups --------------------- */

typedef struct family {
    const opt *o;
    int kind;
    uint32_t member_num;
    group_ref *member;
} family;

/* Entries a and b of a family: equal when every member has both or neither
 * and, where it has them, the same bytes. */
static int cmp_entry(const void *ctx, uint32_t a, uint32_t b)
{
    const family *fa = ctx;
    for (uint32_t m = 0; m < fa->member_num; m++) {
        const group_ref *g = &fa->member[m];
        int ha = a < *g->num, hb = b < *g->num;
        if (ha != hb) return ha ? -1 : 1;
        if (!ha) continue;
        int c = memcmp(g->entry + a * g->entry_size, g->entry + b * g->entry_size, g->entry_size);
        if (c) return c;
    }
    return a < b ? -1 : a > b;
}

static int same_entry(const family *fa, uint32_t a, uint32_t b)
{
    for (uint32_t m = 0; m < fa->member_num; m++) {
        const group_ref *g = &fa->member[m];
        int ha = a < *g->num, hb = b < *g->num;
        if (ha != hb) return 0;
        if (ha &&
            memcmp(g->entry + a * g->entry_size, g->entry + b * g->entry_size, g->entry_size) != 0)
            return 0;
    }
    return 1;
}

/* The Tri words that index entries of a kind's groups (corner c of 3, or
 * the triangle's own for TriNv / TriColor). */
static uint32_t tri_words(niff_tri *t, int kind, uint32_t **w)
{
    switch (kind) {
    case NIFF_OPTIMIZE_VTX:
        w[0] = &t->vtx_index0, w[1] = &t->vtx_index1, w[2] = &t->vtx_index2;
        return 3;
    case NIFF_OPTIMIZE_VTX_NV:
        w[0] = &t->vtx_nv_index0, w[1] = &t->vtx_nv_index1, w[2] = &t->vtx_nv_index2;
        return 3;
    case NIFF_OPTIMIZE_VTX_COLOR:
        w[0] = &t->vtx_color_index0, w[1] = &t->vtx_color_index1, w[2] = &t->vtx_color_index2;
        return 3;
    case NIFF_OPTIMIZE_ST:
        w[0] = &t->st_index0, w[1] = &t->st_index1, w[2] = &t->st_index2;
        return 3;
    case NIFF_OPTIMIZE_TRI_NV: w[0] = &t->tri_nv_index; return 1;
    case NIFF_OPTIMIZE_TRI_COLOR: w[0] = &t->tri_color_index; return 1;
    default: return 0;
    }
}

/* The TriGroup area of a kind (NULL for WeightGroups). */
static niff_tri_ref_area *area_of(niff_tri_group *g, int kind, uint32_t *flag)
{
    switch (kind) {
    case NIFF_OPTIMIZE_VTX: *flag = NIFF_TRI_ANIM_VTX_FULL; return &g->vtx;
    case NIFF_OPTIMIZE_VTX_NV: *flag = NIFF_TRI_ANIM_VTX_NV_FULL; return &g->vtx_nv;
    case NIFF_OPTIMIZE_TRI_NV: *flag = NIFF_TRI_ANIM_TRI_NV_FULL; return &g->tri_nv;
    case NIFF_OPTIMIZE_VTX_COLOR: *flag = NIFF_TRI_ANIM_VTX_COLOR_FULL; return &g->vtx_color;
    case NIFF_OPTIMIZE_TRI_COLOR: *flag = NIFF_TRI_ANIM_TRI_COLOR_FULL; return &g->tri_color;
    case NIFF_OPTIMIZE_ST: *flag = NIFF_TRI_ANIM_ST_FULL; return &g->st;
    default: return NULL;
    }
}

/* The family (union-find root) a TriGroup's area of `kind` names, or
 * NIFF_NONE when it names no group. */
static uint32_t area_family(opt *o, niff_tri_group *g, int kind)
{
    uint32_t flag;
    niff_tri_ref_area *a = area_of(g, kind, &flag);
    uint32_t n = a ? niffi_ref_area_groups(g, a, flag) : 0;
    for (uint32_t k = 0; a && a->group_index && k < n; k++)
        if (a->group_index[k] != NIFF_NONE)
            return find(o->parent, o->base[kind] + a->group_index[k]);
    return NIFF_NONE;
}

/* Checks that every Tri index into a mergeable family is in range of it. */
static void check_tri_indices(opt *o, int kind, const uint32_t *fam_len)
{
    niff_file *f = o->f;
    for (uint32_t t = 0; t < f->tri_list.tri_group_num && !o->bad; t++) {
        niff_tri_group *g = &f->tri_list.tri_group[t];
        uint32_t root = area_family(o, g, kind);
        if (root == NIFF_NONE) continue;
        for (uint32_t i = 0; i < g->tri_num; i++) {
            uint32_t *w[3];
            uint32_t n = tri_words(&g->tri[i], kind, w);
            for (uint32_t c = 0; c < n; c++)
                if (*w[c] != NIFF_NONE && *w[c] >= fam_len[root])
                    fail_range(o, "a triangle's entry index", *w[c], fam_len[root]);
        }
    }
}

/* Merges one kind: every family of its groups that only TriGroups name. */
static void merge_kind(opt *o, int kind, int dry)
{
    niff_file *f = o->f;
    uint32_t gn = *group_num_of(f, kind), b = o->base[kind],
             total = o->base[NIFF_OPTIMIZE_KIND_COUNT];
    if (gn == 0 || kind == NIFF_OPTIMIZE_WEIGHT) return;
    uint32_t *fam_len = niffi_calloc(o->a, total, sizeof *fam_len);
    unsigned char *mergeable = niffi_calloc(o->a, total, 1);
    if (!fam_len || !mergeable) {
        o->oom = 1;
        goto done;
    }
    for (uint32_t g = 0; g < gn; g++) mergeable[find(o->parent, b + g)] = 1;
    for (uint32_t g = 0; g < gn; g++) {
        uint32_t root = find(o->parent, b + g);
        if (o->skin[b + g]) mergeable[root] = 0;
        if (!o->used[b + g]) continue;
        uint32_t n = *group_at(f, kind, g).num;
        if (n > fam_len[root]) fam_len[root] = n;
    }
    if (dry) {
        check_tri_indices(o, kind, fam_len);
        goto done;
    }
    for (uint32_t g = 0; g < gn; g++) {
        uint32_t root = find(o->parent, b + g);
        if (o->used[b + g] && !mergeable[root] && root == b + g) o->r->groups_kept_aligned++;
    }
    for (uint32_t root = b; root < b + gn && !o->oom; root++) {
        if (find(o->parent, root) != root || !mergeable[root] || !o->used[root]) continue;
        uint32_t len = fam_len[root];
        if (len < 2) continue;
        family fa = {o, kind, 0, NULL};
        for (uint32_t g = 0; g < gn; g++) fa.member_num += find(o->parent, b + g) == root;
        fa.member = niffi_malloc(o->a, fa.member_num * sizeof *fa.member);
        uint32_t *idx = niffi_malloc(o->a, (size_t)len * sizeof *idx);
        uint32_t *tmp = niffi_malloc(o->a, (size_t)len * sizeof *tmp);
        uint32_t *map = niffi_malloc(o->a, (size_t)len * sizeof *map);
        if (!fa.member || !idx || !tmp || !map) {
            o->oom = 1;
        } else {
            uint32_t m = 0;
            for (uint32_t g = 0; g < gn; g++)
                if (find(o->parent, b + g) == root) fa.member[m++] = group_at(f, kind, g);
            for (uint32_t i = 0; i < len; i++) idx[i] = i;
            niffi_merge_sort(idx, tmp, len, cmp_entry, &fa);
            /* rep: the first (lowest) index of each run of equal entries */
            uint32_t *rep = tmp;
            for (uint32_t i = 0; i < len; i++)
                rep[idx[i]] =
                    i > 0 && same_entry(&fa, idx[i - 1], idx[i]) ? rep[idx[i - 1]] : idx[i];
            uint32_t kept = 0;
            for (uint32_t i = 0; i < len; i++)
                if (rep[i] == i) map[i] = kept++;
            for (uint32_t i = 0; i < len; i++) map[i] = map[rep[i]];
            if (kept < len) {
                o->r->entries_merged[kind] += len - kept;
                /* compact every member in place (a kept entry only moves down) */
                for (uint32_t k = 0; k < fa.member_num; k++) {
                    group_ref *g = &fa.member[k];
                    uint32_t n = 0;
                    for (uint32_t i = 0; i < *g->num; i++)
                        if (rep[i] == i) {
                            if (map[i] != i)
                                memmove(g->entry + map[i] * g->entry_size,
                                        g->entry + i * g->entry_size, g->entry_size);
                            n++;
                        }
                    *g->num = n;
                }
                /* and follow it in every Tri that names the family */
                for (uint32_t t = 0; t < f->tri_list.tri_group_num; t++) {
                    niff_tri_group *tg = &f->tri_list.tri_group[t];
                    if (area_family(o, tg, kind) != root) continue;
                    for (uint32_t i = 0; i < tg->tri_num; i++) {
                        uint32_t *w[3];
                        uint32_t n = tri_words(&tg->tri[i], kind, w);
                        for (uint32_t c = 0; c < n; c++)
                            if (*w[c] != NIFF_NONE) *w[c] = map[*w[c]];
                    }
                }
            }
        }
        niffi_free(o->a, fa.member);
        niffi_free(o->a, idx);
        niffi_free(o->a, tmp);
        niffi_free(o->a, map);
    }
done:
    niffi_free(o->a, fam_len);
    niffi_free(o->a, mergeable);
}

/* ---- pass 3: drop the groups nothing names ------------------------------------------- */

static void renumber_group(void *user, int kind, uint32_t *ref, int owner_kind, uint32_t owner)
{
    opt *o = user;
    (void)owner_kind;
    (void)owner;
    if (*ref != NIFF_NONE) *ref = o->map[o->base[kind] + *ref];
}

static void drop_groups(opt *o)
{
    niff_file *f = o->f;
    for (int kind = 0; kind < NIFF_OPTIMIZE_KIND_COUNT; kind++) {
        uint32_t *num = group_num_of(f, kind), b = o->base[kind], kept = 0;
        for (uint32_t g = 0; g < *num; g++) {
            if (!o->used[b + g]) {
                o->map[b + g] = NIFF_NONE;
                continue;
            }
            o->map[b + g] = kept;
            if (kept != g) move_group(f, kind, g, kept);
            *group_at(f, kind, kept).this_index = kept;
            kept++;
        }
        o->r->groups_dropped[kind] = *num - kept;
        *num = kept;
    }
    niffi_opt_group_refs(f, renumber_group, o);
}

/* ---- pass 4: the triangle order ---------------------------------------------------- */

/* The N64 vertex ids of a TriGroup's corners (distinct vertex, St, normal,
 * colour combinations) and their number, or UINT32_MAX out of memory. */
static uint32_t corner_ids(const opt *o, const niff_tri_group *g, uint32_t *id)
{
    uint32_t *rec = niffi_malloc(o->a, 12 * (size_t)(g->tri_num ? g->tri_num : 1) * sizeof *rec);
    if (!rec) return UINT32_MAX;
    for (uint32_t t = 0; t < g->tri_num; t++) {
        const niff_tri *q = &g->tri[t];
        const uint32_t w[12] = {q->vtx_index0, q->st_index0, q->vtx_nv_index0, q->vtx_color_index0,
                                q->vtx_index1, q->st_index1, q->vtx_nv_index1, q->vtx_color_index1,
                                q->vtx_index2, q->st_index2, q->vtx_nv_index2, q->vtx_color_index2};
        memcpy(rec + 12 * (size_t)t, w, sizeof w);
    }
    uint32_t n = niffi_distinct_ids(o->a, rec, 3 * g->tri_num, 4, id);
    niffi_free(o->a, rec);
    return n;
}

/* Vertices and loads of TriGroup g as it is now. */
static int count_loads(const opt *o, const niff_tri_group *g, uint32_t cache, uint32_t *vertices,
                       uint32_t *loads)
{
    *vertices = *loads = 0;
    if (g->tri_num == 0) return 0;
    uint32_t *id = niffi_malloc(o->a, 3 * (size_t)g->tri_num * sizeof *id);
    if (!id) return -1;
    uint32_t n = corner_ids(o, g, id);
    if (n == UINT32_MAX) {
        niffi_free(o->a, id);
        return -1;
    }
    niffi_n64_loads l;
    niffi_n64_batches(id, g->tri_num, cache, NULL, NULL, &l);
    *vertices = n;
    *loads = l.batches;
    niffi_free(o->a, id);
    return 0;
}

/* Whether the Parts that index TriGroup t's triangles can follow a new
 * order: every Part a Shape on t links is linked by no Shape on other
 * geometry. */
static int parts_can_follow(const niff_file *f, uint32_t t)
{
    for (uint32_t s = 0; s < f->shape_list.shape_num; s++) {
        const niff_shape *a = &f->shape_list.shape[s];
        if (niffi_opt_shape_kind(f, a) != NIFF_TAG_TRI_GROUP || a->shape_tri_link != t) continue;
        for (uint32_t j = 0; j < a->shape_part_num; j++)
            for (uint32_t s2 = 0; s2 < f->shape_list.shape_num; s2++) {
                const niff_shape *b = &f->shape_list.shape[s2];
                if (niffi_opt_shape_kind(f, b) == NIFF_TAG_TRI_GROUP && b->shape_tri_link == t)
                    continue;
                for (uint32_t k = 0; k < b->shape_part_num; k++)
                    if (b->shape_part_link[k] == a->shape_part_link[j]) return 0;
            }
    }
    return 1;
}

static void remap_parts(niff_file *f, uint32_t t, const uint32_t *new_of, uint32_t tri_num)
{
    for (uint32_t i = 0; i < f->part_list.part_num; i++) {
        niff_part *p = &f->part_list.part[i];
        int mine = 0;
        for (uint32_t s = 0; s < f->shape_list.shape_num && !mine; s++) {
            const niff_shape *sh = &f->shape_list.shape[s];
            if (niffi_opt_shape_kind(f, sh) != NIFF_TAG_TRI_GROUP || sh->shape_tri_link != t)
                continue;
            for (uint32_t j = 0; j < sh->shape_part_num && !mine; j++)
                mine = sh->shape_part_link[j] == i;
        }
        for (uint32_t j = 0; mine && j < p->part_tri_num; j++)
            if (p->tri_index[j] < tri_num) p->tri_index[j] = new_of[p->tri_index[j]];
    }
}

static void order_tri_group(opt *o, const niff_optimize_opts *op, uint32_t cache, uint32_t t)
{
    niff_file *f = o->f;
    niff_tri_group *g = &f->tri_list.tri_group[t];
    uint32_t n = g->tri_num;
    if (n < 2) return;
    if (niffi_opt_order_kept(f, t) || !parts_can_follow(f, t)) {
        o->r->tri_group[t].order_kept = 1;
        return;
    }
    uint32_t *id = niffi_malloc(o->a, 3 * (size_t)n * sizeof *id);
    uint32_t *order = niffi_malloc(o->a, (size_t)n * sizeof *order);
    uint32_t *new_of = niffi_malloc(o->a, (size_t)n * sizeof *new_of);
    float *pos = NULL;
    uint32_t vn = id ? corner_ids(o, g, id) : UINT32_MAX;
    if (!order || !new_of || vn == UINT32_MAX) goto oom;
    /* positions per id, from the first VtxGroup, for an order function that wants them */
    pos = niffi_calloc(o->a, (size_t)vn * 3 + 3, sizeof *pos);
    if (!pos) goto oom;
    uint32_t vg_index = g->vtx.group_index ? g->vtx.group_index[0] : NIFF_NONE;
    if (vg_index < f->vtx_list.vtx_group_num) {
        const niff_vtx_group *vg = &f->vtx_list.vtx_group[vg_index];
        for (uint32_t i = 0; i < n; i++) {
            const uint32_t v[3] = {g->tri[i].vtx_index0, g->tri[i].vtx_index1,
                                   g->tri[i].vtx_index2};
            for (int c = 0; c < 3; c++) {
                if (v[c] >= vg->vtx_num) continue;
                float *p = pos + 3 * (size_t)id[3 * (size_t)i + (size_t)c];
                p[0] = vg->vtx[v[c]].x_coordinate;
                p[1] = vg->vtx[v[c]].y_coordinate;
                p[2] = vg->vtx[v[c]].z_coordinate;
            }
        }
    }
    uint64_t before, after;
    if (niffi_n64_best_order(o->a, id, n, pos, vn, cache, op->order, op->order_user, order, &before,
                             &after) != 0)
        goto oom;
    if (after < before) {
        niff_tri *copy = niffi_malloc(o->a, (size_t)n * sizeof *copy);
        if (!copy) goto oom;
        memcpy(copy, g->tri, (size_t)n * sizeof *copy);
        for (uint32_t k = 0; k < n; k++) {
            g->tri[k] = copy[order[k]];
            g->tri[k].this_tri_index = k;
            new_of[order[k]] = k;
        }
        niffi_free(o->a, copy);
        remap_parts(f, t, new_of, n);
    }
    goto done;
oom:
    o->oom = 1;
done:
    niffi_free(o->a, id);
    niffi_free(o->a, order);
    niffi_free(o->a, new_of);
    niffi_free(o->a, pos);
}

/* ---- the driver ---------------------------------------------------------------------- */

void niff_optimize_report_free(niff_optimize_report *r)
{
    if (!r) return;
    niffi_free(&r->allocator_, r->tri_group);
    r->tri_group = NULL;
    r->tri_group_num = 0;
}

int niff_optimize(niff_file *f, const niff_optimize_opts *opts, niff_optimize_report *report,
                  niff_error *err)
{
    niff_optimize_opts op;
    if (opts)
        op = *opts;
    else
        memset(&op, 0, sizeof op);
    niff_optimize_report local;
    niff_optimize_report *r = report ? report : &local;
    memset(r, 0, sizeof *r);
    r->allocator_ = op.allocator;
    uint32_t cache = op.cache ? op.cache : NIFF_OPTIMIZE_DEFAULT_CACHE;
    if (!f || cache < NIFFI_N64_VTX_CACHE_MIN || cache > NIFFI_N64_VTX_CACHE_MAX ||
        (op.flags &
         ~(uint32_t)(NIFF_OPTIMIZE_NO_MERGE | NIFF_OPTIMIZE_NO_DROP | NIFF_OPTIMIZE_NO_ORDER))) {
        niffi_error_set(err, NIFF_E_INVALID_ARGUMENT, 0, 0, "", "%s",
                        !f ? "no model" : "optimize options out of range (cache 3..1024, flags)");
        return -1;
    }
    r->cache = cache;
    opt o;
    memset(&o, 0, sizeof o);
    o.f = f;
    o.a = &op.allocator;
    o.err = err;
    o.r = r;
    for (int k = 0; k < NIFF_OPTIMIZE_KIND_COUNT; k++)
        o.base[k + 1] = o.base[k] + *group_num_of(f, k);
    uint32_t total = o.base[NIFF_OPTIMIZE_KIND_COUNT];
    uint32_t tg_num = f->tri_list.tri_group_num;
    o.parent = niffi_malloc(o.a, ((size_t)total + 1) * sizeof *o.parent);
    o.skin = niffi_calloc(o.a, (size_t)total + 1, 1);
    o.used = niffi_calloc(o.a, (size_t)total + 1, 1);
    o.map = niffi_malloc(o.a, ((size_t)total + 1) * sizeof *o.map);
    r->tri_group = niffi_calloc(o.a, (size_t)tg_num + 1, sizeof *r->tri_group);
    int rc = -1;
    if (!o.parent || !o.skin || !o.used || !o.map || !r->tri_group) goto oom;
    r->tri_group_num = tg_num;
    for (uint32_t i = 0; i < total; i++) o.parent[i] = i;

    /* look first: every index followed is in range, else nothing changes */
    link_state ls = {&o, 0, 0, 0, 0};
    niffi_opt_group_refs(f, note_group, &ls);
    for (int k = 0; k < NIFF_OPTIMIZE_KIND_COUNT && !o.bad && !o.oom; k++) merge_kind(&o, k, 1);
    if (!o.bad && !o.oom) niffi_opt_names(f, o.a, 1, NULL, err, &o.bad, &o.oom);
    if (o.oom) goto oom;
    if (o.bad) goto done;

    for (uint32_t t = 0; t < tg_num; t++) {
        niff_optimize_tri_group *x = &r->tri_group[t];
        x->index = x->new_index = t;
        x->tri_num = f->tri_list.tri_group[t].tri_num;
        if (count_loads(&o, &f->tri_list.tri_group[t], cache, &x->vertices, &x->loads) != 0)
            goto oom;
        r->loads += x->loads;
    }
    if (!(op.flags & NIFF_OPTIMIZE_NO_MERGE))
        for (int k = 0; k < NIFF_OPTIMIZE_KIND_COUNT && !o.oom; k++) merge_kind(&o, k, 0);
    if (o.oom) goto oom;
    if (!(op.flags & NIFF_OPTIMIZE_NO_DROP)) {
        drop_groups(&o);
        if (niffi_opt_names(f, o.a, 0, &r->names_dropped, err, &o.bad, &o.oom) != 0) goto oom;
    }
    if (!(op.flags & NIFF_OPTIMIZE_NO_ORDER))
        for (uint32_t t = 0; t < tg_num && !o.oom; t++) order_tri_group(&o, &op, cache, t);
    if (o.oom) goto oom;
    for (uint32_t t = 0; t < tg_num; t++) {
        niff_optimize_tri_group *x = &r->tri_group[t];
        if (count_loads(&o, &f->tri_list.tri_group[t], cache, &x->new_vertices, &x->new_loads) != 0)
            goto oom;
        r->new_loads += x->new_loads;
    }
    rc = 0;
    goto done;
oom:
    niffi_error_set(err, NIFF_E_OUT_OF_MEMORY, 0, 0, "", "out of memory");
done:
    niffi_free(o.a, o.parent);
    niffi_free(o.a, o.skin);
    niffi_free(o.a, o.used);
    niffi_free(o.a, o.map);
    if (rc != 0 || !report) niff_optimize_report_free(r);
    return rc;
}
