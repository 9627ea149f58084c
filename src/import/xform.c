/* Double-precision transforms for the importer (see xform.h). */
#include "import/xform.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

void niffi_m4_identity(double m[16])
{
    for (int i = 0; i < 16; i++) m[i] = (i % 5 == 0) ? 1.0 : 0.0;
}

void niffi_m4_from_float(double out[16], const float m[16])
{
    for (int i = 0; i < 16; i++) out[i] = m[i];
    out[12] = out[13] = out[14] = 0.0; /* affine: the description's last row is not used */
    out[15] = 1.0;
}

void niffi_m4_mul(double out[16], const double a[16], const double b[16])
{
    double t[16];
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 4; c++) {
            double v = a[r * 4] * b[c] + a[r * 4 + 1] * b[4 + c] + a[r * 4 + 2] * b[8 + c];
            if (c == 3) v += a[r * 4 + 3];
            t[r * 4 + c] = v;
        }
    }
    t[12] = t[13] = t[14] = 0.0;
    t[15] = 1.0;
    memcpy(out, t, sizeof t);
}

int niffi_m4_inverse(double out[16], const double m[16])
{
    double c[9], inv[16];
    c[0] = m[5] * m[10] - m[6] * m[9];
    c[1] = m[6] * m[8] - m[4] * m[10];
    c[2] = m[4] * m[9] - m[5] * m[8];
    c[3] = m[2] * m[9] - m[1] * m[10];
    c[4] = m[0] * m[10] - m[2] * m[8];
    c[5] = m[1] * m[8] - m[0] * m[9];
    c[6] = m[1] * m[6] - m[2] * m[5];
    c[7] = m[2] * m[4] - m[0] * m[6];
    c[8] = m[0] * m[5] - m[1] * m[4];
    double det = m[0] * c[0] + m[1] * c[1] + m[2] * c[2];
    double bound = 1.0;
    for (int r = 0; r < 3; r++)
        bound *=
            sqrt(m[r * 4] * m[r * 4] + m[r * 4 + 1] * m[r * 4 + 1] + m[r * 4 + 2] * m[r * 4 + 2]);
    if (!(fabs(det) > 1e-12 * bound) || !isfinite(det)) return 0;
    /* inverse of the 3x3 part = transpose(cofactors) / det */
    for (int r = 0; r < 3; r++)
        for (int k = 0; k < 3; k++) inv[r * 4 + k] = c[k * 3 + r] / det;
    for (int r = 0; r < 3; r++)
        inv[r * 4 + 3] = -(inv[r * 4] * m[3] + inv[r * 4 + 1] * m[7] + inv[r * 4 + 2] * m[11]);
    inv[12] = inv[13] = inv[14] = 0.0;
    inv[15] = 1.0;
    if (!niffi_m4_finite(inv)) return 0;
    memcpy(out, inv, sizeof inv);
    return 1;
}

void niffi_m4_point(const double m[16], const double p[3], double out[3])
{
    double x = p[0], y = p[1], z = p[2];
    for (int r = 0; r < 3; r++)
        out[r] = m[r * 4] * x + m[r * 4 + 1] * y + m[r * 4 + 2] * z + m[r * 4 + 3];
}

void niffi_m4_dir(const double m[16], const double d[3], double out[3])
{
    double x = d[0], y = d[1], z = d[2];
    for (int r = 0; r < 3; r++) out[r] = m[r * 4] * x + m[r * 4 + 1] * y + m[r * 4 + 2] * z;
}

