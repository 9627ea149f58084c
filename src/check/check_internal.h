/* Internals shared by the checker's rule files (src/check_*.c).
 *
 * Every rule runs on a model that was read from bytes, so each element's
 * `offset` is real and niffi_field_offset() finds the byte offset of any of
 * its fields. A rule reports through niffi_check_field(): the element (its
 * schema type, pointer and path) plus the field (member offset, spec name,
 * array index), so the diagnostic carries offset and path without the rule
 * computing either. */
#ifndef NIFFI_CHECK_INTERNAL_H
#define NIFFI_CHECK_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "format/schema.h"
#include "niff/check.h"
#include "niff/niff.h"
#include "rules/rules.h"
#include "util/alloc.h"
#include "util/error.h"
#include "util/path.h"

typedef struct niffi_check {
    niffi_limit limit;      /* max_alloc over the options' allocator */
    niff_allocator limited; /* that limit's allocator, c->alloc */
    size_t max_alloc;       /* the options' (also the reading's arena budget) */
    const niff_file *f;     /* the model the rules look at (read from bytes) */
    int niff2;              /* NIFF 2.0 fields present */
    int serialised;         /* the bytes came from our writer (niff_check), not from a file */
    const uint8_t *data;    /* the bytes f was read from */
    size_t size;
    float weight_sum_tolerance;
    uint32_t flags;
    niff_check_result *out;
    const niff_allocator *alloc; /* the options' allocator: every scratch array of a rule */
    int oom;                     /* a rule or the plumbing failed to allocate */
    uint32_t target;             /* NIFF_TARGET_* */
    niff_n64_opts n64;
} niffi_check;

/* Where an element lives: its schema type, the element, and its path with
 * the spec's names ("EnvelopeList.envelope[0].weighted_part[1]"), kept as
 * pieces (util/path.h) and formatted only for a diagnostic (niffi_at_path):
 * a rule visits every element, and a clean file formats no path at all. */
typedef struct niffi_at {
    const niffi_type *type; /* NULL for a record of plain words (EnvelopeVtx, ClusterVtx) */
    const void *elem;
    uint32_t base; /* without a type: file offset of the record's first word */
    niffi_path path;
} niffi_at;

/* A field of a model struct: its offsetof and its spec name. */
#define NIFFI_F(st, m) offsetof(st, m), #m

/* Fill *at: the path is parent's (NULL: none) and then `name`, with
 * [index] unless index is NIFFI_PATH_NO_INDEX (name NULL: parent's path
 * alone). A list's element is e.g. (NULL, "LightList.light", i). */
void niffi_at_set(niffi_at *at, const niffi_type *type, const void *elem, const niffi_at *parent,
                  const char *name, uint32_t index);

/* A record of plain u32 words in file order (struct member offset = word
 * position * 4) that starts at file offset `base`; path as niffi_at_set. */
void niffi_at_set_record(niffi_at *at, uint32_t base, const niffi_at *parent, const char *name,
                         uint32_t index);

/* The path of at, then `name` ([index] unless NIFF_NONE; name NULL: at's
 * own path), into buf; returns buf. */
const char *niffi_at_path(const niffi_at *at, const char *name, uint32_t index, char *buf,
                          size_t size);

/* Byte offset of a field (entry `index` of an array field; NIFF_NONE for a
 * scalar). Falls back to the element's own offset. */
uint32_t niffi_check_offset(const niffi_check *c, const niffi_at *at, size_t member,
                            uint32_t index);

/* Is a diagnostic of this code wanted (warnings can be switched off)? Lets a
 * rule skip work whose only outcome is a warning. */
int niffi_check_wants(const niffi_check *c, niff_code code);

/* Report a diagnostic on a field of an element. */
void niffi_check_field(niffi_check *c, niff_code code, const niffi_at *at, size_t member,
                       const char *name, uint32_t index, const char *fmt, ...) NIFFI_PRINTF(7, 8);
