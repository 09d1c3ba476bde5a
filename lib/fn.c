/* SPDX-License-Identifier: BSD-2-Clause */
/* fn.c -- functions of one variable: constant, linear, polynomial, natural
 * cubic spline, OpenSim's SimmSpline, piecewise linear.
 *
 * Splines are stored as y = y[i] + b dx + c dx^2 + d dx^3 on [x[i], x[i+1]]
 * and extrapolated linearly beyond the end knots with the end slope, the way
 * OpenSim's SimmSpline and NaturalCubicSpline do.  SimmSpline uses the
 * Forsythe-Malcolm-Moler end conditions (third derivative at each end matched
 * to a cubic through the four end knots); the natural spline has zero second
 * derivative at both ends.
 */
#include "msk.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void msk_fn_clear(msk_fn *f)
{
	if (!f) return;
	free(f->x); free(f->y); free(f->b); free(f->c); free(f->d);
	memset(f, 0, sizeof *f);
	f->type = MSK_FN_CONST;
	f->scale = 1;
}

static int is_knotted(int type)
{
	return type == MSK_FN_SPLINE || type == MSK_FN_SIMM || type == MSK_FN_PWLINEAR;
}

int msk_fn_set(msk_fn *f, int type, int n, const double *x, const double *y)
{
	msk_fn g;
	memset(&g, 0, sizeof g);
	g.type = type;
	g.n = n;
	g.scale = 1;
	if (n < 0 || type < MSK_FN_CONST || type > MSK_FN_PWLINEAR) return MSK_EINVAL;
	if (type == MSK_FN_CONST && n != 1) return MSK_EINVAL;
	if (type == MSK_FN_LINEAR && n != 2) return MSK_EINVAL;
	if (type == MSK_FN_POLY && n < 1) return MSK_EINVAL;
	if (is_knotted(type) && n < 1) return MSK_EINVAL;
	g.y = malloc(sizeof(double) * (size_t)n);
	if (!g.y) return MSK_ENOMEM;
	memcpy(g.y, y, sizeof(double) * (size_t)n);
	if (is_knotted(type)) {
		g.x = malloc(sizeof(double) * (size_t)n);
		if (!g.x) { free(g.y); return MSK_ENOMEM; }
		memcpy(g.x, x, sizeof(double) * (size_t)n);
	}
	{
		int rc = msk_fn_prepare(&g);
		if (rc) { msk_fn_clear(&g); return rc; }
	}
	msk_fn_clear(f);
	*f = g;
	return 0;
}

int msk_fn_copy(msk_fn *dst, const msk_fn *src)
{
	double s = src->scale;
	int rc;
	if (src->n == 0) { msk_fn_clear(dst); dst->scale = s; return 0; }
	rc = msk_fn_set(dst, src->type, src->n, src->x, src->y);
	if (!rc) dst->scale = s;
	return rc;
}

static void natural(int n, const double *x, const double *y, double *b, double *c, double *d)
{
	/* second derivatives M by the tridiagonal system, M0 = Mn-1 = 0 */
	double *M = c, *h = d, *r = b;  /* reuse arrays as scratch, fixed below */
	int i;
	double *diag = malloc(sizeof(double) * (size_t)n);
	if (!diag) { for (i = 0; i < n; i++) b[i] = c[i] = d[i] = 0; return; }
	for (i = 0; i < n - 1; i++) h[i] = x[i + 1] - x[i];
	M[0] = 0; M[n - 1] = 0;
	for (i = 1; i < n - 1; i++) {
		diag[i] = 2 * (h[i - 1] + h[i]);
		r[i] = 6 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
	}
	for (i = 2; i < n - 1; i++) { /* forward elimination, sub/super diagonal = h */
		double t = h[i - 1] / diag[i - 1];
		diag[i] -= t * h[i - 1];
		r[i] -= t * r[i - 1];
	}
	for (i = n - 2; i >= 1; i--)
		M[i] = (r[i] - (i + 1 < n - 1 ? h[i] * M[i + 1] : 0)) / diag[i];
	free(diag);
	/* to polynomial coefficients; note h lives in d[], so compute b first */
	for (i = 0; i < n - 1; i++) {
		double hi = h[i];
		b[i] = (y[i + 1] - y[i]) / hi - hi * (2 * M[i] + M[i + 1]) / 6;
	}
	{
		double hl = h[n - 2];
		b[n - 1] = (y[n - 1] - y[n - 2]) / hl + hl * (M[n - 2] + 2 * M[n - 1]) / 6;
	}
	for (i = 0; i < n - 1; i++) {
		double hi = h[i];
		d[i] = (M[i + 1] - M[i]) / (6 * hi);
	}
	for (i = 0; i < n; i++) c[i] = M[i] / 2;
	d[n - 1] = 0;
}

