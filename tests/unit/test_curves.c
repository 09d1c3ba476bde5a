/* SPDX-License-Identifier: BSD-2-Clause */
/* test_curves.c -- the imported muscle classes' own curves (lib/muscle.c,
 * msk_mtu_curve_*): each family against numbers computed here from the
 * published closed forms and OpenSim's documented curve properties, the
 * fibre-tendon equilibrium per family, and the rules a curve set obeys. */
#include "msk.h"
#include "tap.h"

static msk_muscle mk(int family)
{
	msk_muscle m;
	memset(&m, 0, sizeof m);
	strcpy(m.name, "test");
	m.f0 = 1000;
	m.lopt = 0.1;
	m.lts = 0.2;
	m.alpha0 = 0.1;
	m.vmax = 10.0;
	m.tau_act = 0.01;
	m.tau_deact = 0.04;
	m.amin = 0.01;
	m.damping = 0.1;
	m.u_rec = 1;
	if (family)
		msk_mtu_curves_init(&m.cv, family);
	return m;
}

typedef double (*cfn)(const msk_muscle *, double, double *);

/* largest |d - central difference of f| over [a, b] (n points) */
static double deriv_err(const msk_muscle *mu, cfn f, double a, double b, int n)
{
	double worst = 0, h = 1e-6;
	for (int i = 0; i <= n; i++) {
		double x = a + (b - a) * i / n, d;
		f(mu, x, &d);
		double fd = (f(mu, x + h, NULL) - f(mu, x - h, NULL)) / (2 * h);
		worst = fmax(worst, fabs(d - fd) / fmax(1.0, fabs(d)));
	}
	return worst;
}

/* second derivative just left and right of x, by differences of the
 * analytic first derivative */
static void d2_sides(const msk_muscle *mu, cfn f, double x, double *l, double *r)
{
	double h = 1e-6, d0, d1;
	f(mu, x - 2 * h, &d0); f(mu, x - h, &d1); *l = (d1 - d0) / h;
	f(mu, x + h, &d0); f(mu, x + 2 * h, &d1); *r = (d1 - d0) / h;
}

/* de Casteljau on 6 points: independent of the library's Bernstein sums */
static double casteljau(const double *p, double u)
{
	double b[6];
	memcpy(b, p, sizeof b);
	for (int k = 5; k > 0; k--)
		for (int i = 0; i < k; i++)
			b[i] = (1 - u) * b[i] + u * b[i + 1];
	return b[0];
}

static void thelen(void)
{
	msk_muscle mu = mk(MSK_CURVES_THELEN);
	double d, e0 = 0.04, ka = 0.45, kp = 5, em = 0.6, af = 0.25, fl = 1.4;
	ok(msk_mtu_curves_prepare(&mu.cv) == 0, "Thelen: OpenSim's defaults prepare");
	ok(mu.cv.par[0] == ka && mu.cv.par[3] == e0, "Thelen: defaults are OpenSim's (KshapeActive 0.45, FmaxTendonStrain 0.04)");
	near(msk_mtu_curve_fl(&mu, 1.0, &d), 1.0, 1e-15, "Thelen F^L(1) = 1");
	near(msk_mtu_curve_fl(&mu, 1.3, NULL), exp(-0.09 / ka), 1e-15, "Thelen F^L(1.3) = exp(-0.09/KshapeActive)");
	near(msk_mtu_curve_fl(&mu, 0.6, NULL), exp(-0.16 / ka), 1e-15, "Thelen F^L(0.6)");
	near(msk_mtu_curve_fpe(&mu, 1.3, NULL), expm1(kp * 0.3 / em) / expm1(kp), 1e-12, "Thelen F^PE(1.3) = (e^(kPE 0.3/e0M) - 1)/(e^kPE - 1)");
	near(msk_mtu_curve_fpe(&mu, 1 + em, NULL), 1.0, 1e-12, "Thelen F^PE(1 + FmaxMuscleStrain) = 1");
	double et = 99 * e0 * exp(3.0) / (166 * exp(3.0) - 67);  /* OpenSim's eToe */
	near(msk_mtu_curve_ft(&mu, e0, NULL), 1.0, 1e-12, "Thelen F^T(FmaxTendonStrain) = 1");
	near(msk_mtu_curve_ft(&mu, et, NULL), 0.33, 1e-12, "Thelen F^T(eToe) = 0.33");
	near(msk_mtu_curve_ft(&mu, 0.6 * et, NULL), 0.33 * expm1(3 * 0.6) / expm1(3.0), 1e-12, "Thelen toe at 0.6 eToe");
	near(msk_mtu_curve_ft(&mu, 0.06, NULL), 0.33 + 0.67 * (0.06 - et) / (e0 - et), 1e-12, "Thelen F^T linear part");
	near(msk_mtu_curve_fv(&mu, -0.5, NULL), 0.5 / (1 + 0.5 / af), 1e-15, "Thelen F^V(-0.5) Hill with Af");
	near(msk_mtu_curve_fv(&mu, 0.0, NULL), 1.0, 1e-15, "Thelen F^V(0) = 1");
	double kv = (1 + 1 / af) / (fl - 1);
	near(msk_mtu_curve_fv(&mu, 0.05, NULL), (1 + kv * fl * 0.05) / (1 + kv * 0.05), 1e-15, "Thelen F^V(0.05) eccentric with Flen");
	near(msk_mtu_curve_fv_inv(&mu, msk_mtu_curve_fv(&mu, -0.3, NULL), NULL), -0.3, 1e-12, "Thelen F^V inverse");
	ok(deriv_err(&mu, msk_mtu_curve_ft, 0.0005, 0.08, 400) < 1e-5, "Thelen F^T derivative = finite difference");
	/* paper family: the muscle with a zero cv gives the law of eq. 1-3 */
	msk_muscle p = mk(0);
	near(msk_mtu_curve_ft(&p, 0.02, NULL), msk_mtu_ft(0.02, NULL), 0, "family 0 = the paper's F^T");
	near(msk_mtu_curve_fl(&p, 0.8, NULL), msk_mtu_fl(0.8, NULL), 0, "family 0 = the paper's F^L");
}

