/* SPDX-License-Identifier: BSD-2-Clause */
/* test_muscle.c -- Hill-type MTU curves, equilibrium, dynamics, activation
 * and the Blankevoort ligament law (lib/muscle.c). */
#include "msk.h"
#include "tap.h"

/* Constants of the curves, as documented at the top of lib/muscle.c
 * (Thelen 2003 forms, OpenSim gait2392 values, paper: 3.3 % tendon strain). */
#define GAMMA 0.5
#define KPE 4.0
#define E0M 0.6
#define E0T 0.033
#define AF 0.3
#define FLEN 1.8

static double etoe(void) { return 99.0 * E0T * exp(3.0) / (166.0 * exp(3.0) - 67.0); }
static double kv(void) { return (1.0 + 1.0 / AF) / (FLEN - 1.0); }
static double vth(void) { return (0.95 * FLEN - 1.0) / (kv() * (FLEN - 0.95 * FLEN)); }

static msk_muscle mk(double f0, double lopt, double lts, double alpha0)
{
	msk_muscle m;
	memset(&m, 0, sizeof m);
	strcpy(m.name, "test");
	m.f0 = f0;
	m.lopt = lopt;
	m.lts = lts;
	m.alpha0 = alpha0;
	m.vmax = 10.0;
	m.tau_act = 0.01;
	m.tau_deact = 0.04;
	m.amin = 0.01;
	m.damping = 0.1;
	return m;
}

/* strain with msk_mtu_ft(strain) = f, by bisection (independent of the solver) */
static double ft_inv(double f)
{
	double lo = 0.0, hi = 1.0;
	for (int i = 0; i < 200; i++) {
		double m = 0.5 * (lo + hi);
		if (msk_mtu_ft(m, NULL) < f)
			lo = m;
		else
			hi = m;
	}
	return 0.5 * (lo + hi);
}

typedef double (*curve)(double, double *);

/* max |analytic - central difference| over [a, b] avoiding the points in skip[] */
static double fd_err(curve f, double a, double b, int n, const double *skip, int nskip, double h)
{
	double worst = 0.0;
	for (int i = 0; i <= n; i++) {
		double x = a + (b - a) * i / n, d, near_skip = 0;
		for (int k = 0; k < nskip; k++)
			if (fabs(x - skip[k]) < 3 * h)
				near_skip = 1;
		if (near_skip)
			continue;
		f(x, &d);
		double fd = (f(x + h, NULL) - f(x - h, NULL)) / (2 * h);
		double e = fabs(d - fd) / fmax(1.0, fabs(d));
		if (e > worst)
			worst = e;
	}
	return worst;
}

/* value and slope jumps at x */
static void c1_at(curve f, double x, const char *name)
{
	double dl, dr, eps = 1e-10 * fmax(1.0, fabs(x));
	double fl = f(x - eps, &dl), fr = f(x + eps, &dr);
	/* a jump would show as more than the slope times the gap */
	near(fr - fl, 0.5 * (dl + dr) * 2 * eps, 1e-12, "%s: value continuous at %.6g", name, x);
	near(dr - dl, 0.0, 1e-6 * fmax(1.0, fabs(dl)), "%s: slope continuous at %.6g (%.6g | %.6g)", name, x, dl, dr);
}

