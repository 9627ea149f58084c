/* Least-squares fits between corresponding point sets, and the small dense
 * solver behind them (internal).
 *
 * A fit finds the transform M (3x4, row-major for column vectors: a point
 * maps to M·(p, 1), as niff_mat34) minimising
 *
 *     sum_i w_i · |M·src_i − dst_i|²
 *
 * over n pairs: src and dst hold 3n doubles (x, y, z of each point), w n
 * weights (NULL: every weight 1). Everything is in double: the
 * callers (bind-pose recovery, fitting one WeightedPart copy onto another)
 * measure residuals of 1e-6 of the model size. No allocation. */
#ifndef NIFF_FIT_H
#define NIFF_FIT_H

#include <stddef.h>

/* A 3x4 affine matrix in double, row-major for column vectors. */
typedef struct niffi_aff {
    double m[3][4];
} niffi_aff;

/* Any affine M (12 unknowns). Returns 1, or 0 (*out = the identity) when
 * the weighted points do not span 3D: fewer than 4 points, or a covariance
 * that fails niffi_solve_spd's pivot test (all points on one plane, to
 * about 1e-6 of their spread). */
int niffi_fit_affine(size_t n, const double *src, const double *dst, const double *w,
                     niffi_aff *out);

/* A proper rotation and a translation (Horn's unit-quaternion solution: no
 * reflection, whatever the data). Returns 1, or 0 (*out = the identity) for no
 * points or zero total weight. One point gives the translation alone; points
 * on one line leave the rotation about that line as close to the identity as
 * the quaternion's eigenvector gives (the result is still a best fit). */
int niffi_fit_rigid(size_t n, const double *src, const double *dst, const double *w,
                    niffi_aff *out);

/* Solves a·x = b for a symmetric positive definite n x n matrix a (row-major,
 * overwritten by its Cholesky factor) and nrhs right-hand sides b (n x nrhs,
 * row-major, overwritten by x). Returns 1, or 0 when a pivot falls to
 * 1e-12 · the largest diagonal entry or below (a is singular or nearly: the
 * problem is underdetermined), leaving a and b unspecified. */
int niffi_solve_spd(double *a, double *b, size_t n, size_t nrhs);

/* The symmetric 4x4 matrix s (16 doubles, row-major), diagonalised by Jacobi
 * rotations: eigenvalues in val (descending), eigenvectors as the columns of
 * vec (16 doubles, row-major). */
void niffi_eigen_sym4(const double *s, double val[4], double *vec);

/* out = a · b (b applied first); out may alias either. */
void niffi_aff_mul(niffi_aff *out, const niffi_aff *a, const niffi_aff *b);

/* out = m · (p, 1); out may alias p. */
void niffi_aff_point(const niffi_aff *m, const double p[3], double out[3]);

#endif