static void degroote(void)
{
	static const double b[3][4] = {
		{ 0.8150671134243542, 1.055033428970575, 0.162384573599574, 0.063303448465465 },
		{ 0.433004984392647, 0.716775413397760, -0.029947116970696, 0.200356847296188 },
		{ 0.1, 1.0, 0.5 * sqrt(0.5), 0.0 } };
	msk_muscle mu = mk(MSK_CURVES_DEGROOTE);
	double e0t = 0.049, e0 = 0.6, d;
	ok(msk_mtu_curves_prepare(&mu.cv) == 0, "DeGroote: defaults prepare");
	for (int k = 0; k < 3; k++) {
		double l = 0.6 + 0.35 * k, want = 0;
		for (int i = 0; i < 3; i++) {
			double r = (l - b[i][1]) / (b[i][2] + b[i][3] * l);
			want += b[i][0] * exp(-0.5 * r * r);
		}
		near(msk_mtu_curve_fl(&mu, l, NULL), want, 1e-14, "DeGroote F^L(%.2f): three Gaussians (De Groote 2016 eq. S2)", l);
	}
	near(msk_mtu_curve_fl(&mu, 1.0, NULL), 1.0, 1e-3, "DeGroote F^L(1) ~ 1");
	near(msk_mtu_curve_fpe(&mu, 1 + e0, NULL), 1.0, 1e-13, "DeGroote F^PE(1 + e0) = 1");
	near(msk_mtu_curve_fpe(&mu, 0.2, NULL), 0.0, 1e-15, "DeGroote F^PE(0.2) = 0 (OpenSim's offset)");
	near(msk_mtu_curve_ft(&mu, e0t, NULL), 1.0, 1e-13, "DeGroote F^T(e0T) = 1 (kT = ln 6 / e0T)");
	near(msk_mtu_curve_ft(&mu, 0.02, NULL), 0.2 * exp(log(6.0) / e0t * 0.02) - 0.2, 1e-12, "DeGroote F^T(0.02) = 0.2 exp(kT e) - 0.2");
	near(msk_mtu_curve_ft(&mu, -0.01, &d), 0.0, 0, "DeGroote F^T = 0 when slack");
	near(msk_mtu_curve_fv(&mu, 0.0, NULL), -0.3211346127989808 * asinh(-0.374) + 0.8825327733249912, 1e-15, "DeGroote F^V(0) closed form");
	near(msk_mtu_curve_fv(&mu, 0.0, NULL), 1.0, 1e-4, "DeGroote F^V(0) ~ 1");
	near(msk_mtu_curve_fv(&mu, -1.0, NULL), 0.0, 1e-3, "DeGroote F^V(-1) ~ 0");
	near(msk_mtu_curve_fv_inv(&mu, msk_mtu_curve_fv(&mu, 0.4, NULL), NULL), 0.4, 1e-12, "DeGroote F^V inverse (closed form)");
	ok(deriv_err(&mu, msk_mtu_curve_fl, 0.3, 1.8, 300) < 1e-6, "DeGroote F^L derivative = finite difference");
	ok(deriv_err(&mu, msk_mtu_curve_fv, -1.5, 1.5, 300) < 1e-6, "DeGroote F^V derivative = finite difference");
	mu.cv.par[2] = 2.0; /* active_force_width_scale: F^L(1 + 2 x) = F^L_1(1 + x) */
	msk_muscle m1 = mk(MSK_CURVES_DEGROOTE);
	near(msk_mtu_curve_fl(&mu, 1.4, NULL), msk_mtu_curve_fl(&m1, 1.2, NULL), 1e-15, "DeGroote width scale 2 widens F^L twice");
}

