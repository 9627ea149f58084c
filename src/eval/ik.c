/* Two-bone IK (include/niff/eval.h, docs/eval.md "IK"): the NIFF 2.0 chain
 * ChainRoot -> Joint0 -> Joint1 -> Effector leaves the Joint rotations to
 * the runtime. This is the analytic solution in one plane, in double.
 *
 * With d = |target|, u = target / d and n the plane normal made
 * perpendicular to u, the law of cosines gives the angle alpha at Joint0
 * between the first bone and u, and the angle beta at Joint1 between the two
 * bones. Joint0's X axis is u turned by -bend·alpha about n (so that the
 * second bone, turned by bend·(pi - beta) about the same axis, ends on the
 * target); its Z axis is n. */
#include <math.h>

#include "niff/eval.h"

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double a[3], const double b[3], double o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

static int normalise(double v[3])
{
    double l = sqrt(dot3(v, v));
    if (!(l > 1e-12) || !isfinite(l)) return 0;
    for (int k = 0; k < 3; k++) v[k] /= l;
    return 1;
}

static double clamp1(double c)
{
    return c > 1.0 ? 1.0 : c < -1.0 ? -1.0 : c;
}

int niff_ik_two_bone(const float target[3], const float axis[3], float l0, float l1, int bend,
                     float rot0[3][3], float *angle1)
{
    double u[3] = {target[0], target[1], target[2]}, n[3] = {axis[0], axis[1], axis[2]};
    double a = l0, b = l1, d = sqrt(dot3(u, u)), s = bend < 0 ? -1.0 : 1.0;
    double x[3], y[3], w[3], alpha, beta, ca, sa, reach;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) rot0[r][c] = r == c ? 1.0f : 0.0f;
    *angle1 = 0.0f;
    if (!(a > 0.0) || !(b > 0.0) || !normalise(u)) return 0;

    /* the plane normal, perpendicular to the target direction */
    double nu = dot3(n, u);
    for (int k = 0; k < 3; k++) n[k] -= nu * u[k];
    if (!normalise(n)) {
        /* target along the axis: any normal perpendicular to it */
        double e[3] = {fabs(u[0]) < 0.9 ? 1.0 : 0.0, fabs(u[0]) < 0.9 ? 0.0 : 1.0, 0.0};
        cross3(u, e, n);
        normalise(n);
    }

    alpha = acos(clamp1((a * a + d * d - b * b) / (2.0 * a * d)));
    beta = acos(clamp1((a * a + b * b - d * d) / (2.0 * a * b)));

    /* x = u turned by -s·alpha about n (n ⊥ u): u cos + (n × u) sin */
    cross3(n, u, w);
    ca = cos(-s * alpha);
    sa = sin(-s * alpha);
    for (int k = 0; k < 3; k++) x[k] = u[k] * ca + w[k] * sa;
    cross3(n, x, y);
    for (int r = 0; r < 3; r++) {
        rot0[r][0] = (float)x[r];
        rot0[r][1] = (float)y[r];
        rot0[r][2] = (float)n[r];
    }
    *angle1 = (float)(s * (3.14159265358979323846 - beta));

    /* reached when d lies within [|a - b|, a + b] (to float precision) */
    reach = 1e-5 * (a + b);
    return d <= a + b + reach && d >= fabs(a - b) - reach;
}