static void test_curves(void)
{
	double d;
	/* active force-length */
	near(msk_mtu_fl(1.0, &d), 1.0, 1e-15, "F^L(1) = 1");
	near(d, 0.0, 1e-15, "F^L'(1) = 0");
	near(msk_mtu_fl(1.2, NULL), exp(-0.04 / GAMMA), 1e-15, "F^L(1.2) = exp(-0.04/gamma)");
	near(msk_mtu_fl(0.5, NULL), exp(-0.25 / GAMMA), 1e-15, "F^L(0.5)");
	/* passive */
	near(msk_mtu_fpe(1.0, NULL), 0.0, 0.0, "F^PE(1) = 0");
	near(msk_mtu_fpe(0.7, &d), 0.0, 0.0, "F^PE(0.7) = 0");
	near(d, 0.0, 0.0, "F^PE'(0.7) = 0");
	near(msk_mtu_fpe(1.0 + E0M, NULL), 1.0, 1e-12, "F^PE(1 + e0M) = 1");
	near(msk_mtu_fpe(1.3, NULL), 1.0 / (exp(2.0) + 1.0), 1e-12, "F^PE(1.3) = 1/(e^2+1) (Thelen)");
	{
		double worst = 0;
		for (double x = 1.0; x <= 1.05; x += 0.0005) {
			double th = expm1(KPE * (x - 1) / E0M) / expm1(KPE);
			worst = fmax(worst, fabs(msk_mtu_fpe(x, NULL) - th));
		}
		ok(worst < 1e-3, "F^PE C1 blend within 1e-3 of Thelen on [1, 1.05] (max %.3g)", worst);
	}
	/* tendon */
	near(msk_mtu_ft(E0T, &d), 1.0, 1e-15, "F^T(0.033) = 1 exactly");
	double et = etoe(), klin = 0.67 / (E0T - et);
	near(et / E0T, 0.6086, 5e-5, "eToe = 0.6086 e0T (Thelen: 0.609)");
	near(d, klin, 1e-9, "F^T' linear slope = 0.67/(e0 - eToe) = %.6g", klin);
	near(msk_mtu_ft(et, NULL), 0.33, 1e-12, "F^T(eToe) = 0.33");
	near(msk_mtu_ft(0.05, NULL), 1.0 + klin * (0.05 - E0T), 1e-12, "F^T(0.05) on the linear part");
	near(msk_mtu_ft(0.015, NULL), 0.33 * expm1(3.0 * 0.015 / et) / expm1(3.0), 1e-12, "F^T(0.015) Thelen toe");
	near(msk_mtu_ft(0.0, NULL), 0.0, 0.0, "F^T(0) = 0");
	near(msk_mtu_ft(-0.01, &d), 0.0, 0.0, "F^T(-0.01) = 0 (slack)");
	/* toe slope: Thelen's is FToe kToe / (eToe (e^3 - 1)), our blend starts at 0 and meets it */
	{
		double worst = 0;
		for (double e = 0; e <= 0.1 * et; e += 0.001 * et)
			worst = fmax(worst, fabs(msk_mtu_ft(e, NULL) - 0.33 * expm1(3 * e / et) / expm1(3)));
		ok(worst < 1e-3, "F^T C1 blend within 1e-3 of Thelen's toe (max %.3g)", worst);
	}
	/* force-velocity */
	near(msk_mtu_fv(0.0, &d), 1.0, 1e-15, "F^V(0) = 1");
	near(d, 1.0 + 1.0 / AF, 1e-12, "F^V'(0) = 1 + 1/Af");
	near(msk_mtu_fv(-1.0, NULL), 0.0, 1e-15, "F^V(-1) = 0");
	near(msk_mtu_fv(-0.5, NULL), 0.5 / (1.0 + 0.5 / AF), 1e-15, "F^V(-0.5) Hill");
	near(msk_mtu_fv(0.1, NULL), (1.0 + kv() * FLEN * 0.1) / (1.0 + kv() * 0.1), 1e-15, "F^V(0.1) eccentric");
	near(msk_mtu_fv(vth(), NULL), 0.95 * FLEN, 1e-12, "F^V(vth) = 0.95 Flen");
	near(msk_mtu_fv(-2.0, NULL), -AF / (1.0 + AF), 1e-15, "F^V(-2): linear below -1");
	{
		double worst = 0, v;
		for (v = -3.0; v <= 4.0; v += 0.01) {
			double dd, back = msk_mtu_fv_inv(msk_mtu_fv(v, NULL), &dd);
			worst = fmax(worst, fabs(back - v));
		}
		ok(worst < 1e-12, "F^V^-1(F^V(v)) = v on [-3, 4] (max %.3g)", worst);
		double d1, d2;
		msk_mtu_fv(0.3, &d1);
		msk_mtu_fv_inv(msk_mtu_fv(0.3, NULL), &d2);
		near(d1 * d2, 1.0, 1e-12, "inverse F-V derivative");
	}
	/* monotone: no negative slopes anywhere */
	{
		int bad = 0;
		for (double x = 0.0; x < 2.5; x += 0.0003) {
			double d1;
			msk_mtu_fpe(x, &d1);
			bad += d1 < 0;
		}
		for (double e = -0.01; e < 0.1; e += 0.00001) {
			double d1;
			msk_mtu_ft(e, &d1);
			bad += d1 < 0;
		}
		for (double v = -3; v < 4; v += 0.001) {
			double d1;
			msk_mtu_fv(v, &d1);
			bad += !(d1 > 0);
		}
		ok(bad == 0, "F^PE, F^T non-decreasing, F^V increasing (%d bad points)", bad);
	}
	/* C1 at every breakpoint */
	c1_at(msk_mtu_fpe, 1.0, "F^PE");
	c1_at(msk_mtu_fpe, 1.05, "F^PE");
	c1_at(msk_mtu_ft, 0.0, "F^T");
	c1_at(msk_mtu_ft, 0.1 * et, "F^T");
	c1_at(msk_mtu_ft, et, "F^T");
	c1_at(msk_mtu_fv, -1.0, "F^V");
	c1_at(msk_mtu_fv, 0.0, "F^V");
	c1_at(msk_mtu_fv, vth(), "F^V");
	/* derivatives against central differences */
	{
		double sk_pe[] = { 1.0, 1.05 }, sk_t[] = { 0.0, 0.1 * et, et }, sk_v[] = { -1.0, 0.0, vth() };
		double e1 = fd_err(msk_mtu_fl, 0.2, 2.0, 500, NULL, 0, 1e-6);
		double e2 = fd_err(msk_mtu_fpe, 0.5, 2.0, 500, sk_pe, 2, 1e-6);
		double e3 = fd_err(msk_mtu_ft, -0.01, 0.08, 500, sk_t, 3, 1e-8);
		double e4 = fd_err(msk_mtu_fv, -2.0, 3.0, 500, sk_v, 3, 1e-6);
		ok(e1 < 1e-7, "dF^L vs finite difference (%.3g)", e1);
		ok(e2 < 1e-6, "dF^PE vs finite difference (%.3g)", e2);
		ok(e3 < 1e-5, "dF^T vs finite difference (%.3g)", e3);
		ok(e4 < 1e-6, "dF^V vs finite difference (%.3g)", e4);
	}
}

