/* glTF export: meshes, skins and morph targets.
 *
 * A TriGroup mesh hangs on its Obj's node, positions in the Obj's space.
 * An Envelope or ClusterShape mesh is skinned: one root node holds it, its
 * joints are the nodes of its parts, and its positions are the bind-space
 * positions under the bind pose B (c->bind): B_j · v for a vertex of one
 * node j, Σ ŵ_j · B_j · v_j (ŵ the weights renormalised to sum 1) for a
 * WeightedPart vertex whose copy in node j's space is v_j. Its glTF weights
 * are the stored w_j where they sum to S < 1 (niff pose gives Σ w_j·W_j·v_j,
 * short of the full weight), the rest 1 − S on the skin's weight sink: a
 * joint under the common root whose inverse bind matrix is zero, so its
 * joint matrix takes every vertex to the origin, the part of the sum the
 * stored weights leave out. Weights above 1 are renormalised (glTF has no
 * negative weight). MorphPart tables and TriGroup shape keys are morph
 * targets; their weights are animated. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "convert/gltf_internal.h"
#include "rules/rules.h"

#define MAX_INFLUENCES 8
/* A WeightedPart vertex whose weights sum to less than 1 − this keeps them,
 * the rest on the weight sink (docs/decisions.md "Weights that do not sum to
 * 100 %"); float rounding stays below it. */
#define SHORT_SUM 1e-6
/* An envelope whose copies stay further apart than this times the model
 * size in the bind pose is baked (docs/decisions.md): a skin would leave
 * its vertices about that far from niff pose. */
#define BAKE_MISFIT 1e-5

typedef struct mesh_arrays {
    float *pos, *nrm, *col, *uv;
    uint32_t *joints;       /* 8 per vertex */
    float *weights;         /* 8 per vertex */
    uint32_t influence_num; /* 4 or 8 */
    uint32_t target_num;
    float **target_pos, **target_nrm; /* target_num arrays of 3 * vtx_num */
    float *default_weights;           /* target_num */
} mesh_arrays;

static void arrays_free(gltf_ctx *c, mesh_arrays *a)
{
    niffi_free(GA(c), a->pos);
    niffi_free(GA(c), a->nrm);
    niffi_free(GA(c), a->col);
    niffi_free(GA(c), a->uv);
    niffi_free(GA(c), a->joints);
    niffi_free(GA(c), a->weights);
    for (uint32_t t = 0; t < a->target_num && a->target_pos; t++) {
        niffi_free(GA(c), a->target_pos[t]);
        if (a->target_nrm) niffi_free(GA(c), a->target_nrm[t]);
    }
    niffi_free(GA(c), a->target_pos);
    niffi_free(GA(c), a->target_nrm);
    niffi_free(GA(c), a->default_weights);
}

static void unit_or_z(gltf_ctx *c, float *n)
{
    double len = sqrt((double)n[0] * n[0] + (double)n[1] * n[1] + (double)n[2] * n[2]);
    if (len > 1e-20 && isfinite(len)) {
        for (int i = 0; i < 3; i++) n[i] = (float)(n[i] / len);
    } else {
        n[0] = n[1] = 0;
        n[2] = 1;
        c->zero_normals++;
    }
}

static float clamp01(float v)
{
    return v > 0 ? (v < 1 ? v : 1) : 0;
}

/* ------------------------------------------------------------ skinning */

typedef struct influence {
    uint32_t joint;
    float weight;
} influence;

static int by_weight(const void *a, const void *b)
{
    const influence *x = a, *y = b;
    if (x->weight != y->weight) return x->weight > y->weight ? -1 : 1;
    return x->joint < y->joint ? -1 : x->joint > y->joint;
}

/* Bind-space position and normal of vertex v and its influences. */
/* The sum of the usable weights of vertex x of WeightedPart p. */
static double weight_total(const niff_view_part *p, uint32_t x)
{
    double total = 0;
    for (uint32_t j = 0; j < p->node_num; j++) {
        float w = p->weight[(size_t)j * p->vtx_num + x];
        if (w > 0 && isfinite(w)) total += w;
    }
    return total;
}

/* 1 when a WeightedPart vertex of m keeps weights short of 1 (the skin then
 * needs its weight sink). */
static int needs_sink(const niff_view_mesh *m)
{
    for (uint32_t v = 0; v < m->vtx_num; v++) {
        const niff_view_part *p = &m->part[m->vtx_part[v]];
        if (p->kind != NIFF_TAG_WEIGHTED_PART || p->node_num < 2) continue;
        double total = weight_total(p, m->vtx_index[v]);
        if (total > 0 && total < 1 - SHORT_SUM) return 1;
    }
    return 0;
}

/* Bind-space position and normal of vertex v and its influences; sink: the
 * skin's weight sink joint, or NIFF_NONE. */
