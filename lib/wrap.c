/* SPDX-License-Identifier: BSD-2-Clause */
/*
 * wrap.c -- a straight path segment over a wrap surface (sphere, cylinder,
 * ellipsoid), with OpenSim's decisions and closed-form geometry.
 *
 * Frame: all work is done in the wrap object's own frame (centre at the
 * origin, cylinder axis = z, ellipsoid axes = x y z).
 *
 * Sphere.  The shortest path from P to S around a ball lies in the plane
 * through the centre, P and S (a great circle).  In that plane the problem
 * is a circle: tangent segments of length sqrt(|P|^2-r^2) and an arc r*phi.
 *
 * Cylinder.  The shortest path is a helix: unrolling the cylinder (and the
 * two planes tangent to it that hold the straight parts) maps the whole path
 * to one straight line whose horizontal extent is the planar tangent-arc-
 * tangent length H and whose vertical extent is dz = zS - zP, so
 *   L = sqrt(H^2 + dz^2)
 * and the tangent points sit at the heights that split dz in the ratio of
 * the pieces of H.  OpenSim reaches the same helix iteratively (to 1 degree
 * of tangency); the closed form is exact and smooth.
 *
 * Ellipsoid.  Users compare muscle lengths with OpenSim, and the models'
 * wrap ellipsoids were fitted with OpenSim's algorithm, so the path follows
 * OpenSim's construction rather than a true geodesic: a "wrapping plane"
 * through P, S and a surface point c1 (chosen by the hybrid, midpoint or
 * axial method, below), and in that plane the taut string around the
 * elliptical section.  Where OpenSim iterates (Levenberg-Marquardt tangent
 * points, a 1 mm polyline for the arc), this code is exact: the section is
 * mapped affinely onto the unit circle, where tangency (an affine
 * invariant) has the closed form of the circle, and the arc length is an
 * incomplete elliptic integral of the second kind (Carlson's RF, RD).
 * The plane-constrained path is a little longer than the geodesic (see the
 * unit test, which measures the difference against a discretised geodesic).
 *
 * The c1 choice follows OpenSim's WrapEllipsoid (constants and blending
 * included, since the plane, and so the length, depends on it at first
 * order): the chord r1-r2 where P-S crosses the ellipsoid; "Frans": where
 * the chord crosses the principal plane most normal to it, the closest point
 * of that elliptical section; "fan": the mean direction from 298 chord
 * points to their closest surface points; hybrid blends the two by how
 * axis-parallel the segment is; a quadrant mirrors c1 onto the allowed side.
 * The fan's 298-sample sum is evaluated in closed form (Euler-Maclaurin over
 * its smooth pieces, below), ~5 us instead of ~29 us, the same within 1e-9.
 * Which tangent points and which arc follow OpenSim too (see wrap_ellipsoid):
 * the tangent points nearest c1, the arc subtending less than pi at OpenSim's
 * a0, the far side with a quadrant when that arc runs the wrong way.  The
 * arc length is exact, where OpenSim sums a 1 mm polyline (a few um shorter).
 * An ellipsoid wrap is OpenSim's "mandatoryWrap" (msk_wrapres.mandatory).
 *
 * Why not libccd: the segment-versus-sphere/cylinder/ellipsoid test is one
 * quadratic (exact, a few ns), while GJK/MPR iterate to a tolerance and need
 * support functions and a margin; and the decision must reproduce OpenSim's
 * tests exactly (crossing parameters in (0,1)), which the quadratic gives.
 *
 * msk's lifting rule (MSK_WRAP_LIFT, ellipsoids; lib/path.c passes it for
 * model.tsv wrap_segments all, never for imported models): an end point
 * inside the object is moved to its closest surface point first, instead of
 * OpenSim's "inside: no wrap" (whose length jumps where the point crosses
 * the surface).  And MSK_WRAP_CONT (ellipsoids without a quadrant, same
 * models): where the Frans point's sv lies inside the evolute of its
 * section, the path over the other closest-point branch too, and the
 * shorter of the two (OpenSim's side jumps where sv crosses the section's
 * major axis: glmax2 of the default model, up to -0.98 mm); and the fan as
 * the integral of its blades over the samples' cells, cut where the chord
 * crosses the medial disk (fan_cont), where OpenSim's sum steps by one
 * blade whenever that crossing passes a sample (addmagMid/addmagProx of the
 * default model, 3-10 um).
 *
 * Continuity: where the straight segment starts to touch the object the
 * wrapped length equals the straight length and the extra length grows like
 * depth^(3/2), so length and its first derivative are continuous (checked by
 * the unit test).  OpenSim's own discontinuities are kept on purpose where
 * they are part of its semantics (cylinder ends, quadrant switching).
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "msk.h"

#define TWO_PI (2.0 * MSK_PI)

/* OpenSim WrapEllipsoid constants */
#define MU_BLEND_MIN 0.7073
#define MU_BLEND_MAX 0.9
#define NUM_FAN_SAMPLES 300
#define SV_BOUNDARY_BLEND 0.3
#define ELL_BAND 1e-4           /* |sum (x/a)^2 - 1| below this: on the surface */
#define ROUND_BAND 1e-9         /* same for sphere/cylinder, relative to r */

/* ---- small vector helpers (msk_util.h) ---- */
static int dsign(double a) { return a >= 0.0 ? 1 : -1; }  /* OpenSim's DSIGN */

/* A unit vector normal to the unit vector e, in the direction of pref when
 * that is not (nearly) parallel to e, else normal to e and its least
 * aligned coordinate axis. */
static void perp_unit(double *n, const double *e, const double *pref)
{
	double t, ax[3] = {0, 0, 0};
	if (pref) {
		t = msk_v3_dot(pref, e);
		msk_v3_axpy(pref, -t, e, n);
		t = msk_v3_norm(n);
		if (t > 1e-6 * msk_v3_norm(pref)) {
			n[0] /= t; n[1] /= t; n[2] /= t;
			return;
		}
	}
	int k = 0;
	for (int i = 1; i < 3; i++)
		if (fabs(e[i]) < fabs(e[k])) k = i;
	ax[k] = 1;
	msk_v3_cross(e, ax, n);
	t = msk_v3_norm(n);
	n[0] /= t; n[1] /= t; n[2] /= t;
}

/* ---- frame ----
 * R depends on rot only; a small per-thread cache (slot by the object's
 * address, hit only when the three angles are the same) saves the six sin
 * and cos of every call for the objects a path pass sees over and over. */
#define FRAME_SLOTS 16
static _Thread_local struct { double rot[3], R[9]; int set; } frame_cache[FRAME_SLOTS];

void msk_wrap_frame(const msk_wrap *w, double R[9], double o[3])
{
	unsigned slot = (unsigned)(((uintptr_t)w / sizeof *w) % FRAME_SLOTS);
	o[0] = w->trans[0]; o[1] = w->trans[1]; o[2] = w->trans[2];
	if (frame_cache[slot].set && !memcmp(frame_cache[slot].rot, w->rot, sizeof w->rot)) {
		memcpy(R, frame_cache[slot].R, 9 * sizeof *R);
		return;
	}
	double ca = cos(w->rot[0]), sa = sin(w->rot[0]);
	double cb = cos(w->rot[1]), sb = sin(w->rot[1]);
	double cc = cos(w->rot[2]), sc = sin(w->rot[2]);
	/* Rx(a) Ry(b) Rz(c) */
	R[0] = cb * cc;                 R[1] = -cb * sc;                R[2] = sb;
	R[3] = sa * sb * cc + ca * sc;  R[4] = -sa * sb * sc + ca * cc; R[5] = -sa * cb;
	R[6] = -ca * sb * cc + sa * sc; R[7] = ca * sb * sc + sa * cc;  R[8] = ca * cb;
	memcpy(frame_cache[slot].rot, w->rot, sizeof w->rot);
	memcpy(frame_cache[slot].R, R, 9 * sizeof *R);
	frame_cache[slot].set = 1;
}

/* ---- the taut string around the unit circle ----
 * From zp to zs around the unit circle on the side n (unit vector normal to
 * zs - zp pointing to the side the string passes; the circle's support point
 * in direction n is always on the wrapped arc).  Returns the wrap angle
 * phi >= 0 and the angles of the tangent points, th2 = th1 + dir * phi
 * (dir +1 counter-clockwise).  A point on or inside the circle touches it
 * at its radial projection. */
static double circ_wrap(const double zp[2], const double zs[2], const double n[2],
                        double *th1, double *th2, int *dir)
{
	double dx = zs[0] - zp[0], dy = zs[1] - zp[1];
	int d = (dx * n[1] - dy * n[0] < 0) ? 1 : -1;  /* n on the right: CCW */
	double tha = atan2(n[1], n[0]);
	double rp = hypot(zp[0], zp[1]), rs = hypot(zs[0], zs[1]);
	double bp = rp > 1 ? atan(sqrt(rp * rp - 1)) : 0;
	double bs = rs > 1 ? atan(sqrt(rs * rs - 1)) : 0;
	double t1 = atan2(zp[1], zp[0]) + d * bp;
	double t2 = atan2(zs[1], zs[0]) - d * bs;
	double d1 = remainder(t1 - tha, TWO_PI), d2 = remainder(t2 - tha, TWO_PI);
	double phi = d * (d2 - d1);
	if (phi < 0) {          /* string just clear of the circle */
		d1 = d2 = 0.5 * (d1 + d2);
		phi = 0;
	}
	*th1 = tha + d1;
	*th2 = tha + d2;
	*dir = d;
	return phi;
}

