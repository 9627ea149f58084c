/* Envelope evaluation (include/niff/eval.h): one sweep over the units of a
 * compiled envelope (envelope.h), serially or split into tasks.
 *
 * First the node matrices: each node the envelope uses gets its world
 * matrix and normal matrix once (not once per part) in the output buffer's
 * working space, and each MorphPart its angle. Then every unit is one
 * kernel call with the matrices of its part's nodes. Nothing is allocated
 * and nothing is checked: compile did that. */
#include <string.h>

#include "niff/eval.h"

#include "eval/envelope.h"
#include "eval/mat.h"
#include "eval/skin.h"
#include "rules/rules.h"
#include "util/bytes.h"

/* The stamp after the matrices (envelope.h): a buffer whose stamp says so
 * holds, in every slot, a matrix and its normal matrix from an earlier
 * evaluation with this layout. */
static void make_stamp(const struct niffi_compiled_envelope *in, uint32_t stamp[NIFFI_MAT_STAMP])
{
    uint64_t at = (uint64_t)in->mat_at;
    stamp[0] = 0x4e4d4331u; /* "NMC1" */
    stamp[1] = in->mat_num;
    stamp[2] = (uint32_t)at;
    stamp[3] = (uint32_t)(at >> 16 >> 16);
}

/* The node matrices of an evaluation, and the angle of every MorphPart. A
 * node whose world matrix is, bit for bit, the one already in its slot
 * keeps its normal matrix: the same function of the same bits. */
static void prepare(const niff_compiled_envelope *env, const niff_mat34 *world, float *out)
{
    const struct niffi_compiled_envelope *in = env->internal_;
    niffi_skin_mat *mat = (niffi_skin_mat *)(void *)(out + in->mat_at);
    float *stamp_at = out + in->mat_at + (size_t)in->mat_num * NIFFI_SKIN_MAT_FLOATS;
    uint32_t stamp[NIFFI_MAT_STAMP];
    int kept;
    make_stamp(in, stamp);
    kept = niffi_same_bytes(stamp_at, stamp, sizeof stamp);
    for (uint32_t s = 0; s < in->mat_num; s++) {
        const niff_mat34 *w = &world[in->mat_node[s]];
        if (kept && niffi_same_bytes(mat[s].m.m, w->m, sizeof w->m)) continue;
        memcpy(mat[s].m.m, w->m, sizeof mat[s].m.m);
        niffi_mat34_normal(&mat[s].n, &mat[s].m);
    }
    if (!kept) memcpy(stamp_at, stamp, sizeof stamp);
    for (uint32_t k = env->full_weighted_part_num + env->weighted_part_num; k < env->part_num;
         k++) {
        const niff_eval_part *p = &env->part[k];
        const niff_mat34 *m0 = &world[p->node[0]], *m1 = &world[p->node[1]];
        float x0[3], x1[3];
        /* the world X axes; interior: the angle between -x0 and x1 (§6.2) */
        for (int r = 0; r < 3; r++) {
            x0[r] = in->morph_interior ? -m0->m[r][0] : m0->m[r][0];
            x1[r] = m1->m[r][0];
        }
        out[p->angle] = niffi_vec3_angle_deg(x0, x1);
    }
}

/* Identity slots for matrices made on the stack. */
static const uint32_t own_slot[NIFFI_BLEND_COPY_MAX] = {0, 1, 2, 3, 4, 5, 6, 7};

