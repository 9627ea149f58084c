/* niff_upgrade: a NIFF 1.0 model as NIFF 2.0, the way the SDK's niff1to2
 * did it (`niff upgrade`, docs/cli.md): the nine NIFF 2.0 lists are added
 * empty (headers only), every structure to which NIFF 2.0 adds fields gets
 * them at the defaults the 2.0 pages ask for, and nothing of the 1.0
 * content changes. The defaults, and why each one, are in docs/decisions.md
 * ("What niff upgrade writes in the NIFF 2.0 fields").
 *
 *   niff_upgrade_report r;
 *   if (niff_upgrade(f, NULL, &r, &err) != 0) ...;
 *   if (!r.upgraded) puts("already NIFF 2.0: unchanged");
 *   niff_write_opts w = {.flags = NIFF_WRITE_CHECK};
 *   niff_write_file(f, "out.niff", &w, &err);
 */
#ifndef NIFF_UPGRADE_H
#define NIFF_UPGRADE_H

#include <stdint.h>

#include "niff/niff.h"

#ifdef __cplusplus
extern "C" {
#endif

/* All-zero means the defaults (there are no options yet; the struct keeps
 * the call open for them). */
typedef struct niff_upgrade_opts {
    uint32_t flags; /* none defined: must be 0 */
} niff_upgrade_opts;

typedef struct niff_upgrade_report {
    int upgraded; /* 1: was NIFF 1.0, now 2.0; 0: already 2.0, unchanged */
    uint32_t version_before, version_after; /* the version words (creator and tool codes kept) */
    uint32_t lists_added;                   /* empty NIFF 2.0 lists added (9) */
    /* Structures that got their NIFF 2.0 fields (the FileHeader and the
     * SceneHeader always do). */
    uint32_t obj_num, shape_num, cam_num, mat_num, tex_num, tex_img_num, anim_group_num;
} niff_upgrade_report;

/* Upgrades model f (read from a file or built) in place. A NIFF 2.0 model
 * is left as it is (report->upgraded = 0). Returns 0, or -1 with *err:
 * E0206 (f NULL, unknown flags), E1010 (f is neither NIFF 1.0 nor 2.0, or a
 * NIFF 1.0 model already holds NIFF 2.0 lists). No allocation. */
int niff_upgrade(niff_file *f, const niff_upgrade_opts *opts, niff_upgrade_report *report,
                 niff_error *err);

#ifdef __cplusplus
}
#endif

#endif