/* ---- elliptic integrals (Carlson's symmetric forms, duplication) ---- */
static double carlson_rf(double x, double y, double z)
{
	for (int i = 0; i < 200; i++) {
		double A = (x + y + z) / 3;
		double X = 1 - x / A, Y = 1 - y / A, Z = 1 - z / A;
		if (fmax(fabs(X), fmax(fabs(Y), fabs(Z))) < 1e-3) {
			double e2 = X * Y - Z * Z, e3 = X * Y * Z;
			return (1 - e2 / 10 + e3 / 14 + e2 * e2 / 24 - 3 * e2 * e3 / 44) / sqrt(A);
		}
		double sx = sqrt(x), sy = sqrt(y), sz = sqrt(z);
		double l = sx * sy + sy * sz + sz * sx;
		x = 0.25 * (x + l); y = 0.25 * (y + l); z = 0.25 * (z + l);
	}
	return NAN;
}

static double carlson_rd(double x, double y, double z)
{
	double sum = 0, fac = 1;
	for (int i = 0; i < 200; i++) {
		double A = (x + y + 3 * z) / 5;
		double X = 1 - x / A, Y = 1 - y / A, Z = 1 - z / A;
		if (fmax(fabs(X), fmax(fabs(Y), fabs(Z))) < 1e-3) {
			double xy = X * Y, z2 = Z * Z;
			double e2 = xy - 6 * z2, e3 = (3 * xy - 8 * z2) * Z;
			double e4 = 3 * (xy - z2) * z2, e5 = xy * z2 * Z;
			double ser = 1 - 3 * e2 / 14 + e3 / 6 + 9 * e2 * e2 / 88 - 3 * e4 / 22
			             - 9 * e2 * e3 / 52 + 3 * e5 / 26;
			return 3 * sum + fac * ser / (A * sqrt(A));
		}
		double sx = sqrt(x), sy = sqrt(y), sz = sqrt(z);
		double l = sx * sy + sy * sz + sz * sx;
		sum += fac / (sz * (z + l));
		fac *= 0.25;
		x = 0.25 * (x + l); y = 0.25 * (y + l); z = 0.25 * (z + l);
	}
	return NAN;
}

/* E(phi, k) = int_0^phi sqrt(1 - k2 sin^2 t) dt = 2 n E(k) + e for any
 * real phi: the multiple n of pi nearest phi and the rest e (E(k) the
 * complete integral, needed only when the two ends of an arc differ in n). */
static double ell_e_part(double phi, double k2, double *n_out)
{
	double n = nearbyint(phi / MSK_PI);
	double f = phi - n * MSK_PI;
	double s = sin(f), c = cos(f), q = 1 - k2 * s * s;
	double e = s * carlson_rf(c * c, q, 1);
	if (k2 != 0) e -= k2 / 3 * s * s * s * carlson_rd(c * c, q, 1);
	*n_out = n;
	return e;
}

static double ell_complete(double k2)
{
	double ek = carlson_rf(0, 1 - k2, 1);
	if (k2 != 0) ek -= k2 / 3 * carlson_rd(0, 1 - k2, 1);
	return ek;
}

/* Length of the arc of (al cos t, be sin t) between t = ta and t = tb:
 * with the major axis along u (al >= be) the arc from t = 0 is
 * al (E(k) - E(pi/2 - t, k)), else be E(t, k), k2 = 1 - (minor/major)^2;
 * the constant terms cancel in the difference. */
static double ellarc_len(double al, double be, double ta, double tb)
{
	double big = fmax(al, be), small = fmin(al, be), r = small / big, k2 = 1 - r * r;
	double na, nb, ea, eb, d;
	if (al >= be) {
		ea = ell_e_part(0.5 * MSK_PI - ta, k2, &na);
		eb = ell_e_part(0.5 * MSK_PI - tb, k2, &nb);
	} else {
		ea = ell_e_part(ta, k2, &na);
		eb = ell_e_part(tb, k2, &nb);
	}
	d = eb - ea;
	if (na != nb) d += 2 * (nb - na) * ell_complete(k2);
	return fabs(big * d);
}

/* (cos, sin) of th0 + dphi i / (n - 1), i = 0..n-1 (2 <= n <= MSK_WRAP_NPTS):
 * the two ends from sin and cos of exactly those angles, the inner points
 * by rotation (within a few ulp of sin and cos). */
static void arc_trig(double th0, double dphi, int n, double *co, double *si)
{
	double dth = dphi / (n - 1), cd = cos(dth), sd = sin(dth), te = th0 + dphi * (n - 1) / (n - 1);
	co[0] = cos(th0); si[0] = sin(th0);
	for (int i = 1; i < n - 1; i++) {
		co[i] = co[i - 1] * cd - si[i - 1] * sd;
		si[i] = si[i - 1] * cd + co[i - 1] * sd;
	}
	co[n - 1] = cos(te);
	si[n - 1] = sin(te);
}

/* ---- closest point on an ellipse / ellipsoid (OpenSim's semantics) ----
 * Regular case (no coordinate of u near 0): the closest point is
 * x_i = a_i^2 u_i / (a_i^2 + t), t the largest root of
 * sum (a_i u_i / (a_i^2 + t))^2 = 1.  With s = t + amin^2 > 0 the root is
 * found on F(s) = (sum r_i^2)^(-1/2) - 1, r_i = a_i u_i/(c_i + s), which
 * is increasing, concave and nearly linear (exactly so for one term), by
 * Halley's method (cubic: from a warm start one step and a check) inside a
 * bisection bracket, to full precision.  *warm: a guess in (used when it
 * is inside the bracket), the root out. */
static inline void closest_reg_n(int n, const double *a, const double *u, double *x, double *warm)
{
	int im = 0;
	double amax = a[0], un = 0, c[3], au[3], iq[3];
	for (int i = 0; i < n; i++) {
		au[i] = a[i] * u[i];
		if (a[i] < a[im]) im = i;
		if (a[i] > amax) amax = a[i];
		un += u[i] * u[i];
	}
	un = sqrt(un);
	for (int i = 0; i < n; i++) c[i] = a[i] * a[i] - a[im] * a[im];
	c[im] = 0;
	double lo = a[im] * fabs(u[im]), hi = amax * un, s = lo, ds = 0;
	if (warm && *warm > lo && *warm < hi) s = *warm;   /* a nearby solution */
	for (int it = 0; it < 100; it++) {
		double S = 0, S1 = 0, S2 = 0;
		for (int i = 0; i < n; i++) {
			double r, r2;
			iq[i] = 1 / (c[i] + s);
			r = au[i] * iq[i];
			r2 = r * r;
			S += r2;
			S1 += r2 * iq[i];
			S2 += r2 * iq[i] * iq[i];
		}
		/* F, F' = S^-3/2 S1, F'' = 3 S^-3/2 (S1^2/S - S2) <= 0 */
		double is = 1 / sqrt(S), F = is - 1, is3 = is * is * is;
		double dF = is3 * S1, d2F = 3 * is3 * (S1 * S1 * is * is - S2);
		if (F < 0) lo = s;
		else hi = s;
		if (F == 0) break;
		double sn = s - 2 * F * dF / (2 * dF * dF - F * d2F);
		if (!(sn > lo && sn < hi)) sn = s - F / dF;                /* Newton */
		if (!(sn > lo && sn < hi)) sn = 0.5 * (lo + hi);
		/* cubic convergence, |F''/F'| <= 3/s: from a relative error
		 * e <= 1e-6 this step leaves ~10 e^3, below rounding */
		if (fabs(sn - s) <= 1e-6 * sn) { ds = sn - s; s = sn; break; }
		s = sn;
		if (it == 99) for (int i = 0; i < n; i++) iq[i] = 1 / (c[i] + s);
	}
	if (warm) *warm = s;
	/* 1/(c + s) at the last step's end: iq/(1 + d), d = iq ds, |d| <= 1e-6 */
	for (int i = 0; i < n; i++) {
		double d = iq[i] * ds;
		x[i] = a[i] * au[i] * iq[i] * (1 - d + d * d);
	}
}

/* the two sizes, each with its loops unrolled */
static void closest_reg_ellipsoid(const double *a, const double *u, double *x, double *warm) { closest_reg_n(3, a, u, x, warm); }
static void closest_reg_ellipse(const double *a, const double *u, double *x) { closest_reg_n(2, a, u, x, NULL); }

/* closest_on_ellipse's case u near 0: on the y axis when a >= b or v is
 * beyond the evolute's cusp, else the off-axis pair (x > 0 taken) */
static void closest_u_near_0(double a, double b, double u, double v, double *x, double *y)
{
	if (a >= b || fabs(v) >= b - a * a / b) {
		*x = u; *y = v >= 0 ? b : -b;
	} else {
		double q;
		*y = b * b * v / (b * b - a * a);
		q = *y / b;
		*x = a * sqrt(fabs(1 - q * q));
	}
}

/* Closest point (x, y) on (x/a)^2 + (y/b)^2 = 1 to (u, v); tol: "near 0". */
static void closest_on_ellipse(double a, double b, double u, double v, double *x, double *y, double tol)
{
	int nx = fabs(u) <= tol, ny = fabs(v) <= tol;
	if (nx && ny) {
		if (a < b) { *x = u < 0 ? -a : a; *y = v; }
		else { *x = u; *y = v < 0 ? -b : b; }
		return;
	}
	if (nx) { closest_u_near_0(a, b, u, v, x, y); return; }
	if (ny) { closest_u_near_0(b, a, v, u, y, x); return; }   /* the same with the axes swapped */
	double aa[2] = {a, b}, uu[2] = {u, v}, xx[2];
	closest_reg_ellipse(aa, uu, xx);
	*x = xx[0]; *y = xx[1];
}

