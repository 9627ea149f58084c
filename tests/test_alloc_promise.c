/* The allocator promise (include/niff/niff.h, niff_allocator): with a custom
 * allocator in the options, no public function allocates from the C library.
 * This program is linked with -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,
 * --wrap=free (CMakeLists.txt, where the linker takes it): every call that
 * libniff's objects and this file make to the C library's allocator goes
 * through __wrap_*, which count the calls made while the counter is armed.
 * Between arming and disarming this file itself calls only the library, whose
 * custom allocator forwards to __real_malloc etc. (uncounted). Calls that the
 * C library makes internally (fopen's buffer) and that shared libraries make
 * (libspng, zlib: they get the caller's allocator through the PNG bridge,
 * src/convert/png.c) are not wrapped. Without the wrap (NIFF_ALLOC_WRAP
 * undefined) the program skips. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>

#include "niff/build.h"
#include "niff/check.h"
#include "niff/eval.h"
#include "niff/gltf.h"
#include "niff/import.h"
#include "niff/niff.h"
#include "niff/view.h"
#include "niff/wavefront.h"
#include "test_util.h"

#ifdef NIFF_ALLOC_WRAP

#define NIFF_EXAMPLES_NO_MAIN
#include "../examples/make_examples.c"

/* ------------------------------------------------------ the C library's */

void *__real_malloc(size_t size);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *ptr, size_t size);
void __real_free(void *ptr);
void *__wrap_malloc(size_t size);
void *__wrap_calloc(size_t n, size_t size);
void *__wrap_realloc(void *ptr, size_t size);
void __wrap_free(void *ptr);

static int armed;
static long libc_calls; /* C-library allocator calls while armed */

void *__wrap_malloc(size_t size)
{
    if (armed) libc_calls++;
    return __real_malloc(size);
}

void *__wrap_calloc(size_t n, size_t size)
{
    if (armed) libc_calls++;
    return __real_calloc(n, size);
}

void *__wrap_realloc(void *ptr, size_t size)
{
    if (armed) libc_calls++;
    return __real_realloc(ptr, size);
}

void __wrap_free(void *ptr)
{
    if (armed && ptr) libc_calls++;
    __real_free(ptr);
}

/* ----------------------------------------------------- the custom one */

static long custom_calls, custom_live;

static void *p_alloc(void *user, size_t size)
{
    (void)user;
    custom_calls++;
    void *p = __real_malloc(size);
    if (p) custom_live++;
    return p;
}

static void *p_realloc(void *user, void *ptr, size_t size)
{
    (void)user;
    custom_calls++;
    return __real_realloc(ptr, size);
}

static void p_free(void *user, void *ptr)
{
    (void)user;
    custom_live--;
    __real_free(ptr);
}

static const niff_allocator custom = {p_alloc, p_realloc, p_free, NULL};

/* A second one, for a nested options struct's own allocator: counts in *user. */
static void *n_alloc(void *user, size_t size)
{
    ++*(long *)user;
    return p_alloc(NULL, size);
}

static void *n_realloc(void *user, void *ptr, size_t size)
{
    ++*(long *)user;
    return p_realloc(NULL, ptr, size);
}

/* Arms the counter; disarm() fails the current test if the C library was
 * called, or the custom allocator never was, or a block of it is left. */
static long custom_before;
static void arm(void)
{
    libc_calls = 0;
    custom_before = custom_calls;
    armed = 1;
}

#define DISARM(what)                                                                         \
    do {                                                                                     \
        armed = 0;                                                                           \
        if (libc_calls != 0)                                                                 \
            TEST_FAIL_("%s: %ld C-library allocator calls with a custom allocator", (what),  \
                       libc_calls);                                                          \
        if (custom_calls == custom_before)                                                   \
            TEST_FAIL_("%s: the custom allocator was never called", (what));                 \
        if (custom_live != 0) TEST_FAIL_("%s: %ld custom blocks left", (what), custom_live); \
        custom_live = 0;                                                                     \
    } while (0)

/* ------------------------------------------------------------ the passes */

/* Every entry point over one file (path, its bytes, its model read with the
 * C library outside the armed windows). */
