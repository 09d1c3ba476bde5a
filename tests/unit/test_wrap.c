/* SPDX-License-Identifier: BSD-2-Clause */
/* test_wrap.c -- wrap surfaces against closed forms, independent
 * constructions (brute-force polygon hulls, numerical minimisation,
 * a discretised geodesic) and finite differences. */
#include <stdlib.h>
#include <time.h>

#include "msk.h"
#include "tap.h"

#define PI 3.14159265358979323846

static msk_wrap mkwrap(int type, double d0, double d1, double d2)
{
	msk_wrap w;
	memset(&w, 0, sizeof w);
	w.type = type;
	w.dim[0] = d0; w.dim[1] = d1; w.dim[2] = d2;
	w.quad_axis = -1;
	w.quad_sign = 0;
	w.active = 1;
	return w;
}

static double dist(const double *a, const double *b)
{
	return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
	            (a[2] - b[2]) * (a[2] - b[2]));
}

static double norm3_(const double *a) { return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

static unsigned long rng = 12345;
static double urand(void)       /* [0,1) */
{
	rng = rng * 6364136223846793005UL + 1442695040888963407UL;
	return (double)(rng >> 11) / 9007199254740992.0;
}

static double len_of(const msk_wrap *w, int method, const double *p, const double *s, int *wrapped)
{
	msk_wrapres r;
	msk_wrap_path(w, method, p, s, &r);
	if (wrapped) *wrapped = r.wrapped;
	return r.len;
}

static void matmul(double *c, const double *a, const double *b)
{
	double t[9];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			t[3 * i + j] = 0;
			for (int k = 0; k < 3; k++) t[3 * i + j] += a[3 * i + k] * b[3 * k + j];
		}
	memcpy(c, t, sizeof t);
}

/* ---- frame ---- */
static void test_frame(void)
{
	msk_wrap w = mkwrap(MSK_WRAP_SPHERE, 0.05, 0, 0);
	double a = 0.3, b = -1.1, c = 2.0, R[9], o[3];
	w.rot[0] = a; w.rot[1] = b; w.rot[2] = c;
	w.trans[0] = 0.1; w.trans[1] = -0.2; w.trans[2] = 0.3;
	msk_wrap_frame(&w, R, o);
	double rx[9] = {1, 0, 0, 0, cos(a), -sin(a), 0, sin(a), cos(a)};
	double ry[9] = {cos(b), 0, sin(b), 0, 1, 0, -sin(b), 0, cos(b)};
	double rz[9] = {cos(c), -sin(c), 0, sin(c), cos(c), 0, 0, 0, 1}, m[9];
	matmul(m, rx, ry);
	matmul(m, m, rz);
	double err = 0;
	for (int i = 0; i < 9; i++) err = fmax(err, fabs(m[i] - R[i]));
	near(err, 0, 1e-15, "frame: R = Rx(a) Ry(b) Rz(c)");
	ok(o[0] == 0.1 && o[1] == -0.2 && o[2] == 0.3, "frame: origin = trans");

	/* body-frame entry point agrees with the wrap-frame one */
	double pw[3] = {-0.12, 0.02, 0.01}, sw[3] = {0.11, 0.015, -0.02}, pb[3], sb[3];
	for (int i = 0; i < 3; i++) {
		pb[i] = o[i] + R[3 * i] * pw[0] + R[3 * i + 1] * pw[1] + R[3 * i + 2] * pw[2];
		sb[i] = o[i] + R[3 * i] * sw[0] + R[3 * i + 1] * sw[1] + R[3 * i + 2] * sw[2];
	}
	msk_wrapres r1, r2;
	msk_wrap_path(&w, 0, pw, sw, &r1);
	msk_wrap_path_body(&w, 0, pb, sb, &r2);
	double t1b[3];
	for (int i = 0; i < 3; i++)
		t1b[i] = o[i] + R[3 * i] * r1.t1[0] + R[3 * i + 1] * r1.t1[1] + R[3 * i + 2] * r1.t1[2];
	ok(r1.wrapped && r2.wrapped, "body frame: wraps in both");
	near(r2.len, r1.len, 1e-14, "body frame: same length");
	near(dist(t1b, r2.t1), 0, 1e-14, "body frame: t1 transformed back");
}

/* ---- sphere ---- */
static void test_sphere(void)
{
	double r = 0.05, x0 = 0.12, y0 = 0.02;
	msk_wrap w = mkwrap(MSK_WRAP_SPHERE, r, 0, 0);
	double p[3] = {-x0, y0, 0}, s[3] = {x0, y0, 0};
	msk_wrapres res;
	double rho = hypot(x0, y0), gam = atan2(x0, y0), be = acos(r / rho);
	double lt = sqrt(rho * rho - r * r);
	msk_wrap_path(&w, 0, p, s, &res);
	ok(res.wrapped == 1, "sphere symmetric: wraps");
	near(res.arc, r * (2 * gam - 2 * be), 1e-15, "sphere symmetric: arc = r(2 gamma - 2 acos(r/rho))");
	near(res.len, 2 * lt + r * (2 * gam - 2 * be), 1e-15, "sphere symmetric: length = 2 tangents + arc");
	near(res.t1[0], -r * sin(gam - be), 1e-15, "sphere: t1.x");
	near(res.t1[1], r * cos(gam - be), 1e-15, "sphere: t1.y");
	near(res.t2[0], r * sin(gam - be), 1e-15, "sphere: t2.x (mirror)");
	near(dist(p, res.t1), lt, 1e-15, "sphere: |P t1| = sqrt(rho^2 - r^2)");
	{
		double e = 0;
		for (int i = 0; i < res.npts; i++) e = fmax(e, fabs(hypot(hypot(res.pts[i][0], res.pts[i][1]), res.pts[i][2]) - r));
		ok(res.npts == MSK_WRAP_NPTS && e < 1e-15, "sphere: %d surface points on the sphere", res.npts);
	}

	/* rotated copy of the same problem: same length */
	double th = 0.7, ph = -1.3, R[9] = {cos(th), -sin(th), 0, sin(th), cos(th), 0, 0, 0, 1};
	double R2[9] = {1, 0, 0, 0, cos(ph), -sin(ph), 0, sin(ph), cos(ph)}, pr[3], sr[3];
	matmul(R, R2, R);
	for (int i = 0; i < 3; i++) {
		pr[i] = R[3 * i] * p[0] + R[3 * i + 1] * p[1] + R[3 * i + 2] * p[2];
		sr[i] = R[3 * i] * s[0] + R[3 * i + 1] * s[1] + R[3 * i + 2] * s[2];
	}
	msk_wrapres rr;
	msk_wrap_path(&w, 0, pr, sr, &rr);
	near(rr.len, res.len, 1e-15, "sphere: rotated problem, same length");

	/* misses */
	double p2[3] = {-x0, 0.051, 0}, s2[3] = {x0, 0.051, 0};
	msk_wrap_path(&w, 0, p2, s2, &res);
	ok(!res.wrapped && res.why == MSK_WRAPR_MISS, "sphere: line passes above: no wrap");
	near(res.len, 2 * x0, 1e-15, "sphere: no wrap: straight length");
	double p3[3] = {-0.3, 0.01, 0}, s3[3] = {-0.1, 0.01, 0};
	msk_wrap_path(&w, 0, p3, s3, &res);
	ok(!res.wrapped, "sphere: segment stops before the sphere: no wrap");
	double p4[3] = {0.01, 0.01, 0};
	msk_wrap_path(&w, 0, p4, s, &res);
	ok(!res.wrapped && res.why == MSK_WRAPR_INSIDE, "sphere: P inside: no wrap");

	/* quadrant: short side (+y) forbidden -> the long way round */
	w.quad_axis = 1; w.quad_sign = -1;
	msk_wrap_path(&w, 0, p, s, &res);
	double along = r * (2 * PI - 2 * gam - 2 * be);
	ok(res.wrapped, "sphere quadrant -y: wraps");
	near(res.len, 2 * lt + along, 1e-14, "sphere quadrant -y: long way = 2 tangents + r(2pi - 2gamma - 2acos)");
	{
		double ymax = -1;
		for (int i = 0; i < res.npts; i++) ymax = fmax(ymax, res.pts[i][1]);
		ok(ymax < 0, "sphere quadrant -y: whole surface path has y < 0 (max %g)", ymax);
	}
	w.quad_sign = 1;
	msk_wrap_path(&w, 0, p, s, &res);
	near(res.len, 2 * lt + r * (2 * gam - 2 * be), 1e-15, "sphere quadrant +y: the short way");
	msk_wrap_path(&w, 0, p2, s2, &res);
	ok(!res.wrapped, "sphere quadrant: a missing line still does not wrap (OpenSim)");
	w.quad_axis = -1; w.quad_sign = 0;

	/* line through the centre: any great circle, length still exact */
	double p5[3] = {-0.1, 0, 0}, s5[3] = {0.08, 0, 0};
	msk_wrap_path(&w, 0, p5, s5, &res);
	near(res.len, sqrt(0.1 * 0.1 - r * r) + sqrt(0.08 * 0.08 - r * r) +
	     r * (PI - acos(r / 0.1) - acos(r / 0.08)), 1e-15, "sphere: line through the centre");
}

