/* Textures for the N64 (niff_n64_fit, docs/n64.md): each TexImg a Tex shows
 * becomes a power-of-two image that fits TMEM in RGBA16 (2048 texels), CI8
 * (2048 texels, 256 colours) or CI4 (4096 texels, 16 colours). With
 * NIFF_N64_TEX_AUTO each candidate is made and compared with the source
 * (scaled back up to the source's size): the smallest RMS difference wins.
 * A CI image is stored with its quantised colours (at most 16 / 256 of
 * them), so niff2nvf's palette holds them exactly; the TexImg stays
 * RGBA8888 (R17). */
#include <math.h>
#include <string.h>

#include "import/n64_internal.h"
#include "rules/n64.h"
#include "util/alloc.h"
#include "util/arena.h"
#include "util/error.h"

typedef struct image {
    uint32_t w, h;
    uint8_t *px; /* RGBA8888 */
} image;

/* Bilinear sample at (x, y) in pixel units (pixel centres at +0.5), edges
 * clamped; out gets 4 channels. */
static void sample(const image *im, double x, double y, double out[4])
{
    double fx = x - 0.5, fy = y - 0.5;
    double x0 = floor(fx), y0 = floor(fy), ax = fx - x0, ay = fy - y0;
    long xi[2] = {(long)x0, (long)x0 + 1}, yi[2] = {(long)y0, (long)y0 + 1};
    for (int i = 0; i < 2; i++) {
        if (xi[i] < 0) xi[i] = 0;
        if (xi[i] >= (long)im->w) xi[i] = (long)im->w - 1;
        if (yi[i] < 0) yi[i] = 0;
        if (yi[i] >= (long)im->h) yi[i] = (long)im->h - 1;
    }
    for (int c = 0; c < 4; c++) {
        double p00 = im->px[4 * ((size_t)yi[0] * im->w + (size_t)xi[0]) + (size_t)c];
        double p10 = im->px[4 * ((size_t)yi[0] * im->w + (size_t)xi[1]) + (size_t)c];
        double p01 = im->px[4 * ((size_t)yi[1] * im->w + (size_t)xi[0]) + (size_t)c];
        double p11 = im->px[4 * ((size_t)yi[1] * im->w + (size_t)xi[1]) + (size_t)c];
        out[c] = (p00 * (1 - ax) + p10 * ax) * (1 - ay) + (p01 * (1 - ax) + p11 * ax) * ay;
    }
}

static uint8_t byte_of(double v)
{
    return (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v + 0.5);
}

/* src resampled to w x h: each texel the mean of k x k bilinear samples over
 * its footprint (k = the reduction, at least 1). */
static void resample(const image *src, image *dst)
{
    double sx = (double)src->w / dst->w, sy = (double)src->h / dst->h;
    uint32_t kx = (uint32_t)ceil(sx), ky = (uint32_t)ceil(sy);
    if (kx < 1) kx = 1;
    if (ky < 1) ky = 1;
    for (uint32_t y = 0; y < dst->h; y++)
        for (uint32_t x = 0; x < dst->w; x++) {
            double acc[4] = {0, 0, 0, 0}, s[4];
            for (uint32_t j = 0; j < ky; j++)
                for (uint32_t i = 0; i < kx; i++) {
                    sample(src, (x + (i + 0.5) / kx) * sx, (y + (j + 0.5) / ky) * sy, s);
                    for (int c = 0; c < 4; c++) acc[c] += s[c];
                }
            for (int c = 0; c < 4; c++)
                dst->px[4 * ((size_t)y * dst->w + x) + (size_t)c] = byte_of(acc[c] / (kx * ky));
        }
}

/* RGBA5551 as the N64 shows it, widened back to 8 bits. */
static void to_5551(const uint8_t in[4], uint8_t out[4])
{
    for (int c = 0; c < 3; c++) {
        unsigned v = (in[c] * 31u + 127u) / 255u;
        out[c] = (uint8_t)((v << 3) | (v >> 2));
    }
    out[3] = in[3] >= 128 ? 255 : 0;
}

/* ---- palette: median cut, then a few k-means steps --------------------------------- */

typedef struct box {
    uint32_t first, num; /* into the pixel order */
} box;

