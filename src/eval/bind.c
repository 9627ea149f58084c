/* Bind-pose recovery and the copy spread (include/niff/eval.h, docs/eval.md
 * "Bind pose").
 *
 * Every WeightedPart vertex i is stored once per affected node j, as v_ij in
 * node j's space; in the bind pose B the copies B_j·v_ij coincide. With
 * ṽ = (v, 1) and the mean P_i of a vertex's m copies, the recovery minimises
 *
 *     E = Σ_i Σ_j |B_j·ṽ_ij − P_i|²  =  Σ_i (1/m) Σ_{j<k} |B_j·ṽ_ij − B_k·ṽ_ik|²
 *
 * over all parts of all envelopes at once. E is blind to one transform
 * applied to every B of a group of nodes that share parts, so each group has
 * an anchor that keeps its reference-pose matrix: the node nearest the
 * hierarchy's root. For affine B, E is quadratic in the unknown rows: one
 * symmetric system (4 unknowns per node, 3 right-hand sides, one per row),
 * solved by Cholesky. For rigid B (asked for, or when the copies do not
 * determine an affine map), a spanning tree of pairwise fits from the anchor
 * starts block coordinate descent: each node in turn is refitted onto the
 * mean of the other copies of its vertices. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "niff/eval.h"

#include "eval/fit.h"
#include "util/alloc.h"
#include "util/arena.h"
#include "util/error.h"

/* Larger groups use coordinate descent instead of the dense system (its
 * size grows with the square of this). */
#define DIRECT_MAX_NODES 128u
#define DESCENT_SWEEPS   200
/* The pull towards the reference pose where the copies leave an affine
 * bind matrix open (solve_or_regularise). */
#define REGULARISE 1e-10

/* The per-node copies of one WeightedPart. */
typedef struct copy_part {
    uint32_t node_num, vtx_num;
    uint32_t *node;       /* node ids */
    const niff_vtx **vtx; /* node_num: node j's VtxGroup */
    const float **weight; /* node_num: node j's weights, NULL if unknown */
} copy_part;

typedef struct full_part {
    uint32_t node, vtx_num;
    const niff_vtx *vtx;
} full_part;

typedef struct copy_set {
    const niff_allocator *alloc; /* of the options (NULL: the C library) */
    niffi_arena *arena;
    uint32_t part_num, full_num;
    copy_part *part;
    full_part *full;
} copy_set;

struct niffi_bind_pose {
    niffi_arena *arena;
    niff_allocator allocator; /* frees the result itself */
};

static void set_error(niff_error *err, niff_code code, const char *msg)
{
    niffi_error_set(err, code, 0, 0, "", "%s", msg);
}

static void *alloc_n(niffi_arena *a, size_t n, size_t size)
{
    size_t bytes;
    if (!niffi_mul_size(n ? n : 1, size, &bytes)) return NULL;
    return niffi_arena_alloc(a, bytes);
}

/* ------------------------------------------------------------ the copies */

