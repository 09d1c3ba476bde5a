/* SPDX-License-Identifier: BSD-2-Clause */
// linalg.cc -- dense linear algebra on Eigen behind the C interface of
// msk_linalg.h.  Maps the caller's row-major arrays (no copies of A where
// Eigen can factor in place of a copy it makes anyway).
#define EIGEN_NO_DEBUG 1      /* sizes are checked here; Eigen's asserts cost ~30 % at these sizes */
#include "msk.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>

#include <cmath>

typedef Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Mat;
typedef Eigen::Map<const Mat> CMap;
typedef Eigen::Map<Eigen::VectorXd> VMap;
typedef Eigen::Map<const Eigen::VectorXd> CVMap;
/* up to 16 x 16 on the stack (no heap allocation per call) */
typedef Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, 16, 16> SMat;
typedef Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 16, 1> SVec;

template <class M, class V> static int chol(const double *A, double *b, int n)
{
	Eigen::LLT<M, Eigen::Lower> llt(CMap(A, n, n));
	if (llt.info() != Eigen::Success) return MSK_EINVAL;
	V y = CVMap(b, n);
	llt.solveInPlace(y);
	if (!y.allFinite()) return MSK_EINVAL;
	VMap(b, n) = y;
	return 0;
}

/* The hand-written kernel for small systems: row-by-row Cholesky, then the
 * two triangular solves, sums in ascending order (the kernel lib/imu.c and
 * lib/fit.c each carried).  bench/bench_linalg.c, one core of the 2-core
 * build machine under load 7-8: n = 1, 2, 3, 6, 12 in 59-97, 92-119,
 * 122-333, 701-958, 2527-2840 ns against Eigen's LLT (stack matrices,
 * EIGEN_NO_DEBUG) 113-197, 249-257, 474-531, 1016-1416, 3326-3578 ns:
 * 1.2-3.9 times faster at every size up to 12, so it stays for n <= 16;
 * Eigen takes the larger systems. */
static int chol_small(const double *A0, double *b, int n)
{
	double A[16 * 16];
	int i, j, k;
	for (i = 0; i < n; i++)
		for (j = 0; j <= i; j++) A[i * n + j] = A0[i * n + j];
	for (j = 0; j < n; j++) {
		double d = A[j * n + j];
		for (k = 0; k < j; k++) d -= A[j * n + k] * A[j * n + k];
		if (!(d > 0)) return MSK_EINVAL;
		d = std::sqrt(d);
		A[j * n + j] = d;
		for (i = j + 1; i < n; i++) {
			double v = A[i * n + j];
			for (k = 0; k < j; k++) v -= A[i * n + k] * A[j * n + k];
			A[i * n + j] = v / d;
		}
	}
	for (i = 0; i < n; i++) {
		for (k = 0; k < i; k++) b[i] -= A[i * n + k] * b[k];
		b[i] /= A[i * n + i];
	}
	for (i = n - 1; i >= 0; i--) {
		for (k = i + 1; k < n; k++) b[i] -= A[k * n + i] * b[k];
		b[i] /= A[i * n + i];
	}
	return 0;
}

extern "C" int msk_linalg_chol_solve(const double *A, double *b, int n)
{
	if (!A || !b || n < 1) return MSK_EINVAL;
	return n <= 16 ? chol_small(A, b, n) : chol<Mat, Eigen::VectorXd>(A, b, n);
}

/* Eigen's LLT at every size (bench_linalg's comparison) */
extern "C" int msk_linalg_chol_solve_eigen(const double *A, double *b, int n)
{
	if (!A || !b || n < 1) return MSK_EINVAL;
	return n <= 16 ? chol<SMat, SVec>(A, b, n) : chol<Mat, Eigen::VectorXd>(A, b, n);
}

extern "C" int msk_linalg_sym_solve(const double *A, double *b, int n)
{
	if (!A || !b || n < 1) return MSK_EINVAL;
	Eigen::PartialPivLU<Mat> lu(CMap(A, n, n));
	VMap x(b, n);
	Eigen::VectorXd y = lu.solve(x);
	if (!y.allFinite()) return MSK_EINVAL;
	x = y;
	return 0;
}

extern "C" int msk_linalg_lstsq(const double *A, int m, int n, const double *b, double *x)
{
	if (!A || !b || !x || n < 1 || m < n) return MSK_EINVAL;
	Eigen::ColPivHouseholderQR<Mat> qr(CMap(A, m, n));
	if (qr.rank() < n) return MSK_EINVAL;
	VMap(x, n) = qr.solve(CVMap(b, m));
	return VMap(x, n).allFinite() ? 0 : MSK_EINVAL;
}

extern "C" int msk_linalg_ldlt_solve(const double *A, double *b, int n)
{
	typedef Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Mat;
	Eigen::Map<const Mat> a(A, n, n);
	Eigen::Map<Eigen::VectorXd> x(b, n);
	Eigen::LDLT<Mat, Eigen::Lower> f(a);
	if (f.info() != Eigen::Success || !f.isPositive()) return -1;
	Eigen::VectorXd d = f.vectorD();
	for (int i = 0; i < n; i++)
		if (!(d[i] > 1e-300)) return -1;
	x = f.solve(x);
	for (int i = 0; i < n; i++)
		if (!std::isfinite(x[i])) return -1;
	return 0;
}
