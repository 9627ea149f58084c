/* niff import on Debian's assimp-testmodels (/usr/share/assimp/models): every
 * output checks with 0 errors and rewrites byte-identically, and niff pose
 * (the CLI, --json) reproduces the skinned mesh Assimp's own scene gives at
 * that time, computed here from Assimp's node animation and bone offset
 * matrices with linear blend skinning (nothing of src/import/ is used), after
 * the documented pruning; the pruning's own error is printed beside it. Bad
 * input: exit 1, a named error, no output file.
 *
 * Built only with the Assimp front end (CMakeLists.txt); the models are a
 * Debian package (assimp-testmodels): a missing one skips, and fails under
 * NIFF_REQUIRE_REAL=1. */
#define _POSIX_C_SOURCE 200809L /* for test_util.h */
#include <assimp/cimport.h>
#include <assimp/scene.h>
#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <niff/check.h>
#include <niff/niff.h>
#ifdef NIFF_HAVE_SPNG
#include <spng.h>
#endif

#include "niff_assimp.h"
#include "test.h"
#include "test_util.h"

#define MODELS "/usr/share/assimp/models"

/* The documented pruning (docs/import.md): weights below 1 %, beyond the 4
 * largest, dropped; the rest renormalised. */
#define MIN_WEIGHT 0.01f
#define MAX_NODES  4

/* ---- Assimp's pose at a time ------------------------------------------------------ */

typedef struct ref {
    const struct aiScene *ai;
    const struct aiAnimation *anim; /* the one niff import takes: the first */
    const struct aiNode **node;     /* depth first, parents before children */
    uint32_t *parent, node_num;
    double (*world)[16];
    double seconds_per_frame; /* of the NIFF frames compared: 1/30 s unless --fps */
    double frame_offset;      /* NIFF frame of the animation's time 0 (--animation all) */
} ref;

static void from_ai(const struct aiMatrix4x4 *m, double o[16])
{
    const double r[16] = {m->a1, m->a2, m->a3, m->a4, m->b1, m->b2, m->b3, m->b4,
                          m->c1, m->c2, m->c3, m->c4, 0,     0,     0,     1};
    memcpy(o, r, sizeof r);
}

static void mul(double o[16], const double a[16], const double b[16])
{
    double t[16];
    for (int r = 0; r < 4; r++)
        for (int c = 0; c < 4; c++) {
            t[r * 4 + c] = 0;
            for (int k = 0; k < 4; k++) t[r * 4 + c] += a[r * 4 + k] * b[k * 4 + c];
        }
    memcpy(o, t, sizeof t);
}

static void point(const double m[16], const struct aiVector3D *v, double o[3])
{
    for (int r = 0; r < 3; r++)
        o[r] = m[r * 4] * v->x + m[r * 4 + 1] * v->y + m[r * 4 + 2] * v->z + m[r * 4 + 3];
}

static uint32_t add_nodes(ref *r, const struct aiNode *n, uint32_t parent)
{
    uint32_t id = r->node_num++;
    r->node[id] = n;
    r->parent[id] = parent;
    for (unsigned i = 0; i < n->mNumChildren; i++) add_nodes(r, n->mChildren[i], id);
    return id;
}

static uint32_t count(const struct aiNode *n)
{
    uint32_t c = 1;
    for (unsigned i = 0; i < n->mNumChildren; i++) c += count(n->mChildren[i]);
    return c;
}

static int ref_open(ref *r, const char *path)
{
    memset(r, 0, sizeof *r);
    r->seconds_per_frame = 1.0 / 30;
    r->ai = aiImportFile(path, niff_assimp_postprocess());
    if (!r->ai) return 0;
    r->anim = r->ai->mNumAnimations ? r->ai->mAnimations[0] : NULL;
    uint32_t n = count(r->ai->mRootNode);
    r->node = calloc(n, sizeof *r->node);
    r->parent = calloc(n, sizeof *r->parent);
    r->world = calloc(n, sizeof *r->world);
    add_nodes(r, r->ai->mRootNode, NIFF_NONE);
    return 1;
}

static void ref_close(ref *r)
{
    if (r->ai) aiReleaseImport(r->ai);
    free(r->node);
    free(r->parent);
    free(r->world);
}

static uint32_t ref_node(const ref *r, const char *name)
{
    for (uint32_t i = 0; i < r->node_num; i++)
        if (strcmp(r->node[i]->mName.data, name) == 0) return i;
    return NIFF_NONE;
}

/* Key lists as Assimp defines them: linear, spherical for rotations, the
 * end value held outside the keys. A rotation key is a rotation: the
 * quaternion is normalised before it becomes a matrix (simple_skin.gltf's
 * keys are up to 5e-4 off unit length, which Assimp's formula would turn
 * into a scale of the same size; niff import normalises them too). */
static void vec_at(const struct aiVectorKey *k, unsigned n, double t, double o[3])
{
    unsigned i = 0;
    while (i + 1 < n && k[i + 1].mTime <= t) i++;
    double u = 0;
    if (i + 1 < n && t > k[i].mTime) u = (t - k[i].mTime) / (k[i + 1].mTime - k[i].mTime);
    const struct aiVector3D *a = &k[i].mValue, *b = &k[i + 1 < n ? i + 1 : i].mValue;
    o[0] = a->x + (b->x - a->x) * u, o[1] = a->y + (b->y - a->y) * u,
    o[2] = a->z + (b->z - a->z) * u;
}

static void quat_at(const struct aiQuatKey *k, unsigned n, double t, struct aiQuaternion *o)
{
    unsigned i = 0;
    while (i + 1 < n && k[i + 1].mTime <= t) i++;
    float u = 0;
    if (i + 1 < n && t > k[i].mTime) u = (float)((t - k[i].mTime) / (k[i + 1].mTime - k[i].mTime));
    struct aiQuaternion a = k[i].mValue, b = k[i + 1 < n ? i + 1 : i].mValue;
    aiQuaternionNormalize(&a);
    aiQuaternionNormalize(&b);
    aiQuaternionInterpolate(o, &a, &b, u);
}

/* Every node's world matrix at `ticks`. */
static void ref_pose(ref *r, double ticks)
{
    for (uint32_t i = 0; i < r->node_num; i++) {
        const struct aiNode *n = r->node[i];
        double local[16];
        from_ai(&n->mTransformation, local);
        for (unsigned c = 0; r->anim && c < r->anim->mNumChannels; c++) {
            const struct aiNodeAnim *ch = r->anim->mChannels[c];
            if (strcmp(ch->mNodeName.data, n->mName.data) != 0 || ref_node(r, n->mName.data) != i)
                continue;
            struct aiVector3D rs, rt;
            struct aiQuaternion rq;
            aiDecomposeMatrix(&n->mTransformation, &rs, &rq, &rt); /* a missing key list keeps it */
            double t[3] = {rt.x, rt.y, rt.z}, s[3] = {rs.x, rs.y, rs.z};
            struct aiQuaternion q = rq;
            if (ch->mNumPositionKeys) vec_at(ch->mPositionKeys, ch->mNumPositionKeys, ticks, t);
            if (ch->mNumScalingKeys) vec_at(ch->mScalingKeys, ch->mNumScalingKeys, ticks, s);
            if (ch->mNumRotationKeys) quat_at(ch->mRotationKeys, ch->mNumRotationKeys, ticks, &q);
            struct aiMatrix3x3 m3;
            aiQuaternionNormalize(&q);
            aiMatrix3FromQuaternion(&m3, &q);
            const double rot[9] = {m3.a1, m3.a2, m3.a3, m3.b1, m3.b2, m3.b3, m3.c1, m3.c2, m3.c3};
            for (int a = 0; a < 3; a++) {
                for (int b = 0; b < 3; b++) local[a * 4 + b] = rot[a * 3 + b] * s[b];
                local[a * 4 + 3] = t[a];
            }
            break;
        }
        if (r->parent[i] == NIFF_NONE)
            memcpy(r->world[i], local, sizeof local);
        else
            mul(r->world[i], r->world[r->parent[i]], local);
    }
}

/* Skinned vertex v of mesh m (shown by node `holder`): raw = Assimp's
 * weights as they are, pruned = after the documented pruning. A bone that
 * names no node moves with the mesh's node at its bind pose (docs/import.md). */
static void ref_skin(const ref *r, const struct aiMesh *m, uint32_t holder, unsigned v,
                     double raw[3], double pruned[3])
{
    double w[64], p[64][3];
    unsigned n = 0;
    raw[0] = raw[1] = raw[2] = 0;
    for (unsigned b = 0; b < m->mNumBones && n < 64; b++) {
        const struct aiBone *bone = m->mBones[b];
        for (unsigned k = 0; k < bone->mNumWeights; k++) {
            if (bone->mWeights[k].mVertexId != v || !(bone->mWeights[k].mWeight > 0)) continue;
            double off[16], bw[16];
            uint32_t node = ref_node(r, bone->mName.data);
            from_ai(&bone->mOffsetMatrix, off);
            if (node != NIFF_NONE) {
                mul(bw, r->world[node], off);
            } else { /* world = mesh node · O⁻¹, so bw = mesh node's world */
                memcpy(bw, r->world[holder], sizeof bw);
            }
            point(bw, &m->mVertices[v], p[n]);
            w[n] = bone->mWeights[k].mWeight;
            for (int c = 0; c < 3; c++) raw[c] += w[n] * p[n][c];
            n++;
        }
    }
    for (unsigned i = 0; i < n; i++) /* largest first, the earlier bone on a tie */
        for (unsigned j = i + 1; j < n; j++)
            if (w[j] > w[i]) {
                double t = w[i], tp[3];
                w[i] = w[j], w[j] = t;
                memcpy(tp, p[i], sizeof tp), memcpy(p[i], p[j], sizeof tp),
                    memcpy(p[j], tp, sizeof tp);
            }
    double sum = 0;
    unsigned keep = 0;
    while (keep < n && keep < MAX_NODES && (float)w[keep] >= MIN_WEIGHT) sum += w[keep++];
    pruned[0] = pruned[1] = pruned[2] = 0;
    for (unsigned i = 0; i < keep; i++)
        for (int c = 0; c < 3; c++) pruned[c] += w[i] / sum * p[i][c];
}