static void test_equilibrium(void)
{
	msk_muscle ms[3] = {
		mk(1000.0, 0.10, 0.20, 0.2),   /* vastus-like */
		mk(3000.0, 0.05, 0.25, 0.4),   /* soleus-like: long tendon, pennate */
		mk(500.0, 0.12, 0.05, 0.0)     /* short tendon, parallel fibres */
	};
	double lns[] = { 0.6, 0.8, 1.0, 1.2, 1.4 }, as[] = { 1.0, 0.5, 0.05, 0.0 };
	double worst_lm = 0, worst_res = 0, worst_ft = 0;
	int fails = 0, n = 0;
	for (int im = 0; im < 3; im++) {
		msk_muscle *mu = &ms[im];
		double h = mu->lopt * sin(mu->alpha0);
		for (int il = 0; il < 5; il++)
			for (int ia = 0; ia < 4; ia++) {
				double ln = lns[il], a = as[ia], lm = ln * mu->lopt;
				double ca = sqrt(1.0 - (h / lm) * (h / lm));
				double fce = a * exp(-(ln - 1) * (ln - 1) / GAMMA) + msk_mtu_fpe(ln, NULL);
				if (fce * ca < 1e-3)
					continue; /* fibre slack: no unique fibre length */
				double strain = ft_inv(fce * ca);
				double lmt = mu->lts * (1.0 + strain) + lm * ca;
				msk_mtu_out o;
				int rc = msk_mtu_equilibrium(mu, lmt, a, &o);
				n++;
				if (rc) {
					fails++;
					continue;
				}
				worst_lm = fmax(worst_lm, fabs(o.lm - lm));
				worst_res = fmax(worst_res, fabs(o.ft - o.fm * cos(o.alpha)) / mu->f0);
				worst_ft = fmax(worst_ft, fabs(o.ft - fce * ca * mu->f0) / mu->f0);
			}
	}
	ok(fails == 0 && n >= 40, "equilibrium converged in %d of %d constructed cases", n - fails, n);
	ok(worst_lm < 1e-9, "equilibrium recovers L^M to 1e-9 m (max error %.3g m)", worst_lm);
	ok(worst_res < 1e-9, "residual |F^T - F^M cos a| < 1e-9 F0 (max %.3g)", worst_res);
	ok(worst_ft < 1e-8, "tendon force matches the constructed one (max %.3g F0)", worst_ft);

	msk_muscle *mu = &ms[0];
	double h = mu->lopt * sin(mu->alpha0), lmin = msk_mtu_lm_min(mu);
	msk_mtu_out o;
	near(lmin, h / sqrt(1 - 0.01), 1e-15, "alpha0 = 0.2: shortest fibre from the 84.3 deg pennation cap");
	near(msk_mtu_lm_min(&ms[2]), 0.01 * ms[2].lopt, 1e-15, "alpha0 = 0: shortest fibre 0.01 lopt");
	/* slack MTU */
	double pmin = sqrt(lmin * lmin - h * h);
	int rc = msk_mtu_equilibrium(mu, mu->lts + 0.5 * pmin, 1.0, &o);
	ok(rc == 0 && o.slack == 1 && o.ft == 0.0, "slack MTU: rc %d, slack %d, ft %g", rc, o.slack, o.ft);
	rc = msk_mtu_equilibrium(mu, 0.5 * mu->lts, 0.3, &o);
	ok(rc == 0 && o.slack == 1 && o.ft == 0.0, "MTU shorter than the tendon: slack, ft 0");
	/* passive, fibre slack: tendon exactly at slack length, no force */
	double lm9 = 0.9 * mu->lopt, lmt9 = mu->lts + sqrt(lm9 * lm9 - h * h);
	rc = msk_mtu_equilibrium(mu, lmt9, 0.0, &o);
	ok(rc == 0 && o.ft == 0.0 && o.slack == 1, "a = 0, fibre below lopt: no force (rc %d, ft %g)", rc, o.ft);
	near(o.lt, mu->lts, 1e-12, "a = 0, fibre slack: tendon at its slack length");
	/* passive only, stretched: F^T = F^PE cos(alpha) */
	double lm13 = 1.3 * mu->lopt, ca13 = sqrt(1 - (h / lm13) * (h / lm13));
	double fp = msk_mtu_fpe(1.3, NULL) * ca13;
	double lmt13 = mu->lts * (1 + ft_inv(fp)) + lm13 * ca13;
	rc = msk_mtu_equilibrium(mu, lmt13, 0.0, &o);
	ok(rc == 0, "a = 0 stretched: rc %d", rc);
	near(o.ft, fp * mu->f0, 1e-6, "a = 0 stretched: F^T = F^PE(1.3) cos(alpha) F0");
	near(o.fact, 0.0, 0.0, "a = 0: no active force");
	/* fibre at its minimum length (MTU barely longer than the tendon) */
	rc = msk_mtu_equilibrium(mu, mu->lts + pmin + 1e-5, 1.0, &o);
	ok(rc == 0 && o.clamped == 1 && o.ft > 0 && o.ft < 0.15 * mu->f0,
	   "short MTU, a = 1: fibre clamped at minimum (rc %d clamped %d ft %g)", rc, o.clamped, o.ft);
	near(o.lm, lmin, 1e-15, "clamped fibre length = msk_mtu_lm_min");
	/* very long MTU */
	rc = msk_mtu_equilibrium(mu, mu->lts + 3.0 * mu->lopt, 1.0, &o);
	ok(rc == 0 && o.resid < 1e-9 * mu->f0 && o.ft > 2.0 * mu->f0,
	   "very long MTU (lts + 3 lopt): rc %d, ft %.1f N, resid %.3g N", rc, o.ft, o.resid);
	near(o.ft, msk_mtu_ft(o.tendon_strain, NULL) * mu->f0, 1e-9 * mu->f0, "very long MTU: F^T from the tendon curve");
	rc = msk_mtu_equilibrium(mu, 30.0, 1.0, &o);
	ok(rc == 0 && o.resid < 1e-9 * fmax(mu->f0, o.ft), "absurdly long MTU (30 m): rc %d, ft %.3g N", rc, o.ft);
	/* sweep: never fails, residual always small, force continuous */
	{
		/* F^T can grow no faster than the tendon stiffness allows:
		 * dF^T/dL^MT <= klin f0 / lts, so a jump shows as a larger step */
		int bad = 0, jumps = 0, cnt = 0;
		double worst = 0, klin = 0.67 / (E0T - etoe());
		for (int im = 0; im < 3; im++) {
			msk_muscle *m = &ms[im];
			double step = (m->lts * 0.2 + 2.2 * m->lopt) / 3000.0, lip = klin * m->f0 / m->lts * step;
			for (int ia = 0; ia < 4; ia++) {
				double prev = NAN;
				for (int i = 0; i <= 3000; i++) {
					double lmt = m->lts * 0.9 + step * i;
					rc = msk_mtu_equilibrium(m, lmt, as[ia], &o);
					cnt++;
					if (rc) {
						bad++;
						continue;
					}
					if (!o.clamped)
						worst = fmax(worst, o.resid / m->f0);
					if (!isnan(prev) && fabs(o.ft - prev) > 1.001 * lip + 1e-9)
						jumps++;
					prev = o.ft;
				}
			}
		}
		ok(bad == 0, "equilibrium sweep: %d failures in %d", bad, cnt);
		ok(worst < 1e-9, "equilibrium sweep: max residual %.3g F0", worst);
		ok(jumps == 0, "equilibrium sweep: force continuous in L^MT (%d steps above the tendon stiffness)", jumps);
	}
	/* isometric: active + passive along the tendon */
	{
		double fa, fpa;
		rc = msk_mtu_isometric(mu, lmt13, 1.0, &fa, &fpa, &o);
		ok(rc == 0, "isometric rc %d", rc);
		near(fa + fpa, o.ft, 1e-9, "isometric: active + passive = total");
		near(fa, o.fl * mu->f0 * cos(o.alpha), 1e-9, "isometric active = F^L cos(alpha) F0");
		near(fpa, msk_mtu_fpe(o.lm_n, NULL) * mu->f0 * cos(o.alpha), 1e-9, "isometric passive = F^PE cos(alpha) F0");
	}
	/* bad arguments */
	{
		msk_muscle b = *mu;
		b.lopt = 0;
		ok(msk_mtu_equilibrium(&b, 0.3, 1, &o) == MSK_EINVAL, "lopt = 0 -> MSK_EINVAL");
		ok(msk_mtu_equilibrium(mu, NAN, 1, &o) == MSK_EINVAL, "lmt NaN -> MSK_EINVAL");
		ok(msk_mtu_equilibrium(mu, 0.3, 1, NULL) == MSK_EINVAL, "out NULL -> MSK_EINVAL");
	}
}

