/* The drawable chunks of one view mesh: per primitive (one material) a SHAP
 * tying a GEOM (the primitive's vertices as Vtx, in vertex groups packed for
 * the vertex cache), its MTRL and its TXTR / TXIM (docs/nvf.md). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "nvf/nvf_internal.h"
#include "rules/n64.h"
#include "util/alloc.h"

static uint8_t unit8(float v)
{
    float x = v * 255.0f + 0.5f;
    return x <= 0.0f ? 0 : x >= 255.0f ? 255 : (uint8_t)x;
}

static int8_t snorm8(float v)
{
    float x = roundf(v * 127.0f);
    return (int8_t)(x < -127.0f ? -127 : x > 127.0f ? 127 : x);
}

/* s16 of a coordinate in NVF units, rounded to the nearest (docs/nvf.md). */
static int to_s16(nvf_cv *c, float v, int32_t *out)
{
    float x = roundf(v * c->o.scale * c->vtx_mul);
    if (!(x >= (float)NIFFI_N64_S16_MIN && x <= (float)NIFFI_N64_S16_MAX)) {
        nvf_fail(c, NIFF_E_NVF_RANGE, NULL,
                 "coordinate %g is %g NVF units at scale %g, outside -32768..32767 (a smaller "
                 "--scale fits it)",
                 (double)v, (double)(v * c->o.scale), (double)c->o.scale);
        return -1;
    }
    *out = (int32_t)x;
    return 0;
}

/* ---- textures ------------------------------------------------------------ */

static uint32_t pow2_at_least(uint32_t v)
{
    uint32_t p = 1;
    while (p < v && p < 1024) p <<= 1;
    return p;
}

static uint32_t log2u(uint32_t v)
{
    uint32_t n = 0;
    while ((1u << n) < v) n++;
    return n;
}

static uint16_t rgba5551(const uint8_t *p)
{
    return (uint16_t)((p[0] >> 3) << 11 | (p[1] >> 3) << 6 | (p[2] >> 3) << 1 | (p[3] >= 128));
}

/* The TMEM size of an image: the powers of two at least its size, halved
 * (the larger side first) until RGBA16 fits TMEM; *reduced says whether it
 * had to be. */
static void tmem_size(const niff_view_image *im, uint32_t *w, uint32_t *h, int *reduced)
{
    *w = pow2_at_least(im->width);
    *h = pow2_at_least(im->height);
    *reduced = 0;
    while ((size_t)*w * *h * 2 > NIFFI_N64_TMEM_BYTES) {
        if (*w >= *h)
            *w /= 2;
        else
            *h /= 2;
        *reduced = 1;
    }
}

