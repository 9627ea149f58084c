/* Envelopes as the runtime skins them (docs/nvf.md, "Envelopes"): per
 * primitive (material) of an Envelope or ClusterShape mesh an ENVG, whose
 * joint matrices REFR fills from the joints' XFMI taps, over an EVVN (lit:
 * normals) or EVVC (unlit: colours) holding
 *   rigid groups    one per joint: FullWeightedPart and Cluster vertices, and
 *                   WeightedPart vertices with one joint of weight 1, as Vtx
 *                   in the joint's space;
 *   morph groups    one per MorphPart: its tables in node0's space;
 *   combine groups  one per WeightedPart and set of joints with a weight:
 *                   each joint's copy of a coordinate times its weight;
 * and vertex groups that load the three kinds into the vertex cache, batch
 * after batch (rules/n64.h), and draw. The runtime turns every float of the
 * morph and combine tables into s16 / s8 with trunc(x + 0.5); the writer
 * stores each as the float that comes out as the nearest integer. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "eval/mat.h"
#include "nvf/nvf_internal.h"
#include "rules/n64.h"
#include "util/alloc.h"
#include "util/grow.h"

enum { EV_RIGID = 0, EV_MORPH = 1, EV_COMBINE = 2, EV_KINDS = 3 };

#define EV_SET_MAX 16u /* joints one combine group blends */

/* The joint at the world origin. The runtime's combine sum (combine_coords)
 * is exact only when a group's first joint is at the origin; every combine
 * group lists this joint first, with weight 0, its coordinate an integer
 * offset per vertex. */
#define EV_ORIGIN 0xfffffffeu

typedef struct ev_group {
    uint32_t kind;
    uint32_t index;           /* among the groups of its kind */
    uint32_t part;            /* view part (morph, combine) */
    uint32_t joint;           /* rigid: local joint */
    uint32_t set_num;         /* combine: the part's copies with a weight */
    uint32_t set[EV_SET_MAX]; /* copy indices into the part's nodes */
    int origin;               /* combine: list the origin joint first */
    nvfo_u32s vtx;            /* mesh vertices in load order (repeats across batches) */
} ev_group;

typedef struct ev_vtx {
    uint32_t group;   /* NIFF_NONE: not in this primitive */
    const float *pos; /* rigid: NIFF position in the joint's space */
    float nrm[3];     /* rigid: normal in the joint's space */
} ev_vtx;

typedef struct ev {
    nvf_cv *c;
    const niff_view_mesh *m;
    const niff_view_material *vm;
    uint32_t tw, th;
    uint32_t joint_num;
    uint32_t joint[256]; /* node ids, the envelope's node order */
    uint32_t group_num;
    size_t group_cap;
    ev_group *group;
    ev_vtx *vi;
    uint32_t *map; /* scratch: vertex / coordinate -> index, NIFF_NONE */
    size_t map_num;
    double worst;         /* the farthest combine vertex from niff's, NVF units */
    uint32_t worst_frame; /* at this frame */
} ev;

/* Combine vertices farther than this from niff's pose get a note. */
#define EV_NOTE_DISTANCE 3.0

/* The float the runtime's trunc(x + 0.5) turns into the integer nearest v. */
static float runtime_float(float v)
{
    float r = roundf(v);
    return r < 0.0f ? r - 0.5f : r;
}

static int range_ok(nvf_cv *c, float v)
{
    if (v >= (float)NIFFI_N64_S16_MIN && v <= (float)NIFFI_N64_S16_MAX) return 1;
    nvf_fail(c, NIFF_E_NVF_RANGE, NULL,
             "an envelope coordinate is %g NVF units at scale %g, outside -32768..32767 (a "
             "smaller --scale fits it)",
             (double)v, (double)c->o.scale);
    return 0;
}

static uint32_t local_joint(ev *e, uint32_t node)
{
    for (uint32_t j = 0; j < e->joint_num; j++)
        if (e->joint[j] == node) return j;
    if (e->joint_num == sizeof e->joint / sizeof e->joint[0]) {
        nvf_fail(e->c, NIFF_E_NVF_LIMIT, NULL, "an envelope of more than 256 nodes");
        return 0;
    }
    e->joint[e->joint_num] = node;
    return e->joint_num++;
}

static uint32_t find_group(ev *e, const ev_group *key)
{
    for (uint32_t g = 0; g < e->group_num; g++) {
        const ev_group *h = &e->group[g];
        if (h->kind != key->kind) continue;
        if (key->kind == EV_RIGID && h->joint == key->joint) return g;
        if (key->kind == EV_MORPH && h->part == key->part) return g;
        if (key->kind == EV_COMBINE && h->part == key->part && h->set_num == key->set_num &&
            memcmp(h->set, key->set, key->set_num * sizeof *key->set) == 0)
            return g;
    }
    niff_code rc = niffi_grow(e->c->al, &e->group, &e->group_cap, (size_t)e->group_num + 1, 16, 0);
    if (rc != NIFF_E_OK) {
        nvf_fail(e->c, rc, NULL, "%s", niffi_grow_message(rc));
        return NIFF_NONE;
    }
    e->group[e->group_num] = *key;
    return e->group_num++;
}

static void combine_normal(ev *e, uint32_t v, uint32_t j, float out[3]);