static int gather_envelope(copy_set *s, const niff_file *f, uint32_t e, niff_error *err)
{
    niff_eval_opts eo;
    memset(&eo, 0, sizeof eo);
    eo.allocator = niffi_allocator_of(s->alloc); /* the caller's, as everything here */
    niff_compiled_envelope *ce = niff_envelope_compile(f, e, &eo, err);
    const niff_envelope *env = &f->envelope_list.envelope[e];
    if (!ce) return -1;
    for (uint32_t k = 0; k < ce->part_num; k++) {
        const niff_eval_part *p = &ce->part[k];
        if (p->kind == NIFF_TAG_FULL_WEIGHTED_PART) {
            uint32_t g = env->full_weighted_part[p->index].full_weighted_vtx_group_index;
            full_part *fp = &s->full[s->full_num];
            if (g >= f->vtx_list.vtx_group_num || p->node_num != 1) continue;
            fp->node = p->node[0];
            fp->vtx_num = p->vtx_num;
            fp->vtx = f->vtx_list.vtx_group[g].vtx;
            s->full_num++;
        } else if (p->kind == NIFF_TAG_WEIGHTED_PART) {
            const niff_weighted_part *wp = &env->weighted_part[p->index];
            copy_part *cp = &s->part[s->part_num];
            cp->node_num = p->node_num;
            cp->vtx_num = p->vtx_num;
            cp->node = alloc_n(s->arena, p->node_num, sizeof *cp->node);
            cp->vtx = alloc_n(s->arena, p->node_num, sizeof *cp->vtx);
            cp->weight = alloc_n(s->arena, p->node_num, sizeof *cp->weight);
            if (!cp->node || !cp->vtx || !cp->weight) {
                niff_envelope_free(ce);
                set_error(err, NIFF_E_OUT_OF_MEMORY, "out of memory recovering the bind pose");
                return -1;
            }
            for (uint32_t j = 0; j < p->node_num; j++) {
                uint32_t g = wp->weight_vtx_group_index[j], w = wp->weight_group_index[j];
                cp->node[j] = p->node[j];
                /* compile checked the group and its length */
                cp->vtx[j] = f->vtx_list.vtx_group[g].vtx;
                cp->weight[j] = NULL;
                if (w < f->weight_list.weight_group_num &&
                    f->weight_list.weight_group[w].weight_num >= p->vtx_num)
                    cp->weight[j] = f->weight_list.weight_group[w].weight;
            }
            s->part_num++;
        }
    }
    niff_envelope_free(ce);
    return 0;
}

/* The WeightedParts and FullWeightedParts of every envelope, checked by
 * niff_envelope_compile. Returns 0 or -1 (*err set). */
static int gather(copy_set *s, const niff_file *f, const niff_allocator *alloc, niff_error *err)
{
    uint32_t parts = 0, fulls = 0;
    memset(s, 0, sizeof *s);
    s->alloc = alloc;
    for (uint32_t e = 0; e < f->envelope_list.envelope_num; e++) {
        parts += f->envelope_list.envelope[e].weighted_part_num;
        fulls += f->envelope_list.envelope[e].full_weighted_part_num;
    }
    s->arena = niffi_arena_new(SIZE_MAX, alloc);
    if (s->arena) {
        s->part = alloc_n(s->arena, parts, sizeof *s->part);
        s->full = alloc_n(s->arena, fulls, sizeof *s->full);
    }
    if (!s->arena || !s->part || !s->full) {
        set_error(err, NIFF_E_OUT_OF_MEMORY, "out of memory recovering the bind pose");
        return -1;
    }
    for (uint32_t e = 0; e < f->envelope_list.envelope_num; e++)
        if (gather_envelope(s, f, e, err) != 0) return -1;
    return 0;
}

static void vtx_vec(const niff_vtx *v, double out[3])
{
    out[0] = v->x_coordinate, out[1] = v->y_coordinate, out[2] = v->z_coordinate;
}

static void mat_point(const niff_mat34 *m, const double p[3], double out[3])
{
    for (int r = 0; r < 3; r++)
        out[r] = m->m[r][0] * p[0] + m->m[r][1] * p[1] + m->m[r][2] * p[2] + m->m[r][3];
}