/* ---- niff's side -------------------------------------------------------------------- */

static cJSON *run_json(const char *const *args)
{
    run_result rr = run_cli(args);
    cJSON *j = rr.status == 0 && rr.out.data ? cJSON_Parse(rr.out.data) : NULL;
    if (!j) TEST_FAIL_("niff %s %s: exit %d: %s", args[0], args[1], rr.status, rr.err.data);
    run_free(&rr);
    return j;
}

static double num(const cJSON *o, const char *key)
{
    const cJSON *x = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(x) ? x->valuedouble : NAN;
}

static void position(const cJSON *parts, uint32_t index, uint32_t vtx, double o[3])
{
    const cJSON *p = cJSON_GetArrayItem(
        cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(parts, (int)index), "positions"),
        (int)vtx);
    for (int c = 0; c < 3; c++)
        o[c] = cJSON_GetArrayItem(p, c) ? cJSON_GetArrayItem(p, c)->valuedouble : NAN;
}

static double dist(const double a[3], const double b[3])
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                (a[2] - b[2]) * (a[2] - b[2]));
}

static int is_triangles(const struct aiMesh *m)
{
    return (m->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) != 0;
}

/* Largest distances (niff vs pruned skin, pruned vs raw) over every triangle
 * corner of every mesh, at `frame`. */
static void compare(const ref *r, const niff_file *f, const char *out, double frame,
                    double *residual, double *pruning)
{
    char t[32];
    snprintf(t, sizeof t, "%.6f", frame);
    cJSON *pose = run_json(ARGS("pose", out, "--time", t, "--json"));
    *residual = *pruning = INFINITY;
    if (!pose) return;
    double tps = r->anim && r->anim->mTicksPerSecond > 0 ? r->anim->mTicksPerSecond : 25.0;
    ref_pose((ref *)r, (frame - r->frame_offset) * r->seconds_per_frame * tps);
    const cJSON *envs = cJSON_GetObjectItemCaseSensitive(pose, "envelopes");
    const cJSON *nodes = cJSON_GetObjectItemCaseSensitive(pose, "nodes");
    uint32_t env = 0, tg = 0;
    double res = 0, pru = 0;
    for (uint32_t i = 0; i < r->node_num; i++) {
        const struct aiNode *n = r->node[i];
        int skinned = 0, rigid = 0;
        for (unsigned k = 0; k < n->mNumMeshes; k++) {
            const struct aiMesh *m = r->ai->mMeshes[n->mMeshes[k]];
            if (!is_triangles(m)) continue;
            if (m->mNumBones)
                skinned = 1;
            else
                rigid = 1;
        }
        if (skinned) { /* EnvelopeTri j is the node's j-th skinned triangle */
            const niff_envelope *e = &f->envelope_list.envelope[env];
            const cJSON *je = cJSON_GetArrayItem(envs, (int)env);
            const cJSON *part[3] = {cJSON_GetObjectItemCaseSensitive(je, "full_weighted_parts"),
                                    cJSON_GetObjectItemCaseSensitive(je, "weighted_parts"),
                                    cJSON_GetObjectItemCaseSensitive(je, "morph_parts")};
            uint32_t tri = 0;
            for (unsigned k = 0; k < n->mNumMeshes; k++) {
                const struct aiMesh *m = r->ai->mMeshes[n->mMeshes[k]];
                if (!is_triangles(m) || !m->mNumBones) continue;
                for (unsigned fi = 0; fi < m->mNumFaces; fi++) {
                    if (m->mFaces[fi].mNumIndices != 3) continue;
                    for (int c = 0; c < 3 && tri < e->envelope_tri_num; c++) {
                        const niff_envelope_vtx *v = &e->envelope_tri[tri].envelope_vtx[c];
                        int kind = v->kind_of_envelope_part == NIFF_TAG_FULL_WEIGHTED_PART ? 0
                                   : v->kind_of_envelope_part == NIFF_TAG_WEIGHTED_PART    ? 1
                                                                                           : 2;
                        double got[3], raw[3], want[3];
                        position(part[kind], v->envelope_part_index, v->vtx_index, got);
                        ref_skin(r, m, i, m->mFaces[fi].mIndices[c], raw, want);
                        res = fmax(res, isnan(got[0]) ? INFINITY : dist(got, want));
                        pru = fmax(pru, dist(raw, want));
                    }
                    tri++;
                }
            }
            CHECK_EQ_U32(tri, e->envelope_tri_num);
            env++;
        }
        if (rigid) { /* Tri j of the node's TriGroup is its j-th rigid triangle */
            const niff_tri_group *g = &f->tri_list.tri_group[tg];
            const niff_vtx_group *vg = &f->vtx_list.vtx_group[g->vtx.group_index[0]];
            uint32_t obj = NIFF_NONE;
            for (uint32_t s = 0; s < f->shape_list.shape_num && obj == NIFF_NONE; s++) {
                const niff_shape *sh = &f->shape_list.shape[s];
                if (sh->kind_of_node_for_geometry != NIFF_TAG_TRI_GROUP || sh->shape_tri_link != tg)
                    continue;
                for (uint32_t o = 0; o < f->obj_list.obj_num; o++)
                    if (f->obj_list.obj[o].obj_shape_link == s) obj = o;
            }
            const cJSON *w =
                cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(nodes, (int)obj), "world");
            double m4[16] = {0};
            for (int a = 0; a < 4; a++)
                for (int b = 0; b < 4; b++)
                    m4[a * 4 + b] = cJSON_GetArrayItem(cJSON_GetArrayItem(w, a), b)->valuedouble;
            uint32_t tri = 0;
            for (unsigned k = 0; k < n->mNumMeshes; k++) {
                const struct aiMesh *m = r->ai->mMeshes[n->mMeshes[k]];
                if (!is_triangles(m) || m->mNumBones) continue;
                for (unsigned fi = 0; fi < m->mNumFaces; fi++) {
                    if (m->mFaces[fi].mNumIndices != 3) continue;
                    const niff_tri *nt = &g->tri[tri++];
                    const uint32_t vi[3] = {nt->vtx_index0, nt->vtx_index1, nt->vtx_index2};
                    for (int c = 0; c < 3; c++) {
                        const niff_vtx *x = &vg->vtx[vi[c]];
                        struct aiVector3D pv = {x->x_coordinate, x->y_coordinate, x->z_coordinate};
                        double got[3], want[3];
                        point(m4, &pv, got);
                        point(r->world[i], &m->mVertices[m->mFaces[fi].mIndices[c]], want);
                        res = fmax(res, dist(got, want));
                    }
                }
            }
            tg++;
        }
    }
    CHECK_EQ_U32(env, f->envelope_list.envelope_num);
    CHECK_EQ_U32(tg, f->tri_list.tri_group_num);
    *residual = res;
    *pruning = pru;
    cJSON_Delete(pose);
}

/* ---- one model ------------------------------------------------------------------------- */

static int models_present(const char *path)
{
    if (access(path, R_OK) == 0) return 1;
    return 0;
}

#define NEED_MODEL(path)                                                               \
    do {                                                                               \
        if (!models_present(path)) {                                                   \
            if (test_require_shared()) {                                               \
                TEST_FAIL_("%s is missing (apt-get install assimp-testmodels)", path); \
                return;                                                                \
            }                                                                          \
            SKIP("assimp-testmodels is not installed");                                \
        }                                                                              \
    } while (0)

/* Key range of the animation in frames (r->seconds_per_frame), or 0..0. */
static void key_range(const ref *r, double *lo, double *hi)
{
    *lo = INFINITY, *hi = -INFINITY;
    for (unsigned c = 0; r->anim && c < r->anim->mNumChannels; c++) {
        const struct aiNodeAnim *ch = r->anim->mChannels[c];
        for (unsigned k = 0; k < ch->mNumRotationKeys; k++)
            *lo = fmin(*lo, ch->mRotationKeys[k].mTime),
            *hi = fmax(*hi, ch->mRotationKeys[k].mTime);
        for (unsigned k = 0; k < ch->mNumPositionKeys; k++)
            *lo = fmin(*lo, ch->mPositionKeys[k].mTime),
            *hi = fmax(*hi, ch->mPositionKeys[k].mTime);
    }
    if (!(*lo <= *hi)) {
        *lo = *hi = 0;
        return;
    }
    double tps = r->anim->mTicksPerSecond > 0 ? r->anim->mTicksPerSecond : 25.0;
    *lo = *lo / tps / r->seconds_per_frame, *hi = *hi / tps / r->seconds_per_frame;
}