static uint32_t quantise(image *im, uint32_t colours, const niff_allocator *a, int *oom)
{
    size_t n = (size_t)im->w * im->h;
    uint32_t *ord = niffi_malloc(a, n * sizeof *ord);
    box *bx = niffi_malloc(a, colours * sizeof *bx);
    double *pal = niffi_malloc(a, 4 * (size_t)colours * sizeof *pal);
    double *sum = niffi_malloc(a, 5 * (size_t)colours * sizeof *sum);
    uint32_t *of = niffi_malloc(a, n * sizeof *of);
    uint32_t nb = 0;
    if (!ord || !bx || !pal || !sum || !of) {
        *oom = 1;
        goto done;
    }
    for (size_t i = 0; i < n; i++) ord[i] = (uint32_t)i;
    bx[nb++] = (box){0, (uint32_t)n};
    while (nb < colours) {
        /* the box with the widest channel range */
        uint32_t best = UINT32_MAX;
        int best_c = 0, best_range = 0;
        for (uint32_t b = 0; b < nb; b++) {
            if (bx[b].num < 2) continue;
            for (int c = 0; c < 4; c++) {
                int lo = 255, hi = 0;
                for (uint32_t i = 0; i < bx[b].num; i++) {
                    int v = im->px[4 * (size_t)ord[bx[b].first + i] + (size_t)c];
                    if (v < lo) lo = v;
                    if (v > hi) hi = v;
                }
                if (hi - lo > best_range) {
                    best_range = hi - lo;
                    best = b;
                    best_c = c;
                }
            }
        }
        if (best == UINT32_MAX) break; /* every box is one colour */
        /* counting sort of the box by that channel, split at the median */
        box *B = &bx[best];
        uint32_t count[256] = {0};
        for (uint32_t i = 0; i < B->num; i++)
            count[im->px[4 * (size_t)ord[B->first + i] + (size_t)best_c]]++;
        uint32_t pos[256], p = 0;
        for (int v = 0; v < 256; v++) {
            pos[v] = p;
            p += count[v];
        }
        for (uint32_t i = 0; i < B->num; i++) {
            uint32_t px = ord[B->first + i];
            of[pos[im->px[4 * (size_t)px + (size_t)best_c]]++] = px;
        }
        memcpy(ord + B->first, of, B->num * sizeof *ord);
        /* split where the value changes nearest the middle */
        uint32_t half = B->num / 2, cut = half;
        const uint8_t *pv = im->px;
        while (cut > 0 && pv[4 * (size_t)ord[B->first + cut] + (size_t)best_c] ==
                              pv[4 * (size_t)ord[B->first + cut - 1] + (size_t)best_c])
            cut--;
        if (cut == 0) {
            cut = half;
            while (cut < B->num && pv[4 * (size_t)ord[B->first + cut] + (size_t)best_c] ==
                                       pv[4 * (size_t)ord[B->first + cut - 1] + (size_t)best_c])
                cut++;
        }
        bx[nb++] = (box){B->first + cut, B->num - cut};
        B->num = cut;
    }
    for (uint32_t b = 0; b < nb; b++) {
        double acc[4] = {0, 0, 0, 0};
        for (uint32_t i = 0; i < bx[b].num; i++)
            for (int c = 0; c < 4; c++)
                acc[c] += im->px[4 * (size_t)ord[bx[b].first + i] + (size_t)c];
        for (int c = 0; c < 4; c++) pal[4 * b + (size_t)c] = acc[c] / bx[b].num;
    }
    for (int step = 0; step < 4; step++) {
        memset(sum, 0, 5 * (size_t)nb * sizeof *sum);
        for (size_t i = 0; i < n; i++) {
            const uint8_t *q = im->px + 4 * i;
            double best = INFINITY;
            for (uint32_t b = 0; b < nb; b++) {
                double d = 0;
                for (int c = 0; c < 4; c++) {
                    double e = q[c] - pal[4 * b + (size_t)c];
                    d += e * e;
                }
                if (d < best) {
                    best = d;
                    of[i] = b;
                }
            }
            for (int c = 0; c < 4; c++) sum[5 * of[i] + (size_t)c] += q[c];
            sum[5 * of[i] + 4] += 1;
        }
        for (uint32_t b = 0; b < nb; b++)
            if (sum[5 * b + 4] > 0)
                for (int c = 0; c < 4; c++)
                    pal[4 * b + (size_t)c] = sum[5 * b + (size_t)c] / sum[5 * b + 4];
    }
    for (size_t i = 0; i < n; i++)
        for (int c = 0; c < 4; c++) im->px[4 * i + (size_t)c] = byte_of(pal[4 * of[i] + (size_t)c]);
done:
    niffi_free(a, ord);
    niffi_free(a, bx);
    niffi_free(a, pal);
    niffi_free(a, sum);
    niffi_free(a, of);
    return nb;
}

