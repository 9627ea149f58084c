/* The kernels of skin.h written once over a small vector vocabulary, and
 * made into one set of functions per x86 instruction-set level by the file
 * that includes this one (skin_sse2.c, skin_avx2.c, skin_avx512.c). That
 * file defines, before the #include:
 *
 *   SK(name)      the level's name for `name` (e.g. name##_avx2)
 *   SK_LEVEL      the NIFFI_SIMD_* value, SK_NAME its name string
 *   SK_TARGET     __attribute__((target(...))) of the level
 *   SK_W          floats per vector (4, 8, 16), dividing NIFFI_SKIN_CHUNK
 *   sk_v          the vector type, and these SK_TARGET static inline functions:
 *   sk_load(p) sk_store(p, v)   unaligned load / store of SK_W floats
 *   sk_set1(f)  sk_zero()       broadcast, zero
 *   sk_mul(a, b) sk_add(a, b)   a·b, a + b
 *   sk_fmadd(a, b, c)           a·b + c (fused where the level has FMA)
 *   sk_rsqrt0(s)                1/sqrt(s) within 1e-6 relative for s >= FLT_MIN, else 0
 *
 * Only included by those files, so it has no include guard. Vertices go
 * SK_W at a time through every chunk; per-node matrix entries are
 * broadcast from memory where they are used (AVX-512 folds them into the
 * multiply-adds), the single matrix of rigid and morph jobs is broadcast
 * once per call. */

#define SKC NIFFI_SKIN_CHUNK
/* The one-copy blend kernels of 1..4 nodes look their matrices up once
 * per call, not once per vertex: +15-17 % at k = 2 and 4 (docs/bench.md). */
#define SK_MAT_HOIST 4
#define SK_AI        __attribute__((always_inline)) static inline SK_TARGET

