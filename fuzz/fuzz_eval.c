/* Fuzz target: read + pose + compile and evaluate every envelope + recover
 * the bind pose.
 *
 * For every input that reads: build the pose (with and without IK and
 * constraints), sample it at a few frames (one taken from the input's own
 * bits, so NaN and infinities get in), override a node and its IK chain's
 * goal and up point, update; compile each envelope with options taken from
 * the input and evaluate it with the pose's world matrices; recover the bind
 * pose. Properties (abort() when one breaks):
 *  - a pose is returned for every model (its problems are warnings), with at
 *    most NIFF_DIAG_MAX warnings kept and parents that are nodes;
 *  - a compiled envelope describes its output buffer: output_floats as
 *    niff_envelope_output_floats says, every part's arrays inside it, its
 *    nodes below node_num, and part counts that add up;
 *  - a failed compile fills the error object, and the checker finds an
 *    error in the file too, unless compile refused something it does not
 *    support (an external node, E0443) or a part too large (E0203): the
 *    checker and the compile step share their rules (src/rules/);
 *  - a bind pose is returned unless an envelope does not compile (then the
 *    error object is filled), with a source and an anchor in range for
 *    every node.
 * UBSan makes any float-to-integer conversion of a NaN or huge value a crash,
 * so the sampling and morph code must guard them. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "niff/check.h"
#include "niff/eval.h"
#include "niff/niff.h"

static const niff_read_opts fuzz_opts = {
    .max_file_size = (size_t)16 << 20,
    .max_count = 0, /* the default: the arena budget is the tighter bound */
    .max_alloc = (size_t)64 << 20,
};

/* Bytes of the input's tail, as a word: the options and a frame the
 * fuzzer can steer without breaking the file (trailing bytes make the
 * read fail, so these overlap the last list; that is fine). */
static uint32_t tail_word(const uint8_t *data, size_t size)
{
    if (size < 4) return 0;
    const uint8_t *p = data + size - 4;
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | (uint32_t)p[3];
}

static void check_pose(const niff_pose *p, const niff_file *f)
{
    if (p->node_num != niff_node_num(f)) abort();
    if (p->warnings.diag_num > NIFF_DIAG_MAX || p->warnings.diag_num > p->warnings.warning_num)
        abort();
    for (uint32_t i = 0; i < p->node_num; i++) {
        if (p->parent[i] != NIFF_NONE && p->parent[i] >= p->node_num) abort();
        if (niff_node_name(f, i) == NULL || niff_node_kind_name(f, i) == NULL) abort();
        uint32_t index;
        if (niff_node_kind(f, i, &index) == NIFF_NONE) abort();
    }
}

static void check_envelope(const niff_compiled_envelope *e, uint32_t node_num)
{
    if (niff_envelope_output_floats(e) != e->output_floats) abort();
    if (e->node_num != node_num) abort();
    if (e->part_num != e->full_weighted_part_num + e->weighted_part_num + e->morph_part_num)
        abort();
    for (uint32_t i = 0; i < e->part_num; i++) {
        const niff_eval_part *p = &e->part[i];
        const size_t v[3] = {p->x, p->y, p->z}, n[3] = {p->nx, p->ny, p->nz};
        for (int k = 0; k < 3; k++) {
            if (p->vtx_num && v[k] + p->vtx_num > e->output_floats) abort();
            if (p->nv_num && n[k] + p->nv_num > e->output_floats) abort();
        }
        if (p->kind == NIFF_TAG_MORPH_PART && p->angle >= e->output_floats) abort();
        for (uint32_t k = 0; k < p->node_num; k++)
            if (p->node[k] >= node_num) abort();
        if (niff_envelope_part(e, p->kind, p->index) != p) abort();
    }
}

/* Errors the checker finds in the input (computed once, on demand). */
static uint32_t check_errors(const uint8_t *data, size_t size, int *done, uint32_t *errors)
{
    if (!*done) {
        niff_check_opts co = {.flags = NIFF_CHECK_NO_WARNINGS};
        niff_check_result r;
        int rc = niff_check_memory(data, size, &co, &r);
        *errors = rc < 0 ? UINT32_MAX : r.error_num; /* out of memory: no verdict */
        niff_diag_list_free(&r);
        *done = 1;
    }
    return *errors;
}

