/* The N64 target (niff_check_opts.target = NIFF_TARGET_N64): what niff2nvf
 * and the console refuse or handle badly, as 08xx diagnostics, and the
 * budget figures (niff_n64_budget_of). The limits are rules/n64.h's; how
 * each figure is counted is docs/n64.md's. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check/check_internal.h"
#include "rules/n64.h"
#include "util/alloc.h"
#include "util/error.h"
#include "util/sort.h"

/* ---- the work shared by the checker and niff_n64_budget_of ------------------------ */

typedef struct n64 {
    const niff_file *f;
    const niff_allocator *a;
    niffi_check *c; /* NULL: figures only */
    double scale;
    uint32_t cache, budget_percent;
    niff_n64_budget *b;
    int oom;
} n64;

static float vtx_coord(const niff_vtx *v, int axis)
{
    return axis == 0 ? v->x_coordinate : axis == 1 ? v->y_coordinate : v->z_coordinate;
}
static const char *const axis_name[3] = {"x_coordinate", "y_coordinate", "z_coordinate"};

static void vtx_at(n64 *s, niffi_at *at, uint32_t g, uint32_t j)
{
    const niff_vtx_group *vg = &s->f->vtx_list.vtx_group[g];
    uint32_t base = 0;
    if (!niffi_field_offset(s->f, &niffi_t_vtx_group, vg, offsetof(niff_vtx_group, vtx), j, &base))
        base = vg->offset;
    niffi_at_set_record(at, base, NULL, "VtxList.vtx_group", g);
    niffi_path_push(&at->path, "vtx", j);
}

/* The s16 value niff2nvf stores for v (it multiplies by -scale; the runtime's
 * data truncate toward zero), clamped to the s16 range. */
static int32_t quantise(double v, double scale)
{
    double q = trunc(-v * scale);
    if (q > NIFFI_N64_S16_MAX) q = NIFFI_N64_S16_MAX;
    if (q < NIFFI_N64_S16_MIN) q = NIFFI_N64_S16_MIN;
    return (int32_t)q;
}

static uint32_t float_word(float v)
{
    v += 0.0f; /* -0 is 0 */
    uint32_t w;
    memcpy(&w, &v, sizeof w);
    return w;
}

typedef struct xs {
    const niff_vtx *v;
} xs;
static int cmp_x(const void *ctx, uint32_t a, uint32_t b)
{
    const xs *x = ctx;
    float p = x->v[a].x_coordinate, q = x->v[b].x_coordinate;
    return p < q ? -1 : p > q ? 1 : (a > b) - (a < b);
}

/* Smallest Chebyshev distance between distinct positions, checking each
 * vertex against its next 32 in x order (so exact unless many vertices share
 * an x); INFINITY when there is none. Distances up to `noise` (a millionth
 * of the model's extent: an exporter's rounding of one point) do not count. */
static double finest_of(n64 *s, const niff_vtx *v, uint32_t n, double noise)
{
    double best = INFINITY;
    if (n < 2) return best;
    uint32_t *idx = niffi_malloc(s->a, 2 * (size_t)n * sizeof *idx);
    if (!idx) {
        s->oom = 1;
        return best;
    }
    for (uint32_t i = 0; i < n; i++) idx[i] = i;
    xs ctx = {v};
    niffi_merge_sort(idx, idx + n, n, cmp_x, &ctx);
    for (uint32_t i = 0; i < n; i++) {
        const niff_vtx *p = &v[idx[i]];
        for (uint32_t j = i + 1; j < n && j <= i + 32; j++) {
            const niff_vtx *q = &v[idx[j]];
            double dx = fabs((double)q->x_coordinate - p->x_coordinate);
            if (dx >= best) break;
            double d = dx;
            for (int k = 1; k < 3; k++) {
                double e = fabs((double)vtx_coord(q, k) - vtx_coord(p, k));
                if (e > d) d = e;
            }
            if (d > noise && d < best) best = d;
        }
    }
    niffi_free(s->a, idx);
    return best;
}