/* Closest point on the ellipsoid with radii a to u.  A coordinate of u near
 * 0 (or axis 'special' >= 0) restricts the search to that principal
 * section, as OpenSim's findClosestPoint does. */
static int closest_on_ellipsoid(const double *a, const double *u, double *x, int special, double tol,
               double *warm)
{
	if (special < 0) {
		double best = INFINITY;
		for (int i = 0; i < 3; i++)
			if (fabs(u[i]) <= tol) {
				double sum = 0;
				for (int j = 0; j < 3; j++)
					if (j != i) sum += a[j];
				if (sum < best) { best = sum; special = i; }
			}
	}
	switch (special) {
	case 0: x[0] = u[0]; closest_on_ellipse(a[1], a[2], u[1], u[2], &x[1], &x[2], tol); return 0;
	case 1: x[1] = u[1]; closest_on_ellipse(a[2], a[0], u[2], u[0], &x[2], &x[0], tol); return 0;
	case 2: x[2] = u[2]; closest_on_ellipse(a[0], a[1], u[0], u[1], &x[0], &x[1], tol); return 0;
	default: closest_reg_ellipsoid(a, u, x, warm); return 1;
	}
}

/* Closest point x on the ellipsoid with radii a to an inside point u (for
 * MSK_WRAP_LIFT): x_i = a_i^2 u_i / (a_i^2 + t) with t in (-amin^2, 0] the
 * root of g(t) = sum (a_i u_i / (a_i^2 + t))^2 - 1, which decreases and is
 * convex there (g(0) <= 0, a pole at -amin^2 unless u is 0 on the smallest
 * axes).  Newton from t = 0 (one overshoot to the left, then monotone),
 * safeguarded by bisection.  Without the pole (u on the plane of the
 * smallest axes, beyond its evolute) the closest points are off that plane:
 * t = -amin^2, the smallest-axis coordinate from the surface equation (on
 * the side of u, + for u = 0).  closest_on_ellipsoid (OpenSim's closest point) is not used:
 * on round ellipsoids its root sits at its bracket end. */
static void lift_point(const double *a, const double *u, double *x)
{
	double amin = fmin(a[0], fmin(a[1], a[2])), lo = -amin * amin, hi = 0, t = 0;
	int pole = 0, it, i;
	for (i = 0; i < 3; i++)
		if (a[i] <= amin * (1 + 1e-12) && fabs(u[i]) > 1e-14 * amin) pole = 1;
	if (!pole) {
		double r = 0;
		int im = 0;
		for (i = 0; i < 3; i++)
			if (a[i] <= amin * (1 + 1e-12)) im = i;
		for (i = 0; i < 3; i++)
			if (i != im) {
				x[i] = a[i] <= amin * (1 + 1e-12) ? 0 : a[i] * a[i] * u[i] / (a[i] * a[i] - amin * amin);
				r += x[i] * x[i] / (a[i] * a[i]);
			}
		if (r <= 1) {
			x[im] = (u[im] < 0 ? -1 : 1) * a[im] * sqrt(1 - r);
			return;
		}
		/* beyond the evolute after all: the root is interior */
	}
	for (it = 0; it < 200; it++) {
		double g = -1, dg = 0, tn;
		for (i = 0; i < 3; i++) {
			double iq = 1 / (a[i] * a[i] + t), r = a[i] * u[i] * iq;
			g += r * r;
			dg -= 2 * r * r * iq;
		}
		if (g > 0) lo = t;
		else hi = t;
		if (g == 0) break;
		tn = dg < 0 ? t - g / dg : 0.5 * (lo + hi);
		if (!(tn > lo && tn < hi)) tn = 0.5 * (lo + hi);
		if (fabs(tn - t) <= 1e-15 * amin * amin) { t = tn; break; }
		t = tn;
	}
	for (i = 0; i < 3; i++) x[i] = a[i] * a[i] * u[i] / (a[i] * a[i] + t);
}

/* ---- results ---- */
static void nowrap(msk_wrapres *res, const double *p, const double *s, int why)
{
	res->wrapped = 0;
	res->mandatory = 0;
	res->why = why;
	memcpy(res->t1, p, sizeof res->t1);
	memcpy(res->t2, s, sizeof res->t2);
	res->arc = 0;
	res->len = msk_v3_dist(p, s);
	res->npts = 0;
}

static void finish(msk_wrapres *res, const double *p, const double *s)
{
	res->wrapped = 1;
	res->why = MSK_WRAPR_WRAP;
	res->len = msk_v3_dist(p, res->t1) + res->arc + msk_v3_dist(res->t2, s);
}

/* ---- sphere ---- */
static void wrap_sphere(const msk_wrap *w, const double *p, const double *s, msk_wrapres *res)
{
	double r = w->dim[0], band = ROUND_BAND * r;
	double pn = msk_v3_norm(p), sn = msk_v3_norm(s), d[3], e1[3], e2[3], f[3], L, tf;
	if (pn < r - band || sn < r - band) { nowrap(res, p, s, MSK_WRAPR_INSIDE); return; }
	msk_v3_sub(s, p, d);
	L = msk_v3_norm(d);
	if (L == 0) { nowrap(res, p, s, MSK_WRAPR_MISS); return; }
	e1[0] = d[0] / L; e1[1] = d[1] / L; e1[2] = d[2] / L;
	tf = -msk_v3_dot(p, e1);
	msk_v3_axpy(p, tf, e1, f);            /* foot of the centre on the line */
	int onp = pn < r + band, ons = sn < r + band, hit;
	if (onp || ons)
		hit = (!onp || msk_v3_dot(p, d) < 0) && (!ons || msk_v3_dot(s, d) > 0);
	else
		hit = msk_v3_norm(f) < r && tf > 0 && tf < L;
	if (!hit) { nowrap(res, p, s, MSK_WRAPR_MISS); return; }

	/* e2: in the plane (centre, P, S), away from the centre = short side */
	double fn = msk_v3_norm(f);
	if (fn > 1e-12 * r) {
		e2[0] = f[0] / fn; e2[1] = f[1] / fn; e2[2] = f[2] / fn;
	} else {                        /* line through the centre: any plane */
		double q[3] = {0, 0, 0};
		if (w->quad_axis >= 0 && w->quad_sign) q[w->quad_axis] = w->quad_sign;
		perp_unit(e2, e1, w->quad_axis >= 0 && w->quad_sign ? q : NULL);
	}
	double n2[2] = {0, 1};
	if (w->quad_axis >= 0 && w->quad_sign && e2[w->quad_axis] * w->quad_sign < 0)
		n2[1] = -1;             /* the short side is forbidden: go round */
	double zp[2] = {msk_v3_dot(p, e1) / r, msk_v3_dot(p, e2) / r};
	double zs[2] = {msk_v3_dot(s, e1) / r, msk_v3_dot(s, e2) / r};
	double th1, th2;
	int dir;
	double phi = circ_wrap(zp, zs, n2, &th1, &th2, &dir);
	res->arc = r * phi;
	res->npts = phi > 0 ? MSK_WRAP_NPTS : 2;
	{
		double co[MSK_WRAP_NPTS], si[MSK_WRAP_NPTS];
		arc_trig(th1, dir * phi, res->npts, co, si);
		for (int i = 0; i < res->npts; i++) {
			double c = r * co[i], sn_ = r * si[i];
			for (int k = 0; k < 3; k++) res->pts[i][k] = c * e1[k] + sn_ * e2[k];
		}
	}
	memcpy(res->t1, res->pts[0], sizeof res->t1);
	memcpy(res->t2, res->pts[res->npts - 1], sizeof res->t2);
	finish(res, p, s);
	/* OpenSim's WrapSphere: "wrapped" unless constrained with P or S on the
	 * allowed side (then the crossing is a "mandatoryWrap") */
	res->mandatory = w->quad_axis >= 0 && w->quad_sign &&
	                 (dsign(p[w->quad_axis]) == w->quad_sign || dsign(s[w->quad_axis]) == w->quad_sign);
}

