/* Materials, textures and images of the scene (include/niff/view.h): the
 * Mat that applies to a triangle (Part, else Shape, else Obj: the lowest
 * level wins), what its colour combiner takes its colour from, the Tex's
 * sampler, and its image decoded to RGBA8 (TexImg RGBA8888, or a CiImg
 * through its ColorPalette). */
#include <stdlib.h>
#include <string.h>

#include "convert/view_internal.h"
#include "rules/rules.h"

#define TEX_ANIM_FLIPBOOK_ANY 0x3u
#define TEX_ANIM_SCROLL_ANY   0x330u

/* Every (Mat, alpha mode, culling, cycle) combination made so far, so each
 * is one scene material. 3 alpha modes x 4 culling states x 2 cycles. */
#define MAT_VARIANTS 24u

static uint32_t alpha_mode_of(uint32_t render_pri)
{
    switch (render_pri & NIFF_OBJ_RENDER_MODE_MASK) {
    case NIFF_OBJ_RENDER_TEX_EDGE: return NIFF_VIEW_ALPHA_MASK;
    case NIFF_OBJ_RENDER_XLU_SURF:
    case NIFF_OBJ_RENDER_XLU_INTER:
    case NIFF_OBJ_RENDER_XLU_DECAL: return NIFF_VIEW_ALPHA_BLEND;
    default: return NIFF_VIEW_ALPHA_OPAQUE;
    }
}

/* ------------------------------------------------------------ images */

static uint32_t add_image(niff_view *s, uint32_t kind, uint32_t index, uint32_t palette, uint32_t w,
                          uint32_t h, uint8_t *rgba)
{
    niffi_view *in = s->internal_;
    if (niffi_view_grow(s, &s->image, &in->image_cap, (size_t)s->image_num + 1, 4) != 0)
        return NIFF_NONE;
    niff_view_image *img = &s->image[s->image_num];
    img->source_kind = kind;
    img->source_index = index;
    img->palette = palette;
    img->width = w;
    img->height = h;
    img->rgba = rgba;
    return s->image_num++;
}

static uint32_t find_image(const niff_view *s, uint32_t kind, uint32_t index, uint32_t palette,
                           uint32_t w, uint32_t h)
{
    for (uint32_t i = 0; i < s->image_num; i++) {
        const niff_view_image *img = &s->image[i];
        if (img->source_kind == kind && img->source_index == index && img->palette == palette &&
            img->width == w && img->height == h)
            return i;
    }
    return NIFF_NONE;
}

/* TexImg `index` as a w x h RGBA8888 image, flipped to top-down rows. */
static uint32_t teximg_image(niff_view *s, uint32_t tex, uint32_t index, uint32_t w, uint32_t h,
                             int *oom)
{
    const niff_file *f = s->file;
    uint32_t found = find_image(s, NIFF_TAG_TEX_IMG, index, NIFF_NONE, w, h);
    if (found != NIFF_NONE) return found;
    if (index >= f->tex_img_list.tex_img_num) {
        niffi_view_note(s, "Tex %u: TexImg %u does not exist: no texture", (unsigned)tex,
                        (unsigned)index);
        return NIFF_NONE;
    }
    const niff_blob *data = &f->tex_img_list.tex_img[index].tex_img_data;
    size_t row = (size_t)w * 4;
    if (w == 0 || h == 0 || w > 0x10000u || h > 0x10000u || (uint64_t)row * h > data->size) {
        niffi_view_note(s, "Tex %u: TexImg %u holds %u bytes, not %u x %u RGBA8888: no texture",
                        (unsigned)tex, (unsigned)index, (unsigned)data->size, (unsigned)w,
                        (unsigned)h);
        return NIFF_NONE;
    }
    uint8_t *rgba = niffi_view_alloc(s, (size_t)h, row);
    if (!rgba) {
        *oom = 1;
        return NIFF_NONE;
    }
    for (uint32_t y = 0; y < h; y++)
        memcpy(rgba + (size_t)y * row, data->data + (size_t)(h - 1 - y) * row, row);
    uint32_t r = add_image(s, NIFF_TAG_TEX_IMG, index, NIFF_NONE, w, h, rgba);
    if (r == NIFF_NONE) *oom = 1;
    return r;
}

