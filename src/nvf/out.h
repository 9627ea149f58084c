/* The NVF container as it is being written: node chunks (numbered in the
 * order they are begun), the symbol table, the roots and the REFR entries.
 * Words go out big-endian through util/be.h; a failed allocation makes the
 * whole output fail (checked once, at the end). */
#ifndef NIFFI_NVF_OUT_H
#define NIFFI_NVF_OUT_H

#include <stdint.h>

#include "convert/bytes.h"
#include "niff/nvf.h"

/* A REFR source that is a node's XFMI tap, resolved when the file is
 * assembled (the tap may be written after the reference). */
#define NVFO_TAP_BIT 0x40000000u

typedef struct nvfo_ref {
    uint16_t type, size;
    uint32_t target;
    uint16_t tfield, tindex;
    uint32_t source; /* node index, or NVFO_TAP_BIT | NIFF node id */
    uint16_t sfield, sindex;
} nvfo_ref;

typedef struct nvfo_u32s {
    uint32_t *v;
    uint32_t n;
    size_t cap;
} nvfo_u32s;

typedef struct nvfo {
    const niff_allocator *al;
    niffi_bytes nodes; /* every node chunk, back to back */
    niffi_bytes sym;   /* the symbol table; offset 0 is "" */
    uint32_t node_num;
    size_t open_at; /* where the open chunk starts in nodes */
    nvfo_u32s roots;
    nvfo_ref *ref;
    uint32_t ref_num;
    size_t ref_cap;
    int failed;
    niff_nvf_result *result; /* chunk counts */
} nvfo;

void nvfo_free(nvfo *o);
int nvfo_u32s_push(nvfo *o, nvfo_u32s *a, uint32_t v);
void nvfo_u32s_free(nvfo *o, nvfo_u32s *a);

/* Begins node chunk `type` named `name` (NULL or "": the empty name) and
 * returns its node index; the body follows; nvfo_end closes it. */
uint32_t nvfo_begin(nvfo *o, const char type[4], const char *name);
void nvfo_end(nvfo *o);

void nvfo_u8(nvfo *o, uint32_t v);
void nvfo_u16(nvfo *o, uint32_t v);
void nvfo_u32(nvfo *o, uint32_t v);
void nvfo_s16(nvfo *o, int32_t v);
void nvfo_f32(nvfo *o, float v);
void nvfo_f32s(nvfo *o, const float *v, uint32_t n);
void nvfo_raw(nvfo *o, const void *data, size_t n);
/* u32 count, then the node indices. */
void nvfo_nodes(nvfo *o, const uint32_t *node, uint32_t n);

void nvfo_root(nvfo *o, uint32_t node);
void nvfo_ref_add(nvfo *o, uint16_t type, uint16_t size, uint32_t target, uint16_t tfield,
                  uint16_t tindex, uint32_t source, uint16_t sfield, uint16_t sindex);

/* FORM NVFB: NHDR, the nodes, REFR. tap[id] is node id's XFMI (NIFF_NONE:
 * none). Returns 0, or -1 when memory ran out or a tap is missing. */
int nvfo_assemble(nvfo *o, const uint32_t *tap, uint32_t tap_num, niffi_bytes *file);

#endif