static void evaluate_envelopes(const niff_file *f, const niff_pose *pose, uint32_t bits,
                               const uint8_t *data, size_t size)
{
    int checked = 0;
    uint32_t errors = 0;
    /* the angle convention, the interpolation, the kernels' level and the
     * copies' path, all from the input */
    niff_eval_opts o = {.morph_angle = bits & 1,
                        .morph_interp = (bits >> 1) & 1,
                        .simd = (bits >> 2) & 7,
                        .flags = (bits >> 5) & NIFF_EVAL_PER_NODE_COPIES};
    for (uint32_t i = 0; i < f->envelope_list.envelope_num; i++) {
        niff_error err;
        niff_compiled_envelope *e = niff_envelope_compile(f, i, &o, &err);
        if (!e) {
            if (err.code == NIFF_E_OK || err.message[0] == 0) abort();
            if (err.code != NIFF_E_EXTERNAL && err.code != NIFF_E_LIMIT_ALLOC &&
                err.code != NIFF_E_OUT_OF_MEMORY &&
                check_errors(data, size, &checked, &errors) == 0)
                abort(); /* checked clean, yet does not compile */
            continue;
        }
        check_envelope(e, pose->node_num);
        size_t n = e->output_floats;
        float *out = malloc((n ? n : 1) * sizeof *out);
        if (out) {
            niff_envelope_evaluate(e, pose->world, out);
            free(out);
        }
        niff_envelope_free(e);
    }
}

static void check_bind(const niff_file *f, uint32_t bits)
{
    niff_error err;
    niff_bind_opts o;
    memset(&o, 0, sizeof o);
    o.flags = bits & NIFF_BIND_RIGID;
    niff_bind_pose *b = niff_bind_pose_recover(f, &o, &err);
    if (!b) {
        if (err.code == NIFF_E_OK || err.message[0] == 0) abort();
        return;
    }
    if (b->node_num != niff_node_num(f)) abort();
    for (uint32_t i = 0; i < b->node_num; i++) {
        if (b->source[i] > NIFF_BIND_SOURCE_RIGID) abort();
        if ((b->anchor[i] == NIFF_NONE) != (b->source[i] == NIFF_BIND_SOURCE_POSE)) abort();
        if (b->anchor[i] != NIFF_NONE && b->anchor[i] >= b->node_num) abort();
    }
    niff_bind_pose_free(b);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    niff_error err;
    niff_file *f = niff_read_memory(data, size, &fuzz_opts, &err);
    if (!f) return 0;
    uint32_t bits = tail_word(data, size);
    float steered;
    memcpy(&steered, &bits, 4);
    const float frames[] = {0.0f, 1.0f, 7.25f, -3.0f, 1e30f, steered};

    for (uint32_t flags = 0; flags < 4; flags++) {
        niff_pose_opts po = {.flags = flags};
        niff_pose *pose = niff_pose_create(f, &po, &err);
        if (!pose) abort(); /* only out of memory, which the limits rule out */
        check_pose(pose, f);
        if (flags == 0) evaluate_envelopes(f, pose, bits, data, size);
        for (size_t k = 0; k < sizeof frames / sizeof frames[0]; k++) {
            niff_pose_set_time(pose, frames[k]);
            niff_pose_update(pose);
        }
        if (pose->node_num) {
            uint32_t node = bits % pose->node_num;
            const float t[3] = {1, -2, steered}, r[3] = {0.5f, steered, -1}, s[3] = {2, 0, 1};
            niff_pose_set_translate(pose, node, t);
            niff_pose_set_rotate(pose, node, r);
            niff_pose_set_scale(pose, node, s);
            (void)niff_pose_set_ik_goal(pose, node, t);
            (void)niff_pose_set_ik_up(pose, node, r);
            niff_pose_update(pose);
            niff_pose_clear_overrides(pose);
            niff_pose_set_time(pose, 2.0f);
            niff_pose_update(pose);
        }
        check_pose(pose, f);
        if (flags == 3) evaluate_envelopes(f, pose, bits >> 2, data, size);
        niff_pose_free(pose);
    }
    check_bind(f, bits);
    (void)niff_node_find(f, "joint:0");
    (void)niff_node_find(f, "obj:4294967295");
    (void)niff_node_find(f, "NIFF_Scene_Root");
    niff_free(f);
    return 0;
}