/* Vertices of group g that fall on another distinct position at 1/scale. */
static void merges_of(n64 *s, uint32_t g)
{
    const niff_vtx_group *vg = &s->f->vtx_list.vtx_group[g];
    uint32_t n = vg->vtx_num;
    if (n < 2) return;
    uint32_t *rec = niffi_malloc(s->a, 6 * (size_t)n * sizeof *rec);
    uint32_t *id = niffi_malloc(s->a, (size_t)n * sizeof *id);
    uint32_t *idx = niffi_malloc(s->a, 2 * (size_t)n * sizeof *idx);
    if (!rec || !id || !idx) {
        s->oom = 1;
        goto done;
    }
    for (uint32_t j = 0; j < n; j++)
        for (int k = 0; k < 3; k++) {
            float c = vtx_coord(&vg->vtx[j], k);
            rec[6 * j + k] = (uint32_t)quantise(c, s->scale);
            rec[6 * j + 3 + k] = float_word(c);
        }
    for (uint32_t j = 0; j < n; j++) idx[j] = j;
    niffi_records r = {rec, 6, 6}, q = {rec, 6, 3};
    niffi_merge_sort(idx, idx + n, n, niffi_cmp_records, &r);
    /* runs of one quantised point; in each, the positions more than `noise`
       apart (a millionth of the extent: an exporter's rounding of one point is
       no merge) */
    double noise = s->b->extent * 1e-6;
    uint64_t merged = 0;
    uint32_t first_a = UINT32_MAX, first_b = 0;
    for (uint32_t i = 0; i < n;) {
        uint32_t end = i, rep[64], distinct = 0;
        while (end < n && niffi_cmp_records(&q, idx[i], idx[end]) == 0) {
            const niff_vtx *p = &vg->vtx[idx[end]];
            int same = 0;
            for (uint32_t m = 0; m < distinct && !same; m++) {
                double d = 0;
                for (int k = 0; k < 3; k++) {
                    double e = fabs((double)vtx_coord(p, k) - vtx_coord(&vg->vtx[rep[m]], k));
                    if (e > d) d = e;
                }
                same = d <= noise;
            }
            if (!same && distinct < 64) rep[distinct++] = idx[end];
            end++;
        }
        if (distinct > 1) {
            merged += distinct;
            /* the pair to name: the run's first two positions, lower index first */
            uint32_t a = rep[0] < rep[1] ? rep[0] : rep[1], b = rep[0] < rep[1] ? rep[1] : rep[0];
            if (a < first_a) {
                first_a = a;
                first_b = b;
            }
        }
        i = end;
    }
    s->b->merged += merged;
    if (merged && s->c) {
        niffi_at at;
        vtx_at(s, &at, g, first_a);
        const niff_vtx *p = &vg->vtx[first_a], *o = &vg->vtx[first_b];
        /* the pair's distance (largest coordinate difference) against the finest
           step any scale that fits the model allows */
        double d = 0;
        for (int k = 0; k < 3; k++) {
            double e = fabs((double)vtx_coord(o, k) - vtx_coord(p, k));
            if (e > d) d = e;
        }
        int apart = s->b->scale_max > 0 && d * s->b->scale_max >= 2;
        niffi_check_field(s->c, NIFF_E_N64_MERGE, &at, 0, axis_name[0], NIFF_NONE,
                          "%llu of %u vertices fall on another distinct one at 1/%g = %g "
                          "(vtx[%u] and vtx[%u], %g apart, both become s16 (%d, %d, %d)); %s",
                          (unsigned long long)merged, n, s->scale, 1.0 / s->scale, first_a, first_b,
                          d, quantise(p->x_coordinate, s->scale),
                          quantise(p->y_coordinate, s->scale), quantise(p->z_coordinate, s->scale),
                          apart ? "a larger scale keeps them apart"
                                : "closer than any scale that fits the model keeps apart");
    }
done:
    niffi_free(s->a, rec);
    niffi_free(s->a, id);
    niffi_free(s->a, idx);
}

