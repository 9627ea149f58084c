/* The Envelope System's structural rules (§4.3, §4.4): table_num, and the
 * index alignment of a WeightedPart's per-node groups and of a MorphPart's
 * table entries (rules.h says how 0xffffffff counts). */
#include <math.h>
#include <string.h>

#include "rules/rules.h"

int niffi_table_num_ok(uint32_t t)
{
    return t == 9 || t == 17 || t == 33 || t == 65;
}

void niffi_morph_select(uint32_t table_num, float theta_deg, int nearest,
                        niffi_morph_precision precision, uint32_t *i0, uint32_t *i1, float *frac)
{
    double last, f, fl;
    uint32_t k;
    if (table_num < 2) {
        *i0 = *i1 = 0;
        *frac = 0.0f;
        return;
    }
    last = (double)(table_num - 1u);
    if (precision == NIFFI_MORPH_FLOAT)
        f = (double)(theta_deg * (float)(table_num - 1u) / 180.0f);
    else
        f = (double)theta_deg * last / 180.0;
    if (!(f > 0.0)) f = 0.0; /* also NaN */
    if (f > last) f = last;
    if (nearest) {
        k = (uint32_t)floor(f + 0.5);
        if (k > table_num - 1u) k = table_num - 1u;
        *i0 = *i1 = k;
        *frac = 0.0f;
        return;
    }
    fl = floor(f);
    k = (uint32_t)fl;
    *i0 = k;
    *i1 = k + 1u < table_num ? k + 1u : k;
    *frac = *i1 == k ? 0.0f : (float)(f - fl);
}

/* ---- weight_index_tri (§4.5, R8) --------------------------------------------------- */

int niffi_weight_tri_corner(const niff_envelope_tri *t, const unsigned char usable[3])
{
    int last = -1;
    for (int c = 0; c < 3; c++)
        if (t->envelope_vtx[c].kind_of_envelope_part == NIFF_TAG_WEIGHTED_PART &&
            (!usable || usable[c]))
            last = c;
    return last;
}

uint32_t niffi_weight_index_tri(const niff_envelope_tri *t)
{
    if (t->kind_of_envelope_for_tri == NIFF_TAG_FULL_WEIGHTED_PART) return NIFF_NONE;
    int c = niffi_weight_tri_corner(t, NULL);
    return c < 0 ? NIFF_NONE : t->envelope_vtx[c].weight_index;
}

/* ---- views ------------------------------------------------------------------------ */

niffi_align_view niffi_align_view_weighted(const niff_weighted_part *p)
{
    niffi_align_view v;
    memset(&v, 0, sizeof v);
    v.num = p->affected_node_num + p->external_affected_obj_num;
    v.stride = sizeof(uint32_t);
    v.arrays[NIFFI_AG_WEIGHT] = p->weight_group_index;
    v.arrays[NIFFI_AG_VTX] = p->weight_vtx_group_index;
    v.arrays[NIFFI_AG_VTX_NV] = p->weight_vtx_nv_group_index;
    v.arrays[NIFFI_AG_TRI_NV] = p->weight_tri_nv_group_index;
    v.arrays[NIFFI_AG_VTX_COLOR] = p->weight_vtx_color_group_index;
    v.arrays[NIFFI_AG_TRI_COLOR] = p->weight_tri_color_group_index;
    return v;
}

niffi_align_view niffi_align_view_morph(const niff_morph_part *p)
{
    niffi_align_view v;
    memset(&v, 0, sizeof v);
    v.morph = 1;
    v.num = p->table_num;
    v.stride = sizeof(uint32_t);
    v.arrays[NIFFI_AG_VTX] = p->morph_vtx_group_index;
    v.arrays[NIFFI_AG_VTX_NV] = p->morph_vtx_nv_group_index;
    v.arrays[NIFFI_AG_TRI_NV] = p->morph_tri_nv_group_index;
    v.arrays[NIFFI_AG_VTX_COLOR] = p->morph_vtx_color_group_index;
    v.arrays[NIFFI_AG_TRI_COLOR] = p->morph_tri_color_group_index;
    return v;
}

/* The list each array indexes, and its field in the model's structs. */
static const niff_code array_list[NIFFI_AG_NUM] = {
    NIFF_E_REF_WEIGHT_GROUP, NIFF_E_REF_VTX_GROUP,       NIFF_E_REF_VTX_NV_GROUP,
    NIFF_E_REF_TRI_NV_GROUP, NIFF_E_REF_VTX_COLOR_GROUP, NIFF_E_REF_TRI_COLOR_GROUP};

#define WP_(m)                              \
    {                                       \
        offsetof(niff_weighted_part, m), #m \
    }
#define MP_(m)                           \
    {                                    \
        offsetof(niff_morph_part, m), #m \
    }
static const struct {
    size_t member;
    const char *name;
} array_field[2][NIFFI_AG_NUM] = {{WP_(weight_group_index), WP_(weight_vtx_group_index),
                                   WP_(weight_vtx_nv_group_index), WP_(weight_tri_nv_group_index),
                                   WP_(weight_vtx_color_group_index),
                                   WP_(weight_tri_color_group_index)},
                                  {{0, ""},
                                   MP_(morph_vtx_group_index),
                                   MP_(morph_vtx_nv_group_index),
                                   MP_(morph_tri_nv_group_index),
                                   MP_(morph_vtx_color_group_index),
                                   MP_(morph_tri_color_group_index)}};
