/* Envelope compile (include/niff/eval.h, docs/eval.md): check one Envelope
 * and copy it into the chunked streams of envelope.h, once; evaluation
 * (sweep.c) then deforms it per call with the kernels of skin.h.
 *
 * Compile checks every index and alignment rule the evaluation relies on
 * and copies the data, so the per-call path reads only its own buffers and
 * the caller's matrices: no checks, no allocation. It also decides, per
 * WeightedPart, whether the per-node copies are one copy moved by a fixed
 * transform per node (then the stream holds that one copy and the
 * weights), and picks the kernels' instruction-set level. Every float
 * array (compiled and output) starts at a multiple of ARRAY_ALIGN floats,
 * so with a 64-byte aligned buffer the kernels see 64-byte aligned arrays. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "niff/eval.h"

#include "eval/envelope.h"
#include "eval/fit.h"
#include "eval/mat.h"
#include "eval/skin.h"
#include "format/schema.h"
#include "rules/rules.h"
#include "util/alloc.h"
#include "util/arena.h"
#include "util/error.h"

#define ARRAY_ALIGN 16u /* floats: 64 bytes */

/* How a WeightedPart is evaluated, decided before the buffer is sized. */
typedef struct w_plan {
    int one_copy;         /* blend streams from node 0's copy (else per node) */
    niffi_skin_mat *copy; /* one_copy: per node its copy transform; NULL: all the same */
} w_plan;

/* ------------------------------------------------------------ compile state */

typedef struct compile_ctx {
    const niff_file *f;
    const niff_envelope *env;
    uint32_t env_index;
    struct niffi_compiled_envelope *in;
    const niff_eval_opts *opts; /* resolved: never NULL */
    niff_error *err;
    int failed;
    float *buf;           /* compiled buffer (aligned) being filled */
    size_t used;          /* floats of it handed out */
    size_t out_used;      /* output layout assigned so far */
    uint32_t flags;       /* NIFF_EVAL_* */
    w_plan *wplan;        /* weighted_part_num */
    uint32_t *slot_of;    /* node id -> matrix slot, NIFF_NONE while unused */
    uint32_t *slot_store; /* the parts' slot lists */
    size_t slot_used;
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

/* The next `floats` floats of the compiled buffer, zeroed (the padding of
 * the last chunk must be 0); the plan counted exactly these requests. */
static float *take(compile_ctx *c, size_t floats)
{
    float *p = c->buf + c->used;
    memset(p, 0, floats * sizeof(float));
    c->used += round_up(floats);
    return p;
}

/* Output arrays of one part. */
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

/* ------------------------------------------------------ FullWeightedPart */

static void check_fw(compile_ctx *c, uint32_t k, niff_eval_part *ep, uint32_t *node_store)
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
}

/* ------------------------------------------------------------ WeightedPart */

static void check_w(compile_ctx *c, uint32_t k, niff_eval_part *ep, uint32_t *node_store)
{
    const niff_weighted_part *p = &c->env->weighted_part[k];
    const niff_file *f = c->f;
    uint32_t n, nn, j;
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
}

/* --------------------------------------------------------------- MorphPart */

static void check_m(compile_ctx *c, uint32_t k, niff_eval_part *ep, uint32_t *node_store)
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
}

/* ---------------------------------------------------------------- streams */

/* Largest residual of consistent copies: 2^-22 of the largest coordinate
 * (about 4 float ulps at that size), so that evaluating from one copy stays
 * within 1e-6 relative of evaluating the file's copies (docs/decisions.md). */
#define COPY_TOL 0x1p-22

/* Counts a stream of n vertices, `arrays` per chunk, `tables` times over;
 * 0 when the size overflows. */
static int plan_stream(size_t *floats, uint32_t *streams, uint32_t n, size_t arrays,
                       uint32_t tables)
{
    size_t f;
    if (n == 0) return 1;
    if (arrays > UINT32_MAX ||
        !niffi_mul_size((size_t)niffi_skin_chunks(n) * NIFFI_SKIN_CHUNK, arrays, &f) ||
        !niffi_mul_size(f, tables, &f) || !add_size(floats, f))
        return 0;
    (*streams)++;
    return 1;
}