/* 16-bit palette colour k (two per word, the first in the high half). */
static void palette_color(const niff_color_palette *p, uint32_t k, uint8_t out[4])
{
    uint32_t word = k / 2 < p->color_array_num ? p->color_array[k / 2] : 0;
    uint32_t c = (k & 1) ? word & 0xffffu : word >> 16;
    if (p->color_type == 1) { /* IA16: intensity, alpha */
        out[0] = out[1] = out[2] = (uint8_t)(c >> 8);
        out[3] = (uint8_t)c;
    } else { /* RGBA16: 5-5-5-1 */
        uint32_t r = (c >> 11) & 31, g = (c >> 6) & 31, b = (c >> 1) & 31;
        out[0] = (uint8_t)(r << 3 | r >> 2);
        out[1] = (uint8_t)(g << 3 | g >> 2);
        out[2] = (uint8_t)(b << 3 | b >> 2);
        out[3] = (c & 1) ? 255 : 0;
    }
}

/* CiImg `index` through ColorPalette `palette` (bank `bank` of 16 for 4-bit). */
static uint32_t ci_image(niff_view *s, uint32_t tex, uint32_t index, uint32_t palette,
                         uint32_t bank, int *oom)
{
    const niff_file *f = s->file;
    if (index >= f->ci_img_list.ci_img_num || palette >= f->color_palette_list.color_palette_num) {
        niffi_view_note(s, "Tex %u: CiImg %u or ColorPalette %u does not exist: no texture",
                        (unsigned)tex, (unsigned)index, (unsigned)palette);
        return NIFF_NONE;
    }
    const niff_ci_img *ci = &f->ci_img_list.ci_img[index];
    const niff_color_palette *pal = &f->color_palette_list.color_palette[palette];
    uint32_t w = ci->ci_img_width, h = ci->ci_img_height, depth = ci->ci_img_pixel_depth;
    uint32_t found = find_image(s, NIFF_TAG_CI_IMG, index, palette | bank << 24, w, h);
    if (found != NIFF_NONE) return found;
    uint32_t per_word = depth == 4 ? 8 : 4;
    if ((depth != 4 && depth != 8) || w == 0 || h == 0 || w > 0x10000u || h > 0x10000u ||
        ((uint64_t)w * h + per_word - 1) / per_word > ci->pixel_index_array_num) {
        niffi_view_note(s, "Tex %u: CiImg %u is not a %u x %u image of 4 or 8 bits: no texture",
                        (unsigned)tex, (unsigned)index, (unsigned)w, (unsigned)h);
        return NIFF_NONE;
    }
    uint8_t *rgba = niffi_view_alloc(s, (size_t)w * h, 4);
    if (!rgba) {
        *oom = 1;
        return NIFF_NONE;
    }
    for (uint64_t i = 0; i < (uint64_t)w * h; i++) {
        uint32_t word = ci->pixel_index_array[i / per_word], slot = (uint32_t)(i % per_word);
        uint32_t k =
            depth == 4 ? (word >> (28 - 4 * slot)) & 15u : (word >> (24 - 8 * slot)) & 255u;
        if (depth == 4) k += 16 * bank;
        uint32_t x = (uint32_t)(i % w), y = (uint32_t)(i / w); /* y from the bottom */
        palette_color(pal, k, rgba + 4 * ((size_t)(h - 1 - y) * w + x));
    }
    uint32_t r = add_image(s, NIFF_TAG_CI_IMG, index, palette | bank << 24, w, h, rgba);
    if (r == NIFF_NONE) *oom = 1;
    return r;
}

/* ------------------------------------------------------------ textures */

static uint32_t wrap_of(uint32_t v)
{
    return v == 1 ? NIFF_VIEW_WRAP_CLAMP : v == 2 ? NIFF_VIEW_WRAP_MIRROR : NIFF_VIEW_WRAP_REPEAT;
}

/* The scene texture of Tex `t`, made once; NIFF_NONE when out of memory
 * (*oom set) or when t does not exist. */
