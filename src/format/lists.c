/* Public names and counts of the lists. */
#include "format/schema.h"
#include "niff/niff.h"

const char *niff_version_string(void)
{
    return NIFF_VERSION_STRING;
}

unsigned niff_features(void)
{
    unsigned features = 0;
#ifdef NIFF_HAVE_SPNG
    features |= NIFF_FEATURE_PNG;
#endif
    return features;
}

const char *niff_list_name(niff_list_id id)
{
    return (unsigned)id < NIFF_LIST_COUNT ? niffi_lists[id].name : "?";
}

uint32_t niff_list_tag(niff_list_id id)
{
    return (unsigned)id < NIFF_LIST_COUNT ? niffi_lists[id].tag : NIFF_NONE;
}

uint32_t niff_list_count(const niff_file *f, niff_list_id id)
{
    if ((unsigned)id >= NIFF_LIST_COUNT) return 0;
    if (id == NIFF_LIST_SCENE) return 1;
    /* every list's first count field is its element count; ColorList and
     * VectorList add their second */
    const niffi_type *t = niffi_lists[id].type;
    const void *list = (const uint8_t *)f + niffi_lists[id].model_member;
    uint32_t n = 0;
    for (const niffi_field *fl = t->fields; fl->kind != NIFFI_END; fl++)
        if (fl->kind == NIFFI_ELEMS || fl->kind == NIFFI_RAW_ELEMS)
            n += niffi_field_count(fl, list);
    return n;
}