/* ---- cylinder ---- */

/* length of P -> (r,a1,z1) -> helix -> (r,a2,z2) -> S for given heights,
 * with the planar pieces fixed (l1, arc, l2): brute-force minimum over z1, z2 */
static double helix_min(double l1, double arc, double l2, double zp, double zs)
{
	double z1 = zp, z2 = zs, step = 0.01, best;
#define HL(a, b) (hypot(l1, (a) - zp) + hypot(arc, (b) - (a)) + hypot(l2, zs - (b)))
	best = HL(z1, z2);
	while (step > 1e-13) {
		int moved = 0;
		double cand[4][2] = {{z1 + step, z2}, {z1 - step, z2}, {z1, z2 + step}, {z1, z2 - step}};
		for (int i = 0; i < 4; i++) {
			double v = HL(cand[i][0], cand[i][1]);
			if (v < best) { best = v; z1 = cand[i][0]; z2 = cand[i][1]; moved = 1; }
		}
		if (!moved) step *= 0.5;
	}
#undef HL
	return best;
}

static void test_cylinder(void)
{
	double r = 0.03;
	msk_wrap w = mkwrap(MSK_WRAP_CYLINDER, r, 0.2, 0);
	msk_wrapres res;
	double p[3] = {-0.1, 0.01, 0}, s[3] = {0.08, 0.015, 0};
	/* planar: 2D circle closed form (independent derivation) */
	double rp = hypot(p[0], p[1]), rs = hypot(s[0], s[1]);
	double ang = acos((p[0] * s[0] + p[1] * s[1]) / (rp * rs));
	double phi = ang - acos(r / rp) - acos(r / rs);
	double l1 = sqrt(rp * rp - r * r), l2 = sqrt(rs * rs - r * r);
	msk_wrap_path(&w, 0, p, s, &res);
	ok(res.wrapped, "cylinder planar: wraps");
	near(res.arc, r * phi, 1e-15, "cylinder planar: arc = r phi");
	near(res.len, l1 + r * phi + l2, 1e-15, "cylinder planar: tangents + arc");
	ok(res.t1[1] > 0 && res.t2[1] > 0 && fabs(res.t1[2]) < 1e-16, "cylinder planar: touches on the +y side, z = 0");

	/* oblique: helix */
	p[2] = -0.04; s[2] = 0.05;
	msk_wrap_path(&w, 0, p, s, &res);
	double hmin = helix_min(l1, r * phi, l2, p[2], s[2]);
	near(res.len, hmin, 1e-11, "cylinder oblique: length = numerical minimum over tangent heights");
	near(res.len, hypot(l1 + r * phi + l2, s[2] - p[2]), 1e-15, "cylinder oblique: sqrt(H^2 + dz^2)");
	near(res.arc, hypot(r * phi, (s[2] - p[2]) * r * phi / (l1 + r * phi + l2)), 1e-15, "cylinder oblique: helix length");
	{
		double e = 0;
		for (int i = 0; i < res.npts; i++) e = fmax(e, fabs(hypot(res.pts[i][0], res.pts[i][1]) - r));
		ok(e < 1e-15, "cylinder: surface points on the cylinder");
	}
	/* straight parts tangent to the helix: direction P->t1 equals the helix
	 * direction at t1 (unit vectors) */
	{
		double u[3], h[3], n1 = dist(p, res.t1), n2 = dist(res.pts[1], res.t1);
		for (int i = 0; i < 3; i++) { u[i] = (res.t1[i] - p[i]) / n1; h[i] = (res.pts[1][i] - res.t1[i]) / n2; }
		double c = u[0] * h[0] + u[1] * h[1] + u[2] * h[2];
		ok(c > 0.99, "cylinder: P->t1 continues along the helix (cos %.6f, chord of 1/15 arc)", c);
	}

	/* moment arm: cylinder concentric with a joint axis (z) */
	{
		double pp[3] = {-0.12, 0.01, 0}, s0[3] = {0.1, 0.0, 0}, worst = 0;
		int nw = 0;
		for (int k = 0; k <= 20; k++) {
			double th = -0.3 + 0.03 * k, h = 1e-6, L[2];
			for (int j = 0; j < 2; j++) {
				double t = th + (j ? h : -h), ss[3] = {cos(t) * s0[0] - sin(t) * s0[1], sin(t) * s0[0] + cos(t) * s0[1], 0};
				int wr;
				L[j] = len_of(&w, 0, pp, ss, &wr);
				nw += wr;
			}
			worst = fmax(worst, fabs(fabs((L[1] - L[0]) / (2 * h)) - r));
		}
		ok(nw == 42, "moment arm: wrapped over the whole sweep");
		near(worst, 0, 1e-8, "moment arm: |dL/dtheta| = radius (planar)");
	}
	{       /* oblique: dL/dtheta = e_z . (S x u), u = unit(S - t2) */
		double pp[3] = {-0.12, 0.01, -0.05}, s0[3] = {0.1, 0.0, 0.06}, worst = 0;
		int nw = 0;
		for (int k = 0; k <= 10; k++) {
			double th = -0.3 + 0.06 * k, h = 1e-6, L[2];
			for (int j = 0; j < 2; j++) {
				double t = th + (j ? h : -h), ss[3] = {cos(t) * s0[0] - sin(t) * s0[1], sin(t) * s0[0] + cos(t) * s0[1], s0[2]};
				int wr;
				L[j] = len_of(&w, 0, pp, ss, &wr);
				nw += wr;
			}
			double ss[3] = {cos(th) * s0[0] - sin(th) * s0[1], sin(th) * s0[0] + cos(th) * s0[1], s0[2]}, u[3];
			msk_wrap_path(&w, 0, pp, ss, &res);
			double n = dist(ss, res.t2);
			for (int i = 0; i < 3; i++) u[i] = (ss[i] - res.t2[i]) / n;
			double ma = ss[0] * u[1] - ss[1] * u[0];
			worst = fmax(worst, fabs((L[1] - L[0]) / (2 * h) - ma));
		}
		ok(nw == 22, "moment arm oblique: wrapped over the whole sweep");
		near(worst, 0, 1e-8, "moment arm oblique: dL/dtheta = e_z.(S x u) at S");
	}

	/* misses, inside, ends */
	double q1[3] = {-0.1, 0.031, 0}, q2[3] = {0.1, 0.031, 0.05};
	msk_wrap_path(&w, 0, q1, q2, &res);
	ok(!res.wrapped && res.why == MSK_WRAPR_MISS, "cylinder: line passes outside: no wrap");
	double q3[3] = {0.0, 0.02, 0.5};
	msk_wrap_path(&w, 0, q1, q3, &res);
	ok(!res.wrapped && res.why == MSK_WRAPR_INSIDE, "cylinder: point inside the infinite cylinder (beyond the end): no wrap");
	double q4[3] = {-0.1, 0.01, 0.2}, q5[3] = {0.1, 0.01, 0.25};
	msk_wrap_path(&w, 0, q4, q5, &res);
	ok(!res.wrapped && res.why == MSK_WRAPR_ENDS, "cylinder: both tangent points beyond the ends: no wrap (OpenSim)");
	double q6[3] = {-0.1, 0.01, 0.05}, q7[3] = {0.1, 0.01, 0.12};
	msk_wrap_path(&w, 0, q6, q7, &res);
	ok(res.wrapped, "cylinder: one tangent point within the length: wraps");

	/* quadrants */
	double a1[3] = {-0.1, 0.01, 0}, a2[3] = {0.1, 0.01, 0};
	double rho = hypot(0.1, 0.01), gam = atan2(0.1, 0.01), be = acos(r / rho), lt = sqrt(rho * rho - r * r);
	w.quad_axis = 1; w.quad_sign = -1;
	msk_wrap_path(&w, 0, a1, a2, &res);
	near(res.len, 2 * lt + r * (2 * PI - 2 * gam - 2 * be), 1e-14, "cylinder quadrant -y: the long way round");
	ok(res.t1[1] < 0 && res.t2[1] < 0, "cylinder quadrant -y: tangent points at y < 0");
	double b1[3] = {-0.1, 0.05, 0}, b2[3] = {0.1, 0.05, 0};
	double rho2 = hypot(0.1, 0.05), gam2 = atan2(0.1, 0.05), be2 = acos(r / rho2), lt2 = sqrt(rho2 * rho2 - r * r);
	msk_wrap_path(&w, 0, b1, b2, &res);
	ok(res.wrapped, "cylinder quadrant -y: both points at y > 0, line misses: wraps anyway (OpenSim)");
	near(res.len, 2 * lt2 + r * (2 * PI - 2 * gam2 - 2 * be2), 1e-14, "cylinder quadrant -y: forced wrap length");
	double c1[3] = {-0.1, -0.005, 0}, c2[3] = {0.1, 0.05, 0};
	msk_wrap_path(&w, 0, c1, c2, &res);
	ok(res.wrapped && res.t1[1] < 0, "cylinder quadrant -y: points on both sides, line passes on +y: wraps under");
	w.quad_sign = 1;
	msk_wrap_path(&w, 0, b1, b2, &res);
	ok(!res.wrapped, "cylinder quadrant +y: points on the allowed side, line misses: no wrap");
	msk_wrap_path(&w, 0, a1, a2, &res);
	near(res.len, 2 * lt + r * (2 * gam - 2 * be), 1e-15, "cylinder quadrant +y: the short way");
	w.quad_axis = -1; w.quad_sign = 0;
}

