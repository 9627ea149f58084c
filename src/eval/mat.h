/* 3x4 affine matrices for node transforms and skinning (internal).
 *
 * Convention: row-major storage for column vectors. m[r][c] is row r,
 * column c; column 3 holds the translation and the implicit fourth row is
 * (0 0 0 1). A point p maps to M·p, so in a product A·B the matrix B is
 * applied first. The hierarchy runs parent -> child: world = parent · local.
 *
 * Rotation matrices are right-handed: a positive angle about Z turns +X
 * towards +Y. None of these functions allocates; every output may alias an
 * input unless its comment says otherwise. */
#ifndef NIFF_MAT_H
#define NIFF_MAT_H

#include <stdint.h>

#include "niff/eval.h" /* niff_mat34: the one 3x4 matrix type, public and internal */

void niffi_mat34_identity(niff_mat34 *out);

/* out = a · b (b applied first). */
void niffi_mat34_mul(niff_mat34 *out, const niff_mat34 *a, const niff_mat34 *b);

/* out = M · (p, 1): rotation/scale and translation. */
void niffi_mat34_point(const niff_mat34 *m, const float p[3], float out[3]);

/* out = M3x3 · d: no translation. */
void niffi_mat34_dir(const niff_mat34 *m, const float d[3], float out[3]);

/* General affine inverse. Returns 1 on success. Returns 0, leaving *out
 * unchanged, when m is singular: |det| <= 1e-6 · |row0|·|row1|·|row2| of the
 * 3x3 part (a scale-free test: det over its Hadamard bound), or when the
 * inverse would not be finite. Computed in double, rounded once to float. */
int niffi_mat34_inverse(niff_mat34 *out, const niff_mat34 *m);

/* Normal matrix: the inverse-transpose of the 3x3 part, with zero
 * translation. Returns 1. For a singular 3x3 part (same test as
 * niffi_mat34_inverse) it writes the cofactor matrix instead (the
 * inverse-transpose times det, which is fine for normals that are
 * renormalised afterwards) and returns 0. *out is always written. */
int niffi_mat34_normal(niff_mat34 *out, const niff_mat34 *m);

/* Rotations by an angle in radians about the X, Y or Z axis. */
void niffi_mat34_rot_x(niff_mat34 *out, float radians);
void niffi_mat34_rot_y(niff_mat34 *out, float radians);
void niffi_mat34_rot_z(niff_mat34 *out, float radians);

/* Local transform of an Anim (spec §3.14): M = T · R · S, scale applied
 * first, then the rotation R built from r_radians (about the local X, Y, Z
 * axes) in the order rot_order names, then the translation. Returns 1, or 0
 * without writing *out when rot_order is not one of NIFF_ANIM_ROT_ORDER_*
 * (niff/model.h; the caller reports it). The order's name lists the axes in
 * the order they are applied, so XYZ means X first, then Y, then Z:
 * R = Rz · Ry · Rx for column vectors; bytes 2 (X), 1 (Y) and 0 (Z) of the
 * word give each axis's rank 1..3 (YZX = 0x00030102: Y first, Z second, X
 * third), byte 3 is 0. */
int niffi_mat34_from_trs(niff_mat34 *out, const float t[3], const float r_radians[3],
                         const float s[3], uint32_t rot_order);

/* Angle between two direction vectors in degrees, in [0, 180]:
 * acos(clamp(dot(a/|a|, b/|b|), -1, 1)). Returns 0 if either vector has zero
 * length or is not finite. (For the MorphPart angle, spec §6.2.) */
float niffi_vec3_angle_deg(const float a[3], const float b[3]);

/* 4x4 row-major export (column-vector convention, last row 0 0 0 1), e.g. for
 * a public API or a renderer. For OpenGL-style column-major arrays read it as
 * the transpose. */
void niffi_mat34_to_mat44(const niff_mat34 *m, float out[16]);

#endif
