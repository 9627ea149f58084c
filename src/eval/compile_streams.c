/* Envelope compile, passes 2 and 3 (compile_internal.h): the output
 * layout of every part, the plan of its streams (how many floats, which
 * WeightedParts run from one copy), matrix slots, and the chunked streams
 * of envelope.h filled from the file's groups; then the units. */
#include <string.h>

#include "eval/compile_internal.h"
#include "util/alloc.h"
#include "util/arena.h"

/* ------------------------------------------------------------------ sizes */

/* Adds an array of `floats` floats to a size count; 0 on overflow. */
static int add_size(size_t *total, size_t floats)
{
    size_t r = niffi_compile_round_up(floats);
    if (r < floats || *total > SIZE_MAX / 8u - r) return 0;
    *total += r;
    return 1;
}

/* ----------------------------------------------------------- float buffers */

/* The next `floats` floats of the compiled buffer, zeroed (the padding of
 * the last chunk must be 0); the plan counted exactly these requests. */
static float *take(compile_ctx *c, size_t floats)
{
    float *p = c->buf + c->used;
    memset(p, 0, floats * sizeof(float));
    c->used += niffi_compile_round_up(floats);
    return p;
}

/* Output arrays of one part. */
void niffi_compile_layout_part(compile_ctx *c, niff_eval_part *p)
{
    p->x = c->out_used, c->out_used += niffi_compile_round_up(p->vtx_num);
    p->y = c->out_used, c->out_used += niffi_compile_round_up(p->vtx_num);
    p->z = c->out_used, c->out_used += niffi_compile_round_up(p->vtx_num);
    p->nx = c->out_used, c->out_used += niffi_compile_round_up(p->nv_num);
    p->ny = c->out_used, c->out_used += niffi_compile_round_up(p->nv_num);
    p->nz = c->out_used, c->out_used += niffi_compile_round_up(p->nv_num);
    if (p->kind == NIFF_TAG_MORPH_PART) p->angle = c->out_used, c->out_used += NIFFI_ARRAY_ALIGN;
}

/* ---------------------------------------------------------------- streams */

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
void niffi_compile_plan_part(compile_ctx *c, const niff_eval_part *ep, size_t *floats,
                             uint32_t *streams)
{
    uint32_t n = ep->vtx_num, nn = ep->nv_num, tables = 1;
    arrays3 a;
    int ok;
    if (ep->kind == NIFF_TAG_MORPH_PART) tables = c->env->morph_part[ep->index].table_num;
    if (ep->kind == NIFF_TAG_WEIGHTED_PART) {
        w_plan *pl = &c->wplan[ep->index];
        pl->one_copy = !(c->flags & NIFF_EVAL_PER_NODE_COPIES) &&
                       niffi_compile_consistent_copies(c, ep->index, n, nn, &pl->copy);
        if (c->failed) return;
    }
    a = part_arrays(c, ep);
    if (n > 0 && nn == n)
        ok = plan_stream(floats, streams, n, a.both, tables);
    else
        ok = plan_stream(floats, streams, n, a.pos, tables) &&
             plan_stream(floats, streams, nn, a.nrm, tables);
    if (!ok) niffi_compile_fail_at(c, NIFF_E_LIMIT_ALLOC, "", "envelope too large to compile");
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

void niffi_compile_fill_fw(compile_ctx *c, uint32_t at)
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

void niffi_compile_fill_w(compile_ctx *c, uint32_t at)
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
    if (nn && nn != n && !(wn = niffi_compile_normal_weights(c, ep->index, n, nn))) {
        niffi_compile_fail_at(c, NIFF_E_OUT_OF_MEMORY, "", "out of memory compiling the envelope");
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

void niffi_compile_fill_m(compile_ctx *c, uint32_t at)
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
int niffi_compile_make_units(compile_ctx *c)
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
