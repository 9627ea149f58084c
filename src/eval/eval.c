/* Envelope evaluation (include/niff/eval.h, docs/eval.md): compile one
 * Envelope into flat structure-of-arrays buffers once, then deform it per
 * call with the kernels of skin.h.
 *
 * Compile checks every index and alignment rule the evaluation relies on
 * and copies the data, so the per-call path (niff_envelope_evaluate) reads
 * only its own buffers and the caller's matrices: no checks, no allocation.
 * Every float array (compiled and output) starts at a multiple of
 * ARRAY_ALIGN floats, so with a 64-byte aligned buffer the kernels see
 * 64-byte aligned arrays. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "niff/eval.h"

#include "eval/mat.h"
#include "eval/skin.h"
#include "format/schema.h"
#include "rules/rules.h"
#include "util/alloc.h"
#include "util/arena.h"
#include "util/error.h"

#define ARRAY_ALIGN 16u /* floats: 64 bytes */

/* A FullWeightedPart: n positions and nn normals, in the node's space. */
typedef struct fw_part {
    uint32_t node, n, nn;
    const float *px, *py, *pz, *nx, *ny, *nz;
} fw_part;

/* A WeightedPart: one kernel part for positions (with normals when the
 * per-node VtxNvGroups are as long as the VtxGroups), or, when they are
 * not, a second kernel part over the normals alone (positions = normals,
 * evaluated with the normal matrices, renormalised afterwards). */
typedef struct w_part {
    const uint32_t *node;
    uint32_t node_num, nn;
    niffi_skin_weighted_part pos;
    niffi_skin_weighted_part nrm; /* unused unless the normals need their own pass */
    int kernel_normals;           /* pos carries the normals */
} w_part;

/* A MorphPart: per table entry the positions (and normals when nn == n) as
 * SoA; nrm[] holds the normals as positions when nn != n. */
typedef struct m_part {
    uint32_t node0, node1, n, nn, table_num;
    niffi_skin_soa *tab;
    niffi_skin_soa *nrm; /* NULL unless nn != n */
} m_part;

struct niffi_compiled_envelope {
    niffi_arena *arena;
    fw_part *fw;
    w_part *w;
    m_part *m;
    niff_eval_part *part;
    uint32_t max_nodes; /* the largest WeightedPart: matrices of working space */
    size_t scratch;     /* output offset of the working space */
    int morph_interior, morph_nearest;
};

/* ------------------------------------------------------------ compile state */

typedef struct compile_ctx {
    const niff_file *f;
    const niff_envelope *env;
    uint32_t env_index;
    struct niffi_compiled_envelope *in;
    const niff_eval_opts *opts; /* resolved: never NULL */
    niff_error *err;
    int failed;
    float *buf;      /* compiled buffer (aligned) being filled */
    size_t used;     /* floats of it handed out */
    size_t out_used; /* output layout assigned so far */
    /* the part being checked, for the paths and offsets of its errors */
    const niffi_type *part_type;
    const void *part;
    const char *part_name; /* "weighted_part" */
    uint32_t part_index;
} compile_ctx;

static void fail(compile_ctx *c, niff_code code, int has_offset, uint32_t offset, const char *path,
                 const char *fmt, va_list ap)
{
    char msg[NIFF_MESSAGE_MAX];
    if (c->failed) return;
    c->failed = 1;
    vsnprintf(msg, sizeof msg, fmt, ap);
    niffi_error_set(c->err, code, has_offset, offset, path, "%s", msg);
}

/* An error without a field (out of memory, no such envelope). */
static void fail_at(compile_ctx *c, niff_code code, const char *path, const char *fmt, ...)
    NIFFI_PRINTF(4, 5);
static void fail_at(compile_ctx *c, niff_code code, const char *path, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fail(c, code, 0, 0, path, fmt, ap);
    va_end(ap);
}

static void set_part(compile_ctx *c, const niffi_type *type, const void *part, const char *name,
                     uint32_t index)
{
    c->part_type = type;
    c->part = part;
    c->part_name = name;
    c->part_index = index;
}

/* An error on field `field` (entry j, or NIFF_NONE for a scalar) of the part
 * being checked: "EnvelopeList.envelope[E].<part>[P].<field>[J]", at the
 * field's own offset in the file (the schema knows it) when the model was
 * read from one; a built model has no offsets. */
static void fail_field(compile_ctx *c, niff_code code, size_t member, const char *field, uint32_t j,
                       const char *fmt, ...) NIFFI_PRINTF(6, 7);
static void fail_field(compile_ctx *c, niff_code code, size_t member, const char *field, uint32_t j,
                       const char *fmt, ...)
{
    char path[NIFF_PATH_MAX];
    uint32_t off = 0;
    int has = c->f->file_header.file_size != 0 &&
              niffi_field_offset(c->f, c->part_type, c->part, member, j == NIFF_NONE ? 0 : j, &off);
    if (j == NIFF_NONE)
        snprintf(path, sizeof path, "EnvelopeList.envelope[%u].%s[%u].%s", (unsigned)c->env_index,
                 c->part_name, (unsigned)c->part_index, field);
    else
        snprintf(path, sizeof path, "EnvelopeList.envelope[%u].%s[%u].%s[%u]",
                 (unsigned)c->env_index, c->part_name, (unsigned)c->part_index, field, (unsigned)j);
    va_list ap;
    va_start(ap, fmt);
    fail(c, code, has, off, path, fmt, ap);
    va_end(ap);
}

