/* Allocation failure, one allocation at a time (ufbx's practice): for every
 * sample (the examples and the real files in ../shared/real) and every pass
 * that allocates (read from memory and from a file, check a model and bytes,
 * write to memory and to a file, compile every envelope, create a pose,
 * recover the bind pose; and for the examples, building them with the
 * builder as examples/make_examples.c does; and for a textured quad and the
 * textured real file, the glTF and the OBJ export, whose PNG encoding takes
 * libspng's and zlib's memory from the same allocator), the
 * pass is run once with a counting allocator to learn its result and its
 * number of allocations A, then again for every N in 1..A with the N-th
 * allocation failing (and, a second sweep, the N-th and every later one).
 * Each run must either give exactly the first run's result (a failure the
 * pass could absorb) or fail cleanly: NIFF_E_OUT_OF_MEMORY, no output, and
 * no block left allocated once the result is freed. The allocator also
 * proves the plumbing: a pass given a custom allocator must not touch the C
 * library's for anything it returns (a foreign free would trip ASan). */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdlib.h>
#include <string.h>

#include "convert/png.h"
#include "niff/build.h"
#include "niff/check.h"
#include "niff/eval.h"
#include "niff/gltf.h"
#include "niff/import.h"
#include "niff/niff.h"
#include "niff/view.h"
#include "niff/wavefront.h"
#include "test_util.h"
#include "util/alloc.h"
#include "util/diag.h"
#include "util/grow.h"

#define NIFF_EXAMPLES_NO_MAIN
#include "../examples/make_examples.c"

/* ---------------------------------------------------------------- allocator */

typedef struct counting {
    long count;   /* alloc_fn and realloc_fn calls so far */
    long fail_at; /* the call to fail (1-based); 0: none */
    int and_later;
    int hit;   /* a call was failed */
    long live; /* blocks allocated and not freed */
} counting;

static int should_fail(counting *c)
{
    c->count++;
    if (c->fail_at && (c->count == c->fail_at || (c->and_later && c->count > c->fail_at))) {
        c->hit = 1;
        return 1;
    }
    return 0;
}

static void *c_alloc(void *user, size_t size)
{
    counting *c = user;
    if (size == 0) abort(); /* the library promises never to ask for 0 bytes */
    if (should_fail(c)) return NULL;
    void *p = malloc(size);
    if (p) c->live++;
    return p;
}

static void *c_realloc(void *user, void *ptr, size_t size)
{
    counting *c = user;
    if (size == 0 || !ptr) abort();
    if (should_fail(c)) return NULL;
    return realloc(ptr, size);
}

static void c_free(void *user, void *ptr)
{
    counting *c = user;
    if (!ptr) abort();
    c->live--;
    free(ptr);
}

static niff_allocator allocator(counting *c)
{
    niff_allocator a = {c_alloc, c_realloc, c_free, c};
    return a;
}

/* ------------------------------------------------------------------- passes */

/* What one run of a pass gave: a code (NIFF_E_OK on success) and a digest of
 * its output, so that a run that "succeeded" under failing allocations can be
 * compared with the run that had all its memory. */
typedef struct outcome {
    niff_code code;
    uint64_t digest;
} outcome;

static uint64_t mix(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++) h = (h ^ b[i]) * 0x100000001b3ull;
    return h;
}

static uint64_t mix_u32(uint64_t h, uint32_t v)
{
    return mix(h, &v, sizeof v);
}

typedef struct sample {
    const char *path;
    const uint8_t *data;
    size_t size;
    const niff_file *f; /* read with the C library */
    /* the builder's recipe of the sample (make_examples.c), or NULL */
    niff_file *(*make)(const niff_build_opts *opts, niff_error *err);
} sample;

typedef outcome (*pass_fn)(const sample *s, counting *c);

static uint64_t diag_digest(const niff_diag_list *l)
{
    uint64_t h = mix_u32(mix_u32(0xcbf29ce484222325ull, l->error_num), l->warning_num);
    for (uint32_t i = 0; i < l->diag_num; i++) {
        h = mix_u32(mix_u32(h, l->diag[i].code), l->diag[i].offset);
        h = mix(h, l->diag[i].path, strlen(l->diag[i].path));
    }
    return h;
}

