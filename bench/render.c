/* bench_render: pictures through the public renderer (include/niff/render.h).
 *
 * 1. Every real file (../shared/real beside the source tree): median ms per
 *    picture of niff_render_scene + niff_render_free at 640x480, frame 0,
 *    material shading, the default camera (the file's first Cam with an eye
 *    Obj, else the automatic 3/4 view), with the triangles and pixels drawn.
 *    The time is the whole call: gathering the scene, posing, envelopes,
 *    clearing and rasterising.
 * 2. As pixels grow: one file (bathroom.niff) at 160x120 .. 2560x1920, ms
 *    and ns per pixel of the image (w * h) and per pixel drawn.
 * 3. As triangles grow: a grid built in memory with niff's builder (one
 *    TriGroup, one lit Mat, per-vertex normals, a gentle height wave so the
 *    lighting varies) of 1,000, 10,000 and 100,000 triangles over the same
 *    area, seen by the automatic camera at 640x480: the area drawn stays
 *    about the same, the triangles grow; ms and ns per triangle, and the
 *    step: the extra time over the smaller grid per extra triangle (the
 *    per-picture cost of the image taken out).
 *
 * Each figure is the median over REPS pictures (CLOCK_MONOTONIC).
 *
 * Usage: bench_render [REPS]   (default 15; build with -DCMAKE_BUILD_TYPE=Release) */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "niff/build.h"
#include "niff/niff.h"
#include "niff/render.h"

#define REAL     NIFF_SHARED_DIR "/real/"
#define MAX_REPS 1001

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

typedef struct result {
    double seconds; /* median per picture */
    uint64_t triangles, pixels;
} result;

/* Median seconds of `reps` pictures of f at w x h; 0 with *err on failure. */
static int measure(const niff_file *f, uint32_t w, uint32_t h, int reps, result *out,
                   niff_error *err)
{
    static double t[MAX_REPS];
    niff_render_opts o;
    memset(&o, 0, sizeof o);
    o.width = w;
    o.height = h;
    for (int i = 0; i < reps; i++) {
        double t0 = now();
        niff_render *r = niff_render_scene(f, &o, err);
        if (!r) return 0;
        out->triangles = r->triangles_drawn;
        out->pixels = r->pixels_drawn;
        niff_render_free(r);
        t[i] = now() - t0;
    }
    qsort(t, (size_t)reps, sizeof t[0], cmp_double);
    out->seconds = t[reps / 2];
    return 1;
}

static const char *base(const char *path)
{
    const char *s = strrchr(path, '/');
    return s ? s + 1 : path;
}

static void real_files(int reps)
{
    static const char *const name[] = {"LMS-lod.niff",    "bathroom.niff",   "cube.niff",
                                       "env_animal.niff", "kirikobu.niff",   "pump.nif",
                                       "xy_bgm.niff",     "yellow-cube.niff"};
    printf("real files at 640x480, frame 0, default camera and shading, median of %d\n", reps);
    printf("%-18s %10s %10s %10s %12s\n", "file", "ms", "triangles", "pixels", "ns/pixel");
    for (size_t i = 0; i < sizeof name / sizeof name[0]; i++) {
        char path[1024];
        snprintf(path, sizeof path, "%s%s", REAL, name[i]);
        niff_error err;
        niff_file *f = niff_read_file(path, NULL, &err);
        result r;
        if (!f) {
            printf("%-18s skipped: %s\n", name[i], err.message);
            continue;
        }
        if (!measure(f, NIFF_RENDER_DEFAULT_WIDTH, NIFF_RENDER_DEFAULT_HEIGHT, reps, &r, &err))
            printf("%-18s not drawn: %s\n", name[i], err.message);
        else
            printf("%-18s %10.3f %10llu %10llu %12.2f\n", name[i], r.seconds * 1e3,
                   (unsigned long long)r.triangles, (unsigned long long)r.pixels,
                   r.seconds * 1e9 / (NIFF_RENDER_DEFAULT_WIDTH * NIFF_RENDER_DEFAULT_HEIGHT));
        niff_free(f);
    }
}