/* A field of the part's struct: its offsetof and spec name. */
#define FIELD_(st, m) offsetof(st, m), #m

static size_t round_up(size_t n)
{
    return (n + (ARRAY_ALIGN - 1u)) & ~(size_t)(ARRAY_ALIGN - 1u);
}

/* Adds an array of `floats` floats to a size count; 0 on overflow. */
static int add_size(size_t *total, size_t floats)
{
    size_t r = round_up(floats);
    if (r < floats || *total > SIZE_MAX / 8u - r) return 0;
    *total += r;
    return 1;
}

/* ------------------------------------------------------------ group lookups */

/* A node id from a kind / index pair, or fail (on the index field). */
static uint32_t node_ref(compile_ctx *c, uint32_t kind, uint32_t index, size_t member,
                         const char *field, uint32_t j)
{
    static const niff_code ref_code[4] = {NIFF_E_REF_OBJ, NIFF_E_REF_CHAIN_ROOT, NIFF_E_REF_JOINT,
                                          NIFF_E_REF_EFFECTOR};
    static const uint32_t kinds[4] = {NIFF_TAG_OBJ_LIST, NIFF_TAG_CHAIN_ROOT_LIST,
                                      NIFF_TAG_JOINT_LIST, NIFF_TAG_EFFECTOR_LIST};
    uint32_t id = niff_node_id(c->f, kind, index);
    if (id != NIFF_NONE) return id;
    if (kind == NIFF_NONE) {
        fail_field(c, NIFF_E_EXTERNAL, member, field, j,
                   "external node (kind 0xffffffff): the evaluator does not resolve external "
                   "references");
        return NIFF_NONE;
    }
    for (int k = 0; k < 4; k++)
        if (kind == kinds[k]) {
            fail_field(c, ref_code[k], member, field, j, "node index %u out of range",
                       (unsigned)index);
            return NIFF_NONE;
        }
    fail_field(c, NIFF_E_KIND, member, field, j, "kind 0x%08x is not a node list", (unsigned)kind);
    return NIFF_NONE;
}

/* VtxGroup `index`; NULL for NIFF_NONE (no vertices) or on failure. */
static const niff_vtx_group *vtx_group(compile_ctx *c, uint32_t index, size_t member,
                                       const char *field, uint32_t j)
{
    if (index == NIFF_NONE) return NULL;
    if (index >= c->f->vtx_list.vtx_group_num) {
        fail_field(c, NIFF_E_REF_VTX_GROUP, member, field, j, "VtxGroup %u out of range",
                   (unsigned)index);
        return NULL;
    }
    return &c->f->vtx_list.vtx_group[index];
}

/* VtxNvGroup `index`; NULL for NIFF_NONE (no normals) or on failure. */
static const niff_vtx_nv_group *nv_group(compile_ctx *c, uint32_t index, size_t member,
                                         const char *field, uint32_t j)
{
    if (index == NIFF_NONE) return NULL;
    if (index >= c->f->vector_list.vtx_nv_group_num) {
        fail_field(c, NIFF_E_REF_VTX_NV_GROUP, member, field, j, "VtxNvGroup %u out of range",
                   (unsigned)index);
        return NULL;
    }
    return &c->f->vector_list.vtx_nv_group[index];
}

/* The alignment rule of rules/envelope.c the evaluation relies on, as an
 * error on the offending field. */
static int aligned(compile_ctx *c, const niffi_align_view *v, niffi_align_rule rule)
{
    niffi_misalign m;
    if (niffi_align_check(c->f, v, rule, &m)) return 1;
    fail_field(c, m.code, m.member, m.name, m.slot,
               "%s %u has %u %s, %s %u's %u (the %s must be index-aligned)",
               niffi_group_kind(m.list), (unsigned)m.group, (unsigned)m.len,
               niffi_group_unit(m.list), v->morph ? "table entry" : "slot", (unsigned)m.ref_slot,
               (unsigned)m.ref_len, v->morph ? "table entries" : "per-node groups");
    return 0;
}

static uint32_t vtx_num_of(const niff_vtx_group *g)
{
    return g ? g->vtx_num : 0;
}
static uint32_t nv_num_of(const niff_vtx_nv_group *g)
{
    return g ? g->vtx_nv_num : 0;
}

/* ----------------------------------------------------------- float buffers */

/* The next `floats` floats of the compiled buffer (aligned); pass 1 counted
 * exactly these requests. */
static float *take(compile_ctx *c, size_t floats)
{
    float *p = c->buf + c->used;
    c->used += round_up(floats);
    return p;
}

