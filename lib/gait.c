/* SPDX-License-Identifier: BSD-2-Clause */
/* gait.c -- gait-cycle normalisation, goodness-of-fit indices, mean +- SD
 * bands (definitions in msk_gait.h). */
#include "msk.h"
#include "msk_gait.h"   /* until msk.h includes it */

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const nmse_names[MSK_NMSE_N] = { "var", "energy", "range", "nrmse" };

const char *msk_gait_nmse_name(int kind)
{
	return kind >= 0 && kind < MSK_NMSE_N ? nmse_names[kind] : NULL;
}

int msk_gait_nmse_kind(const char *name)
{
	int k;
	if (!name) return -1;
	for (k = 0; k < MSK_NMSE_N; k++)
		if (!strcmp(name, nmse_names[k])) return k;
	return -1;
}

static double ratio(double a, double b) { return b > 0 ? a / b : NAN; }

int msk_gait_compare(const double *ref, const double *sim, long n, int ncyc,
                     const double *phase, msk_gait_fit *out)
{
	double mean = 0, sst = 0, ss0 = 0, lo, hi, sse = 0, pk = -1, range, mse;
	long i, ipk = 0;
	int c;
	if (!ref || !sim || !out || n < 1 || ncyc < 1) return MSK_EINVAL;
	memset(out, 0, sizeof *out);
	lo = hi = ref[0];
	for (i = 0; i < n; i++) {
		if (!isfinite(ref[i])) return MSK_EINVAL;
		mean += ref[i];
		if (ref[i] < lo) lo = ref[i];
		if (ref[i] > hi) hi = ref[i];
	}
	mean /= (double)n;
	for (i = 0; i < n; i++) {
		sst += (ref[i] - mean) * (ref[i] - mean);
		ss0 += ref[i] * ref[i];
	}
	for (c = 0; c < ncyc; c++)
		for (i = 0; i < n; i++) {
			double s = sim[(size_t)c * (size_t)n + (size_t)i], e;
			if (!isfinite(s)) return MSK_EINVAL;
			e = s - ref[i];
			sse += e * e;
			if (fabs(e) > pk) { pk = fabs(e); ipk = i; }
		}
	mse = sse / ((double)n * ncyc);
	range = hi - lo;
	out->rmse = sqrt(mse);
	out->nmse[MSK_NMSE_VAR] = 100 * ratio(sse, ncyc * sst);
	out->nmse[MSK_NMSE_ENERGY] = 100 * ratio(sse, ncyc * ss0);
	out->nmse[MSK_NMSE_RANGE] = 100 * ratio(mse, range * range);
	out->nmse[MSK_NMSE_NRMSE] = 100 * ratio(out->rmse, range);
	out->r2 = sst > 0 ? 1 - sse / (ncyc * sst) : NAN;
	out->peak = pk;
	out->peak_phase = phase ? phase[ipk] : (n > 1 ? 100.0 * (double)ipk / (double)(n - 1) : 0);
	out->n = n;
	out->ncyc = ncyc;
	return 0;
}

double msk_gait_nmse(const double *ref, const double *sim, long n, int kind)
{
	msk_gait_fit f;
	if (kind < 0 || kind >= MSK_NMSE_N || msk_gait_compare(ref, sim, n, 1, NULL, &f)) return NAN;
	return f.nmse[kind];
}

int msk_gait_strikes(const double *t, const double *f, long n, double thr,
                     double min_gap, double *hs, int cap, int *nhs)
{
	long k;
	int m = 0;
	double last = 0;
	if (!t || !f || !nhs || n < 0 || (cap > 0 && !hs)) return MSK_EINVAL;
	for (k = 1; k < n; k++) {
		if (!(t[k] > t[k - 1])) return MSK_ERANGE;
		if (f[k - 1] < thr && thr <= f[k]) {
			double tc = t[k - 1] + (thr - f[k - 1]) / (f[k] - f[k - 1]) * (t[k] - t[k - 1]);
			if (m && tc - last < min_gap) continue;
			if (m < cap) hs[m] = tc;
			last = tc;
			m++;
		}
	}
	*nhs = m;
	return 0;
}

