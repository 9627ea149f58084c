/* niff build FILE.json -o OUT [--keep-derived] [--no-check]: the JSON of
 * niff dump --json back into a NIFF file (niff_build_json). */
#include <stdlib.h>

#include <niff/json.h>

#include "cli.h"

static const char *const build_flags[] = {"--keep-derived", "--no-check", NULL};
static const cli_spec build_spec = {
    "FILE.json -o OUT [--keep-derived] [--no-check]",
    "Builds the NIFF file that FILE.json describes: the JSON niff dump --json\n"
    "writes for one file (docs/cli.md, docs/niff-dump.schema.json). The dump of a\n"
    "file builds the same bytes. After an edit, the fields the data decides\n"
    "(counts, sizes, size arrays, FileHeader byte counts, this_*_index, name\n"
    "padding, a list header size once its list's counts changed) are written as\n"
    "the data needs them, with one note on stderr per field that differs from\n"
    "the JSON; \"_type\" and \"_offset\" are not read. The built file is checked:\n"
    "a checker error refuses it (exit 1, OUT untouched). A value that is not\n"
    "what its field holds is one error line naming its JSON pointer\n"
    "(/VtxList/vtx_group/0/vtx/3/x) and what was expected; nothing is written.\n"
    "\"-\" is standard input (FILE.json) or standard output (OUT).\n\n"
    "  --keep-derived  write the derived fields as the JSON gives them (for\n"
    "                  building broken files on purpose); not checked\n"
    "  --no-check      do not run the checker on the built file\n",
    build_flags, 1};

typedef struct note_ctx {
    const char *name;
    int keep;
} note_ctx;

static void note(void *user, const char *pointer, uint32_t given, uint32_t written)
{
    const note_ctx *c = user;
    if (c->keep)
        fprintf(stderr, "%s: note: %s: %u kept as given (the data needs %u)\n", c->name, pointer,
                (unsigned)given, (unsigned)written);
    else
        fprintf(stderr, "%s: note: %s: %u in the JSON, %u written (recomputed)\n", c->name, pointer,
                (unsigned)given, (unsigned)written);
}

int cli_build(int argc, char **argv)
{
    const char *out, *in;
    int flag[2];
    int rc = cli_take_output(&argc, argv, &build_spec, &out);
    if (rc == CLI_OK) rc = cli_parse(argc, argv, &build_spec, flag, &in);
    if (rc != CLI_OK) return rc == CLI_HELP_SHOWN ? CLI_OK : rc;
    const char *name = cli_input_name(in);
    niff_error err;
    size_t size;
    char *text = cli_load(in, &size, &err);
    if (!text) {
        cli_print_diagnostic(stderr, name, &err);
        return CLI_INVALID;
    }
    note_ctx nc = {name, flag[0]};
    niff_json_opts o = {0};
    o.flags = (flag[0] ? NIFF_JSON_KEEP_DERIVED : 0u) | (flag[1] ? NIFF_JSON_NO_CHECK : 0u);
    o.note = note;
    o.note_user = &nc;
    void *bytes;
    size_t n;
    rc = niff_build_json(text, size, &o, &bytes, &n, &err);
    free(text);
    if (rc != 0) {
        cli_print_diagnostic(stderr, name, &err);
        if (err.code >= NIFF_E_WRITE_REFUSED && err.code < NIFF_E_IMPORT_SOURCE)
            fprintf(stderr,
                    "niff build: %s: the built file has checker errors; nothing written "
                    "(niff build --no-check writes it)\n",
                    name);
        return CLI_INVALID;
    }
    rc = cli_write(out, bytes, n);
    free(bytes);
    return rc;
}