/* The TXTR (and its TXIM) of view texture `t`, or NIFF_NONE. */
static uint32_t texture(nvf_cv *c, uint32_t t)
{
    if (t == NIFF_NONE || t >= c->view->texture_num) return NIFF_NONE;
    if (c->txtr[t] != NIFF_NONE) return c->txtr[t];
    const niff_view_texture *vt = &c->view->texture[t];
    if (vt->image == NIFF_NONE) return NIFF_NONE;
    const niff_view_image *im = &c->view->image[vt->image];
    uint32_t w, h;
    int reduced;
    tmem_size(im, &w, &h, &reduced);
    if (reduced)
        nvf_note(c,
                 "Tex %u: image %ux%u reduced to %ux%u to fit TMEM's %u bytes as RGBA16 (niff "
                 "check --target n64 reports it; a smaller image keeps it sharp)",
                 (unsigned)vt->tex, (unsigned)im->width, (unsigned)im->height, (unsigned)w,
                 (unsigned)h, (unsigned)NIFFI_N64_TMEM_BYTES);
    else if (w != im->width || h != im->height)
        nvf_note(c, "Tex %u: image %ux%u resampled to %ux%u (TMEM tiles are powers of two)",
                 (unsigned)vt->tex, (unsigned)im->width, (unsigned)im->height, (unsigned)w,
                 (unsigned)h);
    const char *tname = niff_view_name(c->f, c->f->tex_list.tex[vt->tex].tex_name_index);
    char name[200];
    snprintf(name, sizeof name, "%s.TXIM", tname ? tname : "");
    uint32_t words = w * h * 2 / 8;
    uint32_t img = nvfo_begin(&c->out, "TXIM", name);
    nvfo_u32(&c->out, NVF_SEGMENT_IMAGE);
    nvfo_u16(&c->out, 0);
    nvfo_u16(&c->out, words);
    uint8_t row[2048];
    for (uint32_t y = 0; y < h; y++) {
        uint32_t sy = (uint32_t)((uint64_t)y * im->height / h);
        for (uint32_t x = 0; x < w; x++) {
            uint32_t sx = (uint32_t)((uint64_t)x * im->width / w);
            uint16_t v = rgba5551(im->rgba + ((size_t)sy * im->width + sx) * 4);
            row[2 * x] = (uint8_t)(v >> 8);
            row[2 * x + 1] = (uint8_t)v;
        }
        /* TMEM layout: odd rows have the two 32-bit halves of each 64-bit word swapped */
        if (y & 1)
            for (uint32_t b = 0; b + 8 <= 2 * w; b += 8)
                for (uint32_t k = 0; k < 4; k++) {
                    uint8_t tmp = row[b + k];
                    row[b + k] = row[b + 4 + k];
                    row[b + 4 + k] = tmp;
                }
        nvfo_raw(&c->out, row, 2 * w);
    }
    nvfo_u16(&c->out, 0); /* the second image: none */
    nvfo_u16(&c->out, 0);
    nvfo_end(&c->out);

    snprintf(name, sizeof name, "%s.TXTR", tname ? tname : "");
    uint32_t tx = nvfo_begin(&c->out, "TXTR", name);
    nvfo_u32(&c->out, img);
    nvfo_u32(&c->out, NIFF_NONE);
    nvfo_u16(&c->out, 0x8000);
    nvfo_u16(&c->out, 0x8000);
    nvfo_u8(&c->out, 0); /* mipmap */
    nvfo_u8(&c->out, 0); /* detail */
    nvfo_u8(&c->out, vt->filter == NIFF_VIEW_FILTER_NEAREST ? 0 : NVF_TEX_FILTER_BILERP);
    nvfo_u8(&c->out, 1); /* perspective correction */
    nvfo_u8(&c->out, 0); /* yuv */
    nvfo_u8(&c->out, 1); /* one tile */
    nvfo_u32(&c->out, 0);
    nvfo_u8(&c->out, NVF_TEX_FMT_RGBA16);
    nvfo_u8(&c->out, 0);
    nvfo_u16(&c->out, w * 2 / 8);
    nvfo_u32(&c->out, 0);
    nvfo_u32(&c->out, 0);
    nvfo_u32(&c->out, (w - 1) * 4);
    nvfo_u32(&c->out, (h - 1) * 4);
    uint32_t cm[2] = {vt->wrap_s, vt->wrap_t};
    for (int k = 0; k < 2; k++)
        nvfo_u8(&c->out, cm[k] == NIFF_VIEW_WRAP_CLAMP    ? NVF_TEX_CLAMP
                         : cm[k] == NIFF_VIEW_WRAP_MIRROR ? NVF_TEX_MIRROR
                                                          : 0);
    nvfo_u8(&c->out, 0);
    nvfo_u8(&c->out, 0);
    nvfo_u8(&c->out, log2u(w));
    nvfo_u8(&c->out, log2u(h));
    nvfo_end(&c->out);
    c->txtr[t] = tx;
    return tx;
}

void nvf_texture_size(nvf_cv *c, uint32_t t, uint32_t *w, uint32_t *h)
{
    int reduced;
    tmem_size(&c->view->image[c->view->texture[t].image], w, h, &reduced);
}

/* ---- materials ----------------------------------------------------------- */

/* The colour inputs a material multiplies, as NVF combiner codes. */
typedef struct cc_in {
    uint32_t n, code[3];
} cc_in;

static void cc_add(cc_in *in, uint32_t code)
{
    for (uint32_t i = 0; i < in->n; i++)
        if (in->code[i] == code) return;
    if (in->n < 3) in->code[in->n++] = code;
}

