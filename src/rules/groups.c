/* The group lists (VtxList, VectorList, ColorList, StList, WeightList): how
 * many groups each has, how long a group is, and their names, all read from
 * the schema's link targets (niffi_target). */
#include "rules/rules.h"

/* The target of a group list's code, or NULL for any other code. */
static const niffi_target *group_target(niff_code code)
{
    const niffi_target *t = niffi_target_of(code);
    return t && t->len_member != NIFFI_NO_MEMBER ? t : NULL;
}

uint32_t niffi_group_count(const niff_file *f, niff_code code)
{
    return group_target(code) ? niffi_target_count(f, code) : 0;
}

uint32_t niffi_group_len(const niff_file *f, niff_code code, uint32_t i)
{
    const niffi_target *t = group_target(code);
    const void *g = t ? niffi_target_elem(f, code, i) : NULL;
    return g ? niffi_get_u32(g, t->len_member) : 0;
}

const char *niffi_group_kind(niff_code code)
{
    const niffi_target *t = group_target(code);
    return t ? t->elem_name : "group";
}

const char *niffi_group_unit(niff_code code)
{
    const niffi_target *t = group_target(code);
    return t ? t->entries : "entries";
}
