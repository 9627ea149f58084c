/* Spec rules written once, as predicates over the model, for every pass that
 * needs them: the checker reports a broken rule (with the code and severity
 * it chooses), the evaluator's compile step refuses what it cannot evaluate,
 * and the builder refuses to make it. A predicate says which rule is broken
 * and names the offending field (member, spec name, array index); it never
 * formats a diagnostic, so each caller keeps its own wording and severity.
 *
 * This room sits above format/ (the model and its layout) and below check/,
 * eval/ and build/, which all use it and never each other. */
#ifndef NIFFI_RULES_H
#define NIFFI_RULES_H

#include <stddef.h>
#include <stdint.h>

#include "niff/codes.h"
#include "niff/model.h"

/* ---- groups ---------------------------------------------------------------------- */

/* The group lists are named by the REF_* code of an index into them
 * (NIFF_E_REF_VTX_GROUP ... NIFF_E_REF_WEIGHT_GROUP, NIFF_E_REF_ST_GROUP). */

/* Number of groups in the list of `code` (0 for a code that is no group list). */
uint32_t niffi_group_count(const niff_file *f, niff_code code);
/* Length of group `index` of the list of `code`; 0 if out of range. */
uint32_t niffi_group_len(const niff_file *f, niff_code code, uint32_t index);
/* "VtxGroup", and the unit of its entries, "vertices". */
const char *niffi_group_kind(niff_code code);
const char *niffi_group_unit(niff_code code);

/* ---- MorphPart table_num (§4.4) ------------------------------------------------- */

/* table_num is 9, 17, 33 or 65. */
int niffi_table_num_ok(uint32_t table_num);

/* ---- index alignment of per-node groups and table entries (§4.3, §4.4) ----------
 *
 * Vertex i of a WeightedPart is entry i of every per-node VtxGroup,
 * VtxNvGroup and WeightGroup (weight_num = vtx_num), triangle k entry k of
 * every per-node TriNvGroup and TriColorGroup; a MorphPart's table entries are
 * aligned the same way. 0xffffffff in a group index means "this part has no
 * data of that kind" and counts as a group of length 0 (docs/decisions.md,
 * "Index alignment and 0xffffffff"), so all of one kind are 0xffffffff, or
 * none is and all have one length. A WeightGroup index of 0xffffffff and an
 * index out of range are reference errors, not alignment ones: they are
 * skipped here.
 *
 * Vertex colours follow R11: the non-empty per-node VtxColorGroups must be
 * aligned; an empty one (or 0xffffffff) beside a non-empty one is what some
 * real files write (colours then come from the non-empty group). */

/* One rule, in the order the checker reports them. */
typedef enum niffi_align_rule {
    NIFFI_ALIGN_VTX,       /* VtxGroups and WeightGroups: NIFF_E_WP_VTX_ALIGN / MORPH_ALIGN */
    NIFFI_ALIGN_VTX_NV,    /* VtxNvGroups: NIFF_E_WP_VTX_NV_ALIGN / MORPH_ALIGN */
    NIFFI_ALIGN_TRI_NV,    /* TriNvGroups: NIFF_E_WP_TRI_ALIGN / MORPH_ALIGN */
    NIFFI_ALIGN_TRI_COLOR, /* TriColorGroups: NIFF_E_WP_TRI_ALIGN / MORPH_ALIGN */
    NIFFI_ALIGN_VTX_COLOR, /* VtxColorGroups: NIFF_E_WP_VTX_COLOR_ALIGN / _ONE (R11) / MORPH_ALIGN
                            */
    NIFFI_ALIGN_RULE_NUM
} niffi_align_rule;

/* The per-node (or per-entry) group indices of one part: entry j of array k
 * is at arrays[k] + j * stride bytes, so both the model's parallel arrays
 * (stride 4) and the builder's arrays of structs can be checked. */
enum {
    NIFFI_AG_WEIGHT, /* weight_group_index (WeightedPart only; NULL for a MorphPart) */
    NIFFI_AG_VTX,
    NIFFI_AG_VTX_NV,
    NIFFI_AG_TRI_NV,
    NIFFI_AG_VTX_COLOR,
    NIFFI_AG_TRI_COLOR,
    NIFFI_AG_NUM
};
typedef struct niffi_align_view {
    int morph;    /* a MorphPart's table entries (else a WeightedPart's slots) */
    uint32_t num; /* slots (n + e) or table_num */
    size_t stride;
    const uint32_t *arrays[NIFFI_AG_NUM];
} niffi_align_view;

niffi_align_view niffi_align_view_weighted(const niff_weighted_part *p);
niffi_align_view niffi_align_view_morph(const niff_morph_part *p);

/* What a broken alignment rule found: the offending entry and the one it
 * was compared with. */
typedef struct niffi_misalign {
    niff_code code;              /* the rule: WP_VTX_ALIGN, WP_VTX_NV_ALIGN, WP_TRI_ALIGN,
                                    WP_VTX_COLOR_ALIGN, WP_VTX_COLOR_ONE or MORPH_ALIGN */
    int array;                   /* NIFFI_AG_* of the offending field */
    size_t member;               /* its offsetof in niff_weighted_part / niff_morph_part */
    const char *name;            /* its spec name ("weight_vtx_nv_group_index") */
    uint32_t slot;               /* its index */
    niff_code list;              /* the REF_* code of its groups */
    uint32_t group;              /* its value (0xffffffff: no group) */
    uint32_t len;                /* that group's length (0 for 0xffffffff) */
    uint32_t ref_slot;           /* the entry it was compared with, */
    uint32_t ref_group, ref_len; /* its group and that group's length */
} niffi_misalign;

/* Checks one rule; returns 1 when it holds, 0 when broken (then *m says
 * where; m may be NULL). */
int niffi_align_check(const niff_file *f, const niffi_align_view *v, niffi_align_rule rule,
                      niffi_misalign *m);

#endif
