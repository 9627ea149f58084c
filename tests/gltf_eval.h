/* An independent glTF 2.0 evaluator for the tests: it reads a GLB with cJSON
 * (not niff's code) and computes what a viewer shows at a time t: node TRS
 * with the animation applied (LINEAR, STEP), world matrices, morph weights,
 * morph targets and skinning (joint world matrix x inverse bind matrix,
 * weighted). Header-only; include it after <cJSON.h>. Written from the glTF
 * 2.0 specification, for the subset niff's exporter writes (one buffer,
 * tightly packed accessors, no sparse accessors). */
#ifndef NIFF_TEST_GLTF_EVAL_H
#define NIFF_TEST_GLTF_EVAL_H

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef struct gl_doc {
    cJSON *json;
    const uint8_t *bin;
    size_t bin_size;
} gl_doc;

static uint32_t gl_u32le(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

/* 0 on success. The document points into data, which must outlive it. */
static int gl_open(gl_doc *d, const uint8_t *data, size_t size)
{
    memset(d, 0, sizeof *d);
    if (size < 20 || gl_u32le(data) != 0x46546c67u || gl_u32le(data + 4) != 2) return -1;
    if (gl_u32le(data + 8) != size) return -1;
    uint32_t jlen = gl_u32le(data + 12);
    if (gl_u32le(data + 16) != 0x4e4f534au || 20 + (size_t)jlen > size) return -1;
    d->json = cJSON_ParseWithLength((const char *)data + 20, jlen);
    if (!d->json) return -1;
    size_t at = 20 + (size_t)jlen;
    if (at + 8 <= size && gl_u32le(data + at + 4) == 0x004e4942u) {
        d->bin_size = gl_u32le(data + at);
        d->bin = data + at + 8;
        if (at + 8 + d->bin_size > size) return -1;
    }
    return 0;
}

static void gl_close(gl_doc *d)
{
    cJSON_Delete(d->json);
    memset(d, 0, sizeof *d);
}

static cJSON *gl_get(const cJSON *o, const char *key)
{
    return cJSON_GetObjectItemCaseSensitive(o, key);
}

static int gl_int(const cJSON *o, const char *key, int fallback)
{
    const cJSON *v = gl_get(o, key);
    return cJSON_IsNumber(v) ? (int)v->valuedouble : fallback;
}

static const cJSON *gl_at(const gl_doc *d, const char *array, int i)
{
    return cJSON_GetArrayItem(gl_get(d->json, array), i);
}

static int gl_components(const char *type)
{
    static const struct {
        const char *t;
        int n;
    } tab[] = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT4", 16}};
    for (size_t i = 0; i < sizeof tab / sizeof tab[0]; i++)
        if (strcmp(type, tab[i].t) == 0) return tab[i].n;
    return 0;
}

/* Accessor `index` as floats (integers converted as values); *count
 * elements of *comp numbers. NULL when it cannot be read. free() it. */
static float *gl_accessor(const gl_doc *d, int index, int *count, int *comp)
{
    const cJSON *a = gl_at(d, "accessors", index);
    if (!a) return NULL;
    const cJSON *type = gl_get(a, "type");
    int n = gl_int(a, "count", -1), c = cJSON_IsString(type) ? gl_components(type->valuestring) : 0;
    int ct = gl_int(a, "componentType", 0), view = gl_int(a, "bufferView", -1);
    const cJSON *bv = gl_at(d, "bufferViews", view);
    if (n < 0 || c == 0 || !bv) return NULL;
    size_t size = ct == 5126 || ct == 5125 ? 4 : ct == 5123 ? 2 : ct == 5121 ? 1 : 0;
    size_t off = (size_t)gl_int(bv, "byteOffset", 0) + (size_t)gl_int(a, "byteOffset", 0);
    if (size == 0 || gl_int(bv, "byteStride", 0) != 0) return NULL;
    if (off + size * (size_t)n * (size_t)c > d->bin_size) return NULL;
    float *out = malloc(((size_t)n * c + 1) * sizeof *out);
    if (!out) return NULL;
    for (size_t i = 0; i < (size_t)n * c; i++) {
        const uint8_t *p = d->bin + off + i * size;
        if (ct == 5126) {
            uint32_t w = gl_u32le(p);
            memcpy(&out[i], &w, 4);
        } else if (ct == 5125) {
            out[i] = (float)gl_u32le(p);
        } else if (ct == 5123) {
            out[i] = (float)((uint32_t)p[0] | (uint32_t)p[1] << 8);
        } else {
            out[i] = (float)p[0];
        }
    }
    *count = n;
    *comp = c;
    return out;
}

/* ------------------------------------------------------------ the scene at a time */

typedef struct gl_node {
    float t[3], r[4], s[3];
    float weights[256];
    int weight_num;
    int parent;
    int done;         /* world computed */
    double world[16]; /* column-major */
} gl_node;

typedef struct gl_scene {
    int node_num;
    gl_node *node;
} gl_scene;

static void gl_read_floats(const cJSON *arr, float *out, int n)
{
    for (int i = 0; i < n; i++) {
        const cJSON *v = cJSON_GetArrayItem(arr, i);
        if (cJSON_IsNumber(v)) out[i] = (float)v->valuedouble;
    }
}

static void gl_slerp(const float *a, const float *b, float u, float *out)
{
    double dot = 0, q[4];
    for (int i = 0; i < 4; i++) dot += (double)a[i] * b[i];
    double sign = dot < 0 ? -1 : 1;
    dot *= sign;
    double wa, wb;
    if (dot > 0.9995) {
        wa = 1 - u;
        wb = u;
    } else {
        double th = acos(dot), s = sin(th);
        wa = sin((1 - u) * th) / s;
        wb = sin(u * th) / s;
    }
    double len = 0;
    for (int i = 0; i < 4; i++) {
        q[i] = wa * a[i] + sign * wb * b[i];
        len += q[i] * q[i];
    }
    len = sqrt(len);
    for (int i = 0; i < 4; i++) out[i] = (float)(q[i] / len);
}

/* The nodes at time t: rest TRS, then every channel sampled at t. 0 on success. */
static int gl_pose(const gl_doc *d, float t, gl_scene *s)
{
    const cJSON *nodes = gl_get(d->json, "nodes");
    s->node_num = cJSON_GetArraySize(nodes);
    s->node = calloc((size_t)s->node_num + 1, sizeof *s->node);
    if (!s->node) return -1;
    for (int i = 0; i < s->node_num; i++) {
        gl_node *n = &s->node[i];
        const cJSON *o = cJSON_GetArrayItem(nodes, i);
        n->parent = -1;
        n->r[3] = 1;
        n->s[0] = n->s[1] = n->s[2] = 1;
        if (gl_get(o, "matrix")) return -1; /* niff writes TRS only */
        gl_read_floats(gl_get(o, "translation"), n->t, 3);
        gl_read_floats(gl_get(o, "rotation"), n->r, 4);
        gl_read_floats(gl_get(o, "scale"), n->s, 3);
        int mesh = gl_int(o, "mesh", -1);
        const cJSON *w = mesh >= 0 ? gl_get(gl_at(d, "meshes", mesh), "weights") : NULL;
        n->weight_num = w ? cJSON_GetArraySize(w) : 0;
        if (n->weight_num > 256) return -1;
        gl_read_floats(w, n->weights, n->weight_num);
    }
    for (int i = 0; i < s->node_num; i++) {
        const cJSON *ch = gl_get(cJSON_GetArrayItem(nodes, i), "children"), *c;
        cJSON_ArrayForEach(c, ch)
        {
            int k = (int)c->valuedouble;
            if (k < 0 || k >= s->node_num || s->node[k].parent != -1) return -1;
            s->node[k].parent = i;
        }
    }
    const cJSON *anims = gl_get(d->json, "animations"), *anim;
    cJSON_ArrayForEach(anim, anims)
    {
        const cJSON *chans = gl_get(anim, "channels"), *samplers = gl_get(anim, "samplers"), *ch;
        cJSON_ArrayForEach(ch, chans)
        {
            const cJSON *smp = cJSON_GetArrayItem(samplers, gl_int(ch, "sampler", -1));
            const cJSON *target = gl_get(ch, "target");
            int node = gl_int(target, "node", -1), nin, cin, nout, cout;
            const char *path = cJSON_GetStringValue(gl_get(target, "path"));
            const char *interp = cJSON_GetStringValue(gl_get(smp, "interpolation"));
            if (!smp || node < 0 || node >= s->node_num || !path) return -1;
            float *in = gl_accessor(d, gl_int(smp, "input", -1), &nin, &cin);
            float *out = gl_accessor(d, gl_int(smp, "output", -1), &nout, &cout);
            if (!in || !out || nin < 1) {
                free(in);
                free(out);
                return -1;
            }
            gl_node *n = &s->node[node];
            int width = strcmp(path, "rotation") == 0  ? 4
                        : strcmp(path, "weights") == 0 ? n->weight_num
                                                       : 3;
            float *dst = strcmp(path, "translation") == 0 ? n->t
                         : strcmp(path, "rotation") == 0  ? n->r
                         : strcmp(path, "scale") == 0     ? n->s
                                                          : n->weights;
            if ((long)nout * cout != (long)nin * width) {
                free(in);
                free(out);
                return -1;
            }
            int k = 0;
            while (k + 1 < nin && !(t < in[k + 1])) k++;
            float u = 0;
            if (k + 1 < nin && t > in[k]) u = (t - in[k]) / (in[k + 1] - in[k]);
            if (t <= in[0]) k = 0, u = 0;
            if (interp && strcmp(interp, "STEP") == 0) u = 0;
            const float *a = &out[(size_t)k * width],
                        *b = k + 1 < nin ? &out[(size_t)(k + 1) * width] : a;
            if (width == 4 && dst == n->r)
                gl_slerp(a, b, u, dst);
            else
                for (int i = 0; i < width; i++) dst[i] = a[i] + u * (b[i] - a[i]);
            free(in);
            free(out);
        }
    }
    return 0;
}

static void gl_trs_matrix(const gl_node *n, double m[16])
{
    double x = n->r[0], y = n->r[1], z = n->r[2], w = n->r[3];
    double r[9] = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),
                   2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
                   2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y)};
    /* column-major: column c = R column c times scale c */
    for (int c = 0; c < 3; c++)
        for (int row = 0; row < 3; row++) m[4 * c + row] = r[3 * c + row] * n->s[c];
    m[3] = m[7] = m[11] = 0;
    m[12] = n->t[0];
    m[13] = n->t[1];
    m[14] = n->t[2];
    m[15] = 1;
}

