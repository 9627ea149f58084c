/* --target n64[:scale=S,cache=N,budget=P] and the N64 budget figures
 * (cli/n64.h). */
#include "n64.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

/* One key=value of the spec; returns 0 or -1 (why filled). */
static int set_option(niff_n64_opts *o, const char *item, size_t len, char *why, size_t n)
{
    char buf[64];
    if (len >= sizeof buf) len = sizeof buf - 1;
    memcpy(buf, item, len);
    buf[len] = '\0';
    char *eq = strchr(buf, '=');
    if (!eq) {
        snprintf(why, n, "'%s' is not key=value (scale=S, cache=N, budget=P)", buf);
        return -1;
    }
    *eq = '\0';
    const char *key = buf, *value = eq + 1;
    char *end;
    errno = 0;
    if (strcmp(key, "scale") == 0) {
        double s = strtod(value, &end);
        if (!*value || *end || errno || !(s > 0) || !isfinite(s) || s > 1e30) {
            snprintf(why, n, "scale wants a number above 0, not '%s'", value);
            return -1;
        }
        o->scale = (float)s;
        return 0;
    }
    unsigned long v = strtoul(value, &end, 10);
    int bad = !*value || *end || value[0] == '-' || errno;
    if (strcmp(key, "cache") == 0) {
        if (bad || v < 3 || v > 1024) {
            snprintf(why, n, "cache wants a count of vertex buffer entries 3..1024, not '%s'",
                     value);
            return -1;
        }
        o->cache = (uint32_t)v;
        return 0;
    }
    if (strcmp(key, "budget") == 0) {
        if (bad || v < 1 || v > 100) {
            snprintf(why, n, "budget wants a percentage of RDRAM 1..100, not '%s'", value);
            return -1;
        }
        o->budget_percent = (uint32_t)v;
        return 0;
    }
    snprintf(why, n, "unknown target option '%s' (scale, cache, budget)", key);
    return -1;
}

static int parse(const char *spec, niff_n64_opts *o, char *why, size_t n)
{
    memset(o, 0, sizeof *o);
    if (strncmp(spec, "n64", 3) != 0 || (spec[3] != '\0' && spec[3] != ':')) {
        snprintf(why, n, "unknown target '%s' (the one target is n64)", spec);
        return -1;
    }
    if (spec[3] == '\0') return 0;
    const char *p = spec + 4;
    if (!*p) {
        snprintf(why, n, "'%s' names no option after the ':'", spec);
        return -1;
    }
    while (*p) {
        const char *comma = strchr(p, ',');
        size_t len = comma ? (size_t)(comma - p) : strlen(p);
        if (set_option(o, p, len, why, n) != 0) return -1;
        p += len;
        if (*p == ',') p++;
    }
    return 0;
}

int cli_take_target(int *argc, char **argv, const char *usage, int *given, niff_n64_opts *o)
{
    int out = 1;
    *given = 0;
    memset(o, 0, sizeof *o);
    for (int a = 1; a < *argc; a++) {
        const char *arg = argv[a], *value = NULL;
        if (strcmp(arg, "--") == 0) {
            while (a < *argc) argv[out++] = argv[a++];
            break;
        }
        if (strcmp(arg, "--target") == 0) {
            if (a + 1 >= *argc) return cli_usage_error(argv[0], usage, "--target needs n64");
            value = argv[++a];
        } else if (strncmp(arg, "--target=", 9) == 0) {
            value = arg + 9;
        } else {
            argv[out++] = argv[a];
            continue;
        }
        char why[160];
        if (parse(value, o, why, sizeof why) != 0)
            return cli_usage_error(argv[0], usage, "--target: %s", why);
        *given = 1;
    }
    *argc = out;
    return CLI_OK;
}

static const char *mesh_kind(uint32_t kind)
{
    switch (kind) {
    case NIFF_TAG_TRI_GROUP: return "TriGroup";
    case NIFF_TAG_ENVELOPE: return "Envelope";
    default: return "ClusterShape";
    }
}