static void bind_vertex(gltf_ctx *c, const niff_view_mesh *m, uint32_t v, const uint32_t *joint_of,
                        uint32_t sink, mesh_arrays *a, uint32_t *clipped)
{
    const niff_view_part *p = &m->part[m->vtx_part[v]];
    uint32_t x = m->vtx_index[v], nv = m->vtx_nv[v];
    float *po = &a->pos[3 * (size_t)v], *no = a->nrm ? &a->nrm[3 * (size_t)v] : NULL;
    uint32_t *jo = &a->joints[MAX_INFLUENCES * (size_t)v];
    float *wo = &a->weights[MAX_INFLUENCES * (size_t)v];
    memset(jo, 0, MAX_INFLUENCES * sizeof *jo);
    memset(wo, 0, MAX_INFLUENCES * sizeof *wo);

    if (p->kind != NIFF_TAG_WEIGHTED_PART || p->node_num < 2) {
        niffi_mat34_point(&c->bind[p->node[0]], &m->position[3 * (size_t)v], po);
        if (no) gltf_normal(&c->bind[p->node[0]], &m->normal[3 * (size_t)v], no);
        jo[0] = joint_of[p->node[0]];
        wo[0] = 1;
        return;
    }
    influence inf[64];
    double total = weight_total(p, x), acc[3] = {0, 0, 0}, nacc[3] = {0, 0, 0};
    uint32_t n = 0;
    for (uint32_t j = 0; j < p->node_num; j++) {
        float w = p->weight[(size_t)j * p->vtx_num + x];
        if (!(w > 0) || !isfinite(w)) continue;
        double wn = w / total;
        float q[3], qn[3];
        niffi_mat34_point(&c->bind[p->node[j]], &p->position[j][3 * (size_t)x], q);
        for (int i = 0; i < 3; i++) acc[i] += wn * q[i];
        if (no && nv != NIFF_NONE && p->normal[j]) {
            gltf_normal(&c->bind[p->node[j]], &p->normal[j][3 * (size_t)nv], qn);
            for (int i = 0; i < 3; i++) nacc[i] += wn * qn[i];
        }
        if (n < 64) {
            inf[n].joint = joint_of[p->node[j]];
            inf[n].weight = (float)wn;
            n++;
        }
    }
    if (total <= 0) { /* no weight at all: the first node holds it */
        niffi_mat34_point(&c->bind[p->node[0]], &p->position[0][3 * (size_t)x], po);
        if (no) gltf_normal(&c->bind[p->node[0]], &m->normal[3 * (size_t)v], no);
        jo[0] = joint_of[p->node[0]];
        wo[0] = 1;
        return;
    }
    for (int i = 0; i < 3; i++) po[i] = (float)acc[i];
    if (no && nv != NIFF_NONE) {
        for (int i = 0; i < 3; i++) no[i] = (float)nacc[i];
    } else if (no) {
        gltf_normal(&c->bind[p->node[0]], &m->normal[3 * (size_t)v], no);
    }
    qsort(inf, n, sizeof *inf, by_weight);
    if (sink != NIFF_NONE && total < 1 - SHORT_SUM && n < MAX_INFLUENCES) {
        /* the stored weights, the rest on the sink (float sums of 1) */
        float sum = 0;
        for (uint32_t k = 0; k < n; k++) {
            jo[k] = inf[k].joint;
            wo[k] = (float)(inf[k].weight * total);
            sum += wo[k];
        }
        jo[n] = sink;
        wo[n] = 1.0f - sum;
        if (n + 1 > 4 && a->influence_num < 8) a->influence_num = 8;
        return;
    }
    if (n > MAX_INFLUENCES) {
        (*clipped)++;
        n = MAX_INFLUENCES;
    }
    double kept = 0;
    for (uint32_t k = 0; k < n; k++) kept += inf[k].weight;
    double rest = 1;
    for (uint32_t k = 0; k < n; k++) {
        jo[k] = inf[k].joint;
        wo[k] = k + 1 < n ? (float)(inf[k].weight / kept) : (float)rest;
        rest -= wo[k];
    }
    if (n > 4 && a->influence_num < 8) a->influence_num = 8;
}

/* ------------------------------------------------------------ morph targets */

static int add_targets(gltf_ctx *c, mesh_arrays *a, uint32_t extra, uint32_t vtx_num, int normals)
{
    uint32_t n = a->target_num + extra;
    /* the three arrays hold exactly target_num: each grows from there */
    size_t pos_cap = a->target_num, nrm_cap = a->target_num, weights_cap = a->target_num;
    if (gltf_grow(c, &a->target_pos, &pos_cap, n, n) != 0 ||
        gltf_grow(c, &a->target_nrm, &nrm_cap, n, n) != 0 ||
        gltf_grow(c, &a->default_weights, &weights_cap, n, n) != 0)
        return -1;
    for (uint32_t t = a->target_num; t < n; t++) {
        a->target_pos[t] = niffi_calloc(GA(c), (size_t)vtx_num * 3 + 1, sizeof(float));
        a->target_nrm[t] =
            normals ? niffi_calloc(GA(c), (size_t)vtx_num * 3 + 1, sizeof(float)) : NULL;
        a->default_weights[t] = 0;
        a->target_num = t + 1;
        if (!a->target_pos[t] || (normals && !a->target_nrm[t])) return -1;
    }
    return 0;
}

/* The weights of a MorphPart's tables (targets first .. first + table_num - 2)
 * at angle `deg`, as niff_envelope_evaluate blends them. */
static void morph_weights(const gltf_ctx *c, uint32_t table_num, float deg, float *w)
{
    uint32_t i0, i1;
    float frac;
    niffi_morph_select(table_num, deg, c->opts.eval.morph_interp == NIFF_MORPH_INTERP_NEAREST,
                       NIFFI_MORPH_FLOAT, &i0, &i1, &frac);
    for (uint32_t t = 0; t + 1 < table_num; t++) w[t] = 0;
    /* table 0 is the mesh itself, table t >= 1 is target t - 1 */
    if (i0 >= 1) w[i0 - 1] = 1 - frac;
    if (frac > 0 && i1 > i0) w[i1 - 1] = frac;
}

static gltf_weights_channel *add_weights(gltf_ctx *c, uint32_t node, uint32_t targets, uint32_t n)
{
    if (gltf_grow(c, &c->weights, &c->weights_cap, (size_t)c->weights_num + 1, 4) != 0) return NULL;
    gltf_weights_channel *w = &c->weights[c->weights_num++];
    w->node = node;
    w->target_num = targets;
    w->sample_num = n;
    w->step = 0;
    w->frame = niffi_malloc(GA(c), (n ? n : 1) * sizeof *w->frame);
    w->weight = niffi_calloc(GA(c), (size_t)n * targets + 1, sizeof *w->weight);
    return w->frame && w->weight ? w : NULL;
}