static void vtx3(const niff_vtx *v, uint32_t n, float *o)
{
    for (uint32_t i = 0; i < n; i++) {
        o[3 * (size_t)i] = v[i].x_coordinate;
        o[3 * (size_t)i + 1] = v[i].y_coordinate;
        o[3 * (size_t)i + 2] = v[i].z_coordinate;
    }
}

static void nv3(const niff_vector *v, uint32_t n, float *o)
{
    for (uint32_t i = 0; i < n; i++) {
        o[3 * (size_t)i] = v[i].x_vector;
        o[3 * (size_t)i + 1] = v[i].y_vector;
        o[3 * (size_t)i + 2] = v[i].z_vector;
    }
}

/* The weights (percent) that the normals of WeightedPart k take when they
 * are not index-aligned with its n vertices (R10): per normal the weights
 * of the vertex of the first EnvelopeTri corner in this part that uses it,
 * else of the vertex with its index, else 0 (the normal comes out 0 0 0).
 * nodes · nn floats, node j's at j · nn; NULL when memory runs out. */
static float *normal_weights(const compile_ctx *c, uint32_t k, uint32_t n, uint32_t nn)
{
    const niff_envelope *e = c->env;
    const niff_weighted_part *p = &e->weighted_part[k];
    const niff_allocator *a = &c->opts->allocator;
    uint32_t *owner = niffi_calloc(a, nn, sizeof *owner);
    float *w = niffi_calloc(a, (size_t)p->affected_node_num * nn + 1, sizeof *w);
    if (!owner || !w) {
        niffi_free(a, owner);
        niffi_free(a, w);
        return NULL;
    }
    for (uint32_t i = 0; i < nn; i++) owner[i] = NIFF_NONE;
    for (uint32_t t = 0; t < e->envelope_tri_num; t++)
        for (int v = 0; v < 3; v++) {
            const niff_envelope_vtx *x = &e->envelope_tri[t].envelope_vtx[v];
            if (x->kind_of_envelope_part == NIFF_TAG_WEIGHTED_PART && x->envelope_part_index == k &&
                x->vtx_nv_index < nn && x->vtx_index < n && owner[x->vtx_nv_index] == NIFF_NONE)
                owner[x->vtx_nv_index] = x->vtx_index;
        }
    for (uint32_t i = 0; i < nn; i++)
        if (owner[i] == NIFF_NONE && i < n) owner[i] = i;
    for (uint32_t j = 0; j < p->affected_node_num; j++) {
        const float *wj =
            n ? c->f->weight_list.weight_group[p->weight_group_index[j]].weight : NULL;
        for (uint32_t i = 0; i < nn; i++)
            w[(size_t)j * nn + i] = owner[i] == NIFF_NONE ? 0.0f : wj[owner[i]];
    }
    niffi_free(a, owner);
    return w;
}

/* The points with a weight for node j (w[i] != 0): node 0's copy into src,
 * node j's into dst, as doubles for the fits; returns how many, and the
 * largest |coordinate| of dst in *mag. */
static size_t gather(const float *a0, const float *aj, const float *w, uint32_t n, double *src,
                     double *dst, double *mag)
{
    size_t m = 0;
    *mag = 0.0;
    for (uint32_t i = 0; i < n; i++) {
        if (w[i] == 0.0f) continue;
        for (int r = 0; r < 3; r++) {
            src[3 * m + r] = a0[3 * (size_t)i + r];
            dst[3 * m + r] = aj[3 * (size_t)i + r];
            if (fabs(dst[3 * m + r]) > *mag) *mag = fabs(dst[3 * m + r]);
        }
        m++;
    }
    return m;
}

/* Whether m (as evaluation will use it, in float) takes every src point to
 * its dst within COPY_TOL of mag; directions (no translation) unless
 * `points`. */
static int maps_within(const niffi_mat34 *m, const double *src, const double *dst, size_t cnt,
                       int points, double mag)
{
    for (size_t i = 0; i < cnt; i++) {
        double e2 = 0.0;
        for (int r = 0; r < 3; r++) {
            double e = (double)m->m[r][0] * src[3 * i] + (double)m->m[r][1] * src[3 * i + 1] +
                       (double)m->m[r][2] * src[3 * i + 2] + (points ? m->m[r][3] : 0.0f) -
                       dst[3 * i + r];
            e2 += e * e;
        }
        if (!(sqrt(e2) <= COPY_TOL * mag)) return 0; /* also NaN */
    }
    return 1;
}

