/* Hand-written NIFF files, word for word from docs/format.md, for tests
 * that must not depend on the library's own writer. Every list and every
 * structure appears at least once, with non-empty extension blocks, both
 * DirLight kinds, every Anim kind, static and animated TexDataAreas, FULL and
 * KEY reference areas and all three name paddings. Sizes are computed here
 * by patching positions, independently of src/. */
#ifndef NIFF_SAMPLE_BYTES_H
#define NIFF_SAMPLE_BYTES_H

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef struct sb {
    uint8_t *b;
    size_t n, cap;
} sb;

static inline void sb_bytes(sb *s, const void *p, size_t n)
{
    if (s->n + n > s->cap) {
        s->cap = (s->cap + n) * 2;
        s->b = realloc(s->b, s->cap);
    }
    memcpy(s->b + s->n, p, n);
    s->n += n;
}

static inline void sb_w(sb *s, uint32_t v)
{
    uint8_t q[4] = {(uint8_t)(v >> 24), (uint8_t)(v >> 16), (uint8_t)(v >> 8), (uint8_t)v};
    sb_bytes(s, q, 4);
}

static inline void sb_f(sb *s, float f)
{
    uint32_t v;
    memcpy(&v, &f, 4);
    sb_w(s, v);
}

static inline void sb_ws(sb *s, int n, const uint32_t *v)
{
    for (int i = 0; i < n; i++) sb_w(s, v[i]);
}
#define SB_W(s, ...)                                   \
    do {                                               \
        const uint32_t w_[] = {__VA_ARGS__};           \
        sb_ws(s, (int)(sizeof w_ / sizeof w_[0]), w_); \
    } while (0)

static inline void sb_patch(sb *s, size_t at, uint32_t v)
{
    s->b[at] = (uint8_t)(v >> 24), s->b[at + 1] = (uint8_t)(v >> 16);
    s->b[at + 2] = (uint8_t)(v >> 8), s->b[at + 3] = (uint8_t)v;
}

static inline uint32_t sb_get(const sb *s, size_t at)
{
    return (uint32_t)s->b[at] << 24 | (uint32_t)s->b[at + 1] << 16 | (uint32_t)s->b[at + 2] << 8 |
           s->b[at + 3];
}

/* A reserved word to be patched with a size later. */
static inline size_t sb_hole(sb *s)
{
    size_t at = s->n;
    sb_w(s, 0);
    return at;
}

static inline void sb_fill_size(sb *s, size_t hole, size_t start)
{
    sb_patch(s, hole, (uint32_t)(s->n - start));
}

/* Generic list (§2.3) with one count; the caller writes elements, the
 * sizes array is patched by sb_list_elem_done. */
typedef struct sb_list {
    size_t start, size_hole, sizes_at;
    uint32_t n, i;
    size_t elem_start;
} sb_list;

static inline sb_list sb_list_begin(sb *s, uint32_t tag, uint32_t n)
{
    sb_list l = {s->n, 0, 0, n, 0, 0};
    sb_w(s, tag);
    sb_w(s, 24 + 4 * n);
    l.size_hole = sb_hole(s);
    sb_w(s, n);
    sb_w(s, 0);
    sb_w(s, 0);
    l.sizes_at = s->n;
    for (uint32_t i = 0; i < n; i++) sb_w(s, 0);
    return l;
}

static inline void sb_elem_begin(sb *s, sb_list *l)
{
    l->elem_start = s->n;
}

static inline void sb_elem_end(sb *s, sb_list *l)
{
    sb_patch(s, l->sizes_at + 4 * l->i, (uint32_t)(s->n - l->elem_start));
    l->i++;
}

static inline void sb_list_end(sb *s, sb_list *l)
{
    sb_fill_size(s, l->size_hole, l->start);
}

/* An element: tag, this index, size (patched by sb_el_end). */
typedef struct sb_el {
    size_t start, size_hole;
} sb_el;

static inline sb_el sb_el_begin(sb *s, uint32_t tag, uint32_t index)
{
    sb_el e;
    e.start = s->n;
    sb_w(s, tag);
    sb_w(s, index);
    e.size_hole = sb_hole(s);
    return e;
}