static double dist3(const double a[3], const double b[3])
{
    double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

static void grow_box(double lo[3], double hi[3], const double p[3])
{
    for (int k = 0; k < 3; k++) {
        if (p[k] < lo[k]) lo[k] = p[k];
        if (p[k] > hi[k]) hi[k] = p[k];
    }
}

/* The spread of the copies of s under `world`; node_rms (node_num, may be
 * NULL) gets each node's RMS distance from the mean of the other copies. */
static void spread_of(const copy_set *s, const niff_mat34 *world, uint32_t node_num,
                      niff_copy_spread *out, double *node_rms, uint64_t *node_count)
{
    double sum = 0.0, wsum = 0.0, lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL},
           hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL}, p[3], v[3];
    memset(out, 0, sizeof *out);
    if (node_rms)
        for (uint32_t n = 0; n < node_num; n++) node_rms[n] = 0.0, node_count[n] = 0;
    for (uint32_t k = 0; k < s->full_num; k++)
        for (uint32_t i = 0; i < s->full[k].vtx_num; i++) {
            vtx_vec(&s->full[k].vtx[i], v);
            mat_point(&world[s->full[k].node], v, p);
            grow_box(lo, hi, p);
        }
    for (uint32_t k = 0; k < s->part_num; k++) {
        const copy_part *cp = &s->part[k];
        for (uint32_t i = 0; i < cp->vtx_num; i++) {
            double mean[3] = {0, 0, 0}, pa[3], pb[3];
            for (uint32_t a = 0; a < cp->node_num; a++) {
                vtx_vec(&cp->vtx[a][i], v);
                mat_point(&world[cp->node[a]], v, pa);
                grow_box(lo, hi, pa);
                for (int c = 0; c < 3; c++) mean[c] += pa[c];
                for (uint32_t b = a + 1; b < cp->node_num; b++) {
                    double d;
                    vtx_vec(&cp->vtx[b][i], v);
                    mat_point(&world[cp->node[b]], v, pb);
                    d = dist3(pa, pb);
                    out->pair_num++;
                    sum += d * d;
                    if (d > out->max) out->max = d;
                    if (cp->weight[a] && cp->weight[b] && cp->weight[a][i] > 0.0f &&
                        cp->weight[b][i] > 0.0f) {
                        out->weighted_pair_num++;
                        wsum += d * d;
                        if (d > out->weighted_max) out->weighted_max = d;
                    }
                }
            }
            if (!node_rms || cp->node_num < 2) continue;
            for (uint32_t a = 0; a < cp->node_num; a++) {
                double others[3];
                vtx_vec(&cp->vtx[a][i], v);
                mat_point(&world[cp->node[a]], v, pa);
                for (int c = 0; c < 3; c++)
                    others[c] = (mean[c] - pa[c]) / (double)(cp->node_num - 1);
                double d = dist3(pa, others);
                node_rms[cp->node[a]] += d * d;
                node_count[cp->node[a]]++;
            }
        }
    }
    if (out->pair_num) out->rms = sqrt(sum / (double)out->pair_num);
    if (out->weighted_pair_num) out->weighted_rms = sqrt(wsum / (double)out->weighted_pair_num);
    if (lo[0] <= hi[0]) {
        double d[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
        out->model_size = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    }
    if (out->model_size > 0.0) {
        out->max_relative = out->max / out->model_size;
        out->rms_relative = out->rms / out->model_size;
    }
    if (node_rms)
        for (uint32_t n = 0; n < node_num; n++)
            if (node_count[n]) node_rms[n] = sqrt(node_rms[n] / (double)node_count[n]);
}

int niff_copy_spread_measure(const niff_file *f, const niff_mat34 *world,
                             const niff_copy_spread_opts *opts, niff_copy_spread *out,
                             niff_error *err)
{
    copy_set s;
    niffi_error_clear(err);
    if (!f || !world || !out) {
        set_error(err, NIFF_E_INVALID_ARGUMENT, "no file, matrices or result");
        return -1;
    }
    niffi_limit limit;
    niff_allocator a =
        niffi_limit_begin(&limit, opts ? &opts->allocator : NULL, opts ? opts->max_alloc : 0);
    if (gather(&s, f, &a, err) != 0) {
        niffi_arena_free(s.arena);
        if (niffi_limit_over(&limit))
            set_error(err, NIFF_E_LIMIT_ALLOC,
                      "the measure would request more than max_alloc bytes");
        return -1;
    }
    spread_of(&s, world, niff_node_num(f), out, NULL, NULL);
    niffi_arena_free(s.arena);
    return 0;
}

/* --------------------------------------------------------------- recovery */