/* ---- candidates ------------------------------------------------------------------------ */

static uint32_t pow2_near(uint32_t v)
{
    uint32_t p = 1;
    while (p <= v / 2) p *= 2;
    return (v - p > 2 * p - v && p < 0x80000000u) ? 2 * p : p;
}

static uint32_t tex_type_of(uint32_t format)
{
    switch (format) {
    case NIFF_N64_TEX_CI8: return NIFFI_TEX_FORM_CI | NIFFI_TEX_DEPTH_8;
    case NIFF_N64_TEX_CI4: return NIFFI_TEX_FORM_CI | NIFFI_TEX_DEPTH_4;
    default: return NIFFI_TEX_FORM_RGBA | NIFFI_TEX_DEPTH_16;
    }
}

/* Power-of-two size near w x h within the format's TMEM. */
static void fit_size(uint32_t w, uint32_t h, uint32_t format, uint32_t *fw, uint32_t *fh)
{
    uint32_t t = tex_type_of(format);
    uint32_t budget = niffi_n64_tmem_budget(t, 0);
    uint32_t x = pow2_near(w), y = pow2_near(h);
    while (niffi_n64_texel_bytes(t, x, y) > budget && (x > 1 || y > 1)) {
        if (x >= y)
            x /= 2;
        else
            y /= 2;
    }
    *fw = x;
    *fh = y;
}

/* RMS per channel of the candidate, as shown (RGBA16 rounded to 5551) and
 * scaled back to the source's size, against the source. */
static double rms_of(const image *src, const image *cand, int rgba16)
{
    double acc = 0, s[4];
    double sx = (double)cand->w / src->w, sy = (double)cand->h / src->h;
    for (uint32_t y = 0; y < src->h; y++)
        for (uint32_t x = 0; x < src->w; x++) {
            sample(cand, (x + 0.5) * sx, (y + 0.5) * sy, s);
            uint8_t in[4], out[4];
            for (int c = 0; c < 4; c++) in[c] = byte_of(s[c]);
            if (rgba16)
                to_5551(in, out);
            else
                memcpy(out, in, 4);
            const uint8_t *p = src->px + 4 * ((size_t)y * src->w + x);
            for (int c = 0; c < 4; c++) acc += ((double)out[c] - p[c]) * ((double)out[c] - p[c]);
        }
    return sqrt(acc / (4.0 * src->w * src->h));
}

static uint32_t colours_in(const image *im)
{
    /* at most 4096 texels: a quadratic count is small */
    size_t n = (size_t)im->w * im->h;
    uint32_t num = 0;
    for (size_t i = 0; i < n; i++) {
        size_t j = 0;
        while (j < i && memcmp(im->px + 4 * j, im->px + 4 * i, 4) != 0) j++;
        num += j == i;
    }
    return num;
}

/* ---- the pass -------------------------------------------------------------------------- */

static int uses(const niff_tex *t, uint32_t img)
{
    const niff_tex_data_area *d = &t->tex_data_area;
    for (uint32_t k = 0; k < d->tex_tile_img_num && d->tex_tile_img_index; k++)
        if (d->tex_tile_img_index[k] == img) return 1;
    return 0;
}

static uint32_t scaled(uint32_t v, uint32_t to, uint32_t from)
{
    return from ? (uint32_t)(((uint64_t)v * to + from / 2) / from) : v;
}