static inline void sb_el_end(sb *s, sb_el e)
{
    sb_fill_size(s, e.size_hole, e.start);
}

static inline void sb_name(sb *s, uint32_t tag, uint32_t index, const char *str, uint32_t pad)
{
    size_t start = s->n;
    sb_w(s, tag);
    sb_w(s, index);
    sb_w(s, 16);
    size_t hole = sb_hole(s);
    sb_bytes(s, str, strlen(str));
    static const uint8_t z[8] = {0};
    sb_bytes(s, z, pad);
    sb_fill_size(s, hole, start);
}

#define NONE_ 0xffffffffu

/* The FileHeader; returns the position of its first list-size word so the
 * caller can patch the per-list counts. */
static inline size_t sb_file_header(sb *s, uint32_t version, int niff2)
{
    sb_w(s, version);
    sb_w(s, 0); /* file_size */
    sb_w(s, 0); /* header_tag */
    sb_w(s, niff2 ? 100 + 44 + 4 : 100 + 8 + 4);
    size_t counts = s->n;
    for (int i = 0; i < 19; i++) sb_w(s, 0);
    sb_w(s, niff2 ? 44 : 8); /* NEB: 9 NIFF2 words + 2 words of other data / raw 8 bytes */
    sb_w(s, 4);
    if (niff2) {
        for (int i = 0; i < 9; i++) sb_w(s, 0);
        SB_W(s, 0x11111111, 0x22222222);
    } else {
        SB_W(s, 0xaaaaaaaa, 0xbbbbbbbb);
    }
    sb_w(s, 0x55555555); /* UEB */
    return counts;
}

/* Index of a list's count in the FileHeader (19 NIFF1 words, then 9 in the NEB). */
enum {
    H_SCENE,
    H_ENV,
    H_CAM,
    H_LIGHT,
    H_OBJ,
    H_SHAPE,
    H_VTX,
    H_COLOR,
    H_VECTOR,
    H_ST,
    H_TRI,
    H_PART,
    H_MAT,
    H_TEX,
    H_TEX_IMG,
    H_ANIM,
    H_COLL,
    H_SWITCH,
    H_NAME,
    H_CI_IMG,
    H_COLOR_PALETTE,
    H_ENVELOPE,
    H_CLUSTER,
    H_WEIGHT,
    H_CHAIN_ROOT,
    H_JOINT,
    H_EFFECTOR,
    H_EXTERNAL_NAME
};

static inline void sb_set_count(sb *s, size_t counts, int h, size_t list_start)
{
    size_t at = h < 19 ? counts + 4 * (size_t)h : counts + 4 * 19 + 8 + 4 * (size_t)(h - 19);
    sb_patch(s, at, (uint32_t)(s->n - list_start));
}

static inline void sb_scene(sb *s, int niff2)
{
    size_t start = s->n;
    SB_W(s, 0x00010000, 44);
    size_t hole = sb_hole(s);
    SB_W(s, 0x18, 0, 1, 1, 1, 1);
    sb_w(s, niff2 ? 20 + 4 * 3 : 0); /* neb */
    sb_w(s, 0);
    SB_W(s, 0, 0, 0, 0); /* one link each: obj, env, cam, light */
    if (niff2) SB_W(s, 1, 1, 0, 0, 0, /* chain root link */ 0, /* external obj */ 1, 2);
    sb_fill_size(s, hole, start);
}

