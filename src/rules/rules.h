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

#include "format/schema.h"

/* ---- links (links.c): the link facts of the schema, resolved ----------------------- */

/* Elements in the list of a REF_* code (0 for a code that names no list). */
uint32_t niffi_target_count(const niff_file *f, niff_code ref);
/* Element i of that list, or NULL when out of range. */
const void *niffi_target_elem(const niff_file *f, niff_code ref, uint32_t i);

/* The NIFFI_K_* bit of a kind_of_* word (0 for a word that is no kind). */
uint32_t niffi_kind_bit(uint32_t tag);
/* REF_* code of the list a kind word names (NIFF_E_OK: none, or no list). */
niff_code niffi_kind_ref(uint32_t tag);
/* "TAG_JOINT_LIST"; "0xffffffff (external)"; "?" for other words. */
const char *niffi_kind_name(uint32_t tag);
/* The tags of the NIFFI_K_* bits in `kinds`, in message order, into
 * out[NIFFI_K_NUM]; returns how many. */
uint32_t niffi_kind_tags(uint32_t kinds, uint32_t *out);

/* Value of a U32 field, or entry k of an ARR_U32 one (NIFF_NONE when the
 * array is missing). */
uint32_t niffi_link_value(const niffi_field *fl, const void *elem, uint32_t k);

/* What an index field holds, read with its link facts. */
typedef enum niffi_link_state {
    NIFFI_LINK_OK,            /* an element of the target: out->elem */
    NIFFI_LINK_ABSENT,        /* 0xffffffff where the field allows it */
    NIFFI_LINK_NONE_BAD,      /* 0xffffffff where it does not */
    NIFFI_LINK_RANGE,         /* out of range of the target (out->count elements) */
    NIFFI_LINK_TO_SWITCH,     /* 0x80000000 | N: Switch N (out->index) */
    NIFFI_LINK_SWITCH_RANGE,  /* that, with N out of range of SwitchList */
    NIFFI_LINK_USE_SHAPE_MAT, /* 0x80000000 in Part mat_index: the Shape's Mat */
    NIFFI_LINK_BAD_KIND,      /* the kind_of_* word is not among the allowed kinds */
    NIFFI_LINK_EXT_NODE,      /* kind 0xffffffff and index 0xffffffff: an external node */
    NIFFI_LINK_EXT_NODE_BAD,  /* kind 0xffffffff but the index is not 0xffffffff */
    NIFFI_LINK_NOT_LIST       /* no list target (a link the rules resolve in context) */
} niffi_link_state;

typedef struct niffi_link_at {
    niff_code ref;  /* the target's REF_* code (by kind for BY_KIND) */
    uint32_t value; /* the field's value */
    uint32_t kind;  /* BY_KIND: the kind_of_* word */
    uint32_t index; /* the element (or Switch) it names */
    uint32_t count; /* elements in the target */
    const void *elem;
} niffi_link_at;

/* Resolve entry k (any k for a scalar) of link field fl of element elem. */
niffi_link_state niffi_link_resolve(const niff_file *f, const niffi_field *fl, const void *elem,
                                    uint32_t k, niffi_link_at *out);
/* The same for a value not (yet) in a model: `value` for a field of `ref`
 * with NIFFI_LINK_* flags (the builder's arguments). */
niffi_link_state niffi_link_check(const niff_file *f, niff_code ref, uint32_t flags,
                                  uint32_t value);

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

/* ---- MorphPart table selection (envelope.c, §4.4, §6) ----------------------------
 *
 * table_num ∈ {9, 17, 33, 65} tables, entry t at angle t · 180 / (table_num − 1)
 * degrees. For an angle theta_deg (computed by the caller, §6.2): with
 * f = theta_deg · (table_num − 1) / 180 clamped to [0, table_num − 1]
 * (a NaN angle counts as 0),
 *   linear  (nearest == 0): i0 = ⌊f⌋, i1 = min(i0 + 1, table_num − 1),
 *                            frac = f − ⌊f⌋ (0 at the last entry)
 *   nearest (nearest != 0): i0 = i1 = ⌊f + 0.5⌋ (halves round up), frac = 0
 * table_num < 2 gives i0 = i1 = 0, frac = 0 (the caller validates
 * table_num; any value >= 2 works).
 *
 * One rule, two precisions for f: the evaluator computes it in double
 * (exact at every table angle: t·180/(N−1) · (N−1) / 180 rounds to t); the
 * glTF exporter's morph weights have always been computed in float, and its
 * files stay byte-identical. Everything after f is exact in both. */
