/* NIFF to NVF, the format Nintendo's N64 NVF runtime loads (an open
 * niff2nvf; docs/nvf.md). The writer poses nothing itself: it writes the
 * scene as the runtime's node graph (transform chains, shapes, materials,
 * lights, animation functions wired by references) and lets the runtime
 * evaluate it.
 *
 *   niff_nvf_opts o = {0};                       // niff2nvf's defaults
 *   niff_nvf_result r;
 *   if (niff_nvf_write(f, &o, &r, &err) == 0) {  // r.data, r.size: the file
 *       fwrite(r.data, 1, r.size, fp);
 *       niff_nvf_result_free(&r);
 *   }
 *
 * What the writer cannot express fails with an E09xx code (niff/codes.h,
 * docs/codes.md) naming it; what it writes differently from the NIFF file
 * (an approximation, a feature left out) is listed in the result's notes. */
#ifndef NIFF_NVF_H
#define NIFF_NVF_H

#include <stddef.h>
#include <stdint.h>

#include "niff/model.h"
#include "niff/niff.h"

#ifdef __cplusplus
extern "C" {
#endif

#define NIFF_NVF_DEFAULT_SCALE    20.0f
#define NIFF_NVF_DEFAULT_VTXCACHE 32u
#define NIFF_NVF_DEFAULT_VTXLOAD  32u

enum {
    NIFF_NVF_FOG_OFF = 1u << 0, /* no DFOG, and the materials' non-fog combiner (-fog_off) */
    NIFF_NVF_MARK_OFF = 1u << 1 /* no MRKR effector marks (-mark_off) */
};

typedef struct niff_nvf_opts {
    float scale;              /* NVF units per NIFF unit; 0: NIFF_NVF_DEFAULT_SCALE */
    uint32_t vtx_cache;       /* vertex cache slots (2..80); 0: NIFF_NVF_DEFAULT_VTXCACHE */
    uint32_t vtx_load;        /* vertices one load may bring (1..vtx_cache); 0: the default */
    uint32_t flags;           /* NIFF_NVF_* */
    size_t max_alloc;         /* bytes the conversion may request; 0: NIFF_DEFAULT_MAX_ALLOC */
    niff_allocator allocator; /* zero: the C library */
} niff_nvf_opts;

/* What one chunk type was written how often, in the order first written. */
typedef struct niff_nvf_chunk_count {
    char type[5];
    uint32_t count;
} niff_nvf_chunk_count;

#define NIFF_NVF_NOTE_MAX 32

typedef struct niff_nvf_result {
    uint8_t *data; /* the NVF file (FORM NVFB), from opts.allocator */
    size_t size;
    float scale;
    /* Runtime time units (the 60 Hz frames the runtime's " time" counts) per
     * NIFF frame (docs/nvf.md, "Time"). */
    float time_per_frame;
    uint32_t first_frame, last_frame; /* the NIFF frames the animation covers */
    uint32_t node_num, root_num, ref_num;
    uint32_t chunk_type_num;
    niff_nvf_chunk_count chunk[48];
    /* What the NVF shows differently from the NIFF file, one line each (at
     * most NIFF_NVF_NOTE_MAX kept; note_count counts them all). */
    uint32_t note_num, note_count;
    char note[NIFF_NVF_NOTE_MAX][160];
    niff_allocator allocator_;
} niff_nvf_result;

/* Converts `f`. 0 with *result filled (free it with niff_nvf_result_free),
 * or -1 with *err set: E09xx for what NVF or this writer cannot express,
 * NIFF_E_OUT_OF_MEMORY, NIFF_E_INVALID_ARGUMENT for bad options. */
int niff_nvf_write(const niff_file *f, const niff_nvf_opts *opts, niff_nvf_result *result,
                   niff_error *err);

void niff_nvf_result_free(niff_nvf_result *result);

#ifdef __cplusplus
}
#endif

#endif
