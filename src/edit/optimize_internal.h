/* Internals of niff_optimize (niff/optimize.h): optimize.c merges, drops
 * groups and orders triangles; optimize_refs.c holds the walks over what
 * names what (names, Shapes' geometry, the Objs that show a TriGroup). */
#ifndef NIFFI_EDIT_OPTIMIZE_INTERNAL_H
#define NIFFI_EDIT_OPTIMIZE_INTERNAL_H

#include "format/schema.h"
#include "niff/optimize.h"

/* Who names a group (niffi_opt_group_fn's owner_kind). */
enum { NIFFI_OPT_TRI_GROUP, NIFFI_OPT_SKIN };

/* Called with a word that names a group of `kind` (NIFF_OPTIMIZE_*), which
 * may be changed; owner is the TriGroup (NIFFI_OPT_TRI_GROUP) or the
 * Envelope / ClusterShape (NIFFI_OPT_SKIN) that names it. */
typedef void (*niffi_opt_group_fn)(void *user, int kind, uint32_t *ref, int owner_kind,
                                   uint32_t owner);
void niffi_opt_group_refs(niff_file *f, niffi_opt_group_fn fn, void *user);

/* What Shape s's shape_tri_link indexes: its kind_of_node_for_geometry in
 * NIFF 2.0 (0 read as a TriGroup, as the view does), TAG_TRI_GROUP in 1.0. */
uint32_t niffi_opt_shape_kind(const niff_file *f, const niff_shape *s);

/* 1 when TriGroup t's triangle order must stay: an Obj shows it
 * translucently (obj_render_pri XLU_* in NIFF mode, or in N64GBI mode,
 * whose blender niff does not read), where the drawing order shows. */
int niffi_opt_order_kept(const niff_file *f, uint32_t t);

/* The NameList entries no *_name_index names. dry: only checks that every
 * name index is in range (else *bad and E1011 in *err). Otherwise drops
 * the unnamed entries, renumbers the rest and every reference, *dropped
 * their number. 0, or -1 out of memory (*oom). */
int niffi_opt_names(niff_file *f, const niff_allocator *a, int dry, uint32_t *dropped,
                    niff_error *err, int *bad, int *oom);

#endif
