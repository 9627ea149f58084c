/* niff info FILE... [--json] [--lists]: what files hold, at a glance.
 *
 * The content, as a model tool shows it: version and creator, counts
 * (Objs, Shapes, TriGroups, vertices, triangles, materials, textures,
 * envelopes, IK chains, ...), each envelope's parts and nodes, each
 * texture's size, each IK chain, the node tree with names (the hierarchy the
 * evaluator builds, niff_pose_create), and each AnimGroup's frames and rate.
 * --lists adds the layout: every list with its tag, offset, size and count.
 * docs/cli.md describes the text and the JSON. */
#include <stdlib.h>
#include <string.h>

#include <niff/eval.h>

#include "cli.h"
#include "json.h"

static const char *const info_flags[] = {"--json", "--lists", NULL};
static const cli_spec info_spec = {
    "FILE... [--json] [--lists]",
    "Prints what each FILE holds: the NIFF version and creator, the counts of\n"
    "Objs, Shapes, TriGroups, vertices, triangles, materials, textures,\n"
    "envelopes and IK chains, then each envelope (parts by kind, nodes), each\n"
    "texture (size, images), each IK chain, the node tree with names and each\n"
    "AnimGroup (frames, frame_rate). FILE may be - (standard input).\n\n"
    "  --json   one JSON object per FILE, one per line (docs/cli.md)\n"
    "  --lists  also the layout: every list in file order (tag, offset, size, count)\n\n"
    "exit codes: 0 every FILE read, 1 one could not be read (the others are still\n"
    "shown), 2 usage error\n",
    info_flags, 1};

/* ------------------------------------------------------------------ model */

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

static uint32_t vtx_num_of(const niff_file *f, uint32_t vtx_group)
{
    return vtx_group < f->vtx_list.vtx_group_num ? f->vtx_list.vtx_group[vtx_group].vtx_num : 0;
}

/* A TriGroup's vertices: those of its (first) VtxGroup. */
static uint32_t tri_group_vtx_num(const niff_file *f, const niff_tri_group *g)
{
    int key = (g->tri_anim_type & NIFF_TRI_ANIM_VTX_KEY) != 0;
    if (!g->vtx.group_index || (key && g->vtx.anim_key_num == 0)) return 0;
    return vtx_num_of(f, g->vtx.group_index[0]);
}

/* An envelope's vertices: each part's own (a WeightedPart's per-node groups
 * and a MorphPart's tables are copies of one set). */
static uint32_t envelope_vtx_num(const niff_file *f, const niff_envelope *e)
{
    uint32_t n = 0;
    for (uint32_t i = 0; i < e->full_weighted_part_num; i++)
        n += vtx_num_of(f, e->full_weighted_part[i].full_weighted_vtx_group_index);
    for (uint32_t i = 0; i < e->weighted_part_num; i++) {
        const niff_weighted_part *w = &e->weighted_part[i];
        if (w->affected_node_num + w->external_affected_obj_num > 0)
            n += vtx_num_of(f, w->weight_vtx_group_index[0]);
    }
    for (uint32_t i = 0; i < e->morph_part_num; i++)
        if (e->morph_part[i].table_num > 0)
            n += vtx_num_of(f, e->morph_part[i].morph_vtx_group_index[0]);
    return n;
}

static uint32_t cluster_shape_vtx_num(const niff_file *f, const niff_cluster_shape *c)
{
    uint32_t n = 0;
    for (uint32_t i = 0; i < c->cluster_num; i++)
        n += vtx_num_of(f, c->cluster[i].cluster_vtx_group_index);
    return n;
}

/* Working memory of one file: a set of node ids (node, in insertion order,
 * and a stamp per id telling membership in O(1)), and the node tree as child
 * lists with a stack to walk it without recursion. Every array has
 * niff_node_num(f) entries. */
typedef struct scratch {
    uint32_t *node, num; /* the set */
    uint32_t *mark, stamp;
    uint32_t *first_child, *next_sibling, *stack;
} scratch;