static void copy_vtx_soa(compile_ctx *c, const niff_vtx_group *g, uint32_t n, const float **x,
                         const float **y, const float **z)
{
    float *px = take(c, n), *py = take(c, n), *pz = take(c, n);
    for (uint32_t i = 0; i < n; i++) {
        px[i] = g->vtx[i].x_coordinate;
        py[i] = g->vtx[i].y_coordinate;
        pz[i] = g->vtx[i].z_coordinate;
    }
    *x = px, *y = py, *z = pz;
}

static void copy_nv_soa(compile_ctx *c, const niff_vtx_nv_group *g, uint32_t n, const float **x,
                        const float **y, const float **z)
{
    float *px = take(c, n), *py = take(c, n), *pz = take(c, n);
    for (uint32_t i = 0; i < n; i++) {
        px[i] = g->vtx_nv[i].x_vector;
        py[i] = g->vtx_nv[i].y_vector;
        pz[i] = g->vtx_nv[i].z_vector;
    }
    *x = px, *y = py, *z = pz;
}

/* Output arrays of one part. */
static void layout_part(compile_ctx *c, niff_eval_part *p)
{
    p->x = c->out_used, c->out_used += round_up(p->vtx_num);
    p->y = c->out_used, c->out_used += round_up(p->vtx_num);
    p->z = c->out_used, c->out_used += round_up(p->vtx_num);
    p->nx = c->out_used, c->out_used += round_up(p->nv_num);
    p->ny = c->out_used, c->out_used += round_up(p->nv_num);
    p->nz = c->out_used, c->out_used += round_up(p->nv_num);
    if (p->kind == NIFF_TAG_MORPH_PART) p->angle = c->out_used, c->out_used += ARRAY_ALIGN;
}

static int add_xyz(size_t *floats, uint32_t n)
{
    return add_size(floats, n) && add_size(floats, n) && add_size(floats, n);
}

/* ------------------------------------------------------ FullWeightedPart */

static void check_fw(compile_ctx *c, uint32_t k, size_t *floats, niff_eval_part *ep,
                     uint32_t *node_store)
{
    const niff_full_weighted_part *p = &c->env->full_weighted_part[k];
    const niff_vtx_group *vg;
    const niff_vtx_nv_group *ng;
    set_part(c, &niffi_t_full_weighted_part, p, "full_weighted_part", k);
    uint32_t node = node_ref(c, p->kind_of_transform_node_full, p->transform_node_index_full,
                             FIELD_(niff_full_weighted_part, transform_node_index_full), NIFF_NONE);
    vg = vtx_group(c, p->full_weighted_vtx_group_index,
                   FIELD_(niff_full_weighted_part, full_weighted_vtx_group_index), NIFF_NONE);
    ng = nv_group(c, p->full_weighted_vtx_nv_group_index,
                  FIELD_(niff_full_weighted_part, full_weighted_vtx_nv_group_index), NIFF_NONE);
    if (c->failed) return;
    *node_store = node;
    ep->kind = NIFF_TAG_FULL_WEIGHTED_PART;
    ep->index = k;
    ep->name_index = p->full_weighted_part_name_index;
    ep->vtx_num = vtx_num_of(vg);
    ep->nv_num = nv_num_of(ng);
    ep->node_num = 1;
    if (!add_xyz(floats, ep->vtx_num) || !add_xyz(floats, ep->nv_num))
        fail_field(c, NIFF_E_LIMIT_ALLOC,
                   FIELD_(niff_full_weighted_part, full_weighted_vtx_group_index), NIFF_NONE,
                   "part too large");
}

static void fill_fw(compile_ctx *c, uint32_t k, const niff_eval_part *ep)
{
    const niff_full_weighted_part *p = &c->env->full_weighted_part[k];
    fw_part *d = &c->in->fw[k];
    d->node = ep->node[0];
    d->n = ep->vtx_num;
    d->nn = ep->nv_num;
    if (d->n)
        copy_vtx_soa(c, &c->f->vtx_list.vtx_group[p->full_weighted_vtx_group_index], d->n, &d->px,
                     &d->py, &d->pz);
    if (d->nn)
        copy_nv_soa(c, &c->f->vector_list.vtx_nv_group[p->full_weighted_vtx_nv_group_index], d->nn,
                    &d->nx, &d->ny, &d->nz);
}

/* ------------------------------------------------------------ WeightedPart */

