/* Wavefront OBJ + MTL + PNG of a posed scene view (include/niff/wavefront.h). */
#include <stdio.h>
#include <string.h>

#include "convert/bytes.h"
#include "convert/png.h"
#include "niff/wavefront.h"
#include "util/alloc.h"
#include "util/error.h"
#include "util/grow.h"

typedef struct obj_ctx {
    const niff_view *view;
    niff_wavefront_opts opts;
    const niff_allocator *alloc;
    niffi_bytes obj, mtl;
    char **mat_name;     /* per view material */
    uint8_t *mat_used;   /* per view material */
    uint8_t *image_used; /* per view image: PNG written (1) or failed (2) */
    unsigned long v_base, vt_base, vn_base;
    niff_wavefront *result;
    size_t file_cap; /* result->file has room for */
} obj_ctx;

/* " %.6f", never " -0.000000". */
static void num(niffi_bytes *b, float v)
{
    char buf[64];
    snprintf(buf, sizeof buf, "%.6f", (double)v);
    if (strcmp(buf, "-0.000000") == 0) snprintf(buf, sizeof buf, "0.000000");
    niffi_bytes_byte(b, ' ');
    niffi_bytes_str(b, buf);
}

/* A name fit for an OBJ/MTL statement: printable, no spaces. */
static void put_name(niffi_bytes *b, const char *s)
{
    for (; *s; s++) niffi_bytes_byte(b, (uint8_t)(*s > ' ' && *s < 0x7f ? *s : '_'));
}

static const char *mesh_name(const niff_view *v, const niff_view_mesh *m, char *buf, size_t n)
{
    const niff_file *f = v->file;
    uint32_t name_index = NIFF_NONE;
    if (m->geometry_kind == NIFF_TAG_TRI_GROUP && m->geometry_index < f->tri_list.tri_group_num)
        name_index = f->tri_list.tri_group[m->geometry_index].tri_group_name_index;
    else if (m->geometry_kind == NIFF_TAG_ENVELOPE)
        name_index = f->envelope_list.envelope[m->geometry_index].envelope_name_index;
    else if (m->geometry_kind == NIFF_TAG_CLUSTER_SHAPE)
        name_index = f->cluster_list.cluster_shape[m->geometry_index].cluster_shape_name_index;
    const char *s = niff_view_name(f, name_index);
    if (!s || !s[0]) s = niff_view_name(f, f->obj_list.obj[m->obj].obj_name_index);
    if (s && s[0]) return s;
    snprintf(buf, n, "shape_%u", (unsigned)m->shape);
    return buf;
}

/* Numbers the (part, index) keys the mesh's vertices use, in part order:
 * number[off[part] + index] = 0-based OBJ number, or NIFF_NONE. Returns the
 * count, or NIFF_NONE when out of memory. which: 0 vertex, 1 ST, 2 normal. */
static uint32_t number_keys(obj_ctx *c, const niff_view_mesh *m, int which, uint32_t **number_out,
                            size_t **off_out, uint32_t **first_out)
{
    size_t *off = niffi_calloc(c->alloc, (size_t)m->part_num + 1, sizeof *off);
    uint32_t *top = niffi_calloc(c->alloc, (size_t)m->part_num + 1, sizeof *top);
    uint32_t *number = NULL, *first = NULL, count = 0;
    if (!off || !top) goto fail;
    for (uint32_t v = 0; v < m->vtx_num; v++) {
        uint32_t k = which == 0 ? m->vtx_index[v] : which == 1 ? m->vtx_st[v] : m->vtx_nv[v];
        if (k != NIFF_NONE && k + 1 > top[m->vtx_part[v]]) top[m->vtx_part[v]] = k + 1;
    }
    for (uint32_t p = 0; p < m->part_num; p++) off[p + 1] = off[p] + top[p];
    number = niffi_malloc(c->alloc, (off[m->part_num] + 1) * sizeof *number);
    first = niffi_malloc(c->alloc, (off[m->part_num] + 1) * sizeof *first);
    if (!number || !first) goto fail;
    memset(first, 0xff, (off[m->part_num] + 1) * sizeof *first);
    for (uint32_t v = 0; v < m->vtx_num; v++) {
        uint32_t k = which == 0 ? m->vtx_index[v] : which == 1 ? m->vtx_st[v] : m->vtx_nv[v];
        size_t slot = off[m->vtx_part[v]] + k;
        if (k != NIFF_NONE && first[slot] == NIFF_NONE) first[slot] = v;
    }
    for (size_t i = 0; i < off[m->part_num]; i++)
        number[i] = first[i] == NIFF_NONE ? NIFF_NONE : count++;
    niffi_free(c->alloc, top);
    *number_out = number;
    *off_out = off;
    *first_out = first;
    return count;
fail:
    niffi_free(c->alloc, off);
    niffi_free(c->alloc, top);
    niffi_free(c->alloc, number);
    niffi_free(c->alloc, first);
    return NIFF_NONE;
}

