/* Two-bone IK as Nintendo's NVF runtime solves it (include/niff/eval.h;
 * docs/eval.md "IK" states the rules, recovered from the runtime's MIPS code
 * and reproducing it to 6e-5: "Where the rules come from"): the chain
 * ChainRoot -> Joint0 -> Joint1 -> Effector, the goal, the resolution plane
 * by Joint0's constraint (none, UpVector or PreferredAxis) turned by
 * resplane_axis, the knee, and the states of the two Joints and the
 * Effector. */
#include <math.h>
#include <string.h>

#include "niff/eval.h"

#include "eval/pose_internal.h"
#include "util/vec3.h"

#define EPS 1e-6

/* The solver's result, relative to Joint0's origin. */
typedef struct ik_out {
    double knee[3], end[3], x0[3], x1[3], z[3];
    int reached;
} ik_out;

/* e = goal − Joint0's origin; w the plane vector: the plane's Z is w made
 * perpendicular to e, its Y' = normalize(w × e). `dir` stands in for e's
 * direction when the goal is at the origin. Returns 0 when w × e (or w ×
 * dir) has no direction: the caller tries another w. */
static int two_bone(const double e[3], const double w[3], const double dir[3], double l0, double l1,
                    int flip, ik_out *o)
{
    double ee = niffi_dot3(e, e), len = sqrt(ee), u[3], wxe[3], y[3], t[3], a, h;
    if (ee > 1e-6)
        for (int k = 0; k < 3; k++) u[k] = e[k] / len;
    else
        memcpy(u, dir, sizeof u);
    niffi_cross3(w, u, wxe);
    if (!niffi_unit3(wxe, y, EPS)) return 0;
    niffi_cross3(u, wxe, t);
    if (!niffi_unit3(t, o->z, EPS)) return 0;
    if (ee > 1e-6) {
        double d = l0 * l0 - l1 * l1;
        double h2 = (2.0 * (l0 * l0 + l1 * l1) - ee - d * d / ee) / 4.0;
        if (h2 < 0.0) h2 = 0.0; /* out of reach (or too close): straight at the goal */
        a = (l0 * l0 - h2) / ee;
        a = sqrt(a > 0.0 ? a : 0.0) * len;
        h = sqrt(h2);
    } else {
        a = 0.0;
        h = l0;
    }
    if (flip) h = -h;
    for (int k = 0; k < 3; k++) o->knee[k] = a * u[k] + h * y[k];
    if (!niffi_unit3(o->knee, o->x0, EPS)) memcpy(o->x0, u, sizeof o->x0);
    for (int k = 0; k < 3; k++) t[k] = e[k] - o->knee[k];
    if (!niffi_unit3(t, o->x1, EPS)) memcpy(o->x1, o->x0, sizeof o->x1);
    for (int k = 0; k < 3; k++) o->end[k] = o->knee[k] + l1 * o->x1[k];
    for (int k = 0; k < 3; k++) t[k] = o->end[k] - e[k];
    o->reached = sqrt(niffi_dot3(t, t)) <= 1e-5 * (fabs(l0) + fabs(l1) + 1.0);
    return 1;
}

/* A direction perpendicular to u (unit). */
static void any_perpendicular(const double u[3], double out[3])
{
    double e[3] = {fabs(u[0]) < 0.9 ? 1.0 : 0.0, fabs(u[0]) < 0.9 ? 0.0 : 1.0, 0.0}, c[3];
    niffi_cross3(u, e, c);
    niffi_unit3(c, out, EPS);
}

int niff_ik_two_bone(const float e[3], const float w[3], float l0, float l1, int flip,
                     niff_ik_solution *out)
{
    double ed[3] = {e[0], e[1], e[2]}, wd[3] = {w[0], w[1], w[2]}, dir[3] = {1, 0, 0}, u[3];
    ik_out o;
    int ok;
    memset(out, 0, sizeof *out);
    if (niffi_unit3(ed, u, EPS)) memcpy(dir, u, sizeof dir);
    ok = two_bone(ed, wd, dir, l0, l1, flip, &o);
    if (!ok) {
        /* w along e: no plane; any plane through e will do */
        any_perpendicular(dir, wd);
        ok = two_bone(ed, wd, dir, l0, l1, flip, &o);
    }
    if (!ok) return 0;
    double y0[3], y1[3];
    niffi_cross3(o.z, o.x0, y0);
    niffi_cross3(o.z, o.x1, y1);
    for (int r = 0; r < 3; r++) {
        out->knee[r] = (float)o.knee[r];
        out->end[r] = (float)o.end[r];
        out->axes0[r][0] = (float)o.x0[r], out->axes0[r][1] = (float)y0[r];
        out->axes0[r][2] = (float)o.z[r];
        out->axes1[r][0] = (float)o.x1[r], out->axes1[r][1] = (float)y1[r];
        out->axes1[r][2] = (float)o.z[r];
    }
    out->reached = o.reached;
    return o.reached;
}

/* ---------------------------------------------------------- chain solve */

static const niff_joint *joint_of(const niff_pose *p, uint32_t node)
{
    uint32_t i;
    niffi_split_id(p->file, node, &i);
    return &p->file->joint_list.joint[i];
}

/* The declared length is the bone's world length: the joints' scales are
 * already in it (kirikobu's joint_length1 1.412 = 1.8 · 1.06 · 0.74) and go
 * into their frames only, never a second time into the bone. */
double niffi_bone_length(const niff_pose *p, uint32_t joint)
{
    return (double)joint_of(p, joint)->joint_length;
}

double niffi_joint_stretch(const niff_pose *p, const niffi_chain *c)
{
    const float *t = p->local[c->joint1].translate;
    double len = sqrt((double)t[0] * t[0] + (double)t[1] * t[1] + (double)t[2] * t[2]);
    double jl = joint_of(p, c->joint0)->joint_length;
    return len > EPS && jl > 0.0 ? jl / len : 1.0;
}