/* ---- ellipsoid ---- */

/* Independent taut-string length in the plane z = 0 around the ellipse
 * (x/a)^2 + (y/b)^2 = 1 (a fine polygon), on the side 'side' (+1: left of
 * P->S): support vertices from P and S, then the polygon chain. */
static double poly_taut(double a, double b, const double *p, const double *s, int side)
{
	enum { N = 400000 };
	static double vx[N], vy[N];
	double ex = s[0] - p[0], ey = s[1] - p[1], en = hypot(ex, ey);
	ex /= en; ey /= en;
	int i1 = -1, i2 = -1;
	double b1 = -1e9, b2 = -1e9;
	for (int i = 0; i < N; i++) {
		double t = 2 * PI * i / N;
		vx[i] = a * cos(t); vy[i] = b * sin(t);
		double dx = vx[i] - p[0], dy = vy[i] - p[1];
		double an = atan2(side * (ex * dy - ey * dx), ex * dx + ey * dy);
		if (an > b1) { b1 = an; i1 = i; }
		dx = vx[i] - s[0]; dy = vy[i] - s[1];
		an = atan2(side * (ex * dy - ey * dx), -(ex * dx + ey * dy));
		if (an > b2) { b2 = an; i2 = i; }
	}
	/* walk from i1 to i2 the way that stays on the 'side' */
	double L = hypot(vx[i1] - p[0], vy[i1] - p[1]) + hypot(vx[i2] - s[0], vy[i2] - s[1]);
	int mid = (i1 + ((i2 - i1 + N) % N) / 2) % N, step;
	double mx = vx[mid] - p[0], my = vy[mid] - p[1];
	step = side * (ex * my - ey * mx) > 0 ? 1 : -1;
	for (int i = i1; i != i2; i = (i + step + N) % N) {
		int j = (i + step + N) % N;
		L += hypot(vx[j] - vx[i], vy[j] - vy[i]);
	}
	return L;
}

/* Discretised geodesic: polyline P, x_1..x_n, S with every node outside the
 * ellipsoid, relaxed (node -> midpoint of neighbours, pushed onto the
 * surface along the normal) from the plane path res. */
