/* The Assimp front end of niff import: a model file read by Assimp (Debian's
 * libassimp-dev, C API) into the importer's scene description
 * (niff/import.h). Built only where CMake finds Assimp (NIFF_IMPORT_ASSIMP);
 * the library itself never depends on it.
 *
 *   niff_error err;
 *   niff_assimp_scene *a = niff_assimp_load("model.fbx", &err);
 *   niff_file *f = a ? niff_import(&a->scene, NULL, &report, &err) : NULL;
 *   niff_assimp_free(a);
 *
 * What Assimp gives and the description has no room for (cameras, lights,
 * morph targets, points and lines, a second UV set, textures that are not
 * PNG or JPEG) is left out and named in `note`. */
#ifndef NIFF_FRONTEND_ASSIMP_H
#define NIFF_FRONTEND_ASSIMP_H

#include <stddef.h>

#include <niff/import.h>
#include <niff/niff.h>

/* The post-processing niff import asks Assimp for, in one place so that
 * tests computing reference poses load the same meshes: triangulate, split
 * points and lines off, join identical vertices, make smooth normals where
 * there are none, check the data structure. */
unsigned niff_assimp_postprocess(void);

#define NIFF_ASSIMP_NOTE_MAX 32
#define NIFF_ASSIMP_NOTE_LEN 200

typedef struct niff_assimp_scene {
    niff_import_scene scene; /* the description; points into this object */
    uint32_t note_num;       /* notes made (at most NIFF_ASSIMP_NOTE_MAX kept) */
    char note[NIFF_ASSIMP_NOTE_MAX][NIFF_ASSIMP_NOTE_LEN];
    struct niffi_assimp *internal_;
} niff_assimp_scene;

/* Reads `path` (any format Assimp reads; textures are looked up beside it).
 * NULL with *err set on failure: NIFF_E_IMPORT_SOURCE with Assimp's message,
 * or NIFF_E_OUT_OF_MEMORY. */
niff_assimp_scene *niff_assimp_load(const char *path, niff_error *err);

/* The same from bytes in memory (no textures beside it); `hint` is the
 * file's extension ("fbx"), or "" to let Assimp guess from the contents. */
niff_assimp_scene *niff_assimp_load_memory(const void *data, size_t size, const char *hint,
                                           niff_error *err);

void niff_assimp_free(niff_assimp_scene *s);

/* Assimp's version, e.g. "5.2.4". */
const char *niff_assimp_version(char buf[32]);

#endif