/* Imports `model`, checks and rewrites the output, and compares poses at
 * three whole frames (exact: the keys sample the source there) and three
 * between frames (exact too where the source's keys fall on frames; else
 * within what the report's fit_error allows). Frames are
 * `seconds_per_frame` long (the report must say so); the largest residual
 * at the whole and the between frames, relative to the model size, goes to
 * worst[0] and worst[1] when worst is not NULL, and the residual at each of
 * the `more_num` frames `more` (compared too, checked by the caller) to
 * more_res. Returns the report. */
static cJSON *model_at(const char *rel, const char *const *extra, double seconds_per_frame,
                       double worst[2], const double *more, int more_num, double *more_res)
{
    char path[512], out[512], out2[512];
    snprintf(path, sizeof path, "%s/%s", MODELS, rel);
    tmp_path(out, sizeof out, "model.niff");
    tmp_path(out2, sizeof out2, "model2.niff");
    const char *args[12] = {"import", path, "-o", out, "--json"};
    int na = 5;
    for (; extra && *extra && na < 11; extra++) args[na++] = *extra;
    args[na] = NULL;
    cJSON *rep = run_json(args);
    if (!rep) return NULL;
    const cJSON *rep_an = cJSON_GetObjectItemCaseSensitive(rep, "animation");
    if (cJSON_IsObject(rep_an))
        CHECK_NEAR(num(rep_an, "seconds_per_frame"), seconds_per_frame, 1e-6 * seconds_per_frame);
    if (worst) worst[0] = worst[1] = 0;
    /* checks with 0 errors (and 0 warnings), rewrites byte-identically */
    run_result rr = run_cli(ARGS("check", out));
    CHECK_EQ_INT(rr.status, 0);
    CHECK(rr.err.data && strstr(rr.err.data, ": 0 errors, 0 warnings"));
    run_free(&rr);
    rr = run_cli(ARGS("rewrite", out, out2));
    CHECK_EQ_INT(rr.status, 0);
    run_free(&rr);
    test_buf a = slurp(out), b = slurp(out2);
    CHECK(a.data && b.data && a.size == b.size && memcmp(a.data, b.data, a.size) == 0);
    free(a.data);
    free(b.data);

    niff_error err;
    niff_file *f = niff_read_file(out, NULL, &err);
    ref r;
    CHECK(f != NULL);
    CHECK(ref_open(&r, path));
    r.seconds_per_frame = seconds_per_frame;
    if (f && r.ai) {
        double size = num(rep, "model_size"), lo, hi, fit;
        const cJSON *an = cJSON_GetObjectItemCaseSensitive(rep, "animation");
        fit = cJSON_IsObject(an) ? num(an, "fit_error") : 0;
        key_range(&r, &lo, &hi);
        double span = hi - lo, frames[6];
        frames[0] = ceil(lo + 0.25 * span);
        frames[1] = floor(lo + 0.5 * span);
        frames[2] = floor(lo + 0.9 * span);
        for (int k = 3; k < 6; k++) frames[k] = frames[k % 3] + 0.25 + 0.25 * (k - 3); /* between */
        if (span <= 0)
            for (int k = 0; k < 6; k++) frames[k] = k * 1.5;
        for (int k = 0; k < 6; k++) {
            double res, pru;
            compare(&r, f, out, frames[k], &res, &pru);
            printf("  %-40s frame %8.2f  residual %.3g  pruning %.3g  (of the model size %.5g)\n",
                   rel, frames[k], res / size, pru / size, size);
            if (worst) worst[k >= 3] = fmax(worst[k >= 3], res / size);
            if (k < 3 || fit <= 1e-6)
                CHECK(res <= 1e-4 * size);
            else /* between frames the resampling error, chains of bones adding up */
                CHECK(res <= (1e-4 + 20 * fit) * size);
        }
        for (int k = 0; k < more_num; k++) {
            double res, pru;
            compare(&r, f, out, more[k], &res, &pru);
            more_res[k] = res / size;
        }
    }
    ref_close(&r);
    niff_free(f);
    return rep;
}

static cJSON *model(const char *rel, const char *const *extra)
{
    return model_at(rel, extra, 1.0 / 30, NULL, NULL, 0, NULL);
}

static const cJSON *get(const cJSON *o, const char *a, const char *b)
{
    const cJSON *x = cJSON_GetObjectItemCaseSensitive(o, a);
    return b ? cJSON_GetObjectItemCaseSensitive(x, b) : x;
}

static void test_simple_skin(void)
{
    NEED_CLI();
    NEED_MODEL(MODELS "/glTF2/simple_skin/simple_skin.gltf");
    cJSON *j = model("glTF2/simple_skin/simple_skin.gltf", NULL);
    if (!j) return;
    /* two joints: the vertices below each move with one, the middle ring with both */
    CHECK_EQ_INT(num(get(j, "parts", NULL), "full_weighted"), 2);
    CHECK_EQ_INT(num(get(j, "parts", NULL), "weighted"), 1);
    CHECK_EQ_INT(num(get(j, "vertices", NULL), "source"), 10);
    CHECK_EQ_INT(num(j, "envelope_tris"), 8);
    CHECK_NEAR(num(get(j, "animation", NULL), "seconds_per_frame"), 1.0 / 30, 1e-7);
    CHECK_NEAR(num(j, "seconds_per_frame"), 1.0 / 30, 1e-7);
    CHECK_EQ_INT(num(get(j, "animation", NULL), "frame_rate"), 30);
    CHECK(num(get(j, "animation", NULL), "fit_error") < 1e-6);
    cJSON_Delete(j);
}

static void test_anim_test_x(void)
{
    NEED_CLI();
    NEED_MODEL(MODELS "/X/anim_test.x");
    cJSON *j = model("X/anim_test.x", NULL);
    if (!j) return;
    /* joint3 and joint4 name no frame of the file: Objs of their own */
    const cJSON *notes = get(j, "notes", NULL);
    CHECK(cJSON_GetArraySize(notes) >= 2 &&
          strstr(cJSON_GetArrayItem(notes, 0)->valuestring, "joint3 names no node"));
    CHECK_EQ_INT(num(j, "objs"), 8);
    CHECK_EQ_INT(num(get(j, "vertices", NULL), "source"), 485);
    cJSON_Delete(j);
}

static void test_huesitos_fbx(void)
{
    NEED_CLI();
    NEED_MODEL(MODELS "/FBX/huesitos.fbx");
    cJSON *j = model("FBX/huesitos.fbx", NULL);
    if (!j) return;
    CHECK_EQ_INT(num(get(j, "animation", NULL), "animated_objs"), 10);
    CHECK_EQ_INT(num(get(j, "vertices", NULL), "envelope"), 128);
    cJSON_Delete(j);
}

static void test_simple_cube_md5(void)
{
    NEED_CLI();
    NEED_MODEL(MODELS "/MD5/SimpleCube.md5mesh");
    cJSON *j = model("MD5/SimpleCube.md5mesh", NULL);
    if (!j) return;
    CHECK(cJSON_IsNull(get(j, "animation", NULL)));
    CHECK_EQ_INT(num(j, "seconds_per_frame"), 0);
    CHECK_EQ_INT(num(get(j, "parts", NULL), "weighted"), 1);
    cJSON_Delete(j);
}

/* The source's key spacing in seconds (Assimp's own numbers: the first
 * channel's first two rotation keys), which --fps source must take. */
static double source_spacing(const char *path)
{
    const struct aiScene *ai = aiImportFile(path, 0);
    double spf = NAN;
    if (ai && ai->mNumAnimations && ai->mAnimations[0]->mNumChannels &&
        ai->mAnimations[0]->mChannels[0]->mNumRotationKeys > 1) {
        const struct aiAnimation *an = ai->mAnimations[0];
        const struct aiQuatKey *k = an->mChannels[0]->mRotationKeys;
        spf = (k[1].mTime - k[0].mTime) / an->mTicksPerSecond;
    }
    if (ai) aiReleaseImport(ai);
    return spf;
}

/* --fps source: one frame per source key, so every source key is on a
 * whole frame and no frame is bracketed. The rotation between two keys is
 * then one HERMITE segment of a frame, which the fit cannot split (keys
 * are whole frames): it follows the source's slerp as closely as a cubic in
 * Euler angles can over the turn of one key. anim_test.x's joint2 turns up
 * to 0.233 rad a key: 1.28e-6 of the model size at worst between frames
 * (the fit error 5.17e-6 rad). 01_01.bvh turns at most a few degrees a key
 * (1.9e-7) except from key 0, its reference pose, to key 1 (LeftForeArm
 * 2.38 rad, fit error 0.276 rad): 0.0345 of the model size inside frame 0-1.
 * At twice the rate (--fps 48) every stretch between keys can be split
 * once, and anim_test.x is within 1e-6 everywhere. */
