/* The flat node numbering (include/niff/eval.h, docs/eval.md "Conventions"):
 * the Objs first (id = Obj index), then the ChainRoots, the Joints and the
 * Effectors, each in list order; names and lookups by name or "kind:I". */
#include <string.h>

#include "niff/eval.h"

#include "eval/pose_internal.h"
#include "rules/rules.h"

/* NIFFI_KIND_OBJ .. NIFFI_KIND_EFFECTOR are the first four kinds of the
 * schema's kind table (niffi_kinds: Obj, ChainRoot, Joint, Effector), which
 * gives each one's tag and list. */
#define kind_tag(k) (niffi_kinds[k].tag)
static const char *const kind_word[NIFFI_KIND_NUM] = {"obj", "chain_root", "joint", "effector"};

uint32_t niffi_list_num(const niff_file *f, int kind)
{
    return niffi_target_count(
        f, niffi_kinds[(unsigned)kind < NIFFI_KIND_NUM ? kind : NIFFI_KIND_EFFECTOR].ref);
}

int niffi_split_id(const niff_file *f, uint32_t node, uint32_t *index)
{
    uint32_t base = 0;
    *index = 0;
    for (int k = 0; k < NIFFI_KIND_NUM; k++) {
        uint32_t n = niffi_list_num(f, k);
        if (node - base < n) {
            *index = node - base;
            return k;
        }
        base += n;
    }
    return -1;
}

uint32_t niffi_node_anim(const niff_file *f, uint32_t node)
{
    uint32_t i;
    switch (niffi_split_id(f, node, &i)) {
    case NIFFI_KIND_OBJ: return f->obj_list.obj[i].obj_anim_link;
    case NIFFI_KIND_CHAIN_ROOT: return f->chain_root_list.chain_root[i].anim_index;
    case NIFFI_KIND_JOINT: return f->joint_list.joint[i].anim_index;
    case NIFFI_KIND_EFFECTOR: return f->effector_list.effector[i].anim_index;
    default: return NIFF_NONE;
    }
}

uint32_t niff_node_num(const niff_file *f)
{
    uint32_t n = 0;
    for (int k = 0; k < NIFFI_KIND_NUM; k++) n += niffi_list_num(f, k);
    return n;
}

uint32_t niff_node_id(const niff_file *f, uint32_t kind, uint32_t index)
{
    uint32_t base = 0;
    for (int k = 0; k < NIFFI_KIND_NUM; k++) {
        uint32_t n = niffi_list_num(f, k);
        if (kind == kind_tag(k)) return index < n ? base + index : NIFF_NONE;
        base += n;
    }
    return NIFF_NONE;
}

uint32_t niff_node_kind(const niff_file *f, uint32_t node, uint32_t *index)
{
    uint32_t i = 0;
    int k = niffi_split_id(f, node, &i);
    if (index) *index = i;
    return k < 0 ? NIFF_NONE : kind_tag(k);
}

const char *niff_node_kind_name(const niff_file *f, uint32_t node)
{
    uint32_t i;
    int k = niffi_split_id(f, node, &i);
    return k < 0 ? "" : kind_word[k];
}

static uint32_t node_name_index(const niff_file *f, int kind, uint32_t i)
{
    switch (kind) {
    case NIFFI_KIND_OBJ: return f->obj_list.obj[i].obj_name_index;
    case NIFFI_KIND_CHAIN_ROOT: return f->chain_root_list.chain_root[i].chain_root_name_index;
    case NIFFI_KIND_JOINT: return f->joint_list.joint[i].joint_name_index;
    default: return f->effector_list.effector[i].effector_name_index;
    }
}

const char *niff_node_name(const niff_file *f, uint32_t node)
{
    uint32_t i, name;
    int k = niffi_split_id(f, node, &i);
    if (k < 0) return "";
    name = node_name_index(f, k, i);
    if (name >= f->name_list.name_num || !f->name_list.name[name].name) return "";
    return f->name_list.name[name].name;
}

uint32_t niff_node_find(const niff_file *f, const char *spec)
{
    uint32_t n = niff_node_num(f);
    if (!spec) return NIFF_NONE;
    for (int k = 0; k < NIFFI_KIND_NUM; k++) {
        size_t len = strlen(kind_word[k]);
        if (strncmp(spec, kind_word[k], len) == 0 && spec[len] == ':') {
            const char *p = spec + len + 1;
            uint32_t v = 0;
            if (*p == '\0') break;
            for (; *p; p++) {
                if (*p < '0' || *p > '9' || v > (UINT32_MAX - 9u) / 10u) return NIFF_NONE;
                v = v * 10u + (uint32_t)(*p - '0');
            }
            return niff_node_id(f, kind_tag(k), v);
        }
    }
    for (uint32_t id = 0; id < n; id++)
        if (strcmp(niff_node_name(f, id), spec) == 0) return id;
    return NIFF_NONE;
}