static int write_mesh(obj_ctx *c, const niff_view_mesh *m)
{
    niffi_bytes *o = &c->obj;
    uint32_t *vnum = NULL, *vfirst = NULL, *tnum = NULL, *tfirst = NULL, *nnum = NULL,
             *nfirst = NULL;
    size_t *voff = NULL, *toff = NULL, *noff = NULL;
    uint32_t *extra = NULL; /* OBJ normal of a vertex with no vertex normal */
    uint32_t vn = 0, tn = 0, nn = 0, extra_n = 0;
    int colors = 0, rc = -1;
    char buf[32];

    vn = number_keys(c, m, 0, &vnum, &voff, &vfirst);
    tn = number_keys(c, m, 1, &tnum, &toff, &tfirst);
    nn = m->posed_normal ? number_keys(c, m, 2, &nnum, &noff, &nfirst) : 0;
    extra = niffi_malloc(c->alloc, ((size_t)m->vtx_num + 1) * sizeof *extra);
    if (vn == NIFF_NONE || tn == NIFF_NONE || nn == NIFF_NONE || !extra) goto done;
    for (uint32_t p = 0; p < m->prim_num; p++)
        colors |= m->color && c->view->material[m->prim[p].material].vertex_color;

    niffi_bytes_str(o, "o ");
    put_name(o, mesh_name(c->view, m, buf, sizeof buf));
    niffi_bytes_byte(o, '\n');
    for (size_t i = 0; i < voff[m->part_num]; i++) {
        uint32_t v = vfirst[i];
        if (v == NIFF_NONE) continue;
        niffi_bytes_byte(o, 'v');
        for (int k = 0; k < 3; k++) num(o, m->posed_position[3 * (size_t)v + k]);
        for (int k = 0; colors && k < 3; k++) num(o, m->color[4 * (size_t)v + k]);
        niffi_bytes_byte(o, '\n');
    }
    for (size_t i = 0; i < toff[m->part_num]; i++) {
        uint32_t v = tfirst[i];
        if (v == NIFF_NONE) continue;
        niffi_bytes_str(o, "vt");
        num(o, m->st[2 * (size_t)v]);
        num(o, m->st[2 * (size_t)v + 1]);
        niffi_bytes_byte(o, '\n');
    }
    if (m->posed_normal) {
        for (size_t i = 0; i < noff[m->part_num]; i++) {
            uint32_t v = nfirst[i];
            if (v == NIFF_NONE) continue;
            niffi_bytes_str(o, "vn");
            for (int k = 0; k < 3; k++) num(o, m->posed_normal[3 * (size_t)v + k]);
            niffi_bytes_byte(o, '\n');
        }
        for (uint32_t v = 0; v < m->vtx_num; v++) { /* triangle and face normals */
            extra[v] = NIFF_NONE;
            if (m->vtx_nv[v] != NIFF_NONE) continue;
            extra[v] = nn + extra_n++;
            niffi_bytes_str(o, "vn");
            for (int k = 0; k < 3; k++) num(o, m->posed_normal[3 * (size_t)v + k]);
            niffi_bytes_byte(o, '\n');
        }
    }
    for (uint32_t p = 0; p < m->prim_num; p++) {
        const niff_view_primitive *pr = &m->prim[p];
        if (!(c->opts.flags & NIFF_WAVEFRONT_NO_MATERIALS)) {
            niffi_bytes_str(o, "usemtl ");
            niffi_bytes_str(o, c->mat_name[pr->material]);
            niffi_bytes_byte(o, '\n');
            c->mat_used[pr->material] = 1;
        }
        for (uint32_t t = 0; t < pr->tri_num; t++) {
            unsigned long iv[3], it[3], in[3];
            int all_t = 1, all_n = m->posed_normal != NULL;
            for (int k = 0; k < 3; k++) {
                uint32_t v = pr->index[3 * (size_t)t + k], part = m->vtx_part[v];
                iv[k] = c->v_base + vnum[voff[part] + m->vtx_index[v]];
                all_t &= m->vtx_st[v] != NIFF_NONE;
                if (all_t) it[k] = c->vt_base + tnum[toff[part] + m->vtx_st[v]];
                if (all_n)
                    in[k] =
                        c->vn_base +
                        (m->vtx_nv[v] != NIFF_NONE ? nnum[noff[part] + m->vtx_nv[v]] : extra[v]);
            }
            niffi_bytes_byte(o, 'f');
            for (int k = 0; k < 3; k++) {
                if (all_t && all_n)
                    niffi_bytes_printf(o, " %lu/%lu/%lu", iv[k], it[k], in[k]);
                else if (all_n)
                    niffi_bytes_printf(o, " %lu//%lu", iv[k], in[k]);
                else if (all_t)
                    niffi_bytes_printf(o, " %lu/%lu", iv[k], it[k]);
                else
                    niffi_bytes_printf(o, " %lu", iv[k]);
            }
            niffi_bytes_byte(o, '\n');
            c->result->face_num++;
        }
    }
    c->v_base += vn;
    c->vt_base += tn;
    c->vn_base += nn + extra_n;
    c->result->mesh_num++;
    rc = niffi_bytes_ok(o) ? 0 : -1;
done:
    niffi_free(c->alloc, vnum);
    niffi_free(c->alloc, vfirst);
    niffi_free(c->alloc, voff);
    niffi_free(c->alloc, tnum);
    niffi_free(c->alloc, tfirst);
    niffi_free(c->alloc, toff);
    niffi_free(c->alloc, nnum);
    niffi_free(c->alloc, nfirst);
    niffi_free(c->alloc, noff);
    niffi_free(c->alloc, extra);
    return rc;
}

