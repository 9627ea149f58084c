/* niff export FILE -o OUT.glb|OUT.gltf: the file as glTF 2.0. The work is
 * niff_gltf_export (include/niff/gltf.h); this is options, output and the
 * report (docs/export.md). Output through cli_write: "-" is standard output,
 * a file is replaced atomically. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <niff/gltf.h>

#include "cli.h"
#include "json.h"

#define EXPORT_USAGE                                                                \
    "FILE -o OUT.glb|OUT.gltf|- [--format glb|gltf] [--fps F] [--lod N] [--json]\n" \
    "       [--no-animation] [--no-images] [--no-ik] [--no-constraints]\n"          \
    "       [--morph-angle=axis-dot|interior] [--morph-interp=linear|nearest]\n"    \
    "       [--max-samples N]"

static const char export_help[] =
    "Writes FILE as glTF 2.0: nodes (Obj, ChainRoot, Joint, Effector), meshes,\n"
    "materials, textures (PNG), skins (Envelopes, ClusterShapes), morph targets\n"
    "(MorphParts, shape animation), the animation, cameras and lights.\n"
    "\n"
    "  -o OUT              .glb: binary glTF; .gltf: JSON with the buffer embedded\n"
    "                      as a data URI; - : standard output (GLB unless --format)\n"
    "  --format F          glb or gltf, whatever OUT is called\n"
    "  --fps F             frames per second of the keys (default: the AnimGroups'\n"
    "                      frame_rate where all state the same one from 2 up, else\n"
    "                      30, the N64 runtime's rate; docs/decisions.md)\n"
    "  --lod N             which LOD level keeps its geometry (default 0, nearest)\n"
    "  --json              print a report: what was exported, dropped or\n"
    "                      approximated, the skin fit, seconds_per_frame\n"
    "  --no-animation      the rest pose (frame 0) only\n"
    "  --no-images         no textures\n"
    "  --no-ik, --no-constraints    as niff pose\n"
    "  --morph-angle=A, --morph-interp=I    as niff pose\n"
    "  --max-samples N     node samples (nodes x frames) the animation may take\n"
    "                      before every k-th frame only is sampled, with a note\n"
    "                      (default 2^20, about 10 MB of keys)\n";

/* --max-samples' default: a quarter of the library's, so that one absurd key
 * frame (0x7fffffff) makes a file of about 10 MB, not 40 (docs/decisions.md,
 * "Frame ranges far beyond the keys"). */
#define EXPORT_DEFAULT_MAX_SAMPLES ((uint32_t)1 << 20)

typedef struct export_args {
    const char *file, *out;
    int json, format; /* format: -1 from the name */
    niff_gltf_opts opts;
} export_args;

static int usage(const char *fmt, const char *arg)
{
    char msg[512];
    snprintf(msg, sizeof msg, fmt, arg);
    return cli_usage_error("export", EXPORT_USAGE, "%s", msg);
}

static int ends_with(const char *s, const char *tail)
{
    size_t n = strlen(s), t = strlen(tail);
    if (n < t) return 0;
    for (size_t i = 0; i < t; i++) {
        char a = s[n - t + i], b = tail[i];
        if (a >= 'A' && a <= 'Z') a = (char)(a - 'A' + 'a');
        if (a != b) return 0;
    }
    return 1;
}