/* Sorts mesh vertex v into its group. */
static int classify(ev *e, uint32_t v)
{
    const niff_view_mesh *m = e->m;
    const niff_view_part *p = &m->part[m->vtx_part[v]];
    uint32_t k = m->vtx_index[v];
    ev_group key;
    memset(&key, 0, sizeof key);
    key.part = m->vtx_part[v];
    ev_vtx *x = &e->vi[v];
    int unit_sum = 1;
    if (p->kind == NIFF_TAG_MORPH_PART) {
        key.kind = EV_MORPH;
        local_joint(e, p->node[0]);
        local_joint(e, p->node[1]);
    } else if (p->kind == NIFF_TAG_WEIGHTED_PART) {
        for (uint32_t j = 0; j < p->node_num; j++) {
            if (p->weight[(size_t)j * p->vtx_num + k] == 0.0f) continue;
            if (key.set_num == EV_SET_MAX) {
                nvf_fail(e->c, NIFF_E_NVF_ENVELOPE, NULL,
                         "a WeightedPart vertex has more than %u nodes with a weight", EV_SET_MAX);
                return -1;
            }
            key.set[key.set_num++] = j;
        }
        if (key.set_num == 1 && p->weight[(size_t)key.set[0] * p->vtx_num + k] == 1.0f) {
            uint32_t j = key.set[0];
            key.kind = EV_RIGID;
            key.joint = local_joint(e, p->node[j]);
            x->pos = &p->position[j][3 * (size_t)k];
            combine_normal(e, v, j, x->nrm);
        } else {
            key.kind = EV_COMBINE;
            float sum = 0.0f;
            for (uint32_t s = 0; s < key.set_num; s++) {
                local_joint(e, p->node[key.set[s]]);
                sum += p->weight[(size_t)key.set[s] * p->vtx_num + k];
            }
            if (fabsf(sum - 1.0f) > 1e-6f) unit_sum = 0;
        }
    } else {
        key.kind = EV_RIGID;
        key.joint = local_joint(e, p->node[0]);
        x->pos = &m->position[3 * (size_t)v];
        if (m->normal)
            memcpy(x->nrm, &m->normal[3 * (size_t)v], sizeof x->nrm);
        else
            x->nrm[2] = 1.0f;
    }
    if (e->c->failed) return -1;
    x->group = find_group(e, &key);
    if (x->group == NIFF_NONE) return -1;
    (void)unit_sum;
    if (key.kind == EV_COMBINE && !e->group[x->group].origin) {
        e->group[x->group].origin = 1;
        local_joint(e, EV_ORIGIN);
    }
    return e->c->failed ? -1 : 0;
}

/* ---- per-vertex values ------------------------------------------------------ */

static void normalise(float n[3])
{
    float len = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (len > 1e-12f)
        for (int k = 0; k < 3; k++) n[k] /= len;
}

/* Vertex v's unit normal in the space of copy j of its WeightedPart. A
 * vertex without a per-node normal (a flat triangle's normal, in copy 0's
 * space) is turned into node j's space by the two nodes' matrices at frame
 * 0 (docs/nvf.md). */
static void combine_normal(ev *e, uint32_t v, uint32_t j, float out[3])
{
    const niff_view_mesh *m = e->m;
    const niff_view_part *p = &m->part[m->vtx_part[v]];
    uint32_t nv = m->vtx_nv[v];
    if (p->normal && p->normal[j] && nv != NIFF_NONE) {
        memcpy(out, &p->normal[j][3 * (size_t)nv], 3 * sizeof *out);
    } else if (m->normal) {
        const float *n = &m->normal[3 * (size_t)v];
        const niff_mat34 *a = &e->c->pose->world[p->node[0]], *b = &e->c->pose->world[p->node[j]];
        float w[3];
        for (int r = 0; r < 3; r++)
            w[r] = a->m[r][0] * n[0] + a->m[r][1] * n[1] + a->m[r][2] * n[2];
        for (int k = 0; k < 3; k++)
            out[k] = b->m[0][k] * w[0] + b->m[1][k] * w[1] + b->m[2][k] * w[2];
    } else {
        out[0] = 0;
        out[1] = 0;
        out[2] = 1;
    }
    normalise(out);
}

static void morph_normal(ev *e, uint32_t v, uint32_t t, float out[3])
{
    const niff_view_mesh *m = e->m;
    const niff_view_part *p = &m->part[m->vtx_part[v]];
    uint32_t nv = m->vtx_nv[v];
    if (p->table_normal && p->table_normal[t] && nv != NIFF_NONE)
        memcpy(out, &p->table_normal[t][3 * (size_t)nv], 3 * sizeof *out);
    else if (m->normal)
        memcpy(out, &m->normal[3 * (size_t)v], 3 * sizeof *out);
    else {
        out[0] = 0;
        out[1] = 0;
        out[2] = 1;
    }
    normalise(out);
}

static uint32_t packed_rgba(const ev *e, uint32_t v)
{
    const float *col = e->m->color ? &e->m->color[4 * (size_t)v] : NULL;
    uint32_t out = 0;
    for (int k = 0; k < 4; k++) {
        float x = col ? col[k] * 255.0f + 0.5f : 255.0f;
        uint32_t b = x <= 0.0f ? 0u : x >= 255.0f ? 255u : (uint32_t)x;
        out = out << 8 | b;
    }
    return out;
}