static void check_w(compile_ctx *c, uint32_t k, size_t *floats, niff_eval_part *ep,
                    uint32_t *node_store)
{
    const niff_weighted_part *p = &c->env->weighted_part[k];
    const niff_file *f = c->f;
    uint32_t n, nn, j;
    size_t need;
    set_part(c, &niffi_t_weighted_part, p, "weighted_part", k);
    if (p->external_affected_obj_num != 0) {
        fail_field(c, NIFF_E_EXTERNAL, FIELD_(niff_weighted_part, external_affected_obj_num),
                   NIFF_NONE,
                   "%u external affected Objs: the evaluator does not resolve external references",
                   (unsigned)p->external_affected_obj_num);
        return;
    }
    for (j = 0; j < p->affected_node_num && !c->failed; j++) {
        node_store[j] = node_ref(c, p->kind_of_affected_node[j], p->affected_node_index[j],
                                 FIELD_(niff_weighted_part, affected_node_index), j);
        vtx_group(c, p->weight_vtx_group_index[j],
                  FIELD_(niff_weighted_part, weight_vtx_group_index), j);
        nv_group(c, p->weight_vtx_nv_group_index[j],
                 FIELD_(niff_weighted_part, weight_vtx_nv_group_index), j);
    }
    if (c->failed) return;
    /* vertex i is entry i of every node's VtxGroup, VtxNvGroup and WeightGroup */
    niffi_align_view v = niffi_align_view_weighted(p);
    if (!aligned(c, &v, NIFFI_ALIGN_VTX) || !aligned(c, &v, NIFFI_ALIGN_VTX_NV)) return;
    n = p->affected_node_num
            ? niffi_group_len(f, NIFF_E_REF_VTX_GROUP, p->weight_vtx_group_index[0])
            : 0;
    nn = p->affected_node_num
             ? niffi_group_len(f, NIFF_E_REF_VTX_NV_GROUP, p->weight_vtx_nv_group_index[0])
             : 0;
    for (j = 0; j < p->affected_node_num && n > 0; j++)
        if (p->weight_group_index[j] >= f->weight_list.weight_group_num) {
            fail_field(c, NIFF_E_REF_WEIGHT_GROUP, FIELD_(niff_weighted_part, weight_group_index),
                       j, "WeightGroup %u out of range", (unsigned)p->weight_group_index[j]);
            return;
        }
    ep->kind = NIFF_TAG_WEIGHTED_PART;
    ep->index = k;
    ep->name_index = p->weighted_part_name_index;
    ep->vtx_num = n;
    ep->nv_num = nn;
    ep->node_num = p->affected_node_num;
    if (p->affected_node_num > c->in->max_nodes) c->in->max_nodes = p->affected_node_num;
    /* one kernel part with normals when they align with the vertices, else two */
    if (!niffi_skin_weighted_size(p->affected_node_num, n, nn == n && nn > 0, &need) ||
        !add_size(floats, need))
        goto too_large;
    if (nn != n && nn > 0 &&
        (!niffi_skin_weighted_size(p->affected_node_num, nn, 0, &need) || !add_size(floats, need)))
        goto too_large;
    return;
too_large:
    fail_field(c, NIFF_E_LIMIT_ALLOC, FIELD_(niff_weighted_part, weight_vtx_group_index), NIFF_NONE,
               "part too large");
}

/* Which vertex's weights normal `nv` of WeightedPart k takes when the
 * normals are not index-aligned with the vertices (R10): the vertex of the
 * first EnvelopeTri corner in this part that uses the normal, else vertex
 * nv itself, else none (NIFF_NONE: the normal comes out 0 0 0). */
static uint32_t normal_owner(const compile_ctx *c, uint32_t k, uint32_t nv, uint32_t n)
{
    const niff_envelope *e = c->env;
    for (uint32_t t = 0; t < e->envelope_tri_num; t++)
        for (int v = 0; v < 3; v++) {
            const niff_envelope_vtx *x = &e->envelope_tri[t].envelope_vtx[v];
            if (x->kind_of_envelope_part == NIFF_TAG_WEIGHTED_PART && x->envelope_part_index == k &&
                x->vtx_nv_index == nv && x->vtx_index < n)
                return x->vtx_index;
        }
    return nv < n ? nv : NIFF_NONE;
}

/* Plain per-node inputs for niffi_skin_weighted_build, in malloc'd scratch
 * (compile time only). */
typedef struct w_inputs {
    float **pos, **nrm, **weight;
    float *block;
} w_inputs;

static int w_inputs_alloc(w_inputs *in, const niff_allocator *a, uint32_t node_num, uint32_t count,
                          int with_nrm)
{
    size_t per = (size_t)count * 3u, rec = per * (with_nrm ? 2u : 1u) + count, total;
    memset(in, 0, sizeof *in);
    in->pos = niffi_calloc(a, node_num ? node_num : 1, sizeof *in->pos);
    in->nrm = niffi_calloc(a, node_num ? node_num : 1, sizeof *in->nrm);
    in->weight = niffi_calloc(a, node_num ? node_num : 1, sizeof *in->weight);
    if (!niffi_mul_size((size_t)node_num, rec, &total) ||
        !niffi_mul_size(total ? total : 1, sizeof(float), &total))
        return 0;
    in->block = niffi_malloc(a, total);
    if (!in->pos || !in->nrm || !in->weight || !in->block) return 0;
    for (uint32_t j = 0; j < node_num; j++) {
        float *b = in->block + (size_t)j * rec;
        in->pos[j] = b;
        in->weight[j] = b + per;
        in->nrm[j] = with_nrm ? b + per + count : NULL;
    }
    return 1;
}

static void w_inputs_free(w_inputs *in, const niff_allocator *a)
{
    niffi_free(a, in->pos);
    niffi_free(a, in->nrm);
    niffi_free(a, in->weight);
    niffi_free(a, in->block);
}