static inline void sb_generic_lists_niff1(sb *s, size_t counts, int niff2)
{
    size_t ls;
    sb_list l;
    sb_el e;
    /* EnvList: one Env with a raw NEB and a UEB */
    ls = s->n;
    l = sb_list_begin(s, 0x00100000, 1);
    sb_elem_begin(s, &l);
    e = sb_el_begin(s, 0x00100100, 0);
    SB_W(s, 0, 1, 0x11223344, 20, 100, 0x00ff00, NONE_, NONE_, NONE_, 4, 8);
    SB_W(s, 0xdeadbeef, 0x01020304, 0x05060708);
    sb_el_end(s, e);
    sb_elem_end(s, &l);
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_ENV, ls);

    /* CamList */
    ls = s->n;
    l = sb_list_begin(s, 0x000e0000, 1);
    sb_elem_begin(s, &l);
    e = sb_el_begin(s, 0x000e0100, 0);
    sb_w(s, 0);
    sb_w(s, 0);
    float clips[9] = {10.f, 32768.f, 160.f, -160.f, 120.f, -120.f, 41.f, 1.3333f, 1.f};
    for (int i = 0; i < 9; i++) sb_f(s, clips[i]);
    SB_W(s, 1, 0, NONE_);
    sb_w(s, niff2 ? 28 : 4);
    sb_w(s, 0);
    if (niff2) SB_W(s, NONE_, NONE_, NONE_, NONE_, 0, 0);
    sb_w(s, 0xcafef00d);
    sb_el_end(s, e);
    sb_elem_end(s, &l);
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_CAM, ls);

    /* LightList: a Light with one directional and one positional DirLight */
    ls = s->n;
    l = sb_list_begin(s, 0x000f0000, 1);
    sb_elem_begin(s, &l);
    {
        size_t st = s->n;
        SB_W(s, 0x000f0100, 0, 48);
        size_t hole = sb_hole(s);
        SB_W(s, 0, 0);
        sb_f(s, 0.25f), sb_f(s, 0.5f), sb_f(s, 0.75f);
        SB_W(s, 2, 0, 0);
        sb_el d = sb_el_begin(s, 0x000f0101, 0);
        sb_f(s, 1), sb_f(s, 1), sb_f(s, 1), sb_f(s, 0), sb_f(s, -1), sb_f(s, 0);
        sb_el_end(s, d);
        d = sb_el_begin(s, 0x000f0102, 1);
        sb_f(s, 1), sb_f(s, 0.5f), sb_f(s, 0), sb_f(s, 1), sb_f(s, 2), sb_f(s, 3), sb_f(s, 4),
            sb_f(s, 5);
        sb_el_end(s, d);
        sb_fill_size(s, hole, st);
    }
    sb_elem_end(s, &l);
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_LIGHT, ls);

    /* ObjList: a root with a LOD and a child (and NIFF 2.0 links), and the child */
    ls = s->n;
    l = sb_list_begin(s, 0x00020000, 2);
    sb_elem_begin(s, &l);
    e = sb_el_begin(s, 0x00020100, 0);
    SB_W(s, 2, 1, 1, 0, 0, 0, 0xd00000, NONE_, NONE_, 0, /* lod */ 1, /* child */ 1, NONE_, 0, 0, 0,
         NONE_);
    sb_w(s, niff2 ? 28 + 4 * 6 + 4 : 8);
    sb_w(s, 4);
    sb_w(s, 0xffffffff); /* lod dist: OBJ_LOD_DIST_MAX (a NaN as float) */
    SB_W(s, 1, 1);       /* lod link, child link */
    if (niff2) {
        SB_W(s, 0, 0xd00000, NONE_, NONE_, /* chain root links */ 1, /* ext lod */ 1,
             /* ext obj */ 1);
        sb_w(s, 0);          /* obj_chain_root_link */
        sb_f(s, 500.f);      /* external_obj_lod_dist */
        SB_W(s, 0, 0, 0, 0); /* lod file/name, obj file/name (ExternalNameList 0) */
        sb_w(s, 0x77777777); /* other extension data */
    } else {
        SB_W(s, 0x12345678, 0x9abcdef0);
    }
    sb_w(s, 0x44444444);
    sb_el_end(s, e);
    sb_elem_end(s, &l);
    sb_elem_begin(s, &l);
    e = sb_el_begin(s, 0x00020100, 1);
    SB_W(s, 3, 1, 1, 0, 0, 0, 0xd00000, NONE_, NONE_, 0, 0, 0, 0, 0, 0, 1, NONE_);
    sb_w(s, niff2 ? 28 : 0);
    sb_w(s, 0);
    if (niff2) SB_W(s, 0, 0xd00000, NONE_, NONE_, 0, 0, 0);
    sb_el_end(s, e);
    sb_elem_end(s, &l);
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_OBJ, ls);

    /* ShapeList */
    ls = s->n;
    l = sb_list_begin(s, 0x00030000, 1);
    sb_elem_begin(s, &l);
    e = sb_el_begin(s, 0x00030100, 0);
    SB_W(s, 4, 0x14, 0, 0, 1);
    sb_w(s, niff2 ? 12 : 0);
    sb_w(s, 0);
    sb_w(s, 0);
    if (niff2) SB_W(s, 0x00080100, NONE_, NONE_);
    sb_el_end(s, e);
    sb_elem_end(s, &l);
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_SHAPE, ls);

    /* VtxList: one group of three vertices */
    ls = s->n;
    l = sb_list_begin(s, 0x00040000, 1);
    sb_elem_begin(s, &l);
    {
        size_t st = s->n;
        SB_W(s, 0x00040100, 0, 24);
        size_t hole = sb_hole(s);
        SB_W(s, 5, 3);
        float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
        for (int i = 0; i < 9; i++) sb_f(s, v[i]);
        sb_fill_size(s, hole, st);
    }
    sb_elem_end(s, &l);
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_VTX, ls);

    /* TriList before ColorList, as real files order them (R2): a plain
     * group and one with FULL vertices and KEY STs */
    ls = s->n;
    l = sb_list_begin(s, 0x00080000, 2);
    for (uint32_t g = 0; g < 2; g++) {
        sb_elem_begin(s, &l);
        size_t st = s->n;
        SB_W(s, 0x00080100, g, 32);
        size_t hole = sb_hole(s);
        uint32_t anim = g ? 0x200001u : 0u;
        SB_W(s, 6, anim, g ? 2 : 0, 1);
        if (g) {
            SB_W(s, 0, 0, 0);        /* vtx FULL: frame_num + 1 = 3 entries */
            SB_W(s, 0, 0, 0, 0);     /* tri_color, vtx_color, tri_nv, vtx_nv */
            SB_W(s, 2, 0, 10, 0, 0); /* st KEY: 2 keys (0, 10), 2 group indices */
        } else {
            SB_W(s, 0, 0, 0, 0, 0, 0);
        }
        sb_el t = sb_el_begin(s, 0x00080101, 0);
        SB_W(s, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2);
        sb_w(s, g ? 0 : 4);
        sb_w(s, g ? 0 : 4);
        if (!g) SB_W(s, 0xabababab, 0xcdcdcdcd);
        sb_el_end(s, t);
        sb_fill_size(s, hole, st);
        sb_elem_end(s, &l);
    }
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_TRI, ls);

    /* ColorList and VectorList: two counts, two size arrays */
    for (int which = 0; which < 2; which++) {
        ls = s->n;
        uint32_t list_tag = which ? 0x00060000 : 0x00050000;
        SB_W(s, list_tag, 28 + 8);
        size_t hole = sb_hole(s);
        SB_W(s, 1, 1, 0, 0);
        size_t sizes = s->n;
        SB_W(s, 0, 0);
        for (int k = 0; k < 2; k++) {
            size_t st = s->n;
            uint32_t tag =
                which ? (k ? 0x00060200u : 0x00060100u) : (k ? 0x00050200u : 0x00050100u);
            SB_W(s, tag, 0, 20);
            size_t h2 = sb_hole(s);
            sb_w(s, 2);
            int comps = which ? 3 : 4;
            for (int i = 0; i < 2 * comps; i++) sb_f(s, (float)(i + 1) / 8.f);
            sb_fill_size(s, h2, st);
            sb_patch(s, sizes + 4 * (size_t)k, (uint32_t)(s->n - st));
        }
        sb_fill_size(s, hole, ls);
        sb_set_count(s, counts, which ? H_VECTOR : H_COLOR, ls);
    }

    /* StList */
    ls = s->n;
    l = sb_list_begin(s, 0x00070000, 1);
    sb_elem_begin(s, &l);
    {
        size_t st = s->n;
        SB_W(s, 0x00070100, 0, 20);
        size_t hole = sb_hole(s);
        sb_w(s, 3);
        for (int i = 0; i < 6; i++) sb_f(s, (float)i * 0.5f);
        sb_fill_size(s, hole, st);
    }
    sb_elem_end(s, &l);
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_ST, ls);

    /* PartList */
    ls = s->n;
    l = sb_list_begin(s, 0x00090000, 1);
    sb_elem_begin(s, &l);
    e = sb_el_begin(s, 0x00090100, 0);
    SB_W(s, 7, 0x80000000, 0, 2, 0, 0, 0, 0);
    sb_el_end(s, e);
    sb_elem_end(s, &l);
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_PART, ls);

    /* MatList: NIFF 2.0 NEB with an external texture and colour animations */
    ls = s->n;
    l = sb_list_begin(s, 0x000a0000, 1);
    sb_elem_begin(s, &l);
    e = sb_el_begin(s, 0x000a0100, 0);
    SB_W(s, 8, 0, 0x12, 1, 2, 3, 4);
    sb_f(s, 1), sb_f(s, 0.5f), sb_f(s, 0.25f), sb_f(s, 1);
    SB_W(s, 0, 1, 2, 3, 4, 5, 6, 7, NONE_, 1);
    sb_w(s, niff2 ? 104 + 8 + 24 + 24 : 0);
    sb_w(s, 0);
    sb_w(s, 0); /* tex_index */
    if (niff2) {
        for (int i = 0; i < 12; i++) sb_f(s, (float)i / 16.f);
        SB_W(s, 0, 1, 2, 3, 4);
        for (int i = 0; i < 4; i++) sb_f(s, 0.125f * (float)i);
        SB_W(s, NONE_, NONE_, 1, 1, 1);
        SB_W(s, 0, 0); /* external tex file/name */
        SB_W(s, 2, 0);
        sb_f(s, 1), sb_f(s, 0), sb_f(s, 0), sb_f(s, 1);
        SB_W(s, 2, 30);
        sb_f(s, 0), sb_f(s, 1), sb_f(s, 0), sb_f(s, 1);
    }
    sb_el_end(s, e);
    sb_elem_end(s, &l);
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_MAT, ls);

    /* TexList: a static and an animated TexDataArea; the second uses palettes */
    ls = s->n;
    l = sb_list_begin(s, 0x000b0000, 2);
    for (uint32_t t = 0; t < 2; t++) {
        sb_elem_begin(s, &l);
        size_t st = s->n;
        SB_W(s, 0x000b0100, t, 52);
        size_t hole = sb_hole(s);
        SB_W(s, 9, 0x205, 1, 0x100, t ? 1 : 0);
        sb_w(s, t ? 20 + 4 * (3 * 1 + 3 * 2 + 2 * 3) : 28);
        sb_w(s, t ? 15 : 0);
        sb_w(s, niff2 ? (t ? 20 + 24 + 16 : 20) : 0);
        sb_w(s, 0);
        if (t) {
            SB_W(s, 32, 32, 1, 2, 3, /* scale */ 0, 16, 16, /* offset */ 0, 5, 0, 0, 1, 1,
                 /* img */ 0, 1, 2, 0, 0, 0);
        } else {
            SB_W(s, 30, 30, 30, 30, 0, 0, 0);
        }
        if (niff2) {
            SB_W(s, 1, 1, 0, t ? 1 : 0, t ? 1 : 0);
            if (t) SB_W(s, 0, 0, 0, 1, 1, 1, /* external */ 0, 0, 0, 0);
        }
        sb_fill_size(s, hole, st);
        sb_elem_end(s, &l);
    }
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_TEX, ls);

    /* TexImgList: 2x1 RGBA pixels, a mipmap offset in the NEB */
    ls = s->n;
    l = sb_list_begin(s, 0x00120000, 1);
    sb_elem_begin(s, &l);
    {
        size_t st = s->n;
        SB_W(s, 0x00120100, 0, 24);
        size_t hole = sb_hole(s);
        sb_w(s, niff2 ? 8 : 0);
        sb_w(s, 0);
        SB_W(s, 0xff0000ff, 0x00ff00ff);
        if (niff2) SB_W(s, 1, 0);
        sb_fill_size(s, hole, st);
    }
    sb_elem_end(s, &l);
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_TEX_IMG, ls);
}