static void test_source_rate(void)
{
    NEED_CLI();
    NEED_MODEL(MODELS "/X/anim_test.x");
    static const char *const models[] = {"X/anim_test.x", "BVH/01_01.bvh", "X/anim_test.x"};
    /* sized for model_at's 6 extras: gcc -O3 unrolls its copy loop and cannot see the NULL */
    static const char *const source[7] = {"--fps", "source"}, *const f48[7] = {"--fps", "48"};
    static const double rate[3] = {24, 120, 48};
    double rest[3] = {0}, first[3] = {0};
    for (int i = 0; i < 3; i++) {
        char path[512];
        snprintf(path, sizeof path, "%s/%s", MODELS, models[i]);
        double spf = i < 2 ? source_spacing(path) : 1.0 / 48, worst[2], more[160], res[160];
        int n = 0;
        if (i == 0) /* keys at frames 1..24: a quarter, half and three quarters into each */
            for (int k = 1; k < 24; k++)
                for (int q = 1; q < 4; q++) more[n++] = k + q / 4.0;
        else if (i == 1) /* 2752 keys: frame 0-1, then 40 frames spread over the rest */
            for (int k = 0; k < 43; k++) more[n++] = k < 3 ? (k + 1) / 4.0 : 1.5 + (k - 3) * 68;
        else /* keys at frames 2, 4, .., 48 */
            for (int k = 2; k < 48; k++)
                for (int q = 1; q < 4; q++) more[n++] = k + q / 4.0;
        if (i < 2) CHECK_NEAR(1 / spf, rate[i], 1e-3); /* BVH: 120.000477 */
        cJSON *j = model_at(models[i], i < 2 ? source : f48, spf, worst, more, n, res);
        if (!j) continue;
        for (int k = 0; k < n; k++) {
            if (more[k] < 1)
                first[i] = fmax(first[i], res[k]);
            else
                rest[i] = fmax(rest[i], res[k]);
        }
        const cJSON *an = get(j, "animation", NULL);
        printf("  %s %s: %.9g s a frame (frame_rate %g), whole frames %.3g, between %.3g (%d "
               "more: %.4g, in frame 0-1 %.4g) of the model size; fit_error %.3g, %g keys\n",
               models[i], i < 2 ? "--fps source" : "--fps 48", spf, num(an, "frame_rate"), worst[0],
               worst[1], n, rest[i], first[i], num(an, "fit_error"), num(an, "keys"));
        CHECK_EQ_INT(num(an, "frame_rate"), rate[i]);
        CHECK(worst[0] <= 2e-7); /* whole frames: float keys */
        cJSON_Delete(j);
    }
    CHECK_NEAR(rest[0], 1.28e-6, 0.03e-6);
    CHECK(rest[1] <= 1e-6);
    CHECK_NEAR(first[1], 0.0345, 0.0005);
    CHECK(rest[2] <= 1e-6);
}

/* Every other model of the package with bones. */
static void test_more_models(void)
{
    NEED_CLI();
    NEED_MODEL(MODELS "/X/Testwuson.X");
    static const char *const more[] = {
        "X/Testwuson.X",         "X/BCN_Epileptic.X", "FBX/animation_with_skeleton.fbx",
        "MDL/MDL (HL1)/man.mdl", "SMD/WusonSMD.smd",  "Collada/box_nested_animation.dae",
        "X/test_cube_binary.x",  "BVH/01_01.bvh",
    };
    for (size_t i = 0; i < sizeof more / sizeof more[0]; i++) {
        cJSON *j = model(more[i], NULL);
        CHECK(j != NULL);
        cJSON_Delete(j);
    }
}

/* --morph on the glTF skin: its middle ring blends a parent and child that
 * turn about Z, but to +90° and to -90°: no single angle says which, so it
 * stays a WeightedPart, and the report says why. (The arm of test_import.c
 * bends one way and becomes a MorphPart.) */
static void test_morph_option(void)
{
    NEED_CLI();
    NEED_MODEL(MODELS "/glTF2/simple_skin/simple_skin.gltf");
    char out[512];
    tmp_path(out, sizeof out, "morph.niff");
    cJSON *j = run_json(ARGS("import", MODELS "/glTF2/simple_skin/simple_skin.gltf", "-o", out,
                             "--morph=9", "--json"));
    if (!j) return;
    CHECK_EQ_INT(num(get(j, "parts", NULL), "morph"), 0);
    CHECK_EQ_INT(num(get(j, "parts", NULL), "weighted"), 1);
    const cJSON *notes = get(j, "notes", NULL);
    int said = 0;
    for (int i = 0; i < cJSON_GetArraySize(notes); i++)
        if (strstr(cJSON_GetArrayItem(notes, i)->valuestring, "bends to both sides")) said = 1;
    CHECK(said);
    run_result rr = run_cli(ARGS("check", out));
    CHECK_EQ_INT(rr.status, 0);
    run_free(&rr);
    cJSON_Delete(j);
}

/* Vertex v of rigid mesh m (shown by node `holder`) with its blend shapes
 * at `ticks`: base + sum w_t (target_t - base), the weights of the morph
 * channel that names the node, linear between its keys, held at its ends
 * (glTF's relative morphing, as Assimp gives it: targets absolute). */
static void morphed(const ref *r, const struct aiMesh *m, uint32_t holder, unsigned v, double ticks,
                    struct aiVector3D *o)
{
    *o = m->mVertices[v];
    for (unsigned c = 0; r->anim && m->mNumAnimMeshes && c < r->anim->mNumMorphMeshChannels; c++) {
        const struct aiMeshMorphAnim *ch = r->anim->mMorphMeshChannels[c];
        if (strcmp(ch->mName.data, r->node[holder]->mName.data) != 0 || !ch->mNumKeys) continue;
        unsigned i = 0;
        while (i + 1 < ch->mNumKeys && ch->mKeys[i + 1].mTime <= ticks) i++;
        const struct aiMeshMorphKey *a = &ch->mKeys[i],
                                    *b = &ch->mKeys[i + 1 < ch->mNumKeys ? i + 1 : i];
        double u = b != a && ticks > a->mTime ? (ticks - a->mTime) / (b->mTime - a->mTime) : 0;
        double p[3] = {o->x, o->y, o->z};
        for (unsigned t = 0; t < m->mNumAnimMeshes; t++) {
            double wa = 0, wb = 0;
            for (unsigned j = 0; j < a->mNumValuesAndWeights; j++)
                if (a->mValues[j] == t) wa += a->mWeights[j];
            for (unsigned j = 0; j < b->mNumValuesAndWeights; j++)
                if (b->mValues[j] == t) wb += b->mWeights[j];
            double w = wa + u * (wb - wa);
            const struct aiVector3D *x = &m->mAnimMeshes[t]->mVertices[v], *y = &m->mVertices[v];
            p[0] += w * ((double)x->x - y->x), p[1] += w * ((double)x->y - y->y),
                p[2] += w * ((double)x->z - y->z);
        }
        o->x = (float)p[0], o->y = (float)p[1], o->z = (float)p[2];
        break;
    }
}

/* Triangle corners of every triangle mesh of a scene at `frame` (1/30 s), in
 * node order: skinned meshes skinned (raw weights: glTF's are normalised
 * already), the others by their node, with their blend shapes. */
static double *corners(ref *r, double frame, size_t *n)
{
    double tps = r->anim && r->anim->mTicksPerSecond > 0 ? r->anim->mTicksPerSecond : 25.0;
    double ticks = frame * r->seconds_per_frame * tps;
    ref_pose(r, ticks);
    size_t cap = 0, k = 0;
    for (uint32_t i = 0; i < r->node_num; i++)
        for (unsigned j = 0; j < r->node[i]->mNumMeshes; j++)
            cap += 9 * (size_t)r->ai->mMeshes[r->node[i]->mMeshes[j]]->mNumFaces;
    double *p = malloc((cap ? cap : 1) * sizeof *p);
    for (uint32_t i = 0; i < r->node_num; i++) {
        for (unsigned j = 0; j < r->node[i]->mNumMeshes; j++) {
            const struct aiMesh *m = r->ai->mMeshes[r->node[i]->mMeshes[j]];
            if (!is_triangles(m)) continue;
            for (unsigned f = 0; f < m->mNumFaces; f++) {
                if (m->mFaces[f].mNumIndices != 3) continue;
                for (int c = 0; c < 3; c++, k += 3) {
                    unsigned v = m->mFaces[f].mIndices[c];
                    double raw[3];
                    struct aiVector3D mv;
                    if (m->mNumBones) {
                        ref_skin(r, m, i, v, raw, &p[k]);
                    } else {
                        morphed(r, m, i, v, ticks, &mv);
                        point(r->world[i], &mv, &p[k]);
                    }
                }
            }
        }
    }
    *n = k / 3;
    return p;
}

/* niff import, then niff export to glTF: Khronos glTF-Validator runs on the
 * output in .ci/run; here the exported skin, read back by Assimp and posed
 * from its own animation, is compared with the source's at whole frames. */