/* The kernel `name`: its body made for what the job reads and writes. */
#define SK_BY_ATTRS(name)                                    \
    static SK_TARGET void SK(name)(const niffi_skin_job *jb) \
    {                                                        \
        if (jb->attrs == (NIFFI_SKIN_POS | NIFFI_SKIN_NRM))  \
            SK(name##_body)(jb, 1, 1);                       \
        else if (jb->attrs == NIFFI_SKIN_POS)                \
            SK(name##_body)(jb, 1, 0);                       \
        else if (jb->attrs == NIFFI_SKIN_NRM)                \
            SK(name##_body)(jb, 0, 1);                       \
    }

/* The 12 entries of a 3x4 matrix broadcast: a[4r + c] = m[r][c]. */
SK_AI void SK(bcast)(const niff_mat34 *m, sk_v a[12])
{
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 4; c++) a[4 * r + c] = sk_set1(m->m[r][c]);
}

/* Row r of a broadcast matrix applied to a point / a direction. */
SK_AI sk_v SK(rowp)(const sk_v *a, int r, sk_v x, sk_v y, sk_v z)
{
    return sk_fmadd(a[4 * r], x,
                    sk_fmadd(a[4 * r + 1], y, sk_fmadd(a[4 * r + 2], z, a[4 * r + 3])));
}
SK_AI sk_v SK(rowd)(const sk_v *a, int r, sk_v x, sk_v y, sk_v z)
{
    return sk_fmadd(a[4 * r], x, sk_fmadd(a[4 * r + 1], y, sk_mul(a[4 * r + 2], z)));
}

/* The same with the entries read from a matrix in memory. */
SK_AI sk_v SK(mrowp)(const niff_mat34 *m, int r, sk_v x, sk_v y, sk_v z)
{
    return sk_fmadd(
        sk_set1(m->m[r][0]), x,
        sk_fmadd(sk_set1(m->m[r][1]), y, sk_fmadd(sk_set1(m->m[r][2]), z, sk_set1(m->m[r][3]))));
}
SK_AI sk_v SK(mrowd)(const niff_mat34 *m, int r, sk_v x, sk_v y, sk_v z)
{
    return sk_fmadd(sk_set1(m->m[r][0]), x,
                    sk_fmadd(sk_set1(m->m[r][1]), y, sk_mul(sk_set1(m->m[r][2]), z)));
}

/* Stores normalise(x, y, z) at o[0..2] + at. */
SK_AI void SK(store_unit)(float *const *o, size_t at, sk_v x, sk_v y, sk_v z)
{
    sk_v inv = sk_rsqrt0(sk_fmadd(x, x, sk_fmadd(y, y, sk_mul(z, z))));
    sk_store(o[0] + at, sk_mul(x, inv));
    sk_store(o[1] + at, sk_mul(y, inv));
    sk_store(o[2] + at, sk_mul(z, inv));
}

/* ------------------------------------------------------------ rigid, morph */

SK_AI void SK(rigid_body)(const niffi_skin_job *jb, const int pos, const int nrm)
{
    const uint32_t arrays = (pos ? 3u : 0u) + (nrm ? 3u : 0u);
    const size_t vo = pos ? 3 * SKC : 0;
    float *const *o = jb->out;
    sk_v a[12], b[12];
    SK(bcast)(&jb->mat[0].m, a);
    SK(bcast)(&jb->mat[0].n, b);
    for (uint32_t c = 0; c < jb->chunks; c++) {
        const float *d = jb->in + (size_t)c * arrays * SKC;
        for (uint32_t s = 0; s < SKC; s += SK_W) {
            size_t at = (size_t)c * SKC + s;
            if (pos) {
                sk_v x = sk_load(d + s), y = sk_load(d + SKC + s), z = sk_load(d + 2 * SKC + s);
                sk_store(o[0] + at, SK(rowp)(a, 0, x, y, z));
                sk_store(o[1] + at, SK(rowp)(a, 1, x, y, z));
                sk_store(o[2] + at, SK(rowp)(a, 2, x, y, z));
            }
            if (nrm) {
                const float *v = d + vo + s;
                sk_v x = sk_load(v), y = sk_load(v + SKC), z = sk_load(v + 2 * SKC);
                SK(store_unit)
                (o + 3, at, SK(rowd)(b, 0, x, y, z), SK(rowd)(b, 1, x, y, z),
                 SK(rowd)(b, 2, x, y, z));
            }
        }
    }
}

SK_BY_ATTRS(rigid)

SK_AI void SK(morph_body)(const niffi_skin_job *jb, const int pos, const int nrm)
{
    const uint32_t arrays = (pos ? 3u : 0u) + (nrm ? 3u : 0u);
    const size_t vo = pos ? 3 * SKC : 0;
    const sk_v f = sk_set1(jb->frac), g = sk_set1(1.0f - jb->frac);
    float *const *o = jb->out;
    sk_v a[12], b[12];
    SK(bcast)(&jb->mat[0].m, a);
    SK(bcast)(&jb->mat[0].n, b);
    for (uint32_t c = 0; c < jb->chunks; c++) {
        size_t off = (size_t)c * arrays * SKC;
        const float *da = jb->in + off, *db = jb->in_b + off;
        for (uint32_t s = 0; s < SKC; s += SK_W) {
            size_t at = (size_t)c * SKC + s;
            sk_v x, y, z;
            if (pos) {
                x = sk_fmadd(g, sk_load(da + s), sk_mul(f, sk_load(db + s)));
                y = sk_fmadd(g, sk_load(da + SKC + s), sk_mul(f, sk_load(db + SKC + s)));
                z = sk_fmadd(g, sk_load(da + 2 * SKC + s), sk_mul(f, sk_load(db + 2 * SKC + s)));
                sk_store(o[0] + at, SK(rowp)(a, 0, x, y, z));
                sk_store(o[1] + at, SK(rowp)(a, 1, x, y, z));
                sk_store(o[2] + at, SK(rowp)(a, 2, x, y, z));
            }
            if (nrm) {
                const float *va = da + vo + s, *vb = db + vo + s;
                x = sk_fmadd(g, sk_load(va), sk_mul(f, sk_load(vb)));
                y = sk_fmadd(g, sk_load(va + SKC), sk_mul(f, sk_load(vb + SKC)));
                z = sk_fmadd(g, sk_load(va + 2 * SKC), sk_mul(f, sk_load(vb + 2 * SKC)));
                SK(store_unit)
                (o + 3, at, SK(rowd)(b, 0, x, y, z), SK(rowd)(b, 1, x, y, z),
                 SK(rowd)(b, 2, x, y, z));
            }
        }
    }
}

SK_BY_ATTRS(morph)

/* ------------------------------------------------------------ weighted */

SK_AI void SK(blend_k)(const niffi_skin_job *jb, const int pos, const int nrm, const uint32_t kfix)
{
    const uint32_t k = kfix ? kfix : jb->node_num;
    const uint32_t geom = (pos ? 3u : 0u) + (nrm ? 3u : 0u), arrays = geom + k;
    const size_t vo = pos ? 3 * SKC : 0;
    float *const *o = jb->out;
    const niffi_skin_mat *mp[SK_MAT_HOIST];
    for (uint32_t j = 0; kfix && j < kfix; j++) mp[j] = &jb->mat[jb->slot[j]];
    for (uint32_t c = 0; c < jb->chunks; c++) {
        const float *d = jb->in + (size_t)c * arrays * SKC, *wd = d + (size_t)geom * SKC;
        for (uint32_t s = 0; s < SKC; s += SK_W) {
            size_t at = (size_t)c * SKC + s;
            sk_v x, y, z, nx, ny, nz, px, py, pz, qx, qy, qz;
            x = y = z = nx = ny = nz = px = py = pz = qx = qy = qz = sk_zero();
            if (pos) x = sk_load(d + s), y = sk_load(d + SKC + s), z = sk_load(d + 2 * SKC + s);
            if (nrm) {
                const float *v = d + vo + s;
                nx = sk_load(v), ny = sk_load(v + SKC), nz = sk_load(v + 2 * SKC);
            }
            for (uint32_t j = 0; j < k; j++) {
                const niffi_skin_mat *mj = kfix ? mp[j] : &jb->mat[jb->slot[j]];
                sk_v w = sk_load(wd + (size_t)j * SKC + s);
                if (pos) {
                    px = sk_fmadd(w, SK(mrowp)(&mj->m, 0, x, y, z), px);
                    py = sk_fmadd(w, SK(mrowp)(&mj->m, 1, x, y, z), py);
                    pz = sk_fmadd(w, SK(mrowp)(&mj->m, 2, x, y, z), pz);
                }
                if (nrm) {
                    qx = sk_fmadd(w, SK(mrowd)(&mj->n, 0, nx, ny, nz), qx);
                    qy = sk_fmadd(w, SK(mrowd)(&mj->n, 1, nx, ny, nz), qy);
                    qz = sk_fmadd(w, SK(mrowd)(&mj->n, 2, nx, ny, nz), qz);
                }
            }
            if (pos) {
                sk_store(o[0] + at, px);
                sk_store(o[1] + at, py);
                sk_store(o[2] + at, pz);
            }
            if (nrm) SK(store_unit)(o + 3, at, qx, qy, qz);
        }
    }
}

/* Positions and normals over 1 to 4 nodes get a body each (the node loop
 * unrolled); other cases share one. */
SK_AI void SK(blend_body)(const niffi_skin_job *jb, const int pos, const int nrm)
{
    if (pos && nrm) {
        switch (jb->node_num) {
        case 1: SK(blend_k)(jb, 1, 1, 1); return;
        case 2: SK(blend_k)(jb, 1, 1, 2); return;
        case 3: SK(blend_k)(jb, 1, 1, 3); return;
        case 4: SK(blend_k)(jb, 1, 1, 4); return;
        default: break;
        }
    }
    SK(blend_k)(jb, pos, nrm, 0);
}

SK_BY_ATTRS(blend)

SK_AI void SK(pernode_body)(const niffi_skin_job *jb, const int pos, const int nrm)
{
    const uint32_t rec = (pos ? 4u : 0u) + (nrm ? 3u : 0u), arrays = rec * jb->node_num;
    const size_t vo = pos ? 4 * SKC : 0;
    float *const *o = jb->out;
    for (uint32_t c = 0; c < jb->chunks; c++) {
        const float *d0 = jb->in + (size_t)c * arrays * SKC;
        for (uint32_t s = 0; s < SKC; s += SK_W) {
            size_t at = (size_t)c * SKC + s;
            const float *d = d0 + s;
            sk_v px, py, pz, qx, qy, qz;
            px = py = pz = qx = qy = qz = sk_zero();
            for (uint32_t j = 0; j < jb->node_num; j++, d += (size_t)rec * SKC) {
                const niffi_skin_mat *mj = &jb->mat[jb->slot[j]];
                if (pos) {
                    sk_v x = sk_load(d), y = sk_load(d + SKC), z = sk_load(d + 2 * SKC);
                    sk_v w = sk_load(d + 3 * SKC);
                    const niff_mat34 *m = &mj->m;
                    px = sk_add(px, sk_fmadd(sk_set1(m->m[0][3]), w, SK(mrowd)(m, 0, x, y, z)));
                    py = sk_add(py, sk_fmadd(sk_set1(m->m[1][3]), w, SK(mrowd)(m, 1, x, y, z)));
                    pz = sk_add(pz, sk_fmadd(sk_set1(m->m[2][3]), w, SK(mrowd)(m, 2, x, y, z)));
                }
                if (nrm) {
                    const float *v = d + vo;
                    sk_v x = sk_load(v), y = sk_load(v + SKC), z = sk_load(v + 2 * SKC);
                    qx = sk_add(qx, SK(mrowd)(&mj->n, 0, x, y, z));
                    qy = sk_add(qy, SK(mrowd)(&mj->n, 1, x, y, z));
                    qz = sk_add(qz, SK(mrowd)(&mj->n, 2, x, y, z));
                }
            }
            if (pos) {
                sk_store(o[0] + at, px);
                sk_store(o[1] + at, py);
                sk_store(o[2] + at, pz);
            }
            if (nrm) SK(store_unit)(o + 3, at, qx, qy, qz);
        }
    }
}

SK_BY_ATTRS(pernode)

const niffi_skin_kernels SK(niffi_skin) = {SK_LEVEL,  SK_NAME,   SK(rigid),
                                           SK(morph), SK(blend), SK(pernode)};

#undef SKC
#undef SK_MAT_HOIST
#undef SK_AI
#undef SK_BY_ATTRS
