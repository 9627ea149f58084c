/* bench_export: does glTF export time grow linearly with the file?
 *
 *   bench_export [MAX_MB]        (default 50; build with -DCMAKE_BUILD_TYPE=Release)
 *   bench_export --real FILE...  (each file: read and export times)
 *   bench_export --one MB        (one synthetic size, exported once: for callgrind,
 *                                 --toggle-collect=niff_gltf_export counts the export alone)
 *
 * Builds synthetic NIFF 2.0 files of 3 to MAX_MB megabytes in memory with the
 * builder: rows of skinned arms (docs/export.md, "Speed"): each arm a shoulder Obj and
 * an animated elbow Obj (RotateZ keys at frames 0 and 30), a tube of 7 rings
 * of 32 corners: two FullWeightedParts and a WeightedPart of three rings
 * blended over both nodes, 384 EnvelopeTris; 64 arms per Envelope. For each
 * size it reports the bytes, the read time, the export time (GLB, every frame
 * sampled) and, measured in the same run, the time memcpy takes for the same
 * bytes, so the ratios do not depend on the machine. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <niff/build.h>
#include <niff/gltf.h>
#include <niff/niff.h>

#define RINGS             7
#define CORNERS           32
#define ARMS_PER_ENVELOPE 64

static const double ring_x[RINGS] = {0.0, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0};
static const double shoulder_w[3] = {75, 50, 25}; /* rings 2, 3, 4: the WeightedPart */

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct bctx {
    niff_file *f;
    niff_error err;
    int failed;
    uint32_t name; /* one Name for every unnamed element */
} bctx;

static uint32_t ok(bctx *c, uint32_t v)
{
    if (v == NIFF_NONE) c->failed = 1;
    return v;
}
#define B(call) (c->failed ? NIFF_NONE : ok(c, (call)))

/* ring r, corner k, in a space whose origin is x0 along the arm */
static void corner(int r, int k, double x0, niff_vtx *v, niff_vector *n)
{
    double a = 6.283185307179586 * k / CORNERS;
    v->x_coordinate = (float)(ring_x[r] - x0);
    v->y_coordinate = (float)(0.5 * cos(a));
    v->z_coordinate = (float)(0.5 * sin(a));
    n->x_vector = 0;
    n->y_vector = (float)cos(a);
    n->z_vector = (float)sin(a);
}

