/* A program built on the installed niff package, the way a user builds one:
 *   cc consumer.c $(pkg-config --cflags --libs niff)
 * or with CMake's find_package(niff) and niff::niff (tests/package/run.sh
 * does both, against a static and a shared libniff). It reads arm.niff,
 * checks it, bends the elbow 90 degrees about Z, deforms the envelope and
 * compares one vertex with the value worked out by hand, so the link needs
 * the reader, the checker and the evaluator of the library, and libm for
 * the library's sake only. Then it imports a textured quad and exports it
 * to glTF: where libniff has PNG export (niff_gltf_has_png) the GLB must
 * hold the 2 x 2 texture as a PNG, so a static libniff's link needs libspng,
 * which this program never names itself: the package has to pass it on.
 * Exit 0 and one line "ok ..." (ending "png yes" or "png no") when all is
 * as expected. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <niff/check.h>
#include <niff/eval.h>
#include <niff/gltf.h>
#include <niff/import.h>
#include <niff/niff.h>

/* No libm here: what the link needs of it, libniff needs. */
static int near(float a, float b)
{
    return a - b < 1e-5f && b - a < 1e-5f;
}

static uint32_t be32(const uint8_t *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

/* A 2 x 2 textured quad through niff_import and niff_gltf_export. 1 when the
 * GLB holds its texture as a 2 x 2 PNG (PNG export built in) or, without PNG
 * export, holds no image; 0 (with a message) otherwise. */
static int textured_export(void)
{
    static const float pos[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    static const float st[8] = {0, 0, 1, 0, 1, 1, 0, 1};
    static const uint32_t tri[6] = {0, 1, 2, 0, 2, 3};
    static const uint8_t rgba[16] = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 9, 9, 9, 128};
    niff_import_node node = {"board", NIFF_NONE, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}};
    niff_import_image img = {"checker", 2, 2, rgba};
    niff_import_material mat = {"paint", {1, 1, 1, 1}, {0, 0, 0, 1}, {0, 0, 0, 1}, 0, 0, 0};
    niff_import_mesh mesh = {"quad", 0, 0, 4, pos, NULL, NULL, st, 2, tri, 0, NULL, 0, NULL};
    niff_import_scene scene;
    niff_error err;
    memset(&scene, 0, sizeof scene);
    scene.node_num = 1, scene.node = &node;
    scene.mesh_num = 1, scene.mesh = &mesh;
    scene.material_num = 1, scene.material = &mat;
    scene.image_num = 1, scene.image = &img;
    niff_file *f = niff_import(&scene, NULL, NULL, &err);
    niff_gltf *g = f ? niff_gltf_export(f, NULL, &err) : NULL;
    if (!g) {
        fprintf(stderr, "textured quad: %s\n", err.message);
        niff_free(f);
        return 0;
    }
    static const uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    const uint8_t *png = NULL;
    for (size_t i = 0; i + 24 <= g->size && !png; i++)
        if (memcmp(g->data + i, sig, 8) == 0) png = g->data + i;
    int ok;
    if (niff_gltf_has_png())
        ok = g->report.image_num == 1 && png && memcmp(png + 12, "IHDR", 4) == 0 &&
             be32(png + 16) == 2 && be32(png + 20) == 2;
    else
        ok = g->report.image_num == 0 && !png;
    if (!ok)
        fprintf(stderr, "textured quad: %u images, %s PNG in the GLB (PNG export: %d)\n",
                (unsigned)g->report.image_num, png ? "a" : "no", niff_gltf_has_png());
    niff_gltf_free(g);
    niff_free(f);
    return ok;
}

int main(int argc, char **argv)
{
    niff_error err;
    if (argc != 2) {
        fprintf(stderr, "usage: consumer arm.niff\n");
        return 2;
    }
    niff_file *f = niff_read_file(argv[1], NULL, &err);
    if (!f) {
        fprintf(stderr, "%s: %s\n", argv[1], err.message);
        return 1;
    }
    niff_check_result r;
    niff_check(f, NULL, &r);
    unsigned problems = r.error_num + r.warning_num;
    niff_diag_list_free(&r);

    /* The forearm's first vertex is (3, 0.5, 0) in the world, (1, 0.5, 0) from
     * the elbow at (2, 0, 0); a quarter turn about the elbow's Z takes it to
     * (2 - 0.5, 1, 0). examples/README.md describes the model. */
    niff_pose *pose = niff_pose_create(f, NULL, &err);
    niff_compiled_envelope *env = niff_envelope_compile(f, 0, NULL, &err);
    float *out = env ? malloc(niff_envelope_output_floats(env) * sizeof *out) : NULL;
    if (!pose || !env || !out) {
        fprintf(stderr, "%s: %s\n", argv[1], err.message);
        return 1;
    }
    const float quarter[3] = {0.0f, 0.0f, 1.57079632679489662f};
    niff_pose_set_rotate(pose, niff_node_find(f, "elbow"), quarter);
    niff_pose_update(pose);
    niff_envelope_evaluate(env, pose->world, out);
    const niff_eval_part *p = niff_envelope_part(env, NIFF_TAG_FULL_WEIGHTED_PART, 1);
    float x = out[p->x], y = out[p->y], z = out[p->z];
    int ok = problems == 0 && near(x, 1.5f) && near(y, 1.0f) && near(z, 0.0f);
    ok &= textured_export();
    printf("%s libniff %s: %u diagnostics, forearm vertex 0 at %.4f %.4f %.4f, png %s\n",
           ok ? "ok" : "FAILED", niff_version_string(), problems, x, y, z,
           niff_gltf_has_png() ? "yes" : "no");
    free(out);
    niff_envelope_free(env);
    niff_pose_free(pose);
    niff_free(f);
    return ok ? 0 : 1;
}