static void test_rigid(void)
{
	/* very stiff tendon: 0.2 mm of tendon for a 10 cm fibre */
	msk_muscle st = mk(1000.0, 0.10, 0.0002, 0.2), cp = mk(1000.0, 0.10, 0.3, 0.2);
	double worst = 0, worst_lm = 0, maxdiff = 0;
	for (int i = 0; i <= 40; i++) {
		double ln = 0.6 + 0.8 * i / 40.0;
		for (int k = 0; k < 3; k++) {
			double a = k == 0 ? 1.0 : k == 1 ? 0.4 : 0.0;
			msk_mtu_out oe, orr;
			double h = 0.1 * sin(0.2), lm = ln * 0.1, p = sqrt(lm * lm - h * h);
			if (msk_mtu_equilibrium(&st, st.lts + p, a, &oe) || msk_mtu_rigid(&st, st.lts + p, 0.0, a, &orr)) {
				worst = 1e9;
				continue;
			}
			worst = fmax(worst, fabs(oe.ft - orr.ft) / st.f0);
			worst_lm = fmax(worst_lm, fabs(oe.lm - orr.lm));
			if (a == 1.0 && msk_mtu_equilibrium(&cp, cp.lts + p, a, &oe) == 0
			    && msk_mtu_rigid(&cp, cp.lts + p, 0.0, a, &orr) == 0)
				maxdiff = fmax(maxdiff, fabs(oe.ft - orr.ft) / cp.f0);
		}
	}
	/* tendon stretch <= 0.033 * 0.2 mm changes L^N by <= 7e-5 and F by <= 1.3 * 7e-5 */
	ok(worst < 1e-4, "stiff tendon: rigid and elastic F^T agree (max %.3g F0)", worst);
	ok(worst_lm < 1e-5, "stiff tendon: rigid and elastic L^M agree (max %.3g m)", worst_lm);
	ok(maxdiff > 0.05, "compliant tendon (lts 3 lopt): rigid and elastic differ (max %.3g F0)", maxdiff);

	/* rigid with velocity: closed-form Hill curve */
	msk_muscle *mu = &st;
	msk_mtu_out o;
	double h = 0.1 * sin(0.2), lm = 0.1, p = sqrt(lm * lm - h * h), ca = p / lm;
	double vmt = -0.3 * mu->vmax * mu->lopt / ca; /* fibre at -0.3 vmax */
	int rc = msk_mtu_rigid(mu, mu->lts + p, vmt, 0.7, &o);
	double fv = 0.7 / (1.0 + 0.3 / AF);
	ok(rc == 0, "rigid rc %d", rc);
	near(o.vm_n, -0.3, 1e-12, "rigid: fibre velocity = vmt cos(alpha)");
	near(o.ft, (0.7 * fv + 0.1 * -0.3) * ca * mu->f0, 1e-9, "rigid: F^T = (a F^V(-0.3) + d V) cos(alpha) F0 at L^N = 1");
	rc = msk_mtu_rigid(mu, mu->lts + p, -3.0 * mu->vmax * mu->lopt, 0.01, &o);
	ok(rc == 0 && o.ft == 0.0, "rigid: fast shortening never pushes (ft %g)", o.ft);
	rc = msk_mtu_rigid(mu, mu->lts * 0.5, 0.0, 1.0, &o);
	ok(rc == 0 && o.slack && o.ft == 0.0, "rigid: slack MTU");
}

