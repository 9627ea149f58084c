/* Envelope System rules (§4.1-§4.5, §6): envelope_type 0, table_num, the
 * index alignment of a WeightedPart's per-node groups and of a MorphPart's
 * table entries, every EnvelopeTri / EnvelopeVtx index inside the groups of
 * the part it names, weight_index / weight_index_tri 0xffffffff exactly when
 * no WeightedPart is involved, and parts that nothing references. Weight
 * values are in check_weights.c.
 *
 * Real-file deviations (warnings): one filled per-node VtxColorGroup (R11,
 * vertex colours then index the filled one), vtx_nv_index != vtx_index
 * (R10). A colour or ST index no Mat of the Envelope's Shapes reads is W0453 /
 * W0456 (check_reads.c), not E0509 / E0510. */
#include <stdio.h>

#include "check/check_internal.h"
#include "rules/rules.h"
#include "util/alloc.h"

typedef struct part_groups {
    niffi_glen vtx, vtx_nv, tri_nv, vtx_color, tri_color, st, weight;
    int used;
} part_groups;

typedef struct env_ctx {
    niffi_check *c;
    const niff_envelope *e;
    uint32_t index;
    niffi_at at;
    part_groups *fwp, *wp, *mp;
    unsigned reads; /* NIFFI_READS_*: what the Mats of the Envelope's Shapes read */
    uint32_t r10_num, r10_tri, r10_vtx;
    /* the names diagnostics use, made when the kind or part changes (not
     * per vertex): "WeightedParts in Envelope 0", "WeightedPart 3" */
    char what[64], owner[64];
    int what_set, owner_set;
    uint32_t what_kind, owner_kind, owner_index;
} env_ctx;

static void groups_init(part_groups *g)
{
    niffi_glen_init(&g->vtx, NIFF_E_REF_VTX_GROUP);
    niffi_glen_init(&g->vtx_nv, NIFF_E_REF_VTX_NV_GROUP);
    niffi_glen_init(&g->tri_nv, NIFF_E_REF_TRI_NV_GROUP);
    niffi_glen_init(&g->vtx_color, NIFF_E_REF_VTX_COLOR_GROUP);
    niffi_glen_init(&g->tri_color, NIFF_E_REF_TRI_COLOR_GROUP);
    niffi_glen_init(&g->st, NIFF_E_REF_ST_GROUP);
    niffi_glen_init(&g->weight, NIFF_E_REF_WEIGHT_GROUP);
    g->used = 0;
}

static const char *kind_word(uint32_t kind)
{
    return kind == NIFF_TAG_FULL_WEIGHTED_PART ? "FullWeightedPart"
           : kind == NIFF_TAG_WEIGHTED_PART    ? "WeightedPart"
                                               : "MorphPart";
}

/* ---- alignment (the rules: rules/envelope.c) --------------------------------------- */

/* "VtxGroup 3 has 8 vertices" / "0xffffffff (no VtxNvGroup)" */
static const char *group_words(char *buf, size_t size, niff_code list, uint32_t group, uint32_t len)
{
    if (group == NIFF_NONE)
        snprintf(buf, size, "0xffffffff (no %s)", niffi_group_kind(list));
    else
        snprintf(buf, size, "%s %u has %u %s", niffi_group_kind(list), group, len,
                 niffi_group_unit(list));
    return buf;
}