static void pixels_grow(const char *path, int reps)
{
    static const uint32_t side[][2] = {
        {160, 120}, {320, 240}, {640, 480}, {1280, 960}, {2560, 1920}};
    niff_error err;
    niff_file *f = niff_read_file(path, NULL, &err);
    printf("\nas pixels grow: %s, median of %d\n", base(path), reps);
    if (!f) {
        printf("skipped: %s\n", err.message);
        return;
    }
    printf("%-10s %10s %10s %10s %12s %14s\n", "size", "ms", "triangles", "pixels", "ns/pixel",
           "ns/px drawn");
    for (size_t i = 0; i < sizeof side / sizeof side[0]; i++) {
        result r;
        char size[32];
        snprintf(size, sizeof size, "%ux%u", (unsigned)side[i][0], (unsigned)side[i][1]);
        if (!measure(f, side[i][0], side[i][1], reps, &r, &err)) {
            printf("%-10s not drawn: %s\n", size, err.message);
            continue;
        }
        printf("%-10s %10.3f %10llu %10llu %12.2f %14.2f\n", size, r.seconds * 1e3,
               (unsigned long long)r.triangles, (unsigned long long)r.pixels,
               r.seconds * 1e9 / ((double)side[i][0] * side[i][1]),
               r.pixels ? r.seconds * 1e9 / (double)r.pixels : 0.0);
    }
    niff_free(f);
}

/* ------------------------------------------------------------------ grids */

static int fail(niff_error *err, niff_error *out)
{
    *out = *err;
    return 0;
}

/* A cols x rows grid of quads (two triangles each, counter-clockwise seen
 * from +Z) over -1..1 in X and Y, z a gentle wave, normals from the wave. */
static niff_file *grid(uint32_t cols, uint32_t rows, niff_error *out)
{
    niff_error err;
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    uint32_t vn = (cols + 1) * (rows + 1), tn = 2 * cols * rows;
    niff_vtx *v = malloc(sizeof *v * vn);
    niff_vector *n = malloc(sizeof *n * vn);
    uint32_t *all = malloc(sizeof *all * tn);
    int ok = f && v && n && all;
    if (!f) *out = err;
    if (f && !ok) {
        memset(out, 0, sizeof *out);
        snprintf(out->message, sizeof out->message, "out of memory");
    }
    for (uint32_t y = 0; ok && y <= rows; y++)
        for (uint32_t x = 0; x <= cols; x++) {
            double px = -1.0 + 2.0 * x / cols, py = -1.0 + 2.0 * y / rows;
            double dzdx = 0.1 * 3.0 * cos(3.0 * px) * cos(2.0 * py),
                   dzdy = -0.1 * 2.0 * sin(3.0 * px) * sin(2.0 * py),
                   len = sqrt(dzdx * dzdx + dzdy * dzdy + 1.0);
            niff_vtx *p = &v[y * (cols + 1) + x];
            niff_vector *q = &n[y * (cols + 1) + x];
            p->x_coordinate = (float)px;
            p->y_coordinate = (float)py;
            p->z_coordinate = (float)(0.1 * sin(3.0 * px) * cos(2.0 * py));
            q->x_vector = (float)(-dzdx / len);
            q->y_vector = (float)(-dzdy / len);
            q->z_vector = (float)(1.0 / len);
        }
    uint32_t name = ok ? niff_add_name(f, "grid", &err) : NIFF_NONE;
    uint32_t obj = ok ? niff_add_obj(f, name, NIFF_NONE, NULL, &err) : NIFF_NONE;
    niff_groups g = {NIFF_NONE, NIFF_NONE, NIFF_NONE, NIFF_NONE, NIFF_NONE, NIFF_NONE};
    if (ok && obj != NIFF_NONE) {
        g.vtx_group_index = niff_add_vtx_group(f, name, v, vn, &err);
        g.vtx_nv_group_index = niff_add_vtx_nv_group(f, n, vn, &err);
    }
    uint32_t tg =
        ok && g.vtx_nv_group_index != NIFF_NONE ? niff_add_tri_group(f, name, &g, &err) : NIFF_NONE;
    ok = ok && tg != NIFF_NONE ? 1 : ok ? fail(&err, out) : 0;
    for (uint32_t t = 0; ok && t < tn; t++) {
        uint32_t q = t / 2, x = q % cols, y = q / cols, c0 = y * (cols + 1) + x;
        uint32_t c[2][3] = {{c0, c0 + 1, c0 + cols + 2}, {c0, c0 + cols + 2, c0 + cols + 1}};
        niff_tri tr;
        memset(&tr, 0, sizeof tr);
        tr.tri_nv_index = tr.tri_color_index = NIFF_NONE;
        tr.st_index0 = tr.st_index1 = tr.st_index2 = NIFF_NONE;
        tr.vtx_color_index0 = tr.vtx_color_index1 = tr.vtx_color_index2 = NIFF_NONE;
        tr.vtx_index0 = tr.vtx_nv_index0 = c[t % 2][0];
        tr.vtx_index1 = tr.vtx_nv_index1 = c[t % 2][1];
        tr.vtx_index2 = tr.vtx_nv_index2 = c[t % 2][2];
        all[t] = niff_add_tri(f, tg, &tr, &err);
        if (all[t] == NIFF_NONE) ok = fail(&err, out);
    }
    niff_color prim = {0.8f, 0.7f, 0.5f, 1.0f};
    uint32_t mat = ok ? niff_add_mat(f, name, &prim, &err) : NIFF_NONE;
    uint32_t shape = mat != NIFF_NONE
                         ? niff_add_shape(f, name, obj, NIFF_TAG_TRI_GROUP, tg, mat, &err)
                         : NIFF_NONE;
    if (ok &&
        (shape == NIFF_NONE || niff_add_part(f, name, shape, mat, all, tn, &err) == NIFF_NONE))
        ok = fail(&err, out);
    free(v);
    free(n);
    free(all);
    if (!ok) {
        niff_free(f);
        return NULL;
    }
    return f;
}

