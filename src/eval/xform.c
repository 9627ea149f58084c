/* The N64 runtime's transform state and the steps that change it
 * (docs/eval.md "Transform state", "Constraints", "Billboards": the rules of
 * Nintendo's NVF runtime, recovered from its MIPS code, for column vectors).
 *
 * A node starts from its parent's state (r, a, p, s) and applies its own
 * steps: Translate (p += a·(s ⊙ t)), its rotations (r = r·R, a = a·R),
 * classical scale (a = a·diag(c)) and unique scale (s = u ⊙ s); then its
 * constraints. Its geometry matrix is a·diag(s) with translation p, so a
 * unique scale is handed down per local axis (no shear) while a classical
 * one shears rotated children, as a matrix product does. */
#include <math.h>
#include <string.h>

#include "niff/eval.h"

#include "eval/pose_internal.h"
#include "rules/rules.h"
#include "util/bytes.h"
#include "util/vec3.h"

#define EPS 1e-6 /* the runtime's: shorter vectors have no direction */

static void column(const niffi_m3 *m, int c, double out[3])
{
    for (int r = 0; r < 3; r++) out[r] = m->m[r][c];
}

static void set_columns(niffi_m3 *m, const double x[3], const double y[3], const double z[3])
{
    for (int r = 0; r < 3; r++) m->m[r][0] = x[r], m->m[r][1] = y[r], m->m[r][2] = z[r];
}

/* o = a · b; o may alias either. */
static void mul33(niffi_m3 *o, const niffi_m3 *a, const niffi_m3 *b)
{
    niffi_m3 t;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            t.m[r][c] = a->m[r][0] * b->m[0][c] + a->m[r][1] * b->m[1][c] + a->m[r][2] * b->m[2][c];
    *o = t;
}

void niffi_xf_identity(niffi_xf *x)
{
    memset(x, 0, sizeof *x);
    for (int k = 0; k < 3; k++) x->r.m[k][k] = x->a.m[k][k] = x->s[k] = 1.0;
}

/* Rotation by `angle` about axis 0 (X), 1 (Y) or 2 (Z). */
static void axis_rotation(int axis, double angle, niffi_m3 *m)
{
    double c = cos(angle), s = sin(angle);
    int i = (axis + 1) % 3, j = (axis + 2) % 3;
    memset(m, 0, sizeof *m);
    m->m[axis][axis] = 1.0;
    m->m[i][i] = c, m->m[i][j] = -s;
    m->m[j][i] = s, m->m[j][j] = c;
}

void niffi_local_rotation(const niff_local_transform *l, niffi_m3 *out)
{
    uint32_t order =
        niffi_rot_order_ok(l->anim_rot_mtx_order) ? l->anim_rot_mtx_order : NIFF_ANIM_ROT_ORDER_XYZ;
    niffi_m3 e = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}, rm;
    /* the order word gives each axis its step: X in byte 2, Y in 1, Z in 0 */
    for (uint32_t step = 1; step <= 3; step++)
        for (int axis = 0; axis < 3; axis++)
            if (((order >> (8 * (2 - axis))) & 0xffu) == step) {
                niffi_m3 m;
                axis_rotation(axis, l->rotate[axis], &m);
                mul33(&e, &m, &e);
            }
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) rm.m[r][c] = l->rotate_matrix[r][c];
    mul33(out, &rm, &e);
}

void niffi_xf_apply_local(niffi_xf *x, const niff_local_transform *l, const niffi_m3 *rot,
                          int with_translate)
{
    if (with_translate) {
        double t[3];
        for (int k = 0; k < 3; k++) t[k] = x->s[k] * l->translate[k];
        for (int r = 0; r < 3; r++)
            x->p[r] += x->a.m[r][0] * t[0] + x->a.m[r][1] * t[1] + x->a.m[r][2] * t[2];
    }
    /* a = r (no classical scale above): one product serves both, bit for bit */
    if (niffi_same_bytes(&x->a, &x->r, sizeof x->a)) {
        mul33(&x->r, &x->r, rot);
        x->a = x->r;
    } else {
        mul33(&x->r, &x->r, rot);
        mul33(&x->a, &x->a, rot);
    }
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) x->a.m[r][c] *= l->scale[c];
    for (int k = 0; k < 3; k++) x->s[k] *= l->unique_scale[k];
}