/* The positions' copy transform: the least-squares affine map, or, for
 * points that span no volume (a flat part, which leaves an affine map
 * undetermined), the rigid one (src/eval/fit.h). */
static int fit_positions(const double *src, const double *dst, size_t cnt, double mag,
                         niffi_mat34 *out)
{
    niffi_aff a;
    niffi_mat34_identity(out);
    if (cnt == 0) return 1;
    if (!niffi_fit_affine(cnt, src, dst, NULL, &a)) niffi_fit_rigid(cnt, src, dst, NULL, &a);
    for (int r = 0; r < 3; r++)
        for (int col = 0; col < 4; col++) out->m[r][col] = (float)a.m[r][col];
    return maps_within(out, src, dst, cnt, 1, mag);
}

/* The normals' copy transform, given the positions' t: normals go by t's
 * normal matrix, times the one factor that keeps the copies' lengths
 * (least squares). That is exact for a rotation and uniform scale, and for
 * normals that all point one way; anything else fails the tolerance. */
static int fit_normals(const niffi_mat34 *t, const double *src, const double *dst, size_t cnt,
                       double mag, niffi_mat34 *out)
{
    niffi_mat34 nt;
    double num = 0.0, den = 0.0, k;
    niffi_mat34_identity(out);
    if (cnt == 0) return 1;
    niffi_mat34_normal(&nt, t);
    for (size_t i = 0; i < cnt; i++)
        for (int r = 0; r < 3; r++) {
            double v = (double)nt.m[r][0] * src[3 * i] + (double)nt.m[r][1] * src[3 * i + 1] +
                       (double)nt.m[r][2] * src[3 * i + 2];
            num += v * dst[3 * i + r];
            den += v * v;
        }
    k = den > 0.0 ? num / den : 0.0;
    for (int r = 0; r < 3; r++) {
        for (int col = 0; col < 3; col++) out->m[r][col] = (float)(k * nt.m[r][col]);
        out->m[r][3] = 0.0f;
    }
    return maps_within(out, src, dst, cnt, 0, mag);
}

static int same_vtx(const niff_vtx *a, const niff_vtx *b, uint32_t n)
{
    for (uint32_t i = 0; i < n; i++)
        if (a[i].x_coordinate != b[i].x_coordinate || a[i].y_coordinate != b[i].y_coordinate ||
            a[i].z_coordinate != b[i].z_coordinate)
            return 0;
    return 1;
}

static int same_nv(const niff_vector *a, const niff_vector *b, uint32_t n)
{
    for (uint32_t i = 0; i < n; i++)
        if (a[i].x_vector != b[i].x_vector || a[i].y_vector != b[i].y_vector ||
            a[i].z_vector != b[i].z_vector)
            return 0;
    return 1;
}

/* Are WeightedPart k's per-node copies (n vertices, nn normals) node 0's
 * moved by a fixed transform per node, at every point the node has a
 * weight for (docs/decisions.md, "Consistent copies")? 1 with *copy = NULL
 * when they are node 0's as they are, 1 with the transforms in *copy
 * (arena) when they fit, else 0 (also when a transform would be needed
 * for more than NIFFI_BLEND_COPY_MAX nodes, or memory runs out). */