void niffi_m4_normal(const double m[16], const double n[3], double out[3])
{
    /* cofactor matrix = inverse-transpose · det; the scale goes with the
     * renormalisation, and the sign of det keeps the side for mirrors */
    double c[9], v[3], l;
    c[0] = m[5] * m[10] - m[6] * m[9];
    c[1] = m[6] * m[8] - m[4] * m[10];
    c[2] = m[4] * m[9] - m[5] * m[8];
    c[3] = m[2] * m[9] - m[1] * m[10];
    c[4] = m[0] * m[10] - m[2] * m[8];
    c[5] = m[1] * m[8] - m[0] * m[9];
    c[6] = m[1] * m[6] - m[2] * m[5];
    c[7] = m[2] * m[4] - m[0] * m[6];
    c[8] = m[0] * m[5] - m[1] * m[4];
    double det = m[0] * c[0] + m[1] * c[1] + m[2] * c[2];
    for (int r = 0; r < 3; r++) v[r] = c[r * 3] * n[0] + c[r * 3 + 1] * n[1] + c[r * 3 + 2] * n[2];
    if (det < 0)
        for (int r = 0; r < 3; r++) v[r] = -v[r];
    l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int r = 0; r < 3; r++) out[r] = l > 0.0 ? v[r] / l : 0.0;
}

double niffi_m4_diff(const double a[16], const double b[16])
{
    double d = 0.0;
    for (int i = 0; i < 12; i++) d = fmax(d, fabs(a[i] - b[i]));
    return d;
}

int niffi_m4_finite(const double m[16])
{
    for (int i = 0; i < 16; i++)
        if (!isfinite(m[i])) return 0;
    return 1;
}

int niffi_rot_order_axes(uint32_t order, int axis[3])
{
    axis[0] = axis[1] = axis[2] = -1;
    if (order >> 24 != 0) return 0;
    /* byte 2 (X), 1 (Y), 0 (Z) hold the rank 1..3 at which that axis applies */
    for (int k = 0; k < 3; k++) {
        uint32_t rank = (order >> (16 - 8 * k)) & 0xffu;
        if (rank < 1 || rank > 3 || axis[rank - 1] >= 0) return 0;
        axis[rank - 1] = k;
    }
    return 1;
}

static void rot_axis(double r[9], int axis, double a)
{
    double c = cos(a), s = sin(a);
    int i = (axis + 1) % 3, j = (axis + 2) % 3;
    for (int k = 0; k < 9; k++) r[k] = 0.0;
    r[axis * 3 + axis] = 1.0;
    r[i * 3 + i] = c;
    r[i * 3 + j] = -s;
    r[j * 3 + i] = s;
    r[j * 3 + j] = c;
}

static void mul3(double o[9], const double a[9], const double b[9])
{
    double t[9];
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            t[r * 3 + c] = a[r * 3] * b[c] + a[r * 3 + 1] * b[3 + c] + a[r * 3 + 2] * b[6 + c];
    memcpy(o, t, sizeof t);
}

void niffi_rot_from_euler(double r[9], const double e[3], uint32_t order)
{
    int axis[3];
    double step[9];
    if (!niffi_rot_order_axes(order, axis)) axis[0] = 0, axis[1] = 1, axis[2] = 2;
    for (int k = 0; k < 9; k++) r[k] = (k % 4 == 0) ? 1.0 : 0.0;
    for (int k = 0; k < 3; k++) { /* R = R_last · R_mid · R_first */
        rot_axis(step, axis[k], e[axis[k]]);
        mul3(r, step, r);
    }
}

/* +1 when the application order is a cyclic shift of X, Y, Z. */
static double parity(const int axis[3])
{
    return ((axis[1] - axis[0] + 3) % 3 == 1) ? 1.0 : -1.0;
}

double niffi_euler_lock(const double r[9], uint32_t order)
{
    int a[3];
    if (!niffi_rot_order_axes(order, a)) a[0] = 0, a[1] = 1, a[2] = 2;
    return fabs(r[a[2] * 3 + a[0]]);
}

static double wrap_near(double v, double near)
{
    return v + 2.0 * PI * floor((near - v) / (2.0 * PI) + 0.5);
}