/* Index tables of a morph or combine group: coordinates per part vertex,
 * normals (or colours) per mesh vertex, numbered in load order. */
typedef struct ev_index {
    nvfo_u32s coord;    /* part vertex of each coordinate */
    nvfo_u32s norm;     /* mesh vertex of each normal */
    nvfo_u32s vci, vni; /* per loaded vertex: its coordinate and normal */
} ev_index;

static void index_free(ev *e, ev_index *x)
{
    nvfo_u32s_free(&e->c->out, &x->coord);
    nvfo_u32s_free(&e->c->out, &x->norm);
    nvfo_u32s_free(&e->c->out, &x->vci);
    nvfo_u32s_free(&e->c->out, &x->vni);
}

static int index_group(ev *e, const ev_group *g, ev_index *x)
{
    const niff_view_mesh *m = e->m;
    nvfo *o = &e->c->out;
    size_t pv = m->part[g->part].vtx_num;
    /* map[0 .. pv): part vertex -> coordinate; map[pv ..): mesh vertex -> normal */
    for (size_t i = 0; i < pv + m->vtx_num; i++) e->map[i] = NIFF_NONE;
    for (uint32_t i = 0; i < g->vtx.n; i++) {
        uint32_t v = g->vtx.v[i], k = m->vtx_index[v];
        if (e->map[k] == NIFF_NONE) {
            e->map[k] = x->coord.n;
            nvfo_u32s_push(o, &x->coord, k);
        }
        if (e->map[pv + v] == NIFF_NONE) {
            e->map[pv + v] = x->norm.n;
            nvfo_u32s_push(o, &x->norm, v);
        }
        nvfo_u32s_push(o, &x->vci, e->map[k]);
        nvfo_u32s_push(o, &x->vni, e->map[pv + v]);
    }
    if (o->failed) {
        nvf_fail(e->c, NIFF_E_OUT_OF_MEMORY, NULL, "out of memory");
        return -1;
    }
    if (x->coord.n > 0xffffu || x->norm.n > 0xffffu || g->vtx.n > 0xffffu) {
        nvf_fail(e->c, NIFF_E_NVF_LIMIT, NULL, "an envelope group of more than 65535 vertices");
        return -1;
    }
    return 0;
}

/* The loaded vertices of a morph or combine group: coordinate, normal or
 * colour, S/T. */
static void put_group_vertices(ev *e, const ev_group *g, const ev_index *x, int lit)
{
    for (uint32_t i = 0; i < g->vtx.n; i++) {
        uint32_t v = g->vtx.v[i];
        int32_t s, t;
        nvf_vtx_st(e->m, v, e->tw, e->th, &s, &t);
        nvfo_u16(&e->c->out, x->vci.v[i]);
        if (lit)
            nvfo_u16(&e->c->out, x->vni.v[i]);
        else
            nvfo_u32(&e->c->out, packed_rgba(e, v));
        nvfo_s16(&e->c->out, s);
        nvfo_s16(&e->c->out, t);
    }
}

static int put_morph(ev *e, const ev_group *g, int lit)
{
    const niff_view_part *p = &e->m->part[g->part];
    ev_index x;
    memset(&x, 0, sizeof x);
    if (index_group(e, g, &x)) goto fail;
    nvfo *o = &e->c->out;
    nvfo_u16(o, local_joint(e, p->node[0]));
    nvfo_u16(o, local_joint(e, p->node[1]));
    nvfo_u16(o, g->vtx.n);
    nvfo_u16(o, x.coord.n);
    if (lit) nvfo_u16(o, x.norm.n);
    nvfo_u16(o, p->table_num);
    for (uint32_t t = 0; t < p->table_num; t++) {
        for (uint32_t i = 0; i < x.coord.n; i++) {
            const float *q = &p->table_position[t][3 * (size_t)x.coord.v[i]];
            for (int k = 0; k < 3; k++) {
                float v = q[k] * e->c->o.scale;
                if (!range_ok(e->c, v)) goto fail;
                nvfo_f32(o, runtime_float(v));
            }
        }
        if (lit)
            for (uint32_t i = 0; i < x.norm.n; i++) {
                float n[3];
                morph_normal(e, x.norm.v[i], t, n);
                for (int k = 0; k < 3; k++) nvfo_f32(o, runtime_float(n[k] * 127.0f));
            }
    }
    put_group_vertices(e, g, &x, lit);
    index_free(e, &x);
    return 0;
fail:
    index_free(e, &x);
    return -1;
}

/* The runtime's combine sum, measured with nvfrun on hand-made files
 * (docs/nvf.md, "The runtime's combine sum"): coordinate k of a combine
 * vertex is sum_j floor((sum_i F_j[i][k] C_j[i] + W_j P_j[k]) / 65536) over
 * the group's joints, with F = trunc(65536 m + 0.5) of the joint's scaled
 * axes, C the loaded s16 coordinate, W = min(65535, trunc(65536 w + 0.5))
 * and P = trunc(p + 0.5) of the joint's position in NVF units; exact when
 * the group's first joint is at the origin (the origin joint, listed first
 * with weight 0, adds its own coordinate unchanged). */
static int32_t rt_trunc(double x)
{
    if (!(x == x)) return 0; /* NaN */
    if (x > 2147483647.0) x = 2147483647.0;
    if (x < -2147483647.0) x = -2147483647.0;
    return (int32_t)x; /* truncates */
}