typedef struct solver {
    const copy_set *s;
    uint32_t node_num;
    niffi_aff *b;      /* node_num: the current bind matrices */
    uint32_t *group;   /* node_num: union-find parent, then the group's anchor */
    uint32_t *unknown; /* node_num: index among the group's unknowns, or NIFF_NONE */
    unsigned char *in; /* node_num: in a WeightedPart with another node */
    /* scratch for one node's pooled pairs */
    double *src, *dst; /* pool x 3 */
    size_t pool;
} solver;

static uint32_t find_root(uint32_t *up, uint32_t x)
{
    while (up[x] != x) {
        up[x] = up[up[x]];
        x = up[x];
    }
    return x;
}

static uint32_t depth_of(const niff_pose *pose, uint32_t node)
{
    uint32_t d = 0;
    while (pose->parent[node] != NIFF_NONE && d < pose->node_num) {
        node = pose->parent[node];
        d++;
    }
    return d;
}

/* Groups of nodes sharing parts, each with its anchor in group[]. */
static void find_groups(solver *sv, const niff_pose *pose, uint32_t *best_depth)
{
    const copy_set *s = sv->s;
    uint32_t n = sv->node_num;
    for (uint32_t i = 0; i < n; i++) sv->group[i] = i, sv->in[i] = 0;
    for (uint32_t k = 0; k < s->part_num; k++) {
        const copy_part *cp = &s->part[k];
        if (cp->vtx_num == 0 || cp->node_num < 2) continue;
        for (uint32_t j = 0; j < cp->node_num; j++) {
            uint32_t a = find_root(sv->group, cp->node[0]), b = find_root(sv->group, cp->node[j]);
            sv->in[cp->node[j]] = 1;
            if (a != b) sv->group[b] = a;
        }
    }
    /* per root: the member nearest the hierarchy's root, lowest id first */
    uint32_t *best = sv->unknown;
    for (uint32_t i = 0; i < n; i++) best[i] = NIFF_NONE;
    for (uint32_t i = 0; i < n; i++) {
        uint32_t r, d;
        if (!sv->in[i]) continue;
        r = find_root(sv->group, i);
        d = depth_of(pose, i);
        if (best[r] == NIFF_NONE || d < best_depth[r]) {
            best[r] = i;
            best_depth[r] = d;
        }
    }
    for (uint32_t i = 0; i < n; i++)
        if (sv->in[i]) sv->group[i] = find_root(sv->group, i);
    for (uint32_t i = 0; i < n; i++)
        if (sv->in[i]) sv->group[i] = best[sv->group[i]];
}

static void to_double(niffi_aff *out, const niff_mat34 *m)
{
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 4; c++) out->m[r][c] = m->m[r][c];
}

/* The copy of vertex i of slot j of part cp, in node space, homogeneous. */
static void local4(const copy_part *cp, uint32_t j, uint32_t i, double out[4])
{
    vtx_vec(&cp->vtx[j][i], out);
    out[3] = 1.0;
}

/* Solves the normal equations a·x = rhs (dim unknowns, 3 right-hand sides)
 * of the group of `anchor`. Where the copies leave directions open (a node
 * whose shared vertices lie in a plane, on a line, or are too few to fix an
 * affine map: weight pruning makes such parts), a plain solve is singular;
 * then the system is scaled to a unit diagonal (translations and linear
 * terms differ by the model size squared) and each scaled unknown is drawn
 * towards the reference pose's with the weight REGULARISE. Any solution that
 * makes the copies coincide reproduces every vertex, so the pull only picks
 * one of them, the one nearest the reference pose; it costs the data about
 * sqrt(REGULARISE) of the distance to that pose. Returns 1, 0 when still
 * singular, -1 out of memory. */
