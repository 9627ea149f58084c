/* niff import MODEL -o OUT.niff: a rigged model read by Assimp into NIFF 2.0
 * (docs/import.md). Options are "--opt V" or "--opt=V". The Assimp front end
 * (frontend/assimp/) is optional at build time; without it the command
 * exists and says so. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <niff/import.h>

#include "cli.h"
#include "import_run.h"
#include "json.h"
#include "n64.h"

#ifdef NIFF_HAVE_ASSIMP
#include "niff_assimp.h"
#endif

#define IMPORT_USAGE                                                                   \
    "MODEL -o OUT.niff [--min-weight PERCENT] [--max-nodes N] [--morph[=TABLE_NUM]]\n" \
    "       [--animation N|all | --no-animation] [--fps F | --fps source] [--json]\n"  \
    "       [--format EXT] [--time-limit SECONDS] [--verify]\n"                        \
    "       [--target n64[:scale=S,cache=N] [--scale K] [--texture-format F]]"

static const char import_help[] =
    "Reads a model with Assimp (glTF, FBX, Collada, DirectX .x, MD5, OBJ, ... any\n"
    "format it reads) and writes it as NIFF 2.0: the node tree as Objs, meshes\n"
    "without bones as TriGroups, each skin as an Envelope of FullWeightedParts and\n"
    "WeightedParts, morph targets of meshes without bones as TriGroup shape\n"
    "keys, materials and PNG/JPEG textures, the animation as channels.\n"
    "OUT is written atomically; on any error nothing is written.\n"
    "\n"
    "  -o OUT.niff         the file to write (\"-\": standard output)\n"
    "  --min-weight P      prune weights below P percent (default 1; 0 keeps all)\n"
    "  --max-nodes N       at most N influences per vertex, 1..16 (default 4)\n"
    "  --morph[=T]         also bake MorphParts for two-node hinge blends, with T\n"
    "                      tables: 9, 17 (default), 33 or 65\n"
    "  --animation N       import animation N (default 0, the first)\n"
    "  --animation all     import every animation (at most 256), one clip after\n"
    "                      another on the timeline, a frame apart; the report lists\n"
    "                      each clip's frames\n"
    "  --no-animation      import none (the rest pose still becomes channels\n"
    "                      where it differs from the bind pose)\n"
    "  --fps F             NIFF frames per source second (default 30, what the N64\n"
    "                      plays); the AnimGroups' frame_rate says F, which niff\n"
    "                      export then plays (no --fps needed there)\n"
    "  --fps source        one frame per source key: the source's own key rate,\n"
    "                      where its keys are evenly spaced (else exit 1, E0206)\n"
    "  --json              print what was made as JSON on standard output\n"
    "  --format EXT        MODEL - is in this format (glb, fbx, smd, ...: the file\n"
    "                      extension Assimp knows it by); only with MODEL -\n"
    "  --time-limit S      stop reading after S seconds (default 300; 0: none)\n"
    "  --verify            run the checker on the bytes written; an error refuses\n"
    "                      them (exit 1, nothing written)\n"
    "  --target n64[:scale=S,cache=N]\n"
    "                      make it fit the N64 (docs/n64.md): one model scale so that\n"
    "                      positions fit s16 at niff2nvf's scale S (default 20) with\n"
    "                      the most precision, textures resized to powers of two in\n"
    "                      TMEM, triangles ordered for an N-entry vertex buffer\n"
    "                      (default 32); reports each change and the budget\n"
    "  --scale K           with --target: multiply the model by K instead\n"
    "  --texture-format F  with --target: auto (default: per texture the format that\n"
    "                      keeps the most detail), rgba16, ci8 or ci4\n"
    "\n"
    "MODEL \"-\" is standard input (without --format Assimp guesses the format\n"
    "from the bytes; no textures beside it). Assimp reads the model in a child\n"
    "process (niff-import), so that a crash or a hang inside it is an error\n"
    "here. Exit codes: 0 written, 1 the model cannot be imported or OUT\n"
    "written, 2 usage.\n";

/* --time-limit's default: far beyond what any test model needs (the largest
 * assimp-testmodels file imports in under 10 s), short of "forever". */
#define IMPORT_DEFAULT_TIME_LIMIT 300.0