static outcome pass_read_memory(const sample *s, counting *c)
{
    niff_read_opts o = {.allocator = allocator(c)};
    niff_error err;
    niff_file *f = niff_read_memory(s->data, s->size, &o, &err);
    outcome r = {f ? NIFF_E_OK : err.code, 0};
    if (f) r.digest = mix_u32(f->file_header.file_size, f->list_order_num);
    niff_free(f);
    return r;
}

static outcome pass_read_file(const sample *s, counting *c)
{
    niff_read_opts o = {.allocator = allocator(c)};
    niff_error err;
    niff_file *f = niff_read_file(s->path, &o, &err);
    outcome r = {f ? NIFF_E_OK : err.code, 0};
    if (f) r.digest = mix_u32(f->file_header.file_size, f->list_order_num);
    niff_free(f);
    return r;
}

/* The checker's own failures: -1 with an out-of-memory diagnostic (when one
 * could be stored). */
static int sorted(const niff_check_result *res)
{
    for (uint32_t i = 1; i < res->diag_num; i++)
        if ((res->diag[i].has_offset ? res->diag[i].offset : 0) <
            (res->diag[i - 1].has_offset ? res->diag[i - 1].offset : 0))
            return 0;
    return 1;
}

/* The checker's own failures: -1 with an out-of-memory diagnostic (when one
 * could be stored), and even then sorted by offset (check.h's promise). */
static outcome check_outcome(int rc, niff_check_result *res)
{
    outcome r = {NIFF_E_OK, 0};
    if (rc < 0) {
        r.code = NIFF_E_OUT_OF_MEMORY;
        int found = res->diag_num == 0;
        for (uint32_t i = 0; i < res->diag_num; i++)
            if (res->diag[i].code == NIFF_E_OUT_OF_MEMORY) found = 1;
        if (!found || res->error_num == 0) r.code = NIFF_E_MODEL; /* not clean */
    } else {
        r.digest = mix_u32(diag_digest(res), (uint32_t)rc);
    }
    if (!sorted(res)) r.code = NIFF_E_MODEL;
    niff_diag_list_free(res);
    return r;
}

static outcome pass_check(const sample *s, counting *c)
{
    niff_check_opts o = {.allocator = allocator(c)};
    niff_check_result res;
    int rc = niff_check(s->f, &o, &res);
    return check_outcome(rc, &res);
}

static outcome pass_check_memory(const sample *s, counting *c)
{
    niff_check_opts o = {.allocator = allocator(c)};
    niff_check_result res;
    int rc = niff_check_memory(s->data, s->size, &o, &res);
    return check_outcome(rc, &res);
}

static outcome pass_write_memory(const sample *s, counting *c)
{
    /* both policies: the plain writer, and the writer that runs the checker first */
    outcome r = {NIFF_E_OK, 0xcbf29ce484222325ull};
    for (int k = 0; k < 2 && r.code == NIFF_E_OK; k++) {
        niff_write_opts o = {.flags = k ? NIFF_WRITE_CHECK : NIFF_WRITE_NO_CHECK,
                             .allocator = allocator(c)};
        niff_error err;
        size_t n = niff_write_memory(s->f, &o, NULL, 0, &err);
        uint8_t *buf = n ? malloc(n) : NULL;
        size_t got = n ? niff_write_memory(s->f, &o, buf, n, &err) : 0;
        if (got == 0)
            r.code = err.code;
        else
            r.digest = mix(r.digest, buf, got);
        free(buf);
    }
    return r;
}

