/* The triangle order of niff import --target n64 with meshoptimizer (Debian
 * libmeshoptimizer-dev, found by CMake; NIFF_HAVE_MESHOPT): its meshlets of
 * at most `cache` vertices are the N64's vertex loads, so their triangles,
 * meshlet after meshlet, are the order. Without it niff_n64_fit's built-in
 * greedy order is used (README.md, docs/n64.md). */
#include "n64.h"

#include <stdlib.h>
#include <string.h>

#ifdef NIFF_HAVE_MESHOPT
#include <meshoptimizer.h>

typedef struct key {
    uint32_t v[3]; /* the triangle's vertices, sorted */
    uint32_t tri;
} key;

static int cmp_key(const void *a, const void *b)
{
    const key *x = a, *y = b;
    for (int i = 0; i < 3; i++)
        if (x->v[i] != y->v[i]) return x->v[i] < y->v[i] ? -1 : 1;
    return x->tri < y->tri ? -1 : x->tri > y->tri;
}

static void sort3(uint32_t v[3])
{
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2 - i; j++)
            if (v[j] > v[j + 1]) {
                uint32_t t = v[j];
                v[j] = v[j + 1];
                v[j + 1] = t;
            }
}

static int meshopt_order(void *user, const uint32_t *tri, uint32_t tri_num, const float *position,
                         uint32_t vtx_num, uint32_t cache, uint32_t *order)
{
    (void)user;
    if (cache > 255) cache = 255; /* meshoptimizer's limit */
    const size_t max_tri = 512;
    size_t idx_num = 3 * (size_t)tri_num;
    size_t bound = meshopt_buildMeshletsBound(idx_num, cache, max_tri);
    struct meshopt_Meshlet *ml = malloc((bound ? bound : 1) * sizeof *ml);
    unsigned int *mv = malloc((bound ? bound : 1) * cache * sizeof *mv);
    unsigned char *mt = malloc((bound ? bound : 1) * max_tri * 3);
    key *keys = malloc((tri_num ? tri_num : 1) * sizeof *keys);
    unsigned char *taken = calloc(tri_num ? tri_num : 1, 1);
    int rc = -1;
    if (!ml || !mv || !mt || !keys || !taken) goto done;
    size_t n = meshopt_buildMeshlets(ml, mv, mt, tri, idx_num, position, vtx_num, 3 * sizeof(float),
                                     cache, max_tri, 0.0f);
    /* the meshlets name triangles by their vertices: find each one's index */
    for (uint32_t t = 0; t < tri_num; t++) {
        memcpy(keys[t].v, tri + 3 * (size_t)t, sizeof keys[t].v);
        sort3(keys[t].v);
        keys[t].tri = t;
    }
    qsort(keys, tri_num, sizeof *keys, cmp_key);
    uint32_t k = 0;
    for (size_t m = 0; m < n; m++)
        for (unsigned j = 0; j < ml[m].triangle_count; j++) {
            key want;
            for (int c = 0; c < 3; c++)
                want.v[c] =
                    mv[ml[m].vertex_offset + mt[ml[m].triangle_offset + 3 * j + (unsigned)c]];
            sort3(want.v);
            /* the first triangle with these vertices not yet taken */
            size_t lo = 0, hi = tri_num;
            while (lo < hi) {
                size_t mid = (lo + hi) / 2;
                want.tri = 0;
                if (cmp_key(&keys[mid], &want) < 0 && memcmp(keys[mid].v, want.v, 12) != 0)
                    lo = mid + 1;
                else
                    hi = mid;
            }
            while (lo < tri_num && memcmp(keys[lo].v, want.v, 12) == 0 && taken[keys[lo].tri]) lo++;
            if (lo >= tri_num || memcmp(keys[lo].v, want.v, 12) != 0) goto done;
            taken[keys[lo].tri] = 1;
            if (k < tri_num) order[k++] = keys[lo].tri;
        }
    /* meshoptimizer drops degenerate triangles: they go last */
    for (uint32_t t = 0; t < tri_num; t++)
        if (!taken[t] && k < tri_num) order[k++] = t;
    rc = k == tri_num ? 0 : -1;
done:
    free(ml);
    free(mv);
    free(mt);
    free(keys);
    free(taken);
    return rc;
}

niff_n64_order_fn cli_n64_meshopt_order(void)
{
    return meshopt_order;
}

#else

niff_n64_order_fn cli_n64_meshopt_order(void)
{
    return NULL;
}

#endif
