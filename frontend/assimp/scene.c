/* Assimp's scene into the importer's description (see niff_assimp.h).
 *
 * Nodes are listed depth-first from the root, so every parent comes before
 * its children; a mesh that several nodes show becomes one description mesh
 * per node (sharing the arrays). Bones find their node by name (the first
 * node with it, in that order). Textures: the material's base colour or
 * diffuse texture, embedded ("*N", or an embedded file's name) or a file
 * beside the model, decoded by image.c. */
#include "niff_assimp.h"

#include <assimp/cimport.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/version.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "image.h"

#define MAX_TEXTURE_FILE (64u << 20)

typedef struct niffi_assimp {
    const struct aiScene *ai;
    char dir[1024]; /* the model's directory, with a trailing '/', or "" */
    void **alloc;   /* every allocation, freed together */
    size_t alloc_num, alloc_cap;
    const struct aiNode **nodes;
    niff_import_node *node;
    uint32_t node_num;
    niff_import_mesh *mesh;
    uint32_t mesh_num;
    niff_import_material *material;
    niff_import_image *image; /* the images decoded */
    uint32_t image_num;
    char (*tried)[1024]; /* every texture path looked at, and its image (or NIFF_NONE) */
    uint32_t *tried_image, tried_num;
    niff_import_animation *animation;
} niffi_assimp;

static void note(niff_assimp_scene *s, const char *fmt, ...)
{
    if (s->note_num < NIFF_ASSIMP_NOTE_MAX) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(s->note[s->note_num], NIFF_ASSIMP_NOTE_LEN, fmt, ap);
        va_end(ap);
    }
    s->note_num++;
}

static void set_error(niff_error *err, niff_code code, const char *path, const char *fmt, ...)
{
    if (!err) return;
    memset(err, 0, sizeof *err);
    err->code = code;
    err->severity = NIFF_SEVERITY_ERROR;
    snprintf(err->path, sizeof err->path, "%s", path);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->message, sizeof err->message, fmt, ap);
    va_end(ap);
}

/* Takes p (malloc'd) to be freed by niff_assimp_free; frees it and returns
 * NULL when it cannot. */
static void *remember(niffi_assimp *a, void *p)
{
    if (!p) return NULL;
    if (a->alloc_num == a->alloc_cap) {
        size_t cap = a->alloc_cap ? a->alloc_cap * 2 : 64;
        void **q = realloc(a->alloc, cap * sizeof *q);
        if (!q) {
            free(p);
            return NULL;
        }
        a->alloc = q;
        a->alloc_cap = cap;
    }
    a->alloc[a->alloc_num++] = p;
    return p;
}

/* calloc, remembered; NULL on failure. */
static void *keep(niffi_assimp *a, size_t n, size_t size)
{
    return remember(a, calloc(n ? n : 1, size));
}

static void to_matrix(const struct aiMatrix4x4 *m, float out[16])
{
    const float r[16] = {m->a1, m->a2, m->a3, m->a4, m->b1, m->b2, m->b3, m->b4,
                         m->c1, m->c2, m->c3, m->c4, m->d1, m->d2, m->d3, m->d4};
    memcpy(out, r, sizeof r);
}

/* ---- nodes ------------------------------------------------------------------- */

static uint32_t count_nodes(const struct aiNode *n)
{
    uint32_t c = 1;
    for (unsigned i = 0; i < n->mNumChildren; i++) c += count_nodes(n->mChildren[i]);
    return c;
}

static void list_nodes(niffi_assimp *a, const struct aiNode *n, uint32_t parent)
{
    uint32_t id = a->node_num++;
    a->nodes[id] = n;
    a->node[id].name = n->mName.data;
    a->node[id].parent = parent;
    to_matrix(&n->mTransformation, a->node[id].transform);
    for (unsigned i = 0; i < n->mNumChildren; i++) list_nodes(a, n->mChildren[i], id);
}

static uint32_t node_named(const niffi_assimp *a, const char *name)
{
    for (uint32_t i = 0; i < a->node_num; i++)
        if (strcmp(a->nodes[i]->mName.data, name) == 0) return i;
    return NIFF_NONE;
}

/* ---- meshes --------------------------------------------------------------------- */