/* ---- cylinder (axis z, infinite for the decision) ---- */
static void wrap_cylinder(const msk_wrap *w, const double *p, const double *s, msk_wrapres *res)
{
	double r = w->dim[0], halfl = 0.5 * w->dim[1];
	double zp[2] = {p[0] / r, p[1] / r}, zs[2] = {s[0] / r, s[1] / r};
	double rp = hypot(zp[0], zp[1]), rs = hypot(zs[0], zs[1]);
	int ax = w->quad_axis, sg = w->quad_sign, wrap, mand;
	if (rp < 1 - ROUND_BAND || rs < 1 - ROUND_BAND) { nowrap(res, p, s, MSK_WRAPR_INSIDE); return; }
	double dz[2] = {zs[0] - zp[0], zs[1] - zp[1]}, l2 = dz[0] * dz[0] + dz[1] * dz[1];
	if (l2 == 0) { nowrap(res, p, s, MSK_WRAPR_MISS); return; }
	double t12 = -(zp[0] * dz[0] + zp[1] * dz[1]) / l2;
	double foot[2] = {zp[0] + t12 * dz[0], zp[1] + t12 * dz[1]}, fd = hypot(foot[0], foot[1]);
	int onp = rp < 1 + ROUND_BAND, ons = rs < 1 + ROUND_BAND, hit;
	if (onp || ons)
		hit = (!onp || zp[0] * dz[0] + zp[1] * dz[1] < 0) &&
		      (!ons || zs[0] * dz[0] + zs[1] * dz[1] > 0);
	else
		hit = fd < 1 && t12 > 0 && t12 < 1;
	if (ax < 0 || sg == 0) {
		wrap = mand = hit;
	} else {
		double near12[3], d3[3];
		msk_v3_sub(s, p, d3);
		msk_v3_axpy(p, t12, d3, near12);
		int sp = dsign(p[ax]) == sg, ss = dsign(s[ax]) == sg;
		if (sp || ss)
			wrap = hit || (dsign(p[ax]) != dsign(s[ax]) && dsign(near12[ax]) != sg);
		else
			wrap = 1;       /* both points on the forbidden side */
		mand = (sp || ss) && hit;       /* OpenSim: else only "wrapped" */
	}
	if (!wrap) { nowrap(res, p, s, MSK_WRAPR_MISS); return; }

	double n[2];
	if (fd > 1e-12) { n[0] = foot[0] / fd; n[1] = foot[1] / fd; }
	else { double l = sqrt(l2); n[0] = -dz[1] / l; n[1] = dz[0] / l; }
	if (ax >= 0 && ax < 2 && sg && n[ax] * sg < 0) { n[0] = -n[0]; n[1] = -n[1]; }
	double th1, th2;
	int dir;
	double phi = circ_wrap(zp, zs, n, &th1, &th2, &dir);
	double l1 = rp > 1 ? r * sqrt(rp * rp - 1) : 0, l3 = rs > 1 ? r * sqrt(rs * rs - 1) : 0;
	double h = l1 + r * phi + l3, dzz = s[2] - p[2], z1, z2;
	if (h > 0) {
		z1 = p[2] + dzz * l1 / h;
		z2 = p[2] + dzz * (l1 + r * phi) / h;
		res->arc = r * phi * sqrt(1 + (dzz / h) * (dzz / h));
	} else {
		z1 = p[2]; z2 = s[2];
		res->arc = fabs(dzz);
	}
	if (halfl > 0 && fabs(z1) > halfl && fabs(z2) > halfl) {
		nowrap(res, p, s, MSK_WRAPR_ENDS);
		return;
	}
	res->npts = res->arc > 0 ? MSK_WRAP_NPTS : 2;
	{
		double co[MSK_WRAP_NPTS], si[MSK_WRAP_NPTS];
		arc_trig(th1, dir * phi, res->npts, co, si);
		for (int i = 0; i < res->npts; i++) {
			double f = (double)i / (res->npts - 1);
			res->pts[i][0] = r * co[i];
			res->pts[i][1] = r * si[i];
			res->pts[i][2] = z1 + (z2 - z1) * f;
		}
	}
	memcpy(res->t1, res->pts[0], sizeof res->t1);
	memcpy(res->t2, res->pts[res->npts - 1], sizeof res->t2);
	finish(res, p, s);
	res->mandatory = mand;
}

/* ---- ellipsoid ---- */

/* ---- OpenSim's fan ----
 * OpenSim's hybrid c1 uses the sum of 298 "fan blades": the unit vectors
 * from the chord points q(t) = r1 + t (r2 - r1), t = i/300 (i = 1..298), to
 * their closest surface points.  Sampled, that is 298 closest-point solves
 * (~29 us).  The blade f(t) is a smooth function of t except where the chord
 * crosses the ellipsoid's medial disk (in the plane normal to the shortest
 * axis k, where sum_j (a_j x_j / (a_j^2 - a_k^2))^2 < 1), where the closest
 * point jumps to the other side; so on each smooth piece [ia, ib] of indices
 * the sum is given by Euler-Maclaurin,
 *   sum f(i/N) = N int f dt + (f(ta) + f(tb))/2 + (f'(tb) - f'(ta))/(12 N)
 *                - (f3(tb) - f3(ta))/(720 N^3) + ...   (f3: third derivative)
 * with the integral by adaptive Gauss-Kronrod (7-15) and one-sided
 * derivatives inside the piece.  The dropped terms are below 1e-12 of the
 * sum for blades smooth at the sample scale; a piece whose blades vary on
 * that scale (chord near the rim of the medial disk, where the closest point
 * moves fast) is summed sample by sample instead, and so is a short piece.
 * Checked against the sampled sum by the unit test (MSK_WRAP_SAMPLED).
 * This is OpenSim's sum, steps included (imported models); msk's rule
 * replaces it by its continuous counterpart (fan_cont, below). */
/* warm starts along the chord: the roots s at the last two parameters t,
 * extrapolated linearly to the next t (s(t) is smooth on a piece) */
typedef struct warm { int n; double t[2], s[2]; } warm;
static const warm WARM0 = { 0, { 0, 0 }, { 0, 0 } };

static void fan_blade(const double *a, const double *r1, const double *rr, double t, double tol, double *f,
                  warm *w)
{
	double q[3], x[3], v[3], n, s = -1;
	msk_v3_axpy(r1, t, rr, q);
	if (w->n == 1) s = w->s[1];
	else if (w->n >= 2 && w->t[1] != w->t[0])
		s = w->s[1] + (w->s[1] - w->s[0]) * (t - w->t[1]) / (w->t[1] - w->t[0]);
	if (closest_on_ellipsoid(a, q, x, -1, tol, &s)) {
		w->t[0] = w->t[1]; w->s[0] = w->s[1];
		w->t[1] = t; w->s[1] = s;
		if (w->n < 2) w->n++;
	}
	msk_v3_sub(x, q, v);
	n = msk_v3_norm(v);
	if (n > 0) { f[0] = v[0] / n; f[1] = v[1] / n; f[2] = v[2] / n; }
	else f[0] = f[1] = f[2] = 0;
}

/* blades i0..i1, one by one */
static void fan_sampled(const double *a, const double *r1, const double *rr, double tol,
                        int i0, int i1, double *sum)
{
	double f[3];
	warm w = WARM0;
	sum[0] = sum[1] = sum[2] = 0;
	for (int i = i0; i <= i1; i++) {
		fan_blade(a, r1, rr, (double)i / NUM_FAN_SAMPLES, tol, f, &w);
		for (int k = 0; k < 3; k++) sum[k] += f[k];
	}
}

/* Gauss-Kronrod 7-15 nodes on [-1, 1] (one half) and weights */
static const double GK_X[8] = {
	0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
	0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
	0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
	0.207784955007898467600689403773245, 0.0};