static int inside_e(const double *a, const double *x)
{
	return x[0] * x[0] / (a[0] * a[0]) + x[1] * x[1] / (a[1] * a[1]) + x[2] * x[2] / (a[2] * a[2]) < 1;
}
static void push_out(const double *a, double *x)
{
	/* closest surface point of an interior point: Newton on t (largest root) */
	double t = 0;
	for (int it = 0; it < 100; it++) {
		double g = -1, dg = 0;
		for (int i = 0; i < 3; i++) {
			double q = a[i] * a[i] + t, rr = a[i] * x[i] / q;
			g += rr * rr; dg -= 2 * rr * rr / q;
		}
		double tn = t - g / dg, amin2 = fmin(a[0] * a[0], fmin(a[1] * a[1], a[2] * a[2]));
		if (tn <= -amin2) tn = 0.5 * (t - amin2);
		if (fabs(tn - t) < 1e-18) { t = tn; break; }
		t = tn;
	}
	for (int i = 0; i < 3; i++) x[i] = a[i] * a[i] * x[i] / (a[i] * a[i] + t);
}
static double geodesic(const double *a, const double *p, const double *s, const msk_wrapres *res, int n)
{
	double (*x)[3] = malloc(sizeof *x * (n + 2));
	/* start: P, points along the plane path, S (parametrised by arc) */
	for (int i = 0; i <= n + 1; i++) {
		double f = (double)i / (n + 1);
		int k = (int)(f * (res->npts - 1));
		if (k >= res->npts - 1) k = res->npts - 2;
		double g = f * (res->npts - 1) - k;
		for (int j = 0; j < 3; j++) x[i][j] = res->pts[k][j] + g * (res->pts[k + 1][j] - res->pts[k][j]);
	}
	memcpy(x[0], p, sizeof x[0]);
	memcpy(x[n + 1], s, sizeof x[0]);
	/* nodes spread over P..S; relaxation redistributes them */
	for (int sweep = 0; sweep < 400000; sweep++) {
		double ch = 0;
		for (int i = 1; i <= n; i++) {
			double m[3];
			for (int j = 0; j < 3; j++) m[j] = 0.5 * (x[i - 1][j] + x[i + 1][j]);
			if (inside_e(a, m)) push_out(a, m);
			ch = fmax(ch, dist(m, x[i]));
			memcpy(x[i], m, sizeof m);
		}
		if (ch < 1e-15) break;
	}
	double L = 0;
	for (int i = 0; i <= n; i++) L += dist(x[i], x[i + 1]);
	free(x);
	return L;
}

static void test_ellipsoid(void)
{
	msk_wrapres res, rs;
	int bad = 0, n = 0;
	/* equal radii: the sphere result, all three methods */
	{
		double r = 0.04;
		msk_wrap e = mkwrap(MSK_WRAP_ELLIPSOID, r, r, r), sp = mkwrap(MSK_WRAP_SPHERE, r, 0, 0);
		double worst = 0;
		for (int k = 0; k < 300; k++) {
			double p[3], s[3];
			for (int i = 0; i < 3; i++) { p[i] = 0.2 * (urand() - 0.5); s[i] = -p[i] + 0.06 * (urand() - 0.5); }
			for (int m = 0; m < 3; m++) {
				msk_wrap_path(&e, m, p, s, &res);
				msk_wrap_path(&sp, 0, p, s, &rs);
				if (res.wrapped != rs.wrapped) { bad++; continue; }
				if (res.wrapped) {
					n++;
					worst = fmax(worst, fabs(res.len - rs.len));
					worst = fmax(worst, dist(res.t1, rs.t1));
					worst = fmax(worst, dist(res.t2, rs.t2));
				}
			}
		}
		ok(bad == 0 && n > 300, "ellipsoid a=b=c: same wrap decision as the sphere (%d wrapped cases)", n);
		near(worst, 0, 1e-12, "ellipsoid a=b=c: length and tangent points = sphere (all methods)");
	}

	double a[3] = {0.03, 0.05, 0.02};
	msk_wrap e = mkwrap(MSK_WRAP_ELLIPSOID, a[0], a[1], a[2]);
	msk_wrap sin_ = mkwrap(MSK_WRAP_SPHERE, 0.02, 0, 0), sout = mkwrap(MSK_WRAP_SPHERE, 0.05, 0, 0);
	/* bounds: >= straight, >= around the inscribed sphere */
	{
		int nw = 0, fail = 0;
		for (int k = 0; k < 400; k++) {
			double p[3], s[3];
			for (int i = 0; i < 3; i++) { p[i] = 0.24 * (urand() - 0.5); s[i] = -p[i] + 0.08 * (urand() - 0.5); }
			for (int m = 0; m < 3; m++) {
				if (msk_wrap_path(&e, m, p, s, &res) < 0 || !res.wrapped) continue;
				nw++;
				double li = len_of(&sin_, 0, p, s, NULL);
				if (!(res.len >= dist(p, s) - 1e-15 && res.len >= li - 1e-15 && isfinite(res.len))) fail++;
			}
		}
		ok(nw > 200 && fail == 0, "ellipsoid: length >= straight and >= inscribed sphere (%d cases, %d fail)", nw, fail);
	}
	/* plane y = 0 (a principal plane normal to the largest radius, so that
	 * OpenSim's c1 stays in it): <= circumscribed sphere; = polygon hull */
	{
		int nw = 0, fail = 0;
		double worst = 0;
		for (int k = 0; k < 12; k++) {
			double t = 2 * PI * urand(), rp = 0.04 + 0.08 * urand(), rs2 = 0.04 + 0.08 * urand();
			double t2 = t + PI + 0.8 * (urand() - 0.5);
			double p[3] = {rp * cos(t), 0, rp * sin(t)}, s[3] = {rs2 * cos(t2), 0, rs2 * sin(t2)};
			if (msk_wrap_path(&e, 0, p, s, &res) < 0 || !res.wrapped) continue;
			nw++;
			double lo = len_of(&sout, 0, p, s, NULL);
			if (!(res.len <= lo + 1e-15)) fail++;
			double p2[2] = {p[0], p[2]}, s2[2] = {s[0], s[2]};
			double ex = s2[0] - p2[0], ey = s2[1] - p2[1];
			int side = ex * (res.t1[2] - p2[1]) - ey * (res.t1[0] - p2[0]) > 0 ? 1 : -1;
			double lp = poly_taut(a[0], a[2], p2, s2, side);
			worst = fmax(worst, fabs(res.len - lp));
			if (fabs(res.t1[1]) > 1e-15 || fabs(res.t2[1]) > 1e-15) fail++;
		}
		ok(nw >= 8 && fail == 0, "ellipsoid y=0 plane: path in the plane, <= circumscribed sphere (%d cases)", nw);
		near(worst, 0, 1e-9, "ellipsoid y=0 plane: length = brute-force polygon taut string");
	}
	/* against a discretised geodesic (Richardson-extrapolated) */
	{
		double p[3] = {-0.07, 0.03, 0.025}, s[3] = {0.06, -0.01, -0.02};
		msk_wrap_path(&e, 0, p, s, &res);
		double g1 = geodesic(a, p, s, &res, 60), g2 = geodesic(a, p, s, &res, 120);
		double g = g2 + (g2 - g1) / 3;
		printf("# ellipsoid oblique: plane path %.9f m, geodesic %.9f m (N=60 %.9f, N=120 %.9f), excess %.3g m\n",
		       res.len, g, g1, g2, res.len - g);
		ok(res.wrapped && res.len >= g - 1e-7 && res.len - g < 0.02 * res.len,
		   "ellipsoid oblique: plane path >= geodesic, within 2%%");
		double p2[3] = {-0.07, 0, 0.012}, s2[3] = {0.06, 0, -0.01};
		msk_wrap_path(&e, 0, p2, s2, &res);
		g1 = geodesic(a, p2, s2, &res, 60); g2 = geodesic(a, p2, s2, &res, 120);
		g = g2 + (g2 - g1) / 3;
		printf("# ellipsoid principal plane: plane path %.9f m, geodesic %.9f m\n", res.len, g);
		near(res.len, g, 1e-6, "ellipsoid in a principal plane: plane path = geodesic");
	}
	/* misses and inside */
	{
		double p[3] = {-0.1, 0.051, 0}, s[3] = {0.1, 0.051, 0};
		msk_wrap_path(&e, 0, p, s, &res);
		ok(!res.wrapped && res.why == MSK_WRAPR_MISS, "ellipsoid: line misses: no wrap");
		double q[3] = {0.0, 0.0, 0.019};
		msk_wrap_path(&e, 0, p, q, &res);
		ok(!res.wrapped && res.why == MSK_WRAPR_INSIDE, "ellipsoid: S inside: no wrap");
	}
	/* quadrant, line nearly along z passing on the +y side */
	{
		msk_wrap eq = mkwrap(MSK_WRAP_ELLIPSOID, 0.03, 0.02, 0.06);
		double p[3] = {0.004, 0.01, -0.1}, s[3] = {-0.005, 0.008, 0.1};
		msk_wrapres r0, r1, r2;
		msk_wrap_path(&eq, 0, p, s, &r0);
		eq.quad_axis = 1; eq.quad_sign = -1;
		msk_wrap_path(&eq, 0, p, s, &r1);
		eq.quad_sign = 1;
		msk_wrap_path(&eq, 0, p, s, &r2);
		double ymax = -1, ymin = 1;
		for (int i = 0; i < r1.npts; i++) ymax = fmax(ymax, r1.pts[i][1]);
		for (int i = 0; i < r0.npts; i++) ymin = fmin(ymin, r0.pts[i][1]);
		ok(r0.wrapped && ymin > 0, "ellipsoid: unconstrained wraps over +y");
		ok(r1.wrapped && ymax <= 1e-12 && r1.len > r0.len, "ellipsoid quadrant -y: wraps under (y <= 0), longer");
		near(r2.len, r0.len, 1e-15, "ellipsoid quadrant +y: as unconstrained");
	}
}