static void test_round_trip_gltf(void)
{
    NEED_CLI();
    NEED_MODEL(MODELS "/X/anim_test.x");
    static const char *const models[] = {"glTF2/simple_skin/simple_skin.gltf", "X/anim_test.x",
                                         "FBX/huesitos.fbx", "MD5/SimpleCube.md5mesh"};
    for (size_t i = 0; i < sizeof models / sizeof models[0]; i++) {
        char src[512], niff[512], glb[512];
        snprintf(src, sizeof src, "%s/%s", MODELS, models[i]);
        tmp_path(niff, sizeof niff, "rt.niff");
        tmp_path(glb, sizeof glb, "rt.glb");
        run_result rr = run_cli(ARGS("import", src, "-o", niff));
        CHECK_EQ_INT(rr.status, 0);
        run_free(&rr);
        rr = run_cli(ARGS("export", niff, "-o", glb));
        CHECK_EQ_INT(rr.status, 0);
        if (rr.status) fprintf(stderr, "  %s: %s", models[i], rr.err.data);
        run_free(&rr);
        ref a, b;
        CHECK(ref_open(&a, src));
        CHECK(ref_open(&b, glb));
        if (a.ai && b.ai) {
            double lo, hi, size = 0;
            key_range(&a, &lo, &hi);
            const double frames[3] = {ceil(lo + 0.25 * (hi - lo)), floor(lo + 0.5 * (hi - lo)),
                                      floor(lo + 0.9 * (hi - lo))};
            for (int k = 0; k < 3; k++) {
                size_t na, nb;
                double *pa = corners(&a, frames[k], &na), *pb = corners(&b, frames[k], &nb), d = 0;
                double lo3[3] = {INFINITY, INFINITY, INFINITY},
                       hi3[3] = {-INFINITY, -INFINITY, -INFINITY};
                CHECK_EQ_U64(na, nb);
                for (size_t c = 0; c < na && c < nb; c++) {
                    d = fmax(d, dist(&pa[3 * c], &pb[3 * c]));
                    for (int x = 0; x < 3; x++)
                        lo3[x] = fmin(lo3[x], pa[3 * c + x]), hi3[x] = fmax(hi3[x], pa[3 * c + x]);
                }
                if (k == 0) size = dist(lo3, hi3);
                printf("  round trip %-34s frame %5.1f  glTF vs source %.3g of the size %.5g\n",
                       models[i], frames[k], d / size, size);
                CHECK(d <= 1e-4 * size);
                free(pa);
                free(pb);
            }
        }
        ref_close(&a);
        ref_close(&b);
    }
}

/* TexImg i of the file imported from `rel` (NULL on failure), with its size. */
static niff_file *import_textured(const char *rel)
{
    char src[512], out[512];
    snprintf(src, sizeof src, "%s/%s", MODELS, rel);
    tmp_path(out, sizeof out, "tex.niff");
    run_result rr = run_cli(ARGS("import", src, "-o", out));
    CHECK_EQ_INT(rr.status, 0);
    run_free(&rr);
    niff_error err;
    return niff_read_file(out, NULL, &err);
}

/* Textures arrive as RGBA8888 with row 0 at the bottom (NIFF's TexImgData):
 * man.mdl's embedded raw texels (Assimp's BGRA, top row first) and
 * BoxTextured.gltf's PNG beside it (decoded here with libspng). */
static void test_textures(void)
{
    NEED_CLI();
    NEED_MODEL(MODELS "/MDL/MDL (HL1)/man.mdl");
    niff_file *f = import_textured("MDL/MDL (HL1)/man.mdl");
    ref r;
    CHECK(f && ref_open(&r, MODELS "/MDL/MDL (HL1)/man.mdl"));
    if (f && r.ai) {
        CHECK_EQ_U32(f->tex_img_list.tex_img_num, r.ai->mNumTextures);
        for (uint32_t i = 0; i < f->tex_img_list.tex_img_num && i < r.ai->mNumTextures; i++) {
            const struct aiTexture *t = r.ai->mTextures[i];
            const niff_blob *b = &f->tex_img_list.tex_img[i].tex_img_data;
            CHECK(t->mHeight > 0);
            CHECK_EQ_U32(b->size, t->mWidth * t->mHeight * 4);
            int same = b->size == t->mWidth * t->mHeight * 4;
            for (unsigned y = 0; same && y < t->mHeight; y++)
                for (unsigned x = 0; x < t->mWidth; x++) {
                    const struct aiTexel *s = &t->pcData[(t->mHeight - 1 - y) * t->mWidth + x];
                    const uint8_t *d = b->data + ((size_t)y * t->mWidth + x) * 4;
                    if (d[0] != s->r || d[1] != s->g || d[2] != s->b || d[3] != s->a) same = 0;
                }
            CHECK(same);
        }
        /* every textured Mat shows its texture times its colour */
        uint32_t textured = 0;
        for (uint32_t i = 0; i < f->mat_list.mat_num; i++) {
            const niff_mat *m = &f->mat_list.mat[i];
            if (!m->tex_num) continue;
            textured++;
            CHECK_EQ_U32(m->mat_color_type0, NIFF_MAT_CC_NIFF_PRIM | NIFF_MAT_CC_NIFF_TEX0);
            CHECK_EQ_U32(m->mat_alpha_type0,
                         NIFF_MAT_CC_NIFF_PRIM_ALPHA | NIFF_MAT_CC_NIFF_TEX0_ALPHA);
        }
        CHECK(textured > 0);
        const niff_tex *t = &f->tex_list.tex[0];
        CHECK_EQ_U32(t->tex_type, 0x205); /* RGBA 16-bit for the converter */
        CHECK_EQ_U32(t->tex_data_area.tex_img_width, r.ai->mTextures[0]->mWidth);
    }
    ref_close(&r);
    niff_free(f);
#ifdef NIFF_HAVE_SPNG
    f = import_textured("glTF2/BoxTextured-glTF/BoxTextured.gltf");
    test_buf png = slurp(MODELS "/glTF2/BoxTextured-glTF/CesiumLogoFlat.png");
    CHECK(f && png.data);
    if (f && png.data) {
        spng_ctx *ctx = spng_ctx_new(0);
        size_t n = 0;
        struct spng_ihdr h;
        spng_set_png_buffer(ctx, png.data, png.size);
        spng_get_ihdr(ctx, &h);
        spng_decoded_image_size(ctx, SPNG_FMT_RGBA8, &n);
        uint8_t *px = malloc(n);
        CHECK(spng_decode_image(ctx, px, n, SPNG_FMT_RGBA8, SPNG_DECODE_TRNS) == 0);
        const niff_blob *b = &f->tex_img_list.tex_img[0].tex_img_data;
        CHECK_EQ_U32(b->size, n);
        size_t row = (size_t)h.width * 4;
        int same = b->size == n;
        for (uint32_t y = 0; same && y < h.height; y++)
            if (memcmp(b->data + y * row, px + (h.height - 1 - y) * row, row) != 0) same = 0;
        CHECK(same);
        CHECK_EQ_U32(f->tex_list.tex[0].tex_data_area.tex_img_width, h.width);
        free(px);
        spng_ctx_free(ctx);
    }
    free(png.data);
    niff_free(f);
#endif
}

static void expect_failure(const char *model, const char *code, const char *what)
{
    char out[512];
    tmp_path(out, sizeof out, "bad.niff");
    unlink(out);
    run_result rr = run_cli(ARGS("import", model, "-o", out));
    CHECK_EQ_INT(rr.status, 1);
    CHECK(rr.err.data && strstr(rr.err.data, code) && strstr(rr.err.data, what));
    if (!(rr.err.data && strstr(rr.err.data, code) && strstr(rr.err.data, what)))
        fprintf(stderr, "  %s: got: %s", model, rr.err.data);
    CHECK(access(out, F_OK) != 0);
    run_free(&rr);
}

static void write_text(const char *path, const char *text, size_t n)
{
    FILE *fp = fopen(path, "wb");
    if (fp) {
        fwrite(text, 1, n, fp);
        fclose(fp);
    }
}

static void test_bad_models(void)
{
    NEED_CLI();
    char p[512];
    tmp_path(p, sizeof p, "garbage.fbx");
    write_text(p, "\x01\x02garbage\x00\xff", 11);
    expect_failure(p, "E0701", "Assimp cannot read it");
    tmp_path(p, sizeof p, "nan.obj");
    static const char nan_obj[] = "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    write_text(p, nan_obj, sizeof nan_obj - 1);
    expect_failure(p, "E0703", "mesh[0](defaultobject).vertex[0].position");
    tmp_path(p, sizeof p, "missing.fbx");
    expect_failure(p, "E0701", "Assimp cannot read it");
    /* test_cube_text.x with six of its 24 weights zero: those vertices have none */
    NEED_MODEL(MODELS "/X/test_cube_text.x");
    test_buf x = slurp(MODELS "/X/test_cube_text.x");
    char *w = x.data ? strstr(x.data, "\n   SkinWeights {") : NULL; /* not the template */
    if (w) w = strstr(w, "23;"); /* the last vertex index; the weights follow */
    CHECK(w != NULL);
    if (w) {
        for (int i = 0; i < 6 && (w = strstr(w, "1.000000")) != NULL; i++, w += 8) w[0] = '0';
        tmp_path(p, sizeof p, "zero.x");
        write_text(p, x.data, x.size);
        expect_failure(p, "E0704", "mesh[0](Cube).vertex[");
    }
    free(x.data);
    run_result rr = run_cli(ARGS("import", MODELS "/X/anim_test.x"));
    CHECK_EQ_INT(rr.status, 2); /* no -o */
    run_free(&rr);
    rr = run_cli(ARGS("import", MODELS "/X/anim_test.x", "-o", "x.niff", "--max-nodes", "17"));
    CHECK_EQ_INT(rr.status, 2);
    run_free(&rr);
}

/* --verify runs the checker on the bytes written (docs/decisions.md, "The
 * import's self-check"): the same bytes as without it, and a file that
 * `niff check` passes without an error. */