/* (A - B) * C + D as the product of the inputs (at most two in one cycle). */
static void cc_word(const cc_in *in, int alpha, uint8_t out[4])
{
    uint32_t zero = alpha ? NVF_CC_ALPHA_ZERO : NVF_CC_COLOR_ZERO;
    if (in->n == 0) {
        out[0] = out[1] = out[2] = (uint8_t)zero;
        out[3] = alpha ? NVF_CC_ONE : NVF_CC_SHADE;
    } else if (in->n == 1) {
        out[0] = out[1] = out[2] = (uint8_t)zero;
        out[3] = (uint8_t)in->code[0];
    } else {
        out[0] = (uint8_t)in->code[0];
        out[1] = (uint8_t)zero;
        out[2] = (uint8_t)in->code[1];
        out[3] = (uint8_t)zero;
    }
}

/* The LTST a lit Mat takes. */
static uint32_t light_set(nvf_cv *c, const niff_mat *mat)
{
    uint32_t n = c->f->light_list.light_num, l = NIFF_NONE;
    if ((mat->mat_shade_type & 0x3u) == 0x1u && mat->local_light_index < n)
        l = mat->local_light_index; /* LIGHT_LOCAL */
    else if (c->f->scene_list.scene_light_link_num &&
             c->f->scene_list.scene_light_link_index[0] < n)
        l = c->f->scene_list.scene_light_link_index[0];
    else if (n)
        l = 0;
    return l == NIFF_NONE ? NIFF_NONE : c->ltst[l];
}

static uint32_t material(nvf_cv *c, uint32_t vm_index)
{
    if (c->mtrl[vm_index] != NIFF_NONE) return c->mtrl[vm_index];
    const niff_view_material *vm = &c->view->material[vm_index];
    const niff_mat *mat = vm->mat == NIFF_NONE ? NULL : &c->f->mat_list.mat[vm->mat];
    const char *mname = mat ? niff_view_name(c->f, mat->mat_name_index) : "default";
    char name[200];
    snprintf(name, sizeof name, "%s.MTRL", mname ? mname : "");
    int lit = vm->lit != 0;
    uint32_t ls = lit && mat ? light_set(c, mat) : NIFF_NONE;
    if (lit && ls == NIFF_NONE) {
        nvf_note(c, "Mat %u is lit but the file has no usable light: written unlit",
                 (unsigned)vm->mat);
        lit = 0;
    }
    float prim[4], amb[4], emi[4] = {0, 0, 0, 0}, dif[4];
    for (int k = 0; k < 3; k++) prim[k] = vm->base_color[k];
    prim[3] = mat ? mat->prim_alpha : 1.0f;
    if (mat && c->f->file_header.version >= 0x02000000u) {
        float a[4] = {mat->ambient_red, mat->ambient_green, mat->ambient_blue, mat->ambient_alpha};
        float e[4] = {mat->emission_red, mat->emission_green, mat->emission_blue,
                      mat->emission_alpha};
        float d[4] = {mat->diffuse_red, mat->diffuse_green, mat->diffuse_blue, mat->diffuse_alpha};
        memcpy(amb, a, sizeof amb);
        memcpy(emi, e, sizeof emi);
        memcpy(dif, d, sizeof dif);
    } else {
        /* NIFF 1.0 Mats have no lighting colours: the primitive colour for both */
        memcpy(amb, prim, sizeof amb);
        memcpy(dif, prim, sizeof dif);
    }
    cc_in col = {0, {0}}, alp = {0, {0}};
    int textured = vm->texture != NIFF_NONE && texture(c, vm->texture) != NIFF_NONE;
    if (c->failed) return NIFF_NONE;
    if (textured) cc_add(&col, NVF_CC_TEX0);
    if (lit || vm->vertex_color) cc_add(&col, NVF_CC_SHADE);
    if (!lit && (vm->base_color[0] != 1.0f || vm->base_color[1] != 1.0f ||
                 vm->base_color[2] != 1.0f || !vm->vertex_color))
        cc_add(&col, NVF_CC_PRIM);
    if (textured) cc_add(&alp, NVF_CC_TEX0);
    cc_add(&alp, lit || vm->vertex_color ? NVF_CC_SHADE : NVF_CC_PRIM);
    if (col.n > 2) {
        nvf_note(c,
                 "Mat %u: texture x vertex colour x primitive colour needs two cycles; the "
                 "primitive colour is left out",
                 (unsigned)vm->mat);
        col.n = 2;
    }
    uint32_t m = nvfo_begin(&c->out, "MTRL", name);
    nvfo_u32(&c->out, ls);
    for (int k = 0; k < 4; k++) nvfo_f32(&c->out, amb[k] * 255.0f);
    for (int k = 0; k < 4; k++) nvfo_f32(&c->out, emi[k] * 255.0f);
    for (int k = 0; k < 4; k++) nvfo_f32(&c->out, dif[k] * 255.0f);
    for (int k = 0; k < 4; k++) nvfo_f32(&c->out, prim[k] * 255.0f);
    nvfo_u8(&c->out, (uint32_t)lit);
    nvfo_u8(&c->out, vm->flat ? 0 : 1);
    nvfo_u8(&c->out, 0); /* effect */
    nvfo_u8(&c->out, 0); /* env colour mode */
    uint8_t cw[4], aw[4];
    cc_word(&col, 0, cw);
    cc_word(&alp, 1, aw);
    for (int rep = 0; rep < 4; rep++) { /* both cycles, normal and fog block alike */
        nvfo_raw(&c->out, cw, 4);
        nvfo_raw(&c->out, aw, 4);
    }
    nvfo_end(&c->out);
    c->mtrl[vm_index] = m;
    return m;
}

