#include "nvf/out.h"

#include <string.h>

#include "util/alloc.h"
#include "util/be.h"
#include "util/grow.h"

void nvfo_free(nvfo *o)
{
    niffi_bytes_free(&o->nodes);
    niffi_bytes_free(&o->sym);
    nvfo_u32s_free(o, &o->roots);
    niffi_free(o->al, o->ref);
    o->ref = NULL;
    o->ref_num = o->ref_cap = 0;
}

int nvfo_u32s_push(nvfo *o, nvfo_u32s *a, uint32_t v)
{
    if (niffi_grow(o->al, &a->v, &a->cap, (size_t)a->n + 1, 16, 0) != NIFF_E_OK) {
        o->failed = 1;
        return -1;
    }
    a->v[a->n++] = v;
    return 0;
}

void nvfo_u32s_free(nvfo *o, nvfo_u32s *a)
{
    niffi_free(o->al, a->v);
    a->v = NULL;
    a->n = a->cap = 0;
}

static void count_chunk(nvfo *o, const char type[4])
{
    niff_nvf_result *r = o->result;
    if (!r) return;
    for (uint32_t i = 0; i < r->chunk_type_num; i++)
        if (memcmp(r->chunk[i].type, type, 4) == 0) {
            r->chunk[i].count++;
            return;
        }
    if (r->chunk_type_num == sizeof r->chunk / sizeof r->chunk[0]) return;
    niff_nvf_chunk_count *c = &r->chunk[r->chunk_type_num++];
    memcpy(c->type, type, 4);
    c->type[4] = '\0';
    c->count = 1;
}

static uint32_t symbol(nvfo *o, const char *name)
{
    if (o->sym.size == 0) niffi_bytes_byte(&o->sym, 0);
    if (!name || !*name) return 0;
    uint32_t at = (uint32_t)o->sym.size;
    niffi_bytes_put(&o->sym, name, strlen(name) + 1);
    return at;
}

uint32_t nvfo_begin(nvfo *o, const char type[4], const char *name)
{
    count_chunk(o, type);
    o->open_at = o->nodes.size;
    niffi_bytes_put(&o->nodes, type, 4);
    nvfo_u32(o, 0); /* size, set by nvfo_end */
    nvfo_u32(o, symbol(o, name));
    return o->node_num++;
}

void nvfo_end(nvfo *o)
{
    if (!niffi_bytes_ok(&o->nodes)) return;
    niffi_put_be32(o->nodes.data + o->open_at + 4, (uint32_t)(o->nodes.size - o->open_at - 8));
}

void nvfo_u8(nvfo *o, uint32_t v)
{
    niffi_bytes_byte(&o->nodes, (uint8_t)v);
}

void nvfo_u16(nvfo *o, uint32_t v)
{
    uint8_t b[2];
    niffi_put_be16(b, v);
    niffi_bytes_put(&o->nodes, b, 2);
}

void nvfo_u32(nvfo *o, uint32_t v)
{
    uint8_t b[4];
    niffi_put_be32(b, v);
    niffi_bytes_put(&o->nodes, b, 4);
}

void nvfo_s16(nvfo *o, int32_t v)
{
    nvfo_u16(o, (uint32_t)v & 0xffffu);
}

void nvfo_f32(nvfo *o, float v)
{
    nvfo_u32(o, niffi_f32_bits(v));
}

void nvfo_f32s(nvfo *o, const float *v, uint32_t n)
{
    for (uint32_t i = 0; i < n; i++) nvfo_f32(o, v[i]);
}

void nvfo_raw(nvfo *o, const void *data, size_t n)
{
    niffi_bytes_put(&o->nodes, data, n);
}

void nvfo_nodes(nvfo *o, const uint32_t *node, uint32_t n)
{
    nvfo_u32(o, n);
    for (uint32_t i = 0; i < n; i++) nvfo_u32(o, node[i]);
}

void nvfo_root(nvfo *o, uint32_t node)
{
    nvfo_u32s_push(o, &o->roots, node);
}

void nvfo_ref_add(nvfo *o, uint16_t type, uint16_t size, uint32_t target, uint16_t tfield,
                  uint16_t tindex, uint32_t source, uint16_t sfield, uint16_t sindex)
{
    if (niffi_grow(o->al, &o->ref, &o->ref_cap, (size_t)o->ref_num + 1, 32, 0) != NIFF_E_OK) {
        o->failed = 1;
        return;
    }
    o->ref[o->ref_num++] = (nvfo_ref){type, size, target, tfield, tindex, source, sfield, sindex};
}

static void put32(niffi_bytes *b, uint32_t v)
{
    uint8_t w[4];
    niffi_put_be32(w, v);
    niffi_bytes_put(b, w, 4);
}

static void put16(niffi_bytes *b, uint32_t v)
{
    uint8_t w[2];
    niffi_put_be16(w, v);
    niffi_bytes_put(b, w, 2);
}

int nvfo_assemble(nvfo *o, const uint32_t *tap, uint32_t tap_num, niffi_bytes *file)
{
    if (o->sym.size == 0) niffi_bytes_byte(&o->sym, 0);
    if (o->failed || !niffi_bytes_ok(&o->nodes) || !niffi_bytes_ok(&o->sym)) return -1;
    niffi_bytes_put(file, "FORM", 4);
    put32(file, 0);
    niffi_bytes_put(file, "NVFBNHDR", 8);
    put32(file, (uint32_t)(4 + 4 + 4 * o->roots.n + 4 + o->sym.size + 4));
    put32(file, o->node_num);
    put32(file, o->roots.n);
    for (uint32_t i = 0; i < o->roots.n; i++) put32(file, o->roots.v[i]);
    put32(file, (uint32_t)o->sym.size);
    niffi_bytes_put(file, o->sym.data, o->sym.size);
    put32(file, 0); /* comment */
    niffi_bytes_put(file, o->nodes.data, o->nodes.size);
    niffi_bytes_put(file, "REFR", 4);
    put32(file, 4 + 20 * o->ref_num);
    put32(file, o->ref_num);
    for (uint32_t i = 0; i < o->ref_num; i++) {
        const nvfo_ref *r = &o->ref[i];
        uint32_t source = r->source;
        if (source & NVFO_TAP_BIT) {
            uint32_t id = source & ~NVFO_TAP_BIT;
            if (id >= tap_num || tap[id] == NIFF_NONE || tap[id] == 0) return -1;
            source = tap[id];
        }
        put16(file, r->type);
        put16(file, r->size);
        put32(file, r->target);
        put16(file, r->tfield);
        put16(file, r->tindex);
        put32(file, source);
        put16(file, r->sfield);
        put16(file, r->sindex);
    }
    if (!niffi_bytes_ok(file)) return -1;
    niffi_put_be32(file->data + 4, (uint32_t)(file->size - 8));
    return 0;
}