static int solve_or_regularise(solver *sv, uint32_t anchor, double *a, double *rhs, size_t dim)
{
    const copy_set *s = sv->s;
    size_t bytes;
    if (!niffi_mul_size(dim * dim, sizeof *a, &bytes)) return -1;
    double *a0 = niffi_malloc(s->alloc, bytes ? bytes : 1);
    double *r0 = niffi_calloc(s->alloc, dim ? dim * 3u : 1, sizeof *r0);
    double *scale = niffi_calloc(s->alloc, dim ? dim : 1, sizeof *scale);
    if (!a0 || !r0 || !scale) {
        niffi_free(s->alloc, a0);
        niffi_free(s->alloc, r0);
        niffi_free(s->alloc, scale);
        return -1;
    }
    memcpy(a0, a, bytes);
    memcpy(r0, rhs, dim * 3u * sizeof *rhs);
    int ok = niffi_solve_spd(a, rhs, dim, 3);
    if (!ok) {
        double biggest = 0.0;
        memcpy(a, a0, bytes);
        memcpy(rhs, r0, dim * 3u * sizeof *rhs);
        for (size_t k = 0; k < dim; k++)
            if (a[k * dim + k] > biggest) biggest = a[k * dim + k];
        for (size_t k = 0; k < dim; k++) {
            double d = a[k * dim + k];
            scale[k] = 1.0 / sqrt(d > 1e-12 * biggest && d > 0.0 ? d : 1e-12 * biggest + 1e-300);
        }
        for (size_t i = 0; i < dim; i++) {
            for (size_t j = 0; j < dim; j++) a[i * dim + j] *= scale[i] * scale[j];
            for (size_t row = 0; row < 3; row++) rhs[i * 3u + row] *= scale[i];
        }
        for (uint32_t n = 0; n < sv->node_num; n++) {
            uint32_t u = sv->unknown[n];
            if (u == NIFF_NONE || sv->group[n] != anchor) continue;
            for (uint32_t c = 0; c < 4; c++) {
                size_t k = u * 4u + c;
                a[k * dim + k] += REGULARISE;
                for (uint32_t row = 0; row < 3; row++)
                    rhs[k * 3u + row] += REGULARISE * sv->b[n].m[row][c] / scale[k];
            }
        }
        ok = niffi_solve_spd(a, rhs, dim, 3);
        for (size_t k = 0; ok && k < dim; k++)
            for (size_t row = 0; row < 3; row++) rhs[k * 3u + row] *= scale[k];
    }
    niffi_free(s->alloc, a0);
    niffi_free(s->alloc, r0);
    niffi_free(s->alloc, scale);
    return ok;
}

/* Affine: the normal equations of E for the group of `anchor`, solved.
 * Returns 1, 0 when singular (the copies do not determine the matrices), -1
 * out of memory. */