/* Report a diagnostic at an explicit offset and path. */
void niffi_check_add(niffi_check *c, niff_code code, int has_offset, uint32_t offset,
                     const char *path, const char *fmt, ...) NIFFI_PRINTF(6, 7);
/* Report a diagnostic that came from elsewhere (the reader, the writer). */
void niffi_check_add_error(niffi_check *c, const niff_error *e);

/* ---- references (check_refs.c) ---- */

/* The lists a REF_* code names, kind words and their lists: rules/rules.h
 * (niffi_target_count, niffi_kind_name, niffi_kind_ref). */

/* Check that `value` indexes the target of `code` (a NIFF_E_REF_* code):
 * out of range -> `code`; 0xffffffff -> NONE_NOT_ALLOWED unless none_ok.
 * Returns 1 when value is a usable index (in range, not none). */
int niffi_check_ref(niffi_check *c, const niffi_at *at, size_t member, const char *name,
                    uint32_t index, uint32_t value, niff_code code, int none_ok);
/* The same against an explicit count; `what` describes the target, e.g.
 * "Envelope 0 has 4 FullWeightedParts" is written as
 * what = "FullWeightedParts in Envelope 0". */
int niffi_check_ref_n(niffi_check *c, const niffi_at *at, size_t member, const char *name,
                      uint32_t index, uint32_t value, niff_code code, uint32_t count,
                      const char *what, int none_ok);

/* Printable value: decimal, or hex for 0xffffffff and other large words. */
const char *niffi_check_value(uint32_t v, char buf[16]);

/* kind must be one of allowed[0..n-1] (NIFF_NONE may be among them);
 * otherwise KIND. Returns 1 when allowed. */
int niffi_check_kind(niffi_check *c, const niffi_at *at, size_t member, const char *name,
                     uint32_t index, uint32_t kind, const uint32_t *allowed, uint32_t n);

/* An external reference: two ExternalNameList indices (entry `index` of
 * two arrays, or NIFF_NONE for two scalars). */
typedef struct niffi_ext {
    size_t file_member;
    const char *file_field;
    uint32_t file;
    size_t name_member;
    const char *name_field;
    uint32_t name;
    uint32_t index;
} niffi_ext;
#define NIFFI_EXT(ST, e, fm, nm)                                      \
    {                                                                 \
        NIFFI_F(ST, fm), (e)->fm, NIFFI_F(ST, nm), (e)->nm, NIFF_NONE \
    }
#define NIFFI_EXT_AT(ST, e, fm, nm, k)                                \
    {                                                                 \
        NIFFI_F(ST, fm), (e)->fm[k], NIFFI_F(ST, nm), (e)->nm[k], (k) \
    }
/* state 1: must be external (both names given, in range); 0: must not be
 * (both 0xffffffff; `why` says why not); -1: both or neither. Returns 1 when
 * external with both indices in range. */
int niffi_check_ext(niffi_check *c, const niffi_at *at, const niffi_ext *e, int state,
                    const char *why);

/* A node named by kind + index, or external (kind and index 0xffffffff,
 * then the ExternalNameList pair): its kind and index are links; the
 * external pair beside them is checked by niffi_check_node_ext, given the
 * NIFFI_K_* kinds the node allows. */
typedef struct niffi_node {
    size_t kind_member;
    const char *kind_field;
    uint32_t kind;
    size_t index_member;
    const char *index_field;
    uint32_t index;
    int has_ext;
    niffi_ext ext;
} niffi_node;
#define NIFFI_NODE(ST, e, km, im, fm, nm)                                               \
    {                                                                                   \
        NIFFI_F(ST, km), (e)->km, NIFFI_F(ST, im), (e)->im, 1, NIFFI_EXT(ST, e, fm, nm) \
    }
void niffi_check_node_ext(niffi_check *c, const niffi_at *at, const niffi_node *n, uint32_t kinds);

/* ---- group lengths (check_geometry.c) ---- */