static void test_verify(void)
{
    NEED_CLI();
    NEED_MODEL(MODELS "/X/anim_test.x");
    char plain[512], verified[512];
    tmp_path(plain, sizeof plain, "plain.niff");
    tmp_path(verified, sizeof verified, "verified.niff");
    run_result rr = run_cli(ARGS("import", MODELS "/X/anim_test.x", "-o", plain));
    CHECK_EQ_INT(rr.status, 0);
    run_free(&rr);
    rr = run_cli(ARGS("import", "--verify", MODELS "/X/anim_test.x", "-o", verified));
    CHECK_EQ_INT(rr.status, 0);
    run_free(&rr);
    size_t na = 0, nb = 0;
    uint8_t *a = read_file(plain, &na), *b = read_file(verified, &nb);
    CHECK(a && b && na == nb && na > 0 && memcmp(a, b, na) == 0);
    free(a);
    free(b);
    rr = run_cli(ARGS("check", plain));
    CHECK_EQ_INT(rr.status, 0);
    run_free(&rr);
}

/* --fps: a value that is not a positive number or "source" is a usage
 * error (exit 2); one the library cannot use exits 1 with E0206 naming the
 * option or the key; nothing is written either way. */
static void test_bad_fps(void)
{
    NEED_CLI();
    NEED_MODEL(MODELS "/X/anim_test.x");
    char out[512];
    tmp_path(out, sizeof out, "fps.niff");
    static const char *const usage[] = {"0", "-24", "nan", "inf", "1e400", "abc", "", "24x"};
    for (size_t i = 0; i < sizeof usage / sizeof usage[0]; i++) {
        unlink(out);
        run_result rr =
            run_cli(ARGS("import", MODELS "/X/anim_test.x", "-o", out, "--fps", usage[i]));
        CHECK_EQ_INT(rr.status, 2);
        CHECK(rr.err.data && strstr(rr.err.data, "--fps: '") &&
              strstr(rr.err.data, "is neither a positive number nor 'source'"));
        CHECK(access(out, F_OK) != 0);
        run_free(&rr);
    }
    struct {
        const char *model, *fps, *what;
    } const fail[] = {
        /* more than 10^6 frames a second */
        {"X/anim_test.x", "2e6", "opts.seconds_per_frame: seconds_per_frame must be 0"},
        /* 10^6 a second: the last key, 22.9 s, would be frame 2.29e7 */
        {"BVH/01_01.bvh", "1e6",
         "opts.seconds_per_frame: the last key (22.924909 s) would be frame 22924909 at 1e-06 s "
         "per frame: beyond frame 2^24"},
        /* keys 41.67 ticks apart, and key 6 off that grid */
        {"Collada/box_nested_animation.dae", "source",
         "animation[0].channel[0].position[6]: the source's keys are not evenly spaced"},
    };
    for (size_t i = 0; i < sizeof fail / sizeof fail[0]; i++) {
        char path[512];
        snprintf(path, sizeof path, "%s/%s", MODELS, fail[i].model);
        unlink(out);
        run_result rr = run_cli(ARGS("import", path, "-o", out, "--fps", fail[i].fps));
        CHECK_EQ_INT(rr.status, 1);
        CHECK(rr.err.data && strstr(rr.err.data, "error E0206") &&
              strstr(rr.err.data, fail[i].what));
        if (!(rr.err.data && strstr(rr.err.data, fail[i].what)))
            fprintf(stderr, "  %s --fps %s: got: %s", fail[i].model, fail[i].fps, rr.err.data);
        CHECK(access(out, F_OK) != 0);
        run_free(&rr);
    }
    /* the text report names the frame */
    run_result rr = run_cli(ARGS("import", MODELS "/X/anim_test.x", "-o", out, "--fps=source"));
    CHECK_EQ_INT(rr.status, 0);
    CHECK(rr.err.data && strstr(rr.err.data, "anim_test.x: animation 0: frames of 0.0416666667 s "
                                             "(seconds_per_frame; 24 a second, frame_rate 24)"));
    run_free(&rr);
}

/* Built with AddressSanitizer, a child that touches a bad address exits 1
 * through ASan's report rather than dying of SIGSEGV. */
#if defined(__SANITIZE_ADDRESS__)
#define TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TEST_ASAN 1
#endif
#endif

/* A test model with byte `at` set to `value`, written to tmpdir/name. */
static int damaged(const char *model, size_t at, unsigned char value, const char *name, char *out,
                   size_t size)
{
    test_buf b = slurp(model);
    tmp_path(out, size, name);
    int ok = b.data && b.size > at;
    if (ok) {
        b.data[at] = (char)value;
        write_text(out, b.data, b.size);
    } else {
        TEST_FAIL_("cannot read %s", model);
    }
    free(b.data);
    return ok;
}

/* Assimp's crashes and hangs (issue 20, section 4): each is exit 1 with a
 * named error and nothing written; before, niff itself died (SIGABRT,
 * SIGSEGV) or hung. The damaged files are made here from the test models
 * (bytes found by fuzzing, docs/decisions.md "Assimp in a child process"). */
static void test_assimp_isolated(void)
{
    NEED_CLI();
    NEED_MODEL(MODELS "/FBX/huesitos.fbx");
    NEED_MODEL(MODELS "/X/test_cube_binary.x");
    char p[512], out[512];
    /* one byte of huesitos.fbx: Assimp's FBX converter fails an assertion and aborts */
    if (damaged(MODELS "/FBX/huesitos.fbx", 47633, 83, "abort.fbx", p, sizeof p))
        expect_failure(p, "E0701",
                       "the model reader (niff-import, Assimp) crashed: signal 6 (Aborted)");
    /* one byte of test_cube_binary.x: Assimp's .x reader reads through a bad pointer */
    if (damaged(MODELS "/X/test_cube_binary.x", 1796, 99, "segv.x", p, sizeof p)) {
#ifdef TEST_ASAN
        expect_failure(p, "", "AddressSanitizer");
#else
        expect_failure(p, "E0701",
                       "the model reader (niff-import, Assimp) crashed: signal 11 "
                       "(Segmentation fault)");
#endif
    }
    /* a model Assimp never finishes opening (a FIFO nobody writes): --time-limit stops it */
    tmp_path(p, sizeof p, "hang.off");
    unlink(p);
    CHECK_EQ_INT(mkfifo(p, 0600), 0);
    tmp_path(out, sizeof out, "hang.niff");
    unlink(out);
    run_result rr = run_cli(ARGS("import", p, "-o", out, "--time-limit", "1"));
    CHECK_EQ_INT(rr.status, 1);
    CHECK(rr.err.data && strstr(rr.err.data, "hang.off: error E0701: reading and converting the "
                                             "model took longer than 1 s (--time-limit): stopped, "
                                             "nothing written\n"));
    CHECK(access(out, F_OK) != 0);
    run_free(&rr);
    unlink(p);
    /* --time-limit takes seconds, 0 for none */
    rr = run_cli(ARGS("import", MODELS "/X/anim_test.x", "-o", out, "--time-limit", "-1"));
    CHECK_EQ_INT(rr.status, 2);
    run_free(&rr);
}

/* niff itself does not need libassimp (niff-import does): info and check
 * never load it (issue 22, item 4). Before, niff was linked with it. */
static void test_niff_without_libassimp(void)
{
    NEED_CLI();
    if (NIFF_EMULATOR[0]) SKIP("readelf of a cross-built niff");
    char cmd[2048], out[512];
    tmp_path(out, sizeof out, "needed.txt");
    snprintf(cmd, sizeof cmd, "readelf -d");
    append_quoted(cmd, sizeof cmd, NIFF_CLI_PATH);
    strncat(cmd, " >", sizeof cmd - strlen(cmd) - 1);
    append_quoted(cmd, sizeof cmd, out);
    if (system(cmd) != 0) SKIP("no readelf");
    test_buf b = slurp(out);
    CHECK(b.data && strstr(b.data, "(NEEDED)") != NULL);
    CHECK(b.data && strstr(b.data, "libassimp") == NULL);
    free(b.data);
    /* and the helper beside it does */
    char helper[600];
    snprintf(helper, sizeof helper, "%s", NIFF_CLI_PATH);
    char *slash = strrchr(helper, '/');
    if (slash) strcpy(slash + 1, "niff-import");
    snprintf(cmd, sizeof cmd, "readelf -d");
    append_quoted(cmd, sizeof cmd, helper);
    strncat(cmd, " >", sizeof cmd - strlen(cmd) - 1);
    append_quoted(cmd, sizeof cmd, out);
    CHECK_EQ_INT(system(cmd), 0);
    b = slurp(out);
    CHECK(b.data && strstr(b.data, "libassimp") != NULL);
    free(b.data);
}

/* import - --format EXT: Assimp cannot tell SMD from a stream; with the
 * format named, the same bytes as importing the file (whose texture is
 * missing either way). --format with a file is a usage error. */