static int dir_entries(void)
{
    DIR *d = opendir(tmpdir);
    int n = 0;
    struct dirent *e;
    if (!d) return -1;
    while ((e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) n++;
    closedir(d);
    return n;
}

static outcome pass_write_file(const sample *s, counting *c)
{
    char path[512];
    snprintf(path, sizeof path, "%s/out.niff", tmpdir);
    niff_write_opts o = {.flags = NIFF_WRITE_NO_CHECK, .allocator = allocator(c)};
    niff_error err;
    outcome r = {NIFF_E_OK, 0};
    int before = dir_entries(); /* (the sample may be in tmpdir) */
    if (niff_write_file(s->f, path, &o, &err) != 0) {
        r.code = err.code;
        if (dir_entries() != before) r.code = NIFF_E_MODEL; /* a temporary file was left */
        return r;
    }
    size_t n;
    uint8_t *b = read_file(path, &n);
    r.digest = b ? mix(0, b, n) : 0;
    free(b);
    remove(path);
    return r;
}

static outcome pass_compile(const sample *s, counting *c)
{
    outcome r = {NIFF_E_OK, 0xcbf29ce484222325ull};
    niff_error err;
    niff_pose *pose = niff_pose_create(s->f, NULL, &err); /* C library: not under test here */
    if (!pose) return (outcome){NIFF_E_MODEL, 0};
    for (uint32_t e = 0; e < s->f->envelope_list.envelope_num && r.code == NIFF_E_OK; e++) {
        niff_eval_opts o = {.allocator = allocator(c)};
        niff_compiled_envelope *env = niff_envelope_compile(s->f, e, &o, &err);
        if (!env) {
            r.code = err.code;
            break;
        }
        float *out = malloc(niff_envelope_output_floats(env) * sizeof *out + 1);
        niff_envelope_evaluate(env, pose->world, out);
        for (uint32_t k = 0; k < env->part_num; k++) {
            const niff_eval_part *p = &env->part[k];
            r.digest = mix(r.digest, out + p->x, p->vtx_num * sizeof *out);
            r.digest = mix(r.digest, out + p->nx, p->nv_num * sizeof *out);
        }
        free(out);
        niff_envelope_free(env);
    }
    niff_pose_free(pose);
    return r;
}

static outcome pass_pose(const sample *s, counting *c)
{
    niff_pose_opts o = {.allocator = allocator(c)};
    niff_error err;
    niff_pose *pose = niff_pose_create(s->f, &o, &err);
    if (!pose) return (outcome){err.code, 0};
    niff_pose_set_time(pose, 1.0f);
    niff_pose_update(pose);
    outcome r = {NIFF_E_OK, diag_digest(&pose->warnings)};
    r.digest = mix(r.digest, pose->world, pose->node_num * sizeof *pose->world);
    niff_pose_free(pose);
    return r;
}

static outcome pass_bind(const sample *s, counting *c)
{
    niff_bind_opts o = {.pose = {.allocator = allocator(c)}};
    niff_error err;
    niff_bind_pose *b = niff_bind_pose_recover(s->f, &o, &err);
    if (!b) return (outcome){err.code, 0};
    outcome r = {NIFF_E_OK, mix(0, b->world, b->node_num * sizeof *b->world)};
    niff_bind_pose_free(b);
    return r;
}

/* Building the sample with the builder (examples/make_examples.c) on the
 * allocator: the model's blocks must come from it, and a model that was
 * built must write the sample's bytes (the writer on the C library). */
static outcome build_with(const sample *s, counting *c, size_t max_alloc)
{
    niff_build_opts o = {.max_alloc = max_alloc, .allocator = allocator(c)};
    niff_error err;
    niff_file *f = s->make(&o, &err);
    if (!f) return (outcome){err.code, 0};
    outcome r = {NIFF_E_OK, 0};
    if (c->live == 0) r.code = NIFF_E_MODEL; /* the model is not on the allocator */
    size_t n = niff_write_memory(f, NULL, NULL, 0, &err);
    uint8_t *buf = n ? malloc(n) : NULL;
    if (!buf || niff_write_memory(f, NULL, buf, n, &err) != n || n != s->size ||
        memcmp(buf, s->data, n) != 0)
        r.code = NIFF_E_MODEL;
    else
        r.digest = mix(0, buf, n);
    free(buf);
    niff_free(f);
    return r;
}

/* With the defaults the arena takes 64 KiB blocks, so an example costs the
 * allocator two calls (the arena, one block) and only niff_new sees them
 * fail. Under a budget below one block the arena asks for exactly what each
 * call needs (docs/limits.md), so every allocation of every builder call is
 * an allocator call of its own, and this sweep fails each of them. */
#define TIGHT_BUDGET ((size_t)(64 << 10) - 1)

static outcome pass_build(const sample *s, counting *c)
{
    return build_with(s, c, 0);
}

static outcome pass_build_tight(const sample *s, counting *c)
{
    return build_with(s, c, TIGHT_BUDGET);
}

/* The glTF export (GLB), PNG images included. */
static outcome pass_gltf(const sample *s, counting *c)
{
    niff_gltf_opts o = {.allocator = allocator(c)};
    niff_error err;
    niff_gltf *g = niff_gltf_export(s->f, &o, &err);
    if (!g) return (outcome){err.code, 0};
    outcome r = {NIFF_E_OK, mix_u32(mix(0, g->data, g->size), g->report.image_num)};
    niff_gltf_free(g);
    return r;
}

/* niff pose -o OUT.obj: the view, its pose and the OBJ writer (OBJ, MTL and
 * the PNGs), all on the allocator. */
static outcome pass_obj(const sample *s, counting *c)
{
    niff_view_opts vo = {.allocator = allocator(c)};
    niff_pose_opts po = {.allocator = allocator(c)};
    niff_wavefront_opts wo = {.allocator = allocator(c)};
    niff_error err;
    outcome r = {NIFF_E_OK, 0xcbf29ce484222325ull};
    niff_view *v = niff_view_create(s->f, &vo, &err);
    niff_pose *pose = v ? niff_pose_create(s->f, &po, &err) : NULL;
    niff_wavefront *w = NULL;
    if (pose) {
        niff_pose_update(pose);
        niff_view_pose(v, pose->world, 0);
        w = niff_wavefront_export(v, &wo, &err);
    }
    if (!w) r.code = err.code;
    for (uint32_t i = 0; w && i < w->file_num; i++)
        r.digest = mix(mix(r.digest, w->file[i].name, strlen(w->file[i].name)), w->file[i].data,
                       w->file[i].size);
    if (w) r.digest = mix_u32(r.digest, w->image_fail);
    niff_wavefront_free(w);
    niff_pose_free(pose);
    niff_view_free(v);
    return r;
}

/* -------------------------------------------------------------------- sweep */

typedef struct pass {
    const char *name;
    pass_fn fn;
} pass;

static const pass passes[] = {
    {"read_memory", pass_read_memory},
    {"read_file", pass_read_file},
    {"check", pass_check},
    {"check_memory", pass_check_memory},
    {"write_memory", pass_write_memory},
    {"write_file", pass_write_file},
    {"compile", pass_compile},
    {"bind", pass_bind},
    {"pose", pass_pose},
};

/* the exports that encode PNG images (for the textured samples) */
static const pass png_passes[] = {
    {"gltf", pass_gltf},
    {"obj", pass_obj},
};

static const pass build_passes[] = {
    {"build", pass_build},
    {"build_tight", pass_build_tight},
};

static long total_runs;

/* Runs pass p on s for every N; returns the number of allocations. */
static long sweep(const sample *s, const pass *p)
{
    counting c = {0};
    outcome ref = p->fn(s, &c);
    long n = c.count;
    if (c.live != 0) TEST_FAIL_("%s %s: %ld blocks leaked", s->path, p->name, c.live);
    /* a pass may refuse a sample (the writer the checker's errors): then the
     * failing runs must refuse it the same way or run out of memory */
    if (ref.code == NIFF_E_OUT_OF_MEMORY)
        TEST_FAIL_("%s %s: out of memory with all memory", s->path, p->name);
    for (int later = 0; later < 2; later++)
        for (long k = 1; k <= n; k++) {
            counting f = {0};
            f.fail_at = k;
            f.and_later = later;
            outcome got = p->fn(s, &f);
            total_runs++;
            if (f.live != 0)
                TEST_FAIL_("%s %s: allocation %ld%s failing: %ld blocks leaked", s->path, p->name,
                           k, later ? " on" : "", f.live);
            if (!f.hit) TEST_FAIL_("%s %s: allocation %ld never made", s->path, p->name, k);
            if (got.code == NIFF_E_OUT_OF_MEMORY) continue;
            if (got.code != ref.code || got.digest != ref.digest)
                TEST_FAIL_("%s %s: allocation %ld%s failing: code %d, digest %s (want "
                           "E0204 or the result of a run with all memory: code %d)",
                           s->path, p->name, k, later ? " on" : "", (int)got.code,
                           got.digest == ref.digest ? "same" : "different", (int)ref.code);
        }
    return n;
}

/* Every pass over the file at `path`; and building it with `make` (NULL:
 * a file the builder did not make). */
static void sweep_file(const char *path,
                       niff_file *(*make)(const niff_build_opts *opts, niff_error *err))
{
    sample s = {path, NULL, 0, NULL, make};
    size_t size;
    uint8_t *data = read_file(path, &size);
    if (!data) {
        TEST_FAIL_("cannot read %s", path);
        return;
    }
    niff_error err;
    niff_file *f = niff_read_memory(data, size, NULL, &err);
    if (!f) {
        TEST_FAIL_("%s does not read: %s", path, err.message);
        free(data);
        return;
    }
    s.data = data;
    s.size = size;
    s.f = f;
    printf("%-36s", strrchr(path, '/') + 1);
    for (size_t k = 0; k < sizeof passes / sizeof passes[0]; k++)
        printf(" %s %ld", passes[k].name, sweep(&s, &passes[k]));
    /* a textured model: the exports, and with PNG built in they must hold its images */
    for (size_t k = 0; f->tex_img_list.tex_img_num + f->ci_img_list.ci_img_num > 0 &&
                       k < sizeof png_passes / sizeof png_passes[0];
         k++)
        printf(" %s %ld", png_passes[k].name, sweep(&s, &png_passes[k]));
    if (f->tex_img_list.tex_img_num + f->ci_img_list.ci_img_num > 0 && niff_gltf_has_png()) {
        niff_gltf *g = niff_gltf_export(f, NULL, &err);
        CHECK(g != NULL);
        if (g && g->report.image_num == 0) TEST_FAIL_("%s: the glTF export has no image", path);
        niff_gltf_free(g);
    }
    for (size_t k = 0; make && k < sizeof build_passes / sizeof build_passes[0]; k++) {
        counting c = {0};
        outcome ref = build_passes[k].fn(&s, &c);
        if (ref.code != NIFF_E_OK)
            TEST_FAIL_("%s %s: building it with all memory gives code %d, not the file", path,
                       build_passes[k].name, (int)ref.code);
        printf(" %s %ld", build_passes[k].name, sweep(&s, &build_passes[k]));
    }
    printf("\n");
    niff_free(f);
    free(data);
}

static void test_examples(void)
{
    sweep_file(NIFF_SOURCE_DIR "/examples/arm.niff", make_arm_opts);
    sweep_file(NIFF_SOURCE_DIR "/examples/cube_niff1.niff", make_cube_niff1_opts);
}

/* A 2 x 2 textured quad (niff_import: its colour combiner is TEX0 x PRIM),
 * written to a file and swept as one. */
static void test_textured_quad(void)
{
    static const float pos[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    static const float st[8] = {0, 0, 1, 0, 1, 1, 0, 1};
    static const uint32_t tri[6] = {0, 1, 2, 0, 2, 3};
    static const uint8_t rgba[16] = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 9, 9, 9, 128};
    niff_import_node node = {"board", NIFF_NONE, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}};
    niff_import_image img = {"checker", 2, 2, rgba};
    niff_import_material mat = {"paint", {1, 1, 1, 1}, {0, 0, 0, 1}, {0, 0, 0, 1}, 0, 0, 0};
    niff_import_mesh mesh = {"quad", 0, 0, 4, pos, NULL, NULL, st, 2, tri, 0, NULL, 0, NULL};
    niff_import_scene scene = {0};
    scene.node_num = 1, scene.node = &node;
    scene.mesh_num = 1, scene.mesh = &mesh;
    scene.material_num = 1, scene.material = &mat;
    scene.image_num = 1, scene.image = &img;
    niff_error err;
    niff_file *f = niff_import(&scene, NULL, NULL, &err);
    if (!f) {
        TEST_FAIL_("niff_import: %s", err.message);
        return;
    }
    char path[512];
    snprintf(path, sizeof path, "%s/textured_quad.niff", tmpdir);
    CHECK_EQ_INT(niff_write_file(f, path, NULL, &err), 0);
    niff_free(f);
    sweep_file(path, NULL);
    remove(path);
}