static int spline(msk_fn *fn, const double *x, const double *y, long n)
{
	memset(fn, 0, sizeof *fn);
	if (n > 0x7fffffffL) return MSK_EINVAL;
	return msk_fn_set(fn, MSK_FN_SIMM, (int)n, x, y);
}

int msk_gait_cycles(const double *t, const double *y, long n, const double *hs, int nhs,
                    int npts, double *out)
{
	msk_fn fn;
	int c, k, rc;
	double tol;
	if (!t || !y || !hs || !out || n < 2 || nhs < 2 || npts < 2) return MSK_EINVAL;
	tol = 1e-9 * (fabs(t[n - 1] - t[0]) + 1);
	for (c = 0; c < nhs; c++) {
		if (!isfinite(hs[c]) || hs[c] < t[0] - tol || hs[c] > t[n - 1] + tol) return MSK_ERANGE;
		if (c && !(hs[c] > hs[c - 1])) return MSK_ERANGE;
	}
	if ((rc = spline(&fn, t, y, n))) return rc;
	for (c = 0; c + 1 < nhs; c++)
		for (k = 0; k < npts; k++) {
			double tt = hs[c] + (hs[c + 1] - hs[c]) * k / (npts - 1);
			out[(size_t)c * (size_t)npts + (size_t)k] = msk_fn_eval(&fn, tt, NULL, NULL);
		}
	msk_fn_clear(&fn);
	return 0;
}

int msk_gait_cycles_linear(const double *t, const double *y, long n, int ny, const double *hs, int nhs,
                           int npts, double *tau, double *out)
{
	long r = 0;
	int c, k, j;
	double tol;
	if (!t || !y || !hs || !out || n < 2 || ny < 1 || nhs < 2 || npts < 2) return MSK_EINVAL;
	tol = 1e-9 * (fabs(t[n - 1] - t[0]) + 1);
	for (c = 0; c < nhs; c++) {
		if (!isfinite(hs[c]) || hs[c] < t[0] - tol || hs[c] > t[n - 1] + tol) return MSK_ERANGE;
		if (c && !(hs[c] > hs[c - 1])) return MSK_ERANGE;
	}
	for (c = 0; c + 1 < nhs; c++)
		for (k = 0; k < npts; k++) {
			double tt = hs[c] + (double)k / (npts - 1) * (hs[c + 1] - hs[c]), u;
			size_t o = (size_t)c * (size_t)npts + (size_t)k;
			while (r + 2 < n && t[r + 1] <= tt) r++;
			u = (tt - t[r]) / (t[r + 1] - t[r]);
			if (tau) tau[o] = tt;
			for (j = 0; j < ny; j++)
				out[o * (size_t)ny + (size_t)j] = (1 - u) * y[(size_t)r * (size_t)ny + (size_t)j] + u * y[((size_t)r + 1) * (size_t)ny + (size_t)j];
		}
	return 0;
}

int msk_gait_regrid(const double *x, const double *y, long n, double x0, double x1,
                    int npts, double *out)
{
	double hs[2];
	hs[0] = x0; hs[1] = x1;
	return msk_gait_cycles(x, y, n, hs, 2, npts, out);
}

int msk_gait_band(const double *curves, int ncyc, int npts, double *mean, double *sd)
{
	int c, k;
	if (!curves || !mean || ncyc < 1 || npts < 1) return MSK_EINVAL;
	for (k = 0; k < npts; k++) {
		double m = 0, s = 0;
		for (c = 0; c < ncyc; c++) m += curves[(size_t)c * (size_t)npts + (size_t)k];
		m /= ncyc;
		for (c = 0; c < ncyc; c++) {
			double d = curves[(size_t)c * (size_t)npts + (size_t)k] - m;
			s += d * d;
		}
		mean[k] = m;
		if (sd) sd[k] = ncyc > 1 ? sqrt(s / (ncyc - 1)) : NAN;
	}
	return 0;
}
