/* Field paths as the spec names them:
 * "EnvelopeList.envelope[0].weighted_part[2].weight_group_index[1]". Kept as a stack of (name,
 * index) pieces while walking; formatted only when a diagnostic needs it. */
#ifndef NIFFI_PATH_H
#define NIFFI_PATH_H

#include <stddef.h>
#include <stdint.h>

#define NIFFI_PATH_NO_INDEX 0xffffffffu
#define NIFFI_PATH_DEPTH    16

typedef struct niffi_path {
    int depth;
    const char *name[NIFFI_PATH_DEPTH];
    uint32_t index[NIFFI_PATH_DEPTH];
} niffi_path;

static inline void niffi_path_reset(niffi_path *p)
{
    p->depth = 0;
}

static inline void niffi_path_push(niffi_path *p, const char *name, uint32_t index)
{
    /* deeper than any NIFF structure nests: keep counting, drop the names */
    if (p->depth < NIFFI_PATH_DEPTH) {
        p->name[p->depth] = name;
        p->index[p->depth] = index;
    }
    p->depth++;
}

static inline void niffi_path_pop(niffi_path *p)
{
    if (p->depth > 0) p->depth--;
}

void niffi_path_format(const niffi_path *p, char *buf, size_t size);

#endif