/* joins of a Bezier curve: C1 and the zero curvature of the doubled points */
static void bezier_checks(const char *what, const msk_muscle *mu, const msk_curve *k, cfn f)
{
	double worst_y = 0, worst_c1 = 0, worst_c2 = 0, worst_pt = 0, curv = 0;
	for (int s = 0; s < k->n; s++) {
		const double *X = k->x + 6 * s, *Y = k->y + 6 * s;
		worst_y = fmax(worst_y, fabs(f(mu, X[0], NULL) - Y[0]));
		worst_y = fmax(worst_y, fabs(f(mu, X[5], NULL) - Y[5]));
		for (int i = 1; i < 10; i++) {
			double u = i / 10.0, l2, r2;
			worst_pt = fmax(worst_pt, fabs(f(mu, casteljau(X, u), NULL) - casteljau(Y, u)));
			d2_sides(mu, f, casteljau(X, u), &l2, &r2);
			curv = fmax(curv, fabs(l2));
		}
		if (s > 0) {
			double dl, dr, l2, r2, h = 1e-7;
			f(mu, X[0] - h, &dl); f(mu, X[0] + h, &dr);
			worst_c1 = fmax(worst_c1, fabs(dl - dr));
			d2_sides(mu, f, X[0], &l2, &r2);
			worst_c2 = fmax(worst_c2, fabs(l2 - r2));
		}
	}
	ok(worst_y < 1e-12, "Millard %s passes through each section's end points (worst %.2g)", what, worst_y);
	ok(worst_pt < 1e-10, "Millard %s = the Bezier of its control points by de Casteljau (worst %.2g)", what, worst_pt);
	ok(worst_c1 < 1e-5, "Millard %s C1 at the joins (worst slope jump %.2g)", what, worst_c1);
	ok(worst_c2 < 1e-3 * curv, "Millard %s C2 at the joins (worst curvature jump %.2g by differences, largest curvature %.3g)", what, worst_c2, curv);
}