static int consistent_copies(compile_ctx *c, uint32_t k, uint32_t n, uint32_t nn,
                             niffi_skin_mat **copy)
{
    const niff_weighted_part *p = &c->env->weighted_part[k];
    const niff_file *f = c->f;
    const niff_allocator *al = &c->opts->allocator;
    uint32_t nodes = p->affected_node_num, m = n > nn ? n : nn, j;
    const niff_vtx *v0 = n ? f->vtx_list.vtx_group[p->weight_vtx_group_index[0]].vtx : NULL;
    const niff_vector *nv0 =
        nn ? f->vector_list.vtx_nv_group[p->weight_vtx_nv_group_index[0]].vtx_nv : NULL;
    float *fl, *a0, *aj, *wn = NULL;
    double *src, *dst;
    niffi_skin_mat *cp;
    int ok = 1;
    *copy = NULL;
    for (j = 1; j < nodes; j++) {
        if (n && !same_vtx(v0, f->vtx_list.vtx_group[p->weight_vtx_group_index[j]].vtx, n)) break;
        if (nn &&
            !same_nv(nv0, f->vector_list.vtx_nv_group[p->weight_vtx_nv_group_index[j]].vtx_nv, nn))
            break;
    }
    if (j >= nodes) return 1;
    /* the normals' transform comes from the positions' */
    if (nodes > NIFFI_BLEND_COPY_MAX || n == 0) return 0;
    cp = niffi_arena_alloc(c->in->arena, nodes * sizeof *cp);
    fl = niffi_calloc(al, (size_t)m * 6u, sizeof(float));
    src = niffi_calloc(al, (size_t)m * 6u, sizeof(double));
    if (nn && nn != n) wn = normal_weights(c, k, n, nn);
    if (!cp || !fl || !src || (nn && nn != n && !wn)) {
        niffi_free(al, fl);
        niffi_free(al, src);
        niffi_free(al, wn);
        fail_at(c, NIFF_E_OUT_OF_MEMORY, "", "out of memory compiling the envelope");
        return 0;
    }
    a0 = fl, aj = fl + 3 * (size_t)m, dst = src + 3 * (size_t)m;
    niffi_mat34_identity(&cp[0].m);
    niffi_mat34_identity(&cp[0].n);
    for (j = 1; j < nodes && ok; j++) {
        const float *w = f->weight_list.weight_group[p->weight_group_index[j]].weight;
        double mag;
        size_t cnt;
        vtx3(v0, n, a0);
        vtx3(f->vtx_list.vtx_group[p->weight_vtx_group_index[j]].vtx, n, aj);
        cnt = gather(a0, aj, w, n, src, dst, &mag);
        ok = fit_positions(src, dst, cnt, mag, &cp[j].m);
        niffi_mat34_identity(&cp[j].n);
        if (ok && nn) {
            nv3(nv0, nn, a0);
            nv3(f->vector_list.vtx_nv_group[p->weight_vtx_nv_group_index[j]].vtx_nv, nn, aj);
            cnt = gather(a0, aj, wn ? wn + (size_t)j * nn : w, nn, src, dst, &mag);
            ok = fit_normals(&cp[j].m, src, dst, cnt, mag, &cp[j].n);
        }
    }
    niffi_free(al, fl);
    niffi_free(al, src);
    niffi_free(al, wn);
    if (ok) *copy = cp;
    return ok;
}

/* Arrays per chunk of a part's streams: positions and normals together,
 * positions alone, normals alone (skin.h's layouts). */
typedef struct arrays3 {
    size_t both, pos, nrm;
} arrays3;

static arrays3 part_arrays(const compile_ctx *c, const niff_eval_part *ep)
{
    arrays3 a = {6, 3, 3};
    size_t k = ep->node_num;
    if (ep->kind != NIFF_TAG_WEIGHTED_PART) return a;
    if (c->wplan[ep->index].one_copy) {
        a.both = 6 + k, a.pos = 3 + k, a.nrm = 3 + k;
    } else {
        a.both = 7 * k, a.pos = 4 * k, a.nrm = 3 * k;
    }
    return a;
}

/* Counts the streams of part ep and their floats; a WeightedPart first
 * gets its plan. */
static void plan_part(compile_ctx *c, const niff_eval_part *ep, size_t *floats, uint32_t *streams)
{
    uint32_t n = ep->vtx_num, nn = ep->nv_num, tables = 1;
    arrays3 a;
    int ok;
    if (ep->kind == NIFF_TAG_MORPH_PART) tables = c->env->morph_part[ep->index].table_num;
    if (ep->kind == NIFF_TAG_WEIGHTED_PART) {
        w_plan *pl = &c->wplan[ep->index];
        pl->one_copy = !(c->flags & NIFF_EVAL_PER_NODE_COPIES) &&
                       consistent_copies(c, ep->index, n, nn, &pl->copy);
        if (c->failed) return;
    }
    a = part_arrays(c, ep);
    if (n > 0 && nn == n)
        ok = plan_stream(floats, streams, n, a.both, tables);
    else
        ok = plan_stream(floats, streams, n, a.pos, tables) &&
             plan_stream(floats, streams, nn, a.nrm, tables);
    if (!ok) fail_at(c, NIFF_E_LIMIT_ALLOC, "", "envelope too large to compile");
}