static inline void sb_anim_trs(sb *s, float base)
{
    for (int i = 0; i < 10; i++) sb_f(s, base + (float)i);
}

static inline void sb_anim_list(sb *s, size_t counts, int niff2)
{
    size_t ls = s->n;
    sb_list l = sb_list_begin(s, 0x000c0000, 2);
    for (uint32_t g = 0; g < 2; g++) {
        sb_elem_begin(s, &l);
        size_t st = s->n;
        SB_W(s, 0x000c0100, g, 48);
        size_t hole = sb_hole(s);
        uint32_t use = g ? 0xffu : 0u;
        uint32_t nanim = g ? 0 : 5;
        SB_W(s, 10, g ? 0 : 3, 1, nanim, 0, 0x00010203);
        size_t neb = s->n;
        SB_W(s, 0, 0);
        if (!g) {
            sb_el a = sb_el_begin(s, 0x000c0101, 0);
            sb_anim_trs(s, 0);
            sb_el_end(s, a);
            a = sb_el_begin(s, 0x000c0104, 1);
            SB_W(s, 0, 10, 2);
            sb_anim_trs(s, 10);
            sb_el_end(s, a);
            a = sb_el_begin(s, 0x000c0105, 2);
            SB_W(s, 0, 1);
            sb_el_end(s, a);
            a = sb_el_begin(s, 0x000c0103, 3);
            sb_anim_trs(s, 20);
            sb_el_end(s, a);
            a = sb_el_begin(s, 0x000c0102, 4);
            sb_anim_trs(s, 30);
            sb_el_end(s, a);
        }
        if (niff2) {
            size_t ns = s->n;
            sb_w(s, use);
            for (int c = 0; c < 8; c++) sb_w(s, g ? 1 : 0);
            for (int c = 0; c < 7; c++)
                SB_W(s, g && c == 4 ? 0x00020000 : NONE_, g && c == 4 ? 1 : NONE_);
            for (int c = 0; c < 14; c++) sb_w(s, NONE_);
            if (g) {
                static const int words[8] = {10, 4, 4, 4, 14, 8, 8, 8};
                for (int c = 0; c < 8; c++) {
                    SB_W(s, 2, 0);
                    for (int k = 2; k < words[c]; k++) sb_f(s, (float)(c * 100 + k));
                }
            }
            sb_patch(s, neb, (uint32_t)(s->n - ns));
        }
        sb_fill_size(s, hole, st);
        sb_elem_end(s, &l);
    }
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_ANIM, ls);
}

