/* niff view FILE [-o OUT.html] [--no-open]: one self-contained HTML page that
 * shows the file in a browser, offline, from file:// (docs/cli.md).
 *
 * The page (cli/view/: view.html, view.css, view.js) and three.js
 * (third_party/three/, unmodified) are carried by the binary (cli/embed.h).
 * Into the page go the GLB that niff export writes (niff_gltf_export, base64),
 * the JSON of `info --json`, `check --json` and `export --json` for the file
 * (the commands' own writers), and the envelope data of every vertex (which
 * part of which kind it belongs to, its nodes and weights) from niff_view,
 * the gathering the export itself is built on. The three.js modules go in as
 * base64 too; view.js loads them as blob: modules (docs/decisions.md).
 * Without -o the page is written to a new temporary directory, its path
 * printed, and opened with xdg-open where there is one. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <niff/gltf.h>
#include <niff/view.h>

#include "cli.h"
#include "embed.h"
#include "json.h"

extern char **environ;

#define VIEW_USAGE "FILE [-o OUT.html|-] [--no-open]"

static const char view_help[] =
    "Writes one self-contained HTML page that shows FILE in a web browser, offline\n"
    "(from file://, no server, nothing fetched): the scene as niff export writes it\n"
    "(orbit, zoom, pan), the animation (play, pause, scrub; the frame shown), the node\n"
    "tree (click a node: it and the vertices it moves are highlighted), the envelope\n"
    "(part kinds in colour, or one node's weights from 0 blue to 1 red), the check\n"
    "findings (codes, field paths) and the facts of niff info. three.js (MIT licence,\n"
    "kept in the page) comes with niff.\n"
    "\n"
    "  -o OUT.html   write the page there (- : standard output)\n"
    "  (no -o)       write it into a new temporary directory, print its path and\n"
    "                open it with xdg-open where there is one\n"
    "  --no-open     without -o: print the path, do not open it\n"
    "\n"
    "exit codes: 0 written, 1 FILE cannot be read or the page cannot be written,\n"
    "2 usage error\n";

typedef struct view_args {
    const char *file, *out;
    int no_open;
} view_args;

static int usage(const char *fmt, const char *arg)
{
    char msg[512];
    snprintf(msg, sizeof msg, fmt, arg);
    return cli_usage_error("view", VIEW_USAGE, "%s", msg);
}

static int parse_args(int argc, char **argv, view_args *a)
{
    int done = 0;
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i];
        if (done || arg[0] != '-' || arg[1] == '\0') {
            if (a->file) return usage("unexpected argument '%s'", arg);
            a->file = arg;
        } else if (strcmp(arg, "--") == 0) {
            done = 1;
        } else if (cli_is_help(arg)) {
            printf("usage: niff view %s\n\n%s", VIEW_USAGE, view_help);
            return CLI_HELP_SHOWN;
        } else if (strcmp(arg, "--no-open") == 0) {
            a->no_open = 1;
        } else if (strcmp(arg, "-o") == 0 || strcmp(arg, "--output") == 0) {
            if (i + 1 >= argc) return usage("option '%s' needs a value", arg);
            a->out = argv[++i];
        } else if (strncmp(arg, "--output=", 9) == 0) {
            a->out = arg + 9;
        } else {
            return usage("unknown option '%s'", arg);
        }
    }
    if (!a->file) return usage("missing %s", "FILE");
    if (a->out && a->no_open) return usage("%s", "--no-open is for the page without -o");
    return CLI_OK;
}

/* ------------------------------------------------------------ the page */

static const cli_embed_file *embedded(const char *name)
{
    for (size_t i = 0; i < cli_embed_file_num; i++)
        if (strcmp(cli_embed_files[i].name, name) == 0) return &cli_embed_files[i];
    return NULL; /* cannot happen: CMakeLists.txt embeds every name used here */
}

