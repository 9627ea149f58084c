/* niff to-nvf FILE -o OUT.nvf: the file as NVF, the format Nintendo's N64 NVF
 * runtime loads (an open niff2nvf; docs/nvf.md). Options as niff2nvf's:
 * --scale S (20), --vtxcache N (32), --vtxload N (32), --fog-off, --mark-off;
 * --json reports what was written. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <niff/nvf.h>

#include "cli.h"
#include "json.h"

static const char usage_text[] =
    "FILE -o OUT.nvf [--scale S] [--vtxcache N] [--vtxload N] [--fog-off] [--mark-off] [--json]";

static const char help_text[] =
    "Writes FILE as an NVF file (FORM NVFB), the format the N64 NVF runtime loads,\n"
    "with niff2nvf's options and defaults. Every position is multiplied by the\n"
    "scale and stored as a 16-bit integer; the animation is sampled at every NIFF\n"
    "frame. What NVF or the writer cannot express is an error E09xx (nothing is\n"
    "written); what the NVF shows differently is a note on stderr (and in --json's\n"
    "left_out). docs/nvf.md has the details.\n\n"
    "  -o OUT.nvf     the output (written atomically; - for standard output)\n"
    "  --scale S      NVF units per NIFF unit (default 20)\n"
    "  --vtxcache N   vertex cache slots of the microcode (default 32)\n"
    "  --vtxload N    vertices one load may bring (default 32, at most the cache)\n"
    "  --fog-off      no fog (DFOG)\n"
    "  --mark-off     no effector marks (MRKR)\n"
    "  --json         one JSON object on stdout: the chunks written by type, scale,\n"
    "                 nvf_time_per_frame (runtime time units per NIFF frame),\n"
    "                 first_frame, last_frame, nodes, roots, refs, left_out\n";

static int usage(const char *fmt, const char *arg)
{
    return cli_usage_error("to-nvf", usage_text, fmt, arg);
}

static int parse_float(const char *s, float *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v) || fabs(v) > 3.4e38) return 0;
    *out = (float)v;
    return 1;
}

static int parse_u32(const char *s, uint32_t *out)
{
    char *end;
    if (*s < '0' || *s > '9') return 0;
    errno = 0;
    unsigned long v = strtoul(s, &end, 10);
    if (*end != '\0' || errno == ERANGE || v > 0xffffffffUL) return 0;
    *out = (uint32_t)v;
    return 1;
}

static void report_json(const char *file, const niff_nvf_result *r)
{
    json_writer w;
    json_init(&w, stdout);
    json_begin_object(&w, NULL);
    json_string(&w, "file", file);
    json_u64(&w, "bytes", r->size);
    json_f32(&w, "scale", r->scale);
    json_f32(&w, "nvf_time_per_frame", r->time_per_frame);
    json_u32(&w, "first_frame", r->first_frame);
    json_u32(&w, "last_frame", r->last_frame);
    json_u32(&w, "nodes", r->node_num);
    json_u32(&w, "roots", r->root_num);
    json_u32(&w, "refs", r->ref_num);
    json_begin_object(&w, "chunks");
    for (uint32_t i = 0; i < r->chunk_type_num; i++)
        json_u32(&w, r->chunk[i].type, r->chunk[i].count);
    json_end_object(&w);
    json_begin_array(&w, "left_out");
    for (uint32_t i = 0; i < r->note_num; i++) json_string(&w, NULL, r->note[i]);
    json_end_array(&w);
    json_u32(&w, "left_out_count", r->note_count);
    json_end_object(&w);
    json_finish(&w);
}

int cli_to_nvf(int argc, char **argv)
{
    const char *file = NULL, *out = NULL;
    int json = 0;
    niff_nvf_opts o;
    memset(&o, 0, sizeof o);
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i];
        if (cli_is_help(arg)) {
            printf("usage: niff to-nvf %s\n\n%s", usage_text, help_text);
            return CLI_OK;
        }
        if (arg[0] != '-' || arg[1] == '\0') {
            if (file) return usage("unexpected argument '%s'", arg);
            file = arg;
            continue;
        }
        if (strcmp(arg, "--json") == 0) {
            json = 1;
        } else if (strcmp(arg, "--fog-off") == 0) {
            o.flags |= NIFF_NVF_FOG_OFF;
        } else if (strcmp(arg, "--mark-off") == 0) {
            o.flags |= NIFF_NVF_MARK_OFF;
        } else if (strcmp(arg, "-o") == 0 || strcmp(arg, "--scale") == 0 ||
                   strcmp(arg, "--vtxcache") == 0 || strcmp(arg, "--vtxload") == 0) {
            if (i + 1 >= argc) return usage("option '%s' needs a value", arg);
            const char *val = argv[++i];
            if (arg[1] == 'o') {
                out = val;
            } else if (arg[2] == 's') {
                if (!parse_float(val, &o.scale) || !(o.scale > 0.0f))
                    return usage("--scale: '%s' is not a positive number", val);
            } else if (strcmp(arg, "--vtxcache") == 0) {
                if (!parse_u32(val, &o.vtx_cache) || o.vtx_cache < 3 || o.vtx_cache > 80)
                    return usage("--vtxcache: '%s' is not a number from 3 to 80", val);
            } else {
                if (!parse_u32(val, &o.vtx_load) || o.vtx_load < 1)
                    return usage("--vtxload: '%s' is not a positive number", val);
            }
        } else {
            return usage("unknown option '%s'", arg);
        }
    }
    if (!file) return usage("missing %s", "FILE");
    if (!out) return usage("%s", "give -o OUT.nvf");
    if (json && cli_is_stdio(out))
        return usage("%s", "-o - and --json would both write to standard output");
    uint32_t cache = o.vtx_cache ? o.vtx_cache : NIFF_NVF_DEFAULT_VTXCACHE;
    if (o.vtx_load > cache) return usage("%s", "--vtxload is larger than the vertex cache");

    niff_file *f = cli_read(file);
    if (!f) return CLI_INVALID;
    niff_nvf_result r;
    niff_error err;
    int rc = CLI_OK;
    if (niff_nvf_write(f, &o, &r, &err) != 0) {
        cli_print_diagnostic(stderr, cli_input_name(file), &err);
        niff_free(f);
        return CLI_INVALID;
    }
    for (uint32_t i = 0; i < r.note_num; i++)
        fprintf(stderr, "niff to-nvf: %s: note: %s\n", cli_input_name(file), r.note[i]);
    if (r.note_count > r.note_num)
        fprintf(stderr, "niff to-nvf: %s: %u more notes\n", cli_input_name(file),
                (unsigned)(r.note_count - r.note_num));
    rc = cli_write(out, r.data, r.size);
    if (rc == CLI_OK && json) report_json(cli_input_name(file), &r);
    niff_nvf_result_free(&r);
    niff_free(f);
    return rc;
}