static void millard(void)
{
	msk_muscle mu = mk(MSK_CURVES_MILLARD);
	double d;
	/* Rajagopal 2016's values */
	mu.cv.par[0] = 0.25; mu.cv.par[1] = 0.77; mu.cv.par[2] = 1.9; mu.cv.par[3] = 0.75; mu.cv.par[4] = 0.0;
	ok(msk_mtu_curves_prepare(&mu.cv) == 0, "Millard: Rajagopal's parameters prepare");
	near(mu.cv.par[16], 2.0 / 0.7, 1e-15, "Millard: stiffness_at_one_norm_force derived as 2/(e1 - e0)");
	near(mu.cv.par[19], 1.375 / 0.049, 1e-12, "Millard: tendon stiffness derived as 1.375/e0");
	near(msk_mtu_curve_fl(&mu, 1.0, &d), 1.0, 1e-12, "Millard F^L(1) = 1");
	near(d, 0.0, 1e-9, "Millard F^L'(1) = 0 (the plateau's peak)");
	near(msk_mtu_curve_fl(&mu, 0.25, NULL), 0.0, 1e-15, "Millard F^L(min_norm_active_fiber_length) = minimum_value");
	near(msk_mtu_curve_fl(&mu, 2.5, NULL), 0.0, 1e-15, "Millard F^L beyond max_norm_active_fiber_length = minimum_value");
	ok(msk_mtu_curve_fl(&mu, 0.6, NULL) > 0.2 && msk_mtu_curve_fl(&mu, 0.6, NULL) < 0.8, "Millard F^L(0.6) on the ascending limb (%.4f)", msk_mtu_curve_fl(&mu, 0.6, NULL));
	near(msk_mtu_curve_fv(&mu, 0.0, &d), 1.0, 1e-12, "Millard F^V(0) = 1");
	near(d, 5.0, 1e-6, "Millard F^V'(0) = isometric_slope");
	near(msk_mtu_curve_fv(&mu, -1.0, NULL), 0.0, 1e-12, "Millard F^V(-1) = 0");
	near(msk_mtu_curve_fv(&mu, 1.0, NULL), 1.4, 1e-12, "Millard F^V(1) = max_eccentric_velocity_force_multiplier");
	near(msk_mtu_curve_fv(&mu, -0.9, &d), 0.5 * 0.25 * 0.1, 1e-12, "Millard F^V(-0.9) = the near-vmax point");
	near(d, 0.25, 1e-6, "Millard F^V'(-0.9) = concentric_slope_near_vmax");
	near(msk_mtu_curve_fpe(&mu, 1.0, NULL), 0.0, 1e-15, "Millard F^PE(1 + strain_at_zero_force) = 0");
	near(msk_mtu_curve_fpe(&mu, 1.7, &d), 1.0, 1e-12, "Millard F^PE(1 + strain_at_one_norm_force) = 1");
	near(d, 2.0 / 0.7, 1e-6, "Millard F^PE' there = stiffness_at_one_norm_force");
	near(msk_mtu_curve_fpe(&mu, 0.8, NULL), 0.0, 0, "Millard F^PE = 0 below slack");
	near(msk_mtu_curve_ft(&mu, 0.049, &d), 1.0, 1e-12, "Millard F^T(strain_at_one_norm_force) = 1");
	near(d, 1.375 / 0.049, 1e-6, "Millard F^T' there = stiffness_at_one_norm_force");
	near(msk_mtu_curve_ft(&mu, 0.049 - (1 - 2.0 / 3) / (1.375 / 0.049), NULL), 2.0 / 3, 1e-12, "Millard F^T = norm_force_at_toe_end at the toe's end");
	near(msk_mtu_curve_ft(&mu, 0.0, &d), 0.0, 1e-15, "Millard F^T(0) = 0");
	near(d, 0.0, 1e-12, "Millard F^T'(0) = 0");
	bezier_checks("F^L", &mu, &mu.cv.fl, msk_mtu_curve_fl);
	bezier_checks("F^V", &mu, &mu.cv.fv, msk_mtu_curve_fv);
	bezier_checks("F^PE", &mu, &mu.cv.fpe, msk_mtu_curve_fpe);
	bezier_checks("F^T", &mu, &mu.cv.ft, msk_mtu_curve_ft);
	ok(deriv_err(&mu, msk_mtu_curve_fl, 0.2, 2.0, 500) < 1e-5, "Millard F^L derivative = finite difference");
	ok(deriv_err(&mu, msk_mtu_curve_ft, -0.01, 0.08, 500) < 1e-5, "Millard F^T derivative = finite difference");
	/* F^V inverse where the curve is not flat (Rajagopal's end slopes are 0) */
	near(msk_mtu_curve_fv(&mu, msk_mtu_curve_fv_inv(&mu, 0.7, NULL), NULL), 0.7, 1e-12, "Millard F^V inverse (numeric)");
	ok(isnan(msk_mtu_curve_fv_inv(&mu, 1.6, NULL)), "Millard F^V inverse above a flat end: NaN");
}