static void positions(n64 *s)
{
    const niff_file *f = s->f;
    niff_n64_budget *b = s->b;
    double limit = NIFFI_N64_S16_MAX / s->scale, finest = INFINITY;
    for (uint32_t g = 0; g < f->vtx_list.vtx_group_num; g++) {
        const niff_vtx_group *vg = &f->vtx_list.vtx_group[g];
        for (uint32_t j = 0; j < vg->vtx_num; j++)
            for (int k = 0; k < 3; k++) {
                double c = fabs((double)vtx_coord(&vg->vtx[j], k));
                if (c > b->extent && isfinite(c)) b->extent = c;
            }
    }
    for (uint32_t g = 0; g < f->vtx_list.vtx_group_num; g++) {
        const niff_vtx_group *vg = &f->vtx_list.vtx_group[g];
        double d = finest_of(s, vg->vtx, vg->vtx_num, b->extent * 1e-6);
        if (d < finest) finest = d;
    }
    b->finest = isfinite(finest) ? finest : 0;
    b->scale_min = b->finest > 0 ? 1.0 / b->finest : 0;
    b->scale_max = b->extent > 0 ? NIFFI_N64_S16_MAX / b->extent : 0;
    for (uint32_t g = 0; g < f->vtx_list.vtx_group_num; g++) {
        const niff_vtx_group *vg = &f->vtx_list.vtx_group[g];
        uint64_t out = 0;
        uint32_t first = 0;
        int axis = 0;
        for (uint32_t j = 0; j < vg->vtx_num; j++)
            for (int k = 0; k < 3; k++)
                if (fabs((double)vtx_coord(&vg->vtx[j], k)) > limit) {
                    if (out++ == 0) {
                        first = j;
                        axis = k;
                    }
                }
        b->outside += out;
        if (out && s->c) {
            niffi_at at;
            vtx_at(s, &at, g, first);
            char fit[96];
            if (b->scale_min > b->scale_max)
                snprintf(fit, sizeof fit, "no scale keeps both the extent and the detail %g",
                         b->finest);
            else if (b->scale_min > 0)
                snprintf(fit, sizeof fit, "scales %g to %g fit the model above its detail %g",
                         b->scale_min, b->scale_max, b->finest);
            else
                snprintf(fit, sizeof fit, "scales up to %g fit the model", b->scale_max);
            niffi_check_field(s->c, NIFF_E_N64_S16_RANGE, &at, (size_t)(4 * axis), axis_name[axis],
                              NIFF_NONE,
                              "%g is beyond +-%g (s16 at scale %g); %llu coordinates of this "
                              "group are; %s",
                              (double)vtx_coord(&vg->vtx[first], axis), limit, s->scale,
                              (unsigned long long)out, fit);
        }
        merges_of(s, g);
    }
}

/* ---- meshes: vertices, loads, display lists ---------------------------------------- */

static void add_mesh(n64 *s, uint32_t kind, uint32_t index, const uint32_t *rec, uint32_t k,
                     uint32_t tri_num)
{
    niff_n64_budget *b = s->b;
    niff_n64_mesh *m = &b->mesh[b->mesh_num++];
    memset(m, 0, sizeof *m);
    m->kind = kind;
    m->index = index;
    m->triangles = tri_num;
    if (tri_num == 0) return;
    uint32_t *id = niffi_malloc(s->a, 3 * (size_t)tri_num * sizeof *id);
    niffi_n64_batch *batch = niffi_malloc(s->a, (size_t)tri_num * sizeof *batch);
    if (!id || !batch) {
        s->oom = 1;
        goto done;
    }
    uint32_t num = niffi_distinct_ids(s->a, rec, 3 * tri_num, k, id);
    if (num == UINT32_MAX) {
        s->oom = 1;
        goto done;
    }
    niffi_n64_loads l;
    niffi_n64_batches(id, tri_num, s->cache, batch, NULL, &l);
    m->vertices = num;
    m->loads = l.batches;
    m->vertices_loaded = l.vertices;
    b->loads += l.batches;
    b->vertices_loaded += l.vertices;
    uint64_t cmds = 1 + (uint64_t)tri_num;
    for (uint32_t i = 0; i < l.batches; i++) cmds += niffi_n64_vtx_commands(batch[i].vtx_num, 0);
    b->dl_commands += cmds;
done:
    niffi_free(s->a, id);
    niffi_free(s->a, batch);
}