/* The arrays of one Assimp mesh, shared by every node that shows it. */
typedef struct mesh_data {
    int ok; /* converted (1), or left out (-1), or not yet (0) */
    niff_import_mesh m;
} mesh_data;

/* Blend shapes: Assimp's anim meshes hold absolute positions and normals
 * (its glTF reader adds the targets' offsets to the base), the description's
 * form; niff_import makes shape keys of them (docs/import.md). */
static int convert_targets(niff_assimp_scene *s, const struct aiMesh *am, niff_import_mesh *m)
{
    niffi_assimp *a = s->internal_;
    niff_import_morph_target *t = keep(a, am->mNumAnimMeshes, sizeof *t);
    if (!t) return 0;
    uint32_t n = 0;
    for (unsigned k = 0; k < am->mNumAnimMeshes; k++) {
        const struct aiAnimMesh *x = am->mAnimMeshes[k];
        if (!x || x->mNumVertices != am->mNumVertices) {
            note(s, "mesh %s: morph target %u has another vertex count: left out", m->name, k);
            continue;
        }
        niff_import_morph_target *y = &t[n];
        y->name = x->mName.data;
        y->weight = x->mWeight;
        y->position = m->position;
        if (x->mVertices) {
            float *p = keep(a, (size_t)am->mNumVertices * 3, sizeof *p);
            if (!p) return 0;
            for (unsigned v = 0; v < am->mNumVertices; v++) {
                p[v * 3] = x->mVertices[v].x;
                p[v * 3 + 1] = x->mVertices[v].y;
                p[v * 3 + 2] = x->mVertices[v].z;
            }
            y->position = p;
        }
        if (x->mNormals && am->mNormals) {
            float *q = keep(a, (size_t)am->mNumVertices * 3, sizeof *q);
            if (!q) return 0;
            for (unsigned v = 0; v < am->mNumVertices; v++) {
                q[v * 3] = x->mNormals[v].x;
                q[v * 3 + 1] = x->mNormals[v].y;
                q[v * 3 + 2] = x->mNormals[v].z;
            }
            y->normal = q;
        }
        /* a target's index must stay its index among the anim meshes: the
         * weight keys name it so */
        if (n != k) {
            note(s, "mesh %s: morph targets after target %u left out", m->name, n);
            break;
        }
        n++;
    }
    m->target_num = n;
    m->target = t;
    return 1;
}

