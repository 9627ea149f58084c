/* The links the schema states (format/schema.h, niffi_field.ref/link/kinds),
 * resolved against a model: the one place that knows which list an index
 * points into, how many elements it has, and what 0xffffffff, 0x80000000
 * and a kind_of_* word mean for it. */
#include "rules/rules.h"

uint32_t niffi_target_count(const niff_file *f, niff_code ref)
{
    const niffi_target *t = niffi_target_of(ref);
    if (!t) return 0;
    const uint8_t *list = (const uint8_t *)f + t->list_member;
    return niffi_get_u32(list, t->count_member);
}

const void *niffi_target_elem(const niff_file *f, niff_code ref, uint32_t i)
{
    const niffi_target *t = niffi_target_of(ref);
    if (!t) return NULL;
    const uint8_t *list = (const uint8_t *)f + t->list_member;
    if (i >= niffi_get_u32(list, t->count_member)) return NULL;
    const uint8_t *arr = *(const uint8_t *const *)niffi_member(list, t->array_member);
    return arr ? arr + (size_t)i * t->elem_size : NULL;
}

uint32_t niffi_kind_bit(uint32_t tag)
{
    for (int b = 0; b < NIFFI_K_NUM; b++)
        if (niffi_kinds[b].tag == tag) return 1u << b;
    return 0;
}

niff_code niffi_kind_ref(uint32_t tag)
{
    for (int b = 0; b < NIFFI_K_NUM; b++)
        if (niffi_kinds[b].tag == tag) return niffi_kinds[b].ref;
    return NIFF_E_OK;
}

const char *niffi_kind_name(uint32_t tag)
{
    for (int b = 0; b < NIFFI_K_NUM; b++)
        if (niffi_kinds[b].tag == tag) return niffi_kinds[b].name;
    return "?";
}

uint32_t niffi_kind_tags(uint32_t kinds, uint32_t *out)
{
    uint32_t n = 0;
    for (int b = 0; b < NIFFI_K_NUM; b++)
        if (kinds & (1u << b)) out[n++] = niffi_kinds[b].tag;
    return n;
}

uint32_t niffi_link_value(const niffi_field *fl, const void *elem, uint32_t k)
{
    if (fl->kind != NIFFI_ARR_U32) return niffi_get_u32(elem, fl->member);
    const uint32_t *a = *(const uint32_t *const *)niffi_member(elem, fl->member);
    return a ? a[k] : NIFF_NONE;
}

/* `value` against the list of `ref`. */
static niffi_link_state in_list(const niff_file *f, niff_code ref, uint32_t flags, uint32_t value,
                                niffi_link_at *out)
{
    out->ref = ref;
    out->index = value;
    out->count = niffi_target_count(f, ref);
    out->elem = NULL;
    if (value == NIFF_NONE)
        return (flags & NIFFI_LINK_NONE_OK) ? NIFFI_LINK_ABSENT : NIFFI_LINK_NONE_BAD;
    if ((flags & NIFFI_LINK_SHAPE_MAT) && value == NIFF_USE_SHAPE_MAT)
        return NIFFI_LINK_USE_SHAPE_MAT;
    if ((flags & NIFFI_LINK_SWITCH) && (value & NIFF_LINK_SWITCH_BIT)) {
        out->ref = NIFF_E_REF_SWITCH;
        out->index = value & ~NIFF_LINK_SWITCH_BIT;
        out->count = niffi_target_count(f, NIFF_E_REF_SWITCH);
        if (out->index >= out->count) return NIFFI_LINK_SWITCH_RANGE;
        out->elem = niffi_target_elem(f, NIFF_E_REF_SWITCH, out->index);
        return NIFFI_LINK_TO_SWITCH;
    }
    if (!niffi_target_of(ref)) return NIFFI_LINK_NOT_LIST;
    if (value >= out->count) return NIFFI_LINK_RANGE;
    out->elem = niffi_target_elem(f, ref, value);
    return NIFFI_LINK_OK;
}

niffi_link_state niffi_link_check(const niff_file *f, niff_code ref, uint32_t flags, uint32_t value)
{
    niffi_link_at at;
    return in_list(f, ref, flags, value, &at);
}

niffi_link_state niffi_link_resolve(const niff_file *f, const niffi_field *fl, const void *elem,
                                    uint32_t k, niffi_link_at *out)
{
    uint32_t v = niffi_link_value(fl, elem, k);
    out->value = v;
    out->kind = NIFF_NONE;
    if (!(fl->link & NIFFI_LINK_BY_KIND)) return in_list(f, (niff_code)fl->ref, fl->link, v, out);
    niffi_field kf = *fl;
    kf.member = fl->kind_member;
    uint32_t kind = niffi_link_value(&kf, elem, k);
    out->kind = kind;
    out->ref = NIFF_E_OK;
    out->index = v;
    out->count = 0;
    out->elem = NULL;
    if (!(niffi_kind_bit(kind) & fl->kinds)) return NIFFI_LINK_BAD_KIND;
    if (kind == NIFF_NONE) return v == NIFF_NONE ? NIFFI_LINK_EXT_NODE : NIFFI_LINK_EXT_NODE_BAD;
    niff_code ref = niffi_kind_ref(kind);
    if (ref == NIFF_E_OK) return NIFFI_LINK_NOT_LIST;
    return in_list(f, ref, fl->link & ~NIFFI_LINK_NONE_OK, v, out);
}
