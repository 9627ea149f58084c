/* Other written rules (06xx): name characters (§3.16), obj_child_num <= 32
 * and shape_type flags (§3.5, §3.6), Mat tex_num <= 2 (§3.11), a Joint links
 * either the next Joint or the Effector (§4.8), and AnimGroup constraint
 * nodes present exactly for the constraint bits that are set (§3.14). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check/check_internal.h"
#include "util/alloc.h"

static void name_chars(niffi_check *c, const niffi_type *t, const void *elem, size_t member,
                       const char *s, const char *path)
{
    size_t i = s ? niffi_name_bad_char(s) : NIFFI_NAME_OK;
    if (i == NIFFI_NAME_OK) return;
    uint32_t off = 0;
    niffi_field_offset(c->f, t, elem, member, 0, &off);
    niffi_check_add(c, NIFF_E_NAME_CHARS, 1, off + (uint32_t)i, path,
                    "byte 0x%02x at position %zu; names are ASCII 0x21-0x7e", (unsigned char)s[i],
                    i);
}

static void names(niffi_check *c)
{
    if (!niffi_check_wants(c, NIFF_E_NAME_CHARS)) return;
    const niff_file *f = c->f;
    char path[NIFF_PATH_MAX];
    for (uint32_t i = 0; i < f->name_list.name_num; i++) {
        const niff_name *n = &f->name_list.name[i];
        snprintf(path, sizeof path, "NameList.name[%u].node_name", i);
        name_chars(c, &niffi_t_name, n, offsetof(niff_name, name), n->name, path);
    }
    for (uint32_t i = 0; i < f->external_name_list.external_name_num; i++) {
        const niff_external_name *n = &f->external_name_list.external_name[i];
        snprintf(path, sizeof path, "ExternalNameList.external_name[%u].external_node_name", i);
        name_chars(c, &niffi_t_external_name, n, offsetof(niff_external_name, external_name),
                   n->external_name, path);
    }
}

static void objs_shapes_mats(niffi_check *c)
{
    const niff_file *f = c->f;
    niffi_at at;
    for (uint32_t i = 0; i < f->obj_list.obj_num; i++) {
        const niff_obj *o = &f->obj_list.obj[i];
        if (o->obj_child_num <= NIFF_OBJ_CHILD_MAX) continue;
        niffi_at_set(&at, &niffi_t_obj, o, NULL, "ObjList.obj", i);
        niffi_check_field(c, NIFF_E_OBJ_CHILD_NUM, &at, NIFFI_F(niff_obj, obj_child_num), NIFF_NONE,
                          "%u; an Obj has at most 32 children", o->obj_child_num);
    }
    for (uint32_t i = 0; i < f->shape_list.shape_num; i++) {
        const niff_shape *s = &f->shape_list.shape[i];
        if ((s->shape_type & 0x3u) != 0x3u) continue;
        niffi_at_set(&at, &niffi_t_shape, s, NULL, "ShapeList.shape", i);
        niffi_check_field(c, NIFF_E_SHAPE_TYPE, &at, NIFFI_F(niff_shape, shape_type), NIFF_NONE,
                          "0x%x sets SHAPE_TYPE_AA (0x1) and SHAPE_TYPE_RA (0x2), which exclude "
                          "each other",
                          s->shape_type);
    }
    for (uint32_t i = 0; i < f->mat_list.mat_num; i++) {
        const niff_mat *m = &f->mat_list.mat[i];
        if (m->tex_num <= NIFF_MAT_TEX_MAX) continue;
        niffi_at_set(&at, &niffi_t_mat, m, NULL, "MatList.mat", i);
        niffi_check_field(c, NIFF_E_MAT_TEX_NUM, &at, NIFFI_F(niff_mat, tex_num), NIFF_NONE,
                          "%u; a Mat has 0, 1 or 2 textures", m->tex_num);
    }
}

static void joints(niffi_check *c)
{
    const niff_file *f = c->f;
    for (uint32_t i = 0; i < f->joint_list.joint_num; i++) {
        const niff_joint *j = &f->joint_list.joint[i];
        int next = j->joint_index != NIFF_NONE, eff = j->effector_index != NIFF_NONE;
        if (next != eff) continue;
        niffi_at at;
        niffi_at_set(&at, &niffi_t_joint, j, NULL, "JointList.joint", i);
        if (next)
            niffi_check_field(c, NIFF_E_JOINT_LINK, &at, NIFFI_F(niff_joint, joint_index),
                              NIFF_NONE,
                              "%u, and effector_index is %u: a Joint links the next Joint or the "
                              "Effector, not both",
                              j->joint_index, j->effector_index);
        else
            niffi_check_field(c, NIFF_E_JOINT_LINK, &at, NIFFI_F(niff_joint, joint_index),
                              NIFF_NONE,
                              "0xffffffff, and effector_index too: the chain ends without an "
                              "Effector");
    }
}

static void anim_constraints(niffi_check *c)
{
    if (!niffi_check_wants(c, NIFF_E_ANIM_CONSTRAINT)) return;
    const niff_file *f = c->f;
#define CB(cn, bit)                                                               \
    {                                                                             \
#cn, bit, NIFFI_F(niff_anim_group, kind_of_##cn##_constraint_node),       \
            offsetof(niff_anim_group, external_##cn##_constraint_file_name_index) \
    }
    static const struct {
        const char *name;
        uint32_t bit;
        size_t kind_member;
        const char *kind_field;
        size_t ext_member;
    } cs[7] = {CB(orientation, NIFF2_ANIM_CHANNEL_ORIENTATION_CONSTRAINT),
               CB(direction, NIFF2_ANIM_CHANNEL_DIRECTION_CONSTRAINT),
               CB(upvector, NIFF2_ANIM_CHANNEL_UPVECTOR_CONSTRAINT),
               CB(preferred_axis, NIFF2_ANIM_CHANNEL_PREFERRED_AXIS_CONSTRAINT),
               CB(position, NIFF2_ANIM_CHANNEL_POSITION_CONSTRAINT),
               CB(unique_scale, NIFF2_ANIM_CHANNEL_UNIQUE_SCALE_CONSTRAINT),
               CB(classical_scale, NIFF2_ANIM_CHANNEL_CLASSICAL_SCALE_CONSTRAINT)};
#undef CB
    for (uint32_t i = 0; i < f->anim_list.anim_group_num; i++) {
        const niff_anim_group *g = &f->anim_list.anim_group[i];
        niffi_at at;
        niffi_at_set(&at, &niffi_t_anim_group, g, NULL, "AnimList.anim_group", i);
        for (int k = 0; k < 7; k++) {
            uint32_t kind = *(const uint32_t *)((const uint8_t *)g + cs[k].kind_member);
            uint32_t ext = *(const uint32_t *)((const uint8_t *)g + cs[k].ext_member);
            int node = kind != NIFF_NONE || ext != NIFF_NONE;
            int bit = (g->use_animation_channel & cs[k].bit) != 0;
            if (node == bit) continue;
            niffi_check_field(c, NIFF_E_ANIM_CONSTRAINT, &at, cs[k].kind_member, cs[k].kind_field,
                              NIFF_NONE,
                              bit ? "no %s constraint node, but use_animation_channel 0x%x sets "
                                    "its bit 0x%x"
                                  : "a %s constraint node, but use_animation_channel 0x%x lacks "
                                    "its bit 0x%x",
                              cs[k].name, g->use_animation_channel, cs[k].bit);
        }
    }
}

/* One key of an AnimGroup: a KEY Anim (src 0) or a key of a NIFF 2.0
 * channel (src: 1 + the index of its key list in the schema's fields). */