static int convert_mesh(niff_assimp_scene *s, const struct aiMesh *am, mesh_data *d)
{
    niffi_assimp *a = s->internal_;
    niff_import_mesh *m = &d->m;
    if (!(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) {
        note(s, "mesh %s has only points or lines: left out", am->mName.data);
        d->ok = -1;
        return 1;
    }
    m->name = am->mName.data;
    m->vertex_num = am->mNumVertices;
    float *pos = keep(a, (size_t)am->mNumVertices * 3, sizeof *pos);
    if (!pos) return 0;
    for (unsigned v = 0; v < am->mNumVertices; v++) {
        pos[v * 3] = am->mVertices[v].x;
        pos[v * 3 + 1] = am->mVertices[v].y;
        pos[v * 3 + 2] = am->mVertices[v].z;
    }
    m->position = pos;
    if (am->mNormals) {
        float *n = keep(a, (size_t)am->mNumVertices * 3, sizeof *n);
        if (!n) return 0;
        for (unsigned v = 0; v < am->mNumVertices; v++) {
            n[v * 3] = am->mNormals[v].x;
            n[v * 3 + 1] = am->mNormals[v].y;
            n[v * 3 + 2] = am->mNormals[v].z;
        }
        m->normal = n;
    }
    if (am->mColors[0]) {
        float *c = keep(a, (size_t)am->mNumVertices * 4, sizeof *c);
        if (!c) return 0;
        for (unsigned v = 0; v < am->mNumVertices; v++) {
            c[v * 4] = am->mColors[0][v].r;
            c[v * 4 + 1] = am->mColors[0][v].g;
            c[v * 4 + 2] = am->mColors[0][v].b;
            c[v * 4 + 3] = am->mColors[0][v].a;
        }
        m->color = c;
    }
    if (am->mTextureCoords[0]) {
        float *st = keep(a, (size_t)am->mNumVertices * 2, sizeof *st);
        if (!st) return 0;
        for (unsigned v = 0; v < am->mNumVertices; v++) {
            st[v * 2] = am->mTextureCoords[0][v].x;
            st[v * 2 + 1] = am->mTextureCoords[0][v].y;
        }
        m->st = st;
    }
    if (am->mTextureCoords[1]) note(s, "mesh %s: UV sets after the first left out", m->name);
    if (am->mColors[1]) note(s, "mesh %s: colour sets after the first left out", m->name);
    if (am->mNumAnimMeshes && !convert_targets(s, am, m)) return 0;
    uint32_t *tri = keep(a, (size_t)am->mNumFaces * 3, sizeof *tri), t = 0, other = 0;
    if (!tri) return 0;
    for (unsigned f = 0; f < am->mNumFaces; f++) {
        if (am->mFaces[f].mNumIndices != 3) {
            other++;
            continue;
        }
        for (int c = 0; c < 3; c++) tri[t * 3 + c] = am->mFaces[f].mIndices[c];
        t++;
    }
    if (other) note(s, "mesh %s: %u points or lines left out", m->name, other);
    m->triangle_num = t;
    m->triangle = tri;
    m->material = am->mMaterialIndex < a->ai->mNumMaterials ? am->mMaterialIndex : NIFF_NONE;
    m->bone_num = am->mNumBones;
    if (am->mNumBones) {
        niff_import_bone *b = keep(a, am->mNumBones, sizeof *b);
        if (!b) return 0;
        for (unsigned k = 0; k < am->mNumBones; k++) {
            const struct aiBone *ab = am->mBones[k];
            b[k].name = ab->mName.data;
            b[k].node = node_named(a, ab->mName.data);
            to_matrix(&ab->mOffsetMatrix, b[k].offset);
            b[k].weight_num = ab->mNumWeights;
            uint32_t *vi = keep(a, ab->mNumWeights, sizeof *vi);
            float *w = keep(a, ab->mNumWeights, sizeof *w);
            if (!vi || !w) return 0;
            for (unsigned i = 0; i < ab->mNumWeights; i++) {
                vi[i] = ab->mWeights[i].mVertexId;
                w[i] = ab->mWeights[i].mWeight;
            }
            b[k].vertex = vi;
            b[k].weight = w;
        }
        m->bone = b;
    }
    d->ok = 1;
    return 1;
}

static int list_meshes(niff_assimp_scene *s)
{
    niffi_assimp *a = s->internal_;
    const struct aiScene *ai = a->ai;
    mesh_data *data = calloc(ai->mNumMeshes ? ai->mNumMeshes : 1, sizeof *data);
    unsigned char *used = calloc(ai->mNumMeshes ? ai->mNumMeshes : 1, 1);
    uint64_t refs = 0;
    int ok = data && used;
    for (uint32_t i = 0; ok && i < a->node_num; i++) refs += a->nodes[i]->mNumMeshes;
    if (ok) a->mesh = keep(a, (size_t)refs, sizeof *a->mesh);
    ok = ok && a->mesh;
    for (uint32_t i = 0; ok && i < a->node_num; i++) {
        const struct aiNode *n = a->nodes[i];
        for (unsigned k = 0; ok && k < n->mNumMeshes; k++) {
            unsigned m = n->mMeshes[k];
            if (m >= ai->mNumMeshes) continue;
            if (!data[m].ok) ok = convert_mesh(s, ai->mMeshes[m], &data[m]);
            if (!ok || data[m].ok < 0) continue;
            a->mesh[a->mesh_num] = data[m].m;
            a->mesh[a->mesh_num++].node = i;
            used[m] = 1;
        }
    }
    uint32_t unused = 0;
    for (unsigned m = 0; ok && m < ai->mNumMeshes; m++) unused += !used[m];
    if (unused) note(s, "%u meshes no node shows: left out", unused);
    free(data);
    free(used);
    return ok;
}

/* ---- materials and textures ------------------------------------------------------ */

static int read_file(const char *path, uint8_t **data, size_t *size)
{
    FILE *fp = fopen(path, "rb");
    if (!fp) return 0;
    size_t cap = 1 << 16, n = 0;
    uint8_t *p = malloc(cap);
    while (p) {
        n += fread(p + n, 1, cap - n, fp);
        if (n < cap || cap >= MAX_TEXTURE_FILE) break;
        uint8_t *q = realloc(p, cap * 2);
        if (!q) {
            free(p);
            p = NULL;
            break;
        }
        p = q;
        cap *= 2;
    }
    int bad = ferror(fp) || (p && n == cap);
    fclose(fp);
    if (!p || bad) {
        free(p);
        return 0;
    }
    *data = p;
    *size = n;
    return 1;
}

/* An embedded texture's pixels: raw texels (BGRA, top row first) or a file. */
static uint8_t *embedded_pixels(const struct aiTexture *t, uint32_t *w, uint32_t *h, char *why)
{
    if (t->mHeight == 0)
        return niffi_image_decode((const uint8_t *)t->pcData, t->mWidth, w, h, why);
    if ((uint64_t)t->mWidth * t->mHeight > ((uint64_t)1 << 26)) {
        snprintf(why, 128, "embedded image too large");
        return NULL;
    }
    uint8_t *p = malloc((size_t)t->mWidth * t->mHeight * 4);
    if (!p) {
        snprintf(why, 128, "out of memory");
        return NULL;
    }
    for (unsigned y = 0; y < t->mHeight; y++) {
        const struct aiTexel *src = t->pcData + (size_t)(t->mHeight - 1 - y) * t->mWidth;
        uint8_t *dst = p + (size_t)y * t->mWidth * 4;
        for (unsigned x = 0; x < t->mWidth; x++) {
            dst[x * 4] = src[x].r;
            dst[x * 4 + 1] = src[x].g;
            dst[x * 4 + 2] = src[x].b;
            dst[x * 4 + 3] = src[x].a;
        }
    }
    *w = t->mWidth;
    *h = t->mHeight;
    return p;
}

static const struct aiTexture *embedded(const struct aiScene *ai, const char *path)
{
    if (path[0] == '*') {
        char *end;
        unsigned long i = strtoul(path + 1, &end, 10);
        return *end == '\0' && i < ai->mNumTextures ? ai->mTextures[i] : NULL;
    }
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    for (unsigned i = 0; i < ai->mNumTextures; i++) {
        const char *f = ai->mTextures[i]->mFilename.data, *fb = strrchr(f, '/');
        fb = fb ? fb + 1 : f;
        if (f[0] && strcmp(fb, base) == 0) return ai->mTextures[i];
    }
    return NULL;
}

/* The image for texture path `path`: made once per path. NIFF_NONE when it
 * cannot be had (with a note). */
static uint32_t image_for(niff_assimp_scene *s, const char *path, const char *material)
{
    niffi_assimp *a = s->internal_;
    for (uint32_t i = 0; i < a->tried_num; i++)
        if (strcmp(a->tried[i], path) == 0) return a->tried_image[i];
    uint32_t slot = a->tried_num++;
    snprintf(a->tried[slot], sizeof a->tried[slot], "%s", path);
    a->tried_image[slot] = NIFF_NONE;
    char why[128] = "";
    uint32_t w = 0, h = 0;
    uint8_t *px = NULL;
    const struct aiTexture *t = embedded(a->ai, path);
    if (t) {
        px = embedded_pixels(t, &w, &h, why);
    } else {
        char full[2048];
        uint8_t *data = NULL;
        size_t size = 0;
        /* a path the exporter wrote with Windows separators still names a file here */
        char local[1024];
        snprintf(local, sizeof local, "%s", path);
        for (char *c = local; *c; c++)
            if (*c == '\\') *c = '/';
        snprintf(full, sizeof full, "%s%s", local[0] == '/' ? "" : a->dir, local);
        if (read_file(full, &data, &size)) {
            px = niffi_image_decode(data, size, &w, &h, why);
            free(data);
        } else {
            snprintf(why, sizeof why, "cannot read %.110s", full);
        }
    }
    if (!px) {
        note(s, "material %s: texture %s left out (%s)", material, path, why);
        return NIFF_NONE;
    }
    if (!remember(a, px)) {
        note(s, "material %s: texture %s left out (out of memory)", material, path);
        return NIFF_NONE;
    }
    uint32_t id = a->image_num++;
    const char *base = strrchr(a->tried[slot], '/');
    a->image[id].name = base ? base + 1 : a->tried[slot];
    a->image[id].width = w;
    a->image[id].height = h;
    a->image[id].rgba = px;
    a->tried_image[slot] = id;
    return id;
}

static void color_or(const struct aiMaterial *m, const char *key, unsigned type, unsigned idx,
                     const float def[4], float out[4])
{
    struct aiColor4D c;
    if (aiGetMaterialColor(m, key, type, idx, &c) == aiReturn_SUCCESS) {
        out[0] = c.r, out[1] = c.g, out[2] = c.b, out[3] = c.a;
    } else {
        memcpy(out, def, 4 * sizeof *out);
    }
}

static uint32_t wrap_of(enum aiTextureMapMode m)
{
    return m == aiTextureMapMode_Clamp ? 1 : m == aiTextureMapMode_Mirror ? 2 : 0;
}

static int list_materials(niff_assimp_scene *s)
{
    niffi_assimp *a = s->internal_;
    const struct aiScene *ai = a->ai;
    static const float white[4] = {1, 1, 1, 1}, black[4] = {0, 0, 0, 1};
    a->material = keep(a, ai->mNumMaterials, sizeof *a->material);
    a->image = keep(a, ai->mNumMaterials, sizeof *a->image);
    a->tried = keep(a, ai->mNumMaterials, sizeof *a->tried);
    a->tried_image = keep(a, ai->mNumMaterials, sizeof *a->tried_image);
    if (!a->material || !a->image || !a->tried || !a->tried_image) return 0;
    for (unsigned i = 0; i < ai->mNumMaterials; i++) {
        const struct aiMaterial *m = ai->mMaterials[i];
        niff_import_material *x = &a->material[i];
        struct aiString name;
        x->name = "";
        if (aiGetMaterialString(m, AI_MATKEY_NAME, &name) == aiReturn_SUCCESS && name.length) {
            char *copy = keep(a, name.length + 1, 1);
            if (!copy) return 0;
            memcpy(copy, name.data, name.length);
            x->name = copy;
        }
        char label[64];
        snprintf(label, sizeof label, "%.60s", x->name);
        if (!label[0]) snprintf(label, sizeof label, "material%u", i);
        float base[4];
        color_or(m, AI_MATKEY_COLOR_DIFFUSE, white, base);
        color_or(m, AI_MATKEY_BASE_COLOR, base, x->diffuse);
        float opacity;
        if (aiGetMaterialFloatArray(m, AI_MATKEY_OPACITY, &opacity, NULL) == aiReturn_SUCCESS &&
            opacity < 1.0f)
            x->diffuse[3] *= opacity;
        color_or(m, AI_MATKEY_COLOR_AMBIENT, x->diffuse, x->ambient);
        x->ambient[3] = 1.0f;
        color_or(m, AI_MATKEY_COLOR_EMISSIVE, black, x->emission);
        x->image = NIFF_NONE;
        static const enum aiTextureType types[2] = {aiTextureType_BASE_COLOR,
                                                    aiTextureType_DIFFUSE};
        for (int t = 0; t < 2 && x->image == NIFF_NONE; t++) {
            struct aiString path;
            enum aiTextureMapMode mode[3] = {aiTextureMapMode_Wrap, aiTextureMapMode_Wrap,
                                             aiTextureMapMode_Wrap};
            unsigned uv = 0;
            if (aiGetMaterialTexture(m, types[t], 0, &path, NULL, &uv, NULL, NULL, mode, NULL) !=
                aiReturn_SUCCESS)
                continue;
            if (uv != 0)
                note(s, "material %s: its texture uses UV set %u; set 0 is used", label, uv);
            x->image = image_for(s, path.data, label);
            x->wrap_s = wrap_of(mode[0]);
            x->wrap_t = wrap_of(mode[1]);
            if (x->image == NIFF_NONE) break;
        }
    }
    return 1;
}

/* ---- animations ----------------------------------------------------------------- */

/* Morph weight channels: Assimp names the node (glTF animates a node's
 * weights), whose meshes' anim meshes the keys' values index. */
static int convert_morph_channels(niff_assimp_scene *s, const struct aiAnimation *an,
                                  niff_import_animation *x, uint32_t *unknown)
{
    niffi_assimp *a = s->internal_;
    niff_import_morph_channel *ch = keep(a, an->mNumMorphMeshChannels, sizeof *ch);
    if (!ch) return 0;
    for (unsigned c = 0; c < an->mNumMorphMeshChannels; c++) {
        const struct aiMeshMorphAnim *ma = an->mMorphMeshChannels[c];
        uint32_t node = node_named(a, ma->mName.data);
        if (node == NIFF_NONE) {
            (*unknown)++;
            continue;
        }
        niff_import_weight_key *k = keep(a, ma->mNumKeys, sizeof *k);
        if (!k) return 0;
        for (unsigned i = 0; i < ma->mNumKeys; i++) {
            const struct aiMeshMorphKey *mk = &ma->mKeys[i];
            uint32_t *t = keep(a, mk->mNumValuesAndWeights, sizeof *t);
            float *w = keep(a, mk->mNumValuesAndWeights, sizeof *w);
            if (!t || !w) return 0;
            for (unsigned j = 0; j < mk->mNumValuesAndWeights; j++) {
                t[j] = mk->mValues[j];
                w[j] = (float)mk->mWeights[j];
            }
            k[i] = (niff_import_weight_key){mk->mTime, mk->mNumValuesAndWeights, t, w};
        }
        niff_import_morph_channel *y = &ch[x->morph_channel_num++];
        y->node = node;
        y->key_num = ma->mNumKeys;
        y->key = k;
    }
    x->morph_channel = ch;
    return 1;
}

static int list_animations(niff_assimp_scene *s)
{
    niffi_assimp *a = s->internal_;
    const struct aiScene *ai = a->ai;
    a->animation = keep(a, ai->mNumAnimations, sizeof *a->animation);
    if (!a->animation) return 0;
    for (unsigned i = 0; i < ai->mNumAnimations; i++) {
        const struct aiAnimation *an = ai->mAnimations[i];
        niff_import_animation *x = &a->animation[i];
        x->name = an->mName.data;
        x->ticks_per_second = an->mTicksPerSecond;
        x->duration = an->mDuration;
        niff_import_channel *ch = keep(a, an->mNumChannels, sizeof *ch);
        if (!ch) return 0;
        uint32_t unknown = 0;
        for (unsigned c = 0; c < an->mNumChannels; c++) {
            const struct aiNodeAnim *na = an->mChannels[c];
            uint32_t node = node_named(a, na->mNodeName.data);
            if (node == NIFF_NONE) {
                unknown++;
                continue;
            }
            niff_import_channel *y = &ch[x->channel_num++];
            y->node = node;
            niff_import_vec_key *p = keep(a, na->mNumPositionKeys, sizeof *p);
            niff_import_quat_key *r = keep(a, na->mNumRotationKeys, sizeof *r);
            niff_import_vec_key *sc = keep(a, na->mNumScalingKeys, sizeof *sc);
            if (!p || !r || !sc) return 0;
            for (unsigned k = 0; k < na->mNumPositionKeys; k++) {
                const struct aiVectorKey *v = &na->mPositionKeys[k];
                p[k] = (niff_import_vec_key){v->mTime, {v->mValue.x, v->mValue.y, v->mValue.z}};
            }
            for (unsigned k = 0; k < na->mNumRotationKeys; k++) {
                const struct aiQuatKey *q = &na->mRotationKeys[k];
                r[k] = (niff_import_quat_key){q->mTime,
                                              {q->mValue.w, q->mValue.x, q->mValue.y, q->mValue.z}};
            }
            for (unsigned k = 0; k < na->mNumScalingKeys; k++) {
                const struct aiVectorKey *v = &na->mScalingKeys[k];
                sc[k] = (niff_import_vec_key){v->mTime, {v->mValue.x, v->mValue.y, v->mValue.z}};
            }
            y->position = p, y->position_num = na->mNumPositionKeys;
            y->rotation = r, y->rotation_num = na->mNumRotationKeys;
            y->scale = sc, y->scale_num = na->mNumScalingKeys;
        }
        x->channel = ch;
        if (!convert_morph_channels(s, an, x, &unknown)) return 0;
        if (unknown) note(s, "animation %u: %u channels name no node: left out", i, unknown);
        if (an->mNumMeshChannels)
            note(s, "animation %u: %u mesh channels (whole-mesh swaps) left out", i,
                 an->mNumMeshChannels);
    }
    return 1;
}

/* ---- the scene ------------------------------------------------------------------- */

unsigned niff_assimp_postprocess(void)
{
    return aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_JoinIdenticalVertices |
           aiProcess_GenSmoothNormals | aiProcess_ValidateDataStructure;
}

const char *niff_assimp_version(char buf[32])
{
    snprintf(buf, 32, "%u.%u.%u", aiGetVersionMajor(), aiGetVersionMinor(), aiGetVersionPatch());
    return buf;
}

void niff_assimp_free(niff_assimp_scene *s)
{
    if (!s) return;
    niffi_assimp *a = s->internal_;
    if (a) {
        for (size_t i = 0; i < a->alloc_num; i++) free(a->alloc[i]);
        free(a->alloc);
        free(a->nodes);
        if (a->ai) aiReleaseImport(a->ai);
        free(a);
    }
    free(s);
}

static niff_assimp_scene *convert(const struct aiScene *ai, const char *dir, const char *label,
                                  niff_error *err)
{
    niff_assimp_scene *s = calloc(1, sizeof *s);
    niffi_assimp *a = s ? calloc(1, sizeof *a) : NULL;
    if (!a) {
        free(s);
        aiReleaseImport(ai);
        set_error(err, NIFF_E_OUT_OF_MEMORY, label, "out of memory");
        return NULL;
    }
    s->internal_ = a;
    a->ai = ai;
    snprintf(a->dir, sizeof a->dir, "%s", dir);
    if (!ai->mRootNode) {
        set_error(err, NIFF_E_IMPORT_SOURCE, label, "the file has no node tree");
        niff_assimp_free(s);
        return NULL;
    }
    uint32_t n = count_nodes(ai->mRootNode);
    a->nodes = calloc(n, sizeof *a->nodes);
    a->node = keep(a, n, sizeof *a->node);
    int ok = a->nodes && a->node;
    if (ok) list_nodes(a, ai->mRootNode, NIFF_NONE);
    ok = ok && list_meshes(s) && list_materials(s) && list_animations(s);
    if (!ok) {
        set_error(err, NIFF_E_OUT_OF_MEMORY, label, "out of memory");
        niff_assimp_free(s);
        return NULL;
    }
    if (a->mesh_num == 0) {
        set_error(err, NIFF_E_IMPORT_SOURCE, label, "the file has no triangle meshes to import");
        niff_assimp_free(s);
        return NULL;
    }
    if (ai->mNumCameras || ai->mNumLights)
        note(s, "%u cameras and %u lights left out", ai->mNumCameras, ai->mNumLights);
    s->scene.node_num = a->node_num;
    s->scene.node = a->node;
    s->scene.mesh_num = a->mesh_num;
    s->scene.mesh = a->mesh;
    s->scene.material_num = ai->mNumMaterials;
    s->scene.material = a->material;
    s->scene.image_num = a->image_num;
    s->scene.image = a->image;
    s->scene.animation_num = ai->mNumAnimations;
    s->scene.animation = a->animation;
    return s;
}

niff_assimp_scene *niff_assimp_load(const char *path, niff_error *err)
{
    const struct aiScene *ai = aiImportFile(path, niff_assimp_postprocess());
    if (!ai) {
        set_error(err, NIFF_E_IMPORT_SOURCE, "", "Assimp cannot read it: %s", aiGetErrorString());
        return NULL;
    }
    char dir[1024] = "";
    const char *slash = strrchr(path, '/');
    if (slash && (size_t)(slash - path) + 2 < sizeof dir) {
        memcpy(dir, path, (size_t)(slash - path) + 1);
        dir[slash - path + 1] = '\0';
    }
    return convert(ai, dir, "", err);
}

niff_assimp_scene *niff_assimp_load_memory(const void *data, size_t size, const char *hint,
                                           niff_error *err)
{
    if (size > 0xffffffffu) {
        set_error(err, NIFF_E_IMPORT_SOURCE, "", "the file is larger than Assimp reads");
        return NULL;
    }
    const struct aiScene *ai =
        aiImportFileFromMemory(data, (unsigned)size, niff_assimp_postprocess(), hint ? hint : "");
    if (!ai) {
        set_error(err, NIFF_E_IMPORT_SOURCE, "", "Assimp cannot read it: %s", aiGetErrorString());
        return NULL;
    }
    return convert(ai, "", "", err);
}