static void put_base64(FILE *out, const unsigned char *p, size_t n)
{
    static const char digit[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (size_t i = 0; i < n; i += 3) {
        uint32_t v = (uint32_t)p[i] << 16;
        if (i + 1 < n) v |= (uint32_t)p[i + 1] << 8;
        if (i + 2 < n) v |= p[i + 2];
        fputc(digit[v >> 18 & 63], out);
        fputc(digit[v >> 12 & 63], out);
        fputc(i + 1 < n ? digit[v >> 6 & 63] : '=', out);
        fputc(i + 2 < n ? digit[v & 63] : '=', out);
    }
}

/* Text for inside an HTML element, escaped (& < > "). */
static void put_html(FILE *out, const char *s)
{
    for (; *s; s++) {
        switch (*s) {
        case '&': fputs("&amp;", out); break;
        case '<': fputs("&lt;", out); break;
        case '>': fputs("&gt;", out); break;
        case '"': fputs("&quot;", out); break;
        default: fputc(*s, out);
        }
    }
}

/* JSON inside a <script> element: '<' only occurs inside JSON strings, where
 * \u003c means the same, so no "</script" or "<!--" can end the element. */
static void put_json_script(FILE *out, const char *id, const char *json, size_t n)
{
    fprintf(out, "<script type=\"application/json\" id=\"%s\">", id);
    while (n > 0 && json[n - 1] == '\n') n--;
    for (size_t i = 0; i < n; i++) {
        if (json[i] == '<')
            fputs("\\u003c", out);
        else
            fputc(json[i], out);
    }
    fputs("</script>\n", out);
}

static void put_base64_script(FILE *out, const char *id, const unsigned char *p, size_t n)
{
    fprintf(out, "<script type=\"application/octet-stream\" id=\"%s\">", id);
    put_base64(out, p, n);
    fputs("</script>\n", out);
}

/* A JSON document built in memory. */
typedef struct mem_json {
    FILE *fp;
    char *data;
    size_t size;
} mem_json;

static FILE *mem_open(mem_json *m)
{
    memset(m, 0, sizeof *m);
    m->fp = open_memstream(&m->data, &m->size);
    return m->fp;
}

/* Closes the stream; 0 when all of it was written. */
static int mem_close(mem_json *m)
{
    if (!m->fp) return -1;
    int bad = ferror(m->fp) != 0;
    if (fclose(m->fp) != 0) bad = 1;
    m->fp = NULL;
    return bad ? -1 : 0;
}

static const char *part_kind_word(uint32_t kind)
{
    switch (kind) {
    case NIFF_TAG_CLUSTER: return "cluster";
    case NIFF_TAG_FULL_WEIGHTED_PART: return "full_weighted";
    case NIFF_TAG_WEIGHTED_PART: return "weighted";
    case NIFF_TAG_MORPH_PART: return "morph";
    default: return "tri_group";
    }
}

static const char *geometry_kind_word(uint32_t kind)
{
    switch (kind) {
    case NIFF_TAG_ENVELOPE: return "envelope";
    case NIFF_TAG_CLUSTER_SHAPE: return "cluster_shape";
    default: return "tri_group";
    }
}

/* What binds each vertex of each mesh, in the order of the export's glTF
 * meshes and vertices (niff_gltf_export writes one glTF mesh per niff_view
 * mesh that has vertices and triangles, its vertices in the view's order):
 *   {"meshes":[{"gltf_mesh","obj","shape","geometry","geometry_index",
 *     "vertices","parts":[{"kind","index","nodes":[ids],"vertices",
 *     "weights":[node j's weight of vertex i at j*vertices+i] or null}],
 *     "vertex_part":[part of each vertex],"vertex_index":[its vertex in the part]}]}
 * Weights are the stored percentages / 100, not renormalised. */
static void envelope_json(FILE *out, const niff_view *v)
{
    json_writer w;
    json_init(&w, out);
    json_begin_object(&w, NULL);
    json_begin_array(&w, "meshes");
    uint32_t gltf_mesh = 0;
    for (uint32_t mi = 0; mi < v->mesh_num; mi++) {
        const niff_view_mesh *m = &v->mesh[mi];
        if (m->vtx_num == 0 || m->prim_num == 0) continue; /* as the export skips it */
        json_begin_object(&w, NULL);
        json_u32(&w, "gltf_mesh", gltf_mesh++);
        json_u32(&w, "obj", m->obj);
        json_u32(&w, "shape", m->shape);
        json_string(&w, "geometry", geometry_kind_word(m->geometry_kind));
        json_u32(&w, "geometry_index", m->geometry_index);
        json_u32(&w, "vertices", m->vtx_num);
        json_begin_array(&w, "parts");
        for (uint32_t p = 0; p < m->part_num; p++) {
            const niff_view_part *part = &m->part[p];
            json_begin_object(&w, NULL);
            json_string(&w, "kind", part_kind_word(part->kind));
            json_u32(&w, "index", part->index);
            json_begin_array(&w, "nodes");
            for (uint32_t k = 0; k < part->node_num; k++) json_u32(&w, NULL, part->node[k]);
            json_end_array(&w);
            json_u32(&w, "vertices", part->vtx_num);
            if (part->weight) {
                json_begin_array(&w, "weights");
                for (size_t k = 0; k < (size_t)part->node_num * part->vtx_num; k++)
                    json_f32(&w, NULL, part->weight[k]); /* null where not finite */
                json_end_array(&w);
            } else {
                json_null(&w, "weights");
            }
            json_end_object(&w);
        }
        json_end_array(&w);
        json_begin_array(&w, "vertex_part");
        for (uint32_t x = 0; x < m->vtx_num; x++) json_u32(&w, NULL, m->vtx_part[x]);
        json_end_array(&w);
        json_begin_array(&w, "vertex_index");
        for (uint32_t x = 0; x < m->vtx_num; x++) json_u32(&w, NULL, m->vtx_index[x]);
        json_end_array(&w);
        json_end_object(&w);
    }
    json_end_array(&w);
    json_end_object(&w);
    json_finish(&w);
}

/* The three.js modules the page runs, by their paths in the npm package;
 * view.js resolves their imports (docs/decisions.md). */
static const char *const three_module[] = {
    "build/three.core.js",
    "build/three.module.js",
    "examples/jsm/utils/BufferGeometryUtils.js",
    "examples/jsm/utils/SkeletonUtils.js",
    "examples/jsm/loaders/GLTFLoader.js",
    "examples/jsm/controls/OrbitControls.js",
};

/* The documents the page embeds, as JSON text. */
typedef struct page_data {
    mem_json info, check, export_report, envelope;
} page_data;

/* Writes the data of the page: one <script> element each. */
static void put_data(FILE *out, const page_data *d, const niff_gltf *g)
{
    put_json_script(out, "niff-info", d->info.data, d->info.size);
    put_json_script(out, "niff-check", d->check.data, d->check.size);
    put_json_script(out, "niff-export", d->export_report.data, d->export_report.size);
    put_json_script(out, "niff-envelope", d->envelope.data, d->envelope.size);
    put_base64_script(out, "niff-glb", g->data, g->size);
    for (size_t i = 0; i < sizeof three_module / sizeof three_module[0]; i++) {
        char name[128], id[128];
        snprintf(name, sizeof name, "third_party/three/%s", three_module[i]);
        snprintf(id, sizeof id, "three:%s", three_module[i]);
        const cli_embed_file *e = embedded(name);
        put_base64_script(out, id, e->data, e->size);
    }
    const cli_embed_file *lic = embedded("third_party/three/LICENSE");
    fputs("<script type=\"text/plain\" id=\"three-license\">", out);
    put_html(out, (const char *)lic->data);
    fputs("</script>\n", out);
}

/* The page: view.html with its markers <!--niff:NAME--> filled in. */
static void put_page(FILE *out, const char *title, const page_data *d, const niff_gltf *g)
{
    const char *t = (const char *)embedded("cli/view/view.html")->data;
    for (;;) {
        const char *mark = strstr(t, "<!--niff:");
        if (!mark) {
            fputs(t, out);
            return;
        }
        fwrite(t, 1, (size_t)(mark - t), out);
        const char *name = mark + 9, *end = strstr(name, "-->");
        if (!end) return; /* view.html is ours: every marker is closed */
        size_t n = (size_t)(end - name);
        if (n == 5 && memcmp(name, "title", 5) == 0) {
            put_html(out, title);
        } else if (n == 5 && memcmp(name, "style", 5) == 0) {
            fputs((const char *)embedded("cli/view/view.css")->data, out);
        } else if (n == 6 && memcmp(name, "script", 6) == 0) {
            fputs((const char *)embedded("cli/view/view.js")->data, out);
        } else if (n == 4 && memcmp(name, "data", 4) == 0) {
            put_data(out, d, g);
        }
        t = end + 3;
    }
}

/* ------------------------------------------------------------ output */

/* A new directory $TMPDIR/niff-view-XXXXXX and in it NAME.html, NAME being
 * FILE's name without its directory and extension. */
static int temp_output(const char *file, char *dir, size_t dir_size, char *path, size_t size)
{
    const char *base = getenv("TMPDIR");
    snprintf(dir, dir_size, "%s/niff-view-XXXXXX", base && *base ? base : "/tmp");
    if (!mkdtemp(dir)) {
        cli_report(dir, NIFF_E_IO, "cannot make a temporary directory: %s", strerror(errno));
        return -1;
    }
    const char *name = cli_is_stdio(file) ? "stdin" : file;
    const char *slash = strrchr(name, '/');
    if (slash) name = slash + 1;
    size_t n = strlen(name);
    const char *dot = strrchr(name, '.');
    if (dot && dot != name) n = (size_t)(dot - name);
    if (n == 0) name = "view", n = 4;
    snprintf(path, size, "%s/%.*s.html", dir, (int)n, name);
    return 0;
}

/* xdg-open's path where PATH has it, else NULL. */
static const char *find_opener(char *buf, size_t size)
{
    const char *path = getenv("PATH");
    while (path && *path) {
        const char *colon = strchr(path, ':');
        size_t n = colon ? (size_t)(colon - path) : strlen(path);
        if (n > 0 && snprintf(buf, size, "%.*s/xdg-open", (int)n, path) < (int)size &&
            access(buf, X_OK) == 0)
            return buf;
        path = colon ? colon + 1 : NULL;
    }
    return NULL;
}

/* Starts xdg-open on the page, its output on our stderr (stdout has the
 * path alone); niff does not wait for the browser. */
static void open_page(const char *page)
{
    char opener[4096];
    if (!find_opener(opener, sizeof opener)) return;
    posix_spawn_file_actions_t fa;
    if (posix_spawn_file_actions_init(&fa) != 0) return;
    posix_spawn_file_actions_adddup2(&fa, STDERR_FILENO, STDOUT_FILENO);
    char *argv[3] = {opener, (char *)page, NULL};
    pid_t pid;
    int rc = posix_spawn(&pid, opener, &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) fprintf(stderr, "niff view: cannot run %s: %s\n", opener, strerror(rc));
}

/* ------------------------------------------------------------ main */

static int build_data(const char *name, const char *out_name, const void *bytes, size_t size,
                      const niff_file *f, const niff_gltf *g, const niff_view *v, page_data *d)
{
    if (!mem_open(&d->info) || !mem_open(&d->check) || !mem_open(&d->export_report) ||
        !mem_open(&d->envelope))
        return -1;
    int rc = cli_info_json(d->info.fp, name, f);
    if (rc == CLI_OK) rc = cli_check_json(d->check.fp, name, bytes, size);
    cli_export_json(d->export_report.fp, name, out_name, NIFF_GLTF_GLB, g);
    envelope_json(d->envelope.fp, v);
    int bad = mem_close(&d->info) | mem_close(&d->check) | mem_close(&d->export_report) |
              mem_close(&d->envelope);
    return rc == CLI_OK && !bad ? 0 : -1;
}

static void free_data(page_data *d)
{
    mem_json *m[4] = {&d->info, &d->check, &d->export_report, &d->envelope};
    for (int i = 0; i < 4; i++) {
        if (m[i]->fp) fclose(m[i]->fp);
        free(m[i]->data);
    }
}

int cli_view(int argc, char **argv)
{
    view_args a;
    memset(&a, 0, sizeof a);
    int rc = parse_args(argc, argv, &a);
    if (rc != CLI_OK) return rc == CLI_HELP_SHOWN ? CLI_OK : rc;
    const char *name = cli_input_name(a.file);

    niff_error err;
    size_t size = 0;
    void *bytes = cli_load(a.file, &size, &err);
    niff_file *f = bytes ? niff_read_memory(bytes, size, NULL, &err) : NULL;
    if (!f) {
        cli_print_diagnostic(stderr, name, &err);
        free(bytes);
        return CLI_INVALID;
    }
    rc = CLI_INVALID;
    niff_gltf *g = niff_gltf_export(f, NULL, &err);
    niff_view *v = g ? niff_view_create(f, NULL, &err) : NULL;
    page_data d;
    memset(&d, 0, sizeof d);
    char dir[4096] = "", path[4096 + 256];
    const char *out = a.out ? a.out : path;
    if (!g || !v) {
        cli_print_diagnostic(stderr, name, &err);
    } else if (a.out || temp_output(a.file, dir, sizeof dir, path, sizeof path) == 0) {
        cli_output o;
        FILE *fp = NULL;
        if (build_data(name, cli_output_name(out), bytes, size, f, g, v, &d) != 0)
            cli_report(name, NIFF_E_OUT_OF_MEMORY, "out of memory");
        else
            fp = cli_output_open(&o, out);
        if (fp) {
            char title[4096 + 16];
            snprintf(title, sizeof title, "niff view: %s", name);
            put_page(fp, title, &d, g);
            rc = cli_output_close(&o, 1);
        }
        if (rc == CLI_OK)
            for (uint32_t i = 0; i < g->report.note_num; i++)
                fprintf(stderr, "%s: note: %s\n", name, g->report.note[i]);
        if (rc == CLI_OK && !a.out) {
            printf("%s\n", path);
            if (fflush(stdout) != 0) rc = CLI_INVALID;
            if (rc == CLI_OK && !a.no_open) open_page(path);
        } else if (rc != CLI_OK && !a.out) { /* no stray directory */
            remove(path);
            rmdir(dir);
        }
    }
    free_data(&d);
    niff_view_free(v);
    niff_gltf_free(g);
    niff_free(f);
    free(bytes);
    return rc;
}