/* One arm: its two Objs, three parts in envelope e, its triangles (tri_index). */
static void add_arm(bctx *c, uint32_t e, uint32_t arm, uint32_t *tri_index, uint32_t *tri_num)
{
    niff_file *f = c->f;
    niff_transform xs = {{0, 0, 2.0f * (float)arm}, {0, 0, 0}, {1, 1, 1}, 0};
    niff_transform xe = {{2, 0, 0}, {0, 0, 0}, {1, 1, 1}, 0};
    uint32_t sh =
        B(niff_add_obj(f, B(niff_add_name(f, "shoulder", &c->err)), NIFF_NONE, &xs, &c->err));
    uint32_t el = B(niff_add_obj(f, B(niff_add_name(f, "elbow", &c->err)), sh, &xe, &c->err));
    if (c->failed) return;
    niff_rotate_key k0 = {NIFF2_INTERPOLATION_TYPE_LINEAR, 0, 0, 0};
    niff_rotate_key k1 = {NIFF2_INTERPOLATION_TYPE_LINEAR, 30, 1.2f, 0};
    uint32_t ag = f->obj_list.obj[el].obj_anim_link;
    B(niff_add_rotate_key(f, ag, NIFF2_ANIM_CHANNEL_ROTATE_Z, &k0, &c->err));
    B(niff_add_rotate_key(f, ag, NIFF2_ANIM_CHANNEL_ROTATE_Z, &k1, &c->err));

    niff_vtx v[3 * CORNERS], v2[3 * CORNERS];
    niff_vector n[3 * CORNERS];
    float w0[3 * CORNERS], w1[3 * CORNERS];
    niff_groups g;
    /* FullWeightedPart 0: rings 0, 1 on the shoulder */
    for (int r = 0; r < 2; r++)
        for (int k = 0; k < CORNERS; k++) corner(r, k, 0, &v[r * CORNERS + k], &n[r * CORNERS + k]);
    g.vtx_group_index = B(niff_add_vtx_group(f, c->name, v, 2 * CORNERS, &c->err));
    g.vtx_nv_group_index = B(niff_add_vtx_nv_group(f, n, 2 * CORNERS, &c->err));
    g.tri_nv_group_index = g.vtx_color_group_index = g.tri_color_group_index = g.st_group_index =
        NIFF_NONE;
    uint32_t fw0 =
        B(niff_add_full_weighted_part(f, e, c->name, NIFF_TAG_OBJ_LIST, sh, &g, &c->err));
    /* FullWeightedPart 1: rings 5, 6 on the elbow */
    for (int r = 5; r < 7; r++)
        for (int k = 0; k < CORNERS; k++)
            corner(r, k, 2, &v[(r - 5) * CORNERS + k], &n[(r - 5) * CORNERS + k]);
    g.vtx_group_index = B(niff_add_vtx_group(f, c->name, v, 2 * CORNERS, &c->err));
    g.vtx_nv_group_index = B(niff_add_vtx_nv_group(f, n, 2 * CORNERS, &c->err));
    uint32_t fw1 =
        B(niff_add_full_weighted_part(f, e, c->name, NIFF_TAG_OBJ_LIST, el, &g, &c->err));
    /* WeightedPart: rings 2-4, one copy per node */
    for (int r = 2; r < 5; r++)
        for (int k = 0; k < CORNERS; k++) {
            int i = (r - 2) * CORNERS + k;
            corner(r, k, 0, &v[i], &n[i]);
            corner(r, k, 2, &v2[i], &n[i]);
            w0[i] = (float)shoulder_w[r - 2];
            w1[i] = 100.0f - w0[i];
        }
    niff_weighted_node wn[2];
    uint32_t nv = B(niff_add_vtx_nv_group(f, n, 3 * CORNERS, &c->err));
    wn[0] = (niff_weighted_node){NIFF_TAG_OBJ_LIST,
                                 sh,
                                 B(niff_add_weight_group(f, c->name, w0, 3 * CORNERS, &c->err)),
                                 B(niff_add_vtx_group(f, c->name, v, 3 * CORNERS, &c->err)),
                                 nv,
                                 NIFF_NONE,
                                 NIFF_NONE,
                                 NIFF_NONE};
    wn[1] = (niff_weighted_node){NIFF_TAG_OBJ_LIST,
                                 el,
                                 B(niff_add_weight_group(f, c->name, w1, 3 * CORNERS, &c->err)),
                                 B(niff_add_vtx_group(f, c->name, v2, 3 * CORNERS, &c->err)),
                                 nv,
                                 NIFF_NONE,
                                 NIFF_NONE,
                                 NIFF_NONE};
    uint32_t wp = B(niff_add_weighted_part(f, e, c->name, NIFF_NONE, wn, 2, &c->err));
    if (c->failed) return;

    /* which part and vertex ring r corner k is */
    for (int r = 0; r + 1 < RINGS; r++)
        for (int k = 0; k < CORNERS; k++)
            for (int j = 0; j < 2; j++) {
                static const int tr[2][3] = {{0, 0, 1}, {0, 1, 1}},
                                 tk[2][3] = {{0, 1, 1}, {0, 1, 0}};
                niff_envelope_tri t;
                memset(&t, 0, sizeof t);
                for (int q = 0; q < 3; q++) {
                    int rr = r + tr[j][q], kk = (k + tk[j][q]) % CORNERS;
                    niff_envelope_vtx *x = &t.envelope_vtx[q];
                    x->kind_of_envelope_part =
                        rr < 2 || rr > 4 ? NIFF_TAG_FULL_WEIGHTED_PART : NIFF_TAG_WEIGHTED_PART;
                    x->envelope_part_index = rr < 2 ? fw0 : rr > 4 ? fw1 : wp;
                    x->vtx_index = (uint32_t)((rr < 2   ? rr
                                               : rr > 4 ? rr - 5
                                                        : rr - 2) *
                                                  CORNERS +
                                              kk);
                    x->vtx_nv_index = x->vtx_index;
                    x->st_index = x->vtx_color_index = NIFF_NONE;
                }
                t.kind_of_envelope_for_tri = t.envelope_vtx[0].kind_of_envelope_part;
                t.envelope_part_index_for_tri = t.envelope_vtx[0].envelope_part_index;
                t.tri_nv_index = t.tri_color_index = NIFF_NONE;
                tri_index[*tri_num] = B(niff_add_envelope_tri(f, e, &t, &c->err));
                (*tri_num)++;
            }
}

static niff_file *make_model(uint32_t arms, niff_error *err)
{
    bctx cc, *c = &cc;
    memset(c, 0, sizeof *c);
    c->f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &c->err);
    if (!c->f) {
        *err = c->err;
        return NULL;
    }
    c->name = B(niff_add_name(c->f, "part", &c->err));
    uint32_t mat = B(niff_add_mat(c->f, B(niff_add_name(c->f, "skin", &c->err)), NULL, &c->err));
    uint32_t *tri = malloc(sizeof *tri * ARMS_PER_ENVELOPE * (RINGS - 1) * CORNERS * 2);
    for (uint32_t a = 0; a < arms && !c->failed && tri; a += ARMS_PER_ENVELOPE) {
        uint32_t e = B(niff_add_envelope(c->f, B(niff_add_name(c->f, "arms", &c->err)), &c->err)),
                 n = 0;
        for (uint32_t k = a; k < arms && k < a + ARMS_PER_ENVELOPE && !c->failed; k++)
            add_arm(c, e, k, tri, &n);
        uint32_t holder = B(
            niff_add_obj(c->f, B(niff_add_name(c->f, "skin", &c->err)), NIFF_NONE, NULL, &c->err));
        uint32_t shape =
            B(niff_add_shape(c->f, c->name, holder, NIFF_TAG_ENVELOPE, e, mat, &c->err));
        B(niff_add_part(c->f, c->name, shape, mat, tri, n, &c->err));
    }
    free(tri);
    if (c->failed || !tri) {
        *err = c->err;
        niff_free(c->f);
        return NULL;
    }
    return c->f;
}

