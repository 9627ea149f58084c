/* Least-squares point-set fits (src/eval/fit.h): affine by the normal
 * equations of the centred points, rigid by Horn's closed form (the rotation
 * is the unit quaternion of the largest eigenvalue of a symmetric 4x4 matrix
 * built from the cross-covariance), and the Cholesky solver both the affine
 * fit and the bind-pose recovery use. */
#include <math.h>
#include <string.h>

#include "eval/fit.h"

static void identity34(niffi_aff *out)
{
    double(*m)[4] = out->m;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 4; c++) m[r][c] = r == c ? 1.0 : 0.0;
}

/* Weighted centroids of src and dst; returns the total weight. */
static double centroids(size_t n, const double *src, const double *dst, const double *w,
                        double cs[3], double cd[3])
{
    double sum = 0.0;
    for (int k = 0; k < 3; k++) cs[k] = cd[k] = 0.0;
    for (size_t i = 0; i < n; i++) {
        double wi = w ? w[i] : 1.0;
        sum += wi;
        for (int k = 0; k < 3; k++) {
            cs[k] += wi * src[3 * i + k];
            cd[k] += wi * dst[3 * i + k];
        }
    }
    if (sum > 0.0)
        for (int k = 0; k < 3; k++) cs[k] /= sum, cd[k] /= sum;
    return sum;
}

int niffi_solve_spd(double *a, double *b, size_t n, size_t nrhs)
{
    double biggest = 0.0;
    for (size_t i = 0; i < n; i++)
        if (a[i * n + i] > biggest) biggest = a[i * n + i];
    if (!(biggest > 0.0) || !isfinite(biggest)) return n == 0;
    /* a = L·Lᵀ, L in the lower triangle */
    for (size_t j = 0; j < n; j++) {
        double d = a[j * n + j];
        for (size_t k = 0; k < j; k++) d -= a[j * n + k] * a[j * n + k];
        if (!(d > 1e-12 * biggest)) return 0;
        d = sqrt(d);
        a[j * n + j] = d;
        for (size_t i = j + 1; i < n; i++) {
            double s = a[i * n + j];
            for (size_t k = 0; k < j; k++) s -= a[i * n + k] * a[j * n + k];
            a[i * n + j] = s / d;
        }
    }
    for (size_t c = 0; c < nrhs; c++) {
        /* L·y = b, then Lᵀ·x = y */
        for (size_t i = 0; i < n; i++) {
            double s = b[i * nrhs + c];
            for (size_t k = 0; k < i; k++) s -= a[i * n + k] * b[k * nrhs + c];
            b[i * nrhs + c] = s / a[i * n + i];
        }
        for (size_t i = n; i-- > 0;) {
            double s = b[i * nrhs + c];
            for (size_t k = i + 1; k < n; k++) s -= a[k * n + i] * b[k * nrhs + c];
            b[i * nrhs + c] = s / a[i * n + i];
        }
    }
    return 1;
}

int niffi_fit_affine(size_t n, const double *src, const double *dst, const double *w,
                     niffi_aff *out)
{
    double cs[3], cd[3], a[9] = {0}, b[9] = {0}, (*m)[4] = out->m;
    identity34(out);
    if (n < 4 || !(centroids(n, src, dst, w, cs, cd) > 0.0)) return 0;
    /* a = Σ w (s−cs)(s−cs)ᵀ, b = Σ w (s−cs)(d−cd)ᵀ; then a·X = b, M = Xᵀ */
    for (size_t i = 0; i < n; i++) {
        double wi = w ? w[i] : 1.0, s[3], d[3];
        for (int k = 0; k < 3; k++) s[k] = src[3 * i + k] - cs[k], d[k] = dst[3 * i + k] - cd[k];
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++) {
                a[r * 3 + c] += wi * s[r] * s[c];
                b[r * 3 + c] += wi * s[r] * d[c];
            }
    }
    if (!niffi_solve_spd(a, b, 3, 3)) return 0;
    for (int r = 0; r < 3; r++) {
        double t = cd[r];
        for (int c = 0; c < 3; c++) {
            m[r][c] = b[c * 3 + r];
            t -= m[r][c] * cs[c];
        }
        m[r][3] = t;
    }
    return 1;
}