typedef struct import_args {
    const char *model, *out;
    const char *format; /* --format: the extension for MODEL -, or NULL */
    int json;
    int verify;        /* --verify: check the serialised bytes (docs/decisions.md) */
    double time_limit; /* seconds; 0: none */
    niff_import_opts opts;
} import_args;

static int usage(const char *fmt, const char *arg)
{
    return cli_usage_error("import", IMPORT_USAGE, fmt, arg);
}

static int parse_number(const char *s, double lo, double hi, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !(v >= lo && v <= hi)) return 0;
    *out = v;
    return 1;
}

/* The value of "--opt V" or "--opt=V": NULL when `arg` is not `opt`. */
static const char *value_of(int argc, char **argv, int *i, const char *opt, int *missing)
{
    size_t n = strlen(opt);
    const char *arg = argv[*i];
    if (strncmp(arg, opt, n) != 0) return NULL;
    if (arg[n] == '=') return arg + n + 1;
    if (arg[n] != '\0') return NULL;
    if (*i + 1 >= argc) {
        *missing = 1;
        return NULL;
    }
    return argv[++*i];
}

static int parse_args(int argc, char **argv, import_args *a)
{
    int operands_only = 0;
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i], *v;
        int missing = 0;
        double x;
        if (!operands_only && cli_is_help(arg)) {
            printf("usage: niff import %s\n\n%s", IMPORT_USAGE, import_help);
            return CLI_HELP_SHOWN;
        }
        if (!operands_only && strcmp(arg, "--") == 0) {
            operands_only = 1;
        } else if (operands_only || arg[0] != '-' || arg[1] == '\0') {
            if (a->model) return usage("unexpected argument '%s'", arg);
            a->model = arg;
        } else if ((v = value_of(argc, argv, &i, "-o", &missing)) != NULL) {
            a->out = v;
        } else if ((v = value_of(argc, argv, &i, "--min-weight", &missing)) != NULL) {
            if (!parse_number(v, 0, 100, &x)) return usage("--min-weight: '%s' is not 0..100", v);
            if (x == 0)
                a->opts.flags |= NIFF_IMPORT_KEEP_ALL_WEIGHTS;
            else
                a->opts.min_weight = (float)x;
        } else if ((v = value_of(argc, argv, &i, "--max-nodes", &missing)) != NULL) {
            if (!parse_number(v, 1, 16, &x) || x != floor(x))
                return usage("--max-nodes: '%s' is not 1..16", v);
            a->opts.max_nodes = (uint32_t)x;
        } else if (strcmp(arg, "--morph") == 0) {
            a->opts.morph_table_num = 17;
        } else if (strncmp(arg, "--morph=", 8) == 0) {
            if (!parse_number(arg + 8, 9, 65, &x) || (x != 9 && x != 17 && x != 33 && x != 65))
                return usage("--morph: '%s' is not 9, 17, 33 or 65", arg + 8);
            a->opts.morph_table_num = (uint32_t)x;
        } else if ((v = value_of(argc, argv, &i, "--animation", &missing)) != NULL) {
            if (strcmp(v, "all") == 0)
                a->opts.animation = NIFF_IMPORT_ALL_ANIMATIONS;
            else if (!parse_number(v, 0, 4294967294.0, &x) || x != floor(x))
                return usage("--animation: '%s' is neither an animation number nor 'all'", v);
            else
                a->opts.animation = (uint32_t)x;
        } else if ((v = value_of(argc, argv, &i, "--fps", &missing)) != NULL) {
            if (strcmp(v, "source") == 0) {
                a->opts.flags |= NIFF_IMPORT_SOURCE_RATE;
                a->opts.seconds_per_frame = 0;
            } else if (parse_number(v, 0, INFINITY, &x) && x > 0 && isfinite(x)) {
                a->opts.flags &= ~(uint32_t)NIFF_IMPORT_SOURCE_RATE;
                a->opts.seconds_per_frame = 1.0 / x;
            } else {
                return usage("--fps: '%s' is neither a positive number nor 'source'", v);
            }
        } else if ((v = value_of(argc, argv, &i, "--format", &missing)) != NULL) {
            size_t n = strlen(v);
            if (n == 0 || n > 16 ||
                strspn(v, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789") != n)
                return usage("--format: '%s' is not a file extension (glb, fbx, smd, ...)", v);
            a->format = v;
        } else if ((v = value_of(argc, argv, &i, "--time-limit", &missing)) != NULL) {
            if (!parse_number(v, 0, 1e6, &x))
                return usage("--time-limit: '%s' is not 0..1000000 seconds", v);
            a->time_limit = x;
        } else if (strcmp(arg, "--no-animation") == 0) {
            a->opts.flags |= NIFF_IMPORT_NO_ANIMATION;
        } else if (strcmp(arg, "--verify") == 0) {
            a->verify = 1;
        } else if (strcmp(arg, "--json") == 0) {
            a->json = 1;
        } else if (missing) {
            return usage("%s needs a value", arg);
        } else {
            return usage("unknown option '%s'", arg);
        }
    }
    if (!a->model) return usage("missing %s", "MODEL");
    if (!a->out) return usage("missing %s", "-o OUT.niff");
    if (a->json && cli_is_stdio(a->out))
        return usage("%s: --json and -o - both want standard output", "-o -");
    if (a->format && !cli_is_stdio(a->model))
        return usage("--format %s: only for MODEL - (a file's extension names its format)",
                     a->format);
    return CLI_OK;
}