/* a Schutte curve set: Delp 1990's curves as Arnold 2010's file gives them */
static void schutte(void)
{
	static const double tx[] = { -10, -0.002, -0.001, 0, 0.00131, 0.00281, 0.00431, 0.00581, 0.00731, 0.00881, 0.0103, 0.0118, 0.0123, 9.2, 9.201, 9.202, 20 };
	static const double ty[] = { 0, 0, 0, 0, 0.0108, 0.0257, 0.0435, 0.0652, 0.0915, 0.123, 0.161, 0.208, 0.227, 345, 345, 345, 345 };
	static const double ax[] = { -5.307692, -4.307692, -1.923077, -0.884615, -0.269231, 0.230769, 0.461538, 0.52725, 0.62875, 0.71875, 0.86125, 1.045, 1.2175, 1.43875, 1.5, 1.615385, 2, 2.961538, 3.692308, 5.461538, 9.901902 };
	static const double ay[] = { 0.012188, 0.021899, 0.036466, 0.052493, 0.075312, 0.114158, 0.157859, 0.226667, 0.636667, 0.856667, 0.95, 0.993333, 0.77, 0.246667, 0.193821, 0.133252, 0.072683, 0.044417, 0.036341, 0.021899, 0.007332 };
	static const double px[] = { -5, 0.998, 0.999, 1, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.601, 1.602, 5 };
	static const double py[] = { 0, 0, 0, 0, 0.035, 0.12, 0.26, 0.55, 1.17, 2, 2, 2, 2 };
	msk_muscle mu = mk(MSK_CURVES_SCHUTTE);
	struct { msk_curve *k; const double *x, *y; int n; cfn f; const char *nm; } c[3] = {
		{ &mu.cv.ft, tx, ty, 17, msk_mtu_curve_ft, "tendon" },
		{ &mu.cv.fl, ax, ay, 21, msk_mtu_curve_fl, "active" },
		{ &mu.cv.fpe, px, py, 13, msk_mtu_curve_fpe, "passive" } };
	for (int j = 0; j < 3; j++) {
		c[j].k->n = c[j].n;
		memcpy(c[j].k->x, c[j].x, sizeof(double) * (size_t)c[j].n);
		memcpy(c[j].k->y, c[j].y, sizeof(double) * (size_t)c[j].n);
	}
	ok(msk_mtu_curves_prepare(&mu.cv) == 0, "Schutte: Arnold's curves prepare");
	for (int j = 0; j < 3; j++) {
		double worst = 0;
		for (int i = 0; i < c[j].n; i++)
			if (c[j].x[i] > 0 || j > 0) /* the tendon is 0 below slack by rule */
				worst = fmax(worst, fabs(c[j].f(&mu, c[j].x[i], NULL) - c[j].y[i]));
		ok(worst < 1e-12, "Schutte %s spline reproduces its %d knot values (worst %.2g)", c[j].nm, c[j].n, worst);
	}
	/* between knots: monotone data stays between its neighbours on the
	 * ascending limb, and the derivative is the spline's */
	double y = msk_mtu_curve_fl(&mu, 0.8, NULL);
	ok(y > 0.856667 && y < 0.95, "Schutte F^L(0.8) between its neighbouring knots (%.6f)", y);
	ok(deriv_err(&mu, msk_mtu_curve_fl, 0.3, 1.9, 333) < 1e-5, "Schutte F^L derivative = finite difference");
	near(msk_mtu_curve_ft(&mu, -0.005, NULL), 0.0, 0, "Schutte F^T = 0 below slack");
	/* force at F0: beyond its toe (0.227 at 1.23 %) the curve rises at about
	 * 37.5 F0 per unit strain, so F0 comes near Zajac's 3.3 % strain */
	double lo = 0.0123, hi = 0.1;
	for (int it = 0; it < 60; it++) {
		double m = 0.5 * (lo + hi);
		if (msk_mtu_curve_ft(&mu, m, NULL) < 1) lo = m; else hi = m;
	}
	ok(lo > 0.030 && lo < 0.034, "Schutte tendon reaches F0 at %.4f strain (Zajac's 3.3 %% +- 10 %%)", lo);
	/* Schutte's force-velocity law with damping: OpenSim's
	 * Schutte1993Muscle_Deprecated::calcFiberVelocity gives the normalised
	 * fibre velocity as a root of a quadratic in the velocity-dependent
	 * force F = max(0, F^T / cos(alpha) - F^PE), A = a F^L (kv = 0.15,
	 * slope_k = 0.13, fmax = 1.4), and the fibre speed is that times
	 * lopt / time_scale (here vmax = 1 / time_scale = 10).  Re-derived here
	 * at states around the equilibrium (shortening and lengthening) and
	 * compared with msk_mtu_deriv's fibre speed. */
	{
		double d = mu.damping = 0.05, kv = 0.15, sk = 0.13, fmx = 1.4, worst = 0, vmin = 0, vmaxs = 0, rbal = 0;
		int bad = 0;
		for (int k = 0; k < 12; k++) {
			double a = 0.1 + 0.08 * k, lmt = 0.29, lm = 0.085 + 0.003 * k, dlm, b, cc, v;
			double h = mu.lopt * sin(mu.alpha0), ca = sqrt(lm * lm - h * h) / lm, lt = lmt - lm * ca;
			double ft = msk_mtu_curve_ft(&mu, (lt - mu.lts) / mu.lts, NULL), fpe = msk_mtu_curve_fpe(&mu, lm / mu.lopt, NULL);
			double A = a * msk_mtu_curve_fl(&mu, lm / mu.lopt, NULL), F = ft / ca - fpe;
			if (F < 0) F = 0;
			if (F < A) {
				cc = kv * (F - A) / d;
				b = -kv * (F / kv + A + d) / d;
				v = (-b - sqrt(b * b - 4 * cc)) / 2.0;
			} else {
				cc = -(sk * kv / (d * (kv + 1))) * (F - A);
				b = -(F / d - fmx * A / d - sk * kv / (kv + 1));
				v = (-b + sqrt(b * b - 4 * cc)) / 2.0;
			}
			if (msk_mtu_deriv(&mu, lmt, 0, a, lm, &dlm, NULL)) { bad++; continue; }
			worst = fmax(worst, fabs(dlm - v * mu.lopt / 0.1));
			/* the simulation's implicit step solves msk_mtu_balance = 0 */
			rbal = fmax(rbal, fabs(msk_mtu_balance(&mu, h * h, lmt, a, lm, v, NULL, NULL, NULL, NULL, NULL)));
			vmin = fmin(vmin, v); vmaxs = fmax(vmaxs, v);
		}
		ok(!bad && worst < 1e-9 && vmin < -0.05 && vmaxs > 0.005,
		   "Schutte force-velocity with damping: msk_mtu_deriv's fibre speed = OpenSim's quadratic-root inverse x lopt/time_scale at 12 states (v %.3f..%.3f, worst %.2g m/s)", vmin, vmaxs, worst);
		ok(rbal < 1e-12, "Schutte: the force balance msk_mtu_balance is 0 at those velocities (%.2g F0; slack tendon, stretched fibre included)", rbal);
		near(msk_mtu_curve_fv(&mu, 0, NULL), 1, 1e-15, "Schutte F^V(0) = 1");
		ok(fabs(msk_mtu_curve_fv(&mu, 50, NULL) - 1.4) < 1e-3 && fabs(msk_mtu_curve_fv(&mu, -1, NULL)) < 1e-15, "Schutte F^V: 0 at v = -1, 1.4 lengthening fast");
		double y = 0.7, vi = msk_mtu_curve_fv_inv(&mu, y, NULL), y2 = 1.3, vi2 = msk_mtu_curve_fv_inv(&mu, y2, NULL);
		ok(fabs(msk_mtu_curve_fv(&mu, vi, NULL) - y) < 1e-14 && fabs(msk_mtu_curve_fv(&mu, vi2, NULL) - y2) < 1e-14, "Schutte F^V inverse (closed form) on both sides");
		mu.damping = 0.1;
	}
	/* a non-monotonic knot is refused */
	char msg[300];
	mu.cv.fpe.x[5] = mu.cv.fpe.x[4];
	ok(msk_mtu_curves_check(&mu.cv, msg, sizeof msg) == MSK_ERANGE && strstr(msg, "strictly increasing") && strstr(msg, "fpe"),
	   "Schutte: repeated knot refused (%s)", msg);
}