static void meshes(n64 *s)
{
    const niff_file *f = s->f;
    size_t total = (size_t)f->tri_list.tri_group_num + f->envelope_list.envelope_num +
                   f->cluster_list.cluster_shape_num;
    s->b->mesh = total ? niffi_calloc(s->a, total, sizeof *s->b->mesh) : NULL;
    if (total && !s->b->mesh) {
        s->oom = 1;
        return;
    }
    for (uint32_t g = 0; g < f->tri_list.tri_group_num && !s->oom; g++) {
        const niff_tri_group *tg = &f->tri_list.tri_group[g];
        uint32_t *rec = niffi_malloc(s->a, 12 * (size_t)tg->tri_num * sizeof *rec);
        if (!rec && tg->tri_num) {
            s->oom = 1;
            break;
        }
        for (uint32_t t = 0; t < tg->tri_num; t++) {
            const niff_tri *tr = &tg->tri[t];
            const uint32_t w[12] = {
                tr->vtx_index0, tr->st_index0, tr->vtx_nv_index0, tr->vtx_color_index0,
                tr->vtx_index1, tr->st_index1, tr->vtx_nv_index1, tr->vtx_color_index1,
                tr->vtx_index2, tr->st_index2, tr->vtx_nv_index2, tr->vtx_color_index2};
            memcpy(rec + 12 * (size_t)t, w, sizeof w);
        }
        add_mesh(s, NIFF_TAG_TRI_GROUP, g, rec, 4, tg->tri_num);
        niffi_free(s->a, rec);
    }
    for (uint32_t e = 0; e < f->envelope_list.envelope_num && !s->oom; e++) {
        const niff_envelope *en = &f->envelope_list.envelope[e];
        uint32_t n = en->envelope_tri_num;
        uint32_t *rec = niffi_malloc(s->a, 21 * (size_t)n * sizeof *rec);
        if (!rec && n) {
            s->oom = 1;
            break;
        }
        for (uint32_t t = 0; t < n; t++)
            for (int c = 0; c < 3; c++) {
                const niff_envelope_vtx *v = &en->envelope_tri[t].envelope_vtx[c];
                uint32_t *r = rec + 7 * (3 * (size_t)t + (size_t)c);
                r[0] = v->kind_of_envelope_part;
                r[1] = v->envelope_part_index;
                r[2] = v->vtx_index;
                r[3] = v->st_index;
                r[4] = v->vtx_nv_index;
                r[5] = v->vtx_color_index;
                r[6] = v->weight_index;
            }
        add_mesh(s, NIFF_TAG_ENVELOPE, e, rec, 7, n);
        niffi_free(s->a, rec);
    }
    for (uint32_t e = 0; e < f->cluster_list.cluster_shape_num && !s->oom; e++) {
        const niff_cluster_shape *cs = &f->cluster_list.cluster_shape[e];
        uint32_t n = cs->cluster_tri_num;
        uint32_t *rec = niffi_malloc(s->a, 18 * (size_t)n * sizeof *rec);
        if (!rec && n) {
            s->oom = 1;
            break;
        }
        for (uint32_t t = 0; t < n; t++)
            for (int c = 0; c < 3; c++) {
                const niff_cluster_vtx *v = &cs->cluster_tri[t].cluster_vtx[c];
                uint32_t *r = rec + 6 * (3 * (size_t)t + (size_t)c);
                r[0] = v->kind_of_cluster;
                r[1] = v->cluster_index;
                r[2] = v->vtx_index;
                r[3] = v->st_index;
                r[4] = v->vtx_nv_index;
                r[5] = v->vtx_color_index;
            }
        add_mesh(s, NIFF_TAG_CLUSTER_SHAPE, e, rec, 6, n);
        niffi_free(s->a, rec);
    }
}

/* ---- textures --------------------------------------------------------------------- */

/* The tile niff2nvf loads: the largest tex_tile_width x tex_tile_height
 * (the image's size when a tile size is 0). */
static void tile_size(const niff_tex *t, uint32_t *w, uint32_t *h)
{
    const niff_tex_data_area *d = &t->tex_data_area;
    *w = *h = 0;
    for (uint32_t k = 0; k < d->tex_tile_scale_num; k++) {
        if (d->tex_tile_width && d->tex_tile_width[k] > *w) *w = d->tex_tile_width[k];
        if (d->tex_tile_height && d->tex_tile_height[k] > *h) *h = d->tex_tile_height[k];
    }
    if (*w == 0) *w = d->tex_img_width;
    if (*h == 0) *h = d->tex_img_height;
}

/* A size that fits `budget` at `bits` a texel: each side the power of two at
 * or below it, then the longer side halved until it fits. */
