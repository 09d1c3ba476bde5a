// ik_la.cc -- Eigen LDLT behind ik_la.h (see there).
#include "ik_la.h"

#include <Eigen/Dense>
#include <cmath>

extern "C" int msk_ik_la_spd_solve(int n, const double *A, double *b)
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