#ifdef NIFF_HAVE_ASSIMP

static void print_json(const import_args *a, const niff_import_report *r,
                       const niff_assimp_scene *s, const cli_n64_import *n64)
{
    json_writer w;
    json_init(&w, stdout);
    json_begin_object(&w, NULL);
    json_string(&w, "file", cli_input_name(a->model));
    json_string(&w, "output", cli_output_name(a->out));
    json_u32(&w, "objs", r->obj_num);
    json_u32(&w, "null_objs", r->null_obj_num);
    json_u32(&w, "tri_groups", r->tri_group_num);
    json_u32(&w, "envelopes", r->envelope_num);
    json_begin_object(&w, "parts");
    json_u32(&w, "full_weighted", r->full_weighted_part_num);
    json_u32(&w, "weighted", r->weighted_part_num);
    json_u32(&w, "morph", r->morph_part_num);
    json_end_object(&w);
    json_begin_object(&w, "vertices");
    json_u32(&w, "source", r->vertex_num);
    json_u32(&w, "envelope", r->envelope_vtx_num);
    json_end_object(&w);
    json_u32(&w, "envelope_tris", r->envelope_tri_num);
    json_u32(&w, "tris", r->tri_num);
    json_u32(&w, "mats", r->mat_num);
    json_u32(&w, "texs", r->tex_num);
    json_begin_object(&w, "weights");
    json_f32(&w, "min_weight",
             (a->opts.flags & NIFF_IMPORT_KEEP_ALL_WEIGHTS) ? 0.0f
             : a->opts.min_weight                           ? a->opts.min_weight
                                                            : NIFF_IMPORT_DEFAULT_MIN_WEIGHT);
    json_u32(&w, "max_nodes",
             a->opts.max_nodes ? a->opts.max_nodes : NIFF_IMPORT_DEFAULT_MAX_NODES);
    json_u32(&w, "source", r->weight_num);
    json_u32(&w, "pruned", r->pruned_weight_num);
    json_u32(&w, "renormalised_vertices", r->renormalised_vtx_num);
    json_end_object(&w);
    json_begin_object(&w, "morph_targets");
    json_u32(&w, "source", r->morph_target_num);
    json_u32(&w, "left_out", r->morph_target_dropped_num);
    json_u32(&w, "shape_keys", r->shape_key_num);
    json_end_object(&w);
    if (r->seconds_per_frame > 0) {
        json_begin_object(&w, "animation");
        if (a->opts.animation == NIFF_IMPORT_ALL_ANIMATIONS) {
            json_string(&w, "index", "all");
            json_string(&w, "name", "");
        } else {
            json_u32(&w, "index", a->opts.animation);
            json_string(&w, "name", s->scene.animation[a->opts.animation].name);
        }
        json_u32(&w, "frame_rate", r->frame_rate);
        json_f32(&w, "seconds_per_frame", (float)r->seconds_per_frame);
        json_u32(&w, "animated_objs", r->animated_node_num);
        json_u32(&w, "keys", r->anim_key_num);
        json_f32(&w, "fit_error", (float)r->anim_fit_error);
        json_end_object(&w);
    } else {
        json_null(&w, "animation");
    }
    json_f32(&w, "seconds_per_frame", (float)r->seconds_per_frame);
    json_begin_array(&w, "clips");
    for (uint32_t i = 0; i < r->clip_num && i < NIFF_IMPORT_MAX_CLIPS; i++) {
        json_begin_object(&w, NULL);
        json_u32(&w, "animation", r->clip[i].animation);
        json_string(&w, "name", r->clip[i].name);
        json_u32(&w, "first_frame", r->clip[i].first_frame);
        json_u32(&w, "last_frame", r->clip[i].last_frame);
        json_end_object(&w);
    }
    json_end_array(&w);
    json_u32(&w, "rest_pose_objs", r->bind_channel_node_num);
    json_f32(&w, "model_size", (float)r->model_size);
    json_begin_array(&w, "notes");
    for (uint32_t i = 0; i < s->note_num && i < NIFF_ASSIMP_NOTE_MAX; i++)
        json_string(&w, NULL, s->note[i]);
    for (uint32_t i = 0; i < r->note_num && i < NIFF_IMPORT_NOTE_MAX; i++)
        json_string(&w, NULL, r->note[i]);
    json_end_array(&w);
    json_u32(&w, "notes_not_shown",
             (s->note_num > NIFF_ASSIMP_NOTE_MAX ? s->note_num - NIFF_ASSIMP_NOTE_MAX : 0) +
                 (r->note_num > NIFF_IMPORT_NOTE_MAX ? r->note_num - NIFF_IMPORT_NOTE_MAX : 0));
    cli_n64_import_json(&w, n64);
    json_end_object(&w);
    json_finish(&w);
}

