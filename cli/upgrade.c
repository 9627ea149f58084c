/* niff upgrade IN -o OUT [--no-check] [--json]: a NIFF 1.0 file as NIFF 2.0
 * (niff_upgrade, the SDK's niff1to2). A NIFF 2.0 IN is copied byte for byte,
 * with a note. */
#include <stdlib.h>
#include <string.h>

#include <niff/upgrade.h>

#include "cli.h"
#include "json.h"

static const char *const upgrade_flags[] = {"--no-check", "--json", NULL};
static const cli_spec upgrade_spec = {
    "IN -o OUT [--no-check] [--json]",
    "Writes the NIFF 1.0 file IN as NIFF 2.0, as the SDK's niff1to2 did: the nine\n"
    "NIFF 2.0 lists are added empty (headers only), every Obj, Shape, Cam, Mat,\n"
    "Tex, TexImg, AnimGroup, the SceneHeader and the FileHeader get the NIFF 2.0\n"
    "fields at their defaults (docs/decisions.md lists them), and nothing of the\n"
    "1.0 content changes: the result poses and exports as IN does. The version\n"
    "word keeps IN's creator and tool codes. The result is checked: a checker\n"
    "error refuses it (exit 1, OUT untouched).\n\n"
    "A NIFF 2.0 IN is written to OUT unchanged, byte for byte, with a note on\n"
    "stderr (exit 0). OUT is replaced atomically; \"-\" is standard input (IN)\n"
    "or standard output (OUT).\n\n"
    "  --no-check  do not run the checker on the result\n"
    "  --json      print a report on stdout: {\"file\", \"output\", \"upgraded\",\n"
    "              \"version_before\", \"version_after\", \"lists_added\",\n"
    "              \"bytes_before\", \"bytes_after\", \"notes\"} (not with -o -)\n",
    upgrade_flags, 1};

static void report_json(const char *in, const char *out, const niff_upgrade_report *r,
                        size_t before, size_t after)
{
    char v[16];
    json_writer w;
    json_init(&w, stdout);
    json_begin_object(&w, NULL);
    json_string(&w, "file", in);
    json_string(&w, "output", out);
    json_bool(&w, "upgraded", r->upgraded);
    snprintf(v, sizeof v, "0x%08x", (unsigned)r->version_before);
    json_string(&w, "version_before", v);
    snprintf(v, sizeof v, "0x%08x", (unsigned)r->version_after);
    json_string(&w, "version_after", v);
    json_u32(&w, "lists_added", r->lists_added);
    json_u64(&w, "bytes_before", before);
    json_u64(&w, "bytes_after", after);
    json_begin_array(&w, "notes");
    if (!r->upgraded) json_string(&w, NULL, "already NIFF 2.0: written unchanged");
    json_end_array(&w);
    json_end_object(&w);
    json_finish(&w);
}

int cli_upgrade(int argc, char **argv)
{
    const char *out, *in;
    int flag[2];
    int rc = cli_take_output(&argc, argv, &upgrade_spec, &out);
    if (rc == CLI_OK) rc = cli_parse(argc, argv, &upgrade_spec, flag, &in);
    if (rc != CLI_OK) return rc == CLI_HELP_SHOWN ? CLI_OK : rc;
    int no_check = flag[0], want_json = flag[1];
    if (want_json && cli_is_stdio(out))
        return cli_usage_error("upgrade", upgrade_spec.usage,
                               "--json prints on stdout: not with -o -");
    const char *name = cli_input_name(in);
    niff_error err;
    memset(&err, 0, sizeof err);
    size_t size;
    void *data;
    niff_file *f = cli_read_err(in, &err, &data, &size);
    if (!f) return CLI_INVALID;
    niff_upgrade_report r;
    rc = CLI_INVALID;
    if (niff_upgrade(f, NULL, &r, &err) != 0) {
        cli_print_diagnostic(stderr, name, &err);
    } else if (!r.upgraded) {
        fprintf(stderr, "%s: note: already NIFF 2.0 (version 0x%08x): written unchanged\n", name,
                (unsigned)r.version_before);
        rc = cli_write(out, data, size);
        if (rc == CLI_OK && want_json) report_json(name, out, &r, size, size);
    } else {
        size_t n;
        rc = cli_write_model("upgrade", name, f, out, no_check, &n);
        if (rc == CLI_OK && want_json) report_json(name, out, &r, size, n);
    }
    niff_free(f);
    free(data);
    return rc;
}
