/* ik_la.h -- the dense solve of marker IK and scaling (lib/ik_la.cc, Eigen),
 * behind a C interface.  Private to lib/ik*.c and lib/scale.c: to be folded
 * into the project's linear-algebra module (msk_linalg.h) when it lands. */
#ifndef MSK_IK_LA_H
#define MSK_IK_LA_H

#ifdef __cplusplus
extern "C" {
#endif

/* Solve A x = b for a symmetric positive (semi)definite n x n matrix A
 * (row-major, only the lower triangle is read) by Eigen's LDLT; b is
 * overwritten by x.  0, or -1 when A is not positive definite enough
 * (a pivot <= 1e-300 or a non-finite result). */
int msk_ik_la_spd_solve(int n, const double *A, double *b);

#ifdef __cplusplus
}
#endif
#endif
