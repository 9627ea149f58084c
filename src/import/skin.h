/* One skin's working state (internal to skin.c, skin_group.c and
 * skin_parts.c): the skinned meshes of one node, merged, their vertices'
 * pruned influences, the parts they fall into and each triangle's owner.
 * skin.c drives the steps and writes the EnvelopeTris, skin_group.c decides
 * which part each vertex and triangle goes to, skin_parts.c writes the
 * parts' groups. */
#ifndef NIFF_IMPORT_SKIN_H
#define NIFF_IMPORT_SKIN_H

#include "import/internal.h"

#define SET_MAX NIFF_IMPORT_MAX_NODES_LIMIT
/* working memory: the caller's allocator (every function here has its skin k) */
#define ALLOC (&k->im->opts.allocator)

typedef struct canon_bone {
    uint32_t node;
    double off[16];
} canon_bone;

typedef struct part_info {
    uint32_t kind;  /* NIFF_TAG_FULL_WEIGHTED_PART, _WEIGHTED_PART or _MORPH_PART */
    uint32_t index; /* among the parts of its kind */
    uint32_t first; /* its vertices: order[first .. first + vtx_num) */
    uint32_t vtx_num, tri_num;
    uint32_t n, bone[SET_MAX]; /* canonical bones, ascending */
    niffi_import_hinge hinge;  /* MorphParts */
    int node0_slot;            /* MorphParts: which of bone[0], bone[1] is node0 */
} part_info;

typedef struct skin {
    niffi_import *im;
    uint32_t node;
    uint32_t *mesh, mesh_num; /* the skinned meshes of the node, in order */
    uint32_t *vbase, *tbase;  /* per listed mesh: its first merged vertex / triangle */
    uint32_t vtx_num, tri_num;
    uint32_t *vmesh; /* merged vertex -> listed mesh */
    double **smooth; /* per listed mesh: normals made for it, or NULL */
    canon_bone *bone;
    uint32_t bone_num;
    uint32_t *bone_canon, *cbase; /* per listed mesh, per bone: its canonical bone */
    uint32_t max_nodes;
    uint8_t *inf_num;
    uint32_t *inf_bone; /* vtx_num * max_nodes, ascending */
    float *inf_w;       /* fractions, summing to 1 */
    uint32_t *order, *vpart, *vlocal;
    part_info *part;
    uint32_t part_num;
    uint32_t *tri_owner, *tri_local;
    uint32_t *owned, *owned_first; /* part p's triangles: owned[owned_first[p] ..], in order */
    int has_color, has_st;
    uint32_t envelope;
} skin;

/* skin.c: E0204 set, 0 returned; listed mesh `listed` of the skin. */
int niffi_skin_oom(niffi_import *im);
const niff_import_mesh *niffi_skin_mesh(const skin *k, uint32_t listed);

/* skin_group.c, in this order; each returns 0 with *k->im->err set. */
int niffi_skin_list_meshes(skin *k);
void niffi_skin_canon_bones(skin *k);
int niffi_skin_influences(skin *k);
int niffi_skin_make_parts(skin *k);
int niffi_skin_owners(skin *k);

/* skin_parts.c: every part's groups, FullWeightedParts first, then
 * WeightedParts, then MorphParts. */
int niffi_skin_build_parts(skin *k);

#endif