static void gl_mul(const double a[16], const double b[16], double out[16])
{
    double r[16];
    for (int c = 0; c < 4; c++)
        for (int row = 0; row < 4; row++) {
            double v = 0;
            for (int k = 0; k < 4; k++) v += a[4 * k + row] * b[4 * c + k];
            r[4 * c + row] = v;
        }
    memcpy(out, r, sizeof r);
}

static const double *gl_world(gl_scene *s, int i)
{
    gl_node *n = &s->node[i];
    if (n->done) return n->world;
    double local[16];
    gl_trs_matrix(n, local);
    if (n->parent >= 0)
        gl_mul(gl_world(s, n->parent), local, n->world);
    else
        memcpy(n->world, local, sizeof local);
    n->done = 1;
    return n->world;
}

/* World positions of the mesh of node `node` at the scene's time: the
 * POSITION of primitive 0 (niff's primitives share one), morphed with the
 * node's weights, then skinned or moved by the node's world matrix.
 * *count vertices, 3 floats each (double precision). NULL on failure. */
static double *gl_mesh_world(const gl_doc *d, gl_scene *s, int node, int *count)
{
    const cJSON *o = gl_at(d, "nodes", node);
    const cJSON *mesh = gl_at(d, "meshes", gl_int(o, "mesh", -1));
    const cJSON *prim = cJSON_GetArrayItem(gl_get(mesh, "primitives"), 0);
    const cJSON *attr = gl_get(prim, "attributes");
    int n, c;
    if (!prim) return NULL;
    float *pos = gl_accessor(d, gl_int(attr, "POSITION", -1), &n, &c);
    if (!pos || c != 3) {
        free(pos);
        return NULL;
    }
    double *out = malloc(((size_t)n * 3 + 1) * sizeof *out);
    double *p = malloc(((size_t)n * 3 + 1) * sizeof *p);
    if (!out || !p) goto fail;
    for (size_t i = 0; i < 3 * (size_t)n; i++) p[i] = pos[i];
    const cJSON *targets = gl_get(prim, "targets");
    for (int t = 0; t < cJSON_GetArraySize(targets) && t < s->node[node].weight_num; t++) {
        float w = s->node[node].weights[t];
        if (w == 0) continue;
        int tn, tc;
        float *dp =
            gl_accessor(d, gl_int(cJSON_GetArrayItem(targets, t), "POSITION", -1), &tn, &tc);
        if (!dp || tn != n || tc != 3) {
            free(dp);
            goto fail;
        }
        for (size_t i = 0; i < 3 * (size_t)n; i++) p[i] += (double)w * dp[i];
        free(dp);
    }
    int skin = gl_int(o, "skin", -1);
    if (skin < 0) {
        const double *m = gl_world(s, node);
        for (int v = 0; v < n; v++)
            for (int r = 0; r < 3; r++)
                out[3 * v + r] =
                    m[r] * p[3 * v] + m[4 + r] * p[3 * v + 1] + m[8 + r] * p[3 * v + 2] + m[12 + r];
    } else {
        const cJSON *sk = gl_at(d, "skins", skin), *joints = gl_get(sk, "joints");
        int jn = cJSON_GetArraySize(joints), in, ic;
        float *ibm = gl_accessor(d, gl_int(sk, "inverseBindMatrices", -1), &in, &ic);
        double *jm = malloc(((size_t)jn * 16 + 1) * sizeof *jm);
        if (!ibm || in != jn || ic != 16 || !jm) {
            free(ibm);
            free(jm);
            goto fail;
        }
        for (int k = 0; k < jn; k++) {
            double b[16];
            for (int i = 0; i < 16; i++) b[i] = ibm[16 * k + i];
            gl_mul(gl_world(s, (int)cJSON_GetArrayItem(joints, k)->valuedouble), b, &jm[16 * k]);
        }
        memset(out, 0, 3 * (size_t)n * sizeof *out);
        for (int set = 0; set < 2; set++) {
            char jk[16], wk[16];
            snprintf(jk, sizeof jk, "JOINTS_%d", set);
            snprintf(wk, sizeof wk, "WEIGHTS_%d", set);
            if (!gl_get(attr, jk)) continue;
            int a1, c1, a2, c2;
            float *jj = gl_accessor(d, gl_int(attr, jk, -1), &a1, &c1);
            float *ww = gl_accessor(d, gl_int(attr, wk, -1), &a2, &c2);
            if (!jj || !ww || a1 != n || a2 != n || c1 != 4 || c2 != 4) {
                free(jj);
                free(ww);
                free(ibm);
                free(jm);
                goto fail;
            }
            for (int v = 0; v < n; v++)
                for (int k = 0; k < 4; k++) {
                    double w = ww[4 * v + k];
                    int j = (int)jj[4 * v + k];
                    if (w == 0 || j < 0 || j >= jn) continue;
                    const double *m = &jm[16 * j];
                    for (int r = 0; r < 3; r++)
                        out[3 * v + r] += w * (m[r] * p[3 * v] + m[4 + r] * p[3 * v + 1] +
                                               m[8 + r] * p[3 * v + 2] + m[12 + r]);
                }
            free(jj);
            free(ww);
        }
        free(ibm);
        free(jm);
    }
    free(pos);
    free(p);
    *count = n;
    return out;
fail:
    free(pos);
    free(p);
    free(out);
    return NULL;
}

static void gl_scene_free(gl_scene *s)
{
    free(s->node);
    memset(s, 0, sizeof *s);
}

#endif