/* The groups one index field points into: one group (a FullWeightedPart's
 * VtxGroup), or several that must all hold the index (the per-node groups
 * of a WeightedPart, the table entries of a MorphPart, the frames of a
 * FULL/KEY TriGroup reference area). */
enum { NIFFI_GLEN_NONE, NIFFI_GLEN_OK, NIFFI_GLEN_BAD };
typedef struct niffi_glen {
    niff_code code; /* REF_* code of the group list */
    int state;      /* NONE: every group index 0xffffffff (no such data); BAD: one out of range */
    uint32_t n;     /* valid groups */
    uint32_t min, max; /* their lengths */
    uint32_t group;    /* the first valid group */
} niffi_glen;
void niffi_glen_init(niffi_glen *g, niff_code code);
void niffi_glen_add(const niff_file *f, niffi_glen *g, uint32_t group_index);
/* Group lengths, kinds and units: niffi_group_len & co. in rules/rules.h. */
/* `value` must index every group of *g (use_max: at least one, R11); an
 * index into "no such data" must be 0xffffffff. `owner` names what the groups
 * belong to ("TriGroup 0", "WeightedPart 1 of Envelope 0"). */
void niffi_check_in_group(niffi_check *c, niff_code code, const niffi_at *at, size_t member,
                          const char *name, uint32_t index, uint32_t value, const niffi_glen *g,
                          int use_max, const char *owner);

/* ---- what the Mats of a geometry read (check_reads.c) ---- */

/* A Shape's geometry kind (a TriGroup in NIFF 1.0, which has no NEB). */
uint32_t niffi_shape_kind(const niffi_check *c, const niff_shape *s);
enum {
    NIFFI_READS_VTX_COLOR = 1,
    NIFFI_READS_TRI_COLOR = 2,
    NIFFI_READS_ST = 4,
    NIFFI_READS_ANY = 7
};
/* Per element of the geometry list `kind` names (TAG_TRI_GROUP, TAG_ENVELOPE,
 * TAG_CLUSTER_SHAPE; n elements), the NIFFI_READS_* data some Mat that can
 * draw it reads: the Mats of every Shape with it as geometry, of their Parts
 * and of every Obj showing such a Shape, and the colours where an Obj
 * without Mat shows a Shape whose triangles find no Mat (the default
 * material). NULL when n is 0 or memory runs out
 * (then take NIFFI_READS_ANY). */
unsigned char *niffi_geometry_reads(niffi_check *c, uint32_t kind, uint32_t n);
/* The code for an index of NIFFI_READS_* `data` outside its group: `error`
 * where `reads` has it, else the warning that nothing reads it (W0453 for
 * colours, W0456 for texture coordinates). */
niff_code niffi_index_code(unsigned reads, unsigned data, niff_code error);

/* ---- rule passes, one per file ---- */
void niffi_check_n64(niffi_check *c, const niff_n64_opts *o); /* check_n64.c: the N64 target */
void niffi_check_structure(niffi_check *c);  /* check_structure.c: lists, this_*_index */
void niffi_check_this_index(niffi_check *c); /* check_links.c: every this_*_index */
void niffi_check_sizes(niffi_check *c);      /* check_sizes.c: canonical-rewrite diff */
void niffi_check_refs(niffi_check *c);       /* check_links.c: links between lists */
void niffi_check_geometry(
    niffi_check *c); /* check_geometry.c: TriGroups, Shapes, Parts, Clusters */
void niffi_check_hierarchy(niffi_check *c); /* check_hierarchy.c: Obj parent/child graph */
void niffi_check_envelope(niffi_check *c);  /* check_envelope.c: Envelope System rules */
void niffi_check_weights(niffi_check *c);   /* check_weights.c: weight values and sums */
void niffi_check_usage(niffi_check *c);     /* check_usage.c: unreferenced groups and nodes */
void niffi_check_semantics(niffi_check *c); /* check_semantics.c: 06xx rules */

#endif
