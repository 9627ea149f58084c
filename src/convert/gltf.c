/* glTF 2.0 export (include/niff/gltf.h): the entry point, the buffer and its
 * accessors, materials, textures, samplers and images, and the packaging as
 * GLB or as .gltf with a data URI. The document's arrays are written into
 * buffers of their own while the scene is walked and joined at the end. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "convert/gltf_internal.h"
#include "convert/png.h"
#include "eval/mat.h"
#include "util/error.h"
#include "util/vec3.h"

#ifndef NIFF_VERSION_STRING
#define NIFF_VERSION_STRING "unknown"
#endif

int niff_gltf_has_png(void)
{
    return niffi_png_available();
}

void gltf_note(gltf_ctx *c, const char *fmt, ...)
{
    niff_gltf_report *r = &c->result->report;
    va_list ap;
    r->note_count++;
    if (r->note_num >= NIFF_GLTF_NOTE_MAX) return;
    va_start(ap, fmt);
    vsnprintf(r->note[r->note_num], sizeof r->note[0], fmt, ap);
    va_end(ap);
    r->note_num++;
}

/* ------------------------------------------------------------ matrices */

void gltf_normal(const niff_mat34 *m, const float n[3], float out[3])
{
    niff_mat34 nm;
    niffi_mat34_normal(&nm, m);
    niffi_mat34_dir(&nm, n, out);
    niffi_unit3f(out, 0.0f);
}

void gltf_quat_from_basis(const float x[3], const float y[3], const float z[3], float q[4])
{
    /* columns x, y, z of a rotation matrix R (R[r][c] = column c, row r) */
    double m00 = x[0], m10 = x[1], m20 = x[2], m01 = y[0], m11 = y[1], m21 = y[2];
    double m02 = z[0], m12 = z[1], m22 = z[2], tr = m00 + m11 + m22, qx, qy, qz, qw, s;
    if (tr > 0) {
        s = sqrt(tr + 1.0) * 2;
        qw = 0.25 * s;
        qx = (m21 - m12) / s;
        qy = (m02 - m20) / s;
        qz = (m10 - m01) / s;
    } else if (m00 > m11 && m00 > m22) {
        s = sqrt(1.0 + m00 - m11 - m22) * 2;
        qw = (m21 - m12) / s;
        qx = 0.25 * s;
        qy = (m01 + m10) / s;
        qz = (m02 + m20) / s;
    } else if (m11 > m22) {
        s = sqrt(1.0 + m11 - m00 - m22) * 2;
        qw = (m02 - m20) / s;
        qx = (m01 + m10) / s;
        qy = 0.25 * s;
        qz = (m12 + m21) / s;
    } else {
        s = sqrt(1.0 + m22 - m00 - m11) * 2;
        qw = (m10 - m01) / s;
        qx = (m02 + m20) / s;
        qy = (m12 + m21) / s;
        qz = 0.25 * s;
    }
    double len = sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
    if (!(len > 0) || !isfinite(len)) {
        q[0] = q[1] = q[2] = 0;
        q[3] = 1;
        return;
    }
    if (qw < 0) len = -len; /* w >= 0: one of the two equal quaternions, always the same */
    q[0] = (float)(qx / len);
    q[1] = (float)(qy / len);
    q[2] = (float)(qz / len);
    q[3] = (float)(qw / len);
}