static int32_t rt_fixed(float v)
{
    return rt_trunc((double)v * 65536.0 + 0.5);
}

static int64_t rt_floor16(int64_t v)
{
    return v >= 0 ? v / 65536 : -((-v + 65535) / 65536);
}

#define EV_FRAMES_MAX 64u /* frames a combine coordinate is chosen over */
#define EV_WORK_MAX   2e8 /* products the choice may take per combine group */

/* Frame f of the `frames` evenly spaced ones among `all`. */
static uint32_t ev_frame(uint32_t f, uint32_t frames, uint32_t all)
{
    if (frames >= all) return f;
    if (frames < 2) return 0;
    return (uint32_t)(((uint64_t)f * (all - 1) + (frames - 1) / 2) / (frames - 1));
}

/* One joint at one frame as the runtime holds it. */
typedef struct ev_rt_joint {
    int32_t f[3][3]; /* f[i][k]: axis i, component k, 16.16 */
    int64_t wp[3];   /* W * P per component */
} ev_rt_joint;

/* The squared error over the frames of coordinate choice `cc` (set_num
 * joints, 3 each) against the exact positions `want` (3 per frame), with
 * the origin joint's offset chosen best (returned in off). */
static double combine_cost(const ev_rt_joint *rt, uint32_t set_num, uint32_t frames,
                           const float *want, const int32_t *cc, int32_t off[3])
{
    double sum[3] = {0, 0, 0}, sq[3] = {0, 0, 0};
    for (uint32_t f = 0; f < frames; f++)
        for (int k = 0; k < 3; k++) {
            int64_t got = 0;
            for (uint32_t s = 0; s < set_num; s++) {
                const ev_rt_joint *j = &rt[(size_t)f * set_num + s];
                int64_t v = j->wp[k];
                for (int i = 0; i < 3; i++) v += (int64_t)j->f[i][k] * cc[3 * s + (uint32_t)i];
                got += rt_floor16(v);
            }
            double r = (double)want[3 * (size_t)f + (size_t)k] - (double)got;
            sum[k] += r;
            sq[k] += r * r;
        }
    double cost = 0;
    for (int k = 0; k < 3; k++) {
        double o = floor(sum[k] / frames + 0.5);
        off[k] = (int32_t)o;
        /* sum (r - o)^2 = sq - 2 o sum + n o^2 */
        cost += sq[k] - 2.0 * o * sum[k] + (double)frames * o * o;
    }
    return cost;
}

/* The stored coordinates of a combine group: joint set member s, coordinate
 * i at val[3 * (s * ncoord + i)], the origin joint's at s = set_num;
 * integers. Each joint's coordinate starts as its copy times the weight,
 * rounded; then, over the sampled frames (at most 64, evenly spaced, fewer
 * for very large groups) with the runtime's sum above, the
 * writer moves single components by one unit while that brings the drawn
 * vertex nearer to niff's, and gives the origin joint the mean remaining
 * offset (the runtime's floors lose half a unit per joint on average). */
