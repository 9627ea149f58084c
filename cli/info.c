/* niff info FILE [--json]: what a file holds, list by list. */
#include <string.h>

#include "cli.h"
#include "json.h"

static const char *const info_flags[] = {"--json", NULL};
static const cli_spec info_spec = {
    "FILE [--json]",
    "Prints the version (creator, tool, NIFF version), the file size, every list\n"
    "present in file order (name, tag, offset, size, element count) and every\n"
    "envelope with its part and triangle counts. --json prints one JSON object\n"
    "(docs/cli.md).\n",
    info_flags, 1};

/* Where a list starts in the file and how many bytes it has. */
static void list_place(const niff_file *f, niff_list_id id, uint32_t *offset, uint32_t *size)
{
#define PLACE_(ID, m)                      \
    case ID:                               \
        *offset = f->m##_list.offset;      \
        *size = f->m##_list.m##_list_size; \
        return;
    switch (id) {
    case NIFF_LIST_SCENE:
        *offset = f->scene_list.offset;
        *size = f->scene_list.scene_size;
        return;
        PLACE_(NIFF_LIST_ENV, env)
        PLACE_(NIFF_LIST_CAM, cam)
        PLACE_(NIFF_LIST_LIGHT, light)
        PLACE_(NIFF_LIST_OBJ, obj)
        PLACE_(NIFF_LIST_SHAPE, shape)
        PLACE_(NIFF_LIST_VTX, vtx)
        PLACE_(NIFF_LIST_TRI, tri)
        PLACE_(NIFF_LIST_COLOR, color)
        PLACE_(NIFF_LIST_VECTOR, vector)
        PLACE_(NIFF_LIST_ST, st)
        PLACE_(NIFF_LIST_PART, part)
        PLACE_(NIFF_LIST_MAT, mat)
        PLACE_(NIFF_LIST_TEX, tex)
        PLACE_(NIFF_LIST_TEX_IMG, tex_img)
        PLACE_(NIFF_LIST_ANIM, anim)
        PLACE_(NIFF_LIST_COLL, coll)
        PLACE_(NIFF_LIST_SWITCH, switch)
        PLACE_(NIFF_LIST_NAME, name)
        PLACE_(NIFF_LIST_CI_IMG, ci_img)
        PLACE_(NIFF_LIST_COLOR_PALETTE, color_palette)
        PLACE_(NIFF_LIST_ENVELOPE, envelope)
        PLACE_(NIFF_LIST_CLUSTER, cluster)
        PLACE_(NIFF_LIST_WEIGHT, weight)
        PLACE_(NIFF_LIST_CHAIN_ROOT, chain_root)
        PLACE_(NIFF_LIST_JOINT, joint)
        PLACE_(NIFF_LIST_EFFECTOR, effector)
        PLACE_(NIFF_LIST_EXTERNAL_NAME, external_name)
    default: *offset = *size = 0; return;
    }
#undef PLACE_
}

/* The string of Name `index`, or NULL if there is no such Name. */
static const char *name_of(const niff_file *f, uint32_t index)
{
    return index < f->name_list.name_num ? f->name_list.name[index].name : NULL;
}

static void print_text(const char *path, const niff_file *f)
{
    uint32_t v = f->file_header.version;
    printf("%s: NIFF %u.%u, version 0x%08x (creator 0x%02x, tool 0x%02x), %u bytes\n", path,
           (unsigned)(v >> 8 & 0xff), (unsigned)(v & 0xff), (unsigned)v, (unsigned)(v >> 24),
           (unsigned)(v >> 16 & 0xff), (unsigned)f->file_header.file_size);
    printf("lists (%u, in file order):\n", (unsigned)f->list_order_num);
    printf("  %-18s %-10s %-10s %10s %8s\n", "name", "tag", "offset", "size", "count");
    for (uint32_t k = 0; k < f->list_order_num; k++) {
        niff_list_id id = f->list_order[k];
        uint32_t offset, size;
        list_place(f, id, &offset, &size);
        printf("  %-18s 0x%08x 0x%08x %10u %8u\n", niff_list_name(id), (unsigned)niff_list_tag(id),
               (unsigned)offset, (unsigned)size, (unsigned)niff_list_count(f, id));
    }
    printf("envelopes (%u):\n", (unsigned)f->envelope_list.envelope_num);
    for (uint32_t i = 0; i < f->envelope_list.envelope_num; i++) {
        const niff_envelope *e = &f->envelope_list.envelope[i];
        const char *name = name_of(f, e->envelope_name_index);
        printf("  envelope[%u] %s: full_weighted_part_num %u, weighted_part_num %u, "
               "morph_part_num %u, envelope_tri_num %u\n",
               (unsigned)i, name ? name : "(no name)", (unsigned)e->full_weighted_part_num,
               (unsigned)e->weighted_part_num, (unsigned)e->morph_part_num,
               (unsigned)e->envelope_tri_num);
    }
}

static void print_json(const char *path, const niff_file *f)
{
    json_writer w;
    char niff_version[16];
    uint32_t v = f->file_header.version;
    snprintf(niff_version, sizeof niff_version, "%u.%u", (unsigned)(v >> 8 & 0xff),
             (unsigned)(v & 0xff));
    json_init(&w, stdout);
    json_begin_object(&w, NULL);
    json_string(&w, "file", path);
    json_u32(&w, "version", v);
    json_u32(&w, "creator", v >> 24);
    json_u32(&w, "tool", v >> 16 & 0xff);
    json_string(&w, "niff_version", niff_version);
    json_u32(&w, "file_size", f->file_header.file_size);
    json_begin_array(&w, "lists");
    for (uint32_t k = 0; k < f->list_order_num; k++) {
        niff_list_id id = f->list_order[k];
        uint32_t offset, size;
        list_place(f, id, &offset, &size);
        json_begin_object(&w, NULL);
        json_string(&w, "name", niff_list_name(id));
        json_u32(&w, "tag", niff_list_tag(id));
        json_u32(&w, "offset", offset);
        json_u32(&w, "size", size);
        json_u32(&w, "count", niff_list_count(f, id));
        json_end_object(&w);
    }
    json_end_array(&w);
    json_begin_array(&w, "envelopes");
    for (uint32_t i = 0; i < f->envelope_list.envelope_num; i++) {
        const niff_envelope *e = &f->envelope_list.envelope[i];
        const char *name = name_of(f, e->envelope_name_index);
        json_begin_object(&w, NULL);
        json_u32(&w, "index", i);
        if (name)
            json_string(&w, "name", name);
        else
            json_null(&w, "name");
        json_u32(&w, "full_weighted_part_num", e->full_weighted_part_num);
        json_u32(&w, "weighted_part_num", e->weighted_part_num);
        json_u32(&w, "morph_part_num", e->morph_part_num);
        json_u32(&w, "envelope_tri_num", e->envelope_tri_num);
        json_end_object(&w);
    }
    json_end_array(&w);
    json_end_object(&w);
    json_finish(&w);
}

int cli_info(int argc, char **argv)
{
    int json;
    const char *path;
    int rc = cli_parse(argc, argv, &info_spec, &json, &path);
    if (rc != CLI_OK) return rc == CLI_HELP_SHOWN ? CLI_OK : rc;
    niff_file *f = cli_read(path);
    if (!f) return CLI_INVALID;
    if (json)
        print_json(cli_input_name(path), f);
    else
        print_text(cli_input_name(path), f);
    niff_free(f);
    return CLI_OK;
}