static void fill_w(compile_ctx *c, uint32_t k, const niff_eval_part *ep)
{
    const niff_weighted_part *p = &c->env->weighted_part[k];
    const niff_file *f = c->f;
    w_part *d = &c->in->w[k];
    uint32_t nodes = p->affected_node_num, n = ep->vtx_num, nn = ep->nv_num;
    w_inputs in;
    size_t need;
    d->node = ep->node;
    d->node_num = nodes;
    d->nn = nn;
    d->kernel_normals = nn == n && nn > 0;
    if (!w_inputs_alloc(&in, &c->opts->allocator, nodes, n > nn ? n : nn, d->kernel_normals)) {
        w_inputs_free(&in, &c->opts->allocator);
        fail_at(c, NIFF_E_OUT_OF_MEMORY, "", "out of memory compiling the envelope");
        return;
    }
    /* positions (and aligned normals) */
    for (uint32_t j = 0; j < nodes && n > 0; j++) {
        const niff_vtx_group *vg = &f->vtx_list.vtx_group[p->weight_vtx_group_index[j]];
        const float *w = f->weight_list.weight_group[p->weight_group_index[j]].weight;
        for (uint32_t i = 0; i < n; i++) {
            in.pos[j][3 * i] = vg->vtx[i].x_coordinate;
            in.pos[j][3 * i + 1] = vg->vtx[i].y_coordinate;
            in.pos[j][3 * i + 2] = vg->vtx[i].z_coordinate;
            in.weight[j][i] = w[i];
        }
        if (d->kernel_normals) {
            const niff_vtx_nv_group *ng =
                &f->vector_list.vtx_nv_group[p->weight_vtx_nv_group_index[j]];
            for (uint32_t i = 0; i < n; i++) {
                in.nrm[j][3 * i] = ng->vtx_nv[i].x_vector;
                in.nrm[j][3 * i + 1] = ng->vtx_nv[i].y_vector;
                in.nrm[j][3 * i + 2] = ng->vtx_nv[i].z_vector;
            }
        }
    }
    niffi_skin_weighted_size(nodes, n, d->kernel_normals, &need);
    niffi_skin_weighted_build(&d->pos, take(c, need), need, nodes, n, (const float *const *)in.pos,
                              d->kernel_normals ? (const float *const *)in.nrm : NULL,
                              (const float *const *)in.weight);
    /* normals that are not aligned with the vertices: their own pass */
    if (nn > 0 && !d->kernel_normals) {
        for (uint32_t j = 0; j < nodes; j++) {
            const niff_vtx_nv_group *ng =
                &f->vector_list.vtx_nv_group[p->weight_vtx_nv_group_index[j]];
            const float *w =
                n ? f->weight_list.weight_group[p->weight_group_index[j]].weight : NULL;
            for (uint32_t i = 0; i < nn; i++) {
                uint32_t owner = normal_owner(c, k, i, n);
                in.pos[j][3 * i] = ng->vtx_nv[i].x_vector;
                in.pos[j][3 * i + 1] = ng->vtx_nv[i].y_vector;
                in.pos[j][3 * i + 2] = ng->vtx_nv[i].z_vector;
                in.weight[j][i] = owner == NIFF_NONE ? 0.0f : w[owner];
            }
        }
        niffi_skin_weighted_size(nodes, nn, 0, &need);
        niffi_skin_weighted_build(&d->nrm, take(c, need), need, nodes, nn,
                                  (const float *const *)in.pos, NULL,
                                  (const float *const *)in.weight);
    }
    w_inputs_free(&in, &c->opts->allocator);
}

/* --------------------------------------------------------------- MorphPart */

static void check_m(compile_ctx *c, uint32_t k, size_t *floats, niff_eval_part *ep,
                    uint32_t *node_store)
{
    const niff_morph_part *p = &c->env->morph_part[k];
    uint32_t n, nn;
    set_part(c, &niffi_t_morph_part, p, "morph_part", k);
    node_store[0] = node_ref(c, p->kind_of_node0, p->node_index0,
                             FIELD_(niff_morph_part, node_index0), NIFF_NONE);
    node_store[1] = node_ref(c, p->kind_of_node1, p->node_index1,
                             FIELD_(niff_morph_part, node_index1), NIFF_NONE);
    if (c->failed) return;
    if (!niffi_table_num_ok(p->table_num)) {
        fail_field(c, NIFF_E_TABLE_NUM, FIELD_(niff_morph_part, table_num), NIFF_NONE,
                   "table_num %u is not 9, 17, 33 or 65", (unsigned)p->table_num);
        return;
    }
    for (uint32_t t = 0; t < p->table_num && !c->failed; t++) {
        vtx_group(c, p->morph_vtx_group_index[t], FIELD_(niff_morph_part, morph_vtx_group_index),
                  t);
        nv_group(c, p->morph_vtx_nv_group_index[t],
                 FIELD_(niff_morph_part, morph_vtx_nv_group_index), t);
    }
    if (c->failed) return;
    niffi_align_view v = niffi_align_view_morph(p);
    if (!aligned(c, &v, NIFFI_ALIGN_VTX) || !aligned(c, &v, NIFFI_ALIGN_VTX_NV)) return;
    n = niffi_group_len(c->f, NIFF_E_REF_VTX_GROUP, p->morph_vtx_group_index[0]);
    nn = niffi_group_len(c->f, NIFF_E_REF_VTX_NV_GROUP, p->morph_vtx_nv_group_index[0]);
    ep->kind = NIFF_TAG_MORPH_PART;
    ep->index = k;
    ep->name_index = p->morph_part_name_index;
    ep->vtx_num = n;
    ep->nv_num = nn;
    ep->node_num = 2;
    for (uint32_t t = 0; t < p->table_num; t++)
        if (!add_xyz(floats, n) || !add_xyz(floats, nn)) {
            fail_field(c, NIFF_E_LIMIT_ALLOC, FIELD_(niff_morph_part, morph_vtx_group_index),
                       NIFF_NONE, "part too large");
            return;
        }
}

