/* How one reference is checked, for every rule file: an index in range of
 * its target list (one code per target, so the number says which list),
 * 0xffffffff only where allowed, a kind_of_* among its allowed tags (the
 * index then read in the list the kind names), an external reference
 * complete and consistent. The references themselves are walked in
 * check_links.c, check_geometry.c, check_hierarchy.c and check_envelope.c. */
#include <stdio.h>
#include <string.h>

#include "check/check_internal.h"

/* ---- targets ------------------------------------------------------------------ */

/* The lists themselves (their names, units and counts) are the schema's
 * link targets (niffi_target_of, niffi_target_count in rules/). */

int niffi_check_ref_n(niffi_check *c, const niffi_at *at, size_t member, const char *name,
                      uint32_t index, uint32_t value, niff_code code, uint32_t count,
                      const char *what, int none_ok)
{
    char b[16];
    if (value == NIFF_NONE) {
        if (!none_ok)
            niffi_check_field(c, NIFF_E_NONE_NOT_ALLOWED, at, member, name, index,
                              "0xffffffff not allowed here: needs one of the %u %s", count, what);
        return 0;
    }
    if (value >= count) {
        niffi_check_field(c, code, at, member, name, index, "%s out of range (%u %s)",
                          niffi_check_value(value, b), count, what);
        return 0;
    }
    return 1;
}

int niffi_check_ref(niffi_check *c, const niffi_at *at, size_t member, const char *name,
                    uint32_t index, uint32_t value, niff_code code, int none_ok)
{
    const niffi_target *t = niffi_target_of(code);
    uint32_t count = niffi_target_count(c->f, code);
    char b[16];
    if (value == NIFF_NONE) {
        if (!none_ok)
            niffi_check_field(c, NIFF_E_NONE_NOT_ALLOWED, at, member, name, index,
                              "0xffffffff not allowed here: needs an index into %s (%u %s)",
                              t ? t->list_name : "?", count, t ? t->unit : "elements");
        return 0;
    }
    if (value >= count) {
        niffi_check_field(c, code, at, member, name, index, "%s out of range (%s has %u %s)",
                          niffi_check_value(value, b), t ? t->list_name : "?", count,
                          t ? t->unit : "elements");
        return 0;
    }
    return 1;
}

/* ---- kinds --------------------------------------------------------------------- */

int niffi_check_kind(niffi_check *c, const niffi_at *at, size_t member, const char *name,
                     uint32_t index, uint32_t kind, const uint32_t *allowed, uint32_t n)
{
    for (uint32_t i = 0; i < n; i++)
        if (kind == allowed[i]) return 1;
    char list[200] = "", b[16];
    size_t len = 0;
    for (uint32_t i = 0; i < n && len < sizeof list; i++) {
        int w = allowed[i] == NIFF_NONE
                    ? snprintf(list + len, sizeof list - len, "%s0xffffffff", i ? ", " : "")
                    : snprintf(list + len, sizeof list - len, "%s%s 0x%08x", i ? ", " : "",
                               niffi_kind_name(allowed[i]), allowed[i]);
        if (w < 0) break;
        len += (size_t)w;
    }
    (void)b;
    niffi_check_field(c, NIFF_E_KIND, at, member, name, index, "0x%08x is not one of %s", kind,
                      list);
    return 0;
}

/* ---- external references ------------------------------------------------------- */

/* `state`: 1 the reference is external (both names needed), 0 it is not
 * (both must be 0xffffffff), -1 optional (both or neither). Returns 1 when
 * the reference is external and both indices are in range. */
int niffi_check_ext(niffi_check *c, const niffi_at *at, const niffi_ext *e, int state,
                    const char *why)
{
    char b[16];
    int fset = e->file != NIFF_NONE, nset = e->name != NIFF_NONE;
    if (state == 0) {
        /* the internal link decides (niff2nvf has no external references):
         * external indices beside it are ignored, a warning */
        if (fset)
            niffi_check_field(c, NIFF_E_EXTERNAL_IGNORED, at, e->file_member, e->file_field,
                              e->index, "%s, but the reference is not external (%s): ignored",
                              niffi_check_value(e->file, b), why);
        if (nset)
            niffi_check_field(c, NIFF_E_EXTERNAL_IGNORED, at, e->name_member, e->name_field,
                              e->index, "%s, but the reference is not external (%s): ignored",
                              niffi_check_value(e->name, b), why);
        return 0;
    }
    if (state < 0 && !fset && !nset) return 0;
    if (!fset)
        niffi_check_field(c, NIFF_E_EXTERNAL, at, e->file_member, e->file_field, e->index,
                          "0xffffffff, but the reference is external (%s): the file name is "
                          "missing",
                          state > 0 ? why : "the node name is given");
    if (!nset)
        niffi_check_field(c, NIFF_E_EXTERNAL, at, e->name_member, e->name_field, e->index,
                          "0xffffffff, but the reference is external (%s): the node name is "
                          "missing",
                          state > 0 ? why : "the file name is given");
    int ok = fset && nset;
    if (fset && !niffi_check_ref(c, at, e->file_member, e->file_field, e->index, e->file,
                                 NIFF_E_REF_EXTERNAL_NAME, 0))
        ok = 0;
    if (nset && !niffi_check_ref(c, at, e->name_member, e->name_field, e->index, e->name,
                                 NIFF_E_REF_EXTERNAL_NAME, 0))
        ok = 0;
    return ok;
}

/* The external names beside a node whose kind + index are links (checked
 * by their schema facts): needed for kind 0xffffffff, ignored (a warning)
 * beside an internal node, not looked at beside a kind that is not allowed. */
void niffi_check_node_ext(niffi_check *c, const niffi_at *at, const niffi_node *n, uint32_t kinds)
{
    if (!(niffi_kind_bit(n->kind) & kinds)) return;
    if (n->kind == NIFF_NONE) {
        niffi_check_ext(c, at, &n->ext, 1, "kind 0xffffffff");
        return;
    }
    char why[64];
    snprintf(why, sizeof why, "%s is %s", n->kind_field, niffi_kind_name(n->kind));
    niffi_check_ext(c, at, &n->ext, 0, why);
}
