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