static const double GK_WK[8] = {
	0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
	0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
	0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
	0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
static const double GK_WG[4] = {        /* Gauss 7 at GK_X[1], [3], [5], [7] */
	0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
	0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

/* int_ta^tb f dt into I: 0, or -1 when f varies on the sample scale */
/* One Gauss-Kronrod 7-15 panel of the blades over [ta, tb]: the Kronrod
 * estimate into K, the largest component of |K15 - G7| returned (the
 * error estimate of both adaptive integrals, fan_int and fan_cint) */
static double fan_gk15(const double *a, const double *r1, const double *rr, double tol,
                       double ta, double tb, double *K)
{
	double c = 0.5 * (ta + tb), h = 0.5 * (tb - ta), G[3] = {0, 0, 0}, f[3], err = 0;
	warm w = WARM0;
	K[0] = K[1] = K[2] = 0;
	for (int n = 0; n < 15; n++) {  /* nodes in increasing t: warm starts */
		int j = n < 8 ? n : 14 - n;
		fan_blade(a, r1, rr, c + (n < 7 ? -1 : 1) * h * GK_X[j], tol, f, &w);
		for (int k = 0; k < 3; k++) {
			K[k] += GK_WK[j] * f[k];
			if (j & 1) G[k] += GK_WG[j >> 1] * f[k];
		}
	}
	for (int k = 0; k < 3; k++) {
		K[k] *= h;
		G[k] *= h;
		err = fmax(err, fabs(K[k] - G[k]));
	}
	return err;
}

static int fan_int(const double *a, const double *r1, const double *rr, double tol,
                   double ta, double tb, double *I, int depth)
{
	double c = 0.5 * (ta + tb), K[3], err = fan_gk15(a, r1, rr, tol, ta, tb, K);
	if (err <= 1e-6 * (tb - ta)) {    /* then K15 itself is good to ~1e-12 */
		memcpy(I, K, sizeof K);
		return 0;
	}
	if (depth >= 3 || tb - ta < 24.0 / NUM_FAN_SAMPLES) return -1;
	double I1[3], I2[3];
	if (fan_int(a, r1, rr, tol, ta, c, I1, depth + 1) ||
	    fan_int(a, r1, rr, tol, c, tb, I2, depth + 1)) return -1;
	for (int k = 0; k < 3; k++) I[k] = I1[k] + I2[k];
	return 0;
}

/* blades ia..ib (one smooth piece) by Euler-Maclaurin, or one by one */
static int fan_piece(const double *a, const double *r1, const double *rr, double tol,
                     int ia, int ib, double *sum)
{
	const double N = NUM_FAN_SAMPLES, d = 0.25 / NUM_FAN_SAMPLES;
	double ta = ia / N, tb = ib / N, I[3], fa[3], fb[3], f1[3], f2[3], da[3], db[3];
	if (ib - ia < 32 || fan_int(a, r1, rr, tol, ta, tb, I, 0)) {
		fan_sampled(a, r1, rr, tol, ia, ib, sum);
		return 0;
	}
	warm w = WARM0;
	fan_blade(a, r1, rr, ta, tol, fa, &w);
	fan_blade(a, r1, rr, ta + d, tol, f1, &w);
	fan_blade(a, r1, rr, ta + 2 * d, tol, f2, &w);
	for (int k = 0; k < 3; k++) da[k] = (-3 * fa[k] + 4 * f1[k] - f2[k]) / (2 * d);
	w = WARM0;
	fan_blade(a, r1, rr, tb, tol, fb, &w);
	fan_blade(a, r1, rr, tb - d, tol, f1, &w);
	fan_blade(a, r1, rr, tb - 2 * d, tol, f2, &w);
	for (int k = 0; k < 3; k++) db[k] = (3 * fb[k] - 4 * f1[k] + f2[k]) / (2 * d);
	for (int k = 0; k < 3; k++)
		sum[k] = N * I[k] + 0.5 * (fa[k] + fb[k]) + (db[k] - da[k]) / (12 * N);
	return 0;
}

/* Where the chord r1 -> r1 + rr crosses the medial disk of the ellipsoid
 * with radii a (the plane normal to the shortest axis k, inside
 * sum_j (a_j x_j / (a_j^2 - a_k^2))^2 < 1), the blades of the fan jump:
 * 1 with *ts when the chord crosses it at a parameter in (lo, hi), 0 when
 * it does not, -1 when it reaches that plane in (lo, hi) but two radii are
 * (nearly) equal (no disk, only a segment of the long axis). */
static int fan_disk_cross(const double *a, const double *r1, const double *rr, double lo, double hi, double *ts)
{
	int k = 0;
	for (int j = 1; j < 3; j++)
		if (a[j] < a[k]) k = j;
	if (rr[k] != 0) {
		double t = -r1[k] / rr[k];
		if (t > lo && t < hi) {
			double qs[3], e = 0;
			msk_v3_axpy(r1, t, rr, qs);
			for (int j = 0; j < 3; j++) {
				if (j == k) continue;
				double g = a[j] * a[j] - a[k] * a[k];
				if (!(g > 1e-6 * a[k] * a[k])) return -1;
				e += (a[j] * qs[j] / g) * (a[j] * qs[j] / g);
			}
			if (e < 1) { *ts = t; return 1; }
		}
	}
	return 0;
}

/* OpenSim's fan sum over the chord r1 -> r1 + rr: 0, or -1 (then sample it) */
static int fan_sum(const double *a, const double *r1, const double *rr, double tol, double *sum)
{
	const int N = NUM_FAN_SAMPLES;
	int cut = N - 2;
	double s1[3];
	double ts;
	int cross = fan_disk_cross(a, r1, rr, 0, 1, &ts);
	if (cross < 0) return -1;                       /* (nearly) equal radii */
	if (cross) {                                    /* the blades jump at ts */
		if (floor(ts * N) == ts * N) return -1;
		cut = (int)floor(ts * N);
	}
	sum[0] = sum[1] = sum[2] = 0;
	if (cut >= 1) {
		if (fan_piece(a, r1, rr, tol, 1, cut < N - 2 ? cut : N - 2, s1)) return -1;
		for (int j = 0; j < 3; j++) sum[j] += s1[j];
	}
	if (cut + 1 <= N - 2) {
		if (fan_piece(a, r1, rr, tol, cut + 1 > 1 ? cut + 1 : 1, N - 2, s1)) return -1;
		for (int j = 0; j < 3; j++) sum[j] += s1[j];
	}
	return 0;
}

/* ---- msk's continuous fan (MSK_WRAP_CONT) ----
 * OpenSim's sum over the samples t_i = i/N jumps by one fan_blade (~2/298 of
 * it, turning the plane: 3-10 um of length on addmagMid/addmagProx of the
 * default model) whenever the medial-disk crossing ts of the chord passes
 * a sample.  msk's rule replaces it by its continuous counterpart, the
 * integral of the blades over the cells of the samples,
 *   sum_{i=1}^{N-2} f(i/N)  ->  N int_{T0}^{T1} f dt,  T0 = 0.5/N,
 *                                                     T1 = (N - 1.5)/N,
 * split at ts, where the blades jump (the midpoint rule read backwards:
 * where the blades are smooth the two agree to O(f''/N^2), ~1e-7 of the
 * sum; across the jump they differ by at most half a blade, the sawtooth
 * of the sum).  The wrapping plane is then a continuous, piecewise smooth
 * function of the end points: the cut ts moves continuously and the pieces'
 * integrals with it; where ts leaves [T0, T1] a piece shrinks to nothing,
 * and at the rim of the disk the two closest points merge (no jump to cut).
 * Each piece by adaptive Gauss-Kronrod 7-15 (fan_cint), 15 closest-point
 * solves per smooth piece; where the blades turn fast (chord near the
 * rim) it bisects, up to FAN_CDEPTH levels, then takes K15 as it is.
 * Cheaper than OpenSim's sum in closed form (fan_sum: 21 solves per
 * piece): momentarm -A of the default model 49 -> 43 ms.  Measured: the
 * former steps of the default model (addmagMid 8.70 um at hip rotation
 * 39.5484 deg, flexion -30, adduction -50) are smooth at 1e-4 deg; msk's
 * length stays within half a step of OpenSim's there (4.45 um) and within
 * ~3 nm of it where the chord misses the disk (momentarm -A: <= 0.23 um,
 * addmagProx at hip rotation 40 deg).  No cut when the two smallest radii
 * are (nearly) equal: there is no disk then, only a segment on the long
 * axis that a chord misses.
 * With MSK_WRAP_SAMPLED: the same integral by the composite midpoint rule,
 * FAN_CMID cells per piece (the unit tests' reference: within 3e-10 m in
 * length of the quadrature over their sweep). */
#define FAN_CDEPTH 12
#define FAN_CMID 2048

static void fan_cint(const double *a, const double *r1, const double *rr, double tol,
                     double ta, double tb, double *I, int depth)
{
	double c = 0.5 * (ta + tb), K[3], err = fan_gk15(a, r1, rr, tol, ta, tb, K);
	if (err <= 1e-6 * (tb - ta) || depth >= FAN_CDEPTH) {
		memcpy(I, K, sizeof K);
		return;
	}
	double I1[3], I2[3];
	fan_cint(a, r1, rr, tol, ta, c, I1, depth + 1);
	fan_cint(a, r1, rr, tol, c, tb, I2, depth + 1);
	for (int k = 0; k < 3; k++) I[k] = I1[k] + I2[k];
}

static void fan_cmid(const double *a, const double *r1, const double *rr, double tol,
                     double ta, double tb, double *I)
{
	double f[3], h = (tb - ta) / FAN_CMID;
	warm w = WARM0;
	I[0] = I[1] = I[2] = 0;
	for (int i = 0; i < FAN_CMID; i++) {
		fan_blade(a, r1, rr, ta + (i + 0.5) * h, tol, f, &w);
		for (int k = 0; k < 3; k++) I[k] += h * f[k];
	}
}

/* N int_{T0}^{T1} f dt over the chord r1 -> r1 + rr, cut at the crossing of
 * the medial disk (fan_disk_cross, as OpenSim's fan_sum) */
static void fan_cont(const double *a, const double *r1, const double *rr, double tol, int sampled,
                     double *sum)
{
	const double N = NUM_FAN_SAMPLES, T0 = 0.5 / N, T1 = (N - 1.5) / N;
	double cut[3] = {T0, T1, T1}, I[3], ts;
	int np = 1;
	if (fan_disk_cross(a, r1, rr, T0, T1, &ts) > 0) { cut[1] = ts; np = 2; }
	sum[0] = sum[1] = sum[2] = 0;
	for (int p = 0; p < np; p++) {
		if (sampled) fan_cmid(a, r1, rr, tol, cut[p], cut[p + 1], I);
		else fan_cint(a, r1, rr, tol, cut[p], cut[p + 1], I, 0);
		for (int j = 0; j < 3; j++) sum[j] += N * I[j];
	}
}

/* The closest-point branch of (x/A)^2 + (y/B)^2 = 1 (A > B) to (u, v)
 * inside its evolute on the side of the major axis away from v (msk's rule,
 * ell_c1): x = A^2 u / (A^2 + t), y = B^2 v / (B^2 + t) with t the larger
 * root in (-A^2, -B^2) of g(t) = (A u / (A^2 + t))^2 + (B v / (B^2 + t))^2
 * = 1 (g is convex there; its minimum < 1 inside the evolute).  Bisection:
 * first for g's minimum, then for the root between it and -B^2. */
static void alt_point(double A, double B, double u, double v, double *x, double *y)
{
	double lo = -A * A, hi = -B * B, t = 0, g;
	int it;
	for (it = 0; it < 80; it++) {           /* g' = 0 */
		double m = 0.5 * (lo + hi), p = A * A + m, q = B * B + m;
		double dg = -2 * A * A * u * u / (p * p * p) - 2 * B * B * v * v / (q * q * q);
		if (dg < 0) lo = m;
		else hi = m;
	}
	lo = 0.5 * (lo + hi);
	hi = -B * B;
	for (it = 0; it < 80; it++) {           /* g = 1, g increasing */
		double p, q;
		t = 0.5 * (lo + hi);
		p = A * u / (A * A + t);
		q = B * v / (B * B + t);
		g = p * p + q * q;
		if (g < 1) lo = t;
		else hi = t;
	}
	*x = A * A * u / (A * A + t);
	*y = B * B * v / (B * B + t);
	g = sqrt((*x / A) * (*x / A) + (*y / B) * (*y / B));   /* onto the ellipse */
	if (g > 0) { *x /= g; *y /= g; }
}

/* OpenSim's surface point c1 that fixes the wrapping plane.  r1, r2: the
 * chord of P-S inside the ellipsoid (r1 nearer P). */
static int ell_c1(const msk_wrap *w, int method, int sampled, int cont, int alt, const double *a, const double *e1,
                  const double *r1, const double *r2, double *c1, int *hasalt, double *fanc)
{
	double tol = 2e-13 * (a[0] + a[1] + a[2]) / 3;  /* OpenSim's ROUNDOFF_ERROR, unscaled */
	double l3 = (a[0] + a[1] + a[2]) / 3;           /* OpenSim's unit length, unscaled */
	double rr[3], mid[3], mu[3], fanw = -INFINITY;
	int best = 0;
	msk_v3_sub(r2, r1, rr);
	msk_v3_axpy(r1, 0.5, rr, mid);
	if (hasalt) *hasalt = 0;
	if (msk_v3_norm(rr) <= 1e-12 * l3) {   /* degenerate chord (grazing) */
		closest_on_ellipsoid(a, mid, c1, -1, tol, NULL);
		return 0;
	}
	for (int i = 0; i < 3; i++) mu[i] = fabs(e1[i]);
	for (int i = 1; i < 3; i++)
		if (mu[i] > mu[best]) best = i;
	double tb = -r1[best] / rr[best], sv[3], cf[3];
	int im = (best + 1) % 3, iM = (best + 2) % 3;
	if (a[im] > a[iM]) { int t_ = im; im = iM; iM = t_; }
	msk_v3_axpy(r1, tb, rr, sv);
	if (hasalt) {
		/* msk's rule (MSK_WRAP_CONT): sv inside the evolute of the section,
		 * (aM xM)^(2/3) + (am xm)^(2/3) < (aM^2 - am^2)^(2/3), has a
		 * closest-point branch on each side of the section's major axis;
		 * cp3 takes the one on sv's side, and it jumps to the other where
		 * sv crosses the axis */
		double g = a[iM] * a[iM] - a[im] * a[im];
		*hasalt = !(w->quad_axis >= 0 && w->quad_sign) && g > 1e-6 * a[im] * a[im] &&
		          cbrt(pow(a[iM] * sv[iM], 2)) + cbrt(pow(a[im] * sv[im], 2)) < cbrt(g * g);
	}
	if (alt) {      /* the other branch */
		cf[best] = sv[best];
		alt_point(a[iM], a[im], sv[iM], sv[im], &cf[iM], &cf[im]);
	} else {
		closest_on_ellipsoid(a, sv, cf, best, tol, NULL);      /* Frans: closest point in that section */
	}

	if (method == MSK_WRAP_MIDPOINT) {
		closest_on_ellipsoid(a, mid, c1, -1, tol, NULL);
		if (hasalt) *hasalt = 0;
	} else {
		double mub = mu[best];
		if (method == MSK_WRAP_HYBRID && mub > MU_BLEND_MIN) {
			double sfac = 1;
			if (tb < 0 || tb > 1) sfac = 0;
			else if (tb < SV_BOUNDARY_BLEND) sfac = tb / SV_BOUNDARY_BLEND;
			else if (tb > 1 - SV_BOUNDARY_BLEND) sfac = (1 - tb) / SV_BOUNDARY_BLEND;
			if (sfac < 1) mub = MU_BLEND_MIN + sfac * (mub - MU_BLEND_MIN);
		}
		mu[best] = mub;
		memcpy(c1, cf, 3 * sizeof *c1);
		if (hasalt && method == MSK_WRAP_HYBRID && mub <= MU_BLEND_MIN) *hasalt = 0;   /* fan only */
		if (method == MSK_WRAP_HYBRID && mub < MU_BLEND_MAX) {
			double vs[3], q[3], cfan[3];
			if (fanc && fanc[3] != 0) memcpy(vs, fanc, sizeof vs);   /* the same chord: the same fan */
			else {
				if (cont)       /* msk's rule: the continuous fan */
					fan_cont(a, r1, rr, tol, sampled, vs);
				else if (sampled || fan_sum(a, r1, rr, tol, vs) < 0)
					fan_sampled(a, r1, rr, tol, 1, NUM_FAN_SAMPLES - 2, vs);
				if (fanc) { memcpy(fanc, vs, sizeof vs); fanc[3] = 1; }
			}
			double nv = msk_v3_norm(vs);
			if (nv > 0)
				for (int k = 0; k < 3; k++) vs[k] /= nv;
			msk_v3_axpy(mid, l3, vs, q);
			closest_on_ellipsoid(a, q, cfan, -1, tol, NULL);
			if (mub <= MU_BLEND_MIN) {
				memcpy(c1, cfan, 3 * sizeof *c1);
				fanw = 1;
			} else {
				double tt = (mub - MU_BLEND_MIN) / (MU_BLEND_MAX - MU_BLEND_MIN);
				for (int k = 0; k < 3; k++) q[k] = tt * cf[k] + (1 - tt) * cfan[k];
				closest_on_ellipsoid(a, q, c1, -1, tol, NULL);
				fanw = 1 - tt;
			}
		}
	}
	if (w->quad_axis >= 0 && w->quad_sign) {
		int ax = w->quad_axis;
		if (dsign(c1[ax]) != w->quad_sign) {
			c1[ax] = -c1[ax];
			if (fanw == -INFINITY)
				fanw = 1 - (mu[best] - MU_BLEND_MIN) / (MU_BLEND_MAX - MU_BLEND_MIN);
			if (fanw > 1) fanw = 1;
			if (fanw > 0) {
				double q[3] = {c1[0], c1[1], c1[2]};
				q[ax] *= 1 - fanw;      /* towards the bisection (0) */
				closest_on_ellipsoid(a, q, c1, -1, tol, NULL);
			}
			return 1;
		}
	}
	/* OpenSim's axial method starts its tangent search at the chord ends
	 * when the Frans point is off the chord */
	return method == MSK_WRAP_AXIAL && !(tb > 0 && tb < 1) ? 2 : 0;
}

/* flags: lift (MSK_WRAP_LIFT), cont (MSK_WRAP_CONT); alt: the Frans point's
 * other branch (ell_c1), for msk's rule only */
/* The section of an ellipsoid by the wrapping plane, in the plane's (u, v):
 * the ellipse with centre c, half-axes al, be along (cos g, sin g) and
 * (-sin g, cos g) (cg, sg = cos g, sin g).  sec_zeta maps (u, v) to the
 * unit circle (the wrap's sidedness and nearness are affine invariants, so
 * they are decided there). */
typedef struct ell_section { double c[2], cg, sg, al, be; } ell_section;

static void sec_zeta(const ell_section *S, double u, double v, double z[2])
{
	double du = u - S->c[0], dv = v - S->c[1];
	z[0] = (S->cg * du + S->sg * dv) / S->al;
	z[1] = (-S->sg * du + S->cg * dv) / S->be;
}

/* msk's rules on top of OpenSim's ellipsoid (msk_wrap_path's method bits) */
typedef struct ell_rules { int method, sampled, lift, cont, alt; } ell_rules;

/* Does the segment p -> p + d cross the ellipsoid with radii a?  dp, ds:
 * D p and D s (D = diag(1/a^2)), ep, es: p'Dp - 1 and s'Ds - 1.  An end on
 * the surface (within ELL_BAND) counts when the segment leaves it inwards.
 * *l1 <= *l2: where the chord (p + l d)' D (p + l d) = 1 meets the surface,
 * clipped to [0, 1]. */
static int ell_chord_hits(const double *a, const double *dp, const double *ds, double ep, double es,
                          const double *d, double *l1_out, double *l2_out)
{
	/* chord: (p + l d)' D (p + l d) = 1 */
	double A = 0, B = 0, C = ep, disc, l1, l2;
	for (int i = 0; i < 3; i++) {
		A += d[i] * d[i] / (a[i] * a[i]);
		B += 2 * dp[i] * d[i];
	}
	disc = B * B - 4 * A * C;
	int onp = fabs(ep) <= ELL_BAND, ons = fabs(es) <= ELL_BAND, hit;
	if (onp || ons) {
		hit = (!onp || msk_v3_dot(dp, d) < 0) && (!ons || msk_v3_dot(ds, d) > 0);
		if (disc < 0) disc = 0;
	} else {
		hit = disc > 0;
	}
	double sq = sqrt(fmax(disc, 0));
	/* stable roots */
	double qq = -0.5 * (B + (B >= 0 ? sq : -sq));
	l1 = qq != 0 ? C / qq : 0;
	l2 = qq / A;
	if (l1 > l2) { double t = l1; l1 = l2; l2 = t; }
	if (!(onp || ons))
		hit = hit && l1 > 0 && l1 < 1 && l2 > 0 && l2 < 1;
	if (!hit) return 0;
	*l1_out = fmin(fmax(l1, 0), 1);
	*l2_out = fmin(fmax(l2, 0), 1);
	return 1;
}

/* The arc of section S from angle th1 over dphi (on the unit circle) as
 * the wrap's points in 3-D (the plane x = p + u e1 + v e2), its length,
 * and its tangent points t1, t2. */
static void ell_arc_points(const ell_section *S, const double *p, const double *e1, const double *e2,
                           double th1, double dphi, msk_wrapres *res)
{
	const double al = S->al, be = S->be, cg = S->cg, sgn = S->sg, *c2 = S->c;
	double phi = fabs(dphi);
	res->arc = ellarc_len(al, be, th1, th1 + dphi);
	res->npts = phi > 0 ? MSK_WRAP_NPTS : 2;
	{
		double co[MSK_WRAP_NPTS], si[MSK_WRAP_NPTS];
		arc_trig(th1, dphi, res->npts, co, si);
		for (int i = 0; i < res->npts; i++) {
			double ca = al * co[i], sb = be * si[i];
			double u = c2[0] + cg * ca - sgn * sb, v = c2[1] + sgn * ca + cg * sb;
			for (int j = 0; j < 3; j++) res->pts[i][j] = p[j] + u * e1[j] + v * e2[j];
		}
	}
	memcpy(res->t1, res->pts[0], sizeof res->t1);
	memcpy(res->t2, res->pts[res->npts - 1], sizeof res->t2);
}

/* The arc of the section from tangent point th1 over phi in direction dir
 * (on the unit circle, zp, zs, zc: P, S and the Frans point c1 there),
 * by OpenSim's choice (below) or, grazing, the taut arc over the small
 * cap.  flipped, r1, r2: ell_c1's answer and the chord's ends (axial
 * case); p, e1, e2: the wrapping plane. */
static void ell_choose_arc(const msk_wrap *w, const ell_section *S, int flipped, int grazing,
                           const double *zp, const double *zs, const double *zc,
                           const double *p, const double *e1, const double *e2, const double *r1, const double *r2,
                           double *th1_out, double *phi_out, int *dir_out)
{
	const double al = S->al, be = S->be;
	double t, nz[2];
	double dzx = zs[0] - zp[0], dzy = zs[1] - zp[1];
	nz[0] = -dzy; nz[1] = dzx;
	if (nz[0] * (zc[0] - zp[0]) + nz[1] * (zc[1] - zp[1]) < 0) { nz[0] = -nz[0]; nz[1] = -nz[1]; }
	t = hypot(nz[0], nz[1]);
	nz[0] /= t; nz[1] /= t;
	/* OpenSim's choice (WrapEllipsoid::wrapLine, CalcDistanceOnEllipsoid):
	 * - each tangent point is the one (of the two from P, of the two from S)
	 *   nearest to c1: OpenSim's Levenberg-Marquardt search starts at c1
	 *   and ends in the nearest solution.  Mostly both lie on c1's side of
	 *   P-S; near the onset of wrapping c1 may lie on the big cap while the
	 *   tangent points are those of the small one;
	 * - the arc between them is the one that subtends less than pi at a0,
	 *   the point where the plane meets the ellipsoid axis most normal to
	 *   it, i.e. the arc on the side of the chord t1-t2 away from a0 (when
	 *   a0 is inside the section and the chord is 1 mm or more; else the
	 *   shorter one: OpenSim then takes the chord).  That is the taut arc
	 *   unless a0 lies beyond the chord (c1 on the big cap): then OpenSim's
	 *   path runs the other way round, across P-S (kept: OpenSim's length);
	 * - with a quadrant, an arc that leaves t1 back towards P or reaches t2
	 *   from S's side is replaced by the other one ("far side wrap").
	 * Sidedness and nearness along the section are affine-invariant, so all
	 * of it is decided on the unit circle (zeta). */
	double th1, th2, phi;
	int dir;
	{
		double gc = atan2(zc[1], zc[0]), rp = hypot(zp[0], zp[1]), rs = hypot(zs[0], zs[1]);
		double ap = atan2(zp[1], zp[0]), as = atan2(zs[1], zs[0]);
		double bp = rp > 1 ? acos(1 / rp) : 0, bs = rs > 1 ? acos(1 / rs) : 0;
		double g1 = gc, g2 = gc;
		if (flipped == 2) {     /* axial, from the chord ends */
			double z1[2], z2[2], u[3];
			msk_v3_sub(r1, p, u);
			sec_zeta(S, msk_v3_dot(u, e1), msk_v3_dot(u, e2), z1);
			msk_v3_sub(r2, p, u);
			sec_zeta(S, msk_v3_dot(u, e1), msk_v3_dot(u, e2), z2);
			g1 = atan2(z1[1], z1[0]);
			g2 = atan2(z2[1], z2[0]);
		}
		th1 = fabs(remainder(ap + bp - g1, TWO_PI)) <= fabs(remainder(ap - bp - g1, TWO_PI)) ? ap + bp : ap - bp;
		th2 = fabs(remainder(as + bs - g2, TWO_PI)) <= fabs(remainder(as - bs - g2, TWO_PI)) ? as + bs : as - bs;
	}
	if (grazing) {
		/* P-S barely enters (chord < 1e-4 of the radii): the wrapping plane
		 * through c1 is ill-conditioned there (c1 within rounding of P-S,
		 * OpenSim's own length jumps by up to ~0.1 mm at single points);
		 * take the taut arc over the small cap, which keeps the length and
		 * its slope continuous where wrapping starts. */
		double no[2] = {-dzy, dzx};
		if (no[0] * zp[0] + no[1] * zp[1] < 0) { no[0] = -no[0]; no[1] = -no[1]; }
		phi = circ_wrap(zp, zs, no, &th1, &th2, &dir);
		goto done;
	}
	double ccw = th2 - th1 - TWO_PI * floor((th2 - th1) / TWO_PI);   /* [0, 2pi) */
	/* the shorter arc first */
	if (ccw <= MSK_PI) { phi = ccw; dir = 1; } else { phi = TWO_PI - ccw; dir = -1; }
	{
		double vs[3], a0[3], ua[3], za[2];
		int im = 0;
		msk_v3_cross(e1, e2, vs);
		for (int i = 1; i < 3; i++)
			if (fabs(vs[i]) > fabs(vs[im])) im = i;
		memset(a0, 0, sizeof a0);
		a0[im] = msk_v3_dot(vs, p) / vs[im];
		msk_v3_sub(a0, p, ua);
		sec_zeta(S, msk_v3_dot(ua, e1), msk_v3_dot(ua, e2), za);
		/* the arc's side of its chord: z . m > cos(phi/2), m its midpoint */
		double tm = th1 + dir * 0.5 * phi, chord = 2 * sin(0.5 * phi);
		double ch = chord * sqrt(al * al * pow(sin(tm), 2) + be * be * pow(cos(tm), 2));
		if (hypot(za[0], za[1]) < 1 && ch >= 0.001 &&
		    za[0] * cos(tm) + za[1] * sin(tm) > cos(0.5 * phi)) {
			phi = TWO_PI - phi;     /* a0 on the short arc's side */
			dir = -dir;
		}
	}
	if (w->quad_axis >= 0 && w->quad_sign) {
		/* travel direction at t1 along P->t1, and at t2 along t2->S */
		double g1 = dir * (-sin(th1) * (cos(th1) - zp[0]) + cos(th1) * (sin(th1) - zp[1]));
		double g2 = dir * (-sin(th2) * (zs[0] - cos(th2)) + cos(th2) * (zs[1] - sin(th2)));
		if (g1 < 0 || g2 < 0) {
			phi = TWO_PI - phi;
			dir = -dir;
		}
	}
done:
	*th1_out = th1; *phi_out = phi; *dir_out = dir;
}

static void wrap_ellipsoid(const msk_wrap *w, ell_rules r, double *fanc, const double *p, const double *s,
                           msk_wrapres *res)
{
	const double *a = w->dim;
	double dp[3], ds[3], ep = -1, es = -1, d[3], e1[3], L;
	for (int i = 0; i < 3; i++) {
		dp[i] = p[i] / (a[i] * a[i]);
		ds[i] = s[i] / (a[i] * a[i]);
		ep += p[i] * dp[i];
		es += s[i] * ds[i];
	}
	if (ep < -ELL_BAND || es < -ELL_BAND || (r.lift && (ep < 0 || es < 0))) {
		/* OpenSim: an end point inside the object, no wrap.  The length
		 * then jumps where the point crosses the surface: just outside,
		 * a path that runs through the object wraps over it to the point,
		 * just inside it is the straight chord (glmax1 over
		 * Gmax_at_pelvis in msk's default model, +0.81 mm).  MSK_WRAP_LIFT
		 * (msk's continuous rule): each end inside (also within the
		 * surface band, so that nothing changes where a point crosses the
		 * surface) is lifted onto its closest surface point, where the
		 * path runs as if the point sat on the surface, and the segment
		 * between the lifted ends is wrapped as usual.  Returned with
		 * why = MSK_WRAPR_INSIDE, wrapped or not, with t1/t2 the lifted
		 * ends when there is no wrap; lib/path.c adds the stretch from
		 * the surface down to the point (its component along the path
		 * there, 0 when wrapped). */
		double pl[3], sl[3];
		if (!r.lift) { nowrap(res, p, s, MSK_WRAPR_INSIDE); return; }
		memcpy(pl, p, sizeof pl);
		memcpy(sl, s, sizeof sl);
		if (ep < 0) lift_point(a, p, pl);
		if (es < 0) lift_point(a, s, sl);
		if (msk_v3_dist(pl, sl) <= 1e-9 * (a[0] + a[1] + a[2])) {
			nowrap(res, pl, sl, MSK_WRAPR_INSIDE);
			return;
		}
		ell_rules r0 = r;
		r0.lift = 0; r0.alt = 0;
		wrap_ellipsoid(w, r0, NULL, pl, sl, res);
		if (!res->wrapped) nowrap(res, pl, sl, MSK_WRAPR_INSIDE);
		res->why = MSK_WRAPR_INSIDE;
		return;
	}
	{       /* OpenSim: P and S in the same direction from the centre */
		double pn = msk_v3_norm(p), sn = msk_v3_norm(s);
		if (pn > 0 && sn > 0 && fabs(msk_v3_dot(p, s) / (pn * sn) - 1) < 1e-4) {
			nowrap(res, p, s, MSK_WRAPR_MISS);
			return;
		}
	}
	msk_v3_sub(s, p, d);
	L = msk_v3_norm(d);
	if (L == 0) { nowrap(res, p, s, MSK_WRAPR_MISS); return; }
	for (int i = 0; i < 3; i++) e1[i] = d[i] / L;
	double l1, l2;
	if (!ell_chord_hits(a, dp, ds, ep, es, d, &l1, &l2)) { nowrap(res, p, s, MSK_WRAPR_MISS); return; }
	double r1[3], r2[3], c1[3];
	msk_v3_axpy(p, l1, d, r1);
	msk_v3_axpy(p, l2, d, r2);
	int hasalt = 0;
	double fan0[4] = {0, 0, 0, 0};
	if (!fanc) fanc = fan0;
	int flipped = ell_c1(w, r.method, r.sampled, r.cont, r.alt, a, e1, r1, r2, c1, r.cont && !r.alt ? &hasalt : NULL, fanc);
	int grazing = flipped != 1 && (l2 - l1) * L < 1e-4 * (a[0] + a[1] + a[2]) / 3;

	/* wrapping plane x = p + u e1 + v e2, with c1 at v > 0 */
	double e2[3], wv[3], t;
	msk_v3_sub(c1, p, wv);
	t = msk_v3_dot(wv, e1);
	msk_v3_axpy(wv, -t, e1, wv);
	t = msk_v3_norm(wv);
	if (t > 1e-12 * L) {
		for (int i = 0; i < 3; i++) e2[i] = wv[i] / t;
	} else {                        /* c1 on the line: away from the centre */
		double f[3];
		msk_v3_axpy(p, -msk_v3_dot(p, e1), e1, f);
		perp_unit(e2, e1, f);
	}
	/* section conic Q(u,v) = [u v] M [u v]' + 2 b.[u v] + c */
	double de1[3], de2[3];
	for (int i = 0; i < 3; i++) {
		de1[i] = e1[i] / (a[i] * a[i]);
		de2[i] = e2[i] / (a[i] * a[i]);
	}
	double m00 = msk_v3_dot(e1, de1), m01 = msk_v3_dot(e1, de2), m11 = msk_v3_dot(e2, de2);
	double b0 = msk_v3_dot(e1, dp), b1 = msk_v3_dot(e2, dp), det = m00 * m11 - m01 * m01;
	double c2[2] = {-(m11 * b0 - m01 * b1) / det, -(m00 * b1 - m01 * b0) / det};
	double k = -(ep + b0 * c2[0] + b1 * c2[1]);
	if (!(k > 1e-14)) { nowrap(res, p, s, MSK_WRAPR_MISS); return; }
	/* principal axes of M: R0 = (cos g, sin g), R1 = (-sin g, cos g) */
	double g = 0.5 * atan2(2 * m01, m00 - m11), cg = cos(g), sgn = sin(g);
	double lam0 = m00 * cg * cg + 2 * m01 * cg * sgn + m11 * sgn * sgn;
	double lam1 = m00 + m11 - lam0;
	double al = sqrt(k / lam0), be = sqrt(k / lam1);
	ell_section S = { { c2[0], c2[1] }, cg, sgn, al, be };
	double zp[2], zs[2], zc[2], uc[3];
	msk_v3_sub(c1, p, uc);
	sec_zeta(&S, 0.0, 0.0, zp);
	sec_zeta(&S, L, 0.0, zs);
	sec_zeta(&S, msk_v3_dot(uc, e1), msk_v3_dot(uc, e2), zc);
	double th1, phi;
	int dir;
	ell_choose_arc(w, &S, flipped, grazing, zp, zs, zc, p, e1, e2, r1, r2, &th1, &phi, &dir);
	ell_arc_points(&S, p, e1, e2, th1, dir * phi, res);
	finish(res, p, s);
	res->mandatory = 1;     /* OpenSim's WrapEllipsoid: always mandatoryWrap */
	if (hasalt) {
		/* msk's rule: where OpenSim's Frans point has a branch on either
		 * side, the path over either; the shorter one.  The side then
		 * changes where both are equally long (no step in length; the
		 * moment arm changes there, as over a ridge), where OpenSim's
		 * changes where sv crosses the axis (glmax2 of the default model:
		 * up to -0.98 mm at hip flexion 100-112 deg) */
		msk_wrapres r2_;
		ell_rules ra = r;
		ra.lift = 0; ra.alt = 1;
		wrap_ellipsoid(w, ra, fanc, p, s, &r2_);
		if (r2_.wrapped && r2_.len < res->len) *res = r2_;
	}
}

/* ---- entry points ---- */
int msk_wrap_path(const msk_wrap *w, int method, const double p[3],
                  const double s[3], msk_wrapres *res)
{
	if (!w || !p || !s || !res) return MSK_EINVAL;
	memset(res, 0, sizeof *res);
	for (int i = 0; i < 3; i++)
		if (!isfinite(p[i]) || !isfinite(s[i])) return MSK_EINVAL;
	int sampled = (method & MSK_WRAP_SAMPLED) != 0, lift = (method & MSK_WRAP_LIFT) != 0;
	int cont = (method & MSK_WRAP_CONT) != 0;
	method &= ~(MSK_WRAP_SAMPLED | MSK_WRAP_LIFT | MSK_WRAP_CONT);
	if (method < MSK_WRAP_HYBRID || method > MSK_WRAP_AXIAL) return MSK_EINVAL;
	if (w->quad_axis > 2 || (w->quad_axis >= 0 && w->quad_sign != 1 && w->quad_sign != -1))
		return MSK_EINVAL;
	switch (w->type) {
	case MSK_WRAP_SPHERE:
		if (!(w->dim[0] > 0) || !isfinite(w->dim[0])) return MSK_EINVAL;
		break;
	case MSK_WRAP_CYLINDER:
		if (!(w->dim[0] > 0) || !isfinite(w->dim[0]) || !(w->dim[1] >= 0)) return MSK_EINVAL;
		break;
	case MSK_WRAP_ELLIPSOID:
		for (int i = 0; i < 3; i++)
			if (!(w->dim[i] > 0) || !isfinite(w->dim[i])) return MSK_EINVAL;
		break;
	case MSK_WRAP_TORUS:
		return MSK_EUNSUP;
	default:
		return MSK_EINVAL;
	}
	if (!w->active) { nowrap(res, p, s, MSK_WRAPR_OFF); return MSK_OK; }
	switch (w->type) {
	case MSK_WRAP_SPHERE: wrap_sphere(w, p, s, res); break;
	case MSK_WRAP_CYLINDER: wrap_cylinder(w, p, s, res); break;
	default: {
		ell_rules r = { method, sampled, lift, cont, 0 };
		wrap_ellipsoid(w, r, NULL, p, s, res);
		break;
	}
	}
	return MSK_OK;
}

int msk_wrap_path_body(const msk_wrap *w, int method, const double p[3],
                       const double s[3], msk_wrapres *res)
{
	double R[9], o[3], pw[3], sw[3], d[3];
	int rc;
	if (!w || !p || !s || !res) return MSK_EINVAL;
	msk_wrap_frame(w, R, o);
	msk_v3_sub(p, o, d);
	for (int i = 0; i < 3; i++) pw[i] = R[i] * d[0] + R[3 + i] * d[1] + R[6 + i] * d[2];
	msk_v3_sub(s, o, d);
	for (int i = 0; i < 3; i++) sw[i] = R[i] * d[0] + R[3 + i] * d[1] + R[6 + i] * d[2];
	rc = msk_wrap_path(w, method, pw, sw, res);
	if (rc < 0) return rc;
	if (!res->wrapped && !((method & MSK_WRAP_LIFT) && res->why == MSK_WRAPR_INSIDE)) {
		memcpy(res->t1, p, sizeof res->t1);
		memcpy(res->t2, s, sizeof res->t2);
		return rc;
	}
	if (!res->wrapped) {            /* lifted ends, no wrap: t1, t2 to the body frame */
		double y[3];
		for (int k = 0; k < 2; k++) {
			double *x = k ? res->t2 : res->t1;
			for (int i = 0; i < 3; i++) y[i] = R[3 * i] * x[0] + R[3 * i + 1] * x[1] + R[3 * i + 2] * x[2] + o[i];
			memcpy(x, y, sizeof y);
		}
		return rc;
	}
	for (int j = 0; j < res->npts; j++) {
		double *x = res->pts[j], y[3];
		for (int i = 0; i < 3; i++) y[i] = R[3 * i] * x[0] + R[3 * i + 1] * x[1] + R[3 * i + 2] * x[2] + o[i];
		memcpy(x, y, sizeof y);
	}
	memcpy(res->t1, res->pts[0], sizeof res->t1);
	memcpy(res->t2, res->pts[res->npts - 1], sizeof res->t2);
	return rc;
}