static double rk4_lm(const msk_muscle *mu, double lmt, double a, double lm, double T, double dt, int *err)
{
	for (double t = 0; t < T - 0.5 * dt; t += dt) {
		double k1, k2, k3, k4;
		*err |= msk_mtu_deriv(mu, lmt, 0, a, lm, &k1, NULL);
		*err |= msk_mtu_deriv(mu, lmt, 0, a, lm + 0.5 * dt * k1, &k2, NULL);
		*err |= msk_mtu_deriv(mu, lmt, 0, a, lm + 0.5 * dt * k2, &k3, NULL);
		*err |= msk_mtu_deriv(mu, lmt, 0, a, lm + dt * k3, &k4, NULL);
		lm += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
	}
	return lm;
}

static void test_dynamics(void)
{
	msk_muscle mu = mk(1000.0, 0.10, 0.20, 0.2);
	double h = 0.1 * sin(0.2);
	double lm0 = 1.1 * mu.lopt, p0 = sqrt(lm0 * lm0 - h * h);
	double lmt = mu.lts * (1 + 0.02) + p0;
	double as[] = { 1.0, 0.2, 0.01 };
	for (int i = 0; i < 3; i++) {
		msk_mtu_out eq, o;
		double dlm;
		int rc = msk_mtu_equilibrium(&mu, lmt, as[i], &eq);
		ok(rc == 0, "dynamics a = %g: equilibrium rc %d", as[i], rc);
		rc = msk_mtu_deriv(&mu, lmt, 0.0, as[i], eq.lm, &dlm, &o);
		ok(rc == 0 && fabs(dlm) < 1e-9, "a = %g: dL^M/dt = %.3g m/s at the equilibrium", as[i], dlm);
		near(o.ft, eq.ft, 1e-6, "a = %g: deriv and equilibrium give the same F^T", as[i]);
		for (int s = -1; s <= 1; s += 2) {
			int err = 0;
			double lm = rk4_lm(&mu, lmt, as[i], eq.lm + s * 0.2 * mu.lopt, 1.0, 1e-4, &err);
			ok(err == 0, "a = %g: integration from L^M %+g lopt ran", as[i], 0.2 * s);
			near(lm, eq.lm, 1e-8, "a = %g: fibre from %+.1f lopt off settles at equilibrium", as[i], 0.2 * s);
		}
	}
	/* force balance along the tendon in a non-equilibrium state */
	{
		msk_mtu_out o;
		double dlm;
		int rc = msk_mtu_deriv(&mu, lmt, 0.1, 0.6, 0.95 * mu.lopt, &dlm, &o);
		ok(rc == 0 && o.resid < 1e-9 * mu.f0, "deriv: F^T = F^M cos(alpha) (resid %.3g N)", o.resid);
		near(o.fm, o.fact + o.fpas + o.fdamp, 1e-9, "deriv: F^M = active + passive + damping");
		near(o.vt, 0.1 - dlm / cos(o.alpha), 1e-12, "deriv: tendon velocity = vmt - vm / cos(alpha)");
	}
	/* no damping: closed-form inverse of the Hill hyperbola */
	{
		msk_muscle nd = mu;
		nd.damping = 0.0;
		double lm = 1.0 * nd.lopt, ca = sqrt(1 - (h / lm) * (h / lm));
		double lmtx = nd.lts * (1 + ft_inv(0.5 * ca)) + lm * ca; /* tendon at 0.5 F0 along the fibre */
		double dlm;
		msk_mtu_out o;
		int rc = msk_mtu_deriv(&nd, lmtx, 0, 1.0, lm, &dlm, &o);
		double y = 0.5, v = (y - 1) / (1 + y / AF);
		ok(rc == 0, "undamped deriv rc %d", rc);
		near(dlm, v * nd.vmax * nd.lopt, 1e-9, "undamped: V^N = (F - 1)/(1 + F/Af) at F = 0.5 (Hill)");
		ok(msk_mtu_deriv(&nd, lmtx, 0, 0.0, lm, &dlm, &o) == MSK_EINVAL, "undamped, a = 0 -> MSK_EINVAL");
		/* damped, a = 0: the damper alone balances the tendon */
		rc = msk_mtu_deriv(&mu, lmtx, 0, 0.0, lm, &dlm, &o);
		ok(rc == 0, "damped, a = 0: rc %d", rc);
		near(dlm, (0.5 - 0.0) / 0.1 * mu.vmax * mu.lopt, 1e-9, "damped, a = 0: d V^N = F^T/cos - F^PE");
	}
	/* slack tendon: an active fibre shortens, at its minimum it stops */
	{
		double dlm;
		msk_mtu_out o;
		int rc = msk_mtu_deriv(&mu, mu.lts + 0.05, 0, 1.0, 0.08, &dlm, &o);
		ok(rc == 0 && dlm < 0 && o.ft == 0.0, "slack tendon: fibre shortens (dlm %.3g)", dlm);
		double lmin = msk_mtu_lm_min(&mu);
		rc = msk_mtu_deriv(&mu, mu.lts + 0.0005, 0, 1.0, lmin, &dlm, &o);
		ok(rc == 0 && dlm == 0.0 && o.clamped, "fibre at minimum length does not shorten");
	}
}