static const char *const real_files[] = {"env_animal.niff",  "kirikobu.niff", "bathroom.niff",
                                         "yellow-cube.niff", "LMS-lod.niff",  "cube.niff",
                                         "xy_bgm.niff",      "pump.nif"};

static void test_real_files(void)
{
    char path[512];
    snprintf(path, sizeof path, "%s/real/%s", NIFF_SHARED_DIR, real_files[0]);
    FILE *probe = fopen(path, "rb");
    if (!probe) SKIP_SHARED("../shared/real is absent");
    fclose(probe);
    for (size_t i = 0; i < sizeof real_files / sizeof real_files[0]; i++) {
        snprintf(path, sizeof path, "%s/real/%s", NIFF_SHARED_DIR, real_files[i]);
        sweep_file(path, NULL);
    }
}

/* A NULL argument and an incomplete allocator (the C library is used). */
static void test_allocator_defaults(void)
{
    counting c = {0};
    niff_read_opts o = {.allocator = {c_alloc, NULL, c_free, &c}};
    size_t size;
    uint8_t *data = read_file(NIFF_SOURCE_DIR "/examples/arm.niff", &size);
    niff_error err;
    niff_file *f = data ? niff_read_memory(data, size, &o, &err) : NULL;
    CHECK(f != NULL);
    CHECK_EQ_INT(c.count, 0);
    niff_free(f);
    free(data);
}