#undef WP_
#undef MP_

static uint32_t entry(const niffi_align_view *v, int array, uint32_t j)
{
    return *(const uint32_t *)(const void *)((const unsigned char *)v->arrays[array] +
                                             (size_t)j * v->stride);
}

/* The length entry j of `array` stands for, or -1 when it is skipped (out of
 * range, or a WeightGroup's 0xffffffff: reference errors). */
static int64_t entry_len(const niff_file *f, const niffi_align_view *v, int array, uint32_t j)
{
    uint32_t g = entry(v, array, j);
    niff_code list = array_list[array];
    if (g == NIFF_NONE) return list == NIFF_E_REF_WEIGHT_GROUP ? -1 : 0;
    if (g >= niffi_group_count(f, list)) return -1;
    return niffi_group_len(f, list, g);
}

static void describe(const niffi_align_view *v, niffi_misalign *m, niff_code code, int array,
                     uint32_t slot, uint32_t len, uint32_t ref_slot, int ref_array,
                     uint32_t ref_len)
{
    if (!m) return;
    m->code = code;
    m->array = array;
    m->member = array_field[v->morph][array].member;
    m->name = array_field[v->morph][array].name;
    m->slot = slot;
    m->list = array_list[array];
    m->group = entry(v, array, slot);
    m->len = len;
    m->ref_slot = ref_slot;
    m->ref_group = entry(v, ref_array, ref_slot);
    m->ref_len = ref_len;
}

/* Every kept entry of the arrays a[0..n-1] has the length of the first kept
 * one (all of them share that reference: VtxGroups and WeightGroups). */
static int same_length(const niff_file *f, const niffi_align_view *v, const int *a, int n,
                       niff_code code, niffi_misalign *m)
{
    int have = 0, ref_array = 0;
    uint32_t ref_len = 0, ref_slot = 0;
    for (int k = 0; k < n; k++) {
        if (!v->arrays[a[k]]) continue;
        for (uint32_t j = 0; j < v->num; j++) {
            int64_t len = entry_len(f, v, a[k], j);
            if (len < 0) continue;
            if (!have) {
                have = 1, ref_array = a[k], ref_slot = j, ref_len = (uint32_t)len;
            } else if ((uint32_t)len != ref_len) {
                describe(v, m, code, a[k], j, (uint32_t)len, ref_slot, ref_array, ref_len);
                return 0;
            }
        }
    }
    return 1;
}

/* R11: the non-empty VtxColorGroups aligned; an empty one beside them is
 * WP_VTX_COLOR_ONE (reported after any misalignment). */
static int vtx_colors(const niff_file *f, const niffi_align_view *v, niffi_misalign *m)
{
    uint32_t filled = NIFF_NONE, filled_len = 0, empty = NIFF_NONE;
    for (uint32_t j = 0; j < v->num; j++) {
        int64_t len = entry_len(f, v, NIFFI_AG_VTX_COLOR, j);
        if (len < 0) continue;
        if (len == 0) {
            if (empty == NIFF_NONE) empty = j;
        } else if (filled == NIFF_NONE) {
            filled = j, filled_len = (uint32_t)len;
        } else if ((uint32_t)len != filled_len) {
            describe(v, m, NIFF_E_WP_VTX_COLOR_ALIGN, NIFFI_AG_VTX_COLOR, j, (uint32_t)len, filled,
                     NIFFI_AG_VTX_COLOR, filled_len);
            return 0;
        }
    }
    if (filled != NIFF_NONE && empty != NIFF_NONE) {
        describe(v, m, NIFF_E_WP_VTX_COLOR_ONE, NIFFI_AG_VTX_COLOR, empty, 0, filled,
                 NIFFI_AG_VTX_COLOR, filled_len);
        return 0;
    }
    return 1;
}

int niffi_align_check(const niff_file *f, const niffi_align_view *v, niffi_align_rule rule,
                      niffi_misalign *m)
{
    static const int vtx[2] = {NIFFI_AG_VTX, NIFFI_AG_WEIGHT};
    niff_code morph = NIFF_E_MORPH_ALIGN;
    int one;
    switch (rule) {
    case NIFFI_ALIGN_VTX:
        return same_length(f, v, vtx, v->morph ? 1 : 2, v->morph ? morph : NIFF_E_WP_VTX_ALIGN, m);
    case NIFFI_ALIGN_VTX_NV:
        one = NIFFI_AG_VTX_NV;
        return same_length(f, v, &one, 1, v->morph ? morph : NIFF_E_WP_VTX_NV_ALIGN, m);
    case NIFFI_ALIGN_TRI_NV:
        one = NIFFI_AG_TRI_NV;
        return same_length(f, v, &one, 1, v->morph ? morph : NIFF_E_WP_TRI_ALIGN, m);
    case NIFFI_ALIGN_TRI_COLOR:
        one = NIFFI_AG_TRI_COLOR;
        return same_length(f, v, &one, 1, v->morph ? morph : NIFF_E_WP_TRI_ALIGN, m);
    case NIFFI_ALIGN_VTX_COLOR:
        one = NIFFI_AG_VTX_COLOR;
        if (v->morph) return same_length(f, v, &one, 1, morph, m);
        return vtx_colors(f, v, m);
    default: return 1;
    }
}
