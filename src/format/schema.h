/* The layout of every NIFF structure as data.
 *
 * Each structure is a niffi_type: a list of fields in file order, each with
 * its spec name, its kind and where it lives in the model struct. The reader,
 * the writer, the visitor (dump), the differ and the checker's offset lookup
 * all walk these same tables, so the layout is written down exactly once. */
#ifndef NIFFI_SCHEMA_H
#define NIFFI_SCHEMA_H

#include <stddef.h>
#include <stdint.h>

#include "niff/codes.h"
#include "niff/model.h"

typedef enum niffi_kind {
    NIFFI_END,
    NIFFI_TAG,         /* constant tag word `arg` */
    NIFFI_VTAG,        /* tag word stored in `member` (variant elements) */
    NIFFI_U32,         /* stored word */
    NIFFI_F32,         /* stored float */
    NIFFI_SIZE,        /* size of the whole structure: checked on read, computed on write */
    NIFFI_HSIZE,       /* *_header_size: kept; `arg` = expected value, 0 = end of the size arrays */
    NIFFI_NEBSIZE,     /* nintendo_extension_block_size (member) */
    NIFFI_UEBSIZE,     /* user_extension_block_size (member) */
    NIFFI_ARR_U32,     /* uint32_t *member, count */
    NIFFI_ARR_F32,     /* float *member, count */
    NIFFI_RECS,        /* array of untagged records of `type`, count */
    NIFFI_ELEMS,       /* array of tagged elements of `type` (each with a size), count */
    NIFFI_SIZEARR,     /* list header size array of the ELEMS whose pointer is `arg` (offsetof) */
    NIFFI_INLINE_U32,  /* uint32_t member[arg] */
    NIFFI_INLINE_RECS, /* member[arg] records of `type` */
    NIFFI_NEB,         /* start of the NintendoExtensionBlock; NIFF 2.0 fields follow */
    NIFFI_NEB_END,     /* rest of the NEB -> niff_blob `member` */
    NIFFI_UEB,         /* the UserExtensionBlock -> niff_blob `member` */
    NIFFI_REFAREA, /* TriGroup reference area: niff_tri_ref_area `member`, FULL flag `arg`, KEY flag
                      arg<<1 */
    NIFFI_TEXAREA, /* Tex TexDataArea: niff_tex_data_area `member` */
    NIFFI_REST_BYTES, /* niff_blob `member`: the rest of the structure before its NEB and UEB */
    NIFFI_REST_WORDS, /* uint32_t *member, count member `count`: likewise, as words */
    NIFFI_NAME,       /* char *member + uint32_t pad member `count`: rest of the structure */
    NIFFI_VARIANT,    /* element array (like ELEMS) whose type is chosen by its tag: `variants` */
    NIFFI_RAW_ELEMS   /* niff_blob *member, count: elements kept as raw bytes (split by the size
                         array) */
} niffi_kind;

#define NIFFI_NO_MEMBER 0xffffu

struct niffi_type;

/* How many items an array field has. */
typedef uint32_t (*niffi_count_fn)(const void *elem);

typedef struct niffi_variant {
    uint32_t tag;
    const struct niffi_type *type;
} niffi_variant;

/* ---- links: what an index field points at ----------------------------------------
 *
 * A U32 or ARR_U32 field that indexes another list says so in the schema:
 * its target (the REF_* code of that list, NIFF_E_OK for none), how
 * 0xffffffff and the other special values are read, and for an index whose
 * list a kind_of_* word picks, that word's field and the kinds it may
 * name. The rules (src/rules/links.c) resolve a link from these facts; the
 * checker, builder, evaluator and exporter ask them. */
enum {
    NIFFI_LINK_NONE_OK = 1u << 0,   /* 0xffffffff: no link (else NONE_NOT_ALLOWED) */
    NIFFI_LINK_SWITCH = 1u << 1,    /* 0x80000000 | N names Switch N instead (§3.15) */
    NIFFI_LINK_SHAPE_MAT = 1u << 2, /* 0x80000000: the Shape's Mat (Part mat_index, §3.10) */
    NIFFI_LINK_BY_KIND = 1u << 3,   /* the list is the one kind_member names (`ref` unused) */
    NIFFI_LINK_KIND = 1u << 4,      /* the field is a kind_of_* word: one of `kinds` */
    NIFFI_LINK_THIS = 1u << 5,      /* this_*_index: the element's own position */
    NIFFI_LINK_RULE = 1u << 6,      /* a rule of rules/ or check/ decides more than the range */
    NIFFI_LINK_EXTERNAL = 1u << 7   /* an ExternalNameList index of an external reference */
};

/* The values a kind_of_* word may take, as bits of niffi_field.kinds, in
 * the order messages list them (niffi_kinds[] gives each bit's tag). */