/* niffi_grow: doubling from `first`, the last step cut at the limit, the
 * limit and a refused allocation told apart, the array kept on failure. */
static void test_grow(void)
{
    counting c = {0};
    niff_allocator a = allocator(&c);
    uint32_t *v = NULL;
    size_t cap = 0;
    CHECK_EQ_INT(niffi_grow(&a, &v, &cap, 1, 8, 0), NIFF_E_OK);
    CHECK_EQ_U64(cap, 8);
    CHECK_EQ_INT(niffi_grow(&a, &v, &cap, 8, 8, 0), NIFF_E_OK); /* room already */
    CHECK_EQ_INT(c.count, 1);
    v[7] = 77;
    CHECK_EQ_INT(niffi_grow(&a, &v, &cap, 9, 8, 40 * sizeof *v), NIFF_E_OK);
    CHECK_EQ_U64(cap, 16);
    CHECK_EQ_INT(niffi_grow(&a, &v, &cap, 17, 8, 40 * sizeof *v), NIFF_E_OK);
    CHECK_EQ_U64(cap, 32);
    CHECK_EQ_INT(niffi_grow(&a, &v, &cap, 33, 8, 40 * sizeof *v), NIFF_E_OK);
    CHECK_EQ_U64(cap, 40); /* not 64: the limit holds 40 */
    CHECK_EQ_INT(niffi_grow(&a, &v, &cap, 41, 8, 40 * sizeof *v), NIFF_E_LIMIT_ALLOC);
    CHECK_EQ_INT(niffi_grow(&a, &v, &cap, SIZE_MAX, 8, SIZE_MAX), NIFF_E_LIMIT_ALLOC);
    c.fail_at = c.count + 1;
    CHECK_EQ_INT(niffi_grow(&a, &v, &cap, 41, 8, 0), NIFF_E_OUT_OF_MEMORY);
    CHECK_EQ_U64(cap, 40);
    CHECK_EQ_U32(v[7], 77);
    CHECK_EQ_INT(c.live, 1);
    niffi_free(&a, v);
    CHECK_EQ_INT(c.live, 0);
}

