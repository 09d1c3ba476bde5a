/* SPDX-License-Identifier: BSD-2-Clause */
/* test_linalg.c -- lib/linalg.cc: the dense solves against closed forms and
 * residuals, at the small sizes (hand-written kernel) and the large ones
 * (Eigen), and the refusals. */
#include "msk.h"
#include "tap.h"

#include <stdlib.h>

/* |A x - b|_inf for row-major A (n x n) */
static double resid(const double *A, const double *x, const double *b, int n)
{
	double r = 0;
	int i, j;
	for (i = 0; i < n; i++) {
		double s = -b[i];
		for (j = 0; j < n; j++) s += A[i * n + j] * x[j];
		if (fabs(s) > r) r = fabs(s);
	}
	return r;
}

int main(void)
{
	/* 2 x 2 by Cramer's rule: [4 2; 2 3] x = [2; 1] -> x = (0.5, 0) */
	double A2[4] = { 4, 2, 2, 3 }, b2[2] = { 2, 1 };
	double H[9], x3[3] = { 1, 1, 1 }, b3[3];
	double Bad[4] = { 1, 2, 2, 1 }, bb[2] = { 1, 1 };
	int i, j, n, sizes[3] = { 6, 16, 40 };
	ok(msk_linalg_chol_solve(A2, b2, 2) == 0, "2 x 2 SPD solves");
	near(b2[0], 0.5, 1e-15, "2 x 2: x0 = (2*3 - 2*1)/(4*3 - 2*2)");
	near(b2[1], 0.0, 1e-15, "2 x 2: x1 = (4*1 - 2*2)/8");
	/* Hilbert 3 x 3, b = H (1,1,1): x = (1,1,1) */
	for (i = 0; i < 3; i++) {
		b3[i] = 0;
		for (j = 0; j < 3; j++) { H[i * 3 + j] = 1.0 / (i + j + 1); b3[i] += H[i * 3 + j]; }
	}
	ok(msk_linalg_chol_solve(H, b3, 3) == 0, "Hilbert 3 solves");
	near(fabs(b3[0] - x3[0]) + fabs(b3[1] - x3[1]) + fabs(b3[2] - x3[2]), 0, 1e-12, "Hilbert 3: x = (1, 1, 1)");
	ok(msk_linalg_chol_solve(Bad, bb, 2) == MSK_EINVAL, "indefinite [1 2; 2 1]: MSK_EINVAL");
	ok(msk_linalg_chol_solve(A2, b2, 0) == MSK_EINVAL, "n = 0: MSK_EINVAL");
	/* random SPD at the kernel's size, at its limit and above (Eigen):
	 * residual small, the hand kernel and Eigen agree */
	for (i = 0; i < 3; i++) {
		double *M, *A, *x, *y, *b, s = 0.1;
		int k;
		n = sizes[i];
		M = malloc(sizeof(double) * (size_t)(n * n));
		A = malloc(sizeof(double) * (size_t)(n * n));
		x = malloc(sizeof(double) * (size_t)n); y = malloc(sizeof(double) * (size_t)n); b = malloc(sizeof(double) * (size_t)n);
		for (k = 0; k < n * n; k++) { s = fmod(s * 9301 + 49297, 233280); M[k] = s / 233280 - 0.5; }
		for (j = 0; j < n; j++)
			for (k = 0; k < n; k++) {
				int l;
				A[j * n + k] = j == k ? 0.5 : 0;
				for (l = 0; l < n; l++) A[j * n + k] += M[j * n + l] * M[k * n + l];
			}
		for (j = 0; j < n; j++) b[j] = x[j] = y[j] = 1 + j % 3;
		ok(msk_linalg_chol_solve(A, x, n) == 0 && msk_linalg_chol_solve_eigen(A, y, n) == 0, "n = %d: both solve", n);
		near(resid(A, x, b, n), 0, 1e-11, "n = %d: |A x - b|", n);
		s = 0;
		for (j = 0; j < n; j++) s = fmax(s, fabs(x[j] - y[j]));
		near(s, 0, 1e-10, "n = %d: kernel = Eigen LLT", n);
		free(M); free(A); free(x); free(y); free(b);
	}
	/* KKT [W A'; A 0] of min 1/2 (x0^2 + x1^2) s.t. x0 + x1 = 2: x = (1, 1), lam = 1 */
	{
		double K[9] = { 1, 0, 1, 0, 1, 1, 1, 1, 0 }, r[3] = { 0, 0, 2 };
		ok(msk_linalg_sym_solve(K, r, 3) == 0, "KKT (indefinite) solves");
		near(fabs(r[0] - 1) + fabs(r[1] - 1) + fabs(r[2] + 1), 0, 1e-14, "KKT: x = (1, 1), multiplier -1");
	}
	/* least squares line through (0,1), (1,3), (2,4): slope 1.5, intercept 7/6 */
	{
		double L[6] = { 1, 0, 1, 1, 1, 2 }, y[3] = { 1, 3, 4 }, c[2];
		ok(msk_linalg_lstsq(L, 3, 2, y, c) == 0, "line fit solves");
		near(c[0], 7.0 / 6, 1e-14, "intercept = mean(y) - slope mean(x)");
		near(c[1], 1.5, 1e-14, "slope = sum dx dy / sum dx^2");
		L[1] = L[3] = L[5] = 0;
		ok(msk_linalg_lstsq(L, 3, 2, y, c) == MSK_EINVAL, "rank-deficient design: MSK_EINVAL");
		ok(msk_linalg_lstsq(L, 1, 2, y, c) == MSK_EINVAL, "m < n: MSK_EINVAL");
	}
	return tap_done();
}