static int combine_coords(ev *e, const ev_group *g, const ev_index *x, float *val)
{
    nvf_cv *c = e->c;
    const niff_view_part *p = &e->m->part[g->part];
    uint32_t all = c->frame_num ? c->frame_num : 1, n = g->set_num;
    /* the frames the choice looks at: all, or evenly spaced ones within a
     * budget of work (the search below is about 216 n^2 products a frame) */
    double budget = EV_WORK_MAX / (216.0 * n * n * (x->coord.n ? x->coord.n : 1));
    uint32_t frames = all < EV_FRAMES_MAX ? all : EV_FRAMES_MAX;
    if ((double)frames > budget) frames = budget < 1.0 ? 1u : (uint32_t)budget;
    float scale = c->o.scale;
    ev_rt_joint *rt = niffi_calloc(c->al, (size_t)frames * n + 1, sizeof *rt);
    float *want = niffi_calloc(c->al, 3 * (size_t)frames + 1, sizeof *want);
    int rc = -1;
    if (!rt || !want) {
        nvf_fail(c, NIFF_E_OUT_OF_MEMORY, NULL, "out of memory");
        goto done;
    }
    for (uint32_t i = 0; i < x->coord.n; i++) {
        uint32_t k = x->coord.v[i];
        int32_t cc[3 * EV_SET_MAX], off[3];
        memset(want, 0, 3 * (size_t)frames * sizeof *want);
        for (uint32_t f = 0; f < frames; f++)
            for (uint32_t s = 0; s < n; s++) {
                uint32_t j = g->set[s];
                const niff_mat34 *m =
                    c->world
                        ? &c->world[(size_t)ev_frame(f, frames, all) * c->node_num + p->node[j]]
                        : &c->pose->world[p->node[j]];
                float w = p->weight[(size_t)j * p->vtx_num + k];
                const float *q = &p->position[j][3 * (size_t)k];
                ev_rt_joint *r = &rt[(size_t)f * n + s];
                int32_t wq = rt_fixed(w);
                if (wq > 65535) wq = 65535;
                if (wq < 0) wq = 0;
                for (int a = 0; a < 3; a++) {
                    float pos =
                        m->m[a][0] * q[0] + m->m[a][1] * q[1] + m->m[a][2] * q[2] + m->m[a][3];
                    want[3 * (size_t)f + (size_t)a] += w * pos * scale;
                    for (int b = 0; b < 3; b++) r->f[b][a] = rt_fixed(m->m[a][b]);
                    r->wp[a] = (int64_t)wq * rt_trunc((double)m->m[a][3] * scale + 0.5);
                }
                if (f == 0)
                    for (int a = 0; a < 3; a++) {
                        float t = q[a] * scale * w;
                        if (!range_ok(c, t)) goto done;
                        cc[3 * s + (uint32_t)a] = (int32_t)roundf(t);
                    }
            }
        double best = combine_cost(rt, n, frames, want, cc, off);
        for (int pass = 0; pass < 4; pass++) {
            int moved = 0;
            for (uint32_t s = 0; s < n; s++)
                for (int a = 0; a < 3; a++)
                    for (int d = -1; d <= 1; d += 2) {
                        int32_t *v = &cc[3 * s + (uint32_t)a], keep = *v, o2[3];
                        if (*v + d < NIFFI_N64_S16_MIN || *v + d > NIFFI_N64_S16_MAX) continue;
                        *v += d;
                        double cost = combine_cost(rt, n, frames, want, cc, o2);
                        if (cost < best - 1e-9) {
                            best = cost;
                            moved = 1;
                        } else {
                            *v = keep;
                        }
                    }
            if (!moved) break;
        }
        combine_cost(rt, n, frames, want, cc, off);
        for (uint32_t f = 0; f < frames; f++) {
            double d2 = 0;
            for (int a = 0; a < 3; a++) {
                int64_t got = off[a];
                for (uint32_t s = 0; s < n; s++) {
                    const ev_rt_joint *j = &rt[(size_t)f * n + s];
                    int64_t v = j->wp[a];
                    for (int b = 0; b < 3; b++) v += (int64_t)j->f[b][a] * cc[3 * s + (uint32_t)b];
                    got += rt_floor16(v);
                }
                double r = (double)want[3 * (size_t)f + (size_t)a] - (double)got;
                d2 += r * r;
            }
            if (sqrt(d2) > e->worst) {
                e->worst = sqrt(d2);
                e->worst_frame = ev_frame(f, frames, all);
            }
        }
        for (uint32_t s = 0; s < n; s++)
            for (int a = 0; a < 3; a++)
                val[3 * ((size_t)s * x->coord.n + i) + (size_t)a] = (float)cc[3 * s + (uint32_t)a];
        for (int a = 0; a < 3; a++) {
            if (!range_ok(c, (float)off[a])) goto done;
            val[3 * ((size_t)n * x->coord.n + i) + (size_t)a] = (float)off[a];
        }
    }
    rc = 0;
done:
    niffi_free(c->al, rt);
    niffi_free(c->al, want);
    return rc;
}

static int put_combine(ev *e, const ev_group *g, int lit)
{
    const niff_view_part *p = &e->m->part[g->part];
    ev_index x;
    memset(&x, 0, sizeof x);
    float *val = NULL;
    if (index_group(e, g, &x)) goto fail;
    val = niffi_calloc(e->c->al, 3 * ((size_t)g->set_num + 1) * x.coord.n + 1, sizeof *val);
    if (!val) {
        nvf_fail(e->c, NIFF_E_OUT_OF_MEMORY, NULL, "out of memory");
        goto fail;
    }
    if (combine_coords(e, g, &x, val)) goto fail;
    nvfo *o = &e->c->out;
    nvfo_u16(o, g->vtx.n);
    nvfo_u16(o, x.coord.n);
    if (lit) nvfo_u16(o, x.norm.n);
    nvfo_u16(o, g->set_num + (g->origin ? 1u : 0u));
    if (g->origin) {
        nvfo_u16(o, local_joint(e, EV_ORIGIN));
        nvfo_u16(o, x.coord.n);
        if (lit) nvfo_u16(o, x.norm.n);
        for (uint32_t i = 0; i < x.coord.n; i++) {
            nvfo_u16(o, i);
            for (int a = 0; a < 3; a++)
                nvfo_f32(o,
                         runtime_float(val[3 * ((size_t)g->set_num * x.coord.n + i) + (size_t)a]));
            nvfo_f32(o, 0.0f);
        }
        if (lit)
            for (uint32_t i = 0; i < x.norm.n; i++) {
                nvfo_u16(o, i);
                for (int a = 0; a < 3; a++) nvfo_f32(o, 0.0f);
            }
    }
    for (uint32_t s = 0; s < g->set_num; s++) {
        uint32_t j = g->set[s];
        nvfo_u16(o, local_joint(e, p->node[j]));
        nvfo_u16(o, x.coord.n);
        if (lit) nvfo_u16(o, x.norm.n);
        for (uint32_t i = 0; i < x.coord.n; i++) {
            uint32_t k = x.coord.v[i];
            nvfo_u16(o, i);
            for (int a = 0; a < 3; a++)
                nvfo_f32(o, runtime_float(val[3 * ((size_t)s * x.coord.n + i) + (size_t)a]));
            nvfo_f32(o, p->weight[(size_t)j * p->vtx_num + k]);
        }
        if (lit)
            for (uint32_t i = 0; i < x.norm.n; i++) {
                uint32_t v = x.norm.v[i];
                float w = p->weight[(size_t)j * p->vtx_num + e->m->vtx_index[v]], n[3];
                combine_normal(e, v, j, n);
                nvfo_u16(o, i);
                for (int a = 0; a < 3; a++) nvfo_f32(o, runtime_float(n[a] * 127.0f * w));
            }
    }
    put_group_vertices(e, g, &x, lit);
    niffi_free(e->c->al, val);
    index_free(e, &x);
    return 0;
fail:
    niffi_free(e->c->al, val);
    index_free(e, &x);
    return -1;
}