void niffi_euler_from_rot(const double r[9], uint32_t order, const double near[3], double e[3])
{
    int a[3];
    if (!niffi_rot_order_axes(order, a)) a[0] = 0, a[1] = 1, a[2] = 2;
    int i = a[0], j = a[1], k = a[2];
    double s = parity(a), sb = -s * r[k * 3 + i], alpha, beta, gamma;
    if (sb > 1.0) sb = 1.0;
    if (sb < -1.0) sb = -1.0;
    beta = asin(sb);
    if (sqrt(1.0 - sb * sb) > 1e-9) {
        alpha = atan2(s * r[k * 3 + j], r[k * 3 + k]);
        gamma = atan2(s * r[j * 3 + i], r[i * 3 + i]);
    } else {
        /* gimbal lock: only alpha ± gamma is defined; keep gamma */
        double rk[9], m[9];
        gamma = near ? near[k] : 0.0;
        rot_axis(rk, k, -gamma);
        mul3(m, rk, r);
        alpha = atan2(-s * m[j * 3 + k], m[j * 3 + j]);
    }
    double c[2][3];
    c[0][i] = alpha, c[0][j] = beta, c[0][k] = gamma;
    c[1][i] = alpha + PI, c[1][j] = PI - beta, c[1][k] = gamma + PI;
    if (!near) {
        for (int x = 0; x < 3; x++) e[x] = c[0][x];
        return;
    }
    double best = -1.0;
    for (int n = 0; n < 2; n++) {
        double d = 0.0, v[3];
        for (int x = 0; x < 3; x++) {
            v[x] = wrap_near(c[n][x], near[x]);
            d += fabs(v[x] - near[x]);
        }
        if (best < 0.0 || d < best) {
            best = d;
            for (int x = 0; x < 3; x++) e[x] = v[x];
        }
    }
}

void niffi_m4_from_trs(double out[16], const niffi_trs *x)
{
    double r[9];
    niffi_rot_from_euler(r, x->e, x->order);
    for (int row = 0; row < 3; row++) {
        for (int c = 0; c < 3; c++) out[row * 4 + c] = r[row * 3 + c] * x->s[c];
        out[row * 4 + 3] = x->t[row];
    }
    out[12] = out[13] = out[14] = 0.0;
    out[15] = 1.0;
}

static double norm3(const double v[3])
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/* Columns of the 3x3 part, their lengths (X negative for a mirror) and the
 * orthonormalised rotation. */
static void split(const double m[16], double s[3], double r[9])
{
    double col[3][3], x[3], y[3], z[3], d;
    for (int c = 0; c < 3; c++) {
        for (int row = 0; row < 3; row++) col[c][row] = m[row * 4 + c];
        s[c] = norm3(col[c]);
    }
    double det = col[0][0] * (col[1][1] * col[2][2] - col[1][2] * col[2][1]) -
                 col[1][0] * (col[0][1] * col[2][2] - col[0][2] * col[2][1]) +
                 col[2][0] * (col[0][1] * col[1][2] - col[0][2] * col[1][1]);
    if (det < 0) s[0] = -s[0];
    for (int row = 0; row < 3; row++) x[row] = s[0] != 0.0 ? col[0][row] / s[0] : (row == 0);
    d = x[0] * col[1][0] + x[1] * col[1][1] + x[2] * col[1][2];
    for (int row = 0; row < 3; row++) y[row] = col[1][row] - d * x[row];
    d = norm3(y);
    if (d > 0.0) {
        for (int row = 0; row < 3; row++) y[row] /= d;
    } else { /* degenerate: any unit vector perpendicular to x */
        double t[3] = {fabs(x[0]) < 0.9 ? 1.0 : 0.0, fabs(x[0]) < 0.9 ? 0.0 : 1.0, 0.0};
        d = x[0] * t[0] + x[1] * t[1];
        for (int row = 0; row < 3; row++) y[row] = t[row] - d * x[row];
        d = norm3(y);
        for (int row = 0; row < 3; row++) y[row] /= d;
    }
    z[0] = x[1] * y[2] - x[2] * y[1];
    z[1] = x[2] * y[0] - x[0] * y[2];
    z[2] = x[0] * y[1] - x[1] * y[0];
    for (int row = 0; row < 3; row++) {
        r[row * 3] = x[row];
        r[row * 3 + 1] = y[row];
        r[row * 3 + 2] = z[row];
    }
}

void niffi_m4_rotation(const double m[16], double r[9])
{
    double s[3];
    split(m, s, r);
}