/* ---- geometry ------------------------------------------------------------ */

int nvf_vtx14(nvf_cv *c, const niff_view_mesh *m, const niff_view_material *vm, uint32_t i,
              const float *pos, const float *nrm, uint32_t tw, uint32_t th, nvf_vtx *v)
{
    if (to_s16(c, pos[0], &v->x) || to_s16(c, pos[1], &v->y) || to_s16(c, pos[2], &v->z)) return -1;
    float alpha = m->color ? m->color[4 * (size_t)i + 3] : 1.0f;
    if (vm->lit) {
        float n[3] = {0, 0, 1};
        if (nrm) memcpy(n, nrm, sizeof n);
        float len = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (len > 1e-12f)
            for (int k = 0; k < 3; k++) n[k] /= len;
        for (int k = 0; k < 3; k++) v->cn[k] = (uint8_t)snorm8(n[k]);
    } else {
        for (int k = 0; k < 3; k++) v->cn[k] = m->color ? unit8(m->color[4 * (size_t)i + k]) : 255;
    }
    v->cn[3] = unit8(alpha);
    nvf_vtx_st(m, i, tw, th, &v->s, &v->t);
    return 0;
}

void nvf_vtx_st(const niff_view_mesh *m, uint32_t i, uint32_t tw, uint32_t th, int32_t *os,
                int32_t *ot)
{
    *os = *ot = 0;
    if (tw && m->st) {
        /* texel centres: s 0 -> 0.5, s 1 -> w - 0.5; S10.5 at the tile's 0x8000 scale (x2) */
        float s = m->st[2 * (size_t)i], t = 1.0f - m->st[2 * (size_t)i + 1];
        float fs = (s * (float)(tw - 1) + 0.5f) * 64.0f, ft = (t * (float)(th - 1) + 0.5f) * 64.0f;
        fs = fs < -32768.0f ? -32768.0f : fs > 32767.0f ? 32767.0f : fs;
        ft = ft < -32768.0f ? -32768.0f : ft > 32767.0f ? 32767.0f : ft;
        *os = (int32_t)roundf(fs);
        *ot = (int32_t)roundf(ft);
    }
}

static int make_vtx(nvf_cv *c, const niff_view_mesh *m, const niff_view_material *vm, uint32_t i,
                    uint32_t tw, uint32_t th, nvf_vtx *v)
{
    return nvf_vtx14(c, m, vm, i, &m->position[3 * (size_t)i],
                     m->normal ? &m->normal[3 * (size_t)i] : NULL, tw, th, v);
}

void nvf_put_vtx(nvf_cv *c, const nvf_vtx *v)
{
    nvfo_s16(&c->out, v->x);
    nvfo_s16(&c->out, v->y);
    nvfo_s16(&c->out, v->z);
    nvfo_raw(&c->out, v->cn, 4);
    nvfo_s16(&c->out, v->s);
    nvfo_s16(&c->out, v->t);
}