/* ---- the vertex groups ------------------------------------------------------ */

typedef struct ev_piece {
    uint32_t group, offset, slot, count;
} ev_piece;

typedef struct ev_pieces {
    ev_piece *v;
    uint32_t n;
    size_t cap;
} ev_pieces;

static int piece_add(ev *e, ev_pieces *a, ev_piece p)
{
    niff_code rc = niffi_grow(e->c->al, &a->v, &a->cap, (size_t)a->n + 1, 8, 0);
    if (rc != NIFF_E_OK) {
        nvf_fail(e->c, rc, NULL, "%s", niffi_grow_message(rc));
        return -1;
    }
    a->v[a->n++] = p;
    return 0;
}

static void put_piece(nvfo *o, const ev_pieces *a, uint32_t k)
{
    ev_piece z = {0, 0, 0, 0}, p = k < a->n ? a->v[k] : z;
    nvfo_u16(o, p.group);
    nvfo_u16(o, p.offset);
    nvfo_u8(o, p.slot);
    nvfo_u8(o, p.count);
}

/* Cuts the primitive's triangles into batches, appends each batch's
 * vertices to their groups and writes the vertex groups into `vg` (a byte
 * buffer written after the groups). */
typedef struct ev_batches {
    niffi_n64_batch *batch;
    uint32_t *order;
    uint8_t *tri_slot;
    uint32_t *slot; /* per mesh vertex, within its batch */
    niffi_n64_loads loads;
    ev_pieces piece[EV_KINDS];
    uint32_t *batch_piece; /* per batch and kind: first piece; [batches][3] + 1 */
} ev_batches;

static int batch_up(ev *e, const niff_view_primitive *pr, ev_batches *b)
{
    nvf_cv *c = e->c;
    size_t tn = pr->tri_num;
    b->batch = niffi_calloc(c->al, tn + 1, sizeof *b->batch);
    b->order = niffi_calloc(c->al, 3 * tn + 1, sizeof *b->order);
    b->tri_slot = niffi_calloc(c->al, 3 * tn + 1, 1);
    b->slot = niffi_calloc(c->al, e->m->vtx_num + 1, sizeof *b->slot);
    b->batch_piece = niffi_calloc(c->al, (tn + 1) * EV_KINDS + 1, sizeof *b->batch_piece);
    if (!b->batch || !b->order || !b->tri_slot || !b->slot || !b->batch_piece) {
        nvf_fail(c, NIFF_E_OUT_OF_MEMORY, NULL, "out of memory");
        return -1;
    }
    if (niffi_n64_batches(pr->index, tn, c->o.vtx_cache, b->batch, b->order, &b->loads)) {
        nvf_fail(c, NIFF_E_INVALID_ARGUMENT, NULL, "vertex cache %u", (unsigned)c->o.vtx_cache);
        return -1;
    }
    uint32_t load = c->o.vtx_load;
    for (uint32_t bi = 0, first = 0; bi < b->loads.batches; first += b->batch[bi++].vtx_num) {
        uint32_t slot = 0;
        for (uint32_t kind = 0; kind < EV_KINDS; kind++) {
            b->batch_piece[bi * EV_KINDS + kind] = b->piece[kind].n;
            for (uint32_t g = 0; g < e->group_num; g++) {
                ev_group *gr = &e->group[g];
                if (gr->kind != kind) continue;
                uint32_t start = gr->vtx.n;
                for (uint32_t k = 0; k < b->batch[bi].vtx_num; k++) {
                    uint32_t v = b->order[first + k];
                    if (e->vi[v].group != g) continue;
                    b->slot[v] = slot + gr->vtx.n - start;
                    nvfo_u32s_push(&c->out, &gr->vtx, v);
                }
                uint32_t n = gr->vtx.n - start;
                for (uint32_t d = 0; d < n; d += load) {
                    uint32_t piece = n - d < load ? n - d : load;
                    ev_piece p = {gr->index, start + d, slot + d, piece};
                    if (piece_add(e, &b->piece[kind], p)) return -1;
                }
                slot += n;
            }
        }
        for (uint32_t t = b->batch[bi].first_tri; t < b->batch[bi].first_tri + b->batch[bi].tri_num;
             t++)
            for (int k = 0; k < 3; k++)
                b->tri_slot[3 * (size_t)t + (size_t)k] =
                    (uint8_t)b->slot[pr->index[3 * (size_t)t + (size_t)k]];
    }
    for (uint32_t g = 0; g < e->group_num; g++)
        if (e->group[g].vtx.n > 0xffffu) {
            nvf_fail(c, NIFF_E_NVF_LIMIT, NULL, "an envelope group of more than 65535 vertices");
            return -1;
        }
    if (c->out.failed) {
        nvf_fail(c, NIFF_E_OUT_OF_MEMORY, NULL, "out of memory");
        return -1;
    }
    return 0;
}

