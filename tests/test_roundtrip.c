/* Read -> write round trips: hand-written files with every structure, NIFF
 * 1.0 and 2.0, and the real SDK file; offsets reported by the visitor agree
 * with the bytes. */
#define _POSIX_C_SOURCE 200809L /* for test_util.h */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "format/diff.h"
#include "format/schema.h"
#include "format/write.h"
#include "niff/niff.h"
#include "niff/visit.h"
#include "sample_bytes.h"
#include "test.h"
#include "test_util.h"

#define REAL_FILE NIFF_SHARED_DIR "/real/env_animal.niff"

/* write(read(bytes)) must give the same bytes, and reading those again the
 * same model. */
static void check_roundtrip(const uint8_t *bytes, size_t size)
{
    niff_error err;
    niff_file *f = niff_read_memory(bytes, size, NULL, &err);
    CHECK(f != NULL);
    if (!f) {
        fprintf(stderr, "read: %s at 0x%x: %s\n", err.path, err.offset, err.message);
        return;
    }
    size_t need =
        niff_write_memory(f, &(niff_write_opts){.flags = NIFF_WRITE_NO_CHECK}, NULL, 0, &err);
    CHECK_EQ_U64(need, size);
    uint8_t *out = malloc(need ? need : 1);
    size_t got =
        niff_write_memory(f, &(niff_write_opts){.flags = NIFF_WRITE_NO_CHECK}, out, need, &err);
    CHECK_EQ_U64(got, size);
    if (got == size) {
        CHECK(memcmp(out, bytes, size) == 0);
        for (size_t i = 0; i < size; i += 4)
            if (memcmp(out + i, bytes + i, 4) != 0) {
                fprintf(stderr, "first difference at 0x%zx\n", i);
                break;
            }
    }
    niff_file *g = niff_read_memory(out, got, NULL, &err);
    CHECK(g != NULL);
    if (g) CHECK_EQ_INT(niffi_diff(f, g, NULL, NULL, NULL), 0);
    niff_free(g);
    niff_free(f);
    free(out);
}

/* Every value the visitor reports sits at its offset in the file. */
typedef struct offcheck {
    const uint8_t *bytes;
    size_t size;
    long values, bad;
} offcheck;

static int oc_value(void *user, const char *name, uint32_t index, niff_value_kind kind,
                    const void *value, uint32_t size, uint32_t offset)
{
    offcheck *c = user;
    (void)index;
    c->values++;
    const uint8_t *at = c->bytes + offset;
    int ok = 1;
    if (kind == NIFF_VALUE_U32 || kind == NIFF_VALUE_F32) {
        uint32_t v;
        memcpy(&v, value, 4);
        if (strstr(name, "_pad")) return 0; /* not a file word */
        ok = offset + 4 <= c->size &&
             ((uint32_t)at[0] << 24 | (uint32_t)at[1] << 16 | (uint32_t)at[2] << 8 | at[3]) == v;
    } else if (kind == NIFF_VALUE_STRING) {
        size_t n = strlen(value);
        ok = offset + n <= c->size && memcmp(at, value, n) == 0;
    } else if (size) {
        ok = offset + size <= c->size && memcmp(at, value, size) == 0;
    }
    if (!ok && c->bad++ < 5)
        fprintf(stderr, "visit: %s at 0x%x does not match the file\n", name, offset);
    return 0;
}

static void check_offsets(const uint8_t *bytes, size_t size)
{
    niff_error err;
    niff_file *f = niff_read_memory(bytes, size, NULL, &err);
    CHECK(f != NULL);
    if (!f) return;
    offcheck c = {bytes, size, 0, 0};
    niff_visitor v = {&c, NULL, NULL, NULL, NULL, oc_value};
    CHECK_EQ_INT(niff_visit(f, &v), 0);
    CHECK(c.values > 100);
    CHECK_EQ_INT(c.bad, 0);
    niff_free(f);
}

static void test_sample_niff2_roundtrip(void)
{
    size_t size;
    uint8_t *b = sample_file(1, &size);
    check_roundtrip(b, size);
    check_offsets(b, size);
    free(b);
}

static void test_sample_niff1_roundtrip(void)
{
    size_t size;
    uint8_t *b = sample_file(0, &size);
    check_roundtrip(b, size);
    check_offsets(b, size);
    free(b);
}