static void test_stdin_format(void)
{
    NEED_CLI();
    NEED_MODEL(MODELS "/SMD/triangle.smd");
    char in[600], a[512], b[512];
    tmp_path(a, sizeof a, "smd_file.niff");
    tmp_path(b, sizeof b, "smd_stdin.niff");
    snprintf(in, sizeof in, "<");
    append_quoted(in, sizeof in, MODELS "/SMD/triangle.smd");
    run_result rr = run_cli_with(ARGS("import", "-", "-o", b), in);
    CHECK_EQ_INT(rr.status, 1);
    CHECK(rr.err.data && strstr(rr.err.data, "<stdin>: error E0701: Assimp cannot read it"));
    run_free(&rr);
    rr = run_cli_with(ARGS("import", "-", "--format", "smd", "-o", b), in);
    CHECK_EQ_INT(rr.status, 0);
    run_free(&rr);
    rr = run_cli(ARGS("import", MODELS "/SMD/triangle.smd", "-o", a));
    CHECK_EQ_INT(rr.status, 0);
    run_free(&rr);
    test_buf x = slurp(a), y = slurp(b);
    CHECK(x.size > 100 && x.size == y.size && memcmp(x.data, y.data, x.size) == 0);
    free(x.data);
    free(y.data);
    rr = run_cli(ARGS("import", MODELS "/SMD/triangle.smd", "--format", "smd", "-o", a));
    CHECK_EQ_INT(rr.status, 2);
    CHECK(rr.err.data && strstr(rr.err.data, "--format smd: only for MODEL -"));
    run_free(&rr);
    rr = run_cli_with(ARGS("import", "-", "--format", "s/md", "-o", b), in);
    CHECK_EQ_INT(rr.status, 2);
    run_free(&rr);
}

/* Issue 20, section 3: a glTF mesh's name names its Shape (BoxTextured's
 * "Mesh", before its unnamed node's "nodes[1]"); a clip whose last key falls
 * between frames says so (huesitos.fbx, 1.56 s = frame 46.8). */
static void test_names_clip_end_morph_note(void)
{
    NEED_CLI();
    NEED_MODEL(MODELS "/glTF2/BoxTextured-glTF/BoxTextured.gltf");
    NEED_MODEL(MODELS "/FBX/huesitos.fbx");
    char out[512];
    tmp_path(out, sizeof out, "names.niff");
    run_result rr =
        run_cli(ARGS("import", MODELS "/glTF2/BoxTextured-glTF/BoxTextured.gltf", "-o", out));
    CHECK_EQ_INT(rr.status, 0);
    run_free(&rr);
    rr = run_cli(ARGS("info", out));
    CHECK(rr.out.data &&
          strstr(rr.out.data, "obj[2] \"nodes[1]\": shape[0] \"Mesh\" (TriGroup 0)"));
    CHECK(rr.out.data && strstr(rr.out.data, "tex[0] \"CesiumLogoFlat.png\""));
    run_free(&rr);

    static const char clip[] =
        "huesitos.fbx: note: the clip ends at 1.56 s (frame 46.8), between whole frames: NIFF "
        "keys are on whole frames, so it ends at frame 47 (1.56666667 s), 0.00667 s later\n";
    rr = run_cli(ARGS("import", MODELS "/FBX/huesitos.fbx", "-o", out));
    CHECK_EQ_INT(rr.status, 0);
    CHECK(rr.err.data && strstr(rr.err.data, clip));
    run_free(&rr);
    /* at its own key rate every key is on a whole frame: no note */
    rr = run_cli(ARGS("import", MODELS "/FBX/huesitos.fbx", "-o", out, "--fps", "source"));
    CHECK(rr.err.data && !strstr(rr.err.data, "the clip ends at"));
    run_free(&rr);
}

/* The triangle corners of a Wavefront OBJ (niff pose -o), in face order. */
static double *obj_corners(const char *path, size_t *n)
{
    test_buf b = slurp(path);
    size_t vn = 0, vcap = 1024, cn = 0, ccap = 1024;
    double *v = malloc(vcap * 3 * sizeof *v), *c = malloc(ccap * 3 * sizeof *c);
    for (char *line = b.data; line && *line;) {
        char *end = strchr(line, '\n');
        if (end) *end = '\0';
        double x, y, z;
        if (sscanf(line, "v %lf %lf %lf", &x, &y, &z) == 3) {
            if (vn == vcap) v = realloc(v, (vcap *= 2) * 3 * sizeof *v);
            v[3 * vn] = x, v[3 * vn + 1] = y, v[3 * vn + 2] = z, vn++;
        } else if (line[0] == 'f' && line[1] == ' ') {
            for (char *t = strtok(line + 2, " "); t; t = strtok(NULL, " ")) {
                long i = strtol(t, NULL, 10);
                if (cn == ccap) c = realloc(c, (ccap *= 2) * 3 * sizeof *c);
                for (int k = 0; k < 3; k++)
                    c[3 * cn + k] = i >= 1 && (size_t)i <= vn ? v[3 * (i - 1) + k] : NAN;
                cn++;
            }
        }
        line = end ? end + 1 : NULL;
    }
    free(b.data);
    free(v);
    *n = cn;
    return c;
}

/* The largest distance between triangles of a and b (each the nearest of
 * b's corner orders: a writer may start a triangle at another corner). */