static void fitting_size(uint32_t w, uint32_t h, uint32_t tex_type, uint32_t budget, uint32_t *fw,
                         uint32_t *fh)
{
    uint32_t x = 1, y = 1;
    while (x <= w / 2) x *= 2;
    while (y <= h / 2) y *= 2;
    while (niffi_n64_texel_bytes(tex_type, x, y) > budget && (x > 1 || y > 1)) {
        if (x >= y)
            x /= 2;
        else
            y /= 2;
    }
    *fw = x;
    *fh = y;
}

static uint32_t distinct_colours(n64 *s, const niff_tex_img *img, uint32_t stop)
{
    size_t n = img->tex_img_data.size / 4;
    if (n == 0 || n > UINT32_MAX / 4) return 0;
    uint32_t *px = niffi_malloc(s->a, n * sizeof *px);
    uint32_t *id = niffi_malloc(s->a, n * sizeof *id);
    uint32_t num = 0;
    if (px && id) {
        const uint8_t *p = img->tex_img_data.data;
        for (size_t i = 0; i < n; i++)
            px[i] = (uint32_t)p[4 * i] << 24 | (uint32_t)p[4 * i + 1] << 16 |
                    (uint32_t)p[4 * i + 2] << 8 | p[4 * i + 3];
        num = niffi_distinct_ids(s->a, px, (uint32_t)n, 1, id);
        if (num == UINT32_MAX) {
            s->oom = 1;
            num = 0;
        }
    } else {
        s->oom = 1;
    }
    (void)stop;
    niffi_free(s->a, px);
    niffi_free(s->a, id);
    return num;
}

static void textures(n64 *s)
{
    const niff_file *f = s->f;
    for (uint32_t i = 0; i < f->tex_list.tex_num; i++) {
        const niff_tex *t = &f->tex_list.tex[i];
        const niff_tex_data_area *d = &t->tex_data_area;
        uint32_t form = t->tex_type & NIFFI_TEX_FORM_MASK;
        unsigned bits = niffi_n64_texel_bits(t->tex_type);
        int ci = form == NIFFI_TEX_FORM_CI;
        niffi_at at;
        niffi_at_set(&at, &niffi_t_tex, t, NULL, "TexList.tex", i);
        /* what the images take in RDRAM, each TexImg of the Tex once */
        for (uint32_t k = 0; k < d->tex_tile_img_num && d->tex_tile_img_index; k++) {
            uint32_t img = d->tex_tile_img_index[k], seen = 0;
            for (uint32_t j = 0; j < k && !seen; j++) seen = d->tex_tile_img_index[j] == img;
            if (seen || img >= f->tex_img_list.tex_img_num) continue;
            s->b->texture_bytes +=
                niffi_n64_texel_bytes(t->tex_type, d->tex_img_width, d->tex_img_height);
            if (ci)
                s->b->texture_bytes +=
                    bits == 4 ? 2u * NIFFI_N64_CI4_COLORS : 2u * NIFFI_N64_CI8_COLORS;
        }
        if (!s->c) continue;
        if (form == NIFFI_TEX_FORM_YUV) {
            niffi_check_field(s->c, NIFF_E_N64_YUV, &at, NIFFI_F(niff_tex, tex_type), NIFF_NONE,
                              "0x%x is a YUV texture: niff2nvf stops (not supported); use RGBA16 "
                              "or CI8",
                              t->tex_type);
            continue;
        }
        if (bits == 0) continue;
        uint32_t w, h;
        tile_size(t, &w, &h);
        uint32_t budget = niffi_n64_tmem_budget(t->tex_type, t->use_color_palette);
        uint64_t bytes = niffi_n64_texel_bytes(t->tex_type, w, h);
        if (bytes > budget) {
            uint32_t fw, fh;
            fitting_size(w, h, t->tex_type, budget, &fw, &fh);
            niffi_check_field(s->c, NIFF_E_N64_TMEM, &at, NIFFI_F(niff_tex, tex_type), NIFF_NONE,
                              "%ux%u texels at %u bits need %llu bytes of TMEM, more than %u%s; "
                              "%ux%u fits (niff2nvf splits the texture per triangle otherwise)",
                              w, h, bits, (unsigned long long)bytes, budget,
                              budget < NIFFI_N64_TMEM_BYTES ? " (the palette takes half)" : "", fw,
                              fh);
        }
        int clamp_s = (t->tex_wrap_s & 0x1u) && !(t->tex_wrap_s & 0x2u);
        int clamp_t = (t->tex_wrap_t & 0x100u) && !(t->tex_wrap_t & 0x200u);
        if ((!clamp_s && !niffi_n64_pow2(w)) || (!clamp_t && !niffi_n64_pow2(h)))
            niffi_check_field(s->c, NIFF_E_N64_TEX_POW2, &at,
                              !clamp_s && !niffi_n64_pow2(w) ? offsetof(niff_tex, tex_wrap_s)
                                                             : offsetof(niff_tex, tex_wrap_t),
                              !clamp_s && !niffi_n64_pow2(w) ? "tex_wrap_s" : "tex_wrap_t",
                              NIFF_NONE,
                              "a wrapped or mirrored %ux%u texture: the tile mask needs a power "
                              "of two on each repeating side (niff2nvf pads or resamples it)",
                              w, h);
        if (ci && (bits == 4 || bits == 8) && d->tex_tile_img_index) {
            uint32_t entries = bits == 4 ? NIFFI_N64_CI4_COLORS : NIFFI_N64_CI8_COLORS;
            for (uint32_t k = 0; k < d->tex_tile_img_num; k++) {
                uint32_t img = d->tex_tile_img_index[k];
                if (img >= f->tex_img_list.tex_img_num) continue;
                uint32_t n = distinct_colours(s, &f->tex_img_list.tex_img[img], entries);
                if (n > entries) {
                    niffi_check_field(
                        s->c, NIFF_E_N64_PALETTE_COLORS, &at, NIFFI_F(niff_tex, tex_type),
                        NIFF_NONE,
                        "TexImg %u has %u colours, more than the %u entries of a CI%u palette: "
                        "niff2nvf reduces them to similar colours (and stops with -noreduct)",
                        img, n, entries, bits);
                    break;
                }
            }
        }
    }
}