void cli_n64_print(FILE *out, const char *name, const niff_n64_budget *b)
{
    fprintf(out,
            "%s: note: n64 at scale %g, %u-entry vertex buffer: %llu Vtx in %llu loads (%llu "
            "bytes), %llu display-list commands (%llu bytes), textures %llu bytes: %llu bytes, "
            "%.2f%% of 4 MB RDRAM\n",
            name, (double)b->scale, b->cache, (unsigned long long)b->vertices_loaded,
            (unsigned long long)b->loads, (unsigned long long)b->vtx_bytes,
            (unsigned long long)b->dl_commands, (unsigned long long)b->dl_bytes,
            (unsigned long long)b->texture_bytes, (unsigned long long)b->bytes,
            100.0 * (double)b->bytes / b->rdram_bytes);
    fprintf(out,
            "%s: note: n64 extent %g (fits s16 up to scale %g), finest detail %g (kept from "
            "scale %g), quantised to 1/%g = %g: %llu coordinates outside, %llu vertices merge\n",
            name, b->extent, b->scale_max, b->finest, b->scale_min, (double)b->scale,
            1.0 / b->scale, (unsigned long long)b->outside, (unsigned long long)b->merged);
    for (uint32_t i = 0; i < b->mesh_num; i++) {
        const niff_n64_mesh *m = &b->mesh[i];
        fprintf(out, "%s: note: n64 %s %u: %u triangles, %u vertices, %u loads (%llu vertices)\n",
                name, mesh_kind(m->kind), m->index, m->triangles, m->vertices, m->loads,
                (unsigned long long)m->vertices_loaded);
    }
}

void cli_n64_json(json_writer *w, const niff_n64_budget *b)
{
    json_begin_object(w, "n64");
    json_f32(w, "scale", b->scale);
    json_u32(w, "cache", b->cache);
    json_f32(w, "extent", (float)b->extent);
    json_f32(w, "scale_max", (float)b->scale_max);
    json_f32(w, "finest", (float)b->finest);
    json_f32(w, "scale_min", (float)b->scale_min);
    json_u64(w, "outside", b->outside);
    json_u64(w, "merged", b->merged);
    json_u64(w, "loads", b->loads);
    json_u64(w, "vertices_loaded", b->vertices_loaded);
    json_u64(w, "vtx_bytes", b->vtx_bytes);
    json_u64(w, "dl_commands", b->dl_commands);
    json_u64(w, "dl_bytes", b->dl_bytes);
    json_u64(w, "texture_bytes", b->texture_bytes);
    json_u64(w, "bytes", b->bytes);
    json_u32(w, "rdram_bytes", b->rdram_bytes);
    json_begin_array(w, "meshes");
    for (uint32_t i = 0; i < b->mesh_num; i++) {
        const niff_n64_mesh *m = &b->mesh[i];
        json_begin_object(w, NULL);
        json_string(w, "kind", mesh_kind(m->kind));
        json_u32(w, "index", m->index);
        json_u32(w, "triangles", m->triangles);
        json_u32(w, "vertices", m->vertices);
        json_u32(w, "loads", m->loads);
        json_u64(w, "vertices_loaded", m->vertices_loaded);
        json_end_object(w);
    }
    json_end_array(w);
    json_end_object(w);
}

/* ---- niff import --target n64 ------------------------------------------------------ */

static const char *format_name(uint32_t tex_type)
{
    switch (tex_type) {
    case 0x205u: return "RGBA16";
    case 0x405u: return "RGBA32";
    case 0x102u: return "CI8";
    case 0x002u: return "CI4";
    default: return "other";
    }
}

