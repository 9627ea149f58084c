/* Double-precision transforms for the importer (internal).
 *
 * 4x4 matrices as in niff/import.h: row-major for column vectors, m[r*4+c],
 * translation in m[3], m[7], m[11], last row 0 0 0 1 (only affine matrices
 * occur). Rotations use NIFF's Euler convention (spec §3.14, docs/eval.md):
 * radians about the local X, Y, Z axes, applied in the order the
 * anim_rot_mtx_order word ranks them (XYZ: X first, R = Rz·Ry·Rx), and a
 * local transform is T · R · S. Quaternions are w, x, y, z. */
#ifndef NIFF_IMPORT_XFORM_H
#define NIFF_IMPORT_XFORM_H

#include <stdint.h>

void niffi_m4_identity(double m[16]);
void niffi_m4_from_float(double out[16], const float m[16]);
/* out = a · b (b applied first); out may alias a or b. */
void niffi_m4_mul(double out[16], const double a[16], const double b[16]);
/* Affine inverse; 0 (out unchanged) when the 3x3 part is singular or the
 * result is not finite. */
int niffi_m4_inverse(double out[16], const double m[16]);
void niffi_m4_point(const double m[16], const double p[3], double out[3]);
void niffi_m4_dir(const double m[16], const double d[3], double out[3]);
/* The inverse-transpose of the 3x3 part times a normal, renormalised
 * (a zero vector stays zero). */
void niffi_m4_normal(const double m[16], const double n[3], double out[3]);
/* Largest absolute difference of the 12 affine entries. */
double niffi_m4_diff(const double a[16], const double b[16]);
int niffi_m4_finite(const double m[16]);

/* The axes of a rotation order in the order they are applied (0 X, 1 Y,
 * 2 Z); 0 when the word is not one of the six ANIM_ROT_ORDER_* values. */
int niffi_rot_order_axes(uint32_t order, int axis[3]);

/* R (3x3, row-major) from Euler angles in `order`. */
void niffi_rot_from_euler(double r[9], const double e[3], uint32_t order);
/* Euler angles of rotation R in `order`, of the two solutions (and their
 * 2π shifts) the one nearest `near` (NULL: the principal one). */
void niffi_euler_from_rot(const double r[9], uint32_t order, const double near[3], double e[3]);
/* How close to gimbal lock R is in `order`: |sin| of the middle angle (1 =
 * locked). */
double niffi_euler_lock(const double r[9], uint32_t order);

/* A local transform T · R(e, order) · S. */
typedef struct niffi_trs {
    double t[3], e[3], s[3];
    uint32_t order;
} niffi_trs;

void niffi_m4_from_trs(double out[16], const niffi_trs *x);
/* Splits an affine matrix into T · R · S (a mirror is a negative X scale)
 * with Euler angles in x->order near `near` (may be NULL), and returns how
 * far T · R · S is from m (largest entry difference: shear cannot be
 * represented). */
double niffi_m4_to_trs(const double m[16], const double near[3], niffi_trs *x);
/* The rotation of an affine matrix with its scale removed (orthonormalised). */
void niffi_m4_rotation(const double m[16], double r[9]);

void niffi_quat_to_rot(const double q[4], double r[9]);
void niffi_rot_to_quat(const double r[9], double q[4]);
/* Spherical linear interpolation along the shorter arc, as the description
 * defines rotation keys; a and b need not be normalised. */
void niffi_quat_slerp(const double a[4], const double b[4], double u, double out[4]);
/* Angle in radians between two rotations (0..π). */
double niffi_rot_angle_between(const double a[9], const double b[9]);

#endif