static int solve_affine(solver *sv, uint32_t anchor, uint32_t unknowns)
{
    const copy_set *s = sv->s;
    size_t dim = (size_t)unknowns * 4u, bytes;
    double *a, *rhs;
    if (!niffi_mul_size(dim * dim, sizeof *a, &bytes)) return -1;
    a = niffi_calloc(s->alloc, 1, bytes);
    rhs = niffi_calloc(s->alloc, dim * 3u, sizeof *rhs);
    if (!a || !rhs) {
        niffi_free(s->alloc, a);
        niffi_free(s->alloc, rhs);
        return -1;
    }
    for (uint32_t k = 0; k < s->part_num; k++) {
        const copy_part *cp = &s->part[k];
        if (cp->node_num < 2 || sv->group[cp->node[0]] != anchor || !sv->in[cp->node[0]]) continue;
        double c = 1.0 / (double)cp->node_num;
        for (uint32_t i = 0; i < cp->vtx_num; i++)
            for (uint32_t ja = 0; ja < cp->node_num; ja++)
                for (uint32_t jb = ja + 1; jb < cp->node_num; jb++) {
                    uint32_t slot[2] = {ja, jb};
                    double x[2][4], sign[2] = {1.0, -1.0};
                    local4(cp, ja, i, x[0]);
                    local4(cp, jb, i, x[1]);
                    for (int p = 0; p < 2; p++) {
                        uint32_t up = sv->unknown[cp->node[slot[p]]];
                        if (up == NIFF_NONE) continue;
                        for (int q = 0; q < 2; q++) {
                            uint32_t nq = cp->node[slot[q]], uq = sv->unknown[nq];
                            double sc = c * sign[p] * sign[q];
                            if (uq != NIFF_NONE) {
                                for (int r = 0; r < 4; r++)
                                    for (int t = 0; t < 4; t++)
                                        a[(up * 4u + (uint32_t)r) * dim + uq * 4u + (uint32_t)t] +=
                                            sc * x[p][r] * x[q][t];
                            } else {
                                /* a known matrix: its term moves to the right */
                                for (int row = 0; row < 3; row++) {
                                    const double *bk = sv->b[nq].m[row];
                                    double known =
                                        bk[0] * x[q][0] + bk[1] * x[q][1] + bk[2] * x[q][2] + bk[3];
                                    for (int r = 0; r < 4; r++)
                                        rhs[(up * 4u + (uint32_t)r) * 3u + (uint32_t)row] -=
                                            sc * x[p][r] * known;
                                }
                            }
                        }
                    }
                }
    }
    int ok = solve_or_regularise(sv, anchor, a, rhs, dim);
    if (ok < 0) {
        niffi_free(s->alloc, a);
        niffi_free(s->alloc, rhs);
        return -1;
    }
    if (ok)
        for (uint32_t n = 0; n < sv->node_num; n++) {
            uint32_t u = sv->unknown[n];
            if (u == NIFF_NONE || sv->group[n] != anchor) continue;
            for (int row = 0; row < 3; row++)
                for (int c = 0; c < 4; c++)
                    sv->b[n].m[row][c] = rhs[(u * 4u + (uint32_t)c) * 3u + (uint32_t)row];
        }
    niffi_free(s->alloc, a);
    niffi_free(s->alloc, rhs);
    return ok;
}

/* Pools, for node n, its copies (src) and the mean of the other copies of
 * the same vertices under the current matrices (dst), over the parts it
 * shares with nodes for which known[] is set (NULL: all). Returns the count. */
static size_t pool_node(solver *sv, uint32_t n, const unsigned char *known)
{
    const copy_set *s = sv->s;
    size_t m = 0;
    for (uint32_t k = 0; k < s->part_num; k++) {
        const copy_part *cp = &s->part[k];
        for (uint32_t j = 0; j < cp->node_num; j++) {
            if (cp->node[j] != n) continue;
            for (uint32_t i = 0; i < cp->vtx_num && m < sv->pool; i++) {
                double sum[3] = {0, 0, 0}, v[4], p[3];
                uint32_t others = 0;
                for (uint32_t o = 0; o < cp->node_num; o++) {
                    uint32_t no = cp->node[o];
                    if (o == j || (known && !known[no])) continue;
                    local4(cp, o, i, v);
                    niffi_aff_point(&sv->b[no], v, p);
                    for (int c = 0; c < 3; c++) sum[c] += p[c];
                    others++;
                }
                if (!others) continue;
                vtx_vec(&cp->vtx[j][i], &sv->src[3 * m]);
                for (int c = 0; c < 3; c++) sv->dst[3 * m + (size_t)c] = sum[c] / (double)others;
                m++;
            }
        }
    }
    return m;
}

static void fit_node(solver *sv, uint32_t n, size_t m, int rigid)
{
    niffi_aff out;
    if (!rigid && niffi_fit_affine(m, sv->src, sv->dst, NULL, &out)) {
        sv->b[n] = out;
        return;
    }
    if (niffi_fit_rigid(m, sv->src, sv->dst, NULL, &out)) sv->b[n] = out;
}

/* Spanning-tree start, then block coordinate descent on E. Returns -1 when
 * out of memory. */