static void fill_m(compile_ctx *c, uint32_t k, const niff_eval_part *ep)
{
    const niff_morph_part *p = &c->env->morph_part[k];
    const niff_file *f = c->f;
    m_part *d = &c->in->m[k];
    size_t bytes = (size_t)p->table_num * sizeof *d->tab; /* table_num <= 65 */
    d->node0 = ep->node[0];
    d->node1 = ep->node[1];
    d->n = ep->vtx_num;
    d->nn = ep->nv_num;
    d->table_num = p->table_num;
    d->tab = niffi_arena_alloc(c->in->arena, bytes);
    d->nrm = d->nn && d->nn != d->n ? niffi_arena_alloc(c->in->arena, bytes) : NULL;
    if (!d->tab || (d->nn && d->nn != d->n && !d->nrm)) {
        fail_at(c, NIFF_E_OUT_OF_MEMORY, "", "out of memory compiling the envelope");
        return;
    }
    for (uint32_t t = 0; t < p->table_num; t++) {
        niffi_skin_soa *s = &d->tab[t];
        if (d->n)
            copy_vtx_soa(c, &f->vtx_list.vtx_group[p->morph_vtx_group_index[t]], d->n, &s->px,
                         &s->py, &s->pz);
        if (d->nn) {
            const niff_vtx_nv_group *g =
                &f->vector_list.vtx_nv_group[p->morph_vtx_nv_group_index[t]];
            if (d->nn == d->n)
                copy_nv_soa(c, g, d->nn, &s->nx, &s->ny, &s->nz);
            else
                copy_nv_soa(c, g, d->nn, &d->nrm[t].px, &d->nrm[t].py, &d->nrm[t].pz);
        }
    }
}

/* ----------------------------------------------------------------- compile */