/* Node id -> matrix slot, giving the node one on first use. */
static uint32_t slot_for(compile_ctx *c, uint32_t node)
{
    struct niffi_compiled_envelope *in = c->in;
    if (c->slot_of[node] == NIFF_NONE) {
        c->slot_of[node] = in->mat_num;
        in->mat_node[in->mat_num++] = node;
    }
    return c->slot_of[node];
}

/* The slots of the first `nodes` nodes of part ep. */
static const uint32_t *part_slots(compile_ctx *c, const niff_eval_part *ep, uint32_t nodes)
{
    uint32_t *s = c->slot_store + c->slot_used;
    c->slot_used += nodes;
    for (uint32_t j = 0; j < nodes; j++) s[j] = slot_for(c, ep->node[j]);
    return s;
}

/* A new stream of part `at` (n vertices; tables of them for a MorphPart);
 * returns its data (zeroed) to fill. */
static float *new_stream(compile_ctx *c, uint32_t at, uint32_t kind, uint32_t attrs, uint32_t n,
                         size_t arrays, uint32_t tables, const uint32_t *slot, uint32_t node_num)
{
    const niff_eval_part *ep = &c->in->part[at];
    niffi_stream *s = &c->in->stream[c->in->stream_num++];
    float *d;
    memset(s, 0, sizeof *s);
    s->kind = kind;
    s->attrs = attrs;
    s->part = at;
    s->chunks = niffi_skin_chunks(n);
    s->arrays = (uint32_t)arrays;
    s->node_num = node_num;
    s->slot = slot;
    s->table_num = tables;
    d = take(c, (size_t)s->chunks * arrays * NIFFI_SKIN_CHUNK * tables);
    s->data = d;
    if (attrs & NIFFI_SKIN_POS) s->out[0] = ep->x, s->out[1] = ep->y, s->out[2] = ep->z;
    if (attrs & NIFFI_SKIN_NRM) s->out[3] = ep->nx, s->out[4] = ep->ny, s->out[5] = ep->nz;
    return d;
}

/* Array a (and a + 1, a + 2) of a chunked buffer: the positions, times
 * weight / 100 when w (percent) is not NULL. */
static void put_vtx(float *d, uint32_t arrays, uint32_t a, const niff_vtx *v, uint32_t n,
                    const float *w)
{
    for (uint32_t i = 0; i < n; i++) {
        float s = w ? w[i] / 100.0f : 1.0f;
        d[niffi_skin_at(arrays, a, i)] = s * v[i].x_coordinate;
        d[niffi_skin_at(arrays, a + 1, i)] = s * v[i].y_coordinate;
        d[niffi_skin_at(arrays, a + 2, i)] = s * v[i].z_coordinate;
    }
}

static void put_nv(float *d, uint32_t arrays, uint32_t a, const niff_vector *v, uint32_t n,
                   const float *w)
{
    for (uint32_t i = 0; i < n; i++) {
        float s = w ? w[i] / 100.0f : 1.0f;
        d[niffi_skin_at(arrays, a, i)] = s * v[i].x_vector;
        d[niffi_skin_at(arrays, a + 1, i)] = s * v[i].y_vector;
        d[niffi_skin_at(arrays, a + 2, i)] = s * v[i].z_vector;
    }
}

/* Array a: the weights / 100. */
static void put_w(float *d, uint32_t arrays, uint32_t a, const float *w, uint32_t n)
{
    for (uint32_t i = 0; i < n; i++) d[niffi_skin_at(arrays, a, i)] = w[i] / 100.0f;
}