static int parse_args(int argc, char **argv, export_args *a)
{
    int operands = 0, done = 0;
    a->format = -1;
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i], *val = NULL, *eq;
        char name[32];
        if (done || arg[0] != '-' || arg[1] == '\0') {
            if (operands++) return usage("unexpected argument '%s'", arg);
            a->file = arg;
            continue;
        }
        if (strcmp(arg, "--") == 0) {
            done = 1;
            continue;
        }
        if (cli_is_help(arg)) {
            printf("usage: niff export %s\n\n%s", EXPORT_USAGE, export_help);
            return CLI_HELP_SHOWN;
        }
        eq = strchr(arg, '=');
        if (eq && (size_t)(eq - arg) < sizeof name) {
            memcpy(name, arg, (size_t)(eq - arg));
            name[eq - arg] = '\0';
            val = eq + 1;
        } else {
            snprintf(name, sizeof name, "%s", arg);
        }
        static const struct {
            const char *name;
            uint32_t flag;
        } flags[] = {{"--no-animation", NIFF_GLTF_NO_ANIMATION},
                     {"--no-images", NIFF_GLTF_NO_IMAGES},
                     {"--no-ik", NIFF_GLTF_NO_IK},
                     {"--no-constraints", NIFF_GLTF_NO_CONSTRAINTS},
                     {"--json", 0}};
        int is_flag = 0;
        for (size_t k = 0; k < sizeof flags / sizeof flags[0]; k++) {
            if (strcmp(name, flags[k].name) != 0) continue;
            if (val) return usage("option '%s' takes no value", flags[k].name);
            if (flags[k].flag)
                a->opts.flags |= flags[k].flag;
            else
                a->json = 1;
            is_flag = 1;
        }
        if (is_flag) continue;
        static const char *const valued[] = {
            "-o",    "--output",      "--format",       "--fps",
            "--lod", "--morph-angle", "--morph-interp", "--max-samples",
            NULL};
        int known = 0;
        for (int k = 0; valued[k]; k++) known |= strcmp(name, valued[k]) == 0;
        if (!known) return usage("unknown option '%s'", arg);
        if (!val) {
            if (i + 1 >= argc) return usage("option '%s' needs a value", name);
            val = argv[++i];
        }
        if (strcmp(name, "-o") == 0 || strcmp(name, "--output") == 0) {
            a->out = val;
        } else if (strcmp(name, "--format") == 0) {
            if (strcmp(val, "glb") == 0)
                a->format = NIFF_GLTF_GLB;
            else if (strcmp(val, "gltf") == 0)
                a->format = NIFF_GLTF_JSON;
            else
                return usage("--format: '%s' is neither glb nor gltf", val);
        } else if (strcmp(name, "--fps") == 0) {
            char *end;
            errno = 0;
            double fps = strtod(val, &end);
            if (end == val || *end || errno || !(fps > 0) || !isfinite(fps) || fps > 1e6)
                return usage("--fps: '%s' is not a positive number", val);
            a->opts.seconds_per_frame = (float)(1.0 / fps);
        } else if (strcmp(name, "--lod") == 0) {
            char *end;
            errno = 0;
            unsigned long n = strtoul(val, &end, 10);
            if (end == val || *end || errno || val[0] == '-' || n > 0xffffffffUL)
                return usage("--lod: '%s' is not a number", val);
            a->opts.lod = (uint32_t)n;
        } else if (strcmp(name, "--max-samples") == 0) {
            char *end;
            errno = 0;
            unsigned long n = strtoul(val, &end, 10);
            if (end == val || *end || errno || val[0] == '-' || n < 2 || n > 0xffffffffUL)
                return usage("--max-samples: '%s' is not a number from 2 to 2^32-1", val);
            a->opts.max_samples = (uint32_t)n;
        } else if (strcmp(name, "--morph-angle") == 0) {
            if (strcmp(val, "axis-dot") == 0)
                a->opts.eval.morph_angle = NIFF_MORPH_ANGLE_AXIS_DOT;
            else if (strcmp(val, "interior") == 0)
                a->opts.eval.morph_angle = NIFF_MORPH_ANGLE_INTERIOR;
            else
                return usage("--morph-angle: '%s' is neither axis-dot nor interior", val);
        } else {
            if (strcmp(val, "linear") == 0)
                a->opts.eval.morph_interp = NIFF_MORPH_INTERP_LINEAR;
            else if (strcmp(val, "nearest") == 0)
                a->opts.eval.morph_interp = NIFF_MORPH_INTERP_NEAREST;
            else
                return usage("--morph-interp: '%s' is neither linear nor nearest", val);
        }
    }
    if (!a->file) return usage("missing %s", "FILE");
    if (!a->out) return usage("%s", "give -o OUT.glb or -o OUT.gltf");
    if (a->format < 0) {
        if (ends_with(a->out, ".gltf"))
            a->format = NIFF_GLTF_JSON;
        else if (ends_with(a->out, ".glb") || strcmp(a->out, "-") == 0)
            a->format = NIFF_GLTF_GLB;
        else
            return usage("'%s': name the output .glb or .gltf, or give --format", a->out);
    }
    a->opts.format = (uint32_t)a->format;
    return CLI_OK;
}