static void set_begin(scratch *s)
{
    s->num = 0;
    s->stamp++;
}

/* Adds node (kind, index) to the set unless it is there or does not exist. */
static void set_add(const niff_file *f, uint32_t kind, uint32_t index, scratch *s)
{
    uint32_t id = niff_node_id(f, kind, index);
    if (id == NIFF_NONE || s->mark[id] == s->stamp) return;
    s->mark[id] = s->stamp;
    s->node[s->num++] = id;
}

/* The nodes an envelope's parts are bound to, in part order, into the set. */
static void envelope_nodes(const niff_file *f, const niff_envelope *e, scratch *s)
{
    set_begin(s);
    for (uint32_t i = 0; i < e->full_weighted_part_num; i++)
        set_add(f, e->full_weighted_part[i].kind_of_transform_node_full,
                e->full_weighted_part[i].transform_node_index_full, s);
    for (uint32_t i = 0; i < e->weighted_part_num; i++)
        for (uint32_t j = 0; j < e->weighted_part[i].affected_node_num; j++)
            set_add(f, e->weighted_part[i].kind_of_affected_node[j],
                    e->weighted_part[i].affected_node_index[j], s);
    for (uint32_t i = 0; i < e->morph_part_num; i++) {
        set_add(f, e->morph_part[i].kind_of_node0, e->morph_part[i].node_index0, s);
        set_add(f, e->morph_part[i].kind_of_node1, e->morph_part[i].node_index1, s);
    }
}

/* Joints followed from a ChainRoot: NIFF chains have two (format.md §4.8);
 * the bound keeps a damaged file's long or circular joint_index links cheap. */
#define IK_CHAIN_JOINTS_MAX 16

/* The nodes of IK chain `c` (ChainRoot, its Joints, the Effector) into the
 * set, following joint_index and effector_index. */
static void ik_chain_nodes(const niff_file *f, uint32_t c, scratch *s)
{
    uint32_t joint = f->chain_root_list.chain_root[c].joint_index;
    set_begin(s);
    set_add(f, NIFF_TAG_CHAIN_ROOT_LIST, c, s);
    for (int step = 0; joint < f->joint_list.joint_num && step < IK_CHAIN_JOINTS_MAX; step++) {
        const niff_joint *j = &f->joint_list.joint[joint];
        set_add(f, NIFF_TAG_JOINT_LIST, joint, s);
        if (j->effector_index < f->effector_list.effector_num) {
            set_add(f, NIFF_TAG_EFFECTOR_LIST, j->effector_index, s);
            break;
        }
        joint = j->joint_index;
    }
}

/* What a Shape's geometry is: its kind_of_node_for_geometry (0 in a NIFF 1.0
 * file, which can only have TriGroups) as a word. */
static const char *geometry_word(uint32_t kind)
{
    switch (kind) {
    case NIFF_TAG_ENVELOPE: return "Envelope";
    case NIFF_TAG_CLUSTER_SHAPE: return "ClusterShape";
    case 0:
    case NIFF_TAG_TRI_GROUP: return "TriGroup";
    default: return NULL;
    }
}

enum { ANIM_TYPE_STATIC = 0, ANIM_TYPE_FULL = 2, ANIM_TYPE_KEY = 3, ANIM_TYPE_BILLBOARD_OBJ = 4 };

static const char *anim_type_word(uint32_t type)
{
    switch (type) {
    case ANIM_TYPE_STATIC: return "STATIC";
    case ANIM_TYPE_FULL: return "FULL";
    case ANIM_TYPE_KEY: return "KEY";
    case ANIM_TYPE_BILLBOARD_OBJ: return "BILLBOARD_OBJ";
    default: return NULL;
    }
}

/* The frames an AnimGroup has values for, as niff_pose samples them
 * (docs/eval.md): FULL Anims are frames 0 .. anim_num-1, KEY Anims and the
 * NIFF 2.0 channels their keys, a STATIC Anim frame 0. */