/* GEOM of primitive `pi` of mesh `m`: the triangles in order, cut into the
 * batches of the N64 vertex-buffer rule (rules/n64.h); each batch's vertices
 * are loaded in pieces of at most vtx_load, and the last piece's group draws
 * the batch. */
static uint32_t geometry(nvf_cv *c, const niff_view_mesh *m, uint32_t pi, const char *name)
{
    const niff_view_primitive *pr = &m->prim[pi];
    const niff_view_material *vm = &c->view->material[pr->material];
    uint32_t tw = 0, th = 0;
    if (vm->texture != NIFF_NONE && c->txtr[vm->texture] != NIFF_NONE)
        nvf_texture_size(c, vm->texture, &tw, &th);
    uint32_t load = c->o.vtx_load;
    size_t tn = pr->tri_num;
    uint32_t *slot = niffi_calloc(c->al, m->vtx_num ? m->vtx_num : 1, sizeof *slot);
    uint32_t *order = niffi_calloc(c->al, tn * 3 + 1, sizeof *order);
    niffi_n64_batch *batch = niffi_calloc(c->al, tn + 1, sizeof *batch);
    uint8_t *tri_slot = niffi_calloc(c->al, tn * 3 + 1, 1);
    uint32_t result = NIFF_NONE, vtxi = NIFF_NONE;
    niffi_n64_loads loads;
    if (!slot || !order || !batch || !tri_slot) {
        nvf_fail(c, NIFF_E_OUT_OF_MEMORY, NULL, "out of memory");
        goto done;
    }
    if (niffi_n64_batches(pr->index, tn, c->o.vtx_cache, batch, order, &loads)) {
        nvf_fail(c, NIFF_E_INVALID_ARGUMENT, NULL, "vertex cache %u", (unsigned)c->o.vtx_cache);
        goto done;
    }
    uint32_t vn = (uint32_t)loads.vertices;
    if (loads.vertices > 0xffffu) {
        nvf_fail(c, NIFF_E_NVF_LIMIT, NULL, "a GEOM of %u vertices: vertex groups address 65535",
                 (unsigned)loads.vertices);
        goto done;
    }
    /* each corner's cache slot: its vertex's place in its batch's load */
    for (uint32_t b = 0, first = 0; b < loads.batches; first += batch[b++].vtx_num) {
        for (uint32_t k = 0; k < batch[b].vtx_num; k++) slot[order[first + k]] = k;
        for (uint32_t t = batch[b].first_tri; t < batch[b].first_tri + batch[b].tri_num; t++)
            for (int k = 0; k < 3; k++)
                tri_slot[3 * (size_t)t + (size_t)k] =
                    (uint8_t)slot[pr->index[3 * (size_t)t + (size_t)k]];
    }
    if (m->key_num) {
        /* shape-animated: VTXI (a table per key, linear between, as the
         * view blends them) under an AGEO whose time is FLOT " time" */
        char vname[220];
        snprintf(vname, sizeof vname, "%s", name);
        char *dot = strrchr(vname, '.');
        if (dot) snprintf(dot, sizeof vname - (size_t)(dot - vname), ".VTXI");
        vtxi = nvfo_begin(&c->out, "VTXI", vname);
        nvfo_u32(&c->out, NVF_SEGMENT_VTX);
        int normals = m->key[0].normal != NULL && vm->lit;
        for (int table = 0; table < 3; table++) {
            uint32_t num = table == 0 || (table == 1 && normals) ? m->key_num : 1;
            nvfo_u16(&c->out, num > 1 ? NVF_VTXI_LINEAR : NVF_VTXI_CONSTANT);
            nvfo_u16(&c->out, num);
            nvfo_u16(&c->out, vn);
            for (uint32_t k = 0; k < num; k++) {
                const niff_view_shape_key *key = &m->key[k];
                nvfo_f32(&c->out, key->frame * c->res->time_per_frame);
                for (uint32_t i = 0; i < vn; i++) {
                    nvf_vtx v;
                    uint32_t vi = order[i];
                    const float *nrm = key->normal ? &key->normal[3 * (size_t)vi]
                                       : m->normal ? &m->normal[3 * (size_t)vi]
                                                   : NULL;
                    if (nvf_vtx14(c, m, vm, vi, &key->position[3 * (size_t)vi], nrm, tw, th, &v))
                        goto done;
                    if (table == 0) {
                        nvfo_s16(&c->out, v.x);
                        nvfo_s16(&c->out, v.y);
                        nvfo_s16(&c->out, v.z);
                    } else if (table == 1) {
                        nvfo_raw(&c->out, v.cn, 4);
                    } else {
                        nvfo_s16(&c->out, v.s);
                        nvfo_s16(&c->out, v.t);
                    }
                }
            }
        }
        nvfo_u16(&c->out, vn);
        for (uint32_t i = 0; i < vn; i++)
            for (int k = 0; k < 3; k++) nvfo_u16(&c->out, i);
    } else {
        result = nvfo_begin(&c->out, "GEOM", name);
        nvfo_u32(&c->out, NVF_SEGMENT_VTX);
        nvfo_u32(&c->out, vn);
        for (uint32_t i = 0; i < vn; i++) {
            nvf_vtx v;
            if (make_vtx(c, m, vm, order[i], tw, th, &v)) goto done;
            nvf_put_vtx(c, &v);
        }
    }
    uint32_t groups = 0;
    for (uint32_t b = 0; b < loads.batches; b++)
        groups += niffi_n64_vtx_commands(batch[b].vtx_num, load);
    nvfo_u32(&c->out, groups);
    for (uint32_t b = 0, first = 0; b < loads.batches; first += batch[b++].vtx_num) {
        uint32_t count = batch[b].vtx_num;
        for (uint32_t done_n = 0; done_n < count; done_n += load) {
            uint32_t piece = count - done_n < load ? count - done_n : load;
            int last = done_n + piece == count;
            nvfo_u16(&c->out, first + done_n);
            nvfo_u8(&c->out, done_n);
            nvfo_u8(&c->out, piece);
            for (int k = 0; k < 4; k++) nvfo_u8(&c->out, 0); /* no modifications */
            nvfo_u8(&c->out, 0);                             /* no prim colour */
            nvfo_u32(&c->out, last ? batch[b].tri_num : 0);
            if (last)
                nvfo_raw(&c->out, tri_slot + 3 * (size_t)batch[b].first_tri,
                         3 * (size_t)batch[b].tri_num);
        }
    }
    nvfo_end(&c->out);
    if (vtxi != NIFF_NONE) {
        char aname[220];
        snprintf(aname, sizeof aname, "%s", name);
        char *dot = strrchr(aname, '.');
        if (dot) snprintf(dot, sizeof aname - (size_t)(dot - aname), ".AGEO");
        result = nvfo_begin(&c->out, "AGEO", aname);
        nvfo_u32(&c->out, vtxi);
        nvfo_f32(&c->out, 0.0f);
        nvfo_end(&c->out);
        nvfo_ref_add(&c->out, 0, 1, result, 0, 0, c->flot_time, 0, 0);
    }
done:
    niffi_free(c->al, slot);
    niffi_free(c->al, order);
    niffi_free(c->al, batch);
    niffi_free(c->al, tri_slot);
    return c->failed ? NIFF_NONE : result;
}

