/* make_examples OUTDIR: writes OUTDIR/arm.niff, OUTDIR/arm_bend.niff and
 * OUTDIR/cube_niff1.niff with the builder (include/niff/build.h). The geometry, every group index
 * and the exact numbers are described in examples/README.md; tests build the
 * same models in memory by including this file with NIFF_EXAMPLES_NO_MAIN.
 * The output is deterministic: the same bytes on every run and host. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <niff/build.h>
#include <niff/niff.h>

/* A build in progress: after the first failure every further step is
 * skipped, and *err gets the first error. A call whose argument is a failed
 * call (EX(c, niff_add_obj(f, EX_NAME(c, "x"), ...))) still runs, with
 * NIFF_NONE, and sets *err again: hence the copy of the first. */
typedef struct ex_ctx {
    niff_file *f;
    niff_error *err;
    int failed;
    niff_error first;
} ex_ctx;

static uint32_t ex_check(ex_ctx *c, uint32_t v)
{
    if (v == NIFF_NONE && !c->failed) {
        c->failed = 1;
        if (c->err) c->first = *c->err;
    }
    return v;
}

/* Evaluates a builder call unless an earlier one failed. */
#define EX(c, call)   ((c)->failed ? NIFF_NONE : ex_check((c), (call)))
#define EX_NAME(c, s) EX((c), niff_add_name((c)->f, (s), (c)->err))

static niff_file *ex_finish(ex_ctx *c)
{
    if (!c->failed) return c->f;
    if (c->err) *c->err = c->first;
    niff_free(c->f);
    return NULL;
}

/* ---- the arm ------------------------------------------------------------------
 * A square tube (a diamond in the YZ plane, corners 0.5 from the X axis)
 * along +X from 0 to 4, made of 7 rings of 4 vertices. The shoulder Obj is
 * at the origin, the elbow Obj at x = 2, both unrotated; the tables of the
 * MorphPart bend the elbow about +Z. */

#define ARM_RING_NUM  7
#define ARM_SEG_NUM   (ARM_RING_NUM - 1)
#define ARM_TRI_NUM   (ARM_SEG_NUM * 8)
#define ARM_TABLE_NUM 9

static const double arm_ring_x[ARM_RING_NUM] = {0.0, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0};
/* corner k of a ring: offset (0, y, z) from the axis, which is also its
 * (unit) vertex normal divided by 2 */
static const double arm_corner_y[4] = {0.5, 0.0, -0.5, 0.0};
static const double arm_corner_z[4] = {0.0, 0.5, 0.0, -0.5};
/* shoulder weight (percent) of the two WeightedPart rings (2 and 4) */
static const double arm_shoulder_weight[ARM_RING_NUM] = {100, 100, 75, 0, 25, 0, 0};

enum { ARM_FW_UPPER, ARM_FW_FORE }; /* FullWeightedPart indices */

/* Which part holds ring r, and which ring of that part it is. */
typedef struct arm_ring_part {
    uint32_t kind, index, local_ring;
} arm_ring_part;

static const arm_ring_part arm_ring_part_of[ARM_RING_NUM] = {
    {NIFF_TAG_FULL_WEIGHTED_PART, ARM_FW_UPPER, 0},
    {NIFF_TAG_FULL_WEIGHTED_PART, ARM_FW_UPPER, 1},
    {NIFF_TAG_WEIGHTED_PART, 0, 0},
    {NIFF_TAG_MORPH_PART, 0, 0},
    {NIFF_TAG_WEIGHTED_PART, 0, 1},
    {NIFF_TAG_FULL_WEIGHTED_PART, ARM_FW_FORE, 0},
    {NIFF_TAG_FULL_WEIGHTED_PART, ARM_FW_FORE, 1}};

/* sin and cos of an angle in degrees, exact at multiples of 90. */
static void arm_sincos_deg(double deg, double *s, double *c)
{
    static const double pi = 3.14159265358979323846;
    double q = deg / 90.0;
    if (q == floor(q)) {
        static const double qs[4] = {0, 1, 0, -1}, qc[4] = {1, 0, -1, 0};
        int i = (int)fmod(q, 4.0);
        *s = qs[(i + 4) % 4];
        *c = qc[(i + 4) % 4];
        return;
    }
    *s = sin(deg * pi / 180.0);
    *c = cos(deg * pi / 180.0);
}

