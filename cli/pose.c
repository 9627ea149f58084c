/* niff pose FILE ...: evaluate the node transforms and the envelopes of a
 * file at a time, with overrides, and print them as JSON or write the
 * whole posed scene as a Wavefront OBJ (cli/pose_obj.c). Public API only
 * (niff/eval.h, niff/view.h, niff/obj.h); the options and outputs are
 * described in docs/eval.md and docs/export.md. */
#define _POSIX_C_SOURCE 200809L /* open_memstream */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <niff/eval.h>

#include "cli.h"
#include "json.h"
#include "pose_obj.h"

#define POSE_USAGE                                                                       \
    "FILE [--envelope N] [--time T] [--rotate NODE=rx,ry,rz] [--translate NODE=x,y,z]\n" \
    "       [--scale NODE=sx,sy,sz] [--ik-goal NODE=x,y,z] [--ik-up NODE=x,y,z]\n"       \
    "       [--no-ik] [--no-constraints] [--no-billboards] [--bind]\n"                   \
    "       [--morph-angle=axis-dot|interior] [--morph-interp=linear|nearest]\n"         \
    "       (-o OUT.obj | --json)"

static const char pose_help[] =
    "Evaluates every node's world matrix (Obj, ChainRoot, Joint, Effector) and\n"
    "deforms the envelopes at time T (frames, default 0: the file's own pose).\n"
    "\n"
    "  --envelope N        only envelope N (default: all)\n"
    "  --time T            frame to sample the animation at (key units)\n"
    "  --rotate NODE=rx,ry,rz     set the node's local rotation, degrees about\n"
    "                      its X, Y, Z axes in its own rotation order\n"
    "  --translate NODE=x,y,z     set the node's local translation\n"
    "  --scale NODE=sx,sy,sz      set the node's local scale\n"
    "  --ik-goal NODE=x,y,z       put the goal of NODE's IK chain at this world\n"
    "                      point (NODE: its ChainRoot, a Joint or the Effector)\n"
    "  --ik-up NODE=x,y,z         bend NODE's IK chain in the plane through this\n"
    "                      world point (as an UpVector object there)\n"
    "                      NODE: a name from the NameList, or obj:I,\n"
    "                      chain_root:I, joint:I, effector:I (all repeatable)\n"
    "  --no-ik             evaluate IK chains forward from the joints' animation\n"
    "  --no-constraints    ignore the NIFF 2.0 constraints\n"
    "  --no-billboards     billboards keep their own rotation\n"
    "  --bind              use the bind pose recovered from the envelope data\n"
    "                      (the nodes of WeightedParts; the others, and each\n"
    "                      group's anchor, keep the pose above) and report how\n"
    "                      far apart the WeightedPart copies stay in it\n"
    "  --morph-angle=A     MorphPart angle: axis-dot (default, as the N64\n"
    "                      runtime: acos of the two nodes' X axes, straight = 0)\n"
    "                      or interior (angle at the joint, straight = 180)\n"
    "  --morph-interp=I    linear (default) or nearest table entry\n"
    "  -o OUT.obj          write the posed scene (every Shape: TriGroups,\n"
    "                      ClusterShapes, Envelopes; with --envelope N only\n"
    "                      that one) as Wavefront OBJ, with OUT.mtl and the\n"
    "                      textures as OUT_N.png beside it (atomically; - for\n"
    "                      standard output, without materials)\n"
    "  --json              print nodes and deformed parts as JSON\n";

/* One --rotate / --translate / --scale / --ik-goal / --ik-up. */
typedef struct pose_override {
    int what; /* 'r', 't', 's', 'g' (goal), 'u' (up) */
    const char *arg;
} pose_override;

typedef struct pose_args {
    const char *file, *out;
    int json, bind, have_envelope;
    uint32_t pose_flags; /* NIFF_POSE_* */
    uint32_t envelope;
    float time;
    niff_eval_opts eval;
    pose_override *ov;
    int ov_num;
} pose_args;

static int parse_float(const char *s, float *out)
{
    char *end;
    double v;
    errno = 0;
    v = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v) || fabs(v) > 3.4e38) return 0;
    *out = (float)v;
    return 1;
}