static inline void sb_tail_lists_niff1(sb *s, size_t counts)
{
    size_t ls;
    sb_list l;
    /* CollList: one CollGroup, kept raw by the reader */
    ls = s->n;
    l = sb_list_begin(s, 0x000d0000, 1);
    sb_elem_begin(s, &l);
    SB_W(s, 0x000d1000, 0, 32, 32, 11, 0, 0, 0);
    sb_elem_end(s, &l);
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_COLL, ls);

    /* SwitchList */
    ls = s->n;
    l = sb_list_begin(s, 0x00130000, 1);
    sb_elem_begin(s, &l);
    sb_el e = sb_el_begin(s, 0x00130100, 0);
    SB_W(s, 0x00020000, 0, 2, 1, 0, 0, 10, 20, 0, 1);
    sb_el_end(s, e);
    sb_elem_end(s, &l);
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_SWITCH, ls);

    /* NameList: the three padding variants (R19) */
    static const char *const names[] = {"NIFF_Scene_Root",
                                        "arm",
                                        "abcd",
                                        "wxyz",
                                        "elbow",
                                        "shape",
                                        "vtx",
                                        "tri",
                                        "part",
                                        "mat",
                                        "tex",
                                        "anim",
                                        "weights",
                                        "morph",
                                        "full",
                                        "envelope"};
    ls = s->n;
    uint32_t nn = (uint32_t)(sizeof names / sizeof names[0]);
    l = sb_list_begin(s, 0x00110000, nn);
    for (uint32_t i = 0; i < nn; i++) {
        sb_elem_begin(s, &l);
        size_t len = strlen(names[i]);
        uint32_t pad = i == 3 ? 4 : (uint32_t)(len % 4 ? 4 - len % 4 : 0);
        sb_name(s, 0x00110100, i, names[i], pad);
        sb_elem_end(s, &l);
    }
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_NAME, ls);
}

