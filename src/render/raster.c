/* Clipping, rasterisation and texture sampling (render_internal.h).
 *
 * A triangle is clipped in homogeneous coordinates against the six planes
 * of the view volume (so every corner left has w > 0 and lies in the
 * picture), its corners are snapped to 1/16 pixel, and a pixel is covered
 * when its centre is inside all three integer edge functions, with the
 * top-left rule on the edges (two triangles sharing an edge cover each
 * pixel on it once). Values between the corners are perspective-correct
 * (interpolated as value / w and 1 / w); depth is NDC z, less is nearer. */
#include <math.h>
#include <string.h>

#include "render/render_internal.h"

#define SUB      16 /* sub-pixel steps per pixel */
#define CLIP_MAX 9  /* a triangle clipped by 6 planes has at most 9 corners */

/* ------------------------------------------------------------ clipping */

static float plane_distance(const float c[4], int plane)
{
    /* w + x, w - x, w + y, w - y, w + z, w - z */
    float s = (plane & 1) ? -c[plane >> 1] : c[plane >> 1];
    return c[3] + s;
}

static void lerp_vertex(const niffi_rvertex *a, const niffi_rvertex *b, float t, niffi_rvertex *o)
{
    for (int k = 0; k < 4; k++) o->clip[k] = a->clip[k] + t * (b->clip[k] - a->clip[k]);
    for (int k = 0; k < NIFFI_VARY; k++) o->vary[k] = a->vary[k] + t * (b->vary[k] - a->vary[k]);
}

/* Sutherland-Hodgman against one plane: n corners in, the count out. */
static int clip_plane(const niffi_rvertex *in, int n, niffi_rvertex *out, int plane)
{
    int m = 0;
    for (int i = 0; i < n; i++) {
        const niffi_rvertex *a = &in[i], *b = &in[(i + 1) % n];
        float da = plane_distance(a->clip, plane), db = plane_distance(b->clip, plane);
        if (da >= 0) out[m++] = *a;
        if ((da >= 0) != (db >= 0)) lerp_vertex(a, b, da / (da - db), &out[m++]);
    }
    return m;
}

/* ------------------------------------------------------------ textures */

static int32_t wrap(int32_t i, int32_t n, uint32_t mode)
{
    if (mode == NIFF_VIEW_WRAP_CLAMP) return i < 0 ? 0 : i >= n ? n - 1 : i;
    if (mode == NIFF_VIEW_WRAP_MIRROR) {
        int32_t m = i % (2 * n);
        if (m < 0) m += 2 * n;
        return m < n ? m : 2 * n - 1 - m;
    }
    int32_t m = i % n;
    return m < 0 ? m + n : m;
}

/* A texel coordinate as an integer that cannot overflow. */
static float bounded(float v)
{
    if (!(v > -1e6f)) return -1e6f; /* NaN too */
    return v < 1e6f ? v : 1e6f;
}

static void texel(const niff_view_image *im, int32_t x, int32_t y, float out[4])
{
    const uint8_t *p = &im->rgba[4 * ((size_t)y * im->width + (size_t)x)];
    for (int k = 0; k < 4; k++) out[k] = p[k] * (1.0f / 255.0f);
}

/* The texture at S/T (s, t): column s * width, row (1 - t) * height. */
static void sample(const niffi_rstate *st, float s, float t, float out[4])
{
    const niff_view_image *im = st->image;
    int32_t w = (int32_t)im->width, h = (int32_t)im->height;
    float u = bounded(s * (float)w), v = bounded((1.0f - t) * (float)h);
    if (st->filter == NIFF_VIEW_FILTER_NEAREST) {
        texel(im, wrap((int32_t)floorf(u), w, st->wrap_s), wrap((int32_t)floorf(v), h, st->wrap_t),
              out);
        return;
    }
    u -= 0.5f;
    v -= 0.5f;
    float fu = floorf(u), fv = floorf(v), au = u - fu, av = v - fv;
    int32_t x0 = wrap((int32_t)fu, w, st->wrap_s), x1 = wrap((int32_t)fu + 1, w, st->wrap_s);
    int32_t y0 = wrap((int32_t)fv, h, st->wrap_t), y1 = wrap((int32_t)fv + 1, h, st->wrap_t);
    float c00[4], c10[4], c01[4], c11[4];
    texel(im, x0, y0, c00);
    texel(im, x1, y0, c10);
    texel(im, x0, y1, c01);
    texel(im, x1, y1, c11);
    for (int k = 0; k < 4; k++) {
        float top = c00[k] + au * (c10[k] - c00[k]), bottom = c01[k] + au * (c11[k] - c01[k]);
        out[k] = top + av * (bottom - top);
    }
}