static int parse_u32(const char *s, uint32_t *out)
{
    char *end;
    unsigned long v;
    if (*s < '0' || *s > '9') return 0;
    errno = 0;
    v = strtoul(s, &end, 10);
    if (*end != '\0' || errno == ERANGE || v > 0xffffffffUL) return 0;
    *out = (uint32_t)v;
    return 1;
}

/* "a,b,c" */
static int parse_vec3(const char *s, float v[3])
{
    char buf[128];
    char *p = buf, *comma;
    size_t len = strlen(s);
    if (len >= sizeof buf) return 0;
    memcpy(buf, s, len + 1);
    for (int k = 0; k < 3; k++) {
        comma = strchr(p, ',');
        if ((k < 2) != (comma != NULL)) return 0;
        if (comma) *comma = '\0';
        if (!parse_float(p, &v[k])) return 0;
        p = comma ? comma + 1 : p;
    }
    return 1;
}

static int usage(const char *fmt, const char *arg)
{
    char msg[512]; /* a command-line argument may be cut, a node name (< 256) never */
    snprintf(msg, sizeof msg, fmt, arg);
    return cli_usage_error("pose", POSE_USAGE, "%s", msg);
}

/* Splits NODE=VALUES into the node's name and the three values; a usage
 * error (before anything is read) when it is not that. */
static int parse_override(const char *arg, char node_name[256], float v[3])
{
    const char *eq = strrchr(arg, '=');
    if (!eq || eq == arg || (size_t)(eq - arg) >= 256) return usage("'%s' is not NODE=VALUES", arg);
    memcpy(node_name, arg, (size_t)(eq - arg));
    node_name[eq - arg] = '\0';
    if (!parse_vec3(eq + 1, v)) return usage("'%s': expected three numbers a,b,c", arg);
    return CLI_OK;
}

/* Options take their value as --opt=VALUE or --opt VALUE. */
static int parse_args(int argc, char **argv, pose_args *a)
{
    int operands = 0, done = 0;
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
            printf("usage: niff pose %s\n\n%s", POSE_USAGE, pose_help);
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
            uint32_t pose_flag;
        } flags[] = {{"--json", 0},
                     {"--bind", 0},
                     {"--no-ik", NIFF_POSE_NO_IK},
                     {"--no-constraints", NIFF_POSE_NO_CONSTRAINTS},
                     {"--no-billboards", NIFF_POSE_NO_BILLBOARDS}};
        int flag = -1;
        for (int k = 0; k < (int)(sizeof flags / sizeof flags[0]); k++)
            if (strcmp(name, flags[k].name) == 0) flag = k;
        if (flag >= 0) {
            if (val) return usage("option '%s' takes no value", name);
            if (flag == 0)
                a->json = 1;
            else if (flag == 1)
                a->bind = 1;
            else
                a->pose_flags |= flags[flag].pose_flag;
            continue;
        }
        static const char *const valued[] = {
            "--envelope", "--time",        "--rotate",       "--translate", "--scale",  "--ik-goal",
            "--ik-up",    "--morph-angle", "--morph-interp", "-o",          "--output", NULL};
        int known = 0;
        for (int k = 0; valued[k]; k++) known |= strcmp(name, valued[k]) == 0;
        if (!known) return usage("unknown option '%s'", arg);
        if (!val) {
            if (i + 1 >= argc) return usage("option '%s' needs a value", name);
            val = argv[++i];
        }
        if (strcmp(name, "--envelope") == 0) {
            if (!parse_u32(val, &a->envelope))
                return usage("--envelope: '%s' is not a number", val);
            a->have_envelope = 1;
        } else if (strcmp(name, "--time") == 0) {
            if (!parse_float(val, &a->time)) return usage("--time: '%s' is not a number", val);
        } else if (strcmp(name, "--morph-angle") == 0) {
            if (strcmp(val, "axis-dot") == 0)
                a->eval.morph_angle = NIFF_MORPH_ANGLE_AXIS_DOT;
            else if (strcmp(val, "interior") == 0)
                a->eval.morph_angle = NIFF_MORPH_ANGLE_INTERIOR;
            else
                return usage("--morph-angle: '%s' is neither axis-dot nor interior", val);
        } else if (strcmp(name, "--morph-interp") == 0) {
            if (strcmp(val, "linear") == 0)
                a->eval.morph_interp = NIFF_MORPH_INTERP_LINEAR;
            else if (strcmp(val, "nearest") == 0)
                a->eval.morph_interp = NIFF_MORPH_INTERP_NEAREST;
            else
                return usage("--morph-interp: '%s' is neither linear nor nearest", val);
        } else if (name[1] == 'o' || strcmp(name, "--output") == 0) {
            a->out = val;
        } else {
            char node_name[256];
            float v[3];
            int rc = parse_override(val, node_name, v);
            if (rc != CLI_OK) return rc;
            a->ov[a->ov_num].what = strcmp(name, "--ik-goal") == 0 ? 'g'
                                    : strcmp(name, "--ik-up") == 0 ? 'u'
                                                                   : name[2];
            a->ov[a->ov_num++].arg = val;
        }
    }
    if (!a->file) return usage("missing %s", "FILE");
    if (!a->out && !a->json) return usage("%s", "give -o OUT.obj or --json");
    if (a->out && a->json && cli_is_stdio(a->out))
        return usage("%s", "-o - and --json would both write to standard output");
    return CLI_OK;
}