/* Corner k of ring r in the shoulder's (= world) space when the elbow is
 * bent by phi degrees about +Z: the elbow's matrix is E = T(2,0,0)·Rz(phi).
 * Rings 0-1 follow the shoulder, rings 5-6 the elbow, rings 2 and 4 blend
 * the two by weight, ring 3 (the MorphPart) turns by phi/2 about the elbow. */
static void arm_pose(int r, int k, double phi, double out[3])
{
    double x = arm_ring_x[r], y = arm_corner_y[k], z = arm_corner_z[k], s, c;
    if (r == 3) {
        arm_sincos_deg(phi / 2, &s, &c);
        out[0] = 2.0 - y * s, out[1] = y * c, out[2] = z;
        return;
    }
    arm_sincos_deg(phi, &s, &c);
    double lx = x - 2.0; /* in the elbow's space */
    double e[3] = {2.0 + lx * c - y * s, lx * s + y * c, z};
    double w = arm_shoulder_weight[r] / 100.0;
    out[0] = w * x + (1 - w) * e[0];
    out[1] = w * y + (1 - w) * e[1];
    out[2] = w * z + (1 - w) * e[2];
}

/* Triangle j (0 or 1) of quad k of segment s (between rings s and s+1):
 * the ring and corner of each of its three corners, counter-clockwise seen
 * from outside. wrap[c] marks the corner that closes the tube (ST t = 1). */
static void arm_tri_corners(int s, int k, int j, int ring[3], int corner[3], int wrap[3])
{
    int k1 = (k + 1) % 4;
    static const int tri_ring[2][3] = {{0, 0, 1}, {0, 1, 1}};
    static const int tri_k1[2][3] = {{0, 1, 1}, {0, 1, 0}};
    for (int c = 0; c < 3; c++) {
        ring[c] = s + tri_ring[j][c];
        corner[c] = tri_k1[j][c] ? k1 : k;
        wrap[c] = tri_k1[j][c] && k1 == 0;
    }
}

/* v as a float, with -0 made +0 so that the numbers read as documented. */
static float arm_float(double v)
{
    return (float)(v + 0.0);
}

static niff_vector arm_unit(const double v[3])
{
    double len = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    niff_vector n = {0, 0, 0};
    if (len > 1e-12) {
        n.x_vector = arm_float(v[0] / len);
        n.y_vector = arm_float(v[1] / len);
        n.z_vector = arm_float(v[2] / len);
    }
    return n;
}