/* ------------------------------------------------------------ pixels */

static uint8_t byte_of(float c)
{
    if (!(c > 0)) return 0;
    if (c >= 1) return 255;
    return (uint8_t)(c * 255.0f + 0.5f);
}

typedef struct screen_vertex {
    int64_t x, y; /* 1/16 pixel, y down */
    float z, inv_w;
    float vary[NIFFI_VARY]; /* value / w */
} screen_vertex;

static int top_left(const screen_vertex *a, const screen_vertex *b)
{
    int64_t dx = b->x - a->x, dy = b->y - a->y;
    return (dy == 0 && dx > 0) || dy < 0;
}

static void shade_pixel(niffi_target *t, size_t at, const float vary[NIFFI_VARY],
                        const niffi_rstate *st)
{
    float c[4] = {vary[0], vary[1], vary[2], vary[3]};
    if (st->image) {
        float tx[4];
        sample(st, vary[4], vary[5], tx);
        for (int k = 0; k < 4; k++) c[k] *= tx[k];
    }
    uint8_t *p = &t->rgba[4 * at];
    if (st->alpha_mode == NIFF_VIEW_ALPHA_BLEND) {
        float a = c[3] > 0 ? (c[3] < 1 ? c[3] : 1) : 0;
        for (int k = 0; k < 3; k++) {
            float d = p[k] * (1.0f / 255.0f);
            p[k] = byte_of(c[k] * a + d * (1 - a));
        }
        p[3] = byte_of(a + p[3] * (1.0f / 255.0f) * (1 - a));
    } else {
        for (int k = 0; k < 3; k++) p[k] = byte_of(c[k]);
        p[3] = 255;
    }
    t->drawn[at] = 1;
}

/* One clipped, snapped triangle with a positive area (a, b, c clockwise on
 * the screen, y down). */