static void test_activation(void)
{
	msk_muscle mu = mk(1000, 0.1, 0.2, 0);
	near(msk_act_deriv(&mu, 1.0, 0.01), 0.99 / (0.01 * 0.515), 1e-9, "da/dt(u=1, a=0.01)");
	near(msk_act_deriv(&mu, 0.0, 0.5), (0.01 - 0.5) * 1.25 / 0.04, 1e-9, "da/dt(u=0, a=0.5), u clipped to amin");
	near(msk_act_deriv(&mu, 0.0, 0.01), 0.0, 0.0, "da/dt = 0 at a = amin, u = 0");
	near(msk_act_deriv(&mu, 1.0, 1.0), 0.0, 0.0, "da/dt = 0 at a = 1, u = 1");
	near(msk_act_deriv(&mu, 0.4, 1.0 / 3.0), (0.4 - 1.0 / 3.0) / 0.01, 1e-9, "tau = tau_act at a = 1/3");
	near(msk_act_deriv(&mu, 0.3, 1.0 / 3.0), (0.3 - 1.0 / 3.0) / 0.04, 1e-9, "tau = tau_deact at a = 1/3");
	/* step responses against closed forms:
	 * up:   t(a) = tau_act [-2 ln((1-a)/(1-a0)) - 1.5 (a - a0)]
	 * down: t(a) = tau_deact/c [ln((a0-amin)/(0.5+1.5a0)) - ln((a-amin)/(0.5+1.5a))], c = 0.5+1.5 amin */
	double a0 = 0.01, at = 0.5, tu = 0.01 * (-2 * log((1 - at) / (1 - a0)) - 1.5 * (at - a0));
	double b0 = 1.0, bt = 0.1, c = 0.5 + 1.5 * 0.01;
	double td = 0.04 / c * (log((b0 - 0.01) / (0.5 + 1.5 * b0)) - log((bt - 0.01) / (0.5 + 1.5 * bt)));
	int n = 20000;
	double a = a0, dt = tu / n;
	for (int i = 0; i < n; i++) {
		double k1 = msk_act_deriv(&mu, 1, a), k2 = msk_act_deriv(&mu, 1, a + 0.5 * dt * k1);
		double k3 = msk_act_deriv(&mu, 1, a + 0.5 * dt * k2), k4 = msk_act_deriv(&mu, 1, a + dt * k3);
		a += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
	}
	near(a, at, 1e-9, "activation step: a(%.6f s) = 0.5 (closed form)", tu);
	a = b0;
	dt = td / n;
	for (int i = 0; i < n; i++) {
		double k1 = msk_act_deriv(&mu, 0, a), k2 = msk_act_deriv(&mu, 0, a + 0.5 * dt * k1);
		double k3 = msk_act_deriv(&mu, 0, a + 0.5 * dt * k2), k4 = msk_act_deriv(&mu, 0, a + dt * k3);
		a += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
	}
	near(a, bt, 1e-9, "deactivation step: a(%.6f s) = 0.1 (closed form)", td);
	near(msk_act_clip(&mu, -0.5), 0.01, 0, "clip below amin");
	near(msk_act_clip(&mu, 1.5), 1.0, 0, "clip above 1");
	near(msk_act_tau(&mu, 1, 1.0 / 3.0), 0.01, 1e-15, "msk_act_tau rising at a = 1/3: tau_act");
	near(msk_act_tau(&mu, 0, 1.0 / 3.0), 0.04, 1e-15, "msk_act_tau falling at a = 1/3: tau_deact");
	near(msk_act_tau(&mu, 1, 1.0), 0.02, 1e-15, "msk_act_tau rising at a = 1: 2 tau_act");
	/* msk_act_step: the rise to the closed form's a(tu) = 0.5 is second
	 * order in h (error ratio ~4 when h halves) */
	{
		double e[3];
		int k;
		for (k = 0; k < 3; k++) {
			int ns = 25 << k;
			a = a0;
			for (int i = 0; i < ns; i++) a = msk_act_step(&mu, 1, a, tu / ns);
			e[k] = fabs(a - at);
		}
		ok(e[0] < 1e-4 && e[1] / e[2] > 3.5 && e[1] / e[2] < 4.5, "msk_act_step second order: errors %.3g, %.3g, %.3g at h = tu/25, /50, /100 (ratio %.2f)",
		   e[0], e[1], e[2], e[1] / e[2]);
		a = b0;
		for (int i = 0; i < 400; i++) a = msk_act_step(&mu, 0, a, td / 400);
		near(a, bt, 1e-5, "msk_act_step: deactivation to a(%.6f s) = 0.1 (closed form) in 400 steps", td);
		near(msk_act_step(&mu, 0.5, 0.5, 0.01), 0.5, 1e-15, "msk_act_step: a = u stays");
		near(msk_act_step(&mu, 0, 0.01, 0.01), 0.01, 1e-15, "msk_act_step: u below amin is raised to amin");
	}
	mu.tau_act = 0;
	ok(isnan(msk_act_deriv(&mu, 1, 0.5)), "tau_act = 0 -> NaN");
	ok(isnan(msk_act_step(&mu, 1, 0.5, 0.001)), "msk_act_step: tau_act = 0 -> NaN");
}