static void misaligned(env_ctx *x, const niffi_at *at, const niffi_misalign *m, int morph)
{
    char got[96], want[96];
    const char *what = morph ? "table entry" : "slot";
    group_words(got, sizeof got, m->list, m->group, m->len);
    if (m->code == NIFF_E_WP_VTX_COLOR_ONE) {
        niffi_check_field(
            x->c, m->code, at, m->member, m->name, m->slot,
            "%s is empty while slot %u's has %u colours; the spec wants them aligned, some real "
            "files fill only one (R11: colours come from the filled group)",
            m->group == NIFF_NONE
                ? "0xffffffff (no VtxColorGroup)"
                : (snprintf(want, sizeof want, "VtxColorGroup %u", m->group), want),
            m->ref_slot, m->ref_len);
        return;
    }
    if (m->ref_group == NIFF_NONE)
        snprintf(want, sizeof want, "is 0xffffffff (none)");
    else
        snprintf(want, sizeof want, "has %u", m->ref_len);
    niffi_check_field(x->c, m->code, at, m->member, m->name, m->slot,
                      "%s, but %s %u's %s (%s must be index-aligned)", got, what, m->ref_slot, want,
                      morph ? "the table entries" : "per-node groups");
}

static void part_align(env_ctx *x, const niffi_at *at, const niffi_align_view *v)
{
    niffi_misalign m;
    for (int r = 0; r < NIFFI_ALIGN_RULE_NUM; r++)
        if (!niffi_align_check(x->c->f, v, (niffi_align_rule)r, &m))
            misaligned(x, at, &m, v->morph);
}

static void weighted_part_align(env_ctx *x, const niffi_at *at, const niff_weighted_part *p)
{
    niffi_align_view v = niffi_align_view_weighted(p);
    part_align(x, at, &v);
}

static void morph_part_check(env_ctx *x, const niffi_at *at, const niff_morph_part *p)
{
    if (!niffi_table_num_ok(p->table_num))
        niffi_check_field(x->c, NIFF_E_TABLE_NUM, at, NIFFI_F(niff_morph_part, table_num),
                          NIFF_NONE, "%u; must be 9, 17, 33 or 65", p->table_num);
    niffi_align_view v = niffi_align_view_morph(p);
    part_align(x, at, &v);
}

/* ---- the groups of each part ---------------------------------------------------- */

static void collect(env_ctx *x)
{
    const niff_file *f = x->c->f;
    const niff_envelope *e = x->e;
    for (uint32_t k = 0; k < e->full_weighted_part_num; k++) {
        const niff_full_weighted_part *p = &e->full_weighted_part[k];
        part_groups *g = &x->fwp[k];
        groups_init(g);
        niffi_glen_add(f, &g->vtx, p->full_weighted_vtx_group_index);
        niffi_glen_add(f, &g->vtx_nv, p->full_weighted_vtx_nv_group_index);
        niffi_glen_add(f, &g->tri_nv, p->full_weighted_tri_nv_group_index);
        niffi_glen_add(f, &g->vtx_color, p->full_weighted_vtx_color_group_index);
        niffi_glen_add(f, &g->tri_color, p->full_weighted_tri_color_group_index);
        niffi_glen_add(f, &g->st, p->full_weighted_st_group_index);
    }
    for (uint32_t k = 0; k < e->weighted_part_num; k++) {
        const niff_weighted_part *p = &e->weighted_part[k];
        part_groups *g = &x->wp[k];
        groups_init(g);
        for (uint32_t s = 0; s < p->affected_node_num + p->external_affected_obj_num; s++) {
            niffi_glen_add(f, &g->vtx, p->weight_vtx_group_index[s]);
            niffi_glen_add(f, &g->vtx_nv, p->weight_vtx_nv_group_index[s]);
            niffi_glen_add(f, &g->tri_nv, p->weight_tri_nv_group_index[s]);
            niffi_glen_add(f, &g->vtx_color, p->weight_vtx_color_group_index[s]);
            niffi_glen_add(f, &g->tri_color, p->weight_tri_color_group_index[s]);
            niffi_glen_add(f, &g->weight, p->weight_group_index[s]);
        }
        niffi_glen_add(f, &g->st, p->weight_st_group_index);
    }
    for (uint32_t k = 0; k < e->morph_part_num; k++) {
        const niff_morph_part *p = &e->morph_part[k];
        part_groups *g = &x->mp[k];
        groups_init(g);
        for (uint32_t t = 0; t < p->table_num; t++) {
            niffi_glen_add(f, &g->vtx, p->morph_vtx_group_index[t]);
            niffi_glen_add(f, &g->vtx_nv, p->morph_vtx_nv_group_index[t]);
            niffi_glen_add(f, &g->tri_nv, p->morph_tri_nv_group_index[t]);
            niffi_glen_add(f, &g->vtx_color, p->morph_vtx_color_group_index[t]);
            niffi_glen_add(f, &g->tri_color, p->morph_tri_color_group_index[t]);
        }
        niffi_glen_add(f, &g->st, p->morph_st_group_index);
    }
}