static void fill_fw(compile_ctx *c, uint32_t at)
{
    const niff_eval_part *ep = &c->in->part[at];
    const niff_full_weighted_part *p = &c->env->full_weighted_part[ep->index];
    uint32_t n = ep->vtx_num, nn = ep->nv_num;
    const uint32_t *slot = part_slots(c, ep, 1);
    const niff_vtx *v = n ? c->f->vtx_list.vtx_group[p->full_weighted_vtx_group_index].vtx : NULL;
    const niff_vector *nv =
        nn ? c->f->vector_list.vtx_nv_group[p->full_weighted_vtx_nv_group_index].vtx_nv : NULL;
    float *d;
    if (n > 0 && nn == n) {
        d = new_stream(c, at, NIFFI_STREAM_RIGID, NIFFI_SKIN_POS | NIFFI_SKIN_NRM, n, 6, 1, slot,
                       1);
        put_vtx(d, 6, 0, v, n, NULL);
        put_nv(d, 6, 3, nv, n, NULL);
        return;
    }
    if (n)
        put_vtx(new_stream(c, at, NIFFI_STREAM_RIGID, NIFFI_SKIN_POS, n, 3, 1, slot, 1), 3, 0, v, n,
                NULL);
    if (nn)
        put_nv(new_stream(c, at, NIFFI_STREAM_RIGID, NIFFI_SKIN_NRM, nn, 3, 1, slot, 1), 3, 0, nv,
               nn, NULL);
}

static void fill_w(compile_ctx *c, uint32_t at)
{
    niff_eval_part *ep = &c->in->part[at];
    const niff_weighted_part *p = &c->env->weighted_part[ep->index];
    const niff_file *f = c->f;
    const w_plan *pl = &c->wplan[ep->index];
    uint32_t nodes = ep->node_num, n = ep->vtx_num, nn = ep->nv_num, kind;
    const uint32_t *slot = part_slots(c, ep, nodes);
    arrays3 a = part_arrays(c, ep);
    uint32_t ab = (uint32_t)a.both, ap = (uint32_t)a.pos, an = (uint32_t)a.nrm;
    float *wn = NULL, *dp = NULL, *dn = NULL;
    uint32_t first_stream = c->in->stream_num;
    if (nn && nn != n && !(wn = normal_weights(c, ep->index, n, nn))) {
        fail_at(c, NIFF_E_OUT_OF_MEMORY, "", "out of memory compiling the envelope");
        return;
    }
    kind = pl->one_copy ? NIFFI_STREAM_BLEND : NIFFI_STREAM_PERNODE;
    if (n > 0 && nn == n) {
        dp = dn = new_stream(c, at, kind, NIFFI_SKIN_POS | NIFFI_SKIN_NRM, n, ab, 1, slot, nodes);
        ap = an = ab;
    } else {
        if (n) dp = new_stream(c, at, kind, NIFFI_SKIN_POS, n, ap, 1, slot, nodes);
        if (nn) dn = new_stream(c, at, kind, NIFFI_SKIN_NRM, nn, an, 1, slot, nodes);
    }
    for (uint32_t j = 0; j < nodes; j++) {
        const niff_vtx *v = n ? f->vtx_list.vtx_group[p->weight_vtx_group_index[j]].vtx : NULL;
        const niff_vector *nv =
            nn ? f->vector_list.vtx_nv_group[p->weight_vtx_nv_group_index[j]].vtx_nv : NULL;
        const float *w = n ? f->weight_list.weight_group[p->weight_group_index[j]].weight : NULL;
        const float *wnj = wn ? wn + (size_t)j * nn : w;
        uint32_t nrm_at = dp == dn ? 3 : 0; /* where the normals start in a shared stream */
        if (pl->one_copy) {
            /* node 0's copy, then every node's weight */
            if (dp) {
                if (j == 0) put_vtx(dp, ap, 0, v, n, NULL);
                put_w(dp, ap, (dp == dn ? 6 : 3) + j, w, n);
            }
            if (dn) {
                if (j == 0) put_nv(dn, an, nrm_at, nv, nn, NULL);
                if (dn != dp) put_w(dn, an, 3 + j, wnj, nn);
            }
        } else {
            /* per node: w·x w·y w·z w (positions), w·nx w·ny w·nz (normals) */
            uint32_t rec = dp == dn ? 7 : 0;
            if (dp) {
                put_vtx(dp, ap, (dp == dn ? rec : 4) * j, v, n, w);
                put_w(dp, ap, (dp == dn ? rec : 4) * j + 3, w, n);
            }
            if (dn) put_nv(dn, an, dp == dn ? rec * j + 4 : 3 * j, nv, nn, wnj);
        }
    }
    niffi_free(&c->opts->allocator, wn);
    if (pl->one_copy) {
        ep->flags |= NIFF_EVAL_PART_ONE_COPY;
        for (uint32_t s = first_stream; s < c->in->stream_num; s++)
            c->in->stream[s].copy = pl->copy;
    }
}