static void fill(niffi_target *t, const screen_vertex *v0, const screen_vertex *v1,
                 const screen_vertex *v2, int64_t area, const niffi_rstate *st)
{
    int64_t minx = v0->x, maxx = v0->x, miny = v0->y, maxy = v0->y;
    const screen_vertex *v[3] = {v0, v1, v2};
    for (int k = 1; k < 3; k++) {
        if (v[k]->x < minx) minx = v[k]->x;
        if (v[k]->x > maxx) maxx = v[k]->x;
        if (v[k]->y < miny) miny = v[k]->y;
        if (v[k]->y > maxy) maxy = v[k]->y;
    }
    /* pixel px's centre is at SUB * px + SUB / 2 */
    int64_t px0 = (minx - SUB / 2 + SUB - 1) / SUB, px1 = (maxx - SUB / 2) / SUB;
    int64_t py0 = (miny - SUB / 2 + SUB - 1) / SUB, py1 = (maxy - SUB / 2) / SUB;
    if (minx - SUB / 2 < 0) px0 = 0;
    if (miny - SUB / 2 < 0) py0 = 0;
    if (px1 >= (int64_t)t->width) px1 = (int64_t)t->width - 1;
    if (py1 >= (int64_t)t->height) py1 = (int64_t)t->height - 1;
    if (px0 > px1 || py0 > py1) return;
    /* edge i is opposite corner i; e_i(corner i) = area */
    const screen_vertex *ea[3] = {v1, v2, v0}, *eb[3] = {v2, v0, v1};
    int64_t dx[3], dy[3], row[3];
    int bias[3];
    int64_t cx = SUB * px0 + SUB / 2, cy = SUB * py0 + SUB / 2;
    for (int i = 0; i < 3; i++) {
        dx[i] = eb[i]->x - ea[i]->x;
        dy[i] = eb[i]->y - ea[i]->y;
        row[i] = dx[i] * (cy - ea[i]->y) - dy[i] * (cx - ea[i]->x);
        bias[i] = top_left(ea[i], eb[i]) ? 0 : -1; /* e + bias >= 0 */
    }
    float inv_area = (float)(1.0 / (double)area);
    for (int64_t py = py0; py <= py1; py++) {
        int64_t e[3] = {row[0], row[1], row[2]};
        for (int64_t px = px0; px <= px1; px++) {
            if (e[0] + bias[0] >= 0 && e[1] + bias[1] >= 0 && e[2] + bias[2] >= 0) {
                float b0 = (float)e[0] * inv_area, b1 = (float)e[1] * inv_area;
                float b2 = (float)e[2] * inv_area;
                float z = b0 * v0->z + b1 * v1->z + b2 * v2->z;
                size_t at = (size_t)py * t->width + (size_t)px;
                if (z < t->depth[at]) {
                    float q = b0 * v0->inv_w + b1 * v1->inv_w + b2 * v2->inv_w, vary[NIFFI_VARY];
                    for (int k = 0; k < NIFFI_VARY; k++)
                        vary[k] = (b0 * v0->vary[k] + b1 * v1->vary[k] + b2 * v2->vary[k]) / q;
                    int keep = 1;
                    if (st->alpha_mode == NIFF_VIEW_ALPHA_MASK) {
                        float a = vary[3];
                        if (st->image) {
                            float tx[4];
                            sample(st, vary[4], vary[5], tx);
                            a *= tx[3];
                        }
                        keep = a >= 0.5f;
                    }
                    if (keep) {
                        shade_pixel(t, at, vary, st);
                        if (st->alpha_mode != NIFF_VIEW_ALPHA_BLEND) t->depth[at] = z;
                    }
                }
            }
            for (int i = 0; i < 3; i++) e[i] -= dy[i] * SUB;
        }
        for (int i = 0; i < 3; i++) row[i] += dx[i] * SUB;
    }
}

static void to_screen(const niffi_target *t, const niffi_rvertex *in, screen_vertex *o)
{
    float iw = 1.0f / in->clip[3];
    float sx = (in->clip[0] * iw * 0.5f + 0.5f) * (float)t->width;
    float sy = (0.5f - in->clip[1] * iw * 0.5f) * (float)t->height;
    o->x = (int64_t)floorf(sx * SUB + 0.5f);
    o->y = (int64_t)floorf(sy * SUB + 0.5f);
    o->z = in->clip[2] * iw;
    o->inv_w = iw;
    for (int k = 0; k < NIFFI_VARY; k++) o->vary[k] = in->vary[k] * iw;
}

int niffi_raster_tri(niffi_target *t, const niffi_rvertex v[3], const niffi_rstate *st)
{
    niffi_rvertex a[CLIP_MAX], b[CLIP_MAX];
    int n = 3;
    for (int k = 0; k < 3; k++) {
        for (int c = 0; c < 4; c++)
            if (!isfinite(v[k].clip[c])) return 0;
        a[k] = v[k];
    }
    for (int plane = 0; plane < 6 && n >= 3; plane++) {
        n = clip_plane(a, n, b, plane);
        memcpy(a, b, (size_t)n * sizeof a[0]);
    }
    if (n < 3) return 0;
    screen_vertex s[CLIP_MAX];
    for (int k = 0; k < n; k++) {
        if (!(a[k].clip[3] > 0)) return 0;
        to_screen(t, &a[k], &s[k]);
    }
    for (int k = 1; k + 1 < n; k++) {
        const screen_vertex *p0 = &s[0], *p1 = &s[k], *p2 = &s[k + 1];
        int64_t area = (p1->x - p0->x) * (p2->y - p0->y) - (p2->x - p0->x) * (p1->y - p0->y);
        if (area < 0) {
            const screen_vertex *sw = p1;
            p1 = p2;
            p2 = sw;
            area = -area;
        }
        if (area > 0) fill(t, p0, p1, p2, area, st);
    }
    return 1;
}