int niffi_n64_fit_textures(niff_file *f, const niff_n64_fit_opts *o, niff_n64_fit_report *r,
                           niff_error *err)
{
    const niff_allocator *a = &o->allocator;
    for (uint32_t i = 0; i < f->tex_img_list.tex_img_num; i++) {
        niff_tex_img *ti = &f->tex_img_list.tex_img[i];
        niff_tex *first = NULL;
        uint32_t tex_num = 0;
        for (uint32_t t = 0; t < f->tex_list.tex_num; t++)
            if (uses(&f->tex_list.tex[t], i)) {
                if (!first) first = &f->tex_list.tex[t];
                tex_num++;
            }
        if (!first) continue;
        image src = {first->tex_data_area.tex_img_width, first->tex_data_area.tex_img_height,
                     ti->tex_img_data.data};
        if (src.w == 0 || src.h == 0 || (uint64_t)src.w * src.h * 4 != ti->tex_img_data.size)
            continue; /* not the whole image as pixels: left alone */
        uint32_t from = o->texture_format ? o->texture_format : NIFF_N64_TEX_RGBA16;
        uint32_t to = o->texture_format ? o->texture_format : NIFF_N64_TEX_CI4;
        image best = {0, 0, NULL};
        uint32_t best_format = 0;
        double best_rms = INFINITY;
        int oom = 0;
        for (uint32_t fm = from; fm <= to && !oom; fm++) {
            image c;
            fit_size(src.w, src.h, fm, &c.w, &c.h);
            c.px = niffi_malloc(a, 4 * (size_t)c.w * c.h);
            if (!c.px) {
                oom = 1;
                break;
            }
            resample(&src, &c);
            if (fm != NIFF_N64_TEX_RGBA16)
                quantise(&c, fm == NIFF_N64_TEX_CI8 ? NIFFI_N64_CI8_COLORS : NIFFI_N64_CI4_COLORS,
                         a, &oom);
            double e = rms_of(&src, &c, fm == NIFF_N64_TEX_RGBA16);
            if (e < best_rms) {
                niffi_free(a, best.px);
                best = c;
                best_rms = e;
                best_format = fm;
            } else {
                niffi_free(a, c.px);
            }
        }
        if (oom || !best.px) {
            niffi_free(a, best.px);
            niffi_error_set(err, NIFF_E_OUT_OF_MEMORY, 0, 0, "", "out of memory");
            return -1;
        }
        if (r->tex_num < NIFF_N64_FIT_TEX_MAX) {
            niff_n64_tex_fit *x = &r->tex[r->tex_num];
            x->tex_img = i;
            x->tex_num = tex_num;
            x->width = src.w;
            x->height = src.h;
            x->tex_type = first->tex_type;
            x->bytes = niffi_n64_texel_bytes(first->tex_type, src.w, src.h);
            x->new_width = best.w;
            x->new_height = best.h;
            x->new_tex_type = tex_type_of(best_format);
            x->new_bytes = niffi_n64_texel_bytes(x->new_tex_type, best.w, best.h);
            x->colours = colours_in(&best);
            x->rms = best_rms;
        }
        r->tex_num++;
        /* into the model: the pixels from its arena, every Tex showing them */
        uint8_t *px = niffi_alloc(f, 4 * (size_t)best.w * best.h);
        if (!px) {
            niffi_free(a, best.px);
            niffi_error_set(err, NIFF_E_OUT_OF_MEMORY, 0, 0, "", "out of memory");
            return -1;
        }
        memcpy(px, best.px, 4 * (size_t)best.w * best.h);
        niffi_free(a, best.px);
        ti->tex_img_data.data = px;
        ti->tex_img_data.size = 4 * best.w * best.h;
        for (uint32_t t = 0; t < f->tex_list.tex_num; t++) {
            niff_tex *x = &f->tex_list.tex[t];
            if (!uses(x, i)) continue;
            niff_tex_data_area *d = &x->tex_data_area;
            for (uint32_t k = 0; k < d->tex_tile_scale_num; k++) {
                d->tex_tile_width[k] = scaled(d->tex_tile_width[k], best.w, d->tex_img_width);
                d->tex_tile_height[k] = scaled(d->tex_tile_height[k], best.h, d->tex_img_height);
            }
            for (uint32_t k = 0; k < d->tex_tile_offset_num; k++) {
                d->tex_tile_offset_x[k] = scaled(d->tex_tile_offset_x[k], best.w, d->tex_img_width);
                d->tex_tile_offset_y[k] =
                    scaled(d->tex_tile_offset_y[k], best.h, d->tex_img_height);
            }
            d->tex_img_width = best.w;
            d->tex_img_height = best.h;
            x->tex_type = tex_type_of(best_format);
        }
    }
    return 0;
}