/* CiImgs (colour-index images, NIFF 2.0): their texels share TMEM with the
 * palette, so 2048 bytes at ci_img_pixel_depth 4 or 8 bits. */
static void ci_images(n64 *s)
{
    const niff_file *f = s->f;
    for (uint32_t i = 0; i < f->ci_img_list.ci_img_num; i++) {
        const niff_ci_img *e = &f->ci_img_list.ci_img[i];
        uint32_t depth = e->ci_img_pixel_depth == 4 ? NIFFI_TEX_DEPTH_4 : NIFFI_TEX_DEPTH_8;
        uint32_t type = NIFFI_TEX_FORM_CI | depth;
        uint64_t bytes = niffi_n64_texel_bytes(type, e->ci_img_width, e->ci_img_height);
        s->b->texture_bytes += bytes;
        if (!s->c || bytes <= NIFFI_N64_TMEM_PALETTE_BYTES) continue;
        uint32_t fw, fh;
        fitting_size(e->ci_img_width, e->ci_img_height, type, NIFFI_N64_TMEM_PALETTE_BYTES, &fw,
                     &fh);
        niffi_at at;
        niffi_at_set(&at, &niffi_t_ci_img, e, NULL, "CiImgList.ci_img", i);
        niffi_check_field(s->c, NIFF_E_N64_TMEM, &at, NIFFI_F(niff_ci_img, ci_img_width), NIFF_NONE,
                          "%ux%u texels at %u bits need %llu bytes of TMEM, more than %u (the "
                          "palette takes half); %ux%u fits",
                          e->ci_img_width, e->ci_img_height, niffi_n64_texel_bits(type),
                          (unsigned long long)bytes, NIFFI_N64_TMEM_PALETTE_BYTES, fw, fh);
    }
}

/* ---- scene ------------------------------------------------------------------------ */

static void scene(n64 *s)
{
    const niff_file *f = s->f;
    if (f->external_name_list.external_name_num > 0) {
        niffi_check_add(s->c, NIFF_E_N64_EXTERNAL, 1, f->external_name_list.offset,
                        "ExternalNameList",
                        "%u external names: niff2nvf resolves no reference into another file, "
                        "so what they name is missing from the NVF",
                        f->external_name_list.external_name_num);
    }
    for (uint32_t i = 0; i < f->light_list.light_num; i++) {
        const niff_light *l = &f->light_list.light[i];
        if (l->dir_light_num != 0 || l->ambient_r != 0 || l->ambient_g != 0 || l->ambient_b != 0)
            continue;
        niffi_at at;
        niffi_at_set(&at, &niffi_t_light, l, NULL, "LightList.light", i);
        niffi_check_field(s->c, NIFF_E_N64_DARK_LIGHT, &at, NIFFI_F(niff_light, ambient_r),
                          NIFF_NONE,
                          "ambient 0, 0, 0 and no DirLight: niff2nvf drops this light (what it "
                          "lit would be black)");
    }
}