/* The lengths of a's columns: the classical scale on each axis. */
static void column_lengths(const niffi_m3 *a, double len[3])
{
    for (int c = 0; c < 3; c++) {
        double v[3];
        column(a, c, v);
        len[c] = sqrt(niffi_dot3(v, v));
    }
}

/* r = the frame (x, y, z); a = the same with a's classical scale kept. */
static void set_frame_keep_scale(niffi_xf *st, const double x[3], const double y[3],
                                 const double z[3])
{
    double len[3];
    column_lengths(&st->a, len);
    set_columns(&st->r, x, y, z);
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) st->a.m[r][c] = st->r.m[r][c] * len[c];
}

/* The frame with X along x (a unit vector) and Y as close to `yhint` as a
 * vector perpendicular to X can be: Z = X × yhint, Y = Z × X. 0 when yhint
 * is (nearly) parallel to X. */
static int frame_x_y(const double x[3], const double yhint[3], double y[3], double z[3])
{
    double c[3];
    niffi_cross3(x, yhint, c);
    if (!niffi_unit3(c, z, EPS)) return 0;
    niffi_cross3(z, x, y);
    return 1;
}

/* The same with Z as close to `zhint` as can be: Y = zhint × X, Z = X × Y. */
static int frame_x_z(const double x[3], const double zhint[3], double y[3], double z[3])
{
    double c[3];
    niffi_cross3(zhint, x, c);
    if (!niffi_unit3(c, y, EPS)) return 0;
    niffi_cross3(x, y, z);
    return 1;
}

/* Direction, UpVector and PreferredAxis: X aims at the direction target
 * (or stays), then turns about X so that Y points towards the up target,
 * or Z towards the preferred-axis target, or (direction alone) Y stays as
 * close to the current Y as can be. Degenerate vectors change nothing. */
static void aim(const niff_pose *p, niffi_xf *x, const uint32_t *t, unsigned skip)
{
    const niffi_xf *xf = p->internal_->xf;
    uint32_t dir = t[NIFFI_C_DIRECTION], up = t[NIFFI_C_UPVECTOR], pref = t[NIFFI_C_PREFERRED_AXIS];
    double xa[3], ya[3], za[3], v[3];
    if (skip & (1u << NIFFI_C_UPVECTOR)) up = NIFF_NONE;
    if (skip & (1u << NIFFI_C_PREFERRED_AXIS)) pref = NIFF_NONE;
    if (dir == NIFF_NONE && up == NIFF_NONE && pref == NIFF_NONE) return;
    column(&x->r, 0, xa);
    if (dir != NIFF_NONE) {
        for (int k = 0; k < 3; k++) v[k] = xf[dir].p[k] - x->p[k];
        if (!niffi_unit3(v, xa, EPS)) return;
    }
    if (up != NIFF_NONE) {
        for (int k = 0; k < 3; k++) v[k] = xf[up].p[k] - x->p[k];
        if (!frame_x_y(xa, v, ya, za)) return;
    } else if (pref != NIFF_NONE) {
        for (int k = 0; k < 3; k++) v[k] = xf[pref].p[k] - x->p[k];
        if (!frame_x_z(xa, v, ya, za)) return;
    } else {
        column(&x->r, 1, v);
        if (!frame_x_y(xa, v, ya, za)) return;
    }
    /* as the ORIENTATION constraint: O = SO = the new frame */
    set_columns(&x->r, xa, ya, za);
    x->a = x->r;
}