/* The checker's promise, sorted by offset and stable, also when the sort
 * gets no buffer: the in-place merges, on runs of equal offsets. */
static void test_diag_sort_without_memory(void)
{
    for (int fail = 0; fail < 2; fail++) {
        counting c = {0};
        niff_allocator a = allocator(&c);
        niff_diag_list l;
        niffi_diag_init(&l, &a);
        uint32_t seed = 12345;
        for (uint32_t i = 0; i < 3000; i++) {
            seed = seed * 1103515245u + 12345u;
            uint32_t off = (seed >> 16) % 97u; /* many equal keys */
            CHECK(niffi_diag_add(&l, NIFF_E_KIND, NIFF_SEVERITY_ERROR, (seed >> 8) & 1, off, "",
                                 "%u", i));
        }
        c.fail_at = fail ? c.count + 1 : 0; /* the sort's buffer */
        niffi_diag_sort(&l);
        CHECK_EQ_INT(c.hit, fail);
        int ok = 1;
        for (uint32_t i = 1; i < l.diag_num && ok; i++) {
            uint32_t k0 = l.diag[i - 1].has_offset ? l.diag[i - 1].offset : 0;
            uint32_t k1 = l.diag[i].has_offset ? l.diag[i].offset : 0;
            if (k1 < k0 || (k1 == k0 && atoi(l.diag[i].message) < atoi(l.diag[i - 1].message)))
                ok = 0;
        }
        CHECK(ok);
        CHECK_EQ_U32(l.diag_num, 3000);
        niff_diag_list_free(&l);
        CHECK_EQ_INT(c.live, 0);
    }
}