static int solve_descent(solver *sv, uint32_t anchor, int rigid)
{
    unsigned char *known = niffi_calloc(sv->s->alloc, sv->node_num ? sv->node_num : 1, 1);
    if (!known) return -1;
    known[anchor] = 1;
    /* start: repeatedly place the unknown node with the most copies shared
     * with placed ones, by a fit onto them */
    for (;;) {
        uint32_t best = NIFF_NONE;
        size_t best_m = 0;
        for (uint32_t n = 0; n < sv->node_num; n++) {
            if (known[n] || !sv->in[n] || sv->group[n] != anchor) continue;
            size_t m = pool_node(sv, n, known);
            if (m > best_m) best = n, best_m = m;
        }
        if (best == NIFF_NONE) break;
        fit_node(sv, best, pool_node(sv, best, known), rigid);
        known[best] = 1;
    }
    for (int sweep = 0; sweep < DESCENT_SWEEPS; sweep++) {
        double change = 0.0;
        for (uint32_t n = 0; n < sv->node_num; n++) {
            niffi_aff before;
            if (n == anchor || !sv->in[n] || sv->group[n] != anchor) continue;
            before = sv->b[n];
            fit_node(sv, n, pool_node(sv, n, NULL), rigid);
            for (int r = 0; r < 3; r++)
                for (int c = 0; c < 4; c++) {
                    double d = fabs(sv->b[n].m[r][c] - before.m[r][c]);
                    if (d > change) change = d;
                }
        }
        if (!(change > 1e-13)) break;
    }
    niffi_free(sv->s->alloc, known);
    return 0;
}

void niff_bind_pose_free(niff_bind_pose *b)
{
    if (!b) return;
    niff_allocator a = b->internal_ ? b->internal_->allocator : niffi_allocator_of(NULL);
    if (b->internal_) niffi_arena_free(b->internal_->arena);
    niffi_free(&a, b->internal_);
    niffi_free(&a, b);
}

/* Fills b from the pose and the copies, with working memory from arena;
 * returns 0 or -1 (out of memory). */
static int recover(niff_bind_pose *b, const copy_set *s, niffi_arena *arena, const niff_pose *pose,
                   int rigid)
{
    uint32_t n = b->node_num;
    size_t pool = 0;
    solver sv;
    int rc = 0;
    memset(&sv, 0, sizeof sv);
    sv.s = s;
    sv.node_num = n;
    for (uint32_t k = 0; k < s->part_num; k++) pool += s->part[k].vtx_num;
    sv.pool = pool;
    sv.b = alloc_n(arena, n, sizeof *sv.b);
    sv.group = alloc_n(arena, n, sizeof *sv.group);
    sv.unknown = alloc_n(arena, n, sizeof *sv.unknown);
    sv.in = alloc_n(arena, n, 1);
    sv.src = alloc_n(arena, pool, 3 * sizeof *sv.src);
    sv.dst = alloc_n(arena, pool, 3 * sizeof *sv.dst);
    uint32_t *depth = alloc_n(arena, n, sizeof *depth);
    if (!sv.b || !sv.group || !sv.unknown || !sv.in || !sv.src || !sv.dst || !depth) return -1;
    for (uint32_t i = 0; i < n; i++) to_double(&sv.b[i], &pose->world[i]);
    find_groups(&sv, pose, depth);
    for (uint32_t i = 0; i < n; i++) {
        b->source[i] = NIFF_BIND_SOURCE_POSE;
        b->anchor[i] = NIFF_NONE;
        if (!sv.in[i]) continue;
        b->anchor[i] = sv.group[i];
        b->source[i] = sv.group[i] == i ? NIFF_BIND_SOURCE_ANCHOR
                       : rigid          ? NIFF_BIND_SOURCE_RIGID
                                        : NIFF_BIND_SOURCE_AFFINE;
    }
    for (uint32_t anchor = 0; anchor < n && rc == 0; anchor++) {
        uint32_t unknowns = 0;
        if (!sv.in[anchor] || sv.group[anchor] != anchor) continue;
        for (uint32_t i = 0; i < n; i++) {
            sv.unknown[i] = NIFF_NONE;
            if (sv.in[i] && sv.group[i] == anchor && i != anchor) sv.unknown[i] = unknowns++;
        }
        int solved = 0;
        if (!rigid && unknowns <= DIRECT_MAX_NODES) {
            solved = solve_affine(&sv, anchor, unknowns);
            if (solved < 0) return -1;
        }
        if (!solved) {
            /* the copies leave an affine map open: fit rotations instead */
            int group_rigid = rigid || unknowns <= DIRECT_MAX_NODES;
            if (solve_descent(&sv, anchor, group_rigid) != 0) return -1;
            if (group_rigid)
                for (uint32_t i = 0; i < n; i++)
                    if (sv.unknown[i] != NIFF_NONE) b->source[i] = NIFF_BIND_SOURCE_RIGID;
        }
    }
    for (uint32_t i = 0; i < n; i++)
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 4; c++) b->world[i].m[r][c] = (float)sv.b[i].m[r][c];
    return rc;
}