double niffi_m4_to_trs(const double m[16], const double near[3], niffi_trs *x)
{
    double r[9], back[16];
    split(m, x->s, r);
    for (int row = 0; row < 3; row++) x->t[row] = m[row * 4 + 3];
    niffi_euler_from_rot(r, x->order, near, x->e);
    niffi_m4_from_trs(back, x);
    return niffi_m4_diff(back, m);
}

void niffi_quat_to_rot(const double q[4], double r[9])
{
    double l = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    double w = q[0] / l, x = q[1] / l, y = q[2] / l, z = q[3] / l;
    r[0] = 1 - 2 * (y * y + z * z);
    r[1] = 2 * (x * y - w * z);
    r[2] = 2 * (x * z + w * y);
    r[3] = 2 * (x * y + w * z);
    r[4] = 1 - 2 * (x * x + z * z);
    r[5] = 2 * (y * z - w * x);
    r[6] = 2 * (x * z - w * y);
    r[7] = 2 * (y * z + w * x);
    r[8] = 1 - 2 * (x * x + y * y);
}

void niffi_rot_to_quat(const double r[9], double q[4])
{
    double t = r[0] + r[4] + r[8], s;
    if (t > 0.0) {
        s = sqrt(t + 1.0) * 2.0;
        q[0] = 0.25 * s;
        q[1] = (r[7] - r[5]) / s;
        q[2] = (r[2] - r[6]) / s;
        q[3] = (r[3] - r[1]) / s;
    } else if (r[0] > r[4] && r[0] > r[8]) {
        s = sqrt(1.0 + r[0] - r[4] - r[8]) * 2.0;
        q[0] = (r[7] - r[5]) / s;
        q[1] = 0.25 * s;
        q[2] = (r[1] + r[3]) / s;
        q[3] = (r[2] + r[6]) / s;
    } else if (r[4] > r[8]) {
        s = sqrt(1.0 + r[4] - r[0] - r[8]) * 2.0;
        q[0] = (r[2] - r[6]) / s;
        q[1] = (r[1] + r[3]) / s;
        q[2] = 0.25 * s;
        q[3] = (r[5] + r[7]) / s;
    } else {
        s = sqrt(1.0 + r[8] - r[0] - r[4]) * 2.0;
        q[0] = (r[3] - r[1]) / s;
        q[1] = (r[2] + r[6]) / s;
        q[2] = (r[5] + r[7]) / s;
        q[3] = 0.25 * s;
    }
}

void niffi_quat_slerp(const double a[4], const double b[4], double u, double out[4])
{
    double la = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + a[3] * a[3]);
    double lb = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3]);
    double p[4], q[4], d = 0.0, sp, sq;
    for (int k = 0; k < 4; k++) {
        p[k] = a[k] / la;
        q[k] = b[k] / lb;
        d += p[k] * q[k];
    }
    if (d < 0.0) { /* the shorter arc */
        d = -d;
        for (int k = 0; k < 4; k++) q[k] = -q[k];
    }
    if (d > 1.0 - 1e-12) {
        sp = 1.0 - u;
        sq = u;
    } else {
        double w = acos(d), s = sin(w);
        sp = sin((1.0 - u) * w) / s;
        sq = sin(u * w) / s;
    }
    double l = 0.0;
    for (int k = 0; k < 4; k++) {
        out[k] = sp * p[k] + sq * q[k];
        l += out[k] * out[k];
    }
    l = sqrt(l);
    for (int k = 0; k < 4; k++) out[k] /= l;
}

double niffi_rot_angle_between(const double a[9], const double b[9])
{
    /* trace(Aᵀ·B) = 1 + 2 cos θ */
    double t = 0.0;
    for (int k = 0; k < 9; k++) t += a[k] * b[k];
    double c = (t - 1.0) / 2.0;
    if (c > 1.0) c = 1.0;
    if (c < -1.0) c = -1.0;
    /* acos loses precision near 0: use the Frobenius distance there */
    if (c > 0.99) {
        double d = 0.0;
        for (int k = 0; k < 9; k++) d += (a[k] - b[k]) * (a[k] - b[k]);
        return 2.0 * asin(fmin(1.0, sqrt(d / 8.0)));
    }
    return acos(c);
}
