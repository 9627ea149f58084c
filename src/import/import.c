/* niff_import: the entry point (niff/import.h). It resolves the options,
 * runs the importer's passes in dependency order (names and groups before
 * the parts that use them, as the builder requires) and owns the working
 * memory. Working memory and the model both come from opts.allocator. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "import/internal.h"
#include "rules/rules.h"
#include "util/alloc.h"
#include "util/arena.h"
#include "util/error.h"

int niffi_import_fail(niffi_import *im, niff_code code, const char *message, const char *path_fmt,
                      ...)
{
    char path[NIFF_PATH_MAX];
    va_list ap;
    va_start(ap, path_fmt);
    vsnprintf(path, sizeof path, path_fmt, ap);
    va_end(ap);
    niffi_error_set(im->err, code, 0, 0, path, "%s", message);
    return 0;
}

void niffi_import_note(niffi_import *im, const char *fmt, ...)
{
    niff_import_report *r = im->report;
    if (r->note_num < NIFF_IMPORT_NOTE_MAX) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(r->note[r->note_num], NIFF_IMPORT_NOTE_LEN, fmt, ap);
        va_end(ap);
    }
    r->note_num++;
}

uint32_t niffi_import_name(niffi_import *im, const char *name, const char *fallback, uint32_t index)
{
    char buf[256];
    size_t n = 0;
    if (name)
        for (; name[n] && n + 1 < sizeof buf; n++) {
            unsigned char c = (unsigned char)name[n];
            buf[n] = niffi_name_char_ok(c) ? (char)c : '_';
        }
    if (n == 0)
        snprintf(buf, sizeof buf, "%s%u", fallback, (unsigned)index);
    else
        buf[n] = '\0';
    return niff_add_name(im->f, buf, im->err);
}

const char *niffi_import_label(const char *name, char buf[48])
{
    size_t n = 0;
    if (name)
        for (; name[n] && n < 40; n++) {
            unsigned char c = (unsigned char)name[n];
            buf[n] = (c >= 0x20 && c <= 0x7e && c != ')') ? (char)c : '?';
        }
    buf[n] = '\0';
    return buf;
}

static void free_work(niffi_import *im)
{
    niffi_free(&im->opts.allocator, im->node);
    niffi_free(&im->opts.allocator, im->bone_node);
    niffi_free(&im->opts.allocator, im->bone_base);
    niffi_free(&im->opts.allocator, im->mat_of);
    niffi_free(&im->opts.allocator, im->tex_of);
}

niff_file *niff_import(const niff_import_scene *scene, const niff_import_opts *opts,
                       niff_import_report *report, niff_error *err)
{
    niff_import_report local_report;
    niff_error local_err;
    niffi_import im;
    memset(&im, 0, sizeof im);
    im.report = report ? report : &local_report;
    im.err = err ? err : &local_err;
    memset(im.report, 0, sizeof *im.report);
    memset(im.err, 0, sizeof *im.err);
    im.scene = scene;
    if (opts) im.opts = *opts;
    if (!scene)
        return niffi_import_fail(&im, NIFF_E_INVALID_ARGUMENT, "no scene", "%s", "scene"), NULL;
    if (im.opts.min_weight == 0.0f) im.opts.min_weight = NIFF_IMPORT_DEFAULT_MIN_WEIGHT;
    if (im.opts.max_nodes == 0) im.opts.max_nodes = NIFF_IMPORT_DEFAULT_MAX_NODES;
    if (!(im.opts.min_weight >= 0.0f && im.opts.min_weight <= 100.0f))
        return niffi_import_fail(&im, NIFF_E_INVALID_ARGUMENT,
                                 "min_weight must be 0..100 (percent)", "%s", "opts.min_weight"),
               NULL;
    if (im.opts.max_nodes > NIFF_IMPORT_MAX_NODES_LIMIT)
        return niffi_import_fail(&im, NIFF_E_INVALID_ARGUMENT, "max_nodes must be 1..16", "%s",
                                 "opts.max_nodes"),
               NULL;
    double spf = im.opts.seconds_per_frame;
    if (!(spf == 0.0 || (spf >= NIFF_IMPORT_MIN_SECONDS_PER_FRAME && isfinite(spf))))
        return niffi_import_fail(&im, NIFF_E_INVALID_ARGUMENT,
                                 "seconds_per_frame must be 0 (1/30 s) or a finite number of at "
                                 "least 1e-6 (at most 10^6 frames a second)",
                                 "%s", "opts.seconds_per_frame"),
               NULL;
    uint32_t t = im.opts.morph_table_num;
    if (t != 0 && t != 9 && t != 17 && t != 33 && t != 65)
        return niffi_import_fail(&im, NIFF_E_INVALID_ARGUMENT,
                                 "morph_table_num must be 0, 9, 17, 33 or 65", "%s",
                                 "opts.morph_table_num"),
               NULL;
    if (scene->animation_num > 0 && im.opts.animation >= scene->animation_num &&
        im.opts.animation != NIFF_IMPORT_ALL_ANIMATIONS &&
        !(im.opts.flags & NIFF_IMPORT_NO_ANIMATION))
        return niffi_import_fail(&im, NIFF_E_INVALID_ARGUMENT, "no such animation", "%s",
                                 "opts.animation"),
               NULL;

    int ok = niffi_import_validate(&im);
    if (ok) {
        niff_build_opts bo;
        memset(&bo, 0, sizeof bo);
        bo.allocator = im.opts.allocator; /* the model's blocks too come from the caller's */
        bo.max_alloc = im.opts.max_alloc;
        im.f = niff_new_opts(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &bo, im.err);
        ok = im.f != NULL;
    }
    if (ok) ok = niffi_import_timing(&im);
    if (ok) ok = niffi_import_bake_skinned_targets(&im);
    if (ok) ok = niffi_import_nodes(&im);
    if (ok) ok = niffi_import_materials(&im);
    if (ok) ok = niffi_import_rigid_meshes(&im);
    if (ok) ok = niffi_import_skins(&im);
    if (ok) ok = niffi_import_animation(&im);
    niffi_import_free_baked(&im, scene);
    niffi_import_free_clips(&im);
    free_work(&im);
    if (!ok) {
        if (im.err->code == NIFF_E_OUT_OF_MEMORY && im.f && niffi_arena_over_budget(im.f->arena_))
            niffi_error_set(im.err, NIFF_E_LIMIT_ALLOC, 0, 0, "",
                            "the model would take more than max_alloc bytes");
        niff_free(im.f);
        return NULL;
    }
    niff_import_report *r = im.report;
    r->obj_num = im.f->obj_list.obj_num;
    r->tri_group_num = im.f->tri_list.tri_group_num;
    r->envelope_num = im.f->envelope_list.envelope_num;
    r->mat_num = im.f->mat_list.mat_num;
    r->tex_num = im.f->tex_list.tex_num;
    r->model_size = im.size;
    return im.f;
}
