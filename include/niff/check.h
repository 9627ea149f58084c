/* niff_check: validate a model or a file against the NIFF 1.0 / 2.0 rules.
 *
 *   niff_check_result r;
 *   niff_check(file, NULL, &r);
 *   for (uint32_t i = 0; i < r.diag_num; i++)
 *       printf("0x%06x %s\n", r.diag[i].offset, r.diag[i].message);
 *   niff_diag_list_free(&r);
 *
 * The checker serialises the model, reads the bytes back and runs its rules
 * on what it read, so every diagnostic carries the byte offset of the field
 * in the file the writer would produce (for niff_check_memory: in the given
 * bytes) and the field path with the spec's names. Diagnostics are errors
 * (the file breaks a rule) or warnings (a written rule that real SDK files
 * are known to break, docs/format.md §9/§10, or something suspicious).
 * Every code is listed in docs/codes.md. */
#ifndef NIFF_CHECK_H
#define NIFF_CHECK_H

#include <stddef.h>
#include <stdint.h>

#include "niff/niff.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Default tolerance of the per-vertex weight sum, in percent points. */
#define NIFF_CHECK_DEFAULT_WEIGHT_SUM_TOLERANCE 0.5f
/* W0607: a KEY Anim or NIFF 2.0 channel key whose frame is more than this
 * many frames after the AnimGroup's next lower key frame of either kind (or
 * frame 0; a TriGroup KEY area's key likewise in its area): over 36 minutes at 30
 * frames a second, where a player or exporter samples every frame between. */
#define NIFF_CHECK_FAR_KEY_FRAMES 65536u

/* At most this many diagnostics are stored; error_num and warning_num still
 * count every diagnostic found. */
#define NIFF_CHECK_MAX_DIAG NIFF_DIAG_MAX

enum {
    /* Do not report warnings (the writer's refusal check uses this). */
    NIFF_CHECK_NO_WARNINGS = 1u << 0
};

/* The N64 target (niff_check_opts.target, `niff check --target n64`):
 * what the console and the SDK's converter niff2nvf refuse or handle badly
 * (codes 08xx, docs/n64.md). All-zero means niff2nvf's defaults. */
#define NIFF_N64_DEFAULT_SCALE          20.0f
#define NIFF_N64_DEFAULT_CACHE          32u
#define NIFF_N64_DEFAULT_BUDGET_PERCENT 50u
typedef struct niff_n64_opts {
    float scale;             /* niff2nvf -scale; 0 -> 20 */
    uint32_t cache;          /* vertex buffer entries (-vtxcache), 3..1024; 0 -> 32 */
    uint32_t budget_percent; /* W0809 past this share of 4 MB RDRAM, 1..100; 0 -> 50 */
} niff_n64_opts;

enum { NIFF_TARGET_NONE = 0, NIFF_TARGET_N64 = 1 };

/* All-zero means the defaults. */
typedef struct niff_check_opts {
    float weight_sum_tolerance; /* percent points; 0 -> NIFF_CHECK_DEFAULT_WEIGHT_SUM_TOLERANCE */
    uint32_t flags;             /* NIFF_CHECK_* */
    size_t max_alloc;           /* bytes the check may request; 0: NIFF_DEFAULT_MAX_ALLOC */
    niff_allocator allocator;   /* zero: the C library; the result keeps it */
    uint32_t target;            /* NIFF_TARGET_*: also check what the target refuses */
    niff_n64_opts n64;          /* with NIFF_TARGET_N64 */
} niff_check_opts;

/* The diagnostics, sorted by offset (stable). */
typedef niff_diag_list niff_check_result;

/* Check a model (read or built). Returns 0 when there is no error (warnings
 * allowed), 1 when there are errors, -1 when the checker itself ran out of
 * memory (out then holds one NIFF_E_OUT_OF_MEMORY diagnostic if it could be
 * stored). Always fills *out; free it with niff_diag_list_free(). */
int niff_check(const niff_file *file, const niff_check_opts *opts, niff_check_result *out);

/* Check the bytes of a file. A read failure becomes the (only) diagnostic,
 * with the reader's code, offset and path. Same return values. */
int niff_check_memory(const void *data, size_t size, const niff_check_opts *opts,
                      niff_check_result *out);

/* The error with the lowest offset (the first in file order), or NULL when
 * there is none. */
const niff_error *niff_check_first_error(const niff_check_result *r);

/* One diagnostic as a compiler-style line, without the file name prefix and
 * newline: "0x00b684: error E0412 PATH: MESSAGE" (no "0x...: " without an
 * offset, no " PATH" without a path). The niff tool prints every diagnostic
 * this way, after "FILE:". Returns what snprintf returns. */
int niff_check_format(const niff_error *d, char *buf, size_t size);

/* ---- N64 budget figures ------------------------------------------------------------
 * What a model costs on the N64 at the options' scale and vertex buffer, as
 * niff2nvf would convert it (docs/n64.md says how each figure is counted). */
typedef struct niff_n64_mesh {
    uint32_t kind;            /* NIFF_TAG_TRI_GROUP, NIFF_TAG_ENVELOPE or NIFF_TAG_CLUSTER_SHAPE */
    uint32_t index;           /* in its list */
    uint32_t triangles;       /* Tri / EnvelopeTri / ClusterTri */
    uint32_t vertices;        /* distinct N64 vertices (position, St, normal / colour together) */
    uint32_t loads;           /* vertex loads with `cache` entries, triangles in file order */
    uint64_t vertices_loaded; /* summed over the loads */
} niff_n64_mesh;

typedef struct niff_n64_budget {
    float scale;
    uint32_t cache;
    double extent;            /* largest |coordinate| of any VtxGroup */
    double scale_max;         /* the largest scale at which every position fits s16 */
    double finest;            /* smallest distance between two distinct positions of a
                                 VtxGroup (largest coordinate difference); 0 if none */
    double scale_min;         /* 1 / finest: below it that detail is lost (0 if none) */
    uint64_t outside;         /* coordinates beyond +-32767 / scale */
    uint64_t merged;          /* vertices that fall on another distinct one at 1 / scale */
    uint64_t loads;           /* over every mesh */
    uint64_t vertices_loaded; /* = Vtx table entries (a batch's vertices are stored together) */
    uint64_t vtx_bytes;       /* 16 a Vtx */
    uint64_t dl_commands;     /* gsSPVertex + one triangle command each + one end per mesh */
    uint64_t dl_bytes;        /* 8 a command */
    uint64_t texture_bytes;   /* texels of every Tex's images at its tex_type, + palettes */
    uint64_t bytes;           /* vtx + dl + texture */
    uint32_t rdram_bytes;     /* 4 MB */
    uint32_t mesh_num;
    niff_n64_mesh *mesh;       /* mesh_num, in TriList, EnvelopeList, ClusterList order */
    niff_allocator allocator_; /* internal: what mesh was allocated with */
} niff_n64_budget;

/* Fill *out for a model (opts NULL: the defaults; alloc NULL: the C library).
 * Returns 0, or -1 (out zeroed) when opts are out of range (E0206) or memory
 * runs out (E0204), with err filled if not NULL. Indices out of range of
 * their lists are skipped (niff_check reports them). */
int niff_n64_budget_of(const niff_file *file, const niff_n64_opts *opts,
                       const niff_allocator *alloc, niff_n64_budget *out, niff_error *err);
void niff_n64_budget_free(niff_n64_budget *b);

#ifdef __cplusplus
}
#endif

#endif