niff_bind_pose *niff_bind_pose_recover(const niff_file *f, const niff_bind_opts *opts,
                                       niff_error *err)
{
    niff_bind_opts o;
    niff_bind_pose *b = NULL;
    niff_pose *pose = NULL;
    const niff_pose *ref;
    copy_set s;
    uint64_t *count = NULL;
    memset(&s, 0, sizeof s);
    niffi_error_clear(err);
    if (!f) {
        set_error(err, NIFF_E_INVALID_ARGUMENT, "no file");
        return NULL;
    }
    memset(&o, 0, sizeof o);
    if (opts) o = *opts;
    const niff_allocator *alloc = &o.pose.allocator;
    if (o.reference && (o.reference->file != f || o.reference->node_num != niff_node_num(f))) {
        set_error(err, NIFF_E_INVALID_ARGUMENT, "the reference pose is not one of this file");
        return NULL;
    }
    if (gather(&s, f, alloc, err) != 0) goto fail;
    ref = o.reference;
    if (!ref) {
        pose = niff_pose_create(f, &o.pose, err);
        if (!pose) goto fail;
        niff_pose_set_time(pose, o.frame);
        niff_pose_update(pose);
        ref = pose;
    }
    b = niffi_calloc(alloc, 1, sizeof *b);
    if (b && (b->internal_ = niffi_calloc(alloc, 1, sizeof *b->internal_)) != NULL)
        b->internal_->allocator = *alloc;
    if (!b || !b->internal_ || !(b->internal_->arena = niffi_arena_new(SIZE_MAX, alloc))) {
        /* b without internal_ is freed with the C library: free it here */
        if (b && !b->internal_) niffi_free(alloc, b), b = NULL;
        goto oom;
    }
    b->node_num = ref->node_num;
    b->world = alloc_n(b->internal_->arena, b->node_num, sizeof *b->world);
    b->source = alloc_n(b->internal_->arena, b->node_num, sizeof *b->source);
    b->anchor = alloc_n(b->internal_->arena, b->node_num, sizeof *b->anchor);
    b->node_rms = alloc_n(b->internal_->arena, b->node_num, sizeof *b->node_rms);
    count = niffi_calloc(alloc, b->node_num ? b->node_num : 1, sizeof *count);
    if (!b->world || !b->source || !b->anchor || !b->node_rms || !count) goto oom;
    if (recover(b, &s, s.arena, ref, (o.flags & NIFF_BIND_RIGID) != 0) != 0) goto oom;
    spread_of(&s, ref->world, b->node_num, &b->reference, NULL, NULL);
    spread_of(&s, b->world, b->node_num, &b->spread, b->node_rms, count);
    niffi_free(alloc, count);
    niff_pose_free(pose);
    niffi_arena_free(s.arena);
    return b;
oom:
    set_error(err, NIFF_E_OUT_OF_MEMORY, "out of memory recovering the bind pose");
fail:
    niffi_free(alloc, count);
    niff_bind_pose_free(b);
    niff_pose_free(pose);
    niffi_arena_free(s.arena);
    return NULL;
}