static void shap(nvf_cv *c, const char *name, const niff_view_material *vm, uint32_t geom,
                 uint32_t mtrl, uint32_t txtr)
{
    uint32_t flags = NVF_SHAP_ZBUFFER;
    if (!vm->double_sided) flags |= vm->cull_front ? NVF_SHAP_CULL_FRONT : NVF_SHAP_CULL_BACK;
    if (vm->vertex_color && !vm->lit) flags |= NVF_SHAP_VTX_COLOR;
    int xlu = vm->alpha_mode == NIFF_VIEW_ALPHA_BLEND;
    nvfo_begin(&c->out, "SHAP", name);
    nvfo_u8(&c->out, NVF_SHAP_GROUP);
    nvfo_u8(&c->out, flags);
    nvfo_u16(&c->out, 0);
    for (int k = 0; k < 2; k++) {
        nvfo_u32(&c->out, 0);
        nvfo_u8(&c->out, vm->alpha_mode == NIFF_VIEW_ALPHA_MASK ? 1 : 0);
        nvfo_u8(&c->out, 0);
    }
    nvfo_u8(&c->out, 1);
    nvfo_u8(&c->out, 1);
    static const uint8_t opa[4] = {0, 0, 1, 1}, xl[4] = {0, 0, 1, 0};
    for (int k = 0; k < 2; k++) {
        nvfo_raw(&c->out, xlu ? xl : opa, 4);
        nvfo_raw(&c->out, xlu ? xl : opa, 4);
        nvfo_u16(&c->out, xlu ? NVF_RM_XLU_SURF : NVF_RM_OPA_SURF);
    }
    nvfo_u32(&c->out, geom);
    nvfo_u32(&c->out, mtrl);
    nvfo_u32(&c->out, txtr);
    nvfo_end(&c->out);
}