int cli_n64_import_args(int *argc, char **argv, const char *usage, cli_n64_import *n)
{
    memset(n, 0, sizeof *n);
    int rc = cli_take_target(argc, argv, usage, &n->on, &n->fit.target);
    if (rc != CLI_OK) return rc;
    int out = 1, scale_given = 0, format_given = 0;
    for (int a = 1; a < *argc; a++) {
        const char *arg = argv[a], *value = NULL, *opt = NULL;
        if (strcmp(arg, "--") == 0) {
            while (a < *argc) argv[out++] = argv[a++];
            break;
        }
        static const char *const opts[] = {"--scale", "--texture-format"};
        for (int k = 0; k < 2 && !opt; k++) {
            size_t len = strlen(opts[k]);
            if (strcmp(arg, opts[k]) == 0) {
                if (a + 1 >= *argc) return cli_usage_error(argv[0], usage, "%s needs a value", arg);
                opt = opts[k];
                value = argv[++a];
            } else if (strncmp(arg, opts[k], len) == 0 && arg[len] == '=') {
                opt = opts[k];
                value = arg + len + 1;
            }
        }
        if (!opt) {
            argv[out++] = argv[a];
            continue;
        }
        if (strcmp(opt, "--scale") == 0) {
            char *end;
            errno = 0;
            double k = strtod(value, &end);
            if (!*value || *end || errno || !(k > 0) || !isfinite(k))
                return cli_usage_error(argv[0], usage, "--scale wants a number above 0, not '%s'",
                                       value);
            n->fit.model_scale = k;
            scale_given = 1;
        } else {
            static const char *const names[] = {"auto", "rgba16", "ci8", "ci4"};
            uint32_t k = 0;
            while (k < 4 && strcmp(value, names[k]) != 0) k++;
            if (k == 4)
                return cli_usage_error(argv[0], usage,
                                       "--texture-format wants auto, rgba16, ci4 or ci8, not '%s'",
                                       value);
            n->fit.texture_format = k;
            format_given = 1;
        }
    }
    *argc = out;
    if ((scale_given || format_given) && !n->on)
        return cli_usage_error(argv[0], usage, "%s needs --target n64",
                               scale_given ? "--scale" : "--texture-format");
    n->fit.order = cli_n64_meshopt_order();
    return CLI_OK;
}

int cli_n64_import_fit(cli_n64_import *n, const char *name, niff_file *f)
{
    if (!n->on) return 0;
    niff_error err;
    n->have_before = niff_n64_budget_of(f, &n->fit.target, NULL, &n->before, NULL) == 0;
    if (niff_n64_fit(f, &n->fit, &n->report, &err) != 0) {
        cli_print_diagnostic(stderr, name, &err);
        return -1;
    }
    n->have_after = niff_n64_budget_of(f, &n->fit.target, NULL, &n->after, NULL) == 0;
    return 0;
}

void cli_n64_import_check(cli_n64_import *n, const void *data, size_t size)
{
    if (!n->on) return;
    niff_check_opts o = {0};
    o.target = NIFF_TARGET_N64;
    o.n64 = n->fit.target;
    niff_check_memory(data, size, &o, &n->check);
    n->checked = 1;
}

