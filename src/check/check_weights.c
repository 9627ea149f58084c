/* Weight values (§4.6, R9): every weight of every WeightGroup is a percent
 * in 0..100, and for each vertex of a WeightedPart the weights of its
 * per-node WeightGroups sum to 100. Real files have sums a few percent short
 * (one vertex of an SDK file sums to 97.4), so a sum off by more than the
 * tolerance (niff_check_opts.weight_sum_tolerance, default 0.5 points) is a
 * warning, not an error. */
#include <math.h>
#include <stdio.h>

#include "check/check_internal.h"

static int weight_ok(float w)
{
    return isfinite(w) && w >= 0.0f && w <= 100.0f;
}

/* A NaN or infinite weight poisons every blend it is in: an error. A finite
 * one outside 0..100 (an exporter's rounding, a negative lobe) still blends:
 * a warning. */

static void ranges(niffi_check *c)
{
    const niff_weight_list *l = &c->f->weight_list;
    for (uint32_t i = 0; i < l->weight_group_num; i++) {
        const niff_weight_group *g = &l->weight_group[i];
        niffi_at at;
        niffi_at_set(&at, &niffi_t_weight_group, g, NULL, "WeightList.weight_group", i);
        for (uint32_t k = 0; k < g->weight_num; k++)
            if (!isfinite(g->weight[k]))
                niffi_check_field(c, NIFF_E_WEIGHT_NOT_FINITE, &at,
                                  NIFFI_F(niff_weight_group, weight), k, "%g is not a number",
                                  (double)g->weight[k]);
            else if (!weight_ok(g->weight[k]))
                niffi_check_field(c, NIFF_E_WEIGHT_RANGE, &at, NIFFI_F(niff_weight_group, weight),
                                  k, "%g is not a percent in 0..100", (double)g->weight[k]);
    }
}

static void sums(niffi_check *c, uint32_t e, uint32_t p, const niff_weighted_part *w)
{
    const niff_weight_list *l = &c->f->weight_list;
    uint32_t slots = w->affected_node_num + w->external_affected_obj_num, n = NIFF_NONE;
    for (uint32_t s = 0; s < slots; s++) {
        uint32_t g = w->weight_group_index[s];
        if (g >= l->weight_group_num) return; /* a reference error */
        if (l->weight_group[g].weight_num < n) n = l->weight_group[g].weight_num;
    }
    if (n == NIFF_NONE) return;
    const niff_weight_group *first = &l->weight_group[w->weight_group_index[0]];
    niffi_at at;
    niffi_at_set(&at, &niffi_t_weight_group, first, NULL, "WeightList.weight_group",
                 w->weight_group_index[0]);
    for (uint32_t v = 0; v < n; v++) {
        double sum = 0;
        int ok = 1;
        for (uint32_t s = 0; s < slots; s++) {
            float x = l->weight_group[w->weight_group_index[s]].weight[v];
            ok &= weight_ok(x);
            sum += x;
        }
        if (ok && fabs(sum - 100.0) > (double)c->weight_sum_tolerance)
            niffi_check_field(c, NIFF_E_WEIGHT_SUM, &at, NIFFI_F(niff_weight_group, weight), v,
                              "the %u weights of vertex %u of EnvelopeList.envelope[%u]."
                              "weighted_part[%u] sum to %.4g %%, not 100 +- %g (real files are "
                              "sometimes a few percent short, R9)",
                              slots, v, e, p, sum, (double)c->weight_sum_tolerance);
    }
}

void niffi_check_weights(niffi_check *c)
{
    if (!c->niff2) return;
    ranges(c);
    if (!niffi_check_wants(c, NIFF_E_WEIGHT_SUM)) return;
    const niff_envelope_list *l = &c->f->envelope_list;
    for (uint32_t e = 0; e < l->envelope_num; e++)
        for (uint32_t p = 0; p < l->envelope[e].weighted_part_num; p++)
            sums(c, e, p, &l->envelope[e].weighted_part[p]);
}