static uint32_t texture_of(niff_view *s, uint32_t t, int *oom)
{
    const niff_file *f = s->file;
    niffi_view *in = s->internal_;
    if (t >= f->tex_list.tex_num) {
        niffi_view_note(s, "a Mat names Tex %u, which does not exist: no texture", (unsigned)t);
        return NIFF_NONE;
    }
    if (in->tex_texture[t]) return in->tex_texture[t] - 1;
    const niff_tex *tex = &f->tex_list.tex[t];
    const niff_tex_data_area *a = &tex->tex_data_area;
    uint32_t img = NIFF_NONE, first = a->tex_tile_img_num ? a->tex_tile_img_index[0] : NIFF_NONE;
    int niff2 = NIFF_VERSION_NIFF(f->file_header.version) == NIFF_VERSION_2_0;

    if (niff2 && tex->use_color_palette == 1 && tex->color_palette_index)
        img = ci_image(s, t, first, tex->color_palette_index[0],
                       tex->tlut_palette_number ? tex->tlut_palette_number[0] & 15u : 0, oom);
    else
        img = teximg_image(s, t, first, a->tex_img_width, a->tex_img_height, oom);
    if (*oom) return NIFF_NONE;

    if (niffi_view_grow(s, &s->texture, &in->texture_cap, (size_t)s->texture_num + 1, 4) != 0) {
        *oom = 1;
        return NIFF_NONE;
    }
    niff_view_texture *st = &s->texture[s->texture_num];
    st->tex = t;
    st->image = img;
    st->wrap_s = wrap_of(tex->tex_wrap_s & 0xffu);
    st->wrap_t = wrap_of((tex->tex_wrap_t >> 8) & 0xffu);
    st->filter = niff2 && tex->tex_filter == 0 ? NIFF_VIEW_FILTER_NEAREST : NIFF_VIEW_FILTER_LINEAR;
    st->flipbook = (tex->tex_anim & TEX_ANIM_FLIPBOOK_ANY) && a->tex_tile_img_num > 1;
    if (st->flipbook)
        niffi_view_note(s, "Tex %u: a flipbook of %u images: only the first is exported",
                        (unsigned)t, (unsigned)a->tex_tile_img_num);
    if (tex->tex_anim & TEX_ANIM_SCROLL_ANY)
        niffi_view_note(s, "Tex %u: scrolling (tex_anim 0x%x) is not exported", (unsigned)t,
                        (unsigned)tex->tex_anim);
    if (a->tex_tile_scale_num && a->tex_tile_offset_num &&
        (a->tex_tile_width[0] != a->tex_img_width || a->tex_tile_height[0] != a->tex_img_height ||
         a->tex_tile_offset_x[0] || a->tex_tile_offset_y[0]))
        niffi_view_note(s,
                        "Tex %u: a tile of %ux%u at (%u, %u) of the image is exported as the "
                        "whole image",
                        (unsigned)t, (unsigned)a->tex_tile_width[0],
                        (unsigned)a->tex_tile_height[0], (unsigned)a->tex_tile_offset_x[0],
                        (unsigned)a->tex_tile_offset_y[0]);
    in->tex_texture[t] = s->texture_num + 1;
    return s->texture_num++;
}

/* ------------------------------------------------------------ colour combiner */

typedef struct cc_use {
    int prim, shade, tex0, tex1, other;
} cc_use;

/* An N64 combiner input byte (MAT_CC_N64_*: colour and alpha forms). */
static void cc_input(uint32_t x, int cycle2, cc_use *u)
{
    switch (x) {
    case 0x0e:
    case 0x0f: break; /* 1, 0 */
    case 0x01:
    case 0x07: u->tex0 = 1; break; /* TEX0 */
    case 0x02:
    case 0x08: u->tex1 = 1; break; /* TEX1 */
    case 0x03:
    case 0x09: u->prim = 1; break; /* PRIMITIVE */
    case 0x04:
    case 0x0a: u->shade = 1; break; /* SHADE */
    case 0x00:
    case 0x06:
        if (!cycle2) u->other = 1;
        break;             /* COMBINED */
    default: u->other = 1; /* ENV, LOD, noise, keys, K4, K5 */
    }
}

/* (a − b)·c + d, a byte each (a in the high byte). A plain product a·c or a
 * single input d is exact; anything else is approximated by the product of
 * its inputs. */
static void cc_n64(uint32_t word, int cycle2, cc_use *u)
{
    uint32_t a = word >> 24, b = (word >> 16) & 0xffu, c = (word >> 8) & 0xffu, d = word & 0xffu;
    int product = !(c == 0x0f || (a == 0x0f && b == 0x0f));
    if (word == NIFF_NONE) return;
    if (product) {
        cc_input(a, cycle2, u);
        cc_input(c, cycle2, u);
        if (b != 0x0f) {
            cc_input(b, cycle2, u);
            u->other = 1;
        }
        if (d != 0x0f) {
            cc_input(d, cycle2, u);
            u->other = 1;
        }
    } else {
        cc_input(d, cycle2, u);
    }
}

