/* Envelope compile (compile_internal.h): are a WeightedPart's per-node
 * copies one copy moved by a fixed transform per node ("Consistent copies"
 * in docs/decisions.md)? The affine / rigid fits of fit.h, checked against
 * a tolerance in float as evaluation will use them; and the weights of
 * normals that are not index-aligned with the part's vertices (R10). */
#include <math.h>

#include "eval/compile_internal.h"
#include "eval/fit.h"
#include "eval/mat.h"
#include "util/alloc.h"
#include "util/arena.h"

/* Largest residual of consistent copies: 2^-22 of the largest coordinate
 * (about 4 float ulps at that size), so that evaluating from one copy stays
 * within 1e-6 relative of evaluating the file's copies (docs/decisions.md). */
#define COPY_TOL 0x1p-22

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
float *niffi_compile_normal_weights(const compile_ctx *c, uint32_t k, uint32_t n, uint32_t nn)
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
static int maps_within(const niff_mat34 *m, const double *src, const double *dst, size_t cnt,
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
                         niff_mat34 *out)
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
static int fit_normals(const niff_mat34 *t, const double *src, const double *dst, size_t cnt,
                       double mag, niff_mat34 *out)
{
    niff_mat34 nt;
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
int niffi_compile_consistent_copies(compile_ctx *c, uint32_t k, uint32_t n, uint32_t nn,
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
    if (nn && nn != n) wn = niffi_compile_normal_weights(c, k, n, nn);
    if (!cp || !fl || !src || (nn && nn != n && !wn)) {
        niffi_free(al, fl);
        niffi_free(al, src);
        niffi_free(al, wn);
        niffi_compile_fail_at(c, NIFF_E_OUT_OF_MEMORY, "", "out of memory compiling the envelope");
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