static void promise_file(const char *path)
{
    size_t size;
    uint8_t *data = read_file(path, &size);
    niff_error err;
    niff_file *ref = data ? niff_read_memory(data, size, NULL, &err) : NULL;
    if (!ref) {
        TEST_FAIL_("cannot read %s", path);
        free(data);
        return;
    }
    uint8_t *buf = malloc(size + 1);
    float *out = NULL;
    size_t out_floats = 1;
    for (uint32_t e = 0; e < ref->envelope_list.envelope_num; e++) {
        niff_compiled_envelope *ce = niff_envelope_compile(ref, e, NULL, &err);
        if (ce && niff_envelope_output_floats(ce) > out_floats)
            out_floats = niff_envelope_output_floats(ce);
        niff_envelope_free(ce);
    }
    out = malloc(out_floats * sizeof *out);

    {
        niff_read_opts o = {.allocator = custom};
        arm();
        niff_file *f = niff_read_memory(data, size, &o, &err);
        niff_free(f);
        DISARM("niff_read_memory");
        CHECK(f != NULL);
        arm();
        f = niff_read_file(path, &o, &err);
        niff_free(f);
        DISARM("niff_read_file");
        CHECK(f != NULL);
    }
    {
        niff_check_opts o = {.allocator = custom};
        niff_check_result res;
        arm();
        int rc = niff_check(ref, &o, &res);
        niff_diag_list_free(&res);
        DISARM("niff_check");
        CHECK(rc >= 0);
        arm();
        rc = niff_check_memory(data, size, &o, &res);
        niff_diag_list_free(&res);
        DISARM("niff_check_memory");
        CHECK(rc >= 0);
    }
    {
        niff_write_opts o = {.flags = NIFF_WRITE_CHECK, .allocator = custom};
        arm();
        size_t n = niff_write_memory(ref, &o, buf, size + 1, &err);
        DISARM("niff_write_memory");
        CHECK_EQ_U64(n, size);
        CHECK(n == size && memcmp(buf, data, size) == 0);
    }
    {
        niff_pose_opts po = {.allocator = custom};
        niff_eval_opts eo = {.allocator = custom};
        niff_copy_spread_opts so = {.allocator = custom};
        niff_copy_spread sp;
        arm();
        niff_pose *pose = niff_pose_create(ref, &po, &err);
        int ok = pose != NULL;
        if (pose) {
            niff_pose_set_time(pose, 1.0f);
            niff_pose_update(pose);
            for (uint32_t e = 0; e < ref->envelope_list.envelope_num; e++) {
                niff_compiled_envelope *ce = niff_envelope_compile(ref, e, &eo, &err);
                if (ce) niff_envelope_evaluate(ce, pose->world, out);
                niff_envelope_free(ce);
            }
            ok &= niff_copy_spread_measure(ref, pose->world, &so, &sp, &err) == 0;
        }
        niff_pose_free(pose);
        DISARM("niff_pose_* / niff_envelope_* / niff_copy_spread_measure");
        CHECK(ok);
    }
    {
        niff_bind_opts o = {.pose = {.allocator = custom}};
        arm();
        niff_bind_pose *b = niff_bind_pose_recover(ref, &o, &err);
        niff_bind_pose_free(b);
        DISARM("niff_bind_pose_recover");
        CHECK(b != NULL);
    }
    {
        niff_view_opts vo = {.allocator = custom};
        niff_pose_opts po = {.allocator = custom};
        niff_wavefront_opts wo = {.allocator = custom};
        arm();
        niff_view *v = niff_view_create(ref, &vo, &err);
        niff_pose *pose = v ? niff_pose_create(ref, &po, &err) : NULL;
        niff_wavefront *w = NULL;
        if (pose) {
            niff_pose_update(pose);
            niff_view_pose(v, pose->world, 0);
            w = niff_wavefront_export(v, &wo, &err);
        }
        niff_wavefront_free(w);
        niff_pose_free(pose);
        niff_view_free(v);
        DISARM("niff_view_* / niff_wavefront_*");
        CHECK(w != NULL);
    }
    for (uint32_t format = 0; format < 2; format++) {
        niff_gltf_opts o = {.format = format ? NIFF_GLTF_JSON : NIFF_GLTF_GLB, .allocator = custom};
        arm();
        niff_gltf *g = niff_gltf_export(ref, &o, &err);
        niff_gltf_free(g);
        DISARM(format ? "niff_gltf_export (.gltf)" : "niff_gltf_export (GLB)");
        CHECK(g != NULL);
    }
    free(out);
    free(buf);
    niff_free(ref);
    free(data);
}