/* MorphPart targets of a skinned mesh (bind space) and their weights per frame. */
static int morph_targets(gltf_ctx *c, uint32_t mi, mesh_arrays *a, uint32_t node)
{
    const niff_view_mesh *m = &c->view->mesh[mi];
    uint32_t first = a->target_num;
    for (uint32_t p = 0; p < m->part_num; p++) {
        const niff_view_part *part = &m->part[p];
        if (part->kind != NIFF_TAG_MORPH_PART || part->table_num < 2) continue;
        uint32_t base = a->target_num;
        if (add_targets(c, a, part->table_num - 1, m->vtx_num, a->nrm != NULL) != 0) return -1;
        const niff_mat34 *b = &c->bind[part->node[0]];
        for (uint32_t v = 0; v < m->vtx_num; v++) {
            if (m->vtx_part[v] != p) continue;
            uint32_t x = m->vtx_index[v], nv = m->vtx_nv[v];
            float p0[3], n0[3] = {0, 0, 0};
            niffi_mat34_point(b, &part->table_position[0][3 * (size_t)x], p0);
            if (a->nrm && nv != NIFF_NONE && part->table_normal[0])
                gltf_normal(b, &part->table_normal[0][3 * (size_t)nv], n0);
            for (uint32_t t = 1; t < part->table_num; t++) {
                float pt[3], nt[3];
                niffi_mat34_point(b, &part->table_position[t][3 * (size_t)x], pt);
                for (int i = 0; i < 3; i++)
                    a->target_pos[base + t - 1][3 * (size_t)v + i] = pt[i] - p0[i];
                if (a->nrm && nv != NIFF_NONE && part->table_normal[t]) {
                    gltf_normal(b, &part->table_normal[t][3 * (size_t)nv], nt);
                    for (int i = 0; i < 3; i++)
                        a->target_nrm[base + t - 1][3 * (size_t)v + i] = nt[i] - n0[i];
                }
            }
        }
    }
    uint32_t targets = a->target_num - first;
    if (!targets) return 0;
    gltf_weights_channel *w = add_weights(c, node, a->target_num, c->frame_num);
    if (!w) return -1;
    w->step = c->opts.eval.morph_interp == NIFF_MORPH_INTERP_NEAREST;
    for (uint32_t k = 0; k < c->frame_num; k++) {
        w->frame[k] = c->frame[k];
        uint32_t t = first;
        for (uint32_t p = 0; p < m->part_num; p++) {
            const niff_view_part *part = &m->part[p];
            if (part->kind != NIFF_TAG_MORPH_PART || part->table_num < 2) continue;
            float deg = c->morph_angle[mi] ? c->morph_angle[mi][(size_t)k * m->part_num + p] : 0;
            morph_weights(c, part->table_num, deg, &w->weight[(size_t)k * a->target_num + t]);
            t += part->table_num - 1;
        }
    }
    memcpy(a->default_weights, w->weight, a->target_num * sizeof(float));
    return 0;
}

/* Shape keys this many values (keys x vertex components) at most are looked
 * at for a smaller basis (shape_basis); more keep one target per key. */
#define SHAPE_BASIS_MAX_VALUES ((size_t)1 << 22)
/* ... and a basis of more than this many keys is not looked for. */
#define SHAPE_BASIS_MAX_TARGETS 16u
/* A key's weight on a basis key is 0 .. this. */
#define SHAPE_BASIS_MAX_WEIGHT 4.0
/* How far the normals of a key may come out from the basis's (unit normals). */
#define SHAPE_BASIS_NORMAL_TOL 1e-3

/* Key k's offset from key 0 (positions, then normals when `normals`), as
 * the float a morph target holds; exact: in double, the offset to reach. */
static double shape_delta(const niff_view_mesh *m, uint32_t k, size_t i, int normals)
{
    size_t n3 = 3 * (size_t)m->vtx_num;
    if (i < n3) return m->key[k].position[i] - m->key[0].position[i];
    if (!normals || !m->key[k].normal) return 0.0;
    return m->key[k].normal[i - n3] - m->key[0].normal[i - n3];
}

static double exact_delta(const niff_view_mesh *m, uint32_t k, size_t i, int normals)
{
    size_t n3 = 3 * (size_t)m->vtx_num;
    if (i < n3) return (double)m->key[k].position[i] - m->key[0].position[i];
    if (!normals || !m->key[k].normal) return 0.0;
    return (double)m->key[k].normal[i - n3] - m->key[0].normal[i - n3];
}

/* The fewest keys whose offsets from key 0 give every other key's, as
 * morph targets (docs/decisions.md, "Shape keys back as fewer morph
 * targets"): pivoted Gram-Schmidt over the offsets, the key with the largest
 * remainder next, until every remainder is below 1e-6 of the mesh's size
 * (or of a unit normal); then each key's weights by least squares, checked.
 * Writes the chosen keys (ascending) to basis and key k's weights to
 * w[(k - 1) * r ...]; returns r, or 0 when no smaller basis reproduces the
 * keys (one target per key then). */