static void material_from_mat(niff_view *s, niff_view_material *sm, niffi_corner_needs *needs,
                              uint32_t mat_index, int two_cycle, int *oom)
{
    const niff_mat *mat = &s->file->mat_list.mat[mat_index];
    cc_use col = {0, 0, 0, 0, 0}, alp = {0, 0, 0, 0, 0};
    float prim[4] = {mat->prim_red, mat->prim_green, mat->prim_blue, mat->prim_alpha};
    int n64 = mat->mat_type == NIFF_MAT_TYPE_N64;

    sm->lit = (mat->mat_shade_type & NIFF_MAT_SHADE_LIGHT_MASK) != 0;
    sm->flat = (mat->mat_shade_type & NIFF_MAT_SHADE_SMOOTH) == 0;
    if (mat->prim_color_anim_num && mat->prim_color_anim) {
        prim[0] = mat->prim_color_anim[0].prim_color_anim_red;
        prim[1] = mat->prim_color_anim[0].prim_color_anim_green;
        prim[2] = mat->prim_color_anim[0].prim_color_anim_blue;
        prim[3] = mat->prim_color_anim[0].prim_color_anim_alpha;
        niffi_view_note(s,
                        "Mat %u: primitive colour animation (%u keys): the first key is "
                        "exported",
                        (unsigned)mat_index, (unsigned)mat->prim_color_anim_num);
    }
    if (n64) {
        cc_n64(mat->mat_color_type0, 0, &col);
        cc_n64(mat->mat_alpha_type0, 0, &alp);
        if (two_cycle) {
            cc_n64(mat->mat_color_type1, 1, &col);
            cc_n64(mat->mat_alpha_type1, 1, &alp);
        }
        /* Lit, SHADE is the lighting (the viewer's); unlit, the vertex colours;
         * a combiner that ignores SHADE ignores the lighting too. */
        if (!col.shade) sm->lit = 0;
        needs->vertex_color = 1;
        needs->color_rgb = col.shade && !sm->lit;
        needs->color_alpha = alp.shade;
    } else {
        unsigned c = niffi_cc_niff_inputs(mat->mat_color_type0, 0);
        unsigned a = niffi_cc_niff_inputs(mat->mat_alpha_type0, 1);
        col.prim = (c & NIFFI_CC_PRIM) != 0;
        col.tex0 = (c & NIFFI_CC_TEX0) != 0;
        col.tex1 = (c & NIFFI_CC_TEX1) != 0;
        alp.prim = (a & NIFFI_CC_PRIM) != 0;
        alp.tex0 = (a & NIFFI_CC_TEX0) != 0;
        int vrgb = (c & (NIFFI_CC_VTX | NIFFI_CC_TRI)) != 0;
        int valpha = (a & (NIFFI_CC_VTX | NIFFI_CC_TRI)) != 0;
        int tri_first = (c & NIFFI_CC_TRI) && !(c & NIFFI_CC_VTX);
        needs->vertex_color = tri_first ? 2 : 1;
        needs->color_rgb = vrgb;
        needs->color_alpha = valpha;
    }
    /* an opaque render mode ignores alpha, wherever it comes from */
    if (sm->alpha_mode == NIFF_VIEW_ALPHA_OPAQUE) needs->color_alpha = 0;
    if (!needs->color_rgb && !needs->color_alpha) needs->vertex_color = 0;
    sm->vertex_color = needs->vertex_color != 0;
    needs->flat = (int)sm->flat;
    for (int i = 0; i < 3; i++) sm->base_color[i] = col.prim ? prim[i] : 1.0f;
    sm->base_color[3] = alp.prim ? prim[3] : 1.0f;
    sm->combiner_approx = col.other || alp.other || col.tex1 || alp.tex1;
    sm->texture = NIFF_NONE;
    if ((col.tex0 || alp.tex0) && mat->tex_num > 0)
        sm->texture = texture_of(s, mat->tex_index[0], oom);
    if (mat->tex_num > 1)
        niffi_view_note(s, "Mat %u: %u textures: only the first is exported (as niff2nvf)",
                        (unsigned)mat_index, (unsigned)mat->tex_num);
    if (sm->combiner_approx)
        niffi_view_note(s,
                        "Mat %u: colour combiner 0x%08x / 0x%08x approximated by the "
                        "product of its inputs",
                        (unsigned)mat_index, (unsigned)mat->mat_color_type0,
                        (unsigned)mat->mat_alpha_type0);
}

/* ------------------------------------------------------------ per triangle */