/* The plane vector w of the chain (docs/eval.md "IK"): C1 and C2 by the
 * rule, then w = axis.y·C1 + axis.z·(|C1|/|C2|)·C2. */
static void plane_vector(const niff_pose *p, const niffi_chain *c, const double e[3], double w[3])
{
    const struct niffi_pose *in = p->internal_;
    const niffi_xf *root = &in->xf[c->root];
    const niff_joint *j0 = joint_of(p, c->joint0);
    int constraints = !(p->flags & NIFF_POSE_NO_CONSTRAINTS);
    uint32_t up = constraints ? in->target[c->joint0][NIFFI_C_UPVECTOR] : NIFF_NONE;
    uint32_t pref = constraints ? in->target[c->joint0][NIFFI_C_PREFERRED_AXIS] : NIFF_NONE;
    double c1[3], c2[3], v[3], ay = j0->resplane_axis_y, az = j0->resplane_axis_z;
    if (c->has_up || up != NIFF_NONE) {
        /* UpVector: the plane through the root, the goal and the up point */
        for (int k = 0; k < 3; k++) v[k] = (c->has_up ? c->up[k] : in->xf[up].p[k]) - root->p[k];
        niffi_cross3(e, v, c2);
        niffi_cross3(c2, e, c1);
    } else {
        if (pref != NIFF_NONE) /* PreferredAxis: the normal towards the target */
            for (int k = 0; k < 3; k++) v[k] = in->xf[pref].p[k] - root->p[k];
        else /* none: the ChainRoot's Z axis */
            for (int k = 0; k < 3; k++) v[k] = root->r.m[k][2];
        niffi_cross3(v, e, c1);
        niffi_cross3(e, c1, c2);
    }
    if (ay == 0.0 && az == 0.0 && j0->resplane_axis_x == 0.0f) az = 1.0; /* unset: (0, 0, 1) */
    double l1 = sqrt(niffi_dot3(c1, c1)), l2 = sqrt(niffi_dot3(c2, c2));
    double f = l2 > 0.0 ? az * l1 / l2 : 0.0;
    for (int k = 0; k < 3; k++) w[k] = ay * c1[k] + f * c2[k];
}

void niffi_chain_solve(niff_pose *p, const niffi_chain *c)
{
    struct niffi_pose *in = p->internal_;
    const niffi_xf *root = &in->xf[c->root];
    niffi_xf *x0 = &in->xf[c->joint0], *x1 = &in->xf[c->joint1], *xe = &in->xf[c->effector];
    uint32_t goal_node = in->target[c->effector][NIFFI_C_POSITION];
    double goal[3], e[3], w[3], dir[3], l0, l1, y[3];
    const niff_local_transform *lj0 = &p->local[c->joint0], *lj1 = &p->local[c->joint1];
    ik_out o;
    if (c->has_goal)
        memcpy(goal, c->goal, sizeof goal);
    else if (goal_node != NIFF_NONE && !(p->flags & NIFF_POSE_NO_CONSTRAINTS))
        memcpy(goal, in->xf[goal_node].p, sizeof goal);
    else
        for (int k = 0; k < 3; k++) goal[k] = p->local[c->effector].translate[k];
    for (int k = 0; k < 3; k++) e[k] = goal[k] - root->p[k];
    for (int k = 0; k < 3; k++) dir[k] = root->r.m[k][0];
    if (!niffi_unit3(e, y, EPS)) memcpy(y, dir, sizeof y);
    l0 = niffi_bone_length(p, c->joint0);
    l1 = niffi_bone_length(p, c->joint1);
    plane_vector(p, c, e, w);
    /* a plane the rule leaves undefined: the ChainRoot's Z, X, Y in turn */
    int ok = two_bone(e, w, dir, l0, l1, c->flip, &o);
    for (int axis = 2; !ok && axis < 5; axis++) {
        for (int k = 0; k < 3; k++) w[k] = root->r.m[k][axis % 3];
        ok = two_bone(e, w, dir, l0, l1, c->flip, &o);
    }
    if (!ok) {
        any_perpendicular(y, w);
        if (!two_bone(e, w, dir, l0, l1, c->flip, &o)) return;
    }
    /* Joint0 at the root, X towards the knee; σ0 = js0 ⊙ stretch ⊙ σroot */
    memcpy(x0->p, root->p, sizeof x0->p);
    niffi_cross3(o.z, o.x0, y);
    for (int r = 0; r < 3; r++)
        x0->r.m[r][0] = o.x0[r], x0->r.m[r][1] = y[r], x0->r.m[r][2] = o.z[r];
    x0->a = x0->r;
    for (int k = 0; k < 3; k++)
        x0->s[k] = (double)lj0->unique_scale[k] * lj0->scale[k] * root->s[k];
    x0->s[0] *= niffi_joint_stretch(p, c);
    /* Joint1 at the knee, X along the second bone; σ1 = js1 ⊙ σ0 */
    for (int k = 0; k < 3; k++) x1->p[k] = root->p[k] + o.knee[k];
    niffi_cross3(o.z, o.x1, y);
    for (int r = 0; r < 3; r++)
        x1->r.m[r][0] = o.x1[r], x1->r.m[r][1] = y[r], x1->r.m[r][2] = o.z[r];
    x1->a = x1->r;
    for (int k = 0; k < 3; k++) x1->s[k] = (double)lj1->unique_scale[k] * lj1->scale[k] * x0->s[k];
    /* the Effector at the chain's end (not at an unreachable goal) */
    *xe = *x1;
    for (int k = 0; k < 3; k++) xe->p[k] = root->p[k] + o.end[k];
}