static double triangle_distance(const double *a, const double *b, size_t corners_num)
{
    static const int order[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1},
                                    {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
    double worst = 0;
    for (size_t t = 0; t + 3 <= corners_num; t += 3) {
        double best = INFINITY;
        for (int o = 0; o < 6; o++) {
            double d = 0;
            for (int c = 0; c < 3; c++)
                d = fmax(d, dist(&a[3 * (t + c)], &b[3 * (t + order[o][c])]));
            best = fmin(best, d);
        }
        worst = fmax(worst, best);
    }
    return worst;
}

/* Issue 20, section 3: AnimatedMorphCube's two blend shapes and their
 * animated weights become TriGroup KEY shape animation (before: left out,
 * the cube's base shape at every time, up to 0.5 of the model size off).
 * niff pose is the source's morphed cube at whole frames and between them
 * (its keys are on whole frames, and both blend linearly); niff export
 * brings the keys back as morph targets with weights that pose the same. */
/* The weights of target t of the first morph channel of `a` at `ticks`. */
static double weight_at(const struct aiAnimation *a, unsigned t, double ticks)
{
    const struct aiMeshMorphAnim *ch = a->mMorphMeshChannels[0];
    unsigned i = 0;
    while (i + 1 < ch->mNumKeys && ch->mKeys[i + 1].mTime <= ticks) i++;
    const struct aiMeshMorphKey *k0 = &ch->mKeys[i],
                                *k1 = &ch->mKeys[i + 1 < ch->mNumKeys ? i + 1 : i];
    double u = k1 != k0 && ticks > k0->mTime ? (ticks - k0->mTime) / (k1->mTime - k0->mTime) : 0;
    double w0 = 0, w1 = 0;
    for (unsigned j = 0; j < k0->mNumValuesAndWeights; j++)
        if (k0->mValues[j] == t) w0 += k0->mWeights[j];
    for (unsigned j = 0; j < k1->mNumValuesAndWeights; j++)
        if (k1->mValues[j] == t) w1 += k1->mWeights[j];
    return w0 + u * (w1 - w0);
}

/* The export's two morph targets are the source's (the keys where one
 * weight is 1 and the other 0), and its weights the source's at every key:
 * each exported target's offsets at each vertex (found by its base position
 * and normal) and each weight within 1e-6, under one pairing of the
 * targets. */
static void same_targets(const ref *src, const ref *back)
{
    const struct aiMesh *a = src->ai->mMeshes[0], *b = back->ai->mMeshes[0];
    double wdiff[2] = {0, 0}, pdiff[2] = {0, 0}, scale = 0;
    for (unsigned v = 0; v < a->mNumVertices; v++)
        scale = fmax(scale,
                     fabs(a->mVertices[v].x) + fabs(a->mVertices[v].y) + fabs(a->mVertices[v].z));
    const struct aiMeshMorphAnim *ch = back->anim ? back->anim->mMorphMeshChannels[0] : NULL;
    CHECK(ch != NULL && src->anim && src->anim->mNumMorphMeshChannels == 1);
    if (!ch || !src->anim) return;
    double stps = src->anim->mTicksPerSecond, btps = back->anim->mTicksPerSecond;
    for (int pair = 0; pair < 2; pair++) { /* pair 0: target t is t; pair 1: swapped */
        for (unsigned k = 0; k < ch->mNumKeys; k++)
            for (unsigned t = 0; t < 2; t++) {
                double got = 0;
                for (unsigned j = 0; j < ch->mKeys[k].mNumValuesAndWeights; j++)
                    if (ch->mKeys[k].mValues[j] == t) got += ch->mKeys[k].mWeights[j];
                double want =
                    weight_at(src->anim, pair ? 1 - t : t, ch->mKeys[k].mTime / btps * stps);
                wdiff[pair] = fmax(wdiff[pair], fabs(got - want));
            }
        for (unsigned v = 0; v < b->mNumVertices; v++) {
            unsigned s = 0; /* the source vertex with this base position and normal */
            double best = INFINITY;
            for (unsigned u = 0; u < a->mNumVertices; u++) {
                double d = fabs(a->mVertices[u].x - b->mVertices[v].x) +
                           fabs(a->mVertices[u].y - b->mVertices[v].y) +
                           fabs(a->mVertices[u].z - b->mVertices[v].z) +
                           fabs(a->mNormals[u].x - b->mNormals[v].x) +
                           fabs(a->mNormals[u].y - b->mNormals[v].y) +
                           fabs(a->mNormals[u].z - b->mNormals[v].z);
                if (d < best) best = d, s = u;
            }
            for (unsigned t = 0; t < 2; t++) {
                const struct aiVector3D *x = &b->mAnimMeshes[t]->mVertices[v];
                const struct aiVector3D *y = &a->mAnimMeshes[pair ? 1 - t : t]->mVertices[s];
                pdiff[pair] =
                    fmax(pdiff[pair], fabs(x->x - y->x) + fabs(x->y - y->y) + fabs(x->z - y->z));
            }
        }
    }
    int p = wdiff[1] < wdiff[0];
    printf("  round trip morph targets: weights within %.3g, target positions within %.3g of the "
           "mesh's extent (targets paired %s)\n",
           wdiff[p], pdiff[p] / scale, p ? "swapped" : "in order");
    CHECK(wdiff[p] <= 1e-6);
    CHECK(pdiff[p] <= 1e-6 * scale);
}

static void morph_model(const char *cube, unsigned want_targets)
{
    char out[512], glb[512], obj[512];
    tmp_path(out, sizeof out, "morph.niff");
    tmp_path(glb, sizeof glb, "morph.glb");
    tmp_path(obj, sizeof obj, "morph.obj");
    cJSON *rep = run_json(ARGS("import", cube, "-o", out, "--json"));
    if (!rep) return;
    const cJSON *mt = get(rep, "morph_targets", NULL);
    CHECK_EQ_INT((int)num(mt, "source"), 2);
    CHECK_EQ_INT((int)num(mt, "left_out"), 0);
    CHECK_EQ_INT((int)num(mt, "shape_keys"), 127); /* 0 .. 4.2 s at 30 a second */
    CHECK_EQ_INT(cJSON_GetArraySize(get(rep, "notes", NULL)), 0);
    double size = num(rep, "model_size");
    cJSON_Delete(rep);
    run_result rr = run_cli(ARGS("check", out));
    CHECK(rr.status == 0 && rr.err.data && strstr(rr.err.data, ": 0 errors, 0 warnings"));
    run_free(&rr);
    rr = run_cli(ARGS("export", out, "-o", glb));
    CHECK_EQ_INT(rr.status, 0);
    run_free(&rr);

    ref src, back;
    CHECK(ref_open(&src, cube));
    CHECK(ref_open(&back, glb));
    CHECK(back.ai && back.ai->mNumMeshes == 1 &&
          back.ai->mMeshes[0]->mNumAnimMeshes == want_targets);
    if (src.ai && back.ai && back.ai->mNumMeshes == 1 && back.ai->mMeshes[0]->mNumAnimMeshes == 2)
        same_targets(&src, &back);
    static const double frames[] = {0, 17, 40, 40.5, 63.25, 100, 126, 140};
    double worst_pose = 0, worst_back = 0, moved = 0;
    for (size_t k = 0; src.ai && back.ai && k < sizeof frames / sizeof frames[0]; k++) {
        char t[32];
        snprintf(t, sizeof t, "%g", frames[k]);
        rr = run_cli(ARGS("pose", out, "--time", t, "-o", obj));
        CHECK_EQ_INT(rr.status, 0);
        run_free(&rr);
        size_t na, nb, nc, n0;
        double *a = corners(&src, frames[k], &na), *b = obj_corners(obj, &nb);
        double *c = corners(&back, frames[k], &nc), *base = corners(&src, 0, &n0);
        CHECK_EQ_U64(na, 36);
        CHECK_EQ_U64(nb, na);
        CHECK_EQ_U64(nc, na);
        if (na == 36 && nb == na && nc == na) {
            double dp = triangle_distance(a, b, na) / size, db = triangle_distance(a, c, na) / size;
            double dm = triangle_distance(a, base, na) / size;
            printf("  %s frame %6.2f: niff pose %.3g, export %.3g, from the base shape %.3g "
                   "(of the model size %.5g)\n",
                   strrchr(cube, '/') + 1, frames[k], dp, db, dm, size);
            worst_pose = fmax(worst_pose, dp), worst_back = fmax(worst_back, db);
            moved = fmax(moved, dm);
        }
        free(a), free(b), free(c), free(base);
    }
    CHECK(worst_pose <= 1e-6);
    CHECK(worst_back <= 1e-6);
    CHECK(moved >= 0.25); /* the shapes do move the cube */
    ref_close(&src);
    ref_close(&back);
}

static void test_morph_targets(void)
{
    NEED_CLI();
    /* the same model as .gltf + .bin in assimp-testmodels, and the shared .glb */
    NEED_MODEL(MODELS "/glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf");
    /* its targets move the normals too: renormalised, the key normals are not
     * linear in the weights, so the export keeps one target per key */
    morph_model(MODELS "/glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf",
                126);
    const char *cube = NIFF_SHARED_DIR "/models/AnimatedMorphCube.glb";
    if (access(cube, R_OK) != 0) SKIP_SHARED("../shared/models/AnimatedMorphCube.glb is absent");
    morph_model(cube, 2); /* the source's two targets, found among the keys */
}

/* Issue 20, section 3: --animation all puts Testwuson.X's three clips one
 * after another, a frame apart, and lists them; at whole frames inside
 * each clip niff pose is the source's skin at the clip's own time. */
static void test_all_animations(void)
{
    NEED_CLI();
    NEED_MODEL(MODELS "/X/Testwuson.X");
    char out[512];
    tmp_path(out, sizeof out, "all.niff");
    cJSON *rep = run_json(
        ARGS("import", MODELS "/X/Testwuson.X", "-o", out, "--animation", "all", "--json"));
    if (!rep) return;
    static const char *const names[3] = {"Wuson_Run", "Wuson_Walk", "Wuson_Bind"};
    static const uint32_t first[3] = {0, 30, 139}, last[3] = {29, 138, 139};
    const cJSON *clips = get(rep, "clips", NULL);
    CHECK_EQ_INT(cJSON_GetArraySize(clips), 3);
    CHECK_STR(cJSON_GetStringValue(get(rep, "animation", "index")), "all");
    for (int i = 0; i < 3 && cJSON_GetArraySize(clips) == 3; i++) {
        const cJSON *c = cJSON_GetArrayItem(clips, i);
        CHECK_STR(cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(c, "name")), names[i]);
        CHECK_EQ_U32((uint32_t)num(c, "animation"), (uint32_t)i);
        CHECK_EQ_U32((uint32_t)num(c, "first_frame"), first[i]);
        CHECK_EQ_U32((uint32_t)num(c, "last_frame"), last[i]);
    }
    double size = num(rep, "model_size");
    cJSON_Delete(rep);
    run_result rr = run_cli(ARGS("check", out));
    CHECK(rr.status == 0 && rr.err.data && strstr(rr.err.data, ": 0 errors, 0 warnings"));
    run_free(&rr);
    /* the text report lists the clips too */
    rr = run_cli(ARGS("import", MODELS "/X/Testwuson.X", "-o", out, "--animation", "all"));
    CHECK(rr.err.data && strstr(rr.err.data, "Testwuson.X: clip 1 (Wuson_Walk): frames 30-138\n"));
    run_free(&rr);
    niff_error err;
    niff_file *f = niff_read_file(out, NULL, &err);
    ref r;
    CHECK(f != NULL);
    CHECK(ref_open(&r, MODELS "/X/Testwuson.X"));
    static const double at[][2] = {{0, 0}, {0, 14}, {0, 29}, {1, 30}, {1, 85}, {1, 138}, {2, 139}};
    for (size_t k = 0; f && r.ai && k < sizeof at / sizeof at[0]; k++) {
        int clip = (int)at[k][0];
        r.anim = r.ai->mAnimations[clip];
        r.frame_offset = first[clip];
        double res, pru;
        compare(&r, f, out, at[k][1], &res, &pru);
        printf("  --animation all: clip %d (%s) at frame %3.0f (its own %3.0f): residual %.3g of "
               "the model size\n",
               clip, names[clip], at[k][1], at[k][1] - first[clip], res / size);
        CHECK(res <= 1e-6 * size);
    }
    ref_close(&r);
    niff_free(f);
    /* not a number, not "all": a usage error */
    rr = run_cli(ARGS("import", MODELS "/X/Testwuson.X", "-o", out, "--animation", "every"));
    CHECK_EQ_INT(rr.status, 2);
    CHECK(rr.err.data && strstr(rr.err.data, "--animation: 'every' is neither an animation "
                                             "number nor 'all'"));
    run_free(&rr);
}

int main(void)
{
    if (make_tmpdir("niff_import_models") != 0) return 1;
    RUN(test_simple_skin);
    RUN(test_anim_test_x);
    RUN(test_source_rate);
    RUN(test_bad_fps);
    RUN(test_huesitos_fbx);
    RUN(test_simple_cube_md5);
    RUN(test_more_models);
    RUN(test_morph_option);
    RUN(test_round_trip_gltf);
    RUN(test_textures);
    RUN(test_bad_models);
    RUN(test_assimp_isolated);
    RUN(test_niff_without_libassimp);
    RUN(test_stdin_format);
    RUN(test_names_clip_end_morph_note);
    RUN(test_morph_targets);
    RUN(test_all_animations);
    RUN(test_verify);
    remove_tmpdir();
    return test_summary();
}