static uint32_t vertex_group_count(const ev_batches *b)
{
    uint32_t n = 0;
    for (uint32_t bi = 0; bi < b->loads.batches; bi++) {
        uint32_t most = 1;
        for (uint32_t kind = 0; kind < EV_KINDS; kind++) {
            uint32_t end = bi + 1 < b->loads.batches ? b->batch_piece[(bi + 1) * EV_KINDS + kind]
                                                     : b->piece[kind].n;
            uint32_t k = end - b->batch_piece[bi * EV_KINDS + kind];
            if (k > most) most = k;
        }
        n += most;
    }
    return n;
}

static void put_vertex_groups(ev *e, const niff_view_primitive *pr, const ev_batches *b)
{
    (void)pr;
    nvfo *o = &e->c->out;
    nvfo_u32(o, vertex_group_count(b));
    for (uint32_t bi = 0; bi < b->loads.batches; bi++) {
        uint32_t most = 1, from[EV_KINDS], num[EV_KINDS];
        for (uint32_t kind = 0; kind < EV_KINDS; kind++) {
            uint32_t end = bi + 1 < b->loads.batches ? b->batch_piece[(bi + 1) * EV_KINDS + kind]
                                                     : b->piece[kind].n;
            from[kind] = b->batch_piece[bi * EV_KINDS + kind];
            num[kind] = end - from[kind];
            if (num[kind] > most) most = num[kind];
        }
        for (uint32_t k = 0; k < most; k++) {
            for (uint32_t kind = 0; kind < EV_KINDS; kind++) {
                /* a kind with no pieces has no array (NULL + 0 is undefined) */
                ev_pieces view = {b->piece[kind].v ? b->piece[kind].v + from[kind] : NULL,
                                  num[kind], 0};
                put_piece(o, &view, k);
            }
            for (int z = 0; z < 4; z++) nvfo_u8(o, 0); /* no modifications */
            nvfo_u8(o, 0);                             /* no prim colour */
            int last = k + 1 == most;
            nvfo_u32(o, last ? b->batch[bi].tri_num : 0);
            if (last)
                nvfo_raw(o, b->tri_slot + 3 * (size_t)b->batch[bi].first_tri,
                         3 * (size_t)b->batch[bi].tri_num);
        }
    }
}

static void batches_free(ev *e, ev_batches *b)
{
    const niff_allocator *al = e->c->al;
    niffi_free(al, b->batch);
    niffi_free(al, b->order);
    niffi_free(al, b->tri_slot);
    niffi_free(al, b->slot);
    niffi_free(al, b->batch_piece);
    for (int k = 0; k < EV_KINDS; k++) niffi_free(al, b->piece[k].v);
}

/* ---- the whole ---------------------------------------------------------------- */

/* The envelope's node order: the parts' nodes in part order. */
static void order_joints(ev *e)
{
    uint32_t used[256], n = e->joint_num;
    memcpy(used, e->joint, n * sizeof *used);
    e->joint_num = 0;
    for (uint32_t p = 0; p < e->m->part_num; p++)
        for (uint32_t j = 0; j < e->m->part[p].node_num; j++)
            for (uint32_t k = 0; k < n; k++)
                if (used[k] == e->m->part[p].node[j]) {
                    local_joint(e, used[k]);
                    break;
                }
    for (uint32_t k = 0; k < n; k++)
        if (used[k] == EV_ORIGIN) local_joint(e, EV_ORIGIN);
    for (uint32_t g = 0; g < e->group_num; g++)
        if (e->group[g].kind == EV_RIGID)
            e->group[g].joint = local_joint(e, used[e->group[g].joint]);
}

/* The XFMI at the world origin (a root XLAT 0 0 0 holding it), once. */
static uint32_t origin_tap(nvf_cv *c)
{
    if (c->origin_tap != NIFF_NONE) return c->origin_tap;
    c->origin_tap = nvfo_begin(&c->out, "XFMI", "envelope_origin.XFMI");
    nvfo_end(&c->out);
    uint32_t x = nvfo_begin(&c->out, "XLAT", "envelope_origin.XLAT");
    float zero[3] = {0, 0, 0};
    nvfo_f32s(&c->out, zero, 3);
    nvfo_nodes(&c->out, &c->origin_tap, 1);
    nvfo_end(&c->out);
    nvfo_root(&c->out, x);
    return c->origin_tap;
}

static uint32_t write_evv(ev *e, const niff_view_primitive *pr, const char *base)
{
    nvf_cv *c = e->c;
    int lit = e->vm->lit != 0;
    ev_batches b;
    memset(&b, 0, sizeof b);
    uint32_t node = NIFF_NONE;
    if (batch_up(e, pr, &b)) goto done;
    char name[220];
    snprintf(name, sizeof name, "%s.%s", base, lit ? "EVVN" : "EVVC");
    node = nvfo_begin(&c->out, lit ? "EVVN" : "EVVC", name);
    nvfo_u32(&c->out, NVF_SEGMENT_VTX);
    nvfo_u16(&c->out, e->joint_num);
    uint32_t count[EV_KINDS] = {0, 0, 0};
    for (uint32_t g = 0; g < e->group_num; g++) count[e->group[g].kind]++;
    nvfo_u16(&c->out, count[EV_RIGID]);
    for (uint32_t g = 0; g < e->group_num && !c->failed; g++) {
        const ev_group *gr = &e->group[g];
        if (gr->kind != EV_RIGID) continue;
        nvfo_u16(&c->out, gr->joint);
        nvfo_u16(&c->out, gr->vtx.n);
        for (uint32_t i = 0; i < gr->vtx.n; i++) {
            uint32_t v = gr->vtx.v[i];
            nvf_vtx x;
            if (nvf_vtx14(c, e->m, e->vm, v, e->vi[v].pos, e->vi[v].nrm, e->tw, e->th, &x))
                goto done;
            nvf_put_vtx(c, &x);
        }
    }
    nvfo_u16(&c->out, count[EV_MORPH]);
    for (uint32_t g = 0; g < e->group_num && !c->failed; g++)
        if (e->group[g].kind == EV_MORPH && put_morph(e, &e->group[g], lit)) goto done;
    nvfo_u16(&c->out, count[EV_COMBINE]);
    for (uint32_t g = 0; g < e->group_num && !c->failed; g++)
        if (e->group[g].kind == EV_COMBINE && put_combine(e, &e->group[g], lit)) goto done;
    put_vertex_groups(e, pr, &b);
    nvfo_end(&c->out);
done:
    batches_free(e, &b);
    return c->failed ? NIFF_NONE : node;
}