static void test_arm(void)
{
    promise_file(NIFF_SOURCE_DIR "/examples/arm.niff");
}

static void test_real_file(void)
{
    const char *path = NIFF_SHARED_DIR "/real/bathroom.niff";
    FILE *probe = fopen(path, "rb");
    if (!probe) SKIP_SHARED("../shared/real/bathroom.niff is absent");
    fclose(probe);
    promise_file(path);
}

/* The builder (examples/make_examples.c's arm, through niff_new_opts). */
static void test_builder(void)
{
    niff_build_opts o = {.allocator = custom};
    niff_error err;
    arm();
    niff_file *f = make_arm_opts(&o, &err);
    niff_free(f);
    DISARM("niff_new_opts and the builder");
    CHECK(f != NULL);
}

/* niff_import of a textured quad (a scene as tests/test_import.c builds
 * them), and the exports of the model, images and all. */
static void test_import(void)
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
    niff_import_opts io = {.allocator = custom};
    niff_error err;
    arm();
    niff_file *f = niff_import(&scene, &io, NULL, &err);
    niff_free(f);
    DISARM("niff_import");
    CHECK(f != NULL);

    /* the exports of the textured model (its image as PNG where built in) */
    f = niff_import(&scene, NULL, NULL, &err);
    if (!f) {
        TEST_FAIL_("niff_import: %s", err.message);
        return;
    }
    uint32_t images = 0;
    for (uint32_t format = 0; format < 2; format++) {
        niff_gltf_opts o = {.format = format ? NIFF_GLTF_JSON : NIFF_GLTF_GLB, .allocator = custom};
        arm();
        niff_gltf *g = niff_gltf_export(f, &o, &err);
        if (g) images = g->report.image_num;
        niff_gltf_free(g);
        DISARM(format ? "niff_gltf_export (.gltf, image)" : "niff_gltf_export (GLB, image)");
        CHECK(g != NULL);
        CHECK_EQ_U32(images, niff_gltf_has_png() ? 1 : 0);
    }
    niff_view_opts vo = {.allocator = custom};
    niff_wavefront_opts wo = {.allocator = custom};
    arm();
    niff_view *v = niff_view_create(f, &vo, &err);
    niff_wavefront *w = v ? niff_wavefront_export(v, &wo, &err) : NULL;
    niff_wavefront_free(w);
    niff_view_free(v);
    DISARM("niff_wavefront_export (image)");
    CHECK(w != NULL);
    niff_free(f);
}

/* A nested allocator that is set is kept: the view's compiled envelopes
 * (niff_view_opts.eval) on their own allocator, the rest on the view's. */
static void test_nested_kept(void)
{
    size_t size;
    uint8_t *data = read_file(NIFF_SOURCE_DIR "/examples/arm.niff", &size);
    niff_error err;
    niff_file *f = data ? niff_read_memory(data, size, NULL, &err) : NULL;
    CHECK(f != NULL && f->envelope_list.envelope_num > 0);
    long nested = 0;
    niff_view_opts vo = {.allocator = custom};
    vo.eval.allocator = (niff_allocator){n_alloc, n_realloc, p_free, &nested};
    arm();
    niff_view *v = f ? niff_view_create(f, &vo, &err) : NULL;
    long during = custom_calls - custom_before;
    niff_view_free(v);
    DISARM("niff_view_create (nested allocator)");
    CHECK(v != NULL);
    CHECK(nested > 0);          /* the envelopes' */
    CHECK(during - nested > 0); /* and the view's own */
    niff_free(f);
    free(data);
}

/* The counter itself counts (a test that could not fail would prove nothing). */
static void test_counter_counts(void)
{
    void *(*volatile m)(size_t) = malloc; /* not elided by the compiler */
    void (*volatile fr)(void *) = free;
    arm();
    void *p = m(16);
    fr(p);
    armed = 0;
    CHECK_EQ_INT(libc_calls, p ? 2 : 1);
}

int main(void)
{
    RUN(test_counter_counts);
    RUN(test_arm);
    RUN(test_builder);
    RUN(test_nested_kept);
    RUN(test_import);
    RUN(test_real_file);
    return test_summary();
}

#else

int main(void)
{
    printf("the linker takes no --wrap: C-library allocations cannot be counted here\n");
    return 77;
}

#endif