typedef struct frame_range {
    int any;
    uint32_t first, last;
} frame_range;

static void frames_add(frame_range *r, uint32_t frame)
{
    if (!r->any || frame < r->first) r->first = frame;
    if (!r->any || frame > r->last) r->last = frame;
    r->any = 1;
}

#define CHANNEL_KEYS_(bit, member)                                                       \
    if ((g->use_animation_channel & NIFF2_ANIM_CHANNEL_##bit) && g->member##_num > 0) {  \
        for (uint32_t i = 0; i < g->member##_num; i++) frames_add(&r, g->member[i].key); \
    }

static frame_range anim_group_frames(const niff_anim_group *g)
{
    frame_range r = {0, 0, 0};
    uint32_t n = g->anim_num;
    if (n > 0 && g->anim_type != ANIM_TYPE_BILLBOARD_OBJ &&
        g->anim[0].anim_tag != NIFF_TAG_ANIM_BILLBOARD_OBJ) {
        uint32_t tag = g->anim[0].anim_tag;
        if (g->anim_type == ANIM_TYPE_KEY ||
            (g->anim_type != ANIM_TYPE_FULL && tag == NIFF_TAG_ANIM_KEY)) {
            for (uint32_t i = 0; i < n; i++) frames_add(&r, g->anim[i].key);
        } else if (g->anim_type == ANIM_TYPE_FULL || (tag == NIFF_TAG_ANIM_FULL && n > 1)) {
            frames_add(&r, 0);
            frames_add(&r, n - 1);
        } else {
            frames_add(&r, 0);
        }
    }
    CHANNEL_KEYS_(ROTATE_AXIS, rotate_axis)
    CHANNEL_KEYS_(ROTATE_X, rotate_x)
    CHANNEL_KEYS_(ROTATE_Y, rotate_y)
    CHANNEL_KEYS_(ROTATE_Z, rotate_z)
    CHANNEL_KEYS_(ORIENTATION_XY, orientation_xy)
    CHANNEL_KEYS_(TRANSLATION, translation)
    CHANNEL_KEYS_(UNIQUE_SCALE, unique_scale)
    CHANNEL_KEYS_(CLASSICAL_SCALE, classical_scale)
    return r;
}
#undef CHANNEL_KEYS_

/* Everything counted, for the text and the JSON alike. */
typedef struct content {
    uint32_t geometry_shapes[3]; /* Shapes on TriGroups, Envelopes, ClusterShapes */
    uint32_t vertices, triangles;
    uint32_t root_num; /* nodes without a parent */
} content;

static void count(const niff_file *f, const niff_pose *pose, content *c)
{
    memset(c, 0, sizeof *c);
    for (uint32_t i = 0; i < f->shape_list.shape_num; i++) {
        uint32_t kind = f->shape_list.shape[i].kind_of_node_for_geometry;
        c->geometry_shapes[kind == NIFF_TAG_ENVELOPE        ? 1
                           : kind == NIFF_TAG_CLUSTER_SHAPE ? 2
                                                            : 0]++;
    }
    for (uint32_t i = 0; i < f->tri_list.tri_group_num; i++) {
        c->vertices += tri_group_vtx_num(f, &f->tri_list.tri_group[i]);
        c->triangles += f->tri_list.tri_group[i].tri_num;
    }
    for (uint32_t i = 0; i < f->envelope_list.envelope_num; i++) {
        c->vertices += envelope_vtx_num(f, &f->envelope_list.envelope[i]);
        c->triangles += f->envelope_list.envelope[i].envelope_tri_num;
    }
    for (uint32_t i = 0; i < f->cluster_list.cluster_shape_num; i++) {
        c->vertices += cluster_shape_vtx_num(f, &f->cluster_list.cluster_shape[i]);
        c->triangles += f->cluster_list.cluster_shape[i].cluster_tri_num;
    }
    for (uint32_t id = 0; id < pose->node_num; id++) c->root_num += pose->parent[id] == NIFF_NONE;
}

/* ------------------------------------------------------------------- text */

/* Tree levels indented; deeper ones are printed at this indent with their depth. */
#define TREE_INDENT_MAX 32

static void print_name(const char *name)
{
    if (name && *name) {
        putchar(' ');
        json_write_escaped(stdout, name);
    }
}

static void print_node_names(const niff_file *f, const uint32_t *node, uint32_t n)
{
    for (uint32_t i = 0; i < n; i++) {
        uint32_t index;
        niff_node_kind(f, node[i], &index);
        printf("%s%s[%u]", i ? ", " : "", niff_node_kind_name(f, node[i]), (unsigned)index);
        print_name(niff_node_name(f, node[i]));
    }
}

static void text_lists(const niff_file *f)
{
    printf("lists (%u, in file order):\n", (unsigned)f->list_order_num);
    printf("  %-18s %-10s %-10s %10s %8s\n", "name", "tag", "offset", "size", "count");
    for (uint32_t k = 0; k < f->list_order_num; k++) {
        niff_list_id id = f->list_order[k];
        uint32_t offset, size;
        list_place(f, id, &offset, &size);
        printf("  %-18s 0x%08x 0x%08x %10u %8u\n", niff_list_name(id), (unsigned)niff_list_tag(id),
               (unsigned)offset, (unsigned)size, (unsigned)niff_list_count(f, id));
    }
}

/* One line of the node tree. */
static void text_node(const niff_file *f, uint32_t id, uint32_t depth)
{
    uint32_t index;
    uint32_t kind = niff_node_kind(f, id, &index);
    /* deeper than any real hierarchy: the indent stops growing and says how deep */
    if (depth <= TREE_INDENT_MAX)
        printf("%*s", (int)(2 + 2 * depth), "");
    else
        printf("%*s(depth %u) ", (int)(2 + 2 * TREE_INDENT_MAX), "", (unsigned)depth);
    printf("%s[%u]", niff_node_kind_name(f, id), (unsigned)index);
    print_name(niff_node_name(f, id));
    if (kind == NIFF_TAG_OBJ_LIST) {
        uint32_t sh_index = f->obj_list.obj[index].obj_shape_link;
        if (sh_index < f->shape_list.shape_num) {
            const niff_shape *sh = &f->shape_list.shape[sh_index];
            const char *geometry = geometry_word(sh->kind_of_node_for_geometry);
            printf(": shape[%u]", (unsigned)sh_index);
            print_name(name_of(f, sh->shape_name_index));
            if (geometry) printf(" (%s %u)", geometry, (unsigned)sh->shape_tri_link);
        }
    }
    putchar('\n');
}

/* The hierarchy the evaluator builds: the roots in id order, each followed
 * by its children (in id order), indented, depth first. The pose's parents
 * form a forest (niff_pose_create breaks cycles), so every node is printed
 * once; the walk uses s's child lists and stack, not recursion. */
static void text_tree(const niff_file *f, const niff_pose *pose, scratch *s)
{
    uint32_t n = pose->node_num, top = 0;
    for (uint32_t id = 0; id < n; id++) s->first_child[id] = s->next_sibling[id] = NIFF_NONE;
    for (uint32_t id = n; id-- > 0;) {
        uint32_t p = pose->parent[id];
        if (p >= n) continue;
        s->next_sibling[id] = s->first_child[p];
        s->first_child[p] = id;
    }
    /* the stack holds the next node to print at each depth */
    for (uint32_t root = 0; root < n; root++) {
        if (pose->parent[root] < n) continue;
        s->stack[top++] = root;
        while (top > 0) {
            uint32_t id = s->stack[top - 1];
            if (id == NIFF_NONE) {
                top--;
                if (top > 0) s->stack[top - 1] = s->next_sibling[s->stack[top - 1]];
                continue;
            }
            text_node(f, id, top - 1);
            if (top < n && s->first_child[id] != NIFF_NONE) {
                s->stack[top++] = s->first_child[id];
            } else {
                s->stack[top - 1] = s->next_sibling[id];
            }
        }
    }
}

static void print_text(const char *name, const niff_file *f, const niff_pose *pose, int lists,
                       scratch *s)
{
    uint32_t v = f->file_header.version;
    content c;
    count(f, pose, &c);
    printf("%s: NIFF %u.%u, version 0x%08x (creator 0x%02x, tool 0x%02x), %u bytes\n", name,
           (unsigned)(v >> 8 & 0xff), (unsigned)(v & 0xff), (unsigned)v, (unsigned)(v >> 24),
           (unsigned)(v >> 16 & 0xff), (unsigned)f->file_header.file_size);
    printf("  %-15s %u\n", "objs", (unsigned)f->obj_list.obj_num);
    printf("  %-15s %u (on TriGroups %u, Envelopes %u, ClusterShapes %u)\n", "shapes",
           (unsigned)f->shape_list.shape_num, (unsigned)c.geometry_shapes[0],
           (unsigned)c.geometry_shapes[1], (unsigned)c.geometry_shapes[2]);
    printf("  %-15s %u\n", "tri groups", (unsigned)f->tri_list.tri_group_num);
    printf("  %-15s %u\n", "envelopes", (unsigned)f->envelope_list.envelope_num);
    printf("  %-15s %u\n", "cluster shapes", (unsigned)f->cluster_list.cluster_shape_num);
    printf("  %-15s %u\n", "vertices", (unsigned)c.vertices);
    printf("  %-15s %u\n", "triangles", (unsigned)c.triangles);
    printf("  %-15s %u\n", "materials", (unsigned)f->mat_list.mat_num);
    printf("  %-15s %u (images: %u TexImg, %u CiImg)\n", "textures", (unsigned)f->tex_list.tex_num,
           (unsigned)f->tex_img_list.tex_img_num, (unsigned)f->ci_img_list.ci_img_num);
    printf("  %-15s %u (joints %u, effectors %u)\n", "ik chains",
           (unsigned)f->chain_root_list.chain_root_num, (unsigned)f->joint_list.joint_num,
           (unsigned)f->effector_list.effector_num);
    printf("  %-15s %u\n", "cameras", (unsigned)f->cam_list.cam_num);
    printf("  %-15s %u\n", "lights", (unsigned)f->light_list.light_num);
    printf("  %-15s %u\n", "anim groups", (unsigned)f->anim_list.anim_group_num);

    if (f->envelope_list.envelope_num) printf("envelopes:\n");
    for (uint32_t i = 0; i < f->envelope_list.envelope_num; i++) {
        const niff_envelope *e = &f->envelope_list.envelope[i];
        printf("  envelope[%u]", (unsigned)i);
        print_name(name_of(f, e->envelope_name_index));
        printf(": %u FullWeightedPart, %u WeightedPart, %u MorphPart; %u vertices, %u "
               "triangles; nodes ",
               (unsigned)e->full_weighted_part_num, (unsigned)e->weighted_part_num,
               (unsigned)e->morph_part_num, (unsigned)envelope_vtx_num(f, e),
               (unsigned)e->envelope_tri_num);
        envelope_nodes(f, e, s);
        print_node_names(f, s->node, s->num);
        putchar('\n');
    }
    if (f->tex_list.tex_num) printf("textures:\n");
    for (uint32_t i = 0; i < f->tex_list.tex_num; i++) {
        const niff_tex *t = &f->tex_list.tex[i];
        uint32_t images = t->tex_data_area.tex_tile_img_num;
        printf("  tex[%u]", (unsigned)i);
        print_name(name_of(f, t->tex_name_index));
        printf(": %ux%u, %u image%s\n", (unsigned)t->tex_data_area.tex_img_width,
               (unsigned)t->tex_data_area.tex_img_height, (unsigned)images, images == 1 ? "" : "s");
    }
    if (f->chain_root_list.chain_root_num) printf("ik chains:\n");
    for (uint32_t i = 0; i < f->chain_root_list.chain_root_num; i++) {
        printf("  ");
        ik_chain_nodes(f, i, s);
        print_node_names(f, s->node, s->num);
        putchar('\n');
    }
    if (pose->node_num) printf("nodes:\n");
    text_tree(f, pose, s);
    if (f->anim_list.anim_group_num) printf("anim groups:\n");
    for (uint32_t i = 0; i < f->anim_list.anim_group_num; i++) {
        const niff_anim_group *g = &f->anim_list.anim_group[i];
        const char *type = anim_type_word(g->anim_type);
        frame_range r = anim_group_frames(g);
        printf("  anim_group[%u]", (unsigned)i);
        print_name(name_of(f, g->anim_name_index));
        if (type)
            printf(": %s, ", type);
        else
            printf(": anim_type %u, ", (unsigned)g->anim_type);
        printf("%u Anim%s", (unsigned)g->anim_num, g->anim_num == 1 ? "" : "s");
        if (g->use_animation_channel) printf(", channels 0x%x", (unsigned)g->use_animation_channel);
        if (r.any)
            printf(", frames %u-%u", (unsigned)r.first, (unsigned)r.last);
        else
            printf(", no frames");
        printf(", frame_rate %u\n", (unsigned)g->frame_rate);
    }
    if (lists) text_lists(f);
}

/* ------------------------------------------------------------------- JSON */

static void json_name(json_writer *w, const char *key, const char *name)
{
    if (name && *name)
        json_string(w, key, name);
    else
        json_null(w, key);
}

static void json_ids(json_writer *w, const char *key, const uint32_t *id, uint32_t n)
{
    json_begin_array(w, key);
    for (uint32_t i = 0; i < n; i++) json_u32(w, NULL, id[i]);
    json_end_array(w);
}

static void json_lists(json_writer *w, const niff_file *f)
{
    json_begin_array(w, "lists");
    for (uint32_t k = 0; k < f->list_order_num; k++) {
        niff_list_id id = f->list_order[k];
        uint32_t offset, size;
        list_place(f, id, &offset, &size);
        json_begin_object(w, NULL);
        json_string(w, "name", niff_list_name(id));
        json_u32(w, "tag", niff_list_tag(id));
        json_u32(w, "offset", offset);
        json_u32(w, "size", size);
        json_u32(w, "count", niff_list_count(f, id));
        json_end_object(w);
    }
    json_end_array(w);
}

static void json_counts(json_writer *w, const niff_file *f, const content *c)
{
    json_begin_object(w, "counts");
    json_u32(w, "objs", f->obj_list.obj_num);
    json_u32(w, "shapes", f->shape_list.shape_num);
    json_u32(w, "shapes_on_tri_groups", c->geometry_shapes[0]);
    json_u32(w, "shapes_on_envelopes", c->geometry_shapes[1]);
    json_u32(w, "shapes_on_cluster_shapes", c->geometry_shapes[2]);
    json_u32(w, "tri_groups", f->tri_list.tri_group_num);
    json_u32(w, "envelopes", f->envelope_list.envelope_num);
    json_u32(w, "cluster_shapes", f->cluster_list.cluster_shape_num);
    json_u32(w, "vertices", c->vertices);
    json_u32(w, "triangles", c->triangles);
    json_u32(w, "materials", f->mat_list.mat_num);
    json_u32(w, "textures", f->tex_list.tex_num);
    json_u32(w, "tex_imgs", f->tex_img_list.tex_img_num);
    json_u32(w, "ci_imgs", f->ci_img_list.ci_img_num);
    json_u32(w, "ik_chains", f->chain_root_list.chain_root_num);
    json_u32(w, "joints", f->joint_list.joint_num);
    json_u32(w, "effectors", f->effector_list.effector_num);
    json_u32(w, "cameras", f->cam_list.cam_num);
    json_u32(w, "lights", f->light_list.light_num);
    json_u32(w, "anim_groups", f->anim_list.anim_group_num);
    json_end_object(w);
}

static void json_nodes(json_writer *w, const niff_file *f, const niff_pose *pose)
{
    json_begin_array(w, "nodes");
    for (uint32_t id = 0; id < pose->node_num; id++) {
        uint32_t index;
        uint32_t kind = niff_node_kind(f, id, &index);
        json_begin_object(w, NULL);
        json_u32(w, "id", id);
        json_string(w, "kind", niff_node_kind_name(f, id));
        json_u32(w, "index", index);
        json_name(w, "name", niff_node_name(f, id));
        if (pose->parent[id] == NIFF_NONE)
            json_null(w, "parent");
        else
            json_u32(w, "parent", pose->parent[id]);
        uint32_t s = kind == NIFF_TAG_OBJ_LIST ? f->obj_list.obj[index].obj_shape_link : NIFF_NONE;
        if (s < f->shape_list.shape_num)
            json_u32(w, "shape", s);
        else
            json_null(w, "shape");
        json_end_object(w);
    }
    json_end_array(w);
}

static void print_json(FILE *out, const char *name, const niff_file *f, const niff_pose *pose,
                       int lists, scratch *s)
{
    json_writer w;
    char niff_version[16];
    uint32_t v = f->file_header.version;
    content c;
    count(f, pose, &c);
    snprintf(niff_version, sizeof niff_version, "%u.%u", (unsigned)(v >> 8 & 0xff),
             (unsigned)(v & 0xff));
    json_init(&w, out);
    json_begin_object(&w, NULL);
    json_string(&w, "file", name);
    json_u32(&w, "version", v);
    json_u32(&w, "creator", v >> 24);
    json_u32(&w, "tool", v >> 16 & 0xff);
    json_string(&w, "niff_version", niff_version);
    json_u32(&w, "file_size", f->file_header.file_size);
    json_counts(&w, f, &c);

    json_begin_array(&w, "envelopes");
    for (uint32_t i = 0; i < f->envelope_list.envelope_num; i++) {
        const niff_envelope *e = &f->envelope_list.envelope[i];
        json_begin_object(&w, NULL);
        json_u32(&w, "index", i);
        json_name(&w, "name", name_of(f, e->envelope_name_index));
        json_u32(&w, "full_weighted_part_num", e->full_weighted_part_num);
        json_u32(&w, "weighted_part_num", e->weighted_part_num);
        json_u32(&w, "morph_part_num", e->morph_part_num);
        json_u32(&w, "envelope_tri_num", e->envelope_tri_num);
        json_u32(&w, "vertices", envelope_vtx_num(f, e));
        envelope_nodes(f, e, s);
        json_ids(&w, "nodes", s->node, s->num);
        json_end_object(&w);
    }
    json_end_array(&w);

    json_begin_array(&w, "textures");
    for (uint32_t i = 0; i < f->tex_list.tex_num; i++) {
        const niff_tex *t = &f->tex_list.tex[i];
        json_begin_object(&w, NULL);
        json_u32(&w, "index", i);
        json_name(&w, "name", name_of(f, t->tex_name_index));
        json_u32(&w, "width", t->tex_data_area.tex_img_width);
        json_u32(&w, "height", t->tex_data_area.tex_img_height);
        json_u32(&w, "images", t->tex_data_area.tex_tile_img_num);
        json_end_object(&w);
    }
    json_end_array(&w);

    json_begin_array(&w, "ik_chains");
    for (uint32_t i = 0; i < f->chain_root_list.chain_root_num; i++) {
        json_begin_object(&w, NULL);
        json_u32(&w, "index", i);
        json_name(&w, "name", name_of(f, f->chain_root_list.chain_root[i].chain_root_name_index));
        ik_chain_nodes(f, i, s);
        json_ids(&w, "nodes", s->node, s->num);
        json_end_object(&w);
    }
    json_end_array(&w);

    json_nodes(&w, f, pose);

    json_begin_array(&w, "anim_groups");
    for (uint32_t i = 0; i < f->anim_list.anim_group_num; i++) {
        const niff_anim_group *g = &f->anim_list.anim_group[i];
        frame_range r = anim_group_frames(g);
        json_begin_object(&w, NULL);
        json_u32(&w, "index", i);
        json_name(&w, "name", name_of(f, g->anim_name_index));
        json_u32(&w, "anim_type", g->anim_type);
        json_u32(&w, "anim_num", g->anim_num);
        json_u32(&w, "use_animation_channel", g->use_animation_channel);
        if (r.any) {
            json_u32(&w, "first_frame", r.first);
            json_u32(&w, "last_frame", r.last);
        } else {
            json_null(&w, "first_frame");
            json_null(&w, "last_frame");
        }
        json_u32(&w, "frame_rate", g->frame_rate);
        json_u32(&w, "anim_loop", g->anim_loop);
        json_end_object(&w);
    }
    json_end_array(&w);

    if (lists) json_lists(&w, f);
    json_end_object(&w);
    json_finish(&w);
}

/* For --json: a file that cannot be read still gets its line. */
static void print_json_error(const char *name, const niff_error *err)
{
    json_writer w;
    json_init(&w, stdout);
    json_begin_object(&w, NULL);
    json_string(&w, "file", name);
    json_begin_object(&w, "error");
    json_diagnostic(&w, err);
    json_end_object(&w);
    json_end_object(&w);
    json_finish(&w);
}

/* ------------------------------------------------------------------- main */

/* What f holds, to `out` as JSON (json) or to stdout as text. */
static int info_file(FILE *out, const char *name, const niff_file *f, int json, int lists,
                     int first)
{
    niff_error err;
    niff_pose *pose = niff_pose_create(f, NULL, &err);
    size_t n = (size_t)niff_node_num(f) + 1;
    scratch s = {malloc(n * sizeof *s.node),        0,
                 calloc(n, sizeof *s.mark),         0,
                 malloc(n * sizeof *s.first_child), malloc(n * sizeof *s.next_sibling),
                 malloc(n * sizeof *s.stack)};
    int rc = CLI_OK;
    if (!pose || !s.node || !s.mark || !s.first_child || !s.next_sibling || !s.stack) {
        cli_report(name, NIFF_E_OUT_OF_MEMORY, "out of memory");
        rc = CLI_INVALID;
    } else if (json) {
        print_json(out, name, f, pose, lists, &s);
    } else {
        if (!first) putchar('\n');
        print_text(name, f, pose, lists, &s);
    }
    free(s.node);
    free(s.mark);
    free(s.first_child);
    free(s.next_sibling);
    free(s.stack);
    niff_pose_free(pose);
    return rc;
}

int cli_info_json(FILE *out, const char *name, const niff_file *f)
{
    return info_file(out, name, f, 1, 0, 1);
}

static int info_one(const char *path, int json, int lists, int first)
{
    const char *name = cli_input_name(path);
    niff_error err;
    niff_file *f = cli_read_err(path, &err, NULL, NULL);
    if (!f) {
        if (json) print_json_error(name, &err);
        return CLI_INVALID;
    }
    int rc = info_file(stdout, name, f, json, lists, first);
    niff_free(f);
    return rc;
}

int cli_info(int argc, char **argv)
{
    int flag[2], n;
    const char **path = malloc((size_t)(argc > 0 ? argc : 1) * sizeof *path);
    if (!path) return CLI_INVALID;
    int rc = cli_parse_n(argc, argv, &info_spec, flag, path, &n);
    if (rc == CLI_OK) {
        for (int i = 0; i < n; i++)
            if (info_one(path[i], flag[0], flag[1], i == 0) != CLI_OK) rc = CLI_INVALID;
        if (fflush(stdout) != 0) rc = CLI_INVALID;
    }
    free(path);
    return rc == CLI_HELP_SHOWN ? CLI_OK : rc;
}
