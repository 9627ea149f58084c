/* 3-vectors as plain arrays: the dot and cross products and normalising, in
 * float (the exporters, the cameras, the renderer) and in double (the
 * solvers of eval/ and import/). One home for what eight files wrote for
 * themselves; inline, so each caller computes what it computed before, to
 * the bit. The matrices are eval/mat.h's. */
#ifndef NIFFI_VEC3_H
#define NIFFI_VEC3_H

#include <math.h>

static inline float niffi_dot3f(const float a[3], const float b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* out = a × b; out may be a or b. */
static inline void niffi_cross3f(const float a[3], const float b[3], float out[3])
{
    float t0 = a[1] * b[2] - a[2] * b[1], t1 = a[2] * b[0] - a[0] * b[2];
    float t2 = a[0] * b[1] - a[1] * b[0];
    out[0] = t0;
    out[1] = t1;
    out[2] = t2;
}

static inline void niffi_sub3f(const float a[3], const float b[3], float out[3])
{
    for (int i = 0; i < 3; i++) out[i] = a[i] - b[i];
}

/* v / |v| in place; 0 (v untouched) when |v| is not above eps or not finite. */
static inline int niffi_unit3f(float v[3], float eps)
{
    float len = sqrtf(niffi_dot3f(v, v));
    if (!(len > eps) || !isfinite(len)) return 0;
    for (int i = 0; i < 3; i++) v[i] /= len;
    return 1;
}

static inline double niffi_dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* o = a × b; o may be a or b. */
static inline void niffi_cross3(const double a[3], const double b[3], double o[3])
{
    double t0 = a[1] * b[2] - a[2] * b[1], t1 = a[2] * b[0] - a[0] * b[2];
    double t2 = a[0] * b[1] - a[1] * b[0];
    o[0] = t0;
    o[1] = t1;
    o[2] = t2;
}

/* v / |v| into out; 0 (out untouched) when |v| is not above eps or not finite. */
static inline int niffi_unit3(const double v[3], double out[3], double eps)
{
    double l = sqrt(niffi_dot3(v, v));
    if (!(l > eps) || !isfinite(l)) return 0;
    for (int k = 0; k < 3; k++) out[k] = v[k] / l;
    return 1;
}

#endif