static void fill_m(compile_ctx *c, uint32_t at)
{
    const niff_eval_part *ep = &c->in->part[at];
    const niff_morph_part *p = &c->env->morph_part[ep->index];
    const niff_file *f = c->f;
    uint32_t n = ep->vtx_num, nn = ep->nv_num, tables = p->table_num;
    const uint32_t *slot = part_slots(c, ep, 1);
    int both = n > 0 && nn == n;
    float *dp = NULL, *dn = NULL;
    size_t tp, tn; /* floats per table */
    if (both) {
        dp = dn = new_stream(c, at, NIFFI_STREAM_MORPH, NIFFI_SKIN_POS | NIFFI_SKIN_NRM, n, 6,
                             tables, slot, 1);
    } else {
        if (n) dp = new_stream(c, at, NIFFI_STREAM_MORPH, NIFFI_SKIN_POS, n, 3, tables, slot, 1);
        if (nn) dn = new_stream(c, at, NIFFI_STREAM_MORPH, NIFFI_SKIN_NRM, nn, 3, tables, slot, 1);
    }
    tp = (size_t)niffi_skin_chunks(n) * (both ? 6 : 3) * NIFFI_SKIN_CHUNK;
    tn = both ? tp : (size_t)niffi_skin_chunks(nn) * 3 * NIFFI_SKIN_CHUNK;
    for (uint32_t t = 0; t < tables; t++) {
        if (dp)
            put_vtx(dp + t * tp, both ? 6 : 3, 0,
                    f->vtx_list.vtx_group[p->morph_vtx_group_index[t]].vtx, n, NULL);
        if (dn)
            put_nv(dn + t * tn, both ? 6 : 3, both ? 3 : 0,
                   f->vector_list.vtx_nv_group[p->morph_vtx_nv_group_index[t]].vtx_nv, nn, NULL);
    }
}

/* Cuts the streams into units and sums their costs (floats moved). */
static int make_units(compile_ctx *c)
{
    struct niffi_compiled_envelope *in = c->in;
    uint32_t count = 0, s, u = 0;
    uint64_t cost = 0;
    for (s = 0; s < in->stream_num; s++)
        count += in->stream[s].chunks / NIFFI_UNIT_CHUNKS +
                 (in->stream[s].chunks % NIFFI_UNIT_CHUNKS != 0);
    in->unit = niffi_arena_alloc(in->arena, ((size_t)count + 1) * sizeof *in->unit);
    in->begin = niffi_arena_alloc(in->arena, ((size_t)count + 1) * sizeof *in->begin);
    if (!in->unit || !in->begin) return 0;
    for (s = 0; s < in->stream_num; s++) {
        const niffi_stream *st = &in->stream[s];
        uint64_t per = (uint64_t)st->arrays * (st->kind == NIFFI_STREAM_MORPH ? 2u : 1u) +
                       niffi_skin_geom_arrays(st->attrs);
        for (uint32_t first = 0; first < st->chunks; first += NIFFI_UNIT_CHUNKS, u++) {
            niffi_unit *un = &in->unit[u];
            un->stream = s;
            un->first = first;
            un->count =
                st->chunks - first < NIFFI_UNIT_CHUNKS ? st->chunks - first : NIFFI_UNIT_CHUNKS;
            in->begin[u] = cost;
            cost += per * un->count;
        }
    }
    in->unit_num = count;
    in->cost_total = cost;
    return 1;
}
/* ----------------------------------------------------------------- compile */