niff_compiled_envelope *niff_envelope_compile(const niff_file *f, uint32_t envelope_index,
                                              const niff_eval_opts *opts, niff_error *err)
{
    compile_ctx c;
    niff_compiled_envelope *env = NULL;
    struct niffi_compiled_envelope *in = NULL;
    size_t floats = 0, bytes;
    uint32_t part_num, node_total, k, at;
    uint32_t *nodes;
    niff_eval_part *parts;
    memset(&c, 0, sizeof c);
    c.f = f;
    c.err = err;
    c.env_index = envelope_index;
    niff_eval_opts o;
    memset(&o, 0, sizeof o);
    if (opts) o = *opts;
    c.opts = &o;
    niffi_error_clear(err);
    if (!f) {
        niffi_error_set(err, NIFF_E_INVALID_ARGUMENT, 0, 0, "", "no file");
        return NULL;
    }
    if (envelope_index >= f->envelope_list.envelope_num) {
        fail_at(&c, NIFF_E_REF_ENVELOPE, "EnvelopeList", "envelope %u out of range (%u envelopes)",
                (unsigned)envelope_index, (unsigned)f->envelope_list.envelope_num);
        return NULL;
    }
    c.env = &f->envelope_list.envelope[envelope_index];
    env = niffi_calloc(&o.allocator, 1, sizeof *env);
    in = niffi_calloc(&o.allocator, 1, sizeof *in);
    if (env) env->opts = o, env->internal_ = in; /* opts first: the free uses its allocator */
    if (!env || !in || !(in->arena = niffi_arena_new(SIZE_MAX, &o.allocator))) goto oom;
    c.in = in;
    env->envelope_index = envelope_index;
    env->node_num = niff_node_num(f);
    in->morph_interior = env->opts.morph_angle == NIFF_MORPH_ANGLE_INTERIOR;
    in->morph_nearest = env->opts.morph_interp == NIFF_MORPH_INTERP_NEAREST;
    env->full_weighted_part_num = c.env->full_weighted_part_num;
    env->weighted_part_num = c.env->weighted_part_num;
    env->morph_part_num = c.env->morph_part_num;
    /* counts of one envelope are bounded by the reader's max_count, so the
     * sums below fit comfortably (checked all the same) */
    part_num = c.env->full_weighted_part_num + c.env->weighted_part_num + c.env->morph_part_num;
    env->part_num = part_num;
    {
        size_t nt = (size_t)c.env->full_weighted_part_num + 2u * (size_t)c.env->morph_part_num;
        for (k = 0; k < c.env->weighted_part_num; k++)
            nt += c.env->weighted_part[k].affected_node_num;
        if (nt > UINT32_MAX || part_num < c.env->full_weighted_part_num) goto oom;
        node_total = (uint32_t)nt;
    }
    if (!niffi_mul_size(part_num ? part_num : 1, sizeof *parts, &bytes) ||
        !(parts = niffi_arena_alloc(in->arena, bytes)))
        goto oom;
    if (!niffi_mul_size(node_total ? node_total : 1, sizeof *nodes, &bytes) ||
        !(nodes = niffi_arena_alloc(in->arena, bytes)))
        goto oom;
    in->part = parts;
    env->part = parts;

    /* pass 1: check, count the floats, give each part its node list */
    at = 0;
    for (k = 0; k < c.env->full_weighted_part_num && !c.failed; k++, at++) {
        parts[at].node = nodes;
        check_fw(&c, k, &floats, &parts[at], nodes);
        nodes += 1;
    }
    for (k = 0; k < c.env->weighted_part_num && !c.failed; k++, at++) {
        parts[at].node = nodes;
        check_w(&c, k, &floats, &parts[at], nodes);
        nodes += c.env->weighted_part[k].affected_node_num;
    }
    for (k = 0; k < c.env->morph_part_num && !c.failed; k++, at++) {
        parts[at].node = nodes;
        check_m(&c, k, &floats, &parts[at], nodes);
        nodes += 2;
    }
    if (c.failed) goto fail;

    /* the compiled buffer, 64-byte aligned, and the part tables */
    if (!niffi_mul_size(floats + 2u * ARRAY_ALIGN, sizeof(float), &bytes)) goto oom;
    {
        unsigned char *raw = niffi_arena_alloc_uninit(in->arena, bytes);
        uintptr_t a;
        if (!raw) goto oom;
        a = ((uintptr_t)raw + 63u) & ~(uintptr_t)63u;
        c.buf = (float *)(void *)(raw + (a - (uintptr_t)raw));
    }
    in->fw =
        niffi_arena_alloc(in->arena, ((size_t)c.env->full_weighted_part_num + 1u) * sizeof *in->fw);
    in->w = niffi_arena_alloc(in->arena, ((size_t)c.env->weighted_part_num + 1u) * sizeof *in->w);
    in->m = niffi_arena_alloc(in->arena, ((size_t)c.env->morph_part_num + 1u) * sizeof *in->m);
    if (!in->fw || !in->w || !in->m) goto oom;

    /* pass 2: copy the data, lay out the output */
    at = 0;
    for (k = 0; k < c.env->full_weighted_part_num; k++, at++) fill_fw(&c, k, &parts[at]);
    for (k = 0; k < c.env->weighted_part_num && !c.failed; k++, at++) fill_w(&c, k, &parts[at]);
    for (k = 0; k < c.env->morph_part_num && !c.failed; k++, at++) fill_m(&c, k, &parts[at]);
    if (c.failed) goto fail;
    for (k = 0; k < part_num; k++) layout_part(&c, &parts[k]);
    in->scratch = c.out_used;
    env->output_floats = c.out_used + 2u * (size_t)in->max_nodes * 12u;
    return env;
oom:
    fail_at(&c, NIFF_E_OUT_OF_MEMORY, "", "out of memory compiling the envelope");
fail:
    if (env)
        niff_envelope_free(env);
    else
        niffi_free(&o.allocator, in); /* it has no arena yet */
    return NULL;
}

void niff_envelope_free(niff_compiled_envelope *env)
{
    if (!env) return;
    niff_allocator a = env->opts.allocator;
    if (env->internal_) niffi_arena_free(env->internal_->arena);
    niffi_free(&a, env->internal_);
    niffi_free(&a, env);
}

size_t niff_envelope_output_floats(const niff_compiled_envelope *env)
{
    return env->output_floats;
}

const niff_eval_part *niff_envelope_part(const niff_compiled_envelope *env, uint32_t kind,
                                         uint32_t index)
{
    for (uint32_t k = 0; k < env->part_num; k++)
        if (env->part[k].kind == kind && env->part[k].index == index) return &env->part[k];
    return NULL;
}

uint32_t niff_weighted_part_vtx_color_group(const niff_file *f, const niff_weighted_part *part)
{
    uint32_t slots = part->affected_node_num + part->external_affected_obj_num;
    for (uint32_t j = 0; j < slots; j++) {
        uint32_t g = part->weight_vtx_color_group_index[j];
        if (g < f->color_list.vtx_color_group_num &&
            f->color_list.vtx_color_group[g].vtx_color_num > 0)
            return g;
    }
    return NIFF_NONE;
}

/* ---------------------------------------------------------------- evaluate */

static void load(niffi_mat34 *m, const niff_mat34 *w)
{
    memcpy(m->m, w->m, sizeof m->m);
}