void niffi_xf_constrain(const niff_pose *p, uint32_t n, niffi_xf *x, unsigned skip)
{
    const struct niffi_pose *in = p->internal_;
    const uint32_t *t = in->target[n];
    if (p->flags & NIFF_POSE_NO_CONSTRAINTS) return;
    if (t[NIFFI_C_POSITION] != NIFF_NONE && !(skip & (1u << NIFFI_C_POSITION)))
        memcpy(x->p, in->xf[t[NIFFI_C_POSITION]].p, sizeof x->p);
    if (t[NIFFI_C_ORIENTATION] != NIFF_NONE) {
        x->r = in->xf[t[NIFFI_C_ORIENTATION]].r;
        x->a = x->r;
    }
    aim(p, x, t, skip);
    if (t[NIFFI_C_UNIQUE_SCALE] != NIFF_NONE)
        memcpy(x->s, in->xf[t[NIFFI_C_UNIQUE_SCALE]].s, sizeof x->s);
    if (t[NIFFI_C_CLASSICAL_SCALE] != NIFF_NONE) {
        double len[3];
        column_lengths(&in->xf[t[NIFFI_C_CLASSICAL_SCALE]].a, len);
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++) x->a.m[r][c] = x->r.m[r][c] * len[c];
    }
}

/* A camera's up direction from its up Obj. Real files write it two ways:
 * as a direction (the up Obj at (0, 1, 0), creators 2 and 3) or as the eye
 * plus the direction (creator 5). The reading that is nearer perpendicular
 * to the camera's view (eye -> look-at Obj) is the one meant. */
static void camera_up(const niffi_xf *xf, const uint32_t *look, double up[3])
{
    const double *eye = xf[look[NIFFI_LOOK_AT]].p, *u = xf[look[NIFFI_LOOK_UP]].p;
    double rel[3], view[3], cu, cr;
    for (int k = 0; k < 3; k++) rel[k] = u[k] - eye[k];
    memcpy(up, u, 3 * sizeof *up);
    if (look[NIFFI_LOOK_CAM_AT] == NIFF_NONE) return;
    for (int k = 0; k < 3; k++) view[k] = xf[look[NIFFI_LOOK_CAM_AT]].p[k] - eye[k];
    cu = fabs(niffi_dot3(u, view)) / (sqrt(niffi_dot3(u, u) * niffi_dot3(view, view)) + 1e-300);
    cr = fabs(niffi_dot3(rel, view)) /
         (sqrt(niffi_dot3(rel, rel) * niffi_dot3(view, view)) + 1e-300);
    if (cr < cu) memcpy(up, rel, sizeof rel);
}

void niffi_xf_billboard(const niff_pose *p, uint32_t n, niffi_xf *x)
{
    const struct niffi_pose *in = p->internal_;
    const uint32_t *look = in->look[n];
    double v[3], xa[3], ya[3], za[3], up[3] = {0, 1, 0};
    if (!in->billboard[n] || (p->flags & NIFF_POSE_NO_BILLBOARDS)) return;
    for (int k = 0; k < 3; k++) v[k] = in->xf[look[NIFFI_LOOK_AT]].p[k] - x->p[k];
    if (!niffi_unit3(v, za, EPS)) return;
    if (look[NIFFI_LOOK_UP] != NIFF_NONE) {
        if (in->billboard[n] == NIFFI_BILLBOARD_CAMERA)
            camera_up(in->xf, look, up);
        else
            for (int k = 0; k < 3; k++) up[k] = in->xf[look[NIFFI_LOOK_UP]].p[k] - x->p[k];
    }
    /* +Z towards the target, +Y as close to up as can be: X = up × Z */
    niffi_cross3(up, za, v);
    if (!niffi_unit3(v, xa, EPS)) {
        column(&x->r, 1, up); /* up along the view: keep the current Y instead */
        niffi_cross3(up, za, v);
        if (!niffi_unit3(v, xa, EPS)) return;
    }
    niffi_cross3(za, xa, ya);
    set_frame_keep_scale(x, xa, ya, za);
}

void niffi_xf_world(const niffi_xf *x, niff_mat34 *out)
{
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++) out->m[r][c] = (float)(x->a.m[r][c] * x->s[c]);
        out->m[r][3] = (float)x->p[r];
    }
}