/* ---- continuity at the start of wrapping ---- */
static void sweep(const char *name, const msk_wrap *w, const double *p, const double *s0, const double *ds)
{
	/* find the transition by bisection on the wrap flag */
	double lo = 0, hi = 1, s[3];
	int wlo, whi;
#define AT(t) (s[0] = s0[0] + (t) * ds[0], s[1] = s0[1] + (t) * ds[1], s[2] = s0[2] + (t) * ds[2])
	AT(lo); len_of(w, 0, p, s, &wlo);
	AT(hi); len_of(w, 0, p, s, &whi);
	ok(wlo != whi, "%s: sweep crosses the wrap transition", name);
	for (int i = 0; i < 60; i++) {
		double m = 0.5 * (lo + hi);
		int wm;
		AT(m); len_of(w, 0, p, s, &wm);
		if (wm == wlo) lo = m; else hi = m;
	}
	double t0 = 0.5 * (lo + hi), dn = norm3_(ds), kink[2] = {0, 0}, jump, l0, lm, lp, hs[2] = {1e-5, 1e-7};
	for (int k = 0; k < 2; k++) {
		double h = hs[k] / dn;
		AT(t0); l0 = len_of(w, 0, p, s, NULL);
		AT(t0 - h); lm = len_of(w, 0, p, s, NULL);
		AT(t0 + h); lp = len_of(w, 0, p, s, NULL);
		kink[k] = fabs((lp - l0) - (l0 - lm)) / hs[k];
	}
	/* straight length at the transition */
	AT(t0);
	jump = fabs(len_of(w, 0, p, s, NULL) - dist(p, s));
	near(jump, 0, 1e-12, "%s: wrapped length = straight length at the transition", name);
	/* derivative jump across the transition: -> 0 as h -> 0 (like sqrt(h)) */
	ok(kink[1] < 0.2 * kink[0] && kink[1] < 1e-3,
	   "%s: no kink: one-sided slopes differ by %.2g (h=1e-5 m), %.2g (h=1e-7 m)", name, kink[0], kink[1]);
	/* no jump anywhere on a fine sweep: |dL| <= |ds| */
	{
		double prev = 0, prevd = 0, worst = 0, d2 = 0, h = 1e-4 / dn;
		for (int i = -200; i <= 200; i++) {
			AT(t0 + i * h);
			double l = len_of(w, 0, p, s, NULL);
			if (i > -200) worst = fmax(worst, fabs(l - prev) / (h * dn));
			if (i > -199) d2 = fmax(d2, fabs((l - prev) - prevd));
			prevd = l - prev;
			prev = l;
		}
		ok(worst <= 1 + 1e-6, "%s: |dL/ds| <= 1 over a +-2 cm sweep (max %.6f)", name, worst);
		ok(d2 < 1e-6, "%s: second differences (0.1 mm steps) < 1 um: no jump (max %.2g m)", name, d2);
	}
#undef AT
}

static void test_continuity(void)
{
	msk_wrap sp = mkwrap(MSK_WRAP_SPHERE, 0.05, 0, 0);
	msk_wrap cy = mkwrap(MSK_WRAP_CYLINDER, 0.03, 0.3, 0);
	msk_wrap el = mkwrap(MSK_WRAP_ELLIPSOID, 0.03, 0.05, 0.02);
	double p[3] = {-0.15, 0.02, 0.01}, s0[3] = {0.15, 0.09, -0.01}, ds[3] = {0, -0.1, 0.002};
	sweep("sphere", &sp, p, s0, ds);
	double pc[3] = {-0.15, 0.01, -0.05}, sc0[3] = {0.12, 0.08, 0.06}, dsc[3] = {0, -0.08, 0.01};
	sweep("cylinder", &cy, pc, sc0, dsc);
	double pe[3] = {-0.1, 0.02, 0.01}, se0[3] = {0.1, 0.12, -0.01}, dse[3] = {0, -0.12, 0.004};
	sweep("ellipsoid", &el, pe, se0, dse);
	double pe2[3] = {-0.03, 0.06, -0.1}, se2[3] = {0.05, 0.06, 0.1}, dse2[3] = {0.0, -0.05, 0.0};
	sweep("ellipsoid (along z, Frans)", &el, pe2, se2, dse2);
}