static uint32_t shape_basis(gltf_ctx *c, const niff_view_mesh *m, int normals, uint32_t *basis,
                            double *w)
{
    uint32_t kn = m->key_num - 1;
    /* the basis and the weights from the positions; the normals then have
     * to follow within SHAPE_BASIS_NORMAL_TOL (renormalised key normals are
     * not linear in the weights) */
    size_t len = 3 * (size_t)m->vtx_num, all = len * (normals ? 2 : 1);
    if (kn < 2 || (size_t)kn * len > SHAPE_BASIS_MAX_VALUES) return 0;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (uint32_t v = 0; v < m->vtx_num; v++)
        for (int i = 0; i < 3; i++) {
            lo[i] = fmin(lo[i], m->key[0].position[3 * (size_t)v + i]);
            hi[i] = fmax(hi[i], m->key[0].position[3 * (size_t)v + i]);
        }
    double size = sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                       (hi[2] - lo[2]) * (hi[2] - lo[2]));
    double eps_p = 1e-6 * (size > 0 && isfinite(size) ? size : 1.0),
           eps_n = SHAPE_BASIS_NORMAL_TOL / 2;
    size_t n3 = 3 * (size_t)m->vtx_num;
    double *res = niffi_malloc(GA(c), (size_t)kn * len * sizeof *res);
    double *q = niffi_malloc(GA(c), len * sizeof *q);
    unsigned char *used = niffi_calloc(GA(c), kn, 1);
    uint32_t r = 0;
    int ok = res && q && used;
    for (uint32_t k = 0; ok && k < kn; k++)
        for (size_t i = 0; i < len; i++) res[(size_t)k * len + i] = shape_delta(m, k + 1, i, 0);
    while (ok && r < kn && r <= SHAPE_BASIS_MAX_TARGETS) {
        uint32_t best = kn;
        double best_norm = 0, worst = 0;
        for (uint32_t k = 0; k < kn; k++) {
            const double *x = &res[(size_t)k * len];
            double n2 = 0, big = 0;
            for (size_t i = 0; i < len; i++) {
                n2 += x[i] * x[i];
                big = fmax(big, fabs(x[i]) / eps_p);
            }
            worst = fmax(worst, big);
            if (!used[k] && n2 > best_norm) best_norm = n2, best = k;
        }
        if (worst <= 1.0 || best == kn) break;
        used[best] = 1;
        basis[r++] = best + 1;
        double l = sqrt(best_norm);
        for (size_t i = 0; i < len; i++) q[i] = res[(size_t)best * len + i] / l;
        for (uint32_t k = 0; k < kn; k++) {
            double *x = &res[(size_t)k * len], d = 0;
            for (size_t i = 0; i < len; i++) d += q[i] * x[i];
            for (size_t i = 0; i < len; i++) x[i] -= d * q[i];
        }
    }
    niffi_free(GA(c), res);
    niffi_free(GA(c), q);
    niffi_free(GA(c), used);
    if (!ok || r == 0 || r >= kn || r > SHAPE_BASIS_MAX_TARGETS) return 0;
    for (uint32_t i = 1; i < r; i++) /* targets in key order */
        for (uint32_t j = i; j > 0 && basis[j - 1] > basis[j]; j--) {
            uint32_t t = basis[j];
            basis[j] = basis[j - 1], basis[j - 1] = t;
        }
    /* weights: the normal equations G w = b over the chosen offsets (G once) */
    size_t rc = (size_t)r + 1;
    double *gram = niffi_malloc(GA(c), (size_t)r * r * sizeof *gram);
    double *g = niffi_malloc(GA(c), (size_t)r * rc * sizeof *g);
    int fit = gram && g;
    for (uint32_t a = 0; fit && a < r; a++)
        for (uint32_t b = 0; b < r; b++) {
            double d = 0;
            for (size_t i = 0; i < len; i++)
                d += shape_delta(m, basis[a], i, 0) * shape_delta(m, basis[b], i, 0);
            gram[(size_t)a * r + b] = d;
        }
    for (uint32_t k = 1; fit && k <= kn; k++) {
        for (uint32_t a = 0; a < r; a++) {
            double d = 0;
            for (size_t i = 0; i < len; i++)
                d += shape_delta(m, basis[a], i, 0) * shape_delta(m, k, i, 0);
            memcpy(&g[(size_t)a * rc], &gram[(size_t)a * r], r * sizeof *g);
            g[(size_t)a * rc + r] = d;
        }
        for (uint32_t col = 0; fit && col < r; col++) { /* elimination, partial pivoting */
            uint32_t piv = col;
            for (uint32_t a = col + 1; a < r; a++)
                if (fabs(g[(size_t)a * rc + col]) > fabs(g[(size_t)piv * rc + col])) piv = a;
            if (!(fabs(g[(size_t)piv * rc + col]) > 0)) fit = 0;
            for (uint32_t b = 0; fit && b <= r; b++) {
                double t = g[(size_t)col * rc + b];
                g[(size_t)col * rc + b] = g[(size_t)piv * rc + b];
                g[(size_t)piv * rc + b] = t;
            }
            for (uint32_t a = col + 1; fit && a < r; a++) {
                double f = g[(size_t)a * rc + col] / g[(size_t)col * rc + col];
                for (uint32_t b = col; b <= r; b++)
                    g[(size_t)a * rc + b] -= f * g[(size_t)col * rc + b];
            }
        }
        double *wk = &w[(size_t)(k - 1) * r];
        for (uint32_t a = r; fit && a-- > 0;) {
            double x = g[(size_t)a * rc + r];
            for (uint32_t b = a + 1; b < r; b++) x -= g[(size_t)a * rc + b] * wk[b];
            wk[a] = x / g[(size_t)a * rc + a];
        }
        /* the float weights and targets must give the key back; weights are
         * blend shapes' (not below 0: Assimp drops negative ones; not far
         * beyond 1, which would only amplify the targets' rounding) */
        for (uint32_t a = 0; fit && a < r; a++)
            if (!(wk[a] >= -1e-6 && wk[a] <= SHAPE_BASIS_MAX_WEIGHT)) fit = 0;
        for (size_t i = 0; fit && i < all; i++) {
            double x = 0;
            for (uint32_t a = 0; a < r; a++)
                x += (double)(float)wk[a] * shape_delta(m, basis[a], i, normals);
            if (!(fabs(x - exact_delta(m, k, i, normals)) <= 2 * (i < n3 ? eps_p : eps_n))) fit = 0;
        }
    }
    niffi_free(GA(c), gram);
    niffi_free(GA(c), g);
    return fit ? r : 0;
}

/* TriGroup shape keys: targets relative to key 0, the fewest keys that
 * give all the others (shape_basis), else one target per key, one-hot. */