/* The nodes an override may name, for the message when one names none:
 * each by its name, or as kind:I when it has none or an earlier node has
 * the same (niff_node_find would find that one). malloc'd; NULL when out of
 * memory. */
static char *node_names(const niff_file *f)
{
    char *list = NULL;
    size_t size = 0;
    FILE *fp = open_memstream(&list, &size);
    if (!fp) return NULL;
    for (uint32_t id = 0; id < niff_node_num(f); id++) {
        const char *name = niff_node_name(f, id);
        uint32_t index;
        fputs(id ? ", " : "", fp);
        niff_node_kind(f, id, &index);
        if (*name && niff_node_find(f, name) == id)
            fputs(name, fp);
        else
            fprintf(fp, "%s:%u", niff_node_kind_name(f, id), (unsigned)index);
    }
    if (fclose(fp) != 0) {
        free(list);
        return NULL;
    }
    return list;
}

/* Applies the overrides; a usage error for a NODE the file does not have. */
static int apply_overrides(const pose_args *a, const char *file, const niff_file *f,
                           niff_pose *pose)
{
    static const float deg = 3.14159265358979323846f / 180.0f;
    for (int k = 0; k < a->ov_num; k++) {
        char node_name[256];
        float v[3];
        uint32_t node;
        int rc = parse_override(a->ov[k].arg, node_name, v);
        if (rc != CLI_OK) return rc;
        node = niff_node_find(f, node_name);
        if (node == NIFF_NONE) {
            char *names = node_names(f);
            rc = cli_usage_error_in("pose", POSE_USAGE, file,
                                    "no node '%s'; the nodes are %s (or name one as obj:I, "
                                    "chain_root:I, joint:I or effector:I)",
                                    node_name, names ? names : "(out of memory)");
            free(names);
            return rc;
        }
        if (a->ov[k].what == 'r') {
            for (int c = 0; c < 3; c++) v[c] *= deg;
            niff_pose_set_rotate(pose, node, v);
        } else if (a->ov[k].what == 't') {
            niff_pose_set_translate(pose, node, v);
        } else if (a->ov[k].what == 's') {
            niff_pose_set_scale(pose, node, v);
        } else if (!(a->ov[k].what == 'g' ? niff_pose_set_ik_goal(pose, node, v)
                                          : niff_pose_set_ik_up(pose, node, v))) {
            return cli_usage_error_in("pose", POSE_USAGE, file,
                                      "'%s' is no node of a two-bone IK chain", node_name);
        }
    }
    return CLI_OK;
}

/* ------------------------------------------------------------------ JSON */