static void triangles_grow(int reps)
{
    static const uint32_t dim[][2] = {{25, 20}, {100, 50}, {250, 200}}; /* 1k, 10k, 100k */
    printf("\nas triangles grow: a built grid (one TriGroup, lit), automatic camera, 640x480, "
           "median of %d\n",
           reps);
    printf("%-10s %10s %10s %10s %12s %12s\n", "triangles", "ms", "drawn", "pixels", "ns/triangle",
           "step ns/tri");
    double prev_s = 0;
    unsigned prev_n = 0;
    for (size_t i = 0; i < sizeof dim / sizeof dim[0]; i++) {
        niff_error err;
        niff_file *f = grid(dim[i][0], dim[i][1], &err);
        result r;
        unsigned tn = 2u * dim[i][0] * dim[i][1];
        if (!f) {
            printf("%-10u not built: %s\n", tn, err.message);
            continue;
        }
        if (!measure(f, NIFF_RENDER_DEFAULT_WIDTH, NIFF_RENDER_DEFAULT_HEIGHT, reps, &r, &err))
            printf("%-10u not drawn: %s\n", tn, err.message);
        else {
            /* step: the extra time over the smaller grid per extra triangle */
            printf("%-10u %10.3f %10llu %10llu %12.1f", tn, r.seconds * 1e3,
                   (unsigned long long)r.triangles, (unsigned long long)r.pixels,
                   r.seconds * 1e9 / tn);
            if (prev_n)
                printf(" %12.1f\n", (r.seconds - prev_s) * 1e9 / (tn - prev_n));
            else
                printf(" %12s\n", "-");
            prev_s = r.seconds;
            prev_n = tn;
        }
        niff_free(f);
    }
}

int main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : 15;
    if (reps < 1 || reps > MAX_REPS) {
        fprintf(stderr, "usage: bench_render [REPS]   (REPS 1..%d, default 15)\n", MAX_REPS);
        return 1;
    }
    real_files(reps);
    pixels_grow(REAL "bathroom.niff", reps);
    triangles_grow(reps);
    return 0;
}