typedef enum niffi_morph_precision {
    NIFFI_MORPH_DOUBLE, /* f = (double)theta · (N − 1) / 180 (niff_envelope_evaluate) */
    NIFFI_MORPH_FLOAT   /* f = theta · (float)(N − 1) / 180.0f (niff_gltf_export weights) */
} niffi_morph_precision;
void niffi_morph_select(uint32_t table_num, float theta_deg, int nearest,
                        niffi_morph_precision precision, uint32_t *i0, uint32_t *i1, float *frac);

/* ---- weight_index_tri (envelope.c, §4.5, R8) -------------------------------------
 *
 * An EnvelopeTri repeats the weight_index of its last corner in a
 * WeightedPart; a triangle a FullWeightedPart owns, or one with no such
 * corner, has 0xffffffff (what real files write). */

/* The corner (0-2) whose weight_index weight_index_tri repeats: the last in a
 * WeightedPart among those usable[] marks (NULL: all), or -1. */
int niffi_weight_tri_corner(const niff_envelope_tri *t, const unsigned char usable[3]);
/* The weight_index_tri of t. */
uint32_t niffi_weight_index_tri(const niff_envelope_tri *t);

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

/* ---- AnimGroup (anim.c, §3.14) ------------------------------------------------- */

/* anim_rot_mtx_order is one of the six NIFF_ANIM_ROT_ORDER_* values. */
int niffi_rot_order_ok(uint32_t order);
/* The NIFF 2.0 words of an AnimGroup whose Anims are its whole animation:
 * no channel (use_animation_channel 0, every channel count 0) and no
 * constraint (every kind_of_*_constraint_node, its node and its external
 * name pair 0xffffffff). The builder's new AnimGroups and the upgrade of a
 * NIFF 1.0 one both take them. */
void niffi_anim_group_niff2_defaults(niff_anim_group *g);

/* ---- Mats (mat.c, §2-2, §3.10, §3.11) --------------------------------------------- */

/* The Mat a triangle takes: its Part's mat_index unless that is
 * NIFF_USE_SHAPE_MAT or 0xffffffff, else the Shape's shape_mat_link, else
 * the Obj's obj_mat_link (the lowest level that gives one wins); 0xffffffff
 * when none does. Pass NIFF_NONE for a level the caller looks at apart. */
uint32_t niffi_mat_of(uint32_t part_mat, uint32_t shape_mat, uint32_t obj_mat);

/* Inputs of a MAT_TYPE_NIFF combiner word, as the NIFF_MAT_CC_NIFF_* colour
 * bits: vertex colour, triangle colour, primitive colour, texture 0, 1. */
enum {
    NIFFI_CC_VTX = 0x01u,
    NIFFI_CC_TRI = 0x02u,
    NIFFI_CC_PRIM = 0x04u,
    NIFFI_CC_TEX0 = 0x08u,
    NIFFI_CC_TEX1 = 0x10u,
    NIFFI_CC_ALL = 0x1fu
};
/* The NIFFI_CC_* inputs word's colour bits (alpha == 0) or alpha bits
 * (alpha != 0) name; 0 for 0xffffffff (no input). */
unsigned niffi_cc_niff_inputs(uint32_t word, int alpha);

/* ---- names (names.c, §3.16) ------------------------------------------------------ */

/* A byte a name may hold: 0x21-0x7e. */
int niffi_name_char_ok(unsigned char ch);
/* Position of the first byte of s a name may not hold, or NIFFI_NAME_OK. */
#define NIFFI_NAME_OK ((size_t)-1)
size_t niffi_name_bad_char(const char *s);

#endif
