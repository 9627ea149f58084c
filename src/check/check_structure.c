/* Structure rules: which lists are present and in what order (warnings:
 * readers find lists by tag, R2/R3), and this_*_index = position for every
 * element (an error: Nintendo's checknb2 checks it).
 *
 * Tags, element and list sizes, size arrays, extension block sizes,
 * file_size, the version word, duplicated lists and bytes left over are
 * enforced by the reader (01xx codes): the checker always works on bytes that
 * were read, so a file that breaks one of those is reported with the
 * reader's code. The size fields the reader does not need (FileHeader
 * *_list_num_byte, every *_header_size) are compared in check_sizes.c. */
#include <stdio.h>

#include "check/check_internal.h"

/* ---- lists ------------------------------------------------------------------ */

static uint32_t list_offset(const niff_file *f, niff_list_id id)
{
    /* `offset` is the first member of every list struct and of niff_scene */
    return *(const uint32_t *)((const uint8_t *)f + niffi_lists[id].model_member);
}

static void check_lists(niffi_check *c)
{
    const niff_file *f = c->f;
    int present[NIFF_LIST_COUNT] = {0};
    for (uint32_t k = 0; k < f->list_order_num; k++)
        if ((unsigned)f->list_order[k] < NIFF_LIST_COUNT) present[f->list_order[k]] = 1;

    /* out of place: a list that comes after one the spec puts behind it */
    int max_id = -1;
    for (uint32_t k = 0; k < f->list_order_num; k++) {
        int id = (int)f->list_order[k];
        if ((unsigned)id >= NIFF_LIST_COUNT) continue;
        if (id < max_id)
            niffi_check_add(c, NIFF_E_LIST_ORDER, 1, list_offset(f, (niff_list_id)id),
                            niffi_lists[id].name, "comes after %s; spec section 2.1 puts it before",
                            niffi_lists[max_id].name);
        else
            max_id = id;
    }

    int want = c->niff2 ? NIFF_LIST_COUNT : NIFF_LIST_FIRST_NIFF2;
    for (int id = 0; id < want; id++) {
        if (present[id]) continue;
        /* where it would be: before the next present list of the spec order */
        uint32_t at = f->file_header.file_size;
        for (int n = id + 1; n < NIFF_LIST_COUNT; n++)
            if (present[n]) {
                at = list_offset(f, (niff_list_id)n);
                break;
            }
        if (c->niff2 && (id == NIFF_LIST_CLUSTER || id == NIFF_LIST_EXTERNAL_NAME))
            niffi_check_add(c, NIFF_E_LIST_ABSENT, 1, at, niffi_lists[id].name,
                            "absent; NIFF 2.0 files have all 28 lists, but real creator-3 files "
                            "lack this one (R3)");
        else
            niffi_check_add(c, NIFF_E_LIST_MISSING, 1, at, niffi_lists[id].name,
                            "missing; NIFF %s files have all %d lists", c->niff2 ? "2.0" : "1.0",
                            want);
    }
}

void niffi_check_structure(niffi_check *c)
{
    check_lists(c);
    niffi_check_this_index(c); /* the schema's this_*_index fields, walked in check_links.c */
}