static int shape_targets(gltf_ctx *c, const niff_view_mesh *m, mesh_arrays *a, uint32_t node)
{
    if (m->key_num < 2) return 0;
    int nrm = a->nrm && m->key[0].normal;
    uint32_t *basis = niffi_malloc(GA(c), m->key_num * sizeof *basis);
    double *bw =
        niffi_malloc(GA(c), (size_t)m->key_num * (SHAPE_BASIS_MAX_TARGETS + 1) * sizeof *bw);
    if (!basis || !bw) {
        niffi_free(GA(c), basis);
        niffi_free(GA(c), bw);
        return -1;
    }
    uint32_t r = shape_basis(c, m, nrm, basis, bw);
    if (r > 0) {
        uint32_t base = a->target_num;
        int ok = add_targets(c, a, r, m->vtx_num, nrm) == 0;
        for (uint32_t t = 0; ok && t < r; t++)
            for (size_t i = 0; i < 3 * (size_t)m->vtx_num; i++) {
                a->target_pos[base + t][i] = m->key[basis[t]].position[i] - m->key[0].position[i];
                if (nrm && m->key[basis[t]].normal)
                    a->target_nrm[base + t][i] = m->key[basis[t]].normal[i] - m->key[0].normal[i];
            }
        gltf_weights_channel *w = ok ? add_weights(c, node, a->target_num, m->key_num) : NULL;
        for (uint32_t k = 0; w && k < m->key_num; k++) {
            w->frame[k] = m->key[k].frame;
            for (uint32_t t = 0; k >= 1 && t < r; t++)
                w->weight[(size_t)k * a->target_num + base + t] =
                    (float)bw[(size_t)(k - 1) * r + t];
        }
        niffi_free(GA(c), basis);
        niffi_free(GA(c), bw);
        return w ? 0 : -1;
    }
    niffi_free(GA(c), basis);
    niffi_free(GA(c), bw);
    int normals = a->nrm && m->key[0].normal;
    if (add_targets(c, a, m->key_num - 1, m->vtx_num, normals) != 0) return -1;
    for (uint32_t k = 1; k < m->key_num; k++)
        for (size_t i = 0; i < 3 * (size_t)m->vtx_num; i++) {
            a->target_pos[k - 1][i] = m->key[k].position[i] - m->key[0].position[i];
            if (normals && m->key[k].normal)
                a->target_nrm[k - 1][i] = m->key[k].normal[i] - m->key[0].normal[i];
        }
    gltf_weights_channel *w = add_weights(c, node, a->target_num, m->key_num);
    if (!w) return -1;
    for (uint32_t k = 0; k < m->key_num; k++) {
        w->frame[k] = m->key[k].frame;
        if (k >= 1) w->weight[(size_t)k * a->target_num + k - 1] = 1;
    }
    return 0;
}

/* ------------------------------------------------------------ baked meshes */

/* Where no skin can reproduce an envelope: the largest distance of a
 * WeightedPart copy B_j·v_j of m from its vertex's bind-space position
 * (the weighted mean), which a skin puts every copy at. */
static double skin_misfit(const gltf_ctx *c, const niff_view_mesh *m)
{
    double worst = 0;
    for (uint32_t v = 0; v < m->vtx_num; v++) {
        const niff_view_part *p = &m->part[m->vtx_part[v]];
        if (p->kind != NIFF_TAG_WEIGHTED_PART || p->node_num < 2) continue;
        uint32_t x = m->vtx_index[v];
        double total = weight_total(p, x), mean[3] = {0, 0, 0};
        float q[3];
        if (!(total > 0)) continue;
        for (uint32_t j = 0; j < p->node_num; j++) {
            float w = p->weight[(size_t)j * p->vtx_num + x];
            if (!(w > 0) || !isfinite(w)) continue;
            niffi_mat34_point(&c->bind[p->node[j]], &p->position[j][3 * (size_t)x], q);
            for (int i = 0; i < 3; i++) mean[i] += w / total * q[i];
        }
        for (uint32_t j = 0; j < p->node_num; j++) {
            float w = p->weight[(size_t)j * p->vtx_num + x];
            if (!(w > 0) || !isfinite(w)) continue;
            niffi_mat34_point(&c->bind[p->node[j]], &p->position[j][3 * (size_t)x], q);
            double d = 0;
            for (int i = 0; i < 3; i++) d += (q[i] - mean[i]) * (q[i] - mean[i]);
            if (sqrt(d) > worst) worst = sqrt(d);
        }
    }
    return worst;
}

/* The mesh as niff pose deforms it, in world space: frame 0's positions,
 * and one morph target per further frame (that frame minus frame 0),
 * one-hot at its frame. Normals are frame 0's. */
static int baked_targets(gltf_ctx *c, uint32_t mi, mesh_arrays *a)
{
    const niff_view_mesh *m = &c->view->mesh[mi];
    size_t n3 = 3 * (size_t)m->vtx_num;
    niff_pose *p = c->pose;
    if (c->frame_num > 1 && add_targets(c, a, c->frame_num - 1, m->vtx_num, 0) != 0) return -1;
    for (uint32_t k = 0; k < c->frame_num; k++) {
        niff_pose_set_time(p, c->frame[k]);
        niff_pose_update(p);
        niff_view_pose(c->view, p->world, c->frame[k]);
        if (k == 0) {
            memcpy(a->pos, m->posed_position, n3 * sizeof(float));
            if (a->nrm && m->posed_normal) memcpy(a->nrm, m->posed_normal, n3 * sizeof(float));
            for (uint32_t v = 0; a->nrm && v < m->vtx_num; v++) {
                /* no evaluated normal: the gathering's, by the part's first node */
                float *no = &a->nrm[3 * (size_t)v];
                if (m->posed_normal && no[0] * no[0] + no[1] * no[1] + no[2] * no[2] > 0) continue;
                gltf_normal(&p->world[m->part[m->vtx_part[v]].node[0]], &m->normal[3 * (size_t)v],
                            no);
            }
        } else {
            for (size_t i = 0; i < n3; i++)
                a->target_pos[k - 1][i] = m->posed_position[i] - a->pos[i];
        }
    }
    niff_pose_set_time(p, 0);
    niff_pose_update(p);
    niff_view_pose(c->view, p->world, 0);
    return 0;
}

/* The weights of baked_targets' targets on the mesh's node. */
static int baked_weights(gltf_ctx *c, mesh_arrays *a, uint32_t node)
{
    if (c->frame_num < 2) return 0;
    gltf_weights_channel *w = add_weights(c, node, a->target_num, c->frame_num);
    if (!w) return -1;
    for (uint32_t k = 0; k < c->frame_num; k++) {
        w->frame[k] = c->frame[k];
        if (k >= 1) w->weight[(size_t)k * a->target_num + k - 1] = 1;
    }
    return 0;
}

/* ------------------------------------------------------------ one mesh */