/* PNG encoding on its own: libspng's and zlib's blocks come from the
 * allocator of the output buffer (docs/decisions.md, "libspng's memory"),
 * every one of them failing in turn is NIFFI_PNG_NO_MEMORY with the buffer as
 * it was and nothing left allocated. */
static void test_png_encode(void)
{
    static const uint8_t rgba[16] = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 9, 9, 9, 128};
    counting c = {0};
    niff_allocator a = allocator(&c);
    niffi_bytes out = {0};
    out.alloc = &a;
    niffi_bytes_str(&out, "abc");
    long before = c.count;
    int rc = niffi_png_encode(rgba, 2, 2, &out);
    if (!niffi_png_available()) {
        CHECK_EQ_INT(rc, -1);
        CHECK_EQ_U32((uint32_t)out.size, 3);
        niffi_bytes_free(&out);
        return;
    }
    CHECK_EQ_INT(rc, 0);
    CHECK(out.size > 3 + 8 && memcmp(out.data, "abc\x89PNG\r\n\x1a\n", 11) == 0);
    long n = c.count - before;
    /* the context and its stream buffer, zlib's deflate state and window: the
     * encoder's own blocks, not only the output's growth */
    CHECK(n >= 5);
    niffi_bytes_free(&out);
    CHECK_EQ_INT(c.live, 0);
    for (long k = 1; k <= n; k++) {
        c = (counting){0};
        niffi_bytes_str(&out, "abc");
        c.fail_at = c.count + k;
        rc = niffi_png_encode(rgba, 2, 2, &out);
        CHECK(c.hit);
        CHECK_EQ_INT(rc, NIFFI_PNG_NO_MEMORY);
        /* the output is as it was, or failed itself (its own growth refused) */
        if (niffi_bytes_ok(&out)) CHECK_EQ_U32((uint32_t)out.size, 3);
        niffi_bytes_free(&out);
        out.failed = 0;
        CHECK_EQ_INT(c.live, 0);
    }
    printf("PNG encoding of 2 x 2 pixels: %ld allocations, each failing in turn\n", n);
    CHECK_EQ_INT(niffi_png_encode(rgba, 0, 2, &out), -1);
    niffi_bytes_free(&out);
}

int main(void)
{
    if (make_tmpdir("niff_alloc") != 0) return 1;
    RUN(test_allocator_defaults);
    RUN(test_grow);
    RUN(test_diag_sort_without_memory);
    RUN(test_png_encode);
    RUN(test_examples);
    RUN(test_textured_quad);
    RUN(test_real_files);
    printf("%ld runs with a failing allocation\n", total_runs);
    remove_tmpdir();
    return test_summary();
}