uint32_t *niffi_view_tri_parts(niff_view *s, uint32_t shape_index, uint32_t tri_num)
{
    const niff_file *f = s->file;
    const niff_shape *shape = &f->shape_list.shape[shape_index];
    uint32_t *tri_part = niffi_malloc(VA(s), (tri_num ? tri_num : 1) * sizeof *tri_part);
    uint32_t twice = 0;
    if (!tri_part) return NULL;
    memset(tri_part, 0xff, (tri_num ? tri_num : 1) * sizeof *tri_part);
    for (uint32_t k = 0; k < shape->shape_part_num; k++) {
        uint32_t p = shape->shape_part_link[k];
        if (p >= f->part_list.part_num) continue;
        const niff_part *part = &f->part_list.part[p];
        for (uint32_t i = 0; i < part->part_tri_num; i++) {
            uint32_t t = part->tri_index[i];
            if (t >= tri_num) continue;
            if (tri_part[t] == NIFF_NONE)
                tri_part[t] = p;
            else if (tri_part[t] != p)
                twice++;
        }
    }
    if (twice)
        niffi_view_note(s,
                        "Shape %u: %u triangle(s) listed by two Parts: the first Part's "
                        "material is used",
                        (unsigned)shape_index, (unsigned)twice);
    return tri_part;
}

uint32_t niffi_view_material(niff_view *s, uint32_t obj_index, uint32_t shape_index, uint32_t part)
{
    const niff_file *f = s->file;
    niffi_view *in = s->internal_;
    const niff_obj *obj = &f->obj_list.obj[obj_index];
    const niff_shape *shape = &f->shape_list.shape[shape_index];
    uint32_t mat = NIFF_NONE, cull = (shape->shape_type >> 4) & 3u;
    uint32_t alpha = alpha_mode_of(obj->obj_render_pri);
    int two_cycle = obj->obj_render_cycle_type == NIFF_OBJ_RENDER_CYCLE_2CYC;
    int oom = 0;

    mat = niffi_mat_of(part < f->part_list.part_num ? f->part_list.part[part].mat_index : NIFF_NONE,
                       shape->shape_mat_link, obj->obj_mat_link);
    if (mat >= f->mat_list.mat_num) mat = f->mat_list.mat_num; /* the default material */

    if (!in->mat_cache) {
        in->mat_cache =
            niffi_calloc(VA(s), ((size_t)f->mat_list.mat_num + 1) * MAT_VARIANTS, sizeof(uint32_t));
        if (!in->mat_cache) return NIFF_NONE;
    }
    uint32_t *slot =
        &in->mat_cache[(size_t)mat * MAT_VARIANTS + alpha * 8u + cull * 2u + (uint32_t)two_cycle];
    if (*slot) return *slot - 1;

    if (s->material_num == in->material_cap) {
        /* two arrays of one length: the shorter capacity is theirs */
        size_t cap = in->material_cap, needs_cap = in->material_cap, need = cap + 1;
        if (niffi_view_grow(s, &s->material, &cap, need, 8) != 0 ||
            niffi_view_grow(s, &in->needs, &needs_cap, need, 8) != 0)
            return NIFF_NONE;
        in->material_cap = cap < needs_cap ? cap : needs_cap;
    }
    niff_view_material sm;
    niffi_corner_needs needs;
    memset(&sm, 0, sizeof sm);
    memset(&needs, 0, sizeof needs);
    sm.mat = mat < f->mat_list.mat_num ? mat : NIFF_NONE;
    sm.alpha_mode = alpha;
    sm.double_sided = cull == 0;
    sm.cull_front = cull == 2;
    if (cull == 3)
        niffi_view_note(s, "Shape %u culls both faces: exported as culling back faces",
                        (unsigned)shape_index);
    if (sm.mat == NIFF_NONE) {
        for (int i = 0; i < 4; i++) sm.base_color[i] = 1.0f;
        sm.lit = 1;
        sm.vertex_color = 1;
        sm.texture = NIFF_NONE;
        needs.vertex_color = 1;
        needs.color_rgb = needs.color_alpha = 1;
    } else {
        material_from_mat(s, &sm, &needs, mat, two_cycle, &oom);
        if (oom) return NIFF_NONE;
    }
    s->material[s->material_num] = sm;
    in->needs[s->material_num] = needs;
    *slot = s->material_num + 1;
    return s->material_num++;
}

niffi_corner_needs niffi_view_needs(const niff_view *s, uint32_t material)
{
    return s->internal_->needs[material];
}