static const uint32_t part_kinds[] = {NIFF_TAG_FULL_WEIGHTED_PART, NIFF_TAG_WEIGHTED_PART,
                                      NIFF_TAG_MORPH_PART};

/* The part a kind + index names, or NULL (reported). */
static part_groups *part_ref(env_ctx *x, const niffi_at *at, size_t km, const char *kn,
                             uint32_t kind, size_t im, const char *in, uint32_t index)
{
    if (!niffi_check_kind(x->c, at, km, kn, NIFF_NONE, kind, part_kinds, 3)) return NULL;
    const niff_envelope *e = x->e;
    uint32_t n = kind == NIFF_TAG_FULL_WEIGHTED_PART ? e->full_weighted_part_num
                 : kind == NIFF_TAG_WEIGHTED_PART    ? e->weighted_part_num
                                                     : e->morph_part_num;
    if (!x->what_set || x->what_kind != kind) {
        snprintf(x->what, sizeof x->what, "%ss in Envelope %u", kind_word(kind), x->index);
        x->what_set = 1, x->what_kind = kind;
    }
    if (!niffi_check_ref_n(x->c, at, im, in, NIFF_NONE, index, NIFF_E_REF_ENVELOPE_PART, n, x->what,
                           0))
        return NULL;
    part_groups *g = kind == NIFF_TAG_FULL_WEIGHTED_PART ? &x->fwp[index]
                     : kind == NIFF_TAG_WEIGHTED_PART    ? &x->wp[index]
                                                         : &x->mp[index];
    g->used = 1;
    return g;
}

/* ---- triangles --------------------------------------------------------------------- */

#define VTX_F(m) NIFFI_F(niff_envelope_vtx, m)
#define TRI_F(m) NIFFI_F(niff_envelope_tri, m)