/* A mesh's name (and its skinned node's): the Shape's name, or shape:N. */
static void mesh_name(const gltf_ctx *c, const niff_view_mesh *m, char *buf, size_t size)
{
    const char *nm = niff_view_name(c->f, m->name_index);
    if (nm && nm[0])
        snprintf(buf, size, "%s", nm);
    else
        snprintf(buf, size, "shape:%u", (unsigned)m->shape);
}

static int write_mesh(gltf_ctx *c, uint32_t mi, const mesh_arrays *a, int skinned)
{
    const niff_view_mesh *m = &c->view->mesh[mi];
    uint32_t n = m->vtx_num;
    uint32_t *mat = niffi_malloc(GA(c), (m->prim_num + 1u) * sizeof *mat);
    int any_textured = 0;
    if (!mat) return -1;
    /* materials first: a primitive gets TEXCOORD_0 only when its material has a texture */
    for (uint32_t p = 0; p < m->prim_num; p++) {
        mat[p] = gltf_material(c, m->prim[p].material, a->uv == NULL);
        if (mat[p] == NIFF_NONE) {
            niffi_free(GA(c), mat);
            return -1;
        }
        any_textured |= gltf_material_textured(c, mat[p]);
    }
    uint32_t pos = gltf_accessor_f32(c, a->pos, n, 3, "VEC3", GLTF_ARRAY_BUFFER, 1);
    uint32_t nrm =
        a->nrm ? gltf_accessor_f32(c, a->nrm, n, 3, "VEC3", GLTF_ARRAY_BUFFER, 0) : NIFF_NONE;
    uint32_t uv = a->uv && any_textured
                      ? gltf_accessor_f32(c, a->uv, n, 2, "VEC2", GLTF_ARRAY_BUFFER, 0)
                      : NIFF_NONE;
    uint32_t col = NIFF_NONE, joints[2] = {NIFF_NONE, NIFF_NONE},
             weights[2] = {NIFF_NONE, NIFF_NONE};
    int any_color = 0;
    for (uint32_t p = 0; p < m->prim_num; p++)
        any_color |= (int)c->view->material[m->prim[p].material].vertex_color;
    if (a->col && any_color) col = gltf_accessor_f32(c, a->col, n, 4, "VEC4", GLTF_ARRAY_BUFFER, 0);
    if (skinned) {
        uint32_t *jset = niffi_malloc(GA(c), ((size_t)n * 4 + 1) * sizeof *jset);
        float *wset = niffi_malloc(GA(c), ((size_t)n * 4 + 1) * sizeof *wset);
        if (!jset || !wset) {
            niffi_free(GA(c), jset);
            niffi_free(GA(c), wset);
            niffi_free(GA(c), mat);
            return -1;
        }
        for (uint32_t s = 0; s < a->influence_num / 4; s++) {
            uint32_t top = 0;
            for (uint32_t v = 0; v < n; v++)
                for (int k = 0; k < 4; k++) {
                    jset[4 * (size_t)v + k] = a->joints[MAX_INFLUENCES * (size_t)v + 4 * s + k];
                    wset[4 * (size_t)v + k] = a->weights[MAX_INFLUENCES * (size_t)v + 4 * s + k];
                    if (jset[4 * (size_t)v + k] > top) top = jset[4 * (size_t)v + k];
                }
            joints[s] = gltf_accessor_uint(c, jset, n, 4, "VEC4", GLTF_ARRAY_BUFFER, 1, top);
            weights[s] = gltf_accessor_f32(c, wset, n, 4, "VEC4", GLTF_ARRAY_BUFFER, 0);
        }
        niffi_free(GA(c), jset);
        niffi_free(GA(c), wset);
    }
    uint32_t *tpos = niffi_malloc(GA(c), (a->target_num + 1u) * sizeof *tpos);
    uint32_t *tnrm = niffi_malloc(GA(c), (a->target_num + 1u) * sizeof *tnrm);
    if (!tpos || !tnrm) {
        niffi_free(GA(c), tpos);
        niffi_free(GA(c), tnrm);
        niffi_free(GA(c), mat);
        return -1;
    }
    for (uint32_t t = 0; t < a->target_num; t++) {
        tpos[t] = gltf_accessor_f32(c, a->target_pos[t], n, 3, "VEC3", GLTF_ARRAY_BUFFER, 1);
        tnrm[t] = a->target_nrm && a->target_nrm[t]
                      ? gltf_accessor_f32(c, a->target_nrm[t], n, 3, "VEC3", GLTF_ARRAY_BUFFER, 0)
                      : NIFF_NONE;
    }

    niffi_json *j = &c->j_meshes;
    char name[96];
    mesh_name(c, m, name, sizeof name);
    niffi_json_object(j, NULL);
    niffi_json_string(j, "name", name);
    niffi_json_array(j, "primitives");
    for (uint32_t p = 0; p < m->prim_num; p++) {
        const niff_view_primitive *pr = &m->prim[p];
        const niff_view_material *vm = &c->view->material[pr->material];
        uint32_t idx = gltf_accessor_uint(c, pr->index, 3 * pr->tri_num, 1, "SCALAR",
                                          GLTF_ELEMENT_BUFFER, 0, n ? n - 1 : 0);
        niffi_json_object(j, NULL);
        niffi_json_object(j, "attributes");
        niffi_json_u32(j, "POSITION", pos);
        if (nrm != NIFF_NONE) niffi_json_u32(j, "NORMAL", nrm);
        if (uv != NIFF_NONE && gltf_material_textured(c, mat[p]))
            niffi_json_u32(j, "TEXCOORD_0", uv);
        if (col != NIFF_NONE && vm->vertex_color) niffi_json_u32(j, "COLOR_0", col);
        for (int s = 0; s < 2; s++) {
            char key[16];
            if (joints[s] == NIFF_NONE) continue;
            snprintf(key, sizeof key, "JOINTS_%d", s);
            niffi_json_u32(j, key, joints[s]);
            snprintf(key, sizeof key, "WEIGHTS_%d", s);
            niffi_json_u32(j, key, weights[s]);
        }
        niffi_json_end(j);
        niffi_json_u32(j, "indices", idx);
        niffi_json_u32(j, "material", mat[p]);
        if (a->target_num) {
            niffi_json_array(j, "targets");
            for (uint32_t t = 0; t < a->target_num; t++) {
                niffi_json_object(j, NULL);
                niffi_json_u32(j, "POSITION", tpos[t]);
                if (tnrm[t] != NIFF_NONE && nrm != NIFF_NONE) niffi_json_u32(j, "NORMAL", tnrm[t]);
                niffi_json_end(j);
            }
            niffi_json_end(j);
        }
        niffi_json_end(j);
        c->result->report.primitive_num++;
        c->result->report.triangle_num += pr->tri_num;
    }
    niffi_json_end(j);
    if (a->target_num) {
        niffi_json_array(j, "weights");
        for (uint32_t t = 0; t < a->target_num; t++) niffi_json_f32(j, NULL, a->default_weights[t]);
        niffi_json_end(j);
    }
    /* where it comes from, for tools that map it back to the NIFF file */
    niffi_json_object(j, "extras");
    niffi_json_u32(j, "niff_obj", m->obj);
    niffi_json_u32(j, "niff_shape", m->shape);
    niffi_json_string(j, "niff_geometry",
                      m->geometry_kind == NIFF_TAG_ENVELOPE        ? "envelope"
                      : m->geometry_kind == NIFF_TAG_CLUSTER_SHAPE ? "cluster_shape"
                                                                   : "tri_group");
    niffi_json_u32(j, "niff_geometry_index", m->geometry_index);
    niffi_json_end(j);
    niffi_json_end(j);
    niffi_free(GA(c), tpos);
    niffi_free(GA(c), tnrm);
    niffi_free(GA(c), mat);
    c->result->report.vertex_num += n;
    c->result->report.morph_target_num += a->target_num;
    return 0;
}