/* Without --json: the frame the animation was resampled to, then the notes
 * (stderr: stdout may be the NIFF file). */
static void print_notes(const char *name, const import_args *a, const niff_import_report *r,
                        const niff_assimp_scene *s)
{
    char which[32];
    if (a->opts.animation == NIFF_IMPORT_ALL_ANIMATIONS)
        snprintf(which, sizeof which, "animations (all %u)", (unsigned)r->clip_num);
    else
        snprintf(which, sizeof which, "animation %u", (unsigned)a->opts.animation);
    if (r->seconds_per_frame > 0)
        fprintf(stderr,
                "%s: %s: frames of %.9g s (seconds_per_frame; %.9g a second, "
                "frame_rate %u), %u keys, fit error %.3g\n",
                name, which, r->seconds_per_frame, 1.0 / r->seconds_per_frame,
                (unsigned)r->frame_rate, (unsigned)r->anim_key_num, r->anim_fit_error);
    for (uint32_t i = 0; a->opts.animation == NIFF_IMPORT_ALL_ANIMATIONS && i < r->clip_num; i++)
        fprintf(stderr, "%s: clip %u (%s): frames %u-%u\n", name, (unsigned)r->clip[i].animation,
                r->clip[i].name, (unsigned)r->clip[i].first_frame, (unsigned)r->clip[i].last_frame);
    if (r->morph_target_num)
        fprintf(stderr, "%s: %u morph targets (%u left out): %u TriGroup shape keys\n", name,
                (unsigned)r->morph_target_num, (unsigned)r->morph_target_dropped_num,
                (unsigned)r->shape_key_num);
    for (uint32_t i = 0; i < s->note_num && i < NIFF_ASSIMP_NOTE_MAX; i++)
        fprintf(stderr, "%s: note: %s\n", name, s->note[i]);
    for (uint32_t i = 0; i < r->note_num && i < NIFF_IMPORT_NOTE_MAX; i++)
        fprintf(stderr, "%s: note: %s\n", name, r->note[i]);
}

static niff_assimp_scene *load(const char *model, const char *format, niff_error *err)
{
    if (!cli_is_stdio(model)) return niff_assimp_load(model, err);
    size_t size = 0;
    void *data = cli_load(model, &size, err);
    if (!data) return NULL;
    niff_assimp_scene *s = niff_assimp_load_memory(data, size, format ? format : "", err);
    free(data);
    return s;
}