/* Exact values from the hand-written NIFF 2.0 file, one per structure kind. */
static void test_sample_niff2_values(void)
{
    size_t size;
    uint8_t *b = sample_file(1, &size);
    niff_error err;
    niff_file *f = niff_read_memory(b, size, NULL, &err);
    CHECK(f != NULL);
    if (!f) {
        free(b);
        return;
    }
    CHECK_EQ_U32(f->file_header.version, 0x02010200);
    CHECK_EQ_U32(f->file_header.file_size, size);
    CHECK_EQ_U32(f->file_header.nintendo_extension_block.size, 8);
    CHECK_EQ_U32(f->file_header.user_extension_block.size, 4);
    CHECK_EQ_U32(f->list_order_num, 28);
    CHECK_EQ_INT(f->list_order[7], NIFF_LIST_TRI); /* file order kept: Tri before Color */
    CHECK_EQ_INT(f->list_order[8], NIFF_LIST_COLOR);
    CHECK_EQ_U32(f->scene_list.scene_chain_root_link_num, 1);
    CHECK_EQ_U32(f->scene_list.external_obj_name_index[0], 2);
    CHECK_EQ_U32(f->env_list.env[0].fog_color, 0x11223344);
    CHECK_EQ_U32(f->env_list.env[0].user_extension_block.size, 8);
    CHECK_NEAR(f->cam_list.cam[0].cam_fovy, 41.0, 0);
    CHECK_EQ_U32(f->cam_list.cam[0].nintendo_extension_block.size, 4);
    CHECK_EQ_U32(f->light_list.light[0].dir_light[1].dir_light_tag, NIFF_TAG_DIR_LIGHT_POSITION);
    CHECK_NEAR(f->light_list.light[0].dir_light[1].dir_a2, 5.0, 0);
    const niff_obj *o = &f->obj_list.obj[0];
    CHECK_EQ_U32(o->obj_lod_num, 1);
    uint32_t lod_bits;
    memcpy(&lod_bits, &o->obj_lod_dist[0], 4);
    CHECK_EQ_U32(lod_bits, 0xffffffff); /* OBJ_LOD_DIST_MAX kept bit for bit */
    CHECK_EQ_U32(o->obj_child_link[0], 1);
    CHECK_NEAR(o->external_obj_lod_dist[0], 500.0, 0);
    CHECK_EQ_U32(o->nintendo_extension_block.size, 4);
    CHECK_EQ_U32(f->shape_list.shape[0].kind_of_node_for_geometry, NIFF_TAG_TRI_GROUP);
    CHECK_NEAR(f->vtx_list.vtx_group[0].vtx[1].x_coordinate, 1.0, 0);
    const niff_tri_group *g = &f->tri_list.tri_group[1];
    CHECK_EQ_U32(g->tri_anim_type, 0x200001);
    CHECK_EQ_U32(g->st.anim_key_num, 2);
    CHECK_EQ_U32(g->st.anim_key[1], 10);
    CHECK_EQ_U32(g->tri[0].vtx_index2, 2);
    CHECK_EQ_U32(f->tri_list.tri_group[0].tri[0].user_extension_block.size, 4);
    CHECK_NEAR(f->color_list.vtx_color_group[0].vtx_color[1].alpha_component, 1.0, 0);
    CHECK_NEAR(f->vector_list.tri_nv_group[0].tri_nv[1].z_vector, 0.75, 0);
    CHECK_NEAR(f->st_list.st_group[0].st[2].t_texture_coordinate, 2.5, 0);
    CHECK_EQ_U32(f->part_list.part[0].mat_index, 0x80000000);
    CHECK_EQ_U32(f->mat_list.mat[0].prim_color_anim_for_fog[0].key, 30);
    CHECK_EQ_U32(f->mat_list.mat[0].external_tex_num, 1);
    const niff_tex *t = &f->tex_list.tex[1];
    CHECK_EQ_U32(t->tex_data_area.tex_tile_offset_num, 2);
    CHECK_EQ_U32(t->tex_data_area.tex_tile_offset_y[1], 1);
    CHECK_EQ_U32(t->tex_data_area.tex_tile_img_key[2], 2);
    CHECK_EQ_U32(t->tlut_palette_number[2], 1);
    CHECK_EQ_U32(f->tex_list.tex[0].tex_data_area.tex_tile_width[0], 30);
    CHECK_EQ_U32(f->tex_img_list.tex_img[0].tex_img_data.size, 8);
    CHECK_EQ_U32(f->tex_img_list.tex_img[0].mipmap_max_level, 1);
    const niff_anim_group *ag = &f->anim_list.anim_group[0];
    CHECK_EQ_U32(ag->anim_num, 5);
    CHECK_EQ_U32(ag->anim[1].next_key, 10);
    CHECK_NEAR(ag->anim[1].translate_x, 10.0, 0);
    CHECK_EQ_U32(ag->anim[2].upper_obj_index, 1);
    CHECK_EQ_U32(ag->anim[4].anim_tag, NIFF_TAG_ANIM_CONST);
    const niff_anim_group *ch = &f->anim_list.anim_group[1];
    CHECK_EQ_U32(ch->use_animation_channel, 0xff);
    CHECK_EQ_U32(ch->position_constraint_node, 1);
    CHECK_NEAR(ch->classical_scale[0].differential_scale_z, 707.0, 0);
    CHECK_NEAR(ch->orientation_xy[0].differential_y_axis_z, 413.0, 0);
    CHECK_EQ_U32(f->coll_list.coll_group[0].size, 32);
    CHECK_EQ_U32(f->switch_list.switch_[0].case_dest_index[1], 1);
    CHECK_STR(f->name_list.name[2].name, "abcd");
    CHECK_EQ_U32(f->name_list.name[2].name_pad, 0);
    CHECK_EQ_U32(f->name_list.name[3].name_pad, 4);
    CHECK_EQ_U32(f->name_list.name[1].name_pad, 1);
    CHECK_EQ_U32(f->ci_img_list.ci_img[0].pixel_index_array[0], 0x00010203);
    CHECK_EQ_U32(f->color_palette_list.color_palette[0].color_array_num, 8);
    const niff_envelope *e = &f->envelope_list.envelope[0];
    CHECK_EQ_U32(e->nintendo_extension_block.size, 4);
    CHECK_EQ_U32(e->full_weighted_part[0].user_extension_block.size, 4);
    CHECK_EQ_U32(e->weighted_part[0].kind_of_affected_node[1], NIFF_TAG_JOINT_LIST);
    CHECK_EQ_U32(e->weighted_part[0].external_affected_obj_num, 1);
    CHECK_EQ_U32(e->morph_part[0].table_num, 9);
    CHECK_EQ_U32(e->envelope_tri[1].envelope_vtx[2].kind_of_envelope_part, NIFF_TAG_MORPH_PART);
    CHECK_EQ_U32(e->envelope_tri[1].weight_index_tri, 1);
    CHECK_EQ_U32(f->cluster_list.cluster_shape[0].cluster_tri[0].cluster_vtx[2].vtx_index, 2);
    CHECK_NEAR(f->weight_list.weight_group[0].weight[2], 25.0, 0);
    CHECK_NEAR(f->joint_list.joint[0].joint_length, 2.5, 0);
    CHECK_EQ_U32(f->effector_list.effector[0].user_extension_block.size, 4);
    CHECK_STR(f->external_name_list.external_name[0].external_name, "other.nif");
    niff_free(f);
    free(b);
}