static void rules(void)
{
	char msg[300];
	msk_muscle mu = mk(MSK_CURVES_MILLARD);
	mu.cv.par[1] = 1.1;  /* transition_norm_fiber_length above 1 */
	ok(msk_mtu_curves_check(&mu.cv, msg, sizeof msg) == MSK_ERANGE && strstr(msg, "transition_norm_fiber_length"), "Millard: transition length above 1 refused (%s)", msg);
	mu = mk(MSK_CURVES_THELEN);
	mu.cv.par[5] = 1.0;
	ok(msk_mtu_curves_check(&mu.cv, msg, sizeof msg) == MSK_ERANGE && strstr(msg, "Flen"), "Thelen: Flen = 1 refused (%s)", msg);
	mu.cv.par[5] = NAN;
	ok(msk_mtu_curves_check(&mu.cv, msg, sizeof msg) == MSK_ERANGE, "Thelen: NaN parameter refused");
	mu = mk(MSK_CURVES_DEGROOTE);
	mu.cv.par[1] = -0.01;
	ok(msk_mtu_curves_check(&mu.cv, NULL, 0) == MSK_ERANGE, "DeGroote: negative tendon strain refused");
	mu = mk(0);
	mu.cv.family = 9;
	ok(msk_mtu_curves_check(&mu.cv, NULL, 0) == MSK_ERANGE, "unknown family refused");
	msk_why w;
	mu = mk(MSK_CURVES_MILLARD);
	mu.cv.par[12] = 1.5;
	ok(msk_model_valid_muscle(&mu, &w) == MSK_ERANGE && !strcmp(w.field, "curves"), "the model rules refuse it too (%s)", w.msg);
	ok(msk_mtu_curves_family("millard") == MSK_CURVES_MILLARD && msk_mtu_curves_family("x") < 0, "family names");
}

/* fibre-tendon equilibrium with each family: the tendon force equals the
 * fibre force along it, both computed here from the curves */
static void equilibrium(void)
{
	int fams[] = { 0, MSK_CURVES_THELEN, MSK_CURVES_MILLARD, MSK_CURVES_DEGROOTE };
	for (int f = 0; f < 4; f++) {
		msk_muscle mu = mk(fams[f]);
		msk_mtu_curves_prepare(&mu.cv);
		double worst = 0;
		int bad = 0;
		for (int k = 0; k < 5; k++) {
			double lmt = 0.2 + 0.1 * cos(0.1) * (0.7 + 0.15 * k), a = k == 0 ? 0.0 : 0.25 * k;
			msk_mtu_out o;
			if (msk_mtu_equilibrium(&mu, lmt, a, &o)) { bad++; continue; }
			double ln = o.lm / mu.lopt, e = (o.lt - mu.lts) / mu.lts;
			double ft = msk_mtu_curve_ft(&mu, e, NULL);
			double fm = a * msk_mtu_curve_fl(&mu, ln, NULL) * msk_mtu_curve_fv(&mu, 0, NULL) + msk_mtu_curve_fpe(&mu, ln, NULL);
			worst = fmax(worst, fabs(ft - fm * cos(o.alpha)));
			worst = fmax(worst, fabs(o.ft / mu.f0 - ft));
		}
		ok(!bad && worst < 1e-9, "%s: static equilibrium F^T = F^M cos(alpha) at 5 lengths (worst %.2g F0)",
		   msk_mtu_curves_name(fams[f]), worst);
		/* forward dynamics at that equilibrium: fibre velocity ~ 0 */
		msk_mtu_out o;
		double v;
		msk_mtu_equilibrium(&mu, 0.29, 0.5, &o);
		int rc = msk_mtu_deriv(&mu, 0.29, 0, 0.5, o.lm, &v, NULL);
		ok(rc == 0 && fabs(v) < 1e-7, "%s: fibre velocity at the static equilibrium = 0 (%.2g m/s)", msk_mtu_curves_name(fams[f]), v);
	}
}