enum {
    NIFFI_K_OBJ = 1u << 0,           /* TAG_OBJ_LIST */
    NIFFI_K_CHAIN_ROOT = 1u << 1,    /* TAG_CHAIN_ROOT_LIST */
    NIFFI_K_JOINT = 1u << 2,         /* TAG_JOINT_LIST */
    NIFFI_K_EFFECTOR = 1u << 3,      /* TAG_EFFECTOR_LIST */
    NIFFI_K_EXTERNAL = 1u << 4,      /* 0xffffffff: an external node (or none) */
    NIFFI_K_TRI_GROUP = 1u << 5,     /* TAG_TRI_GROUP */
    NIFFI_K_ENVELOPE = 1u << 6,      /* TAG_ENVELOPE */
    NIFFI_K_CLUSTER_SHAPE = 1u << 7, /* TAG_CLUSTER_SHAPE */
    NIFFI_K_FULL_WEIGHTED = 1u << 8, /* TAG_FULL_WEIGHTED_PART */
    NIFFI_K_WEIGHTED = 1u << 9,      /* TAG_WEIGHTED_PART */
    NIFFI_K_MORPH = 1u << 10,        /* TAG_MORPH_PART */
    NIFFI_K_CLUSTER = 1u << 11,      /* TAG_CLUSTER */
    NIFFI_K_NUM = 12,
    NIFFI_K_NODES = NIFFI_K_OBJ | NIFFI_K_CHAIN_ROOT | NIFFI_K_JOINT | NIFFI_K_EFFECTOR,
    NIFFI_K_GEOMETRY = NIFFI_K_TRI_GROUP | NIFFI_K_ENVELOPE | NIFFI_K_CLUSTER_SHAPE,
    NIFFI_K_PARTS = NIFFI_K_FULL_WEIGHTED | NIFFI_K_WEIGHTED | NIFFI_K_MORPH
};

/* One kind bit: its tag word, its name in messages, and the REF_* code of
 * the list its index then points into (NIFF_E_OK when the element is not a
 * list element of its own: an envelope part, a Cluster). */
typedef struct niffi_kind_tag {
    uint32_t tag;
    const char *name; /* "TAG_JOINT_LIST" */
    niff_code ref;
} niffi_kind_tag;
extern const niffi_kind_tag niffi_kinds[NIFFI_K_NUM];

typedef struct niffi_field {
    niffi_kind kind;
    const char *name; /* spec field name (for REFAREA: the area's prefix, e.g. "vtx") */
    uint16_t member;  /* offsetof in the struct */
    uint16_t count;   /* offsetof of the count member, or NIFFI_NO_MEMBER */
    uint16_t count2;  /* offsetof of a second count added to the first, or NIFFI_NO_MEMBER */
    uint32_t arg;
    const struct niffi_type *type;
    niffi_count_fn count_fn; /* overrides count/count2 */
    const niffi_variant *variants;
    /* links (0 for a field that is no index) */
    uint16_t ref;   /* niff_code REF_* of the target list (0: no target) */
    uint16_t link;  /* NIFFI_LINK_* */
    uint16_t kinds; /* NIFFI_K_*: the kinds a KIND field (or the kind of a BY_KIND one) allows */
    uint16_t kind_member; /* BY_KIND: offsetof the kind_of_* word (its entry k for an array) */
} niffi_field;

/* The list a REF_* code names: where its elements are and what messages
 * call them. Group lists also say how many entries one group has. */
typedef struct niffi_target {
    niff_code code;         /* NIFF_E_REF_VTX_NV_GROUP */
    const char *list_name;  /* "VectorList" */
    const char *array_name; /* "vtx_nv_group": the element array's spec name */
    const char *unit;       /* "VtxNvGroups": the elements, in messages */
    const char *elem_name;  /* "VtxNvGroup" */
    const char *entries;    /* "normals": what a group holds ("entries" for no group) */
    size_t list_member;     /* offsetof(niff_file, vector_list) */
    uint16_t count_member;  /* offsetof the element count in the list struct */
    uint16_t array_member;  /* offsetof the element array in the list struct */
    size_t elem_size;       /* bytes of one element */
    uint16_t len_member;    /* groups: offsetof the entry count in one element, else NO_MEMBER */
} niffi_target;
/* The target of a REF_* code (NIFF_E_REF_NAME ... NIFF_E_REF_COLOR_PALETTE), or NULL. */
const niffi_target *niffi_target_of(niff_code code);

typedef struct niffi_type {
    const char *name;       /* spec structure name ("WeightedPart") */
    size_t struct_size;     /* sizeof the model struct */
    uint16_t offset_member; /* offsetof(offset), or NIFFI_NO_MEMBER for records */
    niff_code size_code;    /* code when contents disagree with its size field */
    const niffi_field *fields;
} niffi_type;

/* One entry per list (niff_list_id order). */
typedef struct niffi_list_desc {
    const char *name;          /* "EnvelopeList" */
    const char *num_byte_name; /* FileHeader field: "envelope_list_num_byte" */
    uint32_t tag;
    size_t model_member;  /* offsetof(niff_file, envelope_list) */
    size_t header_member; /* offsetof(niff_file_header, envelope_list_num_byte) */
    const niffi_type *type;
} niffi_list_desc;

extern const niffi_list_desc niffi_lists[NIFF_LIST_COUNT];
extern const niffi_type niffi_t_file_header;