/* One EnvelopeVtx; returns its part's groups when it lies in a WeightedPart. */
static const part_groups *env_vtx(env_ctx *x, const niffi_at *va, const niff_envelope_vtx *v,
                                  uint32_t t, uint32_t j)
{
    char b[16];
    part_groups *g = part_ref(x, va, VTX_F(kind_of_envelope_part), v->kind_of_envelope_part,
                              VTX_F(envelope_part_index), v->envelope_part_index);
    if (!g) return NULL;
    int wp = v->kind_of_envelope_part == NIFF_TAG_WEIGHTED_PART;
    /* per-node groups (and table entries) are aligned, or an alignment error
     * says so: an index any of them holds is not reported again */
    int multi = v->kind_of_envelope_part != NIFF_TAG_FULL_WEIGHTED_PART;
    if (!x->owner_set || x->owner_kind != v->kind_of_envelope_part ||
        x->owner_index != v->envelope_part_index) {
        snprintf(x->owner, sizeof x->owner, "%s %u", kind_word(v->kind_of_envelope_part),
                 v->envelope_part_index);
        x->owner_set = 1, x->owner_kind = v->kind_of_envelope_part;
        x->owner_index = v->envelope_part_index;
    }
    const char *owner = x->owner;
    /* colours and ST no Mat of the Envelope reads: W0453 / W0456 */
    niff_code st = niffi_index_code(x->reads, NIFFI_READS_ST, NIFF_E_ENV_VTX_INDEX);
    niff_code color = niffi_index_code(x->reads, NIFFI_READS_VTX_COLOR, NIFF_E_ENV_VTX_INDEX);
#define IN(code, m, gl, use_max) \
    niffi_check_in_group(x->c, code, va, VTX_F(m), NIFF_NONE, v->m, &g->gl, use_max, owner)
    IN(NIFF_E_ENV_VTX_INDEX, vtx_index, vtx, multi);
    IN(st, st_index, st, multi);
    IN(NIFF_E_ENV_VTX_INDEX, vtx_nv_index, vtx_nv, multi);
    IN(color, vtx_color_index, vtx_color, multi); /* R11: the filled group */
#undef IN
    if (v->vtx_nv_index != v->vtx_index && x->r10_num++ == 0) x->r10_tri = t, x->r10_vtx = j;
    if (!wp) {
        /* nothing reads the weight of a rigid or morph vertex: a warning */
        if (v->weight_index != NIFF_NONE)
            niffi_check_field(x->c, NIFF_E_WEIGHT_INDEX_UNUSED, va, VTX_F(weight_index), NIFF_NONE,
                              "%s, but the vertex is in %s, not a WeightedPart: must be "
                              "0xffffffff",
                              niffi_check_value(v->weight_index, b), owner);
        return NULL;
    }
    if (v->weight_index == NIFF_NONE)
        niffi_check_field(x->c, NIFF_E_WEIGHT_INDEX, va, VTX_F(weight_index), NIFF_NONE,
                          "0xffffffff, but the vertex is in %s: needs its index in the "
                          "WeightGroups",
                          owner);
    else if (g->weight.state == NIFFI_GLEN_OK && v->weight_index >= g->weight.max)
        niffi_check_field(x->c, NIFF_E_WEIGHT_INDEX, va, VTX_F(weight_index), NIFF_NONE,
                          "%s outside the WeightGroups of %s (%u weights)",
                          niffi_check_value(v->weight_index, b), owner, g->weight.max);
    return g;
}