/* A TriGroup whose node scales it up (bathroom's water, 12 times) would
 * show its s16 rounding as many times larger: its GEOM stores the
 * coordinates times a power of two K no smaller than the node's largest
 * scale over the frames (as far as s16 allows), under a SCAL of 1 / K. */
static float precision(nvf_cv *c, const niff_view_mesh *m)
{
    float most = c->max_scale[m->obj], k = 1.0f, extent = 0.0f;
    if (m->geometry_kind != NIFF_TAG_TRI_GROUP || (!(most > 1.0001f) && !m->key_num)) return 1.0f;
    /* a shape-animated one (VTXI) as finely as s16 allows over all its keys:
     * the runtime blends its tables in whole s16 units (tested with nvfrun:
     * tables one unit apart hold between keys) */
    while ((k < most || m->key_num) && k < 1024.0f) k *= 2.0f;
    for (size_t i = 0; i < 3 * (size_t)m->vtx_num; i++)
        if (fabsf(m->position[i]) > extent) extent = fabsf(m->position[i]);
    for (uint32_t q = 0; q < m->key_num; q++)
        for (size_t i = 0; i < 3 * (size_t)m->vtx_num; i++)
            if (fabsf(m->key[q].position[i]) > extent) extent = fabsf(m->key[q].position[i]);
    while (k > 1.0f && extent * c->o.scale * k > (float)NIFFI_N64_S16_MAX) k /= 2.0f;
    return k;
}

void nvf_mesh_shapes(nvf_cv *c, const niff_view_mesh *m, nvfo_u32s *kids)
{
    const char *oname = niff_node_name(c->f, m->obj);
    const char *sname = niff_view_name(c->f, m->name_index);
    char gname[200], sh[200];
    const char *base = sname && *sname ? sname : oname;
    snprintf(gname, sizeof gname, "%s.GEOM", base);
    snprintf(sh, sizeof sh, "%s.SHAP", oname);
    nvfo_u32s mine = {NULL, 0, 0};
    c->vtx_mul = precision(c, m);
    for (uint32_t p = 0; p < m->prim_num && !c->failed; p++) {
        if (m->prim[p].tri_num == 0) continue;
        uint32_t vmi = m->prim[p].material;
        uint32_t mt = material(c, vmi);
        if (c->failed) break;
        const niff_view_material *vm = &c->view->material[vmi];
        uint32_t tx = vm->texture == NIFF_NONE ? NIFF_NONE : c->txtr[vm->texture];
        uint32_t g = m->geometry_kind == NIFF_TAG_TRI_GROUP ? geometry(c, m, p, gname)
                                                            : nvf_envelope(c, m, p, base);
        if (c->failed) break;
        uint32_t s = c->out.node_num;
        shap(c, sh, vm, g, mt, tx);
        nvfo_u32s_push(&c->out, &mine, s);
    }
    if (!c->failed && c->vtx_mul != 1.0f) {
        char name[220];
        float inv[3] = {1.0f / c->vtx_mul, 1.0f / c->vtx_mul, 1.0f / c->vtx_mul};
        snprintf(name, sizeof name, "%s.SCAL", base);
        uint32_t n = nvfo_begin(&c->out, "SCAL", name);
        nvfo_f32s(&c->out, inv, 3);
        nvfo_nodes(&c->out, mine.v, mine.n);
        nvfo_end(&c->out);
        nvfo_u32s_push(&c->out, kids, n);
    } else {
        for (uint32_t i = 0; i < mine.n && !c->failed; i++)
            nvfo_u32s_push(&c->out, kids, mine.v[i]);
    }
    c->vtx_mul = 1.0f;
    nvfo_u32s_free(&c->out, &mine);
}