/* Seconds per run of memcpy over n bytes (best of several). */
static double memcpy_time(const uint8_t *src, size_t n)
{
    uint8_t *dst = malloc(n);
    double best = 1e30;
    if (!dst) return 0;
    for (int r = 0; r < 5; r++) {
        double t0 = now();
        memcpy(dst, src, n);
        double t = now() - t0;
        if (dst[n / 2] != src[n / 2]) abort();
        if (t < best) best = t;
    }
    free(dst);
    return best;
}

static int measure(const char *label, const uint8_t *bytes, size_t size)
{
    niff_error err;
    niff_file *f = NULL;
    niff_gltf *g = NULL;
    double t_read = 1e30, t_export = 1e30;
    for (int run = 0; run < 3; run++) { /* the best of three of each */
        niff_free(f);
        niff_gltf_free(g);
        double t0 = now();
        f = niff_read_memory(bytes, size, NULL, &err);
        double t = now() - t0;
        if (!f) {
            fprintf(stderr, "%s: %s\n", label, err.message);
            return 1;
        }
        if (t < t_read) t_read = t;
        t0 = now();
        g = niff_gltf_export(f, NULL, &err);
        t = now() - t0;
        if (!g) {
            fprintf(stderr, "%s: export: %s\n", label, err.message);
            niff_free(f);
            return 1;
        }
        if (t < t_export) t_export = t;
    }
    double t_copy = memcpy_time(bytes, size);
    printf("%-24s %9.2f MB  read %8.1f ms  export %8.1f ms (%6.1f ms/MB)  GLB %8.2f MB  "
           "%6u frames %6u nodes  export/read %5.1f  export/memcpy %7.0f\n",
           label, (double)size / 1e6, 1e3 * t_read, 1e3 * t_export,
           1e3 * t_export / ((double)size / 1e6), (double)g->size / 1e6,
           (unsigned)g->report.frame_num, (unsigned)g->report.node_num, t_export / t_read,
           t_copy > 0 ? t_export / t_copy : 0);
    niff_gltf_free(g);
    niff_free(f);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "--real") == 0) {
        int rc = 0;
        for (int i = 2; i < argc; i++) {
            FILE *fp = fopen(argv[i], "rb");
            if (!fp) {
                perror(argv[i]);
                return 1;
            }
            size_t cap = 1 << 20, n = 0;
            uint8_t *buf = malloc(cap);
            while (buf && (n += fread(buf + n, 1, cap - n, fp)) == cap)
                buf = realloc(buf, cap *= 2);
            fclose(fp);
            const char *base = strrchr(argv[i], '/');
            rc |= buf ? measure(base ? base + 1 : argv[i], buf, n) : 1;
            free(buf);
        }
        return rc;
    }
    int one = argc > 2 && strcmp(argv[1], "--one") == 0;
    double max_mb = one ? atof(argv[2]) : argc > 1 ? atof(argv[1]) : 50;
    /* one arm is 54.7 KB of NIFF: sizes from 3 MB, doubling, then MAX_MB itself */
    double mb[8];
    int sizes = 0;
    for (double m = 3; !one && m < max_mb * 0.99 && sizes < 7; m *= 2) mb[sizes++] = m;
    mb[sizes++] = max_mb;
    for (int i = 0; i < sizes; i++) {
        uint32_t arms = (uint32_t)(mb[i] * 1e6 / 54700.0 + 0.5);
        niff_error err;
        niff_file *f = make_model(arms ? arms : 1, &err);
        if (!f) {
            fprintf(stderr, "building %u arms: %s\n", (unsigned)arms, err.message);
            return 1;
        }
        niff_write_opts wo;
        memset(&wo, 0, sizeof wo);
        size_t size = niff_write_memory(f, &wo, NULL, 0, &err);
        uint8_t *bytes = size ? malloc(size) : NULL;
        if (!bytes || niff_write_memory(f, &wo, bytes, size, &err) != size) {
            fprintf(stderr, "writing %u arms: %s\n", (unsigned)arms, err.message);
            return 1;
        }
        niff_free(f);
        char label[64];
        snprintf(label, sizeof label, "synthetic, %u arms", (unsigned)arms);
        int rc = 0;
        if (one) {
            niff_file *rf = niff_read_memory(bytes, size, NULL, &err);
            niff_gltf *g = rf ? niff_gltf_export(rf, NULL, &err) : NULL;
            printf("%s: %.2f MB, GLB %.2f MB\n", label, (double)size / 1e6,
                   g ? (double)g->size / 1e6 : 0.0);
            rc = !g;
            niff_gltf_free(g);
            niff_free(rf);
        } else {
            rc = measure(label, bytes, size);
        }
        free(bytes);
        if (rc) return rc;
    }
    return 0;
}