/* Millard2012EquilibriumMuscle with ignore_tendon_compliance (rigid_tendon):
 * the fibre takes all of the MTU length beyond the slack tendon,
 * lm = sqrt((lmt - lts)^2 + h^2), h = lopt sin(alpha0), and the force
 * along the tendon is (a F^L F^V(v) + F^PE + d v) cos(alpha) with the
 * fibre velocity v = vmt cos(alpha) / (vmax lopt): computed here from the
 * geometry; msk_mtu_equilibrium (no tendon to balance) and msk_mtu_rigid
 * at a lengthening speed must give it.  The same muscle elastic gives a
 * different fibre length (the tendon stretches). */
static void rigid_millard(void)
{
	msk_muscle mu = mk(MSK_CURVES_MILLARD), el;
	double worst = 0, lmdiff = 1;
	int bad = 0;
	msk_mtu_curves_prepare(&mu.cv);
	el = mu;
	mu.rigid_tendon = 1;
	for (int k = 0; k < 5; k++) {
		double lmt = 0.28 + 0.01 * k, a = 0.2 * k, vmt = 0.05 * (k - 2);
		double h = mu.lopt * sin(mu.alpha0), p = lmt - mu.lts, lm = sqrt(p * p + h * h), ca = p / lm;
		double ln = lm / mu.lopt, vn = vmt * ca / (mu.vmax * mu.lopt);
		double fm = a * msk_mtu_curve_fl(&mu, ln, NULL) * msk_mtu_curve_fv(&mu, vn, NULL) + msk_mtu_curve_fpe(&mu, ln, NULL) + mu.damping * vn;
		msk_mtu_out o, r, e;
		if (msk_mtu_equilibrium(&mu, lmt, a, &o) || msk_mtu_rigid(&mu, lmt, vmt, a, &r) || msk_mtu_equilibrium(&el, lmt, a, &e)) { bad++; continue; }
		double fm0 = a * msk_mtu_curve_fl(&mu, ln, NULL) * msk_mtu_curve_fv(&mu, 0, NULL) + msk_mtu_curve_fpe(&mu, ln, NULL);
		worst = fmax(worst, fabs(o.lm - lm) / mu.lopt);
		worst = fmax(worst, fabs(o.ft / mu.f0 - fm0 * ca));
		worst = fmax(worst, fabs(r.ft / mu.f0 - fmax(0, fm * ca)));
		if (a > 0) lmdiff = fmin(lmdiff, fabs(e.lm - lm) / mu.lopt);   /* a = 0 here: slack, the same */
	}
	ok(!bad && worst < 1e-12, "millard, rigid tendon: fibre length sqrt((lmt - lts)^2 + h^2) and force (a F^L F^V + F^PE + d v) cos(alpha) at 5 states (worst %.2g)", worst);
	ok(lmdiff > 1e-4, "millard, elastic tendon: fibre length differs from the rigid one when active (at least %.3g lopt)", lmdiff);
}

/* OpenSim 2.x Thelen2003Muscle (Arnold's six trunk muscles: Vmax 10,
 * Vmax0 5, damping 0.05): computeActuation's fibre speed is
 * calcFiberVelocity(a, F^L, F) x Vmax(a) lopt, Vmax(a) = Vmax0 + a (Vmax -
 * Vmax0), F = F^T / cos(alpha) - F^PE; calcFiberVelocity re-derived here
 * from its four branches (linear below F = 0 and above 0.95 A Flen by its
 * secants, the hyperbola with the damping in the denominators between) and
 * compared with msk_mtu_deriv at states that reach all four; then the
 * balance the simulation's implicit step solves is 0 there. */