/* NIFF 1.0: the NEBs are raw bytes; no NIFF 2.0 field is decoded. */
static void test_sample_niff1_values(void)
{
    size_t size;
    uint8_t *b = sample_file(0, &size);
    niff_error err;
    niff_file *f = niff_read_memory(b, size, NULL, &err);
    CHECK(f != NULL);
    if (f) {
        CHECK_EQ_U32(f->list_order_num, 19);
        CHECK_EQ_U32(f->obj_list.obj[0].nintendo_extension_block.size, 8);
        CHECK_EQ_U32(f->obj_list.obj[0].nintendo_extension_block.data[0], 0x12);
        CHECK_EQ_U32(f->obj_list.obj[0].obj_chain_root_link_num, 0);
        CHECK_EQ_U32(f->file_header.nintendo_extension_block.size, 8);
        CHECK_EQ_U32(f->file_header.envelope_list_num_byte, 0);
    }
    niff_free(f);
    free(b);
}

/* A *_header_size that disagrees with the layout is kept on rewrite (so
 * unusual real files stay byte-identical) and computed in canonical mode. */
static void test_header_size_kept(void)
{
    size_t size;
    uint8_t *b = sample_file(1, &size);
    niff_error err;
    niff_file *f = niff_read_memory(b, size, NULL, &err);
    uint32_t at = f->vtx_list.vtx_group[0].offset + 8; /* vtx_group_header_size */
    CHECK_EQ_U32(sb_get(&(sb){b, size, size}, at), 24);
    niff_free(f);
    sb_patch(&(sb){b, size, size}, at, 28);
    check_roundtrip(b, size);
    f = niff_read_memory(b, size, NULL, &err);
    CHECK(f != NULL);
    if (f) {
        CHECK_EQ_U32(f->vtx_list.vtx_group[0].vtx_group_header_size, 28);
        uint8_t *out;
        size_t n;
        CHECK_EQ_INT(
            niffi_write_buffer(f, NIFFI_WRITE_CANONICAL_HEADER_SIZES, NULL, &out, &n, &err), 0);
        CHECK_EQ_U32(sb_get(&(sb){out, n, n}, at), 24);
        free(out);
    }
    niff_free(f);
    free(b);
}