/* ------------------------------------------------------------ materials */

static char *dup_name(obj_ctx *c, const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = niffi_malloc(c->alloc, n);
    if (d) memcpy(d, s, n);
    return d;
}

/* A distinct MTL name per view material: the Mat's name, with _2, _3 ...
 * when two variants (render modes, culling) of one Mat are used. */
static int name_materials(obj_ctx *c)
{
    const niff_view *v = c->view;
    for (uint32_t i = 0; i < v->material_num; i++) {
        const niff_view_material *m = &v->material[i];
        char base[160], name[176];
        const char *s = m->mat != NIFF_NONE
                            ? niff_view_name(v->file, v->file->mat_list.mat[m->mat].mat_name_index)
                            : "default";
        if (!s || !s[0]) {
            snprintf(base, sizeof base, "mat_%u", (unsigned)m->mat);
        } else {
            size_t k = 0;
            for (; s[k] && k + 1 < sizeof base; k++)
                base[k] = s[k] > ' ' && s[k] < 0x7f ? s[k] : '_';
            base[k] = '\0';
        }
        snprintf(name, sizeof name, "%s", base);
        for (unsigned dup = 2;; dup++) {
            int taken = 0;
            for (uint32_t j = 0; j < i && !taken; j++) taken = strcmp(c->mat_name[j], name) == 0;
            if (!taken) break;
            snprintf(name, sizeof name, "%s_%u", base, dup);
        }
        c->mat_name[i] = dup_name(c, name);
        if (!c->mat_name[i]) return -1;
    }
    return 0;
}