static void env_tri(env_ctx *x, uint32_t t)
{
    const niff_envelope_tri *r = &x->e->envelope_tri[t];
    niffi_at ta;
    niffi_at_set(&ta, &niffi_t_envelope_tri, r, &x->at, "envelope_tri", t);
    char owner[64], b[16];
    part_groups *og = part_ref(x, &ta, TRI_F(kind_of_envelope_for_tri), r->kind_of_envelope_for_tri,
                               TRI_F(envelope_part_index_for_tri), r->envelope_part_index_for_tri);
    if (og) {
        snprintf(owner, sizeof owner, "%s %u", kind_word(r->kind_of_envelope_for_tri),
                 r->envelope_part_index_for_tri);
        int multi = r->kind_of_envelope_for_tri != NIFF_TAG_FULL_WEIGHTED_PART;
        niffi_check_in_group(x->c, NIFF_E_ENV_TRI_INDEX, &ta, TRI_F(tri_nv_index), NIFF_NONE,
                             r->tri_nv_index, &og->tri_nv, multi, owner);
        niffi_check_in_group(
            x->c, niffi_index_code(x->reads, NIFFI_READS_TRI_COLOR, NIFF_E_ENV_TRI_INDEX), &ta,
            TRI_F(tri_color_index), NIFF_NONE, r->tri_color_index, &og->tri_color, multi, owner);
    }
    const part_groups *wp[3];
    unsigned char usable[3];
    for (uint32_t j = 0; j < 3; j++) {
        niffi_at va;
        uint32_t at = 0;
        niffi_field_offset(x->c->f, &niffi_t_envelope_tri, r,
                           offsetof(niff_envelope_tri, envelope_vtx), j, &at);
        niffi_at_set_record(&va, at, &ta, "envelope_vtx", j);
        wp[j] = env_vtx(x, &va, &r->envelope_vtx[j], t, j); /* a WeightedPart's groups */
        usable[j] = wp[j] != NULL;
    }
    int corner = niffi_weight_tri_corner(r, usable);
    const part_groups *last_wp = corner >= 0 ? wp[corner] : NULL;
    uint32_t last_j = corner >= 0 ? (uint32_t)corner : 0;

    /* weight_index_tri (§4.5, R8): that of the last WeightedPart vertex;
     * 0xffffffff in a triangle a FullWeightedPart owns (it "is not a
     * WeightedPart", and real files always write 0xffffffff there). Where no
     * WeightedPart takes it, a value is ignored by readers: a warning */
    uint32_t w = r->weight_index_tri;
    int owner_wp = og && r->kind_of_envelope_for_tri == NIFF_TAG_WEIGHTED_PART;
    if (og && r->kind_of_envelope_for_tri == NIFF_TAG_FULL_WEIGHTED_PART) {
        if (w != NIFF_NONE)
            niffi_check_field(x->c, NIFF_E_WEIGHT_INDEX_UNUSED, &ta, TRI_F(weight_index_tri),
                              NIFF_NONE, "%s, but %s owns the triangle: must be 0xffffffff",
                              niffi_check_value(w, b), owner);
        return;
    }
    if (last_wp) {
        uint32_t p = r->envelope_vtx[last_j].envelope_part_index;
        if (w == NIFF_NONE)
            niffi_check_field(x->c, NIFF_E_WEIGHT_INDEX_TRI, &ta, TRI_F(weight_index_tri),
                              NIFF_NONE,
                              "0xffffffff, but envelope_vtx[%u] is in WeightedPart %u: needs an "
                              "index in its WeightGroups",
                              last_j, p);
        else if (last_wp->weight.state == NIFFI_GLEN_OK && w >= last_wp->weight.max &&
                 !(owner_wp && og->weight.state == NIFFI_GLEN_OK && w < og->weight.max))
            niffi_check_field(x->c, NIFF_E_WEIGHT_INDEX_TRI, &ta, TRI_F(weight_index_tri),
                              NIFF_NONE,
                              "%s outside the WeightGroups of WeightedPart %u (%u weights)",
                              niffi_check_value(w, b), p, last_wp->weight.max);
    } else if (owner_wp) {
        /* no vertex to take the index from: 0xffffffff, as real files write;
         * an index into the owner's WeightGroups is what the English page
         * suggests ("when this triangle is a WeightedPart"), also accepted */
        if (w != NIFF_NONE && og->weight.state == NIFFI_GLEN_OK && w >= og->weight.max)
            niffi_check_field(x->c, NIFF_E_WEIGHT_INDEX_TRI, &ta, TRI_F(weight_index_tri),
                              NIFF_NONE, "%s outside the WeightGroups of %s (%u weights)",
                              niffi_check_value(w, b), owner, og->weight.max);
    } else if (w != NIFF_NONE) {
        niffi_check_field(x->c, NIFF_E_WEIGHT_INDEX_UNUSED, &ta, TRI_F(weight_index_tri), NIFF_NONE,
                          "%s, but no vertex of the triangle is in a WeightedPart: must be "
                          "0xffffffff",
                          niffi_check_value(w, b));
    }
}

/* ---- one Envelope ------------------------------------------------------------------ */

static void unreferenced(env_ctx *x, const part_groups *g, uint32_t n, const void *parts,
                         size_t stride, const char *member, const char *word)
{
    for (uint32_t k = 0; k < n; k++) {
        if (g[k].used) continue;
        uint32_t off = *(const uint32_t *)((const uint8_t *)parts + k * stride); /* .offset */
        char path[NIFF_PATH_MAX];
        niffi_at_path(&x->at, member, k, path, sizeof path);
        niffi_check_add(x->c, NIFF_E_UNREFERENCED_NODE, 1, off, path,
                        "no EnvelopeTri of the Envelope names this %s", word);
    }
}

