/* niff optimize IN -o OUT [--vertex-cache N] [--no-check] [--json]: a smaller
 * file that shows the same (niff_optimize, the SDK's niffopt), its triangles
 * ordered with meshoptimizer where niff was built with it (cli/n64_meshopt.c),
 * else with the built-in greedy order. */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include <niff/optimize.h>

#include "cli.h"
#include "json.h"
#include "n64.h"

static const char *const optimize_flags[] = {"--no-check", "--json", NULL};
static const cli_spec optimize_spec = {
    "IN -o OUT [--vertex-cache N] [--no-check] [--json]",
    "Writes IN (NIFF 1.0 or 2.0) smaller, showing the same: duplicate entries of\n"
    "the Vtx, VtxNv, TriNv, VtxColor, TriColor and St groups that TriGroups index\n"
    "are merged, the groups (also WeightGroups) and names nothing references are\n"
    "dropped, and each TriGroup's triangles are ordered for a vertex buffer of N\n"
    "entries (the N64's F3DEX holds 32), with meshoptimizer's meshlets where niff\n"
    "was built with it and the built-in greedy order otherwise, whichever needs\n"
    "fewer vertex loads. Only indices and order change: every vertex poses where\n"
    "it did. Envelope and Cluster groups, whose entries line up with others, are\n"
    "not merged; translucent TriGroups keep their order (docs/decisions.md). The\n"
    "result is checked: a checker error refuses it (exit 1, OUT untouched).\n"
    "OUT is replaced atomically; \"-\" is standard input (IN) or output (OUT).\n\n"
    "  --vertex-cache N  vertex buffer entries, 3 to 1024 (default 32)\n"
    "  --no-check        do not run the checker on the result\n"
    "  --json            print a report on stdout (not with -o -): bytes before and\n"
    "                    after, what was merged and dropped, and per TriGroup its\n"
    "                    triangles, N64 vertices and vertex loads before and after\n",
    optimize_flags, 1};

static const char *const kind_name[NIFF_OPTIMIZE_KIND_COUNT] = {
    "vtx", "vtx_nv", "tri_nv", "vtx_color", "tri_color", "st", "weight"};

/* Takes "--vertex-cache N" / "--vertex-cache=N" out of argv. CLI_OK or CLI_USAGE. */
static int take_cache(int *argc, char **argv, uint32_t *cache)
{
    int n = 1;
    *cache = 0;
    for (int i = 1; i < *argc; i++) {
        const char *arg = argv[i], *v = NULL;
        if (strcmp(arg, "--") == 0) {
            while (i < *argc) argv[n++] = argv[i++];
            break;
        }
        if (strcmp(arg, "--vertex-cache") == 0) {
            if (i + 1 >= *argc)
                return cli_usage_error("optimize", optimize_spec.usage,
                                       "--vertex-cache needs a value");
            v = argv[++i];
        } else if (strncmp(arg, "--vertex-cache=", 15) == 0) {
            v = arg + 15;
        } else {
            argv[n++] = argv[i];
            continue;
        }
        char *end;
        errno = 0;
        unsigned long x = strtoul(v, &end, 10);
        if (*v < '0' || *v > '9' || *end || errno || x < 3 || x > 1024)
            return cli_usage_error("optimize", optimize_spec.usage,
                                   "--vertex-cache: '%s' is not a number from 3 to 1024", v);
        *cache = (uint32_t)x;
    }
    *argc = n;
    return CLI_OK;
}

static void report_json(const char *in, const char *out, const niff_optimize_report *r,
                        size_t before, size_t after, int meshopt)
{
    json_writer w;
    json_init(&w, stdout);
    json_begin_object(&w, NULL);
    json_string(&w, "file", in);
    json_string(&w, "output", out);
    json_u64(&w, "bytes_before", before);
    json_u64(&w, "bytes_after", after);
    json_u32(&w, "vertex_cache", r->cache);
    json_string(&w, "order", meshopt ? "meshoptimizer or built-in" : "built-in");
    json_begin_object(&w, "entries_merged");
    for (int k = 0; k < NIFF_OPTIMIZE_KIND_COUNT - 1; k++)
        json_u64(&w, kind_name[k], r->entries_merged[k]);
    json_end_object(&w);
    json_begin_object(&w, "groups_dropped");
    for (int k = 0; k < NIFF_OPTIMIZE_KIND_COUNT; k++)
        json_u32(&w, kind_name[k], r->groups_dropped[k]);
    json_end_object(&w);
    json_u32(&w, "names_dropped", r->names_dropped);
    json_u32(&w, "groups_kept_aligned", r->groups_kept_aligned);
    json_u64(&w, "loads_before", r->loads);
    json_u64(&w, "loads_after", r->new_loads);
    json_begin_array(&w, "tri_groups");
    for (uint32_t i = 0; i < r->tri_group_num; i++) {
        const niff_optimize_tri_group *t = &r->tri_group[i];
        json_begin_object(&w, NULL);
        json_u32(&w, "index", t->index);
        json_u32(&w, "triangles", t->tri_num);
        json_u32(&w, "vertices_before", t->vertices);
        json_u32(&w, "vertices_after", t->new_vertices);
        json_u32(&w, "loads_before", t->loads);
        json_u32(&w, "loads_after", t->new_loads);
        json_bool(&w, "order_kept", t->order_kept);
        json_end_object(&w);
    }
    json_end_array(&w);
    json_begin_array(&w, "notes");
    if (!meshopt) json_string(&w, NULL, "built without meshoptimizer: the built-in order only");
    for (uint32_t i = 0; i < r->tri_group_num; i++)
        if (r->tri_group[i].order_kept) {
            char note[128];
            snprintf(note, sizeof note,
                     "TriGroup %u keeps its order (shown translucent, or its Parts are shared)",
                     (unsigned)r->tri_group[i].index);
            json_string(&w, NULL, note);
        }
    json_end_array(&w);
    json_end_object(&w);
    json_finish(&w);
}

int cli_optimize(int argc, char **argv)
{
    const char *out, *in;
    int flag[2];
    uint32_t cache;
    int rc = take_cache(&argc, argv, &cache);
    if (rc == CLI_OK) rc = cli_take_output(&argc, argv, &optimize_spec, &out);
    if (rc == CLI_OK) rc = cli_parse(argc, argv, &optimize_spec, flag, &in);
    if (rc != CLI_OK) return rc == CLI_HELP_SHOWN ? CLI_OK : rc;
    int no_check = flag[0], want_json = flag[1];
    if (want_json && cli_is_stdio(out))
        return cli_usage_error("optimize", optimize_spec.usage,
                               "--json prints on stdout: not with -o -");
    const char *name = cli_input_name(in);
    niff_error err;
    memset(&err, 0, sizeof err);
    size_t size;
    niff_file *f = cli_read_err(in, &err, NULL, &size);
    if (!f) return CLI_INVALID;
    niff_optimize_opts o;
    memset(&o, 0, sizeof o);
    o.cache = cache;
    o.order = cli_n64_meshopt_order();
    niff_optimize_report r;
    rc = CLI_INVALID;
    if (niff_optimize(f, &o, &r, &err) != 0) {
        cli_print_diagnostic(stderr, name, &err);
        niff_free(f);
        return CLI_INVALID;
    }
    size_t n;
    rc = cli_write_model("optimize", name, f, out, no_check, &n);
    if (rc == CLI_OK && want_json) report_json(name, out, &r, size, n, o.order != NULL);
    niff_optimize_report_free(&r);
    niff_free(f);
    return rc;
}
