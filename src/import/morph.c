/* Which WeightedParts may become MorphParts, and their tables' poses
 * (docs/import.md, "MorphParts").
 *
 * niff pose (and the N64 runtime) picks a MorphPart's table entry by θ, the
 * unsigned angle between node0's and node1's world X axes (docs/eval.md).
 * The tables can hold the skin only when θ alone says where node1 is
 * relative to node0, so a blend of two nodes qualifies when:
 *  - one node is the other's parent (node0, whose space the tables are in);
 *  - in every pose the description gives the child (its rest transform and
 *    the animation's keys) only its rotation differs from the bind pose, and
 *    only about one axis;
 *  - that axis is perpendicular to both nodes' X axes (otherwise the X axes
 *    sweep a cone and θ does not follow the joint);
 *  - the joint bends to one side only (θ runs 0..180 on one side of the
 *    straight pose; a joint that bends both ways has two poses per θ). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "import/internal.h"
#include "util/vec3.h"

#define AXIS_EPS  1e-3 /* radians: axes this close are one; this far from 90° is perpendicular */
#define ANGLE_EPS 1e-4 /* radians: a smaller rotation has no axis */

/* Axis (unit) and angle (0..π) of a rotation. */
static double axis_angle(const double r[9], double axis[3])
{
    double q[4];
    niffi_rot_to_quat(r, q);
    if (q[0] < 0)
        for (int k = 0; k < 4; k++) q[k] = -q[k];
    double s = sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int k = 0; k < 3; k++) axis[k] = s > 0 ? q[k + 1] / s : 0.0;
    return 2.0 * atan2(s, q[0]);
}

static void rot_about(const double a[3], double angle, double r[9])
{
    double c = cos(angle), s = sin(angle), t = 1.0 - c;
    r[0] = t * a[0] * a[0] + c;
    r[1] = t * a[0] * a[1] - s * a[2];
    r[2] = t * a[0] * a[2] + s * a[1];
    r[3] = t * a[0] * a[1] + s * a[2];
    r[4] = t * a[1] * a[1] + c;
    r[5] = t * a[1] * a[2] - s * a[0];
    r[6] = t * a[0] * a[2] - s * a[1];
    r[7] = t * a[1] * a[2] + s * a[0];
    r[8] = t * a[2] * a[2] + c;
}

/* The child's rotations relative to its bind rotation, as a list the
 * caller walks: index 0 the rest transform, 1.. the animation's keys. */
typedef struct poses {
    const niffi_import *im;
    const niffi_import_node *child;
    const niff_import_channel *ch;
    double bind_rot[9];
} poses;

static uint32_t pose_num(const poses *p)
{
    return 1 + (p->ch ? p->ch->rotation_num : 0);
}

static void pose_delta(const poses *p, uint32_t i, double delta[9])
{
    double r[9];
    if (i == 0) {
        niffi_m4_rotation(p->child->rest_local, r);
    } else {
        const float *v = p->ch->rotation[i - 1].value;
        double q[4] = {v[0], v[1], v[2], v[3]};
        niffi_quat_to_rot(q, r);
    }
    /* delta = r · bind_rotᵀ */
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
            delta[a * 3 + b] = r[a * 3] * p->bind_rot[b * 3] +
                               r[a * 3 + 1] * p->bind_rot[b * 3 + 1] +
                               r[a * 3 + 2] * p->bind_rot[b * 3 + 2];
}

static const niff_import_channel *channel_of(const niffi_import *im, uint32_t node)
{
    const niff_import_animation *a = im->anim;
    if (!a || node >= im->scene->node_num) return NULL;
    for (uint32_t c = 0; c < a->channel_num; c++)
        if (a->channel[c].node == node) return &a->channel[c];
    return NULL;
}

/* Translation and scale of the child stay those of the bind pose. */
static int only_rotates(const niffi_import *im, const niffi_import_node *child,
                        const niff_import_channel *ch)
{
    niffi_trs bind, rest;
    bind.order = rest.order = NIFF_ANIM_ROT_ORDER_XYZ;
    niffi_m4_to_trs(child->bind_local, NULL, &bind);
    niffi_m4_to_trs(child->rest_local, NULL, &rest);
    double tol = 1e-5 * im->size;
    for (int c = 0; c < 3; c++)
        if (fabs(rest.t[c] - bind.t[c]) > tol || fabs(rest.s[c] - bind.s[c]) > 1e-5) return 0;
    for (uint32_t k = 0; ch && k < ch->position_num; k++)
        for (int c = 0; c < 3; c++)
            if (fabs(ch->position[k].value[c] - bind.t[c]) > tol) return 0;
    for (uint32_t k = 0; ch && k < ch->scale_num; k++)
        for (int c = 0; c < 3; c++)
            if (fabs(ch->scale[k].value[c] - bind.s[c]) > 1e-5) return 0;
    return 1;
}