/* ---- entry points ------------------------------------------------------------------ */

static int setup(n64 *s, const niff_file *f, const niff_n64_opts *o, const niff_allocator *a,
                 niff_n64_budget *b, niff_error *err)
{
    memset(b, 0, sizeof *b);
    memset(s, 0, sizeof *s);
    s->f = f;
    s->a = a;
    s->b = b;
    s->scale = o && o->scale != 0 ? o->scale : NIFFI_N64_SCALE_DEFAULT;
    s->cache = o && o->cache ? o->cache : NIFFI_N64_VTX_CACHE_DEFAULT;
    s->budget_percent =
        o && o->budget_percent ? o->budget_percent : NIFFI_N64_BUDGET_PERCENT_DEFAULT;
    b->allocator_ = niffi_allocator_of(a);
    s->a = &b->allocator_;
    if (!f || !(s->scale > 0) || !isfinite(s->scale) || s->cache < NIFFI_N64_VTX_CACHE_MIN ||
        s->cache > NIFFI_N64_VTX_CACHE_MAX || s->budget_percent > 100) {
        niffi_error_set(err, NIFF_E_INVALID_ARGUMENT, 0, 0, "", "%s",
                        !f ? "no model"
                           : "N64 options out of range (scale > 0, cache 3..1024, budget 1..100)");
        return -1;
    }
    b->scale = (float)s->scale;
    b->cache = s->cache;
    b->rdram_bytes = NIFFI_N64_RDRAM_BYTES;
    return 0;
}

static void figures(n64 *s)
{
    niff_n64_budget *b = s->b;
    positions(s);
    meshes(s);
    textures(s);
    ci_images(s);
    b->vtx_bytes = b->vertices_loaded * NIFFI_N64_VTX_BYTES;
    b->dl_bytes = b->dl_commands * NIFFI_N64_DL_CMD_BYTES;
    b->bytes = b->vtx_bytes + b->dl_bytes + b->texture_bytes;
}

int niff_n64_budget_of(const niff_file *file, const niff_n64_opts *opts,
                       const niff_allocator *alloc, niff_n64_budget *out, niff_error *err)
{
    n64 s;
    if (setup(&s, file, opts, alloc, out, err) != 0) return -1;
    figures(&s);
    if (s.oom) {
        niff_n64_budget_free(out);
        niffi_error_set(err, NIFF_E_OUT_OF_MEMORY, 0, 0, "", "out of memory");
        return -1;
    }
    return 0;
}

void niff_n64_budget_free(niff_n64_budget *b)
{
    if (!b) return;
    niff_allocator a = b->allocator_;
    niffi_free(&a, b->mesh);
    memset(b, 0, sizeof *b);
}

void niffi_check_n64(niffi_check *c, const niff_n64_opts *o)
{
    n64 s;
    niff_n64_budget b;
    niff_error err;
    if (setup(&s, c->f, o, c->alloc, &b, &err) != 0) {
        niffi_check_add_error(c, &err);
        return;
    }
    s.c = c;
    figures(&s);
    if (!s.oom) scene(&s);
    uint64_t budget = (uint64_t)NIFFI_N64_RDRAM_BYTES * s.budget_percent / 100;
    if (!s.oom && b.bytes > budget)
        niffi_check_add(c, NIFF_E_N64_RDRAM, 0, 0, "",
                        "%llu bytes (Vtx %llu, display lists %llu, textures %llu) are more than "
                        "%u%% of the N64's 4 MB RDRAM, which also holds code, frame buffers and "
                        "the z-buffer",
                        (unsigned long long)b.bytes, (unsigned long long)b.vtx_bytes,
                        (unsigned long long)b.dl_bytes, (unsigned long long)b.texture_bytes,
                        s.budget_percent);
    if (s.oom) c->oom = 1;
    niff_n64_budget_free(&b);
}