void cli_n64_import_print(const cli_n64_import *n, const char *name)
{
    if (!n->on) return;
    const niff_n64_fit_report *r = &n->report;
    double s = n->after.scale;
    fprintf(stderr,
            "%s: n64: model scale %.9g (%s): extent %g -> %g, within +-%g for s16 at scale %g; "
            "positions step by 1/%g = %g (%g in the source's units)\n",
            name, r->model_scale, r->scale_chosen ? "chosen for the most precision" : "--scale",
            r->extent, r->new_extent, 32767.0 / s, s, s, r->quantum, r->quantum / r->model_scale);
    for (uint32_t i = 0; i < r->tex_num && i < NIFF_N64_FIT_TEX_MAX; i++) {
        const niff_n64_tex_fit *t = &r->tex[i];
        fprintf(stderr,
                "%s: n64: TexImg %u (%u Tex): %ux%u %s %llu bytes -> %ux%u %s %llu bytes of TMEM, "
                "%u colours, RMS difference %.3g of 255\n",
                name, t->tex_img, t->tex_num, t->width, t->height, format_name(t->tex_type),
                (unsigned long long)t->bytes, t->new_width, t->new_height,
                format_name(t->new_tex_type), (unsigned long long)t->new_bytes, t->colours, t->rms);
    }
    fprintf(stderr,
            "%s: n64: triangles ordered for a %u-entry vertex buffer (%s): %llu -> %llu loads\n",
            name, n->after.cache,
            n->fit.order ? "meshoptimizer meshlets or the built-in order, the better"
                         : "the built-in order",
            (unsigned long long)r->loads, (unsigned long long)r->new_loads);
    if (r->merged)
        fprintf(stderr, "%s: n64: %llu vertices still merge at 1/%g (W0802 below)\n", name,
                (unsigned long long)r->merged, s);
    if (n->have_before && n->have_after)
        fprintf(stderr,
                "%s: n64: budget %llu -> %llu bytes (Vtx %llu -> %llu, display lists %llu -> %llu, "
                "textures %llu -> %llu)\n",
                name, (unsigned long long)n->before.bytes, (unsigned long long)n->after.bytes,
                (unsigned long long)n->before.vtx_bytes, (unsigned long long)n->after.vtx_bytes,
                (unsigned long long)n->before.dl_bytes, (unsigned long long)n->after.dl_bytes,
                (unsigned long long)n->before.texture_bytes,
                (unsigned long long)n->after.texture_bytes);
    for (uint32_t i = 0; n->checked && i < n->check.diag_num; i++)
        if (n->check.diag[i].code >= 800 && n->check.diag[i].code < 900)
            cli_print_diagnostic(stderr, name, &n->check.diag[i]);
}

static void budget_json(json_writer *w, const char *key, const niff_n64_budget *b)
{
    json_begin_object(w, key);
    json_u64(w, "loads", b->loads);
    json_u64(w, "vtx_bytes", b->vtx_bytes);
    json_u64(w, "dl_bytes", b->dl_bytes);
    json_u64(w, "texture_bytes", b->texture_bytes);
    json_u64(w, "bytes", b->bytes);
    json_f32(w, "extent", (float)b->extent);
    json_u64(w, "outside", b->outside);
    json_u64(w, "merged", b->merged);
    json_end_object(w);
}

void cli_n64_import_json(json_writer *w, const cli_n64_import *n)
{
    if (!n->on) return;
    const niff_n64_fit_report *r = &n->report;
    json_begin_object(w, "n64");
    json_f32(w, "scale", n->after.scale);
    json_u32(w, "cache", n->after.cache);
    json_f32(w, "model_scale", (float)r->model_scale);
    json_bool(w, "scale_chosen", r->scale_chosen);
    json_f32(w, "quantum", (float)r->quantum);
    json_u64(w, "loads", r->loads);
    json_u64(w, "new_loads", r->new_loads);
    json_begin_array(w, "textures");
    for (uint32_t i = 0; i < r->tex_num && i < NIFF_N64_FIT_TEX_MAX; i++) {
        const niff_n64_tex_fit *t = &r->tex[i];
        json_begin_object(w, NULL);
        json_u32(w, "tex_img", t->tex_img);
        json_u32(w, "width", t->width);
        json_u32(w, "height", t->height);
        json_string(w, "format", format_name(t->tex_type));
        json_u64(w, "bytes", t->bytes);
        json_u32(w, "new_width", t->new_width);
        json_u32(w, "new_height", t->new_height);
        json_string(w, "new_format", format_name(t->new_tex_type));
        json_u64(w, "new_bytes", t->new_bytes);
        json_u32(w, "colours", t->colours);
        json_f32(w, "rms", (float)t->rms);
        json_end_object(w);
    }
    json_end_array(w);
    if (n->have_before) budget_json(w, "before", &n->before);
    if (n->have_after) budget_json(w, "after", &n->after);
    uint32_t warnings = 0;
    for (uint32_t i = 0; n->checked && i < n->check.diag_num; i++)
        warnings += n->check.diag[i].code >= 800 && n->check.diag[i].code < 900;
    json_u32(w, "n64_diagnostics", warnings);
    json_end_object(w);
}

void cli_n64_import_free(cli_n64_import *n)
{
    niff_n64_budget_free(&n->before);
    niff_n64_budget_free(&n->after);
    niff_diag_list_free(&n->check);
}