int cli_import(int argc, char **argv)
{
    import_args a;
    memset(&a, 0, sizeof a);
    cli_n64_import n64;
    int rc = cli_n64_import_args(&argc, argv, IMPORT_USAGE, &n64);
    if (rc == CLI_OK) rc = parse_args(argc, argv, &a);
    if (rc != CLI_OK) return rc == CLI_HELP_SHOWN ? CLI_OK : rc;
    const char *name = cli_input_name(a.model);
    niff_error err;
    memset(&err, 0, sizeof err);
    niff_assimp_scene *s = load(a.model, a.format, &err);
    if (!s) {
        cli_print_diagnostic(stderr, name, &err);
        return CLI_INVALID;
    }
    niff_import_report r;
    niff_file *f = niff_import(&s->scene, &a.opts, &r, &err);
    if (!f) {
        cli_print_diagnostic(stderr, name, &err);
        niff_assimp_free(s);
        return CLI_INVALID;
    }
    rc = CLI_INVALID;
    int fitted = cli_n64_import_fit(&n64, name, f) == 0; /* (prints its error) */
    /* the checker runs on request only, and then once (docs/decisions.md,
     * "The import's self-check") */
    niff_write_opts check = {.flags = a.verify ? NIFF_WRITE_CHECK : NIFF_WRITE_NO_CHECK};
    niff_write_opts no_check = {.flags = NIFF_WRITE_NO_CHECK};
    size_t size = fitted ? niff_write_memory(f, &check, NULL, 0, &err) : 0;
    void *data = size ? malloc(size) : NULL;
    if (size == 0) {
        if (fitted) cli_print_diagnostic(stderr, name, &err);
    } else if (!data) {
        cli_report(name, NIFF_E_OUT_OF_MEMORY, "out of memory");
    } else if (niff_write_memory(f, &no_check, data, size, &err) != size) {
        cli_print_diagnostic(stderr, name, &err);
    } else {
        rc = cli_write(a.out, data, size);
        cli_n64_import_check(&n64, data, size);
    }
    free(data);
    niff_free(f);
    if (rc == CLI_OK) {
        if (a.json) {
            print_json(&a, &r, s, &n64);
        } else {
            print_notes(name, &a, &r, s);
            cli_n64_import_print(&n64, name);
        }
    }
    cli_n64_import_free(&n64);
    niff_assimp_free(s);
    return rc;
}

#elif defined(NIFF_IMPORT_HELPER)

/* niff itself: the arguments are checked here (usage errors and --help need no
 * child), then niff-import does the work. */
int cli_import(int argc, char **argv)
{
    import_args a;
    memset(&a, 0, sizeof a);
    a.time_limit = IMPORT_DEFAULT_TIME_LIMIT;
    /* the N64 options are checked on a copy: the child gets every argument */
    char **copy = malloc(((size_t)argc + 1) * sizeof *copy);
    if (!copy) {
        cli_report("niff import", NIFF_E_OUT_OF_MEMORY, "out of memory");
        return CLI_INVALID;
    }
    memcpy(copy, argv, (size_t)argc * sizeof *copy);
    copy[argc] = NULL;
    int copy_argc = argc;
    cli_n64_import n64;
    int rc = cli_n64_import_args(&copy_argc, copy, IMPORT_USAGE, &n64);
    if (rc == CLI_OK) rc = parse_args(copy_argc, copy, &a);
    free(copy);
    if (rc != CLI_OK) return rc == CLI_HELP_SHOWN ? CLI_OK : rc;
    return cli_import_run(argc, argv, cli_input_name(a.model), a.time_limit);
}

#else

int cli_import(int argc, char **argv)
{
    import_args a;
    memset(&a, 0, sizeof a);
    cli_n64_import n64;
    int rc = cli_n64_import_args(&argc, argv, IMPORT_USAGE, &n64);
    if (rc == CLI_OK) rc = parse_args(argc, argv, &a);
    if (rc != CLI_OK) return rc == CLI_HELP_SHOWN ? CLI_OK : rc;
    cli_report(cli_input_name(a.model), NIFF_E_IMPORT_SOURCE,
               "this niff was built without Assimp (libassimp-dev), so it cannot read models; "
               "rebuild with it installed (cmake -DNIFF_IMPORT_ASSIMP=ON)");
    return CLI_INVALID;
}

#endif