static void run_unit(const niff_compiled_envelope *env, const niffi_unit *u,
                     const niffi_skin_mat *mat, float *out)
{
    const struct niffi_compiled_envelope *in = env->internal_;
    const niffi_skin_kernels *k = in->kernels;
    const niffi_stream *s = &in->stream[u->stream];
    size_t table = (size_t)s->chunks * s->arrays * NIFFI_SKIN_CHUNK;
    size_t first = (size_t)u->first * s->arrays * NIFFI_SKIN_CHUNK;
    size_t at = (size_t)u->first * NIFFI_SKIN_CHUNK;
    int pos = (s->attrs & NIFFI_SKIN_POS) != 0, nrm = (s->attrs & NIFFI_SKIN_NRM) != 0;
    niffi_skin_job jb;
    niffi_skin_mat local[NIFFI_BLEND_COPY_MAX];
    jb.in = s->data + first;
    jb.in_b = NULL;
    jb.frac = 0.0f;
    jb.chunks = u->count;
    jb.attrs = s->attrs;
    jb.node_num = s->node_num;
    jb.mat = mat;
    jb.slot = s->slot;
    for (int a = 0; a < 3; a++) {
        jb.out[a] = pos ? out + s->out[a] + at : NULL;
        jb.out[a + 3] = nrm ? out + s->out[a + 3] + at : NULL;
    }
    switch (s->kind) {
    case NIFFI_STREAM_RIGID:
        jb.mat = &mat[s->slot[0]];
        k->rigid(&jb);
        break;
    case NIFFI_STREAM_PERNODE: k->pernode(&jb); break;
    case NIFFI_STREAM_BLEND:
        if (s->copy) { /* each node's matrix after its copy transform */
            for (uint32_t j = 0; j < s->node_num; j++) {
                niffi_mat34_mul(&local[j].m, &mat[s->slot[j]].m, &s->copy[j].m);
                niffi_mat34_mul(&local[j].n, &mat[s->slot[j]].n, &s->copy[j].n);
            }
            jb.mat = local;
            jb.slot = own_slot;
        }
        k->blend(&jb);
        break;
    default: { /* NIFFI_STREAM_MORPH */
        uint32_t i0, i1;
        float frac;
        niffi_morph_select(s->table_num, out[env->part[s->part].angle], in->morph_nearest,
                           NIFFI_MORPH_DOUBLE, &i0, &i1, &frac);
        jb.slot = NULL;
        jb.mat = &mat[s->slot[0]];
        if (!(frac > 0.0f) || i0 == i1) { /* an exact table entry */
            jb.in = s->data + i0 * table + first;
            k->rigid(&jb);
        } else {
            jb.in = s->data + i0 * table + first;
            jb.in_b = s->data + i1 * table + first;
            jb.frac = frac;
            k->morph(&jb);
        }
        break;
    }
    }
}

static void run_units(const niff_compiled_envelope *env, uint32_t from, uint32_t to, float *out)
{
    const struct niffi_compiled_envelope *in = env->internal_;
    const niffi_skin_mat *mat = (const niffi_skin_mat *)(const void *)(out + in->mat_at);
    for (uint32_t u = from; u < to; u++) run_unit(env, &in->unit[u], mat, out);
}

void niff_envelope_evaluate(const niff_compiled_envelope *env, const niff_mat34 *node_world,
                            float *out)
{
    prepare(env, node_world, out);
    run_units(env, 0, env->internal_->unit_num, out);
}

/* ----------------------------------------------------------------- tasks */

typedef struct task_ctx {
    const niff_compiled_envelope *env;
    float *out;
    uint32_t task_num;
} task_ctx;

/* The first unit of task t: the first whose cost starts at or after t/T of
 * the total (t = T gives unit_num; every unit costs more than 0). */
static uint32_t task_start(const struct niffi_compiled_envelope *in, uint32_t t, uint32_t tasks)
{
    uint64_t target = in->cost_total / tasks * t + in->cost_total % tasks * t / tasks;
    uint32_t lo = 0, hi = in->unit_num;
    while (lo < hi) {
        uint32_t mid = lo + (hi - lo) / 2u;
        if (in->begin[mid] < target)
            lo = mid + 1u;
        else
            hi = mid;
    }
    return lo;
}

static void run_task(void *ctx, uint32_t t)
{
    const task_ctx *tc = ctx;
    const struct niffi_compiled_envelope *in = tc->env->internal_;
    if (t >= tc->task_num) return;
    run_units(tc->env, task_start(in, t, tc->task_num), task_start(in, t + 1u, tc->task_num),
              tc->out);
}

void niff_envelope_evaluate_parallel(const niff_compiled_envelope *env,
                                     const niff_mat34 *node_world, float *out,
                                     const niff_eval_parallel *par)
{
    task_ctx tc;
    tc.env = env;
    tc.out = out;
    tc.task_num = par && par->task_num ? par->task_num : 1u;
    prepare(env, node_world, out);
    if (par && par->parallel_for) {
        par->parallel_for(par->user, tc.task_num, run_task, &tc);
    } else {
        for (uint32_t t = 0; t < tc.task_num; t++) run_task(&tc, t);
    }
}
