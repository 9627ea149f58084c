/* 3x4 affine matrix math (see mat.h for the conventions). Not a hot path:
 * these run once per node per frame, so the numerically delicate parts
 * (inverse, normal matrix, angles, sin/cos) are done in double. */
#include "eval/mat.h"

#include <math.h>

void niffi_mat34_identity(niff_mat34 *out)
{
    int r, c;
    for (r = 0; r < 3; r++)
        for (c = 0; c < 4; c++) out->m[r][c] = (r == c) ? 1.0f : 0.0f;
}

void niffi_mat34_mul(niff_mat34 *out, const niff_mat34 *a, const niff_mat34 *b)
{
    niff_mat34 t; /* out may alias a or b */
    int r, c;
    for (r = 0; r < 3; r++) {
        for (c = 0; c < 4; c++) {
            float v = a->m[r][0] * b->m[0][c] + a->m[r][1] * b->m[1][c] + a->m[r][2] * b->m[2][c];
            if (c == 3) v += a->m[r][3];
            t.m[r][c] = v;
        }
    }
    *out = t;
}

void niffi_mat34_point(const niff_mat34 *m, const float p[3], float out[3])
{
    float x = p[0], y = p[1], z = p[2];
    int r;
    for (r = 0; r < 3; r++) out[r] = m->m[r][0] * x + m->m[r][1] * y + m->m[r][2] * z + m->m[r][3];
}

void niffi_mat34_dir(const niff_mat34 *m, const float d[3], float out[3])
{
    float x = d[0], y = d[1], z = d[2];
    int r;
    for (r = 0; r < 3; r++) out[r] = m->m[r][0] * x + m->m[r][1] * y + m->m[r][2] * z;
}

/* Cofactor matrix of the 3x3 part, in double, and its determinant.
 * cof[r][c] = (-1)^(r+c) · minor(r, c), so inverse = transpose(cof) / det and
 * the inverse-transpose = cof / det. */
static double cofactors(const niff_mat34 *m, double cof[3][3])
{
    double a[3][3];
    int r, c;
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++) a[r][c] = (double)m->m[r][c];
    cof[0][0] = a[1][1] * a[2][2] - a[1][2] * a[2][1];
    cof[0][1] = a[1][2] * a[2][0] - a[1][0] * a[2][2];
    cof[0][2] = a[1][0] * a[2][1] - a[1][1] * a[2][0];
    cof[1][0] = a[0][2] * a[2][1] - a[0][1] * a[2][2];
    cof[1][1] = a[0][0] * a[2][2] - a[0][2] * a[2][0];
    cof[1][2] = a[0][1] * a[2][0] - a[0][0] * a[2][1];
    cof[2][0] = a[0][1] * a[1][2] - a[0][2] * a[1][1];
    cof[2][1] = a[0][2] * a[1][0] - a[0][0] * a[1][2];
    cof[2][2] = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    return a[0][0] * cof[0][0] + a[0][1] * cof[0][1] + a[0][2] * cof[0][2];
}

/* Scale-free singularity test: |det| against the Hadamard bound
 * |row0|·|row1|·|row2|, which |det| reaches for orthogonal rows. */
static int is_singular(const niff_mat34 *m, double det)
{
    double bound = 1.0;
    int r;
    for (r = 0; r < 3; r++) {
        double x = m->m[r][0], y = m->m[r][1], z = m->m[r][2];
        bound *= sqrt(x * x + y * y + z * z);
    }
    return !(fabs(det) > 1e-6 * bound) || !isfinite(det);
}

int niffi_mat34_inverse(niff_mat34 *out, const niff_mat34 *m)
{
    double cof[3][3], inv[3][3], t[3];
    niff_mat34 res;
    double det = cofactors(m, cof);
    int r, c;
    if (is_singular(m, det)) return 0;
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++) inv[r][c] = cof[c][r] / det;
    /* inverse of [A | t] is [A^-1 | -A^-1 · t] */
    for (r = 0; r < 3; r++) t[r] = (double)m->m[r][3];
    for (r = 0; r < 3; r++) {
        double tr = -(inv[r][0] * t[0] + inv[r][1] * t[1] + inv[r][2] * t[2]);
        for (c = 0; c < 3; c++) res.m[r][c] = (float)inv[r][c];
        res.m[r][3] = (float)tr;
        for (c = 0; c < 4; c++)
            if (!isfinite(res.m[r][c])) return 0;
    }
    *out = res;
    return 1;
}

