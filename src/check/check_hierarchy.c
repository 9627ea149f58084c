/* The Obj hierarchy (§3.5, R13): built from obj_child_link and obj_lod_link,
 * as real files require. Every Obj has at most one linking Obj and there is
 * no cycle (errors: either leaves an Obj without one world transform), and
 * obj_parent_link names the linking Obj. That link decides nothing, so a
 * mismatch is a warning, and so is 0xffffffff, which real creator-2/3 files
 * write for children of the root and of null objects. Objs hung under IK nodes
 * (ChainRoot/Joint/Effector obj_index) are linked by no Obj and have obj_parent_link 0xffffffff in
 * real files. Links into a Switch (0x80000000 | N) are not Obj edges. An
 * Obj listed by one parent both as child and as LOD has one parent. */
#include <stdio.h>

#include "check/check_internal.h"
#include "util/alloc.h"

typedef struct link {
    uint32_t from; /* the linking Obj, NIFF_NONE if none */
    uint32_t k;    /* position in its array */
    int lod;       /* obj_lod_link (1) or obj_child_link (0) */
} link;

static const char *link_name(const link *l)
{
    return l->lod ? "obj_lod_link" : "obj_child_link";
}

static size_t link_member(const link *l)
{
    return l->lod ? offsetof(niff_obj, obj_lod_link) : offsetof(niff_obj, obj_child_link);
}

static void at_obj(niffi_at *at, const niff_file *f, uint32_t i)
{
    niffi_at_set(at, &niffi_t_obj, &f->obj_list.obj[i], NULL, "ObjList.obj", i);
}

/* Every edge p -> child (each counted once per link). */
#define FOR_EACH_EDGE(f, p, child, l, BODY)                                    \
    for (uint32_t p = 0; p < (f)->obj_list.obj_num; p++) {                     \
        const niff_obj *o_ = &(f)->obj_list.obj[p];                            \
        for (int lod_ = 0; lod_ < 2; lod_++) {                                 \
            uint32_t n_ = lod_ ? o_->obj_lod_num : o_->obj_child_num;          \
            const uint32_t *a_ = lod_ ? o_->obj_lod_link : o_->obj_child_link; \
            for (uint32_t k_ = 0; a_ && k_ < n_; k_++) {                       \
                uint32_t child = a_[k_];                                       \
                if (child >= (f)->obj_list.obj_num) continue;                  \
                link l = {p, k_, lod_};                                        \
                BODY                                                           \
            }                                                                  \
        }                                                                      \
    }

static void parents(niffi_check *c, link *by)
{
    const niff_file *f = c->f;
    uint32_t n = f->obj_list.obj_num;
    niffi_at at;
    char b[16];
    for (uint32_t i = 0; i < n; i++) by[i].from = NIFF_NONE;
    FOR_EACH_EDGE(f, p, child, l, {
        if (by[child].from == NIFF_NONE) {
            by[child] = l;
        } else if (by[child].from != p) { /* one Obj may list it as child and LOD */
            at_obj(&at, f, p);
            niffi_check_field(c, NIFF_E_OBJ_MULTI_PARENT, &at, link_member(&l), link_name(&l), l.k,
                              "links Obj %u, which Obj %u already links (%s[%u])", child,
                              by[child].from, link_name(&by[child]), by[child].k);
        }
    })
    for (uint32_t i = 0; i < n; i++) {
        const niff_obj *o = &f->obj_list.obj[i];
        uint32_t parent = o->obj_parent_link;
        if (parent != NIFF_NONE && parent >= n) continue; /* a reference error */
        if (parent == by[i].from) continue;
        at_obj(&at, f, i);
        if (by[i].from == NIFF_NONE)
            niffi_check_field(c, NIFF_E_OBJ_PARENT, &at, NIFFI_F(niff_obj, obj_parent_link),
                              NIFF_NONE,
                              "%u, but Obj %u links it neither in obj_child_link nor in "
                              "obj_lod_link",
                              parent, parent);
        else if (parent == NIFF_NONE)
            niffi_check_field(c, NIFF_E_OBJ_PARENT_NONE, &at, NIFFI_F(niff_obj, obj_parent_link),
                              NIFF_NONE,
                              "0xffffffff, but Obj %u links it (%s[%u]); real files do this for "
                              "children of the root and of null objects (R13)",
                              by[i].from, link_name(&by[i]), by[i].k);
        else
            niffi_check_field(c, NIFF_E_OBJ_PARENT, &at, NIFFI_F(niff_obj, obj_parent_link),
                              NIFF_NONE, "%s, but the Obj that links it is Obj %u (%s[%u])",
                              niffi_check_value(parent, b), by[i].from, link_name(&by[i]), by[i].k);
    }
}