static double os2_thelen_u(double a, double fa_, double Fv, double af, double flen, double d)
{
	double eps = 1e-6, Fa, u;
	if (a < eps) a = eps;
	Fa = a * fa_;
	if (Fv < Fa) {
		if (Fv < 0) {
			double F0 = 0, b = Fa + F0 / af, fv0 = (F0 - Fa) / (b + d), F1 = eps, fv1;
			b = Fa + F1 / af; fv1 = (F1 - Fa) / (b + d);
			b = (F1 - F0) / (fv1 - fv0);
			u = fv0 + (Fv - F0) / b;
		} else u = (Fv - Fa) / (Fa + Fv / af + d);
	} else if (Fv < 0.95 * Fa * flen) {
		u = (Fv - Fa) / ((2 + 2. / af) * (Fa * flen - Fv) / (flen - 1.) + d);
	} else {
		double F0 = .95 * Fa * flen, b = (2 + 2. / af) * (Fa * flen - F0) / (flen - 1.), fv0 = (F0 - Fa) / (b + d);
		double F1 = (.95 + eps) * Fa * flen, fv1;
		b = (2 + 2. / af) * (Fa * flen - F1) / (flen - 1.); fv1 = (F1 - Fa) / (b + d);
		b = (fv1 - fv0) / (F1 - F0);
		u = fv0 + b * (Fv - F0);
	}
	return u;
}
static void thelen_os2(void)
{
	msk_muscle mu = mk(MSK_CURVES_THELEN);
	double worst = 0, rbal = 0, h = mu.lopt * sin(mu.alpha0);
	int bad = 0, reg[4] = { 0, 0, 0, 0 };
	mu.vmax0 = 5; mu.damping = 0.05;
	msk_mtu_curves_prepare(&mu.cv);
	for (int k = 0; k < 50; k++) {
		double a = 0.05 + 0.09 * (k % 10), lmt = 0.29 + 0.004 * (k / 10), lm = 0.07 + 0.0012 * k, dlm;
		if (k >= 40) {   /* just shorter than the static equilibrium: lengthening below 0.95 A Flen */
			msk_mtu_out eq;
			msk_mtu_equilibrium(&mu, lmt, a, &eq);
			lm = eq.lm - 2e-5 * (k - 39);
		}
		double ca = sqrt(lm * lm - h * h) / lm, lt = lmt - lm * ca;
		double F = msk_mtu_curve_ft(&mu, (lt - mu.lts) / mu.lts, NULL) / ca - msk_mtu_curve_fpe(&mu, lm / mu.lopt, NULL);
		double fl = msk_mtu_curve_fl(&mu, lm / mu.lopt, NULL), A = (a < 1e-6 ? 1e-6 : a) * fl;
		double vmx = (a < 1 ? mu.vmax0 + a * (mu.vmax - mu.vmax0) : mu.vmax) * mu.lopt;
		double u = os2_thelen_u(a, fl, F, mu.cv.par[4], mu.cv.par[5], mu.damping);
		reg[F < 0 ? 0 : F < A ? 1 : F < 0.95 * A * mu.cv.par[5] ? 2 : 3]++;
		if (msk_mtu_deriv(&mu, lmt, 0, a, lm, &dlm, NULL)) { bad++; continue; }
		worst = fmax(worst, fabs(dlm - u * vmx));
		rbal = fmax(rbal, fabs(msk_mtu_balance(&mu, h * h, lmt, a, lm, dlm / (mu.vmax * mu.lopt), NULL, NULL, NULL, NULL, NULL)));
	}
	ok(!bad && worst < 1e-10 && reg[0] && reg[1] && reg[2] && reg[3],
	   "Thelen 2.x (Vmax0): msk_mtu_deriv's fibre speed = calcFiberVelocity x (Vmax0 + a (Vmax - Vmax0)) lopt at 50 states, all four branches (%d %d %d %d; worst %.2g m/s)",
	   reg[0], reg[1], reg[2], reg[3], worst);
	ok(rbal < 1e-9, "Thelen 2.x: the force balance msk_mtu_balance is 0 at those speeds (%.2g F0)", rbal);
	/* without Vmax0 the muscle keeps msk's C1 Thelen curve with a fixed vmax */
	mu.vmax0 = 0;
	double d1, d2;
	msk_mtu_deriv(&mu, 0.29, 0, 0.3, 0.085, &d1, NULL);
	mu.vmax0 = 5;
	msk_mtu_deriv(&mu, 0.29, 0, 0.3, 0.085, &d2, NULL);
	ok(fabs(d1 - d2) > 1e-3, "Thelen: Vmax0 changes the fibre speed (%.4f vs %.4f m/s)", d1, d2);
}

int main(void)
{
	thelen();
	degroote();
	millard();
	schutte();
	rules();
	equilibrium();
	rigid_millard();
	thelen_os2();
	return tap_done();
}
