/* SPDX-License-Identifier: BSD-2-Clause */
/* bench_linalg.c -- the dense solves of lib/linalg.cc (Eigen) against the
 * hand-written Cholesky that lib/imu.c and lib/fit.c carried before, at
 * the sizes the library uses them: n = 1..6 (an IMU chain's
 * Levenberg-Marquardt step) and n = 12 (fit.c's reference smoothing, 5
 * harmonics).  Prints ns per solve and the largest difference of the
 * solutions.  Same random SPD matrices for both. */
#include "msk.h"
#include "bench.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static int hand_chol(double *A, double *b, int n)
{
	int i, j, k;
	for (j = 0; j < n; j++) {
		double d = A[j * n + j];
		for (k = 0; k < j; k++) d -= A[j * n + k] * A[j * n + k];
		if (!(d > 0)) return -1;
		d = sqrt(d);
		A[j * n + j] = d;
		for (i = j + 1; i < n; i++) {
			double v = A[i * n + j];
			for (k = 0; k < j; k++) v -= A[i * n + k] * A[j * n + k];
			A[i * n + j] = v / d;
		}
	}
	for (i = 0; i < n; i++) { for (k = 0; k < i; k++) b[i] -= A[i * n + k] * b[k]; b[i] /= A[i * n + i]; }
	for (i = n - 1; i >= 0; i--) { for (k = i + 1; k < n; k++) b[i] -= A[k * n + i] * b[k]; b[i] /= A[i * n + i]; }
	return 0;
}

int main(void)
{
	static const int sizes[] = { 1, 2, 3, 6, 12 };
	size_t si;
	unsigned s = 12345;
	printf("## bench_linalg: SPD solve, ns per call (hand-written Cholesky, msk_linalg_chol_solve for n <= 16, vs Eigen LLT, msk_linalg_chol_solve_eigen)\n");
	for (si = 0; si < sizeof sizes / sizeof *sizes; si++) {
		int n = sizes[si], i, j, k, reps = 200000 / n;
		double M[144], A[144], W[144], b[12], x1[12], x2[12], t0, th, te, dmax = 0, sink = 0;
		for (i = 0; i < n * n; i++) { s = s * 1103515245u + 12345u; M[i] = (double)(s >> 8) / (1u << 24) - 0.5; }
		for (i = 0; i < n; i++)
			for (j = 0; j < n; j++) {
				A[i * n + j] = i == j ? 1 : 0;
				for (k = 0; k < n; k++) A[i * n + j] += M[i * n + k] * M[j * n + k];
			}
		for (i = 0; i < n; i++) b[i] = 1.0 + i;
		t0 = bench_wall();
		for (k = 0; k < reps; k++) {
			memcpy(W, A, sizeof(double) * (size_t)(n * n)); memcpy(x1, b, sizeof(double) * (size_t)n);
			hand_chol(W, x1, n); sink += x1[0];
		}
		th = (bench_wall() - t0) / reps * 1e9;
		t0 = bench_wall();
		for (k = 0; k < reps; k++) {
			memcpy(x2, b, sizeof(double) * (size_t)n);
			msk_linalg_chol_solve_eigen(A, x2, n); sink += x2[0];
		}
		te = (bench_wall() - t0) / reps * 1e9;
		for (i = 0; i < n; i++) dmax = fmax(dmax, fabs(x1[i] - x2[i]) / fmax(1, fabs(x1[i])));
		printf("n = %2d: hand-written %7.1f ns, Eigen %7.1f ns (x %.2f), max relative difference %.2g%s\n",
		       n, th, te, te / th, dmax, sink == 0.12345 ? " " : "");
	}
	return 0;
}