static void unreferenced_parts(env_ctx *x)
{
    const niff_envelope *e = x->e;
    unreferenced(x, x->fwp, e->full_weighted_part_num, e->full_weighted_part,
                 sizeof *e->full_weighted_part, "full_weighted_part", "FullWeightedPart");
    unreferenced(x, x->wp, e->weighted_part_num, e->weighted_part, sizeof *e->weighted_part,
                 "weighted_part", "WeightedPart");
    unreferenced(x, x->mp, e->morph_part_num, e->morph_part, sizeof *e->morph_part, "morph_part",
                 "MorphPart");
}

static void envelope(niffi_check *c, uint32_t i, unsigned reads)
{
    const niff_envelope *e = &c->f->envelope_list.envelope[i];
    env_ctx x = {0};
    x.c = c;
    x.reads = reads;
    x.e = e;
    x.index = i;
    niffi_at_set(&x.at, &niffi_t_envelope, e, NULL, "EnvelopeList.envelope", i);
    if (e->envelope_type != 0)
        niffi_check_field(c, NIFF_E_ENVELOPE_TYPE, &x.at, NIFFI_F(niff_envelope, envelope_type),
                          NIFF_NONE, "0x%x; must be 0", e->envelope_type);
    size_t n = (size_t)e->full_weighted_part_num + e->weighted_part_num + e->morph_part_num;
    part_groups *all = n ? niffi_calloc(c->alloc, n, sizeof *all) : NULL;
    if (n && !all) {
        c->oom = 1;
        return;
    }
    x.fwp = all;
    x.wp = all ? all + e->full_weighted_part_num : NULL;
    x.mp = x.wp ? x.wp + e->weighted_part_num : NULL;
    collect(&x);

    niffi_at pa;
    for (uint32_t k = 0; k < e->weighted_part_num; k++) {
        niffi_at_set(&pa, &niffi_t_weighted_part, &e->weighted_part[k], &x.at, "weighted_part", k);
        weighted_part_align(&x, &pa, &e->weighted_part[k]);
    }
    for (uint32_t k = 0; k < e->morph_part_num; k++) {
        niffi_at_set(&pa, &niffi_t_morph_part, &e->morph_part[k], &x.at, "morph_part", k);
        morph_part_check(&x, &pa, &e->morph_part[k]);
    }
    for (uint32_t t = 0; t < e->envelope_tri_num; t++) env_tri(&x, t);

    if (x.r10_num) {
        const niff_envelope_tri *r = &e->envelope_tri[x.r10_tri];
        const niff_envelope_vtx *v = &r->envelope_vtx[x.r10_vtx];
        uint32_t at = 0;
        niffi_field_offset(c->f, &niffi_t_envelope_tri, r,
                           offsetof(niff_envelope_tri, envelope_vtx), x.r10_vtx, &at);
        niffi_at va;
        niffi_at_set_record(&va, at, &x.at, "envelope_tri", x.r10_tri);
        niffi_path_push(&va.path, "envelope_vtx", x.r10_vtx);
        niffi_check_field(c, NIFF_E_VTX_NV_INDEX, &va, VTX_F(vtx_nv_index), NIFF_NONE,
                          "%u differs from vtx_index %u (%u EnvelopeVtx of this Envelope differ); "
                          "the spec wants them equal, some real files index normals separately "
                          "(R10)",
                          v->vtx_nv_index, v->vtx_index, x.r10_num);
    }
    unreferenced_parts(&x);
    niffi_free(c->alloc, all);
}

void niffi_check_envelope(niffi_check *c)
{
    if (!c->niff2) return;
    uint32_t n = c->f->envelope_list.envelope_num;
    unsigned char *reads = niffi_geometry_reads(c, NIFF_TAG_ENVELOPE, n);
    for (uint32_t i = 0; i < n; i++) envelope(c, i, reads ? reads[i] : NIFFI_READS_ANY);
    niffi_free(c->alloc, reads);
}