int niffi_import_morph_hinge(const niffi_import *im, uint32_t a, uint32_t b, niffi_import_hinge *h,
                             char why[160])
{
    memset(h, 0, sizeof *h);
    if (im->node[b].parent == a)
        h->node0 = a, h->node1 = b;
    else if (im->node[a].parent == b)
        h->node0 = b, h->node1 = a;
    else
        return snprintf(why, 160, "the two nodes are not parent and child"), 0;
    const niffi_import_node *child = &im->node[h->node1];
    poses p = {im, child, channel_of(im, h->node1), {0}};
    memcpy(h->rel_bind, child->bind_local, sizeof h->rel_bind);
    niffi_m4_rotation(child->bind_local, p.bind_rot);
    if (!only_rotates(im, child, p.ch))
        return snprintf(why, 160, "the child also moves or scales"), 0;
    int have_axis = 0;
    for (uint32_t i = 0; i < pose_num(&p); i++) {
        double d[9], axis[3], c[3];
        pose_delta(&p, i, d);
        double angle = axis_angle(d, axis);
        if (angle < ANGLE_EPS) continue;
        if (!have_axis) {
            memcpy(h->axis, axis, sizeof axis);
            have_axis = 1;
            continue;
        }
        niffi_cross3(axis, h->axis, c);
        if (sqrt(niffi_dot3(c, c)) > AXIS_EPS)
            return snprintf(why, 160, "the joint turns about more than one axis"), 0;
    }
    if (!have_axis) return snprintf(why, 160, "the joint never turns away from its bind pose"), 0;
    double x0[3] = {1, 0, 0}, x1[3], len;
    for (int r = 0; r < 3; r++) x1[r] = h->rel_bind[r * 4];
    len = sqrt(niffi_dot3(x1, x1));
    for (int r = 0; r < 3; r++) x1[r] /= len;
    if (fabs(niffi_dot3(h->axis, x0)) > AXIS_EPS || fabs(niffi_dot3(h->axis, x1)) > AXIS_EPS)
        return snprintf(why, 160, "the joint's axis is not perpendicular to both X axes"), 0;
    double c[3];
    niffi_cross3(x0, x1, c);
    h->psi_bind = atan2(niffi_dot3(h->axis, c), niffi_dot3(x0, x1));
    int pos = 0, neg = 0;
    for (uint32_t i = 0; i < pose_num(&p); i++) {
        double d[9], axis[3];
        pose_delta(&p, i, d);
        double angle = axis_angle(d, axis);
        double phi = niffi_dot3(axis, h->axis) < 0 ? -angle : angle;
        double psi = remainder(h->psi_bind + phi, 2.0 * 3.14159265358979323846);
        if (psi > 1e-6) pos = 1;
        if (psi < -1e-6) neg = 1;
    }
    if (h->psi_bind > 1e-6) pos = 1;
    if (h->psi_bind < -1e-6) neg = 1;
    if (pos && neg) return snprintf(why, 160, "the joint bends to both sides of straight"), 0;
    h->side = neg ? -1.0 : 1.0;
    return 1;
}

void niffi_import_morph_rel(const niffi_import_hinge *h, double theta, double rel[16])
{
    double r[9];
    rot_about(h->axis, h->side * theta - h->psi_bind, r);
    for (int a = 0; a < 3; a++) {
        for (int b = 0; b < 3; b++)
            rel[a * 4 + b] = r[a * 3] * h->rel_bind[b] + r[a * 3 + 1] * h->rel_bind[4 + b] +
                             r[a * 3 + 2] * h->rel_bind[8 + b];
        rel[a * 4 + 3] = h->rel_bind[a * 4 + 3];
    }
    rel[12] = rel[13] = rel[14] = 0.0;
    rel[15] = 1.0;
}
