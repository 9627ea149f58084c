/* make_seeds OUTDIR...: writes the hand-built seed files of the fuzz corpus
 * into each OUTDIR. They come from tests/sample_bytes.h (every structure of
 * NIFF 1.0 and 2.0, written word by word from the layout, independently of
 * src/) plus two minimal files shaped like real ones. The examples
 * (the .niff files of examples/) are copied beside them; see fuzz/README.md.
 *
 *   cc -Iinclude -o /tmp/make_seeds fuzz/make_seeds.c
 *   /tmp/make_seeds fuzz/corpus/fuzz_read fuzz/corpus/fuzz_roundtrip ...
 *
 * The output is deterministic. tests/test_damage.c includes this file (with
 * MAKE_SEEDS_NO_MAIN) and damages every seed, so it is compiled and its
 * files are read on every test run. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../tests/sample_bytes.h"

/* The tags of the generic lists in file order (spec §2.1), with their
 * FileHeader count index; ColorList and VectorList have two counts. */
static const struct {
    uint32_t tag;
    int h, two_counts, niff2;
} seed_lists[] = {
    {0x00100000, H_ENV, 0, 0},           {0x000e0000, H_CAM, 0, 0},
    {0x000f0000, H_LIGHT, 0, 0},         {0x00020000, H_OBJ, 0, 0},
    {0x00030000, H_SHAPE, 0, 0},         {0x00040000, H_VTX, 0, 0},
    {0x00080000, H_TRI, 0, 0},           {0x00050000, H_COLOR, 1, 0},
    {0x00060000, H_VECTOR, 1, 0},        {0x00070000, H_ST, 0, 0},
    {0x00090000, H_PART, 0, 0},          {0x000a0000, H_MAT, 0, 0},
    {0x000b0000, H_TEX, 0, 0},           {0x00120000, H_TEX_IMG, 0, 0},
    {0x000c0000, H_ANIM, 0, 0},          {0x000d0000, H_COLL, 0, 0},
    {0x00130000, H_SWITCH, 0, 0},        {0x00110000, H_NAME, 0, 0},
    {0x00200000, H_CI_IMG, 0, 1},        {0x00210000, H_COLOR_PALETTE, 0, 1},
    {0x00220000, H_ENVELOPE, 0, 1},      {0x00280000, H_CLUSTER, 0, 1},
    {0x00230000, H_WEIGHT, 0, 1},        {0x00240000, H_CHAIN_ROOT, 0, 1},
    {0x00250000, H_JOINT, 0, 1},         {0x00260000, H_EFFECTOR, 0, 1},
    {0x00270000, H_EXTERNAL_NAME, 0, 1},
};

/* A file with every list its version needs, all empty, and the extension
 * block sizes of real files (FileHeader NEB 0 or 36, Scene NEB 0 or 20).
 * `creator3` leaves out ClusterList and ExternalNameList, as a real
 * creator-3 NIFF 2.0 file does (R3). */
static uint8_t *empty_file(uint32_t version, int creator3, size_t *size)
{
    int niff2 = (version & 0xffff) == 0x0200;
    sb s = {0};
    SB_W(&s, version, 0, 0, niff2 ? 136 : 100);
    size_t counts = s.n;
    for (int i = 0; i < 19; i++) sb_w(&s, 0);
    SB_W(&s, niff2 ? 36 : 0, 0);
    if (niff2)
        for (int i = 0; i < 9; i++) sb_w(&s, 0);

    size_t ls = s.n;
    SB_W(&s, 0x00010000, 44);
    size_t hole = sb_hole(&s);
    SB_W(&s, 0x8, 0, 0, 0, 0, 0, niff2 ? 20 : 0, 0);
    if (niff2) SB_W(&s, 0, 0, 0, 0, 0);
    sb_fill_size(&s, hole, ls);
    sb_set_count(&s, counts, H_SCENE, ls);

    for (size_t i = 0; i < sizeof seed_lists / sizeof seed_lists[0]; i++) {
        if (seed_lists[i].niff2 && !niff2) continue;
        if (creator3 && (seed_lists[i].h == H_CLUSTER || seed_lists[i].h == H_EXTERNAL_NAME))
            continue;
        ls = s.n;
        if (seed_lists[i].two_counts) {
            SB_W(&s, seed_lists[i].tag, 28, 28, 0, 0, 0, 0);
        } else {
            sb_list l = sb_list_begin(&s, seed_lists[i].tag, 0);
            sb_list_end(&s, &l);
        }
        sb_set_count(&s, counts, seed_lists[i].h, ls);
    }
    sb_patch(&s, 4, (uint32_t)s.n);
    *size = s.n;
    return s.b;
}

#ifndef MAKE_SEEDS_NO_MAIN
static int write_seed(const char *dir, const char *name, const uint8_t *b, size_t n)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *fp = fopen(path, "wb");
    if (!fp || fwrite(b, 1, n, fp) != n || fclose(fp) != 0) {
        fprintf(stderr, "make_seeds: cannot write %s\n", path);
        return 1;
    }
    return 0;
}
#endif

typedef struct seed {
    const char *name;
    uint8_t *b;
    size_t n;
} seed;

#define SEED_NUM 4

static void make_seeds(seed s[SEED_NUM])
{
    s[0].name = "hand_sample_niff1.niff";
    s[0].b = sample_file(0, &s[0].n);
    s[1].name = "hand_sample_niff2.niff";
    s[1].b = sample_file(1, &s[1].n);
    s[2].name = "hand_empty_niff1.niff";
    s[2].b = empty_file(0x05000100, 0, &s[2].n);
    s[3].name = "hand_empty_niff2_creator3.niff";
    s[3].b = empty_file(0x03000200, 1, &s[3].n);
}

static void free_seeds(seed s[SEED_NUM])
{
    for (int i = 0; i < SEED_NUM; i++) free(s[i].b);
}

#ifndef MAKE_SEEDS_NO_MAIN
int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: %s OUTDIR...\n", argv[0]);
        return 2;
    }
    seed s[SEED_NUM];
    make_seeds(s);
    int failed = 0;
    for (int d = 1; d < argc; d++)
        for (int i = 0; i < SEED_NUM; i++) failed |= write_seed(argv[d], s[i].name, s[i].b, s[i].n);
    free_seeds(s);
    return failed;
}
#endif