static int add_file(obj_ctx *c, const char *name, niffi_bytes *b)
{
    niff_wavefront *r = c->result;
    if (niffi_grow(c->alloc, &r->file, &c->file_cap, (size_t)r->file_num + 1, 4, 0) != NIFF_E_OK)
        return -1;
    niff_wavefront_file *f = &r->file[r->file_num];
    f->name = dup_name(c, name);
    f->data = niffi_bytes_take(b, &f->size);
    if (!f->name || !f->data) {
        niffi_free(c->alloc, f->name);
        niffi_free(c->alloc, f->data);
        return -1;
    }
    r->file_num++;
    return 0;
}

static int write_mtl(obj_ctx *c)
{
    const niff_view *v = c->view;
    niffi_bytes *b = &c->mtl;
    const char *prefix = c->opts.image_prefix ? c->opts.image_prefix : "texture_";
    niffi_bytes_str(b, "# materials of the OBJ beside this file (niff)\n");
    for (uint32_t i = 0; i < v->material_num; i++) {
        const niff_view_material *m = &v->material[i];
        if (!c->mat_used[i]) continue;
        niffi_bytes_printf(b, "\nnewmtl %s\n", c->mat_name[i]);
        niffi_bytes_str(b, "Kd");
        for (int k = 0; k < 3; k++) num(b, m->base_color[k]);
        niffi_bytes_str(b, "\nKs 0.000000 0.000000 0.000000\n");
        if (m->alpha_mode != NIFF_VIEW_ALPHA_OPAQUE) {
            niffi_bytes_str(b, "d");
            num(b, m->base_color[3]);
            niffi_bytes_byte(b, '\n');
        }
        niffi_bytes_printf(b, "illum %d\n", m->lit ? 1 : 0); /* 0: colour only, unlit */
        uint32_t img = m->texture != NIFF_NONE ? v->texture[m->texture].image : NIFF_NONE;
        if (img == NIFF_NONE || (c->opts.flags & NIFF_WAVEFRONT_NO_IMAGES)) continue;
        if (!c->image_used[img]) {
            niffi_bytes png = {0};
            png.alloc = c->alloc;
            const niff_view_image *im = &v->image[img];
            char name[512];
            snprintf(name, sizeof name, "%s%u.png", prefix, (unsigned)img);
            int rc = niffi_png_encode(im->rgba, im->width, im->height, &png);
            if (rc == 0) {
                if (add_file(c, name, &png) != 0) {
                    niffi_bytes_free(&png);
                    return -1;
                }
                c->image_used[img] = 1;
            } else if (rc == NIFFI_PNG_NO_MEMORY) {
                niffi_bytes_free(&png);
                return -1;
            } else {
                niffi_bytes_free(&png);
                c->image_used[img] = 2;
                c->result->image_fail++;
            }
        }
        if (c->image_used[img] == 1)
            niffi_bytes_printf(b, "map_Kd %s%u.png\n", prefix, (unsigned)img);
    }
    return niffi_bytes_ok(b) ? 0 : -1;
}

/* ------------------------------------------------------------ entry */

void niff_wavefront_free(niff_wavefront *r)
{
    if (!r) return;
    niff_allocator a = r->allocator_;
    for (uint32_t i = 0; i < r->file_num; i++) {
        niffi_free(&a, r->file[i].name);
        niffi_free(&a, r->file[i].data);
    }
    niffi_free(&a, r->file);
    niffi_free(&a, r);
}