/* The skin of a skinned mesh: joints in first-use order. */
static uint32_t write_skin(gltf_ctx *c, const niff_view_mesh *m, uint32_t *joint_of,
                           uint32_t *joint_node, uint32_t *joint_num, uint32_t *sink)
{
    uint32_t n = 0;
    for (uint32_t p = 0; p < m->part_num; p++)
        for (uint32_t k = 0; k < m->part[p].node_num; k++) {
            uint32_t node = m->part[p].node[k];
            if (node >= c->node_num || joint_of[node] != NIFF_NONE) continue;
            if (m->part[p].kind == NIFF_TAG_MORPH_PART && k > 0)
                continue; /* node1 only sets the angle */
            joint_of[node] = n;
            joint_node[n++] = node;
        }
    uint32_t niff_joints = n, sink_node = NIFF_NONE;
    *sink = NIFF_NONE;
    if (needs_sink(m)) {
        char name[96];
        mesh_name(c, m, name, sizeof name);
        size_t len = strlen(name);
        snprintf(name + (len < 80 ? len : 80), sizeof name - (len < 80 ? len : 80), "_weight_sink");
        gltf_extra_node *e = gltf_add_extra(c, name);
        if (!e) return NIFF_NONE;
        e->under_root = 1;
        c->wrap = 1;
        sink_node = c->node_num + c->extra_num - 1;
        *sink = n++;
    }
    float *ibm = niffi_malloc(GA(c), ((size_t)n * 16 + 1) * sizeof *ibm);
    if (!ibm) return NIFF_NONE;
    for (uint32_t k = 0; k < n; k++) {
        niff_mat34 inv;
        float *o = &ibm[16 * (size_t)k];
        if (k >= niff_joints) { /* the sink: every vertex to the origin */
            memset(&inv, 0, sizeof inv);
        } else if (!niffi_mat34_inverse(&inv, &c->bind[joint_node[k]])) {
            char name[96];
            gltf_node_name(c, joint_node[k], name, sizeof name);
            gltf_note(c, "joint %s: its bind matrix is singular: bound with the identity", name);
            memset(&inv, 0, sizeof inv);
            inv.m[0][0] = inv.m[1][1] = inv.m[2][2] = 1;
        }
        for (int col = 0; col < 4; col++) /* column-major */
            for (int row = 0; row < 4; row++)
                o[4 * col + row] = row < 3 ? inv.m[row][col] : (col == 3 ? 1.0f : 0.0f);
    }
    uint32_t acc = gltf_accessor_f32(c, ibm, n, 16, "MAT4", 0, 0);
    niffi_free(GA(c), ibm);
    niffi_json *j = &c->j_skins;
    niffi_json_object(j, NULL);
    niffi_json_u32(j, "inverseBindMatrices", acc);
    niffi_json_array(j, "joints");
    for (uint32_t k = 0; k < niff_joints; k++) niffi_json_u32(j, NULL, joint_node[k]);
    if (sink_node != NIFF_NONE) niffi_json_u32(j, NULL, sink_node);
    niffi_json_end(j);
    niffi_json_end(j);
    *joint_num = niff_joints;
    c->result->report.joint_num += n;
    return c->skin_num++;
}

/* The roots of the joints: 1 when they differ (the skin needs a common root). */
static int roots_differ(const gltf_ctx *c, const uint32_t *joint_node, uint32_t n)
{
    uint32_t root = NIFF_NONE;
    for (uint32_t k = 0; k < n; k++) {
        uint32_t x = joint_node[k], depth = 0;
        while (c->gl_parent[x] != NIFF_NONE && depth++ < c->node_num) x = c->gl_parent[x];
        if (root == NIFF_NONE) root = x;
        if (x != root) return 1;
    }
    return 0;
}