int niffi_mat34_normal(niff_mat34 *out, const niff_mat34 *m)
{
    double cof[3][3];
    double det = cofactors(m, cof);
    int ok = !is_singular(m, det);
    double scale = ok ? 1.0 / det : 1.0;
    niff_mat34 res;
    int r, c;
    for (r = 0; r < 3; r++) {
        for (c = 0; c < 3; c++) res.m[r][c] = (float)(cof[r][c] * scale);
        res.m[r][3] = 0.0f;
    }
    if (ok) {
        for (r = 0; r < 3; r++)
            for (c = 0; c < 3; c++)
                if (!isfinite(res.m[r][c])) ok = 0;
        if (!ok) /* 1/det overflowed: the cofactors still give the direction */
            for (r = 0; r < 3; r++)
                for (c = 0; c < 3; c++) res.m[r][c] = (float)cof[r][c];
    }
    *out = res;
    return ok;
}

/* Rotation about axis 0 (X), 1 (Y) or 2 (Z). */
static void rot_axis(niff_mat34 *out, int axis, float radians)
{
    float c = (float)cos((double)radians), s = (float)sin((double)radians);
    int i = (axis + 1) % 3, j = (axis + 2) % 3; /* the plane turned: i towards j */
    niffi_mat34_identity(out);
    out->m[i][i] = c;
    out->m[i][j] = -s;
    out->m[j][i] = s;
    out->m[j][j] = c;
}

void niffi_mat34_rot_x(niff_mat34 *out, float radians)
{
    rot_axis(out, 0, radians);
}
void niffi_mat34_rot_y(niff_mat34 *out, float radians)
{
    rot_axis(out, 1, radians);
}
void niffi_mat34_rot_z(niff_mat34 *out, float radians)
{
    rot_axis(out, 2, radians);
}

int niffi_mat34_from_trs(niff_mat34 *out, const float t[3], const float r_radians[3],
                         const float s[3], uint32_t rot_order)
{
    int axis[3] = {-1, -1, -1}, k, r, c;
    niff_mat34 rot, step;
    if (rot_order >> 24 != 0) return 0;
    /* The byte of axis a (bits 23..16 for X, 15..8 for Y, 7..0 for Z) is the
     * rank, 1..3, at which that axis is applied. This is the reading under
     * which all six ANIM_ROT_ORDER_* names match their codes (e.g. YZX =
     * 0x00030102: X third, Y first, Z second). */
    for (k = 0; k < 3; k++) {
        uint32_t rank = (rot_order >> (16 - 8 * k)) & 0xffu;
        if (rank < 1 || rank > 3 || axis[rank - 1] >= 0) return 0;
        axis[rank - 1] = k;
    }

    niffi_mat34_identity(&rot);
    for (k = 0; k < 3; k++) { /* R = R_last · R_mid · R_first */
        rot_axis(&step, axis[k], r_radians[axis[k]]);
        niffi_mat34_mul(&rot, &step, &rot);
    }
    /* T · R · S: scale the columns of R, then set the translation */
    for (r = 0; r < 3; r++) {
        for (c = 0; c < 3; c++) out->m[r][c] = rot.m[r][c] * s[c];
        out->m[r][3] = t[r];
    }
    return 1;
}

float niffi_vec3_angle_deg(const float a[3], const float b[3])
{
    double ax = a[0], ay = a[1], az = a[2], bx = b[0], by = b[1], bz = b[2];
    double la = sqrt(ax * ax + ay * ay + az * az), lb = sqrt(bx * bx + by * by + bz * bz);
    double d;
    if (!(la > 0.0) || !(lb > 0.0) || !isfinite(la) || !isfinite(lb)) return 0.0f;
    d = (ax * bx + ay * by + az * bz) / (la * lb);
    if (d > 1.0) d = 1.0;
    if (d < -1.0) d = -1.0;
    return (float)(acos(d) * (180.0 / 3.14159265358979323846));
}

void niffi_mat34_to_mat44(const niff_mat34 *m, float out[16])
{
    int r, c;
    for (r = 0; r < 3; r++)
        for (c = 0; c < 4; c++) out[r * 4 + c] = m->m[r][c];
    out[12] = 0.0f;
    out[13] = 0.0f;
    out[14] = 0.0f;
    out[15] = 1.0f;
}