/* The writer computes sizes from the data: grow an array in a read model. */
static void test_write_recomputes_sizes(void)
{
    size_t size;
    uint8_t *b = sample_file(1, &size);
    niff_error err;
    niff_file *f = niff_read_memory(b, size, NULL, &err);
    niff_weight_group *wg = &f->weight_list.weight_group[0];
    float w4[4] = {100, 50, 25, 12.5f};
    wg->weight = w4;
    wg->weight_num = 4;
    size_t n =
        niff_write_memory(f, &(niff_write_opts){.flags = NIFF_WRITE_NO_CHECK}, NULL, 0, &err);
    CHECK_EQ_U64(n, size + 4);
    uint8_t *out = malloc(n);
    niff_write_memory(f, &(niff_write_opts){.flags = NIFF_WRITE_NO_CHECK}, out, n, &err);
    niff_file *g = niff_read_memory(out, n, NULL, &err);
    CHECK(g != NULL);
    if (g) {
        CHECK_EQ_U32(g->weight_list.weight_group[0].weight_num, 4);
        CHECK_NEAR(g->weight_list.weight_group[0].weight[3], 12.5, 0);
        CHECK_EQ_U32(g->weight_list.weight_group[0].weight_group_size, 28 + 16);
        CHECK_EQ_U32(g->weight_list.weight_list_size, f->weight_list.weight_list_size + 4);
        CHECK_EQ_U32(g->file_header.weight_list_num_byte, f->file_header.weight_list_num_byte + 4);
        CHECK_EQ_U32(g->file_header.file_size, size + 4);
    }
    niff_free(g);
    niff_free(f);
    free(out);
    free(b);
}

static void test_real_file_roundtrip(void)
{
    size_t size;
    uint8_t *b = read_file(REAL_FILE, &size);
    if (!b) SKIP_SHARED("../shared/real/env_animal.niff is absent");
    CHECK_EQ_U64(size, 68056);
    check_roundtrip(b, size);
    check_offsets(b, size);
    niff_error err;
    niff_file *f = niff_read_memory(b, size, NULL, &err);
    CHECK(f != NULL);
    if (f) {
        CHECK_EQ_U32(f->file_header.version, 0x02010200);
        CHECK_EQ_U32(f->list_order_num, 28);
        const niff_envelope *e = &f->envelope_list.envelope[0];
        CHECK_EQ_U32(f->envelope_list.envelope_num, 1);
        CHECK_EQ_U32(e->full_weighted_part_num, 4);
        CHECK_EQ_U32(e->weighted_part_num, 1);
        CHECK_EQ_U32(e->morph_part_num, 0);
        CHECK_EQ_U32(e->envelope_tri_num, 176);
        CHECK_EQ_U32(e->weighted_part[0].affected_node_num, 4);
        CHECK_EQ_U32(e->weighted_part[0].kind_of_affected_node[1], NIFF_TAG_JOINT_LIST);
        uint32_t off = 0;
        CHECK(niffi_field_offset(f, &niffi_t_weighted_part, &e->weighted_part[0],
                                 offsetof(niff_weighted_part, weight_group_index), 0, &off));
        CHECK_EQ_U32(off, 0xb684);
        CHECK(niffi_field_offset(f, &niffi_t_envelope_tri, &e->envelope_tri[0],
                                 offsetof(niff_envelope_tri, envelope_vtx), 2, &off));
        CHECK_EQ_U32(off, e->envelope_tri[0].offset + 32 + 2 * 28);
        CHECK_EQ_U32(f->obj_list.obj_num, 9);
        CHECK_STR(f->name_list.name[0].name, "env_animal3");
        CHECK_STR(f->name_list.name[f->obj_list.obj[0].obj_name_index].name, "NIFF_Scene_Root");
    }
    niff_free(f);
    free(b);
}

int main(void)
{
    RUN(test_sample_niff2_roundtrip);
    RUN(test_sample_niff1_roundtrip);
    RUN(test_sample_niff2_values);
    RUN(test_sample_niff1_values);
    RUN(test_header_size_kept);
    RUN(test_write_recomputes_sizes);
    RUN(test_real_file_roundtrip);
    return test_summary();
}