typedef struct key_frame {
    uint32_t frame, src, index;
} key_frame;

static int by_frame(const void *a, const void *b)
{
    const key_frame *x = a, *y = b;
    if (x->frame != y->frame) return x->frame < y->frame ? -1 : 1;
    if (x->src != y->src) return x->src < y->src ? -1 : 1;
    return x->index < y->index ? -1 : x->index > y->index ? 1 : 0;
}

/* The member of a channel key record's frame word ("key"), or NIFFI_NO_MEMBER. */
static uint16_t record_key_member(const niffi_type *t)
{
    for (const niffi_field *fd = t->fields; fd->kind != NIFFI_END; fd++)
        if (strcmp(fd->name, "key") == 0) return fd->member;
    return NIFFI_NO_MEMBER;
}

/* The group's keys (KEY Anims, then each channel key list), into k when
 * it is not NULL; returns how many and sets *last to the latest frame. */
static size_t group_keys(const niff_anim_group *g, key_frame *k, uint32_t *last)
{
    const niffi_field *fields = niffi_t_anim_group.fields;
    size_t n = 0;
    *last = 0;
    for (uint32_t a = 0; a < g->anim_num; a++) {
        if (g->anim[a].anim_tag != NIFF_TAG_ANIM_KEY) continue;
        if (k) k[n] = (key_frame){g->anim[a].key, 0, a};
        if (g->anim[a].key > *last) *last = g->anim[a].key;
        n++;
    }
    for (const niffi_field *fd = fields; fd->kind != NIFFI_END; fd++) {
        if (fd->kind != NIFFI_RECS) continue;
        const uint8_t *arr = *(const uint8_t *const *)niffi_member(g, fd->member);
        uint16_t km = record_key_member(fd->type);
        uint32_t cnt = niffi_field_count(fd, g);
        for (uint32_t j = 0; arr && km != NIFFI_NO_MEMBER && j < cnt; j++) {
            uint32_t frame = niffi_get_u32(arr + (size_t)j * fd->type->struct_size, km);
            if (k) k[n] = (key_frame){frame, (uint32_t)(fd - fields) + 1, j};
            if (frame > *last) *last = frame;
            n++;
        }
    }
    return n;
}