static void json_xyz_list(json_writer *w, const char *key, const float *out, size_t x, size_t y,
                          size_t z, uint32_t n)
{
    json_begin_array(w, key);
    for (uint32_t i = 0; i < n; i++) {
        json_begin_array(w, NULL);
        json_f32(w, NULL, out[x + i]);
        json_f32(w, NULL, out[y + i]);
        json_f32(w, NULL, out[z + i]);
        json_end_array(w);
    }
    json_end_array(w);
}

static const char *name_of(const niff_file *f, uint32_t name_index)
{
    if (name_index < f->name_list.name_num && f->name_list.name[name_index].name)
        return f->name_list.name[name_index].name;
    return NULL;
}

static void json_name(json_writer *w, const niff_file *f, uint32_t name_index)
{
    const char *s = name_of(f, name_index);
    if (s)
        json_string(w, "name", s);
    else
        json_null(w, "name");
}

static void json_nodes(json_writer *w, const niff_file *f, const niff_pose *pose,
                       const niff_mat34 *world)
{
    json_begin_array(w, "nodes");
    for (uint32_t id = 0; id < pose->node_num; id++) {
        uint32_t index;
        niff_node_kind(f, id, &index);
        json_begin_object(w, NULL);
        json_string(w, "kind", niff_node_kind_name(f, id));
        json_u32(w, "index", index);
        json_string(w, "name", niff_node_name(f, id));
        json_u32(w, "id", id);
        if (pose->parent[id] == NIFF_NONE)
            json_null(w, "parent");
        else
            json_u32(w, "parent", pose->parent[id]);
        json_begin_array(w, "world");
        for (int r = 0; r < 4; r++) {
            json_begin_array(w, NULL);
            for (int c = 0; c < 4; c++)
                json_f32(w, NULL, r < 3 ? world[id].m[r][c] : (c == 3 ? 1.0f : 0.0f));
            json_end_array(w);
        }
        json_end_array(w);
        json_end_object(w);
    }
    json_end_array(w);
}

/* WeightedPart only: for each affected node j, every vertex of node j's own
 * VtxGroup moved by node j's world matrix (M_j · v_j, unweighted). The
 * copies of one vertex coincide where the pose is the one the skin was
 * bound in, which makes this a check of the node transforms. */
static void json_node_copies(json_writer *w, const niff_file *f, const niff_mat34 *world,
                             const niff_envelope *e, const niff_eval_part *p)
{
    const niff_weighted_part *wp = &e->weighted_part[p->index];
    json_begin_array(w, "node_copies");
    for (uint32_t j = 0; j < p->node_num; j++) {
        const niff_mat34 *m = &world[p->node[j]];
        uint32_t g = wp->weight_vtx_group_index[j];
        json_begin_array(w, NULL);
        for (uint32_t i = 0; g < f->vtx_list.vtx_group_num && i < p->vtx_num; i++) {
            const niff_vtx *v = &f->vtx_list.vtx_group[g].vtx[i];
            json_begin_array(w, NULL);
            for (int r = 0; r < 3; r++)
                json_f32(w, NULL,
                         m->m[r][0] * v->x_coordinate + m->m[r][1] * v->y_coordinate +
                             m->m[r][2] * v->z_coordinate + m->m[r][3]);
            json_end_array(w);
        }
        json_end_array(w);
    }
    json_end_array(w);
}

static void json_parts(json_writer *w, const niff_file *f, const niff_mat34 *world,
                       const niff_compiled_envelope *env, const float *out, uint32_t kind,
                       const char *key)
{
    json_begin_array(w, key);
    for (uint32_t k = 0; k < env->part_num; k++) {
        const niff_eval_part *p = &env->part[k];
        if (p->kind != kind) continue;
        json_begin_object(w, NULL);
        json_u32(w, "index", p->index);
        json_name(w, f, p->name_index);
        json_begin_array(w, "nodes");
        for (uint32_t j = 0; j < p->node_num; j++) json_u32(w, NULL, p->node[j]);
        json_end_array(w);
        if (kind == NIFF_TAG_MORPH_PART) json_f32(w, "angle", out[p->angle]);
        json_xyz_list(w, "positions", out, p->x, p->y, p->z, p->vtx_num);
        json_xyz_list(w, "normals", out, p->nx, p->ny, p->nz, p->nv_num);
        if (kind == NIFF_TAG_WEIGHTED_PART)
            json_node_copies(w, f, world, &f->envelope_list.envelope[env->envelope_index], p);
        json_end_object(w);
    }
    json_end_array(w);
}