static void test_ligament(void)
{
	/* paper Table 5: k (N), lr (cm), er (as printed), force at 5 % strain (N) */
	static const struct { const char *name; double k, lr, er, f5; } t5[] = {
		{ "aACL", 1500, 3.22, 0.02, 31.25 }, { "pACL", 1600, 2.57, -0.04, 33.33 },
		{ "aPCL", 2600, 3.26, -0.13, 54.17 }, { "pPCL", 1900, 2.91, -0.14, 39.58 },
		{ "LCL", 2000, 5.65, 0.01, 41.67 },  { "aMCL", 2500, 6.98, -0.05, 52.08 },
		{ "iMCL", 3000, 7.32, 0.02, 62.50 }, { "pMCL", 2500, 8.73, 0.01, 52.08 },
		{ "aDMCL", 2000, 3.63, -0.08, 41.67 }, { "pDMCL", 4500, 3.57, -0.01, 93.75 }
	};
	for (int i = 0; i < 10; i++) {
		double l0 = msk_lig_l0(t5[i].lr * 0.01, t5[i].er);
		near(l0, t5[i].lr * 0.01 / (1 + t5[i].er), 1e-15, "%s: l0 = lr/(1+er)", t5[i].name);
		near(msk_lig_force(1.05 * l0, l0, t5[i].k, 0.03, NULL), t5[i].f5, 0.005,
		     "%s: force at 5 %% strain (Table 5)", t5[i].name);
	}
	double k = 2000, l0 = 0.04, el = 0.03, d, dl, dr;
	near(msk_lig_force(0.039, l0, k, el, &d), 0.0, 0.0, "slack ligament: no force");
	near(d, 0.0, 0.0, "slack ligament: no stiffness");
	double lt = l0 * (1 + 2 * el), eps = 1e-12;
	double fl = msk_lig_force(lt - eps, l0, k, el, &dl), fr = msk_lig_force(lt + eps, l0, k, el, &dr);
	near(fl, k * el, 1e-6, "f(2 el) = k el from the quadratic side");
	near(fr, k * el, 1e-6, "f(2 el) = k el from the linear side");
	near(dl, k / l0, 1e-3, "df/dl at 2 el (quadratic side) = k / l0");
	near(dr, k / l0, 1e-9, "df/dl at 2 el (linear side) = k / l0");
	near(msk_lig_force(l0 * 1.1, l0, k, el, NULL), k * (0.1 - el), 1e-9, "linear region: k (e - el)");
	{
		double worst = 0, hh = 1e-8;
		for (double e = -0.02; e < 0.15; e += 0.001) {
			double l = l0 * (1 + e);
			if (fabs(e) < 1e-6 || fabs(e - 2 * el) < 1e-6)
				continue;
			msk_lig_force(l, l0, k, el, &d);
			double fd = (msk_lig_force(l + hh, l0, k, el, NULL) - msk_lig_force(l - hh, l0, k, el, NULL)) / (2 * hh);
			worst = fmax(worst, fabs(d - fd) / (k / l0));
		}
		ok(worst < 1e-5, "df/dl vs finite difference (max rel %.3g)", worst);
	}
	/* model ligament with damping */
	msk_ligament lg;
	memset(&lg, 0, sizeof lg);
	lg.k = 2000;
	lg.lr = 0.0408;
	lg.er = 0.02;
	lg.damping = 5.0;
	double dv, f;
	f = msk_lig_eval(&lg, 0.042, 0.1, &d, &dv);
	double l0m = 0.0408 / 1.02;
	near(f, msk_lig_force(0.042, l0m, 2000, 0.03, NULL) + 0.5, 1e-9, "damped ligament: elastic + c v");
	near(dv, 5.0, 0, "damped ligament: df/dv = c");
	f = msk_lig_eval(&lg, 0.039, 0.5, &d, &dv);
	ok(f == 0.0 && dv == 0.0, "slack ligament: no damping force");
	f = msk_lig_eval(&lg, 0.0401, -1.0, &d, &dv);
	ok(f == 0.0, "fast shortening: ligament never pushes (f %g)", f);
	ok(isnan(msk_lig_force(0.04, 0.0, k, el, NULL)), "l0 = 0 -> NaN");
}

int main(void)
{
	test_curves();
	test_equilibrium();
	test_rigid();
	test_dynamics();
	test_activation();
	test_ligament();
	return tap_done();
}