static void fmm(int n, const double *x, const double *y, double *b, double *c, double *d)
{
	int nm1 = n - 1, i;
	if (n < 3) {
		b[0] = b[1] = (y[1] - y[0]) / (x[1] - x[0]);
		c[0] = c[1] = d[0] = d[1] = 0;
		return;
	}
	d[0] = x[1] - x[0];
	c[1] = (y[1] - y[0]) / d[0];
	for (i = 1; i < nm1; i++) {
		d[i] = x[i + 1] - x[i];
		b[i] = 2 * (d[i - 1] + d[i]);
		c[i + 1] = (y[i + 1] - y[i]) / d[i];
		c[i] = c[i + 1] - c[i];
	}
	b[0] = -d[0];
	b[nm1] = -d[n - 2];
	c[0] = 0;
	c[nm1] = 0;
	if (n > 3) {
		c[0] = c[2] / (x[3] - x[1]) - c[1] / (x[2] - x[0]);
		c[nm1] = c[n - 2] / (x[nm1] - x[n - 3]) - c[n - 3] / (x[n - 2] - x[n - 4]);
		c[0] = c[0] * d[0] * d[0] / (x[3] - x[0]);
		c[nm1] = -c[nm1] * d[n - 2] * d[n - 2] / (x[nm1] - x[n - 4]);
	}
	for (i = 1; i <= nm1; i++) {
		double t = d[i - 1] / b[i - 1];
		b[i] -= t * d[i - 1];
		c[i] -= t * c[i - 1];
	}
	c[nm1] /= b[nm1];
	for (i = n - 2; i >= 0; i--)
		c[i] = (c[i] - d[i] * c[i + 1]) / b[i];
	b[nm1] = (y[nm1] - y[n - 2]) / d[n - 2] + d[n - 2] * (c[n - 2] + 2 * c[nm1]);
	for (i = 0; i < nm1; i++) {
		b[i] = (y[i + 1] - y[i]) / d[i] - d[i] * (c[i + 1] + 2 * c[i]);
		d[i] = (c[i + 1] - c[i]) / d[i];
		c[i] = 3 * c[i];
	}
	c[nm1] = 3 * c[nm1];
	d[nm1] = d[n - 2];
}

int msk_fn_prepare(msk_fn *f)
{
	int i, n = f->n;
	if (!is_knotted(f->type)) return 0;
	for (i = 0; i < n; i++)
		if (!isfinite(f->x[i]) || !isfinite(f->y[i])) return MSK_ERANGE;
	for (i = 1; i < n; i++)
		if (!(f->x[i] > f->x[i - 1])) return MSK_ERANGE;   /* strictly increasing */
	free(f->b); free(f->c); free(f->d);
	f->b = calloc((size_t)n, sizeof(double));
	f->c = calloc((size_t)n, sizeof(double));
	f->d = calloc((size_t)n, sizeof(double));
	if (!f->b || !f->c || !f->d) return MSK_ENOMEM;
	if (n == 1) return 0;
	if (f->type == MSK_FN_PWLINEAR) {
		for (i = 0; i < n - 1; i++) f->b[i] = (f->y[i + 1] - f->y[i]) / (f->x[i + 1] - f->x[i]);
		f->b[n - 1] = f->b[n - 2];
	} else if (f->type == MSK_FN_SIMM || n < 3) {
		fmm(n, f->x, f->y, f->b, f->c, f->d);
	} else {
		natural(n, f->x, f->y, f->b, f->c, f->d);
	}
	return 0;
}

double msk_fn_eval(const msk_fn *f, double x, double *d1, double *d2)
{
	double v = 0, g = 0, h = 0, s = f->scale;
	int i, n = f->n;
	switch (f->type) {
	case MSK_FN_CONST:
		v = n ? f->y[0] : 0;
		break;
	case MSK_FN_LINEAR:
		v = f->y[0] * x + f->y[1];
		g = f->y[0];
		break;
	case MSK_FN_POLY:
		for (i = n - 1; i >= 0; i--) { /* Horner with derivatives */
			h = h * x + 2 * g;
			g = g * x + v;
			v = v * x + f->y[i];
		}
		break;
	default: {
		const double *X = f->x, *Y = f->y;
		if (n == 1) { v = Y[0]; break; }
		if (x <= X[0]) {
			v = Y[0] + (x - X[0]) * f->b[0];
			g = f->b[0];
		} else if (x >= X[n - 1]) {
			v = Y[n - 1] + (x - X[n - 1]) * f->b[n - 1];
			g = f->b[n - 1];
		} else {
			int lo = 0, hi = n - 1;
			double dx;
			while (hi - lo > 1) {
				int mid = (lo + hi) / 2;
				if (x >= X[mid]) lo = mid; else hi = mid;
			}
			dx = x - X[lo];
			if (f->type == MSK_FN_PWLINEAR) {
				v = Y[lo] + dx * f->b[lo];
				g = f->b[lo];
			} else {
				double b = f->b[lo], c = f->c[lo], d = f->d[lo];
				v = Y[lo] + dx * (b + dx * (c + dx * d));
				g = b + dx * (2 * c + 3 * dx * d);
				h = 2 * c + 6 * dx * d;
			}
		}
	}
	}
	if (d1) *d1 = s * g;
	if (d2) *d2 = s * h;
	return s * v;
}