static void json_spread(json_writer *w, const char *key, const niff_copy_spread *sp)
{
    json_begin_object(w, key);
    json_u64(w, "pairs", sp->pair_num);
    json_f32(w, "max", (float)sp->max);
    json_f32(w, "rms", (float)sp->rms);
    json_u64(w, "weighted_pairs", sp->weighted_pair_num);
    json_f32(w, "weighted_max", (float)sp->weighted_max);
    json_f32(w, "weighted_rms", (float)sp->weighted_rms);
    json_f32(w, "model_size", (float)sp->model_size);
    json_f32(w, "max_relative", (float)sp->max_relative);
    json_f32(w, "rms_relative", (float)sp->rms_relative);
    json_end_object(w);
}

static const char *bind_source_word(uint32_t source)
{
    switch (source) {
    case NIFF_BIND_SOURCE_ANCHOR: return "anchor";
    case NIFF_BIND_SOURCE_AFFINE: return "affine";
    case NIFF_BIND_SOURCE_RIGID: return "rigid";
    default: return "pose";
    }
}

/* "bind": how each node's matrix was found, and the spreads. */
static void json_bind(json_writer *w, const niff_bind_pose *b)
{
    json_begin_object(w, "bind");
    json_spread(w, "spread", &b->spread);
    json_spread(w, "reference_spread", &b->reference);
    json_begin_array(w, "nodes");
    for (uint32_t id = 0; id < b->node_num; id++) {
        json_begin_object(w, NULL);
        json_u32(w, "id", id);
        json_string(w, "source", bind_source_word(b->source[id]));
        if (b->anchor[id] == NIFF_NONE)
            json_null(w, "anchor");
        else
            json_u32(w, "anchor", b->anchor[id]);
        json_f32(w, "rms", (float)b->node_rms[id]);
        json_end_object(w);
    }
    json_end_array(w);
    json_end_object(w);
}

/* ------------------------------------------------------------------ main */