/* Kahn's algorithm; what remains lies on or below a cycle. Each cycle is
 * reported once, at the link into its lowest-numbered Obj. */
static void cycles(niffi_check *c, uint32_t *indeg, uint32_t *queue, link *pred, uint8_t *mark)
{
    const niff_file *f = c->f;
    uint32_t n = f->obj_list.obj_num, head = 0, tail = 0;
    for (uint32_t i = 0; i < n; i++) indeg[i] = 0, mark[i] = 0, pred[i].from = NIFF_NONE;
    FOR_EACH_EDGE(f, p, child, l, {
        (void)l;
        indeg[child]++;
    })
    for (uint32_t i = 0; i < n; i++)
        if (!indeg[i]) queue[tail++] = i;
    while (head < tail) {
        uint32_t p = queue[head++];
        mark[p] = 1; /* done */
        const niff_obj *o = &f->obj_list.obj[p];
        for (int lod = 0; lod < 2; lod++) {
            uint32_t m = lod ? o->obj_lod_num : o->obj_child_num;
            const uint32_t *a = lod ? o->obj_lod_link : o->obj_child_link;
            for (uint32_t k = 0; a && k < m; k++)
                if (a[k] < n && --indeg[a[k]] == 0) queue[tail++] = a[k];
        }
    }
    if (tail == n) return;
    FOR_EACH_EDGE(f, p, child, l, {
        if (!mark[p] && !mark[child]) pred[child] = l;
    })
    /* pred is a functional graph on what remains: follow it from each Obj,
     * stamping the walk; meeting the walk's own stamp closes a new cycle */
    uint32_t *stamp = indeg; /* every remaining in-degree is spent below */
    for (uint32_t i = 0; i < n; i++) stamp[i] = 0;
    niffi_at at;
    for (uint32_t s = 0; s < n; s++) {
        if (mark[s] || stamp[s]) continue;
        uint32_t id = s + 1, v = s;
        while (v != NIFF_NONE && !mark[v] && !stamp[v]) {
            stamp[v] = id;
            v = pred[v].from;
        }
        if (v != NIFF_NONE && !mark[v] && stamp[v] == id) {
            uint32_t low = v, len = 0, u = v;
            do {
                if (u < low) low = u;
                u = pred[u].from;
                len++;
            } while (u != v && len <= n);
            const link *l = &pred[low];
            at_obj(&at, f, l->from);
            niffi_check_field(c, NIFF_E_OBJ_CYCLE, &at, link_member(l), link_name(l), l->k,
                              "links Obj %u, which is its own ancestor (a cycle of %u Obj%s)", low,
                              len, len == 1 ? "" : "s");
        }
    }
}

void niffi_check_hierarchy(niffi_check *c)
{
    uint32_t n = c->f->obj_list.obj_num;
    if (!n) return;
    link *by = niffi_calloc(c->alloc, n, sizeof *by);
    link *pred = niffi_calloc(c->alloc, n, sizeof *pred);
    uint32_t *indeg = niffi_calloc(c->alloc, n, sizeof *indeg);
    uint32_t *queue = niffi_calloc(c->alloc, n, sizeof *queue);
    uint8_t *mark = niffi_malloc(c->alloc, n);
    if (by && pred && indeg && queue && mark) {
        parents(c, by);
        cycles(c, indeg, queue, pred, mark);
    } else {
        c->oom = 1;
    }
    niffi_free(c->alloc, by);
    niffi_free(c->alloc, pred);
    niffi_free(c->alloc, indeg);
    niffi_free(c->alloc, queue);
    niffi_free(c->alloc, mark);
}