/* W0607: a key far beyond the AnimGroup's other keys (one frame set to
 * 0x7fffffff made a 68 KB file a 300 MB glTF, every frame sampled). The
 * group's keys are its KEY Anims and the keys of its NIFF 2.0 channel key
 * lists (the schema's RECS fields), all in frame order. */
static void key_frames(niffi_check *c)
{
    if (!niffi_check_wants(c, NIFF_E_KEY_FRAME_FAR)) return;
    const niff_file *f = c->f;
    const niffi_field *fields = niffi_t_anim_group.fields;
    for (uint32_t i = 0; i < f->anim_list.anim_group_num; i++) {
        const niff_anim_group *g = &f->anim_list.anim_group[i];
        /* keys no later than the limit cannot be far from anything (every
         * gap counts from frame 0 at least): one pass, no sort, for nearly
         * every file (a mocap clip has ~465,000 keys) */
        uint32_t last;
        size_t total = group_keys(g, NULL, &last);
        if (last <= NIFF_CHECK_FAR_KEY_FRAMES) continue;
        key_frame *k = niffi_malloc(c->alloc, total * sizeof *k);
        if (!k) {
            c->oom = 1;
            return;
        }
        size_t n = group_keys(g, k, &last);
        qsort(k, n, sizeof *k, by_frame);
        for (size_t j = 0; j < n; j++) {
            uint32_t prev = j ? k[j - 1].frame : 0;
            if (k[j].frame - prev <= NIFF_CHECK_FAR_KEY_FRAMES) continue;
            niffi_at group, at;
            niffi_at_set(&group, &niffi_t_anim_group, g, NULL, "AnimList.anim_group", i);
            size_t member = offsetof(niff_anim, key);
            if (k[j].src == 0) {
                niffi_at_set(&at, &niffi_t_anim_key, &g->anim[k[j].index], &group, "anim",
                             k[j].index);
            } else {
                const niffi_field *fd = &fields[k[j].src - 1];
                uint32_t base = 0;
                niffi_field_offset(f, &niffi_t_anim_group, g, fd->member, k[j].index, &base);
                niffi_at_set_record(&at, base, &group, fd->name, k[j].index);
                member = record_key_member(fd->type);
            }
            niffi_check_field(c, NIFF_E_KEY_FRAME_FAR, &at, member, "key", NIFF_NONE,
                              "frame %u is %u frames after %s %u (at 30 frames a second %.3g "
                              "hours more); every frame up to it is played and sampled",
                              k[j].frame, k[j].frame - prev,
                              j ? "the group's key before it, frame" : "frame", prev,
                              (double)(k[j].frame - prev) / 30.0 / 3600.0);
        }
        niffi_free(c->alloc, k);
    }
}

/* W0607 for the KEY areas of TriGroups too: the export samples every frame
 * up to the last shape key as well. Keys in frame order; the first counts
 * from frame 0. */
static void tri_key_frames(niffi_check *c)
{
    if (!niffi_check_wants(c, NIFF_E_KEY_FRAME_FAR)) return;
    const niff_file *f = c->f;
    for (uint32_t i = 0; i < f->tri_list.tri_group_num; i++) {
        const niff_tri_group *g = &f->tri_list.tri_group[i];
        for (const niffi_field *fd = niffi_t_tri_group.fields; fd->kind != NIFFI_END; fd++) {
            if (fd->kind != NIFFI_REFAREA || niffi_ref_area_form(g, fd->arg) != NIFFI_AREA_KEY)
                continue;
            const niff_tri_ref_area *a = niffi_member(g, fd->member);
            uint32_t prev = 0;
            for (uint32_t k = 0; a->anim_key && k < a->anim_key_num; k++) {
                uint32_t frame = a->anim_key[k];
                if (frame > prev && frame - prev > NIFF_CHECK_FAR_KEY_FRAMES) {
                    char path[96];
                    uint32_t base = 0;
                    int has = niffi_field_offset(f, &niffi_t_tri_group, g, fd->member, 0, &base);
                    snprintf(path, sizeof path, "TriList.tri_group[%u].%s_anim_key[%u]", i,
                             fd->name, k);
                    niffi_check_add(c, NIFF_E_KEY_FRAME_FAR, has, base + 4 + 4 * k, path,
                                    "frame %u is %u frames after %s %u (at 30 frames a second "
                                    "%.3g hours more); every frame up to it is played and "
                                    "sampled",
                                    frame, frame - prev,
                                    k ? "the area's key before it, frame" : "frame", prev,
                                    (double)(frame - prev) / 30.0 / 3600.0);
                }
                if (frame > prev) prev = frame;
            }
        }
    }
}

void niffi_check_semantics(niffi_check *c)
{
    key_frames(c);
    tri_key_frames(c);
    names(c);
    objs_shapes_mats(c);
    if (!c->niff2) return;
    joints(c);
    anim_constraints(c);
}