/* ---- points on the surface ---- */
static void test_surface(void)
{
	msk_wrapres res;
	double a[3] = {0.022193, 0.12445, 0.032149};    /* AMmid_at_femshaft_r */
	msk_wrap e = mkwrap(MSK_WRAP_ELLIPSOID, a[0], a[1], a[2]);
	double u = 0.4, v = -0.3;
	double p[3] = {a[0] * cos(u) * cos(v), a[1] * sin(v), a[2] * sin(u) * cos(v)};
	double s[3] = {-0.06, -0.12, -0.01}, s2[3] = {0.1, 0.05, 0.08};
	for (int m = 0; m < 3; m++) {
		int r = msk_wrap_path(&e, m, p, s, &res);
		ok(r == 0 && res.wrapped && isfinite(res.len) && isfinite(res.arc),
		   "surface point, method %d: wraps, finite (len %.9f)", m, res.len);
		ok(res.len >= dist(p, s) && dist(res.t1, p) < 1e-6, "surface point, method %d: t1 at P, len >= straight", m);
		/* the same point moved 1e-7 m outwards: nearly the same length */
		double pn[3], g = 0, gr[3];
		for (int i = 0; i < 3; i++) { gr[i] = p[i] / (a[i] * a[i]); g += gr[i] * gr[i]; }
		for (int i = 0; i < 3; i++) pn[i] = p[i] + 1e-7 * gr[i] / sqrt(g);
		msk_wrapres r2;
		msk_wrap_path(&e, m, pn, s, &r2);
		near(r2.len, res.len, 2e-7, "surface point, method %d: continuous with a point just outside", m);
	}
	msk_wrap_path(&e, 0, p, s2, &res);
	ok(!res.wrapped && isfinite(res.len), "surface point, segment leaving the surface: no wrap");
	/* Arnold 2010 addmagMid_r: its femoral point lies on AMmid_at_femshaft_r
	 * (0.7 um outside: the tangent point is within sqrt(2 h R) = 0.2 mm)
	 * (OpenSim 4.6 gives NaN).  Point and pelvis point (default pose) taken
	 * to the wrap frame from the model file's numbers. */
	{
		msk_wrap am = mkwrap(MSK_WRAP_ELLIPSOID, 0.022193, 0.12445, 0.032149);
		double pf[3] = {-0.0212843767, 0.0019029523, 0.0090953472};   /* femur point */
		double pp[3];
		{       /* pelvis point -0.05209733 -0.11945979 0.02823505, hip at
			 * -0.055675 -0.077651 0.076434, weld femur->shaft_axis, wrap pose */
			msk_wrap weld = mkwrap(MSK_WRAP_SPHERE, 1, 0, 0);
			double R[9], o[3], x[3] = {-0.05209733 + 0.055675, -0.11945979 + 0.077651, 0.02823505 - 0.076434}, y[3], d[3];
			weld.trans[0] = -0.015836; weld.trans[1] = -0.035696; weld.trans[2] = 0.036038;
			weld.rot[0] = 0.1117; weld.rot[2] = 0.036652;
			am.trans[0] = 0.034846; am.trans[1] = -0.13316; am.rot[2] = 0.087266;
			msk_wrap_frame(&weld, R, o);
			for (int i = 0; i < 3; i++) d[i] = x[i] - o[i];
			for (int i = 0; i < 3; i++) y[i] = R[i] * d[0] + R[3 + i] * d[1] + R[6 + i] * d[2];
			msk_wrap_frame(&am, R, o);
			for (int i = 0; i < 3; i++) d[i] = y[i] - o[i];
			for (int i = 0; i < 3; i++) pp[i] = R[i] * d[0] + R[3 + i] * d[1] + R[6 + i] * d[2];
		}
		double ee = -1;
		for (int i = 0; i < 3; i++) ee += pf[i] * pf[i] / (am.dim[i] * am.dim[i]);
		ok(fabs(ee) < 1e-4, "Arnold AMmid femoral point: on the ellipsoid within OpenSim's band (e = %.2g)", ee);
		for (int m = 0; m < 3; m++) {
			msk_wrap_path(&am, m, pp, pf, &res);
			ok(res.wrapped && isfinite(res.len) && res.len >= dist(pp, pf) && dist(res.t2, pf) < 5e-4,
			   "Arnold AMmid, method %d: finite, wraps from the attachment (len %.9f, straight %.9f)",
			   m, res.len, dist(pp, pf));
		}
	}
	/* sphere and cylinder */
	msk_wrap sp = mkwrap(MSK_WRAP_SPHERE, 0.05, 0, 0), cy = mkwrap(MSK_WRAP_CYLINDER, 0.05, 0.2, 0);
	double q[3] = {0.05 * cos(2.0), 0.05 * sin(2.0), 0}, t[3] = {0.1, -0.02, 0.01};
	msk_wrap_path(&sp, 0, q, t, &res);
	ok(res.wrapped && isfinite(res.len) && dist(res.t1, q) < 1e-12, "sphere: surface point wraps from itself");
	msk_wrap_path(&cy, 0, q, t, &res);
	ok(res.wrapped && isfinite(res.len) && dist(res.t1, q) < 1e-12, "cylinder: surface point wraps from itself");
}