int cli_pose(int argc, char **argv)
{
    pose_args a;
    const char *name;
    niff_file *f = NULL;
    niff_pose *pose = NULL;
    niff_bind_pose *bind = NULL;
    const niff_mat34 *world;
    niff_copy_spread spread;
    niff_compiled_envelope **env = NULL;
    float **out = NULL;
    uint32_t first = 0, count = 0, k;
    int rc;
    niff_error err;
    memset(&a, 0, sizeof a);
    memset(&err, 0, sizeof err);
    a.ov = calloc((size_t)(argc > 0 ? argc : 1), sizeof *a.ov);
    if (!a.ov) return CLI_INVALID;
    rc = parse_args(argc, argv, &a);
    if (rc != CLI_OK) {
        free(a.ov);
        return rc == CLI_HELP_SHOWN ? CLI_OK : rc;
    }
    name = cli_input_name(a.file);
    f = cli_read(a.file);
    if (!f) {
        free(a.ov);
        return CLI_INVALID;
    }
    if (a.have_envelope && a.envelope >= f->envelope_list.envelope_num) {
        uint32_t n = f->envelope_list.envelope_num;
        if (n == 0)
            rc = cli_usage_error_in("pose", POSE_USAGE, name,
                                    "--envelope %u, but it has no envelopes", (unsigned)a.envelope);
        else if (n == 1)
            rc = cli_usage_error_in("pose", POSE_USAGE, name,
                                    "--envelope %u, but it has 1 envelope (0)",
                                    (unsigned)a.envelope);
        else
            rc = cli_usage_error_in("pose", POSE_USAGE, name,
                                    "--envelope %u, but it has %u envelopes (0-%u)",
                                    (unsigned)a.envelope, (unsigned)n, (unsigned)(n - 1));
        goto done;
    }
    rc = CLI_INVALID;
    niff_pose_opts po;
    memset(&po, 0, sizeof po);
    po.flags = a.pose_flags;
    pose = niff_pose_create(f, &po, &err);
    if (!pose) {
        cli_print_diagnostic(stderr, name, &err);
        goto done;
    }
    niff_pose_set_time(pose, a.time);
    if ((rc = apply_overrides(&a, name, f, pose)) != CLI_OK) goto done;
    rc = CLI_INVALID;
    niff_pose_update(pose);
    for (k = 0; k < pose->warnings.diag_num; k++)
        cli_print_diagnostic(stderr, name, &pose->warnings.diag[k]);
    world = pose->world;
    if (a.bind) {
        niff_bind_opts bo;
        memset(&bo, 0, sizeof bo);
        bo.reference = pose;
        bind = niff_bind_pose_recover(f, &bo, &err);
        if (!bind) {
            cli_print_diagnostic(stderr, name, &err);
            goto done;
        }
        world = bind->world;
        fprintf(stderr,
                "%s: bind pose: WeightedPart copies %.3g apart at most, rms %.3g (%.3g and %.3g of "
                "the model size %.4g)\n",
                name, bind->spread.max, bind->spread.rms, bind->spread.max_relative,
                bind->spread.rms_relative, bind->spread.model_size);
    }
    if (niff_copy_spread_measure(f, world, NULL, &spread, &err) != 0) {
        cli_print_diagnostic(stderr, name, &err);
        goto done;
    }

    count = f->envelope_list.envelope_num;
    if (a.have_envelope) {
        first = a.envelope;
        count = 1;
    }
    env = calloc(count ? count : 1, sizeof *env);
    out = calloc(count ? count : 1, sizeof *out);
    if (!env || !out) goto done;
    for (k = 0; k < count; k++) {
        env[k] = niff_envelope_compile(f, first + k, &a.eval, &err);
        if (!env[k]) {
            cli_print_diagnostic(stderr, name, &err);
            goto done;
        }
        out[k] = malloc(niff_envelope_output_floats(env[k]) * sizeof(float) + 1);
        if (!out[k]) goto done;
        niff_envelope_evaluate(env[k], world, out[k]);
    }

    if (a.out && cli_pose_obj(a.out, name, f, world, a.time, &a.eval,
                              a.have_envelope ? a.envelope : NIFF_NONE, argc, argv) != CLI_OK)
        goto done;
    if (a.json) {
        json_writer w;
        json_init(&w, stdout);
        json_begin_object(&w, NULL);
        json_string(&w, "file", name);
        json_f32(&w, "time", a.time);
        json_string(&w, "morph_angle",
                    a.eval.morph_angle == NIFF_MORPH_ANGLE_INTERIOR ? "interior" : "axis-dot");
        json_string(&w, "morph_interp",
                    a.eval.morph_interp == NIFF_MORPH_INTERP_NEAREST ? "nearest" : "linear");
        json_nodes(&w, f, pose, world);
        json_spread(&w, "copy_spread", &spread);
        if (bind) json_bind(&w, bind);
        json_begin_array(&w, "envelopes");
        for (k = 0; k < count; k++) {
            const niff_envelope *e = &f->envelope_list.envelope[first + k];
            json_begin_object(&w, NULL);
            json_u32(&w, "index", first + k);
            json_name(&w, f, e->envelope_name_index);
            json_parts(&w, f, world, env[k], out[k], NIFF_TAG_FULL_WEIGHTED_PART,
                       "full_weighted_parts");
            json_parts(&w, f, world, env[k], out[k], NIFF_TAG_WEIGHTED_PART, "weighted_parts");
            json_parts(&w, f, world, env[k], out[k], NIFF_TAG_MORPH_PART, "morph_parts");
            json_end_object(&w);
        }
        json_end_array(&w);
        json_end_object(&w);
        json_finish(&w);
        if (fflush(stdout) != 0) goto done;
    }
    rc = CLI_OK;
done:
    for (k = 0; env && out && k < count; k++) {
        niff_envelope_free(env[k]);
        free(out[k]);
    }
    free(env);
    free(out);
    niff_bind_pose_free(bind);
    niff_pose_free(pose);
    niff_free(f);
    free(a.ov);
    return rc;
}