niff_wavefront *niff_wavefront_export(const niff_view *view, const niff_wavefront_opts *opts,
                                      niff_error *err)
{
    obj_ctx c;
    int rc = -1;
    memset(&c, 0, sizeof c);
    niffi_error_clear(err);
    if (!view) {
        niffi_error_set(err, NIFF_E_INVALID_ARGUMENT, 0, 0, "", "no view");
        return NULL;
    }
    if (opts) c.opts = *opts;
    /* the call's allocations count against max_alloc; the result keeps the
     * caller's allocator */
    niffi_limit limit;
    niff_allocator limited = niffi_limit_begin(&limit, &c.opts.allocator, c.opts.max_alloc);
    c.alloc = &limited;
    c.view = view;
    c.obj.alloc = c.mtl.alloc = c.alloc;
    c.result = niffi_calloc(c.alloc, 1, sizeof *c.result);
    c.mat_name = niffi_calloc(c.alloc, (size_t)view->material_num + 1, sizeof *c.mat_name);
    c.mat_used = niffi_calloc(c.alloc, (size_t)view->material_num + 1, 1);
    c.image_used = niffi_calloc(c.alloc, (size_t)view->image_num + 1, 1);
    if (c.result) c.result->allocator_ = limit.inner;
    if (!c.result || !c.mat_name || !c.mat_used || !c.image_used || name_materials(&c) != 0)
        goto done;
    c.v_base = c.vt_base = c.vn_base = 1;

    /* the caller's comment, then mtllib */
    for (const char *p = c.opts.comment; p && *p;) {
        const char *end = strchr(p, '\n');
        size_t n = end ? (size_t)(end - p) : strlen(p);
        niffi_bytes_str(&c.obj, "# ");
        niffi_bytes_put(&c.obj, p, n);
        niffi_bytes_byte(&c.obj, '\n');
        p += n + (end ? 1 : 0);
    }
    if (!(c.opts.flags & NIFF_WAVEFRONT_NO_MATERIALS))
        niffi_bytes_printf(&c.obj, "mtllib %s\n", c.opts.mtl_name ? c.opts.mtl_name : "scene.mtl");
    for (uint32_t i = 0; i < view->mesh_num; i++) {
        const niff_view_mesh *m = &view->mesh[i];
        if ((c.opts.flags & NIFF_WAVEFRONT_ONE_ENVELOPE) &&
            (m->geometry_kind != NIFF_TAG_ENVELOPE || m->geometry_index != c.opts.envelope))
            continue;
        if (write_mesh(&c, m) != 0) goto done;
    }
    if (add_file(&c, "", &c.obj) != 0) goto done;
    if (!(c.opts.flags & NIFF_WAVEFRONT_NO_MATERIALS)) {
        /* the MTL goes second: reserve its slot, then the PNGs it names follow */
        niffi_bytes placeholder = {0};
        placeholder.alloc = c.alloc;
        niffi_bytes_byte(&placeholder, 0);
        if (add_file(&c, c.opts.mtl_name ? c.opts.mtl_name : "scene.mtl", &placeholder) != 0) {
            niffi_bytes_free(&placeholder);
            goto done;
        }
        if (write_mtl(&c) != 0) goto done;
        niff_wavefront_file *mf = &c.result->file[1];
        niffi_free(c.alloc, mf->data);
        mf->data = niffi_bytes_take(&c.mtl, &mf->size);
        if (!mf->data) goto done;
    }
    rc = 0;
done:
    niffi_bytes_free(&c.obj);
    niffi_bytes_free(&c.mtl);
    for (uint32_t i = 0; c.mat_name && i < view->material_num; i++)
        niffi_free(c.alloc, c.mat_name[i]);
    niffi_free(c.alloc, c.mat_name);
    niffi_free(c.alloc, c.mat_used);
    niffi_free(c.alloc, c.image_used);
    if (rc != 0) {
        niff_wavefront_free(c.result);
        if (niffi_limit_over(&limit))
            niffi_error_set(err, NIFF_E_LIMIT_ALLOC, 0, 0, "",
                            "the OBJ would request more than max_alloc bytes");
        else
            niffi_error_set(err, NIFF_E_OUT_OF_MEMORY, 0, 0, "", "out of memory writing the OBJ");
        return NULL;
    }
    return c.result;
}