/* ---- OpenSim's fan in closed form, and mandatory wraps ---- */
static void test_fan_and_mandatory(void)
{
	/* the Euler-Maclaurin fan sum against OpenSim's 298 samples */
	int nw = 0, nfan = 0;
	double worstL = 0, worstT = 0;
	for (int k = 0; k < 3000; k++) {
		msk_wrap e = mkwrap(MSK_WRAP_ELLIPSOID, 0.02 + 0.07 * urand(), 0.02 + 0.07 * urand(), 0.02 + 0.07 * urand());
		double p[3], s[3], d[3];
		msk_wrapres r, rs;
		for (int i = 0; i < 3; i++) { p[i] = 0.4 * (urand() - 0.5); s[i] = -p[i] * (0.3 + urand()) + 0.1 * (urand() - 0.5); }
		if (k % 3 == 0) { e.quad_axis = k % 2; e.quad_sign = k % 4 ? 1 : -1; }
		msk_wrap_path(&e, MSK_WRAP_HYBRID, p, s, &r);
		msk_wrap_path(&e, MSK_WRAP_HYBRID | MSK_WRAP_SAMPLED, p, s, &rs);
		if (r.wrapped != rs.wrapped) { worstL = INFINITY; continue; }
		if (!r.wrapped) continue;
		nw++;
		for (int i = 0; i < 3; i++) d[i] = fabs(s[i] - p[i]);
		if (fmax(d[0], fmax(d[1], d[2])) < 0.9 * norm3_(d)) nfan++;   /* fan weight > 0 */
		worstL = fmax(worstL, fabs(r.len - rs.len));
		worstT = fmax(worstT, fmax(dist(r.t1, rs.t1), dist(r.t2, rs.t2)));
	}
	ok(nw > 2000 && nfan > 1000, "fan: %d random wraps (%d with the fan)", nw, nfan);
	near(worstL, 0, 1e-9, "fan in closed form: length = OpenSim's sampled fan's");
	near(worstT, 0, 1e-8, "fan in closed form: tangent points = OpenSim's sampled fan's");

	/* OpenSim's return codes: ellipsoid always mandatoryWrap; sphere
	 * "wrapped" unless constrained; cylinder mandatory when it crosses */
	msk_wrapres r;
	msk_wrap e = mkwrap(MSK_WRAP_ELLIPSOID, 0.03, 0.05, 0.02), sp = mkwrap(MSK_WRAP_SPHERE, 0.05, 0, 0);
	msk_wrap cy = mkwrap(MSK_WRAP_CYLINDER, 0.03, 0.3, 0);
	double p[3] = {-0.1, 0.01, 0.005}, s[3] = {0.1, -0.01, 0.0};
	msk_wrap_path(&e, 0, p, s, &r);
	ok(r.wrapped && r.mandatory, "ellipsoid crossing: mandatory wrap (OpenSim's mandatoryWrap)");
	msk_wrap_path(&sp, 0, p, s, &r);
	ok(r.wrapped && !r.mandatory, "unconstrained sphere crossing: wrapped, not mandatory");
	sp.quad_axis = 1; sp.quad_sign = 1;
	msk_wrap_path(&sp, 0, p, s, &r);
	ok(r.wrapped && r.mandatory, "sphere with quadrant +y, P on +y: mandatory");
	msk_wrap_path(&cy, 0, p, s, &r);
	ok(r.wrapped && r.mandatory, "unconstrained cylinder crossing: mandatory");
	double pm[3] = {-0.1, 0.05, 0}, sm[3] = {0.1, 0.05, 0};
	msk_wrap_path(&e, 0, pm, sm, &r);
	ok(!r.wrapped && !r.mandatory, "ellipsoid missed: neither wrapped nor mandatory");
	/* c1 on the big cap with a quadrant: the wrap goes round the allowed
	 * side although the other side is much shorter (OpenSim's far-side wrap) */
	{
		msk_wrap eq = mkwrap(MSK_WRAP_ELLIPSOID, 0.03, 0.04, 0.05);
		double pq[3] = {-0.1, -0.03, 0.0}, sq[3] = {0.1, -0.03, 0.0};
		msk_wrapres r0;
		msk_wrap_path(&eq, 0, pq, sq, &r0);
		eq.quad_axis = 1; eq.quad_sign = 1;
		msk_wrap_path(&eq, 0, pq, sq, &r);
		double ymin = 1;
		for (int i = 0; i < r.npts; i++) ymin = fmin(ymin, r.pts[i][1]);
		ok(r0.wrapped && r.wrapped && r.len > r0.len + 0.03 && ymin > -0.03,
		   "quadrant +y, line through the -y cap: wraps over +y (%.4f m vs %.4f m)", r.len, r0.len);
	}
}

static void test_args(void)
{
	msk_wrapres res;
	double p[3] = {-1, 0, 0}, s[3] = {1, 0, 0};
	msk_wrap w = mkwrap(MSK_WRAP_SPHERE, 0.1, 0, 0);
	ok(msk_wrap_path(NULL, 0, p, s, &res) == MSK_EINVAL, "NULL wrap: MSK_EINVAL");
	ok(msk_wrap_path(&w, 7, p, s, &res) == MSK_EINVAL, "bad method: MSK_EINVAL");
	w.dim[0] = -1;
	ok(msk_wrap_path(&w, 0, p, s, &res) == MSK_EINVAL, "negative radius: MSK_EINVAL");
	w = mkwrap(MSK_WRAP_TORUS, 0.1, 0.2, 0);
	ok(msk_wrap_path(&w, 0, p, s, &res) == MSK_EUNSUP, "torus: MSK_EUNSUP");
	w = mkwrap(MSK_WRAP_SPHERE, 0.1, 0, 0);
	w.active = 0;
	ok(msk_wrap_path(&w, 0, p, s, &res) == 0 && !res.wrapped && res.why == MSK_WRAPR_OFF && res.len == 2,
	   "inactive: no wrap, straight length");
	double nanp[3] = {NAN, 0, 0};
	w.active = 1;
	ok(msk_wrap_path(&w, 0, nanp, s, &res) == MSK_EINVAL, "NaN point: MSK_EINVAL");
}

static void bench(void)
{
	struct { const char *name; msk_wrap w; int m; double p[3], s[3]; } c[] = {
		{"sphere", mkwrap(MSK_WRAP_SPHERE, 0.05, 0, 0), 0, {-0.12, 0.02, 0.01}, {0.11, 0.015, -0.02}},
		{"cylinder", mkwrap(MSK_WRAP_CYLINDER, 0.03, 0.2, 0), 0, {-0.1, 0.01, -0.04}, {0.08, 0.015, 0.05}},
		{"ellipsoid hybrid (fan)", mkwrap(MSK_WRAP_ELLIPSOID, 0.03, 0.05, 0.02), 0, {-0.06, -0.05, 0.03}, {0.06, 0.06, -0.03}},
		{"ellipsoid hybrid (Frans)", mkwrap(MSK_WRAP_ELLIPSOID, 0.03, 0.05, 0.02), 0, {-0.01, 0.06, 0.005}, {0.012, -0.07, -0.004}},
		{"ellipsoid midpoint", mkwrap(MSK_WRAP_ELLIPSOID, 0.03, 0.05, 0.02), 1, {-0.07, 0.03, 0.025}, {0.06, -0.01, -0.02}},
		{"ellipsoid miss", mkwrap(MSK_WRAP_ELLIPSOID, 0.03, 0.05, 0.02), 0, {-0.07, 0.06, 0.025}, {0.06, 0.06, -0.02}},
	};
	for (unsigned k = 0; k < sizeof c / sizeof *c; k++) {
		msk_wrapres res;
		int n = 2000, wr = 0;
		struct timespec t0, t1;
		double acc = 0;
		clock_gettime(CLOCK_MONOTONIC, &t0);
		for (int i = 0; i < n; i++) {
			c[k].s[2] += 1e-9;
			msk_wrap_path(&c[k].w, c[k].m, c[k].p, c[k].s, &res);
			acc += res.len;
			wr += res.wrapped;
		}
		clock_gettime(CLOCK_MONOTONIC, &t1);
		double ns = ((t1.tv_sec - t0.tv_sec) * 1e9 + (t1.tv_nsec - t0.tv_nsec)) / n;
		printf("# speed %-26s %9.0f ns/call (wrapped %d/%d, sum %.6g)\n", c[k].name, ns, wr, n, acc);
	}
}