void cli_export_json(FILE *out, const char *file, const char *output, uint32_t format,
                     const niff_gltf *g)
{
    const niff_gltf_report *r = &g->report;
    json_writer w;
    json_init(&w, out);
    json_begin_object(&w, NULL);
    json_string(&w, "file", file);
    json_string(&w, "output", output);
    json_string(&w, "format", format == NIFF_GLTF_JSON ? "gltf" : "glb");
    json_u64(&w, "bytes", (uint64_t)g->size);
    json_f32(&w, "seconds_per_frame", r->seconds_per_frame);
    json_begin_object(&w, "frames");
    json_u32(&w, "first", r->frame_first);
    json_u32(&w, "last", r->frame_last);
    json_u32(&w, "step", r->frame_step);
    json_u32(&w, "samples", r->frame_num);
    json_end_object(&w);
    json_string(&w, "seconds_per_frame_from",
                r->rate_source == NIFF_GLTF_RATE_FILE     ? "file"
                : r->rate_source == NIFF_GLTF_RATE_OPTION ? "option"
                                                          : "default");
    json_begin_object(&w, "exported");
    json_u32(&w, "nodes", r->node_num);
    json_u32(&w, "meshes", r->mesh_num);
    json_u32(&w, "primitives", r->primitive_num);
    json_u32(&w, "vertices", r->vertex_num);
    json_u32(&w, "triangles", r->triangle_num);
    json_u32(&w, "materials", r->material_num);
    json_u32(&w, "textures", r->texture_num);
    json_u32(&w, "images", r->image_num);
    json_u32(&w, "skins", r->skin_num);
    json_u32(&w, "joints", r->joint_num);
    json_u32(&w, "morph_targets", r->morph_target_num);
    json_u32(&w, "baked_meshes", r->baked_mesh_num);
    json_u32(&w, "cameras", r->camera_num);
    json_u32(&w, "lights", r->light_num);
    json_u32(&w, "animation_channels", r->animation_channel_num);
    json_end_object(&w);
    json_f32(&w, "model_size", r->model_size);
    json_begin_object(&w, "skin_fit");
    json_u32(&w, "copy_pairs", r->bind_pair_num);
    json_f32(&w, "max", r->bind_max);
    json_f32(&w, "rms", r->bind_rms);
    json_f32(&w, "max_relative", r->bind_max_relative);
    json_f32(&w, "rms_relative", r->bind_rms_relative);
    json_f32(&w, "envelope_size", r->bind_model_size);
    json_f32(&w, "frame0_max", r->frame0_max);
    json_f32(&w, "frame0_rms", r->frame0_rms);
    json_end_object(&w);
    json_begin_array(&w, "weight_sums");
    for (uint32_t i = 0; i < r->weight_sum_num; i++) {
        const niff_gltf_weight_sum *s = &r->weight_sum[i];
        json_begin_object(&w, NULL);
        json_u32(&w, "envelope", s->envelope);
        json_u32(&w, "weighted_part", s->part);
        json_f32(&w, "min", s->min_sum);
        json_f32(&w, "max", s->max_sum);
        json_u32(&w, "vertices_off", s->off_num);
        json_end_object(&w);
    }
    json_end_array(&w);
    json_begin_object(&w, "non_trs");
    json_u32(&w, "nodes", r->non_trs_node_num);
    json_f32(&w, "max", r->non_trs_max);
    json_end_object(&w);
    if (r->has_ambient) {
        json_begin_array(&w, "ambient");
        for (int i = 0; i < 3; i++) json_f32(&w, NULL, r->ambient[i]);
        json_end_array(&w);
    } else {
        json_null(&w, "ambient");
    }
    json_begin_array(&w, "notes");
    for (uint32_t i = 0; i < r->note_num; i++) json_string(&w, NULL, r->note[i]);
    json_end_array(&w);
    json_u32(&w, "notes_total", r->note_count);
    json_end_object(&w);
    json_finish(&w);
}

int cli_export(int argc, char **argv)
{
    export_args a;
    niff_error err;
    memset(&a, 0, sizeof a);
    a.opts.max_samples = EXPORT_DEFAULT_MAX_SAMPLES;
    memset(&err, 0, sizeof err);
    int rc = parse_args(argc, argv, &a);
    if (rc != CLI_OK) return rc == CLI_HELP_SHOWN ? CLI_OK : rc;
    if (a.json && strcmp(a.out, "-") == 0)
        return usage("%s", "--json prints to standard output: give -o a file");
    niff_file *f = cli_read(a.file);
    if (!f) return CLI_INVALID;
    niff_gltf *g = niff_gltf_export(f, &a.opts, &err);
    niff_free(f);
    if (!g) {
        cli_print_diagnostic(stderr, a.file, &err);
        return CLI_INVALID;
    }
    rc = cli_write(a.out, g->data, g->size);
    if (rc == CLI_OK && a.json) cli_export_json(stdout, a.file, a.out, a.opts.format, g);
    if (rc == CLI_OK && !a.json)
        for (uint32_t i = 0; i < g->report.note_num; i++)
            fprintf(stderr, "%s: note: %s\n", a.file, g->report.note[i]);
    niff_gltf_free(g);
    return rc;
}