void niffi_eigen_sym4(const double *s, double val[4], double *v)
{
    double a[4][4], vec[4][4];
    memcpy(a, s, sizeof a);
    for (int r = 0; r < 4; r++)
        for (int c = 0; c < 4; c++) vec[r][c] = r == c ? 1.0 : 0.0;
    for (int sweep = 0; sweep < 64; sweep++) {
        double off = 0.0;
        for (int p = 0; p < 4; p++)
            for (int q = p + 1; q < 4; q++) off += a[p][q] * a[p][q];
        if (!(off > 1e-300)) break;
        for (int p = 0; p < 4; p++)
            for (int q = p + 1; q < 4; q++) {
                if (a[p][q] == 0.0) continue;
                /* the rotation in the (p, q) plane that zeroes a[p][q] */
                double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                double t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
                double c = 1.0 / sqrt(t * t + 1.0), sn = t * c;
                for (int k = 0; k < 4; k++) {
                    double akp = a[k][p], akq = a[k][q];
                    a[k][p] = c * akp - sn * akq;
                    a[k][q] = sn * akp + c * akq;
                }
                for (int k = 0; k < 4; k++) {
                    double apk = a[p][k], aqk = a[q][k];
                    a[p][k] = c * apk - sn * aqk;
                    a[q][k] = sn * apk + c * aqk;
                }
                for (int k = 0; k < 4; k++) {
                    double vkp = vec[k][p], vkq = vec[k][q];
                    vec[k][p] = c * vkp - sn * vkq;
                    vec[k][q] = sn * vkp + c * vkq;
                }
            }
    }
    for (int k = 0; k < 4; k++) val[k] = a[k][k];
    /* sort descending, columns along */
    for (int i = 0; i < 4; i++)
        for (int j = i + 1; j < 4; j++)
            if (val[j] > val[i]) {
                double t = val[i];
                val[i] = val[j], val[j] = t;
                for (int k = 0; k < 4; k++) {
                    t = vec[k][i];
                    vec[k][i] = vec[k][j], vec[k][j] = t;
                }
            }
    memcpy(v, vec, sizeof vec);
}

int niffi_fit_rigid(size_t n, const double *src, const double *dst, const double *w, niffi_aff *out)
{
    double cs[3], cd[3], s[3][3] = {{0}}, nm[4][4], val[4], vec[4][4], (*m)[4] = out->m;
    identity34(out);
    if (n == 0 || !(centroids(n, src, dst, w, cs, cd) > 0.0)) return 0;
    for (size_t i = 0; i < n; i++) {
        double wi = w ? w[i] : 1.0;
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++)
                s[r][c] += wi * (src[3 * i + r] - cs[r]) * (dst[3 * i + c] - cd[c]);
    }
    /* Horn (1987): the quaternion maximising Σ w d·(R s) */
    nm[0][0] = s[0][0] + s[1][1] + s[2][2];
    nm[1][1] = s[0][0] - s[1][1] - s[2][2];
    nm[2][2] = -s[0][0] + s[1][1] - s[2][2];
    nm[3][3] = -s[0][0] - s[1][1] + s[2][2];
    nm[0][1] = nm[1][0] = s[1][2] - s[2][1];
    nm[0][2] = nm[2][0] = s[2][0] - s[0][2];
    nm[0][3] = nm[3][0] = s[0][1] - s[1][0];
    nm[1][2] = nm[2][1] = s[0][1] + s[1][0];
    nm[1][3] = nm[3][1] = s[2][0] + s[0][2];
    nm[2][3] = nm[3][2] = s[1][2] + s[2][1];
    niffi_eigen_sym4(&nm[0][0], val, &vec[0][0]);
    double q0 = vec[0][0], qx = vec[1][0], qy = vec[2][0], qz = vec[3][0];
    double l = sqrt(q0 * q0 + qx * qx + qy * qy + qz * qz);
    if (!(l > 0.0)) q0 = 1.0, qx = qy = qz = 0.0, l = 1.0;
    q0 /= l, qx /= l, qy /= l, qz /= l;
    m[0][0] = q0 * q0 + qx * qx - qy * qy - qz * qz;
    m[0][1] = 2.0 * (qx * qy - q0 * qz);
    m[0][2] = 2.0 * (qx * qz + q0 * qy);
    m[1][0] = 2.0 * (qx * qy + q0 * qz);
    m[1][1] = q0 * q0 - qx * qx + qy * qy - qz * qz;
    m[1][2] = 2.0 * (qy * qz - q0 * qx);
    m[2][0] = 2.0 * (qx * qz - q0 * qy);
    m[2][1] = 2.0 * (qy * qz + q0 * qx);
    m[2][2] = q0 * q0 - qx * qx - qy * qy + qz * qz;
    for (int r = 0; r < 3; r++)
        m[r][3] = cd[r] - (m[r][0] * cs[0] + m[r][1] * cs[1] + m[r][2] * cs[2]);
    return 1;
}

void niffi_aff_mul(niffi_aff *out, const niffi_aff *a, const niffi_aff *b)
{
    niffi_aff t;
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 4; c++)
            t.m[r][c] = a->m[r][0] * b->m[0][c] + a->m[r][1] * b->m[1][c] + a->m[r][2] * b->m[2][c];
        t.m[r][3] += a->m[r][3];
    }
    *out = t;
}

void niffi_aff_point(const niffi_aff *m, const double p[3], double out[3])
{
    double t[3];
    for (int r = 0; r < 3; r++)
        t[r] = m->m[r][0] * p[0] + m->m[r][1] * p[1] + m->m[r][2] * p[2] + m->m[r][3];
    memcpy(out, t, sizeof t);
}