static inline void sb_ik_node(sb *s, uint32_t tag, uint32_t index, int kind)
{
    sb_el e = sb_el_begin(s, tag, index);
    if (kind == 0) SB_W(s, 1, 0, 1, 1, 0, 0); /* ChainRoot */
    if (kind == 1) {                          /* Joint */
        SB_W(s, 1, 0x10001);
        sb_f(s, 2.5f), sb_f(s, 0), sb_f(s, 0), sb_f(s, 1);
        SB_W(s, 1, 1, NONE_, 0, 1);
    }
    if (kind == 2) SB_W(s, 1, 1, 1, 1, 1); /* Effector */
    SB_W(s, 0, 4, 1, 0, 0, 0x66666666);
    sb_el_end(s, e);
}

static inline void sb_niff2_lists(sb *s, size_t counts)
{
    size_t ls;
    sb_list l;
    sb_el e;
    /* CiImgList: 2x2, 8-bit indices = one word */
    ls = s->n;
    l = sb_list_begin(s, 0x00200000, 1);
    sb_elem_begin(s, &l);
    e = sb_el_begin(s, 0x00200100, 0);
    SB_W(s, 1, 2, 2, 8);
    for (int i = 0; i < 12; i++) sb_w(s, 0);
    SB_W(s, 0, 0, 0x00010203);
    sb_el_end(s, e);
    sb_elem_end(s, &l);
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_CI_IMG, ls);

    /* ColorPaletteList: 16 colours = 8 words */
    ls = s->n;
    l = sb_list_begin(s, 0x00210000, 1);
    sb_elem_begin(s, &l);
    e = sb_el_begin(s, 0x00210100, 0);
    SB_W(s, 1, 16, 0);
    for (int i = 0; i < 13; i++) sb_w(s, 0);
    SB_W(s, 0, 0);
    for (uint32_t i = 0; i < 8; i++) sb_w(s, 0xf801f801u + i);
    sb_el_end(s, e);
    sb_elem_end(s, &l);
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_COLOR_PALETTE, ls);

    /* EnvelopeList: every part kind and two triangles */
    ls = s->n;
    l = sb_list_begin(s, 0x00220000, 1);
    sb_elem_begin(s, &l);
    e = sb_el_begin(s, 0x00220100, 0);
    SB_W(s, 15, 0, 1, 1, 1, 2, 4, 0);
    {
        sb_el p = sb_el_begin(s, 0x00220110, 0);
        SB_W(s, 14, 0x00020000, 0, NONE_, NONE_, 0, 0, 0, 0, 0, 0, 4, 4);
        SB_W(s, 0x01010101, 0x02020202);
        sb_el_end(s, p);
        p = sb_el_begin(s, 0x00220120, 0);
        SB_W(s, 12, 2, 0, 1, 0, 0);
        SB_W(s, 0x00020000, 0x00250000, 0, 0, /* external */ 0, 0);
        for (int k = 0; k < 6; k++) SB_W(s, 0, 0, 0);
        sb_el_end(s, p);
        p = sb_el_begin(s, 0x00220130, 0);
        SB_W(s, 13, 0x00020000, 0, NONE_, NONE_, 0x00020000, 1, NONE_, NONE_, 0, 9, 0, 0);
        for (int k = 0; k < 5 * 9; k++) sb_w(s, 0);
        sb_el_end(s, p);
        for (uint32_t t = 0; t < 2; t++) {
            p = sb_el_begin(s, 0x00220180, t);
            SB_W(s, t ? 0x00220120 : 0x00220110, 0, t, t, t ? 1 : NONE_);
            SB_W(s, 0x00220110, 0, 0, 0, 0, 0, NONE_);
            SB_W(s, 0x00220120, 0, 1, 1, 1, 1, 1);
            SB_W(s, 0x00220130, 0, 2, 2, 2, 2, NONE_);
            sb_el_end(s, p);
        }
    }
    sb_w(s, 0x99999999); /* the Envelope's NEB, after its triangles */
    sb_el_end(s, e);
    sb_elem_end(s, &l);
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_ENVELOPE, ls);

    /* ClusterList */
    ls = s->n;
    l = sb_list_begin(s, 0x00280000, 1);
    sb_elem_begin(s, &l);
    e = sb_el_begin(s, 0x00280100, 0);
    SB_W(s, 1, 0, 1, 1, 0, 0);
    {
        sb_el c = sb_el_begin(s, 0x00280110, 0);
        SB_W(s, 1, 0x00020000, 1, NONE_, NONE_, 0, 0, 0, 0, 0, 0);
        sb_el_end(s, c);
        c = sb_el_begin(s, 0x00280180, 0);
        SB_W(s, 0x00280110, 0, 0, 0);
        for (uint32_t k = 0; k < 3; k++) SB_W(s, 0x00280110, 0, k, k, k, k);
        sb_el_end(s, c);
    }
    sb_el_end(s, e);
    sb_elem_end(s, &l);
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_CLUSTER, ls);

    /* WeightList */
    ls = s->n;
    l = sb_list_begin(s, 0x00230000, 1);
    sb_elem_begin(s, &l);
    e = sb_el_begin(s, 0x00230100, 0);
    SB_W(s, 12, 3, 0, 0);
    sb_f(s, 100), sb_f(s, 50), sb_f(s, 25);
    sb_el_end(s, e);
    sb_elem_end(s, &l);
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_WEIGHT, ls);

    static const uint32_t ik_tags[3][2] = {
        {0x00240000, 0x00240100}, {0x00250000, 0x00250100}, {0x00260000, 0x00260100}};
    static const int ik_h[3] = {H_CHAIN_ROOT, H_JOINT, H_EFFECTOR};
    for (int k = 0; k < 3; k++) {
        ls = s->n;
        l = sb_list_begin(s, ik_tags[k][0], 1);
        sb_elem_begin(s, &l);
        sb_ik_node(s, ik_tags[k][1], 0, k);
        sb_elem_end(s, &l);
        sb_list_end(s, &l);
        sb_set_count(s, counts, ik_h[k], ls);
    }

    /* ExternalNameList */
    ls = s->n;
    l = sb_list_begin(s, 0x00270000, 1);
    sb_elem_begin(s, &l);
    sb_name(s, 0x00270100, 0, "other.nif", 3);
    sb_elem_end(s, &l);
    sb_list_end(s, &l);
    sb_set_count(s, counts, H_EXTERNAL_NAME, ls);
}

/* A complete NIFF 2.0 (niff2 = 1) or NIFF 1.0 file. *size receives the
 * length; the caller frees the result. */
static inline uint8_t *sample_file(int niff2, size_t *size)
{
    sb s = {0};
    size_t counts = sb_file_header(&s, niff2 ? 0x02010200u : 0x05000100u, niff2);
    size_t ls = s.n;
    sb_scene(&s, niff2);
    sb_set_count(&s, counts, H_SCENE, ls);
    sb_generic_lists_niff1(&s, counts, niff2);
    sb_anim_list(&s, counts, niff2);
    sb_tail_lists_niff1(&s, counts);
    if (niff2) sb_niff2_lists(&s, counts);
    sb_patch(&s, 4, (uint32_t)s.n);
    *size = s.n;
    return s.b;
}

#endif