static void cross(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

float gltf_decompose(const niff_mat34 *m, gltf_trs *out)
{
    double col[3][3], s[3], det, basis[3][3];
    for (int i = 0; i < 3; i++) {
        out->t[i] = m->m[i][3];
        for (int k = 0; k < 3; k++) col[k][i] = m->m[i][k];
    }
    for (int k = 0; k < 3; k++)
        s[k] = sqrt(col[k][0] * col[k][0] + col[k][1] * col[k][1] + col[k][2] * col[k][2]);
    double c01[3];
    cross(col[0], col[1], c01);
    det = c01[0] * col[2][0] + c01[1] * col[2][1] + c01[2] * col[2][2];
    if (det < 0) s[0] = -s[0]; /* a mirror: carried by the x scale */
    for (int k = 0; k < 3; k++)
        for (int i = 0; i < 3; i++) basis[k][i] = s[k] != 0 ? col[k][i] / s[k] : 0;
    /* a zero scale leaves its axis free: complete the basis */
    for (int k = 0; k < 3; k++) {
        if (s[k] != 0 && isfinite(s[k])) continue;
        const double *a = basis[(k + 1) % 3], *b = basis[(k + 2) % 3];
        cross(a, b, basis[k]);
        double len =
            sqrt(basis[k][0] * basis[k][0] + basis[k][1] * basis[k][1] + basis[k][2] * basis[k][2]);
        if (len > 0) {
            for (int i = 0; i < 3; i++) basis[k][i] /= len;
        } else {
            for (int i = 0; i < 3; i++) basis[k][i] = i == k;
        }
        if (!isfinite(s[k])) s[k] = 0;
    }
    float bx[3], by[3], bz[3];
    for (int i = 0; i < 3; i++) {
        bx[i] = (float)basis[0][i];
        by[i] = (float)basis[1][i];
        bz[i] = (float)basis[2][i];
    }
    gltf_quat_from_basis(bx, by, bz, out->r);
    for (int k = 0; k < 3; k++) out->s[k] = (float)s[k];

    /* how far T·R·S is from m (shear) */
    double x = out->r[0], y = out->r[1], z = out->r[2], w = out->r[3];
    double r[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                      {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                      {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
    double worst = 0;
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) {
            double d = fabs(r[i][k] * out->s[k] - m->m[i][k]);
            if (d > worst || !isfinite(d)) worst = isfinite(d) ? d : 1e30;
        }
    return (float)worst;
}

/* ------------------------------------------------------------ buffer views, accessors */

uint32_t gltf_view_begin(gltf_ctx *c, size_t n, uint32_t target)
{
    niffi_bytes_align(&c->bin, 4, 0);
    niffi_json *j = &c->j_views;
    niffi_json_object(j, NULL);
    niffi_json_u32(j, "buffer", 0);
    if (c->bin.size) niffi_json_u32(j, "byteOffset", (uint32_t)c->bin.size);
    niffi_json_u32(j, "byteLength", (uint32_t)n);
    if (target) niffi_json_u32(j, "target", target);
    niffi_json_end(j);
    if (c->bin.size > 0xffffffffu - n) c->bin.failed = 1; /* glTF offsets are 32-bit here */
    return c->view_num++;
}

static void accessor_head(gltf_ctx *c, uint32_t view, uint32_t comp_type, uint32_t count,
                          const char *type)
{
    niffi_json *j = &c->j_accessors;
    niffi_json_object(j, NULL);
    niffi_json_u32(j, "bufferView", view);
    niffi_json_u32(j, "componentType", comp_type);
    niffi_json_u32(j, "count", count);
    niffi_json_string(j, "type", type);
}

uint32_t gltf_accessor_f32(gltf_ctx *c, const float *data, uint32_t count, uint32_t comp,
                           const char *type, uint32_t target, int with_bounds)
{
    size_t n = (size_t)count * comp;
    float lo[16], hi[16];
    uint32_t view = gltf_view_begin(c, n * 4, target);
    for (uint32_t k = 0; k < comp && k < 16; k++) {
        lo[k] = INFINITY;
        hi[k] = -INFINITY;
    }
    if (!niffi_bytes_reserve(&c->bin, n * 4)) return c->accessor_num++;
    for (size_t i = 0; i < n; i++) {
        float v = data[i];
        if (!isfinite(v)) {
            v = 0;
            c->non_finite = 1;
        }
        if (v == 0) v = 0; /* no -0 */
        niffi_bytes_f32le(&c->bin, v);
        uint32_t k = (uint32_t)(i % comp);
        if (k < 16) {
            if (v < lo[k]) lo[k] = v;
            if (v > hi[k]) hi[k] = v;
        }
    }
    accessor_head(c, view, GLTF_FLOAT, count, type);
    if (with_bounds && count) {
        niffi_json *j = &c->j_accessors;
        niffi_json_array(j, "min");
        for (uint32_t k = 0; k < comp; k++) niffi_json_f32_exact(j, NULL, lo[k]);
        niffi_json_end(j);
        niffi_json_array(j, "max");
        for (uint32_t k = 0; k < comp; k++) niffi_json_f32_exact(j, NULL, hi[k]);
        niffi_json_end(j);
    }
    niffi_json_end(&c->j_accessors);
    return c->accessor_num++;
}

uint32_t gltf_accessor_uint(gltf_ctx *c, const uint32_t *data, uint32_t count, uint32_t comp,
                            const char *type, uint32_t target, int allow_byte, uint32_t max_value)
{
    size_t n = (size_t)count * comp;
    uint32_t ct = GLTF_UNSIGNED_INT, size = 4;
    /* 255 and 65535 are primitive restart values for indices */
    if (allow_byte && max_value < 255) {
        ct = GLTF_UNSIGNED_BYTE;
        size = 1;
    } else if (max_value < 65535) {
        ct = GLTF_UNSIGNED_SHORT;
        size = 2;
    }
    uint32_t view = gltf_view_begin(c, n * size, target);
    if (niffi_bytes_reserve(&c->bin, n * size))
        for (size_t i = 0; i < n; i++) {
            if (size == 1)
                niffi_bytes_byte(&c->bin, (uint8_t)data[i]);
            else if (size == 2)
                niffi_bytes_u16le(&c->bin, data[i]);
            else
                niffi_bytes_u32le(&c->bin, data[i]);
        }
    accessor_head(c, view, ct, count, type);
    niffi_json_end(&c->j_accessors);
    return c->accessor_num++;
}

/* ------------------------------------------------------------ names */

static const char *name_of(const gltf_ctx *c, uint32_t name_index)
{
    const char *s = niff_view_name(c->f, name_index);
    return s && s[0] ? s : NULL;
}

void gltf_node_name(const gltf_ctx *c, uint32_t node, char *buf, size_t size)
{
    const char *s = niff_node_name(c->f, node);
    uint32_t index = 0;
    if (s[0]) {
        snprintf(buf, size, "%s", s);
        return;
    }
    niff_node_kind(c->f, node, &index);
    snprintf(buf, size, "%s:%u", niff_node_kind_name(c->f, node), (unsigned)index);
}

gltf_extra_node *gltf_add_extra(gltf_ctx *c, const char *name)
{
    if (gltf_grow(c, &c->extra, &c->extra_cap, (size_t)c->extra_num + 1, 8) != 0) return NULL;
    gltf_extra_node *e = &c->extra[c->extra_num++];
    memset(e, 0, sizeof *e);
    snprintf(e->name, sizeof e->name, "%s", name);
    e->mesh = e->skin = e->camera = e->light = e->weights_mesh = NIFF_NONE;
    e->rest.r[3] = 1;
    e->rest.s[0] = e->rest.s[1] = e->rest.s[2] = 1;
    return e;
}

/* ------------------------------------------------------------ images, textures */

static uint32_t gl_image(gltf_ctx *c, uint32_t vi)
{
    if (c->gl_image[vi]) return c->gl_image[vi] - 1;
    const niff_view_image *img = &c->view->image[vi];
    niffi_bytes png = {0};
    png.alloc = GA(c);
    png.limit = c->bin.limit;
    int rc = niffi_png_encode(img->rgba, img->width, img->height, &png);
    if (rc == NIFFI_PNG_NO_MEMORY) { /* the export fails as for its own memory */
        c->bin.failed = png.failed ? png.failed : 1;
        niffi_bytes_free(&png);
        return NIFF_NONE;
    }
    if (rc != 0) {
        niffi_bytes_free(&png);
        gltf_note(c, "image of %s %u: PNG encoding failed: its texture is left out",
                  img->source_kind == NIFF_TAG_CI_IMG ? "CiImg" : "TexImg",
                  (unsigned)img->source_index);
        c->gl_image[vi] = NIFF_NONE;
        return NIFF_NONE;
    }
    uint32_t view = gltf_view_begin(c, png.size, 0);
    niffi_bytes_put(&c->bin, png.data, png.size);
    niffi_bytes_free(&png);
    niffi_json *j = &c->j_images;
    char name[48];
    snprintf(name, sizeof name, "%s%u", img->source_kind == NIFF_TAG_CI_IMG ? "CiImg" : "TexImg",
             (unsigned)img->source_index);
    niffi_json_object(j, NULL);
    niffi_json_string(j, "name", name);
    niffi_json_u32(j, "bufferView", view);
    niffi_json_string(j, "mimeType", "image/png");
    niffi_json_end(j);
    c->gl_image[vi] = c->image_num + 1;
    return c->image_num++;
}

static uint32_t gl_sampler(gltf_ctx *c, const niff_view_texture *t)
{
    static const uint32_t wrap[3] = {10497, 33071, 33648}; /* REPEAT, CLAMP_TO_EDGE, MIRRORED */
    uint32_t key = (t->wrap_s % 3) * 6 + (t->wrap_t % 3) * 2 + (t->filter & 1);
    if (c->gl_sampler[key]) return c->gl_sampler[key] - 1;
    niffi_json *j = &c->j_samplers;
    int nearest = t->filter == NIFF_VIEW_FILTER_NEAREST;
    niffi_json_object(j, NULL);
    niffi_json_u32(j, "magFilter", nearest ? 9728 : 9729);
    niffi_json_u32(j, "minFilter", nearest ? 9728 : 9729);
    niffi_json_u32(j, "wrapS", wrap[t->wrap_s % 3]);
    niffi_json_u32(j, "wrapT", wrap[t->wrap_t % 3]);
    niffi_json_end(j);
    c->gl_sampler[key] = c->sampler_num + 1;
    return c->sampler_num++;
}

/* glTF texture for view texture vt, NIFF_NONE when it has no usable image. */
static uint32_t gl_texture(gltf_ctx *c, uint32_t vt)
{
    if (c->gl_texture[vt])
        return c->gl_texture[vt] == NIFF_NONE ? NIFF_NONE : c->gl_texture[vt] - 1;
    const niff_view_texture *t = &c->view->texture[vt];
    uint32_t image = NIFF_NONE;
    if (t->image != NIFF_NONE && !(c->opts.flags & NIFF_GLTF_NO_IMAGES)) {
        if (niffi_png_available())
            image = gl_image(c, t->image);
        else
            gltf_note(c, "Tex %u: this build has no PNG support: its texture is left out",
                      (unsigned)t->tex);
    }
    if (image == NIFF_NONE) {
        c->gl_texture[vt] = NIFF_NONE;
        return NIFF_NONE;
    }
    uint32_t sampler = gl_sampler(c, t);
    niffi_json *j = &c->j_textures;
    niffi_json_object(j, NULL);
    const char *name = name_of(c, c->f->tex_list.tex[t->tex].tex_name_index);
    if (name) niffi_json_string(j, "name", name);
    niffi_json_u32(j, "sampler", sampler);
    niffi_json_u32(j, "source", image);
    niffi_json_end(j);
    c->gl_texture[vt] = c->texture_num + 1;
    return c->texture_num++;
}

/* ------------------------------------------------------------ materials */

static float clamp01(float v)
{
    return v > 0 ? (v < 1 ? v : 1) : 0; /* NaN: 0 */
}

uint32_t gltf_material(gltf_ctx *c, uint32_t m, int untextured)
{
    uint32_t slot = 2 * m + (untextured ? 1u : 0u);
    if (c->gl_material[slot]) return c->gl_material[slot] - 1;
    const niff_view_material *vm = &c->view->material[m];
    uint32_t texture = NIFF_NONE;
    if (vm->texture != NIFF_NONE && !untextured) texture = gl_texture(c, vm->texture);
    niffi_json *j = &c->j_materials;
    niffi_json_object(j, NULL);
    const char *name =
        vm->mat != NIFF_NONE ? name_of(c, c->f->mat_list.mat[vm->mat].mat_name_index) : "default";
    char buf[64];
    if (!name && vm->mat != NIFF_NONE) {
        snprintf(buf, sizeof buf, "mat:%u", (unsigned)vm->mat);
        name = buf;
    }
    niffi_json_string(j, "name", name);
    niffi_json_object(j, "pbrMetallicRoughness");
    niffi_json_array(j, "baseColorFactor");
    for (int i = 0; i < 4; i++) niffi_json_f32(j, NULL, clamp01(vm->base_color[i]));
    niffi_json_end(j);
    if (texture != NIFF_NONE) {
        niffi_json_object(j, "baseColorTexture");
        niffi_json_u32(j, "index", texture);
        niffi_json_end(j);
    }
    niffi_json_u32(j, "metallicFactor", 0);
    niffi_json_u32(j, "roughnessFactor", 1);
    niffi_json_end(j);
    if (vm->alpha_mode == NIFF_VIEW_ALPHA_BLEND) niffi_json_string(j, "alphaMode", "BLEND");
    if (vm->alpha_mode == NIFF_VIEW_ALPHA_MASK) niffi_json_string(j, "alphaMode", "MASK");
    if (vm->double_sided) niffi_json_bool(j, "doubleSided", 1);
    if (!vm->lit) {
        niffi_json_object(j, "extensions");
        niffi_json_object(j, "KHR_materials_unlit");
        niffi_json_end(j);
        niffi_json_end(j);
        c->used_unlit = 1;
    }
    niffi_json_end(j);
    if (vm->cull_front)
        gltf_note(c,
                  "material %s: the Shape culls front faces, which glTF cannot: exported "
                  "single-sided (back faces culled)",
                  name);
    c->gl_material[slot] = c->material_num + 1;
    if (c->gl_material_textured_num <= c->material_num) {
        if (gltf_grow(c, &c->gl_material_textured, &c->gl_material_textured_cap,
                      (size_t)c->material_num + 1, 16) != 0)
            return NIFF_NONE;
        memset(c->gl_material_textured + c->gl_material_textured_num, 0,
               c->material_num + 1u - c->gl_material_textured_num);
        c->gl_material_textured_num = c->material_num + 1u;
    }
    c->gl_material_textured[c->material_num] = texture != NIFF_NONE;
    return c->material_num++;
}

int gltf_material_textured(const gltf_ctx *c, uint32_t gl_material)
{
    return gl_material < c->gl_material_textured_num && c->gl_material_textured[gl_material];
}

/* ------------------------------------------------------------ packaging */

static void put_array(niffi_json *doc, const char *key, const niffi_bytes *b, uint32_t n)
{
    if (!n) return;
    niffi_json_array(doc, key);
    niffi_bytes_put(doc->out, b->data, b->size);
    doc->count[doc->depth] = (int)n;
    niffi_json_end(doc);
}

static void base64(niffi_bytes *out, const uint8_t *d, size_t n)
{
    static const char tab[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    if (!niffi_bytes_reserve(out, (n + 2) / 3 * 4)) return;
    for (size_t i = 0; i < n; i += 3) {
        uint32_t v = (uint32_t)d[i] << 16 | (i + 1 < n ? (uint32_t)d[i + 1] << 8 : 0) |
                     (i + 2 < n ? d[i + 2] : 0);
        niffi_bytes_byte(out, (uint8_t)tab[(v >> 18) & 63]);
        niffi_bytes_byte(out, (uint8_t)tab[(v >> 12) & 63]);
        niffi_bytes_byte(out, i + 1 < n ? (uint8_t)tab[(v >> 6) & 63] : '=');
        niffi_bytes_byte(out, i + 2 < n ? (uint8_t)tab[v & 63] : '=');
    }
}

static int write_document(gltf_ctx *c, niffi_bytes *json)
{
    niffi_json doc;
    niffi_json_init(&doc, json);
    niffi_json_object(&doc, NULL);
    niffi_json_object(&doc, "asset");
    niffi_json_string(&doc, "version", "2.0");
    niffi_json_string(&doc, "generator", "niff " NIFF_VERSION_STRING);
    niffi_json_end(&doc);
    if (c->used_unlit || c->light_num) {
        niffi_json_array(&doc, "extensionsUsed");
        if (c->light_num) niffi_json_string(&doc, NULL, "KHR_lights_punctual");
        if (c->used_unlit) niffi_json_string(&doc, NULL, "KHR_materials_unlit");
        niffi_json_end(&doc);
    }
    if (gltf_write_nodes(c, &doc) != 0) return -1;
    put_array(&doc, "meshes", &c->b_meshes, c->mesh_num);
    put_array(&doc, "materials", &c->b_materials, c->material_num);
    put_array(&doc, "textures", &c->b_textures, c->texture_num);
    put_array(&doc, "samplers", &c->b_samplers, c->sampler_num);
    put_array(&doc, "images", &c->b_images, c->image_num);
    put_array(&doc, "skins", &c->b_skins, c->skin_num);
    put_array(&doc, "cameras", &c->b_cameras, c->camera_num);
    if (gltf_write_animation(c, &doc) != 0) return -1;
    put_array(&doc, "accessors", &c->b_accessors, c->accessor_num);
    put_array(&doc, "bufferViews", &c->b_views, c->view_num);
    niffi_bytes_align(&c->bin, 4, 0);
    if (c->bin.size) {
        niffi_json_array(&doc, "buffers");
        niffi_json_object(&doc, NULL);
        niffi_json_u32(&doc, "byteLength", (uint32_t)c->bin.size);
        if (c->opts.format == NIFF_GLTF_JSON) {
            niffi_json_raw(&doc, "uri", (const uint8_t *)"\"", 1);
            niffi_bytes_str(json, "data:application/octet-stream;base64,");
            base64(json, c->bin.data, c->bin.size);
            niffi_bytes_byte(json, '"');
        }
        niffi_json_end(&doc);
        niffi_json_end(&doc);
    }
    if (c->light_num) {
        niffi_json_object(&doc, "extensions");
        niffi_json_object(&doc, "KHR_lights_punctual");
        put_array(&doc, "lights", &c->b_lights, c->light_num);
        niffi_json_end(&doc);
        niffi_json_end(&doc);
    }
    niffi_json_end(&doc);
    return niffi_bytes_ok(json) && niffi_bytes_ok(&c->bin) ? 0 : -1;
}

static int package(gltf_ctx *c, niffi_bytes *json, niffi_bytes *file)
{
    if (c->opts.format == NIFF_GLTF_JSON) {
        niffi_bytes_put(file, json->data, json->size);
        niffi_bytes_byte(file, '\n');
        return niffi_bytes_ok(file) ? 0 : -1;
    }
    niffi_bytes_align(json, 4, ' ');
    size_t total = 12 + 8 + json->size + (c->bin.size ? 8 + c->bin.size : 0);
    if (total > 0xffffffffu) return -1;
    niffi_bytes_u32le(file, 0x46546c67u); /* "glTF" */
    niffi_bytes_u32le(file, 2);
    niffi_bytes_u32le(file, (uint32_t)total);
    niffi_bytes_u32le(file, (uint32_t)json->size);
    niffi_bytes_u32le(file, 0x4e4f534au); /* "JSON" */
    niffi_bytes_put(file, json->data, json->size);
    if (c->bin.size) {
        niffi_bytes_u32le(file, (uint32_t)c->bin.size);
        niffi_bytes_u32le(file, 0x004e4942u); /* "BIN\0" */
        niffi_bytes_put(file, c->bin.data, c->bin.size);
    }
    return niffi_bytes_ok(file) ? 0 : -1;
}

/* ------------------------------------------------------------ entry */

static void ctx_free(gltf_ctx *c)
{
    niffi_bytes *bufs[] = {
        &c->bin,        &c->b_meshes,   &c->b_accessors,    &c->b_views, &c->b_materials,
        &c->b_textures, &c->b_samplers, &c->b_images,       &c->b_skins, &c->b_cameras,
        &c->b_lights,   &c->b_channels, &c->b_anim_samplers};
    for (size_t i = 0; i < sizeof bufs / sizeof bufs[0]; i++) niffi_bytes_free(bufs[i]);
    for (uint32_t i = 0; i < c->extra_num; i++) niffi_free(GA(c), c->extra[i].anim);
    niffi_free(GA(c), c->extra);
    for (uint32_t i = 0; i < c->weights_num; i++) {
        niffi_free(GA(c), c->weights[i].frame);
        niffi_free(GA(c), c->weights[i].weight);
    }
    niffi_free(GA(c), c->weights);
    if (c->morph_angle && c->view)
        for (uint32_t i = 0; i < c->view->mesh_num; i++) niffi_free(GA(c), c->morph_angle[i]);
    niffi_free(GA(c), c->morph_angle);
    niffi_free(GA(c), c->cam_trs);
    niffi_free(GA(c), c->cam_placed);
    niffi_free(GA(c), c->frame);
    niffi_free(GA(c), c->trs);
    niffi_free(GA(c), c->world0);
    niffi_free(GA(c), c->gl_parent);
    niffi_free(GA(c), c->bind);
    niffi_free(GA(c), c->node_mesh);
    niffi_free(GA(c), c->gl_material);
    niffi_free(GA(c), c->gl_material_textured);
    niffi_free(GA(c), c->gl_texture);
    niffi_free(GA(c), c->gl_image);
    niff_pose_free(c->pose);
    niff_view_free(c->view);
}

void niff_gltf_free(niff_gltf *g)
{
    if (!g) return;
    niff_allocator a = g->allocator_;
    niffi_free(&a, g->data);
    niffi_free(&a, g->report.weight_sum);
    niffi_free(&a, g);
}

static niff_gltf *fail(gltf_ctx *c, niff_error *err, niff_code code, const char *msg)
{
    niffi_error_set(err, code, 0, 0, "", "%s", msg);
    niff_gltf_free(c->result);
    ctx_free(c);
    return NULL;
}

/* The frame length the file states (include/niff/gltf.h, docs/decisions.md
 * "Frames to seconds"): 1 / frame_rate where every AnimGroup states the
 * same one from NIFF_GLTF_MIN_FRAME_RATE to _MAX_, else the default 1/30 s.
 * *lo, *hi get the smallest and largest frame_rate stated (0, 0: no
 * AnimGroup). */
static float file_seconds_per_frame(const niff_file *f, uint32_t *source, uint32_t *lo,
                                    uint32_t *hi)
{
    const niff_anim_list *l = &f->anim_list;
    *lo = *hi = 0;
    for (uint32_t g = 0; g < l->anim_group_num; g++) {
        uint32_t r = l->anim_group[g].frame_rate;
        if (g == 0 || r < *lo) *lo = r;
        if (g == 0 || r > *hi) *hi = r;
    }
    if (l->anim_group_num && *lo == *hi && *lo >= NIFF_GLTF_MIN_FRAME_RATE &&
        *lo <= NIFF_GLTF_MAX_FRAME_RATE) {
        *source = NIFF_GLTF_RATE_FILE;
        return (float)(1.0 / *lo);
    }
    *source = NIFF_GLTF_RATE_DEFAULT;
    return NIFF_GLTF_DEFAULT_SECONDS_PER_FRAME;
}

/* Says which frame length the animation plays at where the file's
 * frame_rate decided it or was passed over. */
static void note_rate(gltf_ctx *c, uint32_t source, uint32_t lo, uint32_t hi)
{
    if (c->frame_num <= 1) return; /* no animation to time */
    if (source == NIFF_GLTF_RATE_FILE && lo != 30)
        gltf_note(c,
                  "animation at %u frames a second: every AnimGroup's frame_rate (give --fps / "
                  "seconds_per_frame to change it)",
                  (unsigned)lo);
    else if (source == NIFF_GLTF_RATE_DEFAULT && lo != hi && hi >= NIFF_GLTF_MIN_FRAME_RATE)
        gltf_note(c,
                  "AnimGroups state frame_rate %u .. %u, not one rate: animation at 30 frames a "
                  "second (give --fps / seconds_per_frame to change it)",
                  (unsigned)lo, (unsigned)hi);
    else if (source == NIFF_GLTF_RATE_DEFAULT && lo > NIFF_GLTF_MAX_FRAME_RATE)
        gltf_note(c,
                  "AnimGroups state frame_rate %u, more than 10^6 a second: animation at 30 "
                  "frames a second (give --fps / seconds_per_frame to change it)",
                  (unsigned)lo);
}

niff_gltf *niff_gltf_export(const niff_file *f, const niff_gltf_opts *opts, niff_error *err)
{
    gltf_ctx c;
    niff_error e2;
    niffi_bytes json = {0}, file = {0};
    memset(&c, 0, sizeof c);
    niffi_error_clear(err);
    if (!f) return fail(&c, err, NIFF_E_INVALID_ARGUMENT, "no file");
    c.f = f;
    if (opts) c.opts = *opts;
    if (c.opts.format > NIFF_GLTF_JSON)
        return fail(&c, err, NIFF_E_INVALID_ARGUMENT, "unknown glTF format");
    uint32_t rate_source = NIFF_GLTF_RATE_OPTION, rate_lo = 0, rate_hi = 0;
    if (c.opts.seconds_per_frame == 0)
        c.opts.seconds_per_frame = file_seconds_per_frame(f, &rate_source, &rate_lo, &rate_hi);
    if (!(c.opts.seconds_per_frame > 0) || !isfinite(c.opts.seconds_per_frame))
        return fail(&c, err, NIFF_E_INVALID_ARGUMENT, "seconds_per_frame must be positive");
    size_t limit = c.opts.max_alloc ? c.opts.max_alloc : NIFF_DEFAULT_MAX_ALLOC;
    niffi_bytes *bufs[] = {
        &c.bin,        &c.b_meshes,   &c.b_accessors,     &c.b_views, &c.b_materials,
        &c.b_textures, &c.b_samplers, &c.b_images,        &c.b_skins, &c.b_cameras,
        &c.b_lights,   &c.b_channels, &c.b_anim_samplers, &json,      &file};
    for (size_t i = 0; i < sizeof bufs / sizeof bufs[0]; i++) {
        bufs[i]->limit = limit;
        bufs[i]->alloc = GA(&c);
    }
    niffi_json_init(&c.j_meshes, &c.b_meshes);
    niffi_json_init(&c.j_accessors, &c.b_accessors);
    niffi_json_init(&c.j_views, &c.b_views);
    niffi_json_init(&c.j_materials, &c.b_materials);
    niffi_json_init(&c.j_textures, &c.b_textures);
    niffi_json_init(&c.j_samplers, &c.b_samplers);
    niffi_json_init(&c.j_images, &c.b_images);
    niffi_json_init(&c.j_skins, &c.b_skins);
    niffi_json_init(&c.j_cameras, &c.b_cameras);
    niffi_json_init(&c.j_lights, &c.b_lights);
    niffi_json_init(&c.j_channels, &c.b_channels);
    niffi_json_init(&c.j_anim_samplers, &c.b_anim_samplers);
    c.time_accessor = NIFF_NONE;

    c.result = niffi_calloc(GA(&c), 1, sizeof *c.result);
    if (!c.result) return fail(&c, err, NIFF_E_OUT_OF_MEMORY, "out of memory");
    c.result->allocator_ = c.opts.allocator;
    niff_view_opts vo;
    memset(&vo, 0, sizeof vo);
    vo.lod = c.opts.lod;
    vo.eval = c.opts.eval;
    vo.max_alloc = limit;
    vo.allocator = c.opts.allocator;
    c.view = niff_view_create(f, &vo, &e2);
    if (!c.view) {
        if (err) *err = e2;
        niff_gltf_free(c.result);
        ctx_free(&c);
        return NULL;
    }
    niff_pose_opts po;
    memset(&po, 0, sizeof po);
    po.allocator = c.opts.allocator;
    if (c.opts.flags & NIFF_GLTF_NO_IK) po.flags |= NIFF_POSE_NO_IK;
    if (c.opts.flags & NIFF_GLTF_NO_CONSTRAINTS) po.flags |= NIFF_POSE_NO_CONSTRAINTS;
    c.pose_opts = po;
    c.pose = niff_pose_create(f, &po, &e2);
    c.node_num = niff_node_num(f);
    c.node_mesh = niffi_malloc(GA(&c), (c.node_num ? c.node_num : 1) * sizeof *c.node_mesh);
    c.gl_material =
        niffi_calloc(GA(&c), 2 * (size_t)c.view->material_num + 1, sizeof *c.gl_material);
    c.gl_texture = niffi_calloc(GA(&c), (size_t)c.view->texture_num + 1, sizeof *c.gl_texture);
    c.gl_image = niffi_calloc(GA(&c), (size_t)c.view->image_num + 1, sizeof *c.gl_image);
    if (!c.pose || !c.node_mesh || !c.gl_material || !c.gl_texture || !c.gl_image)
        return fail(&c, err, NIFF_E_OUT_OF_MEMORY, "out of memory");
    memset(c.node_mesh, 0xff, (c.node_num ? c.node_num : 1) * sizeof *c.node_mesh);
    for (uint32_t i = 0; i < c.view->note_num; i++) gltf_note(&c, "%s", c.view->note[i].message);
    if (c.view->note_count > c.view->note_num)
        gltf_note(&c, "%u more notes of the scene gathering",
                  (unsigned)(c.view->note_count - c.view->note_num));
    for (uint32_t i = 0; i < c.pose->warnings.diag_num; i++) {
        const niff_error *w = &c.pose->warnings.diag[i];
        gltf_note(&c, "pose: %s%s%s", w->path, w->path[0] ? ": " : "", w->message);
    }

    int rc = gltf_sample(&c);
    if (rc == 0) note_rate(&c, rate_source, rate_lo, rate_hi);
    if (rc == 0) rc = gltf_bind_pose(&c);
    if (rc == 0) rc = gltf_meshes(&c);
    if (rc == 0) rc = gltf_cameras(&c);
    if (rc == 0) rc = gltf_lights(&c);
    if (rc == 0) rc = write_document(&c, &json);
    if (rc == 0) rc = package(&c, &json, &file);
    /* a part that ran out of memory is missing from the document, not merely short */
    for (size_t i = 0; rc == 0 && i < sizeof bufs / sizeof bufs[0]; i++)
        if (!niffi_bytes_ok(bufs[i])) rc = -1;
    niffi_bytes_free(&json);
    if (rc != 0) {
        niffi_bytes_free(&file);
        int over = c.over_limit;
        for (size_t i = 0; i < sizeof bufs / sizeof bufs[0]; i++)
            over |= bufs[i]->failed == NIFFI_BYTES_OVER_LIMIT;
        return fail(&c, err, over ? NIFF_E_LIMIT_ALLOC : NIFF_E_OUT_OF_MEMORY,
                    over ? "the glTF document would exceed max_alloc" : "out of memory");
    }
    if (c.non_finite) gltf_note(&c, "non-finite numbers in the file were written as 0");
    if (c.zero_normals)
        gltf_note(&c, "%u zero-length normals were written as (0, 0, 1)", (unsigned)c.zero_normals);

    niff_gltf_report *r = &c.result->report;
    r->mesh_num = c.mesh_num;
    r->material_num = c.material_num;
    r->texture_num = c.texture_num;
    r->image_num = c.image_num;
    r->skin_num = c.skin_num;
    r->camera_num = c.camera_num;
    r->light_num = c.light_num;
    r->animation_channel_num = c.channel_num;
    r->seconds_per_frame = c.opts.seconds_per_frame;
    r->rate_source = rate_source;
    c.result->data = niffi_bytes_take(&file, &c.result->size);
    niff_gltf *g = c.result;
    c.result = NULL;
    ctx_free(&c);
    return g;
}