/* Normals that went through a kernel as positions (by a normal matrix,
 * whose translation is 0): renormalise; a zero vector stays zero. */
static void renormalise(uint32_t n, float *x, float *y, float *z)
{
    for (uint32_t i = 0; i < n; i++) {
        float s = x[i] * x[i] + y[i] * y[i] + z[i] * z[i];
        float inv = s > 0.0f ? 1.0f / sqrtf(s) : 0.0f;
        x[i] *= inv;
        y[i] *= inv;
        z[i] *= inv;
    }
}

static void eval_fw(const fw_part *d, const niff_eval_part *ep, const niff_mat34 *world, float *out)
{
    niffi_mat34 m, nm;
    load(&m, &world[d->node]);
    niffi_mat34_normal(&nm, &m);
    if (d->nn == d->n) {
        niffi_skin_rigid(&m, &nm, d->n, d->px, d->py, d->pz, d->nx, d->ny, d->nz, out + ep->x,
                         out + ep->y, out + ep->z, out + ep->nx, out + ep->ny, out + ep->nz);
        return;
    }
    niffi_skin_rigid(&m, NULL, d->n, d->px, d->py, d->pz, NULL, NULL, NULL, out + ep->x,
                     out + ep->y, out + ep->z, NULL, NULL, NULL);
    niffi_skin_rigid(&nm, NULL, d->nn, d->nx, d->ny, d->nz, NULL, NULL, NULL, out + ep->nx,
                     out + ep->ny, out + ep->nz, NULL, NULL, NULL);
    renormalise(d->nn, out + ep->nx, out + ep->ny, out + ep->nz);
}

static void eval_w(const w_part *d, const niff_eval_part *ep, const niff_mat34 *world,
                   niffi_mat34 *sm, niffi_mat34 *snm, float *out)
{
    for (uint32_t j = 0; j < d->node_num; j++) {
        load(&sm[j], &world[d->node[j]]);
        niffi_mat34_normal(&snm[j], &sm[j]);
    }
    niffi_skin_weighted(&d->pos, sm, snm, out + ep->x, out + ep->y, out + ep->z,
                        d->kernel_normals ? out + ep->nx : NULL, out + ep->ny, out + ep->nz);
    if (d->nn && !d->kernel_normals) {
        niffi_skin_weighted(&d->nrm, snm, snm, out + ep->nx, out + ep->ny, out + ep->nz, NULL, NULL,
                            NULL);
        renormalise(d->nn, out + ep->nx, out + ep->ny, out + ep->nz);
    }
}

static void eval_m(const m_part *d, const niff_eval_part *ep, const niff_mat34 *world, int interior,
                   int nearest, float *out)
{
    niffi_mat34 m, nm;
    float x0[3], x1[3], theta, frac;
    uint32_t i0, i1;
    load(&m, &world[d->node0]);
    niffi_mat34_normal(&nm, &m);
    /* the world X axes; interior: the angle between -x0 and x1 (§6.2) */
    for (int r = 0; r < 3; r++) {
        x0[r] = interior ? -world[d->node0].m[r][0] : world[d->node0].m[r][0];
        x1[r] = world[d->node1].m[r][0];
    }
    theta = niffi_vec3_angle_deg(x0, x1);
    niffi_morph_select(d->table_num, theta, nearest, &i0, &i1, &frac);
    out[ep->angle] = theta;
    if (d->nn == d->n) {
        niffi_skin_morph(&m, &nm, d->n, &d->tab[i0], &d->tab[i1], frac, out + ep->x, out + ep->y,
                         out + ep->z, out + ep->nx, out + ep->ny, out + ep->nz);
        return;
    }
    niffi_skin_morph(&m, NULL, d->n, &d->tab[i0], &d->tab[i1], frac, out + ep->x, out + ep->y,
                     out + ep->z, NULL, NULL, NULL);
    if (d->nn) {
        niffi_skin_morph(&nm, NULL, d->nn, &d->nrm[i0], &d->nrm[i1], frac, out + ep->nx,
                         out + ep->ny, out + ep->nz, NULL, NULL, NULL);
        renormalise(d->nn, out + ep->nx, out + ep->ny, out + ep->nz);
    }
}

void niff_envelope_evaluate(const niff_compiled_envelope *env, const niff_mat34 *node_world,
                            float *out)
{
    const struct niffi_compiled_envelope *in = env->internal_;
    /* working space after the results: the WeightedPart slot matrices */
    niffi_mat34 *sm = (niffi_mat34 *)(void *)(out + in->scratch), *snm = sm + in->max_nodes;
    uint32_t at = 0, k;
    for (k = 0; k < env->full_weighted_part_num; k++, at++)
        eval_fw(&in->fw[k], &env->part[at], node_world, out);
    for (k = 0; k < env->weighted_part_num; k++, at++)
        eval_w(&in->w[k], &env->part[at], node_world, sm, snm, out);
    for (k = 0; k < env->morph_part_num; k++, at++)
        eval_m(&in->m[k], &env->part[at], node_world, in->morph_interior, in->morph_nearest, out);
}