uint32_t nvf_envelope(nvf_cv *c, const niff_view_mesh *m, uint32_t pi, const char *base)
{
    const niff_view_primitive *pr = &m->prim[pi];
    ev e;
    memset(&e, 0, sizeof e);
    e.c = c;
    e.m = m;
    e.vm = &c->view->material[pr->material];
    if (e.vm->texture != NIFF_NONE && c->txtr[e.vm->texture] != NIFF_NONE)
        nvf_texture_size(c, e.vm->texture, &e.tw, &e.th);
    size_t pv = 0;
    for (uint32_t p = 0; p < m->part_num; p++)
        if (m->part[p].vtx_num > pv) pv = m->part[p].vtx_num;
    e.vi = niffi_calloc(c->al, m->vtx_num + 1, sizeof *e.vi);
    e.map = niffi_calloc(c->al, pv + m->vtx_num + 1, sizeof *e.map);
    uint32_t envg = NIFF_NONE;
    if (!e.vi || !e.map) {
        nvf_fail(c, NIFF_E_OUT_OF_MEMORY, NULL, "out of memory");
        goto done;
    }
    for (uint32_t v = 0; v < m->vtx_num; v++) e.vi[v].group = NIFF_NONE;
    for (size_t i = 0; i < 3 * (size_t)pr->tri_num; i++) {
        uint32_t v = pr->index[i];
        if (e.vi[v].group == NIFF_NONE && classify(&e, v)) goto done;
    }
    order_joints(&e);
    uint32_t seen[EV_KINDS] = {0, 0, 0};
    for (uint32_t g = 0; g < e.group_num; g++) e.group[g].index = seen[e.group[g].kind]++;
    if (seen[EV_RIGID] > 0xffffu || seen[EV_MORPH] > 0xffffu || seen[EV_COMBINE] > 0xffffu) {
        nvf_fail(c, NIFF_E_NVF_LIMIT, NULL, "an envelope of more than 65535 groups");
        goto done;
    }
    for (uint32_t j = 0; j < e.joint_num; j++)
        if (e.joint[j] == EV_ORIGIN) origin_tap(c);
    uint32_t evv = write_evv(&e, pr, base);
    if (evv == NIFF_NONE) goto done;
    if (e.worst > EV_NOTE_DISTANCE)
        nvf_note(c,
                 "Shape %u: a blended vertex %.1f NVF units off at frame %u (the runtime floors "
                 "each joint's term, clamps weights to 0..1)",
                 (unsigned)m->shape, e.worst, (unsigned)e.worst_frame);
    char name[220];
    snprintf(name, sizeof name, "%s.ENVG", base);
    envg = nvfo_begin(&c->out, "ENVG", name);
    nvfo_u32(&c->out, evv);
    nvfo_u32(&c->out, e.joint_num);
    for (uint32_t j = 0; j < e.joint_num; j++) {
        for (int k = 0; k < 9 + 9 + 3; k++) nvfo_f32(&c->out, 0.0f);
        for (int k = 0; k < 3; k++) nvfo_f32(&c->out, 1.0f);
    }
    nvfo_end(&c->out);
    /* the joint matrices: orientation, scaled orientation, position, scale from each XFMI */
    for (uint32_t j = 0; j < e.joint_num; j++) {
        uint32_t tap = e.joint[j] == EV_ORIGIN ? c->origin_tap : NVFO_TAP_BIT | e.joint[j];
        nvfo_ref_add(&c->out, 0, 9, envg, 0, (uint16_t)(9 * j), tap, 3, 0);
        nvfo_ref_add(&c->out, 0, 9, envg, 1, (uint16_t)(9 * j), tap, 4, 0);
        nvfo_ref_add(&c->out, 0, 3, envg, 2, (uint16_t)(3 * j), tap, 2, 0);
        nvfo_ref_add(&c->out, 0, 3, envg, 3, (uint16_t)(3 * j), tap, 0, 0);
    }
done:
    for (uint32_t g = 0; g < e.group_num; g++) nvfo_u32s_free(&c->out, &e.group[g].vtx);
    niffi_free(c->al, e.group);
    niffi_free(c->al, e.vi);
    niffi_free(c->al, e.map);
    return c->failed ? NIFF_NONE : envg;
}