/* ---- the fast paths: frame cache, long elliptic arcs, surface points ---- */
static void rot_closed(const double *a, double *R)      /* Rx(a0) Ry(a1) Rz(a2) */
{
	double X[9] = {1, 0, 0, 0, cos(a[0]), -sin(a[0]), 0, sin(a[0]), cos(a[0])};
	double Y[9] = {cos(a[1]), 0, sin(a[1]), 0, 1, 0, -sin(a[1]), 0, cos(a[1])};
	double Z[9] = {cos(a[2]), -sin(a[2]), 0, sin(a[2]), cos(a[2]), 0, 0, 0, 1};
	matmul(R, X, Y);
	matmul(R, R, Z);
}

/* int of sqrt(a^2 sin^2 t + b^2 cos^2 t) over [t0, t1], Simpson */
static double ell_arc_num(double a, double b, double t0, double t1)
{
	int n = 20000;
	double h = (t1 - t0) / n, sum = 0;
	for (int i = 0; i <= n; i++) {
		double t = t0 + i * h, f = sqrt(a * a * sin(t) * sin(t) + b * b * cos(t) * cos(t));
		sum += f * (i == 0 || i == n ? 1 : (i & 1) ? 4 : 2);
	}
	return fabs(sum * h / 3);
}

static void test_fastpaths(void)
{
	/* the frame of an object whose angles change must follow them */
	{
		msk_wrap ws[20];
		double R[9], o[3], Rc[9], e = 0;
		for (int k = 0; k < 20; k++) {
			ws[k] = mkwrap(MSK_WRAP_ELLIPSOID, 0.05, 0.03, 0.04);
			ws[k].rot[0] = 0.1 * k; ws[k].rot[1] = -0.05 * k; ws[k].rot[2] = 0.3;
		}
		for (int pass = 0; pass < 3; pass++)
			for (int k = 0; k < 20; k++) {
				if (pass == 2) ws[k].rot[2] = -0.7 + 0.01 * k;   /* same objects, new angles */
				msk_wrap_frame(&ws[k], R, o);
				rot_closed(ws[k].rot, Rc);
				for (int i = 0; i < 9; i++) e = fmax(e, fabs(R[i] - Rc[i]));
			}
		near(e, 0, 1e-15, "frame: Rx Ry Rz of the current angles, objects re-used and changed");
	}
	/* ellipse section z = 0, the long way round (quadrant +y) and the short
	 * way: arc = numerical arc length between the tangent points, which are
	 * tangent (P - t1 parallel to the ellipse's tangent there) */
	{
		double a = 0.05, b = 0.03;
		msk_wrap e = mkwrap(MSK_WRAP_ELLIPSOID, a, b, 0.04);
		double p[3] = {0.045, -0.02, 0}, s[3] = {-0.046, -0.021, 0};
		for (int side = 0; side < 2; side++) {
			msk_wrapres r;
			e.quad_axis = side ? 1 : -1; e.quad_sign = side ? 1 : 0;
			msk_wrap_path(&e, MSK_WRAP_HYBRID, p, s, &r);
			double t1 = atan2(r.t1[1] / b, r.t1[0] / a), t2 = atan2(r.t2[1] / b, r.t2[0] / a);
			double zmax = 0;
			for (int i = 0; i < r.npts; i++) zmax = fmax(zmax, fabs(r.pts[i][2]));
			if (side) { if (t2 < t1) t2 += 2 * PI; }      /* counter-clockwise over +y */
			else { if (t2 > t1) t2 -= 2 * PI; }           /* clockwise under -y */
			double want = ell_arc_num(a, b, t1, t2);
			double tg1[2] = {-a * sin(t1), b * cos(t1)}, tg2[2] = {-a * sin(t2), b * cos(t2)};
			double c1 = ((p[0] - r.t1[0]) * tg1[1] - (p[1] - r.t1[1]) * tg1[0]) / (dist(p, r.t1) * hypot(tg1[0], tg1[1]));
			double c2 = ((s[0] - r.t2[0]) * tg2[1] - (s[1] - r.t2[1]) * tg2[0]) / (dist(s, r.t2) * hypot(tg2[0], tg2[1]));
			ok(r.wrapped && zmax < 1e-12 && fabs(t2 - t1) > (side ? PI : 0.1),
			   "ellipse section, %s: wraps in the plane z = 0 over %.3f rad", side ? "long way (+y)" : "short way", fabs(t2 - t1));
			near(r.arc, want, 1e-12, "ellipse section, %s: arc = numerical arc length", side ? "long way" : "short way");
			near(fabs(c1) + fabs(c2), 0, 1e-9, "ellipse section, %s: P-t1 and t2-S tangent", side ? "long way" : "short way");
			near(r.len, dist(p, r.t1) + want + dist(r.t2, s), 1e-12, "ellipse section, %s: length", side ? "long way" : "short way");
		}
	}
	/* surface points (inner ones by rotation) on the surface, evenly spaced */
	{
		double worst = 0, spread = 0;
		int nw = 0;
		for (int k = 0; k < 400; k++) {
			msk_wrap e = mkwrap(MSK_WRAP_ELLIPSOID, 0.02 + 0.04 * urand(), 0.02 + 0.04 * urand(), 0.02 + 0.04 * urand());
			double p[3], s[3];
			msk_wrapres r;
			for (int i = 0; i < 3; i++) { p[i] = 0.2 * (urand() - 0.5); s[i] = -p[i] + 0.04 * (urand() - 0.5); }
			if (norm3_(p) < 0.07 || norm3_(s) < 0.07) continue;
			msk_wrap_path(&e, MSK_WRAP_HYBRID, p, s, &r);
			if (!r.wrapped || r.npts < 3) continue;
			nw++;
			double dmin = INFINITY, dmax = 0;
			for (int i = 0; i < r.npts; i++) {
				double q = 0;
				for (int j = 0; j < 3; j++) q += r.pts[i][j] * r.pts[i][j] / (e.dim[j] * e.dim[j]);
				worst = fmax(worst, fabs(q - 1));
				if (i) { double d = dist(r.pts[i], r.pts[i - 1]); dmin = fmin(dmin, d); dmax = fmax(dmax, d); }
			}
			spread = fmax(spread, dmax / dmin);
		}
		ok(nw > 100, "ellipsoid surface points: %d random wraps", nw);
		near(worst, 0, 1e-12, "ellipsoid surface points: on the surface");
		ok(spread < 4, "ellipsoid surface points: steps between neighbours within a factor %.2f", spread);
	}
}

int main(void)
{
	test_frame();
	test_sphere();
	test_cylinder();
	test_ellipsoid();
	test_continuity();
	test_surface();
	test_fan_and_mandatory();
	test_fastpaths();
	test_args();
	bench();
	return tap_done();
}