int gltf_meshes(gltf_ctx *c)
{
    const niff_view *v = c->view;
    uint32_t *joint_of = niffi_malloc(GA(c), (c->node_num + 1u) * sizeof *joint_of);
    uint32_t *joint_node = niffi_malloc(GA(c), (c->node_num + 1u) * sizeof *joint_node);
    uint32_t clipped = 0;
    int rc = -1;
    if (!joint_of || !joint_node) goto done;
    memset(joint_of, 0xff, (c->node_num + 1u) * sizeof *joint_of);

    for (uint32_t mi = 0; mi < v->mesh_num; mi++) {
        const niff_view_mesh *m = &v->mesh[mi];
        mesh_arrays a;
        uint32_t n = m->vtx_num, skin = NIFF_NONE, joint_num = 0, sink = NIFF_NONE;
        int skinned = m->geometry_kind != NIFF_TAG_TRI_GROUP;
        memset(&a, 0, sizeof a);
        if (n == 0 || m->prim_num == 0) continue;
        a.pos = niffi_malloc(GA(c), (size_t)n * 3 * sizeof(float));
        if (m->normal) a.nrm = niffi_malloc(GA(c), (size_t)n * 3 * sizeof(float));
        if (m->color) a.col = niffi_malloc(GA(c), (size_t)n * 4 * sizeof(float));
        if (m->st) a.uv = niffi_malloc(GA(c), (size_t)n * 2 * sizeof(float));
        if (!a.pos || (m->normal && !a.nrm) || (m->color && !a.col) || (m->st && !a.uv)) {
            arrays_free(c, &a);
            goto done;
        }
        double misfit = skinned && m->geometry_kind == NIFF_TAG_ENVELOPE ? skin_misfit(c, m) : 0;
        int baked = misfit > BAKE_MISFIT * c->result->report.model_size;
        size_t limit = c->opts.max_alloc ? c->opts.max_alloc : NIFF_DEFAULT_MAX_ALLOC;
        if (baked && (double)c->frame_num * n * 3 * sizeof(float) > (double)limit / 4) {
            char name[96];
            mesh_name(c, m, name, sizeof name);
            gltf_note(c,
                      "%s: no glTF skin reproduces its envelope (WeightedPart copies %.3g apart "
                      "in the bind pose, %.3g of the model size), and %u frames of %u vertices "
                      "are too many to bake: skinned, up to about that far from niff pose",
                      name, misfit, misfit / c->result->report.model_size, (unsigned)c->frame_num,
                      (unsigned)n);
            baked = 0;
        }
        if (baked) {
            char name[96];
            mesh_name(c, m, name, sizeof name);
            gltf_note(c,
                      "%s: no glTF skin reproduces its envelope (WeightedPart copies %.3g apart "
                      "in the bind pose, %.3g of the model size): exported as the deformed "
                      "mesh, one morph target a frame",
                      name, misfit, misfit / c->result->report.model_size);
            c->result->report.baked_mesh_num++;
            skinned = 0;
        }
        if (skinned) {
            skin = write_skin(c, m, joint_of, joint_node, &joint_num, &sink);
            a.joints = niffi_malloc(GA(c), (size_t)n * MAX_INFLUENCES * sizeof *a.joints);
            a.weights = niffi_malloc(GA(c), (size_t)n * MAX_INFLUENCES * sizeof *a.weights);
            a.influence_num = 4;
            if (skin == NIFF_NONE || !a.joints || !a.weights) {
                arrays_free(c, &a);
                goto done;
            }
            if (roots_differ(c, joint_node, joint_num)) c->wrap = 1;
            for (uint32_t x = 0; x < n; x++) bind_vertex(c, m, x, joint_of, sink, &a, &clipped);
            for (uint32_t k = 0; k < joint_num; k++) joint_of[joint_node[k]] = NIFF_NONE;
        } else if (baked) {
            if (baked_targets(c, mi, &a) != 0) {
                arrays_free(c, &a);
                goto done;
            }
        } else {
            const float *base = m->key_num ? m->key[0].position : m->position;
            const float *nbase = m->key_num && m->key[0].normal ? m->key[0].normal : m->normal;
            memcpy(a.pos, base, (size_t)n * 3 * sizeof(float));
            if (a.nrm) memcpy(a.nrm, nbase, (size_t)n * 3 * sizeof(float));
        }
        for (uint32_t x = 0; a.nrm && x < n; x++) unit_or_z(c, &a.nrm[3 * (size_t)x]);
        for (size_t i = 0; a.col && i < 4 * (size_t)n; i++) a.col[i] = clamp01(m->color[i]);
        for (uint32_t x = 0; a.uv && x < n; x++) {
            a.uv[2 * (size_t)x] = m->st[2 * (size_t)x];
            a.uv[2 * (size_t)x + 1] = 1.0f - m->st[2 * (size_t)x + 1];
        }

        uint32_t node;
        if (baked) {
            char name[96];
            mesh_name(c, m, name, sizeof name);
            gltf_extra_node *e = gltf_add_extra(c, name);
            if (!e) {
                arrays_free(c, &a);
                goto done;
            }
            e->mesh = c->mesh_num;
            node = c->node_num + c->extra_num - 1;
            if (baked_weights(c, &a, node) != 0) {
                arrays_free(c, &a);
                goto done;
            }
        } else if (skinned) {
            char name[96];
            mesh_name(c, m, name, sizeof name);
            gltf_extra_node *e = gltf_add_extra(c, name);
            if (!e) {
                arrays_free(c, &a);
                goto done;
            }
            e->mesh = c->mesh_num;
            e->skin = skin;
            c->result->report.skin_num++;
            node = c->node_num + c->extra_num - 1;
            if (morph_targets(c, mi, &a, node) != 0) {
                arrays_free(c, &a);
                goto done;
            }
        } else {
            node = m->obj;
            c->node_mesh[m->obj] = c->mesh_num;
            if (shape_targets(c, m, &a, node) != 0) {
                arrays_free(c, &a);
                goto done;
            }
        }
        int w = write_mesh(c, mi, &a, skinned);
        arrays_free(c, &a);
        if (w != 0) goto done;
        c->mesh_num++;
    }
    if (clipped)
        gltf_note(c, "%u vertices have more than %d weighted nodes: the %d largest are kept",
                  (unsigned)clipped, MAX_INFLUENCES, MAX_INFLUENCES);
    rc = niffi_bytes_ok(&c->b_meshes) && niffi_bytes_ok(&c->bin) ? 0 : -1;
done:
    niffi_free(GA(c), joint_of);
    niffi_free(GA(c), joint_node);
    return rc;
}