/* Face normal of envelope triangle t with the elbow bent by phi. */
static niff_vector arm_tri_normal(int t, double phi)
{
    int ring[3], corner[3], wrap[3];
    double p[3][3];
    arm_tri_corners(t / 8, t % 8 / 2, t % 2, ring, corner, wrap);
    for (int c = 0; c < 3; c++) arm_pose(ring[c], corner[c], phi, p[c]);
    double a[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
    double b[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
    double n[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    return arm_unit(n);
}

/* Triangles owned by the part that holds ring `first`: those of the
 * segments whose lower ring is in that part. */
static int arm_owned_tris(int first, int tri[ARM_TRI_NUM])
{
    int n = 0;
    const arm_ring_part *p = &arm_ring_part_of[first];
    for (int s = 0; s < ARM_SEG_NUM; s++)
        if (arm_ring_part_of[s].kind == p->kind && arm_ring_part_of[s].index == p->index)
            for (int t = 0; t < 8; t++) tri[n++] = s * 8 + t;
    return n;
}

/* The groups of the rings `rings` (ring_num of them) of one part, in the
 * space of a node at x = origin_x (unrotated) and bent by phi for ring 3. */
typedef struct arm_part_data {
    niff_vtx vtx[8];
    niff_vector vtx_nv[8], tri_nv[16];
    niff_color vtx_color[8], tri_color[16];
    niff_st st[10];
    int vtx_num, tri_num;
} arm_part_data;

static void arm_part_vertices(arm_part_data *d, const int *rings, int ring_num, double origin_x,
                              double phi, const niff_color *color)
{
    d->vtx_num = 4 * ring_num;
    for (int i = 0; i < ring_num; i++) {
        for (int k = 0; k < 4; k++) {
            double p[3], h = rings[i] == 3 ? phi / 2 : 0, s, c;
            arm_pose(rings[i], k, phi, p);
            arm_sincos_deg(h, &s, &c);
            double n[3] = {-2 * arm_corner_y[k] * s, 2 * arm_corner_y[k] * c, 2 * arm_corner_z[k]};
            niff_vtx *v = &d->vtx[4 * i + k];
            v->x_coordinate = arm_float(p[0] - origin_x);
            v->y_coordinate = arm_float(p[1]);
            v->z_coordinate = arm_float(p[2]);
            d->vtx_nv[4 * i + k] = arm_unit(n);
            d->vtx_color[4 * i + k] = *color;
        }
        for (int k = 0; k <= 4; k++) {
            d->st[5 * i + k].s_texture_coordinate = (float)(arm_ring_x[rings[i]] / 4.0);
            d->st[5 * i + k].t_texture_coordinate = (float)k / 4.0f;
        }
    }
}

static void arm_part_tris(arm_part_data *d, int first_ring, double phi)
{
    static const niff_color grey = {0.5f, 0.5f, 0.5f, 1.0f};
    int tri[ARM_TRI_NUM];
    d->tri_num = arm_owned_tris(first_ring, tri);
    for (int i = 0; i < d->tri_num; i++) {
        d->tri_nv[i] = arm_tri_normal(tri[i], phi);
        d->tri_color[i] = grey;
    }
}

/* Adds the six groups of one part's data; the VtxGroup is named `name`. */
static niff_groups arm_add_groups(ex_ctx *c, const arm_part_data *d, const char *name,
                                  int with_colors, int with_st)
{
    niff_file *f = c->f;
    niff_groups g = {NIFF_NONE, NIFF_NONE, NIFF_NONE, NIFF_NONE, NIFF_NONE, NIFF_NONE};
    uint32_t vn = (uint32_t)d->vtx_num, tn = (uint32_t)d->tri_num;
    g.vtx_group_index = EX(c, niff_add_vtx_group(f, EX_NAME(c, name), d->vtx, vn, c->err));
    g.vtx_nv_group_index = EX(c, niff_add_vtx_nv_group(f, d->vtx_nv, vn, c->err));
    g.tri_nv_group_index = EX(c, niff_add_tri_nv_group(f, d->tri_nv, tn, c->err));
    if (with_colors) {
        g.vtx_color_group_index = EX(c, niff_add_vtx_color_group(f, d->vtx_color, vn, c->err));
        g.tri_color_group_index = EX(c, niff_add_tri_color_group(f, d->tri_color, tn, c->err));
    }
    if (with_st) g.st_group_index = EX(c, niff_add_st_group(f, d->st, 5 * vn / 4, c->err));
    return g;
}

static const niff_color arm_red = {1, 0, 0, 1}, arm_green = {0, 1, 0, 1}, arm_blue = {0, 0, 1, 1},
                        arm_yellow = {1, 1, 0, 1};

static void arm_add_full_weighted(ex_ctx *c, uint32_t env, int first_ring, uint32_t obj,
                                  double origin_x, const char *name, const char *vtx_name,
                                  const niff_color *color)
{
    int rings[2] = {first_ring, first_ring + 1};
    arm_part_data d;
    arm_part_vertices(&d, rings, 2, origin_x, 0, color);
    arm_part_tris(&d, first_ring, 0);
    niff_groups g = arm_add_groups(c, &d, vtx_name, 1, 1);
    EX(c, niff_add_full_weighted_part(c->f, env, EX_NAME(c, name), NIFF_TAG_OBJ_LIST, obj, &g,
                                      c->err));
}

static void arm_add_weighted(ex_ctx *c, uint32_t env, uint32_t shoulder, uint32_t elbow)
{
    static const int rings[2] = {2, 4};
    static const char *const vtx_name[2] = {"elbow_blend_vtx_shoulder", "elbow_blend_vtx_elbow"};
    static const char *const w_name[2] = {"elbow_blend_weight_shoulder",
                                          "elbow_blend_weight_elbow"};
    niff_weighted_node node[2];
    uint32_t st = NIFF_NONE;
    for (int j = 0; j < 2; j++) {
        arm_part_data d;
        float weight[8];
        arm_part_vertices(&d, rings, 2, j == 0 ? 0.0 : 2.0, 0, &arm_green);
        arm_part_tris(&d, 2, 0);
        niff_groups g = arm_add_groups(c, &d, vtx_name[j], 1, j == 0);
        if (j == 0) st = g.st_group_index;
        for (int i = 0; i < 8; i++) {
            double w = arm_shoulder_weight[rings[i / 4]];
            weight[i] = (float)(j == 0 ? w : 100 - w);
        }
        niff_weighted_node n = {
            NIFF_TAG_OBJ_LIST,
            j == 0 ? shoulder : elbow,
            EX(c, niff_add_weight_group(c->f, EX_NAME(c, w_name[j]), weight, 8, c->err)),
            g.vtx_group_index,
            g.vtx_nv_group_index,
            g.tri_nv_group_index,
            g.vtx_color_group_index,
            g.tri_color_group_index};
        node[j] = n;
    }
    EX(c, niff_add_weighted_part(c->f, env, EX_NAME(c, "elbow_blend"), st, node, 2, c->err));
}

static void arm_add_morph(ex_ctx *c, uint32_t env, uint32_t shoulder, uint32_t elbow)
{
    static const int ring[1] = {3};
    niff_morph_table table[ARM_TABLE_NUM];
    uint32_t st = NIFF_NONE, vtx_color = NIFF_NONE, tri_color = NIFF_NONE;
    for (int t = 0; t < ARM_TABLE_NUM; t++) {
        char name[32];
        arm_part_data d;
        double phi = t * 180.0 / (ARM_TABLE_NUM - 1);
        snprintf(name, sizeof name, "elbow_morph_vtx_%d", t);
        arm_part_vertices(&d, ring, 1, 0.0, phi, &arm_blue);
        arm_part_tris(&d, 3, phi);
        /* colours have no space: one pair of colour groups serves every table */
        niff_groups g = arm_add_groups(c, &d, name, t == 0, t == 0);
        if (t == 0) {
            st = g.st_group_index;
            vtx_color = g.vtx_color_group_index;
            tri_color = g.tri_color_group_index;
        }
        niff_morph_table e = {g.vtx_group_index, g.vtx_nv_group_index, g.tri_nv_group_index,
                              vtx_color, tri_color};
        table[t] = e;
    }
    EX(c, niff_add_morph_part(c->f, env, EX_NAME(c, "elbow_morph"), NIFF_TAG_OBJ_LIST, shoulder,
                              NIFF_TAG_OBJ_LIST, elbow, st, table, ARM_TABLE_NUM, c->err));
}

/* EnvelopeVtx of corner `corner` of ring `ring`. */
static niff_envelope_vtx arm_envelope_vtx(int ring, int corner, int wrap)
{
    const arm_ring_part *p = &arm_ring_part_of[ring];
    uint32_t vtx = 4 * p->local_ring + (uint32_t)corner;
    niff_envelope_vtx v = {
        p->kind, p->index, vtx, 5 * p->local_ring + (wrap ? 4u : (uint32_t)corner), vtx, vtx, vtx};
    return v;
}

static void arm_add_tris(ex_ctx *c, uint32_t env)
{
    for (int t = 0; t < ARM_TRI_NUM && !c->failed; t++) {
        int s = t / 8, ring[3], corner[3], wrap[3];
        arm_tri_corners(s, t % 8 / 2, t % 2, ring, corner, wrap);
        const arm_ring_part *owner = &arm_ring_part_of[s];
        /* the owner's running number counts its triangles in all its segments */
        uint32_t running = 0;
        for (int r = 0; r < s; r++)
            if (arm_ring_part_of[r].kind == owner->kind &&
                arm_ring_part_of[r].index == owner->index)
                running += 8;
        running += (uint32_t)(t % 8);
        niff_envelope_tri tri;
        memset(&tri, 0, sizeof tri);
        tri.kind_of_envelope_for_tri = owner->kind;
        tri.envelope_part_index_for_tri = owner->index;
        tri.tri_nv_index = tri.tri_color_index = running;
        for (int k = 0; k < 3; k++)
            tri.envelope_vtx[k] = arm_envelope_vtx(ring[k], corner[k], wrap[k]);
        EX(c, niff_add_envelope_tri(c->f, env, &tri, c->err));
    }
}

static void arm_add_shape(ex_ctx *c, uint32_t skin_obj, uint32_t env)
{
    uint32_t tri_index[ARM_TRI_NUM];
    for (uint32_t i = 0; i < ARM_TRI_NUM; i++) tri_index[i] = i;
    uint32_t mat = EX(c, niff_add_mat(c->f, EX_NAME(c, "arm_mat"), NULL, c->err));
    uint32_t shape = EX(c, niff_add_shape(c->f, EX_NAME(c, "arm_shape"), skin_obj,
                                          NIFF_TAG_ENVELOPE, env, mat, c->err));
    EX(c, niff_add_part(c->f, EX_NAME(c, "arm_part"), shape, mat, tri_index, ARM_TRI_NUM, c->err));
}

/* The arm, its memory from opts->allocator (opts NULL: the C library). */
niff_file *make_arm_opts(const niff_build_opts *opts, niff_error *err);
niff_file *make_arm_opts(const niff_build_opts *opts, niff_error *err)
{
    ex_ctx c = {.f = niff_new_opts(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), opts, err), .err = err};
    if (!c.f) return NULL;
    niff_transform elbow_xf = {{2, 0, 0}, {0, 0, 0}, {1, 1, 1}, NIFF_ANIM_ROT_ORDER_XYZ};
    uint32_t shoulder = EX(&c, niff_add_obj(c.f, EX_NAME(&c, "shoulder"), NIFF_NONE, NULL, err));
    uint32_t elbow = EX(&c, niff_add_obj(c.f, EX_NAME(&c, "elbow"), shoulder, &elbow_xf, err));
    uint32_t skin = EX(&c, niff_add_obj(c.f, EX_NAME(&c, "arm_skin"), NIFF_NONE, NULL, err));
    uint32_t env = EX(&c, niff_add_envelope(c.f, EX_NAME(&c, "arm_envelope"), err));
    arm_add_full_weighted(&c, env, 0, shoulder, 0.0, "upper_arm", "upper_arm_vtx", &arm_red);
    arm_add_weighted(&c, env, shoulder, elbow);
    arm_add_morph(&c, env, shoulder, elbow);
    arm_add_full_weighted(&c, env, 5, elbow, 2.0, "forearm", "forearm_vtx", &arm_yellow);
    arm_add_tris(&c, env);
    arm_add_shape(&c, skin, env);
    return ex_finish(&c);
}

niff_file *make_arm(niff_error *err);
niff_file *make_arm(niff_error *err)
{
    return make_arm_opts(NULL, err);
}

/* ---- the bending arm -----------------------------------------------------------
 * The arm above with NIFF 2.0 channel keys (LINEAR, frames 0-30 at 30 fps):
 * the elbow's rotate_z goes 0 -> pi/2 -> 0 (keys 0, 15, 30), so the
 * MorphPart blends its tables 0-4 and back; the shoulder's rotate_y goes
 * 0 -> ARM_BEND_SHOULDER -> 0 at the same keys, a small turn of the whole arm
 * about the vertical. */

#define ARM_BEND_FRAME_NUM 30
#define ARM_BEND_ELBOW     1.57079637f /* the float nearest pi / 2 */
#define ARM_BEND_SHOULDER  0.25f       /* radians, about 14.3 degrees */

static void arm_add_bend_keys(ex_ctx *c, uint32_t obj, uint32_t channel, float peak)
{
    static const uint32_t frame[3] = {0, ARM_BEND_FRAME_NUM / 2, ARM_BEND_FRAME_NUM};
    if (c->failed) return;
    uint32_t group = c->f->obj_list.obj[obj].obj_anim_link;
    for (int i = 0; i < 3; i++) {
        niff_rotate_key k = {NIFF2_INTERPOLATION_TYPE_LINEAR, frame[i], i == 1 ? peak : 0.0f, 0.0f};
        EX(c, niff_add_rotate_key(c->f, group, channel, &k, c->err));
    }
}

/* The bending arm, its memory from opts->allocator (opts NULL: the C library). */
niff_file *make_arm_bend_opts(const niff_build_opts *opts, niff_error *err);
niff_file *make_arm_bend_opts(const niff_build_opts *opts, niff_error *err)
{
    ex_ctx c = {.f = make_arm_opts(opts, err), .err = err};
    if (!c.f) return NULL;
    /* Obj 0 is the shoulder, Obj 1 the elbow (make_arm_opts) */
    arm_add_bend_keys(&c, 1, NIFF2_ANIM_CHANNEL_ROTATE_Z, ARM_BEND_ELBOW);
    arm_add_bend_keys(&c, 0, NIFF2_ANIM_CHANNEL_ROTATE_Y, ARM_BEND_SHOULDER);
    return ex_finish(&c);
}

niff_file *make_arm_bend(niff_error *err);
niff_file *make_arm_bend(niff_error *err)
{
    return make_arm_bend_opts(NULL, err);
}

/* ---- the NIFF 1.0 cube --------------------------------------------------------
 * Corner i of the unit cube is (±0.5, ±0.5, ±0.5) with bit 0 of i for +x,
 * bit 1 for +y, bit 2 for +z. Each face is two triangles. */

static const uint32_t cube_face[6][4] = {{1, 3, 7, 5}, {0, 4, 6, 2}, {2, 6, 7, 3},
                                         {0, 1, 5, 4}, {4, 5, 7, 6}, {0, 2, 3, 1}};
static const niff_vector cube_normal[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                           {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};

static void cube_add_tris(ex_ctx *c, uint32_t group)
{
    static const uint32_t quad_corner[2][3] = {{0, 1, 2}, {0, 2, 3}};
    for (uint32_t t = 0; t < 12; t++) {
        const uint32_t *q = cube_face[t / 2], *qc = quad_corner[t % 2];
        niff_tri tri;
        memset(&tri, 0, sizeof tri);
        tri.tri_nv_index = tri.tri_color_index = t;
        tri.vtx_index0 = tri.vtx_color_index0 = q[qc[0]];
        tri.vtx_index1 = tri.vtx_color_index1 = q[qc[1]];
        tri.vtx_index2 = tri.vtx_color_index2 = q[qc[2]];
        tri.vtx_nv_index0 = tri.vtx_nv_index1 = tri.vtx_nv_index2 = t / 2;
        tri.st_index0 = qc[0], tri.st_index1 = qc[1], tri.st_index2 = qc[2];
        EX(c, niff_add_tri(c->f, group, &tri, c->err));
    }
}

static niff_groups cube_add_groups(ex_ctx *c)
{
    static const niff_st st[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    niff_vtx vtx[8];
    niff_color vtx_color[8], tri_color[12];
    niff_vector tri_nv[12];
    for (int i = 0; i < 8; i++) {
        niff_vtx v = {i & 1 ? 0.5f : -0.5f, i & 2 ? 0.5f : -0.5f, i & 4 ? 0.5f : -0.5f};
        niff_color col = {v.x_coordinate + 0.5f, v.y_coordinate + 0.5f, v.z_coordinate + 0.5f, 1};
        vtx[i] = v;
        vtx_color[i] = col;
    }
    for (int t = 0; t < 12; t++) {
        niff_color grey = {0.5f, 0.5f, 0.5f, 1};
        tri_nv[t] = cube_normal[t / 2];
        tri_color[t] = grey;
    }
    niff_groups g;
    niff_file *f = c->f;
    g.vtx_group_index = EX(c, niff_add_vtx_group(f, EX_NAME(c, "cube_vtx"), vtx, 8, c->err));
    g.vtx_nv_group_index = EX(c, niff_add_vtx_nv_group(f, cube_normal, 6, c->err));
    g.tri_nv_group_index = EX(c, niff_add_tri_nv_group(f, tri_nv, 12, c->err));
    g.vtx_color_group_index = EX(c, niff_add_vtx_color_group(f, vtx_color, 8, c->err));
    g.tri_color_group_index = EX(c, niff_add_tri_color_group(f, tri_color, 12, c->err));
    g.st_group_index = EX(c, niff_add_st_group(f, st, 4, c->err));
    return g;
}

/* The cube, its memory from opts->allocator (opts NULL: the C library). */
niff_file *make_cube_niff1_opts(const niff_build_opts *opts, niff_error *err);
niff_file *make_cube_niff1_opts(const niff_build_opts *opts, niff_error *err)
{
    ex_ctx c = {.f = niff_new_opts(NIFF_BUILD_VERSION(NIFF_VERSION_1_0), opts, err), .err = err};
    if (!c.f) return NULL;
    niff_transform xf = {{0, 0.5f, 0}, {0, 0, 0}, {1, 1, 1}, NIFF_ANIM_ROT_ORDER_XYZ};
    uint32_t obj = EX(&c, niff_add_obj(c.f, EX_NAME(&c, "cube"), NIFF_NONE, &xf, err));
    niff_groups g = cube_add_groups(&c);
    uint32_t group = EX(&c, niff_add_tri_group(c.f, EX_NAME(&c, "cube_tris"), &g, err));
    cube_add_tris(&c, group);
    uint32_t tri_index[12];
    for (uint32_t i = 0; i < 12; i++) tri_index[i] = i;
    uint32_t mat = EX(&c, niff_add_mat(c.f, EX_NAME(&c, "cube_mat"), NULL, err));
    uint32_t shape = EX(&c, niff_add_shape(c.f, EX_NAME(&c, "cube_shape"), obj, NIFF_TAG_TRI_GROUP,
                                           group, mat, err));
    EX(&c, niff_add_part(c.f, EX_NAME(&c, "cube_part"), shape, mat, tri_index, 12, err));
    return ex_finish(&c);
}

niff_file *make_cube_niff1(niff_error *err);
niff_file *make_cube_niff1(niff_error *err)
{
    return make_cube_niff1_opts(NULL, err);
}

#ifndef NIFF_EXAMPLES_NO_MAIN
static void print_error(const char *what, const char *file, const niff_error *err)
{
    fprintf(stderr, "make_examples: %s %s: %s%s%s\n", what, file, err->path,
            err->path[0] ? ": " : "", err->message);
}

static int write_example(const char *dir, const char *file, niff_file *(*make)(niff_error *))
{
    char path[4096];
    niff_error err;
    memset(&err, 0, sizeof err);
    niff_file *f = make(&err);
    if (!f) {
        print_error("building", file, &err);
        return 1;
    }
    snprintf(path, sizeof path, "%s/%s", dir, file);
    int rc = niff_write_file(f, path, NULL, &err);
    niff_free(f);
    if (rc != 0) {
        print_error("writing", path, &err);
        return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc != 2 || argv[1][0] == '-') {
        fprintf(stderr, "usage: make_examples OUTDIR\n"
                        "writes OUTDIR/arm.niff, OUTDIR/arm_bend.niff and "
                        "OUTDIR/cube_niff1.niff\n");
        return 2;
    }
    if (write_example(argv[1], "arm.niff", make_arm) ||
        write_example(argv[1], "arm_bend.niff", make_arm_bend) ||
        write_example(argv[1], "cube_niff1.niff", make_cube_niff1))
        return 1;
    return 0;
}
#endif