niff_compiled_envelope *niff_envelope_compile(const niff_file *f, uint32_t envelope_index,
                                              const niff_eval_opts *opts, niff_error *err)
{
    compile_ctx c;
    niff_compiled_envelope *env = NULL;
    struct niffi_compiled_envelope *in = NULL;
    size_t floats = 0, bytes;
    uint32_t part_num, node_total, k, at, streams = 0;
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
    c.flags = env->opts.flags;
    in->kernels = niffi_skin_kernels_get(env->opts.simd);
    env->simd = in->kernels->level;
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
        if (nt > UINT32_MAX / 2u || part_num < c.env->full_weighted_part_num) goto oom;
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

    /* pass 1: check, give each part its node list */
    at = 0;
    for (k = 0; k < c.env->full_weighted_part_num && !c.failed; k++, at++) {
        parts[at].node = nodes;
        check_fw(&c, k, &parts[at], nodes);
        nodes += 1;
    }
    for (k = 0; k < c.env->weighted_part_num && !c.failed; k++, at++) {
        parts[at].node = nodes;
        check_w(&c, k, &parts[at], nodes);
        nodes += c.env->weighted_part[k].affected_node_num;
    }
    for (k = 0; k < c.env->morph_part_num && !c.failed; k++, at++) {
        parts[at].node = nodes;
        check_m(&c, k, &parts[at], nodes);
        nodes += 2;
    }
    if (c.failed) goto fail;
    for (k = 0; k < part_num; k++) layout_part(&c, &parts[k]);

    /* pass 2: plan the streams (and how each WeightedPart is evaluated) */
    c.wplan = niffi_calloc(&o.allocator, (size_t)c.env->weighted_part_num + 1u, sizeof *c.wplan);
    if (!c.wplan) goto oom;
    for (k = 0; k < part_num && !c.failed; k++) plan_part(&c, &parts[k], &floats, &streams);
    if (c.failed) goto fail;

    /* the compiled buffer, 64-byte aligned, the streams and the slots */
    if (!niffi_mul_size(floats + 2u * ARRAY_ALIGN, sizeof(float), &bytes)) goto oom;
    {
        unsigned char *raw = niffi_arena_alloc_uninit(in->arena, bytes);
        uintptr_t a;
        if (!raw) goto oom;
        a = ((uintptr_t)raw + 63u) & ~(uintptr_t)63u;
        c.buf = (float *)(void *)(raw + (a - (uintptr_t)raw));
    }
    in->stream = niffi_arena_alloc(in->arena, ((size_t)streams + 1u) * sizeof *in->stream);
    in->mat_node = niffi_arena_alloc(in->arena, ((size_t)node_total + 1u) * sizeof *in->mat_node);
    c.slot_store = niffi_arena_alloc(in->arena, ((size_t)node_total + 1u) * sizeof *c.slot_store);
    c.slot_of = niffi_calloc(&o.allocator, (size_t)env->node_num + 1u, sizeof *c.slot_of);
    if (!in->stream || !in->mat_node || !c.slot_store || !c.slot_of) goto oom;
    for (k = 0; k < env->node_num; k++) c.slot_of[k] = NIFF_NONE;

    /* pass 3: copy the data into the streams */
    for (k = 0; k < part_num && !c.failed; k++) {
        if (parts[k].kind == NIFF_TAG_FULL_WEIGHTED_PART)
            fill_fw(&c, k);
        else if (parts[k].kind == NIFF_TAG_WEIGHTED_PART)
            fill_w(&c, k);
        else
            fill_m(&c, k);
    }
    if (c.failed) goto fail;
    if (!make_units(&c)) goto oom;
    /* working space after the results: the node matrices */
    in->mat_at = round_up(c.out_used);
    env->output_floats =
        in->mat_at + (size_t)in->mat_num * (sizeof(niffi_skin_mat) / sizeof(float));
    niffi_free(&o.allocator, c.wplan);
    niffi_free(&o.allocator, c.slot_of);
    return env;
oom:
    fail_at(&c, NIFF_E_OUT_OF_MEMORY, "", "out of memory compiling the envelope");
fail:
    niffi_free(&o.allocator, c.wplan);
    niffi_free(&o.allocator, c.slot_of);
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
