/* SPDX-License-Identifier: BSD-2-Clause */
/* msk_linalg.h -- dense linear algebra on Eigen behind a C interface
 * (lib/linalg.cc; included by msk.h).  Base layer: no model types.
 *
 * Matrices are row-major double arrays (A[i*n + j]), the caller's memory;
 * nothing is kept between calls.  Returns 0, or MSK_EINVAL for bad sizes or
 * a matrix the factorisation cannot take (not positive definite, rank
 * deficient), with the output left unspecified.
 */
#ifndef MSK_LINALG_H
#define MSK_LINALG_H

#ifdef __cplusplus
extern "C" {
#endif

/* Solve A x = b for symmetric positive definite A (n x n; only its lower
 * triangle is read), Cholesky A = L L'.  b (n) is overwritten with x. */
int msk_linalg_chol_solve(const double *A, double *b, int n);
/* The same on Eigen's LLT at every size (msk_linalg_chol_solve keeps a
 * hand-written kernel for n <= 16, faster there: figures in lib/linalg.cc). */
int msk_linalg_chol_solve_eigen(const double *A, double *b, int n);

/* Solve A x = b for symmetric A that may be indefinite (KKT systems), n x n,
 * by LU with partial pivoting (Eigen's LDLT is for semidefinite matrices).
 * b (n) is overwritten with x. */
int msk_linalg_sym_solve(const double *A, double *b, int n);

/* Solve A x = b for symmetric positive (semi)definite A (n x n, row-major,
 * only the lower triangle read) by Eigen's LDLT (marker IK's Levenberg-
 * Marquardt steps); b is overwritten by x.  0, or -1 when A is not positive
 * definite enough (a pivot <= 1e-300) or the result is not finite. */
int msk_linalg_ldlt_solve(const double *A, double *b, int n);

/* Least squares: x (n) minimising |A x - b| for A m x n (m >= n) of full
 * column rank, Householder QR with column pivoting (no normal equations). */
int msk_linalg_lstsq(const double *A, int m, int n, const double *b, double *x);

#ifdef __cplusplus
}
#endif

#endif