/* Structure types, named after the model structs. */
extern const niffi_type niffi_t_scene, niffi_t_env, niffi_t_cam, niffi_t_light, niffi_t_dir_light,
    niffi_t_obj, niffi_t_shape, niffi_t_vtx_group, niffi_t_tri_color_group, niffi_t_vtx_color_group,
    niffi_t_tri_nv_group, niffi_t_vtx_nv_group, niffi_t_st_group, niffi_t_tri_group, niffi_t_tri,
    niffi_t_part, niffi_t_mat, niffi_t_tex, niffi_t_tex_img, niffi_t_anim_group,
    niffi_t_anim_static, niffi_t_anim_key, niffi_t_anim_billboard, niffi_t_switch, niffi_t_name,
    niffi_t_external_name, niffi_t_ci_img, niffi_t_color_palette, niffi_t_envelope,
    niffi_t_full_weighted_part, niffi_t_weighted_part, niffi_t_morph_part, niffi_t_envelope_tri,
    niffi_t_weight_group, niffi_t_cluster_shape, niffi_t_cluster, niffi_t_cluster_tri,
    niffi_t_chain_root, niffi_t_joint, niffi_t_effector;

/* Items in an array field of `elem` (REFAREA: group_index entries). */
uint32_t niffi_field_count(const niffi_field *f, const void *elem);
/* A TriGroup reference area (§3.9), named by its FULL flag (the REFAREA
 * field's arg; its KEY flag is the next bit up): one group index; FULL:
 * tri_anim_frame_num + 1 of them (R7); KEY: anim_key_num (key, group) pairs,
 * stored as the count, the keys, then the group indices. Written once here
 * for the reader, writer, visitor, layout and checker. */
typedef enum niffi_area_form {
    NIFFI_AREA_ONE,
    NIFFI_AREA_FULL,
    NIFFI_AREA_KEY,
    NIFFI_AREA_FULL_AND_KEY /* both flags: an error (NIFF_E_ANIM_FORM) */
} niffi_area_form;
niffi_area_form niffi_ref_area_form(const niff_tri_group *g, uint32_t full_flag);
/* Group indices the area holds (KEY, also with FULL: anim_key_num; FULL: frame_num + 1, which
 * wraps to 0 for 0xffffffff; else 1). */
uint32_t niffi_ref_area_groups(const niff_tri_group *g, const niff_tri_ref_area *a,
                               uint32_t full_flag);
/* Bytes from the area's start to its first group index (KEY: 4 + 4 * anim_key_num). */
uint32_t niffi_ref_area_group_at(const niff_tri_group *g, const niff_tri_ref_area *a,
                                 uint32_t full_flag);
/* Number of palette entries in the Tex NEB (docs/decisions.md). */
uint32_t niffi_tex_palette_count(const niff_tex *t);

static inline const void *niffi_member(const void *elem, uint16_t off)
{
    return (const uint8_t *)elem + off;
}
static inline uint32_t niffi_get_u32(const void *elem, uint16_t off)
{
    return *(const uint32_t *)niffi_member(elem, off);
}

/* The field of `t` at struct member `member`, or NULL. */
const niffi_field *niffi_field_of(const niffi_type *t, size_t member);

/* Bytes of one untagged record on disk (every field is one word). */
uint32_t niffi_record_bytes(const niffi_type *t);
/* The type a variant element's tag selects, or NULL. */
const niffi_type *niffi_variant_type(const niffi_variant *v, uint32_t tag);
/* The type of one element of an ELEMS / VARIANT array (VARIANT: by its
 * stored tag; NULL if unknown). */
const niffi_type *niffi_elem_type(const niffi_field *f, const void *item);
/* The element array a list-header size array describes. */
const niffi_field *niffi_sizearr_target(const niffi_type *t, const niffi_field *sizearr);
/* Bytes of one item of an ELEMS / VARIANT / RAW_ELEMS array in memory. */
size_t niffi_item_size(const niffi_field *f);

/* A field of one word (tag, value, size): the fixed start of an element. */
int niffi_is_word_field(niffi_kind kind);
/* Byte position of field `member` in every element of `t`, when only
 * one-word fields come before it (the fixed words every element starts
 * with): 1 and *pos; 0 for a field after a variable-size one. */
int niffi_fixed_field_pos(const niffi_type *t, size_t member, uint32_t *pos);

/* A record whose struct is exactly its words in file order (every record
 * type is; the check guards the fast paths of reader and writer). */
int niffi_record_is_flat(const niffi_type *t);

/* Is the file NIFF 2.0 (decides whether NIFF 2.0 NEB fields are present)? */
static inline int niffi_is_niff2(const niff_file *f)
{
    return NIFF_VERSION_NIFF(f->file_header.version) == NIFF_VERSION_2_0;
}

/* The file offset of field `member` (entry `index` of an array; 0 for a
 * scalar) of an element of `type` read from a file. Returns 0 if the type
 * has no such field. */
int niffi_field_offset(const niff_file *file, const niffi_type *type, const void *elem,
                       size_t member, uint32_t index, uint32_t *out_offset);

#endif
